//! `report.html` of a sweep.

use super::*;

/// What `report.html` shows besides the study.
pub(crate) struct ReportParts<'a> {
    /// `operability.csv`'s head, the percent-time-operable table and the
    /// envelope.
    pub(crate) op: &'a OperabilityOut,
    /// `summary.json`.
    pub(crate) summary: &'a serde_json::Value,
    /// The polars drawn.
    pub(crate) plots: &'a [PolarFigure],
    /// The envelope plots drawn: (caption, SVG file).
    pub(crate) envelope_plots: &'a [(String, PathBuf)],
    /// `comparison.csv`, when a station has several persons or loads.
    pub(crate) comparison: Option<&'a ComparisonOut>,
    /// Per comparison group shown, its plots: (caption, SVG file).
    pub(crate) comparison_plots: &'a [Vec<(String, PathBuf)>],
    /// The cases (the folded groups' sorted keys).
    pub(crate) keys: &'a [CaseKey],
}

pub(crate) fn write_report(study: &Study, parts: &ReportParts<'_>, path: &Path) -> Result<()> {
    let (op_head, op_rows, summary, plots, keys) = (
        &parts.op.head,
        parts.op.rows,
        parts.summary,
        parts.plots,
        parts.keys,
    );
    let mut page = ReportPage::new(&study.title);
    page.subtitle(format!(
        "mii {} sweep, {} method",
        env!("CARGO_PKG_VERSION"),
        study.method.name()
    ));
    let oi = summary["operability_index_percent"]["overall"].as_f64();
    page.section("Summary").summary(
        "Study",
        &[
            SummaryItem::text("Ship RAOs", &study.rao_label),
            SummaryItem::text("Sea area", &study.area_label),
            SummaryItem::number("Cases", summary["cases"].as_f64().unwrap_or(0.0), ""),
            SummaryItem::number(
                "Failed cases",
                summary["failed_cases"].as_f64().unwrap_or(0.0),
                "",
            ),
            SummaryItem::number("Overall operability index", oi.unwrap_or(0.0), "%"),
            SummaryItem::text(
                "Criteria",
                format!(
                    "{} ({})",
                    study.criteria.name,
                    if study.criteria.confirmed {
                        "confirmed"
                    } else {
                        "recalled values, to confirm"
                    }
                ),
            ),
        ],
    );
    page.section("Operability polars");
    page.begin_figures();
    for f in plots.iter().filter(|f| f.criterion.is_none()) {
        page.figure_svg_file(&f.caption, &f.svg)?;
    }
    page.end_figures();
    per_criterion_polars(&mut page, study, plots, keys)?;
    if let Some(cmp) = parts.comparison {
        comparison_section(&mut page, study, parts, cmp)?;
    }
    page.section("Operability");
    page.paragraph(
        "limiting_hs_m: the lowest Hs at which the worst criterion ratio reaches 1, interpolated \
         between the studied sea states and never extrapolated (empty, with limiting_hs_status \
         above_highest_studied or below_lowest_studied, when outside them); limiting_criterion \
         names the criterion that limits there. Per criterion in limiting.csv.",
    );
    page.begin_details(&format!(
        "Limiting sea state, limiting Hs and criterion, percent time operable ({op_rows} rows)"
    ));
    page.table_head(
        "Limiting sea state, criterion and percent time operable",
        op_head,
        op_rows,
    );
    page.end_details();
    page.begin_details(&format!(
        "Percent time operable per station, case, speed (rows) and heading (columns) ({} rows)",
        parts.op.pto.n_rows()
    ));
    page.table(
        "Percent time operable (%) per station, speed and heading",
        &parts.op.pto,
        None,
    );
    page.end_details();
    if let Some(env) = &parts.op.envelope {
        envelope_section(&mut page, env, parts.envelope_plots)?;
    }
    page.section("Stations, persons and loads");
    page.table("Stations", &station_table(study)?, None);
    let cases = case_table(study)?;
    page.begin_details(&format!(
        "Cases: every person, footprint and load studied at each station ({} rows)",
        cases.n_rows()
    ));
    page.table("Cases", &cases, None);
    page.end_details();
    page.section("Criteria");
    page.paragraph(&format!(
        "{}: {} ({}{}).",
        study.criteria.name,
        study.criteria.title,
        study.criteria.source,
        study
            .criteria
            .edition
            .as_ref()
            .map_or_else(String::new, |e| format!(", {e}"))
    ));
    page.table(
        "Criteria used: value and source",
        &criteria_table(study)?,
        None,
    );
    page.section("Inputs").code_block("Study file", &study.text);
    page.write(path)?;
    Ok(())
}

