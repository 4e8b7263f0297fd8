//! Bindings of `fost_core::waves`.

use crate::convert::detached;
use fost_core::waves;
use num_complex::Complex64;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;
use std::sync::Arc;

fn err(e: fost_core::FostError) -> PyErr {
    crate::error::to_pyerr(e)
}

/// JONSWAP spectrum S(w) (m^2 s/rad), DNV-RP-C205 eq. 3.5.5.2.
#[pyfunction]
#[pyo3(signature = (omega, hs, tp, gamma=3.3, sigma_a=0.07, sigma_b=0.09))]
fn jonswap<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    hs: f64,
    tp: f64,
    gamma: f64,
    sigma_a: f64,
    sigma_b: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(waves::jonswap(omega.as_array(), hs, tp, gamma, sigma_a, sigma_b).map_err(err)?.into_pyarray(py))
}

/// Pierson-Moskowitz spectrum S(w) (m^2 s/rad), DNV-RP-C205 eq. 3.5.5.1.
#[pyfunction]
fn pierson_moskowitz<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    hs: f64,
    tp: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(waves::pierson_moskowitz(omega.as_array(), hs, tp).map_err(err)?.into_pyarray(py))
}

/// Complex amplitudes sqrt(2 S dw) e^{i phi}, phases from ChaCha20 seeded with `seed`.
#[pyfunction]
fn random_components<'py>(
    py: Python<'py>,
    spectrum: PyReadonlyArray1<'py, f64>,
    dw: f64,
    seed: u64,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    Ok(waves::random_components(spectrum.as_array(), dw, seed).map_err(err)?.into_pyarray(py))
}

/// Transfer functions (n_w, n) interpolated to `w` (linear in Re/Im; held below, zero above).
#[pyfunction]
fn interpolate_transfer<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    x: PyReadonlyArray2<'py, Complex64>,
    w: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
    Ok(waves::interpolate_transfer(omega.as_array(), x.as_array(), w.as_array()).map_err(err)?.into_pyarray(py))
}

/// Row-major (n_samples, width) arrays from numpy's allocator, filled by the core: in the bench
/// about 800 page faults per 3-hour sea instead of 3000 to 5000 with arrays the core allocated
/// (numpy asks for huge pages and keeps freed blocks; each fault costs microseconds here).
fn synthesize_into<'py>(
    py: Python<'py>,
    c: PyReadonlyArray1<'py, Complex64>,
    k0: usize,
    transfer: PyReadonlyArray2<'py, Complex64>,
    n_fft: usize,
    n_samples: usize,
    widths: &[usize],
    threads: Option<usize>,
) -> PyResult<Vec<Bound<'py, PyArray2<f64>>>> {
    let (c, t) = (c.as_array(), transfer.as_array());
    if widths.iter().sum::<usize>() != t.ncols() {
        return Err(err(fost_core::FostError::input(
            "split",
            format!("blocks of {widths:?} columns for {} channels", t.ncols()),
        )));
    }
    // SAFETY: uninitialised, but `synthesize_grid_into` writes every element or fails, and on
    // failure the arrays are dropped unread.
    let arrays: Vec<_> = widths.iter().map(|&w| unsafe { PyArray2::<f64>::new(py, [n_samples, w], false) }).collect();
    {
        let mut rw: Vec<_> = arrays.iter().map(|a| a.readwrite()).collect();
        let mut views: Vec<_> = rw.iter_mut().map(|a| a.as_array_mut()).collect();
        let opts = waves::GridOptions { threads, ..Default::default() };
        detached(py, |_| waves::synthesize_grid_into(c, k0, t, n_fft, &mut views, opts))?;
    }
    Ok(arrays)
}

/// Re sum_k c_k T(w_k) e^{i w_k t_j} on the FFT grid w_k = (k0 + k) 2 pi / (n_fft h), by
/// polyphase inverse FFTs; `threads`: None for rayon's pool (serial inside a rayon worker).
#[pyfunction]
#[pyo3(signature = (c, k0, transfer, n_fft, n_samples, *, threads=None))]
fn synthesize_grid<'py>(
    py: Python<'py>,
    c: PyReadonlyArray1<'py, Complex64>,
    k0: usize,
    transfer: PyReadonlyArray2<'py, Complex64>,
    n_fft: usize,
    n_samples: usize,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let nch = transfer.as_array().ncols();
    let mut out = synthesize_into(py, c, k0, transfer, n_fft, n_samples, &[nch], threads)?;
    Ok(out.pop().expect("one block"))
}

type Pair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// As `synthesize_grid`, the first `split` channels and the others as two contiguous arrays.
#[pyfunction]
#[pyo3(signature = (c, k0, transfer, n_fft, n_samples, *, split, threads=None))]
fn synthesize_grid_split<'py>(
    py: Python<'py>,
    c: PyReadonlyArray1<'py, Complex64>,
    k0: usize,
    transfer: PyReadonlyArray2<'py, Complex64>,
    n_fft: usize,
    n_samples: usize,
    split: usize,
    threads: Option<usize>,
) -> PyResult<Pair<'py>> {
    let widths = [split, transfer.as_array().ncols().saturating_sub(split)];
    let mut out = synthesize_into(py, c, k0, transfer, n_fft, n_samples, &widths, threads)?;
    let rest = out.pop().expect("two blocks");
    Ok((out.pop().expect("two blocks"), rest))
}

