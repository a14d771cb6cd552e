//! The mixer: the allocation together with per-rotor force limits [F_min, F_max] and a
//! saturation policy that decides which part of a commanded wrench to give up when the exact
//! rotor forces A⁻¹w leave the box.
//!
//! The default policy, [`SaturationPolicy::Prioritized`], is the priority order real flight
//! stacks use (yaw authority is the cheapest to lose, since yaw torque comes from small
//! reaction torques while thrust and roll/pitch keep the vehicle in the air):
//! 1. exact: F = A⁻¹w if it lies in the box (then the applied wrench is the command, bit for
//!    bit);
//! 2. yaw reduced: keep f, τˣ, τʸ exactly and move τᶻ as little as possible — the forces are
//!    affine in τᶻ, F(s) = A⁻¹[f, τˣ, τʸ, 0] + s·A⁻¹e₄, so the feasible s form an interval
//!    and s is the command clamped into it;
//! 3. least squares: if no τᶻ makes (f, τˣ, τʸ) feasible, the closest feasible (f, τˣ, τʸ) in
//!    the weighted norm w_f²Δf² + (w_rp/ℓ)²(Δτˣ² + Δτʸ²) (ℓ the arm length, so torque errors
//!    count as forces at the rotors) — a box-constrained least-squares problem in four
//!    variables, solved exactly by enumerating the 3⁴ − 1 active sets — and then step 2 again
//!    for the yaw torque along the remaining one-dimensional freedom.
//!
//! Every policy returns forces inside the box (a final clamp removes rounding) and reports the
//! largest violation of the unconstrained allocation as `saturation`. Unlimited rotors (the
//! default, the paper's ideal case) always take step 1.

use aerobat_core::{Actuation, Wrench};
use nalgebra::{Matrix3x4, Matrix4, Vector3, Vector4};

use crate::PlantError;
use crate::allocation::Allocation;

/// Per-rotor force limits F_min ≤ F_i ≤ F_max, N (the same for all four rotors).
///
/// # Example
/// ```
/// use aerobat_plant::{PlantError, RotorLimits};
/// let limits = RotorLimits::new(0.0, 8.0)?;
/// assert!(limits.contains(4.0) && !limits.contains(-0.1));
/// assert!(matches!(RotorLimits::new(8.0, 0.0), Err(PlantError::InvalidLimits { .. })));
/// # Ok::<(), PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorLimits {
    min: f64,
    max: f64,
}

impl Default for RotorLimits {
    /// [`RotorLimits::UNLIMITED`].
    fn default() -> Self {
        Self::UNLIMITED
    }
}

impl RotorLimits {
    /// No limits, (−∞, ∞): the paper's ideal actuators.
    pub const UNLIMITED: Self = Self {
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
    };

