//! Output folders and streamed CSV files of a run.
//!
//! A run writes into a temporary sibling folder and renames it into place only
//! when everything succeeded, so a failed run never leaves a partial output
//! folder behind. An existing output folder is replaced only when it looks
//! like an earlier `mii` output (it holds `summary.json`) or is empty.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A folder being written: a temporary sibling until [`OutputDir::commit`].
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_owned(),
        source,
    }
}

impl OutputDir {
    /// Start writing the folder `target` (its parent is created if missing).
    pub fn create(target: &Path) -> Result<Self> {
        let name = target
            .file_name()
            .ok_or_else(|| Error::Config {
                path: target.to_owned(),
                message: "output folder has no name".into(),
            })?
            .to_string_lossy()
            .into_owned();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| io(&parent, e))?;
        if target.exists() {
            check_replaceable(target)?;
        }
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).map_err(|e| io(&tmp, e))?;
        }
        std::fs::create_dir(&tmp).map_err(|e| io(&tmp, e))?;
        Ok(Self {
            target: target.to_owned(),
            tmp,
            committed: false,
        })
    }

    /// Where to write files now.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The final folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// A file inside the folder being written.
    pub fn file(&self, name: &str) -> PathBuf {
        self.tmp.join(name)
    }

    /// Move the finished folder into place, replacing an earlier output.
    pub fn commit(mut self) -> Result<PathBuf> {
        if self.target.exists() {
            check_replaceable(&self.target)?;
            std::fs::remove_dir_all(&self.target).map_err(|e| io(&self.target, e))?;
        }
        std::fs::rename(&self.tmp, &self.target).map_err(|e| io(&self.target, e))?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

fn check_replaceable(target: &Path) -> Result<()> {
    if !target.is_dir() {
        return Err(Error::Config {
            path: target.to_owned(),
            message: "output path exists and is not a folder".into(),
        });
    }
    let mut entries = std::fs::read_dir(target).map_err(|e| io(target, e))?;
    let empty = entries.next().is_none();
    if empty || target.join("summary.json").exists() {
        Ok(())
    } else {
        Err(Error::Config {
            path: target.to_owned(),
            message:
                "output folder exists and does not look like an mii output (no summary.json); \
                      refusing to replace it"
                    .into(),
        })
    }
}

/// A CSV file written row by row with a fixed header; every value must be
/// finite (a NaN or infinity is an error naming the column and time).
pub struct CsvStream {
    path: PathBuf,
    out: BufWriter<File>,
    columns: Vec<String>,
    line: String,
}

impl CsvStream {
    /// Create the file and write its header.
    pub fn create(path: &Path, columns: Vec<String>) -> Result<Self> {
        let f = File::create(path).map_err(|e| io(path, e))?;
        let mut out = BufWriter::with_capacity(1 << 16, f);
        writeln!(out, "{}", columns.join(",")).map_err(|e| io(path, e))?;
        Ok(Self {
            path: path.to_owned(),
            out,
            columns,
            line: String::with_capacity(256),
        })
    }

    /// The header.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Append one row of numbers (as many as columns).
    pub fn row(&mut self, values: &[f64]) -> Result<()> {
        use std::fmt::Write as _;
        debug_assert_eq!(values.len(), self.columns.len());
        self.line.clear();
        for (i, v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    quantity: format!("{} in {}", self.columns[i], self.path.display()),
                    t: values[0],
                });
            }
            if i > 0 {
                self.line.push(',');
            }
            let _ = write!(self.line, "{v}");
        }
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .map_err(|e| io(&self.path, e))
    }

    /// Append one row of already formatted fields.
    pub fn text_row(&mut self, fields: &[String]) -> Result<()> {
        writeln!(self.out, "{}", fields.join(",")).map_err(|e| io(&self.path, e))
    }

    /// Flush and close.
    pub fn finish(mut self) -> Result<()> {
        self.out.flush().map_err(|e| io(&self.path, e))
    }
}

/// Write `value` as pretty JSON to `path`.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::Config {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    std::fs::write(path, text + "\n").map_err(|e| io(path, e))
}

/// Write `bytes` to `path` atomically (temporary name in the same folder,
/// then rename; nothing is left behind on error).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(reports::write_bytes_atomic(path, bytes)?)
}
