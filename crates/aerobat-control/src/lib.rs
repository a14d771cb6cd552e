//! The moving-frame tracking controllers of Konz & Rudolph: the dynamic feedback of §4.1
//! ([`DynamicFeedback`], controller state ξ = (f/m, ḟ/m), world-coordinate error dynamics (19))
//! and the quasi-static feedback of §4.2 ([`QuasiStaticFeedback`], no controller state,
//! reference-coordinate error dynamics (21)), both with the torsion feedback (17) and the input
//! transformation (15); the inversion they share ([`invert`]); and gain design from poles
//! ([`Pole`], [`ScalarGains`], [`DynamicGains`], [`QuasiStaticGains`]).
//!
//! The laws follow the derivation of the project's paper NOTES (authoritative over the printed
//! paper: errata 4–10). Both implement [`aerobat_core::Controller`], take the controller's own
//! model (m, Θ) as an [`aerobat_core::RigidBodyParams`] value, never allocate or panic in
//! `evaluate`, and return a typed [`aerobat_core::ControlError`] (never NaN) on singular
//! configurations ([`Thresholds`]) or non-finite input. Gravity is the reference sample's
//! `gravity_world`.

mod dynamic;
mod error;
mod gains;
mod inversion;
mod quasi_static;
mod thresholds;

pub use dynamic::{DynamicFeedback, InitialThrust};
pub use error::ControlDesignError;
pub use gains::{
    DEFAULT_POLE, DynamicGains, Pole, QuasiStaticGains, ScalarGains, characteristic_polynomial,
};
pub use inversion::{AttitudeError, Inversion, invert, torque_for};
pub use quasi_static::QuasiStaticFeedback;
pub use thresholds::{
    DEFAULT_ANTIPODAL_THRESHOLD, DEFAULT_FREE_FALL_THRESHOLD, DEFAULT_ORTHOGONAL_THRESHOLD,
    Thresholds,
};

#[cfg(test)]
mod tests;
