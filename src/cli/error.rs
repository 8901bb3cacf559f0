//! The command line's one error type: what went wrong, and through its variant the exit code.

use std::fmt;

use blade_couple::preset::PresetError;
use blade_couple::report::map::MapError;
use blade_couple::report::mistuning::MistuningError;
use blade_couple::sim::run::RunError;

/// Why a command did not succeed. The variant alone decides the exit code; `main` prints the
/// message once on stderr, as `error: …`.
#[derive(Debug, Clone, PartialEq)]
pub enum CliError {
    /// Bad input — a flag, a parameter, a preset, a shard — or an output file that cannot be
    /// written: exit code 2.
    BadInput(String),
    /// A run that diverged, or a rendering or the explorer that failed: exit code 1.
    Failed(String),
    /// Standard output failed while the CSV was written to it (a closed pipe, as in `| head`):
    /// exit code 1, and no message.
    Stdout,
}

impl CliError {
    /// Bad input (exit code 2).
    pub fn bad(message: impl fmt::Display) -> Self {
        CliError::BadInput(message.to_string())
    }

    /// A failure that is not the input's fault (exit code 1).
    pub fn failed(message: impl fmt::Display) -> Self {
        CliError::Failed(message.to_string())
    }

    /// The same error with `what: ` in front of its message, e.g. the preset it happened in.
    pub fn context(self, what: impl fmt::Display) -> Self {
        match self {
            CliError::BadInput(m) => CliError::BadInput(format!("{what}: {m}")),
            CliError::Failed(m) => CliError::Failed(format!("{what}: {m}")),
            CliError::Stdout => CliError::Stdout,
        }
    }

    /// The process exit code: 2 for bad input, 1 for a failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::BadInput(_) => 2,
            CliError::Failed(_) | CliError::Stdout => 1,
        }
    }

    /// The message to print, if any.
    pub fn message(&self) -> Option<&str> {
        match self {
            CliError::BadInput(m) | CliError::Failed(m) => Some(m),
            CliError::Stdout => None,
        }
    }
}

impl From<PresetError> for CliError {
    fn from(e: PresetError) -> Self {
        CliError::bad(e)
    }
}

impl From<MapError> for CliError {
    fn from(e: MapError) -> Self {
        CliError::bad(e)
    }
}

impl From<MistuningError> for CliError {
    fn from(e: MistuningError) -> Self {
        CliError::bad(e)
    }
}

/// Bad parameters are bad input; a run that diverged is a failure.
impl From<RunError> for CliError {
    fn from(e: RunError) -> Self {
        match e {
            RunError::Param(e) => CliError::bad(e),
            RunError::Sim(e) => CliError::failed(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_variant_is_the_exit_code_and_context_keeps_it() {
        let bad = CliError::bad("x").context("fig06");
        assert_eq!((bad.exit_code(), bad.message()), (2, Some("fig06: x")));
        let failed = CliError::failed("diverged").context("fig06 (ratio = 1)");
        assert_eq!(failed.exit_code(), 1);
        assert_eq!(failed.message(), Some("fig06 (ratio = 1): diverged"));
        assert_eq!(
            (CliError::Stdout.exit_code(), CliError::Stdout.message()),
            (1, None)
        );
    }
}
