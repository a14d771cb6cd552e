//! Gains with integral action chosen by pole count: one error dynamics of order N is plain
//! (N poles) or carries the integral of the error as an extra state (N + 1 poles), and the gain
//! sets of the integral variants of both moving-frame feedbacks.

use crate::error::ControlDesignError;
use crate::gains::{Pole, ScalarGains};

/// The gains of one error dynamics of plain order N, with or without the integral of the error:
/// N poles design y⁽ᴺ⁾ + c_{N−1}y⁽ᴺ⁻¹⁾ + … + c₀y = 0 (plain), M = N + 1 poles design
/// y⁽ᴺ⁾ + c_N y⁽ᴺ⁻¹⁾ + … + c₁y + c₀∫y = 0 (the characteristic polynomial of order M with the
/// integral q = ∫y as its lowest state).
///
/// # Example
/// ```
/// use aerobat_control::{IntegralGains, Pole};
/// use approx::assert_relative_eq;
/// // (s + 1)³ = s³ + 3s² + 3s + 1: ÿ + 3ẏ + 3y + 1·∫y = 0.
/// let g = IntegralGains::<2, 3>::from_poles(&[Pole::Real(-1.0); 3])?;
/// assert!(g.has_integral());
/// assert_eq!(g.feedback(), [3.0, 3.0]);
/// assert_relative_eq!(g.integral(), 1.0);
/// let plain = IntegralGains::<2, 3>::from_poles(&[Pole::Real(-1.0); 2])?;
/// assert_eq!((plain.feedback(), plain.integral()), ([1.0, 2.0], 0.0));
/// assert!(IntegralGains::<2, 3>::from_poles(&[Pole::Real(-1.0); 5]).is_err());
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegralGains<const N: usize, const M: usize> {
    /// N poles: no integral.
    Plain(ScalarGains<N>),
    /// M = N + 1 poles: the integral of the error is the lowest state.
    Integral(ScalarGains<M>),
}

impl<const N: usize, const M: usize> IntegralGains<N, M> {
    /// Designs from N poles (plain) or N + 1 poles (with the integral).
    pub fn from_poles(poles: &[Pole]) -> Result<Self, ControlDesignError> {
        Self::design("error dynamics", poles)
    }

    pub(crate) fn design(
        subsystem: &'static str,
        poles: &[Pole],
    ) -> Result<Self, ControlDesignError> {
        debug_assert_eq!(M, N + 1, "the integral adds one state");
        let got: usize = poles.iter().map(Pole::order).sum();
        if got == N {
            ScalarGains::design(subsystem, poles).map(Self::Plain)
        } else if got == M {
            ScalarGains::design(subsystem, poles).map(Self::Integral)
        } else {
            // Reject a bad pole first (the more useful message), then the count.
            crate::gains::check_poles(subsystem, poles)?;
            Err(ControlDesignError::WrongPoleCountOrIntegral {
                subsystem,
                plain: N,
                integral: M,
                got,
            })
        }
    }

    /// `true` for N + 1 poles.
    #[must_use]
    pub fn has_integral(&self) -> bool {
        matches!(self, Self::Integral(_))
    }

    /// The gains on (y, ẏ, …, y⁽ᴺ⁻¹⁾): the plain coefficients, or c₁ … c_N with the integral.
    #[must_use]
    pub fn feedback(&self) -> [f64; N] {
        match self {
            Self::Plain(g) => *g.coefficients(),
            Self::Integral(g) => core::array::from_fn(|i| g.coefficients()[i + 1]),
        }
    }

    /// The gain c₀ on ∫y (0 when plain).
    #[must_use]
    pub fn integral(&self) -> f64 {
        match self {
            Self::Plain(_) => 0.0,
            Self::Integral(g) => g.coefficients()[0],
        }
    }

    /// The coefficients of the designed ODE, lowest first: `[c₀ … c_{N−1}]` plain, or
    /// `[c₀ … c_N]` with the integral (c₀ on ∫y).
    #[must_use]
    pub fn coefficients(&self) -> &[f64] {
        match self {
            Self::Plain(g) => g.coefficients(),
            Self::Integral(g) => g.coefficients(),
        }
    }

    /// The poles as given.
    #[must_use]
    pub fn poles(&self) -> &[Pole] {
        match self {
            Self::Plain(g) => g.poles(),
            Self::Integral(g) => g.poles(),
        }
    }

    /// The bound of the integral (units of y·s) under which the integral term cancels at most an
    /// acceleration-level bias `limit` (units of ÿ): a constant bias b added to ÿ is cancelled at
    /// steady state by ∫y = c_ÿ·b/c₀, with c_ÿ the coefficient of ÿ in the designed ODE (1 when
    /// ÿ is the highest derivative). ∞ when plain.
    #[must_use]
    pub fn integral_bound(&self, limit: f64) -> f64 {
        match self {
            Self::Plain(_) => f64::INFINITY,
            Self::Integral(g) => {
                let c = g.coefficients();
                let c_second = c.get(3).copied().unwrap_or(1.0);
                limit * c_second / c[0]
            }
        }
    }
}

