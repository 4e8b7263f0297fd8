//! Bindings of `fost_core::ensemble` (parallel runs) and `fost_core::extremes`.
//!
//! `run_many` runs on rayon's threads with the GIL released. Each worker asks the Python
//! callable `realise(i)` for its run's realisation (the same `wave.realise` that
//! `fost.simulate` calls; it holds the GIL only for its Python glue, the synthesis itself runs in
//! Rust without it). Signals are only seen on Python's main thread, so the main thread waits
//! here: every 0.1 s (and when the runs end) it checks for Ctrl-C (which cancels the runs) and reports the number of
//! finished runs to the `progress` callable.

use crate::cummins::{output_dict, CumminsSystem};
use crate::error::to_pyerr;
use fost_core::cummins::RunSpec;
use fost_core::ensemble::{run_many as core_run_many, Job, Keep, Kept, Progress};
use fost_core::extremes::{fit_gumbel, rayleigh_maximum, spectral_moments, GumbelFit, GumbelMethod};
use fost_core::stats::Summary;
use fost_core::FostError;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::Ordering;
use std::sync::mpsc::RecvTimeoutError;
use std::sync::Mutex;
use std::time::Duration;

type Realised<'py> = (
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    f64,
    Option<PyRef<'py, crate::waves::ChunkedSea>>,
    Option<PyRef<'py, crate::waves::DriftForce>>,
);

fn rows(stats: &[Summary]) -> impl Iterator<Item = [f64; 5]> + '_ {
    stats.iter().map(crate::stats::summary_row)
}

/// (n_runs, k, 5) array of summaries (columns `SUMMARY_STATS`), k taken from the first run.
fn stack<'py>(py: Python<'py>, per_run: Vec<&[Summary]>) -> Bound<'py, numpy::PyArray3<f64>> {
    let k = per_run.first().map_or(0, |r| r.len());
    let mut a = ndarray::Array3::<f64>::zeros((per_run.len(), k, 5));
    for (i, r) in per_run.iter().enumerate() {
        for (j, row) in rows(r).enumerate() {
            for c in 0..5 {
                a[[i, j, c]] = row[c];
            }
        }
    }
    a.into_pyarray(py)
}

/// Run `n_runs` realisations of one system in parallel. `realise(i)` returns
/// (excitation (2 n_steps + 1, n), elevation (2 n_steps + 1,), mean_force (n,), ramp, sea,
/// drift): `sea` a `ChunkedSea` streamed instead of the (then empty) tables, or None; `drift`
/// a `DriftForce` (the slow-drift force) or None.
/// keep="series": a list of output dicts (as `CumminsSystem.run`); keep="statistics": a dict of
/// (n_runs, k, 5) arrays of (max, min, mean, std, tz): motion, velocity, tensions,
/// connector_tensions, and elevation (n_runs, 5) (NaN without one), samples (n_runs,).
#[pyfunction]
#[pyo3(signature = (system, realise, n_runs, *, n_steps, output_every, y0, v0, keep, start=0.0,
    workers=None, progress=None))]
