//! The help overlay: the key table in as many columns as the screen needs.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

use crate::tui::keys::KEY_TABLE;
use crate::tui::theme::Theme;

/// Every row of [`KEY_TABLE`], centred over the screen.
pub struct HelpOverlay<'a> {
    theme: &'a Theme,
}

impl<'a> HelpOverlay<'a> {
    /// The help overlay.
    pub fn new(theme: &'a Theme) -> Self {
        Self { theme }
    }
}

impl Widget for HelpOverlay<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let key_w = KEY_TABLE.iter().map(|b| b.label.len()).max().unwrap_or(8) + 1;
        let entry_w = key_w + KEY_TABLE.iter().map(|b| b.help.len()).max().unwrap_or(20) + 2;
        let rows_avail = (area.height as usize).saturating_sub(4).max(3);
        let columns =
            KEY_TABLE
                .len()
                .div_ceil(rows_avail)
                .max(if area.width as usize >= 2 * entry_w + 2 {
                    2
                } else {
                    1
                });
        let rows = KEY_TABLE.len().div_ceil(columns);
        let w = ((entry_w * columns + 2) as u16).min(area.width);
        let h = (rows + 2) as u16;
        let popup = area.centered(Constraint::Length(w), Constraint::Length(h));
        let mut lines = vec![Line::default(); rows];
        for (i, b) in KEY_TABLE.iter().enumerate() {
            let line = &mut lines[i / columns];
            line.spans
                .push(Span::styled(format!("{:<key_w$}", b.label), theme.key()));
            line.spans
                .push(Span::raw(format!("{:<w$}", b.help, w = entry_w - key_w)));
        }
        Clear.render(popup, buf);
        Paragraph::new(lines)
            .block(
                theme
                    .block(" keys (? or Esc closes) ")
                    .title_bottom(" typing: Enter accepts, Esc cancels "),
            )
            .render(popup, buf);
    }
}
