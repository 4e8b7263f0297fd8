//! Bindings of `fost_core::kernel` and `fost_core::statespace` (conversion only).

use crate::convert::detached;
use fost_core::kernel::quadrature::Interpolation;
use fost_core::kernel::{self, Method, Quadrature, Resample, Settings};
use fost_core::statespace::{self, FitSettings, Fits, FrequencyData, Mode, Motion, PairFit, Pole, Realisation};
use fost_core::FostError;
use ndarray::{Array2, ArrayView2};
use num_complex::Complex64;
use numpy::{IntoPyArray, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3, ToPyArray};
use pyo3::prelude::*;

type Arr2<'py> = Bound<'py, PyArray2<f64>>;
type Arr3<'py> = Bound<'py, PyArray3<f64>>;

/// The kernel options given from Python over the core's defaults (`Settings::default()`, the
/// one place they are defined): `None` keeps the default.
#[allow(clippy::too_many_arguments)]
fn settings(
    method: Option<&str>,
    interpolation: Option<&str>,
    quadrature: Option<&str>,
    domega: Option<f64>,
    n_resample: Option<usize>,
    tail: Option<bool>,
    low_frequency: Option<bool>,
    tail_points: Option<usize>,
    zero_tol: Option<f64>,
    resample_over_omega: Option<bool>,
    resample_range: Option<(f64, f64)>,
) -> fost_core::Result<Settings> {
    let mut st = Settings::default();
    if let Some(m) = method {
        st.method = match m {
            "damping" => Method::Damping,
            "added_mass" => Method::AddedMass,
            "combined" => Method::Combined,
            other => return Err(FostError::input("method", format!("unknown method {other:?}"))),
        };
    }
    if let Some(i) = interpolation {
        st.interpolation = match i {
            "cubic" => Interpolation::Cubic,
            "linear" => Interpolation::Linear,
            other => return Err(FostError::input("interpolation", format!("unknown interpolation {other:?}"))),
        };
    }
    if let Some(q) = quadrature {
        st.quadrature = match q {
            "filon" => Quadrature::Filon,
            "trapezoid" => Quadrature::Trapezoid,
            other => return Err(FostError::input("quadrature", format!("unknown quadrature {other:?}"))),
        };
    }
    st.resample = match (domega, n_resample) {
        (Some(_), Some(_)) => return Err(FostError::input("domega", "give domega or n_resample, not both")),
        (Some(d), None) => Resample::Step(d),
        (None, Some(n)) => Resample::Points(n),
        (None, None) => st.resample,
    };
    st.tail = tail.unwrap_or(st.tail);
    st.low_frequency = low_frequency.unwrap_or(st.low_frequency);
    st.tail_points = tail_points.unwrap_or(st.tail_points);
    st.zero_tol = zero_tol.unwrap_or(st.zero_tol);
    st.resample_over_omega = resample_over_omega.unwrap_or(st.resample_over_omega);
    st.resample_range = resample_range.or(st.resample_range);
    Ok(st)
}

/// Every choice a retardation kernel depends on (`fost_core::kernel::Settings`): an option not
/// given keeps the core's default; `recipe("bemio")` is [`Settings::bemio`] (WEC-Sim BEMIO
/// `radiationIRF`), the recipe's one definition.
#[pyclass(frozen, module = "fost._core")]
pub struct KernelSettings {
    inner: Settings,
}

