//! `report.html` of `mii calibrate`: the tables (thresholds with estimate,
//! interval, default and published values; nuisance parameters; the runs'
//! counts and goodness of fit; the study comparison when one ran) built from
//! calibration.json's value ([`tables`], no I/O), and the page with the
//! figures inlined ([`write_report`]).

use super::MODES;
use crate::error::Result;
use criteria::calibration::Calibration;
use reports::{Column, ReportPage, SummaryItem, Table};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The nuisance parameters of calibration.json, with units.
pub const NUISANCE: [(&str, &str); 4] = [
    ("detection_probability", ""),
    ("timing_sd_s", "s"),
    ("false_events_per_min", "1/min"),
    ("label_probability", ""),
];

/// The report's tables.
#[derive(Debug, Clone)]
pub struct Tables {
    /// One row per threshold.
    pub thresholds: Table,
    /// One row per nuisance parameter.
    pub nuisance: Table,
    /// calibration.csv: observed and predicted counts per run, station, mode.
    pub runs: Table,
    /// The fit's count rows: observed, model episodes and expected logged
    /// counts per run, station and kind.
    pub goodness: Table,
}

fn opt(v: &Value) -> Option<f64> {
    v.as_f64().filter(|x| x.is_finite())
}

/// The tables of the report from calibration.json's value and the fit.
pub fn tables(summary: &Value, cal: &Calibration) -> Result<Tables> {
    let th = &summary["thresholds"];
    let get = |m: &str, k: &str| opt(&th[m][k]);
    let thresholds = Table::new(vec![
        Column::str("mode", MODES.iter().map(|m| m.name()).collect()),
        Column::bool(
            "fitted",
            MODES
                .iter()
                .map(|m| th[m.name()]["fitted"].as_bool().unwrap_or(false))
                .collect(),
        ),
        Column::f64_nullable(
            "estimate",
            MODES.iter().map(|m| get(m.name(), "estimate")).collect(),
        ),
        Column::f64_nullable(
            "ci95_low",
            MODES.iter().map(|m| get(m.name(), "ci95_low")).collect(),
        ),
        Column::f64_nullable(
            "ci95_high",
            MODES.iter().map(|m| get(m.name(), "ci95_high")).collect(),
        ),
        Column::f64_nullable(
            "index_error_sd",
            MODES
                .iter()
                .map(|m| get(m.name(), "index_error_sd"))
                .collect(),
        ),
        Column::f64_nullable(
            "default",
            MODES.iter().map(|m| get(m.name(), "default")).collect(),
        ),
        Column::f64_nullable(
            "published",
            MODES
                .iter()
                .map(|m| opt(&th[m.name()]["published"]["value"]))
                .collect(),
        ),
        Column::str(
            "published_source",
            MODES
                .iter()
                .map(|m| {
                    th[m.name()]["published"]["source"]
                        .as_str()
                        .unwrap_or("")
                        .to_string()
                })
                .collect(),
        ),
    ])?;
    let nuisance = Table::new(vec![
        Column::str("parameter", NUISANCE.iter().map(|n| n.0).collect()),
        Column::f64_nullable(
            "estimate",
            NUISANCE
                .iter()
                .map(|n| opt(&summary[n.0]["estimate"]))
                .collect(),
        ),
        Column::f64_nullable(
            "ci95_low",
            NUISANCE
                .iter()
                .map(|n| opt(&summary[n.0]["ci95_low"]))
                .collect(),
        ),
        Column::f64_nullable(
            "ci95_high",
            NUISANCE
                .iter()
                .map(|n| opt(&summary[n.0]["ci95_high"]))
                .collect(),
        ),
        Column::str("unit", NUISANCE.iter().map(|n| n.1).collect()),
    ])?;
    let rows = summary["runs"].as_array().cloned().unwrap_or_default();
    let s = |k: &str| -> Vec<String> {
        rows.iter()
            .map(|r| r[k].as_str().unwrap_or("").to_string())
            .collect()
    };
    let u = |k: &str| -> Vec<u64> { rows.iter().map(|r| r[k].as_u64().unwrap_or(0)).collect() };
    let runs = Table::new(vec![
        Column::str("name", s("name")),
        Column::str("station", s("station")),
        Column::str("mode", s("mode")),
        Column::u64("observed", u("observed")),
        Column::u64("predicted_default", u("predicted_default")),
        Column::u64("predicted_tuned", u("predicted_tuned")),
    ])?;
    let goodness = Table::new(vec![
        Column::str("run", cal.counts.iter().map(|c| c.run.clone()).collect()),
        Column::str(
            "station",
            cal.counts.iter().map(|c| c.station.clone()).collect(),
        ),
        Column::str("kind", cal.counts.iter().map(|c| c.kind.name()).collect()),
        Column::u64("observed", cal.counts.iter().map(|c| c.observed).collect()),
        Column::u64(
            "model_episodes",
            cal.counts.iter().map(|c| c.episodes).collect(),
        ),
        Column::f64_nullable(
            "expected_logged",
            cal.counts
                .iter()
                .map(|c| Some(c.expected).filter(|e| e.is_finite()))
                .collect(),
        ),
    ])?;
    Ok(Tables {
        thresholds,
        nuisance,
        runs,
        goodness,
    })
}

