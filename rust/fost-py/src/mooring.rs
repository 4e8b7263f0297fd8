//! Bindings of the mooring lines on their own (`fost_core::cummins::mooring`): the force and
//! stiffness of a set of lines at a body state (the design functions `CatenaryLine.solve` / `stiffness` and `Body.rao` use).

use crate::cummins::{catenaries, points, springs, CatenaryTuple};
use crate::error::to_pyerr;
use fost_core::cummins::mooring::{check_catenary, lines_force, lines_stiffness, LineOutputs};
use fost_core::FostError;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

type SpringTuple = (usize, [f64; 3], [f64; 3], f64, f64, bool);
/// The generalised force (n,) and the per-line outputs (n_lines, 4).
type ForceAndLines<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

fn checked(cats: Vec<CatenaryTuple>, n_bodies: usize, first: usize) -> PyResult<Vec<fost_core::cummins::CatenaryLine>> {
    let c = catenaries(cats);
    for (k, line) in c.iter().enumerate() {
        check_catenary(line, n_bodies)
            .map_err(|r| to_pyerr(FostError::input(format!("moorings[{}]", first + k), r)))?;
    }
    Ok(c)
}

/// Generalised force (n,) of springs and catenaries at the body state `x` (n,) and each line's
/// (tension, anchor_tension, uplift, laid) as a (n_lines, 4) array (springs first).
#[pyfunction]
#[pyo3(signature = (springs, catenaries, origins, x))]
fn mooring_lines_force<'py>(
    py: Python<'py>,
    springs: Vec<SpringTuple>,
    catenaries: Vec<CatenaryTuple>,
    origins: PyReadonlyArray2<'py, f64>,
    x: Vec<f64>,
) -> PyResult<ForceAndLines<'py>> {
    let o = points(&origins)?;
    let s = self::springs(springs);
    let c = checked(catenaries, o.len(), s.len())?;
    if x.len() != 6 * o.len() || s.iter().any(|l| l.body >= o.len()) {
        return Err(to_pyerr(FostError::input(
            "moorings",
            format!("state of {} DOFs for {} bodies", x.len(), o.len()),
        )));
    }
    let mut out = LineOutputs::new(s.len(), c.len());
    let g = lines_force(&s, &c, &o, &x, &mut out);
    let n = out.tension.len();
    let st = ndarray::Array2::from_shape_fn((n, 4), |(i, j)| {
        [out.tension[i], out.anchor_tension[i], out.uplift[i], out.laid[i]][j]
    });
    Ok((g.into_pyarray(py), st.into_pyarray(py)))
}

/// Linear stiffness -dF/dx (n, n) of springs and catenaries about the body state `x0` (n,).
#[pyfunction]
#[pyo3(signature = (springs, catenaries, origins, x0))]
fn mooring_lines_stiffness<'py>(
    py: Python<'py>,
    springs: Vec<SpringTuple>,
    catenaries: Vec<CatenaryTuple>,
    origins: PyReadonlyArray2<'py, f64>,
    x0: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let o = points(&origins)?;
    let s = self::springs(springs);
    let c = checked(catenaries, o.len(), s.len())?;
    let n = x0.len();
    if n != 6 * o.len() || s.iter().any(|l| l.body >= o.len()) {
        return Err(to_pyerr(FostError::input("moorings", format!("state of {n} DOFs for {} bodies", o.len()))));
    }
    let k = py.detach(|| lines_stiffness(&s, &c, &o, &x0));
    Ok(ndarray::Array2::from_shape_vec((n, n), k).expect("n x n").into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mooring_lines_force, m)?)?;
    m.add_function(wrap_pyfunction!(mooring_lines_stiffness, m)?)
}
