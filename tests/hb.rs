//! Harmonic balance checked against independent truth: closed forms, the glued pair, the energy
//! balance per period, the stepped-sine steady state, finite differences.

use std::f64::consts::TAU;

use blade_couple::model::Params;
use blade_couple::model::samples::{
    anti_phase_coulomb_peak_m, den_hartog_amplitude_m, linear_amplitude_m, locked_pair_amplitude_m,
};
use blade_couple::model::topology;
use blade_couple::sim::Steady;
use blade_couple::sim::hb::balance::Balance;
use blade_couple::sim::hb::bloch::Split;
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};

mod setup;
use setup::{at, curve, params};

#[test]
fn jacobian_matches_finite_differences() {
    for (model, law, rise) in [
        ("direct", "tanh", "0.2"),
        ("element", "atan", "0.2"),
        ("direct", "coulomb", "0.2"),
        ("element", "coulomb", "0.2"),
        ("direct", "coulomb", "0"),
        ("element", "coulomb", "-1"),
        ("element", "modified", "0.2"),
    ] {
        let p = params(&[
            ("model", model),
            ("law", law),
            ("vr", "0.3"),
            ("rise", rise),
        ]);
        let b = Balance::new(&topology::build(&p), 5, 64, false).unwrap();
        let m = b.unknowns();
        // A state with some slip and some stick: the linear response plus a spread of harmonics.
        let omega = TAU * 112.4;
        let mut x = b.linear_guesses(omega)[0].clone();
        for (i, v) in x.iter_mut().enumerate() {
            *v += 1e-4 * ((i * 7 % 5) as f64 - 2.0) / (1 + i / 4) as f64;
        }
        let ev = b.evaluate(&x, omega);
        // Central differences: the stick laws too, whose force harmonics are integrated
        // between switches located off the samples, so that the residual is smooth in X.
        for col in 0..=m {
            let h = if col < m { 1e-8 } else { 1e-6 };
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
            let (rp, rm) = (at(h), at(-h));
            for r in 0..m {
                let an = if col < m {
                    ev.jacobian.x.get(r, col)
                } else {
                    ev.jacobian.omega[r]
                };
                let close = |fd: f64| (fd - an).abs() <= 1e-4 * (1.0 + an.abs().max(fd.abs()));
                let central = (rp[r] - rm[r]) / (2.0 * h);
                assert!(
                    close(central),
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

#[test]
fn anti_phase_direct_contact_matches_the_coulomb_energy_balance() {
    let (m, k, b, f0, ft) = (0.2_f64, 1e5_f64, 0.1, 1.0, 0.3);
    let f_res = (k / m).sqrt() / TAU;
    let exact = anti_phase_coulomb_peak_m(m, k, b, f0, ft);
    for law in ["coulomb", "sign"] {
        let settings = HbSettings {
            samples: 1024,
            ..HbSettings::default()
        };
        let q = at(
            &[("ratio", "0.5"), ("ft", "0.3"), ("law", law)],
            f_res,
            settings,
        );
        // The energy balance is the first harmonic's; the higher ones move the peak by ~1e-5.
        for a in &q.point.amp_m {
            assert!((a / exact - 1.0).abs() < 2e-5, "{law}: {a:e} vs {exact:e}");
        }
        assert_eq!(q.stable, Some(true));
    }
}

#[test]
fn a_contact_above_the_lock_threshold_is_the_glued_pair() {
    let sets = [("ratio", "0.9"), ("ft", "0.4")];
    for f in [112.3, 112.5, 112.54, 112.7] {
        let q = at(&sets, f, HbSettings::default());
        let exact = locked_pair_amplitude_m(0.2, 1e5, 0.1, 1.0, 0.9, f);
        assert!(
            (q.point.amp_m[0] / exact - 1.0).abs() < 1e-9,
            "{f} Hz: {:e} vs {exact:e}",
            q.point.amp_m[0]
        );
        assert!(
            q.point.arel_m[0] < 1e-12 * exact,
            "no relative motion: {:e}",
            q.point.arel_m[0]
        );
    }
}

#[test]
fn in_phase_identical_blades_have_no_relative_motion() {
    for model in ["direct", "element"] {
        for law in ["coulomb", "tanh"] {
            let p = params(&[
                ("model", model),
                ("law", law),
                ("vr", "0.1"),
                ("ratio", "1"),
            ]);
            for q in curve(
                &p,
                HbSettings {
                    stability: false,
                    ..HbSettings::default()
                },
            ) {
                // The blades move as one (the element, if any, may still slide on both).
                assert!(
                    (q.point.amp_m[0] - q.point.amp_m[1]).abs() <= 1e-15,
                    "{model} {law}"
                );
                assert!((q.point.phase_deg[0] - q.point.phase_deg[1]).abs() <= 1e-9);
                if model == "direct" {
                    assert!(q.point.arel_m[0] < 1e-12, "{law}: {:e}", q.point.arel_m[0]);
                }
            }
        }
    }
}

#[test]
fn work_per_period_balances_at_every_point() {
    for (model, law, ratio) in [
        ("direct", "coulomb", "0.7"),
        ("element", "coulomb", "0.8"),
        ("direct", "atan", "0.6"),
        ("element", "modified", "0.8"),
    ] {
        let p = params(&[
            ("model", model),
            ("law", law),
            ("vr", "0.2"),
            ("ratio", ratio),
        ]);
        let pts = curve(
            &p,
            HbSettings {
                stability: false,
                ..HbSettings::default()
            },
        );
        for q in &pts {
            let [input, viscous, friction] = q.energy_j;
            assert!(
                friction >= -1e-12 * input.abs(),
                "{model} {law}: friction feeds energy {friction:e}"
            );
            assert!(
                (input - viscous - friction).abs() <= 1e-7 * input.abs(),
                "{model} {law} at {} Hz: in {input:e}, viscous {viscous:e}, friction {friction:e}",
                q.point.f_hz
            );
        }
    }
}

#[test]
fn agrees_with_the_stepped_sine_steady_state() {
    // Tolerances from the convergence study (the next test): HB at N = 1024 is within 3e-4
    // (direct) and 9e-4 (element) of its N → ∞ limit in stick–slip, and the steady state at
    // dt = 1e-4 s within 1e-4 of its dt → 0 limit.
    for (model, ratio, tol_blade, tol_a3) in
        [("direct", "0.7", 1e-3, 0.0), ("element", "0.8", 2e-3, 1e-2)]
    {
        for f in ["112.2", "112.5", "112.8"] {
            let sets = [
                ("model", model),
                ("ratio", ratio),
                ("ft", "0.3"),
                ("f_start", f),
                ("f_end", f),
                ("tol", "1e-7"),
            ];
            let p = params(&sets);
            let st = Steady::new(&p).unwrap().next().unwrap().unwrap();
            let hb = curve(
                &p,
                HbSettings {
                    stability: false,
                    ..HbSettings::default()
                },
            );
            let q = &hb[0].point;
            for i in 0..2 {
                let (a, b) = (q.amp_m[i], st.point.amp_m[i]);
                assert!(
                    (a / b - 1.0).abs() < tol_blade,
                    "{model} {f} Hz a{}: HB {a:e}, steady {b:e}",
                    i + 1
                );
            }
            if model == "element" {
                let (a, b) = (q.amp_m[2], st.point.amp_m[2]);
                assert!(
                    (a / b - 1.0).abs() < tol_a3,
                    "{model} {f} Hz a3: HB {a:e}, steady {b:e}"
                );
            }
        }
    }
}

/// The convergence study behind the default harmonics and samples, as a regression test:
/// errors against a fine reference (H = 15, N = 4096) fall as N grows, and the share of the
/// highest harmonic falls as H grows.
#[test]
fn results_settle_as_harmonics_and_samples_grow() {
    let cases = [("direct", "0.7", 112.2), ("element", "0.8", 112.5)];
    for (model, ratio, f) in cases {
        let sets = [("model", model), ("ratio", ratio), ("ft", "0.3")];
        let at = |h: usize, n: usize| {
            at(
                &sets,
                f,
                HbSettings {
                    harmonics: h,
                    samples: n,
                    stability: false,
                },
            )
        };
        let reference = at(15, 4096);
        let err = |q: &HbPoint| {
            (0..2)
                .map(|i| (q.point.amp_m[i] / reference.point.amp_m[i] - 1.0).abs())
                .fold(0.0, f64::max)
        };
        // The switches are located between the samples: the error is the harmonics', the
        // same at 256 samples as at 1024, and it falls as H grows.
        let (e256, e1024, e3) = (err(&at(7, 256)), err(&at(7, 1024)), err(&at(3, 1024)));
        eprintln!(
            "{model} at {f} Hz: blade error H=7 N=256 {e256:.2e}, N=1024 {e1024:.2e}; H=3 {e3:.2e}"
        );
        assert!(
            (e256 - e1024).abs() < 1e-6,
            "{model}: N = 256 {e256:e}, 1024 {e1024:e}"
        );
        assert!(
            e1024 < 2e-4 && e3 > 2.0 * e1024,
            "{model}: H = 3 {e3:e}, 7 {e1024:e}"
        );
        let shares: Vec<f64> = [3, 7, 15]
            .iter()
            .map(|&h| at(h, 1024).top_harmonic_share)
            .collect();
        eprintln!("{model}: top-harmonic share at H = 3, 7, 15: {shares:?}");
        assert!(shares[0] > shares[1] && shares[1] > shares[2], "{shares:?}");
        assert!(shares[1] < hb_warning(), "{shares:?}");
    }
}

fn hb_warning() -> f64 {
    blade_couple::sim::hb::HARMONIC_SHARE_WARNING
}

#[test]
fn floquet_multipliers_of_the_linear_couple_are_its_decay_per_period() {
    // Ft = 0: every free vibration decays as e^{-(b/2m) t}, so over one forcing period
    // T = 2π/Ω every multiplier has modulus e^{-(b/2m) T}.
    for model in ["direct", "element"] {
        let p = params(&[
            ("model", model),
            ("ft", "0"),
            ("f_start", "112.0"),
            ("f_end", "113.0"),
        ]);
        for q in curve(&p, HbSettings::default()).iter().step_by(7) {
            let t = 1.0 / q.point.f_hz;
            let blade = (-(0.1 / (2.0 * 0.2)) * t).exp();
            // The undamped friction element (k3 = 100 N/m) has |mu| = 1.
            let exact = if model == "element" { 1.0 } else { blade };
            assert!(
                (q.multiplier - exact).abs() < 1e-5,
                "{model} at {} Hz: |mu| {} vs {exact}",
                q.point.f_hz,
                q.multiplier
            );
        }
    }
}

#[test]
fn hill_agrees_with_the_monodromy_on_smooth_laws() {
    // Two independent routes to the Floquet multipliers of the same periodic solution: Hill's
    // method (an eigenproblem in the harmonics, no time integration) and the monodromy matrix
    // of the event-driven integrator over one period. The monodromy's error shrinks with its
    // step (steep friction slopes need short steps), so it is taken at dt/16, and it must have
    // moved towards Hill's value from its error at dt.
    use blade_couple::sim::hb::{hill, stability};
    for (model, law, rise, tol) in [
        ("direct", "tanh", "0", 5e-6),
        ("direct", "atan", "-0.5", 3e-5),
        // The element (m3 = 0.01 kg) on a 1/vr = 20 s/m slope is the stiffest case.
        ("element", "modified", "0", 5e-4),
    ] {
        let p = params(&[
            ("model", model),
            ("law", law),
            ("vr", "0.05"),
            ("rise", rise),
            ("ratio", "0.7"),
            ("f_start", "111.8"),
            ("f_end", "113.2"),
        ]);
        let settings = HbSettings {
            stability: false,
            // Both routes linearise about the solution, so it must be converged: the steep
            // slope of atan at vr = 0.05 needs H = 15 (at H = 7 Hill's multiplier is 1e-4 off,
            // and moves onto the monodromy's as H grows).
            harmonics: 15,
            samples: 2048,
        };
        let hb = Hb::new(&p, settings).unwrap();
        let balance = hb.balance().clone();
        let system = topology::build(&p);
        let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
        for q in pts.iter().step_by(pts.len() / 4 + 1) {
            let w = TAU * q.point.f_hz;
            let x = &q.coefficients;
            let by_hill =
                hill::largest_multiplier(&system, balance.aft(), &balance.expand(x), w, 15)
                    .unwrap();
            let finer = hill::largest_multiplier(&system, balance.aft(), &balance.expand(x), w, 31)
                .unwrap();
            // K = H holds the multiplier within the stability call's tolerance.
            assert!(
                (by_hill - finer).abs() < stability::MULTIPLIER_TOLERANCE,
                "Hill not converged in K: {by_hill} vs {finer}"
            );
            let by_hill = finer;
            let (y0, v0, g0) = balance.state_at_zero(x, w);
            let mono = |d: f64| {
                stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s * d).unwrap()
            };
            let (coarse, fine) = (mono(1.0), mono(1.0 / 16.0));
            assert!(
                (fine - by_hill).abs() < tol,
                "{model} {law} rise {rise} at {:.3} Hz: Hill {by_hill:.6}, monodromy {fine:.6}",
                q.point.f_hz
            );
            assert!((fine - by_hill).abs() <= (coarse - by_hill).abs() + 1e-6);
        }
    }
}

#[test]
fn falling_friction_points_called_unstable_grow_away_under_time_integration() {
    // A friction force that falls with the sliding speed (rise < 0) is a negative damping:
    // the curve has a stretch of unstable periodic solutions. Started on the solution, the
    // time integrator (independent of the harmonic balance) must leave an unstable one —
    // the distance from the start after n periods grows like |μ|^n — and stay on a stable one.
    use blade_couple::model::excitation::Chirp;
    use blade_couple::sim::dynamics::{Pair, State};
    use blade_couple::sim::integrator::Integrator;
    let p = params(&[
        ("law", "atan"),
        ("vr", "0.05"),
        ("rise", "-1"),
        ("ratio", "0.5"),
        ("f_start", "111"),
        ("f_end", "114"),
    ]);
    let pts = curve(&p, HbSettings::default());
    let unstable: Vec<&HbPoint> = pts.iter().filter(|q| q.stable == Some(false)).collect();
    assert!(unstable.len() >= 5, "{} unstable points", unstable.len());
    let worst = unstable
        .iter()
        .max_by(|a, b| a.multiplier.total_cmp(&b.multiplier))
        .unwrap();
    let stable = pts
        .iter()
        .filter(|q| q.stable == Some(true) && q.multiplier < 0.999)
        .max_by(|a, b| a.point.amp_m[0].total_cmp(&b.point.amp_m[0]))
        .unwrap();
    let system = topology::build(&p);
    let balance = Hb::new(&p, HbSettings::default())
        .unwrap()
        .balance()
        .clone();
    // The stroboscopic increment |x((n+1)T) − x(nT)| relative to the amplitude, period by
    // period: it shrinks like |μ|^n towards a stable orbit (whatever the harmonic balance's
    // small truncation error put into the start) and grows like |μ|^n away from an unstable one.
    let increments = |q: &HbPoint, periods: u64| -> Vec<f64> {
        let w = TAU * q.point.f_hz;
        let x = &q.coefficients;
        let (y0, v0, _) = balance.state_at_zero(x, w);
        let s = State::from_slices(&Pair, &y0, &v0);
        let steps = ((TAU / w) / p.dt_s).ceil() as u64;
        let chirp = Chirp {
            theta0_rad: 0.0,
            omega0_rad_s: w,
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        let h = TAU / w / steps as f64;
        let mut it = Integrator::<Pair>::from_state(&system, h, chirp, s, &[false], &[]);
        let a = q.point.amp_m[0];
        let mut last = s;
        (0..periods)
            .map(|_| {
                for _ in 0..steps {
                    it.step();
                }
                let e = *it.state();
                let d = (0..2)
                    .map(|i| {
                        (e.y[i] - last.y[i])
                            .abs()
                            .max((e.v[i] - last.v[i]).abs() / w)
                    })
                    .fold(0.0, f64::max);
                last = e;
                d / a
            })
            .collect()
    };
    // Long enough for |μ|^n = 100 on the unstable point.
    let n = (100.0_f64.ln() / worst.multiplier.ln()).ceil() as u64;
    let growth = |d: &[f64]| d[d.len() - 10..].iter().sum::<f64>() / d[..10].iter().sum::<f64>();
    let up = growth(&increments(worst, n));
    let down = growth(&increments(stable, n));
    // Predicted: |μ|^(n − 10) over the run, 100/|μ|^10 for the unstable point.
    let predicted = worst.multiplier.powf((n - 10) as f64);
    assert!(
        up > 0.3 * predicted && up < 3.0 * predicted,
        "unstable |mu| {} at {:.3} Hz: increments grew {up:.3e}-fold over {n} periods, \
         predicted {predicted:.3e}",
        worst.multiplier,
        worst.point.f_hz
    );
    assert!(
        down < 0.1,
        "stable |mu| {} at {:.3} Hz: increments changed {down:.3e}-fold",
        stable.multiplier,
        stable.point.f_hz
    );
}

#[test]
fn a_sweep_started_on_the_steady_state_has_no_start_up_transient() {
    // start = steady: the sweep begins on the periodic solution at f_start, so its first
    // periods already have the steady amplitude (the linear closed form for Ft = 0, the
    // harmonic balance with friction), where a sweep from rest starts near zero.
    use blade_couple::sim::Sweep;
    for ft in ["0", "0.3"] {
        let sets = [("ft", ft), ("ratio", "0.7")];
        let mut p = params(&sets);
        p.set("start", "steady").unwrap();
        let first: Vec<f64> = Sweep::new(&p)
            .unwrap()
            .take(20)
            .map(|r| r.unwrap().amp_m[0])
            .collect();
        let f0 = p.f_start_hz;
        let want = if ft == "0" {
            linear_amplitude_m(
                p.mass_kg[0],
                p.stiffness_n_m[0],
                p.damping_ns_m[0],
                p.f0_n,
                f0,
            )
        } else {
            at(&sets, f0, HbSettings::default()).point.amp_m[0]
        };
        for a in &first {
            assert!((a - want).abs() < 2e-3 * want, "Ft {ft}: {a} vs {want}");
        }
        let rest = Sweep::new(&params(&sets)).unwrap().next().unwrap().unwrap();
        assert!(rest.amp_m[0] < 0.1 * want, "from rest: {}", rest.amp_m[0]);
    }
}

#[test]
fn agrees_with_the_stepped_sine_on_every_preset() {
    // Every embedded couple preset, its first and last member, at the steady a1 peak and
    // halfway to it from the band's start (as `reproduce` checks): where the stepped sine
    // settled and the harmonic balance is converged in H (H and 2H + 1 agree to 0.2 %), the two
    // steady states agree — blades to 0.5 %, the element's a3 and the relative displacement to
    // 1 % (tolerances from the convergence study and the stepped sine's settling at 1e-5).
    use blade_couple::preset::Preset;
    use blade_couple::report::steady::{SteadyPlan, check_frequencies, cross_check, steady_curve};
    let plan = SteadyPlan::FULL;
    let mut compared = 0;
    for preset in Preset::all_embedded().unwrap() {
        let members: Vec<&Params> = preset.members.iter().map(|m| &m.params).collect();
        let curves: Vec<_> = members
            .iter()
            .map(|p| steady_curve(p, plan.hb).unwrap())
            .collect();
        let pairs: Vec<(&Params, _)> = members.iter().copied().zip(curves.iter()).collect();
        for (i, f) in check_frequencies(&pairs) {
            let x = cross_check(members[i], i, f, &plan).unwrap();
            let converged = (0..3).all(|k| {
                let (a, b) = (x.hb_m[k], x.hb_fine_m[k]);
                (a - b).abs() <= 2e-3 * b.max(1e-12)
            });
            if !x.settled || !converged {
                continue;
            }
            compared += 1;
            for k in 0..3 {
                let (a, b) = (x.hb_m[k], x.stepped_m[k]);
                let tol = if k < 2 { 5e-3 } else { 1e-2 };
                assert!(
                    (a - b).abs() <= tol * b.max(1e-9),
                    "{} member {i} at {f:.4} Hz, response {k}: HB {a:e}, stepped {b:e}",
                    preset.name
                );
            }
        }
    }
    assert!(compared >= 30, "only {compared} frequencies compared");
}

#[test]
fn a_jenkins_couple_s_exact_monodromy_is_the_integrated_one() {
    // The linearisation about a Jenkins solution is linear between the contacts' switches:
    // its monodromy from matrix exponentials and the sliders' resets (sim::hb::switching)
    // against the finite-difference monodromy of the event-driven integrator, which integrates
    // the full nonsmooth dynamics, on both couples at frequencies off the curve's points, from
    // mostly stuck to mostly slipping.
    use blade_couple::sim::hb::{stability, switching};
    for (model, kt, ratio) in [("direct", "2000", "0.7"), ("element", "3000", "0.35")] {
        let p = params(&[
            ("model", model),
            ("law", "jenkins"),
            ("kt", kt),
            ("ft", "0.3"),
            ("ratio", ratio),
        ]);
        let mut compared = 0;
        for f in [111.93, 112.41, 112.58, 112.77, 113.14] {
            let q = params(&[
                ("model", model),
                ("law", "jenkins"),
                ("kt", kt),
                ("ft", "0.3"),
                ("ratio", ratio),
                ("f_start", &f.to_string()),
                ("f_end", &f.to_string()),
            ]);
            let hb = Hb::new(&q, HbSettings::of(&q)).unwrap();
            let balance = hb.balance().clone();
            let point = hb.map(|r| r.unwrap()).next().unwrap();
            let w = TAU * f;
            let x = &point.coefficients;
            let system = topology::build(&p);
            let exact = switching::largest_multiplier(
                &Split::new(&system, &balance.expand(x)),
                balance.aft(),
                w,
            )
            .unwrap();
            let (y0, v0, g0) = balance.state_at_zero(x, w);
            let Some(integrated) =
                stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / 4.0)
            else {
                continue;
            };
            compared += 1;
            assert!(
                (exact - integrated).abs() < 2e-5,
                "{model} at {f} Hz: exact {exact:.6}, integrated {integrated:.6}"
            );
            // The point reports the exact one.
            assert_eq!(point.multiplier, exact, "{model} at {f} Hz");
        }
        assert!(
            compared >= 3,
            "{model}: only {compared} integrated verdicts"
        );
    }
}

/// The largest multiplier of the coulomb solution of `sets` at `f` [Hz]: the exact
/// monodromy of the switching linearisation, the integrated one (events located to 1e-10 of
/// a step of dt/4), and whether the point reports the exact one beside the contacts stuck all
/// period (the same where none is).
fn rigid_and_integrated(sets: &[(&str, &str)], f: f64) -> (f64, Option<f64>, bool) {
    use blade_couple::sim::hb::{rigid, stability};
    let f_text = f.to_string();
    let mut all = vec![
        ("law", "coulomb"),
        ("f_start", f_text.as_str()),
        ("f_end", f_text.as_str()),
    ];
    all.extend_from_slice(sets);
    let q = params(&all);
    let hb = Hb::new(&q, HbSettings::of(&q)).unwrap();
    let balance = hb.balance().clone();
    let point = hb.map(|r| r.unwrap()).next().unwrap();
    let w = TAU * f;
    let x = &point.coefficients;
    let system = topology::build(&q);
    let (forces, on_samples) = balance
        .contact_forces_at_start(&balance.evaluate(x, w).force_n)
        .unwrap();
    assert!(on_samples);
    let exact = rigid::largest_multiplier(
        &Split::new(&system, &balance.expand(x)),
        balance.march_aft(),
        &forces,
        w,
        false,
    )
    .unwrap_or_else(|| panic!("{sets:?} at {f} Hz: no exact monodromy"));
    let (motion, stuck) = rigid::motion_multiplier(
        &Split::new(&system, &balance.expand(x)),
        balance.march_aft(),
        &forces,
        w,
        false,
    )
    .unwrap();
    let motion = motion.modulus;
    if stuck == 0 {
        assert_eq!(motion, exact, "{sets:?} at {f} Hz");
    } else {
        // Stuck all period: the offset's multiplier 1 set aside, the rest decays.
        assert!(
            (exact - 1.0).abs() < 1e-6 && motion < 1.0,
            "{sets:?} at {f} Hz"
        );
    }
    assert_eq!(point.neutral, stuck > 0, "{sets:?} at {f} Hz");
    let (y0, v0, g0) = balance.state_at_zero(x, w);
    let integrated = stability::largest_multiplier(&system, &y0, &v0, &g0, w, q.dt_s / 4.0);
    (exact, integrated, point.multiplier == motion)
}

#[test]
fn a_coulomb_couple_s_exact_monodromy_is_the_integrated_one() {
    // Rigid stick: between switches the linearisation is linear under the stuck contacts'
    // constraint; into stick the saltation projects the perturbed velocities, at a reversal
    // it is the jump of the acceleration (sim::hb::rigid). Against the finite-difference
    // monodromy of the event-driven integrator, which integrates the full nonsmooth dynamics
    // from the solution's state at τ = 0, on both couples at frequencies off the curve's
    // points: gross slip, stick–slip (direct ft 0.7, element ft 0.9 and 0.6 at ratio 0.25)
    // and stuck all period.
    let mut compared = 0;
    for (model, ft, ratio) in [
        ("direct", "0.3", "0.75"),
        ("direct", "0.7", "0.75"),
        ("direct", "1", "0.6"),
        ("element", "0.3", "0.35"),
        ("element", "0.6", "0.6"),
        ("element", "0.9", "0.5"),
        ("element", "0.6", "0.25"),
        ("element", "1.5", "0.8"),
    ] {
        for f in [111.93, 112.41, 112.58, 112.77, 113.14] {
            let sets = [("model", model), ("ft", ft), ("ratio", ratio)];
            let (exact, integrated, reported) = rigid_and_integrated(&sets, f);
            assert!(
                reported,
                "{sets:?} at {f} Hz: the point reports the exact one"
            );
            let Some(integrated) = integrated else {
                continue;
            };
            compared += 1;
            // The two follow the same motion only as far as the balance's H = 7 harmonics
            // hold it. The blades' agree to 4e-7 (the integrator's own error: the gap is the
            // same at H = 31); the light element's velocity kinks at its switches, which H = 7
            // rounds, so there they agree to the stability verdict's resolution (up to 9e-5
            // at most points), and where they do not (ft 0.9 at ratio 0.5, deep stick–slip:
            // about 3e-3 at each frequency) the gap closes as the harmonics grow (to about
            // 9e-4 at H = 31, as in the next test).
            let gap = (exact - integrated).abs();
            if model == "direct" || gap < blade_couple::sim::hb::stability::MULTIPLIER_TOLERANCE {
                let bound = match model {
                    "direct" => 1e-6,
                    _ => blade_couple::sim::hb::stability::MULTIPLIER_TOLERANCE,
                };
                assert!(
                    gap < bound,
                    "{sets:?} at {f} Hz: exact {exact:.7}, integrated {integrated:.7}"
                );
            } else {
                let finer = [sets.as_slice(), &[("harmonics", "31"), ("samples", "4096")]].concat();
                let (exact31, integrated31, _) = rigid_and_integrated(&finer, f);
                let gap31 = (exact31 - integrated31.unwrap()).abs();
                assert!(
                    gap31 < 0.5 * gap,
                    "{sets:?} at {f} Hz: gap {gap:e} at H = 7, {gap31:e} at H = 31"
                );
            }
        }
    }
    assert!(compared >= 30, "only {compared} integrated verdicts");
}

#[test]
fn a_couple_stuck_all_period_is_neutral_with_the_glued_blades_decay() {
    // Ft = 1.5 N holds the direct couple stuck over the whole period at ls/lr = 0.75: the
    // stuck contact keeps any offset of its relative displacement (a multiplier 1 by
    // structure), and the glued blades (2m, 2k, 2b) decay at e^{−bT/2m}. Closed form, at
    // frequencies off the curve's points.
    for f in [111.87f64, 112.46, 113.02] {
        let f_text = f.to_string();
        let p = params(&[
            ("ft", "1.5"),
            ("ratio", "0.75"),
            ("f_start", f_text.as_str()),
            ("f_end", f_text.as_str()),
        ]);
        let q = curve(&p, HbSettings::of(&p)).remove(0);
        let glued = (-0.25 / f).exp();
        assert!(q.neutral && q.stable == Some(true), "{f} Hz");
        assert!(
            (q.multiplier - glued).abs() < 1e-6,
            "{f} Hz: {} vs {glued}",
            q.multiplier
        );
    }
}

#[test]
fn the_exact_and_the_integrated_coulomb_monodromy_meet_as_the_harmonics_grow() {
    // Where the two differ most at H = 7, the element's gross slip and its stick–slip: more
    // harmonics bring the solution, and so both monodromies, closer to the true motion.
    for (ft, ratio, f, shrink) in [("0.6", "0.6", 111.93, 5.0), ("0.6", "0.25", 113.14, 3.0)] {
        let gap = |h: &str| {
            let sets = [
                ("model", "element"),
                ("ft", ft),
                ("ratio", ratio),
                ("harmonics", h),
                ("samples", "4096"),
            ];
            let (exact, integrated, _) = rigid_and_integrated(&sets, f);
            (exact - integrated.unwrap()).abs()
        };
        let (coarse, fine) = (gap("7"), gap("31"));
        assert!(coarse > 1e-5, "ft {ft} ratio {ratio}, H = 7: {coarse:e}");
        assert!(
            fine < coarse / shrink,
            "ft {ft} ratio {ratio}: H = 7: {coarse:e}, H = 31: {fine:e}"
        );
    }
}

#[test]
fn a_curve_s_peak_is_the_balance_s_maximum_between_its_points() {
    // Low peaks in a wide band get long steps (the friction element at Ft = 0.8 N, its blades'
    // peak a twentieth of the linear resonance's): the highest point, or the parabola through
    // it and its neighbours, misses the peak. The refined peak is the maximum of a scan of
    // fixed-frequency solutions (Newton from the curve's interpolated coefficients) at 200
    // frequencies between the neighbours, none on the curve's points.
    for law in [
        &[("law", "modified"), ("vr", "0.4")][..],
        &[("law", "tanh"), ("vr", "0.05")][..],
    ] {
        let mut sets = vec![
            ("model", "element"),
            ("ratio", "0.8"),
            ("ft", "0.8"),
            ("f_start", "111.5"),
            ("f_end", "113.5"),
        ];
        sets.extend_from_slice(law);
        let p = params(&sets);
        let pts = curve(&p, HbSettings::of(&p));
        let i = (0..pts.len())
            .max_by(|&a, &b| pts[a].point.amp_m[0].total_cmp(&pts[b].point.amp_m[0]))
            .unwrap();
        assert!(
            i > 0 && i + 1 < pts.len(),
            "{law:?}: peak at the band's end"
        );
        let solver = Hb::new(
            &p,
            HbSettings {
                stability: false,
                ..HbSettings::of(&p)
            },
        )
        .unwrap();
        let peak = blade_couple::report::hb_peaks(&p, &solver, &pts)[0];
        let (lo, hi) = (pts[i - 1].point.f_hz, pts[i + 1].point.f_hz);
        let mut scan_max: f64 = 0.0;
        let mut scan_f = 0.0;
        for s in 0..200 {
            let f = lo + (hi - lo) * (s as f64 + 0.5) / 200.0;
            let (a, b) = if f <= pts[i].point.f_hz {
                (i - 1, i)
            } else {
                (i, i + 1)
            };
            let u = (f - pts[a].point.f_hz) / (pts[b].point.f_hz - pts[a].point.f_hz);
            let guess: Vec<f64> = pts[a]
                .coefficients
                .iter()
                .zip(&pts[b].coefficients)
                .map(|(x, y)| x + u * (y - x))
                .collect();
            let q = solver
                .solve_point(&guess, f)
                .expect("a fixed-frequency solution");
            if q.point.amp_m[0] > scan_max {
                scan_max = q.point.amp_m[0];
                scan_f = f;
            }
        }
        let highest = pts[i].point.amp_m[0];
        let step_hz = (hi - lo) / 200.0;
        eprintln!(
            "{law:?}: highest point {highest:.6e} at {:.4} Hz, scan {scan_max:.6e} at {scan_f:.4} \
             Hz, refined {:.6e} at {:.4} Hz (neighbours {lo:.4}-{hi:.4} Hz)",
            pts[i].point.f_hz, peak.a_m, peak.f_hz
        );
        // The scan's best is within its spacing of the peak, a second-order amount below it.
        assert!(
            peak.a_m >= scan_max * (1.0 - 1e-9) && peak.a_m <= scan_max * (1.0 + 1e-5),
            "{law:?}: refined {} against the scan's {scan_max}",
            peak.a_m
        );
        assert!(
            (peak.f_hz - scan_f).abs() <= step_hz,
            "{law:?}: at {} Hz, the scan's best at {scan_f} Hz",
            peak.f_hz
        );
    }
}

/// The anti-phase coulomb couple (ls/lr = 1/2, Ft = 0.3 N) at `f` [Hz] under `harmonics` and
/// `samples`: each blade's amplitude against Den Hartog's exact one, as the largest relative
/// error.
fn den_hartog_error(f: f64, harmonics: usize, samples: usize) -> f64 {
    den_hartog_error_law(f, harmonics, samples, "coulomb")
}
fn den_hartog_error_law(f: f64, harmonics: usize, samples: usize, law: &str) -> f64 {
    let (m, k, b, f0, ft) = (0.2, 1e5, 0.1, 1.0, 0.3);
    let exact = den_hartog_amplitude_m(m, k, b, f0, ft, f).expect("a motion without stops");
    let settings = HbSettings {
        harmonics,
        samples,
        stability: false,
    };
    let q = at(
        &[("ratio", "0.5"), ("ft", "0.3"), ("law", law)],
        f,
        settings,
    );
    q.point
        .amp_m
        .iter()
        .map(|a| (a / exact - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn rigid_coulomb_off_resonance_is_den_hartog_s_exact_motion() {
    // Away from the resonance point the velocity reverses at instants anywhere between the
    // samples; the switches are located there, so the error is the harmonics' alone.
    for f in [110.1, 111.3, 112.0, 113.2, 114.6] {
        let fine = den_hartog_error(f, 41, 1024);
        let default = den_hartog_error(f, 7, 1024);
        assert!(fine < 1e-4, "{f} Hz at H = 41, N = 1024: {fine:e}");
        assert!(default < 5e-4, "{f} Hz at the defaults: {default:e}");
        // The same at 256 samples (a sample sum errs like 1/N: 5e-4 at 1024 at 112.3 Hz).
        let coarse = den_hartog_error(f, 41, 256);
        assert!(
            (coarse - fine).abs() < 1e-6,
            "{f} Hz: N = 256 {coarse:e}, 1024 {fine:e}"
        );
    }
    // Further off, the blade's curvature jump at the reversal (2Ft/m) needs many harmonics:
    // the error falls as H grows, not with the samples.
    for f in [101.3, 121.7] {
        let errors: Vec<f64> = [7, 15, 41]
            .iter()
            .map(|&h| den_hartog_error(f, h, 256))
            .collect();
        assert!(
            errors[0] > 1.8 * errors[1] && errors[1] > 2.0 * errors[2] && errors[2] < 6e-4,
            "{f} Hz at H = 7, 15, 41: {errors:?}"
        );
    }
}

#[test]
fn a_rigid_stick_peak_is_one_smooth_maximum() {
    // The direct couple at ls/lr = 0.7, Ft = 0.3 N: 41 fixed-frequency solutions 0.25 mHz apart
    // over its peak. With the switches put on the samples, the amplitude wavered by 3e-3 of
    // itself from one to the next, with 18 local maxima here.
    let settings = HbSettings {
        stability: false,
        ..HbSettings::default()
    };
    let sets = [("model", "direct"), ("ratio", "0.7"), ("ft", "0.3")];
    let a: Vec<f64> = (0..41)
        .map(|i| {
            at(&sets, 112.545 + 0.00025 * i as f64, settings)
                .point
                .amp_m[0]
        })
        .collect();
    let maxima = (1..40)
        .filter(|&i| a[i] > a[i - 1] && a[i] > a[i + 1])
        .count();
    assert_eq!(maxima, 1, "{a:?}");
    // Concave throughout: every second difference negative.
    assert!(
        (1..40).all(|i| a[i + 1] - 2.0 * a[i] + a[i - 1] < 0.0),
        "{a:?}"
    );
}