/// Threads the synthesis uses for `threads` (None: rayon's global pool).
#[pyfunction]
#[pyo3(signature = (threads=None))]
fn synthesis_threads(threads: Option<usize>) -> usize {
    waves::grid_threads(threads)
}

/// Smallest 2^a 3^b 5^c >= n, the FFT lengths the synthesis uses.
#[pyfunction]
fn fast_len(n: usize) -> usize {
    waves::fast_len(n)
}

/// Re sum_k c_k T(w_k) e^{i w_k t_j} at t_j = j h by direct summation.
#[pyfunction]
fn synthesize_direct<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    c: PyReadonlyArray1<'py, Complex64>,
    transfer: PyReadonlyArray2<'py, Complex64>,
    h: f64,
    n_samples: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (o, c, t) = (omega.as_array(), c.as_array(), transfer.as_array());
    Ok(detached(py, |_| waves::synthesize_direct(o, c, t, h, n_samples))?.into_pyarray(py))
}

/// A record filtered by transfer functions given on the FFT grid (n_fft/2 + 1, n_ch).
#[pyfunction]
fn filter_record<'py>(
    py: Python<'py>,
    record: PyReadonlyArray1<'py, f64>,
    transfer: PyReadonlyArray2<'py, Complex64>,
    n_fft: usize,
    n_samples: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (r, t) = (record.as_array(), transfer.as_array());
    Ok(detached(py, |_| waves::filter_record(r, t, n_fft, n_samples))?.into_pyarray(py))
}

/// A spectral sea made a time chunk at a time (`fost_core::waves::ChunkedSynthesis`): channel 0
/// the elevation, channels 1.. the excitation. Passed to `CumminsSystem.run(sea=...)` and
/// returned by `run_many`'s `realise`, so that a run holds O(K + chunk) numbers.
#[pyclass(frozen, module = "fost._core")]
pub struct ChunkedSea {
    pub inner: Arc<fost_core::cummins::SeaSource>,
}

#[pymethods]
impl ChunkedSea {
    #[new]
    #[pyo3(signature = (c, k0, transfer, n_fft, *, chunk=None))]
    fn new(
        c: PyReadonlyArray1<'_, Complex64>,
        k0: usize,
        transfer: PyReadonlyArray2<'_, Complex64>,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> PyResult<Self> {
        let synth = waves::ChunkedSynthesis::new(c.as_array(), k0, transfer.as_array(), n_fft, chunk).map_err(err)?;
        Ok(Self { inner: Arc::new(fost_core::cummins::SeaSource { synth }) })
    }

    /// Rows filled per chunk.
    #[getter]
    fn chunk(&self) -> usize {
        self.inner.synth.chunk()
    }

    /// Bytes of components, chirps and transform held, and of the FFT buffers kept once rows
    /// have been filled.
    #[getter]
    fn held_bytes(&self) -> usize {
        8 * self.inner.synth.held_len()
    }

    /// Rows [j0, j0 + rows) of every channel (rows, n_ch), in chunks.
    fn fill<'py>(&self, py: Python<'py>, j0: usize, rows: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let syn = &self.inner.synth;
        let out = detached(py, |_| {
            let mut out = ndarray::Array2::zeros((rows, syn.channels()));
            let mut j = 0;
            while j < rows {
                let r = syn.chunk().min(rows - j);
                let mut part = out.slice_mut(ndarray::s![j..j + r, ..]);
                let mut block = ndarray::Array2::zeros((r, syn.channels()));
                syn.fill_into(j0 + j, &mut [block.view_mut()])?;
                part.assign(&block);
                j += r;
            }
            Ok(out)
        })?;
        Ok(out.into_pyarray(py))
    }
}

/// The slow-drift (difference-frequency) force of one realisation, made a time chunk at a time
/// (`fost_core::waves::drift`): Newman's approximation or a full QTF. Passed to
/// `CumminsSystem.run(drift=...)` and returned by `run_many`'s `realise`.
#[pyclass(frozen, module = "fost._core")]
pub struct DriftForce {
    pub inner: Arc<fost_core::cummins::DriftSource>,
}

#[pymethods]
impl DriftForce {
    /// Newman's approximation Q_ij = (D_i + D_j) / 2 for the components `c` at
    /// w_k = (k0 + k) dw and the drift coefficients `drift` (K, n) at them.
    #[staticmethod]
    #[pyo3(signature = (c, k0, drift, n_fft, *, chunk=None))]
    fn newman(
        py: Python<'_>,
        c: PyReadonlyArray1<'_, Complex64>,
        k0: usize,
        drift: PyReadonlyArray2<'_, f64>,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> PyResult<Self> {
        let (c, d) = (c.as_array(), drift.as_array());
        let synth = detached(py, |_| waves::DriftSynthesis::newman(c, k0, d, n_fft, chunk))?;
        Ok(Self { inner: Arc::new(fost_core::cummins::DriftSource { synth }) })
    }

