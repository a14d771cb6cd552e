//! The (position, yaw) reference: a position trajectory with a yaw trajectory ψ(t) and its exact
//! derivatives ψ̇, ψ̈, …, ψ⁽⁴⁾, mapped to the controller's [`ReferenceSample`] by the standard
//! flat-output heading of [`FlatOutputs`] (ē_x in the plane of ē_z and h = (cos ψ, sin ψ, 0)).
//! This is the reference every peer simulator hands its controller (RotorPy's flat outputs, a
//! Crazyflie setpoint); [`YawTrajectory`] gives the yaw profiles such a course uses: constant,
//! a constant rate, a sinusoid, and a C⁴ rest-to-rest turn (degree-9 smoothstep).

use aerobat_core::{Reference, ReferenceError, ReferenceOrder, ReferenceSample};
use nalgebra::Vector3;

use crate::flat::FlatnessThresholds;
use crate::flat_outputs::{FlatOutputs, sample_from_flat_outputs};
use crate::{PlanError, PositionTrajectory, check_finite_vector, check_positive};

/// ψ, ψ̇, ψ̈, ψ⁽³⁾, ψ⁽⁴⁾ (rad, rad/s, …).
pub type YawJet = [f64; 5];

/// A yaw angle ψ(t) with exact, closed-form derivatives up to order 4 (what a
/// [`ReferenceOrder::Full`] sample needs). Construct with the checked constructors
/// ([`YawTrajectory::constant`], …), which refuse non-finite parameters.
///
/// # Example
/// ```
/// use aerobat_flat::YawTrajectory;
/// use approx::assert_relative_eq;
/// let turn = YawTrajectory::rest_to_rest(0.0, 1.5, 2.0, 3.0)?;
/// assert_eq!(turn.yaw_jet(1.0), [0.0; 5]);
/// assert_relative_eq!(turn.yaw_jet(3.5)[0], 0.75, epsilon = 1e-15); // halfway
/// assert_eq!(turn.yaw_jet(9.0), [1.5, 0.0, 0.0, 0.0, 0.0]);
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum YawTrajectory {
    /// ψ(t) = `yaw`.
    Constant {
        /// The yaw angle, rad.
        yaw: f64,
    },
    /// ψ(t) = `yaw_at_zero` + `rate`·t.
    Rate {
        /// ψ(0), rad.
        yaw_at_zero: f64,
        /// ψ̇, rad/s.
        rate: f64,
    },
    /// ψ(t) = `mean` + `amplitude`·sin(`angular_frequency`·t + `phase`).
    Sinusoid {
        /// The mean yaw, rad.
        mean: f64,
        /// The amplitude, rad.
        amplitude: f64,
        /// rad/s.
        angular_frequency: f64,
        /// rad.
        phase: f64,
    },
    /// From `from` (held before `start`) to `to` (held after `start + duration`) along the
    /// degree-9 smoothstep s(τ) = τ⁵(126 − 420τ + 540τ² − 315τ³ + 70τ⁴), τ = (t − start)/duration,
    /// whose derivatives to order 4 vanish at both ends (C⁴ everywhere).
    RestToRest {
        /// The yaw before the turn, rad.
        from: f64,
        /// The yaw after the turn, rad.
        to: f64,
        /// When the turn starts, s.
        start: f64,
        /// How long it takes, s (positive).
        duration: f64,
    },
}

/// The degree-9 smoothstep's coefficients in τ⁵..τ⁹.
const SMOOTHSTEP_9: [f64; 5] = [126.0, -420.0, 540.0, -315.0, 70.0];

fn finite(value: f64, what: &'static str) -> Result<f64, PlanError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlanError::NonFinite { what })
    }
}

impl YawTrajectory {
    /// A constant yaw `yaw` (rad).
    ///
    /// # Example
    /// ```
    /// let yaw = aerobat_flat::YawTrajectory::constant(0.3)?;
    /// assert_eq!(yaw.yaw_jet(7.0), [0.3, 0.0, 0.0, 0.0, 0.0]);
    /// assert!(aerobat_flat::YawTrajectory::constant(f64::NAN).is_err());
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn constant(yaw: f64) -> Result<Self, PlanError> {
        Ok(Self::Constant {
            yaw: finite(yaw, "yaw")?,
        })
    }

