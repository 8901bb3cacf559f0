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
//! the solution of the small complementarity problem over the contacts at zero relative velocity
//! (stuck: |g_c| ≤ Ft; slipping: relative acceleration in the slip sense), found by principal
//! pivoting: all of them start stuck, and the first inconsistent one is switched (a stuck one
//! whose force exceeds Ft slips in the sense of that force, a slipping one whose relative
//! acceleration opposes its slip sticks) until none is. The cost grows with the number of such
//! contacts, not with the 3^k combinations; the problem's matrix W M⁻¹ Wᵀ is positive definite,
//! so the consistent set is unique and the pivoting finds it. Contacts stick and slip
//! independently; bodies joined by stuck contacts move as groups (see [`Groups`]). The rest of the step is
//! then integrated in the new modes. Sub-steps use exact trigonometry for the excitation; full
//! steps use the [`Phasor`].
//!
//! **Energy audit.** The input work, viscous and friction dissipation are integrated with the same
//! RK4 weights as the state (Simpson's rule on the stage powers), so
//! input = viscous + friction + Δstored holds to the integrator's accuracy; the kinetic energy
//! removed when a contact is snapped to a common velocity is booked as friction dissipation.

use super::dynamics::{ContactState, Dynamics, Eval, Groups, Layout, State, components};
use crate::model::excitation::{Chirp, Phasor};
use crate::model::system::System;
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

/// Time integrator of a system of `N` bodies and `C` contacts from rest.
#[derive(Debug, Clone)]
pub struct Integrator<const N: usize, const C: usize, L: Layout<C>> {
    dynamics: Dynamics<N, C, L>,
    state: State<N>,
    modes: [ContactState; C],
    groups: Groups<N, C>,
    h: f64,
    t_base: f64,
    n: u64,
    chirp: Chirp,
    phasor: Phasor,
    work: [f64; 3],
    audit: bool,
}

impl<const N: usize, const C: usize, L: Layout<C>> Integrator<N, C, L> {
    /// An integrator at rest at t = 0 with steps of `h` [s] and excitation phase `chirp`.
    pub fn new(system: &System, h: f64, chirp: Chirp) -> Self {
        let mut it = Integrator {
            dynamics: Dynamics::new(system),
            state: State::default(),
            modes: [ContactState::Stick; C],
            groups: Groups::none(),
            h,
            t_base: chirp.t0_s,
            n: 0,
            chirp,
            phasor: Phasor::new(chirp, chirp.t0_s, h),
            work: [0.0; 3],
            audit: true,
        };
        it.groups = it.dynamics.groups(&it.stuck());
        if it.dynamics.stick {
            let f = it.forces_exact(it.time_s());
            let mut s = it.state;
            let loss = it.decide_modes(&mut s, &f, [true; C]);
            it.state = s;
            it.work[2] += loss;
        }
        it
    }

    /// An integrator started from `state` at t = `chirp.t0_s`: the contacts marked in
    /// `may_stick` get their bodies' common velocity and the complementarity decides whether
    /// they stick; the others slip in the sense of their relative velocity.
    pub fn from_state(
        system: &System,
        h: f64,
        chirp: Chirp,
        state: State<N>,
        may_stick: [bool; C],
    ) -> Self {
        let mut it = Self::new(system, h, chirp);
        it.state = state;
        it.work = [0.0; 3];
        if it.dynamics.stick {
            let dy = &it.dynamics;
            let mut modes = it.modes;
            for c in 0..C {
                if !may_stick[c] {
                    let v = dy.relative_velocity(&state, c);
                    modes[c] = ContactState::Slip(if v >= 0.0 { 1.0 } else { -1.0 });
                }
            }
            it.set_modes(modes);
            let f = it.forces_exact(it.time_s());
            let mut s = it.state;
            it.decide_modes(&mut s, &f, may_stick);
            it.state = s;
        }
        it
    }

    /// The same integrator without the energy audit: the sweeps and steady states, which do not
    /// report energies, save its power integrals in the hot loop.
    pub fn without_audit(mut self) -> Self {
        self.audit = false;
        self
    }