#[pymethods]
impl KernelSettings {
    #[new]
    #[pyo3(signature = (*, method=None, interpolation=None, quadrature=None, domega=None, n_resample=None,
        tail=None, low_frequency=None, tail_points=None, zero_tol=None, resample_over_omega=None, omega_range=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        method: Option<&str>,
        interpolation: Option<&str>,
        quadrature: Option<&str>,
        domega: Option<f64>,
        n_resample: Option<usize>,
        tail: Option<bool>,
        low_frequency: Option<bool>,
        tail_points: Option<usize>,
        zero_tol: Option<f64>,
        resample_over_omega: Option<bool>,
        omega_range: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        let inner = settings(
            method,
            interpolation,
            quadrature,
            domega,
            n_resample,
            tail,
            low_frequency,
            tail_points,
            zero_tol,
            resample_over_omega,
            omega_range,
        )
        .map_err(crate::error::to_pyerr)?;
        Ok(KernelSettings { inner })
    }
    /// The settings of a named recipe: "bemio" (WEC-Sim BEMIO `radiationIRF`).
    #[staticmethod]
    fn recipe(name: &str) -> PyResult<Self> {
        match name {
            "bemio" => Ok(KernelSettings { inner: Settings::bemio() }),
            other => Err(crate::error::to_pyerr(FostError::input(
                "recipe",
                format!("unknown recipe {other:?} (known: 'bemio')"),
            ))),
        }
    }
    /// "damping", "added_mass" or "combined".
    #[getter]
    fn method(&self) -> &'static str {
        match self.inner.method {
            Method::Damping => "damping",
            Method::AddedMass => "added_mass",
            Method::Combined => "combined",
        }
    }
    /// "cubic" or "linear".
    #[getter]
    fn interpolation(&self) -> &'static str {
        match self.inner.interpolation {
            Interpolation::Linear => "linear",
            Interpolation::Cubic => "cubic",
        }
    }
    /// "filon" or "trapezoid".
    #[getter]
    fn quadrature(&self) -> &'static str {
        match self.inner.quadrature {
            Quadrature::Filon => "filon",
            Quadrature::Trapezoid => "trapezoid",
        }
    }
    /// Resampling step (rad/s), if resampled by step.
    #[getter]
    fn domega(&self) -> Option<f64> {
        match self.inner.resample {
            Resample::Step(h) => Some(h),
            _ => None,
        }
    }
    /// Number of resampled points, if resampled by count.
    #[getter]
    fn n_resample(&self) -> Option<usize> {
        match self.inner.resample {
            Resample::Points(n) => Some(n),
            _ => None,
        }
    }
    /// Whether the fitted power-law high-frequency tail is added.
    #[getter]
    fn tail(&self) -> bool {
        self.inner.tail
    }
    /// Whether the [0, w_0] extension is added.
    #[getter]
    fn low_frequency(&self) -> bool {
        self.inner.low_frequency
    }
    /// Number of last frequencies the tail exponent is fitted to.
    #[getter]
    fn tail_points(&self) -> usize {
        self.inner.tail_points
    }
    /// Relative size below which a DOF pair is skipped.
    #[getter]
    fn zero_tol(&self) -> f64 {
        self.inner.zero_tol
    }
    /// Whether y / w is resampled instead of y (BEMIO).
    #[getter]
    fn resample_over_omega(&self) -> bool {
        self.inner.resample_over_omega
    }
    /// Frequency range (rad/s) of the resampled grid, if not the data's.
    #[getter]
    fn omega_range(&self) -> Option<(f64, f64)> {
        self.inner.resample_range
    }
}

/// Retardation kernels of every DOF pair with their diagnostics (`fost_core::kernel::Kernel`).
#[pyclass(frozen, module = "fost._core", name = "RetardationKernel")]
pub struct PyKernel {
    inner: kernel::Kernel,
}

#[pymethods]
impl PyKernel {
    /// K(t_k)_ij (n_t, n, n).
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Arr3<'py> {
        self.inner.values.to_pyarray(py)
    }
    /// max_t |tail contribution| per pair (n, n).
    #[getter]
    fn tail<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.inner.tail.to_pyarray(py)
    }
    /// Estimated max_t error per pair (n, n).
    #[getter]
    fn error<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.inner.error.to_pyarray(py)
    }
    /// Fitted damping-tail exponent per pair (n, n), 0 where no tail was used.
    #[getter]
    fn tail_exponent<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.inner.tail_exponent.to_pyarray(py)
    }
    /// Pairs that were computed (n, n); the others are zero.
    #[getter]
    fn active<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        self.inner.active.to_pyarray(py)
    }
}

/// Retardation kernels ([`PyKernel`]) from the frequency-domain coefficients.
#[pyfunction]
#[pyo3(signature = (omega, damping, t, settings=None, *, added_mass=None, added_mass_inf=None,
    added_mass_zero=None))]
