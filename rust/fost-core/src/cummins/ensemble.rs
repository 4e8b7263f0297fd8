//! Many runs of one prepared system in parallel (issue 7): each run synthesises its own sea from
//! a spectrum and a seed (so only one realisation per thread is in memory), integrates it, and
//! either keeps its series or reduces them to statistics.

use super::integrate::{run, Forcing, RunSpec};
use super::output::Output;
use super::system::System;
use crate::error::Result;
use crate::stats::{summary, Summary};
use crate::waves::{random_components, synthesize_grid};
use ndarray::{Array1, Array2, ArrayView1};
use num_complex::Complex64;
use rayon::prelude::*;

/// One irregular sea on the FFT grid w_k = (k0 + k) dw, dw = 2 pi / (n_fft dt/2).
#[derive(Debug, Clone)]
pub struct SpectralSea {
    /// S(w_k) (K,) in m^2 s/rad.
    pub spectrum: Array1<f64>,
    pub dw: f64,
    pub seed: u64,
    pub k0: usize,
    pub n_fft: usize,
    /// Transfer functions (K, 1 + n): elevation (1) then the excitation of each DOF.
    pub transfer: Array2<Complex64>,
    /// Mean (drift) force (n) or empty.
    pub mean_force: Vec<f64>,
}

/// What a run of the ensemble returns.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The full output.
    Series(Box<Output>),
    /// Statistics of the motion (n + m coordinates) and of the line tensions.
    Statistics { motion: Vec<Summary>, tensions: Vec<Summary> },
}

/// Synthesise the forcing of one sea on the half-step grid (2 n_steps + 1 samples).
pub fn synthesise(sea: &SpectralSea, n_steps: usize) -> Result<Array2<f64>> {
    let c = random_components(sea.spectrum.view(), sea.dw, sea.seed)?;
    synthesize_grid(c.view(), sea.k0, sea.transfer.view(), sea.n_fft, 2 * n_steps + 1)
}

/// One run of one sea.
pub fn run_sea(sys: &System, sea: &SpectralSea, spec: &RunSpec, statistics: bool, dt_out: f64, cancel: &(dyn Fn() -> bool + Sync)) -> Result<Outcome> {
    let syn = synthesise(sea, spec.n_steps)?;
    let eta: Vec<f64> = syn.column(0).to_vec();
    let exc = syn.slice(ndarray::s![.., 1..]).as_standard_layout().into_owned();
    let forcing = Forcing { excitation: exc.view(), elevation: ArrayView1::from(&eta[..]), mean_force: &sea.mean_force };
    let out = run(sys, &forcing, spec, cancel)?;
    if !statistics {
        return Ok(Outcome::Series(Box::new(out)));
    }
    let motion = summary(out.y.view(), dt_out)?;
    let tensions = if out.tensions.ncols() > 0 { summary(out.tensions.view(), dt_out)? } else { vec![] };
    Ok(Outcome::Statistics { motion, tensions })
}

/// All seas in parallel on rayon's pool; results in input order.
pub fn run_seas(sys: &System, seas: &[SpectralSea], spec: &RunSpec, statistics: bool, dt_out: f64, cancel: &(dyn Fn() -> bool + Sync)) -> Vec<Result<Outcome>> {
    seas.par_iter().map(|s| run_sea(sys, s, spec, statistics, dt_out, cancel)).collect()
}
