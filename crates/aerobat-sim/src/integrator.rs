//! Explicit one-step integrators on manifolds, generic over [`State`]: the Runge–Kutta–Munthe-Kaas
//! method of order 4 with the minimal two commutators (RKMK4), which keeps rotations on SO(3)
//! because every update is a retraction `x ⊕ u`, and explicit Euler for comparison.
//!
//! Derivation of the commutator signs. The textbook RKMK4 (Munthe-Kaas 1999; Hairer, Lubich &
//! Wanner, *Geometric Numerical Integration* §IV.8) is written for `Y' = A(Y)·Y`, `Y = exp(Ω)·Y₀`,
//! whose exponential coordinates obey `Ω' = dexp⁻¹_Ω(A) = A − ½[Ω, A] + …` with the matrix
//! commutator. Our rotations are advanced on the right, `R ⊕ θ = R·exp(hat θ)`, `Ṙ = R·hat(ω)`,
//! so `R = R₀·exp(hat Ω)` with `Ω' = dexp⁻¹_{−Ω}(ω) = ω + ½[Ω, ω] + …`: the odd terms flip sign.
//! With `[hat a, hat b] = hat(a × b)` and [`Tangent::bracket`] = `a × b` on the rotation part,
//! the stages are (k's are derivatives, `h` the step):
//!
//! ```text
//! k1 = f(t, x)
//! k2 = f(t + h/2, x ⊕ h/2·k1)
//! k3 = f(t + h/2, x ⊕ (h/2·k2 + h²/8·[k1, k2]))
//! k4 = f(t + h,   x ⊕ h·k3)
//! x1 = x ⊕ (h/6·(k1 + 2k2 + 2k3 + k4) + h²/12·[k1, k4])
//! ```
//!
//! (the textbook has −1/8 and −1/12). The order test on a fast torque-free asymmetric body
//! confirms the signs: with them the global error falls as h⁴, with the textbook signs it does
//! not (see the crate's tests). On vector-space parts the bracket is zero and the scheme is the
//! classical RK4. [`State::normalize`] is called once per step, never per stage.
//!
//! [`Integrator::step_held`] steps a plant under a held command (the sampled-data loop's zero-order
//! hold) with the plant's derivative inlined into every stage. Neither method allocates: stages
//! are `Clone`s of fixed-size values.

use core::convert::Infallible;

use aerobat_core::{Plant, State, Tangent, Wrench};

/// What the RKMK4 stages evaluate: `dx/dt = f(t, x)`. A closure is one ([`Closure`]); so is a
/// plant under a held command ([`Held`]), whose evaluation is inlined into every stage (the
/// compiler inlines a closure called from four stages only when its body is tiny, and a plant
/// derivative with its drag, hook and mixer branches is not).
pub(crate) trait VectorField<S: State> {
    type Error;
    fn eval(&mut self, t: f64, x: &S) -> Result<S::Tangent, Self::Error>;
}

/// A closure as a [`VectorField`].
pub(crate) struct Closure<F>(pub(crate) F);

impl<S: State, E, F: FnMut(f64, &S) -> Result<S::Tangent, E>> VectorField<S> for Closure<F> {
    type Error = E;
    #[inline(always)]
    fn eval(&mut self, t: f64, x: &S) -> Result<S::Tangent, E> {
        (self.0)(t, x)
    }
}

/// A plant under a held wrench command, as a [`VectorField`] (never fails): its
/// [`Plant::derivative`].
pub(crate) struct Held<'a, P> {
    pub(crate) plant: &'a P,
    pub(crate) wrench: &'a Wrench,
}

impl<P: Plant> VectorField<P::State> for Held<'_, P> {
    type Error = Infallible;
    #[inline(always)]
    fn eval(&mut self, t: f64, x: &P::State) -> Result<<P::State as State>::Tangent, Infallible> {
        Ok(self.plant.derivative(t, x, self.wrench))
    }
}

/// The integration method of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Integrator {
    /// RKMK4: fourth order, on the group (see the module documentation).
    #[default]
    Rk4,
    /// Explicit Euler `x ⊕ h·f(t, x)`: first order, on the group.
    Euler,
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Integrator {
    /// `"rk4"` or `"euler"`.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match <String as serde::Deserialize>::deserialize(d)?.as_str() {
            "rk4" => Ok(Self::Rk4),
            "euler" => Ok(Self::Euler),
            other => Err(serde::de::Error::custom(format!(
                "must be \"rk4\" or \"euler\", got \"{other}\""
            ))),
        }
    }
}

