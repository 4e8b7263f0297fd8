//! Real modal (block-diagonal) realisation of a sum of exponential modes, and its responses.
//!
//! A real pole s with residue r: x' = s x + v, y = r x (impulse response r e^{s t}).
//! A complex pair sigma +- i w with K(t) = e^{sigma t} (p cos w t + q sin w t):
//!     A = [[sigma, w], [-w, sigma]], B = [1, 0]^T, C = [p, -q],
//! since e^{A t} B = e^{sigma t} [cos w t, -sin w t]^T. Every block is stable when sigma < 0.

use ndarray::{Array1, Array2};
use num_complex::Complex64;

/// One mode of a SISO kernel: a real pole or a complex-conjugate pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// r e^{s t}
    Real { s: f64, r: f64 },
    /// e^{sigma t} (p cos(w t) + q sin(w t)), w > 0
    Pair { sigma: f64, w: f64, p: f64, q: f64 },
}

impl Mode {
    /// Number of states.
    pub fn order(&self) -> usize {
        match self {
            Mode::Real { .. } => 1,
            Mode::Pair { .. } => 2,
        }
    }

    /// The impulse response at time t >= 0.
    pub fn impulse(&self, t: f64) -> f64 {
        match *self {
            Mode::Real { s, r } => r * (s * t).exp(),
            Mode::Pair { sigma, w, p, q } => (sigma * t).exp() * (p * (w * t).cos() + q * (w * t).sin()),
        }
    }

    /// int_0^inf K(t) e^{-i w t} dt = C (i w I - A)^{-1} B.
    pub fn transfer(&self, omega: f64) -> Complex64 {
        let iw = Complex64::new(0.0, omega);
        match *self {
            Mode::Real { s, r } => r / (iw - s),
            Mode::Pair { sigma, w, p, q } => {
                let z = iw - sigma;
                (p * z + q * w) / (z * z + w * w)
            }
        }
    }

    /// Decay rate (-Re of the pole).
    pub fn decay(&self) -> f64 {
        match *self {
            Mode::Real { s, .. } => -s,
            Mode::Pair { sigma, .. } => -sigma,
        }
    }
}

/// (A (m, m), B (m,), C (m,)) of a list of modes, block-diagonal.
pub fn realise(modes: &[Mode]) -> (Array2<f64>, Array1<f64>, Array1<f64>) {
    let m: usize = modes.iter().map(Mode::order).sum();
    let mut a = Array2::<f64>::zeros((m, m));
    let mut b = Array1::<f64>::zeros(m);
    let mut c = Array1::<f64>::zeros(m);
    let mut k = 0;
    for mode in modes {
        match *mode {
            Mode::Real { s, r } => {
                a[[k, k]] = s;
                b[k] = 1.0;
                c[k] = r;
                k += 1;
            }
            Mode::Pair { sigma, w, p, q } => {
                a[[k, k]] = sigma;
                a[[k, k + 1]] = w;
                a[[k + 1, k]] = -w;
                a[[k + 1, k + 1]] = sigma;
                b[k] = 1.0;
                c[k] = p;
                c[k + 1] = -q;
                k += 2;
            }
        }
    }
    (a, b, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_realisation_reproduces_the_modes() {
        let modes = [Mode::Real { s: -0.4, r: 2.0 }, Mode::Pair { sigma: -0.2, w: 1.3, p: 0.7, q: -0.4 }];
        let (a, b, c) = realise(&modes);
        // impulse response C e^{A t} B by a fine RK4 integration of x' = A x, x(0) = B
        let (dt, n) = (1e-3, 3000);
        let mut x = b.clone();
        for _ in 0..n {
            let f = |x: &Array1<f64>| a.dot(x);
            let k1 = f(&x);
            let k2 = f(&(&x + &(&k1 * (dt / 2.0))));
            let k3 = f(&(&x + &(&k2 * (dt / 2.0))));
            let k4 = f(&(&x + &(&k3 * dt)));
            x = &x + &((&k1 + &(&k2 * 2.0) + &(&k3 * 2.0) + &k4) * (dt / 6.0));
        }
        let t = dt * n as f64;
        let want: f64 = modes.iter().map(|m| m.impulse(t)).sum();
        assert!((c.dot(&x) - want).abs() < 1e-10, "{} vs {want}", c.dot(&x));
        // transfer function against the resolvent
        let w = 0.8;
        let h: Complex64 = modes.iter().map(|m| m.transfer(w)).sum();
        let want = {
            // (i w I - A)^{-1} B by Cramer on the 3x3 complex system (block structure)
            let r = 2.0 / (Complex64::new(0.4, w));
            let z = Complex64::new(0.2, w);
            let det = z * z + 1.3 * 1.3;
            let x1 = z / det;
            let x2 = -1.3 / det;
            r + 0.7 * x1 + 0.4 * x2
        };
        assert!((h - want).norm() < 1e-14);
    }
}
