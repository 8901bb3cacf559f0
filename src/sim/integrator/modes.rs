//! The contact modes of the integrator: their event functions (≥ 0 while a mode holds) and
//! the switches at an event — a Jenkins or 2-D contact's stick, slip, open and close, and rigid
//! stick's complementarity problem solved by principal pivoting (see the parent's docs).

use super::{Integrator, sign};
use crate::model::friction::Normal;
use crate::sim::dynamics::{
    BodyBuf, CONTACT2D, ContactBuf, ContactKind, ContactState, Dynamics, Eval, Groups, JENKINS,
    Layout, RIGID, SMOOTH, Slots, State, components, contact2d_forces,
};

/// Contact modes with the Jenkins anchors, and the rigid groups they form.
#[derive(Debug)]
pub(super) struct Modes<L: Layout> {
    pub(super) state: ContactBuf<L, ContactState>,
    pub(super) anchor: ContactBuf<L>,
    pub(super) groups: Groups<L>,
}

impl<L: Layout> Clone for Modes<L> {
    fn clone(&self) -> Self {
        Modes {
            state: self.state.clone(),
            anchor: self.anchor.clone(),
            groups: self.groups.clone(),
        }
    }
}

/// The smallest event function value at `s` in modes `m` (≥ 0 while every mode holds) under
/// contact kind `KIND`, without allocating; `probe` takes the constraint forces when rigid
/// groups exist.
#[inline(always)]
pub(super) fn min_event<L: Layout, const KIND: u8>(
    d: &Dynamics<L>,
    m: &Modes<L>,
    probe: &mut Eval<L>,
    s: &State<L>,
    f: &BodyBuf<L>,
) -> f64 {
    if KIND == SMOOTH {
        return f64::INFINITY;
    }
    // Rigidly stuck contacts exist exactly when groups do; only then are constraint forces
    // needed. A stuck Jenkins contact's force is its spring's.
    if KIND == RIGID && m.groups.any() {
        d.eval_for::<RIGID, false>(s, f, &m.state, &m.anchor, &m.groups, probe);
    }
    let mut least = f64::INFINITY;
    for c in 0..d.contacts() {
        if !d.kind.acts(d.ft[c]) {
            continue;
        }
        least = least.min(event_of::<L, KIND>(d, m, &probe.g, s, c));
    }
    least
}

/// The event function of contact `c` at `s` in modes `m` (≥ 0 while its mode holds), given
/// the rigid constraint forces `g` where groups exist:
/// - slipping in sense d: d·v (rigid, Jenkins); the 2-D slider's d·ẇ, and its normal load;
/// - stuck: Ft − |g| (rigid: the constraint force), Ft − |kt·(u − w)| (Jenkins),
///   μN − |T| (2-D, with N = n0 + kn·u sin α unclamped, so that it turns negative on opening);
/// - open (2-D): −(n0 + kn·u sin α), which turns positive when the contact closes.
#[inline(always)]
fn event_of<L: Layout, const KIND: u8>(
    d: &Dynamics<L>,
    m: &Modes<L>,
    g: &ContactBuf<L>,
    s: &State<L>,
    c: usize,
) -> f64 {
    if KIND == CONTACT2D {
        let ContactKind::Contact2d(kt, n) = d.kind else {
            unreachable!("a 2-D law")
        };
        let u = d.relative_displacement(s, c);
        // Unclamped: μ times it is the slip limit while positive.
        let load = n.pressing(d.ft[c], u);
        return match m.state[c] {
            ContactState::Slip(dir) => {
                let v = d.relative_velocity(s, c);
                let w_dot = v * (dir * n.cos_alpha - n.limit_slope() / kt);
                w_dot.min(load)
            }
            ContactState::Stick => n.mu * load - (kt * (u * n.cos_alpha - m.anchor[c])).abs(),
            ContactState::Open => -load,
        };
    }
    match m.state[c] {
        ContactState::Slip(dir) => dir * d.relative_velocity(s, c),
        ContactState::Stick if KIND == JENKINS => {
            let ContactKind::Jenkins(kt) = d.kind else {
                unreachable!("a Jenkins law")
            };
            let u = d.relative_displacement(s, c);
            d.ft[c] - (kt * (u - m.anchor[c])).abs()
        }
        ContactState::Stick => d.ft[c] - g[c].abs(),
        ContactState::Open => unreachable!("only 2-D contacts open"),
    }
}

