//! The headless CLI: bad input gets exit code 2 and a message naming field, value and range,
//! and never creates or truncates the output file; good input gives deterministic CSV.

mod skip;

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
        &["modes", "--amplitudes", "1e-3:1e-4:10"],
        &["--amplitudes", "1e-3:1e-4:10", "0 < FROM < TO"],
    ),
    (
        &["modes", "--amplitudes", "1e-6:1e-2:1"],
        &["--amplitudes", "COUNT"],
    ),
    (&["zzenf", "--preset", "fig07"], &["model", "model = ring"]),
    (
        &["zzenf", "--set", "mistuning=0.02"],
        &["mistuning", "tuned wheel"],
    ),
    (&["zzenf", "--rpm", "-5"], &["--rpm", "-5", ">= 0"]),
    (
        &["campbell", "--speed", "100:50:10"],
        &["--speed", "100:50:10", "TO must be above FROM"],
    ),
    (
        &["campbell", "--k-omega", "-1"],
        &["--k-omega", "-1", ">= 0"],
    ),
    (&["campbell", "--eo-max", "0"], &["--eo-max", "1 to 1000"]),
    (
        &["damper", "--vary", "colour=0:1:0.5"],
        &["--vary", "colour", "unknown parameter", "ft"],
    ),
    (
        &["damper", "--vary", "ft=-1:1:0.5"],
        &["--vary", "ft", "-1"],
    ),
    (
        &["damper", "--vary", "ft=1:1:1"],
        &["--vary", "at least two values"],
    ),
    (
        &["damper", "--samples", "10"],
        &["--samples", "mistuning is 0"],
    ),
    (
        &[
            "damper",
            "--preset",
            "fig07",
            "--vary",
            "ft=0:1:0.5",
            "--samples",
            "4",
            "--set",
            "mistuning=0.02",
        ],
        &["mistuning", "model = ring"],
    ),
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
    (&["sweep", "--set", "ls=56"], &["ls=56", "lr"]),
    (&["sweep", "--set", "lr=80"], &["lr=80", "ls"]),
    (&["sweep", "--mode", "bogus"], &["bogus"]),
    // Conflicting inputs are refused, naming both, not settled by their order.
    (
        &[
            "sweep",
            "--set",
            "ratio=0.5",
            "--set",
            "ls=56",
            "--set",
            "lr=80",
        ],
        &["ratio=0.5", "ls=56", "conflict"],
    ),
    (
        &["sweep", "--set", "lr=80", "--set", "ratio=0.5"],
        &["ratio=0.5", "lr=80", "conflict"],
    ),
    (
        &["sweep", "--mode", "steady", "--set", "rpm=3000"],
        &["rpm=3000", "ls", "lr"],
    ),
    (
        &[
            "sweep",
            "--mode",
            "steady",
            "--set",
            "rpm=3000",
            "--set",
            "ratio=0.7",
        ],
        &["rpm=3000", "ls", "lr"],
    ),
    (
        &["sweep", "--set", "ft=0.3", "--set", "ft2=0.1"],
        &["ft=0.3", "ft2=0.1", "conflict"],
    ),
    (
        &["sweep", "--set", "ft1=0.2", "--set", "ft=0.4"],
        &["ft1=0.2", "ft=0.4"],
    ),
    (
        &["sweep", "--set", "ft=0.3", "--set", "ft=0.4"],
        &["ft=0.3", "ft=0.4", "once"],
    ),
    (
        &["sweep", "--preset", "fig13", "--set", "ft1=0.25"],
        &["ft1=0.25", "fig13", "varied", "ft"],
    ),
    (
        &[
            "sweep", "--preset", "fig06", "--set", "ls=3", "--set", "lr=4",
        ],
        &["ls=3", "ratio"],
    ),
    // On a ring ratio = eo/blades: both at once would be settled by their order.
    (
        &[
            "sweep",
            "--set",
            "model=ring",
            "--set",
            "ratio=0.25",
            "--set",
            "eo=3",
        ],
        &["eo=3", "ratio=0.25", "conflict", "eo/blades"],
    ),
    // On a ring the demo's `ratio` family sets the engine order: a --set eo would be lost.
    (
        &[
            "sweep",
            "--preset",
            "demo",
            "--set",
            "model=ring",
            "--set",
            "eo=30",
        ],
        &["eo=30", "demo", "ratio", "engine order"],
    ),
    (
        &["sweep", "--preset", "fig05", "--set", "f_end=113"],
        &["f_end=113", "direction = down", "overridden"],
    ),
    // A sweep down from the low end: swap the ends, says the message.
    (
        &["sweep", "--preset", "fig05", "--set", "direction=down"],
        &["direction = down", "swap", "f_start = 113.25"],
    ),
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
        (
            "line.toml",
            "[base]\nft = 0.2\nratio = \n",
            "line 3, `ratio`",
        ),
        (
            "type.toml",
            "[base]\n[vary]\nkey = \"ft\"\nvalues = 0.2\n",
            "line 4, `values`",
        ),
        (
            "conflict.toml",
            "[base]\nratio = 0.5\nls = 3\nlr = 4\n",
            "`ratio = 0.5` (line 2) and `ls = 3` (line 3) conflict",
        ),
        (
            "badline.toml",
            "[base]\nmodel = \"element\"\n\nft2 = -0.1\n",
            "line 4: parameter `ft2`",
        ),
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
            "(ft = -1), line 6",
        ),
        (
            "downup.toml",
            "[base]\nf_start = 111\nf_end = 112\n[vary]\nkey = \"direction\"\nvalues = [\"up\", \"down\"]\n",
            "(direction = down): direction = down sweeps",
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
fn an_own_preset_needs_only_base_and_vary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("my_blades.toml");
    std::fs::write(
        &path,
        "[base]\naccel = 20\n\n[vary]\nkey = \"ft\"\nvalues = [0.1, 0.3]\n",
    )
    .unwrap();
    let p = blade_couple::preset::Preset::load(path.to_str().unwrap(), &[]).unwrap();
    assert_eq!(p.name, "my_blades");
    assert_eq!(p.title, "my_blades");
    assert!(
        p.description.contains("my_blades.toml"),
        "{}",
        p.description
    );
    assert_eq!(p.members.len(), 2);
    let out = dir.path().join("out.csv");
    let o = run_with(&["run", "--preset", path.to_str().unwrap()], &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .starts_with("ft,f_hz,")
    );
    // A single run needs only [base]; an empty [base] is the defaults.
    std::fs::write(&path, "[base]\n").unwrap();
    let p = blade_couple::preset::Preset::load(path.to_str().unwrap(), &[]).unwrap();
    assert_eq!(p.members.len(), 1);
    assert_eq!(p.members[0].params, blade_couple::model::Params::default());
}

