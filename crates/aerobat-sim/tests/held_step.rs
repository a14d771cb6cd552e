//! `Integrator::step_held` against the closure form it replaces in the sampled-data loop: the
//! same state, bit for bit, for the quadrotor in each configuration (the paper's Σ, as a
//! `Quadrotor` and as the branch-free `IdealQuadrotor`, and with drag in wind, rotor limits, an
//! external hook or motor lag), for both integrators, over seeded states and commands.

use aerobat_core::{Plant, RigidBodyState, State, Wrench};
use aerobat_plant::{IdealQuadrotor, MotorLag, Quadrotor, RotorLimits, SaturationPolicy, Wind};
use aerobat_sim::Integrator;
use nalgebra::{Rotation3, Vector3};

/// A small deterministic generator (splitmix64), so the test needs no RNG crate.
struct Seeded(u64);

impl Seeded {
    fn uniform(&mut self, scale: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        scale * (2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0)
    }

    fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(scale),
            self.uniform(scale),
            self.uniform(scale),
        )
    }

    fn state(&mut self) -> RigidBodyState {
        RigidBodyState::new(
            self.vector(2.0),
            self.vector(3.0),
            Rotation3::new(self.vector(1.5)),
            self.vector(4.0),
        )
    }

    fn wrench(&mut self) -> Wrench {
        Wrench::new(8.0 + self.uniform(6.0), self.vector(0.05))
    }
}

/// For `plant`, over 200 seeded states and commands and both integrators: `step_held` is the
/// closure step.
fn check<P: Plant>(name: &str, plant: &P, initial: impl Fn(&RigidBodyState) -> P::State)
where
    P::State: PartialEq + core::fmt::Debug,
{
    let mut rng = Seeded(7);
    for _ in 0..200 {
        let x = initial(&rng.state());
        let wrench = rng.wrench();
        let t = rng.uniform(5.0).abs();
        for integrator in [Integrator::Rk4, Integrator::Euler] {
            let held = integrator.step_held(plant, &x, t, 1e-3, &wrench);
            let closure = integrator
                .step(&x, t, 1e-3, |ts, s| {
                    Ok::<_, ()>(plant.derivative(ts, s, &wrench))
                })
                .expect("infallible");
            assert_eq!(held, closure, "{name}, {integrator:?}");
            assert!(held.is_finite(), "{name}");
        }
    }
}

#[test]
fn the_held_step_is_the_closure_step_for_every_plant_configuration() {
    let sigma = Quadrotor::reference();
    assert!(sigma.is_ideal());
    check("Σ", &sigma, |x| *x);
    check("Σ by reference", &&sigma, |x| *x);
    let ideal = sigma.ideal().expect("the reference vehicle is Σ");
    check("Σ as IdealQuadrotor", &ideal, |x| *x);

    let params = Quadrotor::reference()
        .params()
        .clone()
        .with_body_drag([0.1, 0.1, 0.2])
        .expect("drag");
    let drag = Quadrotor::new(params).with_wind(
        Wind::gust(
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(1.0, 1.0, 0.3),
            2.0,
            0.0,
        )
        .expect("gust"),
    );
    assert!(!drag.is_ideal());
    check("drag in gusty wind", &drag, |x| *x);

    let mixer = aerobat_plant::Mixer::new(
        *sigma.params().allocation(),
        RotorLimits::reference(),
        SaturationPolicy::Clamp,
    )
    .expect("mixer");
    let limited = Quadrotor::new(sigma.params().clone().with_mixer(mixer));
    assert!(!limited.is_ideal());
    check("rotor limits", &limited, |x| *x);

    let hooked =
        Quadrotor::reference().with_external_wrench(|t, _| aerobat_plant::ExternalWrench {
            force_world: Vector3::new(0.3 * t, 0.0, -0.1),
            torque_body: Vector3::new(0.0, 1e-3, 0.0),
        });
    assert!(!hooked.is_ideal());
    check("external hook", &hooked, |x| *x);

    let lagged = Quadrotor::reference().with_motor_lag(MotorLag::new(0.03).expect("lag"));
    // The lagged plant integrates the general rigid-body equations under the rotor states.
    assert!(lagged.quadrotor().is_ideal());
    assert!(drag.ideal().is_none() && limited.ideal().is_none() && hooked.ideal().is_none());
    let hover = Wrench::thrust_only(0.8 * 9.81);
    check("motor lag", &lagged, |x| lagged.initial_state(x, &hover));
}

/// The ideal plant's branch-free equations are the general ones of the quadrotor it comes
/// from (and of one with a hook that adds nothing), bit for bit, and it reports the same
/// actuation.
#[test]
fn the_ideal_quadrotor_is_the_papers_sigma() {
    let sigma = Quadrotor::reference();
    let ideal = sigma.ideal().expect("the reference vehicle is Σ");
    assert_eq!(ideal, IdealQuadrotor::reference());
    let hooked = Quadrotor::reference()
        .with_external_wrench(|_, _| aerobat_plant::ExternalWrench::default());
    let mut rng = Seeded(11);
    for _ in 0..200 {
        let (x, wrench, t) = (rng.state(), rng.wrench(), rng.uniform(5.0));
        assert_eq!(
            ideal.derivative(t, &x, &wrench),
            sigma.derivative(t, &x, &wrench)
        );
        assert_eq!(
            ideal.derivative(t, &x, &wrench),
            hooked.derivative(t, &x, &wrench)
        );
        assert_eq!(
            ideal.actuation(t, &x, &wrench),
            sigma.actuation(t, &x, &wrench)
        );
        // and the rigid-body equations with the command as the applied wrench
        assert_eq!(
            sigma.derivative(t, &x, &wrench),
            sigma.rigid_body_derivative(t, &x, &wrench)
        );
    }
}
