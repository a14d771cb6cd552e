//! The paper's central claim as a number, for every moving-frame law variant shipped: in the
//! nominal case (the ideal plant Σ, continuous-time feedback evaluated at every RK4 stage of
//! the real simulator) the simulated error IS the designed linear error dynamics. The simulated
//! d (dynamic: world coordinates, 4th order), d̄ (quasi-static: 2nd order along ē_z, 4th order
//! across) and δ (2nd order) are compared with the closed-form solutions of their ODEs from the
//! initial derivatives the initial state implies, on
//! - flat references: the paper's cycloid, a vertical loop flown upside down at the top (from
//!   a moderate and from the paper's large error), a minimum-snap course, with the reference
//!   vehicle;
//! - closed-form synthetic references with every derivative: a wavy, yawing, nodding reference
//!   whose attitude is not the flat one (an inconsistent moving frame), a fast one, and a
//!   tilted circle with the flat attitude, with a non-diagonal inertia and mixed real and
//!   complex poles.
//!
//! Every case goes through the one check of `aerobat_tests::check_exactness`: ≤ 1e-7 at
//! dt = 1e-3 and ≈ 16× smaller at dt/2 wherever it is above rounding.
//!
//! The integral variants are held to the same standard: with 5 position poles (3 along ē_z for
//! the quasi-static law) and 3 twist poles the error is the designed 5th- / 3rd-order ODE with
//! the integral starting at 0, and switching the estimator on (consistent start) changes
//! nothing beyond rounding. The check can fail: a 2 % mass mismatch leaves errors far above it.

use aerobat_control::{
    DynamicFeedback, DynamicGains, Estimator, EstimatorKind, EulerCascade, EulerFeedforward,
    InertialQuasiStatic, InitialThrust, IntegralDynamicFeedback, IntegralDynamicGains,
    IntegralQuasiStaticFeedback, IntegralQuasiStaticGains, Pole, QuasiStaticFeedback,
    QuasiStaticGains, ScalarGains,
};
use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState};
use aerobat_testkit::SyntheticReference;
use aerobat_tests::{
    InitialError, ROUNDING_FLOOR, Scenario, check_exactness, designed_dynamic_error,
    designed_error, designed_quasi_static_error, designed_quasi_static_integral_error,
    designed_twist, dynamic_initial_jet, fly, ideal_plant, linear_ode_solution, loop_scenario,
    min_snap_scenario, paper_dynamic_gains, paper_quasi_static_gains, paper_scenario,
    reference_params,
};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};

/// A non-diagonal inertia, so that Θ and ω × Θω are exercised.
fn skewed() -> RigidBodyParams {
    RigidBodyParams::new(
        0.8,
        Matrix3::new(
            0.0050, 0.0003, -0.0001, 0.0003, 0.0060, 0.0002, -0.0001, 0.0002, 0.0090,
        ),
    )
    .expect("a valid inertia")
}

/// Which error the law prescribes: world coordinates (dynamic) or reference coordinates
/// (quasi-static).
#[derive(Clone, Copy)]
enum Frame {
    World,
    Reference,
}

/// Flies `law` on Σ with mass properties `plant_params` (in the scenario's gravity) through
/// `scenario` at step `dt` and returns the maximum deviations [position, twist] of the recorded
/// true errors (computed by the simulator from the state and the reference, not by the law) from
/// `designed(x0, z0, r0, t)` = (designed d or d̄, designed δ) at t − t0.
fn max_deviation<C: Controller>(
    scenario: &Scenario,
    plant_params: RigidBodyParams,
    law: C,
    dt: f64,
    frame: Frame,
    designed: impl Fn(&RigidBodyState, &C::State, &ReferenceSample, f64) -> (Vector3<f64>, f64),
) -> [f64; 2] {
    let r0 = scenario.start();
    let x0 = scenario.initial_state(&r0);
    let z0 = law.initial_state(scenario.t0, &x0, &r0);
    let plant = ideal_plant(plant_params, r0.gravity_world);
    let (rows, status) = fly(plant, law, scenario, dt);
    if let Err(e) = status {
        panic!("{}: run failed: {e}", scenario.name);
    }
    let mut worst = [0.0f64; 2];
    for row in &rows {
        let (d, delta) = designed(&x0, &z0, &r0, row.t - scenario.t0);
        let error = match frame {
            Frame::World => row.position_error_world,
            Frame::Reference => row.position_error_reference,
        };
        worst[0] = worst[0].max((error - d).norm());
        worst[1] = worst[1].max((row.twist_angle - delta).abs());
    }
    worst
}

