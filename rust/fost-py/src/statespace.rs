//! Bindings of `fost_core::statespace`: the per-pair modal fit ([`ModalFit`]) and the
//! shared-pole fit ([`SharedFit`]) of a retardation kernel, each with its assembly, impulse and
//! frequency response (conversion only).

use crate::convert::detached;
use crate::error::to_pyerr;
use fost_core::statespace::{
    self, AnchorBody, FitSettings, Fits, FrequencyData, Mode, Motion, PairFit, Pole, Realisation,
};
use fost_core::FostError;
use ndarray::{Array1, Array2, ArrayView2};
use num_complex::Complex64;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadonlyArray3, ToPyArray,
};
use pyo3::prelude::*;

type Arr2<'py> = Bound<'py, PyArray2<f64>>;
type Arr3<'py> = Bound<'py, PyArray3<f64>>;
type Abcd<'py> = (Arr2<'py>, Arr2<'py>, Arr2<'py>, Arr2<'py>);

/// Frequency data (omega, B(w), A(w) - A_inf) given from Python: both or neither of omega and
/// damping.
fn frequency_data<'a>(
    omega: &'a Option<PyReadonlyArray1<'_, f64>>,
    damping: &'a Option<PyReadonlyArray3<'_, f64>>,
    excess_added_mass: &'a Option<PyReadonlyArray3<'_, f64>>,
) -> PyResult<Option<FrequencyData<'a>>> {
    match (omega, damping) {
        (Some(o), Some(b)) => Ok(Some(FrequencyData {
            omega: o.as_array(),
            damping: b.as_array(),
            excess_added_mass: excess_added_mass.as_ref().map(|a| a.as_array()),
        })),
        (None, None) => Ok(None),
        _ => Err(to_pyerr(FostError::input("omega/damping", "give both or neither"))),
    }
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
// no default for a tolerance or an order here: fost.fit_state_space holds them, and passes them
#[pyo3(signature = (t, kernel, *, tol, freq_tol, max_order, drop_tol, hankel_samples, repair_passivity,
    omega=None, damping=None, excess_added_mass=None, check_added_mass=false, exclude=Vec::new(),
    anchors=Vec::new(), anchor_body=None))]
fn fit_state_space<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    kernel: PyReadonlyArray3<'py, f64>,
    tol: f64,
    freq_tol: f64,
    max_order: usize,
    drop_tol: f64,
    hankel_samples: usize,
    repair_passivity: bool,
    omega: Option<PyReadonlyArray1<'py, f64>>,
    damping: Option<PyReadonlyArray3<'py, f64>>,
    excess_added_mass: Option<PyReadonlyArray3<'py, f64>>,
    check_added_mass: bool,
    exclude: Vec<usize>,
    anchors: Vec<f64>,
    anchor_body: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
) -> PyResult<ModalFit> {
    let st = FitSettings {
        tol,
        freq_tol,
        max_order,
        drop_tol,
        hankel_samples,
        check_added_mass,
        exclude,
        repair_passivity,
        anchors,
        anchor_body: anchor_body.map(|(mass, damping, stiffness)| AnchorBody { mass, damping, stiffness }),
    };
    let (tt, k) = (t.as_array(), kernel.as_array());
    let freq = frequency_data(&omega, &damping, &excess_added_mass)?;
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
        let fits = fits_from_table(n, mode_pair.as_array(), mode_params.as_array()).map_err(to_pyerr)?;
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
    fn assemble<'py>(&self, py: Python<'py>) -> Abcd<'py> {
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

/// Shared-pole (MIMO) realisation of a kernel ([`SharedFit`]), weighted by the body's response
/// when its matrices are given.
#[pyfunction]
// no default for a tolerance or an order here: fost.fit_state_space holds them, and passes them
#[pyo3(signature = (t, kernel, *, motion_tol, tol, freq_tol, max_order, drop_tol, hankel_samples,
    omega=None, damping=None, excess_added_mass=None, mass=None, linear_damping=None,
    stiffness=None, check_added_mass=false, exclude=Vec::new()))]
