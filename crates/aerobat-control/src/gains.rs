//! Gain design from poles: a [`Pole`] (real, or a conjugate pair re ± i·im), the monic real
//! characteristic polynomial Π(s − pᵢ) of a list of them, the validated scalar gains of one
//! linear error dynamics y⁽ᴺ⁾ + c_{N−1} y⁽ᴺ⁻¹⁾ + … + c₀ y = 0 ([`ScalarGains`]), and the gain sets
//! of the two moving-frame feedbacks ([`DynamicGains`], [`QuasiStaticGains`]).
//!
//! The defaults put every pole at [`DEFAULT_POLE`] = −1.5 rad/s: slow, critically damped error
//! dynamics, matching the "slow error dynamics" of the paper's illustration (§5).

use crate::error::ControlDesignError;

/// The default pole of every subsystem, rad/s: all error dynamics default to (s + 1.5)ᴺ.
pub const DEFAULT_POLE: f64 = -1.5;

/// The slowest decay rate a pole may have, rad/s: a real part in (−10⁻⁶, 0) (a time constant
/// beyond 11 days, down to subnormal numbers such as −5e-324 whose gains underflow to zero) is
/// refused as [`ControlDesignError::NegligiblePole`] — the design would have no feedback.
pub const MIN_POLE_DECAY_RATE: f64 = 1e-6;

/// One pole of a linear error dynamics, rad/s.
///
/// # Example
/// ```
/// use aerobat_control::Pole;
/// assert_eq!(Pole::Real(-2.0).order(), 1);
/// assert_eq!(Pole::ConjugatePair { re: -1.0, im: 0.5 }.order(), 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pole {
    /// A real pole s = p.
    Real(f64),
    /// The conjugate pair s = re ± i·im (counts as two poles; `im = 0` is a double real pole).
    ConjugatePair {
        /// Real part, rad/s.
        re: f64,
        /// Imaginary part, rad/s (its sign does not matter).
        im: f64,
    },
}

impl Pole {
    /// How many poles this is: 1 for a real pole, 2 for a conjugate pair.
    #[must_use]
    pub const fn order(&self) -> usize {
        match self {
            Self::Real(_) => 1,
            Self::ConjugatePair { .. } => 2,
        }
    }

    /// The real part, rad/s.
    #[must_use]
    pub const fn real_part(&self) -> f64 {
        match *self {
            Self::Real(p) => p,
            Self::ConjugatePair { re, .. } => re,
        }
    }

    /// The imaginary part, rad/s (0 for a real pole).
    #[must_use]
    pub const fn imaginary_part(&self) -> f64 {
        match *self {
            Self::Real(_) => 0.0,
            Self::ConjugatePair { im, .. } => im,
        }
    }
}

/// The non-leading coefficients `[c₀, …, c_{N−1}]` of the monic polynomial
/// Π(s − pᵢ) = sᴺ + c_{N−1} sᴺ⁻¹ + … + c₀ of `poles` (a conjugate pair contributes
/// s² − 2·re·s + re² + im²).
///
/// Fails when the poles do not add up to N, when a pole is not finite or not in the open left
/// half plane, or when the coefficients overflow.
///
/// # Example
/// ```
/// use aerobat_control::{Pole, characteristic_polynomial};
/// use approx::assert_relative_eq;
/// // (s + 1)(s + 2) = s² + 3s + 2
/// let c: [f64; 2] = characteristic_polynomial(&[Pole::Real(-1.0), Pole::Real(-2.0)])?;
/// assert_relative_eq!(c[0], 2.0);
/// assert_relative_eq!(c[1], 3.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
pub fn characteristic_polynomial<const N: usize>(
    poles: &[Pole],
) -> Result<[f64; N], ControlDesignError> {
    polynomial_for("error dynamics", poles)
}

/// Every pole finite and decaying at least at [`MIN_POLE_DECAY_RATE`], the first offender
/// reported by index; the checks every gain design runs before it looks at the count's meaning.
pub(crate) fn check_poles(
    subsystem: &'static str,
    poles: &[Pole],
) -> Result<(), ControlDesignError> {
    for (index, pole) in poles.iter().enumerate() {
        let (re, im) = (pole.real_part(), pole.imaginary_part());
        if !(re.is_finite() && im.is_finite()) {
            return Err(ControlDesignError::NonFinitePole {
                subsystem,
                index,
                re,
                im,
            });
        }
        if re >= 0.0 {
            return Err(ControlDesignError::UnstablePole {
                subsystem,
                index,
                re,
            });
        }
        if re > -MIN_POLE_DECAY_RATE {
            return Err(ControlDesignError::NegligiblePole {
                subsystem,
                index,
                re,
            });
        }
    }
    Ok(())
}

