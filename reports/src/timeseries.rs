//! Time-series plots: a few named `f64` columns against time, one panel per
//! series stacked with a shared time axis (forces, moments and indices have
//! different units, so each gets its own y axis). For `mii run` outputs.
//!
//! Long records are reduced for drawing by keeping, in each of about two
//! buckets per horizontal pixel, the first, minimum, maximum and last sample
//! ([`decimate_min_max`]): peaks survive, the files stay small.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoFont, LineSeries,
    PathElement,
};
use plotters::style::{Color, RGBColor, ShapeStyle, WHITE};

use crate::atomic::{Durability, write_bytes_atomic};
use crate::error::{Error, Result};
use crate::render::{Drawing, FONT_FAMILY, format_number, render_png, render_svg, write_rendered};
use crate::table::Table;

/// One named series with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Name, e.g. `"Fy"`.
    pub name: String,
    /// Unit shown with the name, e.g. `"N"`; may be empty.
    pub unit: String,
    /// Values, one per time sample, finite.
    pub values: Vec<f64>,
}

/// A validated time-series plot.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeriesPlot {
    title: String,
    t_s: Vec<f64>,
    series: Vec<Series>,
    size_px: (u32, u32),
}

/// At most this many panels in one plot.
pub const MAX_SERIES: usize = 12;

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

