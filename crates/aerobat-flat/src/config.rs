//! The configuration of what to fly, as plain data: [`TrajectoryConfig`] (one variant per
//! primitive, each a struct of its own keys with the defaults documented on it, plus the
//! slow-down factor every kind takes) and [`HeadingConfig`]. With the `serde` feature both
//! deserialize from the `[trajectory]` and `[heading]` tables of a scenario file (`kind` names
//! the variant; unknown keys are refused). `validate` checks every number (finite, positive,
//! non-degenerate directions, waypoint counts and timing) and `build` plans the trajectory or
//! the heading strategy; both fail with a [`ConfigError`] naming the key.

use aerobat_core::STANDARD_GRAVITY;
use aerobat_core::config::{
    ConfigError, brief, brief_vector, direction, finite, non_negative, positive, vector,
};
use nalgebra::Vector3;

use crate::{
    BarrelRoll, Circle, DynTrajectory, FigureEight, Heading, Hover, Line, PaperCycloid, PlanError,
    TimeScaled,
};
#[cfg(feature = "min-snap")]
use crate::{MinSnap, TimeAllocation, Waypoint};

/// The speed and acceleration limits of the waypoints' time allocation when neither limits nor
/// durations are given: 2 m/s and 2 m/s².
pub const DEFAULT_WAYPOINT_LIMITS: (f64, f64) = (2.0, 2.0);

/// A position trajectory: the primitive and its parameters. Each kind's struct documents its
/// defaults (the primitives' own: e.g. the loop's is [`Circle::default_vertical_loop`]).
///
/// # Example
/// ```
/// use aerobat_flat::config::{CircleConfig, TrajectoryConfig};
/// use aerobat_flat::PositionTrajectory;
/// use aerobat_flat::nalgebra::Vector3;
/// let config = TrajectoryConfig::Circle(CircleConfig { radius: 2.0, ..CircleConfig::default() });
/// let start = config.build()?.position_jet(0.0)[0];
/// assert!(((start - Vector3::new(0.0, 0.0, 1.0)).norm() - 2.0).abs() < 1e-12);
/// let bad = TrajectoryConfig::Circle(CircleConfig { radius: -1.0, ..CircleConfig::default() });
/// assert_eq!(bad.validate().unwrap_err().key, "radius");
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "kebab-case"))]
pub enum TrajectoryConfig {
    /// `hover`: hold a position.
    Hover(HoverConfig),
    /// `line`: a C⁶ rest-to-rest line.
    Line(LineConfig),
    /// `circle`: a circle at constant speed in any plane.
    Circle(CircleConfig),
    /// `loop`: a vertical loop in the x–z plane, starting at the bottom moving +x.
    Loop(LoopConfig),
    /// `barrel-roll`: a helix about the direction of travel.
    BarrelRoll(BarrelRollConfig),
    /// `figure-eight`: the lemniscate of Gerono.
    FigureEight(FigureEightConfig),
    /// `cycloid` (or `paper`): the paper's curtate cycloid with a climb.
    #[cfg_attr(feature = "serde", serde(alias = "paper"))]
    Cycloid(CycloidConfig),
    /// `waypoints`: minimum snap through waypoints.
    #[cfg(feature = "min-snap")]
    Waypoints(WaypointsConfig),
}

/// `hover`: hold `position`.
///
/// # Example
/// ```
/// use aerobat_flat::config::{HoverConfig, TrajectoryConfig};
/// let hover = TrajectoryConfig::Hover(HoverConfig::default());
/// assert_eq!(hover.build()?.position_jet(3.0)[0].z, 1.0);
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct HoverConfig {
    /// Position, world, m (default (0, 0, 1)).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub position: Vector3<f64>,
    /// Fly the trajectory this many times slower (≥ 1 slows; default as planned).
    pub slowdown: Option<f64>,
}

impl Default for HoverConfig {
    fn default() -> Self {
        Self {
            position: Vector3::new(0.0, 0.0, 1.0),
            slowdown: None,
        }
    }
}

