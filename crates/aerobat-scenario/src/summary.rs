//! What a run's numbers are: the [`Summary`] of one run (what `summary.json` holds, with the
//! [`Failure`] of a failed run and the [`IntegralSummary`] of the integral laws' final states),
//! and [`fly`], which plans, runs and summarizes a scenario into any trace sink.

use std::time::Instant;

use aerobat_control::Pole;
use aerobat_sim::{Metrics, RunReport, SimError, TraceSink};

use crate::run::{Overrides, Prepared};
use crate::{Scenario, ScenarioError};

/// Plans `scenario` with `overrides`, runs it into `sink` and returns its summary (the
/// `summary.json` of `aerobat fly`, wall time included); a scenario that cannot be planned is
/// a [`ScenarioError`] naming the key, a run that fails in flight a summary saying where and
/// why. Pass `&mut ()` to keep no rows (the metrics are computed from every step anyway).
///
/// # Example
/// ```
/// use aerobat_scenario::{Overrides, Scenario, fly};
/// let paper = Scenario::resolve("paper")?;
/// let summary = fly(&paper, Overrides { duration: Some(1.0), ..Overrides::default() }, &mut ())?;
/// assert_eq!(summary.controller, "dynamic");
/// assert_eq!(summary.steps, 1000);
/// # Ok::<(), aerobat_scenario::ScenarioError>(())
/// ```
pub fn fly<S: TraceSink + ?Sized>(
    scenario: &Scenario,
    overrides: Overrides,
    sink: &mut S,
) -> Result<Summary, ScenarioError> {
    let prepared = Prepared::new(scenario.clone(), overrides)?;
    let start = Instant::now();
    let report = prepared.run(sink);
    Ok(Summary::new(
        &prepared,
        &report,
        start.elapsed().as_secs_f64(),
    ))
}

/// Where a failed run stopped and why.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Failure {
    /// Start of the failing step, s.
    pub t: Option<f64>,
    /// Time of the failing evaluation, s.
    pub stage_t: Option<f64>,
    /// The cause, in words.
    pub cause: String,
}

/// The result of one run, as written to `summary.json` (docs/output-format.md).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// Controller kind.
    pub controller: String,
    /// Poles actually used (rad/s).
    pub poles: serde_json::Value,
    /// Integration step, s.
    pub dt: f64,
    /// Planned duration, s.
    pub duration: f64,
    /// Sampled-data period, s (null = continuous-time feedback).
    pub control_period: Option<f64>,
    /// "completed", "failed" or "interrupted" (stopped by SIGINT/SIGTERM: the metrics cover
    /// the rows written).
    pub status: String,
    /// Stopped by a signal before the end (`status` is then "interrupted").
    #[serde(default)]
    pub interrupted: bool,
    /// Where and why a failed run stopped (null when completed).
    pub failure: Option<Failure>,
    /// Time of the last row, s.
    pub t_end: f64,
    /// Integration steps.
    pub steps: usize,
    /// max ‖d‖, m.
    pub max_position_error: Option<f64>,
    /// RMS ‖d‖ over time, m.
    pub rms_position_error: Option<f64>,
    /// ‖d‖ at the end, m.
    pub final_position_error: Option<f64>,
    /// Time after which ‖d‖ stays below the settling threshold, s.
    pub settling_time: Option<f64>,
    /// The settling threshold, m.
    pub settling_threshold: f64,
    /// max |δ|, rad.
    pub max_twist_error: Option<f64>,
    /// |δ| at the end, rad.
    pub final_twist_error: Option<f64>,
    /// max α, rad.
    pub max_tilt_angle: Option<f64>,
    /// Minimum free-fall margin (specific thrust the law uses), m/s².
    pub min_free_fall_margin: Option<f64>,
    /// Minimum distance to the law's own singular set (see `singularity_margin_definition`, the law's own).
    pub min_singularity_margin: Option<f64>,
    /// What the singularity margin measures.
    pub singularity_margin_definition: String,
    /// Time with at least one rotor saturated, s.
    pub saturated_time: Option<f64>,
    /// Largest rotor force, N.
    pub peak_rotor_force: Option<f64>,
    /// Wall-clock time of the simulation, s.
    pub wall_time_s: f64,
    /// The integral and estimator states at the end, for the laws that have them (absent
    /// otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integral: Option<IntegralSummary>,
}

/// The final integral and estimator states of a run (`summary.json`'s `integral`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IntegralSummary {
    /// ∫d dt (world; ∫d̄ dt in reference coordinates for the quasi-static law), m·s.
    pub position_integral: [f64; 3],
    /// ∫δ dt, rad·s.
    pub twist_integral: f64,
    /// The estimated thrust scale k̂ (1 without the estimate).
    pub thrust_scale: f64,
    /// The estimated additive acceleration â, world, m/s².
    pub disturbance: [f64; 3],
}

impl From<&aerobat_core::IntegralReport> for IntegralSummary {
    fn from(r: &aerobat_core::IntegralReport) -> Self {
        let (q, a) = (&r.position_integral, &r.disturbance_world);
        Self {
            position_integral: [q.x, q.y, q.z],
            twist_integral: r.twist_integral,
            thrust_scale: r.thrust_scale,
            disturbance: [a.x, a.y, a.z],
        }
    }
}

