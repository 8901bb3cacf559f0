//! The ring of N blades checked against independent truth: the tuned linear ring's natural
//! frequencies and travelling-wave response (closed forms), the σ = π Coulomb ring (energy
//! balance), a fully stuck Jenkins ring (= the linear ring with kc + kt), the energy audit,
//! mistuning draws, the dynamically sized integrator against the fixed-size one on the couples,
//! and the CLI's refusals.

use std::f64::consts::TAU;

use blade_couple::model::excitation::Chirp;
use blade_couple::model::samples::{
    ring_anti_phase_coulomb_peak_m, ring_engine_order_amplitude_m, ring_natural_frequencies_rad_s,
};
use blade_couple::model::stability::linear_eigenvalues;
use blade_couple::model::{Params, topology};
use blade_couple::sim::dynamics::{Any, Pair, Star};
use blade_couple::sim::{Integrator, Steady, SteadyPoint, TimeHistory, TimeSample};

fn params(sets: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in sets {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

fn steady(p: &Params) -> Vec<SteadyPoint> {
    Steady::new(p).unwrap().map(|r| r.unwrap()).collect()
}

fn time_history(p: &Params) -> Vec<TimeSample> {
    TimeHistory::new(p).unwrap().map(|r| r.unwrap()).collect()
}

fn wrap_deg(x: f64) -> f64 {
    (x + 180.0).rem_euclid(360.0) - 180.0
}

#[test]
fn tuned_linear_ring_has_the_closed_form_natural_frequencies() {
    for (n, kc) in [(12usize, 2000.0), (7, 500.0), (2, 3000.0)] {
        let p = params(&[
            ("model", "ring"),
            ("blades", &n.to_string()),
            ("kc", &kc.to_string()),
            ("ft", "0"),
            ("b1", "0"),
        ]);
        let mut got: Vec<f64> = linear_eigenvalues(&topology::build(&p))
            .iter()
            .filter(|l| l.im > 0.0)
            .map(|l| l.im)
            .collect();
        let mut want = ring_natural_frequencies_rad_s(0.2, 1e5, kc, n);
        got.sort_by(f64::total_cmp);
        want.sort_by(f64::total_cmp);
        assert_eq!(got.len(), n, "N = {n}: {got:?}");
        for (g, w) in got.iter().zip(&want) {
            assert!((g / w - 1.0).abs() < 1e-10, "N = {n}: {g} vs {w}");
        }
    }
}

/// Steady amplitudes and phases of every blade of a tuned linear ring against the travelling
/// wave's closed form, for engine orders below, at and above N/2 (aliased).
#[test]
fn engine_order_drives_a_travelling_wave_of_equal_amplitudes() {
    let n = 8usize;
    for eo in [1u64, 3, 4, 11] {
        let p = params(&[
            ("model", "ring"),
            ("blades", &n.to_string()),
            ("eo", &eo.to_string()),
            ("kc", "2000"),
            ("ft", "0"),
            ("b1", "20"),
            ("f_start", "110"),
            ("f_end", "118"),
            ("f_step", "4"),
            ("tol", "1e-7"),
        ]);
        let sigma_deg = 360.0 * eo as f64 / n as f64;
        for pt in steady(&p) {
            let exact = ring_engine_order_amplitude_m(
                (0.2, 1e5, 20.0, 2000.0),
                1.0,
                (eo, n),
                pt.point.f_hz,
            );
            assert!(pt.settled, "eo {eo} at {} Hz did not settle", pt.point.f_hz);
            for j in 0..n {
                let a = pt.point.amp_m[j];
                assert!(
                    (a / exact - 1.0).abs() < 2e-4,
                    "eo {eo} blade {}: {a:e} vs {exact:e}",
                    j + 1
                );
                // Phases are first harmonics summed over one period's samples; the window
                // misses up to one step (ωh ≈ 4°) of the period, which biases each by up to
                // about ωh/2π of a radian (< 1.5°). The exact wave is checked in the time
                // domain below.
                let step =
                    wrap_deg(pt.point.phase_deg[j] - pt.point.phase_deg[0] + sigma_deg * j as f64);
                assert!(
                    step.abs() < 1.5,
                    "eo {eo} blade {}: phase off by {step} deg",
                    j + 1
                );
            }
        }
    }
}

/// After the transient has decayed (e^-25), every blade's state is the travelling wave
/// y_j = A cos(θ − σ(j−1) − φ) exactly, A and φ those of the linear oscillator k + 4kc sin²(σ/2).
#[test]
fn time_history_ends_on_the_travelling_wave() {
    let (n, eo, f) = (9usize, 2u64, 113.0);
    let p = params(&[
        ("model", "ring"),
        ("blades", &n.to_string()),
        ("eo", &eo.to_string()),
        ("kc", "3000"),
        ("ft", "0"),
        ("b1", "20"),
        ("f_start", &f.to_string()),
        ("duration", "0.5"),
        ("decimate", "1000"),
    ]);
    let last = time_history(&p).pop().unwrap();
    let sigma = TAU * eo as f64 / n as f64;
    let k_eff = 1e5 + 4.0 * 3000.0 * (0.5 * sigma).sin().powi(2);
    let w = TAU * f;
    let a = ring_engine_order_amplitude_m((0.2, 1e5, 20.0, 3000.0), 1.0, (eo, n), f);
    let phi = (20.0 * w).atan2(k_eff - 0.2 * w * w);
    for j in 0..n {
        let arg = last.theta_rad - sigma * j as f64 - phi;
        let (y, v) = (a * arg.cos(), -a * w * arg.sin());
        assert!(
            (last.y_m[j] - y).abs() < 1e-5 * a,
            "blade {}: y {:e} vs {y:e}",
            j + 1,
            last.y_m[j]
        );
        assert!(
            (last.v_m_s[j] - v).abs() < 1e-5 * a * w,
            "blade {}: v",
            j + 1
        );
    }
}

#[test]
fn anti_phase_coulomb_ring_meets_the_energy_balance() {
    // σ = π: every gap slides at 2ẏ and each blade is an oscillator with friction 2Ft.
    let (m, k, b, kc, ft): (f64, f64, f64, f64, f64) = (0.2, 1e5, 2.0, 1000.0, 0.2);
    let f_res = ((k + 4.0 * kc) / m).sqrt() / TAU;
    let f = format!("{f_res}");
    let p = params(&[
        ("model", "ring"),
        ("blades", "6"),
        ("eo", "3"),
        ("kc", "1000"),
        ("b1", "2"),
        ("ft", "0.2"),
        ("f_start", &f),
        ("f_end", &f),
        ("tol", "1e-7"),
    ]);
    let pt = &steady(&p)[0];
    let exact = ring_anti_phase_coulomb_peak_m(m, k, b, kc, 1.0, ft);
    for (j, a) in pt.point.amp_m.iter().enumerate() {
        // The friction force's odd harmonics, off resonance, move the peak by ~1e-4.
        assert!(
            (a / exact - 1.0).abs() < 1e-3,
            "blade {}: {a:e} vs {exact:e}",
            j + 1
        );
    }
    for (c, u) in pt.point.arel_m.iter().enumerate() {
        assert!(
            (u / (2.0 * exact) - 1.0).abs() < 1e-3,
            "gap {}: {u:e}",
            c + 1
        );
    }
}

#[test]
fn fully_stuck_jenkins_ring_is_the_linear_ring_with_kc_plus_kt() {
    let (n, eo, kc, kt) = (6usize, 2u64, 1000.0, 3000.0);
    let p = params(&[
        ("model", "ring"),
        ("law", "jenkins"),
        ("blades", &n.to_string()),
        ("eo", &eo.to_string()),
        ("kc", &kc.to_string()),
        ("kt", &kt.to_string()),
        ("ft", "10000"),
        ("b1", "20"),
        ("f_start", "112"),
        ("f_end", "120"),
        ("f_step", "4"),
        ("tol", "1e-7"),
    ]);
    for pt in steady(&p) {
        let exact =
            ring_engine_order_amplitude_m((0.2, 1e5, 20.0, kc + kt), 1.0, (eo, n), pt.point.f_hz);
        for (j, a) in pt.point.amp_m.iter().enumerate() {
            assert!(
                (a / exact - 1.0).abs() < 2e-4,
                "blade {}: {a:e} vs {exact:e}",
                j + 1
            );
        }
    }
}

#[test]
fn jenkins_with_a_slider_that_never_sticks_is_the_frictionless_ring() {
    // kt → 0 makes the contact force kt·(u − w) vanish: the linear ring without friction.
    let p = params(&[
        ("model", "ring"),
        ("law", "jenkins"),
        ("blades", "4"),
        ("eo", "1"),
        ("kt", "1e-9"),
        ("ft", "0.3"),
        ("b1", "20"),
        ("f_start", "112.5"),
        ("f_end", "112.5"),
        ("tol", "1e-7"),
    ]);
    let pt = &steady(&p)[0];
    let exact = ring_engine_order_amplitude_m((0.2, 1e5, 20.0, 0.0), 1.0, (1, 4), 112.5);
    for a in &pt.point.amp_m {
        assert!((a / exact - 1.0).abs() < 2e-4, "{a:e} vs {exact:e}");
    }
}

/// RK4's numerical dissipation bound (docs/PHYSICS.md, Energy audit): N·(ωh)⁶/72 of the stored energy, twice.
fn audit_tolerance_j(p: &Params, omega_max: f64, max_stored_j: f64) -> f64 {
    let steps = p.duration_s / p.dt_s;
    2.0 * steps * (omega_max * p.dt_s).powi(6) / 72.0 * max_stored_j + 1e-12
}

#[test]
fn energy_audit_closes_on_rings_for_every_kind_of_contact() {
    for (coupling, law) in [
        ("shroud", &[("law", "coulomb")][..]),
        ("element", &[("law", "coulomb")][..]),
        ("shroud", &[("law", "tanh"), ("vr", "0.05")][..]),
        ("shroud", &[("law", "jenkins"), ("kt", "5000")][..]),
        ("element", &[("law", "jenkins"), ("kt", "5000")][..]),
    ] {
        let sets = [
            law,
            &[
                ("model", "ring"),
                ("coupling", coupling),
                ("blades", "5"),
                ("eo", "2"),
                ("kc", "500"),
                ("ft", "0.1"),
                ("f_start", "112.5"),
                ("duration", "1"),
                ("decimate", "100"),
            ],
        ]
        .concat();
        let p = params(&sets);
        let s = time_history(&p);
        let last = s.last().unwrap().energy;
        assert!(
            last.friction_j > 1e-5,
            "{coupling} {law:?}: friction dissipated"
        );
        let max_stored = s.iter().map(|x| x.energy.stored_j).fold(0.0, f64::max);
        // The stiffest mode: k + 4kc, and with Jenkins the stuck springs too.
        let kt = if law[0].1 == "jenkins" { 5000.0 } else { 0.0 };
        let w = ((1e5 + 4.0 * (500.0 + kt)) / 0.2f64).sqrt();
        let tol = audit_tolerance_j(&p, w, max_stored);
        assert!(
            last.residual_j().abs() < tol,
            "{coupling} {law:?}: residual {:e} J, tolerance {tol:e} J, input {:e} J",
            last.residual_j(),
            last.input_j
        );
        for w in s.windows(2) {
            assert!(
                w[1].energy.friction_j >= w[0].energy.friction_j - 1e-15,
                "{coupling} {law:?}: friction gave energy back at t = {}",
                w[1].t_s
            );
        }
    }
}

#[test]
fn energy_per_period_balances_in_the_steady_state() {
    // Over one period of the steady state the stored energy returns, so input = dissipation.
    let p = params(&[
        ("model", "ring"),
        ("law", "jenkins"),
        ("blades", "4"),
        ("eo", "1"),
        ("kt", "5000"),
        ("ft", "0.2"),
        ("b1", "20"),
        ("f_start", "112.5"),
        ("duration", "0.8"),
        ("decimate", "1"),
    ]);
    let s = time_history(&p);
    // 0.8 s is 40 decay times 2m/b of the linear blade (friction shortens them further). The
    // last 9 periods of 112.5 Hz are 800 steps exactly (one sample per step).
    let span = (9.0 / 112.5 / p.dt_s).round() as usize;
    assert_eq!(span, 800);
    let (a, b) = (&s[s.len() - 1 - span].energy, &s[s.len() - 1].energy);
    let input = b.input_j - a.input_j;
    let lost = (b.viscous_j - a.viscous_j) + (b.friction_j - a.friction_j);
    let stored = b.stored_j - a.stored_j;
    assert!(input > 0.0);
    // The stored energy returns to within the transient left and the audit's residual.
    assert!(
        (input - lost).abs() < 1e-4 * input,
        "input {input:e} lost {lost:e}"
    );
    assert!(stored.abs() < 1e-4 * input, "stored changed by {stored:e}");
}

#[test]
fn mistuning_zero_is_the_tuned_ring_and_the_seed_fixes_the_draw() {
    let tuned = topology::build(&params(&[("model", "ring"), ("blades", "10")]));
    let zero = topology::build(&params(&[
        ("model", "ring"),
        ("blades", "10"),
        ("mistuning", "0"),
        ("seed", "99"),
    ]));
    let listed = topology::build(&params(&[
        ("model", "ring"),
        ("blades", "10"),
        ("deltas", "0,0,0,0,0,0,0,0,0,0"),
    ]));
    assert_eq!(tuned, zero);
    assert_eq!(tuned, listed);
    assert!(tuned.bodies.iter().all(|b| b.stiffness_n_m == 1e5));
    let draw = |seed: &str| {
        topology::build(&params(&[
            ("model", "ring"),
            ("blades", "400"),
            ("mistuning", "0.02"),
            ("seed", seed),
        ]))
    };
    let (a, b, c) = (draw("5"), draw("5"), draw("6"));
    assert_eq!(a, b, "the same seed, the same ring");
    assert_ne!(a, c, "another seed, another ring");
    // The deviations have the requested spread: std 0.02 within its sampling error (3.5%).
    let d: Vec<f64> = a
        .bodies
        .iter()
        .map(|x| x.stiffness_n_m / 1e5 - 1.0)
        .collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let std = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / d.len() as f64).sqrt();
    assert!(mean.abs() < 0.003, "{mean}");
    assert!((std / 0.02 - 1.0).abs() < 0.15, "{std}");
    // An explicit list is taken as it is.
    let listed = topology::build(&params(&[
        ("model", "ring"),
        ("blades", "3"),
        ("deltas", "[0.01, -0.02, 0.03]"),
    ]));
    let k: Vec<f64> = listed.bodies.iter().map(|x| x.stiffness_n_m).collect();
    assert_eq!(k, vec![1e5 * 1.01, 1e5 * 0.98, 1e5 * 1.03]);
}

#[test]
fn blade_counts_set_the_ring_and_ratio_reads_eo_over_blades() {
    let p = params(&[("model", "ring"), ("ls", "3"), ("lr", "8")]);
    let s = topology::build(&p);
    assert_eq!(s.dof(), 8);
    assert_eq!(s.contacts.len(), 8);
    for (j, f) in s.forcing.iter().enumerate() {
        assert_eq!(f.delay_turns, (3 * j % 8) as f64 / 8.0);
    }
    assert_eq!(p.get("ratio").as_deref(), Some("0.375"));
    let mut q = params(&[("model", "ring"), ("blades", "24")]);
    q.set("ratio", "0.25").unwrap();
    assert_eq!((q.eo, q.get("ratio").as_deref()), (6, Some("0.25")));
    let err = q.set("ratio", "0.3").unwrap_err().to_string();
    assert!(
        err.contains("ratio") && err.contains("0.3") && err.contains("24"),
        "{err}"
    );
    assert_eq!(q.eo, 6, "a refused ratio changes nothing");
    let e = params(&[("model", "ring"), ("coupling", "element"), ("blades", "5")]);
    let s = topology::build(&e);
    assert_eq!((s.dof(), s.contacts.len()), (10, 10));
    // Gap 5 wraps round: blade 5 and blade 1 both touch element 5 (body 9).
    assert_eq!((s.contacts[8].a, s.contacts[8].b), (4, 9));
    assert_eq!((s.contacts[9].a, s.contacts[9].b), (0, 9));
}

/// The integrator on run-time vectors integrates the couples as on fixed-size arrays.
#[test]
fn vector_storage_agrees_with_the_fixed_size_one_on_the_couples() {
    for sets in [
        &[("model", "direct"), ("law", "coulomb")][..],
        &[("model", "element"), ("law", "coulomb"), ("ft2", "0.2")][..],
        &[("model", "direct"), ("law", "tanh"), ("vr", "0.05")][..],
        &[("model", "direct"), ("law", "jenkins"), ("kt", "2000")][..],
        &[("model", "element"), ("law", "jenkins"), ("kt", "2000")][..],
    ] {
        let p = params(sets);
        let sys = topology::build(&p);
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: TAU * 112.5,
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        let mut wide = Integrator::<Any>::new(&sys, p.dt_s, chirp);
        let (y, e) = if sys.dof() == 2 {
            let mut f = Integrator::<Pair>::new(&sys, p.dt_s, chirp);
            for _ in 0..20_000 {
                f.step();
            }
            (f.state().y.to_vec(), f.energy().unwrap())
        } else {
            let mut f = Integrator::<Star>::new(&sys, p.dt_s, chirp);
            for _ in 0..20_000 {
                f.step();
            }
            (f.state().y.to_vec(), f.energy().unwrap())
        };
        for _ in 0..20_000 {
            wide.step();
        }
        // One implementation on two storages: the same arithmetic in the same order, so the
        // same bits.
        assert_eq!(y, wide.state().y, "{sets:?}");
        let we = wide.energy().unwrap();
        assert_eq!(we, e, "{sets:?}");
        assert!(e.friction_j > 0.0, "{sets:?}: friction dissipates");
    }
}

/// start = steady on a ring and on a Jenkins couple: the sweep begins on the harmonic
/// balance's periodic solution at f_start (the blades' amplitudes from its first periods on,
/// the Jenkins springs holding their forces), where a sweep from rest starts near zero.
#[test]
fn a_ring_and_a_jenkins_couple_sweep_can_start_on_the_steady_state() {
    use blade_couple::sim::Sweep;
    use blade_couple::sim::hb::{Hb, HbSettings};
    let ring = [
        ("model", "ring"),
        ("blades", "6"),
        ("eo", "2"),
        ("kc", "300"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("ft", "0.3"),
    ];
    let shroud_coulomb = [
        ("model", "ring"),
        ("blades", "5"),
        ("eo", "2"),
        ("kc", "300"),
        ("law", "coulomb"),
        ("ft", "0.3"),
    ];
    let couple = [
        ("law", "jenkins"),
        ("kt", "2000"),
        ("ft", "0.3"),
        ("ratio", "0.7"),
    ];
    let element = [
        ("model", "element"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("ft", "0.3"),
        ("ratio", "0.8"),
    ];
    for (sets, f0) in [
        (&ring[..], 112.9),
        (&shroud_coulomb[..], 113.3),
        (&couple[..], 112.3),
        (&element[..], 111.9),
    ] {
        let mut p = params(sets);
        for (k, v) in [
            ("f_start", f0.to_string()),
            ("f_end", (f0 + 1.0).to_string()),
        ] {
            p.set(k, &v).unwrap();
        }
        let mut q = p.clone();
        q.f_end_hz = q.f_start_hz;
        let hb = Hb::new(&q, HbSettings::default())
            .unwrap()
            .next()
            .unwrap()
            .unwrap();
        let blades = if p.model == blade_couple::model::Model::Ring {
            p.ring_blades() as usize
        } else {
            2
        };
        let want = hb.point.amp_m[..blades]
            .iter()
            .fold(0.0f64, |a, &x| a.max(x));
        let amax = |pt: &blade_couple::sim::PeriodPoint| {
            pt.amp_m[..blades].iter().fold(0.0f64, |a, &x| a.max(x))
        };
        p.set("start", "steady").unwrap();
        let first: Vec<f64> = Sweep::new(&p)
            .unwrap()
            .take(10)
            .map(|r| amax(&r.unwrap()))
            .collect();
        for a in &first {
            assert!((a - want).abs() < 1e-3 * want, "{sets:?}: {a} vs HB {want}");
        }
        p.set("start", "rest").unwrap();
        let rest = amax(&Sweep::new(&p).unwrap().next().unwrap().unwrap());
        assert!(rest < 0.2 * want, "{sets:?}: from rest {rest} vs {want}");
    }
}

fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

#[test]
fn cli_refuses_bad_ring_input_with_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.csv");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--set", "model=ring", "--set", "blades=1"],
            &["blades", "`1`", "2 to 1000"],
        ),
        (
            &["--set", "model=ring", "--set", "blades=1001"],
            &["blades", "1001"],
        ),
        (
            &["--set", "model=ring", "--set", "ratio=0.3"],
            &["ratio", "0.3", "24"],
        ),
        (&["--set", "model=ring", "--set", "eo=-1"], &["eo", "-1"]),
        (
            &["--set", "model=ring", "--set", "coupling=glue"],
            &["coupling", "glue", "shroud"],
        ),
        (
            &["--set", "model=ring", "--set", "deltas=0.1,0.2"],
            &["deltas", "24 values"],
        ),
        (
            &["--set", "model=ring", "--set", "mistuning=0.5"],
            &["mistuning", "0.5"],
        ),
        (
            &["--set", "model=ring", "--set", "ls=3", "--set", "lr=1"],
            &["lr", "2 to 1000"],
        ),
        (&["--set", "law=jenkins", "--set", "kt=0"], &["kt", "> 0"]),
        (
            &["--set", "model=ring", "--set", "reduction=half"],
            &["reduction", "cyclic", "full"],
        ),
    ];
    for (args, words) in cases {
        let o = bin()
            .arg("run")
            .args(*args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        for w in *words {
            assert!(err.contains(w), "{args:?}: `{w}` not in {err}");
        }
        assert!(!out.exists(), "{args:?} wrote the output");
    }
}

