//! The flatness map: from a position trajectory, gravity and a heading strategy to the full
//! reference (r_R..r_R⁽⁶⁾, R_R, ω̄_R..ω̄⃛_R, f_R/m with two derivatives), exact to rounding, as a
//! [`Reference`] that allocates nothing when sampled and reports free fall and undefined
//! headings as typed errors with their instant and margin.

use aerobat_core::{FiniteCheck, Reference, ReferenceError, ReferenceOrder, ReferenceSample};
use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::heading::{Heading, TransportTable, columns_from_normal};
use crate::jet::{angular_velocity_from_columns, cross, cross_constant, normalize};
use crate::trajectory::{PositionJet, PositionTrajectory};
use crate::{PlanError, check_finite_vector, check_positive};

/// Default free-fall threshold on ‖r̈_R − g‖, m/s².
pub const DEFAULT_FREE_FALL_MARGIN: f64 = 1e-6;
/// Default heading threshold on ‖ē_z × c‖ (m/s for the velocity heading, dimensionless for the
/// fixed and initial directions).
pub const DEFAULT_HEADING_MARGIN: f64 = 1e-6;

/// Where the flatness map gives up: below these margins a sample is an error. Near them the
/// reference is defined but its derivatives grow like 1/marginᵏ — the feasibility scan reports
/// the margins so a planner can stay away.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatnessThresholds {
    /// Smallest accepted ‖r̈_R − g‖, m/s².
    pub free_fall_margin: f64,
    /// Smallest accepted heading margin ‖ē_z × c‖.
    pub heading_margin: f64,
}

impl Default for FlatnessThresholds {
    fn default() -> Self {
        Self {
            free_fall_margin: DEFAULT_FREE_FALL_MARGIN,
            heading_margin: DEFAULT_HEADING_MARGIN,
        }
    }
}

/// A reference sample with the distances to the singular sets it was computed at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatSample {
    /// The sample.
    pub reference: ReferenceSample,
    /// ‖r̈_R − g‖, m/s² (= the specific thrust).
    pub free_fall_margin: f64,
    /// ‖ē_z × c‖ of the velocity or fixed heading; `None` for the minimal-rotation heading,
    /// which has no singular set of its own.
    pub heading_margin: Option<f64>,
}

/// The internal form of a heading strategy.
#[derive(Debug, Clone, PartialEq)]
enum HeadingState {
    Velocity,
    Fixed(Vector3<f64>),
    MinimalRotation(TransportTable),
}

/// A flat reference: a position trajectory, the gravity it is flown in and a heading strategy.
///
/// # Example
/// ```
/// use aerobat_core::{Reference, standard_gravity};
/// use aerobat_flat::{FlatReference, Heading, PaperCycloid};
/// use approx::assert_relative_eq;
/// let reference = FlatReference::new(PaperCycloid::default(), Heading::Velocity, standard_gravity())?;
/// let s = reference.sample(2.0)?;
/// let r = s.world_from_reference.matrix();
/// assert_relative_eq!(r.transpose() * r, nalgebra::Matrix3::identity(), epsilon = 1e-14);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FlatReference<T> {
    trajectory: T,
    gravity_world: Vector3<f64>,
    heading: Heading,
    state: HeadingState,
    thresholds: FlatnessThresholds,
}

/// The thrust axis jet ē_z..ē_z⁽ᴺ⁻¹⁾ and the jet of ‖a‖ for a = r̈ − g, or the free-fall error.
#[inline(always)]
pub(crate) fn thrust_axis<const N: usize>(
    jet: &PositionJet,
    gravity_world: &Vector3<f64>,
    threshold: f64,
    t: f64,
) -> Result<([Vector3<f64>; N], [f64; N]), ReferenceError> {
    let mut a = [Vector3::zeros(); N];
    a.copy_from_slice(&jet[2..2 + N]);
    a[0] -= gravity_world;
    let margin = a[0].norm();
    if !margin.is_finite() {
        return Err(ReferenceError::NonFinite { t });
    }
    if margin < threshold {
        return Err(ReferenceError::FreeFall { t, margin });
    }
    Ok(normalize(&a))
}

