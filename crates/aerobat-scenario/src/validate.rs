//! From the file as written ([`super::raw`]) to a validated [`Scenario`]: the tagged tables read
//! kind by kind, each section checked by its own configuration type (`validate`/`build` of the
//! library crates, their [`ConfigError`] keys prefixed with the table), and the checks that need
//! two sections (rotors against gravity, the step count of the duration) and the scenario's own
//! tables (initial error, model, campaign) done here — every error naming the key path.

use aerobat_control::{ControllerConfig, ControllerConfigError};
use aerobat_core::config::{ConfigError, direction, finite, non_negative, positive, short, vector};
use aerobat_flat::config::{HeadingConfig, TrajectoryConfig};
use aerobat_plant::config::{WindConfig, check_gravity};
use aerobat_sim::SimError;
use nalgebra::Vector3;
use serde::de::DeserializeOwned;

use super::error::humanize;
use super::raw;
use super::{CampaignSpec, InitialError, Scenario, ScenarioError, SimulationSpec};

/// The name of a scenario that does not set one.
pub(crate) const DEFAULT_NAME: &str = "scenario";

/// The largest number of integration steps a scenario may ask for.
pub const MAX_STEPS: f64 = 1e8;

type Result<T> = core::result::Result<T, ScenarioError>;

fn invalid<T>(path: &str, reason: impl Into<String>) -> Result<T> {
    Err(ScenarioError::invalid(path, reason))
}

/// A configuration error of the table at `table`, as a scenario error naming the full key path.
pub(crate) fn at(table: &str) -> impl Fn(ConfigError) -> ScenarioError + '_ {
    move |e| ScenarioError::invalid(e.path_in(table), e.reason)
}

fn join(prefix: &str, key: &str) -> String {
    format!("{prefix}.{key}")
}

fn key_error(path: &str, key: &str, message: String) -> ScenarioError {
    ScenarioError::Key {
        path: join(path, key),
        message,
    }
}

/// The `kind` of the tagged table at `path`, taken out of `table` (`default` when absent).
fn kind_of<T: DeserializeOwned>(
    path: &str,
    t: &mut toml::Table,
    default: Option<&str>,
) -> Result<String> {
    match (t.remove("kind"), default) {
        (Some(toml::Value::String(kind)), _) => Ok(kind),
        (None, Some(kind)) => Ok(kind.to_string()),
        (None, None) => Err(key_error(
            path,
            "kind",
            format!("missing; one of: {}", kinds::<T>()),
        )),
        (Some(v), _) => Err(key_error(
            path,
            "kind",
            format!("expected a string, found {}", v.type_str()),
        )),
    }
}

/// What the tagged enum `T` says about a table of kind `kind` with `entry` alone ("" if it reads).
fn probe<T: DeserializeOwned>(kind: &str, entry: Option<(&str, &toml::Value)>) -> String {
    let mut table = toml::Table::from_iter([("kind".to_string(), toml::Value::from(kind))]);
    table.extend(entry.map(|(k, v)| (k.to_string(), v.clone())));
    let err = toml::Value::Table(table).try_into::<T>().err();
    err.map_or_else(String::new, |e| e.message().to_string())
}

/// A list in a serde message (`` `a`, `b` or `c` ``, `one of ...`) as `a, b, c`.
fn serde_list(list: &str) -> String {
    let list = list.trim_start_matches("one of ").replace(" or ", ", ");
    list.replace('`', "").replace("there are no fields", "none")
}

/// The kinds the tagged enum `T` knows, from its own deserializer's list.
fn kinds<T: DeserializeOwned>() -> String {
    let message = probe::<T>("\u{1}", None);
    serde_list(message.split_once("expected ").map_or("", |(_, l)| l))
}

/// The error for a kind `T` does not know.
fn unknown_kind<T: DeserializeOwned>(path: &str, what: &str, kind: &str) -> ScenarioError {
    let message = format!("unknown {what} kind \"{kind}\"; one of: {}", kinds::<T>());
    ScenarioError::invalid(join(path, "kind"), message)
}

