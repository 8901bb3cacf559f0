//! The equations of motion of both couples in one form.
//!
//! Bodies 0 and 1 are the blades, body 2 the friction element (absent in the direct model, where
//! it stays at rest with no force on it). Contact c joins body c with body `B` (B = 1 for direct
//! contact, B = 2 for the element), with relative velocity v_c = ẏ_c − ẏ_B and friction force g_c:
//! −g_c acts on body c and +g_c on body B (eq. 8; eq. 11 with the dissipative sign for the element).

use crate::model::excitation::Excitation;
use crate::model::friction::Friction;
use crate::model::params::{Model, Params};

/// Positions [m] and velocities [m/s] of the three bodies.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct State {
    /// Displacements y1, y2, y3 [m].
    pub y: [f64; 3],
    /// Velocities ẏ1, ẏ2, ẏ3 [m/s].
    pub v: [f64; 3],
}

/// State of a contact under a stick law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactMode {
    /// Slipping with relative velocity of sign `+1.0` or `-1.0`; force Ft in that sense.
    Slip(f64),
    /// Stuck: zero relative velocity, force is the constraint force.
    Stick,
}

/// Accelerations, contact forces and powers at one state.
#[derive(Debug, Clone, Copy, Default)]
pub struct Eval {
    /// Accelerations [m/s²].
    pub acc: [f64; 3],
    /// Friction force of each contact [N] (the constraint force when stuck).
    pub g: [f64; 2],
    /// Power of the excitation forces [W].
    pub p_in: f64,
    /// Power dissipated by viscous damping [W].
    pub p_visc: f64,
    /// Power dissipated by friction, Σ g_c v_c ≥ 0 [W].
    pub p_fric: f64,
}

/// The couple: masses, springs, dampers, contacts, friction law and excitation.
#[derive(Debug, Clone)]
pub struct Couple {
    /// Which model.
    pub model: Model,
    /// Masses m1, m2, m3 [kg] (m3 = 1 and unused for direct contact).
    pub mass: [f64; 3],
    inv_mass: [f64; 3],
    /// Stiffnesses k1, k2, k3 [N/m] (k3 = 0 for direct contact).
    pub stiffness: [f64; 3],
    /// Viscous damping of the blades [N s/m].
    pub damping: [f64; 2],
    /// Friction force Ft of each contact [N].
    pub ft: [f64; 2],
    /// Friction law.
    pub friction: Friction,
    /// The two excitation forces.
    pub excitation: Excitation,
    /// Number of contacts: 1 (direct) or 2 (element).
    pub contacts: usize,
    /// Index of the body every contact's second side belongs to (1 or 2).
    pub partner: usize,
    /// Whether contacts use true stick.
    pub stick: bool,
}

impl Couple {
    /// The couple described by `p` (not validated here).
    pub fn new(p: &Params) -> Self {
        let (mass3, k3, contacts, partner) = match p.model {
            Model::Direct => (1.0, 0.0, 1, 1),
            Model::Element => (p.m3_kg, p.k3_n_m, 2, 2),
        };
        let mass = [p.mass_kg[0], p.mass_kg[1], mass3];
        let mut ft = p.ft_n;
        if contacts == 1 {
            ft[1] = 0.0;
        }
        let friction = p.friction();
        Couple {
            model: p.model,
            mass,
            inv_mass: mass.map(|m| 1.0 / m),
            stiffness: [p.stiffness_n_m[0], p.stiffness_n_m[1], k3],
            damping: p.damping_ns_m,
            ft,
            friction,
            excitation: Excitation::new(p.f0_n, p.blade_ratio()),
            contacts,
            partner,
            stick: friction.has_stick(),
        }
    }

    /// Relative velocity of contact `c` [m/s].
    #[inline(always)]
    pub fn relative_velocity(&self, s: &State, c: usize) -> f64 {
        s.v[c] - s.v[self.partner]
    }

    /// Relative displacement of contact `c` [m].
    #[inline(always)]
    pub fn relative_displacement(&self, s: &State, c: usize) -> f64 {
        s.y[c] - s.y[self.partner]
    }

