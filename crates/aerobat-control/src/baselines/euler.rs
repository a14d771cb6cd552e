//! A ZYX Euler-angle cascade of the common PD kind: a position PD loop with acceleration
//! feedforward gives the desired force, the desired roll and pitch follow from it and the
//! reference's yaw, and an Euler-angle PD attitude loop is converted to body torques through the
//! Euler kinematic matrix E(φ, θ) (ω = E·η̇), which is singular at pitch ±90° (gimbal lock).

use core::f64::consts::{PI, TAU};

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity, Wrench,
};
use nalgebra::Vector3;

use super::{
    BaselineThresholds, attitude_diagnostics, default_attitude_gains, default_translational_gains,
    desired_force, desired_force_jet, diagnostics_finite, normalized, reference_heading,
};
use crate::error::ControlDesignError;
use crate::gains::{Pole, ScalarGains};
use crate::inversion::{check_finite, torque_for};
#[cfg(not(feature = "std"))]
use nalgebra::{ComplexField as _, RealField as _};

/// Gains of [`EulerCascade`]:
/// - translation `position()` = [k_p, k_d] (s⁻², s⁻¹): a_d = r̈_R − k_p e − k_d ė, so near
///   hover ë + k_d ė + k_p e = 0;
/// - attitude `attitude()` = [k_η, k_η̇] (s⁻², s⁻¹), the same for roll, pitch and yaw:
///   η̈ = η̈_d − k_η(η − η_d) − k_η̇(η̇ − η̇_d) for the ZYX angles η = (φ, θ, ψ).
///
/// The default is a double pole at −1.5 rad/s for the translation (k_p = 2.25, k_d = 3) and at
/// [`super::DEFAULT_ATTITUDE_POLE`] = −15 rad/s for the attitude (k_η = 225, k_η̇ = 30), the
/// same bandwidths as [`crate::LeeGains::default`].
///
/// # Example
/// ```
/// use aerobat_control::{EulerGains, Pole};
/// use approx::assert_relative_eq;
/// let g = EulerGains::from_poles(&[Pole::Real(-1.0), Pole::Real(-2.0)], &[Pole::Real(-10.0); 2])?;
/// assert_relative_eq!(g.position().coefficients()[1], 3.0);
/// assert_relative_eq!(g.attitude().coefficients()[0], 100.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerGains {
    position: ScalarGains<2>,
    attitude: ScalarGains<2>,
}

impl EulerGains {
    /// Gains from already designed parts: [k_p, k_d] and [k_η, k_η̇].
    #[must_use]
    pub fn new(position: ScalarGains<2>, attitude: ScalarGains<2>) -> Self {
        Self { position, attitude }
    }

    /// Two poles for the translational loop and two for each Euler angle.
    pub fn from_poles(position: &[Pole], attitude: &[Pole]) -> Result<Self, ControlDesignError> {
        Ok(Self {
            position: ScalarGains::design("Euler translation", position)?,
            attitude: ScalarGains::design("Euler attitude", attitude)?,
        })
    }

    /// [k_p, k_d], s⁻² and s⁻¹.
    #[must_use]
    pub fn position(&self) -> &ScalarGains<2> {
        &self.position
    }

    /// [k_η, k_η̇], s⁻² and s⁻¹.
    #[must_use]
    pub fn attitude(&self) -> &ScalarGains<2> {
        &self.attitude
    }
}

impl Default for EulerGains {
    /// Double poles at −1.5 rad/s (translation) and −15 rad/s (attitude).
    fn default() -> Self {
        Self::new(default_translational_gains(), default_attitude_gains())
    }
}

/// The feedforward of the desired Euler rates in [`EulerCascade`]'s attitude loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EulerFeedforward {
    /// η̇_d = η̈_d = 0: the common PD cascade. The attitude lags a moving target by about
    /// k_η̇/k_η = 2/15 s with the default gains.
    #[default]
    Zero,
    /// The exact η̇_d, η̈_d of the desired angles along the closed loop (from the jets of the
    /// desired force and of the reference heading). Regular only where the reference yaw is
    /// (reference cos(pitch) above the heading threshold, [`Singularity::HeadingUndefined`])
    /// and where cos φ_d is above the gimbal-lock threshold ([`Singularity::GimbalLock`],
    /// margin cos φ_d).
    Exact,
}

/// The desired Euler angles of one evaluation with their rates and accelerations
/// ([`EulerCascade::target`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTarget {
    /// (φ_d, θ_d, ψ_d), rad.
    pub angles: Vector3<f64>,
    /// Their rates (0 for [`EulerFeedforward::Zero`]), rad/s.
    pub rates: Vector3<f64>,
    /// Their accelerations (0 for [`EulerFeedforward::Zero`]), rad/s².
    pub accelerations: Vector3<f64>,
    /// A = F/m, world coordinates, m/s².
    pub force: Vector3<f64>,
    /// ‖A‖, m/s².
    pub force_norm: f64,
}

