//! The baselines in closed loop with the real plant and simulator: (a) the exact jets — Lee's
//! ω_d, ω̇_d and the exact Euler cascade's desired rates and accelerations against finite
//! differences along a closed-loop trajectory; (b) tracking of a hover, a tilted circle, the
//! figure-eight and the paper's cycloid; Lee's full-reference mode; (c) the singular instants on
//! the vertical loop against its closed-form geometry. (The inertial law's and the exact Euler
//! cascade's error dynamics are checked with the moving-frame laws in `exactness.rs`; the
//! singular sets, diagnostics and no-NaN sweep need only the law and live in aerobat-control.)

use aerobat_control::{
    BaselineThresholds, Controller, DEFAULT_ANTIPODAL_THRESHOLD, DEFAULT_FREE_FALL_THRESHOLD,
    DynamicFeedback, DynamicGains, EulerCascade, EulerFeedforward, InertialQuasiStatic,
    LeeAttitude, LeeController, QuasiStaticFeedback, QuasiStaticGains, Thresholds,
};
use aerobat_core::{
    ControlError, Plant, Reference, RigidBodyParams, RigidBodyState, Singularity, standard_gravity,
};
use aerobat_flat::{FigureEight, FlatReference, Heading, PaperCycloid};
use aerobat_sim::{Integrator, SimError, TraceRow};
use aerobat_so3::vee;
use aerobat_testkit::{SyntheticReference, fd_weights, stencil};
use aerobat_tests::{InitialError, LoopReference, Scenario, fly, ideal_plant};
use nalgebra::{Matrix3, Vector3};

/// The reference vehicle's model (m = 0.8 kg).
fn vehicle() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]).expect("valid")
}

/// A non-diagonal inertia, so that Θ and ω × Θω are exercised.
fn skewed_vehicle() -> RigidBodyParams {
    RigidBodyParams::new(
        0.8,
        Matrix3::new(
            0.0050, 0.0003, -0.0001, 0.0003, 0.0060, 0.0002, -0.0001, 0.0002, 0.0090,
        ),
    )
    .expect("a valid inertia")
}

// ---------------------------------------------------------------------------------------------
// The closed loop.

/// What a closed-loop run measured, from its trace.
#[derive(Debug, Clone)]
struct Run {
    /// The failing evaluation's time and the error, if the run stopped.
    failure: Option<(f64, SimError)>,
    /// The last time recorded, s.
    end: f64,
    /// ‖r − r_R‖ at the end, m.
    final_error: f64,
    /// The attitude error angle ∠(R_R, R) at the end, rad.
    final_attitude_error: f64,
    /// max ‖r − r_R‖ over the last second of the intended duration, m.
    late_error: f64,
    /// Thrust range, N, and largest torque, N·m.
    thrust: (f64, f64),
    max_torque: f64,
    /// The smallest rotor force of the reference vehicle's "+" rotors, N.
    min_rotor: f64,
    /// The smallest singularity margin reported.
    min_margin: f64,
}

impl Run {
    fn new(rows: &[TraceRow], status: Result<(), SimError>, duration: f64) -> Self {
        let last = rows.last().expect("the run records its start");
        let error = |row: &TraceRow| row.position_error_world.norm();
        Self {
            failure: status
                .err()
                .map(|e| (e.stage_t().expect("a run-time error"), e)),
            end: last.t,
            final_error: error(last),
            final_attitude_error: aerobat_so3::log(
                &(last.world_from_reference.inverse() * last.rigid_body.world_from_body),
            )
            .norm(),
            late_error: rows
                .iter()
                .filter(|row| row.t > duration - 1.0)
                .map(error)
                .fold(0.0, f64::max),
            thrust: rows
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), row| {
                    (lo.min(row.wrench_cmd.thrust), hi.max(row.wrench_cmd.thrust))
                }),
            max_torque: rows
                .iter()
                .map(|row| row.wrench_cmd.torque_body.norm())
                .fold(0.0, f64::max),
            min_rotor: rows
                .iter()
                .flat_map(|row| row.rotor_forces)
                .fold(f64::INFINITY, f64::min),
            min_margin: rows
                .iter()
                .map(|row| row.diagnostics.singularity_margin)
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// The singular set a run stopped on (the law's own threshold), its time and margin.
    fn stopped_on(&self) -> Option<(Singularity, f64, f64)> {
        match &self.failure {
            Some((
                t,
                SimError::Control {
                    source:
                        ControlError::Singular {
                            singularity,
                            margin,
                        },
                    ..
                },
            )) => Some((*singularity, *t, *margin)),
            _ => None,
        }
    }
}

