//! The error type of the `reports` crate.

use std::path::PathBuf;

/// Everything that can go wrong in `reports`.
///
/// Row indices in the variants are 0-based data-row indices (the header is not
/// counted); CSV line numbers are 1-based and count the header line.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Any invalid input, described.
    #[error("{0}")]
    Invalid(String),

    /// A file-system operation failed.
    #[error("{action} `{path}`: {source}")]
    Io {
        /// What was being done ("create", "write", "rename to", ...).
        action: &'static str,
        /// The file or folder concerned.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// Polars failed to build, write or read a table.
    #[error("{context}: {source}")]
    Polars {
        /// What was being done, with the file when there is one.
        context: String,
        /// The polars error.
        #[source]
        source: polars::error::PolarsError,
    },

    /// A column name is empty, repeated or holds a character that CSV would
    /// need to quote.
    #[error("column name {name:?}: {reason}")]
    BadColumnName {
        /// The offending name.
        name: String,
        /// Why it is refused.
        reason: &'static str,
    },

    /// Two columns of one table have different lengths.
    #[error(
        "column `{column}` has {found} rows, expected {expected} (the length of the first column)"
    )]
    RowCount {
        /// The column whose length differs.
        column: String,
        /// The number of rows of the first column.
        expected: usize,
        /// The number of rows of this column.
        found: usize,
    },

    /// A NaN or an infinity was given for a `f64` column; outputs never hold
    /// them. Missing values go in a nullable column as `None` (null).
    #[error(
        "column `{column}`, row {row} (0-based): {value} is not a finite number; \
         declare the column nullable and give None (null) for a missing value"
    )]
    NonFinite {
        /// The column.
        column: String,
        /// The 0-based data row.
        row: usize,
        /// The offending value (NaN or +-inf).
        value: f64,
    },

    /// A NaN or an infinity in a row of numbers streamed to a CSV file
    /// ([`crate::CsvStream::row`]), located by the value of the row's first
    /// column (the time of a time series).
    #[error(
        "{path}, row {row} (0-based), column `{column}` at {key_column} = {key}: \
         {value} is not a finite number"
    )]
    NonFiniteInRow {
        /// The file being written (its final path).
        path: PathBuf,
        /// The 0-based data row.
        row: u64,
        /// The column holding the value.
        column: String,
        /// The name of the first column.
        key_column: String,
        /// The row's value in the first column.
        key: f64,
        /// The offending value (NaN or +-inf).
        value: f64,
    },

    /// A null was given for a column that is not nullable.
    #[error("column `{column}`, row {row} (0-based): null in a column not declared nullable")]
    NullInRequired {
        /// The column.
        column: String,
        /// The 0-based data row.
        row: usize,
    },

    /// A value of the wrong type was given for a column.
    #[error("column `{column}`, row {row} (0-based): expected {expected}, found {found}")]
    TypeMismatch {
        /// The column.
        column: String,
        /// The 0-based data row.
        row: usize,
        /// The column's type.
        expected: &'static str,
        /// The type of the value given.
        found: &'static str,
    },

    /// A row with the wrong number of values.
    #[error("row {row} (0-based) has {found} values, the table has {expected} columns")]
    RowWidth {
        /// The 0-based data row.
        row: usize,
        /// The number of columns.
        expected: usize,
        /// The number of values given.
        found: usize,
    },

    /// A CSV file whose header does not name the expected columns.
    #[error("{path}, line 1: header names columns {found:?}, expected {expected:?}")]
    CsvHeader {
        /// The file.
        path: PathBuf,
        /// The expected column names, in order.
        expected: Vec<String>,
        /// The names found.
        found: Vec<String>,
    },

    /// A CSV or Parquet file whose content does not fit the expected schema.
    #[error("{path}: {reason}")]
    FileContent {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line, row and column where known.
        reason: String,
    },

    /// A plot specification that cannot be drawn.
    #[error("plot `{plot}`, field `{field}`: {reason}")]
    BadPlot {
        /// The plot's title.
        plot: String,
        /// The offending field.
        field: &'static str,
        /// What is wrong and what was expected.
        reason: String,
    },

    /// The drawing backend failed.
    #[error("drawing `{plot}`: {reason}")]
    Drawing {
        /// The plot's title.
        plot: String,
        /// The backend's message.
        reason: String,
    },

    /// A figure given to the report that is not a self-contained image.
    #[error("figure `{caption}`: {reason}")]
    BadFigure {
        /// The figure's caption.
        caption: String,
        /// What is wrong.
        reason: String,
    },
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
