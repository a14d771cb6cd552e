//! The moving-frame quasi-static feedback of Konz & Rudolph §4.2: no controller state; the
//! position error in reference coordinates d̄ = R_Rᵀ(r − r_R) obeys 2nd-order linear dynamics
//! (21a) along the reference thrust axis ē_z and 4th-order dynamics (21b) along ē_x, ē_y, with
//! the thrust solved from the force balance (23) (the form of docs/derivation.md, which avoids errata 7 and 8).

use aerobat_core::{
    ControlError, ControlOutput, Controller, DiagnosticsOf, Real, ReferenceOrder,
    ReferenceSampleOf, RigidBodyParams, RigidBodyParamsOf, RigidBodyStateOf, Singularity, WrenchOf,
};
use nalgebra::{Rotation3, Vector2, Vector3};

use crate::gains::QuasiStaticGains;
use crate::inversion::{AttitudeErrorOf, Transport, check_finite, invert, torque_for};
use crate::thresholds::{Limits, Thresholds};

/// The quasi-static feedback (§4.2).
///
/// Each evaluation, in reference coordinates (transport R_Rᵀd⁽ⁿ⁾ = Σ_k C(n,k) M_k d̄⁽ⁿ⁻ᵏ⁾,
/// M₀ = I, M_{k+1} = hat(ω̄_R)M_k + Ṁ_k):
/// 1. d̄ = R_Rᵀd, d̄̇ = R_Rᵀḋ − ω̄_R × d̄ from the state;
/// 2. d̄̈ᶻ = −λ_{z,1}d̄̇ᶻ − λ_{z,0}d̄ᶻ (21a); the force balance R_Rᵀ(r̈_R − g) + R_Rᵀd̈ = D e₃ ξ₁
///    gives ξ₁ = f/m from its z-row (dividing by D_zᶻ) and d̄̈ˣ, d̄̈ʸ from its x, y rows;
/// 3. its derivative R_Rᵀr_R⁽³⁾ + R_Rᵀd⁽³⁾ = D[(ω × e₃)ξ₁ + e₃ξ₂] gives ξ₂ = ḟ/m and d̄⁽³⁾ˣʸ
///    the same way, with d̄⁽³⁾ᶻ from (21a) differentiated;
/// 4. d̄⁽⁴⁾ˣʸ from (21b), d̄⁽⁴⁾ᶻ from (21a) differentiated twice; the commanded
///    r⁽⁴⁾ = r_R⁽⁴⁾ + R_R Σ_k C(4,k) M_k d̄⁽⁴⁻ᵏ⁾ and δ̈ of (17) are inverted into ω̇
///    ([`invert`], whose ξ̇₂ is implied and not applied);
/// 5. f = mξ₁, τ = Θω̇ + ω × Θω (15), with the controller's own model (m, Θ).
///
/// Needs ω̄_R up to its third derivative (r_R⁽⁶⁾, erratum 10). Singular where |D_zᶻ| ≤ the
/// orthogonal threshold (margin D_zᶻ, the separatrix det M = m²D_zᶻ of (23)), where
/// 1 + D_zᶻ ≤ the antipodal threshold (margin 1 + D_zᶻ) and where the solved |ξ₁| ≤ the free-fall
/// threshold (margin ξ₁). Beyond the separatrix (D_zᶻ < 0) the solved thrust is negative: that
/// is the law (it converges upside down), and it is applied as computed.
///
/// # Example
/// ```
/// use aerobat_control::{QuasiStaticFeedback, QuasiStaticGains};
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = QuasiStaticFeedback::new(params, QuasiStaticGains::default());
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// // 0.1 m below the reference: (21a) asks for d̄̈ᶻ = λ_{z,0}·0.1 = 0.225 m/s² more.
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &(), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.225), epsilon = 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiStaticFeedbackOf<T: Real> {
    params: RigidBodyParamsOf<T>,
    gains: QuasiStaticGains,
    thresholds: Thresholds,
    /// `thresholds` in `T`.
    limits: Limits<T>,
    /// Lateral Λ̄_{o,i} diagonals (x, y) for i = 0…3, cached from `gains`.
    lambda_lateral: [Vector2<T>; 4],
    /// λ_{z,0}, λ_{z,1}, cached from `gains`.
    along: [T; 2],
    /// λ_{δ,0}, λ_{δ,1}, cached from `gains`.
    twist: [T; 2],
}

/// The quasi-static feedback in `f64`.
pub type QuasiStaticFeedback = QuasiStaticFeedbackOf<f64>;

