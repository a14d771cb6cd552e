//! The configuration types: defaults are the primitives' own, every check names its key, and
//! (with `serde`) the file form reads every kind.

use super::*;
use crate::PositionTrajectory;

/// The position jets of two trajectories agree at a few instants.
fn same_path(a: &dyn PositionTrajectory, b: &dyn PositionTrajectory) {
    assert_eq!(a.time_span(), b.time_span());
    for t in [0.0, 0.37, 1.9, 4.2] {
        for (x, y) in a.position_jet(t).iter().zip(b.position_jet(t).iter()) {
            assert!(
                (x - y).norm() <= 1e-12 * (1.0 + y.norm()),
                "t = {t}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn defaults_are_the_primitives_defaults() {
    let built = |c: TrajectoryConfig| c.build().expect("defaults plan");
    same_path(
        &*built(TrajectoryConfig::Loop(LoopConfig::default())),
        &Circle::default_vertical_loop(),
    );
    same_path(
        &*built(TrajectoryConfig::BarrelRoll(BarrelRollConfig::default())),
        &BarrelRoll::default(),
    );
    same_path(
        &*built(TrajectoryConfig::FigureEight(FigureEightConfig::default())),
        &FigureEight::default(),
    );
    same_path(
        &*built(TrajectoryConfig::Cycloid(CycloidConfig::default())),
        &PaperCycloid::default(),
    );
    same_path(
        &*built(TrajectoryConfig::Hover(HoverConfig::default())),
        &Hover::new(Vector3::new(0.0, 0.0, 1.0)),
    );
    let circle = built(TrajectoryConfig::Circle(CircleConfig::default()));
    assert!((circle.position_jet(0.0)[1].norm() - 1.0).abs() < 1e-12);
    assert_eq!(HeadingConfig::default().kind(), "velocity");
    assert_eq!(
        HeadingConfig::default().build((0.0, 1.0)),
        Ok(Heading::Velocity)
    );
}

#[test]
fn slowdown_scales_time() {
    let slow = TrajectoryConfig::Cycloid(CycloidConfig {
        slowdown: Some(2.0),
        ..CycloidConfig::default()
    });
    let (t0, t1) = slow.build().expect("plans").time_span();
    assert!(t0.abs() < 1e-12 && (t1 - 30.0).abs() < 1e-12, "{t0}, {t1}");
    let zero = TrajectoryConfig::Hover(HoverConfig {
        slowdown: Some(0.0),
        ..HoverConfig::default()
    });
    assert_eq!(zero.validate().unwrap_err().key, "slowdown");
}

/// Every check of `validate` fails with its key.
#[test]
fn every_bad_value_names_its_key() {
    let nan = f64::NAN;
    let cases: Vec<(TrajectoryConfig, &str, &str)> = vec![
        (
            TrajectoryConfig::Hover(HoverConfig {
                position: Vector3::new(0.0, nan, 1.0),
                slowdown: None,
            }),
            "position[1]",
            "finite",
        ),
        (
            TrajectoryConfig::Line(LineConfig {
                start: Vector3::zeros(),
                end: Vector3::x(),
                start_time: 0.0,
                move_duration: 0.0,
                slowdown: None,
            }),
            "move_duration",
            "positive",
        ),
        (
            TrajectoryConfig::Circle(CircleConfig {
                normal: Vector3::zeros(),
                ..CircleConfig::default()
            }),
            "normal",
            "non-zero direction",
        ),
        (
            TrajectoryConfig::Circle(CircleConfig {
                speed: -1.0,
                ..CircleConfig::default()
            }),
            "speed",
            "positive",
        ),
        (
            TrajectoryConfig::Loop(LoopConfig {
                radius: 0.0,
                ..LoopConfig::default()
            }),
            "radius",
            "positive",
        ),
        (
            TrajectoryConfig::BarrelRoll(BarrelRollConfig {
                forward_speed: -1.0,
                ..BarrelRollConfig::default()
            }),
            "forward_speed",
            "not be negative",
        ),
        (
            TrajectoryConfig::FigureEight(FigureEightConfig {
                period: f64::INFINITY,
                ..FigureEightConfig::default()
            }),
            "period",
            "finite",
        ),
        (
            TrajectoryConfig::Cycloid(CycloidConfig {
                tracing_radius: -0.5,
                ..CycloidConfig::default()
            }),
            "tracing_radius",
            "not be negative",
        ),
        (
            TrajectoryConfig::Cycloid(CycloidConfig {
                origin: Vector3::new(nan, 0.0, 0.0),
                ..CycloidConfig::default()
            }),
            "origin[0]",
            "finite",
        ),
    ];
    for (config, key, words) in cases {
        let Err(err) = config.build() else {
            panic!("{} built", config.kind())
        };
        assert_eq!(err.key, key, "{err}");
        assert!(err.reason.contains(words), "{err}");
    }
    let err = HeadingConfig::MinimalRotation(MinimalRotationHeadingConfig {
        direction: Vector3::new(0.0, 0.0, nan),
    })
    .validate()
    .unwrap_err();
    assert_eq!(err.key, "direction[2]");
}

#[cfg(feature = "min-snap")]
#[test]
fn waypoint_timing_is_checked() {
    let square = vec![
        Vector3::zeros(),
        Vector3::x(),
        Vector3::new(1.0, 1.0, 0.0),
        Vector3::y(),
    ];
    let w = |durations: Option<Vec<f64>>, max_speed: Option<f64>, closed: bool| {
        TrajectoryConfig::Waypoints(WaypointsConfig {
            points: square.clone(),
            max_speed,
            max_acceleration: None,
            durations,
            closed,
            slowdown: None,
        })
    };
    let key = |c: TrajectoryConfig| c.validate().unwrap_err().key;
    assert_eq!(key(w(Some(vec![1.0; 3]), None, true)), "durations");
    assert_eq!(
        key(w(Some(vec![1.0, -1.0, 1.0]), None, false)),
        "durations[1]"
    );
    assert_eq!(key(w(Some(vec![1.0; 3]), Some(1.0), false)), "durations");
    assert_eq!(key(w(None, Some(0.0), false)), "max_speed");
    w(Some(vec![1.0; 4]), None, true)
        .build()
        .expect("closed square plans");
    let span = w(None, None, false)
        .build()
        .expect("limits plan")
        .time_span();
    assert!(span.1 > span.0);
    let repeated = TrajectoryConfig::Waypoints(WaypointsConfig {
        points: vec![Vector3::zeros(), Vector3::zeros()],
        max_speed: None,
        max_acceleration: None,
        durations: None,
        closed: false,
        slowdown: None,
    });
    let err = repeated.validate().unwrap_err();
    assert_eq!(err.key, "points[1]");
    assert!(err.reason.contains("repeats waypoint 0"), "{err}");
    let one = TrajectoryConfig::Waypoints(WaypointsConfig {
        points: vec![Vector3::zeros()],
        max_speed: None,
        max_acceleration: None,
        durations: None,
        closed: false,
        slowdown: None,
    });
    assert!(one.validate().unwrap_err().reason.contains("at least 2"));
}

#[cfg(feature = "serde")]
mod file_form {
    use super::*;

    fn from_json<T: serde::de::DeserializeOwned>(s: &str) -> Result<T, serde_json::Error> {
        serde_json::from_str(s)
    }

    #[test]
    fn every_kind_reads_with_its_defaults() {
        let c: TrajectoryConfig = from_json(r#"{"kind": "loop", "radius": 2}"#).expect("reads");
        assert_eq!(
            c,
            TrajectoryConfig::Loop(LoopConfig {
                radius: 2.0,
                ..LoopConfig::default()
            })
        );
        let c: TrajectoryConfig = from_json(r#"{"kind": "paper"}"#).expect("alias");
        assert_eq!(c, TrajectoryConfig::Cycloid(CycloidConfig::default()));
        for kind in ["hover", "circle", "barrel-roll", "figure-eight", "cycloid"] {
            let c: TrajectoryConfig = from_json(&format!(r#"{{"kind": "{kind}"}}"#)).expect(kind);
            assert_eq!(c.kind(), kind);
        }
        let c: TrajectoryConfig =
            from_json(r#"{"kind": "line", "end": [1, 0, 1], "slowdown": 2}"#).expect("reads");
        assert_eq!(c.slowdown(), Some(2.0));
        let c: TrajectoryConfig =
            from_json(r#"{"kind": "waypoints", "points": [[0, 0, 1], [1, 0, 1]], "closed": true}"#)
                .expect("reads");
        assert_eq!(c.kind(), "waypoints");
        let h: HeadingConfig =
            from_json(r#"{"kind": "minimal-rotation", "direction": [0, 1, 0]}"#).expect("reads");
        assert_eq!(
            h,
            HeadingConfig::MinimalRotation(MinimalRotationHeadingConfig {
                direction: Vector3::y()
            })
        );
    }

    #[test]
    fn wrong_keys_and_lengths_are_refused() {
        for bad in [
            r#"{"kind": "hover", "radius": 1}"#,
            r#"{"kind": "line"}"#,
            r#"{"kind": "spiral"}"#,
            r#"{"kind": "hover", "position": [0, 0, 1, 0]}"#,
        ] {
            assert!(from_json::<TrajectoryConfig>(bad).is_err(), "{bad}");
        }
        assert!(
            from_json::<HeadingConfig>(r#"{"kind": "velocity", "direction": [1, 0, 0]}"#).is_err()
        );
    }
}
