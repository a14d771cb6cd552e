//! The controller seam: a continuous-time feedback, static (`State = ()`) or dynamic (with its
//! own state, e.g. the dynamic feedback's ξ = (f/m, ḟ/m)), that maps the measured rigid-body
//! state and a reference sample to a wrench, the derivative of its own state and diagnostics —
//! or to a typed [`ControlError`] on a singular configuration. No NaN ever leaves a controller.

use aerobat_so3::Real;
use nalgebra::Vector3;

use crate::reference::{ReferenceOrder, ReferenceSampleOf};
use crate::rigid_body::{RigidBodyStateOf, WrenchOf};
use crate::state::State;

/// Which singular set a control law met.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Singularity {
    /// Thrust (commanded or internal ξ₁) at zero: free fall, intrinsic to the quadrotor.
    FreeFall,
    /// Body thrust axis antipodal to the reference one, D_zᶻ = −1 (the tilt–twist decomposition).
    AntipodalThrust,
    /// Body thrust axis orthogonal to the reference one, D_zᶻ = 0 (the quasi-static thrust solve).
    OrthogonalThrust,
    /// Body thrust axis horizontal in the world, R_zᶻ = 0 (inertial-frame feedback linearization).
    HorizontalThrust,
    /// Euler-angle gimbal lock (pitch ±90° for ZYX angles).
    GimbalLock,
    /// The controller's heading construction is undefined (e.g. b₃ ∥ b₁ desired).
    HeadingUndefined,
}

impl core::fmt::Display for Singularity {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::FreeFall => "free fall (zero thrust)",
            Self::AntipodalThrust => "thrust axis antipodal to the reference (D_zz = -1)",
            Self::OrthogonalThrust => "thrust axis orthogonal to the reference (D_zz = 0)",
            Self::HorizontalThrust => "thrust axis horizontal (R_zz = 0)",
            Self::GimbalLock => "Euler-angle gimbal lock (pitch = ±90°)",
            Self::HeadingUndefined => "heading construction undefined",
        })
    }
}

/// Why a controller could not produce a command.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The state lies on (or within the configured margin of) a singular set of the law.
    #[error("singular configuration: {singularity} (margin {margin:e})")]
    Singular {
        /// Which singular set.
        singularity: Singularity,
        /// Distance to it in the law's own measure (documented by each controller).
        margin: f64,
    },
    /// The reference sample carries fewer derivatives than the law needs.
    #[error("the law needs a {needed} reference sample, got {provided}")]
    ReferenceOrder {
        /// What the law needs ([`Controller::reference_order`]).
        needed: ReferenceOrder,
        /// What the sample has.
        provided: ReferenceOrder,
    },
    /// An input (state, controller state or reference) is NaN or infinite.
    #[error("non-finite {what}")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
}

/// What a controller reports on every evaluation, in the scalar `T` of the law
/// ([`Diagnostics`] is the `f64` one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiagnosticsOf<T: Real> {
    /// Tilt error α = ∠(ē_z, e_z) ∈ [0, π], rad.
    pub tilt_angle: T,
    /// Twist error δ ∈ (−π, π] of D = P·Δ (0 where undefined, at α = π), rad.
    pub twist_angle: T,
    /// D_zᶻ = ⟨ē_z, e_z⟩.
    pub thrust_axis_alignment: T,
    /// Distance to free fall: the specific thrust (ξ₁, or f/m) the law uses, m/s²; signed
    /// (negative for a thrust against body z), or a norm for laws that use one (‖F_d‖/m).
    pub free_fall_margin: T,
    /// Distance to the law's own singular set (1 + D_zᶻ for the dynamic feedback, D_zᶻ for the
    /// quasi-static one, R_zᶻ for the inertial one, cos(pitch) for Euler angles).
    pub singularity_margin: T,
    /// d̄ = R_Rᵀ (r − r_R), the position error in reference coordinates, m.
    pub position_error_reference: Vector3<T>,
}

/// The diagnostics in `f64`.
pub type Diagnostics = DiagnosticsOf<f64>;

/// The integral and estimator states of a law that has them (the integral variants of the
/// moving-frame laws), for traces and summaries; see [`Controller::integral_report`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralReport {
    /// ∫d dt (world coordinates) or ∫d̄ dt (reference coordinates, the quasi-static law), m·s;
    /// 0 on axes without an integral.
    pub position_integral: Vector3<f64>,
    /// ∫δ dt, rad·s (0 without).
    pub twist_integral: f64,
    /// The estimated thrust scale k̂ (1 without an estimator).
    pub thrust_scale: f64,
    /// The estimated additive acceleration â, world coordinates, m/s² (0 without).
    pub disturbance_world: Vector3<f64>,
}

