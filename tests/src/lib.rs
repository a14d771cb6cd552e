//! Shared helpers of the end-to-end tests, one home each: the closed-form solutions of the
//! designed linear error ODEs (`linear`) and the laws' designed errors from the initial state
//! (`designed`), the one exactness check that holds a simulated error to integrator precision
//! (`exactness`), the scenarios and initial errors the tests fly and the one way they fly them —
//! the real plant under the real simulator (`scenarios`), and a closed-form vertical loop
//! (`loop_reference`). The closed-form synthetic reference and the seeded generators are
//! `aerobat-testkit`'s, shared with the library crates' unit tests. Two wrappers fly a law
//! differently: in `f32` on the `f64` plant (`single`) and through its rate-loop output and a
//! first-order inner rate loop (`rate_loop`).

mod designed;
mod exactness;
mod linear;
mod loop_reference;
mod scenarios;

pub mod rate_loop;
pub mod single;

pub use designed::{
    designed_dynamic_error, designed_quasi_static_error, designed_quasi_static_integral_error,
    designed_twist, dynamic_initial_jet, quasi_static_initial_jet, twist_initial,
};
pub use exactness::{
    EXACTNESS_BOUND, EXACTNESS_STEPS, ROUNDING_FLOOR, assert_integrator_precision, check_exactness,
};
pub use linear::{designed_error, linear_ode_solution};
pub use loop_reference::LoopReference;
pub use scenarios::{
    InitialError, Scenario, fly, ideal_plant, loop_scenario, min_snap_scenario,
    paper_dynamic_gains, paper_quasi_static_gains, paper_scenario, reference_params,
};
