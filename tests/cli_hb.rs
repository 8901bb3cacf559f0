//! The harmonic-balance study from the command line: `run --mode hb` and `map --mode hb`.

use std::process::Command;

use blade_couple::model::samples::linear_peak_m;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

#[test]
fn run_hb_writes_stability_and_convergence_columns() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hb.csv");
    let st = bin()
        .args(["run", "--mode", "hb", "--set", "ratio=0.7", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "f_hz,a1_m,a2_m,arel_m,phase1_deg,phase2_deg,stable,multiplier,top_harmonic_share,\
         bifurcation"
    );
    // A stable curve without folds: no bifurcation anywhere.
    assert!(
        text.lines().skip(1).all(|l| l.ends_with(',')),
        "no bifurcation"
    );
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| {
            let l = l.strip_suffix(',').unwrap();
            l.split(',').map(|x| x.parse().unwrap()).collect()
        })
        .collect();
    assert!(rows.len() > 50, "{} points", rows.len());
    let f: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    // From f_start to f_end (the CSV writes f in full: f = Ω/2π may be an ulp off).
    assert!(
        (f[0] - 111.75).abs() < 1e-9 && (f.last().unwrap() - 113.25).abs() < 1e-9,
        "from f_start to f_end: {} … {}",
        f[0],
        f.last().unwrap()
    );
    assert!(
        rows.iter().all(|r| r[6] == 1.0 && r[7] <= 1.0001),
        "stable everywhere"
    );
}

#[test]
fn run_hb_names_the_folds_and_neimark_sacker_points_of_its_curve() {
    // Friction that falls steeply with the speed: the curve folds twice on each side of the
    // resonance, and the resonance loses stability between them (tests/bifurcation.rs checks
    // where). The located points sit in continuation order, each a solution of the curve.
    let o = bin()
        .args(["run", "--mode", "hb", "--out", "-"])
        .args(["--set", "law=atan", "--set", "vr=0.02", "--set", "rise=-2"])
        .args(["--set", "ratio=0.5", "--set", "ft=1"])
        .args(["--set", "f_start=110", "--set", "f_end=116"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8(o.stdout).unwrap();
    let words: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap())
        .filter(|w| !w.is_empty())
        .collect();
    assert_eq!(
        words,
        ["fold", "fold", "ns", "ns", "ns", "ns", "fold", "fold"],
        "{text}"
    );
    // Each fold is a turn of the curve: its neighbours both lie on one side of it.
    let f: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    for (i, l) in text.lines().skip(1).enumerate() {
        if l.ends_with(",fold") {
            assert!((f[i - 1] - f[i]) * (f[i + 1] - f[i]) > 0.0, "{l}");
        }
    }
}

#[test]
fn bad_harmonic_balance_settings_exit_2_naming_the_field() {
    for (set, field) in [
        ("harmonics=4", "harmonics"),
        ("samples=15", "samples"),
        ("samples=10", "samples"),
    ] {
        let o = bin()
            .args(["run", "--mode", "hb", "--set", set])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("`{field}`")), "{set}: {err}");
        assert!(o.stdout.is_empty(), "{set}: nothing half-written");
    }
}

