//! The rigid body: its state (position, velocity, attitude, body angular velocity), the tangent
//! an integrator advances it with, its validated mass properties, and the wrench (collective
//! thrust along body z and body torque) that plants take and controllers produce.

use aerobat_so3::Real;
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Vector3};

use crate::finite::FiniteCheck;
use crate::state::{State, Tangent};

/// The state of a rigid body: `position_world` r, `velocity_world` v = ṙ, `world_from_body` R
/// (columns are the body axes in world coordinates) and `omega_body` ω with Ṙ = R·hat(ω).
/// Generic over the scalar `T` ([`Real`]); [`RigidBodyState`] is the `f64` state the simulator
/// integrates.
///
/// # Example
/// ```
/// use aerobat_core::RigidBodyState;
/// use nalgebra::Vector3;
/// let x = RigidBodyState::at_rest(Vector3::new(1.0, 2.0, 3.0));
/// assert_eq!(x.velocity_world, Vector3::zeros());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyStateOf<T: Real> {
    /// Position of the center of mass, world coordinates, m.
    pub position_world: Vector3<T>,
    /// Velocity of the center of mass, world coordinates, m/s.
    pub velocity_world: Vector3<T>,
    /// Attitude R: body coordinates → world coordinates.
    pub world_from_body: Rotation3<T>,
    /// Angular velocity ω in body coordinates, rad/s.
    pub omega_body: Vector3<T>,
}

/// The rigid-body state in `f64`.
pub type RigidBodyState = RigidBodyStateOf<f64>;

impl<T: Real> RigidBodyStateOf<T> {
    /// A state from its four parts.
    #[must_use]
    pub fn new(
        position_world: Vector3<T>,
        velocity_world: Vector3<T>,
        world_from_body: Rotation3<T>,
        omega_body: Vector3<T>,
    ) -> Self {
        Self {
            position_world,
            velocity_world,
            world_from_body,
            omega_body,
        }
    }

    /// At rest at `position_world`, level (R = I), not rotating.
    #[must_use]
    pub fn at_rest(position_world: Vector3<T>) -> Self {
        Self::new(
            position_world,
            Vector3::zeros(),
            Rotation3::identity(),
            Vector3::zeros(),
        )
    }

    /// The state that sits exactly on the reference sample: r = r_R, v = ṙ_R, R = R_R and
    /// ω = ω̄_R (the reference's angular velocity is in reference coordinates, which are the
    /// body coordinates when R = R_R). Every tracking error is zero; a moving-frame law started
    /// here with its nominal initial thrust commands the nominal wrench.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{ReferenceSample, RigidBodyState, standard_gravity};
    /// use nalgebra::Vector3;
    /// let sample = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity());
    /// let x = RigidBodyState::on_reference(&sample);
    /// assert_eq!(x.position_world, *sample.position());
    /// assert_eq!(x.world_from_body, sample.world_from_reference);
    /// assert_eq!(x.omega_body, *sample.omega_reference());
    /// ```
    #[must_use]
    pub fn on_reference(sample: &crate::ReferenceSampleOf<T>) -> Self {
        Self::new(
            *sample.position(),
            *sample.velocity(),
            sample.world_from_reference,
            *sample.omega_reference(),
        )
    }

    /// The body thrust axis R·e_z in world coordinates.
    #[must_use]
    #[inline]
    pub fn thrust_axis_world(&self) -> Vector3<T> {
        self.world_from_body.matrix().column(2).into_owned()
    }

    /// The same state in the scalar `U`, every entry rounded to nearest (or exact).
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{RigidBodyState, RigidBodyStateOf};
    /// use nalgebra::Vector3;
    /// let x = RigidBodyState::at_rest(Vector3::new(0.1, 2.0, 3.0));
    /// let single: RigidBodyStateOf<f32> = x.cast();
    /// assert_eq!(single.position_world.x, 0.1_f32);
    /// ```
    #[must_use]
    pub fn cast<U: Real>(&self) -> RigidBodyStateOf<U> {
        let v = |v: &Vector3<T>| v.map(|c| U::from_f64(c.to_f64()));
        RigidBodyStateOf {
            position_world: v(&self.position_world),
            velocity_world: v(&self.velocity_world),
            world_from_body: Rotation3::from_matrix_unchecked(
                self.world_from_body
                    .matrix()
                    .map(|c| U::from_f64(c.to_f64())),
            ),
            omega_body: v(&self.omega_body),
        }
    }
}

