//! The thesis's model 1 (`tank_model="kernel"`): the internal liquid's load from its added mass
//! alone, as a two-sided convolution valid for periodic steady states.
//!
//! The internal kernel k(t) = -(1/pi) int_0^inf w (a(w) - a_inf) sin(w t) dw (thesis eq. 2.53) is
//! odd in t and the load F(t) = -a_inf x'' - int_{-inf}^{inf} k(tau) x'(t - tau) dtau needs the
//! future. For a motion of period P, x'(t + s) = x'(t + s - jP), so the two-sided integral equals a
//! one-period integral over the past with the periodised kernel
//!
//! k_P(s) = sum_j k(s + jP),   0 <= s < P,                                             (P1)
//!
//! (Poisson summation: its Fourier coefficients are K(q 2 pi / P) = i q w (a - a_inf) at every
//! harmonic). For an undamped pole m w_n^2 d d^T / (w_n^2 - w^2) the kernel is
//! (m w_n^2 / 2) cos(w_n t) sgn(t) d d^T, which does not decay; its images sum (Abel) to
//!
//! k_P(s) = -(m w_n^2 / 2) sin(w_n (s - P/2)) / sin(w_n P / 2) d d^T,   0 < s < P,        (P2)
//!
//! exact for any P that is not a multiple of 2 pi / w_n. A numerical kernel given on [0, T_k]
//! is folded with its images inside |tau| <= T_k, which is what the thesis's truncated kernels do.
//! k_P jumps at s = 0 (k(0+) = -k(0-)); the periodic trapezoidal rule with the jump's mean (0) is
//! second-order accurate.
//!
//! The non-causal kernel has no well-posed initial-value problem: integrated forward from rest,
//! the transient can grow (near the coupled hull-liquid resonances it does). So the periodic
//! steady state is computed directly by shooting ([`crate::cummins::shooting`]): the load
//! declares itself periodic ([`Load::periodic`]), and [`crate::cummins::run`] then starts each
//! run of its system from the steady state; each one-period run of the shooting starts from a
//! state and a previous period's velocity history ([`crate::cummins::RunSpec::history`]).
//! Irregular seas and transients need the causal modal model.

use super::load::Placement;
use super::tank::TankModel;
use crate::cummins::load::{Accepted, Load, LoadContext, LoadRun, Periodicity, Stage};
use crate::error::{FostError, Result};
use ndarray::{Array2, Array3, ArrayView1, ArrayView3};

/// Steps per period, requiring dt to divide P.
pub fn steps_per_period(period: f64, dt: f64) -> Result<usize> {
    if !(period.is_finite() && period > 0.0 && dt.is_finite() && dt > 0.0) {
        return Err(FostError::input("period", format!("period {period} s and dt {dt} s must be > 0")));
    }
    let n = (period / dt).round();
    if n < 4.0 || ((n * dt - period) / period).abs() > 1e-9 {
        return Err(FostError::input(
            "dt",
            format!("{dt} s must divide the wave period {period} s (at least 4 steps) for the periodic kernel"),
        ));
    }
    Ok(n as usize)
}

/// (P2) for poles `omega` (n_p,) with pole mass matrices `masses` (n_p, n, n) (the terms
/// M_n w_n^2 / (w_n^2 - w^2) of a(w) - a_inf): the periodised kernel (N_P, n, n), zero at lag 0
/// (the mean of the jump of the odd kernel). Damped tanks: [`analytic`].
pub fn pole_images(omega: &[f64], masses: ArrayView3<f64>, period: f64, dt: f64) -> Result<Array3<f64>> {
    let np = steps_per_period(period, dt)?;
    let (npoles, n, n2) = masses.dim();
    if npoles != omega.len() || n != n2 {
        return Err(FostError::input("pole_masses", format!("shape {:?} for {} poles", masses.dim(), omega.len())));
    }
    crate::validate::finite("pole_masses", masses)?;
    let mut out = Array3::zeros((np, n, n));
    for (p, &wn) in omega.iter().enumerate() {
        if !(wn.is_finite() && wn > 0.0) {
            return Err(FostError::input("poles", format!("must be finite and > 0, got {wn}")));
        }
        let den = (0.5 * wn * period).sin();
        if den.abs() < 1e-9 {
            return Err(FostError::input(
                "period",
                format!("a harmonic of the wave period {period} s falls on the sloshing frequency {wn} rad/s"),
            ));
        }
        for i in 1..np {
            let s = i as f64 * dt;
            let k = -0.5 * wn * wn * (wn * (s - 0.5 * period)).sin() / den;
            out.slice_mut(ndarray::s![i, .., ..]).scaled_add(k, &masses.slice(ndarray::s![p, .., ..]));
        }
    }
    Ok(out)
}

