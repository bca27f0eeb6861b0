//! Scatter diagrams: a user's table of how often each (Hs, Tp) sea state
//! occurs, read from CSV in the layouts designers have.
//!
//! # Accepted layouts
//!
//! Fields are separated by commas (when the header line has one) or by
//! white space; `#` starts a comment line; blank lines are skipped. The
//! layout is told from the header, the first line that is not a comment:
//!
//! **Long form**: one cell a line. The header names the columns, in any
//! order, case-insensitive:
//! - `hs_m`: significant wave height, m (>= 0);
//! - the period, exactly one of `tp_s` (modal/peak period, s) or `tz_s`
//!   (mean zero-crossing period, s), > 0;
//! - the occurrence, exactly one of `probability` (fractions summing to 1),
//!   `percent` (per cents summing to 100) or `count` (numbers of
//!   observations, any total).
//!
//! ```text
//! hs_m,tp_s,probability
//! 1.0,8.0,0.6
//! 2.0,10.0,0.4
//! ```
//!
//! **Matrix**: an Hs x Tp (or Tz) table. The first field of the header is
//! the corner label `<rows>\<columns>` (or `<rows>/<columns>`), one of
//! `hs_m\tp_s`, `hs_m\tz_s`, `tp_s\hs_m`, `tz_s\hs_m` (`hs`, `tp`, `tz`
//! without the unit suffix also accepted); the rest of the header are the
//! column values; each following line is a row value then one cell per
//! column. Empty cells (two commas in a row) are zero. The cells are
//! probabilities, per cents or counts as a comment line before the header
//! says (`# cells: probability`, `# cells: percent`, `# cells: count`);
//! without one they are taken as probabilities when they sum to 1 (within
//! [`SCATTER_SUM_TOLERANCE`]) and as counts when they are all whole numbers,
//! and refused as ambiguous otherwise (a per-cent table with decimals needs
//! `# cells: percent`). Zero cells are dropped.
//!
//! ```text
//! # cells: count
//! hs_m\tp_s, 6, 8, 10
//! 1.0,       12, 30, 8
//! 3.0,        0, 14, 20
//! ```
//!
//! # Conversions, stated in [`ScatterDiagram::notes`]
//!
//! - Per cents and counts are normalised to probabilities (fractions of the
//!   total).
//! - A Tz table is converted to Tp with the Bretschneider ratio
//!   `Tz = 0.7104 Tp` ([`TZ_OVER_TP`], `1/(1.25 pi)^(1/4)`, often rounded
//!   to 0.710): the toolkit's spectra are parameterised by Tp.
//!
//! # Refused, naming the line and the field
//!
//! A header in neither layout, or naming two periods (`tp_s` and `tz_s`) or
//! two occurrence columns; a field that is not a finite number; Hs < 0,
//! a period <= 0, an occurrence < 0; a repeated (Hs, period) cell, row or
//! column; a row with the wrong number of fields; no cells; probabilities
//! that do not sum to 1 within [`SCATTER_SUM_TOLERANCE`]
//! ([`Error::ProbabilitySum`]) or per cents that do not sum to 100 within
//! 100 times it.

use super::{SCATTER_SUM_TOLERANCE, SeaStateTable};
use crate::error::{Error, Result};
use serde::Serialize;
use std::path::Path;

/// `Tz / Tp` of the Bretschneider spectrum, `1/(1.25 pi)^(1/4)` = 0.71037
/// (the ratio [`crate::spectrum::Spectrum::bretschneider_tz`] uses), by
/// which a Tz scatter diagram is converted to Tp.
pub const TZ_OVER_TP: f64 = 0.710_370_680_985_661_3;

/// One cell of a scatter diagram.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct ScatterCell {
    /// Significant wave height of the cell, m.
    pub hs_m: f64,
    /// Modal (peak) period of the cell, s (converted from Tz when the file
    /// gives Tz).
    pub tp_s: f64,
    /// Probability of the cell, fraction.
    pub probability: f64,
}

/// The layout a scatter diagram was read in (module docs).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ScatterLayout {
    /// One cell a line (`hs_m, tp_s, probability` columns).
    Long,
    /// A matrix with Hs down the rows and the period across.
    HsRows,
    /// A matrix with the period down the rows and Hs across.
    PeriodRows,
    /// Built from a sea-state table ([`ScatterDiagram::from_table`]).
    Table,
}

