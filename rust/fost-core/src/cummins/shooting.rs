//! The periodic steady state of a system with a load that holds only there (one whose
//! [`Load::periodic`](super::load::Load::periodic) is Some: the thesis's two-sided kernel load,
//! [`crate::slosh::periodic::PeriodicKernelLoad`]) by shooting; [`super::run`] takes this path
//! for such systems.
//!
//! Marching the delay equation from rest has no stable transient near the coupled hull-liquid
//! resonances, although the periodic steady state exists. With exactly periodic forcing (period
//! P = N_P dt, no ramp), one period of RK4 maps the state
//!
//! S = (y(0), y'(0), v_h(-P), .., v_h(-dt))     (v_h: the hull velocities the load reads)
//!
//! to S' = (y(P), y'(P), v_h(0), .., v_h(P - dt)). For a linear system the map is affine,
//! S' = Phi S + c, and the periodic solution is the fixed point (I - Phi) S* = c (the shooting
//! method for periodic boundary-value problems: Keller, *Numerical Methods for Two-Point
//! Boundary-Value Problems*, 1968, ch. 2; Stoer & Bulirsch, *Introduction to Numerical
//! Analysis*, sect. 7.3). Phi is built column by column by finite differences of one-period runs
//! (exact for a linear system up to rounding); Newton corrections with the same factorised
//! matrix take up weak non-linearities (exact mooring geometry at small amplitudes). A run from
//! S* is periodic from its first step.

use super::integrate::march;
use super::load::Periodicity;
use super::probe::{Offset, Probe};
use super::{Forcing, Output, RunSpec, System};
use crate::error::{FostError, Result};
use nalgebra::{DMatrix, DVector};
use ndarray::{s, Array2};
use std::cell::Cell;

/// Relative size of the finite-difference steps and of the Newton residual accepted.
const EPS: f64 = 1e-5;
const NEWTON_TOL: f64 = 1e-10;
const NEWTON_MAX: usize = 12;
const SVD_RTOL: f64 = 1e-9;

struct Shooter<'a> {
    sys: &'a System,
    forcing: Forcing<'a>,
    np: usize,
    n: usize,
    nn: usize,
    dofs: Vec<usize>,
    probe: &'a dyn Probe,
    /// Steps done so far (one-period runs and the final run) and the known upper bound of all
    /// of them, for the probe.
    done: Cell<usize>,
    total: Cell<usize>,
    /// Steps of the final run.
    last: usize,
}

impl Shooter<'_> {
    fn dim(&self) -> usize {
        2 * self.nn + self.np * self.dofs.len()
    }

    fn history(&self, st: &[f64]) -> Array2<f64> {
        let mut h = Array2::zeros((self.np, self.n));
        for i in 0..self.np {
            for (c, &j) in self.dofs.iter().enumerate() {
                h[[i, j]] = st[2 * self.nn + i * self.dofs.len() + c];
            }
        }
        h
    }

    /// Expect at least `maps` more one-period runs before the final run (raising the total).
    fn expect(&self, maps: usize) {
        let need = self.done.get() + maps * self.np + self.last;
        self.total.set(self.total.get().max(need));
    }

    fn run(&self, st: &[f64], n_steps: usize, every: usize, forcing: &Forcing) -> Result<Output> {
        if self.probe.cancelled() {
            return Err(FostError::Interrupted);
        }
        let spec = RunSpec {
            n_steps,
            output_every: every,
            y0: st[..self.nn].to_vec(),
            v0: st[self.nn..2 * self.nn].to_vec(),
            ramp: 0.0,
            history: Some(self.history(st)),
        };
        let before = self.done.get();
        let seen = Offset { probe: self.probe, before, total: self.total.get() };
        let out = march(self.sys, forcing, &spec, &seen)?;
        self.done.set(before + n_steps);
        Ok(out)
    }

    /// The one-period map S -> S'.
    fn map(&self, st: &[f64]) -> Result<Vec<f64>> {
        self.expect(1);
        let out = self.run(st, self.np, 1, &self.forcing)?;
        let mut next = Vec::with_capacity(self.dim());
        next.extend(out.y.row(self.np).iter());
        next.extend(out.v.row(self.np).iter());
        for i in 0..self.np {
            next.extend(self.dofs.iter().map(|&j| out.v[[i, j]]));
        }
        Ok(next)
    }
}

