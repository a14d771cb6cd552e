//! The 2 g vertical loop in closed form, independent of aerobat-flat: its flat attitude, every
//! derivative of it, and the instants at which its thrust axis reaches a given pitch, against
//! which the baselines' singular instants are measured.

use core::f64::consts::{FRAC_PI_2, PI};

use aerobat_core::{Reference, ReferenceError, ReferenceOrder, ReferenceSample, STANDARD_GRAVITY};
use aerobat_so3::exp;
use nalgebra::{Complex, Vector3};

/// The vertical loop in the x–z plane: r = c + ρ(sin Ωt, 0, −cos Ωt) (bottom at t = 0, moving
/// along +x), centripetal acceleration a_c = ρΩ² = κg. The flat attitude is R_R = Ry(β) with
/// ē_z = (sin β, 0, cos β) ∥ r̈ − g = g(−κ sin Ωt, 0, 1 + κ cos Ωt), i.e.
/// β = arg(1 + κe^{−iΩt}); ē_x = (cos β, 0, −sin β) lies in the plane of ē_z and ṙ_R (the
/// paper's velocity heading). With L = log(1 + w), w = κe^{−iΩt} and q = w/(1 + w):
/// L⁽ᵏ⁾ = (−iΩ)ᵏP_k(q) with P₁ = q, P_{k+1} = P_k'(q)·q(1 − q), and β⁽ᵏ⁾ = Im L⁽ᵏ⁾;
/// ω̄_R⁽ᵏ⁾ = β⁽ᵏ⁺¹⁾e_y. The thrust axis is horizontal (and the pitch ±90°) where
/// 1 + κ cos Ωt = 0: at t* = arccos(−1/κ)/Ω and 2π/Ω − t*.
///
/// # Example
/// ```
/// use aerobat_core::Reference;
/// let lp = aerobat_tests::LoopReference::standard();
/// let top = lp.sample(lp.period() / 2.0)?;
/// // Upside down at the top.
/// assert!((top.thrust_axis_world().z + 1.0).abs() < 1e-12);
/// # Ok::<(), aerobat_core::ReferenceError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopReference {
    /// Centre, world coordinates, m.
    pub center: Vector3<f64>,
    /// ρ, m.
    pub radius: f64,
    /// Ω, rad/s.
    pub rate: f64,
    /// κ = ρΩ²/g.
    pub kappa: f64,
}

impl LoopReference {
    /// The built-in loop: radius 1.5 m about (0, 0, 2) m at 2 g.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_tests::LoopReference::standard().kappa, 2.0);
    /// ```
    #[must_use]
    pub fn standard() -> Self {
        let radius = 1.5;
        Self {
            center: Vector3::new(0.0, 0.0, 2.0),
            radius,
            rate: (2.0 * STANDARD_GRAVITY / radius).sqrt(),
            kappa: 2.0,
        }
    }