impl<T: Real> QuasiStaticFeedbackOf<T> {
    /// The quasi-static feedback for the model `params` (the controller's own (m, Θ)) with
    /// `gains` and default [`Thresholds`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: QuasiStaticGains) -> Self {
        let l = gains.lateral();
        let lambda_lateral = core::array::from_fn(|i| {
            Vector2::new(
                T::from_f64(l[0].coefficients()[i]),
                T::from_f64(l[1].coefficients()[i]),
            )
        });
        let thresholds = Thresholds::default();
        Self {
            params: params.cast(),
            gains,
            thresholds,
            limits: thresholds.limits(),
            lambda_lateral,
            along: gains.along().coefficients().map(T::from_f64),
            twist: gains.twist().coefficients().map(T::from_f64),
        }
    }

    /// The same law with other singularity thresholds.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{QuasiStaticFeedback, QuasiStaticGains, Thresholds};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = QuasiStaticFeedback::new(params, QuasiStaticGains::default())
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

    /// The controller's model of the vehicle (in its scalar).
    #[must_use]
    pub fn params(&self) -> &RigidBodyParamsOf<T> {
        &self.params
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &QuasiStaticGains {
        &self.gains
    }

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &Thresholds {
        &self.thresholds
    }

    /// The thresholds in `T`.
    pub(crate) fn limits(&self) -> &Limits<T> {
        &self.limits
    }
}

/// The frame in which the quasi-static error dynamics are written: the moving reference frame
/// (R_R, ω̄_R) of §4.2, or the world frame (identity, ω = 0) of the inertial-frame baseline
/// ([`crate::InertialQuasiStatic`]). Everything the law needs about the frame is here, so that the
/// reference-frame law performs exactly the floating-point operations it did before the frame
/// became a parameter.
pub(crate) struct ErrorFrame<'a, T: Real> {
    /// World coordinates → frame coordinates (R_Rᵀ, or I).
    pub frame_from_world: Rotation3<T>,
    /// Frame coordinates → world coordinates (R_R, or I).
    pub world_from_frame: &'a Rotation3<T>,
    /// The frame's angular velocity in frame coordinates and its first three derivatives
    /// (ω̄_R …, or zeros).
    pub omega: &'a [Vector3<T>; 4],
    /// Body coordinates → frame coordinates (D = R_Rᵀ R, or R).
    pub frame_from_body: &'a Rotation3<T>,
    /// The body thrust axis in frame coordinates (D_z, or R_z): its z component divides the
    /// thrust solve.
    pub thrust_axis: Vector3<T>,
    /// The singular set reported when that z component is within the orthogonal threshold of 0
    /// (margin: the z component).
    pub thrust_solve: Singularity,
}

/// What one quasi-static solve yields besides the wrench, for the diagnostics.
pub(crate) struct QuasiStaticSolution<T: Real> {
    /// The commanded thrust and torque.
    pub wrench: WrenchOf<T>,
    /// ξ₁ = f/m, m/s² (m the model mass).
    pub xi1: T,
    /// The z component of the body thrust axis in frame coordinates.
    pub thrust_axis_z: T,
    /// The position error in frame coordinates, m.
    pub position_error_frame: Vector3<T>,
    /// The twist error δ of D = R_Rᵀ R, rad.
    pub twist: T,
}

