//! Tests of the baselines that need only the law (no integrator): the singular sets against
//! their closed-form margins, the diagnostics against independent computations, the no-NaN
//! sweep over random, near-singular and non-finite problems, and the snap order every baseline
//! reads. The closed-loop tests (exact jets against finite differences along the closed loop,
//! the inertial law's and the exact Euler cascade's error dynamics, tracking, and the singular
//! instants on the vertical loop) fly the real plant and simulator in the `aerobat-tests` crate
//! (`tests/tests/baselines.rs`).

use core::f64::consts::{FRAC_PI_2, PI};

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceSample, RigidBodyParams,
    RigidBodyState, Singularity, standard_gravity,
};
use aerobat_so3::{TiltTwist, exp, rot_z};
use aerobat_testkit::{
    TestRng, decade, horizontal_axis, random_reference, random_sign, random_vector, seeded,
};
use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::RngExt;

use super::desired_force;
use crate::{
    BaselineThresholds, EulerCascade, EulerFeedforward, EulerGains, InertialQuasiStatic,
    LeeAttitude, LeeController, LeeGains, QuasiStaticFeedback, QuasiStaticGains,
};

const G: f64 = 9.81;

/// The reference vehicle's model (m = 0.8 kg).
fn vehicle() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]).expect("valid")
}

type Law = Box<dyn Controller<State = ()>>;

/// The five baseline configurations with their default gains for the reference vehicle.
fn baselines() -> Vec<(&'static str, Law)> {
    let p = vehicle();
    vec![
        ("lee", Box::new(LeeController::with_default_gains(p))),
        (
            "lee-full",
            Box::new(
                LeeController::with_default_gains(p).with_attitude(LeeAttitude::FullReference),
            ),
        ),
        (
            "inertial",
            Box::new(InertialQuasiStatic::with_default_gains(p)),
        ),
        ("euler", Box::new(EulerCascade::with_default_gains(p))),
        (
            "euler-exact",
            Box::new(EulerCascade::with_default_gains(p).with_feedforward(EulerFeedforward::Exact)),
        ),
    ]
}

// ---------------------------------------------------------------------------------------------
// Singular sets, diagnostics and the no-NaN sweep.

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

fn hover() -> ReferenceSample {
    ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity())
}

/// A rotation whose first column is `axis` (unit).
fn frame_with_first_axis(axis: &Vector3<f64>) -> Rotation3<f64> {
    let helper = if axis.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    let y = axis.cross(&helper).normalize();
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[*axis, y, axis.cross(&y)]))
}

#[test]
fn lee_singular_sets() {
    let law = LeeController::with_default_gains(vehicle());
    let kx = law.gains().position().coefficients()[0];
    // F_d → 0: a hover reference with the body 9.81/k_x − m̃ above it: ‖A‖ = m̃ exactly.
    for wanted in [0.0, 1e-6, 5e-3, 9e-3] {
        let mut x = RigidBodyState::at_rest(*hover().position());
        x.position_world.z += (G - wanted) / kx;
        expect_singular(
            law.evaluate(0.0, &x, &(), &hover()),
            Singularity::FreeFall,
            wanted,
            1e-14,
        );
    }
    // b₃d ∥ b₁: rotate the reference so that ē_x makes the angle ε with F_d.
    let x = RigidBodyState::at_rest(Vector3::new(0.3, -0.2, 1.1));
    for eps in [0.0, 1e-9, 5e-4, 2e-3] {
        let mut r = hover();
        let n = desired_force(law.gains().position(), &x, &r).normalize();
        let frame = frame_with_first_axis(&n);
        let tilted = frame * exp(&Vector3::new(0.0, 0.0, eps));
        r.world_from_reference = tilted;
        let margin = eps.sin();
        if eps < 1e-3 {
            expect_singular(
                law.evaluate(0.0, &x, &(), &r),
                Singularity::HeadingUndefined,
                margin,
                1e-15,
            );
        } else {
            let out = law.evaluate(0.0, &x, &(), &r).expect("above the threshold");
            assert!((out.diagnostics.singularity_margin - margin).abs() < 1e-15);
        }
        // Full-reference mode has no heading construction: regular, margin 1.
        let full = law.with_attitude(LeeAttitude::FullReference);
        let out = full.evaluate(0.0, &x, &(), &r).expect("regular");
        assert_eq!(out.diagnostics.singularity_margin, 1.0);
    }
    // A 180° attitude error is regular for Lee (e_R = 0 there), and the thrust reverses.
    let mut x = RigidBodyState::at_rest(*hover().position());
    x.world_from_body = hover().world_from_reference * exp(&Vector3::new(PI, 0.0, 0.0));
    let out = law.evaluate(0.0, &x, &(), &hover()).expect("regular");
    assert!(out.wrench.thrust < 0.0 && out.wrench.torque_body.norm() < 1e-12);
    // Larger thresholds move the boundary.
    let strict = law.with_thresholds(BaselineThresholds::new(0.5, 0.1, 0.1).expect("valid"));
    let mut x = RigidBodyState::at_rest(*hover().position());
    x.position_world.z += (G - 0.4) / kx;
    expect_singular(
        strict.evaluate(0.0, &x, &(), &hover()),
        Singularity::FreeFall,
        0.4,
        1e-13,
    );
}

