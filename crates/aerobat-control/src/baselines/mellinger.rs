//! Mellinger & Kumar (2011), "Minimum snap trajectory generation and control for quadrotors"
//! (ICRA), as the Crazyflie firmware flies it: a position PID with integral terms on the
//! position error, the desired thrust axis along the desired force, a yaw-based desired
//! attitude, the attitude error vee(R_dᵀR − RᵀR_d) (without Lee's ½), an integral on the
//! attitude error and body-rate damping — no ω̇_d feedforward and no gyroscopic compensation.

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity, Wrench,
};
use aerobat_so3::vee;
use nalgebra::{Matrix3, Rotation3, SVector, Vector3};

use super::{
    BaselineThresholds, attitude_diagnostics, default_attitude_gains, default_translational_gains,
    desired_force, diagnostics_finite,
};
use crate::error::ControlDesignError;
use crate::gains::{Pole, ScalarGains};
use crate::inversion::check_finite;
#[cfg(not(feature = "std"))]
use nalgebra::ComplexField as _;

/// The integral terms of [`MellingerController`], each per axis and as the firmware's ratio to
/// its proportional gain (so that they scale with poles chosen for another vehicle), with the
/// firmware's clamps on the integrals:
/// - position: k_I = `position_ratio` · k_x (s⁻¹ · s⁻² = s⁻³), |∫(r − r_R) dt| ≤ `position_limit`
///   (m·s); the Crazyflie's 0.05/0.4 = 0.125 s⁻¹ on x, y and 0.05/1.25 = 0.04 s⁻¹ on z, clamped
///   at 2 and 0.4 m·s;
/// - attitude: the ratio to k_R/2 (the gain the un-halved error sees), |∫−e_R dt| ≤
///   `attitude_limit` (s); the firmware's 0 on roll and pitch, 500/60000 s⁻¹ on yaw, clamped at 1
///   and 1500 s.
///
/// # Example
/// ```
/// use aerobat_control::MellingerIntegral;
/// let i = MellingerIntegral::default();
/// assert_eq!(i.position_ratio, [0.125, 0.125, 0.04]);
/// assert_eq!(MellingerIntegral::none().attitude_ratio, [0.0; 3]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MellingerIntegral {
    /// k_I/k_x per world axis, s⁻¹.
    pub position_ratio: [f64; 3],
    /// Clamp of ∫(r − r_R) dt per world axis, m·s.
    pub position_limit: [f64; 3],
    /// Integral gain over k_R/2 per body axis, s⁻¹.
    pub attitude_ratio: [f64; 3],
    /// Clamp of ∫−e_R dt per body axis, s.
    pub attitude_limit: [f64; 3],
}

impl MellingerIntegral {
    /// No integral action (a PD cascade).
    #[must_use]
    pub fn none() -> Self {
        Self {
            position_ratio: [0.0; 3],
            attitude_ratio: [0.0; 3],
            ..Self::default()
        }
    }
}

impl Default for MellingerIntegral {
    /// The Crazyflie firmware's ratios and clamps.
    fn default() -> Self {
        Self {
            position_ratio: [0.05 / 0.4, 0.05 / 0.4, 0.05 / 1.25],
            position_limit: [2.0, 2.0, 0.4],
            attitude_ratio: [0.0, 0.0, 500.0 / 60000.0],
            attitude_limit: [1.0, 1.0, 1500.0],
        }
    }
}

