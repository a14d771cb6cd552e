//! Wind: calm, a constant vector, a sinusoidal gust, or seeded Dryden turbulence — always a
//! deterministic function of time, because systems are immutable and the plant derivative is
//! evaluated at every Runge–Kutta stage.
//!
//! Turbulence is the Dryden model (MIL-F-8785C) realized as a sum of sinusoids: for each of the
//! three axes (u along the horizontal mean wind, v horizontal across it, w vertical) N
//! frequencies are drawn at construction, one log-uniformly inside each of N log-spaced bins of
//! the reduced frequency x = Lω/V ∈ [10⁻², 10²], with amplitude √(2 Φ(ω) Δω) of the one-sided
//! Dryden spectrum
//! Φ_u(ω) = σ_u² (2L_u/(πV)) / (1 + (L_u ω/V)²),
//! Φ_{v,w}(ω) = σ² (L/(πV)) (1 + 3(Lω/V)²) / (1 + (Lω/V)²)²,
//! and a uniform phase, from `Xoshiro256PlusPlus::seed_from_u64(seed)`. The amplitudes are then
//! scaled so that the realized variance Σ a_k²/2 equals σ² exactly (the 1–2 % of the spectrum
//! outside the band is spread over it). Same seed, same wind.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::PlantError;

/// Reduced-frequency band x = Lω/V of the turbulence components.
const REDUCED_FREQUENCY_BAND: (f64, f64) = (1e-2, 1e2);

/// Feet per metre, for the MIL-F-8785C low-altitude formulas (which are stated in feet).
const FEET_PER_METRE: f64 = 1.0 / 0.3048;

/// Parameters of Dryden turbulence.
///
/// # Example
/// ```
/// use aerobat_plant::DrydenParams;
/// use nalgebra::Vector3;
/// let p = DrydenParams::low_altitude(Vector3::new(5.0, 0.0, 0.0), 10.0, 7);
/// assert!(p.intensity[0] > p.intensity[2]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenParams {
    /// Mean wind, world coordinates, m/s.
    pub mean_wind_world: Vector3<f64>,
    /// Intensities σ_u, σ_v, σ_w (standard deviations), m/s, ≥ 0.
    pub intensity: [f64; 3],
    /// Scale lengths L_u, L_v, L_w, m, > 0.
    pub length_scale: [f64; 3],
    /// Speed V that turns spatial into temporal frequencies (frozen turbulence), m/s, > 0.
    pub airspeed: f64,
    /// Number N of sinusoids per axis, ≥ 1.
    pub components_per_axis: usize,
    /// Seed of the Xoshiro256++ generator that draws frequencies and phases.
    pub seed: u64,
}

impl DrydenParams {
    /// The MIL-F-8785C low-altitude model at `altitude` (m, clamped to [10, 1000] ft) with the
    /// horizontal speed of `mean_wind_world` as W₂₀: σ_w = 0.1 W₂₀,
    /// σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4, L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2
    /// (h in ft); V = max(W₂₀, 1 m/s); 32 components per axis.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::DrydenParams;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let p = DrydenParams::low_altitude(Vector3::new(3.0, 4.0, 0.0), 50.0, 1);
    /// assert_relative_eq!(p.intensity[2], 0.5, epsilon = 1e-12);
    /// assert_relative_eq!(p.length_scale[2], 50.0, epsilon = 1e-9);
    /// ```
    #[must_use]
    pub fn low_altitude(mean_wind_world: Vector3<f64>, altitude: f64, seed: u64) -> Self {
        let w20 = mean_wind_world.xy().norm();
        let h_ft = (altitude * FEET_PER_METRE).clamp(10.0, 1000.0);
        let k = 0.177 + 0.000823 * h_ft;
        let sigma_w = 0.1 * w20;
        let sigma_uv = sigma_w / k.powf(0.4);
        let l_uv = h_ft / k.powf(1.2) / FEET_PER_METRE;
        let l_w = h_ft / FEET_PER_METRE;
        Self {
            mean_wind_world,
            intensity: [sigma_uv, sigma_uv, sigma_w],
            length_scale: [l_uv, l_uv, l_w],
            airspeed: w20.max(1.0),
            components_per_axis: 32,
            seed,
        }
    }

