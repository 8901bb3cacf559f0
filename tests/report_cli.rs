//! `reproduce`, `map` and `figure` from the command line: promised files, shard/merge identity,
//! and bad input that exits 2 without writing anything.

use std::path::Path;
use std::process::Command;

use blade_couple::preset::Preset;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn reproduce_quick_writes_every_promised_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("repro");
    let doc = dir.path().join("REPRODUCTION.md");
    let o = bin()
        .args(["reproduce", "--quick", "--out"])
        .arg(&out)
        .arg("--doc")
        .arg(&doc)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut presets = Preset::all_embedded().unwrap();
    presets.push(blade_couple::report::fig14_text_reading().unwrap());
    let mut names: Vec<String> = presets
        .iter()
        .flat_map(|p| {
            let mut v = vec![p.name.clone()];
            v.extend(blade_couple::report::sign_preset(p).map(|s| s.name));
            v
        })
        .collect();
    names.sort();
    let stderr = String::from_utf8_lossy(&o.stderr);
    let mut want = vec![
        "checks.csv".to_string(),
        "peaks.csv".to_string(),
        "peaks.md".to_string(),
    ];
    for n in &names {
        want.push(format!("{n}.csv"));
        want.push(format!("{n}.svg"));
        assert!(
            stderr.contains(&format!("] {n} ")),
            "no progress line for {n}"
        );
        let svg = std::fs::read_to_string(out.join(format!("{n}.svg"))).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
    }
    want.sort();
    assert_eq!(files_in(&out), want);
    let peaks = std::fs::read_to_string(out.join("peaks.csv")).unwrap();
    let rows = peaks.lines().count() - 1;
    let curves: usize = presets
        .iter()
        .map(|p| p.members.len() * (1 + blade_couple::report::sign_preset(p).is_some() as usize))
        .sum();
    assert_eq!(rows, 3 * curves);
    // The steady state of every curve is drawn as a dashed line.
    let svg = std::fs::read_to_string(out.join("fig07.svg")).unwrap();
    assert!(svg.contains("steady state (HB)"));
    // (plotters draws a dash as its own polyline: 6 curves × 3 panels are 18 sweep polylines,
    // the dashes many more.)
    assert!(svg.matches("<polyline").count() > 10 * 18);
    // The cross-check: HB against the stepped sine at a few frequencies per figure (the quick
    // plan holds the stepped sine too briefly to settle; tests/hb.rs compares the numbers).
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    let mut r = csv::Reader::from_reader(checks.as_bytes());
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let mut figures = std::collections::BTreeSet::new();
    for rec in r.records() {
        let rec = rec.unwrap();
        for c in ["f_hz", "hb_m", "hb_fine_m", "stepped_m"] {
            let v: f64 = rec[col(c)].parse().unwrap();
            assert!(v.is_finite() && v >= 0.0, "{c} = {v}");
        }
        figures.insert(rec[col("figure")].to_string());
    }
    // Every figure whose curves are not all of the plain sign law is checked.
    for n in ["demo", "fig05", "fig07", "fig12", "fig14", "fig14-ft0.8"] {
        assert!(figures.contains(n), "{n} not cross-checked: {figures:?}");
    }
    assert!(!figures.contains("fig07-sign"));
    let md = std::fs::read_to_string(&doc).unwrap();
    assert!(md.contains("repro/fig06.svg"));
    assert!(md.contains("confirmed"));
    assert!(md.contains("text's Ft = 0.8 N"));
}

