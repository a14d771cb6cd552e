//! Floating-point operations per evaluation, counted, not estimated: the moving-frame laws are
//! generic over their scalar ([`Real`]), so they run here on `Counted`, an `f64` that counts
//! every arithmetic operation and every call of a math function it takes part in (the same
//! generic code the `f64` and `f32` laws are compiled from, so the count is theirs, operation
//! for operation). Printed for docs/embedded.md and pinned by the test (a change that adds or
//! removes work changes the count and must update the documented numbers):
//!
//! ```sh
//! cargo test -p aerobat-control --test flops -- --nocapture
//! ```
//!
//! What is not in the count: conversions, copies and comparisons (branches on thresholds and
//! signs), and what happens inside the math functions (a libm `atan` is ≈ 20–40 operations; it is
//! counted as one call).

// `SimdValue`, which nalgebra's scalar arithmetic requires, declares two unsafe methods; their
// bodies here are safe (a scalar has one lane).
#![allow(unsafe_code)]

use std::cell::Cell;
use std::fmt;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use aerobat_control::{
    Controller, DynamicFeedbackOf, DynamicGains, Estimator, EstimatorKind,
    IntegralDynamicFeedbackOf, IntegralDynamicGains, IntegralQuasiStaticFeedbackOf,
    IntegralQuasiStaticGains, Pole, QuasiStaticFeedbackOf, QuasiStaticGains, Real, ReferenceSample,
    RigidBodyParams, RigidBodyState,
};
use aerobat_flat::{FlatReference, Heading, PaperCycloid};
use aerobat_so3::rot_z;
use nalgebra::Vector3;

/// The operations counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Counts {
    add: u64,
    mul: u64,
    div: u64,
    neg: u64,
    sqrt: u64,
    /// atan, atan2, sin_cos.
    transcendental: u64,
    /// The v·0 of the branch-free finiteness checks.
    finite_check: u64,
}

impl Counts {
    /// Additions, subtractions, multiplications, divisions and square roots.
    fn flops(&self) -> u64 {
        self.add + self.mul + self.div + self.sqrt
    }
}

thread_local! {
    static COUNTS: Cell<Counts> = const { Cell::new(Counts { add: 0, mul: 0, div: 0, neg: 0, sqrt: 0, transcendental: 0, finite_check: 0 }) };
}

fn count(f: impl FnOnce(&mut Counts)) {
    COUNTS.with(|c| {
        let mut v = c.get();
        f(&mut v);
        c.set(v);
    });
}

/// The counts of what `f` does.
fn counted<R>(f: impl FnOnce() -> R) -> (R, Counts) {
    COUNTS.with(|c| c.set(Counts::default()));
    let r = f();
    (r, COUNTS.with(Cell::get))
}

/// An `f64` that counts the operations it takes part in.
#[derive(Clone, Copy, PartialEq, PartialOrd, Default)]
struct Counted(f64);

impl fmt::Debug for Counted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl fmt::Display for Counted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $assign:ident, $assign_method:ident, $op:tt, $field:ident) => {
        impl $trait for Counted {
            type Output = Self;
            // The `+=` is the counter's, not the operation's.
            #[allow(clippy::suspicious_arithmetic_impl)]
            fn $method(self, other: Self) -> Self {
                count(|c| c.$field += 1);
                Self(self.0 $op other.0)
            }
        }
        impl $assign for Counted {
            fn $assign_method(&mut self, other: Self) {
                *self = $trait::$method(*self, other);
            }
        }
    };
}

binary!(Add, add, AddAssign, add_assign, +, add);
binary!(Sub, sub, SubAssign, sub_assign, -, add);
binary!(Mul, mul, MulAssign, mul_assign, *, mul);
binary!(Div, div, DivAssign, div_assign, /, div);
binary!(Rem, rem, RemAssign, rem_assign, %, div);

