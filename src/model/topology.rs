//! The one place that knows the shapes: builds the [`System`] of a parameter set.
//!
//! - `direct` (paper eq. 8): two blades whose heads touch; one contact between them.
//! - `element` (paper eq. 11, dissipative sign): a friction element m3 on a weak spring k3 is
//!   wedged between the heads; one contact from each blade to it.
//!
//! - `ring`: N blades (bodies 0 … N−1) in a wheel; gap j lies between blade j and blade
//!   j + 1 (mod N). Across each gap a disk spring kc (when kc > 0) and either a shroud contact
//!   (blade j – blade j+1, Ft1) or a friction element (body N + j, m3 on k3) with a contact to
//!   each neighbour (blade j – element Ft1, blade j+1 – element Ft2). Sector j holds blade j
//!   and gap j; the seam closes with the engine order's twist.
//! - `chain`: the ring without gap N − 1 (blade N−1 touches nothing after it): an open row of
//!   N blades, N − 1 gaps, the ring's forcing.
//!
//! Blade 1 is forced by F0 cos θ and blade 2 by F0 cos(θ − 2π·ls/lr) (eq. 5); on a ring blade
//! j + 1 by F0 cos(θ − 2π·eo·j/N).

use super::blade::bodies::{BladeBodies, contact_coordinates};
use super::blade::made::{self, Recipe, Shared, Source};
use super::blade::reduce::craig_bampton;
use super::blade::{MatrixFile, Structure};
use super::channel::{Channel, Channels, EnergyTerm, Group, Read, Unit};
use super::friction::Law;
use super::params::{BladeModel, Coupling as GapFriction, Model, Params};
use super::system::{Body, Contact, Coupling, Seam, Sectors, System};

/// The system described by `p` (its values are not validated here).
pub fn build(p: &Params) -> System {
    match p.model {
        Model::Ring => return row(p, true),
        Model::Chain => return row(p, false),
        Model::Direct | Model::Element => {}
    }
    // A beam or matrix couple's two blades are one blade made once.
    let first = blade(p, 0);
    let second = match p.blade {
        BladeModel::Mode => blade(p, 1),
        BladeModel::Beam | BladeModel::Matrices => first.clone(),
    };
    let blades = [first, second];
    let mut bodies: Vec<Body> = blades.iter().map(|b| b.bodies[0]).collect();
    let contacts = match p.model {
        Model::Direct => vec![contact(0, 1, p.slip_force_n(0))],
        Model::Element | Model::Ring | Model::Chain => {
            bodies.push(element(p));
            vec![
                contact(0, 2, p.slip_force_n(0)),
                contact(1, 2, p.slip_force_n(1)),
            ]
        }
    };
    let delays = [0.0, p.blade_ratio()];
    let mut forcing = Vec::new();
    let mut couplings = Vec::new();
    for (i, b) in blades.iter().enumerate() {
        b.attach(
            i,
            &mut bodies,
            &mut couplings,
            &mut forcing,
            p.f0_n,
            delays[i],
        );
    }
    let sectors = Sectors {
        count: 1,
        of_body: vec![0; bodies.len()],
        of_contact: vec![0; contacts.len()],
        of_coupling: vec![0; couplings.len()],
        seam: Seam::Open,
    };
    System {
        bodies,
        couplings,
        contacts,
        forcing,
        friction: p.friction(),
        sectors,
    }
}

/// Blade `i` of `p` (a couple's blade 2 has m2, k2, b2; a row's blades are all blade 1's):
/// one mode, or the beam reduced by Craig–Bampton onto its contact and forcing nodes, or the
/// files' matrices, put in contact coordinates (see `blade::bodies`).
fn blade(p: &Params, i: usize) -> BladeBodies {
    blade_shifted(p, i, None)
}

