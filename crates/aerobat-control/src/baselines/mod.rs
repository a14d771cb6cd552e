//! The baseline controllers the moving-frame feedbacks are compared against, on the same
//! [`Controller`](crate::Controller) seam: Lee, Leok & McClamroch's geometric tracking on SE(3)
//! ([`LeeController`]), the inertial-frame quasi-static feedback linearization of Fritsch et al.
//! ([`InertialQuasiStatic`]) and a ZYX Euler-angle cascade ([`EulerCascade`]); their singularity
//! thresholds ([`BaselineThresholds`]) and the derivative jets they share (desired force,
//! normalization, heading).
//!
//! Default tuning, chosen for a bandwidth comparable to the moving-frame defaults (every pole at
//! [`crate::DEFAULT_POLE`] = −1.5 rad/s): the translational loops of Lee and of the Euler cascade
//! are 2nd order, ë + k_v ė + k_x e = 0 near hover, with a double pole at −1.5 rad/s
//! (k_x = 2.25 s⁻², k_v = 3 s⁻¹, mass-normalized), i.e. the same dominant time constant
//! 1/1.5 s; their attitude loops are 10× faster, a double pole at [`DEFAULT_ATTITUDE_POLE`] =
//! −15 rad/s (ω_n = 15 rad/s, damping 1: k_R = 225 s⁻², k_ω = 30 s⁻¹, inertia-normalized), the
//! usual time-scale separation of a cascade (linearized, the cascades' closed loops have poles
//! at −1.5, −1.5, −15, −15 rad/s). The inertial-frame law uses the quasi-static defaults
//! unchanged (every pole at −1.5 rad/s), so it differs from [`crate::QuasiStaticFeedback`] only
//! in the frame of its error dynamics.
//!
//! Measured on the model plant (the module's tests, RKMK4 with the law at every stage): from
//! zero error on the built-in 2 g vertical loop, whose thrust axis is horizontal (pitch −90°) at
//! t* = arccos(−1/2)/Ω = 0.5791 s, the inertial-frame law stops with `HorizontalThrust` and the
//! exact-feedforward Euler cascade with `GimbalLock` at 0.5764 s, where the closed-form
//! cos(pitch) reaches their 1e-2 thresholds (0.5763 s); the zero-feedforward cascade lags and
//! locks at 0.6015 s; Lee's controller and the moving-frame feedbacks fly the loop.

mod brescianini;
mod euler;
mod inertial;
mod lee;
mod mellinger;

pub use brescianini::{BrescianiniController, BrescianiniGains, tilt_prioritized_split};
pub use euler::{EulerCascade, EulerFeedforward, EulerGains, EulerTarget};
pub use inertial::{DEFAULT_HORIZONTAL_THRESHOLD, InertialQuasiStatic};
pub use lee::{IntegralLee, LeeAttitude, LeeController, LeeDesired, LeeGains};
pub use mellinger::{
    MellingerController, MellingerGains, MellingerIntegral, MellingerState,
    mellinger_attitude_error,
};

use aerobat_core::{FiniteCheck, ReferenceSample, RigidBodyState};
use aerobat_so3::TiltTwist;
use nalgebra::Vector3;

use crate::error::ControlDesignError;
use crate::gains::ScalarGains;
use crate::thresholds::DEFAULT_FREE_FALL_THRESHOLD;

/// The default double pole of the baselines' attitude loops, rad/s: ω_n = 15 rad/s with
/// damping 1, ten times the translational bandwidth.
pub const DEFAULT_ATTITUDE_POLE: f64 = -15.0;

/// Default threshold on the heading-construction margin ‖b₃d × b₁‖ (Lee) and on the reference's
/// cos(pitch) (the Euler cascade's exact feedforward): 1e-3, within ≈ 0.06° of alignment. The
/// desired angular velocity grows like 1/margin near the set; a larger threshold than the
/// moving-frame laws' 1e-6 caps that factor at 10³ instead of 10⁶.
pub const DEFAULT_HEADING_THRESHOLD: f64 = 1e-3;

/// Default gimbal-lock threshold on |cos θ| (ZYX pitch θ): 1e-2, within ≈ 0.57° of ±90°. The
/// Euler rates E⁻¹ω and with them the attitude-loop torques grow like 1/cos θ; this threshold
/// caps that factor at 100, so the cascade stops cleanly rather than commanding enormous
/// torques. On the built-in 2 g vertical loop (pitch rate 3.6 rad/s at the crossing) the exactly
/// tracking cascade stops 2.7 ms before the pitch reaches 90°.
pub const DEFAULT_GIMBAL_LOCK_THRESHOLD: f64 = 1e-2;