fn dynamic_deviation(
    scenario: &Scenario,
    plant_params: RigidBodyParams,
    law: DynamicFeedback,
    dt: f64,
) -> [f64; 2] {
    let gains = *law.gains();
    max_deviation(
        scenario,
        plant_params,
        law,
        dt,
        Frame::World,
        |x0, xi0, r0, t| {
            (
                designed_dynamic_error(&gains, x0, xi0, r0, t),
                designed_twist(gains.twist().coefficients(), x0, r0, t),
            )
        },
    )
}

fn quasi_static_deviation(
    scenario: &Scenario,
    plant_params: RigidBodyParams,
    law: QuasiStaticFeedback,
    dt: f64,
) -> [f64; 2] {
    let gains = *law.gains();
    max_deviation(
        scenario,
        plant_params,
        law,
        dt,
        Frame::Reference,
        |x0, (), r0, t| {
            (
                designed_quasi_static_error(&gains, x0, r0, t),
                designed_twist(gains.twist().coefficients(), x0, r0, t),
            )
        },
    )
}

const QUANTITIES: [&str; 2] = ["position", "twist"];

/// All poles at −1.5 rad/s.
fn dynamic_law() -> DynamicFeedback {
    DynamicFeedback::new(reference_params(), paper_dynamic_gains())
}

/// All poles at −1.5 rad/s.
fn quasi_static_law() -> QuasiStaticFeedback {
    QuasiStaticFeedback::new(reference_params(), paper_quasi_static_gains())
}

fn check_dynamic(label: &str, scenario: &Scenario) {
    check_exactness(label, QUANTITIES, ROUNDING_FLOOR, |dt| {
        dynamic_deviation(scenario, reference_params(), dynamic_law(), dt)
    });
}

fn check_quasi_static(label: &str, scenario: &Scenario, rounding_floor: f64) {
    check_exactness(label, QUANTITIES, rounding_floor, |dt| {
        quasi_static_deviation(scenario, reference_params(), quasi_static_law(), dt)
    });
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_the_paper_scenario() {
    check_dynamic("dynamic/paper", &paper_scenario());
}

#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_the_paper_scenario() {
    check_quasi_static("quasi-static/paper", &paper_scenario(), ROUNDING_FLOOR);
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
    check_dynamic("dynamic/loop", &moderate_loop());
}

#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_the_loop() {
    check_quasi_static("quasi-static/loop", &moderate_loop(), ROUNDING_FLOOR);
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_the_loop_from_the_papers_large_error() {
    check_dynamic("dynamic/loop-large", &large_error_loop());
}

/// From the paper's large error the quasi-static law's prescribed response is violent on the
/// loop (≈ 41 N of thrust, the body ≈ 83° off the reference thrust axis at worst), and RK4
/// truncation is correspondingly larger — but still truncation (×16 per halving).
#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_the_loop_from_the_papers_large_error() {
    check_quasi_static(
        "quasi-static/loop-large",
        &large_error_loop(),
        ROUNDING_FLOOR,
    );
}

#[test]
fn dynamic_feedback_error_is_the_designed_ode_on_a_min_snap_course() {
    check_dynamic("dynamic/min-snap", &min_snap_scenario());
}

#[test]
fn quasi_static_feedback_error_is_the_designed_ode_on_a_min_snap_course() {
    // Rounding on this course (a planned polynomial through 3-D waypoints, the vehicle metres
    // from the origin) is an order of magnitude above the unit floor at both steps
    // (docs/verification.md).
    check_quasi_static("quasi-static/min-snap", &min_snap_scenario(), 2e-11);
}

// ---------------------------------------------------------------------------------------------
// Closed-form synthetic references (6 s, non-diagonal inertia).

fn synthetic(name: &'static str, reference: SyntheticReference, error: InitialError) -> Scenario {
    Scenario {
        name,
        reference: Box::new(reference),
        t0: 0.0,
        duration: 6.0,
        error,
    }
}

