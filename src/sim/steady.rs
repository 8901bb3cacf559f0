//! Stepped-sine steady state: each frequency is held until the per-period amplitudes settle,
//! starting from the previous frequency's final state.

use crate::model::friction::ContactPeriod;
use std::f64::consts::{FRAC_PI_2, TAU};

use super::dynamics::{Any, BodyBuf, ContactBuf, Layout, Pair, Slots, Star, State};
use super::integrator::Integrator;
use super::period::{PeriodPoint, PeriodTracker, SimError, check_finite};
pub use super::settle::{Rules, SETTLED_WINDOWS, SteadyPoint, WINDOW_PERIODS};
use super::shape::Shaped;
use super::snapshot::Snapshot;
use super::study::{Study, next_point, rk4_system};
use crate::model::excitation::Chirp;
use crate::model::grid;
use crate::model::params::{ParamError, Params};
use crate::model::system::System;
use crate::{build_by_shape, by_shape};

/// The frequencies of a stepped-sine run: f_start to f_end by f_step (both ends included).
pub fn frequency_grid(p: &Params) -> Vec<f64> {
    let (fs, fe) = p.frequency_range_hz();
    grid::inclusive(fs, fe, p.f_step_hz)
}

/// One frequency being held, resumable between budgets.
#[derive(Debug, Clone)]
struct Hold<L: Layout> {
    f_hz: f64,
    tracker: PeriodTracker<L>,
    window: Window<L>,
    strobe: Strobe<L>,
    previous: Option<BodyBuf<L, [f64; 2]>>,
    calm: u32,
    periods: u64,
    last_phase: Vec<f64>,
}

/// The stepped-sine run compiled for layout `L`.
#[derive(Debug, Clone)]
struct Core<L: Layout> {
    integrator: Integrator<L>,
    hold: Option<Hold<L>>,
}

fn core<L: Layout>(sys: &System, h: f64, chirp: Chirp) -> Core<L> {
    Core {
        integrator: Integrator::new(sys, h, chirp).without_audit(),
        hold: None,
    }
}

impl<L: Layout> Core<L> {
    fn start(&mut self, f_hz: f64) {
        let it = &mut self.integrator;
        it.hold_frequency(TAU * f_hz);
        let layout = &it.dynamics().layout;
        self.hold = Some(Hold {
            f_hz,
            tracker: PeriodTracker::refined(layout),
            window: Window::new(layout),
            strobe: Strobe::new(layout, it.state(), it.theta_rad()),
            previous: None,
            calm: 0,
            periods: 0,
            last_phase: vec![0.0; layout.bodies().count()],
        });
    }

    /// Up to `budget` steps of the current hold; the point once the hold has ended.
    fn run(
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
                it.modes(),
                it.time_s(),
                it.theta_rad(),
                it.cos_sin_theta(),
                |_| TAU * f_hz,
            );
            let Some(p) = done else { continue };
            check_finite(&p.amp_m, p.t_s, p.f_hz, &it.dynamics().friction)?;
            h.periods += 1;
            // The first period after a change of frequency is partial: skip it.
            if h.periods == 1 {
                continue;
            }
            h.window.add(&p);
            h.last_phase = p.phase_deg;
            if h.window.count < WINDOW_PERIODS {
                if h.periods >= rules.max_periods {
                    return Ok(Some(self.finish(false)));
                }
                continue;
            }
            if let Some(prev) = &h.previous {
                if h.strobe.relative_change(prev.as_ref()) < rules.tol {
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
            h.window.clear();
        }
        Ok(None)
    }

    fn finish(&mut self, settled: bool) -> SteadyPoint {
        let h = self.hold.take().expect("a hold in progress");
        SteadyPoint {
            point: h
                .window
                .point(h.f_hz, self.integrator.time_s(), h.last_phase),
            periods: h.periods,
            settled,
        }
    }
}

/// A stepped-sine run in progress: a [`Study`], and an iterator of one [`SteadyPoint`] per
/// frequency.
#[derive(Debug, Clone)]
pub struct Steady {
    core: Shaped<Core<Pair>, Core<Star>, Core<Any>>,
    frequencies_hz: Vec<f64>,
    next: usize,
    rules: Rules,
    steps: u64,
    failed: bool,
}

impl Steady {
    /// A stepped-sine run over `p`'s grid. Validates `p`.
    pub fn new(p: &Params) -> Result<Self, ParamError> {
        let system = rk4_system(p)?;
        let frequencies_hz = frequency_grid(p);
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: TAU * frequencies_hz[0],
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        Ok(Steady {
            core: build_by_shape!(system, core(&system, p.dt_s, chirp)),
            frequencies_hz,
            next: 0,
            rules: Rules {
                tol: p.tol,
                max_periods: p.max_periods,
            },
            steps: 0,
            failed: false,
        })
    }

    /// Up to `budget` steps: starts the next frequency if none is held; the point of a hold
    /// that ended.
    fn run(&mut self, budget: u64) -> Result<Option<SteadyPoint>, SimError> {
        let holding = by_shape!(&self.core, c => c.hold.is_some());
        if !holding {
            let f = self.frequencies_hz[self.next];
            self.next += 1;
            by_shape!(&mut self.core, c => c.start(f));
        }
        let rules = self.rules;
        let r = by_shape!(&mut self.core, c => c.run(budget, &mut self.steps, rules));
        self.failed |= r.is_err();
        r
    }

