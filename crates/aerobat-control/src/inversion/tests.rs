//! The shared inversion (test b) and its ingredients, against closed-form rigid-body motions:
//! a body attitude R(t) = R₀ exp(t â) exp(t² b̂) (ω, ω̇ in closed form), a cubic specific thrust
//! ξ₁(t), and a closed-form reference; r⁽⁴⁾ and δ̈ come from finite differences of
//! r̈ = g + R e₃ ξ₁ and of δ(t) (tilt–twist of D(t) = R_R(t)ᵀR(t)).

use aerobat_core::{ReferenceSample, RigidBodyState};
use aerobat_so3::{TiltTwist, exp};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::{AttitudeError, Transport, invert};
use aerobat_testkit::{
    SyntheticReference, fd_derivative, random_reference, random_vector, transport_matrices,
};

/// A closed-form body motion with a cubic thrust profile.
struct BodyMotion {
    initial: Rotation3<f64>,
    a: Vector3<f64>,
    b: Vector3<f64>,
    thrust: [f64; 4],
}

impl BodyMotion {
    fn random(rng: &mut Xoshiro256PlusPlus) -> Self {
        let sign = if rng.random_range(0.0..1.0) < 0.2 {
            -1.0
        } else {
            1.0
        };
        Self {
            initial: exp(&random_vector(rng, 3.0)),
            a: random_vector(rng, 1.5),
            b: random_vector(rng, 0.7),
            thrust: [
                sign * rng.random_range(3.0..15.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-0.3..0.3),
            ],
        }
    }
    fn attitude(&self, t: f64) -> Rotation3<f64> {
        self.initial * exp(&(self.a * t)) * exp(&(self.b * (t * t)))
    }
    /// ω = exp(−t² b̂)a + 2tb.
    fn omega(&self, t: f64) -> Vector3<f64> {
        exp(&(self.b * (t * t))).inverse() * self.a + self.b * (2.0 * t)
    }
    /// ω̇ = −2t b × (exp(−t² b̂)a) + 2b.
    fn omega_dot(&self, t: f64) -> Vector3<f64> {
        let v = exp(&(self.b * (t * t))).inverse() * self.a;
        -self.b.cross(&v) * (2.0 * t) + self.b * 2.0
    }
    /// ξ₁⁽ᵏ⁾(t) of the cubic.
    fn xi(&self, t: f64, k: usize) -> f64 {
        let p = &self.thrust;
        match k {
            0 => p[0] + p[1] * t + p[2] * t * t + p[3] * t * t * t,
            1 => p[1] + 2.0 * p[2] * t + 3.0 * p[3] * t * t,
            2 => 2.0 * p[2] + 6.0 * p[3] * t,
            _ => 6.0 * p[3],
        }
    }
    fn state(&self, t: f64) -> RigidBodyState {
        RigidBodyState::new(
            Vector3::zeros(),
            Vector3::zeros(),
            self.attitude(t),
            self.omega(t),
        )
    }
    /// r̈ = g + R e₃ ξ₁.
    fn acceleration(&self, reference: &SyntheticReference, t: f64) -> Vector3<f64> {
        reference.gravity + self.attitude(t) * Vector3::z() * self.xi(t, 0)
    }
}

fn twist(reference: &SyntheticReference, body: &BodyMotion, t: f64) -> f64 {
    let d = reference.attitude(t).inverse() * body.attitude(t);
    TiltTwist::from_rotation(&d)
        .expect("cases near D_zz = -1 are skipped")
        .twist()
}

/// δ near t₀, unwrapped to the branch of δ(t₀).
fn unwrapped_twist(
    reference: &SyntheticReference,
    body: &BodyMotion,
    t0: f64,
) -> impl Fn(f64) -> f64 {
    let center = twist(reference, body, t0);
    move |t| {
        let mut v = twist(reference, body, t);
        while v - center > core::f64::consts::PI {
            v -= core::f64::consts::TAU;
        }
        while v - center < -core::f64::consts::PI {
            v += core::f64::consts::TAU;
        }
        v
    }
}

fn margin(reference: &SyntheticReference, body: &BodyMotion, t: f64) -> f64 {
    1.0 + (reference.attitude(t).inverse() * body.attitude(t)).matrix()[(2, 2)]
}

/// Random cases away from D_zᶻ = −1 (so that the finite differences of δ stay accurate), with
/// the curated near-singular tilt included by a reference that starts antipodal-ish.
fn cases(count: usize, seed: u64) -> Vec<(SyntheticReference, BodyMotion, f64)> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let reference = random_reference(&mut rng);
        let body = BodyMotion::random(&mut rng);
        let t0 = rng.random_range(0.0..2.0);
        let lowest = [-0.03, 0.0, 0.03]
            .iter()
            .map(|h| margin(&reference, &body, t0 + h))
            .fold(2.0, f64::min);
        if lowest > 0.02 {
            out.push((reference, body, t0));
        }
    }
    assert_eq!(out.len(), count);
    out
}

