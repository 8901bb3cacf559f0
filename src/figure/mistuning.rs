//! Figures of the mistuning study: the distribution of amplification factors (histogram and
//! empirical CDF, with the tuned level 1 and Whitehead's bound marked), and AF statistics
//! against the mistuning strength (a panel per family: linear and with friction).

use std::borrow::Cow;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{FONT_FAMILY, Format, err, series_colour};

/// The AF distribution of one study.
#[derive(Debug, Clone, PartialEq)]
pub struct AfFigure {
    /// Title line.
    pub title: String,
    /// Second line (the wheel and the summary).
    pub subtitle: String,
    /// The samples' amplification factors.
    pub af: Vec<f64>,
    /// Whitehead's bound ½(1 + √N).
    pub whitehead: f64,
}

/// One curve of a strength figure: a statistic of AF against the mistuning strength.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthLine {
    /// Legend label.
    pub label: String,
    /// Colour index (one per kc).
    pub colour: usize,
    /// Dashed (the upper percentile) or solid (the mean).
    pub dashed: bool,
    /// (mistuning, AF) points.
    pub points: Vec<(f64, f64)>,
}

/// AF statistics against the mistuning strength, a panel per family.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthFigure {
    /// Title line.
    pub title: String,
    /// Second line.
    pub subtitle: String,
    /// (caption, curves) per panel.
    pub panels: Vec<(String, Vec<StrengthLine>)>,
    /// Whitehead's bound ½(1 + √N).
    pub whitehead: f64,
}

const PANEL_W: u32 = 520;
const H: u32 = 460;

impl super::Drawing for AfFigure {
    fn size(&self) -> (u32, u32) {
        (20 + 2 * PANEL_W, H)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_af(root, self)
    }
}

impl super::Drawing for StrengthFigure {
    fn size(&self) -> (u32, u32) {
        (20 + PANEL_W * self.panels.len().max(1) as u32, H)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_strength(root, self)
    }
}

/// Renders the AF distribution as SVG or PNG bytes.
pub fn render_af(fig: &AfFigure, format: Format) -> Result<Vec<u8>, String> {
    super::render_drawing(fig, format)
}

/// Renders the strength figure as SVG or PNG bytes.
pub fn render_strength(fig: &StrengthFigure, format: Format) -> Result<Vec<u8>, String> {
    super::render_drawing(fig, format)
}

pub(super) fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    root.draw(&Text::new(
        title.to_string(),
        (16, 8),
        (FONT_FAMILY, 18).into_font().color(&BLACK),
    ))
    .map_err(err)?;
    root.draw(&Text::new(
        subtitle.to_string(),
        (16, 32),
        (FONT_FAMILY, 12).into_font().color(&RGBColor(60, 60, 60)),
    ))
    .map_err(err)
}

/// Bins of a histogram of `values` over [lo, hi] (values outside go to the end bins): about
/// 2·√n, between 5 and 60.
pub fn histogram(values: &[f64], lo: f64, hi: f64) -> Vec<usize> {
    let bins = ((2.0 * (values.len() as f64).sqrt()).round() as usize).clamp(5, 60);
    let mut counts = vec![0; bins];
    let width = (hi - lo) / bins as f64;
    for &v in values {
        if v.is_finite() && width > 0.0 {
            let i = (((v - lo) / width).floor() as isize).clamp(0, bins as isize - 1) as usize;
            counts[i] += 1;
        }
    }
    counts
}

/// A chart's coordinates: f64 on both axes.
pub(super) type Coords = Cartesian2d<RangedCoordf64, RangedCoordf64>;

/// A captioned panel over x and y ranges.
pub(super) fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<ChartContext<'a, DB, Coords>, String> {
    ChartBuilder::on(area)
        .caption(caption, (FONT_FAMILY, 14))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(48)
        .build_cartesian_2d(x, y)
        .map_err(err)
}

/// A panel's axes: captions and labels with `xd` and `yd` decimals.
pub(super) fn axes<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Coords>,
    (x_desc, xd): (&str, usize),
    (y_desc, yd): (&str, usize),
) -> Result<(), String> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT_FAMILY, 11))
        .axis_desc_style((FONT_FAMILY, 12))
        .x_label_formatter(&|x| format!("{x:.xd$}"))
        .y_label_formatter(&|y| format!("{y:.yd$}"))
        .draw()
        .map_err(err)
}

