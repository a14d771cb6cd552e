//! Time scaling of any position trajectory: r̃(t) = r(s(t)) with a monotone time map s, its
//! derivatives to order 6 by Faà di Bruno's formula (partial Bell polynomials of the jet of s),
//! exact. [`TimeMap::Affine`] slows a trajectory down uniformly; [`TimeMap::SmoothRate`] blends the
//! rate ds/dt from one value to another along the C⁶ smoothstep, e.g. to slow down only an
//! aggressive part.

use crate::bernstein::{Bernstein, smoothstep};
use crate::jet::compose_vector;
use crate::trajectory::{PositionJet, PositionTrajectory};
use crate::{PlanError, check_finite, check_positive};

/// A monotone increasing time map s(t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeMap {
    /// s = s₀ + rate·(t − t₀).
    Affine {
        /// t₀, s.
        t0: f64,
        /// s₀ = s(t₀), s.
        s0: f64,
        /// ds/dt > 0.
        rate: f64,
    },
    /// ds/dt = rate_start before t_start, rate_end after t_end, and the C⁶ smoothstep blend in
    /// between; s(t_start) = s_start.
    SmoothRate {
        /// Start of the blend, s.
        t_start: f64,
        /// End of the blend, s.
        t_end: f64,
        /// s(t_start), s.
        s_start: f64,
        /// ds/dt before the blend, > 0.
        rate_start: f64,
        /// ds/dt after the blend, > 0.
        rate_end: f64,
    },
}

impl TimeMap {
    fn validate(&self) -> Result<(), PlanError> {
        match *self {
            TimeMap::Affine { t0, s0, rate } => {
                check_finite(t0, "time map t0")?;
                check_finite(s0, "time map s0")?;
                check_positive(rate, "time map rate")
            }
            TimeMap::SmoothRate {
                t_start,
                t_end,
                s_start,
                rate_start,
                rate_end,
            } => {
                check_finite(t_start, "time map blend start")?;
                check_finite(s_start, "time map s_start")?;
                check_positive(t_end - t_start, "time map blend duration")?;
                check_positive(rate_start, "time map start rate")?;
                check_positive(rate_end, "time map end rate")
            }
        }
    }

    /// s(t), ṡ, …, s⁽⁶⁾ at `t`, given the integrated smoothstep `ramp` for the smooth map.
    fn jet_with(&self, t: f64, ramp: &Bernstein) -> [f64; 7] {
        let mut j = [0.0; 7];
        match *self {
            TimeMap::Affine { t0, s0, rate } => {
                j[0] = s0 + rate * (t - t0);
                j[1] = rate;
            }
            TimeMap::SmoothRate {
                t_start,
                t_end,
                s_start,
                rate_start,
                rate_end,
            } => {
                let duration = t_end - t_start;
                let dr = rate_end - rate_start;
                let tau = (t - t_start) / duration;
                if tau <= 0.0 {
                    j[0] = s_start + rate_start * (t - t_start);
                    j[1] = rate_start;
                } else if tau >= 1.0 {
                    // ∫₀¹ S = 1/2 by the symmetry S(1 − τ) = 1 − S(τ).
                    j[0] = s_start + duration * (rate_start + 0.5 * dr) + rate_end * (t - t_end);
                    j[1] = rate_end;
                } else {
                    // s = s_start + rate_start (t − t_start) + dr·T·I(τ), I = ∫S.
                    let i = ramp.jet(tau);
                    j[0] = s_start + rate_start * (t - t_start) + dr * duration * i[0];
                    let mut p = 1.0;
                    for k in 1..7 {
                        j[k] = dr * duration * i[k] * p / duration;
                        p /= duration;
                    }
                    j[1] += rate_start;
                }
            }
        }
        j
    }
}

/// A trajectory re-timed by a monotone map: r̃(t) = r(s(t)).
///
/// # Example
/// ```
/// use aerobat_flat::{Circle, PositionTrajectory, TimeScaled};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let fast = Circle::horizontal(Vector3::zeros(), 1.0, 4.0)?;
/// let slow = TimeScaled::slowed(fast, 2.0)?;
/// assert_relative_eq!(slow.position_jet(1.0)[1].norm(), 2.0, epsilon = 1e-12);
/// assert_relative_eq!(slow.time_span().1, 2.0 * fast.period(), epsilon = 1e-12);
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TimeScaled<T> {
    inner: T,
    map: TimeMap,
    ramp: Bernstein,
    span: (f64, f64),
}

impl<T: PositionTrajectory> TimeScaled<T> {
    /// `inner` re-timed by `map`.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{Circle, PositionTrajectory, TimeMap, TimeScaled};
    /// use approx::assert_relative_eq;
    /// // Fly the loop at full speed for 1 s, then slow to half speed over the next second.
    /// let map = TimeMap::SmoothRate { t_start: 1.0, t_end: 2.0, s_start: 1.0, rate_start: 1.0, rate_end: 0.5 };
    /// let l = TimeScaled::new(Circle::default_vertical_loop(), map)?;
    /// assert_relative_eq!(l.position_jet(3.0)[1].norm(), 0.5 * Circle::default_vertical_loop().speed(), epsilon = 1e-12);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn new(inner: T, map: TimeMap) -> Result<Self, PlanError> {
        map.validate()?;
        let ramp = smoothstep().integral();
        let (s0, s1) = inner.time_span();
        let mut scaled = Self {
            inner,
            map,
            ramp,
            span: (0.0, 0.0),
        };
        scaled.span = (scaled.inverse(s0), scaled.inverse(s1));
        Ok(scaled)
    }

    /// `inner` slowed down uniformly by `factor` (> 1 slows, < 1 speeds up), keeping its start
    /// time: s = t₀ + (t − t₀)/factor. Velocities scale by 1/factor, accelerations by
    /// 1/factor², …
    pub fn slowed(inner: T, factor: f64) -> Result<Self, PlanError> {
        check_positive(factor, "slow-down factor")?;
        let t0 = inner.time_span().0;
        Self::new(
            inner,
            TimeMap::Affine {
                t0,
                s0: t0,
                rate: 1.0 / factor,
            },
        )
    }

    /// The inner trajectory.
    #[must_use]
    pub fn inner(&self) -> &T {
        &self.inner
    }

    /// The time map.
    #[must_use]
    pub fn map(&self) -> &TimeMap {
        &self.map
    }

    /// s(t) and its first six derivatives.
    #[must_use]
    pub fn time_jet(&self, t: f64) -> [f64; 7] {
        self.map.jet_with(t, &self.ramp)
    }

    /// t with s(t) = `s`, by bracketing and bisection (s is strictly increasing).
    fn inverse(&self, s: f64) -> f64 {
        if !s.is_finite() {
            return s;
        }
        let sf = |t: f64| self.map.jet_with(t, &self.ramp)[0];
        let (mut lo, mut hi) = (-1.0, 1.0);
        let mut width: f64 = 1.0;
        while sf(lo) > s && width < 1e300 {
            width *= 2.0;
            lo = -width;
        }
        width = 1.0;
        while sf(hi) < s && width < 1e300 {
            width *= 2.0;
            hi = width;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if sf(mid) < s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

impl<T: PositionTrajectory> PositionTrajectory for TimeScaled<T> {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let s = self.time_jet(t);
        compose_vector(&self.inner.position_jet(s[0]), &s)
    }
    fn time_span(&self) -> (f64, f64) {
        self.span
    }
}
