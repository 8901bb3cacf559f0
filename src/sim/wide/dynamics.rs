//! The equations of motion of any [`System`] on vectors sized at run time: rings of up to a
//! thousand blades, and every system under the Jenkins law (whose contacts carry a slider
//! state). The same equations as [`crate::sim::dynamics`], whose fixed-size arrays serve the
//! couples' hot loop.
//!
//! Contacts are of one of three kinds, by the law: *smooth* (g = Ft·s(v), also `sign`),
//! *rigid* stick (Coulomb, modified with vr = 0: a stuck contact joins its bodies into a group
//! that moves as one, see [`WideGroups`]) or *Jenkins* (a spring kt in series with a slider:
//! stuck, g = kt·(u − w) with the slider's anchor w; slipping, g = ±Ft; it never joins bodies).

use crate::model::friction::Friction;
use crate::model::system::{Coupling, System};
use crate::sim::dynamics::ContactState;

/// Positions [m] and velocities [m/s] of every body.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WideState {
    /// Displacements y_i [m].
    pub y: Vec<f64>,
    /// Velocities ẏ_i [m/s].
    pub v: Vec<f64>,
}

impl WideState {
    /// Every body at rest at 0.
    pub fn rest(n: usize) -> Self {
        WideState {
            y: vec![0.0; n],
            v: vec![0.0; n],
        }
    }
}

/// How the contacts of a system behave (one kind for all: the law is the system's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactKind {
    /// g = Ft·s(v) (smooth laws and plain sign).
    Smooth,
    /// True stick: stuck contacts join their bodies (Coulomb, modified with vr = 0).
    Rigid,
    /// A tangential spring of stiffness kt [N/m] in series with a Coulomb slider.
    Jenkins(f64),
}

/// Accelerations, contact forces and powers at one state (buffers reused between calls).
#[derive(Debug, Clone, Default)]
pub struct WideEval {
    /// Accelerations [m/s²].
    pub acc: Vec<f64>,
    /// Friction force of each contact [N] (the constraint force when rigidly stuck).
    pub g: Vec<f64>,
    /// Each body's force without the rigidly stuck contacts [N] (scratch).
    force: Vec<f64>,
    /// Power of the excitation forces [W].
    pub p_in: f64,
    /// Power dissipated by viscous damping [W].
    pub p_visc: f64,
    /// Power dissipated by friction [W] (a Jenkins spring's stored power excluded).
    pub p_fric: f64,
}

impl WideEval {
    /// Buffers for `n` bodies and `c` contacts.
    pub fn sized(n: usize, c: usize) -> Self {
        WideEval {
            acc: vec![0.0; n],
            g: vec![0.0; c],
            force: vec![0.0; n],
            ..Default::default()
        }
    }
}

/// Bodies joined by rigidly stuck contacts. A group moves as one body (its total force over
/// its total mass); the constraint forces of its contacts follow leaf by leaf, as in
/// [`crate::sim::dynamics::Groups`].
///
/// A closed loop of stuck contacts (a whole stuck ring) is statically indeterminate: any force
/// circulating round the loop may be added. One contact of each loop is *cut*; the forces are
/// the tree's plus a circulation q times the loop's response to a unit force in the cut, and q
/// is chosen to minimise the largest |g_c|/Ft_c, so the loop stays stuck exactly while some
/// admissible set of forces holds it and slips first where it must. (Two loops in one group,
/// which no ring has, leave the second cut carrying no force.)
#[derive(Debug, Clone, Default)]
pub struct WideGroups {
    count: usize,
    group_of: Vec<usize>,
    mass: Vec<f64>,
    order: Vec<(usize, bool)>,
    cuts: Vec<usize>,
}

const FREE: usize = usize::MAX;

