//! The radiation memory integral mu(t) = int_0^t K(t - s) v(s) ds (Cummins 1962), evaluated at
//! every Runge-Kutta stage of a fixed-step integrator.
//!
//! # Discretisation (consistent at every stage)
//! With history velocities v_j = v(j h) accepted up to step k and a stage at tau = t_k + c h
//! (c = 0, 1/2, 1) whose own velocity is v_s, the trapezoid rule over [0, t_k] on the step grid
//! plus one trapezoid over the newest interval [t_k, tau] gives
//!
//! mu(tau) = h S_c(k) - (h/2) K(t_k + c h) v_0 - (1 - c)(h/2) K(c h) v_k + (c h / 2) K(0) v_s,
//!
//! with S_c(k) = sum_{l=0}^{k} K(l h + c h) v_{k-l}. S_c(k) depends only on accepted velocities,
//! so it is computed once per step (for the three values of c, i.e. the kernel resampled on the
//! dt/2 grid; S_0(k) = K(0) v_k + S_1(k - 1) exactly, so only c = 1/2 and c = 1 are convolved); the stage's own velocity enters only through the K(0) term, so no stage is lagged
//! or frozen.
//!
//! # End correction at lag 0
//! The trapezoid rule errs by -(h^2/12) (f'(b) - f'(a)) + O(h^4) (Euler-Maclaurin; Davis &
//! Rabinowitz, *Methods of Numerical Integration*, 1984, sec. 2.9). Here f(s) = K(s) v(tau - s)
//! and f'(0) = K'(0) v(tau) - K(0) v'(tau) at the lag-0 end (the same at every stage: the
//! newest sub-interval of width c h carries c^2 of it, the rest 1 - c^2); the far end, where
//! the kernel has decayed or the run started from rest, is left out. So
//!
//! mu(tau) = trapezoid + (h^2/12) K'(0) v_s - (h^2/12) K(0) v_s',
//!
//! the first term added here at every stage, the second a constant correction of the mass
//! matrix, M + A_inf - (h^2/12) K(0) ([`MemoryKernel::mass_correction`], which the system
//! applies). A lightly damped mode feels the difference: for the OC3 spar's slow surge,
//! (h^2/12) K'(0) = -107 N s/m at h = 0.05 s against a radiation damping of 2.3 N s/m at its
//! natural frequency, so an uncorrected run decays its surge transient too fast (surge std 0.6 %
//! low in a 30-minute run). K'(0) is taken from the kernel's own samples by the one-sided
//! second-order difference.
//!
//! # Sub-linear cost (non-uniformly partitioned convolution)
//! S_c(k) is split into a direct head, lags l < H summed directly every step, and levels
//! i = 1, 2, ... of block size B_i (powers of two, growing), level i holding the lags
//! a_i <= l < a_i + P_i B_i in P_i partitions of B_i lags (a_1 = H, a_{i+1} = a_i + P_i B_i, the
//! last level padded with zero taps beyond the kernel). Level i computes its part of S_c for a
//! whole block of B_i steps k0 .. k0 + B_i - 1 (k0 a multiple of B_i) when the block starts, by
//! overlap-save FFT convolution of size 2 B_i with a frequency-domain delay line (Stockham 1966,
//! *High-speed convolution and correlation*, AFIPS; Gardner 1995, *Efficient convolution
//! without input-output delay*, J. Audio Eng. Soc. 43(3); Garcia 2002, *Optimal filter
//! partition for efficient convolution with short input/output delay*, AES 113th convention;
//! Wefers 2015, *Partitioned convolution algorithms for real-time auralization*, ch. 5-6).
//!
//! Causality: the output at step k0 + r (r < B_i) needs v_{k0 + r - l} for l >= a_i, at most
//! v_{k0 + B_i - 1 - a_i}, which is accepted by step k0 when a_i >= B_i - 1; the plans keep
//! a_i >= B_i and a_i a multiple of B_i, so partition q of level i (lags a_i + q B_i ..) needs
//! exactly the input blocks j - 1 and j of B_i samples (block j = samples j B_i .. j B_i + B_i - 1)
//! with j = k0 / B_i - a_i / B_i - q <= k0 / B_i - 1: the segment spectrum X_j, which was
//! computed at the start of block j + 1 <= k0 / B_i and kept in the delay line
//! (a_i / B_i + P_i - 1 spectra deep). Samples before the run's start are zero, so a segment with
//! j < 0 is skipped and X_0 holds block 0 after a zero block. Every level adds its block of
//! outputs into one ring of the largest block's length (read and cleared at each step), so a
//! step reads one value per DOF and shift whatever the number of levels.
//!
//! Cost per non-zero DOF pair and step (both convolved shifts): 4 H flops for the head,
//! 16 P_i (B_i + 1) / B_i for the spectral products of level i, and per DOF one forward and
//! two inverse real FFTs of size 2 B_i per block of level i. [`MemoryKernel::new`] chooses H,
//! the B_i and the P_i that minimise this cost (a small dynamic programme over powers of two,
//! the direct sum and the uniform partition among the candidates): for a 60 s kernel at
//! h = 0.05 s (L = 1201 lags) and 36 pairs it picks a head of 16 lags and blocks of 16, 64 and
//! 256, about 300 flops per pair and step against about 570 for the uniform B = 64.
//! Only the non-zero pairs are computed. The AVX2 and portable paths run the same operations in
//! the same order (no FMA contraction), so results are identical on every CPU.

use crate::error::{FostError, Result};
use ndarray::{ArrayView1, ArrayView3};
use num_complex::Complex64;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::collections::HashMap;
use std::sync::Arc;

/// A partition plan: the direct head length H and the levels (block B_i, first lag a_i, parts
/// P_i), a_1 = H, a_{i+1} = a_i + P_i B_i (module docs).
#[derive(Debug, Clone, PartialEq)]
struct Plan {
    head: usize,
    levels: Vec<(usize, usize, usize)>,
}

impl Plan {
    /// The direct sum over all `lags`.
    fn direct(lags: usize) -> Self {
        Plan { head: lags, levels: Vec::new() }
    }

    /// Today's uniform partition of block `b` (direct when the kernel is shorter than 2 b).
    fn uniform(lags: usize, b: usize) -> Self {
        if lags > 2 * b {
            Plan { head: b, levels: vec![(b, b, (lags - b).div_ceil(b))] }
        } else {
            Plan::direct(lags)
        }
    }

    /// Check the conditions of the module docs (causality and alignment, contiguous levels
    /// covering every lag).
    fn check(&self, lags: usize) -> Result<()> {
        let bad = |why: &str| Err(FostError::input("block", format!("partition plan {self:?}: {why}")));
        let mut a = self.head;
        let mut prev = 0;
        for &(b, off, parts) in &self.levels {
            if off != a
                || b == 0
                || !b.is_power_of_two()
                || off < b
                || !off.is_multiple_of(b)
                || parts == 0
                || b <= prev
            {
                return bad("levels must follow each other, a_i a multiple of B_i, a_i >= B_i, B_i growing");
            }
            a = off + parts * b;
            prev = b;
        }
        if a < lags || (self.levels.is_empty() && a != lags) {
            return bad("the levels do not cover the kernel");
        }
        if let Some(&(b, off, parts)) = self.levels.last() {
            if off + (parts - 1) * b >= lags {
                return bad("the last partition holds no lag");
            }
        }
        Ok(())
    }