fn polynomial_for<const N: usize>(
    subsystem: &'static str,
    poles: &[Pole],
) -> Result<[f64; N], ControlDesignError> {
    let got: usize = poles.iter().map(Pole::order).sum();
    if got != N {
        return Err(ControlDesignError::WrongPoleCount {
            subsystem,
            expected: N,
            got,
        });
    }
    check_poles(subsystem, poles)?;
    // c holds the non-leading coefficients of a monic polynomial of degree `deg`.
    let mut c = [0.0; N];
    let mut deg = 0usize;
    // Coefficient j of the current polynomial (1 at the implicit leading term).
    let coefficient = |c: &[f64; N], deg: usize, j: isize| -> f64 {
        match usize::try_from(j) {
            Ok(j) if j == deg => 1.0,
            Ok(j) if j < deg => c.get(j).copied().unwrap_or(0.0),
            _ => 0.0,
        }
    };
    for pole in poles {
        match *pole {
            Pole::Real(p) => {
                // (s − p)·c(s): new c_k = c_{k−1} − p·c_k, descending so old values are read.
                for k in (0..=deg).rev() {
                    let k_i = k as isize;
                    let value = coefficient(&c, deg, k_i - 1) - p * coefficient(&c, deg, k_i);
                    if let Some(slot) = c.get_mut(k) {
                        *slot = value;
                    }
                }
                deg += 1;
            }
            Pole::ConjugatePair { re, im } => {
                let beta = -2.0 * re;
                let gamma = re * re + im * im;
                for k in (0..=deg + 1).rev() {
                    let k_i = k as isize;
                    let value = coefficient(&c, deg, k_i - 2)
                        + beta * coefficient(&c, deg, k_i - 1)
                        + gamma * coefficient(&c, deg, k_i);
                    if let Some(slot) = c.get_mut(k) {
                        *slot = value;
                    }
                }
                deg += 2;
            }
        }
    }
    if let Some((index, &value)) = c.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ControlDesignError::NonFiniteGain {
            subsystem,
            index,
            value,
        });
    }
    Ok(c)
}

/// The validated gains of one scalar linear error dynamics of order N,
/// y⁽ᴺ⁾ + c_{N−1} y⁽ᴺ⁻¹⁾ + … + c₀ y = 0, designed from N poles in the open left half plane.
///
/// `coefficients()[i]` is the gain λᵢ of the paper (Λᵢ's diagonal entry in (19), λ_{z,i} in
/// (21a), λ_{δ,i} in (17)).
///
/// # Example
/// ```
/// use aerobat_control::{Pole, ScalarGains};
/// use approx::assert_relative_eq;
/// let g = ScalarGains::<2>::from_poles(&[Pole::ConjugatePair { re: -1.0, im: 2.0 }])?;
/// assert_relative_eq!(g.coefficients()[0], 5.0); // s² + 2s + 5
/// assert_relative_eq!(g.coefficients()[1], 2.0);
/// assert_relative_eq!(g.command(&[1.0, 0.0]), -5.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalarGains<const N: usize> {
    coefficients: [f64; N],
    poles: [Pole; N],
    pole_count: usize,
}

impl<const N: usize> ScalarGains<N> {
    /// Designs the gains from poles (real ones and conjugate pairs adding up to N).
    pub fn from_poles(poles: &[Pole]) -> Result<Self, ControlDesignError> {
        Self::design("error dynamics", poles)
    }

    /// All N poles at `pole` (rad/s): the critically damped (s − pole)ᴺ.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::ScalarGains;
    /// use approx::assert_relative_eq;
    /// let g = ScalarGains::<4>::repeated(-1.5)?; // (s + 1.5)⁴
    /// assert_relative_eq!(g.coefficients()[0], 5.0625);
    /// assert_relative_eq!(g.coefficients()[3], 6.0);
    /// # Ok::<(), aerobat_control::ControlDesignError>(())
    /// ```
    pub fn repeated(pole: f64) -> Result<Self, ControlDesignError> {
        Self::design("error dynamics", &[Pole::Real(pole); N])
    }

    /// Gains with these coefficients and no poles recorded (a part of a larger design, e.g. the
    /// proportional and derivative gains of a PID from 3 poles).
    pub(crate) fn from_coefficients_unchecked(coefficients: [f64; N]) -> Self {
        Self {
            coefficients,
            poles: [Pole::Real(0.0); N],
            pole_count: 0,
        }
    }

