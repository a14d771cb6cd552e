//! Law suites for the SO(3) geometry: every identity is checked on curated hard cases (0, 1e-9,
//! π/2, π − 1e-7, π, twists ±π and 0.99π) and on 10⁴ seeded random rotations, against
//! independent computations (finite differences, closed forms, brute-force minimization).

use core::f64::consts::PI;

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::*;

const RANDOM_CASES: usize = 10_000;

fn rng() -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(0x5eed_0003)
}

fn random_unit(rng: &mut Xoshiro256PlusPlus) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

/// A rotation with tilt α about a horizontal axis at angle `azimuth`, followed by a twist δ.
fn tilt_twist_rotation(alpha: f64, azimuth: f64, delta: f64) -> Rotation3<f64> {
    let axis = Vector3::new(azimuth.cos(), azimuth.sin(), 0.0);
    exp(&(axis * alpha)) * rot_z(delta)
}

/// Curated hard cases plus seeded random rotations; asserts there are cases.
fn rotation_cases() -> Vec<Rotation3<f64>> {
    let mut cases = Vec::new();
    for &alpha in &[0.0, 1e-9, 1e-4, PI / 2.0, 2.0, PI - 1e-4, PI - 1e-7] {
        for &delta in &[0.0, PI, -PI, 0.99 * PI, -0.99 * PI, 1e-9, 1.0] {
            for &azimuth in &[0.0, 0.7, -2.5] {
                cases.push(tilt_twist_rotation(alpha, azimuth, delta));
            }
        }
    }
    cases.push(Rotation3::identity());
    let mut rng = rng();
    for _ in 0..RANDOM_CASES {
        let phi = random_unit(&mut rng) * rng.random_range(0.0..PI);
        cases.push(exp(&phi));
    }
    assert!(cases.len() > RANDOM_CASES);
    cases
}

fn rotation_angle(r: &Rotation3<f64>) -> f64 {
    log(r).norm()
}

fn orthonormality_error(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).amax()
}

#[test]
fn hat_and_vee_are_inverse_and_hat_is_the_cross_product() {
    let mut rng = rng();
    for _ in 0..1000 {
        let a = random_unit(&mut rng) * rng.random_range(0.0..10.0);
        let b = random_unit(&mut rng);
        assert_relative_eq!(vee(&hat(&a)), a, epsilon = 1e-15);
        assert_relative_eq!(hat(&a) * b, a.cross(&b), epsilon = 1e-14);
        assert_relative_eq!(hat(&a).transpose(), -hat(&a));
    }
    // vee of a general matrix is the vee of its skew part.
    let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0);
    assert_relative_eq!(vee(&m), vee(&((m - m.transpose()) * 0.5)), epsilon = 1e-15);
}

#[test]
fn exp_is_a_rotation_and_matches_nalgebra() {
    let mut rng = rng();
    for _ in 0..RANDOM_CASES {
        let phi = random_unit(&mut rng) * rng.random_range(0.0..3.0 * PI);
        let r = exp(&phi);
        assert!(orthonormality_error(r.matrix()) < 1e-14);
        assert_relative_eq!(r.matrix().determinant(), 1.0, epsilon = 1e-14);
        let reference = Rotation3::from_scaled_axis(phi);
        assert_relative_eq!(r, reference, epsilon = 1e-13);
    }
    assert_eq!(exp(&Vector3::zeros()), Rotation3::identity());
    // Near zero the series gives first order exactly.
    let tiny = Vector3::new(1e-9, -2e-9, 3e-9);
    assert_relative_eq!(
        exp(&tiny).matrix(),
        &(Matrix3::identity() + hat(&tiny)),
        epsilon = 1e-17
    );
}

#[test]
fn log_inverts_exp_at_every_angle_including_pi() {
    let mut rng = rng();
    let mut angles = vec![0.0, 1e-300, 1e-12, 1e-9, 1e-4, 1.0, 2.0, 2.1, PI - 1e-4];
    angles.extend([PI - 1e-7, PI - 1e-10]);
    for _ in 0..RANDOM_CASES {
        angles.push(rng.random_range(0.0..PI));
    }
    for &theta in &angles {
        let n = random_unit(&mut rng);
        let phi = n * theta;
        let back = log(&exp(&phi));
        // Near π the axis of R is determined to ~ε/(π − θ) by the matrix entries themselves.
        let tol = 1e-14_f64.max(1e-15 / (PI - theta));
        assert!(
            (back - phi).norm() <= tol * 10.0,
            "theta = {theta}: |log(exp(phi)) - phi| = {:e}",
            (back - phi).norm()
        );
    }
    // Exactly π: either sign of the axis is correct, and exp(log R) = R.
    for _ in 0..100 {
        let n = random_unit(&mut rng);
        let r = exp(&(n * PI));
        let phi = log(&r);
        assert_relative_eq!(phi.norm(), PI, epsilon = 1e-12);
        assert!((phi / PI - n).norm() < 1e-7 || (phi / PI + n).norm() < 1e-7);
        assert_relative_eq!(exp(&phi), r, epsilon = 1e-13);
    }
}