/// Whether `report` ended because its sink stopped it: `TraceSink::record` returned
/// [`SimError::Trace`] of kind [`std::io::ErrorKind::Interrupted`] (the CLI's sink does on a
/// signal).
#[must_use]
pub fn is_interrupted(report: &RunReport) -> bool {
    matches!(
        report.error(),
        Some(SimError::Trace {
            kind: std::io::ErrorKind::Interrupted,
            ..
        })
    )
}

/// A finite value or `None`.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Summary {
    /// The summary of a run of `prepared` that took `wall_time_s`.
    #[must_use]
    pub fn new(prepared: &Prepared, report: &RunReport, wall_time_s: f64) -> Self {
        let m: Option<&Metrics> = report.metrics.as_ref();
        let get = |f: fn(&Metrics) -> f64| m.and_then(|m| finite(f(m)));
        let interrupted = is_interrupted(report);
        let failure = report.error().filter(|_| !interrupted).map(|e| Failure {
            t: e.t(),
            stage_t: e.stage_t(),
            cause: e.to_string(),
        });
        Self {
            scenario: prepared.scenario.name.clone(),
            description: prepared.scenario.description.clone(),
            controller: prepared.controller.name().to_string(),
            poles: poles_json(&prepared.poles),
            dt: prepared.config.dt,
            duration: prepared.config.duration,
            control_period: prepared.config.control_period,
            status: if report.is_completed() {
                "completed"
            } else if interrupted {
                "interrupted"
            } else {
                "failed"
            }
            .to_string(),
            interrupted,
            failure,
            t_end: report.t_end,
            steps: report.steps,
            max_position_error: get(|m| m.max_position_error),
            rms_position_error: get(|m| m.rms_position_error),
            final_position_error: get(|m| m.final_position_error),
            settling_time: m.and_then(|m| m.settling_time),
            settling_threshold: prepared.config.settling_threshold,
            max_twist_error: get(|m| m.max_twist_error),
            final_twist_error: get(|m| m.final_twist_error),
            max_tilt_angle: get(|m| m.max_tilt_angle),
            min_free_fall_margin: get(|m| m.min_free_fall_margin),
            min_singularity_margin: get(|m| m.min_singularity_margin),
            singularity_margin_definition: prepared.law.singularity_margin_meaning().to_string(),
            saturated_time: get(|m| m.saturated_time),
            peak_rotor_force: get(|m| m.peak_rotor_force),
            wall_time_s,
            integral: report.final_integral.as_ref().map(IntegralSummary::from),
        }
    }

    /// `true` when the run completed.
    #[must_use]
    pub fn is_completed(&self) -> bool {
        self.status == "completed"
    }

    /// A few lines for a person.
    #[must_use]
    pub fn human(&self) -> String {
        let num = |v: Option<f64>, unit: &str| match v {
            Some(v) => format!("{} {unit}", short(v)),
            None => "n/a".to_string(),
        };
        let mut s = String::new();
        let status = match &self.failure {
            None => format!(
                "completed ({} s simulated, {} steps of {} s)",
                short(self.t_end),
                self.steps,
                self.dt
            ),
            Some(f) => format!(
                "FAILED at t = {} s: {}",
                f.stage_t.or(f.t).map_or("?".to_string(), short),
                f.cause
            ),
        };
        s.push_str(&format!(
            "{} with the {} controller (poles {})\n",
            self.scenario,
            self.controller,
            poles_text(&self.poles)
        ));
        s.push_str(&format!("  status          {status}\n"));
        s.push_str(&format!(
            "  position error  max {} · RMS {} · final {}\n",
            num(self.max_position_error, "m"),
            num(self.rms_position_error, "m"),
            num(self.final_position_error, "m"),
        ));
        s.push_str(&format!(
            "  twist error     max {} · final {}; max tilt {}\n",
            num(self.max_twist_error, "rad"),
            num(self.final_twist_error, "rad"),
            num(self.max_tilt_angle, "rad"),
        ));
        s.push_str(&format!(
            "  min margins     free fall {} · singularity {} [{}]\n",
            num(self.min_free_fall_margin, "m/s²"),
            num(self.min_singularity_margin, ""),
            self.singularity_margin_definition
        ));
        s.push_str(&format!(
            "  saturation      {} · peak rotor force {}\n",
            num(self.saturated_time, "s"),
            num(self.peak_rotor_force, "N"),
        ));
        s.push_str(&format!("  wall time       {:.3} s\n", self.wall_time_s));
        s
    }
}

/// `v` with 4 significant digits.
///
/// # Example
/// ```
/// assert_eq!(aerobat_scenario::short(1.23456), "1.235");
/// assert_eq!(aerobat_scenario::short(4.1e-7), "4.100e-7");
/// ```
#[must_use]
pub fn short(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else if (1e-3..1e5).contains(&v.abs()) {
        let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// The poles as JSON, one key per list: numbers for real poles, `{re, im}` for pairs.
fn poles_json(lists: &[(&'static str, Vec<Pole>)]) -> serde_json::Value {
    lists
        .iter()
        .map(|(name, poles)| {
            let value = serde_json::to_value(poles).unwrap_or(serde_json::Value::Null);
            ((*name).to_string(), value)
        })
        .collect::<serde_json::Map<_, _>>()
        .into()
}

/// The poles in one line, e.g. `position [-1.5, -1.5, -1.5, -1.5], delta [-1.5, -1.5]`.
fn poles_text(p: &serde_json::Value) -> String {
    match p.as_object() {
        Some(map) => map
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", "),
        None => p.to_string(),
    }
}
