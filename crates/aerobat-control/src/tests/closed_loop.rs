//! Test (c), the test that proves the laws: the controller in continuous-time closed loop with
//! a rigid-body plant (RKMK4, controller evaluated at every stage) must reproduce the designed
//! linear error dynamics — d(t) from (19) for the dynamic feedback, d̄(t) from (21a)/(21b) for
//! the quasi-static one, δ(t) from (17) for both — to ≤ 1e-7 at dt = 1e-3 over 6 s, and the
//! difference must shrink ≈ 16× when dt halves (RK4's order).

use aerobat_core::{ControlError, Controller, RigidBodyParams, RigidBodyState, RigidBodyTangent};
use aerobat_so3::{TiltTwist, exp, rot_z};
use nalgebra::{Matrix3, SMatrix, SVector, Vector2, Vector3};

use super::support::{
    RKMK_SIGN, RigidBodyPlant, SyntheticReference, closed_loop_derivative, companion, expm,
    linear_solution, rkmk4_step, transport_matrices,
};
use crate::{
    DynamicFeedback, DynamicGains, InitialThrust, Pole, QuasiStaticFeedback, QuasiStaticGains,
    ScalarGains,
};

const DURATION: f64 = 6.0;

fn params() -> RigidBodyParams {
    // A non-diagonal inertia, so that Θ and ω × Θω are exercised.
    RigidBodyParams::new(
        0.8,
        Matrix3::new(
            0.0050, 0.0003, -0.0001, 0.0003, 0.0060, 0.0002, -0.0001, 0.0002, 0.0090,
        ),
    )
    .expect("a valid inertia")
}

fn plant(reference: &SyntheticReference, params: RigidBodyParams) -> RigidBodyPlant {
    RigidBodyPlant {
        params,
        gravity: reference.gravity,
    }
}

/// The initial body state: r_R + d₀, ṙ_R + v_err, R_R·exp(tilt)·Rz(twist) with `tilt`
/// horizontal (so the twist of D is `twist`), and ω = Dᵀω̄_R + ω_err.
struct InitialError {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    tilt: Vector3<f64>,
    twist: f64,
    omega: Vector3<f64>,
}

impl InitialError {
    fn body(&self, reference: &SyntheticReference) -> RigidBodyState {
        let r = reference.sample(0.0);
        let d = exp(&self.tilt) * rot_z(self.twist);
        RigidBodyState::new(
            r.position_derivatives[0] + self.position,
            r.position_derivatives[1] + self.velocity,
            r.world_from_reference * d,
            d.inverse() * r.omega_derivatives[0] + self.omega,
        )
    }
}

/// δ and the error reference from the body state at time t.
fn twist_and_rate(reference: &SyntheticReference, t: f64, x: &RigidBodyState) -> (f64, f64) {
    let r = reference.sample(t);
    let d = r.world_from_reference.inverse() * x.world_from_body;
    let tt = TiltTwist::from_rotation(&d).expect("the tests stay away from D_zz = -1");
    let omega_d = x.omega_body - d.inverse() * r.omega_derivatives[0];
    (tt.twist(), tt.rates_from_omega(&omega_d).z)
}

/// A linear channel y⁽ᴺ⁾ + Σ cᵢ y⁽ⁱ⁾ = 0 advanced exactly by Φ = exp(A·dt).
struct Channel<const N: usize> {
    phi: SMatrix<f64, N, N>,
    y: SVector<f64, N>,
}

impl<const N: usize> Channel<N> {
    fn new(gains: &ScalarGains<N>, y0: SVector<f64, N>, dt: f64) -> Self {
        Self {
            phi: expm(&(companion(gains.coefficients()) * dt)),
            y: y0,
        }
    }
    fn step(&mut self) -> f64 {
        self.y = self.phi * self.y;
        self.y[0]
    }
}

#[derive(Debug, Clone, Copy)]
struct Exactness {
    position: f64,
    twist: f64,
    min_alignment: f64,
}

