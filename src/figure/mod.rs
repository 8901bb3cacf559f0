//! Figures: a preset's family drawn the way the paper draws it (one panel per response,
//! frequency in Hz across, amplitude in mm up, one curve per family member) and heat maps of
//! peak amplitudes over a parameter grid. SVG or PNG. Text is laid out with the embedded DejaVu
//! Sans; a PNG is drawn with it (through [`text::GlyphText`]), so it looks the same on any
//! machine; an SVG keeps its text as `<text>` elements in the viewer's sans-serif (the font
//! is not embedded in the file: it would add about 1 MB to every figure).

pub mod damper;
pub mod heatmap;
pub mod interference;
pub mod mistuning;
pub mod modes;
pub mod text;

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::model::channel::Channels;
use crate::model::params::Params;
use crate::model::topology;
use crate::preset::{Preset, trim_num};
use crate::sim::PeriodPoint;
use crate::sim::hb::{Bifurcation, HbPoint};

/// DejaVu Sans (Bitstream Vera licence, see assets/fonts/DejaVuSans-LICENSE.txt), built into the
/// binary and registered as plotters' "sans-serif".
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The font family name all text uses.
pub const FONT_FAMILY: &str = "sans-serif";

/// Registers the embedded font with plotters (once per process).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the embedded DejaVuSans.ttf is a valid font"));
    });
}

/// Output format of an image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (text as `<text>` elements, in the viewer's sans-serif).
    Svg,
    /// 8-bit RGB PNG.
    Png,
}

impl Format {
    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }

    /// The format an output file's name asks for: `Ok(None)` for a name without an extension
    /// (or `-`, standard output), an error naming it for an extension that is neither `.svg` nor
    /// `.png` (any case).
    pub fn from_path(path: &Path) -> Result<Option<Format>, String> {
        if path.as_os_str() == "-" {
            return Ok(None);
        }
        let Some(ext) = path.extension() else {
            return Ok(None);
        };
        let ext = ext.to_string_lossy();
        if ext.eq_ignore_ascii_case("svg") {
            Ok(Some(Format::Svg))
        } else if ext.eq_ignore_ascii_case("png") {
            Ok(Some(Format::Png))
        } else {
            Err(format!(
                "--out `{}`: unknown image extension `.{ext}`; figures are .svg or .png",
                path.display()
            ))
        }
    }

    /// The format to write: the `--format` flag and the output's extension must agree; either
    /// alone decides, and SVG is the default. Never a PNG inside a file named .svg.
    pub fn for_output(flag: Option<Format>, out: Option<&Path>) -> Result<Format, String> {
        let by_name = match out {
            Some(p) => Format::from_path(p)?,
            None => None,
        };
        match (flag, by_name) {
            (Some(f), Some(n)) if f != n => Err(format!(
                "--format {} contradicts --out `{}`: give a .{} file, or leave --format out",
                f.extension(),
                out.map(|p| p.display().to_string()).unwrap_or_default(),
                f.extension()
            )),
            (Some(f), _) | (None, Some(f)) => Ok(f),
            (None, None) => Ok(Format::Svg),
        }
    }
}

/// Series colours, in member order (RGB). None of them is a grey, so a pixel of one of these
/// colours in a PNG can only come from that series.
pub const PALETTE: [(u8, u8, u8); 8] = [
    (0x1f, 0x77, 0xb4),
    (0xd6, 0x27, 0x28),
    (0x2c, 0xa0, 0x2c),
    (0xff, 0x7f, 0x0e),
    (0x94, 0x67, 0xbd),
    (0x8c, 0x56, 0x4b),
    (0xe3, 0x77, 0xc2),
    (0x17, 0xbe, 0xcf),
];

/// The colour of series `i`.
pub fn series_colour(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// One curve per panel for one family member.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Frequencies [Hz].
    pub f_hz: Vec<f64>,
    /// Per panel, the amplitude at each frequency [mm].
    pub y_mm: Vec<Vec<f64>>,
    /// The member's steady-state curve, drawn dashed in the same colour (dotted where unstable).
    pub steady: Option<SteadyLine>,
}