    /// ψ(t) = `yaw_at_zero` + `rate`·t.
    ///
    /// # Example
    /// ```
    /// let spin = aerobat_flat::YawTrajectory::rate(0.0, 0.5)?;
    /// assert_eq!(spin.yaw_jet(2.0), [1.0, 0.5, 0.0, 0.0, 0.0]);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn rate(yaw_at_zero: f64, rate: f64) -> Result<Self, PlanError> {
        Ok(Self::Rate {
            yaw_at_zero: finite(yaw_at_zero, "yaw")?,
            rate: finite(rate, "yaw rate")?,
        })
    }

    /// ψ(t) = `mean` + `amplitude`·sin(`angular_frequency`·t + `phase`).
    ///
    /// # Example
    /// ```
    /// use approx::assert_relative_eq;
    /// let sway = aerobat_flat::YawTrajectory::sinusoid(0.0, 0.2, 2.0, 0.0)?;
    /// assert_relative_eq!(sway.yaw_jet(0.0)[1], 0.4); // A·ω
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn sinusoid(
        mean: f64,
        amplitude: f64,
        angular_frequency: f64,
        phase: f64,
    ) -> Result<Self, PlanError> {
        Ok(Self::Sinusoid {
            mean: finite(mean, "yaw mean")?,
            amplitude: finite(amplitude, "yaw amplitude")?,
            angular_frequency: finite(angular_frequency, "yaw angular frequency")?,
            phase: finite(phase, "yaw phase")?,
        })
    }

    /// A C⁴ turn from `from` to `to` (rad) starting at `start` and lasting `duration` (s, positive).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{PlanError, YawTrajectory};
    /// assert!(matches!(YawTrajectory::rest_to_rest(0.0, 1.0, 0.0, 0.0), Err(PlanError::NonPositive { .. })));
    /// ```
    pub fn rest_to_rest(from: f64, to: f64, start: f64, duration: f64) -> Result<Self, PlanError> {
        let duration = finite(duration, "yaw turn duration")?;
        if !(duration > 0.0) {
            return Err(PlanError::NonPositive {
                what: "yaw turn duration",
                value: duration,
            });
        }
        Ok(Self::RestToRest {
            from: finite(from, "yaw")?,
            to: finite(to, "yaw")?,
            start: finite(start, "yaw turn start")?,
            duration,
        })
    }

    /// ψ(t) and its first four derivatives. Allocates nothing.
    #[must_use]
    pub fn yaw_jet(&self, t: f64) -> YawJet {
        match *self {
            Self::Constant { yaw } => [yaw, 0.0, 0.0, 0.0, 0.0],
            Self::Rate { yaw_at_zero, rate } => [yaw_at_zero + rate * t, rate, 0.0, 0.0, 0.0],
            Self::Sinusoid {
                mean,
                amplitude,
                angular_frequency: w,
                phase,
            } => {
                let (s, c) = (w * t + phase).sin_cos();
                let (a1, a2) = (amplitude * w, amplitude * w * w);
                [
                    mean + amplitude * s,
                    a1 * c,
                    -a2 * s,
                    -a2 * w * c,
                    a2 * w * w * s,
                ]
            }
            Self::RestToRest {
                from,
                to,
                start,
                duration,
            } => {
                let tau = (t - start) / duration;
                if !(tau > 0.0) {
                    // Before the turn, and a NaN t propagates through `from + NaN` below.
                    return if tau.is_nan() {
                        [f64::NAN; 5]
                    } else {
                        [from, 0.0, 0.0, 0.0, 0.0]
                    };
                }
                if tau >= 1.0 {
                    return [to, 0.0, 0.0, 0.0, 0.0];
                }
                let delta = to - from;
                let mut jet = [0.0; 5];
                let mut time_factor = 1.0;
                for (k, out) in jet.iter_mut().enumerate() {
                    // d^k/dτ^k Σ c_i τ^(5+i), by Horner in τ.
                    let mut value = 0.0;
                    for (i, &c) in SMOOTHSTEP_9.iter().enumerate().rev() {
                        let power = 5 + i;
                        value = value * tau + c * falling_factorial(power, k);
                    }
                    *out = delta * value * tau.powi(5 - k as i32) / time_factor;
                    time_factor *= duration;
                }
                jet[0] += from;
                jet
            }
        }
    }
}

