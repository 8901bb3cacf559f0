//! How big a system's arrays are and which bodies each contact joins, known at compile time
//! for the couples ([`Pair`], [`Star`]: fixed-size arrays that live in registers) or at run time
//! for anything else ([`Any`]: vectors), as nalgebra's `Const<N>` and `Dyn` dimensions are; and
//! the bodies' [`State`] on that storage.

use std::fmt::Debug;
use std::ops::{Index, IndexMut};

use nalgebra::{Const, Dyn};

use crate::model::system::System;

/// The element types a [`Slots`] buffer holds.
pub trait Item: Copy + Debug + PartialEq + Send + Sync + 'static {}
impl<T: Copy + Debug + PartialEq + Send + Sync + 'static> Item for T {}

/// A number of slots (bodies or contacts), known at compile time ([`Const<N>`]: arrays) or at
/// run time ([`Dyn`]: vectors), as nalgebra's dimensions are.
pub trait Slots: Copy + Debug + Send + Sync + 'static {
    /// A buffer of one `T` per slot.
    type Buf<T: Item>: Index<usize, Output = T>
        + IndexMut<usize>
        + AsRef<[T]>
        + AsMut<[T]>
        + Clone
        + Debug
        + PartialEq
        + Send
        + Sync;
    /// The number of slots.
    fn count(self) -> usize;
    /// A buffer with every slot `v`.
    fn buf<T: Item>(self, v: T) -> Self::Buf<T>;
}

impl<const N: usize> Slots for Const<N> {
    type Buf<T: Item> = [T; N];
    #[inline(always)]
    fn count(self) -> usize {
        N
    }
    #[inline(always)]
    fn buf<T: Item>(self, v: T) -> [T; N] {
        [v; N]
    }
}

impl Slots for Dyn {
    type Buf<T: Item> = Vec<T>;
    #[inline(always)]
    fn count(self) -> usize {
        self.0
    }
    fn buf<T: Item>(self, v: T) -> Vec<T> {
        vec![v; self.0]
    }
}

/// A contact graph the integrator is compiled for: how many bodies and contacts, and the bodies
/// at the two ends (a, b) of each contact. The couples' layouts know all of it at compile time,
/// so the hot loop indexes registers, not memory.
pub trait Layout: Clone + Debug + Send + Sync + 'static {
    /// The bodies' slots.
    type Bodies: Slots;
    /// The contacts' slots.
    type Contacts: Slots;
    /// Whether the sizes are known at compile time (the arrays live in registers).
    const FIXED: bool = false;
    /// The layout of `system`, if it fits this one.
    fn of(system: &System) -> Option<Self>;
    /// The bodies.
    fn bodies(&self) -> Self::Bodies;
    /// The contacts.
    fn contacts(&self) -> Self::Contacts;
    /// (a, b) of each contact.
    fn ends(&self) -> &[(usize, usize)];

    /// The contacts whose relative velocity in `v` [m/s] vanishes (within 1e-6 of the largest
    /// body velocity): those a run started from `v` lets stick; the others start slipping.
    fn at_rest(&self, v: &[f64]) -> Buf<Self::Contacts, bool> {
        let vmax = v.iter().fold(0.0, |a: f64, x| a.max(x.abs())).max(1e-12);
        let mut out = self.contacts().buf(false);
        for (c, &(a, b)) in self.ends().iter().enumerate() {
            out[c] = (v[a] - v[b]).abs() <= 1e-6 * vmax;
        }
        out
    }
}

/// A buffer of one `T` per slot of `S`.
pub type Buf<S, T> = <S as Slots>::Buf<T>;
/// One f64 per body of layout `L`.
pub type BodyBuf<L, T = f64> = Buf<<L as Layout>::Bodies, T>;
/// One f64 per contact of layout `L`.
pub type ContactBuf<L, T = f64> = Buf<<L as Layout>::Contacts, T>;

