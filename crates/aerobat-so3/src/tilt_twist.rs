//! The tilt–twist decomposition of an attitude error D = P·Δ (Konz & Rudolph §3.1): P is the
//! minimal-angle rotation that carries ē_z onto D_z (eq. (8), a function of D_z alone) and
//! Δ = Rz(δ) a rotation about the body z axis. Also the angular-velocity relations (10)–(12):
//! ω_D = W(D_z, δ)·ϖ with ϖ = (ω_Pˣ, ω_Pʸ, δ̇) and the constraint (11) on ω_Pᶻ.
//!
//! Errata (docs/derivation.md, item 3): the printed Δ matrix and eq. (9) have garbled indices; the
//! twist is δ = atan2(D₁₀ − D₀₁, D₀₀ + D₁₁) (0-based row, column), because the upper-left 2×2
//! block of D is the symmetric block S of P times Rz₂(δ) and tr S = 1 + D_zᶻ > 0. That form loses
//! ε/(1 + D_zᶻ) near the singular set, so δ is computed as atan2(Δ₁₀, Δ₀₀) with Δ = PᵀD (by its
//! half-angle form, [`TwistComponents::angle`]), which is accurate to rounding at every margin
//! (the tests check both forms against each other).
//! The factor 1/(1 + D_zᶻ) is evaluated as (1 − D_zᶻ)/((D_zˣ)² + (D_zʸ)²) when D_zᶻ < 0,
//! which has no cancellation near the singular set D_zᶻ = −1.

use core::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::{Real, So3Error, hat};

/// Smallest margin 1 + D_zᶻ accepted by [`TiltTwist::from_rotation`] and
/// [`TiltTwist::from_parts`]: the tilt angle is then within ≈ 1.4e-15 rad of π, P and δ are still
/// accurate to rounding, and the entries of W (≈ 1/√margin) stay far from overflow. Control laws
/// that need a safety distance use [`TiltTwist::from_rotation_with_margin`] with their own threshold.
pub const MIN_MARGIN: f64 = 1e-30;

/// The rotation `Rz(angle)` about the z axis.
///
/// # Example
/// ```
/// use aerobat_so3::rot_z;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// assert_relative_eq!(rot_z(std::f64::consts::FRAC_PI_2) * Vector3::x(), Vector3::y(), epsilon = 1e-15);
/// ```
#[must_use]
#[inline]
pub fn rot_z<T: Real>(angle: T) -> Rotation3<T> {
    let (s, c) = angle.sin_cos();
    let (zero, one) = (T::zero(), T::one());
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, zero, s, c, zero, zero, zero, one))
}

/// The tilt angle α = ∠(ē_z, e_z) ∈ [0, π] of an attitude error D = R_Rᵀ R: the angle between
/// the reference thrust axis and the body thrust axis D_z = D·e_z (the last column of D), as
/// atan2(√((D_zˣ)² + (D_zʸ)²), D_zᶻ). This is the one definition every law's diagnostics, the
/// simulator's trace and [`TiltTwist::tilt_angle`] use. It is defined everywhere (α = π
/// included), accurate near 0 and π where arccos D_zᶻ is not, and it is the angle of the stored
/// column even where D is orthogonal only to rounding (D_z a unit vector, so the sum of squares
/// cannot overflow and `hypot` is not needed).
///
/// # Example
/// ```
/// use aerobat_so3::{exp, tilt_angle};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let d = exp(&Vector3::new(1e-9, 0.0, 0.0));
/// assert_relative_eq!(tilt_angle(&d), 1e-9, max_relative = 1e-12);
/// let upside_down = exp(&Vector3::new(std::f64::consts::PI, 0.0, 0.0));
/// assert_relative_eq!(tilt_angle(&upside_down), std::f64::consts::PI, epsilon = 1e-15);
/// ```
#[must_use]
#[inline]
pub fn tilt_angle<T: Real>(reference_from_body: &Rotation3<T>) -> T {
    let m = reference_from_body.matrix();
    tilt_angle_of_axis(m[(0, 2)], m[(1, 2)], m[(2, 2)])
}

/// α = atan2(√(x² + y²), z) of [`tilt_angle`] for the thrust axis D_z = (x, y, z).
#[inline]
fn tilt_angle_of_axis<T: Real>(x: T, y: T, z: T) -> T {
    (x * x + y * y).sqrt().atan2(z)
}

