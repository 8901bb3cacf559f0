//! The read-out table under the response chart, which is also its legend: one row per curve
//! with its swatch and label, its values at the cursor's frequency, and its peak (value and
//! frequency) per response, updated as the curve grows.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::tui::axis::value_text;
use crate::tui::panels::text::whole_items;
use crate::tui::theme::Theme;

/// One curve's row.
#[derive(Debug, Clone)]
pub struct ReadoutRow {
    /// How the curve is drawn (coloured line, digit, marker).
    pub swatch: Vec<Span<'static>>,
    /// What tells it apart ("1", "before", "steady (HB)").
    pub label: String,
    /// A shorter label for narrow tables ("HB"), when the label is not a list of values.
    pub short: Option<String>,
    /// Each response at the cursor [display unit], `None` where the curve does not reach it.
    pub at_cursor: Vec<Option<f64>>,
    /// Each response's peak: (f [Hz], value [display unit]).
    pub peaks: Vec<Option<(f64, f64)>>,
    /// The row of the curve growing now (bold).
    pub current: bool,
}

/// The table: column names, unit, whether the cursor is shown, and the rows (oldest first).
pub struct Readout<'a> {
    /// Response names (a1, a2, …).
    pub names: &'a [&'a str],
    /// Display unit of the values (mm, µm).
    pub unit: &'a str,
    /// Heading of the label column ("ratio", "curve").
    pub label_heading: &'a str,
    /// Whether the cursor values are shown.
    pub cursor: bool,
    /// The rows.
    pub rows: &'a [ReadoutRow],
    /// Styles.
    pub theme: &'a Theme,
}

impl Readout<'_> {
    /// Rows the table takes for `n` curves: a heading and one row each.
    pub fn height(n: usize) -> u16 {
        n as u16 + 1
    }

    fn lines(&self, width: usize, height: usize) -> Vec<Line<'static>> {
        let theme = self.theme;
        let sw = self
            .rows
            .iter()
            .map(|r| r.swatch.iter().map(Span::width).sum::<usize>())
            .max()
            .unwrap_or(0);
        let n = self.names.len();
        // Fixed columns: values 5 wide, frequencies 6 ("112.54").
        let fixed = if self.cursor { 6 * n } else { 0 } + 3 + n * 13;
        let longest = |short: bool| {
            self.rows
                .iter()
                .map(|r| match (&r.short, short) {
                    (Some(s), true) => s.chars().count(),
                    _ => r.label.chars().count(),
                })
                .chain([self.label_heading.chars().count()])
                .max()
                .unwrap_or(4)
        };
        let room_w = width.saturating_sub(fixed + sw + 1);
        let longest_short = longest(true);
        let mut label_w = longest(false).min(room_w.max(longest_short.min(8)).max(3));
        // Labels that do not fit drop their keys ("before element, sign, 0.9"), which the
        // heading names once ("model, law, ratio").
        let full = self.rows.iter().any(|r| r.label.chars().count() > label_w);
        let compact = full
            .then(|| {
                let keys = self
                    .rows
                    .iter()
                    .map(|r| keys_of(&r.label))
                    .max_by_key(Vec::len)
                    .unwrap_or_default();
                (!keys.is_empty()).then(|| keys.join(", "))
            })
            .flatten();
        let label_of = |r: &ReadoutRow| -> String {
            match &compact {
                Some(_) => values_only(&r.label),
                None => r.label.clone(),
            }
        };
        let label_heading = compact.clone().unwrap_or(self.label_heading.to_string());
        if compact.is_some() {
            let longest = self
                .rows
                .iter()
                .map(|r| label_of(r).chars().count())
                .max()
                .unwrap_or(4);
            label_w = longest.min(room_w.max(longest_short.min(8)).max(3));
        }
        // The newest rows when they do not all fit; the heading counts the rest.
        let room = height.saturating_sub(1).max(1);
        let skip = self.rows.len().saturating_sub(room);
        let col = label_w + sw + 1;
        let heading = match skip {
            0 => fit(&label_heading, col),
            n if label_heading.chars().count() + 5 <= col => {
                format!("{label_heading} (+{n})")
            }
            // The keys matter more than the count of rows above.
            _ if compact.is_some() => fit(&label_heading, col),
            n => format!("+{n} more"),
        };
        let mut head = format!("{heading:<col$} ");
        if self.cursor {
            for name in self.names {
                head.push_str(&format!("{name:>5} "));
            }
        }
        head.push_str("│ ");
        for name in self.names {
            head.push_str(&format!("{:<12} ", format!("{name} peak at")));
        }
        // The unit when it fits (the chart's title names it too).
        let unit = format!("[{}, Hz]", self.unit);
        if head.chars().count() + unit.chars().count() <= width {
            head.push_str(&unit);
        }
        let head = if theme.unicode {
            head
        } else {
            head.replace('│', "|")
        };
        let mut lines = vec![Line::styled(head, theme.dim())];
        for r in self.rows.iter().skip(skip) {
            let mut spans = r.swatch.clone();
            let pad = sw - spans.iter().map(Span::width).sum::<usize>();
            let label = match &r.short {
                Some(short) if r.label.chars().count() > label_w => short.clone(),
                _ => fit(&label_of(r), label_w),
            };
            let style = if r.current {
                Style::new().add_modifier(Modifier::BOLD)
            } else {
                Style::new()
            };
            spans.push(Span::styled(
                format!("{} {label:<label_w$} ", " ".repeat(pad)),
                style,
            ));
            let mut rest = String::new();
            if self.cursor {
                for v in &r.at_cursor {
                    rest.push_str(&format!("{:>5} ", v.map_or("-".into(), value_text)));
                }
            }
            rest.push_str(if theme.unicode { "│ " } else { "| " });
            for p in &r.peaks {
                match p {
                    Some((f, v)) => rest.push_str(&format!("{:>5} {f:<6.2} ", value_text(*v))),
                    None => rest.push_str(&format!("{:>5} {:<6} ", "-", "")),
                }
            }
            spans.push(Span::styled(rest, style));
            lines.push(Line::from(spans));
        }
        lines
    }
}