#[test]
fn euler_singular_sets() {
    let law = EulerCascade::with_default_gains(vehicle());
    let exact = law.with_feedforward(EulerFeedforward::Exact);
    let r = hover();
    // Pitch → ±90° (body x axis vertical), with some roll and yaw: margin cos θ ≥ 0.
    for (offset, sign) in [(0.0, 1.0), (1e-9, -1.0), (5e-3, 1.0), (9e-3, -1.0)] {
        let pitch = sign * (FRAC_PI_2 - offset);
        let mut x = RigidBodyState::at_rest(*r.position());
        x.world_from_body =
            rot_z(0.4) * exp(&Vector3::new(0.0, pitch, 0.0)) * exp(&Vector3::new(0.3, 0.0, 0.0));
        for l in [law, exact] {
            expect_singular(
                l.evaluate(0.0, &x, &(), &r),
                Singularity::GimbalLock,
                pitch.cos().abs(),
                1e-12,
            );
        }
    }
    let mut x = RigidBodyState::at_rest(*r.position());
    x.world_from_body = exp(&Vector3::new(0.0, FRAC_PI_2 - 0.05, 0.0));
    let out = law.evaluate(0.0, &x, &(), &r).expect("above the threshold");
    assert!((out.diagnostics.singularity_margin - 0.05f64.sin()).abs() < 1e-12);
    // Free fall of the desired force.
    let kp = law.gains().position().coefficients()[0];
    let mut x = RigidBodyState::at_rest(*r.position());
    x.position_world.z += (G - 2e-3) / kp;
    for l in [law, exact] {
        expect_singular(
            l.evaluate(0.0, &x, &(), &r),
            Singularity::FreeFall,
            2e-3,
            1e-13,
        );
    }
    // The exact feedforward needs the reference yaw: undefined at reference pitch 90°.
    let mut vertical = r;
    vertical.world_from_reference = exp(&Vector3::new(0.0, -FRAC_PI_2, 0.0));
    let x = RigidBodyState::at_rest(*r.position());
    let rho = vertical.world_from_reference.matrix()[(0, 0)]
        .hypot(vertical.world_from_reference.matrix()[(1, 0)]);
    expect_singular(
        exact.evaluate(0.0, &x, &(), &vertical),
        Singularity::HeadingUndefined,
        rho,
        1e-15,
    );
    assert!(law.evaluate(0.0, &x, &(), &vertical).is_ok());
    // ... and cos φ_d: a desired force horizontal and perpendicular to the heading.
    let mut sideways = r;
    sideways.position_derivatives[2] = Vector3::new(0.0, 5.0, 0.0) + r.gravity_world;
    sideways.world_from_reference = Rotation3::identity();
    expect_singular(
        exact.evaluate(0.0, &x, &(), &sideways),
        Singularity::GimbalLock,
        0.0,
        1e-15,
    );
}

