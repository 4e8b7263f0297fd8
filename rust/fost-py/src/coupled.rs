//! Bindings of `fost_core::cummins::coupled`: an external model (MoorDyn) implemented by a
//! Python object, as a load of a `CumminsSystem` (conversion only).
//!
//! The factory is a Python callable returning one model per run, with methods
//! `init(x, xd) -> loads` and `step(x, xd, t, dt) -> loads` (lists of floats, one per coupled
//! DOF) and optionally `close()`. Each call re-acquires the GIL (the run itself releases it).
//! A Python exception raised by the model stops the run and is re-raised as it was (its own
//! type and message) by the `CumminsSystem.run` that called it: the slot below carries it past
//! the core, which sees only that the model failed.

use fost_core::cummins::coupled::{CoupledObject, Coupling, ExternalFactory, ExternalModel, SteppedLoad};
use fost_core::cummins::load::LoadContext;
use fost_core::FostError;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

/// The Python exception that stopped the last run, if any.
pub(crate) type ErrorSlot = Arc<Mutex<Option<PyErr>>>;

fn failed(slot: &ErrorSlot, py: Python<'_>, err: PyErr, what: &str) -> FostError {
    let msg = err.value(py).to_string();
    if let Ok(mut s) = slot.lock() {
        s.get_or_insert(err);
    }
    FostError::input("external model", format!("{what}: {msg}"))
}

struct PyFactory {
    factory: Py<PyAny>,
    slot: ErrorSlot,
    dofs: usize,
}

struct PyModel {
    obj: Py<PyAny>,
    slot: ErrorSlot,
    dofs: usize,
}

impl PyModel {
    /// `init(x, xd)` (no `tdt`) or `step(x, xd, t, dt)`; the loads into `f`.
    fn call(&self, x: &[f64], xd: &[f64], tdt: Option<(f64, f64)>, f: &mut [f64]) -> fost_core::Result<()> {
        let method = if tdt.is_some() { "step" } else { "init" };
        Python::attach(|py| {
            let r = match tdt {
                None => self.obj.call_method1(py, method, (x.to_vec(), xd.to_vec())),
                Some((t, dt)) => self.obj.call_method1(py, method, (x.to_vec(), xd.to_vec(), t, dt)),
            };
            let out: Vec<f64> = r.and_then(|r| r.extract(py)).map_err(|e| failed(&self.slot, py, e, method))?;
            if out.len() != self.dofs {
                return Err(FostError::input(
                    "external model",
                    format!("{method} returned {} loads for {} coupled DOFs", out.len(), self.dofs),
                ));
            }
            f.copy_from_slice(&out);
            Ok(())
        })
    }
}

impl ExternalModel for PyModel {
    fn init(&mut self, x: &[f64], xd: &[f64], f: &mut [f64]) -> fost_core::Result<()> {
        self.call(x, xd, None, f)
    }
    fn step(&mut self, x: &[f64], xd: &[f64], t: f64, dt: f64, f: &mut [f64]) -> fost_core::Result<()> {
        self.call(x, xd, Some((t, dt)), f)
    }
}

impl Drop for PyModel {
    fn drop(&mut self) {
        Python::attach(|py| {
            if self.obj.bind(py).hasattr("close").unwrap_or(false) {
                if let Err(e) = self.obj.call_method0(py, "close") {
                    if let Ok(mut s) = self.slot.lock() {
                        s.get_or_insert(e);
                    }
                }
            }
        });
    }
}

impl ExternalFactory for PyFactory {
    fn start(&self, _ctx: &LoadContext) -> fost_core::Result<Box<dyn ExternalModel>> {
        Python::attach(|py| {
            let obj = self.factory.call0(py).map_err(|e| failed(&self.slot, py, e, "start"))?;
            Ok(Box::new(PyModel { obj, slot: self.slot.clone(), dofs: self.dofs }) as Box<dyn ExternalModel>)
        })
    }
}

/// An external model coupled to a system (see `fost_core::cummins::coupled`).
#[pyclass(frozen, module = "fost._core")]
pub struct ExternalLoad {
    pub(crate) inner: Arc<SteppedLoad>,
    pub(crate) slot: ErrorSlot,
}

#[pymethods]
impl ExternalLoad {
    /// `objects`: (body, None) for a coupled body (6 DOFs), (body, point) for a point fixed on
    /// a body (3 DOFs); `origins` (n_body, 3) the bodies' reference points; `coupling`
    /// `"extrapolate"` or `"hold"`.
    #[new]
    #[pyo3(signature = (factory, objects, origins, *, coupling="extrapolate", name="moordyn"))]
    fn new(
        factory: Py<PyAny>,
        objects: Vec<(usize, Option<[f64; 3]>)>,
        origins: PyReadonlyArray2<'_, f64>,
        coupling: &str,
        name: &str,
    ) -> PyResult<Self> {
        let coupling = match coupling {
            "extrapolate" => Coupling::Extrapolate,
            "hold" => Coupling::Hold,
            other => {
                return Err(crate::error::to_pyerr(FostError::input(
                    "coupling",
                    format!("expected 'extrapolate' or 'hold', got {other:?}"),
                )))
            }
        };
        let objects: Vec<CoupledObject> = objects
            .into_iter()
            .map(|(body, p)| match p {
                None => CoupledObject::Body { body },
                Some(point) => CoupledObject::Point { body, point },
            })
            .collect();
        let dofs = objects.iter().map(CoupledObject::dofs).sum();
        let slot: ErrorSlot = Arc::new(Mutex::new(None));
        let origins = crate::cummins::points(&origins)?;
        let f = Arc::new(PyFactory { factory, slot: slot.clone(), dofs });
        let inner = SteppedLoad::new(name, objects, origins, coupling, f).map_err(crate::error::to_pyerr)?;
        Ok(ExternalLoad { inner: Arc::new(inner), slot })
    }

    /// Number of coupled DOFs (6 per body, 3 per point).
    fn dofs(&self) -> usize {
        self.inner.dofs()
    }

    /// The generalised loads (n_t, n) of one run of the model driven along the hull motion
    /// `y`, `v` (n_t, n) at the times `t` (`SteppedLoad::drive`).
    fn drive<'py>(
        &self,
        py: Python<'py>,
        t: Vec<f64>,
        y: PyReadonlyArray2<'py, f64>,
        v: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        use numpy::IntoPyArray;
        let (y, v) = (y.as_array().to_owned(), v.as_array().to_owned());
        let inner = self.inner.clone();
        if let Ok(mut s) = self.slot.lock() {
            s.take();
        }
        let out = crate::convert::detached(py, |_| inner.drive(&t, y.view(), v.view()));
        match out {
            Ok(a) => Ok(a.into_pyarray(py)),
            Err(e) => Err(self.slot.lock().ok().and_then(|mut s| s.take()).unwrap_or(e)),
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ExternalLoad>()?;
    Ok(())
}
