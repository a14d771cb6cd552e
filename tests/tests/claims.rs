//! The paper's other claims, end to end through plant, reference, controller and simulator:
//! acrobatics (both moving-frame laws fly a vertical loop upside down and converge), the
//! singular sets are where the paper puts them (typed errors with margins, never NaN), the
//! quasi-static feedback is invariant under rotations about the vertical and translations, and
//! the laws stay bounded under model mismatch and gusty wind (the numbers are printed for
//! docs/verification.md: `cargo test -p aerobat-tests --release --test claims -- --nocapture`).

use aerobat_control::{DynamicFeedback, DynamicGains, QuasiStaticFeedback, QuasiStaticGains};
use aerobat_core::{
    ControlError, Controller, Reference, RigidBodyParams, Singularity, standard_gravity,
};
use aerobat_flat::{FlatReference, Heading, Hover, PaperCycloid, PositionJet, PositionTrajectory};
use aerobat_plant::{Quadrotor, QuadrotorParams, Wind};
use aerobat_sim::{SimError, TraceRow};
use aerobat_tests::{InitialError, Scenario, fly, loop_scenario, paper_scenario};
use nalgebra::{Rotation3, Vector3};

fn model() -> RigidBodyParams {
    *Quadrotor::reference().params().rigid_body()
}

fn dynamic() -> DynamicFeedback {
    DynamicFeedback::new(model(), DynamicGains::default())
}

fn quasi_static() -> QuasiStaticFeedback {
    QuasiStaticFeedback::new(model(), QuasiStaticGains::default())
}

struct Flight {
    min_thrust_axis_z: f64,
    min_alignment: f64,
    min_free_fall_margin: f64,
    final_error: f64,
}

fn summarize(rows: &[TraceRow]) -> Flight {
    assert!(!rows.is_empty());
    Flight {
        min_thrust_axis_z: rows
            .iter()
            .map(|r| r.rigid_body.thrust_axis_world().z)
            .fold(f64::INFINITY, f64::min),
        min_alignment: rows
            .iter()
            .map(|r| r.thrust_axis_alignment)
            .fold(f64::INFINITY, f64::min),
        min_free_fall_margin: rows
            .iter()
            .map(|r| r.diagnostics.free_fall_margin)
            .fold(f64::INFINITY, f64::min),
        final_error: rows.last().expect("rows").position_error_world.norm(),
    }
}

#[test]
fn both_laws_fly_the_loop_upside_down_and_converge() {
    let mut scenario = loop_scenario(Vector3::new(0.2, 0.3, 0.1), 0.5);
    scenario.duration = 20.0;
    for (name, result) in [
        (
            "dynamic",
            fly(Quadrotor::reference(), dynamic(), &scenario, 2e-3),
        ),
        (
            "quasi-static",
            fly(Quadrotor::reference(), quasi_static(), &scenario, 2e-3),
        ),
    ] {
        let (rows, status) = result;
        status.unwrap_or_else(|e| panic!("{name}: {e}"));
        let f = summarize(&rows);
        println!(
            "{name}/loop: min body e_z·world e_z {:.4}, min D_zz {:.3}, min free-fall margin {:.2} m/s², final |d| {:.2e} m",
            f.min_thrust_axis_z, f.min_alignment, f.min_free_fall_margin, f.final_error
        );
        assert!(f.min_thrust_axis_z < -0.9, "{name}: never upside down");
        assert!(
            f.final_error < 1e-6,
            "{name}: final error {:e}",
            f.final_error
        );
        // Margins stay away from the singular sets: 1 + D_zz for the dynamic law, D_zz for the
        // quasi-static one, and the thrust away from zero for both.
        assert!(
            f.min_alignment > 0.2,
            "{name}: D_zz reached {}",
            f.min_alignment
        );
        assert!(f.min_free_fall_margin > 5.0);
    }
}