    /// The equations being integrated.
    pub fn dynamics(&self) -> &Dynamics<N, C, L> {
        &self.dynamics
    }

    /// Current state.
    pub fn state(&self) -> &State<N> {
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

    /// Contact states now (meaningful for stick laws).
    pub fn modes(&self) -> &[ContactState; C] {
        &self.modes
    }

    /// Accelerations, friction forces and powers at the current state.
    pub fn eval_now(&self) -> Eval<N, C> {
        let (c, s) = self.phasor.current();
        let f = self.dynamics.forces(c, s);
        self.dynamics
            .eval(&self.state, &f, &self.modes, &self.groups)
    }

    /// The energy audit now; `None` for an integrator made [`Integrator::without_audit`].
    pub fn energy(&self) -> Option<Energy> {
        self.audit.then(|| Energy {
            input_j: self.work[0],
            viscous_j: self.work[1],
            friction_j: self.work[2],
            stored_j: self.dynamics.stored_energy(&self.state),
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

    fn forces_exact(&self, t: f64) -> [f64; N] {
        let (s, c) = self.chirp.theta(t).sin_cos();
        self.dynamics.forces(c, s)
    }

    fn stuck(&self) -> [bool; C] {
        self.modes.map(|m| m == ContactState::Stick)
    }

    fn set_modes(&mut self, modes: [ContactState; C]) {
        self.modes = modes;
        self.groups = self.dynamics.groups(&self.stuck());
    }

    fn eval_in(&self, s: &State<N>, f: &[f64; N], modes: &[ContactState; C]) -> Eval<N, C> {
        let stuck = modes.map(|m| m == ContactState::Stick);
        let groups = self.dynamics.groups(&stuck);
        self.dynamics.eval(s, f, modes, &groups)
    }

    /// One RK4 step of length `h` from `s` with forces at its start, middle and end, in the
    /// current modes. Returns the new state and the increments of input, viscous and friction
    /// work.
    fn rk4(&self, s: &State<N>, h: f64, f: &[[f64; N]; 3]) -> (State<N>, [f64; 3]) {
        match (self.dynamics.stick, self.audit) {
            (false, false) => self.rk4_for::<false, false>(s, h, f),
            (true, false) => self.rk4_for::<true, false>(s, h, f),
            (false, true) => self.rk4_for::<false, true>(s, h, f),
            (true, true) => self.rk4_for::<true, true>(s, h, f),
        }
    }

    /// [`Integrator::rk4`] compiled for one friction kind, with or without the energy audit's
    /// power integrals.
    #[inline(always)]
    fn rk4_for<const STICK: bool, const AUDIT: bool>(
        &self,
        s: &State<N>,
        h: f64,
        f: &[[f64; N]; 3],
    ) -> (State<N>, [f64; 3]) {
        let dy = &self.dynamics;
        let (modes, groups) = (&self.modes, &self.groups);
        let axpy = |s: &State<N>, h: f64, e: &Eval<N, C>, v: &[f64; N]| {
            let mut out = State::default();
            for i in 0..N {
                out.y[i] = s.y[i] + h * v[i];
                out.v[i] = s.v[i] + h * e.acc[i];
            }
            out
        };
        let e1 = dy.eval_for::<STICK>(s, &f[0], modes, groups);
        let s2 = axpy(s, 0.5 * h, &e1, &s.v);
        let e2 = dy.eval_for::<STICK>(&s2, &f[1], modes, groups);
        let s3 = axpy(s, 0.5 * h, &e2, &s2.v);
        let e3 = dy.eval_for::<STICK>(&s3, &f[1], modes, groups);
        let s4 = axpy(s, h, &e3, &s3.v);
        let e4 = dy.eval_for::<STICK>(&s4, &f[2], modes, groups);
        let w = h / 6.0;
        let mut out = State::default();
        for i in 0..N {
            out.y[i] = s.y[i] + w * (s.v[i] + 2.0 * (s2.v[i] + s3.v[i]) + s4.v[i]);
            out.v[i] = s.v[i] + w * (e1.acc[i] + 2.0 * (e2.acc[i] + e3.acc[i]) + e4.acc[i]);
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
        match (self.dynamics.stick, self.audit) {
            (false, false) => self.step_for::<false, false>(),
            (true, false) => self.step_for::<true, false>(),
            (false, true) => self.step_for::<false, true>(),
            (true, true) => self.step_for::<true, true>(),
        }
    }

    #[inline(never)]
    fn step_for<const STICK: bool, const AUDIT: bool>(&mut self) {
        let dy = &self.dynamics;
        let (c0, s0) = self.phasor.current();
        let (cm, sm) = self.phasor.advance();
        let (c1, s1) = self.phasor.advance();
        let f = [dy.forces(c0, s0), dy.forces(cm, sm), dy.forces(c1, s1)];
        let (next, work) = self.rk4_for::<STICK, AUDIT>(&self.state, self.h, &f);
        if !STICK || self.events_ok(&next, &f[2]) {
            self.state = next;
            for i in 0..3 {
                self.work[i] += work[i];
            }
        } else {
            self.step_with_events();
        }
        self.n += 1;
    }

    /// Event function values in the current modes: ≥ 0 while they hold.
    #[inline]
    fn event_values(&self, s: &State<N>, f: &[f64; N]) -> [f64; C] {
        let dy = &self.dynamics;
        // Stuck contacts exist exactly when groups do; only then are constraint forces needed.
        let g = if self.groups.any() {
            self.constraint_forces(s, f)
        } else {
            [0.0; C]
        };
        std::array::from_fn(|c| {
            if dy.ft[c] == 0.0 {
                return f64::INFINITY;
            }
            match self.modes[c] {
                ContactState::Slip(d) => d * dy.relative_velocity(s, c),
                ContactState::Stick => dy.ft[c] - g[c].abs(),
            }
        })
    }

    /// The contact forces at `s` in the current modes (constraint forces where stuck).
    #[inline(never)]
    fn constraint_forces(&self, s: &State<N>, f: &[f64; N]) -> [f64; C] {
        self.dynamics
            .eval_for::<true>(s, f, &self.modes, &self.groups)
            .g
    }

    fn events_ok(&self, s: &State<N>, f: &[f64; N]) -> bool {
        self.event_values(s, f).iter().all(|&e| e >= 0.0)
    }

    /// Forces at the start, middle and end of a sub-step of `tau` from `t`, given those at `t`.
    fn forces3(&self, f_t: &[f64; N], t: f64, tau: f64) -> [[f64; N]; 3] {
        [
            *f_t,
            self.forces_exact(t + 0.5 * tau),
            self.forces_exact(t + tau),
        ]
    }

    fn min_event(&self, s: &State<N>, f: &[f64; N]) -> f64 {
        self.event_values(s, f)
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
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
            let f_t = self.forces_exact(t);
            let (end, work) = self.rk4(&self.state, h_rem, &self.forces3(&f_t, t, h_rem));
            let phi_hi_full = self.min_event(&end, &self.forces_exact(t_end));
            if phi_hi_full >= 0.0 {
                self.accept(end, work);
                return;
            }
            // Bracket [lo, hi] of the earliest event within the remaining step.
            let mut phi_lo = self.min_event(&self.state, &f_t).max(0.0);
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
                let f3 = self.forces3(&f_t, t, tau);
                let trial = self.rk4(&self.state, tau, &f3);
                let phi = self.min_event(&trial.0, &f3[2]);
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
            let ev = self.event_values(&s, &f_event);
            let candidates: [bool; C] =
                std::array::from_fn(|c| ev[c] < 0.0 || self.modes[c] == ContactState::Stick);
            for i in 0..3 {
                self.work[i] += work[i];
            }
            let loss = self.decide_modes(&mut s, &f_event, candidates);
            self.work[2] += loss;
            self.state = s;
            t += hi;
        }
        // Too many events in one step (a pathological case): finish in the current modes.
        let h_rem = t_end - t;
        if h_rem > 0.0 {
            let f3 = self.forces3(&self.forces_exact(t), t, h_rem);
            let (end, work) = self.rk4(&self.state, h_rem, &f3);
            self.accept(end, work);
        }
    }

    fn accept(&mut self, s: State<N>, work: [f64; 3]) {
        self.state = s;
        for i in 0..3 {
            self.work[i] += work[i];
        }
    }

    /// Gives the bodies joined by candidate contacts their group's common (momentum-preserving)
    /// velocity, then sets the contact modes that are consistent at `s` (see the module docs).
    /// Returns the kinetic energy removed [J].
    fn decide_modes(&mut self, s: &mut State<N>, f: &[f64; N], candidates: [bool; C]) -> f64 {
        let dy = &self.dynamics;
        let active: [bool; C] = std::array::from_fn(|c| candidates[c] && dy.ft[c] > 0.0);
        let before = dy.kinetic_energy(s);
        let root = components::<N, C, L>(&active);
        let mut momentum = [0.0; N];
        let mut mass = [0.0; N];
        let mut size = [0usize; N];
        for i in 0..N {
            let r = root[i];
            momentum[r] = if size[r] == 0 {
                dy.mass[i] * s.v[i]
            } else {
                momentum[r] + dy.mass[i] * s.v[i]
            };
            mass[r] = if size[r] == 0 {
                dy.mass[i]
            } else {
                mass[r] + dy.mass[i]
            };
            size[r] += 1;
        }
        for i in 0..N {
            let r = root[i];
            if size[r] > 1 {
                s.v[i] = momentum[r] / mass[r];
            }
        }
        let loss = (before - dy.kinetic_energy(s)).max(0.0);
        let modes = self.consistent_modes(s, f, &active);
        self.set_modes(modes);
        loss
    }

    /// The consistent states of the `active` contacts at `s` by principal pivoting; the others
    /// keep theirs, and frictionless contacts always slip.
    fn consistent_modes(
        &self,
        s: &State<N>,
        f: &[f64; N],
        active: &[bool; C],
    ) -> [ContactState; C] {
        let dy = &self.dynamics;
        let mut modes = self.modes;
        for c in 0..C {
            if active[c] {
                modes[c] = ContactState::Stick;
            }
        }
        let k = active.iter().filter(|&&a| a).count();
        let mut solved = false;
        // A P-matrix problem ends in finitely many pivots; the cap only guards degenerate ties.
        for _ in 0..(4 * k + 4) {
            let e = self.eval_in(s, f, &modes);
            let wrong = (0..C).filter(|&c| active[c]).find_map(|c| match modes[c] {
                ContactState::Stick if e.g[c].abs() > dy.ft[c] * (1.0 + 1e-12) => Some((
                    c,
                    ContactState::Slip(if e.g[c] >= 0.0 { 1.0 } else { -1.0 }),
                )),
                ContactState::Slip(d) if d * (e.acc[L::ENDS[c].0] - e.acc[L::ENDS[c].1]) < 0.0 => {
                    Some((c, ContactState::Stick))
                }
                _ => None,
            });
            match wrong {
                None => {
                    solved = true;
                    break;
                }
                Some((c, m)) => modes[c] = m,
            }
        }
        if !solved {
            // No consistent set found (a degenerate tie): slip in the sense the stick force pushes.
            for c in 0..C {
                if active[c] {
                    modes[c] = ContactState::Stick;
                }
            }
            let e = self.eval_in(s, f, &modes);
            for c in 0..C {
                if active[c] {
                    modes[c] = ContactState::Slip(if e.g[c] >= 0.0 { 1.0 } else { -1.0 });
                }
            }
        }
        for c in 0..C {
            if dy.ft[c] == 0.0 {
                modes[c] = ContactState::Slip(1.0);
            }
        }
        modes
    }
}
