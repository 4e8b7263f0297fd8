//! Bindings of `fost_core::cummins`: a prepared system (`CumminsSystem`) and its `run`.

use crate::convert::{detached, watched};
use fost_core::cummins::{
    mooring, run, Connector, Forcing, MemoryKernel, Output, Radiation, RunSpec, Spring, StateSpaceRadiation, System,
    SystemSpec,
};
use fost_core::FostError;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

type SpringTuple = (usize, [f64; 3], [f64; 3], f64, f64, bool);
pub(crate) type CatenaryTuple = (usize, [f64; 3], [f64; 3], f64, f64, f64, f64);
type ConnectorTuple = (usize, [f64; 3], Option<usize>, [f64; 3], f64, f64, f64);
type Pair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// Catenary lines from (body, fairlead, anchor, length, weight_in_water, EA, seabed_friction).
pub(crate) fn catenaries(list: Vec<CatenaryTuple>) -> Vec<fost_core::cummins::CatenaryLine> {
    list.into_iter()
        .map(|(body, fairlead, anchor, length, weight, ea, friction)| fost_core::cummins::CatenaryLine {
            body,
            fairlead,
            anchor,
            length,
            weight,
            ea,
            friction,
        })
        .collect()
}

pub(crate) fn springs(list: Vec<SpringTuple>) -> Vec<Spring> {
    list.into_iter()
        .map(|(body, fairlead, anchor, stiffness, rest_length, tension_only)| Spring {
            body,
            fairlead,
            anchor,
            stiffness,
            rest_length,
            tension_only,
        })
        .collect()
}

/// The rows of an (n_body, 3) array of points (body reference points, m).
pub(crate) fn points(a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    let a = a.as_array();
    if a.ncols() != 3 {
        return Err(crate::error::to_pyerr(FostError::input(
            "origins",
            format!("expected (n_body, 3), got {:?}", a.shape()),
        )));
    }
    Ok(a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

fn connectors(list: Vec<ConnectorTuple>) -> Vec<Connector> {
    list.into_iter()
        .map(|(body_a, point_a, body_b, point_b, stiffness, damping, rest_length)| Connector {
            body_a,
            point_a,
            body_b,
            point_b,
            stiffness,
            damping,
            rest_length,
        })
        .collect()
}

/// The prepared (immutable) system of the Cummins equation; `run` integrates one realisation.
#[pyclass(frozen, module = "fost._core")]
pub struct CumminsSystem {
    // pub(crate): the ensemble bindings (rust/fost-py/src/ensemble.rs) run many realisations on it.
    pub(crate) inner: Arc<System>,
    /// An external model's Python exception, re-raised by `run` (rust/fost-py/src/coupled.rs).
    external: Option<crate::coupled::ErrorSlot>,
}

pub(crate) fn output_dict<'py>(py: Python<'py>, out: Output) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", out.time.to_pyarray(py))?;
    d.set_item("y", out.y.into_pyarray(py))?;
    d.set_item("v", out.v.into_pyarray(py))?;
    d.set_item("a", out.a.into_pyarray(py))?;
    let f = PyDict::new(py);
    for (name, arr) in out.forces {
        f.set_item(name, arr.into_pyarray(py))?;
    }
    d.set_item("forces", f)?;
    d.set_item("tensions", out.tensions.into_pyarray(py))?;
    d.set_item("anchor_tensions", out.anchor_tensions.into_pyarray(py))?;
    d.set_item("anchor_uplift", out.anchor_uplift.into_pyarray(py))?;
    d.set_item("laid_lengths", out.laid_lengths.into_pyarray(py))?;
    d.set_item("connector_tensions", out.connector_tensions.into_pyarray(py))?;
    d.set_item("elevation", out.elevation.to_pyarray(py))?;
    Ok(d)
}

