//! The moving-frame dynamic feedback of Konz & Rudolph §4.1: the thrust is extended by two
//! integrators, ξ = (ξ₁, ξ₂) = (f/m, ḟ/m), so that the world-coordinate position error
//! d = r − r_R obeys the designed 4th-order linear dynamics (19) exactly, and the twist error δ
//! the 2nd-order dynamics (17).

use aerobat_core::{
    ControlError, ControlOutput, Controller, DiagnosticsOf, Real, ReferenceOrder,
    ReferenceSampleOf, RigidBodyParams, RigidBodyParamsOf, RigidBodyStateOf, Singularity, WrenchOf,
};
use nalgebra::{Vector2, Vector3};

use crate::gains::DynamicGains;
use crate::inversion::{AttitudeErrorOf, check_finite, invert, torque_for};
use crate::thresholds::{Limits, Thresholds};

/// How [`DynamicFeedback`] chooses its initial state ξ(0).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum InitialThrust {
    /// ξ(0) = (f_R/m, ḟ_R/m) = (`specific_thrust[0]`, `specific_thrust[1]`) of the reference
    /// sample at t₀: the nominal thrust and its rate. For a reference whose thrust axis ē_z is
    /// that of its own position (the flatness map) and a body thrust axis on ē_z, this makes
    /// d̈(0) = 0.
    #[default]
    Nominal,
    /// An explicit ξ(0) = (f/m, ḟ/m), m/s² and m/s³.
    Explicit(Vector2<f64>),
}

/// The dynamic feedback (§4.1).
///
/// Controller state ξ = (ξ₁, ξ₂) = (f/m, ḟ/m) with ξ̇₁ = ξ₂, ξ̇₂ = u (integrated by the
/// simulator). Each evaluation
/// 1. forms d = r − r_R, ḋ = v − ṙ_R, d̈ = g + R e₃ ξ₁ − r̈_R and
///    d⁽³⁾ = R(ω × e₃)ξ₁ + R e₃ ξ₂ − r_R⁽³⁾ (20), with g the reference sample's `gravity_world`;
/// 2. commands d⁽⁴⁾ = −Λ₃d⁽³⁾ − Λ₂d̈ − Λ₁ḋ − Λ₀d (19, Λᵢ diagonal in world coordinates) and
///    δ̈ = −λ_{δ,1}δ̇ − λ_{δ,0}δ (17);
/// 3. inverts r⁽⁴⁾ = r_R⁽⁴⁾ + d⁽⁴⁾ and δ̈ into ω̇ and u = ξ̇₂ ([`invert`]);
/// 4. applies f = mξ₁ and τ = Θω̇ + ω × Θω (15), with the controller's own model (m, Θ).
///
/// In closed loop with a plant matching the model, d(t) is exactly the solution of (19) from
/// (d, ḋ, d̈, d⁽³⁾)(0), and δ(t) that of (17). Singular where |ξ₁| ≤ the free-fall threshold
/// (margin ξ₁) and where 1 + D_zᶻ ≤ the antipodal threshold (margin 1 + D_zᶻ). ξ₁ < 0 (thrust
/// reversed) is not singular and is applied as computed.
///
/// # Example
/// ```
/// use aerobat_control::{DynamicFeedback, DynamicGains};
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = DynamicFeedback::new(params, DynamicGains::default());
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::zeros());
/// let xi = law.initial_state(0.0, &x, &r);
/// let out = law.evaluate(0.0, &x, &xi, &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * 9.81, epsilon = 1e-12);
/// assert_relative_eq!(out.wrench.torque_body.norm(), 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicFeedbackOf<T: Real> {
    params: RigidBodyParamsOf<T>,
    gains: DynamicGains,
    thresholds: Thresholds,
    /// `thresholds` in `T`.
    limits: Limits<T>,
    initial_thrust: InitialThrust,
    /// Λᵢ's diagonals (x, y, z) for i = 0…3, cached from `gains`.
    lambda: [Vector3<T>; 4],
    /// λ_{δ,0}, λ_{δ,1}, cached from `gains`.
    twist: [T; 2],
}

/// The dynamic feedback in `f64`.
pub type DynamicFeedback = DynamicFeedbackOf<f64>;

