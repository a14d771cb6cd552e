//! The online model estimate of the integral laws ([`Estimator`]): a velocity observer whose
//! innovation drives the thrust scale k̂ (the model mass is m/k̂) and/or an additive
//! acceleration â, with designed 2nd-order error dynamics; and the anti-windup limits of the
//! integrals and the estimate, in physical units ([`AntiWindup`]).

use aerobat_core::Real;
use nalgebra::Vector3;

use super::state::IntegralStateOf;
use crate::error::ControlDesignError;
use crate::gains::{Pole, ScalarGains};

/// What the estimator estimates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EstimatorKind {
    /// The thrust scale k̂ alone (r̈ = g + k̂ R e₃ ξ₁).
    ThrustScale,
    /// An additive acceleration â alone, on all three world axes (r̈ = g + â + R e₃ ξ₁).
    Disturbance,
    /// Both: k̂ along the body thrust axis, â across it (where rotor drag and wind act), so the
    /// two never estimate the same direction.
    Both,
}

impl EstimatorKind {
    /// `true` when k̂ is estimated.
    #[must_use]
    pub fn estimates_scale(self) -> bool {
        matches!(self, Self::ThrustScale | Self::Both)
    }

    /// `true` when â is estimated.
    #[must_use]
    pub fn estimates_disturbance(self) -> bool {
        matches!(self, Self::Disturbance | Self::Both)
    }
}

/// The velocity observer v̂̇ = g + â + k̂ b ξ₁ + L₁ e (e = v − v̂, b = R e₃) with
/// k̂̇ = L₀ ⟨b, e⟩/ξ₁ (scale) and â̇ = L₀ e (disturbance alone) or L₀(e − ⟨b, e⟩b) (both).
///
/// Linearized for a constant model error (k, a), the innovation obeys ë + L₁ė + L₀e = 0 along
/// each estimated direction: the `poles` design s² + L₁s + L₀, independent of the thrust level
/// (the 1/ξ₁ normalizes it). With a perfect model and the consistent start
/// ([`IntegralState::consistent`]) e stays zero and so do k̂ − 1 and â.
///
/// # Example
/// ```
/// use aerobat_control::{Estimator, EstimatorKind, Pole};
/// use approx::assert_relative_eq;
/// let e = Estimator::new(EstimatorKind::Both, &[Pole::Real(-4.0); 2])?;
/// assert_relative_eq!(e.gains().coefficients()[0], 16.0); // L₀
/// assert_relative_eq!(e.gains().coefficients()[1], 8.0); // L₁
/// assert!(Estimator::new(EstimatorKind::Both, &[Pole::Real(-4.0); 3]).is_err());
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimator {
    kind: EstimatorKind,
    gains: ScalarGains<2>,
}

/// The default estimator pole, rad/s: a double pole at −4 (see docs/verification.md for which
/// choices are safe).
pub const DEFAULT_ESTIMATOR_POLE: f64 = -4.0;

impl Estimator {
    /// An estimator of `kind` with the two poles of its error dynamics.
    pub fn new(kind: EstimatorKind, poles: &[Pole]) -> Result<Self, ControlDesignError> {
        Ok(Self {
            kind,
            gains: ScalarGains::design("estimator", poles)?,
        })
    }

    /// `kind` with a double pole at [`DEFAULT_ESTIMATOR_POLE`].
    #[must_use]
    pub fn with_default_poles(kind: EstimatorKind) -> Self {
        Self::new(kind, &[Pole::Real(DEFAULT_ESTIMATOR_POLE); 2])
            .expect("-4 rad/s is a finite stable pole")
    }

    /// What it estimates.
    #[must_use]
    pub fn kind(&self) -> EstimatorKind {
        self.kind
    }

    /// [L₀, L₁].
    #[must_use]
    pub fn gains(&self) -> &ScalarGains<2> {
        &self.gains
    }

