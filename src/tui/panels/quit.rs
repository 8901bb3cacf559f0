//! The quit question: asked once when quitting would lose kept curves.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph, Widget};

use crate::tui::app::App;
use crate::tui::theme::Theme;

/// "Quit and lose N kept curves?", centred over the screen.
pub struct QuitQuestion<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> QuitQuestion<'a> {
    /// The question for `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

impl Widget for QuitQuestion<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let n = self.app.kept.len();
        let lines = vec![
            Line::from(format!(
                "Quit and lose {n} kept curve{}?",
                if n == 1 { "" } else { "s" }
            )),
            Line::from("(stay, then e exports them to CSV)"),
            Line::default(),
            Line::styled("q or y: quit   any other key: stay", self.theme.key()),
        ];
        let w = 40.min(area.width);
        let popup = area.centered(Constraint::Length(w), Constraint::Length(6));
        Clear.render(popup, buf);
        Paragraph::new(lines)
            .centered()
            .block(self.theme.block(" quit? "))
            .render(popup, buf);
    }
}
