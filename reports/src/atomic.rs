//! Atomic file writes: write a temporary file in the target's folder, then
//! rename it over the target.
//!
//! A reader never sees a half-written output, and a failed write leaves
//! neither a partial target nor the temporary file behind: the temporary
//! (a `tempfile` named file, `.<name>.<random>.tmp`) is removed when an
//! [`AtomicFile`] is dropped without [`AtomicFile::commit`], and when the
//! rename fails. The rename is atomic because source and target are in the
//! same folder (same file system). The file gets the permissions
//! `File::create` would give it (`0o666` less the umask), not the `0o600`
//! of a plain temporary file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::TempPath;

use crate::error::{Error, Result};

/// What a commit does before the rename.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Durability {
    /// `fsync` the file first: after the rename the content is on disk (a
    /// file that stands on its own).
    Synced,
    /// No `fsync`: for files inside a folder that is itself published as a
    /// whole by a rename (a run's staging folder), where readers never see
    /// the folder before it is complete; saves one disk flush per file
    /// (0.7 ms each here, a fifth of the default sweep's plot time).
    Staged,
}

/// A file being written under a temporary name, renamed to its target on
/// [`commit`](Self::commit), removed if dropped before.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    /// The temporary's path; deletes the file when dropped.
    temp: TempPath,
    file: BufWriter<File>,
}

impl AtomicFile {
    /// Opens a new temporary file beside `target` (which need not exist; its
    /// folder must).
    pub fn create(target: &Path) -> Result<Self> {
        let name = target.file_name().ok_or_else(|| {
            Error::Invalid(format!(
                "output path `{}` does not name a file",
                target.display()
            ))
        })?;
        let folder = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut prefix = std::ffi::OsString::from(".");
        prefix.push(name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            // Masked by the umask, as for `File::create`.
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let temp = builder.tempfile_in(folder).map_err(|source| Error::Io {
            action: "create a temporary file beside",
            path: target.to_path_buf(),
            source,
        })?;
        let (file, temp) = temp.into_parts();
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            file: BufWriter::with_capacity(1 << 16, file),
        })
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.file
    }

    /// Wraps an I/O error of a write into the temporary file.
    pub fn write_error(&self, source: std::io::Error) -> Error {
        Error::Io {
            action: "write",
            path: self.temp.to_path_buf(),
            source,
        }
    }

    /// Flushes, syncs to disk and renames the temporary over the target.
    pub fn commit(self) -> Result<()> {
        self.commit_with(Durability::Synced)
    }

    /// Flushes, syncs to disk when `durability` says so, and renames the
    /// temporary over the target (replacing it). On error the temporary is
    /// removed and an existing target is left as it was.
    pub fn commit_with(self, durability: Durability) -> Result<()> {
        let Self { target, temp, file } = self;
        let file = file.into_inner().map_err(|e| Error::Io {
            action: "flush",
            path: temp.to_path_buf(),
            source: e.into_error(),
        })?;
        if durability == Durability::Synced {
            file.sync_all().map_err(|source| Error::Io {
                action: "sync",
                path: temp.to_path_buf(),
                source,
            })?;
        }
        drop(file);
        // A failed rename gives the temporary back in the error; dropping it
        // removes the file.
        temp.persist(&target).map_err(|e| Error::Io {
            action: "rename temporary file to",
            path: target,
            source: e.error,
        })
    }
}

/// Writes `target` atomically with the bytes produced by `fill`; if `fill`
/// fails, nothing is left on disk and its error is returned.
pub fn write_atomic<F>(target: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<()>,
{
    let mut file = AtomicFile::create(target)?;
    fill(file.writer())?;
    file.commit()
}

/// Writes `bytes` to `target` atomically.
pub fn write_bytes_atomic(target: &Path, bytes: &[u8]) -> Result<()> {
    write_bytes_atomic_with(target, bytes, Durability::Synced)
}

/// Writes `bytes` to `target` atomically, synced as `durability` says.
pub fn write_bytes_atomic_with(target: &Path, bytes: &[u8], durability: Durability) -> Result<()> {
    let mut file = AtomicFile::create(target)?;
    let res = file.writer().write_all(bytes);
    res.map_err(|e| file.write_error(e))?;
    file.commit_with(durability)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_staged_write_lands_like_a_synced_one() {
        let dir = tempfile::tempdir().unwrap();
        for (name, d) in [("a.bin", Durability::Synced), ("b.bin", Durability::Staged)] {
            write_bytes_atomic_with(&dir.path().join(name), b"polar", d).unwrap();
            assert_eq!(std::fs::read(dir.path().join(name)).unwrap(), b"polar");
        }
        assert_eq!(
            entries(dir.path()),
            vec!["a.bin", "b.bin"],
            "no temporaries left"
        );
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn commit_writes_target_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.txt");
        write_bytes_atomic(&target, b"hello").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"hello");
        assert_eq!(entries(dir.path()), vec!["out.txt".to_string()]);
    }

    #[test]
    fn a_path_without_a_file_name_is_refused() {
        for p in ["", "/", "some/folder/.."] {
            let err = AtomicFile::create(Path::new(p)).unwrap_err();
            assert!(matches!(err, Error::Invalid(_)), "{p:?}: {err:?}");
        }
    }

    #[cfg(unix)]
    #[test]
    fn the_file_gets_the_permissions_of_file_create() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain.txt");
        std::fs::write(&plain, b"x").unwrap();
        let atomic = dir.path().join("atomic.txt");
        write_bytes_atomic(&atomic, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain));
    }

    #[test]
    fn replaces_existing_target_whole() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.txt");
        std::fs::write(&target, b"old content that is longer").unwrap();
        write_bytes_atomic(&target, b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
    }

    #[test]
    fn failing_fill_leaves_nothing_and_keeps_old_target() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.txt");
        std::fs::write(&target, b"old").unwrap();
        let err = write_atomic(&target, |w| {
            w.write_all(b"partial").unwrap();
            Err(Error::Invalid("fill failed on purpose".into()))
        })
        .unwrap_err();
        assert!(err.to_string().contains("on purpose"));
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        assert_eq!(entries(dir.path()), vec!["out.txt".to_string()]);
    }

    #[test]
    fn dropped_without_commit_removes_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.txt");
        {
            let mut f = AtomicFile::create(&target).unwrap();
            f.writer().write_all(b"abc").unwrap();
            f.writer().flush().unwrap();
            let names = entries(dir.path());
            assert_eq!(names.len(), 1);
            assert!(
                names[0].starts_with(".out.txt.") && names[0].ends_with(".tmp"),
                "{names:?}"
            );
        }
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn missing_folder_is_an_io_error_naming_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("no_such_folder").join("out.txt");
        let err = write_bytes_atomic(&target, b"x").unwrap_err();
        assert!(matches!(err, Error::Io { .. }), "{err:?}");
        assert!(err.to_string().contains("no_such_folder"), "{err}");
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn rename_failure_removes_temporary() {
        // The target is a non-empty folder: the rename fails after the whole
        // temporary was written; the temporary must be gone.
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.txt");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("inside"), b"x").unwrap();
        let err = write_bytes_atomic(&target, b"data").unwrap_err();
        assert!(matches!(err, Error::Io { action, .. } if action.starts_with("rename")));
        assert_eq!(entries(dir.path()), vec!["out.txt".to_string()]);
    }
}