fn map_args(extra: &[&str]) -> Vec<String> {
    let x = if extra.contains(&"--x") {
        vec![]
    } else {
        vec!["--x", "ratio=0.5:1:0.25"]
    };
    let mut v: Vec<String> = ["map", "--y", "ft=0:0.5:0.25", "--set", "accel=8"]
        .iter()
        .chain(x.iter())
        .map(|s| s.to_string())
        .collect();
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

#[test]
fn map_sharded_in_three_and_merged_equals_the_unsharded_csv() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.csv");
    let o = bin()
        .args(map_args(&["--out", whole.to_str().unwrap()]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.path().join("whole.svg").is_file());
    let mut shards = Vec::new();
    for i in [2, 0, 1] {
        let s = dir.path().join(format!("s{i}.csv"));
        let o = bin()
            .args(map_args(&[
                "--shard",
                &format!("{i}/3"),
                "--out",
                s.to_str().unwrap(),
            ]))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        shards.push(s);
    }
    let merged = dir.path().join("merged.csv");
    let o = bin()
        .args(["map", "--out", merged.to_str().unwrap(), "--merge"])
        .args(&shards)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (
        std::fs::read(&whole).unwrap(),
        std::fs::read(&merged).unwrap(),
    );
    assert_eq!(String::from_utf8_lossy(&a), String::from_utf8_lossy(&b));
    assert_eq!(a.lines_count(), 10);
    // Peaks fall as ft grows at ls/lr = 0.5 (a check that the cells hold real results).
    let text = String::from_utf8(a).unwrap();
    let a1_at_half: Vec<f64> = text
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(2) == Some("0.5"))
        .map(|l| l.split(',').nth(4).unwrap().parse().unwrap())
        .collect();
    assert_eq!(a1_at_half.len(), 3);
    assert!(a1_at_half[0] > a1_at_half[1] && a1_at_half[1] > a1_at_half[2]);
    // A missing shard is an error, not a short map.
    let o = bin()
        .args([
            "map",
            "--out",
            dir.path().join("bad.csv").to_str().unwrap(),
            "--merge",
        ])
        .args(&shards[..2])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    assert!(!dir.path().join("bad.csv").exists());
}

trait LinesCount {
    fn lines_count(&self) -> usize;
}
impl LinesCount for Vec<u8> {
    fn lines_count(&self) -> usize {
        self.iter().filter(|&&b| b == b'\n').count()
    }
}

#[test]
fn bad_input_exits_2_with_a_clear_message_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.csv");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            map_args(&["--x", "foo=0:1:0.1", "--out", o]),
            "unknown parameter `foo`",
        ),
        (
            map_args(&["--x", "law=0:1:0.1", "--out", o]),
            "is not a number",
        ),
        (
            map_args(&["--x", "ratio=1:0.5:0.1", "--out", o]),
            "reversed range",
        ),
        (
            map_args(&["--x", "eo=1:6:0.5", "--out", o]),
            "step 0.5 is not a whole number",
        ),
        (map_args(&["--x", "ratio=0:1:0", "--out", o]), "step"),
        (
            map_args(&["--x", "ft=0:1:0.5", "--out", o]),
            "both vary `ft`",
        ),
        (map_args(&["--shard", "3/3", "--out", o]), "out of range"),
        (
            map_args(&["--set", "ls=3", "--set", "lr=4", "--out", o]),
            "--x varies `ratio`, and `--set ls=3` sets it too",
        ),
        (
            map_args(&["--set", "ft2=0.1", "--out", o]),
            "--y varies `ft`, and `--set ft2=0.1` sets it too",
        ),
        (
            map_args(&["--set", "ft=0.1", "--set", "ft=0.2", "--out", o]),
            "`--set ft=0.1` and `--set ft=0.2` conflict",
        ),
        (
            map_args(&["--set", "nope=1", "--out", o]),
            "unknown parameter `nope`",
        ),
        (
            map_args(&[
                "--out",
                dir.path().join("no/such/dir/m.csv").to_str().unwrap(),
            ]),
            "does not exist",
        ),
        (
            vec!["figure".into(), "fig99".into(), "--out".into(), o.into()],
            "unknown preset `fig99`",
        ),
        (
            vec![
                "figure".into(),
                "fig06".into(),
                "--set".into(),
                "ft=-1".into(),
                "--out".into(),
                o.into(),
            ],
            "`ft` = `-1`",
        ),
        // Formats: the extension decides, a contradicting --format or another extension is
        // refused.
        (
            vec![
                "figure".into(),
                "demo".into(),
                "--format".into(),
                "png".into(),
                "--out".into(),
                dir.path().join("f.svg").to_str().unwrap().into(),
            ],
            "--format png contradicts",
        ),
        (
            vec![
                "figure".into(),
                "demo".into(),
                "--out".into(),
                dir.path().join("f.pdf").to_str().unwrap().into(),
            ],
            "unknown image extension `.pdf`",
        ),
        (
            vec![
                "figure".into(),
                "demo".into(),
                "--out".into(),
                dir.path().to_str().unwrap().into(),
            ],
            "is a directory",
        ),
    ];
    for (args, needle) in cases {
        let r = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            files_in(dir.path()).is_empty(),
            "{args:?} wrote {:?}",
            files_in(dir.path())
        );
    }
}

