//! Line plots of `y` against `x` (one panel, shared axes) with labelled
//! horizontal and vertical reference lines: e.g. a profile likelihood with
//! its 95% cut line and the estimate, default and published values marked.
//!
//! The data are checked when the plot is built (finite values, at least one
//! line with two points); the axis ranges cover every line and every
//! reference line, so a marked value never falls off the picture.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoFont, LineSeries,
    PathElement, SeriesLabelPosition,
};
use plotters::style::{BLACK, Color, RGBColor, ShapeStyle, WHITE};

use crate::atomic::Durability;
use crate::error::{Error, Result};
use crate::render::{Drawing, FONT_FAMILY, format_number, render_png, render_svg, write_rendered};

/// One named polyline, points in drawing order.
#[derive(Debug, Clone, PartialEq)]
pub struct XyLine {
    /// Legend entry.
    pub name: String,
    /// `(x, y)` points, finite.
    pub points: Vec<(f64, f64)>,
}

/// A labelled reference line at one coordinate (horizontal at `y = value`
/// or vertical at `x = value`).
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Legend entry.
    pub label: String,
    /// The coordinate, finite.
    pub value: f64,
}

/// A validated x-y line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct XyPlot {
    title: String,
    x_label: String,
    y_label: String,
    lines: Vec<XyLine>,
    horizontal: Vec<RefLine>,
    vertical: Vec<RefLine>,
    size_px: (u32, u32),
}

/// Line colours, in order (lines first, then vertical reference lines).
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

impl XyPlot {
    /// Checks the data and builds a 640 x 420 px plot: at least one line,
    /// each with at least two points, every coordinate finite.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        lines: Vec<XyLine>,
        horizontal: Vec<RefLine>,
        vertical: Vec<RefLine>,
    ) -> Result<Self> {
        let title = title.into();
        let bad = |field: &'static str, reason: String| Error::BadPlot {
            plot: title.clone(),
            field,
            reason,
        };
        if lines.is_empty() {
            return Err(bad("lines", "no line to draw".into()));
        }
        for l in &lines {
            if l.points.len() < 2 {
                return Err(bad(
                    "lines",
                    format!(
                        "`{}` has {} points, expected at least 2",
                        l.name,
                        l.points.len()
                    ),
                ));
            }
            if let Some(i) = l
                .points
                .iter()
                .position(|(x, y)| !x.is_finite() || !y.is_finite())
            {
                return Err(bad(
                    "lines",
                    format!("`{}`[{i}] = {:?} is not finite", l.name, l.points[i]),
                ));
            }
        }
        for (field, refs) in [("horizontal", &horizontal), ("vertical", &vertical)] {
            if let Some(r) = refs.iter().find(|r| !r.value.is_finite()) {
                return Err(bad(
                    field,
                    format!("`{}` = {} is not finite", r.label, r.value),
                ));
            }
        }
        Ok(Self {
            title,
            x_label: x_label.into(),
            y_label: y_label.into(),
            lines,
            horizontal,
            vertical,
            size_px: (640, 420),
        })
    }

    /// The title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Writes `<stem>.png` and `<stem>.svg` (same drawing), each atomically
    /// with `durability` ([`Durability::Staged`] inside a folder published as a
    /// whole).
    pub fn write_png_and_svg_with(&self, stem: &Path, durability: Durability) -> Result<()> {
        write_rendered(stem, &self.render_svg()?, &self.render_png()?, durability)
    }

    /// The lines.
    pub fn lines(&self) -> &[XyLine] {
        &self.lines
    }

    /// The axis ranges `((x_lo, x_hi), (y_lo, y_hi))`: every point and
    /// reference line, padded by 4% (a flat range by 10% of its value or 1).
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let fold = |vals: &mut dyn Iterator<Item = f64>| {
            vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
        };
        let xs = fold(
            &mut self
                .lines
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.0))
                .chain(self.vertical.iter().map(|r| r.value)),
        );
        let ys = fold(
            &mut self
                .lines
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1))
                .chain(self.horizontal.iter().map(|r| r.value)),
        );
        (pad(xs), pad(ys))
    }

    /// The plot as an SVG document.
    pub fn render_svg(&self) -> Result<String> {
        render_svg(self)
    }

    /// The plot as a PNG image.
    pub fn render_png(&self) -> Result<Vec<u8>> {
        render_png(self)
    }

    /// Writes `<stem>.png` and `<stem>.svg` (same drawing), each atomically.
    pub fn write_png_and_svg(&self, stem: &Path) -> Result<()> {
        write_rendered(
            stem,
            &self.render_svg()?,
            &self.render_png()?,
            Durability::Synced,
        )
    }
}

