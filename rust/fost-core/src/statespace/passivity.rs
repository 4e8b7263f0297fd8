//! Passivity enforcement of a shared-pole realisation by residue perturbation.
//!
//! A radiation kernel is passive when the Hermitian part of its transform,
//! H(w) = (K^(i w) + K^(i w)^H) / 2, is positive semi-definite at every w (for a reciprocal
//! kernel, the damping matrix B(w) >= 0). A fitted model K^(i w) = C X(w), X(w) = (i w I - A)^-1 B,
//! that violates it is repaired by perturbing its residues C (poles and B kept), the smallest
//! weighted least-squares change that lifts the violating eigenvalues (Gustavsen & Semlyen,
//! "Enforcing passivity for admittance matrices approximated by rational functions", IEEE Trans.
//! Power Syst. 16(1), 2001; iterated as in Grivet-Talocia, "Passivity enforcement via
//! perturbation of Hamiltonian matrices", IEEE Trans. Circuits Syst. I 51(9), 2004, sect. V):
//!
//! - The change of the fit, measured as sum_k w_k^2 ||dC X(w_k)||_F^2 = trace(dC G dC^T) with
//!   the weighted Gram matrix G = sum_k w_k^2 Re(X(w_k) X(w_k)^H) on the fit's own frequency
//!   samples and weights (so the change avoids the frequencies that weigh most, e.g. the body's
//!   resonances).
//! - An eigenvalue lambda of H(w) with unit eigenvector u moves, to first order, by
//!   d lambda = Re(u^H dC X(w) u) = sum_{i,m} dC_im Re(conj(u_i) (X(w) u)_m) (Hellmann-Feynman;
//!   H is linear in C). At each local minimum along the check grid of each (ascending)
//!   eigenvalue below the margin `target`, the eigenvalue is constrained to end at least at
//!   the margin, lambda + d lambda >= target (the minima of the violation bands, as in
//!   Grivet-Talocia 2004).
//! - With G = L L^T (L = V S^{1/2} from G's eigen-decomposition) and z_i = L^T dC_i^T (dC_i the
//!   i-th row), the problem is the least-distance program min ||z||^2 subject to A z >= b
//!   (Lawson & Hanson, "Solving Least Squares Problems", 1974, ch. 23), solved through the
//!   non-negative least squares min ||E u - f||, u >= 0, E = [A^T; b^T], f = e_{n+1}: with
//!   r = E u - f, z = -r_{1..n} / r_{n+1} (infeasible when r = 0). The NNLS is the active-set
//!   method of Lawson & Hanson on the normal equations E^T E = A A^T + b b^T, E^T f = b (Bro &
//!   De Jong, J. Chemometrics 11, 1997, "fast NNLS").
//!
//! Since lambda_min is concave in H, the linearised step undershoots; it is repeated on the
//! updated model until no eigenvalue on the grid is negative.

use super::shared::Realisation;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The outcome of [`enforce`].
#[derive(Debug, Clone)]
pub struct Enforced {
    /// The model with perturbed residues C (unchanged when it was passive on the grid).
    pub realisation: Realisation,
    /// Linearised steps taken (0: it was passive).
    pub iterations: usize,
    /// min_w lambda_min(H(w)) on the grid after the last step.
    pub min_eig: f64,
    /// sqrt(trace(dC G dC^T)): the weighted size of the whole change.
    pub change: f64,
}

/// G = sum_k w_k^2 Re(X(w_k) X(w_k)^H) (r, r) on the samples `omega` with weights `weight`.
pub fn frequency_gram(real: &Realisation, omega: &[f64], weight: &[f64]) -> DMatrix<f64> {
    let r = real.order();
    let mut g = DMatrix::<f64>::zeros(r, r);
    for (&w, &wt) in omega.iter().zip(weight) {
        let x = real.resolvent(w);
        let xm = DMatrix::from_fn(r, x.ncols(), |i, j| x[[i, j]]);
        let xx = &xm * xm.adjoint();
        let w2 = wt * wt;
        for i in 0..r {
            for j in 0..r {
                g[(i, j)] += w2 * xx[(i, j)].re;
            }
        }
    }
    g
}

