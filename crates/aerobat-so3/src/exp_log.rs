//! The exponential and logarithm of SO(3) in rotation-vector form, accurate at every angle:
//! series near 0, and an axis taken from the symmetric part near π so that the axis stays
//! correct where sin θ vanishes. Also the left and right Jacobians used by Lie-group integrators.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::hat;
#[cfg(not(feature = "std"))]
use nalgebra::{ComplexField as _, RealField as _};

/// Largest θ² at which [`rodrigues_coefficients`] uses its series (θ < 0.3 rad). The first
/// omitted terms there are θ¹⁴/15! ≈ 3.7e-20 and θ¹⁴/16! ≈ 2.3e-21, far below half an ulp.
const SERIES_THETA2: f64 = 0.09;

/// Coefficients (a, b) of Rodrigues' formula exp(hat φ) = I + a·hat(φ) + b·hat(φ)² with
/// a = sin θ/θ and b = (1 − cos θ)/θ², from θ² (accurate at θ → 0, exactly (1, ½) at 0).
///
/// Below θ² = 0.09 both are their Taylor series in θ² to θ¹²: no square root, no
/// `sin_cos`, no division. An integrator step rotates by h‖ω‖ ≪ 0.3 rad, so this is the branch
/// the simulator takes at every stage.
#[inline]
fn rodrigues_coefficients(theta2: f64) -> (f64, f64) {
    if theta2 < SERIES_THETA2 {
        // a = Σ (−x)ᵏ/(2k+1)!, b = Σ (−x)ᵏ/(2k+2)!, k = 0..=6, by Estrin's scheme: the
        // simulator's stages chain through this, so latency (3 levels, not Horner's 6) counts.
        let x = theta2;
        let x2 = x * x;
        let x4 = x2 * x2;
        let estrin = |c: [f64; 7]| {
            (c[0] + c[1] * x) + x2 * (c[2] + c[3] * x) + x4 * ((c[4] + c[5] * x) + x2 * c[6])
        };
        let a = estrin([
            1.0,
            -1.0 / 6.0,
            1.0 / 120.0,
            -1.0 / 5040.0,
            1.0 / 362_880.0,
            -1.0 / 39_916_800.0,
            1.0 / 6_227_020_800.0,
        ]);
        let b = estrin([
            0.5,
            -1.0 / 24.0,
            1.0 / 720.0,
            -1.0 / 40_320.0,
            1.0 / 3_628_800.0,
            -1.0 / 479_001_600.0,
            1.0 / 87_178_291_200.0,
        ]);
        (a, b)
    } else {
        // One sin_cos of the half angle: sin θ = 2 s c, 1 − cos θ = 2 s².
        let theta = theta2.sqrt();
        let (s, c) = (0.5 * theta).sin_cos();
        let inv = 1.0 / theta;
        (2.0 * s * c * inv, 2.0 * s * s * inv * inv)
    }
}

/// The rotation `exp(hat(phi))` of angle `‖phi‖` about `phi/‖phi‖` (Rodrigues' formula).
///
/// Accurate for every angle; at `phi = 0` it returns the identity exactly.
///
/// # Example
/// ```
/// use aerobat_so3::exp;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let r = exp(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
/// assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
/// ```
#[must_use]
#[inline]
pub fn exp(phi: &Vector3<f64>) -> Rotation3<f64> {
    let theta2 = phi.norm_squared();
    let (a, b) = rodrigues_coefficients(theta2);
    // I + a·hat φ + b·hat² φ with hat² φ = φ φᵀ − θ² I, written out entry by entry.
    let (x, y, z) = (phi.x, phi.y, phi.z);
    let d = 1.0 - b * theta2;
    let (bxy, bxz, byz) = (b * x * y, b * x * z, b * y * z);
    let (ax, ay, az) = (a * x, a * y, a * z);
    Rotation3::from_matrix_unchecked(Matrix3::new(
        d + b * x * x,
        bxy - az,
        bxz + ay,
        bxy + az,
        d + b * y * y,
        byz - ax,
        bxz - ay,
        byz + ax,
        d + b * z * z,
    ))
}

/// The rotation vector `phi` with `exp(phi) = r` and `‖phi‖ ∈ [0, π]`.
///
/// Unlike `nalgebra::Quaternion::ln` (which returns θ/2·n) this is θ·n. Near θ = 0 it uses the
/// series of θ/sin θ; near θ = π the axis comes from the symmetric part of `r`, so it is correct
/// even where sin θ vanishes. At exactly θ = π both ±π·n are valid; the sign follows the
/// (rounding-level) antisymmetric part.
///
/// # Example
/// ```
/// use aerobat_so3::{exp, log};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let phi = Vector3::new(0.4, -2.1, 1.3);
/// assert_relative_eq!(log(&exp(&phi)), phi, epsilon = 1e-14);
/// ```
#[must_use]
pub fn log(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    // w = vee((R − Rᵀ)/2) = sin θ · n
    let w = crate::vee(m);
    let s = w.norm();
    let c = 0.5 * (m.trace() - 1.0);
    let theta = f64::atan2(s, c.clamp(-1.0, 1.0));
    if c > -0.5 {
        // θ < 2π/3: θ / sin θ is well conditioned.
        let scale = if theta < 1e-4 {
            1.0 + theta * theta / 6.0
        } else {
            theta / s
        };
        w * scale
    } else {
        // B = (R + Rᵀ)/2 − cos θ·I = (1 − cos θ)·n nᵀ; take its best-conditioned column.
        let one_minus_c = 1.0 - c;
        let b = (m + m.transpose()) * 0.5 - Matrix3::identity() * c;
        let (mut k, mut best) = (0, b[(0, 0)]);
        for i in 1..3 {
            if b[(i, i)] > best {
                best = b[(i, i)];
                k = i;
            }
        }
        let mut n = b.column(k) / f64::sqrt(best.max(0.0) * one_minus_c);
        n /= n.norm();
        if n.dot(&w) < 0.0 {
            n = -n;
        }
        n * theta
    }
}

