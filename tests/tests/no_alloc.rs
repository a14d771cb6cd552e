//! The hot paths allocate nothing: with a counting global allocator installed in this test binary,
//! a controller evaluation (the moving-frame laws, regular and singular, and their integral variants
//! with both estimates; the Lee (plain and integral), inertial, Euler, Mellinger and Brescianini
//! baselines), a plant derivative (Σ, with drag in wind and turbulence,
//! with motor lag and saturating rotors, with an external-wrench hook), a reference sample (every
//! primitive, minimum-snap, every heading strategy), an RK4 step of the plant and a continuous-time
//! closed-loop RK4 step make zero heap allocations; and a whole simulation allocates the same small
//! number of times (its set-up) whether it runs 1 s or 5 s, so no step allocates.
//!
//! The counter is per thread (the test harness runs tests in parallel and allocates on its own
//! threads), armed only around the measured closure, after one warm-up call.

// A `GlobalAlloc` implementation is `unsafe` by definition (the trait's methods are unsafe fns);
// this one only counts and forwards every call unchanged to `System`, so the workspace-wide
// `unsafe_code = "deny"` is lifted for this test file alone.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::convert::Infallible;

use aerobat_control::{
    BrescianiniController, BrescianiniGains, DynamicFeedback, DynamicGains, Estimator,
    EstimatorKind, EulerCascade, EulerGains, InertialQuasiStatic, IntegralDynamicFeedback,
    IntegralDynamicGains, IntegralGains, IntegralLee, IntegralQuasiStaticFeedback,
    IntegralQuasiStaticGains, LeeController, LeeGains, MellingerController, MellingerGains,
    MellingerState, Pole, QuasiStaticFeedback, QuasiStaticGains,
};
use aerobat_core::{
    Controller, Plant, Reference, ReferenceSample, RigidBodyState, Wrench, standard_gravity,
};
use aerobat_flat::{
    BarrelRoll, Circle, FigureEight, FlatReference, Heading, Hover, Line, MinSnap, PaperCycloid,
    PositionTrajectory, TimeAllocation, Waypoint,
};
use aerobat_plant::{
    DrydenParams, ExternalWrench, Mixer, MotorLag, Quadrotor, QuadrotorParams, RotorLimits,
    SaturationPolicy, Wind,
};
use aerobat_sim::{SimConfig, Simulation, rk4_step};
use nalgebra::{Vector2, Vector3};

/// Counts the calls that obtain memory (alloc, alloc_zeroed, realloc) on the calling thread.
struct CountingAllocator;

thread_local! {
    /// Allocations made by this thread so far (const-initialized, no destructor: reading it
    /// never allocates).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with` fails only during thread teardown, when nothing is being measured.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every method forwards its arguments unchanged to `System`, which upholds the
// `GlobalAlloc` contract; counting touches only a thread-local `Cell` and never allocates.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: the caller's contract for `alloc` is passed through unchanged.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: `ptr` and `layout` come from this allocator, i.e. from `System`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` and `layout` come from this allocator, i.e. from `System`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Heap allocations made by `f` on this thread (after one uncounted warm-up call, so lazily
/// initialized statics do not count).
fn allocations<R>(mut f: impl FnMut() -> R) -> u64 {
    std::hint::black_box(f());
    let before = ALLOCATIONS.with(Cell::get);
    std::hint::black_box(f());
    ALLOCATIONS.with(Cell::get) - before
}

/// Asserts that 100 calls of `f` allocate nothing.
fn assert_no_allocation<R>(what: &str, mut f: impl FnMut() -> R) {
    let n = allocations(|| {
        for _ in 0..100 {
            std::hint::black_box(f());
        }
    });
    assert_eq!(n, 0, "{what} allocated {n} times in 100 calls");
}

fn circle() -> FlatReference<Circle> {
    FlatReference::new(
        Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, 1.5).expect("valid circle"),
        Heading::Velocity,
        standard_gravity(),
    )
    .expect("valid reference")
}

/// A state displaced from the reference at `t` (0.2 m, 0.3 m/s, 10° tilt, 20° twist).
fn displaced(r: &ReferenceSample) -> RigidBodyState {
    RigidBodyState::new(
        r.position() + Vector3::new(0.2, -0.1, 0.05),
        r.velocity() + Vector3::new(0.0, 0.3, -0.1),
        r.world_from_reference
            * aerobat_so3::exp(&Vector3::new(0.17, 0.05, 0.0))
            * aerobat_so3::rot_z(0.35),
        r.omega_reference() + Vector3::new(0.1, -0.2, 0.3),
    )
}