impl CumminsSystem {
    /// Wrap a prepared core system (for other binding files, e.g. one whose `SystemSpec` carries
    /// extra `Load`s such as the sloshing models).
    #[allow(dead_code)]
    pub(crate) fn from_system(system: System) -> Self {
        CumminsSystem { inner: Arc::new(system), external: None }
    }
}

#[pymethods]
impl CumminsSystem {
    /// Prepare a system (see `fost_core::cummins::SystemSpec`).
    #[new]
    #[pyo3(signature = (*, n, mass, damping, stiffness, dt, quadratic_damping=None, origins=None,
        springs=vec![], connectors=vec![], constant_force=None, catenaries=vec![], kernel_t=None, kernel_values=None,
        kernel_length=None, block=None, pair_rtol=1e-8, ss_a=None, ss_b=None, ss_c=None, ss_d=None,
        periodic_kernel=None, external=None))]
    fn new(
        n: usize,
        mass: PyReadonlyArray2<'_, f64>,
        damping: PyReadonlyArray2<'_, f64>,
        stiffness: PyReadonlyArray2<'_, f64>,
        dt: f64,
        quadratic_damping: Option<PyReadonlyArray2<'_, f64>>,
        origins: Option<PyReadonlyArray2<'_, f64>>,
        springs: Vec<SpringTuple>,
        connectors: Vec<ConnectorTuple>,
        constant_force: Option<PyReadonlyArray1<'_, f64>>,
        catenaries: Vec<CatenaryTuple>,
        kernel_t: Option<PyReadonlyArray1<'_, f64>>,
        kernel_values: Option<PyReadonlyArray3<'_, f64>>,
        kernel_length: Option<f64>,
        block: Option<usize>,
        pair_rtol: f64,
        ss_a: Option<PyReadonlyArray2<'_, f64>>,
        ss_b: Option<PyReadonlyArray2<'_, f64>>,
        ss_c: Option<PyReadonlyArray2<'_, f64>>,
        ss_d: Option<PyReadonlyArray2<'_, f64>>,
        periodic_kernel: Option<PyReadonlyArray3<'_, f64>>,
        external: Option<PyRef<'_, crate::coupled::ExternalLoad>>,
        py: Python<'_>,
    ) -> PyResult<Self> {
        let radiation = match (kernel_t, kernel_values, ss_a, ss_b, ss_c, ss_d) {
            (Some(t), Some(v), None, None, None, None) => {
                let (t, v) = (t.as_array(), v.as_array());
                Radiation::Convolution(detached(py, |_| MemoryKernel::new(t, v, dt, kernel_length, block, pair_rtol))?)
            }
            (None, None, Some(a), Some(b), Some(c), Some(d)) => Radiation::StateSpace(
                StateSpaceRadiation::new(a.as_array(), b.as_array(), c.as_array(), d.as_array())
                    .map_err(crate::error::to_pyerr)?,
            ),
            (None, None, None, None, None, None) => Radiation::None,
            _ => {
                return Err(crate::error::to_pyerr(FostError::input(
                    "radiation",
                    "give kernel_t and kernel_values, or ss_a..ss_d, or neither",
                )))
            }
        };
        let origins = origins.map(|o| points(&o)).transpose()?.unwrap_or_default();
        // The two-sided internal kernel of tank_model="kernel": a load whose runs start from their
        // periodic steady state (fost_core::cummins::run decides).
        let periodic = periodic_kernel
            .map(|k| {
                fost_core::slosh::periodic::PeriodicKernelLoad::new(k.as_array(), dt)
                    .map(|l| Arc::new(l) as Arc<dyn fost_core::cummins::load::Load>)
            })
            .transpose()
            .map_err(crate::error::to_pyerr)?;
        let spec = SystemSpec {
            n,
            mass: mass.as_array().to_owned(),
            damping: damping.as_array().to_owned(),
            stiffness: stiffness.as_array().to_owned(),
            quadratic_damping: quadratic_damping.map(|q| q.as_array().to_owned()),
            radiation,
            origins,
            springs: self::springs(springs),
            catenaries: self::catenaries(catenaries),
            connectors: self::connectors(connectors),
            constant_force: constant_force.map(|c| c.as_array().to_vec()).unwrap_or_else(|| vec![0.0; n]),
            loads: periodic
                .into_iter()
                .chain(external.iter().map(|e| e.inner.clone() as Arc<dyn fost_core::cummins::load::Load>))
                .collect(),
            dt,
        };
        let inner = System::new(spec).map_err(crate::error::to_pyerr)?;
        Ok(CumminsSystem { inner: Arc::new(inner), external: external.map(|e| e.slot.clone()) })
    }

    /// Integrate one realisation (`drift`: the slow-drift force, streamed); returns a dict of arrays
    /// (time, y, v, a, forces, tensions, connector_tensions, elevation). A system with a periodic
    /// load starts from its periodic steady state (`fost_core::cummins::run` decides). `progress`:
    /// a callable `progress(done, total)` (steps) called from this thread every 0.1 s while the run
    /// goes on, or None.
    #[pyo3(signature = (excitation, elevation, mean_force, *, n_steps, output_every, y0, v0, ramp, sea=None, drift=None,
        progress=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        excitation: PyReadonlyArray2<'py, f64>,
        elevation: PyReadonlyArray1<'py, f64>,
        mean_force: PyReadonlyArray1<'py, f64>,
        n_steps: usize,
        output_every: usize,
        y0: Vec<f64>,
        v0: Vec<f64>,
        ramp: f64,
        sea: Option<PyRef<'py, crate::waves::ChunkedSea>>,
        drift: Option<PyRef<'py, crate::waves::DriftForce>>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mean = mean_force.as_array().to_vec();
        let source = sea.map(|s| s.inner.clone());
        let drift = drift.map(|d| d.inner.clone());
        let mut forcing = Forcing::table(excitation.as_array(), elevation.as_array(), &mean);
        forcing.source = source.as_deref().map(|s| s as &dyn fost_core::cummins::ForcingSource);
        forcing.drift = drift.as_deref().map(|d| d as &dyn fost_core::cummins::ForcingSource);
        let spec = RunSpec { n_steps, output_every, y0, v0, ramp, history: None };
        let sys = self.inner.clone();
        if let Some(slot) = &self.external {
            slot.lock().map(|mut s| s.take()).ok();
        }
        let out = watched(py, progress.as_ref(), |probe| run(&sys, &forcing, &spec, probe));
        // An external model's own exception, as it was raised.
        let out = match (out, &self.external) {
            (Err(e), Some(slot)) => return Err(slot.lock().ok().and_then(|mut s| s.take()).unwrap_or(e)),
            (out, _) => out?,
        };
        output_dict(py, out)
    }

    /// True when the system's runs start from their periodic steady state, found by shooting
    /// (a load that holds only there: the thesis's two-sided internal kernel), rather than march
    /// from an initial state.
    #[getter]
    fn starts_periodic(&self) -> bool {
        self.inner.starts_periodic()
    }

    /// True when the system is linear (no springs, connectors, quadratic damping or extra
    /// loads; state-space or no radiation), so that its steps can be done in closed form.
    fn is_linear(&self) -> bool {
        self.inner.is_linear()
    }

    /// True when a run recording every `output_every` steps does each step in closed form
    /// (one product with the step matrix, or the modal chain), false when it evaluates the
    /// four stages (a non-linear system, or a large realisation whose closed forms cost more).
    #[pyo3(signature = (output_every=1))]
    fn closed_form(&self, output_every: usize) -> PyResult<bool> {
        self.inner.closed_form(output_every).map_err(crate::error::to_pyerr)
    }

    /// True when a run recording every `output_every` steps takes the closed-form step in the
    /// eigenbasis of its step matrix (O(n_states) per step, inputs and outputs as matrix
    /// products over blocks of steps).
    #[pyo3(signature = (output_every=1))]
    fn modal(&self, output_every: usize) -> PyResult<bool> {
        self.inner.modal(output_every).map_err(crate::error::to_pyerr)
    }
}

