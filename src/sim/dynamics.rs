//! The equations of motion of a [`System`], generic over how its arrays are stored: fixed-size
//! arrays for the couples (`Dynamics<Pair>`, `Dynamics<Star>`: the hot loop indexes registers)
//! and vectors sized at run time for everything else (`Dynamics<Any>`: rings of up to a
//! thousand blades). One implementation; the [`Layout`] only says how big the arrays are and
//! which bodies each contact joins.
//!
//! Body i: m_i ÿ_i + b_i ẏ_i + k_i y_i = F_i − Σ couplings − Σ contacts, where contact c between
//! bodies a and b puts −g_c on a and +g_c on b (relative velocity v_c = ẏ_a − ẏ_b), and a linear
//! coupling puts −(k (y_a − y_b) + d (ẏ_a − ẏ_b)) on a and the opposite on b.
//!
//! Contacts are of one of three kinds, by the law ([`ContactKind`]): *smooth* (g = Ft·s(v),
//! also `sign`), *rigid* stick (Coulomb, modified with vr = 0: a stuck contact joins its bodies
//! into a group that moves as one, see [`Groups`]) or *Jenkins* (a spring kt in series with a
//! slider: stuck, g = kt·(u − w) with the slider's anchor w; slipping, g = ±Ft; it never joins
//! bodies), or *2-D* (the Jenkins element along a contact plane inclined at α under the normal
//! load N(u) = max(0, n0 + kn·u sin α): slip limit μN, open at N = 0; see
//! [`crate::model::friction::Normal`]).

use std::fmt::Debug;

pub use super::layout::{Any, BodyBuf, Buf, ContactBuf, Item, Layout, Pair, Slots, Star, State};
use crate::model::friction::{Friction, Normal};
use crate::model::system::{Coupling, System};

/// State of a contact under a stick law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactState {
    /// Slipping with relative velocity of sign `+1.0` or `-1.0`; force Ft in that sense.
    Slip(f64),
    /// Stuck: zero relative velocity (rigid), or the Jenkins spring holding.
    Stick,
    /// Open: a 2-D contact whose normal load is zero transmits no force (its slider follows).
    Open,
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
    /// The 2-D contact: a tangential spring kt [N/m] and slider under a normal load.
    Contact2d(f64, Normal),
}

/// [`ContactKind`] as a compile-time constant of the hot loop: smooth.
pub const SMOOTH: u8 = 0;
/// … rigid stick.
pub const RIGID: u8 = 1;
/// … Jenkins.
pub const JENKINS: u8 = 2;
/// … the 2-D contact.
pub const CONTACT2D: u8 = 3;

impl ContactKind {
    /// The kind's compile-time code ([`SMOOTH`], [`RIGID`], [`JENKINS`]).
    pub fn code(self) -> u8 {
        match self {
            ContactKind::Smooth => SMOOTH,
            ContactKind::Rigid => RIGID,
            ContactKind::Jenkins(_) => JENKINS,
            ContactKind::Contact2d(..) => CONTACT2D,
        }
    }

    /// Whether a contact of rest slip force `ft_n` takes part in the friction at all: any
    /// force under the 2-D law (a contact without preload can still be pressed shut), a
    /// positive one under the others.
    #[inline(always)]
    pub fn acts(self, ft_n: f64) -> bool {
        ft_n > 0.0 || matches!(self, ContactKind::Contact2d(..))
    }
}

/// A 2-D contact's tangential force T, normal load N and friction power T·ẇ [W] in `state`, at
/// relative displacement `u` and velocity `v`, rest slip force `ft`, slider position `w`.
#[inline(always)]
pub fn contact2d_forces(
    kt: f64,
    n: &Normal,
    ft: f64,
    state: ContactState,
    u: f64,
    v: f64,
    w: f64,
) -> (f64, f64, f64) {
    match state {
        ContactState::Open => (0.0, 0.0, 0.0),
        ContactState::Stick => (kt * (u * n.cos_alpha - w), n.load(ft, u), 0.0),
        ContactState::Slip(d) => {
            let limit = n.limit(ft, u);
            let t = d * limit;
            // The slider moves at ẇ = u̇_t − Ṫ/kt, Ṫ = d·μ·kn·u̇_n.
            let w_dot = v * (n.cos_alpha - d * n.limit_slope() / kt);
            (t, limit / n.mu, t * w_dot)
        }
    }
}

