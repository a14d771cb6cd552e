//! A symmetric positive-definite system that is banded except for a few border rows and columns
//! (the periodic wrap of a closed loop), solved in O(n·w²): Jacobi equilibration, a band Cholesky
//! factorization stored in a faer `Mat`, the border eliminated through its Schur complement
//! (factored with faer's dense `Llt`), a residual check and a condition estimate by power and
//! inverse iteration.

use faer::Mat;
use faer::Side;
use faer::linalg::solvers::{Llt, Solve};

use crate::PlanError;

/// H = [[A, C], [Cᵀ, D]] with A (n×n) banded of lower bandwidth `w`, C (n×m) and D (m×m) dense.
/// Only the lower triangle is stored.
#[derive(Debug, Clone)]
pub(crate) struct BandedSystem {
    n: usize,
    m: usize,
    w: usize,
    /// band[(i, d)] = A[i, i − d], d = 0..=w.
    band: Mat<f64>,
    /// border[(i, b)] = C[i, b].
    border: Mat<f64>,
    /// corner[(a, b)] = D[a, b] for a ≥ b.
    corner: Mat<f64>,
}

/// The factorization of an equilibrated [`BandedSystem`].
#[derive(Debug)]
pub(crate) struct BandedFactor {
    system: BandedSystem,
    /// Jacobi scaling dᵢ = 1/√Hᵢᵢ; the factored matrix is diag(d)·H·diag(d).
    scaling: Vec<f64>,
    /// Band Cholesky factor L of the scaled A (same layout as `band`).
    l: Mat<f64>,
    /// Y = L⁻¹ C (n×m).
    y: Mat<f64>,
    /// Cholesky of the Schur complement D − YᵀY (m×m), when m > 0.
    schur: Option<Llt<f64>>,
}

impl BandedSystem {
    /// A zero system with n banded unknowns of lower bandwidth w and m border unknowns.
    pub(crate) fn new(n: usize, m: usize, w: usize) -> Self {
        Self {
            n,
            m,
            w,
            band: Mat::zeros(n, w + 1),
            border: Mat::zeros(n, m),
            corner: Mat::zeros(m, m),
        }
    }

    /// The total number of unknowns n + m.
    pub(crate) fn dim(&self) -> usize {
        self.n + self.m
    }

    /// Adds `v` to H[i, j] when i ≥ j (the caller passes every entry of a symmetric
    /// contribution; the upper triangle is implied). Indices ≥ n are border unknowns.
    pub(crate) fn add_lower(&mut self, i: usize, j: usize, v: f64) {
        if i < j {
            return;
        }
        let n = self.n;
        if i < n {
            let d = i - j;
            debug_assert!(d <= self.w, "entry outside the band");
            self.band[(i, d)] += v;
        } else if j < n {
            self.border[(j, i - n)] += v;
        } else {
            self.corner[(i - n, j - n)] += v;
        }
    }

    /// H[i, i].
    fn diagonal(&self, i: usize) -> f64 {
        if i < self.n {
            self.band[(i, 0)]
        } else {
            self.corner[(i - self.n, i - self.n)]
        }
    }

    /// out = H·x for every column of x ((n + m) × k).
    pub(crate) fn mul(&self, x: &Mat<f64>, out: &mut Mat<f64>) {
        let (n, m, w) = (self.n, self.m, self.w);
        for c in 0..x.ncols() {
            for i in 0..(n + m) {
                out[(i, c)] = 0.0;
            }
            for i in 0..n {
                let a = self.band[(i, 0)];
                out[(i, c)] += a * x[(i, c)];
                for d in 1..=w.min(i) {
                    let a = self.band[(i, d)];
                    out[(i, c)] += a * x[(i - d, c)];
                    out[(i - d, c)] += a * x[(i, c)];
                }
                for b in 0..m {
                    let a = self.border[(i, b)];
                    out[(i, c)] += a * x[(n + b, c)];
                    out[(n + b, c)] += a * x[(i, c)];
                }
            }
            for a in 0..m {
                for b in 0..m {
                    let v = if a >= b {
                        self.corner[(a, b)]
                    } else {
                        self.corner[(b, a)]
                    };
                    out[(n + a, c)] += v * x[(n + b, c)];
                }
            }
        }
    }

