//! `cases.csv` / `cases.parquet`: the schema and one row per case.

use super::*;

/// The schema of `cases.csv` / `cases.parquet`.
pub fn case_schema() -> Result<TableSchema> {
    use ColumnKind::*;
    let mut cols = vec![
        ColumnSpec::new("case_id", Str),
        ColumnSpec::new("condition_id", Str),
        ColumnSpec::new("sea_state", Str),
        ColumnSpec::new("hs_m", F64),
        ColumnSpec::new("tp_s", F64),
        ColumnSpec::new("probability", F64),
        ColumnSpec::new("heading_deg", F64),
        ColumnSpec::new("speed_kn", F64),
        ColumnSpec::new("station", Str),
        ColumnSpec::new("person", Str),
        ColumnSpec::new("footprint", Str),
        ColumnSpec::new("load", Str),
        ColumnSpec::new("method", Str),
        ColumnSpec::new("seed", U64),
    ];
    for m in Mode::ALL {
        cols.push(ColumnSpec::nullable(
            format!("mii_per_min_{}", m.name()),
            F64,
        ));
    }
    cols.extend([
        ColumnSpec::nullable("mii_per_min_total", F64),
        ColumnSpec::nullable("spectral_mii_per_min_total", F64),
        ColumnSpec::nullable("spectral_validity", Str),
        ColumnSpec::nullable("spectral_p_nonlinear", F64),
        ColumnSpec::nullable("time_mii_per_min_total", F64),
        ColumnSpec::nullable("time_mii_ci95_low", F64),
        ColumnSpec::nullable("time_mii_ci95_high", F64),
        ColumnSpec::nullable("time_mii_events", U64),
        ColumnSpec::nullable("roll_rms_deg", F64),
        ColumnSpec::nullable("pitch_rms_deg", F64),
        ColumnSpec::nullable("vertical_acc_rms_m_s2", F64),
        ColumnSpec::nullable("lateral_acc_rms_m_s2", F64),
        ColumnSpec::nullable("longitudinal_acc_rms_m_s2", F64),
        ColumnSpec::nullable("msi_percent", F64),
        ColumnSpec::new("pass", Bool),
        ColumnSpec::nullable("limiting_criterion", Str),
        ColumnSpec::nullable("worst_ratio", F64),
        ColumnSpec::new("rao_fidelity", Str),
        ColumnSpec::nullable("error", Str),
    ]);
    Ok(TableSchema::new(cols)?)
}

/// The unit of each column of [`case_schema`] that has one (for the
/// Parquet file's `units` metadata): `m`, `s`, `deg`, `kn`, `m/s^2`, `%`,
/// `1/min`, `fraction`, `events`; columns without a unit are left out.
pub fn case_units() -> Result<Vec<(String, &'static str)>> {
    let schema = case_schema()?;
    Ok(schema
        .columns()
        .iter()
        .filter_map(|c| {
            let n = c.name.as_str();
            let unit = if n.starts_with("mii_per_min")
                || n.ends_with("mii_per_min_total")
                || n.starts_with("time_mii_ci95")
            {
                "1/min"
            } else if n == "time_mii_events" {
                "events"
            } else if n == "probability" {
                "fraction"
            } else if n.ends_with("_m_s2") {
                "m/s^2"
            } else if n.ends_with("_deg") {
                "deg"
            } else if n.ends_with("_kn") {
                "kn"
            } else if n.ends_with("_percent") {
                "%"
            } else if n.ends_with("_m") {
                "m"
            } else if n.ends_with("_s") {
                "s"
            } else {
                return None;
            };
            Some((n.to_string(), unit))
        })
        .collect())
}

/// The key/value metadata of `cases.parquet`: `units` (a JSON object,
/// column to unit) and `study_sha256` (of the study file's text as read;
/// of the built-in study's text for the built-in study).
pub(crate) fn parquet_metadata(study: &Study) -> Result<Vec<(String, String)>> {
    let units: serde_json::Map<String, serde_json::Value> = case_units()?
        .into_iter()
        .map(|(k, u)| (k, json!(u)))
        .collect();
    Ok(vec![
        ("units".into(), serde_json::Value::Object(units).to_string()),
        (
            "study_sha256".into(),
            reports::digest::sha256_hex(study.text.as_bytes()),
        ),
    ])
}

