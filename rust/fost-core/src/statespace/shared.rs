//! One realisation of the whole kernel matrix with shared poles (MIMO).
//!
//! The per-pair fits ([`super::fit()`]) give every DOF pair its own poles, so a hull whose 36
//! pairs share a handful of radiation modes gets each mode many times. Here the matrix-valued
//! impulse response is realised at once:
//!
//! 1. *Eigensystem realisation* (ERA; Juang & Pappa, J. Guidance 8(5), 1985; Kung 1978 for the
//!    SISO case in [`super::hankel`]). With the (scaled, decimated) Markov parameters
//!    h_k = K(k dt') = C A_d^k B, the block Hankel matrices H0 = [h_{i+j}] and H1 = [h_{i+j+1}]
//!    (p x q blocks) factor as H0 = O R and H1 = O A_d R. With the truncated SVD
//!    H0 ~ U_r S_r V_r^T:  A_d = S_r^{-1/2} U_r^T H1 V_r S_r^{-1/2},  B = S_r^{1/2} V_r^T E_n,
//!    C = E_n^T U_r S_r^{1/2} (E_n: the first block). The continuous poles are s = ln(lambda) / dt'
//!    and B, C are unchanged (the impulse response is sampled, not a zero-order hold).
//! 2. *Real modal form*: A_d = V diag(lambda) V^-1; each real pole gives a 1x1 block, each
//!    complex pair sigma + i w (eigenvector column v, modal input row b = (V^-1 B)_k, output
//!    column c = (C V)_k) the 2x2 block [[sigma, w], [-w, sigma]] with input rows
//!    [Re b; -Im b] and output columns [2 Re c, 2 Im c] (z1 = Re x_k, z2 = -Im x_k of the complex
//!    modal state x_k' = lambda x_k + b v, whose output 2 Re(c x_k) is the pair's contribution).
//!    Stability by construction: a pole in the right half-plane is reflected (s -> -conj(s),
//!    Perez & Fossen 2009), poles on the negative real axis of the z-plane (no continuous
//!    counterpart) and poles that decay by 100 within one sample are dropped; then C is refitted
//!    by linear least squares on the kernel samples.
//! 3. *Order*: the smallest ERA order r that meets the tolerances ([`SharedError`]); then
//!    *balanced truncation* of that stable model (Moore, IEEE TAC 26, 1981; square-root method,
//!    Tombs & Postlethwaite, Int. J. Control 46, 1987): Gramians from A P + P A^T + B B^T = 0 and
//!    A^T Q + Q A + C^T C = 0 (solved block by block, A being block diagonal), P = Lp Lp^T,
//!    Q = Lq Lq^T, Lq^T Lp = U S W^T, T = Lp W_k S_k^{-1/2}, T' = S_k^{-1/2} U_k^T Lq^T,
//!    (A, B, C)_k = (T' A T, T' B, C T); the smallest k that still meets the tolerances is kept
//!    (balanced truncation keeps stability, Pernebo & Silverman, IEEE TAC 27, 1982).
//!
//! The DOFs are scaled by s_i = 1 / sqrt(max_t |K_ii|) (K_s = S K S has unit diagonal peaks), so
//! that rotations and translations weigh alike in the SVD; errors are relative to
//! sqrt(max|K_ii| max|K_jj|) (and likewise for B(w)). Passivity of a MIMO kernel: the Hermitian
//! part of K^(i w) positive semi-definite at every w (for a reciprocal kernel, the symmetric
//! damping matrix B(w)); `min_damping` is its smallest eigenvalue over a dense grid relative to
//! the largest eigenvalue of the damping. Congruence with S keeps its sign. An accurate vector
//! fit that is not passive has its residues perturbed until it is ([`super::passivity`]), and
//! is kept when it still meets the tolerances (where the data's own transform is not passive,
//! e.g. RM3 as two bodies, whose sampled kernel has eigenvalues down to -2.5 % of the damping
//! scale, the passive model cannot stay within them).
//!
//! *Motion-weighted error* ([`Motion`]): with the body's own mass (M + A_inf and any extra
//! coordinates), damping and stiffness, the impedance Z(w) = C - w^2 M + i w D + i w K^(w)
//! (F_rad = -A_inf x'' - K * x', Cummins 1962), a change dK^ of the kernel's transform changes
//! the response X = Z^-1 F by dX = -Z^-1 (i w dK^) X to first order. `motion_error` is
//! max_w || W Z^-1 (i w dK^) W^-1 ||_F with W = diag(sqrt(M_ii)) (an energy-weighted relative
//! response change), on a grid over the data band that includes the body's natural frequencies,
//! with dK^ the difference to the transform of the sampled kernel itself (what a convolution run
//! uses). Near a lightly damped resonance Z is small and the criterion is strict; away from it,
//! lenient.

use crate::error::{FostError, Result};
use nalgebra::{DMatrix, DVector};
use ndarray::{Array2, Array3, ArrayView1, ArrayView2, ArrayView3};
use num_complex::Complex64;
use rayon::prelude::*;

use super::fit::{FitSettings, FrequencyData};

/// A pole of the real modal form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pole {
    /// 1x1 block `[s]`.
    Real(f64),
    /// 2x2 block `[[sigma, w], [-w, sigma]]`, w > 0.
    Pair { sigma: f64, w: f64 },
}

impl Pole {
    pub fn order(&self) -> usize {
        match self {
            Pole::Real(_) => 1,
            Pole::Pair { .. } => 2,
        }
    }
    pub fn decay(&self) -> f64 {
        match *self {
            Pole::Real(s) => -s,
            Pole::Pair { sigma, .. } => -sigma,
        }
    }
}

/// x' = A x + B v, mu = C x with A block diagonal (real modal form), B (r, n), C (n, r) dense.
#[derive(Debug, Clone, PartialEq)]
pub struct Realisation {
    pub poles: Vec<Pole>,
    pub b: Array2<f64>,
    pub c: Array2<f64>,
}

impl Realisation {
    /// Number of states.
    pub fn order(&self) -> usize {
        self.b.nrows()
    }

    /// The block-diagonal A (r, r).
    pub fn a(&self) -> Array2<f64> {
        let r = self.order();
        let mut a = Array2::zeros((r, r));
        let mut k = 0;
        for p in &self.poles {
            match *p {
                Pole::Real(s) => {
                    a[[k, k]] = s;
                    k += 1;
                }
                Pole::Pair { sigma, w } => {
                    a[[k, k]] = sigma;
                    a[[k, k + 1]] = w;
                    a[[k + 1, k]] = -w;
                    a[[k + 1, k + 1]] = sigma;
                    k += 2;
                }
            }
        }
        a
    }

    /// e^{A t} B (r, n): per block, e^{s t} or e^{sigma t} [[cos wt, sin wt], [-sin wt, cos wt]].
    fn state_impulse(&self, t: f64, out: &mut Array2<f64>) {
        let n = self.b.ncols();
        let mut k = 0;
        for p in &self.poles {
            match *p {
                Pole::Real(s) => {
                    let e = (s * t).exp();
                    for j in 0..n {
                        out[[k, j]] = e * self.b[[k, j]];
                    }
                    k += 1;
                }
                Pole::Pair { sigma, w } => {
                    let e = (sigma * t).exp();
                    let (co, si) = ((w * t).cos() * e, (w * t).sin() * e);
                    for j in 0..n {
                        let (b0, b1) = (self.b[[k, j]], self.b[[k + 1, j]]);
                        out[[k, j]] = co * b0 + si * b1;
                        out[[k + 1, j]] = -si * b0 + co * b1;
                    }
                    k += 2;
                }
            }
        }
    }

    /// K(t) = C e^{A t} B at the times `t`, (n_t, n, n).
    pub fn impulse(&self, t: &[f64]) -> Array3<f64> {
        let (r, n) = self.b.dim();
        // one product C E (n, N n)
        let c = faer::Mat::<f64>::from_fn(n, r, |i, a| self.c[[i, a]]);
        let k = c * self.state_impulses(t);
        Array3::from_shape_fn((t.len(), n, n), |(row, i, j)| k[(i, row * n + j)])
    }

    /// E = [e^{A t_0} B, e^{A t_1} B, ...] (r, N n): column k n + j is column j of e^{A t_k} B.
    fn state_impulses(&self, t: &[f64]) -> faer::Mat<f64> {
        let (r, n) = self.b.dim();
        let mut e_all = faer::Mat::<f64>::zeros(r, t.len() * n);
        let mut e = Array2::zeros((r, n));
        for (k, &tk) in t.iter().enumerate() {
            self.state_impulse(tk, &mut e);
            for j in 0..n {
                for a in 0..r {
                    e_all[(a, k * n + j)] = e[[a, j]];
                }
            }
        }
        e_all
    }

    /// K^(w) = C (i w I - A)^{-1} B at the frequencies `omega`, (n_w, n, n).
    pub fn frequency_response(&self, omega: ArrayView1<f64>) -> Array3<Complex64> {
        let n = self.b.ncols();
        let mut out = Array3::<Complex64>::zeros((omega.len(), n, n));
        for (k, &w) in omega.iter().enumerate() {
            out.index_axis_mut(ndarray::Axis(0), k).assign(&self.transfer(w));
        }
        out
    }

    /// K^(w) = C (i w I - A)^{-1} B (n, n).
    pub fn transfer(&self, w: f64) -> Array2<Complex64> {
        let (r, n) = self.b.dim();
        let x = self.resolvent(w);
        let mut out = Array2::<Complex64>::zeros((n, n));
        for i in 0..n {
            for m in 0..r {
                let cim = self.c[[i, m]];
                if cim != 0.0 {
                    for j in 0..n {
                        out[[i, j]] += cim * x[[m, j]];
                    }
                }
            }
        }
        out
    }