    /// Cost per step in flop-equivalents (module docs) for `np` pairs and `nfft` real FFTs per
    /// block (one forward per input DOF, two inverse per output DOF).
    fn cost(&self, np: usize, nfft: usize) -> f64 {
        4.0 * np as f64 * self.head as f64
            + self.levels.iter().map(|&(b, _, parts)| level_cost(b, parts, np, nfft)).sum::<f64>()
    }

    /// The plan of least [`Plan::cost`] for `lags` lags (module docs).
    fn optimal(lags: usize, np: usize, nfft: usize) -> Self {
        let mut best = Plan::direct(lags);
        let mut best_cost = best.cost(np, nfft);
        let mut memo = HashMap::new();
        let mut head = 4;
        while 2 * head < lags && head <= MAX_BLOCK {
            let (c, levels) = cover(head, 4, lags, np, nfft, &mut memo);
            let c = c + 4.0 * np as f64 * head as f64;
            if c < best_cost {
                best_cost = c;
                best = Plan { head, levels };
            }
            head *= 2;
        }
        best
    }
}

/// Largest block size considered by [`Plan::optimal`].
const MAX_BLOCK: usize = 4096;
/// Most partitions on a level that is not the last, for [`Plan::optimal`].
const MAX_INNER_PARTS: usize = 32;
/// Fixed cost of one FFT call and its copies in flop-equivalents: a rough figure, with which the
/// model ranks the plans timed by `tests::plan_timing` (the fully coupled hull's kernel) in
/// about the order measured and picks the fastest of them.
const FFT_CALL: f64 = 400.0;

/// Cost per step of one level (module docs): spectral products of both convolved shifts and
/// `nfft` real FFTs of size 2 B (about 2.5 N log2 N flops each; Frigo & Johnson 2005, *The
/// design and implementation of FFTW3*, Proc. IEEE 93(2)) per block of B steps.
fn level_cost(b: usize, parts: usize, np: usize, nfft: usize) -> f64 {
    let products = 16.0 * np as f64 * parts as f64 * (b + 1) as f64;
    let m = 2.0 * b as f64;
    let ffts = nfft as f64 * (FFT_CALL + 2.5 * m * m.log2());
    (products + ffts) / b as f64
}

/// The cheapest levels covering lags a .. lags with blocks of at least `bmin` (a power of two),
/// the first starting at a: (cost per step, levels). Memoised on (a, bmin).
#[allow(clippy::type_complexity)]
fn cover(
    a: usize,
    bmin: usize,
    lags: usize,
    np: usize,
    nfft: usize,
    memo: &mut HashMap<(usize, usize), (f64, Vec<(usize, usize, usize)>)>,
) -> (f64, Vec<(usize, usize, usize)>) {
    if let Some(hit) = memo.get(&(a, bmin)) {
        return hit.clone();
    }
    let mut best = (f64::INFINITY, Vec::new());
    let mut b = bmin;
    while b <= a && b <= MAX_BLOCK {
        if a.is_multiple_of(b) {
            // The last level.
            let parts = (lags - a).div_ceil(b);
            let c = level_cost(b, parts, np, nfft);
            if c < best.0 {
                best = (c, vec![(b, a, parts)]);
            }
            // A level of `parts` partitions, then larger blocks.
            for parts in 1..=MAX_INNER_PARTS {
                let next = a + parts * b;
                if next >= lags {
                    break;
                }
                let (rest, levels) = cover(next, 2 * b, lags, np, nfft, memo);
                let c = level_cost(b, parts, np, nfft) + rest;
                if c < best.0 {
                    best = (c, [vec![(b, a, parts)], levels].concat());
                }
            }
        }
        b *= 2;
    }
    memo.insert((a, bmin), best.clone());
    best
}

/// One level of the partitioned convolution (module docs).
struct Level {
    block: usize,
    offset: usize,
    parts: usize,
    /// Depth of the frequency-domain delay line: offset / block + parts - 1 spectra.
    slots: usize,
    /// Partition spectra, real and imaginary parts apart (so the products vectorise):
    /// [pair][part q][shift c = 1/2, 1][B + 1]; part q holds lags offset + q B .. offset + (q+1) B.
    spectra_re: Vec<f64>,
    spectra_im: Vec<f64>,
    fwd: Arc<dyn RealToComplex<f64>>,
    inv: Arc<dyn ComplexToReal<f64>>,
}

/// The kernel prepared for one time step: resampled taps and partition spectra (immutable).
pub struct MemoryKernel {
    n: usize,
    h: f64,
    pairs: Vec<(usize, usize)>,
    /// DOFs that are a column (input) or a row (output) of some pair.
    cols: Vec<usize>,
    rows: Vec<usize>,
    lags: usize,
    /// Length of the ring of level outputs: the largest block (1 without levels).
    ring: usize,
    /// Number of partitions over all levels (0: direct sum).
    parts: usize,
    /// Direct head length H.
    near_len: usize,
    levels: Vec<Level>,
    /// K(0) per pair.
    k0: Vec<f64>,
    /// Stage factors c h / 2 K(0) + (h^2/12) K'(0): [shift][pair].
    stage_gain: Vec<f64>,
    /// The newest-interval factors (1 - c) h / 2 K(c h): [shift c = 0, 1/2][pair].
    newest: Vec<f64>,
    /// Full taps K(l h + c_s h): [shift s][pair][lag l], l < lags.
    taps: Vec<f64>,
    /// Near taps, oldest lag first: [shift s][pair][near_len - 1 - l], l < near_len.
    near: Vec<f64>,
}

impl std::fmt::Debug for MemoryKernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let levels: Vec<_> = self.levels.iter().map(|l| (l.block, l.offset, l.parts)).collect();
        f.debug_struct("MemoryKernel")
            .field("n", &self.n)
            .field("h", &self.h)
            .field("pairs", &self.pairs)
            .field("lags", &self.lags)
            .field("head", &self.near_len)
            .field("levels", &levels)
            .field("parts", &self.parts)
            .finish()
    }
}
/// The dot products a . x and b . x in one pass over x (the c = 1/2 and c = 1 taps share the
/// velocity history), each with four independent accumulators (lets the compiler use SIMD and
/// hides the floating-point add latency).
#[inline(always)]
fn dot2(a: &[f64], b: &[f64], x: &[f64]) -> (f64, f64) {
    let (ca, cb, cx) = (a.chunks_exact(4), b.chunks_exact(4), x.chunks_exact(4));
    let (ra, rb, rx) = (ca.remainder(), cb.remainder(), cx.remainder());
    let (mut acc_a, mut acc_b) = ([0.0; 4], [0.0; 4]);
    for ((p, q), y) in ca.zip(cb).zip(cx) {
        for l in 0..4 {
            acc_a[l] += p[l] * y[l];
            acc_b[l] += q[l] * y[l];
        }
    }
    let mut sa = (acc_a[0] + acc_a[1]) + (acc_a[2] + acc_a[3]);
    let mut sb = (acc_b[0] + acc_b[1]) + (acc_b[2] + acc_b[3]);
    for ((p, q), y) in ra.iter().zip(rb).zip(rx) {
        sa += p * y;
        sb += q * y;
    }
    (sa, sb)
}

