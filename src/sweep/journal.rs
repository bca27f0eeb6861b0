//! Files of condition records ([`ConditionRecord`]): the checkpoints of a
//! running sweep and the records of a part (`--shard`).
//!
//! Records go to numbered files (`000000.bin`, `000001.bin`, ...) of a
//! fixed number of conditions each (about [`CHECKPOINT_CASES`] cases), each
//! written whole to a temporary name and renamed: a file is complete or
//! absent, whenever the process is killed. A file is one line of JSON (a
//! [`ChunkHeader`]: the study's digest, the shard, the conditions it holds,
//! the length and SHA-256 of the body) and the body, the encoded records in
//! condition order. Reading checks all of it, so a truncated or damaged file
//! is named, never half-read.

use crate::error::{Error, Result};
use crate::study::hash::sha256_hex;
use crate::sweep::output::ConditionRecord;
use std::path::{Path, PathBuf};

/// About this many cases per records file (whole conditions, at least one).
pub const CHECKPOINT_CASES: usize = 2000;

/// The `format` of a records file's header.
pub const RECORDS_FORMAT: &str = "mii-sweep-records";
/// The version of the records format.
pub const RECORDS_VERSION: u32 = 1;
/// The longest header line accepted, bytes.
const MAX_HEADER: usize = 1 << 16;

/// Which run records belong to: the study's digest and the shard (`None`:
/// the checkpoints of a whole run).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Identity {
    /// [`crate::study::Study::digest`].
    pub study_sha256: String,
    /// `(K, N)` of a part.
    pub shard: Option<(usize, usize)>,
}

impl Identity {
    /// `part K of N` or `whole run`, for messages.
    pub fn describe(&self) -> String {
        match self.shard {
            Some((k, n)) => format!("part {k} of {n}"),
            None => "whole run".into(),
        }
    }
}

/// The first line of a records file.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChunkHeader {
    /// [`RECORDS_FORMAT`].
    pub format: String,
    /// [`RECORDS_VERSION`].
    pub version: u32,
    /// `part K of N`, or `whole run` for a checkpoint.
    pub part: String,
    /// The shard `[K, N]`, or null.
    pub shard: Option<[usize; 2]>,
    /// The study's digest.
    pub study_sha256: String,
    /// The file's number (0, 1, ...).
    pub chunk: usize,
    /// The position of its first condition in the run's condition list.
    pub first: usize,
    /// Conditions in the file.
    pub conditions: usize,
    /// Index of its first and last condition in the study.
    pub first_condition: usize,
    /// See `first_condition`.
    pub last_condition: usize,
    /// Bytes after the header line.
    pub body_bytes: u64,
    /// SHA-256 of those bytes.
    pub body_sha256: String,
}

/// A written records file, as listed in `part.json`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChunkInfo {
    /// The file's name.
    pub file: String,
    /// Conditions in it.
    pub conditions: usize,
    /// Its size, bytes.
    pub bytes: u64,
    /// SHA-256 of its body.
    pub body_sha256: String,
}

/// The name of records file `i`.
pub fn chunk_name(i: usize) -> String {
    format!("{i:06}.bin")
}

/// Conditions per records file for `cases_per_condition` cases each, about
/// `cases` cases per file.
pub fn conditions_per_chunk(cases: usize, cases_per_condition: usize) -> usize {
    (cases / cases_per_condition.max(1)).max(1)
}

/// Writes records files into a folder, one every `per_chunk` conditions.
pub struct JournalWriter {
    dir: PathBuf,
    id: Identity,
    per_chunk: usize,
    body: Vec<u8>,
    /// Position of the next condition in the run's list.
    next: usize,
    in_body: usize,
    first_condition: usize,
    last_condition: usize,
    chunks: Vec<ChunkInfo>,
    /// A test hook: abort the process after this many files written.
    abort_after: Option<usize>,
    written: usize,
}

