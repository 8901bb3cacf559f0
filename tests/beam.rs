//! The beam blade (`blade = beam`) in the studies, against independent truth: the linear
//! forced response of the full beam matrices (a direct complex solve), the event-driven time
//! integration of the Jenkins beam couple, and the cyclic reduction of a beam ring against
//! the whole ring.

use std::f64::consts::TAU;

use blade_couple::model::blade::beam::Beam;
use blade_couple::sim::Steady;
use blade_couple::sim::hb::HbSettings;
use nalgebra::{Complex, DMatrix, DVector};

mod setup;
use setup::{at, curve, no_stability, params};

fn beam_sets() -> Vec<(&'static str, &'static str)> {
    vec![
        ("blade", "beam"),
        ("force_node", "6"),
        ("rayleigh_a", "0.5"),
    ]
}

/// The full beam's tip amplitude per newton at node 6, |(K − ω²M + iωD)⁻¹ f|_tip, from the
/// unreduced matrices.
fn full_receptance(beam: &Beam, alpha: f64, beta: f64, f_hz: f64) -> f64 {
    let s = beam.structure();
    let w = TAU * f_hz;
    let c = |a: &DMatrix<f64>, x: f64| a.map(|v| Complex::new(v * x, 0.0));
    let d = &s.mass * alpha + &s.stiffness * beta;
    let a = c(&s.stiffness, 1.0) - c(&s.mass, w * w) + d.map(|v| Complex::new(0.0, w * v));
    let mut f = DVector::zeros(s.dof());
    f[Beam::deflection_dof(6)] = Complex::new(1.0, 0.0);
    a.lu().solve(&f).unwrap()[Beam::deflection_dof(beam.elements)].norm()
}

#[test]
fn a_free_beam_couple_is_the_full_beam_s_linear_response() {
    // Without friction each blade is the beam alone, forced at mid-span (node 6) and read at
    // its tip. With every fixed-interface mode kept (18 of 20 DOFs besides the two kept) the
    // reduction is exact: the balance equals the direct complex solve of the full matrices
    // to 1e-7 (measured: 1e-10 off resonance, 1.3e-8 at 112.77 Hz, where the resonance
    // amplifies rounding by its Q of 1400); with 3 and 6 modes the error shrinks, within
    // 3e-3 at 3 (measured 1.3e-3 on the resonance's flank).
    let beam = Beam::default();
    let error = |modes: &str, f: f64| -> f64 {
        let mut sets = beam_sets();
        sets.extend([("ft", "0"), ("beam_modes", modes)]);
        let q = at(&sets, f, no_stability());
        let want = full_receptance(&beam, 0.5, 1e-6, f);
        q.point.amp_m[..2]
            .iter()
            .map(|a| (a / want - 1.0).abs())
            .fold(0.0, f64::max)
    };
    for f in [97.31, 112.77, 113.9, 131.7] {
        let (e18, e6, e3) = (error("18", f), error("6", f), error("3", f));
        assert!(e18 < 1e-7, "18 modes, {f} Hz: {e18:e}");
        assert!(e3 < 3e-3, "3 modes, {f} Hz: {e3:e}");
        assert!(e6 < e3 && e18 < e6, "{f} Hz: {e3:e}, {e6:e}, {e18:e}");
    }
}

/// The full beam's tip receptance for a force at node 6 with modal damping added to
/// Rayleigh's: D = αM + βK + M Φ diag(2ζᵢωᵢ) Φᵀ M over the full beam's own modes (the last
/// ratio for every higher mode).
fn full_modal_receptance(beam: &Beam, ratios: &[f64], f_hz: f64) -> f64 {
    let s = beam.structure();
    let modes = s.modes().unwrap();
    let n = s.dof();
    let rates = DMatrix::from_fn(n, n, |i, j| {
        let zeta = ratios.get(i).copied().unwrap_or(ratios[ratios.len() - 1]);
        if i == j {
            2.0 * zeta * modes.omega_sq[i].sqrt()
        } else {
            0.0
        }
    });
    let m_phi = &s.mass * &modes.shapes;
    let d = &s.mass * 0.5 + &s.stiffness * 1e-6 + &m_phi * rates * m_phi.transpose();
    let w = TAU * f_hz;
    let c = |a: &DMatrix<f64>, x: f64| a.map(|v| Complex::new(v * x, 0.0));
    let a = c(&s.stiffness, 1.0) - c(&s.mass, w * w) + d.map(|v| Complex::new(0.0, w * v));
    let mut f = DVector::zeros(n);
    f[Beam::deflection_dof(6)] = Complex::new(1.0, 0.0);
    a.lu().solve(&f).unwrap()[Beam::deflection_dof(beam.elements)].norm()
}

