//! The quadrotor that aerobat's controllers fly: the rigid-body model Σ of Konz & Rudolph (§2),
//! the rotor allocation A between rotor forces and the wrench (the paper's "+" layout, the "x"
//! layout and any four-rotor geometry), rotor force limits with a prioritized saturation policy,
//! optional first-order motor lag, linear body drag, wind (constant, sinusoidal gust, seeded
//! Dryden turbulence) and an external force/torque hook. With every extra off — the default —
//! the plant is exactly Σ: m r̈ = m g + R e_z f, Ṙ = R hat(ω), Θ ω̇ + ω × Θω = τ.
//!
//! The pieces, from the inside out: [`Allocation`] (A and A⁻¹, factored once), [`Mixer`]
//! (allocation + [`RotorLimits`] + [`SaturationPolicy`]), [`QuadrotorParams`] (mass properties,
//! mixer, body drag), [`Quadrotor`] (the [`Plant`] with state
//! [`RigidBodyState`]; gravity, [`Wind`], external wrench) and
//! [`LaggedQuadrotor`] (the same vehicle with rotor forces as extra states). Rotor numbering:
//! see docs/conventions.md ("Rotor numbering and allocation").

/// The core types this crate's API takes and returns (the [`Plant`] seam, the rigid-body state
/// and parameters, the wrench), re-exported so a plant-only user needs no `aerobat-core`
/// dependency of their own.
pub use aerobat_core::{
    Actuation, ParamError, Plant, RigidBodyParams, RigidBodyState, RigidBodyTangent,
    STANDARD_GRAVITY, State, Tangent, Wrench, standard_gravity,
};
/// nalgebra, re-exported: the vector and matrix types of this crate's API are this version's
/// (write `aerobat_plant::nalgebra::Vector3` and no version of your own can mismatch).
#[doc(no_inline)]
pub use nalgebra;

mod allocation;
pub mod config;
mod mixer;
mod quadrotor;
mod wind;

pub use allocation::{Allocation, Layout, RotorGeometry, Spin};
pub use config::VehicleSpec;
pub use mixer::{Mix, Mixer, RotorLimits, SaturationPolicy, SaturationStage};
pub use quadrotor::{
    ExternalWrench, ExternalWrenchFn, IdealQuadrotor, LaggedQuadrotor, LaggedState, MotorLag,
    Quadrotor, QuadrotorParams,
};
pub use wind::{DrydenParams, Turbulence, Wind};

/// Invalid plant parameters, reported at construction (evaluation afterwards cannot fail).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// The mass properties are invalid (non-finite or non-positive mass, inertia not symmetric,
    /// not positive definite, or violating the triangle inequality of principal moments).
    #[error("invalid mass properties: {0}")]
    RigidBody(#[from] aerobat_core::ParamError),
    /// A parameter is NaN or infinite.
    #[error("{name} is not finite")]
    NonFinite {
        /// The parameter.
        name: &'static str,
    },
    /// A parameter that must be positive is not (e.g. arm length, torque coefficient).
    #[error("{name} must be positive, got {value}")]
    NonPositive {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter that must not be negative is (e.g. a drag coefficient).
    #[error("{name} must not be negative, got {value}")]
    Negative {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The rotor geometry cannot produce every wrench: its allocation matrix A is singular.
    #[error(
        "rotor geometry is singular (reciprocal condition number of the row-scaled allocation matrix {reciprocal_condition:e})"
    )]
    SingularGeometry {
        /// σ_min/σ_max of A with each row scaled to unit max-norm (0 when exactly singular).
        reciprocal_condition: f64,
    },
    /// The rotor force interval is empty or not an interval.
    #[error("rotor force limits [{min}, {max}] N are not a non-empty interval")]
    InvalidLimits {
        /// Lower limit, N.
        min: f64,
        /// Upper limit, N.
        max: f64,
    },
    /// Wind was given to a vehicle without body drag: wind acts through the drag alone, so the
    /// flight would be exactly the calm-air one.
    #[error(
        "wind has no effect on a vehicle without body drag (body_drag = 0): give the vehicle a drag or drop the wind"
    )]
    WindWithoutDrag,
}

#[cfg(test)]
mod tests;
