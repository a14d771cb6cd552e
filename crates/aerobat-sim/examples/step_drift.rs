//! A wall-clock probe of the machine rather than of the code: `step_drift <law> [chunks]` flies
//! the `sim` bench's bare sampled-data step (the `instruction_count` example's `step` loop) for
//! `chunks` (default 40) chunks of 100 000 steps and prints the mean time per step of each
//! chunk. The work per step is the same in every chunk (the instruction count is deterministic),
//! so the spread between chunks, and between two runs, is the machine's drift, which criterion
//! medians near a target inherit:
//!
//! ```sh
//! cargo run --release -p aerobat-sim --example step_drift -- quasi-static
//! ```

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use aerobat_core::Controller;
use aerobat_plant::IdealQuadrotor;

// The continuous-time loop of the shared scenario is not timed here.
#[allow(dead_code)]
#[path = "../benches/support/scenario.rs"]
mod scenario;

use scenario::{SampledLoop, circle, dynamic, quasi_static};

const STEPS_PER_CHUNK: u32 = 100_000;

/// Prints one line per chunk and the spread, in ns per step.
fn probe<C: Controller>(law: C, chunks: u32) {
    let plant = IdealQuadrotor::reference();
    let reference = circle();
    let mut sampled_loop = SampledLoop::new(&law, &reference);
    let mut per_step = Vec::with_capacity(chunks as usize);
    for chunk in 0..chunks {
        let start = Instant::now();
        for _ in 0..STEPS_PER_CHUNK {
            sampled_loop.step(&plant, &law, &reference);
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(STEPS_PER_CHUNK);
        println!("chunk {chunk:3}: {ns:6.1} ns/step");
        per_step.push(ns);
    }
    black_box(&sampled_loop);
    per_step.sort_by(f64::total_cmp);
    if let (Some(fastest), Some(slowest)) = (per_step.first(), per_step.last()) {
        let median = per_step[per_step.len() / 2];
        println!("fastest {fastest:.1} · median {median:.1} · slowest {slowest:.1} ns/step");
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: step_drift <dynamic|quasi-static> [chunks of 100 000 steps]";
    let Some(law) = args.get(1) else {
        eprintln!("{usage}");
        return ExitCode::FAILURE;
    };
    let chunks = match args.get(2).map(|s| s.parse::<u32>()) {
        None => 40,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("{usage}\n[chunks] must be a positive whole number");
            return ExitCode::FAILURE;
        }
    };
    match law.as_str() {
        "dynamic" => probe(dynamic(), chunks),
        "quasi-static" => probe(quasi_static(), chunks),
        other => {
            eprintln!("{usage}\nunknown law {other:?}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
