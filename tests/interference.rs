//! Interference diagrams (ZZENF and Campbell) of tuned wheels, against closed forms and the
//! whole wheel's eigenvalues.

use std::f64::consts::{PI, TAU};

use blade_couple::model::{Params, topology};
use blade_couple::report::interference::{Family, aliased_nd, campbell, modes};

fn ring(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    p.set("model", "ring").unwrap();
    for (k, v) in pairs {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

/// The closed form of a 1-DOF shroud ring: f_n = √((k + 4·k_link·sin²(πn/N))/m)/2π.
fn shroud_hz(k: f64, k_link: f64, m: f64, n: usize, blades: usize) -> f64 {
    ((k + 4.0 * k_link * (PI * n as f64 / blades as f64).sin().powi(2)) / m).sqrt() / TAU
}

#[test]
fn a_shroud_ring_s_zzenf_is_the_closed_form_free_and_stuck() {
    // Free contacts leave the disk springs kc; stuck Jenkins contacts add kt beside them.
    let p = ring(&[
        ("blades", "24"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("kc", "350"),
    ]);
    let all = modes(&p, 0.0, 0.0).unwrap();
    for n in 0..=12 {
        for (family, link) in [(Family::Free, 350.0), (Family::Stuck, 2350.0)] {
            let mine: Vec<f64> = (all.iter())
                .filter(|m| m.nd == n && m.family == family)
                .map(|m| m.f_hz)
                .collect();
            let want = shroud_hz(1e5, link, 0.2, n, 24);
            assert_eq!(mine.len(), 1, "nd {n} {family:?}");
            assert!(
                (mine[0] - want).abs() < 1e-9 * want,
                "nd {n} {family:?}: {} vs {want}",
                mine[0]
            );
        }
    }
}

#[test]
fn stuck_rigid_shrouds_lock_every_nodal_diameter_but_zero() {
    // A rigid contact stuck joins its blades: only the motion with no relative displacement,
    // every blade alike (nodal diameter 0), is left, at the bare blade's frequency.
    let p = ring(&[("blades", "12"), ("law", "coulomb"), ("kc", "300")]);
    let stuck: Vec<_> = (modes(&p, 0.0, 0.0).unwrap().into_iter())
        .filter(|m| m.family == Family::Stuck)
        .collect();
    assert_eq!(stuck.len(), 1);
    assert_eq!(stuck[0].nd, 0);
    let want = (1e5f64 / 0.2).sqrt() / TAU;
    assert!((stuck[0].f_hz - want).abs() < 1e-9 * want);
}

#[test]
fn an_element_ring_s_modes_are_the_whole_wheel_s_eigenvalues() {
    // Friction elements between the blades (two bodies a sector): the nodal diameters' modes,
    // each n and N − n counted, are every eigenvalue of the whole wheel's K·x = ω²·M·x (with
    // stuck Jenkins contacts their springs kt), an independent solve of N·2 bodies.
    for (family, law) in [(Family::Free, "jenkins"), (Family::Stuck, "jenkins")] {
        let p = ring(&[
            ("blades", "10"),
            ("coupling", "element"),
            ("law", law),
            ("kt", "1500"),
            ("kc", "200"),
            ("m3", "0.05"),
            ("k3", "20000"),
        ]);
        let mut mine: Vec<f64> = Vec::new();
        for m in modes(&p, 0.0, 0.0).unwrap() {
            if m.family != family {
                continue;
            }
            let copies = if m.nd == 0 || m.nd == 5 { 1 } else { 2 };
            mine.extend(std::iter::repeat_n(m.f_hz, copies));
        }
        mine.sort_by(f64::total_cmp);
        let system = topology::build(&p);
        let (mass, _, k_free) = system.linear_matrices();
        let k = match family {
            Family::Free => k_free,
            Family::Stuck => system.stiffness_with_contact_springs(),
        };
        let minv_sqrt = mass.map(|x| if x > 0.0 { 1.0 / x.sqrt() } else { 0.0 });
        let a = &minv_sqrt * k * &minv_sqrt;
        let mut whole: Vec<f64> = (a.symmetric_eigen().eigenvalues.iter())
            .map(|w2| w2.max(0.0).sqrt() / TAU)
            .collect();
        whole.sort_by(f64::total_cmp);
        assert_eq!(mine.len(), whole.len(), "{family:?}");
        for (a, b) in mine.iter().zip(&whole) {
            assert!((a - b).abs() < 1e-8 * b, "{family:?}: {a} vs {b}");
        }
    }
}

#[test]
fn engine_orders_alias_to_plus_or_minus_eo_mod_n() {
    let n = 24;
    for (eo, nd) in [
        (0, 0),
        (3, 3),
        (12, 12),
        (13, 11),
        (23, 1),
        (24, 0),
        (25, 1),
        (30, 6),
        (37, 11),
    ] {
        assert_eq!(aliased_nd(eo, n), nd, "eo {eo}");
        // The same as the smallest |eo − j·N| over j.
        let direct = (0..4)
            .map(|j| (eo as i64 - j * n as i64).unsigned_abs())
            .min()
            .unwrap();
        assert_eq!(aliased_nd(eo, n), direct as usize, "eo {eo}");
    }
}

#[test]
fn campbell_crossings_are_where_the_stiffened_mode_meets_the_engine_order() {
    // With k(Ω) = k + k_Ω·Ω², a mode of nodal diameter n meets engine order e (e·Ω/2π) where
    // Ω² = k_eff/(m·e² − k_Ω), k_eff = k + 4·k_link·sin²(πn/N): closed form, at speeds off the
    // diagram's grid.
    let p = ring(&[
        ("blades", "24"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("kc", "350"),
    ]);
    let k_omega = 0.05;
    let speeds: Vec<f64> = (0..=40).map(|i| 500.0 + 350.0 * i as f64).collect();
    let (curves, crossings) = campbell(&p, &speeds, 8, k_omega).unwrap();
    assert_eq!(curves.len(), speeds.len());
    let mut seen = 0;
    for c in &crossings {
        let link = match c.family {
            Family::Free => 350.0,
            Family::Stuck => 2350.0,
        };
        let s = (PI * c.nd as f64 / 24.0).sin().powi(2);
        let k_eff = 1e5 + 4.0 * link * s;
        let e = c.eo as f64;
        let omega = (k_eff / (0.2 * e * e - k_omega)).sqrt();
        let rpm = omega * 60.0 / TAU;
        assert_eq!(c.nd, aliased_nd(c.eo, 24));
        assert!((c.rpm - rpm).abs() < 1e-6 * rpm, "{c:?} vs {rpm} rpm");
        assert!((c.f_hz - e * rpm / 60.0).abs() < 1e-6 * c.f_hz);
        seen += 1;
    }
    // Each engine order 1 … 8 meets each family of its diameter once: every crossing whose
    // closed-form speed lies in 500 … 14500 rpm is found, and no other.
    let inside = (1..=8u64)
        .flat_map(|e| [350.0, 2350.0].map(move |link| (e, link)))
        .filter(|&(e, link)| {
            let s = (PI * aliased_nd(e, 24) as f64 / 24.0).sin().powi(2);
            let rpm =
                ((1e5 + 4.0 * link * s) / (0.2 * (e * e) as f64 - k_omega)).sqrt() * 60.0 / TAU;
            (500.0..=14500.0).contains(&rpm)
        })
        .count();
    assert_eq!(seen, inside);
    assert!(seen >= 8, "{seen} crossings");
}

#[test]
fn the_commands_write_their_csvs_and_figures_and_print_the_answer() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8(o.stdout).unwrap()
    };
    // ring-eo's Jenkins shrouds, kc = 350 N/m: engine order 13 aliases to diameter 11.
    let text = run(&["zzenf", "--set", "kc=350", "--rpm", "600", "--out", "z.csv"]);
    assert!(text.contains("EO  13 -> ND  11"), "{text}");
    let csv = std::fs::read_to_string(dir.path().join("z.csv")).unwrap();
    assert!(csv.starts_with("nd,family,mode,f_hz\n"));
    assert_eq!(csv.lines().count(), 1 + 2 * 13);
    assert!(dir.path().join("z.svg").exists());
    let text = run(&[
        "campbell",
        "--set",
        "kc=350",
        "--k-omega",
        "0.05",
        "--out",
        "c.csv",
    ]);
    assert!(text.starts_with("24 resonances in 0 … 8000 rpm"), "{text}");
    let crossings = std::fs::read_to_string(dir.path().join("c.crossings.csv")).unwrap();
    assert!(crossings.starts_with("eo,nd,family,mode,rpm,f_hz\n"));
    assert_eq!(crossings.lines().count(), 25);
    assert!(dir.path().join("c.svg").exists() && dir.path().join("c.csv").exists());
}