/// n·(n − 1)·…·(n − k + 1).
fn falling_factorial(n: usize, k: usize) -> f64 {
    (0..k).map(|j| (n - j) as f64).product()
}

/// A position trajectory with a yaw trajectory: the (position, yaw) reference, sampled through
/// the flatness map of [`FlatOutputs`] (exact to rounding, allocates nothing). The heading is
/// undefined where the thrust axis is horizontal along (cos ψ, sin ψ, 0): sampling there returns
/// `ReferenceError::HeadingUndefined` with strategy `"yaw"`, in free fall `FreeFall`.
///
/// # Example
/// ```
/// use aerobat_core::{Reference, standard_gravity};
/// use aerobat_flat::{Circle, YawReference, YawTrajectory, nalgebra::Vector3};
/// use approx::assert_relative_eq;
/// let circle = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, 1.0)?; // 1 m/s², 6° of tilt
/// let reference = YawReference::new(circle, YawTrajectory::constant(0.5)?, standard_gravity())?;
/// let sample = reference.sample(1.0)?;
/// // ē_x lies in the plane of ē_z and h = (cos ψ, sin ψ, 0): ē_y ⟂ h.
/// let h = Vector3::new(0.5f64.cos(), 0.5f64.sin(), 0.0);
/// let frame = sample.world_from_reference.matrix();
/// assert_relative_eq!(frame.column(1).dot(&h), 0.0, epsilon = 1e-15);
/// assert!(frame.column(0).dot(&h) > 0.0); // along h, not against it
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct YawReference<T> {
    trajectory: T,
    yaw: YawTrajectory,
    gravity_world: Vector3<f64>,
    thresholds: FlatnessThresholds,
}

impl<T: PositionTrajectory> YawReference<T> {
    /// The reference with the default [`FlatnessThresholds`]; fails for a non-finite gravity.
    pub fn new(
        trajectory: T,
        yaw: YawTrajectory,
        gravity_world: Vector3<f64>,
    ) -> Result<Self, PlanError> {
        Self::with_thresholds(
            trajectory,
            yaw,
            gravity_world,
            FlatnessThresholds::default(),
        )
    }

    /// The reference with explicit thresholds (both positive).
    pub fn with_thresholds(
        trajectory: T,
        yaw: YawTrajectory,
        gravity_world: Vector3<f64>,
        thresholds: FlatnessThresholds,
    ) -> Result<Self, PlanError> {
        check_finite_vector(&gravity_world, "gravity")?;
        check_positive(thresholds.free_fall_margin, "free-fall threshold")?;
        check_positive(thresholds.heading_margin, "heading threshold")?;
        Ok(Self {
            trajectory,
            yaw,
            gravity_world,
            thresholds,
        })
    }

    /// The position trajectory.
    #[must_use]
    pub fn trajectory(&self) -> &T {
        &self.trajectory
    }

    /// The yaw trajectory.
    #[must_use]
    pub fn yaw(&self) -> &YawTrajectory {
        &self.yaw
    }

    /// The flat outputs at `t` to `order`.
    #[must_use]
    pub fn flat_outputs(&self, t: f64, order: ReferenceOrder) -> FlatOutputs {
        FlatOutputs {
            t,
            position_derivatives: self.trajectory.position_jet(t),
            yaw_derivatives: self.yaw.yaw_jet(t),
            order,
        }
    }
}