/// The tangent of [`RigidBodyState`]: ṙ, v̇, the body rotation rate (R ⊕ h·θ = R·exp(h·hat θ))
/// and ω̇.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyTangent {
    /// ṙ, world coordinates, m/s.
    pub velocity_world: Vector3<f64>,
    /// v̇, world coordinates, m/s².
    pub acceleration_world: Vector3<f64>,
    /// Rotation rate in body coordinates (right-trivialized: Ṙ = R·hat(ω)), rad/s.
    pub omega_body: Vector3<f64>,
    /// ω̇ in body coordinates, rad/s².
    pub angular_acceleration_body: Vector3<f64>,
}

impl Tangent for RigidBodyTangent {
    #[inline]
    fn scale(&mut self, a: f64) {
        self.velocity_world *= a;
        self.acceleration_world *= a;
        self.omega_body *= a;
        self.angular_acceleration_body *= a;
    }
    #[inline]
    fn add_scaled(&mut self, a: f64, other: &Self) {
        self.velocity_world.axpy(a, &other.velocity_world, 1.0);
        self.acceleration_world
            .axpy(a, &other.acceleration_world, 1.0);
        self.omega_body.axpy(a, &other.omega_body, 1.0);
        self.angular_acceleration_body
            .axpy(a, &other.angular_acceleration_body, 1.0);
    }
    /// Zero on the vector parts, the so(3) bracket `a × b` on the rotation part.
    #[inline]
    fn bracket(&self, other: &Self) -> Self {
        Self {
            velocity_world: Vector3::zeros(),
            acceleration_world: Vector3::zeros(),
            omega_body: self.omega_body.cross(&other.omega_body),
            angular_acceleration_body: Vector3::zeros(),
        }
    }
    #[inline]
    fn is_finite(&self) -> bool {
        let mut check = FiniteCheck::new();
        check
            .vector(&self.velocity_world)
            .vector(&self.acceleration_world)
            .vector(&self.omega_body)
            .vector(&self.angular_acceleration_body);
        check.all_finite()
    }
}

impl State for RigidBodyState {
    type Tangent = RigidBodyTangent;
    /// r + h·ṙ, v + h·v̇, R·exp(h·hat θ), ω + h·ω̇.
    #[inline(always)]
    fn retract(&self, dx: &RigidBodyTangent, h: f64) -> Self {
        Self {
            position_world: self.position_world + dx.velocity_world * h,
            velocity_world: self.velocity_world + dx.acceleration_world * h,
            world_from_body: self.world_from_body * aerobat_so3::exp(&(dx.omega_body * h)),
            omega_body: self.omega_body + dx.angular_acceleration_body * h,
        }
    }
    #[inline]
    fn is_finite(&self) -> bool {
        let mut check = FiniteCheck::new();
        check
            .vector(&self.position_world)
            .vector(&self.velocity_world)
            .vector(self.world_from_body.matrix())
            .vector(&self.omega_body);
        check.all_finite()
    }
    /// One Newton step of the polar decomposition, R ← R·(3I − RᵀR)/2, which squares the
    /// distance of R from SO(3).
    #[inline]
    fn normalize(&mut self) {
        let r = self.world_from_body.matrix();
        let correction = (Matrix3::identity() * 3.0 - r.transpose() * r) * 0.5;
        self.world_from_body = Rotation3::from_matrix_unchecked(r * correction);
    }
}

/// The collective thrust f along body z (N) and the body torque τ (N·m), in the scalar `T`
/// ([`Wrench`] is the `f64` one).
///
/// # Example
/// ```
/// use aerobat_core::Wrench;
/// let w = Wrench::thrust_only(7.848);
/// assert_eq!(w.torque_body.norm(), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WrenchOf<T: Real> {
    /// Collective thrust along body e_z, N.
    pub thrust: T,
    /// Torque in body coordinates, N·m.
    pub torque_body: Vector3<T>,
}

/// The wrench in `f64`.
pub type Wrench = WrenchOf<f64>;