fn fit_state_space_shared<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    kernel: PyReadonlyArray3<'py, f64>,
    motion_tol: f64,
    tol: f64,
    freq_tol: f64,
    max_order: usize,
    drop_tol: f64,
    hankel_samples: usize,
    omega: Option<PyReadonlyArray1<'py, f64>>,
    damping: Option<PyReadonlyArray3<'py, f64>>,
    excess_added_mass: Option<PyReadonlyArray3<'py, f64>>,
    mass: Option<PyReadonlyArray2<'py, f64>>,
    linear_damping: Option<PyReadonlyArray2<'py, f64>>,
    stiffness: Option<PyReadonlyArray2<'py, f64>>,
    check_added_mass: bool,
    exclude: Vec<usize>,
) -> PyResult<SharedFit> {
    let st = FitSettings {
        tol,
        freq_tol,
        max_order,
        drop_tol,
        hankel_samples,
        check_added_mass,
        exclude,
        repair_passivity: false,
        anchors: Vec::new(),
        anchor_body: None,
    };
    let (tt, k) = (t.as_array(), kernel.as_array());
    let freq = frequency_data(&omega, &damping, &excess_added_mass)?;
    let motion = match (&mass, &linear_damping, &stiffness) {
        (Some(m), Some(d), Some(c)) => {
            Some(Motion { mass: m.as_array(), damping: d.as_array(), stiffness: c.as_array(), tol: motion_tol })
        }
        (None, None, None) => None,
        _ => {
            return Err(to_pyerr(FostError::input("mass/linear_damping/stiffness", "give all three or none")));
        }
    };
    let fit = detached(py, |_| statespace::fit_shared(tt, k, freq, motion, &st))?;
    Ok(SharedFit {
        n: fit.n,
        realisation: fit.realisation,
        errors: fit.errors,
        converged: fit.converged,
        reflected: fit.reflected,
        era_order: fit.era_order,
        method: fit.method,
        hankel_sv: fit.hankel_sv,
    })
}

/// The pole table (m, 2) [sigma, w]: a real pole sigma (w = 0) or the pair sigma +- i w.
fn pole_table(poles: &[Pole]) -> Array2<f64> {
    Array2::from_shape_fn((poles.len(), 2), |(k, c)| {
        let (s, w) = match poles[k] {
            Pole::Real(s) => (s, 0.0),
            Pole::Pair { sigma, w } => (sigma, w),
        };
        if c == 0 {
            s
        } else {
            w
        }
    })
}

