//! The paper's central claim as a number: in the nominal case (ideal plant, continuous-time
//! feedback evaluated at every RK4 stage) the simulated error IS the designed linear error
//! dynamics. For both moving-frame controllers, on the paper's cycloid, a vertical loop flown
//! upside down at the top, and a minimum-snap course, the simulated d (dynamic: world
//! coordinates, 4th order), d̄ (quasi-static: 2nd order along ē_z, 4th order across) and δ (2nd
//! order) are compared with the closed-form solutions of their ODEs from the initial derivatives
//! the initial state implies. The difference must be RK4 truncation: ≤ 1e-7 at dt = 1e-3 and
//! ≈ 16× smaller at dt/2 wherever it is above rounding.
//!
//! The integral variants are held to the same standard: with 5 position poles (3 along ē_z for
//! the quasi-static law) and 3 twist poles the error is the designed 5th- / 3rd-order ODE with
//! the integral starting at 0, and switching the estimator on (consistent start) changes
//! nothing beyond rounding.

use aerobat_control::{
    DynamicFeedback, DynamicGains, Estimator, EstimatorKind, IntegralDynamicFeedback,
    IntegralDynamicGains, IntegralQuasiStaticFeedback, IntegralQuasiStaticGains, Pole,
    QuasiStaticFeedback, QuasiStaticGains,
};
use aerobat_core::{Controller, Reference, RigidBodyParams, RigidBodyState};
use aerobat_plant::Quadrotor;
use aerobat_sim::{SimConfig, Simulation, TraceRow};
use aerobat_tests::{
    Scenario, designed_dynamic_error, designed_error, designed_quasi_static_error,
    designed_quasi_static_integral_error, designed_twist, dynamic_initial_jet, loop_scenario,
    min_snap_scenario, paper_scenario, twist_initial,
};
use nalgebra::Vector3;

/// Maximum deviations of one run from the designed dynamics.
#[derive(Debug, Clone, Copy)]
struct Deviation {
    position: f64,
    twist: f64,
}

fn params() -> RigidBodyParams {
    *Quadrotor::reference().params().rigid_body()
}

fn simulate<C: Controller>(
    scenario: &Scenario,
    controller: C,
    dt: f64,
) -> (Vec<TraceRow>, RigidBodyState, C::State) {
    let r0 = scenario
        .reference
        .sample(scenario.t0)
        .expect("reference defined at t0");
    let x0 = scenario.initial_state(&r0);
    let z0 = controller.initial_state(scenario.t0, &x0, &r0);
    let config = SimConfig::new(dt, scenario.duration).with_t0(scenario.t0);
    let sim = Simulation::new(
        Quadrotor::reference(),
        controller,
        &*scenario.reference,
        x0,
        config,
    )
    .expect("valid simulation");
    let (rows, report) = sim.run_collect();
    if let Err(e) = &report.result {
        panic!("{}: run failed: {e}", scenario.name);
    }
    (rows, x0, z0)
}

fn dynamic_deviation(scenario: &Scenario, dt: f64) -> Deviation {
    let gains = DynamicGains::from_poles(&[Pole::Real(-1.5); 4], &[Pole::Real(-1.5); 2])
        .expect("stable poles");
    let controller = DynamicFeedback::new(params(), gains);
    let (rows, x0, xi0) = simulate(scenario, controller, dt);
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let mut dev = Deviation {
        position: 0.0,
        twist: 0.0,
    };
    for row in &rows {
        let t = row.t - scenario.t0;
        let d = designed_dynamic_error(&gains, &x0, &xi0, &r0, t);
        dev.position = dev.position.max((row.position_error_world - d).amax());
        let delta = designed_twist(gains.twist().coefficients(), &x0, &r0, t);
        dev.twist = dev.twist.max((row.twist_angle - delta).abs());
    }
    dev
}

fn quasi_static_deviation(scenario: &Scenario, dt: f64) -> Deviation {
    let gains = QuasiStaticGains::from_poles(
        &[Pole::Real(-1.5); 2],
        &[Pole::Real(-1.5); 4],
        &[Pole::Real(-1.5); 2],
    )
    .expect("stable poles");
    let controller = QuasiStaticFeedback::new(params(), gains);
    let (rows, x0, ()) = simulate(scenario, controller, dt);
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let mut dev = Deviation {
        position: 0.0,
        twist: 0.0,
    };
    for row in &rows {
        let t = row.t - scenario.t0;
        let dbar = designed_quasi_static_error(&gains, &x0, &r0, t);
        dev.position = dev
            .position
            .max((row.position_error_reference - dbar).amax());
        let delta = designed_twist(gains.twist().coefficients(), &x0, &r0, t);
        dev.twist = dev.twist.max((row.twist_angle - delta).abs());
    }
    dev
}

