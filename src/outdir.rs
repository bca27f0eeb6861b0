//! Output folders: a command writes only inside its output folder, never
//! deletes or replaces a file it did not write, and replaces its own
//! earlier output atomically, file by file.
//!
//! # The rules
//!
//! * The folder may be missing (it is created) or empty.
//! * A folder that holds anything is refused unless the caller says
//!   `replace` (`--force`). Then only the files an earlier run of the
//!   toolkit wrote there, as listed in its manifest
//!   ([`MANIFEST`], `.mii-manifest.json`), are replaced; every other file is
//!   left alone, and a new output that would overwrite a file the manifest
//!   does not list is refused, naming it.
//! * Files are written into a staging folder inside the output folder
//!   (`.mii-staging-<pid>`). On [`OutputDir::commit`] the earlier outputs
//!   are moved aside (`.mii-old-<pid>`), the new ones renamed into place,
//!   the manifest replaced (write to a temporary name, then rename) and the
//!   old ones removed. A failed run removes its staging folder (and the
//!   output folder, when the run created it and it is empty again).
//! * One run at a time: a lock file (`.mii-lock`, holding the process id)
//!   refuses a second run into the same folder while the first is alive. A
//!   lock, staging or old-output folder left by a killed run is removed
//!   (it holds only this toolkit's files) and reported as a notice.
//! * Resumable runs (`mii-sweep --resume`): top-level entries of the
//!   staging folder whose names start with [`SCRATCH_PREFIX`] are the run's
//!   scratch (checkpoints), never published. A staging folder holding
//!   [`RESUME_MARKER`] is kept when the run fails (its scratch only) and,
//!   opened with `resume`, the staging folder of a killed or failed run is
//!   taken over with its scratch instead of being removed.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The manifest of an output folder: the files (relative paths) the
/// toolkit wrote there.
pub const MANIFEST: &str = ".mii-manifest.json";
/// The lock file of a folder being written.
pub const LOCK: &str = ".mii-lock";
/// Top-level names in a staging folder that are scratch, not outputs.
pub const SCRATCH_PREFIX: &str = ".mii-";
/// The file that makes a staging folder resumable (written by the run).
pub const RESUME_MARKER: &str = ".mii-resume.json";
const STAGING_PREFIX: &str = ".mii-staging-";
const OLD_PREFIX: &str = ".mii-old-";

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::io(path, source)
}

/// A folder being written: files go to a staging folder inside it until
/// [`OutputDir::commit`].
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    /// The folders this run created (the target and missing parents), deepest first.
    created: Vec<PathBuf>,
    committed: bool,
    /// The staging folder is that of an interrupted run, taken over.
    pub resumed: bool,
    /// What the user should be told (stale folders of killed runs removed).
    pub notices: Vec<String>,
}

/// The manifest file's content.
#[derive(Debug, Default, serde::Serialize, serde::Deserialize)]
struct Manifest {
    /// What wrote the folder.
    writer: String,
    /// The files, relative to the folder, `/`-separated.
    files: Vec<String>,
}

fn read_manifest(target: &Path) -> Result<Option<Manifest>> {
    let p = target.join(MANIFEST);
    match std::fs::read_to_string(&p) {
        Ok(t) => serde_json::from_str(&t).map(Some).map_err(|e| {
            Error::config(
                &p,
                format!("unreadable manifest of an earlier output ({e}): remove it by hand"),
            )
        }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io(&p, e)),
    }
}

