//! The reference seam: a [`Reference`] yields, at each time, a [`ReferenceSample`] — the flat
//! reference (r_R, R_R) with every derivative the controllers need — or a typed
//! [`ReferenceError`] where the reference is undefined (free fall, singular heading).

use aerobat_so3::Real;
use nalgebra::{Rotation3, Vector3};

use crate::finite::FiniteCheck;
use crate::rigid_body::{RigidBodyParamsOf, WrenchOf};

/// How much of a [`ReferenceSample`] its consumer needs. Ordered: `Snap < Full`, and a
/// reference asked for one order may always return a higher one.
///
/// The quasi-static feedback needs ω̄_R up to its third derivative and therefore r_R up to the
/// sixth ([`ReferenceOrder::Full`]); the dynamic feedback and the baselines need r_R⁽⁴⁾, ω̄_R
/// and ω̄̇_R ([`ReferenceOrder::Snap`]). The flatness map costs about the square of the number
/// of derivatives it carries, so asking for `Snap` roughly halves a sample.
///
/// # Example
/// ```
/// use aerobat_core::ReferenceOrder;
/// assert!(ReferenceOrder::Snap < ReferenceOrder::Full);
/// assert_eq!(ReferenceOrder::default(), ReferenceOrder::Full);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub enum ReferenceOrder {
    /// r_R…r_R⁽⁴⁾, R_R, ω̄_R, ω̄̇_R and f_R/m with two derivatives. In a sample of this order
    /// `omega_derivatives[2..]` are zero, and so may be `position_derivatives[5..]`.
    Snap,
    /// Every field: r_R…r_R⁽⁶⁾ and ω̄_R…ω̄⃛_R.
    #[default]
    Full,
}

impl core::fmt::Display for ReferenceOrder {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Snap => "snap (r_R to its 4th derivative, omega_R to its 1st)",
            Self::Full => "full (r_R to its 6th derivative, omega_R to its 3rd)",
        })
    }
}

/// One sample of a reference trajectory (r_R, R_R) with its derivatives, complete up to
/// [`ReferenceSample::order`].
///
/// Everything here is mass-free; the nominal wrench of a particular vehicle is
/// [`ReferenceSampleOf::nominal_wrench`]. Generic over the scalar `T` ([`Real`]) for the laws
/// that run in `f32`; [`ReferenceSample`] is the `f64` sample every reference produces.
///
/// # Example
/// ```
/// use aerobat_core::{ReferenceSample, standard_gravity};
/// use nalgebra::Vector3;
/// let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity());
/// assert_eq!(r.specific_thrust[0], 9.81);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSampleOf<T: Real> {
    /// Time, s.
    pub t: T,
    /// r_R, ṙ_R, …, r_R⁽⁶⁾ in world coordinates (m, m/s, …, m/s⁶).
    pub position_derivatives: [Vector3<T>; 7],
    /// R_R: reference coordinates → world coordinates; its last column is the reference thrust
    /// axis ē_z = (r̈_R − g)/‖r̈_R − g‖.
    pub world_from_reference: Rotation3<T>,
    /// ω̄_R = vee(R_Rᵀ Ṙ_R) and its first three time derivatives, reference coordinates
    /// (rad/s, rad/s², rad/s³, rad/s⁴).
    pub omega_derivatives: [Vector3<T>; 4],
    /// The nominal specific thrust f_R/m = ‖r̈_R − g‖ and its first two time derivatives
    /// (m/s², m/s³, m/s⁴).
    pub specific_thrust: [T; 3],
    /// The gravity vector the reference was planned for, world coordinates, m/s².
    pub gravity_world: Vector3<T>,
    /// Which entries are meaningful (see [`ReferenceOrder`]); entries above it are zero.
    pub order: ReferenceOrder,
}

/// The reference sample in `f64`: what a [`Reference`] produces and the simulator hands to a
/// controller.
pub type ReferenceSample = ReferenceSampleOf<f64>;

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
            order: ReferenceOrder::Full,
        }
    }
}

