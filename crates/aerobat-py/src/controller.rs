//! `aerobat.Controller`: any law of aerobat-control (both moving-frame laws, plain or with
//! integral action and an estimator, and the baselines), designed from a vehicle and poles
//! (the `[controller]` table of a scenario as keyword arguments), with its own state:
//! `evaluate` at t_k, then `advance(h)` moves the controller state over the hold interval with
//! the law's exact zero-order-hold update (`Controller::advance_held`), as the Rust simulator's
//! sampled-data loop does. `evaluate_batch` / `advance_batch` do the same for N independent
//! lanes (N vehicles of one vectorized environment) in parallel without the GIL.

use aerobat_control::{ControllerConfig, Law, LawVisitor};
use aerobat_core::{
    ControlError, ControlOutput, Controller as Law_, Diagnostics, IntegralReport, ReferenceOrder,
    ReferenceSample, RigidBodyState, State, Wrench,
};
use aerobat_plant::Mixer;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat};
use rayon::prelude::*;
use std::sync::Mutex;

use crate::convert::{self, Array1, Array2};
use crate::errors;
use crate::reference::{Sample, Samples, order_name};
use crate::vehicle::Vehicle;

/// One evaluation as Python sees it: the commanded wrench, the rotor forces the vehicle's mixer
/// makes of it (inside the rotor limits) and the diagnostics.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Evaluation {
    wrench: Wrench,
    rotor_forces: [f64; 4],
    saturation: f64,
    diagnostics: Diagnostics,
}

impl Evaluation {
    fn new(wrench: Wrench, diagnostics: Diagnostics, mixer: &Mixer) -> Self {
        let mix = mixer.mix(&wrench);
        Self {
            wrench,
            rotor_forces: mix.actuation.rotor_forces,
            saturation: mix.actuation.saturation,
            diagnostics,
        }
    }
}

/// Why `advance` cannot run.
#[derive(Debug, Clone, Copy)]
enum AdvanceError {
    NotEvaluated,
}

/// The inputs of a batch, read lane by lane without the GIL: times (one for all or one per
/// lane), the states as one row-major (N, 13|18) block and the samples (one for all or one per
/// lane).
pub(crate) struct BatchInput<'a> {
    times: Times<'a>,
    states: &'a [f64],
    width: usize,
    samples: LaneSamples<'a>,
}

enum Times<'a> {
    One(f64),
    Each(&'a [f64]),
}

enum LaneSamples<'a> {
    One(&'a ReferenceSample),
    Each(&'a [ReferenceSample]),
}

/// Why one lane of a batch failed.
pub(crate) enum BatchError {
    /// Its state row is not a state (message).
    State(PyErrMessage),
    /// The law failed.
    Control(ControlError),
}

/// An input error's key and message, built into a Python exception once the GIL is back.
pub(crate) struct PyErrMessage {
    key: String,
    message: String,
}

impl BatchInput<'_> {
    fn len(&self) -> usize {
        self.states.len() / self.width
    }

    /// Lane `i`'s time, state and sample, or why its inputs are not valid (inlined into the
    /// per-lane loop: the state is built in place, not returned through memory).
    #[inline(always)]
    fn lane(&self, i: usize) -> Result<(f64, RigidBodyState, &ReferenceSample), BatchError> {
        let t = match self.times {
            Times::One(t) => t,
            Times::Each(ts) => ts[i],
        };
        if !t.is_finite() {
            return Err(BatchError::State(PyErrMessage {
                key: format!("t[{i}]"),
                message: format!("{t} is not finite"),
            }));
        }
        let row = &self.states[i * self.width..(i + 1) * self.width];
        let x = convert::parse_state(row).map_err(|message| {
            BatchError::State(PyErrMessage {
                key: format!("states[{i}]"),
                message,
            })
        })?;
        let r = match self.samples {
            LaneSamples::One(r) => r,
            LaneSamples::Each(rs) => &rs[i],
        };
        Ok((t, x, r))
    }
}

/// The failure of a parallel pass over the lanes with the lowest index: the same lane whatever
/// the thread count and the order the lanes ran in.
#[derive(Default)]
struct FirstFailure(Mutex<Option<(usize, BatchError)>>);