/// [`dot2`] with AVX2 intrinsics: the same products and sums in the same order (lane l of each
/// accumulator is acc[l] of `dot2`, no FMA), so the results are identical bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn dot2_avx2(a: &[f64], b: &[f64], x: &[f64]) -> (f64, f64) {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let m = x.len();
    assert!(a.len() == m && b.len() == m);
    let whole = m / 4 * 4;
    let (mut va, mut vb) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let mut l = 0;
    while l < whole {
        // SAFETY: l + 4 <= m = the length of a, b and x (asserted above).
        unsafe {
            let xv = _mm256_loadu_pd(x.as_ptr().add(l));
            va = _mm256_add_pd(va, _mm256_mul_pd(_mm256_loadu_pd(a.as_ptr().add(l)), xv));
            vb = _mm256_add_pd(vb, _mm256_mul_pd(_mm256_loadu_pd(b.as_ptr().add(l)), xv));
        }
        l += 4;
    }
    let (mut acc_a, mut acc_b) = ([0.0; 4], [0.0; 4]);
    // SAFETY: each array holds four f64.
    unsafe {
        _mm256_storeu_pd(acc_a.as_mut_ptr(), va);
        _mm256_storeu_pd(acc_b.as_mut_ptr(), vb);
    }
    let mut sa = (acc_a[0] + acc_a[1]) + (acc_a[2] + acc_a[3]);
    let mut sb = (acc_b[0] + acc_b[1]) + (acc_b[2] + acc_b[3]);
    for ((p, q), y) in a[whole..].iter().zip(&b[whole..]).zip(&x[whole..]) {
        sa += p * y;
        sb += q * y;
    }
    (sa, sb)
}

/// The complex products of one spectrum X = (xr, xi) with two kernel spectra H1, H2 added to
/// two accumulators: acc1 += X H1, acc2 += X H2 (real and imaginary parts apart, so the loop
/// vectorises), `x` = [xr, xi, h1r, h1i, h2r, h2i], `acc` = [acc1r, acc1i, acc2r, acc2i].
#[inline(always)]
fn cmac2(x: [&[f64]; 6], acc: [&mut [f64]; 4]) {
    let [xr, xi, h1r, h1i, h2r, h2i] = x;
    let [acc1r, acc1i, acc2r, acc2i] = acc;
    for f in 0..xr.len() {
        let (x_re, x_im) = (xr[f], xi[f]);
        acc1r[f] += x_re * h1r[f] - x_im * h1i[f];
        acc1i[f] += x_re * h1i[f] + x_im * h1r[f];
        acc2r[f] += x_re * h2r[f] - x_im * h2i[f];
        acc2i[f] += x_re * h2i[f] + x_im * h2r[f];
    }
}

/// [`cmac2`] with AVX2 intrinsics, four bins at a time: per bin the same products, differences,
/// sums and order (no FMA), so the results are identical bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn cmac2_avx2(x: [&[f64]; 6], acc: [&mut [f64]; 4]) {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_storeu_pd, _mm256_sub_pd};
    let m = x[0].len();
    assert!(x.iter().all(|s| s.len() == m) && acc.iter().all(|s| s.len() == m));
    let whole = m / 4 * 4;
    let [pxr, pxi, ph1r, ph1i, ph2r, ph2i] = x.map(<[f64]>::as_ptr);
    let [a1r, a1i, a2r, a2i] = acc;
    let (p1r, p1i, p2r, p2i) = (a1r.as_mut_ptr(), a1i.as_mut_ptr(), a2r.as_mut_ptr(), a2i.as_mut_ptr());
    let mut f = 0;
    while f < whole {
        // SAFETY: f + 4 <= m = the length of every slice (asserted above); the four
        // accumulators are distinct &mut slices.
        unsafe {
            let (x_re, x_im) = (_mm256_loadu_pd(pxr.add(f)), _mm256_loadu_pd(pxi.add(f)));
            let (g1r, g1i) = (_mm256_loadu_pd(ph1r.add(f)), _mm256_loadu_pd(ph1i.add(f)));
            let (g2r, g2i) = (_mm256_loadu_pd(ph2r.add(f)), _mm256_loadu_pd(ph2i.add(f)));
            let t1r = _mm256_sub_pd(_mm256_mul_pd(x_re, g1r), _mm256_mul_pd(x_im, g1i));
            let t1i = _mm256_add_pd(_mm256_mul_pd(x_re, g1i), _mm256_mul_pd(x_im, g1r));
            let t2r = _mm256_sub_pd(_mm256_mul_pd(x_re, g2r), _mm256_mul_pd(x_im, g2i));
            let t2i = _mm256_add_pd(_mm256_mul_pd(x_re, g2i), _mm256_mul_pd(x_im, g2r));
            _mm256_storeu_pd(p1r.add(f), _mm256_add_pd(_mm256_loadu_pd(p1r.add(f)), t1r));
            _mm256_storeu_pd(p1i.add(f), _mm256_add_pd(_mm256_loadu_pd(p1i.add(f)), t1i));
            _mm256_storeu_pd(p2r.add(f), _mm256_add_pd(_mm256_loadu_pd(p2r.add(f)), t2r));
            _mm256_storeu_pd(p2i.add(f), _mm256_add_pd(_mm256_loadu_pd(p2i.add(f)), t2i));
        }
        f += 4;
    }
    let [xr, xi, h1r, h1i, h2r, h2i] = x;
    for f in whole..m {
        let (x_re, x_im) = (xr[f], xi[f]);
        a1r[f] += x_re * h1r[f] - x_im * h1i[f];
        a1i[f] += x_re * h1i[f] + x_im * h1r[f];
        a2r[f] += x_re * h2r[f] - x_im * h2i[f];
        a2i[f] += x_re * h2i[f] + x_im * h2r[f];
    }
}

/// [`cmac2`], by [`cmac2_avx2`] where `AVX2` (true only inside `MemoryRun::accept_avx2`).
#[inline(always)]
fn cmac2_on<const AVX2: bool>(x: [&[f64]; 6], acc: [&mut [f64]; 4]) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: AVX2 is true only on the path entered after the CPU's check for AVX2.
        return unsafe { cmac2_avx2(x, acc) };
    }
    cmac2(x, acc)
}

/// [`dot2`], by [`dot2_avx2`] where `AVX2` (true only inside `MemoryRun::accept_avx2`).
#[inline(always)]
fn dot2_on<const AVX2: bool>(a: &[f64], b: &[f64], x: &[f64]) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: AVX2 is true only on the path entered after the CPU's check for AVX2.
        return unsafe { dot2_avx2(a, b, x) };
    }
    dot2(a, b, x)
}

