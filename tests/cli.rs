//! The headless CLI: bad input gets exit code 2 and a message naming field, value and range,
//! and never creates or truncates the output file; good input gives deterministic CSV.

use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

fn run_with(args: &[&str], out: &Path) -> Output {
    bin().args(args).arg("--out").arg(out).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Each case: arguments, and words the message must contain.
const BAD: &[(&[&str], &[&str])] = &[
    (
        &["sweep", "--set", "colour=red"],
        &["colour", "unknown parameter", "ratio"],
    ),
    (
        &["sweep", "--set", "law=stribeck"],
        &["law", "stribeck", "coulomb"],
    ),
    (&["sweep", "--set", "m1=0"], &["m1", "`0`", "> 0"]),
    (&["sweep", "--set", "m2=-0.2"], &["m2", "-0.2"]),
    (&["sweep", "--set", "k1=0"], &["k1", "> 0"]),
    (
        &["sweep", "--set", "m3=0", "--set", "model=element"],
        &["m3"],
    ),
    (&["sweep", "--set", "dt=0"], &["dt", "> 0"]),
    (
        &["sweep", "--mode", "steady", "--set", "f_step=0"],
        &["f_step", "> 0"],
    ),
    (
        &["sweep", "--set", "f_start=113", "--set", "f_end=112"],
        &["f_end", "112", "direction = up"],
    ),
    (
        &["sweep", "--set", "direction=down"],
        &["f_end", "direction = down"],
    ),
    (&["sweep", "--set", "vr=-1"], &["vr", "-1", ">= 0"]),
    (
        &["sweep", "--set", "law=atan", "--set", "vr=0"],
        &["vr", "atan", "> 0"],
    ),
    (&["sweep", "--set", "law=tanh"], &["vr", "tanh"]),
    (
        &["sweep", "--set", "dt=0.005"],
        &["dt", "unstable", "natural frequency"],
    ),
    (
        &["sweep", "--set", "law=modified", "--set", "vr=1e-7"],
        &["dt", "friction slope"],
    ),
    (&["sweep", "--set", "ratio"], &["key=value"]),
    (&["sweep", "--preset", "fig99"], &["fig99", "fig06"]),
    (
        &["sweep", "--preset", "fig06", "--set", "ft=abc"],
        &["ft", "abc"],
    ),
    (
        &[
            "sweep", "--set", "rpm=3000", "--set", "ls=56", "--set", "lr=80",
        ],
        &["rpm", "steady or time"],
    ),
    (&["sweep", "--set", "ls=56"], &["lr"]),
    (&["sweep", "--mode", "bogus"], &["bogus"]),
];

#[test]
fn bad_input_exits_2_names_the_field_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (args, words)) in BAD.iter().enumerate() {
        let fresh = dir.path().join(format!("new{i}.csv"));
        let o = run_with(args, &fresh);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        for w in *words {
            assert!(
                stderr(&o).contains(w),
                "{args:?}: message lacks `{w}`: {}",
                stderr(&o)
            );
        }
        assert!(!fresh.exists(), "{args:?} created its output file");
        // An existing file is left as it was.
        let old = dir.path().join(format!("old{i}.csv"));
        std::fs::write(&old, "precious").unwrap();
        let o = run_with(args, &old);
        assert_eq!(o.status.code(), Some(2));
        assert_eq!(
            std::fs::read_to_string(&old).unwrap(),
            "precious",
            "{args:?} touched the file"
        );
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        BAD.len(),
        "only the old files, no temporary ones"
    );
}

#[test]
fn unwritable_output_exits_2() {
    let o = run_with(
        &["sweep", "--set", "accel=20"],
        Path::new("/nonexistent-dir/out.csv"),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("/nonexistent-dir/out.csv"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn malformed_preset_files_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "syntax.toml",
            "title = \"x\"\ndescription = \n",
            "malformed",
        ),
        ("missing.toml", "description = \"x\"\n[base]\n", "title"),
        (
            "unknown.toml",
            "title = \"x\"\ndescription = \"y\"\nextra = 1\n[base]\n",
            "extra",
        ),
        (
            "badkey.toml",
            "title = \"x\"\ndescription = \"y\"\n[base]\nmass = 1\n",
            "mass",
        ),
        (
            "empty.toml",
            "title = \"x\"\ndescription = \"y\"\n[base]\n[vary]\nkey = \"ratio\"\nvalues = []\n",
            "no values",
        ),
        (
            "badvalue.toml",
            "title = \"x\"\ndescription = \"y\"\n[base]\n[vary]\nkey = \"ft\"\nvalues = [0.2, -1]\n",
            "ft = -1",
        ),
    ];
    for (name, text, word) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join("out.csv");
        let o = run_with(&["sweep", "--preset", path.to_str().unwrap()], &out);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(word), "{name}: {}", stderr(&o));
        assert!(!out.exists());
    }
}

#[test]
fn family_csv_is_deterministic_with_units_and_a_varied_column() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["sweep", "--preset", "fig06", "--set", "accel=4"];
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    assert!(run_with(&args, &a).status.success());
    assert!(run_with(&args, &b).status.success());
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&b).unwrap(),
        "same command, same bytes"
    );
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "ratio,f_hz,a1_m,a2_m,arel_m,phase1_deg,phase2_deg"
    );
    let ratios: std::collections::BTreeSet<&str> =
        lines.map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(ratios.len(), 6, "{ratios:?}");
}

