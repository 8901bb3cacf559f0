//! Rendering: [`draw`] is a pure function of [`App`].

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::{Marker, border};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Borders, Chart, Clear, Dataset, GraphType, Paragraph, Wrap};

use crate::model::params::{Kind, Model};
use crate::model::{Direction, Params};

use super::app::{App, Mode, RunState, Signal};
use super::curves::curve_labels;
use super::display::MarkerChoice;
use super::keys::KEY_TABLE;
use super::protocol::SCOPE_PERIODS;
use super::scope;
use super::stepping::format_number;

type Series = Vec<(f64, f64)>;

/// Smallest terminal the layout supports.
pub const MIN_WIDTH: u16 = 60;
/// Smallest terminal height the layout supports.
pub const MIN_HEIGHT: u16 = 20;

const ASCII_BORDER: border::Set = border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// Colours of a1, a2, a3 of the current curve.
const RESPONSE: [Color; 3] = [Color::LightCyan, Color::LightYellow, Color::LightMagenta];
/// Colours of kept curves (the non-bright ANSI colours: dimmer, and theme-following).
const KEPT: [Color; 6] = [
    Color::Green,
    Color::Magenta,
    Color::Red,
    Color::Blue,
    Color::Yellow,
    Color::Cyan,
];

/// Styles honouring NO_COLOR (then modifiers only) and the locale.
struct Theme {
    color: bool,
    unicode: bool,
}

impl Theme {
    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    }
    fn dim(&self) -> Style {
        self.fg(Color::DarkGray)
    }
    fn key(&self) -> Style {
        self.fg(Color::LightCyan).add_modifier(Modifier::BOLD)
    }
    fn error(&self) -> Style {
        self.fg(Color::LightRed).add_modifier(Modifier::BOLD)
    }
    fn selected(&self) -> Style {
        Style::new().add_modifier(Modifier::REVERSED)
    }
    fn block<'a>(&self, title: impl Into<Line<'a>>) -> Block<'a> {
        let b = Block::new()
            .borders(Borders::ALL)
            .title(title)
            .border_style(self.dim());
        if self.unicode {
            b
        } else {
            b.border_set(ASCII_BORDER)
        }
    }
    fn sep(&self) -> &'static str {
        if self.unicode { " │ " } else { " | " }
    }
    fn line_glyph(&self) -> &'static str {
        if self.unicode { "━" } else { "-" }
    }
    fn marker(&self, choice: MarkerChoice, kept: bool) -> Marker {
        if !self.unicode {
            return Marker::Custom(if kept { '.' } else { '*' });
        }
        match choice {
            MarkerChoice::Braille => Marker::Braille,
            MarkerChoice::Halfblock => Marker::HalfBlock,
            MarkerChoice::Dot => Marker::Dot,
            MarkerChoice::Block => Marker::Block,
        }
    }
    fn point_marker(&self) -> Marker {
        Marker::Custom(if self.unicode { '◆' } else { 'O' })
    }
}

/// Draws the whole UI for `app` into `frame`.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    let theme = Theme {
        color: app.display.color,
        unicode: app.display.unicode,
    };
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        draw_too_small(frame, area);
    } else {
        let status = status_lines(app, &theme, area.width);
        let [status_area, body, footer_area] = Layout::vertical([
            Constraint::Length(status.len() as u16),
            Constraint::Fill(1),
            Constraint::Length(1),
        ])
        .areas(area);
        frame.render_widget(Paragraph::new(status), status_area);
        let panel_width = if area.width >= 110 { 34 } else { 28 };
        let [panel, right] =
            Layout::horizontal([Constraint::Length(panel_width), Constraint::Fill(1)]).areas(body);
        let [history_area, response_area] =
            Layout::vertical([Constraint::Percentage(42), Constraint::Fill(1)]).areas(right);
        draw_params(frame, app, &theme, panel);
        draw_history(frame, app, &theme, history_area);
        draw_response(frame, app, &theme, response_area);
        frame.render_widget(Paragraph::new(footer(app, &theme, area.width)), footer_area);
        if app.show_help {
            draw_help(frame, &theme, area);
        }
        if let Mode::Presets { selected } = app.mode {
            draw_presets(frame, app, &theme, area, selected);
        }
    }
    if !theme.unicode {
        asciify(frame);
    }
}