impl FirstFailure {
    fn record(&self, i: usize, e: BatchError) {
        let mut first = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if first.as_ref().is_none_or(|(j, _)| i < *j) {
            *first = Some((i, e));
        }
    }

    fn into_result(self) -> Result<(), (usize, BatchError)> {
        match self
            .0
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
        {
            Some(failed) => Err(failed),
            None => Ok(()),
        }
    }
}

/// The type-erased law with its states: one scalar lane and the lanes of a batch.
trait Lanes: Send + Sync {
    fn reference_order(&self) -> ReferenceOrder;
    fn evaluate(
        &mut self,
        t: f64,
        x: &RigidBodyState,
        r: &ReferenceSample,
        mixer: &Mixer,
    ) -> Result<Evaluation, ControlError>;
    fn advance(&mut self, h: f64) -> Result<(), AdvanceError>;
    fn reset(&mut self);
    fn integral_report(&self) -> Option<IntegralReport>;
    fn batch_len(&self) -> Option<usize>;
    fn evaluate_batch(
        &mut self,
        inputs: &BatchInput<'_>,
        mixer: &Mixer,
        out: &mut Vec<Evaluation>,
    ) -> Result<(), (usize, BatchError)>;
    fn advance_batch(&mut self, h: f64) -> Result<(), AdvanceError>;
    fn reset_batch(&mut self);
}

/// One lane's controller state and the evaluation its next hold update holds.
type Lane<C> = (
    <C as Law_>::State,
    Option<ControlOutput<<C as Law_>::State>>,
);

struct Slots<C: Law_> {
    law: C,
    state: Option<C::State>,
    pending: Option<ControlOutput<C::State>>,
    batch: Option<Vec<Lane<C>>>,
}

impl<C> Lanes for Slots<C>
where
    C: Law_ + Send + Sync,
    C::State: Send + Sync,
    <C::State as State>::Tangent: Send + Sync,
{
    fn reference_order(&self) -> ReferenceOrder {
        self.law.reference_order()
    }

    fn evaluate(
        &mut self,
        t: f64,
        x: &RigidBodyState,
        r: &ReferenceSample,
        mixer: &Mixer,
    ) -> Result<Evaluation, ControlError> {
        let z = self
            .state
            .get_or_insert_with(|| self.law.initial_state(t, x, r));
        let out = self.law.evaluate(t, x, z, r)?;
        let evaluation = Evaluation::new(out.wrench, out.diagnostics, mixer);
        self.pending = Some(out);
        Ok(evaluation)
    }

    fn advance(&mut self, h: f64) -> Result<(), AdvanceError> {
        match (&self.state, self.pending.take()) {
            (Some(z), Some(out)) => {
                self.state = Some(self.law.advance_held(z, &out, h));
                Ok(())
            }
            _ => Err(AdvanceError::NotEvaluated),
        }
    }

    fn reset(&mut self) {
        self.state = None;
        self.pending = None;
    }

    fn integral_report(&self) -> Option<IntegralReport> {
        self.state
            .as_ref()
            .and_then(|z| self.law.integral_report(z))
    }

    fn batch_len(&self) -> Option<usize> {
        self.batch.as_ref().map(Vec::len)
    }

    fn evaluate_batch(
        &mut self,
        inputs: &BatchInput<'_>,
        mixer: &Mixer,
        out: &mut Vec<Evaluation>,
    ) -> Result<(), (usize, BatchError)> {
        let law = &self.law;
        if self.batch.is_none() {
            let failure = FirstFailure::default();
            let mut started = Vec::new();
            (0..inputs.len())
                .into_par_iter()
                .map(|i| match inputs.lane(i) {
                    Ok((t, x, r)) => Some((law.initial_state(t, &x, r), None)),
                    Err(e) => {
                        failure.record(i, e);
                        None
                    }
                })
                .collect_into_vec(&mut started);
            failure.into_result()?;
            self.batch = Some(started.into_iter().flatten().collect());
        }
        let lanes = self.batch.as_mut().expect("started above");
        // Every lane runs; a failing one keeps no command to hold.
        let failure = FirstFailure::default();
        lanes
            .par_iter_mut()
            .enumerate()
            .map(|(i, (z, pending))| {
                let evaluated = inputs
                    .lane(i)
                    .and_then(|(t, x, r)| law.evaluate(t, &x, z, r).map_err(BatchError::Control));
                match evaluated {
                    Ok(evaluated) => {
                        let evaluation =
                            Evaluation::new(evaluated.wrench, evaluated.diagnostics, mixer);
                        *pending = Some(evaluated);
                        evaluation
                    }
                    Err(e) => {
                        *pending = None;
                        failure.record(i, e);
                        Evaluation::default()
                    }
                }
            })
            .collect_into_vec(out);
        failure.into_result()
    }

    fn advance_batch(&mut self, h: f64) -> Result<(), AdvanceError> {
        let law = &self.law;
        let lanes = self.batch.as_mut().ok_or(AdvanceError::NotEvaluated)?;
        if lanes.iter().any(|(_, p)| p.is_none()) {
            return Err(AdvanceError::NotEvaluated);
        }
        lanes.par_iter_mut().for_each(|(z, pending)| {
            let out = pending.take().expect("checked above");
            *z = law.advance_held(z, &out, h);
        });
        Ok(())
    }

    fn reset_batch(&mut self) {
        self.batch = None;
    }
}