/// Linear stiffness (n, n) of mooring springs at the reference position (central differences of
/// the exact force).
#[pyfunction]
#[pyo3(signature = (springs, origins, n))]
fn mooring_stiffness<'py>(
    py: Python<'py>,
    springs: Vec<SpringTuple>,
    origins: PyReadonlyArray2<'py, f64>,
    n: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let o = points(&origins)?;
    let s = self::springs(springs);
    if s.iter().any(|x| x.body >= o.len()) || n < 6 * o.len() {
        return Err(crate::error::to_pyerr(FostError::input("moorings", "body index out of range")));
    }
    let k = mooring::linear_stiffness(&s, &o, n);
    Ok(ndarray::Array2::from_shape_vec((n, n), k).expect("n x n").into_pyarray(py))
}

/// Linear stiffness and damping (n, n) of connectors at the reference position.
#[pyfunction]
#[pyo3(signature = (connectors, origins, n))]
fn connector_linearisation<'py>(
    py: Python<'py>,
    connectors: Vec<ConnectorTuple>,
    origins: PyReadonlyArray2<'py, f64>,
    n: usize,
) -> PyResult<Pair<'py>> {
    let o = points(&origins)?;
    let c = self::connectors(connectors);
    if c.iter().any(|x| x.body_a >= o.len() || x.body_b.is_some_and(|b| b >= o.len())) || n < 6 * o.len() {
        return Err(crate::error::to_pyerr(FostError::input("connectors", "body index out of range")));
    }
    let (k, d) = mooring::connector_linearisation(&c, &o, n);
    let k = ndarray::Array2::from_shape_vec((n, n), k).expect("n x n").into_pyarray(py);
    let d = ndarray::Array2::from_shape_vec((n, n), d).expect("n x n").into_pyarray(py);
    Ok((k, d))
}

