//! The studies' cores on the dynamically sized path: the per-period tracker, the sweep's core,
//! the stepped-sine hold and its settling measures, with the same rules as their fixed-size
//! counterparts in [`crate::sim::period`], [`crate::sim::sweep`] and [`crate::sim::steady`]
//! (the same arithmetic in the same order, on vectors).

use std::f64::consts::{FRAC_PI_2, TAU};

use super::dynamics::{WideDynamics, WideState};
use super::integrator::WideIntegrator;
use crate::model::excitation::Chirp;
use crate::model::system::System;
use crate::sim::period::{PeriodPoint, SimError, check_finite};
use crate::sim::settle::{Rules, SETTLED_WINDOWS, SteadyPoint, WINDOW_PERIODS};

/// Amplitudes and first-harmonic phases per excitation period (see
/// [`crate::sim::period::PeriodTracker`]).
#[derive(Debug, Clone)]
pub struct WideTracker {
    next_boundary: f64,
    started: bool,
    peak_y: Vec<f64>,
    peak_u: Vec<f64>,
    c: Vec<f64>,
    s: Vec<f64>,
    t_first: f64,
    t_last: f64,
    refine: bool,
    prev_y: [Vec<f64>; 2],
    prev_u: [Vec<f64>; 2],
    samples: u64,
}

fn refine_peak(peak: &mut f64, a: f64, b: f64, c: f64) {
    let curvature = 2.0 * b - a - c;
    if b >= a && b >= c && curvature > 0.0 {
        let vertex = b + (a - c) * (a - c) / (8.0 * curvature);
        *peak = peak.max(vertex);
    }
}

impl WideTracker {
    /// A tracker of `n` bodies and `k` contacts; `refine` takes each peak as the vertex of the
    /// parabola through its three samples.
    pub fn new(n: usize, k: usize, refine: bool) -> Self {
        WideTracker {
            next_boundary: 0.0,
            started: false,
            peak_y: vec![0.0; n],
            peak_u: vec![0.0; k],
            c: vec![0.0; n],
            s: vec![0.0; n],
            t_first: 0.0,
            t_last: 0.0,
            refine,
            prev_y: [vec![0.0; n], vec![0.0; n]],
            prev_u: [vec![0.0; k], vec![0.0; k]],
            samples: 0,
        }
    }

    fn start_period(&mut self, theta: f64, t: f64) {
        self.started = true;
        self.next_boundary = ((theta / TAU).floor() + 1.0) * TAU;
        self.t_first = t;
        for x in [&mut self.peak_y, &mut self.peak_u, &mut self.c, &mut self.s] {
            x.iter_mut().for_each(|v| *v = 0.0);
        }
    }

    /// Adds the sample after a step; the finished period once θ crossed a multiple of 2π.
    pub fn observe(
        &mut self,
        d: &WideDynamics,
        state: &WideState,
        t: f64,
        theta: f64,
        cos_sin: (f64, f64),
        omega_at: impl Fn(f64) -> f64,
    ) -> Option<PeriodPoint> {
        let mut done = None;
        if !self.started {
            self.start_period(theta, t);
        } else if theta >= self.next_boundary {
            done = Some(self.finish(&omega_at));
            self.start_period(theta, t);
        }
        self.t_last = t;
        for (i, &y) in state.y.iter().enumerate() {
            self.c[i] += y * cos_sin.0;
            self.s[i] += y * cos_sin.1;
            let q = y.abs();
            self.peak_y[i] = self.peak_y[i].max(q);
            if self.refine && self.samples >= 2 {
                let (a, b) = (self.prev_y[1][i], self.prev_y[0][i]);
                refine_peak(&mut self.peak_y[i], a, b, q);
            }
            if self.refine {
                self.prev_y[1][i] = self.prev_y[0][i];
                self.prev_y[0][i] = q;
            }
        }
        for c in 0..self.peak_u.len() {
            let q = d.relative_displacement(state, c).abs();
            self.peak_u[c] = self.peak_u[c].max(q);
            if self.refine && self.samples >= 2 {
                let (a, b) = (self.prev_u[1][c], self.prev_u[0][c]);
                refine_peak(&mut self.peak_u[c], a, b, q);
            }
            if self.refine {
                self.prev_u[1][c] = self.prev_u[0][c];
                self.prev_u[0][c] = q;
            }
        }
        if self.refine {
            self.samples += 1;
        }
        done
    }

    fn finish(&self, omega_at: &impl Fn(f64) -> f64) -> PeriodPoint {
        let t_mid = 0.5 * (self.t_first + self.t_last);
        PeriodPoint {
            f_hz: omega_at(t_mid) / TAU,
            t_s: self.t_last,
            amp_m: self.peak_y.clone(),
            arel_m: self.peak_u.clone(),
            phase_deg: (0..self.peak_y.len())
                .map(|i| {
                    if self.peak_y[i] == 0.0 {
                        0.0
                    } else {
                        (-self.s[i]).atan2(self.c[i]).to_degrees()
                    }
                })
                .collect(),
        }
    }
}

/// The sweep on the wide path.
#[derive(Debug, Clone)]
pub struct SweepCore {
    /// The integrator.
    pub integrator: WideIntegrator,
    tracker: WideTracker,
}

impl SweepCore {
    /// A sweep of `sys` from rest.
    pub fn new(sys: &System, h: f64, chirp: Chirp) -> Self {
        SweepCore {
            integrator: WideIntegrator::new(sys, h, chirp).without_audit(),
            tracker: WideTracker::new(sys.dof(), sys.contacts.len(), false),
        }
    }

