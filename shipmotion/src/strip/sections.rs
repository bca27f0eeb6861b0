//! Sectional 2-D coefficients of a whole hull on a grid of frequencies,
//! with irregular-frequency detection, interpolated at any encounter
//! frequency for the strip-theory sums ([`super::stf`]).
//!
//! The 2-D problems ([`super::frank`]) depend on the frequency only, not on
//! the heading or the speed: each section is solved once per grid frequency
//! (geometric grid, ratio [`GridOptions::ratio`] between neighbours) and the
//! added mass, damping and the potentials at the panel midpoints are
//! interpolated linearly in frequency.
//!
//! # Irregular frequencies
//!
//! At a grid frequency where a symmetry class's LU pivot ratio falls below
//! [`GridOptions::irregular_threshold`] times that class's median over the
//! neighbouring grid points ([`IRREGULAR_WINDOW`] each side; the collocation
//! matrix nearly singular: an irregular frequency of the source method), that class's values at the point and at its two
//! neighbours are discarded and replaced by linear interpolation between
//! the nearest retained grid points (the coefficients are smooth there; the
//! failure is of the method, not of the physics). The replaced points are
//! recorded ([`SectionTable::irregular`]). Lewis-form values are not used
//! as the fallback (not implemented).

use super::frank::{Radiation2d, SectionPanels, radiation_at};
use super::hull::Hull;
use crate::error::{Error, Result};
use crate::rao::Complex64;
use rayon::prelude::*;

/// Half-width (grid points) of the window whose median pivot ratio a grid
/// point is compared with.
pub const IRREGULAR_WINDOW: usize = 8;

/// How the frequency grid and the panels are chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct GridOptions {
    /// Panels on each half-section (target count; corners add a few).
    pub panels: usize,
    /// Ratio between neighbouring grid frequencies (> 1).
    pub ratio: f64,
    /// Lowest grid frequency, rad/s; below it the coefficients are those of
    /// the lowest (the 2-D heave added mass diverges logarithmically as the
    /// frequency goes to zero).
    pub omega_floor: f64,
    /// Pivot-ratio dip that flags an irregular frequency (fraction of the
    /// class's median over the neighbouring grid points).
    pub irregular_threshold: f64,
}

impl Default for GridOptions {
    fn default() -> Self {
        Self {
            panels: 12,
            ratio: 1.03,
            omega_floor: 0.05,
            irregular_threshold: 0.85,
        }
    }
}

/// One section's coefficients on the grid.
#[derive(Debug, Clone)]
pub struct SectionTable {
    /// Station, m forward of G.
    pub x: f64,
    /// The panels (None: a section of zero area, all coefficients zero).
    pub panels: Option<SectionPanels>,
    /// Per grid frequency: the 2-D solution.
    pub values: Vec<Radiation2d>,
    /// Per grid frequency: `[symmetric, antisymmetric]` replaced as
    /// irregular.
    pub irregular: Vec<[bool; 2]>,
}

/// The coefficients of all sections on one grid.
#[derive(Debug, Clone)]
pub struct HullTables {
    /// Grid frequencies, rad/s, ascending.
    pub omegas: Vec<f64>,
    /// Sections, aft to forward (as the hull's).
    pub sections: Vec<SectionTable>,
}

/// Interpolated sectional values at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionAt {
    /// Added mass `[sway, heave, roll]^2`, per unit length.
    pub a: [[f64; 3]; 3],
    /// Damping, same layout.
    pub b: [[f64; 3]; 3],
    /// Potentials per unit velocity at the panel midpoints.
    pub phi: Vec<[Complex64; 3]>,
}

