//! Closed-form position primitives with exact derivatives to order 6: the C⁶ rest-to-rest
//! [`Line`], the [`Circle`] in any plane (and the vertical loop as a named constructor), the
//! [`BarrelRoll`] helix about the direction of travel, the Gerono [`FigureEight`] and the
//! paper's [`PaperCycloid`] (trochoid in x, y with a C⁶ climb in z).

use aerobat_core::STANDARD_GRAVITY;
use nalgebra::Vector3;

use crate::bernstein::Transition;
use crate::jet::harmonic;
use crate::trajectory::{PositionJet, PositionTrajectory};
use crate::{PlanError, check_finite_vector, check_positive};

/// A unit vector from `v`, or a typed error when it is zero or not finite.
pub(crate) fn unit(v: &Vector3<f64>, what: &'static str) -> Result<Vector3<f64>, PlanError> {
    check_finite_vector(v, what)?;
    let n = v.norm();
    if n <= f64::MIN_POSITIVE.sqrt() {
        return Err(PlanError::Degenerate { what });
    }
    Ok(v / n)
}

/// A unit vector perpendicular to the unit vector `n`: the world axis least aligned with `n`,
/// projected onto the plane ⟂ n.
fn perpendicular(n: &Vector3<f64>) -> Vector3<f64> {
    let axis = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vector3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    (axis - n * n.dot(&axis)).normalize()
}

/// A straight line from `start_world` to `end_world` over [t_start, t_start + duration] along
/// the C⁶ smoothstep (degree 13, Bernstein form): at rest with six vanishing derivatives at both
/// ends, and held at the end points outside the interval.
///
/// # Example
/// ```
/// use aerobat_flat::{Line, PositionTrajectory};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let line = Line::new(Vector3::zeros(), Vector3::new(2.0, 0.0, 1.0), 1.0, 4.0)?;
/// assert_relative_eq!(line.position_jet(3.0)[0], Vector3::new(1.0, 0.0, 0.5), epsilon = 1e-14);
/// assert_relative_eq!(line.position_jet(9.0)[0], Vector3::new(2.0, 0.0, 1.0));
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    start_world: Vector3<f64>,
    end_world: Vector3<f64>,
    transition: Transition,
}

impl Line {
    /// A rest-to-rest line; `duration` (s) must be positive.
    pub fn new(
        start_world: Vector3<f64>,
        end_world: Vector3<f64>,
        t_start: f64,
        duration: f64,
    ) -> Result<Self, PlanError> {
        check_finite_vector(&start_world, "line start")?;
        check_finite_vector(&end_world, "line end")?;
        crate::check_finite(t_start, "line start time")?;
        check_positive(duration, "line duration")?;
        Ok(Self {
            start_world,
            end_world,
            transition: Transition::new(t_start, duration),
        })
    }
}

impl PositionTrajectory for Line {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let s = self.transition.jet(t);
        let d = self.end_world - self.start_world;
        let mut jet = [Vector3::zeros(); 7];
        for (j, sk) in jet.iter_mut().zip(s.iter()) {
            *j = d * *sk;
        }
        jet[0] += self.start_world;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        (
            self.transition.t_start,
            self.transition.t_start + self.transition.duration,
        )
    }
}

/// A circle r = c + ρ(u cos θ + v sin θ), θ = φ + Ωt, in the plane spanned by the orthonormal
/// axes u, v (counterclockwise about the normal u × v), at constant speed ρΩ. Periodic; its
/// span is one period starting at t = 0.
///
/// # Example
/// ```
/// use aerobat_flat::{Circle, PositionTrajectory};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let c = Circle::horizontal(Vector3::new(0.0, 0.0, 1.0), 2.0, 3.0)?;
/// let jet = c.position_jet(0.7);
/// assert_relative_eq!(jet[1].norm(), 3.0, epsilon = 1e-12);
/// assert_relative_eq!(jet[2].norm(), 4.5, epsilon = 1e-12); // v²/ρ
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    center_world: Vector3<f64>,
    axis_u: Vector3<f64>,
    axis_v: Vector3<f64>,
    radius: f64,
    angular_rate: f64,
    phase: f64,
}

