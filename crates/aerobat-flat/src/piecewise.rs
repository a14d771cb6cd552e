//! Piecewise polynomial position trajectories: one polynomial per segment in the normalized local
//! time τ = (t − t_k)/T_k ∈ [0, 1] (monomial coefficients, which keeps moderate degrees well
//! conditioned on [0, 1] whatever the segment durations), sampled by a binary search on the knots
//! and a Horner scheme that yields all derivatives at once, with a choice of what happens outside
//! the knots ([`Extrapolation`]).

use nalgebra::Vector3;

use crate::trajectory::{PositionJet, PositionTrajectory};
use crate::{PlanError, check_finite};

/// What a [`PiecewisePolynomial`] does outside [t₀, t_K].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extrapolation {
    /// Hold the end position with zero derivatives (continuous up to the order at which the end
    /// is at rest).
    Hold,
    /// Continue the first and last polynomials.
    Extend,
    /// Repeat with period t_K − t₀ (the trajectory should be closed).
    Periodic,
}

/// A piecewise polynomial r(t): on segment k, t ∈ [t_k, t_{k+1}],
/// r(t) = Σᵢ c_{k,i} τⁱ with τ = (t − t_k)/(t_{k+1} − t_k).
///
/// # Example
/// ```
/// use aerobat_flat::{Extrapolation, PiecewisePolynomial, PositionTrajectory};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// // r(t) = (t², 0, 0) on [0, 2] as one segment of degree 2 in τ = t/2: 4τ².
/// let p = PiecewisePolynomial::new(
///     vec![0.0, 2.0],
///     2,
///     vec![Vector3::zeros(), Vector3::zeros(), Vector3::new(4.0, 0.0, 0.0)],
///     Extrapolation::Extend,
/// )?;
/// let jet = p.position_jet(1.5);
/// assert_relative_eq!(jet[0].x, 2.25, epsilon = 1e-14);
/// assert_relative_eq!(jet[1].x, 3.0, epsilon = 1e-14);
/// assert_relative_eq!(jet[2].x, 2.0, epsilon = 1e-14);
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewisePolynomial {
    knots: Vec<f64>,
    inverse_durations: Vec<f64>,
    degree: usize,
    coefficients: Vec<Vector3<f64>>,
    extrapolation: Extrapolation,
}

impl PiecewisePolynomial {
    /// From K + 1 strictly increasing knots (s), the common degree and K·(degree + 1)
    /// coefficients in the normalized local time τ (segment after segment, constant term
    /// first; units m).
    pub fn new(
        knots: Vec<f64>,
        degree: usize,
        coefficients: Vec<Vector3<f64>>,
        extrapolation: Extrapolation,
    ) -> Result<Self, PlanError> {
        if knots.len() < 2 {
            return Err(PlanError::CountMismatch {
                what: "knots (at least)",
                expected: 2,
                got: knots.len(),
            });
        }
        for (i, k) in knots.iter().enumerate() {
            check_finite(*k, "knot time")?;
            if i > 0 && *k <= knots[i - 1] {
                return Err(PlanError::NonIncreasingKnots { index: i });
            }
        }
        let segments = knots.len() - 1;
        let expected = segments * (degree + 1);
        if coefficients.len() != expected {
            return Err(PlanError::CountMismatch {
                what: "polynomial coefficients",
                expected,
                got: coefficients.len(),
            });
        }
        for c in &coefficients {
            crate::check_finite_vector(c, "polynomial coefficient")?;
        }
        let inverse_durations = knots.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        Ok(Self {
            knots,
            inverse_durations,
            degree,
            coefficients,
            extrapolation,
        })
    }

