//! The damper view's panel: the tuned peak (largest blade amplitude over the band) against the
//! slip force Ft as the worker continues it, the lowest value so far marked, the cursor's value
//! read out below (its peak, frequency and stability), and what is done.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Dataset, GraphType, Paragraph, Widget};

use crate::tui::app::App;
use crate::tui::axis::{label, nice_step, rounded_top, ticks_within};
use crate::tui::theme::{RESPONSE, STEADY, Theme};

use super::plot::{AxisSpec, Plot};

/// Colour of the peak curve.
const PEAK: Color = RESPONSE[0];
/// Colour of unstable peaks.
const UNSTABLE: Color = Color::Red;

/// The damper panel of `app`.
pub struct DamperPanel<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> DamperPanel<'a> {
    /// The panel of `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

/// A peak's stability in a word.
fn verdict(stable: Option<bool>, neutral: bool) -> &'static str {
    match (stable, neutral) {
        (Some(true), true) => "stable (contacts stuck)",
        (Some(true), false) => "stable",
        (Some(false), _) => "UNSTABLE",
        (None, _) => "not judged",
    }
}

impl Widget for DamperPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let d = &app.damper;
        let n = d.values.len();
        let title = [
            format!(
                " damper curve: the resonance peak [mm] against Ft, {}/{n} values ",
                d.done()
            ),
            format!(" damper: peak [mm] vs Ft, {}/{n} ", d.done()),
        ]
        .into_iter()
        .find(|t| t.chars().count() + 2 <= area.width as usize)
        .unwrap_or_default();
        let block = theme.block(title);
        let inner = block.inner(area);
        block.render(area, buf);
        if let Some(e) = &d.error {
            Paragraph::new(Line::styled(e.clone(), theme.error())).render(inner, buf);
            return;
        }
        if n == 0 || inner.height < 6 {
            return;
        }
        let [chart_area, readout_area] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(2)]).areas(inner);
        let mm = 1e3;
        let pts: Vec<(f64, f64)> = (d.values.iter().zip(&d.peaks))
            .filter_map(|(&v, p)| p.as_ref()?.as_ref().ok().map(|p| (v, p.peak_m * mm)))
            .collect();
        let unstable: Vec<(f64, f64)> = (d.values.iter().zip(&d.peaks))
            .filter_map(|(&v, p)| {
                let p = p.as_ref()?.as_ref().ok()?;
                (p.verdict.stable == Some(false)).then_some((v, p.peak_m * mm))
            })
            .collect();
        let lowest: Vec<(f64, f64)> = d
            .lowest()
            .map(|(i, p)| vec![(d.values[i], p.peak_m * mm)])
            .unwrap_or_default();
        let (x0, x1) = (d.values[0], d.values[n - 1]);
        let top = pts.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-6);
        let rows = chart_area.height.saturating_sub(2).max(1) as usize;
        let (y1, y_step) = rounded_top(top * 1.05, (rows / 2).clamp(1, 6));
        let y_ticks: Vec<(f64, String)> = ticks_within(0.0, y1, y_step)
            .into_iter()
            .map(|v| (v, label(v, y_step)))
            .collect();
        let cols = chart_area.width.saturating_sub(8) as usize;
        let x_step = nice_step((x1 - x0).max(1e-9), (cols / 8).clamp(1, 10));
        let x_ticks: Vec<(f64, String)> = ticks_within(x0, x1, x_step)
            .into_iter()
            .map(|v| (v, label(v, x_step)))
            .collect();
        let (dot, cross, ring) = if theme.unicode {
            ('•', '✕', '◉')
        } else {
            ('*', 'x', 'O')
        };
        let line_marker = theme.marker(app.display.marker, false);
        let datasets = vec![
            Dataset::default()
                .marker(line_marker)
                .graph_type(GraphType::Line)
                .style(theme.fg(PEAK))
                .data(&pts),
            Dataset::default()
                .marker(Marker::Custom(dot))
                .graph_type(GraphType::Scatter)
                .style(theme.fg(PEAK))
                .data(&pts),
            Dataset::default()
                .marker(Marker::Custom(cross))
                .graph_type(GraphType::Scatter)
                .style(theme.fg(UNSTABLE))
                .data(&unstable),
            Dataset::default()
                .marker(Marker::Custom(ring))
                .graph_type(GraphType::Scatter)
                .style(theme.fg(STEADY))
                .data(&lowest),
        ];
        let cursor = d.values.get(d.cursor).copied();
        Plot {
            datasets,
            x: AxisSpec {
                bounds: (x0, x1),
                ticks: x_ticks,
                title: "Ft [N]".into(),
            },
            y: AxisSpec {
                bounds: (0.0, y1),
                ticks: y_ticks,
                title: String::new(),
            },
            cursor,
            theme,
        }
        .render(chart_area, buf);
        // The read-out: the cursor's value, then the lowest so far.
        let at = |i: usize| -> String {
            let v = d.values[i];
            match d.peaks.get(i).and_then(|p| p.as_ref()) {
                Some(Ok(p)) => format!(
                    "Ft {} N: {:.4} mm, {:.3} Hz, {}",
                    crate::preset::trim_num(v),
                    p.peak_m * mm,
                    p.f_hz,
                    verdict(p.verdict.stable, p.verdict.neutral)
                ),
                Some(Err(e)) => format!("Ft {} N: no peak ({e})", crate::preset::trim_num(v)),
                None => format!("Ft {} N: not yet", crate::preset::trim_num(v)),
            }
        };
        let mut lines = vec![Line::from(vec![
            Span::styled("cursor ", theme.dim()),
            Span::raw(at(d.cursor)),
        ])];
        if let Some((i, p)) = d.lowest() {
            let so_far = if d.done() < n { " so far" } else { "" };
            lines.push(Line::from(vec![
                Span::styled(format!("{ring} lowest{so_far} "), theme.fg(STEADY)),
                Span::raw(format!(
                    "Ft {} N: {:.4} mm, {:.3} Hz",
                    crate::preset::trim_num(d.values[i]),
                    p.peak_m * mm,
                    p.f_hz
                )),
            ]));
        }
        Paragraph::new(lines).render(readout_area, buf);
    }
}