fn simulate<C: Controller>(
    plant: &RigidBodyPlant,
    law: &C,
    twist_gains: &ScalarGains<2>,
    reference: &SyntheticReference,
    start: (RigidBodyState, C::State),
    dt: f64,
    mut compare: impl FnMut(f64, &RigidBodyState) -> f64,
) -> Result<(f64, f64, f64), ControlError> {
    let (delta0, delta_rate0) = twist_and_rate(reference, 0.0, &start.0);
    let mut twist = Channel::new(twist_gains, SVector::<f64, 2>::new(delta0, delta_rate0), dt);
    let f = |t: f64, s: &(RigidBodyState, C::State)| {
        closed_loop_derivative(plant, law, reference, t, s)
    };
    let mut s = start;
    let steps = (DURATION / dt).round() as usize;
    let (mut worst_position, mut worst_twist, mut min_alignment) = (0.0f64, 0.0f64, f64::INFINITY);
    for n in 0..steps {
        let t = n as f64 * dt;
        s = rkmk4_step(&s, t, dt, RKMK_SIGN, &f)?;
        let t1 = (n + 1) as f64 * dt;
        worst_position = worst_position.max(compare(t1, &s.0));
        let (delta, _) = twist_and_rate(reference, t1, &s.0);
        worst_twist = worst_twist.max((delta - twist.step()).abs());
        let r = reference.sample(t1);
        let dzz = (r.world_from_reference.inverse() * s.0.world_from_body).matrix()[(2, 2)];
        min_alignment = min_alignment.min(dzz);
    }
    Ok((worst_position, worst_twist, min_alignment))
}

/// Dynamic feedback: d(t) against (19) per world axis, from (d, ḋ, d̈, d⁽³⁾)(0) implied by the
/// state and ξ(0).
fn dynamic_exactness(
    plant: &RigidBodyPlant,
    law: &DynamicFeedback,
    reference: &SyntheticReference,
    error: &InitialError,
    dt: f64,
) -> Result<Exactness, ControlError> {
    let x0 = error.body(reference);
    let r0 = reference.sample(0.0);
    let xi0 = law.initial_state(0.0, &x0, &r0);
    let rd = &r0.position_derivatives;
    let rot = x0.world_from_body.matrix();
    let e3 = Vector3::z();
    let d0 = x0.position_world - rd[0];
    let d1 = x0.velocity_world - rd[1];
    let d2 = reference.gravity + rot * e3 * xi0.x - rd[2];
    let d3 = rot * x0.omega_body.cross(&e3) * xi0.x + rot * e3 * xi0.y - rd[3];
    let mut axes: Vec<Channel<4>> = (0..3)
        .map(|i| {
            Channel::new(
                &law.gains().position()[i],
                SVector::<f64, 4>::new(d0[i], d1[i], d2[i], d3[i]),
                dt,
            )
        })
        .collect();
    let compare = |t: f64, x: &RigidBodyState| {
        let d = x.position_world - reference.position_derivative(t, 0);
        let linear = Vector3::new(axes[0].step(), axes[1].step(), axes[2].step());
        (d - linear).norm()
    };
    let (position, twist, min_alignment) = simulate(
        plant,
        law,
        law.gains().twist(),
        reference,
        (x0, xi0),
        dt,
        compare,
    )?;
    Ok(Exactness {
        position,
        twist,
        min_alignment,
    })
}

/// The reference-coordinate error jet (d̄, …, d̄⁽³⁾)(0) that the quasi-static law implies,
/// computed independently with the explicit transport matrices M_k.
fn quasi_static_initial_jet(
    gains: &QuasiStaticGains,
    reference: &SyntheticReference,
    x: &RigidBodyState,
) -> [Vector3<f64>; 4] {
    let r = reference.sample(0.0);
    let q = r.world_from_reference.inverse();
    let m = transport_matrices(&r.omega_derivatives);
    let d = q * x.world_from_body;
    let dz = d * Vector3::z();
    let rd = &r.position_derivatives;
    let c = gains.along().coefficients();
    let db0 = q * (x.position_world - rd[0]);
    let db1 = q * (x.velocity_world - rd[1]) - m[1] * db0;
    let dz2 = -c[1] * db1.z - c[0] * db0.z;
    let a2 = q * (rd[2] - reference.gravity);
    let k2 = m[1] * db1 * 2.0 + m[2] * db0;
    let xi1 = (a2.z + dz2 + k2.z) / dz.z;
    let db2 = dz * xi1 - a2 - k2;
    let a3 = q * rd[3];
    let k3 = m[1] * db2 * 3.0 + m[2] * db1 * 3.0 + m[3] * db0;
    let u = d * x.omega_body.cross(&Vector3::z());
    let dz3 = -c[1] * dz2 - c[0] * db1.z;
    let xi2 = (a3.z + dz3 + k3.z - u.z * xi1) / dz.z;
    let db3 = u * xi1 + dz * xi2 - a3 - k3;
    assert!((db2.z - dz2).abs() < 1e-12 && (db3.z - dz3).abs() < 1e-12);
    [db0, db1, db2, db3]
}

