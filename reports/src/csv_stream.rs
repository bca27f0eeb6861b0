//! The project's streamed CSV writer: a header, then rows written one at a
//! time to a temporary file that becomes the target on
//! [`CsvStream::finish`] (module [`crate::atomic`]).
//!
//! Three kinds of rows, any mix in one file:
//!
//! - [`CsvStream::row`]: numbers (a time series, one row a time step). Every
//!   value must be finite; a NaN or infinity is refused with an error naming
//!   the file, the column and the value of the first column (the time).
//! - [`CsvStream::value_row`]: typed [`Value`]s (numbers, text, booleans,
//!   nulls), as [`crate::CsvAppender`] writes them after checking them
//!   against its schema.
//! - [`CsvStream::text_row`]: text fields, written as given (quoted when
//!   needed).
//!
//! Format: `,` between fields, `\n` after each line, a null is an empty
//! field, integers in decimal, `true`/`false`. Text is quoted by the `csv`
//! crate when it holds a comma, a quote, CR or LF (inner quotes doubled),
//! and an empty text is `""` (so that it is not read back as a null). Floats
//! are written in the shortest decimal form that reads back to the same bits,
//! in one of two spellings ([`FloatFormat`]). These are polars' rules, so a
//! file streamed with [`FloatFormat::Polars`] has the bytes
//! [`crate::Table::write_csv`] gives the same rows.
//!
//! Memory use is one line buffer and a 64 KiB write buffer, whatever the
//! number of rows. Dropped without `finish` (an aborted run), the stream
//! leaves nothing behind.

use std::io::Write as _;
use std::path::Path;

use crate::atomic::{AtomicFile, Durability};
use crate::error::{Error, Result};
use crate::table::{Value, check_name};

/// How a float is spelled. Both are the shortest decimal that parses back to
/// the same `f64`; they differ in the spelling of integers and of very large
/// or small magnitudes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FloatFormat {
    /// Rust's `Display` (`format!("{x}")`): never an exponent, no decimal
    /// point for an integer: `1`, `0.1`, `-0`, `0.0000001`, `1e21` as 22
    /// digits. What `mii run` writes (`timeseries.csv`, `events.csv`).
    #[default]
    Plain,
    /// polars' CSV writer (the `zmij` crate): always a decimal point or an
    /// exponent: `1.0`, `0.1`, `-0.0`, `1e-7`, `1e21`. What the tables of a
    /// sweep use (`cases.csv`), byte for byte as [`crate::Table::write_csv`].
    Polars,
}

impl FloatFormat {
    /// Appends the spelling of `x` (finite) to `out`.
    fn push(self, out: &mut Vec<u8>, x: f64) {
        match self {
            FloatFormat::Plain => {
                // Writing to a Vec cannot fail.
                let _ = write!(out, "{x}");
            }
            FloatFormat::Polars => {
                out.extend_from_slice(zmij::Buffer::new().format(x).as_bytes());
            }
        }
    }
}

/// Quotes text fields: the `csv` crate's writer, one single-field record at
/// a time into a scratch buffer (the csv writer's own `Vec`, read back
/// through `get_ref`). A single-field record is quoted exactly when
/// a field of a longer record needs it (comma, quote, CR or LF, with the CRLF
/// terminator that makes CR special too), and also when it is empty, which is
/// the rule for an empty text. The record's line end is then dropped.
#[derive(Debug)]
struct Quoter {
    csv: csv::Writer<Vec<u8>>,
}

impl Quoter {
    /// The scratch buffer is replaced once it holds this many bytes.
    const SCRATCH_BYTES: usize = 1 << 16;

    fn new() -> Self {
        let csv = csv::WriterBuilder::new()
            .quote_style(csv::QuoteStyle::Necessary)
            .terminator(csv::Terminator::CRLF)
            .has_headers(false)
            .from_writer(Vec::with_capacity(Self::SCRATCH_BYTES));
        Self { csv }
    }

    /// Appends `text` as one CSV field to `out`.
    fn push(&mut self, out: &mut Vec<u8>, text: &str) -> std::io::Result<()> {
        let start = self.csv.get_ref().len();
        self.csv.write_record([text])?;
        self.csv.flush()?;
        let written = &self.csv.get_ref()[start..];
        out.extend_from_slice(written.strip_suffix(b"\r\n").unwrap_or(written));
        if start + written.len() > Self::SCRATCH_BYTES {
            *self = Self::new();
        }
        Ok(())
    }
}

