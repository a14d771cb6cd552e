//! What a run leaves behind: `trace.csv` (streamed while the simulation runs, docs/output-format.md
//! columns first), `summary.json` (the [`Summary`]), the comparison table of `aerobat compare`
//! (CSV and Markdown) and the per-run CSV of `aerobat campaign`; and the [`CsvAndPlotSink`] that
//! writes the CSV and keeps a thinned copy of the rows in memory for the plots.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use aerobat_sim::{CsvTraceWriter, Metrics, RunReport, SimError, TraceRow, TraceSink};

use aerobat_control::Pole;

use crate::run::Prepared;

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or folder could not be created or written.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file or folder.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A plot could not be drawn.
    #[error("cannot draw {path}: {message}")]
    Plot {
        /// The SVG file.
        path: String,
        /// The plotting library's message.
        message: String,
    },
    /// Another aerobat run holds the output folder's lock.
    #[error("the output folder {path} is in use by another aerobat run (choose another --out)")]
    Busy {
        /// The folder.
        path: String,
    },
}

impl OutputError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: &Path, err: impl core::fmt::Display) -> Self {
        Self::Io {
            path: path.display().to_string(),
            message: err.to_string(),
        }
    }
}

/// Most rows kept in memory for the plots (the CSV keeps every row).
pub const PLOT_ROWS: usize = 4000;

/// Called with the simulated time of the latest row, every [`PROGRESS_ROWS`] rows.
pub type RowProgress = Box<dyn Fn(f64) + Send>;

/// Rows between two calls of a [`CsvAndPlotSink`]'s progress callback.
pub const PROGRESS_ROWS: usize = 1024;

/// A sink that writes every row to a CSV trace (if any) and keeps every `stride`-th row, and
/// the last one, in memory.
pub struct CsvAndPlotSink<W: Write> {
    csv: Option<CsvTraceWriter<W>>,
    /// The rows kept (time order).
    pub rows: Vec<TraceRow>,
    stride: usize,
    seen: usize,
    pending: Option<TraceRow>,
    progress: Option<RowProgress>,
    stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl<W: Write> core::fmt::Debug for CsvAndPlotSink<W> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("CsvAndPlotSink")
            .field("rows", &self.rows.len())
            .field("stride", &self.stride)
            .field("seen", &self.seen)
            .finish_non_exhaustive()
    }
}

impl<W: Write> CsvAndPlotSink<W> {
    /// A recorder writing to `csv` that keeps about `keep` of `expected_rows` rows.
    ///
    /// # Example
    /// ```
    /// use aerobat::output::CsvAndPlotSink;
    /// let r = CsvAndPlotSink::<Vec<u8>>::new(None, 10_000, 100);
    /// assert!(r.rows.is_empty());
    /// ```
    #[must_use]
    pub fn new(csv: Option<CsvTraceWriter<W>>, expected_rows: usize, keep: usize) -> Self {
        Self {
            csv,
            rows: Vec::new(),
            stride: expected_rows.div_ceil(keep.max(1)).max(1),
            seen: 0,
            pending: None,
            progress: None,
            stop: None,
        }
    }

    /// The same sink, stopping the run after the row during which `stop` was set (e.g. by a
    /// signal handler): that row is written, then `record` returns [`SimError::Trace`] of kind
    /// [`std::io::ErrorKind::Interrupted`], which [`Summary::new`] reports as `"interrupted"`.
    #[must_use]
    pub fn with_stop(mut self, stop: std::sync::Arc<std::sync::atomic::AtomicBool>) -> Self {
        self.stop = Some(stop);
        self
    }

    /// The same sink, calling `progress(t)` every [`PROGRESS_ROWS`] rows.
    #[must_use]
    pub fn with_progress(mut self, progress: RowProgress) -> Self {
        self.progress = Some(progress);
        self
    }

    /// The CSV writer back (flushed by [`TraceSink::finish`]).
    pub fn into_csv(self) -> Option<CsvTraceWriter<W>> {
        self.csv
    }
}

