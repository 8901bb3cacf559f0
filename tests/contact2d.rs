//! The 2-D friction contact (normal load, contact angle, lift-off) checked against independent
//! truth: the Jenkins law it reduces to at α = 0, Yang & Menq's closed-form hysteresis under
//! in-phase tangential and normal motion, the opening share in closed form, the linear stuck
//! limit, the energy balance, and the event-driven time integration.

use std::f64::consts::{PI, TAU};

use blade_couple::model::Params;
use blade_couple::model::friction::Normal;
use blade_couple::sim::Steady;
use blade_couple::sim::hb::contact2d::{self, Sample};
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};
use nalgebra::{Complex, Matrix2, Vector2};

mod setup;
use setup::{at, curve, no_stability, params};

/// At α = 0 the normal load never changes: the 2-D law is the Jenkins law with Ft = μ·n0,
/// in the harmonic balance (which then solves every harmonic and finds the even ones and the
/// mean zero) and in the time integration, on the couples and a ring.
#[test]
fn at_zero_angle_it_is_the_jenkins_law() {
    for model in [
        &[("model", "direct"), ("ratio", "0.7")][..],
        &[("model", "element"), ("ratio", "0.5")][..],
        &[
            ("model", "ring"),
            ("blades", "6"),
            ("eo", "2"),
            ("f_start", "111.5"),
            ("f_end", "113.5"),
        ][..],
    ] {
        let mut jenkins = model.to_vec();
        jenkins.extend([
            ("law", "jenkins"),
            ("ft", "0.45"),
            ("ft1", "0.45"),
            ("ft2", "0.45"),
        ]);
        let mut contact = model.to_vec();
        contact.extend([
            ("law", "contact2d"),
            ("alpha", "0"),
            ("mu", "0.3"),
            ("n0", "1.5"),
        ]);
        let (pj, pc) = (params(&jenkins), params(&contact));
        let (cj, cc) = (curve(&pj, no_stability()), curve(&pc, no_stability()));
        assert_eq!(cj.len(), cc.len(), "{model:?}");
        for (a, b) in cj.iter().zip(&cc) {
            assert!((a.point.f_hz - b.point.f_hz).abs() < 1e-9 * a.point.f_hz);
            let scale = a.point.amp_m.iter().copied().fold(0.0, f64::max);
            for (x, y) in a.point.amp_m.iter().zip(&b.point.amp_m) {
                assert!(
                    (x - y).abs() <= 1e-9 * scale,
                    "{model:?} {} Hz: {x:e} {y:e}",
                    a.point.f_hz
                );
            }
        }
        // The time integration: the same stepped-sine steady state, to the rounding of
        // μ·(Ft/μ) against Ft carried through thousands of periods of settling, where a run
        // may stop a period apart from the other within the settling tolerance (1e-10 here).
        let f = "112.4";
        let steady = |p: &Params| {
            let mut p = p.clone();
            p.set("f_start", f).unwrap();
            p.set("f_end", f).unwrap();
            p.set("tol", "1e-10").unwrap();
            Steady::new(&p).unwrap().next().unwrap().unwrap().point
        };
        let (sj, sc) = (steady(&pj), steady(&pc));
        for (x, y) in sj.amp_m.iter().zip(&sc.amp_m) {
            assert!((x - y).abs() <= 1e-9 * x, "{model:?} steady: {x:e} {y:e}");
        }
    }
}