/// Accelerations, contact forces and powers at one state (buffers reused between calls).
pub struct Eval<L: Layout> {
    /// Accelerations [m/s²].
    pub acc: BodyBuf<L>,
    /// Friction force of each contact [N] (the constraint force when rigidly stuck).
    pub g: ContactBuf<L>,
    /// Each body's force without the rigidly stuck contacts [N] (scratch).
    force: BodyBuf<L>,
    /// Power of the excitation forces [W].
    pub p_in: f64,
    /// Power dissipated by viscous damping [W].
    pub p_visc: f64,
    /// Power dissipated by friction [W] (a Jenkins spring's stored power excluded).
    pub p_fric: f64,
}

impl<L: Layout> Eval<L> {
    /// Buffers for the bodies and contacts of `layout`.
    pub fn sized(layout: &L) -> Self {
        Eval {
            acc: layout.bodies().buf(0.0),
            g: layout.contacts().buf(0.0),
            force: layout.bodies().buf(0.0),
            p_in: 0.0,
            p_visc: 0.0,
            p_fric: 0.0,
        }
    }
}

impl<L: Layout> Clone for Eval<L> {
    fn clone(&self) -> Self {
        Eval {
            acc: self.acc.clone(),
            g: self.g.clone(),
            force: self.force.clone(),
            p_in: self.p_in,
            p_visc: self.p_visc,
            p_fric: self.p_fric,
        }
    }
}

impl<L: Layout> Debug for Eval<L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Eval")
            .field("acc", &self.acc)
            .field("g", &self.g)
            .field("p_in", &self.p_in)
            .field("p_visc", &self.p_visc)
            .field("p_fric", &self.p_fric)
            .finish()
    }
}

/// The mark of a body in no group.
const FREE: usize = usize::MAX;

/// Bodies joined by rigidly stuck contacts, found whenever the contact states change.
///
/// A group moves as one rigid body: its acceleration is its total force over its total mass.
/// The constraint forces of its stuck contacts are then found leaf by leaf: a body held by a
/// single stuck contact needs exactly g = F_body − m·a from it; that force is passed on to the
/// other side and the body removed, until the group's tree of stuck contacts is used up.
///
/// A closed loop of stuck contacts (a whole stuck ring) is statically indeterminate: any force
/// circulating round the loop may be added. One contact of each loop is *cut*; the forces are
/// the tree's plus a circulation q times the loop's response to a unit force in the cut, and q
/// is chosen to minimise the largest |g_c|/Ft_c, so the loop stays stuck exactly while some
/// admissible set of forces holds it and slips first where it must. (Two loops in one group,
/// which no ring has, leave the second cut carrying no force.)
pub struct Groups<L: Layout> {
    /// Number of groups of two or more bodies.
    count: usize,
    /// The group of each body, or `FREE`.
    group_of: BodyBuf<L, usize>,
    /// Each group's total mass [kg].
    mass: BodyBuf<L>,
    /// Stuck contacts in elimination order, with whether the leaf is the contact's side a.
    order: ContactBuf<L, (usize, bool)>,
    /// Length of `order`.
    eliminated: usize,
    /// The contacts cut to open loops.
    cuts: Vec<usize>,
    /// The common case, done with fixed indices: one group, whose stuck contacts are eliminated
    /// in index order from their side a; `member` are its bodies and `stuck` its contacts.
    simple: bool,
    member: BodyBuf<L, bool>,
    stuck: ContactBuf<L, bool>,
}

