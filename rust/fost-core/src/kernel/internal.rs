//! Kernels of internal liquid (sloshing tanks): added mass without damping, with poles.
//!
//! Seed thesis eq. 2.53: the internal liquid's retardation function from its added mass alone,
//!     k(t) = -(1/pi) int_0^inf w (a(w) - a_inf) sin(w t) dw,
//! with the load F(t) = -a_inf x''(t) - int_{-inf}^{inf} k(tau) x'(t - tau) dtau (two-sided:
//! the liquid responds at once to the whole periodic motion; valid for periodic steady states).
//!
//! Parity (derived here; the thesis's eq. 2.52 states k(-t) = k(t), which does not hold): for
//! x = Re[X e^{i w t}] the convolution gives F^ = -i w K^(w) X with K^(w) = int k e^{-i w tau}.
//! No damping means the load is in phase with the acceleration, -i w K^ = w^2 (a - a_inf), so
//! K^(w) = i w (a(w) - a_inf) is purely imaginary and odd in w, hence k is real and ODD:
//! k(-t) = -k(t). (An even k would give a real K^, i.e. a force in phase with the velocity: a
//! damping, which an undamped liquid does not have.) Inverting the sine transform gives eq. 2.53.
//!
//! Poles: a(w) = a_inf + sum_n m_n w_n^2 / (w_n^2 - w^2) + r(w), the sloshing modes (Abramson,
//! NASA SP-106, 1966, ch. 2; Faltinsen & Timokha, Sloshing, 2009, ch. 5) with r smooth. The
//! pole terms have closed-form transforms (Gradshteyn & Ryzhik 3.723.5,
//! PV int_0^inf x sin(a x)/(x^2 - b^2) dx = (pi/2) cos(a b), a > 0):
//!     k_n(t) = (1/2) m_n w_n^2 cos(w_n t) sgn(t),
//! and only the smooth remainder r is integrated numerically (Filon, as in [`super::retardation()`],
//! with the w^-2 tail), so no frequency step has to resolve the resonance. m_n are fitted by
//! least squares to the tabulated a(w) near each pole when not given (see the private `decompose`).

use super::quadrature::{self, Interpolation, NC};
use super::tails::PowerTail;
use crate::error::{FostError, Result};
use crate::validate;
use nalgebra::{DMatrix, DVector};
use ndarray::{s, Array1, Array2, Array3, ArrayView1, ArrayView2, ArrayView3};

/// Internal kernel and the decomposition it used.
#[derive(Debug, Clone)]
pub struct InternalKernel {
    /// k(t) (n_t, n, n), odd in t.
    pub values: Array3<f64>,
    /// a_inf (n, n), given or fitted.
    pub added_mass_inf: Array2<f64>,
    /// Pole masses m_n (n_poles, n, n), given or fitted.
    pub pole_masses: Array3<f64>,
    /// max_w |r(w)| per pair: what was left for the numerical integral.
    pub remainder: Array2<f64>,
}

/// Pole frequencies where a diagonal entry of a(w) jumps from large positive to large negative
/// between consecutive frequencies (a sloshing resonance), located where 1/(a - a_ref), linear
/// in w^2 near the pole, crosses zero. `a_ref` is the median of the entry.
pub fn detect_poles(omega: ArrayView1<f64>, a: ArrayView3<f64>) -> Vec<f64> {
    let (nw, n) = (a.shape()[0], a.shape()[1]);
    let mut poles: Vec<f64> = Vec::new();
    if nw < 3 || omega.len() != nw || a.shape()[2] != n {
        return poles;
    }
    for i in 0..n {
        let col: Vec<f64> = (0..nw).map(|k| a[[k, i, i]]).collect();
        let mut sorted = col.clone();
        sorted.sort_by(|x, y| x.total_cmp(y));
        let med = sorted[nw / 2];
        let mut dev: Vec<f64> = col.iter().map(|v| (v - med).abs()).collect();
        dev.sort_by(|x, y| x.total_cmp(y));
        let mad = dev[nw / 2].max(1e-300);
        for k in 0..nw.saturating_sub(1) {
            let (u, v) = (col[k] - med, col[k + 1] - med);
            if u > 3.0 * mad && v < -3.0 * mad {
                let (x0, x1) = (omega[k] * omega[k], omega[k + 1] * omega[k + 1]);
                let (y0, y1) = (1.0 / u, 1.0 / v);
                let x = x0 - y0 * (x1 - x0) / (y1 - y0);
                let w = x.max(x0).min(x1).sqrt();
                if !poles.iter().any(|p| (p - w).abs() < 1e-6 * w) {
                    poles.push(w);
                }
            }
        }
    }
    poles.sort_by(|x, y| x.total_cmp(y));
    poles
}

