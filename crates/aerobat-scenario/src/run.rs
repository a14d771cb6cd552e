//! From a validated [`Scenario`] to a run: [`Prepared::new`] plans the reference, designs the
//! gains, builds the vehicle and the initial state (every failure a [`ScenarioError`] naming the
//! key, before anything is written), and [`Prepared::run`] simulates it, streaming rows to any
//! [`TraceSink`].
//!
//! The simulator is generic over plant and controller types. The run-time choices reach it in
//! two steps, N + M instead of N × M: [`Law::visit`] (the control crate's one match over laws)
//! calls `Flight::visit`, generic over the law, which chooses the plant variant (lagged rotors,
//! the general quadrotor, or the ideal Σ) in one match. A new law adds nothing here.
//!
//! Initial state at t₀ (the trajectory's start): r(0) = r_R + d(0), v(0) = ṙ_R + ḋ(0),
//! R(0) = R_R·D₀ with D₀ = Rot(u, α₀)·Rz(δ₀) (tilt α₀ about the horizontal reference axis u,
//! twist δ₀ about body z — exactly the tilt–twist factors P·Δ of D), and ω(0) = D₀ᵀ ω̄_R + ω_err,
//! so that the attitude-rate error ω_D = ω − Dᵀω̄_R is ω_err.

use aerobat_control::{BuiltLaw, Law, LawVisitor, Pole};
use aerobat_core::{Controller, Plant, Reference, ReferenceError, RigidBodyState};
use aerobat_flat::{DynTrajectory, FlatReference, PositionTrajectory, RotorEnvelope, RotorReport};
use aerobat_plant::{MotorLag, Quadrotor, QuadrotorParams, VehicleSpec, Wind};
use aerobat_sim::{RunReport, SimConfig, SimError, Simulation, TraceSink};
use nalgebra::{Rotation3, Unit, Vector3};

use aerobat_core::config::positive;

use crate::validate::{at, controller_error, sim_error};
use crate::{ControllerKind, Scenario, ScenarioError};

/// Command-line overrides of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Overrides {
    /// Fly with this controller instead of the scenario's.
    pub controller: Option<ControllerKind>,
    /// Integration step, s.
    pub dt: Option<f64>,
    /// Simulated duration, s.
    pub duration: Option<f64>,
}

/// The reference every run of a scenario tracks.
pub type ScenarioReference = FlatReference<DynTrajectory>;

/// One run's perturbation of the nominal scenario (Monte Carlo campaigns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Factor on the vehicle mass.
    pub mass_scale: f64,
    /// Factor on the inertia matrix.
    pub inertia_scale: f64,
    /// Factor on the arm length.
    pub arm_length_scale: f64,
    /// Factor on the torque coefficient.
    pub torque_coefficient_scale: f64,
    /// Added to d(0), m.
    pub position: Vector3<f64>,
    /// Added to ḋ(0), m/s.
    pub velocity: Vector3<f64>,
    /// Added to δ(0), rad.
    pub delta: f64,
    /// Extra tilt, rad.
    pub tilt: f64,
    /// Direction angle of the extra tilt's horizontal axis, rad.
    pub tilt_azimuth: f64,
    /// Constant wind, world, m/s (acts through the vehicle's drag).
    pub wind: Vector3<f64>,
}

impl Default for Perturbation {
    /// No perturbation.
    fn default() -> Self {
        Self {
            mass_scale: 1.0,
            inertia_scale: 1.0,
            arm_length_scale: 1.0,
            torque_coefficient_scale: 1.0,
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            delta: 0.0,
            tilt: 0.0,
            tilt_azimuth: 0.0,
            wind: Vector3::zeros(),
        }
    }
}

