//! Argument helpers shared by the subcommands: `--set` pairs, preset loading, output paths.

use std::path::Path;

use blade_couple::export::atomic::write_atomic;
use blade_couple::preset::{Preset, PresetError};

use super::error::CliError;

/// Parses `key=value` pairs.
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>, CliError> {
    sets.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => {
                Ok((k.trim().to_string(), v.trim().to_string()))
            }
            _ => Err(CliError::bad(format!(
                "--set `{s}` is not of the form key=value"
            ))),
        })
        .collect()
}

/// The preset `name` (embedded, or a path) with `overrides`; without a name, the one run that
/// the overrides describe on top of the defaults (named `--set` in messages).
pub fn load_preset(
    name: Option<&str>,
    overrides: &[(String, String)],
) -> Result<Preset, PresetError> {
    match name {
        Some(name) => Preset::load(name, overrides),
        None => Preset::parse(
            "--set",
            "title = \"\"\ndescription = \"\"\n[base]\n",
            overrides,
        ),
    }
}

/// Checks that `path` can be created: its directory exists and is a directory. Run before the
/// work, so that a bad path costs nothing.
pub fn check_writable(path: &Path) -> Result<(), CliError> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(CliError::bad(format!(
            "cannot write `{}`: directory `{}` does not exist",
            path.display(),
            parent.display()
        )));
    }
    if path.is_dir() {
        return Err(CliError::bad(format!(
            "cannot write `{}`: it is a directory",
            path.display()
        )));
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically (a temporary name, then a rename), so that a failure
/// leaves no half-written file. A file that cannot be written is bad input (exit code 2): the
/// path was the user's choice.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomic(path, bytes)
        .map_err(|e| CliError::bad(format!("cannot write `{}`: {e}", path.display())))
}