impl<T: Real> ReferenceSampleOf<T> {
    /// A sample buffer to sample into ([`Reference::sample_into`]): time 0, every derivative,
    /// the specific thrust and gravity zero, R_R the identity, order `Full`. It is no
    /// reference anyone can fly (it is in free fall); a reference overwrites it.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::ReferenceSample;
    /// let buffer = ReferenceSample::zeroed();
    /// assert!(buffer.is_finite());
    /// assert_eq!(buffer.specific_thrust, [0.0; 3]);
    /// ```
    #[must_use]
    #[inline]
    pub fn zeroed() -> Self {
        Self {
            t: T::zero(),
            position_derivatives: [Vector3::zeros(); 7],
            world_from_reference: Rotation3::identity(),
            omega_derivatives: [Vector3::zeros(); 4],
            specific_thrust: [T::zero(); 3],
            gravity_world: Vector3::zeros(),
            order: ReferenceOrder::Full,
        }
    }

    /// The same sample in the scalar `U`, every entry rounded to nearest (`f64` → `f32`) or
    /// exact (`f32` → `f64`, `f64` → `f64`).
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{ReferenceSample, ReferenceSampleOf, standard_gravity};
    /// use nalgebra::Vector3;
    /// let r = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.3, standard_gravity());
    /// let single: ReferenceSampleOf<f32> = r.cast();
    /// assert_eq!(single.specific_thrust[0], 9.81_f32);
    /// assert_eq!(single.cast::<f64>().position(), r.position());
    /// ```
    #[must_use]
    pub fn cast<U: Real>(&self) -> ReferenceSampleOf<U> {
        let v = |v: &Vector3<T>| v.map(|c| U::from_f64(c.to_f64()));
        ReferenceSampleOf {
            t: U::from_f64(self.t.to_f64()),
            position_derivatives: self.position_derivatives.map(|d| v(&d)),
            world_from_reference: Rotation3::from_matrix_unchecked(
                self.world_from_reference
                    .matrix()
                    .map(|c| U::from_f64(c.to_f64())),
            ),
            omega_derivatives: self.omega_derivatives.map(|d| v(&d)),
            specific_thrust: self.specific_thrust.map(|c| U::from_f64(c.to_f64())),
            gravity_world: v(&self.gravity_world),
            order: self.order,
        }
    }

    /// r_R, m.
    #[must_use]
    #[inline]
    pub fn position(&self) -> &Vector3<T> {
        &self.position_derivatives[0]
    }

    /// ṙ_R, m/s.
    #[must_use]
    #[inline]
    pub fn velocity(&self) -> &Vector3<T> {
        &self.position_derivatives[1]
    }

    /// r̈_R, m/s².
    #[must_use]
    #[inline]
    pub fn acceleration(&self) -> &Vector3<T> {
        &self.position_derivatives[2]
    }

    /// ω̄_R in reference coordinates, rad/s.
    #[must_use]
    #[inline]
    pub fn omega_reference(&self) -> &Vector3<T> {
        &self.omega_derivatives[0]
    }