/// Gains of [`MellingerController`], mass- and inertia-normalized, designed from poles like
/// [`crate::LeeGains`]: translation [k_x, k_v] (s⁻², s⁻¹), so that near hover the PD part is
/// ë + k_v ė + k_x e = 0; attitude [k_R, k_ω] (s⁻², s⁻¹), applied as Θ(−(k_R/2) e_R − k_ω e_ω)
/// so that, linearized (e_R ≈ 2θ), θ̈ + k_ω θ̇ + k_R θ = 0. Defaults: double poles at −1.5 and
/// [`super::DEFAULT_ATTITUDE_POLE`] rad/s.
///
/// # Example
/// ```
/// use aerobat_control::{MellingerGains, Pole};
/// let g = MellingerGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::Real(-10.0); 2])?;
/// assert_eq!(g.position().coefficients(), &[4.0, 4.0]);
/// assert_eq!(g.attitude().coefficients(), &[100.0, 20.0]);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MellingerGains {
    position: ScalarGains<2>,
    attitude: ScalarGains<2>,
}

impl MellingerGains {
    /// Two poles for the translational loop and two for the attitude loop.
    pub fn from_poles(position: &[Pole], attitude: &[Pole]) -> Result<Self, ControlDesignError> {
        Ok(Self {
            position: ScalarGains::design("Mellinger translation", position)?,
            attitude: ScalarGains::design("Mellinger attitude", attitude)?,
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

impl Default for MellingerGains {
    fn default() -> Self {
        Self {
            position: default_translational_gains(),
            attitude: default_attitude_gains(),
        }
    }
}

/// The controller state of [`MellingerController`]: ∫(r − r_R) dt (world, m·s) in entries 0–2
/// and ∫−e_R dt (body, s) in entries 3–5.
pub type MellingerState = SVector<f64, 6>;

/// The attitude error of Mellinger & Kumar, e_R = vee(R_dᵀR − RᵀR_d) (no ½; 2 sin θ·u for
/// R = R_d·exp(θ hat(u))), body coordinates.
///
/// # Example
/// ```
/// use aerobat_control::mellinger_attitude_error;
/// use approx::assert_relative_eq;
/// use nalgebra::{Rotation3, Vector3};
/// let rd = Rotation3::from_euler_angles(0.1, -0.2, 0.3);
/// let r = rd * Rotation3::from_axis_angle(&Vector3::y_axis(), 0.4);
/// assert_relative_eq!(mellinger_attitude_error(&r, &rd), Vector3::y() * (2.0 * 0.4f64.sin()), epsilon = 1e-14);
/// ```
#[must_use]
pub fn mellinger_attitude_error(
    world_from_body: &Rotation3<f64>,
    world_from_desired: &Rotation3<f64>,
) -> Vector3<f64> {
    // R_dᵀR − RᵀR_d = 2·skew(R_dᵀR), and vee takes the skew part.
    vee(&((world_from_desired.inverse() * world_from_body).matrix() * 2.0))
}

/// Mellinger & Kumar's controller as the Crazyflie flies it (`controller_mellinger.c`), with
/// its gains designed from poles and normalized by the controller's model (m, Θ).
///
/// Each evaluation, with e = r − r_R, ė = v − ṙ_R, g the reference's `gravity_world`, and the
/// controller state z = (i_p, i_m) read clamped to the [`MellingerIntegral`] limits:
/// 1. A = F_des/m = r̈_R − g − k_x e − k_v ė − k_I ⊙ i_p; f = m A·R e₃;
/// 2. z_B,d = A/‖A‖; x_C = (cos ψ, sin ψ, 0) with ψ the yaw of R_R (atan2 of ē_x's horizontal
///    part); y_B,d = (z_B,d × x_C)/‖z_B,d × x_C‖; x_B,d = y_B,d × z_B,d;
/// 3. e_R = vee(R_dᵀR − RᵀR_d), e_ω = ω − ω̄_R (the firmware subtracts the setpoint rates
///    without transporting them between frames);
///    τ = Θ(−(k_R/2) e_R − k_ω e_ω + (k_R/2) c_I ⊙ i_m) (c_I the attitude ratios);
/// 4. ż = (e, −e_R), except that a component at its clamp does not integrate outwards.
///
/// Left out of the firmware: the thrust and torque clamps to PWM ranges (the plant's rotor
/// limits play that role), the reset of the integrals at zero thrust, and the extra
/// `kd_omega_rp` term on the finite difference of the roll and pitch rates, which in a
/// continuous-time law is a feedback of the angular acceleration itself (an algebraic loop:
/// it only rescales the inertia the torque sees).
///
/// Singular where ‖A‖ ≤ the free-fall threshold ([`Singularity::FreeFall`], margin ‖A‖) and
/// where ‖z_B,d × x_C‖ ≤ the heading threshold (the yaw construction: the desired thrust axis
/// horizontal along the heading, [`Singularity::HeadingUndefined`]). Diagnostics as
/// [`crate::LeeController`]'s, with `singularity_margin` = ‖z_B,d × x_C‖.
///
/// # Example
/// ```
/// use aerobat_control::MellingerController;
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::{SVector, Vector3};
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = MellingerController::with_default_gains(params);
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &SVector::zeros(), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.225), epsilon = 1e-12);
/// assert_relative_eq!(out.state_derivative[2], -0.1); // ∫e integrates e_z
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MellingerController {
    params: RigidBodyParams,
    gains: MellingerGains,
    integral: MellingerIntegral,
    thresholds: BaselineThresholds,
}

impl MellingerController {
    /// The controller for the model `params` with `gains`, the firmware's integral terms
    /// ([`MellingerIntegral::default`]) and default [`BaselineThresholds`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: MellingerGains) -> Self {
        Self {
            params,
            gains,
            integral: MellingerIntegral::default(),
            thresholds: BaselineThresholds::default(),
        }
    }

    /// The controller with [`MellingerGains::default`].
    #[must_use]
    pub fn with_default_gains(params: RigidBodyParams) -> Self {
        Self::new(params, MellingerGains::default())
    }

    /// The same law with other integral terms.
    #[must_use]
    pub fn with_integral(mut self, integral: MellingerIntegral) -> Self {
        self.integral = integral;
        self
    }

    /// The same law with other singularity thresholds.
    #[must_use]
    pub fn with_thresholds(mut self, thresholds: BaselineThresholds) -> Self {
        self.thresholds = thresholds;
        self
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &MellingerGains {
        &self.gains
    }

    /// The integral terms in use.
    #[must_use]
    pub fn integral(&self) -> &MellingerIntegral {
        &self.integral
    }

    /// The desired attitude R_d, the desired specific force A (world, m/s²) and the margin
    /// ‖z_B,d × x_C‖ of the yaw construction for state `x` and clamped position integral
    /// `integral_world` (steps 1–2).
    pub fn desired(
        &self,
        x: &RigidBodyState,
        integral_world: &Vector3<f64>,
        r: &ReferenceSample,
    ) -> Result<(Rotation3<f64>, Vector3<f64>, f64), ControlError> {
        let k_x = self.gains.position().coefficients()[0];
        let ratio = Vector3::from(self.integral.position_ratio);
        let force =
            desired_force(self.gains.position(), x, r) - integral_world.component_mul(&ratio) * k_x;
        let norm = force.norm();
        if !norm.is_finite() {
            return Err(ControlError::NonFinite {
                what: "desired force",
            });
        }
        if !(norm > self.thresholds.free_fall()) {
            return Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                margin: norm,
            });
        }
        let z_d = force / norm;
        let heading = r.world_from_reference.matrix().column(0).into_owned();
        let yaw = libm::atan2(heading.y, heading.x);
        let x_c = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        let y_raw = z_d.cross(&x_c);
        let margin = y_raw.norm();
        if !(margin > self.thresholds.heading()) {
            return Err(ControlError::Singular {
                singularity: Singularity::HeadingUndefined,
                margin,
            });
        }
        let y_d = y_raw / margin;
        let x_d = y_d.cross(&z_d);
        let world_from_desired =
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x_d, y_d, z_d]));
        Ok((world_from_desired, force, margin))
    }

    /// z clamped to the integral limits.
    fn clamped(&self, z: &MellingerState) -> (Vector3<f64>, Vector3<f64>) {
        let (p, m) = (&self.integral.position_limit, &self.integral.attitude_limit);
        (
            Vector3::new(
                z[0].clamp(-p[0], p[0]),
                z[1].clamp(-p[1], p[1]),
                z[2].clamp(-p[2], p[2]),
            ),
            Vector3::new(
                z[3].clamp(-m[0], m[0]),
                z[4].clamp(-m[1], m[1]),
                z[5].clamp(-m[2], m[2]),
            ),
        )
    }
}

