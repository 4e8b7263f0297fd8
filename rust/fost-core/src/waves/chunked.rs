//! Components on the FFT grid synthesised one time chunk at a time, so that a run holds
//! O(K + P) numbers instead of its whole realisation.
//!
//! With w_k = (k0 + k) dw, dw = 2 pi / (N h), W = e^{2 pi i / N} and d_k = c_k T(w_k), a channel
//! is x_j = Re sum_{k<K} d_k W^{(k0 + k) j}. Two real channels a, b travel in one complex series
//! (the real-pair trick: Brigham 1988, "The fast Fourier transform and its applications", sec.
//! 9.3; Press et al. 2007, "Numerical Recipes", 3rd ed., sec. 12.3.2):
//!
//!   x_a + i x_b = sum_b Z_b W^{b j},  Z_{k0+k} = (d_a + i d_b) / 2,  Z_{-(k0+k)} = (conj d_a + i conj d_b) / 2,
//!
//! (k0 = 0: Z_0 = Re d_a + i Re d_b), a complex series on the S = 2 (k0 + K) - 1 contiguous bins
//! b = s0 + i, i < S, s0 = -(k0 + K - 1). A channel alone (an odd one, or an analytic signal) is
//! the same with its d_k at the bins k0 + k and zeros elsewhere. The samples j = j0 + q, q < P,
//! of z_j = sum_i Z_i W^{(s0 + i) j} are
//!
//!   z_{j0+q} = W^{s0 q} y_q,  y_q = sum_i E_i W^{i q},  E_i = Z_i W^{(s0 + i) j0},
//!
//! a chirp-z transform of the S values E_i on the arc W^q (Rabiner, Schafer & Rader 1969, "The
//! chirp z-transform algorithm", IEEE Trans. Audio Electroacoust. 17(2), eqs. 9-12). With
//! i q = (i^2 + q^2 - (q - i)^2) / 2 (Bluestein 1970):
//!
//!   y_q = W^{q^2/2} sum_i (E_i W^{i^2/2}) W^{-(q-i)^2/2},
//!
//! a linear convolution of S values with the chirp b_m = W^{-m^2/2}, m = -(S-1) .. P-1, done as a
//! circular one of length M >= S + P - 1 by FFT: two FFTs of M points per chunk and pair of
//! channels, exact to rounding. Every phase is W^{n/2} = e^{2 pi i n / (2N)} with the integer n
//! reduced modulo 2N exactly (i^2 + 2 (s0 + i) j0 per input, q^2 + 2 s0 q per output, in
//! integers), never a large floating-point angle. The chirps independent of j0 (W^{s0 q}
//! W^{q^2/2}, the transform of b / M and the inputs' shift from j0 = 0) depend on the grid and
//! the layout alone: the process keeps those of the last few layouts, so that the seeds of an
//! ensemble and the runs of a sweep make them once. The FFT buffers are kept between chunks.
//!
//! **Rotated transforms.** The inputs of a chunk from j0 are those from 0 times W^{s0 j0}
//! W^{i j0}. Where G = N / gcd(N, M) divides j0, W^{i j0} = e^{2 pi i i r / M} with the integer
//! r = (j0 / G) (M / gcd(N, M)) mod M, and by the shift theorem of the DFT (Oppenheim &
//! Schafer 2010, "Discrete-time signal processing", 3rd ed., table 8.2, property 6) the
//! inputs' transform is the first chunk's rotated by r bins, X_j0(k) = W^{s0 j0}
//! X_0((k - r) mod M). So the first chunk's transform X_0 of each unit is made once, and a
//! chunk costs one pointwise product and one inverse FFT instead of two FFTs: rows from any
//! j0 are rows delta = j0 mod G .. delta + P of the transform from j0 - delta, which holds
//! P + G - 1 rows (M >= S + P + G - 2). The automatic transform is then the largest 2^a 3^b
//! <= 3/4 of that power of two (at most M itself) with G <= M / 64 and P >= M / 2 (N = 437400 = 2^3 3^7 5^2:
//! M = 46656 = 2^6 3^6, G = 75), a given chunk the smallest fast length up to twice the
//! unrotated one that holds its rows; where none does (N with large prime factors), every
//! chunk transforms its inputs as above. The phases stay exact integers mod 2N.
//!
//! Cost per row and pair: 2 M log M / P with M ~ 2K + P against 2 x 2 M' log M' / P, M' ~ K + P,
//! for two channels alone, so chunks of P >> K halve the work (the automatic chunk,
//! [`AUTO_SPAN_FACTOR`]). Without a pair (one active channel, or [`ChunkedSynthesis::analytic`])
//! the arc is the K bins from k0 (S = K, s0 = k0).

use super::polyphase::Twiddles;
use crate::error::{FostError, Result};
use ndarray::{ArrayView1, ArrayView2, ArrayViewMut2};
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::borrow::Cow;
use std::sync::{Arc, Mutex};

/// Smallest transform chosen automatically (points): chunks of P >= 16384 rows for arcs of
/// S <= 16385 inputs.
const MIN_TRANSFORM: usize = 32_768;

/// Largest transform chosen automatically while it holds twice the arc (points): 1 MiB of
/// buffer, and P <= 65536 rows of window.
const MAX_TRANSFORM: usize = 65_536;

/// The automatic transform is the smallest power of two M >= 4 S (P = M - S + 1 >= 3/4 M rows
/// per chunk), within [`MIN_TRANSFORM`, `MAX_TRANSFORM`] unless 2 S needs more (P >= M / 2).
/// Powers of two are the fastest lengths per point; larger M leave the 512 KiB L2 cache and
/// grow the window with the duration (`docs/performance.md`, Streamed synthesis). Where a
/// length 2^a 3^b no larger than `ROTATED_SHARE` of it shares enough factors with N, that
/// length is taken instead and every chunk's forward transform is a rotation of the first's
/// (module docs).
pub const AUTO_SPAN_FACTOR: usize = 4;

/// The rotated transform's largest length, as a fraction (numerator, denominator) of the
/// power of two above: it holds one transform per pair of channels, so its size is the
/// memory the rotation costs.
const ROTATED_SHARE: (usize, usize) = (3, 4);

/// Distinct transform lengths whose plans the process keeps ([`plans`]); past that the oldest
/// is dropped (plans in use stay valid: they are reference-counted).
const PLANS_KEPT: usize = 8;

/// Distinct grids and layouts whose chirps the process keeps ([`chirps`]): about 1.6 MiB each
/// for a 3-hour sea at dt = 0.05 s (M = 46656).
const CHIRPS_KEPT: usize = 4;

