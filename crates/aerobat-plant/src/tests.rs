//! Tests of the plant: a test-only Lie-group RK4 (RKMK with the commutator corrections, its
//! sign pinned by a convergence-order test), then physical invariants of Σ (torque-free
//! conservation of world angular momentum and kinetic energy, axisymmetric precession against
//! the closed form, the free-fall parabola, hover as an equilibrium, orthonormality over 10⁶
//! steps), the equations of motion as residuals, saturation and motor lag in the plant, drag
//! and wind, the external-wrench hook, and one typed error per bad parameter.

use aerobat_core::{ParamError, Plant, RigidBodyParams, RigidBodyState, State, Tangent, Wrench};
use approx::assert_relative_eq;
use nalgebra::{Matrix3, Rotation3, Vector3, Vector4};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::*;

/// The sign of the commutator corrections for rotations advanced on the right, R·exp(hθ):
/// +1 (the left-invariant textbook form has −1). Pinned by
/// `rkmk4_is_fourth_order_with_the_chosen_commutator_sign`.
const COMMUTATOR_SIGN: f64 = 1.0;

/// One step of RKMK4 (Munthe-Kaas) with the truncated dexp⁻¹ corrections:
/// k₁ = f(x), k₂ = f(x ⊕ h/2·k₁), k₃ = f(x ⊕ h(k₂/2 + s·h/8·[k₁, k₂])), k₄ = f(x ⊕ h·k₃),
/// x' = x ⊕ h((k₁ + 2k₂ + 2k₃ + k₄)/6 + s·h/12·[k₁, k₄]), then normalize.
fn rkmk4_step<S: State>(f: &impl Fn(f64, &S) -> S::Tangent, t: f64, x: &S, h: f64, sign: f64) -> S {
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &x.retract(&k1, 0.5 * h));
    let mut d3 = k2.clone();
    d3.scale(0.5);
    d3.add_scaled(sign * h / 8.0, &k1.bracket(&k2));
    let k3 = f(t + 0.5 * h, &x.retract(&d3, h));
    let k4 = f(t + h, &x.retract(&k3, h));
    let mut d = k1.clone();
    d.add_scaled(2.0, &k2);
    d.add_scaled(2.0, &k3);
    d.add_scaled(1.0, &k4);
    d.scale(1.0 / 6.0);
    d.add_scaled(sign * h / 12.0, &k1.bracket(&k4));
    let mut y = x.retract(&d, h);
    y.normalize();
    y
}

/// `steps` RKMK4 steps of size `h` from `t0`.
fn integrate<S: State>(
    f: &impl Fn(f64, &S) -> S::Tangent,
    x0: &S,
    t0: f64,
    h: f64,
    steps: usize,
    sign: f64,
) -> S {
    let mut x = x0.clone();
    for k in 0..steps {
        x = rkmk4_step(f, t0 + k as f64 * h, &x, h, sign);
    }
    x
}

/// An asymmetric, non-diagonal inertia: principal moments (0.005, 0.007, 0.009) kg·m² on
/// rotated axes.
fn asymmetric_inertia() -> Matrix3<f64> {
    let q = aerobat_so3::exp(&Vector3::new(0.4, -0.7, 1.1));
    let theta = q.matrix()
        * Matrix3::from_diagonal(&Vector3::new(0.005, 0.007, 0.009))
        * q.matrix().transpose();
    (theta + theta.transpose()) * 0.5
}

/// Σ with the given mass properties and the "+" allocation of the reference vehicle.
fn sigma(rigid_body: RigidBodyParams) -> Quadrotor {
    Quadrotor::new(QuadrotorParams::new(
        rigid_body,
        Mixer::unlimited(Allocation::plus(0.17, 0.016).expect("valid")),
    ))
}

fn spinning_state(omega_body: Vector3<f64>) -> RigidBodyState {
    RigidBodyState::new(
        Vector3::new(1.0, -2.0, 3.0),
        Vector3::new(0.5, 0.0, -0.3),
        aerobat_so3::exp(&Vector3::new(0.3, 0.2, -0.9)),
        omega_body,
    )
}

fn world_momentum(plant: &Quadrotor, x: &RigidBodyState) -> Vector3<f64> {
    x.world_from_body * (plant.params().rigid_body().inertia() * x.omega_body)
}