/// The rest of a tagged table as the struct `S` of its kind (a variant of `T`), errors naming
/// the key inside `path`: a key of no kind or of another kind is "not used by kind" (unless its
/// value has the wrong type for a kind that reads it: that is said first, as for any key), a
/// missing one is named.
fn part<T: DeserializeOwned, S: DeserializeOwned>(
    path: &str,
    kind: &str,
    t: toml::Table,
) -> Result<S> {
    let copy = t.clone();
    let e = match serde_path_to_error::deserialize(toml::Value::Table(t)) {
        Ok(s) => return Ok(s),
        Err(e) => e,
    };
    let message = e.inner().message();
    if let Some((field, allowed)) = message
        .strip_prefix("unknown field `")
        .and_then(|r| r.split_once('`'))
    {
        let wrong_type = kinds::<T>().split(", ").find_map(|other| {
            let m = probe::<T>(other, copy.get(field).map(|v| (field, v)));
            let read =
                !m.is_empty() && !m.starts_with("unknown field") && !m.starts_with("missing field");
            read.then(|| key_error(path, field, humanize(&m)))
        });
        let allowed = serde_list(
            allowed
                .trim_start_matches(", expected ")
                .trim_start_matches(", "),
        );
        let not_used = format!("not used by kind \"{kind}\"; its keys are: {allowed}");
        return Err(wrong_type.unwrap_or_else(|| key_error(path, field, not_used)));
    }
    if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|f| f.strip_suffix('`'))
    {
        return Err(key_error(
            path,
            field,
            format!("missing; kind \"{kind}\" needs it"),
        ));
    }
    Err(path_error(path, &e))
}

/// The table at `path` as the struct `S`, an error naming its key inside `path`.
fn section<S: DeserializeOwned>(path: &str, t: toml::Table) -> Result<S> {
    serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| path_error(path, &e))
}

