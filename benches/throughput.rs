//! Engine throughput in RK4 steps per second on the reference workload of
//! ../shared/bench/README.md (2-DOF, modified Coulomb vr = 2 m/s, 111.5 → 113.5 Hz at
//! 0.25 rad/s², dt = 1e-4 s: 502 655 steps) and its friction-element variant, plus the same
//! sweeps with true-stick Coulomb friction (event handling) and a Jenkins couple; and rings of
//! 24 and 120 blades (the same integrator on vectors) in blade-steps per second (RK4 steps ×
//! blades), against the couple's on the same short sweep.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

/// The binary's allocator (src/main.rs), so that the benches time what the command line runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use blade_couple::model::Params;
use blade_couple::sim::Sweep;

fn workload(sets: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in [("ft", "0.3"), ("f_start", "111.5"), ("f_end", "113.5")]
        .iter()
        .chain(sets)
    {
        p.set(k, v).unwrap();
    }
    p.validate().unwrap();
    p
}

/// The base parameters of the embedded preset `name` with `sets` over them.
fn preset_base(name: &str, sets: &[(&str, &str)]) -> Params {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    blade_couple::preset::Preset::load(name, &sets)
        .unwrap()
        .base
}

fn sweeps(c: &mut Criterion) {
    let cases = [
        (
            "direct_modified_vr2",
            workload(&[("law", "modified"), ("vr", "2"), ("ratio", "0.7")]),
        ),
        (
            "element_modified_vr0.2",
            workload(&[
                ("model", "element"),
                ("law", "modified"),
                ("vr", "0.2"),
                ("ratio", "0.8"),
            ]),
        ),
        (
            "direct_coulomb_stick",
            workload(&[("law", "coulomb"), ("ratio", "0.7")]),
        ),
        (
            "element_coulomb_stick",
            workload(&[("model", "element"), ("law", "coulomb"), ("ratio", "0.8")]),
        ),
        (
            "direct_jenkins_kt2000",
            workload(&[("law", "jenkins"), ("kt", "2000"), ("ratio", "0.7")]),
        ),
    ];
    let mut g = c.benchmark_group("sweep_rk4_steps");
    g.sample_size(20);
    for (name, p) in &cases {
        let steps = Sweep::new(p).unwrap().total_steps();
        g.throughput(Throughput::Elements(steps));
        g.bench_function(*name, |b| {
            b.iter(|| {
                let mut peak: f64 = 0.0;
                for pt in Sweep::new(p).unwrap() {
                    peak = peak.max(pt.unwrap().amp_m[0]);
                }
                peak
            })
        });
    }
    g.finish();
}

/// RK4 throughput in blade-steps/s (steps × blades): a short sweep (112 → 112.5 Hz at
/// 2 rad/s², 15 708 steps) of shroud rings with Jenkins contacts (kt 2000 N/m, Ft 0.3 N,
/// eo = 3) and with rigid Coulomb contacts, against the direct couple (fixed-size path) on the
/// same sweep.
fn rings(c: &mut Criterion) {
    let short = [
        ("f_start", "112"),
        ("f_end", "112.5"),
        ("accel", "2"),
        ("ratio", "0.7"),
    ];
    let ring = |n: &str, law: &[(&'static str, &'static str)]| {
        let mut sets: Vec<(&str, &str)> = short.to_vec();
        sets.extend([("model", "ring"), ("blades", n), ("eo", "3")]);
        sets.extend_from_slice(law);
        workload(&sets)
    };
    let jenkins = [("law", "jenkins"), ("kt", "2000")];
    let coulomb = [("law", "coulomb")];
    let cases = [
        ("couple_direct_coulomb", workload(&short), 2u64),
        ("ring24_jenkins", ring("24", &jenkins), 24),
        ("ring120_jenkins", ring("120", &jenkins), 120),
        ("ring24_coulomb", ring("24", &coulomb), 24),
        ("ring120_coulomb", ring("120", &coulomb), 120),
    ];
    let mut g = c.benchmark_group("blade_steps");
    g.sample_size(10);
    for (name, p, blades) in &cases {
        let steps = Sweep::new(p).unwrap().total_steps();
        g.throughput(Throughput::Elements(steps * blades));
        g.bench_function(*name, |b| {
            b.iter(|| {
                let mut peak: f64 = 0.0;
                for pt in Sweep::new(p).unwrap() {
                    peak = peak.max(pt.unwrap().amp_m[0]);
                }
                peak
            })
        });
    }
    g.finish();
}