/// Boxes the concrete law (the one dispatch of `Law::visit`).
struct Boxed;

impl LawVisitor for Boxed {
    type Output = Box<dyn Lanes>;
    fn visit<C>(self, law: C) -> Box<dyn Lanes>
    where
        C: Law_ + Copy + core::fmt::Debug + Send + Sync + 'static,
        C::State: Send + Sync,
        <C::State as State>::Tangent: Send + Sync,
    {
        Box::new(Slots {
            law,
            state: None,
            pending: None,
            batch: None,
        })
    }
}

/// A control law designed for a vehicle, with its controller state.
///
/// `Controller(vehicle, law="dynamic", **options)`: `law` is a controller kind
/// ("dynamic", "quasi-static", "lee", "inertial", "euler", "mellinger", "brescianini");
/// `options` are the keys of a scenario's `[controller]` table (`position_poles`, `delta_poles`,
/// `along_poles`, `lateral_poles`, `translation_poles`, `attitude_poles`, each a list of poles
/// as numbers or `{"re": .., "im": ..}` pairs, and `estimator={"kind": .., "poles": [..]}`),
/// with the same defaults.
#[pyclass(module = "aerobat")]
pub struct Controller {
    lanes: Box<dyn Lanes>,
    law: Law,
    mixer: Mixer,
    vehicle: Vehicle,
    poles: Vec<(&'static str, Vec<aerobat_control::Pole>)>,
}

impl Controller {
    /// Designs the law `kind` of `config` for `vehicle`.
    pub(crate) fn from_config(vehicle: &Vehicle, config: &ControllerConfig) -> PyResult<Self> {
        let built = config
            .build(config.kind, vehicle.rigid_body())
            .map_err(|e| {
                errors::raise(
                    "InputError",
                    e.to_string(),
                    &[("key", errors::Attr::Str(e.key.to_owned()))],
                )
            })?;
        Ok(Self {
            lanes: built.law.visit(Boxed),
            law: built.law,
            mixer: vehicle.params.mixer().clone(),
            vehicle: vehicle.clone(),
            poles: built.poles,
        })
    }
}

fn finite_hold(h: f64) -> PyResult<f64> {
    if h.is_finite() && h > 0.0 {
        Ok(h)
    } else {
        Err(errors::input(
            "h",
            format!("the hold interval must be positive and finite, got {h}"),
        ))
    }
}

fn not_evaluated(batch: bool) -> PyErr {
    let (advance, evaluate) = if batch {
        ("advance_batch", "evaluate_batch")
    } else {
        ("advance", "evaluate")
    };
    errors::raise(
        "ControlError",
        format!("{advance} needs an evaluation to hold: call {evaluate} first"),
        &[],
    )
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (vehicle, law="dynamic", **options))]
    fn new(
        py: Python<'_>,
        vehicle: &Vehicle,
        law: &str,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let table = match options {
            Some(d) => d.copy()?,
            None => PyDict::new(py),
        };
        if table.contains("kind")? {
            return Err(errors::input("kind", "give the law as `law`, not `kind`"));
        }
        table.set_item("kind", law)?;
        let config: ControllerConfig = pythonize::depythonize(table.as_any()).map_err(|e| {
            let message = e.to_string();
            let key = unknown_field(&message).unwrap_or("options").to_owned();
            errors::input(&key, message)
        })?;
        Self::from_config(vehicle, &config)
    }

    /// The law's name (e.g. "dynamic").
    #[getter]
    fn law(&self) -> &'static str {
        self.law.kind().name()
    }

    /// True for the laws with integral and estimator states.
    #[getter]
    fn has_integral_states(&self) -> bool {
        self.law.has_integral_states()
    }

    /// The reference order the law reads ("snap" or "full").
    #[getter]
    fn reference_order(&self) -> &'static str {
        order_name(self.lanes.reference_order())
    }

    /// The vehicle the law was designed for.
    #[getter]
    fn vehicle(&self) -> Vehicle {
        self.vehicle.clone()
    }

    /// The pole lists the law was designed from: {name: [pole, ...]} (a pair as complex).
    #[getter]
    fn poles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, poles) in &self.poles {
            let values: Vec<num_complex_like::Pole> =
                poles.iter().map(|p| num_complex_like::Pole(*p)).collect();
            d.set_item(*name, values)?;
        }
        Ok(d)
    }

    /// What the diagnostics' singularity_margin measures for this law.
    #[getter]
    fn singularity_margin_meaning(&self) -> &'static str {
        self.law.singularity_margin_meaning()
    }

    /// Evaluates the law at time `t` (s) on `state` (13 or 18 entries) and `sample` (a
    /// reference `Sample`); the first call after construction or `reset()` starts the
    /// controller state from the law's initial state there. Returns a `Command`; raises
    /// `SingularConfigurationError` on a singular configuration, `InputError` on a bad input.
    fn evaluate(&mut self, t: f64, state: Array1<'_>, sample: &Sample) -> PyResult<Command> {
        let t = convert::finite("t", t)?;
        let x = convert::state("state", &state)?;
        let evaluation = self
            .lanes
            .evaluate(t, &x, &sample.inner, &self.mixer)
            .map_err(|e| errors::control(&e, None))?;
        Ok(Command { evaluation })
    }

    /// Advances the controller state over the hold interval `h` (s) with the command of the
    /// last `evaluate` held: the law's exact zero-order-hold update.
    fn advance(&mut self, h: f64) -> PyResult<()> {
        let h = finite_hold(h)?;
        self.lanes
            .advance(h)
            .map_err(|AdvanceError::NotEvaluated| not_evaluated(false))
    }

    /// Forgets the controller state: the next `evaluate` starts afresh.
    fn reset(&mut self) {
        self.lanes.reset();
    }

    /// The integral and estimator states ({"position_integral", "twist_integral",
    /// "thrust_scale", "disturbance_world"}) of a law that has them, else None.
    #[getter]
    fn integral_state<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(r) = self.lanes.integral_report() else {
            return Ok(None);
        };
        Ok(Some(errors::dict(
            py,
            &[
                (
                    "position_integral",
                    convert::vec3(py, &r.position_integral).into_any(),
                ),
                (
                    "twist_integral",
                    PyFloat::new(py, r.twist_integral).into_any(),
                ),
                ("thrust_scale", PyFloat::new(py, r.thrust_scale).into_any()),
                (
                    "disturbance_world",
                    convert::vec3(py, &r.disturbance_world).into_any(),
                ),
            ],
        )?))
    }

    /// Evaluates N lanes at once, in parallel without the GIL: `t` a number or (N,) array,
    /// `states` (N, 13) or (N, 18), `samples` a `Samples` of length N or one `Sample` for every
    /// lane. Each lane has its own controller state, started on the first call after
    /// construction or `reset_batch()` (N may not change in between). Returns a `CommandBatch`.
    /// Every lane is evaluated; if any fails, the one with the lowest index raises (with its
    /// `index`), and a failed lane has no command for `advance_batch` to hold.
    fn evaluate_batch(
        &mut self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        states: Array2<'_>,
        samples: &Bound<'_, PyAny>,
    ) -> PyResult<CommandBatch> {
        let view = states.as_array();
        let (n, width) = (view.nrows(), view.ncols());
        if width != 13 && width != 18 {
            return Err(errors::input(
                "states",
                format!("states have shape (N, 13) or (N, 18), got ({n}, {width})"),
            ));
        }
        if let Some(m) = self.lanes.batch_len()
            && m != n
        {
            return Err(errors::input(
                "states",
                format!("this batch has {m} lanes, got {n} states; call reset_batch() to change N"),
            ));
        }
        let times_array: Option<Array1<'_>> = match t.extract::<f64>() {
            Ok(_) => None,
            Err(_) => Some(t.extract()?),
        };
        let times_view = times_array.as_ref().map(|a| a.as_array());
        let times_gathered;
        let times = match &times_view {
            None => Times::One(convert::finite("t", t.extract::<f64>()?)?),
            Some(v) => {
                if v.len() != n {
                    return Err(errors::input(
                        "t",
                        format!("expected {n} entries, got {}", v.len()),
                    ));
                }
                Times::Each(match v.as_slice() {
                    Some(ts) => ts,
                    None => {
                        times_gathered = v.iter().copied().collect::<Vec<_>>();
                        &times_gathered
                    }
                })
            }
        };
        let many = samples.cast::<Samples>().ok();
        let one = samples.cast::<Sample>().ok();
        let lanes_samples = match (&many, &one) {
            (Some(s), _) => {
                let s = &s.get().inner;
                if s.len() != n {
                    return Err(errors::input(
                        "samples",
                        format!("expected {n} samples, got {}", s.len()),
                    ));
                }
                LaneSamples::Each(s.as_slice())
            }
            (None, Some(s)) => LaneSamples::One(&s.get().inner),
            (None, None) => return Err(errors::input("samples", "expected a Samples or a Sample")),
        };
        // A C-contiguous array is read in place; any other layout is gathered once.
        let states_gathered;
        let states = match view.as_slice() {
            Some(s) => s,
            None => {
                states_gathered = view.iter().copied().collect::<Vec<_>>();
                &states_gathered
            }
        };
        let inputs = BatchInput {
            times,
            states,
            width,
            samples: lanes_samples,
        };
        let mut out = Vec::new();
        let lanes = &mut self.lanes;
        let mixer = &self.mixer;
        py.detach(|| crate::pool::install(|| lanes.evaluate_batch(&inputs, mixer, &mut out)))
            .map_err(|(i, e)| match e {
                BatchError::Control(e) => errors::control(&e, Some(i)),
                BatchError::State(m) => errors::input(&m.key, m.message),
            })?;
        Ok(CommandBatch { evaluations: out })
    }

    /// Advances every lane of the batch over the hold interval `h` (s), without the GIL.
    fn advance_batch(&mut self, py: Python<'_>, h: f64) -> PyResult<()> {
        let h = finite_hold(h)?;
        let lanes = &mut self.lanes;
        py.detach(|| crate::pool::install(|| lanes.advance_batch(h)))
            .map_err(|AdvanceError::NotEvaluated| not_evaluated(true))
    }

    /// Forgets the batch's controller states.
    fn reset_batch(&mut self) {
        self.lanes.reset_batch();
    }

    fn __repr__(&self) -> String {
        format!("Controller(law={:?}, poles={:?})", self.law(), self.poles)
    }
}