fn params() -> aerobat_core::RigidBodyParams {
    *QuadrotorParams::reference().rigid_body()
}

#[test]
fn the_counter_sees_allocations() {
    assert!(allocations(|| vec![1u8; 64]) >= 1);
    assert_eq!(allocations(|| [1u8; 64]), 0);
}

#[test]
fn controller_evaluation_does_not_allocate() {
    let reference = circle();
    let r = reference.sample(0.7).expect("regular");
    let x = displaced(&r);
    let dynamic = DynamicFeedback::new(params(), DynamicGains::default());
    let xi = Vector2::new(r.specific_thrust[0] * 1.05, r.specific_thrust[1]);
    assert!(dynamic.evaluate(0.7, &x, &xi, &r).is_ok());
    assert_no_allocation("dynamic feedback", || dynamic.evaluate(0.7, &x, &xi, &r));
    let quasi_static = QuasiStaticFeedback::new(params(), QuasiStaticGains::default());
    assert!(quasi_static.evaluate(0.7, &x, &(), &r).is_ok());
    assert_no_allocation("quasi-static feedback", || {
        quasi_static.evaluate(0.7, &x, &(), &r)
    });
    let lee = LeeController::new(params(), LeeGains::default());
    let inertial = InertialQuasiStatic::new(params(), QuasiStaticGains::default());
    let euler = EulerCascade::new(params(), EulerGains::default());
    assert!(lee.evaluate(0.7, &x, &(), &r).is_ok());
    assert_no_allocation("Lee SE(3)", || lee.evaluate(0.7, &x, &(), &r));
    assert!(inertial.evaluate(0.7, &x, &(), &r).is_ok());
    assert_no_allocation("inertial quasi-static", || {
        inertial.evaluate(0.7, &x, &(), &r)
    });
    assert!(euler.evaluate(0.7, &x, &(), &r).is_ok());
    assert_no_allocation("Euler cascade", || euler.evaluate(0.7, &x, &(), &r));
    let mellinger = MellingerController::new(params(), MellingerGains::default());
    let integrals = MellingerState::from_element(0.1);
    assert!(mellinger.evaluate(0.7, &x, &integrals, &r).is_ok());
    assert_no_allocation("Mellinger", || mellinger.evaluate(0.7, &x, &integrals, &r));
    let brescianini = BrescianiniController::new(params(), BrescianiniGains::default());
    assert!(brescianini.evaluate(0.7, &x, &(), &r).is_ok());
    assert_no_allocation("Brescianini", || brescianini.evaluate(0.7, &x, &(), &r));
    // The integral laws with both estimates (their states from `initial_state`, so consistent).
    let p = |n: usize| vec![Pole::Real(-1.5); n];
    let estimator = Estimator::new(EstimatorKind::Both, &p(2)).expect("estimator poles");
    let integral_dynamic = IntegralDynamicFeedback::new(
        params(),
        IntegralDynamicGains::from_poles(&p(5), &p(3)).expect("poles"),
    )
    .with_estimator(estimator);
    let z = integral_dynamic.initial_state(0.7, &x, &r);
    assert!(integral_dynamic.evaluate(0.7, &x, &z, &r).is_ok());
    assert_no_allocation("integral dynamic feedback with estimator", || {
        integral_dynamic.evaluate(0.7, &x, &z, &r)
    });
    let integral_quasi_static = IntegralQuasiStaticFeedback::new(
        params(),
        IntegralQuasiStaticGains::from_poles(&p(3), &p(5), &p(3)).expect("poles"),
    )
    .with_estimator(estimator);
    let z = integral_quasi_static.initial_state(0.7, &x, &r);
    assert!(integral_quasi_static.evaluate(0.7, &x, &z, &r).is_ok());
    assert_no_allocation("integral quasi-static feedback with estimator", || {
        integral_quasi_static.evaluate(0.7, &x, &z, &r)
    });
    let integral_lee = IntegralLee::new(
        params(),
        IntegralGains::<2, 3>::from_poles(&p(3)).expect("poles"),
        *LeeGains::default().attitude(),
    );
    let z = integral_lee.initial_state(0.7, &x, &r);
    assert!(integral_lee.evaluate(0.7, &x, &z, &r).is_ok());
    assert_no_allocation("integral Lee", || integral_lee.evaluate(0.7, &x, &z, &r));
    // The error paths too: free fall (ξ₁ = 0), thrust axis antipodal (dynamic) and orthogonal
    // (quasi-static) to the reference.
    let free_fall = Vector2::zeros();
    assert!(dynamic.evaluate(0.7, &x, &free_fall, &r).is_err());
    assert_no_allocation("dynamic feedback in free fall", || {
        dynamic.evaluate(0.7, &x, &free_fall, &r)
    });
    let tilted = |angle: f64| RigidBodyState {
        world_from_body: r.world_from_reference * aerobat_so3::exp(&Vector3::new(angle, 0.0, 0.0)),
        ..x
    };
    let upside_down = tilted(std::f64::consts::PI);
    assert!(dynamic.evaluate(0.7, &upside_down, &xi, &r).is_err());
    assert_no_allocation("dynamic feedback upside down", || {
        dynamic.evaluate(0.7, &upside_down, &xi, &r)
    });
    let sideways = tilted(std::f64::consts::FRAC_PI_2);
    assert!(quasi_static.evaluate(0.7, &sideways, &(), &r).is_err());
    assert_no_allocation("quasi-static feedback at D_zz = 0", || {
        quasi_static.evaluate(0.7, &sideways, &(), &r)
    });
}

