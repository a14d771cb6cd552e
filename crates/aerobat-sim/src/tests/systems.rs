//! Test-only systems: a rigid-body plant (thrust along body z, diagonal inertia, "+" rotor
//! allocation for the actuation report), a static geometric PD controller, a dynamic controller
//! whose state is a double integrator, wrappers that fail on purpose, and analytic references.

use aerobat_core::{
    Actuation, ControlError, ControlOutput, Controller, Diagnostics, Plant, PlantOutput, Reference,
    ReferenceError, ReferenceOrder, ReferenceSample, RigidBodyParams, RigidBodyState,
    RigidBodyTangent, Singularity, Wrench, standard_gravity,
};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3};

/// The quadrotor rigid body Σ: v̇ = g + R e_z f/m, Ṙ = R hat ω, Θω̇ = τ − ω × Θω. The command is
/// applied unchanged (so closed forms hold); `actuation` reports the rotor forces of the "+"
/// allocation and how far they leave [0, rotor_force_max].
#[derive(Debug, Clone, Copy)]
pub struct TestPlant {
    pub params: RigidBodyParams,
    pub gravity: Vector3<f64>,
    pub arm: f64,
    pub torque_coefficient: f64,
    pub rotor_force_max: f64,
    /// The derivative turns NaN from this time on.
    pub nan_after: Option<f64>,
}

impl TestPlant {
    pub fn quad(mass: f64) -> Self {
        Self {
            params: RigidBodyParams::diagonal(mass, [0.005, 0.006, 0.009])
                .expect("valid test inertia"),
            gravity: standard_gravity(),
            arm: 0.2,
            torque_coefficient: 0.02,
            rotor_force_max: 1e3,
            nan_after: None,
        }
    }

    /// A body in zero gravity.
    pub fn torque_free(moments: [f64; 3]) -> Self {
        Self {
            params: RigidBodyParams::diagonal(1.0, moments).expect("valid test inertia"),
            gravity: Vector3::zeros(),
            ..Self::quad(1.0)
        }
    }
}

impl Plant for TestPlant {
    type State = RigidBodyState;

    fn initial_state(&self, rigid_body: &RigidBodyState, _: &Wrench) -> RigidBodyState {
        *rigid_body
    }

    fn derivative(&self, t: f64, x: &RigidBodyState, w: &Wrench) -> RigidBodyTangent {
        let theta = self.params.inertia();
        let omega = &x.omega_body;
        let mut dx = RigidBodyTangent {
            velocity_world: x.velocity_world,
            acceleration_world: self.gravity
                + x.thrust_axis_world() * (w.thrust / self.params.mass()),
            omega_body: *omega,
            angular_acceleration_body: self.params.inertia_inverse()
                * (w.torque_body - omega.cross(&(theta * omega))),
        };
        if self.nan_after.is_some_and(|t_nan| t >= t_nan) {
            dx.acceleration_world.x = f64::NAN;
        }
        dx
    }

    fn output(&self, _t: f64, x: &RigidBodyState) -> PlantOutput {
        PlantOutput::full_state(*x)
    }

    fn actuation(&self, _t: f64, _x: &RigidBodyState, w: &Wrench) -> Actuation {
        let (f, tau) = (w.thrust, &w.torque_body);
        let (a, b) = (self.arm, self.torque_coefficient);
        let rotor_forces = [
            f / 4.0 + tau.z / (4.0 * b) + tau.x / (2.0 * a),
            f / 4.0 + tau.z / (4.0 * b) - tau.x / (2.0 * a),
            f / 4.0 - tau.z / (4.0 * b) + tau.y / (2.0 * a),
            f / 4.0 - tau.z / (4.0 * b) - tau.y / (2.0 * a),
        ];
        let saturation = rotor_forces
            .iter()
            .map(|&force| (force - self.rotor_force_max).max(-force))
            .fold(0.0, f64::max);
        Actuation {
            wrench: *w,
            rotor_forces,
            saturation,
        }
    }
}

