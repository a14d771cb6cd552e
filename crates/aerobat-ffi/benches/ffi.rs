//! Criterion benchmarks of one evaluation through the C ABI, as a C caller pays it: the C
//! structs in, `aerobat_controller_evaluate` (the dynamic law in double) or
//! `aerobat_controller_evaluate_f32` (the same law in float), the C structs out — the input
//! checks (pointers, the creation tag, finiteness, both rotations), the conversion and the law.
//! A pool of 256 instants along the paper's cycloid with the vehicle displaced from the
//! reference (up to 0.3 m, 0.2 m/s, 0.3 rad of twist, 0.2 rad/s), cycled so that nothing is
//! constant-folded; the controller is reset on the pool's first entry. Rows `ffi/evaluate/f64`,
//! `ffi/evaluate/f32`, and the rate-loop output `ffi/evaluate_rates/f64`, `…/f32`.
//!
//! ```sh
//! cargo bench -p aerobat-ffi --bench ffi
//! ```

// The C ABI is called as C calls it: through raw pointers to valid values.
#![allow(unsafe_code)]

use std::hint::black_box;
use std::time::Duration;

use aerobat_ffi::*;
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "support/pool.rs"]
mod pool;

use pool::{POOL, c_reference, c_state};

fn narrow_state(x: &AerobatState) -> AerobatStateF32 {
    AerobatStateF32 {
        position_world: x.position_world.map(|v| v as f32),
        velocity_world: x.velocity_world.map(|v| v as f32),
        world_from_body: x.world_from_body.map(|v| v as f32),
        omega_body: x.omega_body.map(|v| v as f32),
    }
}

fn narrow_reference(r: &AerobatReference) -> AerobatReferenceF32 {
    AerobatReferenceF32 {
        t: r.t as f32,
        position_derivatives: r.position_derivatives.map(|v| v.map(|v| v as f32)),
        world_from_reference: r.world_from_reference.map(|v| v as f32),
        omega_derivatives: r.omega_derivatives.map(|v| v.map(|v| v as f32)),
        specific_thrust: r.specific_thrust.map(|v| v as f32),
        gravity_world: r.gravity_world.map(|v| v as f32),
        order: r.order,
    }
}

fn bench_ffi(c: &mut Criterion) {
    let pool: Vec<(AerobatState, AerobatReference)> = pool::pool()
        .iter()
        .map(|(x, r)| (c_state(x), c_reference(r)))
        .collect();
    let single: Vec<_> = pool
        .iter()
        .map(|(x, r)| (narrow_state(x), narrow_reference(r)))
        .collect();
    let mut config = unsafe_default(AEROBAT_LAW_DYNAMIC);
    config.mass = 0.8;
    let mut double = Box::new(AerobatController {
        storage: [0; AEROBAT_CONTROLLER_WORDS],
    });
    let mut float = Box::new(AerobatControllerF32 {
        storage: [0; AEROBAT_CONTROLLER_F32_WORDS],
    });
    // SAFETY: valid pointers to live values.
    unsafe {
        assert_eq!(
            aerobat_controller_create(&mut *double, &config),
            AEROBAT_STATUS_OK
        );
        assert_eq!(
            aerobat_controller_create_f32(&mut *float, &config),
            AEROBAT_STATUS_OK
        );
        assert_eq!(
            aerobat_controller_reset(&mut *double, &pool[0].0, &pool[0].1),
            AEROBAT_STATUS_OK
        );
        assert_eq!(
            aerobat_controller_reset_f32(&mut *float, &single[0].0, &single[0].1),
            AEROBAT_STATUS_OK
        );
    }
    let mut wrench = AerobatWrench::default();
    let mut wrench_f32 = AerobatWrenchF32::default();
    let mut rates = AerobatRateCommand::default();
    let mut rates_f32 = AerobatRateCommandF32::default();
    let null: *mut AerobatDiagnostics = core::ptr::null_mut();
    let null_f32: *mut AerobatDiagnosticsF32 = core::ptr::null_mut();
    // Every pool entry must be regular, or the benchmark would time the error path.
    for (k, ((x, r), (xs, rs))) in pool.iter().zip(&single).enumerate() {
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                aerobat_controller_evaluate(&mut *double, x, r, &mut wrench, null),
                AEROBAT_STATUS_OK,
                "entry {k}"
            );
            assert_eq!(
                aerobat_controller_evaluate_f32(&mut *float, xs, rs, &mut wrench_f32, null_f32),
                AEROBAT_STATUS_OK,
                "entry {k}"
            );
        }
    }
    let mut group = c.benchmark_group("ffi/evaluate");
    // SAFETY (every call below): valid pointers to live values, as above.
    group.bench_function("f64", |b| {
        cycle(b, &pool, |x, r| unsafe {
            aerobat_controller_evaluate(&mut *double, x, r, &mut wrench, null)
        })
    });
    group.bench_function("f32", |b| {
        cycle(b, &single, |x, r| unsafe {
            aerobat_controller_evaluate_f32(&mut *float, x, r, &mut wrench_f32, null_f32)
        })
    });
    group.finish();
    let mut group = c.benchmark_group("ffi/evaluate_rates");
    group.bench_function("f64", |b| {
        cycle(b, &pool, |x, r| unsafe {
            aerobat_controller_evaluate_rates(&mut *double, x, r, &mut rates, null)
        })
    });
    group.bench_function("f32", |b| {
        cycle(b, &single, |x, r| unsafe {
            aerobat_controller_evaluate_rates_f32(&mut *float, x, r, &mut rates_f32, null_f32)
        })
    });
    group.finish();
    black_box((wrench, wrench_f32, rates, rates_f32));
}

/// Times `call` on the pool's entries in turn (so that nothing is constant-folded).
fn cycle<X, R>(
    b: &mut criterion::Bencher<'_>,
    pool: &[(X, R)],
    mut call: impl FnMut(&X, &R) -> AerobatStatus,
) {
    let mut i = 0usize;
    b.iter(|| {
        i = (i + 1) & (POOL - 1);
        let (x, r) = &pool[i];
        call(black_box(x), black_box(r))
    });
}

/// `aerobat_config_default(law)`.
fn unsafe_default(law: u32) -> AerobatConfig {
    let mut config = core::mem::MaybeUninit::<AerobatConfig>::uninit();
    // SAFETY: a valid out-pointer; the call writes the whole struct on success.
    unsafe {
        assert_eq!(
            aerobat_config_default(law, config.as_mut_ptr()),
            AEROBAT_STATUS_OK
        );
        config.assume_init()
    }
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
    targets = bench_ffi
}
criterion_main!(benches);
