//! The time-history chart: the last periods of displacements, relative velocities or
//! friction forces, triggered on the phase of F1 so the waveform stands still.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Dataset, GraphType, Widget};

use crate::model::topology;
use crate::tui::app::App;
use crate::tui::axis::{label, rounded_top, ticks_within, value_text};
use crate::tui::protocol::SCOPE_PERIODS;
use crate::tui::scope;
use crate::tui::screen::{Signal, TimeHistory};
use crate::tui::theme::{RESPONSE, Theme, coloured_names};
use crate::tui::view::value_at;

use super::plot::{AxisSpec, Plot};

type Series = Vec<(f64, f64)>;

/// A couple's time history over [`SCOPE_PERIODS`] excitation periods.
pub struct HistoryChart<'a> {
    app: &'a App,
    history: &'a TimeHistory,
    theme: &'a Theme,
}

impl<'a> HistoryChart<'a> {
    /// The chart of `history`, the time history of `app`'s couple.
    pub fn new(app: &'a App, history: &'a TimeHistory, theme: &'a Theme) -> Self {
        Self {
            app,
            history,
            theme,
        }
    }
}

impl Widget for HistoryChart<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let n = SCOPE_PERIODS;
        let element = topology::has_element_body(&app.params);
        let bodies = if element { 3 } else { 2 };
        let h = &self.history.samples;
        let (names, unit, series): (Vec<&str>, &str, Vec<Series>) = match self.history.signal {
            Signal::Displacement => (
                ["y1", "y2", "y3"][..bodies].to_vec(),
                "mm",
                (0..bodies)
                    .map(|i| scope::window_points(h, n, |s| s.y_m[i] * 1e3))
                    .collect(),
            ),
            Signal::RelativeVelocity => {
                let names = if element {
                    vec!["v1-v3", "v2-v3"]
                } else {
                    vec!["v1-v2"]
                };
                let k = names.len();
                (
                    names,
                    "mm/s",
                    (0..k)
                        .map(|i| scope::window_points(h, n, |s| s.vrel_m_s[i] * 1e3))
                        .collect(),
                )
            }
            Signal::FrictionForce => {
                let names = if element { vec!["g1", "g2"] } else { vec!["g"] };
                let k = names.len();
                (
                    names,
                    "N",
                    (0..k)
                        .map(|i| scope::window_points(h, n, |s| s.g_n[i]))
                        .collect(),
                )
            }
        };
        let m = series
            .iter()
            .flatten()
            .map(|p| p.1.abs())
            .fold(0.0, f64::max);
        let inner_h = area.height.saturating_sub(5).max(1) as usize;
        let (top, step) = rounded_top(m * 1.05, (inner_h / 2).clamp(1, 3));
        let y_ticks: Vec<(f64, String)> = ticks_within(-top, top, step)
            .into_iter()
            .map(|v| (v, label(v, step)))
            .collect();
        let marker = theme.marker(app.display.marker, false);
        let datasets = series
            .iter()
            .enumerate()
            .map(|(i, data)| {
                Dataset::default()
                    .marker(marker)
                    .graph_type(GraphType::Line)
                    .style(theme.fg(RESPONSE[i]))
                    .data(data)
            })
            .collect();
        let mut title = vec![Span::raw(" ")];
        title.extend(coloured_names(&names, theme));
        title.push(Span::raw(format!(
            "[{unit}], last {n} periods, on F1 phase (t) "
        )));
        let mut block = theme.block(Line::from(title));
        // The cursor's read-out: every trace at its phase.
        let cursor = self.history.cursor;
        if let Some(c) = cursor {
            let values: Vec<String> = names
                .iter()
                .zip(&series)
                .map(|(name, s)| {
                    let v = value_at(s, c).map_or("-".into(), value_text);
                    format!("{name} {v}")
                })
                .collect();
            block = block.title_bottom(Line::styled(
                format!(" at {c:.2} T: {} {unit} ", values.join("  ")),
                theme.fg(Color::White).add_modifier(Modifier::BOLD),
            ));
        }
        let inner = block.inner(area);
        block.render(area, buf);
        let x_ticks = (0..=n).map(|k| (k as f64, k.to_string())).collect();
        Plot {
            datasets,
            x: AxisSpec {
                bounds: (0.0, n as f64),
                ticks: x_ticks,
                title: "phase [T]".into(),
            },
            y: AxisSpec {
                bounds: (-top, top),
                ticks: y_ticks,
                title: String::new(),
            },
            cursor,
            theme,
        }
        .render(inner, buf);
    }
}
