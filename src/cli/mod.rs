//! Command-line front end: the terminal explorer (default), headless studies to CSV (`run`, alias
//! `sweep`: a sweep, the stepped-sine steady state or a time history), the preset list,
//! figures, the reproduction and parameter maps; shell completions and the man page. One file per group of subcommands; the helpers
//! they share are in [`args`]. Every handler returns `Result<(), CliError>`, and the exit code
//! comes from [`CliError`] alone: 0 success; 1 a run that diverged, a rendering or the explorer
//! that failed, or standard output that closed; 2 bad input, including an output file that
//! cannot be written. Bad input is found before anything runs where it can be, and files are
//! written atomically, so a failure leaves no half-written file.

mod args;
mod damper;
mod error;
mod interference;
mod mistuning;
mod modes;
mod presets;
mod progress;
mod reduce;
mod report;
mod run;
mod screen;
mod shell;

use clap::{Parser, Subcommand};

pub use error::CliError;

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
    /// Run a study (sweep, steady, time or hb) of a preset's family, or of one --set run, to CSV.
    #[command(visible_alias = "sweep")]
    Run(run::RunArgs),
    /// Open the terminal explorer (the default with no subcommand).
    Tui(screen::TuiArgs),
    /// Play every preset one after another, unattended; any key takes over.
    Demo(screen::ScreenArgs),
    /// Render a preset's family as a figure (SVG or PNG), one panel per response.
    Figure(report::FigureArgs),
    /// Run every preset: per figure its CSV and SVG, plus peaks.csv and peaks.md.
    Reproduce(report::ReproduceArgs),
    /// Peak amplitudes over a grid of two parameters: CSV and heat map; shards and merge.
    Map(report::MapArgs),
    /// The resonance peak against one parameter (the damper curve): CSV, figure, the optimum
    /// and the free and stuck limits printed; mistuned samples per value.
    Damper(damper::DamperArgs),
    /// A friction-damped nonlinear mode by EPMC: frequency and modal damping against the
    /// amplitude (the backbone), the forced peak it predicts against the full balance's.
    Modes(modes::ModesArgs),
    /// The tuned wheel's natural frequencies per nodal diameter (ZZENF), free and stuck, and
    /// which nodal diameter each engine order excites: CSV, figure, the table printed.
    Zzenf(interference::ZzenfArgs),
    /// The tuned wheel's natural frequencies against rotor speed with the engine-order rays
    /// (Campbell diagram): CSV of the curves and of every resonance crossing, figure.
    Campbell(interference::CampbellArgs),
    /// A blade's Craig–Bampton reduction, from Matrix Market files or the built-in beam: the
    /// reduced matrices (Matrix Market) and the DOF map (CSV), the frequencies printed.
    Reduce(reduce::ReduceArgs),
    /// Monte-Carlo amplification factors of mistuned wheels: CSV, summary, figure; shards,
    /// merge and resume; the sweep of the mistuning strength.
    Mistuning(mistuning::MistuningArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) to standard output.
    Completions(shell::CompletionsArgs),
    /// Print the man page (roff) to standard output; of a subcommand if one is named.
    Man(shell::ManArgs),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Some(Command::Presets) => presets::presets(),
        Some(Command::Run(args)) => run::run(args),
        Some(Command::Tui(args)) => screen::tui(Some(&args.preset), &args.set, args.screen),
        Some(Command::Demo(screen)) => screen::tui(None, &[], screen),
        Some(Command::Figure(args)) => report::figure(args),
        Some(Command::Reproduce(args)) => report::reproduce(args),
        Some(Command::Map(args)) => report::map(args),
        Some(Command::Mistuning(args)) => mistuning::mistuning(args),
        Some(Command::Damper(args)) => damper::damper(args),
        Some(Command::Modes(args)) => modes::modes(args),
        Some(Command::Zzenf(args)) => interference::zzenf(args),
        Some(Command::Campbell(args)) => interference::campbell_diagram(args),
        Some(Command::Reduce(args)) => reduce::reduce(args),
        Some(Command::Completions(args)) => shell::completions(args),
        Some(Command::Man(args)) => shell::man(args),
        None => screen::tui(Some("demo"), &[], screen::ScreenArgs::default()),
    }
}
