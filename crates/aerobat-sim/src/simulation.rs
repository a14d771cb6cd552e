//! The closed loop: a [`Simulation`] owns a plant, a controller, a reference, the initial state
//! and a validated [`SimConfig`], and runs them in one of two modes.
//!
//! **Continuous-time feedback** (`control_period = None`): the plant state x and the controller
//! state z advance together as the one state (x, z); at every RK stage the simulator samples the
//! reference, evaluates the controller on the rigid-body state of `plant.output(t, x)` and takes ẋ from
//! `plant.derivative` with the commanded wrench and ż from the controller. The row at t_k uses
//! the evaluation of the first stage of the step from t_k (no extra controller call), the final
//! row one extra evaluation.
//!
//! **Sampled-data feedback** (zero-order hold, update first, then integrate — Drake's
//! semantics): at each control instant t_j = t0 + j·T the controller is evaluated once on the
//! (optionally noisy) measurement, the command enters a delay line of `command_delay_periods`
//! periods (pre-filled with the command of the initial, noise-free evaluation) and the command
//! leaving it is held until t_{j+1}, while the plant is integrated in steps of dt. The
//! controller state advances by `controller.advance_held(z, output, T)` (exact for chains of
//! integrators that override it). Between control instants rows carry the held wrench and the
//! diagnostics of the last evaluation.
//!
//! The reference is sampled to the controller's [`Controller::reference_order`] (the dynamic
//! feedback and the baselines need r_R⁽⁴⁾ and ω̄̇_R, not the full jet).
//!
//! Singular crossings: the law's signed margins (the free-fall margin, and the singularity
//! margin when [`Controller::signed_singular_set`] names its set) are compared, at every
//! evaluation, with those of the last recorded one; a sign change means the closed loop crossed
//! a singular set between two evaluations that both cleared the law's thresholds, and the run
//! stops with [`SimError::SingularCrossing`] instead of integrating through it.
//!
//! Start: r₀ = reference(t0), z₀ = the given controller state or
//! `controller.initial_state(t0, x₀, r₀)`, the plant state `plant.initial_state(x₀, w₀)` with w₀
//! the wrench of a first controller evaluation.

use aerobat_core::{
    ControlOutput, Controller, Diagnostics, FiniteCheck, IntegralReport, Plant, Reference,
    ReferenceSample, RigidBodyState, Singularity, State, Tangent, Wrench,
};
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::config::SimConfig;
use crate::error::SimError;
use crate::metrics::{Metrics, MetricsAccumulator, StepValues};
use crate::trace::{
    Decimate, HalfTurn, TraceRow, TraceSink, TrueError, actuation_and_diagnostics_finite,
};

/// The outcome of a run: whether it completed, how far it got, and its metrics. The trace is in
/// the sink the run was given, up to the instant it stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// `Ok` when the run reached `t0 + duration`, else why it stopped.
    pub result: Result<(), SimError>,
    /// Time of the last recorded row (t0 when none was recorded), s.
    pub t_end: f64,
    /// Integration steps completed.
    pub steps: usize,
    /// Metrics over the recorded rows (every step, regardless of decimation); `None` when the run
    /// failed before its first row.
    pub metrics: Option<Metrics>,
    /// The true rigid-body state at `t_end`.
    pub final_rigid_body: RigidBodyState,
    /// The controller's integral and estimator states at `t_end`, for laws that have them
    /// ([`Controller::integral_report`]).
    pub final_integral: Option<IntegralReport>,
}

impl RunReport {
    /// `true` when the run reached its end.
    #[must_use]
    pub fn is_completed(&self) -> bool {
        self.result.is_ok()
    }

    /// The error that stopped the run, if any.
    #[must_use]
    pub fn error(&self) -> Option<&SimError> {
        self.result.as_ref().err()
    }
}

