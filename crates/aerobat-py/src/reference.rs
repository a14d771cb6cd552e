//! References from Python: `Trajectory` (the position primitives and minimum snap through
//! waypoints), `Yaw` (ψ(t) with ψ̇ … ψ⁽⁴⁾), `Heading` (velocity, fixed, minimal rotation, or a yaw
//! trajectory), `Reference` (a trajectory with its heading, `sample(t)` vectorized over an array
//! of times), and the reference samples `Sample` / `Samples` the controllers read, also built
//! from one instant's flat outputs (`Sample.from_flat_outputs`, what a peer simulator hands its
//! controller).

use std::sync::Arc;

use aerobat_core::{Reference as _, ReferenceError, ReferenceOrder, ReferenceSample};
use aerobat_flat::{
    BarrelRoll, Circle, FigureEight, FlatOutputs, FlatReference, Heading as FlatHeading, Hover,
    Line, MinSnap, PaperCycloid, PositionTrajectory, TimeAllocation, Waypoint, YawReference,
    YawTrajectory,
};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyFloat;

use crate::convert::{self, Array1, Array2};
use crate::errors;

type SharedTrajectory = Arc<dyn PositionTrajectory + Send + Sync>;

/// A position trajectory with exact derivatives to order 6 (world coordinates, SI units).
#[pyclass(module = "aerobat", frozen)]
#[derive(Clone)]
pub struct Trajectory {
    pub(crate) inner: SharedTrajectory,
    description: String,
}

impl Trajectory {
    fn wrap(t: impl PositionTrajectory + Send + Sync + 'static, description: String) -> Self {
        Self {
            inner: Arc::new(t),
            description,
        }
    }
}

#[pymethods]
impl Trajectory {
    /// Hovering at `position` (m).
    #[staticmethod]
    fn hover(position: Array1<'_>) -> PyResult<Self> {
        let p = convert::vector3("position", &position)?;
        Ok(Self::wrap(
            Hover::new(p),
            format!("hover at {:?}", p.as_slice()),
        ))
    }

    /// A C⁶ rest-to-rest line from `start` to `end` (m) starting at `t_start` lasting
    /// `duration` (s).
    #[staticmethod]
    #[pyo3(signature = (start, end, duration, t_start=0.0))]
    fn line(start: Array1<'_>, end: Array1<'_>, duration: f64, t_start: f64) -> PyResult<Self> {
        let (a, b) = (
            convert::vector3("start", &start)?,
            convert::vector3("end", &end)?,
        );
        let line = Line::new(a, b, t_start, duration).map_err(errors::plan)?;
        Ok(Self::wrap(line, format!("line over {duration} s")))
    }

    /// A circle about `center` (m) of `radius` (m) at constant `speed` (m/s) in the plane with
    /// unit normal `normal` (default vertical: a horizontal circle).
    #[staticmethod]
    #[pyo3(signature = (center, radius, speed, normal=None))]
    fn circle(
        center: Array1<'_>,
        radius: f64,
        speed: f64,
        normal: Option<Array1<'_>>,
    ) -> PyResult<Self> {
        let c = convert::vector3("center", &center)?;
        let circle = match normal {
            None => Circle::horizontal(c, radius, speed),
            Some(n) => Circle::new(c, convert::vector3("normal", &n)?, radius, speed),
        }
        .map_err(errors::plan)?;
        Ok(Self::wrap(
            circle,
            format!("circle of radius {radius} m at {speed} m/s"),
        ))
    }

    /// A vertical loop in the x–z plane about `center` (m), starting at the bottom moving +x,
    /// with centripetal acceleration `centripetal_acceleration` (m/s²; default 2g).
    #[staticmethod]
    #[pyo3(signature = (center=None, radius=1.5, centripetal_acceleration=2.0 * aerobat_core::STANDARD_GRAVITY))]
    fn vertical_loop(
        center: Option<Array1<'_>>,
        radius: f64,
        centripetal_acceleration: f64,
    ) -> PyResult<Self> {
        let c = match center {
            Some(c) => convert::vector3("center", &c)?,
            None => Vector3::new(0.0, 0.0, 2.0),
        };
        let circle =
            Circle::vertical_loop(c, radius, centripetal_acceleration).map_err(errors::plan)?;
        Ok(Self::wrap(
            circle,
            format!("vertical loop of radius {radius} m"),
        ))
    }

    /// The barrel roll of the crate docs (a helix about x at 2g, 3 m/s forward).
    #[staticmethod]
    fn barrel_roll() -> Self {
        Self::wrap(BarrelRoll::default(), "barrel roll".into())
    }

