//! Disturbance rejection for the moving-frame laws with the nominal exactness kept: integral
//! action chosen by pole count ([`IntegralGains`]: one pole more than the plain order adds the
//! integral of the error as a state, and the designed ODE includes it), an online estimate of
//! the thrust scale and/or an additive acceleration ([`Estimator`]), anti-windup in physical
//! units ([`AntiWindup`]), and the integral variants of both feedbacks
//! ([`IntegralDynamicFeedback`], [`IntegralQuasiStaticFeedback`]) whose extra states
//! ([`IntegralState`]) the simulator integrates like ξ.
//!
//! With a plant that matches the model the estimator starts at its consistent state (k̂ = 1,
//! â = 0, v̂ = v) and stays there, so the closed-loop error is exactly the designed ODE of order
//! 5 (position), 3 (along ē_z, δ) with the integral, or the plain order without it.

mod augment;
mod dynamic;
mod estimator;
mod gains;
mod quasi_static;
mod state;

pub use dynamic::{IntegralDynamicFeedback, IntegralDynamicFeedbackOf};
pub use estimator::{AntiWindup, DEFAULT_ESTIMATOR_POLE, Estimator, EstimatorKind};
pub use gains::{IntegralDynamicGains, IntegralGains, IntegralQuasiStaticGains};
pub use quasi_static::{IntegralQuasiStaticFeedback, IntegralQuasiStaticFeedbackOf};
pub use state::{IntegralState, IntegralStateOf};

pub(crate) use estimator::{bounded_rate, clamp_validated};
