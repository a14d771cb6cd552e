//! End-to-end: the `aerobat` binary flies every built-in scenario with both moving-frame
//! controllers, and the tracking claims are checked from the files it writes — the trace CSV a
//! user would read (the stable columns of docs/output-format.md, in order) and `summary.json` — not from the library.
//!
//! Claims checked, per scenario and controller:
//! - the run completes, exit status 0, and all seven outputs exist;
//! - the final position error is small (measured values in the comments below; thresholds
//!   leave a margin of ≈ 2–10× over the measurement);
//! - the twist error follows its designed ODE (17) exactly: every built-in starts with zero
//!   attitude-rate error, so δ(t) = δ₀ e^{−λt}(1 + λt) with λ = 1.5 rad/s (both laws);
//! - dynamic feedback: every built-in starts with ḋ(0) = 0 and the thrust axis on the reference
//!   one, and ξ(0) is nominal, so (d, ḋ, d̈, d⃛)(0) = (d₀, 0, 0, 0) and d(t) = d₀·p(t),
//!   p(t) = e^{−λt}(1 + λt + (λt)²/2 + (λt)³/6), the solution of (19) with all poles at −λ;
//! - quasi-static feedback at hover (R_R = I): d̄_z(t) = d₀_z e^{−λt}(1 + λt) by (21a) and the
//!   lateral components follow p(t) by (21b);
//! - the summary names the scenario, controller and the poles used, and has every field.

mod common;

use common::{Trace, aerobat, read_summary, tmp_dir};

/// λ of the default poles, rad/s.
const LAMBDA: f64 = 1.5;

/// Solution of (s + λ)⁴ y = 0 with y(0) = 1 and zero derivatives.
fn p4(t: f64) -> f64 {
    let x = LAMBDA * t;
    (-x).exp() * (1.0 + x + x * x / 2.0 + x * x * x / 6.0)
}

/// Solution of (s + λ)² y = 0 with y(0) = 1, ẏ(0) = 0.
fn p2(t: f64) -> f64 {
    let x = LAMBDA * t;
    (-x).exp() * (1.0 + x)
}

