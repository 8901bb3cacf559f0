//! The wheel of a ring (`model = ring`), in place of the couple's time history: above, the
//! travelling wave — every blade's displacement at the instant of the worker's latest frame,
//! unrolled along the blade index, inside the ± envelope of each blade's amplitude in the
//! latest period; below, one bar per blade (when N exceeds the columns, each column shows
//! the largest of the neighbouring blades it holds, and the caption says how many): the
//! amplitude in the latest period, and above it, lighter, the largest so far.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Dataset, GraphType, Paragraph, Widget};

use crate::model::topology;
use crate::tui::app::App;
use crate::tui::axis::{label, nice_step, rounded_top, ticks_within, value_text};
use crate::tui::protocol::RingFrame;
use crate::tui::ring::{Wave, blades_per_column, nodal_diameter};
use crate::tui::theme::{RESPONSE, STEADY, Theme};

use super::plot::{AxisSpec, Graph, Plot};

/// Colour of the bars' current period and of the wave now.
const NOW: Color = RESPONSE[0];
/// Colour of the peak so far and of the envelope.
const PEAK: Color = Color::DarkGray;
/// Colour of the mark of a gap whose 2-D contact opened.
const OPEN: Color = Color::LightRed;

/// The mark of a gap whose 2-D contact opened (under the bars, and in their key).
fn open_mark(theme: &Theme) -> Span<'static> {
    Span::styled(if theme.unicode { "◦" } else { "o" }, theme.fg(OPEN))
}

/// The wheel panel of `app`.
pub struct WheelPanel<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> WheelPanel<'a> {
    /// The wheel of `app`'s ring.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

/// How a bar's column is filled, bottom up: `now` eighths of a cell in the current period's
/// colour, then the peak so far up to `peak` eighths (never below `now`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BarLevels {
    /// Eighths of a cell of the latest period's amplitude.
    pub now: u16,
    /// Eighths of a cell of the largest amplitude so far (≥ `now`).
    pub peak: u16,
}

/// The levels of a bar of amplitudes `now` and `peak` on a scale of `top` over `rows` cells.
pub fn bar_levels(now: f64, peak: f64, top: f64, rows: u16) -> BarLevels {
    let full = f64::from(rows) * 8.0;
    let level = |v: f64| {
        if top > 0.0 {
            ((v / top).clamp(0.0, 1.0) * full).round() as u16
        } else {
            0
        }
    };
    let now = level(now);
    BarLevels {
        now,
        peak: level(peak).max(now),
    }
}