    fn holding(&self) -> bool {
        by_shape!(&self.core, c => c.hold.is_some())
    }
}

impl Study for Steady {
    type Point = SteadyPoint;

    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(SteadyPoint)) -> Result<(), SimError> {
        let start = self.steps;
        while !self.is_finished() && self.steps - start < budget {
            if let Some(p) = self.run(budget - (self.steps - start))? {
                emit(p);
            }
        }
        Ok(())
    }

    /// Frequencies done, plus the one being held counted as half done.
    fn progress(&self) -> f64 {
        let n = self.frequencies_hz.len() as f64;
        let done = self.next as f64 - if self.holding() { 0.5 } else { 0.0 };
        (done / n).clamp(0.0, 1.0)
    }

    fn is_finished(&self) -> bool {
        self.failed || (self.next >= self.frequencies_hz.len() && !self.holding())
    }

    fn snapshot(&self) -> Option<Snapshot> {
        Some(by_shape!(&self.core, c => Snapshot::of(&c.integrator)))
    }

    fn frequency_hz(&self) -> Option<f64> {
        Some(by_shape!(&self.core, c => c.integrator.omega_rad_s()) / TAU)
    }
}

impl From<SteadyPoint> for PeriodPoint {
    /// The steady amplitudes and phases at the held frequency.
    fn from(s: SteadyPoint) -> Self {
        s.point
    }
}

impl Iterator for Steady {
    type Item = Result<SteadyPoint, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        next_point(self, |s, n| s.run(n))
    }
}

/// Stroboscopic samples of the displacements at the excitation phases 0 and π/2 (mod 2π),
/// interpolated between steps by cubic Hermite from y and ẏ (error O(h⁴)). In a periodic steady
/// state they stand still. A decaying transient moves them by a complex factor that never
/// vanishes, whereas the change of a peak amplitude can pause while the transient's phase
/// rotates against the response, which would stop the settling too early.
#[derive(Debug)]
struct Strobe<L: Layout> {
    prev: State<L>,
    prev_theta: f64,
    /// (y at θ ≡ 0, y at θ ≡ π/2) of each body [m].
    z: BodyBuf<L, [f64; 2]>,
}

impl<L: Layout> Clone for Strobe<L> {
    fn clone(&self) -> Self {
        Strobe {
            prev: self.prev.clone(),
            prev_theta: self.prev_theta,
            z: self.z.clone(),
        }
    }
}

impl<L: Layout> Strobe<L> {
    fn new(layout: &L, s: &State<L>, theta: f64) -> Self {
        Strobe {
            prev: s.clone(),
            prev_theta: theta,
            z: layout.bodies().buf([0.0; 2]),
        }
    }

    fn update(&mut self, s: &State<L>, theta: f64, h: f64) {
        let n = s.y.as_ref().len();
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
                for j in 0..n {
                    self.z[j][q] = h00 * self.prev.y[j]
                        + h10 * h * self.prev.v[j]
                        + h01 * s.y[j]
                        + h11 * h * s.v[j];
                }
            }
        }
        self.prev.assign(s);
        self.prev_theta = theta;
    }

    /// Largest change of any body's strobe point against `prev`, relative to the largest one.
    fn relative_change(&self, prev: &[[f64; 2]]) -> f64 {
        let z = self.z.as_ref();
        let norm = |z: [f64; 2]| z[0].hypot(z[1]);
        let scale = z.iter().map(|&z| norm(z)).fold(0.0, f64::max);
        if scale == 0.0 {
            return 0.0;
        }
        (0..z.len())
            .map(|j| norm([z[j][0] - prev[j][0], z[j][1] - prev[j][1]]))
            .fold(0.0, f64::max)
            / scale
    }
}

/// Maxima over a settling window of periods (and the 2-D contacts' last period).
#[derive(Debug)]
struct Window<L: Layout> {
    amp: BodyBuf<L>,
    arel: ContactBuf<L>,
    contacts: Vec<ContactPeriod>,
    count: u64,
}

impl<L: Layout> Clone for Window<L> {
    fn clone(&self) -> Self {
        Window {
            amp: self.amp.clone(),
            arel: self.arel.clone(),
            contacts: self.contacts.clone(),
            count: self.count,
        }
    }
}

impl<L: Layout> Window<L> {
    fn new(layout: &L) -> Self {
        Window {
            amp: layout.bodies().buf(0.0),
            arel: layout.contacts().buf(0.0),
            contacts: Vec::new(),
            count: 0,
        }
    }

    fn clear(&mut self) {
        self.amp.as_mut().fill(0.0);
        self.arel.as_mut().fill(0.0);
        self.count = 0;
    }

    fn add(&mut self, p: &PeriodPoint) {
        for (a, x) in self.amp.as_mut().iter_mut().zip(&p.amp_m) {
            *a = a.max(*x);
        }
        for (a, x) in self.arel.as_mut().iter_mut().zip(&p.arel_m) {
            *a = a.max(*x);
        }
        self.contacts.clone_from(&p.contacts);
        self.count += 1;
    }

    fn point(&self, f_hz: f64, t_s: f64, phase_deg: Vec<f64>) -> PeriodPoint {
        PeriodPoint {
            f_hz,
            t_s,
            amp_m: self.amp.as_ref().to_vec(),
            arel_m: self.arel.as_ref().to_vec(),
            phase_deg,
            contacts: self.contacts.clone(),
        }
    }
}