/// A closed-loop simulation of `plant` under `controller` tracking `reference`.
///
/// # Example
/// A point mass with thrust along world z under vertical PD feedback; the error obeys
/// d̈ + 5ḋ + 6d = 0, so d(t) = 3d₀e^{−2t} − 2d₀e^{−3t}.
/// ```
/// use aerobat_core::*;
/// use aerobat_sim::{SimConfig, Simulation};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
///
/// struct Body { mass: f64 }
/// impl Plant for Body {
///     type State = RigidBodyState;
///     fn initial_state(&self, x: &RigidBodyState, _: &Wrench) -> RigidBodyState { *x }
///     fn derivative(&self, _t: f64, x: &RigidBodyState, w: &Wrench) -> RigidBodyTangent {
///         RigidBodyTangent {
///             velocity_world: x.velocity_world,
///             acceleration_world: standard_gravity() + x.thrust_axis_world() * (w.thrust / self.mass),
///             omega_body: x.omega_body,
///             angular_acceleration_body: Vector3::zeros(),
///         }
///     }
///     fn output(&self, _t: f64, x: &RigidBodyState) -> PlantOutput { PlantOutput::full_state(*x) }
///     fn actuation(&self, _t: f64, _x: &RigidBodyState, w: &Wrench) -> Actuation {
///         Actuation { wrench: *w, rotor_forces: [w.thrust / 4.0; 4], saturation: 0.0 }
///     }
/// }
/// struct Pd { mass: f64 }
/// impl Controller for Pd {
///     type State = ();
///     fn initial_state(&self, _: f64, _: &RigidBodyState, _: &ReferenceSample) {}
///     fn evaluate(&self, _t: f64, x: &RigidBodyState, _: &(), r: &ReferenceSample)
///         -> Result<ControlOutput<()>, ControlError> {
///         let d = x.position_world.z - r.position().z;
///         let thrust = self.mass * (STANDARD_GRAVITY - 6.0 * d - 5.0 * x.velocity_world.z);
///         Ok(ControlOutput { wrench: Wrench::thrust_only(thrust), state_derivative: (), diagnostics: Diagnostics::default() })
///     }
/// }
///
/// let reference = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
/// let x0 = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.5));
/// let sim = Simulation::new(Body { mass: 0.8 }, Pd { mass: 0.8 }, reference, x0, SimConfig::new(0.01, 1.0))?;
/// let mut trace = Vec::new();
/// let report = sim.run(&mut trace);
/// assert!(report.is_completed());
/// assert_eq!(trace.len(), 101);
/// let exact = 1.5 * (-2.0_f64).exp() - 1.0 * (-3.0_f64).exp();
/// assert_relative_eq!(trace[100].position_error_world.z, exact, epsilon = 1e-8);
/// # Ok::<(), aerobat_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Simulation<P: Plant, C: Controller, R: Reference> {
    plant: P,
    controller: C,
    reference: R,
    initial_rigid_body: RigidBodyState,
    initial_controller_state: Option<C::State>,
    config: SimConfig,
}

/// What one closed-loop evaluation produced (its reference sample stays in the
/// [`SampleCache`]).
struct Evaluation<T> {
    tangent: T,
    wrench: Wrench,
    diagnostics: Diagnostics,
}

/// The law's signed margins at the last recorded evaluation (module documentation, "Singular
/// crossings").
#[derive(Debug, Clone, Copy)]
struct MarginWatch {
    /// The set of the singularity margin, when that margin is signed.
    signed_set: Option<Singularity>,
    t: f64,
    free_fall: f64,
    singular: f64,
}

impl MarginWatch {
    fn new(signed_set: Option<Singularity>, t: f64, diagnostics: &Diagnostics) -> Self {
        Self {
            signed_set,
            t,
            free_fall: diagnostics.free_fall_margin,
            singular: diagnostics.singularity_margin,
        }
    }

    /// The margins of the evaluation at `t` become the ones to compare with.
    #[inline(always)]
    fn advance(&mut self, t: f64, diagnostics: &Diagnostics) {
        *self = Self::new(self.signed_set, t, diagnostics);
    }

    /// `Err` when a margin of the evaluation at `stage_t` (in the step from `t`) has the
    /// opposite sign of the recorded one (zero has no sign: the law's threshold catches it).
    #[inline(always)]
    fn check(&self, t: f64, stage_t: f64, diagnostics: &Diagnostics) -> Result<(), SimError> {
        let crossed = |a: f64, b: f64| (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0);
        let free_fall = crossed(self.free_fall, diagnostics.free_fall_margin);
        let singular =
            self.signed_set.is_some() && crossed(self.singular, diagnostics.singularity_margin);
        if free_fall || singular {
            return Err(self.crossing(t, stage_t, free_fall, diagnostics));
        }
        Ok(())
    }

