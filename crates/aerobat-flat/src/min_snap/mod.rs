//! Minimum-snap trajectories through waypoints (Mellinger & Kumar 2011; the unconstrained
//! endpoint-derivative formulation of Richter, Bry & Roy 2016).
//!
//! # Formulation
//! Each segment is a degree-7 polynomial in the normalized local time τ ∈ [0, 1], written in the
//! septic Hermite basis of its end derivatives r, ṙ, r̈, r⃛ at both knots; so position,
//! velocity, acceleration and jerk are continuous by construction. The unknowns are the free
//! knot derivatives (scaled per knot by h_kʲ, h_k the mean adjacent duration); the snap cost
//! Σ_k ∫ ‖r⁽⁴⁾‖² dt is a positive-definite quadratic in them, block-banded (each segment couples
//! two knots), and its minimizer solves one banded linear system shared by the three axes:
//! O(N) for N waypoints. For a closed loop the wrap adds a border of three unknowns, eliminated
//! through a 3×3 Schur complement.
//!
//! # What holds at a knot
//! Integration by parts of δ∫‖r⁽⁴⁾‖² leaves the jumps [r⁽⁷⁻ʲ⁾]·δr⁽ʲ⁾ at each knot, so the optimum
//! is continuous in the derivative 7 − j exactly when r⁽ʲ⁾ is free there:
//! - interior waypoint with only its position fixed: C⁶ (the classical result: the minimum-snap
//!   interpolant is a C⁶ septic spline);
//! - with its velocity fixed: C⁵ (r⁽⁶⁾ may jump); with its acceleration fixed: r⁽⁵⁾ may jump, C⁴
//!   plus a continuous r⁽⁶⁾; with both fixed: C⁴;
//! - open ends: r, ṙ = given velocity or 0, r̈ = given acceleration or 0, r⃛ = 0 (rest to rest by
//!   default); the end snap, crackle and pop are those of the optimum (generally non-zero);
//! - closed loops: the wrap is an ordinary interior knot (C⁶ unless derivatives are fixed there).
//!
//! # Conditioning
//! The system is equilibrated (Jacobi) and factored by a band Cholesky; a non-positive pivot,
//! a condition estimate above the limit (default 1e10, so the knot derivatives keep ≈ 6 correct
//! digits) or a relative residual above 1e-10 are reported as [`PlanError`]s instead of
//! returning an inaccurate trajectory.

mod band;

use nalgebra::{Matrix4, SMatrix, Vector3};

use crate::piecewise::{Extrapolation, PiecewisePolynomial, falling};
use crate::{PlanError, check_finite, check_finite_vector, check_positive};
use band::BandedSystem;
use faer::Mat;

/// A waypoint: a position and optionally a fixed velocity and acceleration (world coordinates).
///
/// # Example
/// ```
/// use aerobat_flat::Waypoint;
/// use nalgebra::Vector3;
/// let w = Waypoint::new(Vector3::new(1.0, 0.0, 1.0)).with_velocity(Vector3::new(0.5, 0.0, 0.0));
/// assert!(w.acceleration_world.is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Position, m.
    pub position_world: Vector3<f64>,
    /// Fixed velocity at the waypoint, m/s (free if `None`; 0 at open ends if `None`).
    pub velocity_world: Option<Vector3<f64>>,
    /// Fixed acceleration at the waypoint, m/s² (free if `None`; 0 at open ends if `None`).
    pub acceleration_world: Option<Vector3<f64>>,
}

impl Waypoint {
    /// A waypoint with only its position fixed.
    #[must_use]
    pub fn new(position_world: Vector3<f64>) -> Self {
        Self {
            position_world,
            velocity_world: None,
            acceleration_world: None,
        }
    }

    /// The same waypoint with a fixed velocity (m/s).
    #[must_use]
    pub fn with_velocity(mut self, velocity_world: Vector3<f64>) -> Self {
        self.velocity_world = Some(velocity_world);
        self
    }

    /// The same waypoint with a fixed acceleration (m/s²).
    #[must_use]
    pub fn with_acceleration(mut self, acceleration_world: Vector3<f64>) -> Self {
        self.acceleration_world = Some(acceleration_world);
        self
    }
}

impl From<Vector3<f64>> for Waypoint {
    fn from(position_world: Vector3<f64>) -> Self {
        Self::new(position_world)
    }
}

