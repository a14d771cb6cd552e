//! A first program: plan a trajectory, design the dynamic moving-frame feedback, fly the
//! reference quadrotor under a 500 Hz sampled-data loop (zero-order hold), write the trace CSV
//! and check the tracking error. `cargo run -p aerobat --example plan_and_fly`.

use aerobat::control::{DynamicFeedback, DynamicGains, Pole};
use aerobat::flat::{Circle, FlatReference, Heading};
use aerobat::nalgebra::Vector3;
use aerobat::plant::Quadrotor;
use aerobat::sim::{CsvTraceWriter, SimConfig, Simulation};
use aerobat::{Reference, RigidBodyState, standard_gravity};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 1. Plan: a horizontal circle of radius 1 m at 1 m height, flown with the velocity heading.
    let circle = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, 2.0)?;
    let reference = FlatReference::new(circle, Heading::Velocity, standard_gravity())?;
    // 2. Control: the dynamic feedback with every pole at -2 rad/s, for the vehicle's own model.
    let plant = Quadrotor::reference();
    let gains = DynamicGains::from_poles(&[Pole::Real(-2.0); 4], &[Pole::Real(-2.0); 2])?;
    let controller = DynamicFeedback::new(*plant.params().rigid_body(), gains);
    // 3. Start 0.3 m beside the reference, with its velocity and attitude.
    let mut start = RigidBodyState::on_reference(&reference.sample(0.0)?);
    start.position_world += Vector3::new(0.3, 0.0, 0.0);
    // 4. Simulate 8 s: RK4 at 1 kHz, the controller sampled at 500 Hz.
    let config = SimConfig::new(1e-3, 8.0).with_control_period(2e-3);
    let sim = Simulation::new(plant, controller, reference, start, config)?;
    let path = std::env::temp_dir().join("aerobat-plan-and-fly.csv");
    let mut trace = CsvTraceWriter::new(std::io::BufWriter::new(std::fs::File::create(&path)?))?;
    let report = sim.run(&mut trace);
    report.result.clone()?;
    // 5. The position error decays as the poles say: e^{-2t} with a polynomial factor.
    let metrics = report.metrics.expect("a completed run has metrics");
    println!(
        "{} steps, max error {:.3} m, final error {:.2e} m, trace in {}",
        report.steps,
        metrics.max_position_error,
        metrics.final_position_error,
        path.display()
    );
    assert!(metrics.final_position_error < 1e-3);
    Ok(())
}
