//! The radiation states' part of the RK4 step, by exponential time differencing.
//!
//! The state-space radiation z' = A z + B v, mu = C z + D v ([`super::statespace`]) is linear
//! with constant coefficients. The whole system X = [y, v, z] is stepped by the fourth-order
//! exponential Runge-Kutta method of Cox & Matthews (2002, *Exponential time differencing for
//! stiff systems*, J. Comput. Phys. 176, 430-455, eq. 26-29; ETDRK4) with the linear part
//! L = diag(0, 0, A): for the body (L = 0 there) it is classical RK4, unchanged; the radiation
//! states take the method's exponential weights. With E = e^{hA}, F = e^{hA/2},
//! phi_k the phi-functions (phi_1(x) = (e^x - 1)/x, phi_2(x) = (e^x - 1 - x)/x^2,
//! phi_3(x) = (e^x - 1 - x - x^2/2)/x^3), Φ = phi_1(hA/2) and v_1 .. v_4 the body velocities of
//! the four RK4 stages, the stages' radiation states and the step are (the Cox-Matthews
//! coefficients written in phi-functions: Hochbruck & Ostermann 2010, *Exponential
//! integrators*, Acta Numerica 19, 209-286, sec. 2.3)
//!
//! $$ z_1 = z, \quad z_2 = F z + \tfrac h2 \Phi B v_1, \quad z_3 = F z + \tfrac h2 \Phi B v_2, \quad
//!    z_4 = E z + \tfrac h2 (F - I) \Phi B v_1 + h \Phi B v_3, $$
//! $$ z^+ = E z + h \left( b_1 B v_1 + b_2 B (v_2 + v_3) + b_4 B v_4 \right), $$
//! $$ b_1 = \varphi_1 - 3 \varphi_2 + 4 \varphi_3, \quad b_2 = 2 \varphi_2 - 4 \varphi_3, \quad
//!    b_4 = 4 \varphi_3 - \varphi_2 \quad (\varphi_k = \varphi_k(hA)). $$
//!
//! As hA -> 0 these are RK4's own weights (1/2; 1/6, 1/3, 1/6), so the method is fourth order;
//! it is exact for the states' own decay and for a constant velocity (b_1 + 2 b_2 + b_4 =
//! phi_1), and it stays stable for a fast pole, where classical RK4 on the states diverges
//! (|lambda h| > 2.79). There its order is reduced (the stiff-order reduction of exponential
//! Runge-Kutta methods, Hochbruck & Ostermann 2010, sec. 2.3) but its error stays small: with a
//! mode at -200 rad/s and h = 0.1 s, 7e-4 of the peak response (`cummins::tests`), where
//! Lawson's integrating factor (RK4 on e^{-At} z, exact for the decay only) was tried and erred
//! by 16 %. The stages need only the forces mu_s = C z_s + D v_s, so z_2 .. z_4 are never
//! formed:
//!
//! $$ \mu_1 = C z, \quad \mu_2 = C F z + \tfrac h2 C \Phi B v_1, \quad
//!    \mu_3 = C F z + \tfrac h2 C \Phi B v_2, \quad
//!    \mu_4 = C E z + \tfrac h2 C (F - I) \Phi B v_1 + h C \Phi B v_3 $$
//!
//! (each plus D v_s). The projections C z, C F z and C E z are formed once per step, with the
//! update z -> z+ in the same pass over the states; a stage then costs an n x n product (for a
//! per-pair fit, a multiply-add or two per pair), not a pass over the states. Per step that is
//! about 8 multiply-adds per state for a per-pair fit (two-state blocks), against about 23 for
//! the states' four RK4 rates and combinations.
//!
//! E, F and the phi-functions are computed and applied block by block over the smallest
//! contiguous diagonal blocks of A (1 x 1 and 2 x 2 for the fits' real modal forms, a pair's
//! states for a per-pair realisation with dense pair blocks, all of A when it is dense), each
//! read off one exponential of an augmented matrix ([`phi_functions`]), so that neither the
//! set-up nor a step costs more than A's blocks do.
//! The closed-form linear step (`super::propagator`) is built from the same matrices, so that
//! both loops take the same step to rounding.

use super::propagator::matmul;
use super::statespace::StateSpaceRadiation;
use nalgebra::DMatrix;

