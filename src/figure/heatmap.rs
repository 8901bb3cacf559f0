//! Heat maps of a response's peak amplitude over a grid of two parameters.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{FONT_FAMILY, Format, err};

/// A grid of values to draw: `panels[k].1[iy * xs.len() + ix]` is the value at (xs[ix], ys[iy]).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Title line.
    pub title: String,
    /// Second line (fixed parameters).
    pub subtitle: String,
    /// Caption of the x axis.
    pub x_desc: String,
    /// Caption of the y axis.
    pub y_desc: String,
    /// Grid values along x.
    pub xs: Vec<f64>,
    /// Grid values along y.
    pub ys: Vec<f64>,
    /// (caption, values in mm) per panel.
    pub panels: Vec<(String, Vec<f64>)>,
}

const PANEL_W: u32 = 470;
const H: u32 = 500;

impl HeatMap {
    /// Image size (width, height) in pixels.
    pub fn size(&self) -> (u32, u32) {
        (20 + PANEL_W * self.panels.len().max(1) as u32, H)
    }
}

/// A perceptually ordered colour scale (viridis by its anchor colours), t in [0, 1].
pub fn colour_scale(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let u = x - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * u).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

impl super::Drawing for HeatMap {
    fn size(&self) -> (u32, u32) {
        HeatMap::size(self)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw(root, self)
    }
}

/// Renders the heat map as SVG or PNG bytes.
pub fn render(map: &HeatMap, format: Format) -> Result<Vec<u8>, String> {
    super::render_drawing(map, format)
}

/// A tick's shortest text: at most six decimals, no trailing zeros ("1000", "0.15", "2.5").
pub fn tick_text(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Whether an axis's grid values are whole numbers at least 1 apart (eo, blades, a kc of
/// hundreds): its ticks are then whole numbers too.
fn whole_numbers(v: &[f64]) -> bool {
    v.iter().all(|x| x.fract() == 0.0) && v.windows(2).all(|w| (w[1] - w[0]).abs() >= 1.0)
}

/// A tick's text on an axis: blank between the whole numbers of a whole-number axis.
fn axis_tick(v: f64, whole: bool) -> String {
    if whole && (v - v.round()).abs() > 1e-9 {
        String::new()
    } else {
        tick_text(v)
    }
}

fn edges(v: &[f64]) -> Vec<f64> {
    // Cell edges half-way between grid values; a single value gets a unit-wide cell.
    match v.len() {
        0 => vec![0.0, 1.0],
        1 => vec![v[0] - 0.5, v[0] + 0.5],
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(v[0] - (v[1] - v[0]) / 2.0);
            for i in 0..n - 1 {
                e.push((v[i] + v[i + 1]) / 2.0);
            }
            e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
            e
        }
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, map: &HeatMap) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    root.draw(&Text::new(
        map.title.clone(),
        (16, 8),
        (FONT_FAMILY, 18).into_font().color(&BLACK),
    ))
    .map_err(err)?;
    root.draw(&Text::new(
        map.subtitle.clone(),
        (16, 32),
        (FONT_FAMILY, 12).into_font().color(&RGBColor(60, 60, 60)),
    ))
    .map_err(err)?;
    let body = root.margin(52, 0, 10, 10);
    let areas = body.split_evenly((1, map.panels.len().max(1)));
    let (xe, ye) = (edges(&map.xs), edges(&map.ys));
    let (x_whole, y_whole) = (whole_numbers(&map.xs), whole_numbers(&map.ys));
    let nx = map.xs.len();
    for ((caption, values), area) in map.panels.iter().zip(areas.iter()) {
        let (plot, bar) = area.split_horizontally(PANEL_W - 70);
        let (lo, hi) = values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let span = if hi > lo { hi - lo } else { 1.0 };
        // About as many ticks as grid values (at most 6 along x, 10 along y), at round values,
        // each in its shortest text; the label area as wide as the longest grid value's.
        let y_label_w = map
            .ys
            .iter()
            .map(|&v| tick_text(v).len())
            .max()
            .unwrap_or(1);
        let mut chart = ChartBuilder::on(&plot)
            .caption(caption, (FONT_FAMILY, 14))
            .margin(6)
            .x_label_area_size(40)
            .y_label_area_size(30 + 7 * y_label_w as u32)
            .build_cartesian_2d(xe[0]..xe[nx], ye[0]..ye[map.ys.len()])
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(map.x_desc.clone())
            .y_desc(map.y_desc.clone())
            .label_style((FONT_FAMILY, 11))
            .axis_desc_style((FONT_FAMILY, 12))
            .x_labels(nx.clamp(2, 6))
            .y_labels(map.ys.len().clamp(2, 10))
            .x_label_formatter(&|x| axis_tick(*x, x_whole))
            .y_label_formatter(&|y| axis_tick(*y, y_whole))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(values.iter().enumerate().map(|(idx, &v)| {
                let (ix, iy) = (idx % nx, idx / nx);
                Rectangle::new(
                    [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                    colour_scale((v - lo) / span).filled(),
                )
            }))
            .map_err(err)?;
        // Colour bar with its range, labelled on its right, its unit on top.
        let mut cb = ChartBuilder::on(&bar)
            .caption("mm", (FONT_FAMILY, 11))
            .margin_top(12)
            .margin_bottom(44)
            .margin_right(2)
            .right_y_label_area_size(38)
            .build_cartesian_2d(0.0..1.0, lo..lo + span)
            .map_err(err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(5)
            .label_style((FONT_FAMILY, 10))
            .y_label_formatter(&|y| tick_text(*y))
            .draw()
            .map_err(err)?;
        let steps = 64;
        cb.draw_series((0..steps).map(|i| {
            let a = lo + span * i as f64 / steps as f64;
            let b = lo + span * (i + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                colour_scale((i as f64 + 0.5) / steps as f64).filled(),
            )
        }))
        .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_print_as_short_as_their_value() {
        assert_eq!(tick_text(1000.0), "1000");
        assert_eq!(tick_text(0.15000000000000002), "0.15");
        assert_eq!(tick_text(2.5), "2.5");
        assert_eq!(tick_text(-0.0000001), "0");
        assert_eq!(tick_text(112.125), "112.125");
    }
}
