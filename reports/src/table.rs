//! A small column-oriented table that the engine fills, and its CSV and
//! Parquet files.
//!
//! A [`Table`] holds named, typed [`Column`]s of equal length. Its invariants
//! are checked once in [`Table::new`] (or row by row in [`TableBuilder`]):
//! unique CSV-safe column names, equal row counts, no null in a column not
//! declared nullable, and no NaN or infinity in any `f64` column. A missing
//! number is a null in a nullable column, so no output ever holds NaN.
//!
//! Files go through polars ([`Table::to_dataframe`]): CSV with polars' own
//! formatting (shortest round-trip floats, empty field for null, `""` for an
//! empty string), Parquet with zstd compression. Every writer is atomic
//! ([`crate::atomic`]).

use std::fmt;
use std::fs::File;
use std::path::Path;

use polars::prelude::{
    CsvReadOptions, CsvWriter, DataFrame, DataType, Field, ParquetCompression, ParquetReader,
    ParquetWriter, PlSmallStr, Schema, SerReader, SerWriter,
};

use crate::atomic::AtomicFile;
use crate::error::{Error, Result};

/// The type of a column's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ColumnKind {
    /// 64-bit float; never NaN or infinite.
    F64,
    /// Signed 64-bit integer.
    I64,
    /// Unsigned 64-bit integer (counts, ids, seeds).
    U64,
    /// UTF-8 text.
    Str,
    /// Boolean (`true`/`false` in CSV).
    Bool,
}

impl ColumnKind {
    /// A short name used in messages (`"f64"`, `"i64"`, `"u64"`, `"str"`, `"bool"`).
    pub fn name(self) -> &'static str {
        match self {
            ColumnKind::F64 => "f64",
            ColumnKind::I64 => "i64",
            ColumnKind::U64 => "u64",
            ColumnKind::Str => "str",
            ColumnKind::Bool => "bool",
        }
    }

    /// The polars data type of this kind.
    pub fn dtype(self) -> DataType {
        match self {
            ColumnKind::F64 => DataType::Float64,
            ColumnKind::I64 => DataType::Int64,
            ColumnKind::U64 => DataType::UInt64,
            ColumnKind::Str => DataType::String,
            ColumnKind::Bool => DataType::Boolean,
        }
    }
}

impl fmt::Display for ColumnKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The name, type and nullability of one column.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ColumnSpec {
    /// Column name: non-empty, no comma, quote, CR or LF (so CSV headers never
    /// need quoting). Units go in the name (`speed_kn`, `hs_m`; docs/conventions.md, "Units").
    pub name: String,
    /// Type of the values.
    pub kind: ColumnKind,
    /// Whether null (a missing value) is allowed.
    pub nullable: bool,
}

impl ColumnSpec {
    /// A column that may not hold nulls.
    pub fn new(name: impl Into<String>, kind: ColumnKind) -> Self {
        Self {
            name: name.into(),
            kind,
            nullable: false,
        }
    }

    /// A column that may hold nulls.
    pub fn nullable(name: impl Into<String>, kind: ColumnKind) -> Self {
        Self {
            name: name.into(),
            kind,
            nullable: true,
        }
    }
}

/// Checks that `name` can be a CSV header field without quoting.
pub(crate) fn check_name(name: &str) -> Result<()> {
    let reason = if name.is_empty() {
        "is empty"
    } else if name.trim() != name {
        "has leading or trailing whitespace"
    } else if name.contains([',', '"', '\r', '\n']) {
        "holds a comma, quote, CR or LF"
    } else {
        return Ok(());
    };
    Err(Error::BadColumnName {
        name: name.to_string(),
        reason,
    })
}

/// The ordered list of a table's column specifications.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TableSchema {
    columns: Vec<ColumnSpec>,
}

impl TableSchema {
    /// Validates the names (non-empty, unique, CSV-safe) and builds a schema.
    pub fn new(columns: Vec<ColumnSpec>) -> Result<Self> {
        for (i, c) in columns.iter().enumerate() {
            check_name(&c.name)?;
            if columns[..i].iter().any(|p| p.name == c.name) {
                return Err(Error::BadColumnName {
                    name: c.name.clone(),
                    reason: "appears twice",
                });
            }
        }
        Ok(Self { columns })
    }

