//! Where an output path leads, and how it is written without damaging what is there.
//!
//! - A regular file, or a name that does not exist yet, is written atomically (see
//!   [`super::atomic`]): a temporary file in the same directory, fsync, rename; an existing
//!   file keeps its permissions (and, where the process may, its owner).
//! - A symbolic link is followed, link by link, and its final target is written by these rules,
//!   so the link stays a link.
//! - Anything that is not a regular file — a character or block device such as `/dev/null`, a
//!   named pipe, a socket — is opened and written directly, never renamed over. A path that
//!   leads to one of this process's own file descriptors (`/dev/stdout`, `/dev/fd/N`,
//!   `/proc/self/fd/N`) is written through that descriptor, as the shell opened it (a `>>`
//!   redirection keeps appending).
//! - A directory, or a path whose directory does not exist (or is not a directory), is an
//!   error that names it.
//!
//! [`plan`] looks without touching anything, so a command can check its output before it
//! works; [`write`] plans again and writes.

use std::fs;
use std::io::{self, Write};
use std::os::unix::fs::FileTypeExt;
use std::path::{Component, Path, PathBuf};

/// How many symbolic links are followed before giving up (Linux's own limit).
const MAX_LINKS: usize = 40;

/// What writing to a path will do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// Write atomically to this regular file (which may not exist yet); the path is the final
    /// target, links resolved.
    File(PathBuf),
    /// Open this device or named pipe and write to it directly.
    Direct(PathBuf),
    /// Connect to this Unix socket and write to it.
    Socket(PathBuf),
    /// Write to this process's open file descriptor.
    Descriptor(i32),
}

impl Target {
    /// Whether the output is a regular file (new or existing), which a command may accompany
    /// with sibling files (as `map` does its heat map).
    pub fn is_file(&self) -> bool {
        matches!(self, Target::File(_))
    }
}

/// Why a path cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory that would hold the file is missing.
    #[error("cannot write `{path}`: directory `{dir}` does not exist")]
    MissingDir {
        /// The path as given.
        path: String,
        /// The missing directory.
        dir: String,
    },
    /// The directory that would hold the file is something else.
    #[error("cannot write `{path}`: `{dir}` is not a directory")]
    NotADir {
        /// The path as given.
        path: String,
        /// What stands where the directory should.
        dir: String,
    },
    /// The path is a directory.
    #[error("cannot write `{path}`: it is a directory{via}")]
    IsDir {
        /// The path as given.
        path: String,
        /// ` (through the link to `…`)` when a link led there, or "".
        via: String,
    },
    /// A chain of links that does not end.
    #[error("cannot write `{path}`: more than {MAX_LINKS} symbolic links (a loop?)")]
    LinkLoop {
        /// The path as given.
        path: String,
    },
    /// The system refused.
    #[error("cannot write `{path}`{via}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// ` (through the link to `…`)` when a link led elsewhere, or "".
        via: String,
        /// The OS error.
        source: io::Error,
    },
}

fn shown(p: &Path) -> String {
    p.display().to_string()
}

