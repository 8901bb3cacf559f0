//! A blade from matrices: the Matrix Market reader against any bytes, and `reduce` from the
//! command line (files, the built-in beam, bad matrices refused with exit 2 and nothing
//! written).

use std::path::Path;
use std::process::Command;

use blade_couple::model::blade::beam::Beam;
use blade_couple::model::blade::inline;
use blade_couple::model::blade::market::{parse, write_symmetric};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Any bytes: a matrix or an error naming the file, never a panic.
    #[test]
    fn the_reader_takes_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        if let Err(e) = parse(&bytes, "x.mtx") {
            prop_assert!(e.0.starts_with("x.mtx, line "), "{}", e.0);
        }
    }

    /// Any text as an inline matrix: a square finite matrix or an error, never a panic.
    #[test]
    fn the_inline_reader_takes_any_text(text in "[\\[\\], 0-9.eE+\\-a-z\n]{0,80}") {
        match inline::parse(&text) {
            Ok(a) => prop_assert!(a.is_square() && a.iter().all(|x| x.is_finite())),
            Err(e) => prop_assert!(e.0.starts_with("inline matrix: "), "{}", e.0),
        }
    }

    /// A valid header and size line followed by random text.
    #[test]
    fn the_reader_takes_any_body(
        body in "[0-9 .eE+\\-\\n%a-z]{0,120}",
        dense in any::<bool>(),
        symmetric in any::<bool>(),
    ) {
        let text = format!(
            "%%MatrixMarket matrix {} real {}\n{body}",
            if dense { "array" } else { "coordinate" },
            if symmetric { "symmetric" } else { "general" }
        );
        if let Ok(a) = parse(text.as_bytes(), "y.mtx") {
            prop_assert!(a.iter().all(|x| x.is_finite()));
            prop_assert!(a.nrows() <= 4000 && a.ncols() <= 4000);
        }
    }
}

/// Writes `a` as a symmetric Matrix Market file at `path`.
fn save(path: &Path, a: &DMatrix<f64>) {
    std::fs::write(path, write_symmetric(a, "test")).unwrap();
}