#[test]
fn cli_writes_the_ring_columns_with_the_largest_blade() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ring.csv");
    let o = bin()
        .args([
            "run",
            "--set",
            "model=ring",
            "--set",
            "blades=5",
            "--set",
            "mistuning=0.03",
        ])
        .args([
            "--set",
            "f_start=111",
            "--set",
            "f_end=111.5",
            "--set",
            "accel=5",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "f_hz,amax_m,blade_max,a1_m,a2_m,a3_m,a4_m,a5_m,arel_max_m"
    );
    let mut rows = 0;
    for line in lines {
        let x: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
        let a = &x[3..8];
        let top = a.iter().copied().fold(0.0, f64::max);
        assert_eq!(x[1], top, "{line}");
        assert_eq!(a[x[2] as usize - 1], top, "{line}");
        rows += 1;
    }
    assert!(rows > 10, "{rows} periods");
}

/// The explorer runs a ring without panicking and shows its wheel (tests/tui_ring_frames.rs
/// has the frames).
#[test]
fn explorer_runs_a_ring_and_says_what_it_shows() {
    use blade_couple::preset::Preset;
    use blade_couple::tui::{app::App, display::DisplayOptions, draw::draw, driver::SyncDriver};
    let preset = Preset::load("ring-eo", &[]).unwrap();
    let mut app = App::new(
        DisplayOptions::default(),
        preset,
        Preset::all_embedded().unwrap(),
    );
    SyncDriver::new().run_for(&mut app, 0.5);
    let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(160, 40)).unwrap();
    t.draw(|f| draw(f, &app)).unwrap();
    let screen = t.backend().to_string();
    for k in [
        "ring N 24 shroud",
        "eo 0: 0 ND standing",
        "wheel: y now",
        "amax",
    ] {
        assert!(screen.contains(k), "{k} missing:\n{screen}");
    }
}