/// One row per station: position, model axes, roles and what is studied there.
fn station_table(study: &Study) -> Result<Table> {
    let st = &study.stations;
    let names = |ids: &[usize], of: &dyn Fn(usize) -> String| {
        ids.iter().map(|&i| of(i)).collect::<Vec<_>>().join(", ")
    };
    Ok(Table::new(vec![
        reports::Column::str("station", st.iter().map(|s| s.name.as_str()).collect()),
        reports::Column::f64("x_m", st.iter().map(|s| s.frame.position.x()).collect()),
        reports::Column::f64("y_m", st.iter().map(|s| s.frame.position.y()).collect()),
        reports::Column::f64("z_m", st.iter().map(|s| s.frame.position.z()).collect()),
        reports::Column::f64(
            "beta_deg",
            st.iter().map(|s| s.frame.beta.to_degrees()).collect(),
        ),
        reports::Column::str(
            "roles",
            st.iter().map(|s| s.roles.join(", ")).collect::<Vec<_>>(),
        ),
        reports::Column::str(
            "persons",
            st.iter()
                .map(|s| names(&s.persons, &|i| study.persons[i].name.clone()))
                .collect::<Vec<_>>(),
        ),
        reports::Column::str(
            "loads",
            st.iter()
                .map(|s| names(&s.loads, &|i| study.loads[i].name.clone()))
                .collect::<Vec<_>>(),
        ),
    ])?)
}

/// One row per case (station, person, footprint, load) with its model.
fn case_table(study: &Study) -> Result<Table> {
    let mut keys = matrix::cases_of(study);
    keys.sort_unstable();
    keys.dedup();
    let col = |f: &dyn Fn(&CaseKey) -> String| keys.iter().map(f).collect::<Vec<_>>();
    Ok(Table::new(vec![
        reports::Column::str("station", col(&|k| study.stations[k.station].name.clone())),
        reports::Column::str("person", col(&|k| study.persons[k.person].name.clone())),
        reports::Column::str(
            "person_model",
            col(&|k| {
                if study.persons[k.person].spec.model.is_dynamic() {
                    "pendulum".into()
                } else {
                    "graham".into()
                }
            }),
        ),
        reports::Column::str(
            "footprint",
            col(&|k| study.footprints[k.footprint].name.clone()),
        ),
        reports::Column::str("load", col(&|k| study.loads[k.load].name.clone())),
    ])?)
}