    /// The reference thrust axis ē_z in world coordinates.
    #[must_use]
    #[inline]
    pub fn thrust_axis_world(&self) -> Vector3<T> {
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
    pub fn nominal_wrench(&self, params: &RigidBodyParamsOf<T>) -> WrenchOf<T> {
        let w = &self.omega_derivatives[0];
        let theta = params.inertia();
        WrenchOf::new(
            params.mass() * self.specific_thrust[0],
            theta * self.omega_derivatives[1] + w.cross(&(theta * w)),
        )
    }

    /// `true` when every field is finite (branch-free, [`FiniteCheck`]: this runs on every
    /// controller evaluation).
    #[must_use]
    #[inline]
    pub fn is_finite(&self) -> bool {
        let mut check = FiniteCheck::new();
        check
            .scalar(self.t)
            .vectors(&self.position_derivatives)
            .vectors(&self.omega_derivatives)
            .vector(&self.gravity_world)
            .vector(self.world_from_reference.matrix())
            .slice(&self.specific_thrust);
        check.all_finite()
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

/// A reference trajectory the simulator and controllers can sample. Sampling must not allocate,
/// and must be a function of `t` (and the order) alone: the simulator reuses a sample at an
/// identical stage time (an RK4 step's two midpoint stages, and its last stage as the next
/// step's first).
///
/// There is one way to sample, [`Reference::sample_into`], which writes into the caller's
/// buffer (the simulator keeps its samples in a stage cache); [`Reference::sample`] is the
/// by-value convenience built on it.
///
/// # Example
/// A reference is one method: a hover that climbs at 0.5 m/s.
/// ```
/// use aerobat_core::{Reference, ReferenceError, ReferenceOrder, ReferenceSample, standard_gravity};
/// use nalgebra::Vector3;
/// struct Climb;
/// impl Reference for Climb {
///     fn sample_into(&self, t: f64, _order: ReferenceOrder, out: &mut ReferenceSample)
///         -> Result<(), ReferenceError> {
///         *out = ReferenceSample::hover(t, Vector3::new(0.0, 0.0, 0.5 * t), 0.0, standard_gravity());
///         out.position_derivatives[1].z = 0.5;
///         Ok(())
///     }
/// }
/// assert_eq!(Climb.sample(2.0)?.position().z, 1.0);
/// # Ok::<(), ReferenceError>(())
/// ```
pub trait Reference {
    /// Writes the reference at time `t` (s), complete at least up to `order`, into `out` (the
    /// simulator asks for the
    /// [`Controller::reference_order`](crate::Controller::reference_order) of the law it runs;
    /// a reference may always answer with a higher order, and one that cannot stop early
    /// ignores `order`). On error `out` is unspecified (possibly partly written) and must not
    /// be used as a sample.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Reference, ReferenceOrder, ReferenceSample, standard_gravity};
    /// use nalgebra::Vector3;
    /// let hover = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
    /// let mut buffer = ReferenceSample::zeroed();
    /// // A constant sample answers with its own order, whatever was asked.
    /// hover.sample_into(2.0, ReferenceOrder::Snap, &mut buffer)?;
    /// assert!(buffer.order >= ReferenceOrder::Snap);
    /// assert_eq!(buffer.t, 2.0);
    /// # Ok::<(), aerobat_core::ReferenceError>(())
    /// ```
    fn sample_into(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError>;

    /// The complete reference at time `t` (s), of order [`ReferenceOrder::Full`], by value:
    /// [`Reference::sample_into`] into a [`ReferenceSample::zeroed`] buffer. For callers that
    /// sample once (a start state, a test); loops keep a buffer and call `sample_into`.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Reference, ReferenceSample, standard_gravity};
    /// use nalgebra::Vector3;
    /// let hover = ReferenceSample::hover(0.0, Vector3::new(0.0, 0.0, 1.0), 0.0, standard_gravity());
    /// assert_eq!(hover.sample(3.0)?, ReferenceSample { t: 3.0, ..hover });
    /// # Ok::<(), aerobat_core::ReferenceError>(())
    /// ```
    #[inline]
    fn sample(&self, t: f64) -> Result<ReferenceSample, ReferenceError> {
        let mut out = ReferenceSample::zeroed();
        self.sample_into(t, ReferenceOrder::Full, &mut out)?;
        Ok(out)
    }
}

/// A reference behind `&` samples exactly as the one it points to.
impl<R: Reference + ?Sized> Reference for &R {
    #[inline]
    fn sample_into(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        (**self).sample_into(t, order, out)
    }
}

/// A boxed reference samples exactly as the one it holds.
#[cfg(feature = "std")]
impl<R: Reference + ?Sized> Reference for Box<R> {
    #[inline]
    fn sample_into(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        (**self).sample_into(t, order, out)
    }
}

/// A constant sample is a (stationary) reference of its own order (a `Snap` sample answers
/// with `Snap` whatever is asked: it has nothing more).
impl Reference for ReferenceSample {
    #[inline]
    fn sample_into(
        &self,
        t: f64,
        _order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        *out = ReferenceSample { t, ..*self };
        Ok(())
    }
}
