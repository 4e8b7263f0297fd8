//! Bindings of `fost_core::stats`.

use fost_core::stats;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

type Spectrum<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// Per-column (max, min, mean, std, tz) of `x` (n_t, n_ch) sampled every `dt` s: (n_ch, 5).
#[pyfunction]
fn summary<'py>(py: Python<'py>, x: PyReadonlyArray2<'py, f64>, dt: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let s = stats::summary(x.as_array(), dt).map_err(crate::error::to_pyerr)?;
    let out = ndarray::Array2::from_shape_fn((s.len(), 5), |(i, j)| match j {
        0 => s[i].max,
        1 => s[i].min,
        2 => s[i].mean,
        3 => s[i].std,
        _ => s[i].tz,
    });
    Ok(out.into_pyarray(py))
}

/// Welch PSD: (omega (rad/s), S (n_omega, n_ch) in unit^2 s/rad).
#[pyfunction]
fn welch<'py>(py: Python<'py>, x: PyReadonlyArray2<'py, f64>, dt: f64, nperseg: usize) -> PyResult<Spectrum<'py>> {
    let (w, s) = stats::welch(x.as_array(), dt, nperseg).map_err(crate::error::to_pyerr)?;
    Ok((w.into_pyarray(py), s.into_pyarray(py)))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(summary, m)?)?;
    m.add_function(wrap_pyfunction!(welch, m)?)
}