/// [`blade`] with the frequency of its natural mode `shift.0` (0-based) multiplied by
/// `shift.1` (a blade mistuned in that mode; the one-mode blade's stiffness by its square).
fn blade_shifted(p: &Params, i: usize, shift: Option<(usize, f64)>) -> BladeBodies {
    let source = match p.blade {
        BladeModel::Mode => {
            let factor = shift.map_or(1.0, |(_, f)| f * f);
            return BladeBodies::one(Body {
                mass_kg: p.mass_kg[i],
                stiffness_n_m: p.stiffness_n_m[i] * factor,
                damping_ns_m: p.damping_ns_m[i],
            });
        }
        BladeModel::Beam => Source::Beam {
            beam: p.beam,
            kept: p.beam_kept_dofs(),
            modes: p.beam_modes as usize,
        },
        BladeModel::Matrices => {
            let file = |f: &Option<MatrixFile>| {
                f.as_ref()
                    .map(|f| Shared(f.matrix.clone()))
                    .expect("a validated matrix blade has both files")
            };
            Source::Matrices {
                mass: file(&p.mass_file),
                stiffness: file(&p.stiffness_file),
                contact: p.contact_dof as usize - 1,
                force: p.force_dof as usize - 1,
            }
        }
    };
    let recipe = Recipe {
        source,
        damping: p.blade_damping(),
        shift,
    };
    made::blade(recipe, make_blade)
}

/// A beam or matrix blade made from its recipe: the beam reduced by Craig–Bampton onto its
/// contact node's deflection (reduced DOF 0) and its forced node's (the last kept), with its
/// fixed-interface modes, or the files' matrices; a mode's frequency shifted; put in contact
/// coordinates.
fn make_blade(recipe: &Recipe) -> BladeBodies {
    let (structure, contact, force) = match &recipe.source {
        Source::Beam { beam, kept, modes } => {
            let reduced =
                craig_bampton(&beam.structure(), kept, *modes).expect("a validated beam reduces");
            (reduced.structure, 0, kept.len() - 1)
        }
        Source::Matrices {
            mass,
            stiffness,
            contact,
            force,
        } => (
            Structure::numbered((*mass.0).clone(), (*stiffness.0).clone()),
            *contact,
            *force,
        ),
    };
    let structure = match recipe.shift {
        Some((mode, factor)) => structure
            .with_mode_scaled(mode, factor)
            .expect("a validated blade's mass is positive definite"),
        None => structure,
    };
    contact_coordinates(&structure, contact, force, &recipe.damping)
        .expect("a validated blade's mass is positive definite")
        .0
}

/// The friction element of the element couple and of each gap of an element ring.
fn element(p: &Params) -> Body {
    Body {
        mass_kg: p.m3_kg,
        stiffness_n_m: p.k3_n_m,
        damping_ns_m: 0.0,
    }
}

/// How many gaps a row of blades has: gap j lies between blade j and blade j + 1 (mod N), N
/// of them on a ring, N − 1 on a chain (0 on a couple, which is no row).
pub fn gaps(p: &Params) -> usize {
    let n = p.ring_blades() as usize;
    match p.model {
        Model::Ring => n,
        Model::Chain => n.saturating_sub(1),
        Model::Direct | Model::Element => 0,
    }
}

/// The ring of `p` (`closed`), or the chain: the ring without gap N − 1, from the last blade
/// back to the first (see the module docs); blade j's stiffness is k1·(1 + δ_j).
fn row(p: &Params, closed: bool) -> System {
    let n = p.ring_blades() as usize;
    let gaps = gaps(p);
    let eo = p.engine_order();
    let deltas = p.blade_deltas();
    // One blade made (a beam's reduction once), each scaled by its 1 + δ_j; or, mistuned in
    // one mode, each made with that mode's frequency times 1 + δ_j.
    let tuned = blade(p, 0);
    let delta = |j: usize| deltas.get(j).copied().unwrap_or(0.0);
    let blades: Vec<BladeBodies> = (0..n)
        .map(|j| match p.mistuned_mode {
            _ if delta(j) == 0.0 => tuned.clone(),
            0 => tuned.scaled(1.0 + delta(j)),
            m => blade_shifted(p, 0, Some((m as usize - 1, 1.0 + delta(j)))),
        })
        .collect();
    let mut bodies: Vec<Body> = blades.iter().map(|b| b.bodies[0]).collect();
    let next = |j: usize| (j + 1) % n;
    let mut couplings = if p.kc_n_m > 0.0 {
        (0..gaps)
            .map(|j| Coupling {
                a: j,
                b: next(j),
                stiffness_n_m: p.kc_n_m,
                damping_ns_m: 0.0,
            })
            .collect()
    } else {
        Vec::new()
    };
    let contacts: Vec<Contact> = match p.coupling {
        GapFriction::Shroud => (0..gaps)
            .map(|j| contact(j, next(j), p.slip_force_n(0)))
            .collect(),
        GapFriction::Element => {
            bodies.extend((0..gaps).map(|_| element(p)));
            (0..gaps)
                .flat_map(|j| {
                    [
                        contact(j, n + j, p.slip_force_n(0)),
                        contact(next(j), n + j, p.slip_force_n(1)),
                    ]
                })
                .collect()
        }
    };
    // Sector j: blade j, the element of gap j, and gap j's contacts and disk spring; then blade
    // j's modal bodies and springs.
    let mut of_body: Vec<usize> = (0..bodies.len())
        .map(|b| if b < n { b } else { b - n })
        .collect();
    let mut of_coupling: Vec<usize> = (0..couplings.len()).collect();
    // The delay eo·j/N in turns, reduced to [0, 1) in whole numbers first so that it is exact.
    let mut forcing = Vec::new();
    for (j, b) in blades.iter().enumerate() {
        let delay = ((eo % n as u64) * j as u64 % n as u64) as f64 / n as f64;
        b.attach(j, &mut bodies, &mut couplings, &mut forcing, p.f0_n, delay);
        of_body.resize(bodies.len(), j);
        of_coupling.resize(couplings.len(), j);
    }
    let per_gap = contacts.len() / gaps.max(1);
    let sectors = Sectors {
        count: n,
        of_body,
        of_contact: (0..contacts.len()).map(|c| c / per_gap.max(1)).collect(),
        of_coupling,
        seam: if closed {
            Seam::Cyclic { engine_order: eo }
        } else {
            Seam::Open
        },
    };
    System {
        bodies,
        couplings,
        contacts,
        forcing,
        friction: p.friction(),
        sectors,
    }
}

