//! Flat trajectory planning for aerobat: what a user wants to fly, turned into the
//! [`ReferenceSample`] stream the moving-frame controllers consume.
//!
//! # Pipeline
//! 1. A [`PositionTrajectory`] gives r_R, ṙ_R, …, r_R⁽⁶⁾ exactly (closed forms, no numerical
//!    differentiation): [`Hover`], [`Line`] (C⁶ rest-to-rest), [`Circle`] (any plane; also the
//!    vertical loop), [`BarrelRoll`], [`FigureEight`], [`PaperCycloid`] (the paper's §5
//!    scenario), [`PiecewisePolynomial`], [`MinSnap`] through waypoints, and [`TimeScaled`] to
//!    slow any of them down.
//! 2. A [`Heading`] strategy completes R_R from the thrust axis ē_z = (r̈_R − g)/‖r̈_R − g‖:
//!    [`Heading::Velocity`] (the paper's choice), [`Heading::Fixed`] and
//!    [`Heading::MinimalRotation`] (parallel transport of the heading along ē_z, defined along any
//!    maneuver that never reaches free fall).
//! 3. [`FlatReference`] applies the flatness map exactly (jet arithmetic, see below) and
//!    implements [`Reference`]; sampling allocates nothing. Where a
//!    parameterization breaks it returns `ReferenceError::FreeFall` or
//!    `ReferenceError::HeadingUndefined` with the instant and the margin, never NaN.
//!
//!    Without a trajectory, [`FlatOutputs`] / [`sample_from_flat_outputs`] apply the same map to
//!    one instant's flat outputs (position derivatives and yaw with its derivatives), for a
//!    controller fed by a trajectory generator of the user's own; [`YawReference`] pairs a
//!    trajectory with a [`YawTrajectory`] ψ(t) through the same map (the (position, yaw)
//!    reference of other simulators).
//! 4. [`scan`] checks a planned reference over an interval: minimum thrust, body rates, angular
//!    accelerations, rotor forces, heading margin, and the first failure.
//!
//! # Features
//! `min-snap` (default) provides [`MinSnap`], whose banded solver uses faer. Without it
//! (`default-features = false`) the crate builds on nalgebra alone: every primitive, the
//! heading strategies, the flatness map and [`FlatOutputs`].
//!
//! # Exactness
//! With a = r̈_R − g the jets a..a⁽⁴⁾ are normalized by the Leibniz recurrences for n = ‖a‖ and
//! u = a/n, the heading strategy builds ē_x, ē_y by Leibniz cross products, and the
//! angular-velocity jet follows from hat(ω̄⁽ᵏ⁾) = R_Rᵀ(R_R⁽ᵏ⁺¹⁾ − Σ_{i=1}^{k} C(k,i) R_R⁽ⁱ⁾
//! hat(ω̄⁽ᵏ⁻ⁱ⁾)). Every quantity is exact to rounding; the tests check each derivative against
//! eighth-order central differences of the level below.
//!
//! # The scenarios and their parameters
//! - **Paper cycloid** ([`PaperCycloid::default`]): Konz & Rudolph §5 fly a cycloid in x, y with a
//!   polynomial transition in z. The common cycloid has cusps where ṙ_R = 0, so the velocity
//!   heading is undefined there; we use the curtate cycloid (trochoid) x = Rθ − d sin θ,
//!   y = R − d cos θ with rolling radius R = 1 m, tracing radius d = 0.5 m, θ = 2πt/T, period
//!   T = 5 s (speed between 0.63 and 1.88 m/s), and z rising from 0 to 1 m over t ∈ [0, 10] s along
//!   the C⁶ smoothstep of degree 13 evaluated in Bernstein form (the monomial form loses ≈ 3e-12 m
//!   to cancellation). Planned span [0, 15] s (three arches).
//! - **Vertical loop** ([`Circle::default_vertical_loop`]): radius 1.5 m in the x–z plane about
//!   (0, 0, 2) m, starting at the bottom moving +x, centripetal acceleration 2g (speed
//!   √(2·9.81·1.5) = 5.42 m/s, period 1.74 s). At the top r̈_R − g = −g·e_z: the reference is
//!   upside down with specific thrust g; at the bottom it is 3g.
//! - **Barrel roll** ([`BarrelRoll::default`]): a helix of radius 1.5 m about the x axis through
//!   (0, 0, 2) m, centripetal acceleration 2g (roll rate 3.62 rad/s), forward speed 3 m/s:
//!   upside down at the top with specific thrust g.
//! - **Figure-eight** ([`FigureEight::default`]): the lemniscate of Gerono x = a sin θ,
//!   y = (a/2) sin 2θ at height 1 m, a = 2 m, period 8 s.
//!
//! # Heading singularities
//! No single parameterization of R_R is free of singularities: the velocity heading breaks where
//! ṙ_R ∥ ē_z (including ṙ_R = 0, e.g. hover and rest-to-rest ends), the fixed heading where
//! h ∥ ē_z; the minimal-rotation heading is defined wherever ē_z is (it integrates the heading
//! once at construction, over a span, by adaptive Gauss–Legendre quadrature to ≈ 1e-13 rad).
//!
//! # Example
//! ```
//! use aerobat_core::{Reference, standard_gravity};
//! use aerobat_flat::{Circle, FlatReference, Heading};
//! let reference = FlatReference::new(Circle::default_vertical_loop(), Heading::Velocity, standard_gravity())?;
//! let top = reference.sample(0.5 * Circle::default_vertical_loop().period())?;
//! assert!(top.thrust_axis_world().z < -0.99); // upside down at the top
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

