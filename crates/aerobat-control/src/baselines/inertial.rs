//! Inertial-frame quasi-static feedback linearization (Fritsch et al. 2012): the computation of
//! [`crate::QuasiStaticFeedback`] with the moving reference frame R_R replaced by the identity,
//! i.e. the error dynamics designed in world coordinates — 2nd order along world z, 4th order
//! along world x and y — and the thrust solved from the world z-row of the force balance, which
//! divides by R_zᶻ and is singular wherever the body thrust axis is horizontal.

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity,
};
use nalgebra::{Rotation3, Vector3};

use crate::gains::QuasiStaticGains;
use crate::inversion::{AttitudeError, check_finite};
use crate::quasi_static::{ErrorFrame, Nominal, QuasiStaticFeedback};
use crate::thresholds::{DEFAULT_ANTIPODAL_THRESHOLD, DEFAULT_FREE_FALL_THRESHOLD, Thresholds};

/// Default threshold of [`InertialQuasiStatic`] on |R_zᶻ|: 1e-2, the body thrust axis within
/// ≈ 0.57° of horizontal (the same angular distance as [`super::DEFAULT_GIMBAL_LOCK_THRESHOLD`]).
/// The thrust solve divides by R_zᶻ; on the built-in 2 g loop from zero error the moving-frame
/// threshold 1e-6 is never reached cleanly — rounding is amplified like 1/R_zᶻ and the command
/// diverges (torques beyond 10⁶ N·m, then non-finite) ≈ 1 ms past the horizontal instant —
/// while at 1e-2 the law stops with its typed error ≈ 2.8 ms before it, torques still nominal.
pub const DEFAULT_HORIZONTAL_THRESHOLD: f64 = 1e-2;

/// The world frame's angular velocity and its derivatives: zero.
const WORLD_OMEGA: [Vector3<f64>; 4] = [Vector3::new(0.0, 0.0, 0.0); 4];

/// The inertial-frame quasi-static feedback.
///
/// Each evaluation, with d = r − r_R in world coordinates:
/// 1. d̈ᶻ = −λ_{z,1}ḋᶻ − λ_{z,0}dᶻ; the force balance r̈_R − g + d̈ = R e₃ ξ₁ gives
///    ξ₁ = (r̈_Rᶻ − gᶻ + d̈ᶻ)/R_zᶻ from its z-row and d̈ˣ, d̈ʸ from its x, y rows;
/// 2. its derivative r_R⁽³⁾ + d⁽³⁾ = R[(ω × e₃)ξ₁ + e₃ξ₂] gives ξ₂ and d⁽³⁾ˣʸ;
/// 3. d⁽⁴⁾ˣʸ = −Σλ_{o,i}d⁽ⁱ⁾ˣʸ (4th order), d⁽⁴⁾ᶻ from the z dynamics differentiated twice;
///    the commanded r⁽⁴⁾ = r_R⁽⁴⁾ + d⁽⁴⁾ and the torsion feedback δ̈ = −λ_{δ,1}δ̇ − λ_{δ,0}δ on
///    the twist δ of D = R_Rᵀ R (kept from §4.2 so that the heading is regulated as in the
///    moving-frame laws) are inverted into ω̇ ([`crate::invert`]);
/// 4. f = mξ₁, τ = Θω̇ + ω × Θω.
///
/// The gains are a [`QuasiStaticGains`] read in world axes: `along` = world z, `lateral` =
/// world x, y. Singular where |R_zᶻ| ≤ the orthogonal threshold of [`Thresholds`] (default
/// [`DEFAULT_HORIZONTAL_THRESHOLD`] = 1e-2; margin R_zᶻ,
/// [`Singularity::HorizontalThrust`]: the body thrust axis horizontal — inside the flight
/// envelope, e.g. 120° round a 2 g vertical loop), where the solved |ξ₁| ≤ the free-fall
/// threshold (margin ξ₁) and, through the torsion feedback, where 1 + D_zᶻ ≤ the antipodal
/// threshold (margin 1 + D_zᶻ). Beyond R_zᶻ < 0 the solved thrust is negative and applied as
/// computed.
///
/// Diagnostics: α, δ and D_zᶻ of D = R_Rᵀ R, `free_fall_margin` = ξ₁, `singularity_margin` =
/// R_zᶻ, d̄ = R_Rᵀ d.
///
/// # Example
/// ```
/// use aerobat_control::InertialQuasiStatic;
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = InertialQuasiStatic::with_default_gains(params);
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// // 0.1 m below the reference: d̈ᶻ = λ_{z,0}·0.1 = 0.225 m/s² more.
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &(), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.225), epsilon = 1e-12);
/// assert_relative_eq!(out.diagnostics.singularity_margin, 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertialQuasiStatic {
    law: QuasiStaticFeedback,
}