/// Flies `scenario` with `controller` and checks the claims; `final_error` bounds ‖d(T)‖.
fn check(scenario: &str, controller: &str, final_error: f64) {
    let dir = tmp_dir(&format!("e2e-{scenario}-{controller}"));
    let out = aerobat(&[
        "fly",
        scenario,
        "--controller",
        controller,
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{scenario}/{controller}: {}",
        out.stderr
    );
    for f in [
        "trace.csv",
        "summary.json",
        "path.svg",
        "error.svg",
        "attitude.svg",
        "rotors.svg",
        "margins.svg",
    ] {
        let path = dir.join(f);
        let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(len > 100, "{scenario}/{controller}: {f} missing or empty");
    }
    assert!(out.stdout.contains("completed"), "{}", out.stdout);

    let trace = Trace::read(&dir.join("trace.csv"));
    trace.assert_design_header();
    let rows = trace.rows.len();
    assert!(rows > 1000, "{scenario}/{controller}: only {rows} rows");
    let t0 = trace.get(0, "t");
    let d0 = [trace.get(0, "dx"), trace.get(0, "dy"), trace.get(0, "dz")];
    let delta0 = trace.get(0, "delta");
    let mut worst_delta: f64 = 0.0;
    let mut worst_d: f64 = 0.0;
    let mut worst_dbar: f64 = 0.0;
    for k in 0..rows {
        let t = trace.get(k, "t") - t0;
        worst_delta = worst_delta.max((trace.get(k, "delta") - delta0 * p2(t)).abs());
        if controller == "dynamic" {
            for (i, c) in ["dx", "dy", "dz"].iter().enumerate() {
                worst_d = worst_d.max((trace.get(k, c) - d0[i] * p4(t)).abs());
            }
        }
        if controller == "quasi-static" && scenario == "hover" {
            let expected = [d0[0] * p4(t), d0[1] * p4(t), d0[2] * p2(t)];
            for (i, c) in ["dbar_x", "dbar_y", "dbar_z"].iter().enumerate() {
                worst_dbar = worst_dbar.max((trace.get(k, c) - expected[i]).abs());
            }
        }
    }
    assert!(
        worst_delta < 1e-7,
        "{scenario}/{controller}: δ departs from (17) by {worst_delta:e} rad"
    );
    assert!(
        worst_d < 1e-7,
        "{scenario}/{controller}: d departs from (19) by {worst_d:e} m"
    );
    assert!(
        worst_dbar < 1e-7,
        "{scenario}/{controller}: d̄ departs from (21) by {worst_dbar:e} m"
    );

    let last = rows - 1;
    let final_d = (0..3)
        .map(|i| trace.get(last, ["dx", "dy", "dz"][i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        final_d < final_error,
        "{scenario}/{controller}: final error {final_d:e} m"
    );

    let s = read_summary(&dir);
    assert_eq!(s["scenario"], scenario);
    assert_eq!(s["controller"], controller);
    assert_eq!(s["status"], "completed");
    assert!(s["failure"].is_null());
    for field in [
        "max_position_error",
        "rms_position_error",
        "final_position_error",
        "min_free_fall_margin",
        "min_singularity_margin",
        "saturated_time",
        "wall_time_s",
        "dt",
        "duration",
        "steps",
    ] {
        assert!(
            s[field].is_number(),
            "{scenario}/{controller}: summary.{field} = {}",
            s[field]
        );
    }
    let summary_final = s["final_position_error"].as_f64().unwrap();
    assert!(
        (summary_final - final_d).abs() <= 1e-12 + 1e-9 * final_d,
        "summary and trace disagree"
    );
    let poles = &s["poles"];
    assert_eq!(poles["delta"], serde_json::json!([-1.5, -1.5]));
    if controller == "dynamic" {
        assert_eq!(
            poles["position"],
            serde_json::json!([-1.5, -1.5, -1.5, -1.5])
        );
    } else {
        assert_eq!(poles["along"], serde_json::json!([-1.5, -1.5]));
        assert_eq!(
            poles["lateral"],
            serde_json::json!([-1.5, -1.5, -1.5, -1.5])
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

// Measured final errors at dt = 1e-3 (dynamic / quasi-static), with `aerobat fly NAME -c KIND`:
// paper 4.1e-7 / 6.0e-7 m (15 s), loop 2.4e-4 / 5.8e-4 m (10 s), barrel-roll 6.3e-5 / 2.7e-4 m
// (10 s), figure-eight 6.1e-8 / 8.6e-8 m (16 s), waypoints 3.7e-6 / 3.3e-6 m (12.4 s),
// heading-flip 0 / 0 m, hover 2.2e-5 / 2.0e-5 m (12 s). The loop and barrel roll are short for
// the slow poles (the transient of (s + 1.5)⁴ is still ≈ 2e-4 of d₀ at 10 s).

#[test]
fn paper() {
    check("paper", "dynamic", 1e-5);
    check("paper", "quasi-static", 1e-5);
}

#[test]
fn vertical_loop() {
    check("loop", "dynamic", 1e-3);
    check("loop", "quasi-static", 1e-3);
}

#[test]
fn barrel_roll() {
    check("barrel-roll", "dynamic", 1e-3);
    check("barrel-roll", "quasi-static", 1e-3);
}

#[test]
fn figure_eight() {
    check("figure-eight", "dynamic", 1e-5);
    check("figure-eight", "quasi-static", 1e-5);
}

#[test]
fn waypoints() {
    check("waypoints", "dynamic", 1e-4);
    check("waypoints", "quasi-static", 1e-4);
}

#[test]
fn heading_flip() {
    check("heading-flip", "dynamic", 1e-9);
    check("heading-flip", "quasi-static", 1e-9);
}

#[test]
fn hover() {
    check("hover", "dynamic", 1e-4);
    check("hover", "quasi-static", 1e-4);
}

/// The paper with integral action and the thrust-scale estimate: a perfect model keeps the
/// estimate at its consistent value k̂ = 1 on every row, the integral columns follow the others,
/// and summary.json carries the final integral states.
#[test]
fn paper_integral() {
    let dir = tmp_dir("e2e-paper-integral");
    let out = aerobat(&["fly", "paper-integral", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", out.stderr);
    let trace = Trace::read(&dir.join("trace.csv"));
    trace.assert_design_header();
    let tail: Vec<&str> = trace.header[trace.header.len() - 8..]
        .iter()
        .map(String::as_str)
        .collect();
    assert_eq!(
        tail,
        [
            "integral_x",
            "integral_y",
            "integral_z",
            "integral_delta",
            "thrust_scale",
            "disturbance_x",
            "disturbance_y",
            "disturbance_z"
        ]
    );
    let rows = trace.rows.len();
    assert!(rows > 1000, "only {rows} rows");
    for k in 0..rows {
        let k_hat = trace.get(k, "thrust_scale");
        assert!((k_hat - 1.0).abs() < 1e-12, "row {k}: k̂ = {k_hat}");
    }
    let last = rows - 1;
    let final_d = ["dx", "dy", "dz"]
        .iter()
        .map(|c| trace.get(last, c).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(final_d < 1e-4, "final error {final_d:e} m");
    let s = read_summary(&dir);
    assert_eq!(s["status"], "completed");
    assert!(
        s["integral"]["thrust_scale"].is_number(),
        "{}",
        s["integral"]
    );
    assert_eq!(
        s["integral"]["position_integral"].as_array().map(Vec::len),
        Some(3)
    );
}

/// Every built-in is covered above.
#[test]
fn every_builtin_is_tested() {
    let names: Vec<&str> = aerobat::scenario::BUILTIN.iter().map(|b| b.name).collect();
    assert_eq!(
        names,
        [
            "paper",
            "paper-integral",
            "loop",
            "barrel-roll",
            "figure-eight",
            "waypoints",
            "heading-flip",
            "hover"
        ]
    );
}

/// `aerobat fly` without arguments flies the paper scenario with the dynamic feedback.
#[test]
fn fly_defaults_to_the_paper_scenario() {
    let dir = tmp_dir("e2e-default");
    let out = aerobat(&[
        "fly",
        "--no-plots",
        "--duration",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", out.stderr);
    let s = read_summary(&dir);
    assert_eq!(s["scenario"], "paper");
    assert_eq!(s["controller"], "dynamic");
    std::fs::remove_dir_all(&dir).ok();
}