/// How segment durations are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeAllocation {
    /// Explicit durations, s, one per segment (N − 1 open, N closed).
    Durations(Vec<f64>),
    /// From speed and acceleration limits: each segment of length L gets the time of a
    /// rest-to-rest trapezoidal profile, L/v + v/a if L ≥ v²/a, else 2√(L/a).
    Limits {
        /// v_max, m/s.
        max_speed: f64,
        /// a_max, m/s².
        max_acceleration: f64,
    },
}

/// Diagnostics of a minimum-snap solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveDiagnostics {
    /// Number of free knot derivatives per axis.
    pub unknowns: usize,
    /// Estimated condition number of the equilibrated system.
    pub condition_estimate: f64,
    /// Relative residual of the solve.
    pub relative_residual: f64,
    /// The snap cost ∫‖r⁽⁴⁾‖² dt of the result, m²/s⁷.
    pub snap_cost: f64,
}

/// A minimum-snap problem through waypoints; [`MinSnap::plan`] solves it.
///
/// # Example
/// ```
/// use aerobat_flat::{MinSnap, PositionTrajectory, TimeAllocation, Waypoint};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let waypoints = vec![
///     Waypoint::new(Vector3::new(0.0, 0.0, 1.0)),
///     Waypoint::new(Vector3::new(1.0, 1.0, 1.5)),
///     Waypoint::new(Vector3::new(2.0, 0.0, 1.0)),
/// ];
/// let path = MinSnap::new(waypoints, TimeAllocation::Durations(vec![2.0, 2.0])).plan()?;
/// assert_relative_eq!(path.position_jet(2.0)[0], Vector3::new(1.0, 1.0, 1.5), epsilon = 1e-12);
/// assert_relative_eq!(path.position_jet(4.0)[1].norm(), 0.0, epsilon = 1e-12); // at rest
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MinSnap {
    waypoints: Vec<Waypoint>,
    allocation: TimeAllocation,
    closed: bool,
    total_duration: Option<f64>,
    start_time: f64,
    condition_limit: f64,
    extrapolation: Option<Extrapolation>,
}

/// Default limit on the condition estimate.
const DEFAULT_CONDITION_LIMIT: f64 = 1e10;
/// Limit on the relative residual.
const RESIDUAL_LIMIT: f64 = 1e-10;

/// Where a knot derivative lives in the linear system.
#[derive(Debug, Clone, Copy)]
enum Slot {
    /// A free unknown (global index).
    Free(usize),
    /// A fixed value (scaled by hʲ).
    Fixed(Vector3<f64>),
}

impl MinSnap {
    /// A rest-to-rest, open problem through `waypoints` starting at t = 0.
    #[must_use]
    pub fn new(waypoints: Vec<Waypoint>, allocation: TimeAllocation) -> Self {
        Self {
            waypoints,
            allocation,
            closed: false,
            total_duration: None,
            start_time: 0.0,
            condition_limit: DEFAULT_CONDITION_LIMIT,
            extrapolation: None,
        }
    }

    /// Makes the path a closed loop: an extra segment returns from the last waypoint to the
    /// first and the wrap is an ordinary interior knot; the result repeats periodically. Do not
    /// repeat the first waypoint at the end (with [`TimeAllocation::Limits`] that would be a
    /// zero-length segment).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{MinSnap, PositionTrajectory, TimeAllocation, Waypoint};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let square: Vec<Waypoint> = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]
    ///     .iter()
    ///     .map(|&(x, y)| Waypoint::new(Vector3::new(x, y, 1.0)))
    ///     .collect();
    /// let lap = MinSnap::new(square, TimeAllocation::Durations(vec![1.5; 4])).closed().plan()?;
    /// let (a, b) = (lap.position_jet(0.4), lap.position_jet(0.4 + 6.0));
    /// assert_relative_eq!(a[3], b[3], epsilon = 1e-9); // periodic, jerk included
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    #[must_use]
    pub fn closed(mut self) -> Self {
        self.closed = true;
        self
    }

    /// Scales all allocated durations so that they sum to `total_duration` (s).
    #[must_use]
    pub fn with_total_duration(mut self, total_duration: f64) -> Self {
        self.total_duration = Some(total_duration);
        self
    }

    /// Starts the trajectory at `start_time` (s) instead of 0.
    #[must_use]
    pub fn with_start_time(mut self, start_time: f64) -> Self {
        self.start_time = start_time;
        self
    }

