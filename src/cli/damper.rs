//! `damper`: the resonance peak against one parameter (see `blade_couple::report::damper`):
//! its CSV, the optimum and the limits printed, and the figure beside the CSV.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use blade_couple::figure::Format;
use blade_couple::figure::damper::{DamperFigure, render_damper};
use blade_couple::preset::Preset;
use blade_couple::report::damper::{self, DamperCurve, DamperError, DamperSpec};
use blade_couple::report::map::{Axis, parse_axis};

use super::args::{check_out, parse_sets, write, write_out};
use super::error::CliError;
use super::progress::Progress;
use super::report::FormatArg;

/// Arguments of `damper`.
#[derive(Debug, clap::Args)]
pub struct DamperArgs {
    /// The couple or wheel: an embedded preset (its base) or a preset file.
    #[arg(long, default_value = "ring-damper")]
    pub preset: String,
    /// Override a parameter, key=value (repeatable), e.g. law=coulomb or mistuning=0.03.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// The parameter and its values, KEY=from:to:step (e.g. ft=0:4:0.25); without it the
    /// preset's own family (ring-damper: ft = 0 … 10 N).
    #[arg(long, value_name = "KEY=FROM:TO:STEP")]
    pub vary: Option<String>,
    /// Mistuned wheels per value (0: the tuned curve alone); needs mistuning > 0.
    #[arg(long, default_value_t = 0, value_name = "K")]
    pub samples: u64,
    /// Output CSV (one row per value); the figure goes beside it. With - (standard output)
    /// or a device or pipe, only the CSV is written.
    #[arg(long, default_value = "damper.csv")]
    pub out: PathBuf,
    /// Figure format.
    #[arg(long, value_enum, default_value = "svg")]
    pub image: FormatArg,
}

/// `damper`: the request checked in full, then the curve.
pub fn damper(args: DamperArgs) -> Result<(), CliError> {
    let format: Format = args.image.into();
    let out = check_out(&args.out)?;
    let sets = parse_sets(&args.set)?;
    let preset = Preset::load(&args.preset, &sets)?;
    let axis = match &args.vary {
        Some(text) => parse_axis("--vary", text)?,
        None => family_axis(&preset)?,
    };
    let samples = usize::try_from(args.samples)
        .ok()
        .filter(|&k| k <= blade_couple::report::mistuning::MAX_SAMPLES)
        .ok_or_else(|| {
            CliError::bad(format!(
                "--samples {} is not allowed: 0 to {}",
                args.samples,
                blade_couple::report::mistuning::MAX_SAMPLES
            ))
        })?;
    let spec = DamperSpec {
        base: preset.base.clone(),
        axis,
        samples,
    };
    spec.check()?;
    let figure_path = super::mistuning::beside(&out, &args.out, format.extension())?;
    super::args::note_unread_sets(&preset, &sets);
    let started = Instant::now();
    let values = spec.axis.values.len();
    let total = values * (1 + samples);
    let done = AtomicUsize::new(0);
    let progress = Progress::new("damper");
    let tick = || {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress.update(n as f64 / total as f64, || {
            format!(
                "{n}/{total} peaks ({values} values x {} wheels)",
                1 + samples
            )
        });
    };
    let curve = spec.run(&tick);
    progress.clear();
    let curve = curve?;
    if let Some(p) = &figure_path {
        let fig = figure(&preset, &spec, &curve);
        let bytes = render_damper(&fig, format)
            .map_err(|e| CliError::failed(format!("rendering the figure failed: {e}")))?;
        write(p, &bytes)?;
    }
    write_out(&out, &damper::to_csv(&curve, samples))?;
    let text = damper::summary_text(&curve);
    let beside: Vec<&std::path::Path> = figure_path.iter().map(|p| p.as_path()).collect();
    super::args::answer(&out, &text, &beside, started);
    Ok(())
}

/// The axis of a preset's own family: its varied key's values, if they are numbers.
fn family_axis(preset: &Preset) -> Result<Axis, CliError> {
    let bad = || {
        CliError::from(DamperError(format!(
            "preset `{}` varies no number; give the parameter with --vary KEY=from:to:step \
             (e.g. --vary ft=0:4:0.25)",
            preset.name
        )))
    };
    let key = preset.vary_key.clone().ok_or_else(bad)?;
    let values = (preset.members.iter())
        .map(|m| m.value.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(bad)?;
    let spec = (preset.members.iter())
        .map(|m| m.value.as_str())
        .collect::<Vec<_>>()
        .join(",");
    Ok(Axis { key, spec, values })
}

/// The figure of a curve: the tuned peak (and the mistuned statistics) against the parameter.
fn figure(preset: &Preset, spec: &DamperSpec, curve: &DamperCurve) -> DamperFigure {
    let o = &curve.optimum;
    let mut subtitle = format!(
        "{}: optimum {} = {} -> {:.3} mm at {:.3} Hz",
        preset.name,
        curve.key,
        blade_couple::preset::trim_num(o.value),
        o.peak.peak_m * 1e3,
        o.peak.f_hz
    );
    if let Some((v, p95)) = curve.mistuned_optimum() {
        subtitle += &format!(
            "; mistuned p95 lowest at {} = {} ({:.3} mm, {} wheels, mistuning {})",
            curve.key,
            blade_couple::preset::trim_num(v),
            p95 * 1e3,
            spec.samples,
            spec.base.mistuning
        );
    }
    DamperFigure {
        title: format!("Damper curve: the resonance peak against {}", curve.key),
        subtitle,
        key: curve.key.clone(),
        unit: blade_couple::model::params::spec(&curve.key)
            .map_or("", |s| s.unit)
            .to_string(),
        curve: curve.clone(),
    }
}

impl From<DamperError> for CliError {
    fn from(e: DamperError) -> Self {
        CliError::bad(e)
    }
}
