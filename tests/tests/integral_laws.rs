//! Checks of the integral laws' parts against independent references: the estimator's
//! innovation against the closed-form solution of its designed 2nd-order dynamics, the
//! anti-windup bounds against the steady state they are defined by, and a sweep of random,
//! near-singular and non-finite inputs (integral and estimator states included) that must give a
//! finite output or a typed error, never NaN.

use aerobat_control::{
    AntiWindup, Estimator, EstimatorKind, IntegralDynamicFeedback, IntegralDynamicGains,
    IntegralGains, IntegralLee, IntegralQuasiStaticFeedback, IntegralQuasiStaticGains,
    IntegralState, LeeGains, Pole,
};
use aerobat_core::{
    ControlError, ControlOutput, Controller, Reference, RigidBodyParams, RigidBodyState, State,
    Tangent, standard_gravity,
};
use aerobat_flat::{Circle, FlatReference, Heading};
use aerobat_so3::{exp, rot_z};
use aerobat_testkit::{decade, random_vector, seeded};
use aerobat_tests::linear_ode_solution;
use nalgebra::{Vector2, Vector3};
use rand::RngExt;

fn model() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]).expect("valid")
}

/// A level vehicle at the hover reference with a held ξ₁ = g and a true thrust scale k = 1/1.2
/// (20 % more mass than the model): the innovation along the thrust axis obeys exactly
/// ë + L₁ė + L₀e = 0 with e(0) = 0, ė(0) = (k − 1)ξ₁, and k̂ → k. Integrated by RK4 against the
/// closed form.
#[test]
fn the_thrust_scale_innovation_follows_its_designed_dynamics() {
    let g = standard_gravity();
    let law = IntegralDynamicFeedback::new(
        model(),
        IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 4], &[Pole::Real(-1.5); 2])
            .expect("poles"),
    )
    .with_estimator(
        Estimator::new(
            EstimatorKind::ThrustScale,
            &[Pole::Real(-3.0), Pole::Real(-5.0)],
        )
        .expect("poles"),
    );
    let r = aerobat_core::ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, g);
    let xi1 = g.norm();
    let k = 1.0 / 1.2;
    let x0 = RigidBodyState::at_rest(Vector3::zeros());
    let (xi, mut s) = law.initial_state(0.0, &x0, &r);
    let xi = Vector2::new(xi.x, 0.0);
    let mut v = 0.0_f64; // true vertical velocity
    let rate = |s: &IntegralState, v: f64| -> (IntegralState, f64) {
        let mut x = x0;
        x.velocity_world = Vector3::new(0.0, 0.0, v);
        let out = law.evaluate(0.0, &x, &(xi, *s), &r).expect("regular");
        (out.state_derivative.1, g.z + k * xi1)
    };
    let h = 1e-3;
    let mut worst = 0.0_f64;
    for step in 1..=4000 {
        let (k1, a1) = rate(&s, v);
        let (k2, a2) = rate(&s.retract(&k1, h / 2.0), v + a1 * h / 2.0);
        let (k3, a3) = rate(&s.retract(&k2, h / 2.0), v + a2 * h / 2.0);
        let (k4, a4) = rate(&s.retract(&k3, h), v + a3 * h);
        let mut sum = k1;
        sum.add_scaled(2.0, &k2);
        sum.add_scaled(2.0, &k3);
        sum.add_scaled(1.0, &k4);
        s = s.retract(&sum, h / 6.0);
        v += (a1 + 2.0 * a2 + 2.0 * a3 + a4) * h / 6.0;
        let t = f64::from(step) * h;
        let [l0, l1] = *law.estimator().expect("on").gains().coefficients();
        let e = linear_ode_solution::<2>(&[l0, l1], &[0.0, (k - 1.0) * xi1], t)[0];
        worst = worst.max((v - s.velocity_estimate_world.z - e).abs());
    }
    println!(
        "innovation vs its designed ODE: max deviation {worst:.2e} m/s; k̂(4 s) = {:.6} (k = {k:.6})",
        s.thrust_scale
    );
    assert!(worst < 1e-9, "{worst}");
    assert!((s.thrust_scale - k).abs() < 1e-3 * k);
}

