//! Slow linear frequency sweep from rest: ω(t) = ω_start ± accel·t, θ(t) = ω_start t ± accel t²/2.

use std::f64::consts::TAU;

use super::couple::Couple;
use super::integrator::Integrator;
use super::period::{PeriodPoint, PeriodTracker, SimError, check_finite};
use crate::model::excitation::Chirp;
use crate::model::params::{ParamError, Params};

/// A sweep in progress. Pull it step by step ([`Sweep::step`]) or a period at a time (as an
/// iterator); it can be dropped at any moment.
#[derive(Debug, Clone)]
pub struct Sweep {
    integrator: Integrator,
    tracker: PeriodTracker,
    total_steps: u64,
    steps_done: u64,
    failed: bool,
}

impl Sweep {
    /// A sweep over `p`'s frequency range in its direction. Validates `p`.
    pub fn new(p: &Params) -> Result<Self, ParamError> {
        p.validate()?;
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
        Ok(Sweep {
            integrator: Integrator::new(Couple::new(p), p.dt_s, chirp).without_audit(),
            tracker: PeriodTracker::new(),
            total_steps,
            steps_done: 0,
            failed: false,
        })
    }

    /// The integrator (state, time, energy).
    pub fn integrator(&self) -> &Integrator {
        &self.integrator
    }

    /// Steps the whole sweep takes.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// Fraction done, 0 to 1.
    pub fn progress(&self) -> f64 {
        if self.total_steps == 0 {
            1.0
        } else {
            self.steps_done as f64 / self.total_steps as f64
        }
    }

    /// Whether the sweep has reached its end frequency (or failed).
    pub fn is_finished(&self) -> bool {
        self.failed || self.steps_done >= self.total_steps
    }

    /// Excitation frequency now [Hz].
    pub fn frequency_hz(&self) -> f64 {
        self.integrator.omega_rad_s() / TAU
    }

    /// One RK4 step; returns the period that it completed, if any.
    #[inline]
    pub fn step(&mut self) -> Result<Option<PeriodPoint>, SimError> {
        if self.is_finished() {
            return Ok(None);
        }
        self.integrator.step();
        self.steps_done += 1;
        let it = &self.integrator;
        let t = it.time_s();
        let done = self.tracker.observe(
            it.couple(),
            it.state(),
            t,
            it.theta_rad(),
            it.cos_sin_theta(),
            |t| it.omega_at(t),
        );
        if let Some(Err(e)) = done.as_ref().map(|p| check_finite(p, it.couple())) {
            self.failed = true;
            return Err(e);
        }
        Ok(done)
    }
}

impl Iterator for Sweep {
    type Item = Result<PeriodPoint, SimError>;

    /// Runs to the end of the next excitation period.
    fn next(&mut self) -> Option<Self::Item> {
        while !self.is_finished() {
            match self.step() {
                Ok(Some(p)) => return Some(Ok(p)),
                Ok(None) => {}
                Err(e) => return Some(Err(e)),
            }
        }
        None
    }
}
