//! Per-period response measures: amplitude a_i = max |y_i| over each excitation period, the
//! relative displacement amplitude of each contact, and the phase of each response's first
//! harmonic against F1; under the 2-D law each contact's normal-load range and the shares of
//! the period it sticks, slips and is open (by samples).

use std::f64::consts::TAU;

use crate::model::channel::Read;
use crate::model::friction::{ContactPeriod, Friction, Normal};

use super::dynamics::{
    BodyBuf, ContactBuf, ContactKind, ContactState, Dynamics, Layout, Slots, State,
};

/// Amplitudes and phases over one excitation period (or one held frequency).
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodPoint {
    /// Excitation frequency at the middle of the period [Hz].
    pub f_hz: f64,
    /// Time at the end of the period [s].
    pub t_s: f64,
    /// a_i: max |y_i| over the period, one per body [m].
    pub amp_m: Vec<f64>,
    /// Max |u_a − u_b| of each contact over the period [m].
    pub arel_m: Vec<f64>,
    /// Phase of each body's first harmonic relative to F1, in (−180°, 180°]
    /// (negative: the response lags the force).
    pub phase_deg: Vec<f64>,
    /// Under the 2-D law, each contact's normal-load range and shares of the period stuck,
    /// slipping and open; empty under the other laws.
    pub contacts: Vec<ContactPeriod>,
}

impl PeriodPoint {
    /// The value of a point channel's `read` for a model of `blades` blades; `None` where
    /// the point has no such body or contact.
    pub fn read(&self, read: Read, blades: usize) -> Option<f64> {
        read.of_point(
            &self.amp_m,
            &self.arel_m,
            &self.phase_deg,
            &self.contacts,
            blades,
        )
    }
}

/// Accumulates one period at a time from the samples after each step.
///
/// With peak refinement on (the steady-state mode), each local maximum of |y| between samples
/// is taken as the vertex of the parabola through its three samples, which removes the
/// dependence of the raw sample maximum on where the samples fall in the period
/// (up to 1 − cos(ωh/2) ≈ 6e-4 at 112 Hz and h = 1e-4 s; after refinement ≈ (ωh)⁴/64).
#[derive(Debug)]
pub struct PeriodTracker<L: Layout> {
    /// The phase [rad] at which the current period ends.
    next_boundary: f64,
    started: bool,
    /// Max over the period of |y_i| and of |u_c| (u: relative displacement).
    peak_y: BodyBuf<L>,
    peak_u: ContactBuf<L>,
    c: BodyBuf<L>,
    s: BodyBuf<L>,
    t_first: f64,
    t_last: f64,
    refine: bool,
    /// The two previous samples of |y| and |u| (for refinement).
    prev_y: [BodyBuf<L>; 2],
    prev_u: [ContactBuf<L>; 2],
    samples: u64,
    /// The 2-D contacts' normal-load ranges and counts of samples stuck, slipping and open
    /// this period (empty under the other laws).
    contacts: Vec<ContactCount>,
}

/// A 2-D contact's normal-load range and its samples per state over the period so far.
#[derive(Debug, Clone, Copy)]
struct ContactCount {
    normal_min_n: f64,
    normal_max_n: f64,
    /// Samples stuck, slipping, open.
    states: [u64; 3],
}

impl ContactCount {
    const EMPTY: ContactCount = ContactCount {
        normal_min_n: f64::INFINITY,
        normal_max_n: f64::NEG_INFINITY,
        states: [0; 3],
    };
}

impl<L: Layout> Clone for PeriodTracker<L> {
    fn clone(&self) -> Self {
        PeriodTracker {
            next_boundary: self.next_boundary,
            started: self.started,
            peak_y: self.peak_y.clone(),
            peak_u: self.peak_u.clone(),
            c: self.c.clone(),
            s: self.s.clone(),
            t_first: self.t_first,
            t_last: self.t_last,
            refine: self.refine,
            prev_y: self.prev_y.clone(),
            prev_u: self.prev_u.clone(),
            samples: self.samples,
            contacts: self.contacts.clone(),
        }
    }
}

