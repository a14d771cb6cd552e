//! aerobat-scenario: everything between a scenario and the numbers a flight produces, without
//! files, terminal or plots — the library the `aerobat` CLI and the Python package share.
//! A scenario (what to fly, with which vehicle and controller, how to simulate it) is loaded
//! from a built-in name or a TOML file ([`Scenario::resolve`]), TOML text
//! ([`Scenario::from_toml_str`]) or any serde format ([`Scenario::from_deserializer`]), the
//! schema of `docs/scenario-format.md`; the built-in scenarios are the files of
//! `crates/aerobat-scenario/scenarios/`, embedded with `include_str!`. Loading fails with a
//! [`ScenarioError`] that names the key path (syntax, schema — unknown keys, wrong types —, and
//! the physical validation of every value). [`run::Prepared`] plans a validated [`Scenario`]
//! into the reference, the law and the plant, and runs it into any
//! [`TraceSink`](aerobat_sim::TraceSink); [`Summary`] is what `summary.json` holds, and [`fly`]
//! does all three. [`campaign`] is the Monte Carlo campaign one run at a time
//! ([`campaign::run`]: run k alone) and its aggregation ([`campaign::CampaignStats`]: shards
//! merge bit-identically).
//!
//! # Example
//! ```
//! use aerobat_scenario::{Scenario, run::Overrides};
//! let summary = aerobat_scenario::fly(
//!     &Scenario::resolve("hover")?,
//!     Overrides { duration: Some(0.5), ..Overrides::default() },
//!     &mut (),
//! )?;
//! assert!(summary.is_completed());
//! assert!(summary.final_position_error.unwrap() < 1.3);
//! # Ok::<(), aerobat_scenario::ScenarioError>(())
//! ```

mod builtin;
pub mod campaign;
mod error;
pub mod pictures;
mod raw;
pub mod run;
mod summary;
mod validate;

use std::path::Path;

use aerobat_core::RigidBodyParams;
use aerobat_core::config::{ConfigError, brief, brief_vector};
use aerobat_flat::config::{HeadingConfig, TrajectoryConfig};
use aerobat_plant::VehicleSpec;
use aerobat_plant::config::{WindConfig, mass_properties};
use aerobat_sim::{Integrator, NoiseConfig};
use nalgebra::{Matrix3, Vector3};

pub use aerobat_control::{ControllerConfig, ControllerKind, Pole};
pub use aerobat_plant::config::MASS_RANGE_KG;
pub use aerobat_sim::DEFAULT_DT;
pub use builtin::{BUILTIN, Builtin, builtin};
pub use error::ScenarioError;
pub use pictures::OutputSpec;
pub use run::{Overrides, Perturbation, Prepared};
pub use summary::{Failure, IntegralSummary, Summary, fly, is_interrupted, short};
pub use validate::MAX_STEPS;

/// The initial error with respect to the reference at t₀ (`[initial_error]`; every key defaults
/// to zero error, the tilt axis to e_x).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InitialError {
    /// d(0) = r(0) − r_R(0), world, m.
    #[serde(with = "aerobat_core::config::vec3")]
    pub position: Vector3<f64>,
    /// ḋ(0), world, m/s.
    #[serde(with = "aerobat_core::config::vec3")]
    pub velocity: Vector3<f64>,
    /// δ(0), rad, in [−π, π].
    pub delta: f64,
    /// α(0), rad, in [0, π].
    pub tilt: f64,
    /// Tilt axis in reference coordinates (made a horizontal unit vector when loaded).
    #[serde(with = "aerobat_core::config::vec3")]
    pub tilt_axis: Vector3<f64>,
    /// Body-rate error, rad/s, body coordinates.
    #[serde(with = "aerobat_core::config::vec3")]
    pub omega: Vector3<f64>,
}

impl Default for InitialError {
    fn default() -> Self {
        Self {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            delta: 0.0,
            tilt: 0.0,
            tilt_axis: Vector3::x(),
            omega: Vector3::zeros(),
        }
    }
}

/// The controller's model of the vehicle (`[model]`): mass and inertia, each `None` for the
/// true vehicle's (a model that differs is a model mismatch the law has to cope with).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelSpec {
    /// kg.
    pub mass: Option<f64>,
    /// kg·m², `[Ixx, Iyy, Izz]` or a 3×3 matrix.
    #[serde(deserialize_with = "aerobat_plant::config::inertia::some")]
    pub inertia: Option<Matrix3<f64>>,
}

impl ModelSpec {
    /// The model's mass properties, checked as a vehicle's are (keys `mass`, `inertia`).
    pub fn params(&self, vehicle: &VehicleSpec) -> Result<RigidBodyParams, ConfigError> {
        let inertia = self.inertia.unwrap_or(vehicle.inertia);
        mass_properties(self.mass.unwrap_or(vehicle.mass), &inertia)
    }
}