    /// X(w) = (i w I - A)^{-1} B (r, n), block by block; K^(w) = C X(w).
    pub fn resolvent(&self, w: f64) -> Array2<Complex64> {
        let (r, n) = self.b.dim();
        let mut x = Array2::<Complex64>::zeros((r, n));
        let iw = Complex64::new(0.0, w);
        let mut k = 0;
        for p in &self.poles {
            match *p {
                Pole::Real(s) => {
                    let g = 1.0 / (iw - s);
                    for j in 0..n {
                        x[[k, j]] = g * self.b[[k, j]];
                    }
                    k += 1;
                }
                Pole::Pair { sigma, w: om } => {
                    // (i w I - A)^-1 = [[z, om], [-om, z]] / (z^2 + om^2), z = i w - sigma
                    let z = iw - sigma;
                    let d = 1.0 / (z * z + om * om);
                    for j in 0..n {
                        let (b0, b1) = (self.b[[k, j]], self.b[[k + 1, j]]);
                        x[[k, j]] = d * (z * b0 + om * b1);
                        x[[k + 1, j]] = d * (-om * b0 + z * b1);
                    }
                    k += 2;
                }
            }
        }
        x
    }
}

/// The body's own matrices, to weight the fit's error by its effect on the motion.
#[derive(Debug, Clone, Copy)]
pub struct Motion<'a> {
    /// Mass (n + m, n + m): M + A_inf in the hull block (the integrator's mass matrix).
    pub mass: ArrayView2<'a, f64>,
    /// Linear damping and stiffness (n + m, n + m).
    pub damping: ArrayView2<'a, f64>,
    pub stiffness: ArrayView2<'a, f64>,
    /// Tolerance on the motion-weighted error (module docs).
    pub tol: f64,
}

/// The errors of a shared realisation (module docs for the normalisations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharedError {
    /// max_{t,i,j} |K_fit - K|_ij / sqrt(max|K_ii| max|K_jj|)
    pub k_error: f64,
    /// max_{w,i,j} |Re K_fit^ - B|_ij / sqrt(max|B_ii| max|B_jj|) (NaN without data)
    pub b_error: f64,
    /// the same for Im K_fit^ / w against A - A_inf (NaN without data)
    pub a_error: f64,
    /// motion-weighted error (NaN without [`Motion`])
    pub motion_error: f64,
    /// min_w lambda_min(Herm K_fit^(w)) / max_w lambda_max(B(w)) (>= -1e-3: passive)
    pub min_damping: f64,
}

/// A shared-pole realisation of the whole kernel and how it was found.
#[derive(Debug, Clone)]
pub struct SharedFit {
    pub n: usize,
    /// In physical units, all n DOFs (rows/columns of excluded DOFs are zero).
    pub realisation: Realisation,
    pub errors: SharedError,
    /// All tolerances met (passivity is reported in `errors.min_damping`).
    pub converged: bool,
    /// Right-half-plane poles reflected in the kept model.
    pub reflected: usize,
    /// Order of the model before balanced truncation (ERA's, or the vector fit's).
    pub era_order: usize,
    /// How the poles were found: `"era"` (eigensystem realisation of the impulse response) or
    /// `"vector_fit"` (vector fitting of its transform, where ERA met no tolerance).
    pub method: &'static str,
    /// Hankel singular values of the block Hankel matrix, relative to the largest.
    pub hankel_sv: Vec<f64>,
    /// DOFs that take part (the others are excluded or have no kernel).
    pub dofs: Vec<usize>,
}

/// Scaled frequency data: omega, B(w), A(w) - A_inf, and the per-DOF normalisations of each.
type FreqScaled = (Vec<f64>, Array3<f64>, Option<Array3<f64>>, Vec<f64>, Vec<f64>);

/// Everything the candidate evaluation needs, in scaled coordinates of the active DOFs.
struct Problem {
    na: usize,
    /// Scaled, decimated samples h_k (N, na, na) and their times.
    h: Array3<f64>,
    th: Vec<f64>,
    /// Full-resolution scaled kernel (for the final error) and its times.
    kfull: Array3<f64>,
    tfull: Vec<f64>,
    /// Scaled B(w), A(w) - A_inf and their normalisations.
    freq: Option<FreqScaled>,
    /// Motion grid: (w, iw-free Z^-1 weighted: W Z^-1[:, hull] S^-1 (nn x na), S^-1 W^-1 row
    /// scaling (na), kernel transform (na x na scaled)).
    motion: Option<MotionGrid>,
    passivity_grid: Vec<f64>,
    bscale: Option<f64>,
}

struct MotionGrid {
    omega: Vec<f64>,
    /// the body's resonances inside the band ([`resonances`])
    natural: Vec<f64>,
    /// L(w) = W Z(w)^-1 E_hull S^-1 (nn x na) for each w
    left: Vec<DMatrix<Complex64>>,
    /// right scaling S^-1 W^-1 restricted to the active DOFs (na)
    right: Vec<f64>,
    /// scaled transform of the sampled kernel (na x na) for each w
    kref: Vec<DMatrix<Complex64>>,
    tol: f64,
}

#[cfg(test)]
fn cnum(x: f64) -> Complex64 {
    Complex64::new(x, 0.0)
}

/// ERA model of order r (discrete, scaled) from the Hankel SVD, as a stable continuous real
/// modal form (poles of A_d, residues refitted on the samples).
fn era_candidate(
    w: &DMatrix<f64>,
    sv: &[f64],
    r: usize,
    dtd: f64,
    min_decay: f64,
    prob: &Problem,
) -> Option<(Realisation, usize)> {
    let ad = DMatrix::from_fn(r, r, |i, j| w[(i, j)] / (sv[i] * sv[j]).sqrt());
    to_modal(&ad, min_decay, Residues::Time(&prob.h, &prob.th), |l| {
        // no continuous counterpart / decays by 100 in one sample
        if (l.im.abs() < 1e-12 && l.re <= 0.0) || l.norm() < 1e-2 {
            None
        } else {
            Some(l.ln() / dtd)
        }
    })
}

/// Real modal form from the eigenvalues of `a` (no eigenvectors: those of repeated poles, which
/// a hull's symmetric pairs share, are ill-determined), with `map` taking each eigenvalue to a
/// continuous pole (None: drop it); unstable poles reflected, decay at least `min_decay`.
/// Eigenvalues within 1e-4 (relative) of each other form one pole of multiplicity m (at most the
/// number of DOFs). The residue matrices are fitted by linear least squares on the samples
/// h (N, na, na): K(t) ~ sum_poles e^{sigma t} (P cos wt + Q sin wt) (Q = 0 for a real pole);
/// each is factored at its multiplicity by a truncated SVD: a real pole's P ~ U_m S_m V_m^T gives
/// m 1x1 blocks (C columns U_k S_k^{1/2}, B rows S_k^{1/2} V_k^T); a pair's R = P - i Q
/// ~ U_m S_m V_m^H (K = Re(R e^{st})) gives m 2x2 blocks with c = U_k (S_k/2)^{1/2},
/// b^T = (S_k/2)^{1/2} V_k^H (module docs: the pair's output is 2 Re(c b^T e^{st})).
fn to_modal(
    a: &DMatrix<f64>,
    min_decay: f64,
    data: Residues,
    map: impl Fn(Complex64) -> Option<Complex64>,
) -> Option<(Realisation, usize)> {
    let r = a.nrows();
    let fa = faer::Mat::<f64>::from_fn(r, r, |i, j| a[(i, j)]);
    let eig: Vec<Complex64> = fa.eigenvalues().ok()?;
    from_poles(&eig, min_decay, data, map)
}

/// Where the residues of a modal realisation are fitted by linear least squares.
#[derive(Clone, Copy)]
enum Residues<'a> {
    /// Kernel samples h (N, na, na) at the times th.
    Time(&'a Array3<f64>, &'a [f64]),
    /// Samples of the kernel's transform with row weights (vector fitting).
    Frequency(&'a FreqSamples),
}

impl Residues<'_> {
    fn na(&self) -> usize {
        match self {
            Residues::Time(h, _) => h.shape()[1],
            Residues::Frequency(f) => f.h.shape()[1],
        }
    }
}

/// The scaled kernel's transform K^(i w) (nw, na, na) on the vector-fitting grid.
struct FreqSamples {
    omega: Vec<f64>,
    weight: Vec<f64>,
    h: Array3<Complex64>,
}

