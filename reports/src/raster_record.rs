//! A plotters backend that records raster operations instead of applying
//! them, and their replay.
//!
//! [`Recorder`] keeps every operation `BitMapBackend<RGBPixel>` would apply
//! to its buffer (one pixel, a filled or a blended rectangle), already
//! clipped, with the bitmap backend's rounding. Anything plotters draws on it
//! (text, paths, polygons) is therefore recorded as the pixels the bitmap
//! backend would have written. A log of operations, each with a [`Paint`]
//! (its own colour, or "the colour of cell `k`" to be given at replay), is
//! compiled into a [`Program`] that writes the image once, in memory order;
//! replaying it gives the bytes of the direct drawing (tested against
//! plotters' `BitMapBackend`).
//!
//! Generic: knows plotters, not what is drawn. The operability polars use it
//! for their static layers (module `polar_cache`).

use std::cell::RefCell;
use std::collections::HashMap;
use std::convert::Infallible;
use std::rc::Rc;

use plotters::prelude::{DrawingArea, IntoDrawingArea};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, DrawingBackend, DrawingErrorKind, rasterizer,
};

use crate::render::Rgb;

/// One raster operation of `BitMapBackend<RGBPixel>`, in image pixels,
/// already clipped to the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Op {
    /// One pixel (index `y * width + x`): set when `a == 256`, else each
    /// channel blended with `prev + (new - prev) * a / 256` (integer, towards
    /// `prev`), as `BitMapBackend::draw_pixel`.
    Pixel { at: u32, rgb: [u8; 3], a: u16 },
    /// Rows `y0..y1`, columns `x0..x1` set (`fill_rect_fast` and
    /// `fill_vertical_line_fast`).
    Fill {
        x0: u16,
        y0: u16,
        x1: u16,
        y1: u16,
        rgb: [u8; 3],
    },
    /// Rows `y0..y1`, columns `x0..x1` blended with alpha `a / 256`, as
    /// `blend_rect_fast`: in each row the first `8 * ((count - 1) / 8)`
    /// pixels get `(prev * (256 - a) + new * a) >> 8`, the rest the pixel
    /// blend above.
    Blend {
        x0: u16,
        y0: u16,
        x1: u16,
        y1: u16,
        rgb: [u8; 3],
        a: u16,
    },
}

/// `plotters_bitmap`'s per-channel blend.
#[inline]
fn blend(prev: &mut u8, new: u8, a: u16) {
    // `prev + (new - prev) * a / 256`, the quotient truncated towards zero
    // (so towards `prev`) as integer division does, without a branch.
    let d = i32::from(new) - i32::from(*prev);
    *prev = (i32::from(*prev) + d * i32::from(a) / 256) as u8;
}

/// Applies `op` to an RGB buffer of `width` pixels a row, in `colour` when
/// given (a cell replayed in its own colour), else in the recorded colour:
/// the plain replay, the reference [`Program`] is tested against.
#[cfg(test)]
fn apply(op: &Op, buf: &mut [u8], width: usize, colour: Option<[u8; 3]>) {
    match *op {
        Op::Pixel { at, rgb, a } => {
            let c = colour.unwrap_or(rgb);
            let i = at as usize * 3;
            let p = &mut buf[i..i + 3];
            if a >= 256 {
                p.copy_from_slice(&c);
            } else {
                for (d, s) in p.iter_mut().zip(c) {
                    blend(d, s, a);
                }
            }
        }
        Op::Fill {
            x0,
            y0,
            x1,
            y1,
            rgb,
        } => {
            let c = colour.unwrap_or(rgb);
            // 16 pixels of the colour, copied block by block.
            let mut block = [0u8; 48];
            for p in block.chunks_exact_mut(3) {
                p.copy_from_slice(&c);
            }
            for y in usize::from(y0)..usize::from(y1) {
                let row =
                    &mut buf[(y * width + usize::from(x0)) * 3..(y * width + usize::from(x1)) * 3];
                let mut blocks = row.chunks_exact_mut(48);
                for b in &mut blocks {
                    b.copy_from_slice(&block);
                }
                let rest = blocks.into_remainder();
                rest.copy_from_slice(&block[..rest.len()]);
            }
        }
        Op::Blend {
            x0,
            y0,
            x1,
            y1,
            rgb,
            a,
        } => {
            let c = colour.unwrap_or(rgb);
            let count = usize::from(x1 - x0);
            let wide = 8 * ((count - 1) / 8);
            let a32 = u32::from(a);
            for y in usize::from(y0)..usize::from(y1) {
                let row =
                    &mut buf[(y * width + usize::from(x0)) * 3..(y * width + usize::from(x1)) * 3];
                let (head, tail) = row.split_at_mut(wide * 3);
                for p in head.chunks_exact_mut(3) {
                    for (d, s) in p.iter_mut().zip(c) {
                        *d = ((u32::from(*d) * (256 - a32) + u32::from(s) * a32) >> 8) as u8;
                    }
                }
                for p in tail.chunks_exact_mut(3) {
                    for (d, s) in p.iter_mut().zip(c) {
                        blend(d, s, a);
                    }
                }
            }
        }
    }
}

