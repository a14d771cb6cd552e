//! From the file as written ([`super::raw`]) to a validated [`Scenario`]: defaults applied,
//! keys a kind does not read rejected, every number checked finite and in range, with errors
//! that name the key path and say what is allowed.

use aerobat_core::{RigidBodyParams, STANDARD_GRAVITY, standard_gravity};
use aerobat_plant::{Layout, PlantError, QuadrotorParams, SaturationPolicy, VehicleSpec};
use nalgebra::{Matrix3, Vector3};

use aerobat_control::{ControlDesignError, ControllerConfig, ControllerConfigError, Pole};

use super::raw::{self, DragFile, InertiaFile, NumberOrRow, Vec3};
use super::{
    CampaignSpec, HeadingSpec, InitialError, ModelSpec, NoiseSpec, Scenario, ScenarioError, Shape,
    SimulationSpec, Timing, TrajectorySpec, WindSpec,
};

/// The name of a scenario that does not set one.
pub(crate) const DEFAULT_NAME: &str = "scenario";

/// The default integration step, s.
pub const DEFAULT_DT: f64 = 1e-3;

/// The largest number of integration steps a scenario may ask for.
pub const MAX_STEPS: f64 = 1e8;

type Result<T> = core::result::Result<T, ScenarioError>;

fn invalid<T>(path: &str, reason: impl Into<String>) -> Result<T> {
    Err(ScenarioError::invalid(path, reason))
}

/// `v` for a message: plain decimals for ordinary magnitudes, `{:e}` for the rest, so that
/// 1e308 or 5e-324 do not print as 300 digits.
pub(crate) fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn finite(path: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        invalid(path, format!("must be a finite number, got {}", short(v)))
    }
}

fn positive(path: &str, v: f64) -> Result<f64> {
    finite(path, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        invalid(path, format!("must be positive, got {}", short(v)))
    }
}

fn non_negative(path: &str, v: f64) -> Result<f64> {
    finite(path, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        invalid(path, format!("must not be negative, got {}", short(v)))
    }
}

/// The largest gravity a scenario may set, m/s² (about 100 g): beyond it the reference's
/// r̈_R − g and the vehicle's weight leave the range where a flight means anything (gravity
/// −1e308 overflowed in planning and was blamed on the trajectory).
pub const MAX_GRAVITY: f64 = 1e3;

/// The mass range a vehicle (or the controller's model) may have, kg: a milligram to a thousand
/// tonnes. Beyond it the products the laws form (m·g, m·r⁽⁴⁾) leave double precision — mass
/// 1e308 overflowed to a non-finite wrench at t = 0, a subnormal 5e-324 gave no thrust at all.
pub const MASS_RANGE_KG: (f64, f64) = (1e-6, 1e6);

fn mass(path: &str, m: f64) -> Result<f64> {
    positive(path, m)?;
    let (lo, hi) = MASS_RANGE_KG;
    if !(lo..=hi).contains(&m) {
        return invalid(
            path,
            format!("must lie between {lo:e} and {hi:e} kg, got {m:e} kg"),
        );
    }
    Ok(m)
}

/// Refuses rotors that cannot hold the vehicle in hover: N·F_max ≤ m·‖g‖ (it can only fall) or
/// N·F_min > m·‖g‖ (it can only climb). The reference's own rotor forces are checked against
/// the limits when the run is planned.
fn rotors_hover(vehicle: &VehicleSpec, gravity: &Vector3<f64>) -> Result<()> {
    let weight = vehicle.mass * gravity.norm();
    let rotors = 4.0;
    if rotors * vehicle.rotor_force_max <= weight {
        return invalid(
            "vehicle.rotor_force_max",
            format!(
                "4 rotors of at most {} N lift {} N, not more than the weight m·|g| = {} N; the vehicle cannot hover",
                short(vehicle.rotor_force_max),
                short(rotors * vehicle.rotor_force_max),
                short(weight)
            ),
        );
    }
    if rotors * vehicle.rotor_force_min > weight {
        return invalid(
            "vehicle.rotor_force_min",
            format!(
                "4 rotors of at least {} N push {} N, more than the weight m·|g| = {} N; the vehicle cannot hover",
                short(vehicle.rotor_force_min),
                short(rotors * vehicle.rotor_force_min),
                short(weight)
            ),
        );
    }
    Ok(())
}

