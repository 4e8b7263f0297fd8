//! Order selection, stability and passivity of the per-pair fits.
//!
//! Each non-zero DOF pair (i, j) gets its own SISO realisation (poles from Kung's Hankel-SVD
//! method, [`super::hankel`]; amplitudes by least squares on K(t), [`super::residues`]), in real
//! modal form ([`super::modal`]). The order grows from 1 until
//!   max_t |K_fit - K| <= tol max_t |K|   and, where frequency data are given,
//!   max_w |Re K_fit^(w) - B(w)| <= freq_tol max_w |B|,
//!   max_w |Im K_fit^(w)/w - (A(w) - A_inf)| <= freq_tol max_w |A - A_inf|,
//! (`converged`). On the diagonal, passivity Re K_fit^(w) >= -1e-3 max|B| is checked on a dense
//! grid (Perez & Fossen, Modeling, Identification and Control 29, 2008; Re K^(w) = B(w) >= 0).
//! An accurate fit that is not passive is repaired: its amplitudes are refitted with soft
//! constraints Re K^(w) = 0 where it is negative (weights growing), kept if it stays within the
//! tolerances; else up to four more orders are tried, else the violation is reported in
//! `min_damping` (typically inherited from data whose own damping is negative, e.g. near
//! irregular frequencies).
//! Anchors (`FitSettings::anchors`: the body's natural frequencies, where a lightly damped
//! mode's response is set by the kernel's transform there): the amplitudes' least squares also
//! holds K_fit^(w_a) to the sampled kernel's transform K^(w_a) (trapezoid rule with its end
//! correction, as the convolution integrates it), each anchor weighted as if its relative error
//! were made at every kernel sample: weight sqrt(N_t) max|K| / max(|K^(w_a)|, 1e-2 dt sum|K|).
//! Below the BEM data (a line-moored hull's slow surge) the time-domain fit alone leaves the
//! transform free: the FOST's surge damping at its 63 s mode was 22 % low without anchors.
//! A pair is refitted with its anchors only where its plain fit's miss at one of them would move
//! the motion (anchors cost states). With the body's diagonal impedance at the anchors
//! (`FitSettings::anchor_body`: Z_ii(w) = C_ii - w^2 (M + A_inf)_ii + i w (D_ii + K^_ii(w)),
//! the force per displacement that the response at w answers to), a kernel error dK^ in pair
//! (i, j) moves the response by about w |dK^_ij| / sqrt(|Z_ii| |Z_jj|) of itself (first-order
//! perturbation of x = Z^-1 F: dx = -Z^-1 (i w dK^) x, scaled symmetrically as the shared fit's
//! motion weighting W Z^-1 W^-1 is), so the pair is refitted where that exceeds `tol` at an
//! anchor. At a resonance |Z_ii| / w is the total damping there: the FOST's plain surge fit,
//! 1530 N s/m low at its 63 s mode, misses by 22 % of it. Without the body the rule is the
//! pair's own value: a miss of the damping Re K^ or the added-mass part Im K^ above `tol` of
//! that part there (at least 1e-3 of its largest at the anchors).
//! Stability is guaranteed by construction: poles found in the right half-plane are reflected
//! (s -> -conj(s)), which keeps |K^(i w)| of that mode and only changes its phase (Perez &
//! Fossen 2009, "A Matlab toolbox for parametric identification of radiation-force models");
//! the amplitudes are then refitted. A pair that meets no tolerance up to `max_order` keeps
//! its most accurate fit and is reported (`converged = false`).

use super::hankel::Hankel;
use super::modal::Mode;
use super::residues::{damping_row, fit_amplitudes_with, transfer_row};
use super::shared::sampled_transform;
use crate::error::{FostError, Result};
use nalgebra::DMatrix;
use ndarray::{Array3, ArrayView1, ArrayView3};
use num_complex::Complex64;
use rayon::prelude::*;

