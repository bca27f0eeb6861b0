//! The static layers of operability polars: drawn once per study, replayed
//! into every PNG and SVG of the study.
//!
//! Why: the polars of one study (140 in the default `mii-sweep` study) differ
//! only in their title, the colours of their cells and whether a "no data"
//! swatch is drawn. The subtitle, the cell geometry, the grid, the heading and
//! speed labels, the caption and the colour bar are the same, and rasterising
//! their text and outlines was most of the cost of a PNG.
//!
//! - PNG: the static phases are drawn once onto a [`Recorder`], a plotters
//!   backend that keeps every raster operation (one pixel, a filled or a
//!   blended rectangle) exactly as `BitMapBackend<RGBPixel>` would apply it,
//!   with the same rounding. The cells are recorded too, each sector's
//!   operations apart, so that they can be replayed in any colours (their
//!   geometry and coverage do not depend on the colour: every cell colour is
//!   opaque). The operations are compiled into a [`Program`] that writes the
//!   image once in memory order. A PNG is then: white, the title drawn by
//!   plotters, the program (subtitle, cells in this plot's colours,
//!   overlay), and the "no data" swatch drawn by plotters: the order of the
//!   direct drawing, so the pixels are the same bytes (tested against
//!   plotters' `BitMapBackend`). While one thread records a template, the
//!   others draw their plots directly rather than wait.
//! - SVG: the elements of each cell, with its colour left open, and of the
//!   overlay are rendered once by plotters' SVG backend and spliced between
//!   the per-plot elements, which is what the backend writes for a direct
//!   drawing (tested, byte for byte).
//!
//! The renderings and file writers of [`PolarPlot`] are here, on top of the
//! templates; the plot itself (spec, geometry, drawing phases, the direct
//! rendering) is in `polar`, which does not know this module. The generic
//! parts (the recording backend and the SVG splicing) are in `raster_record`
//! and `svg_record`.
//!
//! Templates live in a small process-wide cache ([`CACHE_SLOTS`] entries,
//! least recently used dropped) keyed by everything the static phases depend
//! on. A template is built by the first plot that needs it; the output never
//! depends on whether the cache hit, on the order of plots, or on threads.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use plotters::prelude::{BitMapBackend, IntoDrawingArea};
use plotters::style::WHITE;

use crate::atomic::{Durability, write_bytes_atomic};
use crate::error::{Error, Result as CrateResult};

use crate::polar::{Colormap, PolarPlot, PolarValues};
use crate::raster_record::{Op, Paint, Program, Recorder, record};
use crate::render::{Rgb, drawing_error, encode_png, ensure_font, write_rendered};
use crate::svg_record::{SENTINELS, SVG_CLOSE, SvgCell, svg_phase};

/// How many study templates are kept (one per distinct set of axes, legend
/// and subtitle); the default study's template is about 1 MB of compiled
/// operations and 0.1 MB of SVG text.
pub(crate) const CACHE_SLOTS: usize = 4;

/// Everything the static phases of a polar depend on (floats by their bits).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct StaticKey {
    pub(crate) size_px: (u32, u32),
    pub(crate) headings_bits: Vec<u64>,
    pub(crate) speeds_bits: Vec<u64>,
    pub(crate) symmetric: bool,
    pub(crate) subtitle: String,
    pub(crate) legend_title: String,
    pub(crate) legend: LegendKey,
}

/// The legend's static content.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum LegendKey {
    /// Colour bar: the range used (bits) and the map.
    Continuous {
        range_bits: (u64, u64),
        colormap: Colormap,
    },
    /// Swatches: label and colour of each category.
    Categorical(Vec<(String, Rgb)>),
}

/// The recorded raster layers of a template: subtitle, cells and overlay
/// (everything between the title and the "no data" swatch), compiled.
#[derive(Debug)]
pub(crate) struct PngLayers {
    /// The compiled operations.
    pub(crate) program: Program,
}

/// The static SVG elements of a template.
#[derive(Debug)]
pub(crate) struct SvgLayers {
    /// The document's opening tag, as the SVG backend writes it.
    pub(crate) head: String,
    /// The elements of each cell with its colour left open; `None` when the
    /// backend's output could not be split that way (the cells are then
    /// drawn by plotters for every plot).
    pub(crate) cells: Option<Vec<SvgCell>>,
    /// The elements of everything between the cells and the swatch.
    pub(crate) overlay: String,
}

