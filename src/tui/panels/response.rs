//! The response chart: amplitudes against frequency of the current curve (with its live
//! point), the kept curves and the ghost, the steady-state (HB) curves under them, and a legend
//! naming what differs between them.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use crate::model::Params;
use crate::model::params::Model;
use crate::tui::app::App;
use crate::tui::curves::{Curve, curve_labels};
use crate::tui::theme::{KEPT, RESPONSE, STEADY, Theme, UNSTABLE, coloured_names};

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
        let has_ghost = app.ghost.is_some();
        let n_old = curves.len() - 1;
        // The steady-state curves drawn: every curve's but the ghost's.
        let steady: Vec<&Curve> = if app.show_steady {
            curves
                .iter()
                .enumerate()
                .filter(|(k, _)| !(has_ghost && *k + 1 == n_old))
                .map(|(_, c)| *c)
                .filter(|c| !c.steady.is_empty())
                .collect()
        } else {
            Vec::new()
        };
        let a_max = curves
            .iter()
            .flat_map(|c| c.series_mm[..bodies_of(c)].iter().flatten().map(|p| p.1))
            .chain(
                steady
                    .iter()
                    .flat_map(|c| (0..bodies_of(c)).filter_map(|i| c.steady_peak(i).map(|p| p.1))),
            )
            .fold(0.0, f64::max);
        let a_max = if a_max > 0.0 { a_max * 1.1 } else { 1.0 };
        let kept_marker = theme.marker(app.display.marker, true);
        // (label, colour) of each curve for the legend, current last.
        let mut legend: Vec<LegendEntry> = Vec::new();
        let mut datasets = Vec::new();
        // Steady-state curves first, so the sweeps run over them: stable stretches grey,
        // unstable ones red; without colour (or outside UTF-8) '+' and 'x', named in the legend.
        let stretches: Vec<(bool, Vec<(f64, f64)>)> = steady
            .iter()
            .flat_map(|c| (0..bodies_of(c)).flat_map(|i| c.steady_stretches(i)))
            .collect();
        let steady_mark = |stable: bool| {
            (!theme.color || !theme.unicode).then_some(if stable { '+' } else { 'x' })
        };
        for (stable, r) in &stretches {
            let colour = if *stable { STEADY } else { UNSTABLE };
            let marker = match steady_mark(*stable) {
                Some(ch) => Marker::Custom(ch),
                None => theme.marker(app.display.marker, false),
            };
            datasets.push(
                Dataset::default()
                    .marker(marker)
                    .graph_type(GraphType::Line)
                    .style(theme.fg(colour))
                    .data(r),
            );
        }
        let mut steady_legend: Vec<LegendEntry> = Vec::new();
        if !steady.is_empty() {
            steady_legend.push(("steady (HB)".into(), vec![STEADY], steady_mark(true)));
            if stretches.iter().any(|(s, _)| !s) {
                steady_legend.push(("unstable".into(), vec![UNSTABLE], steady_mark(false)));
            }
        }
        for (k, c) in curves[..n_old].iter().enumerate() {
            let ghost = has_ghost && k == n_old - 1;
            let colour = if ghost {
                Color::DarkGray
            } else {
                KEPT[k % KEPT.len()]
            };
            let b = bodies_of(c);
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
        } else if !steady_legend.is_empty() {
            legend.push(("sweep".into(), RESPONSE[..bodies].to_vec(), None));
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
        // Short steady labels when the long ones do not fit in the border.
        let width = area.width.saturating_sub(4) as usize;
        let short_steady: Vec<LegendEntry> = steady_legend
            .iter()
            .map(|(l, c, m)| {
                let l = if l.starts_with("steady") {
                    "HB"
                } else {
                    "unst."
                };
                (l.to_string(), c.clone(), *m)
            })
            .collect();
        let overlay = if legend.is_empty() {
            None
        } else if let Some(line) = legend_line(&legend, &steady_legend, theme, width)
            .or_else(|| legend_line(&legend, &short_steady, theme, width))
        {
            block = block.title_bottom(line);
            None
        } else {
            legend.extend(steady_legend);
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

/// Bodies drawn of a curve: a1, a2 (and a3 for the friction element).
fn bodies_of(c: &Curve) -> usize {
    if c.params.model == Model::Element {
        3
    } else {
        2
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