/// Singularity thresholds of [`LeeController`] and [`EulerCascade`] ([`InertialQuasiStatic`]
/// uses the moving-frame [`crate::Thresholds`], its orthogonal threshold applied to |R_zᶻ|).
/// A baseline fails with `ControlError::Singular` when
/// - ‖F_d‖/m ≤ `free_fall` (m/s²): the desired force vanishes, margin ‖F_d‖/m
///   ([`Singularity::FreeFall`](crate::Singularity::FreeFall));
/// - the heading construction's margin ≤ `heading`: ‖b₃d × b₁‖ for Lee, the reference's
///   cos(pitch) for the Euler cascade's exact feedforward
///   ([`Singularity::HeadingUndefined`](crate::Singularity::HeadingUndefined));
/// - |cos θ| ≤ `gimbal_lock`: ZYX gimbal lock of the Euler cascade (of the current attitude, and
///   of the desired roll in its exact feedforward) ([`Singularity::GimbalLock`](crate::Singularity::GimbalLock)).
///
/// # Example
/// ```
/// use aerobat_control::BaselineThresholds;
/// use approx::assert_relative_eq;
/// let t = BaselineThresholds::new(0.05, 1e-2, 2e-2)?;
/// assert_relative_eq!(t.gimbal_lock(), 2e-2);
/// assert!(BaselineThresholds::new(0.05, -1.0, 2e-2).is_err());
/// assert_relative_eq!(BaselineThresholds::default().heading(), 1e-3);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaselineThresholds {
    free_fall: f64,
    heading: f64,
    gimbal_lock: f64,
}

impl BaselineThresholds {
    /// Validates the thresholds (each finite and ≥ 0).
    pub fn new(free_fall: f64, heading: f64, gimbal_lock: f64) -> Result<Self, ControlDesignError> {
        for (name, value) in [
            ("free_fall", free_fall),
            ("heading", heading),
            ("gimbal_lock", gimbal_lock),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlDesignError::InvalidThreshold { name, value });
            }
        }
        Ok(Self {
            free_fall,
            heading,
            gimbal_lock,
        })
    }

    /// Threshold on ‖F_d‖/m, m/s².
    #[must_use]
    #[inline]
    pub fn free_fall(&self) -> f64 {
        self.free_fall
    }

    /// Threshold on the heading-construction margin.
    #[must_use]
    #[inline]
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// Threshold on |cos θ|.
    #[must_use]
    #[inline]
    pub fn gimbal_lock(&self) -> f64 {
        self.gimbal_lock
    }
}

impl Default for BaselineThresholds {
    /// [`crate::DEFAULT_FREE_FALL_THRESHOLD`], [`DEFAULT_HEADING_THRESHOLD`],
    /// [`DEFAULT_GIMBAL_LOCK_THRESHOLD`].
    fn default() -> Self {
        Self {
            free_fall: DEFAULT_FREE_FALL_THRESHOLD,
            heading: DEFAULT_HEADING_THRESHOLD,
            gimbal_lock: DEFAULT_GIMBAL_LOCK_THRESHOLD,
        }
    }
}

/// The default translational gains of the cascades: a double pole at −1.5 rad/s.
pub(crate) fn default_translational_gains() -> ScalarGains<2> {
    ScalarGains::default()
}

/// The default attitude gains of the cascades: a double pole at [`DEFAULT_ATTITUDE_POLE`].
pub(crate) fn default_attitude_gains() -> ScalarGains<2> {
    ScalarGains::repeated(DEFAULT_ATTITUDE_POLE)
        .expect("-15 rad/s is a finite stable pole of any order")
}

/// A world-coordinate vector and its first two time derivatives.
pub(crate) type Jet = [Vector3<f64>; 3];

/// A = r̈_R − g − k_x (r − r_R) − k_v (v − ṙ_R) (`gains` = [k_x, k_v]), world coordinates.
#[inline]
pub(crate) fn desired_force(
    gains: &ScalarGains<2>,
    x: &RigidBodyState,
    r: &ReferenceSample,
) -> Vector3<f64> {
    let k = gains.coefficients();
    let rd = &r.position_derivatives;
    rd[2] - r.gravity_world - (x.position_world - rd[0]) * k[0] - (x.velocity_world - rd[1]) * k[1]
}

/// The jet (A, Ȧ, Ä) (m/s², m/s³, m/s⁴) of the desired specific force A = F_d/m of
/// [`desired_force`] along the closed loop with the controller's own model: with
/// b₃ = R e₃, a = A·b₃ (the thrust this evaluation commands) and ḃ₃ = R(ω × e₃),
/// ė_v = g + b₃a − r̈_R, Ȧ = r_R⁽³⁾ − k_x e_v − k_v ė_v, ȧ = Ȧ·b₃ + A·ḃ₃,
/// ë_v = ḃ₃a + b₃ȧ − r_R⁽³⁾, Ä = r_R⁽⁴⁾ − k_x ė_v − k_v ë_v — all algebraic in the state.
#[inline]
pub(crate) fn desired_force_jet(
    gains: &ScalarGains<2>,
    x: &RigidBodyState,
    r: &ReferenceSample,
) -> Jet {
    desired_force_jet_with_integral(gains, None, x, r)
}