/// A sea's components, ready to fill any rows [j0, j0 + rows) of all its channels.
pub struct ChunkedSynthesis {
    n_fft: usize,
    k0: usize,
    nk: usize,
    nch: usize,
    chunk: usize,
    m: usize,
    /// Inputs of the arc S, and its first bin s0 (module docs): paired, S = 2 (k0 + K) - 1 and
    /// s0 = -(k0 + K - 1); alone, S = K and s0 = k0.
    span: usize,
    paired: bool,
    /// G = N / gcd(N, M): from a start j0 that G divides, the inputs' transform is the first
    /// chunk's rotated by j0 M / N bins (module docs); 0 where no such G fits the transform.
    step: usize,
    /// c_k T_ch(w_k) of the active channels, channel after channel (K each); kept only where
    /// a fill transforms its inputs (no rotation, or analytic series of a paired sea).
    d: Vec<Complex64>,
    n_active: usize,
    /// For each channel its index among the active ones (None: identically zero).
    src: Vec<Option<usize>>,
    /// The chirps and twiddles, which depend on the grid and layout only.
    chirps: Arc<Chirps>,
    /// FFT_M of each transform's inputs at j0 = 0 (the constructor's units: pairs or single
    /// channels), unit after unit; empty without a rotation.
    first: Vec<Complex64>,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    /// FFT buffers (M points and the FFTs' scratch), one per thread that filled at once, kept
    /// for the next chunk.
    work: Mutex<Vec<Work>>,
}

/// What a synthesis needs besides its components, the same for every sea on one grid and
/// layout (the seeds of an ensemble, the runs of a sweep): made once by [`chirps`] and shared.
struct Chirps {
    /// e^{2 pi i n / (2N)}, n < 2N.
    tw: Twiddles,
    /// W^{s0 q} W^{q^2/2}, q < P + G - 1 (P without a rotation).
    chirp_out: Vec<Complex64>,
    /// FFT_M(b) / M, b the chirp W^{-m^2/2} laid out circularly.
    kernel: Vec<Complex64>,
    /// The inputs' shift from j0 = 0, W^{i^2/2}, i < S ([`shift`]; empty without a rotation).
    shift0: Vec<Complex64>,
}

/// The grid and layout that fix a synthesis's [`Chirps`]: N, M, the rows of a transform
/// P + G - 1, the arc S and its first bin s0 (mod N), and whether it rotates.
#[derive(Clone, Copy, PartialEq)]
struct Layout {
    n_fft: usize,
    m: usize,
    rows: usize,
    span: usize,
    s0: usize,
    rotated: bool,
}

/// One transform's buffer and the FFTs' scratch.
struct Work {
    buf: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl std::fmt::Debug for ChunkedSynthesis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChunkedSynthesis")
            .field("n_fft", &self.n_fft)
            .field("k0", &self.k0)
            .field("components", &self.nk)
            .field("channels", &self.nch)
            .field("active", &self.active())
            .field("paired", &self.paired)
            .field("chunk", &self.chunk)
            .field("transform", &self.m)
            .field("rotation_step", &self.step)
            .finish()
    }
}

/// Smallest 2^a 3^b 5^c >= n (the fast transform lengths).
pub fn fast_len(n: usize) -> usize {
    let n = n.max(1);
    smooth_lengths(n, n.next_power_of_two(), true)[0]
}

/// The numbers 2^a 3^b (5^c too when `fives`) in [lo, hi], increasing.
fn smooth_lengths(lo: usize, hi: usize, fives: bool) -> Vec<usize> {
    let mut out = Vec::new();
    let mut p5 = 1usize;
    while p5 <= hi {
        let mut p3 = p5;
        while p3 <= hi {
            let mut p2 = p3;
            while p2 <= hi {
                if p2 >= lo {
                    out.push(p2);
                }
                p2 *= 2;
            }
            p3 *= 3;
        }
        if !fives {
            break;
        }
        p5 *= 5;
    }
    out.sort_unstable();
    out
}

fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The rotation step G = N / gcd(N, M) (module docs).
fn rotation_step(n_fft: usize, m: usize) -> usize {
    n_fft / gcd(n_fft, m)
}

/// The transform M, the rows per fill P and the rotation step G (0: none) for an arc of S
/// inputs on the grid of N, automatic or for `chunk` rows. A rotated transform needs
/// M >= S + P + G - 2 (the P rows from any start, rounded down to a multiple of G).
fn layout(n_fft: usize, span: usize, chunk: Option<usize>) -> (usize, usize, usize) {
    let fits = |m: usize, p: usize| {
        let g = rotation_step(n_fft, m);
        (m + 2 >= span + p + g).then_some(g)
    };
    match chunk {
        Some(p) => {
            let m_old = fast_len(span + p - 1);
            smooth_lengths(m_old, 2 * m_old, true)
                .into_iter()
                .find_map(|m| fits(m, p).map(|g| (m, p, g)))
                .unwrap_or((m_old, p, 0))
        }
        None => {
            let cap = MAX_TRANSFORM.max((2 * span).next_power_of_two());
            let m0 = (AUTO_SPAN_FACTOR * span).next_power_of_two().clamp(MIN_TRANSFORM, cap);
            // P >= M / 2 rows and G <= M / 64: at most 1/64 of the rows transformed twice.
            let rotated = |m: usize| {
                let g = rotation_step(n_fft, m);
                (64 * g <= m && 2 * (span + g) <= m + 4).then(|| (m, m + 2 - span - g, g))
            };
            let lengths = smooth_lengths(m0 / 2, m0, false);
            let share = m0 / ROTATED_SHARE.1 * ROTATED_SHARE.0;
            lengths
                .iter()
                .rev()
                .filter(|&&m| m <= share)
                .chain(lengths.iter().rev())
                .find_map(|&m| rotated(m))
                .unwrap_or((m0, m0 + 1 - span, 0))
        }
    }
}

/// The forward and inverse plans of length `m` (rustfft plans, twiddles included), kept by the
/// process so that runs after the first reuse them instead of computing them again.
fn plans(m: usize) -> Plans {
    static PLANS: Kept<usize, Plans> = Kept::new(PLANS_KEPT);
    PLANS.get(m, make_plans)
}

type Plans = (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>);

fn make_plans(&m: &usize) -> Plans {
    let mut planner = FftPlanner::new();
    (planner.plan_fft_forward(m), planner.plan_fft_inverse(m))
}

/// The chirps of `layout` (module docs), kept by the process like the plans: a sea on a grid
/// seen before (another seed, another body, the next run of a sweep) reuses them instead of
/// paying a transform of M points and three tables again.
fn chirps(layout: Layout, fwd: &dyn Fft<f64>) -> Arc<Chirps> {
    static CHIRPS: Kept<Layout, Chirps> = Kept::new(CHIRPS_KEPT);
    CHIRPS.get_shared(layout, |l| make_chirps(l, fwd))
}

