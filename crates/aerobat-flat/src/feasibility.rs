//! Feasibility scan of a planned reference over an interval: the distance to free fall (minimum
//! specific thrust), the largest body rate, angular acceleration and torque, the rotor forces
//! through an allocation matrix when limits are given, the heading margin, and the first
//! instant where the reference is undefined. Grid minima of the two singularity margins are
//! refined by golden-section search, so a singular instant between grid points is still found.

use aerobat_core::{ReferenceError, RigidBodyParams, Wrench};
use nalgebra::{Matrix4, Vector4};

use crate::PlanError;
use crate::flat::FlatReference;
use crate::trajectory::PositionTrajectory;

/// The rotor envelope a feasibility scan checks a reference against: the allocation
/// [f, τˣ, τʸ, τᶻ] = A·[F₁, …, F₄] and the force limits of each rotor (the plant's
/// `RotorLimits` is the limits alone).
///
/// # Example
/// ```
/// use aerobat_core::Wrench;
/// use aerobat_flat::RotorEnvelope;
/// use approx::assert_relative_eq;
/// use nalgebra::{Matrix4, Vector3};
/// let (a, b) = (0.2, 0.01);
/// let alloc = Matrix4::new(1.0, 1.0, 1.0, 1.0, a, -a, 0.0, 0.0, 0.0, 0.0, a, -a, b, b, -b, -b);
/// let limits = RotorEnvelope::new(alloc, 0.0, 10.0)?;
/// let f = limits.forces(&Wrench::new(8.0, Vector3::zeros()));
/// assert_relative_eq!(f.sum(), 8.0, epsilon = 1e-12);
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorEnvelope {
    allocation: Matrix4<f64>,
    allocation_inverse: Matrix4<f64>,
    min_force: f64,
    max_force: f64,
}

impl RotorEnvelope {
    /// Validates the allocation (finite, invertible) and the limits (finite, min < max), N.
    pub fn new(
        allocation: Matrix4<f64>,
        min_force: f64,
        max_force: f64,
    ) -> Result<Self, PlanError> {
        if !allocation.iter().all(|v| v.is_finite()) {
            return Err(PlanError::NonFinite {
                what: "allocation matrix",
            });
        }
        crate::check_finite(min_force, "minimum rotor force")?;
        crate::check_finite(max_force, "maximum rotor force")?;
        if max_force <= min_force {
            return Err(PlanError::InvalidInterval {
                start: min_force,
                end: max_force,
            });
        }
        let allocation_inverse = allocation
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or(PlanError::SingularAllocation)?;
        let scale = allocation.amax() * allocation_inverse.amax();
        if !(scale < 1e12) {
            return Err(PlanError::SingularAllocation);
        }
        Ok(Self {
            allocation,
            allocation_inverse,
            min_force,
            max_force,
        })
    }

    /// The rotor forces A⁻¹·[f, τ] that produce `wrench`, N.
    #[must_use]
    pub fn forces(&self, wrench: &Wrench) -> Vector4<f64> {
        self.allocation_inverse
            * Vector4::new(
                wrench.thrust,
                wrench.torque_body.x,
                wrench.torque_body.y,
                wrench.torque_body.z,
            )
    }

    /// The allocation matrix A.
    #[must_use]
    pub fn allocation(&self) -> &Matrix4<f64> {
        &self.allocation
    }

    /// (minimum, maximum) rotor force, N.
    #[must_use]
    pub fn limits(&self) -> (f64, f64) {
        (self.min_force, self.max_force)
    }
}

/// An extreme value and the instant it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// The value (units of the quantity).
    pub value: f64,
    /// Time, s.
    pub t: f64,
}

/// An extreme rotor force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorExtremum {
    /// The force, N.
    pub force: f64,
    /// The rotor index (0-based, the allocation's column).
    pub rotor: usize,
    /// Time, s.
    pub t: f64,
}

/// Rotor forces over the scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorReport {
    /// The smallest rotor force.
    pub min: RotorExtremum,
    /// The largest rotor force.
    pub max: RotorExtremum,
    /// The first sample outside [min_force, max_force], if any.
    pub first_violation: Option<RotorExtremum>,
    /// Number of samples with a rotor outside its limits.
    pub violating_samples: usize,
}

