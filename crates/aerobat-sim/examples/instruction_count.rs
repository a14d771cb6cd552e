//! A deterministic cost probe for the closed loop, for use under valgrind where wall-clock
//! benchmarks are too noisy to compare two builds: `instruction_count <law> <loop> <steps>` flies
//! the `sim` bench's scenario (reference vehicle as the paper's Σ, 1 m circle at 0.2 Hz, fixed heading, from rest)
//! with `<law>` = `dynamic` | `quasi-static` (default gains), or their integral variants with
//! the estimator (`dynamic-integral` | `quasi-static-integral`: every pole at −1.5 with the
//! integral on every axis and on δ, estimator `both` at its default poles), for `<steps>` steps
//! of 1 ms, as the bench's bare
//! sampled-data step (`step`: reference sample, one evaluation, RKMK4), as its bare
//! continuous-time step (`continuous`: the law at each of the four stages, two reference samples)
//! or as a full `Simulation`, sampled-data (`flight`) or continuous-time (`continuous-flight`),
//! with the `()` sink. The instructions per step are the difference
//! of two runs divided by the difference of their step counts, which cancels the setup:
//!
//! ```sh
//! cargo build --release -p aerobat-sim --example instruction_count
//! for n in 1000 3000; do
//!   valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
//!     target/release/examples/instruction_count quasi-static step $n 2>&1 | grep 'I *refs'
//! done   # (I(3000) − I(1000)) / 2000 = instructions per step
//! ```

use std::hint::black_box;
use std::process::ExitCode;

use aerobat_control::{
    DEFAULT_POLE, Estimator, EstimatorKind, IntegralDynamicFeedback, IntegralDynamicGains,
    IntegralQuasiStaticFeedback, IntegralQuasiStaticGains, Pole,
};
use aerobat_core::Controller;
use aerobat_plant::IdealQuadrotor;
use aerobat_sim::{SimConfig, Simulation};

#[path = "../benches/support/scenario.rs"]
mod scenario;

use scenario::{ContinuousLoop, DT, SampledLoop, circle, dynamic, quasi_static, start};

/// The dynamic feedback with integral action on every axis and δ and both estimates.
fn dynamic_integral() -> IntegralDynamicFeedback {
    let poles = [Pole::Real(DEFAULT_POLE); 5];
    let gains = IntegralDynamicGains::from_poles(&poles, &poles[..3]).expect("stable poles");
    IntegralDynamicFeedback::new(*IdealQuadrotor::reference().rigid_body(), gains)
        .with_estimator(Estimator::with_default_poles(EstimatorKind::Both))
}

/// The quasi-static feedback with integral action on every axis and δ and both estimates.
fn quasi_static_integral() -> IntegralQuasiStaticFeedback {
    let poles = [Pole::Real(DEFAULT_POLE); 5];
    let gains = IntegralQuasiStaticGains::from_poles(&poles[..3], &poles, &poles[..3])
        .expect("stable poles");
    IntegralQuasiStaticFeedback::new(*IdealQuadrotor::reference().rigid_body(), gains)
        .with_estimator(Estimator::with_default_poles(EstimatorKind::Both))
}

/// Which loop to fly.
#[derive(Clone, Copy)]
enum Kind {
    Step,
    Continuous,
    Flight,
    ContinuousFlight,
}

fn fly<C: Controller + Clone>(law: C, kind: Kind, steps: u32) {
    let plant = IdealQuadrotor::reference();
    let reference = circle();
    match kind {
        Kind::Flight | Kind::ContinuousFlight => {
            let mut config = SimConfig::new(DT, f64::from(steps) * DT);
            if matches!(kind, Kind::Flight) {
                config = config.with_control_period(DT);
            }
            let sim =
                Simulation::new(plant, law, reference, start(), config).expect("valid simulation");
            black_box(sim.run(&mut ()));
        }
        Kind::Step => {
            let mut sampled_loop = SampledLoop::new(&law, &reference);
            for _ in 0..steps {
                sampled_loop.step(&plant, &law, &reference);
            }
            black_box(&sampled_loop);
        }
        Kind::Continuous => {
            let mut continuous_loop = ContinuousLoop::new(&law, &reference);
            for _ in 0..steps {
                continuous_loop.step(&plant, &law, &reference);
            }
            black_box(&continuous_loop);
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: instruction_count <dynamic|quasi-static|dynamic-integral|quasi-static-integral> <step|continuous|flight|continuous-flight> <steps>";
    let (Some(law), Some(kind), Some(steps)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!("{usage}");
        return ExitCode::FAILURE;
    };
    let Ok(steps) = steps.parse::<u32>() else {
        eprintln!("{usage}\n<steps> must be a whole number, got {steps:?}");
        return ExitCode::FAILURE;
    };
    let kind = match kind.as_str() {
        "step" => Kind::Step,
        "continuous" => Kind::Continuous,
        "flight" => Kind::Flight,
        "continuous-flight" => Kind::ContinuousFlight,
        other => {
            eprintln!("{usage}\nunknown loop {other:?}");
            return ExitCode::FAILURE;
        }
    };
    match law.as_str() {
        "dynamic" => fly(dynamic(), kind, steps),
        "quasi-static" => fly(quasi_static(), kind, steps),
        "dynamic-integral" => fly(dynamic_integral(), kind, steps),
        "quasi-static-integral" => fly(quasi_static_integral(), kind, steps),
        other => {
            eprintln!("{usage}\nunknown law {other:?}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
