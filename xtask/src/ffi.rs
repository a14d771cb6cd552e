//! `cargo xtask ffi`: the C client end to end. Builds aerobat-ffi (its static library, dev
//! profile, the workspace's target directory) and the example `reference_table`, which writes
//! the reference tables and the Rust simulator's results into `target/ffi`; compiles
//! `crates/aerobat-ffi/examples/c/client.c` against the header and the static library with the
//! system C compiler; and runs the client on every table (it fails if its final error differs
//! from the Rust simulator's by more than 1e-9 m).

use std::path::Path;
use std::process::Command;

use crate::nostd::link_c;

/// Builds and runs the C client on the tables.
pub fn run_client(root: &Path) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let status = Command::new(&cargo)
        .args([
            "build",
            "-p",
            "aerobat-ffi",
            "--lib",
            "--example",
            "reference_table",
        ])
        .current_dir(root)
        .status()
        .map_err(|e| format!("cannot run cargo build: {e}"))?;
    if !status.success() {
        return Err(format!("`cargo build -p aerobat-ffi` failed ({status})"));
    }
    let debug = root.join("target").join("debug");
    let out = root.join("target").join("ffi");
    let status = Command::new(debug.join("examples").join("reference_table"))
        .arg(&out)
        .status()
        .map_err(|e| format!("cannot run reference_table: {e}"))?;
    if !status.success() {
        return Err(format!("reference_table failed ({status})"));
    }
    let client = out.join("client");
    let include = format!("-I{}", root.join("crates/aerobat-ffi/include").display());
    // The host static library carries std: it needs the C runtime's threads, dl and math.
    link_c(
        &[root.join("crates/aerobat-ffi/examples/c/client.c")],
        &[debug.join("libaerobat_ffi.a").as_path()],
        &client,
        &[&include],
        &["-lm", "-lpthread", "-ldl"],
    )?;
    let mut tables: Vec<_> = std::fs::read_dir(&out)
        .map_err(|e| format!("cannot read {}: {e}", out.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "bin"))
        .collect();
    tables.sort();
    if tables.is_empty() {
        return Err("reference_table wrote no tables".to_owned());
    }
    let status = Command::new(&client)
        .args(&tables)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", client.display()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("the C client failed ({status})"))
    }
}