fn kinetic_energy(plant: &Quadrotor, x: &RigidBodyState) -> f64 {
    0.5 * x
        .omega_body
        .dot(&(plant.params().rigid_body().inertia() * x.omega_body))
}

fn orthonormality_error(x: &RigidBodyState) -> f64 {
    let r = x.world_from_body.matrix();
    (r.transpose() * r - Matrix3::identity()).amax()
}

#[test]
fn rkmk4_is_fourth_order_with_the_chosen_commutator_sign() {
    let plant = sigma(RigidBodyParams::new(0.8, asymmetric_inertia()).expect("valid"));
    let zero = Wrench::default();
    let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &zero);
    let x0 = spinning_state(Vector3::new(3.0, -2.0, 4.0));
    let t_end = 2.0;
    let reference = integrate(&f, &x0, 0.0, t_end / 8000.0, 8000, COMMUTATOR_SIGN);
    let error = |sign: f64, steps: usize| {
        let x = integrate(&f, &x0, 0.0, t_end / steps as f64, steps, sign);
        aerobat_so3::log(&(reference.world_from_body.inverse() * x.world_from_body)).norm()
            + (x.omega_body - reference.omega_body).norm() * 0.1
    };
    let chosen: Vec<f64> = [100, 200, 400]
        .iter()
        .map(|&n| error(COMMUTATOR_SIGN, n))
        .collect();
    let other: Vec<f64> = [100, 200, 400]
        .iter()
        .map(|&n| error(-COMMUTATOR_SIGN, n))
        .collect();
    println!(
        "RKMK4 errors, sign {COMMUTATOR_SIGN}: {chosen:?}; sign {}: {other:?}",
        -COMMUTATOR_SIGN
    );
    for pair in chosen.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (14.0..18.5).contains(&ratio),
            "chosen sign: error ratio {ratio} per halving (want ≈ 16)"
        );
    }
    for pair in other.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            ratio < 10.0,
            "the other sign must lose an order: ratio {ratio}"
        );
    }
}

#[test]
fn torque_free_asymmetric_body_conserves_momentum_and_energy() {
    let plant = sigma(RigidBodyParams::new(0.8, asymmetric_inertia()).expect("valid"));
    let zero = Wrench::default();
    let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &zero);
    let mut x = spinning_state(Vector3::new(1.0, -0.6, 1.4));
    let (l0, e0) = (world_momentum(&plant, &x), kinetic_energy(&plant, &x));
    let h = 1e-3;
    let (mut drift_l, mut drift_e) = (0.0_f64, 0.0_f64);
    for k in 0..100_000 {
        x = rkmk4_step(&f, k as f64 * h, &x, h, COMMUTATOR_SIGN);
        if k % 100 == 99 {
            drift_l = drift_l.max((world_momentum(&plant, &x) - l0).norm() / l0.norm());
            drift_e = drift_e.max((kinetic_energy(&plant, &x) - e0).abs() / e0);
        }
    }
    println!(
        "100 s torque-free, dt = 1e-3: max relative drift |ΔL|/|L| = {drift_l:e}, |ΔE|/E = {drift_e:e}"
    );
    assert!(drift_l < 1e-8 && drift_e < 1e-8);
}

#[test]
fn axisymmetric_body_precesses_like_the_closed_form() {
    let (i1, i3) = (0.005, 0.009);
    let plant = sigma(RigidBodyParams::diagonal(0.8, [i1, i1, i3]).expect("valid"));
    let zero = Wrench::default();
    let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &zero);
    let w0 = Vector3::new(1.0, 0.5, 4.0);
    let x0 = spinning_state(w0);
    let r0 = x0.world_from_body;
    let momentum = r0 * Matrix3::from_diagonal(&Vector3::new(i1, i1, i3)) * w0;
    // Euler's equations: ωᶻ constant, ωˣ + iωʸ turns at Ω = (I₃ − I₁)/I₁ ωᶻ;
    // attitude R(t) = exp(hat(L) t/I₁)·R₀·exp(−Ω t hat(e_z)).
    let big_omega = (i3 - i1) / i1 * w0.z;
    let h = 1e-3;
    let mut x = x0;
    let mut worst = (0.0_f64, 0.0_f64);
    for segment in 1..=10 {
        x = integrate(&f, &x, (segment - 1) as f64, h, 1000, COMMUTATOR_SIGN);
        let t = segment as f64;
        let (c, s) = ((big_omega * t).cos(), (big_omega * t).sin());
        let omega = Vector3::new(c * w0.x - s * w0.y, s * w0.x + c * w0.y, w0.z);
        let attitude = aerobat_so3::exp(&(momentum * (t / i1)))
            * r0
            * aerobat_so3::exp(&(Vector3::z() * (-big_omega * t)));
        worst.0 = worst.0.max((x.omega_body - omega).norm());
        worst.1 = worst
            .1
            .max(aerobat_so3::log(&(attitude.inverse() * x.world_from_body)).norm());
    }
    println!(
        "axisymmetric precession over 10 s, dt = 1e-3: max |Δω| = {:e} rad/s, max attitude error = {:e} rad",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9);
}

