//! The response chart: the chosen responses against frequency of the current curve (with its
//! live point), the kept curves and the ghost, the steady-state (HB) curves under them, on
//! round-valued axes (linear or dB re 1 mm) over the whole band or a zoomed one, with the
//! cursor; the read-out table under it names every curve and reads it off.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Dataset, GraphType, Widget};

use crate::model::Params;
use crate::model::channel::Read;
use crate::sim::hb::Bifurcation;
use crate::tui::app::App;
use crate::tui::axis::{DB_SPAN, db_re_1mm, label, nice_step, rounded_top, ticks_within};
use crate::tui::curves::{Curve, curve_labels};
use crate::tui::theme::{BACKBONE, BIFURCATION, KEPT, RESPONSE, STEADY, Theme, UNSTABLE};
use crate::tui::view::{peak, responses as set_channels, value, value_at};

use super::legend::{bifurcation_letter, dashed, style_key, sweep_lags};
use super::plot::{AxisSpec, Graph, Plot};
use super::readout::{Readout, ReadoutRow};

type Series = Vec<(f64, f64)>;
/// A peak: (f [Hz], value).
type Peak = Option<(f64, f64)>;

/// Response curves of `app`.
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

/// How one curve is drawn.
enum Role {
    Kept(usize),
    Ghost,
    Current,
}

impl Widget for ResponseChart<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        self.draw(area, buf);
    }
}

