//! The moving-frame laws in `f32` on the `f64` plant (`aerobat_tests::single::Single`: state
//! and reference rounded to `f32`, the law and its state in `f32`, the wrench widened): how far
//! the closed-loop error is from the designed linear ODE. In `f64` the deviation is RK4
//! truncation (≤ 1e-7 m at dt = 1e-3, `exactness.rs`); in `f32` it is the rounding of the law's
//! inputs and arithmetic (unit roundoff 6e-8 on positions of metres, accelerations of 10 m/s²,
//! snaps of 10–100 m/s⁴), filtered by the designed error dynamics: a floor that does not shrink
//! with dt. The test pins that floor from both sides — far above the `f64` deviation (the law
//! really computes in `f32`) and far below the errors being corrected — and prints the numbers
//! docs/embedded.md quotes:
//!
//! ```sh
//! cargo test -p aerobat-tests --test single_precision -- --nocapture
//! ```

use aerobat_control::{
    DynamicFeedback, DynamicFeedbackOf, Estimator, EstimatorKind, IntegralDynamicFeedbackOf,
    IntegralDynamicGains, Pole, QuasiStaticFeedback, QuasiStaticFeedbackOf,
};
use aerobat_core::{Controller, Reference};
use aerobat_plant::Quadrotor;
use aerobat_sim::{SimConfig, Simulation, TraceRow};
use aerobat_tests::single::Single;
use aerobat_tests::{
    Scenario, designed_error, designed_quasi_static_error, designed_twist, dynamic_initial_jet,
    loop_scenario, paper_dynamic_gains, paper_quasi_static_gains, paper_scenario, reference_params,
    twist_initial,
};
use nalgebra::{Vector2, Vector3};

/// The trace of `controller` flying `scenario` continuous-time at dt = 1e-3, or sampled-data at
/// `control_period`.
fn fly<C: Controller>(
    scenario: &Scenario,
    controller: C,
    control_period: Option<f64>,
) -> Vec<TraceRow> {
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let x0 = scenario.initial_state(&r0);
    let dt = control_period.unwrap_or(1e-3);
    let mut config = SimConfig::new(dt, scenario.duration).with_t0(scenario.t0);
    if let Some(h) = control_period {
        config = config.with_control_period(h);
    }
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
    rows
}

/// Max |d − d_designed| (m) and |δ − δ_designed| (rad) of a dynamic-law trace from ξ(0).
fn dynamic_deviation(scenario: &Scenario, rows: &[TraceRow], xi0: &Vector2<f64>) -> (f64, f64) {
    let gains = paper_dynamic_gains();
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let x0 = scenario.initial_state(&r0);
    let jet = dynamic_initial_jet(&x0, xi0, &r0);
    let twist0 = twist_initial(&x0, &r0);
    rows.iter().fold((0.0, 0.0), |(p, w), row| {
        let t = row.t - scenario.t0;
        let d =
            Vector3::from_fn(|i, _| designed_error(gains.position()[i].coefficients(), &jet[i], t));
        let delta = designed_error(gains.twist().coefficients(), &twist0, t);
        (
            p.max((row.position_error_world - d).amax()),
            w.max((row.twist_angle - delta).abs()),
        )
    })
}

/// Max |d̄ − d̄_designed| and |δ − δ_designed| of a quasi-static trace.
fn quasi_static_deviation(scenario: &Scenario, rows: &[TraceRow]) -> (f64, f64) {
    let gains = paper_quasi_static_gains();
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let x0 = scenario.initial_state(&r0);
    rows.iter().fold((0.0, 0.0), |(p, w), row| {
        let t = row.t - scenario.t0;
        let dbar = designed_quasi_static_error(&gains, &x0, &r0, t);
        let delta = designed_twist(gains.twist().coefficients(), &x0, &r0, t);
        (
            p.max((row.position_error_reference - dbar).amax()),
            w.max((row.twist_angle - delta).abs()),
        )
    })
}

/// Max position difference of two traces of the same flight, m.
fn trace_difference(a: &[TraceRow], b: &[TraceRow]) -> f64 {
    assert_eq!(a.len(), b.len(), "same flight, same rows");
    a.iter()
        .zip(b)
        .map(|(a, b)| (a.rigid_body.position_world - b.rigid_body.position_world).amax())
        .fold(0.0, f64::max)
}

/// The `f32` floor: above `f64`'s deviation by far (the law computes in `f32`), below `bound`.
fn assert_single_floor(label: &str, double: (f64, f64), single: (f64, f64), bound: f64) {
    println!(
        "{label}: max |d - d_ODE| f64 {:.2e} m, f32 {:.2e} m; max |delta - delta_ODE| f64 {:.2e} rad, f32 {:.2e} rad",
        double.0, single.0, double.1, single.1
    );
    assert!(double.0 <= 1e-7, "{label}: f64 deviation {:e}", double.0);
    assert!(
        single.0 >= 1e-7 && single.0 >= 10.0 * double.0,
        "{label}: the f32 law deviates by {:e} m, no more than f64 ({:e} m): is it f32?",
        single.0,
        double.0
    );
    assert!(
        single.0 <= bound,
        "{label}: f32 deviation {:e} m > {bound:e} m",
        single.0
    );
    assert!(
        single.1 <= bound,
        "{label}: f32 twist deviation {:e} rad > {bound:e}",
        single.1
    );
}

