//! Run metrics computed online from the trace rows (no trace needs to be kept): position-error
//! statistics and settling time, twist convergence, minimal margins, saturation time, peak rotor
//! force and control effort.
//!
//! Definitions (rows at t₀ … t_N, ‖d‖ the position error norm):
//! - `rms_position_error` = √(∫‖d‖² dt / (t_N − t₀)) by the trapezoidal rule (‖d(t₀)‖ for a run
//!   of zero length);
//! - `settling_time` = the earliest t_s − t₀ with ‖d(t_k)‖ < threshold for every row t_k ≥ t_s,
//!   `None` when the last row is not below it;
//! - `saturated_time` = Σ (t_{k+1} − t_k) over steps whose starting row is saturated
//!   (`saturation > 0`);
//! - `thrust_effort` = ∫ f² dt (N²·s) and `torque_effort` = ∫ ‖τ‖² dt (N²·m²·s) of the wrench
//!   the plant receives, trapezoidal rule;
//! - margins and α are from every row; `peak_rotor_force` = max over rows and rotors of Fᵢ.

use aerobat_core::{Diagnostics, Wrench};

use crate::trace::{HalfTurn, TraceRow};

/// What the metrics read of one instant (the fields of a [`TraceRow`] they use, with the tilt
/// and |twist| as [`HalfTurn`]s).
pub(crate) struct StepValues<'a> {
    pub(crate) t: f64,
    pub(crate) position_error_world: &'a nalgebra::Vector3<f64>,
    pub(crate) tilt: HalfTurn,
    pub(crate) twist: HalfTurn,
    pub(crate) wrench: &'a Wrench,
    pub(crate) rotor_forces: &'a [f64; 4],
    pub(crate) saturation: f64,
    pub(crate) diagnostics: &'a Diagnostics,
}

/// The metrics of one run (or of the part of it before a failure).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Number of rows seen.
    pub rows: usize,
    /// Time of the first row, s.
    pub t_start: f64,
    /// Time of the last row, s.
    pub t_end: f64,
    /// max ‖d‖, m.
    pub max_position_error: f64,
    /// RMS of ‖d‖ over time, m.
    pub rms_position_error: f64,
    /// ‖d‖ at the last row, m.
    pub final_position_error: f64,
    /// Time from the first row after which ‖d‖ stays below the threshold, s.
    pub settling_time: Option<f64>,
    /// The settling threshold used, m.
    pub settling_threshold: f64,
    /// max |δ| (true twist error), rad.
    pub max_twist_error: f64,
    /// |δ| at the last row, rad.
    pub final_twist_error: f64,
    /// max α (true tilt error), rad.
    pub max_tilt_angle: f64,
    /// Minimum of the controller's free-fall margin, m/s².
    pub min_free_fall_margin: f64,
    /// Minimum of the controller's singularity margin.
    pub min_singularity_margin: f64,
    /// Time spent saturated, s.
    pub saturated_time: f64,
    /// Largest rotor force, N.
    pub peak_rotor_force: f64,
    /// ∫ f² dt, N²·s.
    pub thrust_effort: f64,
    /// ∫ ‖τ‖² dt, N²·m²·s.
    pub torque_effort: f64,
}

/// Values carried from the previous row for the time integrals.
#[derive(Debug, Clone, Copy)]
struct Previous {
    t: f64,
    error_sq: f64,
    thrust_sq: f64,
    torque_sq: f64,
    saturated: bool,
}

/// Accumulates [`Metrics`] row by row.
///
/// # Example
/// ```
/// use aerobat_core::{Actuation, Diagnostics, ReferenceSample, RigidBodyState, Wrench, standard_gravity};
/// use aerobat_sim::{MetricsAccumulator, TraceRow};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let mut acc = MetricsAccumulator::new(0.01);
/// for (t, e) in [(0.0, 0.3), (1.0, 0.1), (2.0, 0.0)] {
///     let x = RigidBodyState::at_rest(Vector3::new(e, 0.0, 0.0));
///     acc.record(&TraceRow::new(t, &x, &r, &Wrench::default(), &Actuation::default(), &Diagnostics::default()));
/// }
/// let m = acc.finish().unwrap();
/// assert_relative_eq!(m.max_position_error, 0.3);
/// assert_eq!(m.settling_time, Some(2.0));
/// assert_relative_eq!(m.rms_position_error, ((0.09 + 0.01) / 2.0 / 2.0 + 0.01 / 2.0 / 2.0_f64).sqrt());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct MetricsAccumulator {
    metrics: Metrics,
    previous: Option<Previous>,
    settled_since: Option<f64>,
    error_sq_integral: f64,
    /// The largest |δ| so far, with its key.
    max_twist: (f64, HalfTurn),
    final_twist: HalfTurn,
    /// The largest α so far, with its key.
    max_tilt: (f64, HalfTurn),
}