fn retardation<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    damping: PyReadonlyArray3<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
    settings: Option<PyRef<'py, KernelSettings>>,
    added_mass: Option<PyReadonlyArray3<'py, f64>>,
    added_mass_inf: Option<PyReadonlyArray2<'py, f64>>,
    added_mass_zero: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<PyKernel> {
    let st = settings.map(|s| s.inner.clone()).unwrap_or_default();
    let (o, b, tt) = (omega.as_array(), damping.as_array(), t.as_array());
    let a = added_mass.as_ref().map(|a| a.as_array());
    let ai = added_mass_inf.as_ref().map(|a| a.as_array());
    let a0 = added_mass_zero.as_ref().map(|a| a.as_array());
    let inner = detached(py, |_| kernel::retardation(o, b, a, ai, a0, tt, &st))?;
    Ok(PyKernel { inner })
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
#[pyo3(signature = (omega, damping, added_mass, *, duration=None, interpolation=None, tail=None,
    low_frequency=None, tail_points=None, zero_tol=None))]
fn estimate_added_mass_inf<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    damping: PyReadonlyArray3<'py, f64>,
    added_mass: PyReadonlyArray3<'py, f64>,
    duration: Option<f64>,
    interpolation: Option<&str>,
    tail: Option<bool>,
    low_frequency: Option<bool>,
    tail_points: Option<usize>,
    zero_tol: Option<f64>,
) -> PyResult<(Arr2<'py>, Arr2<'py>, Arr3<'py>)> {
    // Ogilvie's relation needs the damping form by Filon on the data's own grid
    let st = settings(
        Some("damping"),
        interpolation,
        Some("filon"),
        None,
        None,
        tail,
        low_frequency,
        tail_points,
        zero_tol,
        Some(false),
        None,
    )
    .map_err(crate::error::to_pyerr)?;
    let (o, b, a) = (omega.as_array(), damping.as_array(), added_mass.as_array());
    let (ai, sp, per) = detached(py, |_| kernel::estimate_added_mass_inf(o, b, a, &st, duration))?;
    Ok((ai.into_pyarray(py), sp.into_pyarray(py), per.into_pyarray(py)))
}

/// Modes as a table: pair (n_modes, 2) [i, j] and params (n_modes, 4) [Re s, Im s, p, q]
/// (Im s = 0: a real pole with amplitude p; Im s > 0: e^{Re s t} (p cos + q sin)(Im s t)).
fn modes_table(fits: &Fits) -> (Array2<i64>, Array2<f64>) {
    let rows: Vec<(usize, usize, Mode)> =
        fits.pairs.iter().flat_map(|p| p.modes.iter().map(move |m| (p.i, p.j, *m))).collect();
    let mut pair = Array2::<i64>::zeros((rows.len(), 2));
    let mut par = Array2::<f64>::zeros((rows.len(), 4));
    for (r, (i, j, m)) in rows.into_iter().enumerate() {
        pair[[r, 0]] = i as i64;
        pair[[r, 1]] = j as i64;
        let v = match m {
            Mode::Real { s, r } => [s, 0.0, r, 0.0],
            Mode::Pair { sigma, w, p, q } => [sigma, w, p, q],
        };
        for (c, x) in v.into_iter().enumerate() {
            par[[r, c]] = x;
        }
    }
    (pair, par)
}

fn fits_from_table(n: usize, pair: ArrayView2<i64>, par: ArrayView2<f64>) -> fost_core::Result<Fits> {
    if pair.ncols() != 2 || par.ncols() != 4 || pair.nrows() != par.nrows() {
        return Err(FostError::input("modes", "expected pair (m, 2) and params (m, 4)"));
    }
    let mut pairs: Vec<PairFit> = Vec::new();
    for r in 0..pair.nrows() {
        let (i, j) = (pair[[r, 0]], pair[[r, 1]]);
        if i < 0 || j < 0 || i as usize >= n || j as usize >= n {
            return Err(FostError::input("modes", format!("pair ({i}, {j}) out of range for n = {n}")));
        }
        let (i, j) = (i as usize, j as usize);
        let v = par.row(r);
        let mode = if v[1] == 0.0 {
            Mode::Real { s: v[0], r: v[2] }
        } else {
            Mode::Pair { sigma: v[0], w: v[1], p: v[2], q: v[3] }
        };
        match pairs.last_mut() {
            Some(p) if p.i == i && p.j == j => p.modes.push(mode),
            _ => pairs.push(PairFit {
                i,
                j,
                modes: vec![mode],
                k_error: f64::NAN,
                b_error: f64::NAN,
                a_error: f64::NAN,
                min_damping: f64::NAN,
                converged: true,
                reflected: 0,
            }),
        }
    }
    Ok(Fits { n, pairs, dropped: Vec::new() })
}