/// Diagnostics from the measured state and the reference.
fn diagnostics(x: &RigidBodyState, r: &ReferenceSample, free_fall_margin: f64) -> Diagnostics {
    let d = r.world_from_reference.inverse() * x.world_from_body;
    let dm = d.matrix();
    Diagnostics {
        tilt_angle: aerobat_so3::tilt_angle(&d),
        twist_angle: aerobat_so3::TiltTwist::from_rotation(&d).map_or(0.0, |tt| tt.twist()),
        thrust_axis_alignment: dm[(2, 2)],
        free_fall_margin,
        singularity_margin: 1.0 + dm[(2, 2)],
        position_error_reference: r
            .world_from_reference
            .inverse_transform_vector(&(x.position_world - r.position())),
    }
}

/// Static geometric PD (Lee-like, without angular-velocity feedforward): desired specific force
/// a = r̈_R − g − kp d − kv ḋ, thrust m⟨a, R e_z⟩, attitude R_d from a and R_R e_x, torque
/// Θ(−kr e_R − kw ω) + ω × Θω.
#[derive(Debug, Clone, Copy)]
pub struct GeometricPd {
    pub params: RigidBodyParams,
    pub kp: f64,
    pub kv: f64,
    pub kr: f64,
    pub kw: f64,
    /// Below this ‖a‖ (m/s²) the law reports free fall.
    pub free_fall_threshold: f64,
}

impl GeometricPd {
    pub fn new(params: RigidBodyParams) -> Self {
        Self {
            params,
            kp: 6.0,
            kv: 5.0,
            kr: 100.0,
            kw: 20.0,
            free_fall_threshold: 1e-3,
        }
    }
}

impl Controller for GeometricPd {
    type State = ();

    fn initial_state(&self, _: f64, _: &RigidBodyState, _: &ReferenceSample) {}

    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        _: &(),
        r: &ReferenceSample,
    ) -> Result<ControlOutput<()>, ControlError> {
        let d = x.position_world - r.position();
        let dd = x.velocity_world - r.velocity();
        let a = r.acceleration() - r.gravity_world - d * self.kp - dd * self.kv;
        let norm = a.norm();
        if !(norm >= self.free_fall_threshold) {
            return Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                margin: norm,
            });
        }
        let b3 = a / norm;
        let x_ref = r.world_from_reference * Vector3::x();
        let b2 = b3.cross(&x_ref);
        let n2 = b2.norm();
        if n2 < 1e-6 {
            return Err(ControlError::Singular {
                singularity: Singularity::HeadingUndefined,
                margin: n2,
            });
        }
        let b2 = b2 / n2;
        let b1 = b2.cross(&b3);
        let rd = Matrix3::from_columns(&[b1, b2, b3]);
        let rm = x.world_from_body.matrix();
        let e_r = aerobat_so3::vee(&(rd.transpose() * rm - rm.transpose() * rd)) * 0.5;
        let theta = self.params.inertia();
        let omega = &x.omega_body;
        let torque = theta * (-e_r * self.kr - omega * self.kw) + omega.cross(&(theta * omega));
        let thrust = self.params.mass() * a.dot(&x.thrust_axis_world());
        Ok(ControlOutput {
            wrench: Wrench::new(thrust, torque),
            state_derivative: (),
            diagnostics: diagnostics(x, r, norm),
        })
    }
}

/// A dynamic vertical controller with a double-integrator state ξ = (ξ₁, ξ₂) (specific thrust
/// and its rate, like the dynamic feedback's): thrust m ξ₁, no torque, ξ̇ = (ξ₂, u) with
/// u = −k₀e − k₁ė − k₂(ξ₁ − g) − k₃ξ₂ + jerk_rate (e = z − z_R). With gains (24, 50, 35, 10)
/// the error obeys e⁗ + 10e‴ + 35ë + 50ė + 24e = 0 (poles −1, −2, −3, −4).
#[derive(Debug, Clone, Copy)]
pub struct ChainController {
    pub mass: f64,
    pub gains: [f64; 4],
    /// A constant added to u, m/s⁴.
    pub jerk_rate: f64,
    /// Override `advance_held` with the exact double-integrator update.
    pub exact_hold: bool,
}