/// The exponential step of one realisation at one time step h (module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EtdStep {
    n: usize,
    nz: usize,
    form: Form,
    /// The non-zero entries (i, j, D_ij) of the feedthrough D.
    d: Vec<(usize, usize, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
enum Form {
    /// Block-diagonal A whose every block is driven by one velocity and read out by one force
    /// (the per-pair fits): everything per block, no matrix products.
    Siso {
        blocks: Vec<Siso>,
        /// (output, first block, end) of each run of consecutive blocks feeding one force, so
        /// that its projections are summed in registers and stored once.
        runs: Vec<(usize, usize, usize)>,
        /// (output, input, [h/2 c Phi b, h/2 c (F - I) Phi b, h c Phi b]) summed over consecutive
        /// blocks with the same output and input: the stage gains of v_1 in mu_2 (and v_2 in
        /// mu_3), of v_1 and of v_3 in mu_4.
        gains: Vec<(usize, usize, [f64; 3])>,
    },
    /// Any other realisation (shared poles: dense B and C; diagonal blocks of any size), with
    /// dense products for B and C and E block by block.
    Dense {
        /// E.
        exp: Exp,
        /// [C; C F; C E] (3n x nz, row-major).
        proj: Vec<f64>,
        /// [h b_1 B | h b_2 B | h b_4 B] (nz x 3n, row-major), against u = [v1; v2 + v3; v4].
        w: Vec<f64>,
        /// [h/2 C Phi B; h/2 C (F - I) Phi B; h C Phi B] (3 n x n, row-major).
        gains: Vec<f64>,
    },
}

/// E = e^{hA} of a [`Form::Dense`] step, block by block: (first state, size, offset of its
/// k x k row-major entries in `entries`) for each diagonal block of A.
#[derive(Debug, Clone, PartialEq)]
struct Exp {
    blocks: Vec<(usize, usize, usize)>,
    entries: Vec<f64>,
}

/// One 1 x 1 or 2 x 2 block of a per-pair realisation, with its step's coefficients (a 1 x 1
/// block's second entries are 0).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Siso {
    first: usize,
    input: usize,
    output: usize,
    /// E = e^{A h} of the block, [e00, e01, e10, e11].
    e: [f64; 4],
    /// h b_1 b, h b_2 b, h b_4 b: the weights of v1, v2 + v3 and v4 in z+.
    w: [[f64; 2]; 3],
    /// c, c F, c E: the rows of the projections.
    p: [[f64; 2]; 3],
}

/// The matrices of the step for the k x k row-major block `a` and step h: E = e^{hA},
/// F = e^{hA/2}, Phi = phi_1(hA/2) and phi_1, phi_2, phi_3 of hA (row-major, k x k each).
///
/// They are blocks of the exponentials of two augmented matrices: the first block row of
/// exp([[hA, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]) is
/// [e^{hA}, phi_1(hA), phi_2(hA), phi_3(hA)] (Al-Mohy & Higham 2011, *Computing the action of
/// the matrix exponential*, SIAM J. Sci. Comput. 33(2), 488-511, Theorem 2.1; Sidje 1998,
/// Expokit, ACM TOMS 24(1), sec. 2.1), computed by nalgebra's scaling-and-squaring Pade method
/// (Higham 2005), which has no cancellation at small hA, unlike the phi-functions' quotients.
pub(crate) fn phi_functions(a: &[f64], k: usize, h: f64) -> [Vec<f64>; 6] {
    let first_row = |t: f64, blocks: usize| {
        let w = blocks * k;
        let mut m = DMatrix::zeros(w, w);
        for i in 0..k {
            for j in 0..k {
                m[(i, j)] = t * a[i * k + j];
            }
            for b in 1..blocks {
                m[((b - 1) * k + i, b * k + i)] = 1.0;
            }
        }
        let e = m.exp();
        (0..blocks).map(|b| (0..k * k).map(|r| e[(r / k, b * k + r % k)]).collect::<Vec<f64>>()).collect::<Vec<_>>()
    };
    let full = first_row(h, 4);
    let half = first_row(0.5 * h, 2);
    [full[0].clone(), half[0].clone(), half[1].clone(), full[1].clone(), full[2].clone(), full[3].clone()]
}

/// The smallest contiguous diagonal blocks of a dense row-major A (nz x nz) outside which it
/// is zero, as (first state, size): 1 x 1 and 2 x 2 for the real modal forms of the fits, one
/// block per DOF pair for a per-pair realisation with dense pair blocks, one block of nz for a
/// dense A.
fn diagonal_blocks(a: &[f64], nz: usize) -> Vec<(usize, usize)> {
    // reach[r]: the largest state index coupled to r (either way).
    let mut reach: Vec<usize> = (0..nz).collect();
    for r in 0..nz {
        for col in 0..nz {
            if a[r * nz + col] != 0.0 {
                reach[r] = reach[r].max(col);
                reach[col] = reach[col].max(r);
            }
        }
    }
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < nz {
        let (mut end, mut j) = (i + 1, i);
        while j < end {
            end = end.max(reach[j] + 1);
            j += 1;
        }
        blocks.push((i, end - i));
        i = end;
    }
    blocks
}

/// The single non-zero index of a set (0 when there is none), or None for several.
fn single(nonzero: impl Iterator<Item = usize>) -> Option<usize> {
    let mut found = None;
    for k in nonzero {
        match found {
            None => found = Some(k),
            Some(f) if f == k => {}
            Some(_) => return None,
        }
    }
    Some(found.unwrap_or(0))
}