impl Circle {
    /// A circle about `center_world` in the plane ⟂ `normal_world`, flown counterclockwise about
    /// the normal at `speed` (m/s), starting (t = 0) at c + ρu where u is the world axis least
    /// aligned with the normal, projected onto the plane.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{Circle, PositionTrajectory};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let c = Circle::new(Vector3::zeros(), Vector3::new(1.0, 1.0, 0.0), 2.0, 1.0)?;
    /// assert_relative_eq!(c.position_jet(0.3)[0].norm(), 2.0, epsilon = 1e-12);
    /// assert_relative_eq!(c.position_jet(0.3)[0].dot(&c.normal_world()), 0.0, epsilon = 1e-12);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn new(
        center_world: Vector3<f64>,
        normal_world: Vector3<f64>,
        radius: f64,
        speed: f64,
    ) -> Result<Self, PlanError> {
        let n = unit(&normal_world, "circle normal")?;
        let u = perpendicular(&n);
        Self::from_axes(center_world, u, n.cross(&u), radius, speed)
    }

    /// A circle starting (t = 0) at c + ρ·u and moving along v at t = 0; `u` and `v` must be
    /// linearly independent (v is orthogonalized against u).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{Circle, PositionTrajectory};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let c = Circle::from_axes(Vector3::zeros(), Vector3::x(), Vector3::z(), 1.0, 2.0)?;
    /// assert_relative_eq!(c.position_jet(0.0)[1], Vector3::new(0.0, 0.0, 2.0), epsilon = 1e-15);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn from_axes(
        center_world: Vector3<f64>,
        start_direction_world: Vector3<f64>,
        travel_direction_world: Vector3<f64>,
        radius: f64,
        speed: f64,
    ) -> Result<Self, PlanError> {
        check_finite_vector(&center_world, "circle center")?;
        check_positive(radius, "circle radius")?;
        check_positive(speed, "circle speed")?;
        let u = unit(&start_direction_world, "circle start direction")?;
        let v = unit(
            &(travel_direction_world - u * u.dot(&travel_direction_world)),
            "circle travel direction (parallel to the start direction)",
        )?;
        Ok(Self {
            center_world,
            axis_u: u,
            axis_v: v,
            radius,
            angular_rate: speed / radius,
            phase: 0.0,
        })
    }

    /// A horizontal circle (normal +z), starting at c + ρ e_x.
    pub fn horizontal(
        center_world: Vector3<f64>,
        radius: f64,
        speed: f64,
    ) -> Result<Self, PlanError> {
        Self::from_axes(center_world, Vector3::x(), Vector3::y(), radius, speed)
    }

    /// A vertical loop in the x–z plane: starts at the bottom c − ρe_z moving along +x and
    /// climbs, at the speed √(a_c ρ) of the centripetal acceleration `centripetal_acceleration`
    /// (m/s²). With a_c > g the reference is upside down at the top.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{Circle, PositionTrajectory};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let l = Circle::vertical_loop(Vector3::new(0.0, 0.0, 2.0), 1.5, 2.0 * 9.81)?;
    /// assert_relative_eq!(l.position_jet(0.0)[0], Vector3::new(0.0, 0.0, 0.5), epsilon = 1e-15);
    /// assert_relative_eq!(l.position_jet(0.5 * l.period())[2].z, -2.0 * 9.81, epsilon = 1e-9);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn vertical_loop(
        center_world: Vector3<f64>,
        radius: f64,
        centripetal_acceleration: f64,
    ) -> Result<Self, PlanError> {
        check_positive(centripetal_acceleration, "loop centripetal acceleration")?;
        check_positive(radius, "circle radius")?;
        let speed = (centripetal_acceleration * radius).sqrt();
        Self::from_axes(center_world, -Vector3::z(), Vector3::x(), radius, speed)
    }

    /// The built-in vertical loop: radius 1.5 m about (0, 0, 2) m at 2g centripetal
    /// acceleration (g = 9.81 m/s²; speed 5.42 m/s, period 1.74 s).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::Circle;
    /// use approx::assert_relative_eq;
    /// assert_relative_eq!(Circle::default_vertical_loop().speed(), (2.0f64 * 9.81 * 1.5).sqrt());
    /// ```
    #[must_use]
    pub fn default_vertical_loop() -> Self {
        Self::vertical_loop(Vector3::new(0.0, 0.0, 2.0), 1.5, 2.0 * STANDARD_GRAVITY)
            .expect("the built-in loop parameters are valid")
    }

    /// The same circle shifted in phase by `phase` (rad) along its direction of travel.
    #[must_use]
    pub fn with_phase(mut self, phase: f64) -> Self {
        self.phase = phase;
        self
    }

    /// The period 2π/Ω, s.
    #[must_use]
    pub fn period(&self) -> f64 {
        core::f64::consts::TAU / self.angular_rate
    }

    /// The speed ρΩ, m/s.
    #[must_use]
    pub fn speed(&self) -> f64 {
        self.radius * self.angular_rate
    }

    /// The unit normal u × v of the circle's plane (the rotation axis of its travel).
    #[must_use]
    pub fn normal_world(&self) -> Vector3<f64> {
        self.axis_u.cross(&self.axis_v)
    }
}