impl TimeSeriesPlot {
    /// Checks the data (time strictly increasing and finite, every series as
    /// long as time with finite values, 1 to [`MAX_SERIES`] series) and builds
    /// the plot; the image is 1000 px wide and 180 px a panel (plus margins).
    pub fn new(title: impl Into<String>, t_s: Vec<f64>, series: Vec<Series>) -> Result<Self> {
        let title = title.into();
        let bad = |field: &'static str, reason: String| Error::BadPlot {
            plot: title.clone(),
            field,
            reason,
        };
        if t_s.len() < 2 {
            return Err(bad(
                "t_s",
                format!("{} samples, expected at least 2", t_s.len()),
            ));
        }
        for (i, t) in t_s.iter().enumerate() {
            if !t.is_finite() || (i > 0 && *t <= t_s[i - 1]) {
                return Err(bad(
                    "t_s",
                    format!("[{i}] = {t}: time must be finite and strictly increasing"),
                ));
            }
        }
        if series.is_empty() || series.len() > MAX_SERIES {
            return Err(bad(
                "series",
                format!("{} series, expected 1 to {MAX_SERIES}", series.len()),
            ));
        }
        for s in &series {
            if s.values.len() != t_s.len() {
                return Err(bad(
                    "series",
                    format!(
                        "`{}` has {} values for {} time samples",
                        s.name,
                        s.values.len(),
                        t_s.len()
                    ),
                ));
            }
            if let Some(i) = s.values.iter().position(|v| !v.is_finite()) {
                return Err(bad(
                    "series",
                    format!("`{}`[{i}] = {} is not finite", s.name, s.values[i]),
                ));
            }
        }
        let height = 70 + 180 * series.len() as u32;
        Ok(Self {
            title,
            t_s,
            series,
            size_px: (1000, height),
        })
    }

    /// The plot of columns `columns` (name, unit) of `table` against its
    /// column `t_column` (s). The columns must be `f64` without nulls.
    pub fn from_table(
        title: impl Into<String>,
        table: &Table,
        t_column: &str,
        columns: &[(&str, &str)],
    ) -> Result<Self> {
        let title = title.into();
        let get = |name: &str| -> Result<Vec<f64>> {
            let c = table.column(name).ok_or_else(|| Error::BadPlot {
                plot: title.clone(),
                field: "columns",
                reason: format!("no column `{name}` in the table"),
            })?;
            let v = c.as_f64().ok_or_else(|| Error::BadPlot {
                plot: title.clone(),
                field: "columns",
                reason: format!("column `{name}` is {}, expected f64", c.kind()),
            })?;
            v.iter()
                .enumerate()
                .map(|(i, x)| {
                    x.ok_or_else(|| Error::BadPlot {
                        plot: title.clone(),
                        field: "columns",
                        reason: format!("column `{name}`, row {i}: null"),
                    })
                })
                .collect()
        };
        let t = get(t_column)?;
        let series = columns
            .iter()
            .map(|(name, unit)| {
                Ok(Series {
                    name: (*name).to_string(),
                    unit: (*unit).to_string(),
                    values: get(name)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Self::new(title, t, series)
    }

    /// The series.
    pub fn series(&self) -> &[Series] {
        &self.series
    }

    /// Image size in pixels.
    pub fn size_px(&self) -> (u32, u32) {
        self.size_px
    }

    /// The plot as an SVG document.
    pub fn render_svg(&self) -> Result<String> {
        render_svg(self)
    }

    /// The plot as a PNG image.
    pub fn render_png(&self) -> Result<Vec<u8>> {
        render_png(self)
    }

    /// Writes the SVG to `path`, atomically.
    pub fn write_svg(&self, path: &Path) -> Result<()> {
        write_bytes_atomic(path, self.render_svg()?.as_bytes())
    }

    /// Writes the PNG to `path`, atomically.
    pub fn write_png(&self, path: &Path) -> Result<()> {
        write_bytes_atomic(path, &self.render_png()?)
    }

    /// Writes `<stem>.png` and `<stem>.svg` (same drawing), each atomically;
    /// e.g. `stem = plots/bridge_limiting_hs`.
    pub fn write_png_and_svg(&self, stem: &Path) -> Result<()> {
        write_rendered(
            stem,
            &self.render_svg()?,
            &self.render_png()?,
            Durability::Synced,
        )
    }
}

/// Reduces `(t, y)` to at most about `4 * buckets` points: the samples are
/// split into `buckets` runs of equal count, and each run keeps its first,
/// minimum, maximum and last sample, in time order. Every local extreme that
/// is a run's extreme survives, so the global minimum and maximum always do.
pub fn decimate_min_max(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if buckets == 0 || n <= 4 * buckets {
        return t.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let mut out = Vec::with_capacity(4 * buckets);
    for b in 0..buckets {
        let (lo, hi) = (
            b * n / buckets,
            ((b + 1) * n / buckets).max(b * n / buckets + 1),
        );
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let mut idx = [lo, imin, imax, hi - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out.push((t[i], y[i]));
                last = i;
            }
        }
    }
    out
}

impl Drawing for TimeSeriesPlot {
    fn title(&self) -> &str {
        &self.title
    }

    fn size_px(&self) -> (u32, u32) {
        self.size_px
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let root = root.titled(&self.title, (FONT_FAMILY, 24).into_font())?;
        let panels = root.split_evenly((self.series.len(), 1));
        let (t0, t1) = (self.t_s[0], self.t_s[self.t_s.len() - 1]);
        let buckets = 2 * self.size_px.0 as usize;
        let last = self.series.len() - 1;
        for (k, (area, s)) in panels.iter().zip(&self.series).enumerate() {
            let (mut lo, mut hi) = s
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
                let pad = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
                lo -= pad;
                hi += pad;
            } else {
                let pad = 0.05 * (hi - lo);
                lo -= pad;
                hi += pad;
            }
            let label = if s.unit.is_empty() {
                s.name.clone()
            } else {
                format!("{} ({})", s.name, s.unit)
            };
            let mut chart = ChartBuilder::on(area)
                .margin_left(10)
                .margin_right(20)
                .margin_top(6)
                .margin_bottom(4)
                .caption(&label, (FONT_FAMILY, 15).into_font())
                .x_label_area_size(if k == last { 42 } else { 22 })
                .y_label_area_size(80)
                .build_cartesian_2d(t0..t1, lo..hi)?;
            let mut mesh = chart.configure_mesh();
            mesh.label_style((FONT_FAMILY, 12).into_font())
                .axis_desc_style((FONT_FAMILY, 13).into_font())
                .light_line_style(RGBColor(240, 240, 240))
                .max_light_lines(1)
                .bold_line_style(RGBColor(205, 205, 205))
                .x_labels(10)
                .y_labels(5)
                .x_label_formatter(&|v| format_number(*v, 4))
                .y_label_formatter(&|v| format_number(*v, 3));
            if k == last {
                mesh.x_desc("t (s)");
            }
            mesh.draw()?;
            let colour = PALETTE[k % PALETTE.len()];
            let style = ShapeStyle::from(&colour).stroke_width(1);
            chart.draw_series(LineSeries::new(
                decimate_min_max(&self.t_s, &s.values, buckets),
                style,
            ))?;
            // A zero line when the range crosses zero.
            if lo < 0.0 && hi > 0.0 {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(t0, 0.0), (t1, 0.0)],
                    ShapeStyle::from(&RGBColor(0, 0, 0).mix(0.4)).stroke_width(1),
                )))?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Column;

    #[test]
    fn decimation_keeps_extremes_and_order() {
        let n = 10_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let mut y: Vec<f64> = t.iter().map(|t| (t * 3.0).sin()).collect();
        y[4321] = 7.5; // a spike
        y[777] = -9.0;
        let d = decimate_min_max(&t, &y, 100);
        assert!(d.len() <= 400 && d.len() >= 200, "{}", d.len());
        assert!(d.iter().any(|p| (p.1 - 7.5).abs() < 1e-12));
        assert!(d.iter().any(|p| (p.1 + 9.0).abs() < 1e-12));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
        assert_eq!(d[0], (t[0], y[0]));
        assert_eq!(*d.last().unwrap(), (t[n - 1], y[n - 1]));
        // Short records pass through untouched.
        assert_eq!(decimate_min_max(&t[..10], &y[..10], 100).len(), 10);
    }

    #[test]
    fn bad_series_are_refused() {
        let t = vec![0.0, 0.1, 0.2];
        let ok = Series {
            name: "Fy".into(),
            unit: "N".into(),
            values: vec![1.0, 2.0, 3.0],
        };
        assert!(TimeSeriesPlot::new("p", t.clone(), vec![ok.clone()]).is_ok());
        let e = TimeSeriesPlot::new("p", vec![0.0, 0.2, 0.1], vec![ok.clone()]).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
        let mut nan = ok.clone();
        nan.values[1] = f64::NAN;
        let e = TimeSeriesPlot::new("p", t.clone(), vec![nan]).unwrap_err();
        assert!(e.to_string().contains("`Fy`[1]"), "{e}");
        let mut short = ok.clone();
        short.values.pop();
        assert!(TimeSeriesPlot::new("p", t.clone(), vec![short]).is_err());
        assert!(TimeSeriesPlot::new("p", t, vec![]).is_err());
    }

    #[test]
    fn from_table_picks_columns() {
        let table = Table::new(vec![
            Column::f64("t", vec![0.0, 0.5, 1.0]),
            Column::f64("Fy", vec![1.0, -1.0, 0.5]),
            Column::str("mode", vec!["a", "b", "c"]),
        ])
        .unwrap();
        let p = TimeSeriesPlot::from_table("run", &table, "t", &[("Fy", "N")]).unwrap();
        assert_eq!(p.series()[0].values, vec![1.0, -1.0, 0.5]);
        let e = TimeSeriesPlot::from_table("run", &table, "t", &[("mode", "")]).unwrap_err();
        assert!(e.to_string().contains("expected f64"), "{e}");
        let e = TimeSeriesPlot::from_table("run", &table, "t", &[("Fz", "N")]).unwrap_err();
        assert!(e.to_string().contains("no column `Fz`"), "{e}");
    }
}