/// The step's matrices for a realisation (module docs), block by block over the diagonal
/// blocks of A: E, F, Phi = phi_1(hA/2) and the weights b_1, b_2, b_4 (the indices
/// [`StepMatrices::E`] .. [`StepMatrices::B4`] of `m`).
pub(crate) struct StepMatrices {
    nz: usize,
    /// (first state, size, offset of its k x k row-major entries in each of `m`).
    blocks: Vec<(usize, usize, usize)>,
    pub(crate) m: [Vec<f64>; 6],
}

impl StepMatrices {
    pub(crate) const E: usize = 0;
    pub(crate) const F: usize = 1;
    pub(crate) const PHI: usize = 2;
    pub(crate) const B1: usize = 3;
    pub(crate) const B2: usize = 4;
    pub(crate) const B4: usize = 5;

    /// The matrices of `ss` at step h.
    pub(crate) fn new(ss: &StateSpaceRadiation, h: f64) -> Self {
        let nz = ss.dims().1;
        let a = &ss.dense().a;
        let mut offset = 0;
        let blocks: Vec<(usize, usize, usize)> = diagonal_blocks(a, nz)
            .into_iter()
            .map(|(i, k)| {
                offset += k * k;
                (i, k, offset - k * k)
            })
            .collect();
        let mut m: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(offset));
        for &(i, k, _) in &blocks {
            let blk: Vec<f64> = (0..k * k).map(|r| a[(i + r / k) * nz + i + r % k]).collect();
            let [e, f, p, phi1, phi2, phi3] = phi_functions(&blk, k, h);
            let comb = |c: [f64; 3]| -> Vec<f64> {
                (0..k * k).map(|r| c[0] * phi1[r] + c[1] * phi2[r] + c[2] * phi3[r]).collect()
            };
            let parts = [e, f, p, comb([1.0, -3.0, 4.0]), comb([0.0, 2.0, -4.0]), comb([0.0, -1.0, 4.0])];
            for (whole, part) in m.iter_mut().zip(parts) {
                whole.extend(part);
            }
        }
        StepMatrices { nz, blocks, m }
    }

    /// A matrix of the same block layout made block by block: `f(k, blocks of m)` gives a
    /// block's k x k entries.
    fn per_block(&self, f: impl Fn(usize, [&[f64]; 6]) -> Vec<f64>) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.m[0].len());
        for &(_, k, o) in &self.blocks {
            out.extend(f(k, std::array::from_fn(|w| &self.m[w][o..o + k * k])));
        }
        out
    }

    /// The dense (nz x nz, row-major) form of a matrix of this layout.
    pub(crate) fn dense(&self, m: &[f64]) -> Vec<f64> {
        let nz = self.nz;
        let mut out = vec![0.0; nz * nz];
        for &(i, k, o) in &self.blocks {
            for r in 0..k {
                out[(i + r) * nz + i..(i + r) * nz + i + k].copy_from_slice(&m[o + r * k..o + (r + 1) * k]);
            }
        }
        out
    }

    /// l (rows x nz, row-major) times the block matrix m: rows x nz.
    fn left(&self, l: &[f64], rows: usize, m: &[f64]) -> Vec<f64> {
        let nz = self.nz;
        let mut out = vec![0.0; rows * nz];
        for &(i, k, o) in &self.blocks {
            for row in 0..rows {
                for p in 0..k {
                    let lp = l[row * nz + i + p];
                    if lp != 0.0 {
                        for q in 0..k {
                            out[row * nz + i + q] += lp * m[o + p * k + q];
                        }
                    }
                }
            }
        }
        out
    }

    /// The block matrix m times rr (nz x cols, row-major): nz x cols.
    fn right(&self, m: &[f64], rr: &[f64], cols: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.nz * cols];
        for &(i, k, o) in &self.blocks {
            for r in 0..k {
                for p in 0..k {
                    let mp = m[o + r * k + p];
                    if mp != 0.0 {
                        for j in 0..cols {
                            out[(i + r) * cols + j] += mp * rr[(i + p) * cols + j];
                        }
                    }
                }
            }
        }
        out
    }
}

/// What both forms of [`EtdStep`] are built from: the realisation's B (nz x n) and C (n x nz),
/// the step's matrices, and the stage matrices and weights derived from them.
struct Pieces<'a> {
    n: usize,
    b: &'a [f64],
    c: &'a [f64],
    sm: &'a StepMatrices,
    /// h/2 Phi, h/2 (F - I) Phi, h Phi (the block layout of `sm`).
    stages: [Vec<f64>; 3],
    /// h b_1, h b_2, h b_4.
    weights: [Vec<f64>; 3],
}

