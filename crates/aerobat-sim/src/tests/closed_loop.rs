//! Continuous-time closed-loop tests: convergence order of whole closed-loop runs (against a
//! closed form and against a dt/16 reference run), the designed error dynamics of a dynamic
//! controller reproduced exactly, orthonormality over 10⁶ steps, and the time grid of the trace.

use aerobat_core::RigidBodyState;
use approx::assert_relative_eq;
use nalgebra::{Matrix4, Vector2, Vector3, Vector4};

use super::slopes;
use super::systems::{
    ChainController, Circle, GeometricPd, TestPlant, ZeroWrench, distance, hover_at,
    perturbed_start,
};
use crate::{Integrator, SimConfig, SimError, Simulation, TraceRow, TraceSink};

fn final_state(sim_config: SimConfig, x0: RigidBodyState) -> RigidBodyState {
    let plant = TestPlant::quad(0.8);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        circle(),
        x0,
        sim_config,
    )
    .expect("valid config");
    let report = sim.run(&mut ());
    assert!(report.is_completed(), "{:?}", report.result);
    report.final_rigid_body
}

fn circle() -> Circle {
    Circle {
        radius: 0.5,
        rate: 1.5,
        height: 1.0,
    }
}

/// Vertical PD from 0.5 m above the reference: d(t) = 3d₀e^{−2t} − 2d₀e^{−3t}.
fn vertical_error(integrator: Integrator, dt: f64) -> f64 {
    let plant = TestPlant::quad(0.8);
    let x0 = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.5));
    let config = SimConfig::new(dt, 2.0).with_integrator(integrator);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        hover_at(1.0),
        x0,
        config,
    )
    .expect("valid config");
    let report = sim.run(&mut ());
    assert!(report.is_completed());
    let exact = 3.0 * 0.5 * (-4.0_f64).exp() - 2.0 * 0.5 * (-6.0_f64).exp();
    (report.final_rigid_body.position_world.z - 1.0 - exact).abs()
}

#[test]
fn closed_loop_rk4_and_euler_orders_against_the_closed_form() {
    let rk4: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
        .iter()
        .map(|&dt| vertical_error(Integrator::Rk4, dt))
        .collect();
    let euler: Vec<f64> = [0.01, 0.005, 0.0025, 0.00125]
        .iter()
        .map(|&dt| vertical_error(Integrator::Euler, dt))
        .collect();
    println!(
        "vertical closed loop: rk4 {rk4:?} slopes {:?}; euler {euler:?} slopes {:?}",
        slopes(&rk4),
        slopes(&euler)
    );
    for s in slopes(&rk4) {
        assert!((s - 4.0).abs() < 0.3, "rk4 slope {s}");
    }
    for s in slopes(&euler) {
        assert!((s - 1.0).abs() < 0.1, "euler slope {s}");
    }
}

#[test]
fn closed_loop_3d_tracking_orders_against_a_dt_over_16_reference() {
    let x0 = perturbed_start();
    let rk4_steps = [0.02, 0.01, 0.005, 0.0025];
    let reference = final_state(SimConfig::new(rk4_steps[3] / 16.0, 2.0), x0);
    let rk4: Vec<f64> = rk4_steps
        .iter()
        .map(|&dt| distance(&final_state(SimConfig::new(dt, 2.0), x0), &reference))
        .collect();
    let euler_steps = [0.004, 0.002, 0.001, 0.0005];
    let euler: Vec<f64> = euler_steps
        .iter()
        .map(|&dt| {
            let config = SimConfig::new(dt, 2.0).with_integrator(Integrator::Euler);
            distance(&final_state(config, x0), &reference)
        })
        .collect();
    println!(
        "3-D closed loop: rk4 {rk4:?} slopes {:?}; euler {euler:?} slopes {:?}",
        slopes(&rk4),
        slopes(&euler)
    );
    for s in slopes(&rk4) {
        assert!((s - 4.0).abs() < 0.3, "rk4 slope {s}");
    }
    for s in slopes(&euler) {
        assert!((s - 1.0).abs() < 0.15, "euler slope {s}");
    }
}