/// Yang & Menq's closed form of a 2-D contact under in-phase tangential and normal motion,
/// u = A cos τ (u_t = A cos α cos τ, u_n = A sin α cos τ, closed throughout), with x = cos τ,
/// k = kt cos α, ℓ = μ kn sin α (< k), L(x) = μ n0 + ℓ·A·x: unloading from x = 1 it sticks,
/// T = L(1) + kA(x − 1), until T = −L(x) at x₁ = ((k − ℓ)A − 2μn0)/((k + ℓ)A), then slips at
/// −L(x) to x = −1; loading it sticks, T = −L(−1) + kA(x + 1), until T = L(x) at
/// x₂ = (2μn0 − (k + ℓ)A)/((k − ℓ)A), then slips at L(x) to x = 1. The energy dissipated per
/// cycle is ∮ T du_t (the normal spring is conservative). Checked off the grid: the reversals
/// fall between the samples.
#[test]
fn the_march_is_yang_and_menq_s_closed_form_hysteresis() {
    let (kt, mu, kn, n0) = (1e4, 0.3, 2e4, 2.0);
    let ft = mu * n0;
    for alpha in [20.0, 35.0] {
        let n = Normal::new(kn, mu, alpha);
        let (ca, sa) = (n.cos_alpha, n.sin_alpha);
        let (k, l) = (kt * ca, mu * kn * sa);
        for amp in [1.0e-4, 1.5e-4] {
            assert!(n0 - kn * sa * amp > 0.0, "stays closed");
            let big_l = |x: f64| ft + l * amp * x;
            // Unloading: L(1) + kA(x − 1) = −L(x).
            let x1 = ((k - l) * amp - 2.0 * ft) / ((k + l) * amp);
            // Loading: −ft + ℓA + kA(x + 1) = ft + ℓAx ⇒ x(k − ℓ)A = 2ft − (k + ℓ)A.
            let x2 = (2.0 * ft - (k + l) * amp) / ((k - l) * amp);
            assert!(x1 > -1.0 && x2 < 1.0, "it slips both ways: {x1} {x2}");
            let closed = |x: f64, unloading: bool| -> f64 {
                if unloading {
                    if x >= x1 {
                        big_l(1.0) + k * amp * (x - 1.0)
                    } else {
                        -big_l(x)
                    }
                } else if x <= x2 {
                    -big_l(-1.0) + k * amp * (x + 1.0)
                } else {
                    big_l(x)
                }
            };
            // ∮ T du_t = A cos α ∮ T dx, in closed form piece by piece.
            let int_l = |a: f64, b: f64| ft * (b - a) + 0.5 * l * amp * (b * b - a * a);
            let unload = (big_l(1.0) - k * amp) * (1.0 - x1) + 0.5 * k * amp * (1.0 - x1 * x1)
                - int_l(-1.0, x1);
            let load = (-big_l(-1.0) + k * amp) * (x2 + 1.0)
                + 0.5 * k * amp * (x2 * x2 - 1.0)
                + int_l(x2, 1.0);
            // Unloading runs x from 1 to −1 (dx < 0), loading from −1 to 1.
            let work = amp * ca * (load - unload);
            assert!(work > 0.0);
            // The march, off the grid: the reversals between samples.
            let ns = 1 << 16;
            for phase in [0.0, 0.37 * TAU / ns as f64, 1.3] {
                let u: Vec<f64> = (0..ns)
                    .map(|j| amp * (TAU * j as f64 / ns as f64 - phase).cos())
                    .collect();
                let m = contact2d::march(&u, ft, kt, &n);
                assert!(m.state.iter().all(|s| *s != Sample::Open));
                let mut worst: f64 = 0.0;
                for j in 0..ns {
                    let tau = TAU * j as f64 / ns as f64 - phase;
                    let unloading = tau.rem_euclid(TAU) < PI;
                    let t = closed(tau.cos(), unloading);
                    worst = worst.max((m.tangential_n[j] - t).abs());
                }
                assert!(
                    worst < 1e-6 * big_l(1.0),
                    "{alpha} deg, A {amp:e}: T off by {worst:e}"
                );
                let w_march: f64 = (0..ns)
                    .map(|j| {
                        let jn = (j + 1) % ns;
                        0.5 * (m.tangential_n[j] + m.tangential_n[jn]) * ca * (u[jn] - u[j])
                    })
                    .sum();
                assert!(
                    (w_march / work - 1.0).abs() < 1e-6,
                    "{alpha} deg, A {amp:e}: work {w_march:e} vs {work:e}"
                );
            }
        }
    }
}