/// RK4 truncation and nothing else: small at dt = 1e-3 and ≈ 16× smaller at dt/2 (unless both
/// are at the rounding floor).
fn assert_integrator_precision(label: &str, coarse: f64, fine: f64, bound: f64) {
    println!(
        "{label}: max deviation {coarse:.3e} at dt = 1e-3, {fine:.3e} at dt = 5e-4, ratio {:.1}",
        coarse / fine
    );
    assert!(
        coarse <= bound,
        "{label}: deviation {coarse:e} > {bound:e} at dt = 1e-3"
    );
    const ROUNDING_FLOOR: f64 = 2e-11;
    if coarse > 50.0 * ROUNDING_FLOOR {
        let ratio = coarse / fine;
        assert!(
            (10.0..=24.0).contains(&ratio),
            "{label}: halving dt divided the deviation by {ratio:.2}, not ≈16 (RK4 truncation)"
        );
    } else {
        assert!(
            fine <= 50.0 * ROUNDING_FLOOR,
            "{label}: fine run {fine:e} above rounding while coarse is not"
        );
    }
}

fn check(label: &str, f: impl Fn(f64) -> Deviation) {
    let coarse = f(1e-3);
    let fine = f(5e-4);
    assert_integrator_precision(
        &format!("{label} position"),
        coarse.position,
        fine.position,
        1e-7,
    );
    assert_integrator_precision(&format!("{label} twist"), coarse.twist, fine.twist, 1e-7);
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_the_paper_scenario() {
    let s = paper_scenario();
    check("dynamic/paper", |dt| dynamic_deviation(&s, dt));
}

#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_the_paper_scenario() {
    let s = paper_scenario();
    check("quasi-static/paper", |dt| quasi_static_deviation(&s, dt));
}

/// A moderate initial error on the loop (|d(0)| = 0.37 m, δ(0) = 0.5 rad).
fn moderate_loop() -> Scenario {
    loop_scenario(Vector3::new(0.2, 0.3, 0.1), 0.5)
}

/// The paper's large initial error on the loop (d(0) = (1, 0.5, 0), δ(0) = 0.99π).
fn large_error_loop() -> Scenario {
    loop_scenario(Vector3::new(1.0, 0.5, 0.0), 0.99 * core::f64::consts::PI)
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_the_loop() {
    let s = moderate_loop();
    check("dynamic/loop", |dt| dynamic_deviation(&s, dt));
}

#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_the_loop() {
    let s = moderate_loop();
    check("quasi-static/loop", |dt| quasi_static_deviation(&s, dt));
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_the_loop_from_the_papers_large_error() {
    let s = large_error_loop();
    check("dynamic/loop-large", |dt| dynamic_deviation(&s, dt));
}

/// From the paper's large error the quasi-static law's prescribed response is violent on the
/// loop (≈ 41 N of thrust, the body ≈ 83° off the reference thrust axis at worst), and RK4
/// truncation is correspondingly larger — but still truncation (×16 per halving).
#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_the_loop_from_the_papers_large_error() {
    let s = large_error_loop();
    check("quasi-static/loop-large", |dt| {
        quasi_static_deviation(&s, dt)
    });
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_a_min_snap_course() {
    let s = min_snap_scenario();
    check("dynamic/min-snap", |dt| dynamic_deviation(&s, dt));
}

#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_a_min_snap_course() {
    let s = min_snap_scenario();
    check("quasi-static/min-snap", |dt| quasi_static_deviation(&s, dt));
}

