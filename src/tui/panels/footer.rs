//! The footer: the latest message, then as many of the mode's keys as fit; the keys that
//! matter most (help and quit, or cancel in a dialog) always show at its right end.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::tui::app::{App, InputMode};
use crate::tui::keys::{Action, KEY_TABLE};
use crate::tui::theme::Theme;

/// A key and what it does, as the footer writes it.
type Hint = (&'static str, &'static str);

/// The keys the footer names after the arrows and the cursor, most used first (their text is
/// the key table's).
const FOOTER_ORDER: &[Action] = &[
    Action::ZoomIn,
    Action::ToggleLogAxis,
    Action::CycleResponses,
    Action::TogglePause,
    Action::RealTime,
    Action::KeepCurve,
    Action::ExportCsv,
    Action::OpenPresets,
    Action::StartInput,
    Action::SwitchModel,
    Action::CycleLaw,
    Action::ToggleSteady,
    Action::CycleSignals,
    Action::Slower,
    Action::Faster,
];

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

    /// (optional keys in order of use, keys that always show).
    fn keys(&self) -> (Vec<Hint>, Vec<Hint>) {
        let (app, theme) = (self.app, self.theme);
        if app.confirm_quit {
            return (vec![], vec![("q/y", "quit"), ("other key", "stay")]);
        }
        match app.mode {
            InputMode::Input { selected, .. } => (
                if selected {
                    vec![("type", "replaces"), ("Backspace", "clears")]
                } else {
                    vec![("Backspace", "delete")]
                },
                vec![("Enter", "accept"), ("Esc", "cancel")],
            ),
            InputMode::Presets { .. } => (
                vec![("Up/Down", "choose")],
                vec![("Enter", "play"), ("Esc", "cancel")],
            ),
            InputMode::Normal if app.show_help => (vec![], vec![("?/Esc", "close help")]),
            // A view without the response chart has none of its keys (zoom, log …): its own only.
            InputMode::Normal if !app.screen.has_response_chart() => (
                app.screen.hints(theme.unicode),
                vec![("?", "help"), ("q", "quit")],
            ),
            InputMode::Normal => {
                let optional = app
                    .screen
                    .hints(theme.unicode)
                    .into_iter()
                    .chain(FOOTER_ORDER.iter().filter_map(|a| {
                        let b = KEY_TABLE.iter().find(|b| b.action == *a)?;
                        let short = b.footer?;
                        Some((b.label.split('/').next().unwrap_or(b.label), short))
                    }))
                    .collect();
                (optional, vec![("?", "help"), ("q", "quit")])
            }
        }
    }

    fn line(&self, width: u16) -> Line<'static> {
        let (app, theme) = (self.app, self.theme);
        let (optional, always) = self.keys();
        let w = |(k, h): &(&str, &str)| k.chars().count() + h.chars().count() + 3;
        let always_w: usize = always.iter().map(w).sum();
        let width = width as usize;
        let mut spans = Vec::new();
        let mut used = 0;
        if let Some(msg) = &app.message {
            // The message, shortened (with "…") if it would push out the keys that matter.
            let room = width.saturating_sub(always_w + 2);
            let text: String = if msg.chars().count() > room {
                msg.chars()
                    .take(room.saturating_sub(1))
                    .chain(['…'])
                    .collect()
            } else {
                msg.clone()
            };
            used += text.chars().count() + 2;
            spans.push(Span::styled(
                format!("{text}  "),
                theme.fg(Color::LightGreen),
            ));
        }
        let key_span = |(k, h): (&str, &str)| {
            [
                Span::styled(k.to_string(), theme.key()),
                Span::raw(format!(" {h}  ")),
            ]
        };
        for pair in optional {
            if used + w(&pair) + always_w > width {
                break;
            }
            spans.extend(key_span(pair));
            used += w(&pair);
        }
        for pair in always {
            spans.extend(key_span(pair));
        }
        Line::from(spans)
    }
}

impl Widget for Footer<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Paragraph::new(self.line(area.width)).render(area, buf);
    }
}
