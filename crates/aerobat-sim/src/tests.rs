//! Unit tests of aerobat-sim, on test-only systems (this crate depends on no plant, controller
//! or planner crate): integrator order and group invariants, the continuous and sampled-data
//! closed loops, failure handling with partial traces, trace CSV round trips, metrics against
//! closed forms, and campaign determinism and statistics.

mod alloc;
mod campaign;
mod closed_loop;
mod failures;
mod integrator;
mod metrics;
mod sampled;
mod systems;
mod trace;

/// The slope log2(e(h)/e(h/2)) of each successive pair of errors.
fn slopes(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}
