//! Physics checked against independent truth: closed forms, symmetry, the stick threshold and
//! energy balance.

use std::f64::consts::TAU;

use blade_couple::model::{Law, Model, Params};
use blade_couple::sim::run::{RunOutput, StudyKind, run};
use blade_couple::sim::{ContactState, Steady, Sweep, TimeHistory, TimeSample};

fn params(sets: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in sets {
        p.set(k, v).unwrap();
    }
    p.validate().unwrap();
    p
}

use blade_couple::model::samples::{
    anti_phase_coulomb_peak_m, linear_amplitude_m as linear_amplitude, linear_peak_hz,
    linear_phase_deg, lock_threshold_n,
};

fn wrap_deg(x: f64) -> f64 {
    (x + 180.0).rem_euclid(360.0) - 180.0
}

fn steady(p: &Params) -> Vec<blade_couple::sim::SteadyPoint> {
    Steady::new(p).unwrap().map(|r| r.unwrap()).collect()
}

#[test]
fn frictionless_steady_state_matches_the_linear_oscillator() {
    for model in ["direct", "element"] {
        // Mistuned blades, so that each has its own resonance.
        let base = [
            ("model", model),
            ("ft", "0"),
            ("ratio", "0.7"),
            ("m2", "0.21"),
            ("tol", "1e-5"),
        ];
        let mut worst: f64 = 0.0;
        let wide = params(
            &[
                base.as_slice(),
                &[("f_start", "111.6"), ("f_end", "113.4"), ("f_step", "0.3")],
            ]
            .concat(),
        );
        let fine = params(
            &[
                base.as_slice(),
                &[
                    ("f_start", "112.40"),
                    ("f_end", "112.70"),
                    ("f_step", "0.01"),
                ],
            ]
            .concat(),
        );
        for p in [&wide, &fine] {
            for s in steady(p) {
                assert!(s.settled, "{model}: not settled at {} Hz", s.point.f_hz);
                for i in 0..2 {
                    let exact = linear_amplitude(
                        p.mass_kg[i],
                        p.stiffness_n_m[i],
                        p.damping_ns_m[i],
                        p.f0_n,
                        s.point.f_hz,
                    );
                    let got = s.point.amp_m[i];
                    let err = (got - exact).abs() / exact;
                    worst = worst.max(err);
                    assert!(
                        err < 0.005,
                        "{model}: a{} at {} Hz: {got:e} vs closed form {exact:e} ({:.3} %)",
                        i + 1,
                        s.point.f_hz,
                        100.0 * err
                    );
                }
                // Phases: y1 against F1; y2 against F1 is its own lag minus the delay φ.
                let ph1 = linear_phase_deg(
                    p.mass_kg[0],
                    p.stiffness_n_m[0],
                    p.damping_ns_m[0],
                    s.point.f_hz,
                );
                assert!(
                    wrap_deg(s.point.phase_deg[0] - ph1).abs() < 1.0,
                    "{model}: phase1 {} vs {ph1}",
                    s.point.phase_deg[0]
                );
                let ph2 = linear_phase_deg(
                    p.mass_kg[1],
                    p.stiffness_n_m[1],
                    p.damping_ns_m[1],
                    s.point.f_hz,
                ) - 360.0 * 0.7;
                assert!(
                    wrap_deg(s.point.phase_deg[1] - ph2).abs() < 1.0,
                    "{model}: phase2 {} vs {ph2}",
                    s.point.phase_deg[1]
                );
                if model == "element" {
                    assert_eq!(
                        s.point.amp_m[2], 0.0,
                        "a frictionless element is never moved"
                    );
                }
            }
        }
        eprintln!(
            "{model}: worst amplitude error against the closed form {:.4} %",
            100.0 * worst
        );
        // Peak frequency of blade 1: closed form ω_p² = k/m − b²/(2m²).
        let (m, k, b) = (fine.mass_kg[0], fine.stiffness_n_m[0], fine.damping_ns_m[0]);
        let f_peak = linear_peak_hz(m, k, b);
        let pts = steady(&fine);
        let best = pts
            .iter()
            .max_by(|a, b| a.point.amp_m[0].total_cmp(&b.point.amp_m[0]))
            .unwrap();
        assert!(
            (best.point.f_hz - f_peak).abs() < 0.01,
            "{model}: peak at {} Hz, closed form {f_peak} Hz",
            best.point.f_hz
        );
    }
}

fn time_history(p: &Params) -> Vec<TimeSample> {
    TimeHistory::new(p).unwrap().map(|r| r.unwrap()).collect()
}

fn all_laws() -> Vec<Vec<(&'static str, &'static str)>> {
    vec![
        vec![("law", "coulomb")],
        vec![("law", "sign")],
        vec![("law", "modified"), ("vr", "0.1")],
        vec![("law", "modified"), ("vr", "0")],
        vec![("law", "atan"), ("vr", "0.1")],
        vec![("law", "tanh"), ("vr", "0.1")],
    ]
}

