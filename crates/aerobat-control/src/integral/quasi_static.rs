//! The quasi-static feedback with integral action and the online estimate
//! ([`IntegralQuasiStaticFeedback`]): (21a) of order 3 with λ₋₁∫d̄ᶻ for 3 along-axis poles,
//! (21b) of order 5 with Λ̄₋₁∫d̄ˣʸ for 5 lateral poles, δ of order 3 for 3 twist poles, and the
//! estimator's model in the force balance.

use aerobat_core::{
    ControlError, ControlOutput, Controller, DiagnosticsOf, Real, ReferenceOrder,
    ReferenceSampleOf, RigidBodyParams, RigidBodyParamsOf, RigidBodyStateOf, Singularity,
};
use nalgebra::{Vector2, Vector3};

use super::augment::{Augmentation, Solved};
use super::estimator::{AntiWindup, Estimator};
use super::gains::IntegralQuasiStaticGains;
use super::state::IntegralStateOf;
use crate::gains::QuasiStaticGains;
use crate::inversion::{AttitudeErrorOf, check_finite};
use crate::quasi_static::{ErrorFrame, QuasiStaticFeedbackOf, QuasiStaticTerms};
use crate::thresholds::Thresholds;

/// The quasi-static feedback (§4.2) with integral action by pole count and an optional online
/// estimate.
///
/// Controller state [`IntegralState`]: q̄ = ∫d̄ (reference coordinates; the z component with 3
/// along-axis poles, x and y with 5 lateral poles), q_δ = ∫δ (3 twist poles) and the
/// estimator. Each evaluation is the plain law with d̄̈ᶻ = −λ₁d̄̇ᶻ − λ₀d̄ᶻ − λ₋₁q̄ᶻ (and its
/// derivatives), d̄⁽⁴⁾ˣʸ with −Λ̄₋₁q̄ˣʸ, δ̈ with −λ₋₁q_δ, and the force balance solved with the
/// model r̈ = g + â + k̂ R e₃ ξ₁ (thrust f = mσ₁/k̂).
///
/// Generic over the scalar `T` ([`Real`]); [`IntegralQuasiStaticFeedback`] is the `f64` law.
///
/// # Example
/// ```
/// use aerobat_control::{IntegralQuasiStaticFeedback, IntegralQuasiStaticGains, Pole};
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let gains = IntegralQuasiStaticGains::from_poles(&[Pole::Real(-1.5); 3], &[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 2])?;
/// let law = IntegralQuasiStaticFeedback::new(params, gains);
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// // 0.1 m below: (s + 1.5)³ asks for d̄̈ᶻ = 3·2.25·0.1 more.
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &law.initial_state(0.0, &x, &r), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.675), epsilon = 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralQuasiStaticFeedbackOf<T: Real> {
    /// The plain law: model and thresholds (its gains are not used).
    law: QuasiStaticFeedbackOf<T>,
    gains: IntegralQuasiStaticGains,
    augmentation: Augmentation<T>,
    along: [T; 2],
    along_integral: T,
    lateral: [Vector2<T>; 4],
    lateral_integral: Vector2<T>,
    twist: [T; 2],
    twist_integral: T,
}

/// The integral quasi-static feedback in `f64`.
pub type IntegralQuasiStaticFeedback = IntegralQuasiStaticFeedbackOf<f64>;