/// Replaces what widgets draw on their own (chart axes) with ASCII, for non-UTF-8 locales.
fn asciify(frame: &mut Frame) {
    for cell in frame.buffer_mut().content.iter_mut() {
        let ascii = match cell.symbol() {
            s if s.is_ascii() => continue,
            "│" | "┃" | "║" => "|",
            "─" | "━" | "═" => "-",
            _ => "+",
        };
        cell.set_symbol(ascii);
    }
}

fn draw_too_small(frame: &mut Frame, area: Rect) {
    let text = vec![
        Line::from(format!(
            "Terminal too small: {}x{}",
            area.width, area.height
        )),
        Line::from(format!(
            "blade-couple needs at least {MIN_WIDTH}x{MIN_HEIGHT}"
        )),
        Line::from("(q quits)"),
    ];
    let h = (text.len() as u16).min(area.height);
    let [_, mid, _] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(h),
        Constraint::Fill(1),
    ])
    .areas(area);
    frame.render_widget(Paragraph::new(text).centered(), mid);
}

fn model_name(m: Model) -> &'static str {
    match m {
        Model::Direct => "direct contact",
        Model::Element => "friction element",
    }
}

fn speed_text(x: f64, u: bool) -> String {
    let times = if u { "×" } else { "x" };
    let v = if x >= 10.0 {
        format!("{x:.0}")
    } else if x >= 0.095 {
        format!("{x:.1}")
    } else {
        format!("{x:.2}")
    };
    format!("{v}{times}")
}

/// Status pieces packed greedily into as many lines as the width needs.
fn status_lines(app: &App, theme: &Theme, width: u16) -> Vec<Line<'static>> {
    let u = theme.unicode;
    let p = &app.params;
    let dir = match (p.direction, u) {
        (Direction::Up, true) => "↑",
        (Direction::Down, true) => "↓",
        (Direction::Up, false) => "up",
        (Direction::Down, false) => "down",
    };
    let requested = app.speed();
    // The achieved speed while running; the requested one until it is measured.
    let speed = match (app.achieved_speed, requested, &app.run_state) {
        (Some(a), None, RunState::Running) => format!("max {} real time", speed_text(a, u)),
        (Some(a), Some(r), RunState::Running) if a < 0.8 * r => {
            format!("{} real time (set {})", speed_text(a, u), speed_text(r, u))
        }
        (_, Some(r), _) => format!("{} real time", speed_text(r, u)),
        (_, None, _) => "max speed".to_string(),
    };
    let (state, state_style) = match &app.run_state {
        RunState::Running => ("running".to_string(), theme.fg(Color::LightGreen)),
        RunState::Paused => (
            "PAUSED".to_string(),
            theme.fg(Color::Yellow).add_modifier(Modifier::BOLD),
        ),
        RunState::Finished => ("finished".to_string(), theme.fg(Color::LightBlue)),
        RunState::Error(e) => (format!("ERROR: {e}"), theme.error()),
    };
    let ratio = format_number(p.blade_ratio());
    let phi = app.phase_deg();
    let phi_red = phi.rem_euclid(360.0);
    let phi_text = if (phi - phi_red).abs() > 1e-9 {
        format!(
            "{phi:.0}{0} = {phi_red:.0}{0}",
            if u { "°" } else { " deg" }
        )
    } else {
        format!("{phi:.0}{}", if u { "°" } else { " deg" })
    };
    let delay = format!(
        "ls/lr {ratio} {} {phi_text} {} {:.2} ms",
        if u { "φ" } else { "phi" },
        if u { "Δt" } else { "dt" },
        app.delay_s() * 1e3
    );
    let ft = match p.model {
        Model::Direct => format!("Ft {} N", format_number(p.ft_n[0])),
        Model::Element => format!(
            "Ft {}/{} N",
            format_number(p.ft_n[0]),
            format_number(p.ft_n[1])
        ),
    };
    let mut pieces: Vec<(String, Style)> = vec![
        (
            model_name(p.model).to_string(),
            Style::new().add_modifier(Modifier::BOLD),
        ),
        (p.law.name().to_string(), Style::new()),
        (delay, Style::new()),
        (ft, Style::new()),
        (format!("vr {} m/s", format_number(p.vr_m_s)), Style::new()),
        (
            format!("f {:.3} Hz {dir}", app.frequency_hz),
            Style::new().add_modifier(Modifier::BOLD),
        ),
        (format!("{:.0}%", 100.0 * app.progress), Style::new()),
        (speed, Style::new()),
        (state, state_style),
    ];
    if let Some(f) = &app.family {
        pieces.push((
            format!("{} run {}/{}", f.name, f.index + 1, f.count),
            theme.fg(Color::LightBlue),
        ));
    }
    if app.demo {
        pieces.push((
            "DEMO: any key takes over".into(),
            theme.fg(Color::LightGreen).add_modifier(Modifier::BOLD),
        ));
    }
    let text_w: usize = pieces.iter().map(|p| p.0.chars().count()).sum();
    let one_line = |sep_w: usize| text_w + sep_w * (pieces.len() - 1) <= width as usize;
    let sep = if !one_line(3) && one_line(2) {
        "  "
    } else {
        theme.sep()
    };
    let mut lines = Vec::new();
    let mut spans: Vec<Span<'static>> = Vec::new();
    let mut used = 0usize;
    for (text, style) in pieces {
        let w = text.chars().count();
        if used > 0 && used + sep.chars().count() + w > width as usize {
            lines.push(Line::from(std::mem::take(&mut spans)));
            used = 0;
        }
        if used > 0 {
            spans.push(Span::styled(sep, theme.dim()));
            used += sep.chars().count();
        }
        spans.push(Span::styled(text, style));
        used += w;
    }
    lines.push(Line::from(spans));
    lines.truncate(3);
    lines
}