    /// The columns, in order.
    pub fn columns(&self) -> &[ColumnSpec] {
        &self.columns
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there is no column.
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// Index of the column called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// Column names in order.
    pub fn names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// The equivalent polars schema (every field nullable, as polars has it).
    pub fn to_polars(&self) -> Schema {
        self.columns
            .iter()
            .map(|c| Field::new(PlSmallStr::from_str(&c.name), c.kind.dtype()))
            .collect()
    }

    /// Checks one row of values against the schema; `row` is only used in
    /// messages.
    pub fn check_row(&self, row: usize, values: &[Value<'_>]) -> Result<()> {
        if values.len() != self.columns.len() {
            return Err(Error::RowWidth {
                row,
                expected: self.columns.len(),
                found: values.len(),
            });
        }
        for (spec, v) in self.columns.iter().zip(values) {
            check_value(spec, row, v)?;
        }
        Ok(())
    }
}

/// One cell, borrowed: what a row of [`TableBuilder::push_row`] or
/// [`crate::CsvAppender::append_row`] is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    /// A missing value (only in nullable columns).
    Null,
    /// A finite float.
    F64(f64),
    /// A signed integer.
    I64(i64),
    /// An unsigned integer.
    U64(u64),
    /// Text.
    Str(&'a str),
    /// A boolean.
    Bool(bool),
}

impl Value<'_> {
    /// A short name of the value's type, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Null => "null",
            Value::F64(_) => "f64",
            Value::I64(_) => "i64",
            Value::U64(_) => "u64",
            Value::Str(_) => "str",
            Value::Bool(_) => "bool",
        }
    }
}

impl From<f64> for Value<'_> {
    fn from(v: f64) -> Self {
        Value::F64(v)
    }
}
impl From<i64> for Value<'_> {
    fn from(v: i64) -> Self {
        Value::I64(v)
    }
}
impl From<u64> for Value<'_> {
    fn from(v: u64) -> Self {
        Value::U64(v)
    }
}
impl From<bool> for Value<'_> {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}
impl<'a> From<&'a str> for Value<'a> {
    fn from(v: &'a str) -> Self {
        Value::Str(v)
    }
}
impl<'a> From<&'a String> for Value<'a> {
    fn from(v: &'a String) -> Self {
        Value::Str(v.as_str())
    }
}
impl<'a, T: Into<Value<'a>>> From<Option<T>> for Value<'a> {
    fn from(v: Option<T>) -> Self {
        v.map_or(Value::Null, Into::into)
    }
}

/// Checks one value against its column specification.
fn check_value(spec: &ColumnSpec, row: usize, v: &Value<'_>) -> Result<()> {
    let ok = match (spec.kind, v) {
        (_, Value::Null) => {
            if spec.nullable {
                return Ok(());
            }
            return Err(Error::NullInRequired {
                column: spec.name.clone(),
                row,
            });
        }
        (ColumnKind::F64, Value::F64(x)) => {
            if !x.is_finite() {
                return Err(Error::NonFinite {
                    column: spec.name.clone(),
                    row,
                    value: *x,
                });
            }
            true
        }
        (ColumnKind::I64, Value::I64(_))
        | (ColumnKind::U64, Value::U64(_))
        | (ColumnKind::Str, Value::Str(_))
        | (ColumnKind::Bool, Value::Bool(_)) => true,
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(Error::TypeMismatch {
            column: spec.name.clone(),
            row,
            expected: spec.kind.name(),
            found: v.type_name(),
        })
    }
}

/// The values of one column (a null is `None`).
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnValues {
    /// Floats.
    F64(Vec<Option<f64>>),
    /// Signed integers.
    I64(Vec<Option<i64>>),
    /// Unsigned integers.
    U64(Vec<Option<u64>>),
    /// Text.
    Str(Vec<Option<String>>),
    /// Booleans.
    Bool(Vec<Option<bool>>),
}