#[test]
fn figure_writes_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["png", "svg"] {
        let out = dir.path().join(format!("f.{ext}"));
        let r = bin()
            .args([
                "figure", "fig05", "--set", "accel=10", "--offset", "1", "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let b = std::fs::read(&out).unwrap();
        match ext {
            "png" => assert_eq!(&b[1..4], b"PNG"),
            _ => assert!(String::from_utf8_lossy(&b).contains("sweep down")),
        }
    }
    // The extension decides without --format, in any case; --format agreeing is fine.
    for (name, flag, png) in [
        ("a.PNG", None, true),
        ("b.svg", Some("svg"), false),
        ("c.png", Some("png"), true),
        ("d", Some("png"), true),
        ("e", None, false),
    ] {
        let out = dir.path().join(name);
        let mut cmd = bin();
        cmd.args(["figure", "demo", "--set", "accel=20", "--out"])
            .arg(&out);
        if let Some(f) = flag {
            cmd.args(["--format", f]);
        }
        let r = cmd.output().unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let b = std::fs::read(&out).unwrap();
        assert_eq!(b.starts_with(b"\x89PNG"), png, "{name}");
        assert_eq!(b.starts_with(b"<svg"), !png, "{name}");
    }
}

#[test]
fn map_leaves_the_frequency_empty_where_a_response_has_no_peak() {
    let r = bin()
        .args(["map", "--x", "ratio=0.5:1:0.5", "--y", "f0=0:1:1"])
        .args(["--set", "accel=20", "--out", "-"])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let text = String::from_utf8(r.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "ix,iy,ratio,f0,a1_peak_m,a1_f_hz,a2_peak_m,a2_f_hz,arel_peak_m,arel_f_hz"
    );
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        for k in 0..3 {
            let (peak, freq) = (f[4 + 2 * k].parse::<f64>().unwrap(), f[5 + 2 * k]);
            if peak == 0.0 {
                assert_eq!(freq, "", "{line}");
            } else {
                assert!(freq.parse::<f64>().unwrap() > 100.0, "{line}");
            }
        }
        if f[3] == "0" {
            assert!(
                line.ends_with(",0.000000e0,"),
                "no force, no motion: {line}"
            );
        }
    }
}

/// A map says which of its keys the cells do not read (as run and mistuning do for --set), and
/// still runs; keys they read get no note.
#[test]
fn map_notes_the_keys_its_cells_do_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.csv");
    let o = bin()
        .args(["map", "--set", "accel=40", "--set", "kt=3000"])
        .args(["--x", "vr=0:1:1", "--y", "ft=0.2:0.3:0.1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("note: --set kt changes nothing here"), "{err}");
    assert!(err.contains("note: --x vr changes nothing here"), "{err}");
    assert!(!err.contains("--y ft"), "{err}");
    assert!(out.exists());
}

#[test]
fn map_takes_a_whole_number_axis_and_a_single_value() {
    // eo = 0 … 4 along x, f0 = 1 N alone along y: a one-parameter family of a linear 8-blade
    // ring (Ft = 0, kc = 300 N/m), whose engine-order peak is the closed form
    // F0/(b·√(k_eff/m − b²/4m²)), k_eff = k + 4kc·sin²(π·eo/N), to the CSV's 7 digits.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("eo.csv");
    let r = bin()
        .args(["map", "--mode", "hb", "--x", "eo=0:4:1", "--y", "f0=1:1:1"])
        .args(["--set", "model=ring", "--set", "blades=8", "--set", "ft=0"])
        .args(["--set", "kc=300", "--set", "f_end=116", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(dir.path().join("eo.svg").exists());
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 5);
    let (m, k, b) = (0.2, 1e5, 0.1);
    for (eo, row) in rows.iter().enumerate() {
        assert_eq!(row[2], eo.to_string());
        assert_eq!(row[3], "1");
        let s = (std::f64::consts::PI * eo as f64 / 8.0).sin().powi(2);
        let k_eff = k + 4.0 * 300.0 * s;
        let want = 1.0 / (b * (k_eff / m - b * b / (4.0 * m * m)).sqrt());
        let got: f64 = row[4].parse().unwrap();
        assert!((got / want - 1.0).abs() < 1e-6, "eo {eo}: {got} vs {want}");
    }
}
