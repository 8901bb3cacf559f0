//! Harmonic balance checked against independent truth: closed forms, the glued pair, the energy
//! balance per period, the stepped-sine steady state, finite differences.

use std::f64::consts::TAU;

use blade_couple::model::Params;
use blade_couple::model::samples::{
    anti_phase_coulomb_peak_m, linear_amplitude_m, locked_pair_amplitude_m,
};
use blade_couple::model::topology;
use blade_couple::sim::Steady;
use blade_couple::sim::hb::balance::Balance;
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};

fn params(sets: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in sets {
        p.set(k, v).unwrap();
    }
    p.validate().unwrap();
    p
}

fn curve(p: &Params, settings: HbSettings) -> Vec<HbPoint> {
    Hb::new(p, settings).unwrap().map(|r| r.unwrap()).collect()
}

#[test]
fn jacobian_matches_finite_differences() {
    for (model, law) in [
        ("direct", "tanh"),
        ("element", "atan"),
        ("direct", "coulomb"),
        ("element", "coulomb"),
        ("element", "modified"),
    ] {
        let p = params(&[
            ("model", model),
            ("law", law),
            ("vr", "0.3"),
            ("rise", "0.2"),
        ]);
        let b = Balance::new(&topology::build(&p), 5, 64).unwrap();
        let m = b.unknowns();
        // A state with some slip and some stick: the linear response plus a spread of harmonics.
        let omega = TAU * 112.4;
        let mut x = b.linear_guess(omega, false);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 1e-4 * ((i * 7 % 5) as f64 - 2.0) / (1 + i / 4) as f64;
        }
        let ev = b.evaluate(&x, omega);
        // Smooth laws: central differences. The stick laws are piecewise linear in Y (a sample
        // is stuck or slipping), so a one-sided difference that stays on one side is exact;
        // at a sample that changes side, one of the two one-sided differences still is.
        let stick = law == "coulomb";
        for col in 0..=m {
            let h = match (stick, col < m) {
                (false, true) => 1e-8,
                (false, false) => 1e-6,
                (true, true) => 1e-10,
                (true, false) => 1e-8,
            };
            let at = |d: f64| {
                let mut xs = x.clone();
                let mut w = omega;
                if col < m {
                    xs[col] += d;
                } else {
                    w += d;
                }
                b.evaluate(&xs, w).residual
            };
            let (rp, r0, rm) = (at(h), at(0.0), at(-h));
            for r in 0..m {
                let an = ev.jacobian[(r, col)];
                let close = |fd: f64| (fd - an).abs() <= 1e-4 * (1.0 + an.abs().max(fd.abs()));
                let central = (rp[r] - rm[r]) / (2.0 * h);
                let ok = close(central)
                    || (stick && (close((rp[r] - r0[r]) / h) || close((r0[r] - rm[r]) / h)));
                assert!(
                    ok,
                    "{model} {law}: dR{r}/dY{col}: analytic {an:e}, finite differences {central:e}"
                );
            }
        }
    }
}

#[test]
fn frictionless_curve_is_the_linear_closed_form_and_stable() {
    for model in ["direct", "element"] {
        let p = params(&[
            ("model", model),
            ("ft", "0"),
            ("m2", "0.21"),
            ("ratio", "0.7"),
        ]);
        let pts = curve(&p, HbSettings::default());
        assert!(pts.len() > 20, "{model}: {} points", pts.len());
        for q in &pts {
            let f = q.point.f_hz;
            for i in 0..2 {
                let exact =
                    linear_amplitude_m(p.mass_kg[i], p.stiffness_n_m[i], p.damping_ns_m[i], 1.0, f);
                let got = q.point.amp_m[i];
                assert!(
                    (got / exact - 1.0).abs() < 1e-6,
                    "{model} a{} at {f} Hz: {got:e} vs {exact:e}",
                    i + 1
                );
            }
            assert_eq!(
                q.stable,
                Some(true),
                "{model} at {f} Hz: multiplier {}",
                q.multiplier
            );
        }
    }
}