fn pole_term(wn: f64, w: f64) -> f64 {
    wn * wn / (wn * wn - w * w)
}

fn w_of(omega: ArrayView1<f64>) -> Vec<f64> {
    omega.to_vec()
}

/// Least squares by SVD of a small dense system.
fn lstsq(rows: &[Vec<f64>], rhs: &[f64]) -> Result<Vec<f64>> {
    let (nr, nc) = (rows.len(), rows[0].len());
    let m = DMatrix::from_fn(nr, nc, |r, c| rows[r][c]);
    let svd = m.svd(true, true);
    let eps = 1e-13 * svd.singular_values.max();
    let x = svd
        .solve(&DVector::from_column_slice(rhs), eps)
        .map_err(|e| FostError::numerical("internal_retardation", e))?;
    Ok(x.iter().copied().collect())
}

/// Pole masses and a_inf of one entry y(w). Each m_n from the data nearest its pole (three on
/// each side), where the pole term dominates: y ~ c0 + c1 (w - w_n) + m_n phi_n(w), with the
/// other poles' terms removed (three sweeps). a_inf and the high-frequency coefficient d from
/// the last frequencies after removing the poles (the high-frequency form of an added mass).
fn decompose(
    w: &[f64],
    y: &[f64],
    poles: &[f64],
    given_m: Option<Vec<f64>>,
    given_inf: Option<f64>,
) -> Result<(Vec<f64>, f64, f64)> {
    let nw = w.len();
    let np = poles.len();
    let mut m = given_m.clone().unwrap_or_else(|| vec![0.0; np]);
    if given_m.is_none() {
        for _sweep in 0..3 {
            for p in 0..np {
                let mut idx: Vec<usize> = (0..nw).collect();
                idx.sort_by(|&a, &b| (w[a] - poles[p]).abs().total_cmp(&(w[b] - poles[p]).abs()));
                let near: Vec<usize> = idx.into_iter().take(6.min(nw)).collect();
                let rows: Vec<Vec<f64>> =
                    near.iter().map(|&k| vec![1.0, w[k] - poles[p], pole_term(poles[p], w[k])]).collect();
                let rhs: Vec<f64> = near
                    .iter()
                    .map(|&k| y[k] - (0..np).filter(|&q| q != p).map(|q| m[q] * pole_term(poles[q], w[k])).sum::<f64>())
                    .collect();
                if rows.len() >= 3 {
                    m[p] = lstsq(&rows, &rhs)?[2];
                }
            }
        }
    }
    // a_inf and the leading high-frequency coefficient d of r ~ d/w^2: least squares of
    // y - poles ~ a_inf + d/w^2 + e/w^4 over the last eight frequencies (a_inf known: d, e only).
    let tail: Vec<usize> = (nw.saturating_sub(8)..nw).collect();
    let rhs: Vec<f64> =
        tail.iter().map(|&k| y[k] - (0..np).map(|q| m[q] * pole_term(poles[q], w[k])).sum::<f64>()).collect();
    let (ainf, d) = match given_inf {
        Some(v) if tail.len() >= 2 => {
            let rows: Vec<Vec<f64>> = tail.iter().map(|&k| vec![w[k].powi(-2), w[k].powi(-4)]).collect();
            let r: Vec<f64> = rhs.iter().map(|x| x - v).collect();
            (v, lstsq(&rows, &r)?[0])
        }
        Some(v) => (v, 0.0),
        None if tail.len() >= 3 => {
            let rows: Vec<Vec<f64>> = tail.iter().map(|&k| vec![1.0, w[k].powi(-2), w[k].powi(-4)]).collect();
            let x = lstsq(&rows, &rhs)?;
            (x[0], x[1])
        }
        None => (rhs[rhs.len() - 1], 0.0),
    };
    Ok((m, ainf, d))
}