impl<T: Real> QuasiStaticFeedbackOf<T> {
    /// Steps 1–5 of the law with the error dynamics written in `frame` (the input is already
    /// checked finite and `attitude` is D = R_Rᵀ R, used by the torsion feedback), with the model
    /// and gains of `terms`. With k̂ ≠ 1 the force balance is solved for the estimated specific
    /// thrust σ = k̂ξ (R_Rᵀ(r̈_R − g − â) + R_Rᵀd̈ = D e₃σ₁ and its derivative), the inversion is
    /// in σ, and the thrust is f = mσ₁/k̂.
    #[inline(always)]
    pub(crate) fn solve_in_frame<Q: QuasiStaticTerms<T>>(
        &self,
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
        attitude: &AttitudeErrorOf<T>,
        frame: &ErrorFrame<'_, T>,
        terms: &Q,
    ) -> Result<QuasiStaticSolution<T>, ControlError> {
        let tt = attitude.tilt_twist();
        let d_z = frame.thrust_axis;
        if !(d_z.z.abs() > self.limits.orthogonal) {
            return Err(ControlError::Singular {
                singularity: frame.thrust_solve,
                margin: d_z.z.to_f64(),
            });
        }
        let inv_dzz = T::one() / d_z.z;
        let rd = &r.position_derivatives;
        let omega = frame.omega;
        let reference_from_world = frame.frame_from_world;
        let lz = terms.along_feedback();
        let mut jet = [Vector3::zeros(); 5];
        // 1. d̄, d̄̇ from the state.
        jet[0] = reference_from_world * (x.position_world - rd[0]);
        let velocity_error = reference_from_world * (x.velocity_world - rd[1]);
        jet[1] = velocity_error - omega[0].cross(&jet[0]);
        // 2. (21a) and the force balance: R_Rᵀ(r̈_R − g) + d̄̈ + K₂ = D_z ξ₁.
        let dz2 = terms.along_command(jet[0].z, jet[1].z);
        let a2 = reference_from_world * (rd[2] - terms.gravity_world(r));
        let (mut transport, k2) = Transport::start(omega, &jet[0], &jet[1], &velocity_error);
        let sigma1 = (a2.z + dz2 + k2.z) * inv_dzz;
        let xi1 = if Q::AUGMENTED {
            sigma1 / terms.thrust_scale()
        } else {
            sigma1
        };
        if !xi1.is_finite() {
            return Err(ControlError::NonFinite {
                what: "specific thrust",
            });
        }
        if !(xi1.abs() > self.limits.free_fall) {
            return Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                margin: xi1.to_f64(),
            });
        }
        jet[2] = Vector3::new(
            d_z.x * sigma1 - a2.x - k2.x,
            d_z.y * sigma1 - a2.y - k2.y,
            dz2,
        );
        // 3. Its derivative: R_Rᵀr_R⁽³⁾ + d̄⁽³⁾ + K₃ = D(ω × e₃)ξ₁ + D_z ξ₂.
        let w = &x.omega_body;
        let u = frame.frame_from_body * Vector3::new(w.y, -w.x, T::zero());
        let mut dz3 = -(lz[1] * jet[2].z + lz[0] * jet[1].z);
        if Q::AUGMENTED {
            dz3 -= terms.along_integral() * jet[0].z;
        }
        let k3 = transport.second(&jet[2]);
        let a3 = reference_from_world * rd[3];
        let sigma2 = (a3.z + dz3 + k3.z - u.z * sigma1) * inv_dzz;
        jet[3] = Vector3::new(
            u.x * sigma1 + d_z.x * sigma2 - a3.x - k3.x,
            u.y * sigma1 + d_z.y * sigma2 - a3.y - k3.y,
            dz3,
        );
        // 4. (21b) laterally, (21a) differentiated twice along ē_z.
        let l = terms.lateral();
        let lateral = |i: usize| Vector2::new(jet[i].x, jet[i].y);
        let mut d4_lateral = -(l[3].component_mul(&lateral(3))
            + l[2].component_mul(&lateral(2))
            + l[1].component_mul(&lateral(1))
            + l[0].component_mul(&lateral(0)));
        let mut dz4 = -(lz[1] * jet[3].z + lz[0] * jet[2].z);
        if Q::AUGMENTED {
            d4_lateral += terms.lateral_integral_term();
            dz4 -= terms.along_integral() * jet[1].z;
        }
        jet[4] = Vector3::new(d4_lateral.x, d4_lateral.y, dz4);
        let snap = rd[4] + frame.world_from_frame * transport.fourth(&jet[3], &jet[4]);
        let delta = tt.twist();
        let delta_ddot = terms.twist_command(delta, attitude.twist_rate());
        let inv = invert(
            x,
            attitude,
            &Vector2::new(sigma1, sigma2),
            &snap,
            delta_ddot,
        );
        // 5.
        let wrench = WrenchOf::new(
            self.params.mass() * xi1,
            torque_for(&self.params, w, &inv.angular_acceleration_body),
        );
        if !wrench.is_finite() {
            return Err(ControlError::NonFinite { what: "wrench" });
        }
        Ok(QuasiStaticSolution {
            wrench,
            xi1,
            thrust_axis_z: d_z.z,
            position_error_frame: jet[0],
            twist: delta,
        })
    }
}