    pub(crate) fn design(
        subsystem: &'static str,
        poles: &[Pole],
    ) -> Result<Self, ControlDesignError> {
        let coefficients = polynomial_for::<N>(subsystem, poles)?;
        let mut stored = [Pole::Real(0.0); N];
        for (slot, pole) in stored.iter_mut().zip(poles) {
            *slot = *pole;
        }
        Ok(Self {
            coefficients,
            poles: stored,
            pole_count: poles.len(),
        })
    }

    /// The gains `[λ₀, …, λ_{N−1}]`: the non-leading coefficients of the characteristic
    /// polynomial.
    #[must_use]
    #[inline]
    pub fn coefficients(&self) -> &[f64; N] {
        &self.coefficients
    }

    /// The poles the gains were designed from, as given.
    #[must_use]
    pub fn poles(&self) -> &[Pole] {
        self.poles.get(..self.pole_count).unwrap_or(&self.poles)
    }

    /// The commanded highest derivative y⁽ᴺ⁾ = −Σ λᵢ y⁽ⁱ⁾ for `derivatives` = `[y, ẏ, …, y⁽ᴺ⁻¹⁾]`.
    #[must_use]
    #[inline]
    pub fn command(&self, derivatives: &[f64; N]) -> f64 {
        -self
            .coefficients
            .iter()
            .zip(derivatives)
            .map(|(c, y)| c * y)
            .sum::<f64>()
    }
}

impl<const N: usize> Default for ScalarGains<N> {
    /// All poles at [`DEFAULT_POLE`] = −1.5 rad/s.
    fn default() -> Self {
        Self::repeated(DEFAULT_POLE).expect("-1.5 rad/s is a finite stable pole of any order")
    }
}

/// Gains of the dynamic feedback (§4.1): the diagonal Λ₀…Λ₃ of the world-coordinate position
/// error dynamics (19), one 4th-order [`ScalarGains`] per world axis, and λ_{δ,0}, λ_{δ,1} of
/// the torsion feedback (17).
///
/// The default is every pole at −1.5 rad/s: (s + 1.5)⁴ on each axis (Λ₀ = 5.0625, Λ₁ = 13.5,
/// Λ₂ = 13.5, Λ₃ = 6 times I) and (s + 1.5)² for δ (λ_{δ,0} = 2.25, λ_{δ,1} = 3).
///
/// # Example
/// ```
/// use aerobat_control::{DynamicGains, Pole};
/// use approx::assert_relative_eq;
/// let g = DynamicGains::from_poles(&[Pole::Real(-2.0); 4], &[Pole::ConjugatePair { re: -3.0, im: 1.0 }])?;
/// assert_relative_eq!(g.position()[2].coefficients()[0], 16.0);
/// assert_relative_eq!(g.twist().coefficients()[0], 10.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DynamicGains {
    position: [ScalarGains<4>; 3],
    twist: ScalarGains<2>,
}

impl DynamicGains {
    /// Gains from already designed parts (x, y, z world axes, and δ).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{DynamicGains, ScalarGains};
    /// let axis = ScalarGains::<4>::repeated(-2.0)?;
    /// let g = DynamicGains::new([axis, axis, ScalarGains::default()], ScalarGains::repeated(-3.0)?);
    /// assert_eq!(g.twist().coefficients(), &[9.0, 6.0]);
    /// # Ok::<(), aerobat_control::ControlDesignError>(())
    /// ```
    #[must_use]
    pub fn new(position: [ScalarGains<4>; 3], twist: ScalarGains<2>) -> Self {
        Self { position, twist }
    }

    /// The same 4 position poles on every world axis and 2 poles for δ.
    pub fn from_poles(position: &[Pole], twist: &[Pole]) -> Result<Self, ControlDesignError> {
        Self::from_axis_poles([position, position, position], twist)
    }

    /// 4 position poles per world axis (x, y, z) and 2 poles for δ.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{DynamicGains, Pole};
    /// let slow = [Pole::Real(-1.0); 4];
    /// let fast = [Pole::Real(-3.0); 4];
    /// let g = DynamicGains::from_axis_poles([&slow, &slow, &fast], &[Pole::Real(-2.0); 2])?;
    /// assert_eq!(g.position()[2].coefficients()[3], 12.0);
    /// # Ok::<(), aerobat_control::ControlDesignError>(())
    /// ```
    pub fn from_axis_poles(
        position: [&[Pole]; 3],
        twist: &[Pole],
    ) -> Result<Self, ControlDesignError> {
        Ok(Self {
            position: [
                ScalarGains::design("position x", position[0])?,
                ScalarGains::design("position y", position[1])?,
                ScalarGains::design("position z", position[2])?,
            ],
            twist: ScalarGains::design("twist", twist)?,
        })
    }