fn run_many<'py>(
    py: Python<'py>,
    system: &CumminsSystem,
    realise: Py<PyAny>,
    n_runs: usize,
    n_steps: usize,
    output_every: usize,
    y0: Vec<f64>,
    v0: Vec<f64>,
    keep: &str,
    start: f64,
    workers: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let keep = match keep {
        "series" => Keep::Series,
        "statistics" => Keep::Statistics { start },
        other => {
            return Err(to_pyerr(FostError::input("keep", format!("expected 'series' or 'statistics', got {other:?}"))))
        }
    };
    let sys = system.inner.clone();
    let base = RunSpec { n_steps, output_every, y0, v0, ramp: 0.0, history: None };
    let state = Progress::default();
    let py_error: Mutex<Option<PyErr>> = Mutex::new(None);
    let job = |i: usize| -> fost_core::Result<Job> {
        Python::attach(|py| {
            let got = realise.bind(py).call1((i,)).and_then(|r| {
                let (e, el, m, ramp, sea, drift): Realised = r.extract()?;
                Ok(Job {
                    excitation: e.as_array().to_owned(),
                    elevation: el.as_array().to_owned(),
                    source: sea
                        .map(|s| s.inner.clone() as std::sync::Arc<dyn fost_core::cummins::ForcingSource + Send>),
                    mean_force: m.as_array().to_vec(),
                    drift: drift
                        .map(|d| d.inner.clone() as std::sync::Arc<dyn fost_core::cummins::ForcingSource + Send>),
                    ramp,
                })
            });
            got.map_err(|err| {
                let msg = err.to_string();
                py_error.lock().expect("lock").get_or_insert(err);
                FostError::numerical("realise", msg)
            })
        })
    };
    let mut interrupt: Option<PyErr> = None;
    let result = py.detach(|| {
        std::thread::scope(|s| {
            // The worker drops `done_tx` as it ends, which wakes the wait below at once (no
            // 0.1 s floor on a short ensemble).
            let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
            let worker = s.spawn(|| {
                let r = core_run_many(&sys, n_runs, job, &base, keep, workers, &state);
                drop(done_tx);
                r
            });
            let mut reported = usize::MAX;
            loop {
                let finished = worker.is_finished();
                let done = state.done.load(Ordering::Relaxed);
                Python::attach(|py| {
                    if interrupt.is_none() {
                        if let Err(e) = py.check_signals() {
                            state.cancel.store(true, Ordering::Relaxed);
                            interrupt = Some(e);
                        }
                    }
                    if let Some(cb) = &progress {
                        if done != reported {
                            if let Err(e) = cb.bind(py).call1((done,)) {
                                state.cancel.store(true, Ordering::Relaxed);
                                py_error.lock().expect("lock").get_or_insert(e);
                            }
                            reported = done;
                        }
                    }
                });
                if finished {
                    break;
                }
                if done_rx.recv_timeout(Duration::from_millis(100)) == Err(RecvTimeoutError::Disconnected) {
                    // The worker is returning: wait for it rather than poll.
                    std::thread::yield_now();
                }
            }
            worker.join().unwrap_or(Err(FostError::numerical("ensemble", "a worker thread panicked")))
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    if let Some(e) = py_error.lock().expect("lock").take() {
        return Err(e);
    }
    let kept = result.map_err(to_pyerr)?;
    if matches!(keep, Keep::Series) {
        let list = PyList::empty(py);
        for k in kept {
            if let Kept::Series(out) = k {
                list.append(output_dict(py, *out)?)?;
            }
        }
        return Ok(list.into_any());
    }
    let stats: Vec<_> = kept
        .into_iter()
        .filter_map(|k| match k {
            Kept::Statistics(s) => Some(s),
            Kept::Series(_) => None,
        })
        .collect();
    let d = PyDict::new(py);
    d.set_item("motion", stack(py, stats.iter().map(|s| &s.motion[..]).collect()))?;
    d.set_item("velocity", stack(py, stats.iter().map(|s| &s.velocity[..]).collect()))?;
    d.set_item("tensions", stack(py, stats.iter().map(|s| &s.tensions[..]).collect()))?;
    d.set_item("anchor_tensions", stack(py, stats.iter().map(|s| &s.anchor_tensions[..]).collect()))?;
    d.set_item("anchor_uplift", stack(py, stats.iter().map(|s| &s.anchor_uplift[..]).collect()))?;
    d.set_item("laid_lengths", stack(py, stats.iter().map(|s| &s.laid_lengths[..]).collect()))?;
    d.set_item("connector_tensions", stack(py, stats.iter().map(|s| &s.connector_tensions[..]).collect()))?;
    let el = ndarray::Array2::from_shape_fn((stats.len(), 5), |(i, c)| {
        stats[i].elevation.map_or(f64::NAN, |s| [s.max, s.min, s.mean, s.std, s.tz][c])
    });
    d.set_item("elevation", el.into_pyarray(py))?;
    d.set_item("samples", stats.iter().map(|s| s.samples as f64).collect::<Vec<_>>().into_pyarray(py))?;
    let lines = stats.first().map_or(0, |s| s.slack_samples.len());
    let slack = ndarray::Array2::from_shape_fn((stats.len(), lines), |(r, l)| {
        stats[r].slack_samples.get(l).map_or(f64::NAN, |&c| c as f64 / stats[r].samples.max(1) as f64)
    });
    d.set_item("tension_slack_fraction", slack.into_pyarray(py))?;
    Ok(d.into_any())
}

fn method(name: &str) -> PyResult<GumbelMethod> {
    match name {
        "moments" => Ok(GumbelMethod::Moments),
        "mle" => Ok(GumbelMethod::MaximumLikelihood),
        other => Err(to_pyerr(FostError::input("method", format!("expected 'moments' or 'mle', got {other:?}")))),
    }
}

/// A Gumbel distribution fitted to maxima (`fost_core::extremes::GumbelFit`): the fit is made
/// once, its quantiles and intervals are evaluated from the fitted parameters.
#[pyclass(frozen, module = "fost._core", name = "GumbelFit")]
pub struct PyGumbelFit {
    inner: GumbelFit,
}

fn method_name(m: GumbelMethod) -> &'static str {
    match m {
        GumbelMethod::Moments => "moments",
        GumbelMethod::MaximumLikelihood => "mle",
    }
}

#[pymethods]
impl PyGumbelFit {
    /// A fit given by its parameters (as fitted before: nothing is refitted).
    #[new]
    #[pyo3(signature = (location, scale, n, method))]
    fn new(location: f64, scale: f64, n: usize, method: &str) -> PyResult<Self> {
        let inner = GumbelFit::new(location, scale, n, self::method(method)?).map_err(to_pyerr)?;
        Ok(PyGumbelFit { inner })
    }
    /// Location mu: the mode, i.e. the most probable maximum.
    #[getter]
    fn location(&self) -> f64 {
        self.inner.location
    }
    /// Scale beta > 0 (0 for maxima without spread: the degenerate distribution).
    #[getter]
    fn scale(&self) -> f64 {
        self.inner.scale
    }
    /// Number of maxima fitted.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n
    }
    /// "mle" or "moments".
    #[getter]
    fn method(&self) -> &'static str {
        method_name(self.inner.method)
    }
    /// The p-quantile mu - beta ln(-ln p).
    fn quantile(&self, probability: f64) -> PyResult<f64> {
        self.inner.quantile(probability).map_err(to_pyerr)
    }
    /// Two-sided asymptotic confidence interval (lower, upper) of the p-quantile.
    fn quantile_interval(&self, probability: f64, confidence: f64) -> PyResult<(f64, f64)> {
        self.inner.quantile_interval(probability, confidence).map_err(to_pyerr)
    }
}

