//! Bindings of `fost_core::kernel` and `fost_core::statespace` (conversion only).

use crate::convert::detached;
use fost_core::kernel::quadrature::Interpolation;
use fost_core::kernel::{self, Method, Quadrature, Resample, Settings};
use fost_core::FostError;
use numpy::{IntoPyArray, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;

type Arr2<'py> = Bound<'py, PyArray2<f64>>;
type Arr3<'py> = Bound<'py, PyArray3<f64>>;

fn settings(
    method: &str,
    interpolation: &str,
    quadrature: &str,
    domega: Option<f64>,
    n_resample: Option<usize>,
    tail: bool,
    low_frequency: bool,
    tail_points: usize,
    zero_tol: f64,
    resample_over_omega: bool,
) -> fost_core::Result<Settings> {
    let method = match method {
        "damping" => Method::Damping,
        "added_mass" => Method::AddedMass,
        "combined" => Method::Combined,
        other => return Err(FostError::input("method", format!("unknown method {other:?}"))),
    };
    let interpolation = match interpolation {
        "cubic" => Interpolation::Cubic,
        "linear" => Interpolation::Linear,
        other => return Err(FostError::input("interpolation", format!("unknown interpolation {other:?}"))),
    };
    let quadrature = match quadrature {
        "filon" => Quadrature::Filon,
        "trapezoid" => Quadrature::Trapezoid,
        other => return Err(FostError::input("quadrature", format!("unknown quadrature {other:?}"))),
    };
    let resample = match (domega, n_resample) {
        (Some(_), Some(_)) => return Err(FostError::input("domega", "give domega or n_resample, not both")),
        (Some(d), None) => Resample::Step(d),
        (None, Some(n)) => Resample::Points(n),
        (None, None) => Resample::None,
    };
    Ok(Settings { method, interpolation, quadrature, resample, tail, low_frequency, tail_points, resample_over_omega, zero_tol })
}

/// Retardation kernels: (values (n_t, n, n), tail (n, n), error (n, n), tail_exponent (n, n),
/// active (n, n) as 0/1).
#[pyfunction]
#[pyo3(signature = (omega, damping, t, *, added_mass=None, added_mass_inf=None, added_mass_zero=None,
    method="damping", interpolation="cubic", quadrature="filon", domega=None, n_resample=None,
    tail=true, low_frequency=true, tail_points=5, zero_tol=1e-8, resample_over_omega=false))]
fn retardation<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    damping: PyReadonlyArray3<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
    added_mass: Option<PyReadonlyArray3<'py, f64>>,
    added_mass_inf: Option<PyReadonlyArray2<'py, f64>>,
    added_mass_zero: Option<PyReadonlyArray2<'py, f64>>,
    method: &str,
    interpolation: &str,
    quadrature: &str,
    domega: Option<f64>,
    n_resample: Option<usize>,
    tail: bool,
    low_frequency: bool,
    tail_points: usize,
    zero_tol: f64,
    resample_over_omega: bool,
) -> PyResult<(Arr3<'py>, Arr2<'py>, Arr2<'py>, Arr2<'py>, Arr2<'py>)> {
    let st = settings(method, interpolation, quadrature, domega, n_resample, tail, low_frequency, tail_points, zero_tol, resample_over_omega)
        .map_err(crate::error::to_pyerr)?;
    let (o, b, tt) = (omega.as_array(), damping.as_array(), t.as_array());
    let a = added_mass.as_ref().map(|a| a.as_array());
    let ai = added_mass_inf.as_ref().map(|a| a.as_array());
    let a0 = added_mass_zero.as_ref().map(|a| a.as_array());
    let k = detached(py, |_| kernel::retardation(o, b, a, ai, a0, tt, &st))?;
    let active = k.active.mapv(|v| if v { 1.0 } else { 0.0 });
    Ok((
        k.values.into_pyarray(py),
        k.tail.into_pyarray(py),
        k.error.into_pyarray(py),
        k.tail_exponent.into_pyarray(py),
        active.into_pyarray(py),
    ))
}

/// (A (n_w, n, n), B (n_w, n, n)) rebuilt from K by the Kramers-Kronig relations.
#[pyfunction]
fn kramers_kronig<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    kernel: PyReadonlyArray3<'py, f64>,
    omega: PyReadonlyArray1<'py, f64>,
    added_mass_inf: PyReadonlyArray2<'py, f64>,
) -> PyResult<(Arr3<'py>, Arr3<'py>)> {
    let (t, k, o, ai) = (t.as_array(), kernel.as_array(), omega.as_array(), added_mass_inf.as_array());
    let (a, b) = detached(py, |_| kernel::kramers_kronig(t, k, o, ai))?;
    Ok((a.into_pyarray(py), b.into_pyarray(py)))
}

/// (A_inf (n, n), spread (n, n), per-frequency estimates (n_w, n, n)) by Ogilvie's relation.
#[pyfunction]
#[pyo3(signature = (omega, damping, added_mass, *, duration=None, interpolation="cubic", tail=true,
    low_frequency=true, tail_points=5, zero_tol=1e-8))]
fn estimate_added_mass_inf<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    damping: PyReadonlyArray3<'py, f64>,
    added_mass: PyReadonlyArray3<'py, f64>,
    duration: Option<f64>,
    interpolation: &str,
    tail: bool,
    low_frequency: bool,
    tail_points: usize,
    zero_tol: f64,
) -> PyResult<(Arr2<'py>, Arr2<'py>, Arr3<'py>)> {
    let st = settings("damping", interpolation, "filon", None, None, tail, low_frequency, tail_points, zero_tol, false)
        .map_err(crate::error::to_pyerr)?;
    let (o, b, a) = (omega.as_array(), damping.as_array(), added_mass.as_array());
    let (ai, sp, per) = detached(py, |_| kernel::estimate_added_mass_inf(o, b, a, &st, duration))?;
    Ok((ai.into_pyarray(py), sp.into_pyarray(py), per.into_pyarray(py)))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(retardation, m)?)?;
    m.add_function(wrap_pyfunction!(kramers_kronig, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_added_mass_inf, m)?)?;
    Ok(())
}
