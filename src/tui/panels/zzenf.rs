//! The interference diagram of a tuned wheel (ZZENF), in place of the wheel panel (`i`): the
//! natural frequencies against the nodal diameter, contacts free and stuck (each family's
//! modes of one order joined across the diameters), the engine order's diameter (aliased,
//! ±eo mod N) as a vertical line, the swept band as two horizontal lines and the frequency the
//! run is at as a point on the engine order's line. The modes are the engine's
//! [`report::interference`](crate::report::interference), computed when the view opens or the
//! parameters change.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Dataset, GraphType, Paragraph, Widget};

use crate::report::interference::{Family, Mode, aliased_nd};
use crate::tui::app::App;
use crate::tui::axis::{label, nice_step, ticks_within};
use crate::tui::theme::{RESPONSE, STEADY, Theme};

use super::plot::{AxisSpec, Plot};

/// Colours of the free and the stuck family.
const FREE: Color = RESPONSE[0];
const STUCK: Color = RESPONSE[1];
/// Colour of the band's lines.
const BAND: Color = Color::DarkGray;

/// The ZZENF panel of `app` (drawn where `app.zzenf` holds the modes).
pub struct ZzenfPanel<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> ZzenfPanel<'a> {
    /// The panel of `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

/// The points of one family's modes of order `index`, by diameter.
fn family_line(modes: &[Mode], family: Family, index: usize) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = modes
        .iter()
        .filter(|m| m.family == family && m.index == index)
        .map(|m| (m.nd as f64, m.f_hz))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