/// Flies `law` on Σ with mass properties `params` against `reference` from `error` for
/// `duration` s at step `dt`.
fn simulate<C: Controller>(
    law: C,
    params: RigidBodyParams,
    reference: impl Reference + 'static,
    error: InitialError,
    dt: f64,
    duration: f64,
) -> Run {
    let scenario = Scenario {
        name: "baseline",
        reference: Box::new(reference),
        t0: 0.0,
        duration,
        error,
    };
    let (rows, status) = fly(ideal_plant(params, standard_gravity()), law, &scenario, dt);
    Run::new(&rows, status, duration)
}

/// One RKMK4 step (the simulator's integrator) of the closed loop of `law` on Σ.
fn step<C: Controller<State = ()>>(
    law: &C,
    params: RigidBodyParams,
    reference: &impl Reference,
    x: &RigidBodyState,
    t: f64,
    h: f64,
) -> RigidBodyState {
    let plant = ideal_plant(params, standard_gravity());
    let f = |t: f64, x: &RigidBodyState| {
        let r = reference.sample(t).expect("the reference is defined");
        law.evaluate(t, x, &(), &r)
            .map(|out| plant.derivative(t, x, &out.wrench))
    };
    Integrator::Rk4
        .step(x, t, h, f)
        .expect("the check points are regular")
}

/// Advances the closed loop of `law` from `x` at `from` to `to` in steps `dt`.
fn advance<C: Controller<State = ()>>(
    law: &C,
    params: RigidBodyParams,
    reference: &impl Reference,
    x: &RigidBodyState,
    from: f64,
    to: f64,
    dt: f64,
) -> RigidBodyState {
    let steps = ((to - from) / dt).round() as usize;
    let mut s = *x;
    for n in 0..steps {
        s = step(law, params, reference, &s, from + n as f64 * dt, dt);
    }
    s
}

/// The states at t + k·h, k = −4…4, of the closed loop of `law` through `x` at `t` (four
/// steps forward and four backward).
fn neighbours<C: Controller<State = ()>>(
    law: &C,
    params: RigidBodyParams,
    reference: &impl Reference,
    x: &RigidBodyState,
    t: f64,
    h: f64,
) -> [RigidBodyState; 9] {
    let mut out = [*x; 9];
    for direction in [1.0, -1.0] {
        let mut s = *x;
        for k in 1..=4 {
            let h = direction * h;
            s = step(law, params, reference, &s, t + (k - 1) as f64 * h, h);
            out[(4 + direction as i64 * k as i64) as usize] = s;
        }
    }
    out
}

/// The closed loop of `law` on Σ integrated step by step with the simulator's integrator but
/// without its crossing watch, until the law refuses an evaluation: the time of the refusal and
/// the largest torque commanded at the steps before it.
fn fly_through<C: Controller<State = ()>>(
    law: &C,
    params: RigidBodyParams,
    reference: &impl Reference,
    error: &InitialError,
    dt: f64,
    duration: f64,
) -> (f64, f64) {
    let plant = ideal_plant(params, standard_gravity());
    let sample = |t: f64| reference.sample(t).expect("the reference is defined");
    let f = |t: f64, x: &RigidBodyState| {
        law.evaluate(t, x, &(), &sample(t))
            .map(|out| plant.derivative(t, x, &out.wrench))
    };
    let mut x = error.body(&sample(0.0));
    let mut max_torque = 0.0f64;
    let steps = (duration / dt).round() as usize;
    for n in 0..steps {
        let t = n as f64 * dt;
        match law.evaluate(t, &x, &(), &sample(t)) {
            Ok(out) => max_torque = max_torque.max(out.wrench.torque_body.norm()),
            Err(_) => return (t, max_torque),
        }
        match Integrator::Rk4.step(&x, t, dt, f) {
            Ok(next) => x = next,
            Err(_) => return (t, max_torque),
        }
    }
    (duration, max_torque)
}