#[test]
fn free_fall_is_a_parabola() {
    let plant = Quadrotor::reference();
    let zero = Wrench::default();
    let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &zero);
    let x0 = RigidBodyState {
        velocity_world: Vector3::new(1.0, 2.0, 3.0),
        ..spinning_state(Vector3::new(2.0, -1.0, 5.0))
    };
    let x = integrate(&f, &x0, 0.0, 0.01, 300, COMMUTATOR_SIGN);
    let t = 3.0;
    let g = aerobat_core::standard_gravity();
    assert_relative_eq!(
        x.position_world,
        x0.position_world + x0.velocity_world * t + g * (0.5 * t * t),
        epsilon = 1e-12
    );
    assert_relative_eq!(x.velocity_world, x0.velocity_world + g * t, epsilon = 1e-12);
}

#[test]
fn hover_is_an_equilibrium_to_machine_precision() {
    let limited = Quadrotor::new(
        QuadrotorParams::reference().with_mixer(
            Mixer::new(
                Allocation::x(0.17, 0.016).expect("valid"),
                RotorLimits::reference(),
                SaturationPolicy::default(),
            )
            .expect("valid"),
        ),
    );
    for plant in [Quadrotor::reference(), limited] {
        let hover = Wrench::thrust_only(0.8 * 9.81);
        let x0 = RigidBodyState {
            world_from_body: Rotation3::from_axis_angle(&Vector3::z_axis(), 0.7),
            ..RigidBodyState::at_rest(Vector3::new(1.0, 2.0, 3.0))
        };
        let dx = plant.derivative(0.0, &x0, &hover);
        assert!(
            dx.acceleration_world.norm() <= 4.0 * f64::EPSILON * 9.81,
            "{:e}",
            dx.acceleration_world.norm()
        );
        assert_eq!(dx.velocity_world, Vector3::zeros());
        assert_eq!(dx.omega_body, Vector3::zeros());
        assert_eq!(dx.angular_acceleration_body, Vector3::zeros());
        let act = plant.actuation(0.0, &x0, &hover);
        assert!(!act.is_saturated());
        assert_eq!(act.wrench, hover);
        let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &hover);
        let x = integrate(&f, &x0, 0.0, 1e-3, 10_000, COMMUTATOR_SIGN);
        assert!((x.position_world - x0.position_world).norm() < 1e-12);
        assert!((x.world_from_body.matrix() - x0.world_from_body.matrix()).amax() < 1e-15);
    }
}

#[test]
fn rotation_stays_orthonormal_over_a_million_steps() {
    let plant = sigma(RigidBodyParams::new(0.8, asymmetric_inertia()).expect("valid"));
    let zero = Wrench::default();
    let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &zero);
    let mut x = spinning_state(Vector3::new(2.0, -3.0, 5.0));
    let mut worst = 0.0_f64;
    for k in 0..1_000_000 {
        x = rkmk4_step(&f, k as f64 * 1e-3, &x, 1e-3, COMMUTATOR_SIGN);
        worst = worst.max(orthonormality_error(&x));
    }
    println!("10^6 steps: max |RᵀR − I| = {worst:e}");
    assert!(worst < 1e-12);
    assert!(x.world_from_body.matrix().determinant() > 0.0);
}

