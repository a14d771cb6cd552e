//! Traces: one [`TraceRow`] per integration step with everything the trace CSV contract of
//! docs/output-format.md needs, and the [`TraceSink`]s rows are streamed to as they are produced — a `Vec` (collect),
//! [`CsvTraceWriter`] (CSV with full round-trip precision), [`Decimate`] (every n-th row and the
//! last), or `()` (discard; metrics only).
//!
//! Column sources: the state columns are the true plant state; `x_ref … qz_ref` the reference
//! sample; `dx … dbar_z` are d = r − r_R and d̄ = R_Rᵀ d; `alpha`, `delta` and
//! `thrust_axis_alignment` are computed by the simulator from the true attitude error
//! D = R_Rᵀ R (α = `aerobat_so3::tilt_angle`, atan2(‖(D_zˣ, D_zʸ)‖, D_zᶻ), δ the twist of D = P·Δ, 0 where undefined at
//! α = π), so they are ground truth also under measurement noise or sampled-data feedback;
//! `thrust`, `tau_*` are the wrench the plant receives (the held, possibly delayed command);
//! `f1 … f4` and `saturation` come from [`Plant::actuation`](aerobat_core::Plant::actuation);
//! `free_fall_margin` and `singularity_margin` from the controller's
//! [`Diagnostics`] of the most recent evaluation. Quaternions are (w, x, y, z) of
//! `world_from_body` (resp. R_R), with the sign chosen row by row so that w ≥ 0.

use std::io::Write;

use aerobat_core::{
    Actuation, Diagnostics, FiniteCheck, IntegralReport, ReferenceSample, RigidBodyState, Wrench,
};
use aerobat_so3::TwistComponents;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use crate::error::SimError;

/// Number of columns the trace contract of docs/output-format.md fixes (in this order, first).
pub const STABLE_COLUMN_COUNT: usize = 37;

/// Number of columns of a trace row, [`STABLE_COLUMN_COUNT`] plus the extras.
pub const COLUMN_COUNT: usize = 41;

/// The column names of the trace CSV: the stable columns of docs/output-format.md, then `saturation`, `free_fall_margin`,
/// `singularity_margin`, `thrust_axis_alignment`.
pub const COLUMNS: [&str; COLUMN_COUNT] = [
    "t",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "qw",
    "qx",
    "qy",
    "qz",
    "wx",
    "wy",
    "wz",
    "x_ref",
    "y_ref",
    "z_ref",
    "qw_ref",
    "qx_ref",
    "qy_ref",
    "qz_ref",
    "dx",
    "dy",
    "dz",
    "dbar_x",
    "dbar_y",
    "dbar_z",
    "alpha",
    "delta",
    "thrust",
    "tau_x",
    "tau_y",
    "tau_z",
    "f1",
    "f2",
    "f3",
    "f4",
    "saturation",
    "free_fall_margin",
    "singularity_margin",
    "thrust_axis_alignment",
];

/// One instant of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    /// Time, s.
    pub t: f64,
    /// The true rigid-body state.
    pub rigid_body: RigidBodyState,
    /// r_R, world coordinates, m.
    pub position_reference_world: Vector3<f64>,
    /// R_R.
    pub world_from_reference: Rotation3<f64>,
    /// d = r − r_R, world coordinates, m.
    pub position_error_world: Vector3<f64>,
    /// d̄ = R_Rᵀ d, reference coordinates, m.
    pub position_error_reference: Vector3<f64>,
    /// True tilt error α ∈ [0, π], rad.
    pub tilt_angle: f64,
    /// True twist error δ ∈ (−π, π], rad (0 at α = π where it is undefined).
    pub twist_angle: f64,
    /// True D_zᶻ = ⟨R_R e_z, R e_z⟩.
    pub thrust_axis_alignment: f64,
    /// The wrench the plant receives.
    pub wrench_cmd: Wrench,
    /// Rotor forces F₁…F₄ actually applied, N.
    pub rotor_forces: [f64; 4],
    /// How far saturation cut the command, N (0 when it did not).
    pub saturation: f64,
    /// The controller's diagnostics of its most recent evaluation.
    pub diagnostics: Diagnostics,
    /// The controller's integral and estimator states, for laws that have them
    /// ([`aerobat_core::Controller::integral_report`]; `None` from [`TraceRow::new`]).
    pub integral: Option<IntegralReport>,
}

