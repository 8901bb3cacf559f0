//! Rendered frames of the explorer's mistuning view (`M` on a ring; `--preset ring-mistuning`
//! opens in it), its study stepped synchronously on the real engine a sample at a time, so
//! every frame is deterministic: the AF histogram with AF = 1 and Whitehead's bound, the
//! running summary, and the worst wheel's blade bars.

mod common;
use common::{app, frame as screen, press};

use blade_couple::report::mistuning::{MistuningSpec, solve_sample, tuned_peak};
use blade_couple::tui::app::App;
use blade_couple::tui::driver::SyncDriver;

/// The study's wheel without friction: linear, so its 100 samples take milliseconds.
fn linear_study() -> (App, SyncDriver) {
    let mut a = app("ring-mistuning", &[("ft", "0")]);
    assert!(
        a.screen.is_mistuning(),
        "the mistuning preset opens in its view"
    );
    let mut d = SyncDriver::new();
    // The tuned peak, then every sample.
    assert_eq!(d.run_study(&mut a, usize::MAX), 101);
    (a, d)
}

#[test]
fn a_finished_linear_study_120x40() {
    let (a, _) = linear_study();
    let st = &a.mistuning;
    assert_eq!((st.delivered(), st.failed()), (100, 0));
    let s = screen(&a, 120, 40);
    for k in [
        "amplification factor AF = peak / tuned peak · 100 of 100 wheels",
        " done ",
        "done 100/100",
        "summary · K = 100 (n/N)",
        "Whitehead ½(1+√24)",
        "worst wheel: sample",
        "mistuning study 100/100",
        "study done",
        "n/N samples K",
        "M wheel view",
    ] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    // The summary shown is the engine's of the same samples.
    let sum = st.summary.as_ref().unwrap();
    assert!(s.contains(&format!("max {:.3}", sum.max)), "{s}");
    assert!(s.contains(&format!("median {:.3}", sum.median)), "{s}");
    // The worst wheel is the sample of the largest AF, with its seed.
    let w = st.worst_sample().unwrap();
    assert_eq!(w.outcome.as_ref().unwrap().af, sum.max);
    assert!(s.contains(&format!("seed {}", w.seed)), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn a_finished_linear_study_80x24() {
    let (a, _) = linear_study();
    let s = screen(&a, 80, 24);
    for k in ["AF · 100/100", "done 100/100", "worst: #", "tuned", "blade"] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    insta::assert_snapshot!(s);
}

/// The UI's samples are the engine's: the same sample solved alone gives the same AF.
#[test]
fn the_view_shows_the_engines_samples() {
    let (a, _) = linear_study();
    let spec = MistuningSpec::new(a.params.clone(), String::new(), 100).unwrap();
    let tuned = tuned_peak(&spec).unwrap();
    assert_eq!(a.mistuning.tuned_m(), Some(tuned.peak_m));
    for s in [0, 41, 99] {
        assert_eq!(
            a.mistuning.results[s],
            solve_sample(&spec, tuned.peak_m, s),
            "sample {s}"
        );
    }
}

#[test]
fn more_samples_go_on_fewer_keep_the_first_and_a_change_starts_afresh() {
    let (mut a, mut d) = linear_study();
    let first = a.mistuning.results.clone();
    press(&mut a, 'N');
    assert_eq!(a.mistuning.samples, 200);
    // Samples 100 to 199 only: the tuned peak is known.
    assert_eq!(d.run_study(&mut a, usize::MAX), 100);
    assert_eq!(a.mistuning.delivered(), 200);
    assert_eq!(a.mistuning.results[..100], first[..]);
    press(&mut a, 'n');
    press(&mut a, 'n');
    assert_eq!(a.mistuning.samples, 50);
    assert_eq!(d.run_study(&mut a, usize::MAX), 0, "nothing left to solve");
    assert_eq!(a.mistuning.results[..], first[..50]);
    let s = screen(&a, 120, 40);
    assert!(s.contains("done 50/50"), "{s}");
    // Another seed is another set of wheels: from the tuned peak again.
    a.change("seed", "2");
    assert_eq!(a.mistuning.delivered(), 0);
    assert_eq!(d.run_study(&mut a, 3), 3);
    assert_eq!(a.mistuning.delivered(), 2);
    assert_ne!(a.mistuning.results[0].seed, first[0].seed);
    // Another coupling is another tuned wheel: its peak is solved again.
    let before = a.mistuning.tuned_m().unwrap();
    a.change("kc", "1000");
    d.run_study(&mut a, 1);
    let spec = MistuningSpec::new(a.params.clone(), String::new(), 50).unwrap();
    let tuned = tuned_peak(&spec).unwrap().peak_m;
    assert_eq!(a.mistuning.tuned_m(), Some(tuned));
    assert!((tuned / before - 1.0).abs() > 1e-3, "{tuned} {before}");
}

#[test]
fn m_goes_back_to_the_wheel_and_returns_to_the_study() {
    let (mut a, mut d) = linear_study();
    press(&mut a, 'M');
    assert!(!a.screen.is_mistuning());
    d.run_for(&mut a, 1.0);
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("wheel: y now") && s.contains("M mistuning"),
        "{s}"
    );
    press(&mut a, 'M');
    assert_eq!(
        d.run_study(&mut a, usize::MAX),
        0,
        "the same wheel: nothing to redo"
    );
    assert!(screen(&a, 120, 40).contains("done 100/100"));
}

/// The frictional wheel (harmonic balance, a few tenths of a second a sample): the view
/// before anything is in, and after the tuned peak and two samples.
#[test]
fn a_frictional_study_fills_as_samples_come_80x24() {
    let mut a = app("ring-mistuning", &[]);
    let s = screen(&a, 80, 24);
    assert!(s.contains("solving the tuned wheel"), "{s}");
    assert!(s.contains("none yet") && s.contains("done 0/100"), "{s}");
    let mut d = SyncDriver::new();
    assert_eq!(d.run_study(&mut a, 3), 3);
    let st = &a.mistuning;
    assert_eq!((st.delivered(), st.values().len()), (2, 2));
    let s = screen(&a, 80, 24);
    for k in ["AF · 2/100", "solving", "done 2/100", "tuned", "worst: #"] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    insta::assert_snapshot!(s);
}

#[test]
fn a_couple_has_no_study_and_a_refused_wheel_says_why() {
    let mut a = app("demo", &[]);
    press(&mut a, 'M');
    assert!(!a.screen.is_mistuning());
    let s = screen(&a, 120, 40);
    assert!(s.contains("needs a wheel (model = ring"), "{s}");
    // Explicit deviations leave nothing to draw.
    let mut a = app("ring-mistuning", &[("ft", "0")]);
    a.close_mistuning();
    a.change(
        "deltas",
        "0.01,-0.01,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0",
    );
    press(&mut a, 'M');
    let mut d = SyncDriver::new();
    d.run_study(&mut a, usize::MAX);
    let s = screen(&a, 120, 40);
    assert!(s.contains("deltas: explicit blade deviations"), "{s}");
    assert!(s.contains("study failed"), "{s}");
}

/// Every size from the smallest the explorer supports draws the view, in ASCII too.
#[test]
fn the_view_draws_at_any_size() {
    let (mut a, _) = linear_study();
    for (w, h) in [(60, 20), (61, 21), (72, 22), (100, 30), (200, 60)] {
        let s = screen(&a, w, h);
        assert!(s.contains("mistuning study 100/100"), "{w}x{h}:\n{s}");
    }
    a.display.unicode = false;
    a.display.color = false;
    let s = screen(&a, 80, 24);
    assert!(s.is_ascii(), "{s}");
    assert!(s.contains("(1+sqrt 24)/2") && s.contains("worst: #"), "{s}");
}

/// `e` in the mistuning view exports the study, as `mistuning` writes it: the same sample rows
/// and the same summary statistics as the command line's run of the same wheel.
#[test]
fn the_views_export_is_the_command_lines_study() {
    let (a, _) = linear_study();
    let (samples, summary) = blade_couple::tui::export::mistuning_csv(&a.mistuning).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cli.csv");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args(["mistuning", "--preset", "ring-mistuning", "--set", "ft=0"])
        .args(["--samples", "100", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The rows (after the info line, which names where the wheel came from) are the same.
    let rows = |bytes: &[u8]| -> Vec<String> {
        String::from_utf8_lossy(bytes)
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(String::from)
            .collect()
    };
    let cli = std::fs::read(&out).unwrap();
    assert_eq!(rows(&samples), rows(&cli));
    assert_eq!(rows(&samples).len(), 101, "header and 100 samples");
    let cli_summary = std::fs::read(dir.path().join("cli.summary.csv")).unwrap();
    assert_eq!(summary, cli_summary);
}

/// At 80×24 the mistuning view's panel starts with what the study is about (the scatter, the
/// seed, the disk coupling), the blade's mass and stiffness after them; `M` to the wheel view
/// and back keeps the selected parameter selected, whatever its row.
#[test]
fn the_study_s_parameters_lead_its_panel_and_the_selection_follows_the_view() {
    let (mut a, _) = linear_study();
    let s = screen(&a, 80, 24);
    let panel: Vec<&str> = s.lines().skip(3).take(5).collect();
    for (row, key) in panel
        .iter()
        .zip(["mistuning", "seed", "kc", "blades", "eo"])
    {
        assert!(
            row.contains(&format!("│{key} ")),
            "{key} not in {row}:\n{s}"
        );
    }
    let line_of = |k: &str| s.lines().position(|l| l.contains(&format!("│{k} ")));
    assert!(
        line_of("kt") < line_of("m1"),
        "the blade's own keys after:\n{s}"
    );
    assert_eq!(a.selected_spec().key, "mistuning");
    press(&mut a, 'M');
    assert!(!a.screen.is_mistuning());
    assert_eq!(a.selected_spec().key, "mistuning");
    let keys: Vec<&str> = a.visible().iter().map(|s| s.key).collect();
    assert_eq!(
        &keys[..4],
        ["model", "law", "blade", "m1"],
        "the wheel view's usual order"
    );
    press(&mut a, 'M');
    assert!(a.screen.is_mistuning());
    assert_eq!(a.selected_spec().key, "mistuning");
}