/// Raises `peak` to the vertex of the parabola through three samples a, b, c that peak at b.
#[inline(always)]
fn refine_peak(peak: &mut f64, a: f64, b: f64, c: f64) {
    let curvature = 2.0 * b - a - c;
    if b >= a && b >= c && curvature > 0.0 {
        let vertex = b + (a - c) * (a - c) / (8.0 * curvature);
        *peak = peak.max(vertex);
    }
}

/// Takes the sample `q` into `peak`, refined by the parabola through the two samples before
/// it (`before`, `last`) when `refine`; shifts `q` into them when `keep`.
#[inline(always)]
fn track_peak(peak: &mut f64, before: &mut f64, last: &mut f64, q: f64, keep: bool, refine: bool) {
    *peak = peak.max(q);
    if refine {
        refine_peak(peak, *before, *last, q);
    }
    if keep {
        *before = *last;
        *last = q;
    }
}

impl<L: Layout> PeriodTracker<L> {
    /// An empty tracker of the bodies and contacts of `layout` taking the raw sample maxima.
    pub fn new(layout: &L) -> Self {
        let (nb, nc) = (layout.bodies(), layout.contacts());
        PeriodTracker {
            next_boundary: 0.0,
            started: false,
            peak_y: nb.buf(0.0),
            peak_u: nc.buf(0.0),
            c: nb.buf(0.0),
            s: nb.buf(0.0),
            t_first: 0.0,
            t_last: 0.0,
            refine: false,
            prev_y: [nb.buf(0.0), nb.buf(0.0)],
            prev_u: [nc.buf(0.0), nc.buf(0.0)],
            samples: 0,
            contacts: Vec::new(),
        }
    }

    /// An empty tracker that refines peaks between samples.
    pub fn refined(layout: &L) -> Self {
        PeriodTracker {
            refine: true,
            ..Self::new(layout)
        }
    }

    fn start_period(&mut self, theta: f64, t: f64) {
        self.started = true;
        self.next_boundary = ((theta / TAU).floor() + 1.0) * TAU;
        self.t_first = t;
        for x in [
            self.peak_y.as_mut(),
            self.peak_u.as_mut(),
            self.c.as_mut(),
            self.s.as_mut(),
        ] {
            x.fill(0.0);
        }
        self.contacts.fill(ContactCount::EMPTY);
    }

    /// Adds the sample at time `t` with phase `theta` (and its cos, sin) and contact modes
    /// `modes`. Returns the finished period when `theta` has crossed into the next multiple of
    /// 2π. `omega_at` gives ω(t) [rad/s].
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn observe(
        &mut self,
        dynamics: &Dynamics<L>,
        state: &State<L>,
        modes: &[ContactState],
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
        if let ContactKind::Contact2d(_, n) = dynamics.kind {
            self.count_contacts(dynamics, state, modes, &n);
        }
        if self.refine {
            self.take::<true>(dynamics, state, cos_sin);
            self.samples += 1;
        } else {
            self.take::<false>(dynamics, state, cos_sin);
        }
        done
    }

    /// Takes the sample into the period's sums and peaks, refined between samples (`KEEP`: the
    /// tracker keeps the two previous samples for it).
    #[inline(always)]
    fn take<const KEEP: bool>(&mut self, dynamics: &Dynamics<L>, state: &State<L>, cs: (f64, f64)) {
        let refine = KEEP && self.samples >= 2;
        let [y1, y0] = &mut self.prev_y;
        for i in 0..dynamics.bodies() {
            let y = state.y[i];
            self.c[i] += y * cs.0;
            self.s[i] += y * cs.1;
            let peak = &mut self.peak_y[i];
            track_peak(peak, &mut y1[i], &mut y0[i], y.abs(), KEEP, refine);
        }
        let [u1, u0] = &mut self.prev_u;
        for c in 0..dynamics.contacts() {
            let q = dynamics.relative_displacement(state, c).abs();
            track_peak(&mut self.peak_u[c], &mut u1[c], &mut u0[c], q, KEEP, refine);
        }
    }

