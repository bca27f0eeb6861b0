//! Streaming outputs: a CSV appender for per-case rows, and a chunked
//! CSV-to-Parquet conversion.
//!
//! The sweep engine appends one row per case as cases finish, so memory does
//! not grow with the number of cases; at the end it converts the CSV to
//! Parquet with [`csv_to_parquet`], which reads the CSV in chunks of
//! [`CSV_CHUNK_ROWS`] rows and writes one Parquet row group per chunk.
//!
//! The appender is a [`CsvStream`] (the crate's one CSV writer) that checks
//! each row against a schema. It formats exactly as polars' CSV writer does
//! (same float formatter, same quoting), so a file streamed row by row has
//! the same bytes as [`Table::write_csv`](crate::Table::write_csv) of the
//! same rows.
//! The order of the rows is the order of the calls: a parallel caller that
//! wants deterministic files must append in a deterministic order.

use std::fs::File;
use std::io::{BufRead, BufReader, Cursor};
use std::path::Path;
use std::sync::Arc;

use polars::prelude::{CsvReadOptions, DataFrame, SerReader};

use crate::atomic::{AtomicFile, Durability};
use crate::csv_stream::{CsvStream, FloatFormat};
use crate::error::{Error, Result};
use crate::table::{ColumnKind, Table, TableSchema, Value, check_csv_header, parquet_writer};

/// Rows per chunk in [`csv_to_parquet`] (and per Parquet row group).
pub const CSV_CHUNK_ROWS: usize = 8_192;

/// Writes CSV rows one at a time, each checked against a [`TableSchema`], to
/// a temporary file that becomes `path` on [`finish`](Self::finish): a
/// [`CsvStream`] with polars' float spelling ([`FloatFormat::Polars`]).
/// Dropped without `finish` (an aborted sweep), it leaves nothing behind.
/// Memory use is one line buffer plus a 64 KiB write buffer, whatever the
/// number of rows.
#[derive(Debug)]
pub struct CsvAppender {
    schema: TableSchema,
    csv: CsvStream,
}

impl CsvAppender {
    /// Creates the temporary file beside `path` and writes the header. The
    /// file is synced before the rename unless [`Self::durability`] says
    /// otherwise.
    pub fn create(path: &Path, schema: TableSchema) -> Result<Self> {
        let csv = CsvStream::create(path, schema.names())?.floats(FloatFormat::Polars);
        Ok(Self { schema, csv })
    }

    /// Sets whether [`Self::finish`] syncs the file before the rename
    /// ([`Durability::Staged`] inside a folder published as a whole).
    pub fn durability(mut self, durability: Durability) -> Self {
        self.csv = self.csv.durability(durability);
        self
    }

    /// The schema rows are checked against.
    pub fn schema(&self) -> &TableSchema {
        &self.schema
    }

    /// Rows appended so far.
    pub fn rows(&self) -> u64 {
        self.csv.rows()
    }

