//! Crate-level tests of the two laws that need only the law (no integrator): singular sets,
//! no-NaN sweeps, invariance, diagnostics, reference orders and the controller-state plumbing
//! in `robustness`, on the shared fixtures of `aerobat-testkit`. The closed-loop claims (the
//! simulated error is the designed linear ODE) are tested end to end, with the real plant and
//! simulator, in the `aerobat-tests` crate (`tests/tests/exactness.rs`).

mod robustness;