/// Whether the parameter `key` means something for the model and law of `p`: the panel, the
/// curve labels and the read-outs show exactly these. A blade's second mass is a couple's (a
/// ring's blades are all m1, k1, b1); one friction force `ft` where each gap has one contact,
/// `ft1` and `ft2` and the element's `m3`, `k3` where a friction element sits between the
/// blades; the wheel's keys on a ring; `kt` under the Jenkins law; `vr` under the laws it
/// shapes; a beam blade's `beam_*`, nodes and damping, a matrix blade's files, DOFs and
/// damping, in place of m1, k1, b1 (and m2, k2, b2).
pub fn applies(p: &Params, key: &str) -> bool {
    let row = p.model.is_row();
    let element = match p.model {
        Model::Direct => false,
        Model::Element => true,
        Model::Ring | Model::Chain => p.coupling == GapFriction::Element,
    };
    let (mode, beam) = (p.blade == BladeModel::Mode, p.blade == BladeModel::Beam);
    match key {
        "m1" | "k1" | "b1" => mode,
        "m2" | "k2" | "b2" => !row && mode,
        "beam_length" | "beam_width" | "beam_thickness" | "beam_e" | "beam_density"
        | "beam_elements" | "beam_modes" | "contact_node" | "force_node" => beam,
        "mass_file" | "stiffness_file" | "contact_dof" | "force_dof" => {
            p.blade == BladeModel::Matrices
        }
        "rayleigh_a" | "rayleigh_b" | "modal_damping" => !mode,
        // Under the 2-D law every contact's slip force is μ·n0.
        "ft" => !element && p.law != Law::Contact2d,
        "ft1" | "ft2" => element && p.law != Law::Contact2d,
        "m3" | "k3" => element,
        "blades" | "eo" | "coupling" | "kc" | "mistuning" | "seed" | "deltas" | "mistuned_mode" => {
            row
        }
        // Only a closed, tuned wheel has the cyclic reduction.
        "reduction" => is_wheel(p),
        "kt" => matches!(p.law, Law::Jenkins | Law::Contact2d),
        "kn" | "mu" | "alpha" | "md" => p.law == Law::Contact2d,
        // A pressed mass sets the preload from the speed.
        "n0" => p.law == Law::Contact2d && p.md_kg == 0.0,
        "radius" | "speed" => p.law == Law::Contact2d && p.md_kg > 0.0,
        "vr" => matches!(p.law, Law::Modified | Law::Atan | Law::Tanh),
        _ => true,
    }
}

/// Whether setting `key` changes anything for the model and law of `p`: the keys that
/// [`applies`] lists, and `ft`, which sets every contact's friction force (a friction
/// element's ft1 and ft2 too; not under the 2-D law, whose slip force is μ·n0).
pub fn reads(p: &Params, key: &str) -> bool {
    (key == "ft" && p.law != Law::Contact2d) || applies(p, key)
}

