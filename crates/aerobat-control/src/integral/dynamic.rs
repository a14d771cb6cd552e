//! The dynamic feedback with integral action and the online estimate
//! ([`IntegralDynamicFeedback`]): the plain law's steps with the 5th-order position dynamics
//! d⁽⁴⁾ + Λ₃d⁽³⁾ + Λ₂d̈ + Λ₁ḋ + Λ₀d + Λ₋₁∫d = 0 where 5 poles are given, δ̈ + λ₁δ̇ + λ₀δ +
//! λ₋₁∫δ = 0 for 3 twist poles, and the model r̈ = g + â + k̂ R e₃ ξ₁ of the estimator.

use aerobat_core::{
    ControlError, ControlOutput, Controller, Real, ReferenceOrder, ReferenceSampleOf,
    RigidBodyParams, RigidBodyParamsOf, RigidBodyStateOf,
};
use nalgebra::{Vector2, Vector3};

use super::augment::{Augmentation, Solved};
use super::estimator::{AntiWindup, Estimator};
use super::gains::IntegralDynamicGains;
use super::state::IntegralStateOf;
use crate::dynamic::{DynamicFeedbackOf, DynamicTerms, InitialThrust};
use crate::gains::DynamicGains;
use crate::inversion::check_finite;
use crate::thresholds::Thresholds;

/// The dynamic feedback (§4.1) with integral action by pole count and an optional online
/// estimate of the thrust scale and/or an additive acceleration.
///
/// Controller state (ξ, [`IntegralState`]): ξ̇₁ = ξ₂, ξ̇₂ = u as in [`DynamicFeedback`], q̇ = d
/// (world axes with 5 poles), q̇_δ = δ (with 3 twist poles), and the estimator's observer
/// ([`Estimator`]). Each evaluation is the plain law with σ = k̂ξ in place of ξ, g + â in place
/// of g, and the commanded d⁽⁴⁾ = −Λ₃d⁽³⁾ − Λ₂d̈ − Λ₁ḋ − Λ₀d − Λ₋₁q, δ̈ = −λ₁δ̇ − λ₀δ − λ₋₁q_δ
/// (the law's model mass is m/k̂). The integrals and the estimate obey the [`AntiWindup`].
///
/// With a plant matching the model, from the consistent start, d(t) is exactly the solution of
/// the designed 5th- (or 4th-) order ODE from (0, d, ḋ, d̈, d⁽³⁾)(0).
///
/// Generic over the scalar `T` ([`Real`]); [`IntegralDynamicFeedback`] is the `f64` law.
///
/// # Example
/// ```
/// use aerobat_control::{Estimator, EstimatorKind, IntegralDynamicFeedback, IntegralDynamicGains, Pole};
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let gains = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 3])?;
/// let law = IntegralDynamicFeedback::new(params, gains)
///     .with_estimator(Estimator::with_default_poles(EstimatorKind::ThrustScale));
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let z = law.initial_state(0.0, &x, &r);
/// let out = law.evaluate(0.0, &x, &z, &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * 9.81, epsilon = 1e-12);
/// assert_relative_eq!(out.state_derivative.1.position_integral.z, -0.1); // q̇ = d
/// assert_relative_eq!(out.state_derivative.1.thrust_scale, 0.0); // consistent: no innovation
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralDynamicFeedbackOf<T: Real> {
    /// The plain law: model, thresholds, ξ(0) (its gains are not used).
    law: DynamicFeedbackOf<T>,
    gains: IntegralDynamicGains,
    augmentation: Augmentation<T>,
    /// Λ₀…Λ₃'s diagonals (the gains on d … d⁽³⁾).
    lambda: [Vector3<T>; 4],
    /// Λ₋₁'s diagonal (0 on axes without the integral).
    lambda_integral: Vector3<T>,
    /// [λ₀, λ₁] and λ₋₁ of δ.
    twist: [T; 2],
    twist_integral: T,
}

