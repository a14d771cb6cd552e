//! The vehicle: validated quadrotor parameters (mass properties, mixer, body drag), the plant
//! [`Quadrotor`] whose state is the rigid body, [`IdealQuadrotor`], the paper's Σ as its own
//! plant (what a `Quadrotor` without rotor limits, drag and hook is, integrated without the
//! branches for them), and [`LaggedQuadrotor`], the vehicle whose rotor forces follow their
//! commands with a first-order lag and are plant states.
//!
//! Dynamics (world z up, Ṙ = R·hat(ω)):
//! m v̇ = m g + R e_z f − R D Rᵀ (v − v_wind(t)) + F_ext,   ṙ = v,
//! Θ ω̇ + ω × Θω = τ + τ_ext,
//! with (f, τ) the wrench the rotors produce (the command itself when nothing saturates and
//! motors do not lag), D = diag(d_x, d_y, d_z) the linear body drag (kg/s, rotor drag included),
//! F_ext (world) and τ_ext (body) from the optional external-wrench hook.

use std::sync::Arc;

use aerobat_core::{
    Actuation, Plant, PlantOutput, RigidBodyParams, RigidBodyState, RigidBodyTangent, Wrench,
    standard_gravity,
};
use nalgebra::{Vector3, Vector4};

use crate::PlantError;
use crate::allocation::Allocation;
use crate::config::VehicleSpec;
use crate::mixer::{Mix, Mixer, RotorLimits};
use crate::wind::Wind;

/// A force and torque applied to the vehicle from outside (tests, disturbances).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExternalWrench {
    /// Force at the center of mass, world coordinates, N.
    pub force_world: Vector3<f64>,
    /// Torque, body coordinates, N·m.
    pub torque_body: Vector3<f64>,
}

/// The external-wrench hook: a function of time (s) and rigid-body state. It is called at
/// every derivative evaluation and must not allocate or panic.
pub type ExternalWrenchFn = dyn Fn(f64, &RigidBodyState) -> ExternalWrench + Send + Sync;

/// Validated vehicle parameters: mass properties, the mixer (allocation, rotor limits,
/// saturation policy) and the linear body drag.
///
/// # Example
/// ```
/// use aerobat_core::RigidBodyParams;
/// use aerobat_plant::{Allocation, Mixer, QuadrotorParams};
/// let params = QuadrotorParams::new(
///     RigidBodyParams::diagonal(1.2, [0.01, 0.012, 0.02])?,
///     Mixer::unlimited(Allocation::x(0.2, 0.015)?),
/// ).with_body_drag([0.1, 0.1, 0.2])?;
/// assert_eq!(params.body_drag().z, 0.2);
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct QuadrotorParams {
    rigid_body: RigidBodyParams,
    mixer: Mixer,
    body_drag: Vector3<f64>,
}

