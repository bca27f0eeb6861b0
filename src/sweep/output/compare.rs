//! Side-by-side comparison of the cases of one station and footprint that
//! differ in person or load (tuned against default thresholds, block
//! against pendulum, with and without a load): `comparison.csv`, per
//! variant, speed and heading, its percent time operable and limiting Hs
//! beside the reference variant's (the station's first person and load)
//! and their differences; and per comparison group a plot of the limiting
//! Hs against heading with the variants overlaid.

use super::*;

/// Comparison groups kept for the report's plots and tables (the CSV holds
/// every group).
pub(crate) const COMPARISON_GROUPS_SHOWN: usize = 32;

/// One variant's values: per `speed * n_headings + heading`.
#[derive(Clone, Debug)]
pub(crate) struct Variant {
    /// Position in the folded groups' sorted keys.
    pub(crate) case: usize,
    /// Percent time operable.
    pub(crate) pto: Vec<Option<f64>>,
    /// The limit on the worst ratio.
    pub(crate) limit: Vec<Option<HsLimit>>,
}

/// The cases of one (station, footprint) that differ in person or load.
#[derive(Clone, Debug)]
pub(crate) struct ComparisonGroup {
    /// Station (index into the study's).
    pub(crate) station: usize,
    /// Footprint (index into the study's).
    pub(crate) footprint: usize,
    /// The variants, the reference first.
    pub(crate) variants: Vec<Variant>,
}

/// What the comparison leaves for the report.
pub(crate) struct ComparisonOut {
    /// The groups shown (at most [`COMPARISON_GROUPS_SHOWN`]).
    pub(crate) groups: Vec<ComparisonGroup>,
    /// Groups in all.
    pub(crate) total_groups: usize,
    /// The first [`REPORT_ROWS`] rows of `comparison.csv`.
    pub(crate) head: Table,
    /// Its number of rows.
    pub(crate) rows: usize,
}

/// How a variant is named: its person and load.
pub(crate) fn variant_label(study: &Study, k: &CaseKey) -> String {
    format!(
        "person {}, load {}",
        study.persons[k.person].name, study.loads[k.load].name
    )
}

/// The schema of `comparison.csv`.
pub(crate) fn comparison_schema() -> Result<TableSchema> {
    use ColumnKind::*;
    Ok(TableSchema::new(vec![
        ColumnSpec::new("station", Str),
        ColumnSpec::new("footprint", Str),
        ColumnSpec::new("person", Str),
        ColumnSpec::new("load", Str),
        ColumnSpec::new("reference_person", Str),
        ColumnSpec::new("reference_load", Str),
        ColumnSpec::new("speed_kn", F64),
        ColumnSpec::new("heading_deg", F64),
        ColumnSpec::nullable("pto_percent", F64),
        ColumnSpec::nullable("reference_pto_percent", F64),
        ColumnSpec::nullable("pto_difference_pp", F64),
        ColumnSpec::nullable("limiting_hs_m", F64),
        ColumnSpec::nullable("limiting_hs_status", Str),
        ColumnSpec::nullable("reference_limiting_hs_m", F64),
        ColumnSpec::nullable("reference_limiting_hs_status", Str),
        ColumnSpec::nullable("limiting_hs_difference_m", F64),
    ])?)
}

/// The (station, footprint) groups of more than one case, in key order:
/// positions in `keys` (sorted), the reference first.
pub(crate) fn comparison_sets(keys: &[CaseKey]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = vec![];
    let mut sets: std::collections::BTreeMap<(usize, usize), Vec<usize>> = Default::default();
    for (p, k) in keys.iter().enumerate() {
        sets.entry((k.station, k.footprint)).or_default().push(p);
    }
    for (_, v) in sets {
        if v.len() > 1 {
            out.push(v);
        }
    }
    out
}

