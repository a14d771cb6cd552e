//! Central finite differences: the stencil weights from the moment conditions, a derivative
//! of any vector-space valued function, and a weighted sum over nine sampled values.

use nalgebra::{DMatrix, DVector};

/// Weights wᵢ of the central finite-difference stencil on offsets −p…p (in units of h) for the
/// `order`-th derivative, exact for polynomials of degree 2p (solved from the moment
/// conditions); `half_width` = p.
///
/// # Example
/// ```
/// use aerobat_testkit::fd_weights;
/// let w = fd_weights(1, 1);
/// assert!((w[0] + 0.5).abs() < 1e-15 && w[1].abs() < 1e-15 && (w[2] - 0.5).abs() < 1e-15);
/// ```
#[must_use]
pub fn fd_weights(order: usize, half_width: usize) -> Vec<f64> {
    let n = 2 * half_width + 1;
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut factorial = 1.0;
    for j in 0..n {
        if j > 0 {
            factorial *= j as f64;
        }
        for (col, k) in (-(half_width as i64)..=half_width as i64).enumerate() {
            a[(j, col)] = (k as f64).powi(j as i32) / factorial;
        }
    }
    let mut rhs = DVector::<f64>::zeros(n);
    rhs[order] = 1.0;
    a.lu()
        .solve(&rhs)
        .expect("a Vandermonde system on distinct nodes is regular")
        .iter()
        .copied()
        .collect()
}

/// The `order`-th derivative of `f` at `t` by the central stencil of half-width 4 and step h.
///
/// # Example
/// ```
/// use aerobat_testkit::fd_derivative;
/// let d = fd_derivative(f64::sin, 0.3, 1e-2, 1);
/// assert!((d - 0.3f64.cos()).abs() < 1e-12);
/// ```
pub fn fd_derivative<T>(f: impl Fn(f64) -> T, t: f64, h: f64, order: usize) -> T
where
    T: core::ops::Add<Output = T> + core::ops::Mul<f64, Output = T>,
{
    let weights = fd_weights(order, 4);
    let scale = 1.0 / h.powi(order as i32);
    let mut acc: Option<T> = None;
    for (i, w) in weights.iter().enumerate() {
        let k = i as f64 - 4.0;
        let term = f(t + k * h) * (w * scale);
        acc = Some(match acc {
            None => term,
            Some(a) => a + term,
        });
    }
    acc.expect("the stencil has nine points")
}

/// Σ wₖ·`values[k]`·scale for the 9-point stencil `weights` (scale = 1/hⁿ for the n-th
/// derivative): the derivative at the centre of values sampled at t + (k − 4)h.
///
/// # Example
/// ```
/// use aerobat_testkit::{fd_weights, stencil};
/// let h = 0.1;
/// let squares: [f64; 9] = core::array::from_fn(|k| ((k as f64 - 4.0) * h).powi(2));
/// assert!((stencil(&fd_weights(2, 4), &squares, 1.0 / (h * h)) - 2.0).abs() < 1e-10);
/// ```
pub fn stencil<T>(weights: &[f64], values: &[T; 9], scale: f64) -> T
where
    T: Copy + core::ops::Add<Output = T> + core::ops::Mul<f64, Output = T>,
{
    let mut acc = values[0] * (weights[0] * scale);
    for (w, v) in weights.iter().zip(values).skip(1) {
        acc = acc + *v * (w * scale);
    }
    acc
}