    /// ‖H‖∞ (largest absolute row sum).
    fn inf_norm(&self) -> f64 {
        let (n, m, w) = (self.n, self.m, self.w);
        let mut rows = vec![0.0; n + m];
        for i in 0..n {
            rows[i] += self.band[(i, 0)].abs();
            for d in 1..=w.min(i) {
                let a = self.band[(i, d)].abs();
                rows[i] += a;
                rows[i - d] += a;
            }
            for b in 0..m {
                let a = self.border[(i, b)].abs();
                rows[i] += a;
                rows[n + b] += a;
            }
        }
        for a in 0..m {
            for b in 0..m {
                let v = if a >= b {
                    self.corner[(a, b)]
                } else {
                    self.corner[(b, a)]
                };
                rows[n + a] += v.abs();
            }
        }
        rows.into_iter().fold(0.0, f64::max)
    }

    /// Equilibrates (Jacobi) and factors the system.
    pub(crate) fn factor(self) -> Result<BandedFactor, PlanError> {
        let (n, m, w) = (self.n, self.m, self.w);
        let mut scaling = vec![0.0; n + m];
        for (i, s) in scaling.iter_mut().enumerate() {
            let d = self.diagonal(i);
            if !(d > 0.0) || !d.is_finite() {
                return Err(PlanError::NotPositiveDefinite { index: i });
            }
            *s = 1.0 / d.sqrt();
        }
        let mut system = self;
        for i in 0..n {
            for d in 0..=w.min(i) {
                system.band[(i, d)] *= scaling[i] * scaling[i - d];
            }
            for b in 0..m {
                system.border[(i, b)] *= scaling[i] * scaling[n + b];
            }
        }
        for a in 0..m {
            for b in 0..=a {
                system.corner[(a, b)] *= scaling[n + a] * scaling[n + b];
            }
        }
        // Band Cholesky, column by column: L[i][j] for i ≥ j within the band.
        let mut l = system.band.clone();
        for j in 0..n {
            let mut s = l[(j, 0)];
            for k in j.saturating_sub(w)..j {
                let v = l[(j, j - k)];
                s -= v * v;
            }
            if !(s > 0.0) || !s.is_finite() {
                return Err(PlanError::NotPositiveDefinite { index: j });
            }
            let ljj = s.sqrt();
            l[(j, 0)] = ljj;
            for i in (j + 1)..n.min(j + w + 1) {
                let mut s = l[(i, i - j)];
                for k in i.saturating_sub(w)..j {
                    s -= l[(i, i - k)] * l[(j, j - k)];
                }
                l[(i, i - j)] = s / ljj;
            }
        }
        let mut y = system.border.clone();
        forward_band(&l, w, &mut y);
        let schur = if m > 0 {
            let mut s = Mat::<f64>::zeros(m, m);
            for a in 0..m {
                for b in 0..=a {
                    let mut v = system.corner[(a, b)];
                    for i in 0..n {
                        v -= y[(i, a)] * y[(i, b)];
                    }
                    s[(a, b)] = v;
                    s[(b, a)] = v;
                }
            }
            Some(
                s.llt(Side::Lower)
                    .map_err(|_| PlanError::NotPositiveDefinite { index: n })?,
            )
        } else {
            None
        };
        Ok(BandedFactor {
            system,
            scaling,
            l,
            y,
            schur,
        })
    }
}

/// Solves L·X = X in place for the band factor L (lower bandwidth w), every column.
fn forward_band(l: &Mat<f64>, w: usize, x: &mut Mat<f64>) {
    for c in 0..x.ncols() {
        for i in 0..l.nrows() {
            let mut s = x[(i, c)];
            for k in i.saturating_sub(w)..i {
                s -= l[(i, i - k)] * x[(k, c)];
            }
            x[(i, c)] = s / l[(i, 0)];
        }
    }
}

/// Solves Lᵀ·X = X in place for the band factor L, every column.
fn backward_band(l: &Mat<f64>, w: usize, x: &mut Mat<f64>) {
    let n = l.nrows();
    for c in 0..x.ncols() {
        for i in (0..n).rev() {
            let mut s = x[(i, c)];
            for k in (i + 1)..n.min(i + w + 1) {
                s -= l[(k, k - i)] * x[(k, c)];
            }
            x[(i, c)] = s / l[(i, 0)];
        }
    }
}

