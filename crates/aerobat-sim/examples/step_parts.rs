//! A wall-clock probe of how the `sim` bench's bare sampled-data step divides its time:
//! `step_parts <law> [rounds]` times, in interleaved rounds (default 5) of 100 000 steps each,
//! (1) the step as the bench takes it (reference sample, one evaluation, RKMK4 of the plant),
//! (2) the same loop with the reference samples read from a table filled beforehand (one 5 s
//! period of the circle, so the flight is the same) and (3) the reference samples alone at the
//! loop's instants. When (1) ≈ (2) + (3) the parts add up (they do not overlap in the core),
//! and (3)/(1) is the share of the step that the flatness map takes:
//!
//! ```sh
//! cargo run --release -p aerobat-sim --example step_parts -- quasi-static
//! ```

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use aerobat_core::{Controller, Plant, Reference, ReferenceSample};
use aerobat_plant::IdealQuadrotor;
use aerobat_sim::Integrator;

// The continuous-time loop of the shared scenario is not timed here.
#[allow(dead_code)]
#[path = "../benches/support/scenario.rs"]
mod scenario;

use scenario::{DT, SampledLoop, circle, dynamic, quasi_static, start};

const STEPS_PER_ROUND: u32 = 100_000;
/// One period of the scenario's circle (0.2 Hz) in steps of [`DT`].
const PERIOD_STEPS: usize = 5000;

/// The mean wall-clock time of one call of `step`, ns, over [`STEPS_PER_ROUND`] calls.
fn time_per_step(mut step: impl FnMut()) -> f64 {
    let start = Instant::now();
    for _ in 0..STEPS_PER_ROUND {
        step();
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(STEPS_PER_ROUND)
}

/// Prints one line per round and the medians, in ns per step.
fn probe<C: Controller>(law: C, rounds: u32) {
    let plant = IdealQuadrotor::reference();
    let reference = circle();
    let order = law.reference_order();
    let sample_at = |k: usize| {
        let mut r = ReferenceSample::zeroed();
        reference
            .sample_into(k as f64 * DT, order, &mut r)
            .expect("regular reference");
        r
    };
    let table: Vec<ReferenceSample> = (0..PERIOD_STEPS).map(sample_at).collect();
    let mut sampled_loop = SampledLoop::new(&law, &reference);
    let mut x = start();
    let mut z = law.initial_state(0.0, &x, &table[0]);
    let mut k = 0usize;
    let mut t_sample = 0.0;
    let mut r = table[0];
    let mut rows = Vec::new();
    for round in 0..rounds {
        let full = time_per_step(|| sampled_loop.step(&plant, &law, &reference));
        let tabled = time_per_step(|| {
            let r = &table[k % PERIOD_STEPS];
            let t = k as f64 * DT;
            let out = law
                .evaluate(t, &plant.output(t, &x).rigid_body, &z, r)
                .expect("regular evaluation");
            x = Integrator::Rk4.step_held(&plant, &x, t, DT, &out.wrench);
            z = law.advance_held(&z, &out, DT);
            k += 1;
        });
        let sample = time_per_step(|| {
            reference
                .sample_into(t_sample, order, &mut r)
                .expect("regular reference");
            black_box(&r);
            t_sample += DT;
        });
        println!(
            "round {round}: step {full:6.1}   tabled reference {tabled:6.1}   sample alone {sample:6.1}   sum {:6.1} ns/step",
            tabled + sample
        );
        rows.push([full, tabled, sample]);
    }
    black_box((&sampled_loop, &x));
    let median = |i: usize| {
        let mut v: Vec<f64> = rows.iter().map(|row| row[i]).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (full, tabled, sample) = (median(0), median(1), median(2));
    println!(
        "medians: step {full:.1} · tabled reference {tabled:.1} · sample alone {sample:.1} ns/step; the sample is {:.0} % of the step",
        100.0 * sample / full
    );
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: step_parts <dynamic|quasi-static> [rounds of 100 000 steps]";
    let Some(law) = args.get(1) else {
        eprintln!("{usage}");
        return ExitCode::FAILURE;
    };
    let rounds = match args.get(2).map(|s| s.parse::<u32>()) {
        None => 5,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("{usage}\n[rounds] must be a positive whole number");
            return ExitCode::FAILURE;
        }
    };
    match law.as_str() {
        "dynamic" => probe(dynamic(), rounds),
        "quasi-static" => probe(quasi_static(), rounds),
        other => {
            eprintln!("{usage}\nunknown law {other:?}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