/// Splits `text` into lines of at most `w` characters at spaces.
fn wrap(text: &str, w: usize) -> Vec<String> {
    let mut out = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > w {
            out.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        out.push(line);
    }
    out
}

fn draw_params(frame: &mut Frame, app: &App, theme: &Theme, area: Rect) {
    let block = theme.block(" parameters ");
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let w = inner.width as usize;
    let (key_w, unit_w) = (9, 7);
    let value_w = w.saturating_sub(key_w + unit_w + 2).max(4);
    let specs = app.visible();
    let selected = app.selected.min(specs.len() - 1);
    let mut rows: Vec<Line> = Vec::new();
    let (mut sel_first, mut sel_last) = (0, 0);
    for (i, s) in specs.iter().enumerate() {
        let value = app.params.get(s.key).unwrap_or_else(|| "-".into());
        let shown = value
            .parse::<f64>()
            .ok()
            .filter(|_| matches!(s.kind, Kind::Real { .. }))
            .map_or(value.clone(), format_number);
        if i == selected {
            sel_first = rows.len();
        }
        if let (true, Mode::Input { text }) = (i == selected, &app.mode) {
            let cursor = if theme.unicode { "▏" } else { "_" };
            rows.push(Line::from(vec![
                Span::styled(format!("{:<key_w$}", s.key), theme.selected()),
                Span::raw(" "),
                Span::styled(
                    format!("{text}{cursor}"),
                    Style::new().add_modifier(Modifier::UNDERLINED),
                ),
                Span::styled(format!(" {}", s.unit), theme.dim()),
            ]));
        } else {
            let text = match s.kind {
                Kind::Choice(_) => format!(
                    "{:<key_w$} {:<vw$}",
                    s.key,
                    shown,
                    vw = value_w + unit_w + 1
                ),
                _ => format!("{:<key_w$} {shown:>value_w$} {:<unit_w$}", s.key, s.unit),
            };
            let style = if i == selected {
                theme.selected()
            } else {
                Style::new()
            };
            rows.push(Line::styled(text, style));
        }
        if i == selected {
            if let Some(e) = &app.param_error {
                for l in wrap(e, w.saturating_sub(1)) {
                    rows.push(Line::styled(format!(" {l}"), theme.error()));
                }
            }
            sel_last = rows.len() - 1;
        }
    }
    // The last two lines describe the selected parameter.
    let spec = specs[selected];
    let mut help = wrap(spec.help, w);
    help.truncate(2);
    let visible = (inner.height as usize).saturating_sub(help.len() + 1);
    let offset = if sel_last + 1 > visible {
        (sel_last + 1 - visible).min(sel_first)
    } else {
        0
    };
    let mut lines: Vec<Line> = rows.into_iter().skip(offset).take(visible).collect();
    while lines.len() < visible {
        lines.push(Line::default());
    }
    lines.push(Line::default());
    lines.extend(help.into_iter().map(|h| Line::styled(h, theme.dim())));
    frame.render_widget(Paragraph::new(lines), inner);
}

