//! A part of a sweep (`mii-sweep --shard K/N`): its `part.json` and the
//! checks `mii merge` makes on a set of parts before joining them.
//!
//! A part holds `part.json` ([`PartFile`]), its condition records in
//! `records/` ([`super::journal`]) and `timings.json`. Every file says it is
//! part K of N of the study with a given digest; none of them is an
//! operability table, a polar or a report, which only the merge of all N
//! parts writes.

use super::journal::{ChunkInfo, Identity};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The file that makes a folder a part.
pub const PART_FILE: &str = "part.json";
/// The folder of a part's records.
pub const RECORDS_DIR: &str = "records";
/// The `format` of `part.json`.
pub const PART_FORMAT: &str = "mii-sweep-part";
/// The version of the part format.
pub const PART_VERSION: u32 = 1;

/// Where the study of a part came from, so that `mii merge` loads the same
/// study (input files are named by path in the outputs).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudySource {
    /// The study file as given on the command line (`None`: the built-in
    /// default study).
    pub path: Option<String>,
    /// The working folder of the sweep (a relative `path` is read from it).
    pub cwd: String,
}

/// The shard of a part.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// K, 1-based.
    pub k: usize,
    /// N.
    pub n: usize,
}

/// The conditions of a part.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PartConditions {
    /// Conditions of the whole study.
    pub study_total: usize,
    /// Conditions in this part.
    pub count: usize,
    /// Index of its first and last condition.
    pub first: usize,
    /// See `first`.
    pub last: usize,
    /// Which conditions a part holds.
    pub rule: String,
}

/// `part.json`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PartFile {
    /// [`PART_FORMAT`].
    pub format: String,
    /// [`PART_VERSION`].
    pub version: u32,
    /// `part K of N`.
    pub part: String,
    /// K and N.
    pub shard: Shard,
    /// The study's digest ([`crate::study::Study::digest`]).
    pub study_sha256: String,
    /// Where the study came from.
    pub study: StudySource,
    /// The mii version that wrote the part.
    pub mii_version: String,
    /// Its conditions.
    pub conditions: PartConditions,
    /// Cases in the part.
    pub cases: u64,
    /// Cases that failed.
    pub failed_cases: u64,
    /// The records files, in order, in `records/`.
    pub records: Vec<ChunkInfo>,
    /// What a part is.
    pub note: String,
}

/// The rule of [`PartConditions::rule`].
pub fn rule(k: usize, n: usize) -> String {
    format!("the conditions whose index % {n} == {}", k - 1)
}

impl PartFile {
    /// The identity of the part's records.
    pub fn identity(&self) -> Identity {
        Identity {
            study_sha256: self.study_sha256.clone(),
            shard: Some((self.shard.k, self.shard.n)),
        }
    }
}

/// A part read from its folder.
#[derive(Clone, Debug)]
pub struct Part {
    /// The folder.
    pub dir: PathBuf,
    /// Its `part.json`.
    pub file: PartFile,
}