/// A scenario planned and ready to run.
pub struct Prepared {
    /// The scenario.
    pub scenario: Scenario,
    /// The controller kind flown.
    pub controller: ControllerKind,
    /// The law with its gains and model.
    pub law: Law,
    /// The pole lists the law was designed from (name, poles), for the summary.
    pub poles: Vec<(&'static str, Vec<Pole>)>,
    /// The reference.
    pub reference: ScenarioReference,
    /// The initial rigid-body state.
    pub initial_state: RigidBodyState,
    /// The validated simulation settings.
    pub config: SimConfig,
    /// Motor lag, if any.
    pub motor_lag: Option<MotorLag>,
    /// The wind of the scenario.
    pub wind: Wind,
}

impl core::fmt::Debug for Prepared {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Prepared")
            .field("scenario", &self.scenario)
            .field("controller", &self.controller)
            .field("law", &self.law)
            .field("initial_state", &self.initial_state)
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

fn invalid(path: &str, reason: impl core::fmt::Display) -> ScenarioError {
    ScenarioError::invalid(path, reason.to_string())
}

/// Where a reference error points in the scenario file.
fn reference_error_path(err: &ReferenceError) -> &'static str {
    match err {
        ReferenceError::HeadingUndefined {
            strategy: "velocity",
            ..
        } => "heading.kind",
        ReferenceError::HeadingUndefined { .. } => "heading.direction",
        _ => "trajectory",
    }
}

/// R(0) from R_R(0) and the initial tilt and twist errors.
fn initial_attitude(
    world_from_reference: &Rotation3<f64>,
    tilt_axis_reference: &Vector3<f64>,
    tilt: f64,
    delta: f64,
) -> Rotation3<f64> {
    let tilt_rotation =
        Rotation3::from_axis_angle(&Unit::new_normalize(*tilt_axis_reference), tilt);
    let twist = Rotation3::from_axis_angle(&Vector3::z_axis(), delta);
    world_from_reference * tilt_rotation * twist
}

impl Prepared {
    /// Plans and checks everything a run of `scenario` needs; nothing is run or written.
    ///
    /// # Example
    /// ```
    /// use aerobat_scenario::run::{Overrides, Prepared};
    /// use aerobat_scenario::Scenario;
    /// let p = Prepared::new(Scenario::resolve("hover")?, Overrides::default())?;
    /// assert_eq!(p.config.dt, 1e-3);
    /// assert!((p.initial_state.position_world.x - 1.0).abs() < 1e-15);
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    pub fn new(scenario: Scenario, overrides: Overrides) -> Result<Self, ScenarioError> {
        let controller = overrides.controller.unwrap_or(scenario.controller.kind);
        let sim = &scenario.simulation;
        let dt = overrides.dt.map(|dt| positive("", dt).map_err(at("--dt")));
        let dt = dt.transpose()?.unwrap_or(sim.dt);
        let trajectory: DynTrajectory = scenario.trajectory.build().map_err(at("trajectory"))?;
        let (t0, t_span_end) = trajectory.time_span();
        let duration = match (overrides.duration, scenario.duration) {
            (Some(d), _) => positive("", d).map_err(at("--duration"))?,
            (None, Some(d)) => d,
            (None, None) => positive("", t_span_end - t0).map_err(|e| {
                invalid(
                    "duration",
                    format!("the trajectory's planned span {}; set duration", e.reason),
                )
            })?,
        };
        if duration / dt > crate::MAX_STEPS {
            return Err(invalid(
                "duration",
                format!(
                    "{duration} s at dt = {dt} s needs {:.3e} steps; at most {:e} are allowed",
                    duration / dt,
                    crate::MAX_STEPS
                ),
            ));
        }
        let heading = scenario
            .heading
            .build((t0, t0 + duration))
            .map_err(at("heading"))?;
        let reference = FlatReference::new(trajectory, heading, sim.gravity)
            .map_err(|e| invalid("heading", e))?;
        Self::scan(&reference, &scenario.vehicle, t0, duration, dt)?;

        let model = scenario.model.params(&scenario.vehicle);
        let model = model.map_err(at("model"))?;
        let BuiltLaw {
            law,
            poles: poles_used,
        } = scenario
            .controller
            .build(controller, model)
            .map_err(|e| controller_error(&scenario.controller, &e))?;

        let r0 = reference
            .sample(t0)
            .map_err(|e| invalid(reference_error_path(&e), e))?;
        let e = &scenario.initial_error;
        let world_from_body =
            initial_attitude(&r0.world_from_reference, &e.tilt_axis, e.tilt, e.delta);
        let reference_from_body = r0.world_from_reference.inverse() * world_from_body;
        let initial_state = RigidBodyState {
            position_world: r0.position() + e.position,
            velocity_world: r0.velocity() + e.velocity,
            world_from_body,
            omega_body: reference_from_body.inverse() * r0.omega_reference() + e.omega,
        };

        let config = sim.sim_config(dt, t0, duration);
        config.validate().map_err(|e| sim_error(&e))?;
        let motor_lag = scenario.vehicle.motor_lag().map_err(at("vehicle"))?;
        let wind = sim.wind.build(sim.seed).map_err(at("simulation.wind"))?;
        Self::check_wind(&scenario, &wind)?;
        let prepared = Self {
            scenario,
            controller,
            law,
            poles: poles_used,
            reference,
            initial_state,
            config,
            motor_lag,
            wind,
        };
        prepared.plant(&prepared.scenario.vehicle, prepared.wind.clone())?;
        Ok(prepared)
    }