impl ChainController {
    pub const POLES_1234: [f64; 4] = [24.0, 50.0, 35.0, 10.0];

    fn input(&self, x: &RigidBodyState, z: &Vector2<f64>, r: &ReferenceSample) -> f64 {
        let g = r.gravity_world.norm();
        let e = x.position_world.z - r.position().z;
        let de = x.velocity_world.z - r.velocity().z;
        let k = &self.gains;
        -k[0] * e - k[1] * de - k[2] * (z[0] - g) - k[3] * z[1] + self.jerk_rate
    }
}

impl Controller for ChainController {
    type State = Vector2<f64>;

    fn initial_state(&self, _: f64, _: &RigidBodyState, r: &ReferenceSample) -> Vector2<f64> {
        Vector2::new(r.gravity_world.norm(), 0.0)
    }

    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        z: &Vector2<f64>,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<Vector2<f64>>, ControlError> {
        let u = self.input(x, z, r);
        Ok(ControlOutput {
            wrench: Wrench::thrust_only(self.mass * z[0]),
            state_derivative: Vector2::new(z[1], u),
            diagnostics: diagnostics(x, r, z[0]),
        })
    }

    fn advance_held(
        &self,
        z: &Vector2<f64>,
        output: &ControlOutput<Vector2<f64>>,
        h: f64,
    ) -> Vector2<f64> {
        if self.exact_hold {
            let u = output.state_derivative[1];
            Vector2::new(z[0] + h * z[1] + 0.5 * h * h * u, z[1] + h * u)
        } else {
            z + output.state_derivative * h
        }
    }
}

/// No wrench at all.
#[derive(Debug, Clone, Copy)]
pub struct ZeroWrench;

impl Controller for ZeroWrench {
    type State = ();
    fn initial_state(&self, _: f64, _: &RigidBodyState, _: &ReferenceSample) {}
    fn evaluate(
        &self,
        _t: f64,
        x: &RigidBodyState,
        _: &(),
        r: &ReferenceSample,
    ) -> Result<ControlOutput<()>, ControlError> {
        Ok(ControlOutput {
            wrench: Wrench::default(),
            state_derivative: (),
            diagnostics: diagnostics(x, r, 1.0),
        })
    }
}

/// `inner`, but singular (free fall, margin 0) from `t_fail` on.
#[derive(Debug, Clone, Copy)]
pub struct FailAfter<C> {
    pub inner: C,
    pub t_fail: f64,
}

impl<C: Controller> Controller for FailAfter<C> {
    type State = C::State;
    fn initial_state(&self, t: f64, x: &RigidBodyState, r: &ReferenceSample) -> C::State {
        self.inner.initial_state(t, x, r)
    }
    fn evaluate(
        &self,
        t: f64,
        x: &RigidBodyState,
        z: &C::State,
        r: &ReferenceSample,
    ) -> Result<ControlOutput<C::State>, ControlError> {
        if t >= self.t_fail {
            return Err(ControlError::Singular {
                singularity: Singularity::FreeFall,
                margin: 0.0,
            });
        }
        self.inner.evaluate(t, x, z, r)
    }
}

/// The reference thrust frame for an acceleration: ē_z along r̈ − g, ē_x from world x.
fn thrust_frame(acceleration: &Vector3<f64>, gravity: &Vector3<f64>) -> Rotation3<f64> {
    let ez = (acceleration - gravity).normalize();
    let ey = ez.cross(&Vector3::x()).normalize();
    let ex = ey.cross(&ez);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[ex, ey, ez]))
}

/// A horizontal circle r_R = (ρ cos ωt, ρ sin ωt, height) with its derivatives to order 6; R_R
/// from the thrust direction and world x. The ω̄_R fields are zero (no test controller uses them).
#[derive(Debug, Clone, Copy)]
pub struct Circle {
    pub radius: f64,
    pub rate: f64,
    pub height: f64,
}

impl Reference for Circle {
    fn sample_into(
        &self,
        t: f64,
        _order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        *out = self.at(t)?;
        Ok(())
    }
}