/// The columns of a per-pair fit's `stats` table, in order (the one definition of its layout).
const PAIR_STATS: [&str; 7] = ["order", "k_error", "b_error", "a_error", "min_damping", "converged", "reflected"];
/// The columns of a modes table's `mode_params`, in order: a real pole (`im_s` = 0) contributes
/// p e^{s t}, a complex pair e^{Re s t} (p cos + q sin)(Im s t).
const MODE_PARAMS: [&str; 4] = ["re_s", "im_s", "p", "q"];

/// Per-pair modal fit of a kernel ([`ModalFit`]).
#[pyfunction]
#[pyo3(signature = (t, kernel, *, omega=None, damping=None, excess_added_mass=None, tol=0.01,
    freq_tol=0.01, max_order=48, drop_tol=1e-2, hankel_samples=240, check_added_mass=false, exclude=Vec::new(), repair_passivity=true))]
fn fit_state_space<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    kernel: PyReadonlyArray3<'py, f64>,
    omega: Option<PyReadonlyArray1<'py, f64>>,
    damping: Option<PyReadonlyArray3<'py, f64>>,
    excess_added_mass: Option<PyReadonlyArray3<'py, f64>>,
    tol: f64,
    freq_tol: f64,
    max_order: usize,
    drop_tol: f64,
    hankel_samples: usize,
    check_added_mass: bool,
    exclude: Vec<usize>,
    repair_passivity: bool,
) -> PyResult<ModalFit> {
    let st =
        FitSettings { tol, freq_tol, max_order, drop_tol, hankel_samples, check_added_mass, exclude, repair_passivity };
    let (tt, k) = (t.as_array(), kernel.as_array());
    let freq = match (&omega, &damping) {
        (Some(o), Some(b)) => Some(FrequencyData {
            omega: o.as_array(),
            damping: b.as_array(),
            excess_added_mass: excess_added_mass.as_ref().map(|a| a.as_array()),
        }),
        (None, None) => None,
        _ => {
            return Err(crate::error::to_pyerr(FostError::input("omega/damping", "give both or neither")));
        }
    };
    let fits = detached(py, |_| statespace::fit(tt, k, freq, &st))?;
    Ok(ModalFit { fits })
}

/// A per-pair modal realisation of a kernel (`fost_core::statespace::Fits`): from a fit, or
/// from its modes table (a file read back); assembly and responses from the modes it holds.
#[pyclass(frozen, module = "fost._core")]
pub struct ModalFit {
    fits: Fits,
}

