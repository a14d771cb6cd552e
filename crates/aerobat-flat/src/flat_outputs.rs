//! The flatness map at one instant, without a trajectory: from the flat outputs a planner (or an
//! onboard trajectory generator of the user's own) has at time t — the position and its
//! derivatives, the yaw angle and its derivatives — to the controller's [`ReferenceSample`].
//! No planning machinery and no linear algebra beyond nalgebra's 3-vectors (this file builds
//! without the `min-snap` feature and its faer dependency).
//!
//! Yaw ψ is the heading of the standard flat-output parameterization: with the horizontal
//! direction h = (cos ψ, sin ψ, 0) and the thrust axis ē_z = (r̈ − g)/‖r̈ − g‖, the reference
//! attitude is ē_y = (ē_z × h)/‖ē_z × h‖, ē_x = ē_y × ē_z (ē_x lies in the plane of ē_z and h;
//! at level flight it points along h). It is [`Heading::Fixed`](crate::Heading::Fixed) with a
//! direction that turns: the heading margin is ‖ē_z × h‖, and the heading is undefined where
//! the thrust axis is horizontal along h.

use aerobat_core::{FiniteCheck, ReferenceError, ReferenceOrder, ReferenceSample};
use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::flat::{FlatnessThresholds, thrust_axis};
use crate::heading::columns_from_normal;
use crate::jet::{angular_velocity_from_columns, cos_sin, cross};

/// The flat outputs at one instant: the position r and its derivatives, the yaw ψ and its
/// derivatives, to the order a law reads.
///
/// [`ReferenceOrder::Snap`] (the dynamic feedback and the baselines) needs r..r⁽⁴⁾ and ψ, ψ̇, ψ̈;
/// [`ReferenceOrder::Full`] (the quasi-static feedback) needs r..r⁽⁶⁾ and ψ..ψ⁽⁴⁾. Entries above
/// the order are ignored (and zero in the sample).
///
/// # Example
/// ```
/// use aerobat_flat::{FlatOutputs, nalgebra::Vector3, standard_gravity};
/// use approx::assert_relative_eq;
/// // Level flight along +x at 2 m/s, nose along +y (ψ = π/2), turning at 0.1 rad/s.
/// let position = [
///     Vector3::new(0.0, 0.0, 1.0),
///     Vector3::new(2.0, 0.0, 0.0),
///     Vector3::zeros(),
///     Vector3::zeros(),
///     Vector3::zeros(),
/// ];
/// let outputs = FlatOutputs::snap(0.0, position, [std::f64::consts::FRAC_PI_2, 0.1, 0.0]);
/// let sample = outputs.to_sample(&standard_gravity())?;
/// let r = sample.world_from_reference.matrix();
/// assert_relative_eq!(r.column(0).into_owned(), Vector3::y(), epsilon = 1e-15);
/// assert_relative_eq!(sample.omega_derivatives[0], Vector3::new(0.0, 0.0, 0.1), epsilon = 1e-15);
/// assert_relative_eq!(sample.specific_thrust[0], 9.81);
/// # Ok::<(), aerobat_flat::ReferenceError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatOutputs {
    /// Time, s.
    pub t: f64,
    /// r, ṙ, …, r⁽⁶⁾ in world coordinates (m, m/s, …); entries above the order are ignored.
    pub position_derivatives: [Vector3<f64>; 7],
    /// ψ, ψ̇, …, ψ⁽⁴⁾ (rad, rad/s, …); entries above the order are ignored.
    pub yaw_derivatives: [f64; 5],
    /// The order of the sample to build.
    pub order: ReferenceOrder,
}

impl FlatOutputs {
    /// Outputs for a [`ReferenceOrder::Snap`] sample: r..r⁽⁴⁾ and ψ, ψ̇, ψ̈.
    #[must_use]
    pub fn snap(t: f64, position: [Vector3<f64>; 5], yaw: [f64; 3]) -> Self {
        let mut position_derivatives = [Vector3::zeros(); 7];
        position_derivatives[..5].copy_from_slice(&position);
        let mut yaw_derivatives = [0.0; 5];
        yaw_derivatives[..3].copy_from_slice(&yaw);
        Self {
            t,
            position_derivatives,
            yaw_derivatives,
            order: ReferenceOrder::Snap,
        }
    }

    /// Outputs for a [`ReferenceOrder::Full`] sample: r..r⁽⁶⁾ and ψ..ψ⁽⁴⁾.
    #[must_use]
    pub fn full(t: f64, position: [Vector3<f64>; 7], yaw: [f64; 5]) -> Self {
        Self {
            t,
            position_derivatives: position,
            yaw_derivatives: yaw,
            order: ReferenceOrder::Full,
        }
    }

