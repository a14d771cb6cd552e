//! The 3-D pictures of a flight: `aerobat fly` writes `pose.svg` for every built-in scenario (it
//! parses as SVG and draws `output.pose_frames` frames), `--replay` writes a self-contained
//! `replay.html` whose embedded trace is consistent and small, a failed flight is marked in both,
//! `compare --replay` holds one vehicle per controller, and the `[output]` keys are validated.

mod common;

use aerobat::scenario::{BUILTIN, Scenario};
use common::{aerobat, tmp_dir};

/// The frames, failure marks and paths of a `pose.svg`.
struct Pose {
    frames: Vec<f64>,
    failures: usize,
    paths: usize,
}

fn parse_pose(path: &std::path::Path) -> Pose {
    let text = std::fs::read_to_string(path).expect("pose.svg is readable");
    let doc = roxmltree::Document::parse(&text).expect("pose.svg is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    let class = |n: &roxmltree::Node<'_, '_>, c: &str| n.attribute("class") == Some(c);
    let frames = root
        .descendants()
        .filter(|n| class(n, "frame"))
        .map(|n| {
            // Every frame has a reference frame, a body frame and four thrust lines.
            let parts: Vec<_> = n.children().filter(roxmltree::Node::is_element).collect();
            assert_eq!(parts.len(), 3, "frame parts");
            let thrust = parts.iter().find(|p| class(p, "thrust")).expect("thrust");
            assert_eq!(
                thrust.children().filter(|c| c.has_tag_name("line")).count(),
                4
            );
            n.attribute("data-t")
                .and_then(|t| t.parse().ok())
                .expect("data-t")
        })
        .collect();
    let paths = root
        .descendants()
        .filter(|n| {
            n.has_tag_name("polyline")
                && n.attribute("points")
                    .is_some_and(|p| p.split(' ').count() > 100)
        })
        .count();
    Pose {
        frames,
        failures: root.descendants().filter(|n| class(n, "failure")).count(),
        paths,
    }
}

/// The JSON embedded in a `replay.html`.
fn replay_data(path: &std::path::Path) -> serde_json::Value {
    let html = std::fs::read_to_string(path).expect("replay.html is readable");
    for remote in ["http://", "https://"] {
        assert!(!html.contains(remote), "the page references {remote}");
    }
    let start = html
        .find(r#"<script type="application/json" id="replay-data">"#)
        .expect("data element");
    let body = &html[start..];
    let body = &body[body.find('>').expect("tag end") + 1..];
    let json = &body[..body.find("</script>").expect("data end")];
    serde_json::from_str(json).expect("the embedded data are JSON")
}

fn len(v: &serde_json::Value, key: &str) -> usize {
    v[key].as_array().map_or(0, Vec::len)
}

#[test]
fn fly_writes_pose_svg_for_every_builtin_with_its_frames() {
    assert!(!BUILTIN.is_empty());
    for b in &BUILTIN {
        let dir = tmp_dir(&format!("pose-{}", b.name));
        let out = aerobat(&["fly", b.name, "--out", dir.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}: {}", b.name, out.stderr);
        assert!(
            out.stdout.contains("pose.svg"),
            "{}: {}",
            b.name,
            out.stdout
        );
        let expected = Scenario::resolve(b.name).unwrap().output.pose_frames;
        let pose = parse_pose(&dir.join("pose.svg"));
        assert_eq!(pose.frames.len(), expected, "{}", b.name);
        assert!(pose.frames.windows(2).all(|w| w[0] <= w[1]), "{}", b.name);
        assert_eq!(pose.failures, 0, "{}", b.name);
        assert_eq!(pose.paths, 2, "{}: reference and vehicle paths", b.name);
        assert!(!dir.join("replay.html").exists(), "{}", b.name);
        std::fs::remove_dir_all(&dir).ok();
    }
}

#[test]
fn no_plots_skips_pose_svg() {
    let dir = tmp_dir("pose-no-plots");
    let out = aerobat(&[
        "fly",
        "hover",
        "--duration",
        "0.5",
        "--no-plots",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    assert!(dir.join("trace.csv").exists() && !dir.join("pose.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn replay_embeds_a_decimated_consistent_trace() {
    let dir = tmp_dir("replay-paper");
    let out = aerobat(&["fly", "paper", "--replay", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    let page = dir.join("replay.html");
    let size = std::fs::metadata(&page).expect("replay.html written").len();
    assert!(size < 5_000_000, "replay.html is {size} bytes");
    let data = replay_data(&page);
    assert_eq!(data["scenario"], "paper");
    assert_eq!(data["rotors_body"].as_array().map(Vec::len), Some(4));
    let vehicles = data["vehicles"].as_array().expect("vehicles");
    assert_eq!(vehicles.len(), 1);
    let v = &vehicles[0];
    let n = len(v, "t");
    assert!(
        (1000..=aerobat::replay::MAX_FRAMES + 1).contains(&n),
        "{n} rows"
    );
    for (key, width) in [
        ("p", 3),
        ("q", 4),
        ("p_ref", 3),
        ("q_ref", 4),
        ("f", 4),
        ("d_norm", 1),
        ("alpha", 1),
        ("delta", 1),
        ("thrust", 1),
        ("free_fall_margin", 1),
        ("singularity_margin_value", 1),
    ] {
        assert_eq!(len(v, key), width * n, "{key}");
    }
    let t: Vec<f64> = v["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!((t[0], t[n - 1]), (0.0, 15.0));
    assert!(t.windows(2).all(|w| w[0] < w[1]));
    // The embedded ‖d‖ starts at |(1, 0.5, 0)| and the quaternions are unit.
    assert!((v["d_norm"][0].as_f64().unwrap() - 1.25f64.sqrt()).abs() < 1e-4);
    for k in [0, n / 2, n - 1] {
        let q: f64 = (0..4)
            .map(|i| v["q"][4 * k + i].as_f64().unwrap().powi(2))
            .sum();
        assert!((q - 1.0).abs() < 1e-4, "|q|² = {q}");
    }
    assert!(v["failure"].is_null());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failed_flight_is_marked_in_pose_and_replay() {
    let dir = tmp_dir("pose-euler-loop");
    let out = aerobat(&[
        "fly",
        "loop",
        "--controller",
        "euler",
        "--replay",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", out.stderr);
    let pose = parse_pose(&dir.join("pose.svg"));
    assert_eq!(pose.failures, 1);
    assert_eq!(pose.frames.len(), 8);
    let data = replay_data(&dir.join("replay.html"));
    let failure = &data["vehicles"][0]["failure"];
    let t_fail = failure["t"].as_f64().expect("failure time");
    let t = data["vehicles"][0]["t"].as_array().unwrap();
    let last = t.last().and_then(serde_json::Value::as_f64).unwrap();
    assert!(t_fail > 0.0 && t_fail < 10.0 && (last - t_fail).abs() < 2e-3);
    assert!(!failure["cause"].as_str().unwrap_or("").is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn compare_replay_has_one_coloured_vehicle_per_controller() {
    let dir = tmp_dir("replay-compare");
    let out = aerobat(&[
        "compare",
        "loop",
        "--controllers",
        "dynamic,quasi-static,euler",
        "--duration",
        "3",
        "--replay",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", out.stderr);
    let data = replay_data(&dir.join("replay.html"));
    let vehicles = data["vehicles"].as_array().expect("vehicles");
    let names: Vec<&str> = vehicles
        .iter()
        .map(|v| v["controller"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["dynamic", "quasi-static", "euler"]);
    let mut colors: Vec<&str> = vehicles
        .iter()
        .map(|v| v["path_color"].as_str().unwrap())
        .collect();
    colors.dedup();
    assert_eq!(colors.len(), 3, "one colour each");
    assert!(
        vehicles[2]["failure"].is_object(),
        "euler fails on the loop"
    );
    assert!(vehicles[0]["failure"].is_null());
    // The per-controller folders keep their own pose.svg.
    assert!(dir.join("dynamic").join("pose.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn output_keys_are_validated_by_name() {
    let base = "[trajectory]\nkind = \"hover\"\n[heading]\nkind = \"fixed\"\n";
    for (table, key) in [
        ("pose_frames = 0", "output.pose_frames"),
        ("pose_frames = 101", "output.pose_frames"),
        ("view_elevation_deg = 91.0", "output.view_elevation_deg"),
        ("view_azimuth_deg = nan", "output.view_azimuth_deg"),
        ("pose_frame = 3", "output.pose_frame"),
    ] {
        let err = Scenario::from_toml_str(&format!("{base}[output]\n{table}\n")).expect_err(table);
        assert!(
            err.to_string().contains(key),
            "{table}: {err} does not name {key}"
        );
    }
    let s = Scenario::from_toml_str(&format!("{base}[output]\npose_frames = 3\n")).unwrap();
    assert_eq!(s.output.pose_frames, 3);
    assert_eq!(s.output.view_elevation_deg, 25.0);
}
