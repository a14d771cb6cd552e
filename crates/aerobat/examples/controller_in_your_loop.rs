//! The controller alone, in a loop of your own at 500 Hz, as flight software would run it: your
//! trajectory generator gives the flat outputs of each tick (here a circle in closed form, with
//! a turning yaw), `FlatOutputs` turns them into the controller's reference sample (no planner,
//! no faer), the law is evaluated, its state advanced, and the commanded wrench allocated to the
//! four rotors. The vehicle is simulated by the plant crate between ticks with the command
//! held. `cargo run -p aerobat --example controller_in_your_loop`.

use aerobat::control::{Controller, DynamicFeedback, DynamicGains, Pole, ReferenceOrder};
use aerobat::flat::FlatOutputs;
use aerobat::nalgebra::Vector3;
use aerobat::plant::{Plant, Quadrotor};
use aerobat::sim::rk4_step;
use aerobat::{RigidBodyState, State, standard_gravity};

/// Your trajectory generator: a circle of radius 1 m at 1 m height, 1 rad/s, to snap, and a
/// yaw turning at 0.2 rad/s.
fn flat_outputs(t: f64) -> FlatOutputs {
    let (s, c) = t.sin_cos();
    let position = [
        Vector3::new(c, s, 1.0),
        Vector3::new(-s, c, 0.0),
        Vector3::new(-c, -s, 0.0),
        Vector3::new(s, -c, 0.0),
        Vector3::new(c, s, 0.0),
    ];
    FlatOutputs::snap(t, position, [0.2 * t, 0.2, 0.0])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gravity = standard_gravity();
    let plant = Quadrotor::reference();
    let gains = DynamicGains::from_poles(&[Pole::Real(-3.0); 4], &[Pole::Real(-3.0); 2])?;
    let law = DynamicFeedback::new(*plant.params().rigid_body(), gains);
    // The dynamic feedback reads the reference to snap: the flat outputs above are enough.
    assert_eq!(law.reference_order(), ReferenceOrder::Snap);

    let dt = 1.0 / 500.0;
    let first = flat_outputs(0.0).to_sample(&gravity)?;
    // Start on the reference, 0.2 m too low.
    let mut x = RigidBodyState::on_reference(&first);
    x.position_world.z -= 0.2;
    let mut z = law.initial_state(0.0, &x, &first);
    let mut worst_late_error: f64 = 0.0;
    for tick in 0..5000 {
        let t = tick as f64 * dt;
        let reference = flat_outputs(t).to_sample(&gravity)?;
        // Evaluate the law on the measured state.
        let out = law.evaluate(t, &x, &z, &reference)?;
        let error = (x.position_world - reference.position()).norm();
        // Advance the controller state ξ = (f/m, ḟ/m) over the tick (explicit Euler: the law's
        // state is the thrust and its rate, a double integrator of the commanded ξ̈).
        z = z.retract(&out.state_derivative, dt);
        // Allocate the commanded wrench to the rotors (limits and saturation policy of the
        // vehicle); this is what the motors would be sent.
        let mix = plant.mix(&out.wrench);
        let rotor_forces = mix.actuation.rotor_forces;
        // The vehicle, simulated over the tick with the command held.
        x = rk4_step(&x, t, dt, |s, xs| {
            Ok::<_, std::convert::Infallible>(plant.derivative(s, xs, &out.wrench))
        })?;
        if t > 6.0 {
            worst_late_error = worst_late_error.max(error);
        }
        if tick % 1000 == 0 {
            println!("t = {t:4.1} s  error {error:.2e} m  rotor forces {rotor_forces:.3?} N");
        }
    }
    println!("largest error after 6 s: {worst_late_error:.2e} m");
    assert!(worst_late_error < 1e-4);
    Ok(())
}