/// Writes `comparison.csv` (nothing when no station has more than one
/// person or load) from the folded groups.
pub(crate) fn write_comparison(
    study: &Study,
    groups: &mut FoldedGroups,
    path: &Path,
) -> Result<Option<ComparisonOut>> {
    let sets = comparison_sets(&groups.keys);
    if sets.is_empty() {
        return Ok(None);
    }
    let (nv, nh) = (study.speeds.len(), study.headings.len());
    let schema = comparison_schema()?;
    let mut csv = CsvAppender::create(path, schema.clone())?;
    let mut head = TableBuilder::new(schema);
    let mut shown = vec![];
    let mut rows = CaseRows {
        first: 0,
        n: 0,
        record: 0,
        buf: Vec::new(),
    };
    for set in &sets {
        let mut variants = vec![];
        for &p in set {
            groups.read(p, 1, &mut rows)?;
            let mut v = Variant {
                case: p,
                pto: vec![None; nv * nh],
                limit: vec![None; nv * nh],
            };
            for speed in 0..nv {
                for heading in 0..nh {
                    if let Some(g) = groups.row(&rows, p, speed, heading) {
                        v.pto[speed * nh + heading] = g.pto;
                        v.limit[speed * nh + heading] = g.hs_limit;
                    }
                }
            }
            variants.push(v);
        }
        let r = &variants[0];
        let rk = groups.keys[r.case];
        for v in &variants[1..] {
            let k = groups.keys[v.case];
            for speed in 0..nv {
                for heading in 0..nh {
                    let i = speed * nh + heading;
                    let diff = |a: Option<f64>, b: Option<f64>| match (a, b) {
                        (Some(a), Some(b)) => Value::F64(a - b),
                        _ => Value::Null,
                    };
                    let status = |l: Option<HsLimit>| {
                        l.as_ref().map_or(Value::Null, |l| Value::Str(hs_status(l)))
                    };
                    let row = [
                        Value::Str(&study.stations[k.station].name),
                        Value::Str(&study.footprints[k.footprint].name),
                        Value::Str(&study.persons[k.person].name),
                        Value::Str(&study.loads[k.load].name),
                        Value::Str(&study.persons[rk.person].name),
                        Value::Str(&study.loads[rk.load].name),
                        Value::F64(study.speeds_kn[speed]),
                        Value::F64(study.headings_deg[heading]),
                        opt(v.pto[i]),
                        opt(r.pto[i]),
                        diff(v.pto[i], r.pto[i]),
                        opt(finite_hs(v.limit[i])),
                        status(v.limit[i]),
                        opt(finite_hs(r.limit[i])),
                        status(r.limit[i]),
                        diff(finite_hs(v.limit[i]), finite_hs(r.limit[i])),
                    ];
                    csv.append_row(&row)?;
                    if head.n_rows() < REPORT_ROWS {
                        head.push_row(&row)?;
                    }
                }
            }
        }
        if shown.len() < COMPARISON_GROUPS_SHOWN {
            shown.push(ComparisonGroup {
                station: rk.station,
                footprint: rk.footprint,
                variants,
            });
        }
    }
    let n = usize::try_from(csv.finish()?).unwrap_or(usize::MAX);
    Ok(Some(ComparisonOut {
        groups: shown,
        total_groups: sets.len(),
        head: head.finish(),
        rows: n,
    }))
}

/// The plot of group `g` at speed `speed`: the limiting Hs against heading,
/// one line per variant (the drawn value of [`plot_hs`]: a heading whose
/// sea states all pass at the highest studied Hs, one failing from the
/// calmest at 0); `None` when no variant has two headings with a value.
pub(crate) fn comparison_plot(
    study: &Study,
    keys: &[CaseKey],
    g: &ComparisonGroup,
    speed: usize,
) -> Result<Option<XyPlot>> {
    let nh = study.headings.len();
    let mut order: Vec<usize> = (0..nh).collect();
    order.sort_by(|&a, &b| {
        study.headings_deg[a]
            .rem_euclid(360.0)
            .total_cmp(&study.headings_deg[b].rem_euclid(360.0))
    });
    let lines: Vec<XyLine> = g
        .variants
        .iter()
        .filter_map(|v| {
            let points: Vec<(f64, f64)> = order
                .iter()
                .filter_map(|&h| {
                    plot_hs(v.limit[speed * nh + h])
                        .map(|hs| (study.headings_deg[h].rem_euclid(360.0), hs))
                })
                .collect();
            (points.len() >= 2).then(|| XyLine {
                name: variant_label(study, &keys[v.case]),
                points,
            })
        })
        .collect();
    if lines.is_empty() {
        return Ok(None);
    }
    Ok(Some(XyPlot::new(
        comparison_title(study, g, speed),
        "heading (deg)",
        "limiting Hs (m)",
        lines,
        vec![],
        vec![],
    )?))
}

