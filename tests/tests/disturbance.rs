//! Disturbance rejection by the integral variants of the laws, measured against the plain laws
//! in the same runs: the controllers' model is 20 % lighter and 30 % less inert than the vehicle
//! (continuous-time loop, dt = 2e-3), optionally with body drag and gusty wind; the maximum |d|
//! over the last third of the run. The compare table of docs/verification.md is printed by
//! `cargo test -p aerobat-tests --release --test disturbance -- --nocapture table`.

use aerobat_control::{
    AntiWindup, DynamicFeedback, DynamicGains, Estimator, EstimatorKind, IntegralDynamicFeedback,
    IntegralDynamicGains, IntegralGains, IntegralLee, IntegralQuasiStaticFeedback,
    IntegralQuasiStaticGains, LeeController, LeeGains, Pole, QuasiStaticFeedback, QuasiStaticGains,
};
use aerobat_core::{Controller, RigidBodyParams};
use aerobat_plant::{Quadrotor, QuadrotorParams, Wind};
use aerobat_sim::{SimError, TraceRow};
use aerobat_tests::{InitialError, Scenario, fly, loop_scenario, paper_scenario};
use nalgebra::Vector3;

fn model() -> RigidBodyParams {
    *Quadrotor::reference().params().rigid_body()
}

/// The vehicle: 1.2× the model's mass, 1.3× its inertia, optionally with body drag
/// (0.1, 0.1, 0.2) kg/s and a 2 m/s wind gusting ±(1, 1, 0.3) m/s at 2 rad/s.
fn vehicle(weather: bool) -> Quadrotor {
    let nominal = model();
    let true_body = RigidBodyParams::new(nominal.mass() * 1.2, nominal.inertia() * 1.3)
        .expect("scaled params are valid");
    let mut params =
        QuadrotorParams::new(true_body, Quadrotor::reference().params().mixer().clone());
    if !weather {
        return Quadrotor::new(params);
    }
    params = params.with_body_drag([0.1, 0.1, 0.2]).expect("drag");
    let wind = Wind::gust(
        Vector3::new(2.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.3),
        2.0,
        0.0,
    )
    .expect("gust");
    Quadrotor::new(params).with_wind(wind)
}

/// Max |d| over the last third, or the error that stopped the run.
fn last_third(rows: &[TraceRow], status: &Result<(), SimError>) -> Result<f64, String> {
    if let Err(e) = status {
        return Err(format!(
            "stops at t = {:.3} s: {e}",
            rows.last().map_or(0.0, |r| r.t)
        ));
    }
    let third = rows.len() / 3;
    Ok(rows[rows.len() - third..]
        .iter()
        .map(|r| r.position_error_world.norm())
        .fold(0.0, f64::max))
}

fn poles(p: f64, n: usize) -> Vec<Pole> {
    vec![Pole::Real(p); n]
}

fn integral_dynamic(p: f64, estimator: Option<EstimatorKind>) -> IntegralDynamicFeedback {
    let gains = IntegralDynamicGains::from_poles(&poles(p, 5), &poles(p, 3)).expect("poles");
    let law = IntegralDynamicFeedback::new(model(), gains);
    match estimator {
        Some(kind) => law.with_estimator(Estimator::with_default_poles(kind)),
        None => law,
    }
}

fn plain_dynamic(p: f64) -> DynamicFeedback {
    DynamicFeedback::new(
        model(),
        DynamicGains::from_poles(&poles(p, 4), &poles(p, 2)).expect("poles"),
    )
}

fn integral_quasi_static(p: f64, estimator: Option<EstimatorKind>) -> IntegralQuasiStaticFeedback {
    let gains = IntegralQuasiStaticGains::from_poles(&poles(p, 3), &poles(p, 5), &poles(p, 3))
        .expect("poles");
    let law = IntegralQuasiStaticFeedback::new(model(), gains);
    match estimator {
        Some(kind) => law.with_estimator(Estimator::with_default_poles(kind)),
        None => law,
    }
}