/// Whether `key` is derived from other keys for the model of `p` rather than set (a ring's
/// delay ratio is eo/N): shown, but never the key that tells two runs apart.
pub fn derived(p: &Params, key: &str) -> bool {
    key == "ratio" && p.model.is_row()
}

/// The first of a beam blade's modal bodies in the system of `p`: they follow the blades'
/// heads and the friction elements (the system's length where there are none).
pub fn first_modal_body(p: &Params) -> usize {
    let elements = match p.model {
        Model::Element => 1,
        Model::Ring | Model::Chain if p.coupling == GapFriction::Element => gaps(p),
        _ => 0,
    };
    blades(p) + elements
}

/// How many blades the model of `p` has: its first bodies (a couple's two; a row's N, before
/// its friction elements).
pub fn blades(p: &Params) -> usize {
    if p.model.is_row() {
        p.ring_blades() as usize
    } else {
        2
    }
}

/// The channels of the model of `p`: what its CSV columns, figure panels and the
/// explorer's curves show, and how each is read.
///
/// - direct contact: a1, a2, arel (|u1 − u2|), phase1, phase2; y, v of each blade, vrel, g;
/// - the friction element: a1, a2, a3, arel1, arel2 (blade – element), phase1 … phase3;
/// - a row of N blades: amax (the largest blade amplitude, never a friction element's) and
///   blade_max (its blade), a1 … aN, arel_max (the largest relative displacement of any
///   contact); y1 … yN. The explorer keeps amax and arel_max of a row's curve.
///
/// Every time table ends with the energy audit.
pub fn channels(p: &Params) -> Channels {
    use Read::*;
    let metre =
        |name: String, caption: String, read| Channel::new(name, Unit::Metre, caption, read);
    let amplitude = |i: usize, of: &str| {
        metre(
            format!("a{}", i + 1),
            format!("a{} of {of}", i + 1),
            Amplitude(i),
        )
    };
    let blade = |i: usize| amplitude(i, &format!("blade {}", i + 1));
    // Body i's channel named prefix{i+1}: "phase1", "y2", "v3".
    let numbered = |prefix: &'static str, unit, what: &'static str, read: fn(usize) -> Read| {
        move |i: usize| {
            Channel::new(
                format!("{prefix}{}", i + 1),
                unit,
                format!("{what} of body {}", i + 1),
                read(i),
            )
        }
    };
    let phase = numbered("phase", Unit::Degree, "phase", Phase);
    let y = numbered("y", Unit::Metre, "displacement", Displacement);
    let v = numbered("v", Unit::MetrePerSecond, "velocity", Velocity);
    let vrel = |name: &str, i: usize| {
        Channel::new(
            name,
            Unit::MetrePerSecond,
            format!("relative velocity of contact {}", i + 1),
            RelativeVelocity(i),
        )
    };
    let g = |name: &str, i: usize| {
        Channel::new(
            name,
            Unit::Newton,
            format!("friction force of contact {}", i + 1),
            FrictionForce(i),
        )
    };
    let energy = [
        ("e_in", "work of the excitation", EnergyTerm::Input),
        (
            "e_visc",
            "dissipated by viscous damping",
            EnergyTerm::Viscous,
        ),
        ("e_fric", "dissipated by friction", EnergyTerm::Friction),
        (
            "e_stored",
            "kinetic and potential energy",
            EnergyTerm::Stored,
        ),
    ]
    .map(|(name, caption, term)| Channel::new(name, Unit::Joule, caption, Energy(term)));
    let amax = metre(
        "amax".into(),
        "largest blade amplitude".into(),
        LargestBlade,
    );
    let arel_max = metre(
        "arel_max".into(),
        "largest relative displacement of a contact".into(),
        LargestRelative,
    );
    let group =
        |g: Group, cs: &[&Channel]| cs.iter().map(|c| (g, (*c).clone())).collect::<Vec<_>>();
    // Under the 2-D law, each contact's normal-load range and shares of the period stuck,
    // slipping and open (`suffix` "" for the one contact of a direct couple, else its
    // number); a row's as the extremes over its contacts.
    let contact2d = |i: usize, suffix: &str| {
        let of = |what: &str| format!("{what} of contact {}", i + 1);
        vec![
            Channel::new(
                format!("n_min{suffix}"),
                Unit::Newton,
                of("smallest normal load"),
                NormalMin(i),
            ),
            Channel::new(
                format!("n_max{suffix}"),
                Unit::Newton,
                of("largest normal load"),
                NormalMax(i),
            ),
            Channel::new(
                format!("stick{suffix}"),
                Unit::Share,
                of("share of the period stuck"),
                StuckShare(i),
            ),
            Channel::new(
                format!("slip{suffix}"),
                Unit::Share,
                of("share of the period slipping"),
                SlipShare(i),
            ),
            Channel::new(
                format!("open{suffix}"),
                Unit::Share,
                of("share of the period open"),
                OpenShare(i),
            ),
        ]
    };
    let two_d = p.law == Law::Contact2d;
    match p.model {
        Model::Direct => {
            let arel = metre("arel".into(), "relative |u1 - u2|".into(), Relative(0));
            let (a1, a2) = (blade(0), blade(1));
            let mut chart = group(Group::Blades, &[&a1, &a2]);
            chart.extend(group(Group::Relative, &[&arel]));
            let mut time = vec![y(0), y(1), v(0), v(1), vrel("vrel", 0), g("g", 0)];
            time.extend(energy);
            let mut point = vec![a1.clone(), a2.clone(), arel.clone(), phase(0), phase(1)];
            if two_d {
                point.extend(contact2d(0, ""));
            }
            Channels {
                blades: 2,
                kept: point.clone(),
                point,
                time,
                chart,
                panels: [a1, a2, arel],
            }
        }
        Model::Element => {
            let (a1, a2) = (blade(0), blade(1));
            let a3 = amplitude(2, "friction element");
            let arel1 = metre("arel1".into(), "relative |u1 - u3|".into(), Relative(0));
            let arel2 = metre("arel2".into(), "relative |u2 - u3|".into(), Relative(1));
            let mut chart = group(Group::Blades, &[&a1, &a2]);
            chart.extend(group(Group::Element, &[&a3]));
            chart.extend(group(Group::Relative, &[&arel1, &arel2]));
            let mut time = vec![y(0), y(1), y(2), v(0), v(1), v(2)];
            time.extend([vrel("vrel1", 0), vrel("vrel2", 1), g("g1", 0), g("g2", 1)]);
            time.extend(energy);
            let mut point = vec![a1.clone(), a2.clone(), a3.clone(), arel1, arel2];
            point.extend((0..3).map(phase));
            if two_d {
                point.extend(contact2d(0, "1"));
                point.extend(contact2d(1, "2"));
            }
            Channels {
                blades: 2,
                kept: point.clone(),
                point,
                time,
                chart,
                panels: [a1, a2, a3],
            }
        }
        Model::Ring | Model::Chain => {
            let n = blades(p);
            let mut point = vec![
                amax.clone(),
                Channel::new(
                    "blade_max",
                    Unit::Number,
                    "blade of the largest amplitude",
                    LargestBladeNumber,
                ),
            ];
            point.extend((0..n).map(blade));
            point.push(arel_max.clone());
            if two_d {
                point.extend([
                    Channel::new(
                        "n_min",
                        Unit::Newton,
                        "smallest normal load of any contact",
                        LeastNormal,
                    ),
                    Channel::new(
                        "n_max",
                        Unit::Newton,
                        "largest normal load of any contact",
                        GreatestNormal,
                    ),
                    Channel::new(
                        "open_max",
                        Unit::Share,
                        "largest share of the period a contact is open",
                        LargestOpenShare,
                    ),
                ]);
            }
            let mut time: Vec<Channel> = (0..n).map(y).collect();
            time.extend(energy);
            let mut chart = group(Group::Blades, &[&amax]);
            chart.extend(group(Group::Relative, &[&arel_max]));
            Channels {
                blades: n,
                point,
                kept: vec![amax.clone(), arel_max.clone()],
                time,
                chart,
                panels: [amax, blade(0), arel_max],
            }
        }
    }
}

