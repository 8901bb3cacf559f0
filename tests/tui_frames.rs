//! Rendered frames of the explorer, driven synchronously on the real engine to a fixed
//! simulated time (no clock, no threads), so every frame is deterministic.

mod common;
use common::{app, frame as screen_of, press, render};

use blade_couple::tui::app::{App, InputMode, RunState};
use blade_couple::tui::driver::SyncDriver;
use blade_couple::tui::keys::Action;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::style::Color;

fn screen(t: &Terminal<TestBackend>) -> String {
    t.backend().to_string()
}

/// The demo preset 6 s into its first run (ls/lr = 1).
fn demo_at_6s() -> App {
    let mut a = app("demo", &[]);
    SyncDriver::new().run_for(&mut a, 6.0);
    a
}

#[test]
fn startup_80x24() {
    let a = demo_at_6s();
    assert!((a.sim_time_s - 6.0).abs() < 1e-9);
    let t = render(&a, 80, 24);
    let s = screen(&t);
    assert!(
        s.contains("direct contact") && s.contains("demo run 1/3"),
        "{s}"
    );
    insta::assert_snapshot!(s);
}

#[test]
fn startup_120x40() {
    let t = render(&demo_at_6s(), 120, 40);
    let s = screen(&t);
    assert!(s.contains("ls/lr 1 φ 360° = 0° Δt 8.9"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn element_model() {
    let mut a = app("demo", &[]);
    let mut d = SyncDriver::new();
    d.run_for(&mut a, 1.0);
    press(&mut a, 'm');
    d.run_for(&mut a, 6.0);
    let s = screen(&render(&a, 120, 40));
    // a3 has its own axis (key `a`, see friction_element_a3_on_its_own_axis).
    for k in ["friction element", "m3", "k3", "ft1", "ft2", "y3", "before"] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    // After the edit the status keeps its separators and wraps onto its second line.
    let status: Vec<&str> = s.lines().take(2).collect();
    assert!(status[0].contains("element │ coulomb │"), "{s}");
    assert!(
        !status[1].trim_matches(['"', ' ']).is_empty(),
        "a blank second line:\n{s}"
    );
    insta::assert_snapshot!(s);
}

#[test]
fn help_overlay() {
    let mut a = demo_at_6s();
    a.update(Action::ToggleHelp);
    let s = screen(&render(&a, 80, 24));
    assert!(
        s.contains("keys (? or Esc closes)") && s.contains("Ctrl-C"),
        "{s}"
    );
    insta::assert_snapshot!(s);
}

/// Fig. 6 played to the end at the paper's sweep rate (six sweeps of 37.7 s simulated each,
/// driven synchronously), so the frame shows the figure as the paper draws it.
fn fig06_finished() -> App {
    let mut a = app("fig06", &[]);
    SyncDriver::new().run_to_end(&mut a);
    assert_eq!(a.run_state, RunState::Finished);
    assert!(a.all_finished());
    assert_eq!(a.kept.len(), 5);
    a
}

#[test]
fn finished_preset_family_120x40() {
    let s = screen(&render(&fig06_finished(), 120, 40));
    // The read-out table names the six ratios, each with its peak.
    for r in [
        "━━ 1 ",
        "━━ 0.9 ",
        "━━ 0.8 ",
        "━━ 0.7 ",
        "━━ 0.6 ",
        "━━ 0.5 ",
    ] {
        assert!(s.contains(r), "{r} missing:\n{s}");
    }
    assert!(s.contains("fig06 run 6/6") && s.contains("finished"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn finished_preset_family_80x24() {
    let s = screen(&render(&fig06_finished(), 80, 24));
    // At 80x24 the table keeps the newest rows and counts the rest.
    assert!(s.contains("━━ 0.5 ") && s.contains("ratio (+"), "{s}");
    // The amplitude axis fits the data (a 10.5 mm peak on five rows: no axis to 20 mm, and the
    // curves reach the chart's top row).
    let rows: Vec<&str> = s.lines().collect();
    let chart = rows
        .iter()
        .position(|r| r.contains("┌ a1 a2 [mm]"))
        .unwrap();
    let top = rows[chart + 1];
    assert!(
        top.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)),
        "the top row is empty:\n{s}"
    );
    assert!(!s.contains("││20 │"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn typed_value_rejected() {
    let mut a = demo_at_6s();
    a.selected = a.visible().iter().position(|s| s.key == "ft").unwrap();
    a.update(Action::StartInput);
    for c in "-0.3".chars() {
        a.update(Action::InputChar(c));
    }
    let run = a.run_id;
    a.update(Action::Accept);
    assert_eq!(
        a.mode,
        InputMode::Input {
            text: "-0.3".into(),
            selected: false
        }
    );
    assert_eq!((a.params.ft_n[0], a.run_id), (0.3, run), "nothing changed");
    let s = screen(&render(&a, 80, 24));
    assert!(s.contains("-0.3▏"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn too_small() {
    let s = screen(&render(&demo_at_6s(), 50, 15));
    assert!(s.contains("needs at least 60x20"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn ascii_and_no_color_element_with_kept_curve() {
    let mut a = demo_at_6s();
    a.update(Action::KeepCurve);
    a.update(Action::SwitchModel);
    SyncDriver::new().run_for(&mut a, 3.0);
    a.display.unicode = false;
    a.display.color = false;
    // The element's steady curve is stable here; mark the stretch above its resonance unstable
    // (drawing is a pure function of state), so that the frame shows how unstable stretches
    // are told apart without colour.
    for q in a.current.steady.iter_mut().filter(|q| q.point.f_hz > 112.7) {
        q.stable = Some(false);
    }
    let t = render(&a, 100, 30);
    let buf = t.backend().buffer();
    assert!(
        buf.content()
            .iter()
            .all(|c| c.fg == Color::Reset && c.bg == Color::Reset)
    );
    assert!(buf.content().iter().all(|c| c.symbol().is_ascii()));
    // Without colour, kept curves are drawn with their digit, and the read-out table (the
    // legend) names it.
    let s = screen(&t);
    assert!(
        s.contains("1: direct") && s.contains("2: before direct"),
        "{s}"
    );
    // The steady-state curves: '+' stable, 'x' unstable, both named in the bottom border (and
    // the current one's row in the table).
    assert_eq!(s.matches("+: steady (HB)").count(), 2, "{s}");
    assert!(
        s.contains("+: steady (HB)") && s.contains("x: unstable"),
        "{s}"
    );
    // a1 and a2 are told apart by their line, named there too; the ASCII swatch of a line is
    // "==", which cannot read as a minus sign.
    assert!(
        s.contains("a1 solid  a2 dashed") && s.contains("== element"),
        "{s}"
    );
    assert!(s.contains("+++") && s.contains("xxx"), "{s}");
    assert!(
        s.contains("2222"),
        "the ghost curve is drawn with its digit 2:\n{s}"
    );
    insta::assert_snapshot!(s);
}

#[test]
fn preset_picker() {
    let mut a = demo_at_6s();
    a.update(Action::OpenPresets);
    a.update(Action::SelectNext);
    let s = screen(&render(&a, 80, 24));
    assert!(s.contains("fig05") && s.contains("fig14"), "{s}");
    insta::assert_snapshot!(s);
}

/// The demo played to the end: three sweeps (ls/lr = 1, 0.75, 0.5), the first two kept.
fn demo_finished() -> App {
    let mut a = app("demo", &[]);
    SyncDriver::new().run_to_end(&mut a);
    assert_eq!(a.kept.len(), 2);
    a
}

/// The text of the current curve's `a1` (in mm) at `f`, as the read-out prints it.
fn a1_at(a: &App, f: f64) -> f64 {
    let s: Vec<(f64, f64)> = a
        .current
        .points
        .iter()
        .map(|p| (p.f_hz, p.amp_m[0] * 1e3))
        .collect();
    blade_couple::tui::view::value_at(&s, f).unwrap()
}

#[test]
fn cursor_with_readouts() {
    let mut a = demo_finished();
    // The first press shows the cursor mid-band, each further one moves it 1 % of the band.
    for _ in 0..5 {
        press(&mut a, '.');
    }
    let f = a.view.cursor_hz.unwrap();
    assert!((f - 112.56).abs() < 1e-9, "{f}");
    let s = screen(&render(&a, 120, 40));
    assert!(s.contains("cursor 112.560 Hz"), "{s}");
    // The current curve's row (ls/lr = 0.5) reads a1 at the cursor and its peak.
    let row = s
        .lines()
        .find(|l| l.contains("0.5 ") && l.contains('│') && l.contains("112."))
        .unwrap_or_else(|| panic!("no 0.5 row:\n{s}"));
    let v = blade_couple::tui::axis::value_text(a1_at(&a, f));
    assert!(row.contains(&v), "{v} not in {row}");
    let (pf, pa) = a
        .current
        .points
        .iter()
        .map(|p| (p.f_hz, p.amp_m[0] * 1e3))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap();
    let peak = format!("{} {pf:.2}", blade_couple::tui::axis::value_text(pa));
    assert!(row.contains(&peak), "{peak} not in {row}");
    insta::assert_snapshot!(s);
}

#[test]
fn log_axis() {
    let mut a = demo_finished();
    press(&mut a, 'g');
    let s = screen(&render(&a, 120, 40));
    assert!(s.contains("a1 a2 [dB re 1 mm]"), "{s}");
    // Round dB ticks: some multiple of 10 below 0 dB is labelled.
    assert!(s.contains("-20") || s.contains("-30"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn zoom_around_the_cursor() {
    let mut a = demo_finished();
    press(&mut a, '.');
    let run = a.run_id;
    press(&mut a, 'z');
    let (lo, hi) = a.view.zoom_hz.unwrap();
    assert!((hi - lo - 0.375).abs() < 1e-9);
    assert_eq!(a.run_id, run, "zooming does not restart the run");
    let s = screen(&render(&a, 120, 40));
    assert!(s.contains("zoom (Z: whole band)"), "{s}");
    // Tick labels are inside the zoomed band (112.3125 .. 112.6875).
    let ticks = s.lines().find(|l| l.contains("f [Hz]│")).unwrap();
    assert!(
        ticks.contains("112.40") && ticks.contains("112.60"),
        "{ticks}"
    );
    assert!(
        !ticks.contains("111.75") && !ticks.contains("113.00"),
        "{ticks}"
    );
    insta::assert_snapshot!(s);
}

#[test]
fn friction_element_a3_on_its_own_axis() {
    let mut a = app("demo", &[("model", "element")]);
    SyncDriver::new().run_for(&mut a, 20.0);
    press(&mut a, 'a');
    let s = screen(&render(&a, 120, 40));
    // a3 is tens of µm: drawn on a µm axis, its peak read in µm.
    assert!(s.contains("a3 [µm]"), "{s}");
    let peak_um = a
        .current
        .points
        .iter()
        .map(|p| p.amp_m[2] * 1e6)
        .fold(0.0, f64::max);
    assert!(peak_um > 1.0 && peak_um < 500.0, "{peak_um}");
    let v = blade_couple::tui::axis::value_text(peak_um);
    assert!(s.contains(&v), "{v}:\n{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn legend_leaves_a_peak_in_the_top_right_free() {
    // The band ends just past the resonance (112.54 Hz): the peak is at the top right.
    let mut a = app("demo", &[("f_start", "111.3"), ("f_end", "112.6")]);
    SyncDriver::new().run_to_end(&mut a);
    let t = render(&a, 120, 40);
    let s = screen(&t);
    // The top rows of the response plot, right quarter: the curve's peak is drawn there.
    let lines: Vec<&str> = s.lines().collect();
    let top = lines
        .iter()
        .position(|l| l.contains("a1 a2 [mm]"))
        .expect("response plot");
    let braille = |l: &str| {
        let cells: Vec<char> = l.chars().collect();
        cells[cells.len() * 3 / 4..]
            .iter()
            .any(|c| ('\u{2801}'..='\u{28ff}').contains(c))
    };
    assert!(
        lines[top + 1..top + 4].iter().any(|l| braille(l)),
        "peak not drawn in the top right:\n{s}"
    );
    insta::assert_snapshot!(s);
}

#[test]
fn footer_message_at_80x24_keeps_help_and_quit() {
    let mut a = demo_at_6s();
    press(&mut a, 's');
    let s = screen(&render(&a, 80, 24));
    let footer = s.lines().last().unwrap();
    assert!(footer.contains("steady (HB) curve hidden"), "{footer}");
    assert!(
        footer.contains("? help") && footer.contains("q quit"),
        "{footer}"
    );
    press(&mut a, 'j');
    let s = screen(&render(&a, 80, 24));
    assert!(!s.contains("curve hidden"), "the next key clears it");
    // Hidden, the steady curve is named nowhere: not in the table, not in the line key.
    assert!(!s.contains("steady (HB)") && !s.contains("HB "), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn quit_confirmation() {
    let mut a = demo_at_6s();
    press(&mut a, 'c');
    press(&mut a, 'q');
    assert!(a.confirm_quit && !a.should_quit);
    let s = screen(&render(&a, 80, 24));
    assert!(s.contains("Quit and lose 1 kept curve?"), "{s}");
    assert!(s.lines().last().unwrap().contains("q/y quit"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn time_history_cursor_reads_every_trace() {
    let mut a = demo_at_6s();
    a.handle_key(&KeyEvent::new(KeyCode::Tab, KeyModifiers::NONE));
    press(&mut a, '.');
    let h = a.screen.history().expect("a couple's time history");
    let c = h.cursor.unwrap();
    assert!((c - 2.04).abs() < 1e-9, "{c}");
    let s = screen(&render(&a, 120, 40));
    // y1 at the cursor's phase, from the same triggered window the chart draws.
    let y1 = blade_couple::tui::scope::window_points(&h.samples, 4, |s| s.y_m[0] * 1e3);
    let v = blade_couple::tui::view::value_at(&y1, c).unwrap();
    let text = format!("at 2.04 T: y1 {}", blade_couple::tui::axis::value_text(v));
    assert!(s.contains(&text), "{text}:\n{s}");
    assert!(s.contains(" y2 ") && s.contains(" mm "), "{s}");
}

#[test]
fn the_header_keeps_its_height_when_parameters_change() {
    let mut a = demo_at_6s();
    let top = |a: &App, w: u16, h: u16| {
        screen(&render(a, w, h))
            .lines()
            .position(|l| l.contains("┌ parameters"))
            .unwrap()
    };
    let before = [top(&a, 120, 40), top(&a, 80, 24)];
    // A longer model name, two friction forces, a law with a note on the steady state.
    a.update(Action::SwitchModel);
    a.update(Action::CycleLaw);
    SyncDriver::new().run_for(&mut a, 0.5);
    assert!(a.steady_note.is_some(), "sign is solved as coulomb: a note");
    assert_eq!([top(&a, 120, 40), top(&a, 80, 24)], before);
}

#[test]
fn a_click_on_the_response_chart_reads_its_frequency() {
    // The mouse maps a screen column of the response chart to its frequency, as the chart
    // lays it out: increasing across the graph, spanning the band, nothing over the panel.
    use blade_couple::tui::draw::frequency_at;
    use ratatui::layout::Rect;
    let a = demo_at_6s();
    let screen = Rect::new(0, 0, 120, 40);
    let (lo, hi) = a.full_band();
    let row = (0..40)
        .find(|&r| (0..120).any(|c| frequency_at(&a, screen, c, r).is_some()))
        .expect("a row of the chart");
    let cols: Vec<(u16, f64)> = (0..120)
        .filter_map(|c| frequency_at(&a, screen, c, row).map(|f| (c, f)))
        .collect();
    assert!(cols.len() > 60, "{} columns", cols.len());
    assert!(
        cols.iter().all(|&(c, _)| c >= 34),
        "no frequency over the parameter panel"
    );
    assert!(
        cols.windows(2)
            .all(|w| w[1].1 > w[0].1 && w[1].0 == w[0].0 + 1)
    );
    assert!((cols[0].1 - lo).abs() < 1e-9 && (cols[cols.len() - 1].1 - hi).abs() < 1e-9);
    // Above the chart (the time history) there is no frequency.
    assert!((0..120).all(|c| frequency_at(&a, screen, c, 5).is_none()));
    // A click places the cursor there; the read-out follows.
    let mut b = demo_at_6s();
    let (c, f) = cols[cols.len() / 2];
    b.view.place_cursor((lo, hi), f);
    let s = screen_of(&b, 120, 40);
    assert!(
        s.contains(&format!("cursor {:.3} Hz", b.view.cursor_hz.unwrap())),
        "{s}"
    );
    assert!((b.view.cursor_hz.unwrap() - f).abs() < 1e-3, "column {c}");
}

/// After `m`, `f` and `m` on fig06 the read-out's rows differ in model, law and ratio; at
/// 80x24 their labels do not fit, so they drop their keys, which the heading names once, and
/// no two rows read the same (the interrupted member kept among them).
#[test]
fn cut_labels_keep_what_tells_the_curves_apart() {
    let mut a = app("fig06", &[]);
    let mut d = SyncDriver::new();
    // Into the second member (ratio 0.9): a member sweeps 1.5 Hz at 0.25 rad/s² in 37.7 s.
    d.run_for(&mut a, 40.0);
    assert_eq!(a.params.ratio, 0.9);
    for k in ['m', 'f', 'm'] {
        press(&mut a, k);
        d.run_for(&mut a, 2.0);
    }
    for (w, h) in [(80, 24), (120, 40)] {
        let s = screen_of(&a, w, h);
        let labels: Vec<String> = s
            .lines()
            .filter_map(|l| l.split_once("│━━ "))
            .map(|(_, rest)| rest.split('│').next().unwrap().trim().to_string())
            .filter(|l| !l.starts_with("steady"))
            .collect();
        assert!(labels.len() >= 2, "{s}");
        for (i, x) in labels.iter().enumerate() {
            for y in &labels[i + 1..] {
                assert_ne!(x, y, "two rows read the same at {w}x{h}:\n{s}");
            }
        }
        if w == 80 {
            let heading = s.lines().find(|l| l.contains("a1 peak at")).unwrap();
            for k in ["model", "law", "ratio"] {
                assert!(heading.contains(k), "the heading names {k}:\n{s}");
            }
            assert!(labels.iter().all(|l| !l.contains(" = ")), "{s}");
        } else {
            assert!(labels.iter().all(|l| l.contains("ratio = ")), "{s}");
        }
    }
}