impl<L: Layout> Clone for Groups<L> {
    fn clone(&self) -> Self {
        Groups {
            count: self.count,
            group_of: self.group_of.clone(),
            mass: self.mass.clone(),
            order: self.order.clone(),
            eliminated: self.eliminated,
            cuts: self.cuts.clone(),
            simple: self.simple,
            member: self.member.clone(),
            stuck: self.stuck.clone(),
        }
    }
}

impl<L: Layout> Debug for Groups<L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Groups")
            .field("count", &self.count)
            .field("group_of", &self.group_of)
            .field("order", &&self.order.as_ref()[..self.eliminated])
            .field("cuts", &self.cuts)
            .finish()
    }
}

/// The root (smallest body) of each body's component when the contacts in `joined` join them.
pub fn components<L: Layout>(layout: &L, joined: &[bool]) -> BodyBuf<L, usize> {
    let mut parent = layout.bodies().buf(0usize);
    for (i, p) in parent.as_mut().iter_mut().enumerate() {
        *p = i;
    }
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for (c, &(a, b)) in layout.ends().iter().enumerate() {
        if joined[c] {
            let p = parent.as_mut();
            let (ra, rb) = (find(p, a), find(p, b));
            if ra != rb {
                // The smaller index is the root, so roots are the groups' first bodies.
                p[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    for i in 0..layout.bodies().count() {
        let r = find(parent.as_mut(), i);
        parent[i] = r;
    }
    parent
}

impl<L: Layout> Groups<L> {
    /// No body joined to another.
    pub fn none(layout: &L) -> Self {
        Groups {
            count: 0,
            group_of: layout.bodies().buf(FREE),
            mass: layout.bodies().buf(0.0),
            order: layout.contacts().buf((0, true)),
            eliminated: 0,
            cuts: Vec::new(),
            simple: false,
            member: layout.bodies().buf(false),
            stuck: layout.contacts().buf(false),
        }
    }

    /// Whether any body is joined to another.
    #[inline(always)]
    pub fn any(&self) -> bool {
        self.count > 0
    }

    /// The groups formed by the contacts in `stuck` (union–find over bodies).
    pub fn of(d: &Dynamics<L>, stuck: &[bool]) -> Self {
        let layout = &d.layout;
        let n = layout.bodies().count();
        let ends = layout.ends();
        let mut g = Self::none(layout);
        if !stuck.iter().any(|&s| s) {
            return g;
        }
        let root = components(layout, stuck);
        let mut size = vec![0usize; n];
        for &r in root.as_ref() {
            size[r] += 1;
        }
        let mut index = vec![FREE; n];
        for i in 0..n {
            let r = root[i];
            if size[r] < 2 {
                continue;
            }
            if index[r] == FREE {
                index[r] = g.count;
                // Sums start at −0, the identity of IEEE addition, and run in body order.
                g.mass[g.count] = -0.0;
                g.count += 1;
            }
            g.group_of[i] = index[r];
            g.mass[index[r]] += d.mass[i];
        }
        // Elimination order: leaves first (a queue of bodies held by one stuck contact).
        let mut degree = vec![0usize; n];
        let mut incident: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (c, &(a, b)) in ends.iter().enumerate() {
            if stuck[c] {
                degree[a] += 1;
                degree[b] += 1;
                incident[a].push(c);
                incident[b].push(c);
            }
        }
        let mut done = vec![false; ends.len()];
        let mut queue: std::collections::VecDeque<usize> =
            (0..n).filter(|&i| degree[i] == 1).collect();
        let mut cut_group = vec![false; g.count];
        loop {
            g.eliminate_leaves(ends, &mut queue, &mut degree, &incident, &mut done);
            // A stuck contact left over lies on a loop: cut it (one per group) and go on.
            let Some(c) = (0..ends.len())
                .find(|&c| stuck[c] && !done[c] && !cut_group[g.group_of[ends[c].0]])
            else {
                break;
            };
            cut_group[g.group_of[ends[c].0]] = true;
            g.cuts.push(c);
            done[c] = true;
            let (a, b) = ends[c];
            for i in [a, b] {
                degree[i] -= 1;
                if degree[i] == 1 {
                    queue.push_back(i);
                }
            }
        }
        let order = &g.order.as_ref()[..g.eliminated];
        let in_order = order
            .iter()
            .map(|&(c, _)| c)
            .eq((0..ends.len()).filter(|&c| stuck[c]));
        g.simple = g.count == 1
            && g.cuts.is_empty()
            && in_order
            && order.iter().all(|&(_, leaf_a)| leaf_a)
            && !order.is_empty();
        for i in 0..n {
            g.member[i] = g.group_of[i] == 0;
        }
        for (c, &s) in stuck.iter().enumerate() {
            g.stuck[c] = s;
        }
        g
    }

    /// Takes the stuck contacts of leaf bodies into the elimination order until none is left.
    fn eliminate_leaves(
        &mut self,
        ends: &[(usize, usize)],
        queue: &mut std::collections::VecDeque<usize>,
        degree: &mut [usize],
        incident: &[Vec<usize>],
        done: &mut [bool],
    ) {
        while let Some(i) = queue.pop_front() {
            if degree[i] != 1 {
                continue;
            }
            let Some(&c) = incident[i].iter().find(|&&c| !done[c]) else {
                continue;
            };
            done[c] = true;
            let (a, b) = ends[c];
            self.order[self.eliminated] = (c, i == a);
            self.eliminated += 1;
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
    #[inline(always)]
    fn constrain(
        &self,
        d: &Dynamics<L>,
        force: &mut BodyBuf<L>,
        acc: &mut BodyBuf<L>,
        g: &mut ContactBuf<L>,
    ) {
        let n = d.layout.bodies().count();
        if self.simple {
            let mut total = -0.0;
            for i in 0..n {
                if self.member[i] {
                    total += force[i];
                }
            }
            let a = total / self.mass[0];
            for i in 0..n {
                if self.member[i] {
                    acc[i] = a;
                }
            }
            let ends = d.layout.ends();
            for c in 0..d.layout.contacts().count() {
                if self.stuck[c] {
                    let (ia, ib) = ends[c];
                    g[c] = force[ia] - d.mass[ia] * a;
                    force[ib] += g[c];
                }
            }
            return;
        }
        self.constrain_general(d, force.as_mut(), acc.as_mut(), g.as_mut());
    }

    /// [`Groups::constrain`] for several groups or loops.
    #[inline(never)]
    fn constrain_general(
        &self,
        d: &Dynamics<L>,
        force: &mut [f64],
        acc: &mut [f64],
        g: &mut [f64],
    ) {
        let mut total = vec![-0.0; self.count];
        for (i, &k) in self.group_of.as_ref().iter().enumerate() {
            if k != FREE {
                total[k] += force[i];
            }
        }
        for (i, &k) in self.group_of.as_ref().iter().enumerate() {
            if k != FREE {
                acc[i] = total[k] / self.mass[k];
            }
        }
        if self.cuts.is_empty() {
            self.eliminate(d, force, acc, g);
            return;
        }
        let ends = d.layout.ends();
        let base = force.to_vec();
        for &c in &self.cuts {
            g[c] = 0.0;
        }
        self.eliminate(d, force, acc, g);
        let g0 = g.to_vec();
        for &cut in &self.cuts {
            // The loop's response r to a unit force in the cut, then the circulation q.
            let mut f1 = base.clone();
            let (a, b) = ends[cut];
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
    fn eliminate(&self, d: &Dynamics<L>, force: &mut [f64], acc: &[f64], g: &mut [f64]) {
        let ends = d.layout.ends();
        for &(c, leaf_a) in &self.order.as_ref()[..self.eliminated] {
            let (a, b) = ends[c];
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

/// Systems with at most this many contacts keep a table of all their stuck groups.
pub const GROUP_TABLE_CONTACTS: usize = 8;

/// A system's equations on the storage of layout `L`.
#[derive(Debug, Clone)]
pub struct Dynamics<L: Layout> {
    /// The general description it was specialised from (read off the hot loop only).
    system: System,
    /// The layout: sizes and contact ends.
    pub layout: L,
    /// Masses [kg].
    pub mass: BodyBuf<L>,
    inv_mass: BodyBuf<L>,
    stiffness: BodyBuf<L>,
    damping: BodyBuf<L>,
    couplings: Box<[Coupling]>,
    /// Friction force Ft of each contact [N].
    pub ft: ContactBuf<L>,
    force_amp: BodyBuf<L>,
    cos_delay: BodyBuf<L>,
    sin_delay: BodyBuf<L>,
    /// The friction law.
    pub friction: Friction,
    /// How the contacts behave.
    pub kind: ContactKind,
    /// The groups of every pattern of stuck contacts, indexed by the pattern's bits, for systems
    /// of up to [`GROUP_TABLE_CONTACTS`] contacts (mode decisions look them up many times).
    group_table: Box<[Groups<L>]>,
}

impl<L: Layout> Dynamics<L> {
    /// The equations of `system` on `layout`, which must fit it.
    pub fn new(system: &System, layout: L) -> Self {
        assert!(
            L::of(system).is_some(),
            "Dynamics built from a system whose contacts are not {:?}",
            layout.ends()
        );
        let (nb, nc) = (layout.bodies(), layout.contacts());
        let body = |f: fn(&crate::model::system::Body) -> f64| {
            let mut out = nb.buf(0.0);
            for (i, b) in system.bodies.iter().enumerate() {
                out[i] = f(b);
            }
            out
        };
        let mass = body(|b| b.mass_kg);
        let mut inv_mass = nb.buf(0.0);
        for i in 0..nb.count() {
            inv_mass[i] = 1.0 / mass[i];
        }
        let (mut force_amp, mut cos_delay, mut sin_delay) = (nb.buf(0.0), nb.buf(1.0), nb.buf(0.0));
        for f in &system.forcing {
            force_amp[f.body] = f.amplitude_n;
            (cos_delay[f.body], sin_delay[f.body]) = f.cos_sin_delay();
        }
        let mut ft = nc.buf(0.0);
        for (c, k) in system.contacts.iter().enumerate() {
            ft[c] = k.ft_n;
        }
        let kind = match (
            system.friction.tangential_stiffness(),
            system.friction.contact2d(),
        ) {
            (Some(kt), _) => ContactKind::Jenkins(kt),
            (None, Some((kt, normal))) => ContactKind::Contact2d(kt, normal),
            (None, None) if system.friction.has_stick() => ContactKind::Rigid,
            (None, None) => ContactKind::Smooth,
        };
        let mut d = Dynamics {
            system: system.clone(),
            mass,
            inv_mass,
            stiffness: body(|b| b.stiffness_n_m),
            damping: body(|b| b.damping_ns_m),
            couplings: system.couplings.clone().into_boxed_slice(),
            ft,
            force_amp,
            cos_delay,
            sin_delay,
            friction: system.friction,
            kind,
            group_table: Box::new([]),
            layout,
        };
        let c = nc.count();
        if kind == ContactKind::Rigid && c <= GROUP_TABLE_CONTACTS {
            d.group_table = (0..1usize << c)
                .map(|bits| {
                    let stuck: Vec<bool> = (0..c).map(|k| bits >> k & 1 == 1).collect();
                    Groups::of(&d, &stuck)
                })
                .collect();
        }
        d
    }

    /// The groups formed by the contacts in `stuck`.
    pub fn groups(&self, stuck: &[bool]) -> Groups<L> {
        if self.group_table.is_empty() {
            return Groups::of(self, stuck);
        }
        let bits = stuck
            .iter()
            .enumerate()
            .fold(0usize, |b, (c, &s)| b | (s as usize) << c);
        self.group_table[bits].clone()
    }

    /// Number of bodies.
    #[inline(always)]
    pub fn bodies(&self) -> usize {
        self.layout.bodies().count()
    }

    /// Number of contacts.
    #[inline(always)]
    pub fn contacts(&self) -> usize {
        self.layout.contacts().count()
    }

    /// Relative velocity of contact `c` [m/s].
    #[inline(always)]
    pub fn relative_velocity(&self, s: &State<L>, c: usize) -> f64 {
        let (a, b) = self.layout.ends()[c];
        s.v[a] - s.v[b]
    }

    /// Relative displacement of contact `c` [m].
    #[inline(always)]
    pub fn relative_displacement(&self, s: &State<L>, c: usize) -> f64 {
        let (a, b) = self.layout.ends()[c];
        s.y[a] - s.y[b]
    }

    /// Kinetic plus potential energy of the bodies and couplings [J] (without Jenkins springs).
    pub fn stored_energy(&self, s: &State<L>) -> f64 {
        self.system.stored_energy(s.y.as_ref(), s.v.as_ref())
    }

    /// Kinetic energy [J].
    pub fn kinetic_energy(&self, s: &State<L>) -> f64 {
        (0..self.bodies())
            .map(|i| 0.5 * self.mass[i] * s.v[i] * s.v[i])
            .sum()
    }

    /// The excitation force on each body [N] given cos θ and sin θ, A_i cos(θ − φ_i), written
    /// into `f`.
    #[inline(always)]
    pub fn forces_into(&self, cos_theta: f64, sin_theta: f64, f: &mut BodyBuf<L>) {
        for i in 0..self.bodies() {
            f[i] =
                self.force_amp[i] * (cos_theta * self.cos_delay[i] + sin_theta * self.sin_delay[i]);
        }
    }

    /// The excitation forces [N].
    pub fn forces(&self, cos_theta: f64, sin_theta: f64) -> BodyBuf<L> {
        let mut f = self.layout.bodies().buf(0.0);
        self.forces_into(cos_theta, sin_theta, &mut f);
        f
    }

    /// Evaluates accelerations, forces and powers at `s` under excitation `f`, contact states
    /// `modes`, Jenkins anchors `anchor` [m] and rigid `groups`, into `out`.
    #[inline(always)]
    pub fn eval(
        &self,
        s: &State<L>,
        f: &BodyBuf<L>,
        modes: &ContactBuf<L, ContactState>,
        anchor: &ContactBuf<L>,
        groups: &Groups<L>,
        out: &mut Eval<L>,
    ) {
        match self.kind {
            ContactKind::Smooth => self.eval_for::<SMOOTH, true>(s, f, modes, anchor, groups, out),
            ContactKind::Rigid => self.eval_for::<RIGID, true>(s, f, modes, anchor, groups, out),
            ContactKind::Jenkins(_) => {
                self.eval_for::<JENKINS, true>(s, f, modes, anchor, groups, out)
            }
            ContactKind::Contact2d(..) => {
                self.eval_for::<CONTACT2D, true>(s, f, modes, anchor, groups, out)
            }
        }
    }

    /// [`Dynamics::eval`] compiled for one contact kind (`KIND`, the code of
    /// [`Dynamics::kind`]), so the hot loop carries no law it does not use, and with or without
    /// the powers (`POWERS`; without them `out`'s powers are left as they were).
    #[inline(always)]
    pub fn eval_for<const KIND: u8, const POWERS: bool>(
        &self,
        s: &State<L>,
        f: &BodyBuf<L>,
        modes: &ContactBuf<L, ContactState>,
        anchor: &ContactBuf<L>,
        groups: &Groups<L>,
        out: &mut Eval<L>,
    ) {
        let n = self.bodies();
        // The bodies' forces: in registers where the sizes are fixed, in the reused buffer
        // where they are not.
        let mut local;
        let force: &mut BodyBuf<L> = if L::FIXED {
            local = self.layout.bodies().buf(0.0);
            &mut local
        } else {
            &mut out.force
        };
        let mut p_visc = 0.0;
        {
            let (f, y, v) = (&f.as_ref()[..n], &s.y.as_ref()[..n], &s.v.as_ref()[..n]);
            let (damping, stiffness) = (&self.damping.as_ref()[..n], &self.stiffness.as_ref()[..n]);
            let force = &mut force.as_mut()[..n];
            for i in 0..n {
                force[i] = f[i] - damping[i] * v[i] - stiffness[i] * y[i];
                if POWERS {
                    p_visc += damping[i] * v[i] * v[i];
                }
            }
        }
        if !self.couplings.is_empty() {
            self.coupling_forces(s, force, &mut p_visc);
        }
        // Sums start from their first term (as −0 + x would), not from +0.
        let mut p_fric = -0.0;
        let ends = self.layout.ends();
        for c in 0..self.contacts() {
            let (a, b) = ends[c];
            let v = s.v[a] - s.v[b];
            let (g, power) = match (KIND, modes[c]) {
                (SMOOTH, _) => {
                    let g = self.ft[c] * self.friction.s(v);
                    (g, g * v)
                }
                (RIGID, ContactState::Slip(d)) => {
                    let g = self.ft[c] * d * self.friction.coulomb_slip(v.abs());
                    (g, g * v)
                }
                (CONTACT2D, m) => {
                    let ContactKind::Contact2d(kt, n) = self.kind else {
                        unreachable!("a 2-D law")
                    };
                    let (t, load, p) =
                        contact2d_forces(kt, &n, self.ft[c], m, s.y[a] - s.y[b], v, anchor[c]);
                    (n.along_motion(self.ft[c], t, load), p)
                }
                (_, ContactState::Slip(d)) => (self.ft[c] * d, self.ft[c] * d * v),
                (JENKINS, ContactState::Stick) => {
                    let ContactKind::Jenkins(kt) = self.kind else {
                        unreachable!("a stuck contact of a Jenkins law")
                    };
                    (kt * (s.y[a] - s.y[b] - anchor[c]), 0.0)
                }
                (_, ContactState::Stick | ContactState::Open) => (0.0, 0.0),
            };
            out.g[c] = g;
            force[a] -= g;
            force[b] += g;
            if POWERS {
                p_fric += power;
            }
        }
        {
            let (acc, inv_mass) = (&mut out.acc.as_mut()[..n], &self.inv_mass.as_ref()[..n]);
            let force = &force.as_ref()[..n];
            for i in 0..n {
                acc[i] = force[i] * inv_mass[i];
            }
        }
        if KIND == RIGID && groups.any() {
            // Stuck rigid contacts have v = 0 and so no power; their forces were 0 above.
            groups.constrain(self, force, &mut out.acc, &mut out.g);
        }
        if POWERS {
            let mut p_in = -0.0;
            for (fi, vi) in f.as_ref()[..n].iter().zip(&s.v.as_ref()[..n]) {
                p_in += fi * vi;
            }
            out.p_in = p_in;
            out.p_visc = p_visc;
            out.p_fric = p_fric;
        }
    }

    /// Adds the forces of the linear couplings to `force` [N] and their viscous power to
    /// `power` [W].
    #[inline(never)]
    fn coupling_forces(&self, s: &State<L>, force: &mut BodyBuf<L>, power: &mut f64) {
        for cp in &self.couplings {
            let dv = s.v[cp.a] - s.v[cp.b];
            let fc = cp.stiffness_n_m * (s.y[cp.a] - s.y[cp.b]) + cp.damping_ns_m * dv;
            force[cp.a] -= fc;
            force[cp.b] += fc;
            *power += cp.damping_ns_m * dv * dv;
        }
    }
}
