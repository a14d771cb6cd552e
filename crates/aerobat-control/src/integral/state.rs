//! The controller state that integral action and the estimator add ([`IntegralState`]), a
//! vector space the simulator integrates like ξ, and its consistent start.

use aerobat_core::{FiniteCheck, Real, RigidBodyStateOf, State, Tangent};
use nalgebra::Vector3;

/// The integral states and the estimator state of the integral laws (a vector space: its own
/// tangent, used for the rates too), in the law's scalar `T` ([`IntegralState`] is the `f64`
/// one).
///
/// # Example
/// ```
/// use aerobat_control::IntegralState;
/// use aerobat_core::{RigidBodyState, State};
/// use nalgebra::Vector3;
/// let mut x = RigidBodyState::at_rest(Vector3::zeros());
/// x.velocity_world = Vector3::new(1.0, 0.0, 0.0);
/// let s = IntegralState::consistent(&x);
/// assert_eq!(s.thrust_scale, 1.0);
/// assert_eq!(s.velocity_estimate_world, x.velocity_world);
/// let mut rate = IntegralState::zero();
/// rate.twist_integral = 2.0;
/// assert_eq!(s.retract(&rate, 0.5).twist_integral, 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralStateOf<T: Real> {
    /// ∫d dt (dynamic feedback, world coordinates) or ∫d̄ dt (quasi-static feedback, reference
    /// coordinates), m·s.
    pub position_integral: Vector3<T>,
    /// ∫δ dt, rad·s.
    pub twist_integral: T,
    /// The estimator's velocity v̂, world coordinates, m/s.
    pub velocity_estimate_world: Vector3<T>,
    /// The thrust scale k̂ of r̈ = g + â + k̂ R e₃ ξ₁ (1: the model's mass is right).
    pub thrust_scale: T,
    /// The additive acceleration â, world coordinates, m/s².
    pub disturbance_world: Vector3<T>,
}

/// The integral and estimator state in `f64`.
pub type IntegralState = IntegralStateOf<f64>;

impl<T: Real> IntegralStateOf<T> {
    /// All zero (also the zero rate).
    #[must_use]
    pub fn zero() -> Self {
        Self {
            position_integral: Vector3::zeros(),
            twist_integral: T::zero(),
            velocity_estimate_world: Vector3::zeros(),
            thrust_scale: T::zero(),
            disturbance_world: Vector3::zeros(),
        }
    }

    /// The state consistent with a perfect model at `x`: no integral yet, v̂ = v, k̂ = 1, â = 0.
    /// With a plant that matches the model the estimator stays here (its innovation v − v̂ is
    /// zero), so the law stays the nominal one.
    #[must_use]
    pub fn consistent(x: &RigidBodyStateOf<T>) -> Self {
        Self {
            velocity_estimate_world: x.velocity_world,
            thrust_scale: T::one(),
            ..Self::zero()
        }
    }

    /// The 11 components in field order (∫d, ∫δ, v̂, k̂, â).
    #[must_use]
    pub fn to_array(&self) -> [T; 11] {
        let (q, v, a) = (
            &self.position_integral,
            &self.velocity_estimate_world,
            &self.disturbance_world,
        );
        [
            q.x,
            q.y,
            q.z,
            self.twist_integral,
            v.x,
            v.y,
            v.z,
            self.thrust_scale,
            a.x,
            a.y,
            a.z,
        ]
    }
}

impl<T: Real> Tangent<T> for IntegralStateOf<T> {
    #[inline]
    fn scale(&mut self, a: T) {
        self.position_integral *= a;
        self.twist_integral *= a;
        self.velocity_estimate_world *= a;
        self.thrust_scale *= a;
        self.disturbance_world *= a;
    }
    #[inline]
    fn add_scaled(&mut self, a: T, other: &Self) {
        self.position_integral += other.position_integral * a;
        self.twist_integral += other.twist_integral * a;
        self.velocity_estimate_world += other.velocity_estimate_world * a;
        self.thrust_scale += other.thrust_scale * a;
        self.disturbance_world += other.disturbance_world * a;
    }
    #[inline]
    fn bracket(&self, _: &Self) -> Self {
        Self::zero()
    }
    #[inline]
    fn is_finite(&self) -> bool {
        FiniteCheck::new().slice(&self.to_array()).all_finite()
    }
}

impl<T: Real> State<T> for IntegralStateOf<T> {
    type Tangent = Self;
    #[inline]
    fn retract(&self, dx: &Self, h: T) -> Self {
        let mut next = *self;
        next.add_scaled(h, dx);
        next
    }
    #[inline]
    fn is_finite(&self) -> bool {
        Tangent::<T>::is_finite(self)
    }
}