/// Without preload the contact is open exactly while n0 + kn·u sin α ≤ 0: for
/// u = B + A cos τ that is the share 1 − acos(c)/π of the period, c = −(n0/(kn sin α) + B)/A.
#[test]
fn the_contact_opens_for_the_share_of_the_period_the_closed_form_says() {
    let (kt, mu, kn) = (1e4, 0.3, 2e4);
    let ns = 4096;
    for (n0, mean, alpha) in [(0.0, 0.0, 30.0), (0.0, 0.3e-4, 45.0), (0.5, -0.2e-4, 30.0)] {
        let n = Normal::new(kn, mu, alpha);
        let amp = 1e-4;
        let u: Vec<f64> = (0..ns)
            .map(|j| mean + amp * (TAU * j as f64 / ns as f64 + 0.3).cos())
            .collect();
        let m = contact2d::march(&u, mu * n0, kt, &n);
        let c = -(n0 / (kn * n.sin_alpha) + mean) / amp;
        let open = 1.0 - c.acos() / PI;
        let p = m.period();
        assert!(
            (p.open - open).abs() <= 1.0 / ns as f64,
            "n0 {n0}: open {} vs {open}",
            p.open
        );
        assert!((p.stick + p.slip + p.open - 1.0).abs() < 1e-12);
        assert!(p.normal_min_n == 0.0);
    }
}

/// The normal load range and the shares of the period of a solution: a large preload keeps
/// the contact shut and stuck, and then the couple is linear with the springs kt cos²α +
/// kn sin²α between the blades (a 2×2 complex solve); none preloaded, it opens.
#[test]
fn a_large_preload_keeps_the_contact_shut_and_the_couple_linear() {
    for alpha in ["25", "60"] {
        let sets = [
            ("model", "direct"),
            ("law", "contact2d"),
            ("alpha", alpha),
            ("n0", "1000"),
            ("ratio", "0.7"),
            ("f0", "0.1"),
        ];
        for f in [100.7, 113.3, 130.1] {
            let q = at(&sets, f, no_stability());
            let p = params(&sets);
            let n = Normal::new(p.kn_n_m, p.mu, p.alpha_deg);
            let spring =
                p.kt_n_m * n.cos_alpha * n.cos_alpha + p.kn_n_m * n.sin_alpha * n.sin_alpha;
            let w = TAU * f;
            let z = |i: usize| {
                Complex::new(
                    p.stiffness_n_m[i] + spring - p.mass_kg[i] * w * w,
                    w * p.damping_ns_m[i],
                )
            };
            let m = Matrix2::new(
                z(0),
                Complex::new(-spring, 0.0),
                Complex::new(-spring, 0.0),
                z(1),
            );
            let phi = p.phase_delay_rad();
            let force = Vector2::new(
                Complex::new(p.f0_n, 0.0),
                Complex::new(p.f0_n * phi.cos(), -p.f0_n * phi.sin()),
            );
            let y = m.lu().solve(&force).unwrap();
            for i in 0..2 {
                let (hb, exact) = (q.point.amp_m[i], y[i].norm());
                assert!(
                    (hb / exact - 1.0).abs() < 1e-9,
                    "{alpha} deg {f} Hz a{i}: {hb:e} {exact:e}"
                );
            }
            let c = &q.point.contacts[0];
            assert_eq!((c.stick, c.slip, c.open), (1.0, 0.0, 0.0), "{c:?}");
            assert!(c.normal_min_n > 0.0);
        }
    }
}

