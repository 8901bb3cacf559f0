//! The damper curve (`blade-couple damper`): the resonance peak against a parameter, checked
//! against closed forms (linear rings, the free and the stuck limits) and against a brute-force
//! scan of the harmonic balance at values off the axis's grid.

use std::f64::consts::PI;

use blade_couple::model::Params;
use blade_couple::model::samples::{linear_peak_hz, linear_peak_m};
use blade_couple::report::damper::{DamperSpec, STUCK_FT_N};
use blade_couple::report::map::parse_axis;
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
fn each_peak_is_the_maximum_of_a_fine_scan_of_the_balance() {
    // Brute force at five slip forces off the axis's grid: the whole curve traced by
    // continuation, then 400 fixed-frequency solutions between the highest point's neighbours;
    // the damper curve's peak is at least the scan's highest and within 1e-6 of it. At 4096
    // samples a period: at the default 1024 the Jenkins balance's response ripples by ~3e-6
    // along the frequency (its stick → slip anchored at a sampled reversal), so a fine scan
    // finds ripple crests that high above a smooth maximum.
    let base = jenkins_ring(&[("samples", "4096")]);
    let values = [0.37, 0.81, 1.13, 2.6, 7.3];
    for v in values {
        let curve = spec(base.clone(), &format!("ft={v}:{}:1", v + 1.0), 0)
            .run(&|| {})
            .unwrap();
        let got = &curve.points[0].peak;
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
        for j in 0..=400 {
            let f = f0 + (f1 - f0) * j as f64 / 400.0;
            let q = solver.solve_point(&guess, f).expect("a scan point");
            best = best.max(largest(&q, 24));
            guess = q.coefficients;
        }
        assert!(
            got.peak_m >= best * (1.0 - 1e-9),
            "ft {v}: peak {} below the scan's {best}",
            got.peak_m
        );
        assert!(
            (got.peak_m / best - 1.0).abs() < 1e-6,
            "ft {v}: peak {} vs the scan's {best}",
            got.peak_m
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
    assert_eq!(lines.next(), Some("ft,peak_m,f_hz,blade,stable,multiplier"));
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