/// `s` in at most `w` characters, cut at a ", " between items (never inside a value) and
/// marked with "…" when shortened.
pub fn fit(s: &str, w: usize) -> String {
    if s.chars().count() <= w {
        return s.to_string();
    }
    whole_items(s, ", ", w, "…").unwrap_or_else(|| {
        // One item that does not fit: keep its value, drop the key.
        let v = s.split(", ").next().unwrap_or(s);
        let v = v.split_once(" = ").map_or(v, |x| x.1);
        if v.chars().count() < w {
            format!("{v}…")
        } else {
            "…".into()
        }
    })
}

/// The keys a label names, in order ("before model = element, law = sign" → model, law).
fn keys_of(label: &str) -> Vec<String> {
    label
        .split(", ")
        .filter_map(|item| item.split_once(" = "))
        .map(|(k, _)| k.rsplit(' ').next().unwrap_or(k).to_string())
        .collect()
}

/// A label without its keys, any word before the first kept ("before model = element, law =
/// sign" → "before element, sign").
fn values_only(label: &str) -> String {
    label
        .split(", ")
        .map(|item| match item.split_once(" = ") {
            Some((k, v)) => match k.rsplit_once(' ') {
                Some((prefix, _)) => format!("{prefix} {v}"),
                None => v.to_string(),
            },
            None => item.to_string(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl Widget for Readout<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let lines = self.lines(area.width as usize, area.height as usize);
        Paragraph::new(lines).render(area, buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_cut_between_values_only() {
        assert_eq!(fit("ratio = 0.5", 20), "ratio = 0.5");
        assert_eq!(fit("ratio = 0.5, ft = 0.4", 14), "ratio = 0.5…");
        assert_eq!(fit("ratio = 0.75", 6), "0.75…");
    }

    #[test]
    fn a_label_too_long_drops_its_keys_for_the_heading() {
        let l = "before model = element, law = sign, ratio = 0.9";
        assert_eq!(keys_of(l), ["model", "law", "ratio"]);
        assert_eq!(values_only(l), "before element, sign, 0.9");
        assert_eq!(values_only("steady (HB)"), "steady (HB)");
        assert!(keys_of("kept 1").is_empty());
    }
}
