//! `zzenf` and `campbell`: the tuned wheel's interference diagrams (see
//! `blade_couple::report::interference`): CSV, the figure beside it, the answer printed.

use std::path::PathBuf;

use blade_couple::figure::Format;
use blade_couple::figure::interference::{CampbellFigure, ZzenfFigure, render};
use blade_couple::model::Params;
use blade_couple::model::grid;
use blade_couple::preset::Preset;
use blade_couple::report::interference::{
    Crossing, Family, InterferenceError, Mode, aliased_nd, campbell, excitation_hz, modes,
};

use super::args::{check_out, parse_sets, write, write_out};
use super::error::CliError;
use super::report::FormatArg;

/// The wheel and the output, shared by both diagrams.
#[derive(Debug, clap::Args)]
pub struct WheelArgs {
    /// The wheel: an embedded ring preset (its base) or a preset file.
    #[arg(long, default_value = "ring-eo")]
    pub preset: String,
    /// Override a parameter, key=value (repeatable), e.g. kc=500 or law=coulomb.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Centrifugal stiffening k_omega [N s^2/m]: each blade's stiffness is k1 + k_omega·Ω² at
    /// the rotor speed Ω [rad/s].
    #[arg(
        long = "k-omega",
        default_value_t = 0.0,
        value_name = "K",
        allow_hyphen_values = true
    )]
    pub k_omega: f64,
    /// Figure format.
    #[arg(long, value_enum, default_value = "svg")]
    pub image: FormatArg,
}

/// Arguments of `zzenf`.
#[derive(Debug, clap::Args)]
pub struct ZzenfArgs {
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// Rotor speed [1/min] of the engine orders' zig-zag (and of the stiffening); without it
    /// the modes at rest and no zig-zag.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub rpm: Option<f64>,
    /// Highest engine order listed and drawn (default: the number of blades).
    #[arg(long = "eo-max", value_name = "E")]
    pub eo_max: Option<u64>,
    /// Output CSV (nd, family, mode, f_hz); the figure goes beside it.
    #[arg(long, default_value = "zzenf.csv")]
    pub out: PathBuf,
}

/// Arguments of `campbell`.
#[derive(Debug, clap::Args)]
pub struct CampbellArgs {
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// Rotor speeds [1/min], FROM:TO:STEP (both ends included).
    #[arg(long, default_value = "0:8000:50", value_name = "FROM:TO:STEP")]
    pub speed: String,
    /// Highest engine order drawn and crossed.
    #[arg(long = "eo-max", default_value_t = 12, value_name = "E")]
    pub eo_max: u64,
    /// Output CSV of the curves (rpm, nd, family, mode, f_hz); the crossings go beside it
    /// (.crossings.csv), and the figure.
    #[arg(long, default_value = "campbell.csv")]
    pub out: PathBuf,
}

impl From<InterferenceError> for CliError {
    fn from(e: InterferenceError) -> Self {
        CliError::bad(e)
    }
}

/// The wheel of `args`, checked.
fn load(args: &WheelArgs) -> Result<(Preset, Params), CliError> {
    let sets = parse_sets(&args.set)?;
    let preset = Preset::load(&args.preset, &sets)?;
    let p = preset.base.clone();
    // The diagrams' own checks (a tuned ring, k_omega) before anything is written.
    modes(&p, 0.0, args.k_omega)?;
    super::args::note_unread_sets(&preset, &sets);
    Ok((preset, p))
}

/// The figure and the CSV (the figure beside a file), then the answer on standard output (on
/// standard error where the CSV goes to standard output).
fn finish(
    out_path: &std::path::Path,
    csv: Vec<u8>,
    figure: Option<(PathBuf, Vec<u8>)>,
    (text, extra): (&str, Option<(PathBuf, Vec<u8>)>),
    started: std::time::Instant,
) -> Result<(), CliError> {
    let out = check_out(out_path)?;
    let mut beside = Vec::new();
    for (p, bytes) in figure.iter().chain(extra.iter()) {
        write(p, bytes)?;
        beside.push(p.as_path());
    }
    write_out(&out, &csv)?;
    super::args::answer(&out, text, &beside, started);
    Ok(())
}

