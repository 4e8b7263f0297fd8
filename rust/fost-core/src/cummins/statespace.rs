//! State-space radiation: z' = A z + B v, mu = C z + D v (a realisation of the retardation
//! kernel, K(t) = C e^{A t} B + D delta(t); Perez & Fossen 2009, *A Matlab toolbox for
//! parametric identification of radiation-force models of ships and offshore structures*,
//! MIC 30(1)). The integrator steps the states by exponential time differencing inside the
//! body's RK4 step (the private `etd` module, which also finds the per-pair block structure of
//! A, B and C that makes the step cheap).

use crate::error::{FostError, Result};
use ndarray::ArrayView2;

/// Dense row-major copies of A (nz x nz), B (nz x n), C (n x nz), D (n x n).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DenseRealisation {
    pub nz: usize,
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub d: Vec<f64>,
}

/// The radiation force realisation for n DOFs with nz states.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceRadiation {
    n: usize,
    nz: usize,
    m: DenseRealisation,
}

impl StateSpaceRadiation {
    /// Build from dense `a` (nz, nz), `b` (nz, n), `c` (n, nz), `d` (n, n).
    pub fn new(a: ArrayView2<f64>, b: ArrayView2<f64>, c: ArrayView2<f64>, d: ArrayView2<f64>) -> Result<Self> {
        let nz = a.nrows();
        let n = d.nrows();
        for (name, m) in [("a", a), ("b", b), ("c", c), ("d", d)] {
            crate::validate::finite(&format!("state_space.{name}"), m)?;
        }
        if a.ncols() != nz || b.dim() != (nz, n) || c.dim() != (n, nz) || d.ncols() != n {
            return Err(FostError::input(
                "state_space",
                format!("inconsistent shapes a {:?}, b {:?}, c {:?}, d {:?}", a.dim(), b.dim(), c.dim(), d.dim()),
            ));
        }
        let rows = |m: ArrayView2<f64>| m.iter().copied().collect();
        Ok(StateSpaceRadiation { n, nz, m: DenseRealisation { nz, a: rows(a), b: rows(b), c: rows(c), d: rows(d) } })
    }

    /// Number of DOFs and of states.
    pub fn dims(&self) -> (usize, usize) {
        (self.n, self.nz)
    }

    /// The matrices, dense (row-major).
    pub(crate) fn dense(&self) -> &DenseRealisation {
        &self.m
    }
}
