//! A tuned wheel's stability per wave number (Hill's method on one sector, sim::hb::hill)
//! against independent truth: the whole wheel's Hill problem (the same linearisation, not
//! split), the whole wheel's monodromy of the event-driven integrator (the nonlinear dynamics,
//! no harmonics), and the closed form of a linear wheel.

use std::f64::consts::TAU;

use blade_couple::model::system::System;
use blade_couple::model::{Params, topology};
use blade_couple::sim::hb::aft::Aft;
use blade_couple::sim::hb::bloch::Split;
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings, hill, rigid, stability};
use nalgebra::Complex;

fn ring(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    p.set("model", "ring").unwrap();
    for (k, v) in pairs {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

/// The HB points of `p`'s curve at `fs` [Hz] (each solved alone), with the balance.
fn points(p: &Params, fs: &[f64]) -> Vec<(HbPoint, blade_couple::sim::hb::balance::Balance)> {
    fs.iter()
        .map(|f| {
            let mut q = p.clone();
            q.set("f_start", &f.to_string()).unwrap();
            q.set("f_end", &f.to_string()).unwrap();
            let hb = Hb::new(&q, HbSettings::of(&q)).unwrap();
            let balance = hb.balance().clone();
            (hb.map(|r| r.unwrap()).next().unwrap(), balance)
        })
        .collect()
}

/// Every multiplier modulus of the wheel from its wave numbers: p = 0 … N/2, and for
/// 0 < p < N/2 the conjugates (wave number N − p) once more. Sorted.
fn wheel_moduli(blocks: &[(usize, Vec<Complex<f64>>)], n: usize, period: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for (p, ls) in blocks {
        let copies = if *p == 0 || 2 * p == n { 1 } else { 2 };
        for l in ls {
            out.extend(std::iter::repeat_n((l.re * period).exp(), copies));
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

#[test]
fn per_wave_number_hill_is_the_whole_wheel_s_hill() {
    // The split is exact: the 8-blade wheel's 16 multipliers from 5 one-sector problems equal
    // those of the whole wheel's Hill problem (8 bodies, not split), sorted, for a smooth law
    // and a falling one, on shroud and element wheels, at frequencies off any grid.
    for (coupling, law) in [
        ("shroud", &[("law", "tanh"), ("vr", "0.02")][..]),
        (
            "shroud",
            &[("law", "atan"), ("vr", "0.05"), ("rise", "-1")][..],
        ),
        ("element", &[("law", "tanh"), ("vr", "0.02")][..]),
    ] {
        let mut pairs = vec![
            ("blades", "8"),
            ("eo", "3"),
            ("kc", "400"),
            ("coupling", coupling),
        ];
        pairs.extend_from_slice(law);
        let p = ring(&pairs);
        let system = topology::build(&p);
        for (q, balance) in points(&p, &[112.37, 113.91, 115.23]) {
            let w = TAU * q.point.f_hz;
            let x = balance.expand(&q.coefficients);
            let k = 7;
            let split = hill::exponents(&system, balance.aft(), &x, w, k, true).unwrap();
            assert_eq!(split.len(), 5);
            let whole = hill::exponents(&system, balance.aft(), &x, w, k, false).unwrap();
            let period = TAU / w;
            let n_dof = system.dof();
            let a = wheel_moduli(&split, 8, period);
            let b = wheel_moduli(&whole, 1, period);
            assert_eq!(a.len(), 2 * n_dof);
            assert_eq!(b.len(), 2 * n_dof);
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!(
                    (x - y).abs() < 1e-6,
                    "{coupling} {law:?} at {:.2} Hz, multiplier {i}: split {x:.9}, whole {y:.9}",
                    q.point.f_hz
                );
            }
            // The point reports the largest of them, with its wave number.
            let top = a.last().unwrap();
            assert!(
                (q.multiplier - top).abs() < 1e-12,
                "{} vs {top}",
                q.multiplier
            );
            assert!(q.wave_offset.is_some_and(|p| p <= 4));
        }
    }
}

#[test]
fn a_linear_wheel_s_exponents_are_its_travelling_waves() {
    // Without friction every wave number w is a damped oscillator of ω_w² = (k + 2kc(1 −
    // cos 2πw/N))/m: exponents −b/2m ± i·ω_d(w). Block p holds the waves eo − p (seen at
    // harmonic +1) and eo + p (at −1): its two physical exponents are −b/2m + i(ω_d(eo − p) − ω)
    // and −b/2m − i(ω_d(eo + p) − ω). Closed form, on a 24-blade wheel at eo = 5.
    let p = ring(&[
        ("blades", "24"),
        ("eo", "5"),
        ("kc", "300"),
        ("law", "tanh"),
        ("vr", "0.02"),
        ("ft", "0"),
    ]);
    let system = topology::build(&p);
    let (m, k, b, kc) = (0.2, 1e5, 0.1, 300.0);
    let n = 24usize;
    let omega_d = |w: i64| {
        let phi = TAU * w as f64 / n as f64;
        let w2 = (k + 2.0 * kc * (1.0 - phi.cos())) / m;
        (w2 - (b / (2.0 * m)).powi(2)).sqrt()
    };
    let aft = Aft::new(7, 256).unwrap();
    let zero = vec![vec![0.0; 8]; system.dof()];
    for f in [111.3, 112.9, 114.4] {
        let w = TAU * f;
        let blocks = hill::exponents(&system, &aft, &zero, w, 7, true).unwrap();
        assert_eq!(blocks.len(), 13);
        for (pw, ls) in &blocks {
            let pw = *pw as i64;
            let mut want = [omega_d(5 - pw) - w, -(omega_d(5 + pw) - w)];
            want.sort_by(f64::total_cmp);
            let mut got: Vec<f64> = ls.iter().map(|l| l.im).collect();
            got.sort_by(f64::total_cmp);
            for l in ls {
                assert!((l.re + b / (2.0 * m)).abs() < 1e-9, "p {pw}: Re {}", l.re);
            }
            for (g, e) in got.iter().zip(&want) {
                assert!((g - e).abs() < 1e-7 * w, "p {pw} at {f} Hz: Im {g} vs {e}");
            }
        }
    }
}

#[test]
fn per_wave_number_hill_is_the_whole_wheel_s_integrated_monodromy() {
    // The nonlinear dynamics, integrated over one period with every body perturbed (no
    // harmonics, no Bloch split), on 8- and 24-blade wheels with smooth and falling friction
    // and on the friction-element wheel: the largest multiplier agrees to the integration's
    // error (taken at dt/16) and Hill's truncation at K = H = 7. The light element (10 g) on
    // the steep slope is the least smooth case: at 114.63 Hz (0.24 mm, mostly sticking) its
    // multiplier moves by 2.8e-4 from K = 7 to K = 31 and by 6e-5 from H = 7 to H = 15 (0.9533
    // to 0.9536, the integration 0.95345), far below any verdict's margin.
    for (blades, eo, coupling, law, tol) in [
        (
            "8",
            "3",
            "shroud",
            &[("law", "tanh"), ("vr", "0.05")][..],
            2e-5,
        ),
        (
            "8",
            "3",
            "shroud",
            &[("law", "atan"), ("vr", "0.05"), ("rise", "-1")][..],
            2e-5,
        ),
        (
            "24",
            "6",
            "shroud",
            &[("law", "atan"), ("vr", "0.05"), ("rise", "-1")][..],
            2e-5,
        ),
        (
            "8",
            "3",
            "element",
            &[("law", "tanh"), ("vr", "0.02")][..],
            3e-4,
        ),
    ] {
        let mut pairs = vec![
            ("blades", blades),
            ("eo", eo),
            ("kc", "400"),
            ("coupling", coupling),
        ];
        pairs.extend_from_slice(law);
        let p = ring(&pairs);
        let system = topology::build(&p);
        for (q, balance) in points(&p, &[113.17, 114.63]) {
            let w = TAU * q.point.f_hz;
            let (y0, v0, g0) = balance.state_at_zero(&q.coefficients, w);
            let integrated =
                stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / 16.0).unwrap();
            assert!(
                (q.multiplier - integrated).abs() < tol,
                "{blades} blades {coupling} {law:?} at {:.2} Hz: per wave number {:.7} (p = \
                 {:?}), integrated {integrated:.7}",
                q.point.f_hz,
                q.multiplier,
                q.wave_offset
            );
        }
    }
}

/// The wheel `pairs` in phase (eo = 0) at each of `fs` [Hz]: neutral and stable, its motion's
/// multiplier the bare blades' e^{−bT/2m} (b/2m = 0.25/s) to the spectral radius's 1e-6
/// (Gelfand's squarings over many multipliers of one modulus).
fn in_phase_is_neutral_with_the_bare_decay(pairs: &[(&str, &str)], fs: &[f64]) {
    let mut all = vec![("eo", "0")];
    all.extend_from_slice(pairs);
    for (q, _) in points(&ring(&all), fs) {
        let f = q.point.f_hz;
        let bare = (-0.25 / f).exp();
        assert!(q.neutral && q.stable == Some(true), "{pairs:?} at {f} Hz");
        assert!(
            (q.multiplier - bare).abs() < 1e-6,
            "{pairs:?} at {f} Hz: {} vs {bare}",
            q.multiplier
        );
    }
}

#[test]
fn a_jenkins_wheel_whose_shrouds_never_slip_is_neutral_with_the_bare_blades_decay() {
    // In phase (eo = 0) the shrouds never move relative to each other: every contact stays
    // stuck, and its slider may sit anywhere (a multiplier 1 by structure, not a sign of
    // stability or its loss). Set aside, the motion's multiplier is the bare blades' e^{−bT/2m}
    // (the stuck springs add no damping), and the verdict is neutral. Where the shrouds slip
    // (eo = 3 at resonance) nothing is set aside.
    in_phase_is_neutral_with_the_bare_decay(
        &[("blades", "8"), ("law", "jenkins"), ("kt", "2000")],
        &[112.31, 112.77, 113.9],
    );
    let p = ring(&[
        ("blades", "8"),
        ("eo", "3"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("f_start", "112.9"),
        ("f_end", "112.9"),
    ]);
    let q = Hb::new(&p, HbSettings::of(&p))
        .unwrap()
        .map(|r| r.unwrap())
        .next()
        .unwrap();
    assert!(!q.neutral && q.stable == Some(true));
    assert!(q.multiplier < 1.0);
}

#[test]
fn a_rigid_stick_wheel_s_exact_monodromy_is_its_integrated_monodromy() {
    // Coulomb shrouds with true stick, the wheel solved on one sector (the cyclic reduction):
    // the exact switching monodromy of the whole wheel, its contacts' forces turned from the
    // sector's, against the event-driven integrator's monodromy at dt/16 (no harmonics, no
    // switches found between samples by the method under test). eo = 3 on 8 blades turns by
    // whole samples; eo = 5 on 24 blades does not (5·256/24 samples a sector), where the march
    // settles the contacts' modes over a period first. Through gross slip, stick–slip and
    // the peak, at frequencies off any grid. (They differ by 3–4e-7: the balance at H = 7.)
    // eo = 2 on 8 blades and eo = 6 on 24 are split into 2 and 6 Bloch waves of a 4-blade
    // cell (sim::hb::bloch), on whole samples.
    for (blades, eo, fs, on_whole_samples) in [
        ("8", "3", &[111.93, 112.41, 112.77, 113.38][..], true),
        ("24", "5", &[112.07, 112.63, 113.21][..], false),
        ("8", "2", &[111.87, 112.52, 113.06][..], true),
        ("24", "6", &[112.18, 112.71, 113.29][..], true),
    ] {
        let p = ring(&[
            ("blades", blades),
            ("eo", eo),
            ("coupling", "shroud"),
            ("law", "coulomb"),
            ("ft", "0.3"),
            ("kc", "200"),
        ]);
        let system = topology::build(&p);
        for (q, balance) in points(&p, fs) {
            let w = TAU * q.point.f_hz;
            let x = &q.coefficients;
            let (forces, on_samples) = balance
                .contact_forces_at_start(&balance.evaluate(x, w).force_n)
                .unwrap();
            assert_eq!(on_samples, on_whole_samples, "{blades} blades eo {eo}");
            let (exact, stuck) = rigid::motion_multiplier(
                &Split::new(&system, &balance.expand(x)),
                balance.march_aft(),
                &forces,
                w,
                !on_samples,
            )
            .unwrap_or_else(|| {
                panic!("{blades} blades at {} Hz: no exact monodromy", q.point.f_hz)
            });
            let exact = exact.modulus;
            assert_eq!(stuck, 0, "{blades} blades at {} Hz", q.point.f_hz);
            // The point's verdict is this monodromy's.
            assert_eq!(
                q.multiplier, exact,
                "{blades} blades at {} Hz",
                q.point.f_hz
            );
            let (y0, v0, g0) = balance.state_at_zero(x, w);
            let integrated =
                stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / 16.0).unwrap();
            assert!(
                (exact - integrated).abs() < 1e-6,
                "{blades} blades eo {eo} at {:.3} Hz ({:.2} mm): exact {exact:.7}, integrated \
                 {integrated:.7}",
                q.point.f_hz,
                q.point.amp_m.iter().fold(0.0f64, |a, &b| a.max(b)) * 1e3,
            );
        }
    }
}

#[test]
fn a_rigid_stick_wheel_in_phase_is_neutral_with_the_bare_blades_decay() {
    // eo = 0: the shrouds never move relative to each other, a closed ring of stuck contacts
    // (one constraint more than independent ones: their forces are not determined, the
    // least-norm ones are taken). Each keeps its offset (a multiplier 1 by structure, set
    // aside), and the glued blades decay as e^{−bT/2m}.
    in_phase_is_neutral_with_the_bare_decay(
        &[("blades", "24"), ("law", "coulomb"), ("ft", "0.3")],
        &[112.23, 112.68, 113.5],
    );
}

/// `system` with one body's mass nudged to the next float: no tuned wheel any more, so its
/// monodromy is the whole wheel's, about the same motion.
fn nudged(system: &System) -> System {
    let mut out = system.clone();
    let m = &mut out.bodies[1].mass_kg;
    *m = f64::from_bits(m.to_bits() + 1);
    out
}

#[test]
fn a_split_wheel_s_exact_monodromy_is_the_whole_wheel_s() {
    // The Bloch waves of a cell of sectors (sim::hb::bloch: the motion repeats every
    // N/gcd(eo, N) sectors), each followed over T/c and turned back onto itself (sector s + a
    // moves as sector s a c-th of a period later), against the same exact switching
    // monodromy of the whole wheel over the whole period, which a wheel nudged out of tuning
    // by one float of one mass gets: rigid stick and Jenkins, shroud and friction-element
    // wheels, 2 to 4 waves of 3- and 4-sector cells, through slip, stick–slip and the peak, off
    // any grid. They agree to 2e-9. The Jenkins element wheel is taken at 4096 samples: its
    // stick → slip instants are located from the sampled reversal (the force's anchor), so
    // the whole wheel's sectors, sampled at other phases of their motion, switch a little
    // unlike their turned images: 3.3e-8 apart at 1024 samples, 1.1e-9 at 4096 (it falls as
    // the samples squared, the turn's own error does not).
    use blade_couple::sim::hb::switching;
    for (blades, eo, coupling, law, waves, samples) in [
        ("8", "2", "shroud", "coulomb", 2, "1024"),
        ("12", "3", "shroud", "coulomb", 3, "1024"),
        ("12", "4", "element", "coulomb", 4, "1024"),
        ("8", "2", "shroud", "jenkins", 2, "1024"),
        ("12", "4", "element", "jenkins", 4, "4096"),
    ] {
        let p = ring(&[
            ("blades", blades),
            ("eo", eo),
            ("coupling", coupling),
            ("law", law),
            ("kt", "2000"),
            ("ft", "0.3"),
            ("kc", "200"),
            ("samples", samples),
        ]);
        let system = topology::build(&p);
        let whole_system = nudged(&system);
        let mut judged = 0;
        for (q, balance) in points(&p, &[111.93, 112.52, 112.77, 113.38]) {
            let w = TAU * q.point.f_hz;
            let x = balance.expand(&q.coefficients);
            let split = Split::new(&system, &x);
            let whole = Split::new(&whole_system, &x);
            assert_eq!((split.count(), whole.count()), (waves, 1));
            let (a, b) = if law == "jenkins" {
                (
                    switching::motion_multiplier(&split, balance.aft(), w),
                    switching::motion_multiplier(&whole, balance.aft(), w),
                )
            } else {
                let (forces, on) = balance
                    .contact_forces_at_start(&balance.evaluate(&q.coefficients, w).force_n)
                    .unwrap();
                (
                    rigid::motion_multiplier(&split, balance.march_aft(), &forces, w, !on),
                    rigid::motion_multiplier(&whole, balance.march_aft(), &forces, w, !on),
                )
            };
            let ((a, stuck_a), (b, stuck_b)) = (
                a.unwrap_or_else(|| {
                    panic!("{blades} {coupling} {law} at {:.2} Hz: split", q.point.f_hz)
                }),
                b.unwrap_or_else(|| {
                    panic!("{blades} {coupling} {law} at {:.2} Hz: whole", q.point.f_hz)
                }),
            );
            assert_eq!(stuck_a > 0, stuck_b > 0);
            let (a, b) = (a.modulus, b.modulus);
            assert!(
                (a - b).abs() < 2e-9,
                "{blades} blades {coupling} {law} eo {eo} at {:.3} Hz: split {a:.12}, whole \
                 {b:.12}",
                q.point.f_hz
            );
            judged += 1;
        }
        assert_eq!(judged, 4);
    }
}

#[test]
fn a_120_blade_wheel_s_waves_are_its_whole_monodromy_at_the_peak() {
    // 30 waves of a 4-blade cell, each followed over a quarter period, against the whole
    // wheel's exact monodromy (240 states) at the rigid-stick peak, where dozens of
    // multipliers lie within 1e-11 of each other: a spectral radius from Gelfand's formula
    // alone was 3.5e-6 off there (and 1.3e-5 in |μ| = ρ(G)⁴).
    let p = ring(&[
        ("blades", "120"),
        ("eo", "30"),
        ("coupling", "shroud"),
        ("law", "coulomb"),
        ("ft", "0.3"),
        ("kc", "200"),
    ]);
    let system = topology::build(&p);
    for (q, balance) in points(&p, &[112.762]) {
        let w = TAU * q.point.f_hz;
        let x = balance.expand(&q.coefficients);
        let (forces, on) = balance
            .contact_forces_at_start(&balance.evaluate(&q.coefficients, w).force_n)
            .unwrap();
        let split = Split::new(&system, &x);
        assert_eq!(split.count(), 30);
        let waves = rigid::motion_multiplier(&split, balance.march_aft(), &forces, w, !on);
        let whole = Split::new(&nudged(&system), &x);
        let whole = rigid::motion_multiplier(&whole, balance.march_aft(), &forces, w, !on);
        let ((a, _), (b, _)) = (waves.unwrap(), whole.unwrap());
        let (a, b) = (a.modulus, b.modulus);
        assert!((a - b).abs() < 1e-9, "waves {a:.12}, whole {b:.12}");
        assert_eq!(q.multiplier, a);
    }
}