/// `angle` wrapped from (−2π, 2π] into (−π, π].
#[inline]
fn wrap(angle: f64) -> f64 {
    if angle > PI {
        angle - TAU
    } else if angle <= -PI {
        angle + TAU
    } else {
        angle
    }
}

/// The ZYX Euler-angle cascade.
///
/// Each evaluation, with R = Rz(ψ)Ry(θ)Rx(φ) and e = r − r_R:
/// 1. A = a_d − g with a_d = r̈_R − k_p e − k_d ė; thrust f = m A·R e₃;
/// 2. ψ_d = the ZYX yaw of R_R, atan2(R_R,₁₀, R_R,₀₀); with n = A/‖A‖,
///    φ_d = asin(nˣ sin ψ_d − nʸ cos ψ_d), θ_d = atan2(nˣ cos ψ_d + nʸ sin ψ_d, nᶻ);
/// 3. the current angles from R, η̇ = E(φ, θ)⁻¹ω (dividing by cos θ), and
///    η̈ = η̈_d − k_η(η − η_d) − k_η̇(η̇ − η̇_d) (angle errors wrapped into (−π, π]; the
///    desired rates per [`EulerFeedforward`]);
/// 4. ω̇ = E η̈ + Ė η̇ and τ = Θω̇ + ω × Θω with the controller's own model (m, Θ).
///
/// E(φ, θ) = [[1, 0, −sθ], [0, cφ, sφcθ], [0, −sφ, cφcθ]] is singular at cos θ = 0: the law
/// fails with [`Singularity::GimbalLock`], margin cos θ ≥ 0 of the current attitude, when
/// cos θ ≤ the gimbal-lock threshold of [`BaselineThresholds`] (default 1e-2, see
/// [`super::DEFAULT_GIMBAL_LOCK_THRESHOLD`]), and with [`Singularity::FreeFall`], margin ‖A‖,
/// when ‖A‖ ≤ the free-fall threshold. Desired pitches beyond ±90° (an inverted desired
/// force) cannot be reached by the current ZYX pitch ∈ [−90°, 90°]: the cascade is driven into
/// gimbal lock there.
///
/// Diagnostics: α, δ and D_zᶻ of D = R_Rᵀ R (δ = 0 where undefined), `free_fall_margin` =
/// ‖A‖ = ‖F‖/m, `singularity_margin` = cos θ, d̄ = R_Rᵀ e.
///
/// # Example
/// ```
/// use aerobat_control::EulerCascade;
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = EulerCascade::with_default_gains(params);
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// // 0.1 m below the reference: k_p·0.1 = 0.225 m/s² more, no torque.
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &(), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.225), epsilon = 1e-12);
/// assert_relative_eq!(out.wrench.torque_body.norm(), 0.0, epsilon = 1e-12);
/// assert_relative_eq!(out.diagnostics.singularity_margin, 1.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerCascade {
    params: RigidBodyParams,
    gains: EulerGains,
    feedforward: EulerFeedforward,
    thresholds: BaselineThresholds,
}

