//! Test-only building blocks written independently of the laws: a closed-form synthetic
//! reference with every derivative, a rigid-body plant, a Lie-group RK4 (RKMK) step, finite
//! difference weights, the transport matrices M_k in explicit form, and the solution of a linear
//! error ODE by a matrix exponential.

use aerobat_core::{
    ControlError, Controller, ReferenceSample, RigidBodyParams, RigidBodyState, RigidBodyTangent,
    State, Tangent, Wrench, standard_gravity,
};
use aerobat_so3::{exp, hat};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, SMatrix, SVector, Vector3};

/// r_R(t) = offset + Σ amplitudeᵢ sin(frequencyᵢ t + phaseᵢ) eᵢ + linear·t + quadratic·t²,
/// R_R(t) = exp(t·hat a)·exp(θ(t)·hat c)·C with θ(t) = θ₀ sin(ν t + φ) + θ₁ t.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SyntheticReference {
    pub offset: Vector3<f64>,
    pub amplitude: Vector3<f64>,
    pub frequency: Vector3<f64>,
    pub phase: Vector3<f64>,
    pub linear: Vector3<f64>,
    pub quadratic: Vector3<f64>,
    pub yaw_axis: Vector3<f64>,
    pub nod_axis: Vector3<f64>,
    pub nod_amplitude: f64,
    pub nod_frequency: f64,
    pub nod_phase: f64,
    pub nod_rate: f64,
    pub constant: Rotation3<f64>,
    pub gravity: Vector3<f64>,
}

impl SyntheticReference {
    /// A wavy, yawing, nodding reference whose attitude is not the flat one of its position.
    pub fn wavy() -> Self {
        Self {
            offset: Vector3::new(0.3, -0.2, 1.0),
            amplitude: Vector3::new(1.0, 0.8, 0.3),
            frequency: Vector3::new(0.8, 0.6, 1.1),
            phase: Vector3::new(0.1, 0.7, -0.4),
            linear: Vector3::new(0.2, 0.0, 0.1),
            quadratic: Vector3::new(0.0, 0.02, -0.01),
            yaw_axis: Vector3::new(0.02, -0.03, 0.5),
            nod_axis: Vector3::new(0.8, 0.6, 0.0),
            nod_amplitude: 0.35,
            nod_frequency: 1.3,
            nod_phase: 0.3,
            nod_rate: 0.0,
            constant: exp(&Vector3::new(0.1, -0.05, 0.4)),
            gravity: standard_gravity(),
        }
    }

    /// A faster version of [`Self::wavy`] (accelerations of several m/s², attitude rates of
    /// ≈ 1–2 rad/s), for which RK4's truncation error dominates rounding at dt = 1e-3.
    pub fn fast() -> Self {
        Self {
            amplitude: Vector3::new(1.0, 0.8, 0.4),
            frequency: Vector3::new(2.0, 2.5, 1.8),
            yaw_axis: Vector3::new(0.1, -0.05, 1.0),
            nod_amplitude: 0.4,
            nod_frequency: 2.0,
            ..Self::wavy()
        }
    }

    /// A horizontal circle of radius ρ = g tan φ/Ω² at rate Ω with the flat (consistent)
    /// attitude R_R = Rz(Ωt)·Rx(φ): thrust axis tilted by φ towards the centre.
    pub fn consistent_circle(rate: f64, tilt: f64) -> Self {
        let g = 9.81;
        let radius = g * tilt.tan() / (rate * rate);
        Self {
            offset: Vector3::new(0.0, 0.0, 2.0),
            amplitude: Vector3::new(radius, radius, 0.0),
            frequency: Vector3::new(rate, rate, 0.0),
            phase: Vector3::new(core::f64::consts::PI, core::f64::consts::FRAC_PI_2, 0.0),
            linear: Vector3::zeros(),
            quadratic: Vector3::zeros(),
            yaw_axis: Vector3::new(0.0, 0.0, rate),
            nod_axis: Vector3::x(),
            nod_amplitude: 0.0,
            nod_frequency: 0.0,
            nod_phase: 0.0,
            nod_rate: 0.0,
            constant: exp(&Vector3::new(tilt, 0.0, 0.0)),
            gravity: Vector3::new(0.0, 0.0, -g),
        }
    }

