//! The plant seam: a vehicle model with its own state (the rigid body, plus e.g. rotor forces
//! when motors lag) that turns a commanded wrench into a state derivative, puts out what a
//! controller measures ([`PlantOutput`]), and reports what its actuators actually applied.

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

/// What a plant puts out at a state: what a controller measures. Today that is the rigid-body
/// state itself (full-state feedback), which is also the truth the simulator records; the type
/// is `#[non_exhaustive]` so that sensor readings (an IMU, a position fix) can be added beside
/// it without breaking plants or callers.
///
/// # Example
/// ```
/// use aerobat_core::{PlantOutput, RigidBodyState};
/// use nalgebra::Vector3;
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
/// assert_eq!(PlantOutput::full_state(x).rigid_body, x);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlantOutput {
    /// The rigid-body state (position, velocity, attitude, body rates).
    pub rigid_body: RigidBodyState,
}

impl PlantOutput {
    /// The output of a plant whose controller measures the whole rigid-body state.
    #[must_use]
    #[inline(always)]
    pub fn full_state(rigid_body: RigidBodyState) -> Self {
        Self { rigid_body }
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
    /// What the plant puts out at time `t` (s) and state `x` (what a controller measures), by
    /// value. Must not allocate or panic.
    fn output(&self, t: f64, x: &Self::State) -> PlantOutput;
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
    fn output(&self, t: f64, x: &Self::State) -> PlantOutput {
        (**self).output(t, x)
    }
    fn actuation(&self, t: f64, x: &Self::State, wrench_cmd: &Wrench) -> Actuation {
        (**self).actuation(t, x, wrench_cmd)
    }
}
