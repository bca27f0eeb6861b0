//! PDStrip's section offset file (the hull geometry of Söding's strip
//! program PDStrip), read into the toolkit's [`Hull`].
//!
//! # The format (PDStrip manual, "Input data contained in the section offset file")
//!
//! Fortran list-directed input (`read(9,*)`): values separated by blanks or
//! commas, `r*v` for `r` repetitions of `v`, logicals `T`/`F` (or
//! `.true.`/`.false.`); each read starts on a new line, may continue over
//! the following lines, and the rest of its last line is ignored (room for
//! a remark). The reads:
//!
//! 1. `ns sym T`: the number of sections, `sym` (`T`: every section is
//!    symmetric to `y = 0` and only its port half is given, from the keel
//!    on the centreline, `y = 0`, up to the waterline; `F`: whole sections
//!    from the starboard waterline to the port waterline), and `T` the
//!    reference draught (> 0; PDStrip scales its frequencies with it, not
//!    read further here);
//! 2. for each section, aft to forward: `xs nk ngap gap(1:ngap)`: the
//!    section's x, its number of offset points, the number of gaps in its
//!    contour (0 for a simply connected section) and the points after which
//!    a gap begins;
//! 3. then `y(1:nk) z(1:nk)`: all the y coordinates, then all the z
//!    coordinates.
//!
//! PDStrip's input frame: x forward, y to port, z up, from an origin `K`
//! (its manual recommends the keel at the midship section). The waterline
//! height `zwl` is not in this file (it is in `pdstrip.inp`); PDStrip
//! requires the last point of every section that pierces the waterline to
//! lie at `z = zwl` (within 0.001), and so `zwl` is read here from those
//! last points.
//!
//! # Conversion to the toolkit's hull frame
//!
//! x is kept (the same origin as the hull file's other positions: the
//! hull file's `cog` and PDStrip's mass data are from the same `K`), y is
//! kept (port, `>= 0`), and `z_toolkit = z_pdstrip - zwl` (up from the
//! waterline). The last point of each section is put on the waterline
//! exactly (it lies within 1 mm of it). The sections then go through
//! [`Hull::new`] as the toolkit's CSV does.
//!
//! # Read, and refused
//!
//! Read: `sym = T` files of simply connected sections (`ngap = 0`) whose
//! first point is on the centreline and whose last point is on the
//! waterline; a section of zero breadth (every `y` below 1 mm: a stem or
//! stern line) passes as given. Refused, naming the file and line: `sym =
//! F` (asymmetric or whole sections), gaps (sections of several pieces,
//! e.g. twin hulls), a fully submerged section (a contour closing on the
//! centreline below the waterline), last points at different heights (no
//! one waterline), a first `y` off the centreline, counts that are not
//! whole numbers, values that are not numbers, a file ending early.

use super::hull::{Hull, RawSection};
use crate::error::{Error, Result};
use std::path::Path;

/// PDStrip's tolerance on the waterline height of the last points, and
/// on a centreline `y`, m.
const PDSTRIP_TOL: f64 = 1e-3;

/// The values of a list-directed file, read statement by statement.
struct ListReader<'a> {
    label: &'a str,
    lines: Vec<&'a str>,
    /// The next line a statement starts on (0-based).
    next_line: usize,
}

/// One read statement: values from consecutive lines.
struct Statement<'r, 'a> {
    reader: &'r mut ListReader<'a>,
    /// Values not yet taken from the current line, with the line (1-based).
    pending: std::collections::VecDeque<(String, usize)>,
    what: String,
}

impl<'a> ListReader<'a> {
    fn new(text: &'a str, label: &'a str) -> Self {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        Self {
            label,
            lines: text.lines().collect(),
            next_line: 0,
        }
    }

    /// Start a read statement (`what` names it in errors).
    fn statement<'r>(&'r mut self, what: impl Into<String>) -> Statement<'r, 'a> {
        Statement {
            reader: self,
            pending: std::collections::VecDeque::new(),
            what: what.into(),
        }
    }

    fn err(&self, line: usize, msg: impl Into<String>) -> Error {
        Error::parse(self.label, line, msg)
    }

    /// The raw items of line `i` (0-based), with its number (1-based):
    /// checked and expanded only when read, so that a remark after a
    /// read's last value may hold anything.
    fn items_of(&self, i: usize) -> Vec<(String, usize)> {
        self.lines[i]
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .map(|t| (t.to_string(), i + 1))
            .collect()
    }
}

