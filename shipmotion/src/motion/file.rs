//! The motion file: a text table of the motion of the ship reference point G
//! (the seed's "experimental motion provider" format; docs/formats.md, section
//! "Motion file").
//!
//! ```text
//! # comments anywhere after '#'
//! t  x  y  z  roll  pitch  yaw  [dx dy dz droll dpitch dyaw  [ddx ddy ddz ddroll ddpitch ddyaw]]
//! 0.0  0.1  ...
//! ```
//!
//! * Fields are separated by tabs, commas or spaces. The separator is taken
//!   from the header line (a comma makes the file comma-separated, else a tab
//!   tab-separated, else space-separated) and every line must use it; spaces
//!   may pad fields of comma- and tab-separated files, but a line that
//!   separates fields otherwise is refused as mixed.
//! * `#` starts a comment (whole line or trailing); blank lines are skipped.
//! * The header names the columns, in any order (case-insensitive): `t x y
//!   z roll pitch yaw` are required; the six first-derivative columns `dx dy
//!   dz droll dpitch dyaw` may follow, and with them the six second-derivative
//!   columns `ddx ... ddyaw` (so 7, 13 or 19 columns). Missing derivative
//!   columns are obtained by cubic-spline differentiation and the record says
//!   so ([`DerivativeOrigin`]).
//! * Time (s) strictly increasing; positions of G in IN (m); Euler angles
//!   (`rad` or `deg`, [`AngleUnits`], from the case file) in the sequence the
//!   case file gives; derivatives are plain time derivatives of those columns
//!   (angle rates are Euler-angle rates). At least [`MIN_SAMPLES`] samples.
//!   Angles must be continuous: a jump of more than half a turn between two
//!   samples (a wrapped angle) is refused.
//! * A file without a header row (the seed's legacy `motion.inp` layout:
//!   `t`, positions and angles, first derivatives, second derivatives) is
//!   read when the caller gives the column order
//!   ([`MotionFileOptions::columns`], e.g. [`Column::ALL`]); the order obeys
//!   the same rules as a header.
//! * Read as radians, roll and pitch must stay within pi/2 rad in magnitude
//!   ([`MAX_RADIAN_ROLL_PITCH`]): a larger value means a file in degrees,
//!   refused with the column, the value and its line, suggesting
//!   `units = "deg"`.
//! * Numbers are decimal or with an exponent (`1.5e-3`; Fortran's `1.5D-3`
//!   is accepted); NaN and infinities are refused.
//!
//! The writer emits all 19 columns, tab-separated, with the shortest decimal
//! form that reads back to the same `f64` (so a round trip is exact in
//! radians), and replaces the target atomically (`name.tmp`, then rename).

use super::spline::{Knots, SplineColumn};
use super::{
    CHANNEL_NAMES, DerivativeOrigin, MIN_SAMPLES, MotionRecord, sample_channels,
    sample_from_channels,
};
use crate::error::{Error, Result};
use crate::kinematics::AngleSequence;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The unit of the angle columns of a motion file (and of their
/// derivatives: rad/s or deg/s, rad/s^2 or deg/s^2). Inside, always radians.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnits {
    /// Radians (the default, SI).
    #[default]
    Rad,
    /// Degrees.
    Deg,
}

impl AngleUnits {
    /// Radians per file unit.
    pub fn to_radians(self) -> f64 {
        match self {
            Self::Rad => 1.0,
            Self::Deg => std::f64::consts::PI / 180.0,
        }
    }

    /// The name used in case files (`rad`, `deg`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Rad => "rad",
            Self::Deg => "deg",
        }
    }

    /// Half a turn in this unit (the largest jump an angle may make between
    /// samples).
    fn half_turn(self) -> f64 {
        match self {
            Self::Rad => std::f64::consts::PI,
            Self::Deg => 180.0,
        }
    }
}

/// The file's column names: `t`, then [`CHANNEL_NAMES`].
const COLUMNS: [&str; 19] = [
    "t", "x", "y", "z", "roll", "pitch", "yaw", "dx", "dy", "dz", "droll", "dpitch", "dyaw", "ddx",
    "ddy", "ddz", "ddroll", "ddpitch", "ddyaw",
];

/// A column of a motion file: `t`, then the 18 channels of
/// [`CHANNEL_NAMES`] (positions, angles, first and second derivatives). For
/// files without a header row, [`MotionFileOptions::columns`] lists them in
/// the file's order (names as in a header: `t`, `x`, ..., `ddyaw`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[allow(missing_docs)]
pub enum Column {
    T,
    X,
    Y,
    Z,
    Roll,
    Pitch,
    Yaw,
    Dx,
    Dy,
    Dz,
    Droll,
    Dpitch,
    Dyaw,
    Ddx,
    Ddy,
    Ddz,
    Ddroll,
    Ddpitch,
    Ddyaw,
}

impl Column {
    /// All 19 columns in the order the writer emits them (the order of the
    /// seed's legacy `motion.inp`: time, positions and angles, their first
    /// derivatives, their second derivatives).
    pub const ALL: [Column; 19] = [
        Column::T,
        Column::X,
        Column::Y,
        Column::Z,
        Column::Roll,
        Column::Pitch,
        Column::Yaw,
        Column::Dx,
        Column::Dy,
        Column::Dz,
        Column::Droll,
        Column::Dpitch,
        Column::Dyaw,
        Column::Ddx,
        Column::Ddy,
        Column::Ddz,
        Column::Ddroll,
        Column::Ddpitch,
        Column::Ddyaw,
    ];

    /// The seven columns every motion file needs: `t x y z roll pitch yaw`.
    pub const BASIC: [Column; 7] = [
        Column::T,
        Column::X,
        Column::Y,
        Column::Z,
        Column::Roll,
        Column::Pitch,
        Column::Yaw,
    ];

    /// The column's name in a header (`t`, `x`, ..., `ddyaw`).
    pub fn name(self) -> &'static str {
        COLUMNS[self as usize]
    }

    /// The column of a header name (case-insensitive), if any.
    pub fn from_name(name: &str) -> Option<Self> {
        let lower = name.to_ascii_lowercase();
        COLUMNS
            .iter()
            .position(|&n| n == lower)
            .map(|i| Self::ALL[i])
    }
}

/// How to read a motion file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MotionFileOptions {
    /// Unit of the angle columns (and their derivatives).
    pub units: AngleUnits,
    /// Euler-angle sequence of the angle columns.
    pub sequence: AngleSequence,
    /// `None` (the default): the file's first non-comment line is a header
    /// naming the columns. `Some(order)`: the file has **no** header row
    /// (like the seed's legacy `motion.inp`) and its fields are these
    /// columns in this order, under the same rules as a header (the seven
    /// basic columns required, derivative columns all six or none; e.g.
    /// [`Column::ALL`] for the 19-column layout). A file that starts with a
    /// header row while an order is given is refused (one or the other).
    pub columns: Option<Vec<Column>>,
}