    /// Scans the reference over the run with the planner's feasibility scan
    /// ([`aerobat_flat::scan`]: a grid of at most 20 000 instants whose local minima of the
    /// free-fall and heading margins are refined by golden-section search, so a reference that
    /// touches free fall between grid points is still caught), and checks the nominal rotor
    /// forces of the reference on `vehicle` against its rotor limits; a planning failure
    /// (free fall, undefined heading) or a reference the rotors cannot fly is reported, with
    /// its instant, before anything runs.
    fn scan(
        reference: &ScenarioReference,
        vehicle: &VehicleSpec,
        t0: f64,
        duration: f64,
        dt: f64,
    ) -> Result<(), ScenarioError> {
        let n = ((duration / dt).ceil()).clamp(1.0, 20_000.0);
        let params = vehicle.build().map_err(at("vehicle"))?;
        let limited = vehicle.rotor_force_min.is_finite() || vehicle.rotor_force_max.is_finite();
        let (min, max) = (vehicle.rotor_force_min, vehicle.rotor_force_max);
        let envelope = limited
            .then(|| {
                RotorEnvelope::new(
                    *params.allocation().matrix(),
                    min.max(f64::MIN),
                    max.min(f64::MAX),
                )
            })
            .transpose()
            .map_err(|e| invalid("vehicle", e))?;
        let report = aerobat_flat::scan(
            reference,
            t0,
            t0 + duration,
            duration / n,
            params.rigid_body(),
            envelope.as_ref(),
        )
        .map_err(|e| invalid("trajectory", e))?;
        if let Some(e) = report.first_failure {
            let hint = match e {
                ReferenceError::HeadingUndefined {
                    strategy: "velocity",
                    ..
                } => {
                    "; the velocity heading needs a non-zero velocity off the thrust axis — use heading.kind = \"fixed\" or \"minimal-rotation\""
                }
                ReferenceError::HeadingUndefined { .. } => {
                    "; the heading direction is parallel to the thrust axis there — choose a heading.direction off it (a horizontal one for a hover)"
                }
                ReferenceError::FreeFall { .. } => {
                    "; the thrust direction is undefined there (the reference accelerates as gravity does) — slow the trajectory down (trajectory.slowdown) or change it"
                }
                ReferenceError::NonFinite { .. } => "",
            };
            return Err(invalid(reference_error_path(&e), format!("{e}{hint}")));
        }
        if let Some(RotorReport {
            first_violation: Some(v),
            violating_samples,
            ..
        }) = report.rotors
        {
            let (key, bound, side) = if v.force > vehicle.rotor_force_max {
                ("vehicle.rotor_force_max", vehicle.rotor_force_max, "above")
            } else {
                ("vehicle.rotor_force_min", vehicle.rotor_force_min, "below")
            };
            return Err(invalid(
                key,
                format!(
                    "the reference needs rotor {} at {:.4} N at t = {:.4} s, {side} the limit {bound} N (at {violating_samples} of {} scanned instants); the rotors cannot fly it — slow the trajectory down (trajectory.slowdown) or change the limits",
                    v.rotor + 1,
                    v.force,
                    v.t,
                    report.samples
                ),
            ));
        }
        Ok(())
    }