    /// Takes a 2-D law's sample into each contact's normal-load range and state counts.
    #[inline(never)]
    fn count_contacts(
        &mut self,
        dynamics: &Dynamics<L>,
        state: &State<L>,
        modes: &[ContactState],
        n: &Normal,
    ) {
        let nc = dynamics.contacts();
        if self.contacts.len() != nc {
            self.contacts = vec![ContactCount::EMPTY; nc];
        }
        for (c, count) in self.contacts.iter_mut().enumerate() {
            let load = n.load(dynamics.ft[c], dynamics.relative_displacement(state, c));
            count.normal_min_n = count.normal_min_n.min(load);
            count.normal_max_n = count.normal_max_n.max(load);
            let k = match modes[c] {
                ContactState::Stick => 0,
                ContactState::Slip(_) => 1,
                ContactState::Open => 2,
            };
            count.states[k] += 1;
        }
    }

    fn finish(&self, omega_at: &impl Fn(f64) -> f64) -> PeriodPoint {
        let t_mid = 0.5 * (self.t_first + self.t_last);
        let peak_y = self.peak_y.as_ref();
        PeriodPoint {
            f_hz: omega_at(t_mid) / TAU,
            t_s: self.t_last,
            amp_m: peak_y.to_vec(),
            arel_m: self.peak_u.as_ref().to_vec(),
            phase_deg: (0..peak_y.len())
                .map(|i| {
                    if peak_y[i] == 0.0 {
                        0.0
                    } else {
                        (-self.s[i]).atan2(self.c[i]).to_degrees()
                    }
                })
                .collect(),
            contacts: self
                .contacts
                .iter()
                .map(|c| {
                    let total = c.states.iter().sum::<u64>().max(1) as f64;
                    ContactPeriod {
                        normal_min_n: c.normal_min_n,
                        normal_max_n: c.normal_max_n,
                        stick: c.states[0] as f64 / total,
                        slip: c.states[1] as f64 / total,
                        open: c.states[2] as f64 / total,
                    }
                })
                .collect(),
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
    /// A continuation could not go on.
    #[error("the continuation stopped at f = {f_hz:.4} Hz: {why}")]
    Stopped {
        /// Frequency of the last point [Hz].
        f_hz: f64,
        /// Why.
        why: String,
    },
}

/// Largest displacement taken as physical [m]: a blade tip does not move a metre.
pub const MAX_PHYSICAL_DISPLACEMENT_M: f64 = 1.0;

/// The likely cause of a divergence under `friction`, in words.
pub fn divergence_cause(friction: &Friction) -> &'static str {
    if friction.rise_s_m() < 0.0 {
        "a falling friction force (rise < 0) feeds energy in; reduce |rise|"
    } else {
        "the step dt is too large for this system, or the friction slope is too stiff"
    }
}

/// Checks displacements (or their amplitudes) `y` [m] at time `t_s` and frequency `f_hz`
/// for divergence: non-finite, or past [`MAX_PHYSICAL_DISPLACEMENT_M`].
pub fn check_finite(y: &[f64], t_s: f64, f_hz: f64, friction: &Friction) -> Result<(), SimError> {
    match y
        .iter()
        .enumerate()
        .find(|(_, a)| !a.is_finite() || a.abs() > MAX_PHYSICAL_DISPLACEMENT_M)
    {
        None => Ok(()),
        Some((i, a)) => Err(SimError::Diverged {
            t_s,
            f_hz,
            what: format!("|y{}| reached {:e} m", i + 1, a.abs()),
            cause: divergence_cause(friction).to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;

    #[test]
    fn divergence_is_reported_with_time_frequency_and_cause() {
        let friction = Params::default().friction();
        let check = |a: &[f64]| check_finite(a, 3.5, 112.0, &friction);
        let mut amp = vec![1e-3, 2e-3, 0.0];
        assert!(check(&amp).is_ok());
        amp[1] = f64::NAN;
        let msg = check(&amp).unwrap_err().to_string();
        assert!(
            msg.contains("t = 3.5000 s") && msg.contains("|y2|") && msg.contains("likely cause"),
            "{msg}"
        );
        amp[1] = 2.0;
        assert!(check(&amp).is_err(), "growth past a metre is not physical");
    }
}