/// The pole terms of an analytic tank: frequencies and mass matrices m_n d_n d_n^T about the
/// reference point (d_n the hinge vector, docs/sloshing.md sect. 6).
pub fn tank_poles(model: &TankModel, placement: &Placement) -> Result<(Vec<f64>, Array3<f64>)> {
    placement.check()?;
    let mut masses = Array3::zeros((model.modes.len(), 6, 6));
    for (p, md) in model.modes.iter().enumerate() {
        let (b, e) = super::modal::local_vectors(md);
        let d = placement.load_to_hull(&(&b + &(&e * md.hinge_length(model.g))));
        for r in 0..6 {
            for c in 0..6 {
                masses[[p, r, c]] = md.mass * d[r] * d[c];
            }
        }
    }
    Ok((model.modes.iter().map(|m| m.omega).collect(), masses))
}

/// The hull vectors (b_n, e_n) of each mode (tank acceleration at the excitation height, tilt).
fn hull_vectors(model: &TankModel, placement: &Placement) -> Vec<(ndarray::Array1<f64>, ndarray::Array1<f64>)> {
    model
        .modes
        .iter()
        .map(|md| {
            let (b, e) = super::modal::local_vectors(md);
            (placement.load_to_hull(&b), placement.load_to_hull(&e))
        })
        .collect()
}

/// The instantaneous part of the damped liquid load, b(w -> inf) = sum_n 2 zeta w_n m_n b_n b_n^T
/// (6, 6) (the w -> inf limit of `modal::frequency_load`'s b(w)): the kernel model's damping.
pub fn impulsive_damping(model: &TankModel, placement: &Placement, zeta: f64) -> Result<Array2<f64>> {
    placement.check()?;
    let mut out = Array2::zeros((6, 6));
    for (md, (b, _)) in model.modes.iter().zip(hull_vectors(model, placement)) {
        for r in 0..6 {
            for c in 0..6 {
                out[[r, c]] += 2.0 * zeta * md.omega * md.mass * b[r] * b[c];
            }
        }
    }
    Ok(out)
}

/// The periodised internal kernel (N_P, 6, 6) of an analytic tank about the reference point.
///
/// Undamped: (P2) of the hinge poles. With a modal damping ratio zeta, the load of a mode on the
/// hull is N(s) / D(s) X with s = i w, D = s^2 + p s + q (p = 2 zeta w_n, q = w_n^2) and
/// N = m_n (g e - s^2 b)(g e - s^2 b)^T = A s^4 + B s^2 + C (eliminating u_n in `modal`, docs eq.
/// S16). Dividing, N / D = A s^2 - A p s + (complete restoring) + (delta s - gamma) / D s X
/// with alpha = A (2 p q - p^3) - B p, beta = C - B q - A (p^2 - q) q, delta = beta / q,
/// gamma = alpha - beta p / q: an impulsive inertia, the damping A p ([`impulsive_damping`])
/// and a causal velocity kernel k(t) = 2 Re[r e^{lambda t}], r = (delta lambda - gamma) / (2 i
/// w_d), whose images sum to 2 Re[r e^{lambda s} / (1 - e^{lambda P})] (k(0+) = delta; the
/// trapezoid weight at s = 0 takes delta / 2 off). At zeta = 0 this is (P2) (delta = m_n w_n^2
/// d_n d_n^T, gamma = 0).
pub fn analytic(model: &TankModel, placement: &Placement, period: f64, dt: f64, zeta: f64) -> Result<Array3<f64>> {
    use num_complex::Complex64;
    if zeta == 0.0 {
        let (poles, masses) = tank_poles(model, placement)?;
        return pole_images(&poles, masses.view(), period, dt);
    }
    if !(0.0..1.0).contains(&zeta) {
        return Err(FostError::input("damping_ratio", format!("must be in [0, 1), got {zeta}")));
    }
    placement.check()?;
    let np = steps_per_period(period, dt)?;
    let g = model.g;
    let mut out = Array3::zeros((np, 6, 6));
    for (md, (b, e)) in model.modes.iter().zip(hull_vectors(model, placement)) {
        let (wn, m) = (md.omega, md.mass);
        let (p, q) = (2.0 * zeta * wn, wn * wn);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let lambda = Complex64::new(-zeta * wn, wd);
        let den = Complex64::new(1.0, 0.0) - (lambda * period).exp();
        for r in 0..6 {
            for c in 0..6 {
                let a = m * b[r] * b[c];
                let bb = -m * g * (b[r] * e[c] + e[r] * b[c]);
                let cc = m * g * g * e[r] * e[c];
                let alpha = a * (2.0 * p * q - p * p * p) - bb * p;
                let beta = cc - bb * q - a * (p * p - q) * q;
                let (delta, gamma) = (beta / q, alpha - beta * p / q);
                if delta == 0.0 && gamma == 0.0 {
                    continue;
                }
                let res = (lambda * delta - gamma) / Complex64::new(0.0, 2.0 * wd);
                for i in 0..np {
                    let ek = (lambda * (i as f64 * dt)).exp() / den;
                    let mut k = 2.0 * (res * ek).re;
                    if i == 0 {
                        k -= 0.5 * delta;
                    }
                    out[[i, r, c]] += k;
                }
            }
        }
    }
    Ok(out)
}

