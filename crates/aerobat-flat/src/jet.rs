//! Exact jet arithmetic: truncated sequences of time derivatives `[x, ẋ, ẍ, …]` of scalars,
//! vectors and 3×3 matrices, combined by the Leibniz rule (products, dot and cross products),
//! the Leibniz recurrences for the norm and the normalization of a vector, Faà di Bruno's
//! formula through partial Bell polynomials (composition, time reparameterization) and the
//! angular-velocity jet of a rotation-matrix jet. Everything is fixed-size and allocation-free.

use aerobat_so3::{hat, vee};
use nalgebra::{Matrix3, Vector3};

/// Largest jet length used anywhere in the crate (orders 0..=7).
const MAX_LEN: usize = 8;

/// Binomial coefficients C(n, k) for n, k < 8, as `f64`.
pub(crate) const BINOM: [[f64; MAX_LEN]; MAX_LEN] = binomial_table();

const fn binomial_table() -> [[f64; MAX_LEN]; MAX_LEN] {
    let mut t = [[0.0; MAX_LEN]; MAX_LEN];
    let mut n = 0;
    while n < MAX_LEN {
        t[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            t[n][k] = t[n - 1][k - 1] + if k < n { t[n - 1][k] } else { 0.0 };
            k += 1;
        }
        n += 1;
    }
    t
}