/// The legend of a panel's labelled series.
pub(super) fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Coords>,
    at: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(at)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font((FONT_FAMILY, 11))
        .draw()
        .map_err(err)
}

const TUNED: RGBColor = RGBColor(90, 90, 90);
const BOUND: RGBColor = RGBColor(0, 0, 0);

/// Most steps the AF figure's empirical CDF draws.
const CDF_STEPS: usize = 2000;

fn draw_af<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &AfFigure,
) -> Result<(), String> {
    header(root, &fig.title, &fig.subtitle)?;
    let body = root.margin(52, 0, 10, 10);
    let areas = body.split_evenly((1, 2));
    // The samples as given where they are all finite (a study's millions, not copied).
    let finite: Cow<[f64]> = if fig.af.iter().all(|v| v.is_finite()) {
        Cow::Borrowed(&fig.af)
    } else {
        Cow::Owned(fig.af.iter().copied().filter(|v| v.is_finite()).collect())
    };
    let (amin, amax) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    // The axis holds the samples, the tuned level and Whitehead's bound.
    let (lo, hi) = if amin.is_finite() {
        (amin.min(1.0), amax.max(fig.whitehead))
    } else {
        (0.0, fig.whitehead.max(2.0))
    };
    let pad = 0.04 * (hi - lo).max(0.05);
    let (lo, hi) = ((lo - pad).max(0.0), hi + pad);
    // Bins over the samples' own range (the axis runs on to the bound).
    let (blo, bhi) = if amin.is_finite() && amax > amin {
        (amin, amax)
    } else {
        let a = if amin.is_finite() { amin } else { 1.0 };
        (a - 0.005, a + 0.005)
    };
    let counts = histogram(&finite, blo, bhi);
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
    let width = (bhi - blo) / counts.len() as f64;
    let caption = format!("histogram of AF ({} samples)", finite.len());
    let mut chart = panel(&areas[0], &caption, lo..hi, 0.0..top)?;
    axes(
        &mut chart,
        ("amplification factor AF = peak / tuned peak", 2),
        ("samples", 0),
    )?;
    chart
        .draw_series(counts.iter().enumerate().map(|(i, &c)| {
            let x0 = blo + width * i as f64;
            Rectangle::new(
                [(x0, 0.0), (x0 + width, c as f64)],
                series_colour(0).mix(0.75).filled(),
            )
        }))
        .map_err(err)?;
    marks(&mut chart, fig.whitehead, (0.0, top))?;
    // Empirical CDF: a step at every sample, or at every k-th of many (CDF_STEPS at most:
    // exact at those ranks, finer than the figure's pixels).
    let sorted: Cow<[f64]> = if finite.is_sorted_by(|a, b| a <= b) {
        Cow::Borrowed(&finite)
    } else {
        let mut v = finite.to_vec();
        v.sort_by(f64::total_cmp);
        Cow::Owned(v)
    };
    let n = sorted.len().max(1) as f64;
    let stride = sorted.len().div_ceil(CDF_STEPS).max(1);
    let mut cdf = panel(&areas[1], "empirical CDF of AF", lo..hi, 0.0..1.0)?;
    axes(
        &mut cdf,
        ("amplification factor AF", 2),
        ("share of samples with AF <= x", 1),
    )?;
    let mut steps = vec![(lo, 0.0)];
    for i in (0..sorted.len()).step_by(stride) {
        let v = sorted[i];
        steps.push((v, i as f64 / n));
        steps.push((v, (i + stride).min(sorted.len()) as f64 / n));
    }
    steps.push((hi, if sorted.is_empty() { 0.0 } else { 1.0 }));
    cdf.draw_series(LineSeries::new(steps, series_colour(0).stroke_width(2)))
        .map_err(err)?;
    marks(&mut cdf, fig.whitehead, (0.0, 1.0))?;
    legend(&mut cdf, SeriesLabelPosition::LowerRight)
}

