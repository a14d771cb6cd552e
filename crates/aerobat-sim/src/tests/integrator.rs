//! Integrator tests: convergence orders on a linear ODE with a closed form and on a fast
//! torque-free asymmetric rigid body (the case that discriminates the RKMK commutator signs),
//! conservation of angular momentum and energy, and error propagation from a stage.

use aerobat_core::{Plant, RigidBodyState, Wrench};
use approx::assert_relative_eq;
use nalgebra::{Vector2, Vector3};

use super::slopes;
use super::systems::{TestPlant, distance};
use crate::integrator::{Closure, rkmk4_with_first_stage};
use crate::{Integrator, rk4_step};

/// Integrates the torque-free body over `duration` in steps `h` with the given commutator sign.
fn tumble(
    plant: &TestPlant,
    x0: &RigidBodyState,
    duration: f64,
    h: f64,
    sign: f64,
) -> RigidBodyState {
    let n = (duration / h).round() as usize;
    let f = |t: f64, x: &RigidBodyState| Ok::<_, ()>(plant.derivative(t, x, &Wrench::default()));
    let mut x = *x0;
    for k in 0..n {
        let t = k as f64 * h;
        let k1 = f(t, &x).expect("infallible");
        x = rkmk4_with_first_stage(&x, t, h, k1, &mut Closure(f), sign).expect("infallible");
    }
    x
}

fn tumbling_case() -> (TestPlant, RigidBodyState) {
    let plant = TestPlant::torque_free([1.0, 2.0, 2.5]);
    let x0 = RigidBodyState {
        omega_body: Vector3::new(0.3, 6.0, 0.4),
        velocity_world: Vector3::new(1.0, 0.0, 0.0),
        ..RigidBodyState::at_rest(Vector3::zeros())
    };
    (plant, x0)
}

fn tumble_errors(sign: f64) -> Vec<f64> {
    let (plant, x0) = tumbling_case();
    let (duration, h0) = (2.0, 0.02);
    let steps = [h0, h0 / 2.0, h0 / 4.0, h0 / 8.0];
    let reference = tumble(&plant, &x0, duration, steps[3] / 16.0, 1.0);
    steps
        .iter()
        .map(|&h| distance(&tumble(&plant, &x0, duration, h, sign), &reference))
        .collect()
}

#[test]
fn rkmk4_is_fourth_order_on_a_fast_asymmetric_tumbling_body() {
    let errors = tumble_errors(1.0);
    let s = slopes(&errors);
    println!("torque-free RKMK4 errors {errors:?} slopes {s:?}");
    assert_eq!(s.len(), 3);
    for slope in s {
        assert!((slope - 4.0).abs() < 0.3, "slope {slope}");
    }
}

#[test]
fn textbook_commutator_signs_lose_fourth_order_on_the_right_trivialized_group() {
    // With the left-trivialized signs (or without commutators) the method is only second
    // order here (measured slopes 2.00): this is what makes the order test above discriminating.
    for sign in [-1.0, 0.0] {
        let errors = tumble_errors(sign);
        let s = slopes(&errors);
        println!("commutator sign {sign}: errors {errors:?} slopes {s:?}");
        assert!(
            s.iter().all(|&slope| (slope - 2.0).abs() < 0.3),
            "sign {sign}: slopes {s:?}"
        );
        assert!(errors[3] > 1e4 * tumble_errors(1.0)[3]);
    }
}

#[test]
fn torque_free_body_conserves_world_angular_momentum_and_energy() {
    let (plant, x0) = tumbling_case();
    let theta = plant.params.inertia();
    let momentum = |x: &RigidBodyState| x.world_from_body * (theta * x.omega_body);
    let energy = |x: &RigidBodyState| 0.5 * x.omega_body.dot(&(theta * x.omega_body));
    let x1 = tumble(&plant, &x0, 2.0, 1e-3, 1.0);
    assert_relative_eq!(momentum(&x1), momentum(&x0), epsilon = 1e-9);
    assert_relative_eq!(energy(&x1), energy(&x0), max_relative = 1e-10);
    // It did tumble: the body rate changed substantially.
    assert!((x1.omega_body - x0.omega_body).norm() > 1.0);
    // Translation is exact (constant velocity).
    assert_relative_eq!(
        x1.position_world,
        Vector3::new(2.0, 0.0, 0.0),
        epsilon = 1e-11
    );
}