impl<T: Real> IntegralQuasiStaticFeedbackOf<T> {
    /// The law for the model `params` with `gains`, no estimator, default [`AntiWindup`] and
    /// [`Thresholds`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: IntegralQuasiStaticGains) -> Self {
        let l = gains.lateral();
        let t = T::from_f64;
        let (lx, ly) = (l[0].feedback(), l[1].feedback());
        let mut law = Self {
            law: QuasiStaticFeedbackOf::new(params, QuasiStaticGains::default()),
            gains,
            augmentation: Augmentation::new(),
            along: gains.along().feedback().map(t),
            along_integral: t(gains.along().integral()),
            lateral: core::array::from_fn(|i| Vector2::new(t(lx[i]), t(ly[i]))),
            lateral_integral: Vector2::new(t(l[0].integral()), t(l[1].integral())),
            twist: gains.twist().feedback().map(t),
            twist_integral: t(gains.twist().integral()),
        };
        law.set_bounds();
        law
    }

    fn set_bounds(&mut self) {
        let a = self.augmentation.anti_windup;
        let g = &self.gains;
        let lateral = |i: usize| {
            let l = &g.lateral()[i];
            if l.has_integral() {
                l.integral_bound(a.acceleration())
            } else {
                0.0
            }
        };
        let along = if g.along().has_integral() {
            g.along().integral_bound(a.acceleration())
        } else {
            0.0
        };
        self.augmentation.position_bound =
            Vector3::new(lateral(0), lateral(1), along).map(T::from_f64);
        self.augmentation.twist_bound = T::from_f64(if g.twist().has_integral() {
            g.twist().integral_bound(a.angular_acceleration())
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

    /// The controller's model of the vehicle (in its scalar).
    #[must_use]
    pub fn params(&self) -> &RigidBodyParamsOf<T> {
        self.law.params()
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &IntegralQuasiStaticGains {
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

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &Thresholds {
        self.law.thresholds()
    }
}

struct Terms<'a, T: Real> {
    law: &'a IntegralQuasiStaticFeedbackOf<T>,
    scale: T,
    gravity_world: Vector3<T>,
    position_integral: Vector3<T>,
    twist_integral: T,
}

impl<T: Real> QuasiStaticTerms<T> for Terms<'_, T> {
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
    fn along_feedback(&self) -> [T; 2] {
        self.law.along
    }
    #[inline(always)]
    fn along_command(&self, d: T, rate: T) -> T {
        let [l0, l1] = self.law.along;
        -(l0 * d + l1 * rate + self.law.along_integral * self.position_integral.z)
    }
    #[inline(always)]
    fn along_integral(&self) -> T {
        self.law.along_integral
    }
    #[inline(always)]
    fn lateral(&self) -> &[Vector2<T>; 4] {
        &self.law.lateral
    }
    #[inline(always)]
    fn lateral_integral_term(&self) -> Vector2<T> {
        -self.law.lateral_integral.component_mul(&Vector2::new(
            self.position_integral.x,
            self.position_integral.y,
        ))
    }
    #[inline(always)]
    fn twist_command(&self, delta: T, rate: T) -> T {
        let [l0, l1] = self.law.twist;
        -(l0 * delta + l1 * rate + self.law.twist_integral * self.twist_integral)
    }
}

impl<T: Real> Controller<T> for IntegralQuasiStaticFeedbackOf<T> {
    type State = IntegralStateOf<T>;

    fn singularity_margin_meaning(&self) -> &'static str {
        self.law.singularity_margin_meaning()
    }

    /// As the plain law: [`ReferenceOrder::Full`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Full
    }

    /// As the plain law: D_zᶻ changes sign across the orthogonal set.
    fn signed_singular_set(&self) -> Option<Singularity> {
        Some(Singularity::OrthogonalThrust)
    }

    fn integral_report(&self, z: &IntegralStateOf<T>) -> Option<aerobat_core::IntegralReport> {
        Some(z.report(&self.augmentation))
    }

    /// The consistent start ([`IntegralStateOf::consistent`]).
    fn initial_state(
        &self,
        _t: T,
        x: &RigidBodyStateOf<T>,
        _r: &ReferenceSampleOf<T>,
    ) -> IntegralStateOf<T> {
        IntegralStateOf::consistent(x)
    }

    fn evaluate(
        &self,
        _t: T,
        x: &RigidBodyStateOf<T>,
        z: &IntegralStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Result<ControlOutput<IntegralStateOf<T>, T>, ControlError> {
        if r.order < ReferenceOrder::Full {
            return Err(ControlError::ReferenceOrder {
                needed: ReferenceOrder::Full,
                provided: r.order,
            });
        }
        check_finite(x, &z.to_array(), r)?;
        let attitude = AttitudeErrorOf::new(x, r, self.law.limits().antipodal)?;
        let frame = ErrorFrame {
            frame_from_world: r.world_from_reference.inverse(),
            world_from_frame: &r.world_from_reference,
            omega: &r.omega_derivatives,
            frame_from_body: attitude.reference_from_body(),
            thrust_axis: attitude.tilt_twist().thrust_axis(),
            thrust_solve: Singularity::OrthogonalThrust,
        };
        let a = &self.augmentation;
        let (scale, disturbance) = a.model(z);
        let (position_integral, twist_integral) = a.integrals(z);
        let terms = Terms {
            law: self,
            scale,
            gravity_world: r.gravity_world + disturbance,
            position_integral,
            twist_integral,
        };
        let s = self.law.solve_in_frame(x, r, &attitude, &frame, &terms)?;
        let solved = Solved {
            position_error: s.position_error_frame,
            twist: s.twist,
            thrust_axis_world: x.world_from_body.matrix().column(2).into_owned(),
            xi1: s.xi1,
            thrust: s.wrench.thrust,
        };
        let rates = a.rates(z, x, &r.gravity_world, (scale, &disturbance), &solved);
        if !aerobat_core::Tangent::<T>::is_finite(&rates) {
            return Err(ControlError::NonFinite {
                what: "controller state derivative",
            });
        }
        let diagnostics = DiagnosticsOf {
            tilt_angle: attitude.tilt_angle(),
            twist_angle: s.twist,
            thrust_axis_alignment: s.thrust_axis_z,
            free_fall_margin: s.xi1,
            singularity_margin: s.thrust_axis_z,
            position_error_reference: s.position_error_frame,
        };
        Ok(ControlOutput {
            wrench: s.wrench,
            state_derivative: rates,
            diagnostics,
        })
    }
}
