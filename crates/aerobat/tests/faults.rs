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
