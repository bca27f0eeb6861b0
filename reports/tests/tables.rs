//! Tables on disk: CSV and Parquet round trips read back with polars, the
//! streaming appender, the chunked CSV-to-Parquet conversion, and atomic
//! writes that leave nothing behind on failure.

use std::path::Path;

use polars::prelude::{CsvReadOptions, DataType, ParquetReader, SerReader};
use reports::{
    CSV_CHUNK_ROWS, Column, ColumnKind, ColumnSpec, CsvAppender, Error, Table, TableSchema, Value,
    csv_to_parquet,
};

/// A table with every column kind, nulls, awkward strings and floats whose
/// shortest decimal form is long or uses an exponent.
fn awkward() -> Table {
    Table::new(vec![
        Column::u64("case_id", vec![0, 1, 2, 3, 4]),
        Column::str(
            "station",
            vec!["bridge", "flight deck, aft", "say \"hi\"", "", "two\nlines"],
        ),
        Column::f64(
            "heading_deg",
            vec![0.0, 15.0, 179.99999999999997, 345.0, -0.0],
        ),
        Column::f64_nullable(
            "mii_per_min",
            vec![
                Some(0.1 + 0.2),
                None,
                Some(1e-300),
                Some(6.02214076e23),
                Some(-2.5e-8),
            ],
        ),
        Column::i64("offset", vec![i64::MIN, -1, 0, 1, i64::MAX]),
        Column::u64_nullable("seed", vec![Some(u64::MAX), None, Some(7), Some(0), None]),
        Column::bool("converged", vec![true, false, true, true, false]),
        Column::bool_nullable(
            "pass",
            vec![None, Some(true), Some(false), None, Some(true)],
        ),
        Column::str_nullable(
            "reason",
            vec![None, Some("NaN at stage `indices`"), None, Some(""), None],
        ),
    ])
    .unwrap()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn csv_round_trip_through_polars_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cases.csv");
    let table = awkward();
    table.write_csv(&path).unwrap();
    // Polars reads it back with the table's types ...
    let df = CsvReadOptions::default()
        .with_has_header(true)
        .with_schema(Some(std::sync::Arc::new(table.schema().to_polars())))
        .try_into_reader_with_file_path(Some(path.clone()))
        .unwrap()
        .finish()
        .unwrap();
    assert_eq!(df.height(), 5);
    let mii = df.column("mii_per_min").unwrap().f64().unwrap();
    let got: Vec<Option<u64>> = mii.iter().map(|v| v.map(f64::to_bits)).collect();
    let want: Vec<Option<u64>> = table
        .column("mii_per_min")
        .unwrap()
        .as_f64()
        .unwrap()
        .iter()
        .map(|v| v.map(f64::to_bits))
        .collect();
    assert_eq!(got, want, "floats must round-trip bit for bit");
    let station = df.column("station").unwrap().str().unwrap();
    assert_eq!(station.get(3), Some(""), "empty string is not null");
    assert_eq!(station.get(4), Some("two\nlines"));
    // ... and the crate's reader gives back the identical table.
    let back = Table::read_csv(&path, &table.schema()).unwrap();
    assert_eq!(back, table);
    assert_eq!(entries(dir.path()), vec!["cases.csv".to_string()]);
}

#[test]
fn parquet_round_trip_through_polars_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cases.parquet");
    let table = awkward();
    table.write_parquet(&path).unwrap();
    let df = ParquetReader::new(std::fs::File::open(&path).unwrap())
        .finish()
        .unwrap();
    assert_eq!(df.height(), 5);
    assert_eq!(df.column("seed").unwrap().dtype(), &DataType::UInt64);
    assert_eq!(df.column("offset").unwrap().dtype(), &DataType::Int64);
    assert_eq!(df.column("pass").unwrap().dtype(), &DataType::Boolean);
    assert_eq!(df.column("seed").unwrap().null_count(), 2);
    let back = Table::read_parquet(&path, &table.schema()).unwrap();
    assert_eq!(back, table);
}

#[test]
fn writers_are_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let t = awkward();
    for name in ["a", "b"] {
        t.write_csv(&dir.path().join(format!("{name}.csv")))
            .unwrap();
        t.write_parquet(&dir.path().join(format!("{name}.parquet")))
            .unwrap();
    }
    let read = |n: &str| std::fs::read(dir.path().join(n)).unwrap();
    assert_eq!(read("a.csv"), read("b.csv"));
    assert_eq!(read("a.parquet"), read("b.parquet"));
}

#[test]
fn appender_writes_the_same_bytes_as_polars() {
    let dir = tempfile::tempdir().unwrap();
    let table = awkward();
    let polars_csv = dir.path().join("polars.csv");
    table.write_csv(&polars_csv).unwrap();
    let streamed = dir.path().join("streamed.csv");
    let mut app = CsvAppender::create(&streamed, table.schema()).unwrap();
    assert!(!streamed.exists(), "the target appears only on finish");
    for r in 0..table.n_rows() {
        app.append_row(&table.row(r)).unwrap();
    }
    assert_eq!(app.finish().unwrap(), 5);
    assert_eq!(
        std::fs::read_to_string(&streamed).unwrap(),
        std::fs::read_to_string(&polars_csv).unwrap()
    );
}

