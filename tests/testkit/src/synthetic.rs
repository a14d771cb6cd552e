//! A closed-form reference: sinusoids plus a quadratic in position, a product of exponentials
//! in attitude, so that every derivative the laws read (r_R⁽⁶⁾, ω̄⃛_R) is exact and the attitude
//! can be chosen unrelated to the thrust direction of the position (an "inconsistent" moving
//! frame, which the moving-frame laws accept).

use aerobat_core::{Reference, ReferenceError, ReferenceOrder, ReferenceSample, standard_gravity};
use aerobat_so3::{exp, hat};
use nalgebra::{Rotation3, Vector3};

/// r_R(t) = offset + Σ amplitudeᵢ sin(frequencyᵢ t + phaseᵢ) eᵢ + linear·t + quadratic·t²,
/// R_R(t) = exp(t·hat a)·exp(θ(t)·hat c)·C with θ(t) = θ₀ sin(ν t + φ) + θ₁ t
/// (a = `yaw_axis`, c = `nod_axis`, C = `constant`, θ₀ = `nod_amplitude`, ν = `nod_frequency`,
/// φ = `nod_phase`, θ₁ = `nod_rate`).
///
/// # Example
/// ```
/// use aerobat_core::Reference;
/// use aerobat_testkit::SyntheticReference;
/// let wavy = SyntheticReference::wavy();
/// // The trait's sample is the closed form.
/// assert_eq!(wavy.sample(0.4)?, wavy.at(0.4));
/// # Ok::<(), aerobat_core::ReferenceError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyntheticReference {
    /// Constant part of r_R, m.
    pub offset: Vector3<f64>,
    /// Amplitude of the sinusoid of each world axis, m.
    pub amplitude: Vector3<f64>,
    /// Angular frequency of each axis' sinusoid, rad/s.
    pub frequency: Vector3<f64>,
    /// Phase of each axis' sinusoid, rad.
    pub phase: Vector3<f64>,
    /// Linear part of r_R, m/s.
    pub linear: Vector3<f64>,
    /// Quadratic part of r_R, m/s².
    pub quadratic: Vector3<f64>,
    /// a: the constant rate of the leading exponential (world), rad/s.
    pub yaw_axis: Vector3<f64>,
    /// c: the axis of the nodding exponential (not necessarily unit).
    pub nod_axis: Vector3<f64>,
    /// θ₀, rad.
    pub nod_amplitude: f64,
    /// ν, rad/s.
    pub nod_frequency: f64,
    /// φ, rad.
    pub nod_phase: f64,
    /// θ₁, rad/s.
    pub nod_rate: f64,
    /// C: the constant right factor.
    pub constant: Rotation3<f64>,
    /// Gravity, world coordinates, m/s².
    pub gravity: Vector3<f64>,
}

impl SyntheticReference {
    /// A wavy, yawing, nodding reference whose attitude is not the flat one of its position.
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// let r = SyntheticReference::wavy().at(1.0);
    /// // Inconsistent: ē_z is not along r̈_R − g.
    /// let flat_axis = (r.acceleration() - r.gravity_world).normalize();
    /// assert!(r.thrust_axis_world().dot(&flat_axis) < 0.99);
    /// ```
    #[must_use]
    pub fn wavy() -> Self {
        Self {
            offset: Vector3::new(0.3, -0.2, 1.0),
            amplitude: Vector3::new(1.0, 0.8, 0.3),
            frequency: Vector3::new(0.8, 0.6, 1.1),
            phase: Vector3::new(0.1, 0.7, -0.4),
            linear: Vector3::new(0.2, 0.0, 0.1),
            quadratic: Vector3::new(0.0, 0.02, -0.01),
            yaw_axis: Vector3::new(0.02, -0.03, 0.5),
            nod_axis: Vector3::new(0.8, 0.6, 0.0),
            nod_amplitude: 0.35,
            nod_frequency: 1.3,
            nod_phase: 0.3,
            nod_rate: 0.0,
            constant: exp(&Vector3::new(0.1, -0.05, 0.4)),
            gravity: standard_gravity(),
        }
    }

    /// A faster version of [`Self::wavy`] (accelerations of several m/s², attitude rates of
    /// ≈ 1–2 rad/s), for which RK4's truncation error dominates rounding at dt = 1e-3.
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// let r = SyntheticReference::fast().at(0.5);
    /// assert!(r.omega_reference().norm() > 0.5);
    /// ```
    #[must_use]
    pub fn fast() -> Self {
        Self {
            amplitude: Vector3::new(1.0, 0.8, 0.4),
            frequency: Vector3::new(2.0, 2.5, 1.8),
            yaw_axis: Vector3::new(0.1, -0.05, 1.0),
            nod_amplitude: 0.4,
            nod_frequency: 2.0,
            ..Self::wavy()
        }
    }