/// [`to_modal`] from a list of eigenvalues (each complex pair once or twice, repeated poles
/// repeated).
fn from_poles(
    eig: &[Complex64],
    min_decay: f64,
    data: Residues,
    map: impl Fn(Complex64) -> Option<Complex64>,
) -> Option<(Realisation, usize)> {
    let na = data.na();
    // (pole, multiplicity): real poles have w = 0
    let mut clusters: Vec<(f64, f64, usize)> = Vec::new();
    let mut reflected = 0;
    for &l in eig {
        let tiny = 1e-9 * l.norm().max(1e-300);
        if l.im < -tiny {
            continue; // listed with its conjugate
        }
        let Some(s) = map(l) else { continue };
        let mut re = s.re;
        if re > 0.0 {
            re = -re;
            reflected += 1;
        }
        re = re.min(-min_decay);
        let w = if l.im.abs() <= tiny { 0.0 } else { s.im.abs() };
        let near = clusters.iter_mut().find(|c| {
            (c.1 == 0.0) == (w == 0.0)
                && (Complex64::new(c.0 - re, c.1 - w)).norm() <= 1e-4 * Complex64::new(re, w).norm()
        });
        match near {
            Some(c) if c.2 < na => {
                let m = c.2 as f64;
                c.0 = (c.0 * m + re) / (m + 1.0);
                c.1 = (c.1 * m + w) / (m + 1.0);
                c.2 += 1;
            }
            Some(_) => {}
            None => clusters.push((re, w, 1)),
        }
    }
    if clusters.is_empty() {
        return None;
    }
    // least squares for the residues: one design matrix, na^2 right-hand sides; the columns
    // are the terms e^{sigma t} (P cos wt + Q sin wt) (Q = 0 for a real pole) or their
    // transforms (i w - sigma) / ((i w - sigma)^2 + w_n^2) and w_n / ((i w - sigma)^2 + w_n^2)
    let ncol: usize = clusters.iter().map(|c| if c.1 == 0.0 { 1 } else { 2 }).sum();
    let (phi, y) = match data {
        Residues::Time(h, th) => {
            // column by column: one exponential (and cos, sin) per sample and cluster
            let mut phi = DMatrix::<f64>::zeros(th.len(), ncol);
            let mut q = 0;
            for c in &clusters {
                for (k, &t) in th.iter().enumerate() {
                    let e = (c.0 * t).exp();
                    if c.1 == 0.0 {
                        phi[(k, q)] = e;
                    } else {
                        phi[(k, q)] = e * (c.1 * t).cos();
                        phi[(k, q + 1)] = e * (c.1 * t).sin();
                    }
                }
                q += if c.1 == 0.0 { 1 } else { 2 };
            }
            (phi, DMatrix::from_fn(th.len(), na * na, |k, ij| h[[k, ij / na, ij % na]]))
        }
        Residues::Frequency(fs) => {
            let nw = fs.omega.len();
            let cols: Vec<Vec<Complex64>> = fs
                .omega
                .iter()
                .map(|&w| {
                    let mut row = Vec::with_capacity(ncol);
                    for c in &clusters {
                        let z = Complex64::new(-c.0, w);
                        if c.1 == 0.0 {
                            row.push(1.0 / z);
                        } else {
                            let d = 1.0 / (z * z + c.1 * c.1);
                            row.push(z * d);
                            row.push(c.1 * d);
                        }
                    }
                    row
                })
                .collect();
            let part = |z: Complex64, row: usize| if row < nw { z.re } else { z.im };
            let phi = DMatrix::from_fn(2 * nw, ncol, |row, col| part(cols[row % nw][col] * fs.weight[row % nw], row));
            let y = DMatrix::from_fn(2 * nw, na * na, |row, ij| {
                part(fs.h[[row % nw, ij / na, ij % na]] * fs.weight[row % nw], row)
            });
            (phi, y)
        }
    };
    let coef = super::lstsq::lstsq(&phi, &y, 1e-13)?;
    let mut poles = Vec::new();
    let mut brows: Vec<Vec<f64>> = Vec::new();
    let mut ccols: Vec<Vec<f64>> = Vec::new();
    let mut q = 0;
    for &(re, w, m) in &clusters {
        if w == 0.0 {
            let p = DMatrix::from_fn(na, na, |i, j| coef[(q, i * na + j)]);
            q += 1;
            let sv = p.svd(true, true);
            let (u, vt) = (sv.u?, sv.v_t?);
            let mut order: Vec<usize> = (0..sv.singular_values.len()).collect();
            order.sort_by(|&x, &y| sv.singular_values[y].total_cmp(&sv.singular_values[x]));
            for &k in order.iter().take(m) {
                let sk = sv.singular_values[k].sqrt();
                poles.push(Pole::Real(re));
                brows.push((0..na).map(|j| sk * vt[(k, j)]).collect());
                ccols.push((0..na).map(|i| sk * u[(i, k)]).collect());
            }
        } else {
            let rr = DMatrix::from_fn(na, na, |i, j| Complex64::new(coef[(q, i * na + j)], -coef[(q + 1, i * na + j)]));
            q += 2;
            let sv = rr.svd(true, true);
            let (u, vt) = (sv.u?, sv.v_t?);
            let mut order: Vec<usize> = (0..sv.singular_values.len()).collect();
            order.sort_by(|&x, &y| sv.singular_values[y].total_cmp(&sv.singular_values[x]));
            for &k in order.iter().take(m) {
                let sk = (0.5 * sv.singular_values[k]).sqrt();
                poles.push(Pole::Pair { sigma: re, w });
                // b_j = sk (V^H)_{kj}, c_i = sk U_ik
                brows.push((0..na).map(|j| sk * vt[(k, j)].re).collect());
                brows.push((0..na).map(|j| -sk * vt[(k, j)].im).collect());
                ccols.push((0..na).map(|i| 2.0 * sk * u[(i, k)].re).collect());
                ccols.push((0..na).map(|i| 2.0 * sk * u[(i, k)].im).collect());
            }
        }
    }
    let m = brows.len();
    let bo = Array2::from_shape_fn((m, na), |(i, j)| brows[i][j]);
    let co = Array2::from_shape_fn((na, m), |(i, j)| ccols[j][i]);
    if m == 0 || bo.iter().chain(co.iter()).any(|x| !x.is_finite()) {
        return None;
    }
    Some((Realisation { poles, b: bo, c: co }, reflected))
}

/// Refit C by linear least squares on the samples h (N, na, na) at times th, for the given
/// poles and B: min sum_k ||C e^{A t_k} B - h_k||_F^2, by the normal equations C G = R with
/// G = E E^T (r, r) and R^T = E H^T (r, na), where E (r, N na) holds the columns of e^{A t_k} B
/// and H (na, N na) those of h_k, solved by the truncated SVD. On uniform samples from t = 0
/// (the decimated kernel) G is summed in closed form ([`gram_uniform`]), else as E E^T.
fn refit_c(real: &mut Realisation, h: &Array3<f64>, th: &[f64]) {
    let (r, na) = real.b.dim();
    let e_all = real.state_impulses(th);
    // H: column k na + j is column j of h_k, as in E
    let h_all = faer::Mat::<f64>::from_fn(na, th.len() * na, |i, col| h[[col / na, i, col % na]]);
    let g = match gram_uniform(real, th) {
        Some(g) => g,
        None => {
            let g = &e_all * e_all.transpose();
            DMatrix::from_fn(r, r, |i, j| g[(i, j)])
        }
    };
    let rhs = &e_all * h_all.transpose();
    let rhs = DMatrix::from_fn(r, na, |i, j| rhs[(i, j)]);
    if let Some(ct) = super::lstsq::lstsq(&g, &rhs, 1e-13) {
        for i in 0..na {
            for a in 0..r {
                real.c[[i, a]] = ct[(a, i)];
            }
        }
    }
}

/// e^z - 1 for complex z, accurate for small |z|: (expm1(x) cos y - 2 sin^2(y/2)) + i e^x sin y.
fn expm1_c(z: Complex64) -> Complex64 {
    let (x, y) = (z.re, z.im);
    let h = (0.5 * y).sin();
    Complex64::new(x.exp_m1() * y.cos() - 2.0 * h * h, x.exp() * y.sin())
}

/// G = sum_k e^{A t_k} B (e^{A t_k} B)^T (r, r) in closed form when t_k = k dt, k < N (None
/// otherwise). Row a of e^{A t} B is Re(e^{s_a t} g_a): a real pole's row e^{s t} b (g = b); a
/// pair's rows e^{sigma t} (cos wt b0 + sin wt b1) and e^{sigma t} (-sin wt b0 + cos wt b1)
/// (s = sigma + i w, g = b0 - i b1 and i (b0 - i b1)). With Re x . Re y = Re(x . y + x . y*) / 2
/// and the geometric series S(s) = sum_k e^{s k dt} = (1 - e^{s N dt}) / (1 - e^{s dt})
/// (every pole stable, Re s < 0, so the ratio is not 1):
///
///   G_ab = Re( S(s_a + s_b) g_a . g_b + S(s_a + s_b*) g_a . g_b* ) / 2,
///
/// O(r^2 na) instead of O(r^2 N na) for the sum, and without its N roundings per entry.
fn gram_uniform(real: &Realisation, th: &[f64]) -> Option<DMatrix<f64>> {
    let n = th.len();
    if n < 2 || th[0] != 0.0 {
        return None;
    }
    let dt = th[1];
    if dt.is_nan() || dt <= 0.0 || th.iter().enumerate().any(|(k, &t)| (t - k as f64 * dt).abs() > 1e-9 * dt * n as f64)
    {
        return None;
    }
    let (r, na) = real.b.dim();
    // per state: (s, g)
    let mut rows: Vec<(Complex64, Vec<Complex64>)> = Vec::with_capacity(r);
    let mut k = 0;
    for p in &real.poles {
        match *p {
            Pole::Real(s) => {
                rows.push((Complex64::new(s, 0.0), (0..na).map(|j| Complex64::new(real.b[[k, j]], 0.0)).collect()));
                k += 1;
            }
            Pole::Pair { sigma, w } => {
                let g: Vec<Complex64> = (0..na).map(|j| Complex64::new(real.b[[k, j]], -real.b[[k + 1, j]])).collect();
                let ig: Vec<Complex64> = g.iter().map(|z| Complex64::i() * z).collect();
                rows.push((Complex64::new(sigma, w), g));
                rows.push((Complex64::new(sigma, w), ig));
                k += 2;
            }
        }
    }
    if rows.len() != r {
        return None;
    }
    let series = |s: Complex64| -> Complex64 { expm1_c(s * (n as f64 * dt)) / expm1_c(s * dt) };
    let mut g = DMatrix::<f64>::zeros(r, r);
    for a in 0..r {
        let (sa, ga) = &rows[a];
        for b in a..r {
            let (sb, gb) = &rows[b];
            let (mut dot, mut dotc) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
            for j in 0..na {
                dot += ga[j] * gb[j];
                dotc += ga[j] * gb[j].conj();
            }
            let v = 0.5 * (series(sa + sb) * dot + series(sa + sb.conj()) * dotc).re;
            g[(a, b)] = v;
            g[(b, a)] = v;
        }
    }
    g.iter().all(|x| x.is_finite()).then_some(g)
}

