//! Test fixtures shared by the unit tests of the library crates (aerobat-control's laws) and the
//! end-to-end tests of `aerobat-tests`, so that each exists once: a closed-form reference with
//! every derivative whose attitude need not be the flat one of its position
//! ([`SyntheticReference`], a [`Reference`](aerobat_core::Reference)), seeded random vectors
//! and references ([`random_vector`], [`random_reference`]), central finite differences
//! ([`fd_weights`], [`fd_derivative`], [`stencil`]) and the transport matrices
//! M_k = R_Rᵀ R_R⁽ᵏ⁾ written out ([`transport_matrices`]). Everything here is written
//! independently of the laws, which the tests check against it. It depends on aerobat-core and
//! aerobat-so3 only, so a library crate can take it as a dev-dependency without a cycle.

mod finite_difference;
mod random;
mod synthetic;
mod transport;

#[cfg(test)]
mod tests;

pub use finite_difference::{fd_derivative, fd_weights, stencil};
pub use random::{
    TestRng, decade, horizontal_axis, random_reference, random_sign, random_vector, seeded,
};
pub use synthetic::SyntheticReference;
pub use transport::transport_matrices;
