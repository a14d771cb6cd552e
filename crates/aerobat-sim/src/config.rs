//! Simulation settings: time grid, integrator, continuous or sampled-data feedback, measurement
//! noise, command delay, trace decimation and the settling threshold of the metrics — validated
//! once, when a [`Simulation`](crate::Simulation) is built. With the `serde` feature
//! [`SimConfig`], [`NoiseConfig`] and [`Integrator`] deserialize (unknown keys refused; the
//! integrator by name, `"rk4"` or `"euler"`), so a simulation can be configured from a file.

use crate::error::SimError;
use crate::integrator::Integrator;

/// Relative tolerance within which `control_period / dt` must be a whole number.
pub(crate) const PERIOD_TOLERANCE: f64 = 1e-9;

/// Largest number of integration steps one run may have.
const MAX_STEPS: f64 = 1e12;

/// The default integration step, s.
pub const DEFAULT_DT: f64 = 1e-3;

/// The longest command delay, in control periods.
pub const MAX_COMMAND_DELAY_PERIODS: usize = 1000;

/// Gaussian measurement noise added to the rigid-body state the controller sees (sampled-data
/// mode only): independent N(0, σ²) on every component, drawn from a Xoshiro256++ generator
/// seeded with `seed` (Box–Muller). The default is no noise; the file form has the four
/// standard deviations (each default 0) and no seed, which the owner of the noise sets (a
/// scenario's `simulation.seed`).
///
/// # Example
/// ```
/// let n = aerobat_sim::NoiseConfig { position_std: 0.01, ..Default::default() };
/// assert_eq!((n.velocity_std, n.seed), (0.0, 0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct NoiseConfig {
    /// σ of each position component, world coordinates, m.
    pub position_std: f64,
    /// σ of each velocity component, world coordinates, m/s.
    pub velocity_std: f64,
    /// σ of each component of the body rotation vector θ of the measured attitude
    /// R·exp(hat θ), rad.
    pub attitude_std: f64,
    /// σ of each component of the body angular velocity, rad/s.
    pub omega_std: f64,
    /// Seed of the noise generator.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub seed: u64,
}

impl NoiseConfig {
    /// Noise with the given standard deviations (m, m/s, rad, rad/s) and seed.
    ///
    /// # Example
    /// ```
    /// let n = aerobat_sim::NoiseConfig::new(0.01, 0.02, 1e-3, 1e-2, 7);
    /// assert_eq!(n.seed, 7);
    /// ```
    #[must_use]
    pub fn new(
        position_std: f64,
        velocity_std: f64,
        attitude_std: f64,
        omega_std: f64,
        seed: u64,
    ) -> Self {
        Self {
            position_std,
            velocity_std,
            attitude_std,
            omega_std,
            seed,
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        for (field, value) in [
            ("noise.position_std", self.position_std),
            ("noise.velocity_std", self.velocity_std),
            ("noise.attitude_std", self.attitude_std),
            ("noise.omega_std", self.omega_std),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SimError::InvalidConfig {
                    field,
                    value: Some(value),
                    reason: "must be finite and non-negative",
                });
            }
        }
        Ok(())
    }
}

/// How a simulation runs.
///
/// The time grid is `t_k = t0 + k·dt` up to `t0 + duration`; when `duration` is not a whole
/// multiple of `dt` the last step is shorter. Without `control_period` the feedback is
/// continuous-time (evaluated at every RK stage); with it the controller runs every
/// `control_period` (a whole multiple of `dt`) and its command is held in between. `noise` and
/// `command_delay_periods` need the sampled-data mode.
///
/// # Example
/// ```
/// use aerobat_sim::{Integrator, SimConfig};
/// let c = SimConfig::new(1e-3, 5.0).with_control_period(4e-3).with_integrator(Integrator::Rk4);
/// assert_eq!(c.control_period, Some(4e-3));
/// assert_eq!(c.decimation, 1);
/// ```
///
/// With the `serde` feature it reads a table of these fields, `duration` required and the others
/// defaulting as in [`SimConfig::new`] (`dt` to [`DEFAULT_DT`]); [`SimConfig::validate`] checks it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SimConfig {
    /// Initial time, s.
    #[cfg_attr(feature = "serde", serde(default))]
    pub t0: f64,
    /// Integration step, s (> 0).
    #[cfg_attr(feature = "serde", serde(default = "default_dt"))]
    pub dt: f64,
    /// Simulated duration, s (≥ 0).
    pub duration: f64,
    /// Integration method.
    #[cfg_attr(feature = "serde", serde(default))]
    pub integrator: Integrator,
    /// Sampled-data feedback with this period (s), or continuous-time feedback when `None`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub control_period: Option<f64>,
    /// Measurement noise (sampled-data mode only).
    #[cfg_attr(feature = "serde", serde(default))]
    pub noise: Option<NoiseConfig>,
    /// Transport delay between controller and plant, in whole control periods (sampled-data
    /// mode only; 0 = none).
    #[cfg_attr(feature = "serde", serde(default))]
    pub command_delay_periods: usize,
    /// Keep every `decimation`-th row of the trace (and always the last one); 1 = every row.
    /// Metrics always use every step.
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    pub decimation: usize,
    /// Position-error threshold of the settling time, m (> 0).
    #[cfg_attr(feature = "serde", serde(default = "default_settling_threshold"))]
    pub settling_threshold: f64,
}