impl<L: Layout> Integrator<L> {
    /// Event function values in the current modes: ≥ 0 while they hold.
    pub(super) fn event_values(&self, s: &State<L>, f: &BodyBuf<L>) -> ContactBuf<L> {
        let d = &self.dynamics;
        // Rigidly stuck contacts exist exactly when groups do; only then are constraint forces
        // needed. A stuck Jenkins contact's force is its spring's.
        let e = self.modes.groups.any().then(|| {
            let mut e = self.scratch.probe.clone();
            self.eval_with(s, f, &self.modes, &mut e);
            e
        });
        let mut out = d.layout.contacts().buf(f64::INFINITY);
        let g = e.map_or_else(|| d.layout.contacts().buf(0.0), |e| e.g);
        for c in 0..d.contacts() {
            if !d.kind.acts(d.ft[c]) || d.kind == ContactKind::Smooth {
                continue;
            }
            out[c] = match d.kind {
                ContactKind::Contact2d(..) => event_of::<L, CONTACT2D>(d, &self.modes, &g, s, c),
                ContactKind::Jenkins(_) => event_of::<L, JENKINS>(d, &self.modes, &g, s, c),
                _ => event_of::<L, RIGID>(d, &self.modes, &g, s, c),
            };
        }
        out
    }

    /// Switches the Jenkins contacts whose event function went negative: a stuck one slips in
    /// the sense of its force; a slipping one sticks with the anchor that keeps its force.
    pub(super) fn switch_jenkins(&mut self, s: &State<L>, f: &BodyBuf<L>, ev: &[f64]) {
        if let ContactKind::Contact2d(kt, n) = self.dynamics.kind {
            return self.switch_contact2d(s, ev, kt, &n);
        }
        let ContactKind::Jenkins(kt) = self.dynamics.kind else {
            return;
        };
        let mut e = self.scratch.probe.clone();
        self.eval_with(s, f, &self.modes, &mut e);
        for c in (0..ev.len()).filter(|&c| ev[c] < 0.0) {
            match self.modes.state[c] {
                ContactState::Stick => {
                    // Located just past the event, the spring holds a little more than Ft:
                    // the slider gives way to Ft at once, dissipating the excess.
                    let ft = self.dynamics.ft[c];
                    self.work[2] += (0.5 * (e.g[c] * e.g[c] - ft * ft) / kt).max(0.0);
                    self.modes.state[c] = ContactState::Slip(sign(e.g[c]));
                }
                ContactState::Slip(dir) => {
                    let u = self.dynamics.relative_displacement(s, c);
                    self.modes.anchor[c] = u - dir * self.dynamics.ft[c] / kt;
                    self.modes.state[c] = ContactState::Stick;
                }
                ContactState::Open => unreachable!("only 2-D contacts open"),
            }
        }
    }

    /// Switches the 2-D contacts whose event function went negative (located just past it):
    /// one whose normal load n0 + kn·u sin α is no longer positive opens (its slider follows,
    /// the spring's little excess dissipated); a stuck one slips in the sense of its force; a
    /// slipping one sticks with the anchor that keeps its force; an open one closes, stuck
    /// unless the tangential force would outgrow the slip limit at once (kt·|u̇ cos α| >
    /// μ·kn·u̇ sin α), then slipping in the sense of u̇ cos α.
    fn switch_contact2d(&mut self, s: &State<L>, ev: &[f64], kt: f64, n: &Normal) {
        for c in (0..ev.len()).filter(|&c| ev[c] < 0.0) {
            let d = &self.dynamics;
            let (u, v, ft) = (
                d.relative_displacement(s, c),
                d.relative_velocity(s, c),
                d.ft[c],
            );
            let load = n.pressing(ft, u);
            let ut = u * n.cos_alpha;
            let (t, _, _) =
                contact2d_forces(kt, n, ft, self.modes.state[c], u, v, self.modes.anchor[c]);
            let limit = n.limit(ft, u);
            let next = match self.modes.state[c] {
                _ if load <= 0.0 && self.modes.state[c] != ContactState::Open => {
                    self.work[2] += (0.5 * t * t / kt).max(0.0);
                    self.modes.anchor[c] = ut;
                    ContactState::Open
                }
                ContactState::Stick => {
                    self.work[2] += (0.5 * (t * t - limit * limit) / kt).max(0.0);
                    ContactState::Slip(sign(t))
                }
                ContactState::Slip(dir) => {
                    self.modes.anchor[c] = ut - dir * limit / kt;
                    ContactState::Stick
                }
                ContactState::Open => {
                    let (rate_t, rate_limit) = (kt * v * n.cos_alpha, n.limit_slope() * v);
                    if rate_t.abs() <= rate_limit {
                        self.modes.anchor[c] = ut;
                        ContactState::Stick
                    } else {
                        ContactState::Slip(sign(rate_t))
                    }
                }
            };
            self.modes.state[c] = next;
        }
    }