/// A family that varies the model shares the element's columns; direct contact leaves what it
/// has not empty (a3, its second contact, the element's phase), for points and time samples.
#[test]
fn a_family_of_direct_contact_and_the_element_shares_the_elements_columns() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mix.toml");
    std::fs::write(
        &path,
        "[base]\naccel = 40\nf_start = 112\nf_end = 113\nduration = 0.01\n\n\
         [vary]\nkey = \"model\"\nvalues = [\"direct\", \"element\"]\n",
    )
    .unwrap();
    for (mode, header) in [
        (
            "sweep",
            "model,f_hz,a1_m,a2_m,a3_m,arel1_m,arel2_m,phase1_deg,phase2_deg,phase3_deg",
        ),
        (
            "time",
            "model,t_s,y1_m,y2_m,y3_m,v1_m_s,v2_m_s,v3_m_s,vrel1_m_s,vrel2_m_s,g1_n,g2_n,\
             e_in_j,e_visc_j,e_fric_j,e_stored_j",
        ),
    ] {
        let out = dir.path().join(format!("{mode}.csv"));
        let o = run_with(
            &["run", "--preset", path.to_str().unwrap(), "--mode", mode],
            &out,
        );
        assert!(o.status.success(), "{mode}: {}", stderr(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        let mut r = csv::Reader::from_reader(text.as_bytes());
        assert_eq!(
            r.headers().unwrap().iter().collect::<Vec<_>>().join(","),
            header
        );
        let (mut direct, mut element) = (0, 0);
        for rec in r.records() {
            let rec = rec.unwrap();
            let empty: Vec<usize> = (0..rec.len()).filter(|&i| rec[i].is_empty()).collect();
            match &rec[0] {
                // Direct contact: a3, arel2, phase3 (or y3, v3, vrel2, g2) empty, the rest set.
                "direct" => {
                    direct += 1;
                    let want = if mode == "sweep" {
                        vec![4, 6, 9]
                    } else {
                        vec![4, 7, 9, 11]
                    };
                    assert_eq!(empty, want, "{mode}: {rec:?}");
                }
                "element" => {
                    element += 1;
                    assert!(empty.is_empty(), "{mode}: {rec:?}");
                }
                other => panic!("{other}"),
            }
        }
        assert!(direct > 0 && element > 0, "{mode}: {direct} {element}");
    }
}

/// docs/CLI.md's minimal preset file works, and its errors read as docs/CLI.md says.
#[test]
fn the_manuals_minimal_preset_runs_and_its_errors_name_line_and_field() {
    let manual =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/CLI.md")).unwrap();
    let start = manual
        .find("```toml\n# my_blades.toml")
        .expect("docs/CLI.md shows my_blades.toml")
        + 8;
    let text = &manual[start..start + manual[start..].find("```").unwrap()];
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("my_blades.toml");
    let load = |t: &str| {
        std::fs::write(&path, t).unwrap();
        blade_couple::preset::Preset::load(path.to_str().unwrap(), &[])
    };
    let p = load(text).unwrap();
    assert_eq!(
        (p.title.as_str(), p.vary_key.as_deref()),
        ("my_blades", Some("ft"))
    );
    assert_eq!(p.members.len(), 2);
    assert!(
        p.members
            .iter()
            .all(|m| m.params.model == blade_couple::model::Model::Element)
    );
    let e = load(&text.replace("ratio = 0.8", "ratio = "))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("preset `my_blades` is malformed: line 4, `ratio`: "),
        "{e}"
    );
    let e = load(&text.replace("[0.2, 0.4]", "[0.2, -1]"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "preset `my_blades` (ft = -1), line 8: parameter `ft` = `-1` is not allowed: "
        ),
        "{e}"
    );
}

