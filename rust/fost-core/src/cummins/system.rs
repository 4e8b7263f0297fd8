//! The prepared, immutable system of one run family (see the module docs of `cummins`).

use super::catenary::CatenaryLine;
use super::etd::{EtdStep, StepMatrices};
use super::geometry::V3;
use super::load::Load;
use super::memory::MemoryKernel;
use super::mooring::{Connector, Spring};
use super::propagator::LinearStep;
use super::statespace::StateSpaceRadiation;
use crate::error::{FostError, Result};
use nalgebra::DMatrix;
use ndarray::Array2;
use std::sync::Arc;

/// How the radiation memory force is computed.
// One per prepared system, read at every stage: boxing the large variant would only add an
// indirection to the hot loop.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum Radiation {
    /// No memory force (e.g. a body with only constant coefficients, or tests).
    None,
    /// Direct + partitioned-FFT convolution with the kernel prepared for the step.
    Convolution(MemoryKernel),
    /// The state-space realisation of the kernel.
    StateSpace(StateSpaceRadiation),
}

/// Everything that defines a system; [`System::new`] validates it and prepares the run data.
pub struct SystemSpec {
    /// Number of hull DOFs n (6 per body); the coordinates beyond are extra ones (tanks).
    pub n: usize,
    /// Mass matrix (n + m, n + m): M + A_inf in the hull block plus extra-coordinate terms.
    pub mass: Array2<f64>,
    /// Linear damping matrix D1 (n + m, n + m).
    pub damping: Array2<f64>,
    /// Stiffness matrix C (n + m, n + m): hydrostatics, linear moorings, tank terms.
    pub stiffness: Array2<f64>,
    /// Quadratic damping D2 (n, n): F_i = -sum_j D2_ij |v_j| v_j.
    pub quadratic_damping: Option<Array2<f64>>,
    /// Radiation memory.
    pub radiation: Radiation,
    /// Reference point of each body in global axes (m).
    pub origins: Vec<V3>,
    /// Mooring springs.
    pub springs: Vec<Spring>,
    /// Quasi-static catenary mooring lines (their tensions follow the springs' in the output).
    pub catenaries: Vec<CatenaryLine>,
    /// Connectors between bodies.
    pub connectors: Vec<Connector>,
    /// Constant force (n), e.g. a mean wind or current load (ramped at the start).
    pub constant_force: Vec<f64>,
    /// Extra loads (e.g. sloshing), see [`super::load`].
    pub loads: Vec<Arc<dyn Load>>,
    /// Time step (s).
    pub dt: f64,
}

#[cfg(test)]
impl SystemSpec {
    /// A one-DOF linear oscillator with no radiation, moorings or forces (unit tests only).
    pub(crate) fn one_dof(mass: f64, damping: f64, stiffness: f64, dt: f64) -> Self {
        SystemSpec {
            n: 1,
            mass: Array2::from_elem((1, 1), mass),
            damping: Array2::from_elem((1, 1), damping),
            stiffness: Array2::from_elem((1, 1), stiffness),
            quadratic_damping: None,
            radiation: Radiation::None,
            origins: vec![],
            springs: vec![],
            catenaries: vec![],
            connectors: vec![],
            constant_force: vec![0.0],
            loads: vec![],
            dt,
        }
    }
}

/// The prepared system: `Send + Sync`, shared by many runs.
pub struct System {
    pub(crate) spec: SystemSpec,
    pub(crate) dense_d: Vec<f64>,
    pub(crate) dense_c: Vec<f64>,
    /// Columns of [M^-1 | -M^-1 C | -M^-1 D], 3 (n + m) columns of n + m (the closed-form
    /// step's rates, [`super::propagator`]; the stages use M^-1 only, [`System::acceleration`]).
    pub(crate) cols: Vec<f64>,
    /// Indices j < n + m of the non-zero columns of M^-1.
    pub(crate) active_force: Vec<usize>,
    /// The non-zero entries of [-C | -D] as (row i, state index j, value): -C_ij y_j with
    /// j < n + m, -D_ij v_j with j = n + m + column.
    pub(crate) state_terms: Vec<(usize, usize, f64)>,
    /// The radiation states' exponential step at dt (`super::etd`) of a state-space
    /// realisation ([`super::etd`]).
    pub(crate) radiation_step: Option<EtdStep>,
    /// The step in closed form when the system is linear (see [`super::propagator`]).
    pub(crate) linear: Option<LinearStep>,
}