/// What the cells of a scatter diagram file hold.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ScatterCellKind {
    /// Fractions summing to 1.
    Probability,
    /// Per cents summing to 100.
    Percent,
    /// Numbers of observations (normalised by their total).
    Count,
}

impl ScatterCellKind {
    fn parse(name: &str) -> Option<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "probability" => Some(Self::Probability),
            "percent" => Some(Self::Percent),
            "count" => Some(Self::Count),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Probability => "probability",
            Self::Percent => "percent",
            Self::Count => "count",
        }
    }
}

/// The period a scatter diagram file gives.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ScatterPeriod {
    /// Modal (peak) period Tp.
    Tp,
    /// Mean zero-crossing period Tz (converted with [`TZ_OVER_TP`]).
    Tz,
}

/// A user's Hs x Tp scatter diagram: cells with probabilities summing to 1.
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterDiagram {
    source: String,
    cells: Vec<ScatterCell>,
    layout: ScatterLayout,
    kind: ScatterCellKind,
    period: ScatterPeriod,
    notes: Vec<String>,
}

/// The axes of a matrix corner label.
#[derive(Copy, Clone, PartialEq, Eq)]
enum Axis {
    Hs,
    Period(ScatterPeriod),
}

impl Axis {
    fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "hs_m" | "hs" => Some(Self::Hs),
            "tp_s" | "tp" => Some(Self::Period(ScatterPeriod::Tp)),
            "tz_s" | "tz" => Some(Self::Period(ScatterPeriod::Tz)),
            _ => None,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Self::Hs => "Hs",
            Self::Period(ScatterPeriod::Tp) => "Tp",
            Self::Period(ScatterPeriod::Tz) => "Tz",
        }
    }

    /// Check a value of this axis, or say what was expected.
    fn check(self, v: f64) -> std::result::Result<(), String> {
        match self {
            Self::Hs if v < 0.0 => Err(format!("Hs {v} m: expected >= 0 m")),
            Self::Period(_) if v <= 0.0 => Err(format!("{} {v} s: expected > 0 s", self.label())),
            _ => Ok(()),
        }
    }
}

/// A cell as read: line, Hs, period, occurrence.
struct RawCell {
    line: usize,
    hs: f64,
    period: f64,
    value: f64,
}

fn split(l: &str) -> Vec<&str> {
    if l.contains(',') {
        l.split(',').map(str::trim).collect()
    } else {
        l.split_whitespace().collect()
    }
}

fn number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

const EXPECTED_HEADER: &str = "expected a header: either the long form naming the columns hs_m, \
     tp_s or tz_s, and probability, percent or count; or a matrix whose first field is the \
     corner label hs_m\\tp_s (or hs_m\\tz_s, tp_s\\hs_m, tz_s\\hs_m) followed by the column values";

