//! Command-line front end: the terminal explorer (default), headless runs to CSV, the preset list.
//! Exit codes: 0 success, 1 a run that diverged or failed to write, 2 bad input.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::{Parser, Subcommand, ValueEnum};

use blade_couple::export::atomic::write_atomic;
use blade_couple::export::csv::{Table, is_element, to_csv};
use blade_couple::model::params::Params;
use blade_couple::preset::{EMBEDDED, Preset};
use blade_couple::sim::study::{RunError, StudyKind, run_family};
use blade_couple::tui::{self, app::MarkerChoice};

/// Dry-friction damping of a turbine blade couple under phase-delayed excitation.
#[derive(Debug, Parser)]
#[command(name = "blade-couple", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List the embedded presets with their descriptions.
    Presets,
    /// Run a preset's family (or one run from --set alone) headless and write CSV.
    Sweep(SweepArgs),
    /// Open the terminal explorer (the default with no subcommand).
    Tui(TuiArgs),
    /// Play every preset one after another, unattended; any key takes over.
    Demo(ScreenArgs),
    /// Render a preset's family as a figure (SVG or PNG), one panel per response.
    Figure(crate::report_cli::FigureArgs),
    /// Run every preset: per figure its CSV and SVG, plus peaks.csv and peaks.md.
    Reproduce(crate::report_cli::ReproduceArgs),
    /// Peak amplitudes over a grid of two parameters: CSV and heat map; shards and merge.
    Map(crate::report_cli::MapArgs),
}

#[derive(Debug, Clone, clap::Args)]
struct ScreenArgs {
    /// Redraw rate cap in frames per second (1 to 30).
    #[arg(long, default_value_t = blade_couple::tui::MAX_FPS,
          value_parser = clap::value_parser!(u32).range(1..=30))]
    fps: u32,
    /// Chart marker; halfblock, dot or block for fonts without braille.
    #[arg(long, value_enum, default_value = "braille")]
    marker: MarkerChoice,
}

#[derive(Debug, clap::Args)]
struct TuiArgs {
    /// Embedded preset name (see `presets`) or path to a preset TOML file; default `demo`.
    #[arg(long, default_value = "demo")]
    preset: String,
    #[command(flatten)]
    screen: ScreenArgs,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModeArg {
    /// Slow frequency sweep from rest (one row per excitation period).
    Sweep,
    /// Stepped-sine steady state (one row per frequency).
    Steady,
    /// Time history at f_start for `duration` seconds.
    Time,
}

#[derive(Debug, clap::Args)]
struct SweepArgs {
    /// Embedded preset name (see `presets`) or path to a preset TOML file.
    #[arg(long)]
    preset: Option<String>,
    /// Set a parameter, key=value (repeatable); overrides the preset's base values.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// What to compute.
    #[arg(long, value_enum, default_value = "sweep")]
    mode: ModeArg,
    /// Output CSV file, or - for standard output.
    #[arg(long, default_value = "-")]
    out: PathBuf,
}

/// Runs the parsed command; returns the process exit code.
pub fn run(cli: Cli) -> i32 {
    match cli.command {
        Some(Command::Presets) => presets(),
        Some(Command::Sweep(args)) => sweep(args),
        Some(Command::Tui(args)) => tui(Some(&args.preset), args.screen),
        Some(Command::Demo(screen)) => tui(None, screen),
        Some(Command::Figure(args)) => crate::report_cli::figure(args),
        Some(Command::Reproduce(args)) => crate::report_cli::reproduce(args),
        Some(Command::Map(args)) => crate::report_cli::map(args),
        None => tui(
            Some("demo"),
            ScreenArgs {
                fps: blade_couple::tui::MAX_FPS,
                marker: MarkerChoice::Braille,
            },
        ),
    }
}

/// The terminal explorer on `preset`, or the demo of all presets when `None`.
fn tui(preset: Option<&str>, screen: ScreenArgs) -> i32 {
    let start = match preset {
        Some(name) => match Preset::load(name, &[]) {
            Ok(p) => tui::Start::Preset(Box::new(p)),
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        },
        None => tui::Start::Demo,
    };
    if !std::io::stdout().is_terminal() {
        eprintln!(
            "error: the explorer needs a terminal; for headless runs use `blade-couple sweep`"
        );
        return 2;
    }
    let opts = tui::Options {
        start,
        fps: screen.fps,
        marker: screen.marker,
    };
    match tui::run(opts) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e:#}");
            1
        }
    }
}

