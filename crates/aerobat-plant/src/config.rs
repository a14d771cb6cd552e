//! The configuration of the vehicle and the air it flies in, as plain data: [`VehicleSpec`]
//! (mass properties, rotor layout and limits, saturation policy, drag, motor lag) and
//! [`WindConfig`] (calm, constant, gust, Dryden turbulence; a newtype variant per kind). With the
//! `serde` feature both deserialize from the `[vehicle]` and `[simulation.wind]` tables of a
//! scenario file (unknown keys refused; inertia as `[Ixx, Iyy, Izz]` or a 3×3 matrix, drag as one
//! number or three). `validate`/`build` check every value — finite, positive, the mass and inertia
//! ranges double precision can fly, the rotor interval — and fail with a [`ConfigError`] naming
//! the key.

use aerobat_core::RigidBodyParams;
use aerobat_core::config::{ConfigError, finite, non_negative, positive, short, vector};
use nalgebra::{Matrix3, Vector3};

use crate::PlantError;
use crate::allocation::Layout;
use crate::mixer::SaturationPolicy;
use crate::quadrotor::{MotorLag, QuadrotorParams};
use crate::wind::{DrydenParams, Wind};

/// The mass range a vehicle (or a controller's model) may have, kg: a milligram to a thousand
/// tonnes. Beyond it the products the laws form (m·g, m·r⁽⁴⁾) leave double precision — mass
/// 1e308 overflowed to a non-finite wrench at t = 0, a subnormal 5e-324 gave no thrust at all.
pub const MASS_RANGE_KG: (f64, f64) = (1e-6, 1e6);

/// The range of a principal moment of inertia (and the largest entry of the matrix), kg·m²:
/// beyond it the torques and angular accelerations the laws form leave double precision, as the
/// mass range does for forces.
pub const INERTIA_RANGE_KG_M2: (f64, f64) = (1e-12, 1e6);

/// The largest gravity a plant may fly in, m/s² (about 100 g): beyond it the reference's
/// r̈_R − g and the vehicle's weight leave the range where a flight means anything (gravity
/// −1e308 overflowed in planning and was blamed on the trajectory).
pub const MAX_GRAVITY: f64 = 1e3;

/// `g` (world, m/s²) if its components are finite and its size at most [`MAX_GRAVITY`].
///
/// # Example
/// ```
/// use aerobat_plant::nalgebra::Vector3;
/// let err = aerobat_plant::config::check_gravity("gravity", &Vector3::new(0.0, 0.0, -1e308)).unwrap_err();
/// assert_eq!(err.reason, "|g| must be at most 1000 m/s² (about 100 g), got 1e308 m/s²");
/// ```
pub fn check_gravity(key: &str, g: &Vector3<f64>) -> Result<Vector3<f64>, ConfigError> {
    let g = vector(key, g)?;
    // The largest component first: the norm of (0, 0, -1e308) overflows.
    let size = if g.amax() > MAX_GRAVITY {
        g.amax()
    } else {
        g.norm()
    };
    if size <= MAX_GRAVITY {
        Ok(g)
    } else {
        Err(ConfigError::new(
            key,
            format!(
                "|g| must be at most {MAX_GRAVITY} m/s² (about 100 g), got {} m/s²",
                short(size)
            ),
        ))
    }
}

/// A plain description of a vehicle, as a scenario's `[vehicle]` table gives it; the default is
/// the reference vehicle ([`VehicleSpec::reference`]). [`VehicleSpec::build`] validates it into
/// [`QuadrotorParams`] (also [`QuadrotorParams::from_spec`], with the plant's own error).
///
/// # Example
/// ```
/// use aerobat_plant::{QuadrotorParams, VehicleSpec};
/// let spec = VehicleSpec { rotor_force_min: 0.0, rotor_force_max: 8.0, ..VehicleSpec::reference() };
/// let params = spec.build()?;
/// assert_eq!(params.mixer().limits().max(), 8.0);
/// let heavy = VehicleSpec { mass: 1e9, ..VehicleSpec::reference() };
/// assert_eq!(heavy.build().unwrap_err().key, "mass");
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct VehicleSpec {
    /// Mass m, kg (default 0.8).
    pub mass: f64,
    /// Inertia Θ in body coordinates (symmetric positive definite), kg·m² (default
    /// diag(0.005, 0.005, 0.009)).
    #[cfg_attr(feature = "serde", serde(with = "inertia"))]
    pub inertia: Matrix3<f64>,
    /// Arm length a (center of mass to rotor hub), m (default 0.17).
    pub arm_length: f64,
    /// Torque coefficient b (reaction torque per newton of rotor force), m (default 0.016).
    pub torque_coefficient: f64,
    /// Rotor layout (`"plus"`/`"+"` or `"x"`; default the paper's "+").
    pub layout: Layout,
    /// F_min per rotor, N (default −∞: none).
    pub rotor_force_min: f64,
    /// F_max per rotor, N (default +∞: none).
    pub rotor_force_max: f64,
    /// What to give up when the rotors saturate (`"prioritized"` or `"clamp"`).
    pub saturation_policy: SaturationPolicy,
    /// First-order motor lag time constant, s (default none: instantaneous rotors).
    pub motor_time_constant: Option<f64>,
    /// Linear body drag coefficients (d_x, d_y, d_z), kg/s (`drag`: one number or three;
    /// default none).
    #[cfg_attr(feature = "serde", serde(rename = "drag", with = "drag"))]
    pub body_drag: [f64; 3],
}

