//! `report.html` of a sweep.

use super::*;

pub(crate) fn write_report(
    study: &Study,
    op_head: &Table,
    op_rows: usize,
    summary: &serde_json::Value,
    plots: &[(String, PathBuf)],
    path: &Path,
) -> Result<()> {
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
    for (caption, svg) in plots {
        page.figure_svg_file(caption, svg)?;
    }
    page.end_figures();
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
