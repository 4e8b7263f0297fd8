//! Bindings of `fost_core::kernel`: retardation kernels of the hull and of internal liquid
//! (conversion only).

use crate::convert::detached;
use fost_core::kernel::quadrature::Interpolation;
use fost_core::kernel::{self, Method, Quadrature, Resample, Settings};
use fost_core::FostError;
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

/// An internal-liquid kernel with the decomposition of a(w) it used
/// (`fost_core::kernel::internal::InternalKernel`).
#[pyclass(frozen, module = "fost._core")]
pub struct InternalKernel {
    inner: kernel::InternalKernel,
}

#[pymethods]
impl InternalKernel {
    /// k(t_k)_ij (n_t, n, n), odd in t.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Arr3<'py> {
        self.inner.values.to_pyarray(py)
    }
    /// a_inf (n, n), given or fitted.
    #[getter]
    fn added_mass_inf<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.inner.added_mass_inf.to_pyarray(py)
    }
    /// Pole masses m_n (n_p, n, n), given or fitted.
    #[getter]
    fn pole_masses<'py>(&self, py: Python<'py>) -> Arr3<'py> {
        self.inner.pole_masses.to_pyarray(py)
    }
    /// max_w |a - a_inf - pole terms| (n, n): the part integrated numerically.
    #[getter]
    fn remainder<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.inner.remainder.to_pyarray(py)
    }
}

/// Internal-liquid kernel ([`InternalKernel`]), poles as poles.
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
) -> PyResult<InternalKernel> {
    let (o, a, tt) = (omega.as_array(), a_internal.as_array(), t.as_array());
    let pm = pole_masses.as_ref().map(|m| m.as_array());
    let ai = added_mass_inf.as_ref().map(|m| m.as_array());
    let inner = detached(py, |_| kernel::internal_retardation(o, a, &poles, pm, ai, tt, tail))?;
    Ok(InternalKernel { inner })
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
#[pyo3(signature = (omega, a33_total, a33_external, c33_tank, *, g, depth))]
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
    m.add_class::<InternalKernel>()?;
    m.add_class::<PyKernel>()?;
    m.add_function(wrap_pyfunction!(retardation, m)?)?;
    m.add_function(wrap_pyfunction!(kramers_kronig, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_added_mass_inf, m)?)?;
    Ok(())
}