/// Applies `ops` in order (see [`apply`]).
#[cfg(test)]
pub(crate) fn replay(ops: &[Op], buf: &mut [u8], width: u32, colour: Option<Rgb>) {
    let colour = colour.map(|c| [c.0, c.1, c.2]);
    for op in ops {
        apply(op, buf, width as usize, colour);
    }
}

/// Where the colour of an operation comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Paint {
    /// The recorded colour.
    Fixed([u8; 3]),
    /// The fill of cell (sector) `k` of the plot replayed.
    Cell(u16),
}

/// How one pixel operation combines with the pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mix {
    /// Set.
    Set,
    /// [`blend`] with alpha `a / 256`.
    Blend(u16),
    /// `(prev * (256 - a) + new * a) >> 8` (the 8-pixel blocks of
    /// `blend_rect_fast`).
    BlendWide(u16),
}

/// Bytes of 16 RGB pixels, the block a run is written in.
const BLOCK: usize = 48;

/// One step of a [`Program`]; colours are indices into the program's
/// palette (fixed colours, then the cells).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    /// Pixels `at..at + len` set (contiguous in memory, may wrap to the
    /// next row).
    Run { at: u32, len: u32, colour: u32 },
    /// One pixel.
    Pixel { at: u32, mix: Mix, colour: u32 },
}

/// Recorded operations compiled for a fast replay: split into pixels,
/// sorted by pixel (stable, so each pixel keeps its own order; operations
/// on different pixels commute), everything before a pixel's last `Set`
/// dropped (it cannot show), and consecutive pixels only set, to the same
/// colour, merged into runs. The replay then writes the image once, in
/// memory order, instead of jumping between sectors.
#[derive(Debug, Default)]
pub(crate) struct Program {
    steps: Vec<Step>,
    /// The fixed colours, palette indices `0..fixed.len()`; cell `k` is
    /// index `fixed.len() + k`.
    fixed: Vec<[u8; 3]>,
    /// Number of cells of the plots it is for.
    cells: usize,
}

/// Appends the steps of one pixel whose operations are `base` (a `Set`)
/// then the blends `rest`: a lone `Set` extends the previous run when it
/// continues it with the same colour.
fn push_chain(steps: &mut Vec<Step>, at: u32, base: (u16, Mix, u32), rest: &[(u16, Mix, u32)]) {
    let colour = base.2;
    match steps.last_mut() {
        Some(Step::Run {
            at: run_at,
            len,
            colour: run_colour,
        }) if rest.is_empty() && *run_colour == colour && *run_at + *len == at => *len += 1,
        _ if rest.is_empty() => steps.push(Step::Run { at, len: 1, colour }),
        _ => steps.push(Step::Pixel {
            at,
            mix: Mix::Set,
            colour,
        }),
    }
    for &(_, mix, colour) in rest {
        steps.push(Step::Pixel { at, mix, colour });
    }
}