impl<T: Real> DynamicFeedbackOf<T> {
    /// The dynamic feedback for the model `params` (the controller's own (m, Θ), which may
    /// differ from the plant's) with `gains`, default [`Thresholds`] and
    /// [`InitialThrust::Nominal`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: DynamicGains) -> Self {
        let p = gains.position();
        let lambda = core::array::from_fn(|i| {
            Vector3::new(
                T::from_f64(p[0].coefficients()[i]),
                T::from_f64(p[1].coefficients()[i]),
                T::from_f64(p[2].coefficients()[i]),
            )
        });
        let twist = gains.twist().coefficients().map(T::from_f64);
        let thresholds = Thresholds::default();
        Self {
            params: params.cast(),
            gains,
            thresholds,
            limits: thresholds.limits(),
            initial_thrust: InitialThrust::Nominal,
            lambda,
            twist,
        }
    }

    /// The same law with other singularity thresholds.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{DynamicFeedback, DynamicGains, Thresholds};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = DynamicFeedback::new(params, DynamicGains::default())
    ///     .with_thresholds(Thresholds::new(0.5, 1e-3, 1e-2)?);
    /// assert_eq!(law.thresholds().free_fall(), 0.5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_thresholds(mut self, thresholds: Thresholds) -> Self {
        self.thresholds = thresholds;
        self.limits = thresholds.limits();
        self
    }

    /// The same law with another choice of ξ(0).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{DynamicFeedback, DynamicGains, InitialThrust};
    /// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
    /// use nalgebra::{Vector2, Vector3};
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = DynamicFeedback::new(params, DynamicGains::default())
    ///     .with_initial_thrust(InitialThrust::Explicit(Vector2::new(12.0, 0.5)));
    /// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
    /// let xi = law.initial_state(0.0, &RigidBodyState::at_rest(Vector3::zeros()), &r);
    /// assert_eq!(xi, Vector2::new(12.0, 0.5));
    /// # Ok::<(), aerobat_core::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_initial_thrust(mut self, initial_thrust: InitialThrust) -> Self {
        self.initial_thrust = initial_thrust;
        self
    }

    /// The controller's model of the vehicle (in its scalar).
    #[must_use]
    pub fn params(&self) -> &RigidBodyParamsOf<T> {
        &self.params
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &DynamicGains {
        &self.gains
    }

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &Thresholds {
        &self.thresholds
    }

    /// The choice of ξ(0).
    #[must_use]
    pub fn initial_thrust(&self) -> &InitialThrust {
        &self.initial_thrust
    }
}

/// What the integral and estimating variant ([`crate::IntegralDynamicFeedback`]) changes in
/// the dynamic feedback's steps 1–3: the thrust scale k̂ and the additive acceleration â of the
/// model r̈ = g + â + k̂ R e₃ ξ₁, the gains on (d, ḋ, d̈, d⁽³⁾) and the integral terms of the
/// commanded d⁽⁴⁾ and δ̈. The plain law's [`Nominal`] has `AUGMENTED = false`, and then
/// [`DynamicFeedback::solve`] is the plain law, operation for operation.
pub(crate) trait DynamicTerms<T: Real> {
    /// `false` only for the plain law: k̂ = 1, â = 0 and no integral are not even computed.
    const AUGMENTED: bool;
    /// k̂ (1 for the plain law).
    fn thrust_scale(&self) -> T;
    /// g + â, world coordinates, m/s².
    fn gravity_world(&self, r: &ReferenceSampleOf<T>) -> Vector3<T>;
    /// Λ₀…Λ₃'s diagonals.
    fn lambda(&self) -> &[Vector3<T>; 4];
    /// The integral term −Λ₋₁q of the commanded d⁽⁴⁾ (zero for the plain law).
    fn position_integral_term(&self) -> Vector3<T>;
    /// The commanded δ̈ from δ and δ̇ (with its integral term).
    fn twist_command(&self, delta: T, rate: T) -> T;
}

/// The plain law's terms.
pub(crate) struct Nominal<'a, T: Real>(pub &'a DynamicFeedbackOf<T>);

impl<T: Real> DynamicTerms<T> for Nominal<'_, T> {
    const AUGMENTED: bool = false;
    #[inline(always)]
    fn thrust_scale(&self) -> T {
        T::one()
    }
    #[inline(always)]
    fn gravity_world(&self, r: &ReferenceSampleOf<T>) -> Vector3<T> {
        r.gravity_world
    }
    #[inline(always)]
    fn lambda(&self) -> &[Vector3<T>; 4] {
        &self.0.lambda
    }
    #[inline(always)]
    fn position_integral_term(&self) -> Vector3<T> {
        Vector3::zeros()
    }
    /// −(λ_{δ,0}δ + λ_{δ,1}δ̇), bit for bit [`crate::ScalarGains::command`].
    #[inline(always)]
    fn twist_command(&self, delta: T, rate: T) -> T {
        let [l0, l1] = self.0.twist;
        -(l0 * delta + l1 * rate)
    }
}

/// One solve of the dynamic feedback: the wrench, ξ̇₂, and what the integral variant integrates.
pub(crate) struct DynamicSolution<T: Real> {
    pub wrench: WrenchOf<T>,
    /// ξ̇₂ = u, m/s⁴.
    pub xi2_dot: T,
    pub diagnostics: DiagnosticsOf<T>,
    /// d = r − r_R, world, m.
    pub position_error_world: Vector3<T>,
    /// The body thrust axis R e₃ in world coordinates.
    pub thrust_axis_world: Vector3<T>,
}