const EIGHTHS: [&str; 9] = [" ", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"];

/// The glyph and colour of the cell `row` (0 = bottom) of a bar, or `None` when empty. The
/// peak above the current period is drawn in its own glyph without colour or UTF-8, so it
/// shows then too.
fn bar_cell(b: BarLevels, row: u16, theme: &Theme) -> Option<(&'static str, Style)> {
    let base = row * 8;
    let in_cell = |level: u16| level.saturating_sub(base).min(8) as usize;
    let now = in_cell(b.now);
    if now > 0 {
        let glyph = match (theme.unicode, now) {
            (true, k) => EIGHTHS[k],
            (false, k) if k >= 4 => "#",
            (false, _) if row == 0 => "_",
            (false, _) => return None,
        };
        return Some((glyph, theme.fg(NOW)));
    }
    let peak = in_cell(b.peak);
    if peak == 0 {
        return None;
    }
    let glyph = match (theme.unicode, theme.color) {
        (true, true) => EIGHTHS[peak],
        (true, false) if peak >= 4 => "░",
        (false, _) if peak >= 4 => ":",
        _ => return None,
    };
    Some((glyph, theme.fg(PEAK)))
}

impl Widget for WheelPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let p = &app.params;
        let n = p.ring_blades() as usize;
        let (nd, wave) = nodal_diameter(p.engine_order(), p.ring_blades());
        let how = match wave {
            Wave::Forward => "forward",
            Wave::Backward => "backward",
            Wave::Standing => "standing",
        };
        let Some(frame) = app.screen.wheel().filter(|f| f.peak_m.len() == n) else {
            let block = theme.block(format!(" wheel of {n} blades "));
            let inner = block.inner(area);
            block.render(area, buf);
            Paragraph::new(Line::styled(
                "waiting for the first excitation period ...",
                theme.dim(),
            ))
            .render(inner, buf);
            return;
        };
        // One unit for both charts: µm when everything is below half a millimetre.
        let largest = frame
            .peak_m
            .iter()
            .chain(&frame.y_m)
            .map(|v| v.abs())
            .fold(0.0, f64::max);
        let (unit, scale) = if largest > 0.0 && largest < 0.5e-3 {
            (if theme.unicode { "µm" } else { "um" }, 1e6)
        } else {
            ("mm", 1e3)
        };
        let pm = if theme.unicode { "±a" } else { "+-a" };
        let title = |head: &str, tail: &str| {
            Line::from(vec![
                Span::raw(format!(" {head}")),
                Span::styled("y now", theme.fg(NOW)),
                Span::raw(" in "),
                Span::styled(pm, theme.fg(STEADY)),
                Span::raw(format!("{tail} [{unit}] ")),
            ])
        };
        let right = if topology::is_wheel(p) {
            Line::styled(format!(" {nd} ND {how} "), theme.dim()).right_aligned()
        } else {
            Line::default()
        };
        let room = (area.width as usize).saturating_sub(right.width() + 3);
        let title = [
            title("wheel: ", " of the last period, blade by blade"),
            title("wheel: ", " of the period"),
            title("", ""),
        ]
        .into_iter()
        .find(|l| l.width() <= room)
        .unwrap_or_default();
        let mut block = theme.block(title).title(right);
        let inner = block.inner(area);
        if inner.height < 6 || inner.width < 20 {
            block.render(area, buf);
            return;
        }
        // The wave gets at least three rows of curve (and its axis), the bars the rest.
        let wave_h = if inner.height <= 10 {
            (inner.height - 3).max(4)
        } else {
            inner.height.div_ceil(2)
        };
        let [wave_area, bars_area] =
            Layout::vertical([Constraint::Length(wave_h), Constraint::Fill(1)]).areas(inner);
        let graph = draw_wave(frame, n, scale, wave_area, app, theme, buf);
        // The bars take the wave's columns, so blade j sits under the wave's blade j.
        let (left, width) = graph
            .map_or((bars_area.x + 5, bars_area.width.saturating_sub(5)), |g| {
                (g.area.x, g.area.width)
            });
        let per = blades_per_column(n, width as usize);
        if let Some(key) = bars_key(frame, per, unit, scale, theme, inner.width as usize) {
            block = block.title_bottom(key);
        }
        block.render(area, buf);
        draw_bars(frame, scale, bars_area, left, width, theme, buf);
    }
}

