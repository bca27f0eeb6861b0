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
    page.section("Operability").table_head(
        "Limiting sea state, criterion and percent time operable",
        op_head,
        op_rows,
    );
    page.section("Inputs").code_block("Study file", &study.text);
    page.write(path)?;
    Ok(())
}
