//! Singular sets (test d), the no-NaN sweep (test e), invariance of the quasi-static law under
//! rotations and translations of the whole problem (test f), diagnostics, the reference order
//! each law reads, and the controller state plumbing (initial state, exact held update).

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceSample, RigidBodyParams,
    RigidBodyState, Singularity, standard_gravity,
};
use aerobat_so3::{TiltTwist, exp, rot_z};
use aerobat_testkit::{
    SyntheticReference, TestRng, decade, horizontal_axis, random_reference, random_sign,
    random_vector, seeded,
};
use nalgebra::{Rotation3, Vector2, Vector3};
use rand::RngExt;

use crate::{
    DynamicFeedback, DynamicGains, InitialThrust, Pole, QuasiStaticFeedback, QuasiStaticGains,
    Thresholds,
};

fn params() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [0.005, 0.006, 0.009]).expect("valid")
}

fn dynamic() -> DynamicFeedback {
    DynamicFeedback::new(params(), DynamicGains::default())
}

fn quasi_static() -> QuasiStaticFeedback {
    QuasiStaticFeedback::new(params(), QuasiStaticGains::default())
}

fn hover() -> ReferenceSample {
    ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity())
}

/// The body at the hover reference, tilted by `angle` about the reference x axis.
fn tilted(r: &ReferenceSample, angle: f64) -> RigidBodyState {
    let mut x = RigidBodyState::at_rest(*r.position());
    x.world_from_body = r.world_from_reference * exp(&Vector3::new(angle, 0.0, 0.0));
    x
}

fn expect_singular<T: core::fmt::Debug>(
    result: Result<T, ControlError>,
    expected: Singularity,
    margin: f64,
    tolerance: f64,
) {
    match result {
        Err(ControlError::Singular {
            singularity,
            margin: m,
        }) => {
            assert_eq!(singularity, expected);
            assert!(
                (m - margin).abs() <= tolerance,
                "margin {m:e} vs {margin:e}"
            );
        }
        other => panic!("expected {expected:?} with margin {margin:e}, got {other:?}"),
    }
}

#[test]
fn dynamic_feedback_singular_sets() {
    let r = hover();
    let law = dynamic();
    let xi = Vector2::new(9.81, 0.0);
    // D_zᶻ → −1: 1 + cos θ = eps.
    for eps in [0.0, 1e-12, 1e-9, 9e-7] {
        let x = tilted(&r, (eps - 1.0f64).acos());
        expect_singular(
            law.evaluate(0.0, &x, &xi, &r),
            Singularity::AntipodalThrust,
            eps,
            1e-12,
        );
    }
    let out = law
        .evaluate(0.0, &tilted(&r, (1e-4f64 - 1.0).acos()), &xi, &r)
        .expect("above the threshold");
    assert!((out.diagnostics.singularity_margin - 1e-4).abs() < 1e-12);
    assert!(out.wrench.is_finite());
    // ξ₁ → 0.
    let x = RigidBodyState::at_rest(*r.position());
    for xi1 in [0.0, 1e-4, -5e-3, 9e-3] {
        expect_singular(
            law.evaluate(0.0, &x, &Vector2::new(xi1, 3.0), &r),
            Singularity::FreeFall,
            xi1,
            0.0,
        );
    }
    // Reversed thrust is not singular for the dynamic feedback.
    let out = law
        .evaluate(0.0, &x, &Vector2::new(-1.0, 0.0), &r)
        .expect("regular");
    assert!((out.wrench.thrust + 0.8).abs() < 1e-15);
    // A larger threshold moves the boundary.
    let strict = law.with_thresholds(Thresholds::new(0.5, 0.1, 0.1).expect("valid"));
    expect_singular(
        strict.evaluate(0.0, &x, &Vector2::new(0.4, 0.0), &r),
        Singularity::FreeFall,
        0.4,
        0.0,
    );
    expect_singular(
        strict.evaluate(0.0, &tilted(&r, (0.05f64 - 1.0).acos()), &xi, &r),
        Singularity::AntipodalThrust,
        0.05,
        1e-12,
    );
}

