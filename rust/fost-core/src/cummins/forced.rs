//! Forced motion (HydroDyn's driver style): the radiation memory force of a prescribed
//! velocity history, and time derivatives of prescribed series.
//!
//! The memory force is the same discretisation the simulator uses ([`super::memory`]):
//! mu(t_k) = int_0^{t_k} K(t_k - s) v(s) ds by the trapezoid rule on the step grid,
//! h [sum_{l=0}^{k} K(l h) v_{k-l} - K(t_k) v_0 / 2 - K(0) v_k / 2], plus the lag-0 end
//! correction (h^2/12) (K'(0) v_k - K(0) v'_k) (Euler-Maclaurin; the simulator puts its second
//! term in the mass matrix; here v' is [`derivative`] of the prescribed velocity), the motion
//! at rest before t_0 (Cummins 1962; Davis & Rabinowitz 1984, sec. 2.9).

use super::memory::MemoryKernel;
use crate::error::{FostError, Result};
use ndarray::{Array2, ArrayView1, ArrayView2, ArrayView3};

/// mu(t_k) (n_t, n) of the velocity history `velocity` (n_t, n) sampled every `h` s from rest,
/// for the kernel sampled at `t` (uniform from 0) with `values` (n_t', n, n), truncated to
/// `length` s (default: the kernel's last sample).
pub fn memory_force(
    t: ArrayView1<f64>,
    values: ArrayView3<f64>,
    h: f64,
    length: Option<f64>,
    velocity: ArrayView2<f64>,
) -> Result<Array2<f64>> {
    crate::validate::finite("velocity", velocity)?;
    let mk = MemoryKernel::new(t, values, h, length, None, 0.0)?;
    let (nt, n) = velocity.dim();
    if n != mk.n() {
        return Err(FostError::input("velocity", format!("{n} columns for a kernel of {} DOFs", mk.n())));
    }
    let acc = if nt >= 2 { derivative(velocity, h)? } else { Array2::zeros((nt, n)) };
    let mut run = mk.start();
    let mut out = Array2::<f64>::zeros((nt, n));
    let mut mu = vec![0.0; n];
    for k in 0..nt {
        let v: Vec<f64> = velocity.row(k).to_vec();
        run.accept(k, &v)?;
        run.stage(0, &v, &mut mu);
        // the end correction's acceleration term, -(h^2/12) K(0) v' (in the mass matrix of a run)
        for (i, j, m) in mk.mass_correction() {
            mu[i] += m * acc[[k, j]];
        }
        out.row_mut(k).iter_mut().zip(&mu).for_each(|(o, m)| *o = *m);
    }
    Ok(out)
}

/// Time derivative (n_t, n) of `x` (n_t, n) sampled every `h` s: second-order central
/// differences inside, second-order one-sided ones at the two ends
/// (x'_0 = (-3 x_0 + 4 x_1 - x_2) / 2h; Fornberg 1988, Math. Comp. 51, table 1); two samples
/// give the first difference.
pub fn derivative(x: ArrayView2<f64>, h: f64) -> Result<Array2<f64>> {
    crate::validate::finite("series", x)?;
    if !(h.is_finite() && h > 0.0) {
        return Err(FostError::input("time", "step must be finite and > 0"));
    }
    let (nt, n) = x.dim();
    if nt < 2 {
        return Err(FostError::input("time", "at least two samples are needed"));
    }
    let mut d = Array2::<f64>::zeros((nt, n));
    for j in 0..n {
        if nt == 2 {
            let s = (x[[1, j]] - x[[0, j]]) / h;
            d[[0, j]] = s;
            d[[1, j]] = s;
            continue;
        }
        for k in 1..nt - 1 {
            d[[k, j]] = (x[[k + 1, j]] - x[[k - 1, j]]) / (2.0 * h);
        }
        d[[0, j]] = (-3.0 * x[[0, j]] + 4.0 * x[[1, j]] - x[[2, j]]) / (2.0 * h);
        d[[nt - 1, j]] = (3.0 * x[[nt - 1, j]] - 4.0 * x[[nt - 2, j]] + x[[nt - 3, j]]) / (2.0 * h);
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array1, Array3};

    #[test]
    fn memory_force_is_the_corrected_trapezoid_convolution() {
        // K(t) = e^{-t} on the step grid, v = cos(t): exact trapezoid sums by hand, plus the
        // lag-0 end correction (h^2/12) (K'(0) v_k - K(0) v'_k) with K'(0) by the one-sided
        // second-order difference and v' = derivative(v)
        let h = 0.1;
        let nk = 400;
        let t = Array1::from_iter((0..nk).map(|k| k as f64 * h));
        let mut kv = Array3::<f64>::zeros((nk, 1, 1));
        for k in 0..nk {
            kv[[k, 0, 0]] = (-t[k]).exp();
        }
        let nt = 300;
        let v = Array2::from_shape_fn((nt, 1), |(k, _)| (k as f64 * h).cos());
        let mu = memory_force(t.view(), kv.view(), h, None, v.view()).unwrap();
        let acc = derivative(v.view(), h).unwrap();
        let dk0 = (-3.0 + 4.0 * (-h).exp() - (-2.0 * h).exp()) / (2.0 * h);
        for k in [0usize, 1, 7, 150, 299] {
            let mut s = 0.0;
            for l in 0..=k {
                let w = if l == 0 || l == k { 0.5 } else { 1.0 };
                s += if k == 0 { 0.0 } else { w * kv[[l, 0, 0]] * v[[k - l, 0]] };
            }
            let want = h * s + h * h / 12.0 * (dk0 * v[[k, 0]] - acc[[k, 0]]);
            assert!((mu[[k, 0]] - want).abs() < 1e-12 * (1.0 + want.abs()), "k = {k}");
        }
    }

    #[test]
    fn derivative_is_exact_for_quadratics() {
        let h = 0.25;
        let x = Array2::from_shape_fn((9, 1), |(k, _)| {
            let t = k as f64 * h;
            3.0 * t * t - t + 2.0
        });
        let d = derivative(x.view(), h).unwrap();
        for k in 0..9 {
            let t = k as f64 * h;
            assert!((d[[k, 0]] - (6.0 * t - 1.0)).abs() < 1e-12);
        }
    }
}