/// min ||z|| subject to A z >= b (module docs: least-distance program by NNLS); None when
/// infeasible or not finite.
fn least_distance(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    let m = a.nrows();
    // z = s z' with s the distance of the worst single constraint, so that ||z'|| ~ 1 and the
    // NNLS residual r_{n+1} = -1 / (1 + ||z'||^2) stays well away from zero
    let s = (0..m).map(|i| b[i].max(0.0) / a.row(i).norm().max(f64::MIN_POSITIVE)).fold(0.0, f64::max);
    if s == 0.0 {
        return Some(DVector::zeros(a.ncols()));
    }
    let a = a * s;
    let mut ete = &a * a.transpose();
    for i in 0..m {
        for j in 0..m {
            ete[(i, j)] += b[i] * b[j];
        }
    }
    let u = nnls_normal(&ete, b)?;
    let den = 1.0 - b.dot(&u); // -r_{n+1}
    if den.is_nan() || den <= 1e-12 {
        return None;
    }
    let z = a.transpose() * u * (s / den);
    z.iter().all(|v| v.is_finite()).then_some(z)
}

/// Lawson-Hanson active-set NNLS on the normal equations: min u^T Q u / 2 - q^T u, u >= 0
/// (Q = E^T E, q = E^T f).
fn nnls_normal(q: &DMatrix<f64>, qv: &DVector<f64>) -> Option<DVector<f64>> {
    let m = q.nrows();
    let tol = 1e-12 * q.diagonal().iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE) * (m as f64);
    let mut x = DVector::<f64>::zeros(m);
    let mut passive = vec![false; m];
    let solve = |p: &[usize]| -> Option<DVector<f64>> {
        let sub = DMatrix::from_fn(p.len(), p.len(), |i, j| q[(p[i], p[j])]);
        let rhs = DVector::from_fn(p.len(), |i, _| qv[p[i]]);
        sub.clone().cholesky().map(|c| c.solve(&rhs)).or_else(|| sub.svd(true, true).solve(&rhs, 1e-14).ok())
    };
    for _ in 0..(3 * m + 10) {
        let w = qv - q * &x;
        let Some(j) = (0..m).filter(|&j| !passive[j] && w[j] > tol).max_by(|&a, &b| w[a].total_cmp(&w[b])) else {
            return Some(x);
        };
        passive[j] = true;
        loop {
            let p: Vec<usize> = (0..m).filter(|&i| passive[i]).collect();
            let sp = solve(&p)?;
            if sp.iter().all(|&v| v > 0.0) {
                for (k, &i) in p.iter().enumerate() {
                    x[i] = sp[k];
                }
                break;
            }
            // step towards s until the first passive variable reaches zero
            let mut alpha = f64::INFINITY;
            for (k, &i) in p.iter().enumerate() {
                if sp[k] <= 0.0 {
                    alpha = alpha.min(x[i] / (x[i] - sp[k]));
                }
            }
            for (k, &i) in p.iter().enumerate() {
                x[i] += alpha * (sp[k] - x[i]);
                if x[i] <= 1e-15 * sp.amax().max(f64::MIN_POSITIVE) {
                    x[i] = 0.0;
                    passive[i] = false;
                }
            }
            if !passive.iter().any(|&v| v) {
                break;
            }
        }
    }
    Some(x)
}

/// The eigenpairs of H(w) = (K^ + K^^H) / 2 for K^ = C X.
fn herm_eigen(c: &DMatrix<f64>, x: &DMatrix<Complex64>) -> (Vec<f64>, DMatrix<Complex64>) {
    let cc = c.map(|v| Complex64::new(v, 0.0));
    let k = &cc * x;
    let h = (&k + k.adjoint()) * Complex64::new(0.5, 0.0);
    let e = h.symmetric_eigen();
    (e.eigenvalues.iter().copied().collect(), e.eigenvectors)
}

