//! The one entry point of a run, [`run`]: it marches a system forward from its initial state,
//! or, when a load of the system holds only in a periodic steady state
//! ([`Load::periodic`](super::load::Load::periodic)), starts the run from that steady state
//! found by shooting ([`super::shooting`]).

use super::integrate::{march, Forcing, RunSpec};
use super::load::Periodicity;
use super::output::Output;
use super::probe::Probe;
use super::shooting::periodic_run;
use super::system::System;
use crate::error::{FostError, Result};

impl System {
    /// What the system's periodic loads declare (their common steps per period, the union of
    /// the hull DOFs whose history they read), or None when every load is causal: its runs
    /// then march from their initial state.
    pub fn periodicity(&self) -> Result<Option<Periodicity>> {
        let mut out: Option<Periodicity> = None;
        for load in &self.spec().loads {
            let Some(p) = load.periodic() else { continue };
            match &mut out {
                None => out = Some(p),
                Some(o) if o.steps == p.steps => o.history_dofs.extend(p.history_dofs),
                Some(o) => {
                    return Err(FostError::input(
                        "loads",
                        format!("periodic loads of {} and {} steps per period", o.steps, p.steps),
                    ))
                }
            }
        }
        if let Some(o) = &mut out {
            o.history_dofs.sort_unstable();
            o.history_dofs.dedup();
        }
        Ok(out)
    }

    /// True when the system's runs start from their periodic steady state (see [`run`]).
    pub fn starts_periodic(&self) -> bool {
        self.spec().loads.iter().any(|l| l.periodic().is_some())
    }
}

/// Integrate one run of `sys` under `forcing` and return its whole output: the entry point of
/// every run.
///
/// A system whose loads are causal marches from the run's initial state
/// ([`super::integrate::march`]: RK4, module docs of `cummins`). A system with a load that holds
/// only in a periodic steady state (the thesis's two-sided internal kernel,
/// [`crate::slosh::periodic::PeriodicKernelLoad`]) has no initial-value problem: its run starts
/// from the periodic steady state, found by shooting ([`super::shooting::periodic_run`]), so
/// it takes no ramp, initial state or history, and its forcing must be periodic with N_P dt.
///
/// `probe` is polled for cancellation and told the progress in steps ([`Probe`]);
/// `&|| false` runs to the end and reports nothing.
pub fn run(sys: &System, forcing: &Forcing, spec: &RunSpec, probe: &dyn Probe) -> Result<Output> {
    let Some(periodic) = sys.periodicity()? else {
        return march(sys, forcing, spec, probe);
    };
    let names: Vec<&str> = sys.spec().loads.iter().filter(|l| l.periodic().is_some()).map(|l| l.name()).collect();
    let given = if spec.ramp != 0.0 {
        Some("ramp")
    } else if spec.y0.iter().chain(&spec.v0).any(|&x| x != 0.0) {
        Some("initial state")
    } else if spec.history.is_some() {
        Some("history")
    } else {
        None
    };
    if let Some(field) = given {
        return Err(FostError::input(
            field,
            format!(
                "the load '{}' holds in a periodic steady state only: the run starts from that state (found by \
                 shooting), so it takes no ramp, x0, v0 or history",
                names.join("', '")
            ),
        ));
    }
    periodic_run(sys, &periodic, forcing, spec.n_steps, spec.output_every, probe)
}
