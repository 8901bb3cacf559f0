//! The interference diagrams' figures: the ZZENF (natural frequency against nodal diameter,
//! free and stuck families, the engine orders' zig-zag at one speed) and the Campbell diagram
//! (natural frequencies against rotor speed, the engine-order rays, the resonances circled).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::mistuning::{axes, header, legend, panel};
use super::{Format, err, series_colour};
use crate::report::interference::{Crossing, Family, Mode, aliased_nd, excitation_hz};

/// A ZZENF diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct ZzenfFigure {
    /// Title line.
    pub title: String,
    /// Second line (the wheel).
    pub subtitle: String,
    /// Blades N.
    pub blades: usize,
    /// The modes.
    pub modes: Vec<Mode>,
    /// The speed of the engine-order zig-zag [1/min] and its highest order, if drawn.
    pub zigzag: Option<(f64, u64)>,
}

/// A Campbell diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellFigure {
    /// Title line.
    pub title: String,
    /// Second line (the wheel).
    pub subtitle: String,
    /// The speeds [1/min].
    pub speeds: Vec<f64>,
    /// The modes at each speed.
    pub modes: Vec<Vec<Mode>>,
    /// The highest engine order drawn.
    pub eo_max: u64,
    /// The resonances.
    pub crossings: Vec<Crossing>,
}

const W: u32 = 900;
const H: u32 = 560;
const RAY: RGBColor = RGBColor(150, 150, 150);

impl super::Drawing for ZzenfFigure {
    fn size(&self) -> (u32, u32) {
        (W, H)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_zzenf(root, self)
    }
}

impl super::Drawing for CampbellFigure {
    fn size(&self) -> (u32, u32) {
        (W, H)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_campbell(root, self)
    }
}

/// Renders a ZZENF or Campbell figure as SVG or PNG bytes.
pub fn render(fig: &impl super::Drawing, format: Format) -> Result<Vec<u8>, String> {
    super::render_drawing(fig, format)
}

/// The range of the frequencies `f` [Hz], padded.
fn f_range(f: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = f.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
        (a.min(f), b.max(f))
    });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = 0.06 * (hi - lo).max(1e-3 * hi.abs().max(1.0));
    (lo - pad).max(0.0)..hi + pad
}

/// The families' colours: free first.
fn colour(family: Family) -> RGBColor {
    match family {
        Family::Free => series_colour(0),
        Family::Stuck => series_colour(1),
    }
}

fn draw_zzenf<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &ZzenfFigure,
) -> Result<(), String> {
    header(root, &fig.title, &fig.subtitle)?;
    let area = root.margin(52, 0, 10, 10);
    let half = fig.blades / 2;
    let zig: Vec<(f64, f64)> = match fig.zigzag {
        Some((rpm, eo_max)) => (0..=eo_max)
            .map(|e| (aliased_nd(e, fig.blades) as f64, excitation_hz(e, rpm)))
            .collect(),
        None => Vec::new(),
    };
    // Zoomed on the modes (the zig-zag crosses it where an order is resonant): the orders' own
    // range would flatten the families into one line.
    let range = f_range(fig.modes.iter().map(|m| m.f_hz));
    let mut chart = panel(
        &area,
        "natural frequency per nodal diameter",
        -0.5..half as f64 + 0.5,
        range.clone(),
    )?;
    axes(&mut chart, ("nodal diameter n", 0), ("f [Hz]", 2))?;
    for family in Family::BOTH {
        let c = colour(family);
        let orders = (fig.modes.iter())
            .filter(|m| m.family == family)
            .map(|m| m.index + 1)
            .max()
            .unwrap_or(0);
        for index in 0..orders {
            let line: Vec<(f64, f64)> = (fig.modes.iter())
                .filter(|m| m.family == family && m.index == index)
                .map(|m| (m.nd as f64, m.f_hz))
                .collect();
            let series = chart
                .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
                .map_err(err)?;
            if index == 0 {
                series
                    .label(format!("contacts {}", family.name()))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], c.stroke_width(2))
                    });
            }
            chart
                .draw_series(line.iter().map(|&at| Circle::new(at, 3, c.filled())))
                .map_err(err)?;
        }
    }
    if let Some((rpm, eo_max)) = fig.zigzag {
        chart
            .draw_series(LineSeries::new(zig, RAY.stroke_width(1)))
            .map_err(err)?
            .label(format!("engine orders 0 … {eo_max} at {rpm} rpm"))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], RAY.stroke_width(1)));
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

fn draw_campbell<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &CampbellFigure,
) -> Result<(), String> {
    header(root, &fig.title, &fig.subtitle)?;
    let area = root.margin(52, 0, 10, 10);
    let (s0, s1) = (fig.speeds[0], fig.speeds[fig.speeds.len() - 1]);
    let range = f_range(fig.modes.iter().flatten().map(|m| m.f_hz));
    let mut chart = panel(
        &area,
        "natural frequencies against rotor speed, engine-order rays",
        s0..s1,
        range.clone(),
    )?;
    axes(&mut chart, ("rotor speed [1/min]", 0), ("f [Hz]", 2))?;
    // Engine-order rays, clipped to the frequency range.
    for e in 1..=fig.eo_max {
        let top = range.end * 60.0 / e as f64;
        let end = s1.min(top);
        if end <= s0 {
            continue;
        }
        chart
            .draw_series(LineSeries::new(
                [(s0, excitation_hz(e, s0)), (end, excitation_hz(e, end))],
                RAY.stroke_width(1),
            ))
            .map_err(err)?;
    }
    let first = &fig.modes[0];
    for family in Family::BOTH {
        let c = colour(family);
        let mut labelled = false;
        for m in first.iter().filter(|m| m.family == family) {
            let line: Vec<(f64, f64)> = (fig.speeds.iter().zip(&fig.modes))
                .filter_map(|(&rpm, at)| {
                    at.iter()
                        .find(|x| x.family == family && x.nd == m.nd && x.index == m.index)
                        .map(|x| (rpm, x.f_hz))
                })
                .collect();
            let series = chart
                .draw_series(LineSeries::new(line, c.stroke_width(1)))
                .map_err(err)?;
            if !labelled {
                series
                    .label(format!("contacts {} (every nodal diameter)", family.name()))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], c.stroke_width(2))
                    });
                labelled = true;
            }
        }
    }
    chart
        .draw_series(
            fig.crossings
                .iter()
                .map(|x| Circle::new((x.rpm, x.f_hz), 5, colour(x.family).stroke_width(2))),
        )
        .map_err(err)?
        .label("resonance: an order meets its own diameter")
        .legend(|(x, y)| Circle::new((x + 9, y), 5, BLACK.stroke_width(2)));
    legend(&mut chart, SeriesLabelPosition::UpperLeft)
}
