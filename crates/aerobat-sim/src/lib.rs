//! Simulation for aerobat: it integrates anything that implements the seams of `aerobat-core`
//! ([`Plant`](aerobat_core::Plant), [`Controller`](aerobat_core::Controller),
//! [`Reference`](aerobat_core::Reference)) and knows nothing about rotors or flatness.
//!
//! - [`integrator`]: the Lie-group Runge–Kutta–Munthe-Kaas method of order 4 ([`rk4_step`]) and
//!   explicit Euler ([`euler_step`]) for any [`State`](aerobat_core::State).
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
