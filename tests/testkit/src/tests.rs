//! The fixtures against independent checks: the synthetic reference's closed-form jets against
//! finite differences of its own position and attitude, and the stencils exact on polynomials.

use crate::{fd_derivative, fd_weights, random_reference, seeded};
use rand::RngExt;

/// The closed-form ω̄_R derivatives of the synthetic reference agree with finite differences
/// of vee(R_Rᵀ Ṙ_R), its position derivatives and specific-thrust derivatives with finite
/// differences of lower ones (so the references the laws are checked against are themselves
/// right).
#[test]
fn synthetic_reference_is_self_consistent() {
    let mut rng = seeded(4);
    for _ in 0..20 {
        let reference = random_reference(&mut rng);
        let t0 = rng.random_range(0.0..2.0);
        let r = reference.at(t0);
        let rdot = fd_derivative(|t| reference.attitude(t).into_inner(), t0, 1e-2, 1);
        let omega = aerobat_so3::vee(&(r.world_from_reference.matrix().transpose() * rdot));
        assert!((omega - r.omega_derivatives[0]).norm() < 1e-9);
        for k in 1..4 {
            let fd = fd_derivative(|t| reference.omega(t)[0], t0, 2e-2, k);
            assert!(
                (fd - r.omega_derivatives[k]).norm() < 1e-6 * fd.norm().max(1.0),
                "k = {k}"
            );
        }
        for k in 1usize..7 {
            // r_R⁽ᵏ⁾ as a finite difference of r_R⁽ᵏ⁻ʲ⁾ with j ≤ 4.
            let base = k.saturating_sub(4);
            let fd = fd_derivative(
                |t| reference.position_derivative(t, base),
                t0,
                2e-2,
                k - base,
            );
            let scale = fd.norm().max(1.0);
            assert!(
                (fd - r.position_derivatives[k]).norm() < 1e-6 * scale,
                "k = {k}"
            );
        }
        let s = |t: f64| (reference.position_derivative(t, 2) - reference.gravity).norm();
        assert!((fd_derivative(s, t0, 1e-2, 1) - r.specific_thrust[1]).abs() < 1e-8);
        assert!((fd_derivative(s, t0, 1e-2, 2) - r.specific_thrust[2]).abs() < 1e-6);
    }
}

/// The 9-point stencils differentiate every polynomial of degree ≤ 8 exactly (to rounding):
/// the n-th derivative of tᵐ at t = 0.4.
#[test]
fn stencils_are_exact_on_polynomials() {
    let t0 = 0.4f64;
    for order in 1..=4 {
        for degree in 0..=8i32 {
            let fd = fd_derivative(|t: f64| t.powi(degree), t0, 0.1, order);
            let falling: f64 = (0..order as i32).map(|j| f64::from(degree - j)).product();
            let exact = if (degree as usize) < order {
                0.0
            } else {
                falling * t0.powi(degree - order as i32)
            };
            assert!(
                (fd - exact).abs() < 1e-9 * exact.abs().max(1.0),
                "order {order}, degree {degree}: {fd} vs {exact}"
            );
        }
    }
    assert_eq!(fd_weights(2, 4).len(), 9);
}
