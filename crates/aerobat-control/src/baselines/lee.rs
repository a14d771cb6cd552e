//! Lee, Leok & McClamroch (2010), geometric tracking control of a quadrotor on SE(3), the
//! de-facto standard of open-source stacks: the desired force F_d from a PD loop with
//! feedforward, the desired attitude R_d from b₃d = F_d/‖F_d‖ and a heading direction (or the
//! full reference attitude R_R), and the attitude error e_R = ½ vee(R_dᵀR − RᵀR_d) with the
//! *exact* ω_d and ω̇_d of R_d along the closed loop (most public implementations drop them).

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity, Wrench,
};
use aerobat_so3::vee;
use nalgebra::{Matrix3, Rotation3, Vector3};

use super::{
    BaselineThresholds, attitude_diagnostics, cross, default_attitude_gains,
    default_translational_gains, desired_force, desired_force_jet_with_integral,
    diagnostics_finite, normalized, reference_heading,
};
use crate::error::ControlDesignError;
use crate::gains::{Pole, ScalarGains};
use crate::inversion::{check_finite, torque_for};

/// Gains of [`LeeController`], mass- and inertia-normalized so that the loops have the poles
/// they were designed from:
/// - translation `position()` = [k_x, k_v] (s⁻², s⁻¹): F_d = m(r̈_R − g − k_x e_x − k_v e_v),
///   so near hover ë + k_v ė + k_x e = 0 (Lee's k_x, k_v in N/m, N·s/m are m·k_x, m·k_v);
/// - attitude `attitude()` = [k_R, k_ω] (s⁻², s⁻¹): the torque feedback is Θ(−k_R e_R − k_ω e_ω),
///   so ė_ω = −k_R e_R − k_ω e_ω exactly (Lee's K_R, K_Ω are Θk_R, Θk_ω).
///
/// The default is a double pole at −1.5 rad/s for the translation (k_x = 2.25, k_v = 3, the
/// moving-frame defaults' pole) and at [`super::DEFAULT_ATTITUDE_POLE`] = −15 rad/s for the
/// attitude (k_R = 225, k_ω = 30).
///
/// # Example
/// ```
/// use aerobat_control::{LeeGains, Pole};
/// use approx::assert_relative_eq;
/// let g = LeeGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::ConjugatePair { re: -10.0, im: 5.0 }])?;
/// assert_relative_eq!(g.position().coefficients()[0], 4.0); // k_x
/// assert_relative_eq!(g.attitude().coefficients()[1], 20.0); // k_ω
/// assert_relative_eq!(LeeGains::default().attitude().coefficients()[0], 225.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeeGains {
    position: ScalarGains<2>,
    attitude: ScalarGains<2>,
}

impl LeeGains {
    /// Gains from already designed parts: [k_x, k_v] and [k_R, k_ω].
    #[must_use]
    pub fn new(position: ScalarGains<2>, attitude: ScalarGains<2>) -> Self {
        Self { position, attitude }
    }

    /// Two poles for the translational loop and two for the attitude loop.
    pub fn from_poles(position: &[Pole], attitude: &[Pole]) -> Result<Self, ControlDesignError> {
        Ok(Self {
            position: ScalarGains::design("Lee translation", position)?,
            attitude: ScalarGains::design("Lee attitude", attitude)?,
        })
    }

    /// [k_x, k_v], s⁻² and s⁻¹.
    #[must_use]
    pub fn position(&self) -> &ScalarGains<2> {
        &self.position
    }

    /// [k_R, k_ω], s⁻² and s⁻¹.
    #[must_use]
    pub fn attitude(&self) -> &ScalarGains<2> {
        &self.attitude
    }
}

impl Default for LeeGains {
    /// Double poles at −1.5 rad/s (translation) and −15 rad/s (attitude).
    fn default() -> Self {
        Self::new(default_translational_gains(), default_attitude_gains())
    }
}

/// Where [`LeeController`] takes its desired attitude from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LeeAttitude {
    /// R_d = [b₁d, b₂d, b₃d] with b₃d = F_d/‖F_d‖ and the heading b₁ = ē_x (the reference's
    /// first axis, so the heading comes from the same heading strategy as the reference):
    /// b₂d = (b₃d × b₁)/‖b₃d × b₁‖, b₁d = b₂d × b₃d; ω_d and ω̇_d by differentiating this
    /// construction exactly along the closed loop.
    #[default]
    Reference,
    /// R_d = R_R, ω_d = ω̄_R, ω̇_d = ω̄̇_R (the thrust is still f = F_d·R e₃).
    FullReference,
}