/// The field serde names in an "unknown field `x`" message.
fn unknown_field(message: &str) -> Option<&str> {
    let rest = message.split("unknown field `").nth(1)?;
    rest.split('`').next()
}

mod num_complex_like {
    //! A pole as Python sees it: a float, or a complex number for a conjugate pair.
    use pyo3::prelude::*;
    use pyo3::types::PyComplex;

    pub(super) struct Pole(pub(super) aerobat_control::Pole);

    impl<'py> IntoPyObject<'py> for Pole {
        type Target = PyAny;
        type Output = Bound<'py, PyAny>;
        type Error = PyErr;
        fn into_pyobject(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            Ok(match self.0 {
                aerobat_control::Pole::Real(p) => p.into_pyobject(py)?.into_any(),
                aerobat_control::Pole::ConjugatePair { re, im } => {
                    PyComplex::from_doubles(py, re, im).into_any()
                }
            })
        }
    }
}

/// A controller's command: thrust f (N), body torque τ (N·m), the rotor forces F₁..F₄ (N) the
/// vehicle's allocation makes of them (clipped to the rotor limits by the saturation policy,
/// `saturation` the largest violation, 0 when none) and the law's diagnostics.
#[pyclass(module = "aerobat", frozen)]
pub struct Command {
    evaluation: Evaluation,
}