impl BandedFactor {
    /// Solves Ĥ·X = B in place for the equilibrated matrix Ĥ (rows 0..n banded, n..n+m border).
    fn solve_scaled(&self, x: &mut Mat<f64>) {
        let (n, m, w) = (self.system.n, self.system.m, self.system.w);
        let k = x.ncols();
        // u1 = L⁻¹ b1 (rows 0..n).
        let mut top = Mat::<f64>::zeros(n, k);
        for c in 0..k {
            for i in 0..n {
                top[(i, c)] = x[(i, c)];
            }
        }
        forward_band(&self.l, w, &mut top);
        if let Some(schur) = &self.schur {
            // x2 = S⁻¹ (b2 − Yᵀ u1).
            let mut bottom = Mat::<f64>::zeros(m, k);
            for c in 0..k {
                for a in 0..m {
                    let mut v = x[(n + a, c)];
                    for i in 0..n {
                        v -= self.y[(i, a)] * top[(i, c)];
                    }
                    bottom[(a, c)] = v;
                }
            }
            schur.solve_in_place(bottom.as_mut());
            // u1 − Y x2.
            for c in 0..k {
                for a in 0..m {
                    x[(n + a, c)] = bottom[(a, c)];
                    for i in 0..n {
                        top[(i, c)] -= self.y[(i, a)] * bottom[(a, c)];
                    }
                }
            }
        }
        backward_band(&self.l, w, &mut top);
        for c in 0..k {
            for i in 0..n {
                x[(i, c)] = top[(i, c)];
            }
        }
    }

    /// Solves H·X = B (original scaling) and returns the relative residual of the equilibrated
    /// system, ‖Ĥx̂ − b̂‖∞ / (‖Ĥ‖∞‖x̂‖∞ + ‖b̂‖∞).
    pub(crate) fn solve(&self, b: &Mat<f64>) -> (Mat<f64>, f64) {
        let dim = self.system.dim();
        let k = b.ncols();
        let mut bs = Mat::<f64>::zeros(dim, k);
        for c in 0..k {
            for i in 0..dim {
                bs[(i, c)] = b[(i, c)] * self.scaling[i];
            }
        }
        let mut xs = bs.clone();
        self.solve_scaled(&mut xs);
        let mut r = Mat::<f64>::zeros(dim, k);
        self.system.mul(&xs, &mut r);
        let mut res: f64 = 0.0;
        let mut xn: f64 = 0.0;
        let mut bn: f64 = 0.0;
        for c in 0..k {
            for i in 0..dim {
                res = res.max((r[(i, c)] - bs[(i, c)]).abs());
                xn = xn.max(xs[(i, c)].abs());
                bn = bn.max(bs[(i, c)].abs());
            }
        }
        let denom = self.system.inf_norm() * xn + bn;
        let relative = if denom > 0.0 { res / denom } else { 0.0 };
        for c in 0..k {
            for i in 0..dim {
                xs[(i, c)] *= self.scaling[i];
            }
        }
        (xs, relative)
    }

    /// An estimate of the 2-norm condition number of the equilibrated matrix: λ_max by power
    /// iteration, λ_min by inverse iteration (both from a fixed pseudo-random start).
    pub(crate) fn condition_estimate(&self, iterations: usize) -> f64 {
        let dim = self.system.dim();
        if dim == 0 {
            return 1.0;
        }
        let start = || {
            let mut v = Mat::<f64>::zeros(dim, 1);
            let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
            for i in 0..dim {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                v[(i, 0)] = ((state >> 11) as f64) / ((1u64 << 53) as f64) - 0.5;
            }
            normalize(&mut v);
            v
        };
        let mut v = start();
        let mut hv = Mat::<f64>::zeros(dim, 1);
        let mut lambda_max = 0.0;
        for _ in 0..iterations {
            self.system.mul(&v, &mut hv);
            lambda_max = normalize(&mut hv);
            core::mem::swap(&mut v, &mut hv);
        }
        let mut v = start();
        let mut inv_lambda_min = 0.0;
        for _ in 0..iterations {
            self.solve_scaled(&mut v);
            inv_lambda_min = normalize(&mut v);
        }
        lambda_max * inv_lambda_min
    }
}

/// Normalizes the column vector in place and returns its former 2-norm.
fn normalize(v: &mut Mat<f64>) -> f64 {
    let n = (0..v.nrows())
        .map(|i| v[(i, 0)] * v[(i, 0)])
        .sum::<f64>()
        .sqrt();
    if n > 0.0 {
        for i in 0..v.nrows() {
            v[(i, 0)] /= n;
        }
    }
    n
}
