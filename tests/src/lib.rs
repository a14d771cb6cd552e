//! Shared helpers of the end-to-end tests: the closed-form solution of a designed linear error
//! ODE (companion matrix exponential), against which the simulated errors are compared.

use nalgebra::{SMatrix, SVector};

pub mod rate_loop;
pub mod single;

/// The solution x(t) of the monic linear ODE x⁽ⁿ⁾ + cₙ₋₁ x⁽ⁿ⁻¹⁾ + … + c₀ x = 0 (`coefficients` = c₀ … cₙ₋₁) with initial
/// derivatives `initial` = (x, ẋ, …, x⁽ⁿ⁻¹⁾)(0), evaluated at `t` through the exponential of
/// the companion matrix (scaling and squaring of a degree-20 Taylor series, ≈ 1e-14 relative).
///
/// # Example
/// ```
/// use aerobat_tests::linear_ode_solution;
/// // ẍ + 3ẋ + 2x = 0, x(0) = 1, ẋ(0) = 0  →  x = 2e^{−t} − e^{−2t}
/// let x = linear_ode_solution::<2>(&[2.0, 3.0], &[1.0, 0.0], 0.7);
/// let exact = 2.0 * (-0.7f64).exp() - (-1.4f64).exp();
/// assert!((x[0] - exact).abs() < 1e-14);
/// ```
#[must_use]
pub fn linear_ode_solution<const N: usize>(
    coefficients: &[f64; N],
    initial: &[f64; N],
    t: f64,
) -> [f64; N] {
    let mut a = SMatrix::<f64, N, N>::zeros();
    for i in 0..N - 1 {
        a[(i, i + 1)] = 1.0;
    }
    for j in 0..N {
        a[(N - 1, j)] = -coefficients[j];
    }
    let x0 = SVector::<f64, N>::from_column_slice(initial);
    let x = matrix_exp(&(a * t)) * x0;
    let mut out = [0.0; N];
    out.copy_from_slice(x.as_slice());
    out
}