/// A steady-state (harmonic-balance) curve in continuation order: it may turn back at folds.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyLine {
    /// Frequencies [Hz].
    pub f_hz: Vec<f64>,
    /// Per panel, the amplitude at each frequency [mm].
    pub y_mm: Vec<Vec<f64>>,
    /// Whether each point is stable.
    pub stable: Vec<bool>,
    /// The located bifurcations: the point's index and what happens there.
    pub bifurcations: Vec<(usize, Bifurcation)>,
}

impl SteadyLine {
    /// The panels' responses of the harmonic-balance `points` (stable where not found
    /// unstable), with their bifurcations.
    pub fn of(base: &Params, points: &[HbPoint]) -> Self {
        let ch = topology::channels(base);
        let mut y_mm: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(points.len())).collect();
        for p in points {
            let r = panel_values(&ch, &p.point);
            for k in 0..3 {
                y_mm[k].push(r[k] * 1e3);
            }
        }
        SteadyLine {
            f_hz: points.iter().map(|p| p.point.f_hz).collect(),
            y_mm,
            stable: points.iter().map(|p| p.stable != Some(false)).collect(),
            bifurcations: (points.iter().enumerate())
                .filter_map(|(i, p)| Some((i, p.bifurcation?)))
                .collect(),
        }
    }

    /// Runs of consecutive points `[i, j]` of one stability (a segment is unstable when either
    /// end is), as (first, last, stable).
    pub fn runs(&self) -> Vec<(usize, usize, bool)> {
        let n = self.f_hz.len();
        let mut out: Vec<(usize, usize, bool)> = Vec::new();
        for i in 0..n.saturating_sub(1) {
            let st = self.stable.get(i).copied().unwrap_or(true)
                && self.stable.get(i + 1).copied().unwrap_or(true);
            match out.last_mut() {
                Some(r) if r.2 == st && r.1 == i => r.1 = i + 1,
                _ => out.push((i, i + 1, st)),
            }
        }
        out
    }
}

/// The colour of bifurcation markers (black: they sit on every series' colour).
const BIFURCATION: RGBColor = RGBColor(0, 0, 0);

/// Draws bifurcations of one kind at `points` of `chart`, and where `key` their entry in the
/// key: a triangle for a fold, a ring for a Neimark–Sacker point, a cross for a period
/// doubling, a square for a branch point, a dot where the kind is unknown.
fn draw_bifurcations<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
    kind: Bifurcation,
    points: &[(f64, f64)],
    key: bool,
) -> Result<(), String> {
    let line = BIFURCATION.stroke_width(2);
    let fill = BIFURCATION.filled();
    let name = kind.name();
    let at = points.iter().copied();
    macro_rules! marks {
        ($shape:expr) => {{
            let drawn = chart
                .draw_series(at.map(|p| EmptyElement::at(p) + $shape))
                .map_err(err)?;
            if key {
                drawn
                    .label(name)
                    .legend(move |(x, y)| EmptyElement::at((x + 8, y)) + $shape);
            }
        }};
    }
    match kind {
        Bifurcation::Fold => marks!(Polygon::new(vec![(0, -6), (5, 3), (-5, 3)], fill)),
        Bifurcation::NeimarkSacker => marks!(Circle::new((0, 0), 5, line)),
        Bifurcation::PeriodDoubling => marks!(Cross::new((0, 0), 5, line)),
        Bifurcation::BranchPoint => marks!(Rectangle::new([(-4, -4), (4, 4)], line)),
        Bifurcation::StabilityChange => marks!(Circle::new((0, 0), 3, fill)),
    }
    Ok(())
}

/// A figure: a title, panels side by side, and the series drawn on every panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// First title line.
    pub title: String,
    /// Second title line: the fixed parameters.
    pub subtitle: String,
    /// Caption of each panel's y axis.
    pub panels: Vec<String>,
    /// The curves.
    pub series: Vec<Series>,
    /// Vertical shift between consecutive curves of the blades' panels a1, a2 [mm] (the paper's
    /// Fig. 12 a, b).
    pub offset_mm: f64,
    /// A ring's per-blade amplitudes at each member's peak, drawn as bars in a last panel.
    pub bars: Option<BladeBars>,
}