impl<T: Real> WrenchOf<T> {
    /// A wrench from thrust and body torque.
    #[must_use]
    pub fn new(thrust: T, torque_body: Vector3<T>) -> Self {
        Self {
            thrust,
            torque_body,
        }
    }

    /// Thrust and no torque.
    #[must_use]
    pub fn thrust_only(thrust: T) -> Self {
        Self::new(thrust, Vector3::zeros())
    }

    /// `true` when thrust and torque are finite.
    #[must_use]
    #[inline]
    pub fn is_finite(&self) -> bool {
        let mut check = FiniteCheck::new();
        check.scalar(self.thrust).vector(&self.torque_body);
        check.all_finite()
    }
}

/// Invalid rigid-body parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A parameter is NaN or infinite.
    #[error("{name} is not finite")]
    NonFinite {
        /// The parameter.
        name: &'static str,
    },
    /// A parameter that must be positive is not.
    #[error("{name} must be positive, got {value}")]
    NonPositive {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The inertia matrix is not symmetric.
    #[error("inertia is not symmetric (max |Θ - Θᵀ| = {asymmetry:e} kg·m²)")]
    InertiaNotSymmetric {
        /// Largest absolute asymmetry.
        asymmetry: f64,
    },
    /// The inertia matrix is not positive definite.
    #[error("inertia is not positive definite (smallest eigenvalue {min_eigenvalue:e} kg·m²)")]
    InertiaNotPositiveDefinite {
        /// Smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The principal moments violate the triangle inequality (no physical body has them).
    #[error(
        "principal moments {moments:?} violate the triangle inequality (each must be at most the sum of the other two)"
    )]
    InertiaTriangleInequality {
        /// Principal moments, ascending.
        moments: [f64; 3],
    },
}

/// Validated mass properties: mass m > 0 and a symmetric positive-definite inertia Θ (body
/// coordinates) whose principal moments satisfy the triangle inequality. Θ⁻¹ is computed once.
/// Validated in `f64` ([`RigidBodyParams`]); [`RigidBodyParamsOf::cast`] gives the same
/// parameters in another scalar for a law that runs in it.
///
/// # Example
/// ```
/// use aerobat_core::RigidBodyParams;
/// use approx::assert_relative_eq;
/// use nalgebra::{Matrix3, Vector3};
/// let p = RigidBodyParams::new(0.8, Matrix3::from_diagonal(&Vector3::new(0.005, 0.005, 0.009)))?;
/// assert_relative_eq!(p.inertia() * p.inertia_inverse(), Matrix3::identity(), epsilon = 1e-12);
/// # Ok::<(), aerobat_core::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyParamsOf<T: Real> {
    mass: T,
    inertia: Matrix3<T>,
    inertia_inverse: Matrix3<T>,
    /// Every off-diagonal entry of Θ is exactly zero (principal axes): products with Θ and
    /// Θ⁻¹ are then three multiplications.
    diagonal: bool,
}

/// The validated mass properties in `f64`.
pub type RigidBodyParams = RigidBodyParamsOf<f64>;

impl RigidBodyParams {
    /// Validates mass (kg) and inertia (kg·m², body coordinates).
    pub fn new(mass: f64, inertia: Matrix3<f64>) -> Result<Self, ParamError> {
        if !mass.is_finite() {
            return Err(ParamError::NonFinite { name: "mass" });
        }
        if mass <= 0.0 {
            return Err(ParamError::NonPositive {
                name: "mass",
                value: mass,
            });
        }
        if !inertia.iter().all(|v| v.is_finite()) {
            return Err(ParamError::NonFinite { name: "inertia" });
        }
        let scale = inertia.amax();
        let asymmetry = (inertia - inertia.transpose()).amax();
        if asymmetry > 1e-12 * scale.max(f64::MIN_POSITIVE) {
            return Err(ParamError::InertiaNotSymmetric { asymmetry });
        }
        let eigen = SymmetricEigen::new(inertia);
        let mut moments = [
            eigen.eigenvalues[0],
            eigen.eigenvalues[1],
            eigen.eigenvalues[2],
        ];
        // Unstable is the same order here: values equal under `total_cmp` are the same bits.
        moments.sort_unstable_by(f64::total_cmp);
        if !(moments[0] > 0.0) {
            return Err(ParamError::InertiaNotPositiveDefinite {
                min_eigenvalue: moments[0],
            });
        }
        if moments[2] > (moments[0] + moments[1]) * (1.0 + 1e-12) {
            return Err(ParamError::InertiaTriangleInequality { moments });
        }
        let inertia_inverse =
            inertia
                .try_inverse()
                .ok_or(ParamError::InertiaNotPositiveDefinite {
                    min_eigenvalue: moments[0],
                })?;
        let diagonal = (0..3).all(|i| (0..3).all(|j| i == j || inertia[(i, j)] == 0.0));
        Ok(Self {
            mass,
            inertia,
            inertia_inverse,
            diagonal,
        })
    }

