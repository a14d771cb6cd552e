//! The CLI's commands as library functions (the binary only parses arguments and prints):
//! [`fly`], [`compare`], [`campaign`] and [`list`]. Each validates and plans everything first,
//! so a bad scenario or option writes nothing; a run that fails in flight still writes its
//! trace up to the failure, the summary saying where and why.

use std::path::{Path, PathBuf};
use std::time::Instant;

use aerobat_scenario::campaign::CampaignStats;
use aerobat_sim::Campaign;

use crate::output::{self, CompareRow, CsvAndPlotSink, OutputError, Summary};
use crate::plot::{self, CompareSeries, PlotInfo};
use crate::run::{Overrides, Prepared};
use crate::scenario::{BUILTIN, ControllerKind, Scenario, ScenarioError};
use crate::view::{Scene, Track};
use crate::{pose, replay};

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

/// The largest trace `fly` writes without `force`: 2 GB (2.5 million rows of the paper's
/// 37 columns, ≈ 790 bytes each as written).
pub const MAX_TRACE_BYTES: u64 = 2_000_000_000;

/// Bytes of one trace row, a round upper estimate of what `trace.csv` holds (11.85 MB for the
/// 15 001 rows of `aerobat fly paper`).
pub const TRACE_ROW_BYTES: u64 = 800;

/// Flights shorter than this many steps (about a second of wall time) report no progress.
pub const PROGRESS_MIN_STEPS: f64 = 1e6;

/// `fly` settings beyond the scenario.
#[derive(Default)]
pub struct FlyOptions {
    /// Draw the SVG plots (with `pose.svg`).
    pub plots: bool,
    /// Write `replay.html`.
    pub replay: bool,
    /// Write a trace larger than [`MAX_TRACE_BYTES`].
    pub force: bool,
    /// Set (e.g. by a signal handler) to stop the flight after the current row: the trace so
    /// far is kept and `summary.json` says `"status": "interrupted"`.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Called with the simulated time since the start and the duration, s, as a flight of more
    /// than [`PROGRESS_MIN_STEPS`] steps goes (every [`output::PROGRESS_ROWS`] rows).
    pub progress: Option<Box<dyn Fn(f64, f64) + Send>>,
}

impl core::fmt::Debug for FlyOptions {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("FlyOptions")
            .field("plots", &self.plots)
            .field("replay", &self.replay)
            .field("force", &self.force)
            .finish_non_exhaustive()
    }
}