impl QuadrotorParams {
    /// Parameters from validated parts, without drag.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::RigidBodyParams;
    /// use aerobat_plant::{Allocation, Mixer, QuadrotorParams};
    /// let p = QuadrotorParams::new(RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?, Mixer::unlimited(Allocation::plus(0.17, 0.016)?));
    /// assert_eq!(p.rigid_body().mass(), 0.8);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn new(rigid_body: RigidBodyParams, mixer: Mixer) -> Self {
        Self {
            rigid_body,
            mixer,
            body_drag: Vector3::zeros(),
        }
    }

    /// Validates a [`VehicleSpec`]: mass properties ([`PlantError::RigidBody`]), arm length and
    /// torque coefficient ([`PlantError::NonPositive`]), limits, policy weights, drag.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{PlantError, QuadrotorParams, VehicleSpec};
    /// let spec = VehicleSpec { torque_coefficient: 0.0, ..VehicleSpec::reference() };
    /// assert!(matches!(
    ///     QuadrotorParams::from_spec(&spec),
    ///     Err(PlantError::NonPositive { name: "torque_coefficient", .. })
    /// ));
    /// ```
    pub fn from_spec(spec: &VehicleSpec) -> Result<Self, PlantError> {
        let rigid_body = RigidBodyParams::new(spec.mass, spec.inertia)?;
        let allocation = Allocation::new(spec.layout, spec.arm_length, spec.torque_coefficient)?;
        let limits = RotorLimits::new(spec.rotor_force_min, spec.rotor_force_max)?;
        let mixer = Mixer::new(allocation, limits, spec.saturation_policy)?;
        Self::new(rigid_body, mixer).with_body_drag(spec.body_drag)
    }

    /// The reference vehicle of [`VehicleSpec::reference`] (unlimited rotors, no drag).
    ///
    /// # Example
    /// ```
    /// use approx::assert_relative_eq;
    /// let p = aerobat_plant::QuadrotorParams::reference();
    /// assert_relative_eq!(p.rigid_body().inertia()[(2, 2)], 0.009);
    /// assert_relative_eq!(p.allocation().characteristic_arm_length(), 0.17);
    /// ```
    #[must_use]
    pub fn reference() -> Self {
        Self::from_spec(&VehicleSpec::reference()).expect("the reference vehicle is valid")
    }

    /// The same parameters with linear body drag D = diag(d_x, d_y, d_z), kg/s, each ≥ 0.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{PlantError, QuadrotorParams};
    /// assert!(matches!(
    ///     QuadrotorParams::reference().with_body_drag([0.1, -0.1, 0.1]),
    ///     Err(PlantError::Negative { name: "body_drag", .. })
    /// ));
    /// ```
    pub fn with_body_drag(mut self, body_drag: [f64; 3]) -> Result<Self, PlantError> {
        for d in body_drag {
            if !d.is_finite() {
                return Err(PlantError::NonFinite { name: "body_drag" });
            }
            if d < 0.0 {
                return Err(PlantError::Negative {
                    name: "body_drag",
                    value: d,
                });
            }
        }
        self.body_drag = Vector3::from(body_drag);
        Ok(self)
    }

    /// The same parameters with another mixer (e.g. limits switched on).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Mixer, QuadrotorParams, RotorLimits, SaturationPolicy};
    /// let p = QuadrotorParams::reference();
    /// let mixer = Mixer::new(*p.allocation(), RotorLimits::reference(), SaturationPolicy::default())?;
    /// assert_eq!(p.with_mixer(mixer).mixer().limits().max(), 8.0);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn with_mixer(mut self, mixer: Mixer) -> Self {
        self.mixer = mixer;
        self
    }

    /// Mass properties.
    #[must_use]
    pub fn rigid_body(&self) -> &RigidBodyParams {
        &self.rigid_body
    }

    /// The mixer (allocation, limits, policy).
    #[must_use]
    pub fn mixer(&self) -> &Mixer {
        &self.mixer
    }

    /// The allocation.
    #[must_use]
    pub fn allocation(&self) -> &Allocation {
        self.mixer.allocation()
    }

    /// Body drag coefficients (d_x, d_y, d_z), kg/s.
    #[must_use]
    pub fn body_drag(&self) -> &Vector3<f64> {
        &self.body_drag
    }

    /// Whether `wind` can act on this vehicle: [`PlantError::WindWithoutDrag`] when the wind is
    /// not calm and every drag coefficient is zero (wind acts through the drag alone, so the
    /// flight would be the calm-air one).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{PlantError, QuadrotorParams, Wind};
    /// use nalgebra::Vector3;
    /// let wind = Wind::constant(Vector3::new(5.0, 0.0, 0.0))?;
    /// let bare = QuadrotorParams::reference();
    /// assert_eq!(bare.check_wind(&wind), Err(PlantError::WindWithoutDrag));
    /// assert_eq!(bare.check_wind(&Wind::calm()), Ok(()));
    /// assert_eq!(bare.with_body_drag([0.1, 0.1, 0.2])?.check_wind(&wind), Ok(()));
    /// # Ok::<(), PlantError>(())
    /// ```
    pub fn check_wind(&self, wind: &Wind) -> Result<(), PlantError> {
        if !wind.is_calm() && self.body_drag == Vector3::zeros() {
            return Err(PlantError::WindWithoutDrag);
        }
        Ok(())
    }
}

