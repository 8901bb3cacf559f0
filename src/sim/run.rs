//! Headless runs: a parameter set solved by one study to the end, and families of them in
//! parallel on all cores. The entry points of the CLI and the reports.

use rayon::prelude::*;

use super::hb::{Hb, HbPoint, HbSettings};
use super::history::{TimeHistory, TimeSample};
use super::period::{PeriodPoint, SimError};
use super::steady::{Steady, SteadyPoint};
use super::study::Study;
use super::sweep::Sweep;
use crate::model::params::{ParamError, Params};

/// Which study a headless run performs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyKind {
    /// Slow frequency sweep from rest, one point per excitation period.
    Sweep,
    /// Stepped-sine steady state, one point per frequency.
    Steady,
    /// Time history at the start frequency.
    Time,
    /// Harmonic balance with continuation over the band, one point per continuation step.
    Hb,
}

/// The result of one run, typed by its study.
#[derive(Debug, Clone)]
pub enum RunOutput {
    /// Per-period points of a sweep.
    Sweep(Vec<PeriodPoint>),
    /// Per-frequency steady points.
    Steady(Vec<SteadyPoint>),
    /// Decimated time samples.
    Time(Vec<TimeSample>),
    /// Harmonic-balance points in continuation order, and why the continuation stopped early
    /// (if it did: the points are those it had).
    Hb {
        /// The points.
        points: Vec<HbPoint>,
        /// The reason it stopped before the band's end.
        stopped: Option<SimError>,
    },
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

/// Checks that `p` can be run as `kind` (parameters, and the solver's own limits such as the
/// RK4 step), without running it.
pub fn check(p: &Params, kind: StudyKind) -> Result<(), ParamError> {
    match kind {
        StudyKind::Sweep => Sweep::new(p).map(|_| ()),
        StudyKind::Steady => Steady::new(p).map(|_| ()),
        StudyKind::Time => TimeHistory::new(p).map(|_| ()),
        StudyKind::Hb => Hb::new(p, HbSettings::of(p)).map(|_| ()),
    }
}

/// Runs `p` as `kind` to the end.
pub fn run(p: &Params, kind: StudyKind) -> Result<RunOutput, RunError> {
    run_observed(p, kind, &mut |_| {})
}

/// RK4 steps between two progress reports of a time-stepping study (a few milliseconds of a
/// couple, a fraction of a second of a large ring).
const STEPS_PER_REPORT: u64 = 50_000;

/// [`run`], telling `on_progress` the fraction done (0 to 1) as it goes: after every
/// continuation point of a harmonic balance, every [`STEPS_PER_REPORT`] RK4 steps otherwise.
pub fn run_observed(
    p: &Params,
    kind: StudyKind,
    on_progress: &mut dyn FnMut(f64),
) -> Result<RunOutput, RunError> {
    Ok(match kind {
        StudyKind::Sweep => {
            RunOutput::Sweep(Sweep::new(p)?.run_observed(STEPS_PER_REPORT, on_progress)?)
        }
        StudyKind::Steady => {
            RunOutput::Steady(Steady::new(p)?.run_observed(STEPS_PER_REPORT, on_progress)?)
        }
        StudyKind::Time => {
            RunOutput::Time(TimeHistory::new(p)?.run_observed(STEPS_PER_REPORT, on_progress)?)
        }
        StudyKind::Hb => {
            let (points, stopped) = Hb::new(p, HbSettings::of(p))?.trace(on_progress);
            RunOutput::Hb { points, stopped }
        }
    })
}

/// Runs the study `start` makes of `p` to the end, with its own typed points.
pub fn run_typed<S: Study>(
    p: &Params,
    start: impl Fn(&Params) -> Result<S, ParamError>,
) -> Result<Vec<S::Point>, RunError> {
    Ok(start(p)?.run_to_end()?)
}

/// [`run_typed`] on every member in parallel; results in member order.
pub fn run_family_typed<S: Study>(
    members: &[Params],
    start: fn(&Params) -> Result<S, ParamError>,
) -> Vec<Result<Vec<S::Point>, RunError>>
where
    S::Point: Send,
{
    members.par_iter().map(|p| run_typed(p, start)).collect()
}

/// Runs every member in parallel; results in member order. `on_progress(i, fraction)` is
/// called as member `i` advances, with 1 once it has finished (from a worker thread).
pub fn run_family(
    members: &[Params],
    kind: StudyKind,
    on_progress: &(dyn Fn(usize, f64) + Sync),
) -> Vec<Result<RunOutput, RunError>> {
    members
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let r = run_observed(p, kind, &mut |f| on_progress(i, f));
            on_progress(i, 1.0);
            r
        })
        .collect()
}
