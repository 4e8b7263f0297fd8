//! The parallel driver: runs `0..n_runs` on rayon's threads, results in run order.

use super::reduce::{RunStatistics, StatisticsRecorder};
use crate::cummins::{run, run_into, Forcing, ForcingSource, Output, RunSpec, System};
use crate::error::{FostError, Result};
use ndarray::{Array1, Array2};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// One run's wave realisation on the half-step grid and its start-up ramp, made by the caller:
/// tables, or a source that makes their rows as the run reads them (a spectral sea, so that a
/// run holds O(components + chunk) numbers whatever its duration).
#[derive(Debug, Clone)]
pub struct Job {
    /// Excitation (2 n_steps + 1, n), or (0, n) (calm water, or `source`).
    pub excitation: Array2<f64>,
    /// Wave elevation (2 n_steps + 1,) or empty.
    pub elevation: Array1<f64>,
    /// The excitation and elevation streamed instead of the tables.
    pub source: Option<Arc<dyn ForcingSource + Send>>,
    /// Mean (drift) force (n) or empty.
    pub mean_force: Vec<f64>,
    /// The slow-drift force streamed (n per row), or None.
    pub drift: Option<Arc<dyn ForcingSource + Send>>,
    /// Ramp duration (s), overriding the base [`RunSpec`]'s.
    pub ramp: f64,
}

/// What to keep of each run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keep {
    /// The whole output.
    Series,
    /// Only the statistics of the samples at t >= `start` (s).
    Statistics { start: f64 },
}

/// What was kept of one run.
// One per run, moved once into the results: the statistics' size does not matter there.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Kept {
    Series(Box<Output>),
    Statistics(RunStatistics),
}

/// Shared progress and cancellation of an ensemble: `done` counts finished runs; setting
/// `cancel` stops the running runs (they poll it every 2048 steps) and skips the rest.
#[derive(Debug, Default)]
pub struct Progress {
    pub done: AtomicUsize,
    pub cancel: AtomicBool,
}