#[test]
fn appender_quotes_text_as_polars_does() {
    // Every character that forces quoting (comma, quote, CR, LF), alone and
    // mixed, empty text next to nulls, and text that needs no quotes even
    // though it looks special (spaces, a leading `#`, a lone apostrophe).
    let texts = [
        "",
        ",",
        "\"",
        "\r",
        "\n",
        "\r\n",
        "a\rb",
        "x,\"y\"\nz",
        " lead",
        "trail ",
        "#hash",
        "it's",
        "tab\there",
        "\u{e9}t\u{e9}",
    ];
    let n = texts.len();
    let table = Table::new(vec![
        Column::str("text", texts.to_vec()),
        Column::str_nullable(
            "maybe",
            texts
                .iter()
                .enumerate()
                .map(|(k, t)| (k % 3 != 1).then_some(*t))
                .collect(),
        ),
        Column::f64("x", (0..n).map(|k| k as f64 * 0.5).collect()),
    ])
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let polars_csv = dir.path().join("polars.csv");
    table.write_csv(&polars_csv).unwrap();
    let streamed = dir.path().join("streamed.csv");
    let mut app = CsvAppender::create(&streamed, table.schema()).unwrap();
    for r in 0..table.n_rows() {
        app.append_row(&table.row(r)).unwrap();
    }
    app.finish().unwrap();
    assert_eq!(
        std::fs::read(&streamed).unwrap(),
        std::fs::read(&polars_csv).unwrap()
    );
    // And it reads back as the same table, empty texts apart from nulls.
    assert_eq!(Table::read_csv(&streamed, &table.schema()).unwrap(), table);
}

#[test]
fn appender_refuses_bad_rows_and_stays_usable() {
    let dir = tempfile::tempdir().unwrap();
    let schema = TableSchema::new(vec![
        ColumnSpec::new("case_id", ColumnKind::U64),
        ColumnSpec::nullable("mii_per_min", ColumnKind::F64),
    ])
    .unwrap();
    let path = dir.path().join("cases.csv");
    let mut app = CsvAppender::create(&path, schema.clone()).unwrap();
    app.append_row(&[Value::U64(0), Value::F64(1.5)]).unwrap();
    let err = app
        .append_row(&[Value::U64(1), Value::F64(f64::NAN)])
        .unwrap_err();
    assert!(
        matches!(&err, Error::NonFinite { column, row: 1, .. } if column == "mii_per_min"),
        "{err:?}"
    );
    let err = app.append_row(&[Value::Null, Value::Null]).unwrap_err();
    assert!(matches!(&err, Error::NullInRequired { column, .. } if column == "case_id"));
    app.append_row(&[Value::U64(1), Value::Null]).unwrap();
    app.finish().unwrap();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        "case_id,mii_per_min\n0,1.5\n1,\n"
    );
}

#[test]
fn dropped_appender_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cases.csv");
    {
        let mut app = CsvAppender::create(&path, awkward().schema()).unwrap();
        app.append_row(&awkward().row(0)).unwrap();
        // An aborted sweep: dropped without finish.
    }
    assert!(entries(dir.path()).is_empty());
}

/// A streaming schema like the sweep's cases table.
fn cases_schema() -> TableSchema {
    TableSchema::new(vec![
        ColumnSpec::new("case_id", ColumnKind::U64),
        ColumnSpec::new("station", ColumnKind::Str),
        ColumnSpec::new("heading_deg", ColumnKind::F64),
        ColumnSpec::nullable("mii_per_min", ColumnKind::F64),
        ColumnSpec::nullable("error", ColumnKind::Str),
    ])
    .unwrap()
}

#[test]
fn csv_to_parquet_converts_in_chunks_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("cases.csv");
    let parquet = dir.path().join("cases.parquet");
    let n = CSV_CHUNK_ROWS * 2 + 123; // three chunks, the last one short
    let mut app = CsvAppender::create(&csv, cases_schema()).unwrap();
    let stations = ["bridge", "hangar, port", "deck \"A\"", "multi\nline"];
    for i in 0..n {
        let mii = if i % 7 == 3 {
            Value::Null
        } else {
            Value::F64((i as f64).sqrt() * 0.1)
        };
        let error = if i % 7 == 3 {
            Value::Str("diverged")
        } else {
            Value::Null
        };
        app.append_row(&[
            Value::U64(i as u64),
            Value::Str(stations[i % 4]),
            Value::F64(15.0 * (i % 24) as f64),
            mii,
            error,
        ])
        .unwrap();
    }
    app.finish().unwrap();
    assert_eq!(
        csv_to_parquet(&csv, &parquet, &cases_schema()).unwrap(),
        n as u64
    );
    let from_parquet = Table::read_parquet(&parquet, &cases_schema()).unwrap();
    let from_csv = Table::read_csv(&csv, &cases_schema()).unwrap();
    assert_eq!(from_parquet.n_rows(), n);
    assert_eq!(from_parquet, from_csv);
    assert_eq!(
        from_parquet.row(n - 1)[1],
        Value::Str(stations[(n - 1) % 4])
    );
    assert_eq!(
        entries(dir.path()),
        vec!["cases.csv".to_string(), "cases.parquet".to_string()]
    );
}