/// Different poles on every axis, real and complex.
fn mixed_dynamic_gains() -> DynamicGains {
    DynamicGains::from_axis_poles(
        [
            &[
                Pole::Real(-1.0),
                Pole::Real(-1.5),
                Pole::Real(-2.0),
                Pole::Real(-2.5),
            ],
            &[
                Pole::ConjugatePair { re: -1.2, im: 0.8 },
                Pole::ConjugatePair { re: -2.0, im: 0.5 },
            ],
            &[Pole::Real(-1.5); 4],
        ],
        &[Pole::ConjugatePair { re: -1.5, im: 1.0 }],
    )
    .expect("stable poles")
}

/// Different poles on every axis, real and complex.
fn mixed_quasi_static_gains() -> QuasiStaticGains {
    QuasiStaticGains::from_axis_poles(
        &[Pole::Real(-2.0), Pole::Real(-1.2)],
        [
            &[
                Pole::Real(-1.0),
                Pole::Real(-1.5),
                Pole::Real(-2.0),
                Pole::Real(-2.5),
            ],
            &[
                Pole::ConjugatePair { re: -1.2, im: 0.8 },
                Pole::ConjugatePair { re: -2.0, im: 0.5 },
            ],
        ],
        &[Pole::ConjugatePair { re: -1.5, im: 1.0 }],
    )
    .expect("stable poles")
}

/// Fast poles for the fast reference.
const FAST: [Pole; 3] = [
    Pole::Real(-2.0),
    Pole::Real(-3.0),
    Pole::ConjugatePair { re: -2.5, im: 1.5 },
];

#[test]
fn dynamic_feedback_reproduces_the_linear_error_dynamics_on_a_wavy_inconsistent_reference() {
    let reference = SyntheticReference::wavy();
    let r0 = reference.at(0.0);
    // An explicit ξ(0) off the nominal one, so that d̈(0), d⁽³⁾(0) are far from zero.
    let xi0 = Vector2::new(r0.specific_thrust[0] + 1.5, r0.specific_thrust[1] - 0.7);
    let law = DynamicFeedback::new(skewed(), mixed_dynamic_gains())
        .with_initial_thrust(InitialThrust::Explicit(xi0));
    let scenario = synthetic("wavy", reference, InitialError::moderate());
    check_exactness("dynamic/wavy", QUANTITIES, ROUNDING_FLOOR, |dt| {
        dynamic_deviation(&scenario, skewed(), law, dt)
    });
}

#[test]
fn dynamic_feedback_reproduces_the_linear_error_dynamics_on_a_fast_reference() {
    let law = DynamicFeedback::new(
        skewed(),
        DynamicGains::from_poles(&FAST, &[Pole::Real(-3.0), Pole::Real(-4.0)]).expect("stable"),
    );
    let scenario = synthetic("fast", SyntheticReference::fast(), InitialError::large());
    check_exactness("dynamic/fast", QUANTITIES, ROUNDING_FLOOR, |dt| {
        dynamic_deviation(&scenario, skewed(), law, dt)
    });
}

#[test]
fn quasi_static_feedback_reproduces_the_linear_error_dynamics_on_a_fast_reference() {
    let law = QuasiStaticFeedback::new(
        skewed(),
        QuasiStaticGains::from_poles(
            &[Pole::Real(-3.0), Pole::Real(-2.0)],
            &FAST,
            &[Pole::Real(-3.0), Pole::Real(-4.0)],
        )
        .expect("stable"),
    );
    let scenario = synthetic("fast", SyntheticReference::fast(), InitialError::large());
    check_exactness("quasi-static/fast", QUANTITIES, ROUNDING_FLOOR, |dt| {
        quasi_static_deviation(&scenario, skewed(), law, dt)
    });
}

#[test]
fn dynamic_feedback_reproduces_the_linear_error_dynamics_on_a_tilted_circle() {
    let law = DynamicFeedback::new(skewed(), DynamicGains::default());
    let circle = SyntheticReference::consistent_circle(1.5, 0.8);
    let scenario = synthetic("circle", circle, InitialError::paper());
    check_exactness("dynamic/circle", QUANTITIES, ROUNDING_FLOOR, |dt| {
        dynamic_deviation(&scenario, skewed(), law, dt)
    });
}

