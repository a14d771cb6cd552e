//! Simulation for aerobat: it integrates anything that implements the seams of `aerobat-core`
//! ([`Plant`], [`Controller`],
//! [`Reference`]) and knows nothing about rotors or flatness.
//!
//! - [`integrator`]: the Lie-group Runge–Kutta–Munthe-Kaas method of order 4 ([`rk4_step`]) and
//!   explicit Euler ([`euler_step`]) for any [`State`].
//! - [`Simulation`]: the continuous-time closed loop (plant and controller state advance as one
//!   state, the controller is evaluated at every RK stage) and the sampled-data closed loop
//!   (zero-order hold, discrete controller update, optional measurement noise and command delay).
//! - [`trace`]: one [`TraceRow`] per step with the columns of the trace CSV, streamed to a
//!   [`TraceSink`] (collect into a `Vec`, write CSV with [`CsvTraceWriter`], decimate with
//!   [`Decimate`], or discard with `()`).
//! - [`metrics`]: error, margin, saturation and effort statistics computed online.
//! - [`campaign`]: seeded, thread-count-independent Monte Carlo campaigns on rayon.
//!
//! Failures never panic: a run stops with a typed [`SimError`] carrying the time and the cause,
//! and the trace up to that instant is kept in the sink.
//!
//! # Example
//! The reference quadrotor under the dynamic feedback, 0.5 m off a hover reference, in the
//! sampled-data loop (RK4 at 1 kHz, controller at 500 Hz): the error decays with the designed
//! poles (all at −1.5 rad/s by default).
//! ```
//! use aerobat_control::{DynamicFeedback, DynamicGains};
//! use aerobat_flat::{FlatReference, Heading, Hover};
//! use aerobat_plant::Quadrotor;
//! use aerobat_sim::nalgebra::Vector3;
//! use aerobat_sim::{Reference, RigidBodyState, SimConfig, Simulation};
//! let plant = Quadrotor::reference();
//! let law = DynamicFeedback::new(*plant.params().rigid_body(), DynamicGains::default());
//! let fixed = Heading::Fixed { direction_world: Vector3::x() };
//! let reference = FlatReference::new(Hover::new(Vector3::new(0.0, 0.0, 1.0)), fixed, aerobat_core::standard_gravity())?;
//! let mut x0 = RigidBodyState::on_reference(&reference.sample(0.0)?);
//! x0.position_world.x += 0.5;
//! let config = SimConfig::new(1e-3, 20.0).with_control_period(2e-3);
//! let (trace, report) = Simulation::new(plant, law, reference, x0, config)?.run_collect();
//! assert!(report.is_completed());
//! let metrics = report.metrics.expect("completed");
//! assert!(metrics.final_position_error < 1e-3 && trace.len() > 1000);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

/// The seams this crate integrates and the core types of its API, re-exported so a user needs no
/// `aerobat-core` dependency of their own.
pub use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, Plant, Reference, ReferenceError,
    ReferenceOrder, ReferenceSample, RigidBodyState, State, Tangent, Wrench,
};
/// nalgebra, re-exported: the vector and matrix types of this crate's API are this version's
/// (write `aerobat_sim::nalgebra::Vector3` and no version of your own can mismatch).
#[doc(no_inline)]
pub use nalgebra;

pub mod campaign;
mod config;
mod error;
pub mod integrator;
pub mod metrics;
pub mod random;
mod simulation;
pub mod trace;

pub use campaign::{Aggregate, Campaign, CampaignReport, Percentiles};
pub use config::{
    DEFAULT_DT, DEFAULT_SETTLING_THRESHOLD, MAX_COMMAND_DELAY_PERIODS, NoiseConfig, SimConfig,
};
pub use error::SimError;
pub use integrator::{Integrator, euler_step, rk4_step};
pub use metrics::{Metrics, MetricsAccumulator};
pub use simulation::{RunReport, Simulation};
pub use trace::{CsvTraceWriter, Decimate, TraceRow, TraceSink};

#[cfg(test)]
mod tests;