/// The smallest eigenvalue of the Hermitian part of a complex matrix (via its real symmetric
/// embedding [[X, -Y], [Y, X]], whose eigenvalues are those of X + i Y, each twice).
fn min_herm_eig(k: &Array2<Complex64>) -> f64 {
    let n = k.nrows();
    let h = |i: usize, j: usize| 0.5 * (k[[i, j]] + k[[j, i]].conj());
    let m = DMatrix::from_fn(2 * n, 2 * n, |i, j| {
        let (bi, bj) = (i / n, j / n);
        let x = h(i % n, j % n);
        match (bi, bj) {
            (0, 0) | (1, 1) => x.re,
            (0, 1) => -x.im,
            _ => x.im,
        }
    });
    m.symmetric_eigenvalues().iter().copied().fold(f64::INFINITY, f64::min)
}

fn max_sym_eig(b: &DMatrix<f64>) -> f64 {
    let s = (b + b.transpose()) * 0.5;
    s.symmetric_eigenvalues().iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

impl Problem {
    /// Errors of a candidate (scaled coordinates); `full`: K error on every kernel sample
    /// instead of the decimated ones; `passivity`: also the passivity margin.
    fn evaluate(&self, real: &Realisation, full: bool, passivity: bool) -> SharedError {
        let (k, t) = if full { (&self.kfull, &self.tfull) } else { (&self.h, &self.th) };
        let fit = real.impulse(t);
        let k_error = fit.iter().zip(k.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let (mut b_error, mut a_error) = (f64::NAN, f64::NAN);
        if let Some((om, b, a, bn, an)) = &self.freq {
            let (mut be, mut ae) = (0.0_f64, 0.0_f64);
            for (r, &w) in om.iter().enumerate() {
                let tr = real.transfer(w);
                for i in 0..self.na {
                    for j in 0..self.na {
                        let nb = (bn[i] * bn[j]).sqrt().max(f64::MIN_POSITIVE);
                        be = be.max((tr[[i, j]].re - b[[r, i, j]]).abs() / nb);
                        if let Some(a) = a {
                            let nn = (an[i] * an[j]).sqrt().max(f64::MIN_POSITIVE);
                            ae = ae.max((tr[[i, j]].im / w - a[[r, i, j]]).abs() / nn);
                        }
                    }
                }
            }
            b_error = be;
            if a.is_some() {
                a_error = ae;
            }
        }
        let mut motion_error = f64::NAN;
        if let Some(mg) = &self.motion {
            let mut worst = 0.0_f64;
            for (r, &w) in mg.omega.iter().enumerate() {
                let tr = real.transfer(w);
                // E = L (i w dK) R, Frobenius norm
                let dk = DMatrix::from_fn(self.na, self.na, |i, j| {
                    Complex64::new(0.0, w) * (tr[[i, j]] - mg.kref[r][(i, j)]) * mg.right[j]
                });
                let e = &mg.left[r] * dk;
                worst = worst.max(e.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt());
            }
            motion_error = worst;
        }
        let mut min_damping = f64::NAN;
        if passivity {
            let scale = self.damping_scale(real);
            let m = self.passivity_grid.iter().map(|&w| min_herm_eig(&real.transfer(w))).fold(f64::INFINITY, f64::min);
            min_damping = m / scale.max(f64::MIN_POSITIVE);
        }
        SharedError { k_error, b_error, a_error, motion_error, min_damping }
    }

    /// The largest eigenvalue of the damping: of the data's B(w) where given, else of the
    /// model's own Re K^(w) on the passivity grid (what `min_damping` is relative to).
    fn damping_scale(&self, real: &Realisation) -> f64 {
        self.bscale.unwrap_or_else(|| {
            self.passivity_grid
                .iter()
                .map(|&w| {
                    let tr = real.transfer(w);
                    max_sym_eig(&DMatrix::from_fn(self.na, self.na, |i, j| tr[[i, j]].re))
                })
                .fold(0.0, f64::max)
        })
    }

    /// The model with its residues perturbed until it is passive ([`super::passivity`]): on the
    /// passivity grid refined twice and the vector-fitting samples, violations lifted to
    /// 1e-4 of the damping scale, the change weighted like the fit (`fs`, plus the check grid
    /// at the samples' root-mean-square weight). None when the
    /// enforcement does not reach passivity in 30 steps.
    fn make_passive(&self, real: &Realisation, fs: &FreqSamples) -> Option<Realisation> {
        let scale = self.damping_scale(real).max(f64::MIN_POSITIVE);
        let top = self.passivity_grid.last().copied().unwrap_or(0.0);
        let mut grid: Vec<f64> = (1..=2 * self.passivity_grid.len())
            .map(|k| top * k as f64 / (2 * self.passivity_grid.len()) as f64)
            .chain(fs.omega.iter().copied())
            .collect();
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        // the fit's weighted samples, plus the check grid at the samples' mean weight (so that
        // no direction of C is free where the model is checked)
        let mut gram = super::passivity::frequency_gram(real, &fs.omega, &fs.weight);
        let mean = (fs.weight.iter().map(|w| w * w).sum::<f64>() / fs.weight.len().max(1) as f64).sqrt();
        gram += super::passivity::frequency_gram(real, &grid, &vec![mean; grid.len()]);
        let out = super::passivity::enforce(real, &grid, &gram, 1e-4 * scale, 30)?;
        (out.min_eig >= -1e-6 * scale).then_some(out.realisation)
    }

    fn accurate(&self, e: &SharedError, st: &FitSettings) -> bool {
        let ok = |x: f64, tol: f64| x.is_nan() || x <= tol;
        ok(e.k_error, st.tol)
            && ok(e.b_error, st.freq_tol)
            && (!st.check_added_mass || ok(e.a_error, st.freq_tol))
            && self.motion.as_ref().is_none_or(|m| ok(e.motion_error, m.tol))
    }

    fn score(e: &SharedError) -> f64 {
        let z = |x: f64| if x.is_nan() { 0.0 } else { x };
        e.k_error + z(e.b_error) + z(e.motion_error)
    }
}

/// Gramian block equation A_i X + X A_j^T = -R (blocks of size 1 or 2), by the Kronecker form
/// (I kron A_i + A_j kron I) vec(X) = -vec(R) (column-major vec).
fn sylvester_block(ai: &DMatrix<f64>, aj: &DMatrix<f64>, r: &DMatrix<f64>) -> DMatrix<f64> {
    let (p, q) = (ai.nrows(), aj.nrows());
    let mut m = DMatrix::<f64>::zeros(p * q, p * q);
    for col in 0..q {
        for row in 0..p {
            let idx = col * p + row;
            // (A_i X)_{row,col} = sum_k A_i[row,k] X[k,col]
            for k in 0..p {
                m[(idx, col * p + k)] += ai[(row, k)];
            }
            // (X A_j^T)_{row,col} = sum_k X[row,k] A_j[col,k]
            for k in 0..q {
                m[(idx, k * p + row)] += aj[(col, k)];
            }
        }
    }
    let rhs = DVector::from_fn(p * q, |idx, _| -r[(idx % p, idx / p)]);
    let x = m.lu().solve(&rhs).unwrap_or_else(|| DVector::zeros(p * q));
    DMatrix::from_fn(p, q, |i, j| x[j * p + i])
}

/// Controllability Gramian P (A P + P A^T + B B^T = 0, `input` = B) or, with `transpose`, the
/// observability Gramian Q (A^T Q + Q A + C^T C = 0, `input` = C^T) of a block-diagonal A.
fn gramian(real: &Realisation, input: &DMatrix<f64>, transpose: bool) -> DMatrix<f64> {
    let a = real.a();
    let mut starts = Vec::new();
    let mut k = 0;
    for p in &real.poles {
        starts.push((k, p.order()));
        k += p.order();
    }
    let r = real.order();
    let mut out = DMatrix::<f64>::zeros(r, r);
    let blk = |(s, o): (usize, usize)| {
        DMatrix::from_fn(o, o, |i, j| if transpose { a[[s + j, s + i]] } else { a[[s + i, s + j]] })
    };
    for &(si, oi) in &starts {
        for &(sj, oj) in &starts {
            let rr = input.rows(si, oi) * input.rows(sj, oj).transpose();
            let x = sylvester_block(&blk((si, oi)), &blk((sj, oj)), &rr);
            out.view_mut((si, sj), (oi, oj)).copy_from(&x);
        }
    }
    out
}

/// Symmetric square-root factor L with G = L L^T (eigen-decomposition, negative rounding
/// clamped to zero).
fn sqrt_factor(g: &DMatrix<f64>) -> DMatrix<f64> {
    let s = (g + g.transpose()) * 0.5;
    let e = s.symmetric_eigen();
    let mut l = e.eigenvectors.clone();
    for (j, &lam) in e.eigenvalues.iter().enumerate() {
        let f = lam.max(0.0).sqrt();
        l.column_mut(j).scale_mut(f);
    }
    l
}

/// Balanced truncations of a stable modal realisation: a closure giving the order-k model.
fn balanced<'p>(
    real: &Realisation,
    data: Residues<'p>,
) -> Option<impl Fn(usize, f64) -> Option<(Realisation, usize)> + 'p> {
    let r = real.order();
    let b = DMatrix::from_fn(r, real.b.ncols(), |i, j| real.b[[i, j]]);
    let ct = DMatrix::from_fn(r, real.c.nrows(), |i, j| real.c[[j, i]]);
    let lp = sqrt_factor(&gramian(real, &b, false));
    let lq = sqrt_factor(&gramian(real, &ct, true));
    let svd = (lq.transpose() * &lp).svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let s = svd.singular_values;
    // nalgebra's SVD is not sorted: order the singular values
    let mut idx: Vec<usize> = (0..s.len()).collect();
    idx.sort_by(|&x, &y| s[y].total_cmp(&s[x]));
    let am = real.a();
    let a = DMatrix::from_fn(r, r, |i, j| am[[i, j]]);
    Some(move |k: usize, min_decay: f64| {
        let sel: Vec<usize> = idx.iter().copied().take(k).filter(|&i| s[i] > 1e-14 * s[idx[0]]).collect();
        if sel.len() < k {
            return None;
        }
        let t = DMatrix::from_fn(r, k, |i, j| {
            let q = sel[j];
            (0..r).map(|m| lp[(i, m)] * vt[(q, m)]).sum::<f64>() / s[q].sqrt()
        });
        let ti = DMatrix::from_fn(k, r, |i, j| {
            let q = sel[i];
            (0..r).map(|m| u[(m, q)] * lq[(j, m)]).sum::<f64>() / s[q].sqrt()
        });
        let ak = &ti * &a * &t;
        to_modal(&ak, min_decay, data, Some)
    })
}