impl ScatterDiagram {
    /// Parse a scatter diagram in any of the layouts of the module docs;
    /// `label` names the text in errors. Every refusal names `label`, the
    /// line and (for a value) the field and what was expected.
    pub fn from_csv_str(text: &str, label: &str) -> Result<Self> {
        let err = |line: usize, msg: String| Error::parse(label, line, msg);
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let last_line = text.lines().count().max(1);
        let mut declared: Option<(usize, ScatterCellKind)> = None;
        let mut content = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if let Some(c) = line.strip_prefix('#') {
                if content.is_empty()
                    && let Some((k, v)) = c.split_once(':')
                    && k.trim().eq_ignore_ascii_case("cells")
                {
                    let kind = ScatterCellKind::parse(v).ok_or_else(|| {
                        err(
                            i + 1,
                            format!(
                                "cells '{}': expected probability, percent or count",
                                v.trim()
                            ),
                        )
                    })?;
                    declared = Some((i + 1, kind));
                }
                continue;
            }
            if !line.is_empty() {
                content.push((i + 1, line));
            }
        }
        let Some(&(header_line, header)) = content.first() else {
            return Err(err(
                last_line,
                format!("no header line (only comments and blank lines): {EXPECTED_HEADER}"),
            ));
        };
        let names = split(header);
        let corner = names[0]
            .split_once(['\\', '/'])
            .map(|(a, b)| (Axis::parse(a), Axis::parse(b)));
        let (layout, period, kind, raw) = match corner {
            Some((Some(rows), Some(cols))) => {
                let (layout, period) = match (rows, cols) {
                    (Axis::Hs, Axis::Period(p)) => (ScatterLayout::HsRows, p),
                    (Axis::Period(p), Axis::Hs) => (ScatterLayout::PeriodRows, p),
                    _ => {
                        return Err(err(
                            header_line,
                            format!(
                                "corner label '{}' (field 1): one axis must be Hs (hs_m) and the \
                                 other the period (tp_s or tz_s)",
                                names[0]
                            ),
                        ));
                    }
                };
                let raw = read_matrix(&content, rows, cols, label)?;
                (layout, period, declared.map(|d| d.1), raw)
            }
            Some(_) => {
                return Err(err(
                    header_line,
                    format!(
                        "corner label '{}' (field 1) names no known axes: {EXPECTED_HEADER}",
                        names[0]
                    ),
                ));
            }
            None => {
                let (period, kind, raw) = read_long(&content, label)?;
                if let Some((line, d)) = declared
                    && d != kind
                {
                    return Err(err(
                        line,
                        format!(
                            "'# cells: {}' contradicts the header's '{}' column (line {header_line})",
                            d.name(),
                            kind.name()
                        ),
                    ));
                }
                (ScatterLayout::Long, period, Some(kind), raw)
            }
        };
        if raw.is_empty() {
            return Err(err(
                last_line,
                "no cells (no data line, or a matrix of zeros)".into(),
            ));
        }
        // Repeated (Hs, period) cells (long form; a matrix's rows and
        // columns were checked as read).
        for (k, c) in raw.iter().enumerate() {
            if let Some(first) = raw[..k]
                .iter()
                .find(|o| (o.hs - c.hs).abs() < 1e-12 && (o.period - c.period).abs() < 1e-12)
            {
                return Err(err(
                    c.line,
                    format!(
                        "cell Hs {} m, {} {} s repeats line {}",
                        c.hs,
                        Axis::Period(period).label(),
                        c.period,
                        first.line
                    ),
                ));
            }
        }
        let sum: f64 = raw.iter().map(|c| c.value).sum();
        let kind = match kind {
            Some(k) => k,
            None if (sum - 1.0).abs() <= SCATTER_SUM_TOLERANCE => ScatterCellKind::Probability,
            None if raw
                .iter()
                .all(|c| (c.value - c.value.round()).abs() <= 1e-9) =>
            {
                ScatterCellKind::Count
            }
            None => {
                return Err(err(
                    header_line,
                    format!(
                        "ambiguous cells: they sum to {sum}, so they are not probabilities \
                         (sum 1 within {SCATTER_SUM_TOLERANCE}), and they are not all whole \
                         numbers, so not counts; say what they are with a comment line \
                         '# cells: percent' (or probability, count) before the header"
                    ),
                ));
            }
        };
        let mut notes = Vec::new();
        let scale = match kind {
            ScatterCellKind::Probability => {
                if (sum - 1.0).abs() > SCATTER_SUM_TOLERANCE {
                    return Err(Error::ProbabilitySum {
                        path: label.into(),
                        sum,
                        tolerance: SCATTER_SUM_TOLERANCE,
                    });
                }
                1.0
            }
            ScatterCellKind::Percent => {
                if (sum - 100.0).abs() > 100.0 * SCATTER_SUM_TOLERANCE {
                    return Err(err(
                        last_line,
                        format!(
                            "per cents sum to {sum}, expected 100 within {}",
                            100.0 * SCATTER_SUM_TOLERANCE
                        ),
                    ));
                }
                notes.push(format!(
                    "{label}: cells are per cents (sum {sum}), divided by 100"
                ));
                100.0
            }
            ScatterCellKind::Count => {
                notes.push(format!(
                    "{label}: cells are counts ({}), normalised by their total {sum} to \
                     probabilities",
                    if declared.is_some() || layout == ScatterLayout::Long {
                        "as the file says"
                    } else {
                        "all whole numbers, not summing to 1"
                    }
                ));
                sum
            }
        };
        if scale <= 0.0 {
            return Err(err(
                last_line,
                "the cells sum to zero: no occurrences".into(),
            ));
        }
        let tp_factor = match period {
            ScatterPeriod::Tp => 1.0,
            ScatterPeriod::Tz => {
                notes.push(format!(
                    "{label}: periods are Tz, converted to Tp with the Bretschneider ratio \
                     Tz = {TZ_OVER_TP:.4} Tp (Tp = Tz / {TZ_OVER_TP:.4})"
                ));
                1.0 / TZ_OVER_TP
            }
        };
        Ok(Self {
            source: label.to_string(),
            cells: raw
                .iter()
                .map(|c| ScatterCell {
                    hs_m: c.hs,
                    tp_s: c.period * tp_factor,
                    probability: c.value / scale,
                })
                .collect(),
            layout,
            kind,
            period,
            notes,
        })
    }

    /// Read a scatter diagram file ([`ScatterDiagram::from_csv_str`]),
    /// through [`crate::io::read_text`] (files over the size limit and
    /// devices are refused before reading).
    pub fn from_csv_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::io::read_text(path)?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// A scatter diagram with one cell per tabulated sea state that has both
    /// a mean Hs and a modal Tp, at those values, probabilities renormalised
    /// over the cells kept (for STANAG 4194: sea states 2 to 8).
    pub fn from_table(table: &SeaStateTable) -> Result<Self> {
        let kept: Vec<ScatterCell> = table
            .rows()
            .iter()
            .filter_map(|r| {
                Some(ScatterCell {
                    hs_m: r.hs_mean_m?,
                    tp_s: r.tp_modal_s?,
                    probability: r.probability,
                })
            })
            .filter(|c| c.probability > 0.0)
            .collect();
        let total: f64 = kept.iter().map(|c| c.probability).sum();
        if kept.is_empty() || total <= 0.0 {
            return Err(Error::Invalid(format!(
                "sea-state table {} has no row with Hs, Tp and a probability",
                table.area()
            )));
        }
        Ok(Self {
            source: format!(
                "STANAG 4194 table {} (sea states with mean Hs and modal Tp)",
                table.area()
            ),
            cells: kept
                .into_iter()
                .map(|c| ScatterCell {
                    probability: c.probability / total,
                    ..c
                })
                .collect(),
            layout: ScatterLayout::Table,
            kind: ScatterCellKind::Probability,
            period: ScatterPeriod::Tp,
            notes: vec![format!(
                "sea-state table {}: probabilities renormalised over the sea states with a mean \
                 Hs and a modal Tp (total {total:.4} before)",
                table.area()
            )],
        })
    }

    /// Where the diagram came from (file name or description).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The cells, in file order (a matrix row by row), Tp in s,
    /// probabilities summing to 1.
    pub fn cells(&self) -> &[ScatterCell] {
        &self.cells
    }

    /// The layout the diagram was read in.
    pub fn layout(&self) -> ScatterLayout {
        self.layout
    }

    /// What the file's cells held (probabilities for a table).
    pub fn cell_kind(&self) -> ScatterCellKind {
        self.kind
    }

    /// The period the file gave (cells are in Tp whichever it was).
    pub fn period(&self) -> ScatterPeriod {
        self.period
    }

    /// The conversions applied on reading (counts or per cents normalised,
    /// Tz converted to Tp), one sentence each naming the file: for the
    /// caller to print and record with the results. Empty when the file
    /// held probabilities against Tp.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }
}