impl PositionTrajectory for Circle {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let (c, s) = harmonic::<7>(self.phase + self.angular_rate * t, self.angular_rate);
        let mut jet = [Vector3::zeros(); 7];
        for k in 0..7 {
            jet[k] = (self.axis_u * c[k] + self.axis_v * s[k]) * self.radius;
        }
        jet[0] += self.center_world;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        (0.0, self.period())
    }
}

/// A barrel roll: a helix about the direction of travel d,
/// r = p + V t d + ρ(−cos θ ê_up + sin θ ê_side), θ = Ωt, with ê_up the world vertical made
/// perpendicular to d and ê_side = d × ê_up. It starts below the axis; with ρΩ² > g it is upside
/// down at the top (θ = π). Its span is one roll, [0, 2π/Ω].
///
/// # Example
/// ```
/// use aerobat_flat::{BarrelRoll, PositionTrajectory};
/// use approx::assert_relative_eq;
/// let roll = BarrelRoll::default();
/// let top = roll.position_jet(0.5 * roll.period());
/// assert_relative_eq!(top[2].z, -2.0 * 9.81, epsilon = 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrelRoll {
    axis_point_world: Vector3<f64>,
    direction: Vector3<f64>,
    up: Vector3<f64>,
    side: Vector3<f64>,
    radius: f64,
    forward_speed: f64,
    roll_rate: f64,
}

impl BarrelRoll {
    /// A barrel roll about the line through `axis_point_world` along `direction_world` (must
    /// not be vertical), with roll radius ρ (m), forward speed V (m/s, ≥ 0) and roll rate Ω
    /// (rad/s, > 0).
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{BarrelRoll, PositionTrajectory};
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector3;
    /// let roll = BarrelRoll::new(Vector3::zeros(), Vector3::y(), 1.0, 2.0, 4.0)?;
    /// assert_relative_eq!(roll.position_jet(0.0)[0], Vector3::new(0.0, 0.0, -1.0), epsilon = 1e-15);
    /// assert_relative_eq!(roll.position_jet(0.0)[1].y, 2.0, epsilon = 1e-15);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn new(
        axis_point_world: Vector3<f64>,
        direction_world: Vector3<f64>,
        radius: f64,
        forward_speed: f64,
        roll_rate: f64,
    ) -> Result<Self, PlanError> {
        check_finite_vector(&axis_point_world, "barrel-roll axis point")?;
        let d = unit(&direction_world, "barrel-roll direction")?;
        let up = Vector3::z() - d * d.z;
        if up.norm() < 1e-6 {
            return Err(PlanError::Degenerate {
                what: "barrel-roll direction (vertical)",
            });
        }
        let up = up.normalize();
        check_positive(radius, "barrel-roll radius")?;
        crate::check_finite(forward_speed, "barrel-roll forward speed")?;
        if forward_speed < 0.0 {
            return Err(PlanError::NonPositive {
                what: "barrel-roll forward speed",
                value: forward_speed,
            });
        }
        check_positive(roll_rate, "barrel-roll roll rate")?;
        Ok(Self {
            axis_point_world,
            direction: d,
            up,
            side: d.cross(&up),
            radius,
            forward_speed,
            roll_rate,
        })
    }

    /// The duration of one roll 2π/Ω, s.
    #[must_use]
    pub fn period(&self) -> f64 {
        core::f64::consts::TAU / self.roll_rate
    }
}

