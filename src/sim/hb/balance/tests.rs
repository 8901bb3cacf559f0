//! The balance's Jacobian against finite differences, on couples and rings.

use std::f64::consts::TAU;

use super::*;
use crate::model::params::Params;
use crate::model::topology;

fn ring(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    p.set("model", "ring").unwrap();
    for (k, v) in pairs {
        p.set(k, v).unwrap();
    }
    p
}

fn check_jacobian(p: &Params, cyclic: bool) {
    let b = Balance::new(&topology::build(p), 5, 128, cyclic).unwrap();
    let m = b.unknowns();
    let x: Vec<f64> = (0..m)
        .map(|i| {
            let v = 1e-3 / (1.0 + (i % 7) as f64) * if i % 3 == 0 { -1.0 } else { 1.0 };
            if b.is_force(i) { 0.1 * v * 1e3 } else { v }
        })
        .collect();
    let w = TAU * 112.4;
    let ev = b.evaluate(&x, w);
    for c in 0..=m {
        let h = if c == m {
            1e-6 * w
        } else if b.is_force(c) {
            1e-7
        } else {
            1e-10
        };
        let (mut xp, mut xm) = (x.clone(), x.clone());
        let (mut wp, mut wm) = (w, w);
        if c == m {
            wp += h;
            wm -= h;
        } else {
            xp[c] += h;
            xm[c] -= h;
        }
        let (rp, rm) = (b.evaluate(&xp, wp).residual, b.evaluate(&xm, wm).residual);
        let col: Vec<f64> = (0..m)
            .map(|r| {
                if c == m {
                    ev.jacobian.omega[r]
                } else {
                    ev.jacobian.x.get(r, c)
                }
            })
            .collect();
        let scale = col.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
        for r in 0..m {
            let fd = (rp[r] - rm[r]) / (2.0 * h);
            assert!(
                (fd - col[r]).abs() < 1e-5 * scale,
                "({r}, {c}) of {m}: {fd} vs {}",
                col[r]
            );
        }
    }
}

#[test]
fn the_jacobian_matches_finite_differences_for_smooth_laws() {
    let smooth = [("law", "tanh"), ("vr", "0.05"), ("kc", "300")];
    let shroud = ring(&[&smooth[..], &[("blades", "7"), ("eo", "2")]].concat());
    check_jacobian(&shroud, true);
    check_jacobian(&shroud, false);
    let element = ring(
        &[
            &smooth[..],
            &[("blades", "6"), ("eo", "1"), ("coupling", "element")],
        ]
        .concat(),
    );
    check_jacobian(&element, true);
    check_jacobian(&element, false);
}

#[test]
fn the_jacobian_matches_finite_differences_for_the_lagrangian() {
    // A rise above zero speed gives the slipping samples a slope too.
    for coupling in ["shroud", "element"] {
        let p = ring(&[
            ("law", "modified"),
            ("vr", "0"),
            ("rise", "2"),
            ("blades", "5"),
            ("eo", "2"),
            ("coupling", coupling),
        ]);
        check_jacobian(&p, true);
        check_jacobian(&p, false);
    }
}

#[test]
fn the_jacobian_matches_finite_differences_for_jenkins() {
    for coupling in ["shroud", "element"] {
        let p = ring(&[
            ("law", "jenkins"),
            ("kt", "20000"),
            ("ft", "0.05"),
            ("ft2", "0.05"),
            ("blades", "5"),
            ("eo", "1"),
            ("coupling", coupling),
        ]);
        check_jacobian(&p, true);
        check_jacobian(&p, false);
    }
}

#[test]
fn the_jacobian_matches_finite_differences_on_the_couples() {
    for model in ["direct", "element"] {
        for law in [
            &[("law", "tanh"), ("vr", "0.05")][..],
            &[("law", "modified"), ("vr", "0"), ("rise", "2")][..],
            &[
                ("law", "jenkins"),
                ("kt", "20000"),
                ("ft", "0.05"),
                ("ft2", "0.05"),
            ][..],
        ] {
            let mut p = Params::default();
            p.set("model", model).unwrap();
            p.set("ratio", "0.7").unwrap();
            for (k, v) in law {
                p.set(k, v).unwrap();
            }
            check_jacobian(&p, false);
        }
    }
}

#[test]
fn one_body_s_amplitude_is_the_one_every_body_s_gives() {
    // body_amplitude (one body synthesised) against amplitudes (every shown one), on the
    // cyclic reduction of an element ring (blades and elements, every sector a shifted copy)
    // and on a couple.
    let mut couple = Params::default();
    couple.set("model", "element").unwrap();
    for (p, cyclic) in [
        (
            ring(&[("blades", "6"), ("eo", "2"), ("coupling", "element")]),
            true,
        ),
        (couple, false),
    ] {
        let b = Balance::new(&topology::build(&p), 5, 128, cyclic).unwrap();
        let x: Vec<f64> = (0..b.unknowns())
            .map(|i| 1e-3 * ((i as f64) * 0.7).sin())
            .collect();
        let all = b.amplitudes(&x).0;
        for (body, &want) in all.iter().enumerate() {
            assert_eq!(b.body_amplitude(&x, body), want, "body {body}");
        }
    }
}

#[test]
fn the_jacobian_matches_finite_differences_on_beam_blades() {
    // A beam blade's springs and dampers between its bodies (Rayleigh damping, a mid-span
    // force), on the couples and on a ring, cyclic and full.
    let beam = [
        ("blade", "beam"),
        ("beam_elements", "4"),
        ("beam_modes", "2"),
        ("force_node", "2"),
        ("rayleigh_a", "3"),
        ("rayleigh_b", "0.00002"),
        ("law", "jenkins"),
        ("kt", "20000"),
        ("ft", "0.05"),
    ];
    for model in ["direct", "element"] {
        let mut p = Params::default();
        p.set("model", model).unwrap();
        for (k, v) in beam {
            p.set(k, v).unwrap();
        }
        check_jacobian(&p, false);
    }
    let p = ring(&[&beam[..], &[("blades", "5"), ("eo", "2"), ("kc", "300")]].concat());
    check_jacobian(&p, true);
    check_jacobian(&p, false);
}