/// Per-blade amplitudes [mm] of each member of a ring family at the period where its largest
/// blade amplitude peaks, blade 1 first.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeBars {
    /// Panel caption.
    pub caption: String,
    /// Per member, each blade's amplitude [mm].
    pub members: Vec<Vec<f64>>,
}

impl BladeBars {
    /// The bars of a ring family's sweeps: per member, the blades' amplitudes in the period of
    /// the largest blade amplitude (the first `blades` bodies are the blades).
    pub fn of(blades: usize, sweeps: &[&[PeriodPoint]]) -> Self {
        let members = sweeps
            .iter()
            .map(|pts| {
                let top =
                    |p: &PeriodPoint| p.amp_m.iter().take(blades).copied().fold(0.0, f64::max);
                pts.iter()
                    .max_by(|a, b| top(a).total_cmp(&top(b)))
                    .map(|p| p.amp_m.iter().take(blades).map(|a| a * 1e3).collect())
                    .unwrap_or_default()
            })
            .collect();
        BladeBars {
            caption: "d) each blade at the peak of the largest [mm]".into(),
            members,
        }
    }
}

/// Width of one panel [px].
pub const PANEL_W: u32 = 460;
/// Height of the whole figure [px].
pub const FIG_H: u32 = 520;
/// Extra width besides the panels [px].
pub const MARGIN_W: u32 = 40;

impl Figure {
    /// The image size in pixels (width, height).
    pub fn size(&self) -> (u32, u32) {
        let panels = self.panels.len() + usize::from(self.bars.is_some());
        (MARGIN_W + PANEL_W * panels as u32, FIG_H)
    }
}

/// Captions of the responses drawn for the runs of `base` (its channels' panels), lettered
/// and in mm.
pub fn panel_captions(base: &Params) -> Vec<String> {
    let letters = ["a", "b", "c"];
    topology::channels(base)
        .panels
        .iter()
        .zip(letters)
        .map(|(c, l)| format!("{l}) {} [mm]", c.caption))
        .collect()
}

/// The three responses of a point that the panels of `base`'s runs show [m].
pub fn responses(base: &Params, p: &PeriodPoint) -> [f64; 3] {
    panel_values(&topology::channels(base), p)
}

/// The three panel values of a point of a model with channels `ch` [m].
pub fn panel_values(ch: &Channels, p: &PeriodPoint) -> [f64; 3] {
    ch.panels
        .each_ref()
        .map(|c| p.read(c.read, ch.blades).unwrap_or(0.0))
}

/// Short response names, in panel order.
pub fn response_names(base: &Params) -> [String; 3] {
    topology::channels(base).panels.map(|c| c.name)
}