/// Quasi-static feedback: d̄ᶻ(t) against (21a), (d̄ˣ, d̄ʸ)(t) against (21b).
fn quasi_static_exactness(
    plant: &RigidBodyPlant,
    law: &QuasiStaticFeedback,
    reference: &SyntheticReference,
    error: &InitialError,
    dt: f64,
) -> Result<Exactness, ControlError> {
    let x0 = error.body(reference);
    let jet = quasi_static_initial_jet(law.gains(), reference, &x0);
    let mut along = Channel::new(
        law.gains().along(),
        SVector::<f64, 2>::new(jet[0].z, jet[1].z),
        dt,
    );
    let mut lateral: Vec<Channel<4>> = (0..2)
        .map(|i| {
            Channel::new(
                &law.gains().lateral()[i],
                SVector::<f64, 4>::new(jet[0][i], jet[1][i], jet[2][i], jet[3][i]),
                dt,
            )
        })
        .collect();
    let compare = |t: f64, x: &RigidBodyState| {
        let r = reference.sample(t);
        let d_bar =
            r.world_from_reference.inverse() * (x.position_world - r.position_derivatives[0]);
        let linear = Vector3::new(lateral[0].step(), lateral[1].step(), along.step());
        (d_bar - linear).norm()
    };
    let (position, twist, min_alignment) = simulate(
        plant,
        law,
        law.gains().twist(),
        reference,
        (x0, ()),
        dt,
        compare,
    )?;
    Ok(Exactness {
        position,
        twist,
        min_alignment,
    })
}

/// Runs at dt = 1e-3 and 5e-4, prints the numbers and checks the bound and the order.
fn check_exactness(name: &str, run: impl Fn(f64) -> Result<Exactness, ControlError>) {
    let coarse = run(1e-3).unwrap_or_else(|e| panic!("{name}: closed loop failed: {e}"));
    let fine = run(5e-4).unwrap_or_else(|e| panic!("{name}: closed loop failed: {e}"));
    eprintln!(
        "{name}: max |d - d_lin| = {:.3e} (dt 1e-3), {:.3e} (dt 5e-4), ratio {:.2}; \
         max |delta - delta_lin| = {:.3e}, {:.3e}; min D_zz = {:.3}",
        coarse.position,
        fine.position,
        coarse.position / fine.position,
        coarse.twist,
        fine.twist,
        coarse.min_alignment
    );
    for (what, c, f) in [
        ("position", coarse.position, fine.position),
        ("twist", coarse.twist, fine.twist),
    ] {
        assert!(c <= 1e-7, "{name}: {what} error {c:e} > 1e-7 at dt = 1e-3");
        if f > 1e-12 {
            let ratio = c / f;
            assert!(
                (10.0..=22.0).contains(&ratio),
                "{name}: {what} error ratio {ratio} not ≈ 16 ({c:e} -> {f:e})"
            );
        }
    }
}

fn wavy_error() -> InitialError {
    InitialError {
        position: Vector3::new(0.5, -0.3, 0.2),
        velocity: Vector3::new(0.1, 0.2, -0.1),
        tilt: Vector3::new(0.2, -0.1, 0.0),
        twist: 2.0,
        omega: Vector3::new(0.1, -0.2, 0.3),
    }
}