impl Part {
    /// Reads the part in `dir` (its `part.json`, checked for what it says;
    /// the records are checked as they are read).
    pub fn read(dir: &Path) -> Result<Self> {
        let p = dir.join(PART_FILE);
        let text = match std::fs::read_to_string(&p) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let hint = if dir.join("summary.json").is_file() {
                    "a complete sweep output, not a part (only the outputs of \
                     `mii-sweep --shard K/N` are merged)"
                } else {
                    "not a part written by `mii-sweep --shard K/N` (or the part did not finish)"
                };
                return Err(Error::config(dir, format!("no {PART_FILE}: {hint}")));
            }
            Err(e) => return Err(Error::io(&p, e)),
        };
        let file: PartFile = serde_json::from_str(&text)
            .map_err(|e| Error::config(&p, format!("unreadable part file: {e}")))?;
        if file.format != PART_FORMAT || file.version != PART_VERSION {
            return Err(Error::config(
                &p,
                format!(
                    "part format {} version {}: this mii reads {PART_FORMAT} version {PART_VERSION}",
                    file.format, file.version
                ),
            ));
        }
        let Shard { k, n } = file.shard;
        if k == 0 || k > n {
            return Err(Error::config(
                &p,
                format!("shard {k}/{n}: expected 1 <= K <= N"),
            ));
        }
        let listed: usize = file.records.iter().map(|c| c.conditions).sum();
        if listed != file.conditions.count {
            return Err(Error::config(
                &p,
                format!(
                    "lists records of {listed} conditions, but says it holds {}",
                    file.conditions.count
                ),
            ));
        }
        let expected = (file.conditions.study_total + n - k) / n;
        if file.conditions.count != expected {
            return Err(Error::config(
                &p,
                format!(
                    "holds {} conditions: part {k} of {n} of a study of {} conditions has {expected}",
                    file.conditions.count, file.conditions.study_total
                ),
            ));
        }
        for c in &file.records {
            let f = dir.join(RECORDS_DIR).join(&c.file);
            match std::fs::metadata(&f) {
                Ok(m) if m.len() == c.bytes => {}
                Ok(m) => {
                    return Err(Error::config(
                        &f,
                        format!(
                            "truncated or damaged: {} bytes, {PART_FILE} says {}",
                            m.len(),
                            c.bytes
                        ),
                    ));
                }
                Err(e) => return Err(Error::io(&f, e)),
            }
        }
        Ok(Self {
            dir: dir.to_owned(),
            file,
        })
    }
}

/// Checks that `parts` are the N parts of one study, each once; returns
/// them ordered by K. Errors name the folders.
pub fn check_set(mut parts: Vec<Part>) -> Result<Vec<Part>> {
    let first = parts
        .first()
        .ok_or_else(|| Error::config("mii merge", "no part folder given"))?
        .clone();
    for p in &parts[1..] {
        let (a, b) = (&first.file, &p.file);
        if a.mii_version != b.mii_version {
            return Err(Error::config(
                &p.dir,
                format!(
                    "written by mii {}, {} by mii {}: parts merge only when one mii version wrote them all",
                    b.mii_version,
                    first.dir.display(),
                    a.mii_version
                ),
            ));
        }
        if a.study_sha256 != b.study_sha256 {
            return Err(Error::config(
                &p.dir,
                format!(
                    "a part of another study than {}: {} was run on {} (digest {}), {} on {} \
                     (digest {}); only parts of one study merge",
                    first.dir.display(),
                    p.dir.display(),
                    describe(&b.study),
                    short(&b.study_sha256),
                    first.dir.display(),
                    describe(&a.study),
                    short(&a.study_sha256)
                ),
            ));
        }
        if a.shard.n != b.shard.n {
            return Err(Error::config(
                &p.dir,
                format!(
                    "is {} but {} is {}: the parts of one merge come from one --shard K/N split",
                    b.part,
                    first.dir.display(),
                    a.part
                ),
            ));
        }
    }
    parts.sort_by_key(|p| p.file.shard.k);
    for w in parts.windows(2) {
        if w[0].file.shard.k == w[1].file.shard.k {
            return Err(Error::config(
                &w[1].dir,
                format!(
                    "{} given twice: {} and {}",
                    w[1].file.part,
                    w[0].dir.display(),
                    w[1].dir.display()
                ),
            ));
        }
    }
    let n = first.file.shard.n;
    let missing: Vec<String> = (1..=n)
        .filter(|k| !parts.iter().any(|p| p.file.shard.k == *k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(Error::config(
            "mii merge",
            format!(
                "{} of the {n} parts given; missing: part{} {}",
                parts.len(),
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", ")
            ),
        ));
    }
    Ok(parts)
}

fn describe(s: &StudySource) -> String {
    match &s.path {
        Some(p) => format!("{p} (in {})", s.cwd),
        None => "the built-in default study".into(),
    }
}

fn short(h: &str) -> &str {
    &h[..h.len().min(12)]
}
