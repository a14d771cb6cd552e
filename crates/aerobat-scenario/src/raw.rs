//! The scenario file as written: serde structs mirroring the TOML tables of
//! `docs/scenario-format.md` one to one, every table with `deny_unknown_fields`, every key
//! optional (defaults and physical checks are applied afterwards by the `validate` module).
//! Keys that only some kinds use (e.g. `radius` of a circle) live in one flat struct per table;
//! the validation rejects keys that the chosen kind does not read.

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};

/// A 3-vector as written: `[x, y, z]`, exactly three numbers (a longer list is refused with its
/// length, as a shorter one is, rather than cut to three).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vec3(pub [f64; 3]);

/// The whole file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// `name`.
    pub name: Option<String>,
    /// `description`.
    pub description: Option<String>,
    /// `duration`, s.
    pub duration: Option<f64>,
    /// `[vehicle]`.
    pub vehicle: Option<VehicleFile>,
    /// `[trajectory]`.
    pub trajectory: Option<TrajectoryFile>,
    /// `[heading]`.
    pub heading: Option<HeadingFile>,
    /// `[initial_error]`.
    pub initial_error: Option<InitialErrorFile>,
    /// `[controller]` (the control crate's own configuration).
    pub controller: Option<aerobat_control::ControllerConfig>,
    /// `[model]`.
    pub model: Option<ModelFile>,
    /// `[simulation]`.
    pub simulation: Option<SimulationFile>,
    /// `[campaign]`.
    pub campaign: Option<CampaignFile>,
    /// `[output]`.
    pub output: Option<crate::pictures::OutputSpec>,
}

/// `[vehicle]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// kg.
    pub mass: Option<f64>,
    /// kg·m², diagonal or 3×3.
    pub inertia: Option<InertiaFile>,
    /// m.
    pub arm_length: Option<f64>,
    /// m.
    pub torque_coefficient: Option<f64>,
    /// "plus" | "x".
    pub layout: Option<String>,
    /// N.
    pub rotor_force_min: Option<f64>,
    /// N.
    pub rotor_force_max: Option<f64>,
    /// "prioritized" | "clamp".
    pub saturation_policy: Option<String>,
    /// s.
    pub motor_time_constant: Option<f64>,
    /// kg/s, one number or three.
    pub drag: Option<DragFile>,
}

/// `[model]`: the controller's own model.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// kg.
    pub mass: Option<f64>,
    /// kg·m².
    pub inertia: Option<InertiaFile>,
}

/// `[trajectory]`: `kind` and the union of every kind's keys.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryFile {
    /// The kind.
    pub kind: Option<String>,
    /// hover: position, m.
    pub position: Option<Vec3>,
    /// line: start, m.
    pub start: Option<Vec3>,
    /// line: end, m.
    pub end: Option<Vec3>,
    /// line: start time, s.
    pub start_time: Option<f64>,
    /// line: duration of the move, s.
    pub move_duration: Option<f64>,
    /// circle, loop, figure-eight: center, m.
    pub center: Option<Vec3>,
    /// circle: normal of the plane.
    pub normal: Option<Vec3>,
    /// circle, loop, barrel-roll: radius, m.
    pub radius: Option<f64>,
    /// circle: speed, m/s.
    pub speed: Option<f64>,
    /// loop, barrel-roll: centripetal acceleration, m/s².
    pub centripetal_acceleration: Option<f64>,
    /// barrel-roll: a point on the roll axis, m.
    pub axis_point: Option<Vec3>,
    /// barrel-roll: direction of travel.
    pub direction: Option<Vec3>,
    /// barrel-roll: forward speed, m/s.
    pub forward_speed: Option<f64>,
    /// figure-eight: half width, m.
    pub half_width: Option<f64>,
    /// figure-eight, cycloid: period, s.
    pub period: Option<f64>,
    /// cycloid: rolling radius, m.
    pub rolling_radius: Option<f64>,
    /// cycloid: tracing radius, m.
    pub tracing_radius: Option<f64>,
    /// cycloid: climb, m.
    pub climb: Option<f64>,
    /// cycloid: climb start, s.
    pub climb_start: Option<f64>,
    /// cycloid: climb duration, s.
    pub climb_duration: Option<f64>,
    /// cycloid: origin, m.
    pub origin: Option<Vec3>,
    /// waypoints: the points, m.
    pub points: Option<Vec<Vec3>>,
    /// waypoints: speed limit for the time allocation, m/s.
    pub max_speed: Option<f64>,
    /// waypoints: acceleration limit for the time allocation, m/s².
    pub max_acceleration: Option<f64>,
    /// waypoints: explicit segment durations, s.
    pub durations: Option<Vec<f64>>,
    /// waypoints: closed loop.
    pub closed: Option<bool>,
    /// every kind: slow the trajectory down by this factor (≥ 1 slows).
    pub slowdown: Option<f64>,
}