/// One row per criterion: what it limits, its statistic, limit, unit,
/// source and whether the value is confirmed.
fn criteria_table(study: &Study) -> Result<Table> {
    let c = &study.criteria.criteria;
    let limit = |l: &criteria::sets::Limit| match l {
        criteria::sets::Limit::Value(v) => reports::render::format_number(*v, 4),
        criteria::sets::Limit::ByLength(pts) => pts
            .iter()
            .map(|(l, v)| {
                format!(
                    "{} at L = {} m",
                    reports::render::format_number(*v, 4),
                    reports::render::format_number(*l, 4)
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
    };
    Ok(Table::new(vec![
        reports::Column::str("criterion", c.iter().map(|c| c.name.as_str()).collect()),
        reports::Column::str("quantity", c.iter().map(|c| c.quantity.name()).collect()),
        reports::Column::str("statistic", c.iter().map(|c| c.statistic.name()).collect()),
        reports::Column::str(
            "limit",
            c.iter().map(|c| limit(&c.limit)).collect::<Vec<_>>(),
        ),
        reports::Column::str("unit", c.iter().map(|c| c.unit.name()).collect()),
        reports::Column::str("source", c.iter().map(|c| c.source.as_str()).collect()),
        reports::Column::bool("confirmed", c.iter().map(|c| c.confirmed).collect()),
    ])?)
}

/// Per-criterion polars inlined in the report when there are at most this
/// many (else listed with their files only, to keep the page light).
pub(crate) const PER_CRITERION_INLINE: usize = 60;

/// The per-criterion polars: a table naming each (station, person,
/// footprint, load, criterion) and its file, and, for a study with at most
/// [`PER_CRITERION_INLINE`] of them, the figures of each case in a
/// collapsible block.
fn per_criterion_polars(
    page: &mut ReportPage,
    study: &Study,
    plots: &[PolarFigure],
    keys: &[CaseKey],
) -> Result<()> {
    let per: Vec<&PolarFigure> = plots.iter().filter(|f| f.criterion.is_some()).collect();
    if per.is_empty() {
        return Ok(());
    }
    page.subheading("Per-criterion polars");
    let col = |f: &dyn Fn(&PolarFigure) -> String| per.iter().map(|p| f(p)).collect::<Vec<_>>();
    let key = |p: &PolarFigure| keys[p.case];
    let table = Table::new(vec![
        reports::Column::str(
            "station",
            col(&|p| study.stations[key(p).station].name.clone()),
        ),
        reports::Column::str(
            "person",
            col(&|p| study.persons[key(p).person].name.clone()),
        ),
        reports::Column::str(
            "footprint",
            col(&|p| study.footprints[key(p).footprint].name.clone()),
        ),
        reports::Column::str("load", col(&|p| study.loads[key(p).load].name.clone())),
        reports::Column::str(
            "criterion",
            col(&|p| {
                study.criteria.criteria[p.criterion.unwrap_or(0) as usize]
                    .name
                    .clone()
            }),
        ),
        reports::Column::str(
            "file",
            col(&|p| {
                format!(
                    "plots/{}",
                    p.svg.file_name().unwrap_or_default().to_string_lossy()
                )
            }),
        ),
    ])?;
    page.begin_details(&format!(
        "Per-criterion polar files ({} polars: limiting Hs of each criterion alone)",
        per.len()
    ));
    page.table("Per-criterion polars", &table, None);
    page.end_details();
    if per.len() > PER_CRITERION_INLINE {
        page.paragraph(&format!(
            "{} per-criterion polars: more than {PER_CRITERION_INLINE}, so they are in plots/ \
             (PNG and SVG) and not inlined here.",
            per.len()
        ));
        return Ok(());
    }
    let mut at = 0;
    while at < per.len() {
        let case = per[at].case;
        let n = per[at..].iter().take_while(|p| p.case == case).count();
        let k = keys[case];
        let label = CaseLabel::of(study, &k, true);
        page.begin_details(&format!(
            "{}{}: limiting Hs per criterion ({n} polars)",
            study.stations[k.station].name, label.title
        ));
        page.begin_figures();
        for p in &per[at..at + n] {
            page.figure_svg_file(&p.caption, &p.svg)?;
        }
        page.end_figures();
        page.end_details();
        at += n;
    }
    Ok(())
}

/// The "limiting Hs against Tp" envelope of a scatter-diagram seaway: the
/// plots and the head of `envelope.csv`.
fn envelope_section(
    page: &mut ReportPage,
    env: &EnvelopeOut,
    plots: &[(String, PathBuf)],
) -> Result<()> {
    page.section("Limiting Hs against Tp");
    page.paragraph(&format!(
        "The seaway is a scatter diagram: per peak period Tp ({} periods, {} s to {} s), the \
         limiting Hs over that period's cells alone, on the worst criterion ratio, interpolated \
         between the cells' Hs and never extrapolated (envelope.csv: empty limiting_hs_m with \
         limiting_hs_status above_highest_studied or below_lowest_studied when outside them).",
        env.tps.len(),
        reports::render::format_number(env.tps.first().copied().unwrap_or(0.0), 4),
        reports::render::format_number(env.tps.last().copied().unwrap_or(0.0), 4),
    ));
    page.begin_figures();
    for (caption, svg) in plots {
        page.figure_svg_file(caption, svg)?;
    }
    page.end_figures();
    page.begin_details(&format!(
        "Limiting Hs per peak period, speed and heading ({} rows)",
        env.rows
    ));
    page.table_head("Limiting Hs against Tp (envelope.csv)", &env.head, env.rows);
    page.end_details();
    Ok(())
}

/// The side-by-side comparisons: the variants' operability indices and
/// their differences, per group the variants' polars side by side and the
/// limiting Hs against heading with the variants overlaid, and the head of
/// `comparison.csv`.
fn comparison_section(
    page: &mut ReportPage,
    study: &Study,
    parts: &ReportParts<'_>,
    cmp: &ComparisonOut,
) -> Result<()> {
    page.section("Comparisons: persons and loads side by side");
    page.paragraph(&format!(
        "Each station and footprint with more than one person or load ({} groups{}): the \
         variants (person and load) against the group's reference, its first person and load \
         (e.g. default against tuned thresholds, block against pendulum, without and with a \
         load). Differences are the variant's value minus the reference's: percentage points \
         (pp) of time operable, metres of limiting Hs (comparison.csv; a limiting Hs outside \
         the studied sea states has no difference).",
        cmp.total_groups,
        if cmp.total_groups > cmp.groups.len() {
            format!(", the first {} shown here", cmp.groups.len())
        } else {
            String::new()
        }
    ));
    page.table(
        "Operability index and mean percent time operable by variant, with the difference from \
         the reference (first row of each group)",
        &comparison_summary(study, parts.keys, cmp, &parts.op.index)?,
        None,
    );
    for (gi, g) in cmp.groups.iter().enumerate() {
        let fp = if study.footprints.len() > 1 {
            format!(", footprint {}", study.footprints[g.footprint].name)
        } else {
            String::new()
        };
        page.subheading(&format!(
            "{}{fp}: {} variants ({})",
            study.stations[g.station].name,
            g.variants.len(),
            g.variants
                .iter()
                .map(|v| variant_label(study, &parts.keys[v.case]))
                .collect::<Vec<_>>()
                .join("; ")
        ));
        page.begin_figures();
        for v in &g.variants {
            if let Some(f) = parts
                .plots
                .iter()
                .find(|f| f.case == v.case && f.criterion.is_none())
            {
                page.figure_svg_file(&f.caption, &f.svg)?;
            }
        }
        for (caption, svg) in parts.comparison_plots.get(gi).into_iter().flatten() {
            page.figure_svg_file(caption, svg)?;
        }
        page.end_figures();
    }
    page.begin_details(&format!(
        "Differences per variant, speed and heading (comparison.csv, {} rows)",
        cmp.rows
    ));
    page.table_head(
        "Differences from the reference variant",
        &cmp.head,
        cmp.rows,
    );
    page.end_details();
    Ok(())
}