/// `zzenf`: the modes per nodal diameter, and each engine order's diameter and margin.
pub fn zzenf(args: ZzenfArgs) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let format: Format = args.wheel.image.into();
    let out = check_out(&args.out)?;
    let figure_path = super::mistuning::beside(&out, &args.out, format.extension())?;
    if let Some(r) = args.rpm
        && !(r >= 0.0 && r.is_finite())
    {
        return Err(CliError::bad(format!(
            "--rpm `{r}` is not allowed: a speed >= 0 (1/min)"
        )));
    }
    let (preset, p) = load(&args.wheel)?;
    let blades = p.ring_blades() as usize;
    let eo_max = args.eo_max.unwrap_or(blades as u64);
    let rpm = args.rpm.unwrap_or(0.0);
    let all = modes(&p, rpm, args.wheel.k_omega)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["nd", "family", "mode", "f_hz"])
        .expect("memory");
    for m in &all {
        w.write_record(mode_fields(m)).expect("memory");
    }
    let csv = w.into_inner().expect("memory");
    let text = zzenf_text(&all, blades, eo_max, args.rpm);
    let figure = match figure_path {
        Some(path) => {
            let fig = ZzenfFigure {
                title: format!("ZZENF: natural frequencies of the tuned wheel ({blades} blades)"),
                subtitle: subtitle(&preset, &p, args.wheel.k_omega, args.rpm),
                blades,
                modes: all.clone(),
                zigzag: args.rpm.map(|r| (r, eo_max)),
            };
            let bytes = render(&fig, format)
                .map_err(|e| CliError::failed(format!("rendering the figure failed: {e}")))?;
            Some((path, bytes))
        }
        None => None,
    };
    finish(&args.out, csv, figure, (&text, None), started)
}

/// A mode's CSV fields: nd, family, mode (1: the lowest), f_hz.
fn mode_fields(m: &Mode) -> [String; 4] {
    [
        m.nd.to_string(),
        m.family.name().to_string(),
        (m.index + 1).to_string(),
        m.f_hz.to_string(),
    ]
}

/// The figures' second line: the preset and the wheel's keys.
fn subtitle(preset: &Preset, p: &Params, k_omega: f64, rpm: Option<f64>) -> String {
    let mut s = format!(
        "{}: law {}, m = {} kg, k = {} N/m, kc = {} N/m",
        preset.name,
        p.law.name(),
        p.mass_kg[0],
        p.stiffness_n_m[0],
        p.kc_n_m
    );
    if let Some(kt) = p.friction().tangential_stiffness() {
        s += &format!(", kt = {kt} N/m");
    }
    if k_omega > 0.0 {
        s += &format!(", k_omega = {k_omega} N s^2/m");
    }
    if let Some(r) = rpm {
        s += &format!(", {r} rpm");
    }
    s
}

/// Each engine order's nodal diameter, and at a speed its frequency against that diameter's
/// modes.
fn zzenf_text(all: &[Mode], blades: usize, eo_max: u64, rpm: Option<f64>) -> String {
    let of = |nd: usize, family: Family| -> Vec<f64> {
        (all.iter())
            .filter(|m| m.nd == nd && m.family == family)
            .map(|m| m.f_hz)
            .collect()
    };
    let list = |v: &[f64]| match v {
        [] => "none (locked)".to_string(),
        v => v
            .iter()
            .map(|f| format!("{f:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
    };
    let mut s = String::new();
    for e in 1..=eo_max {
        let nd = aliased_nd(e, blades);
        let (free, stuck) = (of(nd, Family::Free), of(nd, Family::Stuck));
        s += &format!(
            "EO {e:>3} -> ND {nd:>3}: free {} Hz; stuck {} Hz",
            list(&free),
            list(&stuck)
        );
        if let Some(r) = rpm {
            let f = excitation_hz(e, r);
            let nearest = (free.iter().chain(&stuck))
                .map(|m| (f - m) / m)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()));
            s += &format!("; excited at {f:.3} Hz");
            if let Some(d) = nearest {
                s += &format!(" ({:+.1} % from the nearest)", 100.0 * d);
            }
        }
        s += "\n";
    }
    s
}

