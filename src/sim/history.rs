//! Time histories at a held frequency from rest: displacements, velocities, relative
//! velocities, friction forces and the energy audit.

use std::f64::consts::TAU;

use super::dynamics::{Any, Layout, Pair, Star};
use super::integrator::{Energy, Integrator};
use super::period::{SimError, check_finite};
use super::shape::Shaped;
use super::snapshot::Snapshot;
use super::study::{Study, fraction, rk4_system};
use crate::model::channel::{EnergyTerm, Read};
use crate::model::excitation::Chirp;
use crate::model::params::{ParamError, Params};
use crate::model::system::System;
use crate::{build_by_shape, by_shape};

/// One written sample of a time history: the state (read its fields directly, `s.t_s`,
/// `s.y_m`, …) and the energy audit.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSample {
    /// Time, phase, displacements, velocities, relative velocities and contact forces.
    pub state: Snapshot,
    /// Energy audit.
    pub energy: Energy,
}

impl std::ops::Deref for TimeSample {
    type Target = Snapshot;

    fn deref(&self) -> &Snapshot {
        &self.state
    }
}

impl TimeSample {
    /// The value of a time channel's `read`; `None` where the sample has no such body or
    /// contact (or for a point read).
    pub fn read(&self, read: Read) -> Option<f64> {
        let s = &self.state;
        let e = &self.energy;
        match read {
            Read::Displacement(i) => s.y_m.get(i).copied(),
            Read::Velocity(i) => s.v_m_s.get(i).copied(),
            Read::RelativeVelocity(i) => s.vrel_m_s.get(i).copied(),
            Read::FrictionForce(i) => s.g_n.get(i).copied(),
            Read::Energy(term) => Some(match term {
                EnergyTerm::Input => e.input_j,
                EnergyTerm::Viscous => e.viscous_j,
                EnergyTerm::Friction => e.friction_j,
                EnergyTerm::Stored => e.stored_j,
            }),
            _ => None,
        }
    }

    /// The sample of a state and the energy audit of an integrator that keeps it (as a
    /// [`TimeHistory`]'s does).
    fn of(state: Snapshot, energy: Option<Energy>) -> Self {
        TimeSample {
            state,
            energy: energy.expect("time histories are integrated with the energy audit"),
        }
    }
}

fn integrator<L: Layout>(sys: &System, h: f64, chirp: Chirp) -> Integrator<L> {
    Integrator::new(sys, h, chirp)
}

/// A time-history run: samples every `decimate` steps, starting at t = 0; a [`Study`] and an
/// iterator of samples.
#[derive(Debug, Clone)]
pub struct TimeHistory {
    integrator: Shaped<Integrator<Pair>, Integrator<Star>, Integrator<Any>>,
    total_steps: u64,
    steps_done: u64,
    decimate: u64,
    started: bool,
    failed: bool,
}

impl TimeHistory {
    /// Holds `p`'s start frequency (or the rpm frequency) for `duration`. Validates `p`.
    pub fn new(p: &Params) -> Result<Self, ParamError> {
        let system = rk4_system(p)?;
        let (f, _) = p.frequency_range_hz();
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: TAU * f,
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        Ok(TimeHistory {
            integrator: build_by_shape!(system, integrator(&system, p.dt_s, chirp)),
            total_steps: (p.duration_s / p.dt_s).round() as u64,
            steps_done: 0,
            decimate: p.decimate,
            started: false,
            failed: false,
        })
    }

    /// Contact states now (meaningful for stick laws).
    pub fn modes(&self) -> Vec<super::dynamics::ContactState> {
        by_shape!(&self.integrator, it => it.modes().to_vec())
    }

    fn sample(&self) -> TimeSample {
        by_shape!(&self.integrator, it => TimeSample::of(Snapshot::of(it), it.energy()))
    }

    /// The next sample: the start, then every `decimate` steps (fewer at the end).
    fn next_sample(&mut self) -> Option<Result<TimeSample, SimError>> {
        if self.failed {
            return None;
        }
        if !self.started {
            self.started = true;
            return Some(Ok(self.sample()));
        }
        if self.steps_done >= self.total_steps {
            return None;
        }
        let n = self.decimate.min(self.total_steps - self.steps_done);
        by_shape!(&mut self.integrator, it => for _ in 0..n { it.step() });
        self.steps_done += n;
        let s = self.sample();
        let friction = by_shape!(&self.integrator, it => it.dynamics().friction);
        let f_hz = by_shape!(&self.integrator, it => it.omega_rad_s()) / TAU;
        if let Err(e) = check_finite(&s.y_m, s.t_s, f_hz, &friction) {
            self.failed = true;
            return Some(Err(e));
        }
        Some(Ok(s))
    }
}

impl Study for TimeHistory {
    type Point = TimeSample;

    /// Budgets are rounded up to whole samples of `decimate` steps.
    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(TimeSample)) -> Result<(), SimError> {
        let mut spent = 0;
        while spent < budget && !self.is_finished() {
            let before = self.steps_done;
            match self.next_sample() {
                Some(Ok(s)) => emit(s),
                Some(Err(e)) => return Err(e),
                None => break,
            }
            spent += (self.steps_done - before).max(1);
        }
        Ok(())
    }

    fn progress(&self) -> f64 {
        fraction(self.steps_done, self.total_steps)
    }

    fn is_finished(&self) -> bool {
        self.failed || (self.started && self.steps_done >= self.total_steps)
    }

    fn snapshot(&self) -> Option<Snapshot> {
        Some(by_shape!(&self.integrator, it => Snapshot::of(it)))
    }
}

impl Iterator for TimeHistory {
    type Item = Result<TimeSample, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        self.next_sample()
    }
}