#[test]
fn exp_of_log_is_the_identity_map_on_random_rotations() {
    for r in rotation_cases() {
        let phi = log(&r);
        assert!(phi.norm() <= PI + 1e-12);
        assert_relative_eq!(exp(&phi), r, epsilon = 1e-12);
    }
}

#[test]
fn jacobians_match_finite_differences() {
    let mut rng = rng();
    let h = 1e-6;
    for _ in 0..200 {
        let phi = random_unit(&mut rng) * rng.random_range(0.0..3.0);
        let jr = right_jacobian(&phi);
        let jl = left_jacobian(&phi);
        for i in 0..3 {
            let e = Vector3::ith(i, 1.0);
            let plus = exp(&(phi + e * h));
            let minus = exp(&(phi - e * h));
            // exp(φ + dφ) = exp(φ)·exp(J_r dφ) = exp(J_l dφ)·exp(φ)
            let right_fd = (log(&(exp(&phi).inverse() * plus))
                - log(&(exp(&phi).inverse() * minus)))
                / (2.0 * h);
            let left_fd = (log(&(plus * exp(&phi).inverse()))
                - log(&(minus * exp(&phi).inverse())))
                / (2.0 * h);
            assert_relative_eq!(right_fd, jr.column(i).into_owned(), epsilon = 1e-8);
            assert_relative_eq!(left_fd, jl.column(i).into_owned(), epsilon = 1e-8);
        }
        assert_relative_eq!(
            right_jacobian_inverse(&phi) * jr,
            Matrix3::identity(),
            epsilon = 1e-12
        );
    }
    // The series branch agrees with the closed form at the switch.
    let phi = Vector3::new(0.0, 0.0, 1.0001e-3);
    let below = Vector3::new(0.0, 0.0, 0.9999e-3);
    assert_relative_eq!(right_jacobian(&phi), right_jacobian(&below), epsilon = 1e-6);
    assert_relative_eq!(
        right_jacobian_inverse(&phi),
        right_jacobian_inverse(&below),
        epsilon = 1e-6
    );
}

#[test]
fn decomposition_reconstructs_d_and_p_maps_ez_to_dz() {
    let mut checked = 0;
    for d in rotation_cases() {
        let tt = match TiltTwist::from_rotation(&d) {
            Ok(tt) => tt,
            Err(So3Error::Singular { margin }) => {
                assert!(margin <= MIN_MARGIN);
                continue;
            }
            Err(e) => panic!("unexpected error {e}"),
        };
        let p = tt.tilt();
        assert!(orthonormality_error(p.matrix()) < 1e-12);
        assert_relative_eq!(p.matrix().determinant(), 1.0, epsilon = 1e-12);
        assert_relative_eq!(tt.to_rotation(), d, epsilon = 1e-12);
        assert_relative_eq!(p * Vector3::z(), d * Vector3::z(), epsilon = 1e-14);
        // P depends on D_z only: its 2x2 block is symmetric and its last row is (−D_zx, −D_zy, D_zz).
        assert_relative_eq!(p.matrix()[(0, 1)], p.matrix()[(1, 0)], epsilon = 1e-15);
        // δ ∈ (−π, π], and equals atan2(Δ₁₀, Δ₀₀) with Δ = PᵀD.
        let delta = tt.twist();
        assert!(delta > -PI && delta <= PI);
        // The errata form δ = atan2(D₁₀ − D₀₁, D₀₀ + D₁₁) agrees, to its conditioning ε/(1 + D_zz).
        let big_delta = p.inverse() * d;
        let m = d.matrix();
        let alt = f64::atan2(m[(1, 0)] - m[(0, 1)], m[(0, 0)] + m[(1, 1)]);
        let diff = (delta - alt + PI).rem_euclid(2.0 * PI) - PI;
        assert!(
            diff.abs() < 1e-14 / tt.margin() + 1e-14,
            "delta {delta} vs errata form {alt}"
        );
        // Δ is a rotation about z.
        assert_relative_eq!(big_delta * Vector3::z(), Vector3::z(), epsilon = 1e-12);
        checked += 1;
    }
    assert!(checked > RANDOM_CASES);
}