impl ResponseChart<'_> {
    /// Where the chart in `area` puts its curves (drawn into a scratch buffer): what a mouse
    /// click on the chart points at.
    pub fn graph(self, area: Rect) -> Option<Graph> {
        let mut scratch = Buffer::empty(area);
        self.draw(area, &mut scratch)
    }

    /// Draws the chart; returns where its curves are.
    fn draw(self, area: Rect, buf: &mut Buffer) -> Option<Graph> {
        let (app, theme) = (self.app, self.theme);
        let view = &app.view;
        let channels = set_channels(view.responses, &app.params);
        let responses: Vec<Read> = channels.iter().map(|c| c.read).collect();
        let names: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
        let curves = app.curves();
        let params: Vec<&Params> = curves.iter().map(|c| &c.params).collect();
        let labels = curve_labels(&params);
        let full = app.full_band();
        let (f_lo, f_hi) = view.band(full);
        let has_ghost = app.ghost.is_some();
        let n_old = curves.len() - 1;
        let roles: Vec<Role> = (0..curves.len())
            .map(|k| match k {
                k if k == n_old => Role::Current,
                k if has_ghost && k + 1 == n_old => Role::Ghost,
                k => Role::Kept(k),
            })
            .collect();
        // Responses a curve has (a3 only for the element, a1 not on a ring's).
        let has = |c: &Curve, r: Read| c.has(r);
        // The steady-state curves drawn: the current curve's, and those of the kept curves
        // (the newest first) while the read-out table has a row for each; the rest go, so
        // every curve on the chart has its row.
        let table_cap = table_cap(area.height.saturating_sub(2));
        let mut steady: Vec<(usize, &Curve)> = Vec::new();
        if app.show_steady {
            let mut room = usize::from(table_cap.saturating_sub(1)).saturating_sub(curves.len());
            for (k, c) in curves.iter().enumerate().rev() {
                if matches!(roles[k], Role::Ghost) || c.steady.is_empty() {
                    continue;
                }
                if k == n_old {
                    room = room.saturating_sub(1);
                } else if room == 0 {
                    continue;
                } else {
                    room -= 1;
                }
                steady.insert(0, (k, *c));
            }
        }
        // Display unit: mm, or µm when everything shown is below half a millimetre.
        let in_band = |s: &Series| -> Series {
            s.iter()
                .copied()
                .filter(|p| p.0 >= f_lo - 1e-9 && p.0 <= f_hi + 1e-9)
                .collect()
        };
        let max_m = curves
            .iter()
            .flat_map(|c| {
                responses
                    .iter()
                    .filter(|r| has(c, **r))
                    .flat_map(|r| in_band(&c.series(*r)))
            })
            .chain(steady.iter().flat_map(|(_, c)| {
                responses
                    .iter()
                    .filter(|r| has(c, **r))
                    .flat_map(|r| in_band(&c.steady_series(*r)))
            }))
            .map(|p| p.1)
            .fold(0.0, f64::max);
        let (unit, scale) = if max_m > 0.0 && max_m < 0.5e-3 {
            (if theme.unicode { "µm" } else { "um" }, 1e6)
        } else {
            ("mm", 1e3)
        };
        let mm = |v_m: f64| v_m * 1e3;

        // Layout: title, plot, read-out table under it.
        let y_title_unit = if view.log_amplitude {
            "dB re 1 mm".to_string()
        } else {
            unit.to_string()
        };
        // The top border's right end: the zoom and the cursor's frequency.
        let cursor = view.cursor_hz;
        let mut note = String::new();
        if view.zoom_hz.is_some() {
            // Shorter where the title needs the room.
            note.push_str(if area.width >= 80 {
                " zoom (Z: whole band) "
            } else {
                " zoom "
            });
        }
        if let Some(f) = cursor {
            note.push_str(&format!(" cursor {f:.3} Hz "));
        }
        let reserve = note.chars().count() as u16;
        let mut block = theme.block(title(
            app,
            theme,
            &names,
            &responses,
            &y_title_unit,
            area.width.saturating_sub(reserve),
        ));
        if !note.is_empty() {
            block = block.title(
                Line::styled(note, theme.fg(Color::White).add_modifier(Modifier::BOLD))
                    .right_aligned(),
            );
        }
        let table_rows = curves.len() + steady.len();
        let inner = block.inner(area);
        let table_h = Readout::height(table_rows).min(table_cap);
        let [plot_area, table_area] = if inner.height >= 9 {
            Layout::vertical([Constraint::Fill(1), Constraint::Length(table_h)]).areas(inner)
        } else {
            [inner, Rect::default()]
        };

        // y axis: round ticks, linear or dB.
        let plot_rows = plot_area.height.saturating_sub(2).max(1) as usize;
        // A tick every three rows, or every two on a short chart (so a 13 mm peak gets an
        // axis to 15 mm, not to 20 mm).
        let rows_per_tick = if plot_rows < 12 { 2 } else { 3 };
        let max_ticks = (plot_rows / rows_per_tick).clamp(2, 6);
        let (y_bounds, y_ticks, to_plot): (_, _, Box<dyn Fn(f64) -> f64>) = if view.log_amplitude {
            // 10, 20 or 30 dB ticks (60 dB is a whole number of each), the top on one.
            let step = match plot_rows {
                12.. => 10.0,
                6.. => 20.0,
                _ => 30.0,
            };
            let top = (db_re_1mm(mm(max_m), -200.0) / step).ceil() * step;
            let top = if max_m > 0.0 { top } else { 0.0 };
            let lo = top - DB_SPAN;
            let ticks = ticks_within(lo, top, step)
                .into_iter()
                .map(|v| (v, label(v, step)))
                .collect::<Vec<_>>();
            (
                (lo, top),
                ticks,
                Box::new(move |v_m: f64| db_re_1mm(v_m * 1e3, lo)),
            )
        } else {
            // The axis ends at the next tick above the data, unless that leaves more than a
            // fifth of the chart empty: then just above the data.
            let want = max_m * scale * 1.05;
            let (top, step) = rounded_top(want, max_ticks);
            let top = if want > 0.0 && want < 0.8 * top {
                want
            } else {
                top
            };
            let ticks = ticks_within(0.0, top, step)
                .into_iter()
                .map(|v| (v, label(v, step)))
                .collect::<Vec<_>>();
            ((0.0, top), ticks, Box::new(move |v_m: f64| v_m * scale))
        };
        let label_w = y_ticks
            .iter()
            .map(|t| t.1.chars().count())
            .max()
            .unwrap_or(1);
        let graph_w = (plot_area.width as usize)
            .saturating_sub(label_w + 2)
            .max(1);
        let x_step = nice_step(f_hi - f_lo, (graph_w / 9).clamp(2, 10));
        let x_ticks = ticks_within(f_lo, f_hi, x_step)
            .into_iter()
            .map(|v| (v, label(v, x_step)))
            .collect();
        // Screen-space of the band, with a neighbour each side so lines reach the edges.
        let clip = |s: &Series| -> Series {
            let inside = |f: f64| f >= f_lo && f <= f_hi;
            let n = s.len();
            (0..n)
                .filter(|&i| {
                    inside(s[i].0)
                        || (i + 1 < n && inside(s[i + 1].0))
                        || (i > 0 && inside(s[i - 1].0))
                })
                .map(|i| (s[i].0, to_plot(s[i].1)))
                .collect()
        };
        let dash_hz = (f_hi - f_lo) / graph_w as f64 * 3.0;

        // Curves: steady-state ones first, so the sweeps run over them; then kept, ghost,
        // current. Response j is solid (j = 0) or dashed (j = 1); colour (or digit) per curve.
        let mut owned: Vec<(Series, Marker, GraphType, ratatui::style::Style)> = Vec::new();
        let mut push = |s: Series, j: usize, marker: Marker, gt: GraphType, st| {
            if j == 0 {
                owned.push((s, marker, gt, st));
            } else {
                for piece in dashed(&s, f_lo, dash_hz) {
                    owned.push((piece, marker, gt, st));
                }
            }
        };
        let steady_mark = |stable: bool| {
            (!theme.color || !theme.unicode).then_some(if stable { '+' } else { 'x' })
        };
        let mut any_unstable = false;
        for (_, c) in &steady {
            for (j, r) in responses.iter().enumerate().filter(|(_, r)| has(c, **r)) {
                for (stable, s) in c.steady_stretches(*r) {
                    any_unstable |= !stable;
                    let (marker, gt) = match steady_mark(stable) {
                        Some(ch) => (Marker::Custom(ch), GraphType::Scatter),
                        None => (theme.marker(app.display.marker, false), GraphType::Line),
                    };
                    let colour = if stable { STEADY } else { UNSTABLE };
                    push(clip(&s), j, marker, gt, theme.fg(colour));
                }
            }
        }
        // The current parameters' backbone (the nonlinear mode's frequency against its
        // amplitude), dotted where there is no colour.
        let backbone_drawn = !app.current.backbone.is_empty() && !steady.is_empty();
        if backbone_drawn {
            let c = &app.current;
            for (j, r) in responses.iter().enumerate().filter(|(_, r)| has(c, **r)) {
                let (marker, gt) = if theme.color && theme.unicode {
                    (theme.marker(app.display.marker, false), GraphType::Line)
                } else {
                    (Marker::Custom('o'), GraphType::Scatter)
                };
                push(
                    clip(&c.backbone_series(*r)),
                    j,
                    marker,
                    gt,
                    theme.fg(BACKBONE),
                );
            }
        }
        // The steady curves' bifurcations, each a letter on the curve (drawn last, over the
        // sweeps): F fold, N Neimark–Sacker, P period doubling, B branch point.
        let mut marks: Vec<(Series, Marker, GraphType, ratatui::style::Style)> = Vec::new();
        let mut kinds: Vec<Bifurcation> = Vec::new();
        for (_, c) in &steady {
            for r in responses.iter().filter(|r| has(c, **r)) {
                for (kind, (f, v)) in c.steady_bifurcations(*r) {
                    if f < f_lo || f > f_hi {
                        continue;
                    }
                    marks.push((
                        vec![(f, to_plot(v))],
                        Marker::Custom(bifurcation_letter(kind)),
                        GraphType::Scatter,
                        theme.fg(BIFURCATION).add_modifier(Modifier::BOLD),
                    ));
                    if !kinds.contains(&kind) {
                        kinds.push(kind);
                    }
                }
            }
        }
        let kept_marker = theme.marker(app.display.marker, true);
        for (k, c) in curves.iter().enumerate() {
            let (colour, mark) = match roles[k] {
                Role::Current => continue,
                Role::Ghost => (Color::DarkGray, None),
                Role::Kept(i) => (KEPT[i % KEPT.len()], None),
            };
            // Without colour, each kept curve is drawn with its own digit.
            let mark = mark.or((!theme.color).then(|| digit(k)));
            for (j, r) in responses.iter().enumerate().filter(|(_, r)| has(c, **r)) {
                let s = clip(&c.series(*r));
                match mark {
                    Some(ch) => push(
                        s,
                        j,
                        Marker::Custom(ch),
                        GraphType::Scatter,
                        theme.fg(colour),
                    ),
                    None => push(s, j, kept_marker, GraphType::Line, theme.fg(colour)),
                }
            }
        }
        let marker = theme.marker(app.display.marker, false);
        let current = &app.current;
        for (j, r) in responses.iter().enumerate() {
            let s = clip(&current.series(*r));
            push(s, j, marker, GraphType::Line, theme.fg(colour_of(*r)));
        }
        for r in &responses {
            if let Some(p) = current
                .points
                .last()
                .filter(|p| p.f_hz >= f_lo && p.f_hz <= f_hi)
            {
                owned.push((
                    vec![(p.f_hz, to_plot(value(*r, p, current.blades)))],
                    theme.point_marker(),
                    GraphType::Scatter,
                    theme.fg(colour_of(*r)).add_modifier(Modifier::BOLD),
                ));
            }
        }
        owned.extend(marks);
        let datasets: Vec<Dataset> = owned
            .iter()
            .map(|(s, m, gt, st)| {
                Dataset::default()
                    .marker(*m)
                    .graph_type(*gt)
                    .style(*st)
                    .data(s)
            })
            .collect();

        // The read-out rows: every curve, the other steady curves drawn, then the current
        // curve's steady state.
        let single_key = single_key(&labels);
        let swatch = |colours: &[Color], mark: Option<char>| -> Vec<Span<'static>> {
            match mark {
                Some(ch) => vec![Span::raw(format!("{ch}:"))],
                None => colours
                    .iter()
                    .map(|c| {
                        Span::styled(
                            theme.line_glyph().repeat(2 / colours.len().max(1)),
                            theme.fg(*c),
                        )
                    })
                    .collect(),
            }
        };
        let row_of = |c: &Curve, steady: bool| -> (Vec<Option<f64>>, Vec<Peak>) {
            responses
                .iter()
                .map(|r| {
                    if !has(c, *r) {
                        return (None, None);
                    }
                    let s: Series = if steady {
                        c.steady_series(*r)
                    } else {
                        c.series(*r)
                    };
                    let s: Series = s.into_iter().map(|(f, v)| (f, v * scale)).collect();
                    // A response that never moved has no peak.
                    // The steady curve's peak is solved between its points.
                    let top = if steady {
                        c.steady_peak_m(*r).map(|(f, a)| (f, a * scale))
                    } else {
                        peak(&s)
                    };
                    (
                        cursor.and_then(|f| value_at(&s, f)),
                        top.filter(|p| p.1 > 0.0),
                    )
                })
                .unzip()
        };
        let mut rows: Vec<ReadoutRow> = Vec::new();
        let mut current_row = 0;
        for (k, c) in curves.iter().enumerate() {
            let base = match &single_key {
                Some(_) => labels[k]
                    .split_once(" = ")
                    .map_or(labels[k].clone(), |x| x.1.to_string()),
                None => labels[k].clone(),
            };
            let (sw, label) = match roles[k] {
                Role::Current => {
                    let cols: Vec<Color> = responses.iter().map(|r| colour_of(*r)).collect();
                    let l = if base.is_empty() {
                        "sweep".to_string()
                    } else {
                        base
                    };
                    (swatch(&cols, None), l)
                }
                Role::Ghost => (
                    swatch(&[Color::DarkGray], (!theme.color).then(|| digit(k))),
                    if base.is_empty() {
                        "before".into()
                    } else {
                        format!("before {base}")
                    },
                ),
                Role::Kept(i) => (
                    swatch(&[KEPT[i % KEPT.len()]], (!theme.color).then(|| digit(k))),
                    if base.is_empty() {
                        format!("kept {}", i + 1)
                    } else {
                        base
                    },
                ),
            };
            let (at_cursor, peaks) = row_of(c, false);
            if matches!(roles[k], Role::Current) {
                current_row = rows.len();
            }
            let hb_label = format!("HB {label}");
            rows.push(ReadoutRow {
                swatch: sw,
                label,
                short: None,
                at_cursor,
                peaks,
                current: matches!(roles[k], Role::Current),
            });
            // Every other steady curve drawn has its row too, under its curve's.
            if k != n_old && steady.iter().any(|(j, _)| *j == k) {
                let (at_cursor, peaks) = row_of(c, true);
                rows.push(ReadoutRow {
                    swatch: swatch(&[STEADY], steady_mark(true)),
                    label: hb_label,
                    short: Some("HB".into()),
                    at_cursor,
                    peaks,
                    current: false,
                });
            }
        }
        // Whether the current sweep lags its own steady curve (its first response's peaks).
        let mut lag = None;
        if let Some((_, c)) = steady.iter().find(|(k, _)| *k == n_old) {
            let (at_cursor, peaks) = row_of(c, true);
            if let (Some(Some((_, a))), Some(Some((f, s)))) =
                (rows[current_row].peaks.first(), peaks.first())
                && sweep_lags(&c.series(responses[0]), *a, *f, *s)
            {
                lag = Some(c.params.accel_rad_s2);
            }
            let mark = steady_mark(true);
            rows.push(ReadoutRow {
                swatch: swatch(&[STEADY], mark),
                label: "steady (HB)".into(),
                short: Some("HB".into()),
                at_cursor,
                peaks,
                current: false,
            });
        }
        // The bottom border names the line styles (and the unstable stretches).
        if let Some(key) = style_key(
            &names,
            (!steady.is_empty()).then_some(any_unstable),
            backbone_drawn,
            &kinds,
            lag,
            theme,
            area.width.saturating_sub(4) as usize,
        ) {
            block = block.title_bottom(key);
        }
        block.render(area, buf);
        let plot = Plot {
            datasets,
            x: AxisSpec {
                bounds: (f_lo, f_hi),
                ticks: x_ticks,
                title: "f [Hz]".into(),
            },
            y: AxisSpec {
                bounds: y_bounds,
                ticks: y_ticks,
                title: String::new(),
            },
            cursor,
            theme,
        };
        let graph = plot.render(plot_area, buf);
        if table_area.height > 0 {
            let heading = single_key.as_deref().unwrap_or("curve");
            Readout {
                names: &names,
                unit,
                label_heading: heading,
                cursor: cursor.is_some(),
                rows: &rows,
                theme,
            }
            .render(table_area, buf);
        }
        graph
    }
}

