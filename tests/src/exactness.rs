//! The one check of the headline claim: a simulated error equals its designed linear ODE to
//! integrator precision. A run's maximum deviation from the closed-form solution must be at
//! most [`EXACTNESS_BOUND`] at dt = 1e-3 and must shrink by RK4's ≈ 16 (a ratio in [10, 22])
//! when dt halves — unless the deviation is rounding at both steps: at most 1e-9 at dt = 1e-3
//! and at most the problem's rounding floor at dt/2 ([`ROUNDING_FLOOR`], 1e-12, unless a
//! scenario's magnitudes make rounding larger, which its test states). Both halves are needed:
//! the bound alone would pass a small constant bias, the ratio proves the deviation is
//! truncation and nothing else.

/// The two time steps of every exactness check, s: the bound holds at the first, the ratio is
/// taken against the second (half of it).
pub const EXACTNESS_STEPS: [f64; 2] = [1e-3, 5e-4];

/// The largest deviation from the designed ODE allowed at dt = 1e-3 (m for positions, rad for
/// angles).
pub const EXACTNESS_BOUND: f64 = 1e-7;

/// The rounding floor at dt/2 of a problem of unit magnitudes (m, rad, over seconds): below it
/// (and below 1e-9 at dt) a deviation is rounding, whose ratio means nothing.
pub const ROUNDING_FLOOR: f64 = 1e-12;

/// At dt = 1e-3 a deviation above this is never rounding.
const COARSE_ROUNDING_FLOOR: f64 = 1e-9;

/// The range of deviation(dt) / deviation(dt/2) that RK4 truncation gives (2⁴ = 16).
const ORDER_RATIO: core::ops::RangeInclusive<f64> = 10.0..=22.0;

/// Asserts that `coarse` (the maximum deviation at dt = 1e-3) and `fine` (at dt = 5e-4) are RK4
/// truncation: `coarse` ≤ [`EXACTNESS_BOUND`], and `coarse / fine` in [10, 22] unless
/// `coarse` ≤ 1e-9 and `fine` ≤ `rounding_floor` (both rounding). Prints the numbers
/// (`-- --nocapture`).
///
/// # Example
/// ```
/// use aerobat_tests::{ROUNDING_FLOOR, assert_integrator_precision};
/// // Truncation: 16× smaller at dt/2.
/// assert_integrator_precision("example", 3.2e-8, 2e-9, ROUNDING_FLOOR);
/// // Rounding: nothing to halve.
/// assert_integrator_precision("example", 2e-13, 3e-13, ROUNDING_FLOOR);
/// ```
///
/// A constant bias is not truncation:
/// ```should_panic
/// aerobat_tests::assert_integrator_precision("biased", 5e-8, 5e-8, aerobat_tests::ROUNDING_FLOOR);
/// ```
pub fn assert_integrator_precision(label: &str, coarse: f64, fine: f64, rounding_floor: f64) {
    let ratio = coarse / fine;
    println!(
        "{label}: max deviation {coarse:.3e} at dt = {:e}, {fine:.3e} at dt = {:e}, ratio {ratio:.1}",
        EXACTNESS_STEPS[0], EXACTNESS_STEPS[1]
    );
    assert!(
        coarse <= EXACTNESS_BOUND,
        "{label}: deviation {coarse:e} > {EXACTNESS_BOUND:e} at dt = {:e}",
        EXACTNESS_STEPS[0]
    );
    if coarse > COARSE_ROUNDING_FLOOR || fine > rounding_floor {
        assert!(
            ORDER_RATIO.contains(&ratio),
            "{label}: halving dt divided the deviation by {ratio:.2}, not ≈ 16 (RK4 truncation): \
             {coarse:e} -> {fine:e}"
        );
    }
}

/// Runs `deviation` (the maximum deviation of each named quantity from its designed ODE over
/// a run at the given dt) at both [`EXACTNESS_STEPS`] and applies
/// [`assert_integrator_precision`] with `rounding_floor` to each quantity.
///
/// # Example
/// ```
/// use aerobat_tests::{ROUNDING_FLOOR, check_exactness};
/// // A quantity whose deviation is pure 4th-order truncation.
/// check_exactness("example", ["position"], ROUNDING_FLOOR, |dt| [1e-7 * (dt / 1e-3).powi(4)]);
/// ```
pub fn check_exactness<const N: usize>(
    label: &str,
    quantities: [&str; N],
    rounding_floor: f64,
    deviation: impl Fn(f64) -> [f64; N],
) {
    let coarse = deviation(EXACTNESS_STEPS[0]);
    let fine = deviation(EXACTNESS_STEPS[1]);
    for (i, quantity) in quantities.iter().enumerate() {
        assert_integrator_precision(
            &format!("{label} {quantity}"),
            coarse[i],
            fine[i],
            rounding_floor,
        );
    }
}
