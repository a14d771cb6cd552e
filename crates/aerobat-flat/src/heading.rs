//! Heading strategies that complete the reference attitude R_R = [ē_x ē_y ē_z] from the thrust
//! axis ē_z, with the jets R_R..R_R⁽⁴⁾ they need:
//! - velocity (the paper's §5): ē_y = (ē_z × ṙ_R)/‖ē_z × ṙ_R‖, ē_x = ē_y × ē_z, so ē_x lies in the
//!   plane of ē_z and ṙ_R; margin ‖ē_z × ṙ_R‖ (m/s), singular where ṙ_R ∥ ē_z or ṙ_R = 0;
//! - fixed: the same with a constant unit world direction h; margin ‖ē_z × h‖ = sin∠(ē_z, h);
//! - minimal rotation (parallel transport): R_R = Q_c(ē_z)·Rz(ψ) with a chart Q_c (the minimal
//!   rotation taking ±e_z to ē_z) and ψ̇ = −(ω_Q)ᶻ, so that ω̄_Rᶻ = 0: the heading turns only as
//!   much as the thrust axis forces it to. ψ is integrated once at construction over a span by
//!   adaptive 8-point Gauss–Legendre panels (panel error < 1e-13 rad), the chart switching where
//!   its margin 1 ± ē_zᶻ falls below 1/2 (R_R itself is chart-independent, so the switch is
//!   invisible in R_R and its derivatives). Defined wherever ē_z is (no free fall).

use nalgebra::{Matrix3, Vector3};

use aerobat_core::ReferenceError;

use crate::PlanError;
use crate::jet::{self, angular_velocity, cos_sin, cross, mat_mul, normalize};

/// How the reference heading is chosen (see the module docs of each strategy's singular set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Heading {
    /// ē_x in the plane of ē_z and ṙ_R, pointing along the velocity (Konz & Rudolph §5).
    /// Undefined where ṙ_R ∥ ē_z, including ṙ_R = 0.
    Velocity,
    /// ē_x along the projection of a fixed world direction onto the plane ⟂ ē_z.
    /// Undefined where the direction is parallel to ē_z.
    Fixed {
        /// The heading direction, world coordinates (normalized internally).
        direction_world: Vector3<f64>,
    },
    /// Parallel transport of the heading along ē_z (ω̄_Rᶻ = 0), starting at the beginning of the
    /// span with ē_x along the projection of `initial_direction_world`. Defined along any
    /// maneuver without free fall; sampled within the span extended by 1 s on each side.
    MinimalRotation {
        /// The initial heading direction, world coordinates.
        initial_direction_world: Vector3<f64>,
        /// The span (s) to integrate over; `None` = the trajectory's time span.
        span: Option<(f64, f64)>,
    },
}

impl Heading {
    /// The strategy's name as it appears in `ReferenceError::HeadingUndefined`.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_flat::Heading::Velocity.name(), "velocity");
    /// ```
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Heading::Velocity => "velocity",
            Heading::Fixed { .. } => "fixed",
            Heading::MinimalRotation { .. } => "minimal-rotation",
        }
    }
}

/// ē_y = normalize(ē_z × c), ē_x = ē_y × ē_z as a rotation jet, and the margin ‖ē_z × c‖;
/// `Err(margin)` when the margin is below `threshold`.
#[inline]
pub(crate) fn frame_from_direction(
    axis: &[Vector3<f64>; 5],
    c: &[Vector3<f64>; 5],
    threshold: f64,
) -> Result<([Matrix3<f64>; 5], f64), f64> {
    let y = cross::<5>(axis, c);
    let margin = y[0].norm();
    if !(margin >= threshold) {
        return Err(margin);
    }
    let (ey, _) = normalize(&y);
    let ex = cross::<5>(&ey, axis);
    Ok((jet::from_columns(&ex, &ey, axis), margin))
}