    /// A figure-eight (lemniscate of Gerono) about `center` (m).
    #[staticmethod]
    #[pyo3(signature = (center=None, half_width=2.0, period=8.0))]
    fn figure_eight(center: Option<Array1<'_>>, half_width: f64, period: f64) -> PyResult<Self> {
        let c = match center {
            Some(c) => convert::vector3("center", &c)?,
            None => Vector3::new(0.0, 0.0, 1.0),
        };
        let eight = FigureEight::new(c, half_width, period).map_err(errors::plan)?;
        Ok(Self::wrap(
            eight,
            format!("figure-eight, period {period} s"),
        ))
    }

    /// The paper's §5 trajectory (the curtate cycloid with its climb).
    #[staticmethod]
    fn paper() -> Self {
        Self::wrap(PaperCycloid::default(), "paper cycloid".into())
    }

    /// Minimum snap through `waypoints` (N, 3), m: with `durations` (N − 1 segment times, s),
    /// or times from `max_speed` (m/s) and `max_acceleration` (m/s²); `closed` returns to the
    /// first waypoint (then N durations); starts at `start_time` (s).
    #[staticmethod]
    #[pyo3(signature = (waypoints, durations=None, max_speed=None, max_acceleration=None, closed=false, start_time=0.0))]
    fn min_snap(
        waypoints: Array2<'_>,
        durations: Option<Array1<'_>>,
        max_speed: Option<f64>,
        max_acceleration: Option<f64>,
        closed: bool,
        start_time: f64,
    ) -> PyResult<Self> {
        let w = waypoints.as_array();
        if w.shape()[1] != 3 {
            return Err(errors::input(
                "waypoints",
                format!("expected shape (N, 3), got {:?}", w.shape()),
            ));
        }
        let points: Vec<Waypoint> = w
            .rows()
            .into_iter()
            .map(|r| Waypoint::new(Vector3::new(r[0], r[1], r[2])))
            .collect();
        convert::check_finite("waypoints", &w.iter().copied().collect::<Vec<_>>())?;
        let allocation = match (durations, max_speed, max_acceleration) {
            (Some(d), None, None) => {
                TimeAllocation::Durations(convert::finite_vec("durations", &d, None)?)
            }
            (None, Some(v), Some(a)) => TimeAllocation::Limits {
                max_speed: v,
                max_acceleration: a,
            },
            _ => {
                return Err(errors::input(
                    "durations",
                    "give either durations or both max_speed and max_acceleration",
                ));
            }
        };
        let mut problem = MinSnap::new(points, allocation).with_start_time(start_time);
        if closed {
            problem = problem.closed();
        }
        let plan = problem.plan().map_err(errors::plan)?;
        Ok(Self::wrap(
            plan,
            format!("minimum snap through {} waypoints", w.shape()[0]),
        ))
    }

    /// r, ṙ, …, r⁽⁶⁾ at `t`, (7, 3).
    fn position_jet<'py>(&self, py: Python<'py>, t: f64) -> Bound<'py, PyArray2<f64>> {
        let jet = self.inner.position_jet(t);
        let rows: Vec<[f64; 3]> = jet.iter().map(|v| [v.x, v.y, v.z]).collect();
        convert::rows(py, &rows)
    }

    /// The planned span (start, end), s.
    #[getter]
    fn time_span(&self) -> (f64, f64) {
        self.inner.time_span()
    }

    fn __repr__(&self) -> String {
        format!("Trajectory({})", self.description)
    }
}

/// A yaw trajectory ψ(t) with exact derivatives to order 4 (rad, rad/s, …).
#[pyclass(module = "aerobat", frozen)]
#[derive(Clone, Copy)]
pub struct Yaw {
    pub(crate) inner: YawTrajectory,
}

#[pymethods]
impl Yaw {
    /// ψ = `yaw`.
    #[staticmethod]
    fn constant(yaw: f64) -> PyResult<Self> {
        Ok(Self {
            inner: YawTrajectory::constant(yaw).map_err(errors::plan)?,
        })
    }

    /// ψ = `yaw_at_zero` + `rate`·t.
    #[staticmethod]
    fn rate(yaw_at_zero: f64, rate: f64) -> PyResult<Self> {
        Ok(Self {
            inner: YawTrajectory::rate(yaw_at_zero, rate).map_err(errors::plan)?,
        })
    }

    /// ψ = `mean` + `amplitude`·sin(`angular_frequency`·t + `phase`).
    #[staticmethod]
    #[pyo3(signature = (mean, amplitude, angular_frequency, phase=0.0))]
    fn sinusoid(mean: f64, amplitude: f64, angular_frequency: f64, phase: f64) -> PyResult<Self> {
        Ok(Self {
            inner: YawTrajectory::sinusoid(mean, amplitude, angular_frequency, phase)
                .map_err(errors::plan)?,
        })
    }