    /// Kinetic plus potential energy [J].
    pub fn stored_energy(&self, s: &State) -> f64 {
        (0..3)
            .map(|i| 0.5 * (self.mass[i] * s.v[i] * s.v[i] + self.stiffness[i] * s.y[i] * s.y[i]))
            .sum()
    }

    /// Accelerations, forces and powers at state `s` under excitation forces `f` [N], with
    /// contact modes `modes` (used only by stick laws).
    pub fn eval(&self, s: &State, f: [f64; 2], modes: &[ContactMode; 2]) -> Eval {
        match (self.model, self.stick) {
            (Model::Direct, false) => self.eval_for::<false, false>(s, f, modes),
            (Model::Direct, true) => self.eval_for::<false, true>(s, f, modes),
            (Model::Element, false) => self.eval_for::<true, false>(s, f, modes),
            (Model::Element, true) => self.eval_for::<true, true>(s, f, modes),
        }
    }

    /// [`Couple::eval`] compiled for one model (`ELEMENT`) and friction kind (`STICK`), so the
    /// hot loop carries no unused body and no law it does not use.
    #[inline(always)]
    pub fn eval_for<const ELEMENT: bool, const STICK: bool>(
        &self,
        s: &State,
        f: [f64; 2],
        modes: &[ContactMode; 2],
    ) -> Eval {
        let (contacts, b) = if ELEMENT { (2, 2) } else { (1, 1) };
        // Applied forces without friction.
        let mut force = [
            f[0] - self.damping[0] * s.v[0] - self.stiffness[0] * s.y[0],
            f[1] - self.damping[1] * s.v[1] - self.stiffness[1] * s.y[1],
            if ELEMENT {
                -self.stiffness[2] * s.y[2]
            } else {
                0.0
            },
        ];
        let mut g = [0.0; 2];
        let mut stuck = [false; 2];
        let mut vrel = [0.0; 2];
        for c in 0..contacts {
            let v = s.v[c] - s.v[b];
            vrel[c] = v;
            g[c] = if !STICK {
                self.ft[c] * self.friction.s(v)
            } else {
                match modes[c] {
                    ContactMode::Slip(d) => self.ft[c] * d * self.friction.coulomb_slip(v.abs()),
                    ContactMode::Stick => {
                        stuck[c] = true;
                        0.0
                    }
                }
            };
            force[c] -= g[c];
            force[b] += g[c];
        }
        let m = &self.mass;
        let mut acc = [
            force[0] * self.inv_mass[0],
            force[1] * self.inv_mass[1],
            if ELEMENT {
                force[2] * self.inv_mass[2]
            } else {
                0.0
            },
        ];
        if STICK && (stuck[0] || stuck[1]) {
            // Bodies joined by stuck contacts move as one: the group's acceleration is its
            // total force over its total mass; a stuck contact's force is what makes body c
            // follow the group: g_c = force_c − m_c·a.
            let a = match (ELEMENT, stuck) {
                (false, _) => (force[0] + force[1]) / (m[0] + m[1]),
                (true, [true, false]) => (force[0] + force[2]) / (m[0] + m[2]),
                (true, [false, true]) => (force[1] + force[2]) / (m[1] + m[2]),
                (true, _) => (force[0] + force[1] + force[2]) / (m[0] + m[1] + m[2]),
            };
            acc[b] = a;
            for c in 0..contacts {
                if stuck[c] {
                    acc[c] = a;
                    g[c] = force[c] - m[c] * a;
                }
            }
        }
        let mut p_fric = g[0] * vrel[0];
        if ELEMENT {
            p_fric += g[1] * vrel[1];
        }
        Eval {
            acc,
            g,
            p_in: f[0] * s.v[0] + f[1] * s.v[1],
            p_visc: self.damping[0] * s.v[0] * s.v[0] + self.damping[1] * s.v[1] * s.v[1],
            p_fric,
        }
    }
}
