//! `cargo xtask bench [--peer] [--collect] [-- <criterion filter>]`: runs every criterion bench
//! target of the workspace (`cargo bench --workspace --bench '*'`, release-like `bench` profile),
//! collects criterion's `<target>/criterion/**/new/{benchmark,estimates}.json` (parsed by hand,
//! std only), writes `<target>/bench-summary.json` and rewrites the generated section of
//! `docs/performance.md`: the exact command, the machine, the numbers, and the issue's targets
//! with a pass/fail column computed from the numbers. `--peer` first runs `docs/peer/run.sh`
//! (RotorPy in a scratch virtualenv), whose `<target>/peer/rotorpy.json` feeds the comparison
//! rows; `--collect` skips running and only re-collects and re-renders.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::{SystemTime, UNIX_EPOCH};

/// Start and end markers of the generated part of docs/performance.md.
const BEGIN: &str = "<!-- xtask bench: generated section, do not edit by hand -->";
const END: &str = "<!-- xtask bench: end of generated section -->";
/// Markers of the README's Speed table, which `cargo xtask bench` regenerates.
const README_BEGIN: &str = "<!-- xtask bench: README speed table, do not edit by hand -->";
const README_END: &str = "<!-- xtask bench: end of README speed table -->";

/// The command the generated section names.
const COMMAND: &str = "cargo xtask bench";

/// One criterion result.
#[derive(Debug, Clone)]
struct Estimate {
    /// Criterion's full id, e.g. `sim/step_sampled/dynamic`.
    id: String,
    /// Median of the per-iteration time, ns.
    median_ns: f64,
    /// Mean of the per-iteration time, ns.
    mean_ns: f64,
    /// Elements per iteration when the bench declared a throughput.
    elements: Option<f64>,
    /// Measured by this invocation (false: left over from an earlier, e.g. filtered, run).
    fresh: bool,
}

/// The peer measurement written by docs/peer/run.sh.
#[derive(Debug, Clone, Default)]
struct Peer {
    /// Raw numbers by key (seconds unless the key says otherwise).
    numbers: BTreeMap<String, f64>,
    /// Raw strings by key (versions, command).
    strings: BTreeMap<String, String>,
}

/// The outcome of one target of the issue.
struct Check {
    target: String,
    measured: String,
    limit: String,
    /// `None` when an input is missing (e.g. a baseline not implemented yet).
    pass: Option<bool>,
}

impl Check {
    /// The check of a derived measurement `value` (`None` when an input was not measured:
    /// then `missing` is shown and there is no verdict).
    fn of<T: Copy>(
        target: impl Into<String>,
        value: Option<T>,
        missing: &str,
        format: impl Fn(T) -> String,
        limit: &str,
        pass: impl Fn(T) -> bool,
    ) -> Self {
        Self {
            target: target.into(),
            measured: value.map_or_else(|| missing.to_owned(), format),
            limit: limit.to_owned(),
            pass: value.map(pass),
        }
    }
}