/// The first-order motor lag Ḟ = (F_cmd − F)/τ_m with time constant τ_m > 0 (s).
///
/// # Example
/// ```
/// use aerobat_plant::{MotorLag, PlantError};
/// assert_eq!(MotorLag::new(0.02)?.time_constant(), 0.02);
/// assert!(matches!(MotorLag::new(0.0), Err(PlantError::NonPositive { .. })));
/// # Ok::<(), PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorLag {
    time_constant: f64,
}

impl MotorLag {
    /// A lag with time constant τ_m (s), finite and positive.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{MotorLag, PlantError};
    /// assert!(matches!(MotorLag::new(f64::NAN), Err(PlantError::NonFinite { .. })));
    /// ```
    pub fn new(time_constant: f64) -> Result<Self, PlantError> {
        crate::allocation::check_positive("motor_time_constant", time_constant)?;
        Ok(Self { time_constant })
    }

    /// τ_m, s.
    #[must_use]
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }
}

/// The quadrotor plant with instantaneous rotors; state = the rigid body. With the defaults
/// (unlimited rotors, no drag, calm, no hook, standard gravity) it is exactly the paper's Σ
/// ([`Quadrotor::is_ideal`]); [`Quadrotor::ideal`] then gives the same plant as an
/// [`IdealQuadrotor`], which integrates Σ's equations without the branches for the extras.
///
/// # Example
/// ```
/// use aerobat_core::{Plant, RigidBodyState, Wrench};
/// use aerobat_plant::Quadrotor;
/// use nalgebra::Vector3;
/// let plant = Quadrotor::reference();
/// let x = RigidBodyState::at_rest(Vector3::zeros());
/// let dx = plant.derivative(0.0, &x, &Wrench::thrust_only(0.8 * 9.81));
/// assert!(dx.acceleration_world.norm() < 1e-14);
/// ```
#[derive(Clone)]
pub struct Quadrotor {
    params: QuadrotorParams,
    gravity_world: Vector3<f64>,
    wind: Wind,
    external: Option<Arc<ExternalWrenchFn>>,
}

impl core::fmt::Debug for Quadrotor {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Quadrotor")
            .field("params", &self.params)
            .field("gravity_world", &self.gravity_world)
            .field("wind", &self.wind)
            .field("external", &self.external.as_ref().map(|_| "<fn>"))
            .finish()
    }
}

impl Quadrotor {
    /// The plant for `params`, with standard gravity, calm air and no external wrench.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Quadrotor, QuadrotorParams};
    /// let plant = Quadrotor::new(QuadrotorParams::reference());
    /// assert_eq!(plant.gravity_world().z, -9.81);
    /// ```
    #[must_use]
    pub fn new(params: QuadrotorParams) -> Self {
        Self {
            params,
            gravity_world: standard_gravity(),
            wind: Wind::calm(),
            external: None,
        }
    }

    /// The paper's Σ: unlimited rotors (the command is the applied wrench), no body drag (so
    /// the wind does not act) and no external hook. Gravity may be any vector.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{ExternalWrench, Quadrotor, QuadrotorParams};
    /// assert!(Quadrotor::reference().is_ideal());
    /// let dragged = Quadrotor::new(QuadrotorParams::reference().with_body_drag([0.1; 3])?);
    /// assert!(!dragged.is_ideal());
    /// let hooked = Quadrotor::reference().with_external_wrench(|_, _| ExternalWrench::default());
    /// assert!(!hooked.is_ideal());
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn is_ideal(&self) -> bool {
        let drag = &self.params.body_drag;
        self.external.is_none()
            && drag.x == 0.0
            && drag.y == 0.0
            && drag.z == 0.0
            && self.params.mixer.limits().is_unlimited()
    }