#[test]
fn in_phase_identical_blades_have_no_relative_motion() {
    for model in ["direct", "element"] {
        for law in all_laws() {
            let sets = [
                law.as_slice(),
                &[
                    ("model", model),
                    ("ratio", "1"),
                    ("ft", "0.3"),
                    ("f_start", "112.3"),
                    ("f_end", "112.8"),
                    ("accel", "1.0"),
                    ("decimate", "1"),
                ],
            ]
            .concat();
            let p = params(&sets);
            let mut peak: f64 = 0.0;
            for r in Sweep::new(&p).unwrap() {
                let pt = r.unwrap();
                peak = peak.max(pt.amp_m[0]);
                if model == "direct" {
                    assert_eq!(
                        pt.arel_m[0], 0.0,
                        "{law:?}: relative displacement at {} Hz",
                        pt.f_hz
                    );
                }
                assert_eq!(
                    pt.amp_m[0], pt.amp_m[1],
                    "{model} {law:?}: a1 != a2 at {} Hz",
                    pt.f_hz
                );
            }
            assert!(
                peak > 1e-3,
                "{model} {law:?}: the blades did resonate ({peak:e} m)"
            );
        }
    }
}

/// Direct contact, identical blades, ls/lr = 0.5: F2 = −F1, so while stuck the pair does not
/// move and the contact carries λ = F1 = F0 cos θ. It stays stuck exactly while F0 ≤ Ft.
fn stick_case(f0: &str, law: &[(&'static str, &'static str)]) -> Vec<TimeSample> {
    let sets = [
        law,
        &[
            ("ratio", "0.5"),
            ("ft", "0.3"),
            ("f0", f0),
            ("f_start", "112.5"),
            ("duration", "0.3"),
            ("decimate", "1"),
        ],
    ]
    .concat();
    time_history(&params(&sets))
}

#[test]
fn contact_stays_stuck_below_ft_and_breaks_free_above() {
    for f0 in ["0.1", "0.29"] {
        let s = stick_case(f0, &[("law", "coulomb")]);
        let f0: f64 = f0.parse().unwrap();
        for x in &s {
            assert_eq!(x.vrel_m_s[0], 0.0, "stuck contact slipped at t = {}", x.t_s);
            assert!(
                x.g_n[0].abs() <= 0.3 + 1e-12,
                "force {} beyond Ft",
                x.g_n[0]
            );
            assert!(
                (x.g_n[0] - f0 * x.theta_rad.cos()).abs() < 1e-9,
                "constraint force {} vs F0 cos θ",
                x.g_n[0]
            );
            assert!(x.y_m[0].abs() < 1e-15 && x.y_m[1].abs() < 1e-15);
        }
    }
    // Just above the threshold the contact slips a little near each force peak; well above,
    // it slips most of the time.
    for (f0, vmin) in [("0.31", 1e-6), ("0.6", 1e-2)] {
        let s = stick_case(f0, &[("law", "coulomb")]);
        let vmax = s.iter().map(|x| x.vrel_m_s[0].abs()).fold(0.0, f64::max);
        assert!(
            vmax > vmin,
            "F0 = {f0} > Ft must break the contact free, max |v| = {vmax:e}"
        );
        for x in &s {
            assert!(
                x.g_n[0].abs() <= 0.3 * (1.0 + 1e-9),
                "friction force {} beyond Ft",
                x.g_n[0]
            );
        }
    }
    // The plain sign law cannot hold a contact still: it chatters around v = 0.
    let s = stick_case("0.1", &[("law", "sign")]);
    let vmax = s.iter().map(|x| x.vrel_m_s[0].abs()).fold(0.0, f64::max);
    assert!(vmax > 0.0, "sign law shows chatter");
}

#[test]
fn element_contacts_stick_and_slip_independently() {
    // Contact 1 holds firmly, contact 2 barely grips: blade 1 carries the element, blade 2 slides.
    let p = params(&[
        ("model", "element"),
        ("ft1", "10"),
        ("ft2", "0.02"),
        ("ratio", "0.8"),
        ("f_start", "112.5"),
        ("duration", "0.3"),
        ("decimate", "1"),
    ]);
    let mut it = TimeHistory::new(&p).unwrap();
    let mut slid = 0.0f64;
    for s in it.by_ref() {
        let s = s.unwrap();
        assert_eq!(s.vrel_m_s[0], 0.0, "contact 1 slipped at t = {}", s.t_s);
        slid = slid.max(s.vrel_m_s[1].abs());
    }
    assert!(slid > 1e-3, "contact 2 slides: max |v2 - v3| = {slid:e}");
    assert_eq!(it.modes()[0], ContactState::Stick);
}

