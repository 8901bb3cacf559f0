//! Fixed-step classic RK4 over a [`Dynamics`], with true stick for the Coulomb laws, Jenkins
//! contacts and a running energy audit: one implementation for every [`Layout`] (the couples'
//! fixed-size arrays and the rings' vectors).
//!
//! **Stick/slip method (event detection with state switching).** Under a stick law every contact
//! is in a mode, slipping in a known sense (force ±Ft, a smooth ODE) or stuck (the bodies it joins
//! move as one, exactly: they get the same acceleration, so their velocities stay bit-for-bit
//! equal and the relative velocity is exactly zero). Within a mode the right-hand side is smooth,
//! so RK4 keeps its order. After each step the event functions are checked: s·v_c for a
//! contact slipping in sense s (it reaches zero when the slip stops) and Ft − |g_c| for a stuck
//! one (it reaches zero when the force needed to stay stuck exceeds Ft). If one went negative,
//! the step is redone from its start: the earliest event time is found by the Illinois
//! (regula falsi) method on re-integrated sub-steps, the state is advanced there, the contact's
//! bodies are given their common (momentum-preserving) velocity, and the new modes are chosen as
//! the solution of the small complementarity problem over the contacts at zero relative velocity
//! (stuck: |g_c| ≤ Ft; slipping: relative acceleration in the slip sense), found by principal
//! pivoting: all of them start stuck, and the first inconsistent one is switched (a stuck one
//! whose force exceeds Ft slips in the sense of that force, a slipping one whose relative
//! acceleration opposes its slip sticks) until none is. The cost grows with the number of such
//! contacts, not with the 3^k combinations; the problem's matrix W M⁻¹ Wᵀ is positive definite,
//! so the consistent set is unique and the pivoting finds it. Contacts stick and slip
//! independently; bodies joined by stuck contacts move as groups (see [`Groups`]). The rest of
//! the step is then integrated in the new modes. Sub-steps use exact trigonometry for the
//! excitation; full steps use the [`Phasor`].
//!
//! **Jenkins contacts** switch without a jump: stick → slip when |kt·(u − w)| reaches Ft,
//! slip → stick, with the anchor w = u ∓ Ft/kt, when the relative velocity reaches zero. The
//! springs' energy ½ g²/kt is part of the stored energy.
//!
//! **Energy audit.** The input work, viscous and friction dissipation are integrated with the same
//! RK4 weights as the state (Simpson's rule on the stage powers), so
//! input = viscous + friction + Δstored holds to the integrator's accuracy; the kinetic energy
//! removed when a contact is snapped to a common velocity is booked as friction dissipation.

use super::dynamics::{
    BodyBuf, CONTACT2D, ContactKind, ContactState, Dynamics, Eval, Groups, JENKINS, Layout, RIGID,
    SMOOTH, Slots, State, contact2d_forces,
};
use crate::model::excitation::{Chirp, Phasor};
use crate::model::system::System;

mod modes;

use modes::{Modes, min_event};

/// Cumulative energies since the start [J].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energy {
    /// Work done by both excitation forces.
    pub input_j: f64,
    /// Energy dissipated by the blades' viscous damping.
    pub viscous_j: f64,
    /// Energy dissipated by friction (never decreases).
    pub friction_j: f64,
    /// Kinetic plus potential energy now.
    pub stored_j: f64,
}

impl Energy {
    /// input − (viscous + friction + stored): zero for a closed audit from rest.
    pub fn residual_j(&self) -> f64 {
        self.input_j - (self.viscous_j + self.friction_j + self.stored_j)
    }
}

/// Events located per step before the rest of a step is finished in the current modes, plus two
/// per contact, since a ring of many contacts has many events per step (each contact switches
/// about four times per period).
const MAX_EVENTS_PER_STEP: usize = 8;
const ROOT_ITERATIONS: usize = 10;
/// An event's bracket, as a fraction of a step, once located.
const EVENT_WIDTH: f64 = 1e-10;

/// The RK4 stages' evaluations and states, and an evaluation for event checks.
#[derive(Debug)]
struct Scratch<L: Layout> {
    stages: [Eval<L>; 4],
    states: [State<L>; 3],
    probe: Eval<L>,
}