/// The column jets ē_x..ē_x⁽ᴹ⁻¹⁾, ē_y..ē_y⁽ᴺ⁻¹⁾ (M = N − 1) of a rotation jet and its heading
/// margin.
pub(crate) type FrameColumns<const N: usize, const M: usize> =
    ([Vector3<f64>; M], [Vector3<f64>; N], f64);

/// The column jets ē_x = ē_y × ē_z (to order N − 2, all the angular-velocity jet needs) and
/// ē_y = normalize(y) (to order N − 1) from the jet of y = ē_z × c (the caller computes it,
/// cheaply for a constant c), with the margin ‖y‖; `Err(margin)` when the margin is below
/// `threshold`. `M` must be `N − 1`.
#[inline(always)]
pub(crate) fn columns_from_normal<const N: usize, const M: usize>(
    axis: &[Vector3<f64>; N],
    y: &[Vector3<f64>; N],
    threshold: f64,
) -> Result<FrameColumns<N, M>, f64> {
    const { assert!(M + 1 == N, "ē_x is needed to one order less than ē_y") };
    let margin = y[0].norm();
    if !(margin >= threshold) {
        return Err(margin);
    }
    let (ey, _) = normalize(y);
    let ex = cross::<M>(&ey, axis);
    Ok((ex, ey, margin))
}

/// The two charts of the minimal-rotation heading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Chart {
    /// Q = minimal rotation e_z → ē_z; margin 1 + ē_zᶻ.
    Up,
    /// Q = (minimal rotation −e_z → ē_z)·diag(1, −1, −1); margin 1 − ē_zᶻ.
    Down,
}

impl Chart {
    fn sign(self) -> f64 {
        match self {
            Chart::Up => 1.0,
            Chart::Down => -1.0,
        }
    }

    fn other(self) -> Self {
        match self {
            Chart::Up => Chart::Down,
            Chart::Down => Chart::Up,
        }
    }

    fn margin(self, axis: &Vector3<f64>) -> f64 {
        1.0 + self.sign() * axis.z
    }

    /// The jet of Q_c(ē_z): Q = (I + hat(k) + hat(k)²/(1 + c))·F with b = σe_z, k = b × ē_z,
    /// c = b·ē_z and F = I (Up) or diag(1, −1, −1) (Down).
    fn frame_jet<const N: usize>(self, axis: &[Vector3<f64>; N]) -> [Matrix3<f64>; N] {
        let sigma = self.sign();
        let b = Vector3::new(0.0, 0.0, sigma);
        let mut k_hat = [Matrix3::zeros(); N];
        let mut one_plus_c = [0.0; N];
        for i in 0..N {
            k_hat[i] = aerobat_so3::hat(&b.cross(&axis[i]));
            one_plus_c[i] = sigma * axis[i].z;
        }
        one_plus_c[0] += 1.0;
        // d^k/dx^k (1/x) = (−1)^k k!/x^{k+1}.
        let x = one_plus_c[0];
        let mut outer = [0.0; N];
        let mut f = 1.0 / x;
        for (k, o) in outer.iter_mut().enumerate() {
            *o = f;
            f *= -((k + 1) as f64) / x;
        }
        let inv = jet::compose(&outer, &one_plus_c);
        let k2 = mat_mul(&k_hat, &k_hat);
        let mut q = [Matrix3::zeros(); N];
        for (n, qn) in q.iter_mut().enumerate() {
            let mut s = Matrix3::zeros();
            for i in 0..=n {
                s += k2[n - i] * (jet::BINOM[n][i] * inv[i]);
            }
            *qn = k_hat[n] + s;
        }
        q[0] += Matrix3::identity();
        if self == Chart::Down {
            let flip = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
            for qn in q.iter_mut() {
                *qn *= flip;
            }
        }
        q
    }
}