impl<T: Real> DynamicFeedbackOf<T> {
    /// Steps 1–4 of the law with the model and gains of `terms` (input already checked finite).
    /// With k̂ ≠ 1 the law works with the estimated specific thrust σ = k̂ξ: d̈ = g + â + R e₃σ₁ −
    /// r̈_R, d⁽³⁾ = R(ω × e₃)σ₁ + R e₃σ₂ − r_R⁽³⁾, the inversion of r⁽⁴⁾ in σ, and ξ̇₂ = σ̇₂/k̂
    /// (equivalently: the law's model mass is m/k̂).
    #[inline(always)]
    pub(crate) fn solve<D: DynamicTerms<T>>(
        &self,
        x: &RigidBodyStateOf<T>,
        z: &Vector2<T>,
        r: &ReferenceSampleOf<T>,
        terms: &D,
    ) -> Result<DynamicSolution<T>, ControlError> {
        let attitude = AttitudeErrorOf::new(x, r, self.limits.antipodal)?;
        let xi1 = z.x;
        if !(xi1.abs() > self.limits.free_fall) {
            return Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                margin: xi1.to_f64(),
            });
        }
        let k = terms.thrust_scale();
        let sigma = if D::AUGMENTED { *z * k } else { *z };
        let (s1, s2) = (sigma.x, sigma.y);
        let rd = &r.position_derivatives;
        let rot = x.world_from_body.matrix();
        let w = &x.omega_body;
        let thrust_axis = rot.column(2).into_owned();
        // ω × e₃ = (ωʸ, −ωˣ, 0)
        let w_e3 = Vector3::new(w.y, -w.x, T::zero());
        let d0 = x.position_world - rd[0];
        let d1 = x.velocity_world - rd[1];
        // (20a), (20b)
        let d2 = terms.gravity_world(r) + thrust_axis * s1 - rd[2];
        let d3 = rot * (w_e3 * s1) + thrust_axis * s2 - rd[3];
        // (19)
        let lambda = terms.lambda();
        let mut d4 = -(lambda[3].component_mul(&d3)
            + lambda[2].component_mul(&d2)
            + lambda[1].component_mul(&d1)
            + lambda[0].component_mul(&d0));
        if D::AUGMENTED {
            d4 += terms.position_integral_term();
        }
        let snap = rd[4] + d4;
        let tt = attitude.tilt_twist();
        // (17)
        let delta = tt.twist();
        let delta_ddot = terms.twist_command(delta, attitude.twist_rate());
        let inv = invert(x, &attitude, &sigma, &snap, delta_ddot);
        let wrench = WrenchOf::new(
            self.params.mass() * xi1,
            torque_for(&self.params, w, &inv.angular_acceleration_body),
        );
        if !wrench.is_finite() {
            return Err(ControlError::NonFinite { what: "wrench" });
        }
        let xi2_dot = if D::AUGMENTED {
            inv.xi2_dot / k
        } else {
            inv.xi2_dot
        };
        if !xi2_dot.is_finite() {
            return Err(ControlError::NonFinite {
                what: "controller state derivative",
            });
        }
        let diagnostics = DiagnosticsOf {
            tilt_angle: attitude.tilt_angle(),
            twist_angle: delta,
            thrust_axis_alignment: attitude.thrust_axis_alignment(),
            free_fall_margin: xi1,
            singularity_margin: tt.margin(),
            position_error_reference: r.world_from_reference.inverse() * d0,
        };
        Ok(DynamicSolution {
            wrench,
            xi2_dot,
            diagnostics,
            position_error_world: d0,
            thrust_axis_world: thrust_axis,
        })
    }
}

impl<T: Real> Controller<T> for DynamicFeedbackOf<T> {
    type State = Vector2<T>;

    fn singularity_margin_meaning(&self) -> &'static str {
        "1 + D_zz (0 = body thrust axis antipodal to the reference)"
    }

    /// r_R⁽⁴⁾ in the snap command (19), ω̄_R and ω̄̇_R in the inversion: [`ReferenceOrder::Snap`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Snap
    }

    /// ξ(0) per [`InitialThrust`] (default: the reference's nominal f_R/m and ḟ_R/m at t₀).
    fn initial_state(
        &self,
        _t: T,
        _x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Vector2<T> {
        match self.initial_thrust {
            InitialThrust::Nominal => Vector2::new(r.specific_thrust[0], r.specific_thrust[1]),
            InitialThrust::Explicit(xi) => xi.map(T::from_f64),
        }
    }

    fn evaluate(
        &self,
        _t: T,
        x: &RigidBodyStateOf<T>,
        z: &Vector2<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Result<ControlOutput<Vector2<T>, T>, ControlError> {
        check_finite(x, z.as_slice(), r)?;
        let s = self.solve(x, z, r, &Nominal(self))?;
        Ok(ControlOutput {
            wrench: s.wrench,
            state_derivative: Vector2::new(z.y, s.xi2_dot),
            diagnostics: s.diagnostics,
        })
    }

    /// The exact update of the double integrator ξ̇₁ = ξ₂, ξ̇₂ = u with u held:
    /// ξ₁ ← ξ₁ + hξ₂ + h²u/2, ξ₂ ← ξ₂ + hu.
    fn advance_held(
        &self,
        z: &Vector2<T>,
        output: &ControlOutput<Vector2<T>, T>,
        h: T,
    ) -> Vector2<T> {
        let u = output.state_derivative.y;
        Vector2::new(z.x + h * z.y + T::from_f64(0.5) * h * h * u, z.y + h * u)
    }
}