    /// Limits [min, max] in N; either may be infinite (one-sided limits), min < max.
    ///
    /// # Example
    /// ```
    /// let limits = aerobat_plant::RotorLimits::new(0.0, f64::INFINITY)?;
    /// assert_eq!(limits.clamp(-1.0), 0.0);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn new(min: f64, max: f64) -> Result<Self, PlantError> {
        if min.is_nan() {
            return Err(PlantError::NonFinite {
                name: "rotor_force_min",
            });
        }
        if max.is_nan() {
            return Err(PlantError::NonFinite {
                name: "rotor_force_max",
            });
        }
        if !(min < max) || min == f64::INFINITY || max == f64::NEG_INFINITY {
            return Err(PlantError::InvalidLimits { min, max });
        }
        Ok(Self { min, max })
    }

    /// Realistic limits of the reference vehicle: [0, 8] N per rotor (propellers do not
    /// reverse; 32 N total ≈ 4× the 0.8 kg vehicle's weight, a typical thrust-to-weight ratio).
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_plant::RotorLimits::reference().max(), 8.0);
    /// ```
    #[must_use]
    pub fn reference() -> Self {
        Self { min: 0.0, max: 8.0 }
    }

    /// F_min, N.
    #[must_use]
    #[inline]
    pub fn min(&self) -> f64 {
        self.min
    }

    /// F_max, N.
    #[must_use]
    #[inline]
    pub fn max(&self) -> f64 {
        self.max
    }

    /// `true` for (−∞, ∞).
    #[must_use]
    #[inline]
    pub fn is_unlimited(&self) -> bool {
        self.min == f64::NEG_INFINITY && self.max == f64::INFINITY
    }

    /// `true` when F_min ≤ `force` ≤ F_max (false for NaN).
    #[must_use]
    #[inline]
    pub fn contains(&self, force: f64) -> bool {
        self.min <= force && force <= self.max
    }

    /// `force` clamped into [F_min, F_max] (never panics; NaN stays NaN).
    #[must_use]
    #[inline]
    pub fn clamp(&self, force: f64) -> f64 {
        if force < self.min {
            self.min
        } else if force > self.max {
            self.max
        } else {
            force
        }
    }

    /// By how much `force` lies outside the limits, N (0 inside).
    #[must_use]
    #[inline]
    pub fn violation(&self, force: f64) -> f64 {
        (self.min - force).max(force - self.max).max(0.0)
    }
}

/// What to give up when the exact rotor forces leave the box (module docs give the details).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SaturationPolicy {
    /// Exact, else keep (f, τˣ, τʸ) and reduce yaw torque minimally, else the weighted
    /// least-squares (f, τˣ, τʸ) followed by the minimal yaw change. Weights must be finite
    /// and positive; torque errors are divided by the arm length before weighting.
    Prioritized {
        /// Weight w_f of the thrust error.
        thrust_weight: f64,
        /// Weight w_rp of the roll and pitch torque errors (per arm length).
        roll_pitch_weight: f64,
    },
    /// Clamp each rotor force of A⁻¹w into the box independently (no priorities; the naive
    /// baseline, which changes thrust, roll, pitch and yaw at once).
    Clamp,
}

impl Default for SaturationPolicy {
    /// `Prioritized` with equal thrust and roll/pitch weights.
    fn default() -> Self {
        Self::Prioritized {
            thrust_weight: 1.0,
            roll_pitch_weight: 1.0,
        }
    }
}

/// Which step of the policy produced the rotor forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SaturationStage {
    /// A⁻¹w lay in the box; the command is applied exactly.
    Exact,
    /// Thrust and roll/pitch torque kept exactly, yaw torque moved as little as possible.
    YawReduced,
    /// Thrust and roll/pitch torque had to give: weighted least squares, then minimal yaw change.
    LeastSquares,
    /// Each rotor force clamped (the `Clamp` policy, or a fallback that should not happen).
    Clamped,
    /// The command was not finite; forces and wrench are NaN so the simulator's finiteness
    /// check reports it.
    NonFinite,
}

/// The result of mixing one command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mix {
    /// Applied wrench, rotor forces (inside the limits) and saturation amount.
    pub actuation: Actuation,
    /// Which step of the policy produced them.
    pub stage: SaturationStage,
}

/// Which bound an active-set candidate holds a rotor force at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Bound {
    Free,
    Lower,
    Upper,
}

/// One active set of the box-constrained least-squares problem: the bounds and the inverse of
/// the system whose solution is the minimizer on that face.
#[derive(Debug, Clone, PartialEq)]
struct Candidate {
    bounds: [Bound; 4],
    solve: Matrix4<f64>,
}

