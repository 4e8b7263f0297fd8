//! One mapping from core errors to the Python exceptions of `fost.errors` (one arm per variant).
//!
//! The pattern: a core error becomes a [`CoreError`] (newtype, `From<FostError>`), which converts
//! into a `PyErr` (`From<CoreError>`); the exception classes are imported from `fost.errors` once
//! per interpreter and kept. An `InputError` carries the offending field as its `field` attribute.

use fost_core::FostError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// A core error on its way to Python.
pub struct CoreError(pub FostError);

impl From<FostError> for CoreError {
    fn from(err: FostError) -> Self {
        CoreError(err)
    }
}

static INPUT: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SINGULAR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static NUMERICAL: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static MEMORY: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The class `fost.errors.<name>`, imported on first use (a failed import is the error raised).
fn class<'py>(py: Python<'py>, cell: &'static PyOnceLock<Py<PyType>>, name: &str) -> PyResult<&'py Bound<'py, PyType>> {
    cell.import(py, "fost.errors", name)
}

impl From<CoreError> for PyErr {
    fn from(CoreError(err): CoreError) -> PyErr {
        Python::attach(|py| {
            let message = err.to_string();
            let made = match &err {
                FostError::InvalidInput { field, .. } => class(py, &INPUT, "InputError").and_then(|cls| {
                    let kwargs = pyo3::types::PyDict::new(py);
                    kwargs.set_item("field", field)?;
                    Ok(PyErr::from_value(cls.call((message,), Some(&kwargs))?))
                }),
                FostError::Singular { .. } => {
                    class(py, &SINGULAR, "SingularSystemError").map(|cls| PyErr::from_type(cls.clone(), message))
                }
                FostError::Numerical { .. } => {
                    class(py, &NUMERICAL, "NumericalError").map(|cls| PyErr::from_type(cls.clone(), message))
                }
                FostError::Interrupted => Ok(pyo3::exceptions::PyKeyboardInterrupt::new_err(message)),
                FostError::Memory { .. } => {
                    class(py, &MEMORY, "OutOfMemoryError").map(|cls| PyErr::from_type(cls.clone(), message))
                }
            };
            made.unwrap_or_else(|e| e)
        })
    }
}

/// Convert a core error to the matching `fost.errors` exception (`PyErr::from(CoreError(err))`).
pub fn to_pyerr(err: FostError) -> PyErr {
    CoreError(err).into()
}