fn plain_quasi_static(p: f64) -> QuasiStaticFeedback {
    QuasiStaticFeedback::new(
        model(),
        QuasiStaticGains::from_poles(&poles(p, 2), &poles(p, 4), &poles(p, 2)).expect("poles"),
    )
}

fn plain_lee(p: f64) -> LeeController {
    LeeController::new(
        model(),
        LeeGains::new(
            aerobat_control::ScalarGains::from_poles(&poles(p, 2)).expect("poles"),
            *LeeGains::default().attitude(),
        ),
    )
}

fn integral_lee(p: f64) -> IntegralLee {
    IntegralLee::new(
        model(),
        IntegralGains::from_poles(&poles(p, 3)).expect("poles"),
        *LeeGains::default().attitude(),
    )
}

fn moderate_loop() -> Scenario {
    loop_scenario(Vector3::new(0.2, 0.3, 0.1), 0.5)
}

fn measure<C: Controller>(
    controller: C,
    scenario: &Scenario,
    weather: bool,
) -> Result<f64, String> {
    let (rows, status) = fly(vehicle(weather), controller, scenario, 2e-3);
    last_third(&rows, &status)
}

#[test]
fn integral_and_thrust_scale_reject_the_mass_mismatch_on_the_paper_scenario() {
    let s = paper_scenario();
    let plain = measure(plain_dynamic(-1.5), &s, false).expect("plain flies");
    let rejected = measure(
        integral_dynamic(-1.5, Some(EstimatorKind::ThrustScale)),
        &s,
        false,
    )
    .expect("integral flies");
    println!(
        "paper, model 20 % light / 30 % less inert: plain {plain:.3} m, integral + thrust scale {rejected:.4} m"
    );
    assert!(plain > 4.0, "the plain law's offset {plain}");
    assert!(rejected <= 0.05, "last-third max |d| {rejected} > 0.05 m");
}

#[test]
fn integral_and_thrust_scale_reject_the_mass_mismatch_on_the_loop() {
    let s = moderate_loop();
    let plain = measure(plain_dynamic(-3.0), &s, false).expect("plain flies");
    let rejected = measure(
        integral_dynamic(-3.0, Some(EstimatorKind::ThrustScale)),
        &s,
        false,
    )
    .expect("integral flies");
    println!(
        "loop, model 20 % light / 30 % less inert, poles -3: plain {plain:.3} m, integral + thrust scale {rejected:.4} m"
    );
    assert!(plain > 0.5, "the plain law's offset {plain}");
    assert!(rejected <= 0.1, "last-third max |d| {rejected} > 0.1 m");
}

fn show(v: &Result<f64, String>) -> String {
    match v {
        Ok(d) => format!("{d:.3} m"),
        Err(e) => e.clone(),
    }
}