/// `line`: from `start` to `end` (required), leaving at `start_time` and arriving
/// `move_duration` later, at rest at both ends.
///
/// # Example
/// ```
/// use aerobat_flat::config::{LineConfig, TrajectoryConfig};
/// use aerobat_flat::nalgebra::Vector3;
/// let line = LineConfig { start: Vector3::zeros(), end: Vector3::x(), start_time: 0.0, move_duration: 2.0, slowdown: None };
/// let end = TrajectoryConfig::Line(line).build()?.position_jet(2.0)[0];
/// assert!((end - Vector3::x()).norm() < 1e-12);
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LineConfig {
    /// Start, world, m (default (0, 0, 1)).
    #[cfg_attr(
        feature = "serde",
        serde(default = "up_one", with = "aerobat_core::config::vec3")
    )]
    pub start: Vector3<f64>,
    /// End, world, m (required).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub end: Vector3<f64>,
    /// When the move starts, s (default 0).
    #[cfg_attr(feature = "serde", serde(default))]
    pub start_time: f64,
    /// How long the move takes, s (default 5).
    #[cfg_attr(feature = "serde", serde(default = "five"))]
    pub move_duration: f64,
    /// Slow-down factor (default none).
    #[cfg_attr(feature = "serde", serde(default))]
    pub slowdown: Option<f64>,
}

#[cfg(feature = "serde")]
fn up_one() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, 1.0)
}

#[cfg(feature = "serde")]
fn five() -> f64 {
    5.0
}

/// `circle`: radius and speed in the plane through `center` with normal `normal`.
///
/// # Example
/// ```
/// use aerobat_flat::config::CircleConfig;
/// let c = CircleConfig::default();
/// assert_eq!((c.radius, c.speed), (1.0, 1.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct CircleConfig {
    /// Center, world, m (default (0, 0, 1)).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub center: Vector3<f64>,
    /// Normal of the plane, non-zero (default e_z).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub normal: Vector3<f64>,
    /// Radius, m (default 1).
    pub radius: f64,
    /// Speed, m/s (default 1).
    pub speed: f64,
    /// Slow-down factor (default none).
    pub slowdown: Option<f64>,
}

impl Default for CircleConfig {
    fn default() -> Self {
        Self {
            center: Vector3::new(0.0, 0.0, 1.0),
            normal: Vector3::z(),
            radius: 1.0,
            speed: 1.0,
            slowdown: None,
        }
    }
}

/// `loop`: a vertical loop; the defaults are [`Circle::default_vertical_loop`]'s.
///
/// # Example
/// ```
/// use aerobat_flat::config::LoopConfig;
/// assert_eq!(LoopConfig::default().centripetal_acceleration, 2.0 * aerobat_flat::STANDARD_GRAVITY);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct LoopConfig {
    /// Center, world, m (default (0, 0, 2)).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub center: Vector3<f64>,
    /// Radius, m (default 1.5).
    pub radius: f64,
    /// Centripetal acceleration, m/s² (default 2g; above g the vehicle is upside down at the top).
    pub centripetal_acceleration: f64,
    /// Slow-down factor (default none).
    pub slowdown: Option<f64>,
}

impl Default for LoopConfig {
    fn default() -> Self {
        Self {
            center: Vector3::new(0.0, 0.0, 2.0),
            radius: 1.5,
            centripetal_acceleration: 2.0 * STANDARD_GRAVITY,
            slowdown: None,
        }
    }
}

/// `barrel-roll`: a helix of `radius` about the line through `axis_point` along `direction`;
/// the defaults are [`BarrelRoll::default`]'s.
///
/// # Example
/// ```
/// use aerobat_flat::config::BarrelRollConfig;
/// assert_eq!(BarrelRollConfig::default().forward_speed, 3.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct BarrelRollConfig {
    /// A point on the roll axis, world, m (default (0, 0, 2)).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub axis_point: Vector3<f64>,
    /// Direction of travel, not vertical (default e_x).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub direction: Vector3<f64>,
    /// Roll radius, m (default 1.5).
    pub radius: f64,
    /// Forward speed, m/s (default 3).
    pub forward_speed: f64,
    /// Centripetal acceleration of the roll, m/s² (default 2g; roll rate √(a/ρ)).
    pub centripetal_acceleration: f64,
    /// Slow-down factor (default none).
    pub slowdown: Option<f64>,
}