/// Allocation + rotor limits + saturation policy: turns a commanded wrench into rotor forces
/// inside the limits and the wrench they produce.
///
/// # Example
/// ```
/// use aerobat_core::Wrench;
/// use aerobat_plant::{Allocation, Mixer, RotorLimits, SaturationPolicy, SaturationStage};
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let mixer = Mixer::new(Allocation::plus(0.17, 0.016)?, RotorLimits::reference(), SaturationPolicy::default())?;
/// // Hover thrust with far more yaw torque than the rotors can make: yaw gives way first.
/// let mix = mixer.mix(&Wrench::new(7.848, Vector3::new(0.0, 0.0, 1.0)));
/// assert_eq!(mix.stage, SaturationStage::YawReduced);
/// assert_relative_eq!(mix.actuation.wrench.thrust, 7.848, epsilon = 1e-12);
/// assert_relative_eq!(mix.actuation.wrench.torque_body.z, 0.016 * 7.848, epsilon = 1e-12);
/// assert!(mix.actuation.is_saturated());
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Mixer {
    allocation: Allocation,
    limits: RotorLimits,
    policy: SaturationPolicy,
    /// W·B: the first three rows of A scaled by the policy weights.
    weighted_rows: Matrix3x4<f64>,
    /// diag W.
    weights: Vector3<f64>,
    /// The active sets with a nonsingular free block and finite bounds.
    candidates: Box<[Candidate]>,
}

impl Mixer {
    /// A mixer; fails on non-finite or non-positive policy weights.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Allocation, Mixer, PlantError, RotorLimits, SaturationPolicy};
    /// let bad = SaturationPolicy::Prioritized { thrust_weight: 0.0, roll_pitch_weight: 1.0 };
    /// assert!(matches!(
    ///     Mixer::new(Allocation::x(0.17, 0.016)?, RotorLimits::reference(), bad),
    ///     Err(PlantError::NonPositive { name: "thrust_weight", .. })
    /// ));
    /// # Ok::<(), PlantError>(())
    /// ```
    pub fn new(
        allocation: Allocation,
        limits: RotorLimits,
        policy: SaturationPolicy,
    ) -> Result<Self, PlantError> {
        let (thrust_weight, roll_pitch_weight) = match policy {
            SaturationPolicy::Prioritized {
                thrust_weight,
                roll_pitch_weight,
            } => {
                crate::allocation::check_positive("thrust_weight", thrust_weight)?;
                crate::allocation::check_positive("roll_pitch_weight", roll_pitch_weight)?;
                (thrust_weight, roll_pitch_weight)
            }
            SaturationPolicy::Clamp => (1.0, 1.0),
        };
        let arm = allocation
            .characteristic_arm_length()
            .max(f64::MIN_POSITIVE);
        let weights = Vector3::new(
            thrust_weight,
            roll_pitch_weight / arm,
            roll_pitch_weight / arm,
        );
        let weighted_rows =
            nalgebra::Matrix3::from_diagonal(&weights) * allocation.matrix().fixed_rows::<3>(0);
        let candidates =
            if matches!(policy, SaturationPolicy::Prioritized { .. }) && !limits.is_unlimited() {
                build_candidates(&weighted_rows, &limits)
            } else {
                Box::default()
            };
        Ok(Self {
            allocation,
            limits,
            policy,
            weighted_rows,
            weights,
            candidates,
        })
    }

    /// A mixer without limits: every command is applied exactly.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::Wrench;
    /// use aerobat_plant::{Allocation, Mixer};
    /// let alloc = Allocation::plus(0.17, 0.016)?;
    /// let w = Wrench::thrust_only(-100.0);
    /// assert_eq!(Mixer::unlimited(alloc).mix(&w).actuation.rotor_forces, alloc.forces_from_wrench(&w));
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn unlimited(allocation: Allocation) -> Self {
        Self::new(
            allocation,
            RotorLimits::UNLIMITED,
            SaturationPolicy::default(),
        )
        .expect("the default policy has valid weights")
    }

    /// The allocation.
    #[must_use]
    pub fn allocation(&self) -> &Allocation {
        &self.allocation
    }

    /// The rotor limits.
    #[must_use]
    pub fn limits(&self) -> &RotorLimits {
        &self.limits
    }

