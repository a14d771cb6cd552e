//! Criterion benchmarks of one controller evaluation (`Controller::evaluate`) at realistic
//! states: a seeded pool of instants along the paper's cycloid (Konz & Rudolph §5, velocity
//! heading, sampled from `aerobat_flat::FlatReference`) with the vehicle displaced from the
//! reference by up to 0.5 m, 0.5 m/s, 20° of tilt, 30° of twist and 0.5 rad/s, and the dynamic
//! feedback's thrust states ξ off their nominal values by up to 10 %. The pool is cycled so that
//! no input is constant-folded. The reference is sampled outside the timed loop (sampling has its
//! own benchmark in aerobat-flat). Rows: the moving-frame laws (`dynamic`, `quasi_static`) and
//! the baselines (`lee`: Lee et al. SE(3) with exact ω_d, ω̇_d; `inertial`: inertial-frame
//! quasi-static feedback linearization; `euler`: ZYX Euler-angle cascade), default gains; and
//! the moving-frame laws in single precision (`dynamic_f32`, `quasi_static_f32`: the same laws
//! as `DynamicFeedbackOf<f32>`, `QuasiStaticFeedbackOf<f32>` on the pool rounded to `f32`).

use std::hint::black_box;
use std::time::Duration;

use aerobat_control::{
    DynamicFeedback, DynamicFeedbackOf, DynamicGains, EulerCascade, EulerGains,
    InertialQuasiStatic, LeeController, LeeGains, QuasiStaticFeedback, QuasiStaticFeedbackOf,
    QuasiStaticGains,
};
use aerobat_core::{
    Controller, Reference, ReferenceSample, ReferenceSampleOf, RigidBodyParams, RigidBodyState,
    RigidBodyStateOf,
};
use aerobat_flat::{FlatReference, Heading, PaperCycloid};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Inputs per pool (a power of two, indexed with a mask).
const POOL: usize = 256;

fn ball(rng: &mut Xoshiro256PlusPlus, radius: f64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm_squared() <= 1.0 {
            return v * radius;
        }
    }
}

/// (reference sample, displaced state, thrust-state factor) triples along the paper's cycloid.
fn flight_conditions(seed: u64) -> Vec<(ReferenceSample, RigidBodyState, Vector2<f64>)> {
    let reference = FlatReference::new(
        PaperCycloid::default(),
        Heading::Velocity,
        aerobat_core::standard_gravity(),
    )
    .expect("the paper's scenario is a valid flat reference");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..POOL)
        .map(|_| {
            let t = rng.random_range(0.0..15.0);
            let r = reference
                .sample(t)
                .expect("the paper's cycloid is regular on [0, 15] s");
            let tilt = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                0.0,
            )
            .normalize()
                * rng.random_range(0.0..20f64.to_radians());
            let twist = rng.random_range(-30f64.to_radians()..30f64.to_radians());
            let x = RigidBodyState::new(
                r.position() + ball(&mut rng, 0.5),
                r.velocity() + ball(&mut rng, 0.5),
                r.world_from_reference * aerobat_so3::exp(&tilt) * aerobat_so3::rot_z(twist),
                r.omega_reference() + ball(&mut rng, 0.5),
            );
            let xi_factor = Vector2::new(rng.random_range(0.9..1.1), rng.random_range(0.9..1.1));
            (r, x, xi_factor)
        })
        .collect()
}

fn bench_evaluate(c: &mut Criterion) {
    let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])
        .expect("the reference vehicle's mass properties are valid");
    let dynamic = DynamicFeedback::new(params, DynamicGains::default());
    let pool = flight_conditions(5);
    let xi: Vec<Vector2<f64>> = pool
        .iter()
        .map(|(r, _, f)| Vector2::new(r.specific_thrust[0], r.specific_thrust[1]).component_mul(f))
        .collect();
    // Every pool entry must be a regular evaluation, or the benchmark would time error paths.
    for (i, (r, x, _)) in pool.iter().enumerate() {
        dynamic
            .evaluate(r.t, x, &xi[i], r)
            .expect("dynamic feedback is regular on the pool");
    }
    let mut group = c.benchmark_group("control/evaluate");
    let mut i = 0usize;
    group.bench_function("dynamic", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (r, x, _) = &pool[i];
            dynamic.evaluate(r.t, black_box(x), black_box(&xi[i]), black_box(r))
        });
    });
    group.finish();
    bench_single(c, params, &pool, &xi);
    bench_static(
        c,
        "quasi_static",
        &pool,
        &QuasiStaticFeedback::new(params, QuasiStaticGains::default()),
    );
    bench_static(
        c,
        "lee",
        &pool,
        &LeeController::new(params, LeeGains::default()),
    );
    bench_static(
        c,
        "inertial",
        &pool,
        &InertialQuasiStatic::new(params, QuasiStaticGains::default()),
    );
    bench_static(
        c,
        "euler",
        &pool,
        &EulerCascade::new(params, EulerGains::default()),
    );
}

/// The `control/evaluate/<name>` row of a law without controller state.
fn bench_static<C: Controller<State = ()>>(
    c: &mut Criterion,
    name: &str,
    pool: &[(ReferenceSample, RigidBodyState, Vector2<f64>)],
    law: &C,
) {
    for (r, x, _) in pool {
        law.evaluate(r.t, x, &(), r)
            .unwrap_or_else(|e| panic!("{name} is regular on the pool: {e}"));
    }
    let mut group = c.benchmark_group("control/evaluate");
    let mut i = 0usize;
    group.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (r, x, _) = &pool[i];
            law.evaluate(r.t, black_box(x), &(), black_box(r))
        });
    });
    group.finish();
}

/// `control/evaluate/dynamic_f32` and `quasi_static_f32`: the same laws in `f32` on the pool
/// rounded to `f32` (as a flight controller's state estimate and trajectory are).
fn bench_single(
    c: &mut Criterion,
    params: RigidBodyParams,
    pool: &[(ReferenceSample, RigidBodyState, Vector2<f64>)],
    xi: &[Vector2<f64>],
) {
    let dynamic = DynamicFeedbackOf::<f32>::new(params, DynamicGains::default());
    let quasi_static = QuasiStaticFeedbackOf::<f32>::new(params, QuasiStaticGains::default());
    let single: Vec<(ReferenceSampleOf<f32>, RigidBodyStateOf<f32>, Vector2<f32>)> = pool
        .iter()
        .zip(xi)
        .map(|((r, x, _), xi)| (r.cast(), x.cast(), xi.map(|v| v as f32)))
        .collect();
    for (r, x, xi) in &single {
        dynamic
            .evaluate(r.t, x, xi, r)
            .expect("the f32 dynamic feedback is regular on the pool");
        quasi_static
            .evaluate(r.t, x, &(), r)
            .expect("the f32 quasi-static feedback is regular on the pool");
    }
    let mut group = c.benchmark_group("control/evaluate");
    let mut i = 0usize;
    group.bench_function("dynamic_f32", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (r, x, xi) = &single[i];
            dynamic.evaluate(r.t, black_box(x), black_box(xi), black_box(r))
        });
    });
    group.bench_function("quasi_static_f32", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (r, x, _) = &single[i];
            quasi_static.evaluate(r.t, black_box(x), &(), black_box(r))
        });
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_evaluate
}
criterion_main!(benches);