impl JournalWriter {
    /// Continues (or starts, with `done` empty) the records in `dir`
    /// (created when missing); `done` are the files already there.
    pub fn new(
        dir: &Path,
        id: Identity,
        per_chunk: usize,
        done: Vec<ChunkInfo>,
        abort_after: Option<usize>,
    ) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        Ok(Self {
            dir: dir.to_owned(),
            id,
            per_chunk: per_chunk.max(1),
            body: Vec::new(),
            next: done.iter().map(|c| c.conditions).sum(),
            in_body: 0,
            first_condition: 0,
            last_condition: 0,
            chunks: done,
            abort_after,
            written: 0,
        })
    }

    /// Conditions recorded so far (files written and pending).
    pub fn conditions(&self) -> usize {
        self.next
    }

    /// Conditions in complete files.
    pub fn saved_conditions(&self) -> usize {
        self.chunks.iter().map(|c| c.conditions).sum()
    }

    /// Records one condition (in the run's order).
    pub fn push(&mut self, rec: &ConditionRecord) -> Result<()> {
        if self.in_body == 0 {
            self.first_condition = rec.condition;
        }
        self.last_condition = rec.condition;
        rec.encode(&mut self.body);
        self.in_body += 1;
        self.next += 1;
        if self.in_body >= self.per_chunk {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes the pending conditions as the next file.
    fn flush(&mut self) -> Result<()> {
        if self.in_body == 0 {
            return Ok(());
        }
        let i = self.chunks.len();
        let header = ChunkHeader {
            format: RECORDS_FORMAT.into(),
            version: RECORDS_VERSION,
            part: self.id.describe(),
            shard: self.id.shard.map(|(k, n)| [k, n]),
            study_sha256: self.id.study_sha256.clone(),
            chunk: i,
            first: self.next - self.in_body,
            conditions: self.in_body,
            first_condition: self.first_condition,
            last_condition: self.last_condition,
            body_bytes: self.body.len() as u64,
            body_sha256: sha256_hex(&self.body),
        };
        let mut bytes = serde_json::to_vec(&header)
            .map_err(|e| Error::Internal(format!("records header: {e}")))?;
        bytes.push(b'\n');
        bytes.extend_from_slice(&self.body);
        let name = chunk_name(i);
        crate::outdir::write_atomic(&self.dir.join(&name), &bytes)?;
        self.chunks.push(ChunkInfo {
            file: name,
            conditions: self.in_body,
            bytes: bytes.len() as u64,
            body_sha256: header.body_sha256,
        });
        self.body.clear();
        self.in_body = 0;
        self.written += 1;
        if self.abort_after == Some(self.written) {
            // The test hook of the resume tests: die as `kill -9` would,
            // with no destructor run.
            std::process::abort();
        }
        Ok(())
    }

    /// Writes the last file; returns every file.
    pub fn finish(mut self) -> Result<Vec<ChunkInfo>> {
        self.flush()?;
        Ok(self.chunks)
    }
}

/// Reads and checks the records file `path`: its header must say `id` and
/// file number `chunk`, and its body must have the length and SHA-256 the
/// header gives.
pub fn read_chunk(path: &Path, id: &Identity, chunk: usize) -> Result<(ChunkHeader, Vec<u8>)> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: String| Error::config(path, m);
    let nl = bytes
        .iter()
        .take(MAX_HEADER)
        .position(|&b| b == b'\n')
        .ok_or_else(|| bad("not a records file of mii-sweep (no header line)".into()))?;
    let header: ChunkHeader = serde_json::from_slice(&bytes[..nl])
        .map_err(|e| bad(format!("not a records file of mii-sweep (header: {e})")))?;
    if header.format != RECORDS_FORMAT || header.version != RECORDS_VERSION {
        return Err(bad(format!(
            "records format {} version {}: this mii reads {RECORDS_FORMAT} version {RECORDS_VERSION}",
            header.format, header.version
        )));
    }
    if header.study_sha256 != id.study_sha256 {
        return Err(bad(format!(
            "holds results of another study (digest {}, expected {})",
            header.study_sha256, id.study_sha256
        )));
    }
    if header.shard != id.shard.map(|(k, n)| [k, n]) {
        return Err(bad(format!(
            "holds results of {}, expected {}",
            header.part,
            id.describe()
        )));
    }
    if header.chunk != chunk {
        return Err(bad(format!(
            "is records file {} of its run, expected {chunk}",
            header.chunk
        )));
    }
    let body = bytes[nl + 1..].to_vec();
    if body.len() as u64 != header.body_bytes {
        return Err(bad(format!(
            "truncated or damaged: {} bytes of records, its header says {}",
            body.len(),
            header.body_bytes
        )));
    }
    if sha256_hex(&body) != header.body_sha256 {
        return Err(bad(
            "damaged: its records do not have the SHA-256 its header gives".into(),
        ));
    }
    Ok((header, body))
}

