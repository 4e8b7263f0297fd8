//! The closed-form step of a linear system in the eigenbasis of its step matrix.
//!
//! The shifted state of `super::propagator` steps as X~+ = P X~ + G u_k, u_k = [g0; g½] of
//! step k (2n forces, rows 2k and 2k + 1 of the half-step table, contiguous). Where P is
//! diagonalisable with a well-conditioned basis, P = V Λ V^-1 with Λ real block-diagonal
//! (a 1 x 1 block λ per real eigenvalue, a 2 x 2 block [[a, b], [-b, a]] per pair a ± ib, the
//! columns of V the real eigenvectors and the real and imaginary parts p, q of w = p + i q,
//! P w = (a + ib) w; Golub & Van Loan 2013, *Matrix Computations*, 4th ed., sec. 7.4.1), and in
//! the coordinates c = V^-1 X~ the step is
//!
//!   c+ = Λ c + Ĝ u_k,   Ĝ = V^-1 G,
//!
//! whose chain from step to step costs 2 multiply-adds per state (a 1 x 1 or 2 x 2 block)
//! instead of the nx^2 of P X~. What does not depend on the previous step comes out of the
//! chain as matrix-matrix products over a block of steps: the inputs Ĝ u_k of all its steps
//! (the half-step table read as a (steps x 2n) matrix), and what its output steps record
//! ([`ModalStep::record`]): the coordinates, the velocities and the radiation force,
//! Y = O X~ + F g0 of [`super::propagator::Observation`] (the shift v = v~ + Q2_v g0 in F),
//! Y = Ô c + F g0 with Ô = O V, then from them, over the same block of output steps, the
//! linear damping -D v, the restoring force -C y and the acceleration
//! a = M^-1 (g0 - mu - D v - C y) (the equation of motion, as the stages' rate v'), each a
//! product with an nn x nn matrix instead of nx + n more columns of Ô per recorded value.
//! So recording every step costs a few rows of matrix-matrix products per step, not a
//! matrix-vector product on the chain.
//!
//! The basis. The eigenvectors are those of the balanced matrix Pb = D^-1 P D (D diagonal,
//! powers of two, so exact: Parlett & Reinsch 1969, "Balancing a matrix for calculation of
//! eigenvalues and eigenvectors", Numer. Math. 13, 293-304; LAPACK `dgebal`), from faer's
//! eigendecomposition; V = D Vb. The form is kept only where the basis is well conditioned,
//! κ1(Vb) = ||Vb||1 ||Vb^-1||1 <= [`KAPPA_MAX`], and Pb Vb = Vb Λ holds to rounding
//! ([`RESIDUAL_MAX`]): the transformations then cost at most κ1 ε of accuracy (below 1e-12
//! of each series' largest value in the tests). A defective P (a free rigid-body mode
//! without damping, a Jordan block) or a nearly defective one is refused, and the run takes
//! the dense product.

use super::propagator::Observation;
use super::system::System;
use faer::{Accum, MatMut, MatRef, Par};
use nalgebra::DMatrix;

/// Largest accepted condition number κ1 of the (balanced) eigenvector basis.
const KAPPA_MAX: f64 = 1e3;

/// Largest accepted residual max |Pb Vb - Vb Λ| / (max |Pb| max |Vb|) of the decomposition.
const RESIDUAL_MAX: f64 = 1e-12;

/// Largest total nx^3 of the null-space SVDs of repeated eigenvalues at set-up (about a second
/// of this machine's time, 2e9 multiply-adds; the coupled hull's five repeated pairs at
/// nx = 28 cost 1.1e5).
const MAX_SVD_FLOPS: f64 = 2e9;

/// The step in modal coordinates (module docs).
#[derive(Debug)]
pub(crate) struct ModalStep {
    nx: usize,
    n: usize,
    nn: usize,
    /// The 1 x 1 blocks (index, λ) and 2 x 2 blocks (first index, a, b) of Λ.
    reals: Vec<(usize, f64)>,
    pairs: Vec<(usize, f64, f64)>,
    /// Ĝ^T (2n x nx, row-major): inputs of a block of steps, U = [u_k]^T Ĝ^T.
    gt: Vec<f64>,
    /// V^-1 (nx x nx, row-major), for the initial state.
    vinv: Vec<f64>,
    /// Ô^T (nx x 3 nn) and F^T (n x 3 nn), row-major, of y, v and -mu side by side (one
    /// product forms the three: the coordinates are read once); whether -mu is not identically
    /// zero (a system with radiation).
    ot: Vec<f64>,
    ft: Vec<f64>,
    radiated: bool,
    /// (-D)^T and (-C)^T (None when zero) and M^-T, nn x nn row-major.
    neg_dt: Option<Vec<f64>>,
    neg_ct: Option<Vec<f64>>,
    minvt: Vec<f64>,
}