impl EtdStep {
    /// The step of `ss` at the time step `h`, from its matrices `sm` (`StepMatrices::new(ss, h)`,
    /// made once per system and shared with the closed-form step).
    pub(crate) fn new(ss: &StateSpaceRadiation, sm: &StepMatrices, h: f64) -> Self {
        let (n, nz) = ss.dims();
        let dense = ss.dense();
        let (b, c) = (&dense.b, &dense.c);
        let d = (0..n * n).filter(|&k| dense.d[k] != 0.0).map(|k| (k / n, k % n, dense.d[k])).collect();
        let scaled = |m: &[f64], s: f64| m.iter().map(|x| s * x).collect::<Vec<f64>>();
        // The stage matrices h/2 Phi, h/2 (F - I) Phi, h Phi and the weights h b_1, h b_2, h b_4.
        let phi = &sm.m[StepMatrices::PHI];
        let fmi_phi = sm.per_block(|k, m| {
            let fpi = matmul(m[StepMatrices::F], m[StepMatrices::PHI], k, k);
            (0..k * k).map(|r| fpi[r] - m[StepMatrices::PHI][r]).collect()
        });
        let stages = [scaled(phi, 0.5 * h), scaled(&fmi_phi, 0.5 * h), scaled(phi, h)];
        let weights = [StepMatrices::B1, StepMatrices::B2, StepMatrices::B4].map(|w| scaled(&sm.m[w], h));
        let siso = sm
            .blocks
            .iter()
            .map(|&(i, size, o)| {
                if size > 2 {
                    return None;
                }
                let input = single((i..i + size).flat_map(|r| (0..n).filter(move |&j| b[r * n + j] != 0.0)))?;
                let output = single((i..i + size).flat_map(|r| (0..n).filter(move |&q| c[q * nz + r] != 0.0)))?;
                Some((i, size, o, input, output))
            })
            .collect::<Option<Vec<_>>>();
        let pieces = Pieces { n, b, c, sm, stages, weights };
        let form = match siso {
            Some(list) => Self::siso(&list, &pieces),
            None => Self::dense_form(&pieces),
        };
        EtdStep { n, nz, form, d }
    }

    /// The per-pair form from the blocks' (first state, size, offset, input, output).
    fn siso(list: &[(usize, usize, usize, usize, usize)], pc: &Pieces) -> Form {
        let (n, nz, b, c, sm) = (pc.n, pc.sm.nz, pc.b, pc.c, pc.sm);
        let (stages, weights) = (&pc.stages, &pc.weights);
        let mut blocks = Vec::with_capacity(list.len());
        let mut gains: Vec<(usize, usize, [f64; 3])> = Vec::new();
        for &(i, size, o, input, output) in list {
            // The block's 2 x 2 pieces (zero-padded for a 1 x 1 block).
            let blk = |m: &[f64]| {
                let mut out = [0.0; 4];
                for r in 0..size {
                    for s in 0..size {
                        out[2 * r + s] = m[o + r * size + s];
                    }
                }
                out
            };
            let mut bv = [0.0; 2];
            let mut cv = [0.0; 2];
            for r in 0..size {
                bv[r] = b[(i + r) * n + input];
                cv[r] = c[output * nz + i + r];
            }
            let mv = |m: [f64; 4], x: [f64; 2]| [m[0] * x[0] + m[1] * x[1], m[2] * x[0] + m[3] * x[1]];
            let vm = |x: [f64; 2], m: [f64; 4]| [x[0] * m[0] + x[1] * m[2], x[0] * m[1] + x[1] * m[3]];
            let dot = |x: [f64; 2], y: [f64; 2]| x[0] * y[0] + x[1] * y[1];
            let (e, f) = (blk(&sm.m[StepMatrices::E]), blk(&sm.m[StepMatrices::F]));
            blocks.push(Siso {
                first: i,
                input,
                output,
                e,
                w: [mv(blk(&weights[0]), bv), mv(blk(&weights[1]), bv), mv(blk(&weights[2]), bv)],
                p: [cv, vm(cv, f), vm(cv, e)],
            });
            let g: [f64; 3] = std::array::from_fn(|k| dot(cv, mv(blk(&stages[k]), bv)));
            match gains.last_mut() {
                Some(last) if last.0 == output && last.1 == input => (0..3).for_each(|k| last.2[k] += g[k]),
                _ => gains.push((output, input, g)),
            }
        }
        let mut runs: Vec<(usize, usize, usize)> = Vec::new();
        for (k, m) in blocks.iter().enumerate() {
            match runs.last_mut() {
                Some(r) if r.0 == m.output => r.2 = k + 1,
                _ => runs.push((m.output, k, k + 1)),
            }
        }
        Form::Siso { blocks, runs, gains }
    }

