//! The CLI's behaviour at its edges: bad scenario files (each message names the field, the exit
//! status is non-zero and nothing is written), an unknown controller, a flight
//! that fails (partial trace, failed summary, exit status 2), `list`, `show`, `compare` and
//! `campaign`.

mod common;

use common::{Trace, aerobat, read_summary, tmp_dir};

const HOVER: &str = "duration = 1.0\n[trajectory]\nkind = \"hover\"\n[heading]\nkind = \"fixed\"\n";

/// Writes `src` to a scenario file, flies it, and checks the failure names `field` and `words`.
fn rejects(name: &str, src: &str, field: &str, words: &str) {
    let dir = tmp_dir(&format!("bad-{name}"));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, src).expect("scenario written");
    let out_dir = dir.join("out");
    let out = aerobat(&[
        "fly",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{name}: {}", out.stderr);
    assert!(
        out.stderr.contains(field),
        "{name}: message does not name {field}: {}",
        out.stderr
    );
    assert!(
        out.stderr.contains(words),
        "{name}: message lacks \"{words}\": {}",
        out.stderr
    );
    assert!(
        !out_dir.exists(),
        "{name}: output written for a bad scenario"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn typo_in_a_key() {
    rejects(
        "typo",
        &format!("{HOVER}[vehicle]\nmas = 0.8\n"),
        "vehicle.mas",
        "unknown key",
    );
}

#[test]
fn string_where_a_number_belongs() {
    rejects(
        "string",
        &format!("{HOVER}[vehicle]\nmass = \"heavy\"\n"),
        "vehicle.mass",
        "expected a number",
    );
}

#[test]
fn negative_mass() {
    rejects(
        "negative-mass",
        &format!("{HOVER}[vehicle]\nmass = -0.8\n"),
        "vehicle.mass",
        "positive",
    );
}

#[test]
fn zero_time_step() {
    rejects(
        "dt-zero",
        &format!("{HOVER}[simulation]\ndt = 0\n"),
        "simulation.dt",
        "positive",
    );
}

#[test]
fn nan_value() {
    rejects(
        "nan",
        &format!("{HOVER}[initial_error]\ndelta = nan\n"),
        "initial_error.delta",
        "finite",
    );
}

#[test]
fn velocity_heading_at_rest_is_rejected_before_running() {
    rejects(
        "heading",
        "[trajectory]\nkind = \"hover\"\n[heading]\nkind = \"velocity\"\n",
        "heading.kind",
        "velocity heading is undefined",
    );
}

#[test]
fn bad_command_line_values() {
    let dir = tmp_dir("bad-cli");
    let out = aerobat(&["fly", "hover", "--dt=-1", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stderr.contains("--dt"), "{}", out.stderr);
    assert!(!dir.exists());
    let out = aerobat(&["fly", "no-such-scenario"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        out.stderr.contains("not a built-in scenario"),
        "{}",
        out.stderr
    );
}

/// The Euler-angle cascade cannot fly the loop (gimbal lock at pitch ±90°): the flight fails
/// with a message naming the instant and the cause, and the trace up to it is written.
#[test]
fn euler_fails_on_the_loop_naming_instant_and_cause() {
    let dir = tmp_dir("euler-loop");
    let out = aerobat(&[
        "fly",
        "loop",
        "--controller",
        "euler",
        "--no-plots",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", out.stderr);
    assert!(out.stderr.contains("failed at t ="), "{}", out.stderr);
    let s = read_summary(&dir);
    assert_eq!(s["status"], "failed");
    let t_fail = s["failure"]["stage_t"].as_f64().expect("failure instant");
    let cause = s["failure"]["cause"].as_str().unwrap_or("");
    assert!(out.stderr.contains(cause), "{}", out.stderr);
    let trace = Trace::read(&dir.join("trace.csv"));
    let last_t = trace.get(trace.rows.len() - 1, "t");
    assert!(
        last_t > 0.0 && last_t <= t_fail,
        "trace ends at {last_t}, failure at {t_fail}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The baselines read `translation_poles` and `attitude_poles`: the defaults are the control
/// crate's gains (the same flight as before the keys existed), other poles change the flight,
/// and `summary.json` records what was used.
#[test]
fn baseline_poles_come_from_the_scenario_file() {
    let dir = tmp_dir("baseline-poles");
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let hover = aerobat::scenario::builtin("hover")
        .expect("hover is built in")
        .toml;
    let fly = |name: &str, controller: &str, extra: &str| {
        let file = dir.join(format!("{name}.toml"));
        let src = hover.replace("[controller]\n", &format!("[controller]\n{extra}"));
        std::fs::write(&file, src).expect("scenario written");
        let out_dir = dir.join(name);
        let out = aerobat(&[
            "fly",
            file.to_str().unwrap(),
            "-c",
            controller,
            "--no-plots",
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
        read_summary(&out_dir)
    };
    for controller in ["lee", "euler"] {
        let default = fly(&format!("{controller}-default"), controller, "");
        let explicit = fly(
            &format!("{controller}-explicit"),
            controller,
            "translation_poles = [-1.5, -1.5]\nattitude_poles = [-15, -15]\n",
        );
        let fast = fly(
            &format!("{controller}-fast"),
            controller,
            "translation_poles = [{ re = -3, im = 1 }]\nattitude_poles = [-30, -40]\n",
        );
        assert_eq!(default["poles"], explicit["poles"], "{controller}");
        for metric in [
            "max_position_error",
            "rms_position_error",
            "final_position_error",
        ] {
            assert_eq!(default[metric], explicit[metric], "{controller}: {metric}");
        }
        assert_eq!(
            default["poles"]["attitude"],
            serde_json::json!([-15.0, -15.0])
        );
        assert_eq!(fast["poles"]["attitude"], serde_json::json!([-30.0, -40.0]));
        assert_eq!(
            fast["poles"]["translation"][0],
            serde_json::json!({ "re": -3.0, "im": 1.0 })
        );
        let settling = |s: &serde_json::Value| s["settling_time"].as_f64();
        let (slow, quick) = (settling(&default), settling(&fast));
        assert!(
            quick.zip(slow).is_some_and(|(q, s)| q < s),
            "{controller}: settling {quick:?} (fast poles) vs {slow:?} (default)"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The quasi-static law from d(0) = (0.3, 0, 0.2) m on the loop drives D_zz through 0 (its
/// singular set) at t ≈ 2.66 s: the run stops, the trace up to then is written, the summary says
/// failed with the instant and the cause, and the exit status is 3.
#[test]
fn a_failed_flight_keeps_its_trace() {
    let dir = tmp_dir("failed-flight");
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let file = dir.join("loop-qs.toml");
    let src = aerobat::scenario::builtin("loop")
        .expect("loop is built in")
        .toml
        .replace("position = [1.0, 0.5, 0.0]", "position = [0.3, 0.0, 0.2]")
        .replace("delta = 3.110176727053895", "delta = 0.0");
    std::fs::write(&file, src).expect("scenario written");
    let out_dir = dir.join("out");
    let out = aerobat(&[
        "fly",
        file.to_str().unwrap(),
        "-c",
        "quasi-static",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", out.stderr);
    assert!(out.stderr.contains("failed at t ="), "{}", out.stderr);
    let s = read_summary(&out_dir);
    assert_eq!(s["status"], "failed");
    let t_fail = s["failure"]["stage_t"].as_f64().expect("failure instant");
    assert!((1.0..10.0).contains(&t_fail), "failed at {t_fail}");
    assert!(!s["failure"]["cause"].as_str().unwrap_or("").is_empty());
    let trace = Trace::read(&out_dir.join("trace.csv"));
    trace.assert_design_header();
    let last_t = trace.get(trace.rows.len() - 1, "t");
    assert!(
        last_t <= t_fail && last_t > t_fail - 0.01,
        "trace ends at {last_t}, failure at {t_fail}"
    );
    assert!(out_dir.join("error.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn list_shows_every_builtin_with_one_line() {
    let out = aerobat(&["list"]);
    assert!(out.status.success());
    for b in &aerobat::scenario::BUILTIN {
        let line = out
            .stdout
            .lines()
            .find(|l| l.trim_start().starts_with(b.name))
            .unwrap_or_else(|| panic!("{} not listed", b.name));
        assert!(
            line.len() > b.name.len() + 10,
            "no description for {}",
            b.name
        );
    }
}

#[test]
fn show_prints_a_file_that_loads() {
    let out = aerobat(&["show", "waypoints"]);
    assert!(out.status.success());
    let s = aerobat::scenario::Scenario::from_toml_str(&out.stdout).expect("shown file loads");
    assert_eq!(s.name, "waypoints");
}

/// A scenario with integral poles and an estimator compares, by default, the laws whose
/// options fit, and names the others with the key that rules them out; asked for by name, a
/// law that does not fit is an error.
#[test]
fn compare_by_default_flies_the_laws_the_options_fit() {
    let dir = tmp_dir("compare-integral");
    let out = aerobat(&[
        "compare",
        "paper-integral",
        "--duration",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", out.stderr);
    let csv = std::fs::read_to_string(dir.join("compare.csv")).expect("compare.csv");
    let kinds: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap_or(""))
        .collect();
    assert_eq!(kinds, ["dynamic", "quasi-static"], "{csv}");
    assert!(
        out.stderr
            .contains("compare: skipping lee: controller.estimator:"),
        "{}",
        out.stderr
    );
    assert!(
        out.stderr
            .contains("compare: skipping euler: controller.translation_poles:"),
        "{}",
        out.stderr
    );
    std::fs::remove_dir_all(&dir).ok();

    let named = aerobat(&[
        "compare",
        "paper-integral",
        "--controllers",
        "dynamic,euler",
        "--duration",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!named.status.success());
    assert!(
        named.stderr.contains("translation_poles"),
        "{}",
        named.stderr
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn compare_writes_the_table_and_overlay() {
    let dir = tmp_dir("compare");
    let out = aerobat(&[
        "compare",
        "heading-flip",
        "--controllers",
        "dynamic,quasi-static,lee",
        "--duration",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", out.stderr);
    let csv = std::fs::read_to_string(dir.join("compare.csv")).expect("compare.csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(lines[1].starts_with("dynamic,completed"), "{csv}");
    assert!(lines[2].starts_with("quasi-static,completed"), "{csv}");
    assert!(lines[3].starts_with("lee,"), "{csv}");
    let md = std::fs::read_to_string(dir.join("compare.md")).expect("compare.md");
    assert!(md.contains("| dynamic | completed |"), "{md}");
    assert!(dir.join("compare.svg").exists());
    assert!(dir.join("dynamic").join("trace.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn campaign_is_reproducible_and_thread_count_independent() {
    let run = |threads: &str, name: &str| {
        let dir = tmp_dir(name);
        let out = aerobat(&[
            "campaign",
            "hover",
            "--runs",
            "6",
            "--seed",
            "3",
            "--threads",
            threads,
            "--duration",
            "2",
            "--dt",
            "0.004",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", out.stderr);
        assert!(out.stdout.contains("success"), "{}", out.stdout);
        let runs = std::fs::read_to_string(dir.join("runs.csv")).expect("runs.csv");
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("campaign.json")).expect("campaign.json"),
        )
        .expect("JSON");
        std::fs::remove_dir_all(&dir).ok();
        (runs, summary)
    };
    let (one, s1) = run("1", "campaign-1");
    let (two, s2) = run("2", "campaign-2");
    assert_eq!(one, two, "runs.csv depends on the thread count");
    assert_eq!(one.lines().count(), 7);
    assert_eq!(s1["runs"], 6);
    assert_eq!(s1["completed"], s2["completed"]);
    assert!(s1["max_position_error"]["p50"].is_number(), "{s1}");
}

/// The library flies any run of a campaign alone and merges shards into the CLI's numbers: the
/// runs of two shards (even and odd indices) are `runs.csv` line for line, and their merged
/// statistics are `campaign.json` but for the wall time.
#[test]
fn campaign_runs_fly_alone_and_shards_merge_to_the_cli_summary() {
    use aerobat::scenario::campaign::{self, CampaignStats, RUNS_COLUMNS};
    use aerobat::scenario::{Overrides, Prepared, Scenario};
    let dir = tmp_dir("campaign-shards");
    let out = aerobat(&[
        "campaign",
        "hover",
        "--runs",
        "5",
        "--seed",
        "11",
        "--duration",
        "2",
        "--dt",
        "0.004",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", out.stderr);
    let runs_csv = std::fs::read_to_string(dir.join("runs.csv")).expect("runs.csv");
    let mut cli: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("campaign.json")).expect("campaign.json"),
    )
    .expect("JSON");
    std::fs::remove_dir_all(&dir).ok();

    let overrides = Overrides {
        duration: Some(2.0),
        dt: Some(0.004),
        ..Overrides::default()
    };
    let prepared =
        Prepared::new(Scenario::resolve("hover").expect("built-in"), overrides).expect("plans");
    let shards: Vec<Vec<campaign::CampaignRun>> = (0..2)
        .map(|shard| {
            (0..5)
                .filter(|k| k % 2 == shard)
                .map(|k| campaign::run(&prepared, 11, k))
                .collect()
        })
        .collect();
    let mut in_order: Vec<&campaign::CampaignRun> = shards.iter().flatten().collect();
    in_order.sort_by_key(|r| r.index);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(RUNS_COLUMNS).expect("header");
    for run in &in_order {
        w.write_record(run.record()).expect("row");
    }
    let library_csv = String::from_utf8(w.into_inner().expect("flushed")).expect("UTF-8");
    assert_eq!(library_csv, runs_csv);

    let stats: Vec<CampaignStats> = shards
        .iter()
        .map(|runs| {
            let mut s = CampaignStats::default();
            runs.iter().for_each(|r| s.add(r));
            s
        })
        .collect();
    let mut merged = stats[1].clone();
    merged.merge(&stats[0]);
    let mut library = serde_json::to_value(merged.summary(&prepared, 11, 5, 0.0)).expect("JSON");
    for v in [&mut cli, &mut library] {
        v.as_object_mut().expect("an object").remove("wall_time_s");
    }
    assert_eq!(library, cli);
    assert!(cli["max_position_error"]["p50"].is_number(), "{cli}");
}

#[test]
fn vectors_longer_than_three_are_refused_with_their_length() {
    for (name, extra, field) in [
        (
            "position-4",
            "[initial_error]\nposition = [1, 2, 3, 4]\n",
            "initial_error.position",
        ),
        (
            "gravity-4",
            "[simulation]\ngravity = [0, 0, -9.81, 0]\n",
            "simulation.gravity",
        ),
    ] {
        rejects(
            name,
            &format!("{HOVER}{extra}"),
            field,
            "found 4 element(s)",
        );
    }
    rejects(
        "waypoint-6",
        "[heading]\nkind = \"fixed\"\n[trajectory]\nkind = \"waypoints\"\npoints = [[0, 0, 1], [1, 2, 3, 4, 5, 6]]\n",
        "trajectory.points[1]",
        "found 6 element(s)",
    );
}

#[test]
fn physically_meaningless_values_are_refused_at_load() {
    for (name, extra, field, words) in [
        (
            "fmax-negative",
            "[vehicle]\nrotor_force_max = -1\n",
            "vehicle.rotor_force_max",
            "positive",
        ),
        (
            "too-weak",
            "[vehicle]\nrotor_force_min = 0\nrotor_force_max = 1\n",
            "vehicle.rotor_force_max",
            "cannot hover",
        ),
        (
            "mass-subnormal",
            "[vehicle]\nmass = 5e-324\n",
            "vehicle.mass",
            "between",
        ),
        (
            "mass-huge",
            "[vehicle]\nmass = 1e308\n",
            "vehicle.mass",
            "between",
        ),
        (
            "pole-subnormal",
            "[controller]\nposition_poles = [-5e-324, -1, -1, -1]\n",
            "controller.position_poles[0]",
            "1e-6",
        ),
    ] {
        rejects(name, &format!("{HOVER}{extra}"), field, words);
    }
}

/// A reference through free fall is refused by planning, naming the instant (it used to fly and
/// fail later as "thrust axis antipodal"); so is one whose nominal rotor forces leave the limits.
#[test]
fn infeasible_references_are_refused_by_planning() {
    let fixed_y = "[heading]\nkind = \"fixed\"\ndirection = [0, 1, 0]\n";
    rejects(
        "line-free-fall",
        &format!(
            "{fixed_y}[trajectory]\nkind = \"line\"\nstart = [0, 0, 10]\nend = [0, 0, 0]\nmove_duration = 0.5\n"
        ),
        "trajectory",
        "free fall at t = ",
    );
    rejects(
        "loop-one-g",
        &format!("{fixed_y}[trajectory]\nkind = \"loop\"\ncentripetal_acceleration = 9.81\n"),
        "trajectory",
        "free fall at t = ",
    );
    rejects(
        "loop-weak-rotors",
        &format!(
            "{fixed_y}[trajectory]\nkind = \"loop\"\n[vehicle]\nrotor_force_min = 0\nrotor_force_max = 3\n"
        ),
        "vehicle.rotor_force_max",
        "the rotors cannot fly it",
    );
    // The same loop with rotors strong enough loads and plans.
    let dir = tmp_dir("loop-strong-rotors");
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let file = dir.join("loop.toml");
    std::fs::write(
        &file,
        format!("duration = 0.5\n{fixed_y}[trajectory]\nkind = \"loop\"\n[vehicle]\nrotor_force_min = 0\nrotor_force_max = 10\n"),
    )
    .expect("scenario written");
    let out = aerobat(&[
        "fly",
        file.to_str().unwrap(),
        "--no-plots",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    std::fs::remove_dir_all(&dir).ok();
}

/// Wind acts through the body drag alone: a wind (or a campaign wind spread) on a drag-free
/// vehicle is refused, naming the wind key, as the library's `Quadrotor::try_with_wind` does.
#[test]
fn wind_without_drag_is_refused() {
    let wind = "[simulation.wind]\nkind = \"constant\"\nvelocity = [5, 0, 0]\n";
    rejects(
        "wind-no-drag",
        &format!("{HOVER}{wind}"),
        "simulation.wind",
        "body drag",
    );
    rejects(
        "campaign-wind-no-drag",
        &format!("{HOVER}[campaign]\nwind = 2\n"),
        "campaign.wind",
        "body drag",
    );
    let dir = tmp_dir("wind-with-drag");
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let file = dir.join("windy.toml");
    std::fs::write(&file, format!("{HOVER}[vehicle]\ndrag = 0.1\n{wind}")).expect("written");
    let out = aerobat(&[
        "fly",
        file.to_str().unwrap(),
        "--no-plots",
        "--duration",
        "0.2",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue 22's messages and statuses: all-failed compare/campaign exit 3, a vertical fixed heading
/// blamed on heading.direction, gravity −1e308 on simulation.gravity in a short number, a file
/// named `..toml` not writing a hidden folder, `--no-plots` removing stale pictures, and `list`
/// describing each scenario from its values.
#[test]
fn messages_and_statuses_say_what_is_true() {
    let dir = tmp_dir("all-failed");
    let out = aerobat(&[
        "compare",
        "loop",
        "--controllers",
        "euler",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", out.stderr);
    assert!(out.stderr.contains("every flight failed"), "{}", out.stderr);
    assert!(dir.join("compare.csv").exists());
    let out = aerobat(&[
        "campaign",
        "loop",
        "-c",
        "euler",
        "--runs",
        "2",
        "--dt",
        "0.004",
        "--out",
        dir.join("campaign").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", out.stderr);
    assert!(out.stderr.contains("every run failed"), "{}", out.stderr);
    std::fs::remove_dir_all(&dir).ok();

    rejects(
        "vertical-heading",
        "[trajectory]\nkind = \"hover\"\n[heading]\nkind = \"fixed\"\ndirection = [0, 0, 1]\n",
        "heading.direction",
        "parallel to the thrust axis",
    );
    rejects(
        "huge-gravity",
        &format!("{HOVER}[simulation]\ngravity = [0, 0, -1e308]\n"),
        "simulation.gravity",
        "got 1e308 m/s²",
    );
    rejects(
        "huge-mass-short",
        &format!("{HOVER}[vehicle]\nmass = -1e308\n"),
        "vehicle.mass",
        "got -1e308",
    );

    // `..toml` is named "scenario", not ".", so its folder is not hidden.
    let dots = tmp_dir("dots");
    std::fs::create_dir_all(&dots).expect("scratch dir");
    let file = dots.join("..toml");
    std::fs::write(&file, HOVER).expect("written");
    let out = aerobat(&[
        "fly",
        file.to_str().unwrap(),
        "--no-plots",
        "--duration",
        "0.1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    let out_root = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("out");
    assert!(
        !out_root.join(".-dynamic").exists(),
        "a hidden folder was written"
    );
    assert!(
        out_root
            .join("scenario-dynamic")
            .join("summary.json")
            .exists()
    );
    std::fs::remove_dir_all(&dots).ok();

    // Pictures of an earlier run are removed by a --no-plots run into the same folder.
    let stale = tmp_dir("stale-pictures");
    let fly = |extra: &[&str]| {
        let mut args = vec![
            "fly",
            "hover",
            "--duration",
            "0.2",
            "--out",
            stale.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = aerobat(&args);
        assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    };
    fly(&["--replay"]);
    assert!(stale.join("pose.svg").exists() && stale.join("error.svg").exists());
    fly(&["--no-plots"]);
    let left: Vec<_> = std::fs::read_dir(&stale)
        .expect("folder")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg") || n.ends_with(".html"))
        .collect();
    assert!(left.is_empty(), "stale pictures left: {left:?}");
    std::fs::remove_dir_all(&stale).ok();

    let list = aerobat(&["list"]).stdout;
    let hover = list
        .lines()
        .find(|l| l.trim_start().starts_with("hover"))
        .expect("hover listed");
    assert!(hover.contains("1.225 m offset"), "{hover}");
    assert!(!hover.contains("from a 1 m offset"), "{hover}");
}