#[test]
fn dynamic_controller_error_follows_its_designed_linear_ode() {
    // Controller state ξ integrated together with the plant: e⁗ + 10e‴ + 35ë + 50ė + 24e = 0,
    // e(t) = Σ cᵢ e^{−i t} with cᵢ from (e, ė, ë, e‴)(0) = (0.4, −0.3, ξ₁ − g, ξ₂).
    let plant = TestPlant::quad(0.8);
    let controller = ChainController {
        mass: 0.8,
        gains: ChainController::POLES_1234,
        jerk_rate: 0.0,
        exact_hold: true,
    };
    let x0 = RigidBodyState {
        velocity_world: Vector3::new(0.0, 0.0, -0.3),
        ..RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.4))
    };
    let xi0 = Vector2::new(9.81 + 0.5, -1.0);
    let sim = Simulation::new(
        plant,
        controller,
        hover_at(1.0),
        x0,
        SimConfig::new(0.005, 4.0),
    )
    .expect("valid config")
    .with_controller_state(xi0);
    let (trace, report) = sim.run_collect();
    assert!(report.is_completed());
    let vandermonde = Matrix4::from_fn(|row, col| (-(col as f64 + 1.0)).powi(row as i32));
    let c = vandermonde
        .lu()
        .solve(&Vector4::new(0.4, -0.3, 0.5, -1.0))
        .expect("distinct poles");
    let mut worst: f64 = 0.0;
    for row in &trace {
        let exact: f64 = (0..4)
            .map(|i| c[i] * (-(i as f64 + 1.0) * row.t).exp())
            .sum();
        worst = worst.max((row.position_error_world.z - exact).abs());
    }
    println!("dynamic feedback: max |e − e_designed| = {worst:e}");
    assert!(worst < 1e-9, "{worst}");
    // The thrust column is m·ξ₁, so it starts at the given controller state, not the default.
    assert_relative_eq!(trace[0].wrench_cmd.thrust, 0.8 * 10.31, epsilon = 1e-12);
}

/// Tracks the largest ‖RᵀR − I‖ over every row it sees.
#[derive(Default)]
struct OrthonormalityProbe {
    rows: usize,
    worst: f64,
}

impl TraceSink for OrthonormalityProbe {
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        let r = row.rigid_body.world_from_body.matrix();
        self.worst = self
            .worst
            .max((r.transpose() * r - nalgebra::Matrix3::identity()).amax());
        self.rows += 1;
        Ok(())
    }
}

#[test]
fn rotation_stays_orthonormal_over_a_million_steps() {
    let plant = TestPlant::torque_free([1.0, 2.0, 2.5]);
    let x0 = RigidBodyState {
        omega_body: Vector3::new(0.3, 6.0, 0.4),
        ..RigidBodyState::at_rest(Vector3::zeros())
    };
    let config = SimConfig::new(1e-3, 1000.0);
    assert_eq!(config.steps().expect("valid"), 1_000_000);
    let sim = Simulation::new(plant, ZeroWrench, hover_at(0.0), x0, config).expect("valid config");
    let mut probe = OrthonormalityProbe::default();
    let report = sim.run(&mut probe);
    assert!(report.is_completed());
    assert_eq!((report.steps, probe.rows), (1_000_000, 1_000_001));
    println!("max |RᵀR − I| over 10⁶ steps: {:e}", probe.worst);
    assert!(probe.worst < 1e-12, "{}", probe.worst);
}

#[test]
fn rows_lie_on_the_time_grid_and_the_last_step_is_shortened() {
    let plant = TestPlant::quad(0.8);
    let config = SimConfig::new(0.1, 0.95).with_t0(2.0);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        circle(),
        perturbed_start(),
        config,
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    assert!(report.is_completed());
    assert_eq!(trace.len(), 11);
    for (k, row) in trace.iter().take(10).enumerate() {
        assert_eq!(row.t, 2.0 + k as f64 * 0.1);
    }
    assert_eq!(trace[10].t, 2.95);
    assert_eq!(report.t_end, 2.95);
    assert_eq!(trace[0].rigid_body, perturbed_start());
    assert_eq!(report.final_rigid_body, trace[10].rigid_body);
    // A zero-length run records its initial row only.
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        circle(),
        perturbed_start(),
        SimConfig::new(0.1, 0.0),
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    assert_eq!(
        (trace.len(), report.steps, report.is_completed()),
        (1, 0, true)
    );
}