/// The pole part of an internal kernel, (1/2) M_n w_n^2 cos(w_n t) sgn(t) summed (n_t, n, n)
/// (the closed-form transform of M_n w_n^2 / (w_n^2 - w^2) by eq. 2.53).
pub fn pole_kernel(omega: &[f64], masses: ArrayView3<f64>, t: ArrayView1<f64>) -> Result<Array3<f64>> {
    crate::validate::finite("t", t)?;
    let (npoles, n, _) = masses.dim();
    if npoles != omega.len() {
        return Err(FostError::input("pole_masses", format!("{npoles} matrices for {} poles", omega.len())));
    }
    let mut out = Array3::zeros((t.len(), n, n));
    for (p, &wn) in omega.iter().enumerate() {
        for (i, &ti) in t.iter().enumerate() {
            let k = if ti == 0.0 { 0.0 } else { 0.5 * wn * wn * (wn * ti.abs()).cos() * ti.signum() };
            out.slice_mut(ndarray::s![i, .., ..]).scaled_add(k, &masses.slice(ndarray::s![p, .., ..]));
        }
    }
    Ok(out)
}

/// The internal kernel itself (thesis eq. 2.53) of an analytic tank at times `t` >= 0, in closed
/// form: k(t) = sum_n (m_n w_n^2 / 2) cos(w_n t) d_n d_n^T (the principal value of
/// -(1/pi) int w m w_n^2 / (w_n^2 - w^2) sin(w t) dw), (n_t, 6, 6) about the reference point;
/// k(-t) = -k(t).
pub fn analytic_kernel(model: &TankModel, placement: &Placement, t: ArrayView1<f64>) -> Result<Array3<f64>> {
    let (poles, masses) = tank_poles(model, placement)?;
    pole_kernel(&poles, masses.view(), t)
}

/// Fold a kernel sampled at t = 0, dt, 2 dt, ... (odd in t, values (n_t, n, n)) into (P1).
pub fn fold(t: ArrayView1<f64>, k: ArrayView3<f64>, period: f64, dt: f64) -> Result<Array3<f64>> {
    let np = steps_per_period(period, dt)?;
    let nt = t.len();
    if k.dim().0 != nt || k.dim().1 != k.dim().2 {
        return Err(FostError::input("kernel", format!("values shape {:?} for {nt} times", k.dim())));
    }
    crate::validate::finite("kernel", k)?;
    for (i, &ti) in t.iter().enumerate() {
        if (ti - i as f64 * dt).abs() > 1e-9 * dt.max(ti) {
            return Err(FostError::input(
                "kernel",
                format!("times must be 0, dt, 2 dt, ... with dt = {dt} s (index {i}: {ti})"),
            ));
        }
    }
    let n = k.dim().1;
    let mut out = Array3::zeros((np, n, n));
    for i in 1..np {
        let mut pos = i;
        while pos < nt {
            out.slice_mut(ndarray::s![i, .., ..]).scaled_add(1.0, &k.slice(ndarray::s![pos, .., ..]));
            pos += np;
        }
        let mut neg = np - i;
        while neg < nt {
            out.slice_mut(ndarray::s![i, .., ..]).scaled_add(-1.0, &k.slice(ndarray::s![neg, .., ..]));
            neg += np;
        }
    }
    Ok(out)
}