/// Rigid Coulomb shrouds lock a ring at rest as a whole while some admissible set of contact
/// forces holds every blade: blade j needs g_j − g_{j−1} = F_j, so g_j = q + S_j with the
/// partial sums S_j of the forces and any circulation q; the best q leaves half the range of
/// S_j. Above the largest such force over the period the ring never moves (it responds to no
/// engine order ≠ 0); a little below it slips.
#[test]
fn rigid_shroud_ring_locks_exactly_while_its_forces_allow() {
    let (n, eo) = (6usize, 1u64);
    let sigma = TAU * eo as f64 / n as f64;
    let threshold = (0..3600)
        .map(|i| {
            let theta = TAU * i as f64 / 3600.0;
            let mut s = 0.0;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for j in 0..n {
                s += (theta - sigma * j as f64).cos();
                lo = lo.min(s);
                hi = hi.max(s);
            }
            0.5 * (hi - lo)
        })
        .fold(0.0, f64::max);
    let max_y = |ft: f64| {
        let p = params(&[
            ("model", "ring"),
            ("blades", &n.to_string()),
            ("eo", &eo.to_string()),
            ("law", "coulomb"),
            ("ft", &ft.to_string()),
            ("f_start", "112.5"),
            ("duration", "0.2"),
            ("decimate", "7"),
        ]);
        time_history(&p)
            .iter()
            .flat_map(|s| s.y_m.clone())
            .fold(0.0f64, |a, y| a.max(y.abs()))
    };
    assert!(max_y(1.01 * threshold) < 1e-12, "locked ring moved");
    // 3 % of excess force moves the blades by a few 1e-8 m (0.03 N over k = 1e5 N/m).
    let slipping = max_y(0.97 * threshold);
    assert!(slipping > 1e-8, "the ring should slip: {slipping:e}");
}

