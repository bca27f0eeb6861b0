//! The files of a run: the person's columns of `timeseries.csv`,
//! `events.csv`, and the events part of `summary.json`.

use crate::error::Result;
use crate::outdir::csv_stream;
use criteria::events::{EventLog, MiiEvent};
use criteria::indices::{Indices, Reaction};
use serde_json::json;
use std::path::Path;

/// Column names of the person part of `timeseries.csv` (docs/formats.md).
pub const PERSON_COLUMNS: [&str; 13] = [
    "Fx",
    "Fy",
    "Fz",
    "Mx",
    "My",
    "Mz",
    "slide",
    "tip_frontal",
    "tip_sagittal",
    "yaw",
    "cop_x",
    "cop_y",
    "footprint_margin",
];

/// Append the person part of a row: reaction, indices, CoP, margin (0 when
/// no footprint is given).
pub fn person_row(row: &mut Vec<f64>, r: &Reaction, ix: &Indices) {
    row.extend_from_slice(&r.to_array());
    row.extend_from_slice(&[
        ix.slide,
        ix.tip_frontal,
        ix.tip_sagittal,
        ix.yaw,
        ix.cop_x,
        ix.cop_y,
        ix.footprint_margin.unwrap_or(0.0),
    ]);
}

/// Write `events.csv`: one row per MII.
pub fn write_events(path: &Path, events: &[MiiEvent]) -> Result<()> {
    let mut csv = csv_stream(
        path,
        ["start", "end", "mode", "peak"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
    )?;
    for e in events {
        csv.text_row(&[
            format!("{}", e.start),
            format!("{}", e.end),
            e.mode.name().to_string(),
            format!("{}", e.peak),
        ])?;
    }
    csv.finish()?;
    Ok(())
}

/// Counts, rates per minute (with 95% intervals) and maxima as JSON.
pub fn events_summary(
    log: &EventLog,
    thresholds: &criteria::thresholds::Thresholds,
) -> serde_json::Value {
    let summary = log.summary();
    let mut by_mode = serde_json::Map::new();
    for (mode, rate) in &summary.by_mode {
        by_mode.insert(mode.name().to_string(), json!(rate));
    }
    json!({
        "duration_s": summary.duration_s,
        "samples": log.samples,
        "mii_per_min": by_mode,
        "mii_total": summary.total,
        "total_events": log.total.len(),
        "maxima": summary.maxima,
        "thresholds": thresholds,
    })
}
