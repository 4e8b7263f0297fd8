//! sin and cos of one angle together, inlined, for the body rotations of every RK4 stage.
//!
//! glibc's `sincos` saves, sets and restores the floating-point rounding mode on every call
//! (`libc_feholdsetround_sse_ctx`), which cost more than the polynomials themselves in the
//! stage evaluation of moored bodies. This is the fdlibm method as musl libc carries it
//! (Sun Microsystems, fdlibm 5.3, `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`; musl 1.2
//! `src/math/__sin.c`, `__cos.c`, `__rem_pio2.c`): a Cody-Waite reduction
//! x = n pi/2 + (y0 + y1) with pi/2 split into 33-bit pieces, then minimax polynomials on
//! [-pi/4, pi/4] (sin: degree 13, |error| < 2^-58; cos: degree 14, |error| < 2^-58, fdlibm's
//! own bounds), each result below one ulp of error. Arguments past 2^20 pi/2 (no rotation
//! angle) go to the standard library.

/// fdlibm `__kernel_sin` coefficients (k_sin.c; the bit patterns of its hex comments, its
/// decimals beside): sin x ~ x + S1 x^3 + ... + S6 x^13.
const S1: f64 = f64::from_bits(0xBFC5555555555549); // -1.66666666666666324348e-1
const S2: f64 = f64::from_bits(0x3F8111111110F8A6); // 8.33333333332248946124e-3
const S3: f64 = f64::from_bits(0xBF2A01A019C161D5); // -1.98412698298579493134e-4
const S4: f64 = f64::from_bits(0x3EC71DE357B1FE7D); // 2.75573137070700676789e-6
const S5: f64 = f64::from_bits(0xBE5AE5E68A2B9CEB); // -2.50507602534068634195e-8
const S6: f64 = f64::from_bits(0x3DE5D93A5ACFD57C); // 1.58969099521155010221e-10

/// fdlibm `__kernel_cos` coefficients (k_cos.c): cos x ~ 1 - x^2/2 + C1 x^4 + ... + C6 x^14.
const C1: f64 = f64::from_bits(0x3FA555555555554C); // 4.16666666666666019037e-2
const C2: f64 = f64::from_bits(0xBF56C16C16C15177); // -1.38888888888741095749e-3
const C3: f64 = f64::from_bits(0x3EFA01A019CB1590); // 2.48015872894767294178e-5
const C4: f64 = f64::from_bits(0xBE927E4F809C52AD); // -2.75573143513906633035e-7
const C5: f64 = f64::from_bits(0x3E21EE9EBDB4B1C4); // 2.08757232129817482790e-9
const C6: f64 = f64::from_bits(0xBDA8FAE9BE8838D4); // -1.13596475577881948265e-11

/// 2/pi and pi/2 in pieces of 33 bits (e_rem_pio2.c): pio2_1 + pio2_2 + pio2_3 + pio2_3t.
const INV_PIO2: f64 = f64::from_bits(0x3FE45F306DC9C883); // 6.36619772367581382433e-1
const PIO2_1: f64 = f64::from_bits(0x3FF921FB54400000); // 1.57079632673412561417e0
const PIO2_1T: f64 = f64::from_bits(0x3DD0B4611A626331); // 6.07710050650619224932e-11
const PIO2_2: f64 = f64::from_bits(0x3DD0B4611A600000); // 6.0771005063039659766e-11
const PIO2_2T: f64 = f64::from_bits(0x3BA3198A2E037073); // 2.02226624879595063152e-21
const PIO2_3: f64 = f64::from_bits(0x3BA3198A2E000000); // 2.0222662487111664558e-21
const PIO2_3T: f64 = f64::from_bits(0x397B839A252049C1); // 8.4784276603688995693e-32

/// sin(x + y) for |x| <= pi/4, |y| << |x| (the tail of the reduction), `__sin` of musl.
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| <= pi/4, `__cos` of musl (1 - x^2/2 in two parts, so that its rounding
/// error stays below half an ulp).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// x = n pi/2 + (y0 + y1) for |x| < 2^20 pi/2: the medium case of `__rem_pio2` (up to three
/// Cody-Waite steps, taken only where the first cancels bits).
#[inline(always)]
fn reduce(x: f64) -> (i64, f64, f64) {
    // Round to nearest integer by adding 1.5 2^52 (no FMA contraction: Rust never fuses).
    let toint = 1.5 / f64::EPSILON;
    let f = (x * INV_PIO2 + toint) - toint;
    let n = f as i64;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = (x.to_bits() >> 52) as i64 & 0x7ff;
    let ey = (y0.to_bits() >> 52) as i64 & 0x7ff;
    if ex - ey > 16 {
        // 2nd step, good to 118 bits
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        let ey = (y0.to_bits() >> 52) as i64 & 0x7ff;
        if ex - ey > 49 {
            // 3rd step, 151 bits
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// (sin x, cos x), each within one ulp of the exact value (fdlibm's bound), equal to the
/// standard library's to within one ulp.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let a = x.abs();
    if a <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if a >= 1_647_099.0 || a.is_nan() {
        // 2^20 pi/2: beyond the medium reduction (and NaN, infinity)
        return x.sin_cos();
    }
    let (n, y0, y1) = reduce(x);
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// [`sin_cos`] of three angles (a body's roll, pitch, yaw), bit for bit: where all three lie
/// in [-pi/4, pi/4] (no reduction) the two polynomials run on the three (four) lanes side by
/// side, which vectorises and overlaps instead of chaining six evaluations.
#[inline(always)]
pub fn sin_cos3(x: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let q = std::f64::consts::FRAC_PI_4;
    if x[0].abs() <= q && x[1].abs() <= q && x[2].abs() <= q {
        let a = [x[0], x[1], x[2], 0.0];
        let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
        for i in 0..4 {
            s[i] = kernel_sin(a[i], 0.0);
            c[i] = kernel_cos(a[i], 0.0);
        }
        return ([s[0], s[1], s[2]], [c[0], c[1], c[2]]);
    }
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
