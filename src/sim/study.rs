//! Studies: *how* a system is solved. Each study (sweep, stepped-sine steady state, time
//! history) yields typed points, reports its progress, and is pulled by a front end in budgets
//! of work it chooses (RK4 steps for the time-domain studies); it can be dropped at any moment.
//! [`run`] and [`run_family`] are the entry points of headless runs.

use rayon::prelude::*;

use super::history::{TimeHistory, TimeSample};
use super::period::{PeriodPoint, SimError};
use super::snapshot::Snapshot;
use super::steady::{Steady, SteadyPoint};
use super::sweep::Sweep;
use crate::model::params::{ParamError, Params};

/// A solver run in progress, pulled in budgets.
pub trait Study {
    /// What the study yields: response points, or time samples.
    type Point;

    /// Advances by at most `budget` units of work (RK4 steps), passing every finished point to
    /// `emit`. Returns when the budget is spent or the study has finished.
    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(Self::Point)) -> Result<(), SimError>;

    /// Fraction done, 0 to 1.
    fn progress(&self) -> f64;

    /// Whether the study has finished (or failed).
    fn is_finished(&self) -> bool;

    /// Units of work left, when the study knows them in advance (a sweep does).
    fn work_left(&self) -> Option<u64> {
        None
    }

    /// The state of every body now, for studies that integrate in time.
    fn snapshot(&self) -> Option<Snapshot> {
        None
    }

    /// Excitation frequency now [Hz], for studies that move along the frequency.
    fn frequency_hz(&self) -> Option<f64> {
        None
    }

    /// The same study with every point passed through `f` (a steady state drawn as a response
    /// curve, say).
    fn map_points<P>(self, f: fn(Self::Point) -> P) -> MapPoints<Self, P>
    where
        Self: Sized,
    {
        MapPoints { study: self, f }
    }

    /// Runs to the end and collects every point.
    fn run_to_end(mut self) -> Result<Vec<Self::Point>, SimError>
    where
        Self: Sized,
    {
        let mut out = Vec::new();
        while !self.is_finished() {
            self.advance(u64::MAX, &mut |p| out.push(p))?;
        }
        Ok(out)
    }
}

/// A study whose points are mapped by a function (see [`Study::map_points`]).
pub struct MapPoints<S: Study, P> {
    study: S,
    f: fn(S::Point) -> P,
}

impl<S: Study, P> Study for MapPoints<S, P> {
    type Point = P;

    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(P)) -> Result<(), SimError> {
        let f = self.f;
        self.study.advance(budget, &mut |p| emit(f(p)))
    }

    fn progress(&self) -> f64 {
        self.study.progress()
    }

    fn is_finished(&self) -> bool {
        self.study.is_finished()
    }

    fn work_left(&self) -> Option<u64> {
        self.study.work_left()
    }

    fn snapshot(&self) -> Option<Snapshot> {
        self.study.snapshot()
    }

    fn frequency_hz(&self) -> Option<f64> {
        self.study.frequency_hz()
    }
}

/// Which study a headless run performs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyKind {
    /// Slow frequency sweep from rest, one point per excitation period.
    Sweep,
    /// Stepped-sine steady state, one point per frequency.
    Steady,
    /// Time history at the start frequency.
    Time,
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
    }
}

/// Runs `p` as `kind` to the end.
pub fn run(p: &Params, kind: StudyKind) -> Result<RunOutput, RunError> {
    Ok(match kind {
        StudyKind::Sweep => RunOutput::Sweep(Sweep::new(p)?.run_to_end()?),
        StudyKind::Steady => RunOutput::Steady(Steady::new(p)?.run_to_end()?),
        StudyKind::Time => RunOutput::Time(TimeHistory::new(p)?.run_to_end()?),
    })
}

/// Runs the study `start` makes of `p` to the end, with its own typed points.
pub fn run_typed<S: Study>(
    p: &Params,
    start: fn(&Params) -> Result<S, ParamError>,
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

/// Runs every member in parallel; results in member order. `on_done(i)` is called as member
/// `i` finishes (from a worker thread).
pub fn run_family(
    members: &[Params],
    kind: StudyKind,
    on_done: &(dyn Fn(usize) + Sync),
) -> Vec<Result<RunOutput, RunError>> {
    members
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let r = run(p, kind);
            on_done(i);
            r
        })
        .collect()
}

/// The system of `p` for the RK4 studies: `p` validated, and the step `dt` checked against the
/// system's linearised eigenvalues.
pub fn rk4_system(p: &Params) -> Result<crate::model::System, ParamError> {
    p.validate()?;
    let system = crate::model::topology::build(p);
    crate::model::stability::check_step(&system, p.dt_s)?;
    Ok(system)
}