impl<T: PositionTrajectory> Reference for YawReference<T> {
    fn sample_into(
        &self,
        t: f64,
        order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        *out = sample_from_flat_outputs(
            &self.flat_outputs(t, order),
            &self.gravity_world,
            &self.thresholds,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Circle, FlatReference, Heading, Hover};
    use aerobat_core::standard_gravity;
    use approx::assert_relative_eq;

    /// Every yaw profile with a turn in progress, at a few times.
    fn cases() -> Vec<(YawTrajectory, f64)> {
        let profiles = [
            YawTrajectory::constant(0.7).unwrap(),
            YawTrajectory::rate(-0.3, 1.1).unwrap(),
            YawTrajectory::sinusoid(0.2, 0.8, 1.7, 0.4).unwrap(),
            YawTrajectory::rest_to_rest(-1.0, 2.0, 0.5, 1.5).unwrap(),
        ];
        let mut cases = Vec::new();
        for p in profiles {
            for t in [0.6, 1.0, 1.25, 1.9] {
                cases.push((p, t));
            }
        }
        cases
    }

    #[test]
    fn each_yaw_derivative_is_the_central_difference_of_the_one_below() {
        let cases = cases();
        assert!(!cases.is_empty());
        let h = 1e-4;
        for (profile, t) in cases {
            let jet = profile.yaw_jet(t);
            let (plus, minus) = (profile.yaw_jet(t + h), profile.yaw_jet(t - h));
            let (plus2, minus2) = (profile.yaw_jet(t + 2.0 * h), profile.yaw_jet(t - 2.0 * h));
            for k in 0..4 {
                // Fourth-order central difference.
                let fd = (8.0 * (plus[k] - minus[k]) - (plus2[k] - minus2[k])) / (12.0 * h);
                let scale = 1.0 + jet[k + 1].abs();
                assert!(
                    (fd - jet[k + 1]).abs() < 1e-6 * scale * 100.0,
                    "{profile:?} at t = {t}: derivative {} is {}, difference {fd}",
                    k + 1,
                    jet[k + 1]
                );
            }
        }
    }

    #[test]
    fn the_rest_to_rest_turn_is_c4_at_both_ends_and_monotone() {
        let turn = YawTrajectory::rest_to_rest(0.5, -1.0, 2.0, 4.0).unwrap();
        for t in [2.0, 6.0] {
            for side in [-1e-9, 1e-9] {
                let jet = turn.yaw_jet(t + side);
                for (k, d) in jet.iter().enumerate().skip(1) {
                    assert!(d.abs() < 1e-6, "derivative {k} at {t}{side:+e}: {d}");
                }
            }
        }
        assert_relative_eq!(turn.yaw_jet(4.0)[0], -0.25, epsilon = 1e-15);
        let mut last = turn.yaw_jet(2.0)[0];
        for i in 1..=400 {
            let now = turn.yaw_jet(2.0 + 4.0 * f64::from(i) / 400.0)[0];
            assert!(now <= last, "not monotone at step {i}");
            last = now;
        }
        assert_eq!(last, -1.0);
    }

    #[test]
    fn the_sinusoids_derivatives_are_its_closed_forms() {
        let (m, a, w, p) = (0.1, 0.6, 2.5, -0.3);
        let yaw = YawTrajectory::sinusoid(m, a, w, p).unwrap();
        let t = 0.77;
        let x = w * t + p;
        let expected = [
            m + a * x.sin(),
            a * w * x.cos(),
            -a * w * w * x.sin(),
            -a * w.powi(3) * x.cos(),
            a * w.powi(4) * x.sin(),
        ];
        for (got, want) in yaw.yaw_jet(t).iter().zip(expected) {
            assert_relative_eq!(*got, want, epsilon = 1e-13);
        }
    }

    #[test]
    fn a_constant_yaw_is_the_fixed_heading_along_that_direction() {
        // Identity: with ψ constant the yaw map is Heading::Fixed along (cos ψ, sin ψ, 0).
        let circle = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.2, 3.0).unwrap();
        let psi: f64 = 0.9;
        let yaw_ref = YawReference::new(
            circle,
            YawTrajectory::constant(psi).unwrap(),
            standard_gravity(),
        )
        .unwrap();
        let fixed = FlatReference::new(
            circle,
            Heading::Fixed {
                direction_world: Vector3::new(psi.cos(), psi.sin(), 0.0),
            },
            standard_gravity(),
        )
        .unwrap();
        for t in [0.0, 0.4, 1.3, 2.9] {
            for order in [ReferenceOrder::Snap, ReferenceOrder::Full] {
                let mut a = ReferenceSample::zeroed();
                let mut b = ReferenceSample::zeroed();
                yaw_ref.sample_into(t, order, &mut a).unwrap();
                fixed.sample_into(t, order, &mut b).unwrap();
                assert_relative_eq!(
                    a.world_from_reference.matrix(),
                    b.world_from_reference.matrix(),
                    epsilon = 1e-13
                );
                for k in 0..4 {
                    assert_relative_eq!(
                        a.omega_derivatives[k],
                        b.omega_derivatives[k],
                        epsilon = 1e-10
                    );
                }
                assert_eq!(a.order, order);
            }
        }
    }