/// An angle θ ∈ [0, π] kept as its pair (sin θ ≥ 0, cos θ), unit to rounding, so that runs
/// can compare and accumulate angles without an `atan2` per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HalfTurn {
    sin: f64,
    cos: f64,
}

impl HalfTurn {
    /// From a (sin θ, cos θ) pair; the sign of `sin` is dropped (θ ∈ [0, π]).
    #[inline]
    pub(crate) fn new(sin: f64, cos: f64) -> Self {
        Self {
            sin: sin.abs(),
            cos,
        }
    }

    /// From |angle|, for angles that are already computed.
    pub(crate) fn from_angle(angle: f64) -> Self {
        let (sin, cos) = angle.abs().sin_cos();
        Self { sin, cos }
    }

    /// cos θ.
    #[inline]
    pub(crate) fn cos(&self) -> f64 {
        self.cos
    }

    /// θ = atan2(sin, cos).
    #[inline]
    pub(crate) fn angle(&self) -> f64 {
        f64::atan2(self.sin, self.cos)
    }

    /// The diamond angle 1 − cos/(sin + |cos|) ∈ [0, 2]: strictly increasing in θ, with slope
    /// between 1/2 and 1, so comparing keys compares angles to rounding (no flat spot near
    /// π/2, where sin θ alone would lose half the digits).
    #[inline]
    pub(crate) fn key(&self) -> f64 {
        1.0 - self.cos / (self.sin + self.cos.abs())
    }
}

/// The ground-truth errors of an instant, from the true state and the reference: d = r − r_R,
/// d̄ = R_Rᵀ d, and from D = R_Rᵀ R the tilt α (as a [`HalfTurn`] from
/// (‖(D_zˣ, D_zʸ)‖, D_zᶻ), the pair whose atan2 is [`aerobat_so3::tilt_angle`], so D_zᶻ is its
/// cosine and [`HalfTurn::angle`] equals that function bit for bit), the twist δ of D = P·Δ (as its (sin, cos)
/// pair; δ = 0 where undefined, at α = π). No `atan2`: the angles are taken only where a row is
/// built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TrueError {
    pub(crate) position_error_world: Vector3<f64>,
    pub(crate) position_error_reference: Vector3<f64>,
    pub(crate) tilt: HalfTurn,
    pub(crate) twist: TwistComponents,
}

impl TrueError {
    #[inline]
    pub(crate) fn new(rigid_body: &RigidBodyState, reference: &ReferenceSample) -> Self {
        let world_from_reference = &reference.world_from_reference;
        let position_error_world = rigid_body.position_world - reference.position();
        let position_error_reference =
            world_from_reference.inverse_transform_vector(&position_error_world);
        let d = world_from_reference.inverse() * rigid_body.world_from_body;
        let dm = d.matrix();
        let (x, y) = (dm[(0, 2)], dm[(1, 2)]);
        let tilt = HalfTurn::new((x * x + y * y).sqrt(), dm[(2, 2)]);
        let twist = aerobat_so3::TiltTwist::twist_components(&d)
            .unwrap_or(TwistComponents { sin: 0.0, cos: 1.0 });
        Self {
            position_error_world,
            position_error_reference,
            tilt,
            twist,
        }
    }
}