    /// Replaces the condition-estimate limit (default 1e10).
    #[must_use]
    pub fn with_condition_limit(mut self, limit: f64) -> Self {
        self.condition_limit = limit;
        self
    }

    /// Overrides the extrapolation (default: [`Extrapolation::Hold`] open,
    /// [`Extrapolation::Periodic`] closed).
    #[must_use]
    pub fn with_extrapolation(mut self, extrapolation: Extrapolation) -> Self {
        self.extrapolation = Some(extrapolation);
        self
    }

    fn segment_count(&self) -> usize {
        if self.closed {
            self.waypoints.len()
        } else {
            self.waypoints.len().saturating_sub(1)
        }
    }

    fn validate(&self) -> Result<(), PlanError> {
        if self.waypoints.len() < 2 {
            return Err(PlanError::TooFewWaypoints {
                count: self.waypoints.len(),
                required: 2,
            });
        }
        for w in &self.waypoints {
            check_finite_vector(&w.position_world, "waypoint position")?;
            if let Some(v) = &w.velocity_world {
                check_finite_vector(v, "waypoint velocity")?;
            }
            if let Some(a) = &w.acceleration_world {
                check_finite_vector(a, "waypoint acceleration")?;
            }
        }
        check_finite(self.start_time, "start time")?;
        if let Some(t) = self.total_duration {
            check_positive(t, "total duration")?;
        }
        check_positive(self.condition_limit, "condition limit")?;
        Ok(())
    }

    /// The segment durations (s) this problem allocates.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{MinSnap, TimeAllocation, Waypoint};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let w = vec![Waypoint::new(Vector3::zeros()), Waypoint::new(Vector3::new(4.0, 0.0, 0.0))];
    /// let p = MinSnap::new(w, TimeAllocation::Limits { max_speed: 2.0, max_acceleration: 1.0 });
    /// assert_relative_eq!(p.durations()?[0], 4.0); // L/v + v/a
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn durations(&self) -> Result<Vec<f64>, PlanError> {
        self.validate()?;
        let k = self.segment_count();
        let mut durations = match &self.allocation {
            TimeAllocation::Durations(d) => {
                if d.len() != k {
                    return Err(PlanError::CountMismatch {
                        what: "segment durations",
                        expected: k,
                        got: d.len(),
                    });
                }
                for v in d {
                    check_positive(*v, "segment duration")?;
                }
                d.clone()
            }
            TimeAllocation::Limits {
                max_speed,
                max_acceleration,
            } => {
                check_positive(*max_speed, "maximum speed")?;
                check_positive(*max_acceleration, "maximum acceleration")?;
                let (v, a) = (*max_speed, *max_acceleration);
                let n = self.waypoints.len();
                (0..k)
                    .map(|s| {
                        let length = (self.waypoints[(s + 1) % n].position_world
                            - self.waypoints[s].position_world)
                            .norm();
                        if length <= 0.0 {
                            Err(PlanError::ZeroLengthSegment { index: s })
                        } else if length >= v * v / a {
                            Ok(length / v + v / a)
                        } else {
                            Ok(2.0 * (length / a).sqrt())
                        }
                    })
                    .collect::<Result<Vec<_>, _>>()?
            }
        };
        if let Some(total) = self.total_duration {
            let sum: f64 = durations.iter().sum();
            for d in &mut durations {
                *d *= total / sum;
            }
        }
        Ok(durations)
    }

    /// Solves the problem.
    pub fn plan(&self) -> Result<PiecewisePolynomial, PlanError> {
        self.plan_with_diagnostics().map(|(p, _)| p)
    }