/// The root (smallest body) of each body's component when the contacts in `joined` join them.
pub fn wide_components(n: usize, ends: &[(usize, usize)], joined: &[bool]) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for (c, &(a, b)) in ends.iter().enumerate() {
        if joined[c] {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                parent[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    (0..n).map(|i| find(&mut parent, i)).collect()
}

impl WideGroups {
    /// Whether any body is joined to another.
    #[inline]
    pub fn any(&self) -> bool {
        self.count > 0
    }

    /// The groups formed by the contacts in `stuck`.
    pub fn of(d: &WideDynamics, stuck: &[bool]) -> Self {
        let n = d.mass.len();
        if !stuck.iter().any(|&s| s) {
            return WideGroups::default();
        }
        let root = wide_components(n, &d.ends, stuck);
        let mut size = vec![0usize; n];
        for &r in &root {
            size[r] += 1;
        }
        let mut g = WideGroups {
            count: 0,
            group_of: vec![FREE; n],
            mass: Vec::new(),
            order: Vec::new(),
            cuts: Vec::new(),
        };
        let mut index = vec![FREE; n];
        for i in 0..n {
            let r = root[i];
            if size[r] < 2 {
                continue;
            }
            if index[r] == FREE {
                index[r] = g.count;
                g.mass.push(-0.0);
                g.count += 1;
            }
            g.group_of[i] = index[r];
            g.mass[index[r]] += d.mass[i];
        }
        // Elimination order: leaves first (a queue of bodies held by one stuck contact).
        let mut degree = vec![0usize; n];
        let mut incident: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (c, &(a, b)) in d.ends.iter().enumerate() {
            if stuck[c] {
                degree[a] += 1;
                degree[b] += 1;
                incident[a].push(c);
                incident[b].push(c);
            }
        }
        let mut done = vec![false; d.ends.len()];
        let mut queue: std::collections::VecDeque<usize> =
            (0..n).filter(|&i| degree[i] == 1).collect();
        let mut cut_group = vec![false; g.count];
        loop {
            g.eliminate_leaves(d, &mut queue, &mut degree, &incident, &mut done);
            // A stuck contact left over lies on a loop: cut it (one per group) and go on.
            let Some(c) = (0..d.ends.len())
                .find(|&c| stuck[c] && !done[c] && !cut_group[g.group_of[d.ends[c].0]])
            else {
                break;
            };
            cut_group[g.group_of[d.ends[c].0]] = true;
            g.cuts.push(c);
            done[c] = true;
            let (a, b) = d.ends[c];
            for i in [a, b] {
                degree[i] -= 1;
                if degree[i] == 1 {
                    queue.push_back(i);
                }
            }
        }
        g
    }

    /// Takes the stuck contacts of leaf bodies into the elimination order until none is left.
    fn eliminate_leaves(
        &mut self,
        d: &WideDynamics,
        queue: &mut std::collections::VecDeque<usize>,
        degree: &mut [usize],
        incident: &[Vec<usize>],
        done: &mut [bool],
    ) {
        let g = self;
        while let Some(i) = queue.pop_front() {
            if degree[i] != 1 {
                continue;
            }
            let Some(&c) = incident[i].iter().find(|&&c| !done[c]) else {
                continue;
            };
            done[c] = true;
            let (a, b) = d.ends[c];
            g.order.push((c, i == a));
            degree[a] -= 1;
            degree[b] -= 1;
            let other = if i == a { b } else { a };
            if degree[other] == 1 {
                queue.push_back(other);
            }
        }
    }

    /// Replaces the accelerations of grouped bodies by their group's and fills in the stuck
    /// contacts' constraint forces; `force` is each body's force without them.
    fn constrain(&self, d: &WideDynamics, force: &mut [f64], acc: &mut [f64], g: &mut [f64]) {
        let mut total = vec![-0.0; self.count];
        for (i, &k) in self.group_of.iter().enumerate() {
            if k != FREE {
                total[k] += force[i];
            }
        }
        for (i, &k) in self.group_of.iter().enumerate() {
            if k != FREE {
                acc[i] = total[k] / self.mass[k];
            }
        }
        if self.cuts.is_empty() {
            self.eliminate(d, force, acc, g);
            return;
        }
        let base = force.to_vec();
        for &c in &self.cuts {
            g[c] = 0.0;
        }
        self.eliminate(d, force, acc, g);
        let g0 = g.to_vec();
        for &cut in &self.cuts {
            // The loop's response r to a unit force in the cut, then the circulation q.
            let mut f1 = base.clone();
            let (a, b) = d.ends[cut];
            f1[a] -= 1.0;
            f1[b] += 1.0;
            let mut g1 = g0.clone();
            self.eliminate(d, &mut f1, acc, &mut g1);
            g1[cut] = 1.0;
            let on_loop: Vec<(f64, f64, f64)> = (0..g.len())
                .filter(|&k| d.ft[k] > 0.0 && (g1[k] - g0[k]).abs() > 0.5)
                .map(|k| (g0[k], g1[k] - g0[k], d.ft[k]))
                .collect();
            let worst = |q: f64| {
                on_loop
                    .iter()
                    .map(|(x, r, ft)| (x + q * r).abs() / ft)
                    .fold(0.0, f64::max)
            };
            let (mut lo, mut hi) = on_loop
                .iter()
                .fold((0.0f64, 0.0f64), |(lo, hi), (x, r, _)| {
                    (lo.min(-x / r), hi.max(-x / r))
                });
            for _ in 0..100 {
                let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                if worst(m1) <= worst(m2) {
                    hi = m2;
                } else {
                    lo = m1;
                }
            }
            let q = 0.5 * (lo + hi);
            for k in 0..g.len() {
                let r = if k == cut { 1.0 } else { g1[k] - g0[k] };
                if r != 0.0 {
                    g[k] += q * r;
                }
            }
        }
    }

    /// The tree's constraint forces, leaf by leaf (cut contacts keep the force in `g`, which
    /// `force` must already include).
    fn eliminate(&self, d: &WideDynamics, force: &mut [f64], acc: &[f64], g: &mut [f64]) {
        for &(c, leaf_a) in &self.order {
            let (a, b) = d.ends[c];
            if leaf_a {
                g[c] = force[a] - d.mass[a] * acc[a];
                force[b] += g[c];
            } else {
                g[c] = d.mass[b] * acc[b] - force[b];
                force[a] -= g[c];
            }
        }
    }
}

/// A system's equations on run-time sized vectors.
#[derive(Debug, Clone)]
pub struct WideDynamics {
    system: System,
    /// Masses [kg].
    pub mass: Vec<f64>,
    inv_mass: Vec<f64>,
    stiffness: Vec<f64>,
    damping: Vec<f64>,
    couplings: Vec<Coupling>,
    /// (a, b) of each contact.
    pub ends: Vec<(usize, usize)>,
    /// Friction force Ft of each contact [N].
    pub ft: Vec<f64>,
    force_amp: Vec<f64>,
    cos_delay: Vec<f64>,
    sin_delay: Vec<f64>,
    /// The friction law.
    pub friction: Friction,
    /// How the contacts behave.
    pub kind: ContactKind,
}

impl WideDynamics {
    /// The equations of `system`.
    pub fn new(system: &System) -> Self {
        let n = system.dof();
        let mass: Vec<f64> = system.bodies.iter().map(|b| b.mass_kg).collect();
        let (mut force_amp, mut cos_delay, mut sin_delay) =
            (vec![0.0; n], vec![1.0; n], vec![0.0; n]);
        for f in &system.forcing {
            force_amp[f.body] = f.amplitude_n;
            (cos_delay[f.body], sin_delay[f.body]) = f.cos_sin_delay();
        }
        let kind = match system.friction.tangential_stiffness() {
            Some(kt) => ContactKind::Jenkins(kt),
            None if system.friction.has_stick() => ContactKind::Rigid,
            None => ContactKind::Smooth,
        };
        WideDynamics {
            system: system.clone(),
            inv_mass: mass.iter().map(|m| 1.0 / m).collect(),
            mass,
            stiffness: system.bodies.iter().map(|b| b.stiffness_n_m).collect(),
            damping: system.bodies.iter().map(|b| b.damping_ns_m).collect(),
            couplings: system.couplings.clone(),
            ends: system.contacts.iter().map(|c| (c.a, c.b)).collect(),
            ft: system.contacts.iter().map(|c| c.ft_n).collect(),
            force_amp,
            cos_delay,
            sin_delay,
            friction: system.friction,
            kind,
        }
    }

    /// Number of bodies.
    pub fn bodies(&self) -> usize {
        self.mass.len()
    }

    /// Number of contacts.
    pub fn contacts(&self) -> usize {
        self.ends.len()
    }

    /// Relative velocity of contact `c` [m/s].
    #[inline(always)]
    pub fn relative_velocity(&self, s: &WideState, c: usize) -> f64 {
        let (a, b) = self.ends[c];
        s.v[a] - s.v[b]
    }

    /// Relative displacement of contact `c` [m].
    #[inline(always)]
    pub fn relative_displacement(&self, s: &WideState, c: usize) -> f64 {
        let (a, b) = self.ends[c];
        s.y[a] - s.y[b]
    }

    /// Kinetic plus potential energy of the bodies and couplings [J] (without Jenkins springs).
    pub fn stored_energy(&self, s: &WideState) -> f64 {
        self.system.stored_energy(&s.y, &s.v)
    }

    /// Kinetic energy [J].
    pub fn kinetic_energy(&self, s: &WideState) -> f64 {
        (0..self.bodies())
            .map(|i| 0.5 * self.mass[i] * s.v[i] * s.v[i])
            .sum()
    }

    /// The excitation force on each body [N], written into `f`.
    #[inline]
    pub fn forces_into(&self, cos_theta: f64, sin_theta: f64, f: &mut [f64]) {
        for (i, fi) in f.iter_mut().enumerate() {
            *fi =
                self.force_amp[i] * (cos_theta * self.cos_delay[i] + sin_theta * self.sin_delay[i]);
        }
    }

    /// The excitation forces [N].
    pub fn forces(&self, cos_theta: f64, sin_theta: f64) -> Vec<f64> {
        let mut f = vec![0.0; self.bodies()];
        self.forces_into(cos_theta, sin_theta, &mut f);
        f
    }

    /// Evaluates accelerations, forces and powers at `s` under excitation `f`, contact states
    /// `modes`, Jenkins anchors `anchor` [m] and rigid `groups`, into `out`.
    pub fn eval(
        &self,
        s: &WideState,
        f: &[f64],
        modes: &[ContactState],
        anchor: &[f64],
        groups: &WideGroups,
        out: &mut WideEval,
    ) {
        let n = self.bodies();
        let mut p_visc = 0.0;
        for i in 0..n {
            out.force[i] = f[i] - self.damping[i] * s.v[i] - self.stiffness[i] * s.y[i];
            p_visc += self.damping[i] * s.v[i] * s.v[i];
        }
        for cp in &self.couplings {
            let dv = s.v[cp.a] - s.v[cp.b];
            let fc = cp.stiffness_n_m * (s.y[cp.a] - s.y[cp.b]) + cp.damping_ns_m * dv;
            out.force[cp.a] -= fc;
            out.force[cp.b] += fc;
            p_visc += cp.damping_ns_m * dv * dv;
        }
        let mut p_fric = 0.0;
        for (c, &(a, b)) in self.ends.iter().enumerate() {
            let v = s.v[a] - s.v[b];
            let (g, dissipates) = match (self.kind, modes[c]) {
                (ContactKind::Smooth, _) => (self.ft[c] * self.friction.s(v), true),
                (ContactKind::Rigid, ContactState::Slip(d)) => {
                    (self.ft[c] * d * self.friction.coulomb_slip(v.abs()), true)
                }
                (ContactKind::Rigid, ContactState::Stick) => (0.0, true),
                (ContactKind::Jenkins(_), ContactState::Slip(d)) => (self.ft[c] * d, true),
                (ContactKind::Jenkins(kt), ContactState::Stick) => {
                    (kt * (s.y[a] - s.y[b] - anchor[c]), false)
                }
            };
            out.g[c] = g;
            out.force[a] -= g;
            out.force[b] += g;
            if dissipates {
                p_fric += g * v;
            }
        }
        for i in 0..n {
            out.acc[i] = out.force[i] * self.inv_mass[i];
        }
        if groups.any() {
            groups.constrain(self, &mut out.force, &mut out.acc, &mut out.g);
            // Stuck rigid contacts have v = 0 and so no power; their forces were 0 above.
        }
        let mut p_in = 0.0;
        for i in 0..n {
            p_in += f[i] * s.v[i];
        }
        out.p_in = p_in;
        out.p_visc = p_visc;
        out.p_fric = p_fric;
    }
}
