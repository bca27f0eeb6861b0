//! Plan views on equal scales (`PlanPlot`): for a run, the centre of
//! pressure inside the person's footprint (both in metres on the deck). Outlines are drawn closed; point sets as
//! small dots. Points outside the view (set by the outlines, with a margin)
//! are counted and said in the legend, not drawn.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, Circle, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoFont, PathElement,
    SeriesLabelPosition,
};
use plotters::style::{Color, RGBColor, ShapeStyle, WHITE};

use crate::atomic::{Durability, write_bytes_atomic_with};
use crate::error::{Error, Result};
use crate::render::{Drawing, FONT_FAMILY, format_number, render_png, render_svg, tick_value};

/// A closed outline (e.g. a footprint), drawn as a line.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// Legend text.
    pub label: String,
    /// Vertices, in order (at least 3, finite); the last joins the first.
    pub vertices: Vec<(f64, f64)>,
}

/// A set of points drawn as dots (e.g. the centre of pressure at a series
/// of times).
#[derive(Debug, Clone, PartialEq)]
pub struct PointSet {
    /// Legend text.
    pub label: String,
    /// The points (finite).
    pub points: Vec<(f64, f64)>,
}

/// A validated plan view: outlines and points on equal scales.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanPlot {
    title: String,
    x_label: String,
    y_label: String,
    outlines: Vec<Outline>,
    sets: Vec<PointSet>,
    view: ((f64, f64), (f64, f64)),
    size_px: (u32, u32),
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

impl PlanPlot {
    /// Checks the data (finite values, outlines of at least 3 vertices, at
    /// least one outline or point) and builds the plot, 700 x 700 px. The
    /// view is the outlines' bounding box widened by `margin` times its
    /// larger side on each side (the points' box when there is no outline),
    /// made square so both axes have the same scale; `x_label`, `y_label`
    /// name the axes with their units.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        outlines: Vec<Outline>,
        sets: Vec<PointSet>,
        margin: f64,
    ) -> Result<Self> {
        let title = title.into();
        let bad = |field: &'static str, reason: String| Error::BadPlot {
            plot: title.clone(),
            field,
            reason,
        };
        for o in &outlines {
            if o.vertices.len() < 3 {
                return Err(bad(
                    "outlines",
                    format!(
                        "`{}`: {} vertices, expected 3 or more",
                        o.label,
                        o.vertices.len()
                    ),
                ));
            }
        }
        let all_finite = |p: &[(f64, f64)]| p.iter().all(|p| p.0.is_finite() && p.1.is_finite());
        if let Some(o) = outlines.iter().find(|o| !all_finite(&o.vertices)) {
            return Err(bad(
                "outlines",
                format!("`{}`: a vertex is not finite", o.label),
            ));
        }
        if let Some(s) = sets.iter().find(|s| !all_finite(&s.points)) {
            return Err(bad(
                "points",
                format!("`{}`: a point is not finite", s.label),
            ));
        }
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(bad("margin", format!("{margin}: expected finite and >= 0")));
        }
        let boxed = |pts: &mut dyn Iterator<Item = (f64, f64)>| {
            pts.fold(None, |b: Option<((f64, f64), (f64, f64))>, (x, y)| {
                Some(match b {
                    None => ((x, x), (y, y)),
                    Some(((x0, x1), (y0, y1))) => ((x0.min(x), x1.max(x)), (y0.min(y), y1.max(y))),
                })
            })
        };
        let from_outlines = boxed(&mut outlines.iter().flat_map(|o| o.vertices.iter().copied()));
        let bbox = from_outlines
            .or_else(|| boxed(&mut sets.iter().flat_map(|s| s.points.iter().copied())))
            .ok_or_else(|| bad("outlines", "nothing to draw".into()))?;
        let ((x0, x1), (y0, y1)) = bbox;
        let side = (x1 - x0).max(y1 - y0).max(1e-6) * (1.0 + 2.0 * margin);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let view = (
            (cx - 0.5 * side, cx + 0.5 * side),
            (cy - 0.5 * side, cy + 0.5 * side),
        );
        Ok(Self {
            title,
            x_label: x_label.into(),
            y_label: y_label.into(),
            outlines,
            sets,
            view,
            size_px: (700, 700),
        })
    }

    /// The view: `((x_min, x_max), (y_min, y_max))`.
    pub fn view(&self) -> ((f64, f64), (f64, f64)) {
        self.view
    }

    /// Points of each set outside the view (not drawn).
    pub fn outside(&self) -> Vec<usize> {
        let ((x0, x1), (y0, y1)) = self.view;
        self.sets
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .filter(|p| p.0 < x0 || p.0 > x1 || p.1 < y0 || p.1 > y1)
                    .count()
            })
            .collect()
    }

    /// The plot as an SVG document.
    pub fn render_svg(&self) -> Result<String> {
        render_svg(self)
    }

    /// The plot as a PNG image.
    pub fn render_png(&self) -> Result<Vec<u8>> {
        render_png(self)
    }

    /// Writes the SVG to `path`, atomically, with the given durability.
    pub fn write_svg_with(&self, path: &Path, durability: Durability) -> Result<()> {
        write_bytes_atomic_with(path, self.render_svg()?.as_bytes(), durability)
    }
}