    /// The library's wind-without-drag check ([`QuadrotorParams::check_wind`]) on the scenario's
    /// wind and on the campaign's wind spread: a wind acts through the body drag alone, so on a
    /// drag-free vehicle it would silently give the calm-air flight. An error, as in the library
    /// (`Quadrotor::try_with_wind`), naming the wind key.
    fn check_wind(scenario: &Scenario, wind: &Wind) -> Result<(), ScenarioError> {
        let params = scenario.vehicle.build().map_err(at("vehicle"))?;
        let spread = Vector3::new(scenario.campaign.wind, 0.0, 0.0);
        let spread = Wind::constant(spread).map_err(|e| invalid("campaign.wind", e))?;
        let spread = (scenario.campaign.wind > 0.0).then_some(("campaign.wind", &spread));
        for (key, wind) in [("simulation.wind", wind)].into_iter().chain(spread) {
            params
                .check_wind(wind)
                .map_err(|e| invalid(key, format!("{e}; set vehicle.drag (kg/s)")))?;
        }
        Ok(())
    }

    /// The plant for a vehicle spec and wind (validated).
    fn plant(&self, vehicle: &VehicleSpec, wind: Wind) -> Result<Quadrotor, ScenarioError> {
        let params = QuadrotorParams::from_spec(vehicle).map_err(|e| invalid("vehicle", e))?;
        Ok(Quadrotor::new(params)
            .with_gravity(self.scenario.simulation.gravity)
            .map_err(|e| invalid("simulation.gravity", e))?
            .with_wind(wind))
    }

    /// The simulated time span (t₀, t₀ + duration), s.
    #[must_use]
    pub fn time_span(&self) -> (f64, f64) {
        (self.config.t0, self.config.t0 + self.config.duration)
    }

    /// Runs the nominal scenario, streaming rows to `sink`.
    pub fn run<S: TraceSink + ?Sized>(&self, sink: &mut S) -> RunReport {
        self.run_perturbed(&Perturbation::default(), sink)
    }

    /// Runs the scenario with one campaign perturbation (plant parameters, initial error,
    /// wind; the controller keeps its model). A perturbed vehicle that is not physical (e.g.
    /// inertia violating the triangle inequality) gives a failed report.
    pub fn run_perturbed<S: TraceSink + ?Sized>(
        &self,
        perturbation: &Perturbation,
        sink: &mut S,
    ) -> RunReport {
        let q = perturbation;
        let nominal = &self.scenario.vehicle;
        let vehicle = VehicleSpec {
            mass: nominal.mass * q.mass_scale,
            inertia: nominal.inertia * q.inertia_scale,
            arm_length: nominal.arm_length * q.arm_length_scale,
            torque_coefficient: nominal.torque_coefficient * q.torque_coefficient_scale,
            ..*nominal
        };
        let wind = if q.wind == Vector3::zeros() {
            Ok(self.wind.clone())
        } else {
            Wind::constant(q.wind)
        };
        let plant = match wind
            .map_err(|e| invalid("campaign.wind", e))
            .and_then(|w| self.plant(&vehicle, w))
        {
            Ok(p) => p,
            Err(_) => {
                return self.failed_setup("vehicle", "the perturbed vehicle is not valid");
            }
        };
        let x0 = self.perturbed_state(q);
        self.run_with(plant, &x0, sink)
    }