    /// The full difference-frequency QTF `qtf` (n_q, n_q, n) on `qtf_omega`, interpolated
    /// bilinearly to the component pairs, differences m dw up to m = `m_max`.
    #[staticmethod]
    #[pyo3(signature = (c, k0, dw, qtf_omega, qtf, m_max, n_fft, *, chunk=None))]
    #[allow(clippy::too_many_arguments)]
    fn qtf(
        py: Python<'_>,
        c: PyReadonlyArray1<'_, Complex64>,
        k0: usize,
        dw: f64,
        qtf_omega: PyReadonlyArray1<'_, f64>,
        qtf: PyReadonlyArray3<'_, Complex64>,
        m_max: usize,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> PyResult<Self> {
        let (c, qw, q) = (c.as_array(), qtf_omega.as_array(), qtf.as_array());
        let synth = detached(py, |_| waves::DriftSynthesis::qtf(c, k0, dw, qw, q, m_max, n_fft, chunk))?;
        Ok(Self { inner: Arc::new(fost_core::cummins::DriftSource { synth }) })
    }

    /// Rows filled per chunk.
    #[getter]
    fn chunk(&self) -> usize {
        self.inner.synth.chunk()
    }

    /// Bytes of components, chirps and transform held.
    #[getter]
    fn held_bytes(&self) -> usize {
        8 * self.inner.synth.held_len()
    }

    /// Rows [j0, j0 + rows) of the drift force (rows, n), in chunks.
    fn fill<'py>(&self, py: Python<'py>, j0: usize, rows: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let syn = &self.inner.synth;
        let n = syn.dofs();
        let out = detached(py, |_| {
            let mut out = vec![0.0; rows * n];
            let mut j = 0;
            while j < rows {
                let r = syn.chunk().min(rows - j);
                syn.fill(j0 + j, r, &mut out[j * n..(j + r) * n])?;
                j += r;
            }
            ndarray::Array2::from_shape_vec((rows, n), out)
                .map_err(|e| fost_core::FostError::input("rows", e.to_string()))
        })?;
        Ok(out.into_pyarray(py))
    }
}

/// The difference-frequency components b_0 .. b_M (M + 1, n) of a QTF for the components `c`
/// at w_k = (k0 + k) dw (`fost_core::waves::difference_components`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn difference_components<'py>(
    py: Python<'py>,
    c: PyReadonlyArray1<'py, Complex64>,
    k0: usize,
    dw: f64,
    qtf_omega: PyReadonlyArray1<'py, f64>,
    qtf: PyReadonlyArray3<'py, Complex64>,
    m_max: usize,
) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
    let (c, qw, q) = (c.as_array(), qtf_omega.as_array(), qtf.as_array());
    Ok(detached(py, |_| waves::difference_components(c, k0, dw, qw, q, m_max))?.into_pyarray(py))
}

/// The wave-drift damping matrix (n, n) by Aranha's formula for the drift coefficients `drift`
/// (n_omega, n) on `omega`, at `heading`, in the sea of components `a2` at `w`
/// (`fost_core::waves::wave_drift_damping`).
#[pyfunction]
fn wave_drift_damping<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    drift: PyReadonlyArray2<'py, f64>,
    w: PyReadonlyArray1<'py, f64>,
    a2: PyReadonlyArray1<'py, f64>,
    heading: f64,
    g: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (o, d, w, a2) = (omega.as_array(), drift.as_array(), w.as_array(), a2.as_array());
    Ok(waves::wave_drift_damping(o, d, w, a2, heading, g).map_err(err)?.into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ChunkedSea>()?;
    m.add_function(wrap_pyfunction!(wave_drift_damping, m)?)?;
    m.add_class::<DriftForce>()?;
    m.add_function(wrap_pyfunction!(difference_components, m)?)?;
    m.add_function(wrap_pyfunction!(jonswap, m)?)?;
    m.add_function(wrap_pyfunction!(pierson_moskowitz, m)?)?;
    m.add_function(wrap_pyfunction!(random_components, m)?)?;
    m.add_function(wrap_pyfunction!(interpolate_transfer, m)?)?;
    m.add_function(wrap_pyfunction!(synthesize_grid, m)?)?;
    m.add_function(wrap_pyfunction!(synthesize_grid_split, m)?)?;
    m.add_function(wrap_pyfunction!(synthesis_threads, m)?)?;
    m.add_function(wrap_pyfunction!(fast_len, m)?)?;
    m.add_function(wrap_pyfunction!(synthesize_direct, m)?)?;
    m.add_function(wrap_pyfunction!(filter_record, m)?)
}
