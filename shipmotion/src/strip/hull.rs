//! Hull offsets: half-sections of the immersed hull, validated, and their
//! hydrostatics.
//!
//! # Frame and input
//!
//! Origin G at midships, on the waterline, on the centreline; x forward,
//! y to port, z up (the toolkit's ship axes). Each station is a
//! half-section on the port side (`y >= 0`) given as points from the keel
//! up to the waterline `z = 0`. The sections CSV has the columns
//! `section,x_m,point,y_m,z_m` (any order, by name; `#` lines and blank
//! lines ignored): `section` a label (rows of one section contiguous,
//! sections listed from aft to forward with `x_m` strictly increasing),
//! `point` a number increasing from the keel up.
//!
//! What is done to the points:
//! - a first point off the centreline (`y > 0`, a flat bottom) is joined to
//!   the centreline by a horizontal line at its own `z`;
//! - the contour is cut at its first crossing of the waterline from below
//!   (points above the waterline are dropped, the crossing interpolated);
//! - a section whose highest point is below the waterline is refused (the
//!   contour must reach it);
//! - a contour that crosses itself is refused.
//!
//! # Hydrostatics
//!
//! Section area `A(x) = 2 integral y dz`, its centroid, the waterline
//! half-breadth `b(x)`; the longitudinal integrals by the trapezoidal rule
//! over the given stations (ends included as given: a section with area at
//! the aft end is a transom). Restoring coefficients about G for small
//! motions (`Hydrostatics`), with `m` the ship's mass and `z_G` its centre
//! of gravity:
//!
//! ```text
//! C33 = rho g Awp
//! C35 = C53 = -rho g integral 2 b x dx        (pitch positive bow down)
//! C44 = rho g (I_T + V z_B) - m g z_G         (I_T = integral 2/3 b^3 dx)
//! C55 = rho g (I_L + V z_B) - m g z_G         (I_L = integral 2 b x^2 dx)
//! ```

use crate::error::{Error, Result};
use std::path::Path;

/// Tolerance on coordinates, m: `|z| <= TOL` is on the waterline, `y >= -TOL`
/// is port side.
const TOL: f64 = 1e-6;

/// One station: a half-section from the keel up to the waterline, port side.
#[derive(Debug, Clone, PartialEq)]
pub struct HullSection {
    /// Label as given in the input.
    pub label: String,
    /// Longitudinal position, m forward of G.
    pub x: f64,
    /// Contour points `(y, z)`, m, from the centreline at the keel to the
    /// waterline (`y >= 0`, last `z = 0`), after the processing of the
    /// module docs. A section of zero area (a stem point) has all `y = 0`.
    pub points: Vec<[f64; 2]>,
}

impl HullSection {
    /// Full (both sides) section area, m^2.
    pub fn area(&self) -> f64 {
        2.0 * self.half_area_and_moment().0
    }

    /// Centroid height of the section area, m (z up, negative below the
    /// waterline); 0 for a section of zero area.
    pub fn centroid_z(&self) -> f64 {
        let (a, mz) = self.half_area_and_moment();
        if a > 0.0 { mz / a } else { 0.0 }
    }

    /// Waterline half-breadth, m.
    pub fn half_beam(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p[0])
    }

    /// Draught of the section (depth of its lowest point), m.
    pub fn draught(&self) -> f64 {
        -self.points.iter().map(|p| p[1]).fold(0.0_f64, f64::min)
    }

    /// Half area and its first moment about z = 0 (shoelace on the closed
    /// polygon contour -> (0, 0) -> keel).
    fn half_area_and_moment(&self) -> (f64, f64) {
        let mut poly: Vec<[f64; 2]> = self.points.clone();
        poly.push([0.0, 0.0]);
        let (mut a2, mut mz6) = (0.0, 0.0);
        for i in 0..poly.len() {
            let p = poly[i];
            let q = poly[(i + 1) % poly.len()];
            let cr = p[0] * q[1] - q[0] * p[1];
            a2 += cr;
            mz6 += (p[1] + q[1]) * cr;
        }
        // Contour keel -> waterline -> centreline is counter-clockwise in
        // (y, z): positive area.
        let a = 0.5 * a2;
        let mz = mz6 / 6.0;
        (a, mz)
    }
}