/// One controller evaluation: the wrench command, the derivative of the controller's own state,
/// and diagnostics, in the law's scalar `T` (default `f64`).
#[derive(Debug, Clone)]
pub struct ControlOutput<Z: State<T>, T: Real = f64> {
    /// Commanded thrust and body torque.
    pub wrench: WrenchOf<T>,
    /// dz/dt of the controller state.
    pub state_derivative: Z::Tangent,
    /// Diagnostics of this evaluation.
    pub diagnostics: DiagnosticsOf<T>,
}

/// A continuous-time feedback law. Systems are immutable (`&self`); the simulator owns `z`.
///
/// Generic over the scalar `T` the law computes in ([`Real`]); the default, `f64`, is what the
/// simulator flies (`C: Controller` means `Controller<f64>`). The moving-frame laws also
/// implement it for `f32`, the scalar of a flight controller's FPU.
pub trait Controller<T: Real = f64> {
    /// The controller's own state (`()` for static feedback).
    type State: State<T>;
    /// The controller state to start from at time `t` (s), state `x` and reference `r`.
    fn initial_state(&self, t: T, x: &RigidBodyStateOf<T>, r: &ReferenceSampleOf<T>)
    -> Self::State;
    /// The least [`ReferenceOrder`] `evaluate` needs; the simulator samples the reference to
    /// this order. The default, `Full`, is always safe; a law that reads no more than r_R⁽⁴⁾
    /// and ω̄̇_R says `Snap` and halves the cost of sampling. A law handed a sample of lower
    /// order than it declared should return [`ControlError::ReferenceOrder`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Full
    }
    /// The singular set to which [`Diagnostics::singularity_margin`] is a *signed* distance
    /// (the margin changes sign across the set), or `None`, the default, for a margin that
    /// cannot change sign. Between two evaluations that both clear the law's own thresholds the
    /// closed loop can still cross a singular set; the simulator reports a sign change of this
    /// margin, or of [`Diagnostics::free_fall_margin`] (always watched: its sign is the thrust's),
    /// as that crossing instead of flying through a point where the law is undefined.
    fn signed_singular_set(&self) -> Option<Singularity> {
        None
    }
    /// The integral and estimator states in `z`, for laws that have them (default `None`).
    fn integral_report(&self, _z: &Self::State) -> Option<IntegralReport> {
        None
    }
    /// What [`Diagnostics::singularity_margin`] measures, in one line for people (e.g.
    /// `"1 + D_zz (0 = body thrust axis antipodal to the reference)"`): each law defines its
    /// own margin. The default says only that it is the distance to the law's singular set.
    fn singularity_margin_meaning(&self) -> &'static str {
        "distance to the law's own singular set"
    }
    /// Evaluates the law. Must not allocate or panic; never returns NaN.
    fn evaluate(
        &self,
        t: T,
        x: &RigidBodyStateOf<T>,
        z: &Self::State,
        r: &ReferenceSampleOf<T>,
    ) -> Result<ControlOutput<Self::State, T>, ControlError>;
    /// Advances the controller state over a hold interval `h` with the command of `output` held
    /// (sampled-data mode). The default is one explicit Euler step `z ⊕ h·dz`; controllers whose
    /// state is a chain of integrators override it with the exact update.
    fn advance_held(
        &self,
        z: &Self::State,
        output: &ControlOutput<Self::State, T>,
        h: T,
    ) -> Self::State {
        z.retract(&output.state_derivative, h)
    }
}

/// A shared reference to a controller is a controller (so several simulations can borrow one).
impl<T: Real, C: Controller<T> + ?Sized> Controller<T> for &C {
    type State = C::State;
    fn initial_state(
        &self,
        t: T,
        x: &RigidBodyStateOf<T>,
        r: &ReferenceSampleOf<T>,
    ) -> Self::State {
        (**self).initial_state(t, x, r)
    }
    fn reference_order(&self) -> ReferenceOrder {
        (**self).reference_order()
    }
    fn signed_singular_set(&self) -> Option<Singularity> {
        (**self).signed_singular_set()
    }
    fn integral_report(&self, z: &Self::State) -> Option<IntegralReport> {
        (**self).integral_report(z)
    }
    fn singularity_margin_meaning(&self) -> &'static str {
        (**self).singularity_margin_meaning()
    }
    fn evaluate(
        &self,
        t: T,
        x: &RigidBodyStateOf<T>,
        z: &Self::State,
        r: &ReferenceSampleOf<T>,
    ) -> Result<ControlOutput<Self::State, T>, ControlError> {
        (**self).evaluate(t, x, z, r)
    }
    fn advance_held(
        &self,
        z: &Self::State,
        output: &ControlOutput<Self::State, T>,
        h: T,
    ) -> Self::State {
        (**self).advance_held(z, output, h)
    }
}
