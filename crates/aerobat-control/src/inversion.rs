//! What both moving-frame feedbacks share: the attitude error D = R_Rᵀ R with its tilt–twist
//! decomposition and rates ([`AttitudeError`]), the inversion of a commanded r⁽⁴⁾ and δ̈ into
//! the body angular acceleration ω̇ and ξ̇₂ = f̈/m ([`invert`]; docs/derivation.md, "The
//! inversion both laws share"), the static feedback (15) τ = Θω̇ + ω × Θω, and the transport of
//! derivatives between the world and the moving reference frame
//! (R_Rᵀ d⁽ⁿ⁾ = Σ C(n,k) M_k d̄⁽ⁿ⁻ᵏ⁾, `Transport`).

use aerobat_core::{
    ControlError, FiniteCheck, ReferenceSampleOf, RigidBodyParamsOf, RigidBodyStateOf, Singularity,
};
use aerobat_so3::{Real, So3Error, TiltTwistOf};
use nalgebra::{Rotation3, Vector2, Vector3};

/// The attitude error D = R_Rᵀ R of a state against a reference sample, its tilt–twist
/// decomposition D = P·Δ, and the angular velocities the inversion needs, all in body
/// coordinates, in the scalar `T` ([`AttitudeError`] is the `f64` one).
///
/// # Example
/// ```
/// use aerobat_control::AttitudeError;
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use aerobat_so3::rot_z;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let mut x = RigidBodyState::at_rest(Vector3::zeros());
/// x.world_from_body = rot_z(0.5);
/// x.omega_body = Vector3::new(0.0, 0.0, 0.2);
/// let e = AttitudeError::new(&x, &r, 1e-6)?;
/// assert_relative_eq!(e.tilt_twist().twist(), 0.5, epsilon = 1e-15);
/// assert_relative_eq!(e.twist_rate(), 0.2, epsilon = 1e-15);
/// # Ok::<(), aerobat_core::ControlError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeErrorOf<T: Real> {
    reference_from_body: Rotation3<T>,
    tilt_twist: TiltTwistOf<T>,
    omega_reference_body: Vector3<T>,
    omega_reference_dot_body: Vector3<T>,
    omega_error_body: Vector3<T>,
    twist_rate: T,
}

/// The attitude error in `f64`.
pub type AttitudeError = AttitudeErrorOf<f64>;

impl<T: Real> AttitudeErrorOf<T> {
    /// Computes D = R_Rᵀ R, its decomposition, ω_D = ω − Dᵀω̄_R (14) and δ̇.
    ///
    /// Fails with `ControlError::Singular { singularity: AntipodalThrust, margin: 1 + D_zᶻ }`
    /// when 1 + D_zᶻ ≤ `min_margin`, and with `ControlError::NonFinite` on non-finite input.
    #[inline(always)]
    pub fn new(
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
        min_margin: T,
    ) -> Result<Self, ControlError> {
        let d = r.world_from_reference.inverse() * x.world_from_body;
        let tilt_twist =
            TiltTwistOf::from_rotation_with_margin(&d, min_margin).map_err(|e| match e {
                So3Error::Singular { margin } => ControlError::Singular {
                    singularity: Singularity::AntipodalThrust,
                    margin,
                },
                So3Error::NonFinite { .. } => ControlError::NonFinite {
                    what: "attitude error",
                },
            })?;
        let dt = d.inverse();
        let omega_reference_body = dt * r.omega_derivatives[0];
        let omega_reference_dot_body = dt * r.omega_derivatives[1];
        let omega_error_body = x.omega_body - omega_reference_body;
        let m = d.matrix();
        // δ̇ = ω_Dᶻ − (D_zˣ ω_Pˣ + D_zʸ ω_Pʸ)/(1 + D_zᶻ) with (ω_Pˣ, ω_Pʸ) = Rz₂(δ)(ω_Dˣ, ω_Dʸ)
        // (docs/derivation.md, (10)–(12)). Since (D_zˣ, D_zʸ)·Rz₂(δ) = −(D₂₀, D₂₁) (the last row of D = P·Δ),
        // δ̇ = ω_Dᶻ + (D₂₀ ω_Dˣ + D₂₁ ω_Dʸ)/(1 + D_zᶻ), with no trigonometry.
        let twist_rate = omega_error_body.z
            + tilt_twist.inv_margin()
                * (m[(2, 0)] * omega_error_body.x + m[(2, 1)] * omega_error_body.y);
        Ok(Self {
            reference_from_body: d,
            tilt_twist,
            omega_reference_body,
            omega_reference_dot_body,
            omega_error_body,
            twist_rate,
        })
    }