impl System {
    /// Validate and prepare.
    pub fn new(spec: SystemSpec) -> Result<Self> {
        let nn = spec.mass.nrows();
        let n = spec.n;
        if n == 0 || n > nn {
            return Err(FostError::input("n", format!("{n} hull DOFs for a system of {nn} coordinates")));
        }
        crate::validate::square("mass", spec.mass.view(), nn)?;
        crate::validate::square("linear_damping", spec.damping.view(), nn)?;
        crate::validate::square("stiffness", spec.stiffness.view(), nn)?;
        crate::validate::symmetric("mass", spec.mass.view(), 1e-6)?;
        if let Some(q) = &spec.quadratic_damping {
            crate::validate::square("quadratic_damping", q.view(), n)?;
        }
        if !(spec.dt > 0.0 && spec.dt.is_finite()) {
            return Err(FostError::input("dt", format!("must be > 0, got {}", spec.dt)));
        }
        if spec.constant_force.len() != n {
            return Err(FostError::input(
                "constant_force",
                format!("length {}, expected {n}", spec.constant_force.len()),
            ));
        }
        let nb = spec.origins.len();
        if n != 6 * nb && !(spec.springs.is_empty() && spec.connectors.is_empty() && spec.catenaries.is_empty()) {
            return Err(FostError::input(
                "origins",
                format!("{nb} bodies for {n} hull DOFs; moorings need 6 per body"),
            ));
        }
        for (k, s) in spec.springs.iter().enumerate() {
            if s.body >= nb
                || s.stiffness.is_nan()
                || s.stiffness < 0.0
                || s.rest_length.is_nan()
                || s.rest_length < 0.0
            {
                return Err(FostError::input(format!("moorings[{k}]"), "bad body index, stiffness or rest length"));
            }
        }
        let ns = spec.springs.len();
        for (k, c) in spec.catenaries.iter().enumerate() {
            super::mooring::check_catenary(c, nb).map_err(|r| FostError::input(format!("moorings[{}]", ns + k), r))?;
        }
        for (k, c) in spec.connectors.iter().enumerate() {
            if c.body_a >= nb || c.body_b.is_some_and(|b| b >= nb) || c.rest_length.is_nan() || c.rest_length < 0.0 {
                return Err(FostError::input(format!("connectors[{k}]"), "bad body index or rest length"));
            }
        }
        match &spec.radiation {
            Radiation::None => {}
            Radiation::Convolution(k) => {
                if k.n() != n {
                    return Err(FostError::input("kernel", format!("{} DOFs, body has {n}", k.n())));
                }
                if (k.dt() - spec.dt).abs() > 1e-12 * spec.dt {
                    return Err(FostError::input("kernel", "prepared for another time step"));
                }
            }
            Radiation::StateSpace(s) => {
                if s.dims().0 != n {
                    return Err(FostError::input("state_space", format!("{} DOFs, body has {n}", s.dims().0)));
                }
            }
        }
        let mut m = DMatrix::from_fn(nn, nn, |i, j| spec.mass[[i, j]]);
        if let Radiation::Convolution(k) = &spec.radiation {
            // the memory integral's lag-0 end correction (cummins::memory)
            for (i, j, v) in k.mass_correction() {
                m[(i, j)] += v;
            }
        }
        let inv = m.cholesky().ok_or_else(|| FostError::input("mass", "not positive definite"))?.inverse();
        let dense_d = spec.damping.iter().copied().collect();
        let dense_c = spec.stiffness.iter().copied().collect();
        let c = DMatrix::from_fn(nn, nn, |i, j| spec.stiffness[[i, j]]);
        let d = DMatrix::from_fn(nn, nn, |i, j| spec.damping[[i, j]]);
        let (ic, id) = (&inv * &c, &inv * &d);
        let mut cols = vec![0.0; 3 * nn * nn];
        for j in 0..nn {
            for i in 0..nn {
                cols[j * nn + i] = inv[(i, j)];
                cols[(nn + j) * nn + i] = -ic[(i, j)];
                cols[(2 * nn + j) * nn + i] = -id[(i, j)];
            }
        }
        let nonzero = |j: usize| cols[j * nn..(j + 1) * nn].iter().any(|&c| c != 0.0);
        let active_force = (0..nn).filter(|&j| nonzero(j)).collect();
        let mut state_terms = Vec::new();
        for i in 0..nn {
            for j in 0..nn {
                if c[(i, j)] != 0.0 {
                    state_terms.push((i, j, -c[(i, j)]));
                }
            }
            for j in 0..nn {
                if d[(i, j)] != 0.0 {
                    state_terms.push((i, nn + j, -d[(i, j)]));
                }
            }
        }
        // The radiation states' step matrices, made once for both loops (the same numbers).
        let step_matrices = match &spec.radiation {
            Radiation::StateSpace(ss) => Some(StepMatrices::new(ss, spec.dt)),
            _ => None,
        };
        let radiation_step = match (&spec.radiation, &step_matrices) {
            (Radiation::StateSpace(ss), Some(sm)) => Some(EtdStep::new(ss, sm, spec.dt)),
            _ => None,
        };
        let mut sys = System { spec, dense_d, dense_c, cols, active_force, state_terms, radiation_step, linear: None };
        sys.linear = LinearStep::new(&sys, step_matrices.as_ref());
        Ok(sys)
    }