impl<L: Layout> Scratch<L> {
    fn new(layout: &L) -> Self {
        Scratch {
            stages: std::array::from_fn(|_| Eval::sized(layout)),
            states: std::array::from_fn(|_| State::rest(layout)),
            probe: Eval::sized(layout),
        }
    }
}

impl<L: Layout> Clone for Scratch<L> {
    fn clone(&self) -> Self {
        Scratch {
            stages: self.stages.clone(),
            states: self.states.clone(),
            probe: self.probe.clone(),
        }
    }
}

/// Time integrator of a system on layout `L`.
#[derive(Debug)]
pub struct Integrator<L: Layout> {
    dynamics: Dynamics<L>,
    state: State<L>,
    modes: Modes<L>,
    h: f64,
    t_base: f64,
    n: u64,
    chirp: Chirp,
    phasor: Phasor,
    work: [f64; 3],
    audit: bool,
    /// Buffers reused by every step.
    scratch: Scratch<L>,
    /// The excitation forces at a step's start, middle and end [N].
    forces: [BodyBuf<L>; 3],
    /// The state a step ends in, before it is accepted.
    next: State<L>,
    /// Iterations allowed to locate an event ([`ROOT_ITERATIONS`] unless made precise).
    root_iterations: usize,
    /// The bracket an event is located to, as a fraction of a step ([`EVENT_WIDTH`] unless
    /// made precise).
    event_width: f64,
}

impl<L: Layout> Clone for Integrator<L> {
    fn clone(&self) -> Self {
        Integrator {
            dynamics: self.dynamics.clone(),
            state: self.state.clone(),
            modes: self.modes.clone(),
            h: self.h,
            t_base: self.t_base,
            n: self.n,
            chirp: self.chirp,
            phasor: self.phasor,
            work: self.work,
            audit: self.audit,
            scratch: self.scratch.clone(),
            forces: self.forces.clone(),
            next: self.next.clone(),
            root_iterations: self.root_iterations,
            event_width: self.event_width,
        }
    }
}

/// One RK4 step of `h` from `s` in modes `m` into `out`, compiled for one contact kind and with
/// or without the audit; the increments of input, viscous and friction work (zero without it).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rk4_into<L: Layout, const KIND: u8, const AUDIT: bool>(
    d: &Dynamics<L>,
    m: &Modes<L>,
    sc: &mut Scratch<L>,
    s: &State<L>,
    h: f64,
    f: &[BodyBuf<L>; 3],
    out: &mut State<L>,
) -> [f64; 3] {
    let n = d.bodies();
    let eval = |x: &State<L>, f: &BodyBuf<L>, e: &mut Eval<L>| {
        d.eval_for::<KIND, AUDIT>(x, f, &m.state, &m.anchor, &m.groups, e)
    };
    let axpy = |h: f64, e: &Eval<L>, v: &BodyBuf<L>, x: &mut State<L>| {
        let (y0, v0, acc, v) = (
            &s.y.as_ref()[..n],
            &s.v.as_ref()[..n],
            &e.acc.as_ref()[..n],
            &v.as_ref()[..n],
        );
        let (y, w) = (&mut x.y.as_mut()[..n], &mut x.v.as_mut()[..n]);
        for i in 0..n {
            y[i] = y0[i] + h * v[i];
            w[i] = v0[i] + h * acc[i];
        }
    };
    let [e1, e2, e3, e4] = &mut sc.stages;
    let [s2, s3, s4] = &mut sc.states;
    eval(s, &f[0], e1);
    axpy(0.5 * h, e1, &s.v, s2);
    eval(s2, &f[1], e2);
    axpy(0.5 * h, e2, &s2.v, s3);
    eval(s3, &f[1], e3);
    axpy(h, e3, &s3.v, s4);
    eval(s4, &f[2], e4);
    let w = h / 6.0;
    for i in 0..n {
        out.y[i] = s.y[i] + w * (s.v[i] + 2.0 * (s2.v[i] + s3.v[i]) + s4.v[i]);
        out.v[i] = s.v[i] + w * (e1.acc[i] + 2.0 * (e2.acc[i] + e3.acc[i]) + e4.acc[i]);
    }
    if !AUDIT {
        return [0.0; 3];
    }
    [
        w * (e1.p_in + 2.0 * (e2.p_in + e3.p_in) + e4.p_in),
        w * (e1.p_visc + 2.0 * (e2.p_visc + e3.p_visc) + e4.p_visc),
        w * (e1.p_fric + 2.0 * (e2.p_fric + e3.p_fric) + e4.p_fric),
    ]
}