#[test]
fn set_errors_without_a_preset_do_not_say_preset() {
    for args in [
        &["run", "--set", "m1=0"][..],
        &["run", "--set", "ls=3"],
        &["run", "--set", "direction=down"],
        &["run", "--set", "colour=red"],
        &["run", "--set", "dt=0.005"],
    ] {
        let o = bin().args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!stderr(&o).contains("preset"), "{args:?}: {}", stderr(&o));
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
    // The one-line help names every study run runs, hb included.
    let run_line = help
        .lines()
        .find(|l| l.trim_start().starts_with("run "))
        .unwrap();
    for study in ["sweep", "steady", "time", "hb"] {
        assert!(run_line.contains(study), "{run_line}");
    }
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
fn completions_and_man_page_come_from_the_parser() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = bin().args(["completions", shell]).output().unwrap();
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let text = String::from_utf8(o.stdout).unwrap();
        for word in ["blade-couple", "reproduce", "preset", "completions"] {
            assert!(text.contains(word), "{shell} completion lacks {word}");
        }
    }
    let o = bin().arg("man").output().unwrap();
    assert!(o.status.success());
    let page = String::from_utf8(o.stdout).unwrap();
    assert!(page.contains(".TH blade-couple 1"), "{page}");
    assert!(page.contains("blade\\-couple\\-run(1)"), "{page}");
    let o = bin().args(["man", "run"]).output().unwrap();
    assert!(o.status.success());
    let page = String::from_utf8(o.stdout).unwrap();
    assert!(page.contains(".TH blade-couple-run 1"), "{page}");
    assert!(page.contains("\\-\\-preset"), "{page}");
    let o = bin().args(["man", "nope"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("figure"), "{}", stderr(&o));
    let o = bin().args(["completions", "tcsh"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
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

/// Cross-check against the independent C reference in ../shared/bench: the same fixed-step
/// scheme must give the same peaks. Where gcc is missing or fails, the test fails in CI
/// (`CI=true`; `.ci/run` installs gcc and sets it) and elsewhere says SKIPPED on stderr (shown
/// even when the harness captures output); where the file is not beside the checkout it says
/// SKIPPED.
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
    if !src.exists() {
        use std::io::Write;
        // The reference lives beside the checkout, outside the project (../shared/bench's
        // README: "not part of the project"); a clone without it has nothing to compare with.
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED sweep_matches_the_c_reference: ../shared/bench/sweep.c is not beside \
             this checkout; nothing was compared"
        );
        return;
    }
    if !built {
        skip::cannot_run(
            "sweep_matches_the_c_reference",
            "gcc is missing or failed to build ../shared/bench/sweep.c",
        );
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

#[test]
fn a_set_key_the_model_or_law_does_not_read_is_noted_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    let run = |sets: &[&str]| {
        let mut args = vec!["run", "--mode", "time", "--set", "duration=0.001"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = run_with(&args, &out);
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    // The friction element's mass on direct contact, the Jenkins stiffness under coulomb, the
    // engine order on a couple: each noted, by name, and the run goes on.
    let e = run(&["m3=0.02", "kt=100", "eo=3"]);
    for key in ["m3", "kt", "eo"] {
        assert!(
            e.contains(&format!("--set {key} changes nothing")),
            "{key}: {e}"
        );
    }
    // Where they are read, nothing is said; ft sets an element's two contacts.
    let quiet = run(&[
        "model=element",
        "m3=0.02",
        "ft=0.4",
        "law=jenkins",
        "kt=100",
    ]);
    assert!(!quiet.contains("changes nothing"), "{quiet}");
}