/// Leibniz rule for the cross product of two vector jets, to order N − 1: the jets may be
/// longer (their first N entries are read), so callers pass prefixes and shifted jets without
/// copying them.
#[inline(always)]
pub(crate) fn cross<const N: usize>(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> [Vector3<f64>; N] {
    let (a, b) = (&a[..N], &b[..N]);
    let mut out = [Vector3::zeros(); N];
    for (k, o) in out.iter_mut().enumerate() {
        for i in 0..=k {
            *o += a[i].cross(&b[k - i]) * BINOM[k][i];
        }
    }
    out
}

/// Leibniz product of two matrix jets.
#[inline]
pub(crate) fn mat_mul<const N: usize>(
    a: &[Matrix3<f64>; N],
    b: &[Matrix3<f64>; N],
) -> [Matrix3<f64>; N] {
    let mut out = [Matrix3::zeros(); N];
    for (k, o) in out.iter_mut().enumerate() {
        for i in 0..=k {
            *o += (a[i] * b[k - i]) * BINOM[k][i];
        }
    }
    out
}

/// The jet of ‖a‖ from the jet of a, by the Leibniz recurrence for n² = a·a:
/// 2 n n⁽ᵏ⁾ + Σ_{i=1}^{k−1} C(k,i) n⁽ⁱ⁾ n⁽ᵏ⁻ⁱ⁾ = (a·a)⁽ᵏ⁾.
///
/// Requires ‖a‖ > 0 (the callers check their singularity threshold first).
#[inline(always)]
pub(crate) fn norm<const N: usize>(a: &[Vector3<f64>; N]) -> [f64; N] {
    // (a·a)⁽ᵏ⁾ by Leibniz, each symmetric pair of terms once: Σ_{2i<k} 2C(k,i) a⁽ⁱ⁾·a⁽ᵏ⁻ⁱ⁾
    // plus C(k, k/2) ‖a⁽ᵏ⁄²⁾‖² for even k.
    let mut q = [0.0; N];
    for (k, qk) in q.iter_mut().enumerate() {
        let mut s = 0.0;
        for i in 0..k.div_ceil(2) {
            s += BINOM[k][i] * a[i].dot(&a[k - i]);
        }
        *qk = 2.0 * s
            + if k % 2 == 0 {
                BINOM[k][k / 2] * a[k / 2].norm_squared()
            } else {
                0.0
            };
    }
    let mut n = [0.0; N];
    n[0] = a[0].norm();
    let half_inv = 0.5 / n[0];
    for k in 1..N {
        let mut s = q[k];
        for i in 1..k {
            s -= BINOM[k][i] * n[i] * n[k - i];
        }
        n[k] = s * half_inv;
    }
    n
}

/// The jet of u = a/‖a‖ and the jet of ‖a‖:
/// u⁽ᵏ⁾ = (a⁽ᵏ⁾ − Σ_{i<k} C(k,i) u⁽ⁱ⁾ n⁽ᵏ⁻ⁱ⁾)/n.
///
/// Requires ‖a‖ > 0.
#[inline(always)]
pub(crate) fn normalize<const N: usize>(a: &[Vector3<f64>; N]) -> ([Vector3<f64>; N], [f64; N]) {
    let n = norm(a);
    let inv = 1.0 / n[0];
    let mut u = [Vector3::zeros(); N];
    for k in 0..N {
        let mut s = a[k];
        for i in 0..k {
            s -= u[i] * (BINOM[k][i] * n[k - i]);
        }
        u[k] = s * inv;
    }
    (u, n)
}

/// Partial Bell polynomials B_{n,k}(x₁, …, x_{n−k+1}) of the inner jet `x` (x[0] is unused),
/// by B_{n,k} = Σ_{i=1}^{n−k+1} C(n−1, i−1) xᵢ B_{n−i,k−1}, B_{0,0} = 1.
#[inline]
pub(crate) fn bell<const N: usize>(x: &[f64; N]) -> [[f64; N]; N] {
    let mut b = [[0.0; N]; N];
    b[0][0] = 1.0;
    for n in 1..N {
        for k in 1..=n {
            let mut s = 0.0;
            for i in 1..=(n - k + 1) {
                s += BINOM[n - 1][i - 1] * x[i] * b[n - i][k - 1];
            }
            b[n][k] = s;
        }
    }
    b
}

/// Faà di Bruno: the jet of f(g(t)) from `outer[k]` = f⁽ᵏ⁾(g(t)) and the jet of g.
#[inline]
pub(crate) fn compose<const N: usize>(outer: &[f64; N], inner: &[f64; N]) -> [f64; N] {
    let b = bell(inner);
    let mut out = [0.0; N];
    out[0] = outer[0];
    for n in 1..N {
        for k in 1..=n {
            out[n] += outer[k] * b[n][k];
        }
    }
    out
}

/// Faà di Bruno for a vector-valued outer function: the jet of r(s(t)) from `outer[k]` =
/// r⁽ᵏ⁾(s(t)) (derivatives with respect to s) and the jet of s.
#[inline]
pub(crate) fn compose_vector<const N: usize>(
    outer: &[Vector3<f64>; N],
    inner: &[f64; N],
) -> [Vector3<f64>; N] {
    let b = bell(inner);
    let mut out = [Vector3::zeros(); N];
    out[0] = outer[0];
    for n in 1..N {
        for k in 1..=n {
            out[n] += outer[k] * b[n][k];
        }
    }
    out
}

/// The jet of cos ψ and sin ψ from the jet of ψ.
#[inline]
pub(crate) fn cos_sin<const N: usize>(psi: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (s, c) = psi[0].sin_cos();
    // d^k/dψ^k cos ψ cycles cos, −sin, −cos, sin; sin ψ cycles sin, cos, −sin, −cos.
    let cyc_c = [c, -s, -c, s];
    let cyc_s = [s, c, -s, -c];
    let mut oc = [0.0; N];
    let mut os = [0.0; N];
    for k in 0..N {
        oc[k] = cyc_c[k % 4];
        os[k] = cyc_s[k % 4];
    }
    (compose(&oc, psi), compose(&os, psi))
}

/// The time derivatives of cos(θ₀ + ω t) and sin(θ₀ + ω t) at angle `theta`: ωᵏ cos(θ + kπ/2)
/// and ωᵏ sin(θ + kπ/2).
#[inline]
pub(crate) fn harmonic<const N: usize>(theta: f64, rate: f64) -> ([f64; N], [f64; N]) {
    let (s, c) = theta.sin_cos();
    let cyc_c = [c, -s, -c, s];
    let cyc_s = [s, c, -s, -c];
    let mut oc = [0.0; N];
    let mut os = [0.0; N];
    let mut p = 1.0;
    for k in 0..N {
        oc[k] = p * cyc_c[k % 4];
        os[k] = p * cyc_s[k % 4];
        p *= rate;
    }
    (oc, os)
}

/// The jet of ω = vee(Rᵀ Ṙ) (body coordinates) up to order N − 2 from the jet of R up to
/// order N − 1: hat(ω⁽ᵏ⁾) = Rᵀ(R⁽ᵏ⁺¹⁾ − Σ_{i=1}^{k} C(k,i) R⁽ⁱ⁾ hat(ω⁽ᵏ⁻ⁱ⁾)).
///
/// Only the first `M = N − 1` entries of the returned array are meaningful.
#[inline]
pub(crate) fn angular_velocity<const N: usize>(r: &[Matrix3<f64>; N]) -> [Vector3<f64>; N] {
    let rt = r[0].transpose();
    let mut w = [Vector3::zeros(); N];
    for k in 0..N.saturating_sub(1) {
        let mut m = r[k + 1];
        for i in 1..=k {
            m -= r[i] * hat(&w[k - i]) * BINOM[k][i];
        }
        w[k] = vee(&(rt * m));
    }
    w
}

/// Writes into `w[..M]` the jet ω..ω⁽ᴹ⁻¹⁾ of ω = vee(Rᵀ Ṙ) (body coordinates) from the column
/// jets of R = [e_x e_y e_z] (e_x to order M − 1, e_y and e_z to order N − 1 = M), without matrix
/// products: (Rᵀ Ṙ)ᵢⱼ = eᵢ·ėⱼ, so ω = (e_z·ė_y, e_x·ė_z, e_y·ė_x) with e_y·ė_x = −e_x·ė_y, and
/// by Leibniz ω⁽ᵏ⁾ = Σ_{i=0}^{k} C(k,i) (e_z⁽ⁱ⁾·e_y⁽ᵏ⁻ⁱ⁺¹⁾, e_x⁽ⁱ⁾·e_z⁽ᵏ⁻ⁱ⁺¹⁾, −e_x⁽ⁱ⁾·e_y⁽ᵏ⁻ⁱ⁺¹⁾).
///
/// Equal to [`angular_velocity`] of the matrix jet to rounding (both use RᵀR = I).
#[inline(always)]
pub(crate) fn angular_velocity_from_columns<const N: usize, const M: usize>(
    x: &[Vector3<f64>; M],
    y: &[Vector3<f64>; N],
    z: &[Vector3<f64>; N],
    w: &mut [Vector3<f64>],
) {
    const {
        assert!(
            M + 1 == N,
            "the columns are needed to one order more than ω"
        )
    };
    for (k, wk) in w[..M].iter_mut().enumerate() {
        let (mut wx, mut wy, mut wz) = (0.0, 0.0, 0.0);
        for i in 0..=k {
            let c = BINOM[k][i];
            wx += c * z[i].dot(&y[k - i + 1]);
            wy += c * x[i].dot(&z[k - i + 1]);
            wz += c * x[i].dot(&y[k - i + 1]);
        }
        *wk = Vector3::new(wx, wy, -wz);
    }
}

/// The cross product of a vector jet with a constant vector: (a × h)⁽ᵏ⁾ = a⁽ᵏ⁾ × h.
#[inline(always)]
pub(crate) fn cross_constant<const N: usize>(
    a: &[Vector3<f64>; N],
    h: &Vector3<f64>,
) -> [Vector3<f64>; N] {
    let mut out = [Vector3::zeros(); N];
    for (o, ak) in out.iter_mut().zip(a.iter()) {
        *o = ak.cross(h);
    }
    out
}

/// A matrix jet from three column jets.
#[inline]
pub(crate) fn from_columns<const N: usize>(
    x: &[Vector3<f64>; N],
    y: &[Vector3<f64>; N],
    z: &[Vector3<f64>; N],
) -> [Matrix3<f64>; N] {
    let mut out = [Matrix3::zeros(); N];
    for (k, o) in out.iter_mut().enumerate() {
        *o = Matrix3::from_columns(&[x[k], y[k], z[k]]);
    }
    out
}