    /// This plant as an [`IdealQuadrotor`] (same mass properties, allocation and gravity), when
    /// it [is ideal](Quadrotor::is_ideal): the variant to build for a flight of the paper's Σ.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{ExternalWrench, Quadrotor};
    /// let sigma = Quadrotor::reference().ideal().expect("the reference vehicle is Σ");
    /// assert_eq!(sigma.rigid_body().mass(), 0.8);
    /// let hooked = Quadrotor::reference().with_external_wrench(|_, _| ExternalWrench::default());
    /// assert!(hooked.ideal().is_none());
    /// ```
    #[must_use]
    pub fn ideal(&self) -> Option<IdealQuadrotor> {
        self.is_ideal().then(|| IdealQuadrotor {
            rigid_body: self.params.rigid_body,
            mixer: self.params.mixer.clone(),
            gravity_world: self.gravity_world,
        })
    }

    /// The reference vehicle ([`QuadrotorParams::reference`]) as the paper's Σ.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Plant, RigidBodyState, Wrench};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let plant = aerobat_plant::Quadrotor::reference();
    /// let x = RigidBodyState::at_rest(Vector3::zeros());
    /// let act = plant.actuation(0.0, &x, &Wrench::thrust_only(8.0));
    /// assert_relative_eq!(act.rotor_forces[0], 2.0, epsilon = 1e-15);
    /// ```
    #[must_use]
    pub fn reference() -> Self {
        Self::new(QuadrotorParams::reference())
    }

