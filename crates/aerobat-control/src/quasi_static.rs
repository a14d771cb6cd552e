//! The moving-frame quasi-static feedback of Konz & Rudolph §4.2: no controller state; the
//! position error in reference coordinates d̄ = R_Rᵀ(r − r_R) obeys 2nd-order linear dynamics
//! (21a) along the reference thrust axis ē_z and 4th-order dynamics (21b) along ē_x, ē_y, with
//! the thrust solved from the force balance (23) (the form of docs/derivation.md, which avoids errata 7 and 8).

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity, Wrench,
};
use nalgebra::{Rotation3, Vector2, Vector3};

use crate::gains::QuasiStaticGains;
use crate::inversion::{AttitudeError, Transport, check_finite, invert, torque_for};
use crate::thresholds::Thresholds;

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
pub struct QuasiStaticFeedback {
    params: RigidBodyParams,
    gains: QuasiStaticGains,
    thresholds: Thresholds,
    /// Lateral Λ̄_{o,i} diagonals (x, y) for i = 0…3, cached from `gains`.
    lambda_lateral: [Vector2<f64>; 4],
}

impl QuasiStaticFeedback {
    /// The quasi-static feedback for the model `params` (the controller's own (m, Θ)) with
    /// `gains` and default [`Thresholds`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: QuasiStaticGains) -> Self {
        let l = gains.lateral();
        let lambda_lateral =
            core::array::from_fn(|i| Vector2::new(l[0].coefficients()[i], l[1].coefficients()[i]));
        Self {
            params,
            gains,
            thresholds: Thresholds::default(),
            lambda_lateral,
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
        self
    }

    /// The controller's model of the vehicle.
    #[must_use]
    pub fn params(&self) -> &RigidBodyParams {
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
}

/// The frame in which the quasi-static error dynamics are written: the moving reference frame
/// (R_R, ω̄_R) of §4.2, or the world frame (identity, ω = 0) of the inertial-frame baseline
/// ([`crate::InertialQuasiStatic`]). Everything the law needs about the frame is here, so that the
/// reference-frame law performs exactly the floating-point operations it did before the frame
/// became a parameter.
pub(crate) struct ErrorFrame<'a> {
    /// World coordinates → frame coordinates (R_Rᵀ, or I).
    pub frame_from_world: Rotation3<f64>,
    /// Frame coordinates → world coordinates (R_R, or I).
    pub world_from_frame: &'a Rotation3<f64>,
    /// The frame's angular velocity in frame coordinates and its first three derivatives
    /// (ω̄_R …, or zeros).
    pub omega: &'a [Vector3<f64>; 4],
    /// Body coordinates → frame coordinates (D = R_Rᵀ R, or R).
    pub frame_from_body: &'a Rotation3<f64>,
    /// The body thrust axis in frame coordinates (D_z, or R_z): its z component divides the
    /// thrust solve.
    pub thrust_axis: Vector3<f64>,
    /// The singular set reported when that z component is within the orthogonal threshold of 0
    /// (margin: the z component).
    pub thrust_solve: Singularity,
}

/// What one quasi-static solve yields besides the wrench, for the diagnostics.
pub(crate) struct QuasiStaticSolution {
    /// The commanded thrust and torque.
    pub wrench: Wrench,
    /// ξ₁ = f/m, m/s² (m the model mass).
    pub xi1: f64,
    /// The z component of the body thrust axis in frame coordinates.
    pub thrust_axis_z: f64,
    /// The position error in frame coordinates, m.
    pub position_error_frame: Vector3<f64>,
    /// The twist error δ of D = R_Rᵀ R, rad.
    pub twist: f64,
}

