//! The mistuning study against independent truth: the tuned wheel (AF = 1, IPR = 1/N), the
//! complex linear solve of a mistuned wheel, Whitehead's bound, and the harmonic balance's own
//! fine curve for a frictional wheel.

use std::f64::consts::{PI, TAU};

use blade_couple::model::params::Params;
use blade_couple::model::samples::ring_engine_order_amplitude_m;
use blade_couple::model::topology;
use blade_couple::preset::Preset;
use blade_couple::report::mistuning::{
    MistuningSpec, WheelPeak, solve_sample, tuned_peak, wheel_peak, whitehead_bound,
};
use blade_couple::sim::hb::{Hb, HbSettings, stability};

fn preset(sets: &[(&str, &str)]) -> Params {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Preset::load("ring-mistuning", &sets).unwrap().base
}

fn spec(sets: &[(&str, &str)], samples: usize) -> MistuningSpec {
    MistuningSpec::new(preset(sets), String::new(), samples).unwrap()
}

/// |X_j| of the wheel (m, k_j = k(1 + δ_j), b, kc between neighbours) under F_j = F0·e^{−iσj}
/// by Gaussian elimination of the complex N×N system, written out here from the physics.
fn direct_amplitudes(p: &Params, deltas: &[f64], f_hz: f64) -> Vec<f64> {
    let n = deltas.len();
    let w = TAU * f_hz;
    let sigma = TAU * p.eo as f64 / n as f64;
    // a[i][j] as (re, im); the right-hand side in column n.
    let mut a = vec![vec![(0.0, 0.0); n + 1]; n];
    for j in 0..n {
        let k = p.stiffness_n_m[0] * (1.0 + deltas[j]);
        a[j][j].0 += k + 2.0 * p.kc_n_m - p.mass_kg[0] * w * w;
        a[j][j].1 += w * p.damping_ns_m[0];
        a[j][(j + 1) % n].0 -= p.kc_n_m;
        a[j][(j + n - 1) % n].0 -= p.kc_n_m;
        a[j][n] = (
            p.f0_n * (sigma * j as f64).cos(),
            -p.f0_n * (sigma * j as f64).sin(),
        );
    }
    let mul = |x: (f64, f64), y: (f64, f64)| (x.0 * y.0 - x.1 * y.1, x.0 * y.1 + x.1 * y.0);
    let div = |x: (f64, f64), y: (f64, f64)| {
        let d = y.0 * y.0 + y.1 * y.1;
        ((x.0 * y.0 + x.1 * y.1) / d, (x.1 * y.0 - x.0 * y.1) / d)
    };
    for c in 0..n {
        let piv = (c..n)
            .max_by(|&i, &j| {
                a[i][c]
                    .0
                    .hypot(a[i][c].1)
                    .total_cmp(&a[j][c].0.hypot(a[j][c].1))
            })
            .unwrap();
        a.swap(c, piv);
        let (top, rest) = a.split_at_mut(c + 1);
        let pivot_row = &top[c];
        for row in rest.iter_mut() {
            let f = div(row[c], pivot_row[c]);
            for (x, &p) in row[c..].iter_mut().zip(&pivot_row[c..]) {
                let t = mul(f, p);
                *x = (x.0 - t.0, x.1 - t.1);
            }
        }
    }
    let mut x = vec![(0.0, 0.0); n];
    for r in (0..n).rev() {
        let mut s = a[r][n];
        for k in r + 1..n {
            let t = mul(a[r][k], x[k]);
            s = (s.0 - t.0, s.1 - t.1);
        }
        x[r] = div(s, a[r][r]);
    }
    x.iter().map(|v| v.0.hypot(v.1)).collect()
}

