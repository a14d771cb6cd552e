//! The position-trajectory seam: a [`PositionTrajectory`] gives the exact jet r, ṙ, …, r⁽⁶⁾ of
//! the flat output at any time, and the span it was planned for. Implemented by every primitive,
//! by piecewise polynomials (minimum snap), by time-scaled trajectories, by references and boxes
//! (so trajectories chosen at run time can be boxed once and sampled without allocating).

use nalgebra::Vector3;

/// r, ṙ, r̈, …, r⁽⁶⁾ in world coordinates (m, m/s, …, m/s⁶).
pub type PositionJet = [Vector3<f64>; 7];

/// A position trajectory with exact, closed-form derivatives up to order 6.
///
/// Implementations must not allocate or panic in [`PositionTrajectory::position_jet`]; a
/// non-finite `t` may produce non-finite values, which the flatness map reports as
/// `ReferenceError::NonFinite`.
pub trait PositionTrajectory {
    /// r_R and its first six time derivatives at time `t` (s).
    fn position_jet(&self, t: f64) -> PositionJet;

    /// The interval (start, end) in s the trajectory was planned for. Outside it each
    /// trajectory continues as documented on its type (periodic ones repeat, rest-to-rest ones
    /// hold their end points).
    fn time_span(&self) -> (f64, f64);
}

impl<T: PositionTrajectory + ?Sized> PositionTrajectory for &T {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        (**self).position_jet(t)
    }
    #[inline]
    fn time_span(&self) -> (f64, f64) {
        (**self).time_span()
    }
}

impl<T: PositionTrajectory + ?Sized> PositionTrajectory for Box<T> {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        (**self).position_jet(t)
    }
    #[inline]
    fn time_span(&self) -> (f64, f64) {
        (**self).time_span()
    }
}

impl<T: PositionTrajectory + ?Sized> PositionTrajectory for std::sync::Arc<T> {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        (**self).position_jet(t)
    }
    #[inline]
    fn time_span(&self) -> (f64, f64) {
        (**self).time_span()
    }
}

/// A trajectory chosen at run time (boxed once at construction; sampling does not allocate).
pub type DynTrajectory = Box<dyn PositionTrajectory + Send + Sync>;

/// Hovering at a fixed position: every derivative is zero.
///
/// # Example
/// ```
/// use aerobat_flat::{Hover, PositionTrajectory};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let h = Hover::new(Vector3::new(0.0, 0.0, 1.0));
/// let jet = h.position_jet(3.0);
/// assert_relative_eq!(jet[0], Vector3::new(0.0, 0.0, 1.0));
/// assert_relative_eq!(jet[1].norm(), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hover {
    /// The hover position, world coordinates, m.
    pub position_world: Vector3<f64>,
    /// The span reported by [`PositionTrajectory::time_span`], s (default (0, 10)).
    pub span: (f64, f64),
}

impl Hover {
    /// Hover at `position_world` (span (0, 10) s).
    #[must_use]
    pub fn new(position_world: Vector3<f64>) -> Self {
        Self {
            position_world,
            span: (0.0, 10.0),
        }
    }
}

impl PositionTrajectory for Hover {
    #[inline]
    fn position_jet(&self, _t: f64) -> PositionJet {
        let mut jet = [Vector3::zeros(); 7];
        jet[0] = self.position_world;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        self.span
    }
}