/// The compare table: every law plain and with its integral variants, on both scenarios,
/// mismatch alone and with drag and gusts. Asserts only that the integral + estimator variants
/// of the moving-frame laws do at least as well as the plain ones where both fly.
#[test]
fn compare_table_of_the_integral_variants() {
    let scenarios = [
        ("paper", paper_scenario(), -1.5),
        ("loop", moderate_loop(), -3.0),
    ];
    println!(
        "| law | paper, mismatch | paper, + drag and gusts | loop, mismatch | loop, + drag and gusts |"
    );
    println!("|---|---|---|---|---|");
    type Row = (
        &'static str,
        Box<dyn Fn(&Scenario, f64, bool) -> Result<f64, String>>,
    );
    let rows: Vec<Row> = vec![
        (
            "dynamic",
            Box::new(|s, p, w| measure(plain_dynamic(p), s, w)),
        ),
        (
            "dynamic + integral",
            Box::new(|s, p, w| measure(integral_dynamic(p, None), s, w)),
        ),
        (
            "dynamic + integral + disturbance",
            Box::new(|s, p, w| {
                measure(integral_dynamic(p, Some(EstimatorKind::Disturbance)), s, w)
            }),
        ),
        (
            "dynamic + integral + thrust scale",
            Box::new(|s, p, w| {
                measure(integral_dynamic(p, Some(EstimatorKind::ThrustScale)), s, w)
            }),
        ),
        (
            "dynamic + integral + both",
            Box::new(|s, p, w| measure(integral_dynamic(p, Some(EstimatorKind::Both)), s, w)),
        ),
        (
            "quasi-static",
            Box::new(|s, p, w| measure(plain_quasi_static(p), s, w)),
        ),
        (
            "quasi-static + integral",
            Box::new(|s, p, w| measure(integral_quasi_static(p, None), s, w)),
        ),
        (
            "quasi-static + integral + thrust scale",
            Box::new(|s, p, w| {
                measure(
                    integral_quasi_static(p, Some(EstimatorKind::ThrustScale)),
                    s,
                    w,
                )
            }),
        ),
        (
            "quasi-static + integral + both",
            Box::new(|s, p, w| measure(integral_quasi_static(p, Some(EstimatorKind::Both)), s, w)),
        ),
        ("Lee", Box::new(|s, p, w| measure(plain_lee(p), s, w))),
        (
            "Lee + integral (Goodarzi-Lee-Lee)",
            Box::new(|s, p, w| measure(integral_lee(p), s, w)),
        ),
    ];
    let mut results = Vec::new();
    for (name, f) in &rows {
        let cells: Vec<Result<f64, String>> = scenarios
            .iter()
            .flat_map(|(_, s, p)| [f(s, *p, false), f(s, *p, true)])
            .collect();
        println!(
            "| {name} | {} |",
            cells.iter().map(show).collect::<Vec<_>>().join(" | ")
        );
        results.push(cells);
    }
    // dynamic plain (row 0) against dynamic + integral + thrust scale (row 3).
    for (plain, rejected) in results[0].iter().zip(&results[3]) {
        if let (Ok(plain), Ok(rejected)) = (plain, rejected) {
            assert!(
                rejected <= plain,
                "integral + thrust scale {rejected} worse than plain {plain}"
            );
        }
    }
}

/// A vertical rise of `height` m in `duration` s starting at `start` s, by the septic smooth step
/// s(τ) = 35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷ (rest to rest to the 3rd derivative), exact derivatives to
/// order 6.
struct Rise {
    start: f64,
    duration: f64,
    height: f64,
}

impl aerobat_flat::PositionTrajectory for Rise {
    fn position_jet(&self, t: f64) -> aerobat_flat::PositionJet {
        let tau = ((t - self.start) / self.duration).clamp(0.0, 1.0);
        let inside = t > self.start && t < self.start + self.duration;
        // Coefficients of s(τ) by power, differentiated k times.
        let mut c = [0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0];
        let mut jet = [Vector3::zeros(); 7];
        for (k, slot) in jet.iter_mut().enumerate() {
            if k == 0 || inside {
                let value: f64 = c.iter().rev().fold(0.0, |acc, ci| acc * tau + ci);
                *slot = Vector3::new(0.0, 0.0, self.height * value / self.duration.powi(k as i32));
            }
            // d/dτ
            for i in 0..7 {
                c[i] = c[i + 1] * (i + 1) as f64;
            }
            c[7] = 0.0;
        }
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        (0.0, self.start + self.duration + 8.0)
    }
}

/// The time after the last saturated step until |d| < 0.05 m for good, s.
fn settling_after_saturation(rows: &[TraceRow]) -> (f64, f64) {
    let end = rows
        .iter()
        .filter(|r| r.saturation > 0.0)
        .map(|r| r.t)
        .fold(f64::NAN, f64::max);
    let first = rows
        .iter()
        .find(|r| r.saturation > 0.0)
        .map_or(f64::NAN, |r| r.t);
    let last_out = rows
        .iter()
        .filter(|r| r.position_error_world.norm() >= 0.05)
        .map(|r| r.t)
        .fold(end, f64::max);
    (end - first, last_out - end)
}

