//! Scalar polynomials on τ ∈ [0, 1] in Bernstein form, evaluated with their first six
//! derivatives by de Casteljau's algorithm on the forward differences of the control points
//! (well conditioned: no cancellation of large monomial coefficients), and the C⁶ smoothstep
//! built from them: the degree-13 polynomial with control points (0⁷, 1⁷), whose derivatives of
//! orders 1 to 6 vanish at both ends (sampled through its closed form, a polynomial in
//! τ(1 − τ) and 1 − 2τ, checked against the Bernstein form in the tests).

/// Highest supported degree.
pub(crate) const MAX_DEGREE: usize = 15;

/// A scalar Bernstein polynomial of degree ≤ [`MAX_DEGREE`], with the scaled forward
/// differences n!/(n−k)!·Δᵏb of its control points precomputed for k = 0..=6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bernstein {
    degree: usize,
    /// `differences[k][i]` = n!/(n−k)!·Δᵏ bᵢ, i = 0..=n−k: the control points of the k-th
    /// derivative (a polynomial of degree n − k).
    differences: [[f64; MAX_DEGREE + 1]; 7],
}

impl Bernstein {
    /// From control points b₀..b_n (n = `control.len() − 1` ≤ [`MAX_DEGREE`]).
    pub(crate) fn new(control: &[f64]) -> Self {
        debug_assert!(!control.is_empty() && control.len() <= MAX_DEGREE + 1);
        let degree = control.len() - 1;
        let mut differences = [[0.0; MAX_DEGREE + 1]; 7];
        differences[0][..control.len()].copy_from_slice(control);
        for k in 1..7 {
            if k > degree {
                break;
            }
            let factor = (degree + 1 - k) as f64;
            for i in 0..=(degree - k) {
                differences[k][i] = factor * (differences[k - 1][i + 1] - differences[k - 1][i]);
            }
        }
        Self {
            degree,
            differences,
        }
    }

    /// The antiderivative that vanishes at τ = 0 (degree n + 1): control points
    /// (1/(n+1))·Σ_{i<k} bᵢ.
    pub(crate) fn integral(&self) -> Self {
        debug_assert!(self.degree < MAX_DEGREE);
        let n1 = (self.degree + 1) as f64;
        let mut control = [0.0; MAX_DEGREE + 1];
        let mut acc = 0.0;
        for (c, b) in control[1..=(self.degree + 1)]
            .iter_mut()
            .zip(self.differences[0].iter())
        {
            acc += b;
            *c = acc / n1;
        }
        Self::new(&control[..=(self.degree + 1)])
    }

    /// p(τ), p′(τ), …, p⁽⁶⁾(τ) (derivatives with respect to τ).
    #[inline]
    pub(crate) fn jet(&self, tau: f64) -> [f64; 7] {
        let mut out = [0.0; 7];
        for (k, o) in out.iter_mut().enumerate() {
            if k > self.degree {
                break;
            }
            *o = de_casteljau(&self.differences[k][..=(self.degree - k)], tau);
        }
        out
    }
}

/// De Casteljau evaluation of the Bernstein polynomial with control points `b` at τ.
#[inline]
fn de_casteljau(b: &[f64], tau: f64) -> f64 {
    let mut w = [0.0; MAX_DEGREE + 1];
    let n = b.len();
    w[..n].copy_from_slice(b);
    let s = 1.0 - tau;
    for r in 1..n {
        for i in 0..(n - r) {
            w[i] = s * w[i] + tau * w[i + 1];
        }
    }
    w[0]
}

/// The C⁶ smoothstep S(τ): degree 13, control points (0, …, 0, 1, …, 1) with seven of each;
/// S(0) = 0, S(1) = 1, S⁽ᵏ⁾(0) = S⁽ᵏ⁾(1) = 0 for k = 1..=6, S(1 − τ) = 1 − S(τ).
pub(crate) fn smoothstep() -> Bernstein {
    let mut control = [0.0; 14];
    for c in control.iter_mut().skip(7) {
        *c = 1.0;
    }
    Bernstein::new(&control)
}

