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

    /// Row-major dense copy (rows x cols).
    fn dense(&self, cols: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.rows * cols];
        for i in 0..self.rows {
            for k in self.start[i]..self.start[i + 1] {
                out[i * cols + self.col[k]] = self.val[k];
            }
        }
        out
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

/// One 1x1 or 2x2 diagonal block of A (a real mode) driven by a single velocity and read out
/// by a single force: dz_blk = A_blk z_blk + b v_input, mu_output += c . z_blk.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    first: usize,
    size: usize,
    /// [a00, a01, a10, a11] (only a00 for size 1).
    a: [f64; 4],
    input: usize,
    b: [f64; 2],
    output: usize,
    c: [f64; 2],
}

/// The modal (SISO per block) form of a realisation, when (A, B, C) have it: the shape of the
/// per-pair fits, where each pair's states are driven by one velocity and feed one force. Then
/// one pass over the blocks computes both rates and forces without any sparse indexing.
#[derive(Debug, Clone, PartialEq)]
struct Blocks {
    blocks: Vec<Mode>,
    /// (output, first block, end) of each run of consecutive blocks that feed the same force
    /// (a per-pair fit's pair), so that the run's force is summed in a register, in the
    /// blocks' order, and stored once (not through memory at every block).
    runs: Vec<(usize, usize, usize)>,
}

impl Blocks {
    fn detect(a: ArrayView2<f64>, b: ArrayView2<f64>, c: ArrayView2<f64>) -> Option<Self> {
        let nz = a.nrows();
        let mut blocks = Vec::new();
        let mut i = 0;
        while i < nz {
            let size = if i + 1 < nz && (a[[i, i + 1]] != 0.0 || a[[i + 1, i]] != 0.0) { 2 } else { 1 };
            let rows = i..i + size;
            for r in rows.clone() {
                for col in 0..nz {
                    if !rows.contains(&col) && a[[r, col]] != 0.0 {
                        return None;
                    }
                }
            }
            // The single column of B and row of C this block uses (index 0 when all zero).
            let single = |nonzero: Vec<usize>| -> Option<usize> {
                match nonzero.as_slice() {
                    [] => Some(0),
                    [first, rest @ ..] if rest.iter().all(|x| x == first) => Some(*first),
                    _ => None,
                }
            };
            let input = single(rows.clone().flat_map(|r| (0..b.ncols()).filter(move |&j| b[[r, j]] != 0.0)).collect())?;
            let output =
                single(rows.clone().flat_map(|r| (0..c.nrows()).filter(move |&o| c[[o, r]] != 0.0)).collect())?;
            let (m, bv, cv) = if size == 2 {
                (
                    [a[[i, i]], a[[i, i + 1]], a[[i + 1, i]], a[[i + 1, i + 1]]],
                    [b[[i, input]], b[[i + 1, input]]],
                    [c[[output, i]], c[[output, i + 1]]],
                )
            } else {
                ([a[[i, i]], 0.0, 0.0, 0.0], [b[[i, input]], 0.0], [c[[output, i]], 0.0])
            };
            blocks.push(Mode { first: i, size, a: m, input, b: bv, output, c: cv });
            i += size;
        }
        let mut runs: Vec<(usize, usize, usize)> = Vec::new();
        for (k, m) in blocks.iter().enumerate() {
            match runs.last_mut() {
                Some(r) if r.0 == m.output => r.2 = k + 1,
                _ => runs.push((m.output, k, k + 1)),
            }
        }
        Some(Blocks { blocks, runs })
    }

    /// dz = A z + B v; mu += C z.
    ///
    /// Never inlined: inside the integrator's stage loop its pointers were spilled to the stack
    /// and reloaded at every block; on its own they stay in registers (same operations, same
    /// results; RM3's float recorded every step 120 -> 102 ms per simulated half hour, RM3 as
    /// two bodies 350 -> 330 ms, the solid FOST 179 -> 166 ms, 2026-12-17).
    #[inline(never)]
    fn eval(&self, z: &[f64], v: &[f64], dz: &mut [f64], mu: &mut [f64]) {
        let nz = dz.len().min(z.len());
        for &(output, start, end) in &self.runs {
            // The same additions in the same order as mu[output] += .. block by block.
            let mut acc = mu[output];
            for m in &self.blocks[start..end] {
                let (i, u) = (m.first, v[m.input]);
                // Every block as a 2 x 2 one (a 1 x 1 block's a01, a10, a11, b1, c1 are 0),
                // without a branch on its size that the mixed real and complex poles of a fit
                // make unpredictable: a 1 x 1 block adds exact zeros (0 z[i + 1]) to its sums,
                // so its rate and force are unchanged, and the 0 it writes to dz[i + 1] is
                // overwritten by the next block, which starts there. (A non-finite z[i + 1]
                // would spread to dz[i]; the run stops on a non-finite state anyway.) The
                // last state's 1 x 1 block has no z[i + 1].
                if i + 1 < nz {
                    let (z0, z1) = (z[i], z[i + 1]);
                    let d0 = m.a[0] * z0 + m.a[1] * z1 + m.b[0] * u;
                    let d1 = m.a[2] * z0 + m.a[3] * z1 + m.b[1] * u;
                    dz[i] = d0;
                    dz[i + 1] = d1;
                    acc += m.c[0] * z0 + m.c[1] * z1;
                } else {
                    dz[i] = m.a[0] * z[i] + m.b[0] * u;
                    acc += m.c[0] * z[i];
                }
            }
            mu[output] = acc;
        }
    }
}