// ---------------------------------------------------------------------------------------------
// (a) Exact jets.

/// The attitude rate of a "reference-only" jet of Lee's desired attitude at `x`: the desired
/// force A = r̈_R − g − k_x e_x − k_v e_v with Ȧ ≈ r_R⁽³⁾ (what implementations that keep some
/// feedforward use), b₃ = A/‖A‖, b₂ = b₃ × ē_x/‖·‖, b₁ = b₂ × b₃ differentiated once, in the
/// frame `world_from_desired`.
fn reference_only_rate(
    gains: &[f64; 2],
    x: &RigidBodyState,
    r: &aerobat_core::ReferenceSample,
    world_from_desired: &Matrix3<f64>,
) -> Vector3<f64> {
    let rd = &r.position_derivatives;
    let a = rd[2]
        - r.gravity_world
        - (x.position_world - rd[0]) * gains[0]
        - (x.velocity_world - rd[1]) * gains[1];
    let unit_rate = |u: &Vector3<f64>, u_dot: &Vector3<f64>| {
        let n = u.norm();
        let unit = u / n;
        (unit, (u_dot - unit * unit.dot(u_dot)) / n)
    };
    let (b3, b3_dot) = unit_rate(&a, &rd[3]);
    let heading = r.world_from_reference * Vector3::x();
    let heading_dot = r.world_from_reference * r.omega_reference().cross(&Vector3::x());
    let c = b3.cross(&heading);
    let c_dot = b3_dot.cross(&heading) + b3.cross(&heading_dot);
    let (b2, b2_dot) = unit_rate(&c, &c_dot);
    let b1_dot = b2_dot.cross(&b3) + b2.cross(&b3_dot);
    vee(&(world_from_desired.transpose() * Matrix3::from_columns(&[b1_dot, b2_dot, b3_dot])))
}

/// ω_d and ω̇_d of Lee's heading construction against finite differences of R_d and ω_d along a
/// closed-loop trajectory (fast inconsistent reference, large initial error, non-diagonal
/// inertia), and ė_ω = −k_R e_R − k_ω e_ω along it. A "reference-only" jet (Ḟ_d ≈ m r_R⁽³⁾,
/// what implementations that keep some feedforward use) is off by orders of magnitude more, so
/// the check can fail.
#[test]
fn lee_desired_rates_match_finite_differences_along_the_closed_loop() {
    let reference = SyntheticReference::fast();
    let law = LeeController::with_default_gains(skewed_vehicle());
    let k = *law.gains().attitude().coefficients();
    let start = InitialError::large().body(&reference.at(0.0));
    let h = 1e-3;
    let (w1, w2) = (fd_weights(1, 4), fd_weights(2, 4));
    let (mut worst_rate, mut worst_acc, mut worst_dynamics, mut naive_worst) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut x = start;
    let mut t = 0.0;
    for check in [0.02, 0.1, 0.3, 0.8, 1.5, 2.5] {
        x = advance(&law, skewed_vehicle(), &reference, &x, t, check, h);
        t = check;
        let states = neighbours(&law, skewed_vehicle(), &reference, &x, t, h);
        let desired: [_; 9] = core::array::from_fn(|i| {
            law.desired(&states[i], &reference.at(t + (i as f64 - 4.0) * h))
                .expect("regular")
        });
        let rd: [Matrix3<f64>; 9] =
            core::array::from_fn(|i| *desired[i].world_from_desired.matrix());
        let omega: [Vector3<f64>; 9] = core::array::from_fn(|i| desired[i].omega_desired);
        let centre = &desired[4];
        let rt = rd[4].transpose();
        let rate_fd = vee(&(rt * stencil(&w1, &rd, 1.0 / h)));
        let acc_fd = stencil(&w1, &omega, 1.0 / h);
        let acc_fd2 = vee(&(rt * stencil(&w2, &rd, 1.0 / (h * h))));
        let scale = centre.omega_desired.norm().max(1.0);
        worst_rate = worst_rate.max((centre.omega_desired - rate_fd).norm() / scale);
        let acc_scale = centre.omega_desired_dot.norm().max(1.0);
        worst_acc = worst_acc
            .max((centre.omega_desired_dot - acc_fd).norm() / acc_scale)
            .max((centre.omega_desired_dot - acc_fd2).norm() / acc_scale);
        // Lee's error dynamics ė_ω = −k_R e_R − k_ω e_ω.
        let e_omega: [Vector3<f64>; 9] = core::array::from_fn(|i| {
            states[i].omega_body
                - states[i].world_from_body.inverse()
                    * desired[i].world_from_desired
                    * desired[i].omega_desired
        });
        let e_r = vee(&(rd[4].transpose() * states[4].world_from_body.matrix()));
        let e_omega_dot = stencil(&w1, &e_omega, 1.0 / h);
        let predicted = -(e_r * k[0]) - e_omega[4] * k[1];
        worst_dynamics =
            worst_dynamics.max((e_omega_dot - predicted).norm() / predicted.norm().max(1.0));
        // The reference-only jet.
        let naive = reference_only_rate(
            law.gains().position().coefficients(),
            &x,
            &reference.at(t),
            &rd[4],
        );
        naive_worst = naive_worst.max((naive - rate_fd).norm() / scale);
    }
    println!(
        "Lee jet vs finite differences: omega_d {worst_rate:.2e}, omega_d_dot {worst_acc:.2e}, \
         e_omega dynamics {worst_dynamics:.2e} (relative); reference-only omega_d {naive_worst:.2e}"
    );
    assert!(worst_rate < 1e-6 && worst_acc < 1e-6 && worst_dynamics < 1e-6);
    assert!(naive_worst > 1e-2);
}