impl Neg for Counted {
    type Output = Self;
    fn neg(self) -> Self {
        count(|c| c.neg += 1);
        Self(-self.0)
    }
}

impl num_traits::Zero for Counted {
    fn zero() -> Self {
        Self(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

impl num_traits::One for Counted {
    fn one() -> Self {
        Self(1.0)
    }
}

impl num_traits::Num for Counted {
    type FromStrRadixErr = <f64 as num_traits::Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Self)
    }
}

impl simba::simd::SimdValue for Counted {
    const LANES: usize = 1;
    type Element = Self;
    type SimdBool = bool;
    fn splat(val: Self) -> Self {
        val
    }
    fn extract(&self, _: usize) -> Self {
        *self
    }
    unsafe fn extract_unchecked(&self, _: usize) -> Self {
        *self
    }
    fn replace(&mut self, _: usize, val: Self) {
        *self = val;
    }
    unsafe fn replace_unchecked(&mut self, _: usize, val: Self) {
        *self = val;
    }
    fn select(self, cond: bool, other: Self) -> Self {
        if cond { self } else { other }
    }
}

impl simba::scalar::Field for Counted {}

impl Real for Counted {
    fn from_f64(value: f64) -> Self {
        Self(value)
    }
    fn to_f64(self) -> f64 {
        self.0
    }
    fn sqrt(self) -> Self {
        count(|c| c.sqrt += 1);
        Self(self.0.sqrt())
    }
    fn abs(self) -> Self {
        Self(self.0.abs())
    }
    fn atan(self) -> Self {
        count(|c| c.transcendental += 1);
        Self(libm::atan(self.0))
    }
    fn atan2(self, x: Self) -> Self {
        count(|c| c.transcendental += 1);
        Self(self.0.atan2(x.0))
    }
    fn atan2_libm(self, x: Self) -> Self {
        count(|c| c.transcendental += 1);
        Self(libm::atan2(self.0, x.0))
    }
    fn sin_cos(self) -> (Self, Self) {
        count(|c| c.transcendental += 1);
        let (s, c) = self.0.sin_cos();
        (Self(s), Self(c))
    }
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
    fn non_finite_bits(self) -> u64 {
        count(|c| c.finite_check += 1);
        (self.0 * 0.0).to_bits()
    }
}

fn params() -> RigidBodyParams {
    RigidBodyParams::diagonal(0.8, [5e-3, 5e-3, 9e-3]).expect("valid vehicle")
}

/// A state off the paper's reference at t = 2 s: every term of the laws is non-trivial.
fn case() -> (RigidBodyState, ReferenceSample) {
    let reference = FlatReference::new(
        PaperCycloid::default(),
        Heading::Velocity,
        aerobat_core::standard_gravity(),
    )
    .expect("the paper's reference plans");
    let r = aerobat_core::Reference::sample(&reference, 2.0).expect("defined at 2 s");
    let twist = rot_z(0.4);
    let x = RigidBodyState::new(
        r.position() + Vector3::new(0.3, -0.2, 0.1),
        r.velocity() + Vector3::new(0.1, 0.05, -0.02),
        r.world_from_reference * twist,
        twist.inverse() * r.omega_reference() + Vector3::new(0.05, -0.1, 0.2),
    );
    (x, r)
}

/// The counts of one evaluation of `law`, checking that it is the `f64` law's result.
fn evaluation<C, D>(law: &C, double: &D) -> Counts
where
    C: Controller<Counted>,
    D: Controller,
{
    let (x, r) = case();
    let (xc, rc) = (x.cast::<Counted>(), r.cast::<Counted>());
    let z = law.initial_state(Counted(r.t), &xc, &rc);
    let (out, counts) = counted(|| law.evaluate(Counted(r.t), &xc, &z, &rc));
    let out = out.expect("regular configuration");
    let z64 = double.initial_state(r.t, &x, &r);
    let expected = double
        .evaluate(r.t, &x, &z64, &r)
        .expect("regular configuration");
    assert_eq!(
        out.wrench.thrust.0, expected.wrench.thrust,
        "the same arithmetic"
    );
    assert_eq!(
        out.wrench.torque_body.map(|v| v.0),
        expected.wrench.torque_body,
        "the same arithmetic"
    );
    counts
}

fn report(label: &str, c: &Counts) {
    println!(
        "{label}: {} flops ({} add/sub, {} mul, {} div, {} sqrt), {} transcendental calls, {} negations, {} finiteness products",
        c.flops(),
        c.add,
        c.mul,
        c.div,
        c.sqrt,
        c.transcendental,
        c.neg,
        c.finite_check
    );
}

#[test]
fn operations_per_evaluation_of_each_moving_frame_law() {
    let poles4 = [Pole::Real(-1.5); 4];
    let poles2 = [Pole::Real(-1.5); 2];
    let dynamic_gains = DynamicGains::from_poles(&poles4, &poles2).expect("stable");
    let quasi_static_gains =
        QuasiStaticGains::from_poles(&poles2, &poles4, &poles2).expect("stable");
    let poles5 = [Pole::Real(-1.5); 5];
    let poles3 = [Pole::Real(-1.5); 3];
    let integral_dynamic_gains =
        IntegralDynamicGains::from_poles(&poles5, &poles3).expect("stable");
    let integral_quasi_static_gains =
        IntegralQuasiStaticGains::from_poles(&poles3, &poles5, &poles3).expect("stable");
    let estimator = Estimator::with_default_poles(EstimatorKind::Both);

    let dynamic = evaluation(
        &DynamicFeedbackOf::<Counted>::new(params(), dynamic_gains),
        &DynamicFeedbackOf::<f64>::new(params(), dynamic_gains),
    );
    let quasi_static = evaluation(
        &QuasiStaticFeedbackOf::<Counted>::new(params(), quasi_static_gains),
        &QuasiStaticFeedbackOf::<f64>::new(params(), quasi_static_gains),
    );
    let integral_dynamic = evaluation(
        &IntegralDynamicFeedbackOf::<Counted>::new(params(), integral_dynamic_gains)
            .with_estimator(estimator),
        &IntegralDynamicFeedbackOf::<f64>::new(params(), integral_dynamic_gains)
            .with_estimator(estimator),
    );
    let integral_quasi_static = evaluation(
        &IntegralQuasiStaticFeedbackOf::<Counted>::new(params(), integral_quasi_static_gains)
            .with_estimator(estimator),
        &IntegralQuasiStaticFeedbackOf::<f64>::new(params(), integral_quasi_static_gains)
            .with_estimator(estimator),
    );
    report("dynamic", &dynamic);
    report("quasi-static", &quasi_static);
    report("dynamic + integral + estimator", &integral_dynamic);
    report(
        "quasi-static + integral + estimator",
        &integral_quasi_static,
    );

    // Every evaluation takes δ (one atan) and the tilt angle (one atan2 and one sqrt) and
    // divides by ξ₁ and by 1 + D_zᶻ at least.
    for c in [
        &dynamic,
        &quasi_static,
        &integral_dynamic,
        &integral_quasi_static,
    ] {
        assert_eq!(c.transcendental, 2, "{c:?}");
        assert!(c.div >= 2 && c.sqrt == 1, "{c:?}");
    }
    // The counts docs/embedded.md quotes (a change of the laws' work changes them: update both).
    assert_eq!(
        [
            dynamic,
            quasi_static,
            integral_dynamic,
            integral_quasi_static
        ]
        .map(|c| c.flops()),
        [401, 791, 450, 842]
    );
    // The quasi-static law solves more (the transport of the error jet), and the options add
    // to each law.
    assert!(quasi_static.flops() > dynamic.flops());
    assert!(integral_dynamic.flops() > dynamic.flops());
    assert!(integral_quasi_static.flops() > quasi_static.flops());
}
