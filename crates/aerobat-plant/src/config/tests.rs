//! The vehicle and wind configuration: defaults, every build error with its key, the file form.

use super::*;

#[test]
fn defaults_are_the_reference_vehicle_and_calm_air() {
    let spec = VehicleSpec::default();
    assert_eq!(spec, VehicleSpec::reference());
    assert_eq!(spec.build().expect("valid"), QuadrotorParams::reference());
    assert_eq!(spec.motor_lag(), Ok(None));
    assert_eq!(WindConfig::default().build(0).expect("calm"), Wind::calm());
    assert_eq!(GustWindConfig::default().angular_frequency, 1.0);
    assert_eq!(DrydenWindConfig::default().altitude, 10.0);
}

/// Each bad vehicle fails with the key and words given.
#[test]
fn every_bad_vehicle_names_its_key() {
    let r = VehicleSpec::reference;
    let cases: Vec<(VehicleSpec, &str, &str)> = vec![
        (
            VehicleSpec { mass: -0.8, ..r() },
            "mass",
            "must be positive, got -0.8",
        ),
        (
            VehicleSpec {
                mass: f64::NAN,
                ..r()
            },
            "mass",
            "finite",
        ),
        (
            VehicleSpec {
                mass: 5e-324,
                ..r()
            },
            "mass",
            "between 1e-6 and 1e6 kg, got 5e-324",
        ),
        (
            VehicleSpec {
                inertia: Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.03)),
                ..r()
            },
            "inertia",
            "triangle",
        ),
        (
            VehicleSpec {
                inertia: Matrix3::from_diagonal(&Vector3::new(5e-324, 0.005, 0.009)),
                ..r()
            },
            "inertia",
            "at least 1e-12 kg·m², got 5e-324",
        ),
        (
            VehicleSpec {
                inertia: Matrix3::from_diagonal(&Vector3::new(f64::NAN, 0.005, 0.009)),
                ..r()
            },
            "inertia",
            "entry (0, 0) must be a finite number",
        ),
        (
            VehicleSpec {
                arm_length: 0.0,
                ..r()
            },
            "arm_length",
            "positive",
        ),
        (
            VehicleSpec {
                torque_coefficient: -1.0,
                ..r()
            },
            "torque_coefficient",
            "positive",
        ),
        (
            VehicleSpec {
                rotor_force_max: -1.0,
                ..r()
            },
            "rotor_force_max",
            "must be positive",
        ),
        (
            VehicleSpec {
                rotor_force_min: 5.0,
                rotor_force_max: 1.0,
                ..r()
            },
            "rotor_force_max",
            "greater than rotor_force_min",
        ),
        (
            VehicleSpec {
                rotor_force_min: f64::NAN,
                ..r()
            },
            "rotor_force_min",
            "NaN",
        ),
        (
            VehicleSpec {
                body_drag: [0.1, -0.1, 0.1],
                ..r()
            },
            "drag[1]",
            "not be negative",
        ),
        (
            VehicleSpec {
                motor_time_constant: Some(0.0),
                ..r()
            },
            "motor_time_constant",
            "positive",
        ),
    ];
    for (spec, key, words) in cases {
        let err = spec.build().expect_err(key);
        assert_eq!(err.key, key, "{err}");
        assert!(err.reason.contains(words), "{err}");
    }
    let lagged = VehicleSpec {
        motor_time_constant: Some(0.02),
        ..r()
    };
    assert_eq!(
        lagged
            .motor_lag()
            .expect("valid")
            .map(|l| l.time_constant()),
        Some(0.02)
    );
}

#[test]
fn hover_needs_rotors_between_the_weight_bounds() {
    let r = VehicleSpec::reference;
    let weak = VehicleSpec {
        rotor_force_min: 0.0,
        rotor_force_max: 1.962,
        ..r()
    };
    assert_eq!(weak.check_hover(9.81).unwrap_err().key, "rotor_force_max");
    let strong = VehicleSpec {
        rotor_force_min: 2.5,
        rotor_force_max: 5.0,
        ..r()
    };
    assert_eq!(strong.check_hover(9.81).unwrap_err().key, "rotor_force_min");
    let fine = VehicleSpec {
        rotor_force_min: 0.0,
        rotor_force_max: 1.97,
        ..r()
    };
    assert_eq!(fine.check_hover(9.81), Ok(()));
}