    /// A C⁴ turn from `start_yaw` to `end_yaw` beginning at `start` lasting `duration` (s).
    #[staticmethod]
    fn rest_to_rest(start_yaw: f64, end_yaw: f64, start: f64, duration: f64) -> PyResult<Self> {
        Ok(Self {
            inner: YawTrajectory::rest_to_rest(start_yaw, end_yaw, start, duration)
                .map_err(errors::plan)?,
        })
    }

    /// ψ, ψ̇, ψ̈, ψ⁽³⁾, ψ⁽⁴⁾ at `t`, (5,).
    fn jet<'py>(&self, py: Python<'py>, t: f64) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.yaw_jet(t))
    }

    fn __repr__(&self) -> String {
        format!("Yaw({:?})", self.inner)
    }
}

#[derive(Clone, Copy)]
enum HeadingKind {
    Flat(FlatHeading),
    Yaw(YawTrajectory),
}

/// How the reference attitude's heading is chosen around the thrust axis.
#[pyclass(module = "aerobat", frozen)]
#[derive(Clone, Copy)]
pub struct Heading {
    kind: HeadingKind,
}

#[pymethods]
impl Heading {
    /// ē_x along the velocity (the paper's choice; undefined at rest).
    #[staticmethod]
    fn velocity() -> Self {
        Self {
            kind: HeadingKind::Flat(FlatHeading::Velocity),
        }
    }

    /// ē_x along the projection of a fixed world `direction`.
    #[staticmethod]
    fn fixed(direction: Array1<'_>) -> PyResult<Self> {
        Ok(Self {
            kind: HeadingKind::Flat(FlatHeading::Fixed {
                direction_world: convert::vector3("direction", &direction)?,
            }),
        })
    }

    /// Parallel transport of the heading along the thrust axis, starting along
    /// `initial_direction` (default +x).
    #[staticmethod]
    #[pyo3(signature = (initial_direction=None))]
    fn minimal_rotation(initial_direction: Option<Array1<'_>>) -> PyResult<Self> {
        let d = match initial_direction {
            Some(d) => convert::vector3("initial_direction", &d)?,
            None => Vector3::x(),
        };
        Ok(Self {
            kind: HeadingKind::Flat(FlatHeading::MinimalRotation {
                initial_direction_world: d,
                span: None,
            }),
        })
    }

    /// The heading of a yaw trajectory: ē_x in the plane of ē_z and (cos ψ, sin ψ, 0).
    #[staticmethod]
    fn yaw(yaw: &Yaw) -> Self {
        Self {
            kind: HeadingKind::Yaw(yaw.inner),
        }
    }

    fn __repr__(&self) -> String {
        match self.kind {
            HeadingKind::Flat(h) => format!("Heading.{}", h.name().replace('-', "_")),
            HeadingKind::Yaw(y) => format!("Heading.yaw({y:?})"),
        }
    }
}

enum Inner {
    Flat(FlatReference<SharedTrajectory>),
    Yaw(YawReference<SharedTrajectory>),
}

impl Inner {
    fn sample_into(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        match self {
            Self::Flat(r) => r.sample_into(t, order, out),
            Self::Yaw(r) => r.sample_into(t, order, out),
        }
    }
}

/// Parses a reference order name.
pub(crate) fn order_from_name(name: &str) -> PyResult<ReferenceOrder> {
    match name {
        "full" => Ok(ReferenceOrder::Full),
        "snap" => Ok(ReferenceOrder::Snap),
        other => Err(errors::input(
            "order",
            format!("unknown order `{other}`; allowed: full, snap"),
        )),
    }
}

pub(crate) fn order_name(order: ReferenceOrder) -> &'static str {
    match order {
        ReferenceOrder::Full => "full",
        ReferenceOrder::Snap => "snap",
    }
}

/// A reference: a position trajectory with its heading, in gravity `gravity` (m/s², world).
#[pyclass(module = "aerobat", frozen)]
pub struct Reference {
    inner: Arc<Inner>,
}

