//! The transport matrices M_k = R_Rᵀ R_R⁽ᵏ⁾ of a moving frame, written out term by term from
//! its angular velocity and derivatives (an independent check of the laws' recursive
//! transport).

use aerobat_so3::hat;
use nalgebra::{Matrix3, Vector3};

/// M₀…M₄ from w = (ω̄, ω̄̇, ω̄̈, ω̄⃛) (reference coordinates), with A = hat ω̄, B = hat ω̄̇,
/// C = hat ω̄̈, E = hat ω̄⃛: M₀ = I, M₁ = A, M₂ = B + A², M₃ = C + BA + 2AB + A³,
/// M₄ = E + CA + 3AC + 3B² + BA² + 2ABA + 3A²B + A⁴.
///
/// # Example
/// ```
/// use aerobat_testkit::transport_matrices;
/// use nalgebra::Vector3;
/// // A constant rate about z: M₂ = A², the centripetal term.
/// let a = Vector3::new(0.0, 0.0, 2.0);
/// let m = transport_matrices(&[a, Vector3::zeros(), Vector3::zeros(), Vector3::zeros()]);
/// assert_eq!(m[2][(0, 0)], -4.0);
/// ```
#[must_use]
pub fn transport_matrices(w: &[Vector3<f64>; 4]) -> [Matrix3<f64>; 5] {
    let a = hat(&w[0]);
    let b = hat(&w[1]);
    let c = hat(&w[2]);
    let e = hat(&w[3]);
    let a2 = a * a;
    [
        Matrix3::identity(),
        a,
        b + a2,
        c + b * a + a * b * 2.0 + a2 * a,
        e + c * a + a * c * 3.0 + b * b * 3.0 + b * a2 + a * b * a * 2.0 + a2 * b * 3.0 + a2 * a2,
    ]
}