#[test]
fn quasi_static_law_stops_at_its_separatrix_with_a_typed_error() {
    // From d(0) = (0.3, 0, 0.2) on the loop the prescribed lateral response in the fast-turning
    // reference frame (ω̄ = 6.8 rad/s) tilts the body through 90° from ē_z: D_zz → 0, the
    // separatrix of §4.2. The dynamic feedback flies the same start without trouble.
    let scenario = loop_scenario(Vector3::new(0.3, 0.0, 0.2), 0.5);
    let (rows, status) = fly(Quadrotor::reference(), quasi_static(), &scenario, 1e-3);
    let Err(SimError::Control { t, source, .. }) = status else {
        panic!("expected a control error, got {status:?}");
    };
    let ControlError::Singular {
        singularity: Singularity::OrthogonalThrust,
        margin,
    } = source
    else {
        panic!("expected the orthogonal-thrust singularity, got {source:?}");
    };
    println!(
        "quasi-static/loop from (0.3, 0, 0.2): stops at t = {t:.4} s, D_zz margin {margin:.2e}"
    );
    assert!(margin.abs() < 0.05);
    assert!(rows.iter().all(TraceRow::is_finite));
    assert!((rows.last().expect("partial trace").t - t).abs() < 1.5e-3);
    let last = rows.last().expect("partial trace");
    assert!(last.thrust_axis_alignment.abs() < 0.2);

    let (_, status) = fly(Quadrotor::reference(), dynamic(), &scenario, 1e-3);
    status.expect("the dynamic feedback flies it");
}

#[test]
fn a_singular_set_crossed_between_two_evaluations_is_a_typed_error_not_a_blow_up() {
    // Hover 50 m below the start: the quasi-static solve (and the inertial one, the same solve
    // in the world frame) commands a downward pull, thrust < 0, and comes back up through zero
    // thrust within one 1 ms step, so no evaluation lands within the free-fall threshold. With
    // a 1 m lateral offset the body whips about as ξ₁ nears zero and its thrust axis passes
    // orthogonal to ē_z (the horizontal, inertial) within one step. Both used to end, 2 ms
    // later, in a "non-finite wrench"; now the crossing itself stops the run, with the margins
    // on either side.
    let hover = || {
        FlatReference::new(
            Hover::new(Vector3::new(0.0, 0.0, 1.0)),
            Heading::Fixed {
                direction_world: Vector3::x(),
            },
            standard_gravity(),
        )
        .expect("hover with fixed heading")
    };
    let above = |offset: Vector3<f64>| Scenario {
        name: "hover from above",
        reference: Box::new(hover()),
        t0: 0.0,
        duration: 2.0,
        error: InitialError::offset(offset, 0.0),
    };
    let inertial = aerobat_control::InertialQuasiStatic::new(model(), QuasiStaticGains::default());
    for (offset, quasi_static_set, inertial_set) in [
        (
            Vector3::new(0.0, 0.0, 50.0),
            Singularity::FreeFall,
            Singularity::FreeFall,
        ),
        (
            Vector3::new(1.0, 0.0, 50.0),
            Singularity::OrthogonalThrust,
            Singularity::HorizontalThrust,
        ),
    ] {
        let scenario = above(offset);
        for (name, set, (rows, status)) in [
            (
                "quasi-static",
                quasi_static_set,
                fly(Quadrotor::reference(), quasi_static(), &scenario, 1e-3),
            ),
            (
                "inertial",
                inertial_set,
                fly(Quadrotor::reference(), inertial, &scenario, 1e-3),
            ),
        ] {
            let Err(err) = status else {
                panic!("{name} from {offset:?}: flew through a singular set");
            };
            println!("{name} from {offset:?} above the hover point: {err}");
            let SimError::SingularCrossing {
                singularity,
                stage_t,
                t_before,
                margin_before,
                margin_after,
                ..
            } = err
            else {
                panic!("{name} from {offset:?}: expected a crossing, got {err}");
            };
            assert_eq!(singularity, set, "{name} from {offset:?}: {err}");
            assert!(margin_before * margin_after < 0.0, "{err}");
            assert!(stage_t > t_before && stage_t - t_before <= 1e-3 * (1.0 + 1e-9));
            assert!(rows.iter().all(TraceRow::is_finite));
            assert!((rows.last().expect("partial trace").t - t_before).abs() < 1e-12);
        }
    }
    // The dynamic feedback integrates ξ₁, so its thrust cannot jump over zero: its own
    // threshold stops the vertical case.
    let (_, status) = fly(
        Quadrotor::reference(),
        dynamic(),
        &above(Vector3::new(0.0, 0.0, 50.0)),
        1e-3,
    );
    assert!(
        matches!(
            status,
            Err(SimError::Control {
                source: ControlError::Singular {
                    singularity: Singularity::FreeFall,
                    ..
                },
                ..
            })
        ),
        "{status:?}"
    );
    let (_, status) = fly(
        Quadrotor::reference(),
        dynamic(),
        &above(Vector3::new(1.0, 0.0, 50.0)),
        1e-3,
    );
    status.expect("the dynamic feedback flies the offset start");
}

