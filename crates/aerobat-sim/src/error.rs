//! The crate's error type: why a simulation could not be set up or why a run stopped, always
//! with the instant and the typed cause.

use aerobat_core::{ControlError, ReferenceError, Singularity};

/// Why a simulation could not be configured or why a run stopped.
///
/// Run-time variants carry `t`, the start of the integration step in which the failure was
/// detected, and `stage_t`, the time of the failing evaluation (`t ≤ stage_t ≤ t + dt`). The
/// trace returned with the error ends at the last instant where state, reference and controller
/// were all defined: `t` itself when a later stage of the step failed, the step before when the
/// evaluation at `t` failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The controller reported a singular configuration or a non-finite input.
    #[error("controller failed at t = {stage_t} s (step from t = {t} s): {source}")]
    Control {
        /// Start of the failing step, s.
        t: f64,
        /// Time of the failing evaluation, s.
        stage_t: f64,
        /// The controller's error.
        #[source]
        source: ControlError,
    },
    /// Between two evaluations that both cleared the controller's own thresholds, one of its
    /// signed margins changed sign: the closed loop crossed a singular set of the law (free fall,
    /// or the set of [`Controller::signed_singular_set`](aerobat_core::Controller::signed_singular_set)),
    /// where the law is undefined, so the run stops there instead of flying through it.
    #[error(
        "the closed loop crossed a singular set of the controller, {singularity}, between t = {t_before} s (margin {margin_before:e}) and t = {stage_t} s (margin {margin_after:e}) (step from t = {t} s)"
    )]
    SingularCrossing {
        /// Start of the failing step, s.
        t: f64,
        /// Time of the evaluation on the other side of the set, s.
        stage_t: f64,
        /// Time of the last recorded evaluation, on the first side, s.
        t_before: f64,
        /// Which singular set.
        singularity: Singularity,
        /// The margin at `t_before`.
        margin_before: f64,
        /// The margin at `stage_t` (opposite sign).
        margin_after: f64,
    },
    /// The reference is undefined (free fall, singular heading, non-finite sample).
    #[error("reference undefined at t = {stage_t} s (step from t = {t} s): {source}")]
    Reference {
        /// Start of the failing step, s.
        t: f64,
        /// Time of the failing sample, s.
        stage_t: f64,
        /// The reference's error.
        #[source]
        source: ReferenceError,
    },
    /// A state, derivative, command or actuation became NaN or infinite.
    #[error("non-finite {what} at t = {stage_t} s (step from t = {t} s)")]
    NonFinite {
        /// Start of the failing step, s.
        t: f64,
        /// Time at which the non-finite value appeared, s.
        stage_t: f64,
        /// Which value.
        what: &'static str,
    },
    /// A configuration value is out of range.
    #[error("invalid simulation config: {field}{} {reason}", value_text(.value))]
    InvalidConfig {
        /// The configuration field.
        field: &'static str,
        /// Its value (`None` for a field that is not a number, e.g. `noise` without a period).
        value: Option<f64>,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// Writing the trace failed.
    #[error("trace output failed ({kind:?}): {message}")]
    Trace {
        /// The I/O error kind.
        kind: std::io::ErrorKind,
        /// The I/O error's message.
        message: String,
    },
    /// The campaign's thread pool could not be built.
    #[error("thread pool could not be built: {message}")]
    ThreadPool {
        /// The builder's message.
        message: String,
    },
}

/// ` = v` for a numeric field's value, nothing otherwise.
fn value_text(value: &Option<f64>) -> String {
    value.map_or_else(String::new, |v| format!(" = {v}"))
}

impl SimError {
    /// The start of the failing step for run-time errors, `None` for configuration, trace and
    /// thread-pool errors.
    #[must_use]
    pub fn t(&self) -> Option<f64> {
        match self {
            Self::Control { t, .. }
            | Self::SingularCrossing { t, .. }
            | Self::Reference { t, .. }
            | Self::NonFinite { t, .. } => Some(*t),
            _ => None,
        }
    }

    /// The time of the failing evaluation for run-time errors.
    #[must_use]
    pub fn stage_t(&self) -> Option<f64> {
        match self {
            Self::Control { stage_t, .. }
            | Self::SingularCrossing { stage_t, .. }
            | Self::Reference { stage_t, .. }
            | Self::NonFinite { stage_t, .. } => Some(*stage_t),
            _ => None,
        }
    }

    pub(crate) fn from_io(err: &std::io::Error) -> Self {
        Self::Trace {
            kind: err.kind(),
            message: err.to_string(),
        }
    }
}

/// An I/O error of a trace sink, so that custom sinks can use `?`.
///
/// # Example
/// ```
/// let e: aerobat_sim::SimError = std::io::Error::new(std::io::ErrorKind::StorageFull, "disk full").into();
/// assert_eq!(e.to_string(), "trace output failed (StorageFull): disk full");
/// ```
impl From<std::io::Error> for SimError {
    fn from(err: std::io::Error) -> Self {
        Self::from_io(&err)
    }
}
