//! Tables (Parquet and CSV), operability polar plots, time-series plots and
//! the HTML report. Knows neither model nor motion: only tables.
//!
//! The sweep engine's outputs go through this crate:
//!
//! - per-case rows are streamed to `cases.csv` with a [`CsvAppender`]
//!   (memory independent of the number of cases), then converted to
//!   `cases.parquet` by [`csv_to_parquet`], chunk by chunk;
//! - any other CSV file written row by row (a time series, a list of
//!   events) goes through the same writer, a [`CsvStream`];
//! - small tables (`operability.csv`) are built as a [`Table`] (or row by row
//!   with a [`TableBuilder`]) and written with [`Table::write_csv`] /
//!   [`Table::write_parquet`];
//! - one [`PolarPlot`] per station and criterion, written as PNG and SVG;
//! - for `mii run` records: a [`TimeSeriesPlot`] (panels of lines with
//!   threshold levels and shaded events), a [`PlanPlot`] (the centre of
//!   pressure in the footprint) and an [`Animation`] of the deck;
//! - an [`XyPlot`] (lines with reference lines: profile likelihoods) and an
//!   [`EventTimeline`] (event ticks per lane) for `mii calibrate`;
//! - `report.html`, a self-contained [`ReportPage`].
//!
//! Invariants: no output holds NaN or infinity (a missing number is a null
//! in a nullable column), every file is written atomically ([`atomic`]:
//! temporary file in the same folder, then rename; nothing partial is left on
//! error), and the same inputs give the same bytes. Text in images uses the
//! embedded DejaVu Sans font, never the machine's fonts.
//!
//! ```
//! use reports::{Column, PolarPlot, PolarSpec, PolarValues, Colormap, ReportPage, Table};
//!
//! # fn main() -> reports::Result<()> {
//! let dir = tempfile::tempdir().unwrap();
//! let headings: Vec<f64> = (0..=6).map(|k| 30.0 * f64::from(k)).collect();
//! let speeds = vec![0.0, 10.0, 20.0];
//! let mut station = Vec::new();
//! let mut heading = Vec::new();
//! let mut speed = Vec::new();
//! let mut hs = Vec::new();
//! for &h in &headings {
//!     for &u in &speeds {
//!         station.push("bridge");
//!         heading.push(h);
//!         speed.push(u);
//!         // A made-up limiting Hs; `None` would be "never limited".
//!         hs.push(Some(6.0 - 2.0 * (h.to_radians()).sin() - u / 10.0));
//!     }
//! }
//! let operability = Table::new(vec![
//!     Column::str("station", station),
//!     Column::f64("heading_deg", heading),
//!     Column::f64("speed_kn", speed),
//!     Column::f64_nullable("limiting_hs_m", hs.clone()),
//! ])?;
//! operability.write_csv(&dir.path().join("operability.csv"))?;
//!
//! let polar = PolarPlot::new(PolarSpec {
//!     title: "Bridge: limiting Hs".into(),
//!     headings_deg: headings,
//!     speeds_kn: speeds,
//!     values: PolarValues::Continuous { cells: hs, range: None, colormap: Colormap::RedYellowGreen },
//!     legend_title: "Limiting Hs (m)".into(),
//!     symmetric: true,
//!     ..PolarSpec::default()
//! })?;
//! polar.write_png(&dir.path().join("bridge.png"))?;
//!
//! let mut page = ReportPage::new("Operability study");
//! page.section("Operability").table("Limiting Hs", &operability, Some(100));
//! page.polar("Bridge: limiting Hs (m)", &polar)?;
//! page.write(&dir.path().join("report.html"))?;
//! # Ok(())
//! # }
//! ```

pub mod animation;
pub mod atomic;
pub mod csv_stream;
pub mod digest;
pub mod error;
pub mod html;
pub mod plan;
pub mod polar;
mod polar_cache;
mod raster_record;
pub mod render;
pub mod stream;
mod svg_record;
pub mod table;
pub mod timeline;
pub mod timeseries;
pub mod xy;

pub use animation::{AnimShape, Animation, Readout, ShapeKind};
pub use atomic::{
    AtomicFile, Durability, write_atomic, write_bytes_atomic, write_bytes_atomic_with,
};
pub use csv_stream::{CsvStream, FloatFormat};
pub use error::{Error, Result};
pub use html::{ReportPage, SummaryItem};
pub use plan::{Outline, PlanPlot, PointSet};
pub use polar::{Category, Colormap, PolarLayout, PolarPlot, PolarSpec, PolarValues, Sector};
pub use render::Rgb;
pub use stream::{
    CSV_CHUNK_ROWS, CsvAppender, csv_to_parquet, csv_to_parquet_with_metadata, parquet_metadata,
};
pub use table::{
    Column, ColumnKind, ColumnSpec, ColumnValues, Table, TableBuilder, TableSchema, Value,
};
pub use timeline::{EventTimeline, Lane};
pub use timeseries::{Level, Line, MinMaxDecimator, Panel, Series, TimeSeriesPlot};
pub use xy::{RefLine, XyLine, XyPlot};