/// What a block of output steps records (`count` rows of nn each, row-major): y, v, a, -mu,
/// -D v, -C y; a series the system lacks stays zero.
#[derive(Debug)]
pub(crate) struct Recorded {
    pub(crate) y: Vec<f64>,
    pub(crate) v: Vec<f64>,
    pub(crate) a: Vec<f64>,
    pub(crate) mu: Vec<f64>,
    pub(crate) dv: Vec<f64>,
    pub(crate) cy: Vec<f64>,
    /// y, v and -mu side by side (3 nn per row), and the force sum g0 - mu - D v - C y.
    yvm: Vec<f64>,
    f: Vec<f64>,
}

impl Recorded {
    /// Room for `rows` output steps of `nn` coordinates.
    pub(crate) fn new(rows: usize, nn: usize) -> Self {
        let z = || vec![0.0; rows * nn];
        Recorded { y: z(), v: z(), a: z(), mu: z(), dv: z(), cy: z(), yvm: vec![0.0; 3 * rows * nn], f: z() }
    }
}

/// dst (rows x c) := or += lhs (rows x k) rhs (k x c, row-major), on one thread.
fn product(dst: &mut [f64], lhs: MatRef<'_, f64>, rhs: &[f64], c: usize, accum: Accum) {
    let (rows, k) = (lhs.nrows(), lhs.ncols());
    let dst = MatMut::from_row_major_slice_mut(&mut dst[..rows * c], rows, c);
    faer::linalg::matmul::matmul(dst, accum, lhs, MatRef::from_row_major_slice(rhs, k, c), 1.0, Par::Seq);
}