#[test]
fn csv_to_parquet_of_an_empty_table_keeps_the_schema() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("cases.csv");
    let parquet = dir.path().join("cases.parquet");
    CsvAppender::create(&csv, cases_schema())
        .unwrap()
        .finish()
        .unwrap();
    assert_eq!(csv_to_parquet(&csv, &parquet, &cases_schema()).unwrap(), 0);
    let back = Table::read_parquet(&parquet, &cases_schema()).unwrap();
    assert_eq!(back.n_rows(), 0);
    assert_eq!(back.schema(), cases_schema());
}

#[test]
fn csv_to_parquet_reports_bad_content_with_line_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("cases.csv");
    let parquet = dir.path().join("cases.parquet");
    std::fs::write(
        &csv,
        "case_id,station,heading_deg,mii_per_min,error\n\
         0,bridge,0.0,1.0,\n\
         1,bridge,15.0,NaN,\n",
    )
    .unwrap();
    let err = csv_to_parquet(&csv, &parquet, &cases_schema()).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("line 3") && msg.contains("mii_per_min"),
        "{msg}"
    );
    assert!(!parquet.exists());
    std::fs::write(
        &csv,
        "case_id,station,heading_deg,mii_per_min,error\n0,,0.0,1.0,\n",
    )
    .unwrap();
    let err = csv_to_parquet(&csv, &parquet, &cases_schema()).unwrap_err();
    assert!(err.to_string().contains("column `station`"), "{err}");
    std::fs::write(&csv, "case_id,where,heading_deg,mii_per_min,error\n").unwrap();
    let err = csv_to_parquet(&csv, &parquet, &cases_schema()).unwrap_err();
    assert!(matches!(err, Error::CsvHeader { .. }), "{err}");
    assert_eq!(entries(dir.path()), vec!["cases.csv".to_string()]);
}

#[test]
fn writers_into_a_missing_folder_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing");
    let t = awkward();
    for r in [
        t.write_csv(&missing.join("a.csv")),
        t.write_parquet(&missing.join("a.parquet")),
        CsvAppender::create(&missing.join("a.csv"), t.schema()).map(|_| ()),
    ] {
        let err = r.unwrap_err();
        assert!(matches!(err, Error::Io { .. }), "{err:?}");
        assert!(err.to_string().contains("missing"), "{err}");
    }
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn failed_rename_leaves_no_partial_file() {
    // The target name is taken by a non-empty folder, so the final rename
    // fails after the whole file was written: no temporary may remain.
    let dir = tempfile::tempdir().unwrap();
    let t = awkward();
    for name in ["a.csv", "a.parquet"] {
        let target = dir.path().join(name);
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), b"x").unwrap();
    }
    assert!(t.write_csv(&dir.path().join("a.csv")).is_err());
    assert!(t.write_parquet(&dir.path().join("a.parquet")).is_err());
    let mut app = CsvAppender::create(&dir.path().join("a.csv"), t.schema()).unwrap();
    app.append_table(&t).unwrap();
    assert!(app.finish().is_err());
    assert_eq!(
        entries(dir.path()),
        vec!["a.csv".to_string(), "a.parquet".to_string()]
    );
}

#[test]
fn read_csv_checks_the_header() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    awkward().write_csv(&path).unwrap();
    let err = Table::read_csv(&path, &cases_schema()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("line 1") && msg.contains("case_id"), "{msg}");
}

#[test]
fn single_nullable_column_keeps_its_null_rows() {
    // A null in a one-column table is an empty line in the CSV.
    let dir = tempfile::tempdir().unwrap();
    let t = Table::new(vec![Column::f64_nullable(
        "x",
        vec![Some(1.0), None, Some(2.0)],
    )])
    .unwrap();
    let csv = dir.path().join("x.csv");
    t.write_csv(&csv).unwrap();
    assert_eq!(Table::read_csv(&csv, &t.schema()).unwrap(), t);
    let parquet = dir.path().join("x.parquet");
    assert_eq!(csv_to_parquet(&csv, &parquet, &t.schema()).unwrap(), 3);
    assert_eq!(Table::read_parquet(&parquet, &t.schema()).unwrap(), t);
}