    /// The period 2π/Ω, s.
    ///
    /// # Example
    /// ```
    /// let lp = aerobat_tests::LoopReference::standard();
    /// assert!((lp.period() * lp.rate - std::f64::consts::TAU).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn period(&self) -> f64 {
        2.0 * PI / self.rate
    }

    /// The first instant the thrust axis is horizontal (reference pitch −90°), s.
    ///
    /// # Example
    /// ```
    /// let lp = aerobat_tests::LoopReference::standard();
    /// assert!(lp.cos_pitch(lp.horizontal_instant()).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn horizontal_instant(&self) -> f64 {
        (-1.0 / self.kappa).acos() / self.rate
    }

    /// cos β(t) = (1 + κ cos Ωt)/|1 + κe^{−iΩt}|: the reference's R_zᶻ and cos(pitch).
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_tests::LoopReference::standard().cos_pitch(0.0), 1.0);
    /// ```
    #[must_use]
    pub fn cos_pitch(&self, t: f64) -> f64 {
        let th = self.rate * t;
        let z = 1.0 + self.kappa * th.cos();
        let x = -self.kappa * th.sin();
        z / z.hypot(x)
    }

    /// The first instant cos β = `level` before [`Self::horizontal_instant`] (bisection of the
    /// closed form, which decreases monotonically there).
    ///
    /// # Example
    /// ```
    /// let lp = aerobat_tests::LoopReference::standard();
    /// assert!((lp.cos_pitch(lp.instant_of_cos_pitch(0.5)) - 0.5).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn instant_of_cos_pitch(&self, level: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, self.horizontal_instant());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.cos_pitch(mid) > level {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// r_R⁽ᵏ⁾(t), world coordinates.
    ///
    /// # Example
    /// ```
    /// let lp = aerobat_tests::LoopReference::standard();
    /// assert_eq!(lp.position(0.0, 0).z, 0.5);
    /// ```
    #[must_use]
    pub fn position(&self, t: f64, k: usize) -> nalgebra::Vector3<f64> {
        let angle = self.rate * t + k as f64 * FRAC_PI_2;
        let scale = self.radius * self.rate.powi(k as i32);
        let out = Vector3::new(angle.sin(), 0.0, -angle.cos()) * scale;
        if k == 0 { out + self.center } else { out }
    }

    /// β and its first four derivatives (rad, rad/s, …).
    ///
    /// # Example
    /// ```
    /// // Level at the bottom.
    /// assert_eq!(aerobat_tests::LoopReference::standard().pitch(0.0)[0], 0.0);
    /// ```
    #[must_use]
    pub fn pitch(&self, t: f64) -> [f64; 5] {
        let w = Complex::from_polar(self.kappa, -self.rate * t);
        let one = Complex::new(1.0, 0.0);
        let q = w / (one + w);
        let q2 = q * q;
        let q3 = q2 * q;
        let q4 = q3 * q;
        let s = Complex::new(0.0, -self.rate);
        let p = [
            q,
            q - q2,
            q - q2 * 3.0 + q3 * 2.0,
            q - q2 * 7.0 + q3 * 12.0 - q4 * 6.0,
        ];
        let beta = (one + w).arg();
        [
            beta,
            (s * p[0]).im,
            (s * s * p[1]).im,
            (s * s * s * p[2]).im,
            (s * s * s * s * p[3]).im,
        ]
    }

    /// The sample at t in standard gravity (never fails).
    ///
    /// # Example
    /// ```
    /// assert!(aerobat_tests::LoopReference::standard().at(0.3).is_finite());
    /// ```
    #[must_use]
    pub fn at(&self, t: f64) -> ReferenceSample {
        let position_derivatives: [Vector3<f64>; 7] = core::array::from_fn(|k| self.position(t, k));
        let b = self.pitch(t);
        let gravity = Vector3::new(0.0, 0.0, -STANDARD_GRAVITY);
        let u = position_derivatives[2] - gravity;
        let s = u.norm();
        let s1 = u.dot(&position_derivatives[3]) / s;
        let s2 = (position_derivatives[3].dot(&position_derivatives[3])
            + u.dot(&position_derivatives[4])
            - s1 * s1)
            / s;
        ReferenceSample {
            t,
            world_from_reference: exp(&Vector3::new(0.0, b[0], 0.0)),
            omega_derivatives: core::array::from_fn(|k| Vector3::new(0.0, b[k + 1], 0.0)),
            specific_thrust: [s, s1, s2],
            position_derivatives,
            gravity_world: gravity,
            order: ReferenceOrder::Full,
        }
    }
}

/// The closed form at every t, always of full order.
impl Reference for LoopReference {
    fn sample_into(
        &self,
        t: f64,
        _order: ReferenceOrder,
        out: &mut ReferenceSample,
    ) -> Result<(), ReferenceError> {
        *out = self.at(t);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::LoopReference;
    use aerobat_testkit::{fd_weights, stencil};
    use core::f64::consts::PI;

    /// The loop reference is self-consistent: β⁽ᵏ⁾ against finite differences of β⁽ᵏ⁻¹⁾, the
    /// attitude's thrust axis along r̈_R − g, and cos β = 0 at t*.
    #[test]
    fn loop_reference_is_self_consistent() {
        let lp = LoopReference::standard();
        let h = 1e-3;
        let wrapped = |a: f64| {
            let w = f64::atan2(a.sin(), a.cos());
            if w <= -PI { w + 2.0 * PI } else { w }
        };
        for t in [0.1, 0.5, 0.9, 1.3] {
            let b = lp.pitch(t);
            let neighbours: [[f64; 5]; 9] =
                core::array::from_fn(|i| lp.pitch(t + (i as f64 - 4.0) * h));
            let first = fd_weights(1, 4);
            for (order, exact) in b.iter().enumerate().skip(1) {
                // β⁽ᵏ⁾ against the central difference of β⁽ᵏ⁻¹⁾ (β itself unwrapped about t).
                let values: [f64; 9] = core::array::from_fn(|i| {
                    let v = neighbours[i][order - 1];
                    if order == 1 {
                        b[0] + wrapped(v - b[0])
                    } else {
                        v
                    }
                });
                let fd = stencil(&first, &values, 1.0 / h);
                assert!(
                    (fd - exact).abs() < 1e-9 * exact.abs().max(1.0),
                    "t {t} order {order}: {fd} vs {exact}"
                );
            }
            let r = lp.at(t);
            let u = (r.position_derivatives[2] - r.gravity_world).normalize();
            assert!((r.thrust_axis_world() - u).norm() < 1e-14);
        }
        let t_star = lp.horizontal_instant();
        assert!(lp.cos_pitch(t_star).abs() < 1e-15);
        assert!((t_star - 2.0 * PI / 3.0 / (2.0 * 9.81 / 1.5f64).sqrt()).abs() < 1e-15);
        assert!(lp.at(t_star).world_from_reference.matrix()[(2, 2)].abs() < 1e-15);
    }
}
