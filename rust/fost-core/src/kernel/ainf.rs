//! Infinite-frequency added mass from the damping, by Ogilvie's relation (Ogilvie 1964, "Recent
//! progress toward the understanding and prediction of ship motions"; seed thesis eq. 2.49):
//!     A_inf = A(w) + (1/w) int_0^inf K(t) sin(w t) dt    for every w,
//! with K from the damping form (fost's default quadrature, tails included). Each data frequency
//! gives one estimate; they differ by the truncation of the data (tail model) and of K in time.
//! The estimate is their median (robust to irregular-frequency spikes and to the few
//! frequencies near the ends where the truncation errors concentrate), the spread 1.4826 times
//! the median absolute deviation (the standard deviation for normally distributed scatter).

use super::kramers_kronig::transforms;
use super::retardation::{retardation, Method, Settings};
use crate::error::{FostError, Result};
use ndarray::{Array1, Array2, ArrayView1, ArrayView3};

/// Median of a non-empty slice (sorted copy).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Default kernel length for the estimate: 2 pi / (smallest frequency step), in [60, 600] s.
pub fn default_duration(omega: ArrayView1<f64>) -> f64 {
    let dmin = omega.windows(2).into_iter().map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    (2.0 * std::f64::consts::PI / dmin).clamp(60.0, 600.0)
}

/// (A_inf (n, n), spread (n, n), per-frequency estimates (n_w, n, n)).
pub fn estimate_added_mass_inf(
    omega: ArrayView1<f64>,
    damping: ArrayView3<f64>,
    added_mass: ArrayView3<f64>,
    settings: &Settings,
    duration: Option<f64>,
) -> Result<(Array2<f64>, Array2<f64>, ndarray::Array3<f64>)> {
    let nw = omega.len();
    let n = damping.shape()[1];
    crate::validate::per_frequency("added_mass", added_mass, nw, n)?;
    let tmax = duration.unwrap_or_else(|| default_duration(omega));
    if !(tmax.is_finite() && tmax > 0.0) {
        return Err(FostError::input("duration", format!("must be > 0, got {tmax}")));
    }
    // 10 samples per period of the highest data frequency
    let dt = 2.0 * std::f64::consts::PI / (10.0 * omega[nw - 1]);
    let nt = (tmax / dt).ceil() as usize + 1;
    let t = Array1::linspace(0.0, tmax, nt);
    let st = Settings { method: Method::Damping, ..settings.clone() };
    let k = retardation(omega, damping, None, None, None, t.view(), &st)?;
    let pairs: Vec<(usize, usize)> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).collect();
    let (_, s) = transforms(t.view(), k.values.view(), &pairs, omega)?;
    let mut per = ndarray::Array3::<f64>::zeros((nw, n, n));
    let mut ainf = Array2::<f64>::zeros((n, n));
    let mut spread = Array2::<f64>::zeros((n, n));
    for (p, &(i, j)) in pairs.iter().enumerate() {
        let mut est: Vec<f64> = (0..nw).map(|q| added_mass[[q, i, j]] + s[[q, p]] / omega[q]).collect();
        for q in 0..nw {
            per[[q, i, j]] = est[q];
        }
        let m = median(&mut est);
        let mut dev: Vec<f64> = est.iter().map(|v| (v - m).abs()).collect();
        ainf[[i, j]] = m;
        spread[[i, j]] = 1.4826 * median(&mut dev);
    }
    Ok((ainf, spread, per))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::retardation::tests::{coarse_grid, DampedCosines};
    use ndarray::Array3;

    #[test]
    fn recovers_the_closed_form_added_mass_at_infinity() {
        let kc = DampedCosines::example();
        let w = Array1::from(coarse_grid());
        let b = Array3::from_shape_fn((w.len(), 1, 1), |(q, _, _)| kc.b(w[q]));
        let a = Array3::from_shape_fn((w.len(), 1, 1), |(q, _, _)| 5.0 + kc.a_minus_inf(w[q]));
        let (ainf, spread, _) =
            estimate_added_mass_inf(w.view(), b.view(), a.view(), &Settings::default(), None).unwrap();
        let amax = w.iter().map(|&x| kc.a_minus_inf(x).abs()).fold(0.0, f64::max);
        assert!((ainf[[0, 0]] - 5.0).abs() < 5e-3 * amax, "A_inf = {} (spread {})", ainf[[0, 0]], spread[[0, 0]]);
    }
}
