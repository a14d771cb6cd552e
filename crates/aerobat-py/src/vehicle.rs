//! `aerobat.Vehicle`: validated vehicle parameters (mass, inertia, rotor geometry, rotor
//! limits) — the controller's model and the allocation that turns its wrench into rotor forces.

use aerobat_core::RigidBodyParams;
use aerobat_plant::{
    Allocation, Layout, Mixer, QuadrotorParams, RotorGeometry, RotorLimits, SaturationPolicy,
};
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{self, Array1, Array2};
use crate::errors;

/// A quadrotor: mass (kg), inertia (kg·m², body), four rotors (positions in body coordinates,
/// reaction-torque factors c_i in m: rotor i adds c_i·F_i to τ_z) and per-rotor force limits (N).
/// Rotor numbering and signs are those of docs/conventions.md.
#[pyclass(module = "aerobat", frozen)]
#[derive(Debug, Clone)]
pub struct Vehicle {
    pub(crate) params: QuadrotorParams,
}

fn plan_err(e: impl std::fmt::Display) -> PyErr {
    errors::plan(e)
}

impl Vehicle {
    fn build(
        mass: f64,
        inertia: nalgebra::Matrix3<f64>,
        geometry: RotorGeometry,
        rotor_force_min: f64,
        rotor_force_max: f64,
    ) -> PyResult<Self> {
        let rigid_body = RigidBodyParams::new(mass, inertia).map_err(plan_err)?;
        let allocation = Allocation::from_geometry(geometry).map_err(plan_err)?;
        let limits = RotorLimits::new(rotor_force_min, rotor_force_max).map_err(plan_err)?;
        let mixer =
            Mixer::new(allocation, limits, SaturationPolicy::default()).map_err(plan_err)?;
        Ok(Self {
            params: QuadrotorParams::new(rigid_body, mixer),
        })
    }

    pub(crate) fn rigid_body(&self) -> RigidBodyParams {
        *self.params.rigid_body()
    }
}

#[pymethods]
impl Vehicle {
    /// A vehicle with a standard rotor layout: `layout` "plus" (the paper's) or "x",
    /// `arm_length` a (m), `torque_coefficient` b (m), rotor forces limited to
    /// [`rotor_force_min`, `rotor_force_max`] N (unlimited by default).
    #[new]
    #[pyo3(signature = (mass, inertia, layout="plus", arm_length=0.17, torque_coefficient=0.016, rotor_force_min=f64::NEG_INFINITY, rotor_force_max=f64::INFINITY))]
    fn new(
        mass: f64,
        inertia: Array2<'_>,
        layout: &str,
        arm_length: f64,
        torque_coefficient: f64,
        rotor_force_min: f64,
        rotor_force_max: f64,
    ) -> PyResult<Self> {
        let layout = match layout {
            "plus" | "+" => Layout::Plus,
            "x" => Layout::X,
            other => {
                return Err(errors::input(
                    "layout",
                    format!("unknown layout `{other}`; allowed: plus, x"),
                ));
            }
        };
        let inertia = convert::matrix3("inertia", &inertia)?;
        let geometry =
            RotorGeometry::layout(layout, arm_length, torque_coefficient).map_err(plan_err)?;
        Self::build(mass, inertia, geometry, rotor_force_min, rotor_force_max)
    }

    /// The reference vehicle of docs/conventions.md (m = 0.8 kg, Θ = diag(0.005, 0.005, 0.009),
    /// "+" layout, a = 0.17 m, b = 0.016 m, unlimited rotors).
    #[staticmethod]
    fn reference() -> Self {
        Self {
            params: QuadrotorParams::reference(),
        }
    }

    /// A vehicle from any four rotors: `rotor_positions` (4, 3) in body coordinates (m),
    /// `torque_factors` (4,) c_i (m; +b for a clockwise propeller seen from above).
    #[staticmethod]
    #[pyo3(signature = (mass, inertia, rotor_positions, torque_factors, rotor_force_min=f64::NEG_INFINITY, rotor_force_max=f64::INFINITY))]
    fn from_rotors(
        mass: f64,
        inertia: Array2<'_>,
        rotor_positions: Array2<'_>,
        torque_factors: Array1<'_>,
        rotor_force_min: f64,
        rotor_force_max: f64,
    ) -> PyResult<Self> {
        let inertia = convert::matrix3("inertia", &inertia)?;
        let p = rotor_positions.as_array();
        if p.shape() != [4, 3] {
            return Err(errors::input(
                "rotor_positions",
                format!("expected shape (4, 3), got {:?}", p.shape()),
            ));
        }
        let positions_body: [Vector3<f64>; 4] =
            core::array::from_fn(|i| Vector3::new(p[[i, 0]], p[[i, 1]], p[[i, 2]]));
        convert::check_finite(
            "rotor_positions",
            &positions_body
                .iter()
                .flat_map(|v| v.iter().copied())
                .collect::<Vec<_>>(),
        )?;
        let c = convert::finite_vec("torque_factors", &torque_factors, Some(4))?;
        let geometry = RotorGeometry {
            positions_body,
            torque_factors: [c[0], c[1], c[2], c[3]],
        };
        Self::build(mass, inertia, geometry, rotor_force_min, rotor_force_max)
    }

    /// Mass, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.params.rigid_body().mass()
    }

    /// Inertia in body coordinates, kg·m², (3, 3).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        convert::mat3(py, self.params.rigid_body().inertia())
    }

    /// Rotor hub positions, body coordinates, m, (4, 3).
    #[getter]
    fn rotor_positions<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let g = self.params.allocation().geometry();
        let rows: Vec<[f64; 3]> = g.positions_body.iter().map(|p| [p.x, p.y, p.z]).collect();
        convert::rows(py, &rows)
    }

    /// Reaction-torque factors c_i, m, (4,).
    #[getter]
    fn torque_factors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.params.allocation().geometry().torque_factors)
    }

    /// The allocation matrix A, [f, τˣ, τʸ, τᶻ] = A·F, (4, 4).
    #[getter]
    fn allocation_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let a = self.params.allocation().matrix();
        let rows: Vec<[f64; 4]> = (0..4)
            .map(|i| core::array::from_fn(|j| a[(i, j)]))
            .collect();
        convert::rows(py, &rows)
    }

    /// (F_min, F_max) per rotor, N.
    #[getter]
    fn rotor_force_limits(&self) -> (f64, f64) {
        let l = self.params.mixer().limits();
        (l.min(), l.max())
    }

    fn __repr__(&self) -> String {
        let rb = self.params.rigid_body();
        let (lo, hi) = self.rotor_force_limits();
        format!(
            "Vehicle(mass={}, inertia_diagonal=({}, {}, {}), rotor_force_limits=({lo}, {hi}))",
            rb.mass(),
            rb.inertia()[(0, 0)],
            rb.inertia()[(1, 1)],
            rb.inertia()[(2, 2)]
        )
    }
}