/// The wave: y_j now and ±a_j of the latest period against the blade index; returns where it
/// put the blades.
fn draw_wave(
    frame: &RingFrame,
    n: usize,
    scale: f64,
    area: Rect,
    app: &App,
    theme: &Theme,
    buf: &mut Buffer,
) -> Option<Graph> {
    let blade = |j: usize| (j + 1) as f64;
    let now: Vec<(f64, f64)> = frame
        .y_m
        .iter()
        .enumerate()
        .map(|(j, y)| (blade(j), y * scale))
        .collect();
    let upper: Vec<(f64, f64)> = frame
        .period_m
        .iter()
        .enumerate()
        .map(|(j, a)| (blade(j), a * scale))
        .collect();
    let lower: Vec<(f64, f64)> = upper.iter().map(|(x, a)| (*x, -a)).collect();
    let m = now
        .iter()
        .chain(&upper)
        .map(|p| p.1.abs())
        .fold(0.0, f64::max);
    let rows = area.height.saturating_sub(2).max(1) as usize;
    let (top, step) = rounded_top(m * 1.05, (rows / 2).clamp(1, 2));
    let y_ticks = ticks_within(-top, top, step)
        .into_iter()
        .map(|v| (v, label(v, step)))
        .collect::<Vec<_>>();
    let label_w = y_ticks
        .iter()
        .map(|t| t.1.chars().count())
        .max()
        .unwrap_or(1);
    let graph_w = (area.width as usize).saturating_sub(label_w + 2).max(1);
    let x_step = nice_step((n - 1).max(1) as f64, (graph_w / 6).clamp(1, 8)).max(1.0);
    let mut x_ticks: Vec<(f64, String)> = vec![(1.0, "1".into())];
    x_ticks.extend(
        ticks_within(x_step, n as f64, x_step)
            .into_iter()
            .filter(|v| *v > 1.5)
            .map(|v| (v, label(v, x_step.max(1.0)))),
    );
    let marker = theme.marker(app.display.marker, false);
    // Without colour the envelope needs a marker of its own to stand apart from the wave.
    let envelope = match (theme.color, theme.unicode) {
        (true, _) => marker,
        (false, true) => Marker::Custom('·'),
        (false, false) => Marker::Custom('~'),
    };
    let datasets = [(&upper, STEADY), (&lower, STEADY), (&now, NOW)]
        .into_iter()
        .map(|(data, colour)| {
            Dataset::default()
                .marker(if colour == NOW { marker } else { envelope })
                .graph_type(GraphType::Line)
                .style(theme.fg(colour))
                .data(data)
        })
        .collect();
    Plot {
        datasets,
        x: AxisSpec {
            // Blade j in the middle of its slot [j − ½, j + ½], as the bars below place it.
            bounds: (0.5, n as f64 + 0.5),
            ticks: x_ticks,
            title: "blade".into(),
        },
        y: AxisSpec {
            bounds: (-top, top),
            ticks: y_ticks,
            title: String::new(),
        },
        cursor: None,
        theme,
    }
    .render(area, buf)
}

/// The bars' key in the bottom border: the colours of the period and the peak, the binning,
/// and the largest blade; the longest form that fits `width`.
fn bars_key(
    frame: &RingFrame,
    per: usize,
    unit: &str,
    scale: f64,
    theme: &Theme,
    width: usize,
) -> Option<Line<'static>> {
    let (swatch_now, swatch_peak) = match (theme.unicode, theme.color) {
        (true, true) => ("██", "██"),
        (true, false) => ("██", "░░"),
        (false, _) => ("##", "::"),
    };
    let top = |v: &[f64]| {
        v.iter().enumerate().fold(
            (0, 0.0),
            |(j, a), (i, &x)| if x > a { (i, x) } else { (j, a) },
        )
    };
    let (jn, an) = top(&frame.period_m);
    let (jp, ap) = top(&frame.peak_m);
    let dot = if theme.unicode { " · " } else { "; " };
    let bins = match per {
        1 => String::new(),
        k => format!("{dot}up to {k} blades a column, max shown"),
    };
    let bins_short = match per {
        1 => String::new(),
        k => format!(
            "{dot}max of {}{k}/col",
            if theme.unicode { "≤" } else { "<=" }
        ),
    };
    let max = format!(
        "{dot}max {} at blade {} (peak {} at {})",
        value_text(an * scale),
        jn + 1,
        value_text(ap * scale),
        jp + 1
    );
    let max_short = format!("{dot}max {} at {}", value_text(an * scale), jn + 1);
    let opens = frame.open.iter().any(|&o| o > 0.0);
    let make = |period: &str, peak: &str, bins: &str, max: &str| {
        let mut spans = vec![
            Span::raw(format!(" bars a [{unit}]: ")),
            Span::styled(swatch_now, theme.fg(NOW)),
            Span::raw(format!(" {period} ")),
            Span::styled(swatch_peak, theme.fg(PEAK)),
            Span::raw(format!(" {peak}{bins}{max} ")),
        ];
        if opens {
            spans.push(open_mark(theme));
            spans.push(Span::raw(" gap opened "));
        }
        Line::from(spans)
    };
    [
        make("this period", "peak so far", &bins, &max),
        make("this period", "peak so far", &bins, &max_short),
        make("this period", "peak so far", &bins, ""),
        make("period", "peak", &bins_short, &max_short),
        make("period", "peak", &bins_short, ""),
    ]
    .into_iter()
    .find(|l| l.width() <= width)
}