#[test]
fn inertial_singular_sets() {
    let law = InertialQuasiStatic::with_default_gains(vehicle());
    let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
    let tilted = |angle: f64| {
        let mut x = RigidBodyState::at_rest(*r.position());
        x.world_from_body = rot_z(0.7) * exp(&Vector3::new(angle, 0.0, 0.0)) * rot_z(-0.2);
        x
    };
    for offset in [0.0, 1e-9, -5e-3, 9e-3] {
        let angle = FRAC_PI_2 + offset;
        expect_singular(
            law.evaluate(0.0, &tilted(angle), &(), &r),
            Singularity::HorizontalThrust,
            angle.cos(),
            1e-15,
        );
    }
    // Inside and beyond: regular, the thrust changes sign with R_zᶻ.
    let inside = law
        .evaluate(0.0, &tilted(FRAC_PI_2 - 0.2), &(), &r)
        .expect("regular");
    let beyond = law
        .evaluate(0.0, &tilted(FRAC_PI_2 + 0.2), &(), &r)
        .expect("regular");
    assert!(inside.wrench.thrust > 0.0 && beyond.wrench.thrust < 0.0);
    assert!((beyond.diagnostics.singularity_margin - (FRAC_PI_2 + 0.2).cos()).abs() < 1e-15);
    // The torsion feedback brings the antipodal set of D along; free fall as in §4.2.
    expect_singular(
        law.evaluate(0.0, &tilted(PI), &(), &r),
        Singularity::AntipodalThrust,
        0.0,
        1e-15,
    );
    let mut falling = r;
    falling.position_derivatives[2] = standard_gravity();
    let x = RigidBodyState::at_rest(*falling.position());
    expect_singular(
        law.evaluate(0.0, &x, &(), &falling),
        Singularity::FreeFall,
        0.0,
        1e-15,
    );
    // With R_R = I the law is the quasi-static one: same wrench for the same problem.
    let qs = QuasiStaticFeedback::new(vehicle(), QuasiStaticGains::default());
    let mut x = tilted(0.4);
    x.position_world += Vector3::new(0.2, -0.1, 0.3);
    x.omega_body = Vector3::new(0.3, -0.2, 0.1);
    let a = law.evaluate(0.0, &x, &(), &r).expect("regular");
    let b = qs.evaluate(0.0, &x, &(), &r).expect("regular");
    assert!((a.wrench.thrust - b.wrench.thrust).abs() < 1e-12);
    assert!((a.wrench.torque_body - b.wrench.torque_body).norm() < 1e-12);
}

/// The diagnostics of every baseline against independent computations on random problems,
/// and the default constructors.
#[test]
fn diagnostics_report_the_documented_quantities() {
    let mut rng = seeded(11);
    let p = vehicle();
    assert_eq!(
        LeeController::with_default_gains(p),
        LeeController::new(p, LeeGains::default())
    );
    assert_eq!(
        EulerCascade::with_default_gains(p),
        EulerCascade::new(p, EulerGains::default())
    );
    assert_eq!(
        InertialQuasiStatic::with_default_gains(p),
        InertialQuasiStatic::new(p, QuasiStaticGains::default())
    );
    let mut seen = [0usize; 5];
    for _ in 0..300 {
        let (x, r, _) = random_problem(&mut rng, 0);
        let d = r.world_from_reference.inverse() * x.world_from_body;
        let tt = TiltTwist::from_rotation(&d).expect("random tilts avoid π");
        let alpha = d[(2, 2)].clamp(-1.0, 1.0).acos();
        let d_bar =
            r.world_from_reference.inverse() * (x.position_world - r.position_derivatives[0]);
        let force = r.position_derivatives[2]
            - r.gravity_world
            - (x.position_world - r.position_derivatives[0]) * 2.25
            - (x.velocity_world - r.position_derivatives[1]) * 3.0;
        let m = x.world_from_body.matrix();
        let check = |g: &Diagnostics, margin: f64, free_fall: f64| {
            assert!((g.tilt_angle - alpha).abs() < 1e-7);
            assert_eq!(g.twist_angle, tt.twist());
            assert!((g.thrust_axis_alignment - d[(2, 2)]).abs() < 1e-15);
            assert!(
                (g.singularity_margin - margin).abs() < 1e-12,
                "{} vs {margin}",
                g.singularity_margin
            );
            assert!((g.free_fall_margin - free_fall).abs() < 1e-12 * free_fall.abs().max(1.0));
            assert!((g.position_error_reference - d_bar).norm() < 1e-12 * d_bar.norm().max(1.0));
        };
        for (i, (_, law)) in baselines().iter().enumerate() {
            let Ok(out) = law.evaluate(0.0, &x, &(), &r) else {
                continue;
            };
            let (margin, free_fall) = match i {
                0 => {
                    let b3 = force.normalize();
                    (
                        b3.cross(&r.world_from_reference.matrix().column(0).into_owned())
                            .norm(),
                        force.norm(),
                    )
                }
                1 => (1.0, force.norm()),
                2 => (m[(2, 2)], out.wrench.thrust / 0.8),
                _ => ((1.0 - m[(2, 0)] * m[(2, 0)]).sqrt(), force.norm()),
            };
            check(&out.diagnostics, margin, free_fall);
            seen[i] += 1;
        }
    }
    assert!(seen.iter().all(|&n| n > 150), "{seen:?}");
}