/// k(t) at times `t` (any sign) from a(w) (n_w, n, n) with poles at `poles` (rad/s).
pub fn internal_retardation(
    omega: ArrayView1<f64>,
    a: ArrayView3<f64>,
    poles: &[f64],
    pole_masses: Option<ArrayView3<f64>>,
    added_mass_inf: Option<ArrayView2<f64>>,
    t: ArrayView1<f64>,
    tail: bool,
) -> Result<InternalKernel> {
    validate::frequencies("omega", omega)?;
    if omega[0] <= 0.0 || omega.len() < 3 {
        return Err(FostError::input("omega", "need at least three frequencies, all > 0"));
    }
    let (nw, n) = (omega.len(), a.shape()[1]);
    validate::per_frequency("a_internal", a, nw, n)?;
    validate::finite("t", t)?;
    let np = poles.len();
    if poles.iter().any(|&p| !(p.is_finite() && p > 0.0)) {
        return Err(FostError::input("poles", "must be finite and > 0"));
    }
    for &p in poles {
        if omega.iter().any(|&w| (w - p).abs() <= 1e-12 * p) {
            return Err(FostError::input("poles", format!("pole {p} rad/s coincides with a data frequency")));
        }
    }
    if let Some(m) = pole_masses {
        if m.shape() != [np, n, n] {
            return Err(FostError::input("pole_masses", format!("shape {:?}, expected ({np}, {n}, {n})", m.shape())));
        }
    }
    if let Some(ai) = added_mass_inf {
        validate::square("added_mass_inf", ai, n)?;
    }
    let mut ainf = Array2::<f64>::zeros((n, n));
    let mut masses = Array3::<f64>::zeros((np, n, n));
    let mut resid = Array2::<f64>::zeros((nw, n * n));
    let mut lead = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let y: Vec<f64> = (0..nw).map(|k| a[[k, i, j]]).collect();
            let (m, ai, d) = decompose(
                &w_of(omega),
                &y,
                poles,
                pole_masses.map(|m| m.slice(s![.., i, j]).to_vec()),
                added_mass_inf.map(|a| a[[i, j]]),
            )?;
            for p in 0..np {
                masses[[p, i, j]] = m[p];
            }
            ainf[[i, j]] = ai;
            lead[i * n + j] = d;
            for k in 0..nw {
                resid[[k, i * n + j]] = y[k] - ai - (0..np).map(|p| m[p] * pole_term(poles[p], omega[k])).sum::<f64>();
            }
        }
    }
    // Numerical part: -(1/pi) int w r(w) sin(w t) dw with Filon on the data grid, the line
    // to 0 below the first frequency and the w^-1 tail of w r above the last.
    let w = omega.to_vec();
    let yw = Array2::from_shape_fn((nw, n * n), |(k, c)| w[k] * resid[[k, c]]);
    let mut nodes = vec![0.0];
    nodes.extend_from_slice(&w);
    let cdata = quadrature::coefficients(&w, yw.view(), Interpolation::Cubic)?;
    let mut cfull = Array2::<f64>::zeros((cdata.nrows() + NC, n * n));
    for c in 0..n * n {
        cfull[[1, c]] = yw[[0, c]] / w[0];
    }
    cfull.slice_mut(s![NC.., ..]).assign(&cdata);
    let (_, gs) = quadrature::moments(&nodes, t, true);
    let body = quadrature::par_dot(&gs, &cfull);
    let mut values = Array3::<f64>::zeros((t.len(), n, n));
    let mut remainder = Array2::<f64>::zeros((n, n));
    let inv_pi = 1.0 / std::f64::consts::PI;
    for i in 0..n {
        for j in 0..n {
            let c = i * n + j;
            remainder[[i, j]] = (0..nw).map(|k| resid[[k, c]].abs()).fold(0.0, f64::max);
            // w r ~ d/w + e/w^3 beyond W, d fitted, e for continuity at W
            let we = w[nw - 1];
            let t1 = PowerTail { w_end: we, value: lead[c] / we, n: 1 };
            let t3 = PowerTail { w_end: we, value: yw[[nw - 1, c]] - lead[c] / we, n: 3 };
            for (r, &tt) in t.iter().enumerate() {
                if tt == 0.0 {
                    continue; // odd: k(0) = 0, the mean of k(0-) and k(0+)
                }
                let mut v = -inv_pi * body[[r, c]];
                if tail {
                    v -= inv_pi * (t1.transform(tt).im + t3.transform(tt).im);
                }
                for p in 0..np {
                    v += 0.5 * masses[[p, i, j]] * poles[p] * poles[p] * (poles[p] * tt).cos() * tt.signum();
                }
                values[[r, i, j]] = v;
            }
        }
    }
    Ok(InternalKernel { values, added_mass_inf: ainf, pole_masses: masses, remainder })
}