/// Whole harmonic-balance curves with stability at default settings (H = 7, N = 1024): the
/// direct couple over the fig07 band, the element over the fig12 band; and the same bands by
/// the stepped-sine steady state at f_step = 0.05 Hz, for the ratio.
fn hb_curves(c: &mut Criterion) {
    use blade_couple::sim::Steady;
    use blade_couple::sim::hb::{Hb, HbSettings};
    let direct = workload(&[("ratio", "0.7"), ("f_start", "111.75"), ("f_end", "113.25")]);
    let element = workload(&[
        ("model", "element"),
        ("ratio", "0.8"),
        ("f_start", "111.75"),
        ("f_end", "113.25"),
    ]);
    let mut g = c.benchmark_group("steady_curve");
    g.sample_size(10);
    for (name, p) in [("direct_hb", &direct), ("element_hb", &element)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                Hb::new(p, HbSettings::of(p))
                    .unwrap()
                    .map(|r| r.unwrap().point.amp_m[0])
                    .fold(0.0, f64::max)
            })
        });
    }
    for (name, p) in [
        ("direct_stepped_sine", &direct),
        ("element_stepped_sine", &element),
    ] {
        let mut p = p.clone();
        p.set("f_step", "0.05").unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                Steady::new(&p)
                    .unwrap()
                    .map(|r| r.unwrap().point.amp_m[0])
                    .fold(0.0, f64::max)
            })
        });
    }
    g.finish();
}

/// Whole harmonic-balance curves of a tuned Jenkins shroud ring (ring-eo's blades and contacts,
/// 111.5 → 117.5 Hz, σ = 45°), without stability (the whole ring's monodromy is a cost per
/// point of its own): the cyclic reduction at N = 24 (eo 3) and N = 120 (eo 15), and the full
/// ring at N = 24 and N = 120.
fn ring_hb_curves(c: &mut Criterion) {
    use blade_couple::sim::hb::{Hb, HbSettings};
    let ring = |n: &str, eo: &str, reduction: &str| {
        workload(&[
            ("model", "ring"),
            ("blades", n),
            ("eo", eo),
            ("law", "jenkins"),
            ("kt", "2000"),
            ("ft", "0.3"),
            ("f_start", "111.5"),
            ("f_end", "117.5"),
            ("reduction", reduction),
        ])
    };
    let mut g = c.benchmark_group("ring_hb_curve");
    g.sample_size(10);
    for (name, p) in [
        ("cyclic_n24", ring("24", "3", "cyclic")),
        ("cyclic_n120", ring("120", "15", "cyclic")),
        ("full_n24", ring("24", "3", "full")),
        ("full_n120", ring("120", "15", "full")),
    ] {
        let settings = HbSettings {
            stability: false,
            ..HbSettings::of(&p)
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                Hb::new(&p, settings)
                    .unwrap()
                    .map(|r| r.unwrap().point.amp_m[0])
                    .fold(0.0, f64::max)
            })
        });
    }
    g.finish();
}

/// What `run --mode hb` does on a tuned shroud ring (kc 200 N/m, Ft 0.3 N, the band
/// 111.5 → 113.5 Hz, eo = N/4): the curve with every point's stability, at N = 24 and
/// N = 120, for a smooth law (tanh, vr 0.02 m/s: Hill per wave number), rigid stick (coulomb)
/// and Jenkins (kt 2000 N/m; both the exact switching monodromy on the Bloch waves of a
/// 4-blade cell).
fn ring_hb_with_stability(c: &mut Criterion) {
    use blade_couple::sim::hb::{Hb, HbSettings};
    let ring = |n: &str, eo: &str, law: &[(&str, &str)]| {
        let mut sets = vec![
            ("model", "ring"),
            ("blades", n),
            ("eo", eo),
            ("kc", "200"),
            ("ft", "0.3"),
        ];
        sets.extend_from_slice(law);
        workload(&sets)
    };
    let tanh = [("law", "tanh"), ("vr", "0.02")];
    let coulomb = [("law", "coulomb")];
    let jenkins = [("law", "jenkins"), ("kt", "2000")];
    let mut g = c.benchmark_group("ring_hb_stability");
    g.sample_size(10);
    for (name, p) in [
        ("tanh_n24", ring("24", "6", &tanh)),
        ("tanh_n120", ring("120", "30", &tanh)),
        ("coulomb_n24", ring("24", "6", &coulomb)),
        ("coulomb_n120", ring("120", "30", &coulomb)),
        ("jenkins_n24", ring("24", "6", &jenkins)),
        ("jenkins_n120", ring("120", "30", &jenkins)),
    ] {
        let settings = HbSettings::of(&p);
        assert!(settings.stability);
        g.bench_function(name, |b| {
            b.iter(|| {
                Hb::new(&p, settings)
                    .unwrap()
                    .map(|r| r.unwrap().multiplier)
                    .fold(0.0, f64::max)
            })
        });
    }
    g.finish();
}