impl MotionFileOptions {
    /// Options for a file with a header row.
    pub fn new(units: AngleUnits, sequence: AngleSequence) -> Self {
        Self {
            units,
            sequence,
            columns: None,
        }
    }

    /// Options for a file without a header row whose fields are `columns`.
    pub fn headerless(units: AngleUnits, sequence: AngleSequence, columns: Vec<Column>) -> Self {
        Self {
            units,
            sequence,
            columns: Some(columns),
        }
    }
}

/// Largest |roll| or |pitch| a file read as radians may hold: pi/2 rad
/// (90 deg). A ship's roll and pitch stay far below it, so a larger value
/// means the file is in degrees (a 264 deg roll read as rad would be 42
/// turns) and it is refused, naming the column, the value and its line, and
/// suggesting `units = "deg"`. (A degree file whose angles all stay below
/// 1.57 deg cannot be told from a radian file: the case file's `units` must
/// say.)
pub const MAX_RADIAN_ROLL_PITCH: f64 = std::f64::consts::FRAC_PI_2;

const EXPECTED_HEADER: &str = "t x y z roll pitch yaw, optionally dx dy dz droll dpitch dyaw, \
     and with those ddx ddy ddz ddroll ddpitch ddyaw";

/// Is channel `k` (0..18) an angle or an angle derivative?
fn is_angular(k: usize) -> bool {
    k % 6 >= 3
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Delimiter {
    Tab,
    Comma,
    Space,
}

impl Delimiter {
    fn detect(header: &str) -> Self {
        if header.contains(',') {
            Self::Comma
        } else if header.contains('\t') {
            Self::Tab
        } else {
            Self::Space
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Tab => "tab-separated",
            Self::Comma => "comma-separated",
            Self::Space => "space-separated",
        }
    }

    /// Split a comment-free, trimmed, non-empty line into fields.
    fn split(self, line: &str) -> std::result::Result<Vec<&str>, String> {
        let mixed = |what: &str| {
            format!(
                "mixed delimiters: the file is {} (from its header line) but this line {what}",
                self.name()
            )
        };
        match self {
            Self::Comma => {
                let fields: Vec<&str> = line.split(',').map(str::trim).collect();
                if let Some(k) = fields.iter().position(|f| f.is_empty()) {
                    return Err(format!(
                        "empty field {} (two commas in a row, or a leading or trailing comma)",
                        k + 1
                    ));
                }
                if fields.iter().any(|f| f.contains(char::is_whitespace)) {
                    return Err(mixed("also separates fields by spaces or tabs"));
                }
                Ok(fields)
            }
            Self::Tab => {
                if line.contains(',') {
                    return Err(mixed("contains a comma"));
                }
                let fields: Vec<&str> = line
                    .split('\t')
                    .map(|f| f.trim_matches(' '))
                    .filter(|f| !f.is_empty())
                    .collect();
                if fields.iter().any(|f| f.contains(char::is_whitespace)) {
                    return Err(mixed("also separates fields by spaces"));
                }
                Ok(fields)
            }
            Self::Space => {
                if line.contains(',') {
                    return Err(mixed("contains a comma"));
                }
                if line.contains('\t') {
                    return Err(mixed("contains a tab"));
                }
                Ok(line.split_whitespace().collect())
            }
        }
    }
}

/// Parse a number as written in a motion file: Rust's decimal syntax, or a
/// Fortran `D` exponent.
fn parse_number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().or_else(|| {
        if s.contains(['d', 'D']) {
            s.replace(['d', 'D'], "e").parse::<f64>().ok()
        } else {
            None
        }
    })
}

