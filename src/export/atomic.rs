//! Regular files are written under a temporary name beside the target and renamed into place,
//! so a failed or interrupted run never leaves a half-written or truncated file. Only regular
//! files (and new names) are replaced that way; `export::output` follows links and writes
//! devices, pipes and sockets directly.

use std::fs;
use std::io::{self, Write};
use std::os::unix::fs::{MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

/// A fresh temporary name in `target`'s directory: `.NAME.tmp-PID-N`.
fn temp_name(target: &Path, n: u32) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    target.with_file_name(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// Replaces the regular file `target` (or creates it) atomically: a temporary file in the same
/// directory, written and fsynced, given the old file's permissions (and owner, where the
/// process may), then renamed over it, and the directory fsynced. `target` must not be a link,
/// a device or a directory: `export::output::plan` decides that.
pub fn replace(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut staged = Staged::create(target)?;
    staged.write_all(bytes)?;
    staged.commit()
}

/// A replacement of the regular file `target` being written: the temporary file beside it,
/// written as it comes ([`Write`]), and put in place by [`Staged::commit`]. Dropped without
/// a commit (a failure half-way, an error), the temporary file is removed and `target` is as
/// it was.
pub struct Staged {
    target: PathBuf,
    tmp: PathBuf,
    file: Option<fs::File>,
}

impl Staged {
    /// Opens a fresh temporary file beside `target`, with the old file's permissions and
    /// owner (where the process may), or 0666 less the umask for a new file.
    pub fn create(target: &Path) -> io::Result<Staged> {
        static COUNTER: AtomicU32 = AtomicU32::new(0);
        let old = match fs::metadata(target) {
            Ok(m) => Some(m),
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(e),
        };
        let (tmp, f) = loop {
            let tmp = temp_name(target, COUNTER.fetch_add(1, Ordering::Relaxed));
            // A new file gets 0666 less the umask, as `File::create` would give.
            let mode = old
                .as_ref()
                .map_or(0o666, |m| m.permissions().mode() & 0o7777);
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .mode(mode)
                .open(&tmp)
            {
                Ok(f) => break (tmp, f),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        };
        let staged = Staged {
            target: target.to_path_buf(),
            tmp,
            file: Some(f),
        };
        if let (Some(m), Some(f)) = (&old, &staged.file) {
            // The umask applied to `mode` above; the old file's bits are set exactly.
            f.set_permissions(fs::Permissions::from_mode(m.permissions().mode() & 0o7777))?;
            // Keep the owner where allowed (root writing someone's file); otherwise the
            // writer owns the new file, as with any editor that saves by rename.
            let _ = std::os::unix::fs::fchown(f, Some(m.uid()), Some(m.gid()));
        }
        Ok(staged)
    }

    /// Fsyncs the temporary file, renames it over the target and fsyncs the directory.
    pub fn commit(mut self) -> io::Result<()> {
        let f = self.file.take().expect("not yet committed");
        f.sync_all()?;
        drop(f);
        fs::rename(&self.tmp, &self.target)?;
        if let Some(dir) = self.target.parent().filter(|d| !d.as_os_str().is_empty()) {
            // The rename itself is durable once the directory is on disk.
            if let Ok(d) = fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }
}

impl Write for Staged {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file.as_mut().expect("not yet committed").write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.as_mut().expect("not yet committed").flush()
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        // Not committed (or the commit failed): the temporary file goes.
        if self.file.take().is_some() || self.tmp.exists() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_existing_file_keeps_its_mode_and_no_temporary_file_is_left() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        fs::write(&p, "old").unwrap();
        fs::set_permissions(&p, fs::Permissions::from_mode(0o600)).unwrap();
        replace(&p, b"new").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(
            fs::metadata(&p).unwrap().permissions().mode() & 0o7777,
            0o600
        );
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_staged_file_dropped_unfinished_leaves_the_old_one_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        fs::write(&p, "old").unwrap();
        let mut s = Staged::create(&p).unwrap();
        s.write_all(b"half of the new").unwrap();
        drop(s);
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
        let mut s = Staged::create(&p).unwrap();
        s.write_all(b"new, ").unwrap();
        s.write_all(b"in two writes").unwrap();
        s.commit().unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "new, in two writes");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
