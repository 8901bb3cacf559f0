//! The response chart's legend: one line in the bottom border when it fits, else a box over the
//! plot.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

use crate::tui::theme::Theme;

/// One legend entry: label, the colours of its curve's responses, and the digit that marks the
/// curve when there is no colour.
pub type LegendEntry = (String, Vec<Color>, Option<char>);

/// The swatch of a legend entry: a line in each colour, or the curve's digit without colour.
fn swatch(theme: &Theme, colours: &[Color], mark: Option<char>) -> Vec<Span<'static>> {
    match mark {
        Some(ch) => vec![Span::raw(format!("{ch}:"))],
        None => colours
            .iter()
            .map(|c| Span::styled(theme.line_glyph(), theme.fg(*c)))
            .collect(),
    }
}

/// The legend as one line for the chart's bottom border, if it fits in `width`: the curves'
/// entries, then `extra` ones (the steady-state curve's). Curve labels that all name the same
/// single key are written once: "ratio = ━1 ━0.9 ━━0.5".
pub fn legend_line(
    legend: &[LegendEntry],
    extra: &[LegendEntry],
    theme: &Theme,
    width: usize,
) -> Option<Line<'static>> {
    let single_key = legend.first().and_then(|(l, _, _)| {
        let (k, _) = l.split_once(" = ")?;
        legend
            .iter()
            .all(|(l, _, _)| {
                l.split_once(" = ")
                    .is_some_and(|(k2, v)| k2 == k && !v.contains(", "))
            })
            .then(|| k.to_string())
    });
    let mut spans = vec![Span::raw(" ")];
    if let Some(k) = &single_key {
        spans.push(Span::raw(format!("{k} = ")));
    }
    for (label, colours, mark) in legend {
        spans.extend(swatch(theme, colours, *mark));
        let text = match &single_key {
            Some(_) => label.split_once(" = ").map_or(label.as_str(), |x| x.1),
            None => label.as_str(),
        };
        spans.push(Span::raw(format!("{text} ")));
    }
    for (label, colours, mark) in extra {
        spans.extend(swatch(theme, colours, *mark));
        spans.push(Span::raw(format!("{label} ")));
    }
    let line = Line::from(spans);
    (line.width() <= width).then_some(line)
}

/// The legend as a box in an upper corner of the chart area, newest entries last ("+N more"
/// when they do not all fit).
pub struct LegendBox<'a> {
    legend: &'a [LegendEntry],
    theme: &'a Theme,
    left: bool,
}

impl<'a> LegendBox<'a> {
    /// A box listing `legend`, in the upper left corner of the plot if `left`, else the right.
    pub fn new(legend: &'a [LegendEntry], theme: &'a Theme, left: bool) -> Self {
        Self {
            legend,
            theme,
            left,
        }
    }
}

impl Widget for LegendBox<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Self {
            legend,
            theme,
            left,
        } = self;
        let max_w = (area.width as usize / 2).max(10);
        let rows = (area.height as usize).saturating_sub(6).max(1);
        let mut lines: Vec<Line> = Vec::new();
        let skip = legend.len().saturating_sub(rows);
        if skip > 0 {
            lines.push(Line::styled(format!("+{skip} more"), theme.dim()));
        }
        for (label, colours, mark) in legend.iter().skip(skip + usize::from(skip > 0)) {
            let mut spans = swatch(theme, colours, *mark);
            let room = max_w.saturating_sub(spans.len() + 3);
            let text: String = if label.chars().count() > room {
                label
                    .chars()
                    .take(room.saturating_sub(1))
                    .chain(['~'])
                    .collect()
            } else {
                label.clone()
            };
            spans.push(Span::raw(format!(" {text}")));
            lines.push(Line::from(spans));
        }
        let w = lines.iter().map(Line::width).max().unwrap_or(0) as u16 + 2;
        let h = lines.len() as u16 + 2;
        // Inside the plot, right of the y labels, on the side asked for.
        let x = if left {
            area.x + 8
        } else {
            (area.x + area.width).saturating_sub(w + 1)
        };
        let rect = Rect::new(x, area.y + 1, w, h).intersection(area);
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .block(theme.block(""))
            .render(rect, buf);
    }
}