#[test]
fn quasi_static_feedback_reproduces_the_linear_error_dynamics_on_a_wavy_inconsistent_reference() {
    let law = QuasiStaticFeedback::new(skewed(), mixed_quasi_static_gains());
    let scenario = synthetic("wavy", SyntheticReference::wavy(), InitialError::moderate());
    check_exactness("quasi-static/wavy", QUANTITIES, ROUNDING_FLOOR, |dt| {
        quasi_static_deviation(&scenario, skewed(), law, dt)
    });
}

#[test]
fn quasi_static_feedback_reproduces_the_linear_error_dynamics_on_a_tilted_circle() {
    let law = QuasiStaticFeedback::new(skewed(), QuasiStaticGains::default());
    let circle = SyntheticReference::consistent_circle(1.5, 0.8);
    let scenario = synthetic("circle", circle, InitialError::paper());
    check_exactness("quasi-static/circle", QUANTITIES, ROUNDING_FLOOR, |dt| {
        quasi_static_deviation(&scenario, skewed(), law, dt)
    });
}

/// The check can fail: a plant whose mass is 2 % off the controller's model (the only change)
/// leaves errors far above 1e-3 m for both laws.
#[test]
fn a_model_mismatch_breaks_exactness() {
    let heavier = RigidBodyParams::new(0.8 * 1.02, *skewed().inertia()).expect("valid");
    let scenario = synthetic("wavy", SyntheticReference::wavy(), InitialError::moderate());
    let dynamic = DynamicFeedback::new(skewed(), DynamicGains::default());
    let quasi_static = QuasiStaticFeedback::new(skewed(), QuasiStaticGains::default());
    let [a, _] = dynamic_deviation(&scenario, heavier, dynamic, 1e-3);
    let [b, _] = quasi_static_deviation(&scenario, heavier, quasi_static, 1e-3);
    println!("2 % mass mismatch: dynamic {a:.3e} m, quasi-static {b:.3e} m");
    assert!(a > 1e-3 && b > 1e-3);
}

/// The oracle itself: the companion-matrix exponential against the closed forms
/// (1 + 1.5t)e^{−1.5t} of (s + 1.5)² and (1 + pt + p²t²/2 + p³t³/6)e^{−pt} of (s + p)⁴, and
/// 6000 steps of 1e-3 s (each from the previous jet) against one step of 6 s.
#[test]
fn linear_reference_solution_matches_closed_forms() {
    let g2 = ScalarGains::<2>::default();
    let g4 = ScalarGains::<4>::repeated(-1.5).expect("stable");
    for t in [0.0, 0.3, 1.0, 4.0, 6.0] {
        let y2 = linear_ode_solution(g2.coefficients(), &[1.0, 0.0], t)[0];
        assert!((y2 - (1.0 + 1.5 * t) * (-1.5 * t).exp()).abs() < 1e-14);
        let p = 1.5;
        let y4 = linear_ode_solution(g4.coefficients(), &[1.0, 0.0, 0.0, 0.0], t)[0];
        let closed = (1.0 + p * t + (p * t).powi(2) / 2.0 + (p * t).powi(3) / 6.0) * (-p * t).exp();
        assert!((y4 - closed).abs() < 1e-13, "{y4} vs {closed}");
    }
    let y0 = [0.3, -1.0, 2.0, 0.5];
    let mut y = y0;
    for _ in 0..6000 {
        y = linear_ode_solution(g4.coefficients(), &y, 1e-3);
    }
    assert!((y[0] - linear_ode_solution(g4.coefficients(), &y0, 6.0)[0]).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Integral action and the estimator.

fn integral_dynamic_deviation(
    scenario: &Scenario,
    dt: f64,
    estimator: Option<EstimatorKind>,
) -> [f64; 2] {
    let gains = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 3])
        .expect("stable poles");
    let mut law = IntegralDynamicFeedback::new(reference_params(), gains);
    if let Some(kind) = estimator {
        law = law.with_estimator(Estimator::with_default_poles(kind));
    }
    max_deviation(
        scenario,
        reference_params(),
        law,
        dt,
        Frame::World,
        |x0, (xi0, _), r0, t| {
            let jet = dynamic_initial_jet(x0, xi0, r0);
            (
                Vector3::from_fn(|i, _| {
                    designed_error(gains.position()[i].coefficients(), &jet[i], t)
                }),
                designed_twist(gains.twist().coefficients(), x0, r0, t),
            )
        },
    )
}

