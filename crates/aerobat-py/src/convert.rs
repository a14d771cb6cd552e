//! numpy arrays ↔ nalgebra values, with the shape and finiteness checks every entry point
//! shares. A rigid-body state is a flat float64 array: 13 entries (position_world, velocity_world,
//! the unit quaternion world_from_body as (w, x, y, z), omega_body) or 18 (the same with
//! world_from_body as a row-major 3×3 rotation matrix); a batch is N such rows.

use aerobat_core::{FiniteCheck, RigidBodyState};
use aerobat_so3::RotationDefect;
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2, PyArrayMethods};
use pyo3::prelude::*;

use crate::errors;

/// How far a quaternion's norm may be from 1 before it is refused (it is normalized).
const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;
/// How far RᵀR may be from the identity (max entry) before a rotation matrix is refused.
const ROTATION_TOLERANCE: f64 = 1e-6;

/// Any 1-D array-like as float64.
pub(crate) type Array1<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
/// Any 2-D array-like as float64.
pub(crate) type Array2<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// The entries of a 1-D array, all finite, of length `len` (any length if `None`).
pub(crate) fn finite_vec(name: &str, array: &Array1<'_>, len: Option<usize>) -> PyResult<Vec<f64>> {
    let view = array.as_array();
    if let Some(n) = len
        && view.len() != n
    {
        return Err(errors::input(
            name,
            format!("expected {n} entries, got {}", view.len()),
        ));
    }
    let values: Vec<f64> = view.iter().copied().collect();
    check_finite(name, &values)?;
    Ok(values)
}

/// Refuses NaN and infinite entries, naming the first.
pub(crate) fn check_finite(name: &str, values: &[f64]) -> PyResult<()> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(errors::input(
            name,
            format!("entry {i} is {} (not finite)", values[i]),
        )),
    }
}

/// A finite 3-vector.
pub(crate) fn vector3(name: &str, array: &Array1<'_>) -> PyResult<Vector3<f64>> {
    let v = finite_vec(name, array, Some(3))?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// A finite scalar.
pub(crate) fn finite(name: &str, value: f64) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(errors::input(name, format!("{value} is not finite")))
    }
}

/// A finite 3×3 matrix from a (3, 3) array.
pub(crate) fn matrix3(name: &str, array: &Array2<'_>) -> PyResult<Matrix3<f64>> {
    let view = array.as_array();
    if view.shape() != [3, 3] {
        return Err(errors::input(
            name,
            format!("expected shape (3, 3), got {:?}", view.shape()),
        ));
    }
    let m = Matrix3::from_fn(|i, j| view[[i, j]]);
    check_finite(name, m.as_slice())?;
    Ok(m)
}

/// A rigid-body state from its 13 or 18 entries (module docs), or why they are not one.
///
/// The batch path runs this once per lane, so the checks are the cheap ones: one branch-free
/// finiteness pass, and for a rotation matrix [`RotationDefect`] (written out entry by entry).
#[inline(always)]
pub(crate) fn parse_state(s: &[f64]) -> Result<RigidBodyState, String> {
    let mut check = FiniteCheck::new();
    // The two lengths as arrays, so the check is unrolled (the slice loop is not).
    match s.len() {
        13 => check.slice::<f64>(s.first_chunk::<13>().expect("13 entries")),
        18 => check.slice::<f64>(s.first_chunk::<18>().expect("18 entries")),
        _ => check.slice(s),
    };
    if !check.all_finite() {
        let i = s
            .iter()
            .position(|x| !x.is_finite())
            .expect("the check saw a non-finite entry");
        return Err(format!("entry {i} is {} (not finite)", s[i]));
    }
    let v3 = |i: usize| Vector3::new(s[i], s[i + 1], s[i + 2]);
    let (world_from_body, omega_at) = match s.len() {
        13 => {
            let q = Quaternion::new(s[6], s[7], s[8], s[9]);
            let norm = q.norm();
            if !((norm - 1.0).abs() <= QUATERNION_NORM_TOLERANCE) {
                return Err(format!(
                    "the quaternion (w, x, y, z) at entries 6..10 has norm {norm}, not 1"
                ));
            }
            (UnitQuaternion::new_normalize(q).to_rotation_matrix(), 10)
        }
        18 => {
            let m: &[f64; 9] = s[6..15].try_into().expect("18 entries");
            let matrix = Matrix3::from_row_slice(m);
            let defect = RotationDefect::of(&matrix);
            if !defect.is_rotation(ROTATION_TOLERANCE) {
                return Err(format!(
                    "entries 6..15 (world_from_body, row-major) are not a rotation (|RᵀR − I| = {:e}, det {:.3})",
                    defect.orthonormality, defect.determinant
                ));
            }
            (Rotation3::from_matrix_unchecked(matrix), 15)
        }
        n => {
            return Err(format!(
                "a state has 13 entries (position, velocity, quaternion w x y z, omega_body) or 18 (rotation matrix row-major instead of the quaternion), got {n}"
            ));
        }
    };
    Ok(RigidBodyState::new(
        v3(0),
        v3(3),
        world_from_body,
        v3(omega_at),
    ))
}

/// A rigid-body state from its entries, an `InputError` naming `name` if they are not one.
pub(crate) fn state_from_slice(name: &str, s: &[f64]) -> PyResult<RigidBodyState> {
    parse_state(s).map_err(|message| errors::input(name, message))
}

/// A rigid-body state from a 1-D array.
pub(crate) fn state(name: &str, array: &Array1<'_>) -> PyResult<RigidBodyState> {
    let view = array.as_array();
    match view.as_slice() {
        Some(s) => state_from_slice(name, s),
        None => state_from_slice(name, &view.iter().copied().collect::<Vec<_>>()),
    }
}

/// A 3-vector as a numpy array.
pub(crate) fn vec3<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A 3×3 matrix as a (3, 3) numpy array.
pub(crate) fn mat3<'py>(py: Python<'py>, m: &Matrix3<f64>) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).expect("three rows of three")
}

/// Rows of equal length as a 2-D numpy array.
pub(crate) fn rows<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    PyArray1::from_vec(py, flat)
        .reshape([rows.len(), N])
        .expect("the length is rows × N")
}
