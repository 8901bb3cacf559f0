//! Runs of one parameter set in any mode, and families of runs in parallel on all cores.

use rayon::prelude::*;

use super::history::{TimeHistory, TimeSample};
use super::period::{PeriodPoint, SimError};
use super::steady::{Steady, SteadyPoint};
use super::sweep::Sweep;
use crate::model::params::{ParamError, Params};

/// What a run computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunMode {
    /// Slow frequency sweep from rest, one point per excitation period.
    Sweep,
    /// Stepped-sine steady state, one point per frequency.
    Steady,
    /// Time history at the start frequency.
    Time,
}

/// The result of one run.
#[derive(Debug, Clone)]
pub enum RunOutput {
    /// Per-period points of a sweep.
    Sweep(Vec<PeriodPoint>),
    /// Per-frequency steady points.
    Steady(Vec<SteadyPoint>),
    /// Decimated time samples.
    Time(Vec<TimeSample>),
}

/// Why a run did not complete.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// Bad parameters.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The simulation diverged.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Checks that `p` can be run in `mode` (parameters, and the solver's own limits such as the
/// RK4 step), without running it.
pub fn check(p: &Params, mode: RunMode) -> Result<(), ParamError> {
    match mode {
        RunMode::Sweep => Sweep::new(p).map(|_| ()),
        RunMode::Steady => Steady::new(p).map(|_| ()),
        RunMode::Time => TimeHistory::new(p).map(|_| ()),
    }
}

/// Runs `p` in `mode` to the end.
pub fn run(p: &Params, mode: RunMode) -> Result<RunOutput, RunError> {
    Ok(match mode {
        RunMode::Sweep => RunOutput::Sweep(Sweep::new(p)?.collect::<Result<_, _>>()?),
        RunMode::Steady => RunOutput::Steady(Steady::new(p)?.collect::<Result<_, _>>()?),
        RunMode::Time => RunOutput::Time(TimeHistory::new(p)?.collect::<Result<_, _>>()?),
    })
}

/// Runs every member in parallel; results in member order. `on_done(i)` is called as member
/// `i` finishes (from a worker thread).
pub fn run_family(
    members: &[Params],
    mode: RunMode,
    on_done: &(dyn Fn(usize) + Sync),
) -> Vec<Result<RunOutput, RunError>> {
    members
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let r = run(p, mode);
            on_done(i);
            r
        })
        .collect()
}
