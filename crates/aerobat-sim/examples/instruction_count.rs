//! A deterministic cost probe for the closed loop, for use under valgrind where wall-clock
//! benchmarks are too noisy to compare two builds: `instruction_count <law> <loop> <steps>` flies
//! the `sim` bench's scenario (reference vehicle, 1 m circle at 0.2 Hz, fixed heading, from rest)
//! with `<law>` = `dynamic` | `quasi-static` for `<steps>` steps of 1 ms, either as the bench's
//! bare sampled-data step (`step`: reference sample, one evaluation, RKMK4) or as a full
//! sampled-data `Simulation` (`flight`, `()` sink). The instructions per step are the difference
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

use aerobat_control::{DynamicFeedback, DynamicGains, QuasiStaticFeedback, QuasiStaticGains};
use aerobat_core::{Controller, Plant, Reference, RigidBodyState, standard_gravity};
use aerobat_flat::{Circle, FlatReference, Heading};
use aerobat_plant::Quadrotor;
use aerobat_sim::{SimConfig, Simulation, rk4_step};
use nalgebra::Vector3;

const DT: f64 = 1e-3;

fn circle() -> FlatReference<Circle> {
    let speed = 2.0 * std::f64::consts::PI * 0.2;
    FlatReference::new(
        Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, speed).expect("valid circle"),
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        standard_gravity(),
    )
    .expect("a horizontal circle with a fixed heading is a valid flat reference")
}

fn fly<C: Controller + Clone>(law: C, whole_simulation: bool, steps: u32) {
    let plant = Quadrotor::reference();
    let start = RigidBodyState::at_rest(Vector3::new(1.0, 0.0, 1.0));
    let reference = circle();
    if whole_simulation {
        let config = SimConfig::new(DT, f64::from(steps) * DT).with_control_period(DT);
        let sim = Simulation::new(plant, law, reference, start, config).expect("valid simulation");
        black_box(sim.run(&mut ()));
        return;
    }
    // The `sim/step_sampled/<law>` bench body.
    let order = law.reference_order();
    let mut r = reference.sample(0.0).expect("regular reference");
    let mut z = law.initial_state(0.0, &start, &r);
    let (mut t, mut x) = (0.0, start);
    for _ in 0..steps {
        reference
            .sample_into(t, order, &mut r)
            .expect("regular reference");
        let out = law
            .evaluate(t, &plant.rigid_body(&x), &z, &r)
            .expect("regular evaluation");
        x = rk4_step(&x, t, DT, |ts, s| {
            Ok::<_, ()>(plant.derivative(ts, s, &out.wrench))
        })
        .expect("infallible");
        z = law.advance_held(&z, &out, DT);
        t += DT;
    }
    black_box(x);
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: instruction_count <dynamic|quasi-static> <step|flight> <steps>";
    let (Some(law), Some(kind), Some(steps)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!("{usage}");
        return ExitCode::FAILURE;
    };
    let Ok(steps) = steps.parse::<u32>() else {
        eprintln!("{usage}\n<steps> must be a whole number, got {steps:?}");
        return ExitCode::FAILURE;
    };
    let whole_simulation = match kind.as_str() {
        "step" => false,
        "flight" => true,
        other => {
            eprintln!("{usage}\nunknown loop {other:?}");
            return ExitCode::FAILURE;
        }
    };
    let params = *Quadrotor::reference().params().rigid_body();
    match law.as_str() {
        "dynamic" => fly(
            DynamicFeedback::new(params, DynamicGains::default()),
            whole_simulation,
            steps,
        ),
        "quasi-static" => fly(
            QuasiStaticFeedback::new(params, QuasiStaticGains::default()),
            whole_simulation,
            steps,
        ),
        other => {
            eprintln!("{usage}\nunknown law {other:?}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