/// What is shared by the polars of one key; each part built on first use.
#[derive(Debug)]
pub(crate) struct Template {
    key: StaticKey,
    png: OnceLock<Result<PngLayers, String>>,
    /// Some thread has started recording `png`.
    png_claimed: AtomicBool,
    svg: OnceLock<Result<SvgLayers, String>>,
}

impl Template {
    /// The raster layers, recorded from `plot` (whose key is this
    /// template's) by the first caller; `None` while another thread records
    /// them (about 25 ms for the default study's polar), so that the caller
    /// can draw its plot directly (same pixels) instead of waiting.
    pub(crate) fn png(&self, plot: &PolarPlot) -> Option<Result<&PngLayers, String>> {
        fn ready(l: &Result<PngLayers, String>) -> Result<&PngLayers, String> {
            l.as_ref().map_err(Clone::clone)
        }
        if let Some(l) = self.png.get() {
            return Some(ready(l));
        }
        if self.png_claimed.swap(true, Ordering::AcqRel) {
            return self.png.get().map(ready);
        }
        Some(ready(self.png.get_or_init(|| record_png(plot))))
    }

    /// The SVG layers, rendered from `plot` the first time.
    pub(crate) fn svg(&self, plot: &PolarPlot) -> Result<&SvgLayers, String> {
        self.svg
            .get_or_init(|| render_svg_layers(plot))
            .as_ref()
            .map_err(Clone::clone)
    }
}

/// A bounded list of templates, most recently used last.
#[derive(Debug, Default)]
pub(crate) struct Cache {
    slots: Mutex<Vec<Arc<Template>>>,
}

impl Cache {
    /// An empty cache.
    pub(crate) const fn new() -> Self {
        Self {
            slots: Mutex::new(Vec::new()),
        }
    }

    /// The template of `key`, from the cache or new (then cached, dropping
    /// the least recently used beyond [`CACHE_SLOTS`]).
    pub(crate) fn get(&self, key: StaticKey) -> Arc<Template> {
        // Each change below is one push or remove, so a panic elsewhere
        // while the lock was held cannot leave the list inconsistent: a
        // poisoned lock is used as is.
        let mut slots = self.slots.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = slots.iter().position(|t| t.key == key) {
            let t = slots.remove(k);
            slots.push(Arc::clone(&t));
            return t;
        }
        let t = Arc::new(Template {
            key,
            png: OnceLock::new(),
            png_claimed: AtomicBool::new(false),
            svg: OnceLock::new(),
        });
        if slots.len() >= CACHE_SLOTS {
            slots.remove(0);
        }
        slots.push(Arc::clone(&t));
        t
    }
}

/// The process-wide template cache.
pub(crate) static CACHE: Cache = Cache::new();

fn record_png(plot: &PolarPlot) -> Result<PngLayers, String> {
    let size = plot.spec().size_px;
    let fixed = |op: Op| {
        let rgb = match op {
            Op::Pixel { rgb, .. } | Op::Fill { rgb, .. } | Op::Blend { rgb, .. } => rgb,
        };
        (op, Paint::Fixed(rgb))
    };
    let mut painted: Vec<(Op, Paint)> = record(size, |root| plot.draw_subtitle(root))?
        .into_iter()
        .map(fixed)
        .collect();
    let (rec, log) = Recorder::new(size);
    let root = rec.into_drawing_area();
    let mut n_cells = 0u16;
    let mut failed = false;
    plot.draw_cells(&root, || {
        painted.extend(
            log.borrow_mut()
                .drain(..)
                .map(|op| (op, Paint::Cell(n_cells))),
        );
        failed |= n_cells == u16::MAX;
        n_cells = n_cells.saturating_add(1);
    })
    .map_err(|e| e.to_string())?;
    drop(root);
    if failed {
        return Err(format!("more than {} cells cannot be cached", u16::MAX));
    }
    painted.extend(
        record(size, |root| plot.draw_overlay(root))?
            .into_iter()
            .map(fixed),
    );
    Ok(PngLayers {
        program: Program::compile(&painted, size.0, usize::from(n_cells))?,
    })
}

