//! The explorer's frame tests' shared set-up: an app on a preset, a rendered frame, a key.
#![allow(dead_code)] // each test file uses its own share of these

use blade_couple::preset::Preset;
use blade_couple::tui::app::App;
use blade_couple::tui::display::DisplayOptions;
use blade_couple::tui::draw::draw;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// The explorer on `preset` with `overrides`, every embedded preset in its list.
pub fn app(preset: &str, overrides: &[(&str, &str)]) -> App {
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

/// `app` drawn on a w×h test terminal.
pub fn render(app: &App, w: u16, h: u16) -> Terminal<TestBackend> {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| draw(f, app)).unwrap();
    t
}

/// `app` drawn on a w×h test terminal, as text.
pub fn frame(app: &App, w: u16, h: u16) -> String {
    render(app, w, h).backend().to_string()
}

/// Presses the character key `c`.
pub fn press(app: &mut App, c: char) {
    app.handle_key(&KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
}