/// The right Jacobian of SO(3): `exp(phi + dphi) ≈ exp(phi)·exp(J_r(phi)·dphi)`.
///
/// `J_r(phi) = I − (1 − cos θ)/θ²·hat(phi) + (θ − sin θ)/θ³·hat(phi)²`, with series near 0.
///
/// # Example
/// ```
/// use aerobat_so3::right_jacobian;
/// use approx::assert_relative_eq;
/// use nalgebra::{Matrix3, Vector3};
/// assert_relative_eq!(right_jacobian(&Vector3::zeros()), Matrix3::identity());
/// ```
#[must_use]
pub fn right_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let (b, c) = jacobian_coefficients(theta);
    let k = hat(phi);
    Matrix3::identity() - k * b + k * k * c
}

/// The left Jacobian of SO(3): `exp(phi + dphi) ≈ exp(J_l(phi)·dphi)·exp(phi)`; `J_l(phi) = J_r(−phi)`.
///
/// # Example
/// ```
/// use aerobat_so3::{left_jacobian, right_jacobian};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let phi = Vector3::new(0.1, 0.2, -0.3);
/// assert_relative_eq!(left_jacobian(&phi), right_jacobian(&-phi), epsilon = 1e-15);
/// ```
#[must_use]
pub fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    right_jacobian(&-phi)
}

/// The inverse of the right Jacobian, `J_r(phi)⁻¹ = I + ½ hat(phi) + (1/θ² − (1 + cos θ)/(2θ sin θ))·hat(phi)²`,
/// valid for θ < 2π (series near 0).
///
/// # Example
/// ```
/// use aerobat_so3::{right_jacobian, right_jacobian_inverse};
/// use approx::assert_relative_eq;
/// use nalgebra::{Matrix3, Vector3};
/// let phi = Vector3::new(0.7, -0.2, 1.1);
/// assert_relative_eq!(right_jacobian(&phi) * right_jacobian_inverse(&phi), Matrix3::identity(), epsilon = 1e-14);
/// ```
#[must_use]
pub fn right_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let k = hat(phi);
    let c = if theta < 1e-3 {
        let t2 = theta * theta;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        1.0 / (theta * theta) - (1.0 + f64::cos(theta)) / (2.0 * theta * f64::sin(theta))
    };
    Matrix3::identity() + k * 0.5 + k * k * c
}

/// (b, c) = ((1 − cos θ)/θ², (θ − sin θ)/θ³) with series near 0.
#[inline]
fn jacobian_coefficients(theta: f64) -> (f64, f64) {
    if theta < 1e-3 {
        let t2 = theta * theta;
        (
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
            1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0,
        )
    } else {
        let (_, b) = rodrigues_coefficients(theta * theta);
        (b, (theta - f64::sin(theta)) / (theta * theta * theta))
    }
}

#[cfg(test)]
mod series_tests {
    use super::{SERIES_THETA2, rodrigues_coefficients};

    /// The closed forms sin θ/θ and (1 − cos θ)/θ² (the latter through the half angle, which
    /// has no cancellation), in f64.
    fn closed_form(theta: f64) -> (f64, f64) {
        let s = (0.5 * theta).sin();
        (theta.sin() / theta, 2.0 * s * s / (theta * theta))
    }

    /// The series branch agrees with the closed forms to a few ulps on the whole interval it
    /// serves, and the two branches meet at the switch.
    #[test]
    fn rodrigues_series_matches_the_closed_form() {
        let mut worst: f64 = 0.0;
        for i in 1..=3000 {
            let theta = 1e-4 + (0.3 - 1e-4) * f64::from(i) / 3000.0;
            let theta2 = theta * theta;
            if theta2 >= SERIES_THETA2 {
                continue;
            }
            let (a, b) = rodrigues_coefficients(theta2);
            let (a_ref, b_ref) = closed_form(theta);
            worst = worst
                .max(((a - a_ref) / a_ref).abs())
                .max(((b - b_ref) / b_ref).abs());
        }
        assert!(worst < 5e-16, "worst relative deviation {worst:e}");
        let below = rodrigues_coefficients(SERIES_THETA2 * (1.0 - f64::EPSILON));
        let above = rodrigues_coefficients(SERIES_THETA2);
        assert!((below.0 - above.0).abs() < 4e-16 && (below.1 - above.1).abs() < 4e-16);
        assert_eq!(rodrigues_coefficients(0.0), (1.0, 0.5));
    }
}