    #[cold]
    fn crossing(&self, t: f64, stage_t: f64, free_fall: bool, d: &Diagnostics) -> SimError {
        let (singularity, margin_before, margin_after) = match self.signed_set {
            Some(set) if !free_fall => (set, self.singular, d.singularity_margin),
            _ => (Singularity::FreeFall, self.free_fall, d.free_fall_margin),
        };
        SimError::SingularCrossing {
            t,
            stage_t,
            t_before: self.t,
            singularity,
            margin_before,
            margin_after,
        }
    }
}

/// The last two reference samples, by exact stage time. The two midpoint stages of an RK4 step
/// share t + h/2, and a step's last stage time t + h is the next step's t (h = t_{k+1} − t_k
/// is exact by Sterbenz's lemma for t_k ≥ 0, so t_k + h = t_{k+1}): the continuous-time loop
/// samples the reference twice per step instead of four times. A miss replaces the older
/// entry. Relies on [`Reference::sample_into`] being a function of t alone.
struct SampleCache {
    /// (bits of the stage time, sample); `EMPTY` never equals a finite time's bits.
    entries: [(u64, ReferenceSample); 2],
    older: usize,
}

impl SampleCache {
    /// A NaN bit pattern: no (finite) stage time has it.
    const EMPTY: u64 = u64::MAX;

    fn new(first: ReferenceSample) -> Self {
        Self {
            entries: [(first.t.to_bits(), first), (Self::EMPTY, first)],
            older: 1,
        }
    }

    /// The sample at `stage_t`, from the cache or written by `sample` into the older entry.
    #[inline]
    fn get(
        &mut self,
        stage_t: f64,
        sample: impl FnOnce(&mut ReferenceSample) -> Result<(), SimError>,
    ) -> Result<&ReferenceSample, SimError> {
        let key = stage_t.to_bits();
        let slot = if self.entries[0].0 == key {
            0
        } else if self.entries[1].0 == key {
            1
        } else {
            let i = self.older;
            // Invalidated first: a failed sample leaves the entry partly written.
            self.entries[i].0 = Self::EMPTY;
            sample(&mut self.entries[i].1)?;
            self.entries[i].0 = key;
            self.older = 1 - i;
            i
        };
        Ok(&self.entries[slot].1)
    }
}

/// Checks the entries of a reference sample the simulator reads itself (r_R and R_R, for rows
/// and metrics); the law checks the rest of what it reads.
fn check_read_entries(t: f64, stage_t: f64, r: &ReferenceSample) -> Result<(), SimError> {
    let mut check = FiniteCheck::new();
    check
        .vector(r.position())
        .vector(r.world_from_reference.matrix());
    if check.all_finite() {
        Ok(())
    } else {
        Err(SimError::Reference {
            t,
            stage_t,
            source: aerobat_core::ReferenceError::NonFinite { t: stage_t },
        })
    }
}

/// The closed-loop state (x, z) and its tangent.
type LoopState<P, C> = (<P as Plant>::State, <C as Controller>::State);
type LoopTangent<P, C> = <LoopState<P, C> as State>::Tangent;

/// The initial plant state, controller state and first controller output.
struct Start<P: Plant, C: Controller> {
    x: P::State,
    z: C::State,
    output: ControlOutput<C::State>,
    /// The reference at t0.
    reference: ReferenceSample,
}

/// The bookkeeping of one run in progress: the sink rows go to, the metrics accumulated so far
/// and the last recorded instant; [`RunInProgress::record`] checks and records each instant.
struct RunInProgress<S> {
    sink: S,
    metrics: MetricsAccumulator,
    /// Time of the last recorded instant (`None` before the first).
    last_t: Option<f64>,
    /// The true rigid-body state of the last recorded instant (the initial state before the first).
    last_rigid_body: RigidBodyState,
    /// The controller's integral report at the last recorded instant.
    last_integral: Option<IntegralReport>,
    steps: usize,
}

