//! Allocation checks of the hot paths with a counting global allocator (test binary only, hence
//! the one `unsafe` block of the crate): an RKMK4 step, a whole continuous-time run into `()`,
//! and writing CSV rows allocate nothing; a sampled-data run allocates its delay line once.

#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use aerobat_core::{Plant, RigidBodyState, Wrench};
use nalgebra::Vector3;

use super::systems::{ChainController, GeometricPd, TestPlant, hover_at, perturbed_start};
use crate::{CsvTraceWriter, SimConfig, Simulation, TraceSink, rk4_step};

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Counts allocations per thread (tests run in parallel threads).
struct Counting;

// SAFETY: every method forwards to the system allocator with the caller's arguments.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn an_rk4_step_allocates_nothing() {
    let plant = TestPlant::quad(0.8);
    let wrench = Wrench::new(8.0, Vector3::new(0.01, -0.02, 0.003));
    let mut x = perturbed_start();
    let count = allocations_in(|| {
        for k in 0..100 {
            x = rk4_step(&x, k as f64 * 1e-3, 1e-3, |t, s: &RigidBodyState| {
                Ok::<_, ()>(plant.derivative(t, s, &wrench))
            })
            .expect("infallible");
        }
    });
    assert_eq!(count, 0);
    assert!(aerobat_core::State::is_finite(&x));
}

#[test]
fn a_continuous_run_allocates_nothing_and_a_sampled_run_a_constant_amount() {
    let plant = TestPlant::quad(0.8);
    let continuous = |duration: f64| {
        let sim = Simulation::new(
            plant,
            GeometricPd::new(plant.params),
            hover_at(1.0),
            perturbed_start(),
            SimConfig::new(1e-3, duration),
        )
        .expect("valid config");
        allocations_in(|| assert!(sim.run(&mut ()).is_completed()))
    };
    assert_eq!((continuous(0.01), continuous(0.5)), (0, 0));
    let sampled = |duration: f64| {
        let controller = ChainController {
            mass: 0.8,
            gains: ChainController::POLES_1234,
            jerk_rate: 0.0,
            exact_hold: true,
        };
        let config = SimConfig::new(1e-3, duration)
            .with_control_period(5e-3)
            .with_command_delay(2);
        let sim = Simulation::new(plant, controller, hover_at(1.0), perturbed_start(), config)
            .expect("valid config");
        allocations_in(|| assert!(sim.run(&mut ()).is_completed()))
    };
    assert_eq!((sampled(0.01), sampled(0.5)), (1, 1));
}

#[test]
fn writing_csv_rows_allocates_nothing() {
    let plant = TestPlant::quad(0.8);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        hover_at(1.0),
        perturbed_start(),
        SimConfig::new(1e-3, 0.2),
    )
    .expect("valid config");
    let (rows, _) = sim.run_collect();
    let mut writer = CsvTraceWriter::new(std::io::sink()).expect("sink");
    let count = allocations_in(|| {
        for row in &rows {
            writer.record(row).expect("sink");
        }
        writer.finish().expect("sink");
    });
    assert_eq!(count, 0);
}