/// Fit one shared-pole realisation of the kernel `k` (n_t, n, n) at uniform times `t`.
/// `st.max_order` is the largest total order; `st.drop_tol` is not used (every pair is fitted:
/// small pairs cost no extra states when the poles are shared); `st.exclude` DOFs take no part; `st.repair_passivity` is not
/// used (a non-passive accurate model is kept only when no passive one is found within four more
/// ERA orders, and reported).
pub fn fit_shared(
    t: ArrayView1<f64>,
    k: ArrayView3<f64>,
    freq: Option<FrequencyData>,
    motion: Option<Motion>,
    st: &FitSettings,
) -> Result<SharedFit> {
    crate::validate::frequencies("t", t)?;
    crate::validate::finite("kernel", k)?;
    let nt = t.len();
    let n = k.shape()[1];
    if k.shape() != [nt, n, n] {
        return Err(FostError::input("kernel", format!("shape {:?}, expected ({nt}, n, n)", k.shape())));
    }
    if nt < 16 {
        return Err(FostError::input("t", "need at least 16 kernel samples"));
    }
    let dt = (t[nt - 1] - t[0]) / (nt - 1) as f64;
    if (1..nt).any(|r| ((t[r] - t[r - 1]) - dt).abs() > 1e-6 * dt) {
        return Err(FostError::input("t", "the state-space fit needs uniformly spaced kernel samples"));
    }
    if st.max_order == 0 || st.tol.is_nan() || st.tol <= 0.0 {
        return Err(FostError::input("max_order/tol", "must be > 0"));
    }
    if st.hankel_samples < 16 {
        return Err(FostError::input("hankel_samples", "must be >= 16"));
    }
    if let Some(f) = &freq {
        crate::validate::per_frequency("damping", f.damping, f.omega.len(), n)?;
        if let Some(a) = f.excess_added_mass {
            crate::validate::per_frequency("excess_added_mass", a, f.omega.len(), n)?;
        }
    }
    let nn = motion.map_or(n, |m| m.mass.nrows());
    if let Some(m) = &motion {
        crate::validate::square("mass", m.mass, nn)?;
        crate::validate::square("linear_damping", m.damping, nn)?;
        crate::validate::square("stiffness", m.stiffness, nn)?;
        if nn < n {
            return Err(FostError::input("mass", format!("{nn} coordinates for a {n}-DOF kernel")));
        }
        if m.tol.is_nan() || m.tol <= 0.0 {
            return Err(FostError::input("motion_tol", "must be > 0"));
        }
    }
    let peak = |i: usize, j: usize| (0..nt).map(|r| k[[r, i, j]].abs()).fold(0.0, f64::max);
    let dofs: Vec<usize> = (0..n).filter(|&i| !st.exclude.contains(&i) && peak(i, i) > 0.0).collect();
    let na = dofs.len();
    let empty = |hankel_sv: Vec<f64>| SharedFit {
        n,
        realisation: Realisation { poles: vec![], b: Array2::zeros((0, n)), c: Array2::zeros((n, 0)) },
        errors: SharedError {
            k_error: 0.0,
            b_error: f64::NAN,
            a_error: f64::NAN,
            motion_error: f64::NAN,
            min_damping: f64::NAN,
        },
        converged: true,
        reflected: 0,
        era_order: 0,
        method: "era",
        hankel_sv,
        dofs: dofs.clone(),
    };
    if na == 0 {
        return Ok(empty(vec![]));
    }
    let scale: Vec<f64> = dofs.iter().map(|&i| 1.0 / peak(i, i).sqrt()).collect();
    let mut kfull = Array3::<f64>::zeros((nt, na, na));
    for a in 0..na {
        for b in 0..na {
            let (i, j) = (dofs[a], dofs[b]);
            for r in 0..nt {
                kfull[[r, a, b]] = k[[r, i, j]] * scale[a] * scale[b];
            }
        }
    }
    // decimation as in the per-pair fit: above twice the highest data frequency
    let last = (0..nt).rposition(|r| kfull.index_axis(ndarray::Axis(0), r).iter().any(|v| v.abs() > 1e-4)).unwrap_or(0);
    let n_eff = (last + 1).max(16).min(nt);
    let w_hi = freq.map_or(std::f64::consts::PI / dt, |f| f.omega[f.omega.len() - 1]);
    let max_factor = ((std::f64::consts::PI / (2.0 * w_hi)) / dt).floor().max(1.0) as usize;
    let factor = n_eff.div_ceil(st.hankel_samples).clamp(1, max_factor).max(n_eff.div_ceil(1000));
    let idx: Vec<usize> = (0..n_eff).step_by(factor).collect();
    let nh = idx.len();
    let dtd = dt * factor as f64;
    let h = Array3::from_shape_fn((nh, na, na), |(r, a, b)| kfull[[idx[r], a, b]]);
    let th: Vec<f64> = idx.iter().map(|&r| t[r] - t[0]).collect();
    // block Hankel with p block rows and q block columns, p + q = nh
    // about 400 rows (enough for the order, and the SVD stays cheap)
    let p = (st.max_order.div_ceil(na) + 1).max(400_usize.div_ceil(na)).clamp(1, nh / 2);
    let q = nh - p;
    let hk = |shift: usize| {
        faer::Mat::<f64>::from_fn(p * na, q * na, |row, col| h[[row / na + col / na + shift, row % na, col % na]])
    };
    let svd = hk(0)
        .thin_svd()
        .map_err(|_| FostError::numerical("state_space", "the SVD of the block Hankel matrix failed"))?;
    let sv: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let s0 = sv.first().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
    let hankel_sv: Vec<f64> = sv.iter().map(|s| s / s0).collect();
    let rmax = sv.iter().take_while(|&&s| s > 1e-12 * s0).count().min(st.max_order).min(p * na - 1).max(1);
    let (fu, fv) = (svd.U(), svd.V());
    let u = DMatrix::from_fn(p * na, rmax, |i, j| fu[(i, j)]);
    let v = DMatrix::from_fn(q * na, rmax, |i, j| fv[(i, j)]);
    let h1 = hk(1);
    let h1n = DMatrix::from_fn(p * na, q * na, |i, j| h1[(i, j)]);
    let w = u.transpose() * (h1n * &v);

    let t_end = th.last().copied().unwrap_or(dt).max(dt);
    let min_decay = 0.5 / (t[nt - 1] - t[0]).max(t_end);
    let prob = problem(t, &kfull, h, th, &dofs, &scale, freq, motion, dt)?;

    // ERA scan
    let mut best: Option<(Realisation, usize, SharedError, f64)> = None;
    let mut first_accurate: Option<(Realisation, usize, SharedError, usize)> = None;
    let mut chosen: Option<(Realisation, usize, SharedError)> = None;
    // candidates are independent: made a batch of consecutive orders at a time on the thread
    // pool, then taken in order of r as one by one (the same choice; at most a batch's worth of
    // candidates past the one chosen is wasted)
    let candidate = |r: usize| {
        era_candidate(&w, &sv, r, dtd, min_decay, &prob).map(|(mut real, refl)| {
            refit_c(&mut real, &prob.h, &prob.th);
            let e = prob.evaluate(&real, false, false);
            (real, refl, e)
        })
    };
    let batch = rayon::current_num_threads().max(1);
    let mut r0 = 1;
    'scan: while r0 <= rmax {
        let made: Vec<_> = (r0..=(r0 + batch - 1).min(rmax)).into_par_iter().map(|r| (r, candidate(r))).collect();
        r0 += batch;
        for (r, made) in made {
            if first_accurate.as_ref().is_some_and(|f| r > f.3 + 4) {
                break 'scan;
            }
            let Some((real, refl, e)) = made else { continue };
            if prob.accurate(&e, st) {
                let e = prob.evaluate(&real, false, true);
                if e.min_damping >= -1e-3 {
                    chosen = Some((real, refl, e));
                    break 'scan;
                }
                if first_accurate.is_none() {
                    first_accurate = Some((real, refl, e, r));
                }
            } else if best.as_ref().is_none_or(|b| Problem::score(&e) < b.3) {
                best = Some((real, refl, e, Problem::score(&e)));
            }
        }
    }
    let mut converged = chosen.is_some() || first_accurate.is_some();
    let (mut real, mut refl, mut err) = match (chosen, first_accurate, best) {
        (Some(c), _, _) => c,
        (None, Some(f), _) => (f.0, f.1, f.2),
        (None, None, Some(b)) => {
            let e = prob.evaluate(&b.0, false, true);
            (b.0, b.1, e)
        }
        (None, None, None) => return Ok(empty(hankel_sv)),
    };
    let era_order = real.order();
    // balanced truncation to the smallest order that still meets the tolerances
    if converged && real.order() > 1 {
        if let Some(reduce) = balanced(&real, Residues::Time(&prob.h, &prob.th)) {
            let need_passive = err.min_damping >= -1e-3;
            for kk in 1..real.order() {
                let Some((mut red, rr)) = reduce(kk, min_decay) else { continue };
                if red.order() >= real.order() {
                    break;
                }
                refit_c(&mut red, &prob.h, &prob.th);
                let e = prob.evaluate(&red, false, false);
                if prob.accurate(&e, st) {
                    let e = prob.evaluate(&red, false, true);
                    if e.min_damping >= -1e-3 || !need_passive {
                        real = red;
                        refl = rr;
                        err = e;
                        break;
                    }
                }
            }
        }
    }
    let mut era_order = era_order;
    let mut method = "era";
    if !(converged && err.min_damping >= -1e-3) {
        // ERA found no accurate passive model (BEM kernels with fast initial decays): vector
        // fitting of the kernel's transform
        let w_top = prob.freq.as_ref().map_or(std::f64::consts::PI / (4.0 * dt), |f| f.0[f.0.len() - 1]);
        let natural = prob.motion.as_ref().map_or(vec![], |m| m.natural.clone());
        let mut fs = vf_samples(&prob.tfull, &prob.kfull, w_top, &natural, prob.motion.as_ref());
        if let (Some(m), Some(mg)) = (&motion, &prob.motion) {
            // weight each frequency by how much a kernel error there moves the body, so that
            // the fit is tight at the lightly damped resonances (motion_error's tolerance)
            // and no looser than the unit weight elsewhere (the K and B tolerances)
            let sens = motion_sensitivity(m, &dofs, &scale, &fs, mg);
            let ratio = st.tol / m.tol;
            for (w, s) in fs.weight.iter_mut().zip(sens) {
                *w = (ratio * s).max(1.0);
            }
        }
        // poles faster than this are slowed to it: RK4 at the kernel's step stays well inside
        // its stability region (|s dt| <= 1 against 2.78)
        let max_decay = (4.0 * w_top).min(1.0 / dt);
        if let Some((vr, vrefl, ve, vorder)) = vf_search(&prob, &fs, st, min_decay, max_decay) {
            let passive = ve.min_damping >= -1e-3;
            if passive || !converged {
                real = vr;
                refl = vrefl;
                err = ve;
                era_order = vorder;
                converged = true;
                method = "vector_fit";
            }
        }
    }
    let _ = err;
    let errors = prob.evaluate(&real, true, true);
    // back to physical units and all n DOFs: C = S^-1 C_s, B = B_s S^-1
    let r = real.order();
    let mut b = Array2::zeros((r, n));
    let mut c = Array2::zeros((n, r));
    for (a, &i) in dofs.iter().enumerate() {
        for m in 0..r {
            b[[m, i]] = real.b[[m, a]] / scale[a];
            c[[i, m]] = real.c[[a, m]] / scale[a];
        }
    }
    let converged = converged && prob.accurate(&errors, st);
    Ok(SharedFit {
        n,
        realisation: Realisation { poles: real.poles, b, c },
        errors,
        converged,
        reflected: refl,
        era_order,
        method,
        hankel_sv,
        dofs,
    })
}