#[test]
fn modal_damping_is_the_full_beam_s_modal_damping() {
    // `modal_damping` = 0.002, 0.001, 0.0005 (the last for every higher mode) beside Rayleigh's
    // α 0.5, β 1e-6, every mode kept: the free couple's balance equals the direct complex
    // solve of the full beam with D = αM + βK + MΦ diag(2ζω)ΦᵀM, at frequencies around the
    // first two modes, off the grid, to 1e-7 (measured 7.7e-9 at worst); and the damping
    // is the modes' own — each ratio moves the response near its mode, and not near the other.
    let beam = Beam::default();
    let ratios = [0.002, 0.001, 0.0005];
    let tip = |modal: &str, f: f64| -> f64 {
        let mut sets = beam_sets();
        sets.extend([("ft", "0"), ("beam_modes", "18"), ("modal_damping", modal)]);
        at(&sets, f, no_stability()).point.amp_m[0]
    };
    let mut worst = 0.0f64;
    for f in [97.31, 112.77, 113.9, 703.3, 707.17] {
        let want = full_modal_receptance(&beam, &ratios, f);
        let e = (tip("0.002,0.001,0.0005", f) / want - 1.0).abs();
        assert!(e < 1e-7, "{f} Hz: {e:e}");
        worst = worst.max(e);
    }
    // The first ratio halved: at the first resonance the amplitude grows as 1/ζ, ζ the mode's
    // whole ratio (the modal one, α/2ω and βω/2: 2.71e-3 → 1.71e-3, a factor 1.586; 1 %),
    // and near the second resonance it does not move (its ratio unchanged; 1e-4).
    let first = tip("0.001,0.001,0.0005", 112.79) / tip("0.002,0.001,0.0005", 112.79);
    let second = tip("0.001,0.001,0.0005", 707.17) / tip("0.002,0.001,0.0005", 707.17);
    let w1 = TAU * beam.structure().modes().unwrap().frequencies_hz()[0];
    let rest = 0.5 / (2.0 * w1) + 1e-6 * w1 / 2.0;
    let expected = (0.002 + rest) / (0.001 + rest);
    assert!(
        (first / expected - 1.0).abs() < 1e-2,
        "first mode {first} against {expected}"
    );
    assert!((second - 1.0).abs() < 1e-4, "second mode {second}");
    eprintln!("worst {worst:e}, first {first}, second {second}");
}