#[test]
fn derivative_satisfies_the_equations_of_sigma() {
    let theta = asymmetric_inertia();
    let mass = 1.3;
    let plant = sigma(RigidBodyParams::new(mass, theta).expect("valid"));
    let g = aerobat_core::standard_gravity();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(77);
    let mut u = || 2.0 * rng.random::<f64>() - 1.0;
    for _ in 0..200 {
        let x = RigidBodyState::new(
            Vector3::new(u(), u(), u()),
            Vector3::new(u(), u(), u()),
            aerobat_so3::exp(&Vector3::new(3.0 * u(), 3.0 * u(), 3.0 * u())),
            Vector3::new(5.0 * u(), 5.0 * u(), 5.0 * u()),
        );
        let w = Wrench::new(15.0 * u(), Vector3::new(u(), u(), 0.1 * u()));
        let dx = plant.derivative(0.0, &x, &w);
        // m r̈ = m g + R e_z f
        let translational =
            dx.acceleration_world * mass - g * mass - x.world_from_body * Vector3::z() * w.thrust;
        // Θ ω̇ + ω × Θω = τ
        let rotational = theta * dx.angular_acceleration_body
            + x.omega_body.cross(&(theta * x.omega_body))
            - w.torque_body;
        assert!(translational.norm() < 1e-12 && rotational.norm() < 1e-12);
        assert_eq!(dx.velocity_world, x.velocity_world);
        assert_eq!(dx.omega_body, x.omega_body);
        // d/dt (R Θ ω) = R τ: the world angular momentum changes by the world torque.
        let momentum_rate = x.world_from_body
            * (theta * dx.angular_acceleration_body + x.omega_body.cross(&(theta * x.omega_body)));
        assert_relative_eq!(
            momentum_rate,
            x.world_from_body * w.torque_body,
            epsilon = 1e-12
        );
        let act = plant.actuation(0.0, &x, &w);
        assert_eq!(act.wrench, w);
        assert_eq!(
            act.rotor_forces,
            plant.params().allocation().forces_from_wrench(&w)
        );
        assert_eq!(act.saturation, 0.0);
        assert_eq!(plant.output(0.0, &x).rigid_body, x);
        assert_eq!(plant.initial_state(&x, &w), x);
    }
}

#[test]
fn saturating_plant_flies_the_mixed_wrench() {
    let limits = RotorLimits::reference();
    let params = QuadrotorParams::reference().with_mixer(
        Mixer::new(
            Allocation::plus(0.17, 0.016).expect("valid"),
            limits,
            SaturationPolicy::default(),
        )
        .expect("valid"),
    );
    let plant = Quadrotor::new(params);
    let x = spinning_state(Vector3::new(0.3, 0.1, -0.2));
    let gentle = Wrench::new(8.0, Vector3::new(0.01, 0.0, 0.001));
    assert_eq!(
        plant.derivative(0.0, &x, &gentle),
        Quadrotor::reference().derivative(0.0, &x, &gentle)
    );
    let hard = Wrench::new(8.0, Vector3::new(0.0, 0.0, 2.0));
    let mix = plant.mix(&hard);
    assert_eq!(mix.stage, SaturationStage::YawReduced);
    assert_eq!(
        plant.derivative(0.0, &x, &hard),
        plant.rigid_body_derivative(0.0, &x, &mix.actuation.wrench)
    );
    let act = plant.actuation(0.0, &x, &hard);
    assert!(act.is_saturated());
    assert!(act.rotor_forces.iter().all(|&f| limits.contains(f)));
    assert!(act.wrench.torque_body.z < 2.0);
}