impl ColumnValues {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            ColumnValues::F64(v) => v.len(),
            ColumnValues::I64(v) => v.len(),
            ColumnValues::U64(v) => v.len(),
            ColumnValues::Str(v) => v.len(),
            ColumnValues::Bool(v) => v.len(),
        }
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The kind of the values.
    pub fn kind(&self) -> ColumnKind {
        match self {
            ColumnValues::F64(_) => ColumnKind::F64,
            ColumnValues::I64(_) => ColumnKind::I64,
            ColumnValues::U64(_) => ColumnKind::U64,
            ColumnValues::Str(_) => ColumnKind::Str,
            ColumnValues::Bool(_) => ColumnKind::Bool,
        }
    }

    /// The value in row `row` (panics if out of range, like slice indexing).
    pub fn get(&self, row: usize) -> Value<'_> {
        match self {
            ColumnValues::F64(v) => v[row].into(),
            ColumnValues::I64(v) => v[row].into(),
            ColumnValues::U64(v) => v[row].into(),
            ColumnValues::Str(v) => v[row].as_deref().into(),
            ColumnValues::Bool(v) => v[row].into(),
        }
    }

    fn empty(kind: ColumnKind) -> Self {
        match kind {
            ColumnKind::F64 => ColumnValues::F64(Vec::new()),
            ColumnKind::I64 => ColumnValues::I64(Vec::new()),
            ColumnKind::U64 => ColumnValues::U64(Vec::new()),
            ColumnKind::Str => ColumnValues::Str(Vec::new()),
            ColumnKind::Bool => ColumnValues::Bool(Vec::new()),
        }
    }

    /// Appends a value already checked against this column's kind.
    fn push_checked(&mut self, v: &Value<'_>) {
        match (self, v) {
            (ColumnValues::F64(c), Value::F64(x)) => c.push(Some(*x)),
            (ColumnValues::I64(c), Value::I64(x)) => c.push(Some(*x)),
            (ColumnValues::U64(c), Value::U64(x)) => c.push(Some(*x)),
            (ColumnValues::Str(c), Value::Str(x)) => c.push(Some((*x).to_string())),
            (ColumnValues::Bool(c), Value::Bool(x)) => c.push(Some(*x)),
            (ColumnValues::F64(c), Value::Null) => c.push(None),
            (ColumnValues::I64(c), Value::Null) => c.push(None),
            (ColumnValues::U64(c), Value::Null) => c.push(None),
            (ColumnValues::Str(c), Value::Null) => c.push(None),
            (ColumnValues::Bool(c), Value::Null) => c.push(None),
            // `check_value` ran first: kinds match.
            (c, v) => unreachable!("value {v:?} pushed to a {} column", c.kind()),
        }
    }
}

/// A named, typed column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    name: String,
    nullable: bool,
    values: ColumnValues,
}

impl Column {
    /// A column from its parts; checked by [`Table::new`].
    pub fn from_values(name: impl Into<String>, nullable: bool, values: ColumnValues) -> Self {
        Self {
            name: name.into(),
            nullable,
            values,
        }
    }

    /// A non-nullable float column (NaN and infinities are refused by
    /// [`Table::new`]).
    pub fn f64(name: impl Into<String>, values: Vec<f64>) -> Self {
        Self::from_values(
            name,
            false,
            ColumnValues::F64(values.into_iter().map(Some).collect()),
        )
    }

    /// A nullable float column: `None` is a missing value.
    pub fn f64_nullable(name: impl Into<String>, values: Vec<Option<f64>>) -> Self {
        Self::from_values(name, true, ColumnValues::F64(values))
    }

    /// A non-nullable signed integer column.
    pub fn i64(name: impl Into<String>, values: Vec<i64>) -> Self {
        Self::from_values(
            name,
            false,
            ColumnValues::I64(values.into_iter().map(Some).collect()),
        )
    }

    /// A nullable signed integer column.
    pub fn i64_nullable(name: impl Into<String>, values: Vec<Option<i64>>) -> Self {
        Self::from_values(name, true, ColumnValues::I64(values))
    }

    /// A non-nullable unsigned integer column.
    pub fn u64(name: impl Into<String>, values: Vec<u64>) -> Self {
        Self::from_values(
            name,
            false,
            ColumnValues::U64(values.into_iter().map(Some).collect()),
        )
    }