fn make_chirps(l: &Layout, fwd: &dyn Fft<f64>) -> Chirps {
    let Layout { n_fft, m, rows, span, s0, rotated } = *l;
    let two_n = 2 * n_fft as u128;
    // e^{2 pi i n / (2N)} for the integer n reduced mod 2N.
    let tw = Twiddles::new(2 * n_fft);
    let at = |e: u128| tw.at((e % two_n) as usize);
    // W^{s0 q} W^{q^2/2} = e^{2 pi i (q^2 + 2 (s0 mod N) q) / (2N)}.
    let s0w = s0 as u128;
    let chirp_out = (0..rows as u128).map(|q| at(q * q + 2 * s0w * q)).collect();
    // b_m = W^{-m^2/2} at m = 0 .. P'-1 (index m) and m = -(S-1) .. -1 (index M + m).
    let mut kernel = vec![Complex64::new(0.0, 0.0); m];
    for (i, b) in kernel.iter_mut().enumerate() {
        let lag = if i < rows {
            i
        } else if i + span > m {
            m - i
        } else {
            continue;
        };
        *b = at((lag as u128) * (lag as u128)).conj();
    }
    let mut scratch = vec![Complex64::new(0.0, 0.0); fwd.get_inplace_scratch_len()];
    fwd.process_with_scratch(&mut kernel, &mut scratch);
    let scale = 1.0 / m as f64;
    kernel.iter_mut().for_each(|z| *z *= scale);
    let shift0 = if rotated { shift(&tw, n_fft, s0, span, 0) } else { Vec::new() };
    Chirps { tw, chirp_out, kernel, shift0 }
}

/// W^{i^2/2} W^{(s0 + i) j0} = e^{2 pi i (i^2 + 2 ((s0 + i) j0 mod N)) / (2N)}, i < S, on the
/// grid of N (`tw`: e^{2 pi i n / (2N)}), the exponents stepped in integers.
fn shift(tw: &Twiddles, n_fft: usize, s0: usize, span: usize, j0: usize) -> Vec<Complex64> {
    let n = n_fft as u64;
    let two_n = 2 * n;
    let step = j0 as u64 % n;
    // 2 (s0 + i) j0 mod 2N and i^2 mod 2N.
    let mut lin = 2 * ((s0 as u128 * step as u128) % n as u128) as u64;
    let mut sq = 0u64;
    let mut out = Vec::with_capacity(span);
    for i in 0..span as u64 {
        let e = sq + lin;
        out.push(tw.at((if e >= two_n { e - two_n } else { e }) as usize));
        lin += 2 * step;
        if lin >= two_n {
            lin -= two_n;
        }
        sq = (sq + 2 * i + 1) % two_n;
    }
    out
}

/// A few values by key, made once and shared while the process keeps them: at most `cap`
/// keys, the oldest dropped first (values handed out stay valid: they are reference-counted).
/// A value is made under the lock, so threads asking for the same key at once make it once.
struct Kept<K, V> {
    cap: usize,
    inner: Mutex<Vec<(K, Arc<V>)>>,
}

impl<K: PartialEq + Copy, V> Kept<K, V> {
    const fn new(cap: usize) -> Self {
        Kept { cap, inner: Mutex::new(Vec::new()) }
    }

    /// The value of `key`, made by `make` if it is not kept.
    fn get_shared(&self, key: K, make: impl FnOnce(&K) -> V) -> Arc<V> {
        let mut kept = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, v)) = kept.iter().find(|(k, _)| *k == key) {
            return Arc::clone(v);
        }
        let v = Arc::new(make(&key));
        if kept.len() >= self.cap {
            kept.remove(0);
        }
        kept.push((key, Arc::clone(&v)));
        v
    }
}

impl<K: PartialEq + Copy, V: Clone> Kept<K, V> {
    /// A copy of the value of `key` (cheap for handles such as plans).
    fn get(&self, key: K, make: impl FnOnce(&K) -> V) -> V {
        V::clone(&self.get_shared(key, make))
    }
}

/// Where a transform's result goes: column pointers (first row) and row strides into the
/// caller's blocks, for the real and (paired) imaginary parts. The columns point into blocks
/// that `fill_into` borrows mutably for the whole call, every active channel its own column.
#[derive(Clone, Copy)]
struct Column {
    ptr: *mut f64,
    stride: usize,
}

/// One transform of a chunk: active channels `a` (and `b`, paired), the `idx`-th unit.
#[derive(Clone, Copy)]
struct Unit {
    idx: usize,
    a: usize,
    b: Option<usize>,
}

/// How a chunk's transforms get their inputs' transform: rotated by `r` bins from the first
/// chunk's (the results then times `phase`), or by transforming the inputs times `shift`.
enum Inputs {
    Rotated { r: usize },
    Shifted { shift: Vec<Complex64> },
}

impl ChunkedSynthesis {
    /// The components w_k = (k0 + k) dw, k < K, of amplitudes `c` (K) and transfer functions
    /// `transfer` (K, n_ch) on the grid of `n_fft` (k0 + K <= n_fft / 2, as
    /// [`super::synthesize_grid`]), for real rows ([`Self::fill_into`]): two active channels per
    /// transform. `chunk`: rows per fill (None: automatic, [`AUTO_SPAN_FACTOR`]).
    pub fn new(
        c: ArrayView1<Complex64>,
        k0: usize,
        transfer: ArrayView2<Complex64>,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> Result<Self> {
        Self::build(c, k0, transfer, n_fft, chunk, true, true)
    }

    /// As [`Self::new`], for analytic series ([`Self::fill_analytic`]): one channel per
    /// transform on the arc of the K bins alone (real rows work too, at one transform each).
    pub fn analytic(
        c: ArrayView1<Complex64>,
        k0: usize,
        transfer: ArrayView2<Complex64>,
        n_fft: usize,
        chunk: Option<usize>,
    ) -> Result<Self> {
        Self::build(c, k0, transfer, n_fft, chunk, false, true)
    }

    /// As [`Self::new`] (`pairs`) or [`Self::analytic`], every fill transforming its inputs
    /// (no rotation): the tests' reference.
    #[cfg(test)]
    fn unrotated(
        c: ArrayView1<Complex64>,
        k0: usize,
        transfer: ArrayView2<Complex64>,
        n_fft: usize,
        chunk: Option<usize>,
        pairs: bool,
    ) -> Result<Self> {
        Self::build(c, k0, transfer, n_fft, chunk, pairs, false)
    }

    fn build(
        c: ArrayView1<Complex64>,
        k0: usize,
        transfer: ArrayView2<Complex64>,
        n_fft: usize,
        chunk: Option<usize>,
        pairs: bool,
        rotate: bool,
    ) -> Result<Self> {
        let nk = c.len();
        let (nt, nch) = transfer.dim();
        if nt != nk {
            return Err(FostError::input("transfer", format!("{nt} rows for {nk} components")));
        }
        if n_fft < 2 || k0 + nk > n_fft / 2 {
            return Err(FostError::input("n_fft", format!("{n_fft} too small for components {k0}..{}", k0 + nk)));
        }
        if chunk == Some(0) {
            return Err(FostError::input("chunk", "must be >= 1"));
        }
        if c.iter().chain(transfer.iter()).any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(FostError::input("components", "non-finite amplitude or transfer function"));
        }
        let mut d = Vec::new();
        let mut src = Vec::with_capacity(nch);
        for ch in 0..nch {
            let dc: Vec<Complex64> = (0..nk).map(|k| c[k] * transfer[[k, ch]]).collect();
            if dc.iter().any(|z| *z != Complex64::new(0.0, 0.0)) {
                src.push(Some(d.len() / nk));
                d.extend(dc);
            } else {
                src.push(None);
            }
        }
        let n_active = d.len() / nk.max(1);
        let paired = pairs && n_active >= 2;
        let span = if paired { 2 * (k0 + nk) - 1 } else { nk.max(1) };
        let (m, chunk, step) = layout(n_fft, span, chunk);
        let step = if rotate { step } else { 0 };
        // Rows of each transform: P, and G - 1 more for a start rounded down to a multiple of G.
        let rows = chunk + step.max(1) - 1;
        let s0 = if paired { n_fft - (k0 + nk - 1) } else { k0 };
        let (fwd, inv) = plans(m);
        let chirps = chirps(Layout { n_fft, m, rows, span, s0, rotated: step > 0 }, &*fwd);
        let mut syn = Self {
            n_fft,
            k0,
            nk,
            nch,
            chunk,
            m,
            span,
            paired,
            step,
            d,
            n_active,
            src,
            chirps,
            first: Vec::new(),
            fwd,
            inv,
            work: Mutex::new(Vec::new()),
        };
        if step > 0 {
            // The inputs' transform of every unit at j0 = 0 (shift(0) = W^{i^2/2}).
            let shift = &syn.chirps.shift0;
            let units = syn.units(syn.paired);
            let mut first = vec![Complex64::new(0.0, 0.0); units.len() * m];
            let mut w = syn.new_work();
            for (u, x) in units.iter().zip(first.chunks_exact_mut(m)) {
                syn.load(u, shift, x);
                syn.fwd.process_with_scratch(x, &mut w.scratch);
            }
            syn.first = first;
            syn.pool().push(w);
            if !syn.paired {
                // Every fill then rotates: the components are not needed again.
                syn.d = Vec::new();
            }
        }
        Ok(syn)
    }