#[test]
fn plant_derivative_does_not_allocate() {
    let r = circle().sample(0.3).expect("regular");
    let x = displaced(&r);
    let hover = Wrench::new(0.8 * 9.81, Vector3::new(0.01, -0.02, 0.005));
    let saturating = Wrench::new(40.0, Vector3::new(0.5, -0.5, 0.3));
    let limited = Mixer::new(
        *QuadrotorParams::reference().allocation(),
        RotorLimits::reference(),
        SaturationPolicy::default(),
    )
    .expect("valid limits");
    let plain = Quadrotor::reference();
    let drag = QuadrotorParams::reference()
        .with_body_drag([0.1, 0.1, 0.2])
        .expect("valid drag");
    let windy = Quadrotor::new(drag.clone())
        .with_wind(Wind::constant(Vector3::new(2.0, 0.0, 0.0)).expect("finite"));
    let turbulent = Quadrotor::new(drag.clone()).with_wind(
        Wind::turbulence(&DrydenParams::low_altitude(
            Vector3::new(3.0, 1.0, 0.0),
            20.0,
            7,
        ))
        .expect("valid turbulence"),
    );
    let hooked = Quadrotor::reference().with_external_wrench(|t, _| ExternalWrench {
        force_world: Vector3::new(0.1 * t.sin(), 0.0, 0.0),
        torque_body: Vector3::zeros(),
    });
    let saturated = Quadrotor::new(drag.with_mixer(limited));
    let lagged = saturated
        .clone()
        .with_motor_lag(MotorLag::new(0.03).expect("positive"));
    let lagged_x = lagged.initial_state(&x, &hover);
    for (name, plant) in [
        ("Σ", &plain),
        ("drag in constant wind", &windy),
        ("drag in Dryden turbulence", &turbulent),
        ("external-wrench hook", &hooked),
        ("saturating rotors", &saturated),
    ] {
        for w in [hover, saturating] {
            assert_no_allocation(name, || plant.derivative(0.3, &x, &w));
        }
    }
    for w in [hover, saturating] {
        assert_no_allocation("motor lag", || lagged.derivative(0.3, &lagged_x, &w));
        assert_no_allocation("actuation", || saturated.actuation(0.3, &x, &w));
    }
}

fn assert_sampling_does_not_allocate<T: PositionTrajectory>(
    name: &str,
    reference: &FlatReference<T>,
) {
    let (start, end) = reference.time_span();
    for k in 0..=10 {
        let t = start + (end - start) * f64::from(k) / 10.0;
        assert!(reference.sample(t).is_ok(), "{name} is regular at t = {t}");
        assert_no_allocation(name, || reference.sample(t));
        let mut buffer = aerobat_core::ReferenceSample::zeroed();
        assert_no_allocation(name, || {
            reference.sample_into(t, aerobat_core::ReferenceOrder::Snap, &mut buffer)
        });
    }
}

