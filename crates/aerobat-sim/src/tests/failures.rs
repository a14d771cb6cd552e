//! Failure handling: a singular controller, an undefined or non-finite reference, a non-finite
//! plant derivative and a failing trace writer each stop the run with a typed error carrying
//! the time, and the trace up to that instant is kept (finite, ending at the failing step).

use aerobat_core::{ControlError, ReferenceError, RigidBodyState, Singularity};
use nalgebra::Vector3;

use super::systems::{
    ChainController, FailAfter, GeometricPd, NanAfter, RampToFreeFall, TestPlant, hover_at,
    perturbed_start,
};
use crate::{CsvTraceWriter, SimConfig, SimError, Simulation, TraceRow, TraceSink};

/// Checks the partial trace of a failed run: finite rows, in order, ending at the failing step.
fn check_partial(trace: &[TraceRow], err: &SimError, dt: f64) {
    let (t, stage_t) = (
        err.t().expect("run-time error"),
        err.stage_t().expect("run-time error"),
    );
    assert!(t <= stage_t && stage_t <= t + dt * (1.0 + 1e-12), "{err}");
    let last = trace.last().expect("rows before the failure");
    assert!(
        last.t <= t && t - last.t <= dt * (1.0 + 1e-9),
        "last row {} vs {err}",
        last.t
    );
    assert!(trace.iter().all(TraceRow::is_finite));
    assert!(trace.windows(2).all(|w| w[0].t < w[1].t));
}

fn ramp_start() -> RigidBodyState {
    RigidBodyState::at_rest(Vector3::zeros())
}