impl<S: TraceSink> RunInProgress<S> {
    /// Checks and records the instant `t`: its metrics always, its row when the sink keeps rows.
    #[allow(clippy::too_many_arguments)]
    fn record<P: Plant>(
        &mut self,
        plant: &P,
        t: f64,
        x: &P::State,
        r: &ReferenceSample,
        wrench: &Wrench,
        diagnostics: &Diagnostics,
        integral: Option<IntegralReport>,
    ) -> Result<(), SimError> {
        let output = plant.output(t, x);
        let rb = &output.rigid_body;
        let actuation = plant.actuation(t, x, wrench);
        // The state, the reference and the wrench were checked where they arose.
        if !actuation_and_diagnostics_finite(&actuation, diagnostics) {
            return Err(SimError::NonFinite {
                t,
                stage_t: t,
                what: "trace row (actuation or diagnostics)",
            });
        }
        let error = TrueError::new(rb, r);
        self.metrics.record_step(&StepValues {
            t,
            position_error_world: &error.position_error_world,
            tilt: error.tilt,
            twist: HalfTurn::new(error.twist.sin, error.twist.cos),
            wrench,
            rotor_forces: &actuation.rotor_forces,
            saturation: actuation.saturation,
            diagnostics,
        });
        if self.sink.keeps_rows() {
            let mut row = TraceRow::from_error(t, rb, r, &error, wrench, &actuation, diagnostics);
            row.integral = integral;
            self.sink.record(&row)?;
        }
        self.last_t = Some(t);
        self.last_integral = integral;
        // Field by field: a copy of the whole state is an out-of-line `memcpy` call at every
        // step, the parts are a few moves each.
        let last = &mut self.last_rigid_body;
        last.position_world = rb.position_world;
        last.velocity_world = rb.velocity_world;
        last.world_from_body = rb.world_from_body;
        last.omega_body = rb.omega_body;
        Ok(())
    }
}

impl<P: Plant, C: Controller, R: Reference> Simulation<P, C, R> {
    /// Validates `config` and the initial state; the run starts from `initial_rigid_body`.
    pub fn new(
        plant: P,
        controller: C,
        reference: R,
        initial_rigid_body: RigidBodyState,
        config: SimConfig,
    ) -> Result<Self, SimError> {
        config.validate()?;
        if !State::is_finite(&initial_rigid_body) {
            return Err(SimError::NonFinite {
                t: config.t0,
                stage_t: config.t0,
                what: "initial rigid-body state",
            });
        }
        Ok(Self {
            plant,
            controller,
            reference,
            initial_rigid_body,
            initial_controller_state: None,
            config,
        })
    }