impl Default for BarrelRollConfig {
    fn default() -> Self {
        Self {
            axis_point: Vector3::new(0.0, 0.0, 2.0),
            direction: Vector3::x(),
            radius: 1.5,
            forward_speed: 3.0,
            centripetal_acceleration: 2.0 * STANDARD_GRAVITY,
            slowdown: None,
        }
    }
}

/// `figure-eight`: the defaults are [`FigureEight::default`]'s.
///
/// # Example
/// ```
/// use aerobat_flat::config::FigureEightConfig;
/// assert_eq!(FigureEightConfig::default().period, 8.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FigureEightConfig {
    /// Center, world, m (default (0, 0, 1)).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub center: Vector3<f64>,
    /// Half width along x, m (default 2).
    pub half_width: f64,
    /// Period, s (default 8).
    pub period: f64,
    /// Slow-down factor (default none).
    pub slowdown: Option<f64>,
}

impl Default for FigureEightConfig {
    fn default() -> Self {
        Self {
            center: Vector3::new(0.0, 0.0, 1.0),
            half_width: 2.0,
            period: 8.0,
            slowdown: None,
        }
    }
}

/// `cycloid`: the defaults are the paper's ([`PaperCycloid::default`]).
///
/// # Example
/// ```
/// use aerobat_flat::config::{CycloidConfig, TrajectoryConfig};
/// let paper = TrajectoryConfig::Cycloid(CycloidConfig::default());
/// assert_eq!(paper.build()?.time_span(), (0.0, 15.0));
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct CycloidConfig {
    /// Rolling radius, m (default 1).
    pub rolling_radius: f64,
    /// Tracing radius, m (default 0.5; below the rolling radius the cycloid has no cusps).
    pub tracing_radius: f64,
    /// Period of one arch, s (default 5).
    pub period: f64,
    /// Climb, m (default 1).
    pub climb: f64,
    /// When the climb starts, s (default 0).
    pub climb_start: f64,
    /// How long the climb takes, s (default 10).
    pub climb_duration: f64,
    /// Offset of the whole curve, world, m (default 0).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub origin: Vector3<f64>,
    /// Slow-down factor (default none).
    pub slowdown: Option<f64>,
}

impl Default for CycloidConfig {
    fn default() -> Self {
        Self {
            rolling_radius: 1.0,
            tracing_radius: 0.5,
            period: 5.0,
            climb: 1.0,
            climb_start: 0.0,
            climb_duration: 10.0,
            origin: Vector3::zeros(),
            slowdown: None,
        }
    }
}

/// `waypoints`: minimum snap through `points` (required, at least 2), timed by explicit
/// `durations` (one per segment) or else by the limits `max_speed`, `max_acceleration`
/// (defaults [`DEFAULT_WAYPOINT_LIMITS`]), not both; `closed` returns to the first point.
///
/// # Example
/// ```
/// use aerobat_flat::config::{TrajectoryConfig, WaypointsConfig};
/// use aerobat_flat::nalgebra::Vector3;
/// let w = WaypointsConfig {
///     points: vec![Vector3::zeros(), Vector3::new(2.0, 0.0, 0.0)],
///     max_speed: None, max_acceleration: None, durations: Some(vec![3.0]), closed: false, slowdown: None,
/// };
/// assert_eq!(TrajectoryConfig::Waypoints(w).build()?.time_span(), (0.0, 3.0));
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[cfg(feature = "min-snap")]
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WaypointsConfig {
    /// The waypoints, world, m.
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3_seq"))]
    pub points: Vec<Vector3<f64>>,
    /// Speed limit of the time allocation, m/s.
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_speed: Option<f64>,
    /// Acceleration limit of the time allocation, m/s².
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_acceleration: Option<f64>,
    /// Explicit segment durations, s.
    #[cfg_attr(feature = "serde", serde(default))]
    pub durations: Option<Vec<f64>>,
    /// Closed loop (default false).
    #[cfg_attr(feature = "serde", serde(default))]
    pub closed: bool,
    /// Slow-down factor (default none).
    #[cfg_attr(feature = "serde", serde(default))]
    pub slowdown: Option<f64>,
}