fn diagnostics_dict<'py>(py: Python<'py>, d: &Diagnostics) -> PyResult<Bound<'py, PyDict>> {
    errors::dict(
        py,
        &[
            ("tilt_angle", PyFloat::new(py, d.tilt_angle).into_any()),
            ("twist_angle", PyFloat::new(py, d.twist_angle).into_any()),
            (
                "thrust_axis_alignment",
                PyFloat::new(py, d.thrust_axis_alignment).into_any(),
            ),
            (
                "free_fall_margin",
                PyFloat::new(py, d.free_fall_margin).into_any(),
            ),
            (
                "singularity_margin",
                PyFloat::new(py, d.singularity_margin).into_any(),
            ),
            (
                "position_error_reference",
                convert::vec3(py, &d.position_error_reference).into_any(),
            ),
        ],
    )
}

#[pymethods]
impl Command {
    /// Commanded thrust f, N.
    #[getter]
    fn thrust(&self) -> f64 {
        self.evaluation.wrench.thrust
    }
    /// Commanded body torque τ, N·m, (3,).
    #[getter]
    fn torque_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::vec3(py, &self.evaluation.wrench.torque_body)
    }
    /// Rotor forces F₁..F₄, N, (4,).
    #[getter]
    fn rotor_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.evaluation.rotor_forces)
    }
    /// The largest rotor-limit violation of the unconstrained allocation, N (0 when none).
    #[getter]
    fn saturation(&self) -> f64 {
        self.evaluation.saturation
    }
    /// {"tilt_angle", "twist_angle", "thrust_axis_alignment", "free_fall_margin",
    /// "singularity_margin", "position_error_reference"}.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        diagnostics_dict(py, &self.evaluation.diagnostics)
    }

    fn __repr__(&self) -> String {
        let w = &self.evaluation.wrench;
        format!(
            "Command(thrust={}, torque_body=[{}, {}, {}])",
            w.thrust, w.torque_body.x, w.torque_body.y, w.torque_body.z
        )
    }
}

