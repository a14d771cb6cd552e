//! Monte Carlo campaigns one run at a time: run k of a campaign with master seed s draws its
//! [`Perturbation`] from the generator `aerobat_sim::campaign::run_rng(s, k)` ([`perturbation`])
//! and flies it ([`run`]), so any process can fly any subset of the runs; [`CampaignStats`]
//! collects what the summary needs from runs in any grouping, and shards merged with
//! [`CampaignStats::merge`] give the same [`CampaignSummary`], bit for bit, as one process
//! that flew every run (the percentiles sort their values before summing). The rows of the
//! CLI's `runs.csv` are [`CampaignRun::record`] under [`RUNS_COLUMNS`].

use aerobat_sim::campaign::run_rng;
use aerobat_sim::random::{in_ball, relative, uniform};
use aerobat_sim::{Percentiles, RunReport};
use nalgebra::Vector3;

use crate::run::{Perturbation, Prepared};
use crate::{CampaignSpec, short};

/// The perturbation of run `index` of a campaign with `master_seed` over `spec`'s spreads.
///
/// # Example
/// ```
/// use aerobat_scenario::{Scenario, campaign::perturbation};
/// let spec = Scenario::resolve("paper")?.campaign;
/// assert_eq!(perturbation(&spec, 1, 7), perturbation(&spec, 1, 7));
/// assert_ne!(perturbation(&spec, 1, 7), perturbation(&spec, 1, 8));
/// # Ok::<(), aerobat_scenario::ScenarioError>(())
/// ```
#[must_use]
pub fn perturbation(spec: &CampaignSpec, master_seed: u64, index: usize) -> Perturbation {
    let rng = &mut run_rng(master_seed, index);
    Perturbation {
        mass_scale: relative(rng, 1.0, spec.mass),
        inertia_scale: relative(rng, 1.0, spec.inertia),
        arm_length_scale: relative(rng, 1.0, spec.arm_length),
        torque_coefficient_scale: relative(rng, 1.0, spec.torque_coefficient),
        position: in_ball(rng, spec.initial_position),
        velocity: in_ball(rng, spec.initial_velocity),
        delta: uniform(rng, -spec.initial_delta, spec.initial_delta),
        tilt: uniform(rng, 0.0, spec.initial_tilt),
        tilt_azimuth: uniform(rng, 0.0, std::f64::consts::TAU),
        wind: if spec.wind > 0.0 {
            in_ball(rng, spec.wind)
        } else {
            Vector3::zeros()
        },
    }
}

/// Flies run `index` of the campaign of `prepared` with `master_seed` (its perturbation from
/// [`perturbation`], no trace kept); the same numbers whichever process flies it, alone or
/// among others.
///
/// # Example
/// ```
/// use aerobat_scenario::{Overrides, Prepared, Scenario, campaign};
/// let overrides = Overrides { duration: Some(0.5), ..Overrides::default() };
/// let prepared = Prepared::new(Scenario::resolve("hover")?, overrides)?;
/// let third = campaign::run(&prepared, 42, 3);
/// assert_eq!(third.index, 3);
/// assert_eq!(third, campaign::run(&prepared, 42, 3));
/// # Ok::<(), aerobat_scenario::ScenarioError>(())
/// ```
#[must_use]
pub fn run(prepared: &Prepared, master_seed: u64, index: usize) -> CampaignRun {
    let spec = &prepared.scenario.campaign;
    let perturbation = perturbation(spec, master_seed, index);
    let report = prepared.run_perturbed(&perturbation, &mut ());
    let success = report.is_completed()
        && report
            .metrics
            .is_some_and(|m| m.final_position_error < spec.success_error);
    CampaignRun {
        index,
        perturbation,
        report,
        success,
    }
}

/// One run of a campaign (a line of `runs.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignRun {
    /// Run index.
    pub index: usize,
    /// Its perturbation.
    pub perturbation: Perturbation,
    /// Its report.
    pub report: RunReport,
    /// Completed with a final error below `campaign.success_error`.
    pub success: bool,
}

/// The columns of `runs.csv`, the fields of [`CampaignRun::record`].
pub const RUNS_COLUMNS: [&str; 23] = [
    "run",
    "status",
    "success",
    "failed_at",
    "cause",
    "mass_scale",
    "inertia_scale",
    "arm_length_scale",
    "torque_coefficient_scale",
    "dx0_extra",
    "dy0_extra",
    "dz0_extra",
    "delta0_extra",
    "tilt0_extra",
    "wind_x",
    "wind_y",
    "wind_z",
    "max_position_error",
    "rms_position_error",
    "final_position_error",
    "min_free_fall_margin",
    "min_singularity_margin",
    "saturated_time",
];

