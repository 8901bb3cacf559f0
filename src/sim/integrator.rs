//! Fixed-step classic RK4 over the couple, with true stick for the Coulomb laws and a running
//! energy audit.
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
//! the solution of the small complementarity problem: every combination of stick and slip
//! (±) for the contacts at zero relative velocity is tried, most sticking first, and the first
//! consistent one is taken (stuck: |g_c| ≤ Ft; slipping: relative acceleration in the slip sense).
//! The two contacts of the friction element stick and slip independently. The rest of the step is
//! then integrated in the new modes. Sub-steps use exact trigonometry for the excitation; full
//! steps use the [`Phasor`].
//!
//! **Energy audit.** The input work, viscous and friction dissipation are integrated with the same
//! RK4 weights as the state (Simpson's rule on the stage powers), so
//! input = viscous + friction + Δstored holds to the integrator's accuracy; the kinetic energy
//! removed when a contact is snapped to a common velocity is booked as friction dissipation.

use super::couple::{ContactMode, Couple, Eval, State};
use crate::model::excitation::{Chirp, Phasor};
use crate::model::params::Model;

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

const MAX_EVENTS_PER_STEP: usize = 8;
const ROOT_ITERATIONS: usize = 10;

/// Time integrator of one couple from rest.
#[derive(Debug, Clone)]
pub struct Integrator {
    couple: Couple,
    state: State,
    modes: [ContactMode; 2],
    h: f64,
    t_base: f64,
    n: u64,
    chirp: Chirp,
    phasor: Phasor,
    work: [f64; 3],
    events: u64,
    audit: bool,
}

impl Integrator {
    /// An integrator at rest at t = 0 with steps of `h` [s] and excitation phase `chirp`.
    pub fn new(couple: Couple, h: f64, chirp: Chirp) -> Self {
        let mut it = Integrator {
            couple,
            state: State::default(),
            modes: [ContactMode::Stick; 2],
            h,
            t_base: chirp.t0_s,
            n: 0,
            chirp,
            phasor: Phasor::new(chirp, chirp.t0_s, h),
            work: [0.0; 3],
            events: 0,
            audit: true,
        };
        if it.couple.stick {
            let f = it.forces_exact(it.time_s());
            let mut s = it.state;
            let loss = it.decide_modes(&mut s, f, [true, true]);
            it.state = s;
            it.work[2] += loss;
        }
        it
    }

    /// The same integrator without the energy audit: the sweeps and steady states, which do not
    /// report energies, save its power integrals in the hot loop.
    pub fn without_audit(mut self) -> Self {
        self.audit = false;
        self
    }

    /// The couple being integrated.
    pub fn couple(&self) -> &Couple {
        &self.couple
    }