#[test]
fn inversion_recovers_the_true_angular_acceleration_and_thrust_acceleration() {
    let mut worst = (0.0f64, 0.0f64);
    let mut min_margin = 2.0f64;
    for (reference, body, t0) in cases(200, 11) {
        let r = reference.at(t0);
        let x = body.state(t0);
        let attitude = AttitudeError::new(&x, &r, 1e-9).expect("away from the singular set");
        min_margin = min_margin.min(attitude.tilt_twist().margin());
        let h = 1e-2;
        let snap = fd_derivative(|t| body.acceleration(&reference, t), t0, h, 2);
        let delta_ddot = fd_derivative(unwrapped_twist(&reference, &body, t0), t0, h, 2);
        let xi = Vector2::new(body.xi(t0, 0), body.xi(t0, 1));
        let inv = invert(&x, &attitude, &xi, &snap, delta_ddot);
        let truth = body.omega_dot(t0);
        let e_omega = (inv.angular_acceleration_body - truth).norm() / truth.norm().max(1.0);
        let e_xi = (inv.xi2_dot - body.xi(t0, 2)).abs() / body.xi(t0, 2).abs().max(1.0);
        worst = (worst.0.max(e_omega), worst.1.max(e_xi));
        assert!(
            e_omega < 1e-6 && e_xi < 1e-6,
            "t0 = {t0}: ω̇ {} vs {truth}, ξ̇₂ {} vs {} (margin {})",
            inv.angular_acceleration_body,
            inv.xi2_dot,
            body.xi(t0, 2),
            attitude.tilt_twist().margin()
        );
    }
    eprintln!(
        "inversion: worst relative error ω̇ {:.2e}, ξ̇₂ {:.2e}; smallest 1 + D_zz {min_margin:.3}",
        worst.0, worst.1
    );
}

/// A dropped or mis-signed term of the δ̈ equation would show here: the inversion's ω̇ᶻ changes
/// δ̈ one-for-one (its coefficient is exactly 1).
#[test]
fn twist_acceleration_enters_with_unit_coefficient() {
    let (reference, body, t0) = cases(1, 5).pop().expect("one case");
    let r = reference.at(t0);
    let x = body.state(t0);
    let attitude = AttitudeError::new(&x, &r, 1e-9).expect("regular");
    let xi = Vector2::new(body.xi(t0, 0), body.xi(t0, 1));
    let snap = Vector3::new(0.3, -1.0, 2.0);
    let a = invert(&x, &attitude, &xi, &snap, 0.0);
    let b = invert(&x, &attitude, &xi, &snap, 1.0);
    let diff = b.angular_acceleration_body - a.angular_acceleration_body;
    assert!(diff.x.abs() < 1e-15 && diff.y.abs() < 1e-15);
    assert!((diff.z - 1.0).abs() < 1e-14, "{diff}");
    assert_eq!(a.xi2_dot, b.xi2_dot);
}

#[test]
fn twist_rate_matches_so3_rates_and_finite_differences() {
    for (reference, body, t0) in cases(100, 23) {
        let r = reference.at(t0);
        let x = body.state(t0);
        let attitude = AttitudeError::new(&x, &r, 1e-9).expect("regular");
        let via_so3 = attitude
            .tilt_twist()
            .rates_from_omega(attitude.omega_error_body())
            .z;
        let fd = fd_derivative(unwrapped_twist(&reference, &body, t0), t0, 1e-2, 1);
        let rate = attitude.twist_rate();
        assert!(
            (rate - via_so3).abs() < 1e-11 * rate.abs().max(1.0),
            "{rate} vs {via_so3}"
        );
        assert!(
            (rate - fd).abs() < 1e-6 * rate.abs().max(1.0),
            "{rate} vs {fd}"
        );
        // ω_D = ω − Dᵀω̄_R (14) and D = R_Rᵀ R.
        let d = r.world_from_reference.inverse() * x.world_from_body;
        assert!((attitude.reference_from_body().matrix() - d.matrix()).norm() < 1e-15);
        let omega_d = x.omega_body - d.inverse() * r.omega_derivatives[0];
        assert!((attitude.omega_error_body() - omega_d).norm() < 1e-14);
    }
}