/// Gumbel fit of each row of `maxima` (n_groups, n_samples), NaN entries ignored; an error
/// names the row (`maxima[g]`).
#[pyfunction]
#[pyo3(signature = (maxima, *, method))]
fn gumbel_fits(maxima: PyReadonlyArray2<'_, f64>, method: &str) -> PyResult<Vec<PyGumbelFit>> {
    let m = self::method(method)?;
    let x = maxima.as_array();
    x.rows()
        .into_iter()
        .enumerate()
        .map(|(g, row)| {
            let v: Vec<f64> = row.iter().copied().filter(|v| !v.is_nan()).collect();
            fit_gumbel(&v, m).map(|inner| PyGumbelFit { inner }).map_err(|e| to_pyerr(prefix(e, g)))
        })
        .collect()
}

fn prefix(e: FostError, g: usize) -> FostError {
    match e {
        FostError::InvalidInput { field, reason } => FostError::input(format!("{field}[{g}]"), reason),
        other => other,
    }
}

/// Rayleigh estimates of the maxima of k channels (`fost_core::extremes::RayleighMaximum`),
/// each quantity an array (k,).
#[pyclass(frozen, module = "fost._core")]
pub struct RayleighEstimate {
    tz: Vec<f64>,
    n_cycles: Vec<f64>,
    most_probable: Vec<f64>,
    expected: Vec<f64>,
    quantile: Vec<f64>,
    probability: f64,
}

