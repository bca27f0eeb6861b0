//! Event timelines: one horizontal lane per named set of event times, each
//! event a short vertical tick, on a shared time axis (s). E.g. per run and
//! station, the events the observers logged above the episodes a model
//! predicts with two sets of thresholds.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoFont, PathElement,
};
use plotters::style::{Color, RGBColor, ShapeStyle, WHITE};

use crate::atomic::Durability;
use crate::error::{Error, Result};
use crate::render::{
    Drawing, FONT_FAMILY, Rgb, format_number, render_png, render_svg, write_rendered,
};

/// One lane: a name and its event times, s.
#[derive(Debug, Clone, PartialEq)]
pub struct Lane {
    /// Shown at the left of the lane.
    pub name: String,
    /// Event times, s, finite and inside the plot's time range.
    pub times: Vec<f64>,
    /// Tick colour.
    pub colour: Rgb,
}

/// A validated event timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct EventTimeline {
    title: String,
    t_range: (f64, f64),
    lanes: Vec<Lane>,
    size_px: (u32, u32),
}

/// At most this many lanes in one timeline.
pub const MAX_LANES: usize = 40;

impl EventTimeline {
    /// Checks the data (a finite time range `t0 < t1`, 1 to [`MAX_LANES`]
    /// lanes, every time finite and inside the range) and builds the plot:
    /// 1000 px wide, 34 px a lane plus margins. Lanes are drawn top to
    /// bottom in the order given.
    pub fn new(title: impl Into<String>, t_range: (f64, f64), lanes: Vec<Lane>) -> Result<Self> {
        let title = title.into();
        let bad = |field: &'static str, reason: String| Error::BadPlot {
            plot: title.clone(),
            field,
            reason,
        };
        let (t0, t1) = t_range;
        if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Err(bad(
                "t_range",
                format!("({t0}, {t1}): expected finite times with t0 < t1"),
            ));
        }
        if lanes.is_empty() || lanes.len() > MAX_LANES {
            return Err(bad(
                "lanes",
                format!("{} lanes, expected 1 to {MAX_LANES}", lanes.len()),
            ));
        }
        for l in &lanes {
            if let Some(t) = l
                .times
                .iter()
                .find(|t| !t.is_finite() || **t < t0 || **t > t1)
            {
                return Err(bad(
                    "lanes",
                    format!("`{}`: time {t} s is not inside [{t0}, {t1}] s", l.name),
                ));
            }
        }
        let height = 110 + 34 * lanes.len() as u32;
        Ok(Self {
            title,
            t_range,
            lanes,
            size_px: (1000, height),
        })
    }

    /// The lanes, top to bottom.
    pub fn lanes(&self) -> &[Lane] {
        &self.lanes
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

/// The lane (counted from the top, 0-based) whose band holds `y` in chart
/// coordinates, where lane `k` of `n` is centred on `n - 1 - k`.
fn lane_at(y: f64, n: usize) -> Option<usize> {
    let r = y.round();
    if (y - r).abs() > 1e-9 || r < 0.0 || r > (n - 1) as f64 {
        return None;
    }
    Some(n - 1 - r as usize)
}

impl Drawing for EventTimeline {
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
        let n = self.lanes.len();
        let (t0, t1) = self.t_range;
        let names: Vec<&str> = self.lanes.iter().map(|l| l.name.as_str()).collect();
        let label = |y: &f64| lane_at(*y, n).map_or(String::new(), |k| names[k].to_string());
        let mut chart = ChartBuilder::on(root)
            .margin(12)
            .caption(&self.title, (FONT_FAMILY, 18).into_font())
            .x_label_area_size(44)
            .y_label_area_size(260)
            .build_cartesian_2d(t0..t1, -0.6..(n as f64 - 0.4))?;
        chart
            .configure_mesh()
            .label_style((FONT_FAMILY, 12).into_font())
            .axis_desc_style((FONT_FAMILY, 13).into_font())
            .disable_y_mesh()
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .x_labels(10)
            .y_labels(2 * n + 1)
            .x_label_formatter(&|v| format_number(*v, 4))
            .y_label_formatter(&label)
            .x_desc("t (s)")
            .draw()?;
        for (k, l) in self.lanes.iter().enumerate() {
            let y = (n - 1 - k) as f64;
            let style = ShapeStyle::from(&l.colour.to_plotters()).stroke_width(1);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(t0, y), (t1, y)],
                ShapeStyle::from(&RGBColor(0, 0, 0).mix(0.15)).stroke_width(1),
            )))?;
            chart.draw_series(
                l.times
                    .iter()
                    .map(|&t| PathElement::new(vec![(t, y - 0.32), (t, y + 0.32)], style)),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lane(name: &str, times: Vec<f64>) -> Lane {
        Lane {
            name: name.into(),
            times,
            colour: Rgb(0, 0, 0),
        }
    }

    #[test]
    fn lanes_are_labelled_top_to_bottom() {
        assert_eq!(lane_at(2.0, 3), Some(0));
        assert_eq!(lane_at(0.0, 3), Some(2));
        assert_eq!(lane_at(0.5, 3), None);
        assert_eq!(lane_at(3.0, 3), None);
        let p = EventTimeline::new(
            "run-01",
            (0.0, 100.0),
            vec![
                lane("observed", vec![1.0, 50.0]),
                lane("predicted", vec![2.0]),
            ],
        )
        .unwrap();
        let svg = p.render_svg().unwrap();
        assert!(svg.contains("observed") && svg.contains("predicted"));
        assert!(p.render_png().unwrap().starts_with(b"\x89PNG"));
    }

    #[test]
    fn bad_timelines_are_refused() {
        let e = EventTimeline::new("p", (1.0, 1.0), vec![lane("a", vec![])]).unwrap_err();
        assert!(e.to_string().contains("t0 < t1"), "{e}");
        let e = EventTimeline::new("p", (0.0, 1.0), vec![]).unwrap_err();
        assert!(e.to_string().contains("0 lanes"), "{e}");
        let e = EventTimeline::new("p", (0.0, 1.0), vec![lane("a", vec![2.0])]).unwrap_err();
        assert!(e.to_string().contains("`a`: time 2 s"), "{e}");
    }
}
