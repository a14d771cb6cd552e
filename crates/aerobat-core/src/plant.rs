//! The plant seam: a vehicle model with its own state (the rigid body, plus e.g. rotor forces
//! when motors lag) that turns a commanded wrench into a state derivative, and reports what its
//! actuators actually applied.

use crate::rigid_body::{RigidBodyState, Wrench};
use crate::state::State;

/// What the actuators actually apply for a commanded wrench: the applied wrench, the four rotor
/// forces, and how far saturation cut the command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Actuation {
    /// The wrench the rotors produce (equal to the command when nothing saturates and motors
    /// do not lag).
    pub wrench: Wrench,
    /// Rotor forces F₁…F₄, N (numbering of docs/conventions.md).
    pub rotor_forces: [f64; 4],
    /// The largest amount by which a rotor force of the unconstrained allocation lay outside
    /// its limits, N; 0 when nothing saturated.
    pub saturation: f64,
}

impl Actuation {
    /// `true` when a rotor limit cut the command.
    #[must_use]
    pub fn is_saturated(&self) -> bool {
        self.saturation > 0.0
    }
}

/// A vehicle model Σ: systems are immutable (`&self`); the simulator owns the state.
pub trait Plant {
    /// The plant's state (at least the rigid body).
    type State: State;
    /// The plant state for a rigid-body state, with actuator states (if any) at equilibrium
    /// with `wrench_cmd`.
    fn initial_state(&self, rigid_body: &RigidBodyState, wrench_cmd: &Wrench) -> Self::State;
    /// ẋ at time `t` (s) under the commanded wrench. Must not allocate or panic.
    fn derivative(
        &self,
        t: f64,
        x: &Self::State,
        wrench_cmd: &Wrench,
    ) -> <Self::State as State>::Tangent;
    /// Whether [`Plant::nominal_derivative`] is [`Plant::derivative`] in this plant's current
    /// configuration (default `false`).
    fn has_nominal_derivative(&self) -> bool {
        false
    }
    /// A branch-free form of [`Plant::derivative`], equal to it (bit for bit) wherever
    /// [`Plant::has_nominal_derivative`] holds: for the quadrotor, the paper's Σ without rotor
    /// limits, drag or hooks. An integrator that inlines the derivative into its stages checks
    /// once per step and then inlines this (the default forwards to `derivative`).
    fn nominal_derivative(
        &self,
        t: f64,
        x: &Self::State,
        wrench_cmd: &Wrench,
    ) -> <Self::State as State>::Tangent {
        self.derivative(t, x, wrench_cmd)
    }
    /// The rigid-body part of the state (what full-state feedback measures), borrowed: the
    /// simulator reads it at every evaluation, and a 144-byte copy is an out-of-line `memcpy`
    /// call on x86-64.
    fn rigid_body<'a>(&self, x: &'a Self::State) -> &'a RigidBodyState;
    /// What the actuators apply at state `x` for the commanded wrench.
    fn actuation(&self, t: f64, x: &Self::State, wrench_cmd: &Wrench) -> Actuation;
}

/// A shared reference to a plant is a plant (so several simulations can borrow one).
impl<P: Plant + ?Sized> Plant for &P {
    type State = P::State;
    fn initial_state(&self, rigid_body: &RigidBodyState, wrench_cmd: &Wrench) -> Self::State {
        (**self).initial_state(rigid_body, wrench_cmd)
    }
    #[inline(always)]
    fn derivative(
        &self,
        t: f64,
        x: &Self::State,
        wrench_cmd: &Wrench,
    ) -> <Self::State as State>::Tangent {
        (**self).derivative(t, x, wrench_cmd)
    }
    #[inline(always)]
    fn has_nominal_derivative(&self) -> bool {
        (**self).has_nominal_derivative()
    }
    #[inline(always)]
    fn nominal_derivative(
        &self,
        t: f64,
        x: &Self::State,
        wrench_cmd: &Wrench,
    ) -> <Self::State as State>::Tangent {
        (**self).nominal_derivative(t, x, wrench_cmd)
    }
    #[inline(always)]
    fn rigid_body<'a>(&self, x: &'a Self::State) -> &'a RigidBodyState {
        (**self).rigid_body(x)
    }
    fn actuation(&self, t: f64, x: &Self::State, wrench_cmd: &Wrench) -> Actuation {
        (**self).actuation(t, x, wrench_cmd)
    }
}
