//! What the end-to-end tests fly and the one way they fly it: an initial error relative to the
//! reference, a scenario (reference, start, duration, initial error), the ideal plant Σ for any
//! mass properties and gravity, the built-in scenarios (the paper's cycloid, the 2 g vertical
//! loop, a minimum-snap course), and [`fly`], the real simulator's continuous-time closed loop.

use aerobat_control::{DynamicGains, Pole, QuasiStaticGains};
use aerobat_core::{
    Controller, Plant, Reference, ReferenceSample, RigidBodyParams, RigidBodyState,
};
use aerobat_flat::{
    Circle, FlatReference, Heading, MinSnap, PaperCycloid, TimeAllocation, Waypoint,
};
use aerobat_plant::IdealQuadrotor;
use aerobat_sim::{SimConfig, SimError, Simulation, TraceRow};
use aerobat_so3::{exp, rot_z};
use nalgebra::Vector3;

/// The initial error of a run relative to the reference sample r₀ at its start: the body state
/// r_R + `position`, ṙ_R + `velocity`, R_R·exp(`tilt`)·Rz(`twist`) with `tilt` horizontal (so
/// that the twist of D = R_Rᵀ R is `twist`), ω = Dᵀω̄_R + `omega`.
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, standard_gravity};
/// use aerobat_tests::InitialError;
/// use nalgebra::Vector3;
/// let r0 = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
/// let x0 = InitialError::offset(Vector3::new(0.5, 0.0, 0.0), 0.0).body(&r0);
/// assert_eq!(x0.position_world, Vector3::new(0.5, 0.0, 1.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialError {
    /// d(0), world coordinates, m.
    pub position: Vector3<f64>,
    /// ḋ(0), world coordinates, m/s.
    pub velocity: Vector3<f64>,
    /// The tilt of D(0) as a rotation vector with zero z (reference coordinates), rad.
    pub tilt: Vector3<f64>,
    /// The twist δ(0) of D(0), rad.
    pub twist: f64,
    /// The body rate beyond the reference's, body coordinates, rad/s.
    pub omega: Vector3<f64>,
}

impl InitialError {
    /// No error: the body on the reference.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_tests::InitialError::none().twist, 0.0);
    /// ```
    #[must_use]
    pub fn none() -> Self {
        Self::offset(Vector3::zeros(), 0.0)
    }

    /// A position offset and a twist, with the reference's velocity and rates (so the initial
    /// error rates are those the offsets imply).
    ///
    /// # Example
    /// ```
    /// use aerobat_tests::InitialError;
    /// assert_eq!(InitialError::offset(nalgebra::Vector3::x(), 0.5).velocity, nalgebra::Vector3::zeros());
    /// ```
    #[must_use]
    pub fn offset(position: Vector3<f64>, twist: f64) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            tilt: Vector3::zeros(),
            twist,
            omega: Vector3::zeros(),
        }
    }

    /// The paper's illustration: d(0) = (1, 0.5, 0), δ(0) = 0.99π, no other error.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_tests::InitialError::paper().position.x, 1.0);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self::offset(Vector3::new(1.0, 0.5, 0.0), 0.99 * core::f64::consts::PI)
    }

    /// A moderate error in every component (|d(0)| = 0.62 m, δ(0) = 2 rad).
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_tests::InitialError::moderate().twist, 2.0);
    /// ```
    #[must_use]
    pub fn moderate() -> Self {
        Self {
            position: Vector3::new(0.5, -0.3, 0.2),
            velocity: Vector3::new(0.1, 0.2, -0.1),
            tilt: Vector3::new(0.2, -0.1, 0.0),
            twist: 2.0,
            omega: Vector3::new(0.1, -0.2, 0.3),
        }
    }

    /// A large error in every component (|d(0)| = 1.2 m, 0.5 rad tilt, δ(0) = 2.5 rad,
    /// |ω − Dᵀω̄_R| = 1.5 rad/s).
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_tests::InitialError::large().twist, 2.5);
    /// ```
    #[must_use]
    pub fn large() -> Self {
        Self {
            position: Vector3::new(1.0, -0.5, -0.3),
            velocity: Vector3::new(0.5, -0.5, -0.2),
            tilt: Vector3::new(0.4, 0.3, 0.0),
            twist: 2.5,
            omega: Vector3::new(1.0, -1.0, 0.5),
        }
    }

    /// The body state with this error relative to `r0`.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{ReferenceSample, standard_gravity};
    /// use aerobat_tests::InitialError;
    /// use nalgebra::Vector3;
    /// let r0 = ReferenceSample::hover(0.0, Vector3::zeros(), 0.3, standard_gravity());
    /// let x0 = InitialError::none().body(&r0);
    /// assert_eq!(x0.world_from_body, r0.world_from_reference);
    /// ```
    #[must_use]
    pub fn body(&self, r0: &ReferenceSample) -> RigidBodyState {
        let d = exp(&self.tilt) * rot_z(self.twist);
        RigidBodyState::new(
            r0.position() + self.position,
            r0.velocity() + self.velocity,
            r0.world_from_reference * d,
            d.inverse() * r0.omega_reference() + self.omega,
        )
    }
}

/// A tracking scenario of the end-to-end tests: a reference, a start time and duration, and the
/// initial error.
pub struct Scenario {
    /// Name for messages.
    pub name: &'static str,
    /// The reference.
    pub reference: Box<dyn Reference>,
    /// Start time, s.
    pub t0: f64,
    /// Duration, s.
    pub duration: f64,
    /// The initial error relative to the reference at t0.
    pub error: InitialError,
}

