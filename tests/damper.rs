//! The damper curve (`blade-couple damper`): the resonance peak against a parameter, checked
//! against closed forms (linear rings, the free and the stuck limits) and against a brute-force
//! scan of the harmonic balance at values off the axis's grid.

use std::f64::consts::PI;

use blade_couple::model::Params;
use blade_couple::model::samples::{linear_peak_hz, linear_peak_m};
use blade_couple::report::damper::{DamperSpec, STUCK_FT_N};
use blade_couple::report::map::parse_axis;
use blade_couple::report::mistuning::peak::complex_solve;
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};

fn params(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in pairs {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

fn spec(base: Params, vary: &str, samples: usize) -> DamperSpec {
    let s = DamperSpec {
        base,
        axis: parse_axis("--vary", vary).unwrap(),
        samples,
    };
    s.check().unwrap();
    s
}

/// The ring-damper preset's wheel: 24 blades, eo 6, Jenkins shrouds kt = 2000 N/m.
fn jenkins_ring(extra: &[(&str, &str)]) -> Params {
    let mut pairs = vec![
        ("model", "ring"),
        ("blades", "24"),
        ("eo", "6"),
        ("coupling", "shroud"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("f_start", "111.5"),
        ("f_end", "116"),
    ];
    pairs.extend_from_slice(extra);
    params(&pairs)
}

/// The closed-form engine-order peak of a tuned linear shroud ring whose neighbours are joined
/// by a spring `k_link` [N/m]: k_eff = k + 4·k_link·sin²(π·eo/N), (f [Hz], peak [m]).
fn ring_peak(p: &Params, k_link: f64) -> (f64, f64) {
    let s = (PI * p.eo as f64 / p.blades as f64).sin().powi(2);
    let k_eff = p.stiffness_n_m[0] + 4.0 * k_link * s;
    (
        linear_peak_hz(p.mass_kg[0], k_eff, p.damping_ns_m[0]),
        linear_peak_m(p.mass_kg[0], k_eff, p.damping_ns_m[0], p.f0_n),
    )
}

#[test]
fn a_linear_ring_s_damper_curve_is_the_closed_form_at_every_value() {
    // Without friction the ring is linear: each value of the disk coupling kc moves the
    // engine order's mode, k_eff = k + 4kc·sin²(π·eo/N), and the peak is F0/(b·√(k_eff/m −
    // b²/4m²)) at √(k_eff/m − b²/2m²). Values off any round grid.
    let base = jenkins_ring(&[("ft", "0"), ("f_end", "120")]);
    let curve = spec(base.clone(), "kc=37:1537:250", 0).run(&|| {}).unwrap();
    assert_eq!(curve.points.len(), 7);
    for pt in &curve.points {
        let (f, peak) = ring_peak(&base, pt.value);
        assert!(
            (pt.peak.peak_m / peak - 1.0).abs() < 1e-9,
            "kc {}: {} vs {peak}",
            pt.value,
            pt.peak.peak_m
        );
        assert!(
            (pt.peak.f_hz - f).abs() < 1e-6,
            "kc {}: {} vs {f} Hz",
            pt.value,
            pt.peak.f_hz
        );
        assert_eq!(pt.peak.verdict.stable, Some(true));
    }
    // A stiffer disk moves the mode up and the peak (F0/(b·ω)) down: the lowest is the end.
    assert_eq!(curve.optimum.value, 1537.0);
    assert!(!curve.optimum.refined);
    assert!(curve.limits.is_none(), "limits only against ft");
}

#[test]
fn the_free_and_stuck_limits_are_the_linear_rings() {
    // Ft = 0: the bare blades (no link); Ft → ∞: every Jenkins contact stuck, a linear ring
    // whose neighbours are joined by kt.
    let base = jenkins_ring(&[]);
    let curve = spec(base.clone(), "ft=0.2:1.4:0.6", 0).run(&|| {}).unwrap();
    let limits = curve.limits.expect("limits against ft");
    let (f_free, free) = ring_peak(&base, 0.0);
    let (f_stuck, stuck) = ring_peak(&base, 2000.0);
    assert!((limits.free.peak_m / free - 1.0).abs() < 1e-9);
    assert!((limits.free.f_hz - f_free).abs() < 1e-6);
    assert!(
        (limits.stuck.peak_m / stuck - 1.0).abs() < 1e-6,
        "stuck {} vs {stuck}",
        limits.stuck.peak_m
    );
    assert!(
        (limits.stuck.f_hz - f_stuck).abs() < 1e-4,
        "{} vs {f_stuck}",
        limits.stuck.f_hz
    );
    assert_eq!(STUCK_FT_N, 1e4);
    // Friction between them damps the peak below both.
    for pt in &curve.points {
        assert!(
            pt.peak.peak_m < stuck && pt.peak.peak_m < free,
            "ft {}",
            pt.value
        );
    }
}

/// The highest blade amplitude of a point [m].
fn largest(pt: &HbPoint, blades: usize) -> f64 {
    pt.point.amp_m[..blades].iter().copied().fold(0.0, f64::max)
}

#[test]
fn each_tracked_peak_is_the_maximum_of_a_fine_scan_of_the_balance() {
    // Brute force at five slip forces of one damper curve, off any round grid: the first the
    // seed of the curve's peak branch, the others that branch continued in Ft. At each, the
    // whole curve traced by continuation, then 400 fixed-frequency solutions between the
    // highest point's neighbours; the tracked peak is within 1e-6 of the scan's highest. At
    // 4096 samples a period: at the default 1024 the Jenkins balance's response ripples by
    // ~3e-6 along the frequency (its stick → slip anchored at a sampled reversal), and the
    // tracked extremum (the zero of the slope over ±0.02 bandwidths) sits below the ripple's
    // crests by that much.
    let base = jenkins_ring(&[("samples", "4096")]);
    let curve = spec(base.clone(), "ft=0.37:7.37:0.44", 0)
        .run(&|| {})
        .unwrap();
    assert!(curve.tracked);
    for i in [0, 1, 2, 5, 15] {
        let got = &curve.points[i].peak;
        let v = curve.points[i].value;
        let mut p = base.clone();
        p.set("ft", &v.to_string()).unwrap();
        let hb = Hb::new(&p, HbSettings::of(&p)).unwrap().without_stability();
        let solver = hb.clone();
        let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
        let i = (0..pts.len())
            .max_by(|&a, &b| largest(&pts[a], 24).total_cmp(&largest(&pts[b], 24)))
            .unwrap();
        let (lo, hi) = (&pts[i.saturating_sub(1)], &pts[(i + 1).min(pts.len() - 1)]);
        let (f0, f1) = (lo.point.f_hz, hi.point.f_hz);
        let mut guess = lo.coefficients.clone();
        let mut best = largest(&pts[i], 24);
        let mut f_best = pts[i].point.f_hz;
        for j in 0..=400 {
            let f = f0 + (f1 - f0) * j as f64 / 400.0;
            let q = solver.solve_point(&guess, f).expect("a scan point");
            if largest(&q, 24) > best {
                (best, f_best) = (largest(&q, 24), f);
            }
            guess = q.coefficients;
        }
        assert!(
            (got.peak_m / best - 1.0).abs() < 1e-6,
            "ft {v}: peak {} vs the scan's {best}",
            got.peak_m
        );
        assert!(
            (got.f_hz - f_best).abs() < 2.0 * (f1 - f0) / 400.0 + 1e-3,
            "ft {v}: at {} Hz vs the scan's {f_best} Hz",
            got.f_hz
        );
    }
}

/// The steady amplitude |X_j| of each blade of a linear couple joined by a spring `k_link`
/// between the blades, at `f_hz`: the 2×2 complex solve of (K − ω²M + iωC)·X = F.
fn linked_couple_amplitudes(p: &Params, k_link: f64, f_hz: f64) -> [f64; 2] {
    let system = blade_couple::model::topology::build(p);
    let (m, c, mut k) = system.linear_matrices();
    k[(0, 0)] += k_link;
    k[(1, 1)] += k_link;
    k[(0, 1)] -= k_link;
    k[(1, 0)] -= k_link;
    let mut f = vec![(0.0, 0.0); 2];
    for g in &system.forcing {
        let (co, si) = g.cos_sin_delay();
        f[g.body].0 += g.amplitude_n * co;
        f[g.body].1 -= g.amplitude_n * si;
    }
    let x = complex_solve(&m, &c, &k, &f, 2.0 * PI * f_hz);
    [x[0].0.hypot(x[0].1), x[1].0.hypot(x[1].1)]
}

/// The local maxima of blade `j`'s amplitude of the linked couple over a fine frequency grid.
fn maxima_of_linked(p: &Params, k_link: f64, j: usize, (f0, f1): (f64, f64)) -> usize {
    let n = 200_000;
    let a: Vec<f64> = (0..=n)
        .map(|i| linked_couple_amplitudes(p, k_link, f0 + (f1 - f0) * i as f64 / n as f64)[j])
        .collect();
    (1..n)
        .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
        .count()
}

#[test]
fn a_fold_of_the_peak_curve_is_where_a_second_maximum_appears_in_closed_form() {
    // A couple whose Jenkins contact never slips (Ft = 10 kN) is two blades joined by a spring
    // kt; excited a quarter period apart (ratio 0.25) both modes respond, and as kt grows the
    // second blade's single resonance maximum splits: a second maximum appears with a minimum
    // between (a fold of the peak curve). Its kt, located by the damper curve from a grid of
    // step 10, against the linear closed form's: the kt where blade 2's amplitude over a fine
    // frequency grid (0.1 mHz) first has two maxima, by bisection.
    let base = params(&[
        ("model", "direct"),
        ("law", "jenkins"),
        ("ft", "10000"),
        ("ratio", "0.25"),
        ("f_start", "112"),
        ("f_end", "114"),
    ]);
    let curve = spec(base.clone(), "kt=1:200:10", 0).run(&|| {}).unwrap();
    assert!(curve.tracked);
    let folds: Vec<_> = curve.folds.iter().filter(|f| f.blade == 1).collect();
    assert_eq!(folds.len(), 1, "{:?}", curve.folds);
    let fold = folds[0];
    assert!(fold.appears);
    let band = (112.5, 112.65);
    let (mut lo, mut hi) = (41.0, 71.0);
    assert_eq!(maxima_of_linked(&base, lo, 1, band), 1);
    assert_eq!(maxima_of_linked(&base, hi, 1, band), 2);
    for _ in 0..14 {
        let mid = 0.5 * (lo + hi);
        if maxima_of_linked(&base, mid, 1, band) == 2 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    assert!(
        (fold.value - hi).abs() < 0.01,
        "fold at kt {} vs the closed form's {hi}",
        fold.value
    );
    // Either side of it the curve holds one maximum of blade 2 below and two above: the
    // larger peak is continuous, so the damper curve has no jump there.
    let peaks: Vec<f64> = curve.points.iter().map(|p| p.peak.peak_m).collect();
    for (pt, &peak) in curve.points.iter().zip(&peaks) {
        let kt = pt.value;
        let want = (0..=20_000)
            .map(|i| linked_couple_amplitudes(&base, kt, 112.0 + 2.0 * i as f64 / 20_000.0))
            .map(|a| a[0].max(a[1]))
            .fold(0.0, f64::max);
        assert!(
            (peak / want - 1.0).abs() < 1e-6,
            "kt {kt}: {peak} vs {want}"
        );
    }
}

#[test]
fn the_optimum_is_a_minimum_between_the_grid_values() {
    // On the ring-damper wheel the peak falls with Ft while the contacts slide, and rises
    // again as they stick: the refined optimum is lower than every grid value and than the
    // peaks a little either side of it.
    let base = jenkins_ring(&[]);
    let s = spec(base.clone(), "ft=0:3:0.5", 0);
    let curve = s.run(&|| {}).unwrap();
    let o = &curve.optimum;
    assert!(o.refined);
    assert!(o.value > 0.5 && o.value < 1.5, "optimum at ft {}", o.value);
    for pt in &curve.points {
        assert!(o.peak.peak_m <= pt.peak.peak_m, "ft {}", pt.value);
    }
    for side in [-0.02, 0.02] {
        let v = o.value + side;
        let near = spec(base.clone(), &format!("ft={v}:{}:1", v + 1.0), 0)
            .run(&|| {})
            .unwrap();
        assert!(
            near.points[0].peak.peak_m > o.peak.peak_m,
            "ft {v}: {} not above the optimum's {}",
            near.points[0].peak.peak_m,
            o.peak.peak_m
        );
    }
}

#[test]
fn mistuned_samples_give_the_distribution_at_each_value() {
    // The same eight wheels at each value (the mistuning study's seeds): AF statistics about the
    // tuned peak, ordered mean <= p95 <= max; the tuned curve is the wheel without mistuning.
    let tuned = spec(jenkins_ring(&[]), "ft=0.5:1.5:0.5", 0)
        .run(&|| {})
        .unwrap();
    let curve = spec(jenkins_ring(&[("mistuning", "0.03")]), "ft=0.5:1.5:0.5", 8)
        .run(&|| {})
        .unwrap();
    for (a, b) in tuned.points.iter().zip(&curve.points) {
        assert_eq!(a.peak, b.peak, "the tuned peak at ft {}", a.value);
        let s = b.mistuned.as_ref().expect("samples solved");
        assert_eq!(s.samples, 8);
        assert_eq!(b.failed, 0);
        assert!(s.mean <= s.p95 && s.p95 <= s.max, "ft {}", b.value);
        assert!(
            s.max > 1.0,
            "ft {}: some mistuned wheel above the tuned peak",
            b.value
        );
    }
    let (v, p95) = curve.mistuned_optimum().unwrap();
    assert!(curve.points.iter().any(|p| p.value == v));
    assert!(p95 > 0.0);
}

#[test]
fn the_command_prints_the_answer_and_writes_the_csv_and_the_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ft.csv");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args(["damper", "--vary", "ft=0:2:0.5", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "{stderr}");
    assert!(stdout.starts_with("optimum: ft = "), "{stdout}");
    assert!(
        stdout.contains("free (ft = 0): peak 14.1421 mm"),
        "{stdout}"
    );
    assert!(stderr.contains("wrote"), "{stderr}");
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("ft,peak_m,f_hz,blade,stable,multiplier,event")
    );
    assert_eq!(lines.count(), 5);
    let svg = std::fs::read_to_string(dir.path().join("ft.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("optimum"));
    // To standard output: the CSV alone there, the answer on standard error, no figure.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args(["damper", "--vary", "ft=0:2:0.5", "--out", "-"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(String::from_utf8_lossy(&o.stdout), csv);
    assert!(String::from_utf8_lossy(&o.stderr).starts_with("optimum: ft = "));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn a_whole_number_key_is_taken_on_its_grid() {
    // The engine order of a linear ring with disk springs (kc = 400 N/m): each eo its closed
    // form; the lowest peak is the stiffest mode's, eo = N/2, and is not refined between
    // whole numbers.
    let base = jenkins_ring(&[
        ("ft", "0"),
        ("kc", "400"),
        ("blades", "12"),
        ("f_end", "120"),
    ]);
    let curve = spec(base.clone(), "eo=1:8:1", 0).run(&|| {}).unwrap();
    for pt in &curve.points {
        let mut p = base.clone();
        p.set("eo", &pt.value.to_string()).unwrap();
        let (f, peak) = ring_peak(&p, 400.0);
        assert!(
            (pt.peak.peak_m / peak - 1.0).abs() < 1e-9,
            "eo {}",
            pt.value
        );
        assert!((pt.peak.f_hz - f).abs() < 1e-6, "eo {}", pt.value);
    }
    let o = &curve.optimum;
    assert_eq!(o.value, 6.0);
    assert!(!o.refined && !o.at_end);
}

#[test]
fn a_chain_s_peak_is_its_end_blade_s_tracked_on_every_blade() {
    // An open chain's blades do not move alike: its end blades (one neighbour each) rise
    // highest once friction binds the rest. The tracked curve follows every blade's maxima, so
    // each value's peak is the one a fresh search over the whole envelope finds (blade and
    // amplitude, to the Jenkins ripple at 4096 samples).
    use blade_couple::report::mistuning::peak::peak_as_set;
    let mut base = blade_couple::preset::Preset::load("chain", &[])
        .unwrap()
        .base;
    base.set("samples", "4096").unwrap();
    let curve = spec(base.clone(), "ft=0.25:1.75:0.5", 0)
        .run(&|| {})
        .unwrap();
    assert!(curve.tracked);
    for pt in &curve.points {
        let mut p = base.clone();
        p.set("ft", &pt.value.to_string()).unwrap();
        let searched = peak_as_set(&p).unwrap();
        assert_eq!(pt.peak.blade, searched.blade, "ft {}", pt.value);
        assert!(
            (pt.peak.peak_m / searched.peak_m - 1.0).abs() < 1e-6,
            "ft {}: {} vs {}",
            pt.value,
            pt.peak.peak_m,
            searched.peak_m
        );
    }
}