impl Statement<'_, '_> {
    /// The next value, continuing on the next lines when the current one
    /// is used up.
    fn next(&mut self) -> Result<(String, usize)> {
        while self.pending.is_empty() {
            let r = &mut *self.reader;
            if r.next_line >= r.lines.len() {
                let last = r.lines.len().max(1);
                return Err(r.err(last, format!("the file ends while reading {}", self.what)));
            }
            let items = r.items_of(r.next_line);
            r.next_line += 1;
            self.pending.extend(items);
        }
        let (tok, ln) = self.pending.pop_front().expect("not empty");
        if tok.starts_with('/') {
            return Err(self.reader.err(
                ln,
                format!(
                    "`/` (end of the values of a read) while reading {}: not supported, give \
                     every value",
                    self.what
                ),
            ));
        }
        let Some((r, v)) = tok.split_once('*') else {
            return Ok((tok, ln));
        };
        let n: usize = r.parse().ok().filter(|&n| n > 0).ok_or_else(|| {
            self.reader.err(
                ln,
                format!("`{tok}`: expected a repetition `r*value` (r >= 1)"),
            )
        })?;
        if v.is_empty() {
            return Err(self.reader.err(
                ln,
                format!("`{tok}`: null values (`r*`) are not supported: give every value"),
            ));
        }
        for _ in 1..n {
            self.pending.push_front((v.to_string(), ln));
        }
        Ok((v.to_string(), ln))
    }

    fn real(&mut self, name: &str) -> Result<(f64, usize)> {
        let (t, ln) = self.next()?;
        // Fortran's double-precision exponent letter.
        let v = t.replace(['d', 'D'], "e").parse::<f64>().ok();
        match v {
            Some(v) if v.is_finite() => Ok((v, ln)),
            _ => Err(self.reader.err(
                ln,
                format!("{name} = `{t}` ({}): expected a number", self.what),
            )),
        }
    }

    fn count(&mut self, name: &str) -> Result<(usize, usize)> {
        let (t, ln) = self.next()?;
        t.parse::<usize>().map(|n| (n, ln)).map_err(|_| {
            self.reader.err(
                ln,
                format!(
                    "{name} = `{t}` ({}): expected a whole number >= 0",
                    self.what
                ),
            )
        })
    }

    fn logical(&mut self, name: &str) -> Result<(bool, usize)> {
        let (t, ln) = self.next()?;
        let l = t.to_ascii_lowercase();
        match l.trim_start_matches('.').chars().next() {
            Some('t') => Ok((true, ln)),
            Some('f') => Ok((false, ln)),
            _ => Err(self.reader.err(
                ln,
                format!("{name} = `{t}` ({}): expected a logical, T or F", self.what),
            )),
        }
    }
}

/// One section as read: x, its first line, and the points `(y, z, line of
/// y, line of z)` in PDStrip's frame.
struct PdSection {
    x: f64,
    line: usize,
    points: Vec<(f64, f64, usize, usize)>,
}

