//! Tests of the baselines, on test-local closed-form references (a vertical loop, flat
//! figure-eight and trochoid references) and the crate's test RKMK4 closed loop: (a) the exact
//! jets (Lee's ω_d, ω̇_d and the Euler cascade's desired rates against finite differences along
//! the closed loop; the inertial law's and the exact Euler cascade's error dynamics against their
//! linear solutions), (b) tracking, (c) the singular instants on the vertical loop against the
//! geometry, (d) the no-NaN sweep, and the singular sets and diagnostics.

use core::f64::consts::{FRAC_PI_2, PI};

use aerobat_core::{
    ControlError, ControlOutput, Controller, Diagnostics, ReferenceSample, RigidBodyParams,
    RigidBodyState, Singularity, standard_gravity,
};
use aerobat_so3::{TiltTwist, exp, rot_z, vee};
use nalgebra::{Complex, Matrix3, Rotation3, SVector, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::{cross, desired_force, normalized, reference_heading};
use crate::tests::support::{
    RKMK_SIGN, RigidBodyPlant, SyntheticReference, fd_weights, linear_solution, random_reference,
    random_vector, rkmk4_step,
};
use crate::{
    BaselineThresholds, DEFAULT_ANTIPODAL_THRESHOLD, DEFAULT_FREE_FALL_THRESHOLD, DynamicFeedback,
    DynamicGains, EulerCascade, EulerFeedforward, EulerGains, InertialQuasiStatic, LeeAttitude,
    LeeController, LeeGains, QuasiStaticFeedback, QuasiStaticGains, Thresholds,
};

const G: f64 = 9.81;

/// The reference vehicle's model (m = 0.8 kg).
fn vehicle() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009]).expect("valid")
}

/// A non-diagonal inertia, so that Θ and ω × Θω are exercised.
fn skewed_vehicle() -> RigidBodyParams {
    RigidBodyParams::new(
        0.8,
        Matrix3::new(
            0.0050, 0.0003, -0.0001, 0.0003, 0.0060, 0.0002, -0.0001, 0.0002, 0.0090,
        ),
    )
    .expect("a valid inertia")
}

// ---------------------------------------------------------------------------------------------
// Test-local references.

/// Anything that yields a reference sample at every time.
trait Sampled {
    fn at(&self, t: f64) -> ReferenceSample;
}

impl Sampled for SyntheticReference {
    fn at(&self, t: f64) -> ReferenceSample {
        self.sample(t)
    }
}

impl Sampled for ReferenceSample {
    fn at(&self, t: f64) -> ReferenceSample {
        ReferenceSample { t, ..*self }
    }
}

/// The vertical loop in the x–z plane in closed form: r = c + ρ(sin Ωt, 0, −cos Ωt) (bottom at
/// t = 0, moving along +x), centripetal acceleration a_c = ρΩ² = κg. The flat attitude is
/// R_R = Ry(β) with ē_z = (sin β, 0, cos β) ∥ r̈ − g = g(−κ sin Ωt, 0, 1 + κ cos Ωt), i.e.
/// β = arg(1 + κe^{−iΩt}); ē_x = (cos β, 0, −sin β) lies in the plane of ē_z and ṙ_R (the
/// paper's velocity heading). With L = log(1 + w), w = κe^{−iΩt} and q = w/(1 + w):
/// L⁽ᵏ⁾ = (−iΩ)ᵏP_k(q) with P₁ = q, P_{k+1} = P_k'(q)·q(1 − q), and β⁽ᵏ⁾ = Im L⁽ᵏ⁾;
/// ω̄_R⁽ᵏ⁾ = β⁽ᵏ⁺¹⁾e_y. The thrust axis is horizontal (and the pitch ±90°) where
/// 1 + κ cos Ωt = 0: at t* = arccos(−1/κ)/Ω and 2π/Ω − t*.
#[derive(Debug, Clone, Copy)]
struct LoopReference {
    center: Vector3<f64>,
    radius: f64,
    rate: f64,
    kappa: f64,
}

impl LoopReference {
    /// The built-in loop: radius 1.5 m about (0, 0, 2) m at 2 g.
    fn standard() -> Self {
        let radius = 1.5;
        Self {
            center: Vector3::new(0.0, 0.0, 2.0),
            radius,
            rate: (2.0 * G / radius).sqrt(),
            kappa: 2.0,
        }
    }

    fn period(&self) -> f64 {
        2.0 * PI / self.rate
    }

    /// The first instant the thrust axis is horizontal (reference pitch −90°), s.
    fn horizontal_instant(&self) -> f64 {
        (-1.0 / self.kappa).acos() / self.rate
    }

    /// cos β(t) = (1 + κ cos Ωt)/|1 + κe^{−iΩt}|: the reference's R_zᶻ and cos(pitch).
    fn cos_pitch(&self, t: f64) -> f64 {
        let th = self.rate * t;
        let z = 1.0 + self.kappa * th.cos();
        let x = -self.kappa * th.sin();
        z / z.hypot(x)
    }

    /// The first instant cos β = `level` before [`Self::horizontal_instant`] (bisection of the
    /// closed form, which decreases monotonically there).
    fn instant_of_cos_pitch(&self, level: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, self.horizontal_instant());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.cos_pitch(mid) > level {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    fn position(&self, t: f64, k: usize) -> Vector3<f64> {
        let angle = self.rate * t + k as f64 * FRAC_PI_2;
        let scale = self.radius * self.rate.powi(k as i32);
        let out = Vector3::new(angle.sin(), 0.0, -angle.cos()) * scale;
        if k == 0 { out + self.center } else { out }
    }

    /// β and its first four derivatives.
    fn pitch(&self, t: f64) -> [f64; 5] {
        let w = Complex::from_polar(self.kappa, -self.rate * t);
        let one = Complex::new(1.0, 0.0);
        let q = w / (one + w);
        let q2 = q * q;
        let q3 = q2 * q;
        let q4 = q3 * q;
        let s = Complex::new(0.0, -self.rate);
        let p = [
            q,
            q - q2,
            q - q2 * 3.0 + q3 * 2.0,
            q - q2 * 7.0 + q3 * 12.0 - q4 * 6.0,
        ];
        let beta = (one + w).arg();
        [
            beta,
            (s * p[0]).im,
            (s * s * p[1]).im,
            (s * s * s * p[2]).im,
            (s * s * s * s * p[3]).im,
        ]
    }
}

impl Sampled for LoopReference {
    fn at(&self, t: f64) -> ReferenceSample {
        let position_derivatives: [Vector3<f64>; 7] = core::array::from_fn(|k| self.position(t, k));
        let b = self.pitch(t);
        let gravity = Vector3::new(0.0, 0.0, -G);
        ReferenceSample {
            t,
            world_from_reference: exp(&Vector3::new(0.0, b[0], 0.0)),
            omega_derivatives: core::array::from_fn(|k| Vector3::new(0.0, b[k + 1], 0.0)),
            specific_thrust: specific_thrust(&position_derivatives, &gravity),
            position_derivatives,
            gravity_world: gravity,
            order: aerobat_core::ReferenceOrder::Full,
        }
    }
}

/// ‖r̈ − g‖ and its first two derivatives.
fn specific_thrust(rd: &[Vector3<f64>; 7], gravity: &Vector3<f64>) -> [f64; 3] {
    let u = rd[2] - gravity;
    let s = u.norm();
    let s1 = u.dot(&rd[3]) / s;
    let s2 = (rd[3].dot(&rd[3]) + u.dot(&rd[4]) - s1 * s1) / s;
    [s, s1, s2]
}

/// How a [`FlatReference`] chooses ē_x.
#[derive(Debug, Clone, Copy)]
enum Heading {
    /// ē_x in the plane of ē_z and a fixed world direction.
    Fixed(Vector3<f64>),
    /// ē_x in the plane of ē_z and ṙ_R (the paper's §5 rule).
    Velocity,
}

/// A flat reference: the closed-form position of a [`SyntheticReference`], its flat attitude
/// (ē_z = (r̈_R − g)/‖·‖, ē_y = ē_z × c/‖·‖, ē_x = ē_y × ē_z with c per [`Heading`]) and ω̄_R,
/// ω̄̇_R from 9-point central differences of R_R(t) (step 1e-3 s: errors ≈ 1e-12 and 1e-9,
/// independent of the laws' jets). ω̄̈_R and ω̄⃛_R are left zero (no baseline reads them).
struct FlatReference {
    path: SyntheticReference,
    heading: Heading,
    first: Vec<f64>,
    second: Vec<f64>,
}

const FLAT_STEP: f64 = 1e-3;

impl FlatReference {
    fn new(path: SyntheticReference, heading: Heading) -> Self {
        Self {
            path,
            heading,
            first: fd_weights(1, 4),
            second: fd_weights(2, 4),
        }
    }