/// 4-point Lagrange interpolation of `y` (uniform step `h` from 0) at `x`, 0 beyond the end.
fn lagrange4(y: &[f64], h: f64, x: f64) -> f64 {
    let last = (y.len() - 1) as f64 * h;
    if x > last * (1.0 + 1e-12) {
        return 0.0;
    }
    let u = x / h;
    let i0 = (u.floor() as isize - 1).clamp(0, y.len() as isize - 4) as usize;
    let u = u - i0 as f64;
    (0..4)
        .map(|a| {
            let w: f64 = (0..4).filter(|&b| b != a).map(|b| (u - b as f64) / (a as f64 - b as f64)).product();
            w * y[i0 + a]
        })
        .sum()
}

/// Fold a causal (radiation) retardation kernel K sampled at uniform `t` from 0, values
/// (n_t, n, n), for a motion of period P on the step dt: the trapezoid rule of
/// int_0^T K(tau) v(t - tau) dtau on the lags L dt with v periodic gives the one-period weights
///
/// `k_P[l] = sum_{L = l mod N_P} w_L K(L dt)`,   w_0 = 1/2, w_L = 1 otherwise,          (P3)
///
/// K interpolated by 4-point Lagrange and zero beyond its last sample (the memory integral of
/// Cummins 1962, as `cummins::memory` takes it, for periodic steady states).
pub fn fold_causal(t: ArrayView1<f64>, k: ArrayView3<f64>, period: f64, dt: f64) -> Result<Array3<f64>> {
    let np = steps_per_period(period, dt)?;
    let nt = t.len();
    let (nk, n, n2) = k.dim();
    if nt < 4 || nk != nt || n != n2 {
        return Err(FostError::input("kernel", format!("values shape {:?} for {nt} times (n_t >= 4)", k.dim())));
    }
    crate::validate::finite("kernel", k)?;
    let h = t[1] - t[0];
    if h.is_nan() || h <= 0.0 || t[0].abs() > 1e-12 * h || (1..nt).any(|i| ((t[i] - t[i - 1]) - h).abs() > 1e-6 * h) {
        return Err(FostError::input("kernel.t", "must be uniform from 0"));
    }
    let t_end = t[nt - 1];
    let lags = (t_end / dt + 1e-9).floor() as usize;
    let mut out = Array3::zeros((np, n, n));
    for r in 0..n {
        for c in 0..n {
            let y: Vec<f64> = k.slice(ndarray::s![.., r, c]).to_vec();
            if y.iter().all(|&v| v == 0.0) {
                continue;
            }
            for lag in 0..=lags {
                let w = if lag == 0 { 0.5 } else { 1.0 };
                out[[lag % np, r, c]] += w * lagrange4(&y, h, lag as f64 * dt);
            }
        }
    }
    Ok(out)
}

/// The periodic two-sided convolution as an extra load on the hull DOFs of a run.
#[derive(Debug, Clone)]
pub struct PeriodicKernelLoad {
    n: usize,
    np: usize,
    dt: f64,
    /// (lag i, row, column, value) for the non-zero entries, lag 0..np-1.
    entries: Vec<(usize, usize, usize, f64)>,
}