/// Anti-windup: a 6 m rise in 2.5 s (peak acceleration 7.2 m/s²) asks for more thrust than the
/// rotors give (each capped at 2.65 N: thrust-to-weight 1.35) for about a second. The integral
/// law with the thrust scale estimate and the rotors' thrust range in its [`AntiWindup`] settles
/// after the saturation ends no slower than 2× the plain law (nominal model, so the plain law
/// settles at all).
#[test]
fn anti_windup_keeps_the_settling_after_saturation_within_twice_the_plain_law() {
    let rotor_max = 2.65;
    let reference = aerobat_flat::FlatReference::new(
        Rise {
            start: 1.0,
            duration: 2.5,
            height: 6.0,
        },
        aerobat_flat::Heading::Fixed {
            direction_world: Vector3::x(),
        },
        aerobat_core::standard_gravity(),
    )
    .expect("the rise plans");
    let scenario = Scenario {
        name: "rise",
        reference: Box::new(reference),
        t0: 0.0,
        duration: 12.0,
        error: InitialError::none(),
    };
    let reference_vehicle = Quadrotor::reference();
    let mixer = aerobat_plant::Mixer::new(
        *reference_vehicle.params().mixer().allocation(),
        aerobat_plant::RotorLimits::new(0.0, rotor_max).expect("limits"),
        *reference_vehicle.params().mixer().policy(),
    )
    .expect("mixer");
    let plant = || Quadrotor::new(reference_vehicle.params().clone().with_mixer(mixer.clone()));
    let range = AntiWindup::default()
        .with_thrust_range(0.0, 4.0 * rotor_max)
        .expect("range");
    let p = -1.5;
    let mut lines = Vec::new();
    let mut run = |name: &str, rows: Vec<TraceRow>, status: Result<(), SimError>| {
        status.unwrap_or_else(|e| panic!("{name}: {e}"));
        let (saturated, settling) = settling_after_saturation(&rows);
        lines.push(format!(
            "{name}: saturated {saturated:.2} s, settles {settling:.2} s after"
        ));
        settling
    };
    let (rows, status) = fly(plant(), plain_dynamic(p), &scenario, 2e-3);
    let plain = run("plain dynamic", rows, status);
    let (rows, status) = fly(
        plant(),
        integral_dynamic(p, Some(EstimatorKind::ThrustScale)).with_anti_windup(range),
        &scenario,
        2e-3,
    );
    let guarded = run("integral + thrust scale, anti-windup", rows, status);
    let (rows, status) = fly(
        plant(),
        integral_dynamic(p, Some(EstimatorKind::ThrustScale)),
        &scenario,
        2e-3,
    );
    let unguarded = run(
        "integral + thrust scale, no thrust range (bounds only)",
        rows,
        status,
    );
    for line in &lines {
        println!("{line}");
    }
    assert!(plain.is_finite() && guarded.is_finite(), "{lines:?}");
    assert!(guarded <= 2.0 * plain, "{guarded} s > 2 × {plain} s");
    assert!(unguarded <= 2.0 * plain, "{unguarded} s > 2 × {plain} s");
}