/// `true` when the actuation and the diagnostics are finite — with a finite state, reference
/// and wrench (which the simulator checks where they arise) every column of the row is then
/// finite.
#[inline]
pub(crate) fn actuation_and_diagnostics_finite(a: &Actuation, d: &Diagnostics) -> bool {
    let mut check = FiniteCheck::new();
    check
        .slice(&a.rotor_forces)
        .scalar(a.saturation)
        .scalar(a.wrench.thrust)
        .vector(&a.wrench.torque_body)
        .slice(&[
            d.tilt_angle,
            d.twist_angle,
            d.thrust_axis_alignment,
            d.free_fall_margin,
            d.singularity_margin,
        ])
        .vector(&d.position_error_reference);
    check.all_finite()
}

impl TraceRow {
    /// A row from the true state, the reference sample, the wrench the plant receives, what the
    /// actuators apply and the controller's diagnostics; d, d̄, α, δ and D_zᶻ are computed here.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Actuation, Diagnostics, ReferenceSample, RigidBodyState, Wrench, standard_gravity};
    /// use aerobat_sim::TraceRow;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let x = RigidBodyState::at_rest(Vector3::new(1.0, 0.0, 2.0));
    /// let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 2.0), std::f64::consts::FRAC_PI_2, standard_gravity());
    /// let row = TraceRow::new(0.0, &x, &r, &Wrench::thrust_only(7.8), &Actuation::default(), &Diagnostics::default());
    /// assert_relative_eq!(row.position_error_reference, Vector3::new(0.0, -1.0, 0.0), epsilon = 1e-15);
    /// assert_relative_eq!(row.twist_angle, -std::f64::consts::FRAC_PI_2, epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn new(
        t: f64,
        rigid_body: &RigidBodyState,
        reference: &ReferenceSample,
        wrench_cmd: &Wrench,
        actuation: &Actuation,
        diagnostics: &Diagnostics,
    ) -> Self {
        let error = TrueError::new(rigid_body, reference);
        Self::from_error(
            t,
            rigid_body,
            reference,
            &error,
            wrench_cmd,
            actuation,
            diagnostics,
        )
    }

    /// [`TraceRow::new`] with the true errors already computed (the simulator computes them
    /// once per step for the metrics, and builds the row only when the sink keeps rows).
    pub(crate) fn from_error(
        t: f64,
        rigid_body: &RigidBodyState,
        reference: &ReferenceSample,
        error: &TrueError,
        wrench_cmd: &Wrench,
        actuation: &Actuation,
        diagnostics: &Diagnostics,
    ) -> Self {
        Self {
            t,
            rigid_body: *rigid_body,
            position_reference_world: *reference.position(),
            world_from_reference: reference.world_from_reference,
            position_error_world: error.position_error_world,
            position_error_reference: error.position_error_reference,
            tilt_angle: error.tilt.angle(),
            twist_angle: error.twist.angle(),
            thrust_axis_alignment: error.tilt.cos(),
            wrench_cmd: *wrench_cmd,
            rotor_forces: actuation.rotor_forces,
            saturation: actuation.saturation,
            diagnostics: *diagnostics,
            integral: None,
        }
    }

    /// The values of the [`COLUMNS`], in order.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Actuation, Diagnostics, ReferenceSample, RigidBodyState, Wrench, standard_gravity};
    /// use aerobat_sim::{TraceRow, trace::COLUMNS};
    /// use nalgebra::Vector3;
    /// let x = RigidBodyState::at_rest(Vector3::new(1.0, 0.0, 2.0));
    /// let r = ReferenceSample::hover(0.5, Vector3::zeros(), 0.0, standard_gravity());
    /// let row = TraceRow::new(0.5, &x, &r, &Wrench::thrust_only(7.8), &Actuation::default(), &Diagnostics::default());
    /// let c = row.columns();
    /// assert_eq!((COLUMNS[0], c[0]), ("t", 0.5));
    /// assert_eq!((COLUMNS[7], c[7]), ("qw", 1.0));
    /// assert_eq!((COLUMNS[29], c[29]), ("thrust", 7.8));
    /// ```
    #[must_use]
    pub fn columns(&self) -> [f64; COLUMN_COUNT] {
        let rb = &self.rigid_body;
        let q = quaternion_wxyz(&rb.world_from_body);
        let q_ref = quaternion_wxyz(&self.world_from_reference);
        let p = &rb.position_world;
        let v = &rb.velocity_world;
        let w = &rb.omega_body;
        let pr = &self.position_reference_world;
        let d = &self.position_error_world;
        let db = &self.position_error_reference;
        let tau = &self.wrench_cmd.torque_body;
        let f = &self.rotor_forces;
        [
            self.t,
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            q[0],
            q[1],
            q[2],
            q[3],
            w.x,
            w.y,
            w.z,
            pr.x,
            pr.y,
            pr.z,
            q_ref[0],
            q_ref[1],
            q_ref[2],
            q_ref[3],
            d.x,
            d.y,
            d.z,
            db.x,
            db.y,
            db.z,
            self.tilt_angle,
            self.twist_angle,
            self.wrench_cmd.thrust,
            tau.x,
            tau.y,
            tau.z,
            f[0],
            f[1],
            f[2],
            f[3],
            self.saturation,
            self.diagnostics.free_fall_margin,
            self.diagnostics.singularity_margin,
            self.thrust_axis_alignment,
        ]
    }

    /// `true` when every field (and so every column) is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        let d = &self.diagnostics;
        self.columns().iter().all(|v| v.is_finite())
            && [d.tilt_angle, d.twist_angle, d.thrust_axis_alignment]
                .iter()
                .all(|v| v.is_finite())
            && d.position_error_reference.iter().all(|v| v.is_finite())
    }
}