#[test]
fn quasi_static_feedback_singular_sets() {
    let r = hover();
    let law = quasi_static();
    let half_pi = core::f64::consts::FRAC_PI_2;
    // D_zᶻ → 0 from both sides: the margin is D_zᶻ with its sign.
    for offset in [0.0, 1e-9, -5e-7, 9e-7] {
        let x = tilted(&r, half_pi + offset);
        let dzz = (half_pi + offset).cos();
        expect_singular(
            law.evaluate(0.0, &x, &(), &r),
            Singularity::OrthogonalThrust,
            dzz,
            1e-15,
        );
    }
    // Just inside and beyond the separatrix: regular, with the thrust changing sign.
    let inside = law
        .evaluate(0.0, &tilted(&r, half_pi - 0.2), &(), &r)
        .expect("regular");
    let beyond = law
        .evaluate(0.0, &tilted(&r, half_pi + 0.2), &(), &r)
        .expect("regular");
    assert!(inside.wrench.thrust > 0.0 && beyond.wrench.thrust < 0.0);
    assert!(beyond.diagnostics.singularity_margin < 0.0);
    // D_zᶻ → −1 still meets the decomposition's singularity.
    expect_singular(
        law.evaluate(0.0, &tilted(&r, core::f64::consts::PI), &(), &r),
        Singularity::AntipodalThrust,
        0.0,
        1e-15,
    );
    // The solved ξ₁ → 0: a reference in free fall (r̈_R = g) with zero error.
    let mut falling = hover();
    falling.position_derivatives[2] = standard_gravity();
    falling.specific_thrust = [0.0, 0.0, 0.0];
    let x = RigidBodyState::at_rest(*falling.position());
    expect_singular(
        law.evaluate(0.0, &x, &(), &falling),
        Singularity::FreeFall,
        0.0,
        1e-15,
    );
    // ... and nearly so: above a hover reference at rest, d̄̈ᶻ = −λ_{z,0}·d̄ᶻ; choose d̄ᶻ so
    // that the solved ξ₁ = 9.81 − 2.25·d̄ᶻ is 1e-3.
    let mut x = RigidBodyState::at_rest(*r.position());
    x.position_world.z += (9.81 - 1e-3) / 2.25;
    expect_singular(
        law.evaluate(0.0, &x, &(), &r),
        Singularity::FreeFall,
        1e-3,
        1e-12,
    );
}

fn assert_finite_output<Z: aerobat_core::State>(out: &ControlOutput<Z>) {
    let d: &Diagnostics = &out.diagnostics;
    assert!(out.wrench.is_finite(), "{out:?}");
    assert!(
        aerobat_core::Tangent::is_finite(&out.state_derivative),
        "{out:?}"
    );
    assert!(
        [
            d.tilt_angle,
            d.twist_angle,
            d.thrust_axis_alignment,
            d.free_fall_margin,
            d.singularity_margin
        ]
        .iter()
        .all(|v| v.is_finite())
            && d.position_error_reference.iter().all(|v| v.is_finite()),
        "{d:?}"
    );
}

#[derive(Default, Debug)]
struct Tally {
    ok: usize,
    singular: usize,
    non_finite: usize,
}

fn tally<Z: aerobat_core::State>(
    result: Result<ControlOutput<Z>, ControlError>,
    must_be_non_finite: bool,
    counts: &mut Tally,
) {
    match result {
        Ok(out) => {
            assert!(
                !must_be_non_finite,
                "a non-finite input was accepted: {out:?}"
            );
            assert_finite_output(&out);
            counts.ok += 1;
        }
        Err(ControlError::Singular { margin, .. }) => {
            assert!(
                !must_be_non_finite,
                "a non-finite input was reported singular"
            );
            assert!(!margin.is_nan());
            counts.singular += 1;
        }
        Err(ControlError::NonFinite { .. }) => counts.non_finite += 1,
        Err(e @ ControlError::ReferenceOrder { .. }) => {
            panic!("every sample here is complete: {e}")
        }
    }
}

