//! SO(3) geometry for aerobat: the hat/vee maps, the exponential and logarithm of rotations with
//! their Jacobians, and the tilt–twist decomposition D = P·Δ of Konz & Rudolph §3.1 together with
//! its angular-velocity relations (10)–(12), (14). Pure functions and small types on nalgebra; this
//! crate knows nothing about quadrotors, time or simulation.
//!
//! [`RotationDefect`] measures how far a matrix is from a rotation, for input checks.
//!
//! The decomposition and hat/vee are generic over the scalar ([`Real`]: `f64`, the default, or
//! `f32`); exp/log and their Jacobians are `f64`.
//!
//! Conventions: `hat(a)·b = a × b` (the paper's Skw), `vee` its inverse (skw); a rotation `R`
//! maps body coordinates to world coordinates and its angular velocity in body coordinates is
//! `ω = vee(Rᵀ Ṙ)`, so `Ṙ = R·hat(ω)`.

#![cfg_attr(not(feature = "std"), no_std)]

/// nalgebra, re-exported: the vector and matrix types of this crate's API are this version's
/// (write `aerobat_so3::nalgebra::Vector3` and no version of your own can mismatch).
#[doc(no_inline)]
pub use nalgebra;

mod defect;
mod exp_log;
mod real;
mod tilt_twist;

pub use defect::RotationDefect;
pub use exp_log::{exp, left_jacobian, log, right_jacobian, right_jacobian_inverse};
pub use real::Real;
pub use tilt_twist::{
    MIN_MARGIN, TiltTwist, TiltTwistOf, TwistComponents, TwistComponentsOf, rot_z, tilt_angle,
};

use nalgebra::{Matrix3, Vector3};

/// Errors of the SO(3) geometry.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum So3Error {
    /// The tilt–twist decomposition is singular: the body thrust axis is antipodal to the
    /// reference one (D_zᶻ = −1). `margin` is 1 + D_zᶻ (0 on the singular set, 2 when aligned).
    #[error("tilt-twist decomposition is singular (1 + D_zz = {margin:e})")]
    Singular {
        /// 1 + D_zᶻ at the point of failure.
        margin: f64,
    },
    /// An input contained NaN or infinity.
    #[error("non-finite input to {what}")]
    NonFinite {
        /// The operation that received the input.
        what: &'static str,
    },
}

/// The skew-symmetric matrix of `a` (the paper's Skw): `hat(a)·b = a × b`.
///
/// # Example
/// ```
/// use aerobat_so3::hat;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let a = Vector3::new(1.0, 2.0, 3.0);
/// let b = Vector3::new(-0.5, 0.25, 4.0);
/// assert_relative_eq!(hat(&a) * b, a.cross(&b), epsilon = 1e-15);
/// ```
#[must_use]
#[inline]
pub fn hat<T: Real>(a: &Vector3<T>) -> Matrix3<T> {
    let zero = T::zero();
    Matrix3::new(zero, -a.z, a.y, a.z, zero, -a.x, -a.y, a.x, zero)
}

/// The vector of the skew-symmetric part of `m` (the paper's skw): `vee(hat(a)) = a`.
///
/// For a matrix that is not skew-symmetric this returns `vee((m − mᵀ)/2)`, the vector of its
/// skew-symmetric part, which is the projection used by attitude errors.
///
/// # Example
/// ```
/// use aerobat_so3::{hat, vee};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let a = Vector3::new(0.3, -1.2, 2.5);
/// assert_relative_eq!(vee(&hat(&a)), a, epsilon = 1e-15);
/// ```
#[must_use]
#[inline]
pub fn vee<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
    let half = T::from_f64(0.5);
    Vector3::new(
        half * (m[(2, 1)] - m[(1, 2)]),
        half * (m[(0, 2)] - m[(2, 0)]),
        half * (m[(1, 0)] - m[(0, 1)]),
    )
}

#[cfg(test)]
mod tests;