/// The unit quaternion (w, x, y, z) of a rotation, with w ≥ 0.
#[must_use]
pub fn quaternion_wxyz(rotation: &Rotation3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(rotation);
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// Where the simulator streams its rows.
pub trait TraceSink {
    /// Takes one row (rows arrive in time order).
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError>;
    /// Whether this sink uses rows at all. `false` (only `()`, and wrappers of it) lets the
    /// simulator skip building them; the run's metrics are computed either way.
    ///
    /// # Example
    /// ```
    /// use aerobat_sim::{Decimate, TraceRow, TraceSink};
    /// assert!(!().keeps_rows());
    /// assert!(Vec::<TraceRow>::new().keeps_rows());
    /// assert!(!Decimate::new((), 10).keeps_rows());
    /// ```
    fn keeps_rows(&self) -> bool {
        true
    }
    /// Called once at the end of a run, completed or failed (flushes buffers).
    fn finish(&mut self) -> Result<(), SimError> {
        Ok(())
    }
}

/// Discards every row (a run for its metrics only).
impl TraceSink for () {
    fn record(&mut self, _: &TraceRow) -> Result<(), SimError> {
        Ok(())
    }
    fn keeps_rows(&self) -> bool {
        false
    }
}

/// Collects every row.
impl TraceSink for Vec<TraceRow> {
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        self.push(*row);
        Ok(())
    }
}

impl<S: TraceSink + ?Sized> TraceSink for &mut S {
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        (**self).record(row)
    }
    fn keeps_rows(&self) -> bool {
        (**self).keeps_rows()
    }
    fn finish(&mut self) -> Result<(), SimError> {
        (**self).finish()
    }
}