    /// The rates (v̂̇, k̂̇, â̇) written into `rate`, from the measured velocity, the body thrust
    /// axis b (world), the model specific thrust ξ₁ and the gravity g; `model` = (k̂, â) as the
    /// law used them (clamped). `adapt` false freezes k̂ and â (anti-windup); the
    /// observer itself keeps tracking.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(crate) fn rates<T: Real>(
        &self,
        gains: &[T; 2],
        state: &IntegralStateOf<T>,
        velocity_world: &Vector3<T>,
        thrust_axis_world: &Vector3<T>,
        xi1: T,
        gravity_world: &Vector3<T>,
        model: (T, &Vector3<T>),
        limits: &WindupLimits<T>,
        adapt: bool,
        rate: &mut IntegralStateOf<T>,
    ) {
        let [l0, l1] = *gains;
        let (k, a) = model;
        let e = velocity_world - state.velocity_estimate_world;
        rate.velocity_estimate_world = gravity_world + a + thrust_axis_world * (k * xi1) + e * l1;
        let along = thrust_axis_world.dot(&e);
        let scale_rate =
            if adapt && self.kind.estimates_scale() && xi1.abs() >= limits.min_specific_thrust {
                l0 * along / xi1
            } else {
                T::zero()
            };
        rate.thrust_scale = bounded_rate(
            state.thrust_scale,
            scale_rate,
            limits.thrust_scale[0],
            limits.thrust_scale[1],
        );
        let disturbance_rate = match self.kind {
            _ if !adapt => Vector3::zeros(),
            EstimatorKind::ThrustScale => Vector3::zeros(),
            EstimatorKind::Disturbance => e * l0,
            EstimatorKind::Both => (e - thrust_axis_world * along) * l0,
        };
        let bound = limits.disturbance;
        rate.disturbance_world = Vector3::from_fn(|i, _| {
            bounded_rate(
                state.disturbance_world[i],
                disturbance_rate[i],
                -bound,
                bound,
            )
        });
    }
}

/// `value` clamped into [lo, hi] with bounds validated at construction (lo ≤ hi): what
/// `f64::clamp` computes, without its panic on lo > hi, which the hot path must not contain.
#[inline]
pub(crate) fn clamp_validated<T: Real>(value: T, lo: T, hi: T) -> T {
    if value < lo {
        lo
    } else if value > hi {
        hi
    } else {
        value
    }
}

/// The rate of a state kept in [lo, hi]: zero where the state is at (or past) a bound and the
/// rate points outward (conditional integration), the rate itself otherwise.
#[inline]
pub(crate) fn bounded_rate<T: Real>(value: T, rate: T, lo: T, hi: T) -> T {
    let zero = T::zero();
    if (value >= hi && rate > zero) || (value <= lo && rate < zero) {
        zero
    } else {
        rate
    }
}

/// Anti-windup of the integral laws, in physical units: the integrals and the estimate stay
/// bounded whatever the plant does.
///
/// - Each integral is held within the bound at which its term cancels at most an acceleration
///   bias of `acceleration` m/s² (position; [`crate::IntegralGains::integral_bound`]) or an
///   angular acceleration bias of `angular_acceleration` rad/s² (twist): integration stops
///   at the bound (conditional integration) and the law uses the clamped value.
/// - k̂ stays in `thrust_scale` = [k_min, k_max], each component of â within ±`disturbance` m/s².
/// - While the commanded thrust is outside `thrust_range` (N, the rotors' range when known:
///   the plant saturates), the integrals and the estimate are frozen; the velocity observer keeps
///   tracking.
/// - Below `min_specific_thrust` (m/s²) the thrust scale is unobservable and k̂ is frozen.
///
/// Defaults: 3 m/s², 10 rad/s², k̂ ∈ [0.5, 2], |âᵢ| ≤ 5 m/s², any thrust, 2.5 m/s².
///
/// # Example
/// ```
/// use aerobat_control::AntiWindup;
/// let a = AntiWindup::default().with_thrust_range(0.0, 16.0)?;
/// assert_eq!(a.thrust_range(), [0.0, 16.0]);
/// assert!(AntiWindup::default().with_thrust_range(2.0, 1.0).is_err());
/// assert!(AntiWindup::new(-1.0, 10.0, [0.5, 2.0], 5.0).is_err());
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntiWindup {
    acceleration: f64,
    angular_acceleration: f64,
    thrust_scale: [f64; 2],
    disturbance: f64,
    thrust_range: [f64; 2],
    min_specific_thrust: f64,
}

impl Default for AntiWindup {
    fn default() -> Self {
        Self {
            acceleration: 3.0,
            angular_acceleration: 10.0,
            thrust_scale: [0.5, 2.0],
            disturbance: 5.0,
            thrust_range: [f64::NEG_INFINITY, f64::INFINITY],
            min_specific_thrust: 2.5,
        }
    }
}

fn positive(name: &'static str, value: f64) -> Result<f64, ControlDesignError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ControlDesignError::InvalidLimit {
            name,
            requirement: "finite and positive",
            value,
        })
    }
}