/// What the integral and estimating variant ([`crate::IntegralQuasiStaticFeedback`]) changes in
/// the quasi-static solve: the thrust scale k̂ and additive acceleration â of the model, the
/// gains and the integral terms. The plain law's [`Nominal`] has `AUGMENTED = false`, and then
/// the solve is the plain law, operation for operation.
pub(crate) trait QuasiStaticTerms<T: Real> {
    /// `false` only for the plain law.
    const AUGMENTED: bool;
    /// k̂.
    fn thrust_scale(&self) -> T;
    /// g + â, world coordinates, m/s².
    fn gravity_world(&self, r: &ReferenceSampleOf<T>) -> Vector3<T>;
    /// The gains on (d̄ᶻ, d̄̇ᶻ) of (21a).
    fn along_feedback(&self) -> [T; 2];
    /// The commanded d̄̈ᶻ from d̄ᶻ, d̄̇ᶻ (with the integral term).
    fn along_command(&self, d: T, rate: T) -> T;
    /// λ₋₁ of (21a) (used only when `AUGMENTED`).
    fn along_integral(&self) -> T;
    /// Λ̄_{o,0…3}'s diagonals (x, y).
    fn lateral(&self) -> &[Vector2<T>; 4];
    /// The integral term −Λ̄₋₁q̄ˣʸ of the commanded d̄⁽⁴⁾ˣʸ.
    fn lateral_integral_term(&self) -> Vector2<T>;
    /// The commanded δ̈ from δ and δ̇.
    fn twist_command(&self, delta: T, rate: T) -> T;
}

/// The plain law's terms.
pub(crate) struct Nominal<'a, T: Real>(pub &'a QuasiStaticFeedbackOf<T>);

impl<T: Real> QuasiStaticTerms<T> for Nominal<'_, T> {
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
    fn along_feedback(&self) -> [T; 2] {
        self.0.along
    }
    /// −(λ_{z,0}d + λ_{z,1}ḋ), bit for bit [`crate::ScalarGains::command`].
    #[inline(always)]
    fn along_command(&self, d: T, rate: T) -> T {
        let [l0, l1] = self.0.along;
        -(l0 * d + l1 * rate)
    }
    #[inline(always)]
    fn along_integral(&self) -> T {
        T::zero()
    }
    #[inline(always)]
    fn lateral(&self) -> &[Vector2<T>; 4] {
        &self.0.lambda_lateral
    }
    #[inline(always)]
    fn lateral_integral_term(&self) -> Vector2<T> {
        Vector2::zeros()
    }
    /// −(λ_{δ,0}δ + λ_{δ,1}δ̇), bit for bit [`crate::ScalarGains::command`].
    #[inline(always)]
    fn twist_command(&self, delta: T, rate: T) -> T {
        let [l0, l1] = self.0.twist;
        -(l0 * delta + l1 * rate)
    }
}

impl<T: Real> Controller<T> for QuasiStaticFeedbackOf<T> {
    type State = ();

    fn singularity_margin_meaning(&self) -> &'static str {
        "D_zz (0 = body thrust axis orthogonal to the reference)"
    }

    /// ω̄_R to its third derivative in the transport terms: [`ReferenceOrder::Full`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Full
    }

    /// The singularity margin D_zᶻ changes sign where the thrust axis passes orthogonal to ē_z.
    fn signed_singular_set(&self) -> Option<Singularity> {
        Some(Singularity::OrthogonalThrust)
    }

    fn initial_state(&self, _t: T, _x: &RigidBodyStateOf<T>, _r: &ReferenceSampleOf<T>) {}

    fn evaluate(
        &self,
        _t: T,
        x: &RigidBodyStateOf<T>,
        _z: &(),
        r: &ReferenceSampleOf<T>,
    ) -> Result<ControlOutput<(), T>, ControlError> {
        // The transport terms need ω̄_R to its third derivative (r_R⁽⁶⁾).
        if r.order < ReferenceOrder::Full {
            return Err(ControlError::ReferenceOrder {
                needed: ReferenceOrder::Full,
                provided: r.order,
            });
        }
        check_finite(x, &[], r)?;
        let attitude = AttitudeErrorOf::new(x, r, self.limits.antipodal)?;
        let frame = ErrorFrame {
            frame_from_world: r.world_from_reference.inverse(),
            world_from_frame: &r.world_from_reference,
            omega: &r.omega_derivatives,
            frame_from_body: attitude.reference_from_body(),
            thrust_axis: attitude.tilt_twist().thrust_axis(),
            thrust_solve: Singularity::OrthogonalThrust,
        };
        let s = self.solve_in_frame(x, r, &attitude, &frame, &Nominal(self))?;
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
            state_derivative: (),
            diagnostics,
        })
    }
}
