//! Tests of the mixer: 10⁴ seeded random commands per geometry never leave the box, the
//! reported saturation is the violation of A⁻¹w, the no-saturation case returns exactly A⁻¹w,
//! yaw torque is given up before thrust and roll/pitch (and by as little as possible), the
//! least-squares step is optimal against an independent projected-gradient solver, curated
//! closed-form cases, and the typed errors of limits and weights.

use aerobat_core::Wrench;
use approx::assert_relative_eq;
use nalgebra::{Matrix3, Matrix3x4, Vector3, Vector4};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::allocation::tests::random_geometry;
use crate::{Allocation, Mixer, PlantError, RotorLimits, SaturationPolicy, SaturationStage};

const A: f64 = 0.17;
const B: f64 = 0.016;

fn plus() -> Allocation {
    Allocation::plus(A, B).expect("valid")
}

fn reference_mixer(alloc: Allocation) -> Mixer {
    Mixer::new(alloc, RotorLimits::reference(), SaturationPolicy::default()).expect("valid")
}

/// Commands from gentle to far outside the rotors' reach.
fn random_command(rng: &mut Xoshiro256PlusPlus) -> Wrench {
    let scale = [0.05, 0.3, 1.5][rng.random_range(0..3)];
    let mut u = || 2.0 * rng.random::<f64>() - 1.0;
    Wrench::new(
        16.0 + 20.0 * u(),
        Vector3::new(scale * u(), scale * u(), 0.25 * scale * u()),
    )
}

fn in_box(limits: &RotorLimits, forces: &[f64; 4]) -> bool {
    forces.iter().all(|&f| limits.contains(f))
}

/// The policy's weighted rows W·B, rebuilt from the allocation matrix.
fn weighted_rows(
    alloc: &Allocation,
    thrust_weight: f64,
    roll_pitch_weight: f64,
) -> (Vector3<f64>, Matrix3x4<f64>) {
    let l = alloc.characteristic_arm_length();
    let w = Vector3::new(thrust_weight, roll_pitch_weight / l, roll_pitch_weight / l);
    (
        w,
        Matrix3::from_diagonal(&w) * alloc.matrix().fixed_rows::<3>(0),
    )
}

/// min ‖W(B F − u)‖² over the box by FISTA (accelerated projected gradient), an algorithm
/// independent of the mixer's active-set enumeration.
fn projected_gradient_cost(alloc: &Allocation, limits: &RotorLimits, u: &Vector3<f64>) -> f64 {
    let (w, wb) = weighted_rows(alloc, 1.0, 1.0);
    let target = w.component_mul(u);
    let h = wb.transpose() * wb;
    let lipschitz = 2.0 * h.symmetric_eigenvalues().max();
    let project = |f: Vector4<f64>| f.map(|c| limits.clamp(c));
    let mut x = project(Vector4::repeat(limits.max() * 0.5));
    let mut y = x;
    let mut t = 1.0_f64;
    for _ in 0..4000 {
        let grad = 2.0 * wb.transpose() * (wb * y - target);
        let next = project(y - grad / lipschitz);
        let t_next = 0.5 * (1.0 + (1.0 + 4.0 * t * t).sqrt());
        y = next + (next - x) * ((t - 1.0) / t_next);
        x = next;
        t = t_next;
    }
    (wb * x - target).norm_squared()
}

fn mixer_cost(alloc: &Allocation, forces: &[f64; 4], u: &Vector3<f64>) -> f64 {
    let (w, wb) = weighted_rows(alloc, 1.0, 1.0);
    (wb * Vector4::from(*forces) - w.component_mul(u)).norm_squared()
}

/// `true` when moving the yaw torque of `thrust_roll_pitch` from `yaw` towards `yaw_cmd` by
/// 1e-9 N·m leaves the box: the applied yaw was the closest feasible one.
fn yaw_is_closest(
    alloc: &Allocation,
    limits: &RotorLimits,
    thrust_roll_pitch: &Vector3<f64>,
    yaw: f64,
    yaw_cmd: f64,
) -> bool {
    let moved = yaw + 1e-9 * (yaw_cmd - yaw).signum();
    let w = Wrench::new(
        thrust_roll_pitch.x,
        Vector3::new(thrust_roll_pitch.y, thrust_roll_pitch.z, moved),
    );
    !in_box(limits, &alloc.forces_from_wrench(&w))
}