fn integral_quasi_static_deviation(
    scenario: &Scenario,
    dt: f64,
    estimator: Option<EstimatorKind>,
) -> [f64; 2] {
    let gains = IntegralQuasiStaticGains::from_poles(
        &[Pole::Real(-1.5); 3],
        &[Pole::Real(-1.5); 5],
        &[Pole::Real(-1.5); 3],
    )
    .expect("stable poles");
    let mut law = IntegralQuasiStaticFeedback::new(reference_params(), gains);
    if let Some(kind) = estimator {
        law = law.with_estimator(Estimator::with_default_poles(kind));
    }
    let lateral = gains.lateral();
    max_deviation(
        scenario,
        reference_params(),
        law,
        dt,
        Frame::Reference,
        |x0, _, r0, t| {
            (
                designed_quasi_static_integral_error(
                    gains.along().coefficients(),
                    [lateral[0].coefficients(), lateral[1].coefficients()],
                    x0,
                    r0,
                    t,
                ),
                designed_twist(gains.twist().coefficients(), x0, r0, t),
            )
        },
    )
}

#[test]
fn integral_dynamic_feedback_error_is_the_designed_5th_order_ode_on_the_paper_scenario() {
    let s = paper_scenario();
    check_exactness("integral dynamic/paper", QUANTITIES, ROUNDING_FLOOR, |dt| {
        integral_dynamic_deviation(&s, dt, None)
    });
}

#[test]
fn integral_dynamic_feedback_with_the_estimator_is_exact_on_the_paper_scenario() {
    let s = paper_scenario();
    check_exactness(
        "integral+estimator dynamic/paper",
        QUANTITIES,
        ROUNDING_FLOOR,
        |dt| integral_dynamic_deviation(&s, dt, Some(EstimatorKind::Both)),
    );
}

#[test]
fn integral_dynamic_feedback_error_is_the_designed_5th_order_ode_on_the_loop() {
    let s = moderate_loop();
    check_exactness("integral dynamic/loop", QUANTITIES, ROUNDING_FLOOR, |dt| {
        integral_dynamic_deviation(&s, dt, None)
    });
}

#[test]
fn integral_dynamic_feedback_with_the_estimator_is_exact_on_the_loop() {
    let s = moderate_loop();
    check_exactness(
        "integral+estimator dynamic/loop",
        QUANTITIES,
        ROUNDING_FLOOR,
        |dt| integral_dynamic_deviation(&s, dt, Some(EstimatorKind::Both)),
    );
}

#[test]
fn integral_quasi_static_feedback_error_is_the_designed_ode_on_the_paper_scenario() {
    let s = paper_scenario();
    check_exactness(
        "integral quasi-static/paper",
        QUANTITIES,
        ROUNDING_FLOOR,
        |dt| integral_quasi_static_deviation(&s, dt, None),
    );
}

#[test]
fn integral_quasi_static_feedback_with_the_estimator_is_exact_on_the_paper_scenario() {
    let s = paper_scenario();
    check_exactness(
        "integral+estimator quasi-static/paper",
        QUANTITIES,
        ROUNDING_FLOOR,
        |dt| integral_quasi_static_deviation(&s, dt, Some(EstimatorKind::Both)),
    );
}

#[test]
fn integral_quasi_static_feedback_error_is_the_designed_ode_on_the_loop() {
    let s = moderate_loop();
    check_exactness(
        "integral quasi-static/loop",
        QUANTITIES,
        ROUNDING_FLOOR,
        |dt| integral_quasi_static_deviation(&s, dt, None),
    );
}

#[test]
fn integral_quasi_static_feedback_with_the_estimator_is_exact_on_the_loop() {
    let s = moderate_loop();
    check_exactness(
        "integral+estimator quasi-static/loop",
        QUANTITIES,
        ROUNDING_FLOOR,
        |dt| integral_quasi_static_deviation(&s, dt, Some(EstimatorKind::Both)),
    );
}

// ---------------------------------------------------------------------------------------------
// Baselines with designed error dynamics.

