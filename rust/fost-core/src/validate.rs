//! Input checks shared by every entry point of the core. The Python layer checks first (with
//! file and field names); these checks make the core safe on its own.

use crate::error::{FostError, Result};
use ndarray::{ArrayView1, ArrayView2, ArrayView3, Dimension};

/// Require every element of `a` to be finite.
pub fn finite<'a, D: Dimension>(field: &str, a: impl Into<ndarray::ArrayView<'a, f64, D>>) -> Result<()>
where
    D::Pattern: std::fmt::Debug,
{
    let a = a.into();
    if let Some((idx, v)) = a.indexed_iter().find(|(_, v)| !v.is_finite()) {
        return Err(FostError::input(field, format!("non-finite value {v} at index {idx:?}")));
    }
    Ok(())
}

/// Require a strictly increasing, finite, non-negative frequency vector.
pub fn frequencies(field: &str, omega: ArrayView1<f64>) -> Result<()> {
    finite(field, omega)?;
    if omega.is_empty() {
        return Err(FostError::input(field, "is empty"));
    }
    if omega[0] < 0.0 {
        return Err(FostError::input(field, format!("negative frequency {} rad/s", omega[0])));
    }
    for i in 1..omega.len() {
        if omega[i] <= omega[i - 1] {
            return Err(FostError::input(
                field,
                format!("not strictly increasing at index {i}: {} after {}", omega[i], omega[i - 1]),
            ));
        }
    }
    Ok(())
}

/// Require `a` to be square of side `n`.
pub fn square(field: &str, a: ArrayView2<f64>, n: usize) -> Result<()> {
    if a.dim() != (n, n) {
        return Err(FostError::input(field, format!("shape {:?}, expected ({n}, {n})", a.dim())));
    }
    finite(field, a)
}

/// Require `a` to have shape `(n_omega, n, n)`.
pub fn per_frequency(field: &str, a: ArrayView3<f64>, n_omega: usize, n: usize) -> Result<()> {
    if a.dim() != (n_omega, n, n) {
        return Err(FostError::input(field, format!("shape {:?}, expected ({n_omega}, {n}, {n})", a.dim())));
    }
    finite(field, a)
}

/// Require `a` symmetric to a relative tolerance `rtol` of its largest entry.
pub fn symmetric(field: &str, a: ArrayView2<f64>, rtol: f64) -> Result<()> {
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    let n = a.nrows();
    for i in 0..n {
        for j in (i + 1)..n {
            if (a[[i, j]] - a[[j, i]]).abs() > rtol * scale {
                return Err(FostError::input(
                    field,
                    format!("not symmetric: [{i},{j}] = {} but [{j},{i}] = {}", a[[i, j]], a[[j, i]]),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn frequencies_must_increase() {
        let err = frequencies("omega", array![0.1, 0.3, 0.2].view()).unwrap_err();
        assert!(err.to_string().contains("omega: not strictly increasing at index 2"), "{err}");
    }

    #[test]
    fn nan_is_named_with_its_index() {
        let err = finite("mass", array![[1.0, f64::NAN]].view()).unwrap_err();
        assert!(err.to_string().contains("mass: non-finite value NaN at index (0, 1)"), "{err}");
    }

    #[test]
    fn asymmetry_is_reported() {
        let err = symmetric("mass", array![[1.0, 2.0], [3.0, 1.0]].view(), 1e-9).unwrap_err();
        assert!(err.to_string().contains("not symmetric"), "{err}");
    }
}