/// What `run --mode hb` does under the 2-D contact law (stability included, as the command
/// line's default): the `zshroud` preset's couple at α = 30° (the integrated monodromy judges
/// it) against the same couple under the Jenkins law it becomes at α = 0 (Ft = μ·n0 = 0.3 N,
/// the exact switching monodromy); and the `zshroud-ring` preset's 24-blade ring at α = 30°
/// by its cyclic reduction, the curve alone and with stability.
fn contact2d_curves(c: &mut Criterion) {
    use blade_couple::sim::hb::{Hb, HbSettings};
    let couple = |sets: &[(&str, &str)]| preset_base("zshroud", sets);
    let jenkins = couple(&[("law", "jenkins"), ("ft", "0.3")]);
    let contact = couple(&[("alpha", "30")]);
    let ring = preset_base("zshroud-ring", &[("alpha", "30")]);
    let mut g = c.benchmark_group("contact2d_curve");
    g.sample_size(10);
    let curve = |p: &Params, settings: HbSettings| {
        Hb::new(p, settings)
            .unwrap()
            .map(|r| r.unwrap().point.amp_m[0])
            .fold(0.0, f64::max)
    };
    for (name, p, stability) in [
        ("couple_jenkins", &jenkins, true),
        ("couple_contact2d", &contact, true),
        ("ring_n24_cyclic", &ring, false),
        ("ring_n24_cyclic_stability", &ring, true),
    ] {
        let settings = HbSettings {
            stability,
            ..HbSettings::of(p)
        };
        g.bench_function(name, |b| b.iter(|| curve(p, settings)));
    }
    g.finish();
}

/// What `run --mode hb` does on beam blades (stability included, as the command line's
/// default): the `beam-couple` preset's couple at ls/lr = 0.75 under the Jenkins law (the
/// 10-element beam reduced onto its tip with 3 modes, and with every mode kept: 20 DOFs a
/// blade; a 20-element beam with every mode: 40 DOFs) against the one-mode blade's couple; and
/// the `beam-ring` preset's 24-blade ring at Ft = 1 N by its cyclic reduction.
fn beam_curves(c: &mut Criterion) {
    use blade_couple::sim::hb::{Hb, HbSettings};
    let jenkins = [("law", "jenkins"), ("ratio", "0.75")];
    let couple = |sets: &[(&str, &str)]| preset_base("beam-couple", &[&jenkins[..], sets].concat());
    let mode = couple(&[("blade", "mode")]);
    let beam = couple(&[]);
    let beam_all = couple(&[("beam_modes", "19")]);
    let beam_40 = couple(&[("beam_elements", "20"), ("beam_modes", "39")]);
    let ring = preset_base("beam-ring", &[("ft", "1")]);
    let mut g = c.benchmark_group("beam_curve");
    g.sample_size(10);
    let curve = |p: &Params| {
        Hb::new(p, HbSettings::of(p))
            .unwrap()
            .map(|r| r.unwrap().point.amp_m[0])
            .fold(0.0, f64::max)
    };
    for (name, p) in [
        ("couple_mode_blade", &mode),
        ("couple_beam_3_modes", &beam),
        ("couple_beam_20_dof", &beam_all),
        ("couple_beam_40_dof", &beam_40),
        ("ring_n24_beam", &ring),
    ] {
        g.bench_function(name, |b| b.iter(|| curve(p)));
    }
    g.finish();
}