#[cfg(feature = "min-snap")]
impl WaypointsConfig {
    /// The validated time allocation: the durations (one per segment, each positive) or the
    /// limits (positive; then no segment may have zero length).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::config::WaypointsConfig;
    /// use aerobat_flat::nalgebra::Vector3;
    /// let w = WaypointsConfig {
    ///     points: vec![Vector3::zeros(), Vector3::x()],
    ///     max_speed: None, max_acceleration: None, durations: Some(vec![1.0, 2.0]),
    ///     closed: false, slowdown: None,
    /// };
    /// assert_eq!(w.time_allocation().unwrap_err().key, "durations");
    /// ```
    pub fn time_allocation(&self) -> Result<TimeAllocation, ConfigError> {
        let points = &self.points;
        if points.len() < 2 {
            return Err(ConfigError::new(
                "points",
                format!("needs at least 2 waypoints, got {}", points.len()),
            ));
        }
        for (i, w) in points.iter().enumerate() {
            vector(&format!("points[{i}]"), w)?;
        }
        let closed = self.closed;
        match (&self.durations, self.max_speed, self.max_acceleration) {
            (Some(d), None, None) => {
                let segments = if closed {
                    points.len()
                } else {
                    points.len() - 1
                };
                if d.len() != segments {
                    return Err(ConfigError::new(
                        "durations",
                        format!(
                            "needs one duration per segment ({segments} for {} {} waypoints), got {}",
                            points.len(),
                            if closed { "closed" } else { "open" },
                            d.len()
                        ),
                    ));
                }
                for (i, v) in d.iter().enumerate() {
                    positive(&format!("durations[{i}]"), *v)?;
                }
                Ok(TimeAllocation::Durations(d.clone()))
            }
            (Some(_), _, _) => Err(ConfigError::new(
                "durations",
                "give either durations or max_speed/max_acceleration, not both",
            )),
            (None, v, a) => {
                let (v0, a0) = DEFAULT_WAYPOINT_LIMITS;
                let max_speed = positive("max_speed", v.unwrap_or(v0))?;
                let max_acceleration = positive("max_acceleration", a.unwrap_or(a0))?;
                let n = points.len();
                let segments = if closed { n } else { n - 1 };
                for i in 0..segments {
                    let next = (i + 1) % n;
                    if (points[next] - points[i]).norm() == 0.0 {
                        return Err(ConfigError::new(
                            format!("points[{next}]"),
                            format!(
                                "repeats waypoint {i}; a zero-length segment gets no time from max_speed (give durations instead)"
                            ),
                        ));
                    }
                }
                Ok(TimeAllocation::Limits {
                    max_speed,
                    max_acceleration,
                })
            }
        }
    }
}

/// A planning error of the primitive as a whole (the key of the table itself).
fn planned<T>(r: Result<T, PlanError>) -> Result<T, ConfigError> {
    r.map_err(|e| ConfigError::new("", e.to_string()))
}

