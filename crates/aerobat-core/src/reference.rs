//! The reference seam: a [`Reference`] yields, at each time, a [`ReferenceSample`] — the flat
//! reference (r_R, R_R) with every derivative the controllers need — or a typed
//! [`ReferenceError`] where the reference is undefined (free fall, singular heading).

use nalgebra::{Rotation3, Vector3};

use crate::rigid_body::{RigidBodyParams, Wrench};

/// One sample of a reference trajectory (r_R, R_R) with its derivatives.
///
/// The quasi-static feedback needs ω̄_R up to its third derivative and therefore r_R up to the
/// sixth; the dynamic feedback needs r_R⁽⁴⁾, ω̄_R and ω̄̇_R. Everything here is mass-free; the
/// nominal wrench of a particular vehicle is [`ReferenceSample::nominal_wrench`].
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, standard_gravity};
/// use nalgebra::Vector3;
/// let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity());
/// assert_eq!(r.specific_thrust[0], 9.81);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    /// Time, s.
    pub t: f64,
    /// r_R, ṙ_R, …, r_R⁽⁶⁾ in world coordinates (m, m/s, …, m/s⁶).
    pub position_derivatives: [Vector3<f64>; 7],
    /// R_R: reference coordinates → world coordinates; its last column is the reference thrust
    /// axis ē_z = (r̈_R − g)/‖r̈_R − g‖.
    pub world_from_reference: Rotation3<f64>,
    /// ω̄_R = vee(R_Rᵀ Ṙ_R) and its first three time derivatives, reference coordinates
    /// (rad/s, rad/s², rad/s³, rad/s⁴).
    pub omega_derivatives: [Vector3<f64>; 4],
    /// The nominal specific thrust f_R/m = ‖r̈_R − g‖ and its first two time derivatives
    /// (m/s², m/s³, m/s⁴).
    pub specific_thrust: [f64; 3],
    /// The gravity vector the reference was planned for, world coordinates, m/s².
    pub gravity_world: Vector3<f64>,
}

impl ReferenceSample {
    /// A hover reference at `position_world` with heading `yaw` (rad) about world z; gravity
    /// must point along −z.
    #[must_use]
    pub fn hover(
        t: f64,
        position_world: Vector3<f64>,
        yaw: f64,
        gravity_world: Vector3<f64>,
    ) -> Self {
        let mut position_derivatives = [Vector3::zeros(); 7];
        position_derivatives[0] = position_world;
        Self {
            t,
            position_derivatives,
            world_from_reference: Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
            omega_derivatives: [Vector3::zeros(); 4],
            specific_thrust: [gravity_world.norm(), 0.0, 0.0],
            gravity_world,
        }
    }

    /// r_R, m.
    #[must_use]
    #[inline]
    pub fn position(&self) -> &Vector3<f64> {
        &self.position_derivatives[0]
    }

    /// ṙ_R, m/s.
    #[must_use]
    #[inline]
    pub fn velocity(&self) -> &Vector3<f64> {
        &self.position_derivatives[1]
    }

    /// r̈_R, m/s².
    #[must_use]
    #[inline]
    pub fn acceleration(&self) -> &Vector3<f64> {
        &self.position_derivatives[2]
    }

    /// ω̄_R in reference coordinates, rad/s.
    #[must_use]
    #[inline]
    pub fn omega_reference(&self) -> &Vector3<f64> {
        &self.omega_derivatives[0]
    }

    /// The reference thrust axis ē_z in world coordinates.
    #[must_use]
    #[inline]
    pub fn thrust_axis_world(&self) -> Vector3<f64> {
        self.world_from_reference.matrix().column(2).into_owned()
    }

    /// The nominal wrench of a vehicle with `params` flying this sample exactly:
    /// f_R = m‖r̈_R − g‖ and τ_R = Θ ω̄̇_R + ω̄_R × Θ ω̄_R.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{ReferenceSample, RigidBodyParams, standard_gravity};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let p = RigidBodyParams::diagonal(0.8, [0.005, 0.005, 0.009])?;
    /// let r = ReferenceSample::hover(0.0, Vector3::zeros(), 0.0, standard_gravity());
    /// assert_relative_eq!(r.nominal_wrench(&p).thrust, 0.8 * 9.81);
    /// # Ok::<(), aerobat_core::ParamError>(())
    /// ```
    #[must_use]
    pub fn nominal_wrench(&self, params: &RigidBodyParams) -> Wrench {
        let w = &self.omega_derivatives[0];
        let theta = params.inertia();
        Wrench::new(
            params.mass() * self.specific_thrust[0],
            theta * self.omega_derivatives[1] + w.cross(&(theta * w)),
        )
    }

    /// `true` when every field is finite.
    ///
    /// Branch-free: `v·0` is ±0 for finite v and NaN otherwise, so the sum of all those products
    /// is zero exactly when every entry is finite (this runs on every controller evaluation).
    #[must_use]
    pub fn is_finite(&self) -> bool {
        let mut acc = self.t * 0.0;
        for v in &self.position_derivatives {
            acc += v.x * 0.0 + v.y * 0.0 + v.z * 0.0;
        }
        for v in &self.omega_derivatives {
            acc += v.x * 0.0 + v.y * 0.0 + v.z * 0.0;
        }
        let g = &self.gravity_world;
        acc += g.x * 0.0 + g.y * 0.0 + g.z * 0.0;
        let m = self.world_from_reference.matrix();
        for c in m.iter() {
            acc += c * 0.0;
        }
        let f = &self.specific_thrust;
        acc += f[0] * 0.0 + f[1] * 0.0 + f[2] * 0.0;
        acc == 0.0
    }
}

/// Why a reference cannot be sampled at some instant.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// r̈_R = g: the thrust direction ē_z is undefined (free fall).
    #[error("reference is in free fall at t = {t} s (|r_R'' - g| = {margin:e} m/s²)")]
    FreeFall {
        /// Time, s.
        t: f64,
        /// ‖r̈_R − g‖, m/s².
        margin: f64,
    },
    /// The heading strategy is undefined here (e.g. velocity parallel to the thrust axis).
    #[error("{strategy} heading is undefined at t = {t} s (margin {margin:e})")]
    HeadingUndefined {
        /// Time, s.
        t: f64,
        /// The heading strategy.
        strategy: &'static str,
        /// The strategy's distance to its singular set (0 on it).
        margin: f64,
    },
    /// The reference produced a non-finite value.
    #[error("reference is not finite at t = {t} s")]
    NonFinite {
        /// Time, s.
        t: f64,
    },
}

/// A reference trajectory the simulator and controllers can sample. Sampling must not allocate.
pub trait Reference {
    /// The reference at time `t` (s).
    fn sample(&self, t: f64) -> Result<ReferenceSample, ReferenceError>;
}

impl<R: Reference + ?Sized> Reference for &R {
    fn sample(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        (**self).sample(t)
    }
}

impl<R: Reference + ?Sized> Reference for Box<R> {
    fn sample(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        (**self).sample(t)
    }
}

/// A constant sample is a (stationary) reference.
impl Reference for ReferenceSample {
    fn sample(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        Ok(ReferenceSample { t, ..*self })
    }
}