impl<const N: usize, const M: usize> Default for IntegralGains<N, M> {
    /// Plain, every pole at [`crate::DEFAULT_POLE`].
    fn default() -> Self {
        Self::Plain(ScalarGains::default())
    }
}

/// Gains of [`crate::IntegralDynamicFeedback`]: per world axis 4 position poles (plain (19)) or
/// 5 (with Λ₋₁∫d), and 2 or 3 poles for δ (17, with λ₋₁∫δ).
///
/// # Example
/// ```
/// use aerobat_control::{IntegralDynamicGains, Pole};
/// let g = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 3])?;
/// assert!(g.position()[0].has_integral() && g.twist().has_integral());
/// let e = IntegralDynamicGains::from_poles(&[Pole::Real(-1.5); 6], &[Pole::Real(-1.5); 2]);
/// assert!(e.unwrap_err().to_string().contains("takes 4 poles, or 5"));
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntegralDynamicGains {
    position: [IntegralGains<4, 5>; 3],
    twist: IntegralGains<2, 3>,
}

impl IntegralDynamicGains {
    /// Gains from already designed parts (x, y, z world axes, and δ).
    #[must_use]
    pub fn new(position: [IntegralGains<4, 5>; 3], twist: IntegralGains<2, 3>) -> Self {
        Self { position, twist }
    }

    /// The same 4 or 5 position poles on every world axis and 2 or 3 poles for δ.
    pub fn from_poles(position: &[Pole], twist: &[Pole]) -> Result<Self, ControlDesignError> {
        Ok(Self {
            position: [
                IntegralGains::design("position x", position)?,
                IntegralGains::design("position y", position)?,
                IntegralGains::design("position z", position)?,
            ],
            twist: IntegralGains::design("twist", twist)?,
        })
    }

    /// The position error gains of the world x, y and z axes.
    #[must_use]
    pub fn position(&self) -> &[IntegralGains<4, 5>; 3] {
        &self.position
    }

    /// The torsion gains.
    #[must_use]
    pub fn twist(&self) -> &IntegralGains<2, 3> {
        &self.twist
    }
}

/// Gains of [`crate::IntegralQuasiStaticFeedback`]: 2 or 3 poles along ē_z (21a, with
/// λ₋₁∫d̄ᶻ), 4 or 5 along ē_x and ē_y (21b, with Λ̄₋₁∫d̄ˣʸ), and 2 or 3 for δ.
///
/// # Example
/// ```
/// use aerobat_control::{IntegralQuasiStaticGains, Pole};
/// let g = IntegralQuasiStaticGains::from_poles(&[Pole::Real(-1.5); 3], &[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 2])?;
/// assert!(g.along().has_integral() && !g.twist().has_integral());
/// let e = IntegralQuasiStaticGains::from_poles(&[Pole::Real(-1.5); 5], &[Pole::Real(-1.5); 4], &[Pole::Real(-1.5); 2]);
/// assert!(e.unwrap_err().to_string().contains("along-axis error takes 2 poles, or 3"));
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntegralQuasiStaticGains {
    along: IntegralGains<2, 3>,
    lateral: [IntegralGains<4, 5>; 2],
    twist: IntegralGains<2, 3>,
}

impl IntegralQuasiStaticGains {
    /// Gains from already designed parts.
    #[must_use]
    pub fn new(
        along: IntegralGains<2, 3>,
        lateral: [IntegralGains<4, 5>; 2],
        twist: IntegralGains<2, 3>,
    ) -> Self {
        Self {
            along,
            lateral,
            twist,
        }
    }

    /// 2 or 3 poles along ē_z, the same 4 or 5 along ē_x and ē_y, 2 or 3 for δ.
    pub fn from_poles(
        along: &[Pole],
        lateral: &[Pole],
        twist: &[Pole],
    ) -> Result<Self, ControlDesignError> {
        Ok(Self {
            along: IntegralGains::design("along-axis error", along)?,
            lateral: [
                IntegralGains::design("lateral x error", lateral)?,
                IntegralGains::design("lateral y error", lateral)?,
            ],
            twist: IntegralGains::design("twist", twist)?,
        })
    }

    /// Along ē_z (21a).
    #[must_use]
    pub fn along(&self) -> &IntegralGains<2, 3> {
        &self.along
    }

    /// Along ē_x and ē_y (21b).
    #[must_use]
    pub fn lateral(&self) -> &[IntegralGains<4, 5>; 2] {
        &self.lateral
    }

    /// The torsion gains.
    #[must_use]
    pub fn twist(&self) -> &IntegralGains<2, 3> {
        &self.twist
    }
}
