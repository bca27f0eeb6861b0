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
        toml::Value::Array(items) => per_speed(items, speeds_kn, path, base),
        other => Err(cfg(
            path,
            format!(
                "ship.rao: expected a string, a table or a list of tables with speed_kn, got {}",
                other.type_str()
            ),
        )),
    }
}

/// `[ship] rao = [ { file, format, ..., speed_kn }, ... ]`: one RAO set per
/// ship speed (e.g. a forward-speed panel or strip code run at each speed).
/// The sets must share their wave frequencies and headings; the study's
/// speeds must lie within the sets' speeds (no extrapolation), and at a
/// speed between two sets the complex RAOs are interpolated linearly in
/// speed, value by value. Returns one set per study speed and a label that
/// names the sets' speeds.
fn per_speed(
    items: &[toml::Value],
    speeds_kn: &[f64],
    path: &Path,
    base: &Path,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    if items.is_empty() {
        return Err(cfg(
            path,
            "ship.rao = []: expected at least one { file, format, speed_kn } table",
        ));
    }
    let mut sets: Vec<(f64, Arc<RaoSet>)> = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let field = format!("ship.rao[{i}]");
        let toml::Value::Table(t) = item else {
            return Err(cfg(
                path,
                format!(
                    "{field}: expected a table {{ file, format, speed_kn }}, got {}",
                    item.type_str()
                ),
            ));
        };
        let speed = match num(t, "speed_kn", path)? {
            Some(v) if v.is_finite() && (0.0..=60.0).contains(&v) => v,
            Some(v) => {
                return Err(cfg(
                    path,
                    format!("{field}.speed_kn = {v}: expected a ship speed in 0 ..= 60 kn"),
                ));
            }
            None => {
                return Err(cfg(
                    path,
                    format!("{field}: expected speed_kn, the ship speed these RAOs are for (kn)"),
                ));
            }
        };
        if t.contains_key("particulars") {
            return Err(cfg(
                path,
                format!(
                    "{field}: the closed-form estimate is speed-dependent already: give \
                     rao = {{ particulars = {{ ... }} }} alone"
                ),
            ));
        }
        if let Some((prev, _)) = sets.last()
            && speed <= *prev
        {
            return Err(cfg(
                path,
                format!(
                    "{field}.speed_kn = {speed}: the sets must be listed by strictly increasing \
                     speed (the previous one is for {prev} kn)"
                ),
            ));
        }
        let mut t = t.clone();
        t.remove("speed_kn");
        let (mut one, _) = resolve_rao_table(&t, &[speed], path, base)
            .map_err(|e| cfg(path, format!("{field}: {}", strip_study(&e, path))))?;
        let set = one.remove(0);
        if let Some((s0, first)) = sets.first() {
            if set.omegas() != first.omegas() {
                return Err(cfg(
                    path,
                    format!(
                        "{field} ({speed} kn): its wave frequencies differ from those of the set \
                         for {s0} kn ({} against {} values, {:?} .. {:?} rad/s against \
                         {:?} .. {:?}); per-speed sets must share one frequency grid",
                        set.omegas().len(),
                        first.omegas().len(),
                        set.omegas().first(),
                        set.omegas().last(),
                        first.omegas().first(),
                        first.omegas().last()
                    ),
                ));
            }
            if set.headings() != first.headings() {
                return Err(cfg(
                    path,
                    format!(
                        "{field} ({speed} kn): its wave headings differ from those of the set \
                         for {s0} kn ({:?} against {:?} deg); per-speed sets must share one \
                         heading grid",
                        set.headings()
                            .iter()
                            .map(|h| h.to_degrees())
                            .collect::<Vec<_>>(),
                        first
                            .headings()
                            .iter()
                            .map(|h| h.to_degrees())
                            .collect::<Vec<_>>()
                    ),
                ));
            }
        }
        sets.push((speed, set));
    }
    let (lo, hi) = (sets[0].0, sets[sets.len() - 1].0);
    let mut out = Vec::with_capacity(speeds_kn.len());
    for &v in speeds_kn {
        if v < lo || v > hi {
            return Err(cfg(
                path,
                format!(
                    "ship.speeds_kn: {v} kn is outside the speeds of the RAO sets ({lo} to {hi} \
                     kn); RAOs are not extrapolated in speed: add a set for that speed or remove it"
                ),
            ));
        }
        // The first set at or above v: at v exactly when not above it.
        let j = sets.partition_point(|(s, _)| *s < v);
        if sets[j].0 <= v {
            out.push(sets[j].1.clone());
            continue;
        }
        let ((va, a), (vb, b)) = (&sets[j - 1], &sets[j]);
        out.push(Arc::new(
            interpolate_in_speed(a, b, (v - va) / (vb - va), *va, *vb, v)
                .map_err(|e| cfg(path, format!("ship.rao at {v} kn: {e}")))?,
        ));
    }
    let label = format!(
        "{} RAO sets at {} kn, linear in speed between them ({})",
        sets.len(),
        sets.iter()
            .map(|(s, _)| format!("{s}"))
            .collect::<Vec<_>>()
            .join(", "),
        sets[0].1.fidelity().label()
    );
    Ok((out, label))
}

/// An error's message without the study-file prefix (re-wrapped with the
/// list entry's field).
fn strip_study(e: &Error, path: &Path) -> String {
    let m = e.to_string();
    let prefix = format!("{}: ", path.display());
    m.strip_prefix(&prefix).map_or(m.clone(), str::to_string)
}

/// `(1 - f) a + f b`, value by value, of two sets on the same grid (`f` in
/// `(0, 1)`: the speed `v` between `va` and `vb` kn).
fn interpolate_in_speed(
    a: &RaoSet,
    b: &RaoSet,
    f: f64,
    va: f64,
    vb: f64,
    v: f64,
) -> std::result::Result<RaoSet, shipmotion::Error> {
    let nw = a.omegas().len();
    let mut values = Vec::with_capacity(a.headings().len() * nw);
    for ih in 0..a.headings().len() {
        for iw in 0..nw {
            let (x, y) = (a.value(ih, iw), b.value(ih, iw));
            values.push(std::array::from_fn(|k| x[k] * (1.0 - f) + y[k] * f));
        }
    }
    let mut prov = a.provenance().clone();
    prov.source = format!(
        "{v} kn: linear in speed between {va} kn ({}) and {vb} kn ({}), weight {f:.6} on the latter",
        a.provenance().source,
        b.provenance().source
    );
    RaoSet::new(a.omegas().to_vec(), a.headings().to_vec(), values, prov)
}
