//! The blades made in this process, kept for the next request of the same recipe: making a
//! beam or matrix blade takes a Craig–Bampton reduction and two symmetric eigenproblems of the
//! whole structure (tens of milliseconds at 200 DOFs), and one study asks for the same blade
//! several times — the CLI's check, its run, its notes and its peaks each build the system,
//! a map or a damper curve builds it at every value of a key the blade does not depend on,
//! the explorer at every key pressed. Making it is a pure function of the recipe, so a kept
//! blade is the blade that would be made.

use std::sync::{Arc, Mutex};

use nalgebra::DMatrix;

use super::beam::Beam;
use super::bodies::{BladeBodies, BladeDamping};

/// What a beam or matrix blade's bodies are made from: its structure, its damping, and the
/// one mode whose frequency is shifted (a blade mistuned in that mode).
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    /// The structure's source and its contact and forced DOFs.
    pub source: Source,
    /// Its damping.
    pub damping: BladeDamping,
    /// The natural mode (0-based) whose frequency is multiplied by the factor, if any.
    pub shift: Option<(usize, f64)>,
}

/// Where a blade's structure comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// The built-in beam reduced onto its `kept` DOFs with `modes` fixed-interface modes
    /// (contact DOF first, forced DOF last).
    Beam {
        beam: Beam,
        kept: Vec<usize>,
        modes: usize,
    },
    /// The files' matrices with their contact and forced DOFs (0-based).
    Matrices {
        mass: Shared,
        stiffness: Shared,
        contact: usize,
        force: usize,
    },
}

/// A matrix shared between the parameters that read it (a family's, a ring's blades), equal
/// to another by its address first, so that finding a kept blade does not read a large matrix
/// through.
#[derive(Debug, Clone)]
pub struct Shared(pub Arc<DMatrix<f64>>);

impl PartialEq for Shared {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || self.0 == other.0
    }
}

/// How many recipes are kept (the most recently used first): a family's members that differ in
/// the blade, the explorer's last few, and a ring's blades mistuned each in one mode.
const KEPT: usize = 64;

/// Blades kept by their recipes.
pub struct Made {
    kept: Mutex<Vec<(Recipe, BladeBodies)>>,
}

/// This process's blades.
static MADE: Made = Made::new();

/// The blade of `recipe` from this process's kept blades ([`Made::blade`]).
pub fn blade(recipe: Recipe, make: impl FnOnce(&Recipe) -> BladeBodies) -> BladeBodies {
    MADE.blade(recipe, make)
}

impl Made {
    /// None kept.
    pub const fn new() -> Self {
        Made {
            kept: Mutex::new(Vec::new()),
        }
    }

    /// The blade of `recipe`: the one kept for an equal recipe, else `make`'s, then kept. The
    /// lock is not held while making (two threads may make the same blade; both get equal
    /// bodies).
    pub fn blade(&self, recipe: Recipe, make: impl FnOnce(&Recipe) -> BladeBodies) -> BladeBodies {
        let lock = || self.kept.lock().unwrap_or_else(|e| e.into_inner());
        let kept = |made: &mut Vec<(Recipe, BladeBodies)>| {
            let at = made.iter().position(|(r, _)| *r == recipe)?;
            let entry = made.remove(at);
            let bodies = entry.1.clone();
            made.insert(0, entry);
            Some(bodies)
        };
        if let Some(bodies) = kept(&mut lock()) {
            return bodies;
        }
        let bodies = make(&recipe);
        let mut made = lock();
        if kept(&mut made).is_none() {
            made.insert(0, (recipe, bodies.clone()));
            made.truncate(KEPT);
        }
        bodies
    }
}

impl Default for Made {
    fn default() -> Self {
        Made::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A recipe asked for again is not made again, and another recipe is.
    #[test]
    fn a_blade_is_made_once_per_recipe() {
        let beam = Beam {
            length_m: 0.123,
            width_m: 0.05,
            thickness_m: 0.004,
            youngs_pa: 2.1e11,
            density_kg_m3: 7800.0,
            elements: 3,
        };
        let recipe = |modes| Recipe {
            source: Source::Beam {
                beam,
                kept: vec![6],
                modes,
            },
            damping: BladeDamping::rayleigh(super::super::bodies::Rayleigh {
                alpha_per_s: 0.0,
                beta_s: 1e-6,
            }),
            shift: None,
        };
        let mut made = 0;
        let mut make = |_: &Recipe| {
            made += 1;
            BladeBodies::one(crate::model::system::Body {
                mass_kg: made as f64,
                stiffness_n_m: 1.0,
                damping_ns_m: 0.0,
            })
        };
        let made_here = Made::new();
        let a = made_here.blade(recipe(2), &mut make);
        let b = made_here.blade(recipe(2), &mut make);
        let c = made_here.blade(recipe(3), &mut make);
        assert_eq!(made, 2);
        assert_eq!(a.bodies[0].mass_kg, b.bodies[0].mass_kg);
        assert_ne!(a.bodies[0].mass_kg, c.bodies[0].mass_kg);
    }
}
