//! Response amplitude operators in the frequency domain.
//!
//! For each frequency the linear equation of motion of a floating body in regular waves
//! (e.g. Faltinsen, *Sea Loads on Ships and Offshore Structures*, 1990, eq. 2.88; thesis eq. 2.40)
//!
//! $$ \left[-\omega^2 (M + A(\omega)) + i\omega (B(\omega) + B_\text{lin}) + C\right] \hat x = X(\omega) $$
//!
//! is solved for the complex motion amplitude per unit wave amplitude, with the time dependence
//! $x(t) = \mathrm{Re}[\hat x e^{i\omega t}]$ (WAMIT's sign convention, used throughout fost).

use crate::error::{FostError, Result};
use crate::validate;
use nalgebra::{DMatrix, DVector};
use ndarray::{Array2, ArrayView1, ArrayView2, ArrayView3};
use num_complex::Complex64;

/// Solve the RAO at every frequency.
///
/// * `omega` (n_w,) rad/s, strictly increasing;
/// * `mass`, `stiffness`, `linear_damping` (n, n);
/// * `added_mass`, `damping` (n_w, n, n): frequency-dependent terms (hydrodynamic plus any
///   other frequency-dependent load, e.g. an internal tank's added mass);
/// * `excitation` (n_w, n) complex force per unit wave amplitude.
///
/// Returns the complex RAO (n_w, n).
pub fn rao(
    omega: ArrayView1<f64>,
    mass: ArrayView2<f64>,
    added_mass: ArrayView3<f64>,
    damping: ArrayView3<f64>,
    linear_damping: ArrayView2<f64>,
    stiffness: ArrayView2<f64>,
    excitation: ArrayView2<Complex64>,
) -> Result<Array2<Complex64>> {
    let nw = omega.len();
    let n = mass.nrows();
    validate::frequencies("omega", omega)?;
    validate::square("mass", mass, n)?;
    validate::square("linear_damping", linear_damping, n)?;
    validate::square("stiffness", stiffness, n)?;
    validate::per_frequency("added_mass", added_mass, nw, n)?;
    validate::per_frequency("damping", damping, nw, n)?;
    if excitation.dim() != (nw, n) {
        return Err(FostError::input("excitation", format!("shape {:?}, expected ({nw}, {n})", excitation.dim())));
    }
    if excitation.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(FostError::input("excitation", "non-finite value"));
    }
    let mut out = Array2::<Complex64>::zeros((nw, n));
    for k in 0..nw {
        let w = omega[k];
        let z = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            Complex64::new(
                -w * w * (mass[[i, j]] + added_mass[[k, i, j]]) + stiffness[[i, j]],
                w * (damping[[k, i, j]] + linear_damping[[i, j]]),
            )
        });
        let rhs = DVector::<Complex64>::from_fn(n, |i, _| excitation[[k, i]]);
        let x = z
            .lu()
            .solve(&rhs)
            .ok_or_else(|| FostError::Singular { context: format!("RAO impedance at omega = {w} rad/s") })?;
        for i in 0..n {
            out[[k, i]] = x[i];
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{array, Array3};

    /// One DOF: x = X / (-w^2 (m + a) + i w b + c), the textbook transfer function.
    #[test]
    fn single_dof_matches_closed_form() {
        let omega = array![0.2, 0.7, 1.3];
        let (m, a, b, bl, c) = (2.0, 0.5, 0.3, 0.1, 4.0);
        let am = Array3::from_elem((3, 1, 1), a);
        let bm = Array3::from_elem((3, 1, 1), b);
        let x = Array2::from_elem((3, 1), Complex64::new(1.0, -0.5));
        let r = rao(
            omega.view(),
            array![[m]].view(),
            am.view(),
            bm.view(),
            array![[bl]].view(),
            array![[c]].view(),
            x.view(),
        )
        .unwrap();
        for (k, &w) in omega.iter().enumerate() {
            let expect = Complex64::new(1.0, -0.5) / Complex64::new(-w * w * (m + a) + c, w * (b + bl));
            assert!((r[[k, 0]] - expect).norm() < 1e-14 * expect.norm());
        }
    }

    #[test]
    fn singular_system_is_an_error_not_a_panic() {
        // No mass, no stiffness, no damping: Z = 0.
        let z3 = Array3::zeros((1, 1, 1));
        let err = rao(
            array![1.0].view(),
            array![[0.0]].view(),
            z3.view(),
            z3.view(),
            array![[0.0]].view(),
            array![[0.0]].view(),
            Array2::from_elem((1, 1), Complex64::new(1.0, 0.0)).view(),
        )
        .unwrap_err();
        assert!(matches!(err, FostError::Singular { .. }));
    }
}