/// Perturb the residues C of `real` until the Hermitian part of its transform has no negative
/// eigenvalue on `grid` (module docs), each step lifting the violations to `target` (> 0) with
/// the least change in the norm of `gram` ([`frequency_gram`]). At most `max_iter` steps; the
/// result says how far it got (`min_eig`). None when a step is not finite.
pub fn enforce(
    real: &Realisation,
    grid: &[f64],
    gram: &DMatrix<f64>,
    target: f64,
    max_iter: usize,
) -> Option<Enforced> {
    let (r, na) = real.b.dim();
    let xs: Vec<DMatrix<Complex64>> = grid
        .iter()
        .map(|&w| {
            let x = real.resolvent(w);
            DMatrix::from_fn(r, na, |i, j| x[[i, j]])
        })
        .collect();
    let c0 = DMatrix::from_fn(na, r, |i, j| real.c[[i, j]]);
    let mut c = c0.clone();
    // L^-1 = S^{-1/2} V^T and L^-T = V S^{-1/2} for G = V S V^T (tiny S clamped: directions the
    // weights do not see are the cheapest to change, but stay bounded)
    let sym = (gram + gram.transpose()) * 0.5;
    let eg = sym.symmetric_eigen();
    let smax = eg.eigenvalues.iter().copied().fold(0.0, f64::max);
    if smax.is_nan() || smax <= 0.0 {
        return None;
    }
    let isq = DVector::from_iterator(r, eg.eigenvalues.iter().map(|&s| 1.0 / s.max(1e-12 * smax).sqrt()));
    let linv = DMatrix::from_fn(r, r, |i, j| isq[i] * eg.eigenvectors[(j, i)]);
    let linv_t = linv.transpose();
    let min_of = |c: &DMatrix<f64>| {
        xs.iter().map(|x| herm_eigen(c, x).0.into_iter().fold(f64::INFINITY, f64::min)).fold(f64::INFINITY, f64::min)
    };
    let mut min_eig = min_of(&c);
    let mut iterations = 0;
    while min_eig < 0.0 && iterations < max_iter {
        iterations += 1;
        // constraint rows a (na r, in z) and right-hand sides: a . z >= target - lambda
        let mut rows: Vec<DVector<f64>> = Vec::new();
        let mut rhs: Vec<f64> = Vec::new();
        let eig: Vec<(Vec<f64>, DMatrix<Complex64>)> = xs.iter().map(|x| herm_eigen(&c, x)).collect();
        for (k, x) in xs.iter().enumerate() {
            let (lam, u) = &eig[k];
            for (q, &l) in lam.iter().enumerate() {
                // the local minima along w of each (ascending) eigenvalue below the margin
                let lower = |kk: usize| eig[kk].0[q] < l;
                if l >= target || (k > 0 && lower(k - 1)) || (k + 1 < xs.len() && lower(k + 1)) {
                    continue;
                }
                let uq = u.column(q);
                let y = x * uq; // X u (r)
                let (lre, lim) = (&linv * y.map(|z| z.re), &linv * y.map(|z| z.im));
                // a_i = L^-1 g_i, g_i = Re(u_i) Re(y) + Im(u_i) Im(y)
                let mut a = DVector::<f64>::zeros(na * r);
                for i in 0..na {
                    let (ur, ui) = (uq[i].re, uq[i].im);
                    for m in 0..r {
                        a[i * r + m] = ur * lre[m] + ui * lim[m];
                    }
                }
                rows.push(a);
                rhs.push(target - l);
            }
        }
        if rows.is_empty() {
            break;
        }
        let am = DMatrix::from_fn(rows.len(), na * r, |p, col| rows[p][col]);
        let z = least_distance(&am, &DVector::from_vec(rhs))?;
        for i in 0..na {
            let zi = DVector::from_fn(r, |m, _| z[i * r + m]);
            let dci = &linv_t * zi;
            for m in 0..r {
                c[(i, m)] += dci[m];
            }
        }
        if c.iter().any(|v| !v.is_finite()) {
            return None;
        }
        min_eig = min_of(&c);
    }
    let dc = &c - &c0;
    let change = (0..na)
        .map(|i| {
            let row = dc.row(i).transpose();
            (row.transpose() * gram * &row)[(0, 0)]
        })
        .sum::<f64>()
        .max(0.0)
        .sqrt();
    let mut out = real.clone();
    for i in 0..na {
        for m in 0..r {
            out.c[[i, m]] = c[(i, m)];
        }
    }
    Some(Enforced { realisation: out, iterations, min_eig, change })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statespace::shared::Pole;

    /// A passive 2-DOF model: real poles with positive semi-definite residues
    /// (K^ = sum_k R_k / (i w - s_k), Re K^ = sum_k R_k (-s_k) / (w^2 + s_k^2) >= 0) and a
    /// lightly damped pair; C = B^T (D-weighted) per block.
    fn passive() -> Realisation {
        let poles = vec![Pole::Real(-0.3), Pole::Real(-1.0), Pole::Real(-2.5), Pole::Real(-0.8)];
        let b = ndarray::array![[1.0, 0.4], [0.3, -0.9], [0.6, 0.6], [-0.2, 0.5]];
        let c = b.t().to_owned();
        Realisation { poles, b, c }
    }

    fn grid() -> Vec<f64> {
        (0..=400).map(|k| 0.01 * k as f64).collect()
    }

    fn min_eig(real: &Realisation, grid: &[f64]) -> f64 {
        let (r, na) = real.b.dim();
        let c = DMatrix::from_fn(na, r, |i, j| real.c[[i, j]]);
        grid.iter()
            .map(|&w| {
                let x = real.resolvent(w);
                let x = DMatrix::from_fn(r, na, |i, j| x[[i, j]]);
                herm_eigen(&c, &x).0.into_iter().fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_passive_model_is_left_unchanged() {
        let real = passive();
        let g = grid();
        assert!(min_eig(&real, &g) >= 0.0);
        let gram = frequency_gram(&real, &g, &vec![1.0; g.len()]);
        let out = enforce(&real, &g, &gram, 1e-6, 20).unwrap();
        assert_eq!(out.iterations, 0);
        assert_eq!(out.change, 0.0);
        assert_eq!(out.realisation, real);
    }

    #[test]
    fn a_planted_residue_error_is_removed_with_a_change_of_its_size() {
        // the passive model with the residue of its fast pole (s = -2.5) on DOF 1 lowered: the
        // damping of DOF 1 turns negative above about 1 rad/s
        let truth = passive();
        let g = grid();
        let mut bad = truth.clone();
        bad.c[[0, 2]] -= 1.5;
        let before = min_eig(&bad, &g);
        assert!(before < -0.01, "planted violation {before}");
        let gram = frequency_gram(&bad, &g, &vec![1.0; g.len()]);
        let planted = {
            let d = DVector::from_fn(4, |m, _| truth.c[[0, m]] - bad.c[[0, m]]);
            (d.transpose() * &gram * &d)[(0, 0)].sqrt()
        };
        let out = enforce(&bad, &g, &gram, 1e-6, 30).unwrap();
        eprintln!("{} steps, change {:e}, planted {planted:e}, min {:e}", out.iterations, out.change, out.min_eig);
        assert!(out.iterations >= 1);
        // passive on the grid (no eigenvalue below zero beyond rounding)
        let after = min_eig(&out.realisation, &g);
        assert!(after >= -1e-12, "after {after}, {} steps", out.iterations);
        assert!((after - out.min_eig).abs() < 1e-12);
        // the truth is a passive model at the planted distance, so the least change is no
        // larger (and it must be a real fraction of it: the violation is not free to remove)
        assert!(out.change <= planted * (1.0 + 1e-6), "change {} vs planted {planted}", out.change);
        assert!(out.change >= 0.2 * planted, "change {} vs planted {planted}", out.change);
        // poles and B are kept; C changed only within the planted size
        assert_eq!(out.realisation.poles, bad.poles);
        assert_eq!(out.realisation.b, bad.b);
    }
}
