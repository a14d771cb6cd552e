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
pub mod raw;
pub mod run;
mod summary;
mod validate;

use std::path::Path;

use aerobat_plant::VehicleSpec;
use nalgebra::{Matrix3, Vector3};

pub use aerobat_control::{ControllerConfig, ControllerKind, Pole};
pub use builtin::{BUILTIN, Builtin, builtin};
pub use error::ScenarioError;
pub use pictures::OutputSpec;
pub use run::{Overrides, Perturbation, Prepared};
pub use summary::{Failure, IntegralSummary, Summary, fly, is_interrupted, short};
pub(crate) use validate::controller_error;
pub use validate::{DEFAULT_DT, MASS_RANGE_KG, MAX_STEPS};

/// The position trajectory of a scenario (validated parameters).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Hold a position, m.
    Hover {
        /// Position, m.
        position: Vector3<f64>,
    },
    /// A C⁶ rest-to-rest line.
    Line {
        /// Start, m.
        start: Vector3<f64>,
        /// End, m.
        end: Vector3<f64>,
        /// When the move starts, s.
        start_time: f64,
        /// How long it takes, s.
        move_duration: f64,
    },
    /// A circle at constant speed.
    Circle {
        /// Center, m.
        center: Vector3<f64>,
        /// Plane normal (non-zero).
        normal: Vector3<f64>,
        /// Radius, m.
        radius: f64,
        /// Speed, m/s.
        speed: f64,
    },
    /// A vertical loop in the x–z plane, starting at the bottom moving +x.
    Loop {
        /// Center, m.
        center: Vector3<f64>,
        /// Radius, m.
        radius: f64,
        /// Centripetal acceleration, m/s² (> g: upside down at the top).
        centripetal_acceleration: f64,
    },
    /// A helix about the direction of travel.
    BarrelRoll {
        /// A point on the roll axis, m.
        axis_point: Vector3<f64>,
        /// Direction of travel (not vertical).
        direction: Vector3<f64>,
        /// Roll radius, m.
        radius: f64,
        /// Forward speed, m/s.
        forward_speed: f64,
        /// Centripetal acceleration of the roll, m/s² (roll rate √(a/ρ)).
        centripetal_acceleration: f64,
    },
    /// The lemniscate of Gerono.
    FigureEight {
        /// Center, m.
        center: Vector3<f64>,
        /// Half width along x, m.
        half_width: f64,
        /// Period, s.
        period: f64,
    },
    /// The paper's curtate cycloid with a climb.
    Cycloid {
        /// Rolling radius, m.
        rolling_radius: f64,
        /// Tracing radius, m.
        tracing_radius: f64,
        /// Period, s.
        period: f64,
        /// Climb, m.
        climb: f64,
        /// Climb start, s.
        climb_start: f64,
        /// Climb duration, s.
        climb_duration: f64,
        /// Origin offset, m.
        origin: Vector3<f64>,
    },
    /// Minimum snap through waypoints.
    Waypoints {
        /// The waypoints, m.
        points: Vec<Vector3<f64>>,
        /// How segment durations are chosen.
        timing: Timing,
        /// Closed loop.
        closed: bool,
    },
}

impl Shape {
    /// The kind name used in files.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Hover { .. } => "hover",
            Self::Line { .. } => "line",
            Self::Circle { .. } => "circle",
            Self::Loop { .. } => "loop",
            Self::BarrelRoll { .. } => "barrel-roll",
            Self::FigureEight { .. } => "figure-eight",
            Self::Cycloid { .. } => "cycloid",
            Self::Waypoints { .. } => "waypoints",
        }
    }
}

/// Segment timing of a minimum-snap trajectory.
#[derive(Debug, Clone, PartialEq)]
pub enum Timing {
    /// From speed and acceleration limits (m/s, m/s²).
    Limits {
        /// v_max, m/s.
        max_speed: f64,
        /// a_max, m/s².
        max_acceleration: f64,
    },
    /// Explicit durations, s.
    Durations(Vec<f64>),
}

/// The trajectory: a shape and an optional slow-down factor.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySpec {
    /// The shape.
    pub shape: Shape,
    /// Fly it `slowdown` times slower (None = as planned).
    pub slowdown: Option<f64>,
}

/// The heading strategy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeadingSpec {
    /// ē_x along the velocity (the paper's §5).
    Velocity,
    /// ē_x along the projection of a fixed world direction.
    Fixed(Vector3<f64>),
    /// Parallel transport from an initial world direction.
    MinimalRotation(Vector3<f64>),
}

/// The initial error with respect to the reference at t₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialError {
    /// d(0) = r(0) − r_R(0), world, m.
    pub position: Vector3<f64>,
    /// ḋ(0), world, m/s.
    pub velocity: Vector3<f64>,
    /// δ(0), rad.
    pub delta: f64,
    /// α(0), rad.
    pub tilt: f64,
    /// Tilt axis in reference coordinates (horizontal unit vector).
    pub tilt_axis: Vector3<f64>,
    /// Body-rate error, rad/s, body coordinates.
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