impl Program {
    /// Compiles `ops` (each with its paint, in drawing order) for images of
    /// `width` pixels a row and plots of `cells` cells; errors when an
    /// operation paints a cell beyond.
    ///
    /// Row by row, so that the memory used is that of the operations plus
    /// one row's pixels.
    pub(crate) fn compile(ops: &[(Op, Paint)], width: u32, cells: usize) -> Result<Self, String> {
        let w = width as usize;
        // Palette: fixed colours in order of first use, then the cells.
        let mut fixed: Vec<[u8; 3]> = Vec::new();
        let mut fixed_index: HashMap<[u8; 3], u32> = HashMap::new();
        let mut colours = Vec::with_capacity(ops.len());
        for (_, paint) in ops {
            colours.push(match *paint {
                Paint::Fixed(c) => *fixed_index.entry(c).or_insert_with(|| {
                    fixed.push(c);
                    fixed.len() as u32 - 1
                }),
                Paint::Cell(k) if usize::from(k) >= cells => {
                    return Err(format!("cell {k} painted, of {cells}"));
                }
                Paint::Cell(k) => u32::from(k),
            });
        }
        let n_fixed = fixed.len() as u32;
        for ((_, paint), c) in ops.iter().zip(&mut colours) {
            if let Paint::Cell(_) = paint {
                *c += n_fixed;
            }
        }
        // Each operation cut into row segments: columns `x0..x1`, pixels
        // left of `wide_end` blended with `Mix::BlendWide`.
        #[derive(Clone, Copy)]
        struct Seg {
            y: u16,
            x0: u16,
            x1: u16,
            wide_end: u16,
            mix: Mix,
            colour: u32,
        }
        let mut segs: Vec<Seg> = Vec::with_capacity(ops.len());
        for ((op, _), &colour) in ops.iter().zip(&colours) {
            match *op {
                Op::Pixel { at, a, .. } => {
                    let (y, x) = ((at as usize / w) as u16, (at as usize % w) as u16);
                    segs.push(Seg {
                        y,
                        x0: x,
                        x1: x + 1,
                        wide_end: x,
                        mix: if a >= 256 { Mix::Set } else { Mix::Blend(a) },
                        colour,
                    });
                }
                Op::Fill { x0, y0, x1, y1, .. } => segs.extend((y0..y1).map(|y| Seg {
                    y,
                    x0,
                    x1,
                    wide_end: x0,
                    mix: Mix::Set,
                    colour,
                })),
                Op::Blend {
                    x0, y0, x1, y1, a, ..
                } => {
                    let wide = 8 * ((x1 - x0 - 1) / 8);
                    segs.extend((y0..y1).map(|y| Seg {
                        y,
                        x0,
                        x1,
                        wide_end: x0 + wide,
                        mix: Mix::Blend(a),
                        colour,
                    }));
                }
            }
        }
        // Stable sort by row: each row keeps the drawing order.
        segs.sort_by_key(|s| s.y);
        let mut steps: Vec<Step> = Vec::new();
        let mut row: Vec<(u16, Mix, u32)> = Vec::new();
        let mut k = 0;
        while k < segs.len() {
            let y = segs[k].y;
            row.clear();
            while k < segs.len() && segs[k].y == y {
                let s = segs[k];
                for x in s.x0..s.x1 {
                    let mix = match s.mix {
                        Mix::Blend(a) if x < s.wide_end => Mix::BlendWide(a),
                        m => m,
                    };
                    row.push((x, mix, s.colour));
                }
                k += 1;
            }
            // Stable: each pixel keeps the drawing order.
            row.sort_by_key(|p| p.0);
            let mut i = 0;
            while i < row.len() {
                let x = row[i].0;
                let mut end = i;
                while end < row.len() && row[end].0 == x {
                    end += 1;
                }
                let at = (usize::from(y) * w + usize::from(x)) as u32;
                let mut chain = &row[i..end];
                // Everything before the last `Set` is painted over.
                if let Some(last) = chain.iter().rposition(|p| p.1 == Mix::Set) {
                    chain = &chain[last..];
                    // Blending a pixel with its own colour leaves it as it
                    // is: skip the blends of the base's colour after it.
                    let base = chain[0].2;
                    let same = chain[1..].iter().take_while(|p| p.2 == base).count();
                    push_chain(&mut steps, at, chain[0], &chain[1 + same..]);
                } else {
                    for &(_, mix, colour) in chain {
                        steps.push(Step::Pixel { at, mix, colour });
                    }
                }
                i = end;
            }
        }
        Ok(Self {
            steps,
            fixed,
            cells,
        })
    }