    /// Solves the problem and reports the conditioning of the solve.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{MinSnap, TimeAllocation, Waypoint};
    /// use nalgebra::Vector3;
    /// let w: Vec<Waypoint> = (0..100).map(|i| Waypoint::new(Vector3::new(i as f64, (i % 2) as f64, 1.0))).collect();
    /// let (path, diagnostics) = MinSnap::new(w, TimeAllocation::Durations(vec![1.0; 99])).plan_with_diagnostics()?;
    /// assert_eq!(path.segment_count(), 99);
    /// assert!(diagnostics.condition_estimate < 1e4 && diagnostics.relative_residual < 1e-14);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn plan_with_diagnostics(
        &self,
    ) -> Result<(PiecewisePolynomial, SolveDiagnostics), PlanError> {
        let durations = self.durations()?;
        let segments = durations.len();
        let n_way = self.waypoints.len();
        // Knot k (0..=segments; for closed loops knot `segments` is knot 0).
        let knot_count = n_way;
        let waypoint_of = |k: usize| k % n_way;
        let is_end = |k: usize| !self.closed && (k == 0 || k == segments);
        // Knot time scale h_k: the mean of the adjacent durations.
        let h: Vec<f64> = (0..knot_count)
            .map(|k| {
                let left = if k > 0 {
                    Some(durations[k - 1])
                } else if self.closed {
                    Some(durations[segments - 1])
                } else {
                    None
                };
                let right = if k < segments {
                    Some(durations[k])
                } else {
                    None
                };
                match (left, right) {
                    (Some(a), Some(b)) => 0.5 * (a + b),
                    (Some(a), None) | (None, Some(a)) => a,
                    (None, None) => 1.0,
                }
            })
            .collect();
        // Band order: open knots 0..=K in order; closed knots 1..K−1 then knot 0 as the border.
        let order: Vec<usize> = if self.closed {
            (1..knot_count).chain(core::iter::once(0)).collect()
        } else {
            (0..knot_count).collect()
        };
        // Fixed knot derivatives (physical units) or None when free.
        let fixed_value = |k: usize, j: usize| -> Option<Vector3<f64>> {
            let w = &self.waypoints[waypoint_of(k)];
            let given = match j {
                0 => Some(w.position_world),
                1 => w.velocity_world,
                2 => w.acceleration_world,
                _ => None,
            };
            given.or(if is_end(k) {
                Some(Vector3::zeros())
            } else {
                None
            })
        };
        let border_knot = if self.closed { Some(0) } else { None };
        let band_unknowns = order
            .iter()
            .filter(|k| Some(**k) != border_knot)
            .map(|&k| (1..4).filter(|&j| fixed_value(k, j).is_none()).count())
            .sum::<usize>();
        let mut slots = vec![[Slot::Fixed(Vector3::zeros()); 4]; knot_count];
        let mut next_band = 0;
        let mut border_unknowns = 0;
        for &k in &order {
            for (j, slot) in slots[k].iter_mut().enumerate() {
                *slot = match fixed_value(k, j) {
                    Some(v) => Slot::Fixed(v * h[k].powi(j as i32)),
                    None if Some(k) == border_knot => {
                        border_unknowns += 1;
                        Slot::Free(band_unknowns + border_unknowns - 1)
                    }
                    None => {
                        next_band += 1;
                        Slot::Free(next_band - 1)
                    }
                };
            }
        }
        let n = band_unknowns;
        let m = border_unknowns;
        let mut system = BandedSystem::new(n, m, 5);
        let mut rhs = Mat::<f64>::zeros(n + m, 3);
        let hermite = hermite_to_monomial();
        let gram = hermite_gram(&hermite);
        let t_ref = durations.iter().sum::<f64>() / segments as f64;
        for (s, &duration) in durations.iter().enumerate() {
            let (a, b) = (s, (s + 1) % knot_count);
            let weight = (t_ref / duration).powi(7);
            // The cost only sees position differences: measure both positions from the left
            // waypoint so that absolute coordinates do not enter the rounding.
            let origin = self.waypoints[waypoint_of(a)].position_world;
            let local = |l: usize| -> (Slot, f64) {
                let (k, j) = if l < 4 { (a, l) } else { (b, l - 4) };
                let slot = match (slots[k][j], j) {
                    (Slot::Fixed(v), 0) => Slot::Fixed(v - origin),
                    (slot, _) => slot,
                };
                (slot, (duration / h[k]).powi(j as i32))
            };
            for l in 0..8 {
                let (sl, dl) = local(l);
                let Slot::Free(il) = sl else { continue };
                for mm in 0..8 {
                    let (sm, dm) = local(mm);
                    let kv = weight * dl * dm * gram[(l, mm)];
                    match sm {
                        Slot::Free(im) => system.add_lower(il, im, kv),
                        Slot::Fixed(v) => {
                            for c in 0..3 {
                                rhs[(il, c)] -= kv * v[c];
                            }
                        }
                    }
                }
            }
        }
        let (solution, condition_estimate, relative_residual) = if n + m > 0 {
            let factor = system.factor()?;
            let condition_estimate = factor.condition_estimate(40);
            if !(condition_estimate <= self.condition_limit) {
                return Err(PlanError::IllConditioned {
                    condition_estimate,
                    limit: self.condition_limit,
                });
            }
            let (x, relative_residual) = factor.solve(&rhs);
            if !(relative_residual <= RESIDUAL_LIMIT) {
                return Err(PlanError::InaccurateSolve { relative_residual });
            }
            (x, condition_estimate, relative_residual)
        } else {
            (Mat::zeros(0, 3), 1.0, 0.0)
        };
        let value = |slot: Slot| -> Vector3<f64> {
            match slot {
                Slot::Fixed(v) => v,
                Slot::Free(i) => Vector3::new(solution[(i, 0)], solution[(i, 1)], solution[(i, 2)]),
            }
        };
        let mut coefficients = Vec::with_capacity(segments * 8);
        let mut knots = Vec::with_capacity(segments + 1);
        knots.push(self.start_time);
        for (s, &duration) in durations.iter().enumerate() {
            let (a, b) = (s, (s + 1) % knot_count);
            // Hermite data relative to the left waypoint (M maps constants to constants).
            let origin = self.waypoints[waypoint_of(a)].position_world;
            let mut x = [Vector3::zeros(); 8];
            for (l, xl) in x.iter_mut().enumerate() {
                let (k, j) = if l < 4 { (a, l) } else { (b, l - 4) };
                *xl = value(slots[k][j]) * (duration / h[k]).powi(j as i32);
            }
            x[0] = Vector3::zeros();
            x[4] -= origin;
            for i in 0..8 {
                let mut c = Vector3::zeros();
                for (l, xl) in x.iter().enumerate() {
                    c += xl * hermite[(i, l)];
                }
                coefficients.push(c);
            }
            // The constant term is the waypoint itself, exactly.
            coefficients[s * 8] = origin;
            let last = knots[knots.len() - 1];
            knots.push(last + duration);
        }
        let extrapolation = self.extrapolation.unwrap_or(if self.closed {
            Extrapolation::Periodic
        } else {
            Extrapolation::Hold
        });
        let poly = PiecewisePolynomial::new(knots, 7, coefficients, extrapolation)?;
        let diagnostics = SolveDiagnostics {
            unknowns: n + m,
            condition_estimate,
            relative_residual,
            snap_cost: poly.snap_cost(),
        };
        Ok((poly, diagnostics))
    }
}