/// Four-point Lagrange interpolation of a uniformly sampled series (error O(dt^4)).
fn lagrange4(y: &[f64], dtk: f64, tau: f64) -> f64 {
    let nt = y.len();
    let s = tau / dtk;
    let i = s.floor() as isize;
    let frac = s - i as f64;
    if frac.abs() < 1e-12 && (i as usize) < nt {
        return y[i as usize];
    }
    if nt < 4 {
        let i0 = (i.max(0) as usize).min(nt - 2);
        let f = s - i0 as f64;
        return y[i0] * (1.0 - f) + y[i0 + 1] * f;
    }
    let i0 = (i - 1).clamp(0, nt as isize - 4) as usize;
    let u = s - i0 as f64;
    let mut out = 0.0;
    for a in 0..4 {
        let mut w = 1.0;
        for b in 0..4 {
            if a != b {
                w *= (u - b as f64) / (a as f64 - b as f64);
            }
        }
        out += w * y[i0 + a];
    }
    out
}

impl MemoryKernel {
    /// Prepare a kernel sampled at `t` (uniform from 0, s) with `values` (n_t, n, n) in N/m
    /// (force in DOF i per velocity of DOF j) for the step `h`.
    ///
    /// * `length`: kernel length in s (default and maximum: the last sample time);
    /// * `block`: a uniform partition of this size B (direct head of B lags, then partitions
    ///   of B lags; the direct sum when the kernel is shorter than 2 B); default: the
    ///   non-uniform partition of least cost (module docs);
    /// * `pair_rtol`: a pair (i, j) is dropped when max|K_ij| <= pair_rtol sqrt(max|K_ii| max|K_jj|)
    ///   (or <= pair_rtol max|K| where a diagonal vanishes).
    pub fn new(
        t: ArrayView1<f64>,
        values: ArrayView3<f64>,
        h: f64,
        length: Option<f64>,
        block: Option<usize>,
        pair_rtol: f64,
    ) -> Result<Self> {
        let plan = match block {
            Some(b) if b >= 1 => Some(b),
            Some(_) => return Err(FostError::input("block", "must be >= 1")),
            None => None,
        };
        Self::build(t, values, h, length, pair_rtol, |lags, np, nfft| match plan {
            Some(b) => Plan::uniform(lags, b),
            None => Plan::optimal(lags, np, nfft),
        })
    }

    /// [`MemoryKernel::new`] with the plan chosen by `choose(lags, pairs, ffts per block)`.
    fn build(
        t: ArrayView1<f64>,
        values: ArrayView3<f64>,
        h: f64,
        length: Option<f64>,
        pair_rtol: f64,
        choose: impl FnOnce(usize, usize, usize) -> Plan,
    ) -> Result<Self> {
        crate::validate::finite("kernel.t", t)?;
        crate::validate::finite("kernel.values", values)?;
        let nt = t.len();
        let (nv, n, n2) = values.dim();
        if nt < 2 || nv != nt || n != n2 || n == 0 {
            return Err(FostError::input(
                "kernel.values",
                format!("shape {:?}, expected ({nt}, n, n) with n_t >= 2", values.dim()),
            ));
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(FostError::input("dt", format!("must be > 0, got {h}")));
        }
        let dtk = t[1] - t[0];
        if t[0].abs() > 1e-12 * dtk.abs().max(1e-300) || dtk <= 0.0 {
            return Err(FostError::input("kernel.t", "must start at 0 and increase"));
        }
        for i in 1..nt {
            if ((t[i] - t[i - 1]) - dtk).abs() > 1e-6 * dtk {
                return Err(FostError::input("kernel.t", format!("not uniform at index {i}")));
            }
        }
        let t_end = t[nt - 1];
        let tk = match length {
            Some(l) if l > 0.0 => l.min(t_end),
            Some(l) => return Err(FostError::input("kernel_length", format!("must be > 0, got {l}"))),
            None => t_end,
        };
        // Non-zero pairs.
        let maxabs = |i: usize, j: usize| (0..nt).fold(0.0_f64, |m, k| m.max(values[[k, i, j]].abs()));
        let global = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).fold(0.0_f64, |m, (i, j)| m.max(maxabs(i, j)));
        let diag: Vec<f64> = (0..n).map(|i| maxabs(i, i)).collect();
        let mut pairs = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let mij = maxabs(i, j);
                let scale = (diag[i] * diag[j]).sqrt();
                let scale = if scale > 0.0 { scale } else { global };
                if mij > pair_rtol * scale && mij > 0.0 {
                    pairs.push((i, j));
                }
            }
        }
        let np = pairs.len();
        let lags = (tk / h + 1e-9).floor() as usize + 1;
        // Resample on the dt/2 grid: half[m] = K(m h / 2), zero beyond the kernel length.
        let nhalf = 2 * lags + 1;
        let mut taps = vec![0.0; 3 * np * lags];
        let mut k0 = vec![0.0; np];
        let mut k1 = vec![0.0; np];
        let mut series = vec![0.0; nt];
        for (p, &(i, j)) in pairs.iter().enumerate() {
            for k in 0..nt {
                series[k] = values[[k, i, j]];
            }
            k0[p] = series[0];
            if nt >= 3 {
                k1[p] = h * h / 12.0 * (-3.0 * series[0] + 4.0 * series[1] - series[2]) / (2.0 * dtk);
            }
            let half: Vec<f64> = (0..nhalf)
                .map(|m| {
                    let tau = m as f64 * h / 2.0;
                    if tau > tk * (1.0 + 1e-12) {
                        0.0
                    } else {
                        lagrange4(&series, dtk, tau)
                    }
                })
                .collect();
            for s in 0..3 {
                for l in 0..lags {
                    taps[(s * np + p) * lags + l] = half[2 * l + s];
                }
            }
        }
        let mut cols: Vec<usize> = pairs.iter().map(|&(_, j)| j).collect();
        cols.sort_unstable();
        cols.dedup();
        let mut rows: Vec<usize> = pairs.iter().map(|&(i, _)| i).collect();
        rows.dedup();
        let plan = choose(lags, np, cols.len() + 2 * rows.len());
        plan.check(lags)?;
        let near_len = plan.head;
        let mut near = vec![0.0; 3 * np * near_len];
        for s in 0..3 {
            for p in 0..np {
                for l in 0..near_len {
                    near[(s * np + p) * near_len + near_len - 1 - l] = taps[(s * np + p) * lags + l];
                }
            }
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let mut levels = Vec::with_capacity(plan.levels.len());
        for &(block, offset, parts) in &plan.levels {
            let fwd = planner.plan_fft_forward(2 * block);
            let inv = planner.plan_fft_inverse(2 * block);
            let nb = block + 1;
            let mut spectra_re = vec![0.0; np * parts * 2 * nb];
            let mut spectra_im = vec![0.0; np * parts * 2 * nb];
            let mut inp = fwd.make_input_vec();
            let mut out = fwd.make_output_vec();
            for p in 0..np {
                for q in 0..parts {
                    // Shift 0 is not convolved (see `accept`).
                    for s in 1..3 {
                        inp.iter_mut().for_each(|x| *x = 0.0);
                        for r in 0..block {
                            let l = offset + q * block + r;
                            if l < lags {
                                inp[r] = taps[(s * np + p) * lags + l];
                            }
                        }
                        fwd.process(&mut inp, &mut out)
                            .map_err(|e| FostError::numerical("partitioned FFT", e.to_string()))?;
                        let off = ((p * parts + q) * 2 + s - 1) * nb;
                        for f in 0..nb {
                            spectra_re[off + f] = out[f].re;
                            spectra_im[off + f] = out[f].im;
                        }
                    }
                }
            }
            let slots = offset / block + parts - 1;
            levels.push(Level { block, offset, parts, slots, spectra_re, spectra_im, fwd, inv });
        }
        let ring = levels.iter().map(|l| l.block).max().unwrap_or(1);
        let parts = levels.iter().map(|l| l.parts).sum();
        let mut stage_gain = vec![0.0; 3 * np];
        let mut newest = vec![0.0; 2 * np];
        for s in 0..3 {
            let c = s as f64 / 2.0;
            let w = c * h / 2.0;
            for p in 0..np {
                stage_gain[s * np + p] = w * k0[p] + k1[p];
                if s < 2 {
                    newest[s * np + p] = (1.0 - c) * 0.5 * h * taps[(s * np + p) * lags];
                }
            }
        }
        Ok(MemoryKernel {
            n,
            h,
            pairs,
            cols,
            rows,
            lags,
            ring,
            parts,
            near_len,
            levels,
            k0,
            stage_gain,
            newest,
            taps,
            near,
        })
    }

    /// Number of DOFs n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The lag-0 end correction of the mass matrix, -(h^2/12) K(0) (module docs), as
    /// (row, column, value) for the non-zero pairs.
    pub fn mass_correction(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let f = -self.h * self.h / 12.0;
        self.pairs.iter().zip(&self.k0).map(move |(&(i, j), &k)| (i, j, f * k))
    }

    /// Time step the kernel was prepared for (s).
    pub fn dt(&self) -> f64 {
        self.h
    }
    /// The non-zero DOF pairs (i, j) that are computed.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }
    /// Number of lags L and the direct head length H.
    pub fn lags_and_block(&self) -> (usize, usize) {
        (self.lags, self.near_len)
    }
    /// The partition levels (block B_i, first lag a_i, partitions P_i), module docs; empty for
    /// the direct sum.
    pub fn levels(&self) -> Vec<(usize, usize, usize)> {
        self.levels.iter().map(|l| (l.block, l.offset, l.parts)).collect()
    }

    /// Per-run state.
    pub fn start(&self) -> MemoryRun<'_> {
        let bmax = self.levels.iter().map(|l| l.block).max().unwrap_or(0);
        let cap = (2 * bmax + 2).max(self.near_len + 1);
        let n = self.n;
        let levels = self
            .levels
            .iter()
            .map(|l| {
                let nb = l.block + 1;
                LevelRun {
                    fdl_re: vec![0.0; l.slots * n * nb],
                    fdl_im: vec![0.0; l.slots * n * nb],
                    acc_re: vec![0.0; 2 * n * nb],
                    acc_im: vec![0.0; 2 * n * nb],
                    seg: l.fwd.make_input_vec(),
                    spec: l.fwd.make_output_vec(),
                    scratch: vec![Complex64::default(); l.fwd.get_scratch_len().max(l.inv.get_scratch_len())],
                }
            })
            .collect();
        MemoryRun {
            k: self,
            cap,
            buf: vec![0.0; n * 2 * cap],
            v0: vec![0.0; n],
            levels,
            out: vec![0.0; self.ring * 2 * n],
            base: vec![0.0; 3 * n],
            ssum: vec![0.0; 3 * n],
            prev: vec![0.0; n],
        }
    }
}