fn path_error(path: &str, e: &serde_path_to_error::Error<toml::de::Error>) -> ScenarioError {
    let inner = e.path().to_string();
    let key = if inner == "." { String::new() } else { inner };
    ScenarioError::Key {
        path: format!("{path}.{key}")
            .trim_end_matches('.')
            .replace(".[", "["),
        message: humanize(e.inner().message()),
    }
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
    let duration = file
        .duration
        .map(|d| positive("", d).map_err(at("duration")))
        .transpose()?;
    let vehicle = file.vehicle.unwrap_or_default();
    vehicle.build().map_err(at("vehicle"))?;
    let trajectory = trajectory(file.trajectory)?;
    let heading = heading(file.heading.unwrap_or_default())?;
    let initial_error = initial_error(file.initial_error.unwrap_or_default())?;
    let controller = controller(file.controller.unwrap_or_default())?;
    let model = file.model.unwrap_or_default();
    model.params(&vehicle).map_err(at("model"))?;
    let simulation = simulation(file.simulation.unwrap_or_default())?;
    vehicle
        .check_hover(simulation.gravity.norm())
        .map_err(at("vehicle"))?;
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

fn trajectory(table: Option<toml::Table>) -> Result<TrajectoryConfig> {
    use TrajectoryConfig as T;
    let p = "trajectory";
    let Some(mut t) = table else {
        return Err(ScenarioError::Key {
            path: p.to_string(),
            message: format!(
                "missing table; every scenario needs [trajectory] with a kind ({})",
                kinds::<T>()
            ),
        });
    };
    let kind = kind_of::<T>(p, &mut t, None)?;
    let config = match kind.as_str() {
        "hover" => T::Hover(part::<T, _>(p, &kind, t)?),
        "line" => T::Line(part::<T, _>(p, &kind, t)?),
        "circle" => T::Circle(part::<T, _>(p, &kind, t)?),
        "loop" => T::Loop(part::<T, _>(p, &kind, t)?),
        "barrel-roll" => T::BarrelRoll(part::<T, _>(p, &kind, t)?),
        "figure-eight" => T::FigureEight(part::<T, _>(p, &kind, t)?),
        "cycloid" | "paper" => T::Cycloid(part::<T, _>(p, &kind, t)?),
        "waypoints" => T::Waypoints(part::<T, _>(p, &kind, t)?),
        other => return Err(unknown_kind::<T>(p, "trajectory", other)),
    };
    config.validate().map_err(at(p))?;
    Ok(config)
}

fn heading(mut t: toml::Table) -> Result<HeadingConfig> {
    use HeadingConfig as T;
    let p = "heading";
    let kind = kind_of::<T>(p, &mut t, Some("velocity"))?;
    let config = match kind.as_str() {
        "velocity" => T::Velocity(part::<T, _>(p, &kind, t)?),
        "fixed" => T::Fixed(part::<T, _>(p, &kind, t)?),
        "minimal-rotation" => T::MinimalRotation(part::<T, _>(p, &kind, t)?),
        other => return Err(unknown_kind::<T>(p, "heading", other)),
    };
    config.validate().map_err(at(p))?;
    Ok(config)
}

fn wind(mut t: toml::Table) -> Result<WindConfig> {
    use WindConfig as T;
    let p = "simulation.wind";
    let kind = kind_of::<T>(p, &mut t, Some("calm"))?;
    let config = match kind.as_str() {
        "calm" => T::Calm(part::<T, _>(p, &kind, t)?),
        "constant" => T::Constant(part::<T, _>(p, &kind, t)?),
        "gust" => T::Gust(part::<T, _>(p, &kind, t)?),
        "dryden" => T::Dryden(part::<T, _>(p, &kind, t)?),
        other => return Err(unknown_kind::<T>(p, "wind", other)),
    };
    config.validate().map_err(at(p))?;
    Ok(config)
}

fn initial_error(mut e: InitialError) -> Result<InitialError> {
    let check = || -> core::result::Result<(), ConfigError> {
        vector("position", &e.position)?;
        vector("velocity", &e.velocity)?;
        vector("omega", &e.omega)?;
        let a = direction("tilt_axis", &e.tilt_axis)?;
        let horizontal = Vector3::new(a.x, a.y, 0.0);
        if horizontal.norm() < 1e-6 * a.norm() {
            return Err(ConfigError::new(
                "tilt_axis",
                "must have a horizontal part (reference coordinates); the tilt turns e_z about it",
            ));
        }
        if finite("delta", e.delta)?.abs() > std::f64::consts::PI {
            return Err(ConfigError::new(
                "delta",
                format!("must lie in [-π, π] rad, got {}", e.delta),
            ));
        }
        if !(0.0..=std::f64::consts::PI).contains(&finite("tilt", e.tilt)?) {
            return Err(ConfigError::new(
                "tilt",
                format!("must lie in [0, π] rad, got {}", e.tilt),
            ));
        }
        Ok(())
    };
    check().map_err(at("initial_error"))?;
    e.tilt_axis = Vector3::new(e.tilt_axis.x, e.tilt_axis.y, 0.0).normalize();
    Ok(e)
}

/// A controller design error at the key path of the pole (or pole list) it names.
pub(crate) fn controller_error(
    config: &ControllerConfig,
    err: &ControllerConfigError,
) -> ScenarioError {
    let key = config.error_key(err);
    ScenarioError::invalid(format!("controller.{key}"), err.source.to_string())
}

fn controller(c: ControllerConfig) -> Result<ControllerConfig> {
    c.validate().map_err(|e| controller_error(&c, &e))?;
    Ok(c)
}

/// The simulator's own check of its settings, its field names mapped to the `[simulation]` keys.
pub(crate) fn sim_error(err: &SimError) -> ScenarioError {
    match err {
        SimError::InvalidConfig {
            field,
            value,
            reason,
        } => {
            let key = match *field {
                "decimation" => "trace_every",
                "command_delay_periods" => "command_delay",
                f => f,
            };
            let reason = match value {
                Some(v) if reason.starts_with("must") => format!("{reason}, got {}", short(*v)),
                _ => reason.to_string(),
            };
            ScenarioError::invalid(join("simulation", key), reason)
        }
        other => ScenarioError::invalid("simulation", other.to_string()),
    }
}

fn simulation(mut t: toml::Table) -> Result<SimulationSpec> {
    let p = "simulation";
    let table = t.remove("wind").map(toml::Value::try_into).transpose();
    let table = table.map_err(|e| key_error(p, "wind", humanize(e.message())))?;
    let mut s: SimulationSpec = section(p, t)?;
    s.sim_config(s.dt, 0.0, 0.0)
        .validate()
        .map_err(|e| sim_error(&e))?;
    check_gravity("gravity", &s.gravity).map_err(at(p))?;
    s.wind = wind(table.unwrap_or_default())?;
    Ok(s)
}

fn campaign(c: CampaignSpec) -> Result<CampaignSpec> {
    let check = || -> core::result::Result<(), ConfigError> {
        for (key, s) in [
            ("mass", c.mass),
            ("inertia", c.inertia),
            ("arm_length", c.arm_length),
            ("torque_coefficient", c.torque_coefficient),
        ] {
            if non_negative(key, s)? >= 1.0 {
                return Err(ConfigError::new(
                    key,
                    format!(
                        "a relative spread must be below 1 (the parameter must stay positive), got {s}"
                    ),
                ));
            }
        }
        for (key, v) in [
            ("initial_position", c.initial_position),
            ("initial_velocity", c.initial_velocity),
            ("wind", c.wind),
        ] {
            non_negative(key, v)?;
        }
        for (key, v) in [
            ("initial_delta", c.initial_delta),
            ("initial_tilt", c.initial_tilt),
        ] {
            if non_negative(key, v)? > std::f64::consts::PI {
                return Err(ConfigError::new(
                    key,
                    format!("must be at most π rad, got {v}"),
                ));
            }
        }
        if c.runs == 0 {
            return Err(ConfigError::new("runs", "must be at least 1"));
        }
        positive("success_error", c.success_error)?;
        Ok(())
    };
    check().map_err(at("campaign"))?;
    Ok(c)
}