    /// r_R⁽ᵏ⁾(t).
    pub fn position_derivative(&self, t: f64, k: usize) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for i in 0..3 {
            let w = self.frequency[i];
            let angle = w * t + self.phase[i] + k as f64 * core::f64::consts::FRAC_PI_2;
            out[i] = self.amplitude[i] * w.powi(k as i32) * angle.sin();
        }
        match k {
            0 => out + self.offset + self.linear * t + self.quadratic * (t * t),
            1 => out + self.linear + self.quadratic * (2.0 * t),
            2 => out + self.quadratic * 2.0,
            _ => out,
        }
    }

    /// θ⁽ᵏ⁾(t).
    fn nod(&self, t: f64, k: usize) -> f64 {
        let angle =
            self.nod_frequency * t + self.nod_phase + k as f64 * core::f64::consts::FRAC_PI_2;
        let s = self.nod_amplitude * self.nod_frequency.powi(k as i32) * angle.sin();
        match k {
            0 => s + self.nod_rate * t,
            1 => s + self.nod_rate,
            _ => s,
        }
    }

    /// R_R(t).
    pub fn attitude(&self, t: f64) -> Rotation3<f64> {
        exp(&(self.yaw_axis * t)) * exp(&(self.nod_axis * self.nod(t, 0))) * self.constant
    }

    /// ω̄_R and its first three derivatives (reference coordinates), in closed form:
    /// with v = E₂ᵀa (E₂ = exp(θ ĉ)), ω̄ = Cᵀ(v + θ̇c), v̇ = −θ̇ĉv, v̈ = −θ̈ĉv + θ̇²ĉ²v,
    /// v⃛ = −θ⃛ĉv + 3θ̇θ̈ĉ²v − θ̇³ĉ³v.
    pub fn omega(&self, t: f64) -> [Vector3<f64>; 4] {
        let th: [f64; 5] = core::array::from_fn(|k| self.nod(t, k));
        let ch = hat(&self.nod_axis);
        let v = exp(&(self.nod_axis * th[0])).inverse() * self.yaw_axis;
        let cv = ch * v;
        let c2v = ch * cv;
        let c3v = ch * c2v;
        let c = &self.nod_axis;
        let ct = self.constant.inverse();
        [
            ct * (v + c * th[1]),
            ct * (-cv * th[1] + c * th[2]),
            ct * (-cv * th[2] + c2v * (th[1] * th[1]) + c * th[3]),
            ct * (-cv * th[3] + c2v * (3.0 * th[1] * th[2]) - c3v * th[1].powi(3) + c * th[4]),
        ]
    }

    /// The full reference sample at t.
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let position_derivatives: [Vector3<f64>; 7] =
            core::array::from_fn(|k| self.position_derivative(t, k));
        let u = position_derivatives[2] - self.gravity;
        let u1 = position_derivatives[3];
        let u2 = position_derivatives[4];
        let s = u.norm();
        let s1 = u.dot(&u1) / s;
        let s2 = (u1.dot(&u1) + u.dot(&u2) - s1 * s1) / s;
        ReferenceSample {
            t,
            position_derivatives,
            world_from_reference: self.attitude(t),
            omega_derivatives: self.omega(t),
            specific_thrust: [s, s1, s2],
            gravity_world: self.gravity,
            order: aerobat_core::ReferenceOrder::Full,
        }
    }
}