/// Jenkins is available for the couple: with a slider that never slips the direct couple is two
/// blades joined by a spring kt, whose in-phase part (y1 + y2)/2 answers F0(1 + e^{−iφ})/2 on
/// k and anti-phase part (y1 − y2)/2 answers F0(1 − e^{−iφ})/2 on k + 2kt.
#[test]
fn stuck_jenkins_couple_is_two_blades_joined_by_kt() {
    use nalgebra::Complex;
    let (m, k, b, kt, ratio, f) = (0.2, 1e5, 20.0, 4000.0, 0.3, 113.0);
    let p = params(&[
        ("model", "direct"),
        ("law", "jenkins"),
        ("kt", &kt.to_string()),
        ("ft", "10000"),
        ("ratio", &ratio.to_string()),
        ("b1", "20"),
        ("b2", "20"),
        ("f_start", &f.to_string()),
        ("f_end", &f.to_string()),
        ("tol", "1e-7"),
    ]);
    let pt = &steady(&p)[0];
    let w = TAU * f;
    let delay = Complex::from_polar(1.0, -TAU * ratio);
    let one = Complex::new(1.0, 0.0);
    let response = |stiff: f64| one / Complex::new(stiff - m * w * w, b * w);
    let ys = (one + delay) * 0.5 * response(k);
    let ya = (one - delay) * 0.5 * response(k + 2.0 * kt);
    for (a, exact) in [
        (pt.point.amp_m[0], (ys + ya).norm()),
        (pt.point.amp_m[1], (ys - ya).norm()),
    ] {
        assert!((a / exact - 1.0).abs() < 2e-4, "{a:e} vs {exact:e}");
    }
    assert!((pt.point.arel_m[0] / (2.0 * ya.norm()) - 1.0).abs() < 2e-4);
}

