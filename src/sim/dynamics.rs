//! The equations of motion of a [`System`], specialised to `N` bodies and `C` contacts so the
//! hot loop works on fixed-size arrays (the couples are `Dynamics<2, 1, Pair>` and `Dynamics<3, 2, Star>`).
//!
//! Body i: m_i ÿ_i + b_i ẏ_i + k_i y_i = F_i − Σ couplings − Σ contacts, where contact c between
//! bodies a and b puts −g_c on a and +g_c on b (relative velocity v_c = ẏ_a − ẏ_b), and a linear
//! coupling puts −(k (y_a − y_b) + d (ẏ_a − ẏ_b)) on a and the opposite on b.
//!
//! Under a stick law each contact is in a [`ContactState`]; bodies joined by stuck contacts form
//! [`Groups`] that move as one (see there).

use crate::model::friction::Friction;
use crate::model::system::{Coupling, System};

/// A contact graph the integrator is compiled for: the bodies at the two ends (a, b) of each of
/// the `C` contacts, known at compile time so that the hot loop indexes registers, not memory.
pub trait Layout<const C: usize>: Clone + Copy + std::fmt::Debug + Send + Sync + 'static {
    /// (a, b) of each contact.
    const ENDS: [(usize, usize); C];

    /// The contacts whose relative velocity in `v` [m/s] vanishes (within 1e-6 of the largest
    /// body velocity): those a run started from `v` lets stick; the others start slipping.
    fn at_rest(v: &[f64]) -> [bool; C] {
        let vmax = v.iter().fold(0.0, |a: f64, x| a.max(x.abs())).max(1e-12);
        std::array::from_fn(|c| {
            let (a, b) = Self::ENDS[c];
            (v[a] - v[b]).abs() <= 1e-6 * vmax
        })
    }

    /// Whether `system`'s contacts join exactly these bodies, in this order.
    fn fits(system: &System) -> bool {
        system.contacts.len() == C
            && system
                .contacts
                .iter()
                .zip(Self::ENDS)
                .all(|(c, (a, b))| c.a == a && c.b == b)
    }
}

/// One contact between bodies 0 and 1 (the direct couple).
#[derive(Debug, Clone, Copy)]
pub struct Pair;

impl Layout<1> for Pair {
    const ENDS: [(usize, usize); 1] = [(0, 1)];
}

/// Contacts from bodies 0 and 1 to body 2 (the couple with a friction element).
#[derive(Debug, Clone, Copy)]
pub struct Star;

impl Layout<2> for Star {
    const ENDS: [(usize, usize); 2] = [(0, 2), (1, 2)];
}

/// Positions [m] and velocities [m/s] of the `N` bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize> {
    /// Displacements y_i [m].
    pub y: [f64; N],
    /// Velocities ẏ_i [m/s].
    pub v: [f64; N],
}

impl<const N: usize> Default for State<N> {
    fn default() -> Self {
        State {
            y: [0.0; N],
            v: [0.0; N],
        }
    }
}

/// State of a contact under a stick law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactState {
    /// Slipping with relative velocity of sign `+1.0` or `-1.0`; force Ft in that sense.
    Slip(f64),
    /// Stuck: zero relative velocity, force is the constraint force.
    Stick,
}

/// Accelerations, contact forces and powers at one state.
#[derive(Debug, Clone, Copy)]
pub struct Eval<const N: usize, const C: usize> {
    /// Accelerations [m/s²].
    pub acc: [f64; N],
    /// Friction force of each contact [N] (the constraint force when stuck).
    pub g: [f64; C],
    /// Power of the excitation forces [W].
    pub p_in: f64,
    /// Power dissipated by viscous damping [W].
    pub p_visc: f64,
    /// Power dissipated by friction, Σ g_c v_c ≥ 0 [W].
    pub p_fric: f64,
}

/// Bodies joined by stuck contacts, precomputed whenever the contact states change.
///
/// A group moves as one rigid body: its acceleration is its total force over its total mass.
/// The constraint forces of its stuck contacts are then found leaf by leaf: a body held by a
/// single stuck contact needs exactly g = F_body − m·a from it; that force is passed on to the
/// other side and the body removed, until the group's tree of stuck contacts is used up. (A
/// closed loop of stuck contacts is statically indeterminate; the contacts left over carry no
/// force.)
#[derive(Debug, Clone, Copy)]
pub struct Groups<const N: usize, const C: usize> {
    /// Number of groups of two or more bodies.
    count: usize,
    /// The group of each body, or [`Groups::FREE`].
    group_of: [usize; N],
    /// Each group's total mass [kg].
    mass: [f64; N],
    /// Stuck contacts in elimination order, with whether the leaf is the contact's side a.
    order: [(usize, bool); C],
    /// Length of `order`.
    eliminated: usize,
    /// The common case, done with fixed indices: one group, whose stuck contacts are eliminated
    /// in index order from their side a; `member` are its bodies and `stuck` its contacts.
    simple: bool,
    member: [bool; N],
    stuck: [bool; C],
}

