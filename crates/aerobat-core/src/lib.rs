//! Vocabulary types and trait seams of aerobat, and no algorithms: the rigid-body state and its
//! parameters, the wrench, the reference sample a planner hands to a controller, and the traits
//! [`State`]/[`Tangent`] (what an integrator advances), [`Reference`], [`Plant`] and
//! [`Controller`] through which the planning, plant, control and simulation crates meet.
//!
//! Conventions (docs/conventions.md): SI units, world z up, `world_from_body` = R with the body
//! axes as columns, `omega_body` = ω with Ṙ = R·hat(ω).

#![cfg_attr(not(feature = "std"), no_std)]

/// nalgebra, re-exported: the vector and matrix types of this crate's API are this version's
/// (write `aerobat_core::nalgebra::Vector3` and no version of your own can mismatch).
#[doc(no_inline)]
pub use nalgebra;

#[cfg(feature = "std")]
pub mod config;
mod controller;
mod finite;
mod plant;
mod reference;
mod rigid_body;
mod state;

/// The scalar the law-facing types are generic over (`f64`, the default, or `f32`).
pub use aerobat_so3::Real;
pub use controller::{
    ControlError, ControlOutput, Controller, Diagnostics, DiagnosticsOf, IntegralReport,
    Singularity,
};
pub use finite::FiniteCheck;
pub use plant::{Actuation, Plant, PlantOutput};
pub use reference::{
    Reference, ReferenceError, ReferenceOrder, ReferenceSample, ReferenceSampleOf,
};
pub use rigid_body::{
    ParamError, RigidBodyParams, RigidBodyParamsOf, RigidBodyState, RigidBodyStateOf,
    RigidBodyTangent, Wrench, WrenchOf,
};
pub use state::{State, Tangent};

use nalgebra::Vector3;

/// Standard gravitational acceleration magnitude, m/s² (the value the paper's scenario uses).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The default gravity vector in world coordinates, (0, 0, −9.81) m/s².
///
/// # Example
/// ```
/// assert_eq!(aerobat_core::standard_gravity().z, -9.81);
/// ```
#[must_use]
pub fn standard_gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -STANDARD_GRAVITY)
}

#[cfg(test)]
mod tests;