    /// Current state.
    pub fn state(&self) -> &State {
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

    /// Contact modes now (meaningful for stick laws).
    pub fn modes(&self) -> [ContactMode; 2] {
        self.modes
    }

    /// How many stick/slip events have been handled.
    pub fn event_count(&self) -> u64 {
        self.events
    }

    /// Accelerations, friction forces and powers at the current state.
    pub fn eval_now(&self) -> Eval {
        let (c, s) = self.phasor.current();
        self.couple.eval(
            &self.state,
            self.couple.excitation.forces(c, s),
            &self.modes,
        )
    }

    /// The energy audit now; `None` for an integrator made [`Integrator::without_audit`].
    pub fn energy(&self) -> Option<Energy> {
        self.audit.then(|| Energy {
            input_j: self.work[0],
            viscous_j: self.work[1],
            friction_j: self.work[2],
            stored_j: self.couple.stored_energy(&self.state),
        })
    }

    /// Holds the frequency at `omega_rad_s` from now on, with the phase continuous.
    pub fn hold_frequency(&mut self, omega_rad_s: f64) {
        let t = self.time_s();
        self.set_chirp(Chirp {
            theta0_rad: self.chirp.theta(t),
            omega0_rad_s: omega_rad_s,
            alpha_rad_s2: 0.0,
            t0_s: t,
        });
    }

    fn set_chirp(&mut self, chirp: Chirp) {
        self.t_base = self.time_s();
        self.n = 0;
        self.chirp = chirp;
        self.phasor = Phasor::new(chirp, self.t_base, self.h);
    }

    fn forces_exact(&self, t: f64) -> [f64; 2] {
        let (s, c) = self.chirp.theta(t).sin_cos();
        self.couple.excitation.forces(c, s)
    }

    /// One RK4 step of length `h` from `s` with forces at its start, middle and end.
    /// Returns the new state and the increments of input, viscous and friction work.
    fn rk4(
        &self,
        s: &State,
        h: f64,
        f: [[f64; 2]; 3],
        modes: &[ContactMode; 2],
    ) -> (State, [f64; 3]) {
        match (self.couple.model, self.couple.stick) {
            (Model::Direct, false) => self.rk4_for::<false, false, true>(s, h, f, modes),
            (Model::Direct, true) => self.rk4_for::<false, true, true>(s, h, f, modes),
            (Model::Element, false) => self.rk4_for::<true, false, true>(s, h, f, modes),
            (Model::Element, true) => self.rk4_for::<true, true, true>(s, h, f, modes),
        }
    }

    /// [`Integrator::rk4`] compiled for one model and friction kind, with or without the
    /// energy audit's power integrals.
    #[inline(always)]
    fn rk4_for<const ELEMENT: bool, const STICK: bool, const AUDIT: bool>(
        &self,
        s: &State,
        h: f64,
        f: [[f64; 2]; 3],
        modes: &[ContactMode; 2],
    ) -> (State, [f64; 3]) {
        let cp = &self.couple;
        let nb = if ELEMENT { 3 } else { 2 };
        let axpy = |s: &State, h: f64, e: &Eval, v: &[f64; 3]| {
            let mut out = *s;
            for i in 0..nb {
                out.y[i] += h * v[i];
                out.v[i] += h * e.acc[i];
            }
            out
        };
        let e1 = cp.eval_for::<ELEMENT, STICK>(s, f[0], modes);
        let s2 = axpy(s, 0.5 * h, &e1, &s.v);
        let e2 = cp.eval_for::<ELEMENT, STICK>(&s2, f[1], modes);
        let s3 = axpy(s, 0.5 * h, &e2, &s2.v);
        let e3 = cp.eval_for::<ELEMENT, STICK>(&s3, f[1], modes);
        let s4 = axpy(s, h, &e3, &s3.v);
        let e4 = cp.eval_for::<ELEMENT, STICK>(&s4, f[2], modes);
        let w = h / 6.0;
        let mut out = *s;
        for i in 0..nb {
            out.y[i] += w * (s.v[i] + 2.0 * (s2.v[i] + s3.v[i]) + s4.v[i]);
            out.v[i] += w * (e1.acc[i] + 2.0 * (e2.acc[i] + e3.acc[i]) + e4.acc[i]);
        }
        if !AUDIT {
            return (out, [0.0; 3]);
        }
        let work = [
            w * (e1.p_in + 2.0 * (e2.p_in + e3.p_in) + e4.p_in),
            w * (e1.p_visc + 2.0 * (e2.p_visc + e3.p_visc) + e4.p_visc),
            w * (e1.p_fric + 2.0 * (e2.p_fric + e3.p_fric) + e4.p_fric),
        ];
        (out, work)
    }

    /// Advances one step of `dt`.
    #[inline]
    pub fn step(&mut self) {
        match (self.couple.model, self.couple.stick, self.audit) {
            (Model::Direct, false, false) => self.step_for::<false, false, false>(),
            (Model::Direct, true, false) => self.step_for::<false, true, false>(),
            (Model::Element, false, false) => self.step_for::<true, false, false>(),
            (Model::Element, true, false) => self.step_for::<true, true, false>(),
            (Model::Direct, false, true) => self.step_for::<false, false, true>(),
            (Model::Direct, true, true) => self.step_for::<false, true, true>(),
            (Model::Element, false, true) => self.step_for::<true, false, true>(),
            (Model::Element, true, true) => self.step_for::<true, true, true>(),
        }
    }

    #[inline(never)]
    fn step_for<const ELEMENT: bool, const STICK: bool, const AUDIT: bool>(&mut self) {
        let exc = self.couple.excitation;
        let (c0, s0) = self.phasor.current();
        let (cm, sm) = self.phasor.advance();
        let (c1, s1) = self.phasor.advance();
        let f = [exc.forces(c0, s0), exc.forces(cm, sm), exc.forces(c1, s1)];
        let (next, work) =
            self.rk4_for::<ELEMENT, STICK, AUDIT>(&self.state, self.h, f, &self.modes);
        if !STICK || self.events_ok(&next, f[2], &self.modes) {
            self.state = next;
            for i in 0..3 {
                self.work[i] += work[i];
            }
        } else {
            self.step_with_events();
        }
        self.n += 1;
    }

    /// Event function values: ≥ 0 while the current modes hold.
    fn event_values(&self, s: &State, f: [f64; 2], modes: &[ContactMode; 2]) -> [f64; 2] {
        let cp = &self.couple;
        let mut out = [f64::INFINITY; 2];
        let mut eval: Option<Eval> = None;
        for (c, slot) in out.iter_mut().enumerate().take(cp.contacts) {
            if cp.ft[c] == 0.0 {
                continue;
            }
            *slot = match modes[c] {
                ContactMode::Slip(d) => d * cp.relative_velocity(s, c),
                ContactMode::Stick => {
                    let e = *eval.get_or_insert_with(|| cp.eval(s, f, modes));
                    cp.ft[c] - e.g[c].abs()
                }
            };
        }
        out
    }

    fn events_ok(&self, s: &State, f: [f64; 2], modes: &[ContactMode; 2]) -> bool {
        let e = self.event_values(s, f, modes);
        e[0] >= 0.0 && e[1] >= 0.0
    }

    fn forces3(&self, t: f64, tau: f64) -> [[f64; 2]; 3] {
        [
            self.forces_exact(t),
            self.forces_exact(t + 0.5 * tau),
            self.forces_exact(t + tau),
        ]
    }

    fn min_event(&self, s: &State, f: [f64; 2]) -> f64 {
        let e = self.event_values(s, f, &self.modes);
        e[0].min(e[1])
    }

    /// Redoes the current step locating stick/slip events (see the module docs).
    fn step_with_events(&mut self) {
        let t_end = self.t_base + (self.n + 1) as f64 * self.h;
        let mut t = self.time_s();
        for _ in 0..MAX_EVENTS_PER_STEP {
            let h_rem = t_end - t;
            if h_rem <= 0.0 {
                return;
            }
            let (end, work) = self.rk4(&self.state, h_rem, self.forces3(t, h_rem), &self.modes);
            let phi_hi_full = self.min_event(&end, self.forces_exact(t_end));
            if phi_hi_full >= 0.0 {
                self.accept(end, work);
                return;
            }
            // Bracket [lo, hi] of the earliest event within the remaining step.
            let mut phi_lo = self.min_event(&self.state, self.forces_exact(t)).max(0.0);
            let (mut lo, mut hi, mut phi_hi) = (0.0, h_rem, phi_hi_full);
            let mut hi_state = (end, work);
            let mut side = 0i8;
            for _ in 0..ROOT_ITERATIONS {
                let tau = if phi_lo > 0.0 {
                    let x = lo + (hi - lo) * phi_lo / (phi_lo - phi_hi);
                    x.clamp(lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo))
                } else {
                    0.5 * (lo + hi)
                };
                let trial = self.rk4(&self.state, tau, self.forces3(t, tau), &self.modes);
                let phi = self.min_event(&trial.0, self.forces_exact(t + tau));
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
                if hi - lo <= 1e-10 * self.h {
                    break;
                }
            }
            // Advance to just past the event and switch modes there.
            let (mut s, work) = hi_state;
            let f_event = self.forces_exact(t + hi);
            let ev = self.event_values(&s, f_event, &self.modes);
            let mut candidates = [false; 2];
            for c in 0..self.couple.contacts {
                candidates[c] = ev[c] < 0.0 || self.modes[c] == ContactMode::Stick;
            }
            for i in 0..3 {
                self.work[i] += work[i];
            }
            let loss = self.decide_modes(&mut s, f_event, candidates);
            self.work[2] += loss;
            self.state = s;
            self.events += 1;
            t += hi;
        }
        // Too many events in one step (a pathological case): finish in the current modes.
        let h_rem = t_end - t;
        if h_rem > 0.0 {
            let (end, work) = self.rk4(&self.state, h_rem, self.forces3(t, h_rem), &self.modes);
            self.accept(end, work);
        }
    }

