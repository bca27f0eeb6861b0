//! The error type of the `shipmotion` crate.
//!
//! One enum for the crate, with structured fields so a caller (the CLI, the
//! sweep engine) can report exactly what was wrong and where. Modules add their
//! own variants here.

use std::path::PathBuf;

/// Everything that can go wrong in `shipmotion`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An input file is larger than the readers' size limit
    /// ([`crate::io`]): refused before reading when its size is known.
    #[error(
        "{}: {} is more than the input size limit of {limit} bytes ({}): refused {} (raise the limit if the file is genuine)",
        path.display(),
        size.map_or_else(|| "the stream".to_string(), |s| format!("{s} bytes ({})", human_size(s))),
        human_size(*limit),
        if size.is_some() { "before reading" } else { "after reading the limit" }
    )]
    InputTooLarge {
        /// The file.
        path: PathBuf,
        /// Its size in bytes, when the file system knows it (`None`: a pipe
        /// that sent more than the limit).
        size: Option<u64>,
        /// The limit, bytes.
        limit: u64,
    },
    /// An input path is a device, not a file (`/dev/zero`): refused before
    /// reading ([`crate::io`]).
    #[error("{}: {kind}, not a regular file: refused before reading (expected a text or data file)", path.display())]
    NotARegularFile {
        /// The path.
        path: PathBuf,
        /// What it is (`a character device`, ...).
        kind: String,
    },
    /// A text file has a malformed line.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file (or a label such as `<string>`).
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A parameter is outside its valid range.
    #[error("invalid {name} = {value}: {expected}")]
    InvalidParameter {
        /// Parameter name as the user wrote it.
        name: String,
        /// The offending value.
        value: f64,
        /// What was expected.
        expected: String,
    },
    /// Any other invalid input, described.
    #[error("{0}")]
    Invalid(String),
    /// A motion record or interpolation table is unusable: too few samples,
    /// times not strictly increasing, or a non-finite value.
    #[error("invalid motion record at sample {index}: {message}")]
    InvalidRecord {
        /// 0-based index of the offending sample (the sample count when
        /// there are too few).
        index: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A sea state was asked for that its table does not hold.
    #[error("sea state {requested} not in table {table} ({available})")]
    SeaStateNotInTable {
        /// The number or label asked for.
        requested: String,
        /// The table (area name).
        table: String,
        /// The labels the table holds, summarised.
        available: String,
    },
    /// An unknown sea area name.
    #[error("unknown sea area '{name}' (expected {expected})")]
    UnknownArea {
        /// The name given.
        name: String,
        /// The accepted names.
        expected: String,
    },
    /// The cell probabilities of a scatter diagram do not sum to 1.
    #[error("{path}: scatter diagram probabilities sum to {sum}, expected 1 within {tolerance}")]
    ProbabilitySum {
        /// The file (or a label such as `<string>`).
        path: PathBuf,
        /// The sum found.
        sum: f64,
        /// The accepted deviation from 1.
        tolerance: f64,
    },
    /// An RAO was asked for at a wave frequency outside the range of its set
    /// (RAO sets never extrapolate in frequency).
    #[error(
        "RAO asked at wave frequency {omega} rad/s, outside the set's range {min}..{max} rad/s (no extrapolation)"
    )]
    RaoFrequencyOutOfRange {
        /// The requested wave frequency, rad/s.
        omega: f64,
        /// Lowest frequency of the set, rad/s.
        min: f64,
        /// Highest frequency of the set, rad/s.
        max: f64,
    },
    /// An RAO was asked for at a wave heading its set does not cover.
    #[error("RAO asked at wave heading {heading_deg} deg, not covered by the set ({covered})")]
    RaoHeadingOutOfRange {
        /// The requested heading, degrees (docs/conventions.md, "Wave heading").
        heading_deg: f64,
        /// Which headings the set covers, described.
        covered: String,
    },
    /// A signal too short for an operation (e.g. the padding of a
    /// zero-phase filter).
    #[error("signal of {len} samples is too short for {what}: needs at least {needed}")]
    SignalTooShort {
        /// Samples given.
        len: usize,
        /// Samples needed.
        needed: usize,
        /// The operation.
        what: String,
    },
    /// A malformed field of a CSV file: names the file, the 1-based line and
    /// the column.
    #[error("{path}:{line}: column {column}: {message}")]
    CsvField {
        /// The file (or a label such as `<string>`).
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// Column name (as in the header).
        column: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// Hull offsets (strip theory, `crate::strip::hull`) are unusable: a
    /// section out of order, crossing points, a waterline above the points...
    #[error("{source_label}: hull section `{section}`{point}: {message}", point = point_label(.point))]
    HullOffsets {
        /// The file (or a label such as `<string>`).
        source_label: String,
        /// The section's label as given.
        section: String,
        /// The point's label as given, when one point is at fault.
        point: Option<String>,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A given ship mass is more than the accepted fraction away from the
    /// displaced mass of the hull offsets.
    #[error(
        "given mass {given_kg:.0} kg differs from the displaced mass of the offsets {displaced_kg:.0} kg (rho x volume) by {percent:+.2}% (more than {limit_percent}% accepted): check the offsets, the draught or the mass"
    )]
    MassMismatch {
        /// The given mass, kg.
        given_kg: f64,
        /// rho x displaced volume of the offsets, kg.
        displaced_kg: f64,
        /// `100 (given - displaced) / displaced`.
        percent: f64,
        /// The accepted deviation, percent.
        limit_percent: f64,
    },
}

/// A byte count for people: `1.00 GiB`, `12.3 MiB`, `512 B`.
fn human_size(bytes: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if bytes < 1024 {
        return format!("{bytes} B");
    }
    let mut v = bytes as f64 / 1024.0;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < UNITS.len() {
        v /= 1024.0;
        unit += 1;
    }
    format!("{v:.2} {}", UNITS[unit])
}

/// `", point P"` or nothing, for [`Error::HullOffsets`].
fn point_label(point: &Option<String>) -> String {
    match point {
        Some(p) => format!(", point {p}"),
        None => String::new(),
    }
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An [`Error::InvalidParameter`].
    pub fn param(name: impl Into<String>, value: f64, expected: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            value,
            expected: expected.into(),
        }
    }
    /// An [`Error::Parse`].
    pub fn parse(path: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Self::Parse {
            path: path.into(),
            line,
            message: message.into(),
        }
    }
    /// An [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