#[test]
fn random_commands_never_leave_the_box_and_priorities_hold() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2024);
    let allocations = [
        plus(),
        Allocation::x(A, B).expect("valid"),
        Allocation::from_geometry(random_geometry(&mut rng)).expect("valid"),
    ];
    for alloc in allocations {
        let mixer = reference_mixer(alloc);
        let limits = *mixer.limits();
        let mut counts = [0_usize; 3];
        let mut optimality_checks = 0;
        let mut worst_excess = f64::NEG_INFINITY;
        for _ in 0..10_000 {
            let cmd = random_command(&mut rng);
            let mix = mixer.mix(&cmd);
            let act = mix.actuation;
            assert!(in_box(&limits, &act.rotor_forces), "{cmd:?} -> {act:?}");
            let produced = alloc.wrench_from_forces(&act.rotor_forces);
            assert_relative_eq!(produced.thrust, act.wrench.thrust, epsilon = 1e-12);
            assert_relative_eq!(
                produced.torque_body,
                act.wrench.torque_body,
                epsilon = 1e-12
            );
            let exact = alloc.forces_from_wrench(&cmd);
            let violation = exact
                .iter()
                .map(|&f| (limits.min() - f).max(f - limits.max()).max(0.0))
                .fold(0.0, f64::max);
            assert_eq!(act.saturation, violation);
            assert_eq!(mix.stage == SaturationStage::Exact, violation == 0.0);
            let cmd_trp = Vector3::new(cmd.thrust, cmd.torque_body.x, cmd.torque_body.y);
            let got_trp = Vector3::new(
                act.wrench.thrust,
                act.wrench.torque_body.x,
                act.wrench.torque_body.y,
            );
            let yaw_cmd = cmd.torque_body.z;
            let yaw = act.wrench.torque_body.z;
            match mix.stage {
                SaturationStage::Exact => {
                    counts[0] += 1;
                    assert_eq!(act.rotor_forces, exact);
                    assert_eq!(act.wrench, cmd);
                }
                SaturationStage::YawReduced => {
                    counts[1] += 1;
                    // Thrust and roll/pitch torque kept, only yaw given up, and minimally.
                    assert_relative_eq!(got_trp, cmd_trp, epsilon = 1e-12, max_relative = 1e-12);
                    assert!(yaw != yaw_cmd);
                    assert!(yaw_is_closest(&alloc, &limits, &cmd_trp, yaw, yaw_cmd));
                }
                SaturationStage::LeastSquares => {
                    counts[2] += 1;
                    if yaw != yaw_cmd {
                        assert!(yaw_is_closest(&alloc, &limits, &got_trp, yaw, yaw_cmd));
                    }
                    if optimality_checks < 150 {
                        optimality_checks += 1;
                        let ours = mixer_cost(&alloc, &act.rotor_forces, &cmd_trp);
                        let reference = projected_gradient_cost(&alloc, &limits, &cmd_trp);
                        worst_excess = worst_excess.max(ours - reference);
                        assert!(
                            ours <= reference + 1e-9 * (1.0 + reference),
                            "ours {ours}, projected gradient {reference}"
                        );
                        // Thrust and roll/pitch really could not be kept.
                        assert!(reference > 1e-12, "{cmd:?}");
                    }
                }
                other => panic!("unexpected stage {other:?}"),
            }
        }
        println!(
            "stages [exact, yaw reduced, least squares] = {counts:?}, worst cost excess over projected gradient {worst_excess:e}"
        );
        assert!(
            counts.iter().all(|&c| c > 500),
            "every stage exercised: {counts:?}"
        );
    }
}