/// exp(M) by scaling and squaring: M/2ˢ has norm ≤ 1/4, its Taylor series to degree 20 is exact
/// to rounding, and s squarings undo the scaling.
fn matrix_exp<const N: usize>(m: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let norm = m.abs().row_sum().max();
    let squarings = if norm > 0.25 {
        (norm / 0.25).log2().ceil() as i32
    } else {
        0
    };
    let scaled = m / 2f64.powi(squarings);
    let mut term = SMatrix::<f64, N, N>::identity();
    let mut sum = term;
    for k in 1..=20 {
        term = term * scaled / f64::from(k);
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

use aerobat_control::{DynamicGains, QuasiStaticGains};
use aerobat_core::{Reference, ReferenceSample, RigidBodyState};
use aerobat_flat::{
    Circle, FlatReference, Heading, MinSnap, PaperCycloid, TimeAllocation, Waypoint,
};
use aerobat_so3::{TiltTwist, hat, rot_z};
use nalgebra::{Matrix3, Vector2, Vector3};

/// A tracking scenario of the end-to-end tests: a reference, a start time and duration, and the
/// initial error (position offset and twist; the initial velocity and body rates are the
/// reference's, so the initial error rates are those the offsets imply).
pub struct Scenario {
    /// Name for messages.
    pub name: &'static str,
    /// The reference.
    pub reference: Box<dyn Reference>,
    /// Start time, s.
    pub t0: f64,
    /// Duration, s.
    pub duration: f64,
    /// Initial position error d(0), m.
    pub position_error: Vector3<f64>,
    /// Initial twist δ(0), rad.
    pub twist: f64,
}

impl Scenario {
    /// The initial rigid-body state: r_R + d(0), ṙ_R, R_R·Rz(δ₀), ω = Rz(δ₀)ᵀ ω̄_R.
    #[must_use]
    pub fn initial_state(&self, r0: &ReferenceSample) -> RigidBodyState {
        let twist = rot_z(self.twist);
        RigidBodyState::new(
            r0.position() + self.position_error,
            *r0.velocity(),
            r0.world_from_reference * twist,
            twist.inverse() * r0.omega_reference(),
        )
    }
}

/// The paper's §5 scenario: the curtate cycloid with the velocity heading, d(0) = (1, 0.5, 0),
/// δ(0) = 0.99π, 15 s.
#[must_use]
pub fn paper_scenario() -> Scenario {
    let reference = FlatReference::new(
        PaperCycloid::default(),
        Heading::Velocity,
        aerobat_core::standard_gravity(),
    )
    .expect("the paper's reference plans");
    Scenario {
        name: "paper",
        reference: Box::new(reference),
        t0: 0.0,
        duration: 15.0,
        position_error: Vector3::new(1.0, 0.5, 0.0),
        twist: 0.99 * core::f64::consts::PI,
    }
}

/// The default vertical loop (radius 1.5 m, 2 g, upside down at the top) with the velocity
/// heading, from the given initial error, 15 s (≈ 8.6 loops).
#[must_use]
pub fn loop_scenario(position_error: Vector3<f64>, twist: f64) -> Scenario {
    let reference = FlatReference::new(
        Circle::default_vertical_loop(),
        Heading::Velocity,
        aerobat_core::standard_gravity(),
    )
    .expect("the loop plans");
    Scenario {
        name: "loop",
        reference: Box::new(reference),
        t0: 0.0,
        duration: 15.0,
        position_error,
        twist,
    }
}

/// A minimum-snap course through six 3-D waypoints (rest to rest), fixed heading along world x.
#[must_use]
pub fn min_snap_scenario() -> Scenario {
    let waypoints = [
        (0.0, 0.0, 1.0),
        (2.0, 1.0, 1.5),
        (4.0, 0.0, 2.5),
        (3.0, -2.0, 1.5),
        (1.0, -1.5, 2.0),
        (0.0, 0.0, 1.0),
    ]
    .map(|(x, y, z)| Waypoint::new(Vector3::new(x, y, z)))
    .to_vec();
    let trajectory = MinSnap::new(
        waypoints,
        TimeAllocation::Limits {
            max_speed: 2.0,
            max_acceleration: 2.0,
        },
    )
    .plan()
    .expect("the course plans");
    let reference = FlatReference::new(
        trajectory,
        Heading::Fixed {
            direction_world: Vector3::x(),
        },
        aerobat_core::standard_gravity(),
    )
    .expect("the course has a reference");
    let (start, end) = reference.time_span();
    Scenario {
        name: "min-snap",
        reference: Box::new(reference),
        t0: start,
        duration: end - start,
        position_error: Vector3::new(0.3, -0.2, 0.1),
        twist: 0.5,
    }
}

/// The designed world-coordinate error d(t) of the dynamic feedback (19) from the initial state
/// `x0`, controller state ξ(0) = `xi0` and reference sample `r0` at t = 0 (t relative to t0):
/// per axis the 4th-order ODE from (d, ḋ, d̈, d⁽³⁾)(0), with d̈ = g + R e₃ ξ₁ − r̈_R and
/// d⁽³⁾ = R (ω × e₃) ξ₁ + R e₃ ξ₂ − r_R⁽³⁾.
#[must_use]
pub fn designed_dynamic_error(
    gains: &DynamicGains,
    x0: &RigidBodyState,
    xi0: &Vector2<f64>,
    r0: &ReferenceSample,
    t: f64,
) -> Vector3<f64> {
    let r = x0.world_from_body.matrix();
    let e3 = Vector3::z();
    let jet = &r0.position_derivatives;
    let d = x0.position_world - jet[0];
    let d1 = x0.velocity_world - jet[1];
    let d2 = r0.gravity_world + r * e3 * xi0.x - jet[2];
    let d3 = r * x0.omega_body.cross(&e3) * xi0.x + r * e3 * xi0.y - jet[3];
    Vector3::from_fn(|i, _| {
        linear_ode_solution::<4>(
            gains.position()[i].coefficients(),
            &[d[i], d1[i], d2[i], d3[i]],
            t,
        )[0]
    })
}

/// δ(t) of the designed torsion dynamics (17) from δ(0), δ̇(0) that `x0` implies.
#[must_use]
pub fn designed_twist(
    coefficients: &[f64; 2],
    x0: &RigidBodyState,
    r0: &ReferenceSample,
    t: f64,
) -> f64 {
    let d = r0.world_from_reference.inverse() * x0.world_from_body;
    let tt = TiltTwist::from_rotation(&d).expect("initial state away from the singular set");
    let omega_d = x0.omega_body - d.inverse() * r0.omega_reference();
    let rates = tt.rates_from_omega(&omega_d);
    linear_ode_solution::<2>(coefficients, &[tt.twist(), rates.z], t)[0]
}

/// The designed reference-coordinate error d̄(t) of the quasi-static feedback (21): d̄ᶻ by the
/// 2nd-order ODE from (d̄ᶻ, d̄̇ᶻ)(0), (d̄ˣ, d̄ʸ) by the 4th-order ODE from d̄..d̄⁽³⁾(0), where
/// d̄̈ˣʸ(0), d̄⁽³⁾ˣʸ(0) are what the force balance and its derivative imply once d̄̈ᶻ, d̄⁽³⁾ᶻ obey
/// (21a): with M₀ = I, M₁ = hat ω̄, M₂ = hat ω̄̇ + hat² ω̄, M₃ = hat ω̄̈ + hat ω̄̇ hat ω̄ +
/// 2 hat ω̄ hat ω̄̇ + hat³ ω̄ (R_Rᵀ R_R⁽ᵏ⁾ = M_k), R_Rᵀ(r̈_R − g) + Σ C(2,k) M_k d̄⁽²⁻ᵏ⁾ = D e₃ ξ₁ and
/// R_Rᵀ r_R⁽³⁾ + Σ C(3,k) M_k d̄⁽³⁻ᵏ⁾ = D [(ω × e₃) ξ₁ + e₃ ξ₂].
#[must_use]
pub fn designed_quasi_static_error(
    gains: &QuasiStaticGains,
    x0: &RigidBodyState,
    r0: &ReferenceSample,
    t: f64,
) -> Vector3<f64> {
    // The plain orders (2 along, 4 across) are the integral oracle without the integral.
    let along = gains.along().coefficients();
    let lateral = [
        gains.lateral()[0].coefficients(),
        gains.lateral()[1].coefficients(),
    ];
    designed_quasi_static_integral_error(along, [lateral[0], lateral[1]], x0, r0, t)
}

/// x(t) of a designed error ODE given as its coefficients, lowest first (any order 2…5), from
/// `initial` = (x, ẋ, …)(0); for an ODE with the integral of the error as its lowest state
/// (one coefficient more than `initial` has entries) the integral starts at 0 and the returned
/// value is the error itself, not its integral.
#[must_use]
pub fn designed_error(coefficients: &[f64], initial: &[f64], t: f64) -> f64 {
    let with_integral = coefficients.len() == initial.len() + 1;
    let mut start = [0.0; 6];
    let offset = usize::from(with_integral);
    start[offset..offset + initial.len()].copy_from_slice(initial);
    let n = coefficients.len();
    let pick = |x: &[f64]| x[offset];
    match n {
        2 => pick(&linear_ode_solution::<2>(
            &[coefficients[0], coefficients[1]],
            &[start[0], start[1]],
            t,
        )),
        3 => pick(&linear_ode_solution::<3>(
            &core::array::from_fn(|i| coefficients[i]),
            &core::array::from_fn(|i| start[i]),
            t,
        )),
        4 => pick(&linear_ode_solution::<4>(
            &core::array::from_fn(|i| coefficients[i]),
            &core::array::from_fn(|i| start[i]),
            t,
        )),
        5 => pick(&linear_ode_solution::<5>(
            &core::array::from_fn(|i| coefficients[i]),
            &core::array::from_fn(|i| start[i]),
            t,
        )),
        _ => panic!("designed_error: order {n} not supported"),
    }
}

/// (d, ḋ, d̈, d⁽³⁾)(0) of the dynamic feedback, per world axis (rows), from `x0`, ξ(0) and `r0`.
#[must_use]
pub fn dynamic_initial_jet(
    x0: &RigidBodyState,
    xi0: &Vector2<f64>,
    r0: &ReferenceSample,
) -> [[f64; 4]; 3] {
    let r = x0.world_from_body.matrix();
    let e3 = Vector3::z();
    let jet = &r0.position_derivatives;
    let d = x0.position_world - jet[0];
    let d1 = x0.velocity_world - jet[1];
    let d2 = r0.gravity_world + r * e3 * xi0.x - jet[2];
    let d3 = r * x0.omega_body.cross(&e3) * xi0.x + r * e3 * xi0.y - jet[3];
    core::array::from_fn(|i| [d[i], d1[i], d2[i], d3[i]])
}

/// (δ, δ̇)(0) that `x0` implies against `r0`.
#[must_use]
pub fn twist_initial(x0: &RigidBodyState, r0: &ReferenceSample) -> [f64; 2] {
    let d = r0.world_from_reference.inverse() * x0.world_from_body;
    let tt = TiltTwist::from_rotation(&d).expect("initial state away from the singular set");
    let omega_d = x0.omega_body - d.inverse() * r0.omega_reference();
    [tt.twist(), tt.rates_from_omega(&omega_d).z]
}

/// The designed d̄(t) of the quasi-static feedback with (or without) integral action: along ē_z
/// the ODE of `along` (coefficients lowest first: 2 plain, 3 with ∫d̄ᶻ), across the ODE of
/// `lateral` (4 or 5 each), from the initial derivatives the force balance implies (as
/// [`designed_quasi_static_error`], with d̄⁽³⁾ᶻ(0) = −λ₁d̄̈ᶻ − λ₀d̄̇ᶻ − λ₋₁d̄ᶻ when integrating).
#[must_use]
pub fn designed_quasi_static_integral_error(
    along: &[f64],
    lateral: [&[f64]; 2],
    x0: &RigidBodyState,
    r0: &ReferenceSample,
    t: f64,
) -> Vector3<f64> {
    let rr_t = r0.world_from_reference.inverse();
    let w = hat(&r0.omega_derivatives[0]);
    let w1 = hat(&r0.omega_derivatives[1]);
    let w2 = hat(&r0.omega_derivatives[2]);
    let m1 = w;
    let m2 = w1 + w * w;
    let m3: Matrix3<f64> = w2 + w1 * w + w * w1 * 2.0 + w * w * w;
    let jet = &r0.position_derivatives;
    let dbar0 = rr_t * (x0.position_world - jet[0]);
    let dbar1 = rr_t * (x0.velocity_world - jet[1]) - r0.omega_derivatives[0].cross(&dbar0);
    let (integral, lz0, lz1) = match along.len() {
        2 => (0.0, along[0], along[1]),
        3 => (along[0], along[1], along[2]),
        n => panic!("along-axis order {n}"),
    };
    let d = rr_t * x0.world_from_body;
    let dz = d * Vector3::z();
    let q = rr_t * (jet[2] - r0.gravity_world) + m1 * dbar1 * 2.0 + m2 * dbar0;
    let dbar2_z = -lz1 * dbar1.z - lz0 * dbar0.z;
    let xi1 = (q.z + dbar2_z) / dz.z;
    let dbar2 = Vector3::new(dz.x * xi1 - q.x, dz.y * xi1 - q.y, dbar2_z);
    let s = rr_t * jet[3] + m1 * dbar2 * 3.0 + m2 * dbar1 * 3.0 + m3 * dbar0;
    let u = d * x0.omega_body.cross(&Vector3::z()) * xi1;
    let dbar3_z = -lz1 * dbar2_z - lz0 * dbar1.z - integral * dbar0.z;
    let xi2 = (s.z + dbar3_z - u.z) / dz.z;
    let dbar3 = Vector3::new(u.x + dz.x * xi2 - s.x, u.y + dz.y * xi2 - s.y, dbar3_z);
    let lateral_at =
        |i: usize| designed_error(lateral[i], &[dbar0[i], dbar1[i], dbar2[i], dbar3[i]], t);
    Vector3::new(
        lateral_at(0),
        lateral_at(1),
        designed_error(along, &[dbar0.z, dbar1.z], t),
    )
}