/// A validated hull: stations from aft to forward.
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    sections: Vec<HullSection>,
}

/// Raw input of one section, before validation.
#[derive(Debug, Clone, PartialEq)]
pub struct RawSection {
    /// Label as given.
    pub label: String,
    /// Longitudinal position, m forward of G.
    pub x: f64,
    /// `(point label, y, z)` from the keel up, m.
    pub points: Vec<(String, f64, f64)>,
    /// The input line of each point (1-based), when read from a file; empty
    /// otherwise. Errors then name `file:line`.
    pub lines: Vec<usize>,
}

impl RawSection {
    /// `src:line` of point `k` (the section's first line when `k` is
    /// `None`), or `src` when no lines are known.
    fn at(&self, src: &str, k: Option<usize>) -> String {
        match self.lines.get(k.unwrap_or(0)) {
            Some(l) => format!("{src}:{l}"),
            None => src.to_string(),
        }
    }

    /// Index of the point labelled `label`.
    fn index_of(&self, label: &str) -> Option<usize> {
        self.points.iter().position(|p| p.0 == label)
    }
}

fn hull_err(src: &str, section: &str, point: Option<&str>, message: String) -> Error {
    Error::HullOffsets {
        source_label: src.to_string(),
        section: section.to_string(),
        point: point.map(str::to_string),
        message,
    }
}