    /// Up to `n` steps, stopping after the first that completes a period.
    pub fn run(&mut self, n: u64, done: &mut u64) -> Result<Option<PeriodPoint>, SimError> {
        for _ in 0..n {
            self.integrator.step();
            *done += 1;
            let it = &self.integrator;
            let point = self.tracker.observe(
                it.dynamics(),
                it.state(),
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

/// Stroboscopic samples at θ ≡ 0 and π/2 (see the fixed-size `Strobe` in
/// [`crate::sim::steady`]).
#[derive(Debug, Clone)]
struct Strobe {
    prev: WideState,
    prev_theta: f64,
    z: Vec<[f64; 2]>,
}

impl Strobe {
    fn new(s: &WideState, theta: f64) -> Self {
        Strobe {
            prev: s.clone(),
            prev_theta: theta,
            z: vec![[0.0; 2]; s.y.len()],
        }
    }

    fn update(&mut self, s: &WideState, theta: f64, h: f64) {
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
                for j in 0..self.z.len() {
                    self.z[j][q] = h00 * self.prev.y[j]
                        + h10 * h * self.prev.v[j]
                        + h01 * s.y[j]
                        + h11 * h * s.v[j];
                }
            }
        }
        self.prev.y.copy_from_slice(&s.y);
        self.prev.v.copy_from_slice(&s.v);
        self.prev_theta = theta;
    }

    fn relative_change(&self, prev: &[[f64; 2]]) -> f64 {
        let norm = |z: [f64; 2]| z[0].hypot(z[1]);
        let scale = self.z.iter().map(|&z| norm(z)).fold(0.0, f64::max);
        if scale == 0.0 {
            return 0.0;
        }
        (0..self.z.len())
            .map(|j| norm([self.z[j][0] - prev[j][0], self.z[j][1] - prev[j][1]]))
            .fold(0.0, f64::max)
            / scale
    }
}

/// One frequency held on the wide path.
#[derive(Debug, Clone)]
pub struct Hold {
    f_hz: f64,
    tracker: WideTracker,
    amp: Vec<f64>,
    arel: Vec<f64>,
    count: u64,
    strobe: Strobe,
    previous: Option<Vec<[f64; 2]>>,
    calm: u32,
    periods: u64,
    last_phase: Vec<f64>,
}

/// The stepped-sine run on the wide path.
#[derive(Debug, Clone)]
pub struct SteadyCore {
    /// The integrator.
    pub integrator: WideIntegrator,
    /// The frequency being held.
    pub hold: Option<Hold>,
}

impl SteadyCore {
    /// A stepped-sine run of `sys` from rest.
    pub fn new(sys: &System, h: f64, chirp: Chirp) -> Self {
        SteadyCore {
            integrator: WideIntegrator::new(sys, h, chirp).without_audit(),
            hold: None,
        }
    }

    /// Starts holding `f_hz`.
    pub fn start(&mut self, f_hz: f64) {
        let it = &mut self.integrator;
        it.hold_frequency(TAU * f_hz);
        let (n, k) = (it.dynamics().bodies(), it.dynamics().contacts());
        self.hold = Some(Hold {
            f_hz,
            tracker: WideTracker::new(n, k, true),
            amp: vec![0.0; n],
            arel: vec![0.0; k],
            count: 0,
            strobe: Strobe::new(it.state(), it.theta_rad()),
            previous: None,
            calm: 0,
            periods: 0,
            last_phase: vec![0.0; n],
        });
    }

    /// Up to `budget` steps of the hold; its point once it ended.
    pub fn run(
        &mut self,
        budget: u64,
        steps: &mut u64,
        rules: Rules,
    ) -> Result<Option<SteadyPoint>, SimError> {
        let it = &mut self.integrator;
        let h = self.hold.as_mut().expect("a hold in progress");
        let f_hz = h.f_hz;
        for _ in 0..budget {
            it.step();
            *steps += 1;
            h.strobe.update(it.state(), it.theta_rad(), it.step_s());
            let done = h.tracker.observe(
                it.dynamics(),
                it.state(),
                it.time_s(),
                it.theta_rad(),
                it.cos_sin_theta(),
                |_| TAU * f_hz,
            );
            let Some(p) = done else { continue };
            check_finite(&p.amp_m, p.t_s, p.f_hz, &it.dynamics().friction)?;
            h.periods += 1;
            if h.periods == 1 {
                continue;
            }
            for (a, x) in h.amp.iter_mut().zip(&p.amp_m) {
                *a = a.max(*x);
            }
            for (a, x) in h.arel.iter_mut().zip(&p.arel_m) {
                *a = a.max(*x);
            }
            h.count += 1;
            h.last_phase = p.phase_deg;
            if h.count < WINDOW_PERIODS {
                if h.periods >= rules.max_periods {
                    return Ok(Some(self.finish(false)));
                }
                continue;
            }
            if let Some(prev) = &h.previous {
                if h.strobe.relative_change(prev) < rules.tol {
                    h.calm += 1;
                } else {
                    h.calm = 0;
                }
            }
            let settled = h.calm >= SETTLED_WINDOWS;
            if settled || h.periods >= rules.max_periods {
                return Ok(Some(self.finish(settled)));
            }
            h.previous = Some(h.strobe.z.clone());
            h.amp.iter_mut().for_each(|a| *a = 0.0);
            h.arel.iter_mut().for_each(|a| *a = 0.0);
            h.count = 0;
        }
        Ok(None)
    }

    fn finish(&mut self, settled: bool) -> SteadyPoint {
        let h = self.hold.take().expect("a hold in progress");
        SteadyPoint {
            point: PeriodPoint {
                f_hz: h.f_hz,
                t_s: self.integrator.time_s(),
                amp_m: h.amp,
                arel_m: h.arel,
                phase_deg: h.last_phase,
            },
            periods: h.periods,
            settled,
        }
    }
}