/// The desired attitude of one [`LeeController`] evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeeDesired {
    /// R_d: desired body coordinates → world coordinates.
    pub world_from_desired: Rotation3<f64>,
    /// ω_d = vee(R_dᵀṘ_d), desired body coordinates, rad/s.
    pub omega_desired: Vector3<f64>,
    /// ω̇_d = vee(R_dᵀR̈_d − hat(ω_d)²), desired body coordinates, rad/s².
    pub omega_desired_dot: Vector3<f64>,
    /// F_d/m, world coordinates, m/s².
    pub specific_force_world: Vector3<f64>,
    /// ‖b₃d × b₁‖ of the heading construction (1 for [`LeeAttitude::FullReference`], which has
    /// none).
    pub heading_margin: f64,
}

/// The geometric tracking controller of Lee, Leok & McClamroch (2010).
///
/// Each evaluation, with e_x = r − r_R, e_v = v − ṙ_R, g the reference's `gravity_world`:
/// 1. F_d = m(−k_x e_x − k_v e_v + r̈_R − g); f = F_d·R e₃;
/// 2. R_d, ω_d, ω̇_d per [`LeeAttitude`]; for [`LeeAttitude::Reference`] the jets of F_d come
///    from Ḟ_d = m(−k_x e_v − k_v ė_v + r_R⁽³⁾), ė_v = g + R e₃ f/m − r̈_R and
///    F̈_d = m(−k_x ė_v − k_v ë_v + r_R⁽⁴⁾), ë_v = R(ω × e₃)f/m + R e₃ ḟ/m − r_R⁽³⁾,
///    ḟ = Ḟ_d·R e₃ + F_d·R(ω × e₃), all algebraic in the state;
/// 3. e_R = ½ vee(R_dᵀR − RᵀR_d), e_ω = ω − RᵀR_d ω_d and
///    τ = Θ(−k_R e_R − k_ω e_ω) + ω × Θω − Θ(hat(ω)RᵀR_d ω_d − RᵀR_d ω̇_d),
///    so that ė_ω = −k_R e_R − k_ω e_ω exactly with the controller's own model (m, Θ).
///
/// Singular (reference mode only) where ‖F_d‖/m ≤ the free-fall threshold (margin ‖F_d‖/m)
/// and where ‖b₃d × b₁‖ ≤ the heading threshold (margin ‖b₃d × b₁‖,
/// [`Singularity::HeadingUndefined`]). e_R vanishes at a 180° attitude error (a critical point
/// of Lee's error function, not a singularity): the law is regular there but slow to leave it.
/// The thrust f = F_d·R e₃ is negative when the body is tilted more than 90° from F_d; it is
/// applied as computed.
///
/// Diagnostics: α, δ and D_zᶻ of D = R_Rᵀ R (δ = 0 where undefined), `free_fall_margin` =
/// ‖F_d‖/m, `singularity_margin` = ‖b₃d × b₁‖ (1 in full-reference mode), d̄ = R_Rᵀ e_x.
///
/// # Example
/// ```
/// use aerobat_control::LeeController;
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = LeeController::with_default_gains(params);
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// // 0.1 m below the reference: k_x·0.1 = 0.225 m/s² more.
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &(), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.225), epsilon = 1e-12);
/// assert_relative_eq!(out.wrench.torque_body.norm(), 0.0, epsilon = 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeeController {
    params: RigidBodyParams,
    gains: LeeGains,
    attitude: LeeAttitude,
    thresholds: BaselineThresholds,
}