    /// Rows filled per call at most.
    pub fn chunk(&self) -> usize {
        self.chunk
    }

    /// Number of channels.
    pub fn channels(&self) -> usize {
        self.nch
    }

    /// Points of each transform (M).
    pub fn transform_len(&self) -> usize {
        self.m
    }

    /// Whether two channels share a transform.
    pub fn paired(&self) -> bool {
        self.paired
    }

    /// Rows between the starts whose inputs' transform is a rotation of the first's
    /// (N / gcd(N, M)); 0 where every fill transforms its inputs (module docs).
    pub fn rotation_step(&self) -> usize {
        self.step
    }

    /// Numbers held (complex counted as two): the components, chirps and transform, the first
    /// chunk's transforms, and the FFT buffers kept (one per thread that filled at once).
    pub fn held_len(&self) -> usize {
        let work: usize = self.pool().iter().map(|w| w.buf.len() + w.scratch.len()).sum();
        2 * (self.d.len() + self.chirps.chirp_out.len() + self.chirps.kernel.len() + self.first.len() + work)
    }

    /// Rows [j0, j0 + rows) of every channel into row-major blocks (rows, width) whose widths
    /// sum to n_ch (rows <= [`Self::chunk`]); every element is written, a zero channel as
    /// exact zeros. The transforms run one after another on the caller's thread.
    pub fn fill_into(&self, j0: usize, out: &mut [ArrayViewMut2<f64>]) -> Result<()> {
        let rows = out.first().map_or(0, |b| b.nrows());
        let widths: Vec<usize> = out.iter().map(|b| b.ncols()).collect();
        if widths.iter().sum::<usize>() != self.nch || out.iter().any(|b| b.nrows() != rows || !b.is_standard_layout())
        {
            return Err(FostError::input(
                "split",
                format!("row-major blocks of {widths:?} columns for {} channels", self.nch),
            ));
        }
        if rows > self.chunk {
            return Err(FostError::input("rows", format!("{rows} rows, at most {} per fill", self.chunk)));
        }
        // The zero channels' columns, then each active channel's column pointer.
        let mut ch = 0;
        for block in out.iter_mut() {
            for mut column in block.columns_mut() {
                if self.src[ch].is_none() {
                    column.fill(0.0);
                }
                ch += 1;
            }
        }
        if rows == 0 || self.active() == 0 {
            return Ok(());
        }
        let mut cols = vec![Column { ptr: std::ptr::null_mut(), stride: 0 }; self.active()];
        let mut ch = 0;
        for block in out.iter_mut() {
            let (width, base) = (block.ncols(), block.as_mut_ptr());
            for col in 0..width {
                if let Some(a) = self.src[ch] {
                    cols[a] = Column { ptr: base.wrapping_add(col), stride: width };
                }
                ch += 1;
            }
        }
        self.run(self.paired, j0, rows, |u, ys, chirp| {
            let (ca, cb) = (cols[u.a], u.b.map(|b| cols[b]));
            for (q, (z, w)) in ys.iter().zip(chirp).enumerate() {
                let v = z * w;
                // SAFETY: q < rows, the rows of the column's block (`Column`).
                unsafe {
                    *ca.ptr.add(q * ca.stride) = v.re;
                    if let Some(cb) = cb {
                        *cb.ptr.add(q * cb.stride) = v.im;
                    }
                }
            }
        });
        Ok(())
    }

    /// The complex series z_j = sum_k c_k T_ch(w_k) W^{(k0 + k) j} of every channel (whose
    /// real part [`Self::fill_into`] writes; its imaginary part the Hilbert transform's), rows
    /// [j0, j0 + rows), one vector per channel (a zero channel: empty). One transform per
    /// channel (cheapest when made by [`Self::analytic`]).
    pub fn fill_analytic(&self, j0: usize, rows: usize) -> Result<Vec<Vec<Complex64>>> {
        if rows > self.chunk {
            return Err(FostError::input("rows", format!("{rows} rows, at most {} per fill", self.chunk)));
        }
        // Each series collected from its transform's rows (no zeroed buffer filled after).
        let mut series = vec![Vec::new(); self.active()];
        if rows > 0 {
            self.run(false, j0, rows, |u, ys, chirp| {
                series[u.a] = ys.iter().zip(chirp).map(|(z, w)| z * w).collect();
            });
        }
        let mut series = series.into_iter();
        Ok(self.src.iter().map(|s| s.map_or_else(Vec::new, |_| series.next().expect("one per active"))).collect())
    }

    fn active(&self) -> usize {
        self.n_active
    }

    /// The transforms of a chunk: pairs of consecutive active channels (the last alone when
    /// their number is odd), or every channel alone.
    fn units(&self, paired: bool) -> Vec<Unit> {
        let na = self.active();
        if paired && self.paired {
            (0..na.div_ceil(2)).map(|u| Unit { idx: u, a: 2 * u, b: (2 * u + 1 < na).then_some(2 * u + 1) }).collect()
        } else {
            (0..na).map(|a| Unit { idx: a, a, b: None }).collect()
        }
    }

    fn pool(&self) -> std::sync::MutexGuard<'_, Vec<Work>> {
        self.work.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn new_work(&self) -> Work {
        Work {
            buf: vec![Complex64::new(0.0, 0.0); self.m],
            scratch: vec![
                Complex64::new(0.0, 0.0);
                self.fwd.get_inplace_scratch_len().max(self.inv.get_inplace_scratch_len())
            ],
        }
    }