    /// The acceleration acc = M^-1 (g - C y - D v) of the Cummins equation (its linear part,
    /// with g the other forces); `state` is [y, v] (2 (n + m), contiguous in the integrator's
    /// state vector, so it is not copied). `g` becomes f = g - C y - D v, summed over the
    /// non-zero entries of C and D, and acc the columns of M^-1 times f (the all-zero columns
    /// skipped: they add exact zeros). That is (n + m)^2 + nnz(C) + nnz(D) multiply-adds,
    /// against (n + m) (n + m + the non-zero columns of M^-1 C and M^-1 D) for products with
    /// M^-1 C and M^-1 D formed beforehand: 303 against 688 on the filled FOST (16
    /// coordinates, C with 33 and D with 14 non-zero entries, `docs/performance.md`).
    #[inline(always)]
    pub(crate) fn acceleration(&self, g: &mut [f64], state: &[f64], acc: &mut [f64]) {
        for &(i, j, c) in &self.state_terms {
            g[i] += c * state[j];
        }
        // Fixed sizes for the common one-body (6) and two-body (12) systems, and a body with
        // a ten-mode tank (16: the filled FOST), keep the accumulators in registers and unroll
        // the column update.
        match self.size() {
            6 => self.accumulate_fixed::<6>(g, acc),
            12 => self.accumulate_fixed::<12>(g, acc),
            16 => self.accumulate_fixed::<16>(g, acc),
            nn => self.accumulate(g, &mut acc[..nn]),
        }
    }

    /// acc = M^-1 f (n + m).
    #[inline(always)]
    fn accumulate(&self, f: &[f64], acc: &mut [f64]) {
        let nn = acc.len();
        acc.fill(0.0);
        accumulate_columns(&self.cols[..nn * nn], &self.active_force, f, acc);
    }

    /// [`System::accumulate`] for a size known at compile time (same operations, same order).
    #[inline(always)]
    fn accumulate_fixed<const N: usize>(&self, f: &[f64], acc: &mut [f64]) {
        let mut a = [0.0; N];
        self.accumulate(f, &mut a);
        acc[..N].copy_from_slice(&a);
    }

    /// True when the system is linear, so that a step can be done in closed form (see the
    /// crate-private `cummins::propagator`); false when the four stages are always evaluated.
    pub fn is_linear(&self) -> bool {
        self.linear.is_some()
    }

    /// True when a run with output every `output_every` steps does each step in closed form
    /// (the dense product of `super::propagator` or the modal chain of `super::modal`): a
    /// linear system whose closed-form products cost less than the four stage evaluations at
    /// that interval. Every loop gives the same answer to rounding.
    pub fn closed_form(&self, output_every: usize) -> Result<bool> {
        if output_every == 0 {
            return Err(FostError::input("output_every", "must be >= 1"));
        }
        Ok(self.linear.as_ref().is_some_and(|l| l.modal_pays(output_every).is_some() || l.pays(output_every)))
    }

    /// True when a run with output every `output_every` steps takes the closed-form step in
    /// the eigenbasis of its step matrix (`super::modal`); false for the dense product, the
    /// stages, or a step matrix without a well-conditioned eigenbasis.
    pub fn modal(&self, output_every: usize) -> Result<bool> {
        if output_every == 0 {
            return Err(FostError::input("output_every", "must be >= 1"));
        }
        Ok(self.linear.as_ref().is_some_and(|l| l.modal_pays(output_every).is_some()))
    }

    /// Total number of coordinates n + m.
    pub fn size(&self) -> usize {
        self.spec.mass.nrows()
    }
    /// Number of hull DOFs n.
    pub fn n(&self) -> usize {
        self.spec.n
    }
    /// The specification.
    pub fn spec(&self) -> &SystemSpec {
        &self.spec
    }
}

/// acc += sum over the listed columns j of s_j col_j (columns of length acc.len(), contiguous).
#[inline(always)]
fn accumulate_columns(cols: &[f64], active: &[usize], s: &[f64], acc: &mut [f64]) {
    let nn = acc.len();
    for &j in active {
        let sj = s[j];
        for (a, &c) in acc.iter_mut().zip(&cols[j * nn..j * nn + nn]) {
            *a += c * sj;
        }
    }
}
