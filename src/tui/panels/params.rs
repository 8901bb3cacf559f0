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
        let (key_w, unit_w) = (9, 7);
        let value_w = w.saturating_sub(key_w + unit_w + 2).max(4);
        let specs = app.visible();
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
            if let (true, InputMode::Input { text }) = (i == selected, &app.mode) {
                let cursor = if theme.unicode { "▏" } else { "_" };
                rows.push(Line::from(vec![
                    Span::styled(format!("{:<key_w$}", s.key), theme.selected()),
                    Span::raw(" "),
                    Span::styled(
                        format!("{text}{cursor}"),
                        Style::new().add_modifier(Modifier::UNDERLINED),
                    ),
                    Span::styled(format!(" {}", s.unit), theme.dim()),
                ]));
            } else {
                let text = match s.kind {
                    Kind::Choice(_) => format!(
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
        // The last two lines describe the selected parameter.
        let spec = specs[selected];
        let mut help = wrap(spec.help, w);
        help.truncate(2);
        let visible = (inner.height as usize).saturating_sub(help.len() + 1);
        let offset = if sel_last + 1 > visible {
            (sel_last + 1 - visible).min(sel_first)
        } else {
            0
        };
        let mut lines: Vec<Line> = rows.into_iter().skip(offset).take(visible).collect();
        while lines.len() < visible {
            lines.push(Line::default());
        }
        lines.push(Line::default());
        lines.extend(help.into_iter().map(|h| Line::styled(h, theme.dim())));
        Paragraph::new(lines).render(inner, buf);
    }
}