/// Vector-fitting candidates ([`super::vector_fit`]): common poles of the scaled kernel's
/// transform from 4, 6, 8, 10, 12, 16 and 20 starting pairs (12 relocations each), every pole's
/// residue matrix fitted at full rank by least squares on the transform, then balanced
/// truncation to the smallest order that meets the tolerances (bisection), its residues refitted on the
/// transform. The first accurate passive model (fewest starting pairs) is returned, else the
/// smallest accurate one, with its order before truncation.
fn vf_search(
    prob: &Problem,
    fs: &FreqSamples,
    st: &FitSettings,
    min_decay: f64,
    max_decay: f64,
) -> Option<(Realisation, usize, SharedError, usize)> {
    let na = prob.na;
    let responses: Vec<Vec<Complex64>> = (0..na)
        .flat_map(|a| (a..na).map(move |b| (a, b)))
        .filter(|&(a, b)| prob.kfull.index_axis(ndarray::Axis(2), b).column(a).iter().any(|v| v.abs() > 1e-6))
        .map(|(a, b)| (0..fs.omega.len()).map(|r| fs.h[[r, a, b]]).collect())
        .collect();
    if responses.is_empty() {
        return None;
    }
    let mut fallback: Option<(Realisation, usize, SharedError, usize)> = None;
    for n_pairs in [4, 6, 8, 10, 12, 16, 20] {
        let Some(poles) = super::vector_fit::common_poles(&fs.omega, &fs.weight, &responses, n_pairs, 12, max_decay)
        else {
            continue;
        };
        // each pole at full rank: na copies, which the clustering keeps as one pole of
        // multiplicity na
        let eig: Vec<Complex64> = poles.iter().flat_map(|&p| std::iter::repeat_n(p, na)).collect();
        let Some((full, refl)) = from_poles(&eig, min_decay, Residues::Frequency(fs), Some) else { continue };
        let e = prob.evaluate(&full, true, false);
        if !prob.accurate(&e, st) {
            continue;
        }
        // the smallest accurate truncation, by bisection on the order (the error of a balanced
        // truncation falls with its order, Enns 1984: bounded by twice the discarded Hankel
        // singular values)
        let mut pick = None;
        if let Some(reduce) = balanced(&full, Residues::Frequency(fs)) {
            let try_k = |k: usize| {
                let (red, rr) = reduce(k, min_decay)?;
                let ok = red.order() <= st.max_order && prob.accurate(&prob.evaluate(&red, true, false), st);
                ok.then_some((red, rr))
            };
            let (mut lo, mut hi) = (0, full.order().min(st.max_order + 1));
            // invariant: no model of order <= lo found accurate; hi is accurate or the cap
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                match try_k(mid) {
                    Some(m) => {
                        hi = mid;
                        pick = Some(m);
                    }
                    None => lo = mid,
                }
            }
        }
        let (model, rr) = match pick {
            Some(p) => p,
            None if full.order() <= st.max_order => (full.clone(), refl),
            None => continue,
        };
        let e = prob.evaluate(&model, true, true);
        if e.min_damping >= -1e-3 {
            return Some((model, rr, e, full.order()));
        }
        // accurate but not passive: perturb its residues, kept if still accurate
        if let Some(p) = prob.make_passive(&model, fs) {
            let ep = prob.evaluate(&p, true, true);
            if prob.accurate(&ep, st) && ep.min_damping >= -1e-3 {
                return Some((p, rr, ep, full.order()));
            }
        }
        if fallback.is_none() {
            fallback = Some((model, rr, e, full.order()));
        }
    }
    fallback
}

/// The data of the candidate evaluation (scaled, active DOFs).
#[allow(clippy::too_many_arguments)]
fn problem(
    t: ArrayView1<f64>,
    kfull: &Array3<f64>,
    h: Array3<f64>,
    th: Vec<f64>,
    dofs: &[usize],
    scale: &[f64],
    freq: Option<FrequencyData>,
    motion: Option<Motion>,
    dt: f64,
) -> Result<Problem> {
    let na = dofs.len();
    let tfull: Vec<f64> = t.iter().map(|&x| x - t[0]).collect();
    let w_top = freq.map_or(std::f64::consts::PI / (4.0 * dt), |f| f.omega[f.omega.len() - 1]);
    let passivity_grid: Vec<f64> = (1..=300).map(|k| 1.25 * w_top * k as f64 / 300.0).collect();
    let mut bscale = None;
    let freq_s = freq.map(|f| {
        let nw = f.omega.len();
        let b = Array3::from_shape_fn((nw, na, na), |(r, a, c)| f.damping[[r, dofs[a], dofs[c]]] * scale[a] * scale[c]);
        let am = f
            .excess_added_mass
            .map(|x| Array3::from_shape_fn((nw, na, na), |(r, a, c)| x[[r, dofs[a], dofs[c]]] * scale[a] * scale[c]));
        let bn: Vec<f64> = (0..na).map(|a| (0..nw).map(|r| b[[r, a, a]].abs()).fold(0.0, f64::max)).collect();
        let an: Vec<f64> = (0..na)
            .map(|a| am.as_ref().map_or(1.0, |x| (0..nw).map(|r| x[[r, a, a]].abs()).fold(0.0, f64::max)))
            .collect();
        let bs = (0..nw).map(|r| max_sym_eig(&DMatrix::from_fn(na, na, |i, j| b[[r, i, j]]))).fold(0.0, f64::max);
        bscale = Some(bs);
        (f.omega.to_vec(), b, am, bn, an)
    });
    let motion_grid = match motion {
        None => None,
        Some(m) => Some(motion_grid(&tfull, kfull, dofs, scale, &m, w_top)?),
    };
    Ok(Problem { na, h, th, kfull: kfull.clone(), tfull, freq: freq_s, motion: motion_grid, passivity_grid, bscale })
}