    /// The one-sided Dryden spectrum Φ(ω) of `axis` (0 = u, 1 = v, 2 = w) at temporal
    /// angular frequency ω (rad/s), (m/s)²·s/rad; ∫₀^∞ Φ dω = σ².
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::DrydenParams;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let p = DrydenParams::low_altitude(Vector3::new(5.0, 0.0, 0.0), 10.0, 7);
    /// let l_over_v = p.length_scale[0] / p.airspeed;
    /// assert_relative_eq!(p.spectrum(0, 0.0), p.intensity[0].powi(2) * 2.0 * l_over_v / std::f64::consts::PI);
    /// ```
    #[must_use]
    pub fn spectrum(&self, axis: usize, angular_frequency: f64) -> f64 {
        let axis = axis.min(2);
        let sigma = self.intensity[axis];
        let l_over_v = self.length_scale[axis] / self.airspeed;
        let x2 = (l_over_v * angular_frequency).powi(2);
        if axis == 0 {
            sigma * sigma * 2.0 * l_over_v / core::f64::consts::PI / (1.0 + x2)
        } else {
            sigma * sigma * l_over_v / core::f64::consts::PI * (1.0 + 3.0 * x2) / (1.0 + x2).powi(2)
        }
    }

    fn validate(&self) -> Result<(), PlantError> {
        if !self.mean_wind_world.iter().all(|c| c.is_finite()) {
            return Err(PlantError::NonFinite {
                name: "mean_wind_world",
            });
        }
        for &sigma in &self.intensity {
            if !sigma.is_finite() {
                return Err(PlantError::NonFinite {
                    name: "turbulence intensity",
                });
            }
            if sigma < 0.0 {
                return Err(PlantError::Negative {
                    name: "turbulence intensity",
                    value: sigma,
                });
            }
        }
        for &l in &self.length_scale {
            crate::allocation::check_positive("turbulence length scale", l)?;
        }
        crate::allocation::check_positive("airspeed", self.airspeed)?;
        if self.components_per_axis == 0 {
            return Err(PlantError::NonPositive {
                name: "components_per_axis",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// One sinusoid a·cos(ωt + φ).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    amplitude: f64,
    angular_frequency: f64,
    phase: f64,
}

/// A realized Dryden turbulence field: the mean wind plus three sums of sinusoids along the
/// turbulence axes (module docs give the construction).
///
/// # Example
/// ```
/// use aerobat_plant::{DrydenParams, Turbulence};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = DrydenParams::low_altitude(Vector3::new(5.0, 0.0, 0.0), 10.0, 42);
/// let turbulence = Turbulence::dryden(&params)?;
/// assert_relative_eq!(turbulence.variance()[0], params.intensity[0].powi(2), max_relative = 1e-12);
/// assert_eq!(turbulence.velocity_world(1.5), Turbulence::dryden(&params)?.velocity_world(1.5));
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Turbulence {
    mean_world: Vector3<f64>,
    axes_world: [Vector3<f64>; 3],
    components: [Box<[Component]>; 3],
}

impl Turbulence {
    /// Realizes Dryden turbulence from validated parameters (allocates its components once).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{DrydenParams, PlantError, Turbulence};
    /// use nalgebra::Vector3;
    /// let bad = DrydenParams { airspeed: 0.0, ..DrydenParams::low_altitude(Vector3::zeros(), 10.0, 1) };
    /// assert!(matches!(Turbulence::dryden(&bad), Err(PlantError::NonPositive { name: "airspeed", .. })));
    /// ```
    pub fn dryden(params: &DrydenParams) -> Result<Self, PlantError> {
        params.validate()?;
        let horizontal = Vector3::new(params.mean_wind_world.x, params.mean_wind_world.y, 0.0);
        let u = if horizontal.norm() > 1e-9 {
            horizontal.normalize()
        } else {
            Vector3::x()
        };
        let w = Vector3::z();
        let v = w.cross(&u);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
        let n = params.components_per_axis;
        let (x_lo, x_hi) = REDUCED_FREQUENCY_BAND;
        let ratio = (x_hi / x_lo).powf(1.0 / n as f64);
        let mut components: [Box<[Component]>; 3] = Default::default();
        for (axis, slot) in components.iter_mut().enumerate() {
            let v_over_l = params.airspeed / params.length_scale[axis];
            let mut list = Vec::with_capacity(n);
            let mut x_k = x_lo;
            for _ in 0..n {
                let x_next = x_k * ratio;
                let x = x_k * ratio.powf(rng.random::<f64>());
                let omega = x * v_over_l;
                let d_omega = (x_next - x_k) * v_over_l;
                let phase = core::f64::consts::TAU * rng.random::<f64>();
                list.push(Component {
                    amplitude: (2.0 * params.spectrum(axis, omega) * d_omega).sqrt(),
                    angular_frequency: omega,
                    phase,
                });
                x_k = x_next;
            }
            let realized: f64 = list.iter().map(|c| 0.5 * c.amplitude * c.amplitude).sum();
            let target = params.intensity[axis].powi(2);
            if realized > 0.0 {
                let gain = (target / realized).sqrt();
                for c in &mut list {
                    c.amplitude *= gain;
                }
            }
            *slot = list.into_boxed_slice();
        }
        Ok(Self {
            mean_world: params.mean_wind_world,
            axes_world: [u, v, w],
            components,
        })
    }

    /// The wind velocity at time `t` (s), world coordinates, m/s. Does not allocate.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{DrydenParams, Turbulence};
    /// use nalgebra::Vector3;
    /// let t = Turbulence::dryden(&DrydenParams::low_altitude(Vector3::new(5.0, 0.0, 0.0), 10.0, 9))?;
    /// assert!((t.velocity_world(3.0) - t.mean_world()).norm() < 10.0);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn velocity_world(&self, t: f64) -> Vector3<f64> {
        let mut out = self.mean_world;
        for (axis, list) in self.axes_world.iter().zip(self.components.iter()) {
            let s: f64 = list
                .iter()
                .map(|c| c.amplitude * (c.angular_frequency * t + c.phase).cos())
                .sum();
            out += axis * s;
        }
        out
    }

    /// The mean wind, world coordinates, m/s.
    #[must_use]
    pub fn mean_world(&self) -> &Vector3<f64> {
        &self.mean_world
    }

    /// The turbulence axes u, v, w in world coordinates (unit vectors).
    #[must_use]
    pub fn axes_world(&self) -> &[Vector3<f64>; 3] {
        &self.axes_world
    }

    /// The realized variances Σ a_k²/2 along u, v, w, (m/s)² (equal to σ² by construction).
    #[must_use]
    pub fn variance(&self) -> [f64; 3] {
        self.autocovariance(0.0)
    }

    /// The realized autocovariances Σ (a_k²/2) cos(ω_k τ) along u, v, w at lag `lag` (s), the
    /// long-time average of the product of the fluctuation at t and t + τ, (m/s)².
    #[must_use]
    pub fn autocovariance(&self, lag: f64) -> [f64; 3] {
        core::array::from_fn(|axis| {
            self.components[axis]
                .iter()
                .map(|c| 0.5 * c.amplitude * c.amplitude * (c.angular_frequency * lag).cos())
                .sum()
        })
    }
}

/// The kind of wind.
#[derive(Debug, Clone, PartialEq)]
enum WindKind {
    Calm,
    Constant(Vector3<f64>),
    Gust {
        mean_world: Vector3<f64>,
        amplitude_world: Vector3<f64>,
        angular_frequency: f64,
        phase: f64,
    },
    Turbulence(Turbulence),
}

/// The wind velocity field, a deterministic function of time (uniform in space).
///
/// Wind acts on the vehicle **only through its linear body drag**: the air-relative velocity
/// enters the plant as the drag force −R·D·Rᵀ(v − w). A vehicle whose drag is zero — the
/// reference vehicle ([`QuadrotorParams::reference`](crate::QuadrotorParams::reference)) and
/// the scenario default — flies exactly as in calm air whatever the wind. Use
/// [`Quadrotor::try_with_wind`](crate::Quadrotor::try_with_wind) (or
/// [`QuadrotorParams::check_wind`](crate::QuadrotorParams::check_wind)) to refuse that
/// combination.
///
/// # Example
/// ```
/// use aerobat_plant::Wind;
/// use nalgebra::Vector3;
/// let wind = Wind::constant(Vector3::new(3.0, 0.0, 0.0))?;
/// assert_eq!(wind.velocity_world(10.0).x, 3.0);
/// assert_eq!(Wind::calm().velocity_world(1.0), Vector3::zeros());
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Wind {
    kind: WindKind,
}

impl Default for Wind {
    /// Calm.
    fn default() -> Self {
        Self::calm()
    }
}

impl Wind {
    /// No wind.
    ///
    /// # Example
    /// ```
    /// assert!(aerobat_plant::Wind::calm().is_calm());
    /// ```
    #[must_use]
    pub fn calm() -> Self {
        Self {
            kind: WindKind::Calm,
        }
    }

    /// A constant wind, world coordinates, m/s.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{PlantError, Wind};
    /// use nalgebra::Vector3;
    /// assert!(matches!(Wind::constant(Vector3::new(f64::NAN, 0.0, 0.0)), Err(PlantError::NonFinite { .. })));
    /// ```
    pub fn constant(velocity_world: Vector3<f64>) -> Result<Self, PlantError> {
        check_finite_vector("wind velocity", &velocity_world)?;
        Ok(Self {
            kind: WindKind::Constant(velocity_world),
        })
    }

    /// A sinusoidal gust v(t) = mean + amplitude·sin(ω t + φ) (world coordinates, m/s;
    /// ω in rad/s, φ in rad).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::Wind;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let wind = Wind::gust(Vector3::new(2.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), std::f64::consts::PI, 0.0)?;
    /// assert_relative_eq!(wind.velocity_world(0.5).x, 3.0);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn gust(
        mean_world: Vector3<f64>,
        amplitude_world: Vector3<f64>,
        angular_frequency: f64,
        phase: f64,
    ) -> Result<Self, PlantError> {
        check_finite_vector("gust mean", &mean_world)?;
        check_finite_vector("gust amplitude", &amplitude_world)?;
        if !angular_frequency.is_finite() {
            return Err(PlantError::NonFinite {
                name: "gust angular frequency",
            });
        }
        if !phase.is_finite() {
            return Err(PlantError::NonFinite { name: "gust phase" });
        }
        Ok(Self {
            kind: WindKind::Gust {
                mean_world,
                amplitude_world,
                angular_frequency,
                phase,
            },
        })
    }

    /// Dryden turbulence (see [`Turbulence::dryden`]).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{DrydenParams, Wind};
    /// use nalgebra::Vector3;
    /// let wind = Wind::turbulence(&DrydenParams::low_altitude(Vector3::new(5.0, 0.0, 0.0), 10.0, 3))?;
    /// assert!(wind.velocity_world(2.0).iter().all(|c| c.is_finite()));
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn turbulence(params: &DrydenParams) -> Result<Self, PlantError> {
        Ok(Self {
            kind: WindKind::Turbulence(Turbulence::dryden(params)?),
        })
    }

    /// `true` for no wind (`Wind::calm()`; a constant wind of zero is not "calm" by this test,
    /// it is a wind that happens to be zero).
    #[must_use]
    pub fn is_calm(&self) -> bool {
        matches!(self.kind, WindKind::Calm)
    }

    /// The wind velocity at time `t` (s), world coordinates, m/s. Does not allocate.
    #[must_use]
    #[inline]
    pub fn velocity_world(&self, t: f64) -> Vector3<f64> {
        match &self.kind {
            WindKind::Calm => Vector3::zeros(),
            WindKind::Constant(v) => *v,
            WindKind::Gust {
                mean_world,
                amplitude_world,
                angular_frequency,
                phase,
            } => mean_world + amplitude_world * (angular_frequency * t + phase).sin(),
            WindKind::Turbulence(turbulence) => turbulence.velocity_world(t),
        }
    }
}

/// `Ok` when every component of `v` is finite.
fn check_finite_vector(name: &'static str, v: &Vector3<f64>) -> Result<(), PlantError> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(PlantError::NonFinite { name })
    }
}

#[cfg(test)]
mod tests;
