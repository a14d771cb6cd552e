//! What both integral laws share: the clamped integral terms and model the law uses, and the
//! rates of the integral and estimator states (with the anti-windup) after a solve.

use aerobat_core::RigidBodyState;
use nalgebra::Vector3;

use super::estimator::{AntiWindup, Estimator, bounded_rate};
use super::state::IntegralState;

/// The integral and estimator configuration of one law: which integrals run (a zero `bound`
/// component means no integral on that axis), their bounds, the estimator and the anti-windup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Augmentation {
    /// Bounds of the three position integrals (0 where the axis has none), m·s.
    pub position_bound: Vector3<f64>,
    /// Bound of the twist integral (0 when there is none), rad·s.
    pub twist_bound: f64,
    pub estimator: Option<Estimator>,
    pub anti_windup: AntiWindup,
}

/// What a solve reports to the state rates.
pub(crate) struct Solved {
    /// The error the position integrals integrate (d world, or d̄ reference coordinates), m.
    pub position_error: Vector3<f64>,
    /// δ, rad.
    pub twist: f64,
    /// R e₃, world.
    pub thrust_axis_world: Vector3<f64>,
    /// Model ξ₁ = f/m, m/s².
    pub xi1: f64,
    /// Commanded thrust, N.
    pub thrust: f64,
}

impl Augmentation {
    /// The integrals as the law uses them (clamped into their bounds).
    #[inline]
    pub(crate) fn integrals(&self, state: &IntegralState) -> (Vector3<f64>, f64) {
        let b = &self.position_bound;
        (
            Vector3::from_fn(|i, _| state.position_integral[i].clamp(-b[i], b[i])),
            state
                .twist_integral
                .clamp(-self.twist_bound, self.twist_bound),
        )
    }

    /// The model (k̂, â) the law uses: (1, 0) without an estimator.
    #[inline]
    pub(crate) fn model(&self, state: &IntegralState) -> (f64, Vector3<f64>) {
        match self.estimator {
            Some(_) => self.anti_windup.model(state),
            None => (1.0, Vector3::zeros()),
        }
    }

    /// dz/dt of the integral and estimator states.
    #[inline]
    pub(crate) fn rates(
        &self,
        state: &IntegralState,
        x: &RigidBodyState,
        gravity_world: &Vector3<f64>,
        model: (f64, &Vector3<f64>),
        solved: &Solved,
    ) -> IntegralState {
        let run = self.anti_windup.integrates_at(solved.thrust);
        let b = &self.position_bound;
        let mut rate = IntegralState::zero();
        for i in 0..3 {
            rate.position_integral[i] = if run && b[i] > 0.0 {
                bounded_rate(
                    state.position_integral[i],
                    solved.position_error[i],
                    -b[i],
                    b[i],
                )
            } else {
                0.0
            };
        }
        rate.twist_integral = if run && self.twist_bound > 0.0 {
            bounded_rate(
                state.twist_integral,
                solved.twist,
                -self.twist_bound,
                self.twist_bound,
            )
        } else {
            0.0
        };
        if let Some(estimator) = &self.estimator {
            estimator.rates(
                state,
                &x.velocity_world,
                &solved.thrust_axis_world,
                solved.xi1,
                gravity_world,
                model,
                &self.anti_windup,
                run,
                &mut rate,
            );
        }
        rate
    }
}

impl IntegralState {
    /// The states as the law uses them (integrals and estimate clamped), for traces.
    pub(crate) fn report(&self, augmentation: &Augmentation) -> aerobat_core::IntegralReport {
        let (position_integral, twist_integral) = augmentation.integrals(self);
        let (thrust_scale, disturbance_world) = augmentation.model(self);
        aerobat_core::IntegralReport {
            position_integral,
            twist_integral,
            thrust_scale,
            disturbance_world,
        }
    }
}