    /// Every unit's transform for rows [j0, j0 + rows), `emit` reading its convolution y_q at those rows and the output chirp
    /// to multiply them by (module docs).
    fn run(&self, paired: bool, j0: usize, rows: usize, mut emit: impl FnMut(&Unit, &[Complex64], &[Complex64])) {
        let units = self.units(paired);
        // A rotation serves the units the first chunk's transforms were made for.
        let rotated = self.step > 0 && (paired || !self.paired);
        let (inputs, skip, chirp) = if rotated {
            // j0 = ja + delta, G | ja: the rows delta .. delta + rows of the transform from ja,
            // whose inputs' transform is the first one rotated by r = ja M / N bins, times
            // W^{s0 ja} (module docs).
            let (n, m) = (self.n_fft as u128, self.m as u128);
            let delta = j0 % self.step;
            let ja = (j0 - delta) as u128;
            let r = ((ja / self.step as u128) * (m / gcd(self.n_fft, self.m) as u128) % m) as usize;
            let phase = self.chirps.tw.at((2 * (self.s0() as u128 * (ja % n) % n)) as usize);
            let chirp: Vec<Complex64> = self.chirps.chirp_out[delta..delta + rows].iter().map(|w| w * phase).collect();
            (Inputs::Rotated { r }, delta, Cow::Owned(chirp))
        } else {
            (Inputs::Shifted { shift: self.shift(j0) }, 0, Cow::Borrowed(&self.chirps.chirp_out[..rows]))
        };
        // Serially, on the caller's thread: on rayon's pool the transforms of a chunk cost
        // 4 to 16 % more CPU of a whole run (waking and spinning workers once per chunk,
        // `docs/performance.md`), and the runs of an ensemble are parallel already.
        let mut w = self.pool().pop().unwrap_or_else(|| self.new_work());
        for u in &units {
            match &inputs {
                Inputs::Rotated { r } => self.convolve_rotated(u, *r, &mut w),
                Inputs::Shifted { shift } => self.convolve(u, shift, &mut w),
            }
            emit(u, &w.buf[skip..skip + rows], &chirp);
        }
        self.pool().push(w);
    }

    /// The arc's first bin s0 reduced mod N (module docs).
    fn s0(&self) -> usize {
        if self.paired {
            self.n_fft - (self.k0 + self.nk - 1)
        } else {
            self.k0
        }
    }

    /// The inputs' shift from `j0` ([`shift`]).
    fn shift(&self, j0: usize) -> Vec<Complex64> {
        shift(&self.chirps.tw, self.n_fft, self.s0(), self.span, j0)
    }

    /// The inputs E_i W^{i^2/2} of unit `u` (module docs) into `buf` (M points), zero-padded.
    fn load(&self, u: &Unit, shift: &[Complex64], buf: &mut [Complex64]) {
        let (nk, zero) = (self.nk, Complex64::new(0.0, 0.0));
        let da = &self.d[u.a * nk..(u.a + 1) * nk];
        if self.paired {
            // Bin k0 + k at index B + k0 + k, bin -(k0 + k) at B - k0 - k, B = k0 + K - 1; the
            // gap between -k0 and k0 and the padding zero.
            let b0 = self.k0 + nk - 1;
            match u.b {
                Some(b) => {
                    let db = &self.d[b * nk..(b + 1) * nk];
                    // Indices b0 - k0 + 1 .. b0 + k0 - 1 (the gap) and past the arc stay zero.
                    if self.k0 > 0 {
                        buf[b0 + 1 - self.k0..b0 + self.k0].fill(zero);
                    }
                    buf[self.span..].fill(zero);
                    for (bin, (x, y)) in (self.k0..).zip(da.iter().zip(db)) {
                        // (d_a + i d_b) / 2 and (conj d_a + i conj d_b) / 2 (module docs).
                        let zp = Complex64::new(0.5 * (x.re - y.im), 0.5 * (x.im + y.re));
                        let zm = Complex64::new(0.5 * (x.re + y.im), 0.5 * (y.re - x.im));
                        if bin == 0 {
                            buf[b0] = Complex64::new(x.re, y.re) * shift[b0];
                        } else {
                            buf[b0 + bin] = zp * shift[b0 + bin];
                            buf[b0 - bin] = zm * shift[b0 - bin];
                        }
                    }
                }
                None => {
                    // Only the bins k0 .. k0 + K - 1 (indices b0 + k0 ..) are non-zero.
                    buf[..b0 + self.k0].fill(zero);
                    buf[self.span..].fill(zero);
                    for (bin, x) in (self.k0..).zip(da) {
                        buf[b0 + bin] = x * shift[b0 + bin];
                    }
                }
            }
        } else {
            for ((b, x), s) in buf.iter_mut().zip(da).zip(shift) {
                *b = x * s;
            }
            buf[self.span..].fill(zero);
        }
    }

    /// The inputs E_i W^{i^2/2} of unit `u` (module docs) into `w.buf`, zero-padded to M, and
    /// their circular convolution with the chirp, by FFT; y_q in `w.buf[..P]`.
    fn convolve(&self, u: &Unit, shift: &[Complex64], w: &mut Work) {
        self.load(u, shift, &mut w.buf);
        self.fwd.process_with_scratch(&mut w.buf, &mut w.scratch);
        for (b, k) in w.buf.iter_mut().zip(&self.chirps.kernel) {
            *b *= k;
        }
        self.inv.process_with_scratch(&mut w.buf, &mut w.scratch);
    }