impl Scenario {
    /// The reference sample at the start.
    ///
    /// # Example
    /// ```
    /// let s = aerobat_tests::paper_scenario();
    /// assert_eq!(s.start().t, s.t0);
    /// ```
    #[must_use]
    pub fn start(&self) -> ReferenceSample {
        self.reference
            .sample(self.t0)
            .expect("the scenario's reference is defined at its start")
    }

    /// The initial rigid-body state: the [`InitialError`] applied to `r0` (the sample at t0).
    ///
    /// # Example
    /// ```
    /// let s = aerobat_tests::paper_scenario();
    /// let r0 = s.start();
    /// assert!((s.initial_state(&r0).position_world - r0.position()).norm() > 1.0);
    /// ```
    #[must_use]
    pub fn initial_state(&self, r0: &ReferenceSample) -> RigidBodyState {
        self.error.body(r0)
    }
}

/// Flies `controller` on `plant` through `scenario` in the real simulator's continuous-time
/// closed loop (the controller evaluated at every RK4 stage) with step `dt`, from the scenario's
/// initial state and the controller's own initial state; returns every row (one per step, the
/// start included) and how the run ended.
///
/// # Example
/// ```
/// use aerobat_control::{DynamicFeedback, DynamicGains};
/// use aerobat_plant::IdealQuadrotor;
/// let mut scenario = aerobat_tests::paper_scenario();
/// scenario.duration = 0.1;
/// let plant = IdealQuadrotor::reference();
/// let law = DynamicFeedback::new(*plant.rigid_body(), DynamicGains::default());
/// let (rows, status) = aerobat_tests::fly(plant, law, &scenario, 1e-2);
/// assert!(status.is_ok() && rows.len() == 11);
/// ```
pub fn fly<P: Plant, C: Controller>(
    plant: P,
    controller: C,
    scenario: &Scenario,
    dt: f64,
) -> (Vec<TraceRow>, Result<(), SimError>) {
    let x0 = scenario.initial_state(&scenario.start());
    let config = SimConfig::new(dt, scenario.duration).with_t0(scenario.t0);
    let sim = Simulation::new(plant, controller, &*scenario.reference, x0, config)
        .expect("a valid simulation");
    let (rows, report) = sim.run_collect();
    (rows, report.result)
}

/// The ideal plant Σ (no rotor limits, drag or wind) with the mass properties `params`, the
/// reference vehicle's rotors and the gravity `gravity_world`.
///
/// # Example
/// ```
/// use aerobat_core::standard_gravity;
/// let plant = aerobat_tests::ideal_plant(*aerobat_plant::IdealQuadrotor::reference().rigid_body(), standard_gravity());
/// assert_eq!(plant, aerobat_plant::IdealQuadrotor::reference());
/// ```
#[must_use]
pub fn ideal_plant(params: RigidBodyParams, gravity_world: Vector3<f64>) -> IdealQuadrotor {
    IdealQuadrotor::new(params, *IdealQuadrotor::reference().allocation())
        .with_gravity(gravity_world)
        .expect("a finite gravity")
}

/// The paper's §5 scenario: the curtate cycloid with the velocity heading, d(0) = (1, 0.5, 0),
/// δ(0) = 0.99π, 15 s.
///
/// # Example
/// ```
/// assert_eq!(aerobat_tests::paper_scenario().duration, 15.0);
/// ```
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
        error: InitialError::paper(),
    }
}

/// The default vertical loop (radius 1.5 m, 2 g, upside down at the top) with the velocity
/// heading, from the given initial position error and twist, 15 s (≈ 8.6 loops).
///
/// # Example
/// ```
/// let s = aerobat_tests::loop_scenario(nalgebra::Vector3::zeros(), 0.5);
/// assert_eq!(s.error.twist, 0.5);
/// ```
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
        error: InitialError::offset(position_error, twist),
    }
}

/// A minimum-snap course through six 3-D waypoints (rest to rest), fixed heading along world x.
///
/// # Example
/// ```
/// assert!(aerobat_tests::min_snap_scenario().duration > 5.0);
/// ```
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
        error: InitialError::offset(Vector3::new(0.3, -0.2, 0.1), 0.5),
    }
}

/// The reference vehicle's mass properties (the paper's Σ: m = 0.8 kg,
/// Θ = diag(0.005, 0.005, 0.009) kg·m²).
#[must_use]
pub fn reference_params() -> RigidBodyParams {
    *IdealQuadrotor::reference().rigid_body()
}

/// The dynamic feedback's gains with every pole at −1.5 rad/s, the paper's choice.
#[must_use]
pub fn paper_dynamic_gains() -> DynamicGains {
    DynamicGains::from_poles(&[Pole::Real(-1.5); 4], &[Pole::Real(-1.5); 2]).expect("stable poles")
}

/// The quasi-static feedback's gains with every pole at −1.5 rad/s, the paper's choice.
#[must_use]
pub fn paper_quasi_static_gains() -> QuasiStaticGains {
    QuasiStaticGains::from_poles(
        &[Pole::Real(-1.5); 2],
        &[Pole::Real(-1.5); 4],
        &[Pole::Real(-1.5); 2],
    )
    .expect("stable poles")
}