/// The commands of a batch: the fields of `Command` with a leading axis of length N, and each
/// diagnostic as an array.
#[pyclass(module = "aerobat", frozen)]
pub struct CommandBatch {
    evaluations: Vec<Evaluation>,
}

impl CommandBatch {
    fn column<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&Evaluation) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.evaluations.iter().map(f))
    }
}

#[pymethods]
impl CommandBatch {
    fn __len__(&self) -> usize {
        self.evaluations.len()
    }
    /// Thrust, N, (N,).
    #[getter]
    fn thrust<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |e| e.wrench.thrust)
    }
    /// Body torque, N·m, (N, 3).
    #[getter]
    fn torque_body<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let rows: Vec<[f64; 3]> = self
            .evaluations
            .iter()
            .map(|e| e.wrench.torque_body.into())
            .collect();
        convert::rows(py, &rows)
    }
    /// Rotor forces, N, (N, 4).
    #[getter]
    fn rotor_forces<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let rows: Vec<[f64; 4]> = self.evaluations.iter().map(|e| e.rotor_forces).collect();
        convert::rows(py, &rows)
    }
    /// Saturation, N, (N,).
    #[getter]
    fn saturation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |e| e.saturation)
    }
    /// The diagnostics as arrays: {name: (N,) or (N, 3)}.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = |f: fn(&Diagnostics) -> f64| self.column(py, move |e| f(&e.diagnostics)).into_any();
        let errors_rows: Vec<[f64; 3]> = self
            .evaluations
            .iter()
            .map(|e| e.diagnostics.position_error_reference.into())
            .collect();
        errors::dict(
            py,
            &[
                ("tilt_angle", d(|x| x.tilt_angle)),
                ("twist_angle", d(|x| x.twist_angle)),
                ("thrust_axis_alignment", d(|x| x.thrust_axis_alignment)),
                ("free_fall_margin", d(|x| x.free_fall_margin)),
                ("singularity_margin", d(|x| x.singularity_margin)),
                (
                    "position_error_reference",
                    convert::rows(py, &errors_rows).into_any(),
                ),
            ],
        )
    }
}
