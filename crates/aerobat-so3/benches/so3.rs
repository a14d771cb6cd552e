//! Criterion benchmarks of the SO(3) kernels the controllers and the integrator call on every
//! evaluation: `exp`, `log`, the tilt–twist decomposition D = P·Δ and its W matrix. Inputs are a
//! seeded pool of rotations (angles up to 3 rad, so every branch of `log` is exercised), cycled
//! so that no single input is constant-folded or perfectly branch-predicted.

use std::hint::black_box;
use std::time::Duration;

use aerobat_so3::{TiltTwist, exp, log, right_jacobian};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Rotation3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Inputs per pool (a power of two, indexed with a mask).
const POOL: usize = 256;

/// `POOL` rotation vectors with uniformly random axes and angles in [0, `max_angle`].
fn rotation_vectors(seed: u64, max_angle: f64) -> Vec<Vector3<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..POOL)
        .map(|_| {
            let axis = loop {
                let v = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                let n = v.norm();
                if n > 1e-3 && n <= 1.0 {
                    break v / n;
                }
            };
            axis * rng.random_range(0.0..max_angle)
        })
        .collect()
}

fn bench_so3(c: &mut Criterion) {
    let phis = rotation_vectors(1, 3.0);
    let rotations: Vec<Rotation3<f64>> = phis.iter().map(exp).collect();
    // Attitude errors a tracking controller sees: tilts below 60°, any twist.
    let errors: Vec<Rotation3<f64>> = rotation_vectors(2, 1.0).iter().map(exp).collect();
    let tilt_twists: Vec<TiltTwist> = errors
        .iter()
        .map(|d| TiltTwist::from_rotation(d).expect("tilts below 60° are regular"))
        .collect();

    let mut group = c.benchmark_group("so3");
    let mut i = 0usize;
    group.bench_function("exp", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            exp(black_box(&phis[i]))
        });
    });
    group.bench_function("log", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            log(black_box(&rotations[i]))
        });
    });
    group.bench_function("right_jacobian", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            right_jacobian(black_box(&phis[i]))
        });
    });
    group.bench_function("tilt_twist", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            TiltTwist::from_rotation(black_box(&errors[i]))
        });
    });
    group.bench_function("w_matrix", |b| {
        b.iter(|| {
            i = (i + 1) & (POOL - 1);
            black_box(&tilt_twists[i]).w_matrix()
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
    targets = bench_so3
}
criterion_main!(benches);