/// The paper's illustration: d(0) = (1, 0.5, 0), δ(0) = 0.99π, no other error.
fn paper_error() -> InitialError {
    InitialError {
        position: Vector3::new(1.0, 0.5, 0.0),
        velocity: Vector3::zeros(),
        tilt: Vector3::zeros(),
        twist: 0.99 * core::f64::consts::PI,
        omega: Vector3::zeros(),
    }
}

fn fast_error() -> InitialError {
    InitialError {
        position: Vector3::new(1.0, -0.5, -0.3),
        velocity: Vector3::new(0.5, -0.5, -0.2),
        tilt: Vector3::new(0.4, 0.3, 0.0),
        twist: 2.5,
        omega: Vector3::new(1.0, -1.0, 0.5),
    }
}

fn mixed_dynamic_gains() -> DynamicGains {
    DynamicGains::from_axis_poles(
        [
            &[
                Pole::Real(-1.0),
                Pole::Real(-1.5),
                Pole::Real(-2.0),
                Pole::Real(-2.5),
            ],
            &[
                Pole::ConjugatePair { re: -1.2, im: 0.8 },
                Pole::ConjugatePair { re: -2.0, im: 0.5 },
            ],
            &[Pole::Real(-1.5); 4],
        ],
        &[Pole::ConjugatePair { re: -1.5, im: 1.0 }],
    )
    .expect("stable poles")
}

fn mixed_quasi_static_gains() -> QuasiStaticGains {
    QuasiStaticGains::from_axis_poles(
        &[Pole::Real(-2.0), Pole::Real(-1.2)],
        [
            &[
                Pole::Real(-1.0),
                Pole::Real(-1.5),
                Pole::Real(-2.0),
                Pole::Real(-2.5),
            ],
            &[
                Pole::ConjugatePair { re: -1.2, im: 0.8 },
                Pole::ConjugatePair { re: -2.0, im: 0.5 },
            ],
        ],
        &[Pole::ConjugatePair { re: -1.5, im: 1.0 }],
    )
    .expect("stable poles")
}

#[test]
fn dynamic_feedback_reproduces_the_linear_error_dynamics_on_a_wavy_inconsistent_reference() {
    let reference = SyntheticReference::wavy();
    let r0 = reference.sample(0.0);
    // An explicit ξ(0) off the nominal one, so that d̈(0), d⁽³⁾(0) are far from zero.
    let xi0 = Vector2::new(r0.specific_thrust[0] + 1.5, r0.specific_thrust[1] - 0.7);
    let law = DynamicFeedback::new(params(), mixed_dynamic_gains())
        .with_initial_thrust(InitialThrust::Explicit(xi0));
    check_exactness("dynamic/wavy", |dt| {
        dynamic_exactness(
            &plant(&reference, params()),
            &law,
            &reference,
            &wavy_error(),
            dt,
        )
    });
}

#[test]
fn dynamic_feedback_reproduces_the_linear_error_dynamics_on_a_fast_reference() {
    let reference = SyntheticReference::fast();
    let fast = [
        Pole::Real(-2.0),
        Pole::Real(-3.0),
        Pole::ConjugatePair { re: -2.5, im: 1.5 },
    ];
    let law = DynamicFeedback::new(
        params(),
        DynamicGains::from_poles(&fast, &[Pole::Real(-3.0), Pole::Real(-4.0)]).expect("stable"),
    );
    check_exactness("dynamic/fast", |dt| {
        dynamic_exactness(
            &plant(&reference, params()),
            &law,
            &reference,
            &fast_error(),
            dt,
        )
    });
}

#[test]
fn quasi_static_feedback_reproduces_the_linear_error_dynamics_on_a_fast_reference() {
    let reference = SyntheticReference::fast();
    let fast = [
        Pole::Real(-2.0),
        Pole::Real(-3.0),
        Pole::ConjugatePair { re: -2.5, im: 1.5 },
    ];
    let law = QuasiStaticFeedback::new(
        params(),
        QuasiStaticGains::from_poles(
            &[Pole::Real(-3.0), Pole::Real(-2.0)],
            &fast,
            &[Pole::Real(-3.0), Pole::Real(-4.0)],
        )
        .expect("stable"),
    );
    check_exactness("quasi-static/fast", |dt| {
        quasi_static_exactness(
            &plant(&reference, params()),
            &law,
            &reference,
            &fast_error(),
            dt,
        )
    });
}

