//! The nonlinear mode's figure: its backbone (the largest blade amplitude against the
//! frequency) over the forced response curve, with the synthesised and the full balance's
//! peaks marked; and its modal damping ratio and frequency against the amplitude.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::mistuning::{axes, header, legend, panel};
use super::{FONT_FAMILY, Format, err, series_colour};
use crate::report::modes::{Modes, blade_peak};

/// A backbone figure.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesFigure {
    /// Title line.
    pub title: String,
    /// Second line (the wheel and the answer).
    pub subtitle: String,
    /// The mode, its synthesis and the forced peak.
    pub modes: Modes,
    /// The forced response curve: (f [Hz], largest blade amplitude [m]) in continuation order.
    pub forced: Vec<(f64, f64)>,
}

const PANEL_W: u32 = 560;
const H: u32 = 480;

impl super::Drawing for ModesFigure {
    fn size(&self) -> (u32, u32) {
        (20 + 2 * PANEL_W, H)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw(root, self)
    }
}

/// Renders the figure as SVG or PNG bytes.
pub fn render_modes(fig: &ModesFigure, format: Format) -> Result<Vec<u8>, String> {
    super::render_drawing(fig, format)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &ModesFigure,
) -> Result<(), String> {
    header(root, &fig.title, &fig.subtitle)?;
    let body = root.margin(52, 0, 10, 10);
    let areas = body.split_evenly((1, 2));
    let m = &fig.modes;
    let mm = |x: f64| x * 1e3;
    let bone: Vec<(f64, f64)> = (m.backbone.iter())
        .map(|p| (p.f_hz, mm(blade_peak(p, m.blades))))
        .collect();
    let curve: Vec<(f64, f64)> = fig.forced.iter().map(|&(f, a)| (f, mm(a))).collect();
    // The frequency band is the forced curve's; the backbone is shown within it.
    let (f0, f1) = curve
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let top = curve
        .iter()
        .map(|p| p.1)
        .fold(mm(m.forced.peak_m), f64::max)
        * 1.15;
    let mut chart = panel(
        &areas[0],
        "backbone over the forced response",
        f0..f1,
        0.0..top.max(1e-9),
    )?;
    axes(
        &mut chart,
        ("f [Hz]", 2),
        ("largest blade amplitude [mm]", 3),
    )?;
    let c0 = series_colour(0);
    chart
        .draw_series(LineSeries::new(curve, c0.stroke_width(2)))
        .map_err(err)?
        .label("forced response (harmonic balance)")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c0.stroke_width(2)));
    let c1 = series_colour(1);
    let inside: Vec<(f64, f64)> = bone
        .iter()
        .copied()
        .filter(|p| p.0 >= f0 && p.0 <= f1 && p.1 <= top)
        .collect();
    chart
        .draw_series(LineSeries::new(inside, c1.stroke_width(2)))
        .map_err(err)?
        .label("backbone (nonlinear mode)")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c1.stroke_width(2)));
    chart
        .draw_series(std::iter::once(Circle::new(
            (m.forced.f_hz, mm(m.forced.peak_m)),
            6,
            BLACK.stroke_width(2),
        )))
        .map_err(err)?
        .label(format!("forced peak {:.3} mm", mm(m.forced.peak_m)))
        .legend(|(x, y)| Circle::new((x + 9, y), 5, BLACK.stroke_width(2)));
    if let Some(s) = &m.synthesis {
        let c2 = series_colour(2);
        chart
            .draw_series(std::iter::once(Cross::new(
                (s.f_hz, mm(s.peak_m)),
                7,
                c2.stroke_width(2),
            )))
            .map_err(err)?
            .label(format!("from the mode {:.3} mm", mm(s.peak_m)))
            .legend(move |(x, y)| Cross::new((x + 9, y), 5, c2.stroke_width(2)));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    // ζ against the amplitude, on a log axis.
    let pts: Vec<(f64, f64)> = (m.backbone.iter())
        .map(|p| (mm(blade_peak(p, m.blades)), p.zeta))
        .filter(|p| p.0 > 0.0)
        .collect();
    let (a0, a1) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let (a0, a1) = if a0.is_finite() && a1 > a0 {
        (a0, a1)
    } else {
        (1e-3, 1.0)
    };
    let z1 = pts.iter().map(|p| p.1).fold(0.0, f64::max) * 1.1;
    let mut zc = ChartBuilder::on(&areas[1])
        .caption(
            "modal damping ratio against the amplitude",
            (FONT_FAMILY, 14),
        )
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(56)
        .build_cartesian_2d((a0..a1).log_scale(), 0.0..z1.max(1e-12))
        .map_err(err)?;
    zc.configure_mesh()
        .x_desc("largest blade amplitude [mm]")
        .y_desc("zeta")
        .label_style((FONT_FAMILY, 11))
        .axis_desc_style((FONT_FAMILY, 12))
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.1e}"))
        .draw()
        .map_err(err)?;
    zc.draw_series(LineSeries::new(pts.clone(), c1.stroke_width(2)))
        .map_err(err)?;
    zc.draw_series(pts.iter().map(|&p| Circle::new(p, 2, c1.filled())))
        .map_err(err)?;
    Ok(())
}
