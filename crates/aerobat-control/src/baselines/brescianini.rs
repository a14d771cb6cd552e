//! Brescianini, Hehn & D'Andrea (2013), "Nonlinear quadrocopter attitude control" (ETH
//! Zurich), the tilt-prioritized quaternion attitude control of the Crazyflie's
//! `controller_brescianini.c`, on a geometric position loop: the attitude error quaternion is
//! split into a reduced (tilt) part, which moves the thrust axis along the shortest arc, and a
//! yaw part about the body thrust axis, each commanding body rates with its own time
//! constant; a proportional rate loop turns the commanded rates into torques.

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceOrder, ReferenceSample,
    RigidBodyParams, RigidBodyState, Singularity, Wrench,
};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::{
    BaselineThresholds, attitude_diagnostics, default_attitude_gains, default_translational_gains,
    desired_force, diagnostics_finite,
};
use crate::error::ControlDesignError;
use crate::gains::{Pole, ScalarGains};
use crate::inversion::check_finite;

/// Gains of [`BrescianiniController`], designed from poles: translation [k_x, k_v] (s⁻², s⁻¹)
/// as [`crate::LeeGains`]; attitude [k_R, k_ω] (s⁻², s⁻¹) as the cascade of the attitude loop
/// (ω_cmd = θ/τ_att for a small error θ) and the rate loop (ω̇ = (ω_cmd − ω)/τ_rate), whose
/// linearization θ̈ + θ̇/τ_rate + θ/(τ_att τ_rate) = 0 has the designed poles:
/// τ_rate = 1/k_ω, τ_att = k_ω/k_R. The yaw part of the error is corrected with the time
/// constant τ_att/`yaw_weight` (the firmware's mixing factor 1: as fast as the tilt).
///
/// # Example
/// ```
/// use aerobat_control::{BrescianiniGains, Pole};
/// use approx::assert_relative_eq;
/// let g = BrescianiniGains::from_poles(&[Pole::Real(-2.0); 2], &[Pole::Real(-15.0); 2])?;
/// assert_relative_eq!(g.rate_time_constant(), 1.0 / 30.0);
/// assert_relative_eq!(g.attitude_time_constant(), 30.0 / 225.0);
/// # Ok::<(), aerobat_control::ControlDesignError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrescianiniGains {
    position: ScalarGains<2>,
    attitude: ScalarGains<2>,
    yaw_weight: f64,
}

impl BrescianiniGains {
    /// Two poles for the translational loop and two for the attitude–rate cascade; yaw weight 1.
    pub fn from_poles(position: &[Pole], attitude: &[Pole]) -> Result<Self, ControlDesignError> {
        Ok(Self {
            position: ScalarGains::design("Brescianini translation", position)?,
            attitude: ScalarGains::design("Brescianini attitude", attitude)?,
            yaw_weight: 1.0,
        })
    }

    /// The same gains with the yaw part corrected `weight` times as fast as the tilt (finite,
    /// ≥ 0; 0 leaves the yaw uncontrolled, the paper's reduced attitude control).
    pub fn with_yaw_weight(mut self, weight: f64) -> Result<Self, ControlDesignError> {
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(ControlDesignError::InvalidThreshold {
                name: "yaw_weight",
                value: weight,
            });
        }
        self.yaw_weight = weight;
        Ok(self)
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

    /// τ_rate = 1/k_ω, s.
    #[must_use]
    pub fn rate_time_constant(&self) -> f64 {
        1.0 / self.attitude.coefficients()[1]
    }

    /// τ_att = k_ω/k_R, s.
    #[must_use]
    pub fn attitude_time_constant(&self) -> f64 {
        let k = self.attitude.coefficients();
        k[1] / k[0]
    }

    /// The yaw weight.
    #[must_use]
    pub fn yaw_weight(&self) -> f64 {
        self.yaw_weight
    }
}

impl Default for BrescianiniGains {
    fn default() -> Self {
        Self {
            position: default_translational_gains(),
            attitude: default_attitude_gains(),
            yaw_weight: 1.0,
        }
    }
}

