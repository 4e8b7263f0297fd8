//! sin and cos of one angle together, for the body rotations of every RK4 stage.
//!
//! glibc's `sincos` saves, sets and restores the floating-point rounding mode on every call
//! (`libc_feholdsetround_sse_ctx`), which cost more than the polynomials themselves in the
//! stage evaluation of moored bodies (6 % of the solid FOST's run). These are the `libm` crate's
//! (a Rust port of musl's, which carries fdlibm 5.3's method: a Cody-Waite reduction by pi/2 in
//! 33-bit pieces, then minimax polynomials of degree 13 and 14 on [-pi/4, pi/4], each result
//! below one ulp of error; Sun Microsystems, fdlibm `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`),
//! which round in whatever mode is set: nearest, as Rust code always runs.

/// (sin x, cos x), each within one ulp of the exact value (fdlibm's bound), equal to the
/// standard library's to within one ulp.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// [`sin_cos`] of three angles (a body's roll, pitch, yaw).
#[inline(always)]
pub fn sin_cos3(x: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let (s0, c0) = sin_cos(x[0]);
    let (s1, c1) = sin_cos(x[1]);
    let (s2, c2) = sin_cos(x[2]);
    ([s0, s1, s2], [c0, c1, c2])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in ulps (of the larger magnitude) between two finite doubles.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let big = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        // 2^e of the larger magnitude, times 2^-52
        let ulp = f64::from_bits((big.to_bits() >> 52) << 52) * f64::EPSILON;
        (a - b).abs() / ulp
    }

    /// Exact values: sin 0 = 0, cos 0 = 1, and the angles whose sine or cosine is a rational
    /// or a known surd: the arguments are the doubles nearest k pi / 6, whose rounding (half an
    /// ulp of x, at most 2.2e-16 here) moves the answer by at most that, plus the answer's own
    /// rounding (1.1e-16): 3.3e-16 in all.
    #[test]
    fn exact_values() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        let pi = std::f64::consts::PI;
        for (x, s, c) in [
            (pi / 6.0, 0.5, 0.75f64.sqrt()),
            (pi / 4.0, 0.5f64.sqrt(), 0.5f64.sqrt()),
            (pi / 3.0, 0.75f64.sqrt(), 0.5),
            (pi / 2.0, 1.0, 0.0),
            (pi, 0.0, -1.0),
            (-2.0 * pi / 3.0, -(0.75f64.sqrt()), -0.5),
        ] {
            let (ss, cc) = sin_cos(x);
            assert!((ss - s).abs() <= 3.3e-16 && (cc - c).abs() <= 3.3e-16, "{x}: {ss} {cc}");
        }
    }

    /// Within one ulp of the standard library's sin and cos (both are faithful, below one ulp
    /// of the exact value, so they can differ by one ulp at most) over a dense grid of
    /// |x| <= 4 pi (every rotation angle), around the multiples of pi/2 where the reduction
    /// cancels, and at large arguments up to 1e6 rad; and equal to them bit for bit in at least
    /// 90 % of the grid (94 % measured: glibc rounds correctly more often).
    #[test]
    fn within_one_ulp_of_std() {
        let mut worst: f64 = 0.0;
        let mut equal = 0usize;
        let m = 400_000;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (ss, cs) = x.sin_cos();
            let e = ulps(s, ss).max(ulps(c, cs));
            worst = worst.max(e);
            assert!(e <= 1.0, "x = {x:e}: sin {s:e} vs {ss:e}, cos {c:e} vs {cs:e}");
            e == 0.0
        };
        for i in -m..=m {
            let x = i as f64 * (4.0 * std::f64::consts::PI / m as f64);
            equal += check(x) as usize;
        }
        assert!(equal as f64 > 0.9 * (2 * m + 1) as f64, "{equal} equal of {}", 2 * m + 1);
        for k in -2000..=2000 {
            let x0 = k as f64 * std::f64::consts::FRAC_PI_2;
            let mut x = x0;
            for _ in 0..40 {
                check(x);
                x = f64::from_bits(x.to_bits() + 1);
            }
            for d in [1e-3, 1e-6, 1e-9, 1e-12] {
                check(x0 + d);
                check(x0 - d);
            }
        }
        let mut x = 1.0;
        while x < 1e6 {
            check(x);
            check(-x);
            x *= 1.000_37;
        }
        for x in [1e-300, 1e-20, 1e-9, 3e6, 1e300] {
            check(x);
        }
        for i in 0..20_000 {
            let t = i as f64 * 1e-3;
            let x = [0.8 * (1.3 * t).sin(), 0.3 * (0.7 * t).cos(), 2.0 * (0.1 * t).sin()];
            let (s, c) = sin_cos3(x);
            for d in 0..3 {
                assert_eq!((s[d].to_bits(), c[d].to_bits()), (sin_cos(x[d]).0.to_bits(), sin_cos(x[d]).1.to_bits()));
            }
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        assert!(worst <= 1.0);
    }
}