/// Transform of the sampled kernel over its length (scaled DOFs, (na, na)): the trapezoid rule
/// with the Euler-Maclaurin end correction -dt^2/12 (f'(T) - f'(0)), f = K e^{-iwt},
/// f'(0) = K'(0) - i w K(0) (K' by the one-sided second-order difference; f'(T) ~ 0 for a
/// kernel that has decayed), so that it is O(dt^4), not O(dt^2).
pub(super) fn sampled_transform(t: &[f64], kfull: &Array3<f64>, w: f64) -> DMatrix<Complex64> {
    let (nt, na) = (t.len(), kfull.shape()[1]);
    let dt = if nt > 1 { t[1] - t[0] } else { 1.0 };
    let mut kh = DMatrix::<Complex64>::zeros(na, na);
    if nt >= 3 {
        for a in 0..na {
            for b in 0..na {
                let (k0, k1, k2) = (kfull[[0, a, b]], kfull[[1, a, b]], kfull[[2, a, b]]);
                let dk0 = (-3.0 * k0 + 4.0 * k1 - k2) / (2.0 * dt);
                kh[(a, b)] += Complex64::new(dk0, -w * k0) * (dt * dt / 12.0);
            }
        }
    }
    for r in 0..nt {
        let wt = if r == 0 || r == nt - 1 { 0.5 * dt } else { dt };
        let e = Complex64::from_polar(wt, -w * t[r]);
        for a in 0..na {
            for b in 0..na {
                let v = kfull[[r, a, b]];
                if v != 0.0 {
                    kh[(a, b)] += e * v;
                }
            }
        }
    }
    kh
}

/// The vector-fitting grid: 40 log-spaced points from pi / T (T the kernel's length) to
/// w_top / 300, 300 uniform ones up to w_top (the data band), 79 log-spaced ones up to
/// 10 w_top (at most the kernel's Nyquist frequency: the sampled kernel's fast initial decay
/// lives there), and the body's natural frequencies with shoulders; unit row weights.
fn vf_samples(t: &[f64], kfull: &Array3<f64>, w_top: f64, extra: &[f64], known: Option<&MotionGrid>) -> FreqSamples {
    let nt = t.len();
    let dt = if nt > 1 { t[1] - t[0] } else { 1.0 };
    let t_end = t[nt - 1].max(dt);
    let geom = |a: f64, b: f64, n: usize, k: usize| a * (b / a).powf(k as f64 / n as f64);
    let w0 = std::f64::consts::PI / t_end;
    let mut omega: Vec<f64> = Vec::new();
    if w0 < w_top / 300.0 {
        omega.extend((0..40).map(|k| geom(w0, w_top / 300.0, 40, k)));
    }
    omega.extend((1..=300).map(|k| w_top * k as f64 / 300.0));
    let w_max = (10.0 * w_top).min(std::f64::consts::PI / dt);
    if w_max > w_top {
        omega.extend((1..80).map(|k| geom(w_top, w_max, 79, k)));
    }
    // each resonance with shoulders at 0.1 % to 10 % (a lightly damped peak is narrow)
    for &wn in extra.iter().filter(|&&w| w > 0.0 && w < w_max) {
        omega.extend([0.9, 0.97, 0.99, 0.997, 0.999, 1.0, 1.001, 1.003, 1.01, 1.03, 1.1].map(|f| f * wn));
    }
    omega.sort_by(f64::total_cmp);
    let na = kfull.shape()[1];
    let mut h = Array3::<Complex64>::zeros((omega.len(), na, na));
    for (r, &w) in omega.iter().enumerate() {
        // the band and the resonances are on the motion grid already (the same expressions)
        let cached = known.and_then(|mg| mg.index_of(w).map(|k| &mg.kref[k]));
        let fresh;
        let kh = match cached {
            Some(k) => k,
            None => {
                fresh = sampled_transform(t, kfull, w);
                &fresh
            }
        };
        for a in 0..na {
            for b in 0..na {
                h[[r, a, b]] = kh[(a, b)];
            }
        }
    }
    FreqSamples { weight: vec![1.0; omega.len()], omega, h }
}

/// L(w) = W Z(w)^-1 E_hull S^-1 (nn x na), with Z = C - w^2 M + i w D + i w K^ (module docs;
/// physical units, the hull block from the scaled kernel transform `kh` (na, na) at w) and
/// W = diag(sqrt(M_ii)); None where Z is singular.
fn weighted_inverse(
    m: &Motion,
    dofs: &[usize],
    scale: &[f64],
    kh: impl Fn(usize, usize) -> Complex64,
    w: f64,
) -> Option<DMatrix<Complex64>> {
    let nn = m.mass.nrows();
    let mut z = DMatrix::<Complex64>::from_fn(nn, nn, |i, j| {
        Complex64::new(m.stiffness[[i, j]] - w * w * m.mass[[i, j]], w * m.damping[[i, j]])
    });
    for (a, &i) in dofs.iter().enumerate() {
        for (b, &j) in dofs.iter().enumerate() {
            z[(i, j)] += Complex64::new(0.0, w) * kh(a, b) / (scale[a] * scale[b]);
        }
    }
    let zi = z.try_inverse()?;
    Some(DMatrix::from_fn(nn, dofs.len(), |i, a| zi[(i, dofs[a])] * mass_weight(m, i) / scale[a]))
}

/// W_ii = sqrt(M_ii) (the energy weight of coordinate i).
fn mass_weight(m: &Motion, i: usize) -> f64 {
    m.mass[[i, i]].abs().sqrt().max(f64::MIN_POSITIVE)
}

/// The right scaling S^-1 W^-1 of the active DOFs (na).
fn right_scaling(m: &Motion, dofs: &[usize], scale: &[f64]) -> Vec<f64> {
    dofs.iter().enumerate().map(|(a, &i)| 1.0 / (scale[a] * mass_weight(m, i))).collect()
}

/// max_j (S^-1 W^-1)_j w ||L(w)||_F ([`weighted_inverse`]) at one frequency: the bound of
/// motion_error per unit kernel error (module docs); 0 where Z is singular.
fn sensitivity_at(m: &Motion, dofs: &[usize], scale: &[f64], kh: impl Fn(usize, usize) -> Complex64, w: f64) -> f64 {
    let right = right_scaling(m, dofs, scale).into_iter().fold(0.0, f64::max);
    weighted_inverse(m, dofs, scale, kh, w).map_or(0.0, |l| w * l.norm() * right)
}

/// [`sensitivity_at`] at every frequency of `fs` (from the motion grid's L(w) where it has w).
fn motion_sensitivity(m: &Motion, dofs: &[usize], scale: &[f64], fs: &FreqSamples, known: &MotionGrid) -> Vec<f64> {
    let right = known.right.iter().copied().fold(0.0, f64::max);
    fs.omega
        .iter()
        .enumerate()
        .map(|(r, &w)| match known.index_of(w) {
            Some(k) => w * known.left[k].norm() * right,
            None => sensitivity_at(m, dofs, scale, |a, b| fs.h[[r, a, b]], w),
        })
        .collect()
}

impl MotionGrid {
    /// The index of the frequency w on this grid (exactly), if it is there.
    fn index_of(&self, w: f64) -> Option<usize> {
        self.omega.binary_search_by(|x| x.total_cmp(&w)).ok()
    }
}