/// The header: which field holds which column.
struct Layout {
    /// For each field, the column index (0 = t, 1.. = channel + 1).
    field_column: Vec<usize>,
    /// The derivative columns present.
    derivatives: DerivativeOrigin,
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn parse_header(fields: &[&str]) -> std::result::Result<Layout, String> {
    let mut seen: [Option<usize>; 19] = [None; 19];
    let mut field_column = Vec::with_capacity(fields.len());
    for (f, name) in fields.iter().enumerate() {
        let lower = name.to_ascii_lowercase();
        let Some(c) = COLUMNS.iter().position(|&n| n == lower) else {
            if parse_number(name).is_some() {
                return Err(format!(
                    "'{name}' (field {}) is a number, not a column name: the first line that is \
                     not a comment must be the header naming the columns ({EXPECTED_HEADER}); \
                     for a file without a header row (the legacy motion.inp layout) give the \
                     column order instead",
                    f + 1
                ));
            }
            return Err(format!(
                "unknown column '{name}' (field {}); expected the columns {EXPECTED_HEADER}",
                f + 1
            ));
        };
        if let Some(first) = seen[c] {
            return Err(format!(
                "column '{}' appears twice (fields {} and {})",
                COLUMNS[c],
                first + 1,
                f + 1
            ));
        }
        seen[c] = Some(f);
        field_column.push(c);
    }
    let missing = |range: std::ops::Range<usize>| -> Vec<&str> {
        range
            .filter(|&c| seen[c].is_none())
            .map(|c| COLUMNS[c])
            .collect()
    };
    let base = missing(0..7);
    if !base.is_empty() {
        return Err(format!(
            "missing column(s) {}: every motion file needs t x y z roll pitch yaw",
            quoted(&base)
        ));
    }
    let first = missing(7..13);
    let second = missing(13..19);
    let derivatives = match (first.len(), second.len()) {
        (0, 0) => DerivativeOrigin::Given,
        (0, 6) => DerivativeOrigin::SplineFromVelocities,
        (6, 6) => DerivativeOrigin::Spline,
        (6, _) => {
            return Err(format!(
                "second-derivative columns need the first-derivative columns too: missing {}",
                quoted(&first)
            ));
        }
        (n, _) if n > 0 && n < 6 => {
            return Err(format!(
                "incomplete first-derivative columns: missing {} (give all six of dx dy dz \
                 droll dpitch dyaw, or none)",
                quoted(&first)
            ));
        }
        _ => {
            return Err(format!(
                "incomplete second-derivative columns: missing {} (give all six of ddx ddy ddz \
                 ddroll ddpitch ddyaw, or none)",
                quoted(&second)
            ));
        }
    };
    Ok(Layout {
        field_column,
        derivatives,
    })
}

/// Parse the text of a motion file. `source` names the file in error
/// messages (a path, or a label such as `<case file>`); angles are in `units`
/// and `sequence`. Derivative columns the file omits are obtained by spline
/// differentiation ([`DerivativeOrigin::Spline`] or
/// [`DerivativeOrigin::SplineFromVelocities`]). Returns SI values (rad).
///
/// Every refusal is an [`Error::Parse`] naming `source`, the 1-based line and
/// what was expected.
pub fn parse_motion(
    text: &str,
    source: &Path,
    units: AngleUnits,
    sequence: AngleSequence,
) -> Result<MotionRecord> {
    parse_motion_with(text, source, &MotionFileOptions::new(units, sequence))
}

/// Parse the text of a motion file read with `options` (see
/// [`parse_motion`]; with [`MotionFileOptions::columns`] the file has no
/// header row). Files read as radians are checked against
/// [`MAX_RADIAN_ROLL_PITCH`].
pub fn parse_motion_with(
    text: &str,
    source: &Path,
    options: &MotionFileOptions,
) -> Result<MotionRecord> {
    let (units, sequence) = (options.units, options.sequence);
    let err = |line: usize, message: String| Error::parse(source, line, message);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let content = text.lines().enumerate().filter_map(|(i, raw)| {
        let body = raw.split_once('#').map_or(raw, |(b, _)| b).trim();
        (!body.is_empty()).then_some((i + 1, body))
    });
    let n_lines = text.lines().count().max(1);
    let mut content = content.peekable();
    let Some(&(header_line, header)) = content.peek() else {
        let what = if text.trim().is_empty() {
            "empty motion file"
        } else if options.columns.is_some() {
            "no data lines (only comments and blank lines)"
        } else {
            "no header line (only comments and blank lines)"
        };
        let expected = if options.columns.is_some() {
            "expected one line of numbers per sample".to_string()
        } else {
            format!("expected a header line naming the columns {EXPECTED_HEADER}")
        };
        return Err(err(n_lines, format!("{what}: {expected}")));
    };
    let delimiter = Delimiter::detect(header);
    let first = delimiter.split(header).map_err(|m| err(header_line, m))?;
    let layout = match &options.columns {
        None => {
            content.next();
            parse_header(&first).map_err(|m| err(header_line, m))?
        }
        Some(order) => {
            if let Some(name) = first.iter().find(|f| Column::from_name(f).is_some()) {
                return Err(err(
                    header_line,
                    format!(
                        "'{name}' is a column name: this file has a header row, but an explicit \
                         column order was given for a file without one (give either the \
                         header or the order, not both)"
                    ),
                ));
            }
            let names: Vec<&str> = order.iter().map(|c| c.name()).collect();
            parse_header(&names).map_err(|m| {
                err(
                    header_line,
                    format!("the given column order [{}]: {m}", names.join(" ")),
                )
            })?
        }
    };
    let header_what = if options.columns.is_some() {
        format!("the given column order (for line {header_line} on)")
    } else {
        format!("the header (line {header_line})")
    };
    let width = layout.field_column.len();
    let half_turn = units.half_turn();

    // Raw rows: time, 18 channels (file units; absent derivatives 0), line.
    let mut times: Vec<f64> = Vec::new();
    let mut rows: Vec<[f64; 18]> = Vec::new();
    let mut lines: Vec<usize> = Vec::new();
    for (line, body) in content {
        let fields = delimiter.split(body).map_err(|m| err(line, m))?;
        if fields.len() < width {
            let absent: Vec<&str> = layout.field_column[fields.len()..]
                .iter()
                .map(|&c| COLUMNS[c])
                .collect();
            return Err(err(
                line,
                format!(
                    "too few fields: {} of the {width} {header_what} names; no value for {}",
                    fields.len(),
                    quoted(&absent)
                ),
            ));
        }
        if fields.len() > width {
            return Err(err(
                line,
                format!(
                    "too many fields: {}, but {header_what} names {width} columns",
                    fields.len()
                ),
            ));
        }
        let mut t = 0.0;
        let mut row = [0.0; 18];
        for (f, (&text, &c)) in fields.iter().zip(&layout.field_column).enumerate() {
            let value = parse_number(text).ok_or_else(|| {
                err(
                    line,
                    format!(
                        "column '{}' (field {}): '{text}' is not a number",
                        COLUMNS[c],
                        f + 1
                    ),
                )
            })?;
            if !value.is_finite() {
                return Err(err(
                    line,
                    format!(
                        "column '{}' (field {}): '{text}' is not a finite number",
                        COLUMNS[c],
                        f + 1
                    ),
                ));
            }
            if c == 0 {
                t = value;
            } else {
                row[c - 1] = value;
            }
        }
        if let (Some(&prev), Some(&prev_line)) = (times.last(), lines.last())
            && t <= prev
        {
            return Err(err(
                line,
                format!(
                    "time {t} s is not after the previous sample's time {prev} s (line \
                     {prev_line}); times must strictly increase"
                ),
            ));
        }
        times.push(t);
        rows.push(row);
        lines.push(line);
    }
    // Roll and pitch read as radians that only make sense in degrees
    // (checked before continuity: a degree file also "jumps" in radians).
    if units == AngleUnits::Rad {
        for k in [3, 4] {
            let at = (0..rows.len()).max_by(|&a, &b| rows[a][k].abs().total_cmp(&rows[b][k].abs()));
            if let Some(i) = at
                && rows[i][k].abs() > MAX_RADIAN_ROLL_PITCH
            {
                let v = rows[i][k];
                return Err(err(
                    lines[i],
                    format!(
                        "column '{}' reaches {v} rad ({:.0} deg), more than pi/2 rad in magnitude: \
                         no ship rolls or pitches that far, so the file's angles are most likely \
                         in degrees; read it with units = \"deg\" (the file was read as \
                         radians)",
                        CHANNEL_NAMES[k],
                        v.to_degrees()
                    ),
                ));
            }
        }
    }
    for i in 1..rows.len() {
        for k in 3..6 {
            let jump = rows[i][k] - rows[i - 1][k];
            if jump.abs() > half_turn {
                return Err(err(
                    lines[i],
                    format!(
                        "column '{}' jumps by {jump} {} from the previous sample (line {}): \
                         angles must be continuous; unwrap them (a wrapped angle breaks the \
                         spline and its derivatives)",
                        CHANNEL_NAMES[k],
                        units.name(),
                        lines[i - 1]
                    ),
                ));
            }
        }
    }
    if rows.len() < MIN_SAMPLES {
        let at = lines.last().copied().unwrap_or(header_line);
        return Err(err(
            at,
            format!(
                "only {} sample(s); a motion file needs at least {MIN_SAMPLES} for cubic-spline \
                 interpolation",
                rows.len()
            ),
        ));
    }

    // To radians.
    let factor = units.to_radians();
    if units != AngleUnits::Rad {
        for row in &mut rows {
            for (k, v) in row.iter_mut().enumerate() {
                if is_angular(k) {
                    *v *= factor;
                }
            }
        }
    }

    // Derivatives the file leaves out.
    let derivatives = layout.derivatives;
    let from = match derivatives {
        DerivativeOrigin::Spline => Some(0),
        DerivativeOrigin::SplineFromVelocities => Some(6),
        DerivativeOrigin::Given | DerivativeOrigin::Exact => None,
    };
    if let Some(first) = from {
        let spline_err = |e: Error, k: usize| match e {
            Error::InvalidRecord { index, message } => err(
                lines[index.min(lines.len() - 1)],
                format!("column '{}': {message}", CHANNEL_NAMES[k]),
            ),
            other => other,
        };
        let knots = Knots::new(times.clone()).map_err(|e| spline_err(e, 0))?;
        let mut column = vec![0.0; rows.len()];
        for k in first..first + 6 {
            for (v, row) in column.iter_mut().zip(&rows) {
                *v = row[k];
            }
            let spline = SplineColumn::new(&knots, &column).map_err(|e| spline_err(e, k))?;
            for (row, &t) in rows.iter_mut().zip(&times) {
                let v = spline.eval(&knots, t);
                if first == 0 {
                    row[k + 6] = v.first;
                    row[k + 12] = v.second;
                } else {
                    row[k + 6] = v.first;
                }
            }
        }
    }

    let samples = times
        .iter()
        .zip(&rows)
        .map(|(&t, row)| sample_from_channels(t, row))
        .collect::<Vec<_>>();
    for (s, &line) in samples.iter().zip(&lines) {
        if let Some(k) = sample_channels(s).iter().position(|v| !v.is_finite()) {
            return Err(err(
                line,
                format!(
                    "column '{}' is not finite after conversion to SI or spline differentiation",
                    CHANNEL_NAMES[k]
                ),
            ));
        }
    }
    Ok(MotionRecord {
        sequence,
        samples,
        derivatives,
    })
}

/// Read and parse a motion file (see [`parse_motion`]). An unreadable file is
/// an [`Error::Io`] naming the path.
pub fn read_motion_file(
    path: &Path,
    units: AngleUnits,
    sequence: AngleSequence,
) -> Result<MotionRecord> {
    read_motion_file_with(path, &MotionFileOptions::new(units, sequence))
}

/// Read and parse a motion file with `options` (see [`parse_motion_with`];
/// for files without a header row give [`MotionFileOptions::columns`]). The
/// file is read through [`crate::io::read_text`]: larger than the size limit
/// or a device, it is refused before reading.
pub fn read_motion_file_with(path: &Path, options: &MotionFileOptions) -> Result<MotionRecord> {
    let text = crate::io::read_text(path)?;
    parse_motion_with(&text, path, options)
}

/// The shortest decimal text that parses back to exactly `v`: plain
/// notation for moderate magnitudes, exponent notation otherwise.
fn format_number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn sequence_name(s: AngleSequence) -> &'static str {
    match s {
        AngleSequence::Xyz => "xyz",
        AngleSequence::Zyx => "zyx",
    }
}

