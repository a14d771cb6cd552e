//! The extension module `aerobat._aerobat` behind the Python package `aerobat`
//! (crates/aerobat-py/python/aerobat): vehicles, references and samples, the controllers with
//! `evaluate`, the zero-order-hold update and `evaluate_batch`, with numpy arrays in and out and
//! every Rust error raised as an exception of `aerobat._errors`; whole flights and campaign shards
//! of a scenario (`scenario.rs`). A thin translation: the
//! algorithms are the library crates'.

mod controller;
mod convert;
mod errors;
mod pool;
mod reference;
mod scenario;
mod vehicle;

use pyo3::prelude::*;

/// The module's classes and functions.
#[pymodule]
fn _aerobat(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<reference::Trajectory>()?;
    m.add_class::<reference::Yaw>()?;
    m.add_class::<reference::Heading>()?;
    m.add_class::<reference::Reference>()?;
    m.add_class::<reference::Sample>()?;
    m.add_class::<reference::Samples>()?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<controller::Command>()?;
    m.add_class::<controller::CommandBatch>()?;
    m.add_function(wrap_pyfunction!(scenario::_fly, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_campaign_shard, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_campaign_summary, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_campaign_defaults, m)?)?;
    Ok(())
}
