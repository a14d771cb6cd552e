//! Unit tests of the scenario loader: every built-in parses, defaults apply, and bad files are
//! rejected with the key path named (the CLI-level checks live in `crates/aerobat/tests/`).

use super::error::{humanize, line_column, locate};
use super::*;
use nalgebra::Vector3;

/// The error for `src`, which must not load.
fn error_of(src: &str) -> ScenarioError {
    match Scenario::from_toml_str(src) {
        Ok(s) => panic!("expected an error, loaded {s:?}"),
        Err(e) => e,
    }
}

const HOVER: &str = "[trajectory]\nkind = \"hover\"\n";
const HOVER_FIXED: &str = "[trajectory]\nkind = \"hover\"\n[heading]\nkind = \"fixed\"\n";

#[test]
fn every_builtin_loads_with_its_own_name() {
    assert_eq!(BUILTIN.len(), 8);
    for b in &BUILTIN {
        let s = b.scenario().unwrap_or_else(|e| panic!("{}: {e}", b.name));
        assert_eq!(s.name, b.name);
        assert!(!s.description.is_empty(), "{} has no description", b.name);
    }
}

#[test]
fn paper_scenario_matches_the_paper() {
    let s = builtin("paper")
        .expect("paper is built in")
        .scenario()
        .expect("valid");
    assert_eq!(s.initial_error.position, Vector3::new(1.0, 0.5, 0.0));
    assert!((s.initial_error.delta - 0.99 * std::f64::consts::PI).abs() < 1e-15);
    assert_eq!(s.controller.kind, ControllerKind::Dynamic);
    assert_eq!(s.controller.position_poles, vec![Pole::Real(-1.5); 4]);
    assert_eq!(s.heading, aerobat_flat::config::HeadingConfig::default());
    assert_eq!(s.heading.kind(), "velocity");
    assert_eq!(s.duration, Some(15.0));
}

#[test]
fn defaults_are_the_reference_vehicle_and_default_poles() {
    let s = Scenario::from_toml_str(HOVER).expect("minimal file");
    assert_eq!(s.vehicle, aerobat_plant::VehicleSpec::reference());
    assert_eq!(s.controller.delta_poles, vec![Pole::Real(-1.5); 2]);
    // The baselines' defaults are the control crate's: −1.5 (translation), −15 (attitude).
    assert_eq!(s.controller.translation_poles, vec![Pole::Real(-1.5); 2]);
    assert_eq!(
        s.controller.attitude_poles,
        vec![Pole::Real(aerobat_control::DEFAULT_ATTITUDE_POLE); 2]
    );
    assert_eq!(s.simulation.control_period, None);
    assert_eq!(s.name, "scenario");
    assert_eq!(
        s.trajectory,
        aerobat_flat::config::TrajectoryConfig::Hover(aerobat_flat::config::HoverConfig {
            position: Vector3::new(0.0, 0.0, 1.0),
            slowdown: None,
        })
    );
}

#[test]
fn conjugate_pairs_and_matrix_inertia_parse() {
    let s = Scenario::from_toml_str(&format!(
        "{HOVER}[controller]\nposition_poles = [{{ re = -1, im = 0.5 }}, -2, -3]\n\
         [vehicle]\ninertia = [[0.005, 0, 0], [0, 0.005, 0], [0, 0, 0.009]]\n"
    ))
    .expect("valid");
    assert_eq!(
        s.controller.position_poles,
        vec![
            Pole::ConjugatePair { re: -1.0, im: 0.5 },
            Pole::Real(-2.0),
            Pole::Real(-3.0)
        ]
    );
    assert_eq!(s.vehicle.inertia[(2, 2)], 0.009);
}