#[derive(Default, Debug)]
struct Tally {
    ok: usize,
    singular: [usize; 6],
    non_finite: usize,
}

fn singularity_index(s: Singularity) -> usize {
    match s {
        Singularity::FreeFall => 0,
        Singularity::AntipodalThrust => 1,
        Singularity::OrthogonalThrust => 2,
        Singularity::HorizontalThrust => 3,
        Singularity::GimbalLock => 4,
        Singularity::HeadingUndefined => 5,
    }
}

/// One random problem of the sweep, of the given kind: generic (0), near-antipodal D (1), body
/// thrust axis near horizontal (2), near gimbal lock (3), free fall (4), desired force near the
/// reference heading (5), reference near pitch 90° (6), NaN/∞ input (7), overflowing values (8).
fn random_problem(rng: &mut TestRng, kind: usize) -> (RigidBodyState, ReferenceSample, bool) {
    let reference = random_reference(rng);
    let mut r = reference.at(rng.random_range(0.0..3.0));
    let sign = random_sign;
    let yaw = |rng: &mut TestRng| rot_z(rng.random_range(-3.2..3.2));
    let tilt_axis = horizontal_axis(rng);
    let tilt = if kind == 1 {
        PI - decade(rng, -9.0, 0.0)
    } else {
        rng.random_range(0.0..PI)
    };
    let mut world_from_body = r.world_from_reference * exp(&(tilt_axis * tilt)) * yaw(rng);
    let near = |rng: &mut TestRng| FRAC_PI_2 + sign(rng) * decade(rng, -16.0, 0.0);
    match kind {
        2 => world_from_body = yaw(rng) * exp(&Vector3::new(near(rng), 0.0, 0.0)) * yaw(rng),
        3 => {
            world_from_body = yaw(rng)
                * exp(&Vector3::new(0.0, sign(rng) * near(rng), 0.0))
                * exp(&Vector3::new(rng.random_range(-3.2..3.2), 0.0, 0.0));
        }
        6 => {
            r.world_from_reference = yaw(rng) * exp(&Vector3::new(0.0, sign(rng) * near(rng), 0.0))
        }
        _ => {}
    }
    let mut x = RigidBodyState::new(
        r.position_derivatives[0] + random_vector(rng, 2.0),
        r.position_derivatives[1] + random_vector(rng, 2.0),
        world_from_body,
        random_vector(rng, 3.0),
    );
    let mut non_finite = false;
    match kind {
        4 => {
            r.position_derivatives[2] = r.gravity_world;
            let scale = decade(rng, -12.0, -2.0);
            x.position_world = r.position_derivatives[0] + random_vector(rng, scale);
            x.velocity_world = r.position_derivatives[1];
        }
        5 => {
            let n = desired_force(&crate::ScalarGains::default(), &x, &r).normalize();
            let eps = sign(rng) * decade(rng, -16.0, -1.0);
            r.world_from_reference = frame_with_first_axis(&n) * exp(&Vector3::new(0.0, 0.0, eps));
        }
        7 => {
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..3)];
            match rng.random_range(0..6) {
                0 => x.position_world[rng.random_range(0..3)] = bad,
                1 => x.velocity_world[rng.random_range(0..3)] = bad,
                2 => x.omega_body[rng.random_range(0..3)] = bad,
                3 => r.position_derivatives[rng.random_range(0..7)][rng.random_range(0..3)] = bad,
                4 => r.omega_derivatives[rng.random_range(0..4)][rng.random_range(0..3)] = bad,
                _ => {
                    let mut m = x.world_from_body.into_inner();
                    m[(rng.random_range(0..3), rng.random_range(0..3))] = bad;
                    x.world_from_body = Rotation3::from_matrix_unchecked(m);
                }
            }
            non_finite = true;
        }
        8 => {
            let huge = decade(rng, 150.0, 308.0);
            r.position_derivatives[rng.random_range(0..7)][rng.random_range(0..3)] =
                sign(rng) * huge;
            r.omega_derivatives[rng.random_range(0..4)][rng.random_range(0..3)] =
                sign(rng) * huge.sqrt();
            x.omega_body[rng.random_range(0..3)] = sign(rng) * huge.sqrt();
        }
        _ => {}
    }
    (x, r, non_finite)
}