/// One random evaluation problem of the sweep, of the given kind.
fn random_problem(
    rng: &mut TestRng,
    kind: usize,
) -> (RigidBodyState, Vector2<f64>, ReferenceSample, bool) {
    let reference = random_reference(rng);
    let mut r = reference.at(rng.random_range(0.0..3.0));
    let tilt_axis = horizontal_axis(rng);
    let sign = random_sign;
    let tilt = match kind {
        1 => core::f64::consts::PI - decade(rng, -9.0, 0.0),
        2 => core::f64::consts::FRAC_PI_2 + sign(rng) * decade(rng, -16.0, 0.0),
        _ => rng.random_range(0.0..core::f64::consts::PI),
    };
    let d = exp(&(tilt_axis * tilt)) * rot_z(rng.random_range(-3.2..3.2));
    let mut scale = 1.0;
    if kind == 3 {
        scale = decade(rng, 2.0, 8.0);
    }
    let mut x = RigidBodyState::new(
        r.position_derivatives[0] + random_vector(rng, 2.0 * scale),
        r.position_derivatives[1] + random_vector(rng, 2.0 * scale),
        r.world_from_reference * d,
        random_vector(rng, 3.0 * scale.sqrt()),
    );
    let mut xi = Vector2::new(
        r.specific_thrust[0] + rng.random_range(-5.0..5.0),
        rng.random_range(-5.0..5.0) * scale,
    );
    let mut non_finite = false;
    match kind {
        4 => {
            // Zero or tiny thrust, and a reference in free fall.
            xi.x = sign(rng) * [0.0, 1e-300, 1e-12, 1e-3, 9.8e-3, 1.0e-2][rng.random_range(0..6)];
            r.position_derivatives[2] = r.gravity_world;
            x.position_world = r.position_derivatives[0] + random_vector(rng, 1e-9);
            x.velocity_world = r.position_derivatives[1];
        }
        5 => {
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..3)];
            match rng.random_range(0..7) {
                0 => x.position_world[rng.random_range(0..3)] = bad,
                1 => x.velocity_world[rng.random_range(0..3)] = bad,
                2 => x.omega_body[rng.random_range(0..3)] = bad,
                3 => xi[rng.random_range(0..2)] = bad,
                4 => r.position_derivatives[rng.random_range(0..7)][rng.random_range(0..3)] = bad,
                5 => r.omega_derivatives[rng.random_range(0..4)][rng.random_range(0..3)] = bad,
                _ => {
                    let mut m = x.world_from_body.into_inner();
                    m[(rng.random_range(0..3), rng.random_range(0..3))] = bad;
                    x.world_from_body = Rotation3::from_matrix_unchecked(m);
                }
            }
            // The quasi-static law has no state: a bad ξ is not an input to it.
            non_finite = true;
        }
        6 => {
            // Finite but overflowing references and states.
            let huge = decade(rng, 150.0, 308.0);
            r.position_derivatives[rng.random_range(0..7)][rng.random_range(0..3)] =
                sign(rng) * huge;
            r.omega_derivatives[rng.random_range(0..4)][rng.random_range(0..3)] =
                sign(rng) * huge.sqrt();
            x.omega_body[rng.random_range(0..3)] = sign(rng) * huge.sqrt();
        }
        _ => {}
    }
    (x, xi, r, non_finite)
}

