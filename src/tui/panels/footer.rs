//! The footer: the latest message, then as many of the mode's keys as fit.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::tui::app::{App, InputMode};
use crate::tui::keys::KEY_TABLE;
use crate::tui::theme::Theme;

/// Footer: the message, then as many useful keys as fit.
pub struct Footer<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> Footer<'a> {
    /// The footer of `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }

    fn line(&self, width: u16) -> Line<'static> {
        let (app, theme) = (self.app, self.theme);
        let pairs: Vec<(&str, &str)> = match app.mode {
            InputMode::Input { .. } => vec![
                ("Enter", "accept"),
                ("Esc", "cancel"),
                ("Backspace", "delete"),
            ],
            InputMode::Presets { .. } => {
                vec![("Up/Down", "choose"), ("Enter", "play"), ("Esc", "cancel")]
            }
            InputMode::Normal if app.show_help => vec![("?/Esc", "close help")],
            InputMode::Normal => {
                let arrows = if theme.unicode {
                    [("↑↓", "select"), ("←→", "change")]
                } else {
                    [("Up/Dn", "select"), ("Lt/Rt", "change")]
                };
                arrows
                    .into_iter()
                    .chain(KEY_TABLE.iter().filter_map(|b| {
                        b.footer
                            .map(|short| (b.label.split('/').next().unwrap_or(b.label), short))
                    }))
                    .collect()
            }
        };
        let mut spans = Vec::new();
        let mut used = 0;
        if let Some(msg) = &app.message {
            used += msg.chars().count() + 2;
            spans.push(Span::styled(
                format!("{msg}  "),
                theme.fg(Color::LightGreen),
            ));
        }
        for (key, help) in pairs {
            let w = key.chars().count() + help.len() + 3;
            if used + w > width as usize {
                break;
            }
            spans.push(Span::styled(key.to_string(), theme.key()));
            spans.push(Span::raw(format!(" {help}  ")));
            used += w;
        }
        Line::from(spans)
    }
}

impl Widget for Footer<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Paragraph::new(self.line(area.width)).render(area, buf);
    }
}