/// Whether `system`'s contacts join exactly the bodies `ends`, in this order.
fn fits(system: &System, bodies: usize, ends: &[(usize, usize)]) -> bool {
    system.dof() == bodies
        && system.contacts.len() == ends.len()
        && system
            .contacts
            .iter()
            .zip(ends)
            .all(|(c, &(a, b))| c.a == a && c.b == b)
}

/// A layout known at compile time: `$name` has `$n` bodies and the contacts `$ends`.
macro_rules! fixed_layout {
    ($(#[$doc:meta])* $name:ident, $n:literal, $c:literal, $ends:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy)]
        pub struct $name;

        impl Layout for $name {
            const FIXED: bool = true;
            type Bodies = Const<$n>;
            type Contacts = Const<$c>;
            fn of(system: &System) -> Option<Self> {
                fits(system, $n, &$ends).then_some($name)
            }
            #[inline(always)]
            fn bodies(&self) -> Const<$n> {
                Const
            }
            #[inline(always)]
            fn contacts(&self) -> Const<$c> {
                Const
            }
            #[inline(always)]
            fn ends(&self) -> &[(usize, usize)] {
                &$ends
            }
        }
    };
}

fixed_layout!(
    /// One contact between bodies 0 and 1 (the direct couple).
    Pair, 2, 1, [(0, 1)]
);
fixed_layout!(
    /// Contacts from bodies 0 and 1 to body 2 (the couple with a friction element).
    Star, 3, 2, [(0, 2), (1, 2)]
);

/// Any contact graph, sized at run time (rings, chains, anything no fixed layout fits).
#[derive(Debug, Clone)]
pub struct Any {
    bodies: usize,
    ends: Vec<(usize, usize)>,
}

impl Layout for Any {
    type Bodies = Dyn;
    type Contacts = Dyn;
    fn of(system: &System) -> Option<Self> {
        Some(Any {
            bodies: system.dof(),
            ends: system.contacts.iter().map(|c| (c.a, c.b)).collect(),
        })
    }
    #[inline(always)]
    fn bodies(&self) -> Dyn {
        Dyn(self.bodies)
    }
    #[inline(always)]
    fn contacts(&self) -> Dyn {
        Dyn(self.ends.len())
    }
    #[inline(always)]
    fn ends(&self) -> &[(usize, usize)] {
        &self.ends
    }
}

/// Positions [m] and velocities [m/s] of the bodies of layout `L`.
pub struct State<L: Layout> {
    /// Displacements y_i [m].
    pub y: BodyBuf<L>,
    /// Velocities ẏ_i [m/s].
    pub v: BodyBuf<L>,
}

impl<L: Layout> State<L> {
    /// Every body at rest at 0.
    pub fn rest(layout: &L) -> Self {
        State {
            y: layout.bodies().buf(0.0),
            v: layout.bodies().buf(0.0),
        }
    }

    /// The state with displacements `y` [m] and velocities `v` [m/s] (one per body).
    pub fn from_slices(layout: &L, y: &[f64], v: &[f64]) -> Self {
        let mut s = Self::rest(layout);
        s.y.as_mut().copy_from_slice(y);
        s.v.as_mut().copy_from_slice(v);
        s
    }

    /// Copies `other` into `self` without allocating.
    #[inline(always)]
    pub fn assign(&mut self, other: &Self) {
        self.y.as_mut().copy_from_slice(other.y.as_ref());
        self.v.as_mut().copy_from_slice(other.v.as_ref());
    }
}

impl<L: Layout> Clone for State<L> {
    fn clone(&self) -> Self {
        State {
            y: self.y.clone(),
            v: self.v.clone(),
        }
    }
}

impl<L: Layout> Copy for State<L> where BodyBuf<L>: Copy {}

impl<L: Layout> Debug for State<L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("State")
            .field("y", &self.y)
            .field("v", &self.v)
            .finish()
    }
}

impl<L: Layout> PartialEq for State<L> {
    fn eq(&self, other: &Self) -> bool {
        self.y == other.y && self.v == other.v
    }
}
