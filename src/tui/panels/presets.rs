//! The preset picker: the embedded presets, the highlighted one's description under them.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Style;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};

use crate::tui::app::App;
use crate::tui::theme::Theme;

use super::text::wrap;

/// The list of `app`'s presets with row `selected` highlighted, centred over the screen.
pub struct PresetPicker<'a> {
    app: &'a App,
    theme: &'a Theme,
    selected: usize,
}

impl<'a> PresetPicker<'a> {
    /// The picker with row `selected` highlighted.
    pub fn new(app: &'a App, theme: &'a Theme, selected: usize) -> Self {
        Self {
            app,
            theme,
            selected,
        }
    }
}

impl Widget for PresetPicker<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Self {
            app,
            theme,
            selected,
        } = self;
        let w = area.width.saturating_sub(8).min(90);
        let inner_w = w.saturating_sub(2) as usize;
        let desc = app
            .presets
            .get(selected)
            .map(|p| wrap(&p.description, inner_w))
            .unwrap_or_default();
        let h = (app.presets.len() + desc.len() + 3) as u16;
        let popup = area.centered(
            Constraint::Length(w),
            Constraint::Length(h.min(area.height)),
        );
        let mut lines: Vec<Line> = app
            .presets
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let style = if i == selected {
                    theme.selected()
                } else {
                    Style::new()
                };
                // A title too long for the box ends in an ellipsis, never mid-word unmarked.
                let full = format!(" {:<6} {}", p.name, p.title);
                let text: String = if full.chars().count() > inner_w {
                    let mut t: String = full.chars().take(inner_w.saturating_sub(1)).collect();
                    t.push(if theme.unicode { '…' } else { '~' });
                    t
                } else {
                    full
                };
                Line::styled(format!("{text:<inner_w$}"), style)
            })
            .collect();
        lines.push(Line::default());
        lines.extend(desc.into_iter().map(|d| Line::styled(d, theme.dim())));
        Clear.render(popup, buf);
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(theme.block(" presets: Enter plays the family, Esc closes "))
            .render(popup, buf);
    }
}