/// The integral dynamic feedback in `f64`.
pub type IntegralDynamicFeedback = IntegralDynamicFeedbackOf<f64>;

impl<T: Real> IntegralDynamicFeedbackOf<T> {
    /// The law for the model `params` with `gains`, no estimator, default [`AntiWindup`],
    /// [`Thresholds`] and [`InitialThrust::Nominal`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: IntegralDynamicGains) -> Self {
        let p = gains.position();
        let t = T::from_f64;
        let feedback = p.map(|g| g.feedback());
        let lambda = core::array::from_fn(|i| {
            Vector3::new(t(feedback[0][i]), t(feedback[1][i]), t(feedback[2][i]))
        });
        let mut law = Self {
            law: DynamicFeedbackOf::new(params, DynamicGains::default()),
            gains,
            augmentation: Augmentation::new(),
            lambda,
            lambda_integral: Vector3::new(
                t(p[0].integral()),
                t(p[1].integral()),
                t(p[2].integral()),
            ),
            twist: gains.twist().feedback().map(t),
            twist_integral: t(gains.twist().integral()),
        };
        law.set_bounds();
        law
    }

    fn set_bounds(&mut self) {
        let a = &self.augmentation.anti_windup;
        let p = self.gains.position();
        let bound = |g: &crate::IntegralGains<4, 5>| {
            if g.has_integral() {
                g.integral_bound(a.acceleration())
            } else {
                0.0
            }
        };
        self.augmentation.position_bound =
            Vector3::new(bound(&p[0]), bound(&p[1]), bound(&p[2])).map(T::from_f64);
        let t = self.gains.twist();
        self.augmentation.twist_bound = T::from_f64(if t.has_integral() {
            t.integral_bound(a.angular_acceleration())
        } else {
            0.0
        });
    }

    /// The same law with an online estimate.
    #[must_use]
    pub fn with_estimator(mut self, estimator: Estimator) -> Self {
        self.augmentation.set_estimator(estimator);
        self
    }

    /// The same law with other anti-windup limits.
    #[must_use]
    pub fn with_anti_windup(mut self, anti_windup: AntiWindup) -> Self {
        self.augmentation.set_anti_windup(anti_windup);
        self.set_bounds();
        self
    }

    /// The same law with other singularity thresholds.
    #[must_use]
    pub fn with_thresholds(mut self, thresholds: Thresholds) -> Self {
        self.law = self.law.with_thresholds(thresholds);
        self
    }

    /// The same law with another choice of ξ(0).
    #[must_use]
    pub fn with_initial_thrust(mut self, initial_thrust: InitialThrust) -> Self {
        self.law = self.law.with_initial_thrust(initial_thrust);
        self
    }

    /// The controller's model of the vehicle (in its scalar).
    #[must_use]
    pub fn params(&self) -> &RigidBodyParamsOf<T> {
        self.law.params()
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &IntegralDynamicGains {
        &self.gains
    }

    /// The estimator, if any.
    #[must_use]
    pub fn estimator(&self) -> Option<&Estimator> {
        self.augmentation.estimator.as_ref()
    }

    /// The anti-windup limits.
    #[must_use]
    pub fn anti_windup(&self) -> &AntiWindup {
        &self.augmentation.anti_windup
    }

    /// The bounds of the position integrals (m·s, 0 on axes without one) and of the twist
    /// integral (rad·s) that the anti-windup implies for these gains.
    #[must_use]
    pub fn integral_bounds(&self) -> (Vector3<T>, T) {
        (
            self.augmentation.position_bound,
            self.augmentation.twist_bound,
        )
    }

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &Thresholds {
        self.law.thresholds()
    }
}

/// The terms of one evaluation: the clamped estimate and integrals.
struct Terms<'a, T: Real> {
    law: &'a IntegralDynamicFeedbackOf<T>,
    scale: T,
    gravity_world: Vector3<T>,
    position_integral: Vector3<T>,
    twist_integral: T,
}

