//! The mistuning view of a ring, in place of the wheel and the response chart: the histogram
//! of the amplification factors as the samples come in (AF = 1 and Whitehead's ½(1 + √N)
//! marked), the running summary, and the worst wheel so far blade by blade.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::report::mistuning::whitehead_bound;
use crate::tui::app::App;
use crate::tui::axis::{label, nice_step, rounded_top, ticks_within, value_text};
use crate::tui::mistuning::{Histogram, MistuningState};
use crate::tui::protocol::RingFrame;
use crate::tui::theme::{RESPONSE, Theme};

use super::text::wrap;
use super::wheel::{column_blades, draw_bars};

/// Colour of the histogram's bars.
const BARS: Color = RESPONSE[0];
/// Colour of the tuned level (AF = 1).
const TUNED: Color = Color::LightGreen;
/// Colour of Whitehead's bound.
const WHITEHEAD: Color = Color::LightRed;
/// Most bins of the histogram.
const MAX_BINS: usize = 40;

/// The mistuning view of `app`.
pub struct MistuningPanel<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> MistuningPanel<'a> {
    /// The view of `app`'s study.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }
}

impl Widget for MistuningPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (app, theme) = (self.app, self.theme);
        let st = &app.mistuning;
        let blades = app.params.ring_blades() as usize;
        let summary = summary_lines(st, blades, area.width.saturating_sub(2) as usize, theme);
        // The histogram first: on a short screen the worst wheel shrinks, then goes.
        let rest = area.height.saturating_sub(summary.len() as u16 + 2);
        let worst_h = match rest {
            13.. => (area.height * 35 / 100).max(7).min(rest - 6),
            11..=12 => 5,
            _ => 0,
        };
        let [hist, sum, worst] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(summary.len() as u16 + 2),
            Constraint::Length(worst_h),
        ])
        .areas(area);
        draw_histogram(st, blades, hist, theme, buf);
        let k = format!(" summary {} K = {} (n/N) ", dot(theme), st.samples);
        Paragraph::new(summary)
            .block(theme.block(k))
            .render(sum, buf);
        draw_worst(st, worst, theme, buf);
    }
}

fn dot(theme: &Theme) -> &'static str {
    if theme.unicode { "·" } else { "-" }
}

/// The summary as items flowed into lines of `width`.
fn summary_lines(
    st: &MistuningState,
    blades: usize,
    width: usize,
    theme: &Theme,
) -> Vec<Line<'static>> {
    let mut items: Vec<(String, String)> = Vec::new();
    let failed = st.failed();
    let done = match failed {
        0 => format!("{}/{}", st.delivered(), st.samples),
        f => format!("{}/{} ({f} failed)", st.delivered(), st.samples),
    };
    items.push(("done".into(), done));
    match &st.summary {
        Some(s) => {
            for (k, v) in [
                ("mean", s.mean),
                ("median", s.median),
                ("p95", s.p95),
                ("p99", s.p99),
                ("max", s.max),
            ] {
                items.push((k.into(), format!("{v:.3}")));
            }
            items.push(("AF>1".into(), format!("{:.0}%", 100.0 * s.above_1)));
            items.push((
                "IPR".into(),
                format!("{:.3} (1/N {:.3})", s.ipr_mean, 1.0 / blades.max(1) as f64),
            ));
            // The periodic solutions at the peaks.
            let mut verdicts = Vec::new();
            if s.unstable > 0 {
                verdicts.push(format!("{} unstable", s.unstable));
            }
            if s.undecided > 0 {
                verdicts.push(format!("{} unjudged", s.undecided));
            }
            let stable = if verdicts.is_empty() {
                "all stable".to_string()
            } else {
                verdicts.join(", ")
            };
            items.push(("peaks".into(), stable));
        }
        None => items.push(("AF".into(), "-".into())),
    }
    match &st.tuned {
        Some(Ok(p)) => items.push((
            "tuned".into(),
            format!("{} mm at {:.2} Hz", value_text(p.peak_m * 1e3), p.f_hz),
        )),
        Some(Err(_)) => items.push(("tuned".into(), "failed".into())),
        None => items.push(("tuned".into(), "solving ...".into())),
    }
    let sep = "  ";
    let mut lines: Vec<Line<'static>> = Vec::new();
    let mut spans: Vec<Span<'static>> = Vec::new();
    let mut used = 0;
    for (k, v) in items {
        let w = k.chars().count() + 1 + v.chars().count();
        if used > 0 && used + sep.len() + w > width {
            lines.push(Line::from(std::mem::take(&mut spans)));
            used = 0;
        }
        if used > 0 {
            spans.push(Span::raw(sep));
            used += sep.len();
        }
        spans.push(Span::styled(format!("{k} "), theme.dim()));
        spans.push(Span::raw(v));
        used += w;
    }
    if !spans.is_empty() {
        lines.push(Line::from(spans));
    }
    lines
}