impl Circle {
    /// The (full) sample at `t`.
    fn at(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        let g = standard_gravity();
        let mut p = [Vector3::zeros(); 7];
        let (s, c) = (self.rate * t).sin_cos();
        // dⁿ/dtⁿ (cos, sin)(ωt) = ωⁿ (cos, sin)(ωt + nπ/2)
        let mut base = [c, s];
        for (n, pn) in p.iter_mut().enumerate() {
            let scale = self.radius * self.rate.powi(n as i32);
            *pn = Vector3::new(scale * base[0], scale * base[1], 0.0);
            base = [-base[1], base[0]];
        }
        p[0].z = self.height;
        let frame = thrust_frame(&p[2], &g);
        Ok(ReferenceSample {
            t,
            position_derivatives: p,
            world_from_reference: frame,
            omega_derivatives: [Vector3::zeros(); 4],
            specific_thrust: [(p[2] - g).norm(), 0.0, 0.0],
            gravity_world: g,
            order: aerobat_core::ReferenceOrder::Full,
        })
    }
}

/// Vertical r_R = (0, 0, −g t³/6): r̈_R − g = g(1 − t)e_z reaches free fall at t = 1 s. Errors
/// with `ReferenceError::FreeFall` once ‖r̈_R − g‖ < `margin`.
#[derive(Debug, Clone, Copy)]
pub struct RampToFreeFall {
    pub margin: f64,
}

impl Reference for RampToFreeFall {
    fn sample_into(
        &self,
        t: f64,
        _order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        *out = self.at(t)?;
        Ok(())
    }
}

impl RampToFreeFall {
    /// The (full) sample at `t`.
    fn at(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        let g = standard_gravity();
        let gz = g.z.abs();
        let mut p = [Vector3::zeros(); 7];
        p[0].z = -gz * t.powi(3) / 6.0;
        p[1].z = -gz * t * t / 2.0;
        p[2].z = -gz * t;
        p[3].z = -gz;
        let margin = (p[2] - g).norm();
        if margin < self.margin {
            return Err(ReferenceError::FreeFall { t, margin });
        }
        Ok(ReferenceSample {
            t,
            position_derivatives: p,
            world_from_reference: Rotation3::identity(),
            omega_derivatives: [Vector3::zeros(); 4],
            specific_thrust: [margin, -gz, 0.0],
            gravity_world: g,
            order: aerobat_core::ReferenceOrder::Full,
        })
    }
}

/// A hover reference whose samples turn NaN from `t_nan` on (a broken planner).
#[derive(Debug, Clone, Copy)]
pub struct NanAfter {
    pub t_nan: f64,
}

impl Reference for NanAfter {
    fn sample_into(
        &self,
        t: f64,
        _order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        *out = self.at(t)?;
        Ok(())
    }
}

impl NanAfter {
    /// The (full) sample at `t`.
    fn at(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        let mut r = ReferenceSample::hover(t, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
        if t >= self.t_nan {
            r.position_derivatives[0].x = f64::NAN;
        }
        Ok(r)
    }
}

pub fn hover_at(z: f64) -> ReferenceSample {
    ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, z), 0.0, standard_gravity())
}

/// A tilted, spinning, displaced initial state around (0.5, 0, 1).
pub fn perturbed_start() -> RigidBodyState {
    RigidBodyState::new(
        Vector3::new(0.8, -0.2, 1.1),
        Vector3::new(0.1, 0.3, -0.2),
        aerobat_so3::exp(&Vector3::new(0.3, -0.2, 0.5)),
        Vector3::new(0.5, -0.3, 1.0),
    )
}

/// A distance between rigid-body states: max of the position, velocity, attitude (angle of
/// R₁ᵀR₂) and body-rate differences.
pub fn distance(a: &RigidBodyState, b: &RigidBodyState) -> f64 {
    let angle = aerobat_so3::log(&(a.world_from_body.inverse() * b.world_from_body)).norm();
    (a.position_world - b.position_world)
        .norm()
        .max((a.velocity_world - b.velocity_world).norm())
        .max(angle)
        .max((a.omega_body - b.omega_body).norm())
}