/// Per-run state of one level: the frequency-domain delay line and scratch.
struct LevelRun {
    /// Segment spectra X_j at slot j mod slots: [slot][dof][B + 1].
    fdl_re: Vec<f64>,
    fdl_im: Vec<f64>,
    /// Spectral sums: [shift c = 1/2, 1][dof][B + 1].
    acc_re: Vec<f64>,
    acc_im: Vec<f64>,
    seg: Vec<f64>,
    spec: Vec<Complex64>,
    /// FFT scratch (so that no call allocates).
    scratch: Vec<Complex64>,
}

/// Per-run history of the memory integral.
pub struct MemoryRun<'a> {
    k: &'a MemoryKernel,
    cap: usize,
    /// Velocity history per DOF, written twice (at pos and pos + cap) so that the latest
    /// samples are always contiguous.
    buf: Vec<f64>,
    v0: Vec<f64>,
    levels: Vec<LevelRun>,
    /// The levels' sums for the coming steps, ring of the largest block: [k mod ring][shift c =
    /// 1/2, 1][dof]; a step reads and clears its row.
    out: Vec<f64>,
    /// mu at each shift without the stage term: [shift][dof].
    base: Vec<f64>,
    ssum: Vec<f64>,
    /// S_1 (the c = 1 sum) of the previous step.
    prev: Vec<f64>,
}

