//! One run reduced to its statistics: the per-channel summary (max, min, mean, std, zero
//! up-crossing period) of the hull motions, their velocities (whose variance is the spectral
//! moment m2 of the motion, for the Rayleigh estimate), the line and connector tensions and the
//! wave elevation. [`StatisticsRecorder`] accumulates them while the run integrates (constant
//! memory, whatever the duration) with the same [`Accumulator`] that [`crate::stats::summary()`]
//! (`Result.statistics()`) runs over a stored series, so both agree bit for bit.

use crate::cummins::{Output, Recorder, Sample};
use crate::error::Result;
use crate::stats::{Accumulator, Summary};

/// The statistics of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStatistics {
    /// Hull motions (n): m, rad.
    pub motion: Vec<Summary>,
    /// Hull velocities (n): m/s, rad/s.
    pub velocity: Vec<Summary>,
    /// Mooring line tensions (N).
    pub tensions: Vec<Summary>,
    /// Per line: anchor tension, vertical force on the anchor (N) and laid length (m).
    pub anchor_tensions: Vec<Summary>,
    pub anchor_uplift: Vec<Summary>,
    pub laid_lengths: Vec<Summary>,
    /// Connector tensions (N).
    pub connector_tensions: Vec<Summary>,
    /// Per mooring line, the number of analysed samples at which its tension is <= 0 (slack).
    pub slack_samples: Vec<usize>,
    /// Wave elevation at the origin (m), when the run has one.
    pub elevation: Option<Summary>,
    /// Number of output samples analysed and their spacing (s).
    pub samples: usize,
    pub dt_out: f64,
}

/// Streaming reduction of the samples at t >= `start` - 1e-9 s (the window of
/// `Result.statistics(start=...)`) of a run with `n` hull DOFs, output every `dt_out` s.
#[derive(Debug, Clone)]
pub struct StatisticsRecorder {
    n: usize,
    start: f64,
    dt_out: f64,
    motion: Vec<Accumulator>,
    velocity: Vec<Accumulator>,
    tensions: Vec<Accumulator>,
    anchor_tensions: Vec<Accumulator>,
    anchor_uplift: Vec<Accumulator>,
    laid_lengths: Vec<Accumulator>,
    connector_tensions: Vec<Accumulator>,
    slack: Vec<usize>,
    elevation: Option<Accumulator>,
    samples: usize,
}

impl StatisticsRecorder {
    pub fn new(n: usize, start: f64, dt_out: f64) -> Self {
        StatisticsRecorder {
            n,
            start,
            dt_out,
            motion: vec![],
            velocity: vec![],
            tensions: vec![],
            anchor_tensions: vec![],
            anchor_uplift: vec![],
            laid_lengths: vec![],
            connector_tensions: vec![],
            slack: vec![],
            elevation: None,
            samples: 0,
        }
    }

    /// Bytes held, which do not depend on the number of samples fed.
    pub fn held_bytes(&self) -> usize {
        let k = self.motion.capacity()
            + self.velocity.capacity()
            + self.tensions.capacity()
            + self.anchor_tensions.capacity()
            + self.anchor_uplift.capacity()
            + self.laid_lengths.capacity()
            + self.connector_tensions.capacity();
        std::mem::size_of::<Self>()
            + k * std::mem::size_of::<Accumulator>()
            + self.slack.capacity() * std::mem::size_of::<usize>()
    }

    /// The statistics of the samples fed (an error when there were none).
    pub fn finish(&self) -> Result<RunStatistics> {
        let f = |a: &[Accumulator]| a.iter().map(|x| x.finish("series", self.dt_out)).collect::<Result<Vec<_>>>();
        if self.samples == 0 {
            return Err(crate::FostError::input("series", "is empty (no output at or after start)"));
        }
        Ok(RunStatistics {
            motion: f(&self.motion)?,
            velocity: f(&self.velocity)?,
            tensions: f(&self.tensions)?,
            anchor_tensions: f(&self.anchor_tensions)?,
            anchor_uplift: f(&self.anchor_uplift)?,
            laid_lengths: f(&self.laid_lengths)?,
            connector_tensions: f(&self.connector_tensions)?,
            slack_samples: self.slack.clone(),
            elevation: self.elevation.map(|e| e.finish("elevation", self.dt_out)).transpose()?,
            samples: self.samples,
            dt_out: self.dt_out,
        })
    }
}

fn feed(acc: &mut Vec<Accumulator>, x: &[f64]) {
    if acc.is_empty() {
        *acc = vec![Accumulator::new(); x.len()];
    }
    acc.iter_mut().zip(x).for_each(|(a, &v)| a.push(v));
}

impl Recorder for StatisticsRecorder {
    fn record(&mut self, s: &Sample) {
        if s.t < self.start - 1e-9 {
            return;
        }
        feed(&mut self.motion, &s.y[..self.n]);
        feed(&mut self.velocity, &s.v[..self.n]);
        feed(&mut self.tensions, s.tensions);
        feed(&mut self.anchor_tensions, s.anchor_tensions);
        feed(&mut self.anchor_uplift, s.anchor_uplift);
        feed(&mut self.laid_lengths, s.laid_lengths);
        feed(&mut self.connector_tensions, s.connector_tensions);
        if self.slack.len() != s.tensions.len() {
            self.slack = vec![0; s.tensions.len()];
        }
        for (c, &t) in self.slack.iter_mut().zip(s.tensions) {
            *c += usize::from(t <= 0.0);
        }
        if let Some(e) = s.elevation {
            self.elevation.get_or_insert_with(Accumulator::new).push(e);
        }
        self.samples += 1;
    }
}

/// Reduce a stored `out` the same way (hull DOFs: the first `n` coordinates).
pub fn reduce(out: &Output, n: usize, start: f64, dt_out: f64) -> Result<RunStatistics> {
    let mut rec = StatisticsRecorder::new(n, start, dt_out);
    for (k, &t) in out.time.iter().enumerate() {
        rec.record(&Sample {
            index: k,
            t,
            y: out.y.row(k).to_slice().expect("row-major"),
            v: out.v.row(k).to_slice().expect("row-major"),
            a: out.a.row(k).to_slice().expect("row-major"),
            forces: &[],
            tensions: out.tensions.row(k).to_slice().expect("row-major"),
            anchor_tensions: out.anchor_tensions.row(k).to_slice().expect("row-major"),
            anchor_uplift: out.anchor_uplift.row(k).to_slice().expect("row-major"),
            laid_lengths: out.laid_lengths.row(k).to_slice().expect("row-major"),
            connector_tensions: out.connector_tensions.row(k).to_slice().expect("row-major"),
            elevation: out.elevation.get(k).copied(),
        });
    }
    rec.finish()
}