/// Parses `FROM:TO:STEP` speeds [1/min] for `--speed`.
fn parse_speeds(text: &str) -> Result<Vec<f64>, CliError> {
    let bad = |why: &str| CliError::bad(format!("--speed `{text}`: {why}"));
    let parts: Vec<f64> = text
        .split(':')
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| bad("not of the form FROM:TO:STEP with numbers"))?;
    let [a, b, step] = parts[..] else {
        return Err(bad("not of the form FROM:TO:STEP"));
    };
    if a < 0.0 {
        return Err(bad("a speed must be >= 0 (1/min)"));
    }
    if step <= 0.0 {
        return Err(bad("the step must be > 0"));
    }
    if b <= a {
        return Err(bad("TO must be above FROM"));
    }
    if (b - a) / step > 10_000.0 {
        return Err(bad("more than 10000 speeds"));
    }
    Ok(grid::inclusive(a, b, step))
}

/// `campbell`: the modes against the speed, and every resonance in the range.
pub fn campbell_diagram(args: CampbellArgs) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let format: Format = args.wheel.image.into();
    let out = check_out(&args.out)?;
    let figure_path = super::mistuning::beside(&out, &args.out, format.extension())?;
    let crossings_path = super::mistuning::beside(&out, &args.out, "crossings.csv")?;
    let speeds = parse_speeds(&args.speed)?;
    if !(1..=1000).contains(&args.eo_max) {
        return Err(CliError::bad(format!(
            "--eo-max {} is not allowed: 1 to 1000",
            args.eo_max
        )));
    }
    let (preset, p) = load(&args.wheel)?;
    let (curves, crossings) = campbell(&p, &speeds, args.eo_max, args.wheel.k_omega)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["rpm", "nd", "family", "mode", "f_hz"])
        .expect("memory");
    for (rpm, at) in speeds.iter().zip(&curves) {
        for m in at {
            let mut row = vec![rpm.to_string()];
            row.extend(mode_fields(m));
            w.write_record(row).expect("memory");
        }
    }
    let csv = w.into_inner().expect("memory");
    let text = campbell_text(&crossings, &speeds);
    let extra = crossings_path.map(|p| (p, crossings_csv(&crossings)));
    let figure = match figure_path {
        Some(path) => {
            let fig = CampbellFigure {
                title: format!(
                    "Campbell diagram of the tuned wheel ({} blades, engine orders 1 … {})",
                    p.ring_blades(),
                    args.eo_max
                ),
                subtitle: subtitle(&preset, &p, args.wheel.k_omega, None),
                speeds: speeds.clone(),
                modes: curves,
                eo_max: args.eo_max,
                crossings: crossings.clone(),
            };
            let bytes = render(&fig, format)
                .map_err(|e| CliError::failed(format!("rendering the figure failed: {e}")))?;
            Some((path, bytes))
        }
        None => None,
    };
    finish(&args.out, csv, figure, (&text, extra), started)
}

/// The crossings' CSV.
fn crossings_csv(crossings: &[Crossing]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["eo", "nd", "family", "mode", "rpm", "f_hz"])
        .expect("memory");
    for c in crossings {
        w.write_record([
            c.eo.to_string(),
            c.nd.to_string(),
            c.family.name().to_string(),
            (c.index + 1).to_string(),
            c.rpm.to_string(),
            c.f_hz.to_string(),
        ])
        .expect("memory");
    }
    w.into_inner().expect("memory")
}

/// The resonances in words, by speed.
fn campbell_text(crossings: &[Crossing], speeds: &[f64]) -> String {
    let (a, b) = (speeds[0], speeds[speeds.len() - 1]);
    if crossings.is_empty() {
        return format!("no engine order meets a mode of its nodal diameter in {a} … {b} rpm\n");
    }
    let mut s = format!(
        "{} resonances in {a} … {b} rpm (an engine order meets a mode of the nodal diameter it \
         excites):\n",
        crossings.len()
    );
    for c in crossings {
        s += &format!(
            "  EO {:>3} x ND {:>3} ({}, mode {}): {:.1} rpm, {:.3} Hz\n",
            c.eo,
            c.nd,
            c.family.name(),
            c.index + 1,
            c.rpm,
            c.f_hz
        );
    }
    s
}
