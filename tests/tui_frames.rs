//! Rendered frames of the explorer, driven synchronously on the real engine to a fixed
//! simulated time (no clock, no threads), so every frame is deterministic.

use blade_couple::preset::Preset;
use blade_couple::tui::app::{App, InputMode, RunState};
use blade_couple::tui::display::DisplayOptions;
use blade_couple::tui::draw::draw;
use blade_couple::tui::driver::SyncDriver;
use blade_couple::tui::keys::Action;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::style::Color;

fn app(preset: &str, overrides: &[(&str, &str)]) -> App {
    let o: Vec<(String, String)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let p = Preset::load(preset, &o).unwrap();
    App::new(
        DisplayOptions::default(),
        p,
        Preset::all_embedded().unwrap(),
    )
}

fn render(app: &App, w: u16, h: u16) -> Terminal<TestBackend> {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| draw(f, app)).unwrap();
    t
}

fn screen(t: &Terminal<TestBackend>) -> String {
    t.backend().to_string()
}

fn press(app: &mut App, c: char) {
    app.handle_key(&KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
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
    for k in [
        "friction element",
        "m3",
        "k3",
        "ft1",
        "ft2",
        "y3",
        "a3",
        "before",
    ] {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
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
    assert!(
        s.contains("ratio = ━1 ━0.9 ━0.8 ━0.7 ━0.6 ━━0.5"),
        "legend names the six ratios:\n{s}"
    );
    assert!(s.contains("fig06 run 6/6") && s.contains("finished"), "{s}");
    insta::assert_snapshot!(s);
}

#[test]
fn finished_preset_family_80x24() {
    let s = screen(&render(&fig06_finished(), 80, 24));
    assert!(s.contains("ratio = ━1 ━0.9 ━0.8 ━0.7 ━0.6 ━━0.5"), "{s}");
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
            text: "-0.3".into()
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
    // Without colour, kept curves are drawn with their digit, and the legend names it.
    let s = screen(&t);
    // In one line ("1:model = direct") or in a box ("1: model = direct").
    let named = |digit: &str, label: &str| {
        s.contains(&format!("{digit}:{label}")) || s.contains(&format!("{digit}: {label}"))
    };
    assert!(named("1", "model = direct") && named("2", "before"), "{s}");
    // The steady-state curves: '+' stable, 'x' unstable, both named in the legend.
    assert!(named("+", "steady (HB)") && named("x", "unstable"), "{s}");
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
