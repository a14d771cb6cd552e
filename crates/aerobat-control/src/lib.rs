//! The moving-frame tracking controllers of Konz & Rudolph: the dynamic feedback of §4.1
//! ([`DynamicFeedback`], controller state ξ = (f/m, ḟ/m), world-coordinate error dynamics (19))
//! and the quasi-static feedback of §4.2 ([`QuasiStaticFeedback`], no controller state,
//! reference-coordinate error dynamics (21)), both with the torsion feedback (17) and the input
//! transformation (15); the inversion they share ([`invert`]); gain design from poles
//! ([`Pole`], [`ScalarGains`], [`DynamicGains`], [`QuasiStaticGains`]); and the baselines they
//! are compared against ([`baselines`]): Lee et al.'s geometric tracking on SE(3)
//! ([`LeeController`]), the inertial-frame quasi-static feedback linearization
//! ([`InertialQuasiStatic`]) and a ZYX Euler-angle cascade ([`EulerCascade`]), each reporting its
//! own singular configurations as typed errors.
//!
//! The moving-frame laws follow the derivation of docs/derivation.md (which corrects the printed
//! paper: errata 4–10). Every law implements [`aerobat_core::Controller`], takes the
//! controller's own model (m, Θ) as an [`aerobat_core::RigidBodyParams`] value, never allocates
//! or panics in `evaluate`, and returns a typed [`aerobat_core::ControlError`] (never NaN) on
//! singular configurations ([`Thresholds`], [`BaselineThresholds`]) or non-finite input.
//! Gravity is the reference sample's `gravity_world`.

#![cfg_attr(not(feature = "std"), no_std)]

pub mod baselines;
mod dynamic;
mod error;
mod gains;
mod integral;
mod inversion;
mod quasi_static;
mod rate_command;
mod thresholds;

pub use baselines::{
    BaselineThresholds, DEFAULT_ATTITUDE_POLE, DEFAULT_GIMBAL_LOCK_THRESHOLD,
    DEFAULT_HEADING_THRESHOLD, DEFAULT_HORIZONTAL_THRESHOLD, EulerCascade, EulerFeedforward,
    EulerGains, InertialQuasiStatic, IntegralLee, LeeAttitude, LeeController, LeeDesired, LeeGains,
};
pub use dynamic::{DynamicFeedback, InitialThrust};
pub use error::ControlDesignError;
pub use gains::{
    DEFAULT_POLE, DynamicGains, Pole, QuasiStaticGains, ScalarGains, characteristic_polynomial,
};
pub use integral::{
    AntiWindup, DEFAULT_ESTIMATOR_POLE, Estimator, EstimatorKind, IntegralDynamicFeedback,
    IntegralDynamicGains, IntegralGains, IntegralQuasiStaticFeedback, IntegralQuasiStaticGains,
    IntegralState,
};
pub use inversion::{AttitudeError, Inversion, invert, torque_for};
pub use quasi_static::QuasiStaticFeedback;
pub use rate_command::RateCommand;
pub use thresholds::{
    DEFAULT_ANTIPODAL_THRESHOLD, DEFAULT_FREE_FALL_THRESHOLD, DEFAULT_ORTHOGONAL_THRESHOLD,
    Thresholds,
};

#[cfg(test)]
mod tests;