#[test]
fn the_jenkins_beam_couple_matches_the_time_integration() {
    // The stepped sine (event-driven RK4 of the reduced beams in contact coordinates) against
    // the balance at three frequencies around the peak, on direct contact and the element,
    // and on the full model of a 3-element beam forced at its tip (all 5 modes with the tip
    // held kept: the reduction exact, the integrator's 6 coordinates a change of the
    // finite-element model's, the balance's modal bodies condensed onto the tip): within 1 %
    // at H = 7 (measured: 4.8e-4 at worst; 4.1e-5 on the full 3-element beam), and
    // converging in H — at H = 31 within 2e-5 of it everywhere (measured: 5.4e-6 at worst,
    // 4.1e-6 on the full beam; the stepped sine settled to 1e-7).
    let (mut worst7, mut worst31) = (0.0f64, 0.0f64);
    let full = [
        ("model", "direct"),
        ("beam_elements", "3"),
        ("force_node", "0"),
        ("beam_modes", "5"),
        // (Its highest natural frequency, 16.9 kHz, wants a step below 2.7e-5 s.)
        ("dt", "0.000025"),
    ];
    // (The element's stuck spring raises the highest frequency to 6.6 kHz: dt 5e-5 s.)
    let direct = [("model", "direct"), ("dt", "0.00005")];
    let element = [("model", "element"), ("dt", "0.00005")];
    for case in [&direct[..], &element[..], &full[..]] {
        let mut sets = beam_sets();
        sets.retain(|(k, _)| !case.iter().any(|(c, _)| c == k));
        sets.extend([("law", "jenkins"), ("tol", "1e-7")]);
        sets.extend(case);
        let model = format!("{case:?}");
        for f in [112.31, 112.79, 113.17] {
            let fs = format!("{f}");
            let mut all = sets.clone();
            all.extend([("f_start", fs.as_str()), ("f_end", fs.as_str())]);
            let st = Steady::new(&params(&all))
                .unwrap()
                .next()
                .unwrap()
                .unwrap()
                .point;
            let solve = |h: usize| {
                let settings = HbSettings {
                    harmonics: h,
                    samples: 2048,
                    ..no_stability()
                };
                at(&sets, f, settings).point.amp_m
            };
            let (a7, a31) = (solve(7), solve(31));
            for i in 0..2 {
                let (e7, e31) = (
                    (a7[i] / st.amp_m[i] - 1.0).abs(),
                    (a31[i] / st.amp_m[i] - 1.0).abs(),
                );
                assert!(e7 < 1e-2, "{model} {f} Hz a{}: H = 7 off by {e7:e}", i + 1);
                assert!(
                    e31 < 2e-5,
                    "{model} {f} Hz a{}: H = 31 off by {e31:e}",
                    i + 1
                );
                (worst7, worst31) = (worst7.max(e7), worst31.max(e31));
            }
        }
    }
    assert!(
        worst31 < worst7 / 10.0,
        "H = 7: {worst7:e}, H = 31: {worst31:e}"
    );
}

#[test]
fn a_beam_ring_s_cyclic_balance_is_the_whole_ring_s() {
    // Eight beam blades with tip shrouds (Jenkins), a disk spring, engine order 3: the one
    // sector with its twisted seam against every blade solved, at three frequencies.
    let mut sets = beam_sets();
    sets.extend([
        ("model", "ring"),
        ("blades", "8"),
        ("eo", "3"),
        ("kc", "2000"),
        ("law", "jenkins"),
    ]);
    let mut full = sets.clone();
    full.push(("reduction", "full"));
    for f in [111.93, 112.81, 113.4] {
        let (c, w) = (at(&sets, f, no_stability()), at(&full, f, no_stability()));
        for (a, b) in c.point.amp_m.iter().zip(&w.point.amp_m) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-9),
                "{f} Hz: {a:e} against {b:e}"
            );
        }
    }
    // And the curve with stability goes through the band with a verdict at its points.
    let pts = curve(&params(&sets), HbSettings::default());
    assert!((pts.last().unwrap().point.f_hz - 113.25).abs() < 1e-9);
    assert!(pts.iter().filter(|q| q.stable.is_some()).count() > pts.len() / 2);
}

#[test]
fn bad_beam_keys_are_refused_naming_the_key_and_the_range() {
    let params = |sets: &[(&str, &str)]| {
        let mut p = blade_couple::model::Params::default();
        for (k, v) in sets {
            p.set(k, v).unwrap();
        }
        p
    };
    let p = params(&[("blade", "beam"), ("contact_node", "11")]);
    let e = p.validate().unwrap_err().to_string();
    assert!(e.contains("`contact_node` = `11`"), "{e}");
    assert!(
        e.contains("a node of the 10-element beam: 1 ... 10, or 0 for the tip"),
        "{e}"
    );
    let p = params(&[("blade", "beam"), ("beam_modes", "20")]);
    let e = p.validate().unwrap_err().to_string();
    assert!(
        e.contains("0 ... 19: the 10-element beam has 20 DOFs, 1 of them kept"),
        "{e}"
    );
    // A mistuned mode the blade does not have: the 3-mode beam kept at its tip has 4; the
    // one-mode blade 1.
    let ring = [("model", "ring"), ("blades", "4"), ("eo", "1")];
    for (blade, mode, modes) in [("beam", "5", 4), ("mode", "2", 1)] {
        let mut sets = ring.to_vec();
        sets.extend([("blade", blade), ("mistuned_mode", mode)]);
        let e = params(&sets).validate().unwrap_err().to_string();
        let want = format!(
            "`mistuned_mode` = `{mode}` is not allowed: 0 (the stiffness) or a mode of the blade's {modes}: 1 ... {modes}"
        );
        assert!(e.contains(&want), "{e}");
        sets.pop();
        sets.push(("mistuned_mode", "1"));
        assert!(params(&sets).validate().is_ok());
    }
}

