//! Stepped-sine steady state: each frequency is held until the per-period amplitudes settle,
//! starting from the previous frequency's final state.

use std::f64::consts::{FRAC_PI_2, TAU};

use super::couple::{Couple, State};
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
            integrator: Integrator::new(Couple::new(p), p.dt_s, chirp).without_audit(),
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
        let mut tracker = PeriodTracker::refined();
        let mut window = Window::default();
        let mut strobe = Strobe::new(it.state(), it.theta_rad());
        let mut previous: Option<[[f64; 2]; 3]> = None;
        let mut calm = 0;
        let mut periods = 0;
        let mut last_phase;
        loop {
            it.step();
            strobe.update(it.state(), it.theta_rad(), it.step_s());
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
                if strobe.relative_change(&prev) < self.tol {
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
            previous = Some(strobe.z);
            window = Window::default();
        }
        Ok(SteadyPoint {
            point: window.point(f_hz, it.time_s(), last_phase),
            periods,
            settled: false,
        })
    }
}

/// Stroboscopic samples of the displacements at the excitation phases 0 and π/2 (mod 2π),
/// interpolated between steps by cubic Hermite from y and ẏ (error O(h⁴)). In a periodic steady
/// state they stand still. A decaying transient moves them by a complex factor that never
/// vanishes, whereas the change of a peak amplitude can pause while the transient's phase
/// rotates against the response, which would stop the settling too early.
#[derive(Debug, Clone, Copy)]
struct Strobe {
    prev: State,
    prev_theta: f64,
    /// (y at θ ≡ 0, y at θ ≡ π/2) of each body [m].
    z: [[f64; 2]; 3],
}

impl Strobe {
    fn new(s: &State, theta: f64) -> Self {
        Strobe {
            prev: *s,
            prev_theta: theta,
            z: [[0.0; 2]; 3],
        }
    }

    fn update(&mut self, s: &State, theta: f64, h: f64) {
        for (q, phase) in [0.0, FRAC_PI_2].into_iter().enumerate() {
            let before = ((self.prev_theta - phase) / TAU).floor();
            let after = ((theta - phase) / TAU).floor();
            if after > before {
                let target = after * TAU + phase;
                let u = (target - self.prev_theta) / (theta - self.prev_theta);
                let (u2, u3) = (u * u, u * u * u);
                let (h00, h10, h01, h11) = (
                    2.0 * u3 - 3.0 * u2 + 1.0,
                    u3 - 2.0 * u2 + u,
                    -2.0 * u3 + 3.0 * u2,
                    u3 - u2,
                );
                for j in 0..3 {
                    self.z[j][q] = h00 * self.prev.y[j]
                        + h10 * h * self.prev.v[j]
                        + h01 * s.y[j]
                        + h11 * h * s.v[j];
                }
            }
        }
        self.prev = *s;
        self.prev_theta = theta;
    }

    /// Largest change of any body's strobe point against `prev`, relative to the largest one.
    fn relative_change(&self, prev: &[[f64; 2]; 3]) -> f64 {
        let norm = |z: [f64; 2]| z[0].hypot(z[1]);
        let scale = self.z.iter().map(|&z| norm(z)).fold(0.0, f64::max);
        if scale == 0.0 {
            return 0.0;
        }
        (0..3)
            .map(|j| norm([self.z[j][0] - prev[j][0], self.z[j][1] - prev[j][1]]))
            .fold(0.0, f64::max)
            / scale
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