/// Runs the subcommand.
pub fn run(root: &Path, args: &[String]) -> ExitCode {
    match run_inner(root, args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask bench: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_inner(root: &Path, args: &[String]) -> Result<(), String> {
    let mut peer = false;
    let mut collect_only = false;
    let mut filter: Vec<String> = Vec::new();
    let mut iter = args.iter();
    while let Some(a) = iter.next() {
        match a.as_str() {
            "--peer" => peer = true,
            "--collect" => collect_only = true,
            "--" => filter.extend(iter.by_ref().cloned()),
            other => {
                return Err(format!(
                    "unknown argument `{other}`; usage: cargo xtask bench [--peer] [--collect] [-- <criterion filter>]"
                ));
            }
        }
    }
    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| if p.is_relative() { root.join(p) } else { p })
        .unwrap_or_else(|| root.join("target"));
    let criterion_dir = target_dir.join("criterion");
    let started = SystemTime::now();
    let load_before = load_average();

    if peer && !collect_only {
        println!("xtask bench: docs/peer/run.sh (RotorPy in a scratch virtualenv) ...");
        let status = Command::new("bash")
            .arg(root.join("docs/peer/run.sh"))
            .current_dir(root)
            .env("CARGO_TARGET_DIR", &target_dir)
            .status()
            .map_err(|e| format!("cannot run docs/peer/run.sh: {e}"))?;
        if !status.success() {
            return Err(format!("docs/peer/run.sh failed ({status})"));
        }
    }
    if !collect_only {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
        let mut cmd = Command::new(cargo);
        cmd.args(["bench", "--workspace", "--bench", "*"])
            .current_dir(root)
            .env("CRITERION_HOME", &criterion_dir);
        if !filter.is_empty() {
            cmd.arg("--").args(&filter);
        }
        println!(
            "xtask bench: cargo bench --workspace --bench '*'{} ...",
            if filter.is_empty() {
                String::new()
            } else {
                format!(" -- {}", filter.join(" "))
            }
        );
        let status = cmd
            .status()
            .map_err(|e| format!("cannot run cargo bench: {e}"))?;
        if !status.success() {
            return Err(format!("`cargo bench` failed ({status})"));
        }
    }

    let estimates = collect(
        &criterion_dir,
        if collect_only { None } else { Some(started) },
    )?;
    if estimates.is_empty() {
        return Err(format!(
            "no criterion results under {}; run `cargo xtask bench` without --collect",
            criterion_dir.display()
        ));
    }
    let peer = read_peer(&target_dir.join("peer/rotorpy.json"));
    let mut machine = Machine::detect();
    machine.load = if collect_only {
        "not recorded (--collect re-rendered earlier results)".to_owned()
    } else {
        format!("{load_before} before, {} after", load_average())
    };
    let checks = checks(&estimates, peer.as_ref());

    let summary_path = target_dir.join("bench-summary.json");
    std::fs::write(
        &summary_path,
        summary_json(&machine, &estimates, &checks, peer.as_ref()),
    )
    .map_err(|e| format!("cannot write {}: {e}", summary_path.display()))?;
    println!("xtask bench: wrote {}", summary_path.display());

    let doc_path = root.join("docs/performance.md");
    let doc = std::fs::read_to_string(&doc_path).unwrap_or_default();
    let section = markdown(&machine, &estimates, &checks, peer.as_ref());
    std::fs::write(&doc_path, splice(&doc, &section))
        .map_err(|e| format!("cannot write {}: {e}", doc_path.display()))?;
    println!("xtask bench: updated {}", doc_path.display());

    let readme_path = root.join("README.md");
    let readme = std::fs::read_to_string(&readme_path)
        .map_err(|e| format!("cannot read {}: {e}", readme_path.display()))?;
    let table = readme_speed(&machine, &estimates, peer.as_ref());
    std::fs::write(
        &readme_path,
        splice_between(&readme, &table, README_BEGIN, README_END),
    )
    .map_err(|e| format!("cannot write {}: {e}", readme_path.display()))?;
    println!("xtask bench: updated {}", readme_path.display());

    let failed: Vec<&Check> = checks.iter().filter(|c| c.pass == Some(false)).collect();
    for c in &checks {
        let status = match c.pass {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "n/a ",
        };
        println!(
            "  [{status}] {}: {} (target {})",
            c.target, c.measured, c.limit
        );
    }
    if !failed.is_empty() {
        println!(
            "xtask bench: {} of {} targets missed (reported, not an error)",
            failed.len(),
            checks.len()
        );
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Collection

/// Every `new/estimates.json` below `dir` with its `benchmark.json`; `fresh_since` marks which
/// were written by this run.
fn collect(dir: &Path, fresh_since: Option<SystemTime>) -> Result<Vec<Estimate>, String> {
    let mut found = Vec::new();
    walk(dir, &mut found);
    let mut out = Vec::new();
    for new_dir in found {
        let read = |name: &str| std::fs::read_to_string(new_dir.join(name));
        let (Ok(bench), Ok(est)) = (read("benchmark.json"), read("estimates.json")) else {
            continue;
        };
        let Some(id) = json_string(&bench, "full_id") else {
            continue;
        };
        let (Some(median_ns), Some(mean_ns)) = (
            json_number_in(&est, "median", "point_estimate"),
            json_number_in(&est, "mean", "point_estimate"),
        ) else {
            return Err(format!(
                "cannot read the estimates of {id} in {}",
                new_dir.display()
            ));
        };
        let elements = json_number_in(&bench, "throughput", "Elements");
        let fresh = match fresh_since {
            None => true,
            Some(t0) => std::fs::metadata(new_dir.join("estimates.json"))
                .and_then(|m| m.modified())
                .is_ok_and(|m| m >= t0),
        };
        out.push(Estimate {
            id,
            median_ns,
            mean_ns,
            elements,
            fresh,
        });
    }
    out.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(out)
}

/// Collects every directory named `new` that holds an `estimates.json`.
fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "new") && path.join("estimates.json").is_file()
            {
                out.push(path);
            } else {
                walk(&path, out);
            }
        }
    }
}

