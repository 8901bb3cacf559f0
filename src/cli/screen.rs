//! `tui` and `demo`: the terminal explorer.

use std::io::IsTerminal;

use blade_couple::preset::Preset;
use blade_couple::tui::{self, app::MarkerChoice};

use super::args::{note_unread_sets, parse_sets};
use super::error::CliError;

/// Options of the explorer's screen.
#[derive(Debug, Clone, clap::Args)]
pub struct ScreenArgs {
    /// Redraw rate cap in frames per second (1 to 30).
    #[arg(long, default_value_t = blade_couple::tui::MAX_FPS,
          value_parser = clap::value_parser!(u32).range(1..=30))]
    fps: u32,
    /// Chart marker; halfblock, dot or block for fonts without braille.
    #[arg(long, value_enum, default_value = "braille")]
    marker: MarkerChoice,
    /// Capture the mouse: a click or drag on the response chart places the cursor (the
    /// terminal's text selection then needs Shift). Off by default; the keys do everything.
    #[arg(long)]
    mouse: bool,
}

impl Default for ScreenArgs {
    /// The flags' defaults, for the explorer started without a subcommand.
    fn default() -> Self {
        ScreenArgs {
            fps: blade_couple::tui::MAX_FPS,
            marker: MarkerChoice::Braille,
            mouse: false,
        }
    }
}

/// Arguments of `tui`.
#[derive(Debug, clap::Args)]
pub struct TuiArgs {
    /// Embedded preset name (see `presets`) or path to a preset TOML file; default `demo`.
    #[arg(long, default_value = "demo")]
    pub preset: String,
    /// Set a parameter, key=value (repeatable); overrides the preset's base values, as for
    /// `run` (`tui --preset ring-eo --set law=tanh --set vr=0.02`).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    #[command(flatten)]
    pub screen: ScreenArgs,
}

/// The terminal explorer on `preset` with the `--set` values `sets`, or the demo of all
/// presets when `None`.
pub fn tui(preset: Option<&str>, sets: &[String], screen: ScreenArgs) -> Result<(), CliError> {
    let start = match preset {
        Some(name) => {
            let overrides = parse_sets(sets)?;
            let preset = Preset::load(name, &overrides)?;
            for (i, m) in preset.members.iter().enumerate() {
                m.params.validate().map_err(|e| preset.member_error(i, e))?;
            }
            note_unread_sets(&preset, &overrides);
            tui::Start::Preset(Box::new(preset))
        }
        None => tui::Start::Demo,
    };
    if !std::io::stdout().is_terminal() {
        return Err(CliError::bad(
            "the explorer needs a terminal; for headless runs use `blade-couple sweep`",
        ));
    }
    let opts = tui::Options {
        start,
        fps: screen.fps,
        marker: screen.marker,
        mouse: screen.mouse,
    };
    tui::run(opts).map_err(|e| CliError::failed(format!("{e:#}")))
}
