//! Bindings of `fost_core::slosh`: a tank's liquid model as one object ([`SloshTank`]), built
//! once, and the folds of tabulated internal kernels (conversion only).

use fost_core::slosh::{self, Excitation, Placement, TankModel};
use fost_core::FostError;
use ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray3, ToPyArray};
use pyo3::prelude::*;

type Arr2<'py> = Bound<'py, PyArray2<f64>>;
type Arr3<'py> = Bound<'py, PyArray3<f64>>;

fn build(
    shape: &str,
    dims: &[f64],
    fill_height: f64,
    density: f64,
    g: f64,
    n_modes: usize,
    yaw_modes: usize,
) -> fost_core::Result<TankModel> {
    match (shape, dims) {
        ("cylinder", [r]) => slosh::cylinder::model(*r, fill_height, density, g, n_modes),
        ("rectangle", [l, b]) => slosh::rectangle::model(*l, *b, fill_height, density, g, n_modes, yaw_modes),
        _ => Err(FostError::input("shape", format!("unknown tank shape {shape:?} with {} dimensions", dims.len()))),
    }
}

/// The liquid model of one upright tank placed in a hull, built once (see `fost.tanks`): its
/// modes, rigid and frozen inertia, the modal system and the impulsive matrices are computed when
/// it is made; the frequency-domain load and the internal kernels on demand.
#[pyclass(frozen, module = "fost._core")]
pub struct SloshTank {
    model: TankModel,
    placement: Placement,
    damping_ratio: f64,
    system: slosh::ModalSystem,
    frozen: (Array2<f64>, Array2<f64>),
    impulsive: (Array2<f64>, Array2<f64>),
}

#[pymethods]
impl SloshTank {
    #[new]
    #[pyo3(signature = (shape, dims, fill_height, density, g, n_modes, yaw_modes, position, heading, reference_point, damping_ratio))]
    fn new(
        py: Python<'_>,
        shape: &str,
        dims: Vec<f64>,
        fill_height: f64,
        density: f64,
        g: f64,
        n_modes: usize,
        yaw_modes: usize,
        position: [f64; 3],
        heading: f64,
        reference_point: [f64; 3],
        damping_ratio: f64,
    ) -> PyResult<Self> {
        let shape = shape.to_owned();
        let placement = Placement { position, heading, reference_point };
        crate::convert::detached(py, |_| {
            let model = build(&shape, &dims, fill_height, density, g, n_modes, yaw_modes)?;
            let system = slosh::system(&model, &placement, damping_ratio)?;
            let frozen = slosh::frozen(&model, &placement)?;
            let impulsive = (
                slosh::modal::impulsive_inertia(&model, &placement)?,
                slosh::periodic::impulsive_damping(&model, &placement, damping_ratio)?,
            );
            Ok(SloshTank { model, placement, damping_ratio, system, frozen, impulsive })
        })
    }

    /// Excitation of each mode: "x", "y" or "yaw".
    #[getter]
    fn mode_direction(&self) -> Vec<&'static str> {
        self.model
            .modes
            .iter()
            .map(|m| match m.excitation {
                Excitation::X => "x",
                Excitation::Y => "y",
                Excitation::Yaw => "yaw",
            })
            .collect()
    }
    /// Mode numbers (n_modes, 2): (n, 0), or (i, j) for yaw modes.
    #[getter]
    fn mode_index<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let m = &self.model.modes;
        Array2::from_shape_fn((m.len(), 2), |(k, c)| if c == 0 { m[k].index.0 as i64 } else { m[k].index.1 as i64 })
            .into_pyarray(py)
    }
    /// Natural frequencies w_n (rad/s).
    #[getter]
    fn mode_omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.omega)
    }
    /// Modal masses m_n (kg; kg m^2 for yaw modes).
    #[getter]
    fn mode_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.mass)
    }
    /// Excitation heights z_n above the tank bottom (m).
    #[getter]
    fn mode_excitation_height<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.height)
    }
    /// g / w_n^2 (m): the hinge height less the excitation height.
    #[getter]
    fn mode_hinge_length<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = self.model.g;
        self.column(py, |m| m.hinge_length(g))
    }
    /// Free-surface elevation at the wall per unit modal coordinate (m/m).
    #[getter]
    fn mode_wall_elevation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.wall_elevation)
    }
    /// Liquid mass (kg).
    #[getter]
    fn liquid_mass(&self) -> f64 {
        self.model.mass
    }
    /// Free-surface second moments of area [int y'^2 dA, int x'^2 dA] (m^4), tank axes.
    #[getter]
    fn free_surface<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.model.free_surface.to_vec().into_pyarray(py)
    }
    /// Modal system (mass, damping, stiffness), each (6 + m, 6 + m).
    #[getter]
    fn system<'py>(&self, py: Python<'py>) -> (Arr2<'py>, Arr2<'py>, Arr2<'py>) {
        let s = &self.system;
        (s.mass.to_pyarray(py), s.damping.to_pyarray(py), s.stiffness.to_pyarray(py))
    }
    /// Static liquid restoring c (6, 6) about the reference point.
    #[getter]
    fn restoring<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.system.restoring.to_pyarray(py)
    }
    /// The frozen liquid: (rigid inertia, weight restoring), each (6, 6).
    #[getter]
    fn frozen<'py>(&self, py: Python<'py>) -> (Arr2<'py>, Arr2<'py>) {
        (self.frozen.0.to_pyarray(py), self.frozen.1.to_pyarray(py))
    }
    /// The kernel model's instantaneous matrices: (a(inf), b(inf)), each (6, 6).
    #[getter]
    fn impulsive<'py>(&self, py: Python<'py>) -> (Arr2<'py>, Arr2<'py>) {
        (self.impulsive.0.to_pyarray(py), self.impulsive.1.to_pyarray(py))
    }
    /// Frequency-domain liquid load: (a (n_w, 6, 6), b (n_w, 6, 6)).
    fn frequency_load<'py>(
        &self,
        py: Python<'py>,
        omega: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(Arr3<'py>, Arr3<'py>)> {
        let w = omega.as_array();
        let (a, b) = crate::convert::detached(py, |_| {
            slosh::frequency_load(&self.model, &self.placement, self.damping_ratio, w)
        })?;
        Ok((a.into_pyarray(py), b.into_pyarray(py)))
    }
    /// The periodised internal kernel (N_P, 6, 6) for wave period `period` on the step `dt`
    /// (`fost_core::slosh::periodic::analytic`).
    fn periodic_kernel<'py>(&self, py: Python<'py>, period: f64, dt: f64) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let k = crate::convert::detached(py, |_| {
            slosh::periodic::analytic(&self.model, &self.placement, period, dt, self.damping_ratio)
        })?;
        Ok(k.into_pyarray(py))
    }
    /// The closed-form internal kernel (n_t, 6, 6) at times `t`.
    fn internal_kernel<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let t = t.as_array();
        let k = crate::convert::detached(py, |_| slosh::periodic::analytic_kernel(&self.model, &self.placement, t))?;
        Ok(k.into_pyarray(py))
    }
}