/// Test (d): 3.6·10⁴ random problems into each of the five baseline configurations, among them
/// every near-singular kind, NaN/∞ inputs and overflowing values: every result is a finite
/// output (wrench and diagnostics) or a typed error, and every singular set is reached.
#[test]
fn no_nan_ever_leaves_a_baseline() {
    let laws = baselines();
    let mut rng = seeded(2025);
    let mut tallies: Vec<Tally> = laws.iter().map(|_| Tally::default()).collect();
    let problems = 36_000;
    for i in 0..problems {
        let (x, r, non_finite) = random_problem(&mut rng, i % 9);
        for ((_, law), tally) in laws.iter().zip(tallies.iter_mut()) {
            match law.evaluate(0.0, &x, &(), &r) {
                Ok(out) => {
                    assert!(!non_finite, "a non-finite input was accepted: {out:?}");
                    assert_finite(&out);
                    tally.ok += 1;
                }
                Err(ControlError::Singular {
                    singularity,
                    margin,
                }) => {
                    assert!(!non_finite && !margin.is_nan());
                    tally.singular[singularity_index(singularity)] += 1;
                }
                Err(ControlError::NonFinite { .. }) => tally.non_finite += 1,
                Err(e @ ControlError::ReferenceOrder { .. }) => {
                    panic!("every sample here is complete: {e}")
                }
            }
        }
    }
    for ((name, _), t) in laws.iter().zip(&tallies) {
        eprintln!("no-NaN sweep {name:>11}: {t:?}");
    }
    for ((name, _), t) in laws.iter().zip(&tallies) {
        assert_eq!(
            t.ok + t.singular.iter().sum::<usize>() + t.non_finite,
            problems
        );
        assert!(t.ok > problems / 3 && t.non_finite > problems / 10);
        // Lee's full-reference mode has no singular set at all.
        let free_falls = t.singular[singularity_index(Singularity::FreeFall)];
        assert!(
            *name == "lee-full" || free_falls > 100,
            "{name}: free fall not reached"
        );
    }
    let reached = |law: usize, s: Singularity| tallies[law].singular[singularity_index(s)] > 100;
    assert!(reached(0, Singularity::HeadingUndefined));
    assert!(reached(2, Singularity::HorizontalThrust) && reached(2, Singularity::AntipodalThrust));
    assert!(reached(3, Singularity::GimbalLock) && reached(4, Singularity::GimbalLock));
    assert!(reached(4, Singularity::HeadingUndefined));
}

fn assert_finite(out: &ControlOutput<()>) {
    let d = &out.diagnostics;
    assert!(out.wrench.is_finite(), "{out:?}");
    assert!(
        [
            d.tilt_angle,
            d.twist_angle,
            d.thrust_axis_alignment,
            d.free_fall_margin,
            d.singularity_margin
        ]
        .iter()
        .chain(d.position_error_reference.iter())
        .all(|v| v.is_finite()),
        "{d:?}"
    );
}

/// Every baseline says it needs only a snap-order sample, and gives the same command from one
/// (ω̄̈_R, ω̄⃛_R, r_R⁽⁵⁾, r_R⁽⁶⁾ zeroed) as from the full sample, on seeded regular problems.
#[test]
fn baselines_need_only_a_snap_order_reference() {
    let mut rng = seeded(99);
    let mut compared = 0;
    for _ in 0..200 {
        let (x, full, _) = random_problem(&mut rng, 0);
        let mut snap = full;
        snap.order = aerobat_core::ReferenceOrder::Snap;
        snap.omega_derivatives[2..].fill(Vector3::zeros());
        snap.position_derivatives[5..].fill(Vector3::zeros());
        for (name, law) in &baselines() {
            assert_eq!(
                law.reference_order(),
                aerobat_core::ReferenceOrder::Snap,
                "{name}"
            );
            match (
                law.evaluate(0.0, &x, &(), &full),
                law.evaluate(0.0, &x, &(), &snap),
            ) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a.wrench, b.wrench, "{name}");
                    compared += 1;
                }
                (Err(a), Err(b)) => assert_eq!(a, b, "{name}"),
                (a, b) => panic!("{name}: {a:?} vs {b:?}"),
            }
        }
    }
    assert!(compared > 500, "only {compared} regular evaluations");
}
