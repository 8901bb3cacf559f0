//! Time histories at a held frequency from rest: displacements, velocities, relative
//! velocities, friction forces and the energy audit.

use std::f64::consts::TAU;

use super::couple::Couple;
use super::integrator::{Energy, Integrator};
use super::period::{MAX_PHYSICAL_DISPLACEMENT_M, SimError};
use crate::model::excitation::Chirp;
use crate::model::params::{ParamError, Params};

/// One written sample of a time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSample {
    /// Time [s].
    pub t_s: f64,
    /// Excitation phase θ [rad].
    pub theta_rad: f64,
    /// Displacements [m].
    pub y_m: [f64; 3],
    /// Velocities [m/s].
    pub v_m_s: [f64; 3],
    /// Relative velocity of each contact [m/s].
    pub vrel_m_s: [f64; 2],
    /// Friction force of each contact [N].
    pub g_n: [f64; 2],
    /// Energy audit.
    pub energy: Energy,
}

impl TimeSample {
    /// The sample of `it`'s current state (`it` must keep the energy audit, as a
    /// [`TimeHistory`]'s does).
    fn of(it: &Integrator) -> Self {
        let s = *it.state();
        let cp = it.couple();
        let e = it.eval_now();
        TimeSample {
            t_s: it.time_s(),
            theta_rad: it.theta_rad(),
            y_m: s.y,
            v_m_s: s.v,
            vrel_m_s: [cp.relative_velocity(&s, 0), cp.relative_velocity(&s, 1)],
            g_n: [e.g[0], if cp.contacts > 1 { e.g[1] } else { 0.0 }],
            energy: it
                .energy()
                .expect("time histories are integrated with the energy audit"),
        }
    }
}

/// A time-history run; an iterator of samples every `decimate` steps, starting at t = 0.
#[derive(Debug, Clone)]
pub struct TimeHistory {
    integrator: Integrator,
    total_steps: u64,
    steps_done: u64,
    decimate: u64,
    started: bool,
    failed: bool,
}

impl TimeHistory {
    /// Holds `p`'s start frequency (or the rpm frequency) for `duration`. Validates `p`.
    pub fn new(p: &Params) -> Result<Self, ParamError> {
        p.validate()?;
        let (f, _) = p.frequency_range_hz();
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: TAU * f,
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        Ok(TimeHistory {
            integrator: Integrator::new(Couple::new(p), p.dt_s, chirp),
            total_steps: (p.duration_s / p.dt_s).round() as u64,
            steps_done: 0,
            decimate: p.decimate,
            started: false,
            failed: false,
        })
    }

    /// The integrator.
    pub fn integrator(&self) -> &Integrator {
        &self.integrator
    }
}

impl Iterator for TimeHistory {
    type Item = Result<TimeSample, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        if !self.started {
            self.started = true;
            return Some(Ok(TimeSample::of(&self.integrator)));
        }
        if self.steps_done >= self.total_steps {
            return None;
        }
        let n = self.decimate.min(self.total_steps - self.steps_done);
        for _ in 0..n {
            self.integrator.step();
        }
        self.steps_done += n;
        let s = TimeSample::of(&self.integrator);
        if let Some((i, y)) = s
            .y_m
            .iter()
            .enumerate()
            .find(|(_, y)| !y.is_finite() || y.abs() > MAX_PHYSICAL_DISPLACEMENT_M)
        {
            self.failed = true;
            return Some(Err(SimError::Diverged {
                t_s: s.t_s,
                f_hz: self.integrator.omega_rad_s() / TAU,
                what: format!("|y{}| reached {:e} m", i + 1, y.abs()),
                cause: "the step dt is too large for this system, or the friction slope is too \
                        stiff, or a falling friction force (rise < 0) feeds energy in"
                    .into(),
            }));
        }
        Some(Ok(s))
    }
}