impl CampaignRun {
    /// The run's line of `runs.csv`, one field per [`RUNS_COLUMNS`] entry (numbers in Rust's
    /// shortest round-trip form, empty for a metric the run does not have).
    ///
    /// # Example
    /// ```
    /// use aerobat_scenario::{Overrides, Prepared, Scenario, campaign};
    /// let overrides = Overrides { duration: Some(0.5), ..Overrides::default() };
    /// let prepared = Prepared::new(Scenario::resolve("hover")?, overrides)?;
    /// let record = campaign::run(&prepared, 1, 0).record();
    /// assert_eq!(record.len(), campaign::RUNS_COLUMNS.len());
    /// assert_eq!((record[0].as_str(), record[1].as_str()), ("0", "completed"));
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    #[must_use]
    pub fn record(&self) -> [String; 23] {
        let q = &self.perturbation;
        let m = self.report.metrics.as_ref();
        let f = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let e = self.report.error();
        [
            self.index.to_string(),
            if self.report.is_completed() {
                "completed"
            } else {
                "failed"
            }
            .to_string(),
            self.success.to_string(),
            f(e.and_then(|e| e.stage_t())),
            e.map_or(String::new(), ToString::to_string),
            q.mass_scale.to_string(),
            q.inertia_scale.to_string(),
            q.arm_length_scale.to_string(),
            q.torque_coefficient_scale.to_string(),
            q.position.x.to_string(),
            q.position.y.to_string(),
            q.position.z.to_string(),
            q.delta.to_string(),
            q.tilt.to_string(),
            q.wind.x.to_string(),
            q.wind.y.to_string(),
            q.wind.z.to_string(),
            f(m.map(|m| m.max_position_error)),
            f(m.map(|m| m.rms_position_error)),
            f(m.map(|m| m.final_position_error)),
            f(m.map(|m| m.min_free_fall_margin)),
            f(m.map(|m| m.min_singularity_margin)),
            f(m.map(|m| m.saturated_time)),
        ]
    }
}

/// What the summary of a campaign needs from its runs: counts, and the four summarized metrics
/// of every completed run (for exact percentiles; 32 bytes a run). Serializable, so that a
/// shard's statistics can travel to the process that merges them.
///
/// # Example
/// ```
/// use aerobat_scenario::{Overrides, Prepared, Scenario, campaign::{self, CampaignStats}};
/// let overrides = Overrides { duration: Some(0.5), ..Overrides::default() };
/// let prepared = Prepared::new(Scenario::resolve("hover")?, overrides)?;
/// let (mut all, mut even, mut odd) = Default::default();
/// for k in 0..4 {
///     let run = campaign::run(&prepared, 9, k);
///     CampaignStats::add(&mut all, &run);
///     CampaignStats::add(if k % 2 == 0 { &mut even } else { &mut odd }, &run);
/// }
/// let mut merged: CampaignStats = odd;
/// merged.merge(&even);
/// let (a, b) = (all.summary(&prepared, 9, 4, 0.0), merged.summary(&prepared, 9, 4, 0.0));
/// assert_eq!(a, b);
/// assert_eq!(a.runs, 4);
/// # Ok::<(), aerobat_scenario::ScenarioError>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CampaignStats {
    runs: usize,
    completed: usize,
    successes: usize,
    max_position_error: Vec<f64>,
    final_position_error: Vec<f64>,
    rms_position_error: Vec<f64>,
    saturated_time: Vec<f64>,
}

impl CampaignStats {
    /// Counts one run.
    pub fn add(&mut self, run: &CampaignRun) {
        self.runs += 1;
        self.successes += usize::from(run.success);
        if run.report.is_completed()
            && let Some(m) = run.report.metrics
        {
            self.completed += 1;
            self.max_position_error.push(m.max_position_error);
            self.final_position_error.push(m.final_position_error);
            self.rms_position_error.push(m.rms_position_error);
            self.saturated_time.push(m.saturated_time);
        }
    }

    /// Adds the runs counted by `other` (a shard of the same campaign; the result does not
    /// depend on the order in which shards are merged).
    pub fn merge(&mut self, other: &Self) {
        self.runs += other.runs;
        self.completed += other.completed;
        self.successes += other.successes;
        self.max_position_error
            .extend_from_slice(&other.max_position_error);
        self.final_position_error
            .extend_from_slice(&other.final_position_error);
        self.rms_position_error
            .extend_from_slice(&other.rms_position_error);
        self.saturated_time.extend_from_slice(&other.saturated_time);
    }

