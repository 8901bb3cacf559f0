//! Per-period response measures: amplitude a_i = max |y_i| over each excitation period, the
//! relative displacement amplitude of each contact, and the phase of each response's first
//! harmonic against F1.

use std::f64::consts::TAU;

use super::couple::{Couple, State};

/// Amplitudes and phases over one excitation period (or one held frequency).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodPoint {
    /// Excitation frequency at the middle of the period [Hz].
    pub f_hz: f64,
    /// Time at the end of the period [s].
    pub t_s: f64,
    /// a1, a2, a3: max |y_i| over the period [m] (a3 = 0 for direct contact).
    pub amp_m: [f64; 3],
    /// Max |u_c − u_partner| of each contact over the period [m].
    pub arel_m: [f64; 2],
    /// Phase of each response's first harmonic relative to F1, in (−180°, 180°]
    /// (negative: the response lags the force).
    pub phase_deg: [f64; 3],
}

/// Accumulates one period at a time from the samples after each step.
///
/// With peak refinement on (the steady-state mode), each local maximum of |y| between samples
/// is taken as the vertex of the parabola through its three samples, which removes the
/// dependence of the raw sample maximum on where the samples fall in the period
/// (up to 1 − cos(ωh/2) ≈ 6e-4 at 112 Hz and h = 1e-4 s; after refinement ≈ (ωh)⁴/64).
#[derive(Debug, Clone)]
pub struct PeriodTracker {
    /// The phase [rad] at which the current period ends.
    next_boundary: f64,
    started: bool,
    /// Max over the period of |y1|, |y2|, |y3|, |u1|, |u2| (u: relative displacement).
    peak: [f64; 5],
    c: [f64; 3],
    s: [f64; 3],
    t_first: f64,
    t_last: f64,
    refine: bool,
    /// The two previous samples of the five measures (for refinement).
    prev: [[f64; 5]; 2],
    samples: u64,
}

impl Default for PeriodTracker {
    fn default() -> Self {
        Self::new()
    }
}

impl PeriodTracker {
    /// An empty tracker taking the raw sample maxima.
    pub fn new() -> Self {
        PeriodTracker {
            next_boundary: 0.0,
            started: false,
            peak: [0.0; 5],
            c: [0.0; 3],
            s: [0.0; 3],
            t_first: 0.0,
            t_last: 0.0,
            refine: false,
            prev: [[0.0; 5]; 2],
            samples: 0,
        }
    }

    /// An empty tracker that refines peaks between samples.
    pub fn refined() -> Self {
        PeriodTracker {
            refine: true,
            ..Self::new()
        }
    }

    fn start_period(&mut self, theta: f64, t: f64) {
        self.started = true;
        self.next_boundary = ((theta / TAU).floor() + 1.0) * TAU;
        self.t_first = t;
        self.peak = [0.0; 5];
        self.c = [0.0; 3];
        self.s = [0.0; 3];
    }

    /// Adds the sample at time `t` with phase `theta` (and its cos, sin). Returns the finished
    /// period when `theta` has crossed into the next multiple of 2π. `omega_at` gives ω(t) [rad/s].
    #[inline(always)]
    pub fn observe(
        &mut self,
        couple: &Couple,
        state: &State,
        t: f64,
        theta: f64,
        cos_sin: (f64, f64),
        omega_at: impl Fn(f64) -> f64,
    ) -> Option<PeriodPoint> {
        // θ only grows (ω > 0), so a period ends when θ passes the next multiple of 2π;
        // the floor is taken only then.
        let mut done = None;
        if !self.started {
            self.start_period(theta, t);
        } else if theta >= self.next_boundary {
            done = Some(self.finish(&omega_at));
            self.start_period(theta, t);
        }
        self.t_last = t;
        for i in 0..3 {
            let y = state.y[i];
            self.c[i] += y * cos_sin.0;
            self.s[i] += y * cos_sin.1;
        }
        let q = [
            state.y[0].abs(),
            state.y[1].abs(),
            state.y[2].abs(),
            couple.relative_displacement(state, 0).abs(),
            if couple.contacts > 1 {
                couple.relative_displacement(state, 1).abs()
            } else {
                0.0
            },
        ];
        for j in 0..5 {
            self.peak[j] = self.peak[j].max(q[j]);
        }
        if self.refine {
            if self.samples >= 2 {
                for j in 0..5 {
                    let (a, b, c) = (self.prev[1][j], self.prev[0][j], q[j]);
                    let curvature = 2.0 * b - a - c;
                    if b >= a && b >= c && curvature > 0.0 {
                        let vertex = b + (a - c) * (a - c) / (8.0 * curvature);
                        self.peak[j] = self.peak[j].max(vertex);
                    }
                }
            }
            self.prev[1] = self.prev[0];
            self.prev[0] = q;
            self.samples += 1;
        }
        done
    }

    fn finish(&self, omega_at: &impl Fn(f64) -> f64) -> PeriodPoint {
        let t_mid = 0.5 * (self.t_first + self.t_last);
        PeriodPoint {
            f_hz: omega_at(t_mid) / TAU,
            t_s: self.t_last,
            amp_m: [self.peak[0], self.peak[1], self.peak[2]],
            arel_m: [self.peak[3], self.peak[4]],
            phase_deg: std::array::from_fn(|i| {
                if self.peak[i] == 0.0 {
                    0.0
                } else {
                    (-self.s[i]).atan2(self.c[i]).to_degrees()
                }
            }),
        }
    }
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state became non-finite or grew past any physical bound.
    #[error("the run diverged at t = {t_s:.4} s (f = {f_hz:.4} Hz): {what}; likely cause: {cause}")]
    Diverged {
        /// Time [s].
        t_s: f64,
        /// Excitation frequency [Hz].
        f_hz: f64,
        /// What was seen.
        what: String,
        /// The likely cause.
        cause: String,
    },
}

/// Largest displacement taken as physical [m]: a blade tip does not move a metre.
pub const MAX_PHYSICAL_DISPLACEMENT_M: f64 = 1.0;

/// Checks a finished period for divergence.
pub fn check_finite(p: &PeriodPoint, couple: &Couple) -> Result<(), SimError> {
    for (i, &a) in p.amp_m.iter().enumerate() {
        if !a.is_finite() || a > MAX_PHYSICAL_DISPLACEMENT_M {
            let cause = if couple.friction.rise_s_m() < 0.0 {
                "a falling friction force (rise < 0) feeds energy in; reduce |rise|".to_string()
            } else {
                "the step dt is too large for this system, or the friction slope is too stiff"
                    .to_string()
            };
            return Err(SimError::Diverged {
                t_s: p.t_s,
                f_hz: p.f_hz,
                what: format!("|y{}| reached {a:e} m", i + 1),
                cause,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;

    #[test]
    fn divergence_is_reported_with_time_frequency_and_cause() {
        let couple = Couple::new(&Params::default());
        let mut p = PeriodPoint {
            f_hz: 112.0,
            t_s: 3.5,
            amp_m: [1e-3, 2e-3, 0.0],
            arel_m: [0.0; 2],
            phase_deg: [0.0; 3],
        };
        assert!(check_finite(&p, &couple).is_ok());
        p.amp_m[1] = f64::NAN;
        let msg = check_finite(&p, &couple).unwrap_err().to_string();
        assert!(
            msg.contains("t = 3.5000 s") && msg.contains("|y2|") && msg.contains("likely cause"),
            "{msg}"
        );
        p.amp_m[1] = 2.0;
        assert!(
            check_finite(&p, &couple).is_err(),
            "growth past a metre is not physical"
        );
    }
}