/// Radiation memory force mu (n_t, n) of a prescribed velocity history (forced motion).
#[pyfunction]
#[pyo3(signature = (t, values, h, velocity, length=None))]
fn forced_memory_force<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    values: PyReadonlyArray3<'py, f64>,
    h: f64,
    velocity: PyReadonlyArray2<'py, f64>,
    length: Option<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (t, values, velocity) = (t.as_array(), values.as_array(), velocity.as_array());
    let out = detached(py, |_| fost_core::cummins::forced::memory_force(t, values, h, length, velocity))?;
    Ok(out.into_pyarray(py))
}

/// Time derivative (n_t, n) of a series sampled every h s (second-order differences).
#[pyfunction]
fn time_derivative<'py>(py: Python<'py>, x: PyReadonlyArray2<'py, f64>, h: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let out = fost_core::cummins::forced::derivative(x.as_array(), h).map_err(crate::error::to_pyerr)?;
    Ok(out.into_pyarray(py))
}

/// The force -x[:, :k] m^T (rows of x, `width` columns, zeros past m's rows) of a recorded series.
#[pyfunction]
fn matrix_force<'py>(
    py: Python<'py>,
    x: PyReadonlyArray2<'py, f64>,
    m: PyReadonlyArray2<'py, f64>,
    width: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (x, m) = (x.as_array(), m.as_array());
    let out = detached(py, |_| fost_core::cummins::matrix_force(x, m, width))?;
    Ok(out.into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CumminsSystem>()?;
    m.add_function(wrap_pyfunction!(matrix_force, m)?)?;
    m.add_function(wrap_pyfunction!(forced_memory_force, m)?)?;
    m.add_function(wrap_pyfunction!(time_derivative, m)?)?;
    m.add_function(wrap_pyfunction!(connector_linearisation, m)?)?;
    m.add_function(wrap_pyfunction!(mooring_stiffness, m)?)
}