/// Four beam blades (every mode kept: exact), tip disk springs kc 5000 N/m, forced at the
/// tips with eo 1's delays, no friction, mistuned by `deltas` as `mistuned_mode` says: each
/// blade's tip amplitude against the direct complex solve of the assembled full matrices (80
/// DOFs) whose blade j has the stiffness and damping `blade(j)`, at `frequencies`, to 1e-7.
fn ring_against_full_matrices(
    mistuned_mode: &str,
    blade: impl Fn(usize) -> (DMatrix<f64>, DMatrix<f64>),
    frequencies: &[f64],
) {
    let beam = Beam::default();
    let (n, eo, kc) = (4usize, 1usize, 5000.0);
    let mut sets = beam_sets();
    sets.retain(|(k, _)| *k != "force_node");
    sets.extend([
        ("model", "ring"),
        ("blades", "4"),
        ("eo", "1"),
        ("kc", "5000"),
        ("ft", "0"),
        ("beam_modes", "19"),
        ("deltas", "0.02,-0.015,0,0.03"),
        ("mistuned_mode", mistuned_mode),
    ]);
    let s = beam.structure();
    let nd = s.dof();
    let tip = Beam::deflection_dof(beam.elements);
    let big = n * nd;
    let (mut m, mut k, mut c) = (
        DMatrix::zeros(big, big),
        DMatrix::zeros(big, big),
        DMatrix::zeros(big, big),
    );
    for j in 0..n {
        let (kj, dj) = blade(j);
        for r in 0..nd {
            for q in 0..nd {
                let (gr, gq) = (j * nd + r, j * nd + q);
                m[(gr, gq)] = s.mass[(r, q)];
                k[(gr, gq)] = kj[(r, q)];
                c[(gr, gq)] = dj[(r, q)];
            }
        }
    }
    // The disk springs between neighbouring tips, once every blade's block is in place.
    for j in 0..n {
        let (a, b) = (j * nd + tip, ((j + 1) % n) * nd + tip);
        k[(a, a)] += kc;
        k[(b, b)] += kc;
        k[(a, b)] -= kc;
        k[(b, a)] -= kc;
    }
    for &f in frequencies {
        let w = TAU * f;
        let a = k.map(|v| Complex::new(v, 0.0)) - m.map(|v| Complex::new(w * w * v, 0.0))
            + c.map(|v| Complex::new(0.0, w * v));
        // Blade j forced by cos(θ − 2π eo j/N): the complex amplitude e^{−iφ}.
        let force = DVector::from_fn(big, |i, _| {
            let (j, r) = (i / nd, i % nd);
            if r == tip {
                Complex::from_polar(1.0, -TAU * (eo * j) as f64 / n as f64)
            } else {
                Complex::new(0.0, 0.0)
            }
        });
        let y = a.lu().solve(&force).unwrap();
        let q = at(&sets, f, no_stability());
        for j in 0..n {
            let want = y[j * nd + tip].norm();
            let got = q.point.amp_m[j];
            assert!(
                (got / want - 1.0).abs() < 1e-7,
                "mode {mistuned_mode}, {f} Hz blade {}: {got:e} against {want:e}",
                j + 1
            );
        }
    }
}

const RING_DELTAS: [f64; 4] = [0.02, -0.015, 0.0, 0.03];

