//! How far a 3 × 3 matrix is from a rotation, for the input checks at aerobat's boundaries (the C
//! ABI, the Python package): the largest entry of |MᵀM − I| and det M, written out entry by
//! entry — the six distinct entries of the symmetric MᵀM and the determinant as the triple
//! product of the columns — because the checks run once per evaluation and nalgebra's generic
//! product and comparison cost several times as much.

use nalgebra::Matrix3;

/// The defect of a matrix as a rotation: a rotation has `orthonormality` 0 and `determinant` 1.
///
/// # Example
/// ```
/// use aerobat_so3::{RotationDefect, rot_z};
/// use nalgebra::Matrix3;
/// let r = RotationDefect::of(rot_z(0.3).matrix());
/// assert!(r.is_rotation(1e-12));
/// let reflection = RotationDefect::of(&Matrix3::from_diagonal_element(1.0).map(|v: f64| -v));
/// assert_eq!(reflection.orthonormality, 0.0);
/// assert!(!reflection.is_rotation(1e-12)); // det −1
/// let scaled = RotationDefect::of(&(rot_z(0.3).matrix() * 1.01));
/// assert!((scaled.orthonormality - 0.0201).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationDefect {
    /// The largest entry of |MᵀM − I|; +∞ when a product overflows (entries above ≈ 1e154),
    /// NaN when an entry is NaN.
    pub orthonormality: f64,
    /// det M.
    pub determinant: f64,
}

impl RotationDefect {
    /// The defect of `m`.
    #[must_use]
    #[inline]
    pub fn of(m: &Matrix3<f64>) -> Self {
        let column = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)]];
        let dot = |u: &[f64; 3], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        let (c0, c1, c2) = (column(0), column(1), column(2));
        let entries = [
            dot(&c0, &c0) - 1.0,
            dot(&c1, &c1) - 1.0,
            dot(&c2, &c2) - 1.0,
            dot(&c0, &c1),
            dot(&c0, &c2),
            dot(&c1, &c2),
        ];
        // NaN propagates through the fold (`f64::max` would skip it): a NaN entry must not
        // read as a small defect.
        let orthonormality = entries.iter().fold(0.0_f64, |acc, e| {
            let e = e.abs();
            if e > acc || e.is_nan() { e } else { acc }
        });
        let c1_cross_c2 = [
            c1[1] * c2[2] - c1[2] * c2[1],
            c1[2] * c2[0] - c1[0] * c2[2],
            c1[0] * c2[1] - c1[1] * c2[0],
        ];
        Self {
            orthonormality,
            determinant: dot(&c0, &c1_cross_c2),
        }
    }

    /// `true` when `orthonormality ≤ tolerance` and `determinant > 0` (false for NaN).
    #[must_use]
    #[inline]
    pub fn is_rotation(&self, tolerance: f64) -> bool {
        self.orthonormality <= tolerance && self.determinant > 0.0
    }
}