impl Default for VehicleSpec {
    /// [`VehicleSpec::reference`].
    fn default() -> Self {
        Self::reference()
    }
}

impl VehicleSpec {
    /// The reference vehicle: m = 0.8 kg, Θ = diag(0.005, 0.005, 0.009) kg·m², "+" layout,
    /// a = 0.17 m, b = 0.016 m, unlimited rotors, default policy, no drag, no motor lag.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_plant::VehicleSpec::reference().mass, 0.8);
    /// ```
    #[must_use]
    pub fn reference() -> Self {
        Self {
            mass: 0.8,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.005, 0.005, 0.009)),
            layout: Layout::Plus,
            arm_length: 0.17,
            torque_coefficient: 0.016,
            rotor_force_min: f64::NEG_INFINITY,
            rotor_force_max: f64::INFINITY,
            saturation_policy: SaturationPolicy::default(),
            motor_time_constant: None,
            body_drag: [0.0; 3],
        }
    }

    /// Checks every value and builds the parameters: mass and inertia ([`mass_properties`]),
    /// arm length and torque coefficient positive, a rotor interval F_min < F_max with
    /// F_max > 0, drag not negative, a positive motor time constant, and the allocation.
    pub fn build(&self) -> Result<QuadrotorParams, ConfigError> {
        mass_properties(self.mass, &self.inertia)?;
        positive("arm_length", self.arm_length)?;
        positive("torque_coefficient", self.torque_coefficient)?;
        let (min, max) = (self.rotor_force_min, self.rotor_force_max);
        if min.is_nan() {
            return Err(ConfigError::new(
                "rotor_force_min",
                "must be a number, got NaN",
            ));
        }
        if !(max > 0.0) {
            return Err(ConfigError::new(
                "rotor_force_max",
                format!(
                    "must be positive (a rotor that cannot push up cannot lift the vehicle), got {} N",
                    short(max)
                ),
            ));
        }
        if !(min < max) {
            return Err(ConfigError::new(
                "rotor_force_max",
                format!("must be greater than rotor_force_min ({min} N), got {max} N"),
            ));
        }
        for (i, d) in self.body_drag.iter().enumerate() {
            non_negative(&format!("drag[{i}]"), *d)?;
        }
        self.motor_lag()?;
        QuadrotorParams::from_spec(self).map_err(|e| plant_error(&e))
    }

    /// The motor lag, if the vehicle has one.
    pub fn motor_lag(&self) -> Result<Option<MotorLag>, ConfigError> {
        self.motor_time_constant
            .map(|t| {
                positive("motor_time_constant", t)?;
                MotorLag::new(t).map_err(|e| ConfigError::new("motor_time_constant", e.to_string()))
            })
            .transpose()
    }

    /// Refuses rotors that cannot hold the vehicle in hover under gravity of size `gravity`
    /// (m/s²): N·F_max ≤ m·g (it can only fall) or N·F_min > m·g (it can only climb).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::VehicleSpec;
    /// let weak = VehicleSpec { rotor_force_max: 1.0, ..VehicleSpec::reference() };
    /// assert!(weak.check_hover(9.81).unwrap_err().reason.contains("cannot hover"));
    /// ```
    pub fn check_hover(&self, gravity: f64) -> Result<(), ConfigError> {
        let weight = self.mass * gravity;
        let rotors = 4.0;
        if rotors * self.rotor_force_max <= weight {
            return Err(ConfigError::new(
                "rotor_force_max",
                format!(
                    "4 rotors of at most {} N lift {} N, not more than the weight m·|g| = {} N; the vehicle cannot hover",
                    short(self.rotor_force_max),
                    short(rotors * self.rotor_force_max),
                    short(weight)
                ),
            ));
        }
        if rotors * self.rotor_force_min > weight {
            return Err(ConfigError::new(
                "rotor_force_min",
                format!(
                    "4 rotors of at least {} N push {} N, more than the weight m·|g| = {} N; the vehicle cannot hover",
                    short(self.rotor_force_min),
                    short(rotors * self.rotor_force_min),
                    short(weight)
                ),
            ));
        }
        Ok(())
    }
}

