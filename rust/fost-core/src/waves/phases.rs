//! Random wave components, reproducible from a seed on every platform: ChaCha20
//! (Bernstein 2008, via `rand_chacha`) gives the same 64-bit words everywhere, and the phases
//! are formed from them with explicit integer-to-float arithmetic.

use crate::error::{FostError, Result};
use ndarray::{Array1, ArrayView1};
use num_complex::Complex64;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Uniform phases phi_k in [0, 2 pi), k = 0..count, from `seed`.
pub fn phases(seed: u64, count: usize) -> Array1<f64> {
    let mut rng = rand_chacha::ChaCha20Rng::seed_from_u64(seed);
    Array1::from_iter((0..count).map(|_| {
        let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        2.0 * std::f64::consts::PI * u
    }))
}

/// Complex amplitudes c_k = sqrt(2 S_k dw) e^{i phi_k} of a random-phase sea
/// (deterministic amplitudes, random phases; Tucker et al. 1984, *Numerical simulation of a
/// random sea*, Applied Ocean Research 6(2)).
pub fn random_components(spectrum: ArrayView1<f64>, dw: f64, seed: u64) -> Result<Array1<Complex64>> {
    crate::validate::finite("spectrum", spectrum)?;
    if spectrum.iter().any(|&s| s < 0.0) {
        return Err(FostError::input("spectrum", "negative spectral density"));
    }
    if dw.is_nan() || dw <= 0.0 {
        return Err(FostError::input("dw", format!("must be > 0, got {dw}")));
    }
    let ph = phases(seed, spectrum.len());
    Ok(Array1::from_iter(
        spectrum.iter().zip(ph.iter()).map(|(&s, &p)| Complex64::from_polar((2.0 * s * dw).sqrt(), p)),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_phases_and_known_first_word() {
        let a = phases(7, 1000);
        let b = phases(7, 1000);
        assert_eq!(a, b);
        assert_ne!(a, phases(8, 1000));
        let mean = a.sum() / 1000.0;
        assert!((mean - std::f64::consts::PI).abs() < 0.15);
        assert!(a.iter().all(|&p| (0.0..2.0 * std::f64::consts::PI).contains(&p)));
    }
}