/// 8-point Gauss–Legendre nodes and weights on [−1, 1].
pub(crate) const GL_NODES: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
pub(crate) const GL_WEIGHTS: [f64; 8] = [
    0.101_228_536_290_376_3,
    0.222_381_034_453_374_5,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// Padding of the integrated span on each side, s.
pub(crate) const TRANSPORT_PAD: f64 = 1.0;
/// Accepted difference between one and two Gauss–Legendre panels, rad.
const PANEL_TOLERANCE: f64 = 1e-13;
/// Largest panel, s.
const MAX_PANEL: f64 = 0.25;
/// A panel is accepted only where its chart margin stays above this at every node.
const MIN_CHART_MARGIN: f64 = 0.25;
/// The chart switches when its margin at a panel start is below this.
const SWITCH_MARGIN: f64 = 0.5;

/// One quadrature panel of the transported heading.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Panel {
    t_start: f64,
    t_end: f64,
    chart: Chart,
    /// ψ at `t_start` in `chart`.
    psi_start: f64,
}

/// The thrust axis and its first derivative at one time with ‖r̈ − g‖, or the free-fall error.
pub(crate) type AxisFn<'a> = dyn Fn(f64) -> Result<([Vector3<f64>; 2], f64), ReferenceError> + 'a;

/// The precomputed heading angle of the minimal-rotation strategy.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TransportTable {
    panels: Vec<Panel>,
}

/// (ω_Q)ᶻ of chart `chart` at a thrust-axis jet (ē_z, ē_ż).
fn chart_twist(chart: Chart, axis: &[Vector3<f64>; 2]) -> f64 {
    let q = chart.frame_jet(axis);
    angular_velocity(&q)[0].z
}

/// The rotation angle about z of Q_cᵀ·R (R with third column ē_z).
fn angle_in_chart(chart: Chart, axis: &Vector3<f64>, r: &Matrix3<f64>) -> f64 {
    let q = chart.frame_jet(&[*axis])[0];
    let m = q.transpose() * r;
    m[(1, 0)].atan2(m[(0, 0)])
}

impl TransportTable {
    /// Integrates ψ over [t0 − pad, t1 + pad] from the frame at t0 given by `initial_direction`.
    pub(crate) fn build(
        axis_at: &AxisFn<'_>,
        initial_direction: &Vector3<f64>,
        heading_threshold: f64,
        t0: f64,
        t1: f64,
    ) -> Result<Self, PlanError> {
        if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
            return Err(PlanError::InvalidInterval { start: t0, end: t1 });
        }
        let h = crate::primitives::unit(initial_direction, "minimal-rotation initial direction")?;
        let (a0, _) = axis_at(t0)?;
        let mut axis5 = [Vector3::zeros(); 5];
        axis5[0] = a0[0];
        let mut c = [Vector3::zeros(); 5];
        c[0] = h;
        let (r0, _) = frame_from_direction(&axis5, &c, heading_threshold).map_err(|margin| {
            ReferenceError::HeadingUndefined {
                t: t0,
                strategy: "minimal-rotation",
                margin,
            }
        })?;
        let chart = if a0[0].z >= 0.0 {
            Chart::Up
        } else {
            Chart::Down
        };
        let psi0 = angle_in_chart(chart, &a0[0], &r0[0]);
        let mut backward = march(axis_at, -1.0, t0, psi0, chart, t0 - TRANSPORT_PAD)?;
        let forward = march(axis_at, 1.0, t0, psi0, chart, t1 + TRANSPORT_PAD)?;
        backward.reverse();
        backward.extend(forward);
        Ok(Self { panels: backward })
    }

    /// The padded span covered by the table.
    pub(crate) fn span(&self) -> (f64, f64) {
        (
            self.panels.first().map_or(0.0, |p| p.t_start),
            self.panels.last().map_or(0.0, |p| p.t_end),
        )
    }

    /// The rotation jet R_R..R_R⁽⁴⁾ at `t` for the thrust-axis jet `axis`, or `None` outside
    /// the table or where the thrust axis is undefined at a quadrature node.
    pub(crate) fn frame_jet(
        &self,
        axis_at: &AxisFn<'_>,
        t: f64,
        axis: &[Vector3<f64>; 5],
    ) -> Option<[Matrix3<f64>; 5]> {
        let (lo, hi) = self.span();
        if !(t >= lo && t <= hi) {
            return None;
        }
        let i = self
            .panels
            .partition_point(|p| p.t_start <= t)
            .saturating_sub(1);
        let panel = self.panels.get(i)?;
        let integral = gauss(axis_at, panel.chart, panel.t_start, t).ok()?;
        let psi = panel.psi_start - integral;
        let q = panel.chart.frame_jet(axis);
        let wq = angular_velocity(&q);
        let psi_jet = [psi, -wq[0].z, -wq[1].z, -wq[2].z, -wq[3].z];
        let (c, s) = cos_sin(&psi_jet);
        let mut rz = [Matrix3::zeros(); 5];
        for k in 0..5 {
            rz[k] = Matrix3::new(c[k], -s[k], 0.0, s[k], c[k], 0.0, 0.0, 0.0, 0.0);
        }
        rz[0][(2, 2)] = 1.0;
        Some(mat_mul(&q, &rz))
    }
}