    #[test]
    fn the_reference_angular_velocity_is_the_derivative_of_the_attitude() {
        // ω̄ from the sample against a central difference of R_R: hat ω̄ ≈ R_Rᵀ(R(t+h) − R(t−h))/2h.
        let circle = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 1.0, 2.5).unwrap();
        let yaw = YawTrajectory::sinusoid(0.0, 0.7, 1.3, 0.2).unwrap();
        let reference = YawReference::new(circle, yaw, standard_gravity()).unwrap();
        let h = 1e-5;
        for t in [0.3, 1.1, 2.0] {
            let s = reference.sample(t).unwrap();
            let r = s.world_from_reference.matrix();
            let rp = reference.sample(t + h).unwrap();
            let rm = reference.sample(t - h).unwrap();
            let d =
                (rp.world_from_reference.matrix() - rm.world_from_reference.matrix()) / (2.0 * h);
            let omega = aerobat_so3::vee(&(r.transpose() * d));
            assert_relative_eq!(omega, s.omega_derivatives[0], epsilon = 1e-8);
            // Hovering, the body turns about z at exactly ψ̇.
        }
        let hover =
            YawReference::new(Hover::new(Vector3::zeros()), yaw, standard_gravity()).unwrap();
        let s = hover.sample(0.8).unwrap();
        assert_relative_eq!(
            s.omega_derivatives[0].z,
            yaw.yaw_jet(0.8)[1],
            epsilon = 1e-14
        );
    }

    #[test]
    fn bad_parameters_and_a_horizontal_thrust_along_the_heading_are_errors() {
        assert!(YawTrajectory::rate(0.0, f64::INFINITY).is_err());
        assert!(YawTrajectory::sinusoid(0.0, 1.0, f64::NAN, 0.0).is_err());
        assert!(YawTrajectory::rest_to_rest(0.0, 1.0, 0.0, -1.0).is_err());
        let yaw = YawTrajectory::constant(0.0).unwrap();
        assert!(
            YawReference::new(
                Hover::new(Vector3::zeros()),
                yaw,
                Vector3::new(f64::NAN, 0.0, 0.0)
            )
            .is_err()
        );
        // Zero gravity and a thrust along +x (r̈ = x): ē_z = x, the heading along x is undefined.
        struct Accelerating;
        impl PositionTrajectory for Accelerating {
            fn position_jet(&self, _t: f64) -> crate::PositionJet {
                let mut jet = [Vector3::zeros(); 7];
                jet[2] = Vector3::x();
                jet
            }
            fn time_span(&self) -> (f64, f64) {
                (0.0, 1.0)
            }
        }
        let r = YawReference::new(Accelerating, yaw, Vector3::zeros()).unwrap();
        assert!(matches!(
            r.sample(0.5),
            Err(ReferenceError::HeadingUndefined { .. })
        ));
        let nan = YawReference::new(Hover::new(Vector3::zeros()), yaw, standard_gravity()).unwrap();
        assert!(matches!(
            nan.sample(f64::NAN),
            Err(ReferenceError::NonFinite { .. })
        ));
    }
}
