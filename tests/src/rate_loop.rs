//! A tracking law flown through its rate-loop output and a first-order inner rate loop:
//! [`RateLoop`] wraps a `Controller` the way firmware with a body-rate controller uses it. The
//! law's wrench becomes the rate command (thrust, ω_cmd, ω̇) of `aerobat_control::RateCommand`,
//! with ω_cmd the law's own integral of its ω̇ (a controller state, started at the measured ω);
//! the inner loop is modelled as closed, first order with time constant τ between command and
//! body rates, ω̇ = (ω_cmd − ω)/τ, plus ω̇_cmd when the firmware uses the feed-forward. It
//! commands the torque Θ·ω̇ + ω × Θω that realizes this on the rigid body (the law's model Θ,
//! which is the plant's here), so the standard simulator and the ideal plant fly it.
//!
//! With the feed-forward and ω_cmd(0) = ω(0), ω − ω_cmd obeys ė = −e/τ from 0: the body rates
//! are the law's own and the closed loop is the designed ODE again (to integrator precision,
//! whatever τ). Without it the lag perturbs the designed dynamics, to first order by τ·ω̇.
//!
//! For continuous-time loops (the law and the inner loop at every integrator stage): its
//! `advance_held` is the default Euler step, not the law's exact zero-order-hold update.

use aerobat_control::RateCommand;
use aerobat_core::{
    ControlError, ControlOutput, Controller, IntegralReport, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity, Wrench,
};
use nalgebra::Vector3;

/// A law flown through its rate command and a first-order rate loop (module documentation).
#[derive(Debug, Clone, Copy)]
pub struct RateLoop<C> {
    /// The tracking law.
    pub law: C,
    /// The law's model (m, Θ): the rate command's ω̇ and the inner loop's torque use it.
    pub params: RigidBodyParams,
    /// τ of the inner loop, s.
    pub time_constant: f64,
    /// Whether the inner loop adds the law's ω̇ as feed-forward.
    pub feed_forward: bool,
}

impl<C: Controller> Controller for RateLoop<C> {
    /// The law's state and ω_cmd (body, rad/s).
    type State = (C::State, Vector3<f64>);

    fn initial_state(&self, t: f64, x: &RigidBodyState, r: &ReferenceSample) -> Self::State {
        (self.law.initial_state(t, x, r), x.omega_body)
    }
    fn reference_order(&self) -> ReferenceOrder {
        self.law.reference_order()
    }
    fn signed_singular_set(&self) -> Option<Singularity> {
        self.law.signed_singular_set()
    }
    fn integral_report(&self, z: &Self::State) -> Option<IntegralReport> {
        self.law.integral_report(&z.0)
    }
    fn evaluate(
        &self,
        t: f64,
        x: &RigidBodyState,
        z: &Self::State,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<Self::State>, ControlError> {
        let (law_state, omega_command) = z;
        let out = self.law.evaluate(t, x, law_state, r)?;
        let command = RateCommand::from_wrench(&self.params, x, &out.wrench, omega_command);
        let omega = &x.omega_body;
        let mut omega_dot = (command.omega_body - omega) / self.time_constant;
        if self.feed_forward {
            omega_dot += command.omega_dot_body;
        }
        let torque =
            self.params.inertia_times(&omega_dot) + omega.cross(&self.params.inertia_times(omega));
        Ok(ControlOutput {
            wrench: Wrench::new(command.thrust, torque),
            state_derivative: (out.state_derivative, command.omega_dot_body),
            diagnostics: out.diagnostics,
        })
    }
}
