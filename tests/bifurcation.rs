//! Bifurcations located on harmonic-balance curves, checked against what defines them: at a
//! fold the periodic solutions end (two on one side, none on the other, their distance
//! growing like the square root of the distance in frequency); at a Neimark–Sacker point the
//! multipliers of the time integrator's monodromy, independent of Hill's method, cross the unit
//! circle as a complex pair of the angle Hill's gives.

use std::f64::consts::TAU;

use blade_couple::model::Params;
use blade_couple::model::topology;
use blade_couple::sim::hb::bifurcation::REAL_ANGLE;
use blade_couple::sim::hb::{Bifurcation, Hb, HbPoint, HbSettings, stability};

fn params(sets: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in sets {
        p.set(k, v).unwrap();
    }
    p.validate().unwrap();
    p
}

/// The anti-phase couple with friction that falls steeply with the sliding speed (atan law,
/// vr 0.02 m/s, rise −2 s/m, Ft 1 N): its curve folds twice on each side of the resonance,
/// and between the folds the resonance loses stability at four Neimark–Sacker points.
fn falling() -> Params {
    params(&[
        ("law", "atan"),
        ("vr", "0.02"),
        ("rise", "-2"),
        ("ratio", "0.5"),
        ("ft", "1"),
        ("f_start", "110"),
        ("f_end", "116"),
    ])
}

fn curve(p: &Params) -> Vec<HbPoint> {
    Hb::new(p, HbSettings::of(p))
        .unwrap()
        .map(|r| r.unwrap())
        .collect()
}

/// The nearest points before and after `i` that are no bifurcation.
fn neighbours(pts: &[HbPoint], i: usize) -> (&HbPoint, &HbPoint) {
    let before = pts[..i].iter().rev().find(|q| q.bifurcation.is_none());
    let after = pts[i + 1..].iter().find(|q| q.bifurcation.is_none());
    (before.unwrap(), after.unwrap())
}

/// The coefficients a fraction `s` of the way from `from` to `to`.
fn towards(from: &[f64], to: &[f64], s: f64) -> Vec<f64> {
    from.iter().zip(to).map(|(a, b)| a + s * (b - a)).collect()
}

#[test]
fn at_each_fold_the_periodic_solutions_end() {
    let p = falling();
    let pts = curve(&p);
    let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
    let folds: Vec<usize> = (0..pts.len())
        .filter(|&i| pts[i].bifurcation == Some(Bifurcation::Fold))
        .collect();
    assert_eq!(folds.len(), 4, "folds at {:?}", folds);
    for &i in &folds {
        let fold = &pts[i];
        let f = fold.point.f_hz;
        let (before, after) = neighbours(&pts, i);
        // Both neighbours lie on one side of the fold: its frequency is their extremum.
        let side = (before.point.f_hz - f).signum();
        assert_eq!(side, (after.point.f_hz - f).signum(), "fold at {f} Hz");
        // Two solutions at δ inside, found from the fold towards each neighbour by the square
        // root of the distance: their amplitudes part like √δ.
        let split = |delta: f64| -> (HbPoint, HbPoint) {
            let at = |nb: &HbPoint| {
                let s = (delta / (nb.point.f_hz - f).abs()).sqrt();
                let guess = towards(&fold.coefficients, &nb.coefficients, s);
                hb.solve_point(&guess, f + side * delta).unwrap()
            };
            (at(before), at(after))
        };
        let gap = |delta: f64| {
            let (x, y) = split(delta);
            (x.point.amp_m[0] - y.point.amp_m[0]).abs()
        };
        // gap²/δ is the fold's curvature, the same at every δ, if the fold is where it is said
        // to be: a fold ε off would give (δ + ε)/δ times it (δ down to 1e-10 of f: ε < 1e-11).
        let deltas = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
        let gaps: Vec<f64> = deltas.iter().map(|d| gap(d * f)).collect();
        let mut curvature: Vec<f64> = (gaps.iter().zip(&deltas)).map(|(g, d)| g * g / d).collect();
        let a = fold.point.amp_m[0];
        assert!(
            gaps[5] > 1e-6 * a,
            "fold at {f} Hz: the two solutions coincide ({gaps:?})"
        );
        curvature.sort_by(f64::total_cmp);
        let median = 0.5 * (curvature[2] + curvature[3]);
        for (d, g) in deltas.iter().zip(&gaps) {
            assert!(
                (g * g / d / median - 1.0).abs() < 0.1,
                "fold at {f} Hz: gap {g:e} at δ = {d:e} f, gaps {gaps:?}"
            );
        }
        let g8 = gaps[3];
        // And none near it at δ outside: Newton from the fold either fails or leaves.
        let outside = hb.solve_point(&fold.coefficients, f - side * 1e-8 * f);
        if let Some(q) = outside {
            assert!(
                (q.point.amp_m[0] - a).abs() > 10.0 * g8,
                "fold at {f} Hz: a solution beyond it at {} m",
                q.point.amp_m[0]
            );
        }
        // A saddle-node: the real multiplier +1 (Hill's, to its accuracy near the crossing).
        assert!(
            fold.multiplier.ln().abs() < 2e-4,
            "fold at {f} Hz: |mu| {}",
            fold.multiplier
        );
        assert!(fold.multiplier_angle_rad < REAL_ANGLE, "fold at {f} Hz");
    }
}

#[test]
fn neimark_sacker_points_are_where_the_integrated_monodromy_leaves_the_unit_circle() {
    // (More harmonics and samples than the defaults: the integrated monodromy follows the true
    // dynamics, and the balance's truncation moves |μ| by ~1e-4, as much as the inner NS
    // points' |μ| changes within 0.01 Hz.)
    let mut p = falling();
    p.set("harmonics", "15").unwrap();
    p.set("samples", "4096").unwrap();
    let pts = curve(&p);
    let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
    let system = topology::build(&p);
    let ns: Vec<&HbPoint> = pts
        .iter()
        .filter(|q| q.bifurcation == Some(Bifurcation::NeimarkSacker))
        .collect();
    assert_eq!(ns.len(), 4, "NS at {:?}", ns.iter().map(|q| q.point.f_hz));
    // The time integrator's monodromy (finite differences of event-driven runs), on the curve.
    let integrated = |q: &HbPoint| {
        let w = TAU * q.point.f_hz;
        let (y0, v0, g0) = hb.state_at_zero(&q.coefficients, q.point.f_hz);
        stability::leading_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / 4.0).unwrap()
    };
    for q in ns {
        let f = q.point.f_hz;
        let at_ns = integrated(q);
        let lo = integrated(&hb.solve_point(&q.coefficients, f - 0.05).unwrap());
        let hi = integrated(&hb.solve_point(&q.coefficients, f + 0.05).unwrap());
        assert!(
            lo.modulus.ln() * hi.modulus.ln() < 0.0,
            "NS at {f} Hz: integrated |mu| {} and {} 0.05 Hz either side",
            lo.modulus,
            hi.modulus
        );
        assert!(
            at_ns.modulus.ln().abs() < 1e-3,
            "NS at {f} Hz: {}",
            at_ns.modulus
        );
        assert!(
            (at_ns.angle_rad - q.multiplier_angle_rad).abs() < 5e-4,
            "NS at {f} Hz: angle {} integrated, {} by Hill",
            at_ns.angle_rad,
            q.multiplier_angle_rad
        );
        assert!(q.multiplier_angle_rad > 10.0 * REAL_ANGLE);
    }
}