#[test]
fn a_controller_singularity_stops_the_run_with_the_partial_trace() {
    // r̈_R − g = g(1 − t)e_z: the commanded specific force falls below 0.1 m/s² at t ≈ 0.9898 s.
    let plant = TestPlant::quad(0.8);
    let controller = GeometricPd {
        free_fall_threshold: 0.1,
        ..GeometricPd::new(plant.params)
    };
    let sim = Simulation::new(
        plant,
        controller,
        RampToFreeFall { margin: 0.0 },
        ramp_start(),
        SimConfig::new(0.01, 2.0),
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    let err = report.error().expect("the run must fail");
    match err {
        SimError::Control {
            t,
            stage_t,
            source:
                ControlError::Singular {
                    singularity: Singularity::FreeFall,
                    margin,
                },
        } => {
            assert_eq!((*t, *stage_t), (0.98, 0.99));
            assert!(*margin < 0.1);
        }
        other => panic!("unexpected {other}"),
    }
    check_partial(&trace, err, 0.01);
    assert_eq!(trace.len(), 99);
    assert_eq!(report.t_end, 0.98);
    assert_eq!(report.steps, 98);
    let metrics = report.metrics.expect("rows were recorded");
    assert_eq!(metrics.rows, 99);
    assert!(metrics.min_free_fall_margin < 0.2);
    assert!(
        err.to_string()
            .starts_with("controller failed at t = 0.99 s")
    );
}

#[test]
fn an_undefined_reference_stops_the_run_with_the_partial_trace() {
    let plant = TestPlant::quad(0.8);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        RampToFreeFall { margin: 0.05 },
        ramp_start(),
        SimConfig::new(0.01, 2.0),
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    let err = report.error().expect("the run must fail");
    assert!(
        matches!(
            err,
            SimError::Reference {
                t: 0.99,
                stage_t: 0.995,
                source: ReferenceError::FreeFall { .. }
            }
        ),
        "{err}"
    );
    check_partial(&trace, err, 0.01);
    assert_eq!(trace.last().map(|row| row.t), Some(0.99));
}

#[test]
fn a_non_finite_reference_sample_is_a_reference_error() {
    let plant = TestPlant::quad(0.8);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        NanAfter { t_nan: 0.303 },
        perturbed_start(),
        SimConfig::new(0.01, 1.0),
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    let err = report.error().expect("the run must fail");
    assert!(
        matches!(
            err,
            SimError::Reference {
                t: 0.3,
                stage_t: 0.305,
                source: ReferenceError::NonFinite { .. }
            }
        ),
        "{err}"
    );
    check_partial(&trace, err, 0.01);
}

#[test]
fn a_nan_plant_derivative_stops_the_run_with_the_partial_trace() {
    let plant = TestPlant {
        nan_after: Some(0.503),
        ..TestPlant::quad(0.8)
    };
    for config in [
        SimConfig::new(0.01, 1.0),
        SimConfig::new(0.01, 1.0).with_control_period(0.05),
    ] {
        let sim = Simulation::new(
            plant,
            GeometricPd::new(plant.params),
            hover_at(1.0),
            perturbed_start(),
            config,
        )
        .expect("valid config");
        let (trace, report) = sim.run_collect();
        let err = report.error().expect("the run must fail");
        assert!(
            matches!(
                err,
                SimError::NonFinite {
                    t: 0.5,
                    stage_t: 0.505,
                    what: "plant derivative"
                }
            ),
            "{err}"
        );
        check_partial(&trace, err, 0.01);
        assert_eq!(
            report.final_rigid_body,
            trace.last().expect("rows").rigid_body
        );
    }
}

#[test]
fn a_failure_at_a_control_instant_keeps_the_rows_before_it() {
    let plant = TestPlant::quad(0.8);
    let controller = FailAfter {
        inner: ChainController {
            mass: 0.8,
            gains: ChainController::POLES_1234,
            jerk_rate: 0.0,
            exact_hold: true,
        },
        t_fail: 0.5,
    };
    let config = SimConfig::new(0.01, 1.0).with_control_period(0.05);
    let sim = Simulation::new(plant, controller, hover_at(1.0), perturbed_start(), config)
        .expect("valid config");
    let (trace, report) = sim.run_collect();
    let err = report.error().expect("the run must fail");
    assert!(
        matches!(
            err,
            SimError::Control {
                t: 0.5,
                stage_t: 0.5,
                ..
            }
        ),
        "{err}"
    );
    check_partial(&trace, err, 0.01);
    assert_eq!(trace.last().map(|row| row.t), Some(0.49));
}

#[test]
fn a_failure_at_the_first_instant_returns_no_rows_and_no_metrics() {
    let plant = TestPlant::quad(0.8);
    let controller = FailAfter {
        inner: GeometricPd::new(plant.params),
        t_fail: 0.0,
    };
    let sim = Simulation::new(
        plant,
        controller,
        hover_at(1.0),
        perturbed_start(),
        SimConfig::new(0.01, 1.0),
    )
    .expect("valid config");
    let (trace, report) = sim.run_collect();
    assert!(trace.is_empty());
    assert!(matches!(
        report.result,
        Err(SimError::Control {
            t: 0.0,
            stage_t: 0.0,
            ..
        })
    ));
    assert_eq!((report.t_end, report.steps, report.metrics), (0.0, 0, None));
    assert_eq!(report.final_rigid_body, perturbed_start());
}

#[test]
fn the_partial_trace_of_a_failed_run_is_written_and_decimation_keeps_its_last_row() {
    let plant = TestPlant::quad(0.8);
    let controller = GeometricPd {
        free_fall_threshold: 0.1,
        ..GeometricPd::new(plant.params)
    };
    let config = SimConfig::new(0.01, 2.0).with_decimation(7);
    let sim = Simulation::new(
        plant,
        controller,
        RampToFreeFall { margin: 0.0 },
        ramp_start(),
        config,
    )
    .expect("valid config");
    let mut writer = CsvTraceWriter::new(Vec::new()).expect("in memory");
    let report = sim.run(&mut writer);
    assert!(report.error().is_some());
    let text = String::from_utf8(writer.into_inner().expect("in memory")).expect("ASCII");
    let times: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|line| {
            line.split(',')
                .next()
                .expect("t column")
                .parse()
                .expect("number")
        })
        .collect();
    // Rows 0, 7, …, 98 (t = 0.98, the last row before the failure).
    assert_eq!(times.len(), 15);
    assert_eq!(times.last(), Some(&0.98));
    assert_eq!(times[1], 0.07);
    // Metrics use every step, not only the decimated rows.
    assert_eq!(report.metrics.expect("rows").rows, 99);
}

