//! The CLI against a hostile environment: a closed or full standard output, a full disk, a
//! signal during a campaign, a busy output folder and knobs turned far beyond sense. Each case
//! checks the exit status, the message and that no file that looks complete is left behind.

mod common;

use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_aerobat");

/// Runs `args` with standard output `stdout`; returns (exit code, stderr).
fn run_with_stdout(args: &[&str], stdout: Stdio) -> (Option<i32>, String) {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_TARGET_TMPDIR"))
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .expect("the aerobat binary runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A pipe whose reading end is already closed: every write to it fails with EPIPE.
fn closed_pipe() -> Stdio {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    writer.into()
}

#[test]
fn a_closed_stdout_ends_quietly() {
    for args in [&["list"][..], &["show", "paper"][..]] {
        let (code, stderr) = run_with_stdout(args, closed_pipe());
        assert_eq!(code, Some(0), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
    let dir = common::tmp_dir("closed-stdout-fly");
    let (code, stderr) = run_with_stdout(
        &[
            "fly",
            "hover",
            "--no-plots",
            "--duration",
            "0.2",
            "--out",
            dir.to_str().unwrap(),
        ],
        closed_pipe(),
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_full_stdout_is_an_error() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full exists on Linux");
    let (code, stderr) = run_with_stdout(&["list"], full.into());
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("standard output"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn help_lists_the_exit_codes() {
    let out = common::aerobat(&["--help"]);
    assert!(out.status.success(), "{}", out.stderr);
    for code in ["0 ", "1 ", "2 ", "3 "] {
        assert!(
            out.stdout.lines().any(|l| l.trim_start().starts_with(code)),
            "--help lacks exit status {code}: {}",
            out.stdout
        );
    }
}

#[test]
fn campaign_run_counts_and_threads_beyond_the_limits_are_refused() {
    let dir = common::tmp_dir("campaign-limits");
    for (flag, value, words) in [
        ("--runs", "18446744073709551615", "at most 1000000"),
        ("--runs", "1000001", "at most 1000000"),
        ("--threads", "100000", "at most 256"),
    ] {
        let out = common::aerobat(&[
            "campaign",
            "hover",
            flag,
            value,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(1), "{flag} {value}: {}", out.stderr);
        assert!(out.stderr.contains(flag), "{flag} {value}: {}", out.stderr);
        assert!(out.stderr.contains(words), "{flag} {value}: {}", out.stderr);
        assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
        assert!(!dir.exists(), "{flag} {value}: output written");
    }
}

/// The lines of `runs.csv` in `dir`, each checked to have every column.
fn complete_rows(dir: &std::path::Path) -> Vec<String> {
    let csv = std::fs::read_to_string(dir.join("runs.csv")).expect("runs.csv");
    let lines: Vec<String> = csv.lines().map(str::to_owned).collect();
    let columns = lines[0].split(',').count();
    assert_eq!(columns, 23);
    for (i, l) in lines.iter().enumerate().skip(1) {
        assert!(l.split(',').count() >= columns, "row {i} is cut: {l}");
        assert!(
            l.starts_with(&format!("{},", i - 1)),
            "row {i} out of order: {l}"
        );
    }
    lines
}

#[test]
fn sigint_during_a_campaign_keeps_the_finished_runs() {
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let dir = common::tmp_dir(&format!("campaign-signal{signal}"));
        let child = Command::new(BIN)
            .args([
                "campaign",
                "hover",
                "--runs",
                "100000",
                "--threads",
                "2",
                "--duration",
                "1",
                "--dt",
                "0.004",
                "--out",
                dir.to_str().unwrap(),
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the aerobat binary runs");
        let partial = dir.join(".runs.csv.partial");
        let out = signal_once_writing(child, &partial, 20_000, signal);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{signal}: {stderr}");
        assert!(stderr.contains("interrupted after"), "{stderr}");
        assert!(!partial.exists(), "the partial file is left behind");
        let rows = complete_rows(&dir);
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("campaign.json")).expect("campaign.json"),
        )
        .expect("JSON");
        assert_eq!(summary["interrupted"], true, "{summary}");
        assert_eq!(summary["runs_requested"], 100000);
        let done = summary["runs"].as_u64().expect("runs") as usize;
        assert!(done > 0 && done < 100000, "{summary}");
        assert_eq!(rows.len() - 1, done, "runs.csv and the summary disagree");
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// A small tmpfs at `dir` (CI runs as root), or `None` where this user may not mount.
fn small_tmpfs(dir: &std::path::Path, size: &str) -> Option<()> {
    std::fs::create_dir_all(dir).expect("mount point");
    let status = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "none"])
        .arg(dir)
        .stderr(Stdio::null())
        .status()
        .ok()?;
    status.success().then_some(())
}

#[test]
fn a_full_disk_leaves_no_file_that_looks_complete() {
    let mount = common::tmp_dir("full-disk");
    if small_tmpfs(&mount, "48k").is_none() {
        // Not root (CI is): the same path is exercised by the closed-stdout and /dev/full
        // tests for the printing side only.
        eprintln!("skipped: cannot mount a tmpfs as this user");
        return;
    }
    let dir = mount.join("out");
    let campaign = common::aerobat(&[
        "campaign",
        "hover",
        "--runs",
        "2000",
        "--duration",
        "0.2",
        "--dt",
        "0.01",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let fly = common::aerobat(&["fly", "paper", "--out", mount.join("fly").to_str().unwrap()]);
    let left: Vec<String> = walk(&mount);
    Command::new("umount")
        .arg(&mount)
        .status()
        .expect("umount runs");
    assert_eq!(campaign.status.code(), Some(1), "{}", campaign.stderr);
    assert!(
        campaign.stderr.contains("No space left on device"),
        "{}",
        campaign.stderr
    );
    assert!(!campaign.stderr.contains("panicked"), "{}", campaign.stderr);
    assert_eq!(fly.status.code(), Some(1), "{}", fly.stderr);
    assert!(
        fly.stderr.contains("No space left on device"),
        "{}",
        fly.stderr
    );
    assert!(
        left.iter()
            .all(|f| !f.ends_with("runs.csv") && !f.ends_with("campaign.json")),
        "campaign files left on a full disk: {left:?}"
    );
    assert!(
        left.iter().all(|f| !f.ends_with(".partial")),
        "partial files left: {left:?}"
    );
    assert!(
        left.iter()
            .all(|f| !f.ends_with("summary.json") && !f.ends_with("trace.csv")),
        "fly files left on a full disk: {left:?}"
    );
}

/// Every file under `dir`.
fn walk(dir: &std::path::Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            if e.path().is_dir() {
                stack.push(e.path());
            } else {
                out.push(e.path().display().to_string());
            }
        }
    }
    out
}

#[test]
fn a_busy_output_folder_is_refused() {
    let dir = common::tmp_dir("busy-out");
    // A long flight holds the folder ...
    let child = Command::new(BIN)
        .args([
            "fly",
            "paper",
            "--no-plots",
            "--dt",
            "1e-5",
            "--duration",
            "15",
            "--out",
            dir.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the aerobat binary runs");
    let started = std::time::Instant::now();
    while !dir.join(".trace.csv.partial").exists() {
        assert!(
            started.elapsed().as_secs() < 60,
            "the first flight never started"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // ... so a second run into it is refused, and writes nothing there.
    let second = common::aerobat(&[
        "fly",
        "hover",
        "--no-plots",
        "--duration",
        "0.2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let killed = Command::new("kill")
        .args(["-KILL", &child.id().to_string()])
        .status()
        .expect("kill runs");
    let _ = child.wait_with_output();
    assert!(killed.success());
    assert_eq!(second.status.code(), Some(1), "{}", second.stderr);
    assert!(
        second.stderr.contains("in use by another aerobat run"),
        "{}",
        second.stderr
    );
    assert!(!dir.join("summary.json").exists());
    assert!(
        !dir.join("trace.csv").exists(),
        "a trace was completed in a busy folder"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_trace_beyond_the_documented_size_needs_force() {
    let dir = common::tmp_dir("huge-trace");
    // 7.5e7 steps: a trace of about 60 GB.
    let out = common::aerobat(&[
        "fly",
        "paper",
        "--dt",
        "2e-7",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", out.stderr);
    assert!(out.stderr.contains("--force"), "{}", out.stderr);
    assert!(out.stderr.contains("GB"), "{}", out.stderr);
    assert!(!dir.exists(), "output written for a refused flight");
    let help = common::aerobat(&["fly", "--help"]).stdout;
    assert!(help.contains("--force"), "{help}");
}

/// Waits until `child` has written `min_bytes` to `partial` (its output under way), sends it
/// `signal` once with kill(1), and returns what it printed and how it ended.
fn signal_once_writing(
    child: std::process::Child,
    partial: &std::path::Path,
    min_bytes: u64,
    signal: &str,
) -> std::process::Output {
    let started = std::time::Instant::now();
    while std::fs::metadata(partial).map_or(0, |m| m.len()) < min_bytes {
        assert!(
            started.elapsed().as_secs() < 60,
            "{} not written in 60 s",
            partial.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
    child.wait_with_output().expect("the run ends")
}

#[test]
fn a_signal_during_fly_keeps_the_trace_and_marks_the_summary() {
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let dir = common::tmp_dir(&format!("fly-signal{signal}"));
        let child = Command::new(BIN)
            .args([
                "fly",
                "paper",
                "--no-plots",
                "--dt",
                "1e-5",
                "--out",
                dir.to_str().unwrap(),
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the aerobat binary runs");
        let partial = dir.join(".trace.csv.partial");
        let out = signal_once_writing(child, &partial, 200_000, signal);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{signal}: {stderr}");
        assert!(stderr.contains("interrupted at t ="), "{stderr}");
        assert!(!partial.exists(), "the partial trace is left behind");
        let summary = common::read_summary(&dir);
        assert_eq!(summary["status"], "interrupted", "{summary}");
        assert_eq!(summary["interrupted"], true, "{summary}");
        assert!(summary["failure"].is_null(), "{summary}");
        let t_end = summary["t_end"].as_f64().expect("t_end");
        assert!(t_end > 0.0 && t_end < 15.0, "{summary}");
        let trace = common::Trace::read(&dir.join("trace.csv"));
        let last_t = trace.get(trace.rows.len() - 1, "t");
        assert!(
            (last_t - t_end).abs() < 1e-9,
            "trace ends at {last_t}, summary at {t_end}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