/// The text of a motion file for `record`, angles in `units`: comment lines
/// saying what the columns are, the 19-column header, one tab-separated line
/// per sample. Refuses a record with non-finite values, non-increasing times
/// or fewer than [`MIN_SAMPLES`] samples (the reader would refuse the file).
/// In radians the text reads back to exactly the same record.
pub fn format_motion(record: &MotionRecord, units: AngleUnits) -> Result<String> {
    if record.samples.len() < MIN_SAMPLES {
        return Err(Error::InvalidRecord {
            index: record.samples.len(),
            message: format!(
                "{} samples; a motion file needs at least {MIN_SAMPLES}",
                record.samples.len()
            ),
        });
    }
    record.validate()?;
    let u = units.name();
    let mut out = String::with_capacity(64 + record.samples.len() * 19 * 20);
    let _ = writeln!(
        out,
        "# mii motion file: motion of the ship reference point G in IN"
    );
    let _ = writeln!(
        out,
        "# t s; x y z m; roll pitch yaw {u} (Euler angles, sequence {}); d*: first and dd*: \
         second time derivatives (per s, per s^2)",
        sequence_name(record.sequence)
    );
    let _ = writeln!(out, "# derivatives: {}", record.derivatives.describe());
    out.push_str(&COLUMNS.join("\t"));
    out.push('\n');
    let inv = 1.0 / units.to_radians();
    for s in &record.samples {
        out.push_str(&format_number(s.t));
        for (k, &v) in sample_channels(s).iter().enumerate() {
            out.push('\t');
            let v = if units != AngleUnits::Rad && is_angular(k) {
                v * inv
            } else {
                v
            };
            out.push_str(&format_number(v));
        }
        out.push('\n');
    }
    Ok(out)
}

