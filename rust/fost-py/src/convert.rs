//! Helpers shared by every binding: running core code without the GIL and with Ctrl-C.

use crate::error::to_pyerr;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Run `f` with the GIL released. `f` gets a cancellation probe that long loops call every few
/// thousand steps: it re-acquires the GIL briefly and returns `true` once Python has a pending
/// signal (Ctrl-C), after which the core returns `FostError::Interrupted`.
pub fn detached<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    T: Send,
    F: Send + FnOnce(&(dyn Fn() -> bool + Sync)) -> fost_core::Result<T>,
{
    let interrupted = AtomicBool::new(false);
    let probe = || {
        if interrupted.load(Ordering::Relaxed) {
            return true;
        }
        let hit = Python::attach(|py| py.check_signals().is_err());
        if hit {
            interrupted.store(true, Ordering::Relaxed);
        }
        hit
    };
    let result = py.detach(|| f(&probe));
    result.map_err(to_pyerr)
}