#[test]
fn motor_lag_is_a_first_order_step_response() {
    let tau = 0.05;
    let plant = Quadrotor::reference().with_motor_lag(MotorLag::new(tau).expect("valid"));
    let (m, g) = (0.8, 9.81);
    let hover = Wrench::thrust_only(m * g);
    let x0 = plant.initial_state(&RigidBodyState::at_rest(Vector3::zeros()), &hover);
    assert_relative_eq!(x0.1, Vector4::repeat(m * g / 4.0), epsilon = 1e-14);
    let rest = plant.derivative(0.0, &x0, &hover);
    assert!(rest.1.norm() < 1e-13 && rest.0.acceleration_world.norm() < 1e-14);
    let step = Wrench::thrust_only(10.0);
    let f = |t: f64, x: &LaggedState| plant.derivative(t, x, &step);
    let (h, steps) = (1e-3, 200);
    let x = integrate(&f, &x0, 0.0, h, steps, COMMUTATOR_SIGN);
    let t = h * steps as f64;
    let decay = (-t / tau).exp();
    let (f0, fc) = (m * g, 10.0);
    assert_relative_eq!(
        x.1,
        Vector4::repeat((fc + (f0 - fc) * decay) / 4.0),
        epsilon = 1e-10
    );
    // v_z = (f_c/m − g) t + (f₀ − f_c)/m · τ (1 − e^{−t/τ})
    let vz = (fc / m - g) * t + (f0 - fc) / m * tau * (1.0 - decay);
    assert_relative_eq!(x.0.velocity_world.z, vz, epsilon = 1e-10);
    assert_eq!(x.0.omega_body, Vector3::zeros());
    let act = plant.actuation(t, &x, &step);
    assert_eq!(act.rotor_forces, [x.1[0], x.1[1], x.1[2], x.1[3]]);
    assert_relative_eq!(act.wrench.thrust, x.1.sum(), epsilon = 1e-13);
    assert_eq!(plant.output(0.0, &x).rigid_body, x.0);
}

#[test]
fn lagged_rotor_forces_are_clamped_into_the_limits() {
    let params = QuadrotorParams::reference().with_mixer(
        Mixer::new(
            Allocation::plus(0.17, 0.016).expect("valid"),
            RotorLimits::reference(),
            SaturationPolicy::default(),
        )
        .expect("valid"),
    );
    let plant = Quadrotor::new(params).with_motor_lag(MotorLag::new(0.02).expect("valid"));
    let x = (
        RigidBodyState::at_rest(Vector3::zeros()),
        Vector4::new(9.0, -1.0, 4.0, 4.0),
    );
    let act = plant.actuation(0.0, &x, &Wrench::thrust_only(50.0));
    assert_eq!(act.rotor_forces, [8.0, 0.0, 4.0, 4.0]);
    assert_relative_eq!(act.saturation, 50.0 / 4.0 - 8.0, epsilon = 1e-12);
    let dx = plant.derivative(0.0, &x, &Wrench::thrust_only(50.0));
    // Commanded forces are all 8 N: Ḟ = (8 − F)/τ_m.
    assert_relative_eq!(dx.1, (Vector4::repeat(8.0) - x.1) / 0.02, epsilon = 1e-9);
}

#[test]
fn body_drag_gives_the_terminal_velocity_and_carries_the_vehicle_with_the_wind() {
    let (m, g) = (0.8, 9.81);
    let drag = [0.2, 0.3, 0.5];
    let params = QuadrotorParams::reference()
        .with_body_drag(drag)
        .expect("valid");
    // Free fall: v_z → −m g / d_z.
    let plant = Quadrotor::new(params.clone());
    let zero = Wrench::default();
    let f = |t: f64, x: &RigidBodyState| plant.derivative(t, x, &zero);
    let x = integrate(
        &f,
        &RigidBodyState::at_rest(Vector3::zeros()),
        0.0,
        0.01,
        3000,
        COMMUTATOR_SIGN,
    );
    assert_relative_eq!(x.velocity_world.z, -m * g / drag[2], max_relative = 1e-6);
    // Hover in a constant wind: the horizontal velocity relaxes to the wind's.
    let wind = Vector3::new(2.0, -1.0, 0.0);
    let windy = Quadrotor::new(params.clone()).with_wind(Wind::constant(wind).expect("valid"));
    let hover = Wrench::thrust_only(m * g);
    let f = |t: f64, x: &RigidBodyState| windy.derivative(t, x, &hover);
    let x = integrate(
        &f,
        &RigidBodyState::at_rest(Vector3::zeros()),
        0.0,
        0.01,
        6000,
        COMMUTATOR_SIGN,
    );
    assert_relative_eq!(x.velocity_world, wind, epsilon = 1e-5);
    // Body coordinates: a body yawed by 90° feels its x drag along world y.
    let yawed = RigidBodyState {
        world_from_body: Rotation3::from_axis_angle(
            &Vector3::z_axis(),
            core::f64::consts::FRAC_PI_2,
        ),
        velocity_world: Vector3::new(0.0, 1.0, 0.0),
        ..RigidBodyState::at_rest(Vector3::zeros())
    };
    let dx = plant.derivative(0.0, &yawed, &zero);
    assert_relative_eq!(
        dx.acceleration_world,
        Vector3::new(0.0, -drag[0] / m, -g),
        epsilon = 1e-14
    );
    // Isotropic drag is −d·(v − v_wind) in any attitude.
    let iso = Quadrotor::new(
        QuadrotorParams::reference()
            .with_body_drag([0.4; 3])
            .expect("valid"),
    )
    .with_wind(Wind::gust(wind, Vector3::new(0.5, 0.5, 0.0), 3.0, 0.1).expect("valid"));
    let x = spinning_state(Vector3::new(1.0, 2.0, 3.0));
    for t in [0.0, 0.4, 2.2] {
        let gust = iso.wind().velocity_world(t);
        let expected = Vector3::new(0.0, 0.0, -g) - (x.velocity_world - gust) * (0.4 / m);
        assert_relative_eq!(
            iso.derivative(t, &x, &zero).acceleration_world,
            expected,
            epsilon = 1e-14
        );
    }
}