/// The transport matrices M_k = R_Rᵀ R_R⁽ᵏ⁾, k = 0…4, written out with A = hat ω̄, B = hat ω̄̇,
/// C = hat ω̄̈, E = hat ω̄⃛: M₂ = B + A², M₃ = C + BA + 2AB + A³,
/// M₄ = E + CA + 3AC + 3B² + BA² + 2ABA + 3A²B + A⁴.
pub(crate) fn transport_matrices(w: &[Vector3<f64>; 4]) -> [Matrix3<f64>; 5] {
    let a = hat(&w[0]);
    let b = hat(&w[1]);
    let c = hat(&w[2]);
    let e = hat(&w[3]);
    let a2 = a * a;
    [
        Matrix3::identity(),
        a,
        b + a2,
        c + b * a + a * b * 2.0 + a2 * a,
        e + c * a + a * c * 3.0 + b * b * 3.0 + b * a2 + a * b * a * 2.0 + a2 * b * 3.0 + a2 * a2,
    ]
}

/// Weights wᵢ of the central finite-difference stencil on offsets −p…p (in units of h) for the
/// n-th derivative, exact for polynomials of degree 2p (solved from the moment conditions).
pub(crate) fn fd_weights(order: usize, half_width: usize) -> Vec<f64> {
    let n = 2 * half_width + 1;
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut factorial = 1.0;
    for j in 0..n {
        if j > 0 {
            factorial *= j as f64;
        }
        for (col, k) in (-(half_width as i64)..=half_width as i64).enumerate() {
            a[(j, col)] = (k as f64).powi(j as i32) / factorial;
        }
    }
    let mut rhs = DVector::<f64>::zeros(n);
    rhs[order] = 1.0;
    a.lu()
        .solve(&rhs)
        .expect("a Vandermonde system on distinct nodes is regular")
        .iter()
        .copied()
        .collect()
}

/// The `order`-th derivative of `f` at `t` by the central stencil of half-width 4 and step h.
pub(crate) fn fd_derivative<T>(f: impl Fn(f64) -> T, t: f64, h: f64, order: usize) -> T
where
    T: core::ops::Add<Output = T> + core::ops::Mul<f64, Output = T>,
{
    let weights = fd_weights(order, 4);
    let scale = 1.0 / h.powi(order as i32);
    let mut acc: Option<T> = None;
    for (i, w) in weights.iter().enumerate() {
        let k = i as f64 - 4.0;
        let term = f(t + k * h) * (w * scale);
        acc = Some(match acc {
            None => term,
            Some(a) => a + term,
        });
    }
    acc.expect("the stencil has nine points")
}

/// The rigid body Σ: m r̈ = m g + R e₃ f, Ṙ = R hat ω, Θω̇ + ω × Θω = τ.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RigidBodyPlant {
    pub params: RigidBodyParams,
    pub gravity: Vector3<f64>,
}

impl RigidBodyPlant {
    pub fn derivative(&self, x: &RigidBodyState, w: &Wrench) -> RigidBodyTangent {
        let theta = self.params.inertia();
        let om = &x.omega_body;
        RigidBodyTangent {
            velocity_world: x.velocity_world,
            acceleration_world: self.gravity
                + x.thrust_axis_world() * (w.thrust / self.params.mass()),
            omega_body: *om,
            angular_acceleration_body: self.params.inertia_inverse()
                * (w.torque_body - om.cross(&(theta * om))),
        }
    }
}

/// One RKMK4 step of x' = f(t, x) for states retracted on the right, x ⊕ θ = x·exp(θ):
/// stages x ⊕ h/2·k₁, x ⊕ (h/2·k₂ + s·h²/8·[k₁, k₂]), x ⊕ h·k₃, and the update
/// x ⊕ (h/6·(k₁ + 2k₂ + 2k₃ + k₄) + s·h²/12·[k₁, k₄]). `sign` is s.
pub(crate) fn rkmk4_step<S: State, E>(
    x: &S,
    t: f64,
    h: f64,
    sign: f64,
    f: &impl Fn(f64, &S) -> Result<S::Tangent, E>,
) -> Result<S, E> {
    let k1 = f(t, x)?;
    let k2 = f(t + 0.5 * h, &x.retract(&k1, 0.5 * h))?;
    let mut inc3 = k2.clone();
    inc3.scale(0.5 * h);
    inc3.add_scaled(sign * h * h / 8.0, &k1.bracket(&k2));
    let k3 = f(t + 0.5 * h, &x.retract(&inc3, 1.0))?;
    let k4 = f(t + h, &x.retract(&k3, h))?;
    let mut inc = k1.clone();
    inc.scale(h / 6.0);
    inc.add_scaled(h / 3.0, &k2);
    inc.add_scaled(h / 3.0, &k3);
    inc.add_scaled(h / 6.0, &k4);
    inc.add_scaled(sign * h * h / 12.0, &k1.bracket(&k4));
    let mut next = x.retract(&inc, 1.0);
    next.normalize();
    Ok(next)
}