/// A sink whose medium fails after a number of rows.
struct FailingSink {
    rows_left: usize,
    finished: bool,
}

impl TraceSink for FailingSink {
    fn record(&mut self, _: &TraceRow) -> Result<(), SimError> {
        if self.rows_left == 0 {
            return Err(SimError::from_io(&std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "disk full",
            )));
        }
        self.rows_left -= 1;
        Ok(())
    }
    fn finish(&mut self) -> Result<(), SimError> {
        self.finished = true;
        Ok(())
    }
}

#[test]
fn a_failing_trace_sink_stops_the_run_with_a_trace_error() {
    let plant = TestPlant::quad(0.8);
    let sim = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        hover_at(1.0),
        perturbed_start(),
        SimConfig::new(0.01, 1.0),
    )
    .expect("valid config");
    let mut sink = FailingSink {
        rows_left: 10,
        finished: false,
    };
    let report = sim.run(&mut sink);
    assert!(matches!(
        report.result,
        Err(SimError::Trace {
            kind: std::io::ErrorKind::StorageFull,
            ..
        })
    ));
    assert!(sink.finished);
    assert_eq!(report.steps, 10);
}

#[test]
fn invalid_configurations_are_typed_errors() {
    let plant = TestPlant::quad(0.8);
    let cases = [
        (SimConfig::new(0.0, 1.0), "dt"),
        (SimConfig::new(-0.01, 1.0), "dt"),
        (SimConfig::new(f64::NAN, 1.0), "dt"),
        (SimConfig::new(0.01, -1.0), "duration"),
        (SimConfig::new(0.01, f64::INFINITY), "duration"),
        (SimConfig::new(1e-15, 1e3), "duration"),
        (SimConfig::new(0.01, 1.0).with_t0(f64::NAN), "t0"),
        (SimConfig::new(0.01, 1.0).with_decimation(0), "decimation"),
        (
            SimConfig::new(0.01, 1.0).with_settling_threshold(0.0),
            "settling_threshold",
        ),
        (
            SimConfig::new(0.01, 1.0)
                .with_control_period(0.02)
                .with_noise(crate::NoiseConfig::new(-1.0, 0.0, 0.0, 0.0, 0)),
            "noise.position_std",
        ),
    ];
    for (config, field) in cases {
        let result = Simulation::new(
            plant,
            GeometricPd::new(plant.params),
            hover_at(1.0),
            perturbed_start(),
            config,
        );
        match result {
            Err(SimError::InvalidConfig { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {:?}", other.map(|_| ())),
        }
    }
    let bad_state = RigidBodyState {
        velocity_world: Vector3::new(f64::NAN, 0.0, 0.0),
        ..perturbed_start()
    };
    let result = Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        hover_at(1.0),
        bad_state,
        SimConfig::new(0.01, 1.0),
    );
    assert!(matches!(
        result,
        Err(SimError::NonFinite {
            what: "initial rigid-body state",
            ..
        })
    ));
}

/// `inner`, with the singularity margin replaced by `crossing − t` (s) and declared signed
/// (`signed = true`) or not.
#[derive(Debug, Clone, Copy)]
struct MarginThrough<C> {
    inner: C,
    crossing: f64,
    signed: bool,
}

impl<C: aerobat_core::Controller> aerobat_core::Controller for MarginThrough<C> {
    type State = C::State;
    fn signed_singular_set(&self) -> Option<Singularity> {
        self.signed.then_some(Singularity::OrthogonalThrust)
    }
    fn initial_state(
        &self,
        t: f64,
        x: &RigidBodyState,
        r: &aerobat_core::ReferenceSample,
    ) -> C::State {
        self.inner.initial_state(t, x, r)
    }
    fn evaluate(
        &self,
        t: f64,
        x: &RigidBodyState,
        z: &C::State,
        r: &aerobat_core::ReferenceSample,
    ) -> Result<aerobat_core::ControlOutput<C::State>, ControlError> {
        let mut out = self.inner.evaluate(t, x, z, r)?;
        out.diagnostics.singularity_margin = self.crossing - t;
        Ok(out)
    }
}

/// ξ̇₂ = u < 0 from hover: ξ₁(t) = g + u t²/2 passes zero at t = `crossing` without any
/// threshold in the law (the chain controller has none).
fn thrust_through_zero(crossing: f64) -> ChainController {
    let g = aerobat_core::standard_gravity().norm();
    ChainController {
        mass: 0.8,
        gains: [0.0; 4],
        jerk_rate: -2.0 * g / (crossing * crossing),
        exact_hold: true,
    }
}

#[test]
fn a_thrust_sign_change_between_evaluations_is_a_free_fall_crossing() {
    // ξ₁ > 0 at the stages up to t = 0.105 s, < 0 at 0.11 s: the continuous loop's last stage
    // of the step from 0.1 s, the sampled loop's control instant 0.11 s, are across free fall.
    for (config, t, stage_t) in [
        (SimConfig::new(0.01, 1.0), 0.1, 0.11),
        (
            SimConfig::new(0.01, 1.0).with_control_period(0.01),
            0.11,
            0.11,
        ),
    ] {
        let sim = Simulation::new(
            TestPlant::quad(0.8),
            thrust_through_zero(0.1055),
            hover_at(1.0),
            RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0)),
            config,
        )
        .expect("valid config");
        let (trace, report) = sim.run_collect();
        let err = report.error().expect("the run must stop at the crossing");
        let SimError::SingularCrossing {
            t: t_err,
            stage_t: stage_t_err,
            t_before,
            singularity: Singularity::FreeFall,
            margin_before,
            margin_after,
        } = *err
        else {
            panic!("unexpected {err}");
        };
        assert_eq!((t_err, stage_t_err), (t, stage_t), "{err}");
        assert!((t_before - 0.1).abs() < 1e-12, "{err}");
        // ξ₁ = g(1 − (t/0.1055)²) on both sides of the crossing.
        let g = aerobat_core::standard_gravity().norm();
        let xi1 = |t: f64| g * (1.0 - (t / 0.1055_f64).powi(2));
        assert!((margin_before - xi1(0.1)).abs() < 1e-9, "{err}");
        assert!((margin_after - xi1(0.11)).abs() < 1e-9, "{err}");
        check_partial(&trace, err, 0.01);
        assert!(err.to_string().contains("free fall"), "{err}");
    }
}

#[test]
fn a_signed_singularity_margin_crossing_names_the_laws_set_and_an_unsigned_one_is_ignored() {
    let run = |signed: bool| {
        Simulation::new(
            TestPlant::quad(0.8),
            MarginThrough {
                inner: GeometricPd::new(TestPlant::quad(0.8).params),
                crossing: 0.2345,
                signed,
            },
            hover_at(1.0),
            perturbed_start(),
            SimConfig::new(0.01, 0.5),
        )
        .expect("valid config")
        .run_collect()
    };
    let (trace, report) = run(true);
    let err = report.error().expect("the run must stop at the crossing");
    assert!(
        matches!(
            err,
            SimError::SingularCrossing {
                singularity: Singularity::OrthogonalThrust,
                margin_before,
                margin_after,
                ..
            } if *margin_before > 0.0 && *margin_after < 0.0
        ),
        "{err}"
    );
    // The crossing lies in the step from 0.23 s, before its midpoint stages at 0.235 s.
    assert_eq!((err.t(), err.stage_t()), (Some(0.23), Some(0.235)), "{err}");
    check_partial(&trace, err, 0.01);
    // Not declared signed: the margin is not watched and the run completes.
    assert!(run(false).1.is_completed());
}