#[test]
fn every_bad_wind_names_its_key() {
    let nan = f64::NAN;
    let cases = [
        (
            WindConfig::Constant(ConstantWindConfig {
                velocity: Vector3::new(0.0, nan, 0.0),
            }),
            "velocity[1]",
        ),
        (
            WindConfig::Gust(GustWindConfig {
                amplitude: Vector3::new(nan, 0.0, 0.0),
                ..Default::default()
            }),
            "amplitude[0]",
        ),
        (
            WindConfig::Gust(GustWindConfig {
                angular_frequency: nan,
                ..Default::default()
            }),
            "angular_frequency",
        ),
        (
            WindConfig::Gust(GustWindConfig {
                phase: f64::INFINITY,
                ..Default::default()
            }),
            "phase",
        ),
        (
            WindConfig::Dryden(DrydenWindConfig {
                altitude: -1.0,
                ..Default::default()
            }),
            "altitude",
        ),
    ];
    for (config, key) in cases {
        assert_eq!(config.build(1).expect_err(key).key, key);
    }
    let gust = WindConfig::Gust(GustWindConfig {
        velocity: Vector3::x(),
        amplitude: Vector3::y(),
        angular_frequency: 2.0,
        phase: 0.5,
    });
    let w = gust.build(0).expect("valid");
    assert_eq!(w.velocity_world(0.0), Vector3::new(1.0, 0.5f64.sin(), 0.0));
}

#[cfg(feature = "serde")]
mod file_form {
    use super::*;

    #[test]
    fn vehicle_reads_every_form() {
        let v: VehicleSpec = serde_json::from_str(
            r#"{"mass": 1, "inertia": [[0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.02]], "layout": "x",
                "drag": 0.1, "saturation_policy": "clamp", "motor_time_constant": 0.02}"#,
        )
        .expect("reads");
        assert_eq!(v.mass, 1.0);
        assert_eq!(v.inertia[(2, 2)], 0.02);
        assert_eq!(v.layout, Layout::X);
        assert_eq!(v.body_drag, [0.1; 3]);
        assert_eq!(v.saturation_policy, SaturationPolicy::Clamp);
        assert_eq!(v.motor_time_constant, Some(0.02));
        assert_eq!(v.rotor_force_max, f64::INFINITY);
        let v: VehicleSpec =
            serde_json::from_str(r#"{"inertia": [0.01, 0.01, 0.02], "drag": [1, 2, 3]}"#)
                .expect("reads");
        assert_eq!(
            v.inertia,
            Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.02))
        );
        assert_eq!(v.body_drag, [1.0, 2.0, 3.0]);
        for (bad, words) in [
            (r#"{"mas": 1}"#, "unknown field"),
            (r#"{"inertia": [0.01, 0.01]}"#, "3x3"),
            (r#"{"inertia": [0.01, [0, 1, 0], 0.02]}"#, "do not mix"),
            (
                r#"{"inertia": [[0.01, 0], [0, 1, 0], [0, 0, 1]]}"#,
                "needs 3 numbers",
            ),
            (r#"{"drag": [1, 2]}"#, "got 2 entries"),
            (r#"{"layout": "h"}"#, "\"plus\" or \"x\""),
            (
                r#"{"saturation_policy": "none"}"#,
                "\"prioritized\" or \"clamp\"",
            ),
        ] {
            let err = serde_json::from_str::<VehicleSpec>(bad).expect_err(bad);
            assert!(err.to_string().contains(words), "{bad}: {err}");
        }
    }

    #[test]
    fn wind_reads_every_kind() {
        let w: WindConfig =
            serde_json::from_str(r#"{"kind": "gust", "amplitude": [1, 0, 0], "phase": 1}"#)
                .expect("reads");
        assert_eq!(
            w,
            WindConfig::Gust(GustWindConfig {
                amplitude: Vector3::x(),
                phase: 1.0,
                ..Default::default()
            })
        );
        let w: WindConfig = serde_json::from_str(r#"{"kind": "dryden"}"#).expect("reads");
        assert_eq!(w.kind(), "dryden");
        assert!(
            serde_json::from_str::<WindConfig>(r#"{"kind": "calm", "velocity": [1, 0, 0]}"#)
                .is_err()
        );
    }
}

#[test]
fn gravity_is_finite_and_at_most_about_100_g() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    assert_eq!(check_gravity("gravity", &g), Ok(g));
    let nan = Vector3::new(0.0, f64::NAN, -9.81);
    assert_eq!(
        check_gravity("gravity", &nan).unwrap_err().key,
        "gravity[1]"
    );
    let huge = Vector3::new(0.0, 0.0, -(MAX_GRAVITY + 1.0));
    assert!(
        check_gravity("g", &huge)
            .unwrap_err()
            .reason
            .contains("at most 1000")
    );
}