    /// The lemniscate of Gerono r = (a sin Ωt, (a/2) sin 2Ωt, 1): half-width 2 m, period 8 s.
    fn figure_eight() -> Self {
        let rate = 2.0 * PI / 8.0;
        let path = SyntheticReference {
            offset: Vector3::new(0.0, 0.0, 1.0),
            amplitude: Vector3::new(2.0, 1.0, 0.0),
            frequency: Vector3::new(rate, 2.0 * rate, 0.0),
            phase: Vector3::zeros(),
            linear: Vector3::zeros(),
            quadratic: Vector3::zeros(),
            ..SyntheticReference::wavy()
        };
        Self::new(path, Heading::Fixed(Vector3::x()))
    }

    /// The paper's §5 curtate cycloid (rolling radius 1 m, tracing point 0.5 m, period 5 s):
    /// x = Rθ − d sin θ, y = R − d cos θ, θ = 2πt/5, with a slow 0.3 m climb-and-descend in z
    /// (instead of the paper's polynomial transition) and the velocity heading.
    fn paper() -> Self {
        let rate = 2.0 * PI / 5.0;
        let path = SyntheticReference {
            offset: Vector3::new(0.0, 1.0, 1.0),
            amplitude: Vector3::new(0.5, 0.5, 0.3),
            frequency: Vector3::new(rate, rate, 0.4),
            phase: Vector3::new(PI, -FRAC_PI_2, 0.0),
            linear: Vector3::new(rate, 0.0, 0.0),
            quadratic: Vector3::zeros(),
            ..SyntheticReference::wavy()
        };
        Self::new(path, Heading::Velocity)
    }

