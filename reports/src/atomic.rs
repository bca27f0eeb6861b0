//! Atomic file writes: write to a temporary name in the target's folder, then
//! rename over the target.
//!
//! A reader never sees a half-written output, and a failed write leaves
//! neither a partial target nor the temporary file behind: the temporary is
//! removed when an [`AtomicFile`] is dropped without [`AtomicFile::commit`].
//! The rename is atomic because source and target are in the same folder
//! (same file system).

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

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

/// Distinguishes the temporaries of several writers in one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A file being written under a temporary name, renamed to its target on
/// [`commit`](Self::commit), removed if dropped before.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    file: Option<BufWriter<File>>,
}

/// The temporary name used for `target`: a hidden file in the same folder,
/// unique per process and writer.
fn temp_path(target: &Path) -> Result<PathBuf> {
    let name = target.file_name().ok_or_else(|| {
        Error::Invalid(format!(
            "output path `{}` does not name a file",
            target.display()
        ))
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let temp_name = format!(
        ".{}.{}-{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        n
    );
    Ok(target.with_file_name(temp_name))
}

impl AtomicFile {
    /// Opens a new temporary file beside `target` (which need not exist; its
    /// folder must).
    pub fn create(target: &Path) -> Result<Self> {
        let temp = temp_path(target)?;
        let file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)
            .map_err(|source| Error::Io {
                action: "create temporary file",
                path: temp.clone(),
                source,
            })?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            file: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        // `file` is `Some` from `create` until `commit` consumes `self`.
        self.file
            .as_mut()
            .expect("AtomicFile writer used after commit")
    }

    /// Wraps an I/O error of a write into the temporary file.
    pub fn write_error(&self, source: std::io::Error) -> Error {
        Error::Io {
            action: "write",
            path: self.temp.clone(),
            source,
        }
    }

    /// Flushes, syncs to disk and renames the temporary over the target.
    pub fn commit(self) -> Result<()> {
        self.commit_with(Durability::Synced)
    }

    /// Flushes, syncs to disk when `durability` says so, and renames the
    /// temporary over the target.
    pub fn commit_with(mut self, durability: Durability) -> Result<()> {
        let writer = self
            .file
            .take()
            .expect("AtomicFile committed twice (impossible: commit takes self)");
        let file = writer.into_inner().map_err(|e| Error::Io {
            action: "flush",
            path: self.temp.clone(),
            source: e.into_error(),
        })?;
        if durability == Durability::Synced {
            file.sync_all().map_err(|source| Error::Io {
                action: "sync",
                path: self.temp.clone(),
                source,
            })?;
        }
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(|source| Error::Io {
            action: "rename temporary file to",
            path: self.target.clone(),
            source,
        })?;
        // Renamed: nothing left to clean up in `drop`.
        self.temp = PathBuf::new();
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.temp.as_os_str().is_empty() {
            self.file = None;
            // Best effort: the temporary may already be gone.
            let _ = std::fs::remove_file(&self.temp);
        }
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
            assert_eq!(entries(dir.path()).len(), 1);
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
