//! Helpers shared by the CLI tests: run the `aerobat` binary, make scratch folders, read the
//! trace CSV by column name and the summary JSON.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// Exit status and captured output of one `aerobat` invocation.
pub struct Output {
    pub status: std::process::ExitStatus,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the binary with `args` (in the crate's target tmp dir, so relative `out/` lands there).
pub fn aerobat(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_aerobat"))
        .args(args)
        .current_dir(env!("CARGO_TARGET_TMPDIR"))
        .output()
        .expect("the aerobat binary runs");
    Output {
        status: out.status,
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A fresh, empty scratch folder named `name`.
pub fn tmp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::remove_dir_all(&dir).ok();
    dir
}

/// The stable trace columns of docs/output-format.md, in order.
pub const STABLE_COLUMNS: [&str; 37] = [
    "t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "wx", "wy", "wz", "x_ref",
    "y_ref", "z_ref", "qw_ref", "qx_ref", "qy_ref", "qz_ref", "dx", "dy", "dz", "dbar_x", "dbar_y",
    "dbar_z", "alpha", "delta", "thrust", "tau_x", "tau_y", "tau_z", "f1", "f2", "f3", "f4",
];

/// A trace CSV in memory.
pub struct Trace {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Trace {
    /// Reads and parses `path` (every field must be a number).
    pub fn read(path: &Path) -> Self {
        let mut reader = csv::Reader::from_path(path).expect("trace.csv opens");
        let header = reader
            .headers()
            .expect("a header row")
            .iter()
            .map(str::to_string)
            .collect::<Vec<_>>();
        let rows = reader
            .records()
            .map(|r| {
                r.expect("a CSV record")
                    .iter()
                    .map(|v| v.parse::<f64>().expect("a number"))
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>();
        for row in &rows {
            assert_eq!(row.len(), header.len(), "ragged trace row");
        }
        Self { header, rows }
    }

    /// The header starts with the stable columns in order.
    pub fn assert_design_header(&self) {
        assert!(
            self.header.len() >= STABLE_COLUMNS.len(),
            "header {:?}",
            self.header
        );
        assert_eq!(&self.header[..STABLE_COLUMNS.len()], &STABLE_COLUMNS[..]);
    }

    /// The value of `column` in row `k`.
    pub fn get(&self, k: usize, column: &str) -> f64 {
        let i = self
            .header
            .iter()
            .position(|h| h == column)
            .unwrap_or_else(|| panic!("no column {column}"));
        self.rows[k][i]
    }
}

/// `dir/summary.json` as JSON.
pub fn read_summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json exists");
    serde_json::from_str(&text).expect("summary.json is JSON")
}