fn realisation(poles: ArrayView2<f64>, b: ArrayView2<f64>, c: ArrayView2<f64>) -> fost_core::Result<Realisation> {
    if poles.ncols() != 2 {
        return Err(FostError::input("pole_table", "expected (m, 2) [sigma, w]"));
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

/// A shared-pole realisation of a whole kernel and how it was found
/// (`fost_core::statespace::SharedFit`): from a fit, or from its pole table and B, C (a file read
/// back, with the statistics it stored).
#[pyclass(frozen, module = "fost._core")]
pub struct SharedFit {
    n: usize,
    realisation: Realisation,
    errors: statespace::SharedError,
    converged: bool,
    reflected: usize,
    era_order: usize,
    method: &'static str,
    hankel_sv: Vec<f64>,
}

#[pymethods]
impl SharedFit {
    /// The realisation of a pole table (m, 2) [sigma, w] with B (r, n) and C (n, r); the
    /// statistics of the fit it came from, where known (NaN, 0 or empty otherwise).
    #[new]
    #[pyo3(signature = (pole_table, b, c, *, k_error=f64::NAN, b_error=f64::NAN, a_error=f64::NAN,
        motion_error=f64::NAN, min_damping=f64::NAN, converged=true, reflected=0, era_order=0,
        method="era", hankel_sv=Vec::new()))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        pole_table: PyReadonlyArray2<'_, f64>,
        b: PyReadonlyArray2<'_, f64>,
        c: PyReadonlyArray2<'_, f64>,
        k_error: f64,
        b_error: f64,
        a_error: f64,
        motion_error: f64,
        min_damping: f64,
        converged: bool,
        reflected: usize,
        era_order: usize,
        method: &str,
        hankel_sv: Vec<f64>,
    ) -> PyResult<Self> {
        let method = match method {
            "era" => "era",
            "vector_fit" => "vector_fit",
            other => {
                return Err(to_pyerr(FostError::input(
                    "method",
                    format!("expected 'era' or 'vector_fit', got {other:?}"),
                )))
            }
        };
        let realisation = realisation(pole_table.as_array(), b.as_array(), c.as_array()).map_err(to_pyerr)?;
        Ok(SharedFit {
            n: realisation.b.ncols(),
            realisation,
            errors: statespace::SharedError { k_error, b_error, a_error, motion_error, min_damping },
            converged,
            reflected,
            era_order,
            method,
            hankel_sv,
        })
    }
    /// Number of DOFs n.
    #[getter]
    fn n(&self) -> usize {
        self.n
    }
    /// Total number of states r.
    #[getter]
    fn order(&self) -> usize {
        self.realisation.order()
    }
    /// The poles (m, 2) [sigma, w]: a real pole sigma (w = 0) or the pair sigma +- i w (w > 0).
    #[getter]
    fn pole_table<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        pole_table(&self.realisation.poles).into_pyarray(py)
    }
    /// Input matrix B (r, n).
    #[getter]
    fn b<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.realisation.b.to_pyarray(py)
    }
    /// Output matrix C (n, r).
    #[getter]
    fn c<'py>(&self, py: Python<'py>) -> Arr2<'py> {
        self.realisation.c.to_pyarray(py)
    }
    /// max |K_fit - K|_ij / sqrt(max|K_ii| max|K_jj|).
    #[getter]
    fn k_error(&self) -> f64 {
        self.errors.k_error
    }
    /// The same for B(w) (NaN without frequency data).
    #[getter]
    fn b_error(&self) -> f64 {
        self.errors.b_error
    }
    /// The same for A(w) - A_inf (NaN without frequency data).
    #[getter]
    fn a_error(&self) -> f64 {
        self.errors.a_error
    }
    /// The motion-weighted error (NaN without the body's matrices).
    #[getter]
    fn motion_error(&self) -> f64 {
        self.errors.motion_error
    }
    /// Smallest eigenvalue of the fit's damping relative to the largest of the data.
    #[getter]
    fn min_damping(&self) -> f64 {
        self.errors.min_damping
    }
    /// Whether every tolerance was met.
    #[getter]
    fn converged(&self) -> bool {
        self.converged
    }
    /// Right-half-plane poles reflected in the kept model.
    #[getter]
    fn reflected(&self) -> usize {
        self.reflected
    }
    /// Order of the model before balanced truncation (ERA's, or the vector fit's).
    #[getter]
    fn era_order(&self) -> usize {
        self.era_order
    }
    /// How the poles were found: "era" (eigensystem realisation of the impulse response) or
    /// "vector_fit" (vector fitting of its transform, where ERA met no tolerance).
    #[getter]
    fn method(&self) -> &'static str {
        self.method
    }
    /// Singular values of the block Hankel matrix relative to the largest.
    #[getter]
    fn hankel_sv<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from(self.hankel_sv.clone()).into_pyarray(py)
    }
    /// The assembled realisation (A (r, r) block diagonal, B (r, n), C (n, r), D = 0 (n, n)).
    fn assemble<'py>(&self, py: Python<'py>) -> Abcd<'py> {
        let r = &self.realisation;
        (
            r.a().into_pyarray(py),
            r.b.to_pyarray(py),
            r.c.to_pyarray(py),
            Array2::<f64>::zeros((self.n, self.n)).into_pyarray(py),
        )
    }
    /// Impulse response K_fit(t) = C e^{A t} B (n_t, n, n).
    fn impulse<'py>(&self, py: Python<'py>, t: PyReadonlyArray1<'py, f64>) -> Arr3<'py> {
        self.realisation.impulse(&t.as_array().to_vec()).into_pyarray(py)
    }
    /// Frequency response K^_fit(w) = C (i w I - A)^-1 B (n_w, n, n), complex.
    fn frequency_response<'py>(
        &self,
        py: Python<'py>,
        omega: PyReadonlyArray1<'py, f64>,
    ) -> Bound<'py, PyArray3<Complex64>> {
        self.realisation.frequency_response(omega.as_array()).into_pyarray(py)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fit_state_space, m)?)?;
    m.add_class::<ModalFit>()?;
    m.add_function(wrap_pyfunction!(fit_state_space_shared, m)?)?;
    m.add_class::<SharedFit>()?;
    m.add("PAIR_STATS", pyo3::types::PyTuple::new(m.py(), PAIR_STATS)?)?;
    m.add("MODE_PARAMS", pyo3::types::PyTuple::new(m.py(), MODE_PARAMS)?)?;
    Ok(())
}
