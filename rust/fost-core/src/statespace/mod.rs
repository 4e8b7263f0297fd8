//! State-space realisation of the radiation memory force:
//!     x' = A x + B v,   mu = C x + D v   ~   mu(t) = int_0^t K(t - s) v(s) ds,
//! one small SISO block per non-zero DOF pair (input DOF j, output DOF i), in real modal form
//! (1x1 real poles, 2x2 blocks [[s, w], [-w, s]]), so that integrating all states costs
//! O(number of states) per step. D = 0 (K has no impulsive part). Method: Kung's Hankel-SVD
//! realisation per pair for the poles, least squares for the amplitudes ([`fit()`]).

pub mod fit;
pub mod hankel;
mod lstsq;
pub mod modal;
pub mod passivity;
pub mod residues;
pub mod shared;
pub mod vector_fit;

pub use fit::{fit, AnchorBody, FitSettings, Fits, FrequencyData, PairFit};
pub use modal::Mode;
pub use shared::{fit_shared, Motion, Pole, Realisation, SharedError, SharedFit};

use ndarray::{s, Array2, Array3, ArrayView1};
use num_complex::Complex64;

impl Fits {
    /// Total number of states.
    pub fn order(&self) -> usize {
        self.pairs.iter().map(PairFit::order).sum()
    }

    /// Assembled (A (m, m), B (m, n), C (n, m), D (n, n)), blocks in the order of `pairs`.
    pub fn assemble(&self) -> (Array2<f64>, Array2<f64>, Array2<f64>, Array2<f64>) {
        let m = self.order();
        let n = self.n;
        let mut a = Array2::<f64>::zeros((m, m));
        let mut b = Array2::<f64>::zeros((m, n));
        let mut c = Array2::<f64>::zeros((n, m));
        let mut k = 0;
        for p in &self.pairs {
            let (pa, pb, pc) = modal::realise(&p.modes);
            let r = pa.nrows();
            a.slice_mut(s![k..k + r, k..k + r]).assign(&pa);
            b.slice_mut(s![k..k + r, p.j]).assign(&pb);
            c.slice_mut(s![p.i, k..k + r]).assign(&pc);
            k += r;
        }
        (a, b, c, Array2::zeros((n, n)))
    }

    /// Impulse response K_fit(t) (n_t, n, n).
    pub fn impulse(&self, t: ArrayView1<f64>) -> Array3<f64> {
        let mut out = Array3::<f64>::zeros((t.len(), self.n, self.n));
        for p in &self.pairs {
            for (r, &tt) in t.iter().enumerate() {
                out[[r, p.i, p.j]] = p.impulse(tt);
            }
        }
        out
    }

    /// Frequency response K_fit^(w) = C (i w I - A)^{-1} B (n_w, n, n); its real part is the
    /// damping B(w), its imaginary part w (A(w) - A_inf).
    pub fn frequency_response(&self, omega: ArrayView1<f64>) -> Array3<Complex64> {
        let mut out = Array3::<Complex64>::zeros((omega.len(), self.n, self.n));
        for p in &self.pairs {
            for (r, &w) in omega.iter().enumerate() {
                out[[r, p.i, p.j]] = p.transfer(w);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::retardation::tests::DampedCosines;
    use ndarray::Array1;

    #[test]
    fn fits_a_closed_form_kernel_exactly_and_stably() {
        let kc = DampedCosines::example();
        let t = Array1::linspace(0.0, 60.0, 1201);
        let k =
            Array3::from_shape_fn((t.len(), 2, 2), |(r, i, j)| if i == j { (1 + i) as f64 * kc.k(t[r]) } else { 0.0 });
        let fits = fit(t.view(), k.view(), None, &FitSettings::default()).unwrap();
        assert_eq!(fits.pairs.len(), 2);
        for p in &fits.pairs {
            assert!(p.converged && p.k_error < 0.01, "{p:?}");
            eprintln!("order {} k_error {}", p.order(), p.k_error);
            assert!(p.order() <= 6, "three damped cosines need 6 states, got {}", p.order());
            assert!(p.modes.iter().all(|m| m.decay() > 0.0));
        }
        let (a, b, c, _) = fits.assemble();
        assert_eq!(a.nrows(), fits.order());
        // assembled impulse response at t = 2 s via C e^{A t} B, by a fine RK4 on the states
        let mut x = b.clone();
        let dt = 1e-3;
        for _ in 0..2000 {
            let f = |x: &Array2<f64>| a.dot(x);
            let k1 = f(&x);
            let k2 = f(&(&x + &(&k1 * (dt / 2.0))));
            let k3 = f(&(&x + &(&k2 * (dt / 2.0))));
            let k4 = f(&(&x + &(&k3 * dt)));
            x = &x + &((&k1 + &(&k2 * 2.0) + &(&k3 * 2.0) + &k4) * (dt / 6.0));
        }
        let kk = c.dot(&x);
        let direct = fits.impulse(Array1::from(vec![2.0]).view());
        for i in 0..2 {
            assert!((kk[[i, i]] - direct[[0, i, i]]).abs() < 1e-10, "{} vs {}", kk[[i, i]], direct[[0, i, i]]);
        }
        assert!((kk[[1, 1]] - 2.0 * kc.k(2.0)).abs() < 2e-2 * kc.k(0.0));
        assert!(kk[[0, 1]].abs() < 1e-15);
    }
}
