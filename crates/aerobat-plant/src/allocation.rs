//! Rotor allocation: the linear map A from the four rotor forces F = (F₁, …, F₄) to the wrench
//! (f, τ) = A·F, built from rotor positions and spin directions (torque of F e_z at p is
//! p × F e_z, reaction torque c_i F_i about e_z), the paper's "+" layout, the "x" layout, and its
//! inverse, factored once at construction.
//!
//! Rotor numbering (docs/conventions.md): "+" has rotor 1 at +a e_y, 2 at −a e_y, 3 at −a e_x, 4 at
//! +a e_x, rotors 1 and 2 clockwise (reaction torque +b), 3 and 4 counter-clockwise (−b); "x" is
//! the "+" layout turned by −45° about e_z: 1 front-left, 2 rear-right, 3 rear-left, 4
//! front-right, same spins.

use aerobat_core::Wrench;
use nalgebra::{Matrix4, Vector3, Vector4};

use crate::PlantError;

/// Smallest accepted reciprocal condition number of the row-scaled allocation matrix.
const MIN_RECIPROCAL_CONDITION: f64 = 1e-9;

/// A standard four-rotor layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Layout {
    /// The paper's layout: rotors on the body axes (1: +a e_y, 2: −a e_y, 3: −a e_x, 4: +a e_x).
    #[default]
    Plus,
    /// Rotors on the diagonals, the "+" layout turned by −45° about e_z (1: front-left,
    /// 2: rear-right, 3: rear-left, 4: front-right).
    X,
}

/// Spin direction of a propeller seen from above (from the +e_z side of the body, looking
/// down). The motor's reaction on the body opposes the propeller's spin: a clockwise propeller
/// (angular velocity along −e_z) pushes the body about +e_z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Spin {
    /// Clockwise seen from above: reaction torque +b·F about e_z.
    Clockwise,
    /// Counter-clockwise seen from above: reaction torque −b·F about e_z.
    CounterClockwise,
}

impl Spin {
    /// The sign of the reaction torque about e_z: +1 for clockwise, −1 for counter-clockwise.
    ///
    /// # Example
    /// ```
    /// assert_eq!(aerobat_plant::Spin::Clockwise.reaction_sign(), 1.0);
    /// ```
    #[must_use]
    pub fn reaction_sign(self) -> f64 {
        match self {
            Self::Clockwise => 1.0,
            Self::CounterClockwise => -1.0,
        }
    }
}

/// Where the four rotors sit and how much yaw torque each makes. Every rotor pushes along body
/// e_z (no canted rotors).
///
/// # Example
/// ```
/// use aerobat_plant::{Layout, RotorGeometry};
/// use approx::assert_relative_eq;
/// let g = RotorGeometry::layout(Layout::Plus, 0.17, 0.016)?;
/// assert_relative_eq!(g.positions_body[0].y, 0.17);
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorGeometry {
    /// Rotor hub positions relative to the center of mass, body coordinates, m.
    pub positions_body: [Vector3<f64>; 4],
    /// Reaction-torque factors c_i, m: rotor i adds c_i·F_i to τ_z (+b clockwise, −b
    /// counter-clockwise seen from above).
    pub torque_factors: [f64; 4],
}

