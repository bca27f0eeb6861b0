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
        "ship": ship_json(study),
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

/// summary.json's `ship`: the RAO source, speeds, length and, when the
/// roll damping is linearised per sea state, every linearisation (sea
/// state, speed, heading of the RAO grid, equivalent amplitude, roll and
/// roll-rate standard deviations, mean frequency, viscous damping at it
/// and Ikeda's components there, iterations).
fn ship_json(study: &Study) -> serde_json::Value {
    let mut ship =
        json!({ "rao": study.rao_label, "speeds_kn": study.speeds_kn, "lpp_m": study.lpp });
    if !study.roll_linearisation.is_empty() {
        let rows: Vec<serde_json::Value> = study
            .roll_linearisation
            .iter()
            .map(|r| {
                let l = &r.linearisation;
                json!({
                    "sea_state": r.sea,
                    "speed_kn": r.speed_kn,
                    "heading_deg": r.heading_deg,
                    "roll_amplitude_deg": l.roll_amplitude.to_degrees(),
                    "roll_std_deg": l.roll_std.to_degrees(),
                    "roll_rate_std_deg_s": l.roll_rate_std.to_degrees(),
                    "mean_frequency_rad_s": l.mean_frequency,
                    "b44_viscous_n_m_s_rad": l.b44_viscous,
                    "ikeda_components_n_m_s_rad": l.components.map(|c| json!({
                        "friction": c.friction,
                        "lift": c.lift,
                        "eddy": c.eddy,
                        "bilge_keel_normal": c.bilge_keel_normal,
                        "bilge_keel_hull_pressure": c.bilge_keel_hull_pressure,
                    })),
                    "iterations": l.iterations,
                })
            })
            .collect();
        ship["roll_linearisation"] = serde_json::Value::Array(rows);
        ship["roll_linearisation_note"] = json!(
            "equivalent amplitude 1.880 x the roll standard deviation in the long-crested sea from each heading of the RAO grid (the study's spreading not used for the damping); Ikeda's components at the mean roll frequency"
        );
    }
    ship
}