impl TrajectoryConfig {
    /// The kind's name in files (`"barrel-roll"`, …).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::config::{TrajectoryConfig, LoopConfig};
    /// assert_eq!(TrajectoryConfig::Loop(LoopConfig::default()).kind(), "loop");
    /// ```
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Hover(_) => "hover",
            Self::Line(_) => "line",
            Self::Circle(_) => "circle",
            Self::Loop(_) => "loop",
            Self::BarrelRoll(_) => "barrel-roll",
            Self::FigureEight(_) => "figure-eight",
            Self::Cycloid(_) => "cycloid",
            #[cfg(feature = "min-snap")]
            Self::Waypoints(_) => "waypoints",
        }
    }

    /// The slow-down factor, if any.
    #[must_use]
    pub fn slowdown(&self) -> Option<f64> {
        match self {
            Self::Hover(c) => c.slowdown,
            Self::Line(c) => c.slowdown,
            Self::Circle(c) => c.slowdown,
            Self::Loop(c) => c.slowdown,
            Self::BarrelRoll(c) => c.slowdown,
            Self::FigureEight(c) => c.slowdown,
            Self::Cycloid(c) => c.slowdown,
            #[cfg(feature = "min-snap")]
            Self::Waypoints(c) => c.slowdown,
        }
    }

    /// One line saying what the trajectory is, its size and speed (accelerations in g of size
    /// `gravity`, m/s²), and the slow-down.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::config::{LoopConfig, TrajectoryConfig};
    /// let line = TrajectoryConfig::Loop(LoopConfig::default()).describe(9.81);
    /// assert_eq!(line, "vertical loop of radius 1.5 m at 2 g");
    /// ```
    #[must_use]
    pub fn describe(&self, gravity: f64) -> String {
        let in_g = |a: f64| {
            if gravity > 0.0 {
                format!("{} g", brief(a / gravity))
            } else {
                format!("{} m/s²", brief(a))
            }
        };
        let mut line = match self {
            Self::Hover(c) => format!("hover at {} m", brief_vector(&c.position)),
            Self::Line(c) => format!(
                "line from {} to {} m in {} s",
                brief_vector(&c.start),
                brief_vector(&c.end),
                brief(c.move_duration)
            ),
            Self::Circle(c) => format!(
                "circle of radius {} m at {} m/s",
                brief(c.radius),
                brief(c.speed)
            ),
            Self::Loop(c) => format!(
                "vertical loop of radius {} m at {}",
                brief(c.radius),
                in_g(c.centripetal_acceleration)
            ),
            Self::BarrelRoll(c) => format!(
                "barrel roll of radius {} m at {}, {} m/s forward",
                brief(c.radius),
                in_g(c.centripetal_acceleration),
                brief(c.forward_speed)
            ),
            Self::FigureEight(c) => format!(
                "figure-eight of half-width {} m, period {} s",
                brief(c.half_width),
                brief(c.period)
            ),
            Self::Cycloid(c) => format!(
                "curtate cycloid (rolling radius {} m, tracing radius {} m, period {} s) climbing {} m",
                brief(c.rolling_radius),
                brief(c.tracing_radius),
                brief(c.period),
                brief(c.climb)
            ),
            #[cfg(feature = "min-snap")]
            Self::Waypoints(c) => format!(
                "minimum snap through {} waypoints{}",
                c.points.len(),
                if c.closed { ", closed" } else { "" }
            ),
        };
        if let Some(f) = self.slowdown() {
            line.push_str(&format!(", {}x slower", brief(f)));
        }
        line
    }

    /// Checks every parameter without planning (cheap; what loading a file checks), naming the
    /// first bad key.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::config::{BarrelRollConfig, TrajectoryConfig};
    /// use aerobat_flat::nalgebra::Vector3;
    /// let up = TrajectoryConfig::BarrelRoll(BarrelRollConfig { direction: Vector3::z(), ..Default::default() });
    /// let err = up.validate().unwrap_err();
    /// assert_eq!((err.key.as_str(), err.reason.as_str()), ("direction", "must not be vertical (the roll needs an up side)"));
    /// ```
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Self::Hover(c) => {
                vector("position", &c.position)?;
            }
            Self::Line(c) => {
                vector("start", &c.start)?;
                vector("end", &c.end)?;
                finite("start_time", c.start_time)?;
                positive("move_duration", c.move_duration)?;
            }
            Self::Circle(c) => {
                vector("center", &c.center)?;
                direction("normal", &c.normal)?;
                positive("radius", c.radius)?;
                positive("speed", c.speed)?;
            }
            Self::Loop(c) => {
                vector("center", &c.center)?;
                positive("radius", c.radius)?;
                positive("centripetal_acceleration", c.centripetal_acceleration)?;
            }
            Self::BarrelRoll(c) => {
                let d = direction("direction", &c.direction)?;
                if d.z.abs() > (1.0 - 1e-6) * d.norm() {
                    return Err(ConfigError::new(
                        "direction",
                        "must not be vertical (the roll needs an up side)",
                    ));
                }
                vector("axis_point", &c.axis_point)?;
                positive("radius", c.radius)?;
                non_negative("forward_speed", c.forward_speed)?;
                positive("centripetal_acceleration", c.centripetal_acceleration)?;
            }
            Self::FigureEight(c) => {
                vector("center", &c.center)?;
                positive("half_width", c.half_width)?;
                positive("period", c.period)?;
            }
            Self::Cycloid(c) => {
                positive("rolling_radius", c.rolling_radius)?;
                non_negative("tracing_radius", c.tracing_radius)?;
                positive("period", c.period)?;
                finite("climb", c.climb)?;
                finite("climb_start", c.climb_start)?;
                positive("climb_duration", c.climb_duration)?;
                vector("origin", &c.origin)?;
            }
            #[cfg(feature = "min-snap")]
            Self::Waypoints(c) => {
                c.time_allocation()?;
            }
        }
        if let Some(s) = self.slowdown() {
            positive("slowdown", s)?;
        }
        Ok(())
    }

    /// Validates and plans the trajectory (minimum snap solves its system here), slowed down
    /// when asked. A planning failure names `points` for waypoints, `slowdown` for the time
    /// scaling, and the table itself (key `""`) otherwise.
    pub fn build(&self) -> Result<DynTrajectory, ConfigError> {
        self.validate()?;
        let inner: DynTrajectory = match self {
            Self::Hover(c) => Box::new(Hover::new(c.position)),
            Self::Line(c) => Box::new(planned(Line::new(
                c.start,
                c.end,
                c.start_time,
                c.move_duration,
            ))?),
            Self::Circle(c) => {
                Box::new(planned(Circle::new(c.center, c.normal, c.radius, c.speed))?)
            }
            Self::Loop(c) => Box::new(planned(Circle::vertical_loop(
                c.center,
                c.radius,
                c.centripetal_acceleration,
            ))?),
            Self::BarrelRoll(c) => Box::new(planned(BarrelRoll::new(
                c.axis_point,
                c.direction,
                c.radius,
                c.forward_speed,
                (c.centripetal_acceleration / c.radius).sqrt(),
            ))?),
            Self::FigureEight(c) => {
                Box::new(planned(FigureEight::new(c.center, c.half_width, c.period))?)
            }
            Self::Cycloid(c) => Box::new(
                planned(PaperCycloid::new(
                    c.rolling_radius,
                    c.tracing_radius,
                    c.period,
                    c.climb,
                    c.climb_start,
                    c.climb_duration,
                ))?
                .with_origin(c.origin),
            ),
            #[cfg(feature = "min-snap")]
            Self::Waypoints(c) => {
                let waypoints = c.points.iter().map(|w| Waypoint::new(*w)).collect();
                let mut problem = MinSnap::new(waypoints, c.time_allocation()?);
                if c.closed {
                    problem = problem.closed();
                }
                Box::new(
                    problem
                        .plan()
                        .map_err(|e| ConfigError::new("points", e.to_string()))?,
                )
            }
        };
        match self.slowdown() {
            None => Ok(inner),
            Some(f) => {
                Ok(Box::new(TimeScaled::slowed(inner, f).map_err(|e| {
                    ConfigError::new("slowdown", e.to_string())
                })?))
            }
        }
    }
}