impl ModalStep {
    /// From the one-step matrix P (nx x nx), G (nx x 2n), both row-major, and the observation;
    /// None when P has no well-conditioned eigenbasis (module docs).
    pub(crate) fn new(p: &[f64], g: &[f64], nx: usize, n: usize, obs: &Observation, sys: &System) -> Option<Self> {
        let nn = obs.coordinates();
        let (pb, d) = balance(p, nx);
        let eig = faer::Mat::<f64>::from_fn(nx, nx, |i, j| pb[i * nx + j]).eigen().ok()?;
        let (u, s) = (eig.U(), eig.S().column_vector());
        // Vb: a real eigenvector, or the real and imaginary parts of one of each pair.
        // Vb: for each distinct eigenvalue (one of each pair) as many vectors as its
        // multiplicity, real ones as they are, complex ones as their real and imaginary parts.
        // A repeated eigenvalue's vectors are the null space of Pb - λ I (SVD): a Schur-based
        // solver's vectors are not accurate there, and a defective one has too small a null
        // space (refused).
        let lams: Vec<num_complex::Complex64> =
            (0..nx).map(|k| num_complex::Complex64::new(s[k].re, s[k].im)).collect();
        let scale = lams.iter().fold(0.0_f64, |m, l| m.max(l.norm()));
        let same = |a: num_complex::Complex64, b: num_complex::Complex64| (a - b).norm() <= 1e-10 * scale;
        let mut vb = vec![0.0; nx * nx];
        let (mut reals, mut pairs) = (Vec::new(), Vec::new());
        let mut col = 0;
        let mut done = vec![false; nx];
        let mut svd_flops = 0.0;
        for k in 0..nx {
            let lam = lams[k];
            if done[k] || lam.im < 0.0 {
                continue;
            }
            let group: Vec<usize> = (k..nx).filter(|&j| !done[j] && same(lams[j], lam)).collect();
            group.iter().for_each(|&j| done[j] = true);
            let vectors: Vec<Vec<num_complex::Complex64>> = if group.len() == 1 {
                vec![(0..nx).map(|i| num_complex::Complex64::new(u[(i, k)].re, u[(i, k)].im)).collect()]
            } else {
                // Each repeated eigenvalue costs an SVD of nx x nx at set-up: bounded, so that a
                // large realisation with many shared poles takes the dense product instead of
                // a long preparation.
                svd_flops += (nx * nx * nx) as f64;
                if svd_flops > MAX_SVD_FLOPS {
                    return None;
                }
                null_space(&pb, nx, lam, group.len())?
            };
            for w in vectors {
                if lam.im == 0.0 {
                    if col + 1 > nx {
                        return None;
                    }
                    // A real eigenvector may come with a complex phase: its larger part.
                    let (re, im) = w.iter().fold((0.0, 0.0), |(a, b), z| (a + z.re * z.re, b + z.im * z.im));
                    (0..nx).for_each(|i| vb[i * nx + col] = if re >= im { w[i].re } else { w[i].im });
                    reals.push((col, lam.re));
                    col += 1;
                } else {
                    if col + 2 > nx {
                        return None;
                    }
                    for i in 0..nx {
                        vb[i * nx + col] = w[i].re;
                        vb[i * nx + col + 1] = w[i].im;
                    }
                    pairs.push((col, lam.re, lam.im));
                    col += 2;
                }
            }
        }
        if col != nx {
            return None;
        }
        // The residual Pb Vb - Vb Λ.
        let pv = super::propagator::matmul(&pb, &vb, nx, nx);
        let mut vl = vec![0.0; nx * nx];
        for i in 0..nx {
            for &(c, l) in &reals {
                vl[i * nx + c] = vb[i * nx + c] * l;
            }
            for &(c, a, b) in &pairs {
                // [p q] [[a, b], [-b, a]] = [a p - b q, b p + a q]
                let (pi, qi) = (vb[i * nx + c], vb[i * nx + c + 1]);
                vl[i * nx + c] = a * pi - b * qi;
                vl[i * nx + c + 1] = b * pi + a * qi;
            }
        }
        let big = |m: &[f64]| m.iter().fold(0.0_f64, |x, v| x.max(v.abs()));
        let res = pv.iter().zip(&vl).fold(0.0_f64, |x, (a, b)| x.max((a - b).abs()));
        if res.is_nan() || res > RESIDUAL_MAX * big(&pb) * big(&vb) {
            return None;
        }
        let vbm = DMatrix::from_row_slice(nx, nx, &vb);
        let vbi = vbm.clone().try_inverse()?;
        let norm1 =
            |m: &DMatrix<f64>| m.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
        let kappa = norm1(&vbm) * norm1(&vbi);
        if kappa.is_nan() || kappa > KAPPA_MAX {
            return None;
        }
        // V = D Vb, V^-1 = Vb^-1 D^-1.
        let vinv: Vec<f64> = (0..nx * nx).map(|k| vbi[(k / nx, k % nx)] / d[k % nx]).collect();
        let v: Vec<f64> = (0..nx * nx).map(|k| d[k / nx] * vb[k]).collect();
        let n2 = 2 * n;
        let ghat = super::propagator::matmul(&vinv, g, nx, n2);
        let gt: Vec<f64> = (0..n2 * nx).map(|k| ghat[(k % nx) * n2 + k / nx]).collect();
        // The observation of y, v and -mu: its columns are the outputs of unit states and
        // forces (row-major, 3 nn rows).
        let r = 3 * nn;
        let (mut o, mut f) = (vec![0.0; r * nx], vec![0.0; r * n]);
        let column = |xs: &[f64], g0: &[f64], into: &mut [f64], j: usize, w: usize| {
            let (mut x, mut buf) = (vec![0.0; nx], vec![0.0; obs.buffer_len()]);
            obs.apply(xs, g0, &mut x, &mut buf);
            for i in 0..nn {
                into[i * w + j] = x[i];
                into[(nn + i) * w + j] = x[nn + i];
                into[(2 * nn + i) * w + j] = obs.part(&buf, 1)[i];
            }
        };
        for j in 0..nx {
            let mut xs = vec![0.0; nx];
            xs[j] = 1.0;
            column(&xs, &vec![0.0; n], &mut o, j, nx);
        }
        for j in 0..n {
            let mut g0 = vec![0.0; n];
            g0[j] = 1.0;
            column(&vec![0.0; nx], &g0, &mut f, j, n);
        }
        let ohat = super::propagator::matmul(&o, &v, nx, nx);
        // (r x w) row-major -> its transpose (w x r) row-major.
        let transposed = |m: &[f64], w: usize| (0..w * r).map(|q| m[(q % r) * w + q / r]).collect::<Vec<f64>>();
        let (ot, ft) = (transposed(&ohat, nx), transposed(&f, n));
        let radiated = ohat[2 * nn * nx..].iter().chain(&f[2 * nn * n..]).any(|&x| x != 0.0);
        let neg_t = |m: &[f64]| {
            let t: Vec<f64> = (0..nn * nn).map(|q| -m[(q % nn) * nn + q / nn]).collect();
            Some(t).filter(|t| t.iter().any(|&x| x != 0.0))
        };
        // `System::cols` holds M^-1 column-major: its first nn columns are M^-T row-major.
        let minvt = sys.cols[..nn * nn].to_vec();
        let (neg_dt, neg_ct) = (neg_t(&sys.dense_d), neg_t(&sys.dense_c));
        Some(ModalStep { nx, n, nn, reals, pairs, gt, vinv, ot, ft, radiated, neg_dt, neg_ct, minvt })
    }