#[pymethods]
impl RayleighEstimate {
    /// Mean zero up-crossing period 2 pi sqrt(m0 / m2) (s).
    #[getter]
    fn tz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.tz.to_pyarray(py)
    }
    /// Number of cycles N = T / Tz.
    #[getter]
    fn n_cycles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.n_cycles.to_pyarray(py)
    }
    /// Most probable maximum sigma sqrt(2 ln N) (above the mean).
    #[getter]
    fn most_probable<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.most_probable.to_pyarray(py)
    }
    /// Expected maximum sigma (sqrt(2 ln N) + gamma / sqrt(2 ln N)) (above the mean).
    #[getter]
    fn expected<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.expected.to_pyarray(py)
    }
    /// The `probability`-quantile of the maximum (above the mean).
    #[getter]
    fn quantile<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.quantile.to_pyarray(py)
    }
    /// The probability of [`quantile`](Self::quantile).
    #[getter]
    fn probability(&self) -> f64 {
        self.probability
    }
}

/// Rayleigh estimate ([`RayleighEstimate`]) for each (m0, m2) pair over `duration` s.
#[pyfunction]
#[pyo3(signature = (m0, m2, *, duration, probability))]
fn rayleigh_estimate(
    m0: PyReadonlyArray1<'_, f64>,
    m2: PyReadonlyArray1<'_, f64>,
    duration: f64,
    probability: f64,
) -> PyResult<RayleighEstimate> {
    let (a, b) = (m0.as_array(), m2.as_array());
    if a.len() != b.len() {
        return Err(to_pyerr(FostError::input("m2", format!("length {}, m0 has {}", b.len(), a.len()))));
    }
    let mut out = RayleighEstimate {
        tz: Vec::with_capacity(a.len()),
        n_cycles: Vec::with_capacity(a.len()),
        most_probable: Vec::with_capacity(a.len()),
        expected: Vec::with_capacity(a.len()),
        quantile: Vec::with_capacity(a.len()),
        probability,
    };
    for k in 0..a.len() {
        let r = rayleigh_maximum(a[k], b[k], duration).map_err(|e| to_pyerr(prefix(e, k)))?;
        out.quantile.push(r.quantile(probability).map_err(to_pyerr)?);
        out.tz.push(r.tz);
        out.n_cycles.push(r.n_cycles);
        out.most_probable.push(r.most_probable);
        out.expected.push(r.expected);
    }
    Ok(out)
}

/// Spectral moments int w^k S(w) dw (trapezoid) of each column of `s` (n_w, n_ch): (n_k, n_ch).
#[pyfunction]
#[pyo3(name = "spectral_moments")]
fn spectral_moments_of<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    s: PyReadonlyArray2<'py, f64>,
    orders: Vec<i32>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Ok(spectral_moments(omega.as_array(), s.as_array(), &orders).map_err(to_pyerr)?.into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_many, m)?)?;
    m.add_class::<PyGumbelFit>()?;
    m.add_function(wrap_pyfunction!(gumbel_fits, m)?)?;
    m.add_function(wrap_pyfunction!(rayleigh_estimate, m)?)?;
    m.add_class::<RayleighEstimate>()?;
    m.add_function(pyo3::wrap_pyfunction!(spectral_moments_of, m)?)
}