/// The core types this crate's API takes and returns, re-exported so a planner-only user needs no
/// `aerobat-core` dependency of their own.
pub use aerobat_core::{
    Reference, ReferenceError, ReferenceOrder, ReferenceSample, RigidBodyParams, STANDARD_GRAVITY,
    standard_gravity,
};
/// nalgebra, re-exported: the vector and matrix types of this crate's API are this version's
/// (write `aerobat_flat::nalgebra::Vector3` and no version of your own can mismatch).
#[doc(no_inline)]
pub use nalgebra;

mod bernstein;
pub mod config;
mod feasibility;
mod flat;
mod flat_outputs;
mod heading;
mod jet;
#[cfg(feature = "min-snap")]
mod min_snap;
mod piecewise;
mod primitives;
mod time_scaling;
mod trajectory;
mod yaw;

pub use feasibility::{
    Extremum, FeasibilityReport, RotorEnvelope, RotorExtremum, RotorReport, scan,
};
pub use flat::{
    DEFAULT_FREE_FALL_MARGIN, DEFAULT_HEADING_MARGIN, FlatReference, FlatSample, FlatnessThresholds,
};
pub use flat_outputs::{FlatOutputs, sample_from_flat_outputs};
pub use heading::Heading;
#[cfg(feature = "min-snap")]
pub use min_snap::{MinSnap, SolveDiagnostics, TimeAllocation, Waypoint};
pub use piecewise::{Extrapolation, PiecewisePolynomial};
pub use primitives::{BarrelRoll, Circle, FigureEight, Line, PaperCycloid};
pub use time_scaling::{TimeMap, TimeScaled};
pub use trajectory::{DynTrajectory, Hover, PositionJet, PositionTrajectory};
pub use yaw::{YawJet, YawReference, YawTrajectory};

/// Why a trajectory, a heading strategy or a scan could not be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A parameter is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// The parameter.
        what: &'static str,
    },
    /// A parameter that must be positive is not.
    #[error("{what} must be positive, got {value}")]
    NonPositive {
        /// The parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A direction or a set of axes is degenerate (zero, parallel, vertical where it must not be).
    #[error("{what} is degenerate")]
    Degenerate {
        /// What is degenerate.
        what: &'static str,
    },
    /// Too few waypoints for the problem.
    #[error("at least {required} waypoints are needed, got {count}")]
    TooFewWaypoints {
        /// Waypoints given.
        count: usize,
        /// Waypoints required.
        required: usize,
    },
    /// A list has the wrong length.
    #[error("expected {expected} {what}, got {got}")]
    CountMismatch {
        /// What was counted.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// Knot times do not increase strictly.
    #[error("knot times must increase strictly (knot {index})")]
    NonIncreasingKnots {
        /// The first offending knot.
        index: usize,
    },
    /// Two consecutive waypoints coincide, so speed limits allocate no time to the segment.
    #[error("segment {index} has zero length; give durations explicitly to stop there")]
    ZeroLengthSegment {
        /// The segment index.
        index: usize,
    },
    /// The minimum-snap system is too ill-conditioned to trust its solution.
    #[error(
        "minimum-snap system is ill-conditioned (condition estimate {condition_estimate:e} exceeds {limit:e})"
    )]
    IllConditioned {
        /// Estimated 2-norm condition number of the equilibrated system.
        condition_estimate: f64,
        /// The accepted limit.
        limit: f64,
    },
    /// The Cholesky factorization met a non-positive pivot.
    #[error("minimum-snap system is not positive definite (pivot {index})")]
    NotPositiveDefinite {
        /// The pivot index.
        index: usize,
    },
    /// The solution does not satisfy the system to working accuracy.
    #[error("minimum-snap solve left a relative residual of {relative_residual:e}")]
    InaccurateSolve {
        /// ‖Hx − b‖∞ / (‖H‖∞‖x‖∞ + ‖b‖∞).
        relative_residual: f64,
    },
    /// The rotor allocation matrix cannot be inverted.
    #[error("rotor allocation matrix is singular")]
    SingularAllocation,
    /// An interval is empty, reversed or not finite.
    #[error("interval [{start}, {end}] is empty, reversed or not finite")]
    InvalidInterval {
        /// Start, s.
        start: f64,
        /// End, s.
        end: f64,
    },
    /// The reference itself is undefined somewhere the planner needed it.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
}

/// Checks that every component is finite.
pub(crate) fn check_finite_vector(
    v: &nalgebra::Vector3<f64>,
    what: &'static str,
) -> Result<(), PlanError> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(PlanError::NonFinite { what })
    }
}

/// Checks that `value` is finite and positive.
pub(crate) fn check_positive(value: f64, what: &'static str) -> Result<(), PlanError> {
    if !value.is_finite() {
        Err(PlanError::NonFinite { what })
    } else if value <= 0.0 {
        Err(PlanError::NonPositive { what, value })
    } else {
        Ok(())
    }
}

/// Checks that `value` is finite.
pub(crate) fn check_finite(value: f64, what: &'static str) -> Result<(), PlanError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PlanError::NonFinite { what })
    }
}

#[cfg(test)]
#[cfg(feature = "min-snap")]
mod tests;