/// Each bad file is rejected with the given key path and a message containing `words`.
#[test]
fn bad_files_name_the_key() {
    let cases: &[(&str, &str, &str)] = &[
        ("[vehicle]\nmas = 1\n", "vehicle.mas", "unknown key"),
        (
            "[vehicle]\nmass = \"heavy\"\n",
            "vehicle.mass",
            "expected a number, found string",
        ),
        (
            "[vehicle]\nmass = -0.8\n",
            "vehicle.mass",
            "must be positive",
        ),
        ("[vehicle]\nmass = nan\n", "vehicle.mass", "finite"),
        (
            "[simulation]\ndt = 0\n",
            "simulation.dt",
            "must be positive",
        ),
        (
            "[simulation]\ndt = 0.001\ncontrol_period = 0.0015\n",
            "simulation.control_period",
            "multiple",
        ),
        (
            "[vehicle]\ninertia = [0.01, 0.01, 0.03]\n",
            "vehicle.inertia",
            "triangle",
        ),
        (
            "[vehicle]\ninertia = [0.01, 0.01]\n",
            "vehicle.inertia",
            "3x3",
        ),
        ("[vehicel]\nmass = 1\n", "vehicel", "unknown key"),
        (
            "[controller]\nposition_poles = [-1, -1, -1]\n",
            "controller.position_poles",
            "takes 4 poles, or 5",
        ),
        (
            "[controller]\ndelta_poles = [-1, 1]\n",
            "controller.delta_poles[1]",
            "negative real part",
        ),
        (
            "[controller]\nattitude_poles = [-15]\n",
            "controller.attitude_poles",
            "needs 2 poles",
        ),
        (
            "[controller]\ntranslation_poles = [-1, 0.5]\n",
            "controller.translation_poles[1]",
            "negative real part",
        ),
        (
            "[controller]\nkind = \"pid\"\n",
            "controller.kind",
            "unknown controller",
        ),
        (
            "[initial_error]\nposition = [1, 2]\n",
            "initial_error.position",
            "3 numbers",
        ),
        (
            "[initial_error]\nposition = [1, inf, 0]\n",
            "initial_error.position[1]",
            "finite",
        ),
        (
            "[heading]\nkind = \"velocity\"\ndirection = [1, 0, 0]\n",
            "heading.direction",
            "not used",
        ),
        ("duration = -1\n", "duration", "positive"),
        (
            "[vehicle]\nrotor_force_min = 5\nrotor_force_max = 1\n",
            "vehicle.rotor_force_max",
            "greater",
        ),
    ];
    let mut through_json = 0;
    for (extra, path, words) in cases {
        let src = if extra.starts_with("[trajectory]") {
            extra.to_string()
        } else {
            format!("{extra}{HOVER}")
        };
        let err = error_of(&src);
        assert_eq!(err.path(), Some(*path), "{src:?} gave {err}");
        assert!(err.to_string().contains(words), "{src:?} gave {err}");
        // The same data in another serde format names the same key (JSON has no NaN or ∞).
        if let Some(json) = as_json(&src) {
            let err = Scenario::from_deserializer(&mut serde_json::Deserializer::from_str(&json))
                .expect_err(&json);
            assert_eq!(err.path(), Some(*path), "{json} gave {err}");
            through_json += 1;
        }
    }
    assert!(
        through_json >= cases.len() - 2,
        "{through_json} cases went through JSON"
    );
}

/// `src` as JSON text, when every value has a JSON form.
fn as_json(src: &str) -> Option<String> {
    let value: toml::Value = toml::from_str(src).expect("the case is valid TOML");
    let json = serde_json::to_string(&value).ok()?;
    (!json.contains("null")).then_some(json)
}

#[test]
fn serde_formats_load_like_toml() {
    for b in &BUILTIN {
        let from_toml = b.scenario().expect("built-in loads");
        let json = as_json(b.toml).expect("built-ins have JSON forms");
        let from_json = Scenario::from_deserializer(&mut serde_json::Deserializer::from_str(&json))
            .expect("the JSON form loads");
        assert_eq!(from_json, from_toml, "{}", b.name);
    }
    let err = Scenario::from_deserializer(&mut serde_json::Deserializer::from_str("1"))
        .expect_err("not a table");
    assert_eq!(err.path(), Some("<root>"), "{err}");
}