#[test]
fn run_and_its_alias_sweep_give_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("run.csv"), dir.path().join("sweep.csv"));
    for (cmd, out) in [("run", &a), ("sweep", &b)] {
        let o = run_with(&[cmd, "--preset", "fig06", "--set", "accel=20"], out);
        assert!(o.status.success(), "{cmd}: {}", stderr(&o));
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let help = bin().arg("--help").output().unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    assert!(
        help.lines()
            .any(|l| l.trim_start().starts_with("run ") && l.contains("sweep")),
        "{help}"
    );
}

#[test]
fn element_steady_and_time_modes_have_their_columns() {
    let o = bin()
        .args([
            "sweep",
            "--mode",
            "steady",
            "--set",
            "model=element",
            "--set",
            "f_start=112.5",
            "--set",
            "f_end=112.5",
            "--set",
            "max_periods=200",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "f_hz,a1_m,a2_m,a3_m,arel1_m,arel2_m,phase1_deg,phase2_deg,phase3_deg,periods,settled"
    );
    assert_eq!(lines.count(), 1);

    let o = bin()
        .args([
            "sweep",
            "--mode",
            "time",
            "--set",
            "duration=0.01",
            "--set",
            "decimate=10",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with(
        "t_s,y1_m,y2_m,v1_m_s,v2_m_s,vrel_m_s,g_n,e_in_j,e_visc_j,e_fric_j,e_stored_j\n"
    ));
    assert_eq!(
        text.lines().count(),
        1 + 1 + 10,
        "t = 0 and every 10th of 100 steps"
    );
}

#[test]
fn presets_lists_every_figure() {
    let o = bin().arg("presets").output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    for name in [
        "demo", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig12", "fig13", "fig14",
    ] {
        assert!(text.contains(name), "{name} missing");
    }
}

#[test]
fn every_preset_parses_and_validates() {
    let all = blade_couple::preset::Preset::all_embedded().unwrap();
    assert_eq!(all.len(), 10);
    for p in &all {
        assert!(
            !p.title.is_empty() && !p.description.is_empty(),
            "{}",
            p.name
        );
        for m in &p.members {
            m.params.validate().unwrap();
            blade_couple::sim::Sweep::new(&m.params).unwrap();
        }
    }
    let fig05 = all.iter().find(|p| p.name == "fig05").unwrap();
    assert_eq!(
        fig05.members[1].params.f_start_hz, 113.25,
        "sweep down starts high"
    );
}

/// Cross-check against the independent C reference in ../shared/bench (skipped where that or
/// gcc is missing): the same fixed-step scheme must give the same peaks.
#[test]
fn sweep_matches_the_c_reference() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/bench/sweep.c");
    let dir = tempfile::tempdir().unwrap();
    let exe = dir.path().join("sweep_c");
    let built = src.exists()
        && Command::new("gcc")
            .args(["-O2", "-o"])
            .arg(&exe)
            .arg(&src)
            .arg("-lm")
            .status()
            .is_ok_and(|s| s.success());
    if !built {
        eprintln!("skipped: no gcc or no ../shared/bench/sweep.c");
        return;
    }
    let cases: [(&[&str], &[&str]); 2] = [
        (
            &["quiet=1"],
            &[
                "--set",
                "law=modified",
                "--set",
                "vr=2",
                "--set",
                "ratio=0.7",
            ],
        ),
        (
            &["model=3", "vr=0.2", "quiet=1"],
            &[
                "--set",
                "model=element",
                "--set",
                "law=modified",
                "--set",
                "vr=0.2",
                "--set",
                "ratio=0.8",
            ],
        ),
    ];
    for (c_args, our_args) in cases {
        let c =
            String::from_utf8(Command::new(&exe).args(c_args).output().unwrap().stdout).unwrap();
        let field = |k: &str| -> f64 {
            c.split_whitespace()
                .find_map(|w| w.strip_prefix(&format!("{k}=")))
                .unwrap()
                .parse()
                .unwrap()
        };
        let o = bin()
            .arg("sweep")
            .args(our_args)
            .args([
                "--set",
                "ft=0.3",
                "--set",
                "f_start=111.5",
                "--set",
                "f_end=113.5",
            ])
            .output()
            .unwrap();
        assert!(o.status.success());
        let text = String::from_utf8(o.stdout).unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len() as f64, field("periods"), "{c}");
        for (col, key, fkey) in [(1, "peak_a1", "f1"), (2, "peak_a2", "f2")] {
            let best = rows
                .iter()
                .max_by(|a, b| a[col].total_cmp(&b[col]))
                .unwrap();
            assert!(
                (best[col] - field(key)).abs() < 1e-9 * field(key),
                "{key}: {} vs C {}",
                best[col],
                field(key)
            );
            assert!(
                (best[0] - field(fkey)).abs() < 1e-5,
                "{fkey}: {} vs C {}",
                best[0],
                field(fkey)
            );
        }
    }
}