impl MetricsAccumulator {
    /// An empty accumulator with the settling threshold `settling_threshold` (m).
    #[must_use]
    pub fn new(settling_threshold: f64) -> Self {
        Self {
            metrics: Metrics {
                rows: 0,
                t_start: 0.0,
                t_end: 0.0,
                max_position_error: 0.0,
                rms_position_error: 0.0,
                final_position_error: 0.0,
                settling_time: None,
                settling_threshold,
                max_twist_error: 0.0,
                final_twist_error: 0.0,
                max_tilt_angle: 0.0,
                min_free_fall_margin: f64::INFINITY,
                min_singularity_margin: f64::INFINITY,
                saturated_time: 0.0,
                peak_rotor_force: f64::NEG_INFINITY,
                thrust_effort: 0.0,
                torque_effort: 0.0,
            },
            previous: None,
            settled_since: None,
            error_sq_integral: 0.0,
            max_twist: (0.0, HalfTurn::new(0.0, 1.0)),
            final_twist: HalfTurn::new(0.0, 1.0),
            max_tilt: (0.0, HalfTurn::new(0.0, 1.0)),
        }
    }

    /// Takes the next row (rows in time order).
    pub fn record(&mut self, row: &TraceRow) {
        self.record_step(&StepValues {
            t: row.t,
            position_error_world: &row.position_error_world,
            tilt: HalfTurn::from_angle(row.tilt_angle),
            twist: HalfTurn::from_angle(row.twist_angle),
            wrench: &row.wrench_cmd,
            rotor_forces: &row.rotor_forces,
            saturation: row.saturation,
            diagnostics: &row.diagnostics,
        });
    }

    /// [`MetricsAccumulator::record`] from the values a row would be built from.
    #[inline]
    pub(crate) fn record_step(&mut self, step: &StepValues<'_>) {
        let m = &mut self.metrics;
        let error = step.position_error_world.norm();
        let error_sq = error * error;
        let thrust_sq = step.wrench.thrust * step.wrench.thrust;
        let torque_sq = step.wrench.torque_body.norm_squared();
        let saturated = step.saturation > 0.0;
        if m.rows == 0 {
            m.t_start = step.t;
        }
        m.rows += 1;
        m.t_end = step.t;
        m.max_position_error = m.max_position_error.max(error);
        m.final_position_error = error;
        // The angles are compared by key and taken (atan2) once, in `finish`.
        let twist_key = step.twist.key();
        if twist_key > self.max_twist.0 {
            self.max_twist = (twist_key, step.twist);
        }
        self.final_twist = step.twist;
        let tilt_key = step.tilt.key();
        if tilt_key > self.max_tilt.0 {
            self.max_tilt = (tilt_key, step.tilt);
        }
        m.min_free_fall_margin = m
            .min_free_fall_margin
            .min(step.diagnostics.free_fall_margin);
        m.min_singularity_margin = m
            .min_singularity_margin
            .min(step.diagnostics.singularity_margin);
        for &f in step.rotor_forces {
            m.peak_rotor_force = m.peak_rotor_force.max(f);
        }
        if let Some(p) = self.previous {
            let h = step.t - p.t;
            self.error_sq_integral += 0.5 * h * (p.error_sq + error_sq);
            m.thrust_effort += 0.5 * h * (p.thrust_sq + thrust_sq);
            m.torque_effort += 0.5 * h * (p.torque_sq + torque_sq);
            if p.saturated {
                m.saturated_time += h;
            }
        }
        if error < m.settling_threshold {
            self.settled_since.get_or_insert(step.t);
        } else {
            self.settled_since = None;
        }
        self.previous = Some(Previous {
            t: step.t,
            error_sq,
            thrust_sq,
            torque_sq,
            saturated,
        });
    }

    /// The metrics so far, or `None` before the first row.
    #[must_use]
    pub fn finish(&self) -> Option<Metrics> {
        if self.metrics.rows == 0 {
            return None;
        }
        let mut m = self.metrics;
        let span = m.t_end - m.t_start;
        m.rms_position_error = if span > 0.0 {
            (self.error_sq_integral / span).sqrt()
        } else {
            m.final_position_error
        };
        m.settling_time = self.settled_since.map(|t| t - m.t_start);
        m.max_twist_error = self.max_twist.1.angle();
        m.final_twist_error = self.final_twist.angle();
        m.max_tilt_angle = self.max_tilt.1.angle();
        Some(m)
    }
}