/// Fit options.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSettings {
    /// Tolerance on max_t |K_fit - K| / max_t |K|.
    pub tol: f64,
    /// Tolerance on the frequency response against B(w) and A(w) - A_inf (relative to max).
    pub freq_tol: f64,
    /// Largest number of states per pair.
    pub max_order: usize,
    /// Pairs with max|K_ij| < drop_tol sqrt(max|K_ii| max|K_jj|) are dropped (zero).
    pub drop_tol: f64,
    /// DOFs whose pairs are all dropped (no radiation damping to speak of, e.g. the yaw of an
    /// axisymmetric body whose kernel is numerical noise).
    pub exclude: Vec<usize>,
    /// Number of kernel samples in the Hankel matrix (the kernel is decimated to about this,
    /// but never below two samples per period of the highest data frequency).
    pub hankel_samples: usize,
    /// Refit non-passive diagonal fits with soft constraints (see the module docs).
    pub repair_passivity: bool,
    /// Also require the added-mass error below `freq_tol` (off by default: BEM data are
    /// often not Kramers-Kronig consistent with their own A_inf, see `kernel::ainf`).
    pub check_added_mass: bool,
    /// Frequencies (rad/s) where every pair's transform is held to the kernel's (module docs).
    pub anchors: Vec<f64>,
    /// The body whose motion decides which pairs need their anchors (module docs), if known.
    pub anchor_body: Option<AnchorBody>,
}

/// Diagonals over the kernel's DOFs of the body's mass with A_inf, linear damping and stiffness
/// (kg, N s/m, N/m, or their rotational units): what the per-pair fit needs of the body to
/// weigh a kernel error at an anchor by its effect on the motion.
#[derive(Debug, Clone, PartialEq)]
pub struct AnchorBody {
    pub mass: Vec<f64>,
    pub damping: Vec<f64>,
    pub stiffness: Vec<f64>,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings {
            tol: 0.01,
            freq_tol: 0.01,
            max_order: 48,
            drop_tol: 1e-2,
            hankel_samples: 240,
            check_added_mass: false,
            exclude: Vec::new(),
            repair_passivity: true,
            anchors: Vec::new(),
            anchor_body: None,
        }
    }
}

/// Frequency-domain data to check the fit against.
#[derive(Debug, Clone, Copy)]
pub struct FrequencyData<'a> {
    pub omega: ArrayView1<'a, f64>,
    /// B(w) (n_w, n, n)
    pub damping: ArrayView3<'a, f64>,
    /// A(w) - A_inf (n_w, n, n), where known
    pub excess_added_mass: Option<ArrayView3<'a, f64>>,
}

/// The fit of one DOF pair: force in DOF `i` from velocity of DOF `j`.
#[derive(Debug, Clone)]
pub struct PairFit {
    pub i: usize,
    pub j: usize,
    pub modes: Vec<Mode>,
    /// max_t |K_fit - K| / max_t |K|
    pub k_error: f64,
    /// max_w |Re K_fit^ - B| / max|B| (NaN without frequency data)
    pub b_error: f64,
    /// max_w |Im K_fit^/w - (A - A_inf)| / max|A - A_inf| (NaN without added-mass data)
    pub a_error: f64,
    /// min_w Re K_fit^(w) / max|B| on the diagonal (NaN off the diagonal)
    pub min_damping: f64,
    /// All criteria met.
    pub converged: bool,
    /// Number of right-half-plane poles that were reflected.
    pub reflected: usize,
}

impl PairFit {
    pub fn order(&self) -> usize {
        self.modes.iter().map(Mode::order).sum()
    }
    pub fn impulse(&self, t: f64) -> f64 {
        self.modes.iter().map(|m| m.impulse(t)).sum()
    }
    pub fn transfer(&self, w: f64) -> Complex64 {
        self.modes.iter().map(|m| m.transfer(w)).sum()
    }
    pub fn passive(&self) -> bool {
        self.i != self.j || self.min_damping >= -1e-3
    }
}

/// Every pair's fit, and the pairs dropped as zero.
#[derive(Debug, Clone)]
pub struct Fits {
    pub n: usize,
    pub pairs: Vec<PairFit>,
    pub dropped: Vec<(usize, usize)>,
}

/// One pair's frequency data: (omega, B_ij, (A - A_inf)_ij).
type PairFreq<'a> = Option<(&'a [f64], &'a [f64], Option<&'a [f64]>)>;

struct Candidate {
    modes: Vec<Mode>,
    k_error: f64,
    b_error: f64,
    a_error: f64,
    min_damping: f64,
    reflected: usize,
}