    /// The position error gains of the world x, y and z axes (19).
    #[must_use]
    pub fn position(&self) -> &[ScalarGains<4>; 3] {
        &self.position
    }

    /// The torsion gains λ_{δ,0}, λ_{δ,1} (17).
    #[must_use]
    pub fn twist(&self) -> &ScalarGains<2> {
        &self.twist
    }
}

/// Gains of the quasi-static feedback (§4.2): λ_{z,0}, λ_{z,1} of the 2nd-order error dynamics
/// (21a) along the reference thrust axis ē_z, the diagonal Λ̄_{o,0}…Λ̄_{o,3} of the 4th-order
/// dynamics (21b) along ē_x and ē_y (one [`ScalarGains`] per reference axis), and the torsion
/// gains (17).
///
/// The default is every pole at −1.5 rad/s: (s + 1.5)² along ē_z, (s + 1.5)⁴ laterally and
/// (s + 1.5)² for δ.
///
/// # Example
/// ```
/// use aerobat_control::{Pole, QuasiStaticGains};
/// use approx::assert_relative_eq;
/// let g = QuasiStaticGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::Real(-1.0); 4], &[Pole::Real(-1.5); 2])?;
/// assert_relative_eq!(g.along().coefficients()[0], 4.0);
/// assert_relative_eq!(g.lateral()[1].coefficients()[3], 4.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct QuasiStaticGains {
    along: ScalarGains<2>,
    lateral: [ScalarGains<4>; 2],
    twist: ScalarGains<2>,
}

impl QuasiStaticGains {
    /// Gains from already designed parts (along ē_z, lateral ē_x and ē_y, and δ).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{QuasiStaticGains, ScalarGains};
    /// let lateral = ScalarGains::<4>::repeated(-1.0)?;
    /// let g = QuasiStaticGains::new(ScalarGains::repeated(-2.0)?, [lateral, lateral], ScalarGains::default());
    /// assert_eq!(g.along().coefficients(), &[4.0, 4.0]);
    /// # Ok::<(), aerobat_control::ControlDesignError>(())
    /// ```
    #[must_use]
    pub fn new(along: ScalarGains<2>, lateral: [ScalarGains<4>; 2], twist: ScalarGains<2>) -> Self {
        Self {
            along,
            lateral,
            twist,
        }
    }

    /// 2 poles along ē_z, the same 4 poles along ē_x and ē_y, and 2 poles for δ.
    pub fn from_poles(
        along: &[Pole],
        lateral: &[Pole],
        twist: &[Pole],
    ) -> Result<Self, ControlDesignError> {
        Self::from_axis_poles(along, [lateral, lateral], twist)
    }

    /// 2 poles along ē_z, 4 poles each along ē_x and ē_y, and 2 poles for δ.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{Pole, QuasiStaticGains};
    /// let pair = Pole::ConjugatePair { re: -1.0, im: 1.0 };
    /// let g = QuasiStaticGains::from_axis_poles(
    ///     &[Pole::Real(-2.0); 2],
    ///     [&[Pole::Real(-1.0); 4], &[pair, pair]],
    ///     &[Pole::Real(-1.5); 2],
    /// )?;
    /// assert_eq!(g.lateral()[1].coefficients(), &[4.0, 8.0, 8.0, 4.0]); // (s² + 2s + 2)²
    /// # Ok::<(), aerobat_control::ControlDesignError>(())
    /// ```
    pub fn from_axis_poles(
        along: &[Pole],
        lateral: [&[Pole]; 2],
        twist: &[Pole],
    ) -> Result<Self, ControlDesignError> {
        Ok(Self {
            along: ScalarGains::design("along-axis error", along)?,
            lateral: [
                ScalarGains::design("lateral x error", lateral[0])?,
                ScalarGains::design("lateral y error", lateral[1])?,
            ],
            twist: ScalarGains::design("twist", twist)?,
        })
    }

    /// λ_{z,0}, λ_{z,1} of (21a).
    #[must_use]
    pub fn along(&self) -> &ScalarGains<2> {
        &self.along
    }

    /// The lateral gains along ē_x and ē_y (21b).
    #[must_use]
    pub fn lateral(&self) -> &[ScalarGains<4>; 2] {
        &self.lateral
    }

    /// The torsion gains λ_{δ,0}, λ_{δ,1} (17).
    #[must_use]
    pub fn twist(&self) -> &ScalarGains<2> {
        &self.twist
    }
}

#[cfg(test)]
mod tests;