/// The thesis's procedure, kept only to reproduce its frequency-step study (Figs. 4.5, 4.9,
/// 4.10): a(w) - a_inf interpolated linearly with step `domega` over the data range and
/// integrated by the trapezoid rule, no pole treatment and no extension. The result depends on
/// `domega` near the resonances; [`internal_retardation`] does not.
pub fn internal_retardation_resampled(
    omega: ArrayView1<f64>,
    a: ArrayView3<f64>,
    added_mass_inf: ArrayView2<f64>,
    t: ArrayView1<f64>,
    domega: f64,
) -> Result<Array3<f64>> {
    validate::frequencies("omega", omega)?;
    let (nw, n) = (omega.len(), a.shape()[1]);
    if nw < 2 {
        return Err(FostError::input("omega", "need at least two frequencies"));
    }
    validate::per_frequency("a_internal", a, nw, n)?;
    validate::square("added_mass_inf", added_mass_inf, n)?;
    if domega.is_nan() || domega <= 0.0 {
        return Err(FostError::input("domega", "must be > 0"));
    }
    let (w0, w1) = (omega[0], omega[nw - 1]);
    let m = ((w1 - w0) / domega).floor() as usize + 1;
    let grid: Vec<f64> = (0..m).map(|k| w0 + domega * k as f64).collect();
    let tw = quadrature::trapezoid_weights(&grid);
    let mut out = Array3::<f64>::zeros((t.len(), n, n));
    for i in 0..n {
        for j in 0..n {
            let y: Vec<f64> = grid
                .iter()
                .map(|&x| {
                    let k = omega.as_slice().map_or(0, |o| o.partition_point(|&v| v <= x)).clamp(1, nw - 1) - 1;
                    let f = (x - omega[k]) / (omega[k + 1] - omega[k]);
                    x * (a[[k, i, j]] * (1.0 - f) + a[[k + 1, i, j]] * f - added_mass_inf[[i, j]])
                })
                .collect();
            for (r, &tt) in t.iter().enumerate() {
                let v: f64 = (0..m).map(|k| tw[k] * y[k] * (grid[k] * tt).sin()).sum();
                out[[r, i, j]] = -v / std::f64::consts::PI;
            }
        }
    }
    Ok(out)
}

/// Heave added mass of the internal liquid from BEM runs with and without the tank (seed
/// thesis eq. 4.5): a33_int = A33_total - A33_external - C33_tank / (g k), with k the wave
/// number of w (w^2 = g k tanh(k h); k = w^2/g in deep water), which removes the tank's
/// free-surface restoring that a BEM code with internal tanks books as added mass.
pub fn heave_correction(
    omega: ArrayView1<f64>,
    a33_total: ArrayView1<f64>,
    a33_external: ArrayView1<f64>,
    c33_tank: f64,
    g: f64,
    depth: f64,
) -> Result<Array1<f64>> {
    validate::frequencies("omega", omega)?;
    if a33_total.len() != omega.len() || a33_external.len() != omega.len() {
        return Err(FostError::input("a33", "one value per frequency expected"));
    }
    if omega[0] <= 0.0 || g <= 0.0 || depth.is_nan() || depth <= 0.0 {
        return Err(FostError::input("omega/g/depth", "must be > 0"));
    }
    Ok(Array1::from_shape_fn(omega.len(), |q| {
        let k = wave_number(omega[q], g, depth);
        a33_total[q] - a33_external[q] - c33_tank / (g * k)
    }))
}