impl EulerCascade {
    /// The cascade for the model `params` (the controller's own (m, Θ)) with `gains`,
    /// [`EulerFeedforward::Zero`] and default [`BaselineThresholds`].
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{EulerCascade, EulerGains, Pole};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let gains = EulerGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::Real(-20.0); 2])?;
    /// let law = EulerCascade::new(params, gains);
    /// assert_eq!(law.gains().attitude().coefficients(), &[400.0, 40.0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: EulerGains) -> Self {
        Self {
            params,
            gains,
            feedforward: EulerFeedforward::Zero,
            thresholds: BaselineThresholds::default(),
        }
    }

    /// The cascade with [`EulerGains::default`] (what the CLI builds from a vehicle model).
    #[must_use]
    pub fn with_default_gains(params: RigidBodyParams) -> Self {
        Self::new(params, EulerGains::default())
    }

    /// The same cascade with another feedforward of the desired Euler rates.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{EulerCascade, EulerFeedforward};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = EulerCascade::with_default_gains(params).with_feedforward(EulerFeedforward::Exact);
    /// assert_eq!(law.feedforward(), EulerFeedforward::Exact);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_feedforward(mut self, feedforward: EulerFeedforward) -> Self {
        self.feedforward = feedforward;
        self
    }

    /// The same cascade with other singularity thresholds.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{BaselineThresholds, EulerCascade};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = EulerCascade::with_default_gains(params)
    ///     .with_thresholds(BaselineThresholds::new(0.1, 1e-3, 0.05)?);
    /// assert_eq!(law.thresholds().gimbal_lock(), 0.05);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_thresholds(mut self, thresholds: BaselineThresholds) -> Self {
        self.thresholds = thresholds;
        self
    }

    /// The controller's model of the vehicle.
    #[must_use]
    pub fn params(&self) -> &RigidBodyParams {
        &self.params
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &EulerGains {
        &self.gains
    }

    /// The feedforward of the desired Euler rates.
    #[must_use]
    pub fn feedforward(&self) -> EulerFeedforward {
        self.feedforward
    }

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &BaselineThresholds {
        &self.thresholds
    }

    /// The desired ZYX angles (φ_d, θ_d, ψ_d) and, per the feedforward mode, their first two
    /// derivatives (rad, rad/s, rad/s²), with the desired specific force: what
    /// [`Controller::evaluate`](aerobat_core::Controller::evaluate) tracks, for tests that
    /// check the jets against finite differences.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{EulerCascade, EulerFeedforward};
    /// use aerobat_core::{ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
    /// use nalgebra::Vector3;
    /// let law = EulerCascade::with_default_gains(RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?)
    ///     .with_feedforward(EulerFeedforward::Exact);
    /// let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity());
    /// let target = law.target(&RigidBodyState::at_rest(*r.position()), &r)?;
    /// // On a hover reference: level, at the reference yaw, at rest.
    /// assert!((target.angles - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-15);
    /// assert_eq!(target.rates, Vector3::zeros());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn target(
        &self,
        x: &RigidBodyState,
        r: &ReferenceSample,
    ) -> Result<EulerTarget, ControlError> {
        let non_finite = ControlError::NonFinite {
            what: "desired force",
        };
        let free_fall = |norm: f64| ControlError::Singular {
            singularity: Singularity::FreeFall,
            margin: norm,
        };
        match self.feedforward {
            EulerFeedforward::Zero => {
                let force = desired_force(self.gains.position(), x, r);
                let norm = force.norm();
                if !norm.is_finite() {
                    return Err(non_finite);
                }
                if !(norm > self.thresholds.free_fall()) {
                    return Err(free_fall(norm));
                }
                let rr = r.world_from_reference.matrix();
                let yaw = f64::atan2(rr[(1, 0)], rr[(0, 0)]);
                let (s_psi, c_psi) = yaw.sin_cos();
                let n = force / norm;
                let s = n.x * s_psi - n.y * c_psi;
                let p = n.x * c_psi + n.y * s_psi;
                Ok(EulerTarget {
                    angles: Vector3::new(f64::atan2(s, p.hypot(n.z)), f64::atan2(p, n.z), yaw),
                    rates: Vector3::zeros(),
                    accelerations: Vector3::zeros(),
                    force,
                    force_norm: norm,
                })
            }
            EulerFeedforward::Exact => {
                let jet = desired_force_jet(self.gains.position(), x, r);
                let norm = jet[0].norm();
                if !norm.is_finite() {
                    return Err(non_finite);
                }
                if !(norm > self.thresholds.free_fall()) {
                    return Err(free_fall(norm));
                }
                let n = normalized(&jet, norm);
                // ψ_d = atan2(ē_xʸ, ē_xˣ) and its derivatives; ρ = cos(reference pitch).
                let b = reference_heading(r);
                let rho2 = b[0].x * b[0].x + b[0].y * b[0].y;
                let rho = rho2.sqrt();
                if !(rho > self.thresholds.heading()) {
                    return Err(ControlError::Singular {
                        singularity: Singularity::HeadingUndefined,
                        margin: rho,
                    });
                }
                let yaw = f64::atan2(b[0].y, b[0].x);
                let yaw_rate = (b[0].x * b[1].y - b[0].y * b[1].x) / rho2;
                let rho2_dot = 2.0 * (b[0].x * b[1].x + b[0].y * b[1].y);
                let yaw_acc = ((b[0].x * b[2].y - b[0].y * b[2].x) - yaw_rate * rho2_dot) / rho2;
                // h = (sψ, −cψ, 0), c = (cψ, sψ, 0): ḣ = ψ̇c, ċ = −ψ̇h.
                let (s_psi, c_psi) = yaw.sin_cos();
                let h = Vector3::new(s_psi, -c_psi, 0.0);
                let c = Vector3::new(c_psi, s_psi, 0.0);
                let h1 = c * yaw_rate;
                let c1 = -h * yaw_rate;
                let h2 = c * yaw_acc - h * (yaw_rate * yaw_rate);
                let c2 = -h * yaw_acc - c * (yaw_rate * yaw_rate);
                let s = [
                    n[0].dot(&h),
                    n[1].dot(&h) + n[0].dot(&h1),
                    n[2].dot(&h) + 2.0 * n[1].dot(&h1) + n[0].dot(&h2),
                ];
                let p = [
                    n[0].dot(&c),
                    n[1].dot(&c) + n[0].dot(&c1),
                    n[2].dot(&c) + 2.0 * n[1].dot(&c1) + n[0].dot(&c2),
                ];
                let q = [n[0].z, n[1].z, n[2].z];
                // cos φ_d = ‖(p, q)‖ since (h, c, e_z) is orthonormal and n a unit vector.
                let cos_roll = p[0].hypot(q[0]);
                if !(cos_roll > self.thresholds.gimbal_lock()) {
                    return Err(ControlError::Singular {
                        singularity: Singularity::GimbalLock,
                        margin: cos_roll,
                    });
                }
                let roll_rate = s[1] / cos_roll;
                let roll_acc = (s[2] + s[0] * roll_rate * roll_rate) / cos_roll;
                let den = cos_roll * cos_roll;
                let pitch_rate = (q[0] * p[1] - p[0] * q[1]) / den;
                let pitch_acc = (q[0] * p[2] - p[0] * q[2]) / den
                    - pitch_rate * 2.0 * (p[0] * p[1] + q[0] * q[1]) / den;
                Ok(EulerTarget {
                    angles: Vector3::new(f64::atan2(s[0], cos_roll), f64::atan2(p[0], q[0]), yaw),
                    rates: Vector3::new(roll_rate, pitch_rate, yaw_rate),
                    accelerations: Vector3::new(roll_acc, pitch_acc, yaw_acc),
                    force: jet[0],
                    force_norm: norm,
                })
            }
        }
    }
}