/// The predicted size of a run's trace, bytes.
#[must_use]
pub fn predicted_trace_bytes(p: &Prepared) -> u64 {
    (expected_rows(p) as u64).saturating_mul(TRACE_ROW_BYTES)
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

/// The 3-D scene of `tracks` flown by `p`'s vehicle.
fn scene<'a>(p: &'a Prepared, tracks: Vec<Track<'a>>) -> Scene<'a> {
    Scene::new(
        &p.scenario.name,
        &p.scenario.vehicle,
        p.scenario.output,
        tracks,
    )
}

/// What one flight into a folder draws and watches.
struct RunOptions {
    plots: bool,
    replay: bool,
    progress: Option<output::RowProgress>,
    stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// Runs `prepared` into `dir`: `trace.csv` streamed during the run, then `summary.json` and the
/// plots. Returns the summary and the rows kept for plotting.
fn fly_prepared(
    prepared: &Prepared,
    dir: &Path,
    options: RunOptions,
) -> Result<(Flight, Vec<aerobat_sim::TraceRow>), CommandError> {
    let RunOptions {
        plots,
        replay,
        progress,
        stop,
    } = options;
    let _lock = output::lock_dir(dir)?;
    let csv = output::trace_writer(dir, prepared.law.has_integral_states())?;
    let mut sink = CsvAndPlotSink::new(Some(csv), expected_rows(prepared), output::PLOT_ROWS);
    if let Some(progress) = progress {
        sink = sink.with_progress(progress);
    }
    if let Some(stop) = stop {
        sink = sink.with_stop(stop);
    }
    let start = Instant::now();
    let report = prepared.run(&mut sink);
    let wall = start.elapsed().as_secs_f64();
    let mut summary = Summary::new(prepared, &report, wall);
    if summary.interrupted
        && let Some(last) = sink.rows.last()
    {
        // The simulator's t_end is the start of the step whose row was the last written.
        summary.t_end = last.t;
    }
    if let Some(aerobat_sim::SimError::Trace { message, .. }) = report.error()
        && !output::is_interrupted(&report)
    {
        return Err(OutputError::Io {
            path: dir.join("trace.csv").display().to_string(),
            message: message.clone(),
        }
        .into());
    }
    let rows = std::mem::take(&mut sink.rows);
    let trace_path = dir.join("trace.csv");
    if let Some(csv) = sink.into_csv() {
        let file = csv
            .into_inner()
            .map_err(|e| OutputError::io(&trace_path, e))?;
        file.commit()?;
    }
    let mut files = vec![trace_path, dir.join("summary.json")];
    output::write_json(&dir.join("summary.json"), &summary)?;
    let info = plot_info(prepared, &summary);
    let scene = || scene(prepared, vec![Track::from_plot_info(&info, &rows)]);
    if plots {
        files.extend(plot::write_run_plots(dir, &rows, &info)?);
        files.push(pose::write(dir, &scene())?);
    } else {
        // Pictures of a previous run into this folder would describe another flight.
        for name in plot::RUN_PLOTS.iter().chain(&["pose.svg"]) {
            remove_stale(&dir.join(name))?;
        }
    }
    if replay {
        files.push(replay::write(dir, &scene())?);
    } else {
        remove_stale(&dir.join("replay.html"))?;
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

/// `aerobat fly`: runs `scenario` and writes `trace.csv`, `summary.json`, the plots (with
/// `pose.svg`) when `options.plots` and `replay.html` when `options.replay` to `dir` (default
/// `out/<scenario>-<controller>`). A predicted trace over [`MAX_TRACE_BYTES`] is refused
/// unless `options.force`.
///
/// # Example
/// ```
/// use aerobat::commands::{FlyOptions, fly};
/// use aerobat::run::Overrides;
/// use aerobat::scenario::Scenario;
/// let dir = std::env::temp_dir().join("aerobat-doc-fly");
/// let overrides = Overrides { duration: Some(0.5), ..Overrides::default() };
/// let flight = fly(Scenario::resolve("hover")?, overrides, Some(&dir), FlyOptions::default())?;
/// assert!(flight.summary.is_completed());
/// assert!(dir.join("trace.csv").exists() && dir.join("summary.json").exists());
/// # std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), aerobat::commands::CommandError>(())
/// ```
pub fn fly(
    scenario: Scenario,
    overrides: Overrides,
    dir: Option<&Path>,
    options: FlyOptions,
) -> Result<Flight, CommandError> {
    let prepared = Prepared::new(scenario, overrides)?;
    let bytes = predicted_trace_bytes(&prepared);
    if bytes > MAX_TRACE_BYTES && !options.force {
        return Err(ScenarioError::invalid(
            "duration",
            format!(
                "the trace would be about {:.1} GB ({} rows of about {TRACE_ROW_BYTES} bytes), \
                 more than the {} GB written without --force: raise simulation.decimation or \
                 --dt, shorten --duration, or pass --force",
                bytes as f64 / 1e9,
                bytes / TRACE_ROW_BYTES,
                MAX_TRACE_BYTES / 1_000_000_000
            ),
        )
        .into());
    }
    let dir = dir.map_or_else(
        || output::default_dir(&prepared.scenario.name, prepared.controller.name()),
        Path::to_path_buf,
    );
    let (t0, duration) = (prepared.config.t0, prepared.config.duration);
    let progress = options
        .progress
        .filter(|_| duration / prepared.config.dt > PROGRESS_MIN_STEPS)
        .map(|p| -> output::RowProgress { Box::new(move |t| p(t - t0, duration)) });
    let run = RunOptions {
        plots: options.plots,
        replay: options.replay,
        progress,
        stop: options.stop,
    };
    fly_prepared(&prepared, &dir, run).map(|(flight, _)| flight)
}

/// Removes `path`, a picture left by an earlier run into the same folder, if it is there.
fn remove_stale(path: &Path) -> Result<(), CommandError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(OutputError::io(path, e).into()),
        _ => Ok(()),
    }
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
/// `dir/<controller>/` like `fly`) and writes `compare.csv`, `compare.md` and `compare.svg`, and
/// with `replay` a `replay.html` showing one vehicle per controller.
pub fn compare(
    scenario: Scenario,
    kinds: &[ControllerKind],
    overrides: Overrides,
    dir: Option<&Path>,
    replay: bool,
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
    let _lock = output::lock_dir(&dir)?;
    let mut traces = Vec::new();
    for p in &prepared {
        let run = RunOptions {
            plots: true,
            replay: false,
            progress: None,
            stop: None,
        };
        let (flight, kept) = fly_prepared(p, &dir.join(p.controller.name()), run)?;
        rows.push((p.controller, CompareRow::from_summary(&flight.summary)));
        traces.push((p.controller, kept, plot_info(p, &flight.summary)));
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
    output::write_atomic(
        &files[1],
        output::compare_markdown(&title, &rows).as_bytes(),
    )?;
    let series: Vec<CompareSeries<'_>> = traces
        .iter()
        .map(|(k, r, _)| CompareSeries {
            controller: k.name(),
            rows: r,
        })
        .collect();
    plot::write_compare_plot(&files[2], &scenario.name, &series)?;
    let mut files = files;
    if let (true, Some(first)) = (replay, prepared.first()) {
        let tracks = traces
            .iter()
            .map(|(_, r, info)| Track::from_plot_info(info, r))
            .collect();
        files.push(replay::write(&dir, &scene(first, tracks))?);
    }
    Ok(Comparison { rows, dir, files })
}

/// The most runs a campaign accepts. Runs are streamed to `runs.csv` as they finish, but the
/// summary's percentiles are exact nearest-rank ones over every completed run, so the campaign
/// keeps four numbers (32 bytes) per run: at most 32 MB at this limit, and `runs.csv` of about
/// 300 bytes a run (300 MB).
pub const MAX_RUNS: usize = 1_000_000;

/// The most worker threads a campaign starts. Each is an OS thread with its own stack; past the
/// number of cores more threads only add switching, and tens of thousands take minutes to start.
pub const MAX_THREADS: usize = 256;

/// Runs computed in parallel before their rows are written in index order: bounds what is held
/// in memory whatever `--runs` is, and how much is lost to a kill -9.
const CAMPAIGN_CHUNK: usize = 256;

pub use aerobat_scenario::campaign::{
    CampaignRun, CampaignSummary, PercentileSummary, RUNS_COLUMNS,
};

/// Campaign settings from the command line.
#[derive(Debug, Clone, Default)]
pub struct CampaignOptions {
    /// Number of runs (None = the scenario's `campaign.runs`), at most [`MAX_RUNS`].
    pub runs: Option<usize>,
    /// Master seed (None = the scenario's `campaign.seed`).
    pub seed: Option<u64>,
    /// Worker threads (0 = one per core), at most [`MAX_THREADS`].
    pub threads: usize,
    /// Set (e.g. by a signal handler) to stop the campaign: the runs finished so far are
    /// written, and the summary says `"interrupted": true`.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// `aerobat campaign`: Monte Carlo over the scenario's `[campaign]` perturbations; writes
/// `runs.csv` (one line per run, streamed in run order as the runs finish) and `campaign.json`
/// to `dir` (default `out/<scenario>-<controller>-campaign`). `progress(done, total)` is called
/// after each run. Both files are written under temporary names and renamed when complete
/// ([`output::PendingFile`]); when `options.stop` is set the finished runs are kept and the
/// summary says `interrupted`.
///
/// The summary's percentiles are exact (nearest rank over every completed run): the campaign
/// keeps the four summarized metrics of each run, not the runs, which bounds it by [`MAX_RUNS`].
pub fn campaign(
    scenario: Scenario,
    overrides: Overrides,
    options: CampaignOptions,
    dir: Option<&Path>,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<(CampaignSummary, PathBuf), CommandError> {
    let prepared = Prepared::new(scenario, overrides)?;
    let spec = prepared.scenario.campaign;
    let runs = options.runs.unwrap_or(spec.runs);
    if runs == 0 {
        return Err(ScenarioError::invalid("--runs", "must be at least 1").into());
    }
    if runs > MAX_RUNS {
        return Err(ScenarioError::invalid(
            "--runs",
            format!("at most {MAX_RUNS} runs (the summary keeps 32 bytes per run), got {runs}"),
        )
        .into());
    }
    if options.threads > MAX_THREADS {
        return Err(ScenarioError::invalid(
            "--threads",
            format!(
                "at most {MAX_THREADS} (0 = one per core), got {}",
                options.threads
            ),
        )
        .into());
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
    let _lock = output::lock_dir(&dir)?;
    let csv_path = dir.join("runs.csv");
    let mut csv = csv::Writer::from_writer(output::PendingFile::create(&csv_path)?);
    csv.write_record(RUNS_COLUMNS)
        .map_err(|e| OutputError::io(&csv_path, e))?;
    let start = Instant::now();
    let campaign = Campaign::new(runs, seed).with_threads(options.threads);
    let mut stats = CampaignStats::default();
    let stopped = |stop: Option<&std::sync::atomic::AtomicBool>| {
        stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed))
    };
    campaign
        .for_each_in_order(
            |index, _rng| {
                // A run that starts after a stop request is skipped (it is never written).
                if stopped(options.stop.as_deref()) {
                    return None;
                }
                // Drawn from the campaign's own generator for `index` (`run_rng(seed, index)`).
                Some(aerobat_scenario::campaign::run(&prepared, seed, index))
            },
            CAMPAIGN_CHUNK,
            |_, run| {
                let Some(run) = run else {
                    return Ok(false);
                };
                csv.write_record(run.record())
                    .map_err(|e| OutputError::io(&csv_path, e))?;
                stats.add(&run);
                Ok::<_, OutputError>(!stopped(options.stop.as_deref()))
            },
            progress,
        )
        .map_err(|e| ScenarioError::invalid("--threads", e.to_string()))??;
    // Runs 0..stats.runs are written; a stop leaves fewer than asked.
    let wall = start.elapsed().as_secs_f64();
    let summary = stats.summary(&prepared, seed, runs, wall);
    let pending = csv
        .into_inner()
        .map_err(|e| OutputError::io(&csv_path, e.error()))?;
    pending.commit()?;
    output::write_json(&dir.join("campaign.json"), &summary)?;
    Ok((summary, dir))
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
        // Generated from the file's values, so the line says what the file really flies.
        let line = b
            .scenario()
            .map_or_else(|e| format!("(does not load: {e})"), |s| s.summary());
        s.push_str(&format!("  {:<width$}  {line}\n", b.name));
    }
    s.push_str("\ncontrollers (--controller KIND):\n");
    for k in ControllerKind::ALL {
        s.push_str(&format!("  {:<12}  {}\n", k.name(), k.description()));
    }
    s
}