/// The tilt-prioritized split of an attitude error quaternion q_e (body coordinates,
/// q_e = q⁻¹ ⊗ q_d) into q_e = q_red ⊗ q_yaw: q_red rotates the body thrust axis e_z onto the
/// desired one d = q_e e_z along the shortest arc (its axis e_z × d lies in the body x–y plane;
/// q_red = [1 + d_z, e_z × d]/‖·‖, with 1 + d_z = (d_x² + d_y²)/(1 − d_z) for d_z < 0, free of
/// cancellation next to d = −e_z), and q_yaw = q_red⁻¹ ⊗ q_e is a rotation about e_z. Where d is
/// exactly −e_z, q_red is the half turn about body x.
///
/// # Example
/// ```
/// use aerobat_control::tilt_prioritized_split;
/// use approx::assert_relative_eq;
/// use nalgebra::UnitQuaternion;
/// let q_e = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
/// let (q_red, q_yaw) = tilt_prioritized_split(&q_e);
/// assert_relative_eq!(q_red * q_yaw, q_e, epsilon = 1e-15);
/// assert_relative_eq!(q_red.k, 0.0);
/// assert_relative_eq!(q_yaw.i.hypot(q_yaw.j), 0.0, epsilon = 1e-15);
/// ```
#[must_use]
pub fn tilt_prioritized_split(
    error: &UnitQuaternion<f64>,
) -> (UnitQuaternion<f64>, UnitQuaternion<f64>) {
    let d = error * Vector3::z();
    // 1 + d_z without cancellation next to d = −e_z: (1 − d_z²)/(1 − d_z) = (d_x² + d_y²)/(1 − d_z).
    let lateral = d.x * d.x + d.y * d.y;
    let w = if d.z >= 0.0 {
        1.0 + d.z
    } else {
        lateral / (1.0 - d.z)
    };
    let reduced = if lateral > 0.0 || w > 0.0 {
        UnitQuaternion::from_quaternion(Quaternion::new(w, -d.y, d.x, 0.0))
    } else {
        UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0))
    };
    let yaw = reduced.inverse() * error;
    (reduced, yaw)
}

/// Brescianini & D'Andrea's tilt-prioritized attitude control as the Crazyflie flies it
/// (`controller_brescianini.c`), with the gains designed from poles and normalized by the
/// controller's model (m, Θ), on the geometric position loop of [`crate::LeeController`].
///
/// Each evaluation, with e = r − r_R, ė = v − ṙ_R and g the reference's `gravity_world`:
/// 1. A = r̈_R − g − k_x e − k_v ė; f = m A·R e₃ (the geometric loop's projection; the
///    firmware's A_z/R_zᶻ is the inertial-frame thrust, singular at a horizontal thrust axis);
/// 2. the desired attitude q_d = q_tilt ⊗ q_ψ: q_tilt the shortest rotation from the world
///    e_z to z_d = A/‖A‖, q_ψ the yaw ψ of R_R (atan2 of ē_x's horizontal part);
/// 3. q_e = q⁻¹ ⊗ q_d (sign chosen with q_e,w ≥ 0), split by [`tilt_prioritized_split`] into
///    q_red ⊗ q_yaw; ω_cmd = (2/τ_att)(q_red,x, q_red,y, 0) +
///    (2 w_ψ/τ_att) sgn(q_yaw,w)(0, 0, q_yaw,z) + Rᵀ R_R ω̄_R (the reference's rate as
///    feedforward; the firmware feeds the setpoint's yaw rate forward);
/// 4. τ = Θ(ω_cmd − ω)/τ_rate (the firmware's rate loop, no gyroscopic term).
///
/// Left out of the firmware: the thrust-reduction fairness and the collective and body-rate
/// limits with their "keep rotating" heuristic (the plant's rotor limits play that role).
///
/// Singular where ‖A‖ ≤ the free-fall threshold ([`Singularity::FreeFall`], margin ‖A‖) and
/// where 1 + z_d·e_z ≤ the heading threshold: the desired thrust axis pointing straight down,
/// where the tilt from world e_z (and with it q_d) is undefined
/// ([`Singularity::HeadingUndefined`]). Diagnostics as [`crate::LeeController`]'s, with
/// `singularity_margin` = 1 + z_d·e_z.
///
/// # Example
/// ```
/// use aerobat_control::BrescianiniController;
/// use aerobat_core::{Controller, ReferenceSample, RigidBodyParams, RigidBodyState, standard_gravity};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let params = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
/// let law = BrescianiniController::with_default_gains(params);
/// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
/// let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, -0.1));
/// let out = law.evaluate(0.0, &x, &(), &r)?;
/// assert_relative_eq!(out.wrench.thrust, 0.8 * (9.81 + 0.225), epsilon = 1e-12);
/// assert_relative_eq!(out.wrench.torque_body.norm(), 0.0, epsilon = 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrescianiniController {
    params: RigidBodyParams,
    gains: BrescianiniGains,
    thresholds: BaselineThresholds,
}