/// A block-diagonal A (1x1 and 2x2 blocks: the real modal form of a shared-pole realisation,
/// `crate::statespace::shared`) with dense B and C: the rates cost O(nz n), not O(nz^2).
#[derive(Debug, Clone, PartialEq)]
struct ModalDense {
    /// (first state, size, [a00, a01, a10, a11]) per block.
    blocks: Vec<(usize, usize, [f64; 4])>,
    n: usize,
    /// B (nz x n) and C^T (nz x n), row-major: state r's input row and output column.
    b: Vec<f64>,
    ct: Vec<f64>,
}

impl ModalDense {
    fn detect(a: ArrayView2<f64>, b: ArrayView2<f64>, c: ArrayView2<f64>) -> Option<Self> {
        let nz = a.nrows();
        let n = b.ncols();
        let mut blocks = Vec::new();
        let mut i = 0;
        while i < nz {
            let size = if i + 1 < nz && (a[[i, i + 1]] != 0.0 || a[[i + 1, i]] != 0.0) { 2 } else { 1 };
            for r in i..i + size {
                if (0..nz).any(|col| !(i..i + size).contains(&col) && a[[r, col]] != 0.0) {
                    return None;
                }
            }
            let m = if size == 2 {
                [a[[i, i]], a[[i, i + 1]], a[[i + 1, i]], a[[i + 1, i + 1]]]
            } else {
                [a[[i, i]], 0.0, 0.0, 0.0]
            };
            blocks.push((i, size, m));
            i += size;
        }
        let b = b.iter().copied().collect();
        let ct = c.t().iter().copied().collect();
        Some(ModalDense { blocks, n, b, ct })
    }