#[test]
fn attitude_error_reports_the_antipodal_singularity_with_its_margin() {
    let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, aerobat_core::standard_gravity());
    let mut x = RigidBodyState::at_rest(Vector3::zeros());
    for eps in [0.0, 1e-9, 1e-7] {
        // 1 + cos θ = eps
        let theta = (eps - 1.0f64).acos();
        x.world_from_body = exp(&Vector3::new(theta, 0.0, 0.0));
        match AttitudeError::new(&x, &r, 1e-6) {
            Err(aerobat_core::ControlError::Singular {
                singularity,
                margin,
            }) => {
                assert_eq!(singularity, aerobat_core::Singularity::AntipodalThrust);
                assert!((margin - eps).abs() < 1e-12, "{margin} vs {eps}");
            }
            other => panic!("expected the antipodal singularity, got {other:?}"),
        }
    }
    x.world_from_body = exp(&Vector3::new(3.0, 0.0, 0.0));
    assert!(AttitudeError::new(&x, &r, 1e-6).is_ok());
}

/// M_k = R_Rᵀ R_R⁽ᵏ⁾ (explicit formulas of aerobat-testkit) against finite differences of R_R(t),
/// and the crate's jet transport against Σ_k C(n,k) M_k d̄⁽ⁿ⁻ᵏ⁾.
#[test]
fn transport_matches_the_explicit_matrices_and_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    for _ in 0..30 {
        let reference = random_reference(&mut rng);
        let t0 = rng.random_range(0.0..2.0);
        let r = reference.at(t0);
        let m = transport_matrices(&r.omega_derivatives);
        let q = r.world_from_reference.inverse();
        for (k, mk) in m.iter().enumerate().skip(1) {
            let fd = fd_derivative(|t| reference.attitude(t).into_inner(), t0, 2e-2, k);
            let expected: Matrix3<f64> = q.matrix() * fd;
            let scale = mk.norm().max(1.0);
            assert!(
                (mk - expected).norm() < 1e-6 * scale,
                "M_{k}: {mk} vs {expected}"
            );
        }
        let jet: [Vector3<f64>; 5] = core::array::from_fn(|_| random_vector(&mut rng, 2.0));
        let binomial = [
            [1.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0, 0.0, 0.0],
            [1.0, 2.0, 1.0, 0.0, 0.0],
            [1.0, 3.0, 3.0, 1.0, 0.0],
            [1.0, 4.0, 6.0, 4.0, 1.0],
        ];
        let expected: [Vector3<f64>; 5] =
            core::array::from_fn(|n| (0..=n).map(|k| m[k] * jet[n - k] * binomial[n][k]).sum());
        // The incremental transport, fed the jet order by order as the quasi-static law does.
        let w = &r.omega_derivatives;
        let a0 = jet[1] + w[0].cross(&jet[0]);
        let (mut transport, t2_partial) = Transport::start(w, &jet[0], &jet[1], &a0);
        let t3_partial = transport.second(&jet[2]);
        let got = [
            t2_partial + jet[2],
            t3_partial + jet[3],
            transport.fourth(&jet[3], &jet[4]),
        ];
        for (n, got) in (2..=4).zip(got) {
            assert!(
                (got - expected[n]).norm() < 1e-12 * expected[n].norm().max(1.0),
                "order {n}: {got} vs {}",
                expected[n]
            );
        }
    }
}

/// The tilt angle (the atan2 form of `aerobat_so3::tilt_angle`) against the exact tilt α of
/// D = exp(α·n)·Rz(0.3) with a horizontal axis n, to 8 ulp relative from 1e-12 rad to π − 1e-7,
/// and against the half-angle form 2·atan(s/(1 + D_zᶻ)) with the decomposition's margin.
#[test]
fn tilt_angle_is_accurate_from_zero_to_near_pi() {
    let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.4, aerobat_core::standard_gravity());
    let angles = [
        1e-12,
        1e-9,
        1e-6,
        1e-3,
        0.3,
        1.0,
        std::f64::consts::FRAC_PI_2,
        2.5,
        3.0,
        std::f64::consts::PI - 1e-4,
        std::f64::consts::PI - 1e-7,
    ];
    for &alpha in &angles {
        for &psi in &[0.0, 0.7, -2.0] {
            let n = Vector3::new(f64::cos(psi), f64::sin(psi), 0.0);
            let d = exp(&(n * alpha)) * aerobat_so3::rot_z(0.3);
            let x = RigidBodyState::new(
                Vector3::zeros(),
                Vector3::zeros(),
                r.world_from_reference * d,
                Vector3::zeros(),
            );
            let attitude = AttitudeError::new(&x, &r, 1e-30).expect("regular");
            let tilt = attitude.tilt_angle();
            let m = attitude.reference_from_body().matrix();
            let half_angle_form =
                2.0 * (m[(0, 2)].hypot(m[(1, 2)]) * attitude.tilt_twist().inv_margin()).atan();
            // Relative accuracy at every angle (the half-angle form agrees to the same).
            let tolerance = 8.0 * f64::EPSILON * alpha;
            assert!((tilt - alpha).abs() <= tolerance, "α = {alpha}: {tilt}");
            assert!(
                (tilt - half_angle_form).abs() <= tolerance,
                "α = {alpha}: {half_angle_form}"
            );
        }
    }
}
