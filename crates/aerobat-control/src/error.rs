//! The design-time error of this crate: what can go wrong when poles, gains or thresholds are
//! chosen. Run-time failures of a control law are [`ControlError`](crate::ControlError).

/// Why a gain or threshold choice was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlDesignError {
    /// A pole has a NaN or infinite part.
    #[error("{subsystem}: pole {index} is not finite ({re} + {im}i)")]
    NonFinitePole {
        /// The subsystem the poles were meant for (e.g. "position x", "twist", "Lee attitude").
        subsystem: &'static str,
        /// Position of the pole in the list given.
        index: usize,
        /// Real part, rad/s.
        re: f64,
        /// Imaginary part, rad/s.
        im: f64,
    },
    /// A pole is not in the open left half plane: the error dynamics would not be asymptotically
    /// stable.
    #[error(
        "{subsystem}: pole {index} has real part {re} >= 0; a pole must have a negative real part (asymptotically stable error dynamics)"
    )]
    UnstablePole {
        /// The subsystem the poles were meant for (e.g. "position x", "twist", "Lee attitude").
        subsystem: &'static str,
        /// Position of the pole in the list given.
        index: usize,
        /// Its real part, rad/s.
        re: f64,
    },
    /// The poles given do not match the order of the subsystem (a conjugate pair counts twice).
    #[error("{subsystem} needs {expected} poles, got {got} (a conjugate pair counts as two)")]
    WrongPoleCount {
        /// The subsystem the poles were meant for.
        subsystem: &'static str,
        /// The order of the subsystem.
        expected: usize,
        /// How many poles were given.
        got: usize,
    },
    /// The poles given match neither the plain order of the subsystem nor the order with the
    /// integral of the error (one more).
    #[error(
        "{subsystem} takes {plain} poles, or {integral} to add the integral of the error, got {got} (a conjugate pair counts as two)"
    )]
    WrongPoleCountOrIntegral {
        /// The subsystem the poles were meant for.
        subsystem: &'static str,
        /// The plain order.
        plain: usize,
        /// The order with the integral.
        integral: usize,
        /// How many poles were given.
        got: usize,
    },
    /// An option the chosen law does not have.
    #[error("{what} is not available for the {law} law")]
    NotAvailable {
        /// The option.
        what: &'static str,
        /// The law's name.
        law: &'static str,
    },
    /// A limit of the anti-windup or the estimator is NaN, infinite, or out of its range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidLimit {
        /// The limit.
        name: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// The characteristic polynomial of finite poles overflowed.
    #[error(
        "{subsystem}: the gains of poles this large are not finite (coefficient {index} = {value})"
    )]
    NonFiniteGain {
        /// The subsystem the poles were meant for.
        subsystem: &'static str,
        /// Which coefficient (of s^index).
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A singularity threshold is negative, NaN or infinite.
    #[error("threshold {name} must be finite and non-negative, got {value}")]
    InvalidThreshold {
        /// The threshold.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}