impl AntiWindup {
    /// Limits: the acceleration (m/s²) and angular acceleration (rad/s²) the integrals may
    /// cancel, the range of k̂ (0 < k_min ≤ 1 ≤ k_max) and the bound of each component of â
    /// (m/s²).
    pub fn new(
        acceleration: f64,
        angular_acceleration: f64,
        thrust_scale: [f64; 2],
        disturbance: f64,
    ) -> Result<Self, ControlDesignError> {
        let [lo, hi] = thrust_scale;
        let lo = positive("thrust-scale minimum", lo)?;
        if !(lo <= 1.0) {
            return Err(ControlDesignError::InvalidLimit {
                name: "thrust-scale minimum",
                requirement: "at most 1 (the consistent start k = 1)",
                value: lo,
            });
        }
        if !(hi.is_finite() && hi >= 1.0) {
            return Err(ControlDesignError::InvalidLimit {
                name: "thrust-scale maximum",
                requirement: "finite and at least 1 (the consistent start k = 1)",
                value: hi,
            });
        }
        Ok(Self {
            acceleration: positive("integral acceleration limit", acceleration)?,
            angular_acceleration: positive(
                "integral angular acceleration limit",
                angular_acceleration,
            )?,
            thrust_scale: [lo, hi],
            disturbance: positive("disturbance limit", disturbance)?,
            ..Self::default()
        })
    }

    /// The same limits, integrating only while the commanded thrust is in [min, max] N.
    pub fn with_thrust_range(mut self, min: f64, max: f64) -> Result<Self, ControlDesignError> {
        if min.is_nan() || max.is_nan() || !(min < max) {
            return Err(ControlDesignError::InvalidLimit {
                name: "thrust range maximum",
                requirement: "greater than the minimum",
                value: max,
            });
        }
        self.thrust_range = [min, max];
        Ok(self)
    }

    /// The acceleration bias the position integrals may cancel, m/s².
    #[must_use]
    pub fn acceleration(&self) -> f64 {
        self.acceleration
    }

    /// The angular acceleration bias the twist integral may cancel, rad/s².
    #[must_use]
    pub fn angular_acceleration(&self) -> f64 {
        self.angular_acceleration
    }

    /// [k_min, k_max].
    #[must_use]
    pub fn thrust_scale(&self) -> [f64; 2] {
        self.thrust_scale
    }

    /// The bound of each component of â, m/s².
    #[must_use]
    pub fn disturbance(&self) -> f64 {
        self.disturbance
    }

    /// The thrust range (N) inside which the integrals and the estimate run.
    #[must_use]
    pub fn thrust_range(&self) -> [f64; 2] {
        self.thrust_range
    }

    /// `true` when a commanded thrust (N) lets the integrals and the estimate run.
    #[inline]
    pub(crate) fn integrates_at(&self, thrust: f64) -> bool {
        thrust >= self.thrust_range[0] && thrust <= self.thrust_range[1]
    }

    /// The limits the laws read on every evaluation, in their scalar `T`.
    pub(crate) fn limits<T: Real>(&self) -> WindupLimits<T> {
        let t = T::from_f64;
        WindupLimits {
            thrust_scale: self.thrust_scale.map(t),
            disturbance: t(self.disturbance),
            thrust_range: self.thrust_range.map(t),
            min_specific_thrust: t(self.min_specific_thrust),
        }
    }
}

/// The limits of an [`AntiWindup`] that an evaluation reads, in the law's scalar `T` (cached
/// at construction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WindupLimits<T: Real> {
    pub thrust_scale: [T; 2],
    pub disturbance: T,
    pub thrust_range: [T; 2],
    pub min_specific_thrust: T,
}

impl<T: Real> WindupLimits<T> {
    /// `true` when a commanded thrust (N) lets the integrals and the estimate run.
    #[inline]
    pub(crate) fn integrates_at(&self, thrust: T) -> bool {
        thrust >= self.thrust_range[0] && thrust <= self.thrust_range[1]
    }

    /// The model (k̂, â) the law uses: the estimate clamped into its bounds.
    #[inline]
    pub(crate) fn model(&self, state: &IntegralStateOf<T>) -> (T, Vector3<T>) {
        let b = self.disturbance;
        (
            clamp_validated(
                state.thrust_scale,
                self.thrust_scale[0],
                self.thrust_scale[1],
            ),
            state.disturbance_world.map(|v| clamp_validated(v, -b, b)),
        )
    }
}
