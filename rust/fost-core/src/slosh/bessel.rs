//! Bessel functions needed by the circular tank: J0, J1 (by their integral representation), the
//! zeros of J1' (the sloshing wave numbers of an upright cylinder), and the ratio I1 / I1' of the
//! modified Bessel function (its rigid-lid inertia).
//!
//! References: Abramowitz & Stegun (1964), *Handbook of Mathematical Functions*: integral
//! representation 9.1.21, recurrences 9.1.27, McMahon's expansion of the zeros of J'_nu 9.5.13,
//! series 9.6.10 and asymptotic expansion 9.7.1 of I_nu.

/// J_n(x) for n = 0 or 1 from Bessel's integral J_n(x) = (1/pi) int_0^pi cos(n t - x sin t) dt
/// (A&S 9.1.21). The integrand is smooth and 2 pi-periodic, so the trapezoidal rule converges
/// exponentially once the number of points exceeds about |x| (tested to 1e-14 against series and
/// tabulated values).
pub fn bessel_j(n: u32, x: f64) -> f64 {
    let m = (2.0 * x.abs()) as usize + 64;
    let h = std::f64::consts::PI / m as f64;
    let nf = n as f64;
    let f = |t: f64| (nf * t - x * t.sin()).cos();
    // Trapezoid on [0, pi]: end points with weight 1/2.
    let mut s = 0.5 * (f(0.0) + f(std::f64::consts::PI));
    for k in 1..m {
        s += f(k as f64 * h);
    }
    s * h / std::f64::consts::PI
}

/// J1'(x) = J0(x) - J1(x)/x (A&S 9.1.27).
pub fn bessel_j1_prime(x: f64) -> f64 {
    bessel_j(0, x) - bessel_j(1, x) / x
}

/// McMahon's asymptotic expansion of the s-th positive zero of J1' (A&S 9.5.13 with nu = 1,
/// mu = 4 nu^2 = 4, beta' = (s + nu/2 - 3/4) pi): accurate to better than 1e-11 for s >= 30.
pub fn j1_prime_zero_mcmahon(s: usize) -> f64 {
    let mu = 4.0;
    let b = (s as f64 - 0.25) * std::f64::consts::PI;
    let b8 = 8.0 * b;
    b - (mu + 3.0) / b8
        - 4.0 * (7.0 * mu * mu + 82.0 * mu - 9.0) / (3.0 * b8.powi(3))
        - 32.0 * (83.0 * mu.powi(3) + 2075.0 * mu * mu - 3039.0 * mu + 3537.0) / (15.0 * b8.powi(5))
}

/// The first `n` positive zeros xi_s of J1' (xi_1 = 1.8412, the first antisymmetric sloshing
/// mode of an upright circular cylinder). Zeros below s = 30 are refined by Newton's method on
/// J1' with J1'' = -J1'/x - (1 - 1/x^2) J1 (Bessel's equation), started from McMahon's expansion;
/// beyond, McMahon's expansion is already exact to the precision used.
pub fn j1_prime_zeros(n: usize) -> Vec<f64> {
    (1..=n)
        .map(|s| {
            let mut x = j1_prime_zero_mcmahon(s);
            if s < 30 {
                for _ in 0..50 {
                    let j1 = bessel_j(1, x);
                    let d1 = bessel_j(0, x) - j1 / x;
                    let d2 = -d1 / x - (1.0 - 1.0 / (x * x)) * j1;
                    let step = d1 / d2;
                    x -= step;
                    if step.abs() < 1e-15 * x {
                        break;
                    }
                }
            }
            x
        })
        .collect()
}

/// Exponentially scaled modified Bessel functions (e^{-x} I0(x), e^{-x} I1(x)) for x >= 0:
/// power series (A&S 9.6.10, all terms positive, no cancellation) for x <= 25, the asymptotic
/// expansion (A&S 9.7.1) beyond, where its smallest term is below 1e-16.
fn scaled_i01(x: f64) -> (f64, f64) {
    if x <= 25.0 {
        scaled_i01_series(x)
    } else {
        scaled_i01_asymptotic(x)
    }
}

fn scaled_i01_series(x: f64) -> (f64, f64) {
    let q = 0.25 * x * x;
    let (mut t0, mut t1) = (1.0, 0.5 * x);
    let (mut s0, mut s1) = (t0, t1);
    for k in 1..300 {
        let kf = k as f64;
        t0 *= q / (kf * kf);
        t1 *= q / (kf * (kf + 1.0));
        s0 += t0;
        s1 += t1;
        if t0 < 1e-17 * s0 && t1 < 1e-17 * s1 {
            break;
        }
    }
    let e = (-x).exp();
    (s0 * e, s1 * e)
}