#[pymethods]
impl ModalFit {
    /// The realisation of a modes table: pair (m, 2) [i, j], params (m, 4) with columns
    /// [`MODE_PARAMS`] (a read-back fit: its per-pair statistics are unknown, NaN).
    #[new]
    fn new(n: usize, mode_pair: PyReadonlyArray2<'_, i64>, mode_params: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        let fits = fits_from_table(n, mode_pair.as_array(), mode_params.as_array()).map_err(crate::error::to_pyerr)?;
        Ok(ModalFit { fits })
    }
    /// Number of DOFs n.
    #[getter]
    fn n(&self) -> usize {
        self.fits.n
    }
    /// The modes' DOF pairs (m, 2) [i, j].
    #[getter]
    fn mode_pair<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        modes_table(&self.fits).0.into_pyarray(py)
    }
    /// The modes' parameters (m, 4), columns [`MODE_PARAMS`].
    #[getter]
    fn mode_params<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        modes_table(&self.fits).1.into_pyarray(py)
    }
    /// The fitted pairs (p, 2) [i, j], in state order.
    #[getter]
    fn fitted_pairs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let p = &self.fits.pairs;
        Array2::from_shape_fn((p.len(), 2), |(r, c)| if c == 0 { p[r].i as i64 } else { p[r].j as i64 })
            .into_pyarray(py)
    }
    /// The pairs dropped as zero (d, 2) [i, j].
    #[getter]
    fn dropped<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let d = &self.fits.dropped;
        Array2::from_shape_fn((d.len(), 2), |(r, c)| if c == 0 { d[r].0 as i64 } else { d[r].1 as i64 })
            .into_pyarray(py)
    }
    /// Each fitted pair's statistics (p, 7), columns [`PAIR_STATS`].
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        let p = &self.fits.pairs;
        Array2::from_shape_fn((p.len(), PAIR_STATS.len()), |(r, c)| {
            let f = &p[r];
            match PAIR_STATS[c] {
                "order" => f.order() as f64,
                "k_error" => f.k_error,
                "b_error" => f.b_error,
                "a_error" => f.a_error,
                "min_damping" => f.min_damping,
                "converged" => f64::from(u8::from(f.converged)),
                _ => f.reflected as f64,
            }
        })
        .into_pyarray(py)
    }
    /// The assembled realisation (A (m, m), B (m, n), C (n, m), D (n, n)).
    fn assemble<'py>(&self, py: Python<'py>) -> (Arr2<'py>, Arr2<'py>, Arr2<'py>, Arr2<'py>) {
        let (a, b, c, d) = self.fits.assemble();
        (a.into_pyarray(py), b.into_pyarray(py), c.into_pyarray(py), d.into_pyarray(py))
    }
    /// Impulse response K_fit(t) (n_t, n, n).
    fn impulse<'py>(&self, py: Python<'py>, t: PyReadonlyArray1<'py, f64>) -> Arr3<'py> {
        self.fits.impulse(t.as_array()).into_pyarray(py)
    }
    /// Frequency response K^_fit(w) (n_w, n, n), complex.
    fn frequency_response<'py>(
        &self,
        py: Python<'py>,
        omega: PyReadonlyArray1<'py, f64>,
    ) -> Bound<'py, PyArray3<Complex64>> {
        self.fits.frequency_response(omega.as_array()).into_pyarray(py)
    }
}

/// Internal-liquid kernel: (values (n_t, n, n), a_inf (n, n), pole masses (n_p, n, n),
/// remainder (n, n)).
#[pyfunction]
#[pyo3(signature = (omega, a_internal, t, poles, *, pole_masses=None, added_mass_inf=None, tail=true))]
fn internal_retardation<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    a_internal: PyReadonlyArray3<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
    poles: Vec<f64>,
    pole_masses: Option<PyReadonlyArray3<'py, f64>>,
    added_mass_inf: Option<PyReadonlyArray2<'py, f64>>,
    tail: bool,
) -> PyResult<(Arr3<'py>, Arr2<'py>, Arr3<'py>, Arr2<'py>)> {
    let (o, a, tt) = (omega.as_array(), a_internal.as_array(), t.as_array());
    let pm = pole_masses.as_ref().map(|m| m.as_array());
    let ai = added_mass_inf.as_ref().map(|m| m.as_array());
    let k = detached(py, |_| kernel::internal_retardation(o, a, &poles, pm, ai, tt, tail))?;
    Ok((
        k.values.into_pyarray(py),
        k.added_mass_inf.into_pyarray(py),
        k.pole_masses.into_pyarray(py),
        k.remainder.into_pyarray(py),
    ))
}

/// The thesis's resampled trapezoid internal kernel (frequency-step study only).
#[pyfunction]
fn internal_retardation_resampled<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    a_internal: PyReadonlyArray3<'py, f64>,
    added_mass_inf: PyReadonlyArray2<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
    domega: f64,
) -> PyResult<Arr3<'py>> {
    let (o, a, ai, tt) = (omega.as_array(), a_internal.as_array(), added_mass_inf.as_array(), t.as_array());
    let k = detached(py, |_| kernel::internal_retardation_resampled(o, a, ai, tt, domega))?;
    Ok(k.into_pyarray(py))
}