/// Axis label: about 3 significant digits.
fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-2..1e4).contains(&a) {
        format!("{v:.1e}")
    } else {
        let decimals = (2 - a.log10().floor() as i32).clamp(0, 4) as usize;
        format!("{v:.decimals$}")
    }
}

fn coloured_names(names: &[&str], theme: &Theme) -> Vec<Span<'static>> {
    names
        .iter()
        .enumerate()
        .map(|(i, n)| Span::styled(format!("{n} "), theme.fg(RESPONSE[i])))
        .collect()
}

fn draw_history(frame: &mut Frame, app: &App, theme: &Theme, area: Rect) {
    let n = SCOPE_PERIODS;
    let element = app.params.model == Model::Element;
    let bodies = if element { 3 } else { 2 };
    let h = &app.history;
    let (names, unit, series): (Vec<&str>, &str, Vec<Series>) = match app.signal {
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
    let y_max = if m > 0.0 { m * 1.1 } else { 1.0 };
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
    let chart = Chart::new(datasets)
        .block(theme.block(Line::from(title)))
        .x_axis(
            Axis::default()
                .bounds([0.0, n as f64])
                .labels(vec![
                    Line::from("0"),
                    Line::from(format!("{}", n / 2)),
                    Line::from(format!("{n} T")),
                ])
                .style(theme.dim()),
        )
        .y_axis(
            Axis::default()
                .bounds([-y_max, y_max])
                .labels(vec![
                    Line::from(short(-y_max)),
                    Line::from("0"),
                    Line::from(short(y_max)),
                ])
                .style(theme.dim()),
        );
    frame.render_widget(chart, area);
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

fn draw_response(frame: &mut Frame, app: &App, theme: &Theme, area: Rect) {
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
    } else if let Some(line) = legend_line(&legend, theme, area.width.saturating_sub(4) as usize) {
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
    frame.render_widget(chart, area);
    if let Some(legend) = overlay {
        draw_legend_box(frame, app, theme, area, &legend, (f_lo, f_hi));
    }
}

/// One legend entry: label, the colours of its curve's responses, and the digit that marks the
/// curve when there is no colour.
type LegendEntry = (String, Vec<Color>, Option<char>);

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

/// The legend as one line for the chart's bottom border, if it fits in `width`. Labels that
/// all name the same single key are written once: "ratio = ━1 ━0.9 ━━0.5".
fn legend_line(legend: &[LegendEntry], theme: &Theme, width: usize) -> Option<Line<'static>> {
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
    let line = Line::from(spans);
    (line.width() <= width).then_some(line)
}

fn draw_legend_box(
    frame: &mut Frame,
    app: &App,
    theme: &Theme,
    area: Rect,
    legend: &[LegendEntry],
    (f_lo, f_hi): (f64, f64),
) {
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
    // Away from the live end of the curve; inside the plot, right of the y labels.
    let left = app.frequency_hz > (f_lo + f_hi) / 2.0;
    let x = if left {
        area.x + 8
    } else {
        (area.x + area.width).saturating_sub(w + 1)
    };
    let rect = Rect::new(x, area.y + 1, w, h).intersection(area);
    frame.render_widget(Clear, rect);
    frame.render_widget(Paragraph::new(lines).block(theme.block("")), rect);
}

/// Footer: the message, then as many useful keys as fit.
fn footer(app: &App, theme: &Theme, width: u16) -> Line<'static> {
    let pairs: Vec<(&str, &str)> = match app.mode {
        Mode::Input { .. } => vec![
            ("Enter", "accept"),
            ("Esc", "cancel"),
            ("Backspace", "delete"),
        ],
        Mode::Presets { .. } => vec![("Up/Down", "choose"), ("Enter", "play"), ("Esc", "cancel")],
        Mode::Normal if app.show_help => vec![("?/Esc", "close help")],
        Mode::Normal => {
            let arrows = if theme.unicode {
                [("↑↓", "select"), ("←→", "change")]
            } else {
                [("Up/Dn", "select"), ("Lt/Rt", "change")]
            };
            arrows
                .into_iter()
                .chain(KEY_TABLE.iter().filter_map(|b| {
                    b.footer
                        .map(|short| (b.label.split('/').next().unwrap_or(b.label), short))
                }))
                .collect()
        }
    };
    let mut spans = Vec::new();
    let mut used = 0;
    if let Some(msg) = &app.message {
        used += msg.chars().count() + 2;
        spans.push(Span::styled(
            format!("{msg}  "),
            theme.fg(Color::LightGreen),
        ));
    }
    for (key, help) in pairs {
        let w = key.chars().count() + help.len() + 3;
        if used + w > width as usize {
            break;
        }
        spans.push(Span::styled(key.to_string(), theme.key()));
        spans.push(Span::raw(format!(" {help}  ")));
        used += w;
    }
    Line::from(spans)
}