    fn attitude(&self, t: f64) -> Matrix3<f64> {
        let e_z = (self.path.position_derivative(t, 2) - self.path.gravity).normalize();
        let c = match self.heading {
            Heading::Fixed(c) => c,
            Heading::Velocity => self.path.position_derivative(t, 1),
        };
        let e_y = e_z.cross(&c).normalize();
        Matrix3::from_columns(&[e_y.cross(&e_z), e_y, e_z])
    }
}

impl Sampled for FlatReference {
    fn at(&self, t: f64) -> ReferenceSample {
        let position_derivatives: [Vector3<f64>; 7] =
            core::array::from_fn(|k| self.path.position_derivative(t, k));
        let rr = self.attitude(t);
        let (mut d1, mut d2) = (Matrix3::zeros(), Matrix3::zeros());
        for (i, (w1, w2)) in self.first.iter().zip(&self.second).enumerate() {
            let m = self.attitude(t + (i as f64 - 4.0) * FLAT_STEP);
            d1 += m * *w1;
            d2 += m * *w2;
        }
        let rt = rr.transpose();
        let omega = vee(&(rt * d1 / FLAT_STEP));
        let omega_dot = vee(&(rt * d2 / (FLAT_STEP * FLAT_STEP)));
        ReferenceSample {
            t,
            world_from_reference: Rotation3::from_matrix_unchecked(rr),
            omega_derivatives: [omega, omega_dot, Vector3::zeros(), Vector3::zeros()],
            specific_thrust: specific_thrust(&position_derivatives, &self.path.gravity),
            position_derivatives,
            gravity_world: self.path.gravity,
            order: aerobat_core::ReferenceOrder::Full,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The closed loop.

/// The body state r_R + position, ṙ_R + velocity, R_R·exp(tilt)·Rz(twist) (tilt horizontal:
/// the twist of D is `twist`), ω = Dᵀω̄_R + omega.
#[derive(Debug, Clone, Copy)]
struct InitialError {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    tilt: Vector3<f64>,
    twist: f64,
    omega: Vector3<f64>,
}

impl InitialError {
    fn none() -> Self {
        Self {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            tilt: Vector3::zeros(),
            twist: 0.0,
            omega: Vector3::zeros(),
        }
    }

    /// The paper's illustration: d(0) = (1, 0.5, 0), δ(0) = 0.99π.
    fn paper() -> Self {
        Self {
            position: Vector3::new(1.0, 0.5, 0.0),
            twist: 0.99 * PI,
            ..Self::none()
        }
    }

    fn moderate() -> Self {
        Self {
            position: Vector3::new(1.0, 0.5, -0.3),
            velocity: Vector3::new(0.2, -0.1, 0.1),
            tilt: Vector3::new(0.3, -0.2, 0.0),
            twist: 1.0,
            omega: Vector3::new(0.2, -0.3, 0.5),
        }
    }

    fn body(&self, r: &ReferenceSample) -> RigidBodyState {
        let d = exp(&self.tilt) * rot_z(self.twist);
        RigidBodyState::new(
            r.position_derivatives[0] + self.position,
            r.position_derivatives[1] + self.velocity,
            r.world_from_reference * d,
            d.inverse() * r.omega_derivatives[0] + self.omega,
        )
    }
}

/// What a closed-loop run measured.
#[derive(Debug, Clone)]
struct Run {
    /// The failing evaluation's time and error, if the law stopped.
    failure: Option<(f64, ControlError)>,
    /// The last time reached, s.
    end: f64,
    /// ‖r − r_R‖ at the end, m.
    final_error: f64,
    /// The attitude error angle ∠(R_R, R) at the end, rad.
    final_attitude_error: f64,
    /// max ‖r − r_R‖ over the last second, m.
    late_error: f64,
    /// Thrust range, N, and largest torque, N·m.
    thrust: (f64, f64),
    max_torque: f64,
    /// The smallest rotor force of the "+" allocation (a = 0.17 m, b = 0.016 m), N.
    min_rotor: f64,
    /// The smallest singularity margin reported.
    min_margin: f64,
}

/// The rotor forces of the paper's "+" layout for a wrench: [f, τ] = A·F.
fn rotor_forces(thrust: f64, torque: &Vector3<f64>) -> [f64; 4] {
    let (a, b) = (0.17, 0.016);
    let front = 0.5 * (thrust + torque.z / b);
    let side = 0.5 * (thrust - torque.z / b);
    [
        0.5 * (front + torque.x / a),
        0.5 * (front - torque.x / a),
        0.5 * (side + torque.y / a),
        0.5 * (side - torque.y / a),
    ]
}

/// Runs `law` against `reference` on the model plant (RKMK4 on (body, controller state), the
/// law evaluated at every stage) from `start` for `duration` s at step `dt`; stops at the first
/// typed error.
fn simulate<C: Controller + ?Sized, R: Sampled + ?Sized>(
    law: &C,
    plant_params: RigidBodyParams,
    reference: &R,
    start: RigidBodyState,
    dt: f64,
    duration: f64,
) -> (Run, RigidBodyState) {
    let plant = RigidBodyPlant {
        params: plant_params,
        gravity: standard_gravity(),
    };
    let failed_at = core::cell::Cell::new(0.0);
    let f = |t: f64, s: &(RigidBodyState, C::State)| {
        law.evaluate(t, &s.0, &s.1, &reference.at(t))
            .map(|out| (plant.derivative(&s.0, &out.wrench), out.state_derivative))
            .inspect_err(|_| failed_at.set(t))
    };
    let mut run = Run {
        failure: None,
        end: 0.0,
        final_error: f64::NAN,
        final_attitude_error: f64::NAN,
        late_error: 0.0,
        thrust: (f64::INFINITY, f64::NEG_INFINITY),
        max_torque: 0.0,
        min_rotor: f64::INFINITY,
        min_margin: f64::INFINITY,
    };
    let steps = (duration / dt).round() as usize;
    let mut s = (start, law.initial_state(0.0, &start, &reference.at(0.0)));
    for n in 0..=steps {
        let t = n as f64 * dt;
        let r = reference.at(t);
        let x = &s.0;
        let error = (x.position_world - r.position_derivatives[0]).norm();
        run.end = t;
        run.final_error = error;
        run.final_attitude_error =
            aerobat_so3::log(&(r.world_from_reference.inverse() * x.world_from_body)).norm();
        if t > duration - 1.0 {
            run.late_error = run.late_error.max(error);
        }
        match law.evaluate(t, x, &s.1, &r) {
            Ok(out) => {
                let w = &out.wrench;
                run.thrust = (run.thrust.0.min(w.thrust), run.thrust.1.max(w.thrust));
                run.max_torque = run.max_torque.max(w.torque_body.norm());
                let rotors = rotor_forces(w.thrust, &w.torque_body);
                run.min_rotor = rotors.iter().fold(run.min_rotor, |a, b| a.min(*b));
                run.min_margin = run.min_margin.min(out.diagnostics.singularity_margin);
            }
            Err(e) => {
                run.failure = Some((t, e));
                return (run, s.0);
            }
        }
        if n == steps {
            break;
        }
        match rkmk4_step(&s, t, dt, RKMK_SIGN, &f) {
            Ok(next) => s = next,
            Err(e) => {
                run.failure = Some((failed_at.get(), e));
                return (run, s.0);
            }
        }
    }
    (run, s.0)
}

/// The singular set a run stopped on, its time and margin.
fn stopped_on(run: &Run) -> Option<(Singularity, f64, f64)> {
    match run.failure {
        Some((
            t,
            ControlError::Singular {
                singularity,
                margin,
            },
        )) => Some((singularity, t, margin)),
        _ => None,
    }
}

/// The states at t + k·h, k = −4…4, of the closed loop of `law` through `x` at `t`.
fn neighbours<C: Controller<State = ()>>(
    law: &C,
    params: RigidBodyParams,
    reference: &impl Sampled,
    x: &RigidBodyState,
    t: f64,
    h: f64,
) -> [RigidBodyState; 9] {
    let plant = RigidBodyPlant {
        params,
        gravity: standard_gravity(),
    };
    let f = |t: f64, x: &RigidBodyState| {
        law.evaluate(t, x, &(), &reference.at(t))
            .map(|out| plant.derivative(x, &out.wrench))
    };
    let mut out = [*x; 9];
    for direction in [1.0, -1.0] {
        let mut s = *x;
        for k in 1..=4 {
            let step = direction * h;
            s = rkmk4_step(&s, t + (k - 1) as f64 * step, step, RKMK_SIGN, &f)
                .expect("the check points are regular");
            out[(4 + direction as i64 * k as i64) as usize] = s;
        }
    }
    out
}

/// Σ wₖ values[k] / hⁿ for the 9-point stencil `weights`.
fn stencil<T>(weights: &[f64], values: &[T; 9], scale: f64) -> T
where
    T: Copy + core::ops::Add<Output = T> + core::ops::Mul<f64, Output = T>,
{
    let mut acc = values[0] * (weights[0] * scale);
    for (w, v) in weights.iter().zip(values).skip(1) {
        acc = acc + *v * (w * scale);
    }
    acc
}

// ---------------------------------------------------------------------------------------------
// (a) Exact jets.

/// ω_d and ω̇_d of Lee's heading construction against finite differences of R_d and ω_d along a
/// closed-loop trajectory (fast inconsistent reference, large initial error, non-diagonal
/// inertia), and ė_ω = −k_R e_R − k_ω e_ω along it. A "reference-only" jet (Ḟ_d ≈ m r_R⁽³⁾,
/// F̈_d ≈ m r_R⁽⁴⁾, what implementations that keep some feedforward use) is off by orders of
/// magnitude more, so the check can fail.
#[test]
fn lee_desired_rates_match_finite_differences_along_the_closed_loop() {
    let reference = SyntheticReference::fast();
    let law = LeeController::with_default_gains(skewed_vehicle());
    let k = *law.gains().attitude().coefficients();
    let start = InitialError {
        position: Vector3::new(1.0, -0.5, -0.3),
        velocity: Vector3::new(0.5, -0.5, -0.2),
        tilt: Vector3::new(0.4, 0.3, 0.0),
        twist: 2.5,
        omega: Vector3::new(1.0, -1.0, 0.5),
    }
    .body(&reference.at(0.0));
    let h = 1e-3;
    let (w1, w2) = (fd_weights(1, 4), fd_weights(2, 4));
    let (mut worst_rate, mut worst_acc, mut worst_dynamics, mut naive_worst) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut x = start;
    let mut t = 0.0;
    for check in [0.02, 0.1, 0.3, 0.8, 1.5, 2.5] {
        x = advance(&law, skewed_vehicle(), &reference, &x, t, check, h);
        t = check;
        let states = neighbours(&law, skewed_vehicle(), &reference, &x, t, h);
        let desired: [_; 9] = core::array::from_fn(|i| {
            law.desired(&states[i], &reference.at(t + (i as f64 - 4.0) * h))
                .expect("regular")
        });
        let rd: [Matrix3<f64>; 9] =
            core::array::from_fn(|i| *desired[i].world_from_desired.matrix());
        let omega: [Vector3<f64>; 9] = core::array::from_fn(|i| desired[i].omega_desired);
        let centre = &desired[4];
        let rt = rd[4].transpose();
        let rate_fd = vee(&(rt * stencil(&w1, &rd, 1.0 / h)));
        let acc_fd = stencil(&w1, &omega, 1.0 / h);
        let acc_fd2 = vee(&(rt * stencil(&w2, &rd, 1.0 / (h * h))));
        let scale = centre.omega_desired.norm().max(1.0);
        worst_rate = worst_rate.max((centre.omega_desired - rate_fd).norm() / scale);
        let acc_scale = centre.omega_desired_dot.norm().max(1.0);
        worst_acc = worst_acc
            .max((centre.omega_desired_dot - acc_fd).norm() / acc_scale)
            .max((centre.omega_desired_dot - acc_fd2).norm() / acc_scale);
        // Lee's error dynamics ė_ω = −k_R e_R − k_ω e_ω.
        let e_omega: [Vector3<f64>; 9] = core::array::from_fn(|i| {
            states[i].omega_body
                - states[i].world_from_body.inverse()
                    * desired[i].world_from_desired
                    * desired[i].omega_desired
        });
        let e_r = vee(&(rd[4].transpose() * states[4].world_from_body.matrix()));
        let e_omega_dot = stencil(&w1, &e_omega, 1.0 / h);
        let predicted = -(e_r * k[0]) - e_omega[4] * k[1];
        worst_dynamics =
            worst_dynamics.max((e_omega_dot - predicted).norm() / predicted.norm().max(1.0));
        // The reference-only jet.
        let r = reference.at(t);
        let force = desired_force(law.gains().position(), &x, &r);
        let rd_ref = &r.position_derivatives;
        let b3 = normalized(&[force, rd_ref[3], rd_ref[4]], force.norm());
        let c = cross(&b3, &reference_heading(&r));
        let b2 = normalized(&c, c[0].norm());
        let b1 = cross(&b2, &b3);
        let naive = vee(&(rt * Matrix3::from_columns(&[b1[1], b2[1], b3[1]])));
        naive_worst = naive_worst.max((naive - rate_fd).norm() / scale);
    }
    eprintln!(
        "Lee jet vs finite differences: omega_d {worst_rate:.2e}, omega_d_dot {worst_acc:.2e}, \
         e_omega dynamics {worst_dynamics:.2e} (relative); reference-only omega_d {naive_worst:.2e}"
    );
    assert!(worst_rate < 1e-6 && worst_acc < 1e-6 && worst_dynamics < 1e-6);
    assert!(naive_worst > 1e-2);
}

/// Advances the closed loop of `law` on the model plant from `x` at `from` to `to`.
fn advance<C: Controller<State = ()>>(
    law: &C,
    params: RigidBodyParams,
    reference: &impl Sampled,
    x: &RigidBodyState,
    from: f64,
    to: f64,
    dt: f64,
) -> RigidBodyState {
    let plant = RigidBodyPlant {
        params,
        gravity: standard_gravity(),
    };
    let f = |t: f64, x: &RigidBodyState| {
        law.evaluate(t, x, &(), &reference.at(t))
            .map(|out| plant.derivative(x, &out.wrench))
    };
    let steps = ((to - from) / dt).round() as usize;
    let mut s = *x;
    for n in 0..steps {
        s = rkmk4_step(&s, from + n as f64 * dt, dt, RKMK_SIGN, &f).expect("regular");
    }
    s
}

/// The ZYX angles (φ, θ, ψ) of a rotation, computed independently of the cascade.
fn zyx(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        f64::atan2(r[(2, 1)], r[(2, 2)]),
        (-r[(2, 0)]).clamp(-1.0, 1.0).asin(),
        f64::atan2(r[(1, 0)], r[(0, 0)]),
    )
}

/// η̇ = E(φ, θ)⁻¹ω by a general 3×3 inverse of E = [[1, 0, −sθ], [0, cφ, sφcθ], [0, −sφ, cφcθ]].
fn euler_rates(x: &RigidBodyState) -> Vector3<f64> {
    let a = zyx(x.world_from_body.matrix());
    let (sr, cr) = a.x.sin_cos();
    let (sp, cp) = a.y.sin_cos();
    let e = Matrix3::new(1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp);
    e.try_inverse().expect("away from gimbal lock") * x.omega_body
}

/// An angle wrapped into (−π, π].
fn wrapped(a: f64) -> f64 {
    let w = f64::atan2(a.sin(), a.cos());
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// The exact feedforward of the Euler cascade: the desired angles' rates and accelerations
/// against finite differences of the desired angles (and rates) along the closed loop; and with
/// it the Euler-angle errors obey ë + k_η̇ė + k_η e = 0 exactly, so the simulated errors must
/// match the linear solution from (e, ė)(0) to the integrator's truncation level, shrinking
/// ≈ 16× when dt halves. This pins E, Ė, E⁻¹ and the jets together.
#[test]
fn euler_exact_feedforward_is_exact() {
    let reference = SyntheticReference::wavy();
    let law = EulerCascade::with_default_gains(skewed_vehicle())
        .with_feedforward(EulerFeedforward::Exact);
    let start = InitialError {
        position: Vector3::new(0.5, -0.3, 0.2),
        velocity: Vector3::new(0.1, 0.2, -0.1),
        tilt: Vector3::new(0.2, -0.1, 0.0),
        twist: 0.6,
        omega: Vector3::new(0.1, -0.2, 0.3),
    }
    .body(&reference.at(0.0));
    let h = 1e-3;
    let (w1, w2) = (fd_weights(1, 4), fd_weights(2, 4));
    let (mut worst_rate, mut worst_acc) = (0.0f64, 0.0f64);
    let (mut x, mut t) = (start, 0.0);
    for check in [0.05, 0.4, 1.2, 2.0] {
        x = advance(&law, skewed_vehicle(), &reference, &x, t, check, h);
        t = check;
        let states = neighbours(&law, skewed_vehicle(), &reference, &x, t, h);
        let targets: [_; 9] = core::array::from_fn(|i| {
            law.target(&states[i], &reference.at(t + (i as f64 - 4.0) * h))
                .expect("regular")
        });
        let centre = targets[4].angles;
        let angles: [Vector3<f64>; 9] =
            core::array::from_fn(|i| centre + (targets[i].angles - centre).map(wrapped));
        let rates: [Vector3<f64>; 9] = core::array::from_fn(|i| targets[i].rates);
        let c = &targets[4];
        worst_rate = worst_rate
            .max((c.rates - stencil(&w1, &angles, 1.0 / h)).norm() / c.rates.norm().max(1.0));
        let scale = c.accelerations.norm().max(1.0);
        worst_acc = worst_acc
            .max((c.accelerations - stencil(&w2, &angles, 1.0 / (h * h))).norm() / scale)
            .max((c.accelerations - stencil(&w1, &rates, 1.0 / h)).norm() / scale);
    }
    eprintln!(
        "Euler exact feedforward vs finite differences: rates {worst_rate:.2e}, accelerations {worst_acc:.2e}"
    );
    assert!(worst_rate < 1e-6 && worst_acc < 1e-6);

    let gains = *law.gains().attitude().coefficients();
    let error_of = |t: f64, x: &RigidBodyState| {
        let target = law.target(x, &reference.at(t)).expect("regular");
        let e = (zyx(x.world_from_body.matrix()) - target.angles).map(wrapped);
        (e, euler_rates(x) - target.rates)
    };
    let (e0, e0_dot) = error_of(0.0, &start);
    let deviation = |dt: f64| {
        let mut worst = 0.0f64;
        let mut x = start;
        let steps = (2.0 / dt).round() as usize;
        for n in 0..steps {
            let t = n as f64 * dt;
            x = advance(&law, skewed_vehicle(), &reference, &x, t, t + dt, dt);
            let (e, _) = error_of(t + dt, &x);
            for i in 0..3 {
                let linear =
                    linear_solution(&gains, &SVector::<f64, 2>::new(e0[i], e0_dot[i]), t + dt);
                worst = worst.max((e[i] - linear).abs());
            }
        }
        worst
    };
    let (coarse, fine) = (deviation(2e-3), deviation(1e-3));
    eprintln!(
        "Euler exact: max |e_eta - e_lin| = {coarse:.3e} (dt 2e-3), {fine:.3e} (dt 1e-3), ratio {:.1}; |e(0)| = {:.2}",
        coarse / fine,
        e0.norm()
    );
    assert!(fine < 1e-7, "{fine:e}");
    assert!(
        (10.0..=22.0).contains(&(coarse / fine)),
        "{coarse:e} -> {fine:e}"
    );
}

/// The inertial-frame law makes the world-coordinate error obey its designed linear dynamics
/// exactly (2nd order along z, 4th order along x, y; from the initial jet the state implies),
/// on a wavy reference away from R_zᶻ = 0: the refactored quasi-static computation with the
/// identity frame is the law it claims to be.
#[test]
fn inertial_law_reproduces_its_world_frame_error_dynamics() {
    let reference = SyntheticReference::wavy();
    let law = InertialQuasiStatic::new(
        skewed_vehicle(),
        QuasiStaticGains::from_poles(
            &[crate::Pole::Real(-2.0), crate::Pole::Real(-1.2)],
            &[crate::Pole::ConjugatePair { re: -1.2, im: 0.8 }; 2],
            &[crate::Pole::Real(-1.5); 2],
        )
        .expect("stable"),
    );
    let start = InitialError {
        position: Vector3::new(0.5, -0.3, 0.2),
        velocity: Vector3::new(0.1, 0.2, -0.1),
        tilt: Vector3::new(0.2, -0.1, 0.0),
        twist: 2.0,
        omega: Vector3::new(0.1, -0.2, 0.3),
    }
    .body(&reference.at(0.0));
    // The initial jet the law implies, written out independently.
    let r0 = reference.at(0.0);
    let rd = &r0.position_derivatives;
    let rot = start.world_from_body.matrix();
    let rz = rot.column(2).into_owned();
    let along = *law.gains().along().coefficients();
    let d0 = start.position_world - rd[0];
    let d1 = start.velocity_world - rd[1];
    let dz2 = -along[1] * d1.z - along[0] * d0.z;
    let a2 = rd[2] - r0.gravity_world;
    let xi1 = (a2.z + dz2) / rz.z;
    let d2 = rz * xi1 - a2;
    let u = rot * start.omega_body.cross(&Vector3::z());
    let dz3 = -along[1] * dz2 - along[0] * d1.z;
    let xi2 = (rd[3].z + dz3 - u.z * xi1) / rz.z;
    let d3 = u * xi1 + rz * xi2 - rd[3];
    assert!((d2.z - dz2).abs() < 1e-12 && (d3.z - dz3).abs() < 1e-12);
    let lateral = law.gains().lateral();
    let deviation = |dt: f64| {
        let mut worst = 0.0f64;
        let mut x = start;
        let steps = (4.0 / dt).round() as usize;
        for n in 0..steps {
            let t = n as f64 * dt;
            x = advance(&law, skewed_vehicle(), &reference, &x, t, t + dt, dt);
            if (n + 1) % 20 != 0 {
                continue;
            }
            let d = x.position_world - reference.position_derivative(t + dt, 0);
            for i in 0..2 {
                let y0 = SVector::<f64, 4>::new(d0[i], d1[i], d2[i], d3[i]);
                let linear = linear_solution(lateral[i].coefficients(), &y0, t + dt);
                worst = worst.max((d[i] - linear).abs());
            }
            let linear = linear_solution(&along, &SVector::<f64, 2>::new(d0.z, d1.z), t + dt);
            worst = worst.max((d.z - linear).abs());
        }
        worst
    };
    let (coarse, fine) = (deviation(2e-3), deviation(1e-3));
    eprintln!(
        "inertial: max |d - d_lin| = {coarse:.3e} (dt 2e-3), {fine:.3e} (dt 1e-3), ratio {:.1}",
        coarse / fine
    );
    assert!(fine < 1e-7, "{fine:e}");
    assert!(
        (10.0..=22.0).contains(&(coarse / fine)),
        "{coarse:e} -> {fine:e}"
    );
}

/// The test-local loop reference is self-consistent: β⁽ᵏ⁾ against finite differences of
/// β⁽ᵏ⁻¹⁾, the
/// attitude's thrust axis along r̈_R − g, and cos β = 0 at t*.
#[test]
fn loop_reference_is_self_consistent() {
    let lp = LoopReference::standard();
    let h = 1e-3;
    for t in [0.1, 0.5, 0.9, 1.3] {
        let b = lp.pitch(t);
        let neighbours: [[f64; 5]; 9] =
            core::array::from_fn(|i| lp.pitch(t + (i as f64 - 4.0) * h));
        let first = fd_weights(1, 4);
        for (order, exact) in b.iter().enumerate().skip(1) {
            // β⁽ᵏ⁾ against the central difference of β⁽ᵏ⁻¹⁾ (β itself unwrapped about t).
            let values: [f64; 9] = core::array::from_fn(|i| {
                let v = neighbours[i][order - 1];
                if order == 1 {
                    b[0] + wrapped(v - b[0])
                } else {
                    v
                }
            });
            let fd = stencil(&first, &values, 1.0 / h);
            assert!(
                (fd - exact).abs() < 1e-9 * exact.abs().max(1.0),
                "t {t} order {order}: {fd} vs {exact}"
            );
        }
        let r = lp.at(t);
        let u = (r.position_derivatives[2] - r.gravity_world).normalize();
        assert!((r.thrust_axis_world() - u).norm() < 1e-14);
    }
    let t_star = lp.horizontal_instant();
    assert!(lp.cos_pitch(t_star).abs() < 1e-15);
    assert!((t_star - 2.0 * PI / 3.0 / (2.0 * G / 1.5f64).sqrt()).abs() < 1e-15);
    assert!(lp.at(t_star).world_from_reference.matrix()[(2, 2)].abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// (b) Tracking.

type Law = Box<dyn Controller<State = ()>>;

/// The five baseline configurations with their default gains for the reference vehicle.
fn baselines() -> Vec<(&'static str, Law)> {
    let p = vehicle();
    vec![
        ("lee", Box::new(LeeController::with_default_gains(p))),
        (
            "lee-full",
            Box::new(
                LeeController::with_default_gains(p).with_attitude(LeeAttitude::FullReference),
            ),
        ),
        (
            "inertial",
            Box::new(InertialQuasiStatic::with_default_gains(p)),
        ),
        ("euler", Box::new(EulerCascade::with_default_gains(p))),
        (
            "euler-exact",
            Box::new(EulerCascade::with_default_gains(p).with_feedforward(EulerFeedforward::Exact)),
        ),
    ]
}

/// Each baseline, with its default gains, tracks a hover, a horizontal circle, a figure-eight
/// and the paper's cycloid (from the paper's d(0) = (1, 0.5, 0), δ(0) = 0.99π) on the model
/// plant: the position error at 12 s is below each law's bound.
#[test]
fn baselines_track_hover_circle_figure_eight_and_the_paper_cycloid() {
    let scenarios: Vec<(&str, Box<dyn Sampled>, InitialError)> = vec![
        (
            "hover",
            Box::new(ReferenceSample::hover(
                0.0,
                Vector3::new(0.0, 0.0, 1.0),
                0.3,
                standard_gravity(),
            )),
            InitialError::moderate(),
        ),
        (
            "circle",
            Box::new(SyntheticReference::consistent_circle(1.5, 0.5)),
            InitialError {
                twist: 0.5,
                ..InitialError::moderate()
            },
        ),
        (
            "figure-eight",
            Box::new(FlatReference::figure_eight()),
            InitialError::moderate(),
        ),
        (
            "paper",
            Box::new(FlatReference::paper()),
            InitialError::paper(),
        ),
    ];
    let duration = 12.0;
    for (scenario, reference, error) in &scenarios {
        let start = error.body(&reference.at(0.0));
        for (name, law) in baselines() {
            if name == "lee-full" {
                continue;
            }
            let (run, _) = simulate(
                law.as_ref(),
                vehicle(),
                reference.as_ref(),
                start,
                2e-3,
                duration,
            );
            eprintln!(
                "{scenario:>12} {name:>11}: final |d| {:.2e} m, late max {:.2e} m, attitude {:.2e} rad, \
                 thrust {:.2}..{:.2} N, |tau| <= {:.3} N m, min rotor {:.2} N{}",
                run.final_error,
                run.late_error,
                run.final_attitude_error,
                run.thrust.0,
                run.thrust.1,
                run.max_torque,
                run.min_rotor,
                run.failure
                    .as_ref()
                    .map_or(String::new(), |(t, e)| format!(", FAILED at {t:.3} s: {e}"))
            );
            assert!(
                run.failure.is_none(),
                "{scenario}/{name}: {:?}",
                run.failure
            );
            let bound = match name {
                // The zero-feedforward cascade lags a turning target by ≈ k_η̇/k_η = 2/15 s.
                "euler" => 0.3,
                "inertial" => 1e-3,
                _ => 1e-5,
            };
            assert!(
                run.final_error < bound && run.late_error < bound,
                "{scenario}/{name}: {:e}",
                run.final_error
            );
        }
    }
}

/// Lee's full-reference mode (R_d = R_R) is Lee's attitude-tracking mode: from zero initial
/// error on a flat reference it tracks exactly (ω_d = ω̄_R, ω̇_d = ω̄̇_R), and from an attitude
/// error it recovers R_R, but the position loop then acts only along b₃: a lateral error left
/// by the transient is never corrected.
#[test]
fn lee_full_reference_mode_tracks_attitude_not_lateral_position() {
    let law =
        LeeController::with_default_gains(vehicle()).with_attitude(LeeAttitude::FullReference);
    let references: Vec<(&str, Box<dyn Sampled>)> = vec![
        (
            "circle",
            Box::new(SyntheticReference::consistent_circle(1.5, 0.5)),
        ),
        ("figure-eight", Box::new(FlatReference::figure_eight())),
        ("paper", Box::new(FlatReference::paper())),
        ("loop", Box::new(LoopReference::standard())),
    ];
    for (name, reference) in &references {
        let r0 = reference.at(0.0);
        let (exact, _) = simulate(
            &law,
            vehicle(),
            reference.as_ref(),
            InitialError::none().body(&r0),
            2e-3,
            5.0,
        );
        let attitude_only = InitialError {
            tilt: Vector3::new(0.2, -0.1, 0.0),
            twist: 0.5,
            ..InitialError::none()
        };
        let (perturbed, _) = simulate(
            &law,
            vehicle(),
            reference.as_ref(),
            attitude_only.body(&r0),
            2e-3,
            5.0,
        );
        eprintln!(
            "lee-full {name:>12}: from zero error max-late |d| {:.2e} m; from a 0.22 rad tilt + 0.5 rad twist: \
             attitude {:.2e} rad, |d| {:.2e} m",
            exact.late_error, perturbed.final_attitude_error, perturbed.final_error
        );
        assert!(exact.failure.is_none() && perturbed.failure.is_none());
        assert!(exact.late_error < 1e-6, "{name}: {:e}", exact.late_error);
        assert!(perturbed.final_attitude_error < 1e-6);
        assert!(perturbed.final_error > 1e-2);
    }
}

// ---------------------------------------------------------------------------------------------
// (c) Singular instants on the vertical loop.

/// On the built-in 2 g vertical loop from zero initial error (dt = 2.5e-4 s):
/// - the exact Euler cascade tracks exactly and stops with `GimbalLock` where its pitch
///   reaches the threshold, within 0.5 ms of the closed-form instant cos β(t) = 1e-2
///   (≈ 2.8 ms before the reference pitch crosses −90° at t* = arccos(−1/2)/Ω = 0.5791 s);
/// - the common zero-feedforward cascade lags the pitch-up and reaches gimbal lock later;
/// - the inertial-frame law stops with `HorizontalThrust` within a few ms of t*, where the
///   reference thrust axis turns horizontal (120° round the loop);
/// - Lee's controller flies the whole loop (both modes), as do the moving-frame feedbacks.
#[test]
fn singular_instants_on_the_vertical_loop_match_the_geometry() {
    let lp = LoopReference::standard();
    let t_star = lp.horizontal_instant();
    let start = InitialError::none().body(&lp.at(0.0));
    let dt = 2.5e-4;
    let p = vehicle();
    let gimbal = BaselineThresholds::default().gimbal_lock();
    let t_gimbal = lp.instant_of_cos_pitch(gimbal);
    let report = |name: &str, run: &Run| {
        eprintln!(
            "loop {name:>12}: {} | t* = {t_star:.4} s, cos(pitch) = {gimbal} at {t_gimbal:.4} s; \
             max |d| late {:.2e} m, thrust {:.2}..{:.2} N, |tau| <= {:.3e} N m, min rotor {:.3e} N, min margin {:.3e}",
            match &run.failure {
                Some((t, e)) => format!(
                    "stopped at {t:.4} s ({:+.2} ms from t*): {e}",
                    (t - t_star) * 1e3
                ),
                None => format!("completed {:.3} s", run.end),
            },
            run.late_error,
            run.thrust.0,
            run.thrust.1,
            run.max_torque,
            run.min_rotor,
            run.min_margin
        );
    };
    let exact = EulerCascade::with_default_gains(p).with_feedforward(EulerFeedforward::Exact);
    let (run, _) = simulate(&exact, p, &lp, start, dt, lp.period());
    report("euler-exact", &run);
    let (kind, t, margin) = stopped_on(&run).expect("the Euler cascade must stop");
    assert_eq!(kind, Singularity::GimbalLock);
    assert!((t - t_gimbal).abs() < 5e-4 && margin <= gimbal && margin > 0.9 * gimbal);

    let zero = EulerCascade::with_default_gains(p);
    let (run, _) = simulate(&zero, p, &lp, start, dt, lp.period());
    report("euler", &run);
    let (kind, t, _) = stopped_on(&run).expect("the Euler cascade must stop");
    assert_eq!(kind, Singularity::GimbalLock);
    assert!(t > t_gimbal && t < t_star + 0.05, "{t}");

    let inertial = InertialQuasiStatic::with_default_gains(p);
    let (run, _) = simulate(&inertial, p, &lp, start, dt, lp.period());
    report("inertial", &run);
    let horizontal = inertial.thresholds().orthogonal();
    let (kind, t, margin) = stopped_on(&run).expect("the inertial law must stop");
    assert_eq!(kind, Singularity::HorizontalThrust);
    let t_horizontal = lp.instant_of_cos_pitch(horizontal);
    assert!((t - t_horizontal).abs() < 5e-4 && margin.abs() <= horizontal);
    assert!((t - t_star).abs() < 5e-3);
    // With a threshold of 1e-6 on R_zᶻ the law does not reach its threshold cleanly: the solve
    // 0/0 amplifies rounding and the command diverges just past t*.
    let strict = inertial.with_thresholds(
        Thresholds::new(
            DEFAULT_FREE_FALL_THRESHOLD,
            DEFAULT_ANTIPODAL_THRESHOLD,
            1e-6,
        )
        .expect("valid thresholds"),
    );
    let (run, _) = simulate(&strict, p, &lp, start, dt, lp.period());
    report("inertial-1e-6", &run);
    let (t, _) = run.failure.clone().expect("the law must stop");
    assert!((t - t_star).abs() < 5e-3);
    assert!(run.max_torque > 1e6, "the command did not diverge: {run:?}");

    for (name, law) in [
        ("lee", LeeController::with_default_gains(p)),
        (
            "lee-full",
            LeeController::with_default_gains(p).with_attitude(LeeAttitude::FullReference),
        ),
    ] {
        let (run, _) = simulate(&law, p, &lp, start, dt, 2.0 * lp.period());
        report(name, &run);
        assert!(
            run.failure.is_none() && run.late_error < 1e-9,
            "{name}: {run:?}"
        );
        let (run, _) = simulate(
            &law,
            p,
            &lp,
            InitialError::paper().body(&lp.at(0.0)),
            dt,
            2.0 * lp.period(),
        );
        report(&format!("{name}/paper-err"), &run);
        assert!(run.failure.is_none(), "{name}: {run:?}");
    }
    // The moving-frame feedbacks fly the same loop through t*.
    let dynamic = DynamicFeedback::new(p, DynamicGains::default());
    let (run, _) = simulate(&dynamic, p, &lp, start, dt, 2.0 * lp.period());
    report("dynamic", &run);
    assert!(run.failure.is_none() && run.late_error < 1e-9);
    let quasi_static = QuasiStaticFeedback::new(p, QuasiStaticGains::default());
    let (run, _) = simulate(&quasi_static, p, &lp, start, dt, 2.0 * lp.period());
    report("quasi-static", &run);
    assert!(run.failure.is_none() && run.late_error < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Singular sets, diagnostics and the no-NaN sweep.

fn expect_singular<T: core::fmt::Debug>(
    result: Result<T, ControlError>,
    expected: Singularity,
    margin: f64,
    tolerance: f64,
) {
    match result {
        Err(ControlError::Singular {
            singularity,
            margin: m,
        }) => {
            assert_eq!(singularity, expected);
            assert!(
                (m - margin).abs() <= tolerance,
                "margin {m:e} vs {margin:e}"
            );
        }
        other => panic!("expected {expected:?} with margin {margin:e}, got {other:?}"),
    }
}

fn hover() -> ReferenceSample {
    ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity())
}

/// A rotation whose first column is `axis` (unit).
fn frame_with_first_axis(axis: &Vector3<f64>) -> Rotation3<f64> {
    let helper = if axis.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    let y = axis.cross(&helper).normalize();
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[*axis, y, axis.cross(&y)]))
}

#[test]
fn lee_singular_sets() {
    let law = LeeController::with_default_gains(vehicle());
    let kx = law.gains().position().coefficients()[0];
    // F_d → 0: a hover reference with the body 9.81/k_x − m̃ above it: ‖A‖ = m̃ exactly.
    for wanted in [0.0, 1e-6, 5e-3, 9e-3] {
        let mut x = RigidBodyState::at_rest(*hover().position());
        x.position_world.z += (G - wanted) / kx;
        expect_singular(
            law.evaluate(0.0, &x, &(), &hover()),
            Singularity::FreeFall,
            wanted,
            1e-14,
        );
    }
    // b₃d ∥ b₁: rotate the reference so that ē_x makes the angle ε with F_d.
    let x = RigidBodyState::at_rest(Vector3::new(0.3, -0.2, 1.1));
    for eps in [0.0, 1e-9, 5e-4, 2e-3] {
        let mut r = hover();
        let n = desired_force(law.gains().position(), &x, &r).normalize();
        let frame = frame_with_first_axis(&n);
        let tilted = frame * exp(&Vector3::new(0.0, 0.0, eps));
        r.world_from_reference = tilted;
        let margin = eps.sin();
        if eps < 1e-3 {
            expect_singular(
                law.evaluate(0.0, &x, &(), &r),
                Singularity::HeadingUndefined,
                margin,
                1e-15,
            );
        } else {
            let out = law.evaluate(0.0, &x, &(), &r).expect("above the threshold");
            assert!((out.diagnostics.singularity_margin - margin).abs() < 1e-15);
        }
        // Full-reference mode has no heading construction: regular, margin 1.
        let full = law.with_attitude(LeeAttitude::FullReference);
        let out = full.evaluate(0.0, &x, &(), &r).expect("regular");
        assert_eq!(out.diagnostics.singularity_margin, 1.0);
    }
    // A 180° attitude error is regular for Lee (e_R = 0 there), and the thrust reverses.
    let mut x = RigidBodyState::at_rest(*hover().position());
    x.world_from_body = hover().world_from_reference * exp(&Vector3::new(PI, 0.0, 0.0));
    let out = law.evaluate(0.0, &x, &(), &hover()).expect("regular");
    assert!(out.wrench.thrust < 0.0 && out.wrench.torque_body.norm() < 1e-12);
    // Larger thresholds move the boundary.
    let strict = law.with_thresholds(BaselineThresholds::new(0.5, 0.1, 0.1).expect("valid"));
    let mut x = RigidBodyState::at_rest(*hover().position());
    x.position_world.z += (G - 0.4) / kx;
    expect_singular(
        strict.evaluate(0.0, &x, &(), &hover()),
        Singularity::FreeFall,
        0.4,
        1e-13,
    );
}

#[test]
fn euler_singular_sets() {
    let law = EulerCascade::with_default_gains(vehicle());
    let exact = law.with_feedforward(EulerFeedforward::Exact);
    let r = hover();
    // Pitch → ±90° (body x axis vertical), with some roll and yaw: margin cos θ ≥ 0.
    for (offset, sign) in [(0.0, 1.0), (1e-9, -1.0), (5e-3, 1.0), (9e-3, -1.0)] {
        let pitch = sign * (FRAC_PI_2 - offset);
        let mut x = RigidBodyState::at_rest(*r.position());
        x.world_from_body =
            rot_z(0.4) * exp(&Vector3::new(0.0, pitch, 0.0)) * exp(&Vector3::new(0.3, 0.0, 0.0));
        for l in [law, exact] {
            expect_singular(
                l.evaluate(0.0, &x, &(), &r),
                Singularity::GimbalLock,
                pitch.cos().abs(),
                1e-12,
            );
        }
    }
    let mut x = RigidBodyState::at_rest(*r.position());
    x.world_from_body = exp(&Vector3::new(0.0, FRAC_PI_2 - 0.05, 0.0));
    let out = law.evaluate(0.0, &x, &(), &r).expect("above the threshold");
    assert!((out.diagnostics.singularity_margin - 0.05f64.sin()).abs() < 1e-12);
    // Free fall of the desired force.
    let kp = law.gains().position().coefficients()[0];
    let mut x = RigidBodyState::at_rest(*r.position());
    x.position_world.z += (G - 2e-3) / kp;
    for l in [law, exact] {
        expect_singular(
            l.evaluate(0.0, &x, &(), &r),
            Singularity::FreeFall,
            2e-3,
            1e-13,
        );
    }
    // The exact feedforward needs the reference yaw: undefined at reference pitch 90°.
    let mut vertical = r;
    vertical.world_from_reference = exp(&Vector3::new(0.0, -FRAC_PI_2, 0.0));
    let x = RigidBodyState::at_rest(*r.position());
    let rho = vertical.world_from_reference.matrix()[(0, 0)]
        .hypot(vertical.world_from_reference.matrix()[(1, 0)]);
    expect_singular(
        exact.evaluate(0.0, &x, &(), &vertical),
        Singularity::HeadingUndefined,
        rho,
        1e-15,
    );
    assert!(law.evaluate(0.0, &x, &(), &vertical).is_ok());
    // ... and cos φ_d: a desired force horizontal and perpendicular to the heading.
    let mut sideways = r;
    sideways.position_derivatives[2] = Vector3::new(0.0, 5.0, 0.0) + r.gravity_world;
    sideways.world_from_reference = Rotation3::identity();
    expect_singular(
        exact.evaluate(0.0, &x, &(), &sideways),
        Singularity::GimbalLock,
        0.0,
        1e-15,
    );
}

#[test]
fn inertial_singular_sets() {
    let law = InertialQuasiStatic::with_default_gains(vehicle());
    let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
    let tilted = |angle: f64| {
        let mut x = RigidBodyState::at_rest(*r.position());
        x.world_from_body = rot_z(0.7) * exp(&Vector3::new(angle, 0.0, 0.0)) * rot_z(-0.2);
        x
    };
    for offset in [0.0, 1e-9, -5e-3, 9e-3] {
        let angle = FRAC_PI_2 + offset;
        expect_singular(
            law.evaluate(0.0, &tilted(angle), &(), &r),
            Singularity::HorizontalThrust,
            angle.cos(),
            1e-15,
        );
    }
    // Inside and beyond: regular, the thrust changes sign with R_zᶻ.
    let inside = law
        .evaluate(0.0, &tilted(FRAC_PI_2 - 0.2), &(), &r)
        .expect("regular");
    let beyond = law
        .evaluate(0.0, &tilted(FRAC_PI_2 + 0.2), &(), &r)
        .expect("regular");
    assert!(inside.wrench.thrust > 0.0 && beyond.wrench.thrust < 0.0);
    assert!((beyond.diagnostics.singularity_margin - (FRAC_PI_2 + 0.2).cos()).abs() < 1e-15);
    // The torsion feedback brings the antipodal set of D along; free fall as in §4.2.
    expect_singular(
        law.evaluate(0.0, &tilted(PI), &(), &r),
        Singularity::AntipodalThrust,
        0.0,
        1e-15,
    );
    let mut falling = r;
    falling.position_derivatives[2] = standard_gravity();
    let x = RigidBodyState::at_rest(*falling.position());
    expect_singular(
        law.evaluate(0.0, &x, &(), &falling),
        Singularity::FreeFall,
        0.0,
        1e-15,
    );
    // With R_R = I the law is the quasi-static one: same wrench for the same problem.
    let qs = QuasiStaticFeedback::new(vehicle(), QuasiStaticGains::default());
    let mut x = tilted(0.4);
    x.position_world += Vector3::new(0.2, -0.1, 0.3);
    x.omega_body = Vector3::new(0.3, -0.2, 0.1);
    let a = law.evaluate(0.0, &x, &(), &r).expect("regular");
    let b = qs.evaluate(0.0, &x, &(), &r).expect("regular");
    assert!((a.wrench.thrust - b.wrench.thrust).abs() < 1e-12);
    assert!((a.wrench.torque_body - b.wrench.torque_body).norm() < 1e-12);
}

/// The diagnostics of every baseline against independent computations on random problems,
/// and the default constructors.
#[test]
fn diagnostics_report_the_documented_quantities() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    let p = vehicle();
    assert_eq!(
        LeeController::with_default_gains(p),
        LeeController::new(p, LeeGains::default())
    );
    assert_eq!(
        EulerCascade::with_default_gains(p),
        EulerCascade::new(p, EulerGains::default())
    );
    assert_eq!(
        InertialQuasiStatic::with_default_gains(p),
        InertialQuasiStatic::new(p, QuasiStaticGains::default())
    );
    let mut seen = [0usize; 5];
    for _ in 0..300 {
        let (x, r, _) = random_problem(&mut rng, 0);
        let d = r.world_from_reference.inverse() * x.world_from_body;
        let tt = TiltTwist::from_rotation(&d).expect("random tilts avoid π");
        let alpha = d[(2, 2)].clamp(-1.0, 1.0).acos();
        let d_bar =
            r.world_from_reference.inverse() * (x.position_world - r.position_derivatives[0]);
        let force = r.position_derivatives[2]
            - r.gravity_world
            - (x.position_world - r.position_derivatives[0]) * 2.25
            - (x.velocity_world - r.position_derivatives[1]) * 3.0;
        let m = x.world_from_body.matrix();
        let check = |g: &Diagnostics, margin: f64, free_fall: f64| {
            assert!((g.tilt_angle - alpha).abs() < 1e-7);
            assert_eq!(g.twist_angle, tt.twist());
            assert!((g.thrust_axis_alignment - d[(2, 2)]).abs() < 1e-15);
            assert!(
                (g.singularity_margin - margin).abs() < 1e-12,
                "{} vs {margin}",
                g.singularity_margin
            );
            assert!((g.free_fall_margin - free_fall).abs() < 1e-12 * free_fall.abs().max(1.0));
            assert!((g.position_error_reference - d_bar).norm() < 1e-12 * d_bar.norm().max(1.0));
        };
        for (i, (_, law)) in baselines().iter().enumerate() {
            let Ok(out) = law.evaluate(0.0, &x, &(), &r) else {
                continue;
            };
            let (margin, free_fall) = match i {
                0 => {
                    let b3 = force.normalize();
                    (
                        b3.cross(&r.world_from_reference.matrix().column(0).into_owned())
                            .norm(),
                        force.norm(),
                    )
                }
                1 => (1.0, force.norm()),
                2 => (m[(2, 2)], out.wrench.thrust / 0.8),
                _ => ((1.0 - m[(2, 0)] * m[(2, 0)]).sqrt(), force.norm()),
            };
            check(&out.diagnostics, margin, free_fall);
            seen[i] += 1;
        }
    }
    assert!(seen.iter().all(|&n| n > 150), "{seen:?}");
}

#[derive(Default, Debug)]
struct Tally {
    ok: usize,
    singular: [usize; 6],
    non_finite: usize,
}

fn singularity_index(s: Singularity) -> usize {
    match s {
        Singularity::FreeFall => 0,
        Singularity::AntipodalThrust => 1,
        Singularity::OrthogonalThrust => 2,
        Singularity::HorizontalThrust => 3,
        Singularity::GimbalLock => 4,
        Singularity::HeadingUndefined => 5,
    }
}

/// One random problem of the sweep, of the given kind: generic (0), near-antipodal D (1), body
/// thrust axis near horizontal (2), near gimbal lock (3), free fall (4), desired force near the
/// reference heading (5), reference near pitch 90° (6), NaN/∞ input (7), overflowing values (8).
fn random_problem(
    rng: &mut Xoshiro256PlusPlus,
    kind: usize,
) -> (RigidBodyState, ReferenceSample, bool) {
    let reference = random_reference(rng);
    let mut r = reference.sample(rng.random_range(0.0..3.0));
    let decade =
        |rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64| 10f64.powf(rng.random_range(lo..hi));
    let sign = |rng: &mut Xoshiro256PlusPlus| {
        if rng.random_range(0.0..1.0) < 0.5 {
            -1.0
        } else {
            1.0
        }
    };
    let yaw = |rng: &mut Xoshiro256PlusPlus| rot_z(rng.random_range(-3.2..3.2));
    let tilt_axis = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        0.0,
    );
    let tilt_axis = if tilt_axis.norm() > 1e-3 {
        tilt_axis.normalize()
    } else {
        Vector3::x()
    };
    let tilt = if kind == 1 {
        PI - decade(rng, -9.0, 0.0)
    } else {
        rng.random_range(0.0..PI)
    };
    let mut world_from_body = r.world_from_reference * exp(&(tilt_axis * tilt)) * yaw(rng);
    let near = |rng: &mut Xoshiro256PlusPlus| FRAC_PI_2 + sign(rng) * decade(rng, -16.0, 0.0);
    match kind {
        2 => world_from_body = yaw(rng) * exp(&Vector3::new(near(rng), 0.0, 0.0)) * yaw(rng),
        3 => {
            world_from_body = yaw(rng)
                * exp(&Vector3::new(0.0, sign(rng) * near(rng), 0.0))
                * exp(&Vector3::new(rng.random_range(-3.2..3.2), 0.0, 0.0));
        }
        6 => {
            r.world_from_reference = yaw(rng) * exp(&Vector3::new(0.0, sign(rng) * near(rng), 0.0))
        }
        _ => {}
    }
    let mut x = RigidBodyState::new(
        r.position_derivatives[0] + random_vector(rng, 2.0),
        r.position_derivatives[1] + random_vector(rng, 2.0),
        world_from_body,
        random_vector(rng, 3.0),
    );
    let mut non_finite = false;
    match kind {
        4 => {
            r.position_derivatives[2] = r.gravity_world;
            let scale = decade(rng, -12.0, -2.0);
            x.position_world = r.position_derivatives[0] + random_vector(rng, scale);
            x.velocity_world = r.position_derivatives[1];
        }
        5 => {
            let n = desired_force(&crate::ScalarGains::default(), &x, &r).normalize();
            let eps = sign(rng) * decade(rng, -16.0, -1.0);
            r.world_from_reference = frame_with_first_axis(&n) * exp(&Vector3::new(0.0, 0.0, eps));
        }
        7 => {
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..3)];
            match rng.random_range(0..6) {
                0 => x.position_world[rng.random_range(0..3)] = bad,
                1 => x.velocity_world[rng.random_range(0..3)] = bad,
                2 => x.omega_body[rng.random_range(0..3)] = bad,
                3 => r.position_derivatives[rng.random_range(0..7)][rng.random_range(0..3)] = bad,
                4 => r.omega_derivatives[rng.random_range(0..4)][rng.random_range(0..3)] = bad,
                _ => {
                    let mut m = x.world_from_body.into_inner();
                    m[(rng.random_range(0..3), rng.random_range(0..3))] = bad;
                    x.world_from_body = Rotation3::from_matrix_unchecked(m);
                }
            }
            non_finite = true;
        }
        8 => {
            let huge = decade(rng, 150.0, 308.0);
            r.position_derivatives[rng.random_range(0..7)][rng.random_range(0..3)] =
                sign(rng) * huge;
            r.omega_derivatives[rng.random_range(0..4)][rng.random_range(0..3)] =
                sign(rng) * huge.sqrt();
            x.omega_body[rng.random_range(0..3)] = sign(rng) * huge.sqrt();
        }
        _ => {}
    }
    (x, r, non_finite)
}

/// Test (d): 3.6·10⁴ random problems into each of the five baseline configurations, among them
/// every near-singular kind, NaN/∞ inputs and overflowing values: every result is a finite
/// output (wrench and diagnostics) or a typed error, and every singular set is reached.
#[test]
fn no_nan_ever_leaves_a_baseline() {
    let laws = baselines();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2025);
    let mut tallies: Vec<Tally> = laws.iter().map(|_| Tally::default()).collect();
    let problems = 36_000;
    for i in 0..problems {
        let (x, r, non_finite) = random_problem(&mut rng, i % 9);
        for ((_, law), tally) in laws.iter().zip(tallies.iter_mut()) {
            match law.evaluate(0.0, &x, &(), &r) {
                Ok(out) => {
                    assert!(!non_finite, "a non-finite input was accepted: {out:?}");
                    assert_finite(&out);
                    tally.ok += 1;
                }
                Err(ControlError::Singular {
                    singularity,
                    margin,
                }) => {
                    assert!(!non_finite && !margin.is_nan());
                    tally.singular[singularity_index(singularity)] += 1;
                }
                Err(ControlError::NonFinite { .. }) => tally.non_finite += 1,
                Err(e @ ControlError::ReferenceOrder { .. }) => {
                    panic!("every sample here is complete: {e}")
                }
            }
        }
    }
    for ((name, _), t) in laws.iter().zip(&tallies) {
        eprintln!("no-NaN sweep {name:>11}: {t:?}");
    }
    for ((name, _), t) in laws.iter().zip(&tallies) {
        assert_eq!(
            t.ok + t.singular.iter().sum::<usize>() + t.non_finite,
            problems
        );
        assert!(t.ok > problems / 3 && t.non_finite > problems / 10);
        // Lee's full-reference mode has no singular set at all.
        let free_falls = t.singular[singularity_index(Singularity::FreeFall)];
        assert!(
            *name == "lee-full" || free_falls > 100,
            "{name}: free fall not reached"
        );
    }
    let reached = |law: usize, s: Singularity| tallies[law].singular[singularity_index(s)] > 100;
    assert!(reached(0, Singularity::HeadingUndefined));
    assert!(reached(2, Singularity::HorizontalThrust) && reached(2, Singularity::AntipodalThrust));
    assert!(reached(3, Singularity::GimbalLock) && reached(4, Singularity::GimbalLock));
    assert!(reached(4, Singularity::HeadingUndefined));
}