impl Widget for ZzenfPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let p = &app.params;
        let n = p.ring_blades() as usize;
        let nd_eo = aliased_nd(p.engine_order(), n);
        let title = format!(" ZZENF: natural frequency per nodal diameter, EO {} ", p.eo);
        let block = theme.block(title.clone());
        let modes = match &app.zzenf {
            Some(Ok(m)) if !m.is_empty() => m,
            other => {
                let why = match other {
                    Some(Err(e)) => e.clone(),
                    _ => "no modes".into(),
                };
                let inner = block.inner(area);
                block.render(area, buf);
                Paragraph::new(Line::styled(why, theme.error())).render(inner, buf);
                return;
            }
        };
        let (f_lo, f_hi) = {
            let (a, b) = p.frequency_range_hz();
            (a.min(b), a.max(b))
        };
        let (y_min, y_max) = modes
            .iter()
            .map(|m| m.f_hz)
            .chain([f_lo, f_hi])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
                (a.min(f), b.max(f))
            });
        let pad = 0.05 * (y_max - y_min).max(1e-6 * y_max.abs().max(1.0));
        let (y0, y1) = (y_min - pad, y_max + pad);
        let half = (n / 2) as f64;
        let (x0, x1) = (-0.5, half + 0.5);
        // The lines first, the modes' points over them.
        let band = [vec![(x0, f_lo), (x1, f_lo)], vec![(x0, f_hi), (x1, f_hi)]];
        let eo_line = vec![(nd_eo as f64, y0), (nd_eo as f64, y1)];
        let orders = modes.iter().map(|m| m.index).max().unwrap_or(0);
        let lines: Vec<(Vec<(f64, f64)>, Color)> = Family::BOTH
            .iter()
            .flat_map(|&fam| {
                let colour = if fam == Family::Free { FREE } else { STUCK };
                (0..=orders).map(move |i| (family_line(modes, fam, i), colour))
            })
            .collect();
        let free_pts: Vec<(f64, f64)> = modes
            .iter()
            .filter(|m| m.family == Family::Free)
            .map(|m| (m.nd as f64, m.f_hz))
            .collect();
        let stuck_pts: Vec<(f64, f64)> = modes
            .iter()
            .filter(|m| m.family == Family::Stuck)
            .map(|m| (m.nd as f64, m.f_hz))
            .collect();
        let now = vec![(nd_eo as f64, app.frequency_hz)];
        let line_marker = theme.marker(app.display.marker, false);
        let (free_glyph, stuck_glyph, now_glyph) = if theme.unicode {
            ('●', '◆', '◀')
        } else {
            ('o', 'x', '<')
        };
        let mut datasets: Vec<Dataset> = Vec::new();
        for b in &band {
            datasets.push(
                Dataset::default()
                    .marker(line_marker)
                    .graph_type(GraphType::Line)
                    .style(theme.fg(BAND))
                    .data(b),
            );
        }
        datasets.push(
            Dataset::default()
                .marker(line_marker)
                .graph_type(GraphType::Line)
                .style(theme.fg(STEADY))
                .data(&eo_line),
        );
        for (pts, colour) in &lines {
            datasets.push(
                Dataset::default()
                    .marker(line_marker)
                    .graph_type(GraphType::Line)
                    .style(theme.fg(*colour))
                    .data(pts),
            );
        }
        for (pts, glyph, colour) in [
            (&free_pts, free_glyph, FREE),
            (&stuck_pts, stuck_glyph, STUCK),
            (&now, now_glyph, STEADY),
        ] {
            datasets.push(
                Dataset::default()
                    .marker(Marker::Custom(glyph))
                    .graph_type(GraphType::Scatter)
                    .style(theme.fg(colour))
                    .data(pts),
            );
        }
        let inner = block.inner(area);
        let rows = inner.height.saturating_sub(2).max(1) as usize;
        let y_step = nice_step(y1 - y0, (rows / 2).clamp(1, 6));
        let y_ticks: Vec<(f64, String)> = ticks_within(y0, y1, y_step)
            .into_iter()
            .map(|v| (v, label(v, y_step)))
            .collect();
        let cols = inner.width.saturating_sub(8) as usize;
        let x_step = nice_step(half.max(1.0), (cols / 6).clamp(1, 12)).max(1.0);
        let x_ticks: Vec<(f64, String)> = ticks_within(0.0, half, x_step)
            .into_iter()
            .map(|v| (v, label(v, 1.0)))
            .collect();
        // The key: the glyphs, the engine order's diameter and the band's modes there; shorter
        // forms where the border has less room.
        let at_eo: Vec<&Mode> = modes
            .iter()
            .filter(|m| m.nd == nd_eo && m.f_hz >= f_lo && m.f_hz <= f_hi)
            .collect();
        let named: Vec<String> = at_eo
            .iter()
            .map(|m| format!("{} {:.2} Hz", m.family.name(), m.f_hz))
            .collect();
        let bare: Vec<String> = at_eo.iter().map(|m| format!("{:.2}", m.f_hz)).collect();
        let eo = format!("EO {} -> ND {nd_eo}", p.eo);
        let glyphs = || {
            vec![
                Span::styled(format!(" {free_glyph} free "), theme.fg(FREE)),
                Span::styled(format!("{stuck_glyph} stuck "), theme.fg(STUCK)),
            ]
        };
        let band = |long: bool| {
            let text = match (at_eo.is_empty(), long) {
                (true, _) => "| no mode of it in the band ".to_string(),
                (false, true) => format!("| in the band: {} ", named.join(", ")),
                (false, false) => format!("| band: {} Hz ", bare.join(", ")),
            };
            Span::styled(text, theme.dim())
        };
        let keys = [
            [
                glyphs(),
                vec![
                    Span::styled(format!("| {eo} "), theme.fg(STEADY)),
                    band(true),
                ],
            ]
            .concat(),
            [
                glyphs(),
                vec![
                    Span::styled(format!("| {eo} "), theme.fg(STEADY)),
                    band(false),
                ],
            ]
            .concat(),
            vec![
                Span::styled(format!(" {eo} "), theme.fg(STEADY)),
                band(false),
            ],
            vec![Span::styled(format!(" {eo} "), theme.fg(STEADY))],
        ];
        let room = (area.width as usize).saturating_sub(2);
        let block = match keys.into_iter().map(Line::from).find(|k| k.width() <= room) {
            Some(key) => block.title_bottom(key),
            None => block,
        };
        block.render(area, buf);
        Plot {
            datasets,
            x: AxisSpec {
                bounds: (x0, x1),
                ticks: x_ticks,
                title: "ND".into(),
            },
            y: AxisSpec {
                bounds: (y0, y1),
                ticks: y_ticks,
                title: String::new(),
            },
            cursor: None,
            theme,
        }
        .render(inner, buf);
    }
}