impl<W: Write> TraceSink for CsvAndPlotSink<W> {
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        if let Some(csv) = &mut self.csv {
            csv.record(row)?;
        }
        if self.seen.is_multiple_of(self.stride) {
            self.rows.push(*row);
            self.pending = None;
        } else {
            self.pending = Some(*row);
        }
        self.seen += 1;
        if let Some(progress) = &self.progress
            && self.seen.is_multiple_of(PROGRESS_ROWS)
        {
            progress(row.t);
        }
        if let Some(stop) = &self.stop
            && stop.load(std::sync::atomic::Ordering::Relaxed)
        {
            if let Some(row) = self.pending.take() {
                self.rows.push(row);
            }
            return Err(SimError::Trace {
                kind: std::io::ErrorKind::Interrupted,
                message: format!("stopped by a signal after the row at t = {} s", row.t),
            });
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), SimError> {
        if let Some(row) = self.pending.take() {
            self.rows.push(row);
        }
        match &mut self.csv {
            Some(csv) => csv.finish(),
            None => Ok(()),
        }
    }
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

/// Whether `report` ended because its sink was stopped ([`CsvAndPlotSink::with_stop`]).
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
/// assert_eq!(aerobat::output::short(1.23456), "1.235");
/// assert_eq!(aerobat::output::short(4.1e-7), "4.100e-7");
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

/// Creates `dir` (and parents).
pub fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))
}

/// An exclusive lock on an output folder, held until dropped: an advisory lock (`flock`) on
/// `dir/.aerobat.lock`, released by the system when the process ends however it ends.
#[derive(Debug)]
pub struct DirLock {
    _file: File,
}

/// Creates `dir` and locks it for this process; a folder another aerobat run is writing to is
/// [`OutputError::Busy`].
pub fn lock_dir(dir: &Path) -> Result<DirLock, OutputError> {
    create_dir(dir)?;
    let path = dir.join(".aerobat.lock");
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| OutputError::io(&path, e))?;
    match file.try_lock() {
        Ok(()) => Ok(DirLock { _file: file }),
        Err(std::fs::TryLockError::WouldBlock) => Err(OutputError::Busy {
            path: dir.display().to_string(),
        }),
        Err(std::fs::TryLockError::Error(e)) => Err(OutputError::io(&path, e)),
    }
}

/// Opens `dir/trace.csv` as a CSV trace writer, under its temporary name until
/// [`PendingFile::commit`] ([`CsvTraceWriter::into_inner`] gives the file back).
///
/// With `integral`, the integral laws' columns (`aerobat_sim::trace::INTEGRAL_COLUMNS`) follow
/// the others.
pub fn trace_writer(
    dir: &Path,
    integral: bool,
) -> Result<CsvTraceWriter<PendingFile>, OutputError> {
    let path = dir.join("trace.csv");
    let file = PendingFile::create(&path)?;
    if integral {
        CsvTraceWriter::with_integral_columns(file)
    } else {
        CsvTraceWriter::new(file)
    }
    .map_err(|e| OutputError::io(&path, e))
}

/// Writes `value` as pretty JSON to `path`, atomically ([`write_atomic`]).
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| OutputError::io(path, e))?;
    write_atomic(path, (text + "\n").as_bytes())
}

/// Writes `bytes` to `path` through a [`PendingFile`]: `path` appears complete or not at all.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = PendingFile::create(path)?;
    file.write_all(bytes)
        .map_err(|e| OutputError::io(path, e))?;
    file.commit()
}

/// A file written under a temporary name in its final folder (`.<name>.partial`) and renamed
/// to its name by [`PendingFile::commit`] once flushed and synced; dropped uncommitted (an
/// error, a panic), the temporary file is removed. A reader never sees a half-written file
/// under the final name, and a full disk leaves no file that looks complete.
#[derive(Debug)]
pub struct PendingFile {
    path: PathBuf,
    partial: PathBuf,
    file: Option<BufWriter<File>>,
}

impl PendingFile {
    /// Creates the temporary file for `path`.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let partial = path.with_file_name(format!(".{name}.partial"));
        let file = File::create(&partial).map_err(|e| OutputError::io(&partial, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            partial,
            file: Some(BufWriter::new(file)),
        })
    }

    /// The final path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and renames the file to its final name.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let file = self.file.take().expect("a pending file is committed once");
        let file = file
            .into_inner()
            .map_err(|e| OutputError::io(&self.path, e.error()))?;
        file.sync_all()
            .map_err(|e| OutputError::io(&self.path, e))?;
        std::fs::rename(&self.partial, &self.path).map_err(|e| OutputError::io(&self.path, e))
    }
}

impl Write for PendingFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file
            .as_mut()
            .expect("writes happen before commit")
            .write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file
            .as_mut()
            .expect("writes happen before commit")
            .flush()
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