/// Puts `fields` as one line (without its end) in `line`.
fn push_text_fields<S: AsRef<str>>(
    quoter: &mut Quoter,
    line: &mut Vec<u8>,
    fields: &[S],
) -> std::io::Result<()> {
    line.clear();
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            line.push(b',');
        }
        quoter.push(line, f.as_ref())?;
    }
    Ok(())
}

/// A CSV file written row by row with a fixed header (see the module
/// documentation for the format and the kinds of rows).
#[derive(Debug)]
pub struct CsvStream {
    file: AtomicFile,
    columns: Vec<String>,
    floats: FloatFormat,
    durability: Durability,
    quoter: Quoter,
    line: Vec<u8>,
    rows: u64,
}

impl CsvStream {
    /// Creates the temporary file beside `path` and writes the header.
    /// Column names must be non-empty, unique, without surrounding spaces and
    /// without comma, quote, CR or LF (a header never needs quoting). Floats
    /// are [`FloatFormat::Plain`] and [`Self::finish`] syncs the file
    /// ([`Durability::Synced`]) unless changed with [`Self::floats`] and
    /// [`Self::durability`].
    pub fn create<I, S>(path: &Path, columns: I) -> Result<Self>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let columns: Vec<String> = columns.into_iter().map(Into::into).collect();
        for (i, c) in columns.iter().enumerate() {
            check_name(c)?;
            if columns[..i].contains(c) {
                return Err(Error::BadColumnName {
                    name: c.clone(),
                    reason: "appears twice",
                });
            }
        }
        let mut stream = Self {
            file: AtomicFile::create(path)?,
            columns,
            floats: FloatFormat::default(),
            durability: Durability::Synced,
            quoter: Quoter::new(),
            line: Vec::with_capacity(256),
            rows: 0,
        };
        let res = push_text_fields(&mut stream.quoter, &mut stream.line, &stream.columns);
        res.map_err(|e| stream.file.write_error(e))?;
        stream.write_line()?;
        Ok(stream)
    }

    /// Sets how floats are spelled (for the rows written from now on).
    pub fn floats(mut self, format: FloatFormat) -> Self {
        self.floats = format;
        self
    }

    /// Sets whether [`Self::finish`] syncs the file before the rename
    /// ([`Durability::Staged`] inside a folder published as a whole).
    pub fn durability(mut self, durability: Durability) -> Self {
        self.durability = durability;
        self
    }

    /// The header's column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The final path of the file.
    pub fn path(&self) -> &Path {
        self.file.target()
    }

    /// Data rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The 0-based index of the next row, for messages.
    fn row_index(&self) -> usize {
        usize::try_from(self.rows).unwrap_or(usize::MAX)
    }

    fn check_width(&self, found: usize) -> Result<()> {
        if found == self.columns.len() {
            Ok(())
        } else {
            Err(Error::RowWidth {
                row: self.row_index(),
                expected: self.columns.len(),
                found,
            })
        }
    }

    /// Appends one row of numbers, one per column. A NaN or infinity is
    /// refused ([`Error::NonFiniteInRow`], naming the column and the value
    /// of the first column) and nothing is written; the stream stays usable.
    pub fn row(&mut self, values: &[f64]) -> Result<()> {
        self.check_width(values.len())?;
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteInRow {
                path: self.path().to_path_buf(),
                row: self.rows,
                column: self.columns[i].clone(),
                key_column: self.columns[0].clone(),
                key: values[0],
                value: values[i],
            });
        }
        self.line.clear();
        for (i, &v) in values.iter().enumerate() {
            if i > 0 {
                self.line.push(b',');
            }
            self.floats.push(&mut self.line, v);
        }
        self.write_row()
    }

    /// Appends one row of typed values, one per column (see the module
    /// documentation for their spelling). A NaN or infinity is refused
    /// ([`Error::NonFinite`]) and nothing is written. Types and nulls are not
    /// checked against anything: [`crate::CsvAppender`] does that.
    pub fn value_row(&mut self, values: &[Value<'_>]) -> Result<()> {
        self.check_width(values.len())?;
        if let Some((i, x)) = values.iter().enumerate().find_map(|(i, v)| match v {
            Value::F64(x) if !x.is_finite() => Some((i, *x)),
            _ => None,
        }) {
            return Err(Error::NonFinite {
                column: self.columns[i].clone(),
                row: self.row_index(),
                value: x,
            });
        }
        self.line.clear();
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                self.line.push(b',');
            }
            match v {
                Value::Null => {}
                Value::F64(x) => self.floats.push(&mut self.line, *x),
                Value::I64(x) => {
                    let _ = write!(self.line, "{x}");
                }
                Value::U64(x) => {
                    let _ = write!(self.line, "{x}");
                }
                Value::Bool(x) => self
                    .line
                    .extend_from_slice(if *x { b"true" } else { b"false" }),
                Value::Str(s) => {
                    let res = self.quoter.push(&mut self.line, s);
                    res.map_err(|e| self.file.write_error(e))?;
                }
            }
        }
        self.write_row()
    }

    /// Appends one row of text fields, one per column, each written as given
    /// (quoted when it holds a comma, quote, CR or LF; `""` when empty).
    pub fn text_row<S: AsRef<str>>(&mut self, fields: &[S]) -> Result<()> {
        self.check_width(fields.len())?;
        let res = push_text_fields(&mut self.quoter, &mut self.line, fields);
        res.map_err(|e| self.file.write_error(e))?;
        self.write_row()
    }

    /// Ends the line in the buffer and writes it.
    fn write_line(&mut self) -> Result<()> {
        self.line.push(b'\n');
        let res = self.file.writer().write_all(&self.line);
        res.map_err(|e| self.file.write_error(e))
    }

    /// [`Self::write_line`] for a data row.
    fn write_row(&mut self) -> Result<()> {
        self.write_line()?;
        self.rows += 1;
        Ok(())
    }

    /// Flushes, syncs (unless staged) and renames the file to its final
    /// path; returns the number of data rows.
    pub fn finish(self) -> Result<u64> {
        let rows = self.rows;
        self.file.commit_with(self.durability)?;
        Ok(rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(path: &Path) -> String {
        std::fs::read_to_string(path).unwrap()
    }

    #[test]
    fn plain_floats_are_rust_display() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.csv");
        let mut csv = CsvStream::create(&path, ["t", "x_m", "y_m"]).unwrap();
        let rows = [
            [0.0, 1.0, 0.1],
            [0.1 + 0.2, -0.0, 1e-7],
            [1e21, -2.5e-8, 179.99999999999997],
        ];
        for r in &rows {
            csv.row(r).unwrap();
        }
        assert!(!path.exists(), "the target appears only on finish");
        assert_eq!(csv.finish().unwrap(), 3);
        let mut want = String::from("t,x_m,y_m\n");
        for r in &rows {
            want += &format!("{},{},{}\n", r[0], r[1], r[2]);
        }
        assert_eq!(read(&path), want);
        assert!(want.contains("\n0,1,0.1\n") && want.contains(",0.0000001\n"));
    }

    #[test]
    fn polars_floats_are_zmij() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let mut csv = CsvStream::create(&path, ["a", "b", "c", "d"])
            .unwrap()
            .floats(FloatFormat::Polars);
        csv.row(&[1.0, -0.0, 1e-7, 0.1]).unwrap();
        csv.finish().unwrap();
        assert_eq!(read(&path), "a,b,c,d\n1.0,-0.0,1e-7,0.1\n");
    }

    #[test]
    fn both_spellings_read_back_to_the_same_bits() {
        let xs = [
            0.1 + 0.2,
            1e-300,
            6.02214076e23,
            -2.5e-8,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            123456.789,
        ];
        for f in [FloatFormat::Plain, FloatFormat::Polars] {
            for x in xs {
                let mut out = Vec::new();
                f.push(&mut out, x);
                let text = String::from_utf8(out).unwrap();
                let back: f64 = text.parse().unwrap();
                assert_eq!(back.to_bits(), x.to_bits(), "{f:?}: {text}");
            }
        }
    }

    #[test]
    fn a_nan_names_the_column_and_the_time_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.csv");
        let mut csv = CsvStream::create(&path, ["t", "x_m", "mii"]).unwrap();
        csv.row(&[0.0, 1.0, 2.0]).unwrap();
        let err = csv.row(&[12.5, 1.0, f64::NAN]).unwrap_err();
        match &err {
            Error::NonFiniteInRow {
                row,
                column,
                key_column,
                key,
                ..
            } => {
                assert_eq!(
                    (*row, column.as_str(), key_column.as_str()),
                    (1, "mii", "t")
                );
                assert_eq!(key.to_bits(), 12.5f64.to_bits());
            }
            other => panic!("unexpected {other:?}"),
        }
        let msg = err.to_string();
        assert!(
            msg.contains("timeseries.csv") && msg.contains("`mii`") && msg.contains("t = 12.5"),
            "{msg}"
        );
        let err = csv.row(&[f64::INFINITY, 1.0, 2.0]).unwrap_err();
        assert!(err.to_string().contains("column `t` at t = inf"), "{err}");
        // Refused rows leave the stream usable and write nothing.
        csv.row(&[0.5, 3.0, 4.0]).unwrap();
        assert_eq!(csv.finish().unwrap(), 2);
        assert_eq!(read(&path), "t,x_m,mii\n0,1,2\n0.5,3,4\n");
    }

    #[test]
    fn text_is_quoted_as_polars_quotes_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("events.csv");
        let fields = [
            "plain",
            "a,b",
            "say \"hi\"",
            "",
            "two\nlines",
            "cr\rhere",
            " spaced ",
        ];
        let names: Vec<String> = (0..fields.len()).map(|k| format!("c{k}")).collect();
        let mut csv = CsvStream::create(&path, names).unwrap();
        csv.text_row(&fields).unwrap();
        csv.finish().unwrap();
        assert_eq!(
            read(&path),
            "c0,c1,c2,c3,c4,c5,c6\n\
             plain,\"a,b\",\"say \"\"hi\"\"\",\"\",\"two\nlines\",\"cr\rhere\", spaced \n"
        );
        // An independent reader gives the fields back.
        let mut r = csv::Reader::from_path(&path).unwrap();
        let rec = r.records().next().unwrap().unwrap();
        assert_eq!(rec.iter().collect::<Vec<_>>(), fields);
    }

    #[test]
    fn typed_values_are_spelled_by_kind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("v.csv");
        let mut csv = CsvStream::create(&path, ["f", "i", "u", "b", "s", "n"])
            .unwrap()
            .floats(FloatFormat::Polars);
        let row = [
            Value::F64(2.0),
            Value::I64(i64::MIN),
            Value::U64(u64::MAX),
            Value::Bool(false),
            Value::Str(""),
            Value::Null,
        ];
        csv.value_row(&row).unwrap();
        let mut nan = row;
        nan[0] = Value::F64(f64::NEG_INFINITY);
        let err = csv.value_row(&nan).unwrap_err();
        assert!(
            matches!(&err, Error::NonFinite { column, row: 1, .. } if column == "f"),
            "{err:?}"
        );
        csv.finish().unwrap();
        assert_eq!(
            read(&path),
            "f,i,u,b,s,n\n2.0,-9223372036854775808,18446744073709551615,false,\"\",\n"
        );
    }

    #[test]
    fn rows_of_the_wrong_width_and_bad_headers_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("w.csv");
        let mut csv = CsvStream::create(&path, ["t", "x"]).unwrap();
        let err = csv.row(&[1.0]).unwrap_err();
        assert!(
            matches!(
                err,
                Error::RowWidth {
                    row: 0,
                    expected: 2,
                    found: 1
                }
            ),
            "{err:?}"
        );
        assert!(csv.text_row(&["a", "b", "c"]).is_err());
        assert!(csv.value_row(&[Value::Null]).is_err());
        assert_eq!(csv.rows(), 0);
        drop(csv);
        for bad in [
            vec!["t", "t"],
            vec!["t", "a,b"],
            vec!["", "x"],
            vec!["t ", "x"],
        ] {
            let err = CsvStream::create(&path, bad.clone()).unwrap_err();
            assert!(
                matches!(err, Error::BadColumnName { .. }),
                "{bad:?}: {err:?}"
            );
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn a_dropped_stream_leaves_nothing_and_a_staged_one_lands() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.csv");
        {
            let mut csv = CsvStream::create(&path, ["t"]).unwrap();
            csv.row(&[1.0]).unwrap();
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let mut csv = CsvStream::create(&path, ["t"])
            .unwrap()
            .durability(Durability::Staged);
        assert_eq!(csv.path(), path);
        assert_eq!(csv.columns(), ["t"]);
        csv.row(&[1.0]).unwrap();
        csv.finish().unwrap();
        assert_eq!(read(&path), "t\n1\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