/// The fixed parameters of a family or map as one line (the varied keys left out).
pub fn fixed_params_line(base: &Params, varied_keys: &[&str]) -> String {
    let varied = |k: &str| {
        varied_keys.iter().any(|&v| {
            v == k
                || (v == "ratio" && (k == "ls" || k == "lr"))
                || ((v == "eo" || v == "blades") && k == "ratio")
                || (v == "direction" && (k == "f_start" || k == "f_end"))
                || (v == "ft" && (k == "ft1" || k == "ft2"))
                || ((v == "ft1" || v == "ft2") && k == "ft")
        })
    };
    let mut parts = vec![
        format!("model {}", base.model.name()),
        format!("law {}", base.law.name()),
    ];
    if !varied("ft") {
        if base.ft_n[0] == base.ft_n[1] || !topology::applies(base, "ft1") {
            parts.push(format!("Ft = {} N", trim_num(base.ft_n[0])));
        } else {
            parts.push(format!(
                "Ft1 = {} N, Ft2 = {} N",
                trim_num(base.ft_n[0]),
                trim_num(base.ft_n[1])
            ));
        }
    }
    if base.model.is_row() {
        if !varied("blades") {
            parts.push(format!("N = {}", base.ring_blades()));
        }
        if !varied("eo") {
            parts.push(format!("eo = {}", base.engine_order()));
        }
    } else if !varied("ratio") {
        parts.push(format!("ls/lr = {}", trim_num(base.blade_ratio())));
    }
    if !varied("vr") && base.law.reads_velocity_scale() {
        parts.push(format!("vr = {} m/s", trim_num(base.vr_m_s)));
    }
    parts.push(format!("m = {} kg", trim_num(base.mass_kg[0])));
    parts.push(format!("k = {} N/m", trim_num(base.stiffness_n_m[0])));
    parts.push(format!("b = {} Ns/m", trim_num(base.damping_ns_m[0])));
    parts.push(format!("F0 = {} N", trim_num(base.f0_n)));
    if topology::applies(base, "m3") && !base.model.is_row() {
        parts.push(format!("m3 = {} kg", trim_num(base.m3_kg)));
        parts.push(format!("k3 = {} N/m", trim_num(base.k3_n_m)));
    }
    if !varied("accel") {
        parts.push(format!("accel = {} rad/s^2", trim_num(base.accel_rad_s2)));
    }
    parts.join(", ")
}

/// The figure of a preset's sweeps (`sweeps[i]` is member `i`'s output).
pub fn from_sweeps(preset: &Preset, sweeps: &[&[PeriodPoint]], offset_mm: f64) -> Figure {
    let base = &preset.base;
    let series = (0..preset.members.len())
        .zip(sweeps)
        .map(|(i, pts)| {
            // Each member's own channels: a family may vary the number of blades.
            let member = topology::channels(&preset.members[i].params);
            let mut y_mm: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(pts.len())).collect();
            for p in pts.iter() {
                let r = panel_values(&member, p);
                for k in 0..3 {
                    y_mm[k].push(r[k] * 1e3);
                }
            }
            Series {
                label: preset.member_legend(i),
                f_hz: pts.iter().map(|p| p.f_hz).collect(),
                y_mm,
                steady: None,
            }
        })
        .collect();
    Figure {
        title: format!("{} [{}]", preset.title, preset.name),
        subtitle: fixed_params_line(
            &preset.base,
            &preset.vary_key.as_deref().into_iter().collect::<Vec<_>>(),
        ),
        panels: panel_captions(base),
        series,
        offset_mm,
        bars: base
            .model
            .is_row()
            .then(|| BladeBars::of(preset.base.ring_blades() as usize, sweeps)),
    }
}

/// Something drawn onto a plotters area of a fixed size: a figure or a heat map.
pub trait Drawing {
    /// Width and height [px].
    fn size(&self) -> (u32, u32);
    /// Draws onto `root`, which has [`Drawing::size`].
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        Figure::size(self)
    }
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_figure(root, self)
    }
}

/// Renders a drawing as SVG text or PNG bytes, laid out with the embedded font (and drawn with it
/// in a PNG).
pub fn render_drawing(d: &impl Drawing, format: Format) -> Result<Vec<u8>, String> {
    register_font();
    let (w, h) = d.size();
    match format {
        Format::Svg => {
            let mut s = String::new();
            {
                let root = SVGBackend::with_string(&mut s, (w, h)).into_drawing_area();
                d.draw_on(&root)?;
                root.present().map_err(err)?;
            }
            Ok(s.into_bytes())
        }
        Format::Png => {
            let mut buf = vec![0u8; (w * h * 3) as usize];
            {
                // Text through GlyphText: plotters' own glyph placement leaves gaps in words.
                let root = text::GlyphText::new(BitMapBackend::with_buffer(&mut buf, (w, h)), FONT)
                    .into_drawing_area();
                d.draw_on(&root)?;
                root.present().map_err(err)?;
            }
            encode_png(&buf, w, h)
        }
    }
}

/// Renders `fig` as SVG text or PNG bytes.
pub fn render(fig: &Figure, format: Format) -> Result<Vec<u8>, String> {
    render_drawing(fig, format)
}

