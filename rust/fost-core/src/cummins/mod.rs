//! Time-domain integration of the Cummins equation.
//!
//! The equation of motion of linear seakeeping in the time domain (Cummins 1962, *The impulse
//! response function and ship motions*, Schiffstechnik 9; thesis eq. 2.44), extended by the
//! non-linear loads of a moored body:
//!
//! $$ (M + A_\infty)\,\ddot x + \int_0^t K(t-s)\,\dot x(s)\,ds + D_1 \dot x + D_2 |\dot x| \dot x
//!    + C x = F_\text{exc}(t) + F_\text{moor}(x) + F_\text{conn}(x, \dot x) + F_\text{ext} $$
//!
//! integrated by the classical fourth-order Runge-Kutta method at a fixed step `dt`.
//!
//! [`run`] is the entry point of every run: it marches from the initial state
//! ([`march`]), or starts from the periodic steady state found by shooting ([`shooting`]) when a
//! load holds only there ([`load::Load::periodic`]). Its [`Probe`] cancels and follows it.
//!
//! # Design: prepare once, run many
//! [`System`] is the immutable, `Send + Sync` prepared system (mass inverse, matrices, the
//! radiation kernel resampled to the step and transformed for the partitioned FFT, or the
//! state-space realisation, moorings, connectors, extra loads). [`run`] is a pure function of a
//! `&System` and one wave realisation ([`Forcing`]); it owns all per-run state, so many runs can
//! share one `System` across threads (`simulate_many`).
//!
//! # Radiation
//! * [`Radiation::Convolution`]: the memory integral mu(t) = int_0^t K(t-s) v(s) ds by the
//!   trapezoid rule on the step grid, evaluated at every RK stage with the newest (partial)
//!   interval taken from the stage's own velocity (see [`memory`]). Cost per step is
//!   O(B + L/B) per non-zero DOF pair for a kernel of L lags (direct sum over the first B lags,
//!   uniformly partitioned overlap-save FFT for the rest, once per block of B steps).
//! * [`Radiation::StateSpace`]: z' = A z + B v, mu = C z + D v (see [`statespace`]), the states
//!   stepped inside the body's RK4 step by exponential time differencing (Cox & Matthews
//!   2002, ETDRK4, with the linear part on the states only: the body's stages stay RK4's), exact
//!   for the states' own decay, fourth order (see the private `etd` module).
//!
//! # Linear systems
//! When no force is non-linear (no mooring springs or connectors, whose geometry is exact, no
//! quadratic damping, no extra loads) and the radiation is a state-space realisation or absent,
//! the step is done in closed form: one product with the step matrix of the same method, RK4 with
//! the exponential weights for the radiation states (see the private `propagator` module),
//! the same answer to rounding
//! ([`System::is_linear`] tells which path a system takes).
//!
//! # Extension points (used by the sloshing tanks)
//! 1. **Augmented generalised coordinates.** The system's coordinates are
//!    `y = [x (n hull DOFs, 6 per body), q (m extra coordinates)]`. The mass, linear damping and
//!    stiffness matrices given to [`SystemSpec`] are `(n + m) x (n + m)`: the hull's `M + A_inf`,
//!    `D1`, `C` in the top-left `n x n` block plus any tank contributions (e.g. sloshing modes as
//!    oscillators coupled to the hull through off-diagonal mass and stiffness terms). Radiation,
//!    excitation, moorings, connectors and quadratic damping act on the first `n` coordinates only.
//! 2. **Extra loads.** Anything implementing [`load::Load`] can be added to a system
//!    ([`SystemSpec::loads`]). For each run, [`load::Load::start`] makes a per-run
//!    [`load::LoadRun`] which is asked for its force at every RK stage (stage time, step index,
//!    stage fraction, the stage's coordinates and velocities) and is told each accepted step
//!    (time, coordinates, velocities, accelerations) through [`load::LoadRun::accepted`], so it
//!    can keep whatever history it needs; the run's velocity history before t = 0
//!    ([`RunSpec::history`]) reaches it in [`load::LoadContext::history`]. A load that holds
//!    only in a periodic steady state (the two-sided internal-liquid kernel of the thesis) says
//!    so with [`load::Load::periodic`], and [`run`] then shoots for that state. Its force
//!    (n + m entries) is part of the output.
//!    From Python, a binding that builds a `SystemSpec` with loads wraps the prepared system with
//!    `CumminsSystem::from_system` (rust/fost-py/src/cummins.rs); `fost.Body.prepare` builds the
//!    load-free system.

pub mod catenary;
pub mod coupled;
pub mod entry;
mod etd;
pub mod forced;
pub mod geometry;
pub mod integrate;
pub mod load;
pub mod memory;
mod modal;
pub mod mooring;
pub mod output;
pub mod probe;
mod propagator;
pub mod record;
pub mod shooting;
pub mod source;
pub mod statespace;
pub mod system;
mod trig;

pub use catenary::CatenaryLine;
pub use entry::run;
pub use integrate::{march, run_into, Forcing, RunSpec};
pub use load::{Accepted, Load, LoadRun, Periodicity, Stage};
pub use memory::MemoryKernel;
pub use mooring::{Connector, Spring};
pub use output::{matrix_force, Output};
pub use probe::Probe;
pub use record::{Block, Recorder, Sample, SeriesRecorder};
pub use source::{DriftSource, ForcingSource, SeaSource};
pub use statespace::StateSpaceRadiation;
pub use system::{Radiation, System, SystemSpec};

#[cfg(test)]
mod tests;
