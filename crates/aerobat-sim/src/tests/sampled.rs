//! Sampled-data tests: the control period must be a whole multiple of dt, the zero-order hold
//! holds, a double-integrator controller state is advanced exactly, the trace converges to the
//! continuous-time one as the period shrinks, and command delay and measurement noise behave
//! as specified.

use aerobat_core::{Controller, Plant, RigidBodyState};
use approx::assert_relative_eq;
use nalgebra::{Vector2, Vector3};

use super::systems::{
    ChainController, Circle, GeometricPd, TestPlant, ZeroWrench, distance, hover_at,
    perturbed_start,
};
use crate::{NoiseConfig, SimConfig, SimError, Simulation, TraceRow};

fn chain(jerk_rate: f64, exact_hold: bool) -> ChainController {
    ChainController {
        mass: 0.8,
        gains: [0.0; 4],
        jerk_rate,
        exact_hold,
    }
}

fn geometric_trace(config: SimConfig) -> Vec<TraceRow> {
    let plant = TestPlant::quad(0.8);
    let circle = Circle {
        radius: 0.5,
        rate: 1.5,
        height: 1.0,
    };
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        circle,
        perturbed_start(),
        config,
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    assert!(report.is_completed(), "{:?}", report.result);
    trace
}

fn max_distance(a: &[TraceRow], b: &[TraceRow]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            assert_eq!(p.t, q.t);
            distance(&p.rigid_body, &q.rigid_body)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_control_period_that_is_not_a_whole_multiple_of_dt_is_a_typed_error() {
    let plant = TestPlant::quad(0.8);
    let make = |period: f64| {
        Simulation::new(
            plant,
            ZeroWrench,
            hover_at(1.0),
            perturbed_start(),
            SimConfig::new(1e-3, 1.0).with_control_period(period),
        )
        .map(|_| ())
    };
    for bad in [2.5e-3, 0.5e-3, 1.0000001e-3, 0.0, -1e-3, f64::NAN] {
        assert!(
            matches!(
                make(bad),
                Err(SimError::InvalidConfig {
                    field: "control_period",
                    ..
                })
            ),
            "{bad}"
        );
    }
    // 3e-3 / 1e-3 = 2.9999999999999996 in floating point: a whole multiple within 1e-9.
    assert!(make(3e-3).is_ok());
    assert_eq!(
        SimConfig::new(1e-3, 1.0)
            .with_control_period(3e-3)
            .steps_per_control_period(),
        Ok(3)
    );
}

#[test]
fn the_command_is_held_between_control_instants() {
    let config = SimConfig::new(0.002, 0.5).with_control_period(0.01);
    let trace = geometric_trace(config);
    for (k, pair) in trace.windows(2).enumerate() {
        let next_is_control_instant = (k + 1) % 5 == 0;
        if next_is_control_instant {
            assert_ne!(pair[0].wrench_cmd, pair[1].wrench_cmd, "row {k}");
        } else {
            assert_eq!(pair[0].wrench_cmd, pair[1].wrench_cmd, "row {k}");
            assert_eq!(pair[0].diagnostics, pair[1].diagnostics);
        }
    }
    // The first command is the controller's response to the initial state.
    let plant = TestPlant::quad(0.8);
    let first = GeometricPd::new(plant.params)
        .evaluate(
            0.0,
            &perturbed_start(),
            &(),
            &Circle {
                radius: 0.5,
                rate: 1.5,
                height: 1.0,
            }
            .sample_at(0.0),
        )
        .expect("regular");
    assert_eq!(trace[0].wrench_cmd, first.wrench);
}

trait SampleAt {
    fn sample_at(&self, t: f64) -> aerobat_core::ReferenceSample;
}

impl<R: aerobat_core::Reference> SampleAt for R {
    fn sample_at(&self, t: f64) -> aerobat_core::ReferenceSample {
        self.sample(t).expect("defined")
    }
}

#[test]
fn a_double_integrator_controller_state_is_advanced_exactly() {
    // ξ̈₁ = c held constant: ξ₁(t) = ξ₁(0) + ξ₂(0)t + c t²/2 at every control instant, whatever
    // the period, so the thrust column is m·ξ₁(t_j) to rounding.
    let (c, xi0) = (2.0, Vector2::new(9.0, 0.5));
    let run = |exact_hold: bool| {
        let config = SimConfig::new(0.01, 2.0).with_control_period(0.1);
        let sim = Simulation::new(
            TestPlant::quad(0.8),
            chain(c, exact_hold),
            hover_at(1.0),
            perturbed_start(),
            config,
        )
        .expect("valid config")
        .with_controller_state(xi0);
        let (trace, report) = sim.run_collect();
        assert!(report.is_completed());
        trace
    };
    let exact = |t: f64| 0.8 * (xi0[0] + xi0[1] * t + 0.5 * c * t * t);
    let trace = run(true);
    let mut instants = 0;
    for row in trace.iter().step_by(10) {
        assert_relative_eq!(row.wrench_cmd.thrust, exact(row.t), max_relative = 1e-13);
        instants += 1;
    }
    assert_eq!(instants, 21);
    // The default explicit-Euler advance misses c·T·t/2 (here 0.8·2·0.1·2/2 = 0.16 N at t = 2).
    let euler = run(false);
    assert_relative_eq!(
        exact(2.0) - euler[200].wrench_cmd.thrust,
        0.16,
        epsilon = 1e-9
    );
}

#[test]
fn the_sampled_trace_converges_to_the_continuous_one_as_the_period_shrinks_to_dt() {
    let dt = 1e-3;
    let continuous = geometric_trace(SimConfig::new(dt, 2.0));
    let deviations: Vec<f64> = [16, 8, 4, 2, 1]
        .iter()
        .map(|&m| {
            max_distance(
                &geometric_trace(SimConfig::new(dt, 2.0).with_control_period(m as f64 * dt)),
                &continuous,
            )
        })
        .collect();
    println!("sampled vs continuous, T = 16..1 dt: {deviations:?}");
    // The zero-order hold is first order in T: each halving of T halves the deviation.
    for pair in deviations.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((1.7..2.3).contains(&ratio), "ratio {ratio}");
    }
    // With T = dt, the deviation is itself O(dt) and vanishes as dt → 0.
    let at_dt = |dt: f64| {
        max_distance(
            &geometric_trace(SimConfig::new(dt, 2.0).with_control_period(dt)),
            &geometric_trace(SimConfig::new(dt, 2.0)),
        )
    };
    let (coarse, fine) = (at_dt(2e-3), at_dt(1e-3));
    println!("T = dt: {coarse:e} at dt = 2e-3, {fine:e} at dt = 1e-3");
    assert!((1.7..2.3).contains(&(coarse / fine)));
    // Deviation / dt stays bounded (≈ 17 here, dominated by the body rate under stiff attitude
    // gains kr = 100 s⁻², kw = 20 s⁻¹).
    assert!(fine / 1e-3 < 20.0 && coarse / 2e-3 < 20.0);
}

