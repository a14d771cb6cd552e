//! Campaign tests: identical results for 1 and 2 threads, each run reproducible alone from its
//! seed, the progress callback, and the aggregate statistics on a case with a known answer.

use std::sync::Mutex;

use aerobat_core::{RigidBodyParams, RigidBodyState};
use nalgebra::Vector3;
use rand::Rng;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::systems::{Circle, GeometricPd, TestPlant, perturbed_start};
use crate::campaign::{percentile, run_rng};
use crate::random::{in_ball, relative, rotation_vector};
use crate::{
    Aggregate, Campaign, Metrics, NoiseConfig, Percentiles, RunReport, SimConfig, SimError,
    Simulation,
};

/// One perturbed run: true mass ±20 %, inertia ±10 %, initial position and attitude errors, a
/// noise seed; the controller keeps the nominal model.
fn perturbed_run(_index: usize, rng: &mut Xoshiro256PlusPlus) -> RunReport {
    let nominal = RigidBodyParams::diagonal(0.8, [0.005, 0.006, 0.009]).expect("valid");
    let moments = [0.005, 0.006, 0.009].map(|i| relative(rng, i, 0.1));
    let plant = TestPlant {
        params: RigidBodyParams::diagonal(relative(rng, 0.8, 0.2), moments)
            .expect("valid perturbed inertia"),
        ..TestPlant::quad(0.8)
    };
    let start = perturbed_start();
    let x0 = RigidBodyState {
        position_world: start.position_world + in_ball(rng, 0.3),
        world_from_body: start.world_from_body * aerobat_so3::exp(&rotation_vector(rng, 0.3)),
        ..start
    };
    let noise = NoiseConfig::new(0.005, 0.01, 2e-3, 1e-2, rng.next_u64());
    let config = SimConfig::new(0.005, 1.5)
        .with_control_period(0.01)
        .with_noise(noise);
    let circle = Circle {
        radius: 0.5,
        rate: 1.5,
        height: 1.0,
    };
    match Simulation::new(plant, GeometricPd::new(nominal), circle, x0, config) {
        Ok(sim) => sim.run(&mut ()),
        Err(err) => panic!("test configuration is valid: {err}"),
    }
}

#[test]
fn campaign_results_do_not_depend_on_the_thread_count() {
    let campaign = Campaign::new(6, 2024);
    let one = campaign
        .with_threads(1)
        .run(perturbed_run, None)
        .expect("pool");
    let two = campaign
        .with_threads(2)
        .run(perturbed_run, None)
        .expect("pool");
    assert_eq!(one, two);
    assert_eq!(one.aggregate.runs, 6);
    assert_eq!(one.aggregate.completed, 6);
    // The runs really differ, and each one is reproduced alone from its seed.
    let finals: Vec<f64> = one
        .reports
        .iter()
        .map(|r| r.metrics.expect("rows").max_position_error)
        .collect();
    assert!(finals.windows(2).all(|w| w[0] != w[1]));
    assert_eq!(perturbed_run(4, &mut run_rng(2024, 4)), one.reports[4]);
    // Another master seed gives another campaign.
    let other = Campaign::new(6, 2025)
        .with_threads(2)
        .run(perturbed_run, None)
        .expect("pool");
    assert_ne!(other.reports, one.reports);
}

#[test]
fn the_progress_callback_counts_every_run() {
    let calls = Mutex::new(Vec::new());
    let progress =
        |done: usize, total: usize| calls.lock().expect("not poisoned").push((done, total));
    let values = Campaign::new(25, 1)
        .with_threads(2)
        .map(|index, _| index * 2, Some(&progress))
        .expect("pool");
    assert_eq!(values, (0..25).map(|i| i * 2).collect::<Vec<_>>());
    let mut calls = calls.into_inner().expect("not poisoned");
    calls.sort_unstable();
    assert_eq!(calls, (1..=25).map(|done| (done, 25)).collect::<Vec<_>>());
}