/// `rate`, or 0 where `value` sits at its clamp ±`limit` and `rate` pushes it outwards.
fn clamped_rate(value: f64, rate: f64, limit: f64) -> f64 {
    if (value >= limit && rate > 0.0) || (value <= -limit && rate < 0.0) {
        0.0
    } else {
        rate
    }
}

impl Controller for MellingerController {
    type State = MellingerState;

    fn singularity_margin_meaning(&self) -> &'static str {
        "‖zBd × xC‖ (0 = yaw construction undefined)"
    }

    /// r̈_R and ω̄_R: [`ReferenceOrder::Snap`].
    fn reference_order(&self) -> ReferenceOrder {
        ReferenceOrder::Snap
    }

    /// The integrals start at zero (the firmware's reset).
    fn initial_state(&self, _t: f64, _x: &RigidBodyState, _r: &ReferenceSample) -> MellingerState {
        MellingerState::zeros()
    }

    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        z: &MellingerState,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<MellingerState>, ControlError> {
        check_finite(x, z.as_slice(), r)?;
        let (integral_position, integral_attitude) = self.clamped(z);
        let (world_from_desired, force, margin) = self.desired(x, &integral_position, r)?;
        let rot = &x.world_from_body;
        let e_r = mellinger_attitude_error(rot, &world_from_desired);
        let e_w = x.omega_body - r.omega_derivatives[0];
        let k = self.gains.attitude().coefficients();
        let half_k_r = 0.5 * k[0];
        let ratio = Vector3::from(self.integral.attitude_ratio);
        let angular_acceleration =
            -(e_r * half_k_r) - e_w * k[1] + integral_attitude.component_mul(&ratio) * half_k_r;
        let torque = self.params.inertia_times(&angular_acceleration);
        let thrust = self.params.mass() * force.dot(&rot.matrix().column(2).into_owned());
        let wrench = Wrench::new(thrust, torque);
        let e = x.position_world - r.position_derivatives[0];
        let (p, m) = (&self.integral.position_limit, &self.integral.attitude_limit);
        let mut state_derivative = MellingerState::zeros();
        for i in 0..3 {
            state_derivative[i] = clamped_rate(z[i], e[i], p[i]);
            state_derivative[3 + i] = clamped_rate(z[3 + i], -e_r[i], m[i]);
        }
        let (tilt, twist, alignment) = attitude_diagnostics(x, r);
        let diagnostics = Diagnostics {
            tilt_angle: tilt,
            twist_angle: twist,
            thrust_axis_alignment: alignment,
            free_fall_margin: force.norm(),
            singularity_margin: margin,
            position_error_reference: r.world_from_reference.inverse() * e,
        };
        if !(wrench.is_finite() && diagnostics_finite(&diagnostics)) {
            return Err(ControlError::NonFinite { what: "wrench" });
        }
        Ok(ControlOutput {
            wrench,
            state_derivative,
            diagnostics,
        })
    }

    /// One Euler step of the integrals, clamped (the firmware's update).
    fn advance_held(
        &self,
        z: &MellingerState,
        output: &ControlOutput<MellingerState>,
        h: f64,
    ) -> MellingerState {
        let stepped = z + output.state_derivative * h;
        let (p, m) = self.clamped(&stepped);
        MellingerState::from_iterator(p.iter().chain(m.iter()).copied())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use aerobat_core::standard_gravity;
    use aerobat_so3::exp;
    use approx::assert_relative_eq;

    fn params() -> RigidBodyParams {
        RigidBodyParams::diagonal(0.8, [0.005, 0.006, 0.009]).expect("valid params")
    }

    fn hover(yaw: f64) -> ReferenceSample {
        ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), yaw, standard_gravity())
    }

    /// e_R vanishes at R = R_d and equals the closed form 2 sin θ·u for R = R_d exp(θ hat(u)).
    #[test]
    fn attitude_error_is_zero_at_the_desired_attitude_and_matches_the_closed_form() {
        let rd = Rotation3::from_euler_angles(0.3, -0.7, 2.0);
        assert_relative_eq!(
            mellinger_attitude_error(&rd, &rd).norm(),
            0.0,
            epsilon = 1e-15
        );
        let u = Vector3::new(1.0, -2.0, 0.5).normalize();
        for theta in [1e-3, 0.4, 1.5, 3.0] {
            let r = rd * exp(&(u * theta));
            assert_relative_eq!(
                mellinger_attitude_error(&r, &rd),
                u * (2.0 * theta.sin()),
                epsilon = 1e-13
            );
        }
    }

    /// The derivative of e_R at R = R_d along exp(s hat(u)) is 2u (central differences): twice
    /// Lee's error, which is why the law applies k_R/2.
    #[test]
    fn attitude_error_derivative_at_zero_is_twice_the_axis() {
        let rd = Rotation3::from_euler_angles(-0.2, 0.1, 0.9);
        let h = 1e-6;
        for u in [Vector3::x(), Vector3::y(), Vector3::new(0.3, 0.4, -0.5)] {
            let plus = mellinger_attitude_error(&(rd * exp(&(u * h))), &rd);
            let minus = mellinger_attitude_error(&(rd * exp(&(u * -h))), &rd);
            assert_relative_eq!((plus - minus) / (2.0 * h), u * 2.0, epsilon = 1e-8);
        }
    }

    /// Linearized at hover, the attitude loop is θ̈ + k_ω θ̇ + k_R θ = 0: the torque's
    /// derivative with respect to a small rotation (finite differences) is −Θ k_R, and with
    /// respect to ω is −Θ k_ω.
    #[test]
    fn linearized_attitude_loop_has_the_designed_gains() {
        let law = MellingerController::with_default_gains(params())
            .with_integral(MellingerIntegral::none());
        let r = hover(0.0);
        let k = law.gains().attitude().coefficients();
        let z = MellingerState::zeros();
        let torque_at = |theta: Vector3<f64>, omega: Vector3<f64>| {
            let mut x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
            x.world_from_body = exp(&theta);
            x.omega_body = omega;
            law.evaluate(0.0, &x, &z, &r)
                .expect("regular")
                .wrench
                .torque_body
        };
        let h = 1e-6;
        let inertia = params().inertia().to_owned();
        for i in 0..2 {
            let mut d = Vector3::zeros();
            d[i] = h;
            let by_angle =
                (torque_at(d, Vector3::zeros()) - torque_at(-d, Vector3::zeros())) / (2.0 * h);
            let by_rate =
                (torque_at(Vector3::zeros(), d) - torque_at(Vector3::zeros(), -d)) / (2.0 * h);
            let mut unit = Vector3::zeros();
            unit[i] = 1.0;
            assert_relative_eq!(by_angle, -(inertia * unit) * k[0], epsilon = 1e-5);
            assert_relative_eq!(by_rate, -(inertia * unit) * k[1], epsilon = 1e-7);
        }
    }

    /// The desired attitude puts z_B,d along A and x_B,d in the vertical plane of the yaw
    /// direction; at hover with no error it is the reference's yawed attitude and the command
    /// is m g with zero torque.
    #[test]
    fn desired_attitude_follows_force_and_yaw() {
        let law = MellingerController::with_default_gains(params());
        let yaw = 0.8;
        let r = hover(yaw);
        let mut x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        x.world_from_body = r.world_from_reference;
        let out = law
            .evaluate(0.0, &x, &MellingerState::zeros(), &r)
            .expect("regular");
        assert_relative_eq!(out.wrench.thrust, 0.8 * 9.81, epsilon = 1e-12);
        assert_relative_eq!(out.wrench.torque_body.norm(), 0.0, epsilon = 1e-12);
        assert_relative_eq!(out.state_derivative.norm(), 0.0, epsilon = 1e-15);
        // Off hover: a lateral error tilts A.
        x.position_world.x = 0.4;
        let (rd, force, margin) = law.desired(&x, &Vector3::zeros(), &r).expect("regular");
        let m = rd.matrix();
        assert_relative_eq!(m.column(2).into_owned(), force.normalize(), epsilon = 1e-15);
        let x_c = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        assert_relative_eq!(m.column(1).dot(&x_c), 0.0, epsilon = 1e-15);
        assert!(m.column(0).dot(&x_c) > 0.0);
        assert_relative_eq!(
            margin,
            force.normalize().cross(&x_c).norm(),
            epsilon = 1e-15
        );
        assert_relative_eq!(rd.matrix().determinant(), 1.0, epsilon = 1e-14);
    }

    /// The position integral adds −k_I ⊙ i_p to A, read clamped, and does not integrate past
    /// its clamp; the held update clamps too.
    #[test]
    fn integrals_act_with_their_gains_and_stay_within_their_clamps() {
        let law = MellingerController::with_default_gains(params());
        let limits = law.integral().position_limit;
        let r = hover(0.0);
        let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0 - 0.1));
        let k_x = law.gains().position().coefficients()[0];
        let mut z = MellingerState::zeros();
        z[2] = 0.3;
        let with = law.evaluate(0.0, &x, &z, &r).expect("regular");
        let without = law
            .evaluate(0.0, &x, &MellingerState::zeros(), &r)
            .expect("regular");
        let ratio_z = law.integral().position_ratio[2];
        assert_relative_eq!(
            without.wrench.thrust - with.wrench.thrust,
            0.8 * k_x * ratio_z * 0.3,
            epsilon = 1e-12
        );
        // At (and beyond) the clamp, the integral reads the clamp and stops growing outwards.
        z[2] = -2.0 * limits[2];
        let at = law.evaluate(0.0, &x, &z, &r).expect("regular");
        z[2] = -limits[2];
        let clamp = law.evaluate(0.0, &x, &z, &r).expect("regular");
        assert_relative_eq!(at.wrench.thrust, clamp.wrench.thrust, epsilon = 1e-15);
        assert_eq!(at.state_derivative[2], 0.0);
        let next = law.advance_held(&z, &without, 100.0);
        assert_relative_eq!(next[2], -limits[2]);
    }

    /// The desired force through zero is free fall; a desired thrust axis along the heading is
    /// the yaw construction's singular set.
    #[test]
    fn singular_sets_are_typed_errors() {
        let law = MellingerController::with_default_gains(params());
        let mut r = hover(0.0);
        r.gravity_world = Vector3::zeros();
        let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        let err = law
            .evaluate(0.0, &x, &MellingerState::zeros(), &r)
            .unwrap_err();
        assert!(matches!(
            err,
            ControlError::Singular {
                singularity: Singularity::FreeFall,
                ..
            }
        ));
        // Desired acceleration straight along +x (the heading): g cancelled by r̈_R.
        let mut r = hover(0.0);
        r.position_derivatives[2] = Vector3::new(5.0, 0.0, -9.81);
        let err = law
            .evaluate(0.0, &x, &MellingerState::zeros(), &r)
            .unwrap_err();
        assert!(matches!(
            err,
            ControlError::Singular {
                singularity: Singularity::HeadingUndefined,
                ..
            }
        ));
    }
}
