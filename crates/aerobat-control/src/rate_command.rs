//! The rate-loop output of a law: collective thrust, a body-rate setpoint ω_cmd and the
//! angular-acceleration feed-forward ω̇, for an inner loop that takes (f, ω_cmd) instead of a
//! torque. ω̇ is the law's own command, recovered from its torque by inverting (15),
//! ω̇ = Θ⁻¹(τ − ω × Θω) with the law's model Θ and the measured ω; ω_cmd is the law's integral of
//! that ω̇ ([`RateCommand::advance_held`]), started at the measured rate, so that a rate loop
//! that tracks ω_cmd perfectly flies the law unchanged.

use aerobat_core::{Real, RigidBodyParamsOf, RigidBodyStateOf, WrenchOf};
use nalgebra::Vector3;

/// One rate-loop command: what an inner rate loop needs from the tracking law, in the law's
/// scalar `T` ([`RateCommand`] is the `f64` one).
///
/// # Example
/// ```
/// use aerobat_control::RateCommand;
/// use aerobat_core::{RigidBodyParams, RigidBodyState, Wrench};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let x = RigidBodyState::at_rest(Vector3::zeros());
/// // At rest τ = Θω̇: a torque of 0.01 N·m about x is ω̇ₓ = 2 rad/s².
/// let wrench = Wrench::new(7.848, Vector3::new(0.01, 0.0, 0.0));
/// let c = RateCommand::from_wrench(&params, &x, &wrench, &Vector3::zeros());
/// assert_relative_eq!(c.omega_dot_body, Vector3::new(2.0, 0.0, 0.0), epsilon = 1e-12);
/// assert_eq!(c.advance_held(0.5), Vector3::new(1.0, 0.0, 0.0));
/// # Ok::<(), aerobat_core::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateCommandOf<T: Real> {
    /// Collective thrust, N.
    pub thrust: T,
    /// The body-rate setpoint ω_cmd, body coordinates, rad/s.
    pub omega_body: Vector3<T>,
    /// The feed-forward ω̇ (the law's commanded angular acceleration), body coordinates,
    /// rad/s².
    pub omega_dot_body: Vector3<T>,
}

/// The rate-loop command in `f64`.
pub type RateCommand = RateCommandOf<f64>;

impl<T: Real> RateCommandOf<T> {
    /// The rate command of a law's `wrench` at the measured state `x`, with the setpoint
    /// `omega_command_body` the law has integrated so far (rad/s, body coordinates); `params`
    /// is the law's own model.
    #[must_use]
    pub fn from_wrench(
        params: &RigidBodyParamsOf<T>,
        x: &RigidBodyStateOf<T>,
        wrench: &WrenchOf<T>,
        omega_command_body: &Vector3<T>,
    ) -> Self {
        let omega = &x.omega_body;
        let gyroscopic = omega.cross(&params.inertia_times(omega));
        Self {
            thrust: wrench.thrust,
            omega_body: *omega_command_body,
            omega_dot_body: params.inertia_inverse_times(&(wrench.torque_body - gyroscopic)),
        }
    }

    /// The setpoint one hold interval `h` (s) later: ω_cmd + h·ω̇, the exact integral of the
    /// held ω̇.
    #[must_use]
    pub fn advance_held(&self, h: T) -> Vector3<T> {
        self.omega_body + self.omega_dot_body * h
    }
}
