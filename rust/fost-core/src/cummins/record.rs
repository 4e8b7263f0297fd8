//! What a run does with its output samples: a [`Recorder`] is fed each output step's state and
//! forces by the integrator. [`SeriesRecorder`] stores them as an [`Output`]; the ensemble's
//! `StatisticsRecorder` reduces them on the fly, so its memory does not grow with the duration.

use super::output::Output;
use crate::error::Result;
use ndarray::{Array2, ArrayView1};

/// One output sample, borrowed from the integrator's scratch space.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Output index (0, 1, ...) and time (s).
    pub index: usize,
    pub t: f64,
    /// Coordinates, velocities, accelerations (n + m).
    pub y: &'a [f64],
    pub v: &'a [f64],
    pub a: &'a [f64],
    /// Force components in the order of [`Output::forces`], each (n + m).
    pub forces: &'a [Vec<f64>],
    /// Mooring line and connector tensions (N).
    pub tensions: &'a [f64],
    /// Per mooring line: anchor tension (N), vertical force on the anchor (N, > 0: uplift) and
    /// laid length (m).
    pub anchor_tensions: &'a [f64],
    pub anchor_uplift: &'a [f64],
    pub laid_lengths: &'a [f64],
    pub connector_tensions: &'a [f64],
    /// Wave elevation at the origin (m), when the forcing has one.
    pub elevation: Option<f64>,
}

/// Consecutive output samples of a linear run (a system without mooring lines or
/// connectors), each series `time.len()` rows of n + m, row-major: what the modal loop forms
/// per block of steps ([`Recorder::record_block`]).
#[derive(Debug, Clone, Copy)]
pub struct Block<'a> {
    /// Output index of the first row, and the rows' times (s).
    pub index: usize,
    pub time: &'a [f64],
    pub y: &'a [f64],
    pub v: &'a [f64],
    pub a: &'a [f64],
    /// Force components in the order of [`Output::forces`]; None: identically zero.
    pub forces: &'a [Option<&'a [f64]>],
    /// Wave elevation at the origin (m) per row, when the forcing has one.
    pub elevation: Option<&'a [f64]>,
}

/// The consumer of a run's output samples.
pub trait Recorder {
    fn record(&mut self, s: &Sample);

    /// Records a whole [`Block`] at once and returns true; false (the default) asks the caller
    /// for its rows one by one through [`Recorder::record`].
    fn record_block(&mut self, _b: &Block) -> bool {
        false
    }
}

/// Stores every sample: the whole [`Output`].
#[derive(Debug)]
pub struct SeriesRecorder {
    pub out: Output,
    /// Per force component: true when it is identically zero for the run's system (no such
    /// force), so that its zeroed buffer is never written (and its pages never touched).
    zero: Vec<bool>,
}

impl SeriesRecorder {
    /// Room for `n_out` samples of `size` coordinates, the named force components, `lines`
    /// tensions, `connectors` connector tensions and (`elevation`) the wave elevation.
    ///
    /// Every buffer is reserved before it is filled ([`crate::alloc`]): a run whose output cannot
    /// fit is a [`crate::FostError::Memory`] naming the buffer, never an abort.
    pub fn new(
        n_out: usize,
        size: usize,
        names: Vec<String>,
        lines: usize,
        connectors: usize,
        elevation: bool,
    ) -> Result<Self> {
        let mut forces = Vec::with_capacity(names.len());
        for name in names {
            let arr = crate::alloc::zeros2_huge(
                &format!("run output: force '{name}' ({n_out} samples x {size})"),
                n_out,
                size,
            )?;
            forces.push((name, arr));
        }
        Ok(SeriesRecorder {
            out: Output {
                time: crate::alloc::with_capacity("run output: time", n_out)?,
                y: crate::alloc::zeros2_huge(
                    &format!("run output: coordinates ({n_out} samples x {size})"),
                    n_out,
                    size,
                )?,
                v: crate::alloc::zeros2_huge("run output: velocities", n_out, size)?,
                a: crate::alloc::zeros2_huge("run output: accelerations", n_out, size)?,
                forces,
                tensions: crate::alloc::zeros2("run output: line tensions", n_out, lines)?,
                anchor_tensions: crate::alloc::zeros2("run output: anchor tensions", n_out, lines)?,
                anchor_uplift: crate::alloc::zeros2("run output: anchor uplift", n_out, lines)?,
                laid_lengths: crate::alloc::zeros2("run output: laid lengths", n_out, lines)?,
                connector_tensions: crate::alloc::zeros2("run output: connector tensions", n_out, connectors)?,
                elevation: crate::alloc::with_capacity("run output: elevation", if elevation { n_out } else { 0 })?,
            },
            zero: Vec::new(),
        })
    }

    /// Marks the force components that are identically zero for the run (`zero[c]` for
    /// component c of [`Output::forces`]): their buffers, zeroed from the start, are left
    /// unwritten. The caller guarantees that every sample of such a component is 0 (a sign of
    /// zero aside).
    pub fn with_zero_components(mut self, zero: Vec<bool>) -> Self {
        self.zero = zero;
        self
    }
}

/// Rows r, r + 1, .. of a standard-layout array := the rows of src (row-major, as many rows as
/// it holds): one slice copy (this runs at every output step, or once per block).
#[inline]
fn put(arr: &mut Array2<f64>, r: usize, src: &[f64]) {
    let w = arr.ncols();
    if w == 0 {
        return;
    }
    match arr.as_slice_mut() {
        Some(flat) => flat[r * w..r * w + src.len()].copy_from_slice(src),
        None => src.chunks_exact(w).enumerate().for_each(|(q, row)| arr.row_mut(r + q).assign(&ArrayView1::from(row))),
    }
}

impl Recorder for SeriesRecorder {
    /// One copy per series: the lines' and connectors' series have no columns in a linear run.
    fn record_block(&mut self, b: &Block) -> bool {
        let (out, r) = (&mut self.out, b.index);
        out.time.extend_from_slice(b.time);
        put(&mut out.y, r, b.y);
        put(&mut out.v, r, b.v);
        put(&mut out.a, r, b.a);
        for (c, ((_, arr), comp)) in out.forces.iter_mut().zip(b.forces).enumerate() {
            if let Some(comp) = comp.filter(|_| !self.zero.get(c).copied().unwrap_or(false)) {
                put(arr, r, comp);
            }
        }
        if let Some(e) = b.elevation {
            out.elevation.extend_from_slice(e);
        }
        true
    }

    fn record(&mut self, s: &Sample) {
        let (out, r) = (&mut self.out, s.index);
        out.time.push(s.t);
        put(&mut out.y, r, s.y);
        put(&mut out.v, r, s.v);
        put(&mut out.a, r, s.a);
        for (c, ((_, arr), comp)) in out.forces.iter_mut().zip(s.forces).enumerate() {
            if !self.zero.get(c).copied().unwrap_or(false) {
                put(arr, r, comp);
            }
        }
        put(&mut out.tensions, r, s.tensions);
        put(&mut out.anchor_tensions, r, s.anchor_tensions);
        put(&mut out.anchor_uplift, r, s.anchor_uplift);
        put(&mut out.laid_lengths, r, s.laid_lengths);
        put(&mut out.connector_tensions, r, s.connector_tensions);
        if let Some(e) = s.elevation {
            out.elevation.push(e);
        }
    }
}