/// Poles (rad/s) found in the diagonal of a(w).
#[pyfunction]
fn detect_poles(omega: PyReadonlyArray1<'_, f64>, a_internal: PyReadonlyArray3<'_, f64>) -> Vec<f64> {
    kernel::internal::detect_poles(omega.as_array(), a_internal.as_array())
}

/// Heave correction of thesis eq. 4.5.
#[pyfunction]
#[pyo3(signature = (omega, a33_total, a33_external, c33_tank, *, g=9.81, depth=f64::INFINITY))]
fn heave_correction<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    a33_total: PyReadonlyArray1<'py, f64>,
    a33_external: PyReadonlyArray1<'py, f64>,
    c33_tank: f64,
    g: f64,
    depth: f64,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let r =
        kernel::heave_correction(omega.as_array(), a33_total.as_array(), a33_external.as_array(), c33_tank, g, depth)
            .map_err(crate::error::to_pyerr)?;
    Ok(r.into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(internal_retardation, m)?)?;
    m.add_class::<KernelSettings>()?;
    m.add_function(wrap_pyfunction!(internal_retardation_resampled, m)?)?;
    m.add_function(wrap_pyfunction!(detect_poles, m)?)?;
    m.add_function(wrap_pyfunction!(heave_correction, m)?)?;
    m.add_function(wrap_pyfunction!(fit_state_space, m)?)?;
    m.add_class::<ModalFit>()?;
    m.add_function(wrap_pyfunction!(fit_state_space_shared, m)?)?;
    m.add_function(wrap_pyfunction!(shared_impulse, m)?)?;
    m.add_function(wrap_pyfunction!(shared_frequency_response, m)?)?;
    m.add_class::<PyKernel>()?;
    m.add("PAIR_STATS", pyo3::types::PyTuple::new(m.py(), PAIR_STATS)?)?;
    m.add("MODE_PARAMS", pyo3::types::PyTuple::new(m.py(), MODE_PARAMS)?)?;
    m.add_function(wrap_pyfunction!(retardation, m)?)?;
    m.add_function(wrap_pyfunction!(kramers_kronig, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_added_mass_inf, m)?)?;
    Ok(())
}

type SharedOut<'py> =
    (Arr2<'py>, Arr2<'py>, Arr2<'py>, Bound<'py, numpy::PyArray1<f64>>, Bound<'py, numpy::PyArray1<f64>>);

/// Shared-pole (MIMO) realisation of a kernel: (poles (m, 2) [sigma, w] (w = 0: real pole),
/// b (r, n), c (n, r), stats [k_error, b_error, a_error, motion_error, min_damping, converged,
/// reflected, era_order], normalised Hankel singular values).
#[pyfunction]
#[pyo3(signature = (t, kernel, *, omega=None, damping=None, excess_added_mass=None, mass=None,
    linear_damping=None, stiffness=None, motion_tol=0.002, tol=0.01, freq_tol=0.01, max_order=160,
    drop_tol=1e-2, hankel_samples=240, check_added_mass=false, exclude=Vec::new()))]