#[test]
fn reference_sampling_does_not_allocate() {
    let g = standard_gravity();
    let fixed = Heading::Fixed {
        direction_world: Vector3::x(),
    };
    let minimal = Heading::MinimalRotation {
        initial_direction_world: Vector3::x(),
        span: None,
    };
    let hover = FlatReference::new(Hover::new(Vector3::new(0.0, 0.0, 1.0)), fixed, g);
    assert_sampling_does_not_allocate("hover", &hover.expect("valid"));
    let line = Line::new(Vector3::zeros(), Vector3::new(3.0, 1.0, 1.0), 0.0, 4.0)
        .and_then(|l| FlatReference::new(l, fixed, g));
    assert_sampling_does_not_allocate("line", &line.expect("valid"));
    assert_sampling_does_not_allocate("circle", &circle());
    let vertical_loop = FlatReference::new(Circle::default_vertical_loop(), Heading::Velocity, g);
    assert_sampling_does_not_allocate("vertical loop", &vertical_loop.expect("valid"));
    let roll = FlatReference::new(BarrelRoll::default(), Heading::Velocity, g);
    assert_sampling_does_not_allocate("barrel roll", &roll.expect("valid"));
    let eight = FlatReference::new(FigureEight::default(), Heading::Velocity, g);
    assert_sampling_does_not_allocate("figure-eight", &eight.expect("valid"));
    let cycloid = FlatReference::new(PaperCycloid::default(), Heading::Velocity, g);
    assert_sampling_does_not_allocate("paper cycloid", &cycloid.expect("valid"));
    let transported = FlatReference::new(PaperCycloid::default(), minimal, g);
    assert_sampling_does_not_allocate("minimal-rotation heading", &transported.expect("valid"));
    let waypoints: Vec<Waypoint> = (0..50)
        .map(|k| {
            let a = f64::from(k) * 0.7;
            Waypoint::new(Vector3::new(
                a.cos() * 2.0,
                a.sin() * 2.0,
                1.0 + 0.1 * f64::from(k % 3),
            ))
        })
        .collect();
    let path = MinSnap::new(
        waypoints,
        TimeAllocation::Limits {
            max_speed: 2.0,
            max_acceleration: 3.0,
        },
    )
    .plan()
    .expect("well conditioned");
    let min_snap = FlatReference::new(path, fixed, g);
    assert_sampling_does_not_allocate("minimum snap, 50 waypoints", &min_snap.expect("valid"));
}

#[test]
fn rk4_steps_do_not_allocate() {
    let plant = Quadrotor::reference();
    let reference = circle();
    let r = reference.sample(0.0).expect("regular");
    let x = displaced(&r);
    let w = Wrench::new(0.8 * 9.81, Vector3::new(0.01, 0.0, -0.01));
    assert_no_allocation("RK4 step of the plant", || {
        rk4_step(&x, 0.0, 1e-3, |t, s| {
            Ok::<_, Infallible>(plant.derivative(t, s, &w))
        })
    });
    assert_no_allocation("held-command step of the plant", || {
        aerobat_sim::Integrator::Rk4.step_held(&plant, &x, 0.0, 1e-3, &w)
    });
    let dynamic = DynamicFeedback::new(params(), DynamicGains::default());
    let state = (x, dynamic.initial_state(0.0, &x, &r));
    assert_no_allocation("continuous-time closed-loop RK4 step", || {
        rk4_step(&state, 0.0, 1e-3, |t, (x, z)| {
            let r = reference.sample(t).map_err(|_| ())?;
            let out = dynamic.evaluate(t, x, z, &r).map_err(|_| ())?;
            Ok::<_, ()>((plant.derivative(t, x, &out.wrench), out.state_derivative))
        })
    });
}

#[test]
fn simulation_steps_do_not_allocate() {
    let reference = circle();
    let x0 = displaced(&reference.sample(0.0).expect("regular"));
    let run = |config: SimConfig| {
        let sim = Simulation::new(
            Quadrotor::reference(),
            DynamicFeedback::new(params(), DynamicGains::default()),
            reference.clone(),
            x0,
            config,
        )
        .expect("valid simulation");
        allocations(|| {
            let report = sim.run(&mut ());
            assert!(report.is_completed(), "{:?}", report.result);
        })
    };
    for config in [
        SimConfig::new(1e-3, 1.0),
        SimConfig::new(1e-3, 1.0).with_control_period(2e-3),
    ] {
        let short = run(config);
        let long = run(SimConfig {
            duration: 5.0,
            ..config
        });
        assert_eq!(
            short, long,
            "a 5 s run allocates {long} times, a 1 s run {short}: some step allocates"
        );
    }
}