/// RK4's own numerical dissipation of an oscillator: |R(iωh)|² = 1 − (ωh)⁶/72 + …, so over N
/// steps the state loses about N·(ωh)⁶/72 of its stored energy, which no power integral sees.
/// That is the audit's documented tolerance (×2, plus rounding).
fn audit_tolerance_j(p: &Params, steps: f64, max_stored_j: f64) -> f64 {
    let w = (p.stiffness_n_m[0] / p.mass_kg[0])
        .sqrt()
        .max((p.stiffness_n_m[1] / p.mass_kg[1]).sqrt());
    2.0 * steps * (w * p.dt_s).powi(6) / 72.0 * max_stored_j + 1e-12
}

#[test]
fn energy_audit_closes_for_both_models_and_every_law() {
    let mut report = Vec::new();
    // The 2-D contact too: pressing and lifting off (the stored energy holds its normal
    // spring's potential and the preload's work), and with a small preload opening often.
    let contact2d = [
        vec![("law", "contact2d"), ("alpha", "30")],
        vec![("law", "contact2d"), ("alpha", "40"), ("n0", "0.2")],
    ];
    for model in ["direct", "element"] {
        for law in all_laws().into_iter().chain(contact2d.iter().cloned()) {
            let sets = [
                law.as_slice(),
                &[
                    ("model", model),
                    ("ratio", "0.7"),
                    ("ft", "0.3"),
                    ("f_start", "112.5"),
                    ("duration", "2"),
                    ("decimate", "50"),
                ],
            ]
            .concat();
            let p = params(&sets);
            let s = time_history(&p);
            let last = s.last().unwrap().energy;
            let max_stored = s.iter().map(|x| x.energy.stored_j).fold(0.0, f64::max);
            assert!(last.input_j > 1e-4, "{model} {law:?}: the force did work");
            assert!(
                last.friction_j > 0.0,
                "{model} {law:?}: friction dissipated"
            );
            let tol = audit_tolerance_j(&p, p.duration_s / p.dt_s, max_stored);
            report.push(format!(
                "{model} {law:?}: residual {:.3e} J, tolerance {tol:.3e} J, input {:.3e} J",
                last.residual_j(),
                last.input_j
            ));
            assert!(last.residual_j().abs() < tol, "{}", report.last().unwrap());
            for w in s.windows(2) {
                assert!(
                    w[1].energy.friction_j >= w[0].energy.friction_j - 1e-15,
                    "{model} {law:?}: friction gave energy back at t = {}",
                    w[1].t_s
                );
            }
        }
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn energy_audit_residual_is_rk4_dissipation_and_converges() {
    // Halving dt divides RK4's numerical dissipation over a fixed time by 2⁵ = 32.
    let residual = |dt: &str| {
        let p = params(&[
            ("ratio", "0.7"),
            ("ft", "0.3"),
            ("f_start", "112.5"),
            ("duration", "1"),
            ("dt", dt),
            ("decimate", "1000"),
        ]);
        time_history(&p).last().unwrap().energy.residual_j()
    };
    let (r1, r2) = (residual("1e-4"), residual("5e-5"));
    assert!(
        r1 > 0.0 && r2 > 0.0,
        "RK4 loses energy, never gains: {r1:e}, {r2:e}"
    );
    assert!(
        r1 / r2 > 16.0 && r1 / r2 < 64.0,
        "residual ratio {} for dt halved",
        r1 / r2
    );
}

#[test]
fn sweep_phase_is_the_integral_of_omega() {
    // θ(T) = ω_s T + accel T²/2 counts the periods; with cos(ω(t)·t) there would be nearly twice
    // as many, and each period would be short of 1/f.
    let p = params(&[
        ("ft", "0"),
        ("f_start", "100"),
        ("f_end", "110"),
        ("accel", "20"),
    ]);
    let pts: Vec<_> = Sweep::new(&p).unwrap().map(|r| r.unwrap()).collect();
    let (ws, we) = (TAU * 100.0, TAU * 110.0);
    let t_end = (we - ws) / 20.0;
    let periods = (ws * t_end + 10.0 * t_end * t_end) / TAU;
    assert!(
        (pts.len() as f64 - periods.floor()).abs() <= 1.0,
        "{} periods, expected {periods}",
        pts.len()
    );
    for w in pts.windows(2) {
        let f_from_period = 1.0 / (w[1].t_s - w[0].t_s);
        let f_mid = 0.5 * (w[0].f_hz + w[1].f_hz);
        assert!(
            (f_from_period - f_mid).abs() < 0.02 * f_mid / 89.0 + 1.2,
            "period length {} Hz vs f {}",
            f_from_period,
            f_mid
        );
    }
    assert!(
        (pts.first().unwrap().f_hz - 100.0).abs() < 0.1
            && (pts.last().unwrap().f_hz - 110.0).abs() < 0.1
    );
}

#[test]
fn sweep_down_visits_frequencies_downwards() {
    let p = params(&[
        ("direction", "down"),
        ("f_start", "113"),
        ("f_end", "112"),
        ("accel", "2"),
    ]);
    let f: Vec<f64> = Sweep::new(&p).unwrap().map(|r| r.unwrap().f_hz).collect();
    assert!(f.windows(2).all(|w| w[1] < w[0]));
    assert!((f[0] - 113.0).abs() < 0.05 && (f.last().unwrap() - 112.0).abs() < 0.05);
}

#[test]
fn blade_counts_and_rpm_give_the_same_delay_as_the_ratio() {
    let by_counts = params(&[("ls", "56"), ("lr", "80")]);
    assert_eq!(by_counts.blade_ratio(), 0.7);
    // n = 120.6 rpm·... : f = n ls / 60.
    let at_speed = params(&[
        ("ls", "56"),
        ("lr", "80"),
        ("rpm", "120.5"),
        ("duration", "0.05"),
    ]);
    assert!((at_speed.frequency_range_hz().0 - 120.5 * 56.0 / 60.0).abs() < 1e-12);
    let a = run(
        &params(&[
            ("ratio", "0.7"),
            ("f_start", "112.4667"),
            ("duration", "0.05"),
        ]),
        StudyKind::Time,
    )
    .unwrap();
    let b = run(
        &params(&[
            ("ls", "56"),
            ("lr", "80"),
            ("f_start", "112.4667"),
            ("duration", "0.05"),
        ]),
        StudyKind::Time,
    )
    .unwrap();
    let (RunOutput::Time(a), RunOutput::Time(b)) = (a, b) else {
        panic!()
    };
    assert_eq!(a, b);
}

#[test]
fn the_model_enum_and_law_cycle_round_trip() {
    // The cycle visits every law once, Jenkins included, and comes back.
    let mut l = Law::Coulomb;
    let mut seen = Vec::new();
    for _ in 0..Law::WORDS.len() {
        seen.push(l.name());
        l = l.next();
    }
    assert_eq!(l, Law::Coulomb);
    assert_eq!(seen, Law::WORDS);
    assert_eq!(params(&[("model", "element")]).model, Model::Element);
}

#[test]
fn anti_phase_direct_contact_peaks_at_the_coulomb_energy_balance() {
    // ls/lr = 1/2: the blades move as ±y and each is an oscillator with Coulomb friction Ft.
    let (m, k, b, f0, ft): (f64, f64, f64, f64, f64) = (0.2, 1e5, 0.1, 1.0, 0.3);
    let f_res = (k / m).sqrt() / TAU;
    let f = format!("{f_res}");
    let p = params(&[
        ("ratio", "0.5"),
        ("ft", "0.3"),
        ("f_start", &f),
        ("f_end", &f),
        ("tol", "1e-7"),
    ]);
    let pt = &steady(&p)[0];
    let exact = anti_phase_coulomb_peak_m(m, k, b, f0, ft);
    // The friction force's odd harmonics (4Ft/πn at nω, far off resonance) add ~2e-5 relative.
    for a in [pt.point.amp_m[0], pt.point.amp_m[1]] {
        assert!((a / exact - 1.0).abs() < 1e-4, "{a:e} vs {exact:e}");
    }
    assert!((pt.point.arel_m[0] / (2.0 * exact) - 1.0).abs() < 1e-4);
}

#[test]
fn a_contact_above_the_lock_threshold_is_the_glued_linear_pair() {
    // ls/lr = 0.9: the contact must carry F0 |sin(0.9 π)| = 0.31 N, less than Ft = 0.4 N.
    let (m, k, b, f0, ratio) = (0.2, 1e5, 0.1, 1.0, 0.9);
    assert!(lock_threshold_n(f0, ratio) < 0.4);
    let p = params(&[
        ("ratio", "0.9"),
        ("ft", "0.4"),
        ("f_start", "112.3"),
        ("f_end", "112.7"),
        ("f_step", "0.2"),
        ("tol", "1e-7"),
    ]);
    // RK4 at ωh = 0.07 shifts the natural frequency by about (ωh)⁴/120 = 2e-7, which the
    // resonance (Q ≈ 1400) amplifies to a few 1e-4 of amplitude near the peak.
    for pt in steady(&p) {
        let exact = blade_couple::model::samples::locked_pair_amplitude_m(
            m,
            k,
            b,
            f0,
            ratio,
            pt.point.f_hz,
        );
        assert!(
            (pt.point.amp_m[0] / exact - 1.0).abs() < 1e-3,
            "{} Hz: {:e} vs glued {exact:e}",
            pt.point.f_hz,
            pt.point.amp_m[0]
        );
        assert!(pt.point.arel_m[0] < 1e-12, "no relative motion");
    }
}