    /// A nullable unsigned integer column.
    pub fn u64_nullable(name: impl Into<String>, values: Vec<Option<u64>>) -> Self {
        Self::from_values(name, true, ColumnValues::U64(values))
    }

    /// A non-nullable text column.
    pub fn str<S: Into<String>>(name: impl Into<String>, values: Vec<S>) -> Self {
        Self::from_values(
            name,
            false,
            ColumnValues::Str(values.into_iter().map(|s| Some(s.into())).collect()),
        )
    }

    /// A nullable text column.
    pub fn str_nullable<S: Into<String>>(name: impl Into<String>, values: Vec<Option<S>>) -> Self {
        Self::from_values(
            name,
            true,
            ColumnValues::Str(values.into_iter().map(|s| s.map(Into::into)).collect()),
        )
    }

    /// A non-nullable boolean column.
    pub fn bool(name: impl Into<String>, values: Vec<bool>) -> Self {
        Self::from_values(
            name,
            false,
            ColumnValues::Bool(values.into_iter().map(Some).collect()),
        )
    }

    /// A nullable boolean column.
    pub fn bool_nullable(name: impl Into<String>, values: Vec<Option<bool>>) -> Self {
        Self::from_values(name, true, ColumnValues::Bool(values))
    }

    /// The column's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Whether nulls are allowed.
    pub fn is_nullable(&self) -> bool {
        self.nullable
    }

    /// The type of the values.
    pub fn kind(&self) -> ColumnKind {
        self.values.kind()
    }

    /// The specification (name, kind, nullability).
    pub fn spec(&self) -> ColumnSpec {
        ColumnSpec {
            name: self.name.clone(),
            kind: self.kind(),
            nullable: self.nullable,
        }
    }

    /// The values.
    pub fn values(&self) -> &ColumnValues {
        &self.values
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The value in row `row` (panics if out of range, like slice indexing).
    pub fn get(&self, row: usize) -> Value<'_> {
        self.values.get(row)
    }

    /// The float values, if this is a float column.
    pub fn as_f64(&self) -> Option<&[Option<f64>]> {
        match &self.values {
            ColumnValues::F64(v) => Some(v),
            _ => None,
        }
    }

    /// The text values, if this is a text column.
    pub fn as_str(&self) -> Option<&[Option<String>]> {
        match &self.values {
            ColumnValues::Str(v) => Some(v),
            _ => None,
        }
    }

    /// Checks every value against the column's own specification.
    fn check(&self) -> Result<()> {
        let spec = self.spec();
        for row in 0..self.len() {
            check_value(&spec, row, &self.get(row))?;
        }
        Ok(())
    }

    /// The polars column (a copy of the values).
    fn to_polars(&self) -> polars::prelude::Column {
        use polars::prelude::Column as PColumn;
        let name = PlSmallStr::from_str(&self.name);
        match &self.values {
            ColumnValues::F64(v) => PColumn::new(name, v.as_slice()),
            ColumnValues::I64(v) => PColumn::new(name, v.as_slice()),
            ColumnValues::U64(v) => PColumn::new(name, v.as_slice()),
            ColumnValues::Str(v) => {
                let refs: Vec<Option<&str>> = v.iter().map(|s| s.as_deref()).collect();
                PColumn::new(name, refs.as_slice())
            }
            ColumnValues::Bool(v) => PColumn::new(name, v.as_slice()),
        }
    }
}

/// A checked table: named typed columns of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    columns: Vec<Column>,
    n_rows: usize,
}

impl Table {
    /// Checks names (unique, CSV-safe), row counts, nulls and finiteness, and
    /// builds the table. Errors name the column and the row.
    pub fn new(columns: Vec<Column>) -> Result<Self> {
        TableSchema::new(columns.iter().map(Column::spec).collect())?;
        let n_rows = columns.first().map_or(0, Column::len);
        for c in &columns {
            if c.len() != n_rows {
                return Err(Error::RowCount {
                    column: c.name.clone(),
                    expected: n_rows,
                    found: c.len(),
                });
            }
            c.check()?;
        }
        Ok(Self { columns, n_rows })
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.n_rows
    }

    /// Number of columns.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// The columns in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The schema of the table.
    pub fn schema(&self) -> TableSchema {
        TableSchema {
            columns: self.columns.iter().map(Column::spec).collect(),
        }
    }