/// The balance with the 2-D law against the event-driven time integration (stepped sine),
/// three frequencies on each of two models: 1 % at H = 7 and at H = 15, and converging in H (H = 15
/// nearer H = 31 than H = 7 is); the work per period balances and friction never feeds
/// energy in.
#[test]
fn the_balance_agrees_with_the_time_integration() {
    // The element's symmetric branch (a1 = a2) loses stability to an asymmetric one at a
    // branch point near 112.62 Hz, where the time integration leaves it: its frequencies are
    // below.
    type Model<'a> = (&'a [(&'a str, &'a str)], [f64; 3]);
    let models: [Model; 2] = [
        (
            &[("model", "direct"), ("ratio", "0.7"), ("alpha", "30")],
            [112.1, 112.45, 112.9],
        ),
        (
            &[
                ("model", "element"),
                ("ratio", "0.5"),
                ("alpha", "20"),
                ("n0", "0.8"),
            ],
            [111.9, 112.25, 112.45],
        ),
    ];
    for (model, freqs) in models {
        let mut sets = model.to_vec();
        sets.extend([("law", "contact2d"), ("tol", "1e-7")]);
        for f in freqs {
            let mut all = sets.clone();
            let fs = format!("{f}");
            all.extend([("f_start", fs.as_str()), ("f_end", fs.as_str())]);
            let p = params(&all);
            let st = Steady::new(&p).unwrap().next().unwrap().unwrap().point;
            let solve = |h: usize| {
                let q = at(
                    &sets,
                    f,
                    HbSettings {
                        harmonics: h,
                        samples: 4096,
                        ..no_stability()
                    },
                );
                let [input, viscous, friction] = q.energy_j;
                assert!(friction >= -1e-12 * input.abs());
                assert!((input - viscous - friction).abs() <= 1e-6 * input.abs());
                q.point.amp_m
            };
            let (a7, a15, a31) = (solve(7), solve(15), solve(31));
            for i in 0..a7.len() {
                for (h, a) in [(7, &a7), (15, &a15)] {
                    let e = (a[i] / st.amp_m[i] - 1.0).abs();
                    assert!(
                        e < 1e-2,
                        "{model:?} {f} Hz a{}: H = {h} off by {e:e}",
                        i + 1
                    );
                }
                let (d7, d15) = ((a7[i] - a31[i]).abs(), (a15[i] - a31[i]).abs());
                assert!(
                    d15 < d7 || d7 < 1e-9 * a31[i],
                    "{model:?} {f} Hz a{}: |A15 - A31| {d15:e}, |A7 - A31| {d7:e}",
                    i + 1
                );
            }
        }
    }
}

/// A couple's state (y1, y2, ẏ1, ẏ2) at phase `tau` from its blades' coefficients `c` at Ω:
/// y from the harmonics, ẏ = Ω·dy/dτ.
fn section_state(
    aft: &blade_couple::sim::hb::aft::Aft,
    c: &[Vec<f64>],
    tau: f64,
    omega: f64,
) -> [f64; 4] {
    let velocity = |k: &[f64]| -> Vec<f64> {
        (0..k.len())
            .map(|i| {
                let h = aft.harmonics()[i / 2];
                if i % 2 == 0 {
                    omega * h * k[i + 1]
                } else {
                    -omega * h * k[i - 1]
                }
            })
            .collect()
    };
    [
        aft.value_at(&c[0], tau),
        aft.value_at(&c[1], tau),
        aft.value_at(&velocity(&c[0]), tau),
        aft.value_at(&velocity(&c[1]), tau),
    ]
}