/// The `aerobat campaign paper` perturbations (vehicle mass and inertia ±10 %, the controller
/// keeps the nominal model; extra d(0) in a 0.2 m ball, extra δ(0) within ±0.03 rad), 200 runs
/// with seed 7, flown by the integral + thrust-scale dynamic law (5 and 3 poles at −1.5): at
/// least 95 % of the runs end within 0.05 m, and the 90th percentile of the final error is at
/// most 0.02 m.
#[test]
fn campaign_on_paper_with_integral_and_thrust_scale() {
    use aerobat_sim::campaign::{Campaign, percentile};
    use aerobat_sim::random::{in_ball, relative, uniform};
    let campaign = Campaign::new(200, 7).with_threads(2);
    let finals = campaign
        .map(
            |_, rng| {
                let mass = relative(rng, 1.0, 0.1);
                let inertia = relative(rng, 1.0, 0.1);
                let position = in_ball(rng, 0.2);
                let delta = uniform(rng, -0.03, 0.03);
                let nominal = model();
                let body = RigidBodyParams::new(nominal.mass() * mass, nominal.inertia() * inertia)
                    .expect("scaled params");
                let plant = Quadrotor::new(QuadrotorParams::new(
                    body,
                    Quadrotor::reference().params().mixer().clone(),
                ));
                let mut s = paper_scenario();
                s.error.position += position;
                s.error.twist += delta;
                let (rows, status) = fly(
                    plant,
                    integral_dynamic(-1.5, Some(EstimatorKind::ThrustScale)),
                    &s,
                    1e-3,
                );
                match status {
                    Ok(()) => rows
                        .last()
                        .map_or(f64::INFINITY, |r| r.position_error_world.norm()),
                    Err(_) => f64::INFINITY,
                }
            },
            None,
        )
        .expect("campaign runs");
    let mut sorted = finals.clone();
    sorted.sort_by(f64::total_cmp);
    let successes = finals.iter().filter(|&&e| e < 0.05).count();
    let p50 = percentile(&sorted, 50.0).expect("runs");
    let p90 = percentile(&sorted, 90.0).expect("runs");
    println!(
        "campaign paper, integral + thrust scale: {successes}/200 within 0.05 m, final error p50 {p50:.2e} m, p90 {p90:.2e} m"
    );
    assert!(successes >= 190, "{successes}/200");
    assert!(p90 <= 0.02, "p90 {p90}");
}

/// Which pole choices are safe with unmodelled dynamics: the loop (2 g, upside down at the top)
/// with the mismatch of these tests, body drag and gusts, and a first-order motor lag of 30 ms
/// or 50 ms, flown by the plain dynamic law and by the integral + thrust-scale law over a grid
/// of position poles (all 5 and the 3 twist poles at p; the plain law 4 and 2) and estimator
/// poles (double at e). Printed for docs/verification.md; asserts that the recommended choice
/// (position −4, estimator −4) flies with both lags.
#[test]
fn pole_choices_under_motor_lag_and_drag() {
    let s = moderate_loop();
    let mut recommended = Vec::new();
    for lag in [0.03, 0.05] {
        let lagged = || {
            aerobat_plant::LaggedQuadrotor::new(
                vehicle(true),
                aerobat_plant::MotorLag::new(lag).expect("lag"),
            )
        };
        let show = |v: Result<f64, String>| match v {
            Ok(d) if d < 10.0 => format!("{d:.3} m"),
            Ok(d) => format!("diverges ({d:.1e} m)"),
            Err(e) => e.split(':').next().unwrap_or("stops").to_string(),
        };
        println!("motor lag {lag} s:");
        println!(
            "| position poles | plain | estimator −2 | estimator −4 | estimator −8 | estimator −16 | estimator −32 |"
        );
        println!("|---|---|---|---|---|---|---|");
        for p in [-2.0, -3.0, -4.0, -6.0, -8.0] {
            let (rows, status) = fly(lagged(), plain_dynamic(p), &s, 2e-3);
            let mut cells = vec![show(last_third(&rows, &status))];
            for e in [-2.0, -4.0, -8.0, -16.0, -32.0] {
                let gains =
                    IntegralDynamicGains::from_poles(&poles(p, 5), &poles(p, 3)).expect("poles");
                let law = IntegralDynamicFeedback::new(model(), gains).with_estimator(
                    Estimator::new(EstimatorKind::ThrustScale, &poles(e, 2)).expect("poles"),
                );
                let (rows, status) = fly(lagged(), law, &s, 2e-3);
                let v = last_third(&rows, &status);
                if p == -4.0 && e == -4.0 {
                    recommended.push(v.clone());
                }
                cells.push(show(v));
            }
            println!("| {p} | {} |", cells.join(" | "));
        }
    }
    for v in recommended {
        let d = v.expect("the recommended choice flies");
        assert!(d < 0.5, "{d}");
    }
}
