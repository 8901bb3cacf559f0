//! The steady state of a reproduced curve: the harmonic-balance curve with its stability and
//! refined peaks, and the stepped-sine steady state (the time integrator held at one frequency
//! until it settles) as an independent cross-check at a few frequencies per figure.

use crate::model::params::{Direction, Params};
use crate::sim::hb::{HARMONIC_SHARE_WARNING, Hb, HbPoint, HbSettings};
use crate::sim::run::{RunError, run_typed};
use crate::sim::{PeriodPoint, Steady};

use super::{Peak, hb_peaks};
use crate::figure::responses;

/// How `reproduce` finds the steady state: harmonic-balance settings for the curves, and the
/// settling rules of the stepped-sine cross-check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyPlan {
    /// Harmonics, samples per period, stability.
    pub hb: HbSettings,
    /// Settling tolerance of a stepped-sine hold (the engine's `tol`).
    pub tol: f64,
    /// Cap on periods per held frequency (the engine's `max_periods`).
    pub max_periods: u64,
}

impl SteadyPlan {
    /// The plan of `reproduce`: the default harmonic balance, with stability; stepped sine held
    /// to 1e-5.
    pub const FULL: SteadyPlan = SteadyPlan {
        hb: HbSettings {
            harmonics: 7,
            samples: 1024,
            stability: true,
        },
        tol: 1e-5,
        max_periods: 6000,
    };
    /// A cheap plan for tests (`--quick`): fewer harmonics and samples, a loose hold.
    pub const QUICK: SteadyPlan = SteadyPlan {
        hb: HbSettings {
            harmonics: 3,
            samples: 256,
            stability: true,
        },
        tol: 1e-3,
        max_periods: 400,
    };

    /// The plan in words, for the reports.
    pub fn text(&self) -> String {
        format!(
            "Steady state by harmonic balance: odd harmonics 1 … {}, {} time samples per period, \
             pseudo-arclength continuation over each figure's band, stability of every point \
             from the Floquet multipliers of one period; peaks refined by the parabola through \
             the highest point and its neighbours. Cross-check: the stepped sine (the time \
             integrator held at one frequency until the stroboscopic amplitudes change by less \
             than {:e} over {} windows, at most {} periods) at a few frequencies of each figure.",
            self.hb.harmonics,
            self.hb.samples,
            self.tol,
            crate::sim::steady::SETTLED_WINDOWS,
            self.max_periods
        )
    }
}

/// The harmonic-balance steady state of one curve.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyCurve {
    /// The points in continuation order (up to where it stopped, if it did).
    pub points: Vec<HbPoint>,
    /// Peak of each response, refined at fixed frequency between points.
    pub peaks: [Peak; 3],
    /// Points found unstable.
    pub unstable: usize,
    /// Points whose highest harmonic holds more than [`HARMONIC_SHARE_WARNING`] of the energy.
    pub under_resolved: usize,
    /// Why the continuation stopped before the band's end, with the frequency.
    pub stopped: Option<String>,
}

impl SteadyCurve {
    /// The points' amplitudes as period points, in continuation order.
    pub fn period_points(&self) -> Vec<PeriodPoint> {
        self.points.iter().map(|p| p.point.clone()).collect()
    }

    /// Whether each point is stable (true where stability was not computed).
    pub fn stable_flags(&self) -> Vec<bool> {
        self.points
            .iter()
            .map(|p| p.stable != Some(false))
            .collect()
    }
}

/// Solves the steady-state curve of `p` over its band (upwards, whatever `p`'s direction).
/// A continuation that stops early keeps its points and says why in [`SteadyCurve::stopped`].
pub fn steady_curve(p: &Params, settings: HbSettings) -> Result<SteadyCurve, RunError> {
    steady_curve_observed(p, settings, &mut |_| {})
}

/// [`steady_curve`], telling `on_progress` the fraction of the band done after every point.
pub fn steady_curve_observed(
    p: &Params,
    settings: HbSettings,
    on_progress: &mut dyn FnMut(f64),
) -> Result<SteadyCurve, RunError> {
    let mut q = p.clone();
    let (lo, hi) = p.frequency_range_hz();
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    q.direction = Direction::Up;
    q.f_start_hz = lo;
    q.f_end_hz = hi;
    let hb = Hb::new(&q, settings)?;
    let solver = hb.clone().without_stability();
    let (points, stopped) = hb.trace(on_progress);
    let stopped = stopped.map(|e| e.to_string());
    Ok(SteadyCurve {
        peaks: hb_peaks(&q, &solver, &points),
        unstable: points.iter().filter(|p| p.stable == Some(false)).count(),
        under_resolved: points
            .iter()
            .filter(|p| p.top_harmonic_share > HARMONIC_SHARE_WARNING)
            .count(),
        points,
        stopped,
    })
}

/// One frequency at which the harmonic balance is checked against the stepped sine.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossCheck {
    /// Index of the curve in its figure.
    pub curve: usize,
    /// Frequency [Hz].
    pub f_hz: f64,
    /// The three panel responses by harmonic balance [m].
    pub hb_m: [f64; 3],
    /// The same with twice the harmonics (2H + 1) and four times the samples: how far the
    /// harmonic balance is from converged in H [m].
    pub hb_fine_m: [f64; 3],
    /// The same by the stepped sine [m].
    pub stepped_m: [f64; 3],
    /// Periods the stepped sine held.
    pub periods: u64,
    /// Whether the stepped sine settled within its tolerance.
    pub settled: bool,
}