/// Mass properties within [`MASS_RANGE_KG`] and [`INERTIA_RANGE_KG_M2`], every inertia entry
/// finite, and physical ([`RigidBodyParams::new`]: symmetric, positive definite, triangle
/// inequality); keys `mass` and `inertia`.
///
/// # Example
/// ```
/// use aerobat_plant::nalgebra::Matrix3;
/// let err = aerobat_plant::config::mass_properties(0.8, &Matrix3::from_diagonal_element(1e308)).unwrap_err();
/// assert_eq!(err.key, "inertia");
/// assert!(err.reason.contains("must not exceed 1e6 kg·m², got 1e308"));
/// ```
pub fn mass_properties(mass: f64, inertia: &Matrix3<f64>) -> Result<RigidBodyParams, ConfigError> {
    positive("mass", mass)?;
    let (lo, hi) = MASS_RANGE_KG;
    if !(lo..=hi).contains(&mass) {
        return Err(ConfigError::new(
            "mass",
            format!("must lie between {lo:e} and {hi:e} kg, got {mass:e} kg"),
        ));
    }
    for (k, v) in inertia.iter().enumerate() {
        if !v.is_finite() {
            return Err(ConfigError::new(
                "inertia",
                format!(
                    "entry ({}, {}) must be a finite number, got {}",
                    k % 3,
                    k / 3,
                    short(*v)
                ),
            ));
        }
    }
    let (lo, hi) = INERTIA_RANGE_KG_M2;
    for i in 0..3 {
        let d = inertia[(i, i)];
        if d > 0.0 && d < lo {
            return Err(ConfigError::new(
                "inertia",
                format!("a principal moment must be at least {lo:e} kg·m², got {d:e}"),
            ));
        }
    }
    let largest = inertia.amax();
    if largest > hi {
        return Err(ConfigError::new(
            "inertia",
            format!("entries must not exceed {hi:e} kg·m², got {largest:e}"),
        ));
    }
    RigidBodyParams::new(mass, *inertia).map_err(|e| {
        let key = match e {
            aerobat_core::ParamError::NonFinite { name }
            | aerobat_core::ParamError::NonPositive { name, .. } => name,
            _ => "inertia",
        };
        ConfigError::new(key, e.to_string())
    })
}

/// A plant parameter error under the key of [`VehicleSpec`] it came from.
fn plant_error(err: &PlantError) -> ConfigError {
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
    ConfigError::new(key, err.to_string())
}

/// The wind (default calm). Wind acts through the vehicle's body drag alone
/// ([`QuadrotorParams::check_wind`]).
///
/// # Example
/// ```
/// use aerobat_plant::config::{DrydenWindConfig, WindConfig};
/// use aerobat_plant::nalgebra::Vector3;
/// let dryden = WindConfig::Dryden(DrydenWindConfig { velocity: Vector3::new(2.0, 0.0, 0.0), altitude: 10.0 });
/// let wind = dryden.build(7)?;
/// assert!(!wind.is_calm());
/// let low = WindConfig::Dryden(DrydenWindConfig { velocity: Vector3::zeros(), altitude: 0.0 });
/// assert_eq!(low.build(7).unwrap_err().key, "altitude");
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "kebab-case"))]
pub enum WindConfig {
    /// `calm`: no wind.
    Calm(CalmWindConfig),
    /// `constant`: a constant velocity.
    Constant(ConstantWindConfig),
    /// `gust`: mean + amplitude·sin(ω t + φ).
    Gust(GustWindConfig),
    /// `dryden`: Dryden turbulence about a mean wind at an altitude.
    Dryden(DrydenWindConfig),
}

impl Default for WindConfig {
    fn default() -> Self {
        Self::Calm(CalmWindConfig {})
    }
}

/// `calm`: no keys.
///
/// # Example
/// ```
/// use aerobat_plant::config::{CalmWindConfig, WindConfig};
/// assert!(WindConfig::Calm(CalmWindConfig {}).build(0)?.is_calm());
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CalmWindConfig {}