impl<const N: usize, const C: usize> Groups<N, C> {
    /// The mark of a body in no group.
    const FREE: usize = usize::MAX;

    /// No body joined to another.
    pub fn none() -> Self {
        Groups {
            count: 0,
            group_of: [Self::FREE; N],
            mass: [0.0; N],
            order: [(0, true); C],
            eliminated: 0,
            simple: false,
            member: [false; N],
            stuck: [false; C],
        }
    }

    /// The groups formed by the contacts in `stuck` (union–find over bodies).
    pub fn of<L: Layout<C>>(d: &Dynamics<N, C, L>, stuck: &[bool; C]) -> Self {
        let mut g = Self::none();
        let root = components::<N, C, L>(stuck);
        let mut size = [0usize; N];
        for &r in &root {
            size[r] += 1;
        }
        for r in 0..N {
            if size[r] < 2 {
                continue;
            }
            // Sums start at −0, the identity of IEEE addition, and run in body order.
            let mut mass = -0.0;
            for (i, &ri) in root.iter().enumerate() {
                if ri == r {
                    g.group_of[i] = g.count;
                    mass += d.mass[i];
                }
            }
            g.mass[g.count] = mass;
            g.count += 1;
        }
        // Elimination order: repeatedly take a stuck contact with a leaf body, side a first.
        let mut degree = [0usize; N];
        for c in (0..C).filter(|&c| stuck[c]) {
            degree[L::ENDS[c].0] += 1;
            degree[L::ENDS[c].1] += 1;
        }
        let mut done = [false; C];
        loop {
            let mut progressed = false;
            for c in 0..C {
                if !stuck[c] || done[c] {
                    continue;
                }
                let (a, b) = (L::ENDS[c].0, L::ENDS[c].1);
                let leaf_a = degree[a] == 1;
                if leaf_a || degree[b] == 1 {
                    g.order[g.eliminated] = (c, leaf_a);
                    g.eliminated += 1;
                    degree[a] -= 1;
                    degree[b] -= 1;
                    done[c] = true;
                    progressed = true;
                }
            }
            if !progressed {
                break;
            }
        }
        let mut ascending = g.order[..g.eliminated].iter().map(|&(c, _)| c);
        let in_order = ascending.clone().eq((0..C).filter(|&c| stuck[c]));
        g.simple = g.count == 1
            && in_order
            && g.order[..g.eliminated].iter().all(|&(_, leaf_a)| leaf_a)
            && ascending.next().is_some();
        g.member = std::array::from_fn(|i| g.group_of[i] == 0);
        g.stuck = *stuck;
        g
    }

    /// Whether any body is joined to another.
    #[inline(always)]
    pub fn any(&self) -> bool {
        self.count > 0
    }