fn assert_finite(out: &ControlOutput<()>) {
    let d = &out.diagnostics;
    assert!(out.wrench.is_finite(), "{out:?}");
    assert!(
        [
            d.tilt_angle,
            d.twist_angle,
            d.thrust_axis_alignment,
            d.free_fall_margin,
            d.singularity_margin
        ]
        .iter()
        .chain(d.position_error_reference.iter())
        .all(|v| v.is_finite()),
        "{d:?}"
    );
}

/// Every baseline says it needs only a snap-order sample, and gives the same command from one
/// (ω̄̈_R, ω̄⃛_R, r_R⁽⁵⁾, r_R⁽⁶⁾ zeroed) as from the full sample, on seeded regular problems.
#[test]
fn baselines_need_only_a_snap_order_reference() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(99);
    let mut compared = 0;
    for _ in 0..200 {
        let (x, full, _) = random_problem(&mut rng, 0);
        let mut snap = full;
        snap.order = aerobat_core::ReferenceOrder::Snap;
        snap.omega_derivatives[2..].fill(Vector3::zeros());
        snap.position_derivatives[5..].fill(Vector3::zeros());
        for (name, law) in &baselines() {
            assert_eq!(
                law.reference_order(),
                aerobat_core::ReferenceOrder::Snap,
                "{name}"
            );
            match (
                law.evaluate(0.0, &x, &(), &full),
                law.evaluate(0.0, &x, &(), &snap),
            ) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a.wrench, b.wrench, "{name}");
                    compared += 1;
                }
                (Err(a), Err(b)) => assert_eq!(a, b, "{name}"),
                (a, b) => panic!("{name}: {a:?} vs {b:?}"),
            }
        }
    }
    assert!(compared > 500, "only {compared} regular evaluations");
}
