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
pub use config::{NoiseConfig, SimConfig};
pub use error::SimError;
pub use integrator::{Integrator, euler_step, rk4_step};
pub use metrics::{Metrics, MetricsAccumulator};
pub use simulation::{RunReport, Simulation};
pub use trace::{CsvTraceWriter, Decimate, TraceRow, TraceSink};

#[cfg(test)]
mod tests;
