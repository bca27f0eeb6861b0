//! `summary.json` of a sweep.

use super::*;

/// A case's name in `summary.json`: the station alone when the study has
/// one case per station, else `station/person/footprint[/load]`.
pub(crate) fn summary_name(study: &Study, k: &CaseKey) -> String {
    let st = &study.stations[k.station].name;
    if study.persons.len() * study.footprints.len() * study.loads.len() == 1 {
        return st.clone();
    }
    let mut name = format!(
        "{st}/{}/{}",
        study.persons[k.person].name, study.footprints[k.footprint].name
    );
    if study.loads_given {
        name.push('/');
        name.push_str(&study.loads[k.load].name);
    }
    name
}

/// `summary.json`; `index` is the operability index of each of the sorted `keys`.
pub(crate) fn summary_json(
    study: &Study,
    digest: &str,
    keys: &[CaseKey],
    index: &[Option<f64>],
    cases: u64,
    failed: u64,
) -> Result<serde_json::Value> {
    let mut per_station = serde_json::Map::new();
    let mut all = vec![];
    // The overall index is the mean in the order of the case list.
    for k in matrix::cases_of(study) {
        let oi = keys
            .binary_search(&k)
            .ok()
            .and_then(|p| index.get(p).copied())
            .flatten();
        if let Some(v) = oi {
            all.push(v);
        }
        per_station.insert(
            summary_name(study, &k),
            json!({ "operability_index_percent": oi }),
        );
    }
    let overall = if all.is_empty() {
        None
    } else {
        Some(all.iter().sum::<f64>() / all.len() as f64)
    };
    let covered: f64 = study.conditions.iter().map(|c| c.probability).sum();
    Ok(json!({
        "title": study.title,
        "study": study.path.as_ref().map_or("builtin:default".to_string(), |p| p.display().to_string()),
        "study_sha256": digest,
        "method": study.method.name(),
        "ship": { "rao": study.rao_label, "speeds_kn": study.speeds_kn, "lpp_m": study.lpp },
        "seaway": {
            "area": study.area_label,
            "sea_states": study.conditions.iter().map(|c| json!({"label": c.label, "hs_m": c.hs, "tp_s": c.tp, "probability": c.probability})).collect::<Vec<_>>(),
            "probability_covered": covered,
        },
        "headings_deg": study.headings_deg,
        "criteria": { "set": study.criteria.name, "confirmed": study.criteria.confirmed, "source": study.criteria.source },
        "cases": cases,
        "failed_cases": failed,
        "operability_index_percent": { "overall": overall, "stations": per_station },
        "note": "operability index: weighted mean over speeds and headings of the percent time operable, the sea-state probabilities of the study's sea states (their sum is probability_covered); overall: mean over stations",
        "mii_version": env!("CARGO_PKG_VERSION"),
        "defaults": study.defaults.to_json(),
        "notes": study.notes,
    }))
}