    /// The same plant with another gravity vector (world coordinates, m/s², finite).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::Quadrotor;
    /// use nalgebra::Vector3;
    /// let moon = Quadrotor::reference().with_gravity(Vector3::new(0.0, 0.0, -1.62))?;
    /// assert_eq!(moon.gravity_world().z, -1.62);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn with_gravity(mut self, gravity_world: Vector3<f64>) -> Result<Self, PlantError> {
        if !gravity_world.iter().all(|c| c.is_finite()) {
            return Err(PlantError::NonFinite {
                name: "gravity_world",
            });
        }
        self.gravity_world = gravity_world;
        Ok(self)
    }

    /// The same plant in `wind`. Wind acts through the body drag only: on a vehicle without
    /// drag (such as [`Quadrotor::reference`]) it changes nothing — [`Quadrotor::try_with_wind`]
    /// refuses that combination.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Quadrotor, Wind};
    /// use nalgebra::Vector3;
    /// let plant = Quadrotor::reference().with_wind(Wind::constant(Vector3::new(2.0, 0.0, 0.0))?);
    /// assert_eq!(plant.wind().velocity_world(0.0).x, 2.0);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn with_wind(mut self, wind: Wind) -> Self {
        self.wind = wind;
        self
    }

    /// [`Quadrotor::with_wind`], refusing a wind that cannot act on the vehicle
    /// ([`QuadrotorParams::check_wind`]: wind without body drag is [`PlantError::WindWithoutDrag`]).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{PlantError, Quadrotor, QuadrotorParams, Wind};
    /// use nalgebra::Vector3;
    /// let gust = Wind::constant(Vector3::new(5.0, 0.0, 0.0))?;
    /// assert!(matches!(
    ///     Quadrotor::reference().try_with_wind(gust.clone()),
    ///     Err(PlantError::WindWithoutDrag)
    /// ));
    /// let params = QuadrotorParams::reference().with_body_drag([0.1, 0.1, 0.2])?;
    /// let plant = Quadrotor::new(params).try_with_wind(gust)?;
    /// assert_eq!(plant.wind().velocity_world(0.0).x, 5.0);
    /// # Ok::<(), PlantError>(())
    /// ```
    pub fn try_with_wind(self, wind: Wind) -> Result<Self, PlantError> {
        self.params.check_wind(&wind)?;
        Ok(self.with_wind(wind))
    }

    /// The same plant with an external force (world) and torque (body) added to the rotor
    /// wrench; `hook` must not allocate or panic.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Plant, RigidBodyState, Wrench};
    /// use aerobat_plant::{ExternalWrench, Quadrotor};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let plant = Quadrotor::reference().with_external_wrench(|_, _| ExternalWrench {
    ///     force_world: Vector3::new(0.8, 0.0, 0.0),
    ///     torque_body: Vector3::zeros(),
    /// });
    /// let x = RigidBodyState::at_rest(Vector3::zeros());
    /// assert_relative_eq!(plant.derivative(0.0, &x, &Wrench::default()).acceleration_world.x, 1.0);
    /// ```
    #[must_use]
    pub fn with_external_wrench<F>(mut self, hook: F) -> Self
    where
        F: Fn(f64, &RigidBodyState) -> ExternalWrench + Send + Sync + 'static,
    {
        self.external = Some(Arc::new(hook));
        self
    }

    /// The same vehicle with first-order motor lag (rotor forces become plant states).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{MotorLag, Quadrotor};
    /// let lagged = Quadrotor::reference().with_motor_lag(MotorLag::new(0.03)?);
    /// assert_eq!(lagged.motor_lag().time_constant(), 0.03);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn with_motor_lag(self, lag: MotorLag) -> LaggedQuadrotor {
        LaggedQuadrotor::new(self, lag)
    }

    /// The vehicle parameters.
    #[must_use]
    pub fn params(&self) -> &QuadrotorParams {
        &self.params
    }

    /// Gravity, world coordinates, m/s².
    #[must_use]
    pub fn gravity_world(&self) -> &Vector3<f64> {
        &self.gravity_world
    }

    /// The wind.
    #[must_use]
    pub fn wind(&self) -> &Wind {
        &self.wind
    }

    /// Mixes a commanded wrench with the vehicle's mixer.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::Wrench;
    /// use aerobat_plant::{Quadrotor, SaturationStage};
    /// let mix = Quadrotor::reference().mix(&Wrench::thrust_only(1e3));
    /// assert_eq!(mix.stage, SaturationStage::Exact); // the reference rotors are unlimited
    /// ```
    #[must_use]
    #[inline]
    pub fn mix(&self, wrench_cmd: &Wrench) -> Mix {
        self.params.mixer.mix(wrench_cmd)
    }

    /// The rigid-body derivative under the wrench `wrench_applied` that the rotors produce (no
    /// mixing): the module's equations with drag, wind and the external hook. Does not
    /// allocate or panic.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{RigidBodyState, Wrench};
    /// use aerobat_plant::Quadrotor;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let plant = Quadrotor::reference();
    /// let x = RigidBodyState::at_rest(Vector3::zeros());
    /// let dx = plant.rigid_body_derivative(0.0, &x, &Wrench::new(0.0, Vector3::new(0.0, 0.0, 0.009)));
    /// assert_relative_eq!(dx.angular_acceleration_body.z, 1.0, epsilon = 1e-12);
    /// ```
    #[must_use]
    #[inline(always)]
    pub fn rigid_body_derivative(
        &self,
        t: f64,
        x: &RigidBodyState,
        wrench_applied: &Wrench,
    ) -> RigidBodyTangent {
        let r = x.world_from_body.matrix();
        let mut force_world = r.column(2) * wrench_applied.thrust;
        let mut torque_body = wrench_applied.torque_body;
        let drag = &self.params.body_drag;
        if *drag != Vector3::zeros() {
            let relative_velocity_world = x.velocity_world - self.wind.velocity_world(t);
            let relative_velocity_body = r.transpose() * relative_velocity_world;
            force_world -= r * drag.component_mul(&relative_velocity_body);
        }
        if let Some(hook) = &self.external {
            let e = hook(t, x);
            force_world += e.force_world;
            torque_body += e.torque_body;
        }
        tangent_under(
            &self.params.rigid_body,
            &self.gravity_world,
            x,
            &force_world,
            &torque_body,
        )
    }
}

