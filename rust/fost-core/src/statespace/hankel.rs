//! Poles of a sampled impulse response by Kung's Hankel-SVD realisation (S. Y. Kung, "A new
//! identification and model reduction algorithm via singular value decomposition", 12th
//! Asilomar Conf. on Circuits, Systems and Computers, 1978; used for radiation kernels by
//! Kristiansen, Egeland & Fossen, Modeling, Identification and Control 26, 2005).
//!
//! With h_k = K(k dt) = C A_d^k B, the Hankel matrix H_{ij} = h_{i+j} = O R factors through the
//! observability matrix O; its truncated SVD H ~ U_r S_r V_r^T gives O = U_r S_r^{1/2}, and the
//! shift invariance O_down = O_up A_d gives A_d = O_up^+ O_down. Its eigenvalues lambda are the
//! discrete poles; the continuous ones are s = ln(lambda) / dt.

use nalgebra::DMatrix;
use num_complex::Complex64;

/// The SVD of the Hankel matrix of `h`, kept to try several orders.
pub struct Hankel {
    u: DMatrix<f64>,
    sigma: Vec<f64>,
    dt: f64,
}

impl Hankel {
    /// Hankel matrix of size (m, m) with m = len(h) / 2.
    pub fn new(h: &[f64], dt: f64) -> Hankel {
        let m = (h.len() / 2).max(1);
        let hm = faer::Mat::<f64>::from_fn(m, m, |i, j| h.get(i + j).copied().unwrap_or(0.0));
        // faer's thin SVD: singular values in decreasing order. A failed SVD (non-finite
        // samples, refused before) leaves no usable order.
        let Ok(svd) = hm.thin_svd() else {
            return Hankel { u: DMatrix::zeros(m, 1), sigma: vec![0.0], dt };
        };
        let s = svd.S().column_vector();
        let sigma: Vec<f64> = (0..s.nrows()).map(|i| s[i]).collect();
        let fu = svd.U();
        let u = DMatrix::from_fn(m, m, |i, j| fu[(i, j)]);
        Hankel { u, sigma, dt }
    }

    /// Largest usable order.
    pub fn max_order(&self) -> usize {
        let s0 = self.sigma.first().copied().unwrap_or(0.0);
        self.sigma.iter().take_while(|&&s| s > 1e-13 * s0).count().min(self.u.nrows() - 1)
    }

    /// Normalised singular values (Hankel singular values / the largest).
    pub fn singular_values(&self) -> Vec<f64> {
        let s0 = self.sigma.first().copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
        self.sigma.iter().map(|s| s / s0).collect()
    }

    /// Continuous-time poles of the order-`r` realisation (unstable ones included, as found).
    /// Discrete poles on the negative real axis (a sign flip per sample, at the Nyquist
    /// frequency) have no continuous counterpart and are left out.
    pub fn poles(&self, r: usize) -> Vec<Complex64> {
        let m = self.u.nrows();
        let r = r.min(self.max_order()).max(1);
        let o = DMatrix::from_fn(m, r, |i, j| self.u[(i, j)] * self.sigma[j].sqrt());
        let up = o.rows(0, m - 1).into_owned();
        let down = o.rows(1, m - 1).into_owned();
        let Some(ad) = super::lstsq::lstsq(&up, &down, 1e-14) else { return Vec::new() };
        let eig = ad.complex_eigenvalues();
        eig.iter()
            .filter(|l| !(l.im.abs() < 1e-12 && l.re <= 0.0))
            .map(|l| Complex64::new(l.re, l.im).ln() / self.dt)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_poles_of_damped_cosines() {
        // K = e^{-0.3 t} cos(0.9 t) + 0.5 e^{-0.6 t}: poles -0.3 +- 0.9i and -0.6
        let dt = 0.2;
        let h: Vec<f64> = (0..200)
            .map(|k| {
                let t = k as f64 * dt;
                (-0.3 * t).exp() * (0.9 * t).cos() + 0.5 * (-0.6 * t).exp()
            })
            .collect();
        let hk = Hankel::new(&h, dt);
        let mut p = hk.poles(3);
        p.sort_by(|a, b| a.im.total_cmp(&b.im));
        let want = [Complex64::new(-0.3, -0.9), Complex64::new(-0.6, 0.0), Complex64::new(-0.3, 0.9)];
        for (a, b) in p.iter().zip(want.iter()) {
            assert!((a - b).norm() < 1e-8, "{a} vs {b}");
        }
    }
}