/// Test (e): 5·10⁴ random problems into each law (10⁵ evaluations), among them near-singular
/// attitudes, huge errors, zero thrust, NaN/∞ inputs and overflowing values; every result is a
/// finite output or a typed error.
#[test]
fn no_nan_ever_leaves_a_controller() {
    let dynamic = dynamic();
    let quasi_static = quasi_static();
    let mut rng = seeded(2024);
    let (mut dyn_counts, mut qs_counts) = (Tally::default(), Tally::default());
    let problems = 50_000;
    for i in 0..problems {
        let kind = i % 7;
        let (x, xi, r, non_finite) = random_problem(&mut rng, kind);
        tally(
            dynamic.evaluate(0.0, &x, &xi, &r),
            non_finite,
            &mut dyn_counts,
        );
        let xi_only = non_finite
            && !xi.iter().all(|v| v.is_finite())
            && aerobat_core::State::is_finite(&x)
            && r.is_finite();
        tally(
            quasi_static.evaluate(0.0, &x, &(), &r),
            non_finite && !xi_only,
            &mut qs_counts,
        );
    }
    eprintln!("no-NaN sweep: dynamic {dyn_counts:?}, quasi-static {qs_counts:?}");
    for c in [&dyn_counts, &qs_counts] {
        assert_eq!(c.ok + c.singular + c.non_finite, problems);
        // Every outcome occurs, so the sweep does reach the singular sets and the guards.
        assert!(c.ok > problems / 4 && c.singular > 1000 && c.non_finite > problems / 10);
    }
}

/// Test (f), the paper's invariance claim: rotating the whole problem (state, reference and
/// gravity) by any Q and translating it leaves the quasi-static wrench and d̄ unchanged. The
/// dynamic feedback's world-axis gains break this unless they are isotropic; with different x
/// and y poles even a yaw changes its wrench (so the check can fail).
#[test]
fn quasi_static_feedback_is_invariant_under_rotations_and_translations() {
    let mut rng = seeded(99);
    let qs = QuasiStaticFeedback::new(
        params(),
        QuasiStaticGains::from_axis_poles(
            &[Pole::Real(-2.0), Pole::Real(-1.0)],
            [
                &[Pole::Real(-1.0); 4],
                &[Pole::ConjugatePair { re: -1.5, im: 0.7 }; 2],
            ],
            &[Pole::Real(-1.5); 2],
        )
        .expect("stable"),
    );
    let anisotropic = DynamicFeedback::new(
        params(),
        DynamicGains::from_axis_poles(
            [
                &[Pole::Real(-1.0); 4],
                &[Pole::Real(-2.0); 4],
                &[Pole::Real(-1.5); 4],
            ],
            &[Pole::Real(-1.5); 2],
        )
        .expect("stable"),
    );
    let mut checked = 0;
    let mut dynamic_changed = 0;
    for i in 0..400 {
        let (x, xi, r, _) = random_problem(&mut rng, 0);
        let Ok(base) = qs.evaluate(0.0, &x, &(), &r) else {
            continue;
        };
        // Half the cases a yaw about the world vertical (gravity unchanged), half any rotation.
        let q = if i % 2 == 0 {
            rot_z(rng.random_range(-3.2..3.2))
        } else {
            exp(&random_vector(&mut rng, 3.0))
        };
        let p = random_vector(&mut rng, 100.0);
        let mut r2 = r;
        for (k, v) in r2.position_derivatives.iter_mut().enumerate() {
            *v = q * *v + if k == 0 { p } else { Vector3::zeros() };
        }
        r2.world_from_reference = q * r.world_from_reference;
        r2.gravity_world = q * r.gravity_world;
        let x2 = RigidBodyState::new(
            q * x.position_world + p,
            q * x.velocity_world,
            q * x.world_from_body,
            x.omega_body,
        );
        let moved = qs.evaluate(0.0, &x2, &(), &r2).expect("same configuration");
        let scale = base
            .wrench
            .thrust
            .abs()
            .max(base.wrench.torque_body.norm())
            .max(1.0);
        assert!((moved.wrench.thrust - base.wrench.thrust).abs() < 1e-12 * scale);
        assert!((moved.wrench.torque_body - base.wrench.torque_body).norm() < 1e-12 * scale);
        let d = &base.diagnostics.position_error_reference;
        assert!(
            (moved.diagnostics.position_error_reference - d).norm() < 1e-12 * d.norm().max(1.0)
        );
        checked += 1;
        if i % 2 == 0
            && let (Ok(a), Ok(b)) = (
                anisotropic.evaluate(0.0, &x, &xi, &r),
                anisotropic.evaluate(0.0, &x2, &xi, &r2),
            )
            && (a.wrench.torque_body - b.wrench.torque_body).norm() > 1e-6
        {
            dynamic_changed += 1;
        }
    }
    assert!(checked > 300, "only {checked} regular cases");
    assert!(
        dynamic_changed > 100,
        "the anisotropic dynamic law looked invariant ({dynamic_changed})"
    );
}