/// The balance against an independent periodic solve: shooting on the period map of the
/// event-driven integrator (Newton on P(z) − z, its Jacobian by central differences), at a
/// point that stays closed (stuck half the period, slipping the other half) and at one open
/// almost half the period. The section is a phase where the contact slips or is open, where
/// the state is the blades' (y, ẏ) alone (a slipping or open contact forgets its slider).
/// The balance's state there is the shooting solution's to 1e-6 of the motion: at H = 31 at
/// the closed point (6.3e-7; 3.6e-6 at H = 15), at H = 47 at the open one (3.4e-7; at H = 31
/// it is 2.4e-6, the opening's kinks converging more slowly), and closer at H = 63 in both
/// (1.3e-8, 1.4e-7; the shooting itself is converged in its step to 1e-12).
#[test]
fn the_balance_is_the_shooting_solution_of_the_period_map() {
    use blade_couple::model::excitation::Chirp;
    use blade_couple::model::topology;
    use blade_couple::sim::hb::contact2d::march;
    use blade_couple::sim::layout::{Any, Layout};
    use blade_couple::sim::{Integrator, State};
    type Case<'a> = (&'a [(&'a str, &'a str)], f64, usize);
    let cases: [Case; 2] = [(&[("n0", "2")], 114.0, 31), (&[("n0", "1")], 115.3, 47)];
    for (extra, f, harmonics) in cases {
        let fs = format!("{f}");
        let mut sets = vec![
            ("model", "direct"),
            ("law", "contact2d"),
            ("alpha", "30"),
            ("ratio", "0.5"),
            ("f_start", fs.as_str()),
            ("f_end", fs.as_str()),
        ];
        sets.extend_from_slice(extra);
        let p = params(&sets);
        let solve = |harmonics: usize| {
            let settings = HbSettings {
                harmonics,
                samples: 8192,
                ..no_stability()
            };
            let hb = Hb::new(&p, settings).unwrap();
            let balance = hb.balance().clone();
            let q = Hb::new(&p, settings).unwrap().next().unwrap().unwrap();
            (balance, q.coefficients)
        };
        let (balance, coefficients) = solve(harmonics);
        let aft = balance.aft();
        let c = balance.expand(&coefficients);
        let omega = TAU * f;
        // The section: the middle of the longest run of samples that slip or are open.
        let u: Vec<f64> = c[0].iter().zip(&c[1]).map(|(a, b)| a - b).collect();
        let n = Normal::new(p.kn_n_m, p.mu, p.alpha_deg);
        let m = march(&aft.synthesise(&u), p.slip_force_n(0), p.kt_n_m, &n);
        let ns = m.state.len();
        let free = |j: usize| !matches!(m.state[j % ns], Sample::Stick(_));
        let (mut best, mut at) = (0, 0);
        for j in 0..ns {
            let run = (0..ns).take_while(|&i| free(j + i)).count();
            if run > best {
                (best, at) = (run, j + run / 2);
            }
        }
        assert!(best > ns / 20, "a stretch that slips or is open");
        let j = at % ns;
        let tau = TAU * j as f64 / ns as f64;
        let state_of = |k: usize| -> Sample { m.state[k] };
        let force_at = match state_of(j) {
            Sample::Slip(d) => f64::INFINITY.copysign(d),
            _ => 0.0,
        };
        let z_hb = section_state(aft, &c, tau, omega);
        let system = topology::build(&p);
        let layout = Any::of(&system).unwrap();
        let steps = 4000;
        let h = TAU / omega / steps as f64;
        let chirp = Chirp {
            theta0_rad: tau,
            omega0_rad_s: omega,
            alpha_rad_s2: 0.0,
            t0_s: 0.0,
        };
        let period_map = |z: &[f64; 4]| -> [f64; 4] {
            let s = State::from_slices(&layout, &z[..2], &z[2..]);
            let mut it = Integrator::<Any>::from_state(&system, h, chirp, s, &[false], &[force_at])
                .with_precise_events()
                .without_audit();
            for _ in 0..steps {
                it.step();
            }
            let s = it.state();
            [s.y[0], s.y[1], s.v[0], s.v[1]]
        };
        let scale = z_hb[..2].iter().map(|v| v.abs()).fold(0.0, f64::max).max(
            z_hb[2..]
                .iter()
                .map(|v| v.abs() / omega)
                .fold(0.0, f64::max),
        );
        // Velocities weighed by 1/Ω so that every entry is a displacement.
        let weight = [1.0, 1.0, omega, omega];
        let mut z = z_hb;
        for _ in 0..8 {
            let pz = period_map(&z);
            let r: Vec<f64> = (0..4).map(|i| pz[i] - z[i]).collect();
            if (0..4).all(|i| r[i].abs() / weight[i] < 1e-13 * scale) {
                break;
            }
            let mut jac = nalgebra::Matrix4::<f64>::zeros();
            for k in 0..4 {
                let d = 1e-6 * scale * weight[k];
                let (mut zp, mut zm) = (z, z);
                zp[k] += d;
                zm[k] -= d;
                let (a, b) = (period_map(&zp), period_map(&zm));
                for i in 0..4 {
                    jac[(i, k)] = (a[i] - b[i]) / (2.0 * d) - if i == k { 1.0 } else { 0.0 };
                }
            }
            let dz = jac
                .lu()
                .solve(&nalgebra::Vector4::from_column_slice(&r))
                .unwrap();
            for i in 0..4 {
                z[i] -= dz[i];
            }
        }
        let pz = period_map(&z);
        assert!(
            (0..4).all(|i| (pz[i] - z[i]).abs() / weight[i] < 1e-11 * scale),
            "{f} Hz: shooting converged"
        );
        let off_at = |z_hb: &[f64; 4]| {
            (0..4)
                .map(|i| (z[i] - z_hb[i]).abs() / weight[i])
                .fold(0.0, f64::max)
                / scale
        };
        let off = off_at(&z_hb);
        assert!(
            off < 1e-6,
            "{f} Hz {extra:?}: the balance is {off:e} off the shooting solution"
        );
        // And closer with more harmonics.
        let (fine, x) = solve(63);
        let c = fine.expand(&x);
        let z63 = section_state(fine.aft(), &c, tau, omega);
        let off63 = off_at(&z63);
        assert!(
            off63 < off,
            "{f} Hz: H = 63 {off63:e}, H = {harmonics} {off:e}"
        );
    }
}

