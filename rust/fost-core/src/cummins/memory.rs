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
//! # Sub-linear cost (uniformly partitioned convolution)
//! S_c(k) is split into lags l < B, summed directly every step, and lags l >= B, computed for a
//! whole block of B steps at once when the block starts (those lags only need velocities at
//! least B steps old, all accepted by then) by uniformly partitioned overlap-save FFT
//! convolution with a frequency-domain delay line (Stockham 1966, *High-speed convolution and
//! correlation*, AFIPS; Wefers 2015, *Partitioned convolution algorithms for real-time
//! auralization*, ch. 5). The cost per step is O(B + L / B + log B) per non-zero DOF pair for
//! a kernel of L lags, instead of O(L) for the direct sum; only the non-zero pairs are computed.

use crate::error::{FostError, Result};
use ndarray::{ArrayView1, ArrayView3};
use num_complex::Complex64;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// The kernel prepared for one time step: resampled taps and partition spectra (immutable).
pub struct MemoryKernel {
    n: usize,
    h: f64,
    pairs: Vec<(usize, usize)>,
    lags: usize,
    block: usize,
    parts: usize,
    near_len: usize,
    /// K(0) per pair.
    k0: Vec<f64>,
    /// (h^2/12) K'(0) per pair (the lag-0 end correction, module docs).
    k1: Vec<f64>,
    /// Full taps K(l h + c_s h): [shift s][pair][lag l], l < lags.
    taps: Vec<f64>,
    /// Near taps, oldest lag first: [shift s][pair][near_len - 1 - l], l < near_len.
    near: Vec<f64>,
    /// Partition spectra, real and imaginary parts apart (so the products vectorise):
    /// [pair][part q][shift s][B + 1]; part q holds lags (q+1)B .. (q+2)B.
    spectra_re: Vec<f64>,
    spectra_im: Vec<f64>,
    fwd: Option<Arc<dyn RealToComplex<f64>>>,
    inv: Option<Arc<dyn ComplexToReal<f64>>>,
}

impl std::fmt::Debug for MemoryKernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MemoryKernel")
            .field("n", &self.n)
            .field("h", &self.h)
            .field("pairs", &self.pairs)
            .field("lags", &self.lags)
            .field("block", &self.block)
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
    /// * `block`: partition size B (default about 2 sqrt(L), a power of two in 8..256);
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
        let block = match block {
            Some(b) if b >= 1 => b,
            Some(_) => return Err(FostError::input("block", "must be >= 1")),
            None => {
                let b = (2.0 * (lags as f64).sqrt()).log2().round().exp2() as usize;
                b.clamp(8, 256)
            }
        };
        let parts = if lags > 2 * block { (lags - block).div_ceil(block) } else { 0 };
        let near_len = if parts > 0 { block } else { lags };
        let mut near = vec![0.0; 3 * np * near_len];
        for s in 0..3 {
            for p in 0..np {
                for l in 0..near_len {
                    near[(s * np + p) * near_len + near_len - 1 - l] = taps[(s * np + p) * lags + l];
                }
            }
        }
        let (mut spectra_re, mut spectra_im, mut fwd, mut inv) = (Vec::new(), Vec::new(), None, None);
        if parts > 0 {
            let mut planner = RealFftPlanner::<f64>::new();
            let f = planner.plan_fft_forward(2 * block);
            let g = planner.plan_fft_inverse(2 * block);
            let nb = block + 1;
            spectra_re = vec![0.0; np * parts * 3 * nb];
            spectra_im = vec![0.0; np * parts * 3 * nb];
            let mut inp = f.make_input_vec();
            let mut out = f.make_output_vec();
            for p in 0..np {
                for q in 0..parts {
                    // Shift 0 is not convolved (see `accept`).
                    for s in 1..3 {
                        inp.iter_mut().for_each(|x| *x = 0.0);
                        for r in 0..block {
                            let l = (q + 1) * block + r;
                            if l < lags {
                                inp[r] = taps[(s * np + p) * lags + l];
                            }
                        }
                        f.process(&mut inp, &mut out)
                            .map_err(|e| FostError::numerical("partitioned FFT", e.to_string()))?;
                        let off = ((p * parts + q) * 3 + s) * nb;
                        for f in 0..nb {
                            spectra_re[off + f] = out[f].re;
                            spectra_im[off + f] = out[f].im;
                        }
                    }
                }
            }
            fwd = Some(f);
            inv = Some(g);
        }
        Ok(MemoryKernel {
            n,
            h,
            pairs,
            lags,
            block,
            parts,
            near_len,
            k0,
            k1,
            taps,
            near,
            spectra_re,
            spectra_im,
            fwd,
            inv,
        })
    }

    /// Number of DOFs n.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Time step the kernel was prepared for (s).
    /// The lag-0 end correction of the mass matrix, -(h^2/12) K(0) (module docs), as
    /// (row, column, value) for the non-zero pairs.
    pub fn mass_correction(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let f = -self.h * self.h / 12.0;
        self.pairs.iter().zip(&self.k0).map(move |(&(i, j), &k)| (i, j, f * k))
    }

    pub fn dt(&self) -> f64 {
        self.h
    }
    /// The non-zero DOF pairs (i, j) that are computed.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }
    /// Number of lags L and partition size B.
    pub fn lags_and_block(&self) -> (usize, usize) {
        (self.lags, self.block)
    }

    /// Per-run state.
    pub fn start(&self) -> MemoryRun<'_> {
        let cap = (2 * self.block + 2).max(self.near_len + 1);
        let nb = self.block + 1;
        MemoryRun {
            k: self,
            cap,
            buf: vec![0.0; self.n * 2 * cap],
            v0: vec![0.0; self.n],
            fdl_re: vec![0.0; self.parts.max(1) * self.n * nb],
            fdl_im: vec![0.0; self.parts.max(1) * self.n * nb],
            acc_re: vec![0.0; 3 * self.n * nb],
            acc_im: vec![0.0; 3 * self.n * nb],
            far: vec![0.0; 3 * self.n * self.block],
            seg: self.fwd.as_ref().map(|f| f.make_input_vec()).unwrap_or_default(),
            spec: self.fwd.as_ref().map(|f| f.make_output_vec()).unwrap_or_default(),
            base: vec![0.0; 3 * self.n],
            ssum: vec![0.0; 3 * self.n],
            prev: vec![0.0; self.n],
        }
    }
}