/// The body's resonances: near each undamped natural frequency w_n of (M, C) (A_inf in M), the
/// peak of [`sensitivity_at`] on a fine scan over [0.8, 1.2] w_n, refined by golden-section
/// search. The kernel's added mass A(w) - A_inf and the damping move the peak off w_n, and a
/// lightly damped peak is far narrower than any fixed grid.
fn resonances(t: &[f64], kfull: &Array3<f64>, dofs: &[usize], scale: &[f64], m: &Motion, natural: &[f64]) -> Vec<f64> {
    let sens = |w: f64| {
        let kh = sampled_transform(t, kfull, w);
        sensitivity_at(m, dofs, scale, |a, b| kh[(a, b)], w)
    };
    let mut out = Vec::new();
    for &wn in natural {
        let grid: Vec<f64> = (0..=80).map(|k| wn * (0.8 + 0.4 * k as f64 / 80.0)).collect();
        let vals: Vec<f64> = grid.iter().map(|&w| sens(w)).collect();
        let Some(k) = (0..vals.len()).max_by(|&a, &b| vals[a].total_cmp(&vals[b])) else { continue };
        let (mut lo, mut hi) = (grid[k.saturating_sub(1)], grid[(k + 1).min(grid.len() - 1)]);
        // golden section: one new interior point per step, the other kept
        let g = 0.5 * (5.0_f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (sens(x1), sens(x2));
        for _ in 0..30 {
            if f1 > f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - g * (hi - lo);
                f1 = sens(x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + g * (hi - lo);
                f2 = sens(x2);
            }
        }
        out.push(0.5 * (lo + hi));
    }
    out
}

/// The motion grid: the data band (300 points up to `w_top`) and the body's resonances below it
/// ([`resonances`], with shoulders); Z^-1 and the sampled kernel's transform at each.
fn motion_grid(
    t: &[f64],
    kfull: &Array3<f64>,
    dofs: &[usize],
    scale: &[f64],
    m: &Motion,
    w_top: f64,
) -> Result<MotionGrid> {
    let nn = m.mass.nrows();
    let mass = DMatrix::from_fn(nn, nn, |i, j| m.mass[[i, j]]);
    let stiff = DMatrix::from_fn(nn, nn, |i, j| m.stiffness[[i, j]]);
    let mut omega: Vec<f64> = (1..=300).map(|k| w_top * k as f64 / 300.0).collect();
    let mut natural = Vec::new();
    if let Some(inv) = mass.clone().try_inverse() {
        for l in (&inv * &stiff).complex_eigenvalues().iter() {
            if l.re > 0.0 && l.im.abs() < 1e-6 * l.re {
                let wn = l.re.sqrt();
                if wn < w_top {
                    natural.push(wn);
                }
            }
        }
    }
    let natural = resonances(t, kfull, dofs, scale, m, &natural);
    // each resonance with shoulders at 0.1 %, 0.3 %, 1 % and 3 %
    for &wn in &natural {
        omega.extend([0.97, 0.99, 0.997, 0.999, 1.0, 1.001, 1.003, 1.01, 1.03].map(|f| f * wn));
    }
    omega.sort_by(f64::total_cmp);
    let mut left = Vec::with_capacity(omega.len());
    let mut kref = Vec::with_capacity(omega.len());
    for &w in &omega {
        let kh = sampled_transform(t, kfull, w);
        let l = weighted_inverse(m, dofs, scale, |a, b| kh[(a, b)], w).ok_or_else(|| {
            FostError::input(
                "motion",
                format!("the impedance is singular at {w:.4} rad/s (free body with no damping?)"),
            )
        })?;
        left.push(l);
        kref.push(kh);
    }
    let right = right_scaling(m, dofs, scale);
    Ok(MotionGrid { omega, natural, left, right, kref, tol: m.tol })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array1;

    /// A known MIMO system: 3 shared modes (a real pole and two complex pairs) driving a 3-DOF
    /// kernel through rank-one residues, so the true order is 5 while every one of the 9 pairs
    /// is non-zero (a per-pair fit would need up to 45 states).
    fn known() -> Realisation {
        let poles = vec![Pole::Real(-0.6), Pole::Pair { sigma: -0.25, w: 0.8 }, Pole::Pair { sigma: -0.4, w: 1.7 }];
        let b =
            ndarray::array![[1.0, 0.4, -0.3], [0.5, -0.8, 0.2], [0.1, 0.3, 0.9], [-0.7, 0.2, 0.5], [0.3, 0.6, -0.4]];
        // symmetric kernel: C = B^T (D-scaled) gives K = B^T e^{At} B, all pairs non-zero
        let c = b.t().to_owned() * 2.0;
        Realisation { poles, b, c }
    }

    /// The closed-form Gram matrix equals the sum of e^{A t_k} B (e^{A t_k} B)^T over the
    /// uniform samples, a slow pole (geometric ratio 1 - 1e-4) included; non-uniform samples
    /// take the sum.
    #[test]
    fn closed_form_gram_equals_the_sum_over_uniform_samples() {
        let mut sys = known();
        sys.poles.push(Pole::Real(-1e-3));
        sys.b.push_row(ndarray::array![0.2, -0.1, 0.7].view()).unwrap();
        let (r, na) = sys.b.dim();
        let th: Vec<f64> = (0..700).map(|k| k as f64 * 0.1).collect();
        let mut sum = DMatrix::<f64>::zeros(r, r);
        let mut e = Array2::zeros((r, na));
        for &t in &th {
            sys.state_impulse(t, &mut e);
            for a in 0..r {
                for b in 0..r {
                    sum[(a, b)] += (0..na).map(|j| e[[a, j]] * e[[b, j]]).sum::<f64>();
                }
            }
        }
        let g = gram_uniform(&sys, &th).expect("uniform samples");
        let rel = (&g - &sum).amax() / sum.amax();
        assert!(rel < 1e-13, "{rel:e}");
        let mut uneven = th.clone();
        uneven[3] += 0.01;
        assert!(gram_uniform(&sys, &uneven).is_none());
    }

    #[test]
    fn recovers_a_known_shared_pole_system_exactly() {
        let sys = known();
        let t = Array1::linspace(0.0, 60.0, 1201);
        let k = sys.impulse(t.as_slice().unwrap());
        let st = FitSettings { tol: 1e-6, max_order: 40, drop_tol: 0.0, ..FitSettings::default() };
        let fit = fit_shared(t.view(), k.view(), None, None, &st).unwrap();
        assert!(fit.converged, "{:?}", fit.errors);
        assert_eq!(fit.realisation.order(), 5, "the true order");
        assert!(fit.realisation.poles.iter().all(|p| p.decay() > 0.0), "stable");
        let kf = fit.realisation.impulse(t.as_slice().unwrap());
        let peak = k.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let err = kf.iter().zip(k.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-8 * peak, "impulse response recovered to {err:e} of {peak}");
        // the poles themselves
        let mut got: Vec<(f64, f64)> = fit
            .realisation
            .poles
            .iter()
            .map(|p| match *p {
                Pole::Real(s) => (s, 0.0),
                Pole::Pair { sigma, w } => (sigma, w),
            })
            .collect();
        got.sort_by(|a, b| a.1.total_cmp(&b.1));
        for (g, want) in got.iter().zip([(-0.6, 0.0), (-0.25, 0.8), (-0.4, 1.7)]) {
            assert!((g.0 - want.0).abs() < 1e-8 && (g.1 - want.1).abs() < 1e-8, "{g:?} vs {want:?}");
        }
        // transfer function of the fit against the known one
        for w in [0.1, 0.8, 2.5] {
            let (a, b) = (fit.realisation.transfer(w), sys.transfer(w));
            let d = a.iter().zip(b.iter()).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max);
            assert!(d < 1e-8 * peak, "{w}: {d:e}");
        }
    }

    #[test]
    fn transfer_and_impulse_agree_with_the_dense_matrices() {
        let sys = known();
        let a = sys.a();
        // K^(w) = C (iwI - A)^-1 B by a dense complex solve
        let w = 0.9;
        let r = sys.order();
        let m = DMatrix::<Complex64>::from_fn(r, r, |i, j| {
            (if i == j { Complex64::new(0.0, w) } else { Complex64::new(0.0, 0.0) }) - a[[i, j]]
        });
        let x = m.try_inverse().unwrap();
        let bb = DMatrix::from_fn(r, 3, |i, j| cnum(sys.b[[i, j]]));
        let cc = DMatrix::from_fn(3, r, |i, j| cnum(sys.c[[i, j]]));
        let want = cc * x * bb;
        let got = sys.transfer(w);
        for i in 0..3 {
            for j in 0..3 {
                assert!((got[[i, j]] - want[(i, j)]).norm() < 1e-13);
            }
        }
        // impulse: the integral of K(t) e^{-iwt} equals K^(w) (fine trapezoid over 80 s)
        let t = Array1::linspace(0.0, 80.0, 80001);
        let k = sys.impulse(t.as_slice().unwrap());
        let dt = t[1] - t[0];
        let mut s = Complex64::new(0.0, 0.0);
        for (r, &tt) in t.iter().enumerate() {
            let f = if r == 0 || r == t.len() - 1 { 0.5 } else { 1.0 };
            s += Complex64::from_polar(f * dt, -w * tt) * k[[r, 0, 1]];
        }
        assert!((s - got[[0, 1]]).norm() < 1e-6, "{s} vs {}", got[[0, 1]]);
        // the frequency response stacks the transfer matrices, row k at omega[k]
        let omega = Array1::from(vec![0.3, w, 2.0]);
        let h = sys.frequency_response(omega.view());
        assert_eq!(h.dim(), (3, 3, 3));
        for (k, &wk) in omega.iter().enumerate() {
            assert_eq!(h.index_axis(ndarray::Axis(0), k), sys.transfer(wk));
        }
    }

    #[test]
    fn balanced_truncation_keeps_the_dominant_part_and_stability() {
        // the known system plus a weak, fast mode: truncation to 5 states drops it
        let mut sys = known();
        sys.poles.push(Pole::Real(-3.0));
        let extra = ndarray::array![[1e-4, 1e-4, 1e-4]];
        sys.b = ndarray::concatenate![ndarray::Axis(0), sys.b, extra];
        let extra_c = ndarray::array![[1e-4], [1e-4], [1e-4]];
        sys.c = ndarray::concatenate![ndarray::Axis(1), sys.c, extra_c];
        let t: Vec<f64> = (0..400).map(|k| k as f64 * 0.1).collect();
        let h = sys.impulse(&t);
        let reduce = balanced(&sys, Residues::Time(&h, &t)).unwrap();
        let (red, _) = reduce(5, 0.0).unwrap();
        assert_eq!(red.order(), 5);
        assert!(red.poles.iter().all(|p| p.decay() > 0.0));
        let (a, b) = (red.impulse(&t), h.clone());
        let d = a.iter().zip(b.iter()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(d < 1e-6, "{d:e}");
    }

    #[test]
    fn order_is_the_true_order_with_frequency_data_and_a_body() {
        // same system, with exact B(w) and a 3-DOF body: motion-weighted error also met
        let sys = known();
        let t = Array1::linspace(0.0, 60.0, 1201);
        let k = sys.impulse(t.as_slice().unwrap());
        let om = Array1::linspace(0.05, 3.0, 120);
        let b = Array3::from_shape_fn((om.len(), 3, 3), |(r, i, j)| sys.transfer(om[r])[[i, j]].re);
        let freq = FrequencyData { omega: om.view(), damping: b.view(), excess_added_mass: None };
        let mass = Array2::from_diag(&Array1::from(vec![2.0, 3.0, 4.0]));
        let stiff = Array2::from_diag(&Array1::from(vec![2.0, 1.0, 6.0]));
        let damp = Array2::from_diag(&Array1::from(vec![0.05, 0.05, 0.05]));
        let motion = Motion { mass: mass.view(), damping: damp.view(), stiffness: stiff.view(), tol: 1e-4 };
        let st = FitSettings { tol: 1e-6, freq_tol: 1e-6, max_order: 40, drop_tol: 0.0, ..FitSettings::default() };
        let fit = fit_shared(t.view(), k.view(), Some(freq), Some(motion), &st).unwrap();
        assert!(fit.converged, "{:?}", fit.errors);
        assert_eq!(fit.realisation.order(), 5);
        assert!(fit.errors.motion_error < 1e-4 && fit.errors.b_error < 1e-6, "{:?}", fit.errors);
    }
}