impl BrescianiniController {
    /// The controller for the model `params` with `gains` and default [`BaselineThresholds`].
    #[must_use]
    pub fn new(params: RigidBodyParams, gains: BrescianiniGains) -> Self {
        Self {
            params,
            gains,
            thresholds: BaselineThresholds::default(),
        }
    }

    /// The controller with [`BrescianiniGains::default`].
    #[must_use]
    pub fn with_default_gains(params: RigidBodyParams) -> Self {
        Self::new(params, BrescianiniGains::default())
    }

    /// The same law with other singularity thresholds.
    #[must_use]
    pub fn with_thresholds(mut self, thresholds: BaselineThresholds) -> Self {
        self.thresholds = thresholds;
        self
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &BrescianiniGains {
        &self.gains
    }

    /// The desired attitude q_d, the desired specific force A (world, m/s²) and the margin
    /// 1 + z_d·e_z for state `x` (steps 1–2).
    pub fn desired(
        &self,
        x: &RigidBodyState,
        r: &ReferenceSample,
    ) -> Result<(UnitQuaternion<f64>, Vector3<f64>, f64), ControlError> {
        let force = desired_force(self.gains.position(), x, r);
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
        let margin = 1.0 + z_d.z;
        if !(margin > self.thresholds.heading()) {
            return Err(ControlError::Singular {
                singularity: Singularity::HeadingUndefined,
                margin,
            });
        }
        // The half-way quaternion of e_z and z_d: [1 + e_z·z_d, e_z × z_d], normalized.
        let tilt = UnitQuaternion::from_quaternion(Quaternion::new(margin, -z_d.y, z_d.x, 0.0));
        let heading = r.world_from_reference.matrix().column(0).into_owned();
        let yaw = libm::atan2(heading.y, heading.x);
        let desired = tilt * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        Ok((desired, force, margin))
    }
}

impl Controller for BrescianiniController {
    type State = ();

    fn singularity_margin_meaning(&self) -> &'static str {
        "1 + zd_z (0 = desired thrust axis straight down: tilt from world z undefined)"
    }

    /// r̈_R and ω̄_R: [`ReferenceOrder::Snap`].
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
        let (desired, force, margin) = self.desired(x, r)?;
        let rot = &x.world_from_body;
        let attitude = UnitQuaternion::from_rotation_matrix(rot);
        let mut error = attitude.inverse() * desired;
        if error.w < 0.0 {
            error = UnitQuaternion::new_unchecked(-error.into_inner());
        }
        let (reduced, yaw) = tilt_prioritized_split(&error);
        let rate_gain = 2.0 / self.gains.attitude_time_constant();
        let yaw_sign = if yaw.w < 0.0 { -1.0 } else { 1.0 };
        let feedforward = rot.inverse() * (r.world_from_reference * r.omega_derivatives[0]);
        let omega_command = Vector3::new(reduced.i, reduced.j, 0.0) * rate_gain
            + Vector3::new(0.0, 0.0, yaw_sign * yaw.k) * (rate_gain * self.gains.yaw_weight())
            + feedforward;
        let angular_acceleration = (omega_command - x.omega_body) / self.gains.rate_time_constant();
        let torque = self.params.inertia_times(&angular_acceleration);
        let thrust = self.params.mass() * force.dot(&rot.matrix().column(2).into_owned());
        let wrench = Wrench::new(thrust, torque);
        let (tilt, twist, alignment) = attitude_diagnostics(x, r);
        let diagnostics = Diagnostics {
            tilt_angle: tilt,
            twist_angle: twist,
            thrust_axis_alignment: alignment,
            free_fall_margin: force.norm(),
            singularity_margin: margin,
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

#[cfg(test)]
mod tests {
    use super::*;
    use aerobat_core::standard_gravity;
    use aerobat_so3::exp;
    use approx::assert_relative_eq;
    use nalgebra::Rotation3;

    fn params() -> RigidBodyParams {
        RigidBodyParams::diagonal(0.8, [0.005, 0.006, 0.009]).expect("valid params")
    }

    fn hover(yaw: f64) -> ReferenceSample {
        ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), yaw, standard_gravity())
    }