impl Default for BarrelRoll {
    /// Radius 1.5 m about the x axis through (0, 0, 2) m, centripetal acceleration 2g
    /// (Ω = √(2·9.81/1.5) = 3.62 rad/s), forward speed 3 m/s.
    fn default() -> Self {
        Self::new(
            Vector3::new(0.0, 0.0, 2.0),
            Vector3::x(),
            1.5,
            3.0,
            (2.0 * STANDARD_GRAVITY / 1.5).sqrt(),
        )
        .expect("the built-in barrel-roll parameters are valid")
    }
}

impl PositionTrajectory for BarrelRoll {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let (c, s) = harmonic::<7>(self.roll_rate * t, self.roll_rate);
        let mut jet = [Vector3::zeros(); 7];
        for k in 0..7 {
            jet[k] = (self.side * s[k] - self.up * c[k]) * self.radius;
        }
        jet[0] += self.axis_point_world + self.direction * (self.forward_speed * t);
        jet[1] += self.direction * self.forward_speed;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        (0.0, self.period())
    }
}

/// The lemniscate of Gerono in a horizontal plane: r = c + a sin θ e_x + (a/2) sin 2θ e_y,
/// θ = 2πt/T. Periodic (the speed never vanishes); its span is one period.
///
/// # Example
/// ```
/// use aerobat_flat::{FigureEight, PositionTrajectory};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let f = FigureEight::new(Vector3::new(0.0, 0.0, 1.0), 2.0, 8.0)?;
/// assert_relative_eq!(f.position_jet(2.0)[0], Vector3::new(2.0, 0.0, 1.0), epsilon = 1e-12);
/// # Ok::<(), aerobat_flat::PlanError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureEight {
    center_world: Vector3<f64>,
    half_width: f64,
    angular_rate: f64,
}

impl FigureEight {
    /// A figure-eight of half-width `half_width` (m, along x; half that along y) flown once
    /// every `period` (s).
    pub fn new(
        center_world: Vector3<f64>,
        half_width: f64,
        period: f64,
    ) -> Result<Self, PlanError> {
        check_finite_vector(&center_world, "figure-eight center")?;
        check_positive(half_width, "figure-eight half-width")?;
        check_positive(period, "figure-eight period")?;
        Ok(Self {
            center_world,
            half_width,
            angular_rate: core::f64::consts::TAU / period,
        })
    }

    /// The period, s.
    #[must_use]
    pub fn period(&self) -> f64 {
        core::f64::consts::TAU / self.angular_rate
    }
}

impl Default for FigureEight {
    /// Half-width 2 m at height 1 m about the origin, period 8 s.
    fn default() -> Self {
        Self::new(Vector3::new(0.0, 0.0, 1.0), 2.0, 8.0)
            .expect("the built-in figure-eight parameters are valid")
    }
}

impl PositionTrajectory for FigureEight {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let theta = self.angular_rate * t;
        let (_, s1) = harmonic::<7>(theta, self.angular_rate);
        let (_, s2) = harmonic::<7>(2.0 * theta, 2.0 * self.angular_rate);
        let a = self.half_width;
        let mut jet = [Vector3::zeros(); 7];
        for k in 0..7 {
            jet[k] = Vector3::new(a * s1[k], 0.5 * a * s2[k], 0.0);
        }
        jet[0] += self.center_world;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        (0.0, self.period())
    }
}

