//! `cargo xtask browser`: the real-browser test of the replay pages. Builds the CLI (the dev
//! profile, which `cargo test --workspace` has already built, so CI compiles nothing twice),
//! writes `replay.html` of `paper`, of `loop` and of a `loop` comparison into
//! `target/browser/`, installs the test's npm packages (`npm ci`, once) and runs
//! `crates/aerobat/tests/browser/replay.test.mjs` with Node against headless Chromium
//! (`/usr/bin/chromium`, or `$CHROMIUM`). Screenshots land in `target/browser/*.png`.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// Runs `program args` in `dir`, failing with `hint` when it cannot start or fails.
fn run(dir: &Path, program: &str, args: &[&str], hint: &str) -> Result<(), String> {
    let status = Command::new(program)
        .args(args)
        .current_dir(dir)
        .status()
        .map_err(|e| format!("cannot run {program}: {e} ({hint})"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

/// The whole test; an error says which step failed.
pub fn test(root: &Path) -> Result<(), String> {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".to_owned());
    if !Path::new(&chromium).exists() {
        return Err(format!(
            "no Chromium at {chromium}: install Debian's package (`apt-get install -y chromium`) or set CHROMIUM"
        ));
    }
    crate::cargo(
        root,
        &["build", "--locked", "-p", "aerobat", "--bin", "aerobat"],
        &[],
    )?;
    let out = root.join("target").join("browser");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let cli = root.join("target").join("debug").join("aerobat");
    let cli = cli.to_str().ok_or("the target path is not UTF-8")?;
    let dir = |name: &str| out.join(name).to_string_lossy().into_owned();
    for (args, name) in [
        (vec!["fly", "paper", "--replay"], "paper"),
        (vec!["fly", "loop", "--replay"], "loop"),
        (
            vec![
                "compare",
                "loop",
                "--controllers",
                "dynamic,quasi-static,euler",
                "--replay",
            ],
            "compare-loop",
        ),
    ] {
        let t = Instant::now();
        let target = dir(name);
        let mut all = args.clone();
        all.extend(["--out", &target]);
        run(root, cli, &all, "the CLI was just built")?;
        println!(
            "xtask browser: wrote {target}/replay.html ({:.2} s with the flight)",
            t.elapsed().as_secs_f64()
        );
    }
    let tests = root
        .join("crates")
        .join("aerobat")
        .join("tests")
        .join("browser");
    if !tests.join("node_modules").join("playwright-core").exists() {
        run(
            &tests,
            "npm",
            &["ci", "--no-audit", "--no-fund"],
            "install Node.js and npm",
        )?;
    }
    let out = out.to_str().ok_or("the target path is not UTF-8")?;
    run(
        &tests,
        "node",
        &["replay.test.mjs", out],
        "install Node.js (18 or newer)",
    )
}