    fn accept(&mut self, s: State, work: [f64; 3]) {
        self.state = s;
        for i in 0..3 {
            self.work[i] += work[i];
        }
    }

    /// Gives the bodies joined by candidate contacts their common velocity, then picks the
    /// contact modes that are consistent at `s`. Returns the kinetic energy removed [J].
    fn decide_modes(&mut self, s: &mut State, f: [f64; 2], candidates: [bool; 2]) -> f64 {
        let cp = &self.couple;
        let n_c = cp.contacts;
        let b = cp.partner;
        let ke = |s: &State| -> f64 { (0..3).map(|i| 0.5 * cp.mass[i] * s.v[i] * s.v[i]).sum() };
        let before = ke(s);
        let mut group = [false; 3];
        for c in 0..n_c {
            if candidates[c] && cp.ft[c] > 0.0 {
                group[c] = true;
                group[b] = true;
            }
        }
        let (mut p, mut m) = (0.0, 0.0);
        for i in 0..3 {
            if group[i] {
                p += cp.mass[i] * s.v[i];
                m += cp.mass[i];
            }
        }
        if m > 0.0 {
            let v = p / m;
            for i in 0..3 {
                if group[i] {
                    s.v[i] = v;
                }
            }
        }
        let loss = (before - ke(s)).max(0.0);

        // Candidate combinations, most sticking first.
        const OPTIONS: [ContactMode; 3] = [
            ContactMode::Stick,
            ContactMode::Slip(1.0),
            ContactMode::Slip(-1.0),
        ];
        let active: Vec<usize> = (0..n_c)
            .filter(|&c| candidates[c] && cp.ft[c] > 0.0)
            .collect();
        let mut chosen = None;
        let combos = 3usize.pow(active.len() as u32);
        let mut order: Vec<usize> = (0..combos).collect();
        let sticks = |k: usize| -> usize {
            (0..active.len())
                .filter(|&j| (k / 3usize.pow(j as u32)).is_multiple_of(3))
                .count()
        };
        order.sort_by_key(|&k| std::cmp::Reverse(sticks(k)));
        for k in order {
            let mut modes = self.modes;
            for (j, &c) in active.iter().enumerate() {
                modes[c] = OPTIONS[(k / 3usize.pow(j as u32)) % 3];
            }
            let e = cp.eval(s, f, &modes);
            let ok = active.iter().all(|&c| match modes[c] {
                ContactMode::Stick => e.g[c].abs() <= cp.ft[c] * (1.0 + 1e-12),
                ContactMode::Slip(d) => d * (e.acc[c] - e.acc[b]) >= 0.0,
            });
            if ok {
                chosen = Some(modes);
                break;
            }
        }
        self.modes = chosen.unwrap_or_else(|| {
            // No consistent combination (a degenerate tie): slip in the sense the stick force pushes.
            let mut modes = self.modes;
            for &c in &active {
                modes[c] = ContactMode::Stick;
            }
            let e = cp.eval(s, f, &modes);
            for &c in &active {
                modes[c] = ContactMode::Slip(if e.g[c] >= 0.0 { 1.0 } else { -1.0 });
            }
            modes
        });
        // Frictionless contacts are never stuck.
        for c in 0..n_c {
            if cp.ft[c] == 0.0 {
                self.modes[c] = ContactMode::Slip(1.0);
            }
        }
        loss
    }
}