/// The position integral's bound a·c_ÿ/c₀ is the value of ∫d that cancels a constant
/// acceleration bias a at steady state of d⁽⁴⁾ + c₄d⁽³⁾ + c₃(d̈ − a) + c₂ḋ + c₁d + c₀q = 0; the law
/// uses the clamped integral (a state beyond the bound commands what the bound does) and stops
/// integrating outward at the bound.
#[test]
fn the_integral_bound_is_the_steady_state_of_the_cancelled_bias() {
    let g = IntegralGains::<4, 5>::from_poles(&[Pole::Real(-2.0); 5]).expect("poles");
    let c = g.coefficients();
    let a = 3.0;
    // Steady state: all derivatives zero, d = 0: −c₃a + c₀q = 0.
    let q = c[3] * a / c[0];
    assert!((g.integral_bound(a) - q).abs() < 1e-12 * q);
    let along = IntegralGains::<2, 3>::from_poles(&[Pole::Real(-2.0); 3]).expect("poles");
    assert!((along.integral_bound(a) - a / along.coefficients()[0]).abs() < 1e-12);

    let law = IntegralDynamicFeedback::new(
        model(),
        IntegralDynamicGains::from_poles(&[Pole::Real(-2.0); 5], &[Pole::Real(-2.0); 3])
            .expect("poles"),
    );
    let (bound, twist_bound) = law.integral_bounds();
    assert!((bound.x - g.integral_bound(AntiWindup::default().acceleration())).abs() < 1e-12);
    let r = aerobat_core::ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
    let x = RigidBodyState::at_rest(Vector3::new(0.1, 0.0, 0.0));
    let (xi, mut s) = law.initial_state(0.0, &x, &r);
    let mut at = |q: f64, qd: f64| -> ControlOutput<_> {
        s.position_integral = Vector3::new(q, 0.0, 0.0);
        s.twist_integral = qd;
        law.evaluate(0.0, &x, &(xi, s), &r).expect("regular")
    };
    let on = at(bound.x, twist_bound);
    let beyond = at(10.0 * bound.x, 10.0 * twist_bound);
    assert_eq!(
        on.wrench, beyond.wrench,
        "the law uses the clamped integral"
    );
    assert_eq!(
        beyond.state_derivative.1.position_integral.x, 0.0,
        "d = 0.1 > 0 points outward"
    );
    let inside = at(0.5 * bound.x, 0.0);
    assert_eq!(inside.state_derivative.1.position_integral.x, 0.1);
    let below = at(-10.0 * bound.x, 0.0);
    assert_eq!(
        below.state_derivative.1.position_integral.x, 0.1,
        "inward integration continues"
    );
}

#[derive(Debug, Default)]
struct Tally {
    ok: usize,
    singular: usize,
    non_finite: usize,
}

fn tally<Z: State>(
    result: Result<ControlOutput<Z>, ControlError>,
    input_non_finite: bool,
    counts: &mut Tally,
) {
    match result {
        Ok(out) => {
            assert!(!input_non_finite, "a non-finite input gave an output");
            assert!(out.wrench.is_finite(), "non-finite wrench {out:?}");
            assert!(
                out.state_derivative.is_finite(),
                "non-finite state rate {out:?}"
            );
            counts.ok += 1;
        }
        Err(ControlError::Singular { margin, .. }) => {
            assert!(!margin.is_nan());
            counts.singular += 1;
        }
        Err(ControlError::NonFinite { .. }) => counts.non_finite += 1,
        Err(e) => panic!("unexpected {e}"),
    }
}