impl PeriodicKernelLoad {
    /// `kernel` (N_P, n, n) on the lags 0, dt, .., P - dt (the weight at lag 0 multiplies the
    /// stage's own velocity: zero for the odd internal kernel, the mean of its jump; K(0)/2 plus
    /// the images for a folded causal kernel, (P3)).
    pub fn new(kernel: ArrayView3<f64>, dt: f64) -> Result<Self> {
        crate::validate::finite("kernel", kernel)?;
        let (np, n, n2) = kernel.dim();
        if n != n2 || np < 4 {
            return Err(FostError::input("kernel", format!("shape {:?}, expected (N_P >= 4, n, n)", kernel.dim())));
        }
        let scale = kernel.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut entries = Vec::new();
        for i in 0..np {
            for r in 0..n {
                for c in 0..n {
                    let v = kernel[[i, r, c]];
                    if v.abs() > 1e-14 * scale {
                        entries.push((i, r, c, v));
                    }
                }
            }
        }
        Ok(Self { n, np, dt, entries })
    }

    /// Steps per period N_P and hull DOFs n.
    pub fn dims(&self) -> (usize, usize) {
        (self.np, self.n)
    }

    /// The hull DOFs whose velocity history the load reads (columns of non-zero entries).
    pub fn history_dofs(&self) -> Vec<usize> {
        let mut d: Vec<usize> = self.entries.iter().filter(|e| e.0 > 0).map(|e| e.2).collect();
        d.sort_unstable();
        d.dedup();
        d
    }
}

struct PeriodicRun<'a> {
    load: &'a PeriodicKernelLoad,
    /// Hull velocities at the step points, by step index (all of them: runs are short).
    history: Vec<Vec<f64>>,
    /// Velocities at steps -N_P .. -1 (N_P, n), or None (rest).
    before: Option<Array2<f64>>,
}

impl PeriodicRun<'_> {
    fn at(&self, index: isize, j: usize) -> f64 {
        if index < 0 {
            let np = self.load.np as isize;
            return match &self.before {
                Some(h) if index >= -np => h[[(index + np) as usize, j]],
                _ => 0.0,
            };
        }
        self.history.get(index as usize).map_or(0.0, |v| v[j])
    }

    /// Velocity of DOF j at t_k + f dt - lag dt (f = 0, 1/2, 1), from the stored step points:
    /// 4-point Lagrange interpolation at mid-steps (central where possible).
    fn velocity(&self, k: usize, fraction: f64, lag: usize, j: usize) -> f64 {
        let k = k as isize;
        let lag = lag as isize;
        if fraction == 0.0 {
            return self.at(k - lag, j);
        }
        if fraction == 1.0 {
            return self.at(k + 1 - lag, j);
        }
        // Mid-point of [t_{k-lag}, t_{k-lag+1}].
        let a = k - lag;
        if a + 2 <= k {
            (-self.at(a - 1, j) + 9.0 * self.at(a, j) + 9.0 * self.at(a + 1, j) - self.at(a + 2, j)) / 16.0
        } else {
            (self.at(a - 2, j) - 5.0 * self.at(a - 1, j) + 15.0 * self.at(a, j) + 5.0 * self.at(a + 1, j)) / 16.0
        }
    }
}

impl LoadRun for PeriodicRun<'_> {
    fn force(&mut self, stage: &Stage, f: &mut [f64]) {
        let l = self.load;
        for &(lag, r, c, kv) in &l.entries {
            let v = if lag == 0 { stage.v[c] } else { self.velocity(stage.step, stage.fraction, lag, c) };
            f[r] -= l.dt * kv * v;
        }
    }

    fn accepted(&mut self, step: &Accepted) -> crate::error::Result<()> {
        let v = step.v[..self.load.n].to_vec();
        if step.index == self.history.len() {
            self.history.push(v);
        } else if step.index < self.history.len() {
            self.history[step.index] = v;
        }
        Ok(())
    }
}

impl Load for PeriodicKernelLoad {
    fn name(&self) -> &str {
        "slosh_kernel"
    }