/// The histogram of the AFs in `area`, with its axes and markers.
fn draw_histogram(st: &MistuningState, blades: usize, area: Rect, theme: &Theme, buf: &mut Buffer) {
    let state = if st.error.is_some() || matches!(st.tuned, Some(Err(_))) {
        "failed"
    } else if st.is_complete() {
        "done"
    } else {
        "solving"
    };
    let title = format!(
        " amplification factor AF = peak / tuned peak {} {} of {} wheels ",
        dot(theme),
        st.values().len(),
        st.samples
    );
    let short = format!(" AF {} {}/{} ", dot(theme), st.values().len(), st.samples);
    let title = if title.chars().count() + 12 <= area.width as usize {
        title
    } else {
        short
    };
    let mut block = theme
        .block(title)
        .title(Line::styled(format!(" {state} "), theme.dim()).right_aligned());
    let inner = block.inner(area);
    let problem = st.error.clone().or_else(|| match &st.tuned {
        Some(Err(e)) => Some(format!("the tuned wheel: {e}")),
        _ => None,
    });
    if let Some(e) = problem {
        block.render(area, buf);
        let lines: Vec<Line> = wrap(&e, inner.width as usize)
            .into_iter()
            .map(|l| Line::styled(l, theme.error()))
            .collect();
        Paragraph::new(lines).render(inner, buf);
        return;
    }
    let waiting = st.values().is_empty();
    if inner.height < 4 || inner.width < 20 {
        block.render(area, buf);
        return;
    }
    // Bins for the columns left of a count label of up to three digits.
    let bins = bins_for(inner.width.saturating_sub(5));
    let h = st.histogram(bins, blades);
    // The tallest bar reaches the top: its count is the scale.
    let top_count = h.counts.iter().copied().max().unwrap_or(0).max(1);
    let label_w = top_count.to_string().len() as u16;
    let graph = Rect {
        x: inner.x + label_w + 1,
        y: inner.y,
        width: inner.width.saturating_sub(label_w + 2),
        height: inner.height - 2,
    };
    block = block.title_bottom(legend(&h, blades, theme));
    block.render(area, buf);
    let col = |x: f64| -> u16 {
        let t = ((x - h.lo) / (h.hi - h.lo)).clamp(0.0, 1.0);
        graph.x + (t * f64::from(graph.width.saturating_sub(1))).round() as u16
    };
    // The axes: counts left, AF below.
    let axis_x = graph.x - 1;
    let axis_y = graph.bottom();
    let (vline, hline, corner) = if theme.unicode {
        ("│", "─", "└")
    } else {
        ("|", "-", "+")
    };
    for y in graph.top()..graph.bottom() {
        buf[(axis_x, y)].set_symbol(vline).set_style(theme.dim());
    }
    buf[(axis_x, axis_y)]
        .set_symbol(corner)
        .set_style(theme.dim());
    for x in graph.left()..graph.right() {
        buf[(x, axis_y)].set_symbol(hline).set_style(theme.dim());
    }
    buf.set_string(inner.x, graph.top(), top_count.to_string(), theme.dim());
    buf.set_string(inner.x + label_w - 1, graph.bottom() - 1, "0", theme.dim());
    // The bars: bin b over the columns whose middle falls in it.
    let full = u32::from(graph.height) * 8;
    let gw = usize::from(graph.width);
    let bin = |c: usize| (c * bins / gw).min(bins - 1);
    for c in 0..graph.width {
        let b = bin(usize::from(c));
        // Bins of three columns or more have a gap after them.
        let last_of_bin = usize::from(c) + 1 < gw && bin(usize::from(c) + 1) != b;
        if gw / bins >= 3 && last_of_bin {
            continue;
        }
        let n = h.counts[b];
        let level = if top_count > 0 {
            (n as u32 * full).div_ceil(top_count as u32)
        } else {
            0
        };
        for row in 0..graph.height {
            let k = level.saturating_sub(u32::from(row) * 8).min(8) as usize;
            if k == 0 {
                break;
            }
            let glyph = if theme.unicode {
                ["", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"][k]
            } else if k >= 4 || row == 0 {
                "#"
            } else {
                continue;
            };
            buf[(graph.x + c, graph.bottom() - 1 - row)]
                .set_symbol(glyph)
                .set_style(theme.fg(BARS));
        }
    }
    // The markers: over empty cells, and a tick on the axis.
    let mark = |x: f64, colour: Color, buf: &mut Buffer| {
        let c = col(x);
        for y in graph.top()..graph.bottom() {
            let cell = &mut buf[(c, y)];
            if cell.symbol() == " " {
                cell.set_symbol(if theme.unicode { "┊" } else { ":" })
                    .set_style(theme.fg(colour));
            }
        }
        buf[(c, axis_y)]
            .set_symbol(if theme.unicode { "┴" } else { "+" })
            .set_style(theme.fg(colour));
        c
    };
    let c1 = mark(1.0, TUNED, buf);
    let cw = h.whitehead.map(|w| mark(w, WHITEHEAD, buf));
    // Tick labels: the markers' first, then round values where they do not touch them.
    let labels_y = axis_y + 1;
    let mut taken: Vec<(u16, u16)> = Vec::new();
    let mut put = |x: u16, text: String, style, buf: &mut Buffer| {
        let w = text.chars().count() as u16;
        let start = x
            .saturating_sub(w / 2)
            .max(inner.x)
            .min(inner.right().saturating_sub(w));
        let end = start + w;
        if taken.iter().any(|&(a, b)| start < b + 1 && a < end + 1) {
            return;
        }
        taken.push((start, end));
        buf.set_string(start, labels_y, text, style);
    };
    put(c1, "1".into(), theme.fg(TUNED), buf);
    if let (Some(c), Some(w)) = (cw, h.whitehead) {
        put(c, format!("{w:.2}"), theme.fg(WHITEHEAD), buf);
    }
    let step = nice_step(h.hi - h.lo, (graph.width as usize / 8).clamp(2, 10));
    for v in ticks_within(h.lo, h.hi, step) {
        put(col(v), label(v, step), theme.dim(), buf);
    }
    if waiting {
        let text = match st.tuned {
            None => "solving the tuned wheel ...",
            Some(_) => "solving the first sample ...",
        };
        buf.set_string(graph.x + 2, graph.y, text, theme.dim());
    }
}

/// Bins of a histogram `width` columns wide: two columns a bin, at most [`MAX_BINS`].
fn bins_for(width: u16) -> usize {
    (usize::from(width) / 2).clamp(8, MAX_BINS)
}

/// The markers' key in the histogram's bottom border.
fn legend(h: &Histogram, blades: usize, theme: &Theme) -> Line<'static> {
    let glyph = if theme.unicode { "┊" } else { ":" };
    let wb = whitehead_bound(blades);
    let root = if theme.unicode {
        format!("½(1+√{blades})")
    } else {
        format!("(1+sqrt {blades})/2")
    };
    let whitehead = match h.whitehead {
        Some(_) => format!(" Whitehead {root} "),
        None => format!(
            " Whitehead {root} = {wb:.2} {} ",
            if theme.unicode { "→" } else { "->" }
        ),
    };
    Line::from(vec![
        Span::styled(format!(" {glyph}"), theme.fg(TUNED)),
        Span::raw(" tuned "),
        Span::styled(glyph, theme.fg(WHITEHEAD)),
        Span::raw(whitehead),
    ])
}