/// One line of the comparison table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CompareRow {
    /// Controller kind.
    pub controller: String,
    /// "completed" or "failed".
    pub status: String,
    /// Failure instant, s.
    pub failed_at: Option<f64>,
    /// Failure cause.
    pub cause: String,
    /// m.
    pub max_position_error: Option<f64>,
    /// m.
    pub rms_position_error: Option<f64>,
    /// m.
    pub final_position_error: Option<f64>,
    /// m/s².
    pub min_free_fall_margin: Option<f64>,
    /// Law-specific.
    pub min_singularity_margin: Option<f64>,
    /// s.
    pub saturated_time: Option<f64>,
}

impl CompareRow {
    /// The row of a summary.
    #[must_use]
    pub fn from_summary(s: &Summary) -> Self {
        Self {
            controller: s.controller.clone(),
            status: s.status.clone(),
            failed_at: s.failure.as_ref().and_then(|f| f.stage_t.or(f.t)),
            cause: s
                .failure
                .as_ref()
                .map_or(String::new(), |f| f.cause.clone()),
            max_position_error: s.max_position_error,
            rms_position_error: s.rms_position_error,
            final_position_error: s.final_position_error,
            min_free_fall_margin: s.min_free_fall_margin,
            min_singularity_margin: s.min_singularity_margin,
            saturated_time: s.saturated_time,
        }
    }

    fn cells(&self) -> [String; 10] {
        let n = |v: Option<f64>| v.map_or(String::new(), short);
        [
            self.controller.clone(),
            self.status.clone(),
            n(self.failed_at),
            n(self.max_position_error),
            n(self.rms_position_error),
            n(self.final_position_error),
            n(self.min_free_fall_margin),
            n(self.min_singularity_margin),
            n(self.saturated_time),
            self.cause.clone(),
        ]
    }
}

/// The column titles of the comparison table.
pub const COMPARE_COLUMNS: [&str; 10] = [
    "controller",
    "status",
    "failed at (s)",
    "max error (m)",
    "RMS error (m)",
    "final error (m)",
    "min free-fall margin (m/s²)",
    "min singularity margin",
    "saturated (s)",
    "cause",
];

/// The table as Markdown.
#[must_use]
pub fn compare_markdown(title: &str, rows: &[CompareRow]) -> String {
    let mut s = format!("# {title}\n\n| {} |\n|", COMPARE_COLUMNS.join(" | "));
    for _ in COMPARE_COLUMNS {
        s.push_str("---|");
    }
    s.push('\n');
    for r in rows {
        let cells = r.cells().map(|c| c.replace('|', "\\|"));
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    s
}

/// The table as plain aligned text for the terminal.
#[must_use]
pub fn compare_text(rows: &[CompareRow]) -> String {
    let header = [
        "controller",
        "status",
        "failed at",
        "max err",
        "RMS err",
        "final err",
        "min ff",
        "min sing",
        "sat (s)",
    ];
    let body: Vec<Vec<String>> = rows.iter().map(|r| r.cells()[..9].to_vec()).collect();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in &body {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut s = line(header.iter().map(|h| h.to_string()).collect()) + "\n";
    for row in body {
        s.push_str(&line(row));
        s.push('\n');
    }
    for r in rows.iter().filter(|r| !r.cause.is_empty()) {
        s.push_str(&format!("  {}: {}\n", r.controller, r.cause));
    }
    s
}

/// Writes the comparison table as CSV.
pub fn write_compare_csv(path: &Path, rows: &[CompareRow]) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(PendingFile::create(path)?);
    w.write_record(COMPARE_COLUMNS)
        .map_err(|e| OutputError::io(path, e))?;
    for r in rows {
        let n = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        w.write_record([
            r.controller.clone(),
            r.status.clone(),
            n(r.failed_at),
            n(r.max_position_error),
            n(r.rms_position_error),
            n(r.final_position_error),
            n(r.min_free_fall_margin),
            n(r.min_singularity_margin),
            n(r.saturated_time),
            r.cause.clone(),
        ])
        .map_err(|e| OutputError::io(path, e))?;
    }
    w.into_inner()
        .map_err(|e| OutputError::io(path, e.error()))?
        .commit()
}

/// The default output folder of a command: `out/<scenario>-<suffix>`.
#[must_use]
pub fn default_dir(scenario: &str, suffix: &str) -> PathBuf {
    PathBuf::from("out").join(format!("{scenario}-{suffix}"))
}