#[test]
fn dynamic_law_refuses_a_thrust_axis_antipodal_to_the_reference() {
    // Hover with the body flipped by 180° − 0.01°: 1 + D_zz ≈ 1.5e-8.
    let reference = FlatReference::new(
        Hover::new(Vector3::new(0.0, 0.0, 1.0)),
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("hover with fixed heading");
    let r0 = reference.sample(0.0).expect("t0");
    let mut x0 = Scenario {
        name: "flipped",
        reference: Box::new(r0),
        t0: 0.0,
        duration: 1.0,
        error: InitialError::none(),
    }
    .initial_state(&r0);
    x0.world_from_body *=
        Rotation3::from_axis_angle(&Vector3::x_axis(), core::f64::consts::PI - 1e-4);
    let result = dynamic().evaluate(0.0, &x0, &nalgebra::Vector2::new(9.81, 0.0), &r0);
    match result {
        Err(ControlError::Singular {
            singularity: Singularity::AntipodalThrust,
            margin,
        }) => assert!((0.0..1e-6).contains(&margin), "margin {margin}"),
        other => panic!("expected AntipodalThrust, got {other:?}"),
    }
}

/// r(t) = r₀ + ½·g·t² around t = 1 s: exactly free fall at every instant.
struct Ballistic;

impl PositionTrajectory for Ballistic {
    fn position_jet(&self, t: f64) -> PositionJet {
        let g = standard_gravity();
        let mut jet = [Vector3::zeros(); 7];
        jet[0] = Vector3::new(0.0, 0.0, 10.0) + g * (0.5 * t * t);
        jet[1] = g * t;
        jet[2] = g;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}

#[test]
fn a_free_fall_reference_is_refused() {
    let refused = match FlatReference::new(Ballistic, Heading::Velocity, standard_gravity()) {
        Err(e) => format!("{e}"),
        Ok(reference) => match reference.sample(0.5) {
            Err(e) => format!("{e}"),
            Ok(r) => panic!("free fall sampled as {r:?}"),
        },
    };
    assert!(refused.contains("free fall"), "{refused}");
}

/// A trajectory rotated about the world vertical by `yaw` and translated by `offset`.
struct Moved<T> {
    inner: T,
    rotation: Rotation3<f64>,
    offset: Vector3<f64>,
}

impl<T: PositionTrajectory> PositionTrajectory for Moved<T> {
    fn position_jet(&self, t: f64) -> PositionJet {
        let mut jet = self.inner.position_jet(t);
        for v in &mut jet {
            *v = self.rotation * *v;
        }
        jet[0] += self.offset;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        self.inner.time_span()
    }
}

#[test]
fn quasi_static_feedback_is_invariant_under_yaw_rotations_and_translations() {
    let base = paper_scenario();
    let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.7);
    let moved_reference = FlatReference::new(
        Moved {
            inner: PaperCycloid::default(),
            rotation,
            offset: Vector3::new(3.0, -2.0, 1.5),
        },
        Heading::Velocity,
        standard_gravity(),
    )
    .expect("moved cycloid");
    let moved = Scenario {
        name: "paper-moved",
        reference: Box::new(moved_reference),
        error: InitialError::offset(rotation * base.error.position, base.error.twist),
        ..paper_scenario()
    };
    let (a, sa) = fly(Quadrotor::reference(), quasi_static(), &base, 2e-3);
    let (b, sb) = fly(Quadrotor::reference(), quasi_static(), &moved, 2e-3);
    sa.expect("base run");
    sb.expect("moved run");
    assert_eq!(a.len(), b.len());
    let mut worst: f64 = 0.0;
    for (ra, rb) in a.iter().zip(&b) {
        worst = worst
            .max((ra.position_error_reference - rb.position_error_reference).amax())
            .max((ra.tilt_angle - rb.tilt_angle).abs())
            .max((ra.twist_angle - rb.twist_angle).abs())
            .max((ra.wrench_cmd.thrust - rb.wrench_cmd.thrust).abs() / 10.0);
    }
    println!("quasi-static invariance: max |Δ(d̄, α, δ)| = {worst:.2e}");
    assert!(worst < 1e-10, "invariance broken by {worst:e}");
}

#[test]
fn both_laws_stay_bounded_under_model_mismatch_and_gusty_wind() {
    // The plant is 20 % heavier and 30 % more inert than the controllers' model, with body drag
    // and a 2 m/s gusting wind; the controllers keep the nominal model.
    let nominal = model();
    let true_body = RigidBodyParams::new(nominal.mass() * 1.2, nominal.inertia() * 1.3)
        .expect("scaled params are valid");
    let params = QuadrotorParams::new(true_body, Quadrotor::reference().params().mixer().clone())
        .with_body_drag([0.1, 0.1, 0.2])
        .expect("drag");
    let wind = Wind::gust(
        Vector3::new(2.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.3),
        2.0,
        0.0,
    )
    .expect("gust");
    let plant = || Quadrotor::new(params.clone()).with_wind(wind.clone());
    let mut loop_ = loop_scenario(Vector3::new(0.2, 0.3, 0.1), 0.5);
    loop_.duration = 15.0;
    for scenario in [paper_scenario(), loop_] {
        for (name, (rows, status)) in [
            ("dynamic", fly(plant(), dynamic(), &scenario, 2e-3)),
            (
                "quasi-static",
                fly(plant(), quasi_static(), &scenario, 2e-3),
            ),
        ] {
            if let Err(e) = &status {
                // Measured: on the 2 g loop the quasi-static law's thrust solve carries the
                // frame's transport terms (|ω̄_R|² ≈ 46 s⁻² times the error), so near the top
                // the mismatch tilts the body through 90° from ē_z within one step (D_zz
                // crosses zero between two stages); the run stops at that crossing.
                println!(
                    "{name}/{} with +20 % mass, +30 % inertia, 2 m/s gusts: stopped: {e}",
                    scenario.name
                );
                assert!(
                    name == "quasi-static" && scenario.name == "loop",
                    "{name}/{}: {e}",
                    scenario.name
                );
                assert!(
                    matches!(
                        e,
                        SimError::SingularCrossing {
                            singularity: Singularity::OrthogonalThrust,
                            ..
                        }
                    ),
                    "{name}/{}: {e}",
                    scenario.name
                );
                assert!(rows.iter().all(TraceRow::is_finite));
                continue;
            }
            let third = rows.len() / 3;
            let max_norm = |rows: &[TraceRow]| {
                rows.iter()
                    .map(|r| r.position_error_world.norm())
                    .fold(0.0, f64::max)
            };
            let middle_max = max_norm(&rows[third..2 * third]);
            let steady_max = max_norm(&rows[2 * third..]);
            let rms = (rows[2 * third..]
                .iter()
                .map(|r| r.position_error_world.norm_squared())
                .sum::<f64>()
                / (rows.len() - 2 * third) as f64)
                .sqrt();
            println!(
                "{name}/{} with +20 % mass, +30 % inertia, 2 m/s gusts: steady |d| max {steady_max:.3} m, rms {rms:.3} m (last third)",
                scenario.name
            );
            // Bounded: no growth from the middle third to the last, and no blow-up. (Without
            // integral action a 20 % mass error leaves a static offset; for the dynamic law it
            // is Λ₂/Λ₀·g·Δm/m = 13.5/5.06·9.81·0.2/1.0 ≈ 5.2 m along the thrust axis.)
            assert!(
                steady_max <= 1.05 * middle_max + 0.05,
                "{name}/{}: error still growing ({middle_max} -> {steady_max} m)",
                scenario.name
            );
            assert!(
                steady_max < 10.0,
                "{name}/{}: not bounded ({steady_max} m)",
                scenario.name
            );
        }
    }
}
