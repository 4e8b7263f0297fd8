//! Helpers shared by every binding: running core code without the GIL, with Ctrl-C and progress.

use crate::error::to_pyerr;
use fost_core::cummins::Probe;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::RecvTimeoutError;
use std::time::Duration;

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

/// The probe of a [`watched`] run: the core stores its progress, the waiting thread its
/// cancellation.
#[derive(Default)]
struct Watch {
    cancel: AtomicBool,
    done: AtomicUsize,
    total: AtomicUsize,
}

impl Probe for Watch {
    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    fn progress(&self, done: usize, total: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
    }
}

/// How often the thread that waits for a [`watched`] run checks for Ctrl-C and reports.
const WATCH_INTERVAL: Duration = Duration::from_millis(100);

/// Run `f` with the GIL released, as [`detached`], and report its progress to the Python
/// callable `progress(done, total)` (steps, `fost_core::cummins::Probe`). `f` then runs on a
/// scoped worker thread and only stores its progress in atomics; this thread (Python's,
/// which alone sees signals) wakes every 0.1 s, and when the run ends, to check for Ctrl-C
/// (which cancels the run) and call `progress` when the count changed, so that the hot loop
/// never takes the GIL. An exception from `progress` cancels the run and is raised. Without
/// `progress`, exactly [`detached`].
pub fn watched<T, F>(py: Python<'_>, progress: Option<&Py<PyAny>>, f: F) -> PyResult<T>
where
    T: Send,
    F: Send + FnOnce(&dyn Probe) -> fost_core::Result<T>,
{
    let Some(callback) = progress else {
        return detached(py, |cancel| f(&cancel));
    };
    let watch = Watch::default();
    let mut raised: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|s| {
            // The worker drops `end` as it returns, which wakes the wait below at once.
            let (end, ended) = std::sync::mpsc::channel::<()>();
            let worker = s.spawn(|| {
                let r = f(&watch);
                drop(end);
                r
            });
            let mut reported = (usize::MAX, usize::MAX);
            loop {
                let finished = worker.is_finished();
                let now = (watch.done.load(Ordering::Relaxed), watch.total.load(Ordering::Relaxed));
                Python::attach(|py| {
                    if raised.is_none() {
                        if let Err(e) = py.check_signals() {
                            watch.cancel.store(true, Ordering::Relaxed);
                            raised = Some(e);
                        }
                    }
                    if raised.is_none() && now != reported && now.1 > 0 {
                        if let Err(e) = callback.bind(py).call1((now.0, now.1.max(now.0))) {
                            watch.cancel.store(true, Ordering::Relaxed);
                            raised = Some(e);
                        }
                        reported = now;
                    }
                });
                if finished {
                    break;
                }
                if ended.recv_timeout(WATCH_INTERVAL) == Err(RecvTimeoutError::Disconnected) {
                    // The worker is returning: wait for it rather than poll.
                    std::thread::yield_now();
                }
            }
            let r = worker.join().unwrap_or(Err(fost_core::FostError::numerical("run", "the worker thread panicked")));
            (r, reported)
        })
    });
    let (result, reported) = result;
    if let Some(e) = raised {
        return Err(e);
    }
    let out = result.map_err(to_pyerr)?;
    // The last count, seen after the join (which orders the worker's stores before it).
    let now = (watch.done.load(Ordering::Relaxed), watch.total.load(Ordering::Relaxed));
    if now != reported && now.1 > 0 {
        callback.bind(py).call1((now.0, now.1.max(now.0)))?;
    }
    Ok(out)
}