    /// dz = A z + B v; mu += C z.
    #[inline(always)]
    fn eval(&self, z: &[f64], v: &[f64], dz: &mut [f64], mu: &mut [f64]) {
        let n = self.n;
        for &(i, size, m) in &self.blocks {
            if size == 2 {
                let (z0, z1) = (z[i], z[i + 1]);
                dz[i] = m[0] * z0 + m[1] * z1;
                dz[i + 1] = m[2] * z0 + m[3] * z1;
            } else {
                dz[i] = m[0] * z[i];
            }
        }
        for ((d, brow), (&zr, crow)) in
            dz.iter_mut().zip(self.b.chunks_exact(n)).zip(z.iter().zip(self.ct.chunks_exact(n)))
        {
            let mut s = 0.0;
            for j in 0..n {
                s += brow[j] * v[j];
                mu[j] += crow[j] * zr;
            }
            *d += s;
        }
    }
}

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
    blocks: Option<Blocks>,
    modal: Option<ModalDense>,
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
            blocks: Blocks::detect(a, b, c),
            modal: ModalDense::detect(a, b, c),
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

    /// Multiply-adds of one [`StateSpaceRadiation::eval`]: the stored entries of A, B, C and D
    /// (exact for the sparse form; the block and modal forms do the same products).
    pub(crate) fn rate_madds(&self) -> usize {
        self.a.val.len() + self.b.val.len() + self.c.val.len() + self.d.val.len()
    }

    /// The matrices, dense (for the closed-form linear step, `super::propagator`).
    pub(crate) fn dense(&self) -> DenseRealisation {
        let (n, nz) = (self.n, self.nz);
        DenseRealisation { nz, a: self.a.dense(nz), b: self.b.dense(n), c: self.c.dense(nz), d: self.d.dense(n) }
    }

    /// dz = A z + B v and mu = C z + D v.
    #[inline(always)]
    pub fn eval(&self, z: &[f64], v: &[f64], dz: &mut [f64], mu: &mut [f64]) {
        mu[..self.n].fill(0.0);
        match &self.blocks {
            Some(b) => b.eval(z, v, dz, &mut mu[..self.n]),
            None if self.modal.is_some() => {
                self.modal.as_ref().expect("checked").eval(z, v, dz, &mut mu[..self.n]);
            }
            None => {
                dz.fill(0.0);
                self.a.mul_add(z, dz);
                self.b.mul_add(&v[..self.n], dz);
                self.c.mul_add(z, &mut mu[..self.n]);
            }
        }
        if !self.d.val.is_empty() {
            self.d.mul_add(&v[..self.n], &mut mu[..self.n]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    /// Block-diagonal and general storage give the same rates.
    #[test]
    fn block_form_equals_sparse_form() {
        let a = array![[-0.3, 1.0, 0.0], [-1.0, -0.3, 0.0], [0.0, 0.0, -2.0]];
        let b = array![[1.0], [0.0], [0.5]];
        let c = array![[2.0, 0.1, 3.0]];
        let d = array![[0.0]];
        let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
        assert_eq!(ss.blocks.as_ref().unwrap().blocks.len(), 2);
        let mut coupled = a.clone();
        coupled[[0, 2]] = 1e-300;
        let general = StateSpaceRadiation::new(coupled.view(), b.view(), c.view(), d.view()).unwrap();
        assert!(general.blocks.is_none());
        let (z, v) = ([0.3, -0.2, 0.7], [1.5]);
        let (mut d1, mut d2, mut m1, mut m2) = ([0.0; 3], [0.0; 3], [0.0], [0.0]);
        ss.eval(&z, &v, &mut d1, &mut m1);
        general.eval(&z, &v, &mut d2, &mut m2);
        for k in 0..3 {
            assert!((d1[k] - d2[k]).abs() < 1e-15);
        }
        assert_eq!(m1, m2);
    }

    /// Mixed 1 x 1 and 2 x 2 blocks (a real pole first, between and last, two pairs feeding
    /// one force) give the sparse form's rates bit for bit, and its forces to round-off (the
    /// two forms sum a force's terms in another grouping: block by block against row by row).
    #[test]
    fn mixed_blocks_equal_sparse_form_exactly() {
        let a = array![
            [-0.7, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, -0.3, 1.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, -0.3, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, -2.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, -0.2, 0.6],
            [0.0, 0.0, 0.0, 0.0, -0.6, -0.2]
        ];
        let mut a = a.clone();
        let last = array![[-1.3]];
        let mut big = ndarray::Array2::zeros((7, 7));
        big.slice_mut(ndarray::s![..6, ..6]).assign(&a);
        big.slice_mut(ndarray::s![6.., 6..]).assign(&last);
        a = big;
        let b = array![[0.3, 0.0], [1.0, 0.0], [0.2, 0.0], [0.0, 0.5], [0.0, -0.4], [0.0, 0.9], [0.7, 0.0]];
        let c = array![[2.0, 0.1, 3.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, -0.5, 0.6, 0.2, 1.1]];
        let d = array![[0.0, 0.0], [0.0, 0.0]];
        let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
        assert_eq!(ss.blocks.as_ref().unwrap().blocks.len(), 5);
        let mut general = ss.clone();
        (general.blocks, general.modal) = (None, None);
        let (z, v) = ([0.3, -0.2, 0.7, 1.1, -0.4, 0.25, -0.9], [1.5, -0.5]);
        let (mut d1, mut d2, mut m1, mut m2) = ([0.0; 7], [0.0; 7], [0.0; 2], [0.0; 2]);
        ss.eval(&z, &v, &mut d1, &mut m1);
        general.eval(&z, &v, &mut d2, &mut m2);
        assert_eq!(d1, d2);
        for k in 0..2 {
            // |mu| ~ 1, terms ~ 1: a few ulps.
            assert!((m1[k] - m2[k]).abs() <= 1e-15, "{m1:?} {m2:?}");
        }
    }

    /// The modal form with dense B and C (shared poles) gives the sparse form's rates.
    #[test]
    fn modal_dense_form_equals_sparse_form() {
        let a = array![[-0.3, 1.0, 0.0], [-1.0, -0.3, 0.0], [0.0, 0.0, -2.0]];
        let b = array![[1.0, 0.2], [0.3, -0.4], [0.5, 0.7]];
        let c = array![[2.0, 0.1, 3.0], [-0.5, 0.6, 0.2]];
        let d = array![[0.0, 0.0], [0.0, 0.0]];
        let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
        assert!(ss.blocks.is_none() && ss.modal.is_some());
        let mut general = ss.clone();
        general.modal = None;
        let (z, v) = ([0.3, -0.2, 0.7], [1.5, -0.5]);
        let (mut d1, mut d2, mut m1, mut m2) = ([0.0; 3], [0.0; 3], [0.0; 2], [0.0; 2]);
        ss.eval(&z, &v, &mut d1, &mut m1);
        general.eval(&z, &v, &mut d2, &mut m2);
        for k in 0..3 {
            assert!((d1[k] - d2[k]).abs() < 1e-15, "{d1:?} {d2:?}");
        }
        for k in 0..2 {
            assert!((m1[k] - m2[k]).abs() < 1e-15);
        }
    }
}
