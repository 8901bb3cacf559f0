//! Slow linear frequency sweep: ω(t) = ω_start ± accel·t, θ(t) = ω_start t ± accel t²/2, from
//! rest or (`start = steady`) from the periodic steady state at f_start by harmonic balance, so
//! that the first tenth of a hertz is not start-up ripple.

use std::f64::consts::TAU;

use super::dynamics::{Layout, State};
use super::hb::{Hb, HbSettings};
use super::integrator::Integrator;
use super::period::{PeriodPoint, PeriodTracker, SimError, check_finite};
use super::shape::Shaped;
use super::snapshot::Snapshot;
use super::study::{Study, fraction, next_point, rk4_system};
use crate::model::excitation::Chirp;
use crate::model::params::{ParamError, Params};
use crate::model::system::System;
use crate::sim::dynamics::{Any, Pair, Star};
use crate::{build_by_shape, by_shape};

/// The sweep compiled for layout `L`.
#[derive(Debug, Clone)]
struct Core<L: Layout> {
    integrator: Integrator<L>,
    tracker: PeriodTracker<L>,
}

/// A sweep core started from displacements `y0` [m], velocities `v0` [m/s] and contact
/// forces `g0` [N] (empty: from rest).
fn core_from<L: Layout>(sys: &System, h: f64, chirp: Chirp, start: &Start) -> Core<L> {
    let (y0, v0, g0) = start;
    let integrator = if y0.is_empty() {
        Integrator::new(sys, h, chirp)
    } else {
        let layout = L::of(sys).expect("a system of this layout");
        let s = State::from_slices(&layout, y0, v0);
        let may_stick = layout.at_rest(v0);
        Integrator::from_state(sys, h, chirp, s, may_stick.as_ref(), g0)
    };
    Core {
        tracker: PeriodTracker::new(&integrator.dynamics().layout),
        integrator: integrator.without_audit(),
    }
}

/// Where a sweep starts: displacements [m], velocities [m/s] and contact forces [N] of every
/// body and contact (all empty: from rest).
type Start = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The state at t = 0 of the periodic steady state at f_start, by harmonic balance: every
/// body's displacement and velocity, and each contact's force (a Jenkins spring's state).
fn steady_start(p: &Params) -> Result<Start, ParamError> {
    let refuse = |why: String| ParamError::BadValue {
        key: "start".into(),
        value: "steady".into(),
        allowed: format!("{why}; use start = rest"),
    };
    let mut q = p.clone();
    q.f_end_hz = q.f_start_hz;
    let settings = HbSettings {
        stability: false,
        ..HbSettings::of(p)
    };
    let mut hb = Hb::new(&q, settings)?;
    let x = match hb.next() {
        Some(Ok(pt)) => pt.coefficients,
        Some(Err(e)) => return Err(refuse(format!("no steady state at f_start: {e}"))),
        None => return Err(refuse("no steady state at f_start".into())),
    };
    Ok(hb.state_at_zero(&x, p.f_start_hz))
}

impl<L: Layout> Core<L> {
    /// Up to `n` steps, stopping after the first that completes a period.
    #[inline]
    fn run(&mut self, n: u64, done: &mut u64) -> Result<Option<PeriodPoint>, SimError> {
        for _ in 0..n {
            self.integrator.step();
            *done += 1;
            let it = &self.integrator;
            let point = self.tracker.observe(
                it.dynamics(),
                it.state(),
                it.modes(),
                it.time_s(),
                it.theta_rad(),
                it.cos_sin_theta(),
                |t| it.omega_at(t),
            );
            if let Some(p) = point {
                check_finite(&p.amp_m, p.t_s, p.f_hz, &it.dynamics().friction)?;
                return Ok(Some(p));
            }
        }
        Ok(None)
    }
}

