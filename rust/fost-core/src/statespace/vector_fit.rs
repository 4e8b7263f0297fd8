//! Common poles of a matrix of frequency responses by relaxed vector fitting.
//!
//! Vector fitting (Gustavsen & Semlyen, IEEE Trans. Power Delivery 14(3), 1999) fits
//! f_p(s) ~ sum_m r_pm / (s - a_m) for every response p with *one* set of poles a_m. Each
//! iteration solves the linear least-squares problem
//!
//! sigma(s) f_p(s) ~ sum_m c_pm phi_m(s),   sigma(s) = sum_m c~_m phi_m(s) + d~,          (VF1)
//!
//! for all p at once, and relocates the poles to the zeros of sigma, the eigenvalues of
//! A - b c~^T / d~ (A, b: the real realisation of the basis phi_m). The relaxed form (Gustavsen,
//! IEEE Trans. Power Delivery 21(3), 2006) leaves d~ free and adds the normalisation
//! Re sum_k sigma(s_k) = K (K frequencies), which keeps the iteration from the trivial solution
//! and converges from poor starting poles. The unknowns c_pm of each response are eliminated by
//! a QR factorisation of that response's block (Deschrijver, Mrozowski, Dhaene & De Zutter,
//! IEEE Microw. Wireless Compon. Lett. 18(6), 2008, "fast VF"), so the cost is linear in the
//! number of responses. Complex poles come in conjugate pairs; their basis functions are the
//! real combinations phi' = 1/(s - a) + 1/(s - a*), phi'' = i/(s - a) - i/(s - a*), realised by
//! the block A = [[Re a, Im a], [-Im a, Re a]], b = [2, 0]^T (Gustavsen & Semlyen 1999, app.).
//! Poles that land in the right half-plane are reflected (a -> -a*), which keeps the model
//! stable by construction.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A pole of the fitted set: `im > 0` stands for the pair (a, a*), `im == 0` for a real pole.
pub type Pole = Complex64;

/// The real basis phi_m(i w) of (VF1) for the poles (number of columns: 2 per pair, 1 per real).
pub fn basis(poles: &[Pole], w: f64) -> Vec<Complex64> {
    let s = Complex64::new(0.0, w);
    let mut out = Vec::with_capacity(2 * poles.len());
    for &a in poles {
        if a.im > 0.0 {
            let (g, h) = (1.0 / (s - a), 1.0 / (s - a.conj()));
            out.push(g + h);
            out.push(Complex64::i() * (g - h));
        } else {
            out.push(1.0 / (s - a.re));
        }
    }
    out
}

/// Starting poles: `n_pairs` lightly damped pairs, log-spaced over [w_lo, w_hi] (Gustavsen &
/// Semlyen 1999, sect. 4: Re a = -Im a / 100).
pub fn starting_poles(n_pairs: usize, w_lo: f64, w_hi: f64) -> Vec<Pole> {
    let n = n_pairs.max(1);
    (0..n)
        .map(|k| {
            let f = if n == 1 { 0.5 } else { k as f64 / (n - 1) as f64 };
            let w = w_lo * (w_hi / w_lo).powf(f);
            Complex64::new(-w / 100.0, w)
        })
        .collect()
}

