//! The study's `[ship] rao`: the built-in frigate, an RAO file
//! (`{ file, format = "wamit4" | "csv" | "capytaine", length_scale, cg }`)
//! or the closed-form estimate from main particulars.

use crate::error::{Error, Result};
use shipmotion::rao::RaoSet;
use shipmotion::rao::estimate::{EstimateOptions, ShipParticulars, estimate_raos};
use shipmotion::rao::wamit::WamitOptions;
use std::path::Path;
use std::sync::Arc;

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::config(path, message)
}

/// An RAO file's error, named as the study field that points to it.
fn file_err(study: &Path, e: shipmotion::Error) -> Error {
    Error::config(study, format!("ship.rao.file: {e}"))
}

fn num(t: &toml::Table, key: &str, path: &Path) -> Result<Option<f64>> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(f)) => Ok(Some(*f)),
        Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
        Some(v) => Err(cfg(
            path,
            format!("ship.rao.{key}: expected a number, got {}", v.type_str()),
        )),
    }
}

/// The main particulars of `{ particulars = { ... } }` (m, -, s, fraction).
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParticulars {
    lpp: f64,
    beam: f64,
    draft: f64,
    cb: f64,
    cwp: f64,
    gm: f64,
    #[serde(default)]
    roll_period: Option<f64>,
    roll_damping: f64,
}

/// The closed-form estimate from main particulars, one RAO set per speed
/// (the estimate depends on the Froude number), labelled low fidelity.
fn particulars(
    v: &toml::Value,
    speeds_kn: &[f64],
    path: &Path,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    let p: RawParticulars = v
        .clone()
        .try_into()
        .map_err(|e| cfg(path, format!("ship.rao.particulars: {e}")))?;
    let sp = ShipParticulars {
        lpp: p.lpp,
        beam: p.beam,
        draft: p.draft,
        cb: p.cb,
        cwp: p.cwp,
        gm: p.gm,
        roll_period: p.roll_period,
        roll_damping: p.roll_damping,
    };
    let mut sets = Vec::new();
    for v in speeds_kn {
        let opts = EstimateOptions {
            speed: v * crate::spec::KNOT,
            ..EstimateOptions::default()
        };
        sets.push(Arc::new(
            estimate_raos(&sp, &opts)
                .map_err(|e| cfg(path, format!("ship.rao.particulars: {e}")))?,
        ));
    }
    Ok((
        sets,
        format!(
            "closed-form estimate from main particulars (Lpp {} m, B {} m, T {} m; LOW FIDELITY)",
            p.lpp, p.beam, p.draft
        ),
    ))
}

/// Which RAOs of a Capytaine dataset a study uses, made explicit: `roll_damping
/// = f` (fraction of critical: the RAOs rebuilt from the dataset's added
/// mass, damping, stiffness, inertia and excitation with that extra roll
/// damping) or `raos = "stored"` (the dataset's own `RAO` variable, with
/// whatever damping its writer chose).
fn capytaine_choice(
    t: &toml::Table,
    path: &Path,
) -> Result<shipmotion::rao::capytaine::CapytaineRaos> {
    use shipmotion::rao::capytaine::CapytaineRaos;
    use shipmotion::rao::equations::RollDamping;
    match (
        num(t, "roll_damping", path)?,
        t.get("raos").and_then(|v| v.as_str()),
    ) {
        (Some(_), Some(_)) => Err(cfg(
            path,
            "ship.rao: give roll_damping (RAOs rebuilt) or raos = \"stored\", not both",
        )),
        (Some(f), None) => {
            if !(f.is_finite() && (0.0..1.0).contains(&f)) {
                return Err(cfg(
                    path,
                    format!(
                        "ship.rao.roll_damping = {f}: expected a fraction of critical in 0 ..< 1"
                    ),
                ));
            }
            Ok(CapytaineRaos::Rebuilt {
                roll_damping: RollDamping::FractionOfCritical(f),
            })
        }
        (None, Some("stored")) => Ok(CapytaineRaos::Stored),
        (None, Some(other)) => Err(cfg(
            path,
            format!(
                "ship.rao.raos = {other:?}: expected \"stored\" (or give roll_damping instead)"
            ),
        )),
        (None, None) => Err(cfg(
            path,
            "ship.rao: a Capytaine dataset's roll damping must be chosen: roll_damping = <fraction \
             of critical> (the RAOs rebuilt from the dataset's coefficients with that damping) or \
             raos = \"stored\" (the dataset's own RAO variable, with whatever damping its writer used)",
        )),
    }
}