/// `[heading]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadingFile {
    /// "velocity" | "fixed" | "minimal-rotation".
    pub kind: Option<String>,
    /// fixed, minimal-rotation: the (initial) heading direction, world coordinates.
    pub direction: Option<Vec3>,
}

/// `[initial_error]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialErrorFile {
    /// d(0), m, world.
    pub position: Option<Vec3>,
    /// ḋ(0), m/s, world.
    pub velocity: Option<Vec3>,
    /// δ(0), rad.
    pub delta: Option<f64>,
    /// α(0), rad.
    pub tilt: Option<f64>,
    /// Axis of the tilt, reference coordinates (horizontal).
    pub tilt_axis: Option<Vec3>,
    /// Body-rate error, rad/s, body.
    pub omega: Option<Vec3>,
}

/// `[simulation]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationFile {
    /// s.
    pub dt: Option<f64>,
    /// s.
    pub control_period: Option<f64>,
    /// "rk4" | "euler".
    pub integrator: Option<String>,
    /// m/s², world.
    pub gravity: Option<Vec3>,
    /// Whole control periods.
    pub command_delay: Option<u64>,
    /// Keep every n-th row in trace.csv.
    pub trace_every: Option<u64>,
    /// m.
    pub settling_threshold: Option<f64>,
    /// Seed of noise and turbulence.
    pub seed: Option<u64>,
    /// `[simulation.wind]`.
    pub wind: Option<WindFile>,
    /// `[simulation.noise]`.
    pub noise: Option<NoiseFile>,
}

/// `[simulation.wind]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindFile {
    /// "calm" | "constant" | "gust" | "dryden".
    pub kind: Option<String>,
    /// constant: velocity; gust, dryden: mean velocity, m/s.
    pub velocity: Option<Vec3>,
    /// gust: amplitude, m/s.
    pub amplitude: Option<Vec3>,
    /// gust: angular frequency, rad/s.
    pub angular_frequency: Option<f64>,
    /// gust: phase, rad.
    pub phase: Option<f64>,
    /// dryden: altitude, m.
    pub altitude: Option<f64>,
}

/// `[simulation.noise]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseFile {
    /// m.
    pub position_std: Option<f64>,
    /// m/s.
    pub velocity_std: Option<f64>,
    /// rad.
    pub attitude_std: Option<f64>,
    /// rad/s.
    pub omega_std: Option<f64>,
}

/// `[campaign]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// Number of runs.
    pub runs: Option<u64>,
    /// Master seed.
    pub seed: Option<u64>,
    /// Relative spread of the vehicle mass.
    pub mass: Option<f64>,
    /// Relative spread of each principal moment of inertia.
    pub inertia: Option<f64>,
    /// Relative spread of the arm length.
    pub arm_length: Option<f64>,
    /// Relative spread of the torque coefficient.
    pub torque_coefficient: Option<f64>,
    /// Radius of the ball of extra initial position errors, m.
    pub initial_position: Option<f64>,
    /// Radius of the ball of extra initial velocity errors, m/s.
    pub initial_velocity: Option<f64>,
    /// Half-width of the uniform extra initial twist error, rad.
    pub initial_delta: Option<f64>,
    /// Upper bound of the extra initial tilt (random horizontal axis), rad.
    pub initial_tilt: Option<f64>,
    /// Radius of the ball of constant wind velocities, m/s.
    pub wind: Option<f64>,
    /// Final position error below which a completed run counts as a success, m.
    pub success_error: Option<f64>,
}