/// Harmonic oscillator ẍ = −x from (1, 0): x(t) = cos t.
fn oscillator_error(integrator: Integrator, h: f64) -> f64 {
    let f = |_t: f64, x: &Vector2<f64>| Ok::<_, ()>(Vector2::new(x[1], -x[0]));
    let n = (2.0 / h).round() as usize;
    let mut x = Vector2::new(1.0, 0.0);
    for k in 0..n {
        x = integrator.step(&x, k as f64 * h, h, f).expect("infallible");
    }
    (x - Vector2::new(2.0_f64.cos(), -(2.0_f64.sin()))).norm()
}

#[test]
fn linear_ode_orders_against_the_closed_form() {
    let rk4: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
        .iter()
        .map(|&h| oscillator_error(Integrator::Rk4, h))
        .collect();
    let euler: Vec<f64> = [0.01, 0.005, 0.0025, 0.00125]
        .iter()
        .map(|&h| oscillator_error(Integrator::Euler, h))
        .collect();
    for s in slopes(&rk4) {
        assert!((s - 4.0).abs() < 0.3, "rk4 slope {s}");
    }
    for s in slopes(&euler) {
        assert!((s - 1.0).abs() < 0.1, "euler slope {s}");
    }
}

#[test]
fn a_stage_error_aborts_the_step_and_is_returned() {
    let mut calls = Vec::new();
    let result = rk4_step(&Vector2::new(1.0, 0.0), 0.0, 0.1, |t, x: &Vector2<f64>| {
        calls.push(t);
        if t > 0.04 { Err(t) } else { Ok(*x) }
    });
    assert_eq!(result, Err(0.05));
    assert_eq!(calls, [0.0, 0.05]);
}

/// The commutator sign on a rotation with a closed form: Ṙ = R hat ω(t) with
/// R(t) = exp(t â) exp(t² b̂) exactly, ω = exp(−t² b̂)a + 2tb. Halving h divides the error at
/// t = 1 by ≈ 16 with the sign the simulator uses, by ≈ 4 with the textbook sign.
#[test]
fn commutator_sign_gives_fourth_order_on_a_closed_form_rotation() {
    use aerobat_core::RigidBodyTangent;
    use aerobat_so3::exp;
    let a = Vector3::new(0.7, -0.4, 1.1);
    let b = Vector3::new(-0.3, 0.8, 0.5);
    let exact = exp(&a) * exp(&b);
    let omega = |t: f64| exp(&(b * (t * t))).inverse() * a + b * (2.0 * t);
    let error = |h: f64, sign: f64| {
        let f = |t: f64, _x: &RigidBodyState| {
            Ok::<_, ()>(RigidBodyTangent {
                velocity_world: Vector3::zeros(),
                acceleration_world: Vector3::zeros(),
                omega_body: omega(t),
                angular_acceleration_body: Vector3::zeros(),
            })
        };
        let mut x = RigidBodyState::at_rest(Vector3::zeros());
        let steps = (1.0 / h).round() as usize;
        for n in 0..steps {
            let t = n as f64 * h;
            let k1 = f(t, &x).expect("infallible");
            x = rkmk4_with_first_stage(&x, t, h, k1, &mut Closure(f), sign).expect("infallible");
        }
        (x.world_from_body.matrix() - exact.matrix()).norm()
    };
    let good = error(0.02, 1.0) / error(0.01, 1.0);
    let bad = error(0.02, -1.0) / error(0.01, -1.0);
    println!(
        "closed-form rotation: error ratio {good:.2} with the sign used, {bad:.2} with the textbook sign"
    );
    assert!(
        (14.0..=18.0).contains(&good),
        "ratio with the sign used: {good}"
    );
    assert!(
        (3.0..=5.0).contains(&bad),
        "ratio with the textbook sign: {bad}"
    );
    // The public step is the same method.
    let f = |t: f64, _x: &RigidBodyState| {
        Ok::<_, ()>(RigidBodyTangent {
            velocity_world: Vector3::zeros(),
            acceleration_world: Vector3::zeros(),
            omega_body: omega(t),
            angular_acceleration_body: Vector3::zeros(),
        })
    };
    let x0 = RigidBodyState::at_rest(Vector3::zeros());
    let k1 = f(0.0, &x0).expect("infallible");
    assert_eq!(
        rk4_step(&x0, 0.0, 0.02, f).expect("infallible"),
        rkmk4_with_first_stage(&x0, 0.0, 0.02, k1, &mut Closure(f), 1.0).expect("infallible")
    );
}