fn synthetic(max_error: f64, final_error: f64, completed: bool) -> RunReport {
    let metrics = Metrics {
        rows: 10,
        t_start: 0.0,
        t_end: 1.0,
        max_position_error: max_error,
        rms_position_error: max_error / 2.0,
        final_position_error: final_error,
        settling_time: None,
        settling_threshold: 0.01,
        max_twist_error: 0.0,
        final_twist_error: 0.0,
        max_tilt_angle: 0.0,
        min_free_fall_margin: 9.81,
        min_singularity_margin: 2.0,
        saturated_time: 0.0,
        peak_rotor_force: 2.0,
        thrust_effort: 0.0,
        torque_effort: 0.0,
    };
    RunReport {
        result: if completed {
            Ok(())
        } else {
            Err(SimError::NonFinite {
                t: 0.5,
                stage_t: 0.5,
                what: "state",
            })
        },
        t_end: 1.0,
        steps: 9,
        metrics: Some(metrics),
        final_rigid_body: RigidBodyState::at_rest(Vector3::zeros()),
        final_integral: None,
    }
}

#[test]
fn aggregate_statistics_on_a_known_case() {
    // Runs 0..100 complete with max errors 100, 99, …, 1 (unsorted on purpose) and final errors
    // (i + 1)/1000; runs 100..110 fail with huge errors that must not enter the statistics.
    let report = Campaign::new(110, 5)
        .with_threads(2)
        .run(
            |i, _| {
                if i < 100 {
                    synthetic((100 - i) as f64, (i + 1) as f64 / 1000.0, true)
                } else {
                    synthetic(1e9, 1e9, false)
                }
            },
            None,
        )
        .expect("pool");
    let a = &report.aggregate;
    assert_eq!((a.runs, a.completed), (110, 100));
    assert_eq!(a.success_rate, 100.0 / 110.0);
    let max = a.max_position_error.expect("completed runs");
    assert_eq!(
        (max.count, max.min, max.p50, max.p90, max.p99, max.max),
        (100, 1.0, 50.0, 90.0, 99.0, 100.0)
    );
    assert_eq!(max.mean, 50.5);
    let fin = a.final_position_error.expect("completed runs");
    assert_eq!(
        (fin.p50, fin.p90, fin.p99, fin.max),
        (0.05, 0.09, 0.099, 0.1)
    );
    assert_eq!(a.rms_position_error.expect("completed").p50, 25.0);
    // Nothing completed: no statistics, success rate 0.
    let none = Aggregate::from_reports(&[synthetic(1.0, 1.0, false)]);
    assert_eq!((none.success_rate, none.max_position_error), (0.0, None));
    assert_eq!(Aggregate::from_reports(&[]).success_rate, 0.0);
}

#[test]
fn nearest_rank_percentiles_on_small_and_degenerate_samples() {
    assert_eq!(percentile(&[7.0], 1.0), Some(7.0));
    assert_eq!(percentile(&[7.0], 100.0), Some(7.0));
    assert_eq!(percentile(&[1.0, 2.0, 3.0], 0.0), None);
    assert_eq!(percentile(&[1.0, 2.0, 3.0], 100.5), None);
    assert_eq!(percentile(&[], 50.0), None);
    // ⌈p·n/100⌉ with n = 3: p = 33.3 → rank 1, p = 34 → rank 2, p = 66.7 → rank 3.
    assert_eq!(percentile(&[1.0, 2.0, 3.0], 33.3), Some(1.0));
    assert_eq!(percentile(&[1.0, 2.0, 3.0], 34.0), Some(2.0));
    assert_eq!(percentile(&[1.0, 2.0, 3.0], 66.7), Some(3.0));
    assert_eq!(Percentiles::from_values(&[1.0, f64::NAN]), None);
    let p = Percentiles::from_values(&[3.0, -1.0, 2.0]).expect("finite");
    assert_eq!((p.min, p.p50, p.max, p.mean), (-1.0, 2.0, 3.0, 4.0 / 3.0));
}

#[test]
fn standard_normals_have_zero_mean_unit_variance_and_independent_pairs() {
    let mut rng = run_rng(99, 0);
    let n = 100_000;
    let (mut mean, mut var, mut cross) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        let (a, b) = crate::random::standard_normal_pair(&mut rng);
        mean += (a + b) / (2 * n) as f64;
        var += (a * a + b * b) / (2 * n) as f64;
        cross += a * b / n as f64;
    }
    // Standard errors: 1/√(2n) ≈ 2.2e-3 for the mean, ≈ 3.2e-3 for the variance, 3.2e-3 for a·b.
    assert!(mean.abs() < 0.012, "{mean}");
    assert!((var - 1.0).abs() < 0.02, "{var}");
    assert!(cross.abs() < 0.016, "{cross}");
    let u: Vec<f64> = (0..1000)
        .map(|_| crate::random::uniform(&mut rng, 2.0, 3.0))
        .collect();
    assert!(u.iter().all(|v| (2.0..3.0).contains(v)));
}
