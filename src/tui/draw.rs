//! Rendering: [`draw`] is a pure function of [`App`]. It lays out the panels (each a widget
//! that only reads the state, in `tui/panels/`) and renders them.

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};

use super::app::{App, InputMode};
use super::panels::{
    DamperPanel, Footer, HelpOverlay, HistoryChart, MistuningPanel, ParamPanel, PresetPicker,
    QuitQuestion, ResponseChart, StatusBar, TooSmall, WheelPanel, ZzenfPanel,
};
use super::screen::Screen;
use super::theme::Theme;

/// Smallest terminal the layout supports.
pub const MIN_WIDTH: u16 = 60;
/// Smallest terminal height the layout supports.
pub const MIN_HEIGHT: u16 = 20;

/// Draws the whole UI for `app` into `frame`.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    let theme = Theme::new(&app.display);
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let too_small = TooSmall {
            min_width: MIN_WIDTH,
            min_height: MIN_HEIGHT,
        };
        frame.render_widget(too_small, area);
    } else {
        let status = StatusBar::new(app, &theme);
        let Areas {
            status: status_area,
            panel,
            history: history_area,
            response: response_area,
            footer: footer_area,
        } = areas(area, &app.screen);
        frame.render_widget(status, status_area);
        frame.render_widget(ParamPanel::new(app, &theme), panel);
        match &app.screen {
            Screen::Damper => {
                let whole = history_area.union(response_area);
                frame.render_widget(DamperPanel::new(app, &theme), whole);
            }
            Screen::Mistuning(_) => {
                // The study takes both charts' place.
                let whole = history_area.union(response_area);
                frame.render_widget(MistuningPanel::new(app, &theme), whole);
            }
            Screen::Wheel(_) if app.zzenf.is_some() => {
                frame.render_widget(ZzenfPanel::new(app, &theme), history_area);
                frame.render_widget(ResponseChart::new(app, &theme), response_area);
            }
            Screen::Wheel(_) => {
                frame.render_widget(WheelPanel::new(app, &theme), history_area);
                frame.render_widget(ResponseChart::new(app, &theme), response_area);
            }
            Screen::Couple(history) => {
                frame.render_widget(HistoryChart::new(app, history, &theme), history_area);
                frame.render_widget(ResponseChart::new(app, &theme), response_area);
            }
        }
        frame.render_widget(Footer::new(app, &theme), footer_area);
        if app.show_help {
            frame.render_widget(HelpOverlay::new(&theme), area);
        }
        if let InputMode::Presets { selected } = app.mode {
            frame.render_widget(PresetPicker::new(app, &theme, selected), area);
        }
        if app.confirm_quit {
            frame.render_widget(QuitQuestion::new(app, &theme), area);
        }
    }
    if !theme.unicode {
        asciify(frame.buffer_mut());
    }
}

/// Where the panels go on a screen of at least the minimum size.
struct Areas {
    status: Rect,
    panel: Rect,
    history: Rect,
    response: Rect,
    footer: Rect,
}

/// The upper chart is the time history, or a ring's wheel (which needs more rows on a small
/// screen: a wave and bars).
fn areas(area: Rect, screen: &Screen) -> Areas {
    let [status, body, footer] = Layout::vertical([
        Constraint::Length(StatusBar::height(area.width)),
        Constraint::Fill(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let panel_width = if area.width >= 110 { 34 } else { 28 };
    let [panel, right] =
        Layout::horizontal([Constraint::Length(panel_width), Constraint::Fill(1)]).areas(body);
    let [history, response] = Layout::vertical([
        Constraint::Percentage(match (screen, area.height) {
            (Screen::Couple(_), ..30) => 36,
            (_, ..30) => 48,
            _ => 42,
        }),
        Constraint::Fill(1),
    ])
    .areas(right);
    Areas {
        status,
        panel,
        history,
        response,
        footer,
    }
}

/// The excitation frequency [Hz] under the screen cell (`column`, `row`) of the response
/// chart, as [`draw`] lays it out on `screen`; `None` off the chart's curves or with an overlay
/// open.
pub fn frequency_at(app: &App, screen: Rect, column: u16, row: u16) -> Option<f64> {
    if screen.width < MIN_WIDTH
        || screen.height < MIN_HEIGHT
        || app.show_help
        || app.confirm_quit
        || !app.screen.has_response_chart()
        || !matches!(app.mode, InputMode::Normal)
    {
        return None;
    }
    let theme = Theme::new(&app.display);
    let graph = ResponseChart::new(app, &theme).graph(areas(screen, &app.screen).response)?;
    let inside = row >= graph.area.y && row < graph.area.bottom();
    inside.then(|| graph.x_at(column)).flatten()
}

/// Replaces what widgets draw on their own (chart axes) with ASCII, for non-UTF-8 locales.
fn asciify(buf: &mut Buffer) {
    for cell in buf.content.iter_mut() {
        let ascii = match cell.symbol() {
            s if s.is_ascii() => continue,
            "│" | "┃" | "║" => "|",
            "─" | "━" | "═" => "-",
            _ => "+",
        };
        cell.set_symbol(ascii);
    }
}
