//! The one place that knows the shapes: builds the [`System`] of a parameter set.
//!
//! - `direct` (paper eq. 8): two blades whose heads touch; one contact between them.
//! - `element` (paper eq. 11, dissipative sign): a friction element m3 on a weak spring k3 is
//!   wedged between the heads; one contact from each blade to it.
//!
//! Blade 1 is forced by F0 cos θ and blade 2 by F0 cos(θ − 2π·ls/lr) (eq. 5).

use super::friction::Friction;
use super::params::{Model, Params};
use super::system::{Body, Contact, Forcing, System};

/// The system described by `p` (its values are not validated here).
pub fn build(p: &Params) -> System {
    let blade = |i: usize| Body {
        mass_kg: p.mass_kg[i],
        stiffness_n_m: p.stiffness_n_m[i],
        damping_ns_m: p.damping_ns_m[i],
    };
    let mut bodies = vec![blade(0), blade(1)];
    let contacts = match p.model {
        Model::Direct => vec![contact(0, 1, p.ft_n[0])],
        Model::Element => {
            bodies.push(Body {
                mass_kg: p.m3_kg,
                stiffness_n_m: p.k3_n_m,
                damping_ns_m: 0.0,
            });
            vec![contact(0, 2, p.ft_n[0]), contact(1, 2, p.ft_n[1])]
        }
    };
    System {
        bodies,
        couplings: Vec::new(),
        contacts,
        forcing: vec![
            Forcing {
                body: 0,
                amplitude_n: p.f0_n,
                delay_turns: 0.0,
            },
            Forcing {
                body: 1,
                amplitude_n: p.f0_n,
                delay_turns: p.blade_ratio(),
            },
        ],
        friction: Friction::new(p.law, p.vr_m_s, p.rise_s_m),
    }
}

fn contact(a: usize, b: usize, ft_n: f64) -> Contact {
    Contact { a, b, ft_n }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_gets_the_reactions_of_both_contacts() {
        let mut p = Params::default();
        p.set("model", "element").unwrap();
        p.set("ft2", "0.5").unwrap();
        let s = build(&p);
        assert_eq!(s.dof(), 3);
        assert_eq!(s.contacts[0], contact(0, 2, 0.3));
        assert_eq!(s.contacts[1], contact(1, 2, 0.5));
        assert_eq!(s.bodies[2].damping_ns_m, 0.0);
    }

    #[test]
    fn second_blade_is_delayed_by_the_blade_ratio() {
        let mut p = Params::default();
        p.set("ls", "7").unwrap();
        p.set("lr", "10").unwrap();
        let s = build(&p);
        assert_eq!(s.dof(), 2);
        assert_eq!(s.forcing[1].delay_turns, 0.7);
        assert_eq!(s.forcing[0].delay_turns, 0.0);
    }
}