/// The 8×8 matrix M mapping septic Hermite data x = (p(0), p′(0), p″(0), p‴(0), p(1), …, p‴(1))
/// on τ ∈ [0, 1] to the monomial coefficients c = M x.
pub(crate) fn hermite_to_monomial() -> SMatrix<f64, 8, 8> {
    // c_j = x_j / j! for j < 4; V·c_hi = x_right − W·c_lo with V[j][i] = (4+i)!/(4+i−j)!.
    let v = Matrix4::from_fn(|j, i| falling(4 + i, j));
    let v_inv = v
        .try_inverse()
        .expect("the septic Hermite interpolation matrix is invertible");
    let mut m = SMatrix::<f64, 8, 8>::zeros();
    let fact = [1.0, 1.0, 2.0, 6.0];
    for j in 0..4 {
        m[(j, j)] = 1.0 / fact[j];
    }
    // c_hi = V⁻¹ (x_right − W·D x_left), (W·D)[j][i] = falling(i, j)/i! for i ≥ j.
    for r in 0..4 {
        for col in 0..4 {
            m[(4 + r, 4 + col)] = v_inv[(r, col)];
            let mut acc = 0.0;
            for j in 0..4 {
                if col >= j {
                    acc += v_inv[(r, j)] * falling(col, j) / fact[col];
                }
            }
            m[(4 + r, col)] = -acc;
        }
    }
    m
}

/// The Gram matrix G = Mᵀ·G_mono·M of ∫₀¹ (p⁽⁴⁾)² dτ in the Hermite data.
pub(crate) fn hermite_gram(m: &SMatrix<f64, 8, 8>) -> SMatrix<f64, 8, 8> {
    let mono = SMatrix::<f64, 8, 8>::from_fn(|i, j| {
        if i >= 4 && j >= 4 {
            falling(i, 4) * falling(j, 4) / (i + j - 7) as f64
        } else {
            0.0
        }
    });
    m.transpose() * mono * m
}

#[cfg(test)]
mod tests;
