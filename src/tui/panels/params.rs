//! The parameter panel: one row per visible key, the selected one highlighted (or being
//! typed, with its rejection under it), and the selected key's help at the bottom.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::model::params::Kind;
use crate::tui::app::{App, InputMode};
use crate::tui::stepping::format_number;
use crate::tui::theme::Theme;

use super::text::wrap;

/// The parameter panel of `app`, scrolled so the selected row shows.
pub struct ParamPanel<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> ParamPanel<'a> {
    /// The panel of `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

impl Widget for ParamPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let block = theme.block(" parameters ");
        let inner = block.inner(area);
        block.render(area, buf);
        let w = inner.width as usize;
        let specs = app.visible();
        // The key column fits the longest key shown (a beam blade's `beam_thickness`), as far
        // as the values keep room for eight characters.
        let unit_w = 7;
        let longest = specs.iter().map(|s| s.key.len()).max().unwrap_or(0);
        let key_w = longest.clamp(9, w.saturating_sub(unit_w + 10).max(9));
        let value_w = w.saturating_sub(key_w + unit_w + 2).max(4);
        let selected = app.selected.min(specs.len() - 1);
        let mut rows: Vec<Line> = Vec::new();
        let (mut sel_first, mut sel_last) = (0, 0);
        for (i, s) in specs.iter().enumerate() {
            let value = app.params.get(s.key).unwrap_or_else(|| "-".into());
            let shown = value
                .parse::<f64>()
                .ok()
                .filter(|_| matches!(s.kind, Kind::Real { .. }))
                .map_or(value.clone(), format_number);
            if i == selected {
                sel_first = rows.len();
            }
            if let (true, InputMode::Input { text, selected }) = (i == selected, &app.mode) {
                let cursor = if theme.unicode { "▏" } else { "_" };
                // The current value, selected (reversed) until a key replaces or keeps it.
                let text_style = if *selected {
                    Style::new().add_modifier(Modifier::REVERSED | Modifier::UNDERLINED)
                } else {
                    Style::new().add_modifier(Modifier::UNDERLINED)
                };
                rows.push(Line::from(vec![
                    Span::styled(format!("{:<key_w$}", s.key), theme.selected()),
                    Span::raw(" "),
                    Span::styled(text.clone(), text_style),
                    Span::styled(cursor, Style::new().add_modifier(Modifier::UNDERLINED)),
                    Span::styled(format!(" {}", s.unit), theme.dim()),
                ]));
            } else {
                let text = match s.kind {
                    Kind::Choice(_) | Kind::File => format!(
                        "{:<key_w$} {:<vw$}",
                        s.key,
                        shown,
                        vw = value_w + unit_w + 1
                    ),
                    _ => format!("{:<key_w$} {shown:>value_w$} {:<unit_w$}", s.key, s.unit),
                };
                let style = if i == selected {
                    theme.selected()
                } else {
                    Style::new()
                };
                rows.push(Line::styled(text, style));
            }
            if i == selected {
                if let Some(e) = &app.param_error {
                    for l in wrap(e, w.saturating_sub(1)) {
                        rows.push(Line::styled(format!(" {l}"), theme.error()));
                    }
                }
                sel_last = rows.len() - 1;
            }
        }
        // The last lines describe the selected parameter, wrapped whole (up to a third of
        // the panel; beyond that cut with an ellipsis).
        let spec = specs[selected];
        let mut help = wrap(spec.help, w);
        let max_help = (inner.height as usize / 3).max(2);
        if help.len() > max_help {
            help.truncate(max_help);
            if let Some(last) = help.last_mut() {
                let keep: String = last.chars().take(w.saturating_sub(1)).collect();
                *last = format!("{keep}…");
            }
        }
        let visible = (inner.height as usize).saturating_sub(help.len() + 1);
        let offset = if sel_last + 1 > visible {
            (sel_last + 1 - visible).min(sel_first)
        } else {
            0
        };
        let total = rows.len();
        let mut lines: Vec<Line> = rows.into_iter().skip(offset).take(visible).collect();
        let below = total.saturating_sub(offset + lines.len());
        while lines.len() < visible {
            lines.push(Line::default());
        }
        // The line between the list and the help says how many rows are out of sight.
        let (up, down) = if theme.unicode {
            ("▲", "▼")
        } else {
            ("^", "v")
        };
        let more = match (offset, below) {
            (0, 0) => String::new(),
            (0, b) => format!("{down} {b} more"),
            (a, 0) => format!("{up} {a} more"),
            (a, b) => format!("{up} {a} {down} {b} more"),
        };
        lines.push(Line::styled(format!("{more:>w$}"), theme.dim()));
        lines.extend(help.into_iter().map(|h| Line::styled(h, theme.dim())));
        Paragraph::new(lines).render(inner, buf);
    }
}