/// The direct solve's max-blade peak over the band: a scan at 1 mHz, then golden sections on
/// the best bracket.
fn direct_peak(p: &Params, deltas: &[f64]) -> (f64, f64) {
    let env = |f: f64| {
        direct_amplitudes(p, deltas, f)
            .into_iter()
            .fold(0.0, f64::max)
    };
    let (lo, hi) = (p.f_start_hz, p.f_end_hz);
    let n = ((hi - lo) / 1e-3) as usize;
    let (mut best, mut bf) = (0.0, lo);
    for i in 0..=n {
        let f = lo + (hi - lo) * i as f64 / n as f64;
        let a = env(f);
        if a > best {
            (best, bf) = (a, f);
        }
    }
    let (mut a, mut b) = (bf - 1e-3, bf + 1e-3);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if env(c) > env(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let f = 0.5 * (a + b);
    (env(f), f)
}

#[test]
fn without_mistuning_every_sample_is_the_tuned_wheel_af_1_and_ipr_1_over_n() {
    // The element ring too: its friction elements are bodies but not blades, so neither the
    // peak nor the IPR may take them.
    for sets in [
        vec![("mistuning", "0")],
        vec![("mistuning", "0"), ("ft", "0")],
        vec![
            ("mistuning", "0"),
            ("coupling", "element"),
            ("samples", "128"),
        ],
    ] {
        let s = spec(&sets, 3);
        let tuned = tuned_peak(&s).unwrap();
        for i in 0..3 {
            let r = solve_sample(&s, tuned.peak_m, i);
            let x = r.outcome.unwrap();
            assert_eq!(x.af, 1.0, "{sets:?} sample {i}");
            assert!(r.deltas.iter().all(|&d| d == 0.0));
            assert!((x.ipr - 1.0 / 24.0).abs() < 1e-9, "{sets:?}: IPR {}", x.ipr);
        }
    }
}

#[test]
fn the_tuned_linear_peak_is_the_closed_form_of_the_engine_order() {
    let p = preset(&[("mistuning", "0"), ("ft", "0")]);
    let w = wheel_peak(&p).unwrap();
    // The closed form's maximum over f: ω² = k_eff/m − b²/(2m²).
    let sigma = TAU * 3.0 / 24.0;
    let (m, k, b, kc) = (0.2, 1e5, 0.1, 500.0);
    let k_eff = k + 4.0 * kc * (0.5 * sigma).sin().powi(2);
    let f_peak = (k_eff / m - b * b / (2.0 * m * m)).sqrt() / TAU;
    let a = ring_engine_order_amplitude_m((m, k, b, kc), 1.0, (3, 24), f_peak);
    assert!((w.peak_m / a - 1.0).abs() < 1e-9, "{} vs {a}", w.peak_m);
    assert!((w.f_hz - f_peak).abs() < 1e-4, "{} vs {f_peak}", w.f_hz);
    let _ = PI;
}

#[test]
fn a_mistuned_linear_peak_is_that_of_the_direct_complex_solve() {
    let s = spec(&[("mistuning", "0.03"), ("ft", "0")], 4);
    for i in 0..4 {
        let p = s.sample_params(i);
        let w = wheel_peak(&p).unwrap();
        let (a, f) = direct_peak(&p, &p.blade_deltas());
        assert!(
            (w.peak_m / a - 1.0).abs() < 1e-9,
            "sample {i}: {} vs {a}",
            w.peak_m
        );
        assert!(
            (w.f_hz - f).abs() < 1e-5,
            "sample {i}: {} Hz vs {f} Hz",
            w.f_hz
        );
        // And the blade amplitudes there are the direct solve's.
        let d = direct_amplitudes(&p, &p.blade_deltas(), w.f_hz);
        for (x, y) in w.amplitudes_m.iter().zip(&d) {
            assert!((x - y).abs() <= 1e-10 * a, "sample {i}: {x} vs {y}");
        }
    }
}

#[test]
fn the_linear_peak_is_the_full_rings_harmonic_balance_at_that_frequency() {
    // The harmonic balance (time-domain forcing, its own phase convention) of the same
    // mistuned wheel without friction, at the peak the modal solution found.
    let s = spec(&[("mistuning", "0.03"), ("ft", "0")], 2);
    let mut p = s.sample_params(1);
    let w = wheel_peak(&p).unwrap();
    p.full_ring_hb = true;
    p.f_start_hz = w.f_hz;
    p.f_end_hz = w.f_hz;
    let settings = HbSettings {
        stability: false,
        ..HbSettings::of(&p)
    };
    let pt = Hb::new(&p, settings).unwrap().next().unwrap().unwrap();
    for (j, (a, b)) in pt.point.amp_m.iter().zip(&w.amplitudes_m).enumerate() {
        assert!(
            (a - b).abs() <= 1e-7 * w.peak_m,
            "blade {j}: HB {a} vs modal {b}"
        );
    }
}

#[test]
fn linear_wheels_stay_below_whiteheads_bound_and_amplify_on_average() {
    let n = 24;
    for sigma in ["0.002", "0.01", "0.05"] {
        let s = spec(&[("mistuning", sigma), ("ft", "0")], 300);
        let tuned = tuned_peak(&s).unwrap();
        let afs: Vec<f64> = (0..300)
            .map(|i| solve_sample(&s, tuned.peak_m, i).outcome.unwrap().af)
            .collect();
        let max = afs.iter().copied().fold(0.0, f64::max);
        let mean = afs.iter().sum::<f64>() / afs.len() as f64;
        assert!(max <= whitehead_bound(n), "σ {sigma}: max AF {max}");
        assert!(mean >= 1.0, "σ {sigma}: mean AF {mean}");
    }
}

#[test]
fn a_frictional_peak_tops_the_fine_harmonic_balance_curve_of_the_same_wheel() {
    let s = spec(&[("mistuning", "0.02")], 2);
    for i in 0..2 {
        let mut p = s.sample_params(i);
        let w = wheel_peak(&p).unwrap();
        p.full_ring_hb = true;
        let settings = HbSettings {
            stability: false,
            ..HbSettings::of(&p)
        };
        let fine_max = Hb::new(&p, settings)
            .unwrap()
            .map(|r| r.unwrap().point.amp_m.into_iter().fold(0.0, f64::max))
            .fold(0.0, f64::max);
        // The refined peak is a true maximum: at least every point of the fine curve (to the
        // solver's tolerance), and close to its highest.
        assert!(
            w.peak_m >= fine_max * (1.0 - 1e-9),
            "sample {i}: {} < {fine_max}",
            w.peak_m
        );
        assert!(
            w.peak_m <= fine_max * 1.01,
            "sample {i}: {} vs {fine_max}",
            w.peak_m
        );
    }
}

#[test]
fn a_sample_is_its_own_wheel_whatever_else_is_solved() {
    // Sample s depends on (seed, s) only: the same in a study of 3 or of 50, and `run --set
    // seed=` of its seed draws the same blades.
    let a = spec(&[("mistuning", "0.02"), ("ft", "0")], 3);
    let b = spec(&[("mistuning", "0.02"), ("ft", "0")], 50);
    let ta = tuned_peak(&a).unwrap().peak_m;
    let ra = solve_sample(&a, ta, 2);
    let rb = solve_sample(&b, ta, 2);
    assert_eq!(ra, rb);
    let mut p = preset(&[("mistuning", "0.02"), ("ft", "0")]);
    p.seed = ra.seed;
    assert_eq!(p.blade_deltas(), ra.deltas);
    // Different samples draw different wheels.
    assert_ne!(solve_sample(&a, ta, 1).deltas, ra.deltas);
}

#[test]
fn the_presets_256_samples_per_period_hold_the_peak_of_2048() {
    let s = spec(&[], 2);
    for i in 0..2 {
        let mut p = s.sample_params(i);
        let coarse = wheel_peak(&p).unwrap();
        p.samples = 2048;
        let fine = wheel_peak(&p).unwrap();
        assert!(
            (coarse.peak_m / fine.peak_m - 1.0).abs() < 1e-4,
            "sample {i}: {} vs {}",
            coarse.peak_m,
            fine.peak_m
        );
        assert_eq!(coarse.blade, fine.blade);
    }
}

#[test]
fn a_rigid_stick_wheel_at_the_presets_256_samples_holds_the_peak_of_1024() {
    // Rigid stick integrates its force between switches located off the samples: the samples
    // only say where to look for them (40 wheels: AF within 9e-9 of 1024 samples').
    let s = spec(&[("law", "coulomb")], 2);
    for i in 0..2 {
        let mut p = s.sample_params(i);
        let coarse = wheel_peak(&p).unwrap();
        p.samples = 1024;
        let fine = wheel_peak(&p).unwrap();
        assert!(
            (coarse.peak_m / fine.peak_m - 1.0).abs() < 1e-6,
            "sample {i}: {} vs {}",
            coarse.peak_m,
            fine.peak_m
        );
        assert_eq!(coarse.blade, fine.blade);
    }
}

#[test]
fn a_linear_wheel_s_peak_is_the_global_maximum_at_small_mistuning() {
    use blade_couple::report::mistuning::peak::LinearWheel;
    // Close modes (split by the small mistuning) give blade curves whose maxima lie between
    // the scan's points on other blades than the envelope's there: each reported peak must
    // top a scan ten times finer over the whole band (1/40 of the half-power bandwidth).
    let mut misses = Vec::new();
    for sigma in ["0.001", "0.002", "0.005"] {
        let s = spec(&[("mistuning", sigma), ("ft", "0")], 300);
        for i in 0..300 {
            let p = s.sample_params(i);
            let reported = wheel_peak(&p).unwrap();
            let wheel = LinearWheel::new(&p);
            let (lo, hi) = (p.f_start_hz, p.f_end_hz);
            let n = 3_000;
            let scan = (0..=n)
                .map(|k| lo + (hi - lo) * k as f64 / n as f64)
                .map(|f| wheel.amplitudes_m(f).into_iter().fold(0.0, f64::max))
                .fold(0.0, f64::max);
            if reported.peak_m < scan * (1.0 - 1e-9) {
                misses.push((sigma, i, reported.peak_m / scan - 1.0));
            }
        }
    }
    assert!(misses.is_empty(), "{} misses: {misses:?}", misses.len());
}

/// The scouted peak (first-harmonic scout, then the maxima that can be the highest solved with
/// H = 7) is the peak of the whole curve traced with H = 7, on 200 frictional wheels: 8-blade
/// rings at mistuning 0.02 and 0.04, at 2048 samples per period (at the preset's 256 the
/// Jenkins march's samples put a ripple of about 1e-5 on the amplitude near a peak, at 1024
/// about 2e-6, and two searches may stop on different crests of it). Among them, wheels whose
/// two highest maxima lie within 1 % of each other, at least 0.04 Hz apart: each search must
/// pick the same.
#[test]
fn the_scouted_peak_is_the_traced_peak_on_200_frictional_wheels() {
    use blade_couple::report::mistuning::peak::traced_maxima;
    use rayon::prelude::*;
    let wheel = |m: f64, i: usize| {
        let mistuning = m.to_string();
        let sets = [
            ("blades", "8"),
            ("mistuning", mistuning.as_str()),
            ("samples", "2048"),
        ];
        let mut p = spec(&sets, 100).sample_params(i);
        p.full_ring_hb = true;
        p
    };
    // The whole curve with the drawn curve's (fine) steps, and its balance.
    let fine_curve = |m: f64, i: usize| {
        let p = wheel(m, i);
        let settings = HbSettings {
            stability: false,
            ..HbSettings::of(&p)
        };
        let hb = Hb::new(&p, settings).unwrap();
        let curve: Vec<_> = hb.clone().map(|r| r.unwrap()).collect();
        (hb, curve)
    };
    let blade_max = |pt: &blade_couple::sim::hb::HbPoint| {
        pt.point.amp_m[..8].iter().copied().fold(0.0, f64::max)
    };
    let cases: Vec<(f64, usize)> = [0.02, 0.04]
        .iter()
        .flat_map(|&m| (0..100).map(move |i| (m, i)))
        .collect();
    let results: Vec<_> = cases
        .par_iter()
        .map(|&(m, i)| {
            let p = wheel(m, i);
            let scouted = wheel_peak(&p).unwrap();
            let mut maxima = traced_maxima(&p).unwrap();
            maxima.sort_by(|a, b| b.peak_m.total_cmp(&a.peak_m));
            let traced = maxima[0].clone();
            let twin = maxima
                .iter()
                .skip(1)
                .any(|w| w.peak_m >= 0.99 * traced.peak_m && (w.f_hz - traced.f_hz).abs() > 0.04);
            (m, i, scouted, traced, twin)
        })
        .collect();
    let mut twins = 0;
    let mut flat = 0;
    let mut higher = Vec::new();
    for (m, i, s, t, twin) in &results {
        let (a, b, fa, fb) = (s.peak_m, t.peak_m, s.f_hz, t.f_hz);
        let at =
            format!("mistuning {m}, sample {i}: scouted {a} m at {fa} Hz, traced {b} m at {fb} Hz");
        assert!(a >= b * (1.0 - 1e-6), "{at}");
        if a > b * (1.0 + 1e-6) {
            // The scout found a maximum the trace's coarse steps passed: confirmed below.
            higher.push((*m, *i, a, fa));
            continue;
        }
        twins += usize::from(*twin);
        if (fa - fb).abs() <= 1e-4 {
            continue;
        }
        // Further apart: one flat top, the amplitude half-way within 1e-5 of both (the
        // march's samples leave a ripple of about 2e-6 on it at 2048 samples, and each search
        // may stop on another crest).
        flat += 1;
        let (hb, curve) = fine_curve(*m, *i);
        let fm = 0.5 * (fa + fb);
        let near = curve
            .iter()
            .min_by(|x, y| {
                (x.point.f_hz - fm)
                    .abs()
                    .total_cmp(&(y.point.f_hz - fm).abs())
            })
            .unwrap();
        let mid = hb.solve_point(&near.coefficients, fm).unwrap();
        assert!(
            (fa - fb).abs() < 0.01 && blade_max(&mid) >= a.min(b) * (1.0 - 1e-5),
            "{at}: {} m half-way",
            blade_max(&mid)
        );
    }
    assert!(twins >= 3, "only {twins} wheels with two near-equal maxima");
    assert!(
        flat <= 6,
        "{flat} of 200 peaks on flat tops more than 1e-4 Hz apart"
    );
    // Where the scout is higher, the fine curve (the drawn one's steps) and its refined peak
    // agree with the scout.
    assert!(higher.len() <= 10, "the scout beat the trace on {higher:?}");
    for (m, i, a, fa) in higher {
        let (hb, curve) = fine_curve(m, i);
        let (f, fine) = blade_couple::sim::hb::peak::curve_peak(&hb, &curve, blade_max).unwrap();
        assert!(
            (a - fine).abs() <= 1e-6 * fine && (fa - f).abs() <= 1e-4,
            "mistuning {m}, sample {i}: scouted {a} m at {fa} Hz, fine curve {fine} m at {f} Hz"
        );
    }
}

/// The mistuned wheel `p`'s harmonic-balance solution at its `peak` (the full ring, solved
/// alone at the peak's frequency) — its largest amplitude — and the largest multiplier of the
/// event-driven integrator's monodromy over one period started on it, at dt/`refine`.
fn integrated_at_peak(p: &Params, peak: &WheelPeak, refine: f64) -> (f64, f64) {
    let mut p = p.clone();
    p.full_ring_hb = true;
    p.set("f_start", &peak.f_hz.to_string()).unwrap();
    p.set("f_end", &peak.f_hz.to_string()).unwrap();
    let settings = HbSettings {
        stability: false,
        ..HbSettings::of(&p)
    };
    let hb = Hb::new(&p, settings).unwrap();
    let point = hb.clone().map(|r| r.unwrap()).next().unwrap();
    let top = point.point.amp_m.iter().fold(0.0f64, |a, &b| a.max(b));
    let (y0, v0, g0) = hb.state_at_zero(&point.coefficients, peak.f_hz);
    let system = topology::build(&p);
    let w = TAU * peak.f_hz;
    let integrated = stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / refine)
        .expect("the integrated monodromy");
    (top, integrated)
}