/// How the closed loop is simulated (`[simulation]`): the simulator's settings, typed with
/// aerobat-sim's configuration types, the plant's gravity and wind, and the seed of noise and
/// turbulence. Defaults: the sim crate's ([`DEFAULT_DT`], RK4, continuous-time feedback, every
/// row, 1 cm settling threshold), standard gravity, calm air, seed 0, no noise.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSpec {
    /// Integration step, s.
    pub dt: f64,
    /// Sampled-data period, s (None = continuous-time feedback).
    pub control_period: Option<f64>,
    /// The integrator (`"rk4"` or `"euler"`).
    pub integrator: Integrator,
    /// Gravity, world, m/s².
    #[serde(with = "aerobat_core::config::vec3")]
    pub gravity: Vector3<f64>,
    /// Command delay in control periods.
    pub command_delay: usize,
    /// Keep every n-th row in the trace.
    pub trace_every: usize,
    /// Settling threshold, m.
    pub settling_threshold: f64,
    /// Seed of noise and turbulence.
    pub seed: u64,
    /// Wind (`[simulation.wind]`, read by kind as the other tagged tables).
    #[serde(skip)]
    pub wind: WindConfig,
    /// Measurement noise (its seed is `seed`).
    pub noise: Option<NoiseConfig>,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            control_period: None,
            integrator: Integrator::Rk4,
            gravity: aerobat_core::standard_gravity(),
            command_delay: 0,
            trace_every: 1,
            settling_threshold: aerobat_sim::DEFAULT_SETTLING_THRESHOLD,
            seed: 0,
            wind: WindConfig::default(),
            noise: None,
        }
    }
}

impl SimulationSpec {
    /// The simulator's settings for a run of `duration` s from `t0` with step `dt`.
    ///
    /// # Example
    /// ```
    /// let s = aerobat_scenario::SimulationSpec::default();
    /// assert_eq!(s.sim_config(1e-3, 0.0, 2.0).steps()?, 2000);
    /// # Ok::<(), aerobat_sim::SimError>(())
    /// ```
    #[must_use]
    pub fn sim_config(&self, dt: f64, t0: f64, duration: f64) -> aerobat_sim::SimConfig {
        let mut config = aerobat_sim::SimConfig::new(dt, duration)
            .with_t0(t0)
            .with_integrator(self.integrator)
            .with_decimation(self.trace_every)
            .with_settling_threshold(self.settling_threshold)
            .with_command_delay(self.command_delay);
        config.control_period = self.control_period;
        config.noise = self.noise.map(|n| NoiseConfig {
            seed: self.seed,
            ..n
        });
        config
    }
}

/// Monte Carlo perturbations (`[campaign]`, `aerobat campaign`): relative spreads s perturb a
/// parameter p to p·(1 + s·u), u uniform in [−1, 1); the plant is perturbed, the controller
/// keeps its model. Defaults: 100 runs, seed 1, no spread, success below 1 cm.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CampaignSpec {
    /// Default number of runs.
    pub runs: usize,
    /// Default master seed.
    pub seed: u64,
    /// Relative spread of the mass.
    pub mass: f64,
    /// Relative spread of each principal moment.
    pub inertia: f64,
    /// Relative spread of the arm length.
    pub arm_length: f64,
    /// Relative spread of the torque coefficient.
    pub torque_coefficient: f64,
    /// Ball radius of extra initial position error, m.
    pub initial_position: f64,
    /// Ball radius of extra initial velocity error, m/s.
    pub initial_velocity: f64,
    /// Half-width of extra initial twist, rad.
    pub initial_delta: f64,
    /// Upper bound of extra initial tilt, rad.
    pub initial_tilt: f64,
    /// Ball radius of constant wind, m/s.
    pub wind: f64,
    /// Final error below which a completed run is a success, m.
    pub success_error: f64,
}

impl Default for CampaignSpec {
    fn default() -> Self {
        Self {
            runs: 100,
            seed: 1,
            mass: 0.0,
            inertia: 0.0,
            arm_length: 0.0,
            torque_coefficient: 0.0,
            initial_position: 0.0,
            initial_velocity: 0.0,
            initial_delta: 0.0,
            initial_tilt: 0.0,
            wind: 0.0,
            success_error: 1e-2,
        }
    }
}

/// A validated scenario.
///
/// # Example
/// ```
/// use aerobat_scenario::Scenario;
/// let s = Scenario::from_toml_str("[trajectory]\nkind = \"hover\"\nposition = [0, 0, 1]\n")?;
/// assert_eq!(s.vehicle.mass, 0.8);
/// assert_eq!(s.simulation.dt, 1e-3);
/// # Ok::<(), aerobat_scenario::ScenarioError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name (used in output paths).
    pub name: String,
    /// One line.
    pub description: String,
    /// Simulated duration, s (None = the trajectory's planned span).
    pub duration: Option<f64>,
    /// The true vehicle (its motor lag included).
    pub vehicle: VehicleSpec,
    /// The trajectory.
    pub trajectory: TrajectoryConfig,
    /// The heading strategy.
    pub heading: HeadingConfig,
    /// The initial error.
    pub initial_error: InitialError,
    /// The controller: the kind and every law's poles.
    pub controller: ControllerConfig,
    /// The controller's model.
    pub model: ModelSpec,
    /// The simulation.
    pub simulation: SimulationSpec,
    /// Campaign perturbations.
    pub campaign: CampaignSpec,
    /// How the flight is pictured (`[output]`).
    pub output: OutputSpec,
}