#[pymethods]
impl Reference {
    #[new]
    #[pyo3(signature = (trajectory, heading=None, gravity=None))]
    fn new(
        trajectory: &Trajectory,
        heading: Option<&Heading>,
        gravity: Option<Array1<'_>>,
    ) -> PyResult<Self> {
        let g = match gravity {
            Some(g) => convert::vector3("gravity", &g)?,
            None => aerobat_core::standard_gravity(),
        };
        let heading = heading.map_or(HeadingKind::Flat(FlatHeading::Velocity), |h| h.kind);
        let traj = trajectory.inner.clone();
        let inner = match heading {
            HeadingKind::Flat(h) => {
                Inner::Flat(FlatReference::new(traj, h, g).map_err(errors::plan)?)
            }
            HeadingKind::Yaw(y) => Inner::Yaw(YawReference::new(traj, y, g).map_err(errors::plan)?),
        };
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// The reference sample at `t`: a `Sample` for a number, a `Samples` for an array of times
    /// (sampled without the GIL). `order` "full" (r⁽⁶⁾, every law) or "snap" (r⁽⁴⁾).
    #[pyo3(signature = (t, order="full"))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        order: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let order = order_from_name(order)?;
        if t.is_instance_of::<PyFloat>() || t.extract::<i64>().is_ok() {
            let t: f64 = t.extract()?;
            let mut out = ReferenceSample::zeroed();
            self.inner
                .sample_into(t, order, &mut out)
                .map_err(|e| errors::reference(&e))?;
            return Ok(Bound::new(py, Sample { inner: out })?.into_any());
        }
        let times: Array1<'py> = t.extract()?;
        let times: Vec<f64> = times.as_array().iter().copied().collect();
        let inner = self.inner.clone();
        let samples = py.detach(move || -> Result<Vec<ReferenceSample>, ReferenceError> {
            let mut out = vec![ReferenceSample::zeroed(); times.len()];
            for (s, &t) in out.iter_mut().zip(&times) {
                inner.sample_into(t, order, s)?;
            }
            Ok(out)
        });
        let samples = samples.map_err(|e| errors::reference(&e))?;
        Ok(Bound::new(py, Samples { inner: samples })?.into_any())
    }
}

/// One reference sample: the reference position and its derivatives, attitude R_R, angular
/// velocity ω̄_R (reference coordinates) and its derivatives, and the nominal specific thrust.
#[pyclass(module = "aerobat", frozen)]
#[derive(Clone)]
pub struct Sample {
    pub(crate) inner: ReferenceSample,
}

fn jet_rows(s: &ReferenceSample) -> Vec<[f64; 3]> {
    s.position_derivatives
        .iter()
        .map(|v| [v.x, v.y, v.z])
        .collect()
}

#[pymethods]
impl Sample {
    /// The sample of one instant's flat outputs: `position_derivatives` (5, 3) r..r⁽⁴⁾ with
    /// `yaw_derivatives` (3,) ψ, ψ̇, ψ̈ (a "snap" sample), or (7, 3) with (5,) (a "full" one);
    /// the heading is ē_x in the plane of ē_z and (cos ψ, sin ψ, 0).
    #[staticmethod]
    #[pyo3(signature = (t, position_derivatives, yaw_derivatives, gravity=None))]
    fn from_flat_outputs(
        t: f64,
        position_derivatives: Array2<'_>,
        yaw_derivatives: Array1<'_>,
        gravity: Option<Array1<'_>>,
    ) -> PyResult<Self> {
        let g = match gravity {
            Some(g) => convert::vector3("gravity", &g)?,
            None => aerobat_core::standard_gravity(),
        };
        let p = position_derivatives.as_array();
        let yaw = convert::finite_vec("yaw_derivatives", &yaw_derivatives, None)?;
        let (rows, order) = match (p.shape(), yaw.len()) {
            ([5, 3], 3) => (5, ReferenceOrder::Snap),
            ([7, 3], 5) => (7, ReferenceOrder::Full),
            (shape, n) => {
                return Err(errors::input(
                    "position_derivatives",
                    format!(
                        "expected (5, 3) with 3 yaw derivatives (snap) or (7, 3) with 5 (full), got {shape:?} with {n}"
                    ),
                ));
            }
        };
        let mut position = [Vector3::zeros(); 7];
        for (i, v) in position.iter_mut().enumerate().take(rows) {
            *v = Vector3::new(p[[i, 0]], p[[i, 1]], p[[i, 2]]);
        }
        let mut yaw_derivatives = [0.0; 5];
        yaw_derivatives[..yaw.len()].copy_from_slice(&yaw);
        let outputs = FlatOutputs {
            t,
            position_derivatives: position,
            yaw_derivatives,
            order,
        };
        let inner = outputs.to_sample(&g).map_err(|e| errors::reference(&e))?;
        Ok(Self { inner })
    }