    /// Starts the controller from `z0` instead of `controller.initial_state(…)`.
    #[must_use]
    pub fn with_controller_state(mut self, z0: C::State) -> Self {
        self.initial_controller_state = Some(z0);
        self
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The plant.
    #[must_use]
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The controller.
    #[must_use]
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The reference.
    #[must_use]
    pub fn reference(&self) -> &R {
        &self.reference
    }

    /// Runs from t0 to t0 + duration, streaming rows (decimated per the config) to `sink`.
    ///
    /// Never panics: a failure stops the run, the report carries the error and the sink keeps
    /// every row up to the failure. [`TraceSink::finish`] is called in every case.
    pub fn run<S: TraceSink + ?Sized>(&self, sink: &mut S) -> RunReport {
        let mut run = RunInProgress {
            sink: Decimate::new(sink, self.config.decimation),
            metrics: MetricsAccumulator::new(self.config.settling_threshold),
            last_t: None,
            last_rigid_body: self.initial_rigid_body,
            last_integral: None,
            steps: 0,
        };
        let mut result = if self.config.control_period.is_some() {
            self.run_sampled(&mut run)
        } else {
            self.run_continuous(&mut run)
        };
        let finished = run.sink.finish();
        if result.is_ok() {
            result = finished;
        }
        RunReport {
            result,
            t_end: run.last_t.unwrap_or(self.config.t0),
            steps: run.steps,
            metrics: run.metrics.finish(),
            final_rigid_body: run.last_rigid_body,
            final_integral: run.last_integral,
        }
    }

    /// Runs and collects every (decimated) row.
    ///
    /// # Example
    /// See [`Simulation`]; `sim.run_collect()` returns `(trace, report)`.
    pub fn run_collect(&self) -> (Vec<TraceRow>, RunReport) {
        let mut rows = Vec::new();
        let report = self.run(&mut rows);
        (rows, report)
    }

    /// The reference at `stage_t`, to the order the controller needs, written into `out`
    /// ([`Reference::sample_into`]); `out` is not a sample on error.
    ///
    /// The simulator checks what it reads itself (r_R and R_R, for rows and metrics). The rest
    /// of the sample is the controller's input: the laws check it
    /// ([`ControlError::NonFinite`](aerobat_core::ControlError::NonFinite) names the
    /// reference), and the simulator checks every command a controller returns, so a
    /// non-finite derivative cannot reach the plant or a row either way.
    fn sample_into(&self, t: f64, stage_t: f64, out: &mut ReferenceSample) -> Result<(), SimError> {
        self.reference
            .sample_into(stage_t, self.controller.reference_order(), out)
            .map_err(|source| SimError::Reference { t, stage_t, source })?;
        check_read_entries(t, stage_t, out)
    }

    fn control(
        &self,
        t: f64,
        stage_t: f64,
        measured: &RigidBodyState,
        z: &C::State,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<C::State>, SimError> {
        let out = self
            .controller
            .evaluate(stage_t, measured, z, r)
            .map_err(|source| SimError::Control { t, stage_t, source })?;
        if !out.wrench.is_finite() {
            return Err(SimError::NonFinite {
                t,
                stage_t,
                what: "controller wrench",
            });
        }
        if !out.state_derivative.is_finite() {
            return Err(SimError::NonFinite {
                t,
                stage_t,
                what: "controller state derivative",
            });
        }
        Ok(out)
    }

    #[inline(always)]
    fn plant_derivative(
        &self,
        t: f64,
        stage_t: f64,
        x: &P::State,
        wrench: &Wrench,
    ) -> Result<<P::State as State>::Tangent, SimError> {
        let dx = self.plant.derivative(stage_t, x, wrench);
        if dx.is_finite() {
            Ok(dx)
        } else {
            Err(SimError::NonFinite {
                t,
                stage_t,
                what: "plant derivative",
            })
        }
    }

    /// The closed-loop vector field at `(stage_t, (x, z))`, in a step from `t`.
    #[inline]
    fn closed_loop(
        &self,
        t: f64,
        stage_t: f64,
        state: &LoopState<P, C>,
        cache: &mut SampleCache,
        watch: &MarginWatch,
    ) -> Result<Evaluation<LoopTangent<P, C>>, SimError> {
        let (x, z) = state;
        let r = cache.get(stage_t, |out| self.sample_into(t, stage_t, out))?;
        let measured = self.plant.output(stage_t, x);
        let out = self.control(t, stage_t, &measured.rigid_body, z, r)?;
        watch.check(t, stage_t, &out.diagnostics)?;
        let dx = self.plant_derivative(t, stage_t, x, &out.wrench)?;
        Ok(Evaluation {
            tangent: (dx, out.state_derivative),
            wrench: out.wrench,
            diagnostics: out.diagnostics,
        })
    }

    /// The initial plant and controller states and the first output.
    fn start(&self) -> Result<Start<P, C>, SimError> {
        let t0 = self.config.t0;
        let mut r0 = ReferenceSample::zeroed();
        self.sample_into(t0, t0, &mut r0)?;
        let rb0 = &self.initial_rigid_body;
        let z0 = match &self.initial_controller_state {
            Some(z0) => z0.clone(),
            None => self.controller.initial_state(t0, rb0, &r0),
        };
        if !z0.is_finite() {
            return Err(SimError::NonFinite {
                t: t0,
                stage_t: t0,
                what: "initial controller state",
            });
        }
        let out0 = self.control(t0, t0, rb0, &z0, &r0)?;
        let x0 = self.plant.initial_state(rb0, &out0.wrench);
        if !x0.is_finite() {
            return Err(SimError::NonFinite {
                t: t0,
                stage_t: t0,
                what: "initial plant state",
            });
        }
        Ok(Start {
            x: x0,
            z: z0,
            output: out0,
            reference: r0,
        })
    }

    fn run_continuous<S: TraceSink>(&self, rec: &mut RunInProgress<S>) -> Result<(), SimError> {
        let n = self.config.step_count();
        let integrator = self.config.integrator;
        let start = self.start()?;
        let mut watch = MarginWatch::new(
            self.controller.signed_singular_set(),
            self.config.t0,
            &start.output.diagnostics,
        );
        let mut cache = SampleCache::new(start.reference);
        let mut state = (start.x, start.z);
        for k in 0..=n {
            let t = self.config.time(k, n);
            let first = self.closed_loop(t, t, &state, &mut cache, &watch)?;
            watch.advance(t, &first.diagnostics);
            let r = cache.get(t, |out| self.sample_into(t, t, out))?;
            rec.record(
                &self.plant,
                t,
                &state.0,
                r,
                &first.wrench,
                &first.diagnostics,
                self.controller.integral_report(&state.1),
            )?;
            if k == n {
                break;
            }
            let h = self.config.time(k + 1, n) - t;
            let next =
                integrator.step_with_first_stage(&state, t, h, first.tangent, |stage_t, s| {
                    self.closed_loop(t, stage_t, s, &mut cache, &watch)
                        .map(|e| e.tangent)
                })?;
            if !next.is_finite() {
                return Err(SimError::NonFinite {
                    t,
                    stage_t: t + h,
                    what: "state",
                });
            }
            state = next;
            rec.steps += 1;
        }
        Ok(())
    }

    fn run_sampled<S: TraceSink>(&self, rec: &mut RunInProgress<S>) -> Result<(), SimError> {
        let n = self.config.step_count();
        let per_period = self.config.period_steps();
        let period = self.config.control_period.unwrap_or(self.config.dt);
        let integrator = self.config.integrator;
        let Start {
            mut x,
            mut z,
            output: out0,
            reference: r0,
        } = self.start()?;
        // The delay line, allocated once per run: slot j mod (k+1) holds the command of instant j;
        // `slot` is j mod (k+1), advanced without a division.
        let mut delay_line = vec![out0.wrench; self.config.command_delay_periods + 1];
        let mut slot = 0;
        let mut rng =
            Xoshiro256PlusPlus::seed_from_u64(self.config.noise.map_or(0, |noise| noise.seed));
        let mut held = out0.wrench;
        let mut diagnostics = out0.diagnostics;
        let mut watch = MarginWatch::new(
            self.controller.signed_singular_set(),
            self.config.t0,
            &diagnostics,
        );
        // Steps until the next control instant (k is one exactly when this is 0).
        let mut until_control = 0;
        let mut r = r0;
        for k in 0..=n {
            let t = self.config.time(k, n);
            if k > 0 {
                self.sample_into(t, t, &mut r)?;
            }
            let control_instant = until_control == 0;
            until_control = if control_instant {
                per_period - 1
            } else {
                until_control - 1
            };
            if control_instant {
                let mut measured = self.plant.output(t, &x);
                if let Some(noise) = &self.config.noise {
                    measured.rigid_body =
                        crate::random::measure(&measured.rigid_body, noise, &mut rng);
                }
                let out = self.control(t, t, &measured.rigid_body, &z, &r)?;
                watch.check(t, t, &out.diagnostics)?;
                watch.advance(t, &out.diagnostics);
                delay_line[slot] = out.wrench;
                slot = if slot + 1 == delay_line.len() {
                    0
                } else {
                    slot + 1
                };
                held = delay_line[slot];
                diagnostics = out.diagnostics;
                if k < n {
                    let z_next = self.controller.advance_held(&z, &out, period);
                    if !z_next.is_finite() {
                        return Err(SimError::NonFinite {
                            t,
                            stage_t: t + period,
                            what: "controller state",
                        });
                    }
                    z = z_next;
                }
            }
            rec.record(
                &self.plant,
                t,
                &x,
                &r,
                &held,
                &diagnostics,
                self.controller.integral_report(&z),
            )?;
            if k == n {
                break;
            }
            let h = self.config.time(k + 1, n) - t;
            // The stage derivatives are not checked one by one on the way: a non-finite one
            // makes the step's result non-finite (every stage feeds the final combination), and
            // only then is the (deterministic) step re-run with each stage checked, to name it.
            let next = integrator.step_held(&self.plant, &x, t, h, &held);
            if !next.is_finite() {
                integrator.step(&x, t, h, |stage_t, s| {
                    self.plant_derivative(t, stage_t, s, &held)
                })?;
                return Err(SimError::NonFinite {
                    t,
                    stage_t: t + h,
                    what: "plant state",
                });
            }
            x = next;
            rec.steps += 1;
        }
        Ok(())
    }
}