/// One relaxed VF pole relocation for the responses `f` (each a vector over `omega`), with
/// row weights `weight`; poles decaying faster than `max_decay` are slowed to it (so that the
/// model stays integrable at the run's step). Returns None when the least-squares problem is
/// degenerate.
pub fn relocate(
    poles: &[Pole],
    omega: &[f64],
    weight: &[f64],
    f: &[Vec<Complex64>],
    max_decay: f64,
) -> Option<Vec<Pole>> {
    let nw = omega.len();
    let phi: Vec<Vec<Complex64>> = omega.iter().map(|&w| basis(poles, w)).collect();
    let nb = phi.first()?.len();
    let ns = nb + 1; // sigma's unknowns: c~ and d~
    let mut rows: Vec<DMatrix<f64>> = Vec::with_capacity(f.len());
    let mut norm2 = 0.0;
    for fp in f {
        // [Phi, -f Phi, -f] w, real and imaginary parts stacked (2 nw x (nb + ns))
        let m = DMatrix::from_fn(2 * nw, nb + ns, |row, col| {
            let k = row % nw;
            let z = if col < nb {
                phi[k][col]
            } else if col < nb + nb {
                -fp[k] * phi[k][col - nb]
            } else {
                -fp[k]
            } * weight[k];
            if row < nw {
                z.re
            } else {
                z.im
            }
        });
        norm2 += fp.iter().zip(weight).map(|(z, w)| (z * w).norm_sqr()).sum::<f64>();
        let r = m.qr().r();
        rows.push(r.view((nb, nb), (ns, ns)).into_owned());
    }
    // relaxation: Re sum_k sigma(s_k) = nw, scaled like the data rows
    let scale = norm2.sqrt() / nw as f64;
    let nrow = rows.len() * ns + 1;
    let mut a = DMatrix::<f64>::zeros(nrow, ns);
    for (p, r) in rows.iter().enumerate() {
        a.view_mut((p * ns, 0), (ns, ns)).copy_from(r);
    }
    for col in 0..nb {
        a[(nrow - 1, col)] = scale * phi.iter().map(|p| p[col].re).sum::<f64>();
    }
    a[(nrow - 1, nb)] = scale * nw as f64;
    let mut rhs = DVector::<f64>::zeros(nrow);
    rhs[nrow - 1] = scale * nw as f64;
    let x = super::lstsq::lstsq(&a, &rhs, 1e-14)?;
    let mut d = x[nb];
    if d.abs() < 1e-8 {
        d = if d < 0.0 { -1e-8 } else { 1e-8 };
    }
    // zeros of sigma: eig(A - b c~^T / d~)
    let mut am = DMatrix::<f64>::zeros(nb, nb);
    let mut bv = vec![0.0; nb];
    let mut k = 0;
    for &p in poles {
        if p.im > 0.0 {
            am[(k, k)] = p.re;
            am[(k + 1, k + 1)] = p.re;
            am[(k, k + 1)] = p.im;
            am[(k + 1, k)] = -p.im;
            bv[k] = 2.0;
            k += 2;
        } else {
            am[(k, k)] = p.re;
            bv[k] = 1.0;
            k += 1;
        }
    }
    for i in 0..nb {
        for j in 0..nb {
            am[(i, j)] -= bv[i] * x[j] / d;
        }
    }
    if am.iter().any(|v| !v.is_finite()) {
        return None;
    }
    // faer's eigenvalues (nalgebra's complex Schur has no iteration limit and can loop)
    let fa = faer::Mat::<f64>::from_fn(nb, nb, |i, j| am[(i, j)]);
    let eig: Vec<Complex64> = fa.eigenvalues().ok()?;
    let mut out = Vec::new();
    for z in &eig {
        let tiny = 1e-10 * z.norm().max(1e-300);
        if z.im < -tiny {
            continue; // listed with its conjugate
        }
        let mut re = -z.re.abs(); // reflection into the left half-plane
        re = re.max(-max_decay);
        if re == 0.0 {
            re = -1e-6 * z.norm().max(1e-6);
        }
        out.push(Complex64::new(re, if z.im > tiny { z.im } else { 0.0 }));
    }
    Some(out)
}

/// Common poles of the responses `f` after `iters` relocations from [`starting_poles`].
pub fn common_poles(
    omega: &[f64],
    weight: &[f64],
    f: &[Vec<Complex64>],
    n_pairs: usize,
    iters: usize,
    max_decay: f64,
) -> Option<Vec<Pole>> {
    let w_lo = omega.iter().copied().filter(|&w| w > 0.0).fold(f64::INFINITY, f64::min);
    let w_hi = omega.iter().copied().fold(0.0, f64::max);
    if !(w_lo.is_finite() && w_hi > w_lo) {
        return None;
    }
    let mut poles = starting_poles(n_pairs, w_lo, w_hi);
    for _ in 0..iters {
        poles = relocate(&poles, omega, weight, f, max_decay)?;
    }
    Some(poles)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Responses with known poles: VF finds them from lightly damped starting pairs.
    #[test]
    fn recovers_the_poles_of_a_known_rational_matrix() {
        let truth = [Complex64::new(-0.6, 0.0), Complex64::new(-0.25, 0.8), Complex64::new(-0.4, 1.7)];
        let res = [[1.0, 0.3, -0.2], [0.5, -0.7, 0.9]];
        let omega: Vec<f64> = (1..=200).map(|k| 0.02 * k as f64).collect();
        let f: Vec<Vec<Complex64>> = res
            .iter()
            .map(|r| {
                omega
                    .iter()
                    .map(|&w| {
                        let s = Complex64::new(0.0, w);
                        let mut v = r[0] / (s - truth[0]);
                        for (q, a) in truth.iter().enumerate().skip(1) {
                            let c = Complex64::new(r[q], 0.5 * r[q]);
                            v += c / (s - a) + c.conj() / (s - a.conj());
                        }
                        v
                    })
                    .collect()
            })
            .collect();
        let wt = vec![1.0; omega.len()];
        // three starting pairs: one must split into the real pole and a spurious pole
        // whose residue vanishes, so compare the poles near the true ones
        let poles = common_poles(&omega, &wt, &f, 3, 12, 1e3).expect("fit");
        for a in &truth {
            let best = poles.iter().map(|p| (p - a).norm()).fold(f64::INFINITY, f64::min);
            assert!(best < 1e-8, "pole {a} not found in {poles:?}");
        }
    }

    #[test]
    fn poles_stay_stable_and_within_the_decay_cap() {
        // a response with an unstable pole: VF reflects it
        let omega: Vec<f64> = (1..=100).map(|k| 0.05 * k as f64).collect();
        let f = vec![omega.iter().map(|&w| 1.0 / (Complex64::new(0.0, w) - Complex64::new(0.3, 1.0))).collect()];
        let poles = common_poles(&omega, &vec![1.0; 100], &f, 2, 8, 2.0).expect("fit");
        assert!(poles.iter().all(|p| p.re < 0.0 && p.re >= -2.0), "{poles:?}");
    }
}