impl Integrator {
    /// The order of the global error.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_sim::Integrator::Rk4.order(), 4);
    /// ```
    #[must_use]
    pub fn order(self) -> u32 {
        match self {
            Self::Rk4 => 4,
            Self::Euler => 1,
        }
    }

    /// One step of length `h` from `(t, x)` of `dx/dt = f(t, x)`; an error of `f` aborts the step.
    ///
    /// # Example
    /// ```
    /// use aerobat_sim::Integrator;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector1;
    /// // dx/dt = x from x = 1: Euler gives 1 + h.
    /// let f = |_t: f64, x: &Vector1<f64>| Ok::<_, ()>(*x);
    /// let x1 = Integrator::Euler.step(&Vector1::new(1.0), 0.0, 0.1, f)?;
    /// assert_relative_eq!(x1[0], 1.1);
    /// # Ok::<(), ()>(())
    /// ```
    pub fn step<S: State, E>(
        self,
        x: &S,
        t: f64,
        h: f64,
        mut f: impl FnMut(f64, &S) -> Result<S::Tangent, E>,
    ) -> Result<S, E> {
        let k1 = f(t, x)?;
        self.step_with_first_stage(x, t, h, k1, f)
    }

    /// Like [`Integrator::step`] with the first stage `k1 = f(t, x)` already evaluated (the
    /// simulator reuses the evaluation it records in the trace).
    ///
    /// # Example
    /// ```
    /// use aerobat_sim::Integrator;
    /// use approx::assert_relative_eq;
    /// use nalgebra::Vector1;
    /// let f = |_t: f64, x: &Vector1<f64>| Ok::<_, ()>(*x);
    /// let x0 = Vector1::new(1.0);
    /// let x1 = Integrator::Rk4.step_with_first_stage(&x0, 0.0, 0.1, x0, f)?;
    /// assert_relative_eq!(x1[0], 0.1_f64.exp(), epsilon = 1e-7);
    /// # Ok::<(), ()>(())
    /// ```
    pub fn step_with_first_stage<S: State, E>(
        self,
        x: &S,
        t: f64,
        h: f64,
        k1: S::Tangent,
        f: impl FnMut(f64, &S) -> Result<S::Tangent, E>,
    ) -> Result<S, E> {
        match self {
            Self::Rk4 => rkmk4_with_first_stage(x, t, h, k1, &mut Closure(f), 1.0),
            Self::Euler => {
                let mut x1 = x.retract(&k1, h);
                x1.normalize();
                Ok(x1)
            }
        }
    }
}

impl Integrator {
    /// One step of `plant` from `(t, x)` under the command `wrench_cmd` held over the step (a
    /// sampled-data loop's zero-order hold): the same numbers as
    /// `self.step(x, t, h, |t, x| Ok(plant.derivative(t, x, wrench_cmd)))`, with the plant
    /// derivative inlined into every stage. The result is not checked: a non-finite
    /// derivative gives a non-finite state.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::{Plant, RigidBodyState, Wrench};
    /// use aerobat_plant::Quadrotor;
    /// use aerobat_sim::Integrator;
    /// use nalgebra::Vector3;
    /// let plant = Quadrotor::reference();
    /// let x0 = RigidBodyState::at_rest(Vector3::zeros());
    /// let climb = Wrench::thrust_only(10.0);
    /// let x1 = Integrator::Rk4.step_held(&plant, &x0, 0.0, 1e-3, &climb);
    /// let closure = Integrator::Rk4.step(&x0, 0.0, 1e-3, |t, x| {
    ///     Ok::<_, ()>(plant.derivative(t, x, &climb))
    /// })?;
    /// assert_eq!(x1, closure);
    /// # Ok::<(), ()>(())
    /// ```
    #[inline]
    pub fn step_held<P: Plant>(
        self,
        plant: &P,
        x: &P::State,
        t: f64,
        h: f64,
        wrench_cmd: &Wrench,
    ) -> P::State {
        let wrench = wrench_cmd;
        self.step_field(x, t, h, &mut Held { plant, wrench })
    }

    /// One step of an infallible vector field.
    #[inline(always)]
    fn step_field<S: State, V: VectorField<S, Error = Infallible>>(
        self,
        x: &S,
        t: f64,
        h: f64,
        field: &mut V,
    ) -> S {
        let Ok(k1) = field.eval(t, x);
        let Ok(x1) = match self {
            Self::Rk4 => rkmk4_inlined(x, t, h, k1, field, 1.0),
            Self::Euler => {
                let mut x1 = x.retract(&k1, h);
                x1.normalize();
                Ok(x1)
            }
        };
        x1
    }
}

