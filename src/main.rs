//! The `blade-couple` binary: parses the command line, dispatches, and turns the outcome into the
//! exit code (see [`cli::CliError`]), printing an error's message once on stderr.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// mimalloc: the harmonic balance allocates small vectors per contact and evaluation (on the
/// first-harmonic scout of a mistuned wheel about 30 % of the time went to the system allocator).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    match cli::run(cli::Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(message) = e.message() {
                eprintln!("error: {message}");
            }
            ExitCode::from(e.exit_code())
        }
    }
}