/// Comparisons that treat NaN (quantity not available) as passing.
trait NanOk {
    fn nan_or_le(self, x: f64) -> bool;
    fn nan_or_ge(self, x: f64) -> bool;
}

impl NanOk for f64 {
    fn nan_or_le(self, x: f64) -> bool {
        self.is_nan() || self <= x
    }
    fn nan_or_ge(self, x: f64) -> bool {
        self.is_nan() || self >= x
    }
}

fn stabilise(poles: &[Complex64], min_decay: f64) -> (Vec<Complex64>, usize) {
    let mut out = Vec::new();
    let mut reflected = 0;
    for p in poles {
        let tiny = 1e-9 * p.norm().max(1e-12);
        if p.im < -tiny {
            continue; // the conjugate of a pair listed once, with Im > 0
        }
        let im = if p.im.abs() <= tiny { 0.0 } else { p.im };
        let mut re = p.re;
        if re > 0.0 {
            re = -re;
            reflected += 1;
        }
        re = re.min(-min_decay);
        out.push(Complex64::new(re, im));
    }
    (out, reflected)
}

#[allow(clippy::too_many_arguments)]
fn evaluate(
    modes: Vec<Mode>,
    reflected: usize,
    t: &[f64],
    y: &[f64],
    scale: f64,
    freq: PairFreq,
    passivity_grid: Option<(&[f64], f64)>,
) -> Candidate {
    let k_error = t
        .iter()
        .zip(y)
        .map(|(&tt, &v)| (modes.iter().map(|m| m.impulse(tt)).sum::<f64>() - v).abs())
        .fold(0.0, f64::max)
        / scale;
    let h = |w: f64| -> Complex64 { modes.iter().map(|m| m.transfer(w)).sum() };
    let (mut b_error, mut a_error) = (f64::NAN, f64::NAN);
    if let Some((om, b, a)) = freq {
        let bs = b.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
        b_error = om.iter().zip(b).map(|(&w, &bv)| (h(w).re - bv).abs()).fold(0.0, f64::max) / bs;
        if let Some(a) = a {
            let s = a.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
            a_error = om.iter().zip(a).map(|(&w, &av)| (h(w).im / w - av).abs()).fold(0.0, f64::max) / s;
        }
    }
    let mut min_damping = f64::NAN;
    if let Some((grid, bscale)) = passivity_grid {
        min_damping = grid.iter().map(|&w| h(w).re).fold(f64::INFINITY, f64::min) / bscale;
    }
    Candidate { modes, k_error, b_error, a_error, min_damping, reflected }
}