/// The sign of the commutator corrections that makes [`rkmk4_step`] 4th order for our
/// right retraction (established by `rkmk_sign_gives_fourth_order`).
pub(crate) const RKMK_SIGN: f64 = 1.0;

/// The closed loop of `plant` and `law` against `reference` as one state (body, controller).
pub(crate) fn closed_loop_derivative<C: Controller>(
    plant: &RigidBodyPlant,
    law: &C,
    reference: &SyntheticReference,
    t: f64,
    s: &(RigidBodyState, C::State),
) -> Result<(RigidBodyTangent, <C::State as State>::Tangent), ControlError> {
    let r = reference.sample(t);
    let out = law.evaluate(t, &s.0, &s.1, &r)?;
    Ok((plant.derivative(&s.0, &out.wrench), out.state_derivative))
}

/// exp(A·t) for a small square matrix by scaling and squaring of its Taylor series.
pub(crate) fn expm<const N: usize>(a: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let norm = a.abs().row_sum().max();
    let mut squarings = 0;
    let mut scaled = *a;
    let mut size = norm;
    while size > 0.25 {
        scaled /= 2.0;
        size /= 2.0;
        squarings += 1;
    }
    let mut term = SMatrix::<f64, N, N>::identity();
    let mut sum = term;
    for k in 1..30 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// The companion matrix of y⁽ᴺ⁾ = −Σ cᵢ y⁽ⁱ⁾ acting on (y, ẏ, …, y⁽ᴺ⁻¹⁾).
pub(crate) fn companion<const N: usize>(c: &[f64; N]) -> SMatrix<f64, N, N> {
    let mut a = SMatrix::<f64, N, N>::zeros();
    for i in 0..N - 1 {
        a[(i, i + 1)] = 1.0;
    }
    for (i, ci) in c.iter().enumerate() {
        a[(N - 1, i)] = -ci;
    }
    a
}

/// The solution y(t) of y⁽ᴺ⁾ + Σ cᵢ y⁽ⁱ⁾ = 0 from the initial jet `y0`.
pub(crate) fn linear_solution<const N: usize>(c: &[f64; N], y0: &SVector<f64, N>, t: f64) -> f64 {
    (expm(&(companion(c) * t)) * y0)[0]
}

/// A uniformly random vector in [−scale, scale]³.
pub(crate) fn random_vector(
    rng: &mut rand_xoshiro::Xoshiro256PlusPlus,
    scale: f64,
) -> Vector3<f64> {
    use rand::RngExt;
    Vector3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

/// A random synthetic reference (attitude unrelated to the position's thrust direction).
pub(crate) fn random_reference(rng: &mut rand_xoshiro::Xoshiro256PlusPlus) -> SyntheticReference {
    use rand::RngExt;
    SyntheticReference {
        offset: random_vector(rng, 3.0),
        amplitude: random_vector(rng, 2.0),
        frequency: random_vector(rng, 1.5),
        phase: random_vector(rng, 3.0),
        linear: random_vector(rng, 1.0),
        quadratic: random_vector(rng, 0.3),
        yaw_axis: random_vector(rng, 1.0),
        nod_axis: random_vector(rng, 1.0),
        nod_amplitude: rng.random_range(0.0..1.0),
        nod_frequency: rng.random_range(0.0..2.0),
        nod_phase: rng.random_range(-3.0..3.0),
        nod_rate: rng.random_range(-0.5..0.5),
        constant: exp(&random_vector(rng, 3.0)),
        gravity: standard_gravity(),
    }
}