/// Whether the couple of `p` has a friction element between its blades (body 2, the second
/// contact): its a3, arel1 and arel2.
pub fn has_element_body(p: &Params) -> bool {
    element_couple(p.model)
}

/// Whether `model` is the couple with a friction element (see [`has_element_body`]).
pub fn element_couple(model: Model) -> bool {
    model == Model::Element
}

/// Whether `p` is a closed wheel: its forcing is a travelling wave of a nodal diameter, and a
/// tuned one has the cyclic reduction (an open chain has neither).
pub fn is_wheel(p: &Params) -> bool {
    p.model == Model::Ring
}

/// What the model is, in words: "direct contact", "friction element", "ring", "chain".
pub fn caption(p: &Params) -> &'static str {
    match p.model {
        Model::Direct => "direct contact",
        Model::Element => "friction element",
        Model::Ring => "ring",
        Model::Chain => "chain",
    }
}

/// The other couple model, the explorer's model switch: the element from direct contact, and
/// direct contact from everything else.
pub fn other_couple(p: &Params) -> &'static str {
    match p.model {
        Model::Direct => Model::Element.name(),
        Model::Element | Model::Ring | Model::Chain => Model::Direct.name(),
    }
}

fn contact(a: usize, b: usize, ft_n: f64) -> Contact {
    Contact { a, b, ft_n }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(sets: &[(&str, &str)]) -> Vec<&'static str> {
        let mut p = Params::default();
        for (k, v) in sets {
            p.set(k, v).unwrap();
        }
        crate::model::params::SPECS
            .iter()
            .map(|s| s.key)
            .filter(|k| applies(&p, k))
            .collect()
    }

    #[test]
    fn each_model_and_law_has_its_own_keys() {
        let shroud_ring = keys(&[("model", "ring")]);
        for k in ["ft", "blades", "eo", "kc", "reduction"] {
            assert!(shroud_ring.contains(&k), "shroud ring lacks {k}");
        }
        for k in ["ft1", "ft2", "m3", "k3", "m2", "kt"] {
            assert!(!shroud_ring.contains(&k), "shroud ring lists {k}");
        }
        let element_ring = keys(&[("model", "ring"), ("coupling", "element")]);
        for k in ["ft1", "ft2", "m3", "k3"] {
            assert!(element_ring.contains(&k), "element ring lacks {k}");
        }
        assert!(!element_ring.contains(&"ft"));
        let jenkins_couple = keys(&[("law", "jenkins")]);
        assert!(jenkins_couple.contains(&"kt"), "a Jenkins couple has kt");
        for k in ["reduction", "blades", "m3", "ft1", "vr"] {
            assert!(!jenkins_couple.contains(&k), "a couple lists {k}");
        }
        let element = keys(&[("model", "element"), ("law", "tanh")]);
        for k in ["m2", "ft1", "ft2", "m3", "k3", "vr"] {
            assert!(element.contains(&k), "element couple lacks {k}");
        }
    }

    #[test]
    fn amax_is_the_largest_blade_not_a_friction_element() {
        // An element ring of 4: bodies 0 … 3 the blades, 4 … 7 the elements, which here move
        // more; amax (the figure's first panel, as the CSV's and the explorer's) reads blades.
        let mut p = Params::default();
        for (k, v) in [("model", "ring"), ("blades", "4"), ("coupling", "element")] {
            p.set(k, v).unwrap();
        }
        let amp = [1.0, 4.0, 2.0, 3.0, 9.0, 9.0, 9.0, 9.0];
        let arel = [0.5; 8];
        let phase = [0.0; 8];
        let ch = channels(&p);
        let [amax, a1, arel_max] = &ch.panels;
        assert_eq!(
            (amax.name.as_str(), a1.name.as_str(), arel_max.name.as_str()),
            ("amax", "a1", "arel_max")
        );
        let at = |c: &Channel| ch.read_point(c.read, &amp, &arel, &phase);
        assert_eq!(at(amax), Some(4.0));
        assert_eq!(at(a1), Some(1.0));
        // The CSV's amax column and the explorer's amax curve are the same channel.
        assert_eq!(ch.point[0], *amax);
        assert_eq!(ch.of_group(Group::Blades), [amax]);
        let columns: Vec<String> = ch.point.iter().map(Channel::column).collect();
        assert_eq!(
            columns,
            [
                "amax_m",
                "blade_max",
                "a1_m",
                "a2_m",
                "a3_m",
                "a4_m",
                "arel_max_m"
            ]
        );
        assert_eq!(
            ch.read_point(ch.point[1].read, &amp, &arel, &phase),
            Some(2.0)
        );
        p.set("model", "element").unwrap();
        let ch = channels(&p);
        assert_eq!(
            ch.read_point(ch.panels[2].read, &amp, &arel, &phase),
            Some(2.0),
            "the element couple's a3"
        );
    }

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