/// The 2-D law's verdicts come from integrating the perturbed periods: drawn live on a couple,
/// left to `run --mode hb` on a wheel (2·(2N + sliders) periods a point).
#[test]
fn its_stability_is_judged_live_on_couples_only() {
    let judged = |sets: &[(&str, &str)]| {
        let mut all = sets.to_vec();
        all.push(("law", "contact2d"));
        let p = params(&all);
        Hb::new(&p, HbSettings::of(&p)).unwrap().judges_cheaply()
    };
    assert!(judged(&[("model", "direct")]));
    assert!(judged(&[("model", "element")]));
    assert!(!judged(&[("model", "ring"), ("blades", "24"), ("eo", "6")]));
}

/// A mistuned 24-blade Z-shroud ring (α = 30°; the blades' stiffness deviations of a
/// mistuning-study sample, mistuning 0.03): its curve meets sample switches where it turns
/// sharply, at 120.4168 Hz a reversal at a fold that no corrector plane normal to the old
/// tangent cuts (the continuation stopped there), and after the band's end it turns back and
/// runs down through the band on a second branch. Traced whole: past every corner, to the
/// edge half a band before the start (not, as it did, on to 0 Hz and negative frequencies),
/// in small steps between solutions.
#[test]
fn a_mistuned_contact_ring_s_curve_passes_its_corners_and_ends_before_the_band() {
    let deltas = "0.014893297333365153,-0.005941258077375176,-0.007022266882564132,\
        0.03433858405467355,0.019844143749496713,-0.07605627153045728,-0.03711515273259598,\
        0.013759929547497971,0.03175597946681884,-0.04387730504539539,0.012134442064380892,\
        -0.011169402644006465,-0.02745986058090774,-0.015607234111038688,0.04533141231730088,\
        0.0009571369022179744,-0.0068871921445021085,-0.011863135940295089,\
        -0.042144689142893446,0.015991816696858115,-0.004945368701805151,0.02090594377485374,\
        -0.005351356246821736,0.017432167350966074";
    let p = params(&[
        ("model", "ring"),
        ("blades", "24"),
        ("eo", "6"),
        ("coupling", "shroud"),
        ("reduction", "full"),
        ("law", "contact2d"),
        ("kt", "10000"),
        ("kn", "20000"),
        ("n0", "1"),
        ("mu", "0.3"),
        ("alpha", "30"),
        ("f_start", "110"),
        ("f_end", "124"),
        ("deltas", deltas),
    ]);
    let pts = curve(&p, no_stability());
    let f: Vec<f64> = pts.iter().map(|q| q.point.f_hz).collect();
    let top = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Through the corner at 120.4168 Hz (where it stopped) and on.
    assert!(top > 120.8 && top <= 124.0, "highest frequency {top} Hz");
    // Ended without an error: at the band's end, at its edge 7 Hz (half the band) before the
    // start, or where a corner came round again the same way (a loop, whole); never below.
    let last = f[f.len() - 1];
    assert!(f.iter().all(|&v| v >= 103.0 - 1e-9), "below 103 Hz");
    assert!(
        (last - 124.0).abs() < 1e-9 || (last - 103.0).abs() < 1e-9 || last > 120.0,
        "ends at {last} Hz"
    );
    // Small steps between neighbours: no jump across a corner.
    let largest = |q: &HbPoint| q.point.amp_m.iter().copied().fold(0.0, f64::max);
    for w in pts.windows(2) {
        let df = (w[1].point.f_hz - w[0].point.f_hz).abs();
        let da = (largest(&w[1]) - largest(&w[0])).abs();
        assert!(
            df < 2.5 && da < 0.25 * largest(&w[0]).max(largest(&w[1])),
            "a jump at {} Hz: {df} Hz, {da} m",
            w[0].point.f_hz
        );
    }
}