impl Drawing for PlanPlot {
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
        let root = root.titled(&self.title, (FONT_FAMILY, 22).into_font())?;
        let ((x0, x1), (y0, y1)) = self.view;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .label_style((FONT_FAMILY, 12).into_font())
            .axis_desc_style((FONT_FAMILY, 14).into_font())
            .light_line_style(RGBColor(242, 242, 242))
            .bold_line_style(RGBColor(210, 210, 210))
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&|v| format_number(tick_value(*v, x1 - x0), 3))
            .y_label_formatter(&|v| format_number(tick_value(*v, y1 - y0), 3))
            .draw()?;
        let outside = self.outside();
        let mut colour = 0;
        for o in &self.outlines {
            let c = COLOURS[colour % COLOURS.len()];
            colour += 1;
            let style = ShapeStyle::from(&c).stroke_width(2);
            let mut v = o.vertices.clone();
            v.push(o.vertices[0]);
            chart
                .draw_series(std::iter::once(PathElement::new(v, style)))?
                .label(o.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
        }
        for (s, out) in self.sets.iter().zip(outside) {
            let c = COLOURS[colour % COLOURS.len()];
            colour += 1;
            let fill = c.mix(0.5).filled();
            let label = if out > 0 {
                format!("{} ({out} outside the view)", s.label)
            } else {
                s.label.clone()
            };
            chart
                .draw_series(
                    s.points
                        .iter()
                        .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1)
                        .map(|&p| Circle::new(p, 2, fill)),
                )?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 8, y), 4, fill));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT_FAMILY, 13).into_font())
            .draw()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn square() -> Outline {
        Outline {
            label: "footprint".into(),
            vertices: vec![(-0.1, -0.2), (0.1, -0.2), (0.1, 0.2), (-0.1, 0.2)],
        }
    }

    #[test]
    fn the_view_is_square_around_the_outlines() {
        let cop = PointSet {
            label: "CoP".into(),
            points: vec![(0.0, 0.0), (0.05, 0.1), (3.0, 0.0)],
        };
        let p = PlanPlot::new("CoP", "x (m)", "y (m)", vec![square()], vec![cop], 0.25).unwrap();
        let ((x0, x1), (y0, y1)) = p.view();
        // Larger side 0.4 m, widened by 25% of it on each side: 0.6 m.
        assert_relative_eq!(x1 - x0, 0.6, epsilon = 1e-12);
        assert_relative_eq!(y1 - y0, 0.6, epsilon = 1e-12);
        assert_relative_eq!(x0 + x1, 0.0, epsilon = 1e-12);
        assert_eq!(p.outside(), vec![1]);
        let svg = p.render_svg().unwrap();
        for text in ["footprint", "CoP (1 outside the view)", "x (m)", "y (m)"] {
            assert!(svg.contains(text), "{text}");
        }
    }

    #[test]
    fn bad_inputs_are_refused() {
        let mut o = square();
        o.vertices.truncate(2);
        assert!(PlanPlot::new("p", "x", "y", vec![o], vec![], 0.1).is_err());
        let nan = PointSet {
            label: "CoP".into(),
            points: vec![(f64::NAN, 0.0)],
        };
        assert!(PlanPlot::new("p", "x", "y", vec![square()], vec![nan], 0.1).is_err());
        assert!(PlanPlot::new("p", "x", "y", vec![], vec![], 0.1).is_err());
        assert!(PlanPlot::new("p", "x", "y", vec![square()], vec![], -1.0).is_err());
    }
}