#[test]
fn external_wrench_hook_adds_force_and_torque() {
    let (m, k) = (0.8, 2.0);
    // A spring pulling towards the origin along x, with hover thrust: x(t) = x₀ cos(√(k/m) t).
    let spring =
        Quadrotor::reference().with_external_wrench(move |_, x: &RigidBodyState| ExternalWrench {
            force_world: Vector3::new(-k * x.position_world.x, 0.0, 0.0),
            torque_body: Vector3::zeros(),
        });
    let hover = Wrench::thrust_only(m * 9.81);
    let f = |t: f64, x: &RigidBodyState| spring.derivative(t, x, &hover);
    let x = integrate(
        &f,
        &RigidBodyState::at_rest(Vector3::new(0.5, 0.0, 0.0)),
        0.0,
        1e-3,
        2000,
        COMMUTATOR_SIGN,
    );
    assert_relative_eq!(
        x.position_world.x,
        0.5 * ((k / m).sqrt() * 2.0).cos(),
        epsilon = 1e-10
    );
    // A torque hook at rest: ω̇ = Θ⁻¹ τ_ext.
    let tau = Vector3::new(0.01, -0.02, 0.003);
    let torqued = Quadrotor::reference().with_external_wrench(move |_, _| ExternalWrench {
        force_world: Vector3::zeros(),
        torque_body: tau,
    });
    let dx = torqued.derivative(0.0, &RigidBodyState::at_rest(Vector3::zeros()), &hover);
    assert_relative_eq!(
        dx.angular_acceleration_body,
        Vector3::new(2.0, -4.0, 0.003 / 0.009),
        epsilon = 1e-12
    );
    assert!(format!("{torqued:?}").contains("<fn>"));
}

#[test]
fn non_finite_inputs_do_not_panic() {
    let limited = Quadrotor::new(
        QuadrotorParams::reference().with_mixer(
            Mixer::new(
                Allocation::plus(0.17, 0.016).expect("valid"),
                RotorLimits::reference(),
                SaturationPolicy::default(),
            )
            .expect("valid"),
        ),
    );
    let bad_state = RigidBodyState {
        omega_body: Vector3::new(f64::NAN, 0.0, 0.0),
        ..RigidBodyState::at_rest(Vector3::zeros())
    };
    let good_state = RigidBodyState::at_rest(Vector3::zeros());
    for plant in [Quadrotor::reference(), limited] {
        assert!(
            !plant
                .derivative(0.0, &bad_state, &Wrench::thrust_only(8.0))
                .is_finite()
        );
        assert!(
            !plant
                .derivative(0.0, &good_state, &Wrench::thrust_only(f64::NAN))
                .is_finite()
        );
        let lagged = plant.with_motor_lag(MotorLag::new(0.02).expect("valid"));
        let x = lagged.initial_state(&good_state, &Wrench::thrust_only(f64::INFINITY));
        assert!(
            !lagged
                .derivative(0.0, &x, &Wrench::thrust_only(8.0))
                .is_finite()
        );
    }
}

fn spec_error(spec: VehicleSpec) -> PlantError {
    QuadrotorParams::from_spec(&spec).expect_err("the spec is invalid")
}

