//! The CLI's commands as library functions (the binary only parses arguments and prints):
//! [`fly`], [`compare`], [`campaign`] and [`list`]. Each validates and plans everything first,
//! so a bad scenario or option writes nothing; a run that fails in flight still writes its
//! trace up to the failure, the summary saying where and why.

use std::path::{Path, PathBuf};
use std::time::Instant;

use aerobat_sim::{Aggregate, Campaign, Percentiles, RunReport};
use nalgebra::Vector3;

use crate::output::{self, CompareRow, OutputError, Recorder, Summary};
use crate::plot::{self, CompareSeries, PlotInfo};
use crate::run::{Overrides, Perturbation, Prepared};
use crate::scenario::{BUILTIN, ControllerKind, Scenario, ScenarioError};

/// Why a command could not do its job (a failed flight is not an error: see the summaries).
#[derive(Debug, thiserror::Error)]
pub enum CommandError {
    /// The scenario or an option is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// What `fly` produced.
#[derive(Debug, Clone)]
pub struct Flight {
    /// The summary (also in `summary.json`).
    pub summary: Summary,
    /// The output folder.
    pub dir: PathBuf,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// The rows a run is expected to record, for thinning the in-memory copy.
fn expected_rows(p: &Prepared) -> usize {
    let steps = (p.config.duration / p.config.dt).ceil().max(1.0) as usize;
    steps / p.config.decimation.max(1) + 2
}

fn plot_info(p: &Prepared, summary: &Summary) -> PlotInfo {
    PlotInfo {
        scenario: p.scenario.name.clone(),
        controller: p.controller.name().to_string(),
        rotor_limits: (
            p.scenario.vehicle.rotor_force_min,
            p.scenario.vehicle.rotor_force_max,
        ),
        singularity_margin: p.law.singularity_margin_meaning().to_string(),
        failure: summary
            .failure
            .as_ref()
            .map(|f| (f.stage_t.or(f.t).unwrap_or(summary.t_end), f.cause.clone())),
    }
}

/// Runs `prepared` into `dir`: `trace.csv` streamed during the run, then `summary.json` and the
/// plots. Returns the summary and the rows kept for plotting.
fn fly_prepared(
    prepared: &Prepared,
    dir: &Path,
    plots: bool,
) -> Result<(Flight, Vec<aerobat_sim::TraceRow>), CommandError> {
    output::create_dir(dir)?;
    let csv = output::trace_writer(dir)?;
    let mut recorder = Recorder::new(Some(csv), expected_rows(prepared), output::PLOT_ROWS);
    let start = Instant::now();
    let report = prepared.run(&mut recorder);
    let wall = start.elapsed().as_secs_f64();
    let summary = Summary::new(prepared, &report, wall);
    if let Some(aerobat_sim::SimError::Trace { message, .. }) = report.error() {
        return Err(OutputError::Io {
            path: dir.join("trace.csv").display().to_string(),
            message: message.clone(),
        }
        .into());
    }
    let rows = std::mem::take(&mut recorder.rows);
    drop(recorder.into_csv());
    let mut files = vec![dir.join("trace.csv"), dir.join("summary.json")];
    output::write_json(&dir.join("summary.json"), &summary)?;
    if plots {
        files.extend(plot::write_run_plots(
            dir,
            &rows,
            &plot_info(prepared, &summary),
        )?);
    }
    Ok((
        Flight {
            summary,
            dir: dir.to_path_buf(),
            files,
        },
        rows,
    ))
}

/// `aerobat fly`: runs `scenario` and writes `trace.csv`, `summary.json` and the plots to `dir`
/// (default `out/<scenario>-<controller>`).
///
/// # Example
/// ```
/// use aerobat::commands::fly;
/// use aerobat::run::Overrides;
/// use aerobat::scenario::Scenario;
/// let dir = std::env::temp_dir().join("aerobat-doc-fly");
/// let overrides = Overrides { duration: Some(0.5), ..Overrides::default() };
/// let flight = fly(Scenario::resolve("hover")?, overrides, Some(&dir), false)?;
/// assert!(flight.summary.is_completed());
/// assert!(dir.join("trace.csv").exists() && dir.join("summary.json").exists());
/// # std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), aerobat::commands::CommandError>(())
/// ```
pub fn fly(
    scenario: Scenario,
    overrides: Overrides,
    dir: Option<&Path>,
    plots: bool,
) -> Result<Flight, CommandError> {
    let prepared = Prepared::new(scenario, overrides)?;
    let dir = dir.map_or_else(
        || output::default_dir(&prepared.scenario.name, prepared.controller.name()),
        Path::to_path_buf,
    );
    fly_prepared(&prepared, &dir, plots).map(|(flight, _)| flight)
}

/// What `compare` produced.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// One row per controller.
    pub rows: Vec<CompareRow>,
    /// The output folder.
    pub dir: PathBuf,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// `aerobat compare`: runs every controller in `kinds` on `scenario` (each into
/// `dir/<controller>/` like `fly`) and writes `compare.csv`, `compare.md` and `compare.svg`.
pub fn compare(
    scenario: Scenario,
    kinds: &[ControllerKind],
    overrides: Overrides,
    dir: Option<&Path>,
) -> Result<Comparison, CommandError> {
    let mut prepared = Vec::new();
    let mut rows = Vec::new();
    for &kind in kinds {
        let o = Overrides {
            controller: Some(kind),
            ..overrides
        };
        prepared.push(Prepared::new(scenario.clone(), o)?);
    }
    let dir = dir.map_or_else(
        || output::default_dir(&scenario.name, "compare"),
        Path::to_path_buf,
    );
    output::create_dir(&dir)?;
    let mut traces = Vec::new();
    for p in &prepared {
        let (flight, kept) = fly_prepared(p, &dir.join(p.controller.name()), true)?;
        rows.push((p.controller, CompareRow::from_summary(&flight.summary)));
        traces.push((p.controller, kept));
    }
    rows.sort_by_key(|(k, _)| kinds.iter().position(|x| x == k));
    let rows: Vec<CompareRow> = rows.into_iter().map(|(_, r)| r).collect();
    let title = format!("{}: controller comparison", scenario.name);
    let files = vec![
        dir.join("compare.csv"),
        dir.join("compare.md"),
        dir.join("compare.svg"),
    ];
    output::write_compare_csv(&files[0], &rows)?;
    std::fs::write(&files[1], output::compare_markdown(&title, &rows))
        .map_err(|e| OutputError::io(&files[1], e))?;
    let series: Vec<CompareSeries<'_>> = traces
        .iter()
        .map(|(k, r)| CompareSeries {
            controller: k.name(),
            rows: r,
        })
        .collect();
    plot::write_compare_plot(&files[2], &scenario.name, &series)?;
    Ok(Comparison { rows, dir, files })
}

/// Campaign settings from the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CampaignOptions {
    /// Number of runs (None = the scenario's `campaign.runs`).
    pub runs: Option<usize>,
    /// Master seed (None = the scenario's `campaign.seed`).
    pub seed: Option<u64>,
    /// Worker threads (0 = one per core).
    pub threads: usize,
}

/// One run of a campaign, as written to `runs.csv`.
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

/// The statistics of a campaign (`campaign.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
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
                output::short(p.p50),
                output::short(p.p90),
                output::short(p.p99),
                output::short(p.max)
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

/// `aerobat campaign`: Monte Carlo over the scenario's `[campaign]` perturbations; writes
/// `runs.csv` (one line per run) and `campaign.json` to `dir` (default
/// `out/<scenario>-<controller>-campaign`). `progress(done, total)` is called after each run.
pub fn campaign(
    scenario: Scenario,
    overrides: Overrides,
    options: CampaignOptions,
    dir: Option<&Path>,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<(CampaignSummary, Vec<CampaignRun>, PathBuf), CommandError> {
    let prepared = Prepared::new(scenario, overrides)?;
    let spec = prepared.scenario.campaign;
    let runs = options.runs.unwrap_or(spec.runs);
    if runs == 0 {
        return Err(ScenarioError::invalid("--runs", "must be at least 1").into());
    }
    let seed = options.seed.unwrap_or(spec.seed);
    let dir = dir.map_or_else(
        || {
            output::default_dir(
                &prepared.scenario.name,
                &format!("{}-campaign", prepared.controller.name()),
            )
        },
        Path::to_path_buf,
    );
    output::create_dir(&dir)?;
    let start = Instant::now();
    let campaign = Campaign::new(runs, seed).with_threads(options.threads);
    let results = campaign
        .map(
            |index, rng| {
                // The generator's type is the campaign's; the draws are aerobat-sim's helpers.
                use aerobat_sim::random::{in_ball, relative, uniform};
                let perturbation = Perturbation {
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
                };
                let report = prepared.run_perturbed(&perturbation, &mut ());
                (index, perturbation, report)
            },
            progress,
        )
        .map_err(|e| ScenarioError::invalid("--threads", e.to_string()))?;
    let wall = start.elapsed().as_secs_f64();
    let runs_out: Vec<CampaignRun> = results
        .into_iter()
        .map(|(index, perturbation, report)| {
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
        })
        .collect();
    let reports: Vec<RunReport> = runs_out.iter().map(|r| r.report.clone()).collect();
    let aggregate = Aggregate::from_reports(&reports);
    let successes = runs_out.iter().filter(|r| r.success).count();
    let summary = CampaignSummary {
        scenario: prepared.scenario.name.clone(),
        controller: prepared.controller.name().to_string(),
        runs,
        seed,
        completed: aggregate.completed,
        successes,
        success_rate: successes as f64 / runs as f64,
        success_error: spec.success_error,
        max_position_error: aggregate.max_position_error.map(Into::into),
        final_position_error: aggregate.final_position_error.map(Into::into),
        rms_position_error: aggregate.rms_position_error.map(Into::into),
        saturated_time: aggregate.saturated_time.map(Into::into),
        wall_time_s: wall,
    };
    write_runs_csv(&dir.join("runs.csv"), &runs_out)?;
    output::write_json(&dir.join("campaign.json"), &summary)?;
    Ok((summary, runs_out, dir))
}

/// The columns of `runs.csv`.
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

fn write_runs_csv(path: &Path, runs: &[CampaignRun]) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_path(path).map_err(|e| OutputError::io(path, e))?;
    w.write_record(RUNS_COLUMNS)
        .map_err(|e| OutputError::io(path, e))?;
    for r in runs {
        let q = &r.perturbation;
        let m = r.report.metrics.as_ref();
        let f = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let e = r.report.error();
        let record = [
            r.index.to_string(),
            if r.report.is_completed() {
                "completed"
            } else {
                "failed"
            }
            .to_string(),
            r.success.to_string(),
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
        ];
        w.write_record(record)
            .map_err(|e| OutputError::io(path, e))?;
    }
    w.flush().map_err(|e| OutputError::io(path, e))
}

/// `aerobat list`: one line per built-in scenario and per controller kind.
///
/// # Example
/// ```
/// let text = aerobat::commands::list();
/// assert!(text.lines().any(|l| l.trim_start().starts_with("paper")));
/// ```
#[must_use]
pub fn list() -> String {
    let width = BUILTIN.iter().map(|b| b.name.len()).max().unwrap_or(0);
    let mut s =
        String::from("built-in scenarios (aerobat fly NAME; aerobat show NAME prints the file):\n");
    for b in &BUILTIN {
        s.push_str(&format!("  {:<width$}  {}\n", b.name, b.summary));
    }
    s.push_str("\ncontrollers (--controller KIND):\n");
    for k in ControllerKind::ALL {
        s.push_str(&format!("  {:<12}  {}\n", k.name(), k.description()));
    }
    s
}