impl LeeController {
    /// Lee's controller for the model `params` (the controller's own (m, Θ)) with `gains`,
    /// [`LeeAttitude::Reference`] and default [`BaselineThresholds`].
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{LeeController, LeeGains, Pole};
    /// use aerobat_core::RigidBodyParams;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let gains = LeeGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::Real(-20.0); 2])?;
    /// let law = LeeController::new(params, gains);
    /// assert_eq!(law.gains().position().coefficients(), &[4.0, 4.0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: LeeGains) -> Self {
        Self {
            params,
            gains,
            attitude: LeeAttitude::Reference,
            thresholds: BaselineThresholds::default(),
        }
    }

    /// Lee's controller with [`LeeGains::default`] (what the CLI builds from a vehicle model).
    #[must_use]
    pub fn with_default_gains(params: RigidBodyParams) -> Self {
        Self::new(params, LeeGains::default())
    }

    /// The same law with another source of the desired attitude.
    ///
    /// # Example
    /// ```
    /// use aerobat_control::{LeeAttitude, LeeController};
    /// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = LeeController::with_default_gains(params).with_attitude(LeeAttitude::FullReference);
    /// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.3, standard_gravity());
    /// let d = law.desired(&RigidBodyState::at_rest(Vector3::zeros()), &r)?;
    /// assert_relative_eq!(d.world_from_desired, r.world_from_reference);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_attitude(mut self, attitude: LeeAttitude) -> Self {
        self.attitude = attitude;
        self
    }

    /// The same law with other singularity thresholds.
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
    pub fn gains(&self) -> &LeeGains {
        &self.gains
    }

    /// The source of the desired attitude.
    #[must_use]
    pub fn attitude(&self) -> LeeAttitude {
        self.attitude
    }

    /// The singularity thresholds in use.
    #[must_use]
    pub fn thresholds(&self) -> &BaselineThresholds {
        &self.thresholds
    }

    /// The desired attitude R_d with its exact ω_d and ω̇_d, and F_d/m, for state `x` against
    /// `r` (step 1–2 of the law). Fails like [`Controller::evaluate`].
    ///
    /// # Example
    /// ```
    /// use aerobat_control::LeeController;
    /// use aerobat_core::{ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let law = LeeController::with_default_gains(params);
    /// // On a yawed hover reference with no error, R_d = R_R and ω_d = 0.
    /// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.7, standard_gravity());
    /// let mut x = RigidBodyState::at_rest(Vector3::zeros());
    /// x.world_from_body = r.world_from_reference;
    /// let d = law.desired(&x, &r)?;
    /// assert_relative_eq!(d.world_from_desired, r.world_from_reference, epsilon = 1e-15);
    /// assert_relative_eq!(d.omega_desired.norm(), 0.0, epsilon = 1e-15);
    /// assert_relative_eq!(d.heading_margin, 1.0, epsilon = 1e-15);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn desired(
        &self,
        x: &RigidBodyState,
        r: &ReferenceSample,
    ) -> Result<LeeDesired, ControlError> {
        check_finite(x, &[], r)?;
        self.desired_unchecked(x, r, None)
    }

    fn desired_unchecked(
        &self,
        x: &RigidBodyState,
        r: &ReferenceSample,
        integral: Option<(f64, &Vector3<f64>)>,
    ) -> Result<LeeDesired, ControlError> {
        let non_finite = ControlError::NonFinite {
            what: "desired force",
        };
        match self.attitude {
            LeeAttitude::FullReference => {
                let mut force = desired_force(self.gains.position(), x, r);
                if let Some((ki, q)) = integral {
                    force -= q * ki;
                }
                if !force.iter().all(|v| v.is_finite()) {
                    return Err(non_finite);
                }
                Ok(LeeDesired {
                    world_from_desired: r.world_from_reference,
                    omega_desired: r.omega_derivatives[0],
                    omega_desired_dot: r.omega_derivatives[1],
                    specific_force_world: force,
                    heading_margin: 1.0,
                })
            }
            LeeAttitude::Reference => {
                let jet = desired_force_jet_with_integral(self.gains.position(), integral, x, r);
                let norm = jet[0].norm();
                if !norm.is_finite() {
                    return Err(non_finite);
                }
                if !(norm > self.thresholds.free_fall()) {
                    return Err(ControlError::Singular {
                        singularity: Singularity::FreeFall,
                        margin: norm,
                    });
                }
                let b3 = normalized(&jet, norm);
                let c = cross(&b3, &reference_heading(r));
                let margin = c[0].norm();
                if !(margin > self.thresholds.heading()) {
                    return Err(ControlError::Singular {
                        singularity: Singularity::HeadingUndefined,
                        margin,
                    });
                }
                let b2 = normalized(&c, margin);
                let b1 = cross(&b2, &b3);
                // vee (the skew part) of R_dᵀR_d⁽ᵏ⁾, whose (i, j) entry is bᵢ·bⱼ⁽ᵏ⁾: six of
                // its nine entries.
                let skew_part = |k: usize| {
                    Vector3::new(
                        0.5 * (b3[0].dot(&b2[k]) - b2[0].dot(&b3[k])),
                        0.5 * (b1[0].dot(&b3[k]) - b3[0].dot(&b1[k])),
                        0.5 * (b2[0].dot(&b1[k]) - b1[0].dot(&b2[k])),
                    )
                };
                Ok(LeeDesired {
                    world_from_desired: Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
                        b1[0], b2[0], b3[0],
                    ])),
                    omega_desired: skew_part(1),
                    // R_dᵀR̈_d = hat(ω̇_d) + hat(ω_d)², whose second term is symmetric: vee
                    // (the skew part) drops it.
                    omega_desired_dot: skew_part(2),
                    specific_force_world: jet[0],
                    heading_margin: margin,
                })
            }
        }
    }
}

