//! The scalar the geometry and the control laws are generic over ([`Real`]): `f64` (the default
//! everywhere, bit for bit the results the crates had before they were generic) or `f32` (the
//! FPU of a Cortex-M4F). It asks of a type only what the laws use — nalgebra's field
//! arithmetic, an order, and the few functions below, each pinned to one implementation per
//! type — so that an instrumented type can count a law's operations (docs/embedded.md).

use core::fmt::Debug;

/// A real scalar: nalgebra's field arithmetic (`+ − × ÷`, their assigning forms, negation,
/// zero and one), a partial order, and the functions the tilt–twist decomposition and the
/// laws call.
///
/// For `f64` each function is the one these crates called before they became generic: `sqrt`,
/// `atan2` and `sin_cos` are std's with the `std` feature and libm's without it; `atan` and
/// [`Real::atan2_libm`] are libm's always. For `f32` they are the single-precision
/// counterparts of the same sources.
///
/// # Example
/// ```
/// use aerobat_so3::Real;
/// fn hypot_of<T: Real>(x: T, y: T) -> T {
///     (x * x + y * y).sqrt()
/// }
/// assert_eq!(hypot_of(3.0_f64, 4.0), 5.0);
/// assert_eq!(hypot_of(3.0_f32, 4.0), 5.0);
/// assert_eq!(f32::from_f64(0.1), 0.1_f32);
/// ```
pub trait Real:
    nalgebra::Field + nalgebra::Scalar + Copy + PartialOrd + Debug + Send + Sync
{
    /// The value nearest to `value` (exact for `f64`; rounded to nearest for `f32`).
    fn from_f64(value: f64) -> Self;
    /// `self` as an `f64` (exact for `f32` and `f64`).
    fn to_f64(self) -> f64;
    /// √self.
    #[must_use]
    fn sqrt(self) -> Self;
    /// |self|.
    #[must_use]
    fn abs(self) -> Self;
    /// arctan(self), libm's.
    #[must_use]
    fn atan(self) -> Self;
    /// The angle of (x, y) = (`x`, `self`) in [−π, π] (std's with `std`, libm's without).
    #[must_use]
    fn atan2(self, x: Self) -> Self;
    /// As [`Real::atan2`], but libm's always.
    #[must_use]
    fn atan2_libm(self, x: Self) -> Self;
    /// (sin self, cos self).
    fn sin_cos(self) -> (Self, Self);
    /// `true` for a value that is neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// The bits of `self · 0` placed so that the result has a bit of the `f64` exponent field
    /// (`0x7ff0_0000_0000_0000`) set exactly when `self` is not finite: the branch-free finiteness
    /// test of the hot paths ORs these and tests the field once (`aerobat_core::FiniteCheck`).
    fn non_finite_bits(self) -> u64;
}

impl Real for f64 {
    #[inline(always)]
    fn from_f64(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        #[cfg(feature = "std")]
        {
            f64::sqrt(self)
        }
        #[cfg(not(feature = "std"))]
        {
            <f64 as nalgebra::ComplexField>::sqrt(self)
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        #[cfg(feature = "std")]
        {
            f64::abs(self)
        }
        #[cfg(not(feature = "std"))]
        {
            <f64 as nalgebra::ComplexField>::abs(self)
        }
    }
    #[inline(always)]
    fn atan(self) -> Self {
        libm::atan(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        #[cfg(feature = "std")]
        {
            f64::atan2(self, x)
        }
        #[cfg(not(feature = "std"))]
        {
            <f64 as nalgebra::RealField>::atan2(self, x)
        }
    }
    #[inline(always)]
    fn atan2_libm(self, x: Self) -> Self {
        libm::atan2(self, x)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        #[cfg(feature = "std")]
        {
            f64::sin_cos(self)
        }
        #[cfg(not(feature = "std"))]
        {
            <f64 as nalgebra::ComplexField>::sin_cos(self)
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn non_finite_bits(self) -> u64 {
        (self * 0.0).to_bits()
    }
}

impl Real for f32 {
    #[inline(always)]
    fn from_f64(value: f64) -> Self {
        value as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        #[cfg(feature = "std")]
        {
            f32::sqrt(self)
        }
        #[cfg(not(feature = "std"))]
        {
            <f32 as nalgebra::ComplexField>::sqrt(self)
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        #[cfg(feature = "std")]
        {
            f32::abs(self)
        }
        #[cfg(not(feature = "std"))]
        {
            <f32 as nalgebra::ComplexField>::abs(self)
        }
    }
    #[inline(always)]
    fn atan(self) -> Self {
        libm::atanf(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        #[cfg(feature = "std")]
        {
            f32::atan2(self, x)
        }
        #[cfg(not(feature = "std"))]
        {
            <f32 as nalgebra::RealField>::atan2(self, x)
        }
    }
    #[inline(always)]
    fn atan2_libm(self, x: Self) -> Self {
        libm::atan2f(self, x)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        #[cfg(feature = "std")]
        {
            f32::sin_cos(self)
        }
        #[cfg(not(feature = "std"))]
        {
            <f32 as nalgebra::ComplexField>::sin_cos(self)
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    /// The f32 exponent field (bits 23–30) moved to bits 55–62, inside the f64 one; the sign
    /// goes to bit 63, outside it.
    #[inline(always)]
    fn non_finite_bits(self) -> u64 {
        u64::from((self * 0.0).to_bits()) << 32
    }
}
