//! `completions` and `man`: the shell completion script and the man page, generated from the
//! same clap definition as the parser, so they never disagree with it.

use std::io::Write;

use clap::CommandFactory;
use clap_complete::Shell;

use super::Cli;
use super::error::CliError;

/// Arguments of `completions`.
#[derive(Debug, clap::Args)]
pub struct CompletionsArgs {
    /// The shell, e.g. `blade-couple completions bash > /etc/bash_completion.d/blade-couple`.
    #[arg(value_enum)]
    pub shell: Shell,
}

/// Arguments of `man`.
#[derive(Debug, clap::Args)]
pub struct ManArgs {
    /// A subcommand (e.g. `run`) whose page to print instead of the main one.
    pub subcommand: Option<String>,
}

fn to_stdout(bytes: &[u8]) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|_| out.flush())
        .map_err(|_| CliError::Stdout)
}

/// Prints the completion script of `args.shell`.
pub fn completions(args: CompletionsArgs) -> Result<(), CliError> {
    let mut cmd = Cli::command();
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "blade-couple", &mut buf);
    to_stdout(&buf)
}

/// Prints the man page (roff), of the program or of one subcommand (`blade-couple-run(1)`).
pub fn man(args: ManArgs) -> Result<(), CliError> {
    let mut cmd = Cli::command();
    cmd.build();
    let page = match &args.subcommand {
        None => cmd,
        Some(name) => {
            let known: Vec<String> = cmd
                .get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect();
            let sub = cmd.find_subcommand(name).cloned().ok_or_else(|| {
                CliError::bad(format!(
                    "man: unknown subcommand `{name}`; one of {}",
                    known.join(", ")
                ))
            })?;
            let full = format!("blade-couple-{}", sub.get_name());
            sub.display_name(full.clone())
                .bin_name(full)
                .version(env!("CARGO_PKG_VERSION"))
        }
    };
    let mut buf = Vec::new();
    clap_mangen::Man::new(page)
        .render(&mut buf)
        .map_err(|e| CliError::failed(format!("rendering the man page failed: {e}")))?;
    to_stdout(&buf)
}