/// Forwards every `every`-th row (the first, the `every`+1-th, …) and, at
/// [`TraceSink::finish`], the last row if it was not forwarded yet.
///
/// # Example
/// ```
/// use aerobat_core::{Actuation, Diagnostics, ReferenceSample, RigidBodyState, Wrench, standard_gravity};
/// use aerobat_sim::{Decimate, TraceRow, TraceSink};
/// use nalgebra::Vector3;
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let mut rows = Vec::new();
/// let mut sink = Decimate::new(&mut rows, 4);
/// for k in 0..10 {
///     let x = RigidBodyState::at_rest(Vector3::zeros());
///     sink.record(&TraceRow::new(k as f64, &x, &r, &Wrench::default(), &Actuation::default(), &Diagnostics::default()))?;
/// }
/// sink.finish()?;
/// let times: Vec<f64> = rows.iter().map(|row| row.t).collect();
/// assert_eq!(times, [0.0, 4.0, 8.0, 9.0]);
/// # Ok::<(), aerobat_sim::SimError>(())
/// ```
#[derive(Debug)]
pub struct Decimate<S> {
    inner: S,
    every: usize,
    seen: usize,
    pending: Option<TraceRow>,
}

impl<S: TraceSink> Decimate<S> {
    /// Keeps every `every`-th row of `inner` (`every` = 0 is treated as 1).
    #[must_use]
    pub fn new(inner: S, every: usize) -> Self {
        Self {
            inner,
            every: every.max(1),
            seen: 0,
            pending: None,
        }
    }

    /// The wrapped sink.
    #[must_use]
    pub fn into_inner(self) -> S {
        self.inner
    }
}

impl<S: TraceSink> TraceSink for Decimate<S> {
    fn keeps_rows(&self) -> bool {
        self.inner.keeps_rows()
    }

    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        let keep = self.seen.is_multiple_of(self.every);
        self.seen += 1;
        if keep {
            self.pending = None;
            self.inner.record(row)
        } else {
            self.pending = Some(*row);
            Ok(())
        }
    }

    fn finish(&mut self) -> Result<(), SimError> {
        if let Some(row) = self.pending.take() {
            self.inner.record(&row)?;
        }
        self.inner.finish()
    }
}

/// The columns a trace of an integral law appends after [`COLUMNS`]
/// ([`CsvTraceWriter::with_integral_columns`]): ∫d (world; ∫d̄ in reference coordinates for the
/// quasi-static law, m·s), ∫δ (rad·s), k̂ and â (world, m/s²). Rows without an
/// [`IntegralReport`] write the consistent values 0, 0, 0, 0, 1, 0, 0, 0.
pub const INTEGRAL_COLUMNS: [&str; 8] = [
    "integral_x",
    "integral_y",
    "integral_z",
    "integral_delta",
    "thrust_scale",
    "disturbance_x",
    "disturbance_y",
    "disturbance_z",
];

/// The values of the [`INTEGRAL_COLUMNS`] of a row.
#[must_use]
pub fn integral_columns(report: Option<&IntegralReport>) -> [f64; 8] {
    report.map_or([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], |r| {
        let (q, a) = (&r.position_integral, &r.disturbance_world);
        [
            q.x,
            q.y,
            q.z,
            r.twist_integral,
            r.thrust_scale,
            a.x,
            a.y,
            a.z,
        ]
    })
}

/// Writes rows as CSV: the header row [`COLUMNS`], then one line per row. Numbers are written
/// with their shortest round-trip digits (Ryū, exponent notation for tiny and huge values), so
/// parsing a field gives back the same `f64` bit for bit. A row is formatted into a line buffer
/// the writer owns and reuses, then handed to the `BufWriter` in one call: writing a row
/// allocates nothing once the buffer has grown to the longest line.
///
/// # Example
/// ```
/// use aerobat_core::{Actuation, Diagnostics, ReferenceSample, RigidBodyState, Wrench, standard_gravity};
/// use aerobat_sim::{CsvTraceWriter, TraceRow, TraceSink};
/// use nalgebra::Vector3;
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::new(0.1, 0.0, 0.0));
/// let mut w = CsvTraceWriter::new(Vec::new())?;
/// w.record(&TraceRow::new(0.0, &x, &r, &Wrench::default(), &Actuation::default(), &Diagnostics::default()))?;
/// let text = String::from_utf8(w.into_inner()?).unwrap();
/// assert!(text.starts_with("t,x,y,z,vx,vy,vz,qw,"));
/// assert!(text.lines().nth(1).unwrap().starts_with("0,0.1,0,0,"));
/// # Ok::<(), aerobat_sim::SimError>(())
/// ```
#[derive(Debug)]
pub struct CsvTraceWriter<W: Write> {
    out: std::io::BufWriter<W>,
    /// Whether the [`INTEGRAL_COLUMNS`] follow.
    integral: bool,
    /// The line being formatted (41 numbers of at most 24 bytes, commas, newline).
    line: Vec<u8>,
}

