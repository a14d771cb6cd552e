//! The rate-loop output in closed loop (`aerobat_tests::rate_loop::RateLoop`): the moving-frame
//! laws flown through (thrust, ω_cmd, ω̇) and a first-order inner rate loop of time constant
//! τ = 10…40 ms, continuous-time on the ideal plant (dt = 1e-3), on the paper's scenario and the
//! loop. Two claims, printed for docs/verification.md:
//!
//! - with the ω̇ feed-forward the closed loop is the designed ODE to integrator precision for
//!   every τ (ω_cmd and ω̇ are exactly the law's: a wrong ω̇, or a ω_cmd not integrated from it,
//!   breaks this);
//! - with the lag alone the deviation from the designed ODE grows with τ, about linearly (the
//!   first-order perturbation τ·ω̇), and the flight still converges.
//!
//! ```sh
//! cargo test -p aerobat-tests --test rate_loop -- --nocapture
//! ```

use aerobat_control::{DynamicFeedback, QuasiStaticFeedback};
use aerobat_core::{Controller, Reference};
use aerobat_plant::Quadrotor;
use aerobat_sim::{SimConfig, Simulation, TraceRow};
use aerobat_tests::rate_loop::RateLoop;
use aerobat_tests::{
    Scenario, designed_dynamic_error, designed_quasi_static_error, loop_scenario,
    paper_dynamic_gains, paper_quasi_static_gains, paper_scenario, reference_params,
};
use nalgebra::Vector3;

const TIME_CONSTANTS: [f64; 4] = [0.010, 0.020, 0.030, 0.040];

/// The trace, or the run's error (a lagged loop can reach a singular set the law stops at).
fn fly<C: Controller>(scenario: &Scenario, controller: C) -> Result<Vec<TraceRow>, String> {
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let x0 = scenario.initial_state(&r0);
    let config = SimConfig::new(1e-3, scenario.duration).with_t0(scenario.t0);
    let sim = Simulation::new(
        Quadrotor::reference(),
        controller,
        &*scenario.reference,
        x0,
        config,
    )
    .expect("valid simulation");
    let (rows, report) = sim.run_collect();
    match &report.result {
        Ok(_) => Ok(rows),
        Err(e) => Err(format!(
            "{e} (after {:.2} s)",
            rows.last().map_or(0.0, |r| r.t)
        )),
    }
}

/// What one flight through the rate loop gives: the max deviation from the designed ODE and
/// the final position error, m.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    deviation: f64,
    final_error: f64,
}

#[derive(Debug, Clone, Copy)]
enum Law {
    Dynamic,
    QuasiStatic,
}

fn outcome(
    scenario: &Scenario,
    law: Law,
    time_constant: f64,
    feed_forward: bool,
) -> Result<Outcome, String> {
    let r0 = scenario.reference.sample(scenario.t0).expect("t0");
    let x0 = scenario.initial_state(&r0);
    let params = reference_params();
    let rows = match law {
        Law::Dynamic => {
            let law = DynamicFeedback::new(params, paper_dynamic_gains());
            let xi0 = law.initial_state(scenario.t0, &x0, &r0);
            let rows = fly(
                scenario,
                RateLoop {
                    law,
                    params,
                    time_constant,
                    feed_forward,
                },
            )?;
            let deviation = rows
                .iter()
                .map(|row| {
                    let d = designed_dynamic_error(
                        &paper_dynamic_gains(),
                        &x0,
                        &xi0,
                        &r0,
                        row.t - scenario.t0,
                    );
                    (row.position_error_world - d).amax()
                })
                .fold(0.0, f64::max);
            return Ok(Outcome {
                deviation,
                final_error: rows.last().expect("rows").position_error_world.norm(),
            });
        }
        Law::QuasiStatic => fly(
            scenario,
            RateLoop {
                law: QuasiStaticFeedback::new(params, paper_quasi_static_gains()),
                params,
                time_constant,
                feed_forward,
            },
        )?,
    };
    let deviation = rows
        .iter()
        .map(|row| {
            let d = designed_quasi_static_error(
                &paper_quasi_static_gains(),
                &x0,
                &r0,
                row.t - scenario.t0,
            );
            (row.position_error_reference - d).amax()
        })
        .fold(0.0, f64::max);
    Ok(Outcome {
        deviation,
        final_error: rows.last().expect("rows").position_error_world.norm(),
    })
}