    /// Validates mass and a diagonal inertia `[Ixx, Iyy, Izz]`.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{ParamError, RigidBodyParams};
    /// assert!(matches!(RigidBodyParams::diagonal(-1.0, [1.0, 1.0, 1.0]), Err(ParamError::NonPositive { .. })));
    /// ```
    pub fn diagonal(mass: f64, moments: [f64; 3]) -> Result<Self, ParamError> {
        Self::new(
            mass,
            Matrix3::from_diagonal(&Vector3::new(moments[0], moments[1], moments[2])),
        )
    }
}

impl<T: Real> RigidBodyParamsOf<T> {
    /// The same parameters in the scalar `U` (mass, Θ and the `f64` Θ⁻¹ rounded to nearest),
    /// for a law that runs in `U`.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::RigidBodyParams;
    /// let p = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let single = p.cast::<f32>();
    /// assert_eq!(single.mass(), 0.8_f32);
    /// assert_eq!(single.inertia_inverse()[(2, 2)], (1.0 / 0.009_f64) as f32);
    /// # Ok::<(), aerobat_core::ParamError>(())
    /// ```
    #[must_use]
    pub fn cast<U: Real>(&self) -> RigidBodyParamsOf<U> {
        let m = |m: &Matrix3<T>| m.map(|c| U::from_f64(c.to_f64()));
        RigidBodyParamsOf {
            mass: U::from_f64(self.mass.to_f64()),
            inertia: m(&self.inertia),
            inertia_inverse: m(&self.inertia_inverse),
            diagonal: self.diagonal,
        }
    }

    /// Mass m, kg.
    #[must_use]
    #[inline]
    pub fn mass(&self) -> T {
        self.mass
    }

    /// Inertia Θ in body coordinates, kg·m².
    #[must_use]
    #[inline]
    pub fn inertia(&self) -> &Matrix3<T> {
        &self.inertia
    }

    /// Θ⁻¹, computed at construction.
    #[must_use]
    #[inline]
    pub fn inertia_inverse(&self) -> &Matrix3<T> {
        &self.inertia_inverse
    }

    /// Θ·v (body coordinates): `inertia() * v`, with three multiplications instead of a
    /// matrix–vector product when Θ is diagonal (bit for bit the same for finite `v`: the
    /// skipped terms are exact zeros). For the per-stage plant derivative and the laws' torque.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::RigidBodyParams;
    /// use nalgebra::Vector3;
    /// let p = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let v = Vector3::new(1.0, -2.0, 3.0);
    /// assert_eq!(p.inertia_times(&v), p.inertia() * v);
    /// assert_eq!(p.inertia_inverse_times(&v), p.inertia_inverse() * v);
    /// # Ok::<(), aerobat_core::ParamError>(())
    /// ```
    #[must_use]
    #[inline(always)]
    pub fn inertia_times(&self, v: &Vector3<T>) -> Vector3<T> {
        self.times(&self.inertia, v)
    }

    /// Θ⁻¹·v (body coordinates): `inertia_inverse() * v`, diagonal fast path as for
    /// [`RigidBodyParams::inertia_times`].
    #[must_use]
    #[inline(always)]
    pub fn inertia_inverse_times(&self, v: &Vector3<T>) -> Vector3<T> {
        self.times(&self.inertia_inverse, v)
    }

    /// `m · v` for Θ or Θ⁻¹: only the diagonal products when Θ is diagonal (then so is Θ⁻¹),
    /// bit for bit the full product there.
    #[inline(always)]
    fn times(&self, m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
        if self.diagonal {
            m.diagonal().component_mul(v)
        } else {
            m * v
        }
    }
}
