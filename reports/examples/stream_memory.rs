//! Streams N case-like rows to a CSV with [`reports::CsvAppender`], then
//! converts it with [`reports::csv_to_parquet`]; run it under
//! `/usr/bin/time -v` for two sizes to see that peak memory does not grow
//! with N.
//!
//! `cargo run --release -p reports --example stream_memory -- OUT_DIR N [csv|parquet|both]`

use std::path::PathBuf;

use reports::{ColumnKind, ColumnSpec, CsvAppender, TableSchema, Value, csv_to_parquet};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(
        args.next()
            .ok_or("usage: stream_memory OUT_DIR N [csv|parquet|both]")?,
    );
    let n: u64 = args.next().ok_or("missing N")?.parse()?;
    let what = args.next().unwrap_or_else(|| "both".into());
    std::fs::create_dir_all(&out)?;
    let mut specs = vec![
        ColumnSpec::new("case_id", ColumnKind::U64),
        ColumnSpec::new("station", ColumnKind::Str),
        ColumnSpec::new("sea_state", ColumnKind::I64),
        ColumnSpec::new("heading_deg", ColumnKind::F64),
        ColumnSpec::new("speed_kn", ColumnKind::F64),
        ColumnSpec::new("seed", ColumnKind::U64),
        ColumnSpec::new("method", ColumnKind::Str),
    ];
    // 24 numeric result columns, like rates by mode and RMS motions.
    for k in 0..24 {
        specs.push(ColumnSpec::nullable(format!("result_{k}"), ColumnKind::F64));
    }
    specs.push(ColumnSpec::nullable("error", ColumnKind::Str));
    let schema = TableSchema::new(specs)?;
    let csv = out.join("cases.csv");
    if what != "parquet" {
        let mut app = CsvAppender::create(&csv, schema.clone())?;
        let stations = ["bridge", "flight deck", "hangar", "bow, port"];
        let mut row: Vec<Value<'_>> = Vec::with_capacity(schema.len());
        for i in 0..n {
            row.clear();
            row.push(Value::U64(i));
            row.push(Value::Str(stations[(i % 4) as usize]));
            row.push(Value::I64((i % 6 + 3) as i64));
            row.push(Value::F64((i % 24) as f64 * 15.0));
            row.push(Value::F64((i % 5) as f64 * 5.0));
            row.push(Value::U64(i.wrapping_mul(0x9E37_79B9_7F4A_7C15)));
            row.push(Value::Str("spectral"));
            for k in 0..24u64 {
                row.push(Value::F64(((i * 31 + k) as f64).sqrt() * 1e-3));
            }
            row.push(Value::Null);
            app.append_row(&row)?;
        }
        app.finish()?;
    }
    if what != "csv" {
        let rows = csv_to_parquet(&csv, &out.join("cases.parquet"), &schema)?;
        assert_eq!(rows, n);
    }
    Ok(())
}