impl<T: Real> DynamicTerms<T> for Terms<'_, T> {
    const AUGMENTED: bool = true;
    #[inline(always)]
    fn thrust_scale(&self) -> T {
        self.scale
    }
    #[inline(always)]
    fn gravity_world(&self, _r: &ReferenceSampleOf<T>) -> Vector3<T> {
        self.gravity_world
    }
    #[inline(always)]
    fn lambda(&self) -> &[Vector3<T>; 4] {
        &self.law.lambda
    }
    #[inline(always)]
    fn position_integral_term(&self) -> Vector3<T> {
        -self
            .law
            .lambda_integral
            .component_mul(&self.position_integral)
    }
    #[inline(always)]
    fn twist_command(&self, delta: T, rate: T) -> T {
        let [l0, l1] = self.law.twist;
        -(l0 * delta + l1 * rate + self.law.twist_integral * self.twist_integral)
    }
}

impl<T: Real> Controller<T> for IntegralDynamicFeedbackOf<T> {
    type State = (Vector2<T>, IntegralStateOf<T>);

    fn singularity_margin_meaning(&self) -> &'static str {
        self.law.singularity_margin_meaning()
    }

    /// As the plain law: [`ReferenceOrder::Snap`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Snap
    }

    fn integral_report(&self, z: &Self::State) -> Option<aerobat_core::IntegralReport> {
        Some(z.1.report(&self.augmentation))
    }

    /// ξ(0) as the plain law, the integral state at its consistent start
    /// ([`IntegralState::consistent`]).
    fn initial_state(
        &self,
        t: T,
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Self::State {
        (
            self.law.initial_state(t, x, r),
            IntegralStateOf::consistent(x),
        )
    }

    fn evaluate(
        &self,
        _t: T,
        x: &RigidBodyStateOf<T>,
        z: &Self::State,
        r: &ReferenceSampleOf<T>,
    ) -> Result<ControlOutput<Self::State, T>, ControlError> {
        let (xi, state) = z;
        let s = state.to_array();
        let mut values = [T::zero(); 13];
        values[0] = xi.x;
        values[1] = xi.y;
        values[2..].copy_from_slice(&s);
        check_finite(x, &values, r)?;
        let a = &self.augmentation;
        let (scale, disturbance) = a.model(state);
        let (position_integral, twist_integral) = a.integrals(state);
        let terms = Terms {
            law: self,
            scale,
            gravity_world: r.gravity_world + disturbance,
            position_integral,
            twist_integral,
        };
        let sol = self.law.solve(x, xi, r, &terms)?;
        let solved = Solved {
            position_error: sol.position_error_world,
            twist: sol.diagnostics.twist_angle,
            thrust_axis_world: sol.thrust_axis_world,
            xi1: xi.x,
            thrust: sol.wrench.thrust,
        };
        let rates = a.rates(state, x, &r.gravity_world, (scale, &disturbance), &solved);
        if !aerobat_core::Tangent::<T>::is_finite(&rates) {
            return Err(ControlError::NonFinite {
                what: "controller state derivative",
            });
        }
        Ok(ControlOutput {
            wrench: sol.wrench,
            state_derivative: (Vector2::new(xi.y, sol.xi2_dot), rates),
            diagnostics: sol.diagnostics,
        })
    }

    /// Under the hold: ξ by the exact double-integrator update of the plain law; the integrals
    /// and the estimator by one step with their integrands held (the error and the innovation
    /// sampled at the update), which is exact for held integrands.
    fn advance_held(
        &self,
        z: &Self::State,
        output: &ControlOutput<Self::State, T>,
        h: T,
    ) -> Self::State {
        let (xi, state) = z;
        let u = output.state_derivative.0.y;
        (
            Vector2::new(xi.x + h * xi.y + T::from_f64(0.5) * h * h * u, xi.y + h * u),
            aerobat_core::State::retract(state, &output.state_derivative.1, h),
        )
    }
}