#[test]
fn trace_angles_are_the_true_attitude_error_and_match_the_controller_diagnostics() {
    let plant = TestPlant::quad(0.8);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        circle(),
        perturbed_start(),
        SimConfig::new(0.01, 1.0),
    )
    .expect("valid config");
    let (trace, _) = sim.run_collect();
    for row in &trace {
        let d = row.world_from_reference.inverse() * row.rigid_body.world_from_body;
        // α = ∠(R_R e_z, R e_z) independently of the decomposition.
        let tilt = (row.world_from_reference * Vector3::z())
            .angle(&(row.rigid_body.world_from_body * Vector3::z()));
        assert_relative_eq!(row.tilt_angle, tilt, epsilon = 1e-7);
        // D = P·Rz(δ): rebuilding D from the trace's δ and the tilt reproduces it.
        let tt = aerobat_so3::TiltTwist::from_rotation(&d).expect("far from antipodal");
        let rebuilt = tt.tilt() * aerobat_so3::rot_z(row.twist_angle);
        assert_relative_eq!(rebuilt, d, epsilon = 1e-12);
        assert_relative_eq!(row.tilt_angle, row.diagnostics.tilt_angle, epsilon = 1e-15);
        // The trace's α is the one tilt-angle function's, bit for bit.
        assert_eq!(row.tilt_angle, aerobat_so3::tilt_angle(&d));
        assert_relative_eq!(
            row.twist_angle,
            row.diagnostics.twist_angle,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            row.position_error_reference,
            row.diagnostics.position_error_reference,
            epsilon = 1e-15
        );
    }
}

/// A reference that counts the orders it is asked for (index 0: snap, 1: full) and answers
/// with exactly the order asked.
struct OrderSpy {
    inner: Circle,
    asked: std::cell::Cell<[usize; 2]>,
}

impl aerobat_core::Reference for OrderSpy {
    fn sample_into(
        &self,
        t: f64,
        order: aerobat_core::ReferenceOrder,
        out: &mut aerobat_core::ReferenceSample,
    ) -> Result<(), aerobat_core::ReferenceError> {
        let mut asked = self.asked.get();
        asked[usize::from(order == aerobat_core::ReferenceOrder::Full)] += 1;
        self.asked.set(asked);
        self.inner.sample_into(t, order, out)?;
        out.order = order;
        Ok(())
    }
}

/// [`GeometricPd`] reads no more than r̈_R, so it may say `Snap`; it checks it is given that.
struct SnapPd(GeometricPd);

impl aerobat_core::Controller for SnapPd {
    type State = ();
    fn initial_state(&self, _: f64, _: &RigidBodyState, _: &aerobat_core::ReferenceSample) {}
    fn reference_order(&self) -> aerobat_core::ReferenceOrder {
        aerobat_core::ReferenceOrder::Snap
    }
    fn evaluate(
        &self,
        t: f64,
        x: &RigidBodyState,
        z: &(),
        r: &aerobat_core::ReferenceSample,
    ) -> Result<aerobat_core::ControlOutput<()>, aerobat_core::ControlError> {
        assert_eq!(r.order, aerobat_core::ReferenceOrder::Snap);
        self.0.evaluate(t, x, z, r)
    }
}

/// The simulator samples the reference to the controller's `reference_order` (through the
/// `&R` blanket impl): in continuous time twice a step (the midpoint stages share t + h/2, the
/// last stage is the next step's first; the start's sample is the first row's), sampled once a
/// step (the start's sample again serving t0).
#[test]
fn the_reference_is_sampled_to_the_controllers_order() {
    let plant = TestPlant::quad(0.8);
    let x0 = RigidBodyState::at_rest(Vector3::new(0.5, 0.0, 1.0));
    for config in [
        SimConfig::new(1e-3, 0.1),
        SimConfig::new(1e-3, 0.1).with_control_period(1e-3),
    ] {
        let continuous = config.control_period.is_none();
        // 100 steps; the start samples t0.
        let expected = if continuous { 1 + 2 * 100 } else { 1 + 100 };
        let spy = OrderSpy {
            inner: circle(),
            asked: std::cell::Cell::new([0, 0]),
        };
        let full = Simulation::new(plant, GeometricPd::new(plant.params), &spy, x0, config)
            .expect("valid")
            .run(&mut ());
        assert!(full.is_completed(), "{:?}", full.result);
        assert_eq!(spy.asked.get(), [0, expected], "continuous: {continuous}");
        spy.asked.set([0, 0]);
        let snap = Simulation::new(
            plant,
            SnapPd(GeometricPd::new(plant.params)),
            &spy,
            x0,
            config,
        )
        .expect("valid")
        .run(&mut ());
        assert!(snap.is_completed(), "{:?}", snap.result);
        assert_eq!(spy.asked.get(), [expected, 0], "continuous: {continuous}");
        // Same law, same samples below r⁽³⁾: the same flight.
        assert_eq!(snap.final_rigid_body, full.final_rigid_body);
    }
}
