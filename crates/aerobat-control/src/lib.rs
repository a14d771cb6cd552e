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
//! paper: errata 4–10). Every law implements [`Controller`], takes the controller's own model
//! (m, Θ) as an [`RigidBodyParams`] value, never allocates or panics in `evaluate`, and returns
//! a typed [`ControlError`] (never NaN) on
//! singular configurations ([`Thresholds`], [`BaselineThresholds`]) or non-finite input.
//! Gravity is the reference sample's `gravity_world`.
//!
//! The moving-frame laws (plain and integral), the inversion and the rate command are generic
//! over the scalar ([`Real`]): `DynamicFeedback` is `DynamicFeedbackOf<f64>`, bit for bit the
//! law it was before it became generic, and `DynamicFeedbackOf<f32>` the same law in single
//! precision for a flight controller's FPU (docs/embedded.md). Gains and thresholds are
//! designed in `f64` and rounded once, at construction. The baselines are `f64`.
//!
//! # Example
//! The dynamic feedback on a hover reference, started exactly on it: the error is zero, so the
//! command is the nominal wrench (the weight, no torque). Everything comes from this crate's
//! re-exports (the core types, nalgebra).
//! ```
//! use aerobat_control::nalgebra::{Matrix3, Vector3};
//! use aerobat_control::{Controller, DynamicFeedback, DynamicGains, ReferenceSample};
//! use aerobat_control::{RigidBodyParams, RigidBodyState, standard_gravity};
//! use approx::assert_relative_eq;
//! let params = RigidBodyParams::new(0.8, Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.02)))?;
//! let law = DynamicFeedback::new(params, DynamicGains::default());
//! let reference = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
//! let x = RigidBodyState::on_reference(&reference);
//! let z = law.initial_state(0.0, &x, &reference);
//! let out = law.evaluate(0.0, &x, &z, &reference)?;
//! assert_relative_eq!(out.wrench.thrust, 0.8 * 9.81, epsilon = 1e-12);
//! assert_relative_eq!(out.wrench.torque_body, Vector3::zeros(), epsilon = 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![cfg_attr(not(feature = "std"), no_std)]

/// The core types this crate's API takes and returns (the [`Controller`] seam, its inputs and
/// outputs), re-exported so a controller-only user needs no `aerobat-core` dependency of their
/// own.
pub use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, DiagnosticsOf, Real, ReferenceOrder,
    ReferenceSample, ReferenceSampleOf, RigidBodyParams, RigidBodyParamsOf, RigidBodyState,
    RigidBodyStateOf, STANDARD_GRAVITY, Singularity, Wrench, WrenchOf, standard_gravity,
};
/// nalgebra, re-exported: the vector and matrix types of this crate's API are this version's
/// (write `aerobat_control::nalgebra::Vector3` and no version of your own can mismatch).
#[doc(no_inline)]
pub use nalgebra;

pub mod baselines;
mod dynamic;
mod error;
mod gains;
mod integral;
mod inversion;
// The configuration (pole lists in `Vec`s, names as `String`s) is host-side: std only.
#[cfg(feature = "std")]
mod law;
mod quasi_static;
mod rate_command;
mod thresholds;

pub use baselines::{
    BaselineThresholds, BrescianiniController, BrescianiniGains, DEFAULT_ATTITUDE_POLE,
    DEFAULT_GIMBAL_LOCK_THRESHOLD, DEFAULT_HEADING_THRESHOLD, DEFAULT_HORIZONTAL_THRESHOLD,
    EulerCascade, EulerFeedforward, EulerGains, EulerTarget, InertialQuasiStatic, IntegralLee,
    LeeAttitude, LeeController, LeeDesired, LeeGains, MellingerController, MellingerGains,
    MellingerIntegral, MellingerState, mellinger_attitude_error, tilt_prioritized_split,
};
pub use dynamic::{DynamicFeedback, DynamicFeedbackOf, InitialThrust};
pub use error::ControlDesignError;
pub use gains::{
    DEFAULT_POLE, DynamicGains, MIN_POLE_DECAY_RATE, Pole, QuasiStaticGains, ScalarGains,
    characteristic_polynomial,
};
pub use integral::{
    AntiWindup, DEFAULT_ESTIMATOR_POLE, Estimator, EstimatorKind, IntegralDynamicFeedback,
    IntegralDynamicFeedbackOf, IntegralDynamicGains, IntegralGains, IntegralQuasiStaticFeedback,
    IntegralQuasiStaticFeedbackOf, IntegralQuasiStaticGains, IntegralState, IntegralStateOf,
};
pub use inversion::{AttitudeError, AttitudeErrorOf, Inversion, InversionOf, invert, torque_for};
#[cfg(feature = "std")]
pub use law::{
    BuiltLaw, ControllerConfig, ControllerConfigError, ControllerKind, EstimatorConfig, Law,
    LawVisitor,
};
pub use quasi_static::{QuasiStaticFeedback, QuasiStaticFeedbackOf};
pub use rate_command::{RateCommand, RateCommandOf};
pub use thresholds::{
    DEFAULT_ANTIPODAL_THRESHOLD, DEFAULT_FREE_FALL_THRESHOLD, DEFAULT_ORTHOGONAL_THRESHOLD,
    Thresholds,
};

#[cfg(test)]
mod tests;