fn sign(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

impl<L: Layout> Integrator<L> {
    /// An integrator at rest at t = `chirp.t0_s` with steps of `h` [s] and excitation phase
    /// `chirp`. Panics if `system` does not fit the layout `L`.
    pub fn new(system: &System, h: f64, chirp: Chirp) -> Self {
        let layout = L::of(system).expect("a system that fits the integrator's layout");
        let dynamics = Dynamics::new(system, layout.clone());
        let (nb, nc) = (layout.bodies(), layout.contacts());
        let mut state = nc.buf(ContactState::Stick);
        for c in 0..nc.count() {
            if dynamics.kind == ContactKind::Smooth || !dynamics.kind.acts(dynamics.ft[c]) {
                state[c] = ContactState::Slip(1.0);
            }
        }
        let scratch = Scratch::new(&layout);
        let mut it = Integrator {
            modes: Modes {
                state,
                anchor: nc.buf(0.0),
                groups: Groups::none(&layout),
            },
            dynamics,
            state: State::rest(&layout),
            h,
            t_base: chirp.t0_s,
            n: 0,
            chirp,
            phasor: Phasor::new(chirp, chirp.t0_s, h),
            work: [0.0; 3],
            audit: true,
            scratch,
            forces: std::array::from_fn(|_| nb.buf(0.0)),
            next: State::rest(&layout),
            root_iterations: ROOT_ITERATIONS,
            event_width: EVENT_WIDTH,
        };
        if it.dynamics.kind == ContactKind::Rigid {
            let f = it.forces_exact(it.time_s());
            let mut s = it.state.clone();
            let loss = it.decide_modes(&mut s, &f, nc.buf(true).as_ref());
            it.state = s;
            it.work[2] += loss;
        }
        it
    }

    /// An integrator started at `state` at t = `chirp.t0_s`: rigid contacts in `may_stick`
    /// stick where the forces allow (their bodies taking a common velocity), the others slip
    /// in the sense of their relative velocity; a Jenkins contact whose force
    /// `jenkins_force_n` [N] lies inside ±Ft is stuck with the anchor that gives that force (a
    /// 2-D contact: its tangential force T there, inside ±μN; open where N = 0).
    pub fn from_state(
        system: &System,
        h: f64,
        chirp: Chirp,
        state: State<L>,
        may_stick: &[bool],
        jenkins_force_n: &[f64],
    ) -> Self {
        let mut it = Self::new(system, h, chirp);
        let c = it.dynamics.contacts();
        it.state = state;
        match it.dynamics.kind {
            ContactKind::Smooth => {}
            ContactKind::Rigid => {
                let mut slip = it.modes.state.clone();
                for k in 0..c {
                    slip[k] = ContactState::Slip(sign(it.dynamics.relative_velocity(&it.state, k)));
                }
                it.set_modes(slip);
                let f = it.forces_exact(it.time_s());
                let mut s = it.state.clone();
                it.decide_modes(&mut s, &f, may_stick);
                it.state = s;
            }
            ContactKind::Jenkins(kt) => {
                for k in 0..c {
                    let g = jenkins_force_n.get(k).copied().unwrap_or(0.0);
                    let u = it.dynamics.relative_displacement(&it.state, k);
                    if g.abs() < it.dynamics.ft[k] {
                        it.modes.anchor[k] = u - g / kt;
                        it.modes.state[k] = ContactState::Stick;
                    } else {
                        it.modes.state[k] = ContactState::Slip(sign(g));
                    }
                }
                // Stuck Jenkins contacts are springs, not rigid groups.
            }
            ContactKind::Contact2d(kt, n) => {
                for k in 0..c {
                    let t = jenkins_force_n.get(k).copied().unwrap_or(0.0);
                    let u = it.dynamics.relative_displacement(&it.state, k);
                    let ft = it.dynamics.ft[k];
                    it.modes.state[k] = if n.pressing(ft, u) <= 0.0 {
                        it.modes.anchor[k] = u * n.cos_alpha;
                        ContactState::Open
                    } else if t.abs() < n.limit(ft, u) {
                        it.modes.anchor[k] = u * n.cos_alpha - t / kt;
                        ContactState::Stick
                    } else {
                        ContactState::Slip(sign(t))
                    };
                }
            }
        }
        it.work = [0.0; 3];
        it
    }

    /// The same integrator locating every event to 1e-14 of a step (up to 200 iterations),
    /// so that runs from nearby states differ smoothly (finite-difference monodromies: an
    /// event instant off by 1e-10 of a step is a scatter of about 1e-5 in a difference
    /// quotient at 1e-6 of the motion, enough to leave a multiplier undecided).
    pub fn with_precise_events(mut self) -> Self {
        self.root_iterations = 200;
        self.event_width = 1e-14;
        self
    }

    /// The same integrator without the energy audit: the sweeps and steady states, which do not
    /// report energies, save its power integrals in the hot loop.
    pub fn without_audit(mut self) -> Self {
        self.audit = false;
        self
    }

    /// The equations being integrated.
    pub fn dynamics(&self) -> &Dynamics<L> {
        &self.dynamics
    }

    /// Current state.
    pub fn state(&self) -> &State<L> {
        &self.state
    }

    /// Current time [s].
    #[inline(always)]
    pub fn time_s(&self) -> f64 {
        self.t_base + self.n as f64 * self.h
    }

    /// Step size [s].
    pub fn step_s(&self) -> f64 {
        self.h
    }

    /// Excitation phase θ now [rad].
    pub fn theta_rad(&self) -> f64 {
        self.chirp.theta(self.time_s())
    }

    /// Excitation angular frequency ω now [rad/s].
    pub fn omega_rad_s(&self) -> f64 {
        self.chirp.omega(self.time_s())
    }

    /// Excitation angular frequency ω at time `t` of the current frequency schedule [rad/s].
    pub fn omega_at(&self, t: f64) -> f64 {
        self.chirp.omega(t)
    }

    /// (cos θ, sin θ) now.
    #[inline(always)]
    pub fn cos_sin_theta(&self) -> (f64, f64) {
        self.phasor.current()
    }

    /// Contact states now (meaningful for stick and Jenkins laws).
    pub fn modes(&self) -> &[ContactState] {
        self.modes.state.as_ref()
    }

    /// Accelerations, friction forces and powers at the current state.
    pub fn eval_now(&self) -> Eval<L> {
        let (c, s) = self.phasor.current();
        let f = self.dynamics.forces(c, s);
        let mut e = self.scratch.probe.clone();
        self.eval_with(&self.state, &f, &self.modes, &mut e);
        e
    }

    /// The energy audit now; `None` for an integrator made [`Integrator::without_audit`].
    pub fn energy(&self) -> Option<Energy> {
        self.audit.then(|| Energy {
            input_j: self.work[0],
            viscous_j: self.work[1],
            friction_j: self.work[2],
            stored_j: self.stored_energy(),
        })
    }

    /// Bodies, couplings and Jenkins springs ½ g²/kt [J]; a 2-D contact's tangential spring
    /// ½ T²/kt and its normal spring with the preload's work ([`Normal::energy`]).
    ///
    /// [`Normal::energy`]: crate::model::friction::Normal::energy
    fn stored_energy(&self) -> f64 {
        let base = self.dynamics.stored_energy(&self.state);
        match self.dynamics.kind {
            ContactKind::Jenkins(kt) => {
                let e = self.eval_now();
                base + e.g.as_ref().iter().map(|g| 0.5 * g * g / kt).sum::<f64>()
            }
            ContactKind::Contact2d(kt, n) => {
                let d = &self.dynamics;
                base + (0..d.contacts())
                    .map(|c| {
                        let u = d.relative_displacement(&self.state, c);
                        let (t, _, _) = self.contact2d_now(c);
                        0.5 * t * t / kt + n.energy(d.ft[c], u)
                    })
                    .sum::<f64>()
            }
            _ => base,
        }
    }

    /// A 2-D contact `c`'s tangential force T, normal load N and friction power now (zeros
    /// under the other laws).
    pub fn contact2d_now(&self, c: usize) -> (f64, f64, f64) {
        let d = &self.dynamics;
        let ContactKind::Contact2d(kt, n) = d.kind else {
            return (0.0, 0.0, 0.0);
        };
        let (u, v) = (
            d.relative_displacement(&self.state, c),
            d.relative_velocity(&self.state, c),
        );
        contact2d_forces(
            kt,
            &n,
            d.ft[c],
            self.modes.state[c],
            u,
            v,
            self.modes.anchor[c],
        )
    }

    /// Holds the frequency at `omega_rad_s` from now on, with the phase continuous.
    pub fn hold_frequency(&mut self, omega_rad_s: f64) {
        let t = self.time_s();
        let chirp = Chirp {
            theta0_rad: self.chirp.theta(t),
            omega0_rad_s: omega_rad_s,
            alpha_rad_s2: 0.0,
            t0_s: t,
        };
        self.t_base = t;
        self.n = 0;
        self.chirp = chirp;
        self.phasor = Phasor::new(chirp, t, self.h);
    }

    fn forces_exact(&self, t: f64) -> BodyBuf<L> {
        let (s, c) = self.chirp.theta(t).sin_cos();
        self.dynamics.forces(c, s)
    }

    fn eval_with(&self, s: &State<L>, f: &BodyBuf<L>, m: &Modes<L>, out: &mut Eval<L>) {
        self.dynamics
            .eval(s, f, &m.state, &m.anchor, &m.groups, out);
    }

    /// Advances one step of `dt`.
    #[inline]
    pub fn step(&mut self) {
        match (self.dynamics.kind, self.audit) {
            (ContactKind::Smooth, false) => self.step_for::<SMOOTH, false>(),
            (ContactKind::Rigid, false) => self.step_for::<RIGID, false>(),
            (ContactKind::Jenkins(_), false) => self.step_for::<JENKINS, false>(),
            (ContactKind::Contact2d(..), false) => self.step_for::<CONTACT2D, false>(),
            (ContactKind::Smooth, true) => self.step_for::<SMOOTH, true>(),
            (ContactKind::Rigid, true) => self.step_for::<RIGID, true>(),
            (ContactKind::Jenkins(_), true) => self.step_for::<JENKINS, true>(),
            (ContactKind::Contact2d(..), true) => self.step_for::<CONTACT2D, true>(),
        }
    }

    /// [`Integrator::step`] compiled for one contact kind, with or without the audit (the
    /// common case, no event, reuses every buffer).
    #[inline(never)]
    fn step_for<const KIND: u8, const AUDIT: bool>(&mut self) {
        let (c0, s0) = self.phasor.current();
        let (cm, sm) = self.phasor.advance();
        let (c1, s1) = self.phasor.advance();
        let d = &self.dynamics;
        d.forces_into(c0, s0, &mut self.forces[0]);
        d.forces_into(cm, sm, &mut self.forces[1]);
        d.forces_into(c1, s1, &mut self.forces[2]);
        let work = rk4_into::<L, KIND, AUDIT>(
            d,
            &self.modes,
            &mut self.scratch,
            &self.state,
            self.h,
            &self.forces,
            &mut self.next,
        );
        let ok = KIND == SMOOTH
            || min_event::<L, KIND>(
                d,
                &self.modes,
                &mut self.scratch.probe,
                &self.next,
                &self.forces[2],
            ) >= 0.0;
        if ok {
            std::mem::swap(&mut self.state, &mut self.next);
            for i in 0..3 {
                self.work[i] += work[i];
            }
        } else {
            self.step_with_events::<KIND, AUDIT>();
        }
        self.n += 1;
    }

    fn accept(&mut self, s: State<L>, work: [f64; 3]) {
        self.state = s;
        for i in 0..3 {
            self.work[i] += work[i];
        }
    }

    fn min_event<const KIND: u8>(&mut self, s: &State<L>, f: &BodyBuf<L>) -> f64 {
        min_event::<L, KIND>(&self.dynamics, &self.modes, &mut self.scratch.probe, s, f)
    }

    /// Forces at the start, middle and end of a sub-step of `tau` from `t`, given those at `t`.
    fn forces3(&self, f_t: &BodyBuf<L>, t: f64, tau: f64) -> [BodyBuf<L>; 3] {
        [
            f_t.clone(),
            self.forces_exact(t + 0.5 * tau),
            self.forces_exact(t + tau),
        ]
    }

    /// One RK4 sub-step of `h` from the current state in the current modes: the state it ends
    /// in and the increments of work.
    fn rk4_now<const KIND: u8, const AUDIT: bool>(
        &mut self,
        h: f64,
        f: &[BodyBuf<L>; 3],
    ) -> (State<L>, [f64; 3]) {
        let mut out = State::rest(&self.dynamics.layout);
        let work = rk4_into::<L, KIND, AUDIT>(
            &self.dynamics,
            &self.modes,
            &mut self.scratch,
            &self.state,
            h,
            f,
            &mut out,
        );
        (out, work)
    }

    /// Redoes the current step locating stick/slip events (see the module docs), compiled for
    /// the step's contact kind and audit.
    #[inline(never)]
    fn step_with_events<const KIND: u8, const AUDIT: bool>(&mut self) {
        let t_end = self.t_base + (self.n + 1) as f64 * self.h;
        let mut t = self.time_s();
        for _ in 0..MAX_EVENTS_PER_STEP + 2 * self.dynamics.contacts() {
            let h_rem = t_end - t;
            if h_rem <= 0.0 {
                return;
            }
            let f_t = self.forces_exact(t);
            let f3 = self.forces3(&f_t, t, h_rem);
            let (end, work) = self.rk4_now::<KIND, AUDIT>(h_rem, &f3);
            let phi_hi_full = self.min_event::<KIND>(&end, &self.forces_exact(t_end));
            if phi_hi_full >= 0.0 {
                self.accept(end, work);
                return;
            }
            // Bracket [lo, hi] of the earliest event within the remaining step.
            let mut phi_lo = min_event::<L, KIND>(
                &self.dynamics,
                &self.modes,
                &mut self.scratch.probe,
                &self.state,
                &f_t,
            )
            .max(0.0);
            let (mut lo, mut hi, mut phi_hi) = (0.0, h_rem, phi_hi_full);
            let mut hi_state = (end, work);
            let mut side = 0i8;
            for _ in 0..self.root_iterations {
                let tau = if phi_lo > 0.0 {
                    let x = lo + (hi - lo) * phi_lo / (phi_lo - phi_hi);
                    x.clamp(lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo))
                } else {
                    0.5 * (lo + hi)
                };
                let f3 = self.forces3(&f_t, t, tau);
                let trial = self.rk4_now::<KIND, AUDIT>(tau, &f3);
                let phi = self.min_event::<KIND>(&trial.0, &f3[2]);
                if phi >= 0.0 {
                    lo = tau;
                    phi_lo = phi;
                    if side == 1 {
                        phi_hi *= 0.5;
                    }
                    side = 1;
                } else {
                    hi = tau;
                    phi_hi = phi;
                    hi_state = trial;
                    if side == -1 {
                        phi_lo *= 0.5;
                    }
                    side = -1;
                }
                if hi - lo <= self.event_width * self.h {
                    break;
                }
            }
            // Advance to just past the event and switch modes there.
            let (mut s, work) = hi_state;
            let f_event = self.forces_exact(t + hi);
            let ev = self.event_values(&s, &f_event);
            for i in 0..3 {
                self.work[i] += work[i];
            }
            if self.dynamics.kind == ContactKind::Rigid {
                let mut candidates = self.dynamics.layout.contacts().buf(false);
                for c in 0..self.dynamics.contacts() {
                    candidates[c] = ev[c] < 0.0 || self.modes.state[c] == ContactState::Stick;
                }
                let loss = self.decide_modes(&mut s, &f_event, candidates.as_ref());
                self.work[2] += loss;
            } else {
                self.switch_jenkins(&s, &f_event, ev.as_ref());
            }
            self.state = s;
            t += hi;
        }
        // Too many events in one step (a pathological case): finish in the current modes.
        let h_rem = t_end - t;
        if h_rem > 0.0 {
            let f3 = self.forces3(&self.forces_exact(t), t, h_rem);
            let (end, work) = self.rk4_now::<KIND, AUDIT>(h_rem, &f3);
            self.accept(end, work);
        }
    }
}
