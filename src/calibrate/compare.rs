//! `mii calibrate --study STUDY`: run an operability study holding several
//! persons side by side (typically the default, the published and the tuned
//! thresholds, `tuned-person.toml` pasted in) through the sweep's library
//! entry point ([`crate::sweep::output::run_study`], no subprocess), and
//! report the operability index each person's thresholds give.

use crate::error::{Error, Result};
use crate::study::Study;
use crate::sweep::SweepOptions;
use crate::sweep::matrix::cases_of;
use crate::sweep::output::{run_study, summary::summary_name};
use reports::{Column, Table};
use serde_json::{Value, json};
use std::path::Path;

/// One person of the study: its thresholds (raw index units) and the mean
/// operability index over its cases.
#[derive(Debug, Clone, PartialEq)]
pub struct PersonOperability {
    /// The person's name in the study.
    pub person: String,
    /// Thresholds `[slide, tip_frontal, tip_sagittal, yaw]`.
    pub thresholds: [f64; 4],
    /// Mean over the person's cases (stations, footprints, loads) of the
    /// operability index, percent; `None` when no case has one.
    pub operability_index_percent: Option<f64>,
    /// Cases of this person with an index.
    pub cases: usize,
    /// Cases without one (failed, or no criterion applied).
    pub cases_without_index: usize,
}

/// Per person, the mean of the per-case operability indices of a sweep's
/// `summary.json` value (its `operability_index_percent.stations` map).
pub fn per_person(study: &Study, summary: &Value) -> Vec<PersonOperability> {
    let per_case = &summary["operability_index_percent"]["stations"];
    let mut out: Vec<PersonOperability> = study
        .persons
        .iter()
        .map(|p| {
            let t = &p.spec.thresholds;
            PersonOperability {
                person: p.name.clone(),
                thresholds: [t.slide, t.tip_frontal, t.tip_sagittal, t.yaw],
                operability_index_percent: None,
                cases: 0,
                cases_without_index: 0,
            }
        })
        .collect();
    let mut sums = vec![0.0; out.len()];
    for k in cases_of(study) {
        let name = summary_name(study, &k);
        match per_case[&name]["operability_index_percent"].as_f64() {
            Some(v) if v.is_finite() => {
                sums[k.person] += v;
                out[k.person].cases += 1;
            }
            _ => out[k.person].cases_without_index += 1,
        }
    }
    for (o, s) in out.iter_mut().zip(sums) {
        if o.cases > 0 {
            o.operability_index_percent = Some(s / o.cases as f64);
        }
    }
    out
}

/// The comparison as a table (one row per person).
pub fn comparison_table(rows: &[PersonOperability]) -> Result<Table> {
    let th = |k: usize| rows.iter().map(|r| r.thresholds[k]).collect::<Vec<_>>();
    Ok(Table::new(vec![
        Column::str("person", rows.iter().map(|r| r.person.clone()).collect()),
        Column::f64("slide", th(0)),
        Column::f64("tip_frontal", th(1)),
        Column::f64("tip_sagittal", th(2)),
        Column::f64("yaw", th(3)),
        Column::f64_nullable(
            "operability_index_percent",
            rows.iter().map(|r| r.operability_index_percent).collect(),
        ),
        Column::u64("cases", rows.iter().map(|r| r.cases as u64).collect()),
        Column::u64(
            "cases_without_index",
            rows.iter().map(|r| r.cases_without_index as u64).collect(),
        ),
    ])?)
}

/// The comparison for calibration.json.
pub fn comparison_json(study_path: &Path, rows: &[PersonOperability]) -> Value {
    json!({
        "study": study_path.display().to_string(),
        "output": "study",
        "persons": rows.iter().map(|r| json!({
            "person": r.person,
            "thresholds": {
                "slide": r.thresholds[0], "tip_frontal": r.thresholds[1],
                "tip_sagittal": r.thresholds[2], "yaw": r.thresholds[3],
            },
            "operability_index_percent": r.operability_index_percent,
            "cases": r.cases,
            "cases_without_index": r.cases_without_index,
        })).collect::<Vec<_>>(),
        "note": "operability index per person: the mean over the person's stations (and \
                 footprints, loads) of the study's operability index (see study/summary.json)",
    })
}

/// Load the study at `study_path`, run it into `target` (replacing it) and
/// compare its persons. Refuses a study with fewer than two persons.
pub fn run_comparison(study_path: &Path, target: &Path) -> Result<Vec<PersonOperability>> {
    let study = Study::load(study_path)?;
    if study.persons.len() < 2 {
        return Err(Error::config(
            study_path,
            format!(
                "{} [[persons]]: a comparison needs at least two (e.g. the default person and \
                 the tuned one from tuned-person.toml)",
                study.persons.len()
            ),
        ));
    }
    let opts = SweepOptions {
        shard: None,
        block: None,
    };
    let outcome = run_study(&study, target, true, &opts, &|_| {})?;
    if outcome.failed > 0 {
        return Err(Error::config(
            study_path,
            format!(
                "{} of {} cases failed (see {}/cases.csv)",
                outcome.failed,
                outcome.cases,
                target.display()
            ),
        ));
    }
    Ok(per_person(&study, &outcome.summary))
}