/// Every file below `dir` (relative, `/`-separated), sorted.
fn list_files(dir: &Path) -> Result<Vec<String>> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        let here = dir.join(&rel);
        for e in std::fs::read_dir(&here).map_err(|e| io(&here, e))? {
            let e = e.map_err(|e| io(&here, e))?;
            let r = rel.join(e.file_name());
            if e.file_type().map_err(|x| io(&e.path(), x))?.is_dir() {
                stack.push(r);
            } else {
                out.push(r.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    out.sort();
    Ok(out)
}

fn pid_alive(pid: u32) -> bool {
    // Linux and most Unixes: a live process has /proc/<pid>; elsewhere,
    // assume alive (the lock must then be removed by hand).
    if Path::new("/proc/self").exists() {
        Path::new(&format!("/proc/{pid}")).exists()
    } else {
        true
    }
}

impl OutputDir {
    /// Start writing the folder `target` (created with its parents when
    /// missing). `replace`: an existing output of the toolkit may be
    /// replaced (see the module's rules).
    pub fn create(target: &Path, replace: bool) -> Result<Self> {
        Self::open(target, replace, false)
    }

    /// [`Self::create`]; with `resume`, the staging folder an interrupted
    /// run left (one holding [`RESUME_MARKER`]) is taken over with its
    /// scratch entries ([`Self::resumed`] is then true); its other files
    /// are removed.
    pub fn open(target: &Path, replace: bool, resume: bool) -> Result<Self> {
        if target.exists() && !target.is_dir() {
            return Err(Error::config(
                target,
                "output path exists and is not a folder: expected a folder (or a new name)",
            ));
        }
        let mut created = Vec::new();
        let mut p = target.to_path_buf();
        while !p.as_os_str().is_empty() && !p.exists() {
            created.push(p.clone());
            if !p.pop() {
                break;
            }
        }
        std::fs::create_dir_all(target).map_err(|e| io(target, e))?;
        let mut notices = Vec::new();
        let lock = target.join(LOCK);
        take_lock(&lock, &mut notices)?;
        let mut dir = Self {
            target: target.to_owned(),
            staging: target.join(format!("{STAGING_PREFIX}{}", std::process::id())),
            created,
            committed: false,
            resumed: false,
            notices,
        };
        let ours = |f: &String| {
            let first = f.split('/').next().unwrap_or("");
            f == LOCK || first.starts_with(STAGING_PREFIX) || first.starts_with(OLD_PREFIX)
        };
        let existing: Vec<String> = list_files(target)?
            .into_iter()
            .filter(|f| !ours(f))
            .collect();
        if !existing.is_empty() && !replace {
            return Err(Error::config(
                target,
                format!(
                    "output folder exists and is not empty ({} files, e.g. {}): choose a new \
                     folder, or add --force to replace the files an earlier mii run wrote there \
                     (any other file is left alone)",
                    existing.len(),
                    existing[0]
                ),
            ));
        }
        if resume {
            dir.take_over()?;
        }
        dir.clean_stale()?;
        if !dir.resumed {
            std::fs::create_dir(&dir.staging).map_err(|e| io(&dir.staging, e))?;
        }
        Ok(dir)
    }

    /// Takes over the resumable staging folder of an interrupted run (the
    /// one whose marker is newest), keeping only its scratch entries.
    fn take_over(&mut self) -> Result<()> {
        let mut best: Option<(std::time::SystemTime, PathBuf)> = None;
        for e in std::fs::read_dir(&self.target).map_err(|e| io(&self.target, e))? {
            let e = e.map_err(|e| io(&self.target, e))?;
            let name = e.file_name().to_string_lossy().into_owned();
            let marker = e.path().join(RESUME_MARKER);
            if name.starts_with(STAGING_PREFIX) && e.path() != self.staging && marker.is_file() {
                let t = std::fs::metadata(&marker)
                    .and_then(|m| m.modified())
                    .unwrap_or(std::time::UNIX_EPOCH);
                if best.as_ref().is_none_or(|(b, _)| t > *b) {
                    best = Some((t, e.path()));
                }
            }
        }
        let Some((_, from)) = best else {
            self.notices
                .push("--resume: no interrupted run in the output folder: starting afresh".into());
            return Ok(());
        };
        std::fs::rename(&from, &self.staging).map_err(|e| io(&from, e))?;
        for e in std::fs::read_dir(&self.staging).map_err(|e| io(&self.staging, e))? {
            let e = e.map_err(|e| io(&self.staging, e))?;
            if !e.file_name().to_string_lossy().starts_with(SCRATCH_PREFIX) {
                remove_entry(&e.path())?;
            }
        }
        self.resumed = true;
        self.notices.push(format!(
            "resuming the interrupted run left in {}",
            from.display()
        ));
        Ok(())
    }

    /// Removes staging and old-output folders of killed runs (named with
    /// this toolkit's prefixes and holding only its files), with a notice.
    fn clean_stale(&mut self) -> Result<()> {
        for e in std::fs::read_dir(&self.target).map_err(|e| io(&self.target, e))? {
            let e = e.map_err(|e| io(&self.target, e))?;
            let name = e.file_name().to_string_lossy().into_owned();
            // The manifest's temporary of a run killed while it wrote it
            // (`reports::AtomicFile` names it `.<name>.<random>.tmp`).
            if name.starts_with(&format!(".{MANIFEST}.")) && name.ends_with(".tmp") {
                let p = e.path();
                std::fs::remove_file(&p).map_err(|x| io(&p, x))?;
                continue;
            }
            if (name.starts_with(STAGING_PREFIX) || name.starts_with(OLD_PREFIX))
                && e.path() != self.staging
            {
                let p = e.path();
                let resumable = p.join(RESUME_MARKER).is_file();
                std::fs::remove_dir_all(&p).map_err(|x| io(&p, x))?;
                self.notices.push(format!(
                    "removed {} left by an interrupted run{}",
                    p.display(),
                    if resumable {
                        " (it held checkpoints: --resume would have continued that run)"
                    } else {
                        ""
                    }
                ));
            }
        }
        Ok(())
    }

    /// Where to write files now (the staging folder).
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The final folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// A file inside the folder being written.
    pub fn file(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Move the finished files into place, replacing the earlier output's
    /// files (and only those), and write the manifest. `writer` names the
    /// command for the manifest.
    pub fn commit(mut self, writer: &str) -> Result<PathBuf> {
        let new: Vec<String> = list_files(&self.staging)?
            .into_iter()
            .filter(|f| {
                !f.split('/')
                    .next()
                    .unwrap_or("")
                    .starts_with(SCRATCH_PREFIX)
            })
            .collect();
        let old = read_manifest(&self.target)?.unwrap_or_default();
        let old_set: std::collections::BTreeSet<&str> =
            old.files.iter().map(String::as_str).collect();
        // Refuse to overwrite what the earlier run did not write.
        for f in &new {
            let p = self.target.join(f);
            if p.exists() && !old_set.contains(f.as_str()) {
                // A refused run leaves nothing: not even its checkpoints.
                let _ = std::fs::remove_file(self.staging.join(RESUME_MARKER));
                return Err(Error::config(
                    &p,
                    "exists and was not written by mii (not in the folder's .mii-manifest.json): \
                     refusing to overwrite it; move it away or choose another output folder",
                ));
            }
        }
        // First a manifest that lists the earlier and the new files: a run
        // killed while it moves files leaves only files the manifest names.
        let mut union: Vec<String> = old.files.iter().chain(&new).cloned().collect();
        union.sort();
        union.dedup();
        write_manifest(&self.target, writer, union)?;
        // Earlier outputs aside, new ones in, manifest, old ones removed.
        let aside = self
            .target
            .join(format!("{OLD_PREFIX}{}", std::process::id()));
        for f in &old.files {
            let from = self.target.join(f);
            if from.exists() {
                let to = aside.join(f);
                if let Some(parent) = to.parent() {
                    std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
                }
                std::fs::rename(&from, &to).map_err(|e| io(&from, e))?;
            }
        }
        for f in &new {
            let to = self.target.join(f);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
            }
            let from = self.staging.join(f);
            std::fs::rename(&from, &to).map_err(|e| io(&to, e))?;
        }
        write_manifest(&self.target, writer, new)?;
        if aside.exists() {
            std::fs::remove_dir_all(&aside).map_err(|e| io(&aside, e))?;
        }
        // Empty folders left by the earlier output's files (e.g. plots/).
        for f in &old.files {
            let mut p = self.target.join(f);
            while p.pop() && p != self.target {
                if std::fs::remove_dir(&p).is_err() {
                    break;
                }
            }
        }
        std::fs::remove_dir_all(&self.staging).map_err(|e| io(&self.staging, e))?;
        self.committed = true;
        let _ = std::fs::remove_file(self.target.join(LOCK));
        Ok(self.target.clone())
    }
}

impl OutputDir {
    /// True when the staging folder holds a scratch folder with something
    /// in it (checkpoints worth keeping for `--resume`).
    fn has_scratch(&self) -> bool {
        let Ok(rd) = std::fs::read_dir(&self.staging) else {
            return false;
        };
        rd.flatten().any(|e| {
            e.file_name().to_string_lossy().starts_with(SCRATCH_PREFIX)
                && std::fs::read_dir(e.path()).is_ok_and(|mut d| d.next().is_some())
        })
    }
}

/// Removes a file or a folder with everything in it.
fn remove_entry(p: &Path) -> Result<()> {
    let r = if p.is_dir() {
        std::fs::remove_dir_all(p)
    } else {
        std::fs::remove_file(p)
    };
    r.map_err(|e| io(p, e))
}

/// Writes the manifest of `target` (temporary name, then rename).
fn write_manifest(target: &Path, writer: &str, files: Vec<String>) -> Result<()> {
    let manifest = Manifest {
        writer: format!("{writer} {}", env!("CARGO_PKG_VERSION")),
        files,
    };
    let text = serde_json::to_string_pretty(&manifest)
        .map_err(|e| Error::Internal(format!("manifest: {e}")))?;
    reports::write_bytes_atomic(&target.join(MANIFEST), (text + "\n").as_bytes())?;
    Ok(())
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed && self.staging.join(RESUME_MARKER).is_file() && self.has_scratch() {
            // A resumable run that failed: keep its scratch (checkpoints)
            // for `--resume`, remove its other files and the lock.
            if let Ok(rd) = std::fs::read_dir(&self.staging) {
                for e in rd.flatten() {
                    if !e.file_name().to_string_lossy().starts_with(SCRATCH_PREFIX) {
                        let _ = remove_entry(&e.path());
                    }
                }
            }
            let _ = std::fs::remove_file(self.target.join(LOCK));
        } else if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
            let _ = std::fs::remove_file(self.target.join(LOCK));
            // The folders this run made, only when empty again (never a
            // folder holding anything).
            for p in &self.created {
                if std::fs::remove_dir(p).is_err() {
                    break;
                }
            }
        }
    }
}