/// The worst wheel so far: its blade amplitudes as bars, the tuned peak as a line across.
fn draw_worst(st: &MistuningState, area: Rect, theme: &Theme, buf: &mut Buffer) {
    let d = dot(theme);
    let Some((s, r)) = st
        .worst_sample()
        .and_then(|s| s.outcome.as_ref().ok().map(|r| (s, r)))
    else {
        let block = theme.block(" worst wheel so far ");
        let inner = block.inner(area);
        block.render(area, buf);
        Paragraph::new(Line::styled("none yet", theme.dim())).render(inner, buf);
        return;
    };
    let p = &r.peak;
    let head = format!(
        " worst wheel: sample {} {d} AF {:.3} {d} {} mm at {:.2} Hz, blade {} ",
        s.sample,
        r.af,
        value_text(p.peak_m * 1e3),
        p.f_hz,
        p.blade + 1
    );
    let short = format!(
        " worst: #{} {d} AF {:.3} {d} {:.2} Hz ",
        s.sample, r.af, p.f_hz
    );
    let title = if head.chars().count() + 2 <= area.width as usize {
        head
    } else {
        short
    };
    let block = theme
        .block(title)
        .title_bottom(format!(" seed {} {d} bars a [mm] ", s.seed));
    let inner = block.inner(area);
    block.render(area, buf);
    if inner.height < 3 || inner.width < 12 {
        return;
    }
    let n = p.amplitudes_m.len();
    let frame = RingFrame {
        period_m: p.amplitudes_m.clone(),
        peak_m: p.amplitudes_m.clone(),
        ..Default::default()
    };
    let bars = Rect {
        height: inner.height - 1,
        ..inner
    };
    let left = inner.x + 6;
    let width = inner.width.saturating_sub(7);
    draw_bars(&frame, 1e3, bars, left, width, theme, buf);
    let first_col = |j: usize| {
        (0..width as usize)
            .find(|&c| {
                let (js, gap) = column_blades(c, n, width as usize);
                !gap && js.contains(&j)
            })
            .unwrap_or(0) as u16
    };
    // The tuned peak across the bars, where it is below their top.
    if let Some(t) = st.tuned_m() {
        let largest = p.amplitudes_m.iter().copied().fold(0.0, f64::max) * 1e3;
        let (top, _) = rounded_top(largest * 1.05, 1);
        let level = t * 1e3 / top * f64::from(bars.height);
        if level < f64::from(bars.height) {
            let y = bars.bottom() - 1 - level.floor() as u16;
            for x in left..left + width {
                let cell = &mut buf[(x, y)];
                if cell.symbol() == " " {
                    cell.set_symbol(if theme.unicode { "┄" } else { "-" })
                        .set_style(theme.fg(TUNED));
                }
            }
        }
    }
    // Blade numbers under the bars: the first, the peak's and the last.
    let y = inner.bottom() - 1;
    buf.set_string(left.saturating_sub(6), y, "blade", theme.dim());
    let place = |j: usize| {
        let text = (j + 1).to_string();
        let x = (left + first_col(j)).min(left + width - text.len() as u16);
        (x, text)
    };
    let (px, peak) = place(p.blade);
    let peak_end = px + peak.len() as u16;
    for j in [0, n - 1] {
        let (x, text) = place(j);
        // Not where it would touch the peak's number.
        if x + (text.len() as u16) < px || x > peak_end {
            buf.set_string(x, y, text, theme.dim());
        }
    }
    buf.set_string(px, y, peak, theme.fg(Color::Yellow));
}
