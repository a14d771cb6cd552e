//! Trace tests: the CSV header is exactly the stable columns of docs/output-format.md followed by the extras, every number
//! round-trips bit for bit, quaternions have w ≥ 0 and represent the attitude, and decimation
//! keeps every n-th row and the last one without changing the metrics.

use aerobat_core::{Actuation, Diagnostics, RigidBodyState, Wrench};
use approx::assert_relative_eq;
use nalgebra::{UnitQuaternion, Vector3};

use super::systems::{Circle, GeometricPd, TestPlant, hover_at, perturbed_start};
use crate::trace::{COLUMNS, STABLE_COLUMN_COUNT, quaternion_wxyz};
use crate::{CsvTraceWriter, SimConfig, Simulation, TraceRow, TraceSink};

/// The stable trace columns as docs/output-format.md writes them.
const STABLE_HEADER: &str = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,x_ref,y_ref,z_ref,qw_ref,qx_ref,qy_ref,qz_ref,\
dx,dy,dz,dbar_x,dbar_y,dbar_z,alpha,delta,thrust,tau_x,tau_y,tau_z,f1,f2,f3,f4";

fn sim(config: SimConfig) -> Simulation<TestPlant, GeometricPd, Circle> {
    let plant = TestPlant::quad(0.8);
    let circle = Circle {
        radius: 0.5,
        rate: 1.5,
        height: 1.0,
    };
    Simulation::new(
        plant,
        GeometricPd::new(plant.params),
        circle,
        perturbed_start(),
        config,
    )
    .expect("valid config")
}

fn parse(text: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().expect("header").to_owned();
    let rows = lines
        .map(|line| {
            line.split(',')
                .map(|field| field.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn csv_header_is_the_design_header_then_the_extras() {
    let text = String::from_utf8(
        CsvTraceWriter::new(Vec::new())
            .and_then(|w| w.into_inner())
            .expect("in memory"),
    )
    .expect("ASCII");
    let header = text.trim_end();
    assert_eq!(STABLE_HEADER.split(',').count(), STABLE_COLUMN_COUNT);
    assert!(header.starts_with(&format!("{STABLE_HEADER},")));
    assert_eq!(
        &header[STABLE_HEADER.len() + 1..],
        "saturation,free_fall_margin,singularity_margin,thrust_axis_alignment"
    );
    assert_eq!(header.split(',').collect::<Vec<_>>(), COLUMNS);
}

#[test]
fn csv_numbers_round_trip_bit_for_bit() {
    let mut writer = CsvTraceWriter::new(Vec::new()).expect("in memory");
    let mut collected = Vec::new();
    {
        let mut tee = Tee(&mut writer, &mut collected);
        let report = sim(SimConfig::new(0.01, 1.0)).run(&mut tee);
        assert!(report.is_completed());
    }
    // Hard values: extremes of magnitude, subnormals, −0, the format switch points.
    let r = hover_at(1.0);
    let extremes = [
        5e-324,
        1e-300,
        -2.2250738585072014e-308,
        1.7976931348623157e308,
        -0.0,
        0.1 + 0.2,
        1e16,
        9.999999999999998e15,
        1e-5,
        9.99999e-6,
        -1.0 / 3.0,
    ];
    for (i, &v) in extremes.iter().enumerate() {
        let x = RigidBodyState::at_rest(Vector3::new(v, -v, v * 0.5));
        let actuation = Actuation {
            wrench: Wrench::default(),
            rotor_forces: [v, 1.0, -v, 0.0],
            saturation: v.abs(),
        };
        let row = TraceRow::new(
            i as f64,
            &x,
            &r,
            &Wrench::new(v, Vector3::new(v, 0.0, -v)),
            &actuation,
            &Diagnostics::default(),
        );
        writer.record(&row).expect("in memory");
        collected.push(row);
    }
    writer.finish().expect("in memory");
    let text = String::from_utf8(writer.into_inner().expect("in memory")).expect("ASCII");
    let (_, rows) = parse(&text);
    assert_eq!(rows.len(), collected.len());
    assert_eq!(rows.len(), 101 + extremes.len());
    for (parsed, row) in rows.iter().zip(&collected) {
        let expected = row.columns();
        assert_eq!(parsed.len(), expected.len());
        for (a, b) in parsed.iter().zip(expected.iter()) {
            assert_eq!(a.to_bits(), b.to_bits(), "{a} vs {b}");
        }
    }
    // Long fields are avoided: 1e-300 is written in exponent form.
    assert!(text.lines().all(|line| line.len() < 1500));
}

/// Sends every row to two sinks.
struct Tee<'a, A, B>(&'a mut A, &'a mut B);

impl<A: TraceSink, B: TraceSink> TraceSink for Tee<'_, A, B> {
    fn record(&mut self, row: &TraceRow) -> Result<(), crate::SimError> {
        self.0.record(row)?;
        self.1.record(row)
    }
    fn finish(&mut self) -> Result<(), crate::SimError> {
        self.0.finish()?;
        self.1.finish()
    }
}

#[test]
fn quaternions_have_nonnegative_w_and_represent_the_rotation() {
    let cases = [
        Vector3::zeros(),
        Vector3::new(0.3, -0.2, 0.5),
        Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-9),
        Vector3::new(std::f64::consts::PI, 0.0, 0.0),
        Vector3::new(-2.0, 1.5, 1.0),
    ];
    assert!(!cases.is_empty());
    for phi in cases {
        let r = aerobat_so3::exp(&phi);
        let [w, x, y, z] = quaternion_wxyz(&r);
        assert!(w >= 0.0);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        assert_relative_eq!(q.to_rotation_matrix(), r, epsilon = 1e-15);
        assert_relative_eq!(w * w + x * x + y * y + z * z, 1.0, epsilon = 1e-15);
    }
}

#[test]
fn decimation_keeps_every_nth_row_and_the_last_and_leaves_metrics_unchanged() {
    let (full, full_report) = sim(SimConfig::new(0.01, 0.95)).run_collect();
    let (decimated, decimated_report) =
        sim(SimConfig::new(0.01, 0.95).with_decimation(10)).run_collect();
    assert_eq!(full.len(), 96);
    let expected: Vec<TraceRow> = full
        .iter()
        .step_by(10)
        .copied()
        .chain(std::iter::once(full[95]))
        .collect();
    assert_eq!(decimated, expected);
    assert_eq!(decimated_report, full_report);
    // A decimation that divides the row count does not duplicate the last row.
    let (decimated, _) = sim(SimConfig::new(0.01, 0.95).with_decimation(5)).run_collect();
    assert_eq!(decimated.len(), 20);
    assert_eq!(decimated.last().map(|row| row.t), Some(0.95));
}