#[test]
fn non_finite_mass_is_a_typed_error() {
    let e = spec_error(VehicleSpec {
        mass: f64::NAN,
        ..VehicleSpec::reference()
    });
    assert_eq!(
        e,
        PlantError::RigidBody(ParamError::NonFinite { name: "mass" })
    );
}

#[test]
fn non_positive_mass_is_a_typed_error() {
    let e = spec_error(VehicleSpec {
        mass: 0.0,
        ..VehicleSpec::reference()
    });
    assert!(matches!(
        e,
        PlantError::RigidBody(ParamError::NonPositive { name: "mass", .. })
    ));
}

#[test]
fn non_finite_inertia_is_a_typed_error() {
    let mut inertia = VehicleSpec::reference().inertia;
    inertia[(1, 2)] = f64::INFINITY;
    let e = spec_error(VehicleSpec {
        inertia,
        ..VehicleSpec::reference()
    });
    assert_eq!(
        e,
        PlantError::RigidBody(ParamError::NonFinite { name: "inertia" })
    );
}

#[test]
fn asymmetric_inertia_matrix_is_a_typed_error() {
    let mut inertia = VehicleSpec::reference().inertia;
    inertia[(0, 1)] = 1e-4;
    let e = spec_error(VehicleSpec {
        inertia,
        ..VehicleSpec::reference()
    });
    assert!(matches!(
        e,
        PlantError::RigidBody(ParamError::InertiaNotSymmetric { .. })
    ));
}

#[test]
fn inertia_not_positive_definite_is_a_typed_error() {
    // Symmetric with eigenvalues 0.004 ± 0.006: indefinite.
    let inertia = Matrix3::new(0.004, 0.006, 0.0, 0.006, 0.004, 0.0, 0.0, 0.0, 0.009);
    let e = spec_error(VehicleSpec {
        inertia,
        ..VehicleSpec::reference()
    });
    assert!(
        matches!(e, PlantError::RigidBody(ParamError::InertiaNotPositiveDefinite { min_eigenvalue }) if min_eigenvalue < 0.0)
    );
}

#[test]
fn inertia_violating_the_triangle_inequality_is_a_typed_error() {
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.004, 0.005, 0.0095));
    let e = spec_error(VehicleSpec {
        inertia,
        ..VehicleSpec::reference()
    });
    assert!(matches!(
        e,
        PlantError::RigidBody(ParamError::InertiaTriangleInequality { .. })
    ));
}

#[test]
fn zero_arm_length_in_a_spec_is_a_typed_error() {
    let e = spec_error(VehicleSpec {
        arm_length: 0.0,
        layout: Layout::X,
        ..VehicleSpec::reference()
    });
    assert_eq!(
        e,
        PlantError::NonPositive {
            name: "arm_length",
            value: 0.0
        }
    );
}

#[test]
fn zero_torque_coefficient_in_a_spec_is_a_typed_error() {
    let e = spec_error(VehicleSpec {
        torque_coefficient: 0.0,
        ..VehicleSpec::reference()
    });
    assert_eq!(
        e,
        PlantError::NonPositive {
            name: "torque_coefficient",
            value: 0.0
        }
    );
}

#[test]
fn empty_rotor_limits_in_a_spec_are_a_typed_error() {
    let e = spec_error(VehicleSpec {
        rotor_force_min: 5.0,
        rotor_force_max: 1.0,
        ..VehicleSpec::reference()
    });
    assert_eq!(e, PlantError::InvalidLimits { min: 5.0, max: 1.0 });
}

#[test]
fn negative_or_non_finite_drag_is_a_typed_error() {
    let e = spec_error(VehicleSpec {
        body_drag: [0.1, 0.1, -0.5],
        ..VehicleSpec::reference()
    });
    assert_eq!(
        e,
        PlantError::Negative {
            name: "body_drag",
            value: -0.5
        }
    );
    let e = spec_error(VehicleSpec {
        body_drag: [f64::NAN, 0.1, 0.1],
        ..VehicleSpec::reference()
    });
    assert_eq!(e, PlantError::NonFinite { name: "body_drag" });
}

