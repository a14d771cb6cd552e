//! What both integral laws share: the clamped integral terms and model the law uses, and the
//! rates of the integral and estimator states (with the anti-windup) after a solve.

use aerobat_core::{Real, RigidBodyStateOf};
use nalgebra::Vector3;

use super::estimator::{AntiWindup, Estimator, WindupLimits, bounded_rate, clamp_validated};
use super::state::IntegralStateOf;

/// The integral and estimator configuration of one law: which integrals run (a zero `bound`
/// component means no integral on that axis), their bounds, the estimator and the anti-windup,
/// with what an evaluation reads of them in the law's scalar `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Augmentation<T: Real> {
    /// Bounds of the three position integrals (0 where the axis has none), m·s.
    pub position_bound: Vector3<T>,
    /// Bound of the twist integral (0 when there is none), rad·s.
    pub twist_bound: T,
    pub estimator: Option<Estimator>,
    /// The estimator's [L₀, L₁] in `T` (zero without one).
    pub estimator_gains: [T; 2],
    pub anti_windup: AntiWindup,
    /// `anti_windup` in `T`.
    pub limits: WindupLimits<T>,
}

/// What a solve reports to the state rates.
pub(crate) struct Solved<T: Real> {
    /// The error the position integrals integrate (d world, or d̄ reference coordinates), m.
    pub position_error: Vector3<T>,
    /// δ, rad.
    pub twist: T,
    /// R e₃, world.
    pub thrust_axis_world: Vector3<T>,
    /// Model ξ₁ = f/m, m/s².
    pub xi1: T,
    /// Commanded thrust, N.
    pub thrust: T,
}

impl<T: Real> Augmentation<T> {
    /// No integral, no estimator, the default anti-windup: what a law starts from.
    pub(crate) fn new() -> Self {
        let anti_windup = AntiWindup::default();
        Self {
            position_bound: Vector3::zeros(),
            twist_bound: T::zero(),
            estimator: None,
            estimator_gains: [T::zero(); 2],
            anti_windup,
            limits: anti_windup.limits(),
        }
    }

    /// The same with an estimator.
    pub(crate) fn set_estimator(&mut self, estimator: Estimator) {
        self.estimator = Some(estimator);
        self.estimator_gains = estimator.gains().coefficients().map(T::from_f64);
    }

    /// The same with other anti-windup limits (the integral bounds are the caller's to redo).
    pub(crate) fn set_anti_windup(&mut self, anti_windup: AntiWindup) {
        self.anti_windup = anti_windup;
        self.limits = anti_windup.limits();
    }

    /// The integrals as the law uses them (clamped into their bounds).
    #[inline]
    pub(crate) fn integrals(&self, state: &IntegralStateOf<T>) -> (Vector3<T>, T) {
        let b = &self.position_bound;
        (
            Vector3::from_fn(|i, _| clamp_validated(state.position_integral[i], -b[i], b[i])),
            clamp_validated(state.twist_integral, -self.twist_bound, self.twist_bound),
        )
    }

    /// The model (k̂, â) the law uses: (1, 0) without an estimator.
    #[inline]
    pub(crate) fn model(&self, state: &IntegralStateOf<T>) -> (T, Vector3<T>) {
        match self.estimator {
            Some(_) => self.limits.model(state),
            None => (T::one(), Vector3::zeros()),
        }
    }

    /// dz/dt of the integral and estimator states.
    #[inline]
    pub(crate) fn rates(
        &self,
        state: &IntegralStateOf<T>,
        x: &RigidBodyStateOf<T>,
        gravity_world: &Vector3<T>,
        model: (T, &Vector3<T>),
        solved: &Solved<T>,
    ) -> IntegralStateOf<T> {
        let run = self.limits.integrates_at(solved.thrust);
        let b = &self.position_bound;
        let zero = T::zero();
        let mut rate = IntegralStateOf::zero();
        for i in 0..3 {
            rate.position_integral[i] = if run && b[i] > zero {
                bounded_rate(
                    state.position_integral[i],
                    solved.position_error[i],
                    -b[i],
                    b[i],
                )
            } else {
                zero
            };
        }
        rate.twist_integral = if run && self.twist_bound > zero {
            bounded_rate(
                state.twist_integral,
                solved.twist,
                -self.twist_bound,
                self.twist_bound,
            )
        } else {
            zero
        };
        if let Some(estimator) = &self.estimator {
            estimator.rates(
                &self.estimator_gains,
                state,
                &x.velocity_world,
                &solved.thrust_axis_world,
                solved.xi1,
                gravity_world,
                model,
                &self.limits,
                run,
                &mut rate,
            );
        }
        rate
    }
}

impl<T: Real> IntegralStateOf<T> {
    /// The states as the law uses them (integrals and estimate clamped), for traces (in `f64`).
    pub(crate) fn report(&self, augmentation: &Augmentation<T>) -> aerobat_core::IntegralReport {
        let (position_integral, twist_integral) = augmentation.integrals(self);
        let (thrust_scale, disturbance_world) = augmentation.model(self);
        let v = |v: Vector3<T>| v.map(T::to_f64);
        aerobat_core::IntegralReport {
            position_integral: v(position_integral),
            twist_integral: twist_integral.to_f64(),
            thrust_scale: thrust_scale.to_f64(),
            disturbance_world: v(disturbance_world),
        }
    }
}