/// Read PDStrip offset-file text (module docs) into raw sections in the
/// toolkit's frame, labelled `1`, `2`, ... (the section numbers, aft to
/// forward), their points `1` .. `nk`; `label` names the file in errors.
/// Also returns PDStrip's waterline height `zwl` (m, in its frame) found
/// from the last points.
pub fn parse_pdstrip_sections(text: &str, label: &str) -> Result<(Vec<RawSection>, f64)> {
    let mut rd = ListReader::new(text, label);
    let (ns, sym) = {
        let mut st = rd.statement("the first line (ns sym T)");
        let (ns, ln) = st.count("ns (number of sections)")?;
        let (sym, sl) = st.logical("sym")?;
        let (t, tl) = st.real("T (reference draught)")?;
        if ns == 0 {
            return Err(st.reader.err(ln, "ns = 0: expected at least one section"));
        }
        if !sym {
            return Err(st.reader.err(
                sl,
                "sym = F (whole sections from the starboard to the port waterline: \
                 asymmetric, heeled, or both sides given) is not supported: only hulls \
                 symmetric to y = 0, described by port half-sections (sym = T)",
            ));
        }
        if t <= 0.0 {
            return Err(st
                .reader
                .err(tl, format!("T = {t}: the reference draught must be > 0")));
        }
        (ns, sym)
    };
    debug_assert!(sym);
    let mut secs = Vec::with_capacity(ns.min(10_000));
    for k in 1..=ns {
        let (x, line, nk) = {
            let mut st = rd.statement(format!("section {k}'s line `xs nk ngap gap(1:ngap)`"));
            let (x, line) = st.real("xs")?;
            let (nk, nl) = st.count("nk (number of offset points)")?;
            let (ngap, gl) = st.count("ngap (number of gaps)")?;
            if nk == 0 {
                return Err(st
                    .reader
                    .err(nl, format!("section {k}: nk = 0: expected offset points")));
            }
            if ngap > 0 {
                return Err(st.reader.err(
                    gl,
                    format!(
                        "section {k} at x = {x}: ngap = {ngap}: sections with gaps (a contour \
                         of several pieces, e.g. twin hulls or a keel apart from the hull) are \
                         not supported: one simply connected half-section per station"
                    ),
                ));
            }
            (x, line, nk)
        };
        let mut st = rd.statement(format!("section {k}'s {nk} y and {nk} z coordinates"));
        let mut ys = Vec::with_capacity(nk);
        for i in 1..=nk {
            ys.push(st.real(&format!("y{i}"))?);
        }
        let mut points = Vec::with_capacity(nk);
        for (i, &(y, yl)) in ys.iter().enumerate() {
            let (z, zl) = st.real(&format!("z{}", i + 1))?;
            points.push((y, z, yl, zl));
        }
        secs.push(PdSection { x, line, points });
    }
    // Zero-breadth sections pass as given; every other must reach the
    // waterline with its last point.
    let zero_breadth = |s: &PdSection| s.points.iter().all(|p| p.0.abs() < PDSTRIP_TOL);
    let mut zwl: Option<(f64, usize)> = None;
    for (k, s) in secs.iter().enumerate() {
        let (y0, _, l0, _) = s.points[0];
        if y0.abs() > PDSTRIP_TOL {
            return Err(rd.err(
                l0,
                format!(
                    "section {} at x = {}: first y = {y0}: with sym = T a half-section begins \
                     on the centreline, y = 0",
                    k + 1,
                    s.x
                ),
            ));
        }
        if zero_breadth(s) {
            continue;
        }
        let &(yl, zl, ll, lz) = s.points.last().expect("nk > 0");
        if yl.abs() < PDSTRIP_TOL {
            return Err(rd.err(
                ll,
                format!(
                    "section {} at x = {}: its last point is on the centreline (y = {yl}): a \
                     fully submerged section (a contour closing below the waterline, e.g. a \
                     bulb or a keel) is not supported: every half-section runs from the keel \
                     up to the waterline",
                    k + 1,
                    s.x
                ),
            ));
        }
        match zwl {
            None => zwl = Some((zl, k + 1)),
            Some((z0, k0)) if (zl - z0).abs() > PDSTRIP_TOL => {
                return Err(rd.err(
                    lz,
                    format!(
                        "section {} at x = {}: last z = {zl} differs from the waterline z = {z0} \
                         of section {k0}'s last point: every section ends on the one still \
                         waterline (PDStrip's zwl, within {PDSTRIP_TOL})",
                        k + 1,
                        s.x
                    ),
                ));
            }
            Some(_) => {}
        }
    }
    let Some((zwl, _)) = zwl else {
        return Err(rd.err(
            secs[0].line,
            "every section has zero breadth: no waterline and no hull",
        ));
    };
    let raw = secs
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let n = s.points.len();
            let zb = zero_breadth(s);
            RawSection {
                label: format!("{}", k + 1),
                x: s.x,
                points: s
                    .points
                    .iter()
                    .enumerate()
                    .map(|(i, &(y, z, _, _))| {
                        let z = if i + 1 == n && !zb { 0.0 } else { z - zwl };
                        (format!("{}", i + 1), y, z)
                    })
                    .collect(),
                lines: s.points.iter().map(|p| p.2).collect(),
            }
        })
        .collect();
    Ok((raw, zwl))
}

impl Hull {
    /// A hull from PDStrip offset-file text (module docs of
    /// [`super::pdstrip`]); `label` names it in errors.
    pub fn parse_pdstrip(text: &str, label: &str) -> Result<Self> {
        let (raw, _) = parse_pdstrip_sections(text, label)?;
        Self::new(raw, label)
    }

    /// Read a PDStrip offset file, through [`crate::io::read_text`].
    pub fn read_pdstrip(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::io::read_text(path)?;
        Self::parse_pdstrip(&text, &path.display().to_string())
    }
}