impl QuasiStaticFeedback {
    /// Steps 1–5 of the law with the error dynamics written in `frame` (the input is already
    /// checked finite and `attitude` is D = R_Rᵀ R, used by the torsion feedback), with the model
    /// and gains of `terms`. With k̂ ≠ 1 the force balance is solved for the estimated specific
    /// thrust σ = k̂ξ (R_Rᵀ(r̈_R − g − â) + R_Rᵀd̈ = D e₃σ₁ and its derivative), the inversion is
    /// in σ, and the thrust is f = mσ₁/k̂.
    #[inline(always)]
    pub(crate) fn solve_in_frame<T: QuasiStaticTerms>(
        &self,
        x: &RigidBodyState,
        r: &ReferenceSample,
        attitude: &AttitudeError,
        frame: &ErrorFrame<'_>,
        terms: &T,
    ) -> Result<QuasiStaticSolution, ControlError> {
        let tt = attitude.tilt_twist();
        let d_z = frame.thrust_axis;
        if !(d_z.z.abs() > self.thresholds.orthogonal()) {
            return Err(ControlError::Singular {
                singularity: frame.thrust_solve,
                margin: d_z.z,
            });
        }
        let inv_dzz = 1.0 / d_z.z;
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
        let xi1 = if T::AUGMENTED {
            sigma1 / terms.thrust_scale()
        } else {
            sigma1
        };
        if !xi1.is_finite() {
            return Err(ControlError::NonFinite {
                what: "specific thrust",
            });
        }
        if !(xi1.abs() > self.thresholds.free_fall()) {
            return Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                margin: xi1,
            });
        }
        jet[2] = Vector3::new(
            d_z.x * sigma1 - a2.x - k2.x,
            d_z.y * sigma1 - a2.y - k2.y,
            dz2,
        );
        // 3. Its derivative: R_Rᵀr_R⁽³⁾ + d̄⁽³⁾ + K₃ = D(ω × e₃)ξ₁ + D_z ξ₂.
        let w = &x.omega_body;
        let u = frame.frame_from_body * Vector3::new(w.y, -w.x, 0.0);
        let mut dz3 = -(lz[1] * jet[2].z + lz[0] * jet[1].z);
        if T::AUGMENTED {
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
        if T::AUGMENTED {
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
        let wrench = Wrench::new(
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
pub(crate) trait QuasiStaticTerms {
    /// `false` only for the plain law.
    const AUGMENTED: bool;
    /// k̂.
    fn thrust_scale(&self) -> f64;
    /// g + â, world coordinates, m/s².
    fn gravity_world(&self, r: &ReferenceSample) -> Vector3<f64>;
    /// The gains on (d̄ᶻ, d̄̇ᶻ) of (21a).
    fn along_feedback(&self) -> [f64; 2];
    /// The commanded d̄̈ᶻ from d̄ᶻ, d̄̇ᶻ (with the integral term).
    fn along_command(&self, d: f64, rate: f64) -> f64;
    /// λ₋₁ of (21a) (used only when `AUGMENTED`).
    fn along_integral(&self) -> f64;
    /// Λ̄_{o,0…3}'s diagonals (x, y).
    fn lateral(&self) -> &[Vector2<f64>; 4];
    /// The integral term −Λ̄₋₁q̄ˣʸ of the commanded d̄⁽⁴⁾ˣʸ.
    fn lateral_integral_term(&self) -> Vector2<f64>;
    /// The commanded δ̈ from δ and δ̇.
    fn twist_command(&self, delta: f64, rate: f64) -> f64;
}

/// The plain law's terms.
pub(crate) struct Nominal<'a>(pub &'a QuasiStaticFeedback);

impl QuasiStaticTerms for Nominal<'_> {
    const AUGMENTED: bool = false;
    #[inline(always)]
    fn thrust_scale(&self) -> f64 {
        1.0
    }
    #[inline(always)]
    fn gravity_world(&self, r: &ReferenceSample) -> Vector3<f64> {
        r.gravity_world
    }
    #[inline(always)]
    fn along_feedback(&self) -> [f64; 2] {
        *self.0.gains.along().coefficients()
    }
    #[inline(always)]
    fn along_command(&self, d: f64, rate: f64) -> f64 {
        self.0.gains.along().command(&[d, rate])
    }
    #[inline(always)]
    fn along_integral(&self) -> f64 {
        0.0
    }
    #[inline(always)]
    fn lateral(&self) -> &[Vector2<f64>; 4] {
        &self.0.lambda_lateral
    }
    #[inline(always)]
    fn lateral_integral_term(&self) -> Vector2<f64> {
        Vector2::zeros()
    }
    #[inline(always)]
    fn twist_command(&self, delta: f64, rate: f64) -> f64 {
        self.0.gains.twist().command(&[delta, rate])
    }
}

impl Controller for QuasiStaticFeedback {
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

    fn initial_state(&self, _t: f64, _x: &RigidBodyState, _r: &ReferenceSample) {}

    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        _z: &(),
        r: &ReferenceSample,
    ) -> Result<ControlOutput<()>, ControlError> {
        // The transport terms need ω̄_R to its third derivative (r_R⁽⁶⁾).
        if r.order < ReferenceOrder::Full {
            return Err(ControlError::ReferenceOrder {
                needed: ReferenceOrder::Full,
                provided: r.order,
            });
        }
        check_finite(x, &[], r)?;
        let attitude = AttitudeError::new(x, r, self.thresholds.antipodal())?;
        let frame = ErrorFrame {
            frame_from_world: r.world_from_reference.inverse(),
            world_from_frame: &r.world_from_reference,
            omega: &r.omega_derivatives,
            frame_from_body: attitude.reference_from_body(),
            thrust_axis: attitude.tilt_twist().thrust_axis(),
            thrust_solve: Singularity::OrthogonalThrust,
        };
        let s = self.solve_in_frame(x, r, &attitude, &frame, &Nominal(self))?;
        let diagnostics = Diagnostics {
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