/// The half-angle `TwistComponents::angle` agrees with `atan2` to a few ulp of π on a fine grid,
/// at the branch switch cos = 0, at ±π and at pairs off the unit circle by rounding, and keeps
/// the range (−π, π].
#[test]
fn twist_angle_matches_atan2() {
    let tolerance = 4.0 * f64::EPSILON * PI;
    let check = |sin: f64, cos: f64| {
        let angle = TwistComponents { sin, cos }.angle();
        let mut expected = libm::atan2(sin, cos);
        if expected <= -PI {
            expected += 2.0 * PI;
        }
        assert!(angle > -PI && angle <= PI, "({sin:e}, {cos:e}) -> {angle}");
        assert!(
            (angle - expected).abs() <= tolerance,
            "({sin:e}, {cos:e}): {angle} vs atan2 {expected}"
        );
    };
    let n = 100_000;
    for i in 0..=n {
        let delta = -PI + 2.0 * PI * f64::from(i) / f64::from(n);
        let (s, c) = delta.sin_cos();
        check(s, c);
        // Off the unit circle by a few ulp, as Δ = PᵀD is.
        check(
            s * (1.0 + 3.0 * f64::EPSILON),
            c * (1.0 - 2.0 * f64::EPSILON),
        );
    }
    for &(s, c) in &[
        (0.0, 1.0),
        (-0.0, 1.0),
        (0.0, -1.0),
        (-0.0, -1.0),
        (1e-300, -1.0),
        (-1e-300, -1.0),
        (-1e-17, -1.0),
        (1.0, 0.0),
        (-1.0, 0.0),
        (1.0, -0.0),
        (-1.0, -0.0),
        (1.0, 1e-17),
        (1.0, -1e-17),
    ] {
        check(s, c);
    }
    let angle = |sin, cos| TwistComponents { sin, cos }.angle();
    assert_eq!(angle(-0.0, -1.0), PI);
    assert!(angle(f64::NAN, 1.0).is_nan());
    assert!(angle(0.5, f64::NAN).is_nan());
}

#[test]
fn p_is_the_minimal_angle_solution() {
    // Appendix A: no P·Rz(β) has a smaller rotation angle than P.
    let betas: Vec<f64> = (1..64)
        .map(|i| -PI + 2.0 * PI * f64::from(i) / 64.0)
        .collect();
    for d in rotation_cases().into_iter().step_by(7) {
        let Ok(tt) = TiltTwist::from_rotation(&d) else {
            continue;
        };
        let p = tt.tilt();
        let angle = rotation_angle(&p);
        assert_relative_eq!(angle, tt.tilt_angle(), epsilon = 1e-7);
        for &beta in &betas {
            let other = p * rot_z(beta);
            assert!(rotation_angle(&other) >= angle - 1e-9);
        }
    }
}

#[test]
fn curated_cases_give_the_expected_parts() {
    for &(alpha, delta) in &[
        (0.0, 0.0),
        (1e-9, 0.3),
        (PI / 2.0, -1.0),
        (PI - 1e-7, 0.5),
        (0.4, PI),
        (0.4, -PI),
        (1.0, 0.99 * PI),
    ] {
        let d = tilt_twist_rotation(alpha, 0.9, delta);
        let tt = TiltTwist::from_rotation(&d).expect("not singular");
        assert_relative_eq!(tt.tilt_angle(), alpha, epsilon = 1e-9, max_relative = 1e-9);
        let expected_delta = if delta == -PI { PI } else { delta };
        assert_relative_eq!(tt.twist(), expected_delta, epsilon = 1e-8);
        // The margin 1 + D_zz = 2 cos²(α/2) to full relative precision, also near π.
        let exact_margin = 2.0 * (0.5 * alpha).cos().powi(2);
        assert_relative_eq!(tt.margin(), exact_margin, max_relative = 1e-8);
        if alpha > 0.0 {
            let axis = tt.tilt_axis().expect("tilted");
            assert_relative_eq!(
                axis.into_inner(),
                Vector3::new(0.9_f64.cos(), 0.9_f64.sin(), 0.0),
                epsilon = 1e-9
            );
        } else {
            assert!(tt.tilt_axis().is_none());
        }
    }
}