    /// The dense form (dense B and C products, E block by block).
    fn dense_form(pc: &Pieces) -> Form {
        let (n, nz, b, c, sm) = (pc.n, pc.sm.nz, pc.b, pc.c, pc.sm);
        let (stages, weights) = (&pc.stages, &pc.weights);
        let (cf, ce) = (sm.left(c, n, &sm.m[StepMatrices::F]), sm.left(c, n, &sm.m[StepMatrices::E]));
        let proj = [c, &cf[..], &ce[..]].concat();
        let wb: Vec<Vec<f64>> = weights.iter().map(|w| sm.right(w, b, n)).collect();
        let mut w = vec![0.0; nz * 3 * n];
        for r in 0..nz {
            for (k, m) in wb.iter().enumerate() {
                w[r * 3 * n + k * n..r * 3 * n + (k + 1) * n].copy_from_slice(&m[r * n..(r + 1) * n]);
            }
        }
        let gains = stages.iter().flat_map(|s| matmul(&sm.left(c, n, s), b, nz, n)).collect();
        let exp = Exp { blocks: sm.blocks.clone(), entries: sm.m[StepMatrices::E].clone() };
        Form::Dense { exp, proj, w, gains }
    }

    /// Number of states nz.
    pub(crate) fn states(&self) -> usize {
        self.nz
    }

    /// Length of the projections' buffer of [`EtdStep::project`] (3 n).
    pub(crate) fn projections_len(&self) -> usize {
        3 * self.n
    }

    /// Length of a state buffer: nz and one padding entry (kept 0 by the caller at the start
    /// and written only with exact zeros by a finite step), which lets a last 1 x 1 block be
    /// stepped as a 2 x 2 one without a branch.
    pub(crate) fn state_len(&self) -> usize {
        self.nz + 1
    }

    /// Multiply-adds of one step: the update and projections, the stages' gains and the
    /// feedthrough of four stages.
    pub(crate) fn madds(&self) -> usize {
        let d = 4 * self.d.len();
        match &self.form {
            Form::Siso { blocks, gains, .. } => 16 * blocks.len() + 4 * gains.len() + d,
            Form::Dense { exp, proj, w, gains } => exp.entries.len() + proj.len() + w.len() + gains.len() * 4 / 3 + d,
        }
    }

    /// proj = [C z; C F z; C E z] (3 n) of the states z (length [`EtdStep::state_len`]).
    pub(crate) fn project(&self, z: &[f64], proj: &mut [f64]) {
        let n = self.n;
        proj.fill(0.0);
        match &self.form {
            Form::Siso { blocks, runs, .. } => {
                for &(o, start, end) in runs {
                    let mut s = [0.0; 3];
                    for m in &blocks[start..end] {
                        let (z0, z1) = (z[m.first], z[m.first + 1]);
                        for (sk, pk) in s.iter_mut().zip(&m.p) {
                            *sk += pk[0] * z0 + pk[1] * z1;
                        }
                    }
                    for (k, sk) in s.iter().enumerate() {
                        proj[k * n + o] += sk;
                    }
                }
            }
            Form::Dense { proj: pm, .. } => {
                for (p, row) in proj.iter_mut().zip(pm.chunks_exact(self.nz)) {
                    *p = row.iter().zip(z).map(|(a, b)| a * b).sum();
                }
            }
        }
    }

    /// mu (n) of RK4 stage `stage` (0 .. 3) from the step's projections, the first stage's
    /// velocity `v1`, the previous stage's `v_prev` (both unused at stage 0) and the stage's
    /// own `v` (module docs).
    #[inline(always)]
    pub(crate) fn force(&self, stage: usize, proj: &[f64], v1: &[f64], v_prev: &[f64], v: &[f64], mu: &mut [f64]) {
        let n = self.n;
        // mu_1 = C z, mu_2 = C F z + .., mu_3 = C F z + .., mu_4 = C E z + ..
        let part = [0, 1, 1, 2][stage];
        mu[..n].copy_from_slice(&proj[part * n..(part + 1) * n]);
        // The gains and velocities of the stage: h/2 C Phi B v_prev at stages 1 and 2, and
        // h/2 C (F - I) Phi B v1 + h C Phi B v_prev at stage 3.
        let terms: &[(usize, &[f64])] = match stage {
            0 => &[],
            1 | 2 => &[(0, v_prev)],
            _ => &[(1, v1), (2, v_prev)],
        };
        for &(k, vel) in terms {
            match &self.form {
                Form::Siso { gains, .. } => {
                    for &(o, i, g) in gains {
                        mu[o] += g[k] * vel[i];
                    }
                }
                Form::Dense { gains, .. } => {
                    for (o, row) in gains[k * n * n..(k + 1) * n * n].chunks_exact(n).enumerate() {
                        mu[o] += row.iter().zip(vel).map(|(a, b)| a * b).sum::<f64>();
                    }
                }
            }
        }
        for &(i, j, d) in &self.d {
            mu[i] += d * v[j];
        }
    }

