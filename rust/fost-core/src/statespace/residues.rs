//! Mode amplitudes for given poles by linear least squares on the kernel samples:
//! K(t_k) ~ sum_m amplitude_m phi_m(t_k), phi = e^{s t} (real pole) or e^{sigma t} cos(w t),
//! e^{sigma t} sin(w t) (complex pair). Solved by SVD (nalgebra), so nearly dependent modes
//! do not blow up.

use super::modal::Mode;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Modes with amplitudes fitted to (t, k) for the given stable poles (one entry per real pole
/// or per complex pair, with Im > 0).
pub fn fit_amplitudes(t: &[f64], k: &[f64], poles: &[Complex64]) -> Vec<Mode> {
    let cols: usize = poles.iter().map(|p| if p.im > 0.0 { 2 } else { 1 }).sum();
    if cols == 0 {
        return Vec::new();
    }
    let mut m = DMatrix::<f64>::zeros(t.len(), cols);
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
    let rhs = DVector::from_column_slice(k);
    let svd = m.svd(true, true);
    let eps = 1e-12 * svd.singular_values.max();
    let x = match svd.solve(&rhs, eps) {
        Ok(x) => x,
        Err(_) => return Vec::new(),
    };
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