#[test]
fn trajectory_errors_name_the_key() {
    let cases: &[(&str, &str, &str)] = &[
        ("", "trajectory", "missing table"),
        ("[trajectory]\nradius = 1\n", "trajectory.kind", "missing"),
        (
            "[trajectory]\nkind = \"hover\"\nradius = 1\n",
            "trajectory.radius",
            "not used by kind",
        ),
        (
            "[trajectory]\nkind = \"spiral\"\n",
            "trajectory.kind",
            "unknown trajectory kind",
        ),
        (
            "[trajectory]\nkind = \"loop\"\nradius = 0\n",
            "trajectory.radius",
            "positive",
        ),
        (
            "[trajectory]\nkind = \"waypoints\"\npoints = [[0, 0, 1]]\n",
            "trajectory.points",
            "at least 2",
        ),
        (
            "[trajectory]\nkind = \"waypoints\"\npoints = [[0, 0, 1], [0, \"a\", 1]]\n",
            "trajectory.points[1][1]",
            "expected a number",
        ),
        (
            "[trajectory]\nkind = \"barrel-roll\"\ndirection = [0, 0, 1]\n",
            "trajectory.direction",
            "vertical",
        ),
    ];
    for (src, path, words) in cases {
        let err = error_of(src);
        assert_eq!(err.path(), Some(*path), "{src:?} gave {err}");
        assert!(err.to_string().contains(words), "{src:?} gave {err}");
    }
}

#[test]
fn syntax_errors_give_line_and_column() {
    let err = error_of("[trajectory]\nkind = \n");
    assert!(
        matches!(err, ScenarioError::Syntax { line: 2, .. }),
        "{err}"
    );
}

#[test]
fn resolve_rejects_unknown_names_listing_the_builtins() {
    let err = Scenario::resolve("no-such-scenario").unwrap_err();
    assert!(
        err.to_string().contains("paper, paper-integral, loop"),
        "{err}"
    );
}

#[test]
fn line_and_column_are_one_based() {
    assert_eq!(line_column("a = 1\nbb = x", 11), (2, 6));
    assert_eq!(line_column("", 0), (1, 1));
}

#[test]
fn locate_finds_nested_keys_and_array_elements() {
    let src =
        "name = \"x\"\n[vehicle]\nmass = 1\n[trajectory]\npoints = [[0, 0, 1], [1, \"a\", 0]]\n";
    let at = |needle: &str| src.find(needle).expect("needle in source");
    assert_eq!(locate(src, at("mass")).as_deref(), Some("vehicle.mass"));
    assert_eq!(locate(src, at("1\n[traj")).as_deref(), Some("vehicle.mass"));
    assert_eq!(
        locate(src, at("\"a\"")).as_deref(),
        Some("trajectory.points[1][1]")
    );
    assert_eq!(locate(src, at("\"x\"")).as_deref(), Some("name"));
}

#[test]
fn humanize_rewrites_serde_messages() {
    assert_eq!(
        humanize("invalid type: string \"heavy\", expected f64"),
        "expected a number, found string \"heavy\""
    );
    assert_eq!(
        humanize("unknown field `mas`, expected one of `mass`, `inertia`"),
        "unknown key; allowed keys here: mass, inertia"
    );
    assert_eq!(
        humanize("invalid length 2, expected an array of length 3"),
        "expected an array of 3 numbers [x, y, z], found 2 element(s)"
    );
}