/// `constant`: the wind velocity.
///
/// # Example
/// ```
/// use aerobat_plant::config::{ConstantWindConfig, WindConfig};
/// use aerobat_plant::nalgebra::Vector3;
/// let wind = WindConfig::Constant(ConstantWindConfig { velocity: Vector3::x() }).build(0)?;
/// assert_eq!(wind.velocity_world(5.0), Vector3::x());
/// # Ok::<(), aerobat_core::config::ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ConstantWindConfig {
    /// Velocity, world, m/s (default 0).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub velocity: Vector3<f64>,
}

/// `gust`: a sinusoidal gust about a mean wind.
///
/// # Example
/// ```
/// let g = aerobat_plant::config::GustWindConfig::default();
/// assert_eq!((g.angular_frequency, g.phase), (1.0, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct GustWindConfig {
    /// Mean velocity, world, m/s (default 0).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub velocity: Vector3<f64>,
    /// Amplitude per axis, world, m/s (default 0).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub amplitude: Vector3<f64>,
    /// Angular frequency ω, rad/s (default 1).
    pub angular_frequency: f64,
    /// Phase φ, rad (default 0).
    pub phase: f64,
}

impl Default for GustWindConfig {
    fn default() -> Self {
        Self {
            velocity: Vector3::zeros(),
            amplitude: Vector3::zeros(),
            angular_frequency: 1.0,
            phase: 0.0,
        }
    }
}

/// `dryden`: low-altitude Dryden turbulence ([`DrydenParams::low_altitude`]).
///
/// # Example
/// ```
/// assert_eq!(aerobat_plant::config::DrydenWindConfig::default().altitude, 10.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct DrydenWindConfig {
    /// Mean velocity, world, m/s (default 0).
    #[cfg_attr(feature = "serde", serde(with = "aerobat_core::config::vec3"))]
    pub velocity: Vector3<f64>,
    /// Altitude, m (default 10).
    pub altitude: f64,
}

impl Default for DrydenWindConfig {
    fn default() -> Self {
        Self {
            velocity: Vector3::zeros(),
            altitude: 10.0,
        }
    }
}

impl WindConfig {
    /// The kind's name in files.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Calm(_) => "calm",
            Self::Constant(_) => "constant",
            Self::Gust(_) => "gust",
            Self::Dryden(_) => "dryden",
        }
    }

    /// Checks every value (finite vectors and frequency, positive altitude).
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self {
            Self::Calm(_) => {}
            Self::Constant(c) => {
                vector("velocity", &c.velocity)?;
            }
            Self::Gust(c) => {
                vector("velocity", &c.velocity)?;
                vector("amplitude", &c.amplitude)?;
                finite("angular_frequency", c.angular_frequency)?;
                finite("phase", c.phase)?;
            }
            Self::Dryden(c) => {
                vector("velocity", &c.velocity)?;
                positive("altitude", c.altitude)?;
            }
        }
        Ok(())
    }

    /// The wind; `seed` seeds the turbulence generator (unused by the other kinds).
    pub fn build(&self, seed: u64) -> Result<Wind, ConfigError> {
        self.validate()?;
        let wind = match *self {
            Self::Calm(_) => Ok(Wind::calm()),
            Self::Constant(c) => Wind::constant(c.velocity),
            Self::Gust(c) => Wind::gust(c.velocity, c.amplitude, c.angular_frequency, c.phase),
            Self::Dryden(c) => {
                Wind::turbulence(&DrydenParams::low_altitude(c.velocity, c.altitude, seed))
            }
        };
        wind.map_err(|e| ConfigError::new("", e.to_string()))
    }
}

/// The file form of an inertia: `[Ixx, Iyy, Izz]` (diagonal) or `[[..], [..], [..]]`.
#[cfg(feature = "serde")]
pub mod inertia {
    use nalgebra::Matrix3;
    use serde::de::{self, Deserializer, SeqAccess, Visitor};

    const SHAPE: &str = "must be [Ixx, Iyy, Izz] (kg·m²) or a 3x3 matrix [[..], [..], [..]]";

    /// Reads either form into `Some`, for an optional key
    /// (`#[serde(default, deserialize_with = "aerobat_plant::config::inertia::some")]`).
    pub fn some<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Matrix3<f64>>, D::Error> {
        deserialize(d).map(Some)
    }

    /// One entry of the list: a number (diagonal form) or a row (matrix form).
    enum Entry {
        Number(f64),
        Row(Vec<f64>),
    }