/// The string value of the first `"key":"…"` in `text` (no escapes in our keys' values).
fn json_string(text: &str, key: &str) -> Option<String> {
    let pattern = format!("\"{key}\"");
    let rest = &text[text.find(&pattern)? + pattern.len()..];
    let rest = rest.trim_start().strip_prefix(':')?.trim_start();
    let rest = rest.strip_prefix('"')?;
    Some(rest[..rest.find('"')?].to_owned())
}

/// The number value of the first `"key": <number>` in `text`.
fn json_number(text: &str, key: &str) -> Option<f64> {
    let pattern = format!("\"{key}\"");
    let rest = &text[text.find(&pattern)? + pattern.len()..];
    let rest = rest.trim_start().strip_prefix(':')?.trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '-' | '+' | '.' | 'e' | 'E')))
        .unwrap_or(rest.len());
    rest[..end].parse().ok()
}

/// The number value of `"inner"` within the value of the first `"outer"` in `text`.
fn json_number_in(text: &str, outer: &str, inner: &str) -> Option<f64> {
    let pattern = format!("\"{outer}\"");
    let rest = &text[text.find(&pattern)? + pattern.len()..];
    let rest = rest.trim_start().strip_prefix(':')?.trim_start();
    if rest.starts_with("null") {
        return None;
    }
    // Limit the search to the object that is `outer`'s value.
    let mut depth = 0usize;
    let mut end = rest.len();
    for (i, c) in rest.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    end = i + 1;
                    break;
                }
            }
            _ => {}
        }
    }
    json_number(&rest[..end], inner)
}

fn read_peer(path: &Path) -> Option<Peer> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut peer = Peer::default();
    // A flat object of "key": number | "string" pairs.
    let body = text.trim().trim_start_matches('{').trim_end_matches('}');
    for part in body.split(',') {
        let Some((k, v)) = part.split_once(':') else {
            continue;
        };
        let k = k.trim().trim_matches('"').to_owned();
        let v = v.trim();
        if let Some(s) = v.strip_prefix('"') {
            peer.strings.insert(k, s.trim_end_matches('"').to_owned());
        } else if let Ok(x) = v.parse::<f64>() {
            peer.numbers.insert(k, x);
        }
    }
    Some(peer)
}

// ---------------------------------------------------------------------------------------------
// Machine

struct Machine {
    /// The 1-minute load average before and after the run: other processes on the machine
    /// inflate wall-clock medians.
    load: String,
    cpu: String,
    threads: usize,
    arch: &'static str,
    os: &'static str,
    rustc: String,
    date: String,
}