impl<W: Write> CsvTraceWriter<W> {
    /// Wraps `writer` in a buffer and writes the header row.
    pub fn new(writer: W) -> Result<Self, SimError> {
        Self::create(writer, false)
    }

    /// Like [`CsvTraceWriter::new`], with the [`INTEGRAL_COLUMNS`] after the [`COLUMNS`].
    ///
    /// # Example
    /// ```
    /// use aerobat_sim::CsvTraceWriter;
    /// let w = CsvTraceWriter::with_integral_columns(Vec::new())?;
    /// let text = String::from_utf8(w.into_inner()?).unwrap();
    /// assert!(text.trim_end().ends_with(",thrust_scale,disturbance_x,disturbance_y,disturbance_z"));
    /// # Ok::<(), aerobat_sim::SimError>(())
    /// ```
    pub fn with_integral_columns(writer: W) -> Result<Self, SimError> {
        Self::create(writer, true)
    }

    fn create(writer: W, integral: bool) -> Result<Self, SimError> {
        let mut out = std::io::BufWriter::with_capacity(1 << 16, writer);
        write_header(&mut out, integral).map_err(|e| SimError::from_io(&e))?;
        Ok(Self {
            out,
            integral,
            line: Vec::with_capacity((COLUMN_COUNT + INTEGRAL_COLUMNS.len()) * 25 + 1),
        })
    }

    /// Flushes and returns the underlying writer.
    pub fn into_inner(self) -> Result<W, SimError> {
        self.out
            .into_inner()
            .map_err(|e| SimError::from_io(e.error()))
    }
}

fn write_header<W: Write>(out: &mut W, integral: bool) -> std::io::Result<()> {
    let extra: &[&str] = if integral { &INTEGRAL_COLUMNS } else { &[] };
    for (i, name) in COLUMNS.iter().chain(extra).enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        out.write_all(name.as_bytes())?;
    }
    out.write_all(b"\n")
}

/// Appends `v` so that `str::parse::<f64>` returns it exactly: the shortest round-trip digits
/// (Ryū), `0`/`-0` for zeros and `NaN`/`inf`/`-inf` for non-finite values. Ryū is several times
/// faster than `Display`, which matters at 41 columns per row.
fn push_f64(line: &mut Vec<u8>, v: f64) {
    if v == 0.0 {
        line.extend_from_slice(if v.is_sign_negative() { b"-0" } else { b"0" });
    } else if v.is_finite() {
        let mut buffer = ryu::Buffer::new();
        line.extend_from_slice(buffer.format_finite(v).as_bytes());
    } else if v.is_nan() {
        line.extend_from_slice(b"NaN");
    } else if v > 0.0 {
        line.extend_from_slice(b"inf");
    } else {
        line.extend_from_slice(b"-inf");
    }
}

impl<W: Write> TraceSink for CsvTraceWriter<W> {
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        let line = &mut self.line;
        line.clear();
        let columns = row.columns();
        for (i, &v) in columns.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            push_f64(line, v);
        }
        if self.integral {
            for v in integral_columns(row.integral.as_ref()) {
                line.push(b',');
                push_f64(line, v);
            }
        }
        line.push(b'\n');
        self.out.write_all(line).map_err(|e| SimError::from_io(&e))
    }

    fn finish(&mut self) -> Result<(), SimError> {
        self.out.flush().map_err(|e| SimError::from_io(&e))
    }
}