/// Wave number k (rad/m) of w from the dispersion relation w^2 = g k tanh(k h) (Newton).
pub fn wave_number(w: f64, g: f64, depth: f64) -> f64 {
    let k0 = w * w / g;
    if !depth.is_finite() || k0 * depth > 20.0 {
        return k0;
    }
    let mut k = k0.max(w / (g * depth).sqrt());
    for _ in 0..50 {
        let th = (k * depth).tanh();
        let f = g * k * th - w * w;
        let df = g * th + g * k * depth * (1.0 - th * th);
        let dk = f / df;
        k -= dk;
        if dk.abs() < 1e-15 * k {
            break;
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    /// a(w) = a_inf + sum m_n w_n^2/(w_n^2 - w^2) + c/(w^2 + beta^2), with exact
    /// k(t) = sgn(t) [sum (1/2) m_n w_n^2 cos(w_n t) - (c/2) e^{-beta |t|}]
    /// (int_0^inf w sin(w t)/(w^2 + beta^2) dw = (pi/2) e^{-beta t}, G&R 3.723.3).
    fn case(w: &[f64]) -> (Array1<f64>, Array3<f64>, Vec<f64>) {
        let poles = vec![0.78, 1.9];
        let (m, ainf, c, beta) = ([3.0, 0.4], 2.0, 1.5, 0.8);
        let a = Array3::from_shape_fn((w.len(), 1, 1), |(k, _, _)| {
            ainf + (0..2).map(|p| m[p] * pole_term(poles[p], w[k])).sum::<f64>() + c / (w[k] * w[k] + beta * beta)
        });
        (Array1::from(w.to_vec()), a, poles)
    }

    fn exact(t: f64) -> f64 {
        let (poles, m, c, beta) = ([0.78, 1.9], [3.0, 0.4], 1.5, 0.8);
        if t == 0.0 {
            return 0.0;
        }
        t.signum()
            * ((0..2).map(|p| 0.5 * m[p] * poles[p] * poles[p] * (poles[p] * t).cos()).sum::<f64>()
                - 0.5 * c * (-beta * t.abs()).exp())
    }

    #[test]
    fn closed_form_internal_kernel_on_any_grid() {
        let t = Array1::linspace(-30.0, 30.0, 601);
        let kmax = 0.5 * (3.0 * 0.78 * 0.78 + 0.4 * 1.9 * 1.9);
        for step in [0.05, 0.13] {
            let w: Vec<f64> = (1..).map(|k| 0.02 + step * k as f64).take_while(|&x| x <= 6.0).collect();
            let (om, a, poles) = case(&w);
            let k = internal_retardation(om.view(), a.view(), &poles, None, None, t.view(), true).unwrap();
            assert!((k.pole_masses[[0, 0, 0]] - 3.0).abs() < 3e-3, "m1 = {}", k.pole_masses[[0, 0, 0]]);
            assert!((k.added_mass_inf[[0, 0]] - 2.0).abs() < 1e-2, "a_inf = {}", k.added_mass_inf[[0, 0]]);
            for (r, &tt) in t.iter().enumerate() {
                assert!(
                    (k.values[[r, 0, 0]] - exact(tt)).abs() < 5e-3 * kmax,
                    "step {step} t={tt}: {} vs {}",
                    k.values[[r, 0, 0]],
                    exact(tt)
                );
                assert!((k.values[[r, 0, 0]] + k.values[[600 - r, 0, 0]]).abs() < 1e-12 * kmax, "odd");
            }
            let found = detect_poles(om.view(), a.view());
            assert_eq!(found.len(), 2, "{found:?}");
            assert!((found[0] - 0.78).abs() < 0.02 && (found[1] - 1.9).abs() < 0.05, "{found:?}");
        }
    }

    #[test]
    fn dispersion_and_heave_correction() {
        let k = wave_number(1.0, 9.81, 10.0);
        assert!((9.81 * k * (k * 10.0).tanh() - 1.0).abs() < 1e-12);
        assert_eq!(wave_number(1.0, 9.81, f64::INFINITY), 1.0 / 9.81);
        let w = Array1::from(vec![0.5, 1.0]);
        let a = heave_correction(
            w.view(),
            Array1::from(vec![10.0, 12.0]).view(),
            Array1::from(vec![4.0, 5.0]).view(),
            2.0,
            9.81,
            f64::INFINITY,
        )
        .unwrap();
        assert!((a[1] - (7.0 - 2.0)).abs() < 1e-12 && (a[0] - (6.0 - 8.0)).abs() < 1e-12);
    }
}