#[test]
fn singular_set_is_a_typed_error_with_the_margin() {
    let upside_down = exp(&Vector3::new(PI, 0.0, 0.0));
    match TiltTwist::from_rotation(&upside_down) {
        Err(So3Error::Singular { margin }) => assert!(margin.abs() < 1e-15),
        other => panic!("expected singular, got {other:?}"),
    }
    // Close to the singular set the margin is accurate (no cancellation), ≈ 2 cos²(α/2).
    let alpha = PI - 1e-7;
    let tt = TiltTwist::from_rotation(&exp(&Vector3::new(alpha, 0.0, 0.0)))
        .expect("margin 5e-15 > MIN_MARGIN");
    assert_relative_eq!(
        tt.margin(),
        2.0 * (0.5 * alpha).cos().powi(2),
        max_relative = 1e-8
    );
    assert!(matches!(
        TiltTwist::from_rotation_with_margin(&exp(&Vector3::new(alpha, 0.0, 0.0)), 1e-6),
        Err(So3Error::Singular { .. })
    ));
    let mut nan = Matrix3::identity();
    nan[(0, 0)] = f64::NAN;
    assert!(matches!(
        TiltTwist::from_rotation(&Rotation3::from_matrix_unchecked(nan)),
        Err(So3Error::NonFinite { .. })
    ));
    assert!(matches!(
        TiltTwist::from_parts(&Unit::new_unchecked(-Vector3::z()), 0.0),
        Err(So3Error::Singular { .. })
    ));
    assert!(matches!(
        TiltTwist::from_parts(&Unit::new_unchecked(Vector3::z()), f64::NAN),
        Err(So3Error::NonFinite { .. })
    ));
}

#[test]
fn from_parts_round_trips() {
    let mut rng = rng();
    for _ in 0..RANDOM_CASES {
        let d_z = random_unit(&mut rng);
        let delta = rng.random_range(-PI..PI);
        let Ok(tt) = TiltTwist::from_parts(&Unit::new_unchecked(d_z), delta) else {
            continue;
        };
        let back = TiltTwist::from_rotation(&tt.to_rotation()).expect("same margin");
        assert_relative_eq!(back.thrust_axis(), d_z, epsilon = 1e-14);
        let diff = (back.twist() - delta + PI).rem_euclid(2.0 * PI) - PI;
        assert!(diff.abs() < 1e-9 / tt.margin().min(1.0));
    }
}

#[test]
fn w_has_unit_determinant_and_its_inverse_is_exact() {
    for d in rotation_cases().into_iter().step_by(3) {
        let Ok(tt) = TiltTwist::from_rotation_with_margin(&d, 1e-6) else {
            continue;
        };
        let w = tt.w_matrix();
        let scale = 1.0 + tt.inv_margin();
        assert_relative_eq!(w.determinant(), 1.0, epsilon = 1e-12 * scale);
        assert_relative_eq!(
            w * tt.w_matrix_inverse(),
            Matrix3::identity(),
            epsilon = 1e-12 * scale
        );
    }
}

/// A smooth curve D(t) = exp(t·a + t²·b)·C with C random: the test curves for the kinematics.
struct Curve {
    a: Vector3<f64>,
    b: Vector3<f64>,
    c: Rotation3<f64>,
}

impl Curve {
    fn at(&self, t: f64) -> Rotation3<f64> {
        exp(&(self.a * t + self.b * (t * t))) * self.c
    }
}

/// Fourth-order central difference of a matrix-valued function.
fn fd_matrix(f: impl Fn(f64) -> Matrix3<f64>, t: f64, h: f64) -> Matrix3<f64> {
    (f(t - 2.0 * h) - f(t - h) * 8.0 + f(t + h) * 8.0 - f(t + 2.0 * h)) / (12.0 * h)
}

fn fd_scalar(f: impl Fn(f64) -> f64, t: f64, h: f64) -> f64 {
    (f(t - 2.0 * h) - 8.0 * f(t - h) + 8.0 * f(t + h) - f(t + 2.0 * h)) / (12.0 * h)
}