/// Run `n_steps` steps from the periodic steady state of `sys`, whose periodic loads declare
/// `periodic`, under `forcing`, whose excitation (on the dt/2 grid) must have period N_P dt; no
/// ramp. Requires n_steps >= N_P. `probe` is polled for cancellation before every one-period
/// run and told the steps done: the one-period runs of the shooting (the first, one per column
/// of the Jacobian, one per Newton step) and the final run's, out of a total that counts one
/// Jacobian and one Newton step (exact for a linear system) and grows if more are needed.
pub fn periodic_run(
    sys: &System,
    periodic: &Periodicity,
    forcing: &Forcing,
    n_steps: usize,
    output_every: usize,
    probe: &dyn Probe,
) -> Result<Output> {
    let (np, n) = (periodic.steps, sys.n());
    if n_steps < np {
        return Err(FostError::input(
            "duration",
            format!("{n_steps} steps, at least one wave period ({np} steps) needed"),
        ));
    }
    if let Some(&j) = periodic.history_dofs.iter().find(|&&j| j >= n) {
        return Err(FostError::input("history", format!("DOF {j} of a system of {n} hull DOFs")));
    }
    if forcing.source.is_some() {
        return Err(FostError::input("wave", "the periodic steady state needs a regular wave's excitation table"));
    }
    let exc = forcing.excitation;
    if exc.nrows() != 2 * n_steps + 1 && exc.nrows() != 0 {
        return Err(FostError::input("excitation", format!("{} rows, expected {}", exc.nrows(), 2 * n_steps + 1)));
    }
    let one = if exc.nrows() == 0 { exc } else { exc.slice_move(s![..2 * np + 1, ..]) };
    let sh = Shooter {
        sys,
        forcing: Forcing {
            excitation: one,
            elevation: ndarray::ArrayView1::from(&[] as &[f64]),
            mean_force: forcing.mean_force,
            source: None,
            drift: None,
        },
        np,
        n,
        nn: sys.size(),
        dofs: periodic.history_dofs.clone(),
        probe,
        done: Cell::new(0),
        total: Cell::new(0),
        last: n_steps,
    };
    let d = sh.dim();
    // The first map, one Jacobian (d maps) and the map after the Newton step.
    sh.expect(d + 2);
    // Newton on G(S) = F(S) - S = 0 with the Jacobian Phi - I by finite differences: exact in
    // one step for a linear system; for weak non-linearities (quadratic damping, mooring
    // geometry) the Jacobian is reused while the residual falls fast, rebuilt where it does not.
    let mut st = vec![0.0; d];
    let mut f = sh.map(&st)?;
    let mut resid: Vec<f64> = f.iter().zip(&st).map(|(a, b)| a - b).collect();
    let mut lu = None;
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_MAX {
        let r = resid.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let size = st.iter().chain(&f).fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
        if r <= NEWTON_TOL * size {
            // The final run: the total is now exact.
            sh.total.set(sh.done.get() + n_steps);
            let out = sh.run(&st, n_steps, output_every, forcing)?;
            probe.progress(sh.done.get(), sh.done.get());
            return Ok(out);
        }
        if lu.is_none() || r > 1e-3 * last {
            sh.expect(d + 1);
            lu = Some(jacobian(&sh, &st, &f, size)?.svd(true, true));
        }
        last = r;
        let svd = lu.as_ref().expect("factorised");
        // Minimum-norm step: a DOF without restoring (free surge, sway, yaw) makes I - Phi
        // singular in its mean position, which no periodic solution fixes.
        let tol = SVD_RTOL * svd.singular_values.max();
        let step = svd
            .solve(&DVector::from_vec(resid.clone()), tol)
            .map_err(|e| FostError::numerical("shooting", format!("least-squares step failed: {e}")))?;
        for (s, dx) in st.iter_mut().zip(step.iter()) {
            *s += dx;
        }
        f = sh.map(&st)?;
        resid = f.iter().zip(&st).map(|(a, b)| a - b).collect();
    }
    Err(FostError::numerical(
        "shooting",
        format!("no periodic steady state (a harmonic on an undamped natural frequency, or a mean force on a DOF without restoring?): residual {:.3e}", resid.iter().fold(0.0_f64, |m, x| m.max(x.abs()))),
    ))
}

