//! Harmonic balance on rings checked against independent truth: the tuned linear ring's
//! closed form and a mistuned ring's complex linear solve, the cyclic reduction against the full
//! ring (every law, both couplings), both against the time-domain steady state, the Jenkins
//! describing function at H = 1 against its closed form, and the energy per period.

use std::f64::consts::{PI, TAU};

use blade_couple::model::excitation::Chirp;
use blade_couple::model::samples::ring_engine_order_amplitude_m;
use blade_couple::model::{Params, topology};
use blade_couple::sim::dynamics::{Any, Layout, State};
use blade_couple::sim::hb::balance::Balance;
use blade_couple::sim::hb::bloch::Split;
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};
use blade_couple::sim::integrator::Integrator;
use blade_couple::sim::{Steady, SteadyPoint};

fn ring(pairs: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    p.set("model", "ring").unwrap();
    for (k, v) in pairs {
        p.set(k, v).unwrap_or_else(|e| panic!("{k} = {v}: {e}"));
    }
    p.validate().unwrap();
    p
}

fn with(p: &Params, pairs: &[(&str, &str)]) -> Params {
    let mut q = p.clone();
    for (k, v) in pairs {
        q.set(k, v).unwrap();
    }
    q
}

fn curve(p: &Params) -> Vec<HbPoint> {
    Hb::new(p, HbSettings::of(p))
        .unwrap()
        .map(|r| r.unwrap())
        .collect()
}

/// The HB point at one frequency.
fn at(p: &Params, f_hz: f64) -> HbPoint {
    let q = with(
        p,
        &[("f_start", &f_hz.to_string()), ("f_end", &f_hz.to_string())],
    );
    let mut pts = curve(&q);
    assert_eq!(pts.len(), 1);
    pts.remove(0)
}

#[test]
fn tuned_linear_ring_matches_the_closed_form_cyclic_and_full() {
    for (eo, kc) in [(0u64, 500.0), (5, 500.0), (12, 2000.0), (17, 300.0)] {
        for reduction in ["cyclic", "full"] {
            let p = ring(&[
                ("blades", "24"),
                ("eo", &eo.to_string()),
                ("kc", &kc.to_string()),
                ("ft", "0"),
                ("reduction", reduction),
                ("f_start", "110"),
                ("f_end", "118"),
            ]);
            let pts = curve(&p);
            assert!(pts.len() >= 5, "eo {eo} {reduction}: {} points", pts.len());
            for q in &pts {
                let exact =
                    ring_engine_order_amplitude_m((0.2, 1e5, 0.1, kc), 1.0, (eo, 24), q.point.f_hz);
                for (j, a) in q.point.amp_m.iter().enumerate() {
                    assert!(
                        (a / exact - 1.0).abs() < 1e-9,
                        "eo {eo} {reduction} blade {} at {} Hz: {a:e} vs {exact:e}",
                        j + 1,
                        q.point.f_hz
                    );
                }
            }
        }
    }
}

#[test]
fn mistuned_linear_ring_matches_the_complex_linear_solve() {
    use nalgebra::{Complex, DMatrix, DVector};
    let p = ring(&[
        ("blades", "9"),
        ("eo", "2"),
        ("kc", "1500"),
        ("ft", "0"),
        ("b1", "2"),
        ("mistuning", "0.03"),
        ("seed", "5"),
        ("f_start", "108"),
        ("f_end", "118"),
    ]);
    let sys = topology::build(&p);
    let (m, d, k) = sys.linear_matrices();
    let n = sys.dof();
    let pts = curve(&p);
    assert!(pts.len() > 10);
    for q in &pts {
        let w = TAU * q.point.f_hz;
        let a = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(k[(i, j)] - w * w * m[(i, j)], w * d[(i, j)])
        });
        let f = DVector::from_fn(n, |i, _| {
            let (c, s) = sys.forcing[i].cos_sin_delay();
            Complex::new(c, -s)
        });
        let y = a.lu().solve(&f).unwrap();
        for j in 0..n {
            let (got, exact) = (q.point.amp_m[j], y[j].norm());
            assert!(
                (got / exact - 1.0).abs() < 1e-9,
                "blade {} at {} Hz: {got:e} vs {exact:e}",
                j + 1,
                q.point.f_hz
            );
        }
    }
}