#[test]
fn no_saturation_returns_exactly_the_inverse_allocation() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    let unlimited = Mixer::unlimited(plus());
    let limited = reference_mixer(plus());
    let mut inside = 0;
    for _ in 0..1000 {
        let cmd = random_command(&mut rng);
        let mix = unlimited.mix(&cmd);
        assert_eq!(mix.stage, SaturationStage::Exact);
        assert_eq!(mix.actuation.rotor_forces, plus().forces_from_wrench(&cmd));
        assert_eq!(mix.actuation.wrench, cmd);
        assert_eq!(mix.actuation.saturation, 0.0);
        assert!(!mix.actuation.is_saturated());
        let lim = limited.mix(&cmd);
        if lim.stage == SaturationStage::Exact {
            inside += 1;
            assert_eq!(lim.actuation, mix.actuation);
        }
    }
    assert!(inside > 100);
    let far = Wrench::new(-1e6, Vector3::new(1e5, -1e5, 1e4));
    assert_eq!(unlimited.mix(&far).actuation.wrench, far);
}

#[test]
fn yaw_gives_way_before_roll_and_pitch() {
    let mixer = reference_mixer(plus());
    let f = 0.8 * 9.81;
    let cmd = Wrench::new(f, Vector3::new(0.5, -0.2, 1.0));
    let mix = mixer.mix(&cmd);
    assert_eq!(mix.stage, SaturationStage::YawReduced);
    let w = mix.actuation.wrench;
    assert_relative_eq!(w.thrust, f, epsilon = 1e-12);
    assert_relative_eq!(w.torque_body.x, 0.5, epsilon = 1e-12);
    assert_relative_eq!(w.torque_body.y, -0.2, epsilon = 1e-12);
    // Closed form for "+": F₃ = f/4 + τʸ/(2a) − τᶻ/(4b) ≥ 0 binds first: τᶻ = b(f + 2τʸ/a).
    assert_relative_eq!(w.torque_body.z, B * (f + 2.0 * -0.2 / A), epsilon = 1e-12);
    // Plain clamping instead damages roll and pitch.
    let clamp =
        Mixer::new(plus(), RotorLimits::reference(), SaturationPolicy::Clamp).expect("valid");
    let c = clamp.mix(&cmd);
    assert_eq!(c.stage, SaturationStage::Clamped);
    assert!((c.actuation.wrench.torque_body.y + 0.2).abs() > 1e-3);
    assert_eq!(
        c.actuation.rotor_forces,
        plus().forces_from_wrench(&cmd).map(|x| x.clamp(0.0, 8.0))
    );
}

#[test]
fn least_squares_cases_match_closed_forms() {
    let mixer = reference_mixer(plus());
    // Too much thrust: every rotor at F_max, no torque.
    let mix = mixer.mix(&Wrench::new(40.0, Vector3::new(0.0, 0.0, 0.05)));
    assert_eq!(mix.stage, SaturationStage::LeastSquares);
    assert_relative_eq!(
        Vector4::from(mix.actuation.rotor_forces),
        Vector4::repeat(8.0),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        mix.actuation.saturation,
        2.0 + 0.05 / (4.0 * B),
        epsilon = 1e-12
    );
    // Negative thrust: every rotor at F_min = 0.
    let mix = mixer.mix(&Wrench::thrust_only(-3.0));
    assert_eq!(mix.actuation.rotor_forces, [0.0; 4]);
    assert_relative_eq!(mix.actuation.wrench.thrust, 0.0);
    // Full thrust with a roll command τˣ = a: on the face F₁ = F₃ = F₄ = 8 the equal-weight
    // residual (Δf, Δτˣ/a) = (F₂ − 16, 7 − F₂) is smallest at F₂ = 11.5 > 8, so F₂ = 8 too:
    // the roll torque is lost to keep as much thrust as possible.
    let mix = mixer.mix(&Wrench::new(40.0, Vector3::new(A, 0.0, 0.0)));
    assert_relative_eq!(
        Vector4::from(mix.actuation.rotor_forces),
        Vector4::repeat(8.0),
        epsilon = 1e-12
    );
    // A heavier roll/pitch weight (w_rp = 100) keeps the roll torque at the cost of thrust:
    // F₂ = (16 + 10⁴·7)/(1 + 10⁴), thrust 24 + F₂ ≈ 31.
    let roll_first = Mixer::new(
        plus(),
        RotorLimits::reference(),
        SaturationPolicy::Prioritized {
            thrust_weight: 1.0,
            roll_pitch_weight: 100.0,
        },
    )
    .expect("valid");
    let mix = roll_first.mix(&Wrench::new(40.0, Vector3::new(A, 0.0, 0.0)));
    let f2 = (16.0 + 1e4 * 7.0) / (1.0 + 1e4);
    assert_relative_eq!(mix.actuation.wrench.thrust, 24.0 + f2, epsilon = 1e-9);
    assert_relative_eq!(
        mix.actuation.wrench.torque_body.x,
        A * (8.0 - f2),
        epsilon = 1e-9
    );
}