    /// The reference sample in gravity `gravity_world`, with the default [`FlatnessThresholds`] (see
    /// [`sample_from_flat_outputs`]).
    pub fn to_sample(
        &self,
        gravity_world: &Vector3<f64>,
    ) -> Result<ReferenceSample, ReferenceError> {
        sample_from_flat_outputs(self, gravity_world, &FlatnessThresholds::default())
    }
}

/// The reference sample of `outputs` in gravity `gravity_world`: the flatness map of
/// [`FlatReference`](crate::FlatReference) applied to one instant's derivatives, exact to
/// rounding. Allocates nothing.
///
/// Fails with `ReferenceError::NonFinite` for a NaN or infinite input, `FreeFall` when
/// ‖r̈ − g‖ < `thresholds.free_fall_margin` and `HeadingUndefined` (strategy `"yaw"`) when
/// ‖ē_z × h‖ < `thresholds.heading_margin`.
///
/// # Example
/// ```
/// use aerobat_flat::{FlatOutputs, FlatnessThresholds, nalgebra::Vector3, sample_from_flat_outputs};
/// let hover = FlatOutputs::snap(0.0, [Vector3::new(0.0, 0.0, 1.0), Vector3::zeros(),
///     Vector3::zeros(), Vector3::zeros(), Vector3::zeros()], [0.0; 3]);
/// // Free fall: r̈ = g.
/// let mut falling = hover;
/// falling.position_derivatives[2] = aerobat_flat::standard_gravity();
/// let g = aerobat_flat::standard_gravity();
/// assert!(sample_from_flat_outputs(&hover, &g, &FlatnessThresholds::default()).is_ok());
/// assert!(matches!(
///     sample_from_flat_outputs(&falling, &g, &FlatnessThresholds::default()),
///     Err(aerobat_flat::ReferenceError::FreeFall { .. })
/// ));
/// ```
pub fn sample_from_flat_outputs(
    outputs: &FlatOutputs,
    gravity_world: &Vector3<f64>,
    thresholds: &FlatnessThresholds,
) -> Result<ReferenceSample, ReferenceError> {
    match outputs.order {
        ReferenceOrder::Snap => sample_jets::<3, 2>(outputs, gravity_world, thresholds),
        ReferenceOrder::Full => sample_jets::<5, 4>(outputs, gravity_world, thresholds),
    }
}

/// [`sample_from_flat_outputs`] with the thrust-axis jet to order N − 1 and M = N − 1
/// angular-velocity derivatives (N = 3: snap, N = 5: full).
fn sample_jets<const N: usize, const M: usize>(
    outputs: &FlatOutputs,
    gravity_world: &Vector3<f64>,
    thresholds: &FlatnessThresholds,
) -> Result<ReferenceSample, ReferenceError> {
    let t = outputs.t;
    let mut position_derivatives = [Vector3::zeros(); 7];
    position_derivatives[..N + 2].copy_from_slice(&outputs.position_derivatives[..N + 2]);
    let mut yaw = [0.0; N];
    yaw.copy_from_slice(&outputs.yaw_derivatives[..N]);
    let mut check = FiniteCheck::new();
    check
        .scalar(t)
        .vectors(&position_derivatives)
        .vector(gravity_world)
        .slice(&yaw);
    if !check.all_finite() {
        return Err(ReferenceError::NonFinite { t });
    }
    let (axis, norm) = thrust_axis::<N>(
        &position_derivatives,
        gravity_world,
        thresholds.free_fall_margin,
        t,
    )?;
    // h = (cos ψ, sin ψ, 0) and its jet.
    let (c, s) = cos_sin(&yaw);
    let h: [Vector3<f64>; N] = core::array::from_fn(|k| Vector3::new(c[k], s[k], 0.0));
    let normal = cross::<N>(&axis, &h);
    let (ex, ey, _) = columns_from_normal::<N, M>(&axis, &normal, thresholds.heading_margin)
        .map_err(|margin| ReferenceError::HeadingUndefined {
            t,
            strategy: "yaw",
            margin,
        })?;
    let mut omega_derivatives = [Vector3::zeros(); 4];
    angular_velocity_from_columns::<N, M>(&ex, &ey, &axis, &mut omega_derivatives);
    let frame = Matrix3::from_columns(&[ex[0], ey[0], axis[0]]);
    let mut check = FiniteCheck::new();
    check
        .vector(&frame)
        .vectors(&omega_derivatives)
        .slice(&norm[..3]);
    if !check.all_finite() {
        return Err(ReferenceError::NonFinite { t });
    }
    Ok(ReferenceSample {
        t,
        position_derivatives,
        world_from_reference: Rotation3::from_matrix_unchecked(frame),
        omega_derivatives,
        specific_thrust: [norm[0], norm[1], norm[2]],
        gravity_world: *gravity_world,
        order: outputs.order,
    })
}

#[cfg(test)]
mod tests;