fn blend(x: &Radiation2d, y: &Radiation2d, t: f64, class: Option<usize>) -> Radiation2d {
    // class: None = both, Some(0) = symmetric only (heave), Some(1) = antisymmetric.
    let mut out = x.clone();
    let use_mode = |k: usize| match class {
        None => true,
        Some(0) => k == 1,
        Some(_) => k != 1,
    };
    for j in 0..3 {
        for k in 0..3 {
            if use_mode(j) && use_mode(k) {
                out.a[j][k] = x.a[j][k] + t * (y.a[j][k] - x.a[j][k]);
                out.b[j][k] = x.b[j][k] + t * (y.b[j][k] - x.b[j][k]);
            }
        }
    }
    for (i, p) in out.phi.iter_mut().enumerate() {
        for k in 0..3 {
            if use_mode(k) {
                p[k] = x.phi[i][k] + (y.phi[i][k] - x.phi[i][k]) * t;
            }
        }
    }
    out
}

impl HullTables {
    /// Solve every section of `hull` on the grid from
    /// `options.omega_floor` up to at least `omega_max` (rad/s), water
    /// density `rho`, gravity `g` (in parallel over sections and
    /// frequencies).
    pub fn build(
        hull: &Hull,
        omega_max: f64,
        rho: f64,
        g: f64,
        options: &GridOptions,
    ) -> Result<Self> {
        if !options.ratio.is_finite()
            || options.ratio <= 1.0
            || !options.omega_floor.is_finite()
            || options.omega_floor <= 0.0
            || options.panels < 2
        {
            return Err(Error::Invalid(format!(
                "strip-theory grid options: ratio {} (> 1), omega_floor {} (> 0), panels {} (>= 2)",
                options.ratio, options.omega_floor, options.panels
            )));
        }
        let mut omegas = vec![options.omega_floor];
        while omegas[omegas.len() - 1] < omega_max {
            let w = omegas[omegas.len() - 1] * options.ratio;
            omegas.push(w);
        }
        if omegas.len() < 2 {
            omegas.push(options.omega_floor * options.ratio);
        }
        let panels: Vec<Option<SectionPanels>> = hull
            .sections()
            .iter()
            .map(|s| SectionPanels::from_section(s, options.panels))
            .collect();
        let jobs: Vec<(usize, usize)> = (0..panels.len())
            .filter(|&i| panels[i].is_some())
            .flat_map(|i| (0..omegas.len()).map(move |k| (i, k)))
            .collect();
        let solved: Vec<Result<Radiation2d>> = jobs
            .par_iter()
            .map(|&(i, k)| radiation_at(panels[i].as_ref().expect("filtered"), omegas[k], g, rho))
            .collect();
        let mut by_section: Vec<Vec<Radiation2d>> = vec![Vec::new(); panels.len()];
        for (&(i, _), r) in jobs.iter().zip(solved) {
            by_section[i].push(r?);
        }
        let mut sections = Vec::with_capacity(panels.len());
        for (i, (p, mut values)) in panels.into_iter().zip(by_section).enumerate() {
            let n = values.len();
            let mut irregular = vec![[false; 2]; n];
            if n > 0 {
                for class in 0..2 {
                    let ratios: Vec<f64> = values.iter().map(|v| v.pivot_ratio[class]).collect();
                    let mut bad = vec![false; n];
                    for k in 0..n {
                        // Median over a window of neighbouring grid points: a
                        // dip is local, the ratio's slow trend is not.
                        let lo = k.saturating_sub(IRREGULAR_WINDOW);
                        let hi = (k + IRREGULAR_WINDOW + 1).min(n);
                        let mut w: Vec<f64> = ratios[lo..hi].to_vec();
                        w.sort_by(f64::total_cmp);
                        let median = w[w.len() / 2];
                        if ratios[k] < options.irregular_threshold * median {
                            for m in k.saturating_sub(1)..=(k + 1).min(n - 1) {
                                bad[m] = true;
                            }
                        }
                    }
                    let mut k = 0;
                    while k < n {
                        if !bad[k] {
                            k += 1;
                            continue;
                        }
                        let start = k;
                        while k < n && bad[k] {
                            k += 1;
                        }
                        let (lo, hi) = (start.checked_sub(1), (k < n).then_some(k));
                        for m in start..k {
                            irregular[m][class] = true;
                            let v = match (lo, hi) {
                                (Some(l), Some(h)) => {
                                    let t = (omegas[m] - omegas[l]) / (omegas[h] - omegas[l]);
                                    blend(&values[l], &values[h], t, Some(class))
                                }
                                (Some(l), None) => blend(&values[l], &values[l], 0.0, Some(class)),
                                (None, Some(h)) => blend(&values[h], &values[h], 0.0, Some(class)),
                                (None, None) => values[m].clone(),
                            };
                            // Keep the other class's own values.
                            let mut merged = values[m].clone();
                            let modes: &[usize] = if class == 0 { &[1] } else { &[0, 2] };
                            for &j in modes {
                                for &kk in modes {
                                    merged.a[j][kk] = v.a[j][kk];
                                    merged.b[j][kk] = v.b[j][kk];
                                }
                                for (pm, pv) in merged.phi.iter_mut().zip(&v.phi) {
                                    pm[j] = pv[j];
                                }
                            }
                            values[m] = merged;
                        }
                    }
                }
            }
            sections.push(SectionTable {
                x: hull.sections()[i].x,
                panels: p,
                values,
                irregular,
            });
        }
        Ok(Self { omegas, sections })
    }