/// Per-run history of the memory integral.
pub struct MemoryRun<'a> {
    k: &'a MemoryKernel,
    cap: usize,
    /// Velocity history per DOF, written twice (at pos and pos + cap) so that the latest
    /// samples are always contiguous.
    buf: Vec<f64>,
    v0: Vec<f64>,
    /// Frequency-domain delay line: [slot][dof][B + 1].
    fdl_re: Vec<f64>,
    fdl_im: Vec<f64>,
    acc_re: Vec<f64>,
    acc_im: Vec<f64>,
    /// Far-lag sums of the current block: [shift][dof][r].
    far: Vec<f64>,
    seg: Vec<f64>,
    spec: Vec<Complex64>,
    /// mu at each shift without the stage term: [shift][dof].
    base: Vec<f64>,
    ssum: Vec<f64>,
    /// S_1 (the c = 1 sum) of the previous step.
    prev: Vec<f64>,
}

impl MemoryRun<'_> {
    fn hist(&self, dof: usize, idx: isize) -> f64 {
        if idx < 0 {
            0.0
        } else {
            self.buf[dof * 2 * self.cap + (idx as usize % self.cap)]
        }
    }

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
        self.accept_any(k, v)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn accept_avx2(&mut self, k: usize, v: &[f64]) -> Result<()> {
        self.accept_any(k, v)
    }

    #[inline(always)]
    fn accept_any(&mut self, k: usize, v: &[f64]) -> Result<()> {
        let mk = self.k;
        let (n, cap, b) = (mk.n, self.cap, mk.block);
        let pos = k % cap;
        for d in 0..n {
            self.buf[d * 2 * cap + pos] = v[d];
            self.buf[d * 2 * cap + pos + cap] = v[d];
        }
        if k == 0 {
            self.v0.copy_from_slice(&v[..n]);
        }
        if mk.parts > 0 && k.is_multiple_of(b) {
            self.new_block(k / b)?;
        }
        let np = mk.pairs.len();
        let r = k % b;
        // Far part (zero when there are no partitions).
        let s_sum = &mut self.ssum;
        // S_0(k) = K(0) v_k + S_1(k - 1) exactly (K(l h + h) is the c = 1 kernel at lag l - 1),
        // so only the c = 1/2 and c = 1 sums are convolved.
        s_sum[..n].copy_from_slice(&self.prev[..n]);
        for (p, &(i, j)) in mk.pairs.iter().enumerate() {
            s_sum[i] += mk.k0[p] * v[j];
        }
        for s in 1..3 {
            for i in 0..n {
                s_sum[s * n + i] = if mk.parts > 0 { self.far[(s * n + i) * b + r] } else { 0.0 };
            }
        }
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
            let (half, full) = dot2(tap(1), tap(2), hist);
            s_sum[n + i] += half;
            s_sum[2 * n + i] += full;
        }
        self.prev.copy_from_slice(&s_sum[2 * n..3 * n]);
        // Trapezoid end corrections (module docs).
        let h = mk.h;
        for s in 0..3 {
            let c = s as f64 / 2.0;
            let base = &mut self.base[s * n..(s + 1) * n];
            for i in 0..n {
                base[i] = h * s_sum[s * n + i];
            }
            for (p, &(i, j)) in mk.pairs.iter().enumerate() {
                let taps = &mk.taps[(s * np + p) * mk.lags..(s * np + p + 1) * mk.lags];
                if k < mk.lags {
                    base[i] -= 0.5 * h * taps[k] * self.v0[j];
                }
                base[i] -= (1.0 - c) * 0.5 * h * taps[0] * v[j];
            }
        }
        Ok(())
    }

    /// mu at the stage with position `shift` (0, 1, 2 for c = 0, 1/2, 1) and velocity `v`.
    #[inline(always)]
    pub fn stage(&self, shift: usize, v: &[f64], mu: &mut [f64]) {
        let mk = self.k;
        let n = mk.n;
        mu[..n].copy_from_slice(&self.base[shift * n..(shift + 1) * n]);
        let w = shift as f64 / 2.0 * mk.h / 2.0;
        for (p, &(i, j)) in mk.pairs.iter().enumerate() {
            mu[i] += (w * mk.k0[p] + mk.k1[p]) * v[j];
        }
    }

    /// Start block `bi` (steps bi B .. bi B + B - 1): push the spectrum of input blocks
    /// (bi - 2, bi - 1) into the delay line and compute the far-lag sums of the whole block.
    #[inline(always)]
    fn new_block(&mut self, bi: usize) -> Result<()> {
        let mk = self.k;
        let (n, b, nb, parts) = (mk.n, mk.block, mk.block + 1, mk.parts);
        self.far.iter_mut().for_each(|x| *x = 0.0);
        if bi == 0 {
            return Ok(());
        }
        let fwd = mk.fwd.as_ref().expect("partitions imply a plan");
        let inv = mk.inv.as_ref().expect("partitions imply a plan");
        let q_new = bi - 1;
        let slot = q_new % parts;
        let start = (bi as isize - 2) * b as isize;
        for d in 0..n {
            for r in 0..2 * b {
                self.seg[r] = self.hist(d, start + r as isize);
            }
            fwd.process(&mut self.seg, &mut self.spec)
                .map_err(|e| FostError::numerical("partitioned FFT", e.to_string()))?;
            let off = (slot * n + d) * nb;
            for f in 0..nb {
                self.fdl_re[off + f] = self.spec[f].re;
                self.fdl_im[off + f] = self.spec[f].im;
            }
        }
        self.acc_re.iter_mut().for_each(|x| *x = 0.0);
        self.acc_im.iter_mut().for_each(|x| *x = 0.0);
        for (p, &(i, j)) in mk.pairs.iter().enumerate() {
            for q in 0..parts.min(bi) {
                // Part q (lags (q+1)B..) multiplies the segment spectrum X_{bi-1-q}.
                let xs = ((q_new - q) % parts * n + j) * nb;
                let (xr, xi) = (&self.fdl_re[xs..xs + nb], &self.fdl_im[xs..xs + nb]);
                // Both convolved shifts (c = 1/2, 1) in one pass, sharing the loads of X.
                let hs = ((p * parts + q) * 3 + 1) * nb;
                let (h1r, h2r) = mk.spectra_re[hs..hs + 2 * nb].split_at(nb);
                let (h1i, h2i) = mk.spectra_im[hs..hs + 2 * nb].split_at(nb);
                let (acc1r, acc2r) = split_rows(&mut self.acc_re, n, nb, i);
                let (acc1i, acc2i) = split_rows(&mut self.acc_im, n, nb, i);
                for f in 0..nb {
                    let (x_re, x_im) = (xr[f], xi[f]);
                    acc1r[f] += x_re * h1r[f] - x_im * h1i[f];
                    acc1i[f] += x_re * h1i[f] + x_im * h1r[f];
                    acc2r[f] += x_re * h2r[f] - x_im * h2i[f];
                    acc2i[f] += x_re * h2i[f] + x_im * h2r[f];
                }
            }
        }
        let scale = 1.0 / (2 * b) as f64;
        for s in 1..3 {
            for i in 0..n {
                let o = (s * n + i) * nb;
                let (ar, ai) = (&self.acc_re[o..o + nb], &self.acc_im[o..o + nb]);
                if ar.iter().chain(ai).all(|x| *x == 0.0) {
                    continue;
                }
                for f in 0..nb {
                    self.spec[f] = Complex64::new(ar[f], ai[f]);
                }
                self.spec[0].im = 0.0;
                self.spec[nb - 1].im = 0.0;
                inv.process(&mut self.spec, &mut self.seg)
                    .map_err(|e| FostError::numerical("partitioned FFT", e.to_string()))?;
                for r in 0..b {
                    self.far[(s * n + i) * b + r] = self.seg[b + r] * scale;
                }
            }
        }
        Ok(())
    }
}

/// The accumulator rows of DOF i for shifts 1 and 2 in a [shift][dof][B + 1] buffer.
#[inline(always)]
fn split_rows(acc: &mut [f64], n: usize, nb: usize, i: usize) -> (&mut [f64], &mut [f64]) {
    let (first, second) = acc[n * nb..].split_at_mut(n * nb);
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
}