/// The result of [`scan`].
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibilityReport {
    /// Scan start, s.
    pub t_start: f64,
    /// Scan end, s.
    pub t_end: f64,
    /// Number of grid samples.
    pub samples: usize,
    /// The smallest specific thrust ‖r̈_R − g‖ (distance to free fall), m/s², grid and refined.
    pub min_specific_thrust: Extremum,
    /// The largest specific thrust, m/s².
    pub max_specific_thrust: Extremum,
    /// The largest ‖ω̄_R‖, rad/s (over the samples that succeeded).
    pub max_body_rate: Option<Extremum>,
    /// The largest ‖ω̄̇_R‖, rad/s².
    pub max_angular_acceleration: Option<Extremum>,
    /// The largest nominal torque ‖τ_R‖, N·m.
    pub max_torque: Option<Extremum>,
    /// The smallest heading margin (grid and refined); `None` for the minimal-rotation heading.
    pub min_heading_margin: Option<Extremum>,
    /// Rotor forces, when limits were given.
    pub rotors: Option<RotorReport>,
    /// The earliest instant at which sampling failed (grid or refined minimum), with its error.
    pub first_failure: Option<ReferenceError>,
    /// Number of grid samples that failed.
    pub failed_samples: usize,
}

impl FeasibilityReport {
    /// `true` when no sample failed and no rotor left its limits.
    #[must_use]
    pub fn is_feasible(&self) -> bool {
        self.first_failure.is_none() && self.rotors.is_none_or(|r| r.first_violation.is_none())
    }
}

fn error_time(e: &ReferenceError) -> f64 {
    match e {
        ReferenceError::FreeFall { t, .. }
        | ReferenceError::HeadingUndefined { t, .. }
        | ReferenceError::NonFinite { t } => *t,
    }
}

fn update_max(slot: &mut Option<Extremum>, value: f64, t: f64) {
    if slot.is_none_or(|e| value > e.value) {
        *slot = Some(Extremum { value, t });
    }
}

/// Golden-section search for a minimum of `f` on [a, b].
fn golden_min(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
        if (b - a).abs() <= 1e-12 * (1.0 + a.abs()) {
            break;
        }
    }
    if fc < fd { (c, fc) } else { (d, fd) }
}