    /// Replaces the accelerations of grouped bodies by their group's, and fills in the stuck
    /// contacts' constraint forces. `force` is each body's force without the stuck contacts.
    #[inline(always)]
    fn constrain<L: Layout<C>>(
        &self,
        d: &Dynamics<N, C, L>,
        force: &mut [f64; N],
        acc: &mut [f64; N],
        g: &mut [f64; C],
    ) {
        if self.simple {
            let mut total = -0.0;
            for i in 0..N {
                if self.member[i] {
                    total += force[i];
                }
            }
            let a = total / self.mass[0];
            for i in 0..N {
                if self.member[i] {
                    acc[i] = a;
                }
            }
            for c in 0..C {
                if self.stuck[c] {
                    let (ia, ib) = L::ENDS[c];
                    g[c] = force[ia] - d.mass[ia] * a;
                    force[ib] += g[c];
                }
            }
            return;
        }
        let mut total = [-0.0; N];
        for i in 0..N {
            let k = self.group_of[i];
            if k != Self::FREE {
                total[k] += force[i];
            }
        }
        for i in 0..N {
            let k = self.group_of[i];
            if k != Self::FREE {
                acc[i] = total[k] / self.mass[k];
            }
        }
        for &(c, leaf_a) in &self.order[..self.eliminated] {
            let (a, b) = (L::ENDS[c].0, L::ENDS[c].1);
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

/// The root body of each body's component when the contacts in `joined` join bodies.
pub fn components<const N: usize, const C: usize, L: Layout<C>>(joined: &[bool; C]) -> [usize; N] {
    let mut parent: [usize; N] = std::array::from_fn(|i| i);
    fn find<const N: usize>(p: &mut [usize; N], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for c in (0..C).filter(|&c| joined[c]) {
        let (ra, rb) = (
            find(&mut parent, L::ENDS[c].0),
            find(&mut parent, L::ENDS[c].1),
        );
        if ra != rb {
            // The smaller index is the root, so roots are the groups' first bodies.
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    std::array::from_fn(|i| find(&mut parent, i))
}

/// The system's equations specialised to `N` bodies and `C` contacts.
#[derive(Debug, Clone)]
pub struct Dynamics<const N: usize, const C: usize, L: Layout<C>> {
    /// The general description it was specialised from (read off the hot loop only).
    system: System,
    /// Masses [kg].
    pub mass: [f64; N],
    inv_mass: [f64; N],
    stiffness: [f64; N],
    damping: [f64; N],
    couplings: Box<[Coupling]>,
    /// Friction force Ft of each contact [N].
    pub ft: [f64; C],
    force_amp: [f64; N],
    cos_delay: [f64; N],
    sin_delay: [f64; N],
    /// The friction law.
    pub friction: Friction,
    /// Whether contacts use true stick.
    pub stick: bool,
    /// The groups of every pattern of stuck contacts, indexed by the pattern's bits, for systems
    /// of up to [`GROUP_TABLE_CONTACTS`] contacts (mode decisions look them up many times).
    group_table: Box<[Groups<N, C>]>,
    layout: std::marker::PhantomData<L>,
}

/// Systems with at most this many contacts keep a table of all their stuck groups.
pub const GROUP_TABLE_CONTACTS: usize = 8;

impl<const N: usize, const C: usize, L: Layout<C>> Dynamics<N, C, L> {
    /// Specialises `system`, which must have `N` bodies and `C` contacts.
    pub fn new(system: &System) -> Self {
        assert_eq!(
            system.dof(),
            N,
            "Dynamics<{N}, {C}> built from another shape"
        );
        assert_eq!(
            system.contacts.len(),
            C,
            "Dynamics<{N}, {C}> built from another shape"
        );
        let body = |f: fn(&crate::model::system::Body) -> f64| -> [f64; N] {
            std::array::from_fn(|i| f(&system.bodies[i]))
        };
        let mass = body(|b| b.mass_kg);
        let (mut force_amp, mut cos_delay, mut sin_delay) = ([0.0; N], [1.0; N], [0.0; N]);
        for f in &system.forcing {
            force_amp[f.body] = f.amplitude_n;
            (cos_delay[f.body], sin_delay[f.body]) = f.cos_sin_delay();
        }
        assert!(
            L::fits(system),
            "Dynamics built from a system whose contacts are not {:?}",
            L::ENDS
        );
        let mut d = Dynamics {
            system: system.clone(),
            mass,
            inv_mass: mass.map(|m| 1.0 / m),
            stiffness: body(|b| b.stiffness_n_m),
            damping: body(|b| b.damping_ns_m),
            couplings: system.couplings.clone().into_boxed_slice(),
            group_table: Box::new([]),
            layout: std::marker::PhantomData,
            ft: std::array::from_fn(|c| system.contacts[c].ft_n),
            force_amp,
            cos_delay,
            sin_delay,
            friction: system.friction,
            stick: system.friction.has_stick(),
        };
        if C <= GROUP_TABLE_CONTACTS {
            d.group_table = (0..1usize << C)
                .map(|bits| Groups::of(&d, &std::array::from_fn(|c| bits >> c & 1 == 1)))
                .collect();
        }
        d
    }

    /// The groups formed by the contacts in `stuck`.
    #[inline]
    pub fn groups(&self, stuck: &[bool; C]) -> Groups<N, C> {
        if self.group_table.is_empty() {
            return Groups::of(self, stuck);
        }
        let bits = (0..C).fold(0usize, |b, c| b | (stuck[c] as usize) << c);
        self.group_table[bits]
    }

    /// Relative velocity of contact `c` [m/s].
    #[inline(always)]
    pub fn relative_velocity(&self, s: &State<N>, c: usize) -> f64 {
        s.v[L::ENDS[c].0] - s.v[L::ENDS[c].1]
    }

    /// Relative displacement of contact `c` [m].
    #[inline(always)]
    pub fn relative_displacement(&self, s: &State<N>, c: usize) -> f64 {
        s.y[L::ENDS[c].0] - s.y[L::ENDS[c].1]
    }

    /// Kinetic plus potential energy [J].
    pub fn stored_energy(&self, s: &State<N>) -> f64 {
        self.system.stored_energy(&s.y, &s.v)
    }

    /// Kinetic energy [J].
    pub fn kinetic_energy(&self, s: &State<N>) -> f64 {
        (0..N).map(|i| 0.5 * self.mass[i] * s.v[i] * s.v[i]).sum()
    }

    /// The excitation force on each body [N] given cos θ and sin θ: A_i cos(θ − φ_i).
    #[inline(always)]
    pub fn forces(&self, cos_theta: f64, sin_theta: f64) -> [f64; N] {
        let mut f = [0.0; N];
        for i in 0..N {
            f[i] =
                self.force_amp[i] * (cos_theta * self.cos_delay[i] + sin_theta * self.sin_delay[i]);
        }
        f
    }

    /// The forces of the linear couplings on each body [N], and their viscous power [W].
    #[inline(never)]
    fn coupling_forces(&self, s: &State<N>) -> ([f64; N], f64) {
        let mut force = [0.0; N];
        let mut power = 0.0;
        for cp in &self.couplings {
            let dv = s.v[cp.a] - s.v[cp.b];
            let fc = cp.stiffness_n_m * (s.y[cp.a] - s.y[cp.b]) + cp.damping_ns_m * dv;
            force[cp.a] -= fc;
            force[cp.b] += fc;
            power += cp.damping_ns_m * dv * dv;
        }
        (force, power)
    }

    /// Accelerations, forces and powers at state `s` under excitation forces `f` [N], with
    /// contact states `modes` and their `groups` (used only by stick laws).
    #[inline(always)]
    pub fn eval(
        &self,
        s: &State<N>,
        f: &[f64; N],
        modes: &[ContactState; C],
        groups: &Groups<N, C>,
    ) -> Eval<N, C> {
        if self.stick {
            self.eval_for::<true>(s, f, modes, groups)
        } else {
            self.eval_for::<false>(s, f, modes, groups)
        }
    }

    /// [`Dynamics::eval`] compiled for one friction kind (`STICK`), so the hot loop carries no
    /// law it does not use.
    #[inline(always)]
    pub fn eval_for<const STICK: bool>(
        &self,
        s: &State<N>,
        f: &[f64; N],
        modes: &[ContactState; C],
        groups: &Groups<N, C>,
    ) -> Eval<N, C> {
        // Applied forces without friction.
        let mut force = [0.0; N];
        let mut p_visc = 0.0;
        for i in 0..N {
            force[i] = f[i] - self.damping[i] * s.v[i] - self.stiffness[i] * s.y[i];
            p_visc += self.damping[i] * s.v[i] * s.v[i];
        }
        if !self.couplings.is_empty() {
            // Kept apart, so that the bodies' own forces stay in registers without couplings.
            let (coupled, power) = self.coupling_forces(s);
            for i in 0..N {
                force[i] += coupled[i];
            }
            p_visc += power;
        }
        let mut g = [0.0; C];
        let mut vrel = [0.0; C];
        for c in 0..C {
            let (a, b) = (L::ENDS[c].0, L::ENDS[c].1);
            let v = s.v[a] - s.v[b];
            vrel[c] = v;
            g[c] = if !STICK {
                self.ft[c] * self.friction.s(v)
            } else {
                match modes[c] {
                    ContactState::Slip(d) => self.ft[c] * d * self.friction.coulomb_slip(v.abs()),
                    ContactState::Stick => 0.0,
                }
            };
            force[a] -= g[c];
            force[b] += g[c];
        }
        let mut acc = [0.0; N];
        for i in 0..N {
            acc[i] = force[i] * self.inv_mass[i];
        }
        if STICK && groups.any() {
            groups.constrain(self, &mut force, &mut acc, &mut g);
        }
        let mut p_fric = 0.0;
        let mut p_in = 0.0;
        for c in 0..C {
            p_fric = if c == 0 {
                g[c] * vrel[c]
            } else {
                p_fric + g[c] * vrel[c]
            };
        }
        for i in 0..N {
            p_in = if i == 0 {
                f[i] * s.v[i]
            } else {
                p_in + f[i] * s.v[i]
            };
        }
        Eval {
            acc,
            g,
            p_in,
            p_visc,
            p_fric,
        }
    }
}