/// ẋ of a rigid body with `params` in `gravity_world` under the total force (world) and torque
/// (body) on it: m v̇ = m g + F, Θ ω̇ = τ − ω × Θω.
#[inline(always)]
fn tangent_under(
    params: &RigidBodyParams,
    gravity_world: &Vector3<f64>,
    x: &RigidBodyState,
    force_world: &Vector3<f64>,
    torque_body: &Vector3<f64>,
) -> RigidBodyTangent {
    let omega = &x.omega_body;
    let gyroscopic = omega.cross(&params.inertia_times(omega));
    RigidBodyTangent {
        velocity_world: x.velocity_world,
        acceleration_world: gravity_world + force_world / params.mass(),
        omega_body: *omega,
        angular_acceleration_body: params.inertia_inverse_times(&(torque_body - gyroscopic)),
    }
}

impl Plant for Quadrotor {
    type State = RigidBodyState;

    fn initial_state(&self, rigid_body: &RigidBodyState, _wrench_cmd: &Wrench) -> RigidBodyState {
        *rigid_body
    }

    /// Σ under the wrench the rotors produce: the command itself when the rotors are
    /// unlimited (no allocation is computed), else the mixed wrench; with drag, wind and the
    /// hook ([`Quadrotor::rigid_body_derivative`]).
    #[inline]
    fn derivative(&self, t: f64, x: &RigidBodyState, wrench_cmd: &Wrench) -> RigidBodyTangent {
        if self.params.mixer.limits().is_unlimited() {
            self.rigid_body_derivative(t, x, wrench_cmd)
        } else {
            let applied = self.mix(wrench_cmd).actuation.wrench;
            self.rigid_body_derivative(t, x, &applied)
        }
    }

    /// The rigid-body state itself (full-state feedback).
    #[inline(always)]
    fn output(&self, _t: f64, x: &RigidBodyState) -> PlantOutput {
        PlantOutput::full_state(*x)
    }

    fn actuation(&self, _t: f64, _x: &RigidBodyState, wrench_cmd: &Wrench) -> Actuation {
        self.mix(wrench_cmd).actuation
    }
}

/// The paper's Σ as its own plant: the rigid body under the commanded wrench itself (unlimited
/// rotors), no drag, no hook — m v̇ = m g + R e_z f, Ṙ = R·hat(ω), Θ ω̇ + ω × Θω = τ. Its
/// derivative is those equations alone, with no branch, so an integrator that inlines it into
/// its stages keeps every value in registers. It gives the same numbers, bit for bit, as the
/// [`Quadrotor`] it comes from ([`Quadrotor::ideal`]); the allocation only reports rotor
/// forces.
///
/// # Example
/// ```
/// use aerobat_core::{Plant, RigidBodyState, Wrench};
/// use aerobat_plant::{IdealQuadrotor, Quadrotor};
/// use nalgebra::Vector3;
/// let sigma = IdealQuadrotor::reference();
/// let x = RigidBodyState::at_rest(Vector3::zeros());
/// let hover = Wrench::thrust_only(0.8 * 9.81);
/// assert!(sigma.derivative(0.0, &x, &hover).acceleration_world.norm() < 1e-14);
/// assert_eq!(
///     sigma.derivative(0.0, &x, &Wrench::thrust_only(10.0)),
///     Quadrotor::reference().derivative(0.0, &x, &Wrench::thrust_only(10.0)),
/// );
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct IdealQuadrotor {
    rigid_body: RigidBodyParams,
    /// Unlimited: the allocation, for the rotor forces of [`Plant::actuation`].
    mixer: Mixer,
    gravity_world: Vector3<f64>,
}