#[test]
fn a_mistuned_beam_ring_is_the_full_matrices_linear_response() {
    // Blade j's stiffness scaled by 1 + δ_j (`mistuned_mode` 0), its damping the tuned
    // blade's 0.5 M + 1e-6 K.
    let s = Beam::default().structure();
    let d = &s.mass * 0.5 + &s.stiffness * 1e-6;
    ring_against_full_matrices(
        "0",
        |j| (&s.stiffness * (1.0 + RING_DELTAS[j]), d.clone()),
        &[111.9, 112.83, 113.6],
    );
}

#[test]
fn a_ring_mistuned_in_one_mode_is_the_full_matrices_linear_response() {
    // `mistuned_mode` 2: blade j's second natural frequency times 1 + δ_j, its other modes
    // as they were — K_j = K + ((1 + δ_j)² − 1)·ω₂²·(Mφ₂)(Mφ₂)ᵀ from the full beam's own
    // second mode, Rayleigh's damping 0.5 M + 1e-6 K_j that of the mistuned stiffness (so
    // every mode keeps its damping law at its frequency) — near the first and the second
    // resonance, off the grid.
    let s = Beam::default().structure();
    let modes = s.modes().unwrap();
    let m_phi = &s.mass * modes.shapes.column(1);
    let shifted = |j: usize| {
        let c = ((1.0 + RING_DELTAS[j]).powi(2) - 1.0) * modes.omega_sq[1];
        let kj = &s.stiffness + &m_phi * m_phi.transpose() * c;
        let dj = &s.mass * 0.5 + &kj * 1e-6;
        (kj, dj)
    };
    ring_against_full_matrices("2", shifted, &[112.83, 695.3, 706.1, 721.7]);
}

#[test]
fn a_one_mode_blade_mistuned_in_its_mode_is_its_stiffness_squared() {
    // On the paper's blade, f_1 (1 + δ) is k (1 + δ)²: `mistuned_mode` 1 with δ_j equals
    // `mistuned_mode` 0 with (1 + δ_j)² − 1, on a 5-blade Jenkins ring (1e-12).
    let ring = |mode: &str, d: &str| {
        let sets = [
            ("model", "ring"),
            ("blades", "5"),
            ("eo", "1"),
            ("law", "jenkins"),
            ("deltas", d),
            ("mistuned_mode", mode),
        ];
        at(&sets, 112.71, no_stability()).point.amp_m
    };
    let squared: Vec<String> = [0.01, -0.02, 0.0, 0.015, 0.005]
        .iter()
        .map(|d: &f64| format!("{}", (1.0 + d) * (1.0 + d) - 1.0))
        .collect();
    let (a, b) = (
        ring("1", "0.01,-0.02,0,0.015,0.005"),
        ring("0", &squared.join(",")),
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x / y - 1.0).abs() < 1e-12, "{x:e} against {y:e}");
    }
    assert!(
        a.iter().any(|x| (x / a[2] - 1.0).abs() > 1e-3),
        "the ring is mistuned"
    );
}