    /// q_red ⊗ q_yaw reproduces the full error; q_red moves e_z onto d = q_e e_z with no
    /// rotation about e_z, q_yaw is a rotation about e_z — on a grid of rotations including
    /// near-antipodal thrust axes.
    #[test]
    fn split_reproduces_the_full_rotation() {
        for (roll, pitch, yaw) in [
            (0.0, 0.0, 0.0),
            (0.3, -0.2, 1.1),
            (2.9, 0.1, -2.5),
            (-1.2, 1.4, 3.0),
            (std::f64::consts::PI - 1e-9, 0.0, 0.7),
            (std::f64::consts::PI, 0.0, -0.4),
        ] {
            let q_e = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
            let (q_red, q_yaw) = tilt_prioritized_split(&q_e);
            let full = q_red * q_yaw;
            // The same rotation (up to the quaternion's sign).
            assert_relative_eq!(
                full.to_rotation_matrix(),
                q_e.to_rotation_matrix(),
                epsilon = 1e-12
            );
            assert_relative_eq!(q_red.k, 0.0, epsilon = 1e-15);
            assert_relative_eq!(q_red * Vector3::z(), q_e * Vector3::z(), epsilon = 1e-12);
            assert_relative_eq!(q_yaw.i.hypot(q_yaw.j), 0.0, epsilon = 1e-9);
        }
    }

    /// A pure yaw error commands a pure yaw rate and a pure tilt error no yaw rate: the tilt is
    /// corrected independently of the yaw (the prioritization).
    #[test]
    fn tilt_and_yaw_errors_command_separate_rates() {
        let law = BrescianiniController::with_default_gains(params());
        let r = hover(0.0);
        let mut x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        x.world_from_body = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.5);
        let yawed = law
            .evaluate(0.0, &x, &(), &r)
            .expect("regular")
            .wrench
            .torque_body;
        assert_relative_eq!(yawed.x.hypot(yawed.y), 0.0, epsilon = 1e-12);
        assert!(yawed.z < 0.0);
        x.world_from_body = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.5);
        let tilted = law
            .evaluate(0.0, &x, &(), &r)
            .expect("regular")
            .wrench
            .torque_body;
        assert_relative_eq!(tilted.z, 0.0, epsilon = 1e-12);
        assert!(tilted.x < 0.0);
    }

    /// Linearized at hover the cascade is θ̈ + k_ω θ̇ + k_R θ = 0 on every axis: the torque's
    /// derivatives (central differences) with respect to a small rotation and to ω are −Θ k_R
    /// and −Θ k_ω.
    #[test]
    fn linearized_attitude_loop_has_the_designed_gains() {
        let law = BrescianiniController::with_default_gains(params());
        let r = hover(0.0);
        let k = law.gains().attitude().coefficients();
        let torque_at = |theta: Vector3<f64>, omega: Vector3<f64>| {
            let mut x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
            x.world_from_body = exp(&theta);
            x.omega_body = omega;
            law.evaluate(0.0, &x, &(), &r)
                .expect("regular")
                .wrench
                .torque_body
        };
        let h = 1e-6;
        let inertia = params().inertia().to_owned();
        for i in 0..3 {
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

    /// The desired attitude has its thrust axis along A and the reference's yaw; at hover with
    /// no error the command is m g and no torque.
    #[test]
    fn desired_attitude_follows_force_and_yaw() {
        let law = BrescianiniController::with_default_gains(params());
        let r = hover(0.8);
        let mut x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        x.world_from_body = r.world_from_reference;
        let out = law.evaluate(0.0, &x, &(), &r).expect("regular");
        assert_relative_eq!(out.wrench.thrust, 0.8 * 9.81, epsilon = 1e-12);
        assert_relative_eq!(out.wrench.torque_body.norm(), 0.0, epsilon = 1e-12);
        x.position_world.y = -0.3;
        let (q_d, force, margin) = law.desired(&x, &r).expect("regular");
        assert_relative_eq!(q_d * Vector3::z(), force.normalize(), epsilon = 1e-15);
        assert_relative_eq!(margin, 1.0 + force.normalize().z, epsilon = 1e-15);
    }

    /// Free fall and a desired thrust axis straight down are typed errors.
    #[test]
    fn singular_sets_are_typed_errors() {
        let law = BrescianiniController::with_default_gains(params());
        let x = RigidBodyState::at_rest(Vector3::new(0.0, 0.0, 1.0));
        let mut r = hover(0.0);
        r.gravity_world = Vector3::zeros();
        assert!(matches!(
            law.evaluate(0.0, &x, &(), &r),
            Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                ..
            })
        ));
        let mut r = hover(0.0);
        r.position_derivatives[2] = Vector3::new(0.0, 0.0, -2.0 * 9.81);
        assert!(matches!(
            law.evaluate(0.0, &x, &(), &r),
            Err(ControlError::Singular {
                singularity: Singularity::HeadingUndefined,
                ..
            })
        ));
    }
}
