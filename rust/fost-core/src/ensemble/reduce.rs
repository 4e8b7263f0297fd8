//! One run reduced to its statistics: the per-channel summary (max, min, mean, std, zero
//! up-crossing period) of the hull motions, their velocities (whose variance is the spectral
//! moment m2 of the motion, for the Rayleigh estimate), the line and connector tensions and the
//! wave elevation, with the same [`crate::stats::summary`] that `Result.statistics()` calls.

use crate::cummins::Output;
use crate::error::Result;
use crate::stats::{summary, Summary};
use ndarray::{s, ArrayView2};

/// The statistics of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStatistics {
    /// Hull motions (n): m, rad.
    pub motion: Vec<Summary>,
    /// Hull velocities (n): m/s, rad/s.
    pub velocity: Vec<Summary>,
    /// Mooring line tensions (N).
    pub tensions: Vec<Summary>,
    /// Connector tensions (N).
    pub connector_tensions: Vec<Summary>,
    /// Wave elevation at the origin (m), when the run has one.
    pub elevation: Option<Summary>,
    /// Number of output samples analysed and their spacing (s).
    pub samples: usize,
    pub dt_out: f64,
}

fn columns(x: ArrayView2<f64>, dt: f64) -> Result<Vec<Summary>> {
    if x.ncols() == 0 { Ok(vec![]) } else { summary(x, dt) }
}

/// Reduce `out` (hull DOFs: the first `n` coordinates) over the output samples at times
/// t >= `start` - 1e-9 s (the same window as `Result.statistics(start=...)`), spaced `dt_out`.
pub fn reduce(out: &Output, n: usize, start: f64, dt_out: f64) -> Result<RunStatistics> {
    let k0 = out.time.iter().position(|&t| t >= start - 1e-9).unwrap_or(out.time.len());
    let motion = columns(out.y.slice(s![k0.., ..n]), dt_out)?;
    let velocity = columns(out.v.slice(s![k0.., ..n]), dt_out)?;
    let tensions = columns(out.tensions.slice(s![k0.., ..]), dt_out)?;
    let connector_tensions = columns(out.connector_tensions.slice(s![k0.., ..]), dt_out)?;
    let elevation = if out.elevation.is_empty() {
        None
    } else {
        let e = ndarray::ArrayView2::from_shape((out.elevation.len(), 1), &out.elevation).expect("column");
        Some(summary(e.slice(s![k0.., ..]), dt_out)?[0])
    };
    Ok(RunStatistics { motion, velocity, tensions, connector_tensions, elevation, samples: out.time.len() - k0, dt_out })
}
