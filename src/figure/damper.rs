//! The damper curve's figure: the tuned peak against the parameter (stable and unstable peaks
//! told apart, the optimum marked, the free and fully stuck limits as dashed asymptotes, the
//! mistuned wheels' mean, 95th percentile and largest peak beside it, the folds of the peak
//! curve as triangles), and the peak's frequency against the parameter.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::mistuning::{axes, header, legend, panel};
use super::{Format, err, series_colour};
use crate::report::damper::DamperCurve;

/// A damper curve as a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct DamperFigure {
    /// Title line.
    pub title: String,
    /// Second line (the wheel and the answer).
    pub subtitle: String,
    /// The parameter's key and unit.
    pub key: String,
    /// Its unit ("" for none).
    pub unit: String,
    /// The curve.
    pub curve: DamperCurve,
}

/// One statistic of the mistuned samples' AF.
type Statistic = fn(&crate::report::mistuning::Summary) -> f64;

const PANEL_W: u32 = 560;
const H: u32 = 480;
const FREE: RGBColor = RGBColor(90, 90, 90);
const STUCK: RGBColor = RGBColor(0, 0, 0);
const UNSTABLE: RGBColor = RGBColor(200, 30, 30);
const FOLD: RGBColor = RGBColor(120, 40, 160);

impl super::Drawing for DamperFigure {
    fn size(&self) -> (u32, u32) {
        (20 + 2 * PANEL_W, H)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw(root, self)
    }
}

/// Renders the figure as SVG or PNG bytes.
pub fn render_damper(fig: &DamperFigure, format: Format) -> Result<Vec<u8>, String> {
    super::render_drawing(fig, format)
}

/// A range padded by 5 % (and made non-empty).
fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let span = (hi - lo).max(1e-12 * hi.abs().max(1.0));
    (lo - 0.05 * span)..(hi + 0.05 * span)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &DamperFigure,
) -> Result<(), String> {
    header(root, &fig.title, &fig.subtitle)?;
    let body = root.margin(52, 0, 10, 10);
    let areas = body.split_evenly((1, 2));
    let c = &fig.curve;
    let mm = |m: f64| m * 1e3;
    let xs: Vec<f64> = c.points.iter().map(|p| p.value).collect();
    let (x0, x1) = (xs[0], xs[xs.len() - 1]);
    let x_desc = match fig.unit.as_str() {
        "" => fig.key.clone(),
        u => format!("{} [{u}]", fig.key),
    };
    // Everything the peak panel draws, for its range.
    let mut ys: Vec<f64> = c.points.iter().map(|p| mm(p.peak.peak_m)).collect();
    for p in &c.points {
        if let Some(s) = &p.mistuned {
            ys.push(mm(s.max * p.peak.peak_m));
        }
    }
    if let Some(l) = &c.limits {
        ys.extend([mm(l.free.peak_m), mm(l.stuck.peak_m)]);
    }
    // The peaks from 0 up.
    let yhi = ys.iter().copied().fold(0.0, f64::max);
    let mut chart = panel(
        &areas[0],
        "resonance peak (largest blade amplitude over the band)",
        padded(x0, x1),
        padded(0.0, yhi),
    )?;
    axes(&mut chart, (&x_desc, 2), ("peak [mm]", 2))?;
    if let Some(l) = &c.limits {
        for (y, colour, label) in [
            (mm(l.free.peak_m), FREE, "free, Ft = 0"),
            (mm(l.stuck.peak_m), STUCK, "fully stuck"),
        ] {
            chart
                .draw_series(DashedLineSeries::new(
                    [(x0, y), (x1, y)],
                    6,
                    4,
                    colour.stroke_width(2),
                ))
                .map_err(err)?
                .label(format!("{label}: {y:.3} mm"))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                });
        }
    }
    let stats: [(&str, Statistic, usize); 3] = [
        ("mistuned mean", |s| s.mean, 1),
        ("mistuned p95", |s| s.p95, 2),
        ("mistuned max", |s| s.max, 3),
    ];
    for (label, f, colour) in stats {
        let line: Vec<(f64, f64)> = (c.points.iter())
            .filter_map(|p| {
                p.mistuned
                    .as_ref()
                    .map(|s| (p.value, mm(f(s) * p.peak.peak_m)))
            })
            .collect();
        if line.is_empty() {
            continue;
        }
        let colour = series_colour(colour);
        chart
            .draw_series(LineSeries::new(line, colour.stroke_width(2)))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
    }
    let tuned: Vec<(f64, f64)> = c
        .points
        .iter()
        .map(|p| (p.value, mm(p.peak.peak_m)))
        .collect();
    let colour = series_colour(0);
    chart
        .draw_series(LineSeries::new(tuned, colour.stroke_width(2)))
        .map_err(err)?
        .label("tuned peak")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
    chart
        .draw_series(c.points.iter().map(|p| {
            let at = (p.value, mm(p.peak.peak_m));
            match p.peak.verdict.stable {
                Some(false) => Cross::new(at, 5, UNSTABLE.stroke_width(2)).into_dyn(),
                _ => Circle::new(at, 3, colour.filled()).into_dyn(),
            }
        }))
        .map_err(err)?;
    let o = &c.optimum;
    chart
        .draw_series(std::iter::once(Circle::new(
            (o.value, mm(o.peak.peak_m)),
            7,
            BLACK.stroke_width(2),
        )))
        .map_err(err)?
        .label(format!(
            "optimum {} = {}: {:.3} mm",
            fig.key,
            crate::preset::trim_num(o.value),
            mm(o.peak.peak_m)
        ))
        .legend(|(x, y)| Circle::new((x + 9, y), 5, BLACK.stroke_width(2)));
    if !c.folds.is_empty() {
        chart
            .draw_series(
                c.folds
                    .iter()
                    .map(|f| TriangleMarker::new((f.value, mm(f.peak_m)), 6, FOLD.stroke_width(2))),
            )
            .map_err(err)?
            .label("fold: a maximum appears or ends")
            .legend(|(x, y)| TriangleMarker::new((x + 9, y), 5, FOLD.stroke_width(2)));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    // The peak's frequency.
    let fs: Vec<(f64, f64)> = c.points.iter().map(|p| (p.value, p.peak.f_hz)).collect();
    let (flo, fhi) = (fs.iter().map(|p| p.1))
        .chain(c.folds.iter().map(|f| f.f_hz))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
    // Enough decimals that neighbouring ticks differ (about ten ticks over the span).
    let decimals = (1.0 - ((fhi - flo).max(1e-9) / 10.0).log10().floor()).clamp(2.0, 8.0) as usize;
    let mut freq = panel(
        &areas[1],
        "frequency of the peak",
        padded(x0, x1),
        padded(flo, fhi),
    )?;
    axes(&mut freq, (&x_desc, 2), ("f [Hz]", decimals))?;
    freq.draw_series(LineSeries::new(fs.clone(), colour.stroke_width(2)))
        .map_err(err)?;
    freq.draw_series(fs.iter().map(|&at| Circle::new(at, 3, colour.filled())))
        .map_err(err)?;
    freq.draw_series(
        c.folds
            .iter()
            .map(|f| TriangleMarker::new((f.value, f.f_hz), 6, FOLD.stroke_width(2))),
    )
    .map_err(err)?;
    Ok(())
}