    /// Whether the system has linear damping, a restoring force and a radiation force (the
    /// series of [`Recorded`] that are not identically zero).
    pub(crate) fn has(&self) -> (bool, bool, bool) {
        (self.neg_dt.is_some(), self.neg_ct.is_some(), self.radiated)
    }

    /// Multiply-adds per step for output every `every` steps: the chain, the inputs and the
    /// recorded rows.
    pub(crate) fn madds(&self, every: usize) -> usize {
        let (nx, n, nn) = (self.nx, self.n, self.nn);
        let seen = 3 * nn * (nx + n);
        let squares = nn * nn * (1 + usize::from(self.neg_dt.is_some()) + usize::from(self.neg_ct.is_some()));
        2 * nx + 2 * n * nx + (seen + squares + 3 * nn) / every
    }

    /// c = V^-1 xs (the initial modal coordinates of the shifted state xs).
    pub(crate) fn coordinates(&self, xs: &[f64], c: &mut [f64]) {
        for (ci, row) in c.iter_mut().zip(self.vinv.chunks_exact(self.nx)) {
            *ci = row.iter().zip(xs).map(|(a, b)| a * b).sum();
        }
    }

    /// The inputs Ĝ u_k of `steps` steps (u: `steps` rows of 2n, contiguous) into `out`
    /// (`steps` rows of nx).
    pub(crate) fn inputs(&self, u: &[f64], steps: usize, out: &mut [f64]) {
        let (nx, n2) = (self.nx, 2 * self.n);
        let lhs = faer::MatRef::from_row_major_slice(&u[..steps * n2], steps, n2);
        let rhs = faer::MatRef::from_row_major_slice(&self.gt, n2, nx);
        let dst = faer::MatMut::from_row_major_slice_mut(&mut out[..steps * nx], steps, nx);
        faer::linalg::matmul::matmul(dst, faer::Accum::Replace, lhs, rhs, 1.0, faer::Par::Seq);
    }

    /// `steps` steps of the chain from the coordinates in row 0 of `states`: row i + 1 :=
    /// Λ (row i) + (row i of `inputs`), each step writing the next row (no copy).
    #[inline(always)]
    pub(crate) fn march(&self, inputs: &[f64], steps: usize, states: &mut [f64]) {
        let nx = self.nx;
        for (i, u) in inputs.chunks_exact(nx).take(steps).enumerate() {
            let (done, todo) = states.split_at_mut((i + 1) * nx);
            let (c, next) = (&done[i * nx..], &mut todo[..nx]);
            for &(j, l) in &self.reals {
                next[j] = l * c[j] + u[j];
            }
            for &(j, a, b) in &self.pairs {
                let (c0, c1) = (c[j], c[j + 1]);
                next[j] = a * c0 + b * c1 + u[j];
                next[j + 1] = -b * c0 + a * c1 + u[j + 1];
            }
        }
    }