    /// The runs counted.
    #[must_use]
    pub fn runs(&self) -> usize {
        self.runs
    }

    /// The summary of the counted runs of `prepared`'s campaign with `seed`, of which
    /// `runs_requested` were asked for (more than were counted when the campaign was stopped:
    /// the summary then says `interrupted`), which took `wall_time_s`.
    #[must_use]
    pub fn summary(
        &self,
        prepared: &Prepared,
        seed: u64,
        runs_requested: usize,
        wall_time_s: f64,
    ) -> CampaignSummary {
        let done = self.runs;
        let p = |v: &[f64]| Percentiles::from_values(v).map(PercentileSummary::from);
        CampaignSummary {
            scenario: prepared.scenario.name.clone(),
            controller: prepared.controller.name().to_string(),
            runs: done,
            seed,
            completed: self.completed,
            successes: self.successes,
            success_rate: if done == 0 {
                0.0
            } else {
                self.successes as f64 / done as f64
            },
            runs_requested,
            interrupted: done < runs_requested,
            success_error: prepared.scenario.campaign.success_error,
            max_position_error: p(&self.max_position_error),
            final_position_error: p(&self.final_position_error),
            rms_position_error: p(&self.rms_position_error),
            saturated_time: p(&self.saturated_time),
            wall_time_s,
        }
    }
}

/// The statistics of a campaign (`campaign.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CampaignSummary {
    /// Scenario.
    pub scenario: String,
    /// Controller.
    pub controller: String,
    /// Runs.
    pub runs: usize,
    /// Master seed.
    pub seed: u64,
    /// Runs that reached their end.
    pub completed: usize,
    /// Completed runs with a final error below `success_error`.
    pub successes: usize,
    /// successes / runs.
    pub success_rate: f64,
    /// The runs asked for (equal to `runs` unless interrupted).
    pub runs_requested: usize,
    /// Stopped by a signal before every run was done: the statistics are over the `runs` that
    /// finished (runs 0..runs, in index order).
    pub interrupted: bool,
    /// The success threshold, m.
    pub success_error: f64,
    /// Percentiles of the max position error over completed runs, m.
    pub max_position_error: Option<PercentileSummary>,
    /// Percentiles of the final position error, m.
    pub final_position_error: Option<PercentileSummary>,
    /// Percentiles of the RMS position error, m.
    pub rms_position_error: Option<PercentileSummary>,
    /// Percentiles of the saturated time, s.
    pub saturated_time: Option<PercentileSummary>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Order statistics (nearest-rank percentiles).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PercentileSummary {
    /// Smallest.
    pub min: f64,
    /// Median.
    pub p50: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
    /// Mean.
    pub mean: f64,
}

impl From<Percentiles> for PercentileSummary {
    fn from(p: Percentiles) -> Self {
        Self {
            min: p.min,
            p50: p.p50,
            p90: p.p90,
            p99: p.p99,
            max: p.max,
            mean: p.mean,
        }
    }
}

impl CampaignSummary {
    /// A few lines for a person.
    #[must_use]
    pub fn human(&self) -> String {
        let line = |name: &str, p: &Option<PercentileSummary>, unit: &str| match p {
            Some(p) => format!(
                "  {name:<15} p50 {} · p90 {} · p99 {} · max {} {unit}\n",
                short(p.p50),
                short(p.p90),
                short(p.p99),
                short(p.max)
            ),
            None => format!("  {name:<15} n/a (no run completed)\n"),
        };
        let mut s = format!(
            "{} campaign with the {} controller: {} runs (seed {})\n",
            self.scenario, self.controller, self.runs, self.seed
        );
        s.push_str(&format!(
            "  completed       {}/{} · success (final error < {} m) {}/{} = {:.1} %\n",
            self.completed,
            self.runs,
            self.success_error,
            self.successes,
            self.runs,
            100.0 * self.success_rate
        ));
        s.push_str(&line("max error", &self.max_position_error, "m"));
        s.push_str(&line("RMS error", &self.rms_position_error, "m"));
        s.push_str(&line("final error", &self.final_position_error, "m"));
        s.push_str(&line("saturated", &self.saturated_time, "s"));
        s.push_str(&format!("  wall time       {:.2} s\n", self.wall_time_s));
        s
    }
}
