//! A chart with round-valued axes: ratatui's [`Chart`] draws the curves, this adds tick labels
//! at round values, a light grid, units in the axis titles and a cursor line, placed on the
//! same cells the curves use.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Axis, Chart, Dataset, Widget};

use crate::tui::theme::Theme;

/// One axis: bounds, ticks (values inside the bounds) and their labels, and its title.
#[derive(Debug, Clone)]
pub struct AxisSpec {
    /// Bounds [lo, hi].
    pub bounds: (f64, f64),
    /// (value, label) of each tick.
    pub ticks: Vec<(f64, String)>,
    /// Title with unit, "f [Hz]", drawn at the end of the x axis (the y axis's is the
    /// chart's title, which the caller puts in its block).
    pub title: String,
}

/// A chart over `x`, `y` with a cursor at x = `cursor` (if any).
pub struct Plot<'a> {
    /// The curves.
    pub datasets: Vec<Dataset<'a>>,
    /// Horizontal axis.
    pub x: AxisSpec,
    /// Vertical axis.
    pub y: AxisSpec,
    /// Cursor position on x.
    pub cursor: Option<f64>,
    /// Styles.
    pub theme: &'a Theme,
}

/// Where a plot put its curves: the cells of the graph.
#[derive(Debug, Clone, Copy)]
pub struct Graph {
    /// The cells the curves are drawn in.
    pub area: Rect,
    x: (f64, f64),
    y: (f64, f64),
}

impl Graph {
    /// Column of x (clamped into the graph).
    pub fn column(&self, x: f64) -> u16 {
        let (lo, hi) = self.x;
        let t = if hi > lo { (x - lo) / (hi - lo) } else { 0.0 };
        let w = f64::from(self.area.width.saturating_sub(1));
        self.area.x + (t.clamp(0.0, 1.0) * w).round() as u16
    }
    /// The x at a screen column inside the graph (the inverse of [`Graph::column`]); `None`
    /// outside it.
    pub fn x_at(&self, column: u16) -> Option<f64> {
        if column < self.area.x || column >= self.area.right() {
            return None;
        }
        let (lo, hi) = self.x;
        let w = f64::from(self.area.width.saturating_sub(1)).max(1.0);
        Some(lo + (hi - lo) * f64::from(column - self.area.x) / w)
    }
    /// Row of y (clamped into the graph).
    pub fn row(&self, y: f64) -> u16 {
        let (lo, hi) = self.y;
        let t = if hi > lo { (y - lo) / (hi - lo) } else { 0.0 };
        let h = f64::from(self.area.height.saturating_sub(1));
        self.area.bottom() - 1 - (t.clamp(0.0, 1.0) * h).round() as u16
    }
}

impl Plot<'_> {
    /// Draws the plot into `area` (the x ticks and title take its last two rows); returns the
    /// graph's cells, or `None` when there is no room.
    pub fn render(self, area: Rect, buf: &mut Buffer) -> Option<Graph> {
        if area.height < 4 || area.width < 12 {
            return None;
        }
        let theme = self.theme;
        let label_w = self
            .y
            .ticks
            .iter()
            .map(|t| t.1.chars().count())
            .max()
            .unwrap_or(1) as u16;
        let chart_area = area;
        let placeholder = Line::from(" ".repeat(label_w as usize + 1));
        let chart = Chart::new(self.datasets)
            .x_axis(
                Axis::default()
                    .bounds([self.x.bounds.0, self.x.bounds.1])
                    .labels(vec![Line::from(""), Line::from("")])
                    .style(theme.dim()),
            )
            .y_axis(
                Axis::default()
                    .bounds([self.y.bounds.0, self.y.bounds.1])
                    .labels(vec![placeholder.clone(), placeholder])
                    .style(theme.dim()),
            );
        chart.render(chart_area, buf);
        let gx = chart_area.x + label_w + 2;
        let graph = Graph {
            area: Rect::new(
                gx,
                chart_area.y,
                chart_area.right().saturating_sub(gx),
                chart_area.height - 2,
            ),
            x: self.x.bounds,
            y: self.y.bounds,
        };
        let g = graph.area;
        let grid_style = theme.fg(Color::DarkGray);
        let (hline, vline, cross) = if theme.unicode {
            ("┈", "┊", "┼")
        } else {
            (".", ":", "+")
        };
        let blank = |buf: &Buffer, x: u16, y: u16| buf[(x, y)].symbol() == " ";
        // Light grid on the ticks, in cells no curve uses.
        for (v, _) in &self.y.ticks {
            let r = graph.row(*v);
            if r + 1 == g.bottom() {
                continue; // the zero line is the axis
            }
            for x in g.left()..g.right() {
                // Every other cell, every fourth in ASCII (its dots are coarser).
                let every = if theme.unicode { 2 } else { 4 };
                if blank(buf, x, r) && (x - g.left()).is_multiple_of(every) {
                    buf[(x, r)].set_symbol(hline).set_style(grid_style);
                }
            }
        }
        for (v, _) in &self.x.ticks {
            let c = graph.column(*v);
            if c == g.left() {
                continue;
            }
            for y in g.top()..g.bottom() {
                if blank(buf, c, y) {
                    buf[(c, y)].set_symbol(vline).set_style(grid_style);
                } else if buf[(c, y)].symbol() == hline {
                    buf[(c, y)].set_symbol(cross);
                }
            }
        }
        // Cursor: a bright line through the cells no curve uses.
        if let Some(cx) = self.cursor.filter(|c| {
            let (lo, hi) = self.x.bounds;
            (lo.min(hi)..=lo.max(hi)).contains(c)
        }) {
            let c = graph.column(cx);
            let style = theme.fg(Color::White).add_modifier(Modifier::BOLD);
            for y in g.top()..g.bottom() {
                let s = buf[(c, y)].symbol();
                if s == " " || s == hline || s == vline || s == cross {
                    buf[(c, y)]
                        .set_symbol(if theme.unicode { "│" } else { "|" })
                        .set_style(style);
                }
            }
        }
        // Tick labels: y right-aligned left of the axis, x centred under their column, the
        // titles at the top left and the bottom right.
        let label_style = theme.dim();
        for (v, text) in &self.y.ticks {
            let r = graph.row(*v);
            let w = text.chars().count() as u16;
            let x = chart_area.x + label_w.saturating_sub(w);
            buf.set_string(x, r, text, label_style);
        }
        let label_row = chart_area.bottom() - 1;
        let x_title = &self.x.title;
        let title_w = x_title.chars().count() as u16;
        let title_x = area.right().saturating_sub(title_w);
        let mut free_from = area.x;
        for (v, text) in &self.x.ticks {
            let w = text.chars().count() as u16;
            let c = graph.column(*v);
            let x = c.saturating_sub(w / 2).max(area.x);
            if x < free_from || x + w + 1 > title_x {
                continue;
            }
            buf.set_string(x, label_row, text, label_style);
            free_from = x + w + 1;
        }
        buf.set_string(title_x, label_row, x_title, Style::new());
        Some(graph)
    }
}
