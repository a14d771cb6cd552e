//! The closed-loop scenario shared by the `sim` bench and the `instruction_count` example, so
//! the wall-clock rows and the instruction counts measure the same loop: the reference vehicle
//! (0.8 kg, "+" layout, unlimited rotors) tracking a horizontal circle of radius 1 m at 0.2 Hz
//! about (0, 0, 1) m with a fixed heading, from rest at the circle's first point (the RotorPy
//! scenario of docs/peer/rotorpy_flight.py), and the bare sampled-data step.

use aerobat_control::{DynamicFeedback, DynamicGains, QuasiStaticFeedback, QuasiStaticGains};
use aerobat_core::{
    Controller, Plant, Reference, ReferenceOrder, ReferenceSample, RigidBodyState, standard_gravity,
};
use aerobat_flat::{Circle, FlatReference, Heading};
use aerobat_plant::Quadrotor;
use aerobat_sim::Integrator;
use nalgebra::Vector3;

/// Integration step and control period, s.
pub const DT: f64 = 1e-3;

/// The reference of the scenario (matches RotorPy's `ThreeDCircularTraj` radius 1 m, 0.2 Hz).
pub fn circle() -> FlatReference<Circle> {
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

/// At rest at the circle's first point (so the loop starts with a 1.26 m/s velocity error).
pub fn start() -> RigidBodyState {
    RigidBodyState::at_rest(Vector3::new(1.0, 0.0, 1.0))
}

/// The dynamic feedback for the reference vehicle, default gains.
pub fn dynamic() -> DynamicFeedback {
    DynamicFeedback::new(
        *Quadrotor::reference().params().rigid_body(),
        DynamicGains::default(),
    )
}

/// The quasi-static feedback for the reference vehicle, default gains.
pub fn quasi_static() -> QuasiStaticFeedback {
    QuasiStaticFeedback::new(
        *Quadrotor::reference().params().rigid_body(),
        QuasiStaticGains::default(),
    )
}

/// The bare sampled-data loop of `sim/step_sampled/<law>`: per step one reference sample (into
/// one buffer, at the law's order, as `Simulation` samples), one evaluation and one RKMK4 step
/// of the plant under the held wrench. The state advances along the flight.
pub struct SampledLoop<C: Controller> {
    order: ReferenceOrder,
    t: f64,
    x: RigidBodyState,
    z: C::State,
    r: ReferenceSample,
}

impl<C: Controller> SampledLoop<C> {
    /// At t = 0 from [`start`].
    pub fn new(law: &C, reference: &impl Reference) -> Self {
        let x = start();
        let r = reference.sample(0.0).expect("regular reference");
        Self {
            order: law.reference_order(),
            t: 0.0,
            z: law.initial_state(0.0, &x, &r),
            x,
            r,
        }
    }

    /// One step of length [`DT`].
    #[inline(always)]
    pub fn step(&mut self, plant: &Quadrotor, law: &C, reference: &impl Reference) {
        reference
            .sample_into(self.t, self.order, &mut self.r)
            .expect("regular reference");
        let out = law
            .evaluate(self.t, &plant.rigid_body(&self.x), &self.z, &self.r)
            .expect("regular evaluation");
        self.x = Integrator::Rk4.step_held(plant, &self.x, self.t, DT, &out.wrench);
        self.z = law.advance_held(&self.z, &out, DT);
        self.t += DT;
    }
}