#[test]
fn the_beam_ring_s_nonlinear_mode_predicts_its_forced_peak() {
    // EPMC on the tuned beam ring with Jenkins tip shrouds at Ft = 1 N (near the damper
    // optimum): the forced peak synthesised from the mode against the full balance's, 1e-3
    // (measured +0.07 %, as ring-damper's own blades give +0.01 %).
    use blade_couple::report::modes::{modes, parse_amplitudes};
    use blade_couple::sim::hb::epmc::Shape;
    let p = params(&[
        ("model", "ring"),
        ("blade", "beam"),
        ("blades", "24"),
        ("eo", "6"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("ft", "1"),
        ("f_start", "111.5"),
        ("f_end", "116.5"),
    ]);
    let m = modes(
        &p,
        Shape::AntiPhase,
        &parse_amplitudes("1e-6:3e-2:60").unwrap(),
    )
    .unwrap();
    let s = m.synthesis.expect("the mode predicts a peak");
    let e = s.peak_m / m.forced.peak_m - 1.0;
    assert!(
        e.abs() < 1e-3,
        "{} against {} m ({e:+e})",
        s.peak_m,
        m.forced.peak_m
    );
}

#[test]
fn the_condensed_balance_is_the_whole_balance() {
    // The balance's solve eliminates a matrix blade's modal bodies onto its contact body (the
    // frequency-domain condensation). Newton's method with it against Newton's method on the
    // *whole* Jacobian, dense and uneliminated, both from the solved point 10 % off and run
    // to convergence, at three frequencies off the grid, H = 7, forced off the contact:
    // Jenkins with 3, 8 and 18 modes a blade (18: every one of the 10-element beam's 20 DOFs)
    // and the element couple (tanh) with 5. Both end at the same residual, the equations'
    // rounding floor (the contact body's large ground stiffness nearly cancels its springs to
    // the modes, and more so the stiffer the modes kept), and at the same solution to 1e-9 of
    // the coefficients (measured 2.9e-10 at worst with 3 and 5 modes) — or, with 8 and 18
    // modes, where that floor is 10 and 1000 times higher, to within 10 times the whole
    // solve's own spread from two starts (measured: at most 2.8 times it; the spread up to
    // 1.9e-9 and 1.9e-7).
    let cases = [
        ("direct", "jenkins", "3", 1e-9),
        ("element", "tanh", "5", 1e-9),
        ("direct", "jenkins", "8", 1e-9),
        ("direct", "jenkins", "18", 1e-9),
    ];
    for (model, law, modes, bound) in cases {
        let mut sets = beam_sets();
        sets.extend([
            ("model", model),
            ("law", law),
            ("beam_modes", modes),
            ("vr", "0.002"),
        ]);
        for f in [112.417, 112.803, 113.291] {
            let pt = at(&sets, f, no_stability());
            let hb = blade_couple::sim::hb::Hb::new(&params(&sets), no_stability()).unwrap();
            let balance = hb.balance();
            let m = balance.unknowns();
            assert_eq!(pt.coefficients.len(), m);
            let omega = TAU * f;
            let start = |up: f64| -> Vec<f64> {
                (pt.coefficients.iter().enumerate())
                    .map(|(i, v)| v * if i % 2 == 0 { 1.0 + up } else { 1.0 - up })
                    .collect()
            };
            let scale = pt.coefficients.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let newton = |dense: bool, up: f64| {
                let mut x = start(up);
                for _ in 0..40 {
                    let ev = balance.evaluate(&x, omega);
                    let dx = if dense {
                        let j = DMatrix::from_fn(m, m, |r, c| ev.jacobian.x.get(r, c));
                        j.lu().solve(&(-&ev.residual)).expect("regular")
                    } else {
                        ev.jacobian.solve_x(&(-&ev.residual)).expect("regular")
                    };
                    x.iter_mut().zip(dx.iter()).for_each(|(x, d)| *x += d);
                    if dx.amax() < 1e-14 * scale {
                        break;
                    }
                }
                x
            };
            let (condensed, whole) = (newton(false, 0.1), newton(true, 0.1));
            // The whole solve's own spread from another start: the precision the equations
            // allow.
            let spread = (whole.iter().zip(newton(true, -0.1)))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let residual = |x: &[f64]| balance.evaluate(x, omega).residual.amax();
            let floor = balance.rounding_floor(scale);
            let (rc, rw) = (residual(&condensed), residual(&whole));
            assert!(
                rc <= floor && rw <= floor,
                "{model} {modes} modes {f} Hz: residuals {rc:e} (condensed), {rw:e} (whole), \
                 floor {floor:e}"
            );
            let worst = (condensed.iter().zip(&whole))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < bound * scale || worst < 10.0 * spread,
                "{model} {modes} modes {f} Hz: condensed and whole differ by {:e}, the whole \
                 from two starts by {:e}",
                worst / scale,
                spread / scale
            );
            // Both are the point the balance solved (to its tolerance, a residual of 1e-10 of
            // the force: at the peak 1e-5 of the amplitude).
            let off = (whole.iter().zip(&pt.coefficients))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                off < 1e-4 * scale,
                "{model} {f} Hz: {off:e} from the solved point"
            );
        }
    }
}
