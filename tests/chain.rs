//! The open chain of blades (`model = chain`, the ring without its closing gap) checked against
//! independent truth: a chain of two is the couple at half a turn of delay, the linear chain is
//! its hand-built tridiagonal complex solve, the nonlinear chain's harmonic balance is the
//! stepped-sine steady state, and its energy per period balances; the mistuning and map studies
//! run it from the command line.

use std::f64::consts::TAU;

use blade_couple::model::{Params, topology};
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};
use blade_couple::sim::{Steady, SteadyPoint, Sweep};

fn params(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in pairs {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

fn with(p: &Params, pairs: &[(&str, &str)]) -> Params {
    let mut q = p.clone();
    for (k, v) in pairs {
        q.set(k, v).unwrap();
    }
    q
}

/// The harmonic-balance point at one frequency.
fn at(p: &Params, f_hz: f64) -> HbPoint {
    let f = f_hz.to_string();
    let q = with(p, &[("f_start", &f), ("f_end", &f)]);
    let mut pts: Vec<HbPoint> = Hb::new(&q, HbSettings::of(&q))
        .unwrap()
        .map(|r| r.unwrap())
        .collect();
    assert_eq!(pts.len(), 1);
    pts.remove(0)
}

#[test]
fn a_chain_builds_the_ring_without_its_closing_gap() {
    for coupling in ["shroud", "element"] {
        let ring = params(&[
            ("model", "ring"),
            ("blades", "6"),
            ("eo", "2"),
            ("kc", "300"),
        ]);
        let ring = with(&ring, &[("coupling", coupling)]);
        let chain = with(&ring, &[("model", "chain")]);
        let (r, c) = (topology::build(&ring), topology::build(&chain));
        let per_gap = r.contacts.len() / 6;
        assert_eq!(c.contacts.len(), 5 * per_gap, "{coupling}: five gaps");
        assert_eq!(c.couplings.len(), 5);
        assert_eq!(c.dof(), r.dof() - (per_gap - 1), "{coupling}");
        // No contact or spring reaches from the last blade back to the first.
        for ct in &c.contacts {
            assert!(![(5, 0), (0, 5)].contains(&(ct.a, ct.b)));
        }
        assert!(c.couplings.iter().all(|k| !(k.a == 5 && k.b == 0)));
        assert_eq!(c.forcing, r.forcing, "the ring's engine-order forcing");
        assert!(
            !c.is_cyclic_symmetric(),
            "an open chain has no cyclic reduction"
        );
    }
}

#[test]
fn a_chain_of_two_is_the_couple_at_half_a_turn() {
    // Two blades, one gap, the second blade's force half a turn behind: the direct couple at
    // ls/lr = 0.5 (shroud) and the element couple (element gap), through the other topology.
    for (coupling, model, law) in [
        ("shroud", "direct", &[("law", "coulomb")][..]),
        ("shroud", "direct", &[("law", "tanh"), ("vr", "0.05")][..]),
        (
            "element",
            "element",
            &[("law", "jenkins"), ("kt", "2000")][..],
        ),
    ] {
        let mut chain = params(&[
            ("model", "chain"),
            ("blades", "2"),
            ("eo", "1"),
            ("coupling", coupling),
        ]);
        let mut couple = params(&[("model", model), ("ratio", "0.5")]);
        for (k, v) in law {
            chain.set(k, v).unwrap();
            couple.set(k, v).unwrap();
        }
        for f in [111.93, 112.47, 112.81] {
            let (a, b) = (at(&chain, f), at(&couple, f));
            let scale = b.point.amp_m.iter().fold(0.0, |m: f64, v| m.max(*v));
            for j in 0..a.point.amp_m.len() {
                let (x, y) = (a.point.amp_m[j], b.point.amp_m[j]);
                // (The element of an anti-phase couple stays at rest: compared on the blades'
                // scale.)
                assert!(
                    (x - y).abs() < 1e-9 * scale,
                    "{coupling} {law:?} at {f} Hz, body {j}: chain {x:e} vs couple {y:e}"
                );
            }
        }
        // The time integration of the same bodies and contacts: the same sweep, bit for bit.
        let short = [("f_start", "112.2"), ("f_end", "112.4"), ("accel", "20")];
        let sweep = |p: &Params| -> Vec<f64> {
            Sweep::new(&with(p, &short))
                .unwrap()
                .map(|r| r.unwrap().amp_m[0])
                .collect()
        };
        assert_eq!(sweep(&chain), sweep(&couple), "{coupling} {law:?}");
    }
}

#[test]
fn the_linear_chain_is_its_tridiagonal_complex_solve() {
    use nalgebra::{Complex, DMatrix, DVector};
    let (n, eo, kc, m, k, b) = (5usize, 2.0, 700.0, 0.2, 1e5, 0.1);
    let p = params(&[
        ("model", "chain"),
        ("blades", "5"),
        ("eo", "2"),
        ("kc", "700"),
        ("ft", "0"),
    ]);
    for f in [109.37, 112.91, 114.26, 118.03] {
        let w = TAU * f;
        // Built by hand: each blade to ground, a disk spring between neighbours, none from the
        // last blade back to the first; blade j forced by e^{-i 2π eo j / N}.
        let a = DMatrix::from_fn(n, n, |i, j| {
            let ends = usize::from(i > 0) + usize::from(i + 1 < n);
            if i == j {
                Complex::new(k + kc * ends as f64 - w * w * m, w * b)
            } else if i.abs_diff(j) == 1 {
                Complex::new(-kc, 0.0)
            } else {
                Complex::new(0.0, 0.0)
            }
        });
        let force = DVector::from_fn(n, |j, _| {
            let phi = TAU * eo * j as f64 / n as f64;
            Complex::new(phi.cos(), -phi.sin())
        });
        let y = a.lu().solve(&force).unwrap();
        let q = at(&p, f);
        for j in 0..n {
            let (got, exact) = (q.point.amp_m[j], y[j].norm());
            assert!(
                (got / exact - 1.0).abs() < 1e-9,
                "blade {} at {f} Hz: {got:e} vs {exact:e}",
                j + 1
            );
        }
        assert_eq!(q.stable, Some(true), "a damped linear chain is stable");
    }
}

#[test]
fn the_nonlinear_chain_is_its_stepped_sine_steady_state_and_balances_energy() {
    for (label, sets, bound) in [
        (
            "rigid shroud",
            &[("law", "coulomb"), ("kc", "300")][..],
            5e-3,
        ),
        (
            "jenkins element",
            &[
                ("law", "jenkins"),
                ("kt", "2000"),
                ("coupling", "element"),
                ("ft2", "0.2"),
            ][..],
            1.5e-2,
        ),
    ] {
        let mut p = params(&[("model", "chain"), ("blades", "5"), ("eo", "2")]);
        for (k, v) in sets {
            p.set(k, v).unwrap();
        }
        let q = with(
            &p,
            &[
                ("f_start", "112.37"),
                ("f_end", "113.61"),
                ("f_step", "0.62"),
                ("max_periods", "6000"),
            ],
        );
        let steady: Vec<SteadyPoint> = Steady::new(&q).unwrap().map(|r| r.unwrap()).collect();
        assert_eq!(steady.len(), 3);
        for s in &steady {
            let h = at(&p, s.point.f_hz);
            for j in 0..5 {
                let (a, b) = (h.point.amp_m[j], s.point.amp_m[j]);
                assert!(
                    (a / b - 1.0).abs() < bound,
                    "{label} at {} Hz, blade {}: HB {a:e} vs steady {b:e}",
                    s.point.f_hz,
                    j + 1
                );
            }
            let [input, viscous, friction] = h.energy_j;
            assert!(
                ((viscous + friction) / input - 1.0).abs() < 1e-6,
                "{label}: input {input:e}, viscous {viscous:e}, friction {friction:e}"
            );
            assert!(friction > 0.0, "{label}: the contacts dissipate");
        }
    }
}

#[test]
fn the_chain_runs_in_the_mistuning_and_map_studies_from_the_command_line() {
    use std::process::Command;
    let dir = tempfile::tempdir().unwrap();
    let bin = || Command::new(env!("CARGO_BIN_EXE_blade-couple"));
    let chain = [
        "model=chain",
        "blades=4",
        "eo=1",
        "law=jenkins",
        "kt=2000",
        "f_start=112",
        "f_end=113.5",
        "samples=256",
    ];
    let with_sets = |cmd: &mut Command, extra: &[&str]| {
        for s in chain.iter().chain(extra) {
            cmd.args(["--set", s]);
        }
    };
    // Two mistuned chains: one row each, an amplification factor and its blade.
    let out = dir.path().join("af.csv");
    let mut m = bin();
    m.args(["mistuning", "--samples", "2", "--out"]).arg(&out);
    with_sets(&mut m, &["mistuning=0.03"]);
    let o = m.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 3, "a header and two samples:\n{text}");
    // A 2 × 2 map of the friction force and the disk spring: the chain's peak in each cell.
    let out = dir.path().join("map.csv");
    let mut m = bin();
    m.args([
        "map",
        "--x",
        "ft=0.1:0.5:0.4",
        "--y",
        "kc=0:200:200",
        "--out",
    ])
    .arg(&out);
    with_sets(&mut m, &[]);
    let o = m.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let peaks: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(4).unwrap().parse().unwrap())
        .collect();
    assert_eq!(peaks.len(), 4, "{text}");
    assert!(peaks.iter().all(|a| *a > 0.0 && a.is_finite()), "{text}");
}