/// `1 + z` for the z component of a unit vector (x, y, z), without cancellation when z < 0.
#[inline]
fn one_plus_z<T: Real>(x: T, y: T, z: T) -> T {
    if z >= T::zero() {
        T::one() + z
    } else {
        (x * x + y * y) / (T::one() - z)
    }
}

/// `true` when every entry of `m` is finite, branch-free: v·0 is ±0 for finite v and NaN
/// otherwise, so the OR of the products' bits has exponent bits exactly when an entry is not
/// finite ([`Real::non_finite_bits`]; the test of `aerobat_core::FiniteCheck`, which sits above
/// this crate).
#[inline]
fn all_finite<T: Real>(m: &Matrix3<T>) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    m.iter().fold(0, |bits, v| bits | v.non_finite_bits()) & EXPONENT == 0
}

/// Wraps an angle in [−π, π] into (−π, π].
#[inline]
fn wrap_half_open<T: Real>(angle: T) -> T {
    let pi = T::from_f64(PI);
    if angle <= -pi {
        angle + T::from_f64(2.0) * pi
    } else {
        angle
    }
}

/// The twist of a decomposition as (sin δ, cos δ) = (Δ₁₀, Δ₀₀), unit to rounding
/// ([`TiltTwistOf::twist_components`]), in the scalar `T`; [`TwistComponents`] is the `f64` one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistComponentsOf<T: Real> {
    /// Δ₁₀ = sin δ.
    pub sin: T,
    /// Δ₀₀ = cos δ.
    pub cos: T,
}

/// The twist components in `f64`.
pub type TwistComponents = TwistComponentsOf<f64>;

impl<T: Real> TwistComponentsOf<T> {
    /// δ = atan2(sin, cos) ∈ (−π, π], by the half-angle identity tan(δ/2) = sin/(1 + cos) =
    /// (1 − cos)/sin for a pair on the unit circle (to rounding): 2·atan(sin/(1 + cos)) when
    /// cos ≥ 0, ±π − 2·atan(sin/(1 − cos)) when cos < 0. Each ratio lies in [−1, 1] and its
    /// denominator in [1, 2], so there is no cancellation, and one `atan` costs half an `atan2`
    /// (the laws take δ at every evaluation). Within a few ulp of `atan2(sin, cos)` (tested).
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::TwistComponents;
    /// use approx::assert_relative_eq;
    /// let d = 2.5_f64;
    /// let c = TwistComponents { sin: d.sin(), cos: d.cos() };
    /// assert_relative_eq!(c.angle(), 2.5, epsilon = 1e-15);
    /// assert_eq!(TwistComponents { sin: -0.0, cos: -1.0 }.angle(), std::f64::consts::PI);
    /// ```
    #[must_use]
    #[inline]
    pub fn angle(&self) -> T {
        let (sin, cos) = (self.sin, self.cos);
        let (zero, one, two) = (T::zero(), T::one(), T::from_f64(2.0));
        if cos >= zero {
            two * (sin / (one + cos)).atan()
        } else {
            // −0 ≥ 0: δ = π, not −π, at (−0, −1); a tiny negative sin rounds to −π, wrapped too.
            let pi = T::from_f64(PI);
            let half_turn = if sin >= zero { pi } else { -pi };
            wrap_half_open(half_turn - two * (sin / (one - cos)).atan())
        }
    }
}

/// The decomposition D = P·Δ of an attitude error into a tilt P (eq. (8)) and a twist
/// Δ = Rz(δ) about the body thrust axis.
///
/// It is parameterized by D_z (the body thrust axis in reference coordinates, the last column
/// of D and of P) and δ ∈ (−π, π]. It is defined everywhere except D_z = −e_z. Generic over the
/// scalar `T` ([`Real`]); [`TiltTwist`] is the `f64` one.
///
/// # Example
/// ```
/// use aerobat_so3::{TiltTwist, exp};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let d = exp(&Vector3::new(0.3, -0.2, 1.0));
/// let tt = TiltTwist::from_rotation(&d)?;
/// assert_relative_eq!(tt.to_rotation(), d, epsilon = 1e-14);
/// assert_relative_eq!(tt.tilt() * Vector3::z(), d * Vector3::z(), epsilon = 1e-14);
/// # Ok::<(), aerobat_so3::So3Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltTwistOf<T: Real> {
    d_z: Vector3<T>,
    delta: T,
    margin: T,
    inv_margin: T,
}

/// The tilt–twist decomposition in `f64`.
pub type TiltTwist = TiltTwistOf<f64>;