/// The title: which responses, against what, and the family playing.
fn title(
    app: &App,
    theme: &Theme,
    names: &[&str],
    reads: &[Read],
    unit: &str,
    width: u16,
) -> Line<'static> {
    let mut title = vec![Span::raw(" ")];
    for (n, &r) in names.iter().zip(reads) {
        title.push(Span::styled(format!("{n} "), theme.fg(colour_of(r))));
    }
    title.push(Span::raw(format!("[{unit}] vs f [Hz] ")));
    if let Some(f) = &app.family {
        let t = format!("- {} ", f.title);
        if title.iter().map(|s| s.width()).sum::<usize>() + t.chars().count() + 4 <= width as usize
        {
            title.push(Span::styled(t, theme.fg(Color::LightBlue)));
        }
    }
    Line::from(title)
}

/// The most rows the read-out table takes of a chart `inner_height` rows high (its heading
/// included): half of a tall chart, two fifths of a short one.
fn table_cap(inner_height: u16) -> u16 {
    if inner_height >= 16 {
        inner_height / 2
    } else {
        (inner_height * 2 / 5).max(2)
    }
}

/// The key all labels name when they name exactly one ("ratio" of "ratio = 1", …).
fn single_key(labels: &[String]) -> Option<String> {
    let (k, _) = labels.first()?.split_once(" = ")?;
    labels
        .iter()
        .all(|l| {
            l.split_once(" = ")
                .is_some_and(|(k2, v)| k2 == k && !v.contains(", "))
        })
        .then(|| k.to_string())
}

/// Colour of a response of the current curve.
fn colour_of(r: Read) -> Color {
    match r {
        Read::Amplitude(i) | Read::Relative(i) => RESPONSE[i.min(2)],
        _ => RESPONSE[0],
    }
}

/// The digit of the `k`th curve without colour.
fn digit(k: usize) -> char {
    char::from_digit((k % 9) as u32 + 1, 10).unwrap()
}