fn check_dynamic(scenario: &Scenario, bound: f64) {
    let params = reference_params();
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let double = DynamicFeedback::new(params, paper_dynamic_gains());
    let single = Single(DynamicFeedbackOf::<f32>::new(params, paper_dynamic_gains()));
    let x0 = scenario.initial_state(&r0);
    let xi0_double = double.initial_state(scenario.t0, &x0, &r0);
    let xi0_single = single.initial_state(scenario.t0, &x0, &r0).0.map(f64::from);
    let rows_double = fly(scenario, double, None);
    let rows_single = fly(scenario, single, None);
    let label = format!("dynamic/{} continuous", scenario.name);
    assert_single_floor(
        &label,
        dynamic_deviation(scenario, &rows_double, &xi0_double),
        dynamic_deviation(scenario, &rows_single, &xi0_single),
        bound,
    );
    // Sampled at 500 Hz, as firmware runs it: the f32 trajectory against the f64 one.
    let sampled = trace_difference(
        &fly(scenario, double, Some(0.002)),
        &fly(scenario, single, Some(0.002)),
    );
    println!(
        "dynamic/{} 500 Hz: max |r_f32 - r_f64| {sampled:.2e} m",
        scenario.name
    );
    assert!(
        sampled <= bound,
        "dynamic/{} 500 Hz: {sampled:e} m",
        scenario.name
    );
}

fn check_quasi_static(scenario: &Scenario, bound: f64) {
    let params = reference_params();
    let double = QuasiStaticFeedback::new(params, paper_quasi_static_gains());
    let single = Single(QuasiStaticFeedbackOf::<f32>::new(
        params,
        paper_quasi_static_gains(),
    ));
    let rows_double = fly(scenario, double, None);
    let rows_single = fly(scenario, single, None);
    let label = format!("quasi-static/{} continuous", scenario.name);
    assert_single_floor(
        &label,
        quasi_static_deviation(scenario, &rows_double),
        quasi_static_deviation(scenario, &rows_single),
        bound,
    );
    let sampled = trace_difference(
        &fly(scenario, double, Some(0.002)),
        &fly(scenario, single, Some(0.002)),
    );
    println!(
        "quasi-static/{} 500 Hz: max |r_f32 - r_f64| {sampled:.2e} m",
        scenario.name
    );
    assert!(
        sampled <= bound,
        "quasi-static/{} 500 Hz: {sampled:e} m",
        scenario.name
    );
}

/// The loop from the moderate error of `exactness.rs` (the quasi-static law meets its
/// orthogonal set from the paper's δ(0) = 0.99π on the loop).
fn moderate_loop() -> Scenario {
    loop_scenario(Vector3::new(0.2, 0.3, 0.1), 0.5)
}

/// The dynamic law's own state ξ (ξ₁ ≈ 10 m/s²) is integrated in `f32`: every stage rounds it
/// to 9.5e-7 m/s², a drift the position loop corrects only at its pole (docs/embedded.md).
#[test]
fn the_f32_dynamic_law_is_the_designed_ode_to_single_precision_on_the_paper_scenario() {
    check_dynamic(&paper_scenario(), 1e-3);
}

#[test]
fn the_f32_dynamic_law_is_the_designed_ode_to_single_precision_on_the_loop() {
    check_dynamic(&moderate_loop(), 1e-4);
}

#[test]
fn the_f32_quasi_static_law_is_the_designed_ode_to_single_precision_on_the_paper_scenario() {
    check_quasi_static(&paper_scenario(), 1e-4);
}

#[test]
fn the_f32_quasi_static_law_is_the_designed_ode_to_single_precision_on_the_loop() {
    check_quasi_static(&moderate_loop(), 1e-4);
}

#[test]
fn the_f32_integral_law_with_the_estimator_is_the_designed_ode_to_single_precision() {
    let scenario = paper_scenario();
    let gains = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 3])
        .expect("stable poles");
    let law = Single(
        IntegralDynamicFeedbackOf::<f32>::new(reference_params(), gains)
            .with_estimator(Estimator::with_default_poles(EstimatorKind::Both)),
    );
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let x0 = scenario.initial_state(&r0);
    let xi0 = law.initial_state(scenario.t0, &x0, &r0).0.0.map(f64::from);
    let rows = fly(&scenario, law, None);
    let jet = dynamic_initial_jet(&x0, &xi0, &r0);
    let twist0 = twist_initial(&x0, &r0);
    let (position, twist) = rows.iter().fold((0.0_f64, 0.0_f64), |(p, w), row| {
        let t = row.t - scenario.t0;
        let d =
            Vector3::from_fn(|i, _| designed_error(gains.position()[i].coefficients(), &jet[i], t));
        let delta = designed_error(gains.twist().coefficients(), &twist0, t);
        (
            p.max((row.position_error_world - d).amax()),
            w.max((row.twist_angle - delta).abs()),
        )
    });
    println!(
        "integral+estimator dynamic/paper continuous: max |d - d_ODE| f32 {position:.2e} m, |delta - delta_ODE| {twist:.2e} rad"
    );
    assert!((1e-7..=1e-3).contains(&position), "{position:e} m");
    assert!(twist <= 1e-4, "{twist:e} rad");
}