/// Run `n_runs` realisations made by `job(i)` on `threads` threads (rayon's global pool when
/// None). The first error cancels the other runs and is returned (an interruption ranks below
/// any other error, so the cause is reported rather than the cancellation it triggered).
pub fn run_many<F>(
    sys: &System,
    n_runs: usize,
    job: F,
    base: &RunSpec,
    keep: Keep,
    threads: Option<usize>,
    progress: &Progress,
) -> Result<Vec<Kept>>
where
    F: Fn(usize) -> Result<Job> + Sync,
{
    if sys.starts_periodic() {
        return Err(FostError::input(
            "loads",
            "an ensemble of seas needs causal loads: this system's runs start from their periodic steady state",
        ));
    }
    let dt_out = sys.spec().dt * base.output_every as f64;
    let n = sys.n();
    let cancelled = || progress.cancel.load(Ordering::Relaxed);
    let one = |i: usize| -> Result<Kept> {
        if cancelled() {
            return Err(FostError::Interrupted);
        }
        let j = job(i)?;
        let spec = RunSpec { ramp: j.ramp, ..base.clone() };
        let mut forcing = match &j.source {
            Some(src) => Forcing::streamed(&**src, n, &j.mean_force),
            None => Forcing::table(j.excitation.view(), j.elevation.view(), &j.mean_force),
        };
        forcing.drift = j.drift.as_deref().map(|d| d as &dyn ForcingSource);
        // Statistics are accumulated while the run integrates: no series is stored.
        let kept = match keep {
            Keep::Series => Kept::Series(Box::new(run(sys, &forcing, &spec, &cancelled)?)),
            Keep::Statistics { start } => {
                let mut rec = StatisticsRecorder::new(n, start, dt_out);
                run_into(sys, &forcing, &spec, &cancelled, &mut rec)?;
                Kept::Statistics(rec.finish()?)
            }
        };
        drop(j);
        progress.done.fetch_add(1, Ordering::Relaxed);
        Ok(kept)
    };
    let guarded = |i: usize| {
        let r = one(i);
        if r.is_err() {
            progress.cancel.store(true, Ordering::Relaxed);
        }
        r
    };
    let results: Vec<Result<Kept>> = match threads {
        None => (0..n_runs).into_par_iter().map(guarded).collect(),
        Some(t) => {
            if t == 0 {
                return Err(FostError::input("workers", "must be >= 1"));
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| FostError::numerical("thread pool", e.to_string()))?;
            pool.install(|| (0..n_runs).into_par_iter().map(guarded).collect())
        }
    };
    let mut first_interrupt = None;
    let mut kept = Vec::with_capacity(n_runs);
    for r in results {
        match r {
            Ok(k) => kept.push(k),
            Err(FostError::Interrupted) => first_interrupt = Some(FostError::Interrupted),
            Err(e) => return Err(e),
        }
    }
    match first_interrupt {
        Some(e) => Err(e),
        None => Ok(kept),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cummins::SystemSpec;
    use ndarray::Array2;

    /// A damped oscillator (1 DOF) forced by a different sine per run.
    fn system() -> System {
        System::new(SystemSpec::one_dof(2.0, 0.3, 5.0, 0.01)).unwrap()
    }

    fn job(i: usize, ns: usize) -> Result<Job> {
        let w = 1.0 + 0.1 * i as f64;
        let exc = Array2::from_shape_fn((2 * ns + 1, 1), |(j, _)| (w * j as f64 * 0.005).sin());
        Ok(Job {
            excitation: exc,
            elevation: Array1::zeros(0),
            source: None,
            mean_force: vec![],
            drift: None,
            ramp: i as f64,
        })
    }

    /// Parallel runs equal serial single runs bit for bit, in order, and the statistics equal
    /// the summary of the single run's series.
    #[test]
    fn equals_single_runs() {
        let sys = system();
        let ns = 3000;
        let base = RunSpec { n_steps: ns, output_every: 2, y0: vec![0.1], v0: vec![0.0], ramp: 0.0, history: None };
        let p = Progress::default();
        let series = run_many(&sys, 7, |i| job(i, ns), &base, Keep::Series, Some(2), &p).unwrap();
        assert_eq!(p.done.load(Ordering::Relaxed), 7);
        let stats =
            run_many(&sys, 7, |i| job(i, ns), &base, Keep::Statistics { start: 5.0 }, None, &Progress::default())
                .unwrap();
        for i in 0..7 {
            let j = job(i, ns).unwrap();
            let f = Forcing {
                excitation: j.excitation.view(),
                elevation: j.elevation.view(),
                mean_force: &[],
                source: None,
                drift: None,
            };
            let single = run(&sys, &f, &RunSpec { ramp: j.ramp, ..base.clone() }, &|| false).unwrap();
            assert_eq!(series[i], Kept::Series(Box::new(single.clone())));
            let k0 = single.time.iter().position(|&t| t >= 5.0 - 1e-9).unwrap();
            let s = crate::stats::summary(single.y.slice(ndarray::s![k0.., ..]), 0.02).unwrap();
            match &stats[i] {
                Kept::Statistics(r) => {
                    assert_eq!(r.motion, s);
                    assert_eq!(r.samples, single.time.len() - k0);
                    assert!(r.tensions.is_empty() && r.elevation.is_none());
                }
                _ => panic!("statistics expected"),
            }
        }
    }

    /// A streaming statistics run holds the same few bytes for a run 10 times longer, and equals
    /// the reduction of the stored series bit for bit.
    #[test]
    fn statistics_memory_does_not_grow_with_duration() {
        let sys = system();
        let held = |ns: usize| {
            let j = job(1, ns).unwrap();
            let f = Forcing {
                excitation: j.excitation.view(),
                elevation: j.elevation.view(),
                mean_force: &[],
                source: None,
                drift: None,
            };
            let spec = RunSpec { n_steps: ns, output_every: 1, y0: vec![0.1], v0: vec![0.0], ramp: 0.0, history: None };
            let mut rec = StatisticsRecorder::new(1, 1.0, 0.01);
            run_into(&sys, &f, &spec, &|| false, &mut rec).unwrap();
            let series = run(&sys, &f, &spec, &|| false).unwrap();
            assert_eq!(rec.finish().unwrap(), super::super::reduce(&series, 1, 1.0, 0.01).unwrap());
            assert_eq!(rec.finish().unwrap().samples, ns + 1 - 100);
            rec.held_bytes()
        };
        let (short, long) = (held(4_000), held(40_000));
        assert_eq!(short, long);
        assert!(short < 1024, "{short} bytes");
    }

    /// Streamed spectral seas (the chunked synthesis, one 12-row window of forcing per run,
    /// whatever the duration) give the statistics of the runs on the synthesised tables to
    /// 1e-12 of each value's scale.
    #[test]
    fn streamed_seas_equal_the_tables() {
        use crate::cummins::SeaSource;
        use crate::waves::{synthesize_grid, ChunkedSynthesis};
        use num_complex::Complex64;
        let sys = system();
        let (ns, n_fft, nk) = (3000, 6075, 400);
        let sea = |i: usize| {
            let c = ndarray::Array1::from_shape_fn(nk, |k| Complex64::from_polar(0.01, (k * k + 7 * i) as f64));
            let t =
                Array2::from_shape_fn(
                    (nk, 2),
                    |(k, ch)| if ch == 0 { 1.0.into() } else { Complex64::new(1.0, 0.1 * k as f64) },
                );
            (c, t)
        };
        let table = |i: usize| {
            let (c, t) = sea(i);
            let g = synthesize_grid(c.view(), 1, t.view(), n_fft, 2 * ns + 1)?;
            Ok(Job {
                excitation: g.slice(ndarray::s![.., 1..]).to_owned(),
                elevation: g.column(0).to_owned(),
                source: None,
                mean_force: vec![],
                drift: None,
                ramp: 5.0,
            })
        };
        let streamed = |i: usize| {
            let (c, t) = sea(i);
            let src = SeaSource { synth: ChunkedSynthesis::new(c.view(), 1, t.view(), n_fft, Some(12))? };
            Ok(Job {
                excitation: Array2::zeros((0, 1)),
                elevation: Array1::zeros(0),
                source: Some(Arc::new(src)),
                mean_force: vec![],
                drift: None,
                ramp: 5.0,
            })
        };
        let base = RunSpec { n_steps: ns, output_every: 2, y0: vec![0.0], v0: vec![0.0], ramp: 0.0, history: None };
        let keep = Keep::Statistics { start: 5.0 };
        let a = run_many(&sys, 3, table, &base, keep, Some(2), &Progress::default()).unwrap();
        let b = run_many(&sys, 3, streamed, &base, keep, Some(2), &Progress::default()).unwrap();
        for (a, b) in a.iter().zip(&b) {
            let (Kept::Statistics(a), Kept::Statistics(b)) = (a, b) else { panic!("statistics expected") };
            let (ea, eb) = (a.elevation.unwrap(), b.elevation.unwrap());
            for (x, y) in [(a.motion[0], b.motion[0]), (a.velocity[0], b.velocity[0]), (ea, eb)] {
                let scale = x.max.abs().max(x.min.abs());
                for (p, q) in [(x.max, y.max), (x.min, y.min), (x.mean, y.mean), (x.std, y.std)] {
                    assert!(scale > 0.0 && (p - q).abs() <= 1e-12 * scale, "{p} {q}");
                }
                assert!((x.tz - y.tz).abs() <= 1e-9 * x.tz, "{} {}", x.tz, y.tz);
            }
            assert_eq!(a.samples, b.samples);
        }
    }

    /// An error in one job is returned (not the interruption it triggers in the others).
    #[test]
    fn first_error_wins() {
        let sys = system();
        let base = RunSpec { n_steps: 100, output_every: 1, y0: vec![0.0], v0: vec![0.0], ramp: 0.0, history: None };
        let r = run_many(
            &sys,
            6,
            |i| if i == 3 { Err(FostError::input("wave", "bad")) } else { job(i, 100) },
            &base,
            Keep::Series,
            Some(2),
            &Progress::default(),
        );
        assert_eq!(r.unwrap_err(), FostError::input("wave", "bad"));
        let p = Progress::default();
        p.cancel.store(true, Ordering::Relaxed);
        let r = run_many(&sys, 3, |i| job(i, 100), &base, Keep::Series, None, &p);
        assert_eq!(r.unwrap_err(), FostError::Interrupted);
    }
}
