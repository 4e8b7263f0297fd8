//! What a run returns: the state and every force component at the output times.

use crate::error::{FostError, Result};
use ndarray::{Array2, ArrayView2};

/// Time series of one run, sampled every `output_every` steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Time (s), (n_out,).
    pub time: Vec<f64>,
    /// Coordinates, velocities, accelerations (n_out, n + m).
    pub y: Array2<f64>,
    pub v: Array2<f64>,
    pub a: Array2<f64>,
    /// Force components by name, each (n_out, n + m): `excitation`, `drift`, `constant`,
    /// `radiation` (-mu), `linear_damping`, `quadratic_damping`, `restoring`, `mooring`,
    /// `connector`, then each extra load by its name.
    pub forces: Vec<(String, Array2<f64>)>,
    /// Mooring line tensions at the fairleads (n_out, n_lines) in N: springs, then catenaries.
    pub tensions: Array2<f64>,
    /// Anchor tensions, vertical forces on the anchors (> 0: uplift) (N) and laid lengths (m),
    /// (n_out, n_lines) each.
    pub anchor_tensions: Array2<f64>,
    pub anchor_uplift: Array2<f64>,
    pub laid_lengths: Array2<f64>,
    /// Connector tensions (n_out, n_connectors) in N.
    pub connector_tensions: Array2<f64>,
    /// Wave elevation at the origin (n_out,) in m (empty when the forcing has none).
    pub elevation: Vec<f64>,
}

/// The force -x M^T of a recorded series x (rows: output times) and a constant matrix M
/// (r x k): (rows, width) with -x[:, :k] M^T in its first r columns and zeros in the rest. The
/// radiation force's added-mass part -A_inf x'' and the wave-drift damping's -B_wd x' are
/// such forces: A_inf sits in the mass matrix and B_wd in the damping while integrating, and
/// they are reported apart. One product on one thread (faer), into a zeroed buffer
/// ([`crate::alloc::zeros2_huge`]).
pub fn matrix_force(x: ArrayView2<f64>, m: ArrayView2<f64>, width: usize) -> Result<Array2<f64>> {
    let (rows, (r, k)) = (x.nrows(), m.dim());
    if k > x.ncols() || r > width {
        return Err(FostError::input(
            "matrix_force",
            format!("a ({r}, {k}) matrix on a series of {} columns into {width}", x.ncols()),
        ));
    }
    let mut out = crate::alloc::zeros2_huge("force of a recorded series", rows, width)?;
    if rows == 0 || r == 0 {
        return Ok(out);
    }
    let x = x.as_standard_layout();
    let mt: Vec<f64> = (0..k * r).map(|q| -m[[q % r, q / r]]).collect();
    let lhs =
        faer::MatRef::from_row_major_slice_with_stride(x.as_slice().expect("standard layout"), rows, k, x.ncols());
    let rhs = faer::MatRef::from_row_major_slice(&mt, k, r);
    let flat = out.as_slice_mut().expect("standard layout");
    // Row-major with row stride `width`, made as its column-major transpose: faer 0.24.4's
    // `from_row_major_slice_with_stride_mut` swaps the two strides.
    let dst = faer::MatMut::from_column_major_slice_with_stride_mut(flat, r, rows, width).transpose_mut();
    faer::linalg::matmul::matmul(dst, faer::Accum::Replace, lhs, rhs, 1.0, faer::Par::Seq);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::matrix_force;
    use ndarray::{array, Array2};

    /// Against the product written out, on a series wider than the matrix's columns and an
    /// output wider than its rows (the extra coordinates' columns zero); a transposed (not
    /// standard-layout) series gives the same; shapes that do not fit are errors.
    #[test]
    fn matrix_force_is_minus_x_m_transposed() {
        let x = Array2::from_shape_fn((7, 4), |(i, j)| ((7 * i + 3 * j) as f64 * 0.37).sin() + 0.1 * i as f64);
        let m = array![[1.0, 2.0, -3.0], [0.5, 0.0, 4.0]];
        let f = matrix_force(x.view(), m.view(), 5).unwrap();
        assert_eq!(f.dim(), (7, 5));
        for i in 0..7 {
            for a in 0..5 {
                let want = if a < 2 { -(0..3).map(|b| x[[i, b]] * m[[a, b]]).sum::<f64>() } else { 0.0 };
                assert!((f[[i, a]] - want).abs() <= 1e-14 * (1.0 + want.abs()), "{i} {a} {} {want}", f[[i, a]]);
            }
        }
        let xt = x.t().to_owned();
        assert_eq!(matrix_force(xt.t(), m.view(), 5).unwrap(), f);
        assert!(matrix_force(x.view(), m.view(), 1).is_err());
        assert!(matrix_force(x.slice(ndarray::s![.., ..2]), m.view(), 5).is_err());
    }
}