    /// D = R_Rᵀ R: body coordinates → reference coordinates.
    #[must_use]
    #[inline]
    pub fn reference_from_body(&self) -> &Rotation3<T> {
        &self.reference_from_body
    }

    /// The tilt–twist decomposition of D.
    #[must_use]
    #[inline]
    pub fn tilt_twist(&self) -> &TiltTwistOf<T> {
        &self.tilt_twist
    }

    /// Dᵀω̄_R: the reference angular velocity in body coordinates, rad/s.
    #[must_use]
    #[inline]
    pub fn omega_reference_body(&self) -> &Vector3<T> {
        &self.omega_reference_body
    }

    /// ω_D = ω − Dᵀω̄_R (14), body coordinates, rad/s.
    #[must_use]
    #[inline]
    pub fn omega_error_body(&self) -> &Vector3<T> {
        &self.omega_error_body
    }

    /// δ̇, rad/s.
    #[must_use]
    #[inline]
    pub fn twist_rate(&self) -> T {
        self.twist_rate
    }

    /// D_zᶻ = ⟨ē_z, e_z⟩.
    #[must_use]
    #[inline]
    pub fn thrust_axis_alignment(&self) -> T {
        self.reference_from_body.matrix()[(2, 2)]
    }

    /// The tilt error α = ∠(ē_z, e_z) ∈ [0, π), rad ([`aerobat_so3::tilt_angle`] of D).
    #[must_use]
    #[inline]
    pub fn tilt_angle(&self) -> T {
        aerobat_so3::tilt_angle(&self.reference_from_body)
    }
}

/// Checks the inputs of a law for NaN and ∞ (the state, the controller state `z` and the
/// reference sample), naming the first offending one. The fast path is one branch-free
/// [`FiniteCheck`] over everything.
#[inline(always)]
pub(crate) fn check_finite<T: Real>(
    x: &RigidBodyStateOf<T>,
    z: &[T],
    r: &ReferenceSampleOf<T>,
) -> Result<(), ControlError> {
    let mut check = FiniteCheck::new();
    check
        .vector(&x.position_world)
        .vector(&x.velocity_world)
        .vector(x.world_from_body.matrix())
        .vector(&x.omega_body)
        .slice(z);
    if check.all_finite() && r.is_finite() {
        return Ok(());
    }
    // Slow path: say which input it was.
    Err(ControlError::NonFinite {
        what: if !FiniteCheck::new()
            .vector(&x.position_world)
            .vector(&x.velocity_world)
            .vector(x.world_from_body.matrix())
            .vector(&x.omega_body)
            .all_finite()
        {
            "rigid-body state"
        } else if !z.iter().all(|v| v.is_finite()) {
            "controller state"
        } else {
            "reference"
        },
    })
}

/// The result of [`invert`]: the body angular acceleration and ξ̇₂ = f̈/m that realize a
/// commanded r⁽⁴⁾ and δ̈, in the scalar `T` ([`Inversion`] is the `f64` one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InversionOf<T: Real> {
    /// ω̇ in body coordinates, rad/s².
    pub angular_acceleration_body: Vector3<T>,
    /// ξ̇₂ = f̈/m, m/s⁴ (the dynamic feedback's input u; implied and unused by the quasi-static
    /// feedback).
    pub xi2_dot: T,
}

/// The inversion's result in `f64`.
pub type Inversion = InversionOf<f64>;

