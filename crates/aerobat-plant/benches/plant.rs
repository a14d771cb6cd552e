//! Criterion benchmarks of the plant's hot paths: the derivative of Σ (the paper's rigid body)
//! alone, with body drag in a constant wind, with first-order motor lag (rotor forces as states,
//! mixed every evaluation), with both; and the allocation with rotor limits in each stage of the
//! prioritized saturation policy (exact, yaw reduced, least squares). States and commands are a
//! seeded pool of realistic flight conditions (tilts up to 35°, speeds up to 3 m/s, body rates up
//! to 2 rad/s, thrust within ±30 % of hover), cycled between iterations.

use std::hint::black_box;
use std::time::Duration;

use aerobat_core::{Plant, RigidBodyState, Wrench};
use aerobat_plant::{
    LaggedQuadrotor, Mixer, MotorLag, Quadrotor, QuadrotorParams, RotorLimits, SaturationPolicy,
    SaturationStage, Wind,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Inputs per pool (a power of two, indexed with a mask).
const POOL: usize = 256;

fn vector(rng: &mut Xoshiro256PlusPlus, scale: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

/// Realistic (state, command) pairs for the reference vehicle (m = 0.8 kg).
fn flight_conditions(seed: u64) -> Vec<(RigidBodyState, Wrench)> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let hover = 0.8 * 9.81;
    (0..POOL)
        .map(|_| {
            let tilt = vector(&mut rng, 0.35);
            let yaw = rng.random_range(-3.0..3.0);
            let x = RigidBodyState::new(
                vector(&mut rng, 5.0),
                vector(&mut rng, 3.0 / 3f64.sqrt()),
                aerobat_so3::rot_z(yaw) * aerobat_so3::exp(&tilt),
                vector(&mut rng, 2.0 / 3f64.sqrt()),
            );
            let w = Wrench::new(hover * rng.random_range(0.7..1.3), vector(&mut rng, 0.05));
            (x, w)
        })
        .collect()
}

fn bench_derivative(c: &mut Criterion) {
    let pool = flight_conditions(3);
    let plain = Quadrotor::reference();
    let params = QuadrotorParams::reference();
    let limited = Mixer::new(
        *params.allocation(),
        RotorLimits::reference(),
        SaturationPolicy::default(),
    )
    .expect("reference limits are valid");
    let drag = Quadrotor::new(
        params
            .clone()
            .with_body_drag([0.1, 0.1, 0.2])
            .expect("drag coefficients are non-negative"),
    )
    .with_wind(Wind::constant(Vector3::new(2.0, -1.0, 0.0)).expect("finite wind"));
    let lag = MotorLag::new(0.03).expect("positive time constant");
    let lagged = LaggedQuadrotor::new(
        Quadrotor::new(params.clone().with_mixer(limited.clone())),
        lag,
    );
    let lagged_drag = LaggedQuadrotor::new(
        Quadrotor::new(
            params
                .with_mixer(limited)
                .with_body_drag([0.1, 0.1, 0.2])
                .expect("drag coefficients are non-negative"),
        )
        .with_wind(Wind::constant(Vector3::new(2.0, -1.0, 0.0)).expect("finite wind")),
        lag,
    );
    // Rotors at hover equilibrium, commanded elsewhere: the lag is active.
    let lagged_pool: Vec<_> = pool
        .iter()
        .map(|(x, w)| {
            (
                lagged.initial_state(x, &Wrench::thrust_only(0.8 * 9.81)),
                *w,
            )
        })
        .collect();

    let mut group = c.benchmark_group("plant");
    let mut i = 0usize;
    group.bench_function("derivative", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (x, w) = &pool[i];
            plain.derivative(0.0, black_box(x), black_box(w))
        });
    });
    group.bench_function("derivative_drag", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (x, w) = &pool[i];
            drag.derivative(0.0, black_box(x), black_box(w))
        });
    });
    group.bench_function("derivative_lag", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (x, w) = &lagged_pool[i];
            lagged.derivative(0.0, black_box(x), black_box(w))
        });
    });
    group.bench_function("derivative_lag_drag", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            let (x, w) = &lagged_pool[i];
            lagged_drag.derivative(0.0, black_box(x), black_box(w))
        });
    });
    group.finish();
}

fn bench_mix(c: &mut Criterion) {
    let params = QuadrotorParams::reference();
    let mixer = Mixer::new(
        *params.allocation(),
        RotorLimits::reference(),
        SaturationPolicy::default(),
    )
    .expect("reference limits are valid");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    // Commands for each stage of the policy, checked so the benchmark measures what it says.
    let mut pools: [(&str, SaturationStage, Vec<Wrench>); 3] = [
        ("mix_exact", SaturationStage::Exact, Vec::new()),
        ("mix_yaw_reduced", SaturationStage::YawReduced, Vec::new()),
        (
            "mix_least_squares",
            SaturationStage::LeastSquares,
            Vec::new(),
        ),
    ];
    for (_, stage, pool) in &mut pools {
        while pool.len() < POOL {
            let w = match stage {
                SaturationStage::Exact => {
                    Wrench::new(rng.random_range(6.0..10.0), vector(&mut rng, 0.05))
                }
                SaturationStage::YawReduced => Wrench::new(
                    rng.random_range(6.0..10.0),
                    Vector3::new(
                        rng.random_range(-0.05..0.05),
                        rng.random_range(-0.05..0.05),
                        rng.random_range(0.2..0.5),
                    ),
                ),
                _ => Wrench::new(rng.random_range(20.0..40.0), vector(&mut rng, 1.0)),
            };
            if mixer.mix(&w).stage == *stage {
                pool.push(w);
            }
        }
    }
    let mut group = c.benchmark_group("plant");
    let mut i = 0usize;
    for (name, _, pool) in &pools {
        group.bench_function(*name, |b| {
            b.iter(|| {
                i = (i + 1) & (POOL - 1);
                mixer.mix(black_box(&pool[i]))
            });
        });
    }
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
    targets = bench_derivative, bench_mix
}
criterion_main!(benches);