impl Machine {
    fn detect() -> Self {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, v)| v.trim().to_owned())
            })
            .unwrap_or_else(|| "unknown CPU".to_owned());
        let threads = std::thread::available_parallelism().map_or(0, |n| n.get());
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_owned());
        let rustc = Command::new(rustc)
            .arg("--version")
            .output()
            .ok()
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_owned())
            .unwrap_or_else(|| "unknown rustc".to_owned());
        let secs = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        Self {
            load: String::new(),
            cpu,
            threads,
            arch: std::env::consts::ARCH,
            os: std::env::consts::OS,
            rustc,
            date: civil_date(secs),
        }
    }

    fn line(&self) -> String {
        let load = if self.load.is_empty() {
            String::new()
        } else {
            format!("; 1-min load average {}", self.load)
        };
        format!(
            "{} ({} hardware threads, {} {}), {}{load}",
            self.cpu, self.threads, self.arch, self.os, self.rustc
        )
    }
}

/// The 1-minute load average from /proc/loadavg ("?" where unavailable).
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "?".to_owned())
}

/// `YYYY-MM-DD` (UTC) of a Unix time (Hinnant's days-to-civil algorithm).
fn civil_date(unix_secs: u64) -> String {
    let z = (unix_secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

// ---------------------------------------------------------------------------------------------
// Targets of the benchmarks issue

/// The moving-frame controllers (ids under control/evaluate/, sim/step_*/, sim/flight_*/).
const MOVING_FRAME: &[&str] = &["dynamic", "quasi_static"];

fn checks(estimates: &[Estimate], peer: Option<&Peer>) -> Vec<Check> {
    let get = |id: &str| estimates.iter().find(|e| e.id == id).map(|e| e.median_ns);
    let both = |a: Option<f64>, b: Option<f64>| a.zip(b);
    let mut out = Vec::new();
    let upper = |target: String, value: Option<f64>, limit_ns: f64| {
        Check::of(
            target,
            value,
            "missing",
            format_ns,
            &format!("≤ {}", format_ns(limit_ns)),
            |v| v <= limit_ns,
        )
    };
    let lee = get("control/evaluate/lee");
    for c in MOVING_FRAME {
        let eval = get(&format!("control/evaluate/{c}"));
        out.push(upper(format!("{c}: controller evaluation"), eval, 250.0));
        out.push(Check::of(
            format!("{c}: evaluation vs aerobat's Lee"),
            both(eval, lee),
            "missing (`control/evaluate/lee` not measured)",
            |(e, l)| format!("{:.2}×", e / l),
            "≤ 2×",
            |(e, l)| e <= 2.0 * l,
        ));
    }
    for c in MOVING_FRAME {
        out.push(upper(
            format!("{c}: sampled-data closed-loop step"),
            get(&format!("sim/step_sampled/{c}")),
            400.0,
        ));
        out.push(upper(
            format!("{c}: continuous-time closed-loop step"),
            get(&format!("sim/step_continuous/{c}")),
            1200.0,
        ));
        out.push(upper(
            format!("{c}: 10 s flight at 1 kHz, sampled-data, no trace output"),
            get(&format!("sim/flight_10s_sampled/{c}")),
            5e6,
        ));
        out.push(upper(
            format!("{c}: 10 s flight at 1 kHz, continuous-time, no trace output"),
            get(&format!("sim/flight_10s_continuous/{c}")),
            15e6,
        ));
    }
    let ours = get("sim/flight_10s_csv/dynamic");
    let theirs = peer.and_then(|p| p.numbers.get("rotorpy_1khz_total_s").copied());
    out.push(Check::of(
        "10 s flight at 1 kHz incl. CSV trace vs RotorPy (same rate)",
        both(ours, theirs).map(|(a, r)| r * 1e9 / a),
        "missing (run `cargo xtask bench --peer`)",
        |ratio| format!("{ratio:.0}× faster"),
        "≥ 500×",
        |ratio| ratio >= 500.0,
    ));
    let campaign = |threads: &str| {
        estimates
            .iter()
            .find(|e| e.id == format!("sim/campaign_1000/{threads}"))
    };
    let two = campaign("2");
    out.push(Check::of(
        "campaign, 2 threads, sampled-data 1 kHz",
        two.and_then(|e| e.elements.map(|n| n / (e.median_ns * 1e-9))),
        "missing",
        |r| format!("{:.2} M drone-steps/s", r / 1e6),
        "≥ 2 M drone-steps/s",
        |r| r >= 2e6,
    ));
    out.push(Check::of(
        "campaign speed-up, 2 threads vs 1",
        both(campaign("1").map(|e| e.median_ns), two.map(|e| e.median_ns)).map(|(a, b)| a / b),
        "missing",
        |s| format!("{s:.2}×"),
        "≥ 1.8×",
        |s| s >= 1.8,
    ));
    let plan = |n: &str| get(&format!("flat/plan_min_snap/{n}"));
    out.push(upper(
        "minimum-snap planning, 1000 waypoints".to_owned(),
        plan("1000"),
        50e6,
    ));
    out.push(Check::of(
        "minimum-snap planning growth, 100 → 1000 waypoints",
        both(plan("100"), plan("1000")).map(|(a, b)| (b / a).log10()),
        "missing",
        |g| format!("O(n^{g:.2})"),
        "linear (exponent ≤ 1.2)",
        |g| g <= 1.2,
    ));
    out.push(Check::of(
        "min-snap sampling, 1000 vs 10 segments",
        both(
            get("flat/sample/min_snap_10"),
            get("flat/sample/min_snap_1000"),
        )
        .map(|(a, b)| b / a),
        "missing",
        |g| format!("{g:.2}×"),
        "≤ 1.5× (binary search only)",
        |g| g <= 1.5,
    ));
    out.push(Check::of(
        "writing a 10 s / 1 kHz CSV trace vs simulating it",
        both(
            get("sim/flight_10s_sampled/dynamic"),
            get("sim/flight_10s_csv/dynamic"),
        )
        .map(|(sim, csv)| ((csv - sim).max(0.0), sim)),
        "missing",
        |(w, s)| format!("{} ({:.1}× the simulation)", format_ns(w), w / s),
        "< 10× the simulation",
        |(w, s)| w < 10.0 * s,
    ));
    out
}

// ---------------------------------------------------------------------------------------------
// Output

fn format_ns(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.2} s", ns / 1e9)
    }
}

