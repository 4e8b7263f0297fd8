//! pyo3 bindings of fost-core, built by maturin as `fost._core`.
//!
//! This crate only converts: numpy views in, owned arrays out, core errors to Python
//! exceptions. Each area of the core has one file here with a `register` function.

use pyo3::prelude::*;

mod convert;
mod error;

mod coupled;
mod cummins;
mod ensemble;
mod far_field_drift;
mod kernel;
mod mooring;
mod rao;
mod slosh;
mod statespace;
mod stats;
mod waves;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    rao::register(m)?;
    kernel::register(m)?;
    statespace::register(m)?;
    waves::register(m)?;
    cummins::register(m)?;
    coupled::register(m)?;
    slosh::register(m)?;
    stats::register(m)?;
    ensemble::register(m)?;
    mooring::register(m)?;
    far_field_drift::register(m)?;
    Ok(())
}