/// Tuned nonlinear rings of every kind of gap friction, on both couplings.
fn nonlinear_rings() -> Vec<(&'static str, Params)> {
    let base = [
        ("blades", "8"),
        ("eo", "3"),
        ("kc", "400"),
        ("f_start", "111"),
        ("f_end", "118"),
    ];
    let mut out = Vec::new();
    for coupling in ["shroud", "element"] {
        for (name, law) in [
            ("tanh", &[("law", "tanh"), ("vr", "0.02")][..]),
            ("atan", &[("law", "atan"), ("vr", "0.02")][..]),
            ("coulomb", &[("law", "coulomb")][..]),
            (
                "modified+rise",
                &[("law", "modified"), ("vr", "0"), ("rise", "1")][..],
            ),
            ("jenkins", &[("law", "jenkins"), ("kt", "3000")][..]),
        ] {
            let mut pairs: Vec<(&str, &str)> = base.to_vec();
            pairs.extend_from_slice(law);
            pairs.push(("coupling", coupling));
            let label: &'static str = Box::leak(format!("{coupling} {name}").into_boxed_str());
            out.push((label, ring(&pairs)));
        }
    }
    out
}

#[test]
fn the_cyclic_reduction_is_the_full_ring_for_every_law() {
    for (label, p) in nonlinear_rings() {
        let full = with(&p, &[("reduction", "full")]);
        for f in [112.0, 113.3, 115.0] {
            let (c, r) = (at(&p, f), at(&full, f));
            assert_eq!(c.point.amp_m.len(), r.point.amp_m.len());
            for (j, (a, b)) in c.point.amp_m.iter().zip(&r.point.amp_m).enumerate() {
                assert!(
                    (a / b - 1.0).abs() < 1e-7,
                    "{label} at {f} Hz, body {}: cyclic {a:e} vs full {b:e}",
                    j + 1
                );
            }
            for (a, b) in c.point.arel_m.iter().zip(&r.point.arel_m) {
                assert!(
                    (a / b - 1.0).abs() < 1e-6,
                    "{label} at {f} Hz: gap {a:e} vs {b:e}"
                );
            }
            // Every blade of the tuned travelling wave alike.
            let blades = &c.point.amp_m[..8];
            assert!(
                blades.iter().all(|a| (a / blades[0] - 1.0).abs() < 1e-9),
                "{label}"
            );
        }
    }
}

#[test]
fn ring_hb_matches_the_time_domain_steady_state() {
    for (label, p) in nonlinear_rings() {
        let q = with(
            &p,
            &[
                ("f_start", "112.6"),
                ("f_end", "114.2"),
                ("f_step", "1.6"),
                ("max_periods", "6000"),
            ],
        );
        let steady: Vec<SteadyPoint> = Steady::new(&q).unwrap().map(|r| r.unwrap()).collect();
        assert_eq!(steady.len(), 2);
        // The lightly damped 8-blade ring often keeps a slow beat of relative size above the
        // settling tolerance 1e-5 for all 6000 periods; its last period is compared. H = 7
        // holds the shroud rings to 0.5 %; the friction element converges slowly in H (as in
        // the element couple): 1.5 % at H = 7, moving onto the integration as H grows.
        let bound = if label.starts_with("shroud") {
            5e-3
        } else {
            1.5e-2
        };
        for s in &steady {
            let h = at(&p, s.point.f_hz);
            for j in 0..8 {
                let (a, b) = (h.point.amp_m[j], s.point.amp_m[j]);
                assert!(
                    (a / b - 1.0).abs() < bound,
                    "{label} at {} Hz, blade {}: HB {a:e} vs steady {b:e}",
                    s.point.f_hz,
                    j + 1
                );
            }
        }
    }
}

#[test]
fn the_element_ring_converges_in_h_onto_the_integration() {
    let (_, p) = nonlinear_rings()
        .into_iter()
        .find(|(l, _)| *l == "element coulomb")
        .unwrap();
    let q = with(
        &p,
        &[
            ("f_start", "114.2"),
            ("f_end", "114.2"),
            ("max_periods", "6000"),
        ],
    );
    let s = Steady::new(&q).unwrap().map(|r| r.unwrap()).next().unwrap();
    let err = |h: &str| {
        let a = at(&with(&p, &[("harmonics", h), ("samples", "4096")]), 114.2)
            .point
            .amp_m[0];
        (a / s.point.amp_m[0] - 1.0).abs()
    };
    let (e7, e15, e31) = (err("7"), err("15"), err("31"));
    assert!(
        e15 < e7 && e31 < e15,
        "H = 7, 15, 31: {e7:e}, {e15:e}, {e31:e}"
    );
}