impl TryFrom<&TrajectoryConfig> for DynTrajectory {
    type Error = ConfigError;
    fn try_from(config: &TrajectoryConfig) -> Result<Self, ConfigError> {
        config.build()
    }
}

/// The heading strategy that completes R_R from the thrust axis (default: the velocity heading,
/// the paper's §5).
///
/// # Example
/// ```
/// use aerobat_flat::config::{FixedHeadingConfig, HeadingConfig};
/// use aerobat_flat::Heading;
/// use aerobat_flat::nalgebra::Vector3;
/// let fixed = HeadingConfig::Fixed(FixedHeadingConfig { direction: Vector3::y() });
/// assert_eq!(fixed.build((0.0, 1.0))?, Heading::Fixed { direction_world: Vector3::y() });
/// let zero = HeadingConfig::Fixed(FixedHeadingConfig { direction: Vector3::zeros() });
/// assert_eq!(zero.build((0.0, 1.0)).unwrap_err().key, "direction");
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "kebab-case"))]
pub enum HeadingConfig {
    /// `velocity`: ē_x in the plane of ē_z and ṙ_R (undefined at rest).
    Velocity(VelocityHeadingConfig),
    /// `fixed`: ē_x along the projection of a fixed world direction.
    Fixed(FixedHeadingConfig),
    /// `minimal-rotation`: parallel transport from an initial world direction.
    MinimalRotation(MinimalRotationHeadingConfig),
}