/// The title of a comparison plot.
pub(crate) fn comparison_title(study: &Study, g: &ComparisonGroup, speed: usize) -> String {
    let fp = if study.footprints.len() > 1 {
        format!(", footprint {}", study.footprints[g.footprint].name)
    } else {
        String::new()
    };
    format!(
        "{}{fp}: limiting Hs by variant at {} kn",
        study.stations[g.station].name,
        reports::render::format_number(study.speeds_kn[speed], 4)
    )
}

/// Draws the comparison plots (PNG and SVG in `dir`): per group shown and
/// speed; returns per group the (caption, SVG file) of its plots.
pub(crate) fn draw_comparisons(
    study: &Study,
    keys: &[CaseKey],
    cmp: &ComparisonOut,
    dir: &Path,
) -> Result<Vec<Vec<(String, PathBuf)>>> {
    use rayon::prelude::*;
    std::fs::create_dir_all(dir).map_err(|source| Error::io(dir, source))?;
    cmp.groups
        .par_iter()
        .map(|g| {
            let mut out = vec![];
            for speed in 0..study.speeds.len() {
                let Some(plot) = comparison_plot(study, keys, g, speed)? else {
                    continue;
                };
                let fp = if study.footprints.len() > 1 {
                    format!("-{}", study.footprints[g.footprint].name)
                } else {
                    String::new()
                };
                let stem = dir.join(format!(
                    "{}{fp}__compare_{}kn",
                    study.stations[g.station].name,
                    reports::render::format_number(study.speeds_kn[speed], 4)
                ));
                plot.write_png_and_svg_with(&stem, reports::Durability::Staged)?;
                let mut svg = stem.into_os_string();
                svg.push(".svg");
                out.push((
                    format!(
                        "{} (a heading whose sea states all pass is drawn at the highest \
                         studied Hs, one failing from the calmest at 0; comparison.csv gives \
                         the status)",
                        plot.title()
                    ),
                    PathBuf::from(svg),
                ));
            }
            Ok(out)
        })
        .collect()
}

/// Per variant of the groups shown: its operability index and the
/// difference from its group's reference, and its mean percent time
/// operable and difference.
pub(crate) fn comparison_summary(
    study: &Study,
    keys: &[CaseKey],
    cmp: &ComparisonOut,
    index: &[Option<f64>],
) -> Result<Table> {
    let (mut st, mut fp, mut pe, mut lo) = (vec![], vec![], vec![], vec![]);
    let (mut oi, mut doi, mut mean, mut dmean) = (vec![], vec![], vec![], vec![]);
    let avg = |v: &Variant| {
        let vals: Vec<f64> = v.pto.iter().flatten().copied().collect();
        (vals.len() == v.pto.len() && !vals.is_empty())
            .then(|| vals.iter().sum::<f64>() / vals.len() as f64)
    };
    for g in &cmp.groups {
        let r = &g.variants[0];
        for v in &g.variants {
            let k = keys[v.case];
            st.push(study.stations[k.station].name.clone());
            fp.push(study.footprints[k.footprint].name.clone());
            pe.push(study.persons[k.person].name.clone());
            lo.push(study.loads[k.load].name.clone());
            oi.push(index[v.case]);
            doi.push(index[v.case].zip(index[r.case]).map(|(a, b)| a - b));
            mean.push(avg(v));
            dmean.push(avg(v).zip(avg(r)).map(|(a, b)| a - b));
        }
    }
    Ok(Table::new(vec![
        reports::Column::str("station", st),
        reports::Column::str("footprint", fp),
        reports::Column::str("person", pe),
        reports::Column::str("load", lo),
        reports::Column::f64_nullable("operability_index_percent", oi),
        reports::Column::f64_nullable("index_difference_pp", doi),
        reports::Column::f64_nullable("mean_pto_percent", mean),
        reports::Column::f64_nullable("mean_pto_difference_pp", dmean),
    ])?)
}