/// A mistuned linear ring against the complex solve (K − ω²M + iωD) Y = F of its own matrices:
/// blade by blade, amplitude |Y_j|.
#[test]
fn mistuned_linear_ring_matches_the_complex_linear_solve() {
    use nalgebra::{Complex, DMatrix, DVector};
    let p = params(&[
        ("model", "ring"),
        ("blades", "7"),
        ("eo", "2"),
        ("kc", "1500"),
        ("ft", "0"),
        ("b1", "20"),
        ("mistuning", "0.03"),
        ("seed", "11"),
        ("f_start", "110"),
        ("f_end", "116"),
        ("f_step", "3"),
        ("tol", "1e-7"),
    ]);
    let sys = topology::build(&p);
    let (m, d, k) = sys.linear_matrices();
    let n = sys.dof();
    let spread = sys
        .bodies
        .iter()
        .map(|b| b.stiffness_n_m)
        .fold(0.0, f64::max)
        - sys
            .bodies
            .iter()
            .map(|b| b.stiffness_n_m)
            .fold(f64::INFINITY, f64::min);
    assert!(spread > 1e3, "the blades are mistuned: spread {spread} N/m");
    for pt in steady(&p) {
        let w = TAU * pt.point.f_hz;
        let a = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(k[(i, j)] - w * w * m[(i, j)], w * d[(i, j)])
        });
        let f = DVector::from_fn(n, |i, _| {
            let fc = sys.forcing.iter().find(|x| x.body == i).unwrap();
            let (c, s) = fc.cos_sin_delay();
            // F0 cos(θ − φ) is the real part of F0 e^{−iφ} e^{iθ}.
            Complex::new(fc.amplitude_n * c, -fc.amplitude_n * s)
        });
        let y = a.lu().solve(&f).unwrap();
        for j in 0..n {
            let exact = y[j].norm();
            let got = pt.point.amp_m[j];
            assert!(
                (got / exact - 1.0).abs() < 2e-4,
                "blade {} at {} Hz: {got:e} vs {exact:e}",
                j + 1,
                pt.point.f_hz
            );
        }
    }
}