/// I - Phi at `st` (where the map gives `f`) by forward differences of step EPS * `size`.
fn jacobian(sh: &Shooter, st: &[f64], f: &[f64], size: f64) -> Result<DMatrix<f64>> {
    let d = sh.dim();
    let h = EPS * size;
    let mut jac = DMatrix::<f64>::identity(d, d);
    let mut e = st.to_vec();
    for col in 0..d {
        e[col] = st[col] + h;
        let fe = sh.map(&e)?;
        e[col] = st[col];
        for row in 0..d {
            jac[(row, col)] -= (fe[row] - f[row]) / h;
        }
    }
    Ok(jac)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cummins::{run, SystemSpec};
    use crate::error::input_field;
    use crate::slosh::periodic::{pole_images, PeriodicKernelLoad};
    use ndarray::Array3;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::{Arc, Mutex};

    /// m x'' + c x = cos(w t) with one undamped internal pole (m_p, w_n) through the periodic
    /// kernel (n_p steps per period): the system, its excitation over `periods` periods and
    /// the steady amplitude F / (c - w^2 (m + m_p w_n^2 / (w_n^2 - w^2))).
    fn pole_system(period: f64, np: usize, periods: usize, periodic: bool) -> (System, Array2<f64>, f64) {
        let (m, c, mp, wn) = (2.0, 3.0, 1.0, 0.9);
        let dt = period / np as f64;
        let w = 2.0 * std::f64::consts::PI / period;
        let kp = pole_images(&[wn], Array3::from_elem((1, 1, 1), mp).view(), period, dt).unwrap();
        let load = Arc::new(PeriodicKernelLoad::new(kp.view(), dt).unwrap());
        let loads: Vec<Arc<dyn crate::cummins::Load>> = if periodic { vec![load] } else { vec![] };
        let sys = System::new(SystemSpec { loads, ..SystemSpec::one_dof(m, 0.0, c, dt) }).unwrap();
        let ns = periods * np;
        let exc = Array2::from_shape_fn((2 * ns + 1, 1), |(j, _)| (w * j as f64 * dt / 2.0).cos());
        (sys, exc, 1.0 / (c - w * w * (m + mp * wn * wn / (wn * wn - w * w))))
    }

    fn rest(n_steps: usize) -> RunSpec {
        RunSpec { n_steps, output_every: 1, y0: vec![0.0], v0: vec![0.0], ramp: 0.0, history: None }
    }

    fn table(exc: &Array2<f64>) -> Forcing<'_> {
        Forcing::table(exc.view(), ndarray::ArrayView1::from(&[] as &[f64]), &[])
    }

    /// Near the coupled resonance the entry point's run (shooting, chosen because the load
    /// declares itself periodic) has the steady amplitude and is periodic from its first step.
    #[test]
    fn steady_state_of_a_mass_with_an_internal_pole() {
        for period in [5.0, 7.3, 9.0] {
            let np = 200;
            let (sys, exc, amp) = pole_system(period, np, 3, true);
            let ns = 3 * np;
            let out = run(&sys, &table(&exc), &rest(ns), &|| false).unwrap();
            let x0 = out.y[[0, 0]];
            assert!((x0 / amp - 1.0).abs() < 1e-3, "T = {period}: {x0} vs {amp}");
            let top = out.y.column(0).iter().fold(0.0_f64, |a, x| a.max(x.abs()));
            for i in 0..=np {
                let dx = (out.y[[ns - np + i, 0]] - out.y[[i, 0]]).abs();
                assert!(dx < 1e-6 * top, "T = {period}: not periodic at step {i}: {dx}");
            }
        }
    }

    /// The entry point marches a causal system (bit for bit `march`, from the given initial
    /// state) and shoots a periodic one (its run equals `periodic_run`'s bit for bit, and
    /// differs from marching the same system from rest, whose transient does not decay).
    #[test]
    fn the_entry_point_shoots_a_periodic_system_and_marches_the_others() {
        let (period, np) = (7.3, 100);
        let (causal, exc, _) = pole_system(period, np, 2, false);
        let spec = RunSpec { y0: vec![0.3], v0: vec![-0.1], ..rest(2 * np) };
        let entry = run(&causal, &table(&exc), &spec, &|| false).unwrap();
        let marched = march(&causal, &table(&exc), &spec, &|| false).unwrap();
        assert_eq!(entry.y, marched.y);
        assert!(!causal.starts_periodic() && causal.periodicity().unwrap().is_none());

        let (sys, exc, amp) = pole_system(period, np, 2, true);
        assert!(sys.starts_periodic());
        let p = sys.periodicity().unwrap().expect("periodic");
        assert_eq!((p.steps, p.history_dofs), (np, vec![0]));
        let entry = run(&sys, &table(&exc), &rest(2 * np), &|| false).unwrap();
        let direct =
            periodic_run(&sys, &sys.periodicity().unwrap().unwrap(), &table(&exc), 2 * np, 1, &|| false).unwrap();
        assert_eq!(entry.y, direct.y);
        let marched = march(&sys, &table(&exc), &rest(2 * np), &|| false).unwrap();
        assert!((marched.y[[0, 0]] - entry.y[[0, 0]]).abs() > 0.5 * amp.abs());
    }

    /// A periodic system's run starts from its steady state: a ramp, an initial state or a
    /// history is refused in the field given.
    #[test]
    fn a_periodic_run_takes_no_ramp_initial_state_or_history() {
        let (sys, exc, _) = pole_system(5.0, 40, 2, true);
        let f = table(&exc);
        let cases = [
            (RunSpec { ramp: 10.0, ..rest(80) }, "ramp"),
            (RunSpec { y0: vec![0.1], ..rest(80) }, "initial state"),
            (RunSpec { v0: vec![0.1], ..rest(80) }, "initial state"),
            (RunSpec { history: Some(Array2::zeros((40, 1))), ..rest(80) }, "history"),
        ];
        for (spec, field) in cases {
            let err = run(&sys, &f, &spec, &|| false).unwrap_err();
            assert_eq!(input_field(Err::<(), _>(err.clone())), field);
            assert!(err.to_string().contains("slosh_kernel"), "{err}");
        }
        // A history of another length than one period is refused by the load.
        let spec = RunSpec { history: Some(Array2::zeros((39, 1))), ..rest(80) };
        assert_eq!(input_field(march(&sys, &f, &spec, &|| false)), "history");
    }

    /// The run's history reaches the load: marching from the periodic solution's state at
    /// t = P with the velocities of its first period as history (and the excitation of the
    /// second period) reproduces its second period to rounding; from rest before t = P it
    /// does not.
    #[test]
    fn a_run_started_with_the_periodic_history_continues_the_periodic_solution() {
        let np = 120;
        let (sys, exc, amp) = pole_system(7.3, np, 2, true);
        let steady = run(&sys, &table(&exc), &rest(2 * np), &|| false).unwrap();
        let history = steady.v.slice(s![..np, ..]).to_owned();
        let from = |history: Option<Array2<f64>>| {
            let spec = RunSpec { y0: vec![steady.y[[np, 0]]], v0: vec![steady.v[[np, 0]]], history, ..rest(np) };
            let second = exc.slice(s![2 * np.., ..]);
            march(&sys, &Forcing::table(second, ndarray::ArrayView1::from(&[] as &[f64]), &[]), &spec, &|| false)
                .unwrap()
        };
        let next = from(Some(history));
        let cold = from(None);
        let (mut err, mut off) = (0.0_f64, 0.0_f64);
        for i in 0..=np {
            err = err.max((next.y[[i, 0]] - steady.y[[np + i, 0]]).abs());
            off = off.max((cold.y[[i, 0]] - steady.y[[np + i, 0]]).abs());
        }
        assert!(err < 1e-10 * amp.abs(), "{err} vs amplitude {amp}");
        assert!(off > 1e-2 * amp.abs(), "the history made no difference: {off}");
    }

    /// The (done, total) reports of a probe: monotone in done, within the total, ending with
    /// done = total.
    #[derive(Default)]
    struct Log {
        calls: Mutex<Vec<(usize, usize)>>,
        polls: AtomicUsize,
    }

    impl Probe for Log {
        fn cancelled(&self) -> bool {
            self.polls.fetch_add(1, Ordering::Relaxed);
            false
        }
        fn progress(&self, done: usize, total: usize) {
            self.calls.lock().unwrap().push((done, total));
        }
    }

    fn check_reports(calls: &[(usize, usize)], end: usize) {
        assert!(calls.len() > 2, "{calls:?}");
        assert!(calls.windows(2).all(|w| w[1].0 >= w[0].0), "not monotone");
        assert!(calls.iter().all(|&(d, t)| d <= t));
        assert_eq!(*calls.last().unwrap(), (end, end));
    }

    /// Marching reports its steps (every output sample, to n_steps); shooting its one-period
    /// runs (first map, one per Jacobian column, one after the Newton step) and the final run,
    /// for this linear system exactly (d + 2) N_P + n_steps with d = 2 + N_P the state's size,
    /// and polls for cancellation before every one-period run.
    #[test]
    fn runs_report_their_progress() {
        let np = 40;
        let (causal, exc, _) = pole_system(5.0, np, 3, false);
        let log = Log::default();
        run(&causal, &table(&exc), &RunSpec { output_every: 7, ..rest(3 * np) }, &log).unwrap();
        check_reports(&log.calls.lock().unwrap(), 3 * np);
        assert_eq!(log.calls.lock().unwrap()[1], (7, 3 * np));

        let (sys, exc, _) = pole_system(5.0, np, 3, true);
        let log = Log::default();
        run(&sys, &table(&exc), &rest(3 * np), &log).unwrap();
        let calls = log.calls.lock().unwrap();
        let d = 2 + np;
        check_reports(&calls, (d + 2) * np + 3 * np);
        assert!(calls.iter().all(|&(_, t)| t == (d + 2) * np + 3 * np), "the total changed");
        assert_eq!(log.polls.load(Ordering::Relaxed), d + 3);
    }

    /// An ensemble of seas needs causal loads: a periodic system is refused before any run.
    #[test]
    fn an_ensemble_refuses_a_periodic_system() {
        use crate::ensemble::{run_many, Job, Keep, Progress};
        let (sys, _, _) = pole_system(5.0, 40, 2, true);
        let job = |_| -> Result<Job> { panic!("no run may start") };
        let r = run_many(&sys, 2, job, &rest(80), Keep::Series, Some(1), &Progress::default());
        assert_eq!(input_field(r), "loads");
    }

    /// A cancelled shooting stops at its next one-period run.
    #[test]
    fn shooting_is_cancelled_between_one_period_runs() {
        let (sys, exc, _) = pole_system(5.0, 40, 2, true);
        let polls = AtomicUsize::new(0);
        let cancel = || polls.fetch_add(1, Ordering::Relaxed) >= 3;
        assert!(matches!(run(&sys, &table(&exc), &rest(80), &cancel), Err(FostError::Interrupted)));
        assert_eq!(polls.load(Ordering::Relaxed), 4);
    }
}