/// Scans `reference` on t_start, t_start + dt, …, t_end (the end included) for a vehicle with
/// `params`, and through `rotors` when given.
///
/// # Example
/// ```
/// use aerobat_core::{RigidBodyParams, standard_gravity};
/// use aerobat_flat::{Circle, FlatReference, Heading, scan};
/// let loop_ref = FlatReference::new(Circle::default_vertical_loop(), Heading::Velocity, standard_gravity())?;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let period = Circle::default_vertical_loop().period();
/// let report = scan(&loop_ref, 0.0, period, 1e-3, &params, None)?;
/// assert!(report.is_feasible());
/// assert!((report.min_specific_thrust.value - 9.81).abs() < 1e-6); // g at the top
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn scan<T: PositionTrajectory>(
    reference: &FlatReference<T>,
    t_start: f64,
    t_end: f64,
    dt: f64,
    params: &RigidBodyParams,
    rotors: Option<&RotorEnvelope>,
) -> Result<FeasibilityReport, PlanError> {
    if !(t_start.is_finite() && t_end.is_finite() && t_end >= t_start) {
        return Err(PlanError::InvalidInterval {
            start: t_start,
            end: t_end,
        });
    }
    crate::check_positive(dt, "scan step")?;
    let steps = ((t_end - t_start) / dt).ceil().max(0.0) as usize;
    let samples = steps + 1;
    let time = |i: usize| {
        if i == steps {
            t_end
        } else {
            t_start + i as f64 * dt
        }
    };
    let mut thrust_grid = Vec::with_capacity(samples);
    let mut heading_grid: Vec<Option<f64>> = Vec::with_capacity(samples);
    let mut max_body_rate = None;
    let mut max_angular_acceleration = None;
    let mut max_torque = None;
    let mut rotor_min: Option<RotorExtremum> = None;
    let mut rotor_max: Option<RotorExtremum> = None;
    let mut first_violation = None;
    let mut violating_samples = 0;
    let mut first_failure: Option<ReferenceError> = None;
    let mut failed_samples = 0;
    for i in 0..samples {
        let t = time(i);
        thrust_grid.push(reference.free_fall_margin(t));
        heading_grid.push(reference.heading_margin(t));
        match reference.sample_with_margins(t) {
            Ok(s) => {
                let r = &s.reference;
                update_max(&mut max_body_rate, r.omega_derivatives[0].norm(), t);
                update_max(
                    &mut max_angular_acceleration,
                    r.omega_derivatives[1].norm(),
                    t,
                );
                let wrench = r.nominal_wrench(params);
                update_max(&mut max_torque, wrench.torque_body.norm(), t);
                if let Some(limits) = rotors {
                    let f = limits.forces(&wrench);
                    let mut violated = None;
                    for (k, &force) in f.iter().enumerate() {
                        let e = RotorExtremum { force, rotor: k, t };
                        if rotor_min.is_none_or(|m| force < m.force) {
                            rotor_min = Some(e);
                        }
                        if rotor_max.is_none_or(|m| force > m.force) {
                            rotor_max = Some(e);
                        }
                        if violated.is_none()
                            && !(force >= limits.min_force && force <= limits.max_force)
                        {
                            violated = Some(e);
                        }
                    }
                    if let Some(v) = violated {
                        violating_samples += 1;
                        first_violation.get_or_insert(v);
                    }
                }
            }
            Err(e) => {
                failed_samples += 1;
                first_failure.get_or_insert(e);
            }
        }
    }
    let mut min_specific_thrust = Extremum {
        value: f64::INFINITY,
        t: t_start,
    };
    let mut max_specific_thrust = Extremum {
        value: f64::NEG_INFINITY,
        t: t_start,
    };
    for (i, v) in thrust_grid.iter().enumerate() {
        if *v < min_specific_thrust.value {
            min_specific_thrust = Extremum {
                value: *v,
                t: time(i),
            };
        }
        if *v > max_specific_thrust.value {
            max_specific_thrust = Extremum {
                value: *v,
                t: time(i),
            };
        }
    }
    let mut min_heading_margin: Option<Extremum> = None;
    for (i, v) in heading_grid.iter().enumerate() {
        if let Some(v) = v
            && min_heading_margin.is_none_or(|m| *v < m.value)
        {
            min_heading_margin = Some(Extremum {
                value: *v,
                t: time(i),
            });
        }
    }
    // Refine the local minima of both margins between grid points.
    let thresholds = *reference.thresholds();
    let mut refined_failures: Vec<f64> = Vec::new();
    let local_minima = |values: &[f64]| -> Vec<usize> {
        (0..values.len())
            .filter(|&i| {
                let left = if i > 0 { values[i - 1] } else { f64::INFINITY };
                let right = values.get(i + 1).copied().unwrap_or(f64::INFINITY);
                values[i].is_finite() && values[i] <= left && values[i] <= right
            })
            .collect()
    };
    let bracket = |i: usize| (time(i.saturating_sub(1)), time((i + 1).min(steps)));
    let thrust_fn = |t: f64| reference.free_fall_margin(t);
    for i in local_minima(&thrust_grid) {
        let (a, b) = bracket(i);
        let (t, v) = golden_min(&thrust_fn, a, b);
        if v < min_specific_thrust.value {
            min_specific_thrust = Extremum { value: v, t };
        }
        if v < thresholds.free_fall_margin {
            refined_failures.push(t);
        }
    }
    let heading_values: Vec<f64> = heading_grid
        .iter()
        .map(|v| v.unwrap_or(f64::INFINITY))
        .collect();
    let heading_fn = |t: f64| reference.heading_margin(t).unwrap_or(f64::INFINITY);
    for i in local_minima(&heading_values) {
        let (a, b) = bracket(i);
        let (t, v) = golden_min(&heading_fn, a, b);
        if let Some(m) = &mut min_heading_margin
            && v < m.value
        {
            *m = Extremum { value: v, t };
        }
        if v < thresholds.heading_margin {
            refined_failures.push(t);
        }
    }
    for t in refined_failures {
        if let Err(e) = reference.sample_with_margins(t)
            && first_failure.as_ref().is_none_or(|f| t < error_time(f))
        {
            first_failure = Some(e);
        }
    }
    let rotors = match (rotors, rotor_min, rotor_max) {
        (Some(_), Some(min), Some(max)) => Some(RotorReport {
            min,
            max,
            first_violation,
            violating_samples,
        }),
        _ => None,
    };
    Ok(FeasibilityReport {
        t_start,
        t_end,
        samples,
        min_specific_thrust,
        max_specific_thrust,
        max_body_rate,
        max_angular_acceleration,
        max_torque,
        min_heading_margin,
        rotors,
        first_failure,
        failed_samples,
    })
}
