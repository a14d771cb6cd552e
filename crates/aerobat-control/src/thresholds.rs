//! The distances to the singular sets at which the moving-frame feedbacks stop with a typed
//! [`ControlError`](crate::ControlError) instead of dividing by (almost) zero.

use aerobat_core::{Real, STANDARD_GRAVITY};

use crate::error::ControlDesignError;

/// Default free-fall threshold on |ξ₁| = |f/m|: 1e-3·g = 9.81e-3 m/s².
pub const DEFAULT_FREE_FALL_THRESHOLD: f64 = 1e-3 * STANDARD_GRAVITY;
/// Default threshold on 1 + D_zᶻ (body thrust axis antipodal to the reference one): 1e-6, a tilt
/// error within ≈ 1.4e-3 rad of π.
pub const DEFAULT_ANTIPODAL_THRESHOLD: f64 = 1e-6;
/// Default threshold on |D_zᶻ| for the quasi-static thrust solve: 1e-2, a tilt error within
/// ≈ 0.57° of π/2. The law's torque grows like a power of 1/D_zᶻ next to the separatrix, so a
/// smaller threshold lets an RK4 stage jump across it with an enormous torque and the run ends
/// in a non-finite state instead of this typed error (measured on the loop from d(0) =
/// (0.3, 0, 0.2): `tests/tests/claims.rs`).
pub const DEFAULT_ORTHOGONAL_THRESHOLD: f64 = 1e-2;

/// Singularity thresholds of the moving-frame feedbacks. A law fails with
/// `ControlError::Singular` when
/// - |ξ₁| ≤ `free_fall` (m/s²): free fall, margin ξ₁ ([`Singularity::FreeFall`](crate::Singularity::FreeFall));
/// - 1 + D_zᶻ ≤ `antipodal`: the tilt–twist decomposition, margin 1 + D_zᶻ
///   ([`Singularity::AntipodalThrust`](crate::Singularity::AntipodalThrust), both laws);
/// - |D_zᶻ| ≤ `orthogonal`: the quasi-static thrust solve, margin D_zᶻ
///   ([`Singularity::OrthogonalThrust`](crate::Singularity::OrthogonalThrust), quasi-static law only).
///
/// # Example
/// ```
/// use aerobat_control::Thresholds;
/// use approx::assert_relative_eq;
/// let t = Thresholds::new(0.05, 1e-4, 1e-3)?;
/// assert_relative_eq!(t.free_fall(), 0.05);
/// assert!(Thresholds::new(f64::NAN, 1e-4, 1e-3).is_err());
/// assert_relative_eq!(Thresholds::default().free_fall(), 9.81e-3);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    free_fall: f64,
    antipodal: f64,
    orthogonal: f64,
}

impl Thresholds {
    /// Validates the thresholds (each finite and ≥ 0).
    pub fn new(
        free_fall: f64,
        antipodal: f64,
        orthogonal: f64,
    ) -> Result<Self, ControlDesignError> {
        for (name, value) in [
            ("free_fall", free_fall),
            ("antipodal", antipodal),
            ("orthogonal", orthogonal),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlDesignError::InvalidThreshold { name, value });
            }
        }
        Ok(Self {
            free_fall,
            antipodal,
            orthogonal,
        })
    }

    /// Threshold on |ξ₁|, m/s².
    #[must_use]
    #[inline]
    pub fn free_fall(&self) -> f64 {
        self.free_fall
    }

    /// Threshold on 1 + D_zᶻ.
    #[must_use]
    #[inline]
    pub fn antipodal(&self) -> f64 {
        self.antipodal
    }

    /// Threshold on |D_zᶻ|.
    #[must_use]
    #[inline]
    pub fn orthogonal(&self) -> f64 {
        self.orthogonal
    }
}

impl Default for Thresholds {
    /// [`DEFAULT_FREE_FALL_THRESHOLD`], [`DEFAULT_ANTIPODAL_THRESHOLD`],
    /// [`DEFAULT_ORTHOGONAL_THRESHOLD`].
    fn default() -> Self {
        Self {
            free_fall: DEFAULT_FREE_FALL_THRESHOLD,
            antipodal: DEFAULT_ANTIPODAL_THRESHOLD,
            orthogonal: DEFAULT_ORTHOGONAL_THRESHOLD,
        }
    }
}

/// The thresholds in a law's scalar `T`, cached at construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits<T: Real> {
    pub free_fall: T,
    pub antipodal: T,
    pub orthogonal: T,
}

impl Thresholds {
    /// The thresholds in `T` (rounded to nearest).
    pub(crate) fn limits<T: Real>(&self) -> Limits<T> {
        Limits {
            free_fall: T::from_f64(self.free_fall),
            antipodal: T::from_f64(self.antipodal),
            orthogonal: T::from_f64(self.orthogonal),
        }
    }
}