/// With the feed-forward: the designed ODE for every τ. Returns the lag-only outcomes.
fn with_feed_forward_exact(scenario: &Scenario, law: Law) -> Vec<Result<Outcome, String>> {
    let label = format!("{law:?}/{}", scenario.name);
    TIME_CONSTANTS
        .iter()
        .map(|&tau| {
            let with = outcome(scenario, law, tau, true)
                .unwrap_or_else(|e| panic!("{label} tau = {tau}: with feed-forward: {e}"));
            let without = outcome(scenario, law, tau, false);
            match &without {
                Ok(o) => println!(
                    "{label} tau = {:.0} ms: with feed-forward max |d - d_ODE| {:.2e} m; lag only {:.2e} m, final |d| {:.2e} m",
                    tau * 1e3,
                    with.deviation,
                    o.deviation,
                    o.final_error
                ),
                Err(e) => println!(
                    "{label} tau = {:.0} ms: with feed-forward max |d - d_ODE| {:.2e} m; lag only: {e}",
                    tau * 1e3,
                    with.deviation
                ),
            }
            assert!(
                with.deviation <= 1e-6,
                "{label} tau = {tau}: with the feed-forward the loop is not the designed ODE ({:e} m)",
                with.deviation
            );
            if let Ok(o) = &without {
                assert!(
                    o.deviation > 1e3 * with.deviation,
                    "{label} tau = {tau}: the lag changes nothing ({:e} m): is the rate loop in the loop?",
                    o.deviation
                );
            }
            without
        })
        .collect()
}

/// Lag only: the deviation ≈ proportional to τ (the first-order perturbation), and, where the
/// reference is gentle (`converges`), the error still decays to below 1 cm.
fn check_proportional(scenario: &Scenario, law: Law, converges: bool) {
    let label = format!("{law:?}/{}", scenario.name);
    let lagged: Vec<Outcome> = with_feed_forward_exact(scenario, law)
        .into_iter()
        .map(|o| o.unwrap_or_else(|e| panic!("{label}: lag only: {e}")))
        .collect();
    for o in &lagged {
        assert!(
            !converges || o.final_error <= 1e-2,
            "{label}: did not converge: {o:?}"
        );
    }
    for (pair, taus) in lagged.windows(2).zip(TIME_CONSTANTS.windows(2)) {
        let ratio = pair[1].deviation / pair[0].deviation;
        let expected = taus[1] / taus[0];
        assert!(
            ratio > 1.0 && (ratio / expected - 1.0).abs() <= 0.35,
            "{label}: deviation {:e} → {:e} m from tau {} → {} s: not ≈ proportional to tau",
            pair[0].deviation,
            pair[1].deviation,
            taus[0],
            taus[1]
        );
    }
}

/// The loop from the moderate error of `exactness.rs`.
fn moderate_loop() -> Scenario {
    loop_scenario(Vector3::new(0.2, 0.3, 0.1), 0.5)
}

#[test]
fn the_dynamic_law_through_a_rate_loop_on_the_paper_scenario() {
    check_proportional(&paper_scenario(), Law::Dynamic, true);
}

#[test]
fn the_quasi_static_law_through_a_rate_loop_on_the_paper_scenario() {
    check_proportional(&paper_scenario(), Law::QuasiStatic, true);
}

/// The loop (2 g, 3.6 rad/s): the lag alone leaves a persistent error, still ∝ τ.
#[test]
fn the_dynamic_law_through_a_rate_loop_on_the_loop() {
    check_proportional(&moderate_loop(), Law::Dynamic, false);
}

/// With the lag alone the quasi-static law meets its singular sets on the loop within 2.5 s for
/// every τ measured (printed; docs/verification.md): only the feed-forward case is asserted.
#[test]
fn the_quasi_static_law_through_a_rate_loop_on_the_loop() {
    let lagged = with_feed_forward_exact(&moderate_loop(), Law::QuasiStatic);
    assert_eq!(lagged.len(), TIME_CONSTANTS.len());
}