fn vector(path: &str, v: [f64; 3]) -> Result<Vector3<f64>> {
    for (i, c) in v.iter().enumerate() {
        finite(&format!("{path}[{i}]"), *c)?;
    }
    Ok(Vector3::from(v))
}

fn direction(path: &str, v: [f64; 3]) -> Result<Vector3<f64>> {
    let v = vector(path, v)?;
    let n = v.norm();
    if n > 1e-9 && n.is_finite() {
        Ok(v)
    } else {
        invalid(path, "must be a non-zero direction")
    }
}

fn join(prefix: &str, key: &str) -> String {
    format!("{prefix}.{key}")
}

/// Rejects keys that `kind` does not read: `present` lists the keys set in the table.
fn only(table: &str, kind: &str, present: &[(&'static str, bool)], allowed: &[&str]) -> Result<()> {
    for (key, set) in present {
        if *set && !allowed.contains(key) {
            let allowed = if allowed.is_empty() {
                "none".to_string()
            } else {
                allowed.join(", ")
            };
            return Err(ScenarioError::Key {
                path: join(table, key),
                message: format!("not used by kind \"{kind}\"; its keys are: {allowed}"),
            });
        }
    }
    Ok(())
}

/// Whether `n` may name a scenario (and so its output folder): non-empty, letters, digits, '-',
/// '_' and '.', not starting with '.' (no hidden folder, no `..`).
pub(crate) fn is_name(n: &str) -> bool {
    !n.is_empty()
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        && !n.starts_with('.')
}

/// Validates a parsed file.
pub(crate) fn scenario(file: raw::ScenarioFile) -> Result<Scenario> {
    let name = match file.name {
        Some(n) => {
            let n = n.trim().to_string();
            if !is_name(&n) {
                return invalid(
                    "name",
                    format!(
                        "must be non-empty and use only letters, digits, '-', '_' and '.' (it names the output folder), got \"{n}\""
                    ),
                );
            }
            n
        }
        None => DEFAULT_NAME.to_string(),
    };
    let duration = file.duration.map(|d| positive("duration", d)).transpose()?;
    let (vehicle, motor_time_constant) = vehicle(file.vehicle.unwrap_or_default())?;
    let Some(trajectory_file) = file.trajectory else {
        return Err(ScenarioError::Key {
            path: "trajectory".to_string(),
            message: "missing table; every scenario needs [trajectory] with a kind (hover, line, circle, loop, barrel-roll, figure-eight, cycloid, waypoints)".to_string(),
        });
    };
    let trajectory = trajectory(trajectory_file)?;
    let heading = heading(file.heading.unwrap_or_default())?;
    let initial_error = initial_error(file.initial_error.unwrap_or_default())?;
    let controller = controller(file.controller.unwrap_or_default())?;
    let model = file.model.map(|m| model(m, &vehicle)).transpose()?;
    let simulation = simulation(file.simulation.unwrap_or_default())?;
    rotors_hover(&vehicle, &simulation.gravity)?;
    if let Some(d) = duration
        && d / simulation.dt > MAX_STEPS
    {
        return invalid(
            "duration",
            format!(
                "needs {:.3e} steps of simulation.dt = {} s; at most {MAX_STEPS:e} are allowed",
                d / simulation.dt,
                simulation.dt
            ),
        );
    }
    let campaign = campaign(file.campaign.unwrap_or_default())?;
    Ok(Scenario {
        name,
        description: file.description.unwrap_or_default().trim().to_string(),
        duration,
        vehicle,
        motor_time_constant,
        trajectory,
        heading,
        initial_error,
        controller,
        model,
        simulation,
        campaign,
        output: file.output.unwrap_or_default().validated()?,
    })
}

/// The range of a principal moment of inertia (and the largest entry of the matrix), kg·m²:
/// beyond it the torques and angular accelerations the laws form leave double precision, as the
/// mass range does for forces (an inertia of 1e308 loaded and failed at t = 0).
pub const INERTIA_RANGE_KG_M2: (f64, f64) = (1e-12, 1e6);

fn inertia(path: &str, file: &InertiaFile) -> Result<Matrix3<f64>> {
    let m = inertia_entries(path, file)?;
    let (lo, hi) = INERTIA_RANGE_KG_M2;
    for i in 0..3 {
        let d = m[(i, i)];
        if d > 0.0 && d < lo {
            return invalid(
                path,
                format!("a principal moment must be at least {lo:e} kg·m², got {d:e}"),
            );
        }
    }
    let largest = m.amax();
    if largest > hi {
        return invalid(
            path,
            format!("entries must not exceed {hi:e} kg·m², got {largest:e}"),
        );
    }
    Ok(m)
}

/// The 3×3 inertia of a file entry, every number finite (positivity is the rigid body's check).
fn inertia_entries(path: &str, file: &InertiaFile) -> Result<Matrix3<f64>> {
    const SHAPE: &str = "must be [Ixx, Iyy, Izz] (kg·m²) or a 3x3 matrix [[..], [..], [..]]";
    let entries = &file.0;
    if entries.len() != 3 {
        return invalid(path, format!("{SHAPE}, got {} entries", entries.len()));
    }
    let mut m = Matrix3::zeros();
    match entries.as_slice() {
        [
            NumberOrRow::Number(a),
            NumberOrRow::Number(b),
            NumberOrRow::Number(c),
        ] => {
            for (i, v) in [a, b, c].into_iter().enumerate() {
                m[(i, i)] = finite(&format!("{path}[{i}]"), *v)?;
            }
        }
        rows => {
            for (i, row) in rows.iter().enumerate() {
                let NumberOrRow::Row(row) = row else {
                    return invalid(path, format!("{SHAPE}; do not mix numbers and rows"));
                };
                if row.len() != 3 {
                    return invalid(
                        &format!("{path}[{i}]"),
                        format!(
                            "a row of the 3x3 inertia needs 3 numbers, got {}",
                            row.len()
                        ),
                    );
                }
                for (j, v) in row.iter().enumerate() {
                    m[(i, j)] = finite(&format!("{path}[{i}][{j}]"), *v)?;
                }
            }
        }
    }
    Ok(m)
}

/// Maps a plant parameter error to the key it came from.
fn plant_error(prefix: &str, err: &PlantError) -> ScenarioError {
    use aerobat_core::ParamError;
    let key = match err {
        PlantError::RigidBody(ParamError::NonFinite { name })
        | PlantError::RigidBody(ParamError::NonPositive { name, .. }) => *name,
        PlantError::RigidBody(_) => "inertia",
        PlantError::NonFinite { name }
        | PlantError::NonPositive { name, .. }
        | PlantError::Negative { name, .. } => match *name {
            "body_drag" => "drag",
            "thrust_weight" | "roll_pitch_weight" => "saturation_policy",
            n => n,
        },
        PlantError::SingularGeometry { .. } => "layout",
        PlantError::InvalidLimits { .. } => "rotor_force_min",
        PlantError::WindWithoutDrag => "drag",
    };
    ScenarioError::invalid(join(prefix, key), err.to_string())
}

fn vehicle(file: raw::VehicleFile) -> Result<(VehicleSpec, Option<f64>)> {
    let p = "vehicle";
    let mut spec = VehicleSpec::reference();
    if let Some(m) = file.mass {
        spec.mass = mass(&join(p, "mass"), m)?;
    }
    if let Some(i) = &file.inertia {
        spec.inertia = inertia(&join(p, "inertia"), i)?;
    }
    if let Some(a) = file.arm_length {
        spec.arm_length = positive(&join(p, "arm_length"), a)?;
    }
    if let Some(b) = file.torque_coefficient {
        spec.torque_coefficient = positive(&join(p, "torque_coefficient"), b)?;
    }
    if let Some(layout) = &file.layout {
        spec.layout = match layout.as_str() {
            "plus" | "+" => Layout::Plus,
            "x" => Layout::X,
            other => {
                return invalid(
                    &join(p, "layout"),
                    format!("must be \"plus\" or \"x\", got \"{other}\""),
                );
            }
        };
    }
    if let Some(min) = file.rotor_force_min {
        spec.rotor_force_min = finite(&join(p, "rotor_force_min"), min)?;
    }
    if let Some(max) = file.rotor_force_max {
        spec.rotor_force_max = finite(&join(p, "rotor_force_max"), max)?;
    }
    if !(spec.rotor_force_max > 0.0) {
        return invalid(
            &join(p, "rotor_force_max"),
            format!(
                "must be positive (a rotor that cannot push up cannot lift the vehicle), got {} N",
                short(spec.rotor_force_max)
            ),
        );
    }
    if !(spec.rotor_force_min < spec.rotor_force_max) {
        return invalid(
            &join(p, "rotor_force_max"),
            format!(
                "must be greater than rotor_force_min ({} N), got {} N",
                spec.rotor_force_min, spec.rotor_force_max
            ),
        );
    }
    if let Some(policy) = &file.saturation_policy {
        spec.saturation_policy = match policy.as_str() {
            "prioritized" => SaturationPolicy::default(),
            "clamp" => SaturationPolicy::Clamp,
            other => {
                return invalid(
                    &join(p, "saturation_policy"),
                    format!("must be \"prioritized\" or \"clamp\", got \"{other}\""),
                );
            }
        };
    }
    if let Some(drag) = &file.drag {
        let path = join(p, "drag");
        spec.body_drag = match drag {
            DragFile::Uniform(d) => [non_negative(&path, *d)?; 3],
            DragFile::PerAxis(v) if v.len() == 3 => {
                let mut out = [0.0; 3];
                for (i, d) in v.iter().enumerate() {
                    out[i] = non_negative(&format!("{path}[{i}]"), *d)?;
                }
                out
            }
            DragFile::PerAxis(v) => {
                return invalid(
                    &path,
                    format!(
                        "must be one number or [dx, dy, dz] (kg/s), got {} entries",
                        v.len()
                    ),
                );
            }
        };
    }
    let lag = file
        .motor_time_constant
        .map(|t| positive(&join(p, "motor_time_constant"), t))
        .transpose()?;
    QuadrotorParams::from_spec(&spec).map_err(|e| plant_error(p, &e))?;
    Ok((spec, lag))
}

fn model(file: raw::ModelFile, vehicle: &VehicleSpec) -> Result<ModelSpec> {
    let mass = file
        .mass
        .map(|m| mass("model.mass", m))
        .transpose()?
        .unwrap_or(vehicle.mass);
    let inertia = file
        .inertia
        .as_ref()
        .map(|i| inertia("model.inertia", i))
        .transpose()?
        .unwrap_or(vehicle.inertia);
    RigidBodyParams::new(mass, inertia).map_err(|e| {
        let key = match e {
            aerobat_core::ParamError::NonFinite { name }
            | aerobat_core::ParamError::NonPositive { name, .. } => name,
            _ => "inertia",
        };
        ScenarioError::invalid(join("model", key), e.to_string())
    })?;
    Ok(ModelSpec { mass, inertia })
}

fn trajectory(t: raw::TrajectoryFile) -> Result<TrajectorySpec> {
    let p = "trajectory";
    let present = [
        ("position", t.position.is_some()),
        ("start", t.start.is_some()),
        ("end", t.end.is_some()),
        ("start_time", t.start_time.is_some()),
        ("move_duration", t.move_duration.is_some()),
        ("center", t.center.is_some()),
        ("normal", t.normal.is_some()),
        ("radius", t.radius.is_some()),
        ("speed", t.speed.is_some()),
        (
            "centripetal_acceleration",
            t.centripetal_acceleration.is_some(),
        ),
        ("axis_point", t.axis_point.is_some()),
        ("direction", t.direction.is_some()),
        ("forward_speed", t.forward_speed.is_some()),
        ("half_width", t.half_width.is_some()),
        ("period", t.period.is_some()),
        ("rolling_radius", t.rolling_radius.is_some()),
        ("tracing_radius", t.tracing_radius.is_some()),
        ("climb", t.climb.is_some()),
        ("climb_start", t.climb_start.is_some()),
        ("climb_duration", t.climb_duration.is_some()),
        ("origin", t.origin.is_some()),
        ("points", t.points.is_some()),
        ("max_speed", t.max_speed.is_some()),
        ("max_acceleration", t.max_acceleration.is_some()),
        ("durations", t.durations.is_some()),
        ("closed", t.closed.is_some()),
    ];
    let kinds =
        "hover, line, circle, loop, barrel-roll, figure-eight, cycloid (or paper), waypoints";
    let Some(kind) = t.kind.as_deref() else {
        return Err(ScenarioError::Key {
            path: join(p, "kind"),
            message: format!("missing; one of: {kinds}"),
        });
    };
    let path = |k: &str| join(p, k);
    let vec_or = |k: &str, v: Option<Vec3>, d: [f64; 3]| vector(&path(k), v.map_or(d, |v| v.0));
    let pos_or = |k: &str, v: Option<f64>, d: f64| positive(&path(k), v.unwrap_or(d));
    let two_g = 2.0 * STANDARD_GRAVITY;
    let shape = match kind {
        "hover" => {
            only(p, kind, &present, &["position"])?;
            Shape::Hover {
                position: vec_or("position", t.position, [0.0, 0.0, 1.0])?,
            }
        }
        "line" => {
            only(
                p,
                kind,
                &present,
                &["start", "end", "start_time", "move_duration"],
            )?;
            let Some(end) = t.end else {
                return Err(ScenarioError::Key {
                    path: path("end"),
                    message: "missing; a line needs end = [x, y, z] (m)".to_string(),
                });
            };
            Shape::Line {
                start: vec_or("start", t.start, [0.0, 0.0, 1.0])?,
                end: vector(&path("end"), end.0)?,
                start_time: finite(&path("start_time"), t.start_time.unwrap_or(0.0))?,
                move_duration: pos_or("move_duration", t.move_duration, 5.0)?,
            }
        }
        "circle" => {
            only(p, kind, &present, &["center", "normal", "radius", "speed"])?;
            Shape::Circle {
                center: vec_or("center", t.center, [0.0, 0.0, 1.0])?,
                normal: direction(&path("normal"), t.normal.map_or([0.0, 0.0, 1.0], |n| n.0))?,
                radius: pos_or("radius", t.radius, 1.0)?,
                speed: pos_or("speed", t.speed, 1.0)?,
            }
        }
        "loop" => {
            only(
                p,
                kind,
                &present,
                &["center", "radius", "centripetal_acceleration"],
            )?;
            Shape::Loop {
                center: vec_or("center", t.center, [0.0, 0.0, 2.0])?,
                radius: pos_or("radius", t.radius, 1.5)?,
                centripetal_acceleration: pos_or(
                    "centripetal_acceleration",
                    t.centripetal_acceleration,
                    two_g,
                )?,
            }
        }
        "barrel-roll" => {
            only(
                p,
                kind,
                &present,
                &[
                    "axis_point",
                    "direction",
                    "radius",
                    "forward_speed",
                    "centripetal_acceleration",
                ],
            )?;
            let direction = direction(
                &path("direction"),
                t.direction.map_or([1.0, 0.0, 0.0], |d| d.0),
            )?;
            if direction.z.abs() > (1.0 - 1e-6) * direction.norm() {
                return invalid(
                    &path("direction"),
                    "must not be vertical (the roll needs an up side)",
                );
            }
            Shape::BarrelRoll {
                axis_point: vec_or("axis_point", t.axis_point, [0.0, 0.0, 2.0])?,
                direction,
                radius: pos_or("radius", t.radius, 1.5)?,
                forward_speed: non_negative(
                    &path("forward_speed"),
                    t.forward_speed.unwrap_or(3.0),
                )?,
                centripetal_acceleration: pos_or(
                    "centripetal_acceleration",
                    t.centripetal_acceleration,
                    two_g,
                )?,
            }
        }
        "figure-eight" => {
            only(p, kind, &present, &["center", "half_width", "period"])?;
            Shape::FigureEight {
                center: vec_or("center", t.center, [0.0, 0.0, 1.0])?,
                half_width: pos_or("half_width", t.half_width, 2.0)?,
                period: pos_or("period", t.period, 8.0)?,
            }
        }
        "cycloid" | "paper" => {
            only(
                p,
                kind,
                &present,
                &[
                    "rolling_radius",
                    "tracing_radius",
                    "period",
                    "climb",
                    "climb_start",
                    "climb_duration",
                    "origin",
                ],
            )?;
            Shape::Cycloid {
                rolling_radius: pos_or("rolling_radius", t.rolling_radius, 1.0)?,
                tracing_radius: non_negative(
                    &path("tracing_radius"),
                    t.tracing_radius.unwrap_or(0.5),
                )?,
                period: pos_or("period", t.period, 5.0)?,
                climb: finite(&path("climb"), t.climb.unwrap_or(1.0))?,
                climb_start: finite(&path("climb_start"), t.climb_start.unwrap_or(0.0))?,
                climb_duration: pos_or("climb_duration", t.climb_duration, 10.0)?,
                origin: vec_or("origin", t.origin, [0.0, 0.0, 0.0])?,
            }
        }
        "waypoints" => {
            only(
                p,
                kind,
                &present,
                &[
                    "points",
                    "max_speed",
                    "max_acceleration",
                    "durations",
                    "closed",
                ],
            )?;
            let Some(points) = t.points else {
                return Err(ScenarioError::Key {
                    path: path("points"),
                    message: "missing; waypoints need points = [[x, y, z], ...] (m)".to_string(),
                });
            };
            if points.len() < 2 {
                return invalid(
                    &path("points"),
                    format!("needs at least 2 waypoints, got {}", points.len()),
                );
            }
            let points = points
                .iter()
                .enumerate()
                .map(|(i, w)| vector(&format!("{p}.points[{i}]"), w.0))
                .collect::<Result<Vec<_>>>()?;
            let closed = t.closed.unwrap_or(false);
            let timing = match (t.durations, t.max_speed, t.max_acceleration) {
                (Some(d), None, None) => {
                    let segments = if closed {
                        points.len()
                    } else {
                        points.len() - 1
                    };
                    if d.len() != segments {
                        return invalid(
                            &path("durations"),
                            format!(
                                "needs one duration per segment ({segments} for {} {} waypoints), got {}",
                                points.len(),
                                if closed { "closed" } else { "open" },
                                d.len()
                            ),
                        );
                    }
                    for (i, v) in d.iter().enumerate() {
                        positive(&format!("{p}.durations[{i}]"), *v)?;
                    }
                    Timing::Durations(d)
                }
                (Some(_), _, _) => {
                    return invalid(
                        &path("durations"),
                        "give either durations or max_speed/max_acceleration, not both",
                    );
                }
                (None, v, a) => {
                    let max_speed = pos_or("max_speed", v, 2.0)?;
                    let max_acceleration = pos_or("max_acceleration", a, 2.0)?;
                    for (i, w) in points.iter().enumerate() {
                        let next = if i + 1 < points.len() {
                            points[i + 1]
                        } else if closed {
                            points[0]
                        } else {
                            break;
                        };
                        if (next - w).norm() == 0.0 {
                            return invalid(
                                &format!("{p}.points[{}]", (i + 1) % points.len()),
                                format!(
                                    "repeats waypoint {i}; a zero-length segment gets no time from max_speed (give durations instead)"
                                ),
                            );
                        }
                    }
                    Timing::Limits {
                        max_speed,
                        max_acceleration,
                    }
                }
            };
            Shape::Waypoints {
                points,
                timing,
                closed,
            }
        }
        other => {
            return invalid(
                &path("kind"),
                format!("unknown trajectory kind \"{other}\"; one of: {kinds}"),
            );
        }
    };
    let slowdown = t
        .slowdown
        .map(|s| positive(&path("slowdown"), s))
        .transpose()?;
    Ok(TrajectorySpec { shape, slowdown })
}

fn heading(h: raw::HeadingFile) -> Result<HeadingSpec> {
    let p = "heading";
    let dir =
        |d: Option<Vec3>| direction(&join(p, "direction"), d.map_or([1.0, 0.0, 0.0], |d| d.0));
    match h.kind.as_deref().unwrap_or("velocity") {
        "velocity" => {
            only(p, "velocity", &[("direction", h.direction.is_some())], &[])?;
            Ok(HeadingSpec::Velocity)
        }
        "fixed" => Ok(HeadingSpec::Fixed(dir(h.direction)?)),
        "minimal-rotation" => Ok(HeadingSpec::MinimalRotation(dir(h.direction)?)),
        other => invalid(
            &join(p, "kind"),
            format!("must be \"velocity\", \"fixed\" or \"minimal-rotation\", got \"{other}\""),
        ),
    }
}

fn initial_error(e: raw::InitialErrorFile) -> Result<InitialError> {
    let p = "initial_error";
    let d = InitialError::default();
    let tilt_axis = match e.tilt_axis {
        Some(a) => {
            let path = join(p, "tilt_axis");
            let a = direction(&path, a.0)?;
            let horizontal = Vector3::new(a.x, a.y, 0.0);
            if horizontal.norm() < 1e-6 * a.norm() {
                return invalid(
                    &path,
                    "must have a horizontal part (reference coordinates); the tilt turns e_z about it",
                );
            }
            horizontal.normalize()
        }
        None => d.tilt_axis,
    };
    let delta = finite(&join(p, "delta"), e.delta.unwrap_or(0.0))?;
    if delta.abs() > std::f64::consts::PI {
        return invalid(
            &join(p, "delta"),
            format!("must lie in [-π, π] rad, got {delta}"),
        );
    }
    let tilt = finite(&join(p, "tilt"), e.tilt.unwrap_or(0.0))?;
    if !(0.0..=std::f64::consts::PI).contains(&tilt) {
        return invalid(
            &join(p, "tilt"),
            format!("must lie in [0, π] rad, got {tilt}"),
        );
    }
    Ok(InitialError {
        position: vector(&join(p, "position"), e.position.map_or([0.0; 3], |v| v.0))?,
        velocity: vector(&join(p, "velocity"), e.velocity.map_or([0.0; 3], |v| v.0))?,
        delta,
        tilt,
        tilt_axis,
        omega: vector(&join(p, "omega"), e.omega.map_or([0.0; 3], |v| v.0))?,
    })
}

/// Maps a controller design error to the key path of the pole (or pole list) it names.
pub(crate) fn controller_error(
    config: &ControllerConfig,
    err: &ControllerConfigError,
) -> ScenarioError {
    let list = format!("controller.{}", err.key);
    let poles: &[Pole] = match err.key {
        "position_poles" => &config.position_poles,
        "delta_poles" => &config.delta_poles,
        "along_poles" => &config.along_poles,
        "lateral_poles" => &config.lateral_poles,
        "translation_poles" => &config.translation_poles,
        "attitude_poles" => &config.attitude_poles,
        _ => &[],
    };
    let path = match err.source {
        ControlDesignError::UnstablePole { index, .. }
        | ControlDesignError::NegligiblePole { index, .. } => format!("{list}[{index}]"),
        ControlDesignError::NonFinitePole { index, re, .. } => {
            match (poles.get(index), re.is_finite()) {
                (Some(Pole::ConjugatePair { .. }), true) => format!("{list}[{index}].im"),
                (Some(Pole::ConjugatePair { .. }), false) => format!("{list}[{index}].re"),
                _ => format!("{list}[{index}]"),
            }
        }
        _ => list,
    };
    ScenarioError::invalid(path, err.source.to_string())
}

fn controller(c: ControllerConfig) -> Result<ControllerConfig> {
    c.validate().map_err(|e| controller_error(&c, &e))?;
    Ok(c)
}

fn simulation(s: raw::SimulationFile) -> Result<SimulationSpec> {
    let p = "simulation";
    let dt = positive(&join(p, "dt"), s.dt.unwrap_or(DEFAULT_DT))?;
    let control_period = match s.control_period {
        Some(period) => {
            let path = join(p, "control_period");
            positive(&path, period)?;
            let ratio = period / dt;
            if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio {
                return invalid(
                    &path,
                    format!("must be a whole multiple of simulation.dt = {dt} s, got {period} s"),
                );
            }
            Some(period)
        }
        None => None,
    };
    let rk4 = match s.integrator.as_deref().unwrap_or("rk4") {
        "rk4" => true,
        "euler" => false,
        other => {
            return invalid(
                &join(p, "integrator"),
                format!("must be \"rk4\" or \"euler\", got \"{other}\""),
            );
        }
    };
    let gravity = match s.gravity {
        Some(g) => {
            let g = vector(&join(p, "gravity"), g.0)?;
            // The largest component first: the norm of (0, 0, -1e308) overflows.
            let size = if g.amax() > MAX_GRAVITY {
                g.amax()
            } else {
                g.norm()
            };
            if !(size <= MAX_GRAVITY) {
                return invalid(
                    &join(p, "gravity"),
                    format!(
                        "|g| must be at most {MAX_GRAVITY} m/s² (about 100 g), got {} m/s²",
                        short(size)
                    ),
                );
            }
            g
        }
        None => standard_gravity(),
    };
    let command_delay = usize::try_from(s.command_delay.unwrap_or(0)).unwrap_or(usize::MAX);
    if command_delay > 0 && control_period.is_none() {
        return invalid(
            &join(p, "command_delay"),
            "needs simulation.control_period (a delay counts whole control periods)",
        );
    }
    if command_delay > 1000 {
        return invalid(
            &join(p, "command_delay"),
            format!("must be at most 1000 control periods, got {command_delay}"),
        );
    }
    let trace_every = match s.trace_every.unwrap_or(1) {
        0 => return invalid(&join(p, "trace_every"), "must be at least 1"),
        n => usize::try_from(n).unwrap_or(usize::MAX),
    };
    let settling_threshold = positive(
        &join(p, "settling_threshold"),
        s.settling_threshold.unwrap_or(1e-2),
    )?;
    let wind = wind(s.wind.unwrap_or_default())?;
    let noise = s
        .noise
        .map(|n| {
            let q = "simulation.noise";
            let std = |k: &str, v: Option<f64>| non_negative(&join(q, k), v.unwrap_or(0.0));
            if control_period.is_none() {
                return invalid(
                    q,
                    "needs simulation.control_period (noise is added to sampled measurements)",
                );
            }
            Ok(NoiseSpec {
                position_std: std("position_std", n.position_std)?,
                velocity_std: std("velocity_std", n.velocity_std)?,
                attitude_std: std("attitude_std", n.attitude_std)?,
                omega_std: std("omega_std", n.omega_std)?,
            })
        })
        .transpose()?;
    Ok(SimulationSpec {
        dt,
        control_period,
        rk4,
        gravity,
        command_delay,
        trace_every,
        settling_threshold,
        seed: s.seed.unwrap_or(0),
        wind,
        noise,
    })
}

fn wind(w: raw::WindFile) -> Result<WindSpec> {
    let p = "simulation.wind";
    let present = [
        ("velocity", w.velocity.is_some()),
        ("amplitude", w.amplitude.is_some()),
        ("angular_frequency", w.angular_frequency.is_some()),
        ("phase", w.phase.is_some()),
        ("altitude", w.altitude.is_some()),
    ];
    let v = |k: &str, x: Option<Vec3>| vector(&join(p, k), x.map_or([0.0; 3], |x| x.0));
    let kind = w.kind.as_deref().unwrap_or("calm");
    match kind {
        "calm" => {
            only(p, kind, &present, &[])?;
            Ok(WindSpec::Calm)
        }
        "constant" => {
            only(p, kind, &present, &["velocity"])?;
            Ok(WindSpec::Constant(v("velocity", w.velocity)?))
        }
        "gust" => {
            only(
                p,
                kind,
                &present,
                &["velocity", "amplitude", "angular_frequency", "phase"],
            )?;
            Ok(WindSpec::Gust {
                mean: v("velocity", w.velocity)?,
                amplitude: v("amplitude", w.amplitude)?,
                angular_frequency: finite(
                    &join(p, "angular_frequency"),
                    w.angular_frequency.unwrap_or(1.0),
                )?,
                phase: finite(&join(p, "phase"), w.phase.unwrap_or(0.0))?,
            })
        }
        "dryden" => {
            only(p, kind, &present, &["velocity", "altitude"])?;
            Ok(WindSpec::Dryden {
                mean: v("velocity", w.velocity)?,
                altitude: positive(&join(p, "altitude"), w.altitude.unwrap_or(10.0))?,
            })
        }
        other => invalid(
            &join(p, "kind"),
            format!("must be \"calm\", \"constant\", \"gust\" or \"dryden\", got \"{other}\""),
        ),
    }
}

fn campaign(c: raw::CampaignFile) -> Result<CampaignSpec> {
    let p = "campaign";
    let spread = |k: &str, v: Option<f64>| -> Result<f64> {
        let path = join(p, k);
        let s = non_negative(&path, v.unwrap_or(0.0))?;
        if s >= 1.0 {
            return invalid(
                &path,
                format!(
                    "a relative spread must be below 1 (the parameter must stay positive), got {s}"
                ),
            );
        }
        Ok(s)
    };
    let size = |k: &str, v: Option<f64>| non_negative(&join(p, k), v.unwrap_or(0.0));
    let runs = usize::try_from(c.runs.unwrap_or(100)).unwrap_or(usize::MAX);
    if runs == 0 {
        return invalid(&join(p, "runs"), "must be at least 1");
    }
    let initial_delta = size("initial_delta", c.initial_delta)?;
    if initial_delta > std::f64::consts::PI {
        return invalid(
            &join(p, "initial_delta"),
            format!("must be at most π rad, got {initial_delta}"),
        );
    }
    let initial_tilt = size("initial_tilt", c.initial_tilt)?;
    if initial_tilt > std::f64::consts::PI {
        return invalid(
            &join(p, "initial_tilt"),
            format!("must be at most π rad, got {initial_tilt}"),
        );
    }
    Ok(CampaignSpec {
        runs,
        seed: c.seed.unwrap_or(1),
        mass: spread("mass", c.mass)?,
        inertia: spread("inertia", c.inertia)?,
        arm_length: spread("arm_length", c.arm_length)?,
        torque_coefficient: spread("torque_coefficient", c.torque_coefficient)?,
        initial_position: size("initial_position", c.initial_position)?,
        initial_velocity: size("initial_velocity", c.initial_velocity)?,
        initial_delta,
        initial_tilt,
        wind: size("wind", c.wind)?,
        success_error: positive(&join(p, "success_error"), c.success_error.unwrap_or(1e-2))?,
    })
}