/// The inertial-frame law makes the world-coordinate error obey its designed linear dynamics
/// exactly (2nd order along z, 4th order along x, y; from the initial jet the state implies),
/// on a wavy reference away from R_zᶻ = 0: it is the quasi-static solve with the identity as
/// the error frame, so its designed error is the quasi-static one of the same problem with
/// R_R = I and ω̄_R = 0 (the oracle with every transport matrix zero). Its twist follows (17)
/// against R_R.
#[test]
fn inertial_law_reproduces_its_world_frame_error_dynamics() {
    let gains = QuasiStaticGains::from_poles(
        &[Pole::Real(-2.0), Pole::Real(-1.2)],
        &[Pole::ConjugatePair { re: -1.2, im: 0.8 }; 2],
        &[Pole::Real(-1.5); 2],
    )
    .expect("stable");
    let law = InertialQuasiStatic::new(skewed(), gains);
    let scenario = Scenario {
        duration: 4.0,
        ..synthetic("wavy", SyntheticReference::wavy(), InitialError::moderate())
    };
    check_exactness("inertial/wavy", QUANTITIES, ROUNDING_FLOOR, |dt| {
        max_deviation(
            &scenario,
            skewed(),
            law,
            dt,
            Frame::World,
            |x0, (), r0, t| {
                let world_frame = ReferenceSample {
                    world_from_reference: Rotation3::identity(),
                    omega_derivatives: [Vector3::zeros(); 4],
                    ..*r0
                };
                (
                    designed_quasi_static_error(&gains, x0, &world_frame, t),
                    designed_twist(gains.twist().coefficients(), x0, r0, t),
                )
            },
        )
    });
}

/// The ZYX angles (φ, θ, ψ) of a rotation, computed independently of the cascade.
fn zyx(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        f64::atan2(r[(2, 1)], r[(2, 2)]),
        (-r[(2, 0)]).clamp(-1.0, 1.0).asin(),
        f64::atan2(r[(1, 0)], r[(0, 0)]),
    )
}

/// η̇ = E(φ, θ)⁻¹ω by a general 3×3 inverse of E = [[1, 0, −sθ], [0, cφ, sφcθ], [0, −sφ, cφcθ]].
fn euler_rates(x: &RigidBodyState) -> Vector3<f64> {
    let a = zyx(x.world_from_body.matrix());
    let (sr, cr) = a.x.sin_cos();
    let (sp, cp) = a.y.sin_cos();
    let e = Matrix3::new(1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp);
    e.try_inverse().expect("away from gimbal lock") * x.omega_body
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

/// With the exact feedforward the Euler cascade's Euler-angle errors obey
/// ë + k_η̇ė + k_η e = 0 exactly, so the simulated errors must match the linear solution from
/// (e, ė)(0) to integrator precision. This pins E, Ė, E⁻¹ and the jets together.
#[test]
fn euler_exact_cascade_error_is_the_designed_ode() {
    let reference = SyntheticReference::wavy();
    let law = EulerCascade::with_default_gains(skewed()).with_feedforward(EulerFeedforward::Exact);
    let gains = *law.gains().attitude().coefficients();
    let error_of = |t: f64, x: &RigidBodyState| {
        let target = law.target(x, &reference.at(t)).expect("regular");
        let e = (zyx(x.world_from_body.matrix()) - target.angles).map(wrapped);
        (e, euler_rates(x) - target.rates)
    };
    let start = InitialError {
        twist: 0.6,
        ..InitialError::moderate()
    };
    let scenario = Scenario {
        duration: 2.0,
        ..synthetic("wavy", reference, start)
    };
    let (e0, e0_dot) = error_of(0.0, &scenario.initial_state(&scenario.start()));
    println!("Euler exact: |e(0)| = {:.2}", e0.norm());
    check_exactness("euler-exact/wavy", ["euler angles"], ROUNDING_FLOOR, |dt| {
        let (rows, status) = fly(ideal_plant(skewed(), reference.gravity), law, &scenario, dt);
        status.expect("the exact cascade flies the wavy reference");
        let worst = rows
            .iter()
            .map(|row| {
                let (e, _) = error_of(row.t, &row.rigid_body);
                let linear = Vector3::from_fn(|i, _| {
                    linear_ode_solution(&gains, &[e0[i], e0_dot[i]], row.t)[0]
                });
                (e - linear).norm()
            })
            .fold(0.0, f64::max);
        [worst]
    });
}
