//! Excitation and elevation rows of the half-step grid made on demand, a chunk at a time, so
//! that a run need not hold its whole realisation ([`ForcingSource`]); the integrator reads
//! them, or the rows of a table, through the crate-private `Rows`. The second-order drift force
//! comes the same way from its own source ([`DriftSource`]), read through a second `Rows`.

use super::integrate::Forcing;
use crate::error::{FostError, Result};
use crate::waves::{ChunkedSynthesis, DriftSynthesis};
use ndarray::{ArrayView1, ArrayViewMut2};

/// Consecutive rows of one run's forcing on the grid t_j = j dt / 2, made when asked.
pub trait ForcingSource: Sync + std::fmt::Debug {
    /// Rows filled per call at most.
    fn chunk(&self) -> usize;
    /// Whether the source gives the wave elevation.
    fn has_elevation(&self) -> bool;
    /// Rows [j0, j0 + rows) of the excitation into `exc` (rows x n, row-major) and of the
    /// elevation into `eta` (rows values; empty without an elevation). rows <= `chunk()`.
    fn fill(&self, j0: usize, rows: usize, exc: &mut [f64], eta: &mut [f64]) -> Result<()>;
}

/// A spectral sea streamed by [`ChunkedSynthesis`]: channel 0 is the elevation, channels
/// 1 ..= n the excitation (the layout of the transfer table `wave.sea` makes in Python).
#[derive(Debug)]
pub struct SeaSource {
    pub synth: ChunkedSynthesis,
}

impl ForcingSource for SeaSource {
    fn chunk(&self) -> usize {
        self.synth.chunk()
    }

    fn has_elevation(&self) -> bool {
        true
    }

    fn fill(&self, j0: usize, rows: usize, exc: &mut [f64], eta: &mut [f64]) -> Result<()> {
        let n = self.synth.channels().saturating_sub(1);
        let shape = |e: ndarray::ShapeError| FostError::input("rows", e.to_string());
        let eta = ArrayViewMut2::from_shape((rows, 1), eta).map_err(shape)?;
        let exc = ArrayViewMut2::from_shape((rows, n), exc).map_err(shape)?;
        self.synth.fill_into(j0, &mut [eta, exc])
    }
}

/// The slow-drift force of one realisation (`crate::waves::drift`), streamed as the run reads
/// it: `fill` writes the drift force (n per row) into `exc`; no elevation.
#[derive(Debug)]
pub struct DriftSource {
    pub synth: DriftSynthesis,
}

impl ForcingSource for DriftSource {
    fn chunk(&self) -> usize {
        self.synth.chunk()
    }

    fn has_elevation(&self) -> bool {
        false
    }

    fn fill(&self, j0: usize, rows: usize, exc: &mut [f64], _eta: &mut [f64]) -> Result<()> {
        self.synth.fill(j0, rows, exc)
    }
}

enum Supply<'a> {
    Table { exc: &'a [f64], eta: ArrayView1<'a, f64> },
    Stream { src: &'a dyn ForcingSource, exc: Vec<f64>, eta: Vec<f64>, start: usize, len: usize, cap: usize },
}

/// The rows the integrator reads: those of the tables, or a window of a source's rows (one
/// buffer of at least a chunk, refilled from the first row asked for when a request leaves
/// it, each fill checked to be finite).
pub(crate) struct Rows<'a> {
    n: usize,
    total: usize,
    zeros: Vec<f64>,
    supply: Supply<'a>,
}

impl<'a> Rows<'a> {
    /// `total` rows of `n` values; a source's window holds at least `min_rows` rows. `exc`:
    /// the excitation table, row-major, when no source is given (empty: none).
    pub(crate) fn new<'f: 'a>(
        forcing: &Forcing<'f>,
        exc: &'a [f64],
        n: usize,
        total: usize,
        min_rows: usize,
    ) -> Result<Self> {
        let (source, elevation): (Option<&'a dyn ForcingSource>, ArrayView1<'a, f64>) =
            (forcing.source, forcing.elevation);
        match source {
            None => Ok(Self { n, total, zeros: vec![0.0; n], supply: Supply::Table { exc, eta: elevation } }),
            Some(src) => {
                if !exc.is_empty() || !elevation.is_empty() {
                    return Err(FostError::input(
                        "excitation",
                        "a streamed forcing takes no excitation or elevation table",
                    ));
                }
                Self::stream(Some(src), n, total, min_rows)
            }
        }
    }

    /// The rows of `source` alone (None: zeros), e.g. the drift force's.
    pub(crate) fn stream(
        source: Option<&'a dyn ForcingSource>,
        n: usize,
        total: usize,
        min_rows: usize,
    ) -> Result<Self> {
        let Some(src) = source else {
            return Ok(Self {
                n,
                total,
                zeros: vec![0.0; n],
                supply: Supply::Table { exc: &[], eta: ArrayView1::from(&[]) },
            });
        };
        if src.chunk() == 0 {
            return Err(FostError::input("chunk", "a forcing source must fill at least one row per call"));
        }
        let cap = src.chunk().max(min_rows).min(total);
        let eta = vec![0.0; if src.has_elevation() { cap } else { 0 }];
        let supply = Supply::Stream { src, exc: vec![0.0; cap * n], eta, start: 0, len: 0, cap };
        Ok(Self { n, total, zeros: vec![0.0; n], supply })
    }

    /// Make rows [j, j + count) readable (clipped to the total).
    pub(crate) fn ensure(&mut self, j: usize, count: usize) -> Result<()> {
        let n = self.n;
        let Supply::Stream { src, exc, eta, start, len, cap } = &mut self.supply else { return Ok(()) };
        let cap = *cap;
        let end = (j + count).min(self.total);
        if j >= *start && end <= *start + *len {
            return Ok(());
        }
        if end - j > cap {
            return Err(FostError::input("rows", format!("{} rows asked at once, the window holds {cap}", end - j)));
        }
        let rows = cap.min(self.total - j);
        let el = src.has_elevation();
        let mut done = 0;
        while done < rows {
            let r = src.chunk().min(rows - done);
            let e = if el { &mut eta[done..done + r] } else { &mut eta[..0] };
            src.fill(j + done, r, &mut exc[(done * n)..(done + r) * n], e)?;
            done += r;
        }
        if !super::integrate::all_finite(&exc[..rows * n])
            || !super::integrate::all_finite(&eta[..if el { rows } else { 0 }])
        {
            return Err(FostError::numerical(
                "forcing source",
                format!("non-finite excitation or elevation in rows {j}..{}", j + rows),
            ));
        }
        (*start, *len) = (j, rows);
        Ok(())
    }

    /// Excitation row j (n values; zeros without excitation), made readable by [`Self::ensure`].
    #[inline(always)]
    pub(crate) fn exc(&self, j: usize) -> &[f64] {
        let n = self.n;
        match &self.supply {
            Supply::Table { exc: [], .. } => &self.zeros,
            Supply::Table { exc, .. } => &exc[j * n..(j + 1) * n],
            Supply::Stream { exc, start, .. } => &exc[(j - start) * n..(j - start + 1) * n],
        }
    }

    /// Elevation at row j, when given.
    #[inline(always)]
    pub(crate) fn eta(&self, j: usize) -> Option<f64> {
        match &self.supply {
            Supply::Table { eta, .. } => (!eta.is_empty()).then(|| eta[j]),
            Supply::Stream { src, eta, start, .. } => src.has_elevation().then(|| eta[j - start]),
        }
    }
}