impl SloshTank {
    fn column<'py>(&self, py: Python<'py>, f: impl Fn(&slosh::Mode) -> f64) -> Bound<'py, PyArray1<f64>> {
        self.model.modes.iter().map(f).collect::<Vec<f64>>().into_pyarray(py)
    }
}

type Fold = fn(ndarray::ArrayView1<f64>, ndarray::ArrayView3<f64>, f64, f64) -> fost_core::Result<ndarray::Array3<f64>>;

/// Shared conversion of the two folds (two-sided and causal) of `fost_core::slosh::periodic`.
fn fold_with<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    values: PyReadonlyArray3<'py, f64>,
    period: f64,
    dt: f64,
    fold: Fold,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (t, v) = (t.as_array(), values.as_array());
    let out = crate::convert::detached(py, |_| fold(t, v, period, dt))?;
    Ok(out.into_pyarray(py))
}

/// Fold a kernel sampled at 0, dt, 2 dt, ... into its periodic form (N_P, n, n).
#[pyfunction]
fn slosh_fold_kernel<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    values: PyReadonlyArray3<'py, f64>,
    period: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    fold_with(py, t, values, period, dt, slosh::periodic::fold)
}

/// A causal (radiation) kernel folded over the wave period for the trapezoid rule (N_P, n, n)
/// (`fost_core::slosh::periodic::fold_causal`, eq. P3).
#[pyfunction]
fn slosh_fold_causal<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    values: PyReadonlyArray3<'py, f64>,
    period: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    fold_with(py, t, values, period, dt, slosh::periodic::fold_causal)
}

/// Periodised pole terms (N_P, n, n) for poles (n_p,) and pole mass matrices (n_p, n, n).
#[pyfunction]
fn slosh_pole_images<'py>(
    py: Python<'py>,
    poles: Vec<f64>,
    masses: PyReadonlyArray3<'py, f64>,
    period: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let m = masses.as_array();
    let out = crate::convert::detached(py, |_| slosh::periodic::pole_images(&poles, m, period, dt))?;
    Ok(out.into_pyarray(py))
}

/// Pole part (n_t, n, n) of an internal kernel at times `t`.
#[pyfunction]
fn slosh_pole_kernel<'py>(
    py: Python<'py>,
    poles: Vec<f64>,
    masses: PyReadonlyArray3<'py, f64>,
    t: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (m, t) = (masses.as_array(), t.as_array());
    let out = crate::convert::detached(py, |_| slosh::periodic::pole_kernel(&poles, m, t))?;
    Ok(out.into_pyarray(py))
}

/// Zeros of J1' (the first `n`), the wave numbers times R of a circular tank's modes.
#[pyfunction]
fn j1_prime_zeros<'py>(py: Python<'py>, n: usize) -> Bound<'py, numpy::PyArray1<f64>> {
    slosh::bessel::j1_prime_zeros(n).into_pyarray(py)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<SloshTank>()?;
    m.add_function(wrap_pyfunction!(slosh_fold_causal, m)?)?;
    m.add_function(wrap_pyfunction!(slosh_fold_kernel, m)?)?;
    m.add_function(wrap_pyfunction!(slosh_pole_images, m)?)?;
    m.add_function(wrap_pyfunction!(slosh_pole_kernel, m)?)?;
    m.add_function(wrap_pyfunction!(j1_prime_zeros, m)?)
}