/// A sweep in progress. Pull it step by step ([`Sweep::step`]), in budgets ([`Study`]) or a
/// period at a time (as an iterator); it can be dropped at any moment.
#[derive(Debug, Clone)]
pub struct Sweep {
    core: Shaped<Core<Pair>, Core<Star>, Core<Any>>,
    total_steps: u64,
    steps_done: u64,
    failed: bool,
}

impl Sweep {
    /// A sweep over `p`'s frequency range in its direction. Validates `p`.
    pub fn new(p: &Params) -> Result<Self, ParamError> {
        let system = rk4_system(p)?;
        if let Some(rpm) = p.rpm {
            return Err(ParamError::BadValue {
                key: "rpm".into(),
                value: rpm.to_string(),
                allowed: "no rpm in a sweep: rpm fixes the frequency (f = rpm ls / 60); \
                          use mode steady or time"
                    .into(),
            });
        }
        let w_start = TAU * p.f_start_hz;
        let w_end = TAU * p.f_end_hz;
        let alpha = p.direction.sign() * p.accel_rad_s2;
        let duration = (w_end - w_start).abs() / p.accel_rad_s2;
        let total_steps = (duration / p.dt_s).round() as u64;
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: w_start,
            alpha_rad_s2: alpha,
            t0_s: 0.0,
        };
        let start = if p.start_steady {
            steady_start(p)?
        } else {
            Start::default()
        };
        Ok(Sweep {
            core: build_by_shape!(system, core_from(&system, p.dt_s, chirp, &start)),
            total_steps,
            steps_done: 0,
            failed: false,
        })
    }

    /// Steps the whole sweep takes.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// Steps not yet taken.
    pub fn steps_left(&self) -> u64 {
        if self.failed {
            0
        } else {
            self.total_steps - self.steps_done
        }
    }

    /// Time now [s].
    pub fn time_s(&self) -> f64 {
        by_shape!(&self.core, c => c.integrator.time_s())
    }

    /// Excitation frequency now [Hz].
    pub fn frequency_hz(&self) -> f64 {
        by_shape!(&self.core, c => c.integrator.omega_rad_s()) / TAU
    }

    /// The state now, as a [`Snapshot`].
    pub fn snapshot(&self) -> Snapshot {
        by_shape!(&self.core, c => Snapshot::of(&c.integrator))
    }

    /// One RK4 step; returns the period that it completed, if any.
    pub fn step(&mut self) -> Result<Option<PeriodPoint>, SimError> {
        self.run(1)
    }

    /// Up to `n` steps, stopping after the first that completes a period.
    fn run(&mut self, n: u64) -> Result<Option<PeriodPoint>, SimError> {
        let n = n.min(self.steps_left());
        let r = by_shape!(&mut self.core, c => c.run(n, &mut self.steps_done));
        self.failed |= r.is_err();
        r
    }
}

impl Study for Sweep {
    type Point = PeriodPoint;

    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(PeriodPoint)) -> Result<(), SimError> {
        let end = self
            .steps_done
            .saturating_add(budget.min(self.steps_left()));
        while self.steps_done < end {
            if let Some(p) = self.run(end - self.steps_done)? {
                emit(p);
            }
        }
        Ok(())
    }

    fn progress(&self) -> f64 {
        fraction(self.steps_done, self.total_steps)
    }

    fn is_finished(&self) -> bool {
        self.failed || self.steps_done >= self.total_steps
    }

    fn work_left(&self) -> Option<u64> {
        Some(self.steps_left())
    }

    fn snapshot(&self) -> Option<Snapshot> {
        Some(Sweep::snapshot(self))
    }

    fn frequency_hz(&self) -> Option<f64> {
        Some(Sweep::frequency_hz(self))
    }
}

impl Iterator for Sweep {
    type Item = Result<PeriodPoint, SimError>;

    /// Runs to the end of the next excitation period.
    fn next(&mut self) -> Option<Self::Item> {
        next_point(self, |s, n| s.run(n))
    }
}