/// The blades a screen column of the bars shows, 0-based: of `blades` blades over `width`
/// columns, blade j takes the columns whose middle falls in its slot [j, j + 1)·width/N (the
/// wave puts blade j + 1 in the middle of that slot); with more blades than columns a column
/// holds every blade whose slot starts in it (at least one). Also whether the column is a
/// gap between bars: the last of a slot of at least 2.5 columns; with slots of 1.5 to 2.5
/// columns every column but the one in the slot's middle.
pub fn column_blades(c: usize, blades: usize, width: usize) -> (std::ops::Range<usize>, bool) {
    let (n, w) = (blades.max(1), width.max(1));
    if n <= w {
        let j = ((2 * c + 1) * n / (2 * w)).min(n - 1);
        let next = ((2 * c + 3) * n / (2 * w)).min(n);
        let slot = w as f64 / n as f64;
        let gap = if slot >= 2.5 {
            next != j && c + 1 < w
        } else if slot >= 1.5 {
            // Bars one column wide, in the middle of their slots, so most have a gap.
            c != (2 * j + 1) * w / (2 * n)
        } else {
            false
        };
        (j..j + 1, gap)
    } else {
        let a = (c * n).div_ceil(w);
        let b = ((c + 1) * n).div_ceil(w).max(a + 1).min(n);
        (a.min(n - 1)..b, false)
    }
}

/// The bars' scale for amplitudes up to `want`, with its label in at most `room` - 1 columns
/// (one is left before the axis): the round top (2.5), or where its label is too long for
/// the room the wave's labels left, the whole number above (3).
fn bar_top(want: f64, room: usize) -> (f64, String) {
    let (top, _) = rounded_top(want, 1);
    let text = label(top, nice_step(top, 1));
    if text.chars().count() < room {
        return (top, text);
    }
    let whole = want.ceil().max(1.0);
    (whole, format!("{whole:.0}"))
}