#[test]
fn a_mistuned_peak_s_verdict_is_the_integrated_monodromy_of_its_solution() {
    // Each wheel's peak is judged by the exact switching monodromy of the whole mistuned wheel
    // (Jenkins sliders, or rigid stick's constraints). Against the event-driven integrator's
    // monodromy over one period started on the peak's solution (no harmonics, no switch
    // located by the method under test), at dt/16: 8-blade wheels, mistuning 0.03 (2–8e-7 apart).
    for (law, wheels) in [("jenkins", 0..3), ("coulomb", 0..2)] {
        let s = spec(
            &[
                ("blades", "8"),
                ("law", law),
                ("mistuning", "0.03"),
                ("samples", "1024"),
            ],
            3,
        );
        for i in wheels {
            let p = s.sample_params(i);
            let peak = wheel_peak(&p).unwrap();
            let v = peak.verdict;
            assert!(v.stable.is_some() && !v.neutral, "{law} wheel {i}: {v:?}");
            let (top, integrated) = integrated_at_peak(&p, &peak, 16.0);
            // The same solution: the peak's amplitude.
            assert!((top / peak.peak_m - 1.0).abs() < 1e-9, "{law} wheel {i}");
            assert!(
                (v.multiplier - integrated).abs() < 2e-6,
                "{law} wheel {i} at {:.3} Hz: exact {}, integrated {integrated}",
                peak.f_hz,
                v.multiplier
            );
            assert_eq!(
                v.stable,
                Some(integrated <= 1.0 + stability::MULTIPLIER_TOLERANCE),
                "{law} wheel {i}"
            );
        }
    }
}

