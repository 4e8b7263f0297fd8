//! Per-channel summary statistics in one pass.

use crate::error::{FostError, Result};
use ndarray::ArrayView2;

/// Statistics of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    /// Population standard deviation sqrt(mean((x - mean)^2)).
    pub std: f64,
    /// Mean zero up-crossing period about the mean (s): duration / number of up-crossings
    /// (NaN with fewer than two crossings).
    pub tz: f64,
}

/// Summary of each column of `x` (n_t, n_ch) sampled every `dt` seconds. Mean and variance use
/// Welford's update (Welford 1962, Technometrics 4(3)), which is stable for long records.
pub fn summary(x: ArrayView2<f64>, dt: f64) -> Result<Vec<Summary>> {
    crate::validate::finite("series", x)?;
    let (nt, nch) = x.dim();
    if nt == 0 {
        return Err(FostError::input("series", "is empty"));
    }
    let mut out = Vec::with_capacity(nch);
    for ch in 0..nch {
        let col = x.column(ch);
        let (mut mean, mut m2, mut mx, mut mn) = (0.0, 0.0, f64::NEG_INFINITY, f64::INFINITY);
        for (k, &v) in col.iter().enumerate() {
            let d = v - mean;
            mean += d / (k + 1) as f64;
            m2 += d * (v - mean);
            mx = mx.max(v);
            mn = mn.min(v);
        }
        let (mut first, mut last, mut count) = (None, 0usize, 0usize);
        for k in 1..nt {
            if col[k - 1] < mean && col[k] >= mean {
                if first.is_none() {
                    first = Some(k);
                }
                last = k;
                count += 1;
            }
        }
        let tz = match first {
            Some(f) if count >= 2 => (last - f) as f64 * dt / (count - 1) as f64,
            _ => f64::NAN,
        };
        out.push(Summary { max: mx, min: mn, mean, std: (m2 / nt as f64).sqrt(), tz });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn sine_statistics_are_exact() {
        let dt = 0.01;
        let x = Array2::from_shape_fn((100_000, 1), |(k, _)| 1.0 + 2.0 * (2.0 * std::f64::consts::PI * k as f64 * dt / 8.0).sin());
        let s = summary(x.view(), dt).unwrap()[0];
        assert!((s.mean - 1.0).abs() < 1e-6);
        assert!((s.std - 2.0 / 2f64.sqrt()).abs() < 1e-6);
        assert!((s.max - 3.0).abs() < 1e-6 && (s.min + 1.0).abs() < 1e-6);
        assert!((s.tz - 8.0).abs() < 0.02, "{}", s.tz);
    }
}