    /// The convolution of unit `u` from a start whose inputs' transform is the first chunk's
    /// rotated by `r` bins, X[k] = X_first[(k - r) mod M] (module docs), into `w.buf`.
    fn convolve_rotated(&self, u: &Unit, r: usize, w: &mut Work) {
        let m = self.m;
        let (lo, hi) = self.first[u.idx * m..(u.idx + 1) * m].split_at(m - r);
        let (head, tail) = w.buf.split_at_mut(r);
        let (kh, kt) = self.chirps.kernel.split_at(r);
        for ((b, x), k) in head.iter_mut().zip(hi).zip(kh) {
            *b = x * k;
        }
        for ((b, x), k) in tail.iter_mut().zip(lo).zip(kt) {
            *b = x * k;
        }
        self.inv.process_with_scratch(&mut w.buf, &mut w.scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::input_field;
    use crate::waves::{synthesize_direct, synthesize_grid};
    use ndarray::{s, Array1, Array2};

    use crate::waves::test_cases::case;

    /// Rows [j0, j0 + len) in chunks of the synthesizer's size, split into blocks [1, n_ch - 1].
    fn chunked(syn: &ChunkedSynthesis, j0: usize, len: usize) -> Array2<f64> {
        let nch = syn.channels();
        let mut out = Array2::from_elem((len, nch), f64::NAN);
        let mut j = 0;
        while j < len {
            let rows = syn.chunk().min(len - j);
            let mut a = Array2::from_elem((rows, 1), f64::NAN);
            let mut b = Array2::from_elem((rows, nch - 1), f64::NAN);
            syn.fill_into(j0 + j, &mut [a.view_mut(), b.view_mut()]).unwrap();
            out.slice_mut(s![j..j + rows, 0..1]).assign(&a);
            out.slice_mut(s![j..j + rows, 1..]).assign(&b);
            j += rows;
        }
        out
    }

    fn max_rel(a: ndarray::ArrayView2<f64>, b: ndarray::ArrayView2<f64>) -> f64 {
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        a.iter().zip(b.iter()).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
    }

    /// Equal to the direct sum of cosines to 1e-12 of the largest value: odd and even n_fft,
    /// k0 = 0 and > 0, chunks of 1 row to the whole series, starts j0 > 0 and past n_fft (the
    /// series is periodic), a zero channel written as exact zeros.
    #[test]
    fn chunks_equal_the_direct_sum() {
        let h = 0.1;
        for (n_fft, k0, nk, ns) in
            [(360, 7, 40, 353), (375, 0, 60, 375), (1024, 3, 29, 1000), (243, 30, 90, 200), (1001, 1, 499, 1001)]
        {
            let (c, t) = case(nk, 4, &[2], 0x2545_f491_4f6c_dd1d + n_fft as u64);
            let dw = std::f64::consts::TAU / (n_fft as f64 * h);
            let w = Array1::from_iter((0..nk).map(|k| (k0 + k) as f64 * dw));
            let direct = synthesize_direct(w.view(), c.view(), t.view(), h, ns + n_fft).unwrap();
            for chunk in [Some(1), Some(7), Some(64), Some(ns), None] {
                let syn = ChunkedSynthesis::new(c.view(), k0, t.view(), n_fft, chunk).unwrap();
                for j0 in [0, 1, 37, n_fft / 2, n_fft - 3] {
                    let len = ns.min(ns + n_fft - j0).min(600);
                    let got = chunked(&syn, j0, len);
                    let want = direct.slice(s![j0..j0 + len, ..]);
                    let err = max_rel(got.view(), want);
                    assert!(err < 1e-12, "n_fft {n_fft} chunk {chunk:?} j0 {j0}: {err:e}");
                    assert!(got.column(2).iter().all(|&v| v == 0.0));
                }
            }
        }
    }

    /// A 3-hour sea at dt/2 = 0.025 s (n_fft = 437400, K = 7289 components from bin 1, 7
    /// channels, 2 zero): chunks across the whole range, paired, equal the full polyphase
    /// synthesis to 1e-14 of the largest value (1.3e-15 measured).
    #[test]
    fn chunks_equal_the_full_synthesis_on_a_three_hour_sea() {
        let (n_fft, ns, k0, nk) = (437_400, 432_001, 1, 7289);
        let (c, t) = case(nk, 7, &[2, 4], 7);
        let full = synthesize_grid(c.view(), k0, t.view(), n_fft, ns).unwrap();
        let syn = ChunkedSynthesis::new(c.view(), k0, t.view(), n_fft, None).unwrap();
        // M = 46656 = 2^6 3^6 (3/4 of 2^16 at most), G = N / gcd(N, M) = 75 rows.
        assert!(syn.paired() && syn.transform_len() == 46_656 && syn.rotation_step() == 75, "{syn:?}");
        assert!(2 * syn.chunk() >= syn.transform_len(), "{syn:?}");
        let got = chunked(&syn, 0, ns);
        let err = max_rel(got.view(), full.view());
        assert!(err < 1e-14, "{err:e}");
        assert!(got.column(4).iter().all(|&v| v == 0.0));
        // A chunk starting at an arbitrary row equals the same rows of the full series.
        let mid = chunked(&syn, 300_001, 5000);
        assert!(max_rel(mid.view(), full.slice(s![300_001..305_001, ..])) < 1e-14);
        // Serial (on a rayon worker) and on the pool's threads: the same numbers.
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        assert_eq!(pool.install(|| chunked(&syn, 100_000, 50_000)), chunked(&syn, 100_000, 50_000));
    }

    /// Channels of (n_ch, zero channels) with 0 to 7 active: even and odd counts, a lone one,
    /// none.
    const LAYOUTS: [(usize, &[usize]); 9] =
        [(1, &[]), (2, &[]), (3, &[]), (4, &[1]), (5, &[]), (6, &[0, 5]), (7, &[2, 4]), (7, &[]), (3, &[0, 1, 2])];

    /// The paired transforms (two channels each, the last alone when odd) and the single-channel
    /// path ([`ChunkedSynthesis::analytic`], one transform per channel) equal the polyphase
    /// table to 1e-14 of the largest value, zero channels exact zeros: k0 = 0 and > 0, even
    /// and odd n_fft, chunks of 1 row to all rows and the automatic one, starts j0 > 0 and past
    /// the period.
    #[test]
    fn pairs_equal_single_channels_and_the_table() {
        for (n_fft, k0, nk, ns) in [(360, 0, 40, 353), (1024, 3, 29, 1000), (243, 30, 90, 200), (1001, 1, 499, 1001)] {
            for (nch, zero) in LAYOUTS {
                let (c, t) = case(nk, nch, zero, 0x9e37_79b9_7f4a_7c15 + nch as u64);
                let table = synthesize_grid(c.view(), k0, t.view(), n_fft, n_fft).unwrap();
                let active = nch - zero.len();
                for chunk in [Some(1), Some(13), Some(ns), None] {
                    let paired = ChunkedSynthesis::new(c.view(), k0, t.view(), n_fft, chunk).unwrap();
                    let single = ChunkedSynthesis::analytic(c.view(), k0, t.view(), n_fft, chunk).unwrap();
                    assert_eq!(paired.paired(), active >= 2);
                    assert!(!single.paired());
                    for j0 in [0, 17, n_fft - 5 + n_fft] {
                        let len = ns.min(n_fft - j0 % n_fft);
                        let want = table.slice(s![j0 % n_fft..j0 % n_fft + len, ..]);
                        for syn in [&paired, &single] {
                            let got = chunked(syn, j0, len);
                            for &z in zero {
                                assert!(got.column(z).iter().all(|&v| v == 0.0));
                            }
                            if active > 0 {
                                let err = max_rel(got.view(), want);
                                assert!(err < 1e-14, "n_fft {n_fft} {syn:?} chunk {chunk:?} j0 {j0}: {err:e}");
                            }
                        }
                    }
                }
            }
        }
    }

    /// x_j = Re sum_k d_k e^{2 pi i m / N} and its analytic Im part, m = (k0 + k) j mod N in
    /// integers: every angle below 2 pi.
    fn exact_sum(d: &[Complex64], k0: usize, n_fft: usize, j: usize) -> Complex64 {
        d.iter()
            .enumerate()
            .map(|(k, dk)| {
                let m = ((k0 + k) as u128 * j as u128 % n_fft as u128) as f64;
                dk * Complex64::from_polar(1.0, std::f64::consts::TAU * m / n_fft as f64)
            })
            .sum()
    }

    /// A few components on the 3-hour grid (n_fft = 437400) at bins from 0 and from 3000 (a wide
    /// gap between the mirrored bins), rows from 0, mid-record and across the period: real rows
    /// (paired and alone) and analytic series (both constructors) equal the direct sum of
    /// cosines with exactly reduced phases to 1e-13 of the largest value.
    #[test]
    fn chunks_equal_a_closed_form_sum() {
        let n_fft = 437_400;
        for k0 in [0, 3000] {
            let (c, t) = case(5, 3, &[], 11 + k0 as u64);
            let d: Vec<Vec<Complex64>> = (0..3).map(|ch| (0..5).map(|k| c[k] * t[[k, ch]]).collect()).collect();
            for j0 in [0, 300_001, n_fft - 40] {
                let rows = 80;
                let want: Vec<Vec<Complex64>> =
                    d.iter().map(|dc| (0..rows).map(|q| exact_sum(dc, k0, n_fft, j0 + q)).collect()).collect();
                let scale = want.iter().flatten().fold(0.0f64, |m, z| m.max(z.re.abs()).max(z.im.abs()));
                for chunk in [Some(7), Some(rows), None] {
                    for syn in [
                        ChunkedSynthesis::new(c.view(), k0, t.view(), n_fft, chunk).unwrap(),
                        ChunkedSynthesis::analytic(c.view(), k0, t.view(), n_fft, chunk).unwrap(),
                    ] {
                        let (got, analytic) = both(&syn, j0, rows);
                        for ch in 0..3 {
                            for q in 0..rows {
                                let w = want[ch][q];
                                assert!((got[[q, ch]] - w.re).abs() < 1e-13 * scale, "{syn:?} j {}", j0 + q);
                                assert!((analytic[ch][q] - w).norm() < 1e-13 * scale, "{syn:?} j {}", j0 + q);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Rows of every channel, real (`fill_into`) and analytic (`fill_analytic`), from `j0`.
    fn both(syn: &ChunkedSynthesis, j0: usize, len: usize) -> (Array2<f64>, Vec<Vec<Complex64>>) {
        let mut analytic = vec![Vec::new(); syn.channels()];
        let mut j = 0;
        while j < len {
            let r = syn.chunk().min(len - j);
            for (a, part) in analytic.iter_mut().zip(syn.fill_analytic(j0 + j, r).unwrap()) {
                a.extend(part);
            }
            j += r;
        }
        (chunked(syn, j0, len), analytic)
    }

    /// A fill whose inputs' transform is the first chunk's rotated by j0 M / N bins equals the
    /// fill that transforms its inputs, to 1e-14 of the largest value, real and analytic rows:
    /// grids whose N shares factors with a fast length (rotation used, starts that are and are
    /// not multiples of G, past the period) and one that does not (N = 1001 = 7 11 13: no
    /// automatic rotation, the same code as before; a given chunk may still rotate with
    /// G = N, its transform at most twice the smallest).
    #[test]
    fn rotated_transforms_equal_transformed_inputs() {
        for (n_fft, k0, nk, rotates) in [
            (360, 0, 40, true),
            (1024, 3, 29, true),
            (145_800, 1, 300, true),
            (437_400, 2, 600, true),
            (1001, 1, 499, false),
        ] {
            let (c, t) = case(nk, 5, &[3], 0x51_7cc1_b727_220a + n_fft as u64);
            for chunk in [Some(1), Some(37), Some(300), None] {
                for pairs in [true, false] {
                    let make = if pairs { ChunkedSynthesis::new } else { ChunkedSynthesis::analytic };
                    let rot = make(c.view(), k0, t.view(), n_fft, chunk).unwrap();
                    let plain = ChunkedSynthesis::unrotated(c.view(), k0, t.view(), n_fft, chunk, pairs).unwrap();
                    if chunk.is_none() {
                        assert_eq!(rot.rotation_step() > 0, rotates, "{rot:?}");
                    }
                    assert_eq!((plain.rotation_step(), plain.chunk()), (0, rot.chunk()), "{plain:?}");
                    let g = rot.rotation_step().max(1);
                    for j0 in [0, 1, g, 3 * g + g / 2, n_fft / 3, 2 * n_fft - 7] {
                        let len = 320.min(n_fft);
                        let (got, got_a) = both(&rot, j0, len);
                        let (want, want_a) = both(&plain, j0, len);
                        let err = max_rel(got.view(), want.view());
                        assert!(err < 1e-14, "{rot:?} j0 {j0}: {err:e}");
                        assert!(got.column(3).iter().all(|&v| v == 0.0));
                        let scale = want_a.iter().flatten().fold(0.0f64, |m, z| m.max(z.norm()));
                        for (a, b) in got_a.iter().zip(&want_a) {
                            assert_eq!(a.len(), b.len());
                            let e = a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).norm()));
                            assert!(e < 1e-14 * scale, "{rot:?} j0 {j0}: {e:e}");
                        }
                    }
                }
            }
        }
    }

    /// The automatic layouts of the 1- and 3-hour seas: a 2^a 3^b transform of at most 3/4 of
    /// the power of two, G = N / gcd(N, M), P = M - S - G + 2 rows (M >= S + P + G - 2).
    #[test]
    fn automatic_layouts() {
        // (N, S): 1 hour paired (K = 2429 from bin 1), 3 hours paired, 3 hours alone (Newman).
        for (n_fft, span, m, g) in
            [(145_800, 4859, 23_328, 25), (437_400, 14_579, 46_656, 75), (437_400, 7289, 23_328, 75)]
        {
            let (mm, p, gg) = layout(n_fft, span, None);
            assert_eq!((mm, gg, p), (m, g, m + 2 - span - g), "N {n_fft} S {span}");
            assert_eq!(rotation_step(n_fft, m), g);
        }
        // No length shares enough of N = 1001's factors: the power of two, no rotation.
        assert_eq!(layout(1001 * 64, 4000, None), (32_768, 32_768 + 1 - 4000, 0));
        assert_eq!(smooth_lengths(10, 40, true), [10, 12, 15, 16, 18, 20, 24, 25, 27, 30, 32, 36, 40]);
        assert_eq!(smooth_lengths(10, 40, false), [12, 16, 18, 24, 27, 32, 36]);
        assert_eq!((gcd(437_400, 46_656), gcd(7, 0), gcd(12, 18)), (5832, 7, 6));
    }

    /// The process-wide plans: one per length and direction, shared by every sea of that
    /// length (the same Arc), the right length for seas of different lengths made in turn, and
    /// still right after the cache drops the oldest; rows from the cached plans equal, bit for bit,
    /// rows from plans made afresh by a planner of their own.
    #[test]
    fn plans_are_cached_by_length() {
        let (c, t) = case(29, 4, &[], 3);
        let mut seas = Vec::new();
        for chunk in [Some(10), Some(200), Some(10), Some(999), Some(200)] {
            let syn = ChunkedSynthesis::new(c.view(), 3, t.view(), 1024, chunk).unwrap();
            assert_eq!((syn.fwd.len(), syn.inv.len()), (syn.transform_len(), syn.transform_len()));
            assert!(syn.fwd.fft_direction() == rustfft::FftDirection::Forward, "{syn:?}");
            assert!(syn.inv.fft_direction() == rustfft::FftDirection::Inverse, "{syn:?}");
            seas.push(syn);
        }
        assert_ne!(seas[0].transform_len(), seas[1].transform_len());
        // The cache itself, on an instance of its own (the process-wide one is shared with the
        // tests running beside this one, which may fill it and start it again at any time).
        let cache = Kept::new(PLANS_KEPT);
        let (m0, m1) = (seas[0].transform_len(), seas[1].transform_len());
        let (f0, i0) = cache.get(m0, make_plans);
        let (f1, _) = cache.get(m1, make_plans);
        let (f0b, i0b) = cache.get(m0, make_plans);
        assert!(Arc::ptr_eq(&f0, &f0b) && Arc::ptr_eq(&i0, &i0b) && !Arc::ptr_eq(&f0, &f1));
        let table = synthesize_grid(c.view(), 3, t.view(), 1024, 1024).unwrap();
        for syn in &seas {
            let err = max_rel(chunked(syn, 100, 900).view(), table.slice(s![100..1000, ..]));
            assert!(err < 1e-14, "{syn:?}: {err:e}");
        }
        // More lengths than the cache keeps: the plans held stay valid, new ones are right.
        for m in 0..PLANS_KEPT + 2 {
            let (f, i) = cache.get(64 + 2 * m, make_plans);
            assert_eq!((f.len(), i.len()), (64 + 2 * m, 64 + 2 * m));
        }
        let (f0c, _) = cache.get(m0, make_plans);
        assert!(!Arc::ptr_eq(&f0, &f0c) && f0c.len() == m0 && f0.len() == m0);
        let again = ChunkedSynthesis::new(c.view(), 3, t.view(), 1024, Some(200)).unwrap();
        let mut fresh = ChunkedSynthesis::new(c.view(), 3, t.view(), 1024, Some(200)).unwrap();
        let mut planner = FftPlanner::new();
        (fresh.fwd, fresh.inv) = (planner.plan_fft_forward(fresh.m), planner.plan_fft_inverse(fresh.m));
        assert!(!Arc::ptr_eq(&fresh.fwd, &again.fwd));
        // Every fill transforming its inputs: both plans at work in each chunk.
        let plain = ChunkedSynthesis::unrotated(c.view(), 3, t.view(), 1024, Some(200), true).unwrap();
        let mut fresh_plain = ChunkedSynthesis::unrotated(c.view(), 3, t.view(), 1024, Some(200), true).unwrap();
        (fresh_plain.fwd, fresh_plain.inv) = (planner.plan_fft_forward(plain.m), planner.plan_fft_inverse(plain.m));
        for j0 in [0, 517] {
            assert_eq!(chunked(&seas[1], j0, 700), chunked(&fresh, j0, 700));
            assert_eq!(chunked(&again, j0, 700), chunked(&fresh, j0, 700));
            assert_eq!(chunked(&plain, j0, 700), chunked(&fresh_plain, j0, 700));
        }
    }

    /// The process-wide chirps are keyed by the whole layout: seas on one grid N whose arcs
    /// differ (k0, K, paired or alone) or whose chunks differ, made in turn and again, each equal
    /// the one-shot table to 1e-14, and their chirps equal, exactly, chirps made afresh for
    /// their layout. The cache itself (on an instance of its own: the process-wide one is
    /// shared with the tests beside this one): one value per key, the oldest dropped past its
    /// size, a value handed out still valid after it is dropped.
    #[test]
    fn chirps_are_cached_by_layout() {
        let n_fft = 1024;
        let mut made = Vec::new();
        for _ in 0..2 {
            for (k0, nk, chunk, zero) in
                [(3, 29, None, &[][..]), (5, 29, None, &[]), (3, 40, Some(300), &[]), (3, 29, None, &[1, 2, 3])]
            {
                let (c, t) = case(nk, 4, zero, 7);
                let syn = ChunkedSynthesis::new(c.view(), k0, t.view(), n_fft, chunk).unwrap();
                let table = synthesize_grid(c.view(), k0, t.view(), n_fft, n_fft).unwrap();
                let err = max_rel(chunked(&syn, 0, n_fft).view(), table.view());
                assert!(err < 1e-14, "{syn:?}: {err:e}");
                made.push(syn);
            }
        }
        for a in &made {
            let layout =
                Layout { n_fft, m: a.m, rows: a.chirps.chirp_out.len(), span: a.span, s0: a.s0(), rotated: a.step > 0 };
            let fresh = make_chirps(&layout, &*a.fwd);
            assert!(fresh.chirp_out == a.chirps.chirp_out && fresh.kernel == a.chirps.kernel);
            assert!(fresh.shift0 == a.chirps.shift0 && fresh.shift0.len() == if a.step > 0 { a.span } else { 0 });
        }
        let kept: Kept<usize, Vec<usize>> = Kept::new(2);
        let v1 = kept.get_shared(1, |&k| vec![k]);
        assert!(Arc::ptr_eq(&v1, &kept.get_shared(1, |_| unreachable!())));
        kept.get_shared(2, |&k| vec![k]);
        kept.get_shared(3, |&k| vec![k]);
        let v1b = kept.get_shared(1, |&k| vec![k, k]);
        assert!(!Arc::ptr_eq(&v1, &v1b) && *v1 == [1] && *v1b == [1, 1]);
    }

    #[test]
    fn shapes_are_checked_and_fast_lengths() {
        let (c, t) = case(10, 3, &[], 1);
        assert_eq!(input_field(ChunkedSynthesis::new(c.view(), 16, t.view(), 50, None)), "n_fft");
        assert_eq!(input_field(ChunkedSynthesis::new(c.view(), 0, t.slice(s![..9, ..]), 50, None)), "transfer");
        assert_eq!(input_field(ChunkedSynthesis::new(c.view(), 0, t.view(), 50, Some(0))), "chunk");
        let syn = ChunkedSynthesis::new(c.view(), 0, t.view(), 50, Some(8)).unwrap();
        let mut big = Array2::zeros((9, 3));
        assert_eq!(input_field(syn.fill_into(0, &mut [big.view_mut()])), "rows");
        let mut narrow = Array2::zeros((8, 2));
        assert_eq!(input_field(syn.fill_into(0, &mut [narrow.view_mut()])), "split");
        assert_eq!(fast_len(1), 1);
        assert_eq!(fast_len(7), 8);
        assert_eq!(fast_len(29_155), 29_160);
        assert_eq!(fast_len(16_385), 16_875);
        // Against the definition: the smallest m >= n with no prime factor above 5.
        let smooth = |mut m: usize| {
            for p in [2, 3, 5] {
                while m.is_multiple_of(p) {
                    m /= p;
                }
            }
            m == 1
        };
        for n in 1..3000 {
            assert_eq!(fast_len(n), (n..).find(|&m| smooth(m)).unwrap(), "n = {n}");
        }
    }
}