impl<T: Real> TiltTwistOf<T> {
    /// Decomposes the attitude error `d = R_Rᵀ R`.
    ///
    /// Fails with [`So3Error::Singular`] when 1 + D_zᶻ ≤ [`MIN_MARGIN`] and with
    /// [`So3Error::NonFinite`] on NaN or infinite entries.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{So3Error, TiltTwist, exp};
    /// use nalgebra::Vector3;
    /// let upside_down = exp(&Vector3::new(std::f64::consts::PI, 0.0, 0.0));
    /// assert!(matches!(TiltTwist::from_rotation(&upside_down), Err(So3Error::Singular { .. })));
    /// ```
    #[inline]
    pub fn from_rotation(d: &Rotation3<T>) -> Result<Self, So3Error> {
        Self::from_rotation_with_margin(d, T::from_f64(MIN_MARGIN))
    }

    /// Like [`TiltTwist::from_rotation`], but fails when 1 + D_zᶻ ≤ `min_margin`.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use nalgebra::Vector3;
    /// let tilted = exp(&Vector3::new(3.0, 0.0, 0.0)); // 172° tilt, 1 + D_zz ≈ 0.01
    /// assert!(TiltTwist::from_rotation_with_margin(&tilted, 0.1).is_err());
    /// assert!(TiltTwist::from_rotation_with_margin(&tilted, 1e-3).is_ok());
    /// ```
    #[inline]
    pub fn from_rotation_with_margin(d: &Rotation3<T>, min_margin: T) -> Result<Self, So3Error> {
        let m = d.matrix();
        if !all_finite(m) {
            return Err(So3Error::NonFinite {
                what: "TiltTwist::from_rotation",
            });
        }
        let d_z = Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]);
        let margin = one_plus_z(d_z.x, d_z.y, d_z.z);
        if !(margin > min_margin) {
            return Err(So3Error::Singular {
                margin: margin.to_f64(),
            });
        }
        let mut tt = Self {
            d_z,
            delta: T::zero(),
            margin,
            inv_margin: T::one() / margin,
        };
        tt.delta = tt.twist_components_of(d).angle();
        Ok(tt)
    }

    /// The twist of `d` as its (sin δ, cos δ) pair, without the `atan2`: what
    /// [`TiltTwist::from_rotation`] computes δ from (so `angle()` of the result is bit for bit
    /// its `twist()`). For callers that only compare or accumulate twists, e.g. run metrics.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let d = exp(&Vector3::new(0.3, -0.2, 1.0));
    /// let c = TiltTwist::twist_components(&d)?;
    /// assert_eq!(c.angle(), TiltTwist::from_rotation(&d)?.twist());
    /// assert_relative_eq!(c.sin.hypot(c.cos), 1.0, epsilon = 1e-15);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[inline]
    pub fn twist_components(d: &Rotation3<T>) -> Result<TwistComponentsOf<T>, So3Error> {
        let m = d.matrix();
        let margin = one_plus_z(m[(0, 2)], m[(1, 2)], m[(2, 2)]);
        if !(margin > T::from_f64(MIN_MARGIN)) {
            return Err(So3Error::Singular {
                margin: margin.to_f64(),
            });
        }
        let tt = Self {
            d_z: Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
            delta: T::zero(),
            margin,
            inv_margin: T::one() / margin,
        };
        Ok(tt.twist_components_of(d))
    }

    /// (Δ₁₀, Δ₀₀) of Δ = PᵀD: columns 0 and 1 of P against column 0 of D.
    #[inline]
    fn twist_components_of(&self, d: &Rotation3<T>) -> TwistComponentsOf<T> {
        let p = self.tilt();
        let p = p.matrix();
        let d_x = d.matrix().column(0);
        TwistComponentsOf {
            sin: p.column(1).dot(&d_x),
            cos: p.column(0).dot(&d_x),
        }
    }

    /// Builds the decomposition from the body thrust axis `d_z` (reference coordinates) and the
    /// twist `delta` (any real; stored wrapped into (−π, π]).
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::TiltTwist;
    /// use approx::assert_relative_eq;
    /// use nalgebra::{Unit, Vector3};
    /// let tt = TiltTwist::from_parts(&Unit::new_normalize(Vector3::new(0.2, 0.1, 1.0)), 0.5)?;
    /// assert_relative_eq!(tt.twist(), 0.5);
    /// assert_relative_eq!(TiltTwist::from_rotation(&tt.to_rotation())?.twist(), 0.5, epsilon = 1e-14);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    pub fn from_parts(d_z: &Unit<Vector3<T>>, delta: T) -> Result<Self, So3Error> {
        if !(d_z.iter().all(|v| v.is_finite()) && delta.is_finite()) {
            return Err(So3Error::NonFinite {
                what: "TiltTwist::from_parts",
            });
        }
        let margin = one_plus_z(d_z.x, d_z.y, d_z.z);
        if !(margin > T::from_f64(MIN_MARGIN)) {
            return Err(So3Error::Singular {
                margin: margin.to_f64(),
            });
        }
        let (sin, cos) = delta.sin_cos();
        let wrapped = wrap_half_open(sin.atan2_libm(cos));
        Ok(Self {
            d_z: d_z.into_inner(),
            delta: wrapped,
            margin,
            inv_margin: T::one() / margin,
        })
    }

    /// The body thrust axis in reference coordinates, D_z = P_z (the last column of D).
    #[must_use]
    #[inline]
    pub fn thrust_axis(&self) -> Vector3<T> {
        self.d_z
    }

    /// The twist angle δ ∈ (−π, π] about the body thrust axis.
    #[must_use]
    #[inline]
    pub fn twist(&self) -> T {
        self.delta
    }

    /// The margin 1 + D_zᶻ ∈ (0, 2] to the singular set (computed without cancellation).
    #[must_use]
    #[inline]
    pub fn margin(&self) -> T {
        self.margin
    }

    /// 1/(1 + D_zᶻ), the factor that appears in P, W and (11).
    #[must_use]
    #[inline]
    pub fn inv_margin(&self) -> T {
        self.inv_margin
    }

    /// The tilt angle α = ∠(ē_z, e_z) ∈ [0, π) of D, as [`tilt_angle`] computes it.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(1e-9, 0.0, 0.0)))?;
    /// assert_relative_eq!(tt.tilt_angle(), 1e-9, max_relative = 1e-12);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    #[inline]
    pub fn tilt_angle(&self) -> T {
        tilt_angle_of_axis(self.d_z.x, self.d_z.y, self.d_z.z)
    }

    /// The tilt axis ā_P = (−D_zʸ, D_zˣ, 0)/‖·‖ in reference coordinates, or `None` when there
    /// is no tilt (α = 0, any axis works and P = I).
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(0.3, 0.0, 0.0)))?;
    /// assert_relative_eq!(tt.tilt_axis().unwrap().into_inner(), Vector3::x(), epsilon = 1e-15);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    pub fn tilt_axis(&self) -> Option<Unit<Vector3<T>>> {
        let axis = Vector3::new(-self.d_z.y, self.d_z.x, T::zero());
        let n = (axis.x * axis.x + axis.y * axis.y).sqrt();
        (n > T::zero()).then(|| Unit::new_unchecked(axis / n))
    }

    /// The tilt P of eq. (8), built from D_z alone: the minimal-angle rotation with P·e_z = D_z.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(0.5, 0.4, -2.0)))?;
    /// let p = tt.tilt();
    /// assert_relative_eq!(p.matrix()[(0, 1)], p.matrix()[(1, 0)]); // the 2x2 block is symmetric
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    pub fn tilt(&self) -> Rotation3<T> {
        let (x, y, z) = (self.d_z.x, self.d_z.y, self.d_z.z);
        let k = self.inv_margin;
        let one = T::one();
        Rotation3::from_matrix_unchecked(Matrix3::new(
            one - x * x * k,
            -x * y * k,
            x,
            -x * y * k,
            one - y * y * k,
            y,
            -x,
            -y,
            z,
        ))
    }

    /// The twist Δ = Rz(δ).
    #[must_use]
    #[inline]
    pub fn twist_rotation(&self) -> Rotation3<T> {
        rot_z(self.delta)
    }

    /// D = P·Δ.
    #[must_use]
    #[inline]
    pub fn to_rotation(&self) -> Rotation3<T> {
        self.tilt() * self.twist_rotation()
    }

    /// W(D_z, δ) of eq. (12): ω_D = W·ϖ with ϖ = (ω_Pˣ, ω_Pʸ, δ̇); det W = 1.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(0.5, 0.4, -2.0)))?;
    /// assert_relative_eq!(tt.w_matrix().determinant(), 1.0, epsilon = 1e-14);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    pub fn w_matrix(&self) -> Matrix3<T> {
        let (s, c) = self.delta.sin_cos();
        let k = self.inv_margin;
        let (zero, one) = (T::zero(), T::one());
        Matrix3::new(c, s, zero, -s, c, zero, self.d_z.x * k, self.d_z.y * k, one)
    }

    /// W⁻¹: ϖ = W⁻¹·ω_D.
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::{Matrix3, Vector3};
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(0.5, 0.4, -2.0)))?;
    /// assert_relative_eq!(tt.w_matrix() * tt.w_matrix_inverse(), Matrix3::identity(), epsilon = 1e-14);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    pub fn w_matrix_inverse(&self) -> Matrix3<T> {
        let (s, c) = self.delta.sin_cos();
        let k = self.inv_margin;
        let (x, y) = (self.d_z.x, self.d_z.y);
        let (zero, one) = (T::zero(), T::one());
        Matrix3::new(
            c,
            -s,
            zero,
            s,
            c,
            zero,
            -k * (x * c + y * s),
            -k * (y * c - x * s),
            one,
        )
    }

    /// ω_D = W·ϖ (eq. (12)), the angular velocity of D in body coordinates from
    /// ϖ = (ω_Pˣ, ω_Pʸ, δ̇).
    #[must_use]
    #[inline]
    pub fn omega_from_rates(&self, varpi: &Vector3<T>) -> Vector3<T> {
        self.w_matrix() * varpi
    }

    /// ϖ = (ω_Pˣ, ω_Pʸ, δ̇) = W⁻¹·ω_D, from ω_D = vee(DᵀḊ) = ω − Dᵀω̄_R (eq. (14)).
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(0.5, 0.4, -2.0)))?;
    /// let omega_d = Vector3::new(0.1, -0.3, 0.7);
    /// assert_relative_eq!(tt.omega_from_rates(&tt.rates_from_omega(&omega_d)), omega_d, epsilon = 1e-14);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    pub fn rates_from_omega(&self, omega_d: &Vector3<T>) -> Vector3<T> {
        let (s, c) = self.delta.sin_cos();
        let wx = c * omega_d.x - s * omega_d.y;
        let wy = s * omega_d.x + c * omega_d.y;
        Vector3::new(wx, wy, omega_d.z - self.tilt_omega_z(wx, wy))
    }

    /// ω_Pᶻ from the constraint (11): D_zˣ ω_Pˣ + D_zʸ ω_Pʸ − (1 + D_zᶻ) ω_Pᶻ = 0.
    #[must_use]
    #[inline]
    pub fn tilt_omega_z(&self, omega_px: T, omega_py: T) -> T {
        (self.d_z.x * omega_px + self.d_z.y * omega_py) * self.inv_margin
    }

    /// The full angular velocity of P, ω_P = vee(PᵀṖ), from its free components (ω_Pˣ, ω_Pʸ).
    #[must_use]
    #[inline]
    pub fn tilt_omega(&self, omega_px: T, omega_py: T) -> Vector3<T> {
        Vector3::new(omega_px, omega_py, self.tilt_omega_z(omega_px, omega_py))
    }

    /// ω_P from the rate Ḋ_z of the thrust axis: Ṗ_z = ω_Pʸ P_x − ω_Pˣ P_y (erratum 9), so
    /// ω_Pˣ = −⟨P_y, Ḋ_z⟩, ω_Pʸ = ⟨P_x, Ḋ_z⟩, and ω_Pᶻ from (11).
    ///
    /// # Example
    /// ```
    /// use aerobat_so3::{TiltTwist, hat, exp};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let tt = TiltTwist::from_rotation(&exp(&Vector3::new(0.5, 0.4, -2.0)))?;
    /// let omega_p = tt.tilt_omega(0.3, -0.8);
    /// let d_z_dot = tt.tilt() * omega_p.cross(&Vector3::z());
    /// assert_relative_eq!(tt.tilt_omega_from_axis_rate(&d_z_dot), omega_p, epsilon = 1e-14);
    /// # Ok::<(), aerobat_so3::So3Error>(())
    /// ```
    #[must_use]
    pub fn tilt_omega_from_axis_rate(&self, d_z_dot: &Vector3<T>) -> Vector3<T> {
        let p = self.tilt();
        let m = p.matrix();
        let p_x = m.column(0);
        let p_y = m.column(1);
        self.tilt_omega(-p_y.dot(d_z_dot), p_x.dot(d_z_dot))
    }

    /// Ṗ = P·hat(ω_P) given the rate Ḋ_z of the thrust axis.
    #[must_use]
    pub fn tilt_derivative(&self, d_z_dot: &Vector3<T>) -> Matrix3<T> {
        self.tilt().matrix() * hat(&self.tilt_omega_from_axis_rate(d_z_dot))
    }
}
