//! Rust errors as the Python exceptions of `aerobat._errors`: each raise imports the class from
//! that module (so Python code can subclass-check them like any other exception) and sets the
//! typed fields of the Rust error as attributes (`key`, `margin`, `t`, `singularity`, `index`).

use aerobat_core::{ControlError, ReferenceError, Singularity};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// An exception of `aerobat._errors` by class name, with its message and attributes.
pub(crate) fn raise(class: &str, message: String, attributes: &[(&str, Attr)]) -> PyErr {
    Python::attach(|py| match build(py, class, message.clone(), attributes) {
        Ok(err) => err,
        // Importing the package's own module can only fail in a broken installation.
        Err(import) => import,
    })
}

/// An attribute value of a raised exception.
pub(crate) enum Attr {
    Str(String),
    Float(f64),
    Int(usize),
}

fn build(
    py: Python<'_>,
    class: &str,
    message: String,
    attributes: &[(&str, Attr)],
) -> PyResult<PyErr> {
    let module = py.import("aerobat._errors")?;
    let exception = module.getattr(class)?.call1((message,))?;
    for (name, value) in attributes {
        match value {
            Attr::Str(s) => exception.setattr(*name, s)?,
            Attr::Float(x) => exception.setattr(*name, x)?,
            Attr::Int(i) => exception.setattr(*name, i)?,
        }
    }
    Ok(PyErr::from_value(exception))
}

/// A bad argument: `InputError` naming `key`.
pub(crate) fn input(key: &str, message: impl Into<String>) -> PyErr {
    let message = message.into();
    raise(
        "InputError",
        format!("{key}: {message}"),
        &[("key", Attr::Str(key.to_owned()))],
    )
}

/// A planning error (trajectory, heading, vehicle).
pub(crate) fn plan(error: impl std::fmt::Display) -> PyErr {
    raise("PlanError", error.to_string(), &[])
}

/// A reference that cannot be sampled.
pub(crate) fn reference(error: &ReferenceError) -> PyErr {
    let mut attributes = Vec::new();
    match *error {
        ReferenceError::FreeFall { t, margin }
        | ReferenceError::HeadingUndefined { t, margin, .. } => {
            attributes.push(("t", Attr::Float(t)));
            attributes.push(("margin", Attr::Float(margin)));
        }
        ReferenceError::NonFinite { t } => attributes.push(("t", Attr::Float(t))),
    }
    raise("ReferenceError", error.to_string(), &attributes)
}

/// The name of a singular set in Python.
pub(crate) fn singularity_name(s: Singularity) -> &'static str {
    match s {
        Singularity::FreeFall => "free-fall",
        Singularity::AntipodalThrust => "antipodal-thrust",
        Singularity::OrthogonalThrust => "orthogonal-thrust",
        Singularity::HorizontalThrust => "horizontal-thrust",
        Singularity::GimbalLock => "gimbal-lock",
        Singularity::HeadingUndefined => "heading-undefined",
    }
}

/// A controller's failure; `index` is the lane of a batch.
pub(crate) fn control(error: &ControlError, index: Option<usize>) -> PyErr {
    let lane = index.map_or(String::new(), |i| format!("lane {i}: "));
    let mut attributes = Vec::new();
    if let Some(i) = index {
        attributes.push(("index", Attr::Int(i)));
    }
    match *error {
        ControlError::Singular {
            singularity,
            margin,
        } => {
            attributes.push((
                "singularity",
                Attr::Str(singularity_name(singularity).into()),
            ));
            attributes.push(("margin", Attr::Float(margin)));
            raise(
                "SingularConfigurationError",
                format!("{lane}{error}"),
                &attributes,
            )
        }
        ControlError::ReferenceOrder { .. } | ControlError::NonFinite { .. } => {
            raise("ControlError", format!("{lane}{error}"), &attributes)
        }
    }
}

/// A dict from (name, value) pairs.
pub(crate) fn dict<'py>(
    py: Python<'py>,
    entries: &[(&str, Bound<'py, PyAny>)],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in entries {
        d.set_item(*k, v)?;
    }
    Ok(d)
}