impl Default for HeadingConfig {
    fn default() -> Self {
        Self::Velocity(VelocityHeadingConfig {})
    }
}

/// `velocity`: no keys.
///
/// # Example
/// ```
/// use aerobat_flat::config::{HeadingConfig, VelocityHeadingConfig};
/// assert_eq!(HeadingConfig::Velocity(VelocityHeadingConfig {}), HeadingConfig::default());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct VelocityHeadingConfig {}

/// `fixed`: the heading direction.
///
/// # Example
/// ```
/// assert_eq!(aerobat_flat::config::FixedHeadingConfig::default().direction.x, 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FixedHeadingConfig {
    /// The heading direction, world, non-zero (default e_x).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub direction: Vector3<f64>,
}

impl Default for FixedHeadingConfig {
    fn default() -> Self {
        Self {
            direction: Vector3::x(),
        }
    }
}

/// `minimal-rotation`: the initial heading direction.
///
/// # Example
/// ```
/// use aerobat_flat::config::{HeadingConfig, MinimalRotationHeadingConfig};
/// let h = HeadingConfig::MinimalRotation(MinimalRotationHeadingConfig::default());
/// assert_eq!(h.build((0.0, 2.0))?.name(), "minimal-rotation");
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct MinimalRotationHeadingConfig {
    /// The heading direction at the start of the span, world, non-zero (default e_x).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub direction: Vector3<f64>,
}

impl Default for MinimalRotationHeadingConfig {
    fn default() -> Self {
        Self {
            direction: Vector3::x(),
        }
    }
}

impl HeadingConfig {
    /// The kind's name in files.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Velocity(_) => "velocity",
            Self::Fixed(_) => "fixed",
            Self::MinimalRotation(_) => "minimal-rotation",
        }
    }

    /// Checks the direction (finite, non-zero).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Self::Velocity(_) => Ok(()),
            Self::Fixed(c) => direction("direction", &c.direction).map(drop),
            Self::MinimalRotation(c) => direction("direction", &c.direction).map(drop),
        }
    }

    /// The strategy; the minimal-rotation heading integrates over `span` (s), the flown time span.
    pub fn build(&self, span: (f64, f64)) -> Result<Heading, ConfigError> {
        self.validate()?;
        Ok(match *self {
            Self::Velocity(_) => Heading::Velocity,
            Self::Fixed(c) => Heading::Fixed {
                direction_world: c.direction,
            },
            Self::MinimalRotation(c) => Heading::MinimalRotation {
                initial_direction_world: c.direction,
                span: Some(span),
            },
        })
    }
}

#[cfg(test)]
mod tests;