    impl<'de> serde::Deserialize<'de> for Entry {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct EntryVisitor;
            impl<'de> Visitor<'de> for EntryVisitor {
                type Value = Entry;
                fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                    f.write_str("a number or a row of numbers")
                }
                fn visit_f64<E: de::Error>(self, v: f64) -> Result<Entry, E> {
                    Ok(Entry::Number(v))
                }
                fn visit_i64<E: de::Error>(self, v: i64) -> Result<Entry, E> {
                    Ok(Entry::Number(v as f64))
                }
                fn visit_u64<E: de::Error>(self, v: u64) -> Result<Entry, E> {
                    Ok(Entry::Number(v as f64))
                }
                fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Entry, A::Error> {
                    let mut row = Vec::new();
                    while let Some(v) = seq.next_element::<f64>()? {
                        row.push(v);
                    }
                    if row.len() != 3 {
                        return Err(de::Error::custom(format!(
                            "a row of the 3x3 inertia needs 3 numbers, got {}",
                            row.len()
                        )));
                    }
                    Ok(Entry::Row(row))
                }
            }
            d.deserialize_any(EntryVisitor)
        }
    }

    /// Reads either form.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix3<f64>, D::Error> {
        struct InertiaVisitor;
        impl<'de> Visitor<'de> for InertiaVisitor {
            type Value = Matrix3<f64>;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("[Ixx, Iyy, Izz] or a 3x3 matrix [[..], [..], [..]]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Matrix3<f64>, A::Error> {
                let mut entries = Vec::new();
                while let Some(v) = seq.next_element::<Entry>()? {
                    entries.push(v);
                }
                if entries.len() != 3 {
                    return Err(de::Error::custom(format!(
                        "{SHAPE}, got {} entries",
                        entries.len()
                    )));
                }
                let mut m = Matrix3::zeros();
                for (i, e) in entries.iter().enumerate() {
                    match (e, &entries[0]) {
                        (Entry::Number(v), Entry::Number(_)) => m[(i, i)] = *v,
                        (Entry::Row(r), Entry::Row(_)) => {
                            for (j, v) in r.iter().enumerate() {
                                m[(i, j)] = *v;
                            }
                        }
                        _ => {
                            return Err(de::Error::custom(format!(
                                "{SHAPE}; do not mix numbers and rows"
                            )));
                        }
                    }
                }
                Ok(m)
            }
        }
        d.deserialize_seq(InertiaVisitor)
    }
}

/// The file form of the body drag: one number for every axis, or `[dx, dy, dz]`.
#[cfg(feature = "serde")]
mod drag {
    use serde::de::{self, Deserializer, SeqAccess, Visitor};

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
        struct DragVisitor;
        impl<'de> Visitor<'de> for DragVisitor {
            type Value = [f64; 3];
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a number or [dx, dy, dz]")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<[f64; 3], E> {
                Ok([v; 3])
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<[f64; 3], E> {
                Ok([v as f64; 3])
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<[f64; 3], E> {
                Ok([v as f64; 3])
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; 3], A::Error> {
                let mut row = Vec::new();
                while let Some(v) = seq.next_element::<f64>()? {
                    row.push(v);
                }
                <[f64; 3]>::try_from(row.as_slice()).map_err(|_| {
                    de::Error::custom(format!(
                        "must be one number or [dx, dy, dz] (kg/s), got {} entries",
                        row.len()
                    ))
                })
            }
        }
        d.deserialize_any(DragVisitor)
    }
}

#[cfg(feature = "serde")]
mod names {
    //! The file names of the layout and the saturation policy.

    use serde::de::{self, Deserializer};

    use crate::allocation::Layout;
    use crate::mixer::SaturationPolicy;

    impl<'de> serde::Deserialize<'de> for Layout {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            match <String as serde::Deserialize>::deserialize(d)?.as_str() {
                "plus" | "+" => Ok(Layout::Plus),
                "x" => Ok(Layout::X),
                other => Err(de::Error::custom(format!(
                    "must be \"plus\" or \"x\", got \"{other}\""
                ))),
            }
        }
    }

    impl<'de> serde::Deserialize<'de> for SaturationPolicy {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            match <String as serde::Deserialize>::deserialize(d)?.as_str() {
                "prioritized" => Ok(SaturationPolicy::default()),
                "clamp" => Ok(SaturationPolicy::Clamp),
                other => Err(de::Error::custom(format!(
                    "must be \"prioritized\" or \"clamp\", got \"{other}\""
                ))),
            }
        }
    }
}

#[cfg(test)]
mod tests;
