//! Closed-form solutions of monic linear ODEs (the designed error dynamics) through the
//! exponential of the companion matrix.

use nalgebra::{SMatrix, SVector};

/// The solution x(t) of the monic linear ODE x⁽ⁿ⁾ + cₙ₋₁ x⁽ⁿ⁻¹⁾ + … + c₀ x = 0 (`coefficients` =
/// c₀ … cₙ₋₁) with initial derivatives `initial` = (x, ẋ, …, x⁽ⁿ⁻¹⁾)(0), evaluated at `t`
/// through the exponential of the companion matrix (scaling and squaring of a degree-20 Taylor
/// series, ≈ 1e-14 relative); returns (x, ẋ, …, x⁽ⁿ⁻¹⁾)(t).
///
/// # Example
/// ```
/// use aerobat_tests::linear_ode_solution;
/// // ẍ + 3ẋ + 2x = 0, x(0) = 1, ẋ(0) = 0  →  x = 2e^{−t} − e^{−2t}
/// let x = linear_ode_solution::<2>(&[2.0, 3.0], &[1.0, 0.0], 0.7);
/// let exact = 2.0 * (-0.7f64).exp() - (-1.4f64).exp();
/// assert!((x[0] - exact).abs() < 1e-14);
/// ```
#[must_use]
pub fn linear_ode_solution<const N: usize>(
    coefficients: &[f64; N],
    initial: &[f64; N],
    t: f64,
) -> [f64; N] {
    let mut a = SMatrix::<f64, N, N>::zeros();
    for i in 0..N - 1 {
        a[(i, i + 1)] = 1.0;
    }
    for j in 0..N {
        a[(N - 1, j)] = -coefficients[j];
    }
    let x0 = SVector::<f64, N>::from_column_slice(initial);
    let x = matrix_exp(&(a * t)) * x0;
    let mut out = [0.0; N];
    out.copy_from_slice(x.as_slice());
    out
}

/// exp(M) by scaling and squaring: M/2ˢ has norm ≤ 1/4, its Taylor series to degree 20 is exact
/// to rounding, and s squarings undo the scaling.
fn matrix_exp<const N: usize>(m: &SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    let norm = m.abs().row_sum().max();
    let squarings = if norm > 0.25 {
        (norm / 0.25).log2().ceil() as i32
    } else {
        0
    };
    let scaled = m / 2f64.powi(squarings);
    let mut term = SMatrix::<f64, N, N>::identity();
    let mut sum = term;
    for k in 1..=20 {
        term = term * scaled / f64::from(k);
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// x(t) of a designed error ODE given as its coefficients, lowest first (any order 2…5), from
/// `initial` = (x, ẋ, …)(0); for an ODE with the integral of the error as its lowest state
/// (one coefficient more than `initial` has entries) the integral starts at 0 and the returned
/// value is the error itself, not its integral.
///
/// # Example
/// ```
/// use aerobat_tests::designed_error;
/// // (s + 1)³ with ∫x as the lowest state: ẍ + 3ẋ + 3x + ∫x = 0 from x(0) = 1, ẋ(0) = 0.
/// let x = designed_error(&[1.0, 3.0, 3.0], &[1.0, 0.0], 0.0);
/// assert_eq!(x, 1.0);
/// ```
#[must_use]
pub fn designed_error(coefficients: &[f64], initial: &[f64], t: f64) -> f64 {
    let with_integral = coefficients.len() == initial.len() + 1;
    let mut start = [0.0; 6];
    let offset = usize::from(with_integral);
    start[offset..offset + initial.len()].copy_from_slice(initial);
    let n = coefficients.len();
    let pick = |x: &[f64]| x[offset];
    match n {
        2 => pick(&linear_ode_solution::<2>(
            &[coefficients[0], coefficients[1]],
            &[start[0], start[1]],
            t,
        )),
        3 => pick(&linear_ode_solution::<3>(
            &core::array::from_fn(|i| coefficients[i]),
            &core::array::from_fn(|i| start[i]),
            t,
        )),
        4 => pick(&linear_ode_solution::<4>(
            &core::array::from_fn(|i| coefficients[i]),
            &core::array::from_fn(|i| start[i]),
            t,
        )),
        5 => pick(&linear_ode_solution::<5>(
            &core::array::from_fn(|i| coefficients[i]),
            &core::array::from_fn(|i| start[i]),
            t,
        )),
        _ => panic!("designed_error: order {n} not supported"),
    }
}
