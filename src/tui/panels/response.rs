//! The response chart: amplitudes against frequency of the current curve (with its live
//! point), the kept curves and the ghost, and a legend naming what differs between them.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use crate::model::Params;
use crate::model::params::Model;
use crate::tui::app::App;
use crate::tui::curves::curve_labels;
use crate::tui::theme::{KEPT, RESPONSE, Theme, coloured_names};

use super::legend::{LegendBox, LegendEntry, legend_line};
use super::text::short;

/// Amplitude response curves of `app`.
pub struct ResponseChart<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> ResponseChart<'a> {
    /// The response chart of `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

impl Widget for ResponseChart<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let element = app.params.model == Model::Element;
        let bodies = if element { 3 } else { 2 };
        let curves = app.curves();
        let params: Vec<&Params> = curves.iter().map(|c| &c.params).collect();
        let labels = curve_labels(&params);
        let (f_lo, f_hi) = freq_bounds(&params);
        let a_max = curves
            .iter()
            .flat_map(|c| {
                let b = if c.params.model == Model::Element {
                    3
                } else {
                    2
                };
                c.series_mm[..b].iter().flatten()
            })
            .map(|p| p.1)
            .fold(0.0, f64::max);
        let a_max = if a_max > 0.0 { a_max * 1.1 } else { 1.0 };
        let kept_marker = theme.marker(app.display.marker, true);
        let has_ghost = app.ghost.is_some();
        // (label, colour) of each curve for the legend, current last.
        let mut legend: Vec<LegendEntry> = Vec::new();
        let mut datasets = Vec::new();
        let n_old = curves.len() - 1;
        for (k, c) in curves[..n_old].iter().enumerate() {
            let ghost = has_ghost && k == n_old - 1;
            let colour = if ghost {
                Color::DarkGray
            } else {
                KEPT[k % KEPT.len()]
            };
            let b = if c.params.model == Model::Element {
                3
            } else {
                2
            };
            // Without colour, each kept curve is drawn with its own digit, named in the legend.
            let mark = (!theme.color).then(|| char::from_digit((k % 9) as u32 + 1, 10).unwrap());
            for r in &c.series_mm[..b] {
                let d = Dataset::default().style(theme.fg(colour)).data(r);
                datasets.push(match mark {
                    Some(ch) => d.marker(Marker::Custom(ch)).graph_type(GraphType::Scatter),
                    None => d.marker(kept_marker).graph_type(GraphType::Line),
                });
            }
            let label = match (&labels[k], ghost) {
                (l, true) if l.is_empty() => "before".to_string(),
                (l, true) => format!("before: {l}"),
                (l, false) if l.is_empty() => format!("kept {}", k + 1),
                (l, false) => l.clone(),
            };
            legend.push((label, vec![colour], mark));
        }
        let marker = theme.marker(app.display.marker, false);
        for (i, r) in app.current.series_mm[..bodies].iter().enumerate() {
            datasets.push(
                Dataset::default()
                    .marker(marker)
                    .graph_type(GraphType::Line)
                    .style(theme.fg(RESPONSE[i]))
                    .data(r),
            );
        }
        let current_points: Vec<[(f64, f64); 1]> = app.current.series_mm[..bodies]
            .iter()
            .filter_map(|r| r.last().map(|p| [*p]))
            .collect();
        for (i, p) in current_points.iter().enumerate() {
            datasets.push(
                Dataset::default()
                    .marker(theme.point_marker())
                    .graph_type(GraphType::Scatter)
                    .style(theme.fg(RESPONSE[i]).add_modifier(Modifier::BOLD))
                    .data(p),
            );
        }
        if n_old > 0 {
            let l = labels[n_old].clone();
            legend.push((
                if l.is_empty() { "now".into() } else { l },
                RESPONSE[..bodies].to_vec(),
                None,
            ));
        }
        let names = ["a1", "a2", "a3"];
        let mut title = vec![Span::raw(" ")];
        title.extend(coloured_names(&names[..bodies], theme));
        title.push(Span::raw("[mm] vs f "));
        if let Some(f) = &app.family {
            let t = format!("- {} ", f.title);
            if title.iter().map(|s| s.width()).sum::<usize>() + t.chars().count() + 4
                <= area.width as usize
            {
                title.push(Span::styled(t, theme.fg(Color::LightBlue)));
            }
        }
        let x_labels = vec![
            Line::from(format!("{f_lo:.2}")),
            Line::from(format!("{:.2}", (f_lo + f_hi) / 2.0)),
            Line::from(format!("{f_hi:.2} Hz")),
        ];
        let y_labels = vec![
            Line::from("0"),
            Line::from(short(a_max / 2.0)),
            Line::from(short(a_max)),
        ];
        let mut block = theme.block(Line::from(title));
        let overlay = if legend.is_empty() {
            None
        } else if let Some(line) =
            legend_line(&legend, theme, area.width.saturating_sub(4) as usize)
        {
            block = block.title_bottom(line);
            None
        } else {
            Some(legend)
        };
        let chart = Chart::new(datasets)
            .block(block)
            .x_axis(
                Axis::default()
                    .bounds([f_lo, f_hi])
                    .labels(x_labels)
                    .style(theme.dim()),
            )
            .y_axis(
                Axis::default()
                    .bounds([0.0, a_max])
                    .labels(y_labels)
                    .style(theme.dim()),
            );
        chart.render(area, buf);
        if let Some(legend) = overlay {
            // Away from the live end of the curve.
            let left = app.frequency_hz > (f_lo + f_hi) / 2.0;
            LegendBox::new(&legend, theme, left).render(area, buf);
        }
    }
}

fn freq_bounds(curves: &[&Params]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in curves {
        let (a, b) = p.frequency_range_hz();
        lo = lo.min(a.min(b));
        hi = hi.max(a.max(b));
    }
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}