/// The default settling threshold, 1 cm.
pub const DEFAULT_SETTLING_THRESHOLD: f64 = 1e-2;

#[cfg(feature = "serde")]
fn default_dt() -> f64 {
    DEFAULT_DT
}

#[cfg(feature = "serde")]
fn one() -> usize {
    1
}

#[cfg(feature = "serde")]
fn default_settling_threshold() -> f64 {
    DEFAULT_SETTLING_THRESHOLD
}

impl SimConfig {
    /// Continuous-time feedback, RK4, `t0 = 0`, no noise or delay, every row, 1 cm settling
    /// threshold.
    ///
    /// # Example
    /// ```
    /// let c = aerobat_sim::SimConfig::new(0.01, 2.0);
    /// assert_eq!(c.steps()?, 200);
    /// # Ok::<(), aerobat_sim::SimError>(())
    /// ```
    #[must_use]
    pub fn new(dt: f64, duration: f64) -> Self {
        Self {
            t0: 0.0,
            dt,
            duration,
            integrator: Integrator::Rk4,
            control_period: None,
            noise: None,
            command_delay_periods: 0,
            decimation: 1,
            settling_threshold: DEFAULT_SETTLING_THRESHOLD,
        }
    }

    /// Sets the initial time, s.
    #[must_use]
    pub fn with_t0(mut self, t0: f64) -> Self {
        self.t0 = t0;
        self
    }

    /// Sets the integrator.
    #[must_use]
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// Switches to sampled-data feedback with this period, s.
    #[must_use]
    pub fn with_control_period(mut self, control_period: f64) -> Self {
        self.control_period = Some(control_period);
        self
    }

    /// Adds measurement noise (needs a control period).
    #[must_use]
    pub fn with_noise(mut self, noise: NoiseConfig) -> Self {
        self.noise = Some(noise);
        self
    }

    /// Delays the command by whole control periods (needs a control period).
    #[must_use]
    pub fn with_command_delay(mut self, periods: usize) -> Self {
        self.command_delay_periods = periods;
        self
    }

    /// Keeps every `decimation`-th trace row (and the last one).
    #[must_use]
    pub fn with_decimation(mut self, decimation: usize) -> Self {
        self.decimation = decimation;
        self
    }

    /// Sets the settling threshold, m.
    #[must_use]
    pub fn with_settling_threshold(mut self, threshold: f64) -> Self {
        self.settling_threshold = threshold;
        self
    }

    /// The number of integration steps, after validating the time grid.
    pub fn steps(&self) -> Result<usize, SimError> {
        self.validate()?;
        Ok(self.step_count())
    }