fn render_svg_layers(plot: &PolarPlot) -> Result<SvgLayers, String> {
    let size = plot.spec().size_px;
    let (head, overlay) = svg_phase(size, |root| plot.draw_overlay(root))?;
    let mut cells = Some(Vec::with_capacity(plot.sectors().len()));
    for s in plot.sectors() {
        let (_, a) = svg_phase(size, |root| plot.draw_sector(root, s, SENTINELS.0))?;
        let (_, b) = svg_phase(size, |root| plot.draw_sector(root, s, SENTINELS.1))?;
        match (SvgCell::split(&a, &b), cells.as_mut()) {
            (Some(cell), Some(v)) => v.push(cell),
            _ => {
                cells = None;
                break;
            }
        }
    }
    Ok(SvgLayers {
        head,
        cells,
        overlay,
    })
}

/// The outputs of a polar: rendered through its study's template.
impl PolarPlot {
    /// The plot as an SVG document (text as `<text>` elements).
    ///
    /// The cells' elements (with this plot's colours put in) and everything
    /// drawn over them (grid, labels, caption, legend) come from a
    /// process-wide cache of study templates (module `polar_cache`), shared
    /// by the polars with the same axes, subtitle and legend; only the title
    /// and the "no data" swatch are drawn for each plot. The document is the
    /// same bytes as [`Self::render_svg_uncached`].
    pub fn render_svg(&self) -> CrateResult<String> {
        ensure_font(&self.spec().title)?;
        let fail = |reason: String| Error::Drawing {
            plot: self.spec().title.clone(),
            reason,
        };
        let template = CACHE.get(self.static_key());
        let layers = template.svg(self).map_err(fail)?;
        let (head, title) = svg_phase(self.spec().size_px, |root| {
            root.fill(&WHITE)?;
            self.draw_title(root)?;
            self.draw_subtitle(root)
        })
        .map_err(fail)?;
        if head != layers.head {
            return Err(fail(format!(
                "SVG opening tag {head:?} differs from the template's {:?}",
                layers.head
            )));
        }
        let cells = match &layers.cells {
            Some(cells) if cells.len() == self.sectors().len() => {
                let mut out = String::with_capacity(cells.iter().map(|c| c.len()).sum());
                for (c, s) in cells.iter().zip(self.sectors()) {
                    c.write(&mut out, s.fill);
                }
                out
            }
            _ => {
                svg_phase(self.spec().size_px, |root| self.draw_cells(root, || {}))
                    .map_err(fail)?
                    .1
            }
        };
        let (_, missing) =
            svg_phase(self.spec().size_px, |root| self.draw_missing(root)).map_err(fail)?;
        let mut out = String::with_capacity(
            head.len()
                + title.len()
                + cells.len()
                + layers.overlay.len()
                + missing.len()
                + SVG_CLOSE.len(),
        );
        for part in [&head, &title, &cells, &layers.overlay, &missing] {
            out.push_str(part);
        }
        out.push_str(SVG_CLOSE);
        Ok(out)
    }

    /// The plot as a PNG image (text rasterised with the embedded font).
    ///
    /// The subtitle, the cells (in this plot's colours) and everything
    /// drawn over them are replayed from the study template cache (module
    /// `polar_cache`), recorded by the first polar of the study; only the
    /// title and the "no data" swatch are drawn for each plot. While another
    /// thread records the template the plot is drawn directly. Either way the
    /// bytes are those of [`Self::render_png_uncached`].
    pub fn render_png(&self) -> CrateResult<Vec<u8>> {
        ensure_font(&self.spec().title)?;
        let title = self.spec().title.as_str();
        let fail = |reason: String| Error::Drawing {
            plot: title.to_string(),
            reason,
        };
        let template = CACHE.get(self.static_key());
        let Some(layers) = template.png(self) else {
            // Another thread is recording the template: draw directly.
            return self.render_png_uncached();
        };
        let layers = layers.map_err(fail)?;
        let (w, h) = self.spec().size_px;
        // White, as `root.fill(&WHITE)` leaves it.
        let mut rgb = vec![255u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw_title(&root).map_err(drawing_error(title))?;
            root.present().map_err(drawing_error(title))?;
        }
        let fills: Vec<Rgb> = self.sectors().iter().map(|s| s.fill).collect();
        layers.program.run(&mut rgb, &fills).map_err(fail)?;
        if self.has_missing() {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw_missing(&root).map_err(drawing_error(title))?;
            root.present().map_err(drawing_error(title))?;
        }
        encode_png(&rgb, w, h).map_err(fail)
    }