/// 3·10⁴ random problems into the three integral laws: random and near-antipodal attitudes,
/// large errors, zero thrust, huge or non-finite integral and estimator states (k̂ at 0, negative
/// or 1e300), NaN/∞ in the state; every result is a finite output or a typed error.
#[test]
fn no_nan_ever_leaves_an_integral_law() {
    let reference = FlatReference::new(
        Circle::default_vertical_loop(),
        Heading::Velocity,
        standard_gravity(),
    )
    .expect("loop");
    let estimator = Estimator::with_default_poles(EstimatorKind::Both);
    let dynamic = IntegralDynamicFeedback::new(
        model(),
        IntegralDynamicGains::from_poles(&[Pole::Real(-2.0); 5], &[Pole::Real(-2.0); 3])
            .expect("poles"),
    )
    .with_estimator(estimator);
    let quasi_static = IntegralQuasiStaticFeedback::new(
        model(),
        IntegralQuasiStaticGains::from_poles(
            &[Pole::Real(-2.0); 3],
            &[Pole::Real(-2.0); 5],
            &[Pole::Real(-2.0); 3],
        )
        .expect("poles"),
    )
    .with_estimator(estimator);
    let lee = IntegralLee::new(
        model(),
        IntegralGains::from_poles(&[Pole::Real(-2.0); 3]).expect("poles"),
        *LeeGains::default().attitude(),
    );
    let mut rng = seeded(2026);
    let (mut d, mut q, mut l) = (Tally::default(), Tally::default(), Tally::default());
    let problems = 10_000;
    for i in 0..problems {
        let kind = i % 6;
        let r = reference
            .sample(rng.random_range(0.0..4.0))
            .expect("sample");
        let tilt = if kind == 1 {
            core::f64::consts::PI - decade(&mut rng, -9.0, 0.0)
        } else {
            rng.random_range(0.0..core::f64::consts::PI)
        };
        let mut x = RigidBodyState::new(
            r.position_derivatives[0] + random_vector(&mut rng, 2.0),
            r.position_derivatives[1] + random_vector(&mut rng, 2.0),
            r.world_from_reference
                * exp(&(Vector3::x() * tilt))
                * rot_z(rng.random_range(-3.2..3.2)),
            random_vector(&mut rng, 3.0),
        );
        let mut xi = Vector2::new(
            r.specific_thrust[0] + rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
        );
        let mut s = IntegralState::consistent(&x);
        s.position_integral = random_vector(&mut rng, 5.0);
        s.twist_integral = rng.random_range(-2.0..2.0);
        s.thrust_scale = rng.random_range(0.3..3.0);
        s.disturbance_world = random_vector(&mut rng, 8.0);
        let mut lee_q = random_vector(&mut rng, 5.0);
        let mut non_finite = false;
        match kind {
            2 => {
                s.position_integral *= 1e300;
                s.thrust_scale = [0.0, -1.0, 1e-300, 1e300][rng.random_range(0..4)];
                s.disturbance_world *= 1e300;
                lee_q *= 1e300;
            }
            3 => xi.x = [0.0, 1e-300, 1e-3][rng.random_range(0..3)],
            4 => {
                let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..3)];
                match rng.random_range(0..6) {
                    0 => s.position_integral[rng.random_range(0..3)] = bad,
                    1 => s.twist_integral = bad,
                    2 => s.thrust_scale = bad,
                    3 => s.disturbance_world[rng.random_range(0..3)] = bad,
                    4 => s.velocity_estimate_world[rng.random_range(0..3)] = bad,
                    _ => x.velocity_world[rng.random_range(0..3)] = bad,
                }
                lee_q[rng.random_range(0..3)] = bad;
                non_finite = true;
            }
            5 => {
                x.position_world += random_vector(&mut rng, 1e6);
                x.omega_body = random_vector(&mut rng, 1e4);
            }
            _ => {}
        }
        tally(dynamic.evaluate(0.0, &x, &(xi, s), &r), non_finite, &mut d);
        tally(quasi_static.evaluate(0.0, &x, &s, &r), non_finite, &mut q);
        tally(lee.evaluate(0.0, &x, &lee_q, &r), non_finite, &mut l);
    }
    println!("integral no-NaN sweep: dynamic {d:?}, quasi-static {q:?}, Lee {l:?}");
    for c in [&d, &q, &l] {
        assert_eq!(c.ok + c.singular + c.non_finite, problems);
        assert!(c.ok > problems / 4 && c.non_finite >= problems / 6, "{c:?}");
    }
    assert!(d.singular > 100 && q.singular > 100, "{d:?} {q:?}");
}

/// The simulator carries the integral law's states into every trace row and the run report, and
/// the CSV writer appends them after the existing columns: hovering with the model 20 % light,
/// k̂ ends at the true 1/1.2 and the trace's last thrust_scale field is the report's.
#[test]
fn traces_and_reports_carry_the_integral_states() {
    use aerobat_plant::{Quadrotor, QuadrotorParams};
    use aerobat_sim::{CsvTraceWriter, SimConfig, Simulation, trace::INTEGRAL_COLUMNS};
    let nominal = model();
    let heavy = RigidBodyParams::new(nominal.mass() * 1.2, *nominal.inertia()).expect("valid");
    let plant = Quadrotor::new(QuadrotorParams::new(
        heavy,
        Quadrotor::reference().params().mixer().clone(),
    ));
    let reference = FlatReference::new(
        aerobat_flat::Hover::new(Vector3::new(0.0, 0.0, 1.0)),
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("hover");
    let law = IntegralDynamicFeedback::new(
        model(),
        IntegralDynamicGains::from_poles(&[Pole::Real(-2.0); 5], &[Pole::Real(-2.0); 3])
            .expect("poles"),
    )
    .with_estimator(Estimator::with_default_poles(EstimatorKind::ThrustScale));
    let x0 = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
    let sim =
        Simulation::new(plant, law, &reference, x0, SimConfig::new(2e-3, 8.0)).expect("valid");
    let mut csv = CsvTraceWriter::with_integral_columns(Vec::new()).expect("writer");
    let report = sim.run(&mut csv);
    report.result.as_ref().expect("flies");
    let last = report.final_integral.expect("an integral law reports");
    assert!((last.thrust_scale - 1.0 / 1.2).abs() < 1e-4, "{last:?}");
    let text = String::from_utf8(csv.into_inner().expect("flush")).expect("utf-8");
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    assert_eq!(&header[header.len() - 8..], &INTEGRAL_COLUMNS);
    let column = header
        .iter()
        .position(|&c| c == "thrust_scale")
        .expect("column");
    let final_field: f64 = text
        .lines()
        .last()
        .expect("rows")
        .split(',')
        .nth(column)
        .expect("field")
        .parse()
        .expect("number");
    assert_eq!(final_field, last.thrust_scale);
    let (rows, _) = sim.run_collect();
    assert!(rows.iter().all(|r| r.integral.is_some()));
}