/// An angle wrapped into (−π, π].
fn wrapped(a: f64) -> f64 {
    let w = f64::atan2(a.sin(), a.cos());
    if w <= -core::f64::consts::PI {
        w + 2.0 * core::f64::consts::PI
    } else {
        w
    }
}

/// The exact feedforward of the Euler cascade: the desired angles' rates and accelerations
/// against finite differences of the desired angles (and rates) along the closed loop (that
/// the resulting Euler-angle errors obey their designed ODE is checked in `exactness.rs`).
#[test]
fn euler_exact_feedforward_matches_finite_differences_along_the_closed_loop() {
    let reference = SyntheticReference::wavy();
    let law = EulerCascade::with_default_gains(skewed_vehicle())
        .with_feedforward(EulerFeedforward::Exact);
    let start = InitialError {
        twist: 0.6,
        ..InitialError::moderate()
    }
    .body(&reference.at(0.0));
    let h = 1e-3;
    let (w1, w2) = (fd_weights(1, 4), fd_weights(2, 4));
    let (mut worst_rate, mut worst_acc) = (0.0f64, 0.0f64);
    let (mut x, mut t) = (start, 0.0);
    for check in [0.05, 0.4, 1.2, 2.0] {
        x = advance(&law, skewed_vehicle(), &reference, &x, t, check, h);
        t = check;
        let states = neighbours(&law, skewed_vehicle(), &reference, &x, t, h);
        let targets: [_; 9] = core::array::from_fn(|i| {
            law.target(&states[i], &reference.at(t + (i as f64 - 4.0) * h))
                .expect("regular")
        });
        let centre = targets[4].angles;
        let angles: [Vector3<f64>; 9] =
            core::array::from_fn(|i| centre + (targets[i].angles - centre).map(wrapped));
        let rates: [Vector3<f64>; 9] = core::array::from_fn(|i| targets[i].rates);
        let c = &targets[4];
        worst_rate = worst_rate
            .max((c.rates - stencil(&w1, &angles, 1.0 / h)).norm() / c.rates.norm().max(1.0));
        let scale = c.accelerations.norm().max(1.0);
        worst_acc = worst_acc
            .max((c.accelerations - stencil(&w2, &angles, 1.0 / (h * h))).norm() / scale)
            .max((c.accelerations - stencil(&w1, &rates, 1.0 / h)).norm() / scale);
    }
    println!(
        "Euler exact feedforward vs finite differences: rates {worst_rate:.2e}, accelerations {worst_acc:.2e}"
    );
    assert!(worst_rate < 1e-6 && worst_acc < 1e-6);
}