/// `inertia = [Ixx, Iyy, Izz]` or `[[..], [..], [..]]`: a list of numbers or of rows.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaFile(pub Vec<NumberOrRow>);

/// One entry of an inertia list.
#[derive(Debug, Clone, PartialEq)]
pub enum NumberOrRow {
    /// A number (diagonal form).
    Number(f64),
    /// A row (matrix form).
    Row(Vec<f64>),
}

/// `drag = 0.1` or `drag = [dx, dy, dz]`.
#[derive(Debug, Clone, PartialEq)]
pub enum DragFile {
    /// The same coefficient on every body axis.
    Uniform(f64),
    /// One coefficient per body axis.
    PerAxis(Vec<f64>),
}

/// Numbers as f64 from TOML integers or floats.
fn number_from_i64<E: de::Error>(v: i64) -> Result<f64, E> {
    Ok(v as f64)
}

impl<'de> Deserialize<'de> for NumberOrRow {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct EntryVisitor;
        impl<'de> Visitor<'de> for EntryVisitor {
            type Value = NumberOrRow;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a number or a row of numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumberOrRow, E> {
                Ok(NumberOrRow::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumberOrRow, E> {
                number_from_i64(v).map(NumberOrRow::Number)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumberOrRow, E> {
                Ok(NumberOrRow::Number(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<NumberOrRow, A::Error> {
                let mut row = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    row.push(v);
                }
                Ok(NumberOrRow::Row(row))
            }
        }
        deserializer.deserialize_any(EntryVisitor)
    }
}

impl<'de> Deserialize<'de> for Vec3 {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Vec3Visitor;
        impl<'de> Visitor<'de> for Vec3Visitor {
            type Value = Vec3;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("an array of length 3")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec3, A::Error> {
                let mut v = [0.0; 3];
                let mut len = 0;
                while let Some(x) = seq.next_element::<f64>()? {
                    if let Some(slot) = v.get_mut(len) {
                        *slot = x;
                    }
                    len += 1;
                }
                if len == 3 {
                    Ok(Vec3(v))
                } else {
                    Err(de::Error::invalid_length(len, &self))
                }
            }
        }
        deserializer.deserialize_seq(Vec3Visitor)
    }
}

impl<'de> Deserialize<'de> for InertiaFile {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct InertiaVisitor;
        impl<'de> Visitor<'de> for InertiaVisitor {
            type Value = InertiaFile;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("[Ixx, Iyy, Izz] or a 3x3 matrix [[..], [..], [..]]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<InertiaFile, A::Error> {
                let mut entries = Vec::new();
                while let Some(v) = seq.next_element::<NumberOrRow>()? {
                    entries.push(v);
                }
                Ok(InertiaFile(entries))
            }
        }
        deserializer.deserialize_seq(InertiaVisitor)
    }
}

impl<'de> Deserialize<'de> for DragFile {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct DragVisitor;
        impl<'de> Visitor<'de> for DragVisitor {
            type Value = DragFile;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a number or [dx, dy, dz]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<DragFile, E> {
                Ok(DragFile::Uniform(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<DragFile, E> {
                number_from_i64(v).map(DragFile::Uniform)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<DragFile, E> {
                Ok(DragFile::Uniform(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<DragFile, A::Error> {
                let mut row = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    row.push(v);
                }
                Ok(DragFile::PerAxis(row))
            }
        }
        deserializer.deserialize_any(DragVisitor)
    }
}