/// Do segments `p1-p2` and `q1-q2` cross or touch (proper or collinear
/// overlap)?
fn segments_intersect(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let scale = [p1, p2, q1, q2]
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(1.0_f64, f64::max);
    let eps = 1e-12 * scale * scale;
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps))
        && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps))
    {
        return true;
    }
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2], d: f64| {
        d.abs() <= eps
            && c[0] >= a[0].min(b[0]) - TOL
            && c[0] <= a[0].max(b[0]) + TOL
            && c[1] >= a[1].min(b[1]) - TOL
            && c[1] <= a[1].max(b[1]) + TOL
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

impl Hull {
    /// Validate raw sections (module docs). `source_label` names the input
    /// in errors (a file path or `<string>`).
    pub fn new(raw: Vec<RawSection>, source_label: &str) -> Result<Self> {
        let src = source_label;
        if raw.len() < 3 {
            return Err(Error::Invalid(format!(
                "{src}: hull offsets need at least 3 sections, got {}",
                raw.len()
            )));
        }
        let mut sections = Vec::with_capacity(raw.len());
        for (i, r) in raw.iter().enumerate() {
            if !r.x.is_finite() {
                return Err(hull_err(
                    &r.at(src, None),
                    &r.label,
                    None,
                    format!("x_m = {} is not finite", r.x),
                ));
            }
            if i > 0 && r.x <= raw[i - 1].x {
                return Err(hull_err(
                    &r.at(src, None),
                    &r.label,
                    None,
                    format!(
                        "out of order: x_m = {} m is not forward of the previous section `{}` at x_m = {} m (sections from aft to forward, x strictly increasing)",
                        r.x,
                        raw[i - 1].label,
                        raw[i - 1].x
                    ),
                ));
            }
            sections.push(Self::validate_section(r, src)?);
        }
        Ok(Self { sections })
    }

    fn validate_section(r: &RawSection, src: &str) -> Result<HullSection> {
        let err = |point: Option<&str>, message: String| {
            let k = point.and_then(|p| r.index_of(p));
            hull_err(&r.at(src, k), &r.label, point, message)
        };
        if r.points.is_empty() {
            return Err(err(None, "has no points".into()));
        }
        for (lab, y, z) in &r.points {
            if !y.is_finite() || !z.is_finite() {
                return Err(err(Some(lab), format!("y_m = {y}, z_m = {z}: not finite")));
            }
            if *y < -TOL {
                return Err(err(
                    Some(lab),
                    format!("y_m = {y} m: half-sections are on the port side, y >= 0"),
                ));
            }
        }
        let zmax = r
            .points
            .iter()
            .map(|p| p.2)
            .fold(f64::NEG_INFINITY, f64::max);
        if zmax < -TOL {
            let (lab, _, z) = r
                .points
                .iter()
                .max_by(|a, b| a.2.total_cmp(&b.2))
                .expect("non-empty");
            return Err(err(
                Some(lab),
                format!(
                    "the waterline z = 0 is above the highest point (z_m = {z} m): the offsets must reach the waterline"
                ),
            ));
        }
        // Cut at the first crossing of the waterline from below.
        let mut pts: Vec<([f64; 2], String)> = Vec::new();
        for (k, (lab, y, z)) in r.points.iter().enumerate() {
            let y = y.max(0.0);
            if *z >= -TOL {
                if k == 0 || z.abs() <= TOL {
                    pts.push(([y, 0.0], lab.clone()));
                } else {
                    let (py, pz) = (pts[pts.len() - 1].0[0], pts[pts.len() - 1].0[1]);
                    let t = -pz / (z - pz);
                    pts.push(([py + t * (y - py), 0.0], lab.clone()));
                }
                break;
            }
            pts.push(([y, *z], lab.clone()));
        }
        if pts.len() == 1 {
            // A single point on the waterline (stem/stern point): zero area.
            let y = pts[0].0[0];
            let mut points = vec![[0.0, 0.0]];
            if y > TOL {
                points.push([y, 0.0]);
            }
            return Ok(HullSection {
                label: r.label.clone(),
                x: r.x,
                points,
            });
        }
        if pts[0].0[0] > TOL {
            let z0 = pts[0].0[1];
            let lab = pts[0].1.clone();
            pts.insert(0, ([0.0, z0], lab));
        }
        // Self-crossing: non-adjacent segments must not meet.
        let n = pts.len();
        for i in 0..n - 1 {
            for j in i + 2..n - 1 {
                if segments_intersect(pts[i].0, pts[i + 1].0, pts[j].0, pts[j + 1].0) {
                    return Err(err(
                        Some(&pts[j + 1].1),
                        format!(
                            "the contour crosses itself: segment to point {} ({:.4}, {:.4}) meets the segment from point {} to point {}",
                            pts[j + 1].1,
                            pts[j + 1].0[0],
                            pts[j + 1].0[1],
                            pts[i].1,
                            pts[i + 1].1
                        ),
                    ));
                }
            }
        }
        // The contour must not come back to the centreline between points
        // with breadth (it would touch its mirror).
        for k in 1..n - 1 {
            let before = pts[..k].iter().any(|q| q.0[0] > TOL);
            let after = pts[k + 1..].iter().any(|q| q.0[0] > TOL);
            if pts[k].0[0] <= TOL && before && after {
                return Err(err(Some(&pts[k].1),
                    "the contour returns to the centreline between keel and waterline (it would cross its mirror)".into(),
                ));
            }
        }
        let section = HullSection {
            label: r.label.clone(),
            x: r.x,
            points: pts.into_iter().map(|p| p.0).collect(),
        };
        if section.half_area_and_moment().0 < -TOL {
            return Err(err(
                None,
                "the contour runs the wrong way (points must go from the keel up to the waterline)"
                    .into(),
            ));
        }
        Ok(section)
    }

    /// Parse a sections CSV (module docs). `label` names the input in
    /// errors.
    pub fn parse_csv(text: &str, label: &str) -> Result<Self> {
        let mut cols: Option<[usize; 5]> = None;
        let mut raw: Vec<RawSection> = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        for (ln, line) in text.lines().enumerate() {
            let lineno = ln + 1;
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = t.split(',').map(str::trim).collect();
            let Some(c) = cols else {
                let names = ["section", "x_m", "point", "y_m", "z_m"];
                let mut idx = [0usize; 5];
                for (k, name) in names.iter().enumerate() {
                    idx[k] = fields.iter().position(|f| f == name).ok_or_else(|| {
                        Error::parse(
                            label,
                            lineno,
                            format!(
                                "header lacks column `{name}` (expected section,x_m,point,y_m,z_m)"
                            ),
                        )
                    })?;
                }
                cols = Some(idx);
                continue;
            };
            let get = |k: usize| -> Result<&str> {
                fields.get(c[k]).copied().ok_or_else(|| {
                    Error::parse(
                        label,
                        lineno,
                        format!("expected at least {} fields", c[k] + 1),
                    )
                })
            };
            let num = |k: usize, name: &str| -> Result<f64> {
                let s = get(k)?;
                s.parse::<f64>().map_err(|_| {
                    Error::parse(label, lineno, format!("{name} = `{s}` is not a number"))
                })
            };
            let sec = get(0)?.to_string();
            let x = num(1, "x_m")?;
            let point = get(2)?.to_string();
            let pnum = num(2, "point")?;
            let y = num(3, "y_m")?;
            let z = num(4, "z_m")?;
            let same = raw.last().is_some_and(|r| r.label == sec);
            if !same {
                if seen.contains(&sec) {
                    return Err(Error::parse(
                        label,
                        lineno,
                        format!(
                            "section `{sec}` appears again after other sections (rows of one section must be contiguous)"
                        ),
                    ));
                }
                seen.push(sec.clone());
                raw.push(RawSection {
                    label: sec,
                    x,
                    points: Vec::new(),
                    lines: Vec::new(),
                });
            }
            let r = raw.last_mut().expect("pushed");
            if (r.x - x).abs() > TOL {
                return Err(Error::parse(
                    label,
                    lineno,
                    format!(
                        "section `{}`: x_m = {x} differs from its first row's {}",
                        r.label, r.x
                    ),
                ));
            }
            if let Some((prev, _, _)) = r.points.last() {
                let pv: f64 = prev.parse().unwrap_or(f64::NEG_INFINITY);
                if pnum <= pv {
                    return Err(Error::parse(
                        label,
                        lineno,
                        format!(
                            "section `{}`: point {point} after point {prev} (points numbered increasing from the keel up)",
                            r.label
                        ),
                    ));
                }
            }
            r.points.push((point, y, z));
            r.lines.push(lineno);
        }
        if cols.is_none() {
            return Err(Error::parse(
                label,
                1,
                "no header (expected section,x_m,point,y_m,z_m)",
            ));
        }
        Self::new(raw, label)
    }

    /// Read a sections CSV file.
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse_csv(&text, &path.display().to_string())
    }

    /// The stations, aft to forward.
    pub fn sections(&self) -> &[HullSection] {
        &self.sections
    }

    /// Length over the stations (last x - first x), m.
    pub fn length(&self) -> f64 {
        self.sections[self.sections.len() - 1].x - self.sections[0].x
    }

    /// Maximum waterline beam, m.
    pub fn beam(&self) -> f64 {
        2.0 * self
            .sections
            .iter()
            .map(HullSection::half_beam)
            .fold(0.0, f64::max)
    }

    /// Maximum draught, m.
    pub fn draught(&self) -> f64 {
        self.sections
            .iter()
            .map(HullSection::draught)
            .fold(0.0, f64::max)
    }

    /// Trapezoidal integral over x of `f(section)`.
    pub fn integrate(&self, f: impl Fn(&HullSection) -> f64) -> f64 {
        let v: Vec<f64> = self.sections.iter().map(&f).collect();
        self.sections
            .windows(2)
            .zip(v.windows(2))
            .map(|(s, fv)| 0.5 * (s[1].x - s[0].x) * (fv[0] + fv[1]))
            .sum()
    }

    /// Displaced volume, m^3.
    pub fn volume(&self) -> f64 {
        self.integrate(HullSection::area)
    }

    /// Hydrostatics for mass `mass_kg` with its centre of gravity `cog`
    /// (m, from G), in water of density `rho` (kg/m^3) and gravity `g`.
    pub fn hydrostatics(&self, rho: f64, g: f64, mass_kg: f64, cog: [f64; 3]) -> Hydrostatics {
        let volume = self.volume();
        let lcb = self.integrate(|s| s.x * s.area()) / volume;
        let zb = self.integrate(|s| s.area() * s.centroid_z()) / volume;
        let awp = self.integrate(|s| 2.0 * s.half_beam());
        let m1 = self.integrate(|s| 2.0 * s.half_beam() * s.x);
        let il = self.integrate(|s| 2.0 * s.half_beam() * s.x * s.x);
        let it = self.integrate(|s| 2.0 / 3.0 * s.half_beam().powi(3));
        let rg = rho * g;
        Hydrostatics {
            volume,
            displaced_mass: rho * volume,
            lcb,
            zb,
            waterplane_area: awp,
            lcf: m1 / awp,
            it,
            il,
            c33: rg * awp,
            c35: -rg * m1,
            c44: rg * (it + volume * zb) - mass_kg * g * cog[2],
            c55: rg * (il + volume * zb) - mass_kg * g * cog[2],
        }
    }
}

