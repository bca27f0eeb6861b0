//! Pieces of plotters' SVG output, to splice documents from parts drawn
//! apart: the elements one drawing phase writes ([`svg_phase`]), and elements
//! with their fill colour left open ([`SvgCell`]).
//!
//! Generic: knows plotters' SVG backend, not what is drawn. The operability
//! polars use it for their static layers (module `polar_cache`).

use plotters::prelude::{DrawingArea, IntoDrawingArea, SVGBackend};

use crate::render::Rgb;

/// The SVG elements of one cell: text pieces with the fill colour between
/// consecutive pieces.
#[derive(Debug)]
pub(crate) struct SvgCell {
    pieces: Vec<String>,
}

impl SvgCell {
    /// Bytes written by [`Self::write`] for any colour.
    pub(crate) fn len(&self) -> usize {
        self.pieces.iter().map(String::len).sum::<usize>() + 7 * self.pieces.len().saturating_sub(1)
    }

    /// Appends the cell's elements in colour `fill` to `out`.
    pub(crate) fn write(&self, out: &mut String, fill: Rgb) {
        let hex = svg_colour(fill);
        let mut pieces = self.pieces.iter();
        if let Some(first) = pieces.next() {
            out.push_str(first);
        }
        for p in pieces {
            out.push_str(&hex);
            out.push_str(p);
        }
    }

    /// Splits `a`, the elements of a cell drawn in [`SENTINELS`]`.0`, at that
    /// colour; `None` unless the same cell drawn in `SENTINELS.1` (`b`) is
    /// the same text with only that colour changed, which proves the colour
    /// is the only part that depends on it.
    pub(crate) fn split(a: &str, b: &str) -> Option<Self> {
        let pieces: Vec<String> = a
            .split(svg_colour(SENTINELS.0).as_str())
            .map(str::to_string)
            .collect();
        let cell = Self { pieces };
        let mut again = String::with_capacity(b.len());
        cell.write(&mut again, SENTINELS.1);
        (cell.pieces.len() > 1 && again == b).then_some(cell)
    }
}

/// Two colours a cell is drawn in to find where its colour is written.
pub(crate) const SENTINELS: (Rgb, Rgb) = (Rgb(0x12, 0x3a, 0x5c), Rgb(0xe7, 0xc9, 0xb1));

/// A colour as plotters' SVG backend writes it (`#RRGGBB`, upper case).
fn svg_colour(c: Rgb) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The SVG backend's output for one phase, split into the document's opening
/// tag, the phase's elements and the closing tag.
pub(crate) fn svg_phase(
    size: (u32, u32),
    phase: impl FnOnce(
        &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    ) -> Result<(), plotters::prelude::DrawingAreaErrorKind<std::io::Error>>,
) -> Result<(String, String), String> {
    let mut doc = String::new();
    {
        let root = SVGBackend::with_string(&mut doc, size).into_drawing_area();
        phase(&root).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    let body_end = doc
        .strip_suffix(SVG_CLOSE)
        .ok_or("the SVG backend's document does not end with </svg>")?
        .len();
    let head_end = doc
        .find(">\n")
        .filter(|&k| doc.starts_with("<svg ") && k + 2 <= body_end)
        .ok_or("the SVG backend's document does not start with an <svg> tag")?
        + 2;
    Ok((
        doc[..head_end].to_string(),
        doc[head_end..body_end].to_string(),
    ))
}

/// The closing tag the SVG backend writes.
pub(crate) const SVG_CLOSE: &str = "</svg>\n";