impl RotorGeometry {
    /// A geometry from rotor positions (body coordinates, m), spin directions and the torque
    /// coefficient b > 0 (m, reaction torque per newton of thrust).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{RotorGeometry, Spin};
    /// use nalgebra::Vector3;
    /// let p = [Vector3::y() * 0.2, -Vector3::y() * 0.2, -Vector3::x() * 0.2, Vector3::x() * 0.2];
    /// let spins = [Spin::Clockwise, Spin::Clockwise, Spin::CounterClockwise, Spin::CounterClockwise];
    /// let g = RotorGeometry::from_spins(p, spins, 0.01)?;
    /// assert_eq!(g.torque_factors, [0.01, 0.01, -0.01, -0.01]);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn from_spins(
        positions_body: [Vector3<f64>; 4],
        spins: [Spin; 4],
        torque_coefficient: f64,
    ) -> Result<Self, PlantError> {
        check_positive("torque_coefficient", torque_coefficient)?;
        Ok(Self {
            positions_body,
            torque_factors: spins.map(|s| s.reaction_sign() * torque_coefficient),
        })
    }

    /// A standard layout with arm length a > 0 (m, center of mass to rotor hub) and torque
    /// coefficient b > 0 (m); numbering in the module docs and docs/conventions.md.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Layout, PlantError, RotorGeometry};
    /// assert!(matches!(
    ///     RotorGeometry::layout(Layout::X, 0.0, 0.016),
    ///     Err(PlantError::NonPositive { name: "arm_length", .. })
    /// ));
    /// ```
    pub fn layout(
        layout: Layout,
        arm_length: f64,
        torque_coefficient: f64,
    ) -> Result<Self, PlantError> {
        check_positive("arm_length", arm_length)?;
        let a = arm_length;
        let positions_body = match layout {
            Layout::Plus => [
                Vector3::new(0.0, a, 0.0),
                Vector3::new(0.0, -a, 0.0),
                Vector3::new(-a, 0.0, 0.0),
                Vector3::new(a, 0.0, 0.0),
            ],
            Layout::X => {
                let c = a * core::f64::consts::FRAC_1_SQRT_2;
                [
                    Vector3::new(c, c, 0.0),
                    Vector3::new(-c, -c, 0.0),
                    Vector3::new(-c, c, 0.0),
                    Vector3::new(c, -c, 0.0),
                ]
            }
        };
        Self::from_spins(
            positions_body,
            [
                Spin::Clockwise,
                Spin::Clockwise,
                Spin::CounterClockwise,
                Spin::CounterClockwise,
            ],
            torque_coefficient,
        )
    }

    /// The allocation matrix A with [f, τˣ, τʸ, τᶻ] = A·F: row 1 is (1, 1, 1, 1), rows 2–3 the
    /// x and y components of p_i × e_z = (p_iʸ, −p_iˣ, 0), row 4 the torque factors c_i.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Layout, RotorGeometry};
    /// let a = RotorGeometry::layout(Layout::Plus, 0.17, 0.016)?.allocation_matrix();
    /// assert_eq!(a[(1, 0)], 0.17);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    pub fn allocation_matrix(&self) -> Matrix4<f64> {
        let mut a = Matrix4::zeros();
        for (i, (p, c)) in self
            .positions_body
            .iter()
            .zip(self.torque_factors)
            .enumerate()
        {
            let arm = p.cross(&Vector3::z());
            a[(0, i)] = 1.0;
            a[(1, i)] = arm.x;
            a[(2, i)] = arm.y;
            a[(3, i)] = c;
        }
        a
    }
}

/// The allocation F ↦ (f, τ) = A·F and its inverse, validated and factored once.
///
/// # Example
/// ```
/// use aerobat_core::Wrench;
/// use aerobat_plant::Allocation;
/// use approx::assert_relative_eq;
/// use nalgebra::Vector3;
/// let alloc = Allocation::plus(0.17, 0.016)?;
/// let w = Wrench::new(7.848, Vector3::new(0.01, -0.02, 0.003));
/// let back = alloc.wrench_from_forces(&alloc.forces_from_wrench(&w));
/// assert_relative_eq!(back.thrust, w.thrust, epsilon = 1e-12);
/// assert_relative_eq!(back.torque_body, w.torque_body, epsilon = 1e-12);
/// # Ok::<(), aerobat_plant::PlantError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    geometry: RotorGeometry,
    matrix: Matrix4<f64>,
    inverse: Matrix4<f64>,
    characteristic_arm_length: f64,
}