// ---------------------------------------------------------------------------------------------
// (b) Tracking.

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

/// Makes a fresh reference of a run.
type MakeReference = Box<dyn Fn() -> Box<dyn Reference>>;

/// The figure-eight of aerobat-flat (half-width 2 m, period 8 s) with the heading fixed along
/// world x.
fn figure_eight() -> FlatReference<FigureEight> {
    FlatReference::new(
        FigureEight::default(),
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("the figure-eight has a reference")
}

/// The paper's §5 cycloid with the velocity heading.
fn paper_cycloid() -> FlatReference<PaperCycloid> {
    FlatReference::new(
        PaperCycloid::default(),
        Heading::Velocity,
        standard_gravity(),
    )
    .expect("the paper's reference plans")
}

/// A moderate error in every component (|d(0)| = 1.2 m, δ(0) = 1 rad).
fn moderate() -> InitialError {
    InitialError {
        position: Vector3::new(1.0, 0.5, -0.3),
        velocity: Vector3::new(0.2, -0.1, 0.1),
        tilt: Vector3::new(0.3, -0.2, 0.0),
        twist: 1.0,
        omega: Vector3::new(0.2, -0.3, 0.5),
    }
}

/// Each baseline, with its default gains, tracks a hover, a horizontal circle, the figure-eight
/// and the paper's cycloid (from the paper's d(0) = (1, 0.5, 0), δ(0) = 0.99π) on the ideal
/// plant: the position error at 12 s is below each law's bound.
#[test]
fn baselines_track_hover_circle_figure_eight_and_the_paper_cycloid() {
    let hover = aerobat_core::ReferenceSample::hover(
        0.0,
        Vector3::new(0.0, 0.0, 1.0),
        0.3,
        standard_gravity(),
    );
    let scenarios: Vec<(&str, MakeReference, InitialError)> = vec![
        ("hover", Box::new(move || Box::new(hover)), moderate()),
        (
            "circle",
            Box::new(|| Box::new(SyntheticReference::consistent_circle(1.5, 0.5))),
            InitialError {
                twist: 0.5,
                ..moderate()
            },
        ),
        (
            "figure-eight",
            Box::new(|| Box::new(figure_eight())),
            moderate(),
        ),
        (
            "paper",
            Box::new(|| Box::new(paper_cycloid())),
            InitialError::paper(),
        ),
    ];
    let duration = 12.0;
    for (scenario, reference, error) in &scenarios {
        for (name, law) in baselines() {
            if name == "lee-full" {
                continue;
            }
            let run = simulate(law.as_ref(), vehicle(), reference(), *error, 2e-3, duration);
            println!(
                "{scenario:>12} {name:>11}: final |d| {:.2e} m, late max {:.2e} m, attitude {:.2e} rad, \
                 thrust {:.2}..{:.2} N, |tau| <= {:.3} N m, min rotor {:.2} N{}",
                run.final_error,
                run.late_error,
                run.final_attitude_error,
                run.thrust.0,
                run.thrust.1,
                run.max_torque,
                run.min_rotor,
                run.failure
                    .as_ref()
                    .map_or(String::new(), |(t, e)| format!(", FAILED at {t:.3} s: {e}"))
            );
            assert!(
                run.failure.is_none(),
                "{scenario}/{name}: {:?}",
                run.failure
            );
            let bound = match name {
                // The zero-feedforward cascade lags a turning target by ≈ k_η̇/k_η = 2/15 s.
                "euler" => 0.3,
                "inertial" => 1e-3,
                _ => 1e-5,
            };
            assert!(
                run.final_error < bound && run.late_error < bound,
                "{scenario}/{name}: {:e}",
                run.final_error
            );
        }
    }
}

/// Lee's full-reference mode (R_d = R_R) is Lee's attitude-tracking mode: from zero initial
/// error on a flat reference it tracks exactly (ω_d = ω̄_R, ω̇_d = ω̄̇_R), and from an attitude
/// error it recovers R_R, but the position loop then acts only along b₃: a lateral error left
/// by the transient is never corrected.
#[test]
fn lee_full_reference_mode_tracks_attitude_not_lateral_position() {
    let law =
        LeeController::with_default_gains(vehicle()).with_attitude(LeeAttitude::FullReference);
    let references: Vec<(&str, MakeReference)> = vec![
        (
            "circle",
            Box::new(|| Box::new(SyntheticReference::consistent_circle(1.5, 0.5))),
        ),
        ("figure-eight", Box::new(|| Box::new(figure_eight()))),
        ("paper", Box::new(|| Box::new(paper_cycloid()))),
        ("loop", Box::new(|| Box::new(LoopReference::standard()))),
    ];
    for (name, reference) in &references {
        let exact = simulate(law, vehicle(), reference(), InitialError::none(), 2e-3, 5.0);
        let attitude_only = InitialError {
            tilt: Vector3::new(0.2, -0.1, 0.0),
            twist: 0.5,
            ..InitialError::none()
        };
        let perturbed = simulate(law, vehicle(), reference(), attitude_only, 2e-3, 5.0);
        println!(
            "lee-full {name:>12}: from zero error max-late |d| {:.2e} m; from a 0.22 rad tilt + 0.5 rad twist: \
             attitude {:.2e} rad, |d| {:.2e} m",
            exact.late_error, perturbed.final_attitude_error, perturbed.final_error
        );
        assert!(exact.failure.is_none() && perturbed.failure.is_none());
        assert!(exact.late_error < 1e-6, "{name}: {:e}", exact.late_error);
        assert!(perturbed.final_attitude_error < 1e-6);
        assert!(perturbed.final_error > 1e-2);
    }
}

// ---------------------------------------------------------------------------------------------
// (c) Singular instants on the vertical loop.

/// On the built-in 2 g vertical loop from zero initial error (dt = 2.5e-4 s):
/// - the exact Euler cascade tracks exactly and stops with `GimbalLock` where its pitch
///   reaches the threshold, within 0.5 ms of the closed-form instant cos β(t) = 1e-2
///   (≈ 2.8 ms before the reference pitch crosses −90° at t* = arccos(−1/2)/Ω = 0.5791 s);
/// - the common zero-feedforward cascade lags the pitch-up and reaches gimbal lock later;
/// - the inertial-frame law stops with `HorizontalThrust` within a few ms of t*, where the
///   reference thrust axis turns horizontal (120° round the loop);
/// - Lee's controller flies the whole loop (both modes), as do the moving-frame feedbacks.
#[test]
fn singular_instants_on_the_vertical_loop_match_the_geometry() {
    let lp = LoopReference::standard();
    let t_star = lp.horizontal_instant();
    let start = InitialError::none();
    let dt = 2.5e-4;
    let p = vehicle();
    let gimbal = BaselineThresholds::default().gimbal_lock();
    let t_gimbal = lp.instant_of_cos_pitch(gimbal);
    let report = |name: &str, run: &Run| {
        println!(
            "loop {name:>12}: {} | t* = {t_star:.4} s, cos(pitch) = {gimbal} at {t_gimbal:.4} s; \
             max |d| late {:.2e} m, thrust {:.2}..{:.2} N, |tau| <= {:.3e} N m, min rotor {:.3e} N, min margin {:.3e}",
            match &run.failure {
                Some((t, e)) => format!(
                    "stopped at {t:.4} s ({:+.2} ms from t*): {e}",
                    (t - t_star) * 1e3
                ),
                None => format!("completed {:.3} s", run.end),
            },
            run.late_error,
            run.thrust.0,
            run.thrust.1,
            run.max_torque,
            run.min_rotor,
            run.min_margin
        );
    };
    let exact = EulerCascade::with_default_gains(p).with_feedforward(EulerFeedforward::Exact);
    let run = simulate(exact, p, lp, start, dt, lp.period());
    report("euler-exact", &run);
    let (kind, t, margin) = run.stopped_on().expect("the Euler cascade must stop");
    assert_eq!(kind, Singularity::GimbalLock);
    assert!((t - t_gimbal).abs() < 5e-4 && margin <= gimbal && margin > 0.9 * gimbal);

    let zero = EulerCascade::with_default_gains(p);
    let run = simulate(zero, p, lp, start, dt, lp.period());
    report("euler", &run);
    let (kind, t, _) = run.stopped_on().expect("the Euler cascade must stop");
    assert_eq!(kind, Singularity::GimbalLock);
    assert!(t > t_gimbal && t < t_star + 0.05, "{t}");

    let inertial = InertialQuasiStatic::with_default_gains(p);
    let run = simulate(inertial, p, lp, start, dt, lp.period());
    report("inertial", &run);
    let horizontal = inertial.thresholds().orthogonal();
    let (kind, t, margin) = run.stopped_on().expect("the inertial law must stop");
    assert_eq!(kind, Singularity::HorizontalThrust);
    let t_horizontal = lp.instant_of_cos_pitch(horizontal);
    assert!((t - t_horizontal).abs() < 5e-4 && margin.abs() <= horizontal);
    assert!((t - t_star).abs() < 5e-3);
    // With a threshold of 1e-6 on R_zᶻ the law does not reach its threshold cleanly: R_zᶻ
    // jumps over the band within one step. The simulator sees the signed margin change sign
    // and stops with a typed crossing at t*, the command still bounded ...
    let strict = inertial.with_thresholds(
        Thresholds::new(
            DEFAULT_FREE_FALL_THRESHOLD,
            DEFAULT_ANTIPODAL_THRESHOLD,
            1e-6,
        )
        .expect("valid thresholds"),
    );
    let run = simulate(strict, p, lp, start, dt, lp.period());
    report("inertial-1e-6", &run);
    let (t, error) = run.failure.clone().expect("the law must stop");
    assert!((t - t_star).abs() < 5e-3);
    assert!(
        matches!(
            error,
            SimError::SingularCrossing {
                singularity: Singularity::HorizontalThrust,
                margin_before,
                margin_after,
                ..
            } if margin_before * margin_after < 0.0
        ),
        "{error}"
    );
    assert!(run.max_torque < 1.0, "{run:?}");
    // ... while a loop that integrates through (no crossing watch) shows why it must: the solve
    // 0/0 amplifies rounding and the command diverges just past t*.
    let (t, max_torque) = fly_through(&strict, p, &lp, &InitialError::none(), dt, lp.period());
    println!("loop inertial-1e-6 flown through: stops at {t:.4} s, |tau| <= {max_torque:.3e} N m");
    assert!((t - t_star).abs() < 5e-3);
    assert!(
        max_torque > 1e6,
        "the command did not diverge: {max_torque:e}"
    );

    for (name, law) in [
        ("lee", LeeController::with_default_gains(p)),
        (
            "lee-full",
            LeeController::with_default_gains(p).with_attitude(LeeAttitude::FullReference),
        ),
    ] {
        let run = simulate(law, p, lp, start, dt, 2.0 * lp.period());
        report(name, &run);
        assert!(
            run.failure.is_none() && run.late_error < 1e-9,
            "{name}: {run:?}"
        );
        let run = simulate(law, p, lp, InitialError::paper(), dt, 2.0 * lp.period());
        report(&format!("{name}/paper-err"), &run);
        assert!(run.failure.is_none(), "{name}: {run:?}");
    }
    // The moving-frame feedbacks fly the same loop through t*.
    let dynamic = DynamicFeedback::new(p, DynamicGains::default());
    let run = simulate(dynamic, p, lp, start, dt, 2.0 * lp.period());
    report("dynamic", &run);
    assert!(run.failure.is_none() && run.late_error < 1e-9);
    let quasi_static = QuasiStaticFeedback::new(p, QuasiStaticGains::default());
    let run = simulate(quasi_static, p, lp, start, dt, 2.0 * lp.period());
    report("quasi-static", &run);
    assert!(run.failure.is_none() && run.late_error < 1e-9);
}