    /// One step: z_next = E z + h (b_1 B v1 + b_2 B (v2 + v3) + b_4 B v4) from the four stages'
    /// velocities `v` (n each), and `proj` := its projections (as [`EtdStep::project`]).
    /// `z` and `z_next` have [`EtdStep::state_len`] entries; `u` is scratch of 3 n.
    #[inline(always)]
    pub(crate) fn advance(&self, z: &[f64], v: [&[f64]; 4], u: &mut [f64], z_next: &mut [f64], proj: &mut [f64]) {
        let n = self.n;
        for j in 0..n {
            u[j] = v[0][j];
            u[n + j] = v[1][j] + v[2][j];
            u[2 * n + j] = v[3][j];
        }
        match &self.form {
            Form::Siso { blocks, runs, .. } => {
                proj.fill(0.0);
                for &(o, start, end) in runs {
                    let mut s = [0.0; 3];
                    for m in &blocks[start..end] {
                        let i = m.first;
                        let (u1, u23, u4) = (u[m.input], u[n + m.input], u[2 * n + m.input]);
                        // Every block as a 2 x 2 one: a 1 x 1 block's second row is zero, so it
                        // writes an exact 0 to z_next[i + 1], which the next block (starting
                        // there) overwrites, or to the padding entry after the last state.
                        let (z0, z1) = (z[i], z[i + 1]);
                        let a0 = m.e[0] * z0 + m.e[1] * z1 + m.w[0][0] * u1 + m.w[1][0] * u23 + m.w[2][0] * u4;
                        let a1 = m.e[2] * z0 + m.e[3] * z1 + m.w[0][1] * u1 + m.w[1][1] * u23 + m.w[2][1] * u4;
                        z_next[i] = a0;
                        z_next[i + 1] = a1;
                        for (sk, pk) in s.iter_mut().zip(&m.p) {
                            *sk += pk[0] * a0 + pk[1] * a1;
                        }
                    }
                    for (k, sk) in s.iter().enumerate() {
                        proj[k * n + o] += sk;
                    }
                }
            }
            Form::Dense { exp, w, .. } => {
                let nz = self.nz;
                for &(i, k, o) in &exp.blocks {
                    for r in 0..k {
                        let row = &exp.entries[o + r * k..o + (r + 1) * k];
                        z_next[i + r] = row.iter().zip(&z[i..i + k]).map(|(a, b)| a * b).sum();
                    }
                }
                for (zn, row) in z_next[..nz].iter_mut().zip(w.chunks_exact(3 * n)) {
                    *zn += row.iter().zip(&u[..3 * n]).map(|(a, b)| a * b).sum::<f64>();
                }
                z_next[nz] = 0.0;
                self.project(z_next, proj);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    fn rel(a: &[f64], b: &[f64]) -> f64 {
        let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
        a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
    }

    /// phi_k(X) = sum_j X^j / (j + k)! (the series, 60 terms), row-major k x k.
    fn phi_series(x: &DMatrix<f64>, k: usize) -> DMatrix<f64> {
        let mut term = DMatrix::identity(x.nrows(), x.nrows()) / (1..=k).map(|j| j as f64).product::<f64>();
        let mut sum = term.clone();
        for j in 1..60 {
            term = &term * x / (j + k) as f64;
            sum += &term;
        }
        sum
    }

    fn rows(m: &DMatrix<f64>) -> Vec<f64> {
        m.transpose().as_slice().to_vec()
    }

    /// The augmented exponential's blocks equal e^X and the phi-functions' series for blocks
    /// of moderate size (complex, real, defective and nearly defective 2 x 2 blocks, 1 x 1),
    /// and satisfy phi_k(X) X = phi_{k-1}(X) - I/(k-1)! for fast ones (|X| up to 45), where
    /// the series is useless.
    #[test]
    fn phi_functions_equal_their_definitions() {
        let cases: [(&[f64], usize); 7] = [
            (&[-0.3, 1.2, -1.5, -0.1], 2),
            (&[-0.3, 0.8, 0.4, -2.0], 2),
            (&[-0.5, 1.0, 0.0, -0.5], 2),
            (&[-0.5, 1.0, 1e-9, -0.5], 2),
            (&[-8.0, 30.0, -45.0, -6.0], 2),
            (&[0.0, 1.0, -4.0, -0.2], 2),
            (&[-3.7], 1),
        ];
        for (m, k) in cases {
            for h in [0.025, 0.1, 0.4, 1.0] {
                let [e, f, p, p1, p2, p3] = phi_functions(m, k, h);
                let x = DMatrix::from_row_slice(k, k, m) * h;
                let small = x.norm() < 2.0;
                if small {
                    for (got, want) in [(&e, phi_series(&x, 0)), (&p1, phi_series(&x, 1)), (&p2, phi_series(&x, 2))] {
                        assert!(rel(got, &rows(&want)) < 1e-14, "{m:?} h {h}");
                    }
                    assert!(rel(&p3, &rows(&phi_series(&x, 3))) < 1e-14, "{m:?} h {h}");
                    assert!(rel(&f, &rows(&phi_series(&(&x * 0.5), 0))) < 1e-14);
                    assert!(rel(&p, &rows(&phi_series(&(&x * 0.5), 1))) < 1e-14);
                }
                let id = DMatrix::<f64>::identity(k, k);
                let mat = |v: &[f64]| DMatrix::from_row_slice(k, k, v);
                for (phik, prev, fact) in [(&p1, &e, 1.0), (&p2, &p1, 1.0), (&p3, &p2, 2.0)] {
                    let lhs = mat(phik) * &x;
                    let rhs = mat(prev) - &id / fact;
                    let scale = rhs.amax().max(mat(phik).amax() * x.amax());
                    assert!((lhs - rhs).amax() < 1e-13 * scale, "{m:?} h {h}");
                }
            }
        }
    }

    /// A realisation: 2 x 2 and 1 x 1 blocks, per-pair (one input, one output per block) or
    /// with dense B and C (shared poles), or with A not block-diagonal.
    fn realisation(kind: &str) -> (Array2<f64>, Array2<f64>, Array2<f64>, Array2<f64>) {
        let (n, nz) = (2, 7);
        let mut a = Array2::zeros((nz, nz));
        let blocks = [(0, 2, [-0.3, 1.1, -1.1, -0.3]), (2, 1, [-2.0, 0.0, 0.0, 0.0]), (3, 2, [-0.2, 0.6, -0.7, -0.25])];
        for (i, size, m) in blocks {
            for r in 0..size {
                for s in 0..size {
                    a[[i + r, i + s]] = m[2 * r + s];
                }
            }
        }
        a[[5, 5]] = -0.9;
        a[[6, 6]] = -1.3;
        let mut b = Array2::zeros((nz, n));
        let mut c = Array2::zeros((n, nz));
        // (block rows, input, output): pair (0, 0), pair (1, 0), pair (1, 1), pair (0, 1).
        for (rows, inp, out) in [(0..2, 0, 0), (2..3, 0, 1), (3..5, 1, 1), (5..7, 1, 0)] {
            for r in rows {
                b[[r, inp]] = 0.5 + 0.1 * r as f64;
                c[[out, r]] = 3.0 - 0.4 * r as f64;
            }
        }
        if kind != "siso" {
            b.mapv_inplace(|x| if x == 0.0 { 0.07 } else { x });
            c.mapv_inplace(|x| if x == 0.0 { -0.3 } else { x });
        }
        if kind == "general" {
            a[[0, 4]] = 0.05;
            a[[6, 1]] = -0.02;
        }
        if kind == "pairs" {
            // dense blocks of 3 and 4 states (a per-pair realisation not in modal form)
            a[[0, 2]] = 0.05;
            a[[3, 5]] = 0.03;
            a[[6, 5]] = -0.02;
        }
        let d = ndarray::array![[1.5, 0.0], [0.2, 0.7]];
        (a, b, c, d)
    }

    fn dense_exp(a: &Array2<f64>, t: f64) -> DMatrix<f64> {
        let nz = a.nrows();
        DMatrix::from_fn(nz, nz, |i, j| a[[i, j]]).scale(t).exp()
    }

    fn to(m: &Array2<f64>) -> DMatrix<f64> {
        DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[[i, j]])
    }

    /// Projections, stage forces and the step equal the module docs' formulas written with
    /// nalgebra (the phi-functions from their series, dense products), for every form, to 1e-14
    /// of their size.
    #[test]
    fn step_equals_its_formulas() {
        let h = 0.1;
        let blocks = |kind: &str| {
            let a = realisation(kind).0;
            diagonal_blocks(a.as_slice().unwrap(), 7)
        };
        assert_eq!(blocks("siso"), [(0, 2), (2, 1), (3, 2), (5, 1), (6, 1)]);
        assert_eq!(blocks("pairs"), [(0, 3), (3, 4)]);
        assert_eq!(blocks("general"), [(0, 7)]);
        for kind in ["siso", "modal", "general", "pairs"] {
            let (a, b, c, d) = realisation(kind);
            let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
            let st = EtdStep::new(&ss, &StepMatrices::new(&ss, h), h);
            assert_eq!(matches!(st.form, Form::Siso { .. }), kind == "siso", "{kind}");
            let (n, nz) = (2, 7);
            let (bm, cm, dm) = (to(&b), to(&c), to(&d));
            let x = to(&a) * h;
            let (e, f, p) = (phi_series(&x, 0), phi_series(&(&x * 0.5), 0), phi_series(&(&x * 0.5), 1));
            let (p1, p2, p3) = (phi_series(&x, 1), phi_series(&x, 2), phi_series(&x, 3));
            let id = DMatrix::<f64>::identity(nz, nz);
            let zv = [0.3, -0.2, 0.7, 1.1, -0.4, 0.25, -0.9];
            let z = nalgebra::DVector::from_row_slice(&zv);
            let vs = [[1.5, -0.5], [1.2, -0.8], [1.1, -0.7], [0.9, -1.0]];
            let vvec = |k: usize| nalgebra::DVector::from_row_slice(&vs[k]);
            let mut zp = zv.to_vec();
            zp.push(0.0);
            let mut proj = vec![0.0; st.projections_len()];
            st.project(&zp, &mut proj);
            // Stage states z_s of the module docs, then mu_s = C z_s + D v_s.
            let zs = [
                z.clone(),
                &f * &z + &p * &bm * vvec(0) * (h / 2.0),
                &f * &z + &p * &bm * vvec(1) * (h / 2.0),
                &e * &z + (&f - &id) * &p * &bm * vvec(0) * (h / 2.0) + &p * &bm * vvec(2) * h,
            ];
            for s in 0..4 {
                let want = &cm * &zs[s] + &dm * vvec(s);
                let mut mu = vec![0.0; n];
                st.force(s, &proj, &vs[0], &vs[s.max(1) - 1], &vs[s], &mut mu);
                assert!(rel(&mu, want.as_slice()) < 1e-14, "{kind} stage {s}: {mu:?} vs {want:?}");
            }
            let b1 = &p1 - &p2 * 3.0 + &p3 * 4.0;
            let b2 = &p2 * 2.0 - &p3 * 4.0;
            let b4 = &p3 * 4.0 - &p2;
            let want = &e * &z + (b1 * &bm * vvec(0) + b2 * &bm * (vvec(1) + vvec(2)) + b4 * &bm * vvec(3)) * h;
            let mut zn = vec![0.0; nz + 1];
            let mut u = vec![0.0; 3 * n];
            let mut proj2 = vec![0.0; 3 * n];
            st.advance(&zp, [&vs[0], &vs[1], &vs[2], &vs[3]], &mut u, &mut zn, &mut proj2);
            assert!(rel(&zn[..nz], want.as_slice()) < 1e-14, "{kind}: {zn:?} vs {want}");
            assert_eq!(zn[nz], 0.0);
            let mut fresh = vec![0.0; 3 * n];
            st.project(&zn, &mut fresh);
            assert!(rel(&proj2, &fresh) < 1e-14, "{kind}");
        }
    }

    /// Under a constant velocity the step is exact, z(h) = e^{hA} z + h phi_1(hA) B v, for
    /// slow and fast poles alike (|lambda h| up to 130 here).
    #[test]
    fn constant_velocity_is_exact() {
        for (speed, h) in [(1.0, 0.1), (50.0, 1.0)] {
            let (mut a, b, c, d) = realisation("siso");
            a.mapv_inplace(|x| speed * x);
            let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
            let st = EtdStep::new(&ss, &StepMatrices::new(&ss, h), h);
            let zv = [0.3, -0.2, 0.7, 1.1, -0.4, 0.25, -0.9, 0.0];
            let v = [1.5, -0.5];
            let (mut zn, mut u, mut proj) = (vec![0.0; 8], vec![0.0; 6], vec![0.0; 6]);
            st.advance(&zv, [&v; 4], &mut u, &mut zn, &mut proj);
            let [e, _, _, p1, _, _] = phi_functions(a.as_slice().unwrap(), 7, h);
            let (e, p1) = (DMatrix::from_row_slice(7, 7, &e), DMatrix::from_row_slice(7, 7, &p1));
            let want = &e * nalgebra::DVector::from_row_slice(&zv[..7])
                + p1 * to(&b) * nalgebra::DVector::from_row_slice(&v) * h;
            assert!(rel(&zn[..7], want.as_slice()) < 1e-13, "speed {speed}: {zn:?} vs {want}");
        }
    }

    /// With no input the states decay exactly: k steps give e^{A k h} z to rounding, however
    /// fast the poles (|lambda h| up to 40 here, where RK4 on the states would blow up).
    #[test]
    fn free_decay_is_exact_for_any_pole() {
        let (mut a, b, c, d) = realisation("siso");
        a.mapv_inplace(|x| 40.0 * x);
        let ss = StateSpaceRadiation::new(a.view(), b.view(), c.view(), d.view()).unwrap();
        let h = 0.5;
        let st = EtdStep::new(&ss, &StepMatrices::new(&ss, h), h);
        let mut z = vec![0.3, -0.2, 0.7, 1.1, -0.4, 0.25, -0.9, 0.0];
        let z0 = nalgebra::DVector::from_row_slice(&z[..7]);
        let zero = [0.0; 2];
        let (mut zn, mut u, mut proj) = (vec![0.0; 8], vec![0.0; 6], vec![0.0; 6]);
        for _ in 0..3 {
            st.advance(&z, [&zero; 4], &mut u, &mut zn, &mut proj);
            std::mem::swap(&mut z, &mut zn);
        }
        let want = dense_exp(&a, 3.0 * h) * z0;
        let scale = want.amax().max(1e-300);
        for k in 0..7 {
            assert!((z[k] - want[k]).abs() <= 1e-12 * scale.max(1e-30) + 1e-300, "{z:?} vs {want}");
        }
    }
}