fn json_escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

fn summary_json(
    machine: &Machine,
    estimates: &[Estimate],
    checks: &[Check],
    peer: Option<&Peer>,
) -> String {
    let mut s = String::new();
    s.push_str("{\n");
    let _ = writeln!(s, "  \"command\": \"{COMMAND}\",");
    let _ = writeln!(s, "  \"date\": \"{}\",", machine.date);
    let _ = writeln!(
        s,
        "  \"machine\": {{\"cpu\": \"{}\", \"threads\": {}, \"arch\": \"{}\", \"os\": \"{}\", \"rustc\": \"{}\", \"load_average\": \"{}\"}},",
        json_escape(&machine.cpu),
        machine.threads,
        machine.arch,
        machine.os,
        json_escape(&machine.rustc),
        json_escape(&machine.load)
    );
    s.push_str("  \"benchmarks\": [\n");
    for (i, e) in estimates.iter().enumerate() {
        let elements = e
            .elements
            .map_or_else(|| "null".to_owned(), |n| format!("{n}"));
        let _ = write!(
            s,
            "    {{\"id\": \"{}\", \"median_ns\": {}, \"mean_ns\": {}, \"elements_per_iteration\": {}, \"fresh\": {}}}",
            json_escape(&e.id),
            e.median_ns,
            e.mean_ns,
            elements,
            e.fresh
        );
        s.push_str(if i + 1 < estimates.len() { ",\n" } else { "\n" });
    }
    s.push_str("  ],\n  \"targets\": [\n");
    for (i, c) in checks.iter().enumerate() {
        let pass = c.pass.map_or_else(|| "null".to_owned(), |p| p.to_string());
        let _ = write!(
            s,
            "    {{\"target\": \"{}\", \"measured\": \"{}\", \"limit\": \"{}\", \"pass\": {}}}",
            json_escape(&c.target),
            json_escape(&c.measured),
            json_escape(&c.limit),
            pass
        );
        s.push_str(if i + 1 < checks.len() { ",\n" } else { "\n" });
    }
    s.push_str("  ],\n  \"peer\": ");
    match peer {
        None => s.push_str("null\n"),
        Some(p) => {
            s.push('{');
            let mut first = true;
            for (k, v) in &p.strings {
                let _ = write!(
                    s,
                    "{}\"{}\": \"{}\"",
                    if first { "" } else { ", " },
                    json_escape(k),
                    json_escape(v)
                );
                first = false;
            }
            for (k, v) in &p.numbers {
                let _ = write!(
                    s,
                    "{}\"{}\": {}",
                    if first { "" } else { ", " },
                    json_escape(k),
                    v
                );
                first = false;
            }
            s.push_str("}\n");
        }
    }
    s.push_str("}\n");
    s
}

