//! `blade-couple mistuning` from the outside: determinism, shards and their merge, one sample
//! alone, the resumed journal, the strength sweep, bad input and the user's files.

use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

fn run(args: &[&str], dir: &Path) -> Output {
    bin().args(args).current_dir(dir).output().unwrap()
}

fn ok(args: &[&str], dir: &Path) -> Output {
    let o = run(args, dir);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// A scratch folder, removed when the test ends (pass or fail).
fn tmp(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("bc-mistuning-{name}-"))
        .tempdir()
        .unwrap()
}

const LINEAR: [&str; 4] = ["--set", "ft=0", "--set", "mistuning=0.03"];

#[test]
fn the_same_seed_gives_the_same_bytes_and_shards_merge_into_them() {
    let scratch = tmp("shards");
    let d = scratch.path().to_path_buf();
    let with = |extra: &[&str]| {
        let mut a = vec!["mistuning", "--samples", "11"];
        a.extend(LINEAR);
        a.extend(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    ok(&args(&with(&["--out", "a.csv"])), &d);
    ok(&args(&with(&["--out", "b.csv"])), &d);
    let a = std::fs::read(d.join("a.csv")).unwrap();
    assert_eq!(a, std::fs::read(d.join("b.csv")).unwrap());
    assert_eq!(String::from_utf8_lossy(&a).lines().count(), 12);
    for ext in ["summary.csv", "svg"] {
        assert!(d.join(format!("a.{ext}")).is_file(), "a.{ext}");
    }
    // The summary's worst-case amplitude is the largest peak among the samples' rows, and AF
    // max times the tuned peak.
    let summary = std::fs::read_to_string(d.join("a.summary.csv")).unwrap();
    let mut r = csv::Reader::from_reader(summary.as_bytes());
    let h = r.headers().unwrap().clone();
    let rec = r.records().next().unwrap().unwrap();
    let col = |n: &str| {
        rec[h.iter().position(|x| x == n).unwrap()]
            .parse::<f64>()
            .unwrap()
    };
    let worst = col("worst_peak_m");
    assert!((worst - col("af_max") * col("tuned_peak_m")).abs() <= 1e-12 * worst);
    let text = String::from_utf8_lossy(&a).to_string();
    let mut rows = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let ph = rows.headers().unwrap().clone();
    let peak = ph.iter().position(|x| x == "peak_m").unwrap();
    let largest = rows
        .records()
        .map(|r| r.unwrap()[peak].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(
        (largest - worst).abs() <= 1e-12 * worst,
        "{largest} {worst}"
    );
    for i in 0..3 {
        let shard = format!("{i}/3");
        let out = format!("s{i}.csv");
        ok(&args(&with(&["--shard", &shard, "--out", &out])), &d);
        assert!(!d.join(format!("s{i}.svg")).exists());
    }
    ok(
        &[
            "mistuning",
            "--merge",
            "s2.csv",
            "s0.csv",
            "s1.csv",
            "--out",
            "m.csv",
        ],
        &d,
    );
    assert_eq!(std::fs::read(d.join("m.csv")).unwrap(), a);
    assert_eq!(
        std::fs::read(d.join("m.summary.csv")).unwrap(),
        std::fs::read(d.join("a.summary.csv")).unwrap()
    );
    // Sample 7 alone is row 7.
    let o = ok(&args(&with(&["--sample", "7", "--out", "-"])), &d);
    let alone = String::from_utf8(o.stdout).unwrap();
    let text = String::from_utf8(a).unwrap();
    let row7 = text.lines().nth(8).unwrap();
    assert_eq!(alone.lines().nth(1).unwrap(), row7);
    assert!(row7.starts_with("7,"));
    // Shards that do not belong together are refused.
    ok(
        &args(&{
            let mut v = with(&["--shard", "1/3", "--out", "other.csv"]);
            v.extend(["--set".into(), "seed=9".into()]);
            v
        }),
        &d,
    );
    let o = run(
        &[
            "mistuning",
            "--merge",
            "s0.csv",
            "other.csv",
            "s2.csv",
            "--out",
            "x.csv",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another study"));
    assert!(!d.join("x.csv").exists());
    let o = run(
        &["mistuning", "--merge", "s0.csv", "s1.csv", "--out", "x.csv"],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("shard 2/3 is missing"));
    assert!(!d.join("x.csv").exists());
}

#[test]
fn an_interrupted_run_resumes_from_its_journal_to_the_same_bytes() {
    let scratch = tmp("resume");
    let d = scratch.path().to_path_buf();
    let args = ["mistuning", "--samples", "16", "--set", "mistuning=0.02"];
    // Run to the end once, for the reference.
    let mut full = args.to_vec();
    full.extend(["--out", "ref.csv"]);
    ok(&full, &d);
    // Streamed to standard output (no journal: each row as it is in order), the same bytes.
    let mut piped = args.to_vec();
    piped.extend(["--out", "-"]);
    assert_eq!(
        ok(&piped, &d).stdout,
        std::fs::read(d.join("ref.csv")).unwrap()
    );
    // Start again, and end it as a kill would once three rows are in its journal (the test
    // hook: deterministic where a kill on a timer may come after the run has finished).
    let mut part = args.to_vec();
    part.extend(["--out", "r.csv"]);
    let o = bin()
        .args(&part)
        .current_dir(&d)
        .env("BLADE_COUPLE_TEST_STOP_AFTER", "3")
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(137),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        !d.join("r.csv").exists(),
        "an interrupted run writes no output"
    );
    let journal = d.join("r.csv.partial");
    let text = std::fs::read_to_string(&journal).unwrap();
    let samples: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(
        samples,
        ["0", "1", "2"],
        "the journal holds the first rows, in order"
    );
    // Nothing else is left: the output is written from the journal only at the end.
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("r.") || n.starts_with(".r."))
        .collect();
    names.sort();
    assert_eq!(names, ["r.csv.partial"], "no temporary file");
    let o = ok(&part, &d);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("resumed from the journal"), "{err}");
    assert_eq!(
        std::fs::read(d.join("r.csv")).unwrap(),
        std::fs::read(d.join("ref.csv")).unwrap()
    );
    assert!(
        !journal.exists(),
        "the journal is removed once the output is written"
    );
}

#[test]
fn bad_requests_exit_2_naming_the_value_and_write_nothing() {
    let scratch = tmp("bad");
    let d = scratch.path().to_path_buf();
    for (args, needle) in [
        (vec!["--samples", "0"], "--samples 0"),
        (vec!["--set", "mistuning=-0.1"], "mistuning"),
        (vec!["--set", "model=direct"], "model = ring"),
        (vec!["--samples", "5", "--sample", "5"], "--sample 5"),
        (vec!["--set", "deltas=0.1,0.2"], "deltas"),
        (vec!["--strengths", "0.05:0:0.01"], "--strengths"),
        (vec!["--strengths", "0:0.05:0.01", "--kc", "a"], "--kc"),
        (vec!["--shard", "3/3"], "--shard"),
        (
            vec!["--shard", "0/2", "--sample", "1"],
            "exclude each other",
        ),
        (vec!["--merge", "a.csv", "--set", "kc=1"], "drop --set"),
    ] {
        let mut a = vec!["mistuning", "--out", "bad.csv"];
        a.extend(&args);
        let o = run(&a, &d);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(
            std::fs::read_dir(&d).unwrap().next().is_none(),
            "{args:?} wrote a file"
        );
    }
}

#[test]
fn a_device_output_stays_a_device_and_gets_no_journal_or_siblings() {
    let scratch = tmp("dev");
    let d = scratch.path().to_path_buf();
    let mut a = vec!["mistuning", "--samples", "3", "--out", "/dev/null"];
    a.extend(LINEAR);
    ok(&a, &d);
    let meta = std::fs::metadata("/dev/null").unwrap();
    use std::os::unix::fs::FileTypeExt;
    assert!(meta.file_type().is_char_device());
    for p in [
        "/dev/null.partial",
        "/dev/null.summary.csv",
        "/dev/null.svg",
    ] {
        assert!(!Path::new(p).exists(), "{p}");
    }
}

#[test]
fn the_strength_sweep_writes_a_row_per_family_and_strength() {
    let scratch = tmp("strength");
    let d = scratch.path().to_path_buf();
    ok(
        &[
            "mistuning",
            "--strengths",
            "0:0.02:0.01",
            "--kc",
            "250,1000",
            "--samples",
            "4",
            "--set",
            "ft=0",
            "--out",
            "s.csv",
        ],
        &d,
    );
    let text = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    // ft = 0: the linear family only, 2 couplings × 3 strengths.
    assert_eq!(rows.len(), 6, "{text}");
    // At mistuning 0 every AF statistic is 1.
    for r in rows.iter().filter(|r| r.split(',').nth(2) == Some("0")) {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(&f[6..11], ["1", "1", "1", "1", "1"], "{r}");
    }
    assert!(d.join("s.svg").is_file());
}

#[test]
fn a_merge_is_checked_whole_before_a_row_is_written() {
    // The merge reads its shards a row at a time (none held): every shard is checked to the
    // last row first, so a shard cut short, or one whose rows are out of order, leaves nothing
    // written, not even on standard output.
    let scratch = tmp("merge-check");
    let d = scratch.path().to_path_buf();
    let mut base = vec!["mistuning", "--samples", "9"];
    base.extend(LINEAR);
    for i in 0..3 {
        let (shard, out) = (format!("{i}/3"), format!("s{i}.csv"));
        let mut a = base.clone();
        a.extend(["--shard", &shard, "--out", &out]);
        ok(&a, &d);
    }
    let s1 = std::fs::read_to_string(d.join("s1.csv")).unwrap();
    let lines: Vec<&str> = s1.lines().collect();
    // Cut short: the last row gone.
    std::fs::write(
        d.join("cut.csv"),
        lines[..lines.len() - 1].join("\n") + "\n",
    )
    .unwrap();
    // Out of order: the last two rows swapped.
    let mut swapped = lines.clone();
    let n = swapped.len();
    swapped.swap(n - 1, n - 2);
    std::fs::write(d.join("swapped.csv"), swapped.join("\n") + "\n").unwrap();
    for (bad, why) in [("cut.csv", "holds 2 rows"), ("swapped.csv", "holds 3 rows")] {
        for out in ["x.csv", "-"] {
            let o = run(
                &[
                    "mistuning",
                    "--merge",
                    "s0.csv",
                    bad,
                    "s2.csv",
                    "--out",
                    out,
                ],
                &d,
            );
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{bad} to {out}: {err}");
            assert!(err.contains(why) && err.contains(bad), "{bad}: {err}");
            assert!(o.stdout.is_empty(), "{bad} to {out}");
            assert!(!d.join("x.csv").exists(), "{bad}");
        }
    }
    // Whole, the shards merge to standard output as to a file.
    let o = ok(
        &[
            "mistuning",
            "--merge",
            "s0.csv",
            "s1.csv",
            "s2.csv",
            "--out",
            "-",
        ],
        &d,
    );
    let mut whole = base.clone();
    whole.extend(["--out", "w.csv"]);
    ok(&whole, &d);
    assert_eq!(o.stdout, std::fs::read(d.join("w.csv")).unwrap());
}