/// Write `record` to `path` as a motion file (see [`format_motion`]),
/// atomically: the text goes to `name.tmp` in the same folder, is synced, and
/// is then renamed over `path`, so readers never see a partial file.
pub fn write_motion_file(path: &Path, record: &MotionRecord, units: AngleUnits) -> Result<()> {
    let text = format_motion(record, units)?;
    let Some(name) = path.file_name() else {
        return Err(Error::Invalid(format!(
            "{}: not a file path (no file name)",
            path.display()
        )));
    };
    let mut tmp_name = name.to_os_string();
    tmp_name.push(".tmp");
    let tmp: PathBuf = path.with_file_name(tmp_name);
    let written = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(&tmp, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

impl MotionRecord {
    /// Read a motion file (see [`read_motion_file`]).
    pub fn from_file(path: &Path, units: AngleUnits, sequence: AngleSequence) -> Result<Self> {
        read_motion_file(path, units, sequence)
    }

    /// Write the record as a motion file in radians, atomically (see
    /// [`write_motion_file`]).
    pub fn to_file(&self, path: &Path) -> Result<()> {
        write_motion_file(path, self, AngleUnits::Rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{Dof, ShipMotionSample};
    use crate::motion::{MotionSource, SineComponent, SineMotion, TabulatedMotion};
    use approx::assert_relative_eq;

    const P: &str = "ship.motion";

    fn parse(text: &str) -> Result<MotionRecord> {
        parse_motion(text, Path::new(P), AngleUnits::Rad, AngleSequence::Xyz)
    }

    /// The message of a parse error, checking file and line.
    fn parse_err(text: &str, line: usize) -> String {
        match parse(text) {
            Err(Error::Parse {
                path,
                line: l,
                message,
            }) => {
                assert_eq!(path, Path::new(P));
                assert_eq!(l, line, "line of: {message}");
                let shown = Error::parse(P, line, message.clone()).to_string();
                assert!(shown.starts_with(&format!("{P}:{line}: ")), "{shown}");
                message
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    fn sines() -> SineMotion {
        let c = |dof, amplitude, omega, phase| SineComponent {
            dof,
            amplitude,
            omega,
            phase,
        };
        SineMotion::new(
            vec![
                c(Dof::X, 0.3, 0.45, 0.1),
                c(Dof::Y, 1.2, 0.6, 0.4),
                c(Dof::Z, 0.8, 0.75, -0.3),
                c(Dof::Roll, 0.25, 0.5, 0.2),
                c(Dof::Pitch, 0.05, 0.8, 1.1),
                c(Dof::Yaw, 0.04, 0.35, -0.6),
            ],
            AngleSequence::Xyz,
        )
        .unwrap()
    }

    /// A small seven-column body: t, x, y, z, roll, pitch, yaw.
    fn rows7(n: usize) -> String {
        (0..n)
            .map(|i| {
                let t = i as f64 * 0.5;
                format!(
                    "{t} {} {} {} {} {} {}\n",
                    0.1 * t,
                    0.2 * t,
                    -0.3 * t,
                    0.01 * t,
                    0.02 * t,
                    0.03 * t
                )
            })
            .collect()
    }

    #[test]
    fn reads_each_delimiter_with_comments_and_any_column_order() {
        let space = "# a trial record\n\n t x y z roll pitch yaw   # header\n0 1 2 3 0.1 0.2 0.3\n\
                     1 1 2 3 0.1 0.2 0.3 # trailing\n# mid comment\n2 1 2 3 0.1 0.2 0.3\n\
                     3 1 2 3 0.1 0.2 0.3\n";
        let comma = "t, yaw, x, y, z, roll, pitch\n0, 0.3, 1, 2, 3, 0.1, 0.2\n\
                     1,0.3,1,2,3,0.1,0.2\n2, 0.3, 1, 2, 3, 0.1, 0.2\n3, 0.3, 1, 2, 3, 0.1, 0.2\n";
        let tab = "T\tX\tY\tZ\tRoll\tPitch\tYaw\n0\t1\t2\t3\t0.1\t0.2\t0.3\n\
                   1\t1\t2\t3\t0.1\t0.2\t0.3\n2\t\t1\t2\t3\t0.1\t0.2\t0.3\n\
                   3\t1 \t2\t3\t0.1\t0.2\t0.3\r\n";
        for text in [space, comma, tab] {
            let r = parse(text).unwrap();
            assert_eq!(r.samples.len(), 4);
            assert_eq!(r.derivatives, DerivativeOrigin::Spline);
            for (i, s) in r.samples.iter().enumerate() {
                assert_relative_eq!(s.t, i as f64);
                assert_relative_eq!(s.position.x(), 1.0);
                assert_relative_eq!(s.position.z(), 3.0);
                assert_relative_eq!(s.angles.roll, 0.1);
                assert_relative_eq!(s.angles.yaw, 0.3);
                // Constant motion: spline derivatives vanish.
                assert_relative_eq!(s.velocity.y(), 0.0, epsilon = 1e-14);
                assert_relative_eq!(s.angle_accelerations.pitch, 0.0, epsilon = 1e-13);
            }
        }
    }

    #[test]
    fn refuses_mixed_delimiters() {
        let m = parse_err("t,x,y,z,roll,pitch,yaw\n0,1,2,3,4,5,6\n1 1 2 3 4 5 6\n", 3);
        assert!(
            m.contains("mixed delimiters") && m.contains("comma-separated"),
            "{m}"
        );
        let m = parse_err(
            "t x y z roll pitch yaw\n0 1 2 3 4 5 6\n1\t1\t2\t3\t4\t5\t6\n",
            3,
        );
        assert!(m.contains("mixed delimiters") && m.contains("tab"), "{m}");
        let m = parse_err(
            "t\tx\ty\tz\troll\tpitch\tyaw\n0\t1\t2\t3\t0.4\t0.5 0.6\n",
            2,
        );
        assert!(
            m.contains("mixed delimiters") && m.contains("spaces"),
            "{m}"
        );
        let m = parse_err(
            "t\tx\ty\tz\troll\tpitch\tyaw\n0\t1\t2\t3\t0.4\t0.5\t0,6\n",
            2,
        );
        assert!(m.contains("comma"), "{m}");
        let m = parse_err("t x y z roll pitch yaw\n0 1 2 3 4 5 6,\n", 2);
        assert!(m.contains("comma"), "{m}");
        let m = parse_err("t,x,y,z,roll,pitch,yaw\n0,1,2,,3,4,5,6\n", 2);
        assert!(m.contains("empty field 4"), "{m}");
    }

    #[test]
    fn refuses_bad_headers_naming_the_column() {
        let m = parse_err("# c\nt x y z rol pitch yaw\n", 2);
        assert!(m.contains("unknown column 'rol' (field 5)"), "{m}");
        let m = parse_err("t x y z roll pitch yaw x\n", 1);
        assert!(
            m.contains("column 'x' appears twice (fields 2 and 8)"),
            "{m}"
        );
        let m = parse_err("t x z roll yaw\n", 1);
        assert!(m.contains("missing column(s) 'y', 'pitch'"), "{m}");
        let m = parse_err("t x y z roll pitch yaw dx dy droll dpitch\n", 1);
        assert!(
            m.contains("incomplete first-derivative columns: missing 'dz', 'dyaw'"),
            "{m}"
        );
        let m = parse_err(
            "t x y z roll pitch yaw dx dy dz droll dpitch dyaw ddx ddy ddz ddpitch\n",
            1,
        );
        assert!(
            m.contains("incomplete second-derivative columns: missing 'ddroll', 'ddyaw'"),
            "{m}"
        );
        let m = parse_err(
            "t x y z roll pitch yaw ddx ddy ddz ddroll ddpitch ddyaw\n",
            1,
        );
        assert!(
            m.contains("need the first-derivative columns too: missing 'dx'"),
            "{m}"
        );
        let m = parse_err("# no header\n0 1 2 3 4 5 6\n", 2);
        assert!(
            m.contains("'0' (field 1) is a number, not a column name"),
            "{m}"
        );
    }

    #[test]
    fn refuses_bad_data_lines_naming_line_and_column() {
        let h = "t x y z roll pitch yaw\n";
        let m = parse_err(&format!("{h}0 1 2 3 4 5 6\n1 1 2 3 4 5\n"), 3);
        assert!(
            m.contains("too few fields: 6 of the 7") && m.contains("'yaw'"),
            "{m}"
        );
        let m = parse_err(&format!("{h}0 1 2 3 4 5 6 7\n"), 2);
        assert!(
            m.contains("too many fields: 8") && m.contains("names 7 columns"),
            "{m}"
        );
        let m = parse_err(&format!("{h}0 1 2 3 0.1 0.2 0.3\n1 1 2 3 abc 0.2 0.3\n"), 3);
        assert!(
            m.contains("column 'roll' (field 5): 'abc' is not a number"),
            "{m}"
        );
        for bad in ["NaN", "nan", "inf", "-infinity"] {
            let m = parse_err(
                &format!("{h}0 1 2 3 0.1 0.2 0.3\n1 1 2 3 0.1 {bad} 0.3\n"),
                3,
            );
            assert!(
                m.contains(&format!(
                    "column 'pitch' (field 6): '{bad}' is not a finite number"
                )),
                "{m}"
            );
        }
        let m = parse_err(
            &format!("{h}0 0 0 0 0 0 0\n0.5 0 0 0 0 0 0\n0.5 0 0 0 0 0 0\n"),
            4,
        );
        assert!(
            m.contains("time 0.5 s is not after the previous sample's time 0.5 s (line 3)"),
            "{m}"
        );
        let m = parse_err(
            &format!("{h}0 0 0 0 0 0 0\n1 0 0 0 0 0 0\n0.7 0 0 0 0 0 0\n"),
            4,
        );
        assert!(
            m.contains("time 0.7 s") && m.contains("1 s (line 3)"),
            "{m}"
        );
        let m = parse_err(&format!("{h}{}", rows7(3)), 4);
        assert!(
            m.contains("only 3 sample(s)") && m.contains("at least 4"),
            "{m}"
        );
        let m = parse_err(h, 1);
        assert!(m.contains("only 0 sample(s)"), "{m}");
        let m = parse_err("", 1);
        assert!(m.contains("empty motion file"), "{m}");
        let m = parse_err("# only\n\n# comments\n", 3);
        assert!(m.contains("no header line"), "{m}");
        let m = parse_err(&format!("{h}0 0 0 0 0 0 3.1\n1 0 0 0 0 0 -3.1\n"), 3);
        assert!(
            m.contains("column 'yaw' jumps by") && m.contains("unwrap"),
            "{m}"
        );
    }

    #[test]
    fn unreadable_file_is_an_io_error_with_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing.motion");
        let e = read_motion_file(&path, AngleUnits::Rad, AngleSequence::Xyz).unwrap_err();
        assert!(matches!(&e, Error::Io { path: p, .. } if p == &path), "{e}");
        assert!(e.to_string().contains("missing.motion"), "{e}");
        // A directory is not readable as a file either.
        let e = read_motion_file(dir.path(), AngleUnits::Rad, AngleSequence::Xyz).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
        // Not UTF-8: a parse error at the offending line.
        let bad = dir.path().join("bad.motion");
        std::fs::write(&bad, b"t x y z roll pitch yaw\n0 1 2 3 4 5 \xff\n").unwrap();
        let e = read_motion_file(&bad, AngleUnits::Rad, AngleSequence::Xyz).unwrap_err();
        assert!(matches!(e, Error::Parse { line: 2, .. }), "{e}");
    }

    #[test]
    fn round_trip_is_exact() {
        let src = sines();
        let mut rec = MotionRecord::from_source(&src, 0.0, 0.05, 400).unwrap();
        // Values across magnitudes, to exercise both number notations.
        rec.samples[3].position = crate::frames::InVec::new(1e-300, -2.5e17, 0.0);
        rec.samples[4].angles.yaw = -0.0;
        rec.samples[5].velocity = crate::frames::InVec::new(1e-7, 123456.789, -4e-6);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rec.motion");
        rec.to_file(&path).unwrap();
        assert!(!dir.path().join("rec.motion.tmp").exists());
        let back = MotionRecord::from_file(&path, AngleUnits::Rad, AngleSequence::Xyz).unwrap();
        assert_eq!(back.derivatives, DerivativeOrigin::Given);
        assert_eq!(back.samples.len(), rec.samples.len());
        for (a, b) in rec.samples.iter().zip(&back.samples) {
            assert_eq!(a.t.to_bits(), b.t.to_bits());
            let (ca, cb) = (sample_channels(a), sample_channels(b));
            for k in 0..18 {
                assert_eq!(
                    ca[k].to_bits(),
                    cb[k].to_bits(),
                    "t = {} {}",
                    a.t,
                    CHANNEL_NAMES[k]
                );
            }
        }
        // Overwriting an existing file works and stays atomic.
        rec.samples.truncate(10);
        rec.to_file(&path).unwrap();
        let again = MotionRecord::from_file(&path, AngleUnits::Rad, AngleSequence::Xyz).unwrap();
        assert_eq!(again.samples.len(), 10);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("# mii motion file"));
        assert!(text.contains("t\tx\ty\tz\troll\tpitch\tyaw\tdx\t"));
        assert!(text.contains("sequence xyz"));
    }

    #[test]
    fn writer_refuses_records_the_reader_would_refuse() {
        let src = sines();
        let mut rec = MotionRecord::from_source(&src, 0.0, 0.1, 3).unwrap();
        assert!(format_motion(&rec, AngleUnits::Rad).is_err());
        rec = MotionRecord::from_source(&src, 0.0, 0.1, 10).unwrap();
        rec.samples[6].acceleration = crate::frames::InVec::new(0.0, f64::NAN, 0.0);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("nan.motion");
        let e = rec.to_file(&path).unwrap_err();
        assert!(e.to_string().contains("ddy"), "{e}");
        assert!(!path.exists());
        assert!(!dir.path().join("nan.motion.tmp").exists());
        // A path into a missing folder: an io error naming the file.
        let rec = MotionRecord::from_source(&src, 0.0, 0.1, 10).unwrap();
        let e = rec
            .to_file(&dir.path().join("no/such/dir/x.motion"))
            .unwrap_err();
        assert!(
            matches!(e, Error::Io { .. }) && e.to_string().contains("x.motion.tmp"),
            "{e}"
        );
    }

    #[test]
    fn degree_files_are_converted_to_radians() {
        let text = "t x y z roll pitch yaw dx dy dz droll dpitch dyaw ddx ddy ddz ddroll ddpitch ddyaw\n\
            0 1 2 3 90 45 -30 0.5 0 0 10 20 30 0 0.25 0 -90 180 1\n\
            1 1 2 3 90 45 -30 0.5 0 0 10 20 30 0 0.25 0 -90 180 1\n\
            2 1 2 3 90 45 -30 0.5 0 0 10 20 30 0 0.25 0 -90 180 1\n\
            3 1 2 3 90 45 -30 0.5 0 0 10 20 30 0 0.25 0 -90 180 1\n";
        let r = parse_motion(text, Path::new(P), AngleUnits::Deg, AngleSequence::Zyx).unwrap();
        let d = std::f64::consts::PI / 180.0;
        assert_eq!(r.sequence, AngleSequence::Zyx);
        assert_eq!(r.derivatives, DerivativeOrigin::Given);
        let s = &r.samples[2];
        assert_relative_eq!(s.angles.roll, std::f64::consts::FRAC_PI_2, epsilon = 1e-15);
        assert_relative_eq!(s.angles.pitch, std::f64::consts::FRAC_PI_4, epsilon = 1e-15);
        assert_relative_eq!(s.angles.yaw, -30.0 * d, epsilon = 1e-15);
        assert_relative_eq!(s.angle_rates.pitch, 20.0 * d, epsilon = 1e-15);
        assert_relative_eq!(
            s.angle_accelerations.pitch,
            std::f64::consts::PI,
            epsilon = 1e-15
        );
        // Translations untouched.
        assert_relative_eq!(s.position.y(), 2.0);
        assert_relative_eq!(s.velocity.x(), 0.5);
        assert_relative_eq!(s.acceleration.y(), 0.25);
        // Written back in degrees, read as degrees: the same to rounding.
        let deg = format_motion(&r, AngleUnits::Deg).unwrap();
        assert!(deg.contains("\t90"), "{deg}");
        let back = parse_motion(&deg, Path::new(P), AngleUnits::Deg, AngleSequence::Zyx).unwrap();
        for (a, b) in r.samples.iter().zip(&back.samples) {
            let (ca, cb) = (sample_channels(a), sample_channels(b));
            for k in 0..18 {
                assert_relative_eq!(ca[k], cb[k], max_relative = 1e-15, epsilon = 1e-300);
            }
        }
        // In degrees the angle-jump limit is 180 deg.
        let ok = "t x y z roll pitch yaw\n0 0 0 0 0 0 0\n1 0 0 0 0 0 170\n2 0 0 0 0 0 340\n3 0 0 0 0 0 500\n";
        parse_motion(ok, Path::new(P), AngleUnits::Deg, AngleSequence::Xyz).unwrap();
        assert!(parse_motion(ok, Path::new(P), AngleUnits::Rad, AngleSequence::Xyz).is_err());
    }

    /// A record's text without its comment and header lines: the legacy
    /// headerless 19-column layout.
    fn headerless(text: &str) -> String {
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("t\t"))
            .map(|l| format!("{l}\n"))
            .collect()
    }

    #[test]
    fn headerless_files_read_with_an_explicit_column_order() {
        let src = sines();
        let rec = MotionRecord::from_source(&src, 0.0, 0.1, 40).unwrap();
        let body = headerless(&format_motion(&rec, AngleUnits::Rad).unwrap());
        assert!(body.starts_with("0\t"), "{body}");
        // Without an order: refused, pointing at the option.
        let m = parse_err(&body, 1);
        assert!(m.contains("give the column order"), "{m}");
        // With the 19-column order: the same record, exactly.
        let opts = MotionFileOptions::headerless(
            AngleUnits::Rad,
            AngleSequence::Xyz,
            Column::ALL.to_vec(),
        );
        let back = parse_motion_with(&body, Path::new(P), &opts).unwrap();
        assert_eq!(back.derivatives, DerivativeOrigin::Given);
        for (a, b) in rec.samples.iter().zip(&back.samples) {
            let (ca, cb) = (sample_channels(a), sample_channels(b));
            for k in 0..18 {
                assert_eq!(ca[k].to_bits(), cb[k].to_bits());
            }
        }
        // Seven columns in another order, space-separated, with comments.
        let text = "# legacy\n0 0.1 1 2 3 0.01 0.02\n1 0.1 1 2 3 0.01 0.02\n\
                    2 0.1 1 2 3 0.01 0.02\n3 0.1 1 2 3 0.01 0.02\n";
        let order = vec![
            Column::T,
            Column::Yaw,
            Column::X,
            Column::Y,
            Column::Z,
            Column::Roll,
            Column::Pitch,
        ];
        let opts =
            MotionFileOptions::headerless(AngleUnits::Deg, AngleSequence::Zyx, order.clone());
        let r = parse_motion_with(text, Path::new(P), &opts).unwrap();
        assert_eq!(r.derivatives, DerivativeOrigin::Spline);
        assert_relative_eq!(r.samples[1].angles.yaw, 0.1f64.to_radians());
        assert_relative_eq!(r.samples[1].position.z(), 3.0);
        // The dataset file from disk, through the reader.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("motion.inp");
        std::fs::write(&path, text).unwrap();
        let r2 = read_motion_file_with(&path, &opts).unwrap();
        assert_eq!(r2.samples.len(), 4);
        // A line with a missing field names the order, not a header.
        let short = format!("{text}4 0.1 1 2 3 0.01\n");
        match parse_motion_with(&short, Path::new(P), &opts) {
            Err(Error::Parse {
                line: 6, message, ..
            }) => assert!(
                message.contains("too few fields: 6 of the 7 the given column order")
                    && message.contains("'pitch'"),
                "{message}"
            ),
            other => panic!("{other:?}"),
        }
        // An order missing a basic column, or incomplete derivatives.
        let bad =
            MotionFileOptions::headerless(AngleUnits::Deg, AngleSequence::Xyz, order[..6].to_vec());
        let e = parse_motion_with(text, Path::new(P), &bad)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("ship.motion:2:")
                && e.contains("given column order")
                && e.contains("'pitch'"),
            "{e}"
        );
        // A header row and an order: refused, one or the other.
        let with_header = format!("t x y z roll pitch yaw\n{}", rows7(4));
        let opts = MotionFileOptions::headerless(
            AngleUnits::Rad,
            AngleSequence::Xyz,
            Column::BASIC.to_vec(),
        );
        let e = parse_motion_with(&with_header, Path::new(P), &opts)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("ship.motion:1:") && e.contains("has a header row"),
            "{e}"
        );
        // Column names round-trip.
        for c in Column::ALL {
            assert_eq!(Column::from_name(&c.name().to_uppercase()), Some(c));
        }
    }

    #[test]
    fn degrees_read_as_radians_are_refused_naming_column_and_value() {
        // A 264 deg roll, as a degree file read with the default units.
        let text = "t x y z roll pitch yaw\n0 0 0 0 10 1 0\n1 0 0 0 120 2 0\n\
                    2 0 0 0 264 3 0\n3 0 0 0 150 2 0\n4 0 0 0 1 0 0\n";
        let m = parse_err(text, 4);
        assert!(
            m.contains("column 'roll' reaches 264 rad")
                && m.contains("more than pi/2")
                && m.contains("units = \"deg\""),
            "{m}"
        );
        // Pitch likewise; yaw is not limited (a heading may turn).
        let text = "t x y z roll pitch yaw\n0 0 0 0 0 0 0\n1 0 0 0 0 -1.6 0\n2 0 0 0 0 0 0\n3 0 0 0 0 0 0\n";
        let m = parse_err(text, 3);
        assert!(
            m.contains("column 'pitch' reaches -1.6 rad (-92 deg)"),
            "{m}"
        );
        let ok = "t x y z roll pitch yaw\n0 0 0 0 1.5 -1.5 0\n1 0 0 0 0 0 3\n2 0 0 0 0 0 6\n3 0 0 0 0 0 9\n";
        parse(ok).unwrap();
        // Read as degrees, the first file is fine.
        let deg = "t x y z roll pitch yaw\n0 0 0 0 10 1 0\n1 0 0 0 120 2 0\n\
                   2 0 0 0 264 3 0\n3 0 0 0 150 2 0\n";
        let r = parse_motion(deg, Path::new(P), AngleUnits::Deg, AngleSequence::Xyz).unwrap();
        assert_relative_eq!(r.samples[2].angles.roll, 264f64.to_radians());
    }

    #[test]
    fn accepts_fortran_exponents() {
        let text = "t x y z roll pitch yaw\n0 1.5D-3 0 0 0 0 0\n1 2d2 0 0 0 0 0\n2 0 0 0 0 0 0\n3 0 0 0 0 0 0\n";
        let r = parse(text).unwrap();
        assert_relative_eq!(r.samples[0].position.x(), 1.5e-3);
        assert_relative_eq!(r.samples[1].position.x(), 200.0);
    }

    /// Write only the given columns of `rec` (space-separated, shortest form).
    fn partial_file(rec: &MotionRecord, channels: usize) -> String {
        let mut s = String::from("t");
        for name in &CHANNEL_NAMES[..channels] {
            s.push(' ');
            s.push_str(name);
        }
        s.push('\n');
        for smp in &rec.samples {
            s.push_str(&format_number(smp.t));
            for v in &sample_channels(smp)[..channels] {
                s.push(' ');
                s.push_str(&format_number(*v));
            }
            s.push('\n');
        }
        s
    }

    /// Worst errors of the velocity-level and acceleration-level channels
    /// of `got` against `src`, each divided by the channel's error bound
    /// (`c_v h^3 m4`, `c_a h^p m_a`), at the record's times and between them
    /// through [`TabulatedMotion`]. `m4` is the bound of the fourth
    /// derivative of the positions; for accelerations from given velocities
    /// pass `accel_order = 3` (bound `c_v h^3 m5`), from positions 2
    /// (bound `c_a h^2 m4`).
    fn derivative_errors(
        got: &MotionRecord,
        src: &SineMotion,
        h: f64,
        accel_order: i32,
    ) -> [f64; 4] {
        let m = |k: usize, order: i32| src.derivative_bound(Dof::ALL[k], order);
        let bound_v = |k: usize| 0.3 * h.powi(3) * m(k, 4);
        let bound_a = |k: usize| match accel_order {
            2 => 1.0 * h * h * m(k, 4),
            _ => 0.3 * h.powi(3) * m(k, 5),
        };
        let mut worst = [0.0f64; 4];
        let mut check = |g: &[f64; 18], w: &[f64; 18], at_knot: bool| {
            let j = if at_knot { 0 } else { 2 };
            for k in 0..6 {
                worst[j] = worst[j].max((g[k + 6] - w[k + 6]).abs() / bound_v(k));
                worst[j + 1] = worst[j + 1].max((g[k + 12] - w[k + 12]).abs() / bound_a(k));
            }
        };
        for s in &got.samples {
            let (g, w) = (sample_channels(s), sample_channels(&src.sample(s.t)));
            for k in 0..6 {
                assert_eq!(g[k].to_bits(), w[k].to_bits());
            }
            check(&g, &w, true);
        }
        let tab = TabulatedMotion::new(got).unwrap();
        let (t0, t1) = tab.time_span();
        for i in 0..=2000 {
            let t = t0 + (t1 - t0) * (i as f64 + 0.37) / 2001.0;
            check(
                &sample_channels(&tab.sample(t)),
                &sample_channels(&src.sample(t)),
                false,
            );
        }
        worst
    }

    #[test]
    fn derivatives_obtained_by_spline_match_the_analytic_motion() {
        // Sampled at h = 0.1 s (fastest component 0.8 rad/s, w h = 0.08).
        // Stated bounds, per channel, with m_p = sum |A| w^p of its
        // components: velocities from positions <= 0.3 h^3 m4;
        // accelerations from positions <= 1.0 h^2 m4; accelerations from
        // given velocities <= 0.3 h^3 m5 (for the heave component, A = 0.8 m,
        // w = 0.75 rad/s: 7.6e-5 m/s, 2.5e-3 m/s^2, 5.7e-5 m/s^2).
        let src = sines();
        let rec = MotionRecord::from_source(&src, 0.0, 0.1, 601).unwrap();

        let only_positions = parse(&partial_file(&rec, 6)).unwrap();
        assert_eq!(only_positions.derivatives, DerivativeOrigin::Spline);
        let w = derivative_errors(&only_positions, &src, 0.1, 2);
        assert!(w.iter().all(|&r| r < 1.0), "fractions of the bounds {w:?}");

        let with_velocities = parse(&partial_file(&rec, 12)).unwrap();
        assert_eq!(
            with_velocities.derivatives,
            DerivativeOrigin::SplineFromVelocities
        );
        for (a, b) in with_velocities.samples.iter().zip(&rec.samples) {
            assert_eq!(a.velocity, b.velocity);
            assert_eq!(a.angle_rates, b.angle_rates);
        }
        let wv = derivative_errors(&with_velocities, &src, 0.1, 3);
        assert!(wv[1] < 1.0 && wv[3] < 1.0, "fractions of the bounds {wv:?}");

        // Halving the step: the same bounds, scaled by h^3 and h^2, still hold
        // (the errors fall at the expected orders).
        let fine = MotionRecord::from_source(&src, 0.0, 0.05, 1201).unwrap();
        let wf = derivative_errors(&parse(&partial_file(&fine, 6)).unwrap(), &src, 0.05, 2);
        assert!(
            wf.iter().all(|&r| r < 1.0),
            "fractions of the bounds at h/2 {wf:?}"
        );
        assert!(w[0] > 0.2 && wf[0] > 0.2, "bounds not loose: {w:?} {wf:?}");
    }

    #[test]
    fn spline_derivatives_are_what_the_tabulated_source_returns_at_the_samples() {
        let src = sines();
        let rec = MotionRecord::from_source(&src, 1.0, 0.2, 50).unwrap();
        let read = parse(&partial_file(&rec, 6)).unwrap();
        let tab = TabulatedMotion::new(&read).unwrap();
        for s in &read.samples {
            let got: ShipMotionSample = tab.sample(s.t);
            let (a, b) = (sample_channels(&got), sample_channels(s));
            for k in 0..18 {
                assert_eq!(a[k].to_bits(), b[k].to_bits(), "{}", CHANNEL_NAMES[k]);
            }
        }
    }
}