/// Hydrostatic quantities of a [`Hull`] (module docs), SI, about G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatics {
    /// Displaced volume, m^3.
    pub volume: f64,
    /// `rho x volume`, kg.
    pub displaced_mass: f64,
    /// Centre of buoyancy, m forward of G.
    pub lcb: f64,
    /// Centre of buoyancy height, m (negative: below the waterline).
    pub zb: f64,
    /// Waterplane area, m^2.
    pub waterplane_area: f64,
    /// Centre of flotation, m forward of G.
    pub lcf: f64,
    /// Transverse second moment of the waterplane, m^4.
    pub it: f64,
    /// Longitudinal second moment of the waterplane about x = 0, m^4.
    pub il: f64,
    /// Heave restoring, N/m.
    pub c33: f64,
    /// Heave-pitch restoring (= C53), N/rad.
    pub c35: f64,
    /// Roll restoring, N m/rad.
    pub c44: f64,
    /// Pitch restoring, N m/rad.
    pub c55: f64,
}

impl Hydrostatics {
    /// Transverse metacentric height for centre of gravity height `z_g`
    /// (m, from the waterline), m: `z_B + I_T / V - z_G`.
    pub fn gm_t(&self, z_g: f64) -> f64 {
        self.zb + self.it / self.volume - z_g
    }