    /// Writes the SVG to `path`, atomically.
    pub fn write_svg(&self, path: &Path) -> CrateResult<()> {
        write_bytes_atomic(path, self.render_svg()?.as_bytes())
    }

    /// Writes the PNG to `path`, atomically.
    pub fn write_png(&self, path: &Path) -> CrateResult<()> {
        write_bytes_atomic(path, &self.render_png()?)
    }

    /// Writes `<stem>.png` and `<stem>.svg` (same drawing), each atomically;
    /// e.g. `stem = plots/bridge_limiting_hs`.
    pub fn write_png_and_svg(&self, stem: &Path) -> CrateResult<()> {
        self.write_png_and_svg_with(stem, Durability::Synced)
    }

    /// [`Self::write_png_and_svg`] with the given durability
    /// ([`Durability::Staged`] inside a folder that is
    /// published as a whole).
    pub fn write_png_and_svg_with(&self, stem: &Path, durability: Durability) -> CrateResult<()> {
        write_rendered(stem, &self.render_svg()?, &self.render_png()?, durability)
    }

    /// Everything the static drawing phases depend on.
    pub(crate) fn static_key(&self) -> StaticKey {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect();
        StaticKey {
            size_px: self.spec().size_px,
            headings_bits: bits(&self.spec().headings_deg),
            speeds_bits: bits(&self.spec().speeds_kn),
            symmetric: self.spec().symmetric,
            subtitle: self.spec().subtitle.clone(),
            legend_title: self.spec().legend_title.clone(),
            legend: match &self.spec().values {
                PolarValues::Continuous { colormap, .. } => LegendKey::Continuous {
                    range_bits: (self.range().0.to_bits(), self.range().1.to_bits()),
                    colormap: *colormap,
                },
                PolarValues::Categorical { categories, .. } => LegendKey::Categorical(
                    categories
                        .iter()
                        .map(|c| (c.label.clone(), c.colour))
                        .collect(),
                ),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polar::tests::spec;
    use crate::polar::{Category, PolarSpec};

    /// Decoded RGB pixels of a PNG.
    fn pixels(png: &[u8]) -> (u32, u32, Vec<u8>) {
        let img = testkit::png::Image::decode(png);
        assert_eq!(img.channels, 3, "an RGB PNG");
        (img.width, img.height, img.rgb)
    }

    /// Specs covering every phase: continuous with and without missing cells,
    /// symmetric, categorical with and without missing cells, no subtitle, a
    /// legend title that must shrink, another image size, a single speed.
    fn variety() -> Vec<PolarSpec> {
        let mut out = vec![spec()];
        let mut s = spec();
        if let PolarValues::Continuous { cells, range, .. } = &mut s.values {
            cells[3] = None;
            cells[77] = None;
            *range = Some((0.0, 8.0));
        }
        s.subtitle.clear();
        s.legend_title = "A rather long legend title that must shrink (m)".into();
        out.push(s);
        let headings: Vec<f64> = (0..=12).map(|k| 15.0 * f64::from(k)).collect();
        let speeds = vec![0.0, 12.0, 24.0];
        let n = headings.len() * speeds.len();
        out.push(PolarSpec {
            title: "Symmetric, pass/fail".into(),
            subtitle: "flight deck".into(),
            headings_deg: headings.clone(),
            speeds_kn: speeds.clone(),
            values: PolarValues::Categorical {
                cells: (0..n).map(|k| (k % 7 != 3).then_some(k % 2)).collect(),
                categories: Category::pass_fail(),
            },
            legend_title: "Verdict".into(),
            symmetric: true,
            size_px: (640, 520),
        });
        out.push(PolarSpec {
            title: "Symmetric, continuous, one speed".into(),
            headings_deg: headings.clone(),
            speeds_kn: vec![15.0],
            values: PolarValues::Continuous {
                cells: (0..headings.len()).map(|k| Some(k as f64)).collect(),
                range: None,
                colormap: Colormap::Viridis,
            },
            legend_title: "Index".into(),
            symmetric: true,
            ..PolarSpec::default()
        });
        out.push(PolarSpec {
            title: "Categorical, all present".into(),
            headings_deg: headings,
            speeds_kn: speeds,
            values: PolarValues::Categorical {
                cells: (0..n).map(|k| Some(k % 2)).collect(),
                categories: Category::pass_fail(),
            },
            legend_title: "Verdict".into(),
            symmetric: true,
            ..PolarSpec::default()
        });
        out
    }

    #[test]
    fn cached_rendering_is_the_direct_rendering() {
        for s in variety() {
            let p = PolarPlot::new(s).unwrap();
            let title = &p.spec().title;
            let direct_png = p.render_png_uncached().unwrap();
            let direct_svg = p.render_svg_uncached().unwrap();
            let template = CACHE.get(p.static_key());
            let layers = template.svg(&p).unwrap();
            assert!(layers.cells.is_some(), "{title}: SVG cells not templated");
            // No other test draws this spec: this call records the raster
            // template, the renderings below replay it.
            assert!(matches!(template.png(&p), Some(Ok(_))), "{title}");
            // First call builds the template, the second replays it.
            for pass in 0..2 {
                let (w, h, px) = pixels(&p.render_png().unwrap());
                let (dw, dh, dpx) = pixels(&direct_png);
                assert_eq!((w, h), (dw, dh), "{title}");
                let differing = px
                    .chunks(3)
                    .zip(dpx.chunks(3))
                    .filter(|(a, b)| a != b)
                    .count();
                assert_eq!(differing, 0, "{title}, pass {pass}: pixels differ");
                assert_eq!(p.render_svg().unwrap(), direct_svg, "{title}, pass {pass}");
            }
        }
    }

    #[test]
    fn polars_sharing_a_template_keep_their_own_title_and_cells() {
        // Same axes and legend, different titles, values and missing cells:
        // one template, each plot equal to its own direct rendering.
        let plots: Vec<PolarPlot> = (0..4)
            .map(|k| {
                let mut s = spec();
                s.title = format!("Station {k}: limiting Hs");
                if let PolarValues::Continuous { cells, range, .. } = &mut s.values {
                    *range = Some((0.0, 9.0));
                    for (i, c) in cells.iter_mut().enumerate() {
                        *c = if (i + k) % 11 == 0 && k % 2 == 1 {
                            None
                        } else {
                            Some(((i * (k + 3)) % 9) as f64)
                        };
                    }
                }
                PolarPlot::new(s).unwrap()
            })
            .collect();
        let keys: Vec<StaticKey> = plots.iter().map(PolarPlot::static_key).collect();
        assert!(keys.windows(2).all(|k| k[0] == k[1]));
        // Rendered from several threads at once, in a different order each.
        let rendered: Vec<Vec<(Vec<u8>, String)>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..3)
                .map(|t| {
                    let plots = &plots;
                    scope.spawn(move || {
                        (0..plots.len())
                            .map(|i| {
                                let p = &plots[(i + t) % plots.len()];
                                (p.render_png().unwrap(), p.render_svg().unwrap())
                            })
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (t, run) in rendered.iter().enumerate() {
            for (i, (png, svg)) in run.iter().enumerate() {
                let p = &plots[(i + t) % plots.len()];
                assert_eq!(
                    png,
                    &rendered[0][(i + t) % plots.len()].0,
                    "PNG bytes, thread {t}"
                );
                assert_eq!(pixels(png), pixels(&p.render_png_uncached().unwrap()));
                assert_eq!(svg, &p.render_svg_uncached().unwrap());
                assert!(svg.contains(&p.spec().title));
            }
        }
    }

    #[test]
    fn the_cache_keeps_the_most_recent_keys() {
        let key = |n: usize| StaticKey {
            size_px: (300, 300),
            headings_bits: vec![0],
            speeds_bits: vec![1.0f64.to_bits()],
            symmetric: false,
            subtitle: format!("cache test {n}"),
            legend_title: String::new(),
            legend: LegendKey::Categorical(vec![]),
        };
        let cache = Cache::new();
        let held: Vec<Arc<Template>> = (0..CACHE_SLOTS).map(|n| cache.get(key(n))).collect();
        // Full: every key hits. Touching key 0 makes key 1 the oldest.
        for (n, t) in held.iter().enumerate() {
            assert!(Arc::ptr_eq(t, &cache.get(key(n))), "key {n}");
        }
        assert!(Arc::ptr_eq(&held[0], &cache.get(key(0))));
        // A new key pushes out key 1 (least recently used), not key 0.
        cache.get(key(CACHE_SLOTS));
        assert!(Arc::ptr_eq(&held[0], &cache.get(key(0))));
        assert!(!Arc::ptr_eq(&held[1], &cache.get(key(1))));
    }
}
