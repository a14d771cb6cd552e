//! Crate-level tests of the two laws: the closed-loop exactness test (c) in `closed_loop`,
//! singular sets, no-NaN sweeps, invariance and the controller-state plumbing in `robustness`,
//! on test-local building blocks in `support`.

mod closed_loop;
mod robustness;
pub(crate) mod support;
