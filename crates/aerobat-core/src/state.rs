//! The integration seam: a [`State`] lives on a manifold (here products of vector spaces and
//! SO(3)) and is advanced by `x ⊕ h·dx`; its [`Tangent`] is a vector space with a Lie bracket,
//! which a Lie-group Runge–Kutta method (RKMK) needs for its commutator corrections.
//! Implemented for `()`, nalgebra fixed-size vectors and tuples of states. Both traits are
//! generic over the scalar of the step `h` ([`Real`], default `f64`: what the simulator
//! integrates; a law in `f32` advances its own state in `f32`).

use core::fmt::Debug;

use aerobat_so3::Real;
use nalgebra::SVector;

/// A tangent vector of a [`State`]: a vector space with a Lie bracket.
///
/// For vector-space states the bracket is zero; for a rotation advanced on the right,
/// `R ⊕ h·θ = R·exp(h·hat θ)`, it is the cross product of the body increments.
pub trait Tangent<T: Real = f64>: Clone + Debug {
    /// `self ← a·self`.
    fn scale(&mut self, a: T);
    /// `self ← self + a·other`.
    fn add_scaled(&mut self, a: T, other: &Self);
    /// The Lie bracket `[self, other]` of the tangent algebra.
    #[must_use]
    fn bracket(&self, other: &Self) -> Self;
    /// `true` when every component is finite.
    fn is_finite(&self) -> bool;
}

/// A value an explicit integrator can advance on its manifold: `x ⊕ h·dx`.
pub trait State<T: Real = f64>: Clone + Debug {
    /// The tangent (increment) type.
    type Tangent: Tangent<T>;
    /// `x ⊕ h·dx`.
    #[must_use]
    fn retract(&self, dx: &Self::Tangent, h: T) -> Self;
    /// `true` when every component is finite.
    fn is_finite(&self) -> bool;
    /// Removes rounding drift off the manifold (e.g. re-orthonormalizes a rotation). Integrators
    /// call it once per step; it must not change a state that is on the manifold beyond rounding.
    fn normalize(&mut self) {}
}

impl<T: Real> Tangent<T> for () {
    fn scale(&mut self, _: T) {}
    fn add_scaled(&mut self, _: T, _: &Self) {}
    fn bracket(&self, _: &Self) -> Self {}
    fn is_finite(&self) -> bool {
        true
    }
}

impl<T: Real> State<T> for () {
    type Tangent = ();
    fn retract(&self, _: &(), _: T) -> Self {}
    fn is_finite(&self) -> bool {
        true
    }
}

impl<T: Real, const N: usize> Tangent<T> for SVector<T, N> {
    #[inline]
    fn scale(&mut self, a: T) {
        *self *= a;
    }
    #[inline]
    fn add_scaled(&mut self, a: T, other: &Self) {
        self.axpy(a, other, T::one());
    }
    #[inline]
    fn bracket(&self, _: &Self) -> Self {
        Self::zeros()
    }
    #[inline]
    fn is_finite(&self) -> bool {
        crate::FiniteCheck::new().vector(self).all_finite()
    }
}

impl<T: Real, const N: usize> State<T> for SVector<T, N> {
    type Tangent = SVector<T, N>;
    #[inline]
    fn retract(&self, dx: &Self::Tangent, h: T) -> Self {
        self + dx * h
    }
    #[inline]
    fn is_finite(&self) -> bool {
        crate::FiniteCheck::new().vector(self).all_finite()
    }
}

macro_rules! tuple_impls {
    ($($name:ident : $idx:tt),+) => {
        impl<T: Real, $($name: Tangent<T>),+> Tangent<T> for ($($name,)+) {
            #[inline]
            fn scale(&mut self, a: T) {
                $(self.$idx.scale(a);)+
            }
            #[inline]
            fn add_scaled(&mut self, a: T, other: &Self) {
                $(self.$idx.add_scaled(a, &other.$idx);)+
            }
            #[inline]
            fn bracket(&self, other: &Self) -> Self {
                ($(self.$idx.bracket(&other.$idx),)+)
            }
            #[inline]
            fn is_finite(&self) -> bool {
                true $(&& self.$idx.is_finite())+
            }
        }

        impl<T: Real, $($name: State<T>),+> State<T> for ($($name,)+) {
            type Tangent = ($(<$name as State<T>>::Tangent,)+);
            #[inline]
            fn retract(&self, dx: &Self::Tangent, h: T) -> Self {
                ($(self.$idx.retract(&dx.$idx, h),)+)
            }
            #[inline]
            fn is_finite(&self) -> bool {
                true $(&& self.$idx.is_finite())+
            }
            #[inline]
            fn normalize(&mut self) {
                $(self.$idx.normalize();)+
            }
        }
    };
}

tuple_impls!(A: 0, B: 1);
tuple_impls!(A: 0, B: 1, C: 2);
tuple_impls!(A: 0, B: 1, C: 2, D: 3);