/// Where writing `path` leads, without creating, opening or changing anything.
pub fn plan(path: &Path) -> Result<Target, OutputError> {
    let given = shown(path);
    let mut cur = path.to_path_buf();
    for _ in 0..=MAX_LINKS {
        let via = if cur == path {
            String::new()
        } else {
            format!(" (through the link to `{}`)", cur.display())
        };
        let io_err = |source: io::Error| OutputError::Io {
            path: given.clone(),
            via: via.clone(),
            source,
        };
        let (dir, name) = split(&cur);
        let Some(name) = name else {
            // `/`, `..` or `x/..`: a directory, if anything.
            return Err(if cur.is_dir() {
                OutputError::IsDir {
                    path: given,
                    via: String::new(),
                }
            } else {
                io_err(io::Error::from(io::ErrorKind::InvalidInput))
            });
        };
        let dir = match fs::canonicalize(&dir) {
            Ok(d) if d.is_dir() => d,
            Ok(_) => {
                return Err(OutputError::NotADir {
                    path: given,
                    dir: shown(&dir),
                });
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return Err(OutputError::MissingDir {
                    path: given,
                    dir: shown(&dir),
                });
            }
            Err(e) if e.raw_os_error() == Some(libc::ENOTDIR) => {
                return Err(OutputError::NotADir {
                    path: given,
                    dir: shown(&dir),
                });
            }
            Err(e) => return Err(io_err(e)),
        };
        let full = dir.join(&name);
        if let Some(fd) = own_descriptor(&full) {
            return Ok(Target::Descriptor(fd));
        }
        let meta = match fs::symlink_metadata(&full) {
            Ok(m) => m,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Target::File(full)),
            Err(e) => return Err(io_err(e)),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let to = fs::read_link(&full).map_err(io_err)?;
            cur = if to.is_absolute() { to } else { dir.join(to) };
            continue;
        }
        if kind.is_dir() {
            return Err(OutputError::IsDir { path: given, via });
        }
        if kind.is_file() {
            return Ok(Target::File(full));
        }
        if kind.is_socket() {
            return Ok(Target::Socket(full));
        }
        return Ok(Target::Direct(full));
    }
    Err(OutputError::LinkLoop { path: given })
}

/// The directory part (`.` for a bare name) and the last component, if it is a name.
fn split(p: &Path) -> (PathBuf, Option<std::ffi::OsString>) {
    match p.components().next_back() {
        Some(Component::Normal(name)) => {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            (dir, Some(name.to_os_string()))
        }
        _ => (p.to_path_buf(), None),
    }
}

/// `N` when `p` (its directories resolved) is `/proc/<this pid>/fd/N` or
/// `/proc/<this pid>/task/<tid>/fd/N`: one of this process's descriptors.
fn own_descriptor(p: &Path) -> Option<i32> {
    let parts: Vec<&str> = p
        .components()
        .map(|c| c.as_os_str().to_str().unwrap_or(""))
        .collect();
    let pid = std::process::id().to_string();
    let fd = match parts.as_slice() {
        ["/", "proc", p, "fd", n] if *p == pid => n,
        ["/", "proc", p, "task", _, "fd", n] if *p == pid => n,
        _ => return None,
    };
    fd.parse().ok()
}

/// Writes `bytes` to `path` by the rules of this module (see the module docs).
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut sink = open(path)?;
    sink.put(bytes)?;
    sink.commit()
}

/// An output being written by the rules of this module, piece by piece: a regular file's
/// replacement is staged beside it and put in place by [`Sink::commit`] (dropped without it,
/// the file is as it was); a device, pipe, socket or descriptor is written as the pieces come.
pub struct Sink {
    given: PathBuf,
    at: PathBuf,
    to: Writer,
}

/// Where a [`Sink`]'s bytes go.
enum Writer {
    Staged(super::atomic::Staged),
    Stream(Box<dyn Write>),
}

/// Opens `path` for writing by the rules of this module (nothing is replaced until
/// [`Sink::commit`]).
pub fn open(path: &Path) -> Result<Sink, OutputError> {
    let target = plan(path)?;
    let (at, to) = match &target {
        Target::File(at) => (
            at.clone(),
            super::atomic::Staged::create(at).map(Writer::Staged),
        ),
        Target::Direct(at) => (
            at.clone(),
            fs::OpenOptions::new()
                .write(true)
                .open(at)
                .map(|f| Writer::Stream(Box::new(f))),
        ),
        Target::Socket(at) => (
            at.clone(),
            std::os::unix::net::UnixStream::connect(at).map(|s| Writer::Stream(Box::new(s))),
        ),
        Target::Descriptor(fd) => (
            path.to_path_buf(),
            duplicate(*fd).map(|f| Writer::Stream(Box::new(f))),
        ),
    };
    let to = to.map_err(|e| io_error(path, &at, e))?;
    Ok(Sink {
        given: path.to_path_buf(),
        at,
        to,
    })
}

impl Sink {
    /// Writes the next piece.
    pub fn put(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        let r = match &mut self.to {
            Writer::Staged(s) => s.write_all(bytes),
            Writer::Stream(w) => w.write_all(bytes),
        };
        r.map_err(|e| io_error(&self.given, &self.at, e))
    }