    /// The initial state with a perturbation applied.
    fn perturbed_state(&self, q: &Perturbation) -> RigidBodyState {
        let mut x0 = self.initial_state;
        if *q == Perturbation::default() {
            return x0;
        }
        let t0 = self.config.t0;
        let Ok(r0) = self.reference.sample(t0) else {
            return x0;
        };
        let e = &self.scenario.initial_error;
        let extra_tilt = Rotation3::from_axis_angle(
            &Unit::new_normalize(Vector3::new(
                q.tilt_azimuth.cos(),
                q.tilt_azimuth.sin(),
                0.0,
            )),
            q.tilt,
        );
        let world_from_body = r0.world_from_reference
            * extra_tilt
            * initial_attitude(
                &Rotation3::identity(),
                &e.tilt_axis,
                e.tilt,
                e.delta + q.delta,
            );
        let reference_from_body = r0.world_from_reference.inverse() * world_from_body;
        x0.position_world += q.position;
        x0.velocity_world += q.velocity;
        x0.world_from_body = world_from_body;
        x0.omega_body = reference_from_body.inverse() * r0.omega_reference() + e.omega;
        x0
    }

    /// A report for a run that could not be set up.
    fn failed_setup(&self, field: &'static str, reason: &'static str) -> RunReport {
        RunReport {
            result: Err(SimError::InvalidConfig {
                field,
                value: None,
                reason,
            }),
            t_end: self.config.t0,
            steps: 0,
            metrics: None,
            final_rigid_body: self.initial_state,
            final_integral: None,
        }
    }

    /// Runs `plant` from `x0`: the law's visit chooses the controller type, [`Flight`] the
    /// plant variant.
    fn run_with<S: TraceSink + ?Sized>(
        &self,
        plant: Quadrotor,
        x0: &RigidBodyState,
        sink: &mut S,
    ) -> RunReport {
        self.law.visit(Flight {
            prepared: self,
            plant,
            x0,
            sink,
        })
    }
}

/// One run of a prepared scenario, waiting for its concrete law ([`LawVisitor`]).
struct Flight<'a, S: TraceSink + ?Sized> {
    prepared: &'a Prepared,
    plant: Quadrotor,
    x0: &'a RigidBodyState,
    sink: &'a mut S,
}

impl<S: TraceSink + ?Sized> LawVisitor for Flight<'_, S> {
    type Output = RunReport;

    /// The one choice of plant variant: lagged rotors, or instantaneous ones — as the
    /// branch-free [`IdealQuadrotor`](aerobat_plant::IdealQuadrotor) when the plant is the
    /// paper's Σ (the same numbers, without the branches for the extras).
    fn visit<C: Controller + Copy + core::fmt::Debug>(self, controller: C) -> RunReport {
        let Flight {
            prepared,
            plant,
            x0,
            sink,
        } = self;
        match prepared.motor_lag {
            Some(lag) => simulate(prepared, plant.with_motor_lag(lag), controller, x0, sink),
            None => match plant.ideal() {
                Some(sigma) => simulate(prepared, sigma, controller, x0, sink),
                None => simulate(prepared, plant, controller, x0, sink),
            },
        }
    }
}

/// Simulates `prepared` with concrete plant and controller types.
fn simulate<P: Plant, C: Controller, S: TraceSink + ?Sized>(
    prepared: &Prepared,
    plant: P,
    controller: C,
    x0: &RigidBodyState,
    sink: &mut S,
) -> RunReport {
    let config = prepared.config;
    match Simulation::new(plant, controller, &prepared.reference, *x0, config) {
        Ok(sim) => sim.run(sink),
        Err(e) => RunReport {
            result: Err(e),
            t_end: config.t0,
            steps: 0,
            metrics: None,
            final_rigid_body: *x0,
            final_integral: None,
        },
    }
}

/// A trajectory's planned time span (re-exported for the CLI's messages).
#[must_use]
pub fn planned_span(reference: &ScenarioReference) -> (f64, f64) {
    reference.trajectory().time_span()
}