impl Controller for EulerCascade {
    type State = ();

    fn singularity_margin_meaning(&self) -> &'static str {
        "cos(pitch) (0 = gimbal lock)"
    }

    /// r_R⁽⁴⁾ (the force jet) and ω̄_R, ω̄̇_R (the heading jet): [`ReferenceOrder::Snap`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Snap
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
        let m = x.world_from_body.matrix();
        // ZYX angles of R: R₂₀ = −sin θ, (R₂₁, R₂₂) = cos θ (sin φ, cos φ).
        let cos_pitch = m[(2, 1)].hypot(m[(2, 2)]);
        if !(cos_pitch > self.thresholds.gimbal_lock()) {
            return Err(ControlError::Singular {
                singularity: Singularity::GimbalLock,
                margin: cos_pitch,
            });
        }
        let target = self.target(x, r)?;
        let roll = f64::atan2(m[(2, 1)], m[(2, 2)]);
        let pitch = f64::atan2(-m[(2, 0)], cos_pitch);
        let yaw = f64::atan2(m[(1, 0)], m[(0, 0)]);
        let (sr, cr) = roll.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let w = &x.omega_body;
        // η̇ = E⁻¹ω.
        let lateral = sr * w.y + cr * w.z;
        let rates = Vector3::new(w.x + lateral * sp / cp, cr * w.y - sr * w.z, lateral / cp);
        let error = Vector3::new(
            wrap(roll - target.angles.x),
            wrap(pitch - target.angles.y),
            wrap(yaw - target.angles.z),
        );
        let k = self.gains.attitude().coefficients();
        let acc = target.accelerations - error * k[0] - (rates - target.rates) * k[1];
        // ω̇ = E η̈ + Ė η̇.
        let (dr, dp, dy) = (rates.x, rates.y, rates.z);
        let angular_acceleration = Vector3::new(
            acc.x - sp * acc.z - cp * dp * dy,
            cr * acc.y + sr * cp * acc.z - sr * dr * dp + cr * cp * dr * dy - sr * sp * dp * dy,
            -sr * acc.y + cr * cp * acc.z - cr * dr * dp - sr * cp * dr * dy - cr * sp * dp * dy,
        );
        let specific_thrust = target.force.dot(&m.column(2).into_owned());
        let wrench = Wrench::new(
            self.params.mass() * specific_thrust,
            torque_for(&self.params, w, &angular_acceleration),
        );
        let (tilt, twist, alignment) = attitude_diagnostics(x, r);
        let diagnostics = Diagnostics {
            tilt_angle: tilt,
            twist_angle: twist,
            thrust_axis_alignment: alignment,
            free_fall_margin: target.force_norm,
            singularity_margin: cos_pitch,
            position_error_reference: r.world_from_reference.inverse()
                * (x.position_world - r.position_derivatives[0]),
        };
        if !(wrench.is_finite() && diagnostics_finite(&diagnostics)) {
            return Err(ControlError::NonFinite { what: "wrench" });
        }
        Ok(ControlOutput {
            wrench,
            state_derivative: (),
            diagnostics,
        })
    }
}