fn run(args: &[&str], dir: &Path) -> (i32, String, String) {
    let out = bin().args(args).current_dir(dir).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn files_and_the_built_in_beam_reduce_alike() {
    // The beam's full matrices written as files and reduced from them give the same reduced
    // matrices as the built-in beam (the DOF numbers in place of the names).
    let dir = tempfile::tempdir().unwrap();
    let beam = Beam {
        elements: 12,
        ..Beam::default()
    };
    let full = beam.structure();
    save(&dir.path().join("m.mtx"), &full.mass);
    save(&dir.path().join("k.mtx"), &full.stiffness);
    let (code, text, _) = run(
        &[
            "reduce",
            "--mass",
            "m.mtx",
            "--stiffness",
            "k.mtx",
            "--keep",
            "23,11",
            "--modes",
            "10",
            "--out",
            "files",
        ],
        dir.path(),
    );
    assert_eq!(code, 0);
    assert!(text.starts_with("m.mtx and k.mtx: 24 DOFs reduced to 12 (2 kept: 23, 11;"));
    let (code, text, _) = run(
        &[
            "reduce",
            "--set",
            "beam_elements=12",
            "--keep",
            "w12,w6",
            "--modes",
            "10",
            "--out",
            "beam",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{text}");
    for part in ["mass", "stiffness"] {
        let read = |prefix: &str| {
            let p = dir.path().join(format!("{prefix}.{part}.mtx"));
            parse(&std::fs::read(&p).unwrap(), "r").unwrap()
        };
        assert_eq!(read("files"), read("beam"), "{part}");
    }
    let map = std::fs::read_to_string(dir.path().join("beam.dofs.csv")).unwrap();
    assert!(map.starts_with("reduced_dof,name,kind,full_dof,frequency_hz\n1,w12,kept,23,\n"));
    // The first mode's line: the reduced frequency beside the full one, within 1e-6.
    let first: Vec<f64> = text
        .lines()
        .nth(2)
        .unwrap()
        .split_whitespace()
        .take(3)
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((first[2] / first[1] - 1.0).abs() < 1e-6, "{text}");
    assert!((first[1] / beam.exact_frequency_hz(1) - 1.0).abs() < 1e-4);
}

#[test]
fn bad_matrices_are_refused_naming_the_file_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let two = |a: f64, b: f64, c: f64| DMatrix::from_row_slice(2, 2, &[a, b, b, c]);
    save(&d.join("m.mtx"), &two(1.0, 0.0, 1.0));
    save(&d.join("k.mtx"), &two(3.0, -1.0, 1.0));
    save(&d.join("indefinite.mtx"), &two(1.0, 2.0, 1.0));
    save(&d.join("big.mtx"), &DMatrix::identity(3, 3));
    std::fs::write(
        d.join("unsym.mtx"),
        "%%MatrixMarket matrix array real general\n2 2\n3 -1 -1.5 1\n",
    )
    .unwrap();
    std::fs::write(
        d.join("nan.mtx"),
        "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 NaN\n",
    )
    .unwrap();
    let cases: [(&[&str], &str); 7] = [
        (
            &["m.mtx", "indefinite.mtx"],
            "indefinite.mtx is not positive semi-definite",
        ),
        (
            &["indefinite.mtx", "k.mtx"],
            "indefinite.mtx is not positive definite",
        ),
        (
            &["m.mtx", "unsym.mtx"],
            "unsym.mtx is not symmetric: entry (2, 1)",
        ),
        (
            &["m.mtx", "nan.mtx"],
            "nan.mtx, line 3: `NaN`: every value must be a finite",
        ),
        (&["m.mtx", "big.mtx"], "m.mtx is 2×2 but big.mtx is 3×3"),
        (&["m.mtx", "none.mtx"], "none.mtx: cannot be read"),
        (
            &["m.mtx", "k.mtx", "--keep", "3"],
            "--keep `3` is no DOF of this 2-DOF model",
        ),
    ];
    for (files, want) in cases {
        let mut args = vec!["reduce", "--mass", files[0], "--stiffness", files[1]];
        if files.len() > 2 {
            args.extend(&files[2..]);
        } else {
            args.extend(["--keep", "1"]);
        }
        args.extend(["--modes", "1", "--out", "bad"]);
        let (code, _, err) = run(&args, d);
        assert_eq!(code, 2, "{files:?}: {err}");
        assert!(err.contains(want), "{files:?}: {err}");
        assert!(
            !d.join("bad.mass.mtx").exists(),
            "nothing written for {files:?}"
        );
    }
    // The beam's keys are the parameters' own, refused naming the key, the value and the
    // range; another key is refused naming the beam's.
    for (set, want) in [
        (
            "beam_elements=0",
            "parameter `beam_elements` = `0` is not allowed: a whole number from 1 to 200",
        ),
        (
            "beam_length=-1",
            "parameter `beam_length` = `-1` is not allowed: a number > 0 and <= 100",
        ),
        (
            "colour=red",
            "--set colour: reduce takes the beam's keys, beam_length",
        ),
    ] {
        let (code, _, err) = run(&["reduce", "--set", set], d);
        assert_eq!(code, 2, "{set}");
        assert!(err.contains(want), "{set}: {err}");
    }
    let (code, _, err) = run(&["reduce", "--modes", "99"], d);
    assert_eq!(code, 2);
    assert!(err.contains("99 fixed-interface modes asked for, but the interior has 19 DOFs"));
    let (code, _, err) = run(&["reduce", "--out", "-"], d);
    assert_eq!(code, 2);
    assert!(
        err.contains("--out: a reduction writes three files"),
        "{err}"
    );
    assert!(std::fs::read_dir(d).unwrap().all(|e| {
        let n = e.unwrap().file_name();
        !n.to_string_lossy().starts_with("blade")
    }));
}

/// Runs `blade-couple run` with `args` in `dir`, the CSV to standard output; its bytes.
fn csv(dir: &Path, args: &[&str]) -> Vec<u8> {
    let out = bin()
        .arg("run")
        .args(args)
        .args(["--out", "-"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

#[test]
fn a_one_dof_blade_of_1x1_matrices_is_the_paper_s_blade() {
    // M = [0.2], K = [100000], D = 0.5 M = [0.1]: the matrix blade is the one-mode blade
    // m1, k1, b1, so every study gives the same CSV, byte for byte — couples and rings,
    // tuned and mistuned, every law family.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    save(&d.join("m.mtx"), &DMatrix::from_element(1, 1, 0.2));
    save(&d.join("k.mtx"), &DMatrix::from_element(1, 1, 1e5));
    let matrices = [
        "--set",
        "blade=matrices",
        "--set",
        "mass_file=m.mtx",
        "--set",
        "stiffness_file=k.mtx",
        "--set",
        "rayleigh_a=0.5",
        "--set",
        "rayleigh_b=0",
    ];
    let cases: [&[&str]; 7] = [
        &["--mode", "sweep"],
        &["--mode", "steady", "--set", "f_step=0.25"],
        &[
            "--mode",
            "hb",
            "--set",
            "model=element",
            "--set",
            "law=tanh",
            "--set",
            "vr=0.05",
        ],
        &[
            "--mode",
            "time",
            "--set",
            "duration=0.2",
            "--set",
            "law=jenkins",
        ],
        &[
            "--mode",
            "hb",
            "--set",
            "model=ring",
            "--set",
            "blades=6",
            "--set",
            "eo=2",
            "--set",
            "kc=500",
            "--set",
            "law=jenkins",
            "--set",
            "f_end=114",
        ],
        &[
            "--mode",
            "hb",
            "--set",
            "model=ring",
            "--set",
            "blades=5",
            "--set",
            "eo=1",
            "--set",
            "law=jenkins",
            "--set",
            "deltas=0.01,-0.02,0,0.015,0.005",
        ],
        &[
            "--mode",
            "hb",
            "--set",
            "law=contact2d",
            "--set",
            "alpha=30",
            "--set",
            "f_end=115",
        ],
    ];
    for case in cases {
        let mut with = case.to_vec();
        with.extend(matrices);
        assert_eq!(csv(d, case), csv(d, &with), "{case:?}");
    }
    // The same matrices written inline, in a preset's TOML arrays and after `--set`.
    std::fs::write(
        d.join("inline.toml"),
        "title = \"inline\"\n[base]\nblade = \"matrices\"\nmass_file = [[0.2]]\n\
         stiffness_file = [[100000.0]]\nrayleigh_a = 0.5\nrayleigh_b = 0\n",
    )
    .unwrap();
    let sweep = ["--mode", "sweep"];
    let inline_set = [
        "--mode",
        "sweep",
        "--set",
        "blade=matrices",
        "--set",
        "mass_file=[[0.2]]",
        "--set",
        "stiffness_file=[[1e5]]",
        "--set",
        "rayleigh_a=0.5",
        "--set",
        "rayleigh_b=0",
    ];
    let preset = ["--mode", "sweep", "--preset", "inline.toml"];
    assert_eq!(csv(d, &sweep), csv(d, &inline_set));
    assert_eq!(csv(d, &sweep), csv(d, &preset));
}

#[test]
fn a_reduced_beam_s_files_are_the_built_in_beam() {
    // `reduce` writes the beam's Craig–Bampton model; a preset pointing at those files (paths
    // beside the preset) runs exactly as `blade = beam` with the same reduction.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("blade")).unwrap();
    let (code, _, err) = run(
        &[
            "reduce", "--keep", "w10,w6", "--modes", "4", "--out", "blade/cb",
        ],
        d,
    );
    assert_eq!(code, 0, "{err}");
    std::fs::write(
        d.join("blade/mine.toml"),
        "[base]\nblade = \"matrices\"\nmass_file = \"cb.mass.mtx\"\n\
         stiffness_file = \"cb.stiffness.mtx\"\ncontact_dof = 1\nforce_dof = 2\n\
         law = \"jenkins\"\n",
    )
    .unwrap();
    let files = csv(d, &["--preset", "blade/mine.toml", "--mode", "hb"]);
    let beam = csv(
        d,
        &[
            "--mode",
            "hb",
            "--set",
            "blade=beam",
            "--set",
            "law=jenkins",
            "--set",
            "force_node=6",
            "--set",
            "beam_modes=4",
        ],
    );
    assert_eq!(files, beam);
}

#[test]
fn bad_matrix_blades_are_refused_naming_the_key_and_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    save(&d.join("m.mtx"), &DMatrix::identity(2, 2));
    save(&d.join("k3.mtx"), &DMatrix::identity(3, 3));
    std::fs::write(
        d.join("bad.mtx"),
        "%%MatrixMarket matrix array real general\n1 1\nx\n",
    )
    .unwrap();
    let cases: [(&[&str], &str); 8] = [
        (
            &["blade=matrices", "mass_file=[[1, 2], [3]]"],
            "`mass_file` = `[[1, 2], [3]]` is not allowed: inline matrix: row 2 has 1 entries, row 1 has 2",
        ),
        (
            &["blade=matrices", "stiffness_file=[[1e5, x]]"],
            "inline matrix: row 1, column 2: `x` is not a finite number",
        ),
        (
            &[
                "blade=matrices",
                "mass_file=[[1, 0.1], [0, 1]]",
                "stiffness_file=[[1e5, 0], [0, 1e5]]",
            ],
            "is not symmetric: entry (2, 1)",
        ),
        (
            &["blade=matrices", "mass_file=m.mtx"],
            "`stiffness_file` = `unset`",
        ),
        (
            &["blade=matrices", "mass_file=none.mtx"],
            "`mass_file` = `none.mtx` is not allowed: none.mtx: cannot be read",
        ),
        (
            &["blade=matrices", "mass_file=bad.mtx"],
            "bad.mtx, line 3: `x` is not a number",
        ),
        (
            &["blade=matrices", "mass_file=m.mtx", "stiffness_file=k3.mtx"],
            "`mass_file` = `m.mtx` is not allowed: m.mtx is 2×2 but k3.mtx is 3×3",
        ),
        (
            &[
                "blade=matrices",
                "mass_file=m.mtx",
                "stiffness_file=m.mtx",
                "contact_dof=3",
            ],
            "`contact_dof` = `3` is not allowed: a DOF of the 2-DOF matrices: 1 ... 2",
        ),
    ];
    for (sets, want) in cases {
        let mut args = vec!["run", "--out", "out.csv"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, _, err) = run(&args, d);
        assert_eq!(code, 2, "{sets:?}: {err}");
        assert!(err.contains(want), "{sets:?}: {err}");
        assert!(!d.join("out.csv").exists());
    }
}