#[test]
fn sampled_dynamic_controller_converges_to_its_continuous_run() {
    let run = |config: SimConfig| {
        let controller = ChainController {
            mass: 0.8,
            gains: ChainController::POLES_1234,
            jerk_rate: 0.0,
            exact_hold: true,
        };
        let sim = Simulation::new(
            TestPlant::quad(0.8),
            controller,
            hover_at(1.0),
            perturbed_start(),
            config,
        )
        .expect("valid config");
        sim.run_collect().0
    };
    let continuous = run(SimConfig::new(1e-3, 3.0));
    let deviations: Vec<f64> = [8, 4, 2, 1]
        .iter()
        .map(|&m| {
            max_distance(
                &run(SimConfig::new(1e-3, 3.0).with_control_period(m as f64 * 1e-3)),
                &continuous,
            )
        })
        .collect();
    println!("dynamic controller, sampled vs continuous: {deviations:?}");
    for pair in deviations.windows(2) {
        assert!((1.7..2.3).contains(&(pair[0] / pair[1])));
    }
}

#[test]
fn a_command_delay_shifts_the_applied_commands_by_whole_periods() {
    // An open-loop command sequence (ξ driven by a constant jerk rate), so delayed and undelayed
    // runs command the same sequence.
    let run = |delay: usize| {
        let config = SimConfig::new(0.01, 1.0)
            .with_control_period(0.05)
            .with_command_delay(delay);
        let sim = Simulation::new(
            TestPlant::quad(0.8),
            chain(3.0, true),
            hover_at(1.0),
            perturbed_start(),
            config,
        )
        .expect("valid config");
        sim.run_collect().0
    };
    let undelayed = run(0);
    let delayed = run(3);
    let initial = undelayed[0].wrench_cmd;
    for (k, row) in delayed.iter().enumerate() {
        let j = k / 5; // control period index
        let expected = if j >= 3 {
            undelayed[(j - 3) * 5].wrench_cmd
        } else {
            initial
        };
        assert_eq!(row.wrench_cmd, expected, "row {k}");
    }
    assert_ne!(delayed[100].wrench_cmd, undelayed[100].wrench_cmd);
    let plant = TestPlant::quad(0.8);
    let continuous_with_delay = Simulation::new(
        plant,
        ZeroWrench,
        hover_at(1.0),
        perturbed_start(),
        SimConfig::new(0.01, 1.0).with_command_delay(1),
    );
    assert!(matches!(
        continuous_with_delay,
        Err(SimError::InvalidConfig {
            field: "command_delay_periods",
            ..
        })
    ));
}