#[test]
fn ring_hb_balances_the_energy_per_period() {
    for (label, p) in nonlinear_rings() {
        for reduction in ["cyclic", "full"] {
            let q = at(&with(&p, &[("reduction", reduction)]), 113.5);
            let [input, viscous, friction] = q.energy_j;
            assert!(input > 0.0 && friction >= 0.0, "{label}");
            assert!(
                (input - viscous - friction).abs() < 1e-6 * input,
                "{label} {reduction}: in {input:e}, viscous {viscous:e}, friction {friction:e}"
            );
        }
    }
}

/// The Jenkins element's one-harmonic describing function under u = A cos τ (Griffin): below
/// the slip amplitude a = Ft/kt a spring kt; above, with cos ψ = 1 − 2a/A, the in-phase
/// stiffness (kt/π)(ψ − sin 2ψ / 2) and the energy 4·Ft·(A − a) dissipated per cycle.
fn jenkins_describing_function(amp: f64, ft: f64, kt: f64) -> (f64, f64) {
    let a = ft / kt;
    if amp <= a {
        return (kt, 0.0);
    }
    let psi = (1.0 - 2.0 * a / amp).acos();
    (
        kt / PI * (psi - 0.5 * (2.0 * psi).sin()),
        4.0 * ft * (amp - a),
    )
}