impl MemoryRun<'_> {
    /// Accept the velocity v_k of step point k (k = 0, 1, 2, ... in order) and compute the
    /// history part of mu for the three stage positions of the step starting at t_k.
    pub fn accept(&mut self, k: usize, v: &[f64]) -> Result<()> {
        // The dot products and spectrum products vectorise twice as wide with AVX2 (not part of
        // the x86-64 baseline the wheels are built for). Same operations in the same order (no
        // FMA contraction), so the results are identical either way.
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { self.accept_avx2(k, v) };
        }
        self.accept_any::<false>(k, v)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn accept_avx2(&mut self, k: usize, v: &[f64]) -> Result<()> {
        self.accept_any::<true>(k, v)
    }

    /// `AVX2`: use the AVX2 intrinsics (only from `accept_avx2`).
    #[inline(always)]
    fn accept_any<const AVX2: bool>(&mut self, k: usize, v: &[f64]) -> Result<()> {
        let mk = self.k;
        let (n, cap) = (mk.n, self.cap);
        let pos = k % cap;
        for d in 0..n {
            self.buf[d * 2 * cap + pos] = v[d];
            self.buf[d * 2 * cap + pos + cap] = v[d];
        }
        if k == 0 {
            self.v0.copy_from_slice(&v[..n]);
        }
        for li in 0..mk.levels.len() {
            let b = mk.levels[li].block;
            if k.is_multiple_of(b) && k > 0 {
                self.new_block::<AVX2>(li, k / b)?;
            }
        }
        let np = mk.pairs.len();
        let s_sum = &mut self.ssum;
        // S_0(k) = K(0) v_k + S_1(k - 1) exactly (K(l h + h) is the c = 1 kernel at lag l - 1),
        // so only the c = 1/2 and c = 1 sums are convolved.
        s_sum[..n].copy_from_slice(&self.prev[..n]);
        for (p, &(i, j)) in mk.pairs.iter().enumerate() {
            s_sum[i] += mk.k0[p] * v[j];
        }
        // Far part: the levels' sums for this step (zero without levels), then cleared.
        let row = &mut self.out[(k % mk.ring) * 2 * n..(k % mk.ring + 1) * 2 * n];
        s_sum[n..].copy_from_slice(row);
        row.iter_mut().for_each(|x| *x = 0.0);
        // Near part: direct sum over lags l < near_len, as dot products of the taps (reversed,
        // oldest first) with the contiguous latest velocities; four accumulators each.
        let len = mk.near_len.min(k + 1);
        let top = pos + cap + 1;
        for (p, &(i, j)) in mk.pairs.iter().enumerate() {
            let hist = &self.buf[j * 2 * cap + top - len..j * 2 * cap + top];
            let tap = |s: usize| {
                let off = (s * np + p) * mk.near_len + mk.near_len - len;
                &mk.near[off..off + len]
            };
            let (half, full) = dot2_on::<AVX2>(tap(1), tap(2), hist);
            s_sum[n + i] += half;
            s_sum[2 * n + i] += full;
        }
        self.prev.copy_from_slice(&s_sum[2 * n..3 * n]);
        // Trapezoid end corrections (module docs): the far end while the run is shorter than
        // the kernel, the newest interval for c = 0, 1/2 (its factor 1 - c vanishes at c = 1).
        let h = mk.h;
        for (b, s) in self.base.iter_mut().zip(s_sum.iter()) {
            *b = h * s;
        }
        for s in 0..3 {
            let base = &mut self.base[s * n..(s + 1) * n];
            let newest = &mk.newest[s.min(1) * np..(s.min(1) + 1) * np];
            if k < mk.lags {
                for (p, &(i, j)) in mk.pairs.iter().enumerate() {
                    base[i] -= 0.5 * h * mk.taps[(s * np + p) * mk.lags + k] * self.v0[j];
                    if s < 2 {
                        base[i] -= newest[p] * v[j];
                    }
                }
            } else if s < 2 {
                for (&e, &(i, j)) in newest.iter().zip(&mk.pairs) {
                    base[i] -= e * v[j];
                }
            }
        }
        Ok(())
    }

    /// mu at the stage with position `shift` (0, 1, 2 for c = 0, 1/2, 1) and velocity `v`.
    #[inline(always)]
    pub fn stage(&self, shift: usize, v: &[f64], mu: &mut [f64]) {
        let mk = self.k;
        let (n, np) = (mk.n, mk.pairs.len());
        mu[..n].copy_from_slice(&self.base[shift * n..(shift + 1) * n]);
        let gain = &mk.stage_gain[shift * np..(shift + 1) * np];
        for (&g, &(i, j)) in gain.iter().zip(&mk.pairs) {
            mu[i] += g * v[j];
        }
    }

    /// Start block `bi` >= 1 of level `li` (steps bi B .. bi B + B - 1): push the spectrum X_{bi-1}
    /// of input blocks (bi - 2, bi - 1) into the delay line and add the level's sums of the
    /// whole block to the ring (module docs).
    #[inline(always)]
    fn new_block<const AVX2: bool>(&mut self, li: usize, bi: usize) -> Result<()> {
        let mk = self.k;
        let lv = &mk.levels[li];
        let run = &mut self.levels[li];
        let (n, b, nb, cap) = (mk.n, lv.block, lv.block + 1, self.cap);
        let newest = bi - 1;
        // Input blocks bi - 2 and bi - 1, contiguous in the doubled history; before the run's
        // start the history holds zeros (slots not written yet, as cap > 2 B).
        let end = (bi * b) % cap + cap;
        let slot = newest % lv.slots;
        for &d in &mk.cols {
            run.seg.copy_from_slice(&self.buf[d * 2 * cap + end - 2 * b..d * 2 * cap + end]);
            lv.fwd
                .process_with_scratch(&mut run.seg, &mut run.spec, &mut run.scratch)
                .map_err(|e| FostError::numerical("partitioned FFT", e.to_string()))?;
            let off = (slot * n + d) * nb;
            for f in 0..nb {
                run.fdl_re[off + f] = run.spec[f].re;
                run.fdl_im[off + f] = run.spec[f].im;
            }
        }
        // Part q multiplies X_j, j = bi - offset / B - q (j >= 0).
        let lead = lv.offset / b;
        if bi < lead {
            return Ok(());
        }
        let used = lv.parts.min(bi - lead + 1);
        run.acc_re.iter_mut().for_each(|x| *x = 0.0);
        run.acc_im.iter_mut().for_each(|x| *x = 0.0);
        for (p, &(i, j)) in mk.pairs.iter().enumerate() {
            for q in 0..used {
                let xs = ((bi - lead - q) % lv.slots * n + j) * nb;
                let (xr, xi) = (&run.fdl_re[xs..xs + nb], &run.fdl_im[xs..xs + nb]);
                // Both convolved shifts (c = 1/2, 1) in one pass, sharing the loads of X.
                let hs = (p * lv.parts + q) * 2 * nb;
                let (h1r, h2r) = lv.spectra_re[hs..hs + 2 * nb].split_at(nb);
                let (h1i, h2i) = lv.spectra_im[hs..hs + 2 * nb].split_at(nb);
                let (acc1r, acc2r) = split_rows(&mut run.acc_re, n, nb, i);
                let (acc1i, acc2i) = split_rows(&mut run.acc_im, n, nb, i);
                cmac2_on::<AVX2>([xr, xi, h1r, h1i, h2r, h2i], [acc1r, acc1i, acc2r, acc2i]);
            }
        }
        let scale = 1.0 / (2 * b) as f64;
        let first = (bi * b) % mk.ring;
        for s in 0..2 {
            for &i in &mk.rows {
                let o = (s * n + i) * nb;
                for f in 0..nb {
                    run.spec[f] = Complex64::new(run.acc_re[o + f], run.acc_im[o + f]);
                }
                run.spec[0].im = 0.0;
                run.spec[nb - 1].im = 0.0;
                lv.inv
                    .process_with_scratch(&mut run.spec, &mut run.seg, &mut run.scratch)
                    .map_err(|e| FostError::numerical("partitioned FFT", e.to_string()))?;
                for r in 0..b {
                    self.out[((first + r) * 2 + s) * n + i] += run.seg[b + r] * scale;
                }
            }
        }
        Ok(())
    }
}