/// The inversion shared by both moving-frame feedbacks: given the specific thrust
/// ξ = (ξ₁, ξ₂) = (f/m, ḟ/m), a commanded snap r⁽⁴⁾ (world, m/s⁴) and a commanded twist
/// acceleration δ̈ (rad/s²), returns the ω̇ and ξ̇₂ that realize them.
///
/// From r⁽⁴⁾ = R[ω × (ω × e₃)ξ₁ + (ω̇ × e₃)ξ₁ + 2(ω × e₃)ξ₂ + e₃ξ̇₂], with
/// a = Rᵀr⁽⁴⁾ − ω × (ω × e₃)ξ₁ − 2(ω × e₃)ξ₂: ω̇ʸ = aˣ/ξ₁, ω̇ˣ = −aʸ/ξ₁, ξ̇₂ = aᶻ. With b = Dᵀē_z
/// (the last row of D) and k = 1/(1 + D_zᶻ), differentiating δ̇ = ω_Dᶻ + k(bˣω_Dˣ + bʸω_Dʸ)
/// with ḃ = b × ω_D gives
/// δ̈ = ω̇_Dᶻ + k(bˣω̇_Dˣ + bʸω̇_Dʸ) − k ḃᶻ δ̇, where ω̇_D = ω̇ + ω × (Dᵀω̄_R) − Dᵀω̄̇_R;
/// its coefficient of ω̇ᶻ is 1, which fixes ω̇ᶻ.
///
/// Precondition: ξ₁ ≠ 0 (callers check free fall first); otherwise the result is not finite.
/// Does not allocate or panic.
///
/// # Example
/// ```
/// use aerobat_control::{AttitudeError, invert};
/// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::{Vector2, Vector3};
/// // Hovering level: a snap along world x needs pitch acceleration ω̇ʸ = r⁽⁴⁾ˣ/ξ₁.
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::zeros());
/// let e = AttitudeError::new(&x, &r, 1e-6)?;
/// let inv = invert(&x, &e, &Vector2::new(9.81, 0.0), &Vector3::new(1.0, 0.0, 0.5), 0.0);
/// assert_relative_eq!(inv.angular_acceleration_body, Vector3::new(0.0, 1.0 / 9.81, 0.0), epsilon = 1e-15);
/// assert_relative_eq!(inv.xi2_dot, 0.5);
/// # Ok::<(), aerobat_core::ControlError>(())
/// ```
#[must_use]
#[inline(always)]
pub fn invert<T: Real>(
    x: &RigidBodyStateOf<T>,
    attitude: &AttitudeErrorOf<T>,
    xi: &Vector2<T>,
    snap_world: &Vector3<T>,
    twist_acceleration: T,
) -> InversionOf<T> {
    let w = &x.omega_body;
    let (xi1, xi2) = (xi.x, xi.y);
    // ω × e₃ = (ωʸ, −ωˣ, 0)
    let w_e3 = Vector3::new(w.y, -w.x, T::zero());
    let a = x.world_from_body.inverse() * snap_world
        - w.cross(&w_e3) * xi1
        - w_e3 * (T::from_f64(2.0) * xi2);
    let inv_xi1 = T::one() / xi1;
    let wdot_x = -a.y * inv_xi1;
    let wdot_y = a.x * inv_xi1;
    // ω̇_D = ω̇ + c with c = ω × (Dᵀω̄_R) − Dᵀω̄̇_R.
    let c = w.cross(&attitude.omega_reference_body) - attitude.omega_reference_dot_body;
    let m = attitude.reference_from_body.matrix();
    let (bx, by) = (m[(2, 0)], m[(2, 1)]);
    let k = attitude.tilt_twist.inv_margin();
    let wd = &attitude.omega_error_body;
    let bz_dot = bx * wd.y - by * wd.x;
    let wd_dot_x = wdot_x + c.x;
    let wd_dot_y = wdot_y + c.y;
    let wd_dot_z =
        twist_acceleration - k * (bx * wd_dot_x + by * wd_dot_y) + k * bz_dot * attitude.twist_rate;
    InversionOf {
        angular_acceleration_body: Vector3::new(wdot_x, wdot_y, wd_dot_z - c.z),
        xi2_dot: a.z,
    }
}

/// The torque of the static feedback (15): τ = Θω̇ + ω × Θω (body coordinates, N·m).
///
/// # Example
/// ```
/// use aerobat_control::torque_for;
/// use aerobat_core::RigidBodyParams;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let p = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let tau = torque_for(&p, &Vector3::zeros(), &Vector3::new(1.0, 0.0, 0.0));
/// assert_relative_eq!(tau, Vector3::new(0.005, 0.0, 0.0));
/// # Ok::<(), aerobat_core::ParamError>(())
/// ```
#[must_use]
#[inline]
pub fn torque_for<T: Real>(
    params: &RigidBodyParamsOf<T>,
    omega_body: &Vector3<T>,
    angular_acceleration_body: &Vector3<T>,
) -> Vector3<T> {
    params.inertia_times(angular_acceleration_body)
        + omega_body.cross(&params.inertia_times(omega_body))
}