/// ∫_a^b (ω_Q)ᶻ dt by one 8-point Gauss–Legendre rule (a > b allowed).
fn gauss(axis_at: &AxisFn<'_>, chart: Chart, a: f64, b: f64) -> Result<f64, ReferenceError> {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut sum = 0.0;
    for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
        sum += w * chart_twist(chart, &axis_at(mid + half * x)?.0);
    }
    Ok(sum * half)
}

/// The smallest chart margin over the Gauss nodes of [a, b] and its end points.
fn panel_margin(axis_at: &AxisFn<'_>, chart: Chart, a: f64, b: f64) -> Result<f64, ReferenceError> {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut m = f64::INFINITY;
    for x in GL_NODES.iter().chain([-1.0, 0.0, 1.0].iter()) {
        m = m.min(chart.margin(&axis_at(mid + half * x)?.0[0]));
    }
    Ok(m)
}

/// Adaptive panels from `t_from` toward `t_to` (direction `dir` = ±1).
fn march(
    axis_at: &AxisFn<'_>,
    dir: f64,
    t_from: f64,
    psi_from: f64,
    chart_from: Chart,
    t_to: f64,
) -> Result<Vec<Panel>, PlanError> {
    let mut panels = Vec::new();
    let (mut t, mut psi, mut chart) = (t_from, psi_from, chart_from);
    let mut h: f64 = 0.05;
    while (t_to - t) * dir > 0.0 {
        let (axis, thrust) = axis_at(t)?;
        if chart.margin(&axis[0]) < SWITCH_MARGIN {
            let other = chart.other();
            let q = chart.frame_jet(&[axis[0]])[0];
            let r = q * rot_z(psi);
            psi = angle_in_chart(other, &axis[0], &r);
            chart = other;
        }
        h = h.min((t_to - t).abs());
        let (integral, step) = loop {
            let end = t + dir * h;
            let whole = gauss(axis_at, chart, t, end)?;
            let mid = t + dir * 0.5 * h;
            let halves = gauss(axis_at, chart, t, mid)? + gauss(axis_at, chart, mid, end)?;
            let margin = panel_margin(axis_at, chart, t, end)?;
            if margin >= MIN_CHART_MARGIN
                && (whole - halves).abs() <= PANEL_TOLERANCE * (1.0 + halves.abs())
            {
                break (whole, h);
            }
            h *= 0.5;
            if h < 1e-9 * (1.0 + t.abs()) {
                // The thrust axis turns faster than any panel resolves: it flips through free
                // fall here (the only way a smooth ē_z can do that).
                return Err(ReferenceError::FreeFall { t, margin: thrust }.into());
            }
        };
        let end = t + dir * step;
        let psi_end = psi - integral;
        let (t_start, t_end, psi_start) = if dir > 0.0 {
            (t, end, psi)
        } else {
            (end, t, psi_end)
        };
        panels.push(Panel {
            t_start,
            t_end,
            chart,
            psi_start,
        });
        t = end;
        psi = psi_end;
        h = (2.0 * step).min(MAX_PANEL);
    }
    Ok(panels)
}

/// Rz(ψ).
fn rot_z(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}