/// The blade amplitude |Y| of the one-harmonic balance of a paper blade (m 0.2 kg, k 1e5 N/m,
/// b 0.1 N s/m, F0 1 N) at ω [rad/s] in anti-phase with its neighbours: each gap opens by 2Y
/// and carries N(2|Y|)·2Y, so the blade feels `factor`·N·Y (4 on a ring, two gaps; 2 in the
/// couple, one): the root of |Y|·|Z + factor·N(2|Y|)| = F0, by bisection.
fn describing_function_amplitude(w: f64, factor: f64, ft: f64, kt: f64) -> f64 {
    let (zr, zi) = (1e5 - 0.2 * w * w, w * 0.1);
    let mismatch = |y: f64| {
        let (ke, wd) = jenkins_describing_function(2.0 * y, ft, kt);
        let ce = wd / (PI * (2.0 * y).powi(2));
        y * (zr + factor * ke).hypot(zi + factor * ce) - 1.0
    };
    let (mut lo, mut hi) = (1e-12_f64, 1.0_f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if mismatch(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    (lo * hi).sqrt()
}

#[test]
fn anti_phase_jenkins_ring_at_one_harmonic_is_the_describing_function_solution() {
    // σ = π: neighbours in anti-phase, u = 2y per gap, each blade carries two gaps:
    // (k − mω² + iωb)·Y + 2·N(2|Y|)·2Y = F0, N = k_eq + i·W/(π·(2|Y|)²).
    let (ft, kt) = (0.3, 2000.0);
    let p = ring(&[
        ("blades", "8"),
        ("eo", "4"),
        ("law", "jenkins"),
        ("kt", &kt.to_string()),
        ("ft", &ft.to_string()),
        ("harmonics", "1"),
        ("samples", "4096"),
        ("f_start", "112"),
        ("f_end", "128"),
    ]);
    let pts = curve(&p);
    assert!(pts.len() > 10);
    let mut slipping = 0;
    for q in &pts {
        let w = TAU * q.point.f_hz;
        let y = describing_function_amplitude(w, 4.0, ft, kt);
        if 2.0 * y > ft / kt {
            slipping += 1;
        }
        let got = q.point.amp_m[0];
        // The sampled march resolves the slip instants to a sample (1/4096 of a period).
        assert!(
            (got / y - 1.0).abs() < 1e-3,
            "at {} Hz: HB {got:e} vs describing function {y:e}",
            q.point.f_hz
        );
    }
    assert!(slipping > 3, "the band reaches slip: {slipping} points");
    // Time integration (all harmonics) approaches the one-harmonic solution: within 1 % here.
    let q = with(
        &p,
        &[
            ("f_start", "113"),
            ("f_end", "125"),
            ("f_step", "6"),
            ("harmonics", "7"),
            ("samples", "1024"),
        ],
    );
    for s in Steady::new(&q).unwrap().map(|r| r.unwrap()) {
        assert!(s.settled);
        let h1 = at(&p, s.point.f_hz).point.amp_m[0];
        let a = s.point.amp_m[0];
        assert!(
            (h1 / a - 1.0).abs() < 1e-2,
            "at {} Hz: H = 1 {h1:e}, integration {a:e}",
            s.point.f_hz
        );
    }
}

#[test]
fn anti_phase_jenkins_couple_at_one_harmonic_is_the_describing_function_solution() {
    // ls/lr = 1/2: y2 = −y1, u = 2·y1, one contact: (k − mω² + iωb)·Y + N(2|Y|)·2Y = F0.
    let (ft, kt) = (0.3, 5000.0);
    let mut p = Params::default();
    for (k, v) in [
        ("law", "jenkins"),
        ("kt", "5000"),
        ("ft", "0.3"),
        ("ls", "1"),
        ("lr", "2"),
        ("harmonics", "1"),
        ("samples", "4096"),
        ("f_start", "112"),
        ("f_end", "122"),
    ] {
        p.set(k, v).unwrap();
    }
    let pts = curve(&p);
    assert!(pts.len() > 10);
    let mut slipping = 0;
    for q in &pts {
        let w = TAU * q.point.f_hz;
        let y = describing_function_amplitude(w, 2.0, ft, kt);
        slipping += usize::from(2.0 * y > ft / kt);
        let got = q.point.amp_m[0];
        assert!(
            (got / y - 1.0).abs() < 1e-3 && (q.point.amp_m[1] / y - 1.0).abs() < 1e-3,
            "at {} Hz: HB {got:e} vs describing function {y:e}",
            q.point.f_hz
        );
    }
    assert!(slipping > 3, "the band reaches slip: {slipping} points");
}

/// Stroboscopic increments |y((n+1)T) − y(nT)| / amplitude, period by period, of the whole
/// ring integrated from the harmonic-balance state of `q`; and the spread of the blades'
/// amplitudes (max − min over the blades of max |y| in the last period) relative to the mean.
fn integrate_from(p: &Params, rb: &Balance, q: &HbPoint, periods: usize) -> (Vec<f64>, f64) {
    integrate(p, rb, q, periods, false)
}

/// [`integrate_from`], with every event located to 1e-10 of a step where `precise`.
fn integrate(
    p: &Params,
    rb: &Balance,
    q: &HbPoint,
    periods: usize,
    precise: bool,
) -> (Vec<f64>, f64) {
    let sys = topology::build(p);
    let w = TAU * q.point.f_hz;
    let (y0, v0, g0) = rb.state_at_zero(&q.coefficients, w);
    let period = TAU / w;
    let steps = (period / p.dt_s).ceil() as u64;
    let chirp = Chirp {
        theta0_rad: 0.0,
        omega0_rad_s: w,
        alpha_rad_s2: 0.0,
        t0_s: 0.0,
    };
    let vmax = v0.iter().fold(0.0, |a: f64, x| a.max(x.abs()));
    let may: Vec<bool> = sys
        .contacts
        .iter()
        .map(|c| (v0[c.a] - v0[c.b]).abs() <= 1e-6 * vmax)
        .collect();
    let state = State::from_slices(&Any::of(&sys).unwrap(), &y0, &v0);
    let mut it =
        Integrator::<Any>::from_state(&sys, period / steps as f64, chirp, state, &may, &g0)
            .without_audit();
    if precise {
        it = it.with_precise_events();
    }
    let n = sys.sectors.count;
    let (mut prev, mut incs) = (y0, Vec::new());
    let mut peak = vec![0.0_f64; n];
    for k in 0..periods {
        for _ in 0..steps {
            it.step();
            if k + 1 == periods {
                for (pk, y) in peak.iter_mut().zip(&it.state().y) {
                    *pk = pk.max(y.abs());
                }
            }
        }
        let y = it.state().y.clone();
        let inc = y
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        incs.push(inc / q.point.amp_m[0]);
        prev = y;
    }
    let mean = peak.iter().sum::<f64>() / n as f64;
    let spread = peak.iter().cloned().fold(f64::MIN, f64::max)
        - peak.iter().cloned().fold(f64::MAX, f64::min);
    (incs, spread / mean)
}

#[test]
fn ring_points_called_unstable_grow_away_under_time_integration() {
    // Falling friction destabilises part of the travelling wave's curve, smooth (atan, rise
    // −1 s/m) or with true stick (modified at vr = 0, rise −1 s/m); the whole ring's monodromy
    // says where. Started on the worst point, the ring's own integration leaves it; started on
    // a stable point, it stays.
    for law in [
        &[("law", "atan"), ("vr", "0.05"), ("rise", "-1")][..],
        &[("law", "modified"), ("vr", "0"), ("rise", "-1")][..],
    ] {
        let mut pairs = vec![
            ("blades", "8"),
            ("eo", "3"),
            ("f_start", "111"),
            ("f_end", "118"),
        ];
        pairs.extend_from_slice(law);
        let p = ring(&pairs);
        let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
        let rb = hb.balance().clone();
        let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
        let unstable = pts.iter().filter(|q| q.stable == Some(false)).count();
        assert!(unstable >= 5, "{law:?}: {unstable} unstable points");
        let worst = pts
            .iter()
            .filter(|q| q.stable.is_some())
            .max_by(|a, b| a.multiplier.total_cmp(&b.multiplier))
            .unwrap();
        let calm = pts
            .iter()
            .filter(|q| q.stable == Some(true) && q.multiplier < 0.999)
            .max_by(|a, b| a.point.amp_m[0].total_cmp(&b.point.amp_m[0]))
            .unwrap();
        let periods = 600;
        let (grow, spread) = integrate_from(&p, &rb, worst, periods);
        // The growth of the increments' envelope (their largest in a window of 100 periods)
        // from periods 100–200 to the last 100: past the start, where the balance's own
        // error in the decaying modes still dominates, and over the beats of a complex pair.
        let envelope = |w: &[f64]| w.iter().cloned().fold(0.0, f64::max);
        let span = periods - 200;
        let predicted = worst.multiplier.powi(span as i32);
        let growth = envelope(&grow[periods - 100..]) / envelope(&grow[100..200]);
        eprintln!(
            "{law:?}: worst {:.3} Hz mu {:.5}: increments' envelope x{growth:.1} over {span} \
             periods (|mu|^n {predicted:.1}), blade spread {spread:.2e}",
            worst.point.f_hz, worst.multiplier
        );
        assert!(
            growth > 0.2 * predicted,
            "{law:?}: grew {growth}, |mu|^n {predicted}"
        );
        let (decay, _) = integrate_from(&p, &rb, calm, periods);
        assert!(
            decay[periods - 1] < 0.5 * decay[0],
            "{law:?} stable point: {:e} → {:e}",
            decay[0],
            decay[periods - 1]
        );
    }
}

#[test]
fn the_falling_rigid_ring_is_judged_at_every_point() {
    // The ring with falling rigid friction (a slip force that changes with the speed,
    // so the whole ring's monodromy is integrated): its curve goes through, and every point
    // carries a verdict — the event instants located to 1e-14 of a step, so the difference
    // quotients at 1e-5 and 1e-6 of the motion agree wherever the map is differentiable. On
    // the stretch where falling friction destabilises the wave (tests above) some points are
    // unstable and the rest of the curve stable.
    let p = ring(&[
        ("blades", "8"),
        ("eo", "3"),
        ("law", "modified"),
        ("vr", "0"),
        ("rise", "-1"),
        ("ft", "0.3"),
    ]);
    let pts = curve(&p);
    let last = pts.last().unwrap().point.f_hz;
    assert!(last > 113.2, "the curve stopped at {last} Hz");
    let undecided: Vec<f64> = (pts.iter())
        .filter(|q| q.stable.is_none())
        .map(|q| q.point.f_hz)
        .collect();
    assert!(undecided.is_empty(), "no verdict at {undecided:?} Hz");
    let unstable = pts.iter().filter(|q| q.stable == Some(false)).count();
    assert!(
        unstable >= 3 && unstable < pts.len() / 2,
        "{unstable} of {} unstable",
        pts.len()
    );
}

#[test]
fn a_rigid_coulomb_ring_judged_stable_returns_to_its_travelling_wave() {
    let p = ring(&[
        ("blades", "8"),
        ("eo", "3"),
        ("kc", "400"),
        ("law", "coulomb"),
        ("f_start", "111"),
        ("f_end", "118"),
    ]);
    let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
    let rb = hb.balance().clone();
    let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
    assert!(
        pts.iter().all(|q| q.stable == Some(true)),
        "every point judged stable"
    );
    let peak = pts
        .iter()
        .max_by(|a, b| a.point.amp_m[0].total_cmp(&b.point.amp_m[0]))
        .unwrap();
    let (incs, spread) = integrate_from(&p, &rb, peak, 1200);
    assert!(
        incs[1199] < 0.5 * incs[0],
        "{:e} → {:e}",
        incs[0],
        incs[1199]
    );
    // Alike within 0.2 %: where every gap of the ring sticks at once, the force circulating
    // round the loop is statically indeterminate and the integrator's choice (docs/PHYSICS.md,
    // Why jenkins) need not keep the wave's symmetry exactly (0.09 % here).
    assert!(spread < 2e-3, "the blades stay alike: spread {spread:e}");
}

#[test]
fn the_element_couple_at_half_delay_is_judged_stable_and_returns_to_its_solution() {
    // Fig. 12's ls/lr = 0.5 curve: the couples' earlier monodromy (one difference size, 1e-3
    // of the motion, events not located precisely) called 43 of its points unstable, with
    // multipliers up to 1.16. The one monodromy (two sizes that must agree, events located)
    // calls every point stable, and the time integration started on the peak's solution
    // returns to it.
    let mut p = Params::default();
    for (k, v) in [
        ("model", "element"),
        ("law", "coulomb"),
        ("ratio", "0.5"),
        ("f_start", "112.2"),
        ("f_end", "112.9"),
    ] {
        p.set(k, v).unwrap();
    }
    let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
    let rb = hb.balance().clone();
    let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
    assert!(
        pts.iter().all(|q| q.stable != Some(false)),
        "no point judged unstable"
    );
    let judged = pts.iter().filter(|q| q.stable == Some(true)).count();
    assert!(
        judged * 10 >= pts.len() * 9,
        "{judged} of {} judged",
        pts.len()
    );
    let peak = pts
        .iter()
        .max_by(|a, b| a.point.amp_m[0].total_cmp(&b.point.amp_m[0]))
        .unwrap();
    // Events located precisely: at ls/lr = 0.5 the element rests between two contacts that
    // reverse at the same instant, and located to the default precision the two reversals
    // kick it at some starts (112.5388197 Hz, not 112.538819699 Hz, the same solution).
    let (incs, _) = integrate(&p, &rb, peak, 1000, true);
    assert!(incs[999] < 0.5 * incs[0], "{:e} → {:e}", incs[0], incs[999]);
}

#[test]
fn a_jenkins_shroud_ring_judged_stable_returns_to_its_travelling_wave() {
    let p = ring(&[
        ("blades", "8"),
        ("eo", "3"),
        ("kc", "400"),
        ("law", "jenkins"),
        ("kt", "3000"),
        ("f_start", "111"),
        ("f_end", "118"),
    ]);
    let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
    let rb = hb.balance().clone();
    let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
    // The exact switching monodromy judges every point.
    let judged = pts.iter().filter(|q| q.stable.is_some()).count();
    assert_eq!(judged, pts.len(), "{judged} of {} judged", pts.len());
    assert!(pts.iter().all(|q| q.stable != Some(false)));
    let peak = pts
        .iter()
        .filter(|q| q.stable == Some(true))
        .max_by(|a, b| a.point.amp_m[0].total_cmp(&b.point.amp_m[0]))
        .unwrap();
    let (incs, spread) = integrate_from(&p, &rb, peak, 400);
    assert!(incs[399] < 0.5 * incs[0], "{:e} → {:e}", incs[0], incs[399]);
    assert!(spread < 1e-4, "the blades stay alike: spread {spread:e}");
}

#[test]
fn anti_phase_coulomb_ring_meets_the_energy_balance_by_hb() {
    // σ = π: every gap slides at 2ẏ; each blade is an oscillator with friction 2Ft and springs
    // 4kc: at ω0² = (k + 4kc)/m the peak (F0 − 8Ft/π)/(b ω0) (samples::ring_anti_phase_…).
    use blade_couple::model::samples::ring_anti_phase_coulomb_peak_m;
    let (m, k, b, kc, ft): (f64, f64, f64, f64, f64) = (0.2, 1e5, 2.0, 1000.0, 0.2);
    let f_res = ((k + 4.0 * kc) / m).sqrt() / TAU;
    let exact = ring_anti_phase_coulomb_peak_m(m, k, b, kc, 1.0, ft);
    for reduction in ["cyclic", "full"] {
        let p = ring(&[
            ("blades", "6"),
            ("eo", "3"),
            ("kc", "1000"),
            ("b1", "2"),
            ("ft", "0.2"),
            ("reduction", reduction),
        ]);
        let q = at(&p, f_res);
        for (j, a) in q.point.amp_m.iter().enumerate() {
            assert!(
                (a / exact - 1.0).abs() < 1e-3,
                "{reduction} blade {}: {a:e} vs {exact:e}",
                j + 1
            );
        }
        for u in &q.point.arel_m {
            assert!(
                (u / (2.0 * exact) - 1.0).abs() < 1e-3,
                "{reduction} gap {u:e}"
            );
        }
    }
}
#[test]
fn a_jenkins_ring_s_exact_monodromy_is_the_whole_ring_s_integrated_one() {
    // The switching linearisation's monodromy (sim::hb::switching) on the whole wheel, from the
    // cyclic reduction's expanded coefficients, against the event-driven integrator's
    // finite-difference monodromy of the full nonsmooth dynamics (at a quarter of the default
    // step), on 8- and 24-blade Jenkins shroud rings, off the curve's points.
    use blade_couple::sim::hb::{stability, switching};
    for (blades, eo) in [("8", "3"), ("24", "6")] {
        let mut compared = 0;
        for f in ["112.6", "113.4", "114.2", "116.0"] {
            let p = ring(&[
                ("blades", blades),
                ("eo", eo),
                ("kc", "400"),
                ("law", "jenkins"),
                ("kt", "3000"),
                ("f_start", f),
                ("f_end", f),
            ]);
            let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
            let balance = hb.balance().clone();
            let point = hb.map(|r| r.unwrap()).next().unwrap();
            let w = TAU * point.point.f_hz;
            let x = &point.coefficients;
            let system = topology::build(&p);
            let exact = switching::largest_multiplier(
                &Split::new(&system, &balance.expand(x)),
                balance.aft(),
                w,
            )
            .unwrap();
            // The point reports it.
            assert_eq!(point.multiplier, exact, "{blades} blades at {f} Hz");
            let (y0, v0, g0) = balance.state_at_zero(x, w);
            let Some(integrated) =
                stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / 4.0)
            else {
                continue;
            };
            compared += 1;
            assert!(
                (exact - integrated).abs() < 1e-6,
                "{blades} blades at {f} Hz: exact {exact:.8}, integrated {integrated:.8}"
            );
        }
        assert!(compared >= 3, "{blades} blades: {compared} compared");
    }
}

#[test]
fn every_point_of_a_jenkins_element_ring_is_judged_as_the_integration_judges_it() {
    // The friction-element ring (a light element between each pair of blades, two Jenkins
    // contacts each): the integrated whole-ring monodromy decided 26 of its 65 points, its two
    // difference sizes disagreeing at the others; the exact switching monodromy decides all,
    // and agrees with the integration at 1/16 of the step where that decides (at 112.78 Hz:
    // exact 0.9911539 at H = 7, 0.9911608 at 15; integrated 0.9912273 at dt/4, 0.9911607 at
    // dt/16: the integration's own error at dt/4 is the larger).
    use blade_couple::sim::hb::stability;
    let p = ring(&[
        ("blades", "8"),
        ("eo", "3"),
        ("coupling", "element"),
        ("law", "jenkins"),
        ("kt", "3000"),
    ]);
    let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
    let balance = hb.balance().clone();
    let pts: Vec<HbPoint> = hb.map(|r| r.unwrap()).collect();
    assert!(pts.len() > 40);
    assert!(pts.iter().all(|q| q.stable.is_some()), "every point judged");
    let system = topology::build(&p);
    let mut compared = 0;
    for q in pts.iter().step_by(pts.len() / 4) {
        let w = TAU * q.point.f_hz;
        let (y0, v0, g0) = balance.state_at_zero(&q.coefficients, w);
        if let Some(integrated) =
            stability::largest_multiplier(&system, &y0, &v0, &g0, w, p.dt_s / 16.0)
        {
            compared += 1;
            assert!(
                (q.multiplier - integrated).abs() < 1e-5,
                "at {} Hz: exact {}, integrated {integrated}",
                q.point.f_hz,
                q.multiplier
            );
        }
    }
    assert!(compared >= 2, "{compared} compared");
}