    /// Integration steps per control period (1 in continuous mode), after validation.
    pub fn steps_per_control_period(&self) -> Result<usize, SimError> {
        self.validate()?;
        Ok(self.period_steps())
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |field, value, reason| {
            Err(SimError::InvalidConfig {
                field,
                value: Some(value),
                reason,
            })
        };
        if !self.t0.is_finite() {
            return bad("t0", self.t0, "must be finite");
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", self.dt, "must be positive");
        }
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return bad("duration", self.duration, "must be finite and non-negative");
        }
        if self.duration / self.dt > MAX_STEPS {
            return bad(
                "duration",
                self.duration,
                "needs more than 1e12 steps of dt",
            );
        }
        if !(self.settling_threshold.is_finite() && self.settling_threshold > 0.0) {
            return bad(
                "settling_threshold",
                self.settling_threshold,
                "must be positive",
            );
        }
        if self.decimation == 0 {
            return bad("decimation", 0.0, "must be at least 1");
        }
        match self.control_period {
            Some(period) => {
                if !(period.is_finite() && period > 0.0) {
                    return bad("control_period", period, "must be positive");
                }
                let ratio = period / self.dt;
                let whole = ratio.round();
                if whole < 1.0 || (ratio - whole).abs() > PERIOD_TOLERANCE * ratio {
                    return bad("control_period", period, "must be a whole multiple of dt");
                }
                if let Some(noise) = &self.noise {
                    noise.validate()?;
                }
                if self.command_delay_periods > MAX_COMMAND_DELAY_PERIODS {
                    return bad(
                        "command_delay_periods",
                        self.command_delay_periods as f64,
                        "must be at most 1000 control periods",
                    );
                }
            }
            None => {
                if self.noise.is_some() {
                    return Err(SimError::InvalidConfig {
                        field: "noise",
                        value: None,
                        reason: "needs a control period (noise is added to sampled measurements)",
                    });
                }
                if self.command_delay_periods > 0 {
                    return bad(
                        "command_delay_periods",
                        self.command_delay_periods as f64,
                        "needs a control period (a delay counts whole control periods)",
                    );
                }
            }
        }
        Ok(())
    }

    /// Steps of the validated grid.
    pub(crate) fn step_count(&self) -> usize {
        if self.duration == 0.0 {
            return 0;
        }
        // Ceil with a relative tolerance, so that 1.0 / 0.1 counts 10 steps, not 11.
        let ratio = self.duration / self.dt;
        let n = (ratio * (1.0 - 1e-12)).ceil();
        // Within MAX_STEPS after validation.
        (n as usize).max(1)
    }

    /// Steps per control period of the validated config.
    pub(crate) fn period_steps(&self) -> usize {
        self.control_period
            .map_or(1, |period| ((period / self.dt).round() as usize).max(1))
    }

    /// The time of grid point `k` of `n` steps.
    #[inline]
    pub(crate) fn time(&self, k: usize, n: usize) -> f64 {
        if k >= n {
            self.t0 + self.duration
        } else {
            self.t0 + k as f64 * self.dt
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_limits() {
        assert_eq!(
            NoiseConfig::default(),
            NoiseConfig::new(0.0, 0.0, 0.0, 0.0, 0)
        );
        let c = SimConfig::new(DEFAULT_DT, 1.0).with_control_period(1e-2);
        assert_eq!(c.validate(), Ok(()));
        let delayed = c.with_command_delay(MAX_COMMAND_DELAY_PERIODS + 1);
        assert!(matches!(
            delayed.validate(),
            Err(SimError::InvalidConfig {
                field: "command_delay_periods",
                reason: "must be at most 1000 control periods",
                ..
            })
        ));
        assert_eq!(
            c.with_command_delay(MAX_COMMAND_DELAY_PERIODS).validate(),
            Ok(())
        );
        let err = SimConfig::new(0.0, 1.0).validate().unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid simulation config: dt = 0 must be positive"
        );
    }

    #[cfg(feature = "serde")]
    #[test]
    fn file_form_reads_with_defaults() {
        let c: SimConfig = serde_json::from_str(
            r#"{"duration": 2, "control_period": 0.004, "integrator": "euler",
                "noise": {"position_std": 0.01}}"#,
        )
        .expect("reads");
        let expected = SimConfig::new(DEFAULT_DT, 2.0)
            .with_control_period(0.004)
            .with_integrator(Integrator::Euler)
            .with_noise(NoiseConfig {
                position_std: 0.01,
                ..NoiseConfig::default()
            });
        assert_eq!(c, expected);
        assert_eq!(c.validate(), Ok(()));
        for bad in [
            r#"{"dt": 0.01}"#,
            r#"{"duration": 1, "integrator": "rk45"}"#,
            r#"{"duration": 1, "noise": {"seed": 3}}"#,
            r#"{"duration": 1, "dtt": 0.01}"#,
        ] {
            assert!(serde_json::from_str::<SimConfig>(bad).is_err(), "{bad}");
        }
    }
}