fn draw_help(frame: &mut Frame, theme: &Theme, area: Rect) {
    let key_w = KEY_TABLE.iter().map(|b| b.label.len()).max().unwrap_or(8) + 1;
    let entry_w = key_w + KEY_TABLE.iter().map(|b| b.help.len()).max().unwrap_or(20) + 2;
    let rows_avail = (area.height as usize).saturating_sub(4).max(3);
    let columns =
        KEY_TABLE
            .len()
            .div_ceil(rows_avail)
            .max(if area.width as usize >= 2 * entry_w + 2 {
                2
            } else {
                1
            });
    let rows = KEY_TABLE.len().div_ceil(columns);
    let w = ((entry_w * columns + 2) as u16).min(area.width);
    let h = (rows + 2) as u16;
    let popup = area.centered(Constraint::Length(w), Constraint::Length(h));
    let mut lines = vec![Line::default(); rows];
    for (i, b) in KEY_TABLE.iter().enumerate() {
        let line = &mut lines[i / columns];
        line.spans
            .push(Span::styled(format!("{:<key_w$}", b.label), theme.key()));
        line.spans
            .push(Span::raw(format!("{:<w$}", b.help, w = entry_w - key_w)));
    }
    frame.render_widget(Clear, popup);
    frame.render_widget(
        Paragraph::new(lines).block(
            theme
                .block(" keys (? or Esc closes) ")
                .title_bottom(" typing: Enter accepts, Esc cancels "),
        ),
        popup,
    );
}

fn draw_presets(frame: &mut Frame, app: &App, theme: &Theme, area: Rect, selected: usize) {
    let w = area.width.saturating_sub(8).min(90);
    let inner_w = w.saturating_sub(2) as usize;
    let desc = app
        .presets
        .get(selected)
        .map(|p| wrap(&p.description, inner_w))
        .unwrap_or_default();
    let h = (app.presets.len() + desc.len() + 3) as u16;
    let popup = area.centered(
        Constraint::Length(w),
        Constraint::Length(h.min(area.height)),
    );
    let mut lines: Vec<Line> = app
        .presets
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let style = if i == selected {
                theme.selected()
            } else {
                Style::new()
            };
            let text: String = format!(" {:<6} {}", p.name, p.title)
                .chars()
                .take(inner_w)
                .collect();
            Line::styled(format!("{text:<inner_w$}"), style)
        })
        .collect();
    lines.push(Line::default());
    lines.extend(desc.into_iter().map(|d| Line::styled(d, theme.dim())));
    frame.render_widget(Clear, popup);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(theme.block(" presets: Enter plays the family, Esc closes ")),
        popup,
    );
}