/// The vertical marks AF = 1 (tuned) and Whitehead's bound, with legend entries.
fn marks<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    whitehead: f64,
    (y0, y1): (f64, f64),
) -> Result<(), String> {
    chart
        .draw_series(DashedLineSeries::new(
            [(1.0, y0), (1.0, y1)],
            6,
            4,
            TUNED.stroke_width(2),
        ))
        .map_err(err)?
        .label("tuned, AF = 1")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], TUNED.stroke_width(2)));
    chart
        .draw_series(DashedLineSeries::new(
            [(whitehead, y0), (whitehead, y1)],
            6,
            4,
            BOUND.stroke_width(2),
        ))
        .map_err(err)?
        .label(format!("Whitehead (1 + sqrt N)/2 = {whitehead:.3}"))
        .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BOUND.stroke_width(2)));
    Ok(())
}

fn draw_strength<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &StrengthFigure,
) -> Result<(), String> {
    header(root, &fig.title, &fig.subtitle)?;
    let body = root.margin(52, 0, 10, 10);
    let areas = body.split_evenly((1, fig.panels.len().max(1)));
    let all: Vec<(f64, f64)> = fig
        .panels
        .iter()
        .flat_map(|(_, ls)| ls.iter().flat_map(|l| l.points.iter().copied()))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let xmax = all.iter().map(|p| p.0).fold(0.0, f64::max).max(1e-6);
    let ymax = all.iter().map(|p| p.1).fold(fig.whitehead, f64::max) * 1.05;
    let ymin = all.iter().map(|p| p.1).fold(1.0, f64::min).min(1.0) * 0.95;
    for ((caption, lines), area) in fig.panels.iter().zip(areas.iter()) {
        let mut chart = panel(area, caption, 0.0..xmax * 1.02, ymin..ymax)?;
        axes(
            &mut chart,
            (
                "mistuning (standard deviation of the stiffness deviations)",
                3,
            ),
            ("amplification factor AF", 2),
        )?;
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, fig.whitehead), (xmax * 1.02, fig.whitehead)],
                6,
                4,
                BOUND.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!("Whitehead {:.3}", fig.whitehead))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BOUND.stroke_width(2)));
        for l in lines {
            let colour = series_colour(l.colour);
            let pts: Vec<(f64, f64)> = l
                .points
                .iter()
                .copied()
                .filter(|p| p.1.is_finite())
                .collect();
            let style = colour.stroke_width(2);
            let drawn = if l.dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts.clone(), 5, 4, style))
                    .map_err(err)?
            } else {
                chart
                    .draw_series(LineSeries::new(pts.clone(), style))
                    .map_err(err)?
            };
            drawn.label(l.label.clone()).legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
            });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(err)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_histogram_counts_every_sample_once() {
        let v: Vec<f64> = (0..100).map(|i| 1.0 + i as f64 / 100.0).collect();
        let c = histogram(&v, 0.9, 2.1);
        assert_eq!(c.len(), 20);
        assert_eq!(c.iter().sum::<usize>(), 100);
    }

    #[test]
    fn the_af_figure_marks_the_tuned_level_and_whiteheads_bound() {
        let fig = AfFigure {
            title: "t".into(),
            subtitle: "s".into(),
            af: vec![1.0, 1.1, 1.3, 0.95, 1.2],
            whitehead: 2.949,
        };
        let svg = String::from_utf8(render_af(&fig, Format::Svg).unwrap()).unwrap();
        assert!(svg.contains("Whitehead (1 + sqrt N)/2 = 2.949"), "{svg}");
        assert!(svg.contains("tuned, AF = 1"));
        assert!(svg.contains("histogram of AF (5 samples)"));
    }

    #[test]
    fn the_cdf_of_many_samples_draws_at_most_its_steps_and_all_of_few() {
        let points = |n: usize| {
            let fig = AfFigure {
                title: "t".into(),
                subtitle: "s".into(),
                af: (0..n).map(|i| 1.0 + (i % 997) as f64 / 2000.0).collect(),
                whitehead: 2.949,
            };
            let svg = String::from_utf8(render_af(&fig, Format::Svg).unwrap()).unwrap();
            // The longest polyline is the CDF's.
            svg.split("points=\"")
                .skip(1)
                .map(|p| p.split('"').next().unwrap().split_whitespace().count())
                .max()
                .unwrap()
        };
        // Few samples: a step at each (two points a sample, and the two ends).
        assert_eq!(points(300), 2 * 300 + 2);
        // A hundred thousand: CDF_STEPS steps, not a point per sample.
        let many = points(100_000);
        assert!(many <= 2 * CDF_STEPS + 2, "{many}");
        assert!(many >= CDF_STEPS, "{many}");
    }
}
