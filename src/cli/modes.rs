//! `modes`: a nonlinear mode's backbone by EPMC (see `blade_couple::report::modes`): its CSV,
//! the figure over the forced response, the synthesised and the full forced peak printed.

use std::path::PathBuf;
use std::time::Instant;

use blade_couple::figure::Format;
use blade_couple::figure::modes::{ModesFigure, render_modes};
use blade_couple::preset::Preset;
use blade_couple::report::modes::{self, parse_amplitudes};
use blade_couple::sim::hb::epmc::Shape;
use blade_couple::sim::hb::{Hb, HbSettings};

use super::args::{check_out, parse_sets, write, write_out};
use super::error::CliError;
use super::report::FormatArg;

/// Which mode of a couple.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ShapeArg {
    /// The blades against each other (the contacts slide).
    Anti,
    /// The blades together.
    In,
}

/// Arguments of `modes`.
#[derive(Debug, clap::Args)]
pub struct ModesArgs {
    /// The couple or wheel: an embedded preset (its base) or a preset file; a wheel's mode is
    /// its travelling wave of nodal diameter eo.
    #[arg(long, default_value = "ring-damper")]
    pub preset: String,
    /// Override a parameter, key=value (repeatable), e.g. ft=1.05 or law=coulomb.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// A couple's mode (a wheel's blades all move alike).
    #[arg(long, value_enum, default_value = "anti")]
    pub shape: ShapeArg,
    /// A wheel's nodal diameter (0 … N/2): the travelling wave of that diameter instead of the
    /// engine order's (the forcing's peak is then not synthesised from it).
    #[arg(long, value_name = "ND")]
    pub nd: Option<u64>,
    /// The first blade's amplitudes [m], FROM:TO:COUNT, log-spaced.
    #[arg(long, default_value = "1e-6:3e-2:60", value_name = "FROM:TO:COUNT")]
    pub amplitudes: String,
    /// Output CSV (amax_m, q, f_hz, zeta); the figure goes beside it.
    #[arg(long, default_value = "modes.csv")]
    pub out: PathBuf,
    /// Figure format.
    #[arg(long, value_enum, default_value = "svg")]
    pub image: FormatArg,
}

/// `modes`: the request checked, then the backbone, its synthesis and the forced peak.
pub fn modes(args: ModesArgs) -> Result<(), CliError> {
    let format: Format = args.image.into();
    let out = check_out(&args.out)?;
    let figure_path = super::mistuning::beside(&out, &args.out, format.extension())?;
    let amplitudes = parse_amplitudes(&args.amplitudes).map_err(CliError::bad)?;
    let sets = parse_sets(&args.set)?;
    let preset = Preset::load(&args.preset, &sets)?;
    let p = preset.base.clone();
    p.validate().map_err(CliError::bad)?;
    super::args::note_unread_sets(&preset, &sets);
    let shape = match args.shape {
        ShapeArg::Anti => Shape::AntiPhase,
        ShapeArg::In => Shape::InPhase,
    };
    let half = p.ring_blades() / 2;
    match args.nd {
        Some(_) if !blade_couple::model::topology::is_wheel(&p) => {
            return Err(CliError::bad(format!(
                "--nd: model {} has no nodal diameters; it takes a ring (model = ring)",
                p.model.name()
            )));
        }
        Some(nd) if nd > half => {
            return Err(CliError::bad(format!(
                "--nd {nd}: a nodal diameter of this {}-blade wheel is 0 ... {half}",
                p.ring_blades()
            )));
        }
        _ => {}
    }
    let started = Instant::now();
    let m = match args.nd {
        Some(nd) => modes::modes_of_diameter(&p, nd as usize, &amplitudes)?,
        None => modes::modes(&p, shape, &amplitudes)?,
    };
    if let Some(path) = &figure_path {
        let settings = HbSettings {
            stability: false,
            ..HbSettings::of(&p)
        };
        let blades = m.blades;
        let forced: Vec<(f64, f64)> = Hb::new(&p, settings)
            .map_err(CliError::bad)?
            .filter_map(|r| r.ok())
            .map(|q| {
                let a = q.point.amp_m[..blades].iter().copied().fold(0.0, f64::max);
                (q.point.f_hz, a)
            })
            .collect();
        let mut subtitle = format!(
            "{}: model {}, law {}, Ft = {} N",
            preset.name,
            p.model.name(),
            p.law.name(),
            p.ft_n[0]
        );
        if let Some(s) = &m.synthesis {
            subtitle += &format!(
                "; peak from the mode {:.3} mm, forced {:.3} mm",
                s.peak_m * 1e3,
                m.forced.peak_m * 1e3
            );
        }
        let fig = ModesFigure {
            title: "Nonlinear mode (EPMC): backbone and modal damping".into(),
            subtitle,
            modes: m.clone(),
            forced,
        };
        let bytes = render_modes(&fig, format)
            .map_err(|e| CliError::failed(format!("rendering the figure failed: {e}")))?;
        write(path, &bytes)?;
    }
    write_out(&out, &modes::to_csv(&m))?;
    let text = modes::summary_text(&m);
    let beside: Vec<&std::path::Path> = figure_path.iter().map(|p| p.as_path()).collect();
    super::args::answer(&out, &text, &beside, started);
    Ok(())
}