#[test]
fn measurement_noise_has_the_configured_statistics_and_is_reproducible() {
    // A body at rest in zero gravity under zero wrench: the truth stays at the origin with R = I,
    // so the controller's measured d̄ and tilt are pure noise.
    let plant = TestPlant::torque_free([1.0, 2.0, 2.5]);
    let x0 = RigidBodyState::at_rest(Vector3::zeros());
    let noise = NoiseConfig::new(0.02, 0.1, 0.01, 0.05, 11);
    let run = |noise: Option<NoiseConfig>| {
        let mut config = SimConfig::new(0.01, 40.0).with_control_period(0.01);
        config.noise = noise;
        Simulation::new(plant, ZeroWrench, hover_at(0.0), x0, config)
            .expect("valid config")
            .run_collect()
            .0
    };
    let trace = run(Some(noise));
    let n = trace.len() as f64;
    let mut sum_sq = Vector3::zeros();
    let mut mean = Vector3::zeros();
    let mut tilt_sq = 0.0;
    for row in &trace {
        let e = row.diagnostics.position_error_reference;
        mean += e / n;
        sum_sq += e.component_mul(&e) / n;
        tilt_sq += row.diagnostics.tilt_angle.powi(2) / n;
        assert_eq!(row.rigid_body, x0);
    }
    println!(
        "noise: mean {mean:?}, rms {:?}, E[α²] {tilt_sq:e}",
        sum_sq.map(f64::sqrt)
    );
    for i in 0..3 {
        assert!(mean[i].abs() < 5.0 * 0.02 / n.sqrt());
        assert_relative_eq!(sum_sq[i].sqrt(), 0.02, max_relative = 0.05);
    }
    // The tilt of R·exp(θ) with θ ~ N(0, σ²I): α² ≈ θx² + θy², mean 2σ².
    assert_relative_eq!(tilt_sq, 2.0 * 0.01 * 0.01, max_relative = 0.1);
    // Same seed → the same run; another seed → another run; zero σ → the noise-free run.
    assert_eq!(run(Some(noise)), trace);
    assert_ne!(run(Some(NoiseConfig { seed: 12, ..noise })), trace);
    assert_eq!(
        run(Some(NoiseConfig::new(0.0, 0.0, 0.0, 0.0, 3))),
        run(None)
    );
    // Noise needs the sampled-data mode.
    let config = SimConfig::new(0.01, 1.0).with_noise(noise);
    assert!(matches!(
        Simulation::new(plant, ZeroWrench, hover_at(0.0), x0, config),
        Err(SimError::InvalidConfig { field: "noise", .. })
    ));
    let _ = plant.output(0.0, &x0);
}