impl Allocation {
    /// A standard layout with arm length a (m) and torque coefficient b (m), both > 0.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Allocation, Layout};
    /// use approx::assert_relative_eq;
    /// let alloc = Allocation::new(Layout::X, 0.17, 0.016)?;
    /// assert_relative_eq!(alloc.characteristic_arm_length(), 0.17, epsilon = 1e-15);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn new(
        layout: Layout,
        arm_length: f64,
        torque_coefficient: f64,
    ) -> Result<Self, PlantError> {
        Self::from_geometry(RotorGeometry::layout(
            layout,
            arm_length,
            torque_coefficient,
        )?)
    }

    /// The paper's "+" layout, det A = 8a²b.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::Allocation;
    /// use approx::assert_relative_eq;
    /// let alloc = Allocation::plus(0.17, 0.016)?;
    /// assert_relative_eq!(alloc.matrix().determinant(), 8.0 * 0.17 * 0.17 * 0.016, max_relative = 1e-12);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn plus(arm_length: f64, torque_coefficient: f64) -> Result<Self, PlantError> {
        Self::new(Layout::Plus, arm_length, torque_coefficient)
    }

    /// The "x" layout.
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::Allocation;
    /// let alloc = Allocation::x(0.17, 0.016)?;
    /// assert!(alloc.matrix()[(1, 0)] > 0.0 && alloc.matrix()[(2, 0)] < 0.0);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn x(arm_length: f64, torque_coefficient: f64) -> Result<Self, PlantError> {
        Self::new(Layout::X, arm_length, torque_coefficient)
    }

    /// Any four-rotor geometry; a singular one (e.g. all rotors spinning the same way, or all
    /// on one line) is a [`PlantError::SingularGeometry`].
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::{Allocation, PlantError, RotorGeometry, Spin};
    /// use nalgebra::Vector3;
    /// let p = [Vector3::y(), -Vector3::y(), -Vector3::x(), Vector3::x()];
    /// let same = RotorGeometry::from_spins(p, [Spin::Clockwise; 4], 0.01)?;
    /// assert!(matches!(Allocation::from_geometry(same), Err(PlantError::SingularGeometry { .. })));
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    pub fn from_geometry(geometry: RotorGeometry) -> Result<Self, PlantError> {
        if !geometry
            .positions_body
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
        {
            return Err(PlantError::NonFinite {
                name: "rotor position",
            });
        }
        if !geometry.torque_factors.iter().all(|c| c.is_finite()) {
            return Err(PlantError::NonFinite {
                name: "rotor torque factor",
            });
        }
        let matrix = geometry.allocation_matrix();
        let mut scaled = matrix;
        for mut row in scaled.row_iter_mut() {
            let m = row.amax();
            if m > 0.0 {
                row /= m;
            }
        }
        let sv = scaled.singular_values();
        let reciprocal_condition = if sv.max() > 0.0 {
            sv.min() / sv.max()
        } else {
            0.0
        };
        // `!(x >= y)` also rejects NaN.
        if !(reciprocal_condition >= MIN_RECIPROCAL_CONDITION) {
            return Err(PlantError::SingularGeometry {
                reciprocal_condition,
            });
        }
        let inverse = matrix.try_inverse().ok_or(PlantError::SingularGeometry {
            reciprocal_condition: 0.0,
        })?;
        let characteristic_arm_length = geometry
            .positions_body
            .iter()
            .map(|p| p.xy().norm())
            .sum::<f64>()
            / 4.0;
        Ok(Self {
            geometry,
            matrix,
            inverse,
            characteristic_arm_length,
        })
    }

    /// The geometry this allocation was built from.
    #[must_use]
    pub fn geometry(&self) -> &RotorGeometry {
        &self.geometry
    }

    /// A, with [f, τˣ, τʸ, τᶻ] = A·[F₁, F₂, F₃, F₄].
    #[must_use]
    pub fn matrix(&self) -> &Matrix4<f64> {
        &self.matrix
    }

    /// A⁻¹, computed at construction.
    #[must_use]
    pub fn inverse(&self) -> &Matrix4<f64> {
        &self.inverse
    }

    /// The mean horizontal distance of the rotors from the center of mass, m (a for "+" and
    /// "x"); the mixer divides torque errors by it to compare them with thrust errors.
    #[must_use]
    pub fn characteristic_arm_length(&self) -> f64 {
        self.characteristic_arm_length
    }

    /// The wrench (f, τ) = A·F of rotor forces F (N).
    ///
    /// # Example
    /// ```
    /// use aerobat_plant::Allocation;
    /// use approx::assert_relative_eq;
    /// let w = Allocation::plus(0.2, 0.01)?.wrench_from_forces(&[2.0, 1.0, 1.0, 1.0]);
    /// assert_relative_eq!(w.thrust, 5.0);
    /// assert_relative_eq!(w.torque_body.x, 0.2); // rotor 1 sits at +a e_y
    /// assert_relative_eq!(w.torque_body.z, 0.01);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    #[inline]
    pub fn wrench_from_forces(&self, forces: &[f64; 4]) -> Wrench {
        let w = self.matrix * Vector4::from(*forces);
        Wrench::new(w[0], Vector3::new(w[1], w[2], w[3]))
    }

    /// The rotor forces F = A⁻¹·(f, τ) (N) that produce `wrench` exactly (no limits).
    ///
    /// # Example
    /// ```
    /// use aerobat_core::Wrench;
    /// use aerobat_plant::Allocation;
    /// use approx::assert_relative_eq;
    /// let f = Allocation::plus(0.17, 0.016)?.forces_from_wrench(&Wrench::thrust_only(8.0));
    /// assert_relative_eq!(f[2], 2.0, epsilon = 1e-15);
    /// # Ok::<(), aerobat_plant::PlantError>(())
    /// ```
    #[must_use]
    #[inline]
    pub fn forces_from_wrench(&self, wrench: &Wrench) -> [f64; 4] {
        let f = self.inverse * wrench_vector(wrench);
        [f[0], f[1], f[2], f[3]]
    }
}

/// [f, τˣ, τʸ, τᶻ] as a 4-vector.
#[inline]
pub(crate) fn wrench_vector(w: &Wrench) -> Vector4<f64> {
    Vector4::new(w.thrust, w.torque_body.x, w.torque_body.y, w.torque_body.z)
}

/// `Ok` when `value` is finite and positive, the matching typed error otherwise.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), PlantError> {
    if !value.is_finite() {
        return Err(PlantError::NonFinite { name });
    }
    if value <= 0.0 {
        return Err(PlantError::NonPositive { name, value });
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests;