/// One pair's fit on K(t); where it misses the sampled kernel's transform at the anchors (module
/// docs), refitted with the anchors held.
/// `targets`: per anchor, (w, the sampled kernel's transform of this pair there); `scale`: per
/// anchor, the motion's scale of the pair's transform, sqrt(|Z_ii| |Z_jj|) / w (module docs),
/// when the body is known.
#[allow(clippy::too_many_arguments)]
fn fit_pair(
    t: &[f64],
    y: &[f64],
    dt: f64,
    freq: PairFreq,
    diagonal: bool,
    st: &FitSettings,
    targets: &[(f64, Complex64)],
    scale: Option<&[f64]>,
) -> (Candidate, bool) {
    let hk = pair_hankel(y, dt, freq, st);
    let plain = fit_pair_anchored(t, y, dt, &hk, freq, diagonal, st, &[]);
    if targets.is_empty() {
        return plain;
    }
    // damping (Re) and added mass (Im) apart: at a slow mode |K^| is mostly added mass, and a
    // damping error there, small beside it, is what sets the resonant response
    let fitted: Vec<Complex64> =
        targets.iter().map(|&(w, _)| plain.0.modes.iter().map(|m| m.transfer(w)).sum()).collect();
    let part_miss = |part: fn(&Complex64) -> f64| {
        let size = targets.iter().map(|(_, k)| part(k).abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        fitted
            .iter()
            .zip(targets)
            .map(|(f, (_, k))| (part(f) - part(k)).abs() / part(k).abs().max(1e-3 * size))
            .fold(0.0, f64::max)
    };
    let held = match scale {
        Some(sc) => fitted.iter().zip(targets).zip(sc).all(|((f, (_, k)), &z)| (f - k).norm() <= st.tol * z),
        None => part_miss(|c| c.re) <= st.tol && part_miss(|c| c.im) <= st.tol,
    };
    if held {
        return plain;
    }
    let anchored = fit_pair_anchored(t, y, dt, &hk, freq, diagonal, st, targets);
    if anchored.1 || !plain.1 {
        anchored
    } else {
        plain
    }
}

/// Kung's Hankel matrix of one pair's informative samples (decimated, never aliasing the data).
fn pair_hankel(y: &[f64], dt: f64, freq: PairFreq, st: &FitSettings) -> Hankel {
    let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // the part of the kernel that carries information: up to where |K| has fallen below 1e-4
    let last = y.iter().rposition(|v| v.abs() > 1e-4 * scale).unwrap_or(0);
    let n_eff = (last + 1).max(8).min(y.len());
    // Decimate to about `hankel_samples`, keeping the sampling rate above twice the highest
    // data frequency (Nyquist) so that no content is aliased, with at most 1000 samples.
    let w_hi = freq.map_or(std::f64::consts::PI / dt, |(om, _, _)| om[om.len() - 1]);
    let max_factor = ((std::f64::consts::PI / (2.0 * w_hi)) / dt).floor().max(1.0) as usize;
    let factor = n_eff.div_ceil(st.hankel_samples).clamp(1, max_factor).max(n_eff.div_ceil(1000));
    let h: Vec<f64> = (0..n_eff).step_by(factor).map(|k| y[k]).collect();
    Hankel::new(&h, dt * factor as f64)
}

/// One pair's fit, its amplitudes also held to `targets` (anchor frequency, K^ there).
#[allow(clippy::too_many_arguments)]
fn fit_pair_anchored(
    t: &[f64],
    y: &[f64],
    dt: f64,
    hk: &Hankel,
    freq: PairFreq,
    diagonal: bool,
    st: &FitSettings,
    targets: &[(f64, Complex64)],
) -> (Candidate, bool) {
    let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let t_end = t[t.len() - 1];
    let min_decay = 0.5 / t_end.max(dt);
    // Passivity grid: 600 points up to 1.25 times the highest data frequency (or a quarter of
    // the kernel's Nyquist frequency without data): beyond the data the fit is extrapolation.
    let w_grid = freq.map_or(std::f64::consts::PI / (4.0 * dt), |(om, _, _)| 1.25 * om[om.len() - 1]);
    let grid: Vec<f64> = (1..=600).map(|k| w_grid * k as f64 / 600.0).collect();
    let bscale = freq.map(|(_, b, _)| b.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE));
    let accurate = |c: &Candidate| {
        c.k_error <= st.tol
            && c.b_error.nan_or_le(st.freq_tol)
            && (!st.check_added_mass || c.a_error.nan_or_le(st.freq_tol))
    };
    let passive = |c: &Candidate| c.min_damping.nan_or_ge(-1e-3);
    let score = |c: &Candidate| c.k_error + if c.b_error.is_nan() { 0.0 } else { c.b_error };
    // anchors (module docs): each anchor as heavy as the whole series (a weight shared among
    // the anchors, sqrt(N_t / N_anchors), left the FOST's surge damping 10 to 15 % off at its
    // 63 s mode)
    let kabs = dt * y.iter().map(|v| v.abs()).sum::<f64>();
    let anchor_weight = (t.len() as f64).sqrt();
    let anchors: Vec<(f64, Complex64, f64)> = targets
        .iter()
        .map(|&(w, target)| (w, target, anchor_weight * scale / target.norm().max(1e-2 * kabs).max(f64::MIN_POSITIVE)))
        .collect();
    let anchor_rows = |poles: &[Complex64]| -> Vec<(Vec<f64>, f64)> {
        let mut rows = Vec::with_capacity(2 * anchors.len());
        for &(w, target, wt) in &anchors {
            let row = transfer_row(poles, w);
            rows.push((row.iter().map(|c| c.re * wt).collect(), target.re * wt));
            rows.push((row.iter().map(|c| c.im * wt).collect(), target.im * wt));
        }
        rows
    };
    let mut best: Option<Candidate> = None;
    let mut first_accurate: Option<(Candidate, usize)> = None;
    let rmax = hk.max_order().min(st.max_order);
    for r in 1..=rmax {
        if let Some((_, r0)) = &first_accurate {
            if r > r0 + 4 {
                break; // no passive accurate fit within four more orders: keep the first
            }
        }
        let (poles, reflected) = stabilise(&hk.poles(r), min_decay);
        let modes = fit_amplitudes_with(t, y, &poles, &anchor_rows(&poles));
        if modes.is_empty() || modes.iter().map(Mode::order).sum::<usize>() > st.max_order {
            continue;
        }
        let pgrid_scale = bscale.unwrap_or_else(|| {
            grid.iter().map(|&w| modes.iter().map(|m| m.transfer(w).re).sum::<f64>().abs()).fold(0.0, f64::max)
        });
        let pgrid = if diagonal { Some((grid.as_slice(), pgrid_scale.max(f64::MIN_POSITIVE))) } else { None };
        let c = evaluate(modes, reflected, t, y, scale, freq, pgrid);
        if accurate(&c) {
            if passive(&c) {
                return (c, true);
            }
            // Repair with the same poles: least squares with soft constraints Re K^(w_g) = 0 at
            // the grid points where the fit's damping is negative, weights growing until the
            // fit is passive; kept only if it stays within the tolerances.
            if let Some((g, bs)) = pgrid.filter(|_| st.repair_passivity) {
                let (poles, _) = stabilise(&hk.poles(r), min_decay);
                let mut extra: Vec<(Vec<f64>, f64)> = Vec::new();
                let mut weight = scale / bs * (t.len() as f64).sqrt();
                let mut current = c.modes.clone();
                for _ in 0..6 {
                    for &w in g {
                        let re: f64 = current.iter().map(|m| m.transfer(w).re).sum();
                        if re < 0.0 {
                            extra.push((damping_row(&poles, w), 0.0));
                        }
                    }
                    let mut rows: Vec<(Vec<f64>, f64)> =
                        extra.iter().map(|(row, tg)| (row.iter().map(|v| v * weight).collect(), tg * weight)).collect();
                    rows.extend(anchor_rows(&poles));
                    current = fit_amplitudes_with(t, y, &poles, &rows);
                    if current.is_empty() {
                        break;
                    }
                    let cand = evaluate(current.clone(), reflected, t, y, scale, freq, pgrid);
                    if passive(&cand) {
                        if accurate(&cand) {
                            return (cand, true);
                        }
                        break;
                    }
                    weight *= 4.0;
                }
            }
            if first_accurate.is_none() {
                first_accurate = Some((c, r));
                continue;
            }
        } else if best.as_ref().is_none_or(|b| score(&c) < score(b)) {
            best = Some(c);
        }
    }
    if let Some((c, _)) = first_accurate {
        return (c, true); // accurate, passivity violated: reported through min_damping
    }
    let c = best.unwrap_or(Candidate {
        modes: Vec::new(),
        k_error: 1.0,
        b_error: f64::NAN,
        a_error: f64::NAN,
        min_damping: f64::NAN,
        reflected: 0,
    });
    (c, false)
}