/// Take the folder's lock: refuse while another live run holds it; take
/// over (with a notice) a lock whose process is gone.
fn take_lock(lock: &Path, notices: &mut Vec<String>) -> Result<()> {
    for _ in 0..2 {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(lock)
        {
            Ok(mut f) => {
                writeln!(f, "{}", std::process::id()).map_err(|e| io(lock, e))?;
                return Ok(());
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let holder = std::fs::read_to_string(lock)
                    .ok()
                    .and_then(|t| t.trim().parse::<u32>().ok());
                match holder {
                    Some(pid) if pid_alive(pid) && pid != std::process::id() => {
                        return Err(Error::config(
                            lock.parent().unwrap_or(lock),
                            format!(
                                "another mii run (process {pid}) is writing this folder: wait \
                                 for it to finish or choose another output folder"
                            ),
                        ));
                    }
                    _ => {
                        std::fs::remove_file(lock).map_err(|e| io(lock, e))?;
                        notices.push(format!(
                            "removed the lock {} of a run that is no longer alive",
                            lock.display()
                        ));
                    }
                }
            }
            Err(e) => return Err(io(lock, e)),
        }
    }
    Err(Error::config(
        lock,
        "could not take the output folder's lock",
    ))
}

/// A streamed CSV file of a run inside its staging folder (no fsync: the
/// folder's commit publishes it): [`reports::CsvStream`], the project's one
/// CSV writer (finite values only; a NaN names its column and time).
pub fn csv_stream(path: &Path, columns: Vec<String>) -> Result<reports::CsvStream> {
    Ok(reports::CsvStream::create(path, columns)?.durability(reports::Durability::Staged))
}

/// Write `value` as pretty JSON to `path`.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::Internal(format!("{}: {e}", path.display())))?;
    Ok(reports::write_bytes_atomic_with(
        path,
        (text + "\n").as_bytes(),
        reports::Durability::Staged,
    )?)
}

/// Write `bytes` to `path` atomically (temporary name in the same folder,
/// then rename; nothing is left behind on error).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(reports::write_bytes_atomic(path, bytes)?)
}