#[test]
fn dynamic_feedback_reproduces_the_linear_error_dynamics_on_a_tilted_circle() {
    let reference = SyntheticReference::consistent_circle(1.5, 0.8);
    let law = DynamicFeedback::new(params(), DynamicGains::default());
    check_exactness("dynamic/circle", |dt| {
        dynamic_exactness(
            &plant(&reference, params()),
            &law,
            &reference,
            &paper_error(),
            dt,
        )
    });
}

#[test]
fn quasi_static_feedback_reproduces_the_linear_error_dynamics_on_a_wavy_inconsistent_reference() {
    let reference = SyntheticReference::wavy();
    let law = QuasiStaticFeedback::new(params(), mixed_quasi_static_gains());
    check_exactness("quasi-static/wavy", |dt| {
        quasi_static_exactness(
            &plant(&reference, params()),
            &law,
            &reference,
            &wavy_error(),
            dt,
        )
    });
}

#[test]
fn quasi_static_feedback_reproduces_the_linear_error_dynamics_on_a_tilted_circle() {
    let reference = SyntheticReference::consistent_circle(1.5, 0.8);
    let law = QuasiStaticFeedback::new(params(), QuasiStaticGains::default());
    check_exactness("quasi-static/circle", |dt| {
        quasi_static_exactness(
            &plant(&reference, params()),
            &law,
            &reference,
            &paper_error(),
            dt,
        )
    });
}

/// The integrator used above is 4th order only with the right commutator sign: on
/// Ṙ = R hat ω(t) with R(t) = exp(t â) exp(t² b̂) exactly, ω = exp(−t² b̂)a + 2tb, halving h
/// divides the error by ≈ 16 with `RKMK_SIGN`; with the other sign the method drops to 2nd
/// order (ratio ≈ 4).
#[test]
fn rkmk_sign_gives_fourth_order() {
    let a = Vector3::new(0.7, -0.4, 1.1);
    let b = Vector3::new(-0.3, 0.8, 0.5);
    let exact = |t: f64| exp(&(a * t)) * exp(&(b * (t * t)));
    let omega = |t: f64| exp(&(b * (t * t))).inverse() * a + b * (2.0 * t);
    let error = |h: f64, sign: f64| {
        let f = |t: f64, _x: &RigidBodyState| -> Result<RigidBodyTangent, ()> {
            Ok(RigidBodyTangent {
                velocity_world: Vector3::zeros(),
                acceleration_world: Vector3::zeros(),
                omega_body: omega(t),
                angular_acceleration_body: Vector3::zeros(),
            })
        };
        let mut x = RigidBodyState::at_rest(Vector3::zeros());
        let steps = (1.0 / h).round() as usize;
        for n in 0..steps {
            x = rkmk4_step(&x, n as f64 * h, h, sign, &f).expect("no failure");
        }
        (x.world_from_body.matrix() - exact(1.0).matrix()).norm()
    };
    let good = error(0.02, RKMK_SIGN) / error(0.01, RKMK_SIGN);
    let bad = error(0.02, -RKMK_SIGN) / error(0.01, -RKMK_SIGN);
    assert!(
        (14.0..=18.0).contains(&good),
        "ratio with the chosen sign: {good}"
    );
    assert!(
        (3.0..=5.0).contains(&bad),
        "ratio with the other sign: {bad}"
    );
}