impl CrossCheck {
    /// Largest relative difference of the blades' amplitudes a1, a2, (hb − stepped)/stepped.
    pub fn blade_difference(&self) -> f64 {
        largest((0..2).map(|k| rel(self.hb_m[k], self.stepped_m[k])))
    }

    /// Largest relative change of the blades' amplitudes from H to 2H + 1 harmonics.
    pub fn blade_refinement(&self) -> f64 {
        largest((0..2).map(|k| rel(self.hb_m[k], self.hb_fine_m[k])))
    }
}

/// The value of largest magnitude (0 for none).
fn largest(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0, |a: f64, d| if d.abs() > a.abs() { d } else { a })
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 { a - b } else { (a - b) / b }
}

/// The frequencies of a figure's cross-check: for its first and last curves, the steady peak of
/// a1 and the point halfway from the band's start to it (off resonance).
pub fn check_frequencies(curves: &[(&Params, &SteadyCurve)]) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    let last = curves.len().saturating_sub(1);
    let picks: Vec<usize> = if last == 0 { vec![0] } else { vec![0, last] };
    for i in picks {
        let Some((p, c)) = curves.get(i) else {
            continue;
        };
        let (lo, hi) = p.frequency_range_hz();
        let lo = lo.min(hi);
        let f_peak = c.peaks[0].f_hz;
        if f_peak <= 0.0 {
            continue;
        }
        out.push((i, f_peak));
        out.push((i, 0.5 * (lo + f_peak)));
    }
    out
}

/// Both steady states of `p` at `f_hz`: harmonic balance at that one frequency (started from
/// the linear guesses, as any single-frequency solve) and the stepped sine held there.
pub fn cross_check(
    p: &Params,
    curve: usize,
    f_hz: f64,
    plan: &SteadyPlan,
) -> Result<CrossCheck, RunError> {
    let mut q = p.clone();
    q.direction = Direction::Up;
    q.f_start_hz = f_hz;
    q.f_end_hz = f_hz;
    q.f_step_hz = 1.0;
    q.tol = plan.tol;
    q.max_periods = plan.max_periods;
    let settings = HbSettings {
        stability: false,
        ..plan.hb
    };
    let fine = HbSettings {
        harmonics: 2 * settings.harmonics + 1,
        samples: 4 * settings.samples,
        ..settings
    };
    let hb = run_typed(&q, |q| Hb::new(q, settings))?;
    let hb_fine = run_typed(&q, |q| Hb::new(q, fine))?;
    let stepped = run_typed(&q, Steady::new)?;
    let (Some(h), Some(hf), Some(s)) = (hb.first(), hb_fine.first(), stepped.first()) else {
        return Err(RunError::Sim(crate::sim::period::SimError::Stopped {
            f_hz,
            why: "no point at the cross-check frequency".into(),
        }));
    };
    let base = p;
    Ok(CrossCheck {
        curve,
        f_hz,
        hb_m: responses(base, &h.point),
        hb_fine_m: responses(base, &hf.point),
        stepped_m: responses(base, &s.point),
        periods: s.periods,
        settled: s.settled,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_linear_curve_peaks_at_the_closed_form() {
        // Ft = 0: each blade a linear oscillator; the peak is F0/(b·sqrt(k/m − b²/4m²)) at
        // ω² = k/m − b²/2m².
        let p = Params {
            ft_n: [0.0, 0.0],
            f_start_hz: 111.5,
            f_end_hz: 113.5,
            ..Params::default()
        };
        let c = steady_curve(&p, SteadyPlan::FULL.hb).unwrap();
        let (m, k, b) = (p.mass_kg[0], p.stiffness_n_m[0], p.damping_ns_m[0]);
        let want = crate::model::samples::linear_peak_m(m, k, b, p.f0_n);
        let f_want = crate::model::samples::linear_peak_hz(m, k, b);
        for k in 0..2 {
            let rel = (c.peaks[k].a_m - want).abs() / want;
            assert!(
                rel < 1e-4,
                "a{}: {} vs {want} ({rel:.1e})",
                k + 1,
                c.peaks[k].a_m
            );
            assert!((c.peaks[k].f_hz - f_want).abs() < 1e-3);
        }
        assert_eq!(c.unstable, 0);
        assert!(c.stopped.is_none());
    }

    #[test]
    fn cross_check_frequencies_cover_first_and_last_curve() {
        let p = Params::default();
        let c = SteadyCurve {
            points: Vec::new(),
            peaks: [Peak {
                f_hz: 112.5,
                a_m: 1e-3,
            }; 3],
            unstable: 0,
            under_resolved: 0,
            stopped: None,
        };
        let f = check_frequencies(&[(&p, &c), (&p, &c), (&p, &c)]);
        let curves: Vec<usize> = f.iter().map(|x| x.0).collect();
        assert_eq!(curves, vec![0, 0, 2, 2]);
        let lo = p.frequency_range_hz().0;
        assert!((f[1].1 - 0.5 * (lo + 112.5)).abs() < 1e-12);
    }
}
