//! Nonlinear modes by EPMC (`blade-couple modes`): against the linear modes' closed form, the
//! Jenkins contact's describing function at one harmonic, and the Coulomb energy balance.

use std::f64::consts::{PI, TAU};

use blade_couple::model::Params;
use blade_couple::sim::hb::HbSettings;
use blade_couple::sim::hb::epmc::{Epmc, Shape};

fn params(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in pairs {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

fn settings(harmonics: usize, samples: usize) -> HbSettings {
    HbSettings {
        harmonics,
        samples,
        stability: false,
    }
}

#[test]
fn without_friction_the_mode_is_the_linear_one() {
    // Ft = 0: each mode is linear at any amplitude, ω = √(k_eff/m) and ζ = b/(2mω) (the
    // blades' damping is mass-proportional, which the artificial −2ζΩM exactly cancels): a
    // couple's two blade modes (k_eff = k), a ring's travelling wave of nodal diameter 3 with
    // disk springs (k_eff = k + 4kc·sin²(π·3/12)).
    let (m, k, b) = (0.2f64, 1e5f64, 0.1f64);
    let wave = k + 4.0 * 300.0 * (PI * 3.0 / 12.0).sin().powi(2);
    for (sets, shape, k_eff) in [
        (vec![("ft", "0")], Shape::AntiPhase, k),
        (vec![("ft", "0")], Shape::InPhase, k),
        (
            vec![
                ("ft", "0"),
                ("model", "ring"),
                ("blades", "12"),
                ("eo", "3"),
                ("kc", "300"),
            ],
            Shape::AntiPhase,
            wave,
        ),
    ] {
        let p = params(&sets);
        let e = Epmc::new(&p, settings(7, 256), shape).unwrap();
        let pts = e.backbone(&[1e-4, 1e-3, 1e-2]);
        assert_eq!(pts.len(), 3, "{sets:?}");
        let w = (k_eff / m).sqrt();
        for pt in &pts {
            assert!(
                (pt.f_hz * TAU / w - 1.0).abs() < 1e-9,
                "{sets:?}: {} Hz",
                pt.f_hz
            );
            let zeta = b / (2.0 * m * w);
            assert!(
                (pt.zeta / zeta - 1.0).abs() < 1e-9,
                "{sets:?}: zeta {}",
                pt.zeta
            );
        }
    }
}

/// The Jenkins contact's describing function at relative amplitude `u` [m]: the equivalent
/// stiffness (kt/π)(β − sin 2β/2), cos β = 1 − 2Ft/(kt·u), and the energy dissipated per
/// cycle 4Ft(u − Ft/kt); stuck (kt, 0) below u = Ft/kt.
fn jenkins_describing(kt: f64, ft: f64, u: f64) -> (f64, f64) {
    if u <= ft / kt {
        return (kt, 0.0);
    }
    let beta = (1.0 - 2.0 * ft / (kt * u)).acos();
    (
        kt / PI * (beta - (2.0 * beta).sin() / 2.0),
        4.0 * ft * (u - ft / kt),
    )
}

#[test]
fn a_jenkins_couple_s_mode_at_one_harmonic_is_its_describing_function() {
    // The direct couple's anti-phase mode: the blades swing ±Y, the contact slides u = 2Y. At
    // H = 1 each blade feels the Jenkins force's first harmonic: ω² = (k + 2·k_eq(2Y))/m, and
    // the artificial damping supplies what the blades' b and the contact's W dissipate,
    // ζ = b/(2mω) + W/(4π·m·ω²·Y²); Y = q/√(2m). From stuck through micro- to gross slip.
    let (m, k, b, kt, ft) = (0.2f64, 1e5f64, 0.1f64, 2000.0f64, 0.3f64);
    let p = params(&[("law", "jenkins"), ("kt", "2000"), ("ft", "0.3")]);
    let e = Epmc::new(&p, settings(1, 8192), Shape::AntiPhase).unwrap();
    let qs: Vec<f64> = (0..=24)
        .map(|i| 1e-5 * 10f64.powf(i as f64 / 8.0))
        .collect();
    let pts = e.backbone(&qs);
    assert_eq!(pts.len(), qs.len(), "every amplitude converged");
    for pt in &pts {
        let y = pt.q / (2.0 * m).sqrt();
        let (k_eq, w_fric) = jenkins_describing(kt, ft, 2.0 * y);
        let w = ((k + 2.0 * k_eq) / m).sqrt();
        let zeta = b / (2.0 * m * w) + w_fric / (4.0 * PI * m * w * w * y * y);
        // (The AFT's 8192 samples: 2.4e-10 in f, 7e-8 in ζ at most.)
        assert!(
            (pt.f_hz * TAU / w - 1.0).abs() < 1e-9,
            "q {}: {} vs {} Hz",
            pt.q,
            pt.f_hz,
            w / TAU
        );
        assert!(
            (pt.zeta / zeta - 1.0).abs() < 1e-6,
            "q {}: zeta {} vs {zeta}",
            pt.q,
            pt.zeta
        );
        assert!((pt.amp_m[0] / y - 1.0).abs() < 1e-9, "q {}", pt.q);
    }
}

#[test]
fn the_anti_phase_coulomb_ring_s_damping_is_its_energy_balance() {
    // A shroud ring at σ = π (eo = N/2): neighbours swing ±Y, each blade is an oscillator with
    // two contacts sliding at 2ẏ, which dissipate 8·Ft·Y per blade and cycle in gross slip;
    // at H = 1 the friction force's first harmonic is in phase with the velocity, so
    // ω = √(k/m) and ζ = b/(2mω) + 4Ft/(π·m·ω²·Y), Y = q/√m (one blade a sector).
    let (m, k, b, ft) = (0.2f64, 1e5f64, 0.1f64, 0.3f64);
    let p = params(&[
        ("model", "ring"),
        ("blades", "8"),
        ("eo", "4"),
        ("law", "coulomb"),
    ]);
    let e = Epmc::new(&p, settings(1, 1024), Shape::AntiPhase).unwrap();
    let qs: Vec<f64> = [4e-2, 2e-2, 1e-2, 5e-3, 2e-3].to_vec();
    let pts = e.backbone(&qs);
    assert_eq!(pts.len(), qs.len(), "every amplitude converged");
    let w = (k / m).sqrt();
    for pt in &pts {
        let y = pt.q / m.sqrt();
        let zeta = b / (2.0 * m * w) + 4.0 * ft / (PI * m * w * w * y);
        assert!(
            (pt.f_hz * TAU / w - 1.0).abs() < 1e-9,
            "q {}: {} Hz",
            pt.q,
            pt.f_hz
        );
        // The mixed Lagrangian's one harmonic of the force clips λ + ε·u̇ (its window about
        // each reversal narrows as the speed grows): 1.1e-10 at q = 0.04, 1.4e-8 at 0.002,
        // falling like 1/q².
        assert!(
            (pt.zeta / zeta - 1.0).abs() < 1e-7,
            "q {}: zeta {} vs {zeta}",
            pt.q,
            pt.zeta
        );
    }
}

/// A tuned 24-blade ring (engine order 6) with 2-D shroud contacts at 30°, kt 2000 N/m: the
/// contacts open half the period, and the resonance lies beyond 116 Hz.
fn open_contact_ring() -> Vec<(&'static str, &'static str)> {
    vec![
        ("model", "ring"),
        ("blades", "24"),
        ("eo", "6"),
        ("law", "contact2d"),
        ("kt", "2000"),
        ("alpha", "30"),
    ]
}

#[test]
fn the_mode_s_synthesised_peak_is_the_forced_balance_s() {
    // Single-nonlinear-mode synthesis: at resonance the modal force balances the modal
    // damping, 2ζω²q = |φᴴF|. Against the full harmonic balance's forced peak (an independent
    // solve over the band, with all its harmonics and both families of motion): the ring-damper
    // wheel where friction barely damps (Ft 0.3 N) and at its optimum (1.05 N), a Jenkins
    // couple forced anti-phase (ratio 0.5), and the 2-D contact's couple and ring.
    use blade_couple::report::modes::{modes, parse_amplitudes};
    let ring = |ft: &'static str| {
        vec![
            ("model", "ring"),
            ("blades", "24"),
            ("eo", "6"),
            ("law", "jenkins"),
            ("kt", "2000"),
            ("ft", ft),
            ("f_start", "111.5"),
            ("f_end", "116"),
        ]
    };
    for (sets, within) in [
        (ring("0.3"), 1e-3),
        (ring("1.05"), 5e-3),
        (
            vec![
                ("law", "jenkins"),
                ("kt", "2000"),
                ("ft", "0.3"),
                ("ratio", "0.5"),
            ],
            1e-4,
        ),
        // The 2-D contact inclined at 30°: the Z-shroud couple, and its ring with the
        // contacts open half the period (kt 2000 N/m, the resonance beyond 116 Hz).
        (
            vec![
                ("law", "contact2d"),
                ("kt", "10000"),
                ("alpha", "30"),
                ("ratio", "0.5"),
                ("f_start", "110"),
                ("f_end", "124"),
            ],
            1e-3,
        ),
        (
            [
                open_contact_ring(),
                vec![("f_start", "114"), ("f_end", "122")],
            ]
            .concat(),
            2e-3,
        ),
    ] {
        let p = params(&sets);
        let amplitudes = parse_amplitudes("1e-6:3e-2:60").unwrap();
        let m = modes(&p, Shape::AntiPhase, &amplitudes).unwrap();
        assert_eq!(m.backbone.len(), 60, "{sets:?}");
        let s = m.synthesis.expect("the balance is crossed");
        let gap = s.peak_m / m.forced.peak_m - 1.0;
        assert!(
            gap.abs() < within,
            "{sets:?}: {} vs {} m",
            s.peak_m,
            m.forced.peak_m
        );
        assert!(
            (s.f_hz - m.forced.f_hz).abs() < 0.01,
            "{sets:?}: {} vs {} Hz",
            s.f_hz,
            m.forced.f_hz
        );
    }
}

#[test]
fn the_command_prints_both_peaks_and_writes_the_backbone_and_its_figure() {
    let dir = tempfile::tempdir().unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args([
            "modes",
            "--set",
            "ft=1.05",
            "--amplitudes",
            "1e-5:1e-2:30",
            "--out",
            "m.csv",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with("backbone: 30 points"), "{text}");
    assert!(
        text.contains("forced peak from the mode (synthesis): 0.74"),
        "{text}"
    );
    assert!(text.contains("full harmonic balance: 0.7437 mm"), "{text}");
    let csv = std::fs::read_to_string(dir.path().join("m.csv")).unwrap();
    assert!(csv.starts_with("amax_m,q,f_hz,zeta\n"));
    assert_eq!(csv.lines().count(), 31);
    assert!(dir.path().join("m.svg").exists());
}

#[test]
fn the_explorer_s_backbone_follows_the_mode_the_forcing_excites() {
    // A Jenkins couple (kt 2000 N/m): at ls/lr = 0.5 the forcing is anti-phase, and the
    // backbone starts stuck at ω² = (k + 2kt)/m and falls towards √(k/m) as the contact slips;
    // at ls/lr = 1 it is in phase, the contact never slides, and every point is √(k/m).
    use blade_couple::report::modes::{BACKBONE_POINTS, backbone_points, excited_shape};
    let (m, k, kt) = (0.2f64, 1e5f64, 2000.0f64);
    let anti = params(&[("law", "jenkins"), ("kt", "2000"), ("ratio", "0.5")]);
    let same = params(&[("law", "jenkins"), ("kt", "2000"), ("ratio", "1")]);
    assert_eq!(excited_shape(&anti), Shape::AntiPhase);
    assert_eq!(excited_shape(&same), Shape::InPhase);
    let top = 5e-3;
    let stuck = ((k + 2.0 * kt) / m).sqrt() / TAU;
    let free = (k / m).sqrt() / TAU;
    let a = backbone_points(&anti, top).unwrap();
    assert_eq!(a.len(), BACKBONE_POINTS, "every amplitude converged");
    assert!(
        (a[0].f_hz / stuck - 1.0).abs() < 1e-9,
        "{} vs {stuck}",
        a[0].f_hz
    );
    assert!((a[0].amp_m[0] / (top * 1e-3) - 1.0).abs() < 1e-6);
    assert!(
        a.windows(2).all(|w| w[1].f_hz <= w[0].f_hz + 1e-9),
        "softening"
    );
    let last = a.last().unwrap();
    assert!(last.f_hz < stuck && last.f_hz > free);
    // (The amplitudes are the first harmonic's; amp_m the largest displacement, a little off
    // it where the contact slips.)
    assert!(
        (last.amp_m[0] / top - 1.0).abs() < 1e-2,
        "{}",
        last.amp_m[0]
    );
    for q in backbone_points(&same, top).unwrap() {
        assert!((q.f_hz / free - 1.0).abs() < 1e-9, "{}", q.f_hz);
    }
}

#[test]
fn a_wheel_s_mode_of_another_nodal_diameter_runs_from_stuck_to_free() {
    // ring-damper with disk springs kc = 350 N/m (eo 6): the travelling wave of ND 2. At small
    // amplitude its Jenkins shrouds stick, k_eff = k + 4(kc + kt)·sin²(π·2/24); at large ones
    // they slide and k_eff → k + 4kc·sin²(π·2/24); ζ = b/(2mω) where stuck. The forcing (EO 6
    // → ND 6) does not excite ND 2: no synthesis, and the summary says so.
    use blade_couple::report::modes::{modes_of_diameter, parse_amplitudes, summary_text};
    let p = params(&[
        ("model", "ring"),
        ("blades", "24"),
        ("eo", "6"),
        ("coupling", "shroud"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("kc", "350"),
        ("ft", "0.1"),
        ("f_start", "111.5"),
        ("f_end", "116"),
    ]);
    let (m, k, b) = (0.2f64, 1e5f64, 0.1f64);
    let s2 = (PI * 2.0 / 24.0).sin().powi(2);
    let stuck = ((k + 4.0 * (350.0 + 2000.0) * s2) / m).sqrt();
    let free = ((k + 4.0 * 350.0 * s2) / m).sqrt();
    let amps = parse_amplitudes("1e-7:3e-2:40").unwrap();
    let modes = modes_of_diameter(&p, 2, &amps).unwrap();
    assert_eq!(modes.other_diameter, Some((2, 6)));
    assert!(modes.synthesis.is_none());
    let first = modes.backbone.first().unwrap();
    let last = modes.backbone.last().unwrap();
    assert!(
        (TAU * first.f_hz / stuck - 1.0).abs() < 1e-9,
        "{} vs {}",
        first.f_hz,
        stuck / TAU
    );
    assert!((first.zeta / (b / (2.0 * m * stuck)) - 1.0).abs() < 1e-6);
    // Sliding far past the slip limit (Ft = 0.1 N against kt·a = 60 N at 3 cm): within 0.1 %
    // of the free frequency's distance from the stuck one.
    let (fs, ff) = (stuck / TAU, free / TAU);
    assert!(
        (last.f_hz - ff).abs() < 1e-3 * (fs - ff),
        "{} vs the free {ff}",
        last.f_hz
    );
    for w in modes.backbone.windows(2) {
        assert!(
            w[1].f_hz <= w[0].f_hz + 1e-9,
            "the frequency falls with amplitude"
        );
    }
    assert!(summary_text(&modes).contains("mode of ND 2, not the engine order's ND 6"));
    // ND 6 itself is the engine order's mode, with its synthesis.
    let own = modes_of_diameter(&p, 6, &amps).unwrap();
    assert_eq!(own.other_diameter, None);
    assert!(own.synthesis.is_some());
}

#[test]
fn a_nodal_diameter_off_the_wheel_is_refused() {
    for (args, want) in [
        (
            vec!["modes", "--nd", "13"],
            "--nd 13: a nodal diameter of this 24-blade wheel is 0 ... 12",
        ),
        (
            vec!["modes", "--preset", "fig07", "--nd", "1"],
            "--nd: model direct has no nodal diameters",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
            .args(&args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{err}");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "nothing written"
        );
    }
}

/// Where the full balance's peak is the band's edge, the comparison means nothing, and the
/// summary says so: the 2-D contact ring above, its band cut at 116 Hz below its resonance.
#[test]
fn a_forced_peak_on_the_band_s_edge_is_called_so() {
    use blade_couple::report::modes::{modes, parse_amplitudes, summary_text};
    let mut sets = [open_contact_ring(), vec![("f_start", "111.5")]].concat();
    let amplitudes = parse_amplitudes("1e-6:3e-2:20").unwrap();
    let cut = modes(
        &params(&[sets.clone(), vec![("f_end", "116")]].concat()),
        Shape::AntiPhase,
        &amplitudes,
    )
    .unwrap();
    assert!(
        (cut.forced.f_hz - 116.0).abs() < 1e-9,
        "{}",
        cut.forced.f_hz
    );
    assert!(summary_text(&cut).contains("peak lies on the band's edge (116.0000 Hz)"));
    sets.push(("f_end", "122"));
    let whole = modes(&params(&sets), Shape::AntiPhase, &amplitudes).unwrap();
    assert!(
        whole.forced.f_hz > 116.1 && whole.forced.f_hz < 116.3,
        "{}",
        whole.forced.f_hz
    );
    assert!(!summary_text(&whole).contains("band's edge"));
}