    /// The values of row `row`, in column order (panics if out of range).
    pub fn row(&self, row: usize) -> Vec<Value<'_>> {
        self.columns.iter().map(|c| c.get(row)).collect()
    }

    /// The equivalent polars data frame (values copied).
    pub fn to_dataframe(&self) -> Result<DataFrame> {
        DataFrame::new(
            self.n_rows,
            self.columns.iter().map(Column::to_polars).collect(),
        )
        .map_err(|source| Error::Polars {
            context: "building a data frame".into(),
            source,
        })
    }

    /// Builds a table from a polars data frame, checking that it has exactly
    /// the columns of `schema`, in order, with their types, and the table
    /// invariants (nulls only where nullable, finite floats). `origin` names
    /// the data in messages (a file path, or a description).
    pub fn from_dataframe(df: &DataFrame, schema: &TableSchema, origin: &Path) -> Result<Self> {
        let content = |reason: String| Error::FileContent {
            path: origin.to_path_buf(),
            reason,
        };
        let found: Vec<String> = df.columns().iter().map(|c| c.name().to_string()).collect();
        if found != schema.names() {
            return Err(content(format!(
                "columns {found:?}, expected {:?}",
                schema.names()
            )));
        }
        let mut columns = Vec::with_capacity(schema.len());
        for (spec, pc) in schema.columns().iter().zip(df.columns()) {
            let values = column_values(spec, pc).map_err(|e| match e {
                Error::Polars { source, .. } => {
                    content(format!("column `{}`: {source}", spec.name))
                }
                other => other,
            })?;
            columns.push(Column::from_values(
                spec.name.clone(),
                spec.nullable,
                values,
            ));
        }
        Table::new(columns).map_err(|e| content(e.to_string()))
    }

    /// Writes the table as CSV (header line, `,` separator, `\n` line ends,
    /// shortest round-trip floats, empty field for null), atomically.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let mut df = self.to_dataframe()?;
        let mut file = AtomicFile::create(path)?;
        CsvWriter::new(file.writer())
            .include_header(true)
            .finish(&mut df)
            .map_err(|source| Error::Polars {
                context: format!("writing CSV `{}`", path.display()),
                source,
            })?;
        file.commit()
    }

    /// Writes the table as Parquet (zstd), atomically.
    pub fn write_parquet(&self, path: &Path) -> Result<()> {
        let mut df = self.to_dataframe()?;
        let mut file = AtomicFile::create(path)?;
        parquet_writer(file.writer())
            .finish(&mut df)
            .map_err(|source| Error::Polars {
                context: format!("writing Parquet `{}`", path.display()),
                source,
            })?;
        file.commit()
    }

    /// Reads a CSV file written by [`Table::write_csv`] or
    /// [`crate::CsvAppender`], checking its header against `schema`.
    pub fn read_csv(path: &Path, schema: &TableSchema) -> Result<Self> {
        check_csv_header(path, schema)?;
        let df = CsvReadOptions::default()
            .with_has_header(true)
            .with_schema(Some(std::sync::Arc::new(schema.to_polars())))
            .try_into_reader_with_file_path(Some(path.to_path_buf()))
            .and_then(|r| r.finish())
            .map_err(|source| Error::Polars {
                context: format!("reading CSV `{}`", path.display()),
                source,
            })?;
        Self::from_dataframe(&df, schema, path)
    }

    /// Reads a Parquet file, checking it against `schema`.
    pub fn read_parquet(path: &Path, schema: &TableSchema) -> Result<Self> {
        let file = File::open(path).map_err(|source| Error::Io {
            action: "open",
            path: path.to_path_buf(),
            source,
        })?;
        let df = ParquetReader::new(file)
            .finish()
            .map_err(|source| Error::Polars {
                context: format!("reading Parquet `{}`", path.display()),
                source,
            })?;
        Self::from_dataframe(&df, schema, path)
    }
}

/// The crate's Parquet writer settings: zstd at its default level, statistics
/// on, serial encoding (deterministic bytes).
pub(crate) fn parquet_writer<W: std::io::Write>(w: W) -> ParquetWriter<W> {
    ParquetWriter::new(w)
        .with_compression(ParquetCompression::Zstd(None))
        .set_parallel(false)
}