#[test]
fn map_hb_gives_the_steady_peak_and_shards_merge_to_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n);
    let grid = [
        "--x",
        "ratio=0.5:1:0.25",
        "--y",
        "ft=0:0.3:0.3",
        "--mode",
        "hb",
    ];
    assert!(
        bin()
            .arg("map")
            .args(grid)
            .arg("--out")
            .arg(path("all.csv"))
            .status()
            .unwrap()
            .success()
    );
    for i in 0..2 {
        let shard = format!("{i}/2");
        assert!(
            bin()
                .arg("map")
                .args(grid)
                .args(["--shard", &shard, "--out"])
                .arg(path(&format!("s{i}.csv")))
                .status()
                .unwrap()
                .success()
        );
    }
    assert!(
        bin()
            .args(["map", "--merge"])
            .arg(path("s0.csv"))
            .arg(path("s1.csv"))
            .arg("--out")
            .arg(path("merged.csv"))
            .status()
            .unwrap()
            .success()
    );
    let all = std::fs::read_to_string(path("all.csv")).unwrap();
    assert_eq!(all, std::fs::read_to_string(path("merged.csv")).unwrap());
    assert!(
        all.lines()
            .next()
            .unwrap()
            .ends_with(",stable,max_multiplier"),
        "{all}"
    );
    // Ft = 0: a linear couple, stable everywhere; its largest multiplier e^{−bT/2m} at the
    // band's top, f_end = 113.25 Hz.
    let bare = (-0.25f64 / 113.25).exp();
    for line in all.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let n = f.len();
        assert_eq!(f[n - 2], "1", "{line}");
        if f[3] == "0" {
            let mu: f64 = f[n - 1].parse().unwrap();
            assert!((mu - bare).abs() < 1e-6, "{line}: {mu} vs {bare}");
        }
    }
    // Ft = 0 cells: the linear steady peak (the continuation's highest point refined by the
    // parabola through its neighbours).
    let exact = linear_peak_m(0.2, 1e5, 0.1, 1.0);
    for line in all
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(3) == Some("0"))
    {
        let a1: f64 = line.split(',').nth(4).unwrap().parse().unwrap();
        assert!(
            (a1 / exact - 1.0).abs() < 1e-3,
            "{line}: {a1:e} vs {exact:e}"
        );
    }
    // A sweep's shards and a harmonic balance's do not mix.
    let sweep_shard = path("sweep0.csv");
    assert!(
        bin()
            .args([
                "map",
                "--x",
                "ratio=0.5:1:0.25",
                "--y",
                "ft=0:0.3:0.3",
                "--shard",
                "0/2",
                "--out"
            ])
            .arg(&sweep_shard)
            .status()
            .unwrap()
            .success()
    );
    let o = bin()
        .args(["map", "--merge"])
        .arg(&sweep_shard)
        .arg(path("s1.csv"))
        .arg("--out")
        .arg(path("mixed.csv"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_map_by_harmonic_balance_says_where_the_steady_state_is_unstable() {
    // Friction that falls with the sliding speed (atan, rise −1 s/m) makes part of the couple's
    // curve unstable at ls/lr = 0.5; with rise 0 it is stable throughout.
    let o = bin()
        .args([
            "map",
            "--x",
            "rise=-1:0:1",
            "--y",
            "ratio=0.5:1:0.5",
            "--mode",
            "hb",
        ])
        .args(["--set", "law=atan", "--set", "vr=0.05", "--out", "-"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (rise, ratio, stable, mu) = (
        col("rise"),
        col("ratio"),
        col("stable"),
        col("max_multiplier"),
    );
    let mut seen = 0;
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let m: f64 = f[mu].parse().unwrap();
        if f[rise] == "-1" && f[ratio] == "0.5" {
            assert_eq!(f[stable], "0", "{l}");
            assert!(m > 1.0001, "{l}");
        } else if f[rise] == "0" {
            assert_eq!(f[stable], "1", "{l}");
            assert!(m <= 1.0, "{l}");
        }
        seen += 1;
    }
    assert_eq!(seen, 4);
}

/// `start = steady` under the Jenkins law (refused until the one integrator could start a
/// Jenkins contact on its spring force): the sweep's first period has the harmonic balance's
/// amplitude at f_start, where a sweep from rest starts near zero.
#[test]
fn a_jenkins_sweep_starts_on_the_steady_state_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str], name: &str| -> Vec<f64> {
        let out = dir.path().join(name);
        let mut args = vec!["run", "--set", "law=jenkins", "--set", "kt=2000"];
        args.extend_from_slice(&["--set", "ratio=0.7", "--set", "f_start=112.2"]);
        args.extend_from_slice(extra);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = head.iter().position(|h| *h == "a1_m").unwrap();
        lines
            .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
            .collect()
    };
    let hb = run(&["--mode", "hb", "--set", "f_end=112.2"], "hb.csv")[0];
    let steady = run(&["--set", "start=steady", "--set", "f_end=112.4"], "s.csv");
    let rest = run(&["--set", "f_end=112.4"], "r.csv");
    assert!(
        (steady[0] - hb).abs() < 1e-3 * hb,
        "{} vs HB {hb}",
        steady[0]
    );
    assert!(rest[0] < 0.2 * hb, "from rest {} vs {hb}", rest[0]);
}

/// `run --mode hb` prints each member's peak refined between the continuation's points: for the
/// blades in phase (ls/lr = 1, the contact never slips) the linear oscillator's closed-form
/// peak F0/(b·ω_d), at or above the highest point of the CSV.
#[test]
fn run_hb_prints_the_refined_peak_of_each_member() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hb.csv");
    let o = bin()
        .args(["run", "--mode", "hb", "--set", "ratio=1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err
        .lines()
        .find(|l| l.starts_with("peak (refined between points): a1 "))
        .unwrap_or_else(|| panic!("{err}"));
    let a1: f64 = line
        .split("a1 ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let exact = blade_couple::model::samples::linear_peak_m(0.2, 1e5, 0.1, 1.0);
    assert!((a1 / exact - 1.0).abs() < 1e-5, "{a1} vs {exact}");
    assert!(line.contains("arel no peak"), "{line}");
    let text = std::fs::read_to_string(&out).unwrap();
    let highest = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(
        a1 >= highest * (1.0 - 1e-6),
        "{a1} below the highest point {highest}"
    );
}

#[test]
fn a_tuned_wheel_s_hb_csv_names_its_least_stable_wave_number() {
    // Judged per wave number (a smooth law under the cyclic reduction): every row has a
    // verdict and the offset p of its least stable wave (0 … N/2). In phase (wave number
    // eo − p = 0) the shrouds never slide, so far from resonance the least stable motion is
    // the bare blades' (|μ| = e^{−bT/2m}) at p = eo.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ring.csv");
    let st = bin()
        .args(["run", "--mode", "hb", "--out"])
        .arg(&out)
        .args(["--set", "model=ring", "--set", "blades=12", "--set", "eo=4"])
        .args(["--set", "law=tanh", "--set", "vr=0.02", "--set", "kc=200"])
        .status()
        .unwrap();
    assert!(st.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (stable, mu, wave) = (col("stable"), col("multiplier"), col("wave_offset"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 20);
    for r in &rows {
        assert!(r[stable] == "1" || r[stable] == "0", "{r:?}");
        let p: usize = r[wave].parse().unwrap();
        assert!(p <= 6, "{r:?}");
    }
    let first = &rows[0];
    let f: f64 = first[0].parse().unwrap();
    let bare = (-0.5 * 0.1 / 0.2 / f).exp();
    let m: f64 = first[mu].parse().unwrap();
    assert!((m - bare).abs() < 1e-6, "{m} vs {bare}");
    assert_eq!(first[wave], "4");
}

/// Runs the binary with `args` and `--out` a file in a scratch folder; asserts success and
/// returns its standard error and the CSV's rows after the header, split at the commas.
fn run_to_csv(args: &[&str]) -> (String, Vec<Vec<String>>) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let o = bin().args(args).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{args:?}: {err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let rows = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (err, rows)
}

/// `map --mode hb` under the 2-D contact: at α = 0 each cell is the Jenkins couple's with
/// Ft = μ·n0 (a map of that law, kt the same), to the CSV's digits; inclined at 30° the normal
/// spring kn·sin²α stiffens the contact, so the peak moves above the α = 0 one; every cell is
/// judged, and stable.
#[test]
fn map_hb_under_the_2d_contact_is_the_jenkins_map_at_zero_angle() {
    let run = |args: &[&str]| -> Vec<Vec<String>> {
        let common = [
            "map",
            "--mode",
            "hb",
            "--set",
            "ratio=0.5",
            "--set",
            "f_start=110",
            "--set",
            "f_end=124",
            "--set",
            "kt=10000",
        ];
        run_to_csv(&[&common[..], args].concat()).1
    };
    let contact = run(&[
        "--set",
        "law=contact2d",
        "--set",
        "mu=0.3",
        "--x",
        "alpha=0:30:30",
        "--y",
        "n0=1:2:1",
    ]);
    let jenkins = run(&[
        "--set",
        "law=jenkins",
        // One column: mu (which the Jenkins law does not read) as the x axis.
        "--x",
        "mu=0.3:0.3:1",
        "--y",
        "ft=0.3:0.6:0.3",
    ]);
    assert_eq!(contact.len(), 4);
    let cell = |ix: &str, iy: &str| {
        contact
            .iter()
            .find(|r| r[0] == ix && r[1] == iy)
            .unwrap()
            .clone()
    };
    for (iy, j) in jenkins.iter().enumerate() {
        let flat = cell("0", &iy.to_string());
        // a1_peak_m … arel_f_hz, stable: the same digits.
        assert_eq!(flat[4..11], j[4..11], "n0 = {}: {flat:?} vs {j:?}", flat[3]);
        let inclined = cell("1", &iy.to_string());
        let f = |r: &[String]| r[5].parse::<f64>().unwrap();
        assert!(f(&inclined) > f(&flat) + 2.0, "{inclined:?} vs {flat:?}");
    }
    for r in &contact {
        assert_eq!(r[10], "1", "{r:?}");
    }
}

/// A curve that turns back at a fold and runs out of the band by its start ends half a band
/// (here 5 % of f_start, the larger) before it, and `run` says so: a 12-blade ring whose
/// friction elements (the 2-D contact at 45°, pressed by 10 mg at 9000 1/min) open as the
/// amplitude grows and soften the resonance from 112.11 Hz down past 110 Hz.
#[test]
fn a_curve_that_leaves_the_band_by_its_start_is_said_to() {
    let (err, rows) = run_to_csv(&[
        "run",
        "--mode",
        "hb",
        "--set",
        "model=ring",
        "--set",
        "blades=12",
        "--set",
        "eo=3",
        "--set",
        "coupling=element",
        "--set",
        "law=contact2d",
        "--set",
        "alpha=45",
        "--set",
        "md=1e-5",
        "--set",
        "speed=9000",
        "--set",
        "f_start=110",
        "--set",
        "f_end=118",
    ]);
    assert!(
        err.contains("left the band by its start: it ends at 104.5000 Hz, before f_start = 110"),
        "{err}"
    );
    let f: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!((f[f.len() - 1] - 104.5).abs() < 1e-9, "{}", f[f.len() - 1]);
    assert!(f.iter().all(|&v| v >= 104.5 - 1e-9));
    assert!(f.iter().copied().fold(0.0, f64::max) > 112.0);
}

#[test]
fn run_hb_warns_where_a_blade_s_stiffest_modes_blunt_the_balance() {
    // Every mode of a 40-element beam (79 beside the tip): the rounding floor is 2.8e-2 of the
    // force and the peak 2.6 % off the converged one (docs/BLADE.md); the default 3 modes:
    // 5e-8, no warning.
    let warned = |sets: &[&str]| {
        let mut cmd = bin();
        cmd.args([
            "run",
            "--preset",
            "beam-couple",
            "--mode",
            "hb",
            "--out",
            "/dev/null",
        ]);
        cmd.args([
            "--set",
            "law=jenkins",
            "--set",
            "f_start=112.7",
            "--set",
            "f_end=112.9",
        ]);
        for s in sets {
            cmd.args(["--set", s]);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        // One sentence, words single-spaced (a broken string literal once padded it).
        if let Some(line) = err.lines().find(|l| l.contains("rounding floor")) {
            assert!(!line.contains("  "), "{line}");
            assert!(
                line.contains("of the force: the amplitudes may be off"),
                "{line}"
            );
        }
        err.contains("rounding floor")
    };
    assert!(warned(&["beam_elements=40", "beam_modes=79"]));
    assert!(!warned(&[]));
}