impl LeeController {
    /// Steps 1–3 (input checked finite), with the integral term `integral` = (k_i, q) when
    /// given.
    fn solve(
        &self,
        x: &RigidBodyState,
        r: &ReferenceSample,
        integral: Option<(f64, &Vector3<f64>)>,
    ) -> Result<(Wrench, Diagnostics), ControlError> {
        let desired = self.desired_unchecked(x, r, integral)?;
        let rot = &x.world_from_body;
        let w = &x.omega_body;
        let body_from_desired = rot.inverse() * desired.world_from_desired;
        // ½ vee(R_dᵀR − RᵀR_d) = vee(R_dᵀR), vee taking the skew part, and R_dᵀR is the
        // transpose of RᵀR_d, whose skew part is the negative.
        let e_r = -vee(body_from_desired.matrix());
        let omega_desired_body = body_from_desired * desired.omega_desired;
        let e_w = w - omega_desired_body;
        let k = self.gains.attitude().coefficients();
        let angular_acceleration = -(e_r * k[0]) - e_w * k[1] - w.cross(&omega_desired_body)
            + body_from_desired * desired.omega_desired_dot;
        let torque = torque_for(&self.params, w, &angular_acceleration);
        let specific_thrust = desired
            .specific_force_world
            .dot(&rot.matrix().column(2).into_owned());
        let wrench = Wrench::new(self.params.mass() * specific_thrust, torque);
        let (tilt, twist, alignment) = attitude_diagnostics(x, r);
        let diagnostics = Diagnostics {
            tilt_angle: tilt,
            twist_angle: twist,
            thrust_axis_alignment: alignment,
            free_fall_margin: desired.specific_force_world.norm(),
            singularity_margin: desired.heading_margin,
            position_error_reference: r.world_from_reference.inverse()
                * (x.position_world - r.position_derivatives[0]),
        };
        if !(wrench.is_finite() && diagnostics_finite(&diagnostics)) {
            return Err(ControlError::NonFinite { what: "wrench" });
        }
        Ok((wrench, diagnostics))
    }
}

impl Controller for LeeController {
    type State = ();

    fn singularity_margin_meaning(&self) -> &'static str {
        "‖b3d × b1‖ (0 = heading construction undefined)"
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
        let (wrench, diagnostics) = self.solve(x, r, None)?;
        Ok(ControlOutput {
            wrench,
            state_derivative: (),
            diagnostics,
        })
    }
}

/// Lee's controller with the integral term of Goodarzi, Lee & Lee (2015, "Geometric nonlinear
/// PID control of a quadrotor UAV on SE(3)") on the translation: q = ∫e_x is the controller
/// state and F_d = m(r̈_R − g − k_i q − k_x e_x − k_v e_v), so near hover
/// e⃛ + k_v ë + k_x ė + k_i e = 0 — the characteristic polynomial of 3 `translation` poles
/// (with 2 poles it is the plain law with a frozen q = 0). The attitude loop and the exact
/// ω_d, ω̇_d are [`LeeController`]'s, with the integral term in the force jet
/// (Ḟ_d gains −m k_i e_x, F̈_d gains −m k_i e_v). q stays within the [`crate::AntiWindup`]
/// bound a/k_i (the integral cancels at most an acceleration bias a) and is frozen while the
/// commanded thrust is outside its thrust range.
///
/// # Example
/// ```
/// use aerobat_control::{IntegralGains, IntegralLee, LeeGains, Pole};
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let translation = IntegralGains::from_poles(&[Pole::Real(-1.5); 3])?;
/// let law = IntegralLee::new(params, translation, *LeeGains::default().attitude());
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &Vector3::new(0.0, 0.0, -0.2), &r)?;
/// // (s + 1.5)³: k_i = 3.375, k_x = 6.75: 0.8·(9.81 + 6.75·0.1 + 3.375·0.2)
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.675 + 0.675), epsilon = 1e-12);
/// assert_relative_eq!(out.state_derivative.z, -0.1); // q̇ = e_x
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralLee {
    law: LeeController,
    translation: crate::IntegralGains<2, 3>,
    anti_windup: crate::AntiWindup,
    bound: f64,
}

