//! Mode amplitudes for given poles by linear least squares on the kernel samples:
//! K(t_k) ~ sum_m amplitude_m phi_m(t_k), phi = e^{s t} (real pole) or e^{sigma t} cos(w t),
//! e^{sigma t} sin(w t) (complex pair). Solved by the truncated SVD (`statespace/lstsq.rs`), so
//! nearly dependent modes do not blow up.

use super::modal::Mode;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// K^(w) of each basis function (same column order as the amplitudes): the row of the linear
/// map from amplitudes to the fit's transform at w.
pub fn transfer_row(poles: &[Complex64], w: f64) -> Vec<Complex64> {
    let mut row = Vec::new();
    for p in poles {
        if p.im > 0.0 {
            row.push(Mode::Pair { sigma: p.re, w: p.im, p: 1.0, q: 0.0 }.transfer(w));
            row.push(Mode::Pair { sigma: p.re, w: p.im, p: 0.0, q: 1.0 }.transfer(w));
        } else {
            row.push(Mode::Real { s: p.re, r: 1.0 }.transfer(w));
        }
    }
    row
}

/// Re K^(w) of each basis function: the row of the linear map from amplitudes to the damping
/// of the fit at w.
pub fn damping_row(poles: &[Complex64], w: f64) -> Vec<f64> {
    transfer_row(poles, w).iter().map(|c| c.re).collect()
}

/// Modes with amplitudes fitted to (t, k) for the given stable poles (one entry per real pole
/// or per complex pair, with Im > 0), with extra weighted rows (row, target) appended to the
/// least-squares system (soft linear constraints: the fit's damping, its transform at anchors).
pub fn fit_amplitudes_with(t: &[f64], k: &[f64], poles: &[Complex64], extra: &[(Vec<f64>, f64)]) -> Vec<Mode> {
    let cols: usize = poles.iter().map(|p| if p.im > 0.0 { 2 } else { 1 }).sum();
    if cols == 0 {
        return Vec::new();
    }
    let mut m = DMatrix::<f64>::zeros(t.len() + extra.len(), cols);
    for (r, &tt) in t.iter().enumerate() {
        let mut c = 0;
        for p in poles {
            let e = (p.re * tt).exp();
            if p.im > 0.0 {
                m[(r, c)] = e * (p.im * tt).cos();
                m[(r, c + 1)] = e * (p.im * tt).sin();
                c += 2;
            } else {
                m[(r, c)] = e;
                c += 1;
            }
        }
    }
    let mut rhs = DVector::<f64>::zeros(t.len() + extra.len());
    rhs.rows_mut(0, t.len()).copy_from_slice(k);
    for (e, (row, target)) in extra.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            m[(t.len() + e, c)] = *v;
        }
        rhs[t.len() + e] = *target;
    }
    let Some(x) = super::lstsq::lstsq(&m, &rhs, 1e-12) else { return Vec::new() };
    let mut modes = Vec::with_capacity(poles.len());
    let mut c = 0;
    for p in poles {
        if p.im > 0.0 {
            modes.push(Mode::Pair { sigma: p.re, w: p.im, p: x[c], q: x[c + 1] });
            c += 2;
        } else {
            modes.push(Mode::Real { s: p.re, r: x[c] });
            c += 1;
        }
    }
    modes
}