/// The controller's model of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    /// kg.
    pub mass: f64,
    /// kg·m².
    pub inertia: Matrix3<f64>,
}

/// Wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindSpec {
    /// None.
    Calm,
    /// Constant, m/s.
    Constant(Vector3<f64>),
    /// mean + amplitude·sin(ω t + φ).
    Gust {
        /// m/s.
        mean: Vector3<f64>,
        /// m/s.
        amplitude: Vector3<f64>,
        /// rad/s.
        angular_frequency: f64,
        /// rad.
        phase: f64,
    },
    /// Dryden turbulence about a mean wind at an altitude.
    Dryden {
        /// m/s.
        mean: Vector3<f64>,
        /// m.
        altitude: f64,
    },
}

/// Measurement noise standard deviations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseSpec {
    /// m.
    pub position_std: f64,
    /// m/s.
    pub velocity_std: f64,
    /// rad.
    pub attitude_std: f64,
    /// rad/s.
    pub omega_std: f64,
}

/// How the closed loop is simulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSpec {
    /// Integration step, s.
    pub dt: f64,
    /// Sampled-data period, s (None = continuous-time feedback).
    pub control_period: Option<f64>,
    /// RK4 (true) or explicit Euler (false).
    pub rk4: bool,
    /// Gravity, world, m/s².
    pub gravity: Vector3<f64>,
    /// Command delay in control periods.
    pub command_delay: usize,
    /// Keep every n-th row in the trace.
    pub trace_every: usize,
    /// Settling threshold, m.
    pub settling_threshold: f64,
    /// Seed of noise and turbulence.
    pub seed: u64,
    /// Wind.
    pub wind: WindSpec,
    /// Measurement noise.
    pub noise: Option<NoiseSpec>,
}

/// Monte Carlo perturbations (`aerobat campaign`): relative spreads s perturb a parameter p to
/// p·(1 + s·u), u uniform in [−1, 1); the plant is perturbed, the controller keeps its model.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// The true vehicle.
    pub vehicle: VehicleSpec,
    /// Motor lag time constant, s (None = instantaneous rotors).
    pub motor_time_constant: Option<f64>,
    /// The trajectory.
    pub trajectory: TrajectorySpec,
    /// The heading strategy.
    pub heading: HeadingSpec,
    /// The initial error.
    pub initial_error: InitialError,
    /// The controller: the kind and every law's poles.
    pub controller: ControllerConfig,
    /// The controller's model (None = the vehicle's mass and inertia).
    pub model: Option<ModelSpec>,
    /// The simulation.
    pub simulation: SimulationSpec,
    /// Campaign perturbations.
    pub campaign: CampaignSpec,
    /// How the flight is pictured (`[output]`).
    pub output: OutputSpec,
}

/// `v` with at most three decimals, trailing zeros dropped (1.2247 → "1.225", 2.0 → "2").
fn brief(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn brief_vector(v: &Vector3<f64>) -> String {
    format!("({}, {}, {})", brief(v.x), brief(v.y), brief(v.z))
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
        let g = self.simulation.gravity.norm();
        let in_g = |a: f64| {
            if g > 0.0 {
                format!("{} g", brief(a / g))
            } else {
                format!("{} m/s²", brief(a))
            }
        };
        let mut line = match &self.trajectory.shape {
            Shape::Hover { position } => format!("hover at {} m", brief_vector(position)),
            Shape::Line {
                start,
                end,
                move_duration,
                ..
            } => format!(
                "line from {} to {} m in {} s",
                brief_vector(start),
                brief_vector(end),
                brief(*move_duration)
            ),
            Shape::Circle { radius, speed, .. } => {
                format!(
                    "circle of radius {} m at {} m/s",
                    brief(*radius),
                    brief(*speed)
                )
            }
            Shape::Loop {
                radius,
                centripetal_acceleration,
                ..
            } => format!(
                "vertical loop of radius {} m at {}",
                brief(*radius),
                in_g(*centripetal_acceleration)
            ),
            Shape::BarrelRoll {
                radius,
                forward_speed,
                centripetal_acceleration,
                ..
            } => format!(
                "barrel roll of radius {} m at {}, {} m/s forward",
                brief(*radius),
                in_g(*centripetal_acceleration),
                brief(*forward_speed)
            ),
            Shape::FigureEight {
                half_width, period, ..
            } => format!(
                "figure-eight of half-width {} m, period {} s",
                brief(*half_width),
                brief(*period)
            ),
            Shape::Cycloid {
                rolling_radius,
                tracing_radius,
                period,
                climb,
                ..
            } => format!(
                "curtate cycloid (rolling radius {} m, tracing radius {} m, period {} s) climbing {} m",
                brief(*rolling_radius),
                brief(*tracing_radius),
                brief(*period),
                brief(*climb)
            ),
            Shape::Waypoints { points, closed, .. } => format!(
                "minimum snap through {} waypoints{}",
                points.len(),
                if *closed { ", closed" } else { "" }
            ),
        };
        if let Some(f) = self.trajectory.slowdown {
            line.push_str(&format!(", {}x slower", brief(f)));
        }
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