    pub(super) fn set_modes(&mut self, state: ContactBuf<L, ContactState>) {
        self.modes.groups = self.dynamics.groups(self.stuck(&state).as_ref());
        self.modes.state = state;
    }

    /// Which contacts `state` has stuck.
    fn stuck(&self, state: &ContactBuf<L, ContactState>) -> ContactBuf<L, bool> {
        let mut stuck = self.dynamics.layout.contacts().buf(false);
        for c in 0..self.dynamics.contacts() {
            stuck[c] = state[c] == ContactState::Stick;
        }
        stuck
    }

    /// Rigid contacts: gives the bodies joined by candidate contacts their group's common
    /// (momentum-preserving) velocity, then sets the contact modes that are consistent at `s`
    /// (see the module docs). Returns the kinetic energy removed [J].
    pub(super) fn decide_modes(
        &mut self,
        s: &mut State<L>,
        f: &BodyBuf<L>,
        candidates: &[bool],
    ) -> f64 {
        let d = &self.dynamics;
        let (n, nb) = (d.bodies(), d.layout.bodies());
        let mut active = d.layout.contacts().buf(false);
        for c in 0..d.contacts() {
            active[c] = candidates[c] && d.ft[c] > 0.0;
        }
        let before = d.kinetic_energy(s);
        let root = components(&d.layout, active.as_ref());
        let (mut momentum, mut mass, mut size) = (nb.buf(0.0), nb.buf(0.0), nb.buf(0usize));
        for i in 0..n {
            let r = root[i];
            momentum[r] = if size[r] == 0 {
                d.mass[i] * s.v[i]
            } else {
                momentum[r] + d.mass[i] * s.v[i]
            };
            mass[r] = if size[r] == 0 {
                d.mass[i]
            } else {
                mass[r] + d.mass[i]
            };
            size[r] += 1;
        }
        for i in 0..n {
            let r = root[i];
            if size[r] > 1 {
                s.v[i] = momentum[r] / mass[r];
            }
        }
        let loss = (before - d.kinetic_energy(s)).max(0.0);
        let modes = self.consistent_modes(s, f, active.as_ref());
        self.set_modes(modes);
        loss
    }

    fn eval_in(
        &self,
        s: &State<L>,
        f: &BodyBuf<L>,
        state: &ContactBuf<L, ContactState>,
    ) -> Eval<L> {
        let m = Modes {
            state: state.clone(),
            anchor: self.modes.anchor.clone(),
            groups: self.dynamics.groups(self.stuck(state).as_ref()),
        };
        let mut e = self.scratch.probe.clone();
        self.eval_with(s, f, &m, &mut e);
        e
    }

    /// The consistent states of the `active` rigid contacts at `s` by principal pivoting; the
    /// others keep theirs, and frictionless contacts always slip.
    fn consistent_modes(
        &self,
        s: &State<L>,
        f: &BodyBuf<L>,
        active: &[bool],
    ) -> ContactBuf<L, ContactState> {
        let d = &self.dynamics;
        let ends = d.layout.ends();
        let mut modes = self.modes.state.clone();
        for c in 0..active.len() {
            if active[c] {
                modes[c] = ContactState::Stick;
            }
        }
        let k = active.iter().filter(|&&a| a).count();
        let mut solved = false;
        // A P-matrix problem ends in finitely many pivots; the cap only guards degenerate ties.
        for _ in 0..(4 * k + 4) {
            let e = self.eval_in(s, f, &modes);
            let wrong = (0..active.len())
                .filter(|&c| active[c])
                .find_map(|c| match modes[c] {
                    ContactState::Stick if e.g[c].abs() > d.ft[c] * (1.0 + 1e-12) => {
                        Some((c, ContactState::Slip(sign(e.g[c]))))
                    }
                    ContactState::Slip(dir) => {
                        let (a, b) = ends[c];
                        (dir * (e.acc[a] - e.acc[b]) < 0.0).then_some((c, ContactState::Stick))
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
            for c in 0..active.len() {
                if active[c] {
                    modes[c] = ContactState::Stick;
                }
            }
            let e = self.eval_in(s, f, &modes);
            for c in 0..active.len() {
                if active[c] {
                    modes[c] = ContactState::Slip(sign(e.g[c]));
                }
            }
        }
        for c in 0..active.len() {
            if d.ft[c] == 0.0 {
                modes[c] = ContactState::Slip(1.0);
            }
        }
        modes
    }
}