#[test]
fn bad_motor_time_constant_and_gravity_are_typed_errors() {
    assert!(matches!(
        MotorLag::new(-0.01),
        Err(PlantError::NonPositive {
            name: "motor_time_constant",
            ..
        })
    ));
    assert!(matches!(
        MotorLag::new(f64::NAN),
        Err(PlantError::NonFinite {
            name: "motor_time_constant"
        })
    ));
    assert!(matches!(
        Quadrotor::reference().with_gravity(Vector3::new(0.0, f64::NAN, -9.81)),
        Err(PlantError::NonFinite {
            name: "gravity_world"
        })
    ));
}

#[test]
fn error_messages_are_lowercase_without_final_period() {
    let errors = [
        PlantError::RigidBody(ParamError::NonFinite { name: "mass" }),
        PlantError::NonFinite { name: "arm_length" },
        PlantError::NonPositive {
            name: "arm_length",
            value: 0.0,
        },
        PlantError::Negative {
            name: "body_drag",
            value: -1.0,
        },
        PlantError::SingularGeometry {
            reciprocal_condition: 0.0,
        },
        PlantError::InvalidLimits { min: 1.0, max: 0.0 },
    ];
    for e in errors {
        let msg = e.to_string();
        assert!(
            msg.chars().next().is_some_and(|c| c.is_lowercase()),
            "{msg}"
        );
        assert!(!msg.ends_with('.'), "{msg}");
    }
}

#[test]
fn reference_vehicle_has_the_documented_values() {
    let spec = VehicleSpec::reference();
    assert_eq!(
        (spec.mass, spec.arm_length, spec.torque_coefficient),
        (0.8, 0.17, 0.016)
    );
    assert_eq!(
        spec.inertia,
        Matrix3::from_diagonal(&Vector3::new(0.005, 0.005, 0.009))
    );
    let params = QuadrotorParams::reference();
    assert!(params.mixer().limits().is_unlimited());
    assert_eq!(
        *params.allocation().matrix(),
        *Allocation::plus(0.17, 0.016).expect("valid").matrix()
    );
    assert_eq!(params.body_drag(), &Vector3::zeros());
    let plant = Quadrotor::reference();
    assert!(plant.wind().is_calm());
    assert_eq!(*plant.gravity_world(), aerobat_core::standard_gravity());
    // Hover needs 1.962 N per rotor, a quarter of the optional 8 N limit.
    let hover = plant
        .mix(&Wrench::thrust_only(0.8 * 9.81))
        .actuation
        .rotor_forces;
    assert!(
        hover
            .iter()
            .all(|&f| (f - 1.962).abs() < 1e-12 && RotorLimits::reference().contains(f))
    );
}

#[test]
fn plants_are_send_sync_for_parallel_campaigns() {
    // A compile-time check: Monte Carlo campaigns share plants across rayon threads.
    fn shareable<T: Send + Sync + Clone>(_: &T) {}
    let plant = Quadrotor::reference().with_external_wrench(|_, _| ExternalWrench::default());
    shareable(&plant);
    shareable(&plant.with_motor_lag(MotorLag::new(0.02).expect("valid")));
}

#[test]
fn wind_without_drag_is_calm_air_and_refused_by_the_checked_builder() {
    // The claim of `Wind`'s docs: without drag the wind changes nothing (same derivative) ...
    let wind = Wind::constant(Vector3::new(5.0, -2.0, 1.0)).expect("finite wind");
    let x = spinning_state(Vector3::new(0.3, -0.2, 0.5));
    let u = Wrench::new(9.0, Vector3::new(0.01, -0.02, 0.005));
    let calm = Quadrotor::reference();
    let windy = Quadrotor::reference().with_wind(wind.clone());
    assert_eq!(calm.derivative(1.0, &x, &u), windy.derivative(1.0, &x, &u));
    // ... so the checked builder refuses it, and accepts it once there is drag, which it feels.
    assert_eq!(
        Quadrotor::reference().try_with_wind(wind.clone()).err(),
        Some(PlantError::WindWithoutDrag)
    );
    let dragged = QuadrotorParams::reference()
        .with_body_drag([0.1, 0.1, 0.2])
        .expect("valid drag");
    let plant = Quadrotor::new(dragged.clone())
        .try_with_wind(wind)
        .expect("drag lets the wind act");
    assert_ne!(
        plant.derivative(1.0, &x, &u),
        Quadrotor::new(dragged).derivative(1.0, &x, &u)
    );
    assert!(Quadrotor::reference().try_with_wind(Wind::calm()).is_ok());
}