/// The bars in `width` columns from `left` (the wave's graph): per column its blade's (or
/// its blades' largest) amplitude in the latest period and the peak so far above it.
/// Also the mistuning view's worst wheel (its amplitudes as both the period and the peak).
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_bars(
    frame: &RingFrame,
    scale: f64,
    area: Rect,
    left: u16,
    width: u16,
    theme: &Theme,
    buf: &mut Buffer,
) {
    if area.height == 0 || width == 0 {
        return;
    }
    let n = frame.peak_m.len();
    let largest = frame.peak_m.iter().copied().fold(0.0, f64::max) * scale;
    // The scale: its top and 0 left of the axis line, inside the columns there are.
    let axis_x = left.saturating_sub(1).max(area.x);
    let room = usize::from(axis_x - area.x);
    let (top, top_label) = bar_top(largest * 1.05, room);
    for y in area.top()..area.bottom() {
        buf[(axis_x, y)]
            .set_symbol(if theme.unicode { "│" } else { "|" })
            .set_style(theme.dim());
    }
    let len = top_label.chars().count();
    let lx = axis_x - (len + 1).min(room) as u16;
    buf.set_string(lx, area.top(), &top_label, theme.dim());
    if area.height >= 2 {
        buf.set_string(
            axis_x.saturating_sub(2),
            area.bottom() - 1,
            "0",
            theme.dim(),
        );
    }
    let most = |v: &[f64]| v.iter().copied().fold(0.0, f64::max) * scale;
    for c in 0..width as usize {
        let (js, gap) = column_blades(c, n, width as usize);
        if gap {
            // A gap whose contact opened in the last period: its mark at the foot.
            let opened = js.end.checked_sub(1).and_then(|j| frame.open.get(j));
            if opened.is_some_and(|&o| o > 0.0) {
                let mark = open_mark(theme);
                buf[(left + c as u16, area.bottom() - 1)]
                    .set_symbol(&mark.content)
                    .set_style(mark.style);
            }
            continue;
        }
        let levels = bar_levels(
            most(&frame.period_m[js.clone()]),
            most(&frame.peak_m[js]),
            top,
            area.height,
        );
        let x = left + c as u16;
        for row in 0..area.height {
            if let Some((glyph, style)) = bar_cell(levels, row, theme) {
                buf[(x, area.bottom() - 1 - row)]
                    .set_symbol(glyph)
                    .set_style(style);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::display::DisplayOptions;

    #[test]
    fn the_bars_top_label_keeps_inside_the_room_the_wave_left() {
        // Room for "2.5" and a space: the round top.
        assert_eq!(bar_top(2.3, 4), (2.5, "2.5".into()));
        // Two columns (the wave's "-2"): the whole number above, in one.
        assert_eq!(bar_top(2.3, 2), (3.0, "3".into()));
        assert_eq!(bar_top(0.31, 2), (1.0, "1".into()));
        // Whole tops stay as they are.
        assert_eq!(bar_top(4.6, 2), (5.0, "5".into()));
    }

    /// Bottom-up: how high the current period's colour reaches and how high anything reaches.
    fn heights(b: BarLevels, rows: u16, theme: &Theme) -> (u16, u16) {
        let (mut now, mut any) = (0, 0);
        for row in 0..rows {
            match bar_cell(b, row, theme) {
                Some((_, s)) if s.fg == Some(NOW) => (now, any) = (row + 1, row + 1),
                Some(_) => any = row + 1,
                None => {}
            }
        }
        (now, any)
    }

    #[test]
    fn columns_show_every_blade_once_in_order() {
        for (n, w) in [(24, 78), (24, 44), (120, 78), (120, 44), (7, 7), (1000, 50)] {
            let mut seen = Vec::new();
            for c in 0..w {
                let (js, gap) = column_blades(c, n, w);
                if !gap {
                    seen.extend(js);
                }
            }
            seen.dedup();
            assert_eq!(
                seen,
                (0..n).collect::<Vec<_>>(),
                "{n} blades in {w} columns"
            );
        }
        // 24 blades in 78 columns: bars of two or three columns and a gap after each.
        let gaps = (0..78).filter(|&c| column_blades(c, 24, 78).1).count();
        assert_eq!(gaps, 23);
        // 120 in 78: one or two blades a column, never more than blades_per_column says.
        assert!((0..78).all(|c| column_blades(c, 120, 78).0.len() <= 2));
    }

    #[test]
    fn a_bar_shows_its_peak_above_the_period() {
        let theme = Theme::new(&DisplayOptions::default());
        let b = bar_levels(1.0, 3.0, 4.0, 4);
        assert_eq!(b, BarLevels { now: 8, peak: 24 });
        assert_eq!(heights(b, 4, &theme), (1, 3));
        // A peak below the period (which the worker never sends) still shows the period.
        let b = bar_levels(2.0, 1.0, 4.0, 4);
        assert_eq!(b.peak, b.now);
        assert_eq!(heights(b, 4, &theme), (2, 2));
        // Eighths: 1.3 of 4 over 2 rows is 5 eighths, in the bottom cell.
        let b = bar_levels(1.3, 1.3, 4.0, 2);
        assert_eq!(bar_cell(b, 0, &theme).unwrap().0, "▅");
        assert_eq!(bar_cell(b, 1, &theme), None);
    }
}