impl IdealQuadrotor {
    /// Σ for `rigid_body` with rotors placed by `allocation`, in standard gravity.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::RigidBodyParams;
    /// use aerobat_plant::{Allocation, IdealQuadrotor};
    /// let sigma = IdealQuadrotor::new(
    ///     RigidBodyParams::diagonal(1.2, [0.01, 0.012, 0.02])?,
    ///     Allocation::x(0.2, 0.015)?,
    /// );
    /// assert_eq!(sigma.gravity_world().z, -9.81);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn new(rigid_body: RigidBodyParams, allocation: Allocation) -> Self {
        Self {
            rigid_body,
            mixer: Mixer::unlimited(allocation),
            gravity_world: standard_gravity(),
        }
    }

    /// The reference vehicle ([`QuadrotorParams::reference`]) as Σ.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_plant::IdealQuadrotor::reference().rigid_body().mass(), 0.8);
    /// ```
    #[must_use]
    pub fn reference() -> Self {
        let params = QuadrotorParams::reference();
        Self::new(params.rigid_body, *params.allocation())
    }

    /// The same plant with another gravity vector (world coordinates, m/s², finite).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{IdealQuadrotor, PlantError};
    /// use nalgebra::Vector3;
    /// assert!(matches!(
    ///     IdealQuadrotor::reference().with_gravity(Vector3::new(0.0, f64::NAN, -9.81)),
    ///     Err(PlantError::NonFinite { name: "gravity_world" })
    /// ));
    /// ```
    pub fn with_gravity(mut self, gravity_world: Vector3<f64>) -> Result<Self, PlantError> {
        if !gravity_world.iter().all(|c| c.is_finite()) {
            return Err(PlantError::NonFinite {
                name: "gravity_world",
            });
        }
        self.gravity_world = gravity_world;
        Ok(self)
    }

    /// Mass properties.
    #[must_use]
    pub fn rigid_body(&self) -> &RigidBodyParams {
        &self.rigid_body
    }

    /// The allocation (the rotors are unlimited).
    #[must_use]
    pub fn allocation(&self) -> &Allocation {
        self.mixer.allocation()
    }

    /// Gravity, world coordinates, m/s².
    #[must_use]
    pub fn gravity_world(&self) -> &Vector3<f64> {
        &self.gravity_world
    }
}

impl Plant for IdealQuadrotor {
    type State = RigidBodyState;

    fn initial_state(&self, rigid_body: &RigidBodyState, _wrench_cmd: &Wrench) -> RigidBodyState {
        *rigid_body
    }

    /// Σ's equations, branch-free and inlined.
    #[inline(always)]
    fn derivative(&self, _t: f64, x: &RigidBodyState, wrench_cmd: &Wrench) -> RigidBodyTangent {
        let force_world = x.world_from_body.matrix().column(2) * wrench_cmd.thrust;
        tangent_under(
            &self.rigid_body,
            &self.gravity_world,
            x,
            &force_world,
            &wrench_cmd.torque_body,
        )
    }

    /// The rigid-body state itself (full-state feedback).
    #[inline(always)]
    fn output(&self, _t: f64, x: &RigidBodyState) -> PlantOutput {
        PlantOutput::full_state(*x)
    }

    /// The command itself, with the rotor forces of the exact allocation.
    fn actuation(&self, _t: f64, _x: &RigidBodyState, wrench_cmd: &Wrench) -> Actuation {
        self.mixer.mix(wrench_cmd).actuation
    }
}

/// State of a [`LaggedQuadrotor`]: the rigid body and the rotor forces F₁…F₄ (N).
pub type LaggedState = (RigidBodyState, Vector4<f64>);