/// Converts one polars column to our values, checking its type.
fn column_values(spec: &ColumnSpec, c: &polars::prelude::Column) -> Result<ColumnValues> {
    let pe = |source| Error::Polars {
        context: format!("column `{}`", spec.name),
        source,
    };
    Ok(match spec.kind {
        ColumnKind::F64 => ColumnValues::F64(c.f64().map_err(pe)?.iter().collect()),
        ColumnKind::I64 => ColumnValues::I64(c.i64().map_err(pe)?.iter().collect()),
        ColumnKind::U64 => ColumnValues::U64(c.u64().map_err(pe)?.iter().collect()),
        ColumnKind::Str => ColumnValues::Str(
            c.str()
                .map_err(pe)?
                .iter()
                .map(|s| s.map(str::to_string))
                .collect(),
        ),
        ColumnKind::Bool => ColumnValues::Bool(c.bool().map_err(pe)?.iter().collect()),
    })
}

/// Reads the first record of a CSV file (with the `csv` crate) and checks
/// it is on line 1 and names the schema's columns in order.
pub(crate) fn check_csv_header(path: &Path, schema: &TableSchema) -> Result<()> {
    let file = File::open(path).map_err(|source| Error::Io {
        action: "open",
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(file);
    let mut record = csv::StringRecord::new();
    let found: Vec<String> = match reader.read_record(&mut record) {
        // The csv crate skips blank lines; a header must be the first line.
        Ok(true) if record.position().is_none_or(|p| p.line() == 1) => {
            record.iter().map(str::to_string).collect()
        }
        Ok(_) => Vec::new(),
        Err(e) => {
            return Err(Error::FileContent {
                path: path.to_path_buf(),
                reason: format!("line 1 (the header): {e}"),
            });
        }
    };
    if found != schema.names() {
        return Err(Error::CsvHeader {
            path: path.to_path_buf(),
            expected: schema.names().iter().map(|s| s.to_string()).collect(),
            found,
        });
    }
    Ok(())
}

/// Builds a [`Table`] row by row, checking each row as it comes.
#[derive(Debug, Clone)]
pub struct TableBuilder {
    schema: TableSchema,
    columns: Vec<ColumnValues>,
    n_rows: usize,
}

impl TableBuilder {
    /// An empty builder for `schema`.
    pub fn new(schema: TableSchema) -> Self {
        let columns = schema
            .columns()
            .iter()
            .map(|c| ColumnValues::empty(c.kind))
            .collect();
        Self {
            schema,
            columns,
            n_rows: 0,
        }
    }

    /// The schema rows are checked against.
    pub fn schema(&self) -> &TableSchema {
        &self.schema
    }

    /// Rows pushed so far.
    pub fn n_rows(&self) -> usize {
        self.n_rows
    }

    /// Appends one row; a refused row (wrong width, type, null, NaN) leaves
    /// the builder unchanged.
    pub fn push_row(&mut self, values: &[Value<'_>]) -> Result<()> {
        self.schema.check_row(self.n_rows, values)?;
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push_checked(v);
        }
        self.n_rows += 1;
        Ok(())
    }

    /// The finished table.
    pub fn finish(self) -> Table {
        let columns = self
            .schema
            .columns
            .into_iter()
            .zip(self.columns)
            .map(|(spec, values)| Column::from_values(spec.name, spec.nullable, values))
            .collect();
        // Every row was checked on the way in.
        Table {
            columns,
            n_rows: self.n_rows,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table::new(vec![
            Column::str("station", vec!["bridge", "flight, deck", "say \"hi\"", ""]),
            Column::f64("speed_kn", vec![0.0, 5.0, 12.5, 30.0]),
            Column::f64_nullable("hs_m", vec![Some(1.25), None, Some(-0.0), Some(1e-300)]),
            Column::u64("seed", vec![0, u64::MAX, 42, 7]),
            Column::i64_nullable("delta", vec![Some(-3), Some(i64::MIN), None, Some(9)]),
            Column::bool("pass", vec![true, false, true, false]),
            Column::str_nullable("reason", vec![None, Some("diverged"), Some("a\nb"), None]),
        ])
        .unwrap()
    }

    #[test]
    fn nan_is_refused_naming_column_and_row() {
        let err = Table::new(vec![
            Column::f64("t", vec![0.0, 1.0, 2.0]),
            Column::f64("mii_per_min", vec![0.5, f64::NAN, 1.0]),
        ])
        .unwrap_err();
        match &err {
            Error::NonFinite { column, row, .. } => {
                assert_eq!(column, "mii_per_min");
                assert_eq!(*row, 1);
            }
            other => panic!("unexpected {other:?}"),
        }
        let msg = err.to_string();
        assert!(
            msg.contains("mii_per_min") && msg.contains("row 1"),
            "{msg}"
        );
        assert!(msg.contains("nullable"), "{msg}");
    }

    #[test]
    fn nan_is_refused_even_in_a_nullable_column() {
        let err = Table::new(vec![Column::f64_nullable(
            "x",
            vec![None, Some(f64::INFINITY)],
        )])
        .unwrap_err();
        assert!(matches!(err, Error::NonFinite { row: 1, .. }), "{err:?}");
    }

    #[test]
    fn row_count_mismatch_is_refused() {
        let err = Table::new(vec![
            Column::f64("a", vec![0.0, 1.0]),
            Column::u64("b", vec![1]),
        ])
        .unwrap_err();
        assert!(
            matches!(&err, Error::RowCount { column, expected: 2, found: 1 } if column == "b"),
            "{err:?}"
        );
    }

    #[test]
    fn bad_and_duplicate_names_are_refused() {
        for name in ["", "a,b", "q\"", " x", "l\n"] {
            let err = Table::new(vec![Column::f64(name, vec![])]).unwrap_err();
            assert!(matches!(err, Error::BadColumnName { .. }), "{name:?}");
        }
        let err = Table::new(vec![Column::f64("a", vec![]), Column::u64("a", vec![])]).unwrap_err();
        assert!(matches!(
            err,
            Error::BadColumnName {
                reason: "appears twice",
                ..
            }
        ));
    }

    #[test]
    fn builder_checks_rows_and_matches_column_construction() {
        let table = sample();
        let mut b = TableBuilder::new(table.schema());
        for r in 0..table.n_rows() {
            b.push_row(&table.row(r)).unwrap();
        }
        // Refused rows leave the builder unchanged.
        let bad_type = [
            Value::Str("x"),
            Value::I64(1),
            Value::Null,
            Value::U64(1),
            Value::Null,
            Value::Bool(true),
            Value::Null,
        ];
        let err = b.push_row(&bad_type).unwrap_err();
        assert!(
            matches!(&err, Error::TypeMismatch { column, row: 4, expected: "f64", found: "i64" } if column == "speed_kn"),
            "{err:?}"
        );
        let err = b.push_row(&[Value::Null]).unwrap_err();
        assert!(matches!(
            err,
            Error::RowWidth {
                expected: 7,
                found: 1,
                ..
            }
        ));
        let mut null_required = table.row(0);
        null_required[1] = Value::Null;
        let err = b.push_row(&null_required).unwrap_err();
        assert!(matches!(&err, Error::NullInRequired { column, row: 4 } if column == "speed_kn"));
        assert_eq!(b.n_rows(), 4);
        assert_eq!(b.finish(), table);
    }

    #[test]
    fn dataframe_round_trip_is_exact() {
        let table = sample();
        let df = table.to_dataframe().unwrap();
        assert_eq!(df.height(), 4);
        let back = Table::from_dataframe(&df, &table.schema(), Path::new("memory")).unwrap();
        assert_eq!(back, table);
    }

    #[test]
    fn from_dataframe_refuses_nulls_in_required_columns() {
        let with_null = Table::new(vec![Column::f64_nullable("a", vec![Some(1.0), None])]).unwrap();
        let df = with_null.to_dataframe().unwrap();
        let schema = TableSchema::new(vec![ColumnSpec::new("a", ColumnKind::F64)]).unwrap();
        let err = Table::from_dataframe(&df, &schema, Path::new("in.parquet")).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("in.parquet") && msg.contains("row 1"), "{msg}");
    }
}