    /// Applies the program to an RGB buffer of the compiled width, cell `k`
    /// painted `cells[k]`. Errors unless `cells` has [`Self::cells`] colours
    /// or when the buffer is too small (a template of another plot).
    pub(crate) fn run(&self, buf: &mut [u8], cells: &[Rgb]) -> Result<(), String> {
        if cells.len() != self.cells {
            return Err(format!(
                "{} cell colours for a template of {} cells",
                cells.len(),
                self.cells
            ));
        }
        let end = self.steps.iter().map(|s| match *s {
            Step::Run { at, len, .. } => at as usize + len as usize,
            Step::Pixel { at, .. } => at as usize + 1,
        });
        if end.max().unwrap_or(0) * 3 > buf.len() {
            return Err(format!(
                "template larger than the image ({} bytes)",
                buf.len()
            ));
        }
        let palette: Vec<[u8; 3]> = self
            .fixed
            .iter()
            .copied()
            .chain(cells.iter().map(|c| [c.0, c.1, c.2]))
            .collect();
        // 16 pixels of each colour, for the runs.
        let blocks: Vec<[u8; BLOCK]> = palette
            .iter()
            .map(|c| {
                let mut b = [0u8; BLOCK];
                for p in b.chunks_exact_mut(3) {
                    p.copy_from_slice(c);
                }
                b
            })
            .collect();
        for step in &self.steps {
            match *step {
                Step::Run { at, len, colour } => {
                    let block = &blocks[colour as usize];
                    let (i, j) = (at as usize * 3, (at + len) as usize * 3);
                    let mut chunks = buf[i..j].chunks_exact_mut(BLOCK);
                    for c in &mut chunks {
                        if let Ok(c) = <&mut [u8; BLOCK]>::try_from(c) {
                            *c = *block;
                        }
                    }
                    let rest = chunks.into_remainder();
                    let n = rest.len();
                    rest.copy_from_slice(&block[..n]);
                }
                Step::Pixel { at, mix, colour } => {
                    let c = palette[colour as usize];
                    let i = at as usize * 3;
                    let p = &mut buf[i..i + 3];
                    match mix {
                        Mix::Set => p.copy_from_slice(&c),
                        Mix::Blend(a) => {
                            for (d, s) in p.iter_mut().zip(c) {
                                blend(d, s, a);
                            }
                        }
                        Mix::BlendWide(a) => {
                            let a = u32::from(a);
                            for (d, s) in p.iter_mut().zip(c) {
                                *d = ((u32::from(*d) * (256 - a) + u32::from(s) * a) >> 8) as u8;
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Number of steps (for tests and sizing).
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.steps.len()
    }
}

/// A plotters backend that records the operations `BitMapBackend<RGBPixel>`
/// would apply, instead of applying them. Its overrides are the bitmap
/// backend's (`draw_pixel`, `draw_line`, `draw_rect`); everything else
/// (paths, polygons, circles, text) is plotters' default rasterisation on top
/// of them, as for the bitmap backend.
pub(crate) struct Recorder {
    size: (u32, u32),
    log: Rc<RefCell<Vec<Op>>>,
}

impl Recorder {
    /// A recorder for an image of `size` pixels and the shared log it
    /// appends to.
    pub(crate) fn new(size: (u32, u32)) -> (Self, Rc<RefCell<Vec<Op>>>) {
        let log = Rc::new(RefCell::new(Vec::new()));
        (
            Self {
                size,
                log: Rc::clone(&log),
            },
            log,
        )
    }

    fn push(&self, op: Op) {
        self.log.borrow_mut().push(op);
    }

    /// `fill_rect_fast`: corners in any order, right and bottom exclusive.
    fn fill_rect(&self, a: BackendCoord, b: BackendCoord, rgb: (u8, u8, u8)) {
        if let Some((x0, y0, x1, y1)) = self.clip(a, b) {
            self.push(Op::Fill {
                x0,
                y0,
                x1,
                y1,
                rgb: [rgb.0, rgb.1, rgb.2],
            });
        }
    }

    /// `blend_rect_fast`.
    fn blend_rect(&self, a: BackendCoord, b: BackendCoord, rgb: (u8, u8, u8), alpha: f64) {
        let alpha = alpha.clamp(0.0, 1.0);
        if alpha <= 0.0 {
            return;
        }
        if let Some((x0, y0, x1, y1)) = self.clip(a, b) {
            self.push(Op::Blend {
                x0,
                y0,
                x1,
                y1,
                rgb: [rgb.0, rgb.1, rgb.2],
                a: (256.0 * alpha).floor() as u16,
            });
        }
    }

    /// `fill_vertical_line_fast`: column `x`, rows `ys` inclusive.
    fn fill_vline(&self, x: i32, ys: (i32, i32), rgb: (u8, u8, u8)) {
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        if x < 0 || x >= w {
            return;
        }
        let (y0, y1) = (ys.0.min(ys.1).max(0), ys.0.max(ys.1).min(h - 1));
        if y0 <= y1 {
            self.push(Op::Fill {
                x0: x as u16,
                y0: y0 as u16,
                x1: x as u16 + 1,
                y1: y1 as u16 + 1,
                rgb: [rgb.0, rgb.1, rgb.2],
            });
        }
    }

    /// The rectangle between two corners clipped as the bitmap backend does,
    /// `None` when empty.
    fn clip(&self, a: BackendCoord, b: BackendCoord) -> Option<(u16, u16, u16, u16)> {
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        let (x0, y0) = (a.0.min(b.0).max(0), a.1.min(b.1).max(0));
        let (x1, y1) = (a.0.max(b.0).min(w), a.1.max(b.1).min(h));
        (x0 < x1 && y0 < y1).then_some((x0 as u16, y0 as u16, x1 as u16, y1 as u16))
    }
}

impl DrawingBackend for Recorder {
    type ErrorType = Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Infallible>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Infallible>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if point.0 < 0
            || point.1 < 0
            || point.0 as u32 >= self.size.0
            || point.1 as u32 >= self.size.1
        {
            return Ok(());
        }
        let a = if color.alpha >= 1.0 - 1.0 / 256.0 {
            256
        } else if color.alpha <= 0.0 {
            return Ok(());
        } else {
            (color.alpha * 256.0).floor() as u16
        };
        if a > 0 {
            let (r, g, b) = color.rgb;
            self.push(Op::Pixel {
                at: point.1 as u32 * self.size.0 + point.0 as u32,
                rgb: [r, g, b],
                a,
            });
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let color = style.color();
        if (from.0 == to.0 || from.1 == to.1) && style.stroke_width() == 1 {
            if color.alpha >= 1.0 {
                if from.1 == to.1 {
                    self.fill_rect(from, (to.0 + 1, to.1 + 1), color.rgb);
                } else {
                    self.fill_vline(from.0, (from.1, to.1), color.rgb);
                }
            } else {
                self.blend_rect(from, (to.0 + 1, to.1 + 1), color.rgb, color.alpha);
            }
            return Ok(());
        }
        rasterizer::draw_line(self, from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let color = style.color();
        if fill {
            if color.alpha >= 1.0 {
                self.fill_rect(upper_left, bottom_right, color.rgb);
            } else {
                self.blend_rect(upper_left, bottom_right, color.rgb, color.alpha);
            }
            return Ok(());
        }
        rasterizer::draw_rect(self, upper_left, bottom_right, style, fill)
    }
}

/// Draws `phase` onto a fresh recorder of an image of `size` pixels and
/// returns the operations it recorded, in drawing order.
pub(crate) fn record(
    size: (u32, u32),
    phase: impl FnOnce(
        &DrawingArea<Recorder, plotters::coord::Shift>,
    ) -> Result<(), plotters::prelude::DrawingAreaErrorKind<Infallible>>,
) -> Result<Vec<Op>, String> {
    let (rec, log) = Recorder::new(size);
    let root = rec.into_drawing_area();
    phase(&root).map_err(|e| e.to_string())?;
    drop(root);
    Ok(Rc::try_unwrap(log)
        .map(RefCell::into_inner)
        .unwrap_or_else(|shared| shared.borrow().clone()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::BitMapBackend;
    use plotters::style::{Color, RGBColor, ShapeStyle};

    /// Shapes exercising every path of the bitmap backend: pixels of any
    /// alpha, axis-aligned lines (fast paths), blended and filled rectangles
    /// of many widths (the 8-pixel blocks and the rest), shapes clipped at
    /// the edges, slanted anti-aliased lines and polygons.
    fn shapes<DB: DrawingBackend>(
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), plotters::prelude::DrawingAreaErrorKind<DB::ErrorType>> {
        use plotters::prelude::{Circle, PathElement, Polygon, Rectangle};
        let colours = [
            RGBColor(200, 30, 40),
            RGBColor(10, 220, 90),
            RGBColor(128, 128, 128),
        ];
        for (k, c) in colours.iter().enumerate() {
            let k = k as i32;
            for (w, alpha) in [
                (1, 1.0),
                (3, 0.55),
                (8, 0.8),
                (9, 0.3),
                (17, 0.999),
                (23, 0.002),
                (40, 0.5),
            ] {
                let y = 2 + 4 * k + w % 5;
                root.draw(&Rectangle::new(
                    [(w - 5, y), (w - 5 + w, y + 3)],
                    c.mix(alpha).filled(),
                ))?;
            }
            root.draw(&PathElement::new(
                vec![(0, 30 + k), (66, 30 + k), (66, 2), (40 + k, 2), (3, 39)],
                ShapeStyle::from(&c.mix(0.55)).stroke_width(1),
            ))?;
            root.draw(&PathElement::new(
                vec![(70, 39 - k), (-4, 10 + k), (20, 0), (20, 50)],
                ShapeStyle::from(c).stroke_width(1),
            ))?;
            root.draw(&PathElement::new(
                vec![(3, 3 + k), (60, 35), (12, 40)],
                ShapeStyle::from(c).stroke_width(2),
            ))?;
            root.draw(&Polygon::new(
                vec![(5 + k, 5), (60, 12 + k), (30, 45)],
                c.mix(if k == 1 { 1.0 } else { 0.4 }).filled(),
            ))?;
            root.draw(&Rectangle::new(
                [(10, 10 + k), (50, 20 + k)],
                ShapeStyle::from(c).stroke_width(1),
            ))?;
            root.draw(&Circle::new((30 + 5 * k, 20), 4, c.filled()))?;
        }
        Ok(())
    }

    #[test]
    fn replay_matches_the_bitmap_backend() {
        let size = (67u32, 41u32);
        let mut direct = vec![255u8; (size.0 * size.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut direct, size).into_drawing_area();
            shapes(&root).unwrap();
            root.present().unwrap();
        }
        let ops = record(size, shapes).unwrap();
        assert!(ops.iter().any(|o| matches!(o, Op::Blend { .. })));
        assert!(ops.iter().any(|o| matches!(o, Op::Fill { .. })));
        assert!(
            ops.iter()
                .any(|o| matches!(o, Op::Pixel { a, .. } if *a < 256))
        );
        let mut replayed = vec![255u8; direct.len()];
        replay(&ops, &mut replayed, size.0, None);
        assert_eq!(replayed, direct);
    }

    #[test]
    fn compiled_program_is_the_plain_replay() {
        // The shapes' operations cut into three "cells" repainted in new
        // colours, and a fixed part, over an image that is not white (as
        // after the title): the compiled program (sorted, pruned, merged)
        // gives the bytes of replaying every operation in order.
        let size = (67u32, 41u32);
        let ops = record(size, shapes).unwrap();
        let cuts = [
            0,
            ops.len() / 4,
            ops.len() / 2,
            3 * ops.len() / 4,
            ops.len(),
        ];
        let cells = [Rgb(250, 10, 10), Rgb(3, 4, 5), Rgb(128, 128, 128)];
        let base: Vec<u8> = (0..size.0 * size.1 * 3)
            .map(|i| (i * 37 % 251) as u8)
            .collect();
        let mut expected = base.clone();
        let mut painted = Vec::new();
        for k in 0..4 {
            let part = &ops[cuts[k]..cuts[k + 1]];
            let colour = cells.get(k).copied();
            replay(part, &mut expected, size.0, colour);
            painted.extend(part.iter().map(|&op| {
                let paint = match (op, colour) {
                    (_, Some(_)) => Paint::Cell(k as u16),
                    (
                        Op::Pixel { rgb, .. } | Op::Fill { rgb, .. } | Op::Blend { rgb, .. },
                        None,
                    ) => Paint::Fixed(rgb),
                };
                (op, paint)
            }));
        }
        let program = Program::compile(&painted, size.0, cells.len()).unwrap();
        assert!(program.len() < ops.len() * 4, "{} steps", program.len());
        let mut got = base.clone();
        program.run(&mut got, &cells).unwrap();
        assert_eq!(got, expected);
        // Colours for the wrong number of cells, or a cell beyond the
        // plot's, are refused.
        assert!(program.run(&mut got, &cells[..2]).is_err());
        assert!(Program::compile(&painted, size.0, 2).is_err());
    }

    #[test]
    fn blends_round_as_the_bitmap_backend() {
        // 255 towards 0 at a = 204: the pixel blend rounds towards the old
        // value (52), the 8-pixel-block formula down (51).
        let mut p = 255u8;
        blend(&mut p, 0, 204);
        assert_eq!(p, 52);
        let mut buf = vec![255u8; 10 * 3];
        apply(
            &Op::Blend {
                x0: 0,
                y0: 0,
                x1: 10,
                y1: 1,
                rgb: [0, 0, 0],
                a: 204,
            },
            &mut buf,
            10,
            None,
        );
        assert_eq!(&buf[..3], &[51, 51, 51]);
        assert_eq!(&buf[27..], &[52, 52, 52]);
    }
}
