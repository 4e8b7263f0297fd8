//! State-space radiation: z' = A z + B v, mu = C z + D v (a realisation of the retardation
//! kernel, K(t) = C e^{A t} B + D delta(t); Perez & Fossen 2009, *A Matlab toolbox for
//! parametric identification of radiation-force models of ships and offshore structures*,
//! MIC 30(1)). The states are integrated in the same RK4 step as the body. The matrices are
//! stored sparse (the fitted A is block-diagonal with per-pair SISO blocks).

use crate::error::{FostError, Result};
use ndarray::ArrayView2;

/// A sparse matrix in compressed rows.
#[derive(Debug, Clone, PartialEq)]
struct Csr {
    rows: usize,
    start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
}

impl Csr {
    fn from_dense(a: ArrayView2<f64>) -> Self {
        let (rows, cols) = a.dim();
        let (mut start, mut col, mut val) = (vec![0], Vec::new(), Vec::new());
        for i in 0..rows {
            for j in 0..cols {
                if a[[i, j]] != 0.0 {
                    col.push(j);
                    val.push(a[[i, j]]);
                }
            }
            start.push(col.len());
        }
        Csr { rows, start, col, val }
    }

    /// out += self x.
    fn mul_add(&self, x: &[f64], out: &mut [f64]) {
        for i in 0..self.rows {
            let mut s = 0.0;
            for k in self.start[i]..self.start[i + 1] {
                s += self.val[k] * x[self.col[k]];
            }
            out[i] += s;
        }
    }
}

/// The radiation force realisation for n DOFs with nz states.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceRadiation {
    n: usize,
    nz: usize,
    a: Csr,
    b: Csr,
    c: Csr,
    d: Csr,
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
        Ok(StateSpaceRadiation {
            n,
            nz,
            a: Csr::from_dense(a),
            b: Csr::from_dense(b),
            c: Csr::from_dense(c),
            d: Csr::from_dense(d),
        })
    }

    /// Number of DOFs and of states.
    pub fn dims(&self) -> (usize, usize) {
        (self.n, self.nz)
    }

    /// dz = A z + B v and mu = C z + D v.
    pub fn eval(&self, z: &[f64], v: &[f64], dz: &mut [f64], mu: &mut [f64]) {
        dz.iter_mut().for_each(|x| *x = 0.0);
        self.a.mul_add(z, dz);
        self.b.mul_add(&v[..self.n], dz);
        mu[..self.n].iter_mut().for_each(|x| *x = 0.0);
        self.c.mul_add(z, &mut mu[..self.n]);
        self.d.mul_add(&v[..self.n], &mut mu[..self.n]);
    }
}
