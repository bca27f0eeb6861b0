//! The operability polars of a sweep (PNG and SVG).

use super::*;

/// Stations whose polars are drawn at once.
pub(crate) const POLAR_STATIONS_PER_BATCH: usize = 8;

/// One polar to draw: case (position in the folded groups' keys),
/// station, criterion (`None`: all), cells, caption note, the case's label.
type PolarJob<'a> = (
    usize,
    usize,
    Option<u16>,
    Vec<Option<f64>>,
    &'a str,
    CaseLabel,
);

/// A polar drawn, for the report.
#[derive(Clone, Debug)]
pub(crate) struct PolarFigure {
    /// Its caption: station, case label, criterion.
    pub(crate) caption: String,
    /// Its SVG file.
    pub(crate) svg: PathBuf,
    /// The case (position in the folded groups' sorted keys).
    pub(crate) case: usize,
    /// The criterion (index into the study's), `None` for all criteria.
    pub(crate) criterion: Option<u16>,
}

/// How a case of a station is named in polar titles and file names: by
/// the person, footprint and load among several the study lists (nothing
/// when it lists one of each).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CaseLabel {
    /// ` (person, footprint, load)`, or empty.
    pub(crate) title: String,
    /// `__person-footprint-load` for a station's later cases; empty for
    /// its first (whose files keep the names `<station>__<criterion>`).
    pub(crate) stem: String,
}

impl CaseLabel {
    pub(crate) fn of(study: &Study, k: &CaseKey, first: bool) -> Self {
        let mut parts = vec![];
        if study.persons.len() > 1 {
            parts.push(format!("person {}", study.persons[k.person].name));
        }
        if study.footprints.len() > 1 {
            parts.push(format!("footprint {}", study.footprints[k.footprint].name));
        }
        if study.loads_given && study.loads.len() > 1 {
            parts.push(format!("load {}", study.loads[k.load].name));
        }
        Self {
            title: if parts.is_empty() {
                String::new()
            } else {
                format!(" ({})", parts.join(", "))
            },
            stem: if first {
                String::new()
            } else {
                format!(
                    "__{}-{}-{}",
                    study.persons[k.person].name,
                    study.footprints[k.footprint].name,
                    study.loads[k.load].name
                )
            },
        }
    }
}

/// The station whose results at heading `mu` a symmetric ship shows at
/// `360 - mu` for station `si`: the station itself when it is on the
/// centreline with its model axes along or against the ship's (`y = 0`,
/// `beta` 0 or 180 deg), else its mirror twin in the study (`(x, -y, z)`,
/// `-beta`, the same persons), else none: an off-centreline station is not
/// its own mirror image.
pub(crate) fn mirror_source(study: &Study, si: usize) -> Option<usize> {
    const TOL_M: f64 = 1e-6;
    const TOL_RAD: f64 = 1e-9;
    let st = &study.stations[si];
    let p = st.frame.position;
    let same_angle = |a: f64, b: f64| {
        let d = (a - b).rem_euclid(std::f64::consts::TAU);
        d < TOL_RAD || std::f64::consts::TAU - d < TOL_RAD
    };
    let beta = st.frame.beta;
    if p.y().abs() < TOL_M && (same_angle(beta, -beta)) {
        return Some(si);
    }
    study.stations.iter().position(|o| {
        let q = o.frame.position;
        (q.x() - p.x()).abs() < TOL_M
            && (q.y() + p.y()).abs() < TOL_M
            && (q.z() - p.z()).abs() < TOL_M
            && same_angle(o.frame.beta, -beta)
            && o.persons == st.persons
            && o.loads == st.loads
    })
}

/// The headings a polar draws (deg in [0, 360)) and, per drawn heading,
/// the study heading it takes its values from and whether from the mirror
/// (`360 - mu` of a symmetric ship, for headings strictly between 0 and
/// 180 whose mirror is not a studied heading).
pub(crate) fn polar_headings(study: &Study) -> Vec<(f64, usize, bool)> {
    let mut out: Vec<(f64, usize, bool)> = study
        .headings_deg
        .iter()
        .enumerate()
        .map(|(i, h)| (h.rem_euclid(360.0), i, false))
        .collect();
    if study.symmetric {
        let studied: Vec<f64> = out.iter().map(|h| h.0).collect();
        for (i, h) in study.headings_deg.iter().enumerate() {
            let h = h.rem_euclid(360.0);
            let m = 360.0 - h;
            if h > 1e-9 && h < 180.0 - 1e-9 && !studied.iter().any(|s| (s - m).abs() < 1e-9) {
                out.push((m, i, true));
            }
        }
    }
    out
}

/// The criteria with a limit in some (speed, heading) group of case `p`
/// (its rows in `rows`), sorted by name; `fallback` (the first group's)
/// when none has.
pub(crate) fn case_criteria(
    study: &Study,
    groups: &FoldedGroups,
    rows: &CaseRows,
    p: usize,
    fallback: &[u16],
) -> Vec<u16> {
    let n = study.criteria.criteria.len();
    let mut present = vec![false; n];
    for speed in 0..study.speeds.len() {
        for heading in 0..study.headings.len() {
            if let Some(g) = groups.row(rows, p, speed, heading) {
                for (i, c) in g.per_criterion.iter().enumerate() {
                    present[i] |= c.is_some();
                }
            }
        }
    }
    let mut out: Vec<u16> = (0..n).filter(|&i| present[i]).map(|i| i as u16).collect();
    if out.is_empty() {
        return fallback.to_vec();
    }
    out.sort_by(|a, b| {
        let name = |i: &u16| &study.criteria.criteria[*i as usize].name;
        name(a).cmp(name(b))
    });
    out
}