impl<T: PositionTrajectory> FlatReference<T> {
    /// A flat reference with the default [`FlatnessThresholds`]. Fails for invalid parameters
    /// and, for the minimal-rotation heading, where the heading cannot be integrated (free fall
    /// in the span, initial direction parallel to ē_z).
    pub fn new(
        trajectory: T,
        heading: Heading,
        gravity_world: Vector3<f64>,
    ) -> Result<Self, PlanError> {
        Self::with_thresholds(
            trajectory,
            heading,
            gravity_world,
            FlatnessThresholds::default(),
        )
    }

    /// A flat reference with explicit thresholds.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::standard_gravity;
    /// use aerobat_flat::{FlatReference, Heading, Hover, FlatnessThresholds};
    /// use nalgebra::Vector3;
    /// let t = FlatnessThresholds { free_fall_margin: 0.1, heading_margin: 1e-3 };
    /// let fixed = Heading::Fixed { direction_world: Vector3::x() };
    /// let r = FlatReference::with_thresholds(Hover::new(Vector3::zeros()), fixed, standard_gravity(), t)?;
    /// assert_eq!(r.thresholds().free_fall_margin, 0.1);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn with_thresholds(
        trajectory: T,
        heading: Heading,
        gravity_world: Vector3<f64>,
        thresholds: FlatnessThresholds,
    ) -> Result<Self, PlanError> {
        check_finite_vector(&gravity_world, "gravity")?;
        check_positive(thresholds.free_fall_margin, "free-fall threshold")?;
        check_positive(thresholds.heading_margin, "heading threshold")?;
        let state = match heading {
            Heading::Velocity => HeadingState::Velocity,
            Heading::Fixed { direction_world } => HeadingState::Fixed(crate::primitives::unit(
                &direction_world,
                "fixed heading direction",
            )?),
            Heading::MinimalRotation {
                initial_direction_world,
                span,
            } => {
                let (t0, t1) = span.unwrap_or_else(|| trajectory.time_span());
                let axis_at = |t: f64| -> Result<([Vector3<f64>; 2], f64), ReferenceError> {
                    let jet = trajectory.position_jet(t);
                    thrust_axis::<2>(&jet, &gravity_world, thresholds.free_fall_margin, t)
                        .map(|(u, n)| (u, n[0]))
                };
                HeadingState::MinimalRotation(TransportTable::build(
                    &axis_at,
                    &initial_direction_world,
                    thresholds.heading_margin,
                    t0,
                    t1,
                )?)
            }
        };
        Ok(Self {
            trajectory,
            gravity_world,
            heading,
            state,
            thresholds,
        })
    }

    /// The position trajectory.
    #[must_use]
    pub fn trajectory(&self) -> &T {
        &self.trajectory
    }

    /// The heading strategy.
    #[must_use]
    pub fn heading(&self) -> &Heading {
        &self.heading
    }

    /// The gravity vector, world coordinates, m/s².
    #[must_use]
    pub fn gravity_world(&self) -> &Vector3<f64> {
        &self.gravity_world
    }

    /// The thresholds.
    #[must_use]
    pub fn thresholds(&self) -> &FlatnessThresholds {
        &self.thresholds
    }

    /// The span the reference is meant to be sampled on: the trajectory's span, or for the
    /// minimal-rotation heading the integrated span (including its 1 s padding).
    #[must_use]
    pub fn time_span(&self) -> (f64, f64) {
        match &self.state {
            HeadingState::MinimalRotation(table) => table.span(),
            _ => self.trajectory.time_span(),
        }
    }

    /// ‖r̈_R(t) − g‖, m/s²: the distance to free fall (cheap: one position jet).
    #[must_use]
    pub fn free_fall_margin(&self, t: f64) -> f64 {
        (self.trajectory.position_jet(t)[2] - self.gravity_world).norm()
    }

    /// The heading margin ‖ē_z × c‖ at `t` (`None` for the minimal-rotation heading or where
    /// ē_z is undefined).
    #[must_use]
    pub fn heading_margin(&self, t: f64) -> Option<f64> {
        let jet = self.trajectory.position_jet(t);
        let (u, _) = thrust_axis::<1>(
            &jet,
            &self.gravity_world,
            self.thresholds.free_fall_margin,
            t,
        )
        .ok()?;
        match &self.state {
            HeadingState::Velocity => Some(u[0].cross(&jet[1]).norm()),
            HeadingState::Fixed(h) => Some(u[0].cross(h).norm()),
            HeadingState::MinimalRotation(_) => None,
        }
    }

    /// The sample at `t` together with its margins.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::standard_gravity;
    /// use aerobat_flat::{FlatReference, Heading, PaperCycloid};
    /// let r = FlatReference::new(PaperCycloid::default(), Heading::Velocity, standard_gravity())?;
    /// let s = r.sample_with_margins(1.0)?;
    /// assert!(s.heading_margin.unwrap() > 0.5 && s.free_fall_margin > 9.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn sample_with_margins(&self, t: f64) -> Result<FlatSample, ReferenceError> {
        self.sample_with_margins_to_order(t, ReferenceOrder::Full)
    }

    /// The sample at `t`, complete at least up to `order`, with its margins: at
    /// [`ReferenceOrder::Snap`] the flatness map carries ē_z to its second derivative instead of
    /// its fourth (ω̄̈_R and ω̄⃛_R are left zero; the position jet is always complete). The
    /// minimal-rotation heading saves little at `Snap`: its transport needs ē_z to order 4.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{ReferenceOrder, standard_gravity};
    /// use aerobat_flat::{FlatReference, Heading, PaperCycloid};
    /// use approx::assert_relative_eq;
    /// let r = FlatReference::new(PaperCycloid::default(), Heading::Velocity, standard_gravity())?;
    /// let snap = r.sample_with_margins_to_order(1.0, ReferenceOrder::Snap)?.reference;
    /// let full = r.sample_with_margins(1.0)?.reference;
    /// assert_eq!(snap.order, ReferenceOrder::Snap);
    /// assert_relative_eq!(snap.omega_derivatives[1], full.omega_derivatives[1], epsilon = 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn sample_with_margins_to_order(
        &self,
        t: f64,
        order: ReferenceOrder,
    ) -> Result<FlatSample, ReferenceError> {
        let mut reference = ReferenceSample::zeroed();
        let (free_fall_margin, heading_margin) = self.fill(t, order, &mut reference)?;
        Ok(FlatSample {
            reference,
            free_fall_margin,
            heading_margin,
        })
    }

    /// Writes the sample at `t` of at least `order` into `out` (every field); returns the
    /// free-fall and heading margins.
    #[inline]
    fn fill(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(f64, Option<f64>), ReferenceError> {
        match order {
            ReferenceOrder::Snap => self.fill_jets::<3, 2>(t, out),
            ReferenceOrder::Full => self.fill_jets::<5, 4>(t, out),
        }
    }

    /// [`FlatReference::fill`] with the thrust-axis jet to order N − 1 (N = 5: full, N = 3:
    /// snap) and M = N − 1 angular-velocity derivatives.
    #[inline(always)]
    fn fill_jets<const N: usize, const M: usize>(
        &self,
        t: f64,
        out: &mut ReferenceSample,
    ) -> Result<(f64, Option<f64>), ReferenceError> {
        const { assert!(M + 1 == N && N <= 5) };
        if !t.is_finite() {
            return Err(ReferenceError::NonFinite { t });
        }
        // Written straight into the sample (no copy of the 168-byte jet; for a trajectory
        // whose jet is a compile-time constant, such as `Hover`, this costs the constant
        // folding); `out` is not a sample on error.
        out.position_derivatives = self.trajectory.position_jet(t);
        let jet = &out.position_derivatives;
        if !FiniteCheck::new().vectors(jet).all_finite() {
            return Err(ReferenceError::NonFinite { t });
        }
        let (axis, norm) = thrust_axis::<N>(
            jet,
            &self.gravity_world,
            self.thresholds.free_fall_margin,
            t,
        )?;
        let strategy = self.heading.name();
        let undefined = |margin: f64| ReferenceError::HeadingUndefined {
            t,
            strategy,
            margin,
        };
        // The column jets of R_R: ē_x to order N − 2, ē_y to order N − 1, and ē_z (= the thrust
        // axis except for the minimal-rotation heading, whose frame jet is used as computed).
        let (ex, ey, ez_minimal, heading_margin) =
            if let HeadingState::MinimalRotation(table) = &self.state {
                let axis_at = |s: f64| -> Result<([Vector3<f64>; 2], f64), ReferenceError> {
                    let j = self.trajectory.position_jet(s);
                    thrust_axis::<2>(&j, &self.gravity_world, self.thresholds.free_fall_margin, s)
                        .map(|(u, n)| (u, n[0]))
                };
                // The transport needs the axis to order 4 whatever N is.
                let axis5: [Vector3<f64>; 5] = if N == 5 {
                    core::array::from_fn(|k| axis[k])
                } else {
                    thrust_axis::<5>(
                        jet,
                        &self.gravity_world,
                        self.thresholds.free_fall_margin,
                        t,
                    )?
                    .0
                };
                let f = table
                    .frame_jet(&axis_at, t, &axis5)
                    .ok_or_else(|| undefined(0.0))?;
                let ex: [Vector3<f64>; M] = core::array::from_fn(|k| f[k].column(0).into_owned());
                let ey: [Vector3<f64>; N] = core::array::from_fn(|k| f[k].column(1).into_owned());
                let ez: [Vector3<f64>; N] = core::array::from_fn(|k| f[k].column(2).into_owned());
                (ex, ey, Some(ez), None)
            } else {
                // The velocity and fixed headings: ē_y along ē_z × c, one shared normalization.
                let normal = match &self.state {
                    HeadingState::Fixed(h) => cross_constant(&axis, h),
                    _ => cross::<N>(&axis, &jet[1..]),
                };
                let (ex, ey, m) =
                    columns_from_normal::<N, M>(&axis, &normal, self.thresholds.heading_margin)
                        .map_err(undefined)?;
                (ex, ey, None, Some(m))
            };
        let ez = ez_minimal.as_ref().unwrap_or(&axis);
        let (w, rest) = out.omega_derivatives.split_at_mut(M);
        angular_velocity_from_columns::<N, M>(&ex, &ey, ez, w);
        rest.fill(Vector3::zeros());
        let frame = Matrix3::from_columns(&[ex[0], ey[0], ez[0]]);
        // The position jet, t and gravity are finite (checked above and at construction); the
        // rest is checked branch-free as the jet was (this is `ReferenceSample::is_finite`
        // restricted to the computed entries).
        let mut check = FiniteCheck::new();
        check.vector(&frame).vectors(w).slice(&norm[..3]);
        if !check.all_finite() {
            return Err(ReferenceError::NonFinite { t });
        }
        out.t = t;
        out.world_from_reference = Rotation3::from_matrix_unchecked(frame);
        out.specific_thrust = [norm[0], norm[1], norm[2]];
        out.gravity_world = self.gravity_world;
        out.order = if N == 5 {
            ReferenceOrder::Full
        } else {
            ReferenceOrder::Snap
        };
        Ok((norm[0], heading_margin))
    }
}

impl<T: PositionTrajectory> Reference for FlatReference<T> {
    /// Fills `out` in place, every field (no copy of the sample).
    #[inline]
    fn sample_into(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        self.fill(t, order, out).map(|_| ())
    }
}