/// Fit every non-zero pair of the kernel `k` (n_t, n, n) sampled at uniform times `t`.
pub fn fit(t: ArrayView1<f64>, k: ArrayView3<f64>, freq: Option<FrequencyData>, st: &FitSettings) -> Result<Fits> {
    crate::validate::frequencies("t", t)?;
    crate::validate::finite("kernel", k)?;
    let nt = t.len();
    let n = k.shape()[1];
    if k.shape() != [nt, n, n] {
        return Err(FostError::input("kernel", format!("shape {:?}, expected ({nt}, n, n)", k.shape())));
    }
    if nt < 16 {
        return Err(FostError::input("t", "need at least 16 kernel samples"));
    }
    let dt = (t[nt - 1] - t[0]) / (nt - 1) as f64;
    if (1..nt).any(|r| ((t[r] - t[r - 1]) - dt).abs() > 1e-6 * dt) {
        return Err(FostError::input("t", "the state-space fit needs uniformly spaced kernel samples"));
    }
    if st.max_order == 0 || st.tol.is_nan() || st.tol <= 0.0 {
        return Err(FostError::input("max_order/tol", "must be > 0"));
    }
    if st.hankel_samples < 16 {
        return Err(FostError::input("hankel_samples", "must be >= 16"));
    }
    if let Some(f) = &freq {
        crate::validate::per_frequency("damping", f.damping, f.omega.len(), n)?;
    }
    let peak = |i: usize, j: usize| (0..nt).map(|r| k[[r, i, j]].abs()).fold(0.0, f64::max);
    let mut todo = Vec::new();
    let mut dropped = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let p = peak(i, j);
            let s = (peak(i, i) * peak(j, j)).sqrt();
            if p == 0.0 || p < st.drop_tol * s || st.exclude.contains(&i) || st.exclude.contains(&j) {
                if p > 0.0 {
                    dropped.push((i, j));
                }
            } else {
                todo.push((i, j));
            }
        }
    }
    let tv = t.to_vec();
    // the kernel's transform at each anchor, once: every pair's targets and the body's scale
    let anchors: Vec<f64> = st.anchors.iter().copied().filter(|&w| w > 0.0 && w.is_finite()).collect();
    let kfull = if anchors.is_empty() { Array3::zeros((0, n, n)) } else { k.to_owned() };
    let transforms: Vec<_> = anchors.iter().map(|&w| sampled_transform(&tv, &kfull, w)).collect();
    let anchor_scale = anchor_scales(&anchors, &transforms, n, st)?;
    let pairs: Vec<PairFit> = todo
        .par_iter()
        .map(|&(i, j)| {
            let y: Vec<f64> = (0..nt).map(|r| k[[r, i, j]]).collect();
            type Owned = Option<(Vec<f64>, Vec<f64>, Option<Vec<f64>>)>;
            let fb: Owned = freq.map(|f| {
                (
                    f.omega.to_vec(),
                    f.damping.slice(ndarray::s![.., i, j]).to_vec(),
                    f.excess_added_mass.map(|a| a.slice(ndarray::s![.., i, j]).to_vec()),
                )
            });
            let fr = fb.as_ref().map(|(o, b, a)| (o.as_slice(), b.as_slice(), a.as_deref()));
            let scale: Option<Vec<f64>> =
                anchor_scale.as_ref().map(|z| z.iter().map(|za| (za[i] * za[j]).sqrt()).collect());
            let targets: Vec<(f64, Complex64)> =
                anchors.iter().zip(&transforms).map(|(&w, kh)| (w, kh[(i, j)])).collect();
            let (c, converged) = fit_pair(&tv, &y, dt, fr, i == j, st, &targets, scale.as_deref());
            PairFit {
                i,
                j,
                modes: c.modes,
                k_error: c.k_error,
                b_error: c.b_error,
                a_error: c.a_error,
                min_damping: c.min_damping,
                converged,
                reflected: c.reflected,
            }
        })
        .collect();
    Ok(Fits { n, pairs, dropped })
}