#[test]
fn rigid_stick_peaks_with_a_short_slip_or_a_grazing_reversal_are_judged_as_integrated() {
    // Two of the preset's 1000 Coulomb wheels the exact monodromy once called unstable: wheel
    // 181 slips and sticks again within 1/1024 of a period (missed on the balance's samples:
    // |μ| 11.8), wheel 101 reverses with a relative acceleration 7e-5 of the largest (a wiggle
    // of H = 7: |μ| 1.42; at H = 15 it is gone). The march now looks on 4096 samples and
    // leaves a grazing switch to the integrator. Against the integrated monodromy at dt/4.
    let s = spec(&[("law", "coulomb")], 1000);
    for i in [101, 181] {
        let p = s.sample_params(i);
        let peak = wheel_peak(&p).unwrap();
        let (_, integrated) = integrated_at_peak(&p, &peak, 4.0);
        assert_eq!(
            peak.verdict.stable,
            Some(true),
            "wheel {i}: {:?}",
            peak.verdict
        );
        assert!(
            (peak.verdict.multiplier - integrated).abs() < 2e-6,
            "wheel {i}: {} vs {integrated}",
            peak.verdict.multiplier
        );
    }
}

#[test]
fn a_linear_wheel_s_peak_is_stable_with_the_blades_decay() {
    // Without friction the wheel is linear with proportional damping: every free motion
    // decays as e^{−bt/2m}, a multiplier e^{−bT/2m} over the peak's period (closed form).
    let s = spec(&[("ft", "0"), ("mistuning", "0.03")], 4);
    for i in 0..4 {
        let p = s.sample_params(i);
        let peak = wheel_peak(&p).unwrap();
        let (m, b) = (p.mass_kg[0], p.damping_ns_m[0]);
        let want = (-b / (2.0 * m * peak.f_hz)).exp();
        assert_eq!(peak.verdict.stable, Some(true), "wheel {i}");
        assert!(
            (peak.verdict.multiplier - want).abs() < 1e-12,
            "wheel {i}: {} vs {want}",
            peak.verdict.multiplier
        );
    }
}
