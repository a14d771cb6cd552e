//! A branch-free "is every value finite?" accumulator for the hot paths, where the simulator and
//! the laws check every state, reference sample and output they touch. Per value it ORs the bits
//! of one product v·0 into a word; the answer is one bit test at the end — no comparison per value
//! and no floating-point dependency chain (a chain of `acc += v·0` costs four cycles a value).

use aerobat_so3::Real;
use nalgebra::SMatrix;

/// The exponent field of an IEEE-754 double (where [`Real::non_finite_bits`] puts the exponent
/// field of any scalar).
const EXPONENT: u64 = 0x7ff0_0000_0000_0000;

/// Accumulates whether every value seen is finite.
///
/// v·0 is ±0 for every finite v (subnormals included) and NaN for NaN and ±∞, and ±0 is the only
/// double with an empty exponent field: the OR of the products' bits has exponent bits exactly
/// when some value was not finite. One multiplication and one OR a value, and the OR is
/// associative, so the compiler vectorizes the accumulation.
///
/// # Example
/// ```
/// use aerobat_core::FiniteCheck;
/// use nalgebra::Vector3;
/// let mut check = FiniteCheck::new();
/// check.scalar(1.0).vector(&Vector3::new(0.0, -f64::MAX, 1e-310));
/// assert!(check.all_finite());
/// check.scalar(f64::NAN);
/// assert!(!check.all_finite());
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FiniteCheck(u64);

impl FiniteCheck {
    /// Nothing seen yet (all finite).
    #[must_use]
    pub const fn new() -> Self {
        Self(0)
    }

    /// Takes one value (of any [`Real`] scalar).
    #[inline(always)]
    pub fn scalar<T: Real>(&mut self, value: T) -> &mut Self {
        self.0 |= value.non_finite_bits();
        self
    }

    /// Takes every value of a slice.
    #[inline(always)]
    pub fn slice<T: Real>(&mut self, values: &[T]) -> &mut Self {
        for &v in values {
            self.scalar(v);
        }
        self
    }

    /// Takes every entry of a fixed-size vector or matrix.
    #[inline(always)]
    pub fn vector<T: Real, const R: usize, const C: usize>(
        &mut self,
        m: &SMatrix<T, R, C>,
    ) -> &mut Self {
        self.slice(m.as_slice())
    }

    /// Takes every entry of an array of fixed-size vectors or matrices.
    #[inline(always)]
    pub fn vectors<T: Real, const R: usize, const C: usize>(
        &mut self,
        ms: &[SMatrix<T, R, C>],
    ) -> &mut Self {
        for m in ms {
            self.vector(m);
        }
        self
    }

    /// `true` when every value taken so far was finite.
    #[must_use]
    #[inline(always)]
    pub fn all_finite(&self) -> bool {
        self.0 & EXPONENT == 0
    }
}