/// Per anchor w and DOF i, |Z_ii(w)| / w with Z_ii(w) = C_ii - w^2 M_ii + i w (D_ii + K^_ii(w))
/// (module docs; K^ the sampled kernel's transform at the anchors, `transforms`), when the
/// settings carry the body.
fn anchor_scales(
    anchors: &[f64],
    transforms: &[DMatrix<Complex64>],
    n: usize,
    st: &FitSettings,
) -> Result<Option<Vec<Vec<f64>>>> {
    let Some(body) = &st.anchor_body else { return Ok(None) };
    for (name, d) in [
        ("anchor_body.mass", &body.mass),
        ("anchor_body.damping", &body.damping),
        ("anchor_body.stiffness", &body.stiffness),
    ] {
        if d.len() != n {
            return Err(FostError::input(name, format!("length {}, expected {n} (the kernel's DOFs)", d.len())));
        }
        if d.iter().any(|x| !x.is_finite()) {
            return Err(FostError::input(name, "non-finite value"));
        }
    }
    let scale = |w: f64, kh: &DMatrix<Complex64>| -> Vec<f64> {
        (0..n)
            .map(|i| {
                let z = Complex64::new(body.stiffness[i] - w * w * body.mass[i], 0.0)
                    + Complex64::new(0.0, w) * (kh[(i, i)] + body.damping[i]);
                // a DOF with no impedance at all: no scale, every miss counts
                (z.norm() / w).max(f64::MIN_POSITIVE)
            })
            .collect()
    };
    Ok(Some(anchors.iter().zip(transforms).map(|(&w, kh)| scale(w, kh)).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array1;

    /// A kernel with a slow tail of 0.5 % of its peak (inside the 1 % tolerance, so a fit on
    /// K(t) alone may drop it) that carries a third of the transform at w = 0.05 rad/s:
    /// K = e^{-t} cos 2t + 0.005 e^{-0.05 t}, whose sampled transform at w (trapezoid with the
    /// end correction, as the convolution integrates it) is the anchor's target.
    #[test]
    fn anchors_hold_the_transform_at_a_slow_mode() {
        // 200 s: the tail has decayed to e^-10 of itself, so the sampled transform is the modes'
        let t: Array1<f64> = Array1::linspace(0.0, 200.0, 4001);
        let k = Array3::from_shape_fn((t.len(), 1, 1), |(r, _, _)| {
            (-t[r]).exp() * (2.0 * t[r]).cos() + 0.005 * (-0.05 * t[r]).exp()
        });
        let w = 0.05;
        let target = sampled_transform(t.as_slice().unwrap(), &k, w)[(0, 0)];
        let rel = |st: &FitSettings| {
            let fits = fit(t.view(), k.view(), None, st).unwrap();
            let p = &fits.pairs[0];
            assert!(p.converged && p.k_error <= st.tol, "{p:?}");
            ((p.transfer(w) - target).norm() / target.norm(), p.order())
        };
        let (plain, order_plain) = rel(&FitSettings::default());
        let (anchored, order) = rel(&FitSettings { anchors: vec![0.8 * w, w, 1.2 * w], ..FitSettings::default() });
        assert!(plain > 0.1, "without anchors the tail's transform is lost: {plain:.3e} ({order_plain} states)");
        assert!(anchored < 1e-3, "anchored relative error {anchored:.3e} ({order} states)");
    }

    /// With the body known, a pair is refitted with its anchors only where the plain fit's miss
    /// would move the motion: the same slow tail, under a body resonant at w = 0.05 rad/s with
    /// no damping of its own (|Z| / w = |K^(w)|, so the plain fit's miss of a third of K^ is a
    /// third of the response: anchored), and under a body with a hundred times that damping
    /// (the miss is 0.3 % of |Z| / w, inside tol: the plain fit is kept, fewer states).
    #[test]
    fn anchors_are_held_where_the_miss_moves_the_motion() {
        let t: Array1<f64> = Array1::linspace(0.0, 200.0, 4001);
        let k = Array3::from_shape_fn((t.len(), 1, 1), |(r, _, _)| {
            (-t[r]).exp() * (2.0 * t[r]).cos() + 0.005 * (-0.05 * t[r]).exp()
        });
        let w = 0.05;
        let target = sampled_transform(t.as_slice().unwrap(), &k, w)[(0, 0)];
        let fit_with = |damping: f64| {
            // mass with A_inf 1, stiffness w^2: undamped natural frequency w
            let body = AnchorBody { mass: vec![1.0], damping: vec![damping], stiffness: vec![w * w] };
            let st =
                FitSettings { anchors: vec![0.8 * w, w, 1.2 * w], anchor_body: Some(body), ..FitSettings::default() };
            let fits = fit(t.view(), k.view(), None, &st).unwrap();
            let p = fits.pairs[0].clone();
            ((p.transfer(w) - target).norm() / target.norm(), p.order())
        };
        let plain = fit(t.view(), k.view(), None, &FitSettings::default()).unwrap().pairs[0].order();
        let (resonant, resonant_order) = fit_with(0.0);
        assert!(resonant < 1e-3, "a resonance with no damping of its own: anchored, {resonant:.3e}");
        let (damped, damped_order) = fit_with(100.0 * target.norm());
        assert!(damped > 0.1, "a damped body: the plain fit kept ({damped:.3e})");
        assert_eq!(damped_order, plain);
        assert!(resonant_order > plain, "{resonant_order} states anchored, {plain} plain");
        let bad = AnchorBody { mass: vec![1.0, 2.0], damping: vec![0.0], stiffness: vec![1.0] };
        let st = FitSettings { anchors: vec![w], anchor_body: Some(bad), ..FitSettings::default() };
        let err = fit(t.view(), k.view(), None, &st).unwrap_err().to_string();
        assert!(err.contains("anchor_body.mass") && err.contains("expected 1"), "{err}");
    }
}