/// The linear reference solution itself: exp(A t) of the companion matrix against the closed
/// forms (1 + 1.5t)e^{−1.5t} of (s + 1.5)² and (1 + pt + p²t²/2 + p³t³/6)e^{−pt} of (s + p)⁴,
/// and the stepped channel against the direct solution.
#[test]
fn linear_reference_solution_matches_closed_forms() {
    let g2 = ScalarGains::<2>::default();
    let g4 = ScalarGains::<4>::repeated(-1.5).expect("stable");
    for t in [0.0, 0.3, 1.0, 4.0, 6.0] {
        let y2 = linear_solution(g2.coefficients(), &SVector::<f64, 2>::new(1.0, 0.0), t);
        assert!((y2 - (1.0 + 1.5 * t) * (-1.5 * t).exp()).abs() < 1e-14);
        let p = 1.5;
        let y4 = linear_solution(
            g4.coefficients(),
            &SVector::<f64, 4>::new(1.0, 0.0, 0.0, 0.0),
            t,
        );
        let closed = (1.0 + p * t + (p * t).powi(2) / 2.0 + (p * t).powi(3) / 6.0) * (-p * t).exp();
        assert!((y4 - closed).abs() < 1e-13, "{y4} vs {closed}");
    }
    let y0 = SVector::<f64, 4>::new(0.3, -1.0, 2.0, 0.5);
    let mut ch = Channel::new(&g4, y0, 1e-3);
    let mut last = 0.0;
    for _ in 0..6000 {
        last = ch.step();
    }
    assert!((last - linear_solution(g4.coefficients(), &y0, 6.0)).abs() < 1e-12);
}

/// The check can fail: a plant whose mass is 2 % off the controller's model (the only change)
/// leaves errors far above 1e-3 m for both laws.
#[test]
fn a_model_mismatch_breaks_exactness() {
    let reference = SyntheticReference::wavy();
    let heavier = RigidBodyParams::new(0.8 * 1.02, *params().inertia()).expect("valid");
    let plant = plant(&reference, heavier);
    let dynamic = DynamicFeedback::new(params(), DynamicGains::default());
    let quasi_static = QuasiStaticFeedback::new(params(), QuasiStaticGains::default());
    let a = dynamic_exactness(&plant, &dynamic, &reference, &wavy_error(), 1e-3).expect("regular");
    let b = quasi_static_exactness(&plant, &quasi_static, &reference, &wavy_error(), 1e-3)
        .expect("regular");
    eprintln!(
        "2 % mass mismatch: dynamic {:.3e} m, quasi-static {:.3e} m",
        a.position, b.position
    );
    assert!(a.position > 1e-3 && b.position > 1e-3);
}

/// The orders the laws declare, and the quasi-static law refusing a snap-order sample with a
/// typed error (it would otherwise read ω̄̈_R = ω̄⃛_R = 0) while the dynamic law, which needs
/// no more, gives the same command from a snap sample as from the full one.
#[test]
fn laws_declare_and_check_their_reference_order() {
    use aerobat_core::{ReferenceOrder, State};
    let reference = SyntheticReference::wavy();
    let full = reference.sample(0.7);
    let mut snap = full;
    snap.order = ReferenceOrder::Snap;
    snap.omega_derivatives[2] = Vector3::zeros();
    snap.omega_derivatives[3] = Vector3::zeros();
    snap.position_derivatives[5] = Vector3::zeros();
    snap.position_derivatives[6] = Vector3::zeros();
    let x = RigidBodyState::new(
        full.position() + Vector3::new(0.1, -0.2, 0.05),
        full.velocity() + Vector3::new(0.0, 0.1, 0.0),
        full.world_from_reference * exp(&Vector3::new(0.1, 0.05, -0.3)),
        Vector3::new(0.2, 0.1, -0.1),
    );
    let quasi_static = QuasiStaticFeedback::new(params(), QuasiStaticGains::default());
    assert_eq!(quasi_static.reference_order(), ReferenceOrder::Full);
    assert!(quasi_static.evaluate(0.7, &x, &(), &full).is_ok());
    assert_eq!(
        quasi_static.evaluate(0.7, &x, &(), &snap).unwrap_err(),
        ControlError::ReferenceOrder {
            needed: ReferenceOrder::Full,
            provided: ReferenceOrder::Snap,
        }
    );
    let dynamic = DynamicFeedback::new(params(), DynamicGains::default());
    assert_eq!(dynamic.reference_order(), ReferenceOrder::Snap);
    let z = dynamic.initial_state(0.7, &x, &full);
    assert!(z.is_finite());
    let from_full = dynamic.evaluate(0.7, &x, &z, &full).expect("regular");
    let from_snap = dynamic.evaluate(0.7, &x, &z, &snap).expect("regular");
    assert_eq!(from_full.wrench, from_snap.wrench);
    assert_eq!(from_full.state_derivative, from_snap.state_derivative);
}