impl InertialQuasiStatic {
    /// The inertial-frame law for the model `params` (the controller's own (m, Θ)) with `gains`
    /// (in world axes) and the thresholds [`crate::DEFAULT_FREE_FALL_THRESHOLD`],
    /// [`crate::DEFAULT_ANTIPODAL_THRESHOLD`] and [`DEFAULT_HORIZONTAL_THRESHOLD`] (on |R_zᶻ|).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{InertialQuasiStatic, Pole, QuasiStaticGains};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let gains = QuasiStaticGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::Real(-1.0); 4], &[Pole::Real(-1.5); 2])?;
    /// let law = InertialQuasiStatic::new(params, gains);
    /// assert_eq!(law.gains().along().coefficients(), &[4.0, 4.0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: QuasiStaticGains) -> Self {
        let thresholds = Thresholds::new(
            DEFAULT_FREE_FALL_THRESHOLD,
            DEFAULT_ANTIPODAL_THRESHOLD,
            DEFAULT_HORIZONTAL_THRESHOLD,
        )
        .expect("the default thresholds are finite and non-negative");
        Self {
            law: QuasiStaticFeedback::new(params, gains).with_thresholds(thresholds),
        }
    }

    /// The inertial-frame law with [`QuasiStaticGains::default`] (every pole at −1.5 rad/s).
    #[must_use]
    pub fn with_default_gains(params: RigidBodyParams) -> Self {
        Self::new(params, QuasiStaticGains::default())
    }

    /// The same law with other singularity thresholds (`orthogonal` is applied to |R_zᶻ|).
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{InertialQuasiStatic, Thresholds};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = InertialQuasiStatic::with_default_gains(params)
    ///     .with_thresholds(Thresholds::new(0.5, 1e-3, 1e-2)?);
    /// assert_eq!(law.thresholds().orthogonal(), 1e-2);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_thresholds(mut self, thresholds: Thresholds) -> Self {
        self.law = self.law.with_thresholds(thresholds);
        self
    }

    /// The controller's model of the vehicle.
    #[must_use]
    pub fn params(&self) -> &RigidBodyParams {
        self.law.params()
    }

    /// The gains in use (world axes).
    #[must_use]
    pub fn gains(&self) -> &QuasiStaticGains {
        self.law.gains()
    }

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &Thresholds {
        self.law.thresholds()
    }
}

impl Controller for InertialQuasiStatic {
    type State = ();

    fn singularity_margin_meaning(&self) -> &'static str {
        "R_zz (0 = thrust axis horizontal)"
    }

    /// r_R⁽⁴⁾ and ω̄_R, ω̄̇_R (the twist feedback's inversion): [`ReferenceOrder::Snap`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Snap
    }

    /// The singularity margin R_zᶻ changes sign where the thrust axis passes the horizontal.
    fn signed_singular_set(&self) -> Option<Singularity> {
        Some(Singularity::HorizontalThrust)
    }

    fn initial_state(&self, _t: f64, _x: &RigidBodyState, _r: &ReferenceSample) {}

    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        _z: &(),
        r: &ReferenceSample,
    ) -> Result<ControlOutput<()>, ControlError> {
        check_finite(x, &[], r)?;
        let attitude = AttitudeError::new(x, r, self.law.thresholds().antipodal())?;
        let identity = Rotation3::identity();
        let frame = ErrorFrame {
            frame_from_world: identity,
            world_from_frame: &identity,
            omega: &WORLD_OMEGA,
            frame_from_body: &x.world_from_body,
            thrust_axis: x.thrust_axis_world(),
            thrust_solve: Singularity::HorizontalThrust,
        };
        let s = self
            .law
            .solve_in_frame(x, r, &attitude, &frame, &Nominal(&self.law))?;
        let diagnostics = Diagnostics {
            tilt_angle: attitude.tilt_angle(),
            twist_angle: s.twist,
            thrust_axis_alignment: attitude.thrust_axis_alignment(),
            free_fall_margin: s.xi1,
            singularity_margin: s.thrust_axis_z,
            position_error_reference: r.world_from_reference.inverse() * s.position_error_frame,
        };
        if !super::diagnostics_finite(&diagnostics) {
            return Err(ControlError::NonFinite {
                what: "position error",
            });
        }
        Ok(ControlOutput {
            wrench: s.wrench,
            state_derivative: (),
            diagnostics,
        })
    }
}
