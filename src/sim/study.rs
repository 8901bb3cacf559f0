//! Studies: *how* a system is solved. Each study (sweep, stepped-sine steady state, time
//! history) yields typed points, reports its progress, and is pulled by a front end in budgets
//! of work it chooses (RK4 steps for the time-domain studies); it can be dropped at any moment.
//! Headless runs of whole studies are in [`super::run`].

use super::period::SimError;
use super::snapshot::Snapshot;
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
    fn run_to_end(self) -> Result<Vec<Self::Point>, SimError>
    where
        Self: Sized,
    {
        self.run_observed(u64::MAX, &mut |_| {})
    }

    /// [`Study::run_to_end`] in budgets of `budget`, telling `on_progress` the fraction done
    /// after each.
    fn run_observed(
        mut self,
        budget: u64,
        on_progress: &mut dyn FnMut(f64),
    ) -> Result<Vec<Self::Point>, SimError>
    where
        Self: Sized,
    {
        let mut out = Vec::new();
        while !self.is_finished() {
            self.advance(budget, &mut |p| out.push(p))?;
            on_progress(self.progress());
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

/// The system of `p` for the RK4 studies: `p` validated, and the step `dt` checked against the
/// system's linearised eigenvalues.
pub fn rk4_system(p: &Params) -> Result<crate::model::System, ParamError> {
    p.validate()?;
    let system = crate::model::topology::build(p);
    crate::model::stability::check_step(&system, p.dt_s)?;
    Ok(system)
}

/// Fraction `done` of `total` units of work, 1 for an empty study.
pub(crate) fn fraction(done: u64, total: u64) -> f64 {
    if total == 0 {
        1.0
    } else {
        done as f64 / total as f64
    }
}

/// The iterator step of a study that yields points from `run` (up to a budget of work, `None`
/// while the budget ran out before a point): runs until the next point, the end or an error.
pub(crate) fn next_point<S: Study, P>(
    study: &mut S,
    run: impl Fn(&mut S, u64) -> Result<Option<P>, SimError>,
) -> Option<Result<P, SimError>> {
    while !study.is_finished() {
        match run(study, u64::MAX) {
            Ok(Some(p)) => return Some(Ok(p)),
            Ok(None) => {}
            Err(e) => return Some(Err(e)),
        }
    }
    None
}