    /// A horizontal circle of radius ρ = g tan φ/Ω² at rate Ω (`rate`, rad/s) with the flat
    /// (consistent) attitude R_R = Rz(Ωt)·Rx(φ) (`tilt` = φ, rad): thrust axis tilted by φ
    /// towards the centre.
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// let r = SyntheticReference::consistent_circle(1.5, 0.5).at(0.8);
    /// let flat_axis = (r.acceleration() - r.gravity_world).normalize();
    /// assert!((r.thrust_axis_world() - flat_axis).norm() < 1e-12);
    /// ```
    #[must_use]
    pub fn consistent_circle(rate: f64, tilt: f64) -> Self {
        let g = 9.81;
        let radius = g * tilt.tan() / (rate * rate);
        Self {
            offset: Vector3::new(0.0, 0.0, 2.0),
            amplitude: Vector3::new(radius, radius, 0.0),
            frequency: Vector3::new(rate, rate, 0.0),
            phase: Vector3::new(core::f64::consts::PI, core::f64::consts::FRAC_PI_2, 0.0),
            linear: Vector3::zeros(),
            quadratic: Vector3::zeros(),
            yaw_axis: Vector3::new(0.0, 0.0, rate),
            nod_axis: Vector3::x(),
            nod_amplitude: 0.0,
            nod_frequency: 0.0,
            nod_phase: 0.0,
            nod_rate: 0.0,
            constant: exp(&Vector3::new(tilt, 0.0, 0.0)),
            gravity: Vector3::new(0.0, 0.0, -g),
        }
    }

    /// r_R⁽ᵏ⁾(t), world coordinates.
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// let r = SyntheticReference::wavy();
    /// assert_eq!(r.position_derivative(0.3, 2), r.at(0.3).position_derivatives[2]);
    /// ```
    #[must_use]
    pub fn position_derivative(&self, t: f64, k: usize) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for i in 0..3 {
            let w = self.frequency[i];
            let angle = w * t + self.phase[i] + k as f64 * core::f64::consts::FRAC_PI_2;
            out[i] = self.amplitude[i] * w.powi(k as i32) * angle.sin();
        }
        match k {
            0 => out + self.offset + self.linear * t + self.quadratic * (t * t),
            1 => out + self.linear + self.quadratic * (2.0 * t),
            2 => out + self.quadratic * 2.0,
            _ => out,
        }
    }

    /// θ⁽ᵏ⁾(t).
    fn nod(&self, t: f64, k: usize) -> f64 {
        let angle =
            self.nod_frequency * t + self.nod_phase + k as f64 * core::f64::consts::FRAC_PI_2;
        let s = self.nod_amplitude * self.nod_frequency.powi(k as i32) * angle.sin();
        match k {
            0 => s + self.nod_rate * t,
            1 => s + self.nod_rate,
            _ => s,
        }
    }

    /// R_R(t).
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// let r = SyntheticReference::wavy();
    /// let start = aerobat_so3::exp(&(r.nod_axis * (r.nod_amplitude * r.nod_phase.sin()))) * r.constant;
    /// assert!((r.attitude(0.0).matrix() - start.matrix()).norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn attitude(&self, t: f64) -> Rotation3<f64> {
        exp(&(self.yaw_axis * t)) * exp(&(self.nod_axis * self.nod(t, 0))) * self.constant
    }

    /// ω̄_R and its first three derivatives (reference coordinates), in closed form:
    /// with v = E₂ᵀa (E₂ = exp(θ ĉ)), ω̄ = Cᵀ(v + θ̇c), v̇ = −θ̇ĉv, v̈ = −θ̈ĉv + θ̇²ĉ²v,
    /// v⃛ = −θ⃛ĉv + 3θ̇θ̈ĉ²v − θ̇³ĉ³v.
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// // A constant yaw rate alone: ω̄_R = Cᵀa, constant.
    /// let r = SyntheticReference { nod_amplitude: 0.0, ..SyntheticReference::wavy() };
    /// let w = r.omega(0.7);
    /// assert!((w[0] - r.constant.inverse() * r.yaw_axis).norm() < 1e-15);
    /// assert!(w[1].norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn omega(&self, t: f64) -> [Vector3<f64>; 4] {
        let th: [f64; 5] = core::array::from_fn(|k| self.nod(t, k));
        let ch = hat(&self.nod_axis);
        let v = exp(&(self.nod_axis * th[0])).inverse() * self.yaw_axis;
        let cv = ch * v;
        let c2v = ch * cv;
        let c3v = ch * c2v;
        let c = &self.nod_axis;
        let ct = self.constant.inverse();
        [
            ct * (v + c * th[1]),
            ct * (-cv * th[1] + c * th[2]),
            ct * (-cv * th[2] + c2v * (th[1] * th[1]) + c * th[3]),
            ct * (-cv * th[3] + c2v * (3.0 * th[1] * th[2]) - c3v * th[1].powi(3) + c * th[4]),
        ]
    }

    /// The full reference sample at t (never fails; the [`Reference`] implementation returns
    /// it).
    ///
    /// # Example
    /// ```
    /// use aerobat_testkit::SyntheticReference;
    /// let r = SyntheticReference::wavy().at(0.2);
    /// assert_eq!(r.t, 0.2);
    /// assert!(r.is_finite());
    /// ```
    #[must_use]
    pub fn at(&self, t: f64) -> ReferenceSample {
        let position_derivatives: [Vector3<f64>; 7] =
            core::array::from_fn(|k| self.position_derivative(t, k));
        let u = position_derivatives[2] - self.gravity;
        let u1 = position_derivatives[3];
        let u2 = position_derivatives[4];
        let s = u.norm();
        let s1 = u.dot(&u1) / s;
        let s2 = (u1.dot(&u1) + u.dot(&u2) - s1 * s1) / s;
        ReferenceSample {
            t,
            position_derivatives,
            world_from_reference: self.attitude(t),
            omega_derivatives: self.omega(t),
            specific_thrust: [s, s1, s2],
            gravity_world: self.gravity,
            order: ReferenceOrder::Full,
        }
    }
}

/// The closed form at every t, always of full order.
impl Reference for SyntheticReference {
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
