//! Bindings of `fost_core::stats`.

use fost_core::stats;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

type Spectrum<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// The columns of a summary table, in order (the one definition of its layout): maximum,
/// minimum, mean, standard deviation and mean zero up-crossing period of a channel.
pub const SUMMARY_STATS: [&str; 5] = ["max", "min", "mean", "std", "tz"];

/// One channel's summary as a table row, columns [`SUMMARY_STATS`].
pub fn summary_row(s: &stats::Summary) -> [f64; 5] {
    [s.max, s.min, s.mean, s.std, s.tz]
}

/// Per-column summary of `x` (n_t, n_ch) sampled every `dt` s: (n_ch, 5), columns
/// [`SUMMARY_STATS`].
#[pyfunction]
fn summary<'py>(py: Python<'py>, x: PyReadonlyArray2<'py, f64>, dt: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let s = stats::summary(x.as_array(), dt).map_err(crate::error::to_pyerr)?;
    let out = ndarray::Array2::from_shape_fn((s.len(), SUMMARY_STATS.len()), |(i, j)| summary_row(&s[i])[j]);
    Ok(out.into_pyarray(py))
}

/// Welch PSD: (omega (rad/s), S (n_omega, n_ch) in unit^2 s/rad).
#[pyfunction]
fn welch<'py>(py: Python<'py>, x: PyReadonlyArray2<'py, f64>, dt: f64, nperseg: usize) -> PyResult<Spectrum<'py>> {
    let (w, s) = stats::welch(x.as_array(), dt, nperseg).map_err(crate::error::to_pyerr)?;
    Ok((w.into_pyarray(py), s.into_pyarray(py)))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SUMMARY_STATS", pyo3::types::PyTuple::new(m.py(), SUMMARY_STATS)?)?;
    m.add_function(wrap_pyfunction!(summary, m)?)?;
    m.add_function(wrap_pyfunction!(welch, m)?)
}
