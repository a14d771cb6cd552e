//! What a run leaves behind: `trace.csv` (streamed while the simulation runs, docs/output-format.md
//! columns first), `summary.json` (the [`Summary`] of aerobat-scenario, re-exported here), the
//! comparison table of `aerobat compare` (CSV and Markdown) and the per-run CSV of `aerobat
//! campaign`; and the [`CsvAndPlotSink`] that writes the CSV and keeps a thinned copy of the
//! rows in memory for the plots.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use aerobat_sim::{CsvTraceWriter, SimError, TraceRow, TraceSink};

pub use aerobat_scenario::{Failure, IntegralSummary, Summary, is_interrupted, short};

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