    /// The centre of gravity height (m, from the waterline) giving a
    /// transverse metacentric height `gm` (m).
    pub fn z_g_for_gm_t(&self, gm: f64) -> f64 {
        self.zb + self.it / self.volume - gm
    }
}

/// Accepted deviation of a given mass from the displaced mass, fraction.
pub const MASS_TOLERANCE: f64 = 0.02;

/// The outcome of [`check_mass`]: the mass to use, and the difference from
/// the displaced mass to note in outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassCheck {
    /// The mass used, kg.
    pub mass_kg: f64,
    /// `rho x displaced volume`, kg.
    pub displaced_kg: f64,
    /// `(mass - displaced) / displaced`, fraction (0 when defaulted).
    pub difference: f64,
    /// True when no mass was given and the displaced mass is used.
    pub defaulted: bool,
}

impl MassCheck {
    /// One line for outputs: the mass used and its difference.
    pub fn note(&self) -> String {
        if self.defaulted {
            format!(
                "mass {:.0} kg = rho x displaced volume of the offsets",
                self.mass_kg
            )
        } else {
            format!(
                "mass {:.0} kg given, {:+.2}% from rho x displaced volume of the offsets ({:.0} kg)",
                self.mass_kg,
                100.0 * self.difference,
                self.displaced_kg
            )
        }
    }
}

/// Check a given mass against the displaced mass `displaced_kg`: `None`
/// uses the displaced mass; a mass within [`MASS_TOLERANCE`] is used (the
/// difference noted); farther is [`Error::MassMismatch`].
pub fn check_mass(given_kg: Option<f64>, displaced_kg: f64) -> Result<MassCheck> {
    match given_kg {
        None => Ok(MassCheck {
            mass_kg: displaced_kg,
            displaced_kg,
            difference: 0.0,
            defaulted: true,
        }),
        Some(m) => {
            if !m.is_finite() || m <= 0.0 {
                return Err(Error::param("mass_kg", m, "a finite mass > 0 kg"));
            }
            let d = (m - displaced_kg) / displaced_kg;
            if d.abs() > MASS_TOLERANCE {
                return Err(Error::MassMismatch {
                    given_kg: m,
                    displaced_kg,
                    percent: 100.0 * d,
                    limit_percent: 100.0 * MASS_TOLERANCE,
                });
            }
            Ok(MassCheck {
                mass_kg: m,
                displaced_kg,
                difference: d,
                defaulted: false,
            })
        }
    }
}