    /// Section `is` at frequency `omega` (rad/s, its absolute value is
    /// used; clamped to the grid's range), interpolated linearly; `None`
    /// for a section of zero area.
    pub fn at(&self, is: usize, omega: f64) -> Option<SectionAt> {
        let s = &self.sections[is];
        s.panels.as_ref()?;
        let w = omega.abs();
        let n = self.omegas.len();
        let (k, t) = if w <= self.omegas[0] {
            (0, 0.0)
        } else if w >= self.omegas[n - 1] {
            (n - 2, 1.0)
        } else {
            let k = self.omegas.partition_point(|&g| g <= w) - 1;
            (
                k,
                (w - self.omegas[k]) / (self.omegas[k + 1] - self.omegas[k]),
            )
        };
        let v = blend(&s.values[k], &s.values[k + 1], t, None);
        Some(SectionAt {
            a: v.a,
            b: v.b,
            phi: v.phi,
        })
    }

    /// The 2-D coefficients of every section at every grid frequency as CSV
    /// (for inspection): `section,x_m,omega_rad_s,a22,a24,a44,a33,b22,b24,
    /// b44,b33,irregular_heave,irregular_sway_roll`, SI per unit length
    /// (kg/m, kg m/m, kg m^2/m; N s/m^2, N s/m, N m s/m), section labels
    /// from `labels` (one per section; zero-area sections omitted).
    pub fn format_csv(&self, labels: &[String]) -> String {
        use std::fmt::Write as _;
        let mut s = String::from(
            "section,x_m,omega_rad_s,a22,a24,a44,a33,b22,b24,b44,b33,irregular_heave,irregular_sway_roll\n",
        );
        for (i, sec) in self.sections.iter().enumerate() {
            let label = labels.get(i).map_or("", String::as_str);
            for (k, v) in sec.values.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "{label},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{}",
                    sec.x,
                    self.omegas[k],
                    v.a[0][0],
                    v.a[0][2],
                    v.a[2][2],
                    v.a[1][1],
                    v.b[0][0],
                    v.b[0][2],
                    v.b[2][2],
                    v.b[1][1],
                    u8::from(sec.irregular[k][0]),
                    u8::from(sec.irregular[k][1])
                );
            }
        }
        s
    }

    /// Number of (section, grid frequency) points replaced as irregular,
    /// `[symmetric, antisymmetric]`.
    pub fn irregular_count(&self) -> [usize; 2] {
        let mut c = [0; 2];
        for s in &self.sections {
            for f in &s.irregular {
                for k in 0..2 {
                    c[k] += usize::from(f[k]);
                }
            }
        }
        c
    }
}