#[test]
fn ring_ratio_is_read_against_the_blade_count_given_with_it() {
    use blade_couple::preset::Preset;
    let sets = |v: &[(&str, &str)]| -> Vec<(String, String)> {
        v.iter()
            .map(|(k, x)| (k.to_string(), x.to_string()))
            .collect()
    };
    // ratio·blades is whole only for the blade count given after it: 0.3 x 10 = 3.
    let p = Preset::from_sets(&sets(&[
        ("ratio", "0.3"),
        ("blades", "10"),
        ("model", "ring"),
    ]))
    .unwrap();
    assert_eq!((p.base.eo, p.base.blades), (3, 10));
}

#[test]
fn cyclic_reduction_is_the_closed_form_for_a_linear_ring_and_the_stepped_sine_with_friction() {
    // One blade's harmonic balance with its neighbours' harmonics rotated by the inter-blade
    // phase: for Ft = 0 exactly F0/|k + 4 kc sin²(σ/2) − mω² + iωb|; with a smooth friction law
    // the travelling wave of the whole ring's stepped sine (the event-driven integrator on all
    // 24 blades), blade amplitudes and gap displacement.
    use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};
    let at = |p: &Params, f: f64, h: usize, n: usize| -> HbPoint {
        let mut q = p.clone();
        q.set("f_start", &f.to_string()).unwrap();
        q.set("f_end", &f.to_string()).unwrap();
        let settings = HbSettings {
            harmonics: h,
            samples: n,
            stability: false,
        };
        Hb::new(&q, settings).unwrap().next().unwrap().unwrap()
    };
    for eo in ["1", "3", "12"] {
        let p = params(&[
            ("model", "ring"),
            ("blades", "24"),
            ("eo", eo),
            ("kc", "500"),
            ("ft", "0"),
        ]);
        for f in [111.0, 112.6, 113.4, 115.0] {
            let s = at(&p, f, 7, 256);
            let c = &s.coefficients;
            let first = c[0].hypot(c[1]);
            assert!(
                c[2..].iter().all(|v| v.abs() < 1e-12 * first),
                "linear: one harmonic"
            );
            let want = ring_engine_order_amplitude_m(
                (
                    p.mass_kg[0],
                    p.stiffness_n_m[0],
                    p.damping_ns_m[0],
                    p.kc_n_m,
                ),
                p.f0_n,
                (p.engine_order(), 24),
                f,
            );
            assert!(
                (first - want).abs() < 1e-12 * want,
                "eo {eo} at {f} Hz: |Y1| {first} vs {want}"
            );
            // max |y| from the samples, refined between them.
            assert!((s.point.amp_m[0] - want).abs() < 1e-6 * want);
        }
    }
    for (law, f) in [("tanh", "112.6"), ("atan", "113.0")] {
        let sets = [
            ("model", "ring"),
            ("blades", "24"),
            ("eo", "3"),
            ("kc", "500"),
            ("law", law),
            ("vr", "0.05"),
            ("ft", "0.3"),
            ("f_start", f),
            ("f_end", f),
            ("tol", "1e-6"),
        ];
        let p = params(&sets);
        let s = at(&p, f.parse().unwrap(), 7, 1024);
        let (blade, gap_hb) = (s.point.amp_m[0], s.point.arel_m[0]);
        let st = &steady(&p)[0];
        assert!(st.settled, "{law}: the stepped sine did not settle");
        for (j, &a) in st.point.amp_m.iter().enumerate() {
            assert!(
                (a - blade).abs() < 1e-3 * a,
                "{law} blade {}: stepped {a:e}, cyclic HB {blade:e}",
                j + 1
            );
        }
        let gap = st.point.arel_m.iter().copied().fold(0.0, f64::max);
        assert!(
            (gap - gap_hb).abs() < 1e-3 * gap,
            "{law} gap: {gap:e} vs {gap_hb:e}"
        );
    }
}