#[test]
fn one_sided_limits_keep_forces_non_negative() {
    let limits = RotorLimits::new(0.0, f64::INFINITY).expect("valid");
    let mixer = Mixer::new(
        Allocation::x(A, B).expect("valid"),
        limits,
        SaturationPolicy::default(),
    )
    .expect("valid");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
    let mut saturated = 0;
    for _ in 0..2000 {
        let cmd = random_command(&mut rng);
        let mix = mixer.mix(&cmd);
        assert!(mix.actuation.rotor_forces.iter().all(|&f| f >= 0.0));
        assert!(matches!(
            mix.stage,
            SaturationStage::Exact | SaturationStage::YawReduced | SaturationStage::LeastSquares
        ));
        saturated += usize::from(mix.actuation.is_saturated());
    }
    assert!(saturated > 100);
}

#[test]
fn non_finite_commands_give_nan_without_panicking() {
    for mixer in [reference_mixer(plus()), Mixer::unlimited(plus())] {
        for cmd in [
            Wrench::thrust_only(f64::NAN),
            Wrench::new(1.0, Vector3::new(0.0, f64::INFINITY, 0.0)),
        ] {
            let mix = mixer.mix(&cmd);
            assert_eq!(mix.stage, SaturationStage::NonFinite);
            assert!(mix.actuation.rotor_forces.iter().all(|f| f.is_nan()));
            assert!(!mix.actuation.wrench.is_finite());
        }
    }
}

#[test]
fn bad_limits_and_weights_are_typed_errors() {
    assert!(matches!(
        RotorLimits::new(f64::NAN, 1.0),
        Err(PlantError::NonFinite {
            name: "rotor_force_min"
        })
    ));
    assert!(matches!(
        RotorLimits::new(0.0, f64::NAN),
        Err(PlantError::NonFinite {
            name: "rotor_force_max"
        })
    ));
    for (min, max) in [
        (1.0, 1.0),
        (2.0, 1.0),
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    ] {
        assert!(
            matches!(
                RotorLimits::new(min, max),
                Err(PlantError::InvalidLimits { .. })
            ),
            "{min} {max}"
        );
    }
    for (thrust_weight, roll_pitch_weight, name) in [
        (0.0, 1.0, "thrust_weight"),
        (1.0, -1.0, "roll_pitch_weight"),
    ] {
        let policy = SaturationPolicy::Prioritized {
            thrust_weight,
            roll_pitch_weight,
        };
        assert!(matches!(
            Mixer::new(plus(), RotorLimits::reference(), policy),
            Err(PlantError::NonPositive { name: n, .. }) if n == name
        ));
    }
    let nan = SaturationPolicy::Prioritized {
        thrust_weight: f64::NAN,
        roll_pitch_weight: 1.0,
    };
    assert!(matches!(
        Mixer::new(plus(), RotorLimits::reference(), nan),
        Err(PlantError::NonFinite {
            name: "thrust_weight"
        })
    ));
}