    /// Finishes the output: a staged file fsynced and renamed into place, a stream flushed.
    pub fn commit(self) -> Result<(), OutputError> {
        let r = match self.to {
            Writer::Staged(s) => s.commit(),
            Writer::Stream(mut w) => w.flush(),
        };
        r.map_err(|e| io_error(&self.given, &self.at, e))
    }
}

/// The error `source` on the output `given`, naming the link's target `at` where they differ.
fn io_error(given: &Path, at: &Path, source: io::Error) -> OutputError {
    let via = if at == given {
        String::new()
    } else {
        format!(" (through the link to `{}`)", at.display())
    };
    OutputError::Io {
        path: shown(given),
        via,
        source,
    }
}

/// A duplicate of this process's descriptor `fd` (so the original stays open).
fn duplicate(fd: i32) -> io::Result<fs::File> {
    use std::os::fd::{FromRawFd, OwnedFd};
    // SAFETY: dup either fails (checked) or returns a new descriptor that nothing else owns.
    let dup = unsafe { libc::dup(fd) };
    if dup < 0 {
        return Err(io::Error::last_os_error());
    }
    // SAFETY: `dup` is a fresh, open descriptor owned by nothing else.
    Ok(fs::File::from(unsafe { OwnedFd::from_raw_fd(dup) }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_name_is_a_file_in_its_resolved_directory() {
        let dir = tempfile::tempdir().unwrap();
        let real = fs::canonicalize(dir.path()).unwrap();
        assert_eq!(
            plan(&dir.path().join("a.csv")).unwrap(),
            Target::File(real.join("a.csv"))
        );
    }

    #[test]
    fn links_are_followed_to_their_target() {
        let dir = tempfile::tempdir().unwrap();
        let real = fs::canonicalize(dir.path()).unwrap();
        fs::create_dir(dir.path().join("sub")).unwrap();
        std::os::unix::fs::symlink("sub/t.csv", dir.path().join("l1")).unwrap();
        std::os::unix::fs::symlink("l1", dir.path().join("l2")).unwrap();
        assert_eq!(
            plan(&dir.path().join("l2")).unwrap(),
            Target::File(real.join("sub/t.csv"))
        );
        std::os::unix::fs::symlink("loop", dir.path().join("loop")).unwrap();
        assert!(matches!(
            plan(&dir.path().join("loop")),
            Err(OutputError::LinkLoop { .. })
        ));
        std::os::unix::fs::symlink("sub", dir.path().join("ld")).unwrap();
        let e = plan(&dir.path().join("ld")).unwrap_err().to_string();
        assert!(e.contains("is a directory") && e.contains("sub"), "{e}");
    }

    #[test]
    fn directories_and_missing_parents_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let e = plan(dir.path()).unwrap_err().to_string();
        assert!(e.contains("it is a directory"), "{e}");
        let e = plan(&dir.path().join("no/x.csv")).unwrap_err().to_string();
        assert!(e.contains("does not exist") && e.contains("no"), "{e}");
        fs::write(dir.path().join("f"), "").unwrap();
        let e = plan(&dir.path().join("f/x.csv")).unwrap_err().to_string();
        assert!(e.contains("is not a directory"), "{e}");
        assert!(matches!(
            plan(Path::new("/")),
            Err(OutputError::IsDir { .. })
        ));
    }

    #[test]
    fn own_descriptors_are_recognised() {
        assert_eq!(
            plan(Path::new("/dev/stdout")).unwrap(),
            Target::Descriptor(1)
        );
        assert_eq!(plan(Path::new("/dev/fd/2")).unwrap(), Target::Descriptor(2));
        assert_eq!(
            plan(Path::new("/proc/self/fd/1")).unwrap(),
            Target::Descriptor(1)
        );
    }

    #[test]
    fn devices_are_direct() {
        // Only looked at, never written.
        assert_eq!(
            plan(Path::new("/dev/null")).unwrap(),
            Target::Direct("/dev/null".into())
        );
    }
}