    /// The saturation policy.
    #[must_use]
    pub fn policy(&self) -> &SaturationPolicy {
        &self.policy
    }

    /// Mixes a commanded wrench into rotor forces inside the limits (module docs give the
    /// policy). Does not allocate or panic; a non-finite command yields NaN forces and wrench.
    ///
    /// # Example
    /// ```
    /// use aerobat_core::Wrench;
    /// use aerobat_plant::{Allocation, Mixer, RotorLimits, SaturationPolicy, SaturationStage};
    /// use approx::assert_relative_eq;
    /// let mixer = Mixer::new(Allocation::plus(0.17, 0.016)?, RotorLimits::reference(), SaturationPolicy::default())?;
    /// let mix = mixer.mix(&Wrench::thrust_only(40.0)); // more than 4 × 8 N
    /// assert_eq!(mix.stage, SaturationStage::LeastSquares);
    /// assert_relative_eq!(mix.actuation.wrench.thrust, 32.0, epsilon = 1e-12);
    /// assert_relative_eq!(mix.actuation.saturation, 2.0, epsilon = 1e-12);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn mix(&self, wrench_cmd: &Wrench) -> Mix {
        if !wrench_cmd.is_finite() {
            return Mix {
                actuation: Actuation {
                    wrench: Wrench::new(f64::NAN, Vector3::repeat(f64::NAN)),
                    rotor_forces: [f64::NAN; 4],
                    saturation: f64::NAN,
                },
                stage: SaturationStage::NonFinite,
            };
        }
        let exact = self.allocation.forces_from_wrench(wrench_cmd);
        let saturation = exact
            .iter()
            .map(|&f| self.limits.violation(f))
            .fold(0.0, f64::max);
        if exact.iter().all(|&f| self.limits.contains(f)) {
            return Mix {
                actuation: Actuation {
                    wrench: *wrench_cmd,
                    rotor_forces: exact,
                    saturation: 0.0,
                },
                stage: SaturationStage::Exact,
            };
        }
        let thrust_roll_pitch = Vector3::new(
            wrench_cmd.thrust,
            wrench_cmd.torque_body.x,
            wrench_cmd.torque_body.y,
        );
        let yaw_cmd = wrench_cmd.torque_body.z;
        let (forces, stage) = match self.policy {
            SaturationPolicy::Clamp => (exact, SaturationStage::Clamped),
            SaturationPolicy::Prioritized { .. } => {
                if let Some(f) = self.closest_yaw(&thrust_roll_pitch, yaw_cmd) {
                    (f, SaturationStage::YawReduced)
                } else if let Some(f) = self.least_squares(&thrust_roll_pitch) {
                    let achieved = self.allocation.matrix().fixed_rows::<3>(0) * Vector4::from(f);
                    (
                        self.closest_yaw(&achieved, yaw_cmd).unwrap_or(f),
                        SaturationStage::LeastSquares,
                    )
                } else {
                    (exact, SaturationStage::Clamped)
                }
            }
        };
        let rotor_forces = forces.map(|f| self.limits.clamp(f));
        Mix {
            actuation: Actuation {
                wrench: self.allocation.wrench_from_forces(&rotor_forces),
                rotor_forces,
                saturation,
            },
            stage,
        }
    }

    /// Step 2: the forces of (f, τˣ, τʸ, s) with s the yaw torque closest to `yaw_cmd` for
    /// which they lie in the box, or `None` when no s does.
    fn closest_yaw(&self, thrust_roll_pitch: &Vector3<f64>, yaw_cmd: f64) -> Option<[f64; 4]> {
        let inv = self.allocation.inverse();
        let base = inv.fixed_columns::<3>(0) * thrust_roll_pitch;
        let yaw = inv.column(3);
        let (lo, hi) = (self.limits.min, self.limits.max);
        let mut s_lo = f64::NEG_INFINITY;
        let mut s_hi = f64::INFINITY;
        for i in 0..4 {
            let (b, n) = (base[i], yaw[i]);
            if n > 0.0 {
                s_lo = s_lo.max((lo - b) / n);
                s_hi = s_hi.min((hi - b) / n);
            } else if n < 0.0 {
                s_lo = s_lo.max((hi - b) / n);
                s_hi = s_hi.min((lo - b) / n);
            } else if !self.limits.contains(b) {
                return None;
            }
        }
        if !(s_lo <= s_hi) {
            return None;
        }
        let s = yaw_cmd.max(s_lo).min(s_hi);
        let f = base + yaw * s;
        Some([f[0], f[1], f[2], f[3]])
    }

    /// Step 3: the forces in the box minimizing ‖W(B·F − u)‖², by enumerating active sets.
    fn least_squares(&self, thrust_roll_pitch: &Vector3<f64>) -> Option<[f64; 4]> {
        let target = self.weights.component_mul(thrust_roll_pitch);
        let gradient_rhs = self.weighted_rows.transpose() * target;
        let (lo, hi) = (self.limits.min, self.limits.max);
        let scale = 1.0
            + [lo, hi]
                .iter()
                .filter(|b| b.is_finite())
                .fold(0.0_f64, |m, b| m.max(b.abs()));
        let tolerance = 1e-10 * scale;
        let mut best: Option<([f64; 4], f64)> = None;
        for candidate in &self.candidates {
            let mut rhs = Vector4::zeros();
            for i in 0..4 {
                rhs[i] = match candidate.bounds[i] {
                    Bound::Free => gradient_rhs[i],
                    Bound::Lower => lo,
                    Bound::Upper => hi,
                };
            }
            let f = candidate.solve * rhs;
            let feasible = (0..4).all(|i| {
                candidate.bounds[i] != Bound::Free
                    || (f[i] >= lo - tolerance && f[i] <= hi + tolerance)
            });
            if !feasible {
                continue;
            }
            let cost = (self.weighted_rows * f - target).norm_squared();
            if best.is_none_or(|(_, c)| cost < c) {
                best = Some(([f[0], f[1], f[2], f[3]], cost));
            }
        }
        best.map(|(f, _)| f)
    }
}

