//! Bindings of the mooring lines on their own (`fost_core::cummins::mooring`): the force and
//! stiffness of a set of lines at a body state (the design functions `CatenaryLine.solve` / `stiffness` and `Body.rao` use).

use crate::cummins::{catenaries, points, springs, CatenaryTuple};
use crate::error::to_pyerr;
use fost_core::cummins::mooring::{check_catenary, lines_force, lines_stiffness, LineOutputs};
use fost_core::FostError;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;

type SpringTuple = (usize, [f64; 3], [f64; 3], f64, f64, bool);

fn checked(cats: Vec<CatenaryTuple>, n_bodies: usize, first: usize) -> PyResult<Vec<fost_core::cummins::CatenaryLine>> {
    let c = catenaries(cats);
    for (k, line) in c.iter().enumerate() {
        check_catenary(line, n_bodies)
            .map_err(|r| to_pyerr(FostError::input(format!("moorings[{}]", first + k), r)))?;
    }
    Ok(c)
}

/// The generalised force of a set of lines at a body state and each line's state, springs
/// first, then catenaries (`fost_core::cummins::mooring::LineOutputs`).
#[pyclass(frozen, module = "fost._core")]
pub struct LineForces {
    force: Vec<f64>,
    tension: Vec<f64>,
    anchor_tension: Vec<f64>,
    uplift: Vec<f64>,
    laid: Vec<f64>,
}

#[pymethods]
impl LineForces {
    /// Generalised force (n,) of all lines (N, N m).
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.force.to_pyarray(py)
    }
    /// Fairlead tension per line (N).
    #[getter]
    fn tension<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.tension.to_pyarray(py)
    }
    /// Anchor tension per line (N).
    #[getter]
    fn anchor_tension<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.anchor_tension.to_pyarray(py)
    }
    /// Vertical force on the anchor per line (N; > 0: uplift).
    #[getter]
    fn uplift<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.uplift.to_pyarray(py)
    }
    /// Length lying on the seabed per line (m).
    #[getter]
    fn laid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.laid.to_pyarray(py)
    }
}

/// Generalised force and line states ([`LineForces`]) of springs and catenaries at the body
/// state `x` (n,).
#[pyfunction]
#[pyo3(signature = (springs, catenaries, origins, x))]
fn mooring_lines_force(
    springs: Vec<SpringTuple>,
    catenaries: Vec<CatenaryTuple>,
    origins: PyReadonlyArray2<'_, f64>,
    x: Vec<f64>,
) -> PyResult<LineForces> {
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
    let force = lines_force(&s, &c, &o, &x, &mut out);
    let LineOutputs { tension, anchor_tension, uplift, laid, .. } = out;
    Ok(LineForces { force, tension, anchor_tension, uplift, laid })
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
    m.add_class::<LineForces>()?;
    m.add_function(wrap_pyfunction!(mooring_lines_stiffness, m)?)
}