/// The cells of a long-form table: `(period, kind, cells)`.
fn read_long(
    content: &[(usize, &str)],
    label: &str,
) -> Result<(ScatterPeriod, ScatterCellKind, Vec<RawCell>)> {
    let err = |line: usize, msg: String| Error::parse(label, line, msg);
    let (header_line, header) = content[0];
    let names: Vec<String> = split(header)
        .iter()
        .map(|f| f.to_ascii_lowercase())
        .collect();
    let find = |n: &str| names.iter().position(|x| x == n);
    let one_of =
        |options: &[&'static str]| -> std::result::Result<Option<(usize, &'static str)>, String> {
            let found: Vec<(usize, &'static str)> = options
                .iter()
                .filter_map(|&o| find(o).map(|i| (i, o)))
                .collect();
            match found.as_slice() {
                [] => Ok(None),
                [one] => Ok(Some(*one)),
                many => Err(format!(
                    "ambiguous header: columns {} all given, expected exactly one of them",
                    many.iter()
                        .map(|(i, n)| format!("'{n}' (field {})", i + 1))
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            }
        };
    let hs = find("hs_m");
    let period = one_of(&["tp_s", "tz_s"]).map_err(|m| err(header_line, m))?;
    let kind = one_of(&["probability", "percent", "count"]).map_err(|m| err(header_line, m))?;
    let (Some(hs), Some((pcol, pname)), Some((kcol, kname))) = (hs, period, kind) else {
        return Err(err(
            header_line,
            format!("found '{header}': {EXPECTED_HEADER}"),
        ));
    };
    let period = if pname == "tz_s" {
        ScatterPeriod::Tz
    } else {
        ScatterPeriod::Tp
    };
    let kind = ScatterCellKind::parse(kname).unwrap_or(ScatterCellKind::Probability);
    let width = names.len();
    let mut cells = Vec::new();
    for &(line, body) in &content[1..] {
        let fields = split(body);
        if fields.len() != width {
            return Err(err(
                line,
                format!(
                    "expected {width} fields (as the header, line {header_line}), found {}",
                    fields.len()
                ),
            ));
        }
        let num = |k: usize| -> Result<f64> {
            number(fields[k]).ok_or_else(|| {
                err(
                    line,
                    format!(
                        "{} '{}' (field {}): expected a finite number",
                        names[k],
                        fields[k],
                        k + 1
                    ),
                )
            })
        };
        let (h, p, v) = (num(hs)?, num(pcol)?, num(kcol)?);
        if h < 0.0 {
            return Err(err(
                line,
                format!("hs_m {h} (field {}): expected >= 0 m", hs + 1),
            ));
        }
        if p <= 0.0 {
            return Err(err(
                line,
                format!("{pname} {p} (field {}): expected > 0 s", pcol + 1),
            ));
        }
        if v < 0.0 {
            return Err(err(
                line,
                format!("{kname} {v} (field {}): expected >= 0", kcol + 1),
            ));
        }
        cells.push(RawCell {
            line,
            hs: h,
            period: p,
            value: v,
        });
    }
    Ok((period, kind, cells))
}

/// The non-zero cells of a matrix whose rows are `rows` and columns `cols`.
fn read_matrix(
    content: &[(usize, &str)],
    rows: Axis,
    cols: Axis,
    label: &str,
) -> Result<Vec<RawCell>> {
    let err = |line: usize, msg: String| Error::parse(label, line, msg);
    let (header_line, header) = content[0];
    let names = split(header);
    let mut col_values = Vec::with_capacity(names.len() - 1);
    for (k, f) in names.iter().enumerate().skip(1) {
        let v = number(f).ok_or_else(|| {
            err(
                header_line,
                format!(
                    "column value '{f}' (field {}): expected a finite {} in the header",
                    k + 1,
                    cols.label()
                ),
            )
        })?;
        cols.check(v)
            .map_err(|m| err(header_line, format!("field {}: {m}", k + 1)))?;
        if let Some(j) = col_values.iter().position(|&c: &f64| (c - v).abs() < 1e-12) {
            return Err(err(
                header_line,
                format!(
                    "{} {v} (field {}) repeats field {}",
                    cols.label(),
                    k + 1,
                    j + 2
                ),
            ));
        }
        col_values.push(v);
    }
    if col_values.is_empty() {
        return Err(err(
            header_line,
            format!("no {} values after the corner label", cols.label()),
        ));
    }
    let width = names.len();
    let mut row_values: Vec<(f64, usize)> = Vec::new();
    let mut cells = Vec::new();
    for &(line, body) in &content[1..] {
        let fields = split(body);
        if fields.len() != width {
            return Err(err(
                line,
                format!(
                    "expected {width} fields (a {} value and {} cells, as the header, line \
                     {header_line}), found {}",
                    rows.label(),
                    width - 1,
                    fields.len()
                ),
            ));
        }
        let r = number(fields[0]).ok_or_else(|| {
            err(
                line,
                format!(
                    "row value '{}' (field 1): expected a finite {}",
                    fields[0],
                    rows.label()
                ),
            )
        })?;
        rows.check(r)
            .map_err(|m| err(line, format!("field 1: {m}")))?;
        if let Some(&(_, first)) = row_values.iter().find(|(v, _)| (v - r).abs() < 1e-12) {
            return Err(err(
                line,
                format!("{} {r} repeats the row of line {first}", rows.label()),
            ));
        }
        row_values.push((r, line));
        for (k, f) in fields.iter().enumerate().skip(1) {
            let c = col_values[k - 1];
            let v = if f.is_empty() {
                0.0
            } else {
                number(f).ok_or_else(|| {
                    err(
                        line,
                        format!(
                            "cell '{f}' (field {}, {} {r}, {} {c}): expected a finite number",
                            k + 1,
                            rows.label(),
                            cols.label()
                        ),
                    )
                })?
            };
            if v < 0.0 {
                return Err(err(
                    line,
                    format!(
                        "cell {v} (field {}, {} {r}, {} {c}): expected an occurrence >= 0",
                        k + 1,
                        rows.label(),
                        cols.label()
                    ),
                ));
            }
            if v > 0.0 {
                let (hs, period) = if rows == Axis::Hs { (r, c) } else { (c, r) };
                cells.push(RawCell {
                    line,
                    hs,
                    period,
                    value: v,
                });
            }
        }
    }
    Ok(cells)
}

#[cfg(test)]
mod tests {
    use super::super::Area;
    use super::*;
    use approx::assert_relative_eq;

    fn parse(text: &str) -> Result<ScatterDiagram> {
        ScatterDiagram::from_csv_str(text, "s.csv")
    }

    fn message(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    fn cell(d: &ScatterDiagram, hs: f64, tp: f64) -> f64 {
        d.cells()
            .iter()
            .find(|c| (c.hs_m - hs).abs() < 1e-12 && (c.tp_s - tp).abs() < 1e-9)
            .map_or(0.0, |c| c.probability)
    }

    #[test]
    fn tz_over_tp_is_the_bretschneider_ratio() {
        assert_relative_eq!(
            TZ_OVER_TP,
            crate::spectrum::bretschneider_tz_over_tp(),
            max_relative = 1e-7
        );
        // And the spectrum built from Tp = Tz / ratio has that Tz.
        let tz = 7.0;
        let s = crate::spectrum::Spectrum::bretschneider(2.0, tz / TZ_OVER_TP).unwrap();
        let (m0, m2) = (s.moment(0).unwrap(), s.moment(2).unwrap());
        assert_relative_eq!(
            std::f64::consts::TAU * (m0 / m2).sqrt(),
            tz,
            max_relative = 1e-4
        );
    }

    #[test]
    fn matrix_layout_with_counts_and_both_orientations() {
        let text = "# designer's table\n# cells: count\nhs_m\\tp_s, 6, 8, 10\n\
                    1.0, 12, 30, 8\n3.0, 0, , 50\n";
        let d = parse(text).unwrap();
        assert_eq!(d.layout(), ScatterLayout::HsRows);
        assert_eq!(d.cell_kind(), ScatterCellKind::Count);
        assert_eq!(d.period(), ScatterPeriod::Tp);
        assert_eq!(d.cells().len(), 4, "zero and empty cells dropped");
        assert_relative_eq!(cell(&d, 1.0, 8.0), 0.3, epsilon = 1e-15);
        assert_relative_eq!(cell(&d, 3.0, 10.0), 0.5, epsilon = 1e-15);
        let sum: f64 = d.cells().iter().map(|c| c.probability).sum();
        assert_relative_eq!(sum, 1.0, epsilon = 1e-15);
        assert_eq!(d.notes().len(), 1);
        assert!(
            d.notes()[0].contains("s.csv")
                && d.notes()[0].contains("counts")
                && d.notes()[0].contains("100"),
            "{:?}",
            d.notes()
        );
        // The transposed table, white-space separated, counts detected as
        // whole numbers (said so in the note).
        let t = "tp_s/hs_m 1.0 3.0\n6 12 0\n8 30 0\n10 8 50\n";
        let e = parse(t).unwrap();
        assert_eq!(e.layout(), ScatterLayout::PeriodRows);
        for c in d.cells() {
            assert_relative_eq!(cell(&e, c.hs_m, c.tp_s), c.probability, epsilon = 1e-15);
        }
        assert!(e.notes()[0].contains("whole numbers"), "{:?}", e.notes());
        // Probabilities in a matrix: no note.
        let p = parse("hs\\tp,8,10\n1,0.25,0.25\n2,0.5,\n").unwrap();
        assert!(p.notes().is_empty());
        assert_relative_eq!(cell(&p, 2.0, 8.0), 0.5);
    }

    #[test]
    fn percent_and_tz_tables_are_converted_and_noted() {
        let text = "# cells: percent\nhs_m\\tz_s,5.5,7.5\n1.5,20.5,30\n2.5,,49.5\n";
        let d = parse(text).unwrap();
        let tp = 7.5 / TZ_OVER_TP;
        assert_relative_eq!(cell(&d, 2.5, tp), 0.495, epsilon = 1e-15);
        assert_relative_eq!(
            d.cells()[0].tp_s,
            5.5 / 0.710_370_680_985_661_3,
            max_relative = 1e-12
        );
        assert_eq!(d.notes().len(), 2);
        assert!(d.notes()[0].contains("per cents"), "{:?}", d.notes());
        assert!(
            d.notes()[1].contains("Tz") && d.notes()[1].contains("Tz = 0.7104 Tp"),
            "{:?}",
            d.notes()
        );
        // Long form with Tz and counts.
        let l = parse("hs_m,tz_s,count\n1.0,5.0,3\n2.0,6.0,1\n").unwrap();
        assert_eq!(l.layout(), ScatterLayout::Long);
        assert_relative_eq!(l.cells()[0].probability, 0.75);
        assert_relative_eq!(l.cells()[1].tp_s, 6.0 / TZ_OVER_TP);
        assert_eq!(l.notes().len(), 2);
        // Long form in per cents.
        let l = parse("percent hs_m tp_s\n60 1 8\n40 2 9\n").unwrap();
        assert_relative_eq!(l.cells()[1].probability, 0.4);
        let e = message("hs_m,tp_s,percent\n1,8,60\n2,9,30\n");
        assert!(e.starts_with("s.csv:3:") && e.contains("sum to 90"), "{e}");
    }

    #[test]
    fn malformed_and_ambiguous_files_are_refused_with_line_and_field() {
        // Ambiguous headers.
        let e = message("hs_m,tp_s,tz_s,probability\n1,8,6,1\n");
        assert!(
            e.starts_with("s.csv:1:") && e.contains("ambiguous") && e.contains("'tz_s' (field 3)"),
            "{e}"
        );
        let e = message("hs_m,tp_s,probability,count\n1,8,1,1\n");
        assert!(
            e.contains("ambiguous") && e.contains("'count' (field 4)"),
            "{e}"
        );
        // Ambiguous matrix cells: neither probabilities nor counts.
        let e = message("hs_m\\tp_s,8,10\n1,20.5,30\n2,,49\n");
        assert!(
            e.starts_with("s.csv:1:")
                && e.contains("ambiguous cells")
                && e.contains("# cells: percent"),
            "{e}"
        );
        // Bad corner, bad column value, repeated column and row.
        let e = message("hs_m\\hs_m,8\n1,1\n");
        assert!(
            e.contains("corner label") && e.contains("one axis must be Hs"),
            "{e}"
        );
        let e = message("hs_m\\period,8\n1,1\n");
        assert!(e.contains("names no known axes"), "{e}");
        let e = message("hs_m\\tp_s,8,x\n1,1,0\n");
        assert!(
            e.starts_with("s.csv:1:") && e.contains("'x' (field 3)"),
            "{e}"
        );
        let e = message("hs_m\\tp_s,8,0\n1,1,0\n");
        assert!(
            e.contains("field 3") && e.contains("Tp 0 s: expected > 0"),
            "{e}"
        );
        let e = message("hs_m\\tp_s,8,9,8\n1,1,0,0\n");
        assert!(e.contains("Tp 8 (field 4) repeats field 2"), "{e}");
        let e = message("hs_m\\tp_s,8,9\n1,0.5,0\n1,0.5,0\n");
        assert!(
            e.starts_with("s.csv:3:") && e.contains("repeats the row of line 2"),
            "{e}"
        );
        // Bad cells: line, field, and the cell's Hs and Tp named.
        let e = message("hs_m\\tp_s,8,9\n1,0.5,abc\n");
        assert!(
            e.starts_with("s.csv:2:") && e.contains("'abc' (field 3, Hs 1, Tp 9)"),
            "{e}"
        );
        let e = message("# cells: count\nhs_m\\tp_s,8,9\n1,5,-1\n");
        assert!(
            e.starts_with("s.csv:3:") && e.contains("field 3") && e.contains(">= 0"),
            "{e}"
        );
        let e = message("hs_m\\tp_s,8,9\n1,0.5\n");
        assert!(
            e.starts_with("s.csv:2:") && e.contains("expected 3 fields"),
            "{e}"
        );
        let e = message("hs_m\\tp_s,8,9\n-1,0.5,0.5\n");
        assert!(e.contains("field 1: Hs -1 m"), "{e}");
        // Unknown cell kind, and a declaration contradicting the header.
        let e = message("# cells: parts\nhs_m\\tp_s,8\n1,1\n");
        assert!(
            e.starts_with("s.csv:1:") && e.contains("probability, percent or count"),
            "{e}"
        );
        let e = message("# cells: count\nhs_m,tp_s,probability\n1,8,1\n");
        assert!(e.contains("contradicts"), "{e}");
        // Probability matrix that does not sum to 1 but has whole numbers
        // only would be counts; with fractions and a declaration it is a
        // ProbabilitySum error.
        let e = parse("# cells: probability\nhs_m\\tp_s,8\n1,0.5\n").unwrap_err();
        assert!(matches!(e, Error::ProbabilitySum { .. }), "{e}");
        // No cells at all.
        let e = message("hs_m\\tp_s,8\n1,0\n");
        assert!(e.contains("no cells"), "{e}");
        let e = message("# only comments\n");
        assert!(e.contains("no header line"), "{e}");
    }

    #[test]
    fn scatter_example_file_matches_the_table() {
        let text = include_str!("../../data/scatter_example_north_atlantic.csv");
        let d = ScatterDiagram::from_csv_str(text, "scatter_example_north_atlantic.csv").unwrap();
        let t = ScatterDiagram::from_table(Area::NorthAtlantic.table().unwrap()).unwrap();
        assert_eq!(d.cells().len(), t.cells().len());
        for (a, b) in d.cells().iter().zip(t.cells()) {
            assert_relative_eq!(a.hs_m, b.hs_m);
            assert_relative_eq!(a.tp_s, b.tp_s);
            assert_relative_eq!(a.probability, b.probability, epsilon = 1e-6);
        }
        let sum: f64 = t.cells().iter().map(|c| c.probability).sum();
        assert_relative_eq!(sum, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn scatter_reads_files_and_refuses_bad_cells() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad_sum.csv");
        std::fs::write(&p, "# test\ntp_s,hs_m,probability\n8,1.0,0.5\n10,2.0,0.4\n").unwrap();
        let e = ScatterDiagram::from_csv_file(&p).unwrap_err().to_string();
        assert!(e.contains("bad_sum.csv") && e.contains("0.9"), "{e}");
        let p = dir.path().join("ok.csv");
        std::fs::write(&p, "hs_m tp_s probability\n1.0 8 0.5\n2.0 10 0.5004\n").unwrap();
        let d = ScatterDiagram::from_csv_file(&p).unwrap();
        assert_eq!(d.cells().len(), 2);
        assert_relative_eq!(d.cells()[1].tp_s, 10.0);
        assert!(ScatterDiagram::from_csv_file(dir.path().join("missing.csv")).is_err());

        let line_of = |text: &str| {
            ScatterDiagram::from_csv_str(text, "s.csv")
                .unwrap_err()
                .to_string()
        };
        let e = line_of("hs_m,tp_s,probability\n1,8,0.5\n2,9,-0.1\n3,10,0.6\n");
        assert!(
            e.starts_with("s.csv:3:") && e.contains("probability"),
            "{e}"
        );
        let e = line_of("hs_m,tp_s,probability\n1,8,NaN\n2,9,1.0\n");
        assert!(e.starts_with("s.csv:2:"), "{e}");
        let e = line_of("hs_m,tp_s,probability\n-1,8,1.0\n");
        assert!(e.starts_with("s.csv:2:") && e.contains("hs_m"), "{e}");
        let e = line_of("hs_m,tp_s,probability\n1,0,1.0\n");
        assert!(e.contains("tp_s"), "{e}");
        let e = line_of("hs_m,tp_s,probability\n1,8,0.5\n1,8,0.5\n");
        assert!(e.starts_with("s.csv:3:") && e.contains("line 2"), "{e}");
        let e = line_of("hs,tp,p\n1,8,1\n");
        assert!(e.contains("header"), "{e}");
        let e = line_of("hs_m,tp_s,probability\n1,8\n");
        assert!(e.starts_with("s.csv:2:"), "{e}");
    }
}