fn integral_dynamic_deviation(
    scenario: &Scenario,
    dt: f64,
    estimator: Option<EstimatorKind>,
) -> Deviation {
    let gains = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 3])
        .expect("stable poles");
    let mut controller = IntegralDynamicFeedback::new(params(), gains);
    if let Some(kind) = estimator {
        controller = controller.with_estimator(Estimator::with_default_poles(kind));
    }
    let (rows, x0, (xi0, _)) = simulate(scenario, controller, dt);
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let jet = dynamic_initial_jet(&x0, &xi0, &r0);
    let twist0 = twist_initial(&x0, &r0);
    let mut dev = Deviation {
        position: 0.0,
        twist: 0.0,
    };
    for row in &rows {
        let t = row.t - scenario.t0;
        let d =
            Vector3::from_fn(|i, _| designed_error(gains.position()[i].coefficients(), &jet[i], t));
        dev.position = dev.position.max((row.position_error_world - d).amax());
        let delta = designed_error(gains.twist().coefficients(), &twist0, t);
        dev.twist = dev.twist.max((row.twist_angle - delta).abs());
    }
    dev
}

fn integral_quasi_static_deviation(
    scenario: &Scenario,
    dt: f64,
    estimator: Option<EstimatorKind>,
) -> Deviation {
    let gains = IntegralQuasiStaticGains::from_poles(
        &[Pole::Real(-1.5); 3],
        &[Pole::Real(-1.5); 5],
        &[Pole::Real(-1.5); 3],
    )
    .expect("stable poles");
    let mut controller = IntegralQuasiStaticFeedback::new(params(), gains);
    if let Some(kind) = estimator {
        controller = controller.with_estimator(Estimator::with_default_poles(kind));
    }
    let (rows, x0, _) = simulate(scenario, controller, dt);
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let twist0 = twist_initial(&x0, &r0);
    let lateral = gains.lateral();
    let mut dev = Deviation {
        position: 0.0,
        twist: 0.0,
    };
    for row in &rows {
        let t = row.t - scenario.t0;
        let dbar = designed_quasi_static_integral_error(
            gains.along().coefficients(),
            [lateral[0].coefficients(), lateral[1].coefficients()],
            &x0,
            &r0,
            t,
        );
        dev.position = dev
            .position
            .max((row.position_error_reference - dbar).amax());
        let delta = designed_error(gains.twist().coefficients(), &twist0, t);
        dev.twist = dev.twist.max((row.twist_angle - delta).abs());
    }
    dev
}

#[test]
fn integral_dynamic_feedback_error_is_the_designed_5th_order_ode_on_the_paper_scenario() {
    let s = paper_scenario();
    check("integral dynamic/paper", |dt| {
        integral_dynamic_deviation(&s, dt, None)
    });
}

#[test]
fn integral_dynamic_feedback_with_the_estimator_is_exact_on_the_paper_scenario() {
    let s = paper_scenario();
    check("integral+estimator dynamic/paper", |dt| {
        integral_dynamic_deviation(&s, dt, Some(EstimatorKind::Both))
    });
}

#[test]
fn integral_dynamic_feedback_error_is_the_designed_5th_order_ode_on_the_loop() {
    let s = moderate_loop();
    check("integral dynamic/loop", |dt| {
        integral_dynamic_deviation(&s, dt, None)
    });
}

#[test]
fn integral_dynamic_feedback_with_the_estimator_is_exact_on_the_loop() {
    let s = moderate_loop();
    check("integral+estimator dynamic/loop", |dt| {
        integral_dynamic_deviation(&s, dt, Some(EstimatorKind::Both))
    });
}

#[test]
fn integral_quasi_static_feedback_error_is_the_designed_ode_on_the_paper_scenario() {
    let s = paper_scenario();
    check("integral quasi-static/paper", |dt| {
        integral_quasi_static_deviation(&s, dt, None)
    });
}

#[test]
fn integral_quasi_static_feedback_with_the_estimator_is_exact_on_the_paper_scenario() {
    let s = paper_scenario();
    check("integral+estimator quasi-static/paper", |dt| {
        integral_quasi_static_deviation(&s, dt, Some(EstimatorKind::Both))
    });
}

#[test]
fn integral_quasi_static_feedback_error_is_the_designed_ode_on_the_loop() {
    let s = moderate_loop();
    check("integral quasi-static/loop", |dt| {
        integral_quasi_static_deviation(&s, dt, None)
    });
}

#[test]
fn integral_quasi_static_feedback_with_the_estimator_is_exact_on_the_loop() {
    let s = moderate_loop();
    check("integral+estimator quasi-static/loop", |dt| {
        integral_quasi_static_deviation(&s, dt, Some(EstimatorKind::Both))
    });
}
