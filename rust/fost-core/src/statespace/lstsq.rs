//! Linear least squares by the truncated SVD, shared by the fits' residue solves.
//!
//! For A (m x n) = U S V^T (thin SVD), the minimum-norm least-squares solution of A x ~ b with
//! the singular values at or below `rel` s_max treated as zero is
//!
//!   x = sum_{s_k > rel s_max} v_k (u_k^T b) / s_k
//!
//! (Golub & Van Loan 2013, "Matrix computations", 4th ed., sec. 5.5.4, the truncated SVD
//! solution). It is what `nalgebra::SVD::solve(b, rel s_max)` returns; faer's thin SVD makes
//! the decomposition several times faster on the tall design matrices of the fits (hundreds to
//! thousands of rows), and the products are matrix products.

use faer::{Mat, MatRef};
use nalgebra::{DMatrix, Dim, Dyn, IsContiguous, Matrix, RawStorage};

/// x (n, k) minimising ||A x - B||_F over the singular values of A above `rel` times the largest
/// (A (m, n), B (m, k)); None when the SVD fails, A is empty or x is not finite.
pub(crate) fn lstsq<C, S>(a: &DMatrix<f64>, b: &Matrix<f64, Dyn, C, S>, rel: f64) -> Option<DMatrix<f64>>
where
    C: Dim,
    S: RawStorage<f64, Dyn, C> + IsContiguous,
{
    let (m, n) = a.shape();
    let k = b.ncols();
    if m == 0 || n == 0 || b.nrows() != m {
        return None;
    }
    let fa = MatRef::from_column_major_slice(a.as_slice(), m, n);
    let fb = MatRef::from_column_major_slice(b.as_slice(), m, k);
    let svd = fa.thin_svd().ok()?;
    let s = svd.S().column_vector();
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0_f64, f64::max);
    let keep: Vec<usize> = (0..s.nrows()).filter(|&i| s[i] > rel * smax).collect();
    // c = S_r^-1 U_r^T B (r, k), then x = V_r c
    let (u, v) = (svd.U(), svd.V());
    let ur = Mat::<f64>::from_fn(m, keep.len(), |i, j| u[(i, keep[j])]);
    let mut c = ur.transpose() * fb;
    for (j, &kk) in keep.iter().enumerate() {
        let inv = 1.0 / s[kk];
        for col in 0..k {
            c[(j, col)] *= inv;
        }
    }
    let vr = Mat::<f64>::from_fn(n, keep.len(), |i, j| v[(i, keep[j])]);
    let x = vr * c;
    let out = DMatrix::from_fn(n, k, |i, j| x[(i, j)]);
    out.iter().all(|x| x.is_finite()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A consistent full-rank system is solved to rounding; a rank-deficient one gets the
    /// minimum-norm solution (nalgebra's truncated SVD solve, the same definition).
    #[test]
    fn solves_full_rank_and_gives_the_minimum_norm_solution_of_rank_deficient_systems() {
        let a = DMatrix::from_fn(40, 5, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin() + if i == j { 2.0 } else { 0.0 });
        let x_true = DMatrix::from_fn(5, 2, |i, j| (i as f64 + 1.0) * if j == 0 { 1.0 } else { -0.5 });
        let b = &a * &x_true;
        let x = lstsq(&a, &b, 1e-13).unwrap();
        assert!((&x - &x_true).amax() < 1e-12, "{}", (&x - &x_true).amax());
        // two equal columns: rank 4, the minimum-norm solution splits their weight evenly
        let mut d = a.clone();
        let c0 = d.column(0).clone_owned();
        d.set_column(1, &c0);
        let y = DMatrix::from_fn(40, 1, |i, _| (i as f64 * 0.11).cos());
        let x = lstsq(&d, &y, 1e-13).unwrap();
        let want =
            d.clone().svd(true, true).solve(&y, 1e-13 * d.clone().svd(false, false).singular_values.max()).unwrap();
        assert!((&x - &want).amax() < 1e-12, "{}", (&x - &want).amax());
        assert!((x[(0, 0)] - x[(1, 0)]).abs() < 1e-12);
        // and the residual is orthogonal to the columns (normal equations)
        let r = &y - &d * &x;
        assert!((d.transpose() * r).amax() < 1e-12);
        assert!(lstsq(&DMatrix::zeros(0, 3), &DMatrix::zeros(0, 1), 1e-13).is_none());
    }
}