/// The paper's §5 scenario: a cycloid in x, y with a smooth polynomial transition in z.
///
/// x = o_x + Rθ − d sin θ, y = o_y + R − d cos θ, θ = 2πt/T (a trochoid: curtate for d < R, so
/// the speed never vanishes; d = R is the common cycloid with cusps at θ = 2πk), and
/// z = o_z + h·S((t − t_c)/T_c) with the C⁶ smoothstep S of degree 13 in Bernstein form.
/// Defaults (see the crate docs): R = 1 m, d = 0.5 m, T = 5 s, h = 1 m, t_c = 0, T_c = 10 s,
/// o = 0, span [0, 15] s.
///
/// # Example
/// ```
/// use aerobat_flat::{PaperCycloid, PositionTrajectory};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let p = PaperCycloid::default();
/// assert_relative_eq!(p.position_jet(0.0)[0], Vector3::new(0.0, 0.5, 0.0), epsilon = 1e-15);
/// assert_relative_eq!(p.position_jet(12.0)[0].z, 1.0, epsilon = 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCycloid {
    rolling_radius: f64,
    tracing_radius: f64,
    angular_rate: f64,
    climb: f64,
    climb_transition: Transition,
    origin_world: Vector3<f64>,
    span: (f64, f64),
}

impl PaperCycloid {
    /// A trochoid with rolling radius R (m, > 0), tracing radius d (m, ≥ 0), period T (s),
    /// climbing by `climb` (m) over [climb_start, climb_start + climb_duration]. The span is
    /// three periods from t = 0.
    ///
    /// # Example
    /// ```
    /// use aerobat_flat::{PaperCycloid, PositionTrajectory};
    /// use approx::assert_relative_eq;
    /// // The common cycloid (d = R) stops at its cusps.
    /// let c = PaperCycloid::new(1.0, 1.0, 5.0, 1.0, 0.0, 4.0)?;
    /// assert_relative_eq!(c.position_jet(5.0)[1].norm(), 0.0, epsilon = 1e-12);
    /// # Ok::<(), aerobat_flat::PlanError>(())
    /// ```
    pub fn new(
        rolling_radius: f64,
        tracing_radius: f64,
        period: f64,
        climb: f64,
        climb_start: f64,
        climb_duration: f64,
    ) -> Result<Self, PlanError> {
        check_positive(rolling_radius, "cycloid rolling radius")?;
        crate::check_finite(tracing_radius, "cycloid tracing radius")?;
        if tracing_radius < 0.0 {
            return Err(PlanError::NonPositive {
                what: "cycloid tracing radius",
                value: tracing_radius,
            });
        }
        check_positive(period, "cycloid period")?;
        crate::check_finite(climb, "cycloid climb")?;
        crate::check_finite(climb_start, "cycloid climb start")?;
        check_positive(climb_duration, "cycloid climb duration")?;
        Ok(Self {
            rolling_radius,
            tracing_radius,
            angular_rate: core::f64::consts::TAU / period,
            climb,
            climb_transition: Transition::new(climb_start, climb_duration),
            origin_world: Vector3::zeros(),
            span: (0.0, 3.0 * period),
        })
    }

    /// The same trajectory translated by `origin_world` (m).
    #[must_use]
    pub fn with_origin(mut self, origin_world: Vector3<f64>) -> Self {
        self.origin_world = origin_world;
        self
    }

    /// The same trajectory with another planned span (s).
    #[must_use]
    pub fn with_span(mut self, start: f64, end: f64) -> Self {
        self.span = (start, end);
        self
    }

    /// The period T of one arch, s.
    #[must_use]
    pub fn period(&self) -> f64 {
        core::f64::consts::TAU / self.angular_rate
    }
}

impl Default for PaperCycloid {
    /// R = 1 m, d = 0.5 m, T = 5 s, climb 0 → 1 m over [0, 10] s, span [0, 15] s.
    fn default() -> Self {
        Self::new(1.0, 0.5, 5.0, 1.0, 0.0, 10.0).expect("the paper's parameters are valid")
    }
}

impl PositionTrajectory for PaperCycloid {
    #[inline]
    fn position_jet(&self, t: f64) -> PositionJet {
        let w = self.angular_rate;
        let (c, s) = harmonic::<7>(w * t, w);
        let z = self.climb_transition.jet(t);
        let (r, d) = (self.rolling_radius, self.tracing_radius);
        let mut jet = [Vector3::zeros(); 7];
        for k in 0..7 {
            jet[k] = Vector3::new(-d * s[k], -d * c[k], self.climb * z[k]);
        }
        jet[0] += self.origin_world + Vector3::new(r * w * t, r, 0.0);
        jet[1].x += r * w;
        jet
    }
    fn time_span(&self) -> (f64, f64) {
        self.span
    }
}