/// The active sets (each rotor free, at F_min or at F_max; not all free) whose bounds are
/// finite and whose free block of H = (WB)ᵀ(WB) is nonsingular, with the inverse of the system
/// [rows of H for free rotors; unit rows for fixed ones].
fn build_candidates(weighted_rows: &Matrix3x4<f64>, limits: &RotorLimits) -> Box<[Candidate]> {
    let hessian = weighted_rows.transpose() * weighted_rows;
    let mut out = Vec::new();
    for code in 1..81_u32 {
        let mut bounds = [Bound::Free; 4];
        let mut rest = code;
        for b in &mut bounds {
            *b = match rest % 3 {
                0 => Bound::Free,
                1 => Bound::Lower,
                _ => Bound::Upper,
            };
            rest /= 3;
        }
        let infinite = bounds.iter().any(|b| match b {
            Bound::Free => false,
            Bound::Lower => !limits.min.is_finite(),
            Bound::Upper => !limits.max.is_finite(),
        });
        if infinite {
            continue;
        }
        let mut system = Matrix4::identity();
        let mut diagonal_product = 1.0;
        for i in 0..4 {
            if bounds[i] == Bound::Free {
                system.set_row(i, &hessian.row(i));
                diagonal_product *= hessian[(i, i)];
            }
        }
        // det(system) = det of the free block of H ≤ Π H_ii (Hadamard, H ⪰ 0).
        if !(system.determinant() > 1e-10 * diagonal_product) {
            continue;
        }
        if let Some(solve) = system.try_inverse() {
            out.push(Candidate { bounds, solve });
        }
    }
    out.into_boxed_slice()
}

#[cfg(test)]
mod tests;