/// The diagnostics of both laws against independent computations.
#[test]
fn diagnostics_report_the_documented_quantities() {
    let mut rng = seeded(7);
    let (dynamic, quasi_static) = (dynamic(), quasi_static());
    let mut seen = 0;
    for _ in 0..200 {
        let (x, xi, r, _) = random_problem(&mut rng, 0);
        let d = r.world_from_reference.inverse() * x.world_from_body;
        let tt = TiltTwist::from_rotation(&d).expect("random tilts avoid π");
        let d_bar =
            r.world_from_reference.inverse() * (x.position_world - r.position_derivatives[0]);
        let alpha = d[(2, 2)].clamp(-1.0, 1.0).acos();
        let check = |g: &Diagnostics, margin: f64, xi1: f64| {
            assert!((g.tilt_angle - alpha).abs() < 1e-7);
            assert_eq!(g.twist_angle, tt.twist());
            assert!((g.thrust_axis_alignment - d[(2, 2)]).abs() < 1e-15);
            assert!((g.singularity_margin - margin).abs() < 1e-14);
            assert!((g.free_fall_margin - xi1).abs() < 1e-14 * xi1.abs().max(1.0));
            assert!((g.position_error_reference - d_bar).norm() < 1e-13 * d_bar.norm().max(1.0));
        };
        if let Ok(out) = dynamic.evaluate(0.0, &x, &xi, &r) {
            check(&out.diagnostics, 1.0 + d[(2, 2)], xi.x);
            seen += 1;
        }
        if let Ok(out) = quasi_static.evaluate(0.0, &x, &(), &r) {
            check(&out.diagnostics, d[(2, 2)], out.wrench.thrust / 0.8);
            seen += 1;
        }
    }
    assert!(seen > 300);
}

#[test]
fn initial_state_and_exact_held_update() {
    let r = hover();
    let mut r2 = r;
    r2.specific_thrust = [11.0, -0.4, 0.3];
    let x = RigidBodyState::at_rest(*r.position());
    let law = dynamic();
    assert_eq!(*law.initial_thrust(), InitialThrust::Nominal);
    assert_eq!(law.initial_state(0.0, &x, &r2), Vector2::new(11.0, -0.4));
    let explicit = law.with_initial_thrust(InitialThrust::Explicit(Vector2::new(3.0, 2.0)));
    assert_eq!(explicit.initial_state(0.0, &x, &r2), Vector2::new(3.0, 2.0));
    // Held update: exact for ξ̈₁ = u constant, hence additive in h (explicit Euler is not).
    let z = Vector2::new(9.0, 0.5);
    let out = law
        .evaluate(
            0.0,
            &RigidBodyState::at_rest(Vector3::new(0.3, -0.2, 1.1)),
            &z,
            &r,
        )
        .expect("regular");
    let u = out.state_derivative.y;
    assert!(u.abs() > 1e-3, "the test needs a nonzero input, got {u}");
    let (h1, h2) = (0.004, 0.011);
    let once = law.advance_held(&z, &out, h1 + h2);
    let mid = law.advance_held(&z, &out, h1);
    let out_mid = ControlOutput {
        state_derivative: Vector2::new(mid.y, u),
        ..out.clone()
    };
    let twice = law.advance_held(&mid, &out_mid, h2);
    assert!((once - twice).norm() < 1e-15);
    let h = h1 + h2;
    assert!((once - Vector2::new(z.x + h * z.y + 0.5 * h * h * u, z.y + h * u)).norm() < 1e-15);
}

