//! The `blade-couple` binary: parses the command line and dispatches.

mod cli;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    std::process::exit(cli::run(args));
}