/// The condition records of a sequence of records files, one at a time
/// (one file in memory at once).
pub struct RecordStream {
    dir: PathBuf,
    files: Vec<ChunkInfo>,
    id: Identity,
    next_file: usize,
    body: Vec<u8>,
    at: usize,
    left_in_file: usize,
    current: PathBuf,
}

impl RecordStream {
    /// The records of `files` (in order) in `dir`.
    pub fn new(dir: &Path, files: Vec<ChunkInfo>, id: Identity) -> Self {
        Self {
            dir: dir.to_owned(),
            files,
            id,
            next_file: 0,
            body: Vec::new(),
            at: 0,
            left_in_file: 0,
            current: PathBuf::new(),
        }
    }

    /// The next record, `None` after the last.
    pub fn next_record(&mut self) -> Result<Option<ConditionRecord>> {
        while self.left_in_file == 0 {
            if self.at != self.body.len() {
                return Err(Error::config(
                    &self.current,
                    "damaged: bytes after its last record",
                ));
            }
            let Some(info) = self.files.get(self.next_file) else {
                return Ok(None);
            };
            let path = self.dir.join(&info.file);
            let (header, body) = read_chunk(&path, &self.id, self.next_file)?;
            if header.conditions != info.conditions || header.body_sha256 != info.body_sha256 {
                return Err(Error::config(
                    &path,
                    "is not the records file its list names (another run's file?)",
                ));
            }
            self.body = body;
            self.at = 0;
            self.left_in_file = header.conditions;
            self.current = path;
            self.next_file += 1;
        }
        let mut rest = &self.body[self.at..];
        let before = rest.len();
        let rec = ConditionRecord::decode(&mut rest)
            .map_err(|m| Error::config(&self.current, format!("damaged: {m}")))?;
        self.at += before - rest.len();
        self.left_in_file -= 1;
        Ok(Some(rec))
    }
}

/// The complete records files of an interrupted run in `dir`: files
/// `000000.bin`, `000001.bin`, ... as long as each is complete and of `id`.
/// A file that fails its checks, and every file after it, is deleted (it
/// holds only this toolkit's records, which are recomputed) and reported in
/// `notices`; stray temporary files are deleted too.
pub fn scan(dir: &Path, id: &Identity, notices: &mut Vec<String>) -> Result<Vec<ChunkInfo>> {
    let mut out = Vec::new();
    if !dir.is_dir() {
        return Ok(out);
    }
    let mut broken = false;
    let mut names: Vec<String> = Vec::new();
    for e in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
        let e = e.map_err(|e| Error::io(dir, e))?;
        names.push(e.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    for i in 0.. {
        let name = chunk_name(i);
        if broken || !names.contains(&name) {
            break;
        }
        let path = dir.join(&name);
        match read_chunk(&path, id, i) {
            Ok((h, _))
                if h.first == out.iter().map(|c: &ChunkInfo| c.conditions).sum::<usize>() =>
            {
                out.push(ChunkInfo {
                    file: name,
                    conditions: h.conditions,
                    bytes: std::fs::metadata(&path).map_or(0, |m| m.len()),
                    body_sha256: h.body_sha256,
                })
            }
            Ok(_) => {
                notices.push(format!(
                    "{}: not where its run left off: recomputing from there",
                    path.display()
                ));
                broken = true;
            }
            Err(e) => {
                notices.push(format!("{e}: recomputing its conditions"));
                broken = true;
            }
        }
    }
    let keep: Vec<String> = out.iter().map(|c| c.file.clone()).collect();
    for n in names {
        if !keep.contains(&n) {
            let p = dir.join(&n);
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
    }
    Ok(out)
}