/// The transport of derivatives from the moving reference frame to the world, order by order:
/// with d = R_R d̄ and the jet (d̄, d̄̇, …) known up to some order, the reference coordinates of
/// the world derivatives R_Rᵀ d⁽ⁿ⁾ = Tⁿ d̄ = Σ_k C(n,k) M_k d̄⁽ⁿ⁻ᵏ⁾ (n = 2, 3, 4), where
/// T = d/dt + ω̄_R × is the transport operator and `omega` = (ω̄_R, ω̄̇_R, ω̄̈_R, ω̄⃛_R).
///
/// One application of T maps a jet (v, v̇, …) to (Tv)⁽ʲ⁾ = v⁽ʲ⁺¹⁾ + Σᵢ C(j,i) ω̄⁽ⁱ⁾ × v⁽ʲ⁻ⁱ⁾. The
/// quasi-static law learns d̄⁽ⁿ⁾ only after it knows Tⁿd̄ − d̄⁽ⁿ⁾ (the force balance of each
/// order solves for it), so the jets A = Td̄, B = T²d̄, C = T³d̄ are kept as partial sums and
/// completed as each d̄⁽ⁿ⁾ arrives: every cross product is formed once, 20 in all for the three
/// orders against 34 for three separate applications of Tⁿ.
pub(crate) struct Transport<'a, T: Real> {
    omega: &'a [Vector3<T>; 4],
    /// d̄, d̄̇, d̄̈.
    u: [Vector3<T>; 3],
    /// A⁽⁰⁾ = (Td̄)⁽⁰⁾, complete.
    a0: Vector3<T>,
    /// A⁽¹⁾ without d̄̈, then complete.
    a1: Vector3<T>,
    /// A⁽²⁾ without d̄⁽³⁾.
    a2_partial: Vector3<T>,
    /// ω̄ × A⁽⁰⁾.
    w0_a0: Vector3<T>,
    /// B⁽⁰⁾ = (T²d̄)⁽⁰⁾, complete.
    b0: Vector3<T>,
    /// B⁽¹⁾ without d̄⁽³⁾.
    b1_partial: Vector3<T>,
    /// C⁽⁰⁾ = (T³d̄)⁽⁰⁾ without d̄⁽³⁾.
    c0_partial: Vector3<T>,
}

impl<'a, T: Real> Transport<'a, T> {
    /// Starts from d̄, d̄̇ and Td̄ = d̄̇ + ω̄_R × d̄ (= R_Rᵀḋ, which the caller has); returns the
    /// transport and T²d̄ − d̄̈ (what the second-order force balance needs besides d̄̈).
    #[inline(always)]
    pub(crate) fn start(
        omega: &'a [Vector3<T>; 4],
        u0: &Vector3<T>,
        u1: &Vector3<T>,
        a0: &Vector3<T>,
    ) -> (Self, Vector3<T>) {
        let [w0, w1, ..] = omega;
        let a0 = *a0;
        let a1_partial = w0.cross(u1) + w1.cross(u0);
        let w0_a0 = w0.cross(&a0);
        let t2_partial = a1_partial + w0_a0;
        let transport = Self {
            omega,
            u: [*u0, *u1, Vector3::zeros()],
            a0,
            a1: a1_partial,
            a2_partial: Vector3::zeros(),
            w0_a0,
            b0: Vector3::zeros(),
            b1_partial: Vector3::zeros(),
            c0_partial: Vector3::zeros(),
        };
        (transport, t2_partial)
    }

    /// Adds d̄̈; returns T³d̄ − d̄⁽³⁾.
    #[inline(always)]
    pub(crate) fn second(&mut self, u2: &Vector3<T>) -> Vector3<T> {
        let [w0, w1, w2, _] = self.omega;
        let [u0, u1, _] = self.u;
        self.u[2] = *u2;
        self.a1 += u2;
        self.b0 = self.a1 + self.w0_a0;
        self.a2_partial = w0.cross(u2) + w1.cross(&u1) * T::from_f64(2.0) + w2.cross(&u0);
        self.b1_partial = self.a2_partial + w0.cross(&self.a1) + w1.cross(&self.a0);
        self.c0_partial = self.b1_partial + w0.cross(&self.b0);
        self.c0_partial
    }

    /// With d̄⁽³⁾ and d̄⁽⁴⁾, returns T⁴d̄ = R_Rᵀ d⁽⁴⁾.
    #[inline(always)]
    pub(crate) fn fourth(&self, u3: &Vector3<T>, u4: &Vector3<T>) -> Vector3<T> {
        let [w0, w1, w2, w3] = self.omega;
        let [u0, u1, u2] = &self.u;
        let a2 = self.a2_partial + u3;
        let b1 = self.b1_partial + u3;
        let c0 = self.c0_partial + u3;
        let a3 = u4
            + w0.cross(u3)
            + w1.cross(u2) * T::from_f64(3.0)
            + w2.cross(u1) * T::from_f64(3.0)
            + w3.cross(u0);
        let b2 = a3 + w0.cross(&a2) + w1.cross(&self.a1) * T::from_f64(2.0) + w2.cross(&self.a0);
        let c1 = b2 + w0.cross(&b1) + w1.cross(&self.b0);
        c1 + w0.cross(&c0)
    }
}

#[cfg(test)]
mod tests;