/// The accumulator rows of DOF i for the two shifts in a [shift][dof][B + 1] buffer.
#[inline(always)]
fn split_rows(acc: &mut [f64], n: usize, nb: usize, i: usize) -> (&mut [f64], &mut [f64]) {
    let (first, second) = acc.split_at_mut(n * nb);
    (&mut first[i * nb..(i + 1) * nb], &mut second[i * nb..(i + 1) * nb])
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array1, Array3};

    fn kernel(nt: usize, dtk: f64) -> (Array1<f64>, Array3<f64>) {
        let t = Array1::from_iter((0..nt).map(|k| k as f64 * dtk));
        let mut v = Array3::zeros((nt, 2, 2));
        for k in 0..nt {
            let s = t[k];
            v[[k, 0, 0]] = (-0.3 * s).exp() * (2.0 * (1.1 * s).cos() + 0.4 * (1.1 * s).sin());
            v[[k, 1, 1]] = (-0.1 * s).exp() * (0.7 * s).cos();
            v[[k, 0, 1]] = 0.2 * (-0.2 * s).exp() * (0.5 * s).cos();
            v[[k, 1, 0]] = v[[k, 0, 1]];
        }
        (t, v)
    }

    /// The partitioned FFT sum equals the direct trapezoid sum to round-off, for every stage.
    #[test]
    fn partitioned_equals_direct_trapezoid() {
        let (t, v) = kernel(1201, 0.05);
        let h = 0.05;
        let fast = MemoryKernel::new(t.view(), v.view(), h, None, Some(16), 1e-12).unwrap();
        assert!(fast.parts > 0);
        let direct = MemoryKernel::new(t.view(), v.view(), h, None, Some(100_000), 1e-12).unwrap();
        assert_eq!(direct.parts, 0);
        let (mut rf, mut rd) = (fast.start(), direct.start());
        let vel = |k: usize| [((k as f64) * 0.013).sin() + 0.3, ((k as f64) * 0.021).cos()];
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for k in 0..3000 {
            let vk = vel(k);
            rf.accept(k, &vk).unwrap();
            rd.accept(k, &vk).unwrap();
            for s in 0..3 {
                let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
                rf.stage(s, &[0.5, -0.2], &mut a);
                rd.stage(s, &[0.5, -0.2], &mut b);
                for i in 0..2 {
                    worst = worst.max((a[i] - b[i]).abs());
                    scale = scale.max(b[i].abs());
                }
            }
        }
        assert!(worst < 1e-12 * scale.max(1.0), "{worst} vs {scale}");
    }

    /// Against the exact integral for v(s) = cos(w s): int_0^t e^{-b(t-s)} cos(c(t-s)) cos(w s) ds.
    #[test]
    fn trapezoid_is_second_order_against_closed_form() {
        let (b, c, w) = (0.3_f64, 1.1_f64, 0.8_f64);
        let exact = |t: f64| {
            // Re of int_0^t e^{(-b+ic)(t-s)} cos(ws) ds via complex exponentials.
            let lam = Complex64::new(-b, c);
            let term = |om: f64| {
                let iw = Complex64::new(0.0, om);
                ((iw * t).exp() - (lam * t).exp()) / (iw - lam) * 0.5
            };
            (term(w) + term(-w)).re
        };
        let mut errs = Vec::new();
        for &h in &[0.1, 0.05] {
            let nt = (80.0 / h) as usize + 1;
            let t = Array1::from_iter((0..nt).map(|k| k as f64 * h));
            let mut v = Array3::zeros((nt, 1, 1));
            for k in 0..nt {
                v[[k, 0, 0]] = (-b * t[k]).exp() * (c * t[k]).cos();
            }
            let mk = MemoryKernel::new(t.view(), v.view(), h, None, None, 1e-12).unwrap();
            let mut r = mk.start();
            let steps = (20.0 / h) as usize;
            let mut err: f64 = 0.0;
            for k in 0..steps {
                r.accept(k, &[(w * k as f64 * h).cos()]).unwrap();
                let mut mu = [0.0];
                r.stage(1, &[(w * (k as f64 + 0.5) * h).cos()], &mut mu);
                err = err.max((mu[0] - exact((k as f64 + 0.5) * h)).abs());
            }
            errs.push(err);
        }
        let order = (errs[0] / errs[1]).log2();
        assert!((order - 2.0).abs() < 0.1, "{errs:?} order {order}");
        assert!(errs[1] < 2e-3, "{errs:?}");
    }

    /// A 3-DOF kernel of `nt` samples with a zero pair (0, 2)/(2, 0) and a one-sided pair (1, 2).
    fn kernel3(nt: usize, dtk: f64) -> (Array1<f64>, Array3<f64>) {
        let t = Array1::from_iter((0..nt).map(|k| k as f64 * dtk));
        let mut v = Array3::zeros((nt, 3, 3));
        for k in 0..nt {
            let s = t[k];
            v[[k, 0, 0]] = (-0.3 * s).exp() * (2.0 * (1.1 * s).cos() + 0.4 * (1.1 * s).sin());
            v[[k, 1, 1]] = (-0.1 * s).exp() * (0.7 * s).cos();
            v[[k, 2, 2]] = 3.0 * (-0.05 * s).exp() * (0.4 * s).cos();
            v[[k, 0, 1]] = 0.2 * (-0.2 * s).exp() * (0.5 * s).cos();
            v[[k, 1, 0]] = v[[k, 0, 1]];
            v[[k, 1, 2]] = -0.5 * (-0.15 * s).exp() * (0.9 * s).sin();
        }
        (t, v)
    }

    /// Velocities uniform in [-1, 1) from a fixed linear congruential generator (Knuth's MMIX).
    fn random_velocities(steps: usize, n: usize) -> Vec<Vec<f64>> {
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        (0..steps)
            .map(|_| {
                (0..n)
                    .map(|_| {
                        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
                    })
                    .collect()
            })
            .collect()
    }

    /// Largest |mu_a - mu_b| over every stage of a run, and the largest |mu_b|.
    fn compare(a: &MemoryKernel, b: &MemoryKernel, vel: &[Vec<f64>]) -> (f64, f64) {
        let n = a.n();
        let (mut ra, mut rb) = (a.start(), b.start());
        let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
        let (mut ma, mut mb) = (vec![0.0; n], vec![0.0; n]);
        for (k, vk) in vel.iter().enumerate() {
            ra.accept(k, vk).unwrap();
            rb.accept(k, vk).unwrap();
            let vs: Vec<f64> = vk.iter().map(|x| 0.5 * x - 0.1).collect();
            for s in 0..3 {
                ra.stage(s, &vs, &mut ma);
                rb.stage(s, &vs, &mut mb);
                for i in 0..n {
                    worst = worst.max((ma[i] - mb[i]).abs());
                    scale = scale.max(mb[i].abs());
                }
            }
        }
        (worst, scale)
    }

    /// Multi-level partitions equal the direct trapezoid sum to round-off (1e-13 of the largest
    /// |mu|) for kernels shorter than the head, at level boundaries, not multiples of any block
    /// and of 1201 lags; runs shorter than a block and longer than the kernel; random velocities.
    #[test]
    fn multilevel_equals_direct_trapezoid() {
        let h = 0.05;
        for lags in [5usize, 16, 17, 32, 33, 64, 65, 100, 257, 333, 1201] {
            let (t, v) = kernel3(lags, h);
            let direct = MemoryKernel::build(t.view(), v.view(), h, None, 1e-12, |l, _, _| Plan::direct(l)).unwrap();
            assert_eq!(direct.pairs().len(), 6);
            assert_eq!(direct.lags, lags);
            let mut plans = vec![Plan::optimal(lags, 6, 7), Plan::optimal(lags, 36, 18), Plan::uniform(lags, 8)];
            if lags > 8 {
                // Head 8, blocks 8, 16, then 32 to the end (lags 8 .. 16 .. 32 .. end).
                let mut levels = vec![(8, 8, 1)];
                if lags > 16 {
                    levels.push((16, 16, 1));
                    if lags > 32 {
                        levels.push((32, 32, (lags - 32).div_ceil(32)));
                    }
                } else {
                    levels[0].2 = (lags - 8).div_ceil(8);
                }
                plans.push(Plan { head: 8, levels });
            }
            if lags > 64 {
                // A level that starts several of its blocks late (a_1 = 4 B_1), then B = 64.
                plans.push(Plan { head: 32, levels: vec![(8, 32, 4), (64, 64, (lags - 64).div_ceil(64))] });
            }
            for plan in plans {
                let fast = MemoryKernel::build(t.view(), v.view(), h, None, 1e-12, |_, _, _| plan.clone()).unwrap();
                for steps in [3, 40, 2 * lags + 300] {
                    let vel = random_velocities(steps, 3);
                    let (worst, scale) = compare(&fast, &direct, &vel);
                    assert!(scale > 0.0);
                    assert!(worst <= 1e-13 * scale, "lags {lags}, {plan:?}, {steps} steps: {worst} vs {scale}");
                }
            }
        }
    }

    /// The plan for the 60 s kernel at h = 0.05 s of a fully coupled 6-DOF body: three levels,
    /// cheaper than the uniform partition; short kernels stay direct.
    #[test]
    fn optimal_plan_is_cheaper_than_uniform() {
        let (np, nfft) = (36, 18);
        let plan = Plan::optimal(1201, np, nfft);
        plan.check(1201).unwrap();
        let uniform = Plan::uniform(1201, 64);
        assert!(plan.levels.len() >= 2, "{plan:?}");
        assert!(plan.cost(np, nfft) < 0.7 * uniform.cost(np, nfft), "{plan:?}");
        assert_eq!(Plan::optimal(12, np, nfft), Plan::direct(12));
        for lags in 1..400 {
            let p = Plan::optimal(lags, np, nfft);
            p.check(lags).unwrap();
            assert!(p.cost(np, nfft) <= Plan::uniform(lags, 16).cost(np, nfft) + 1e-9, "{lags}: {p:?}");
            assert!(p.cost(np, nfft) <= Plan::direct(lags).cost(np, nfft) + 1e-9, "{lags}: {p:?}");
        }
    }

    /// Plans that break causality or leave lags out are refused.
    #[test]
    fn bad_plans_are_refused() {
        let bad = [
            Plan { head: 8, levels: vec![(16, 8, 4)] },                // a_1 < B_1
            Plan { head: 24, levels: vec![(16, 24, 4)] },              // a_1 not a multiple of B_1
            Plan { head: 16, levels: vec![(16, 16, 2)] },              // lags 48 .. 100 left out
            Plan { head: 16, levels: vec![(16, 16, 6), (8, 112, 1)] }, // shrinking, empty last part
            Plan { head: 50, levels: vec![] },                         // direct, too short
        ];
        for p in bad {
            assert!(p.check(100).is_err(), "{p:?}");
        }
        assert!(Plan { head: 16, levels: vec![(16, 16, 1), (32, 32, 3)] }.check(100).is_ok());
    }

    /// The AVX2 path (where the CPU has it) and the portable path give identical bits.
    #[test]
    fn avx2_and_portable_paths_agree_bitwise() {
        let (t, v) = kernel3(1201, 0.05);
        let mk = MemoryKernel::new(t.view(), v.view(), 0.05, None, None, 1e-12).unwrap();
        assert!(mk.levels().len() >= 2, "{mk:?}");
        let (mut a, mut b) = (mk.start(), mk.start());
        let vel = random_velocities(3000, 3);
        let (mut ma, mut mb) = ([0.0; 3], [0.0; 3]);
        for (k, vk) in vel.iter().enumerate() {
            a.accept(k, vk).unwrap();
            b.accept_any::<false>(k, vk).unwrap();
            for s in 0..3 {
                a.stage(s, vk, &mut ma);
                b.stage(s, vk, &mut mb);
                assert_eq!(ma.map(f64::to_bits), mb.map(f64::to_bits), "step {k}");
            }
        }
    }

    /// Timing of plans for the fully coupled 6-DOF hull's kernel (not a test: run with
    /// `cargo test --release -p fost-core plan_timing -- --ignored --nocapture`).
    #[test]
    #[ignore]
    #[allow(clippy::print_stdout)]
    fn plan_timing() {
        let (nt, h, n) = (1201, 0.05, 6);
        let t = Array1::from_iter((0..nt).map(|k| k as f64 * h));
        let mut v = Array3::zeros((nt, n, n));
        for k in 0..nt {
            for i in 0..n {
                for j in 0..n {
                    let a = 1.0 / (1.0 + (i as f64 - j as f64).abs());
                    v[[k, i, j]] = a * (-0.3 * t[k]).exp() * (0.9 * t[k] + i as f64).cos();
                }
            }
        }
        let vel = random_velocities(8_000, n);
        let opt = Plan::optimal(nt, 36, 18);
        let mut plans = vec![Plan::uniform(nt, 64), Plan::uniform(nt, 128), opt.clone()];
        for (head, grow, inner) in [(8usize, 4usize, 3usize), (16, 2, 1), (32, 4, 3), (16, 4, 7)] {
            let mut levels = Vec::new();
            let mut a = head;
            let mut b = head;
            while a < nt {
                let parts = if a + (inner + 1) * b >= nt || b >= 256 { (nt - a).div_ceil(b) } else { inner };
                levels.push((b, a, parts));
                a += parts * b;
                b *= grow;
                while !a.is_multiple_of(b) || b > a {
                    b /= 2;
                }
            }
            plans.push(Plan { head, levels });
        }
        if std::env::var_os("FOST_PLAN_OPTIMAL").is_some() {
            plans = vec![opt];
        }
        for plan in plans {
            let mk = MemoryKernel::build(t.view(), v.view(), h, None, 1e-12, |_, _, _| plan.clone()).unwrap();
            let mut mu = vec![0.0; n];
            let mut us = f64::INFINITY;
            for _ in 0..5 {
                let mut run = mk.start();
                let t0 = std::time::Instant::now();
                for (k, vk) in vel.iter().enumerate() {
                    run.accept(k, vk).unwrap();
                    for s in [0, 1, 1, 2] {
                        run.stage(s, vk, &mut mu);
                    }
                }
                us = us.min(t0.elapsed().as_secs_f64() / vel.len() as f64 * 1e6);
            }
            println!("{us:7.3} us/step  model {:6.0}/pair  {plan:?}", plan.cost(36, 18) / 36.0);
        }
    }
}