    fn start(&self, ctx: &LoadContext) -> Result<Box<dyn LoadRun + '_>> {
        if ctx.n != self.n {
            return Err(FostError::input("kernel", format!("{} DOFs for a system of {} hull DOFs", self.n, ctx.n)));
        }
        if (ctx.dt - self.dt).abs() > 1e-12 * self.dt {
            return Err(FostError::input("kernel", format!("prepared for dt = {} s, run with {} s", self.dt, ctx.dt)));
        }
        if let Some(h) = ctx.history {
            if h.dim() != (self.np, self.n) {
                return Err(FostError::input(
                    "history",
                    format!("shape {:?}, expected one period ({}, {})", h.dim(), self.np, self.n),
                ));
            }
        }
        let before = ctx.history.map(|h| h.to_owned());
        Ok(Box::new(PeriodicRun { load: self, history: Vec::with_capacity(ctx.n_steps + 1), before }))
    }

    /// The two-sided kernel holds in a periodic steady state only (module docs).
    fn periodic(&self) -> Option<Periodicity> {
        Some(Periodicity { steps: self.np, history_dofs: self.history_dofs() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::input_field;
    use ndarray::Array1;

    /// (P2) has the Fourier coefficient i w (a - a_inf) of the pole at the wave frequency and its
    /// harmonics: check by the periodic trapezoidal rule.
    #[test]
    fn periodised_pole_kernel_has_the_right_transform() {
        let (m, wn) = (3.0, 0.8);
        let period = 7.3;
        let np = 4000;
        let dt = period / np as f64;
        let amp = 0.5 * m * wn * wn;
        for q in 1..4 {
            let w = q as f64 * 2.0 * std::f64::consts::PI / period;
            let (mut re, mut im) = (0.0, 0.0);
            for i in 1..np {
                let s = i as f64 * dt;
                let k = -amp * (wn * (s - 0.5 * period)).sin() / (0.5 * wn * period).sin();
                re += dt * k * (w * s).cos();
                im -= dt * k * (w * s).sin();
            }
            let expect = w * m * wn * wn / (wn * wn - w * w);
            assert!(re.abs() < 1e-3 * expect.abs(), "q = {q}: real part {re}");
            assert!((im / expect - 1.0).abs() < 1e-5, "q = {q}: {im} vs {expect}");
        }
    }

    /// Folding a decaying odd kernel equals its images summed by hand.
    #[test]
    fn fold_sums_the_images() {
        let dt = 0.1;
        let nt = 500;
        let t = Array1::from_iter((0..nt).map(|i| i as f64 * dt));
        let k = Array3::from_shape_fn((nt, 1, 1), |(i, _, _)| {
            let s = i as f64 * dt;
            (-0.05 * s).exp() * (1.3 * s).sin()
        });
        let period = 4.0;
        let kp = fold(t.view(), k.view(), period, dt).unwrap();
        let f = |s: f64| {
            if s.abs() <= (nt - 1) as f64 * dt + 1e-9 {
                s.signum() * (-0.05 * s.abs()).exp() * (1.3 * s.abs()).sin()
            } else {
                0.0
            }
        };
        for i in [1usize, 7, 39] {
            let s = i as f64 * dt;
            let expect: f64 = (-20..20).map(|j| f(s + j as f64 * period)).sum();
            assert!((kp[[i, 0, 0]] - expect).abs() < 1e-12, "{} vs {expect}", kp[[i, 0, 0]]);
        }
        assert_eq!(input_field(fold(t.view(), k.view(), 4.05, dt)), "dt");
    }

    /// (P3) for K(t) = e^{-a t} (sampled coarser than dt): sum_l k_P[l] e^{i w l dt} dt equals
    /// the trapezoid rule of int_0^inf e^{-a t} e^{i w t} dt = 1 / (a - i w) to O(dt^2).
    #[test]
    fn causal_fold_has_the_transform_of_the_kernel() {
        let (a, period, dt) = (0.3, 6.0, 0.01);
        let t = Array1::from_iter((0..2001).map(|i| i as f64 * 0.05));
        let k = Array3::from_shape_fn((2001, 1, 1), |(i, _, _)| (-a * i as f64 * 0.05).exp());
        let kp = fold_causal(t.view(), k.view(), period, dt).unwrap();
        let w = 2.0 * std::f64::consts::PI / period;
        let (mut re, mut im) = (0.0, 0.0);
        for l in 0..kp.dim().0 {
            re += dt * kp[[l, 0, 0]] * (w * l as f64 * dt).cos();
            im += dt * kp[[l, 0, 0]] * (w * l as f64 * dt).sin();
        }
        let den = a * a + w * w;
        assert!((re - a / den).abs() < 1e-4 * (1.0 / den.sqrt()), "{re} vs {}", a / den);
        assert!((im - w / den).abs() < 1e-4 * (1.0 / den.sqrt()), "{im} vs {}", w / den);
    }
}
