//! Stepped-sine steady state: each frequency is held until the per-period amplitudes settle,
//! starting from the previous frequency's final state.

use std::f64::consts::TAU;

use super::couple::Couple;
use super::integrator::Integrator;
use super::period::{PeriodPoint, PeriodTracker, SimError, check_finite};
use crate::model::excitation::Chirp;
use crate::model::params::{ParamError, Params};

/// Periods per settling window: amplitudes are the maxima over a window.
pub const WINDOW_PERIODS: u64 = 10;
/// Consecutive windows whose change must stay below the tolerance.
pub const SETTLED_WINDOWS: u32 = 3;

/// The steady response at one held frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyPoint {
    /// Amplitudes over the last window (max over its periods) and the last period's phases.
    pub point: PeriodPoint,
    /// Periods held at this frequency.
    pub periods: u64,
    /// Whether the amplitudes settled within the tolerance before the cap on periods.
    pub settled: bool,
}

/// A stepped-sine run in progress; an iterator of one [`SteadyPoint`] per frequency.
#[derive(Debug, Clone)]
pub struct Steady {
    integrator: Integrator,
    frequencies_hz: Vec<f64>,
    next: usize,
    tol: f64,
    max_periods: u64,
    failed: bool,
}

/// The frequencies of a stepped-sine run: f_start to f_end by f_step (both ends included).
pub fn frequency_grid(p: &Params) -> Vec<f64> {
    let (fs, fe) = p.frequency_range_hz();
    let n = ((fe - fs).abs() / p.f_step_hz + 1e-9).floor() as usize;
    let sign = if fe >= fs { 1.0 } else { -1.0 };
    (0..=n)
        .map(|i| fs + sign * i as f64 * p.f_step_hz)
        .collect()
}

impl Steady {
    /// A stepped-sine run over `p`'s grid. Validates `p`.
    pub fn new(p: &Params) -> Result<Self, ParamError> {
        p.validate()?;
        let frequencies_hz = frequency_grid(p);
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: TAU * frequencies_hz[0],
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        Ok(Steady {
            integrator: Integrator::new(Couple::new(p), p.dt_s, chirp),
            frequencies_hz,
            next: 0,
            tol: p.tol,
            max_periods: p.max_periods,
            failed: false,
        })
    }

    /// The frequencies [Hz] this run visits.
    pub fn frequencies_hz(&self) -> &[f64] {
        &self.frequencies_hz
    }

    /// The integrator (state, time, energy).
    pub fn integrator(&self) -> &Integrator {
        &self.integrator
    }

    fn hold(&mut self, f_hz: f64) -> Result<SteadyPoint, SimError> {
        let it = &mut self.integrator;
        it.hold_frequency(TAU * f_hz);
        let mut tracker = PeriodTracker::new();
        let mut window = Window::default();
        let mut previous: Option<Window> = None;
        let mut calm = 0;
        let mut periods = 0;
        let mut last_phase;
        loop {
            it.step();
            let done = tracker.observe(
                it.couple(),
                it.state(),
                it.time_s(),
                it.theta_rad(),
                it.cos_sin_theta(),
                |_| TAU * f_hz,
            );
            let Some(p) = done else { continue };
            check_finite(&p, it.couple())?;
            periods += 1;
            // The first period after a change of frequency is partial: skip it.
            if periods == 1 {
                continue;
            }
            window.add(&p);
            last_phase = p.phase_deg;
            if window.count < WINDOW_PERIODS {
                if periods >= self.max_periods {
                    break;
                }
                continue;
            }
            if let Some(prev) = previous {
                if window.relative_change(&prev) < self.tol {
                    calm += 1;
                } else {
                    calm = 0;
                }
            }
            let settled = calm >= SETTLED_WINDOWS;
            if settled || periods >= self.max_periods {
                return Ok(SteadyPoint {
                    point: window.point(f_hz, it.time_s(), last_phase),
                    periods,
                    settled,
                });
            }
            previous = Some(window);
            window = Window::default();
        }
        Ok(SteadyPoint {
            point: window.point(f_hz, it.time_s(), last_phase),
            periods,
            settled: false,
        })
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Window {
    amp: [f64; 3],
    arel: [f64; 2],
    count: u64,
}

impl Window {
    fn add(&mut self, p: &PeriodPoint) {
        for i in 0..3 {
            self.amp[i] = self.amp[i].max(p.amp_m[i]);
        }
        for c in 0..2 {
            self.arel[c] = self.arel[c].max(p.arel_m[c]);
        }
        self.count += 1;
    }

    /// Largest relative change of any amplitude against `prev`, relative to the largest amplitude.
    fn relative_change(&self, prev: &Window) -> f64 {
        let scale = self
            .amp
            .iter()
            .chain(&self.arel)
            .copied()
            .fold(0.0, f64::max);
        if scale == 0.0 {
            return 0.0;
        }
        let mut worst: f64 = 0.0;
        for i in 0..3 {
            worst = worst.max((self.amp[i] - prev.amp[i]).abs());
        }
        for c in 0..2 {
            worst = worst.max((self.arel[c] - prev.arel[c]).abs());
        }
        worst / scale
    }

    fn point(&self, f_hz: f64, t_s: f64, phase_deg: [f64; 3]) -> PeriodPoint {
        PeriodPoint {
            f_hz,
            t_s,
            amp_m: self.amp,
            arel_m: self.arel,
            phase_deg,
        }
    }
}

impl Iterator for Steady {
    type Item = Result<SteadyPoint, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed || self.next >= self.frequencies_hz.len() {
            return None;
        }
        let f = self.frequencies_hz[self.next];
        self.next += 1;
        let r = self.hold(f);
        self.failed = r.is_err();
        Some(r)
    }
}