impl Scenario {
    /// One line generated from the values (what `aerobat list` prints): the trajectory with its
    /// size and speed, and the initial error where there is one.
    ///
    /// # Example
    /// ```
    /// let s = aerobat_scenario::Scenario::resolve("hover")?;
    /// assert!(s.summary().contains("1.225 m offset"), "{}", s.summary());
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    #[must_use]
    pub fn summary(&self) -> String {
        let mut line = self.trajectory.describe(self.simulation.gravity.norm());
        let e = &self.initial_error;
        if e.position != Vector3::zeros() {
            line.push_str(&format!(
                ", from a {} m offset {}",
                brief(e.position.norm()),
                brief_vector(&e.position)
            ));
        }
        if e.delta != 0.0 {
            line.push_str(&format!(
                ", δ(0) = {}π",
                brief(e.delta / std::f64::consts::PI)
            ));
        }
        if e.tilt != 0.0 {
            line.push_str(&format!(", α(0) = {} rad", brief(e.tilt)));
        }
        line
    }

    /// Parses and validates a scenario from TOML text.
    ///
    /// # Example
    /// ```
    /// use aerobat_scenario::{Scenario, ScenarioError};
    /// let err = Scenario::from_toml_str("[trajectory]\nkind = \"hover\"\n[vehicle]\nmass = -1\n").unwrap_err();
    /// assert_eq!(err.path(), Some("vehicle.mass"));
    /// ```
    pub fn from_toml_str(src: &str) -> Result<Self, ScenarioError> {
        error::check_syntax(src)?;
        let file: raw::ScenarioFile = toml::from_str(src).map_err(|e| error::from_toml(src, &e))?;
        validate::scenario(file)
    }

    /// Deserializes and validates a scenario from any serde format whose data has the shape of
    /// the TOML file (tables as maps, arrays as sequences; e.g. JSON, or a Python dict through
    /// pythonize). A schema error names the key path as a TOML error does.
    ///
    /// # Example
    /// ```
    /// use aerobat_scenario::Scenario;
    /// let json = r#"{"trajectory": {"kind": "hover"}, "vehicle": {"mass": 1.2}}"#;
    /// let s = Scenario::from_deserializer(&mut serde_json::Deserializer::from_str(json))?;
    /// assert_eq!(s.vehicle.mass, 1.2);
    /// let bad = r#"{"trajectory": {"kind": "hover"}, "vehicle": {"mas": 1.2}}"#;
    /// let err = Scenario::from_deserializer(&mut serde_json::Deserializer::from_str(bad));
    /// assert_eq!(err.unwrap_err().path(), Some("vehicle.mas"));
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    pub fn from_deserializer<'de, D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Self, ScenarioError> {
        let file: raw::ScenarioFile =
            serde_path_to_error::deserialize(deserializer).map_err(|e| error::from_serde(&e))?;
        validate::scenario(file)
    }

    /// Reads and validates a scenario file; the name defaults to the file stem.
    ///
    /// # Example
    /// ```
    /// use aerobat_scenario::Scenario;
    /// let path = std::env::temp_dir().join("aerobat-doc-my-hover.toml");
    /// std::fs::write(&path, "[trajectory]\nkind = \"hover\"\n").unwrap();
    /// assert_eq!(Scenario::from_path(&path)?.name, "aerobat-doc-my-hover");
    /// # std::fs::remove_file(&path).ok();
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let src = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let mut scenario = Self::from_toml_str(&src)?;
        if scenario.name == validate::DEFAULT_NAME
            && let Some(stem) = path.file_stem().and_then(|s| s.to_str())
            && validate::is_name(stem)
        {
            scenario.name = stem.to_string();
        }
        Ok(scenario)
    }

    /// A built-in scenario by name, or else a `.toml` file at `name_or_path`.
    ///
    /// # Example
    /// ```
    /// let paper = aerobat_scenario::Scenario::resolve("paper")?;
    /// assert_eq!(paper.name, "paper");
    /// # Ok::<(), aerobat_scenario::ScenarioError>(())
    /// ```
    pub fn resolve(name_or_path: &str) -> Result<Self, ScenarioError> {
        if let Some(b) = builtin(name_or_path) {
            return b.scenario();
        }
        let path = Path::new(name_or_path);
        if path.extension().is_some_and(|e| e == "toml") || path.exists() {
            return Self::from_path(path);
        }
        Err(ScenarioError::UnknownScenario {
            name: name_or_path.to_string(),
            available: BUILTIN
                .iter()
                .map(|b| b.name)
                .collect::<Vec<_>>()
                .join(", "),
        })
    }
}

#[cfg(test)]
mod tests;