#[test]
fn omega_d_equals_w_times_varpi_along_random_curves() {
    let mut rng = rng();
    let h = 1e-4;
    let mut checked = 0;
    for _ in 0..500 {
        let curve = Curve {
            a: random_unit(&mut rng) * rng.random_range(0.0..2.0),
            b: random_unit(&mut rng) * rng.random_range(0.0..1.0),
            c: exp(&(random_unit(&mut rng) * rng.random_range(0.0..PI))),
        };
        let t = rng.random_range(-1.0..1.0);
        let d = curve.at(t);
        let Ok(tt) = TiltTwist::from_rotation_with_margin(&d, 0.05) else {
            continue;
        };
        // Skip curves whose twist wraps inside the stencil.
        if (tt.twist().abs() - PI).abs() < 0.05 {
            continue;
        }
        let d_dot = fd_matrix(|s| *curve.at(s).matrix(), t, h);
        let omega_d = vee(&(d.matrix().transpose() * d_dot));
        let tilt_of = |s: f64| {
            *TiltTwist::from_rotation(&curve.at(s))
                .expect("near t")
                .tilt()
                .matrix()
        };
        let twist_of = |s: f64| {
            TiltTwist::from_rotation(&curve.at(s))
                .expect("near t")
                .twist()
        };
        let p_dot = fd_matrix(tilt_of, t, h);
        let omega_p = vee(&(tt.tilt().matrix().transpose() * p_dot));
        let delta_dot = fd_scalar(twist_of, t, h);
        let varpi = Vector3::new(omega_p.x, omega_p.y, delta_dot);
        let scale = 1.0 + omega_d.norm() + tt.inv_margin();
        // (12): ω_D = W ϖ, and its inverse.
        assert_relative_eq!(tt.omega_from_rates(&varpi), omega_d, epsilon = 1e-7 * scale);
        assert_relative_eq!(tt.rates_from_omega(&omega_d), varpi, epsilon = 1e-7 * scale);
        // (11): D_zx ω_Px + D_zy ω_Py − (1 + D_zz) ω_Pz = 0.
        let dz = tt.thrust_axis();
        let constraint = dz.x * omega_p.x + dz.y * omega_p.y - tt.margin() * omega_p.z;
        assert!(
            constraint.abs() < 1e-7 * scale,
            "(11) residual {constraint:e}"
        );
        assert_relative_eq!(
            tt.tilt_omega(omega_p.x, omega_p.y),
            omega_p,
            epsilon = 1e-7 * scale
        );
        // (10): ω_D = Δᵀ ω_P + e_z δ̇.
        let from_10 = tt.twist_rotation().inverse() * omega_p + Vector3::z() * delta_dot;
        assert_relative_eq!(from_10, omega_d, epsilon = 1e-7 * scale);
        // Ṗ from Ḋ_z.
        let dz_dot = d_dot.column(2).into_owned();
        assert_relative_eq!(tt.tilt_derivative(&dz_dot), p_dot, epsilon = 1e-7 * scale);
        assert_relative_eq!(
            tt.tilt_omega_from_axis_rate(&dz_dot),
            omega_p,
            epsilon = 1e-7 * scale
        );
        checked += 1;
    }
    assert!(checked > 300, "only {checked} curves checked");
}

#[test]
fn rotation_defect_is_the_orthonormality_error_and_the_determinant() {
    let mut rng = rng();
    for _ in 0..RANDOM_CASES {
        let m = Matrix3::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let defect = RotationDefect::of(&m);
        assert_relative_eq!(
            defect.orthonormality,
            orthonormality_error(&m),
            epsilon = 1e-14
        );
        assert_relative_eq!(defect.determinant, m.determinant(), epsilon = 1e-13);
        let r = exp(&(random_unit(&mut rng) * rng.random_range(0.0..PI)));
        let defect = RotationDefect::of(r.matrix());
        assert!(defect.is_rotation(1e-14), "{defect:?}");
        assert!(!RotationDefect::of(&(-r.matrix())).is_rotation(1e-14));
    }
    // NaN anywhere is never a rotation; an overflowing entry is an infinite defect.
    let mut m = Matrix3::identity();
    m[(1, 2)] = f64::NAN;
    assert!(RotationDefect::of(&m).orthonormality.is_nan());
    assert!(!RotationDefect::of(&m).is_rotation(1.0));
    m[(1, 2)] = 1e200;
    assert_eq!(RotationDefect::of(&m).orthonormality, f64::INFINITY);
    assert!(!RotationDefect::of(&m).is_rotation(1.0));
}
