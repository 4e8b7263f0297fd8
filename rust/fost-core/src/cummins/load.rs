//! Extra loads on the augmented system (the extension point through which the sloshing tanks
//! add their forces).
//!
//! A [`Load`] is part of the immutable [`crate::cummins::System`] (shared by many runs); for each
//! run it makes a mutable [`LoadRun`] that holds the run's own state and history.

use crate::error::Result;
use ndarray::ArrayView2;

/// One Runge-Kutta stage, as seen by a load.
#[derive(Debug, Clone, Copy)]
pub struct Stage<'a> {
    /// Stage time in s (t_k, t_k + dt/2 or t_k + dt).
    pub t: f64,
    /// Index k of the step this stage belongs to (the step from t_k to t_k + dt).
    pub step: usize,
    /// Stage position inside the step as a fraction of dt: 0, 0.5 or 1.
    pub fraction: f64,
    /// Stage coordinates y = [x, q] (n + m).
    pub y: &'a [f64],
    /// Stage velocities y' (n + m).
    pub v: &'a [f64],
}

/// One accepted step (the state at t_{k+1}, after the RK4 update).
#[derive(Debug, Clone, Copy)]
pub struct Accepted<'a> {
    /// Index of the new time point (k + 1); the initial state is reported with index 0.
    pub index: usize,
    /// Time in s.
    pub t: f64,
    /// Coordinates y (n + m).
    pub y: &'a [f64],
    /// Velocities y' (n + m).
    pub v: &'a [f64],
    /// Accelerations y'' (n + m) at the previous step point's stage 1 (for `index` k: the
    /// acceleration at t_k; the acceleration at t_{k+1} follows with the next call).
    pub a_previous: &'a [f64],
}

/// What a run tells a load when it starts.
#[derive(Debug, Clone, Copy)]
pub struct LoadContext<'a> {
    /// Number of hull DOFs n.
    pub n: usize,
    /// Number of extra coordinates m.
    pub m: usize,
    /// Time step in s.
    pub dt: f64,
    /// Number of steps of the run.
    pub n_steps: usize,
    /// The hull velocities before t = 0, (N, n) at t = -N dt, .., -dt (the run's
    /// [`crate::cummins::RunSpec::history`]), for loads that read the past; None: rest.
    pub history: Option<ArrayView2<'a, f64>>,
}

/// What a load whose runs have a periodic steady state only declares (a two-sided kernel, which
/// needs the future: [`crate::slosh::periodic`]): such a system's runs start from that steady
/// state, found by shooting ([`crate::cummins::shooting`]), which needs these two facts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Periodicity {
    /// Steps per period N_P (the period is N_P dt).
    pub steps: usize,
    /// The hull DOFs whose velocity history over the last period the load reads.
    pub history_dofs: Vec<usize>,
}

/// An extra load: prepared once, `Send + Sync`, shared by every run of a system.
pub trait Load: Send + Sync {
    /// Name of the force component in the output (e.g. `"slosh"`).
    fn name(&self) -> &str;
    /// Make the per-run state.
    fn start(&self, ctx: &LoadContext) -> Result<Box<dyn LoadRun + '_>>;
    /// Some when the load holds only in a periodic steady state (its runs then start from it,
    /// [`crate::cummins::run`]); None (the default) for a causal load.
    fn periodic(&self) -> Option<Periodicity> {
        None
    }
}

/// The per-run state of a [`Load`].
pub trait LoadRun: Send {
    /// Add this load's generalised force (n + m entries) at one RK stage to `f`.
    fn force(&mut self, stage: &Stage, f: &mut [f64]);
    /// Called once with the initial state (index 0) and after every accepted step; an error
    /// stops the run (e.g. an external model that failed to advance).
    fn accepted(&mut self, _step: &Accepted) -> Result<()> {
        Ok(())
    }
}