    /// What `count` output steps record (module docs) into `out`: their coordinates are rows
    /// of `states` `stride` rows apart (nx each), their forces g0 rows of `g0` `g_stride`
    /// entries apart (n each).
    pub(crate) fn record(
        &self,
        states: &[f64],
        stride: usize,
        g0: &[f64],
        g_stride: usize,
        count: usize,
        out: &mut Recorded,
    ) {
        if count == 0 {
            return;
        }
        let (nx, n, nn) = (self.nx, self.n, self.nn);
        let sx = MatRef::from_row_major_slice_with_stride(states, count, nx, stride * nx);
        let sg = MatRef::from_row_major_slice_with_stride(g0, count, n, g_stride);
        // [y, v, -mu] = Ô c + F g0, then each its own series.
        product(&mut out.yvm, sx, &self.ot, 3 * nn, Accum::Replace);
        product(&mut out.yvm, sg, &self.ft, 3 * nn, Accum::Add);
        for (q, row) in out.yvm[..count * 3 * nn].chunks_exact(3 * nn).enumerate() {
            let at = q * nn..(q + 1) * nn;
            out.y[at.clone()].copy_from_slice(&row[..nn]);
            out.v[at.clone()].copy_from_slice(&row[nn..2 * nn]);
            out.mu[at].copy_from_slice(&row[2 * nn..]);
        }
        // -D v, -C y, then a = M^-1 (g0 - mu - D v - C y) (g0 on the hull rows).
        fn rows(x: &[f64], count: usize, nn: usize) -> MatRef<'_, f64> {
            MatRef::from_row_major_slice(&x[..count * nn], count, nn)
        }
        if let Some(t) = &self.neg_dt {
            product(&mut out.dv, rows(&out.v, count, nn), t, nn, Accum::Replace);
        }
        if let Some(t) = &self.neg_ct {
            product(&mut out.cy, rows(&out.y, count, nn), t, nn, Accum::Replace);
        }
        let (dv, cy, mu) = (self.neg_dt.is_some(), self.neg_ct.is_some(), self.radiated);
        let f = &mut out.f[..count * nn];
        for (fq, gq) in f.chunks_exact_mut(nn).zip(g0.chunks(g_stride)) {
            fq[..n].copy_from_slice(&gq[..n]);
            fq[n..].fill(0.0);
        }
        // Whole blocks at once (vectorised): f += -mu, -D v, -C y in that order.
        for (on, x) in [(mu, &out.mu), (dv, &out.dv), (cy, &out.cy)] {
            if on {
                f.iter_mut().zip(&x[..count * nn]).for_each(|(fi, xi)| *fi += xi);
            }
        }
        product(&mut out.a, rows(&out.f, count, nn), &self.minvt, nn, Accum::Replace);
    }
}

/// `m` orthonormal vectors spanning the null space of A - λ I (A real, nx x nx, row-major), from
/// its SVD (the right singular vectors of the m smallest singular values); None when those
/// are not all zero to rounding (λ defective: fewer than m eigenvectors).
fn null_space(a: &[f64], nx: usize, lam: num_complex::Complex64, m: usize) -> Option<Vec<Vec<num_complex::Complex64>>> {
    let z = DMatrix::from_fn(nx, nx, |i, j| {
        num_complex::Complex64::new(a[i * nx + j], 0.0)
            - if i == j { lam } else { num_complex::Complex64::new(0.0, 0.0) }
    });
    let norm = z.iter().fold(0.0_f64, |x, v| x.max(v.norm()));
    let svd = z.svd(false, true);
    let vt = svd.v_t?;
    let mut order: Vec<usize> = (0..nx).collect();
    order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    if svd.singular_values[order[m - 1]] > 1e-12 * nx as f64 * norm {
        return None;
    }
    // Row r of V^H is the conjugate of singular vector r.
    Some(order[..m].iter().map(|&r| (0..nx).map(|i| vt[(r, i)].conj()).collect()).collect())
}

/// Pb = D^-1 P D with D = diag(d) powers of two that make each row and column of similar
/// norm (Parlett & Reinsch 1969, the radix-2 iteration of LAPACK `dgebal` without
/// permutations): (Pb row-major, d).
fn balance(p: &[f64], nx: usize) -> (Vec<f64>, Vec<f64>) {
    let mut a = p.to_vec();
    let mut d = vec![1.0; nx];
    for _ in 0..100 {
        let mut done = true;
        for i in 0..nx {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..nx).filter(|&j| j != i) {
                c += a[j * nx + i].abs();
                r += a[i * nx + j].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (s, mut f) = (c + r, 1.0);
            while c < r / 2.0 {
                f *= 2.0;
                c *= 4.0;
            }
            while c >= r * 2.0 {
                f /= 2.0;
                c /= 4.0;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                d[i] *= f;
                (0..nx).for_each(|j| a[i * nx + j] /= f);
                (0..nx).for_each(|j| a[j * nx + i] *= f);
            }
        }
        if done {
            break;
        }
    }
    (a, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Balancing is an exact similarity (powers of two) that evens out a badly scaled matrix.
    #[test]
    fn balance_is_an_exact_similarity() {
        let nx = 3;
        let p = [1.0, 1e6, 0.0, 1e-6, 2.0, 3e4, 0.0, 1e-4, 3.0];
        let (pb, d) = balance(&p, nx);
        for i in 0..nx {
            assert_eq!(d[i].log2().fract(), 0.0, "a power of two");
            for j in 0..nx {
                assert_eq!(pb[i * nx + j], p[i * nx + j] * d[j] / d[i]);
            }
        }
        let off = |m: &[f64]| (m[1].abs() / m[3].abs()).max(m[3].abs() / m[1].abs());
        assert!(off(&pb) < 1e2 && off(&p) > 1e11, "{} {}", off(&pb), off(&p));
    }
}