    /// From K + 1 knots and coefficients a_{k,i} of powers of the local time (t − t_k) in SI
    /// units (m/sⁱ), converted to the normalized basis (c_{k,i} = a_{k,i}·T_kⁱ).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{Extrapolation, PiecewisePolynomial, PositionTrajectory};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let p = PiecewisePolynomial::from_local_power_basis(
    ///     vec![0.0, 2.0],
    ///     2,
    ///     vec![Vector3::zeros(), Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)],
    ///     Extrapolation::Extend,
    /// )?;
    /// assert_relative_eq!(p.position_jet(1.5)[0].x, 2.25, epsilon = 1e-14);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn from_local_power_basis(
        knots: Vec<f64>,
        degree: usize,
        mut coefficients: Vec<Vector3<f64>>,
        extrapolation: Extrapolation,
    ) -> Result<Self, PlanError> {
        if knots.len() >= 2 && coefficients.len() == (knots.len() - 1) * (degree + 1) {
            for (k, seg) in coefficients.chunks_mut(degree + 1).enumerate() {
                let duration = knots[k + 1] - knots[k];
                let mut p = 1.0;
                for c in seg.iter_mut() {
                    *c *= p;
                    p *= duration;
                }
            }
        }
        Self::new(knots, degree, coefficients, extrapolation)
    }

    /// The knot times t₀ < … < t_K, s.
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The number of segments K.
    #[must_use]
    pub fn segment_count(&self) -> usize {
        self.knots.len() - 1
    }

    /// The polynomial degree of every segment.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The coefficients of segment `index` in the normalized local time τ (constant first).
    #[must_use]
    pub fn segment_coefficients(&self, index: usize) -> Option<&[Vector3<f64>]> {
        let n = self.degree + 1;
        self.coefficients.get(index * n..(index + 1) * n)
    }

    /// What happens outside [t₀, t_K].
    #[must_use]
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// The snap cost ∫_{t₀}^{t_K} ‖r⁽⁴⁾‖² dt, exact (m²/s⁷).
    #[must_use]
    pub fn snap_cost(&self) -> f64 {
        let n = self.degree + 1;
        let mut total = 0.0;
        for (k, seg) in self.coefficients.chunks(n).enumerate() {
            let inv = self.inverse_durations[k];
            let mut cost = 0.0;
            for i in 4..n {
                for j in 4..n {
                    let fi = falling(i, 4);
                    let fj = falling(j, 4);
                    cost += fi * fj / (i + j - 7) as f64 * seg[i].dot(&seg[j]);
                }
            }
            total += cost * inv.powi(7);
        }
        total
    }

    /// The jet of segment `index` at local normalized time `tau` (derivatives in t).
    #[inline]
    pub(crate) fn segment_jet(&self, index: usize, tau: f64) -> PositionJet {
        let n = self.degree + 1;
        let seg = &self.coefficients[index * n..(index + 1) * n];
        // Horner with derivative accumulation: d[j] holds p⁽ʲ⁾(τ)/j!.
        let mut d = [Vector3::zeros(); 7];
        d[0] = seg[n - 1];
        for i in (0..n - 1).rev() {
            let top = (n - 1 - i).min(6);
            for j in (1..=top).rev() {
                d[j] = d[j] * tau + d[j - 1];
            }
            d[0] = d[0] * tau + seg[i];
        }
        let inv = self.inverse_durations[index];
        let mut scale = 1.0;
        for (j, dj) in d.iter_mut().enumerate().skip(1) {
            scale *= j as f64 * inv;
            *dj *= scale;
        }
        d
    }
}

/// i·(i−1)···(i−k+1) as f64.
pub(crate) fn falling(i: usize, k: usize) -> f64 {
    (0..k).map(|m| (i - m) as f64).product()
}

impl PositionTrajectory for PiecewisePolynomial {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let last = self.knots.len() - 1;
        let (t0, t1) = (self.knots[0], self.knots[last]);
        let segments = last;
        let t = match self.extrapolation {
            Extrapolation::Periodic if t.is_finite() && (t < t0 || t > t1) => {
                t0 + (t - t0).rem_euclid(t1 - t0)
            }
            Extrapolation::Hold if t < t0 => {
                let mut jet = [Vector3::zeros(); 7];
                jet[0] = self.segment_jet(0, 0.0)[0];
                return jet;
            }
            Extrapolation::Hold if t > t1 => {
                let mut jet = [Vector3::zeros(); 7];
                jet[0] = self.segment_jet(segments - 1, 1.0)[0];
                return jet;
            }
            _ => t,
        };
        if !t.is_finite() {
            return [Vector3::repeat(f64::NAN); 7];
        }
        // Binary search: the last knot ≤ t, clamped to a valid segment.
        let index = self
            .knots
            .partition_point(|k| *k <= t)
            .saturating_sub(1)
            .min(segments - 1);
        let tau = (t - self.knots[index]) * self.inverse_durations[index];
        self.segment_jet(index, tau)
    }
    fn time_span(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }
}