/// Resolve `{ file, format, ... }` or `{ particulars = { ... } }`. RAOs read from a file are the same for
/// every speed (zero-speed panel-code results used at the encounter
/// frequency).
fn resolve_rao_table(
    t: &toml::Table,
    speeds_kn: &[f64],
    path: &Path,
    base: &Path,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    if let Some(v) = t.get("particulars") {
        if t.len() > 1 {
            return Err(cfg(
                path,
                "ship.rao: give particulars alone, without file or format",
            ));
        }
        return particulars(v, speeds_kn, path);
    }
    for k in t.keys() {
        if ![
            "file",
            "format",
            "length_scale",
            "cg",
            "convention",
            "roll_damping",
            "raos",
        ]
        .contains(&k.as_str())
        {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.{k}: unknown field; expected file, format, length_scale, cg, \
                     convention, roll_damping, raos"
                ),
            ));
        }
    }
    let file = match t.get("file") {
        Some(toml::Value::String(s)) => base.join(s),
        _ => {
            return Err(cfg(
                path,
                "ship.rao: expected file = \"...\" (or rao = \"builtin:frigate\")",
            ));
        }
    };
    let format = match t.get("format") {
        Some(toml::Value::String(s)) => s.clone(),
        None => match file.extension().and_then(|e| e.to_str()) {
            Some("4") => "wamit4".into(),
            Some("csv") => "csv".into(),
            Some("nc") => "capytaine".into(),
            _ => {
                return Err(cfg(
                    path,
                    "ship.rao.format: expected \"wamit4\", \"csv\" or \"capytaine\"",
                ));
            }
        },
        Some(v) => {
            return Err(cfg(
                path,
                format!("ship.rao.format: expected a string, got {}", v.type_str()),
            ));
        }
    };
    if let Some(conv) = t.get("convention").and_then(|v| v.as_str())
        && conv != "wamit"
        && conv != "mii"
    {
        return Err(cfg(
            path,
            format!(
                "ship.rao.convention = {conv:?}: expected \"wamit\" or \"mii\" (the formats' own conventions are converted on import)"
            ),
        ));
    }
    if format != "capytaine" && (t.contains_key("roll_damping") || t.contains_key("raos")) {
        return Err(cfg(
            path,
            format!(
                "ship.rao: roll_damping and raos apply to format = \"capytaine\", not {format:?}"
            ),
        ));
    }
    let set = match format.as_str() {
        "wamit4" => {
            let opts = WamitOptions {
                length_scale: num(t, "length_scale", path)?.unwrap_or(1.0),
                ..WamitOptions::default()
            };
            let cg = match t.get("cg") {
                None => [0.0; 3],
                Some(v) => v
                    .clone()
                    .try_into::<[f64; 3]>()
                    .map_err(|e| cfg(path, format!("ship.rao.cg: expected [x, y, z] in m: {e}")))?,
            };
            shipmotion::rao::wamit::read_4(&file, &opts, cg).map_err(|e| file_err(path, e))?
        }
        "csv" => shipmotion::rao::csv::read_csv(&file).map_err(|e| file_err(path, e))?,
        "capytaine" => {
            let choice = capytaine_choice(t, path)?;
            shipmotion::rao::capytaine::CapytaineDataset::open(&file)
                .and_then(|d| d.raos(&choice))
                .map_err(|e| file_err(path, e))?
        }
        other => {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.format = {other:?}: expected \"wamit4\", \"csv\" or \"capytaine\""
                ),
            ));
        }
    };
    let label = format!("{} ({format}, {})", file.display(), set.fidelity().label());
    Ok((vec![Arc::new(set)], label))
}

/// The study's `[ship] rao` value: `"builtin:frigate"`, a file table
/// `{ file, format, length_scale }`, or `{ particulars = { ... } }`. Returns
/// the RAO set per speed and a label for reports.
pub fn resolve_rao(
    value: &toml::Value,
    speeds_kn: &[f64],
    path: &Path,
    base: &Path,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    match value {
        toml::Value::String(s) if s == "builtin:frigate" => {
            let set = RaoSet::builtin_frigate();
            let label = format!("built-in generic frigate ({})", set.fidelity().label());
            Ok((vec![Arc::new(set)], label))
        }
        toml::Value::String(s) => Err(cfg(
            path,
            format!(
                "ship.rao = {s:?}: expected \"builtin:frigate\", {{ file = ..., format = ... }} or {{ particulars = {{ ... }} }}"
            ),
        )),
        toml::Value::Table(t) => resolve_rao_table(t, speeds_kn, path, base),
        other => Err(cfg(
            path,
            format!(
                "ship.rao: expected a string or a table, got {}",
                other.type_str()
            ),
        )),
    }
}