fn scaled_i01_asymptotic(x: f64) -> (f64, f64) {
    let asym = |nu: f64| {
        let mu = 4.0 * nu * nu;
        let (mut term, mut sum) = (1.0, 1.0);
        for k in 1..30 {
            let kf = k as f64;
            term *= -(mu - (2.0 * kf - 1.0).powi(2)) / (kf * 8.0 * x);
            sum += term;
            if term.abs() < 1e-17 {
                break;
            }
        }
        sum / (2.0 * std::f64::consts::PI * x).sqrt()
    };
    (asym(0.0), asym(1.0))
}

/// I1(x) / I1'(x) for x > 0, with I1' = I0 - I1/x (A&S 9.6.26); tends to 1 as x -> inf.
pub fn i1_over_i1_prime(x: f64) -> f64 {
    let (i0, i1) = scaled_i01(x);
    i1 / (i0 - i1 / x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Power series of J_n (A&S 9.1.10), an independent check for moderate x.
    fn j_series(n: u32, x: f64) -> f64 {
        let mut term = (0.5 * x).powi(n as i32) / (1..=n).map(f64::from).product::<f64>();
        let mut sum = term;
        for k in 1..80 {
            let kf = k as f64;
            term *= -0.25 * x * x / (kf * (kf + n as f64));
            sum += term;
        }
        sum
    }

    #[test]
    fn integral_representation_matches_series() {
        for &x in &[0.1, 1.0, 2.5, 5.0, 9.0] {
            for n in 0..2 {
                assert!((bessel_j(n, x) - j_series(n, x)).abs() < 1e-13, "J{n}({x})");
            }
        }
        // A&S Table 9.1: J0(10) = -0.2459357645, J1(10) = 0.0434727462.
        assert!((bessel_j(0, 10.0) + 0.245_935_764_5).abs() < 1e-10);
        assert!((bessel_j(1, 10.0) - 0.043_472_746_2).abs() < 1e-10);
    }

    /// A&S Table 9.5 gives j'_{1,s} = 1.84118, 5.33144, 8.53632, 11.70600, 14.86359.
    #[test]
    fn zeros_of_j1_prime_match_the_table_and_vanish() {
        let z = j1_prime_zeros(60);
        let table = [1.841_18, 5.331_44, 8.536_32, 11.706_00, 14.863_59];
        for (a, b) in z.iter().zip(table) {
            assert!((a - b).abs() < 6e-6, "{a} vs {b}");
        }
        for &x in &z {
            assert!(bessel_j1_prime(x).abs() < 1e-12, "J1'({x}) = {}", bessel_j1_prime(x));
        }
        // Zeros are simple and interlace: spacing tends to pi.
        assert!((z[59] - z[58] - std::f64::consts::PI).abs() < 1e-3);
    }

    #[test]
    fn mcmahon_is_exact_where_it_takes_over() {
        // Newton from McMahon's start at s = 30..40 moves it by less than 1e-11.
        for s in 30..40 {
            let mut x = j1_prime_zero_mcmahon(s);
            let x0 = x;
            for _ in 0..5 {
                let j1 = bessel_j(1, x);
                let d1 = bessel_j(0, x) - j1 / x;
                let d2 = -d1 / x - (1.0 - 1.0 / (x * x)) * j1;
                x -= d1 / d2;
            }
            assert!((x - x0).abs() < 1e-11, "s = {s}: {x} vs {x0}");
        }
    }

    #[test]
    fn modified_bessel_ratio_is_continuous_and_tends_to_one() {
        // The series (exact in exact arithmetic, all terms positive) and the asymptotic branch
        // agree where they meet and beyond.
        for &x in &[25.0, 30.0, 40.0] {
            let (a0, a1) = scaled_i01_series(x);
            let (b0, b1) = scaled_i01_asymptotic(x);
            assert!((a0 / b0 - 1.0).abs() < 1e-13 && (a1 / b1 - 1.0).abs() < 1e-13, "x = {x}");
        }
        // Small x: I1/I1' -> x (I1 ~ x/2, I1' ~ 1/2); large x: -> 1.
        assert!((i1_over_i1_prime(1e-4) - 1e-4).abs() < 1e-11);
        assert!((i1_over_i1_prime(1e4) - 1.0).abs() < 1e-3);
        // A&S Table 9.8: I0(1) = 1.266065878, I1(1) = 0.565159104 (scaled by e^-1).
        let (i0, i1) = scaled_i01(1.0);
        assert!((i0 - 0.465_759_607_6).abs() < 1e-10 && (i1 - 0.207_910_415_3).abs() < 1e-10);
    }
}