/// The quadrotor with first-order motor lag: the rotor forces F are states, commanded by the
/// mixed command F_cmd (inside the limits), Ḟ = (F_cmd − F)/τ_m, and the rigid body feels
/// A·F. The forces the integrator produces are clamped into the limits before they act
/// (Runge–Kutta stages may overshoot by rounding).
///
/// # Example
/// ```
/// use aerobat_core::{Plant, RigidBodyState, Wrench};
/// use aerobat_plant::{MotorLag, Quadrotor};
/// use nalgebra::Vector3;
/// let plant = Quadrotor::reference().with_motor_lag(MotorLag::new(0.03)?);
/// let hover = Wrench::thrust_only(0.8 * 9.81);
/// let x = plant.initial_state(&RigidBodyState::at_rest(Vector3::zeros()), &hover);
/// let dx = plant.derivative(0.0, &x, &Wrench::thrust_only(10.0));
/// assert!(dx.1.iter().all(|&df| df > 0.0)); // the rotors spin up towards the new command
/// assert!(dx.0.acceleration_world.norm() < 1e-14); // but the body still feels the hover thrust
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone)]
pub struct LaggedQuadrotor {
    quadrotor: Quadrotor,
    lag: MotorLag,
}

impl LaggedQuadrotor {
    /// `quadrotor` with motor lag `lag`.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{LaggedQuadrotor, MotorLag, Quadrotor};
    /// let lagged = LaggedQuadrotor::new(Quadrotor::reference(), MotorLag::new(0.02)?);
    /// assert_eq!(lagged.quadrotor().params().rigid_body().mass(), 0.8);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn new(quadrotor: Quadrotor, lag: MotorLag) -> Self {
        Self { quadrotor, lag }
    }

    /// The vehicle without the lag.
    #[must_use]
    pub fn quadrotor(&self) -> &Quadrotor {
        &self.quadrotor
    }

    /// The motor lag.
    #[must_use]
    pub fn motor_lag(&self) -> &MotorLag {
        &self.lag
    }

    /// The state forces clamped into the limits: what the rotors apply.
    #[inline]
    fn applied_forces(&self, forces: &Vector4<f64>) -> [f64; 4] {
        let limits = self.quadrotor.params.mixer.limits();
        [forces[0], forces[1], forces[2], forces[3]].map(|f| limits.clamp(f))
    }
}

impl Plant for LaggedQuadrotor {
    type State = LaggedState;

    /// The rigid body with the rotor forces at the mixed command (motor equilibrium).
    fn initial_state(&self, rigid_body: &RigidBodyState, wrench_cmd: &Wrench) -> LaggedState {
        let f = self.quadrotor.mix(wrench_cmd).actuation.rotor_forces;
        (*rigid_body, Vector4::from(f))
    }

    fn derivative(
        &self,
        t: f64,
        x: &LaggedState,
        wrench_cmd: &Wrench,
    ) -> (RigidBodyTangent, Vector4<f64>) {
        let commanded = Vector4::from(self.quadrotor.mix(wrench_cmd).actuation.rotor_forces);
        let rate = (commanded - x.1) / self.lag.time_constant;
        let applied = self
            .quadrotor
            .params
            .allocation()
            .wrench_from_forces(&self.applied_forces(&x.1));
        (
            self.quadrotor.rigid_body_derivative(t, &x.0, &applied),
            rate,
        )
    }

    /// The rigid-body part of the state (the rotor forces are not measured).
    #[inline(always)]
    fn output(&self, _t: f64, x: &LaggedState) -> PlantOutput {
        PlantOutput::full_state(x.0)
    }

    /// The rotor forces of the state (clamped into the limits), their wrench, and the
    /// saturation of the current command.
    fn actuation(&self, _t: f64, x: &LaggedState, wrench_cmd: &Wrench) -> Actuation {
        let rotor_forces = self.applied_forces(&x.1);
        Actuation {
            wrench: self
                .quadrotor
                .params
                .allocation()
                .wrench_from_forces(&rotor_forces),
            rotor_forces,
            saturation: self.quadrotor.mix(wrench_cmd).actuation.saturation,
        }
    }
}