/// Encodes an RGB buffer as PNG.
pub fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (w, _) = fig.size();
    root.draw(&Text::new(
        fig.title.clone(),
        (20, 10),
        (FONT_FAMILY, 20).into_font().color(&BLACK),
    ))
    .map_err(err)?;
    let sub = wrap(&fig.subtitle, (w as usize - 40) / 7);
    for (i, line) in sub.iter().enumerate() {
        root.draw(&Text::new(
            line.clone(),
            (20, 38 + 16 * i as i32),
            (FONT_FAMILY, 13).into_font().color(&RGBColor(60, 60, 60)),
        ))
        .map_err(err)?;
    }
    let top = 44 + 16 * sub.len() as u32;
    let body = root.margin(top, 0, MARGIN_W / 2, MARGIN_W / 2);
    let areas = body.split_evenly((1, fig.panels.len() + usize::from(fig.bars.is_some())));
    if let (Some(bars), Some(area)) = (&fig.bars, areas.get(fig.panels.len())) {
        draw_bars(area, bars)?;
    }
    let (f_lo, f_hi) = x_range(fig);
    for (k, area) in areas.iter().take(fig.panels.len()).enumerate() {
        let n = fig.series.len();
        // As in the paper's Fig. 12 a, b: only the blades' panels are shifted.
        let offset_mm = if k < 2 { fig.offset_mm } else { 0.0 };
        let y_max = fig
            .series
            .iter()
            .enumerate()
            .flat_map(|(i, s)| {
                let steady = s.steady.iter().flat_map(move |l| l.y_mm[k].iter());
                s.y_mm[k]
                    .iter()
                    .chain(steady)
                    .map(move |y| y + i as f64 * offset_mm)
            })
            .fold(0.0_f64, f64::max);
        // The first panel carries the legend in its upper left: head room above the curves
        // for its rows, so that it never covers a peak.
        let legend_rows = if k == 0 {
            n + usize::from(fig.series.iter().any(|s| s.steady.is_some()))
        } else {
            0
        };
        let plot_h = (FIG_H - top) as f64 - 90.0;
        let legend_share = if legend_rows > 0 {
            ((legend_rows as f64 * 16.0 + 16.0) / plot_h).min(0.6)
        } else {
            0.0
        };
        let y_hi = if y_max > 0.0 {
            y_max * 1.05 / (1.0 - legend_share)
        } else {
            1.0
        };
        let mut chart = ChartBuilder::on(area)
            .caption(&fig.panels[k], (FONT_FAMILY, 15))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(f_lo..f_hi, 0.0..y_hi)
            .map_err(err)?;
        let y_desc = if offset_mm > 0.0 {
            format!("amplitude [mm], curves shifted by {offset_mm} mm")
        } else {
            "amplitude [mm]".into()
        };
        chart
            .configure_mesh()
            .x_desc("excitation frequency f [Hz]")
            .y_desc(y_desc)
            .x_labels(5)
            .y_labels(6)
            .label_style((FONT_FAMILY, 12))
            .axis_desc_style((FONT_FAMILY, 13))
            .x_label_formatter(&|x| format!("{x:.2}"))
            .y_label_formatter(&|y| format!("{y:.2}"))
            .draw()
            .map_err(err)?;
        for (i, s) in fig.series.iter().enumerate() {
            let colour = series_colour(i);
            let shift = i as f64 * offset_mm;
            let pts = s.f_hz.iter().zip(&s.y_mm[k]).map(|(&f, &y)| (f, y + shift));
            let drawn = chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(err)?;
            if k == 0 {
                drawn.label(s.label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 16, y + 4)], colour.filled())
                });
            }
            if let Some(line) = &s.steady {
                for (a, b, stable) in line.runs() {
                    let pts: Vec<(f64, f64)> = (a..=b)
                        .map(|j| (line.f_hz[j], line.y_mm[k][j] + shift))
                        .collect();
                    // Dashed where stable; short dots, lighter, where unstable.
                    let (dash, gap, style) = if stable {
                        (7, 4, colour.stroke_width(2))
                    } else {
                        (2, 4, colour.mix(0.6).stroke_width(2))
                    };
                    chart
                        .draw_series(DashedLineSeries::new(pts, dash, gap, style))
                        .map_err(err)?;
                }
            }
        }
        // The bifurcations over every series, each kind once in the key.
        for kind in Bifurcation::ALL {
            let points: Vec<(f64, f64)> = (fig.series.iter().enumerate())
                .filter_map(|(i, s)| Some((i, s.steady.as_ref()?)))
                .flat_map(|(i, line)| {
                    let shift = i as f64 * offset_mm;
                    (line.bifurcations.iter())
                        .filter(move |(_, b)| *b == kind)
                        .map(move |&(j, _)| (line.f_hz[j], line.y_mm[k][j] + shift))
                })
                .collect();
            if !points.is_empty() {
                draw_bifurcations(&mut chart, kind, &points, k == 0)?;
            }
        }
        if k == 0 && fig.series.iter().any(|s| s.steady.is_some()) {
            let grey = RGBColor(90, 90, 90);
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(err)?
                .label("steady state (HB), dashed; dotted: unstable")
                .legend(move |(x, y)| {
                    plotters::element::DashedPathElement::new(
                        vec![(x, y), (x + 16, y)],
                        4,
                        2,
                        grey.stroke_width(2),
                    )
                });
        }
        if k == 0 && n > 0 {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font((FONT_FAMILY, 12))
                .draw()
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The per-blade bars: blade number across, one thin bar per member in its colour.
fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bars: &BladeBars,
) -> Result<(), String> {
    let blades = bars.members.iter().map(Vec::len).max().unwrap_or(0).max(1);
    let y_max = bars
        .members
        .iter()
        .flatten()
        .copied()
        .fold(0.0_f64, f64::max);
    let y_hi = if y_max > 0.0 { y_max * 1.08 } else { 1.0 };
    let mut chart = ChartBuilder::on(area)
        .caption(&bars.caption, (FONT_FAMILY, 15))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(0.5..blades as f64 + 0.5, 0.0..y_hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("blade")
        .y_desc("amplitude [mm]")
        .x_labels(blades.min(12))
        .y_labels(6)
        .label_style((FONT_FAMILY, 12))
        .axis_desc_style((FONT_FAMILY, 13))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.2}"))
        .draw()
        .map_err(err)?;
    let n = bars.members.len().max(1);
    let width = 0.8 / n as f64;
    for (i, member) in bars.members.iter().enumerate() {
        let colour = series_colour(i);
        let left = -0.4 + i as f64 * width;
        chart
            .draw_series(member.iter().enumerate().map(|(j, &a)| {
                let x = (j + 1) as f64 + left;
                Rectangle::new([(x, 0.0), (x + width, a)], colour.filled())
            }))
            .map_err(err)?;
    }
    Ok(())
}

fn x_range(fig: &Figure) -> (f64, f64) {
    let (lo, hi) = fig
        .series
        .iter()
        .flat_map(|s| s.f_hz.iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    }
}

/// Splits `text` at ", " into lines of at most about `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for part in text.split(", ") {
        if !cur.is_empty() && cur.len() + part.len() + 2 > width {
            lines.push(std::mem::take(&mut cur) + ",");
        }
        if !cur.is_empty() {
            cur.push_str(", ");
        }
        cur.push_str(part);
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::friction::Law;

    #[test]
    fn the_subtitle_names_vr_for_the_laws_that_read_it() {
        for law in [Law::Coulomb, Law::Sign, Law::Modified, Law::Atan, Law::Tanh] {
            let p = Params {
                law,
                vr_m_s: 0.5,
                ..Params::default()
            };
            let line = fixed_params_line(&p, &[]);
            assert_eq!(
                line.contains("vr = 0.5 m/s"),
                matches!(law, Law::Modified | Law::Atan | Law::Tanh),
                "{line}"
            );
            assert!(!fixed_params_line(&p, &["vr"]).contains("vr ="));
        }
    }
}