/// The mistuning study's samples in samples per second: one frictional wheel of the
/// `ring-mistuning` preset (24 blades, Jenkins shrouds, mistuning 0.02), the same wheel without
/// friction (linear, by its modes), and 8 frictional samples on a pool of 1 and of 2 threads
/// (the speed-up from the second core).
fn mistuning_samples(c: &mut Criterion) {
    use blade_couple::report::mistuning::study::MistuningStudy;
    use blade_couple::report::mistuning::{MistuningSpec, solve_sample, tuned_peak};
    use blade_couple::report::queue::Queue;
    use blade_couple::sim::study::Study;
    let spec = |sets: &[(&str, &str)]| {
        let base = preset_base("ring-mistuning", sets);
        MistuningSpec::new(base, String::new(), 1000).unwrap()
    };
    let mut g = c.benchmark_group("mistuning_sample");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1));
    for (name, s) in [("frictional", spec(&[])), ("linear", spec(&[("ft", "0")]))] {
        let tuned = tuned_peak(&s).unwrap().peak_m;
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                solve_sample(&s, tuned, i % 1000).outcome.unwrap().af
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("mistuning_8_samples");
    g.sample_size(10);
    g.throughput(Throughput::Elements(8));
    let s = spec(&[]);
    let tuned = tuned_peak(&s).unwrap().peak_m;
    let which: Vec<usize> = (0..8).collect();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let study =
                        MistuningStudy::new(s.clone(), Queue::new(which.clone()), Some(tuned));
                    study.run_to_end().unwrap().len()
                })
            })
        });
    }
    g.finish();
}

// No plots: plotters is built with an embedded-font backend for our figures, and criterion's
// plots would look for system fonts.
/// The explorer's steady (HB) curve of a 24-blade ring, in curves per second: what its worker
/// computes after a parameter changes (`Run::start` and `drive_steady` to the end, at the
/// explorer's 256 samples, with stability where `judges_cheaply`), for the ring-eo preset's
/// Jenkins wheel at eo = 3 and 6, the same with coulomb, and a mistuned (0.02) Jenkins wheel.
fn explorer_steady_curves(c: &mut Criterion) {
    use blade_couple::tui::worker::Run;
    let params = |sets: &[(&str, &str)]| preset_base("ring-eo", sets);
    let mut g = c.benchmark_group("explorer_steady_curve");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1));
    for (name, p) in [
        ("jenkins_eo3", params(&[("eo", "3")])),
        ("jenkins_eo6", params(&[("eo", "6")])),
        ("coulomb_eo6", params(&[("eo", "6"), ("law", "coulomb")])),
        (
            "jenkins_mistuned",
            params(&[("eo", "3"), ("mistuning", "0.02")]),
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut run = Run::start(0, &p).unwrap();
                let mut reports = 0;
                while run.steady_pending() {
                    reports += run.drive_steady(u64::MAX, None).len();
                }
                reports
            })
        });
    }
    g.finish();
}

/// The damper curve of the ring-damper preset (24 blades, eo 6, Jenkins shrouds, cyclic HB) over
/// Ft = 0 … 20 N by 0.5 N (41 values, the optimum refined, the free and stuck limits), in curves
/// per second: what `blade-couple damper --vary ft=0:20:0.5` computes.
fn damper_curves(c: &mut Criterion) {
    use blade_couple::report::damper::DamperSpec;
    use blade_couple::report::map::parse_axis;
    let spec = DamperSpec {
        base: preset_base("ring-damper", &[]),
        axis: parse_axis("--vary", "ft=0:20:0.5").unwrap(),
        samples: 0,
    };
    spec.check().unwrap();
    let mut g = c.benchmark_group("damper_curve");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1));
    g.bench_function("ring_damper_ft_0_20", |b| {
        b.iter(|| spec.run(&|| {}).unwrap().optimum.value)
    });
    g.finish();
}

/// One nonlinear mode's backbone by EPMC (ring-damper at its optimum Ft = 1.05 N, 60
/// amplitudes from 1 µm to 30 mm) with its synthesised forced peak and the full balance's, in
/// backbones per second: what `blade-couple modes --set ft=1.05` computes.
fn backbones(c: &mut Criterion) {
    use blade_couple::report::modes::{modes, parse_amplitudes};
    use blade_couple::sim::hb::epmc::Shape;
    let p = preset_base("ring-damper", &[("ft", "1.05")]);
    let amplitudes = parse_amplitudes("1e-6:3e-2:60").unwrap();
    let mut g = c.benchmark_group("modes_backbone");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1));
    g.bench_function("ring_damper_optimum", |b| {
        b.iter(|| {
            modes(&p, Shape::AntiPhase, &amplitudes)
                .unwrap()
                .backbone
                .len()
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = sweeps, rings, hb_curves, ring_hb_curves, ring_hb_with_stability,
        explorer_steady_curves, mistuning_samples, damper_curves, backbones, contact2d_curves, beam_curves
}
criterion_main!(benches);