/// [`desired_force_jet`] with the integral term of Goodarzi, Lee & Lee (2015): with
/// `integral` = (k_i, q), q = ∫e_x, A = r̈_R − g − k_i q − k_x e_x − k_v e_v, and its jet gains
/// −k_i e_x and −k_i e_v.
#[inline]
pub(crate) fn desired_force_jet_with_integral(
    gains: &ScalarGains<2>,
    integral: Option<(f64, &Vector3<f64>)>,
    x: &RigidBodyState,
    r: &ReferenceSample,
) -> Jet {
    let k = gains.coefficients();
    let rd = &r.position_derivatives;
    let e_v = x.velocity_world - rd[1];
    let mut a0 = desired_force(gains, x, r);
    if let Some((ki, q)) = integral {
        a0 -= q * ki;
    }
    let rot = x.world_from_body.matrix();
    let b3 = rot.column(2).into_owned();
    let w = &x.omega_body;
    let b3_dot = rot * Vector3::new(w.y, -w.x, 0.0);
    let thrust = a0.dot(&b3);
    let e_v_dot = r.gravity_world + b3 * thrust - rd[2];
    let mut a1 = rd[3] - e_v * k[0] - e_v_dot * k[1];
    if let Some((ki, _)) = integral {
        a1 -= (x.position_world - rd[0]) * ki;
    }
    let thrust_dot = a1.dot(&b3) + a0.dot(&b3_dot);
    let e_v_ddot = b3_dot * thrust + b3 * thrust_dot - rd[3];
    let mut a2 = rd[4] - e_v_dot * k[0] - e_v_ddot * k[1];
    if let Some((ki, _)) = integral {
        a2 -= e_v * ki;
    }
    [a0, a1, a2]
}

/// The jet of n = u/‖u‖ given the jet of u and s = ‖u‖ > 0: ṡ = n·u̇, ṅ = (u̇ − ṡn)/s,
/// s̈ = (u̇·u̇ + u·ü − ṡ²)/s, n̈ = (ü − s̈n − 2ṡṅ)/s (from u = sn).
#[inline]
pub(crate) fn normalized(u: &Jet, norm: f64) -> Jet {
    let inv = 1.0 / norm;
    let n = u[0] * inv;
    let s1 = n.dot(&u[1]);
    let n1 = (u[1] - n * s1) * inv;
    let s2 = (u[1].dot(&u[1]) + u[0].dot(&u[2]) - s1 * s1) * inv;
    let n2 = (u[2] - n * s2 - n1 * (2.0 * s1)) * inv;
    [n, n1, n2]
}

/// The jet of a × b (Leibniz): (a × b)‥ = ä × b + 2ȧ × ḃ + a × b̈.
#[inline]
pub(crate) fn cross(a: &Jet, b: &Jet) -> Jet {
    [
        a[0].cross(&b[0]),
        a[1].cross(&b[0]) + a[0].cross(&b[1]),
        a[2].cross(&b[0]) + a[1].cross(&b[1]) * 2.0 + a[0].cross(&b[2]),
    ]
}

/// The reference heading axis ē_x = R_R e_x in world coordinates with its derivatives:
/// ē̇_x = R_R(ω̄_R × e_x), ē̈_x = R_R(ω̄̇_R × e_x + ω̄_R × (ω̄_R × e_x)).
#[inline]
pub(crate) fn reference_heading(r: &ReferenceSample) -> Jet {
    let w = &r.omega_derivatives[0];
    let w_dot = &r.omega_derivatives[1];
    // ω × e_x = (0, ωᶻ, −ωʸ)
    let w_ex = Vector3::new(0.0, w.z, -w.y);
    let rr = &r.world_from_reference;
    [
        rr.matrix().column(0).into_owned(),
        rr * w_ex,
        rr * (Vector3::new(0.0, w_dot.z, -w_dot.y) + w.cross(&w_ex)),
    ]
}

/// The attitude diagnostics every controller reports, from D = R_Rᵀ R: the tilt error
/// α = ∠(ē_z, e_z) ([`aerobat_so3::tilt_angle`]), the twist δ of D = P·Δ (0 where undefined,
/// 1 + D_zᶻ ≤ 1e-30) and D_zᶻ.
#[inline]
pub(crate) fn attitude_diagnostics(x: &RigidBodyState, r: &ReferenceSample) -> (f64, f64, f64) {
    let d = r.world_from_reference.inverse() * x.world_from_body;
    let twist = TiltTwist::from_rotation(&d).map_or(0.0, |tt| tt.twist());
    (aerobat_so3::tilt_angle(&d), twist, d.matrix()[(2, 2)])
}

/// `true` when every diagnostic value is finite (one branch-free [`FiniteCheck`]).
#[inline]
pub(crate) fn diagnostics_finite(d: &aerobat_core::Diagnostics) -> bool {
    let mut check = FiniteCheck::new();
    check
        .scalar(d.tilt_angle)
        .scalar(d.twist_angle)
        .scalar(d.thrust_axis_alignment)
        .scalar(d.free_fall_margin)
        .scalar(d.singularity_margin)
        .vector(&d.position_error_reference);
    check.all_finite()
}

#[cfg(test)]
mod tests;
