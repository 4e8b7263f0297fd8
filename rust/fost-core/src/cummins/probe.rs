//! What the caller of a run provides while it integrates: a cancellation poll and a progress
//! report ([`Probe`]).

use super::record::{Block, Recorder, Sample};

/// The caller's side of a run: polled for cancellation, told the progress.
///
/// Any `Fn() -> bool + Sync` closure is a probe that cancels when it returns true and ignores
/// the progress (`&|| false`: run to the end, report nothing).
pub trait Probe: Sync {
    /// True once the caller wants the run stopped; it then ends with
    /// [`crate::FostError::Interrupted`]. Polled every few thousand steps and before each of
    /// the shooting's one-period runs.
    fn cancelled(&self) -> bool;
    /// `done` of `total` steps finished (steps of length dt: for a marching run its steps, for
    /// a periodic steady state those of the shooting's one-period runs and of the final run).
    /// `done` never decreases; `total` is a known upper bound that can grow while the shooting
    /// needs more iterations, and equals `done` at the last call. Called at every output sample:
    /// it must be cheap (store into atomics, not call back into an interpreter).
    fn progress(&self, _done: usize, _total: usize) {}
}

impl<F: Fn() -> bool + Sync> Probe for F {
    fn cancelled(&self) -> bool {
        self()
    }
}

/// A probe seen through an offset: the steps of one run of several (the shooting's
/// one-period runs) counted after `before` steps already done, out of `total`.
pub(crate) struct Offset<'a> {
    pub probe: &'a dyn Probe,
    pub before: usize,
    pub total: usize,
}

impl Probe for Offset<'_> {
    fn cancelled(&self) -> bool {
        self.probe.cancelled()
    }

    fn progress(&self, done: usize, _total: usize) {
        self.probe.progress(self.before + done, self.total.max(self.before + done));
    }
}

/// A recorder that reports each sample's step to a probe before passing the sample on.
pub(crate) struct Counted<'a> {
    pub inner: &'a mut dyn Recorder,
    pub probe: &'a dyn Probe,
    /// Steps per output sample and in the whole run.
    pub every: usize,
    pub total: usize,
}

impl Recorder for Counted<'_> {
    fn record(&mut self, s: &Sample) {
        self.inner.record(s);
        self.probe.progress(s.index * self.every, self.total);
    }

    fn record_block(&mut self, b: &Block) -> bool {
        let taken = self.inner.record_block(b);
        if taken {
            // The probe's contract: a report at every output sample.
            (b.index..b.index + b.time.len()).for_each(|i| self.probe.progress(i * self.every, self.total));
        }
        taken
    }
}