/// What goes on the page besides the tables.
pub struct Page<'a> {
    /// calibration.json's value.
    pub summary: &'a Value,
    /// The trials file as read.
    pub trials_text: &'a str,
    /// `(caption, SVG file)` of the profiles and of the timelines.
    pub figures: &'a [Vec<(String, PathBuf)>; 2],
    /// The study comparison table and its study file, when `--study` ran.
    pub comparison: Option<(&'a Table, &'a str)>,
}

/// Writes `report.html` to `path` (atomically).
pub fn write_report(page_in: &Page, tables: &Tables, path: &Path) -> Result<()> {
    let v = page_in.summary;
    let title = v["title"]
        .as_str()
        .unwrap_or("Calibration against sea trials");
    let mut page = ReportPage::new(title);
    page.subtitle(format!(
        "mii {} calibrate: {}",
        env!("CARGO_PKG_VERSION"),
        v["trials"].as_str().unwrap_or("")
    ));
    page.section("Summary").summary(
        "Trials",
        &[
            SummaryItem::number("Events logged", v["events"].as_f64().unwrap_or(0.0), ""),
            SummaryItem::number(
                "Observed time",
                v["observed_minutes"].as_f64().unwrap_or(0.0),
                "station-min",
            ),
            SummaryItem::number(
                "Log-likelihood",
                v["log_likelihood"].as_f64().unwrap_or(0.0),
                "",
            ),
            SummaryItem::text(
                "Fitted",
                v["fit"]
                    .as_array()
                    .map(|a| {
                        a.iter()
                            .filter_map(|x| x.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    })
                    .unwrap_or_default(),
            ),
        ],
    );
    page.paragraph(
        v["goodness_of_fit"]["statement"]
            .as_str()
            .unwrap_or("no goodness-of-fit statement"),
    );
    for n in v["notes"].as_array().into_iter().flatten() {
        if let Some(n) = n.as_str() {
            page.paragraph(&format!("Note: {n}"));
        }
    }
    page.section("Thresholds").table(
        "Thresholds (raw index units): maximum-likelihood estimate, 95% interval (profile \
         likelihood, widened for the index error of motion-sensor runs, index_error_sd; an \
         empty upper end: bounded from below only), the person's default and the published \
         value with its source",
        &tables.thresholds,
        None,
    );
    page.section("Observers").table(
        "Nuisance parameters: detection probability, timing spread, false events per minute \
         per station, probability that a logged MII carries its mode",
        &tables.nuisance,
        None,
    );
    page.section("Profile likelihoods");
    page.begin_figures();
    for (caption, svg) in &page_in.figures[0] {
        page.figure_svg_file(caption, svg)?;
    }
    page.end_figures();
    page.section("Runs").table(
        "Observed events and predicted MII episodes per run, station and mode (calibration.csv)",
        &tables.runs,
        Some(2000),
    );
    page.table(
        "Goodness of fit: logged events, model episodes at the tuned thresholds and the \
         expected logged count (detection, labelling and false events included) per run, \
         station and kind",
        &tables.goodness,
        Some(2000),
    );
    let filters: Vec<(String, String)> = v["filter"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|f| {
            (
                f["run"].as_str().unwrap_or("").to_string(),
                f["filter"]
                    .as_str()
                    .unwrap_or("none (motion file, or sensor channels used as read)")
                    .to_string(),
            )
        })
        .collect();
    page.key_values("Filter per run", &filters);
    page.section("Timelines");
    for (caption, svg) in &page_in.figures[1] {
        page.figure_svg_file(caption, svg)?;
    }
    if let Some((table, study)) = page_in.comparison {
        page.section("Study comparison").table(
            &format!(
                "Operability index per person of the study {study} (mean over its stations, \
                 speeds and headings; see study/summary.json)"
            ),
            table,
            None,
        );
    }
    page.section("Inputs")
        .code_block("Trials file", page_in.trials_text);
    page.write(path)?;
    Ok(())
}
