//! Metrics against a closed form: the vertical PD loop from 0.5 m below the reference has
//! d(t) = −1.5e^{−2t} + e^{−3t} and thrust f(t) = m(g − 6e^{−2t} + 9e^{−3t}), from which max,
//! RMS and final error, settling time, saturation time, peak rotor force, minimal free-fall
//! margin and thrust effort follow independently of the simulator.

use aerobat_core::RigidBodyState;
use approx::assert_relative_eq;
use nalgebra::Vector3;

use super::systems::{GeometricPd, TestPlant, hover_at};
use crate::{SimConfig, Simulation};

const MASS: f64 = 0.8;

fn error(t: f64) -> f64 {
    -1.5 * (-2.0 * t).exp() + (-3.0 * t).exp()
}

fn thrust(t: f64) -> f64 {
    MASS * (9.81 - 6.0 * (-2.0 * t).exp() + 9.0 * (-3.0 * t).exp())
}

/// The root of a decreasing `f − level` in [lo, hi].
fn bisect(f: impl Fn(f64) -> f64, level: f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > level { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// Composite Simpson rule with 10⁴ panels.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 10_000;
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn metrics_match_the_closed_form_of_the_vertical_loop() {
    let (dt, duration) = (1e-3, 4.0);
    let rotor_force_max = 2.3;
    let plant = TestPlant {
        rotor_force_max,
        ..TestPlant::quad(MASS)
    };
    let x0 = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 0.5));
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        hover_at(1.0),
        x0,
        SimConfig::new(dt, duration),
    )
    .expect("valid config");
    let report = sim.run(&mut ());
    let m = report.metrics.expect("completed");
    assert_eq!(m.rows, 4001);
    assert_relative_eq!(m.max_position_error, 0.5, epsilon = 1e-12);
    assert_relative_eq!(
        m.final_position_error,
        error(duration).abs(),
        max_relative = 1e-8
    );
    let rms = (simpson(|t| error(t).powi(2), 0.0, duration) / duration).sqrt();
    assert_relative_eq!(m.rms_position_error, rms, max_relative = 1e-6);
    // Settling: |d| = 1.5e^{−2t} − e^{−3t} drops below 1 cm once; the metric is the first row below.
    let settle = bisect(|t| error(t).abs(), 0.01, 0.0, 4.0);
    let measured = m.settling_time.expect("settles");
    assert!(
        measured >= settle && measured - settle <= dt,
        "{measured} vs {settle}"
    );
    // Saturation while f/4 > F_max, i.e. up to the root of f = 4 F_max (f decreases until t = ln(27/12)).
    let t_sat = bisect(thrust, 4.0 * rotor_force_max, 0.0, (27.0_f64 / 12.0).ln());
    assert!(
        (m.saturated_time - t_sat).abs() <= dt,
        "{} vs {t_sat}",
        m.saturated_time
    );
    assert_relative_eq!(m.peak_rotor_force, thrust(0.0) / 4.0, max_relative = 1e-12);
    // min ‖a‖ = min f/m at t = ln(27/12).
    let t_min = (27.0_f64 / 12.0).ln();
    assert_relative_eq!(
        m.min_free_fall_margin,
        thrust(t_min) / MASS,
        max_relative = 1e-6
    );
    assert_relative_eq!(
        m.thrust_effort,
        simpson(|t| thrust(t).powi(2), 0.0, duration),
        max_relative = 1e-6
    );
    assert_eq!(
        (m.torque_effort, m.max_tilt_angle, m.max_twist_error),
        (0.0, 0.0, 0.0)
    );
    assert_relative_eq!(m.min_singularity_margin, 2.0);
    assert_eq!(m.settling_threshold, 0.01);
}

#[test]
fn a_run_that_does_not_settle_has_no_settling_time() {
    let plant = TestPlant::quad(MASS);
    let x0 = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 0.5));
    let config = SimConfig::new(1e-2, 1.0).with_settling_threshold(1e-3);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        hover_at(1.0),
        x0,
        config,
    )
    .expect("valid config");
    let m = sim.run(&mut ()).metrics.expect("completed");
    assert_eq!(m.settling_time, None);
    assert_eq!(m.saturated_time, 0.0);
}

/// The metrics of a run (computed online without building rows for the `()` sink, angles by
/// key) equal the metrics recomputed from its collected rows: a tilted, spinning start
/// around a circle, so tilt and twist vary.
#[test]
fn metrics_without_rows_equal_metrics_from_the_rows() {
    use super::systems::{Circle, perturbed_start};
    let plant = TestPlant::quad(MASS);
    let reference = Circle {
        radius: 0.5,
        rate: 1.5,
        height: 1.0,
    };
    for config in [
        SimConfig::new(1e-3, 3.0),
        SimConfig::new(1e-3, 3.0).with_control_period(2e-3),
    ] {
        let sim = Simulation::new(
            plant,
            GeometricPd::new(plant.params),
            reference,
            perturbed_start(),
            config,
        )
        .expect("valid config");
        let online = sim.run(&mut ()).metrics.expect("completed");
        let (rows, report) = sim.run_collect();
        assert_eq!(
            report.metrics,
            Some(online),
            "the sink does not change the metrics"
        );
        let mut offline = crate::MetricsAccumulator::new(config.settling_threshold);
        for row in &rows {
            offline.record(row);
        }
        let offline = offline.finish().expect("rows");
        assert!(online.max_tilt_angle > 0.1 && online.max_twist_error > 0.01);
        for (name, a, b) in [
            ("max tilt", online.max_tilt_angle, offline.max_tilt_angle),
            ("max twist", online.max_twist_error, offline.max_twist_error),
            (
                "final twist",
                online.final_twist_error,
                offline.final_twist_error,
            ),
        ] {
            assert!((a - b).abs() <= 4.0 * f64::EPSILON, "{name}: {a} vs {b}");
        }
        let max_row_tilt = rows.iter().map(|r| r.tilt_angle).fold(0.0, f64::max);
        assert!((online.max_tilt_angle - max_row_tilt).abs() <= 4.0 * f64::EPSILON);
        let same = crate::Metrics {
            max_tilt_angle: offline.max_tilt_angle,
            max_twist_error: offline.max_twist_error,
            final_twist_error: offline.final_twist_error,
            ..online
        };
        assert_eq!(same, offline);
    }
}

/// The diamond-angle key orders angles on [0, π] as the angles do, including pairs 1e-12 apart
/// next to π/2 (where sin θ alone cannot tell them apart) and next to 0 and π.
#[test]
fn half_turn_keys_order_angles() {
    use crate::trace::HalfTurn;
    let mut angles: Vec<f64> = (0..=2000)
        .map(|i| std::f64::consts::PI * f64::from(i) / 2000.0)
        .collect();
    for centre in [0.0, std::f64::consts::FRAC_PI_2, std::f64::consts::PI] {
        for k in 1..=5 {
            for sign in [-1.0, 1.0] {
                let a: f64 = centre + sign * 1e-12 * f64::from(k);
                if (0.0..=std::f64::consts::PI).contains(&a) {
                    angles.push(a);
                }
            }
        }
    }
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let keys: Vec<f64> = angles
        .iter()
        .map(|&a| HalfTurn::new(a.sin(), a.cos()).key())
        .collect();
    for (w, a) in keys.windows(2).zip(angles.windows(2)) {
        assert!(w[1] > w[0], "keys of {} and {} are not ordered", a[0], a[1]);
    }
    for &a in &angles {
        let back = HalfTurn::new(a.sin(), a.cos()).angle();
        assert!((back - a).abs() <= 2.0 * f64::EPSILON * a.max(1.0), "{a}");
    }
}