fn markdown(
    machine: &Machine,
    estimates: &[Estimate],
    checks: &[Check],
    peer: Option<&Peer>,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{BEGIN}");
    let _ = writeln!(s);
    let _ = writeln!(s, "Measured on {} by `{COMMAND}`.", machine.date);
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "- Command: `{COMMAND}` (runs `cargo bench --workspace --bench '*'`; criterion medians)"
    );
    let _ = writeln!(s, "- Machine: {}", machine.line());
    let _ = writeln!(s, "- Summary JSON: `target/bench-summary.json`");
    let _ = writeln!(s);
    let _ = writeln!(s, "### Targets");
    let _ = writeln!(s);
    let _ = writeln!(s, "| target | measured | limit | status |");
    let _ = writeln!(s, "| --- | --- | --- | --- |");
    for c in checks {
        let status = match c.pass {
            Some(true) => "pass",
            Some(false) => "**miss**",
            None => "n/a",
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            c.target, c.measured, c.limit, status
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "### All benchmarks");
    let _ = writeln!(s);
    let _ = writeln!(s, "| benchmark | median | mean | throughput |");
    let _ = writeln!(s, "| --- | --- | --- | --- |");
    for e in estimates {
        let unit = if e.id.starts_with("flat/plan") {
            "waypoints/s"
        } else {
            "drone-steps/s"
        };
        let throughput = e.elements.map_or_else(String::new, |n| {
            let per_s = n / (e.median_ns * 1e-9);
            format!("{:.2} M {unit}", per_s / 1e6)
        });
        let stale = if e.fresh { "" } else { " (earlier run)" };
        let _ = writeln!(
            s,
            "| `{}`{} | {} | {} | {} |",
            e.id,
            stale,
            format_ns(e.median_ns),
            format_ns(e.mean_ns),
            throughput
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "### Peer: RotorPy");
    let _ = writeln!(s);
    match peer {
        None => {
            let _ = writeln!(
                s,
                "Not measured in this run (`cargo xtask bench --peer` runs `docs/peer/run.sh`)."
            );
        }
        Some(p) => peer_table(&mut s, p, estimates),
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "{END}");
    s
}

fn peer_table(s: &mut String, p: &Peer, estimates: &[Estimate]) {
    let get = |id: &str| estimates.iter().find(|e| e.id == id).map(|e| e.median_ns);
    let version = |k: &str| p.strings.get(k).map_or("?", String::as_str);
    let _ = writeln!(
        s,
        "RotorPy {} (Python {}, NumPy {}, SciPy {}), installed from PyPI into a scratch virtualenv by `docs/peer/run.sh` on {} (1-min load average {} before, {} after); `SE3Control` + `Multirotor` (its default `solve_ivp` integration), `ThreeDCircularTraj` radius 1 m at 0.2 Hz, 10 s, results written with `Environment.save_to_csv`. Wall time by `time.perf_counter`, best of {} runs, imports excluded; aerobat's column is this run's criterion medians.",
        version("rotorpy"),
        version("python"),
        version("numpy"),
        version("scipy"),
        version("date"),
        p.numbers
            .get("load_average_before")
            .map_or_else(|| "?".to_owned(), |l| format!("{l:.2}")),
        p.numbers
            .get("load_average_after")
            .map_or_else(|| "?".to_owned(), |l| format!("{l:.2}")),
        p.numbers.get("repeats").copied().unwrap_or(1.0)
    );
    let _ = writeln!(s);
    let _ = writeln!(s, "| measurement | RotorPy | aerobat | ratio |");
    let _ = writeln!(s, "| --- | --- | --- | --- |");
    let ours_csv = get("sim/flight_10s_csv/dynamic");
    let ours_sim = get("sim/flight_10s_sampled/dynamic");
    let row = |s: &mut String, what: &str, theirs_s: Option<f64>, ours_ns: Option<f64>| {
        let theirs = theirs_s.map_or_else(|| "missing".to_owned(), |v| format_ns(v * 1e9));
        let ours = ours_ns.map_or_else(|| "missing".to_owned(), format_ns);
        let ratio = match (theirs_s, ours_ns) {
            (Some(t), Some(o)) => format!("{:.0}×", t * 1e9 / o),
            _ => "—".to_owned(),
        };
        let _ = writeln!(s, "| {what} | {theirs} | {ours} | {ratio} |");
    };
    row(
        s,
        "10 s at 1 kHz, simulation + CSV trace (same rate)",
        p.numbers.get("rotorpy_1khz_total_s").copied(),
        ours_csv,
    );
    row(
        s,
        "10 s at 1 kHz, simulation only",
        p.numbers.get("rotorpy_1khz_sim_s").copied(),
        ours_sim,
    );
    row(
        s,
        "10 s at RotorPy's default 100 Hz (simulation + CSV) vs aerobat at 1 kHz",
        p.numbers.get("rotorpy_100hz_total_s").copied(),
        ours_csv,
    );
    row(
        s,
        "one Lee SE(3) evaluation (`SE3Control.update` vs `control/evaluate/lee`)",
        p.numbers.get("rotorpy_update_median_s").copied(),
        get("control/evaluate/lee"),
    );
    row(
        s,
        "one evaluation, `SE3Control.update` vs aerobat's dynamic feedback",
        p.numbers.get("rotorpy_update_median_s").copied(),
        get("control/evaluate/dynamic"),
    );
}

/// The README's short Speed table: the headline rows of this run, with the date and command.
fn readme_speed(machine: &Machine, estimates: &[Estimate], peer: Option<&Peer>) -> String {
    let get = |id: &str| estimates.iter().find(|e| e.id == id).map(|e| e.median_ns);
    let ns = |v: Option<f64>| v.map_or_else(|| "—".to_owned(), format_ns);
    let mut s = String::new();
    let _ = writeln!(s, "{README_BEGIN}");
    let _ = writeln!(
        s,
        "| median of `{COMMAND}`, {} | dynamic | quasi-static | Lee (baseline) |",
        machine.date
    );
    let _ = writeln!(s, "| --- | --- | --- | --- |");
    let row = |s: &mut String, what: &str, ids: [&str; 3]| {
        let _ = writeln!(
            s,
            "| {what} | {} | {} | {} |",
            ns(get(ids[0])),
            ns(get(ids[1])),
            ns(get(ids[2]))
        );
    };
    row(
        &mut s,
        "one controller evaluation",
        [
            "control/evaluate/dynamic",
            "control/evaluate/quasi_static",
            "control/evaluate/lee",
        ],
    );
    row(
        &mut s,
        "closed-loop step, sampled-data (reference, law, RKMK4)",
        [
            "sim/step_sampled/dynamic",
            "sim/step_sampled/quasi_static",
            "sim/step_sampled/lee",
        ],
    );
    row(
        &mut s,
        "10 s flight at 1 kHz, sampled-data",
        [
            "sim/flight_10s_sampled/dynamic",
            "sim/flight_10s_sampled/quasi_static",
            "sim/flight_10s_sampled/lee",
        ],
    );
    let rotorpy = peer
        .and_then(|p| p.numbers.get("rotorpy_1khz_total_s").copied())
        .zip(get("sim/flight_10s_csv/dynamic"))
        .map_or_else(
            || "not measured (`cargo xtask bench --peer`)".to_owned(),
            |(theirs_s, ours_ns)| format!("{:.0}× faster", theirs_s * 1e9 / ours_ns),
        );
    let _ = writeln!(
        s,
        "| 10 s flight with its CSV trace, vs RotorPy's SE3 controller and simulator | {rotorpy} | | |"
    );
    let _ = writeln!(s, "{README_END}");
    s
}

/// Replaces the generated section of `doc` (or appends it).
fn splice(doc: &str, section: &str) -> String {
    splice_between(doc, section, BEGIN, END)
}

/// Replaces the text from `begin` to `end` (markers included) with `section`, or appends it.
fn splice_between(doc: &str, section: &str, begin: &str, end: &str) -> String {
    match (doc.find(begin), doc.find(end)) {
        (Some(b), Some(e)) if e > b => {
            format!(
                "{}{}{}",
                &doc[..b],
                section.trim_end(),
                &doc[e + end.len()..]
            )
        }
        _ => {
            let mut out = doc.trim_end().to_owned();
            if !out.is_empty() {
                out.push_str("\n\n");
            }
            out.push_str(section);
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_criterion_estimates() {
        let est = r#"{"mean":{"confidence_interval":{"confidence_level":0.95,"lower_bound":13.1,"upper_bound":14.4},"point_estimate":13.776,"standard_error":0.31},"median":{"confidence_interval":{"confidence_level":0.95,"lower_bound":12.5,"upper_bound":14.2},"point_estimate":13.554,"standard_error":0.47},"slope":null}"#;
        assert_eq!(json_number_in(est, "mean", "point_estimate"), Some(13.776));
        assert_eq!(
            json_number_in(est, "median", "point_estimate"),
            Some(13.554)
        );
        assert_eq!(json_number_in(est, "slope", "point_estimate"), None);
        let bench = r#"{"group_id":"sim","function_id":"campaign_1000","value_str":"2","throughput":{"Elements":1000000},"full_id":"sim/campaign_1000/2"}"#;
        assert_eq!(
            json_string(bench, "full_id").as_deref(),
            Some("sim/campaign_1000/2")
        );
        assert_eq!(json_number_in(bench, "throughput", "Elements"), Some(1e6));
        let none = r#"{"throughput":null,"full_id":"a/b"}"#;
        assert_eq!(json_number_in(none, "throughput", "Elements"), None);
    }

    #[test]
    fn readme_table_names_the_run_and_marks_missing_rows() {
        let machine = Machine {
            date: "2026-12-18".to_owned(),
            ..Machine::detect()
        };
        let estimates = [Estimate {
            id: "control/evaluate/dynamic".to_owned(),
            median_ns: 104.0,
            mean_ns: 100.0,
            elements: None,
            fresh: true,
        }];
        let table = readme_speed(&machine, &estimates, None);
        assert!(table.starts_with(README_BEGIN));
        assert!(table.trim_end().ends_with(README_END));
        assert!(table.contains("`cargo xtask bench`, 2026-12-18"));
        assert!(table.contains("| one controller evaluation | 104.0 ns | — | — |"));
        assert!(table.contains("not measured (`cargo xtask bench --peer`)"));
        let readme = format!("# R\n\n{README_BEGIN}\nold\n{README_END}\n\nafter\n");
        let spliced = splice_between(&readme, &table, README_BEGIN, README_END);
        assert!(!spliced.contains("old"));
        assert!(spliced.ends_with("\n\nafter\n"));
    }

    #[test]
    fn civil_dates() {
        assert_eq!(civil_date(0), "1970-01-01");
        assert_eq!(civil_date(951_782_400), "2000-02-29");
        assert_eq!(civil_date(1_709_164_800), "2024-02-29");
    }

    #[test]
    fn splices_generated_section() {
        let section = format!("{BEGIN}\nnew\n{END}\n");
        let doc = format!("# T\n\nintro\n\n{BEGIN}\nold\n{END}\n\nafter\n");
        let out = splice(&doc, &section);
        assert!(out.contains("new") && !out.contains("old") && out.ends_with("after\n"));
        assert!(splice("# T\n", &section).starts_with("# T\n\n<!--"));
    }
}