/// One RKMK4 step of length `h` from `(t, x)` of `dx/dt = f(t, x)` (module documentation);
/// an error of `f` at any stage aborts the step.
///
/// # Example
/// ```
/// use aerobat_core::{RigidBodyState, RigidBodyTangent};
/// use aerobat_sim::rk4_step;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// // Spinning at a constant body rate: R(t) = exp(t·ω), which RKMK4 reproduces exactly.
/// let omega = Vector3::new(0.3, -1.0, 2.0);
/// let x0 = RigidBodyState { omega_body: omega, ..RigidBodyState::at_rest(Vector3::zeros()) };
/// let f = |_t: f64, x: &RigidBodyState| {
///     Ok::<_, ()>(RigidBodyTangent {
///         velocity_world: x.velocity_world,
///         acceleration_world: Vector3::zeros(),
///         omega_body: x.omega_body,
///         angular_acceleration_body: Vector3::zeros(),
///     })
/// };
/// let x1 = rk4_step(&x0, 0.0, 0.5, f)?;
/// assert_relative_eq!(x1.world_from_body, aerobat_so3::exp(&(omega * 0.5)), epsilon = 1e-14);
/// # Ok::<(), ()>(())
/// ```
pub fn rk4_step<S: State, E>(
    x: &S,
    t: f64,
    h: f64,
    f: impl FnMut(f64, &S) -> Result<S::Tangent, E>,
) -> Result<S, E> {
    Integrator::Rk4.step(x, t, h, f)
}

/// One explicit Euler step `x ⊕ h·f(t, x)` (normalized).
///
/// # Example
/// ```
/// use aerobat_sim::euler_step;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector2;
/// let f = |_t: f64, x: &Vector2<f64>| Ok::<_, ()>(Vector2::new(x[1], -x[0]));
/// let x1 = euler_step(&Vector2::new(1.0, 0.0), 0.0, 0.1, f)?;
/// assert_relative_eq!(x1, Vector2::new(1.0, -0.1));
/// # Ok::<(), ()>(())
/// ```
pub fn euler_step<S: State, E>(
    x: &S,
    t: f64,
    h: f64,
    f: impl FnMut(f64, &S) -> Result<S::Tangent, E>,
) -> Result<S, E> {
    Integrator::Euler.step(x, t, h, f)
}

/// RKMK4 from a given first stage; `commutator_sign` is +1 for our right-trivialized
/// convention (−1 gives the textbook signs, 0 drops the commutators; both only for the tests
/// that show why the sign matters).
pub(crate) fn rkmk4_with_first_stage<S: State, V: VectorField<S>>(
    x: &S,
    t: f64,
    h: f64,
    k1: S::Tangent,
    f: &mut V,
    commutator_sign: f64,
) -> Result<S, V::Error> {
    rkmk4_inlined(x, t, h, k1, f, commutator_sign)
}

/// [`rkmk4_with_first_stage`] inlined into its caller: for the held-command step, whose stages
/// are small, so that the state is not returned through memory and copied. Not for closure
/// fields that carry a control law, whose stages are large: inlining them there makes the
/// continuous-time step slower (docs/performance.md).
#[inline(always)]
fn rkmk4_inlined<S: State, V: VectorField<S>>(
    x: &S,
    t: f64,
    h: f64,
    k1: S::Tangent,
    f: &mut V,
    commutator_sign: f64,
) -> Result<S, V::Error> {
    let half = 0.5 * h;
    let x2 = x.retract(&k1, half);
    let k2 = f.eval(t + half, &x2)?;

    let mut u3 = k2.clone();
    u3.scale(half);
    u3.add_scaled(commutator_sign * h * h / 8.0, &k1.bracket(&k2));
    let x3 = x.retract(&u3, 1.0);
    let k3 = f.eval(t + half, &x3)?;

    let x4 = x.retract(&k3, h);
    let k4 = f.eval(t + h, &x4)?;

    let sixth = h / 6.0;
    let mut u = k1.clone();
    u.scale(sixth);
    u.add_scaled(2.0 * sixth, &k2);
    u.add_scaled(2.0 * sixth, &k3);
    u.add_scaled(sixth, &k4);
    u.add_scaled(commutator_sign * h * h / 12.0, &k1.bracket(&k4));
    let mut x1 = x.retract(&u, 1.0);
    x1.normalize();
    Ok(x1)
}