    /// Time, s.
    #[getter]
    fn t(&self) -> f64 {
        self.inner.t
    }
    /// r_R, m.
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vec3(py, self.inner.position())
    }
    /// ṙ_R, m/s.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vec3(py, self.inner.velocity())
    }
    /// r̈_R, m/s².
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vec3(py, self.inner.acceleration())
    }
    /// r_R, ṙ_R, …, r_R⁽⁶⁾, (7, 3) (entries above the order are zero).
    #[getter]
    fn position_derivatives<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::rows(py, &jet_rows(&self.inner))
    }
    /// R_R (columns ē_x, ē_y, ē_z in world coordinates), (3, 3).
    #[getter]
    fn world_from_reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::mat3(py, self.inner.world_from_reference.matrix())
    }
    /// ω̄_R and its derivatives in reference coordinates, (4, 3).
    #[getter]
    fn omega_derivatives<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 3]> = self
            .inner
            .omega_derivatives
            .iter()
            .map(|v| [v.x, v.y, v.z])
            .collect();
        convert::rows(py, &rows)
    }
    /// ‖r̈_R − g‖ and its first two derivatives, (3,).
    #[getter]
    fn specific_thrust<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.specific_thrust)
    }
    /// "full" or "snap".
    #[getter]
    fn order(&self) -> &'static str {
        order_name(self.inner.order)
    }

    fn __repr__(&self) -> String {
        let p = self.inner.position();
        format!(
            "Sample(t={}, position=[{}, {}, {}], order={})",
            self.inner.t,
            p.x,
            p.y,
            p.z,
            self.order()
        )
    }
}

/// N reference samples (from `Reference.sample` over an array of times); the same fields as
/// `Sample` with a leading axis of length N; `samples[i]` is one `Sample`.
#[pyclass(module = "aerobat", frozen)]
pub struct Samples {
    pub(crate) inner: Vec<ReferenceSample>,
}

fn stack3<'py>(
    py: Python<'py>,
    n: usize,
    k: usize,
    f: impl Fn(usize, usize) -> Vector3<f64>,
) -> Bound<'py, PyArray3<f64>> {
    let mut flat = Vec::with_capacity(n * k * 3);
    for i in 0..n {
        for j in 0..k {
            flat.extend_from_slice(f(i, j).as_slice());
        }
    }
    PyArray1::from_vec(py, flat)
        .reshape([n, k, 3])
        .expect("n × k × 3 entries")
}

#[pymethods]
impl Samples {
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __getitem__(&self, index: isize) -> PyResult<Sample> {
        let n = self.inner.len() as isize;
        let i = if index < 0 { index + n } else { index };
        if !(0..n).contains(&i) {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "sample index {index} out of range for {n} samples"
            )));
        }
        Ok(Sample {
            inner: self.inner[i as usize],
        })
    }

    /// Times, s, (N,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.iter().map(|s| s.t))
    }
    /// r_R, (N, 3).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::rows(
            py,
            &self
                .inner
                .iter()
                .map(|s| (*s.position()).into())
                .collect::<Vec<[f64; 3]>>(),
        )
    }
    /// ṙ_R, (N, 3).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::rows(
            py,
            &self
                .inner
                .iter()
                .map(|s| (*s.velocity()).into())
                .collect::<Vec<[f64; 3]>>(),
        )
    }
    /// r̈_R, (N, 3).
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::rows(
            py,
            &self
                .inner
                .iter()
                .map(|s| (*s.acceleration()).into())
                .collect::<Vec<[f64; 3]>>(),
        )
    }
    /// r_R..r_R⁽⁶⁾, (N, 7, 3).
    #[getter]
    fn position_derivatives<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        stack3(py, self.inner.len(), 7, |i, k| {
            self.inner[i].position_derivatives[k]
        })
    }
    /// R_R, (N, 3, 3).
    #[getter]
    fn world_from_reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        // Row k of R_R for sample i.
        stack3(py, self.inner.len(), 3, |i, k| {
            self.inner[i]
                .world_from_reference
                .matrix()
                .row(k)
                .transpose()
        })
    }
    /// ω̄_R and its derivatives, (N, 4, 3).
    #[getter]
    fn omega_derivatives<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        stack3(py, self.inner.len(), 4, |i, k| {
            self.inner[i].omega_derivatives[k]
        })
    }
    /// ‖r̈_R − g‖ and its first two derivatives, (N, 3).
    #[getter]
    fn specific_thrust<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::rows(
            py,
            &self
                .inner
                .iter()
                .map(|s| s.specific_thrust)
                .collect::<Vec<_>>(),
        )
    }

    fn __repr__(&self) -> String {
        format!("Samples(len={})", self.inner.len())
    }
}