fn fit_state_space_shared<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    kernel: PyReadonlyArray3<'py, f64>,
    omega: Option<PyReadonlyArray1<'py, f64>>,
    damping: Option<PyReadonlyArray3<'py, f64>>,
    excess_added_mass: Option<PyReadonlyArray3<'py, f64>>,
    mass: Option<PyReadonlyArray2<'py, f64>>,
    linear_damping: Option<PyReadonlyArray2<'py, f64>>,
    stiffness: Option<PyReadonlyArray2<'py, f64>>,
    motion_tol: f64,
    tol: f64,
    freq_tol: f64,
    max_order: usize,
    drop_tol: f64,
    hankel_samples: usize,
    check_added_mass: bool,
    exclude: Vec<usize>,
) -> PyResult<SharedOut<'py>> {
    let st = FitSettings {
        tol,
        freq_tol,
        max_order,
        drop_tol,
        hankel_samples,
        check_added_mass,
        exclude,
        repair_passivity: false,
    };
    let (tt, k) = (t.as_array(), kernel.as_array());
    let freq = match (&omega, &damping) {
        (Some(o), Some(b)) => Some(FrequencyData {
            omega: o.as_array(),
            damping: b.as_array(),
            excess_added_mass: excess_added_mass.as_ref().map(|a| a.as_array()),
        }),
        (None, None) => None,
        _ => return Err(crate::error::to_pyerr(FostError::input("omega/damping", "give both or neither"))),
    };
    let motion = match (&mass, &linear_damping, &stiffness) {
        (Some(m), Some(d), Some(c)) => {
            Some(Motion { mass: m.as_array(), damping: d.as_array(), stiffness: c.as_array(), tol: motion_tol })
        }
        (None, None, None) => None,
        _ => {
            return Err(crate::error::to_pyerr(FostError::input(
                "mass/linear_damping/stiffness",
                "give all three or none",
            )));
        }
    };
    let fit = detached(py, |_| statespace::fit_shared(tt, k, freq, motion, &st))?;
    let r = &fit.realisation;
    let poles = pole_table(&r.poles);
    let e = &fit.errors;
    let stats = vec![
        e.k_error,
        e.b_error,
        e.a_error,
        e.motion_error,
        e.min_damping,
        if fit.converged { 1.0 } else { 0.0 },
        fit.reflected as f64,
        fit.era_order as f64,
    ];
    Ok((
        poles.into_pyarray(py),
        r.b.clone().into_pyarray(py),
        r.c.clone().into_pyarray(py),
        ndarray::Array1::from(stats).into_pyarray(py),
        ndarray::Array1::from(fit.hankel_sv.clone()).into_pyarray(py),
    ))
}

fn pole_table(poles: &[Pole]) -> Array2<f64> {
    let mut out = Array2::<f64>::zeros((poles.len(), 2));
    for (k, p) in poles.iter().enumerate() {
        let (s, w) = match *p {
            Pole::Real(s) => (s, 0.0),
            Pole::Pair { sigma, w } => (sigma, w),
        };
        out[[k, 0]] = s;
        out[[k, 1]] = w;
    }
    out
}

fn realisation(poles: ArrayView2<f64>, b: ArrayView2<f64>, c: ArrayView2<f64>) -> fost_core::Result<Realisation> {
    if poles.ncols() != 2 {
        return Err(FostError::input("poles", "expected (m, 2) [sigma, w]"));
    }
    let ps: Vec<Pole> = poles
        .rows()
        .into_iter()
        .map(|r| if r[1] == 0.0 { Pole::Real(r[0]) } else { Pole::Pair { sigma: r[0], w: r[1] } })
        .collect();
    let order: usize = ps.iter().map(Pole::order).sum();
    if b.nrows() != order || c.ncols() != order || b.ncols() != c.nrows() {
        return Err(FostError::input("b/c", format!("shapes {:?} and {:?} for {order} states", b.dim(), c.dim())));
    }
    Ok(Realisation { poles: ps, b: b.to_owned(), c: c.to_owned() })
}

/// Impulse response (n_t, n, n) of a shared realisation.
#[pyfunction]
fn shared_impulse<'py>(
    py: Python<'py>,
    poles: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    c: PyReadonlyArray2<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
) -> PyResult<Arr3<'py>> {
    let r = realisation(poles.as_array(), b.as_array(), c.as_array()).map_err(crate::error::to_pyerr)?;
    let tt = t.as_array().to_vec();
    Ok(r.impulse(&tt).into_pyarray(py))
}

/// Frequency response K^(w) (n_w, n, n) of a shared realisation.
#[pyfunction]
fn shared_frequency_response<'py>(
    py: Python<'py>,
    poles: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    c: PyReadonlyArray2<'py, f64>,
    omega: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray3<Complex64>>> {
    let r = realisation(poles.as_array(), b.as_array(), c.as_array()).map_err(crate::error::to_pyerr)?;
    let n = r.b.ncols();
    let om = omega.as_array();
    let mut out = ndarray::Array3::<Complex64>::zeros((om.len(), n, n));
    for (k, &w) in om.iter().enumerate() {
        out.index_axis_mut(ndarray::Axis(0), k).assign(&r.transfer(w));
    }
    Ok(out.into_pyarray(py))
}
