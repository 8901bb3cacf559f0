//! Argument helpers shared by the subcommands: `--set` pairs, preset loading, output paths.

use std::io::Write;
use std::path::{Path, PathBuf};

use blade_couple::export::output::{self, Target};
use blade_couple::model::{Params, topology};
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
        None => Preset::from_sets(overrides),
    }
}

/// Says on standard error which `--set` keys no member of `preset` reads (m3 on direct
/// contact, kt under coulomb, eo on a couple): they are kept but change nothing.
pub fn note_unread_sets(preset: &Preset, overrides: &[(String, String)]) {
    let members: Vec<&Params> = preset.members.iter().map(|m| &m.params).collect();
    let keys: Vec<&str> = overrides.iter().map(|(k, _)| k.as_str()).collect();
    note_unread(&members, &keys, "--set");
}

/// The note of [`note_unread_sets`] for the runs `members` and the keys `keys` given by
/// `flag` (`--set`, or a map's axes `--x`/`--y`).
pub fn note_unread(members: &[&Params], keys: &[&str], flag: &str) {
    let Some(p) = members.first() else {
        return;
    };
    for key in keys {
        if members.iter().all(|m| !topology::reads(m, key)) {
            eprintln!(
                "note: {flag} {key} changes nothing here (model {}, law {}): the key belongs to \
                 another model or law",
                p.model.name(),
                p.law.name()
            );
        }
    }
}

/// Where a command's one output goes: standard output (`-`), or a path and what writing it
/// will do.
#[derive(Debug, Clone, PartialEq)]
pub enum Out {
    /// `-`: standard output.
    Stdout,
    /// A path as given, and where it leads.
    Path(PathBuf, Target),
}

impl Out {
    /// Whether this is `-`.
    pub fn is_stdout(&self) -> bool {
        matches!(self, Out::Stdout)
    }

    /// Whether the output is a regular file (new or existing), which may get sibling files.
    pub fn is_file(&self) -> bool {
        matches!(self, Out::Path(_, t) if t.is_file())
    }

    /// How messages name it.
    pub fn shown(&self) -> String {
        match self {
            Out::Stdout => "standard output".into(),
            Out::Path(p, _) => p.display().to_string(),
        }
    }
}

/// Checks an output before the work, so that a bad path costs nothing: `-` is standard output;
/// a directory, or a path whose directory does not exist, is bad input naming it (see
/// `blade_couple::export::output`).
pub fn check_out(path: &Path) -> Result<Out, CliError> {
    if path.as_os_str() == "-" {
        return Ok(Out::Stdout);
    }
    let target = output::plan(path).map_err(CliError::bad)?;
    Ok(Out::Path(path.to_path_buf(), target))
}

/// Checks that `path` can be written (see [`check_out`]); `-` is not a path here.
pub fn check_writable(path: &Path) -> Result<(), CliError> {
    output::plan(path).map(|_| ()).map_err(CliError::bad)
}

/// Writes `bytes` to `out`: standard output (a closed one is [`CliError::Stdout`]), or the path
/// by `blade_couple::export::output::write`'s rules. A file that cannot be written is bad input
/// (exit code 2): the path was the user's choice.
pub fn write_out(out: &Out, bytes: &[u8]) -> Result<(), CliError> {
    let mut sink = open_out(out)?;
    sink.put(bytes)?;
    sink.commit()
}

/// An output written piece by piece (see [`write_out`]): standard output as the pieces come,
/// a path by `blade_couple::export::output::open`'s rules (a regular file is replaced only by
/// [`OutSink::commit`]; dropped before it, the file is as it was).
pub enum OutSink {
    /// Standard output.
    Stdout(std::io::Stdout),
    /// A path.
    Path(output::Sink),
}

/// Opens `out` for writing piece by piece.
pub fn open_out(out: &Out) -> Result<OutSink, CliError> {
    match out {
        Out::Stdout => Ok(OutSink::Stdout(std::io::stdout())),
        Out::Path(p, _) => output::open(p).map(OutSink::Path).map_err(CliError::bad),
    }
}

impl OutSink {
    /// Writes the next piece.
    pub fn put(&mut self, bytes: &[u8]) -> Result<(), CliError> {
        match self {
            OutSink::Stdout(o) => o.lock().write_all(bytes).map_err(|_| CliError::Stdout),
            OutSink::Path(s) => s.put(bytes).map_err(CliError::bad),
        }
    }

    /// Finishes the output (see [`output::Sink::commit`]).
    pub fn commit(self) -> Result<(), CliError> {
        match self {
            OutSink::Stdout(o) => o.lock().flush().map_err(|_| CliError::Stdout),
            OutSink::Path(s) => s.commit().map_err(CliError::bad),
        }
    }
}

/// Writes `bytes` to `path`: atomically for a regular file (a temporary name, then a rename),
/// so that a failure leaves no half-written file; links followed; devices and pipes written
/// directly.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    output::write(path, bytes).map_err(CliError::bad)
}

/// The end of a command that answers in words: `text` on standard output and, on standard
/// error, the files written (`out` and `beside`) and the time since `started`; where the CSV
/// went to standard output, `text` on standard error alone.
pub fn answer(out: &Out, text: &str, beside: &[&Path], started: std::time::Instant) {
    if out.is_stdout() {
        eprint!("{text}");
    } else {
        print!("{text}");
        let mut wrote = vec![out.shown()];
        wrote.extend(beside.iter().map(|p| p.display().to_string()));
        eprintln!(
            "wrote {} in {:.1} s",
            wrote.join(", "),
            started.elapsed().as_secs_f64()
        );
    }
}