/// S(τ), S′(τ), …, S⁽⁶⁾(τ) of the [`smoothstep`] in closed form, for τ ∈ [0, 1] (equal to
/// `smoothstep().jet(τ)` to rounding, at a fraction of its cost):
/// - S(τ) = Σ_{i=7}^{13} C(13, i) τⁱ (1 − τ)¹³⁻ⁱ (positive terms: no cancellation);
/// - S′ = 13·C(12, 6)·u⁶ = 12012 u⁶ with u = τ(1 − τ) (only one forward difference of the
///   control points is nonzero), and since u is quadratic (u′ = q = 1 − 2τ, u″ = −2),
///   Faà di Bruno reduces to S⁽ᵐ⁺¹⁾ = Σ_{j ≤ m/2} m!/(j!(m − 2j)!)·(−1)ʲ qᵐ⁻²ʲ·g⁽ᵐ⁻ʲ⁾(u)
///   with g(u) = 12012 u⁶.
#[inline]
pub(crate) fn smoothstep_jet(tau: f64) -> [f64; 7] {
    /// C(13, 7 + j), j = 0..=6.
    const VALUE: [f64; 7] = [1716.0, 1287.0, 715.0, 286.0, 78.0, 13.0, 1.0];
    /// 12012·6!/(6 − r)!: g⁽ʳ⁾(u) = `G[r]`·u⁶⁻ʳ.
    const G: [f64; 7] = [
        12012.0, 72072.0, 360360.0, 1441440.0, 4324320.0, 8648640.0, 8648640.0,
    ];
    /// m!/(j!(m − 2j)!)·(−1)ʲ for m = 0..=5, j = 0..=2.
    const FAA: [[f64; 3]; 6] = [
        [1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, -2.0, 0.0],
        [1.0, -6.0, 0.0],
        [1.0, -12.0, 12.0],
        [1.0, -20.0, 60.0],
    ];
    let sigma = 1.0 - tau;
    let u = tau * sigma;
    let q = sigma - tau;
    let mut tau_pow = [1.0; 7];
    let mut sigma_pow = [1.0; 7];
    let mut u_pow = [1.0; 7];
    let mut q_pow = [1.0; 6];
    for i in 1..7 {
        tau_pow[i] = tau_pow[i - 1] * tau;
        sigma_pow[i] = sigma_pow[i - 1] * sigma;
        u_pow[i] = u_pow[i - 1] * u;
    }
    for i in 1..6 {
        q_pow[i] = q_pow[i - 1] * q;
    }
    let mut out = [0.0; 7];
    let mut value = 0.0;
    for j in 0..7 {
        value += VALUE[j] * tau_pow[j] * sigma_pow[6 - j];
    }
    out[0] = value * tau_pow[6] * tau;
    for m in 0..6 {
        let mut d = 0.0;
        for j in 0..=(m / 2) {
            d += FAA[m][j] * q_pow[m - 2 * j] * G[m - j] * u_pow[6 - m + j];
        }
        out[m + 1] = d;
    }
    out
}

/// A C⁶ transition of a scalar from `from` to `to` over [t_start, t_start + duration], held
/// constant outside (so the held value joins with six vanishing derivatives).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Transition {
    pub(crate) t_start: f64,
    pub(crate) duration: f64,
}

impl Transition {
    /// Requires `duration > 0` (checked by the public constructors).
    pub(crate) fn new(t_start: f64, duration: f64) -> Self {
        Self { t_start, duration }
    }

    /// s(t) ∈ [0, 1] and its first six time derivatives.
    #[inline]
    pub(crate) fn jet(&self, t: f64) -> [f64; 7] {
        let tau = (t - self.t_start) / self.duration;
        if tau <= 0.0 {
            let mut j = [0.0; 7];
            j[0] = 0.0;
            return j;
        }
        if tau >= 1.0 {
            let mut j = [0.0; 7];
            j[0] = 1.0;
            return j;
        }
        let mut j = smoothstep_jet(tau);
        let inv = 1.0 / self.duration;
        let mut p = inv;
        for v in j.iter_mut().skip(1) {
            *v *= p;
            p *= inv;
        }
        j
    }
}