/// `(lo, hi)` widened by 4% of the span, or by 10% of the value (1 at zero)
/// when flat.
fn pad((lo, hi): (f64, f64)) -> (f64, f64) {
    if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let p = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        (lo - p, hi + p)
    } else {
        let p = 0.04 * (hi - lo);
        (lo - p, hi + p)
    }
}

impl Drawing for XyPlot {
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
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(root)
            .margin(12)
            .caption(&self.title, (FONT_FAMILY, 18).into_font())
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .label_style((FONT_FAMILY, 12).into_font())
            .axis_desc_style((FONT_FAMILY, 13).into_font())
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(205, 205, 205))
            .x_labels(8)
            .y_labels(6)
            .x_label_formatter(&|v| format_number(*v, 4))
            .y_label_formatter(&|v| format_number(*v, 3))
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .draw()?;
        for (k, l) in self.lines.iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    l.points.iter().copied(),
                    ShapeStyle::from(&colour).stroke_width(2),
                ))?
                .label(l.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
        }
        for h in &self.horizontal {
            let style = ShapeStyle::from(&BLACK.mix(0.6)).stroke_width(1);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x0, h.value), (x1, h.value)],
                    style,
                )))?
                .label(h.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
        for (k, v) in self.vertical.iter().enumerate() {
            let colour = PALETTE[(self.lines.len() + k) % PALETTE.len()];
            let style = ShapeStyle::from(&colour.mix(0.85)).stroke_width(1);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(v.value, y0), (v.value, y1)],
                    style,
                )))?
                .label(v.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x + 9, y - 6), (x + 9, y + 6)], style)
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .label_font((FONT_FAMILY, 12).into_font())
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(205, 205, 205))
            .draw()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn line(points: Vec<(f64, f64)>) -> XyLine {
        XyLine {
            name: "profile".into(),
            points,
        }
    }

    #[test]
    fn ranges_cover_lines_and_reference_lines() {
        let p = XyPlot::new(
            "p",
            "x",
            "y",
            vec![line(vec![(0.0, -1.0), (1.0, 0.0)])],
            vec![RefLine {
                label: "cut".into(),
                value: -3.0,
            }],
            vec![RefLine {
                label: "default".into(),
                value: 3.0,
            }],
        )
        .unwrap();
        let ((x0, x1), (y0, y1)) = p.ranges();
        // x over [0, 3], y over [-3, 0], each padded by 4% of its span.
        assert_relative_eq!(x0, -0.12, epsilon = 1e-12);
        assert_relative_eq!(x1, 3.12, epsilon = 1e-12);
        assert_relative_eq!(y0, -3.12, epsilon = 1e-12);
        assert_relative_eq!(y1, 0.12, epsilon = 1e-12);
        let svg = p.render_svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("default"));
        assert!(p.render_png().unwrap().starts_with(b"\x89PNG"));
    }

    #[test]
    fn bad_lines_are_refused() {
        let e = XyPlot::new("p", "x", "y", vec![], vec![], vec![]).unwrap_err();
        assert!(e.to_string().contains("no line"), "{e}");
        let e =
            XyPlot::new("p", "x", "y", vec![line(vec![(0.0, 1.0)])], vec![], vec![]).unwrap_err();
        assert!(e.to_string().contains("at least 2"), "{e}");
        let e = XyPlot::new(
            "p",
            "x",
            "y",
            vec![line(vec![(0.0, 1.0), (1.0, f64::NAN)])],
            vec![],
            vec![],
        )
        .unwrap_err();
        assert!(e.to_string().contains("`profile`[1]"), "{e}");
        let e = XyPlot::new(
            "p",
            "x",
            "y",
            vec![line(vec![(0.0, 1.0), (1.0, 2.0)])],
            vec![RefLine {
                label: "cut".into(),
                value: f64::INFINITY,
            }],
            vec![],
        )
        .unwrap_err();
        assert!(e.to_string().contains("horizontal"), "{e}");
    }
}
