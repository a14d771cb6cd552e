//! The closed-loop scenario shared by the `sim` bench and the `instruction_count` example, so
//! the wall-clock rows and the instruction counts measure the same loop: the reference vehicle
//! (0.8 kg, "+" layout, unlimited rotors) tracking a horizontal circle of radius 1 m at 0.2 Hz
//! about (0, 0, 1) m with a fixed heading, from rest at the circle's first point (the RotorPy
//! scenario of docs/peer/rotorpy_flight.py), and the bare sampled-data and continuous-time
//! steps.

use aerobat_control::{DynamicFeedback, DynamicGains, QuasiStaticFeedback, QuasiStaticGains};
use aerobat_core::{
    Controller, Plant, Reference, ReferenceOrder, ReferenceSample, RigidBodyState, standard_gravity,
};
use aerobat_flat::{Circle, FlatReference, Heading};
use aerobat_plant::IdealQuadrotor;
use aerobat_sim::{Integrator, rk4_step};
use nalgebra::Vector3;
use std::convert::Infallible;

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
        *IdealQuadrotor::reference().rigid_body(),
        DynamicGains::default(),
    )
}

/// The quasi-static feedback for the reference vehicle, default gains.
pub fn quasi_static() -> QuasiStaticFeedback {
    QuasiStaticFeedback::new(
        *IdealQuadrotor::reference().rigid_body(),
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
    pub fn step(&mut self, plant: &IdealQuadrotor, law: &C, reference: &impl Reference) {
        reference
            .sample_into(self.t, self.order, &mut self.r)
            .expect("regular reference");
        let out = law
            .evaluate(
                self.t,
                &plant.output(self.t, &self.x).rigid_body,
                &self.z,
                &self.r,
            )
            .expect("regular evaluation");
        self.x = Integrator::Rk4.step_held(plant, &self.x, self.t, DT, &out.wrench);
        self.z = law.advance_held(&self.z, &out, DT);
        self.t += DT;
    }
}

/// The bare continuous-time loop of `sim/step_continuous/<law>`: the law at every RKMK4 stage,
/// the reference at every distinct stage time, as `Simulation` samples it (the two midpoint
/// stages share t + h/2 and the last stage is the next step's first, so two samples a step,
/// kept in a two-slot cache by exact time). The state advances along the flight.
pub struct ContinuousLoop<C: Controller> {
    order: ReferenceOrder,
    t: f64,
    state: (RigidBodyState, C::State),
    cache: [(f64, ReferenceSample); 2],
    older: usize,
}

impl<C: Controller> ContinuousLoop<C> {
    /// At t = 0 from [`start`].
    pub fn new(law: &C, reference: &impl Reference) -> Self {
        let order = law.reference_order();
        let x = start();
        let mut r = ReferenceSample::zeroed();
        reference
            .sample_into(0.0, order, &mut r)
            .expect("regular reference");
        Self {
            order,
            t: 0.0,
            state: (x, law.initial_state(0.0, &x, &r)),
            cache: [(0.0, r), (f64::NAN, r)],
            older: 1,
        }
    }

    /// One step of length [`DT`].
    #[inline(always)]
    pub fn step(&mut self, plant: &IdealQuadrotor, law: &C, reference: &impl Reference) {
        let Self {
            order,
            cache,
            older,
            ..
        } = self;
        self.state = rk4_step(&self.state, self.t, DT, |ts, (x, z)| {
            let slot = match cache.iter().position(|(tc, _)| *tc == ts) {
                Some(i) => i,
                None => {
                    let i = *older;
                    reference
                        .sample_into(ts, *order, &mut cache[i].1)
                        .expect("regular reference");
                    cache[i].0 = ts;
                    *older = 1 - i;
                    i
                }
            };
            let out = law
                .evaluate(ts, &plant.output(ts, x).rigid_body, z, &cache[slot].1)
                .expect("regular evaluation");
            Ok::<_, Infallible>((plant.derivative(ts, x, &out.wrench), out.state_derivative))
        })
        .expect("infallible");
        self.t += DT;
    }
}