/// Every 3-vector key refuses a list of 4 (and of 2) entries, naming the key and the length,
/// instead of cutting it to three.
#[test]
fn every_three_vector_refuses_other_lengths() {
    let keys = [
        ("[trajectory]\nkind = \"hover\"\n", "position", "trajectory"),
        (
            "[trajectory]\nkind = \"line\"\nend = [0, 0, 1]\n",
            "start",
            "trajectory",
        ),
        (
            "[trajectory]\nkind = \"line\"\nstart = [0, 0, 1]\n",
            "end",
            "trajectory",
        ),
        ("[trajectory]\nkind = \"circle\"\n", "center", "trajectory"),
        ("[trajectory]\nkind = \"circle\"\n", "normal", "trajectory"),
        (
            "[trajectory]\nkind = \"barrel-roll\"\n",
            "axis_point",
            "trajectory",
        ),
        (
            "[trajectory]\nkind = \"barrel-roll\"\n",
            "direction",
            "trajectory",
        ),
        ("[trajectory]\nkind = \"cycloid\"\n", "origin", "trajectory"),
        (HOVER_FIXED, "direction", "heading"),
        (HOVER_FIXED, "position", "initial_error"),
        (HOVER_FIXED, "velocity", "initial_error"),
        (HOVER_FIXED, "tilt_axis", "initial_error"),
        (HOVER_FIXED, "omega", "initial_error"),
        (HOVER_FIXED, "gravity", "simulation"),
        (HOVER_FIXED, "velocity", "simulation.wind"),
        (HOVER_FIXED, "amplitude", "simulation.wind"),
    ];
    for (base, key, table) in keys {
        for (list, len) in [("[1, 0, 0, 4]", 4), ("[1, 0]", 2)] {
            let src = if table == "trajectory" {
                format!("{base}{key} = {list}\n[heading]\nkind = \"fixed\"\n")
            } else if table == "heading" {
                format!("{base}{key} = {list}\n")
            } else {
                format!("{base}[{table}]\n{key} = {list}\n")
            };
            let err = error_of(&src);
            let path = format!("{table}.{key}");
            assert_eq!(err.path(), Some(path.as_str()), "{src:?} gave {err}");
            assert!(
                err.to_string()
                    .contains(&format!("3 numbers [x, y, z], found {len} element(s)")),
                "{src:?} gave {err}"
            );
        }
    }
    let err =
        error_of("[trajectory]\nkind = \"waypoints\"\npoints = [[0, 0, 1], [1, 0, 1, 0, 0, 0]]\n");
    assert_eq!(err.path(), Some("trajectory.points[1]"), "{err}");
    assert!(err.to_string().contains("found 6 element(s)"), "{err}");
}

/// Physically meaningless vehicles and poles are refused at load time, naming the key and why.
#[test]
fn meaningless_vehicles_and_poles_are_refused() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "[vehicle]\nrotor_force_max = -1\n",
            "vehicle.rotor_force_max",
            "must be positive",
        ),
        (
            "[vehicle]\nrotor_force_max = 0\nrotor_force_min = -1\n",
            "vehicle.rotor_force_max",
            "must be positive",
        ),
        (
            "[vehicle]\nrotor_force_max = 1\n",
            "vehicle.rotor_force_max",
            "cannot hover",
        ),
        (
            "[vehicle]\nrotor_force_max = 1.962\nrotor_force_min = 0\n",
            "vehicle.rotor_force_max",
            "cannot hover",
        ),
        (
            "[vehicle]\nrotor_force_min = 2.5\nrotor_force_max = 5\n",
            "vehicle.rotor_force_min",
            "cannot hover",
        ),
        (
            "[vehicle]\nmass = 5e-324\n",
            "vehicle.mass",
            "between 1e-6 and 1e6 kg, got 5e-324",
        ),
        ("[vehicle]\nmass = 1e308\n", "vehicle.mass", "got 1e308 kg"),
        ("[model]\nmass = 1e308\n", "model.mass", "between"),
        (
            "[vehicle]\ninertia = [1e308, 1e308, 1e308]\n",
            "vehicle.inertia",
            "must not exceed 1e6 kg·m², got 1e308",
        ),
        (
            "[model]\ninertia = [5e-324, 0.005, 0.009]\n",
            "model.inertia",
            "at least 1e-12 kg·m², got 5e-324",
        ),
        (
            "[controller]\nposition_poles = [-5e-324, -1, -1, -1]\n",
            "controller.position_poles[0]",
            "at least at 1e-6 rad/s",
        ),
        (
            "[controller]\ndelta_poles = [{ re = -5e-324, im = 1 }]\n",
            "controller.delta_poles[0]",
            "real part -5e-324",
        ),
    ];
    for (extra, path, words) in cases {
        let err = error_of(&format!("{HOVER_FIXED}{extra}"));
        assert_eq!(err.path(), Some(*path), "{extra:?} gave {err}");
        assert!(err.to_string().contains(words), "{extra:?} gave {err}");
        assert!(err.to_string().len() < 300, "{err}");
    }
    // Rotors that can just hold more than the weight load (m·g/4 = 1.962 N).
    Scenario::from_toml_str(&format!(
        "{HOVER_FIXED}[vehicle]\nrotor_force_min = 0\nrotor_force_max = 1.97\n"
    ))
    .expect("rotors above the hover force load");
}