fn presets() -> i32 {
    let mut out = std::io::stdout().lock();
    for (name, text) in EMBEDDED {
        match Preset::parse(name, text, &[]) {
            Ok(p) => {
                let vary = match &p.vary_key {
                    Some(k) => {
                        let vals: Vec<&str> = p.members.iter().map(|m| m.value.as_str()).collect();
                        format!("{k} = {}", vals.join(", "))
                    }
                    None => "single run".into(),
                };
                let _ = writeln!(
                    out,
                    "{name:<6}  {}\n        {}\n        varies {vary}",
                    p.title, p.description
                );
            }
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        }
    }
    0
}

/// Parses `key=value` pairs.
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>, String> {
    sets.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => {
                Ok((k.trim().to_string(), v.trim().to_string()))
            }
            _ => Err(format!("--set `{s}` is not of the form key=value")),
        })
        .collect()
}

fn sweep(args: SweepArgs) -> i32 {
    let overrides = match parse_sets(&args.set) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let preset = match &args.preset {
        Some(name) => Preset::load(name, &overrides),
        None => Preset::parse(
            "--set",
            "title = \"\"\ndescription = \"\"\n[base]\n",
            &overrides,
        ),
    };
    let preset = match preset {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let mode = match args.mode {
        ModeArg::Sweep => StudyKind::Sweep,
        ModeArg::Steady => StudyKind::Steady,
        ModeArg::Time => StudyKind::Time,
    };
    let params: Vec<Params> = preset.members.iter().map(|m| m.params.clone()).collect();
    // Mode-specific checks before anything runs.
    for (m, p) in preset.members.iter().zip(&params) {
        let check = match mode {
            StudyKind::Sweep => blade_couple::sim::Sweep::new(p).map(|_| ()),
            _ => Ok(()),
        };
        if let Err(e) = check {
            let member = if m.value.is_empty() {
                String::new()
            } else {
                format!(
                    " ({} = {})",
                    preset.vary_key.as_deref().unwrap_or(""),
                    m.value
                )
            };
            eprintln!("error: preset `{}`{member}: {e}", preset.name);
            return 2;
        }
    }
    let show_progress = std::io::stderr().is_terminal();
    let finished = AtomicUsize::new(0);
    let total = params.len();
    let on_done = |i: usize| {
        let n = finished.fetch_add(1, Ordering::SeqCst) + 1;
        if show_progress {
            eprintln!("[{n}/{total}] {} done", member_label(&preset, i));
        }
    };
    let results = run_family(&params, mode, &on_done);
    let mut outputs = Vec::new();
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(o) => outputs.push(o),
            Err(RunError::Param(e)) => {
                eprintln!("error: {}: {e}", member_label(&preset, i));
                return 2;
            }
            Err(RunError::Sim(e)) => {
                eprintln!("error: {}: {e}", member_label(&preset, i));
                return 1;
            }
        }
    }
    let table = Table {
        vary_key: preset.vary_key.as_deref(),
        element: params.iter().any(|p| is_element(p.model)),
        runs: preset
            .members
            .iter()
            .map(|m| m.value.as_str())
            .zip(outputs.iter())
            .collect(),
    };
    let bytes = to_csv(&table);
    if args.out.as_os_str() == "-" {
        let mut out = std::io::stdout().lock();
        if out.write_all(&bytes).and_then(|_| out.flush()).is_err() {
            return 1;
        }
        return 0;
    }
    match write_atomic(&args.out, &bytes) {
        Ok(()) => {
            if show_progress {
                eprintln!("wrote {} ({} bytes)", args.out.display(), bytes.len());
            }
            0
        }
        Err(e) => {
            eprintln!("error: cannot write `{}`: {e}", args.out.display());
            2
        }
    }
}

fn member_label(p: &Preset, i: usize) -> String {
    match &p.vary_key {
        Some(k) => format!("{} ({k} = {})", p.name, p.members[i].value),
        None => p.name.clone(),
    }
}