/// Draw the polars: per case of each station (person, footprint, load),
/// the limiting Hs over all criteria and per criterion that applies to the
/// case ([`case_criteria`]). A symmetric study's polars draw the mirrored headings from
/// [`mirror_source`] (left blank, and said in the caption, when the station
/// has no mirror). Returns every polar drawn ([`PolarFigure`], the
/// all-criteria one of each case first), for the report. Stations are drawn a few at a time, so memory does not
/// grow with their number.
pub(crate) fn draw_polars(
    study: &Study,
    groups: &mut FoldedGroups,
    criteria: &[u16],
    dir: &Path,
) -> Result<Vec<PolarFigure>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::io(dir, source))?;
    use rayon::prelude::*;
    let hs_max = study.conditions.iter().map(|c| c.hs).fold(0.0, f64::max);
    let nv = study.speeds.len();
    let drawn_headings = polar_headings(study);
    let nd = drawn_headings.len();
    let new_rows = || CaseRows {
        first: 0,
        n: 0,
        record: 0,
        buf: Vec::new(),
    };
    let (mut rows, mut mirror_rows) = (new_rows(), new_rows());
    let mut figures = vec![];
    let stations: Vec<usize> = (0..study.stations.len()).collect();
    for batch in stations.chunks(POLAR_STATIONS_PER_BATCH) {
        // (station, criterion, cells, note) of every polar of the batch.
        let mut jobs: Vec<PolarJob<'_>> = vec![];
        for &si in batch {
            let cases: Vec<usize> = (0..groups.keys.len())
                .filter(|&p| groups.keys[p].station == si)
                .collect();
            let mirror = if study.symmetric {
                mirror_source(study, si)
            } else {
                None
            };
            let note = if study.symmetric && mirror.is_none() && drawn_headings.iter().any(|d| d.2)
            {
                " (headings 180-360 not drawn: the station is off the centreline and the study has no mirror twin)"
            } else {
                ""
            };
            for (ordinal, &p) in cases.iter().enumerate() {
                let k = groups.keys[p];
                let pm = mirror.and_then(|m| {
                    groups.keys.iter().position(|q| {
                        q.station == m
                            && q.person == k.person
                            && q.footprint == k.footprint
                            && q.load == k.load
                    })
                });
                groups.read(p, 1, &mut rows)?;
                if let Some(pm) = pm {
                    groups.read(pm, 1, &mut mirror_rows)?;
                }
                // Per-criterion polars of every case: the criteria that
                // apply to it (a station's role selects its own), by name.
                let crits = case_criteria(study, groups, &rows, p, criteria);
                let crits = crits.as_slice();
                let mut all = vec![None; nd * nv];
                let mut per: Vec<Vec<Option<f64>>> = vec![vec![None; nd * nv]; crits.len()];
                for (d, &(_, heading, mirrored)) in drawn_headings.iter().enumerate() {
                    let (case, buf) = if mirrored {
                        (pm, &mirror_rows)
                    } else {
                        (Some(p), &rows)
                    };
                    let Some(case) = case else { continue };
                    for speed in 0..nv {
                        let Some(g) = groups.row(buf, case, speed, heading) else {
                            continue;
                        };
                        let cell = d * nv + speed;
                        all[cell] = plot_hs(g.hs_limit);
                        for (j, &ci) in crits.iter().enumerate() {
                            per[j][cell] =
                                g.per_criterion[ci as usize].and_then(|c| plot_hs(c.limit));
                        }
                    }
                }
                let case = CaseLabel::of(study, &k, ordinal == 0);
                jobs.push((p, si, None, all, note, case.clone()));
                jobs.extend(
                    crits
                        .iter()
                        .zip(per)
                        .map(|(&ci, cells)| (p, si, Some(ci), cells, note, case.clone())),
                );
            }
        }
        let headings_deg: Vec<f64> = drawn_headings.iter().map(|d| d.0).collect();
        let drawn: Vec<Result<PolarFigure>> = jobs
            .into_par_iter()
            .map(|(p, si, crit, cells, note, case)| {
                let st = &study.stations[si];
                let crit_name = crit.map(|i| study.criteria.criteria[i as usize].name.as_str());
                let what = crit_name.unwrap_or("all criteria");
                let plot = PolarPlot::new(PolarSpec {
                    title: format!("{}{}: limiting Hs ({what})", st.name, case.title),
                    subtitle: format!("{}, {}", study.area_label, study.criteria.name),
                    headings_deg: headings_deg.clone(),
                    speeds_kn: study.speeds_kn.clone(),
                    values: PolarValues::Continuous {
                        cells,
                        range: Some((0.0, hs_max)),
                        colormap: Colormap::RedYellowGreen,
                    },
                    legend_title: "Limiting Hs (m)".into(),
                    // Mirrored headings are drawn explicitly, from the
                    // station's mirror image.
                    symmetric: false,
                    ..PolarSpec::default()
                })?;
                let stem = dir.join(format!(
                    "{}{}__{}",
                    st.name,
                    case.stem,
                    crit_name.unwrap_or("all")
                ));
                // Inside the run's staging folder, published as a whole.
                plot.write_png_and_svg_with(&stem, reports::Durability::Staged)?;
                let mut svg = stem.into_os_string();
                svg.push(".svg");
                Ok(PolarFigure {
                    caption: format!("{}{}: limiting Hs, {what}{note}", st.name, case.title),
                    svg: PathBuf::from(svg),
                    case: p,
                    criterion: crit,
                })
            })
            .collect();
        for d in drawn {
            figures.push(d?);
        }
    }
    Ok(figures)
}