impl IntegralLee {
    /// Lee's controller for the model `params` with 2 or 3 `translation` poles' gains and the
    /// attitude gains [k_R, k_ω], [`LeeAttitude::Reference`], default thresholds and
    /// [`crate::AntiWindup`].
    #[must_use]
    pub fn new(
        params: RigidBodyParams,
        translation: crate::IntegralGains<2, 3>,
        attitude: ScalarGains<2>,
    ) -> Self {
        let position = match translation {
            crate::IntegralGains::Plain(g) => g,
            crate::IntegralGains::Integral(_) => {
                let [kx, kv] = translation.feedback();
                ScalarGains::from_coefficients_unchecked([kx, kv])
            }
        };
        let anti_windup = crate::AntiWindup::default();
        Self {
            law: LeeController::new(params, LeeGains::new(position, attitude)),
            translation,
            anti_windup,
            bound: Self::bound_for(&translation, &anti_windup),
        }
    }

    fn bound_for(translation: &crate::IntegralGains<2, 3>, a: &crate::AntiWindup) -> f64 {
        if translation.has_integral() {
            translation.integral_bound(a.acceleration())
        } else {
            0.0
        }
    }

    /// The same law with another source of the desired attitude.
    #[must_use]
    pub fn with_attitude(mut self, attitude: LeeAttitude) -> Self {
        self.law = self.law.with_attitude(attitude);
        self
    }

    /// The same law with other anti-windup limits (its acceleration and thrust range apply).
    #[must_use]
    pub fn with_anti_windup(mut self, anti_windup: crate::AntiWindup) -> Self {
        self.anti_windup = anti_windup;
        self.bound = Self::bound_for(&self.translation, &anti_windup);
        self
    }

    /// The translation gains (k_i, k_x, k_v lowest first when integrating).
    #[must_use]
    pub fn translation(&self) -> &crate::IntegralGains<2, 3> {
        &self.translation
    }

    /// The plain law it extends (model, gains [k_x, k_v], attitude gains, thresholds).
    #[must_use]
    pub fn law(&self) -> &LeeController {
        &self.law
    }
}

impl Controller for IntegralLee {
    type State = Vector3<f64>;

    fn singularity_margin_meaning(&self) -> &'static str {
        self.law.singularity_margin_meaning()
    }

    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Snap
    }

    fn integral_report(&self, z: &Vector3<f64>) -> Option<aerobat_core::IntegralReport> {
        let b = self.bound;
        Some(aerobat_core::IntegralReport {
            position_integral: z.map(|v| v.clamp(-b, b)),
            twist_integral: 0.0,
            thrust_scale: 1.0,
            disturbance_world: Vector3::zeros(),
        })
    }

    /// q(0) = 0.
    fn initial_state(&self, _t: f64, _x: &RigidBodyState, _r: &ReferenceSample) -> Vector3<f64> {
        Vector3::zeros()
    }

    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        z: &Vector3<f64>,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<Vector3<f64>>, ControlError> {
        check_finite(x, z.as_slice(), r)?;
        let b = self.bound;
        let q = z.map(|v| v.clamp(-b, b));
        let ki = self.translation.integral();
        let (wrench, diagnostics) = self.law.solve(x, r, Some((ki, &q)))?;
        let e_x = x.position_world - r.position_derivatives[0];
        let run = b > 0.0 && self.anti_windup.integrates_at(wrench.thrust);
        let state_derivative = Vector3::from_fn(|i, _| {
            if run {
                crate::integral::bounded_rate(z[i], e_x[i], -b, b)
            } else {
                0.0
            }
        });
        Ok(ControlOutput {
            wrench,
            state_derivative,
            diagnostics,
        })
    }
}