pub(crate) fn opt(v: Option<f64>) -> Value<'static> {
    v.map_or(Value::Null, Value::F64)
}

/// An optional float as a cell (null when absent).
fn cell(v: Option<f64>) -> Cell {
    v.map_or(Cell::Null, Cell::F64)
}

/// The `cases.csv` row of one case, as owned cells (what a part or a
/// checkpoint stores, so that the row is written from them later with the
/// same bytes).
pub(crate) fn case_cells(study: &Study, r: &CaseResult) -> Result<Vec<Cell>> {
    let c = matrix::condition(study, r.condition);
    let k = r
        .key
        .ok_or_else(|| Error::Internal("a case without keys".into()))?;
    let sea = &study.conditions[c.sea];
    let id = matrix::case_id(study, &c, &k);
    let cid = matrix::condition_id(study, &c);
    let seed = matrix::condition_seed(study, &c, 0);
    // A failed case reports its reason only: no rate, no statistic.
    let primary = if r.error.is_some() { None } else { r.primary() };
    let worst = r.evaluation.worst();
    let failed = r.error.is_some();
    let fidelity = study.rao(c.speed).fidelity().label();
    let ok = |v: f64| if failed { Cell::Null } else { Cell::F64(v) };
    let s = |t: &str| Cell::Str(t.to_string());
    let mut row: Vec<Cell> = vec![
        Cell::Str(id),
        Cell::Str(cid),
        s(&sea.label),
        Cell::F64(sea.hs),
        Cell::F64(sea.tp),
        Cell::F64(sea.probability),
        Cell::F64(study.headings_deg[c.heading]),
        Cell::F64(study.speeds_kn[c.speed]),
        s(&study.stations[k.station].name),
        s(&study.persons[k.person].name),
        s(&study.footprints[k.footprint].name),
        s(&study.loads[k.load].name),
        s(study.method.name()),
        Cell::U64(seed),
    ];
    for m in 0..Mode::ALL.len() {
        row.push(cell(primary.and_then(|p| p.by_mode[m])));
    }
    let (spectral, time) = if r.error.is_some() {
        (None, None)
    } else {
        (r.spectral.as_ref(), r.time.as_ref())
    };
    let ci = time.and_then(|t| t.ci95);
    let validity = match (&r.linear_validity, failed) {
        (Some(v), false) => Some(v),
        _ => None,
    };
    let validity_label =
        validity.map(|v| crate::sweep::spectral::validity_label(v, &study.linear_validity));
    row.extend([
        cell(primary.map(|p| p.total)),
        cell(spectral.map(|s| s.total)),
        validity_label.map_or(Cell::Null, Cell::Str),
        cell(validity.map(crate::sweep::spectral::nonlinear_probability)),
        cell(time.map(|s| s.total)),
        cell(ci.map(|c| c.0)),
        cell(ci.map(|c| c.1)),
        time.and_then(|t| t.events).map_or(Cell::Null, Cell::U64),
        // A failed case has no statistics: blank, never a misleading 0.
        ok(r.stats.roll_rms.to_degrees()),
        ok(r.stats.pitch_rms.to_degrees()),
        ok(r.stats.vertical_acc_rms),
        ok(r.stats.lateral_acc_rms),
        ok(r.longitudinal_acc_rms),
        if failed {
            Cell::Null
        } else {
            cell(r.stats.msi_percent)
        },
        Cell::Bool(!failed && r.evaluation.all_pass()),
        worst.map_or(Cell::Null, |w| s(&w.criterion)),
        cell(worst.map(|w| w.ratio)),
        s(fidelity),
        r.error.as_deref().map_or(Cell::Null, s),
    ]);
    Ok(row)
}

/// Write one case row from its cells.
pub(crate) fn append_cells(out: &mut CsvAppender, cells: &[Cell]) -> Result<()> {
    let row: Vec<Value<'_>> = cells.iter().map(Cell::value).collect();
    Ok(out.append_row(&row)?)
}