/// The controllers use their own model (m, Θ): the thrust scales with the model mass and the
/// torque with the model inertia, for the same state and reference.
#[test]
fn controllers_use_their_own_model_parameters() {
    let r = hover();
    let mut x = RigidBodyState::at_rest(Vector3::new(0.2, -0.1, 1.05));
    x.omega_body = Vector3::new(0.1, 0.2, -0.3);
    let light = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]).expect("valid");
    let heavy = RigidBodyParams::diagonal(1.6, [0.010, 0.010, 0.018]).expect("valid");
    let a = QuasiStaticFeedback::new(light, QuasiStaticGains::default())
        .evaluate(0.0, &x, &(), &r)
        .expect("regular");
    let b = QuasiStaticFeedback::new(heavy, QuasiStaticGains::default())
        .evaluate(0.0, &x, &(), &r)
        .expect("regular");
    assert!((b.wrench.thrust - 2.0 * a.wrench.thrust).abs() < 1e-12);
    assert!((b.wrench.torque_body - a.wrench.torque_body * 2.0).norm() < 1e-12);
}

/// The orders the laws declare, and the quasi-static law refusing a snap-order sample with a
/// typed error (it would otherwise read ω̄̈_R = ω̄⃛_R = 0) while the dynamic law, which needs
/// no more, gives the same command from a snap sample as from the full one.
#[test]
fn laws_declare_and_check_their_reference_order() {
    use aerobat_core::{ReferenceOrder, State};
    let reference = SyntheticReference::wavy();
    let full = reference.at(0.7);
    let mut snap = full;
    snap.order = ReferenceOrder::Snap;
    snap.omega_derivatives[2] = Vector3::zeros();
    snap.omega_derivatives[3] = Vector3::zeros();
    snap.position_derivatives[5] = Vector3::zeros();
    snap.position_derivatives[6] = Vector3::zeros();
    let x = RigidBodyState::new(
        full.position() + Vector3::new(0.1, -0.2, 0.05),
        full.velocity() + Vector3::new(0.0, 0.1, 0.0),
        full.world_from_reference * exp(&Vector3::new(0.1, 0.05, -0.3)),
        Vector3::new(0.2, 0.1, -0.1),
    );
    let quasi_static = QuasiStaticFeedback::new(params(), QuasiStaticGains::default());
    assert_eq!(quasi_static.reference_order(), ReferenceOrder::Full);
    assert!(quasi_static.evaluate(0.7, &x, &(), &full).is_ok());
    assert_eq!(
        quasi_static.evaluate(0.7, &x, &(), &snap).unwrap_err(),
        ControlError::ReferenceOrder {
            needed: ReferenceOrder::Full,
            provided: ReferenceOrder::Snap,
        }
    );
    let dynamic = DynamicFeedback::new(params(), DynamicGains::default());
    assert_eq!(dynamic.reference_order(), ReferenceOrder::Snap);
    let z = dynamic.initial_state(0.7, &x, &full);
    assert!(z.is_finite());
    let from_full = dynamic.evaluate(0.7, &x, &z, &full).expect("regular");
    let from_snap = dynamic.evaluate(0.7, &x, &z, &snap).expect("regular");
    assert_eq!(from_full.wrench, from_snap.wrench);
    assert_eq!(from_full.state_derivative, from_snap.state_derivative);
}