    /// Checks and appends one row. A refused row (wrong width or type, null
    /// in a required column, NaN) writes nothing; the appender stays usable.
    pub fn append_row(&mut self, values: &[Value<'_>]) -> Result<()> {
        let row = usize::try_from(self.csv.rows()).unwrap_or(usize::MAX);
        self.schema.check_row(row, values)?;
        self.csv.value_row(values)
    }

    /// Appends every row of `table`, whose schema must equal the appender's.
    pub fn append_table(&mut self, table: &Table) -> Result<()> {
        if table.schema() != self.schema {
            return Err(Error::Invalid(format!(
                "appending a table with columns {:?} to a CSV with columns {:?} (or types differ)",
                table.schema().names(),
                self.schema.names()
            )));
        }
        for r in 0..table.n_rows() {
            self.append_row(&table.row(r))?;
        }
        Ok(())
    }

    /// Flushes, syncs (unless staged) and renames the file to its final path;
    /// returns the number of data rows.
    pub fn finish(self) -> Result<u64> {
        self.csv.finish()
    }
}

/// Reads one CSV record (possibly several lines when a quoted field holds a
/// line break) into `buf`, its bytes as they are in the file; returns the
/// number of lines read (0 at the end).
///
/// This only finds where records end (an even number of quotes so far);
/// polars parses the chunk's bytes. The `csv` crate cannot do this split:
/// it skips blank lines, which in a one-column file are records (nulls), and
/// it reads `""` (an empty text) and an empty field (a null) alike, so it
/// could neither count the rows nor hand polars the text to parse.
fn read_record(reader: &mut impl BufRead, buf: &mut Vec<u8>, path: &Path) -> Result<usize> {
    let mut lines = 0;
    let mut open_quote = false;
    loop {
        let start = buf.len();
        let n = reader.read_until(b'\n', buf).map_err(|source| Error::Io {
            action: "read",
            path: path.to_path_buf(),
            source,
        })?;
        if n == 0 {
            return Ok(lines);
        }
        lines += 1;
        let quotes = buf[start..].iter().filter(|&&b| b == b'"').count();
        open_quote ^= quotes % 2 == 1;
        if !open_quote {
            if buf.last() != Some(&b'\n') {
                buf.push(b'\n');
            }
            return Ok(lines);
        }
    }
}

/// Checks a parsed chunk: no null in a required column, finite floats.
/// `first_lines[i]` is the 1-based line of the chunk's i-th record.
fn check_chunk(
    df: &DataFrame,
    schema: &TableSchema,
    row0: usize,
    first_lines: &[usize],
    path: &Path,
) -> Result<()> {
    for (spec, c) in schema.columns().iter().zip(df.columns()) {
        let bad = |i: usize, what: String| Error::FileContent {
            path: path.to_path_buf(),
            reason: format!(
                "line {}, row {} (0-based), column `{}`: {what}",
                first_lines[i],
                row0 + i,
                spec.name
            ),
        };
        if !spec.nullable && c.null_count() > 0 {
            let s = c.as_materialized_series();
            let i = (0..s.len())
                .find(|&i| s.get(i).is_ok_and(|v| v.is_null()))
                .unwrap_or(0);
            return Err(bad(
                i,
                "empty (null) in a column not declared nullable".into(),
            ));
        }
        if spec.kind == ColumnKind::F64 {
            let ca = c.f64().map_err(|source| Error::Polars {
                context: format!("{}: column `{}`", path.display(), spec.name),
                source,
            })?;
            if let Some((i, x)) = ca
                .iter()
                .enumerate()
                .find_map(|(i, x)| x.filter(|x| !x.is_finite()).map(|x| (i, x)))
            {
                return Err(bad(i, format!("{x} is not a finite number")));
            }
        }
    }
    Ok(())
}

/// Converts a CSV file (as written by [`CsvAppender`] or
/// [`Table::write_csv`](crate::Table::write_csv)) with the columns of
/// `schema` to Parquet, atomically; returns the number of rows.
///
/// The CSV is read in chunks of [`CSV_CHUNK_ROWS`] records, each parsed by
/// polars with the schema's types, checked (nulls, finite floats; errors give
/// the line, row and column) and written as one Parquet row group. Peak memory
/// is therefore bounded by one chunk, independent of the file's length: the
/// chunk's text, its parsed columns (8 bytes a number plus a validity bit) and
/// the row group being encoded, about three times the chunk's text. Measured
/// (`examples/stream_memory.rs`, 32 columns, about 500 bytes a row, peak
/// resident set of the whole process): 77 MB for 0.1 M rows, 81-85 MB for
/// 1 M rows (0.5 GB of CSV), 86 MB for 2 M rows (1 GB of CSV).
pub fn csv_to_parquet(csv_path: &Path, parquet_path: &Path, schema: &TableSchema) -> Result<u64> {
    csv_to_parquet_with_metadata(csv_path, parquet_path, schema, &[])
}

/// [`csv_to_parquet`], with `metadata` as the Parquet file's key/value
/// metadata (e.g. the columns' units and the study's hash), in the order
/// given.
pub fn csv_to_parquet_with_metadata(
    csv_path: &Path,
    parquet_path: &Path,
    schema: &TableSchema,
    metadata: &[(String, String)],
) -> Result<u64> {
    check_csv_header(csv_path, schema)?;
    let file = File::open(csv_path).map_err(|source| Error::Io {
        action: "open",
        path: csv_path.to_path_buf(),
        source,
    })?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let mut header = Vec::new();
    read_record(&mut reader, &mut header, csv_path)?;

    let pschema = Arc::new(schema.to_polars());
    let mut out = AtomicFile::create(parquet_path)?;
    let polars_err = |context: String| move |source| Error::Polars { context, source };
    let kv = (!metadata.is_empty())
        .then(|| polars::io::parquet::write::KeyValueMetadata::from_static(metadata.to_vec()));
    let mut writer = parquet_writer(out.writer())
        .with_key_value_metadata(kv)
        .batched(&pschema)
        .map_err(polars_err(format!(
            "writing Parquet `{}`",
            parquet_path.display()
        )))?;

    let mut line = 2; // 1-based line of the next record (line 1 is the header)
    let mut rows = 0usize;
    let mut chunk = Vec::new();
    let mut first_lines = Vec::with_capacity(CSV_CHUNK_ROWS);
    let mut wrote_any = false;
    loop {
        chunk.clear();
        first_lines.clear();
        let mut at_end = false;
        while first_lines.len() < CSV_CHUNK_ROWS {
            let n = read_record(&mut reader, &mut chunk, csv_path)?;
            if n == 0 {
                at_end = true;
                break;
            }
            first_lines.push(line);
            line += n;
        }
        if !first_lines.is_empty() {
            let lines = format!(
                "reading CSV `{}`, lines {}-{}",
                csv_path.display(),
                first_lines[0],
                line - 1
            );
            let mut df = CsvReadOptions::default()
                .with_has_header(false)
                .with_schema(Some(pschema.clone()))
                .into_reader_with_file_handle(Cursor::new(chunk.as_slice()))
                .finish()
                .map_err(polars_err(lines.clone()))?;
            if df.height() != first_lines.len() {
                return Err(Error::FileContent {
                    path: csv_path.to_path_buf(),
                    reason: format!(
                        "lines {}-{}: parsed {} rows from {} records",
                        first_lines[0],
                        line - 1,
                        df.height(),
                        first_lines.len()
                    ),
                });
            }
            check_chunk(&df, schema, rows, &first_lines, csv_path)?;
            // One row group per chunk (the writer needs aligned chunks).
            df.rechunk_mut();
            writer.write_batch(&df).map_err(polars_err(format!(
                "writing Parquet `{}`",
                parquet_path.display()
            )))?;
            rows += df.height();
            wrote_any = true;
        }
        if at_end {
            break;
        }
    }
    if !wrote_any {
        let empty = DataFrame::empty_with_schema(&pschema);
        writer.write_batch(&empty).map_err(polars_err(format!(
            "writing Parquet `{}`",
            parquet_path.display()
        )))?;
    }
    writer.finish().map_err(polars_err(format!(
        "finishing Parquet `{}`",
        parquet_path.display()
    )))?;
    drop(writer);
    out.commit()?;
    Ok(rows as u64)
}

/// The key/value metadata of a Parquet file, in file order (a key without
/// a value is given an empty one).
pub fn parquet_metadata(path: &Path) -> Result<Vec<(String, String)>> {
    use polars::prelude::{ParquetReader, SerReader};
    let file = File::open(path).map_err(|source| Error::Io {
        action: "open",
        path: path.to_path_buf(),
        source,
    })?;
    let mut r = ParquetReader::new(file);
    let meta = r.get_metadata().map_err(|source| Error::Polars {
        context: format!("reading Parquet metadata `{}`", path.display()),
        source,
    })?;
    Ok(meta
        .key_value_metadata()
        .iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parquet_metadata_is_written_in_order() {
        use crate::table::{ColumnKind, ColumnSpec};
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("t.csv");
        std::fs::write(&csv, "hs_m,name\n1.5,a\n").unwrap();
        let schema = TableSchema::new(vec![
            ColumnSpec::new("hs_m", ColumnKind::F64),
            ColumnSpec::new("name", ColumnKind::Str),
        ])
        .unwrap();
        let pq = dir.path().join("t.parquet");
        let meta = vec![
            ("units".to_string(), "{\"hs_m\":\"m\"}".to_string()),
            ("study_sha256".to_string(), "abc".to_string()),
        ];
        assert_eq!(
            csv_to_parquet_with_metadata(&csv, &pq, &schema, &meta).unwrap(),
            1
        );
        let got = parquet_metadata(&pq).unwrap();
        for kv in &meta {
            assert!(got.contains(kv), "{kv:?} in {got:?}");
        }
    }

    #[test]
    fn records_with_quoted_line_breaks_are_read_whole() {
        let text = b"a,\"x\ny\",1\nb,\"\"\"q\"\"\",2\nc,z,3";
        let mut r = BufReader::new(&text[..]);
        let mut buf = Vec::new();
        assert_eq!(read_record(&mut r, &mut buf, Path::new("t")).unwrap(), 2);
        assert_eq!(buf, b"a,\"x\ny\",1\n");
        buf.clear();
        assert_eq!(read_record(&mut r, &mut buf, Path::new("t")).unwrap(), 1);
        assert_eq!(buf, b"b,\"\"\"q\"\"\",2\n");
        buf.clear();
        assert_eq!(read_record(&mut r, &mut buf, Path::new("t")).unwrap(), 1);
        assert_eq!(buf, b"c,z,3\n");
        buf.clear();
        assert_eq!(read_record(&mut r, &mut buf, Path::new("t")).unwrap(), 0);
    }
}
