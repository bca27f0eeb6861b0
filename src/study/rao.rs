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

/// `[ship] rao = { hull = "HULL.toml" }`: the strip theory of `mii rao` run
/// on that hull file (docs/formats.md, "Hull file") at the study's own
/// speeds, so no interpolation in speed; the hull file's frequencies,
/// headings, mass, roll damping and reference point are used as written,
/// its `speeds_kn` / `froude` are not (the label says so). The RAOs are of
/// the hull file's `[output] reference_point` (default: G), from which the
/// study's stations are then given.
fn hull_raos(
    v: &toml::Value,
    speeds_kn: &[f64],
    path: &Path,
    base: &Path,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    let toml::Value::String(file) = v else {
        return Err(cfg(
            path,
            format!(
                "ship.rao.hull: expected the path of a hull file (\"hull.toml\"), got {}",
                v.type_str()
            ),
        ));
    };
    let hull_path = base.join(file);
    let wrap = |e: Error| match e {
        Error::Config { path: p, message } => Error::config(
            path,
            format!("ship.rao.hull = {file:?}: {}: {message}", p.display()),
        ),
        other => Error::config(path, format!("ship.rao.hull = {file:?}: {other}")),
    };
    let (hf, given) = hull_at_speeds(&hull_path, speeds_kn).map_err(wrap)?;
    let (model, sets) = crate::hull::compute(&hf).map_err(wrap)?;
    let label = hull_label(&hull_path, &given, &hf, &model);
    Ok((sets.into_iter().map(|s| Arc::new(s.raos)).collect(), label))
}

/// The RAO label of a hull file run at the study's speeds (`given`: the
/// hull file's own speeds, kn, not used).
fn hull_label(
    hull_path: &Path,
    given: &[String],
    hf: &crate::hull::HullFile,
    model: &shipmotion::strip::stf::StripModel,
) -> String {
    format!(
        "strip theory (Salvesen-Tuck-Faltinsen) from hull file {} at the study's speeds \
         (the hull file's speeds {} kn not used); {}; {}",
        hull_path.display(),
        given.join(", "),
        hf.input.roll_damping.label(),
        model.mass_check().note()
    )
}

/// The hull file at `hull_path` with the study's speeds in place of its
/// own (returned as given, for the label).
fn hull_at_speeds(
    hull_path: &Path,
    speeds_kn: &[f64],
) -> Result<(crate::hull::HullFile, Vec<String>)> {
    let mut hf = crate::hull::load(hull_path)?;
    let given: Vec<String> = hf.speeds_kn.iter().map(|s| format!("{s}")).collect();
    hf.conditions.speeds = speeds_kn.iter().map(|v| v * crate::spec::KNOT).collect();
    hf.speeds_kn = speeds_kn.to_vec();
    Ok((hf, given))
}

/// The roll damping of one sea state, speed and heading as linearised for
/// a study whose RAOs come from a hull file with `roll_damping =
/// "per-sea-state"` (written to `summary.json`).
#[derive(Debug, Clone, PartialEq)]
pub struct RollRecord {
    /// The sea condition's label.
    pub sea: String,
    /// Ship speed, kn.
    pub speed_kn: f64,
    /// Wave heading of the RAO grid, deg.
    pub heading_deg: f64,
    /// The linearisation.
    pub linearisation: shipmotion::strip::roll_iteration::RollLinearisation,
}

/// RAO sets per sea condition and speed, `sets[sea][speed]`, with Ikeda's
/// roll damping linearised at each sea state's roll amplitude per speed
/// and heading, and what was linearised.
#[derive(Debug, Clone, Default)]
pub struct PerSeaStateRaos {
    /// `sets[sea][speed]`.
    pub sets: Vec<Vec<Arc<RaoSet>>>,
    /// By sea, speed, heading.
    pub records: Vec<RollRecord>,
    /// The RAO source for reports (the hull file, speeds, mass check).
    pub label: String,
}

/// `[ship] rao = { hull = "HULL.toml", roll_damping = "per-sea-state" }`:
/// the hull file's roll damping must be Ikeda's; every grid point is solved
/// once ([`shipmotion::strip::sea_state::RollBasis`]) and each sea
/// condition of the study gets its own sets, the amplitude iterated per
/// speed and heading in the long-crested sea from that heading (the study's
/// spreading, if any, is not used for the damping). `None` for any other
/// `rao` value.
pub fn per_sea_state_raos(
    value: &toml::Value,
    speeds_kn: &[f64],
    conditions: &[super::SeaCondition],
    path: &Path,
    base: &Path,
) -> Result<Option<PerSeaStateRaos>> {
    let toml::Value::Table(t) = value else {
        return Ok(None);
    };
    let (Some(toml::Value::String(file)), Some(mode)) = (t.get("hull"), t.get("roll_damping"))
    else {
        if let (Some(_), Some(v)) = (t.get("hull"), t.get("roll_damping")) {
            return Err(cfg(
                path,
                format!("ship.rao.roll_damping = {v}: expected \"per-sea-state\""),
            ));
        }
        return Ok(None);
    };
    if mode.as_str() != Some("per-sea-state") {
        return Err(cfg(
            path,
            format!(
                "ship.rao.roll_damping = {mode}: expected \"per-sea-state\" (with hull; leave it out to use the hull file's roll damping as written)"
            ),
        ));
    }
    let hull_path = base.join(file);
    let wrap = |e: shipmotion::Error| {
        cfg(
            path,
            format!("ship.rao.hull = {file:?} (roll damping per sea state): {e}"),
        )
    };
    let (hf, given) = hull_at_speeds(&hull_path, speeds_kn)
        .map_err(|e| cfg(path, format!("ship.rao.hull = {file:?}: {e}")))?;
    if !matches!(
        hf.input.roll_damping,
        shipmotion::strip::stf::RollDampingModel::Ikeda { .. }
    ) {
        return Err(cfg(
            path,
            format!(
                "ship.rao.roll_damping = \"per-sea-state\": the hull file {} gives {}; per-sea-state damping needs [roll_damping] ikeda = {{ roll_amplitude_deg = ... }} (the starting amplitude)",
                hull_path.display(),
                hf.input.roll_damping.label()
            ),
        ));
    }
    let model =
        shipmotion::strip::stf::model_for_conditions(&hf.input, &hf.conditions).map_err(wrap)?;
    let basis =
        shipmotion::strip::sea_state::RollBasis::new(&model, &hf.conditions).map_err(wrap)?;
    let options = shipmotion::strip::roll_iteration::IterationOptions {
        initial_amplitude: match hf.input.roll_damping {
            shipmotion::strip::stf::RollDampingModel::Ikeda { roll_amplitude, .. } => {
                roll_amplitude
            }
            _ => unreachable!("checked above"),
        },
        ..Default::default()
    };
    let label = hf.offsets.display().to_string();
    let mut out = PerSeaStateRaos {
        label: hull_label(&hull_path, &given, &hf, &model)
            + "; Ikeda's roll damping linearised at each sea state's roll amplitude per speed and heading (summary.json ship.roll_linearisation)",
        ..PerSeaStateRaos::default()
    };
    for c in conditions {
        let spectrum = |w: f64| c.spectrum.density(w);
        let (sets, lins) = basis
            .rao_sets(&model, &spectrum, &options, &label, &c.label)
            .map_err(|e| {
                cfg(
                    path,
                    format!("ship.rao.hull = {file:?}, sea state {}: {e}", c.label),
                )
            })?;
        for l in lins {
            out.records.push(RollRecord {
                sea: c.label.clone(),
                speed_kn: l.speed / crate::spec::KNOT,
                heading_deg: l.heading.to_degrees(),
                linearisation: l,
            });
        }
        out.sets
            .push(sets.into_iter().map(|s| Arc::new(s.raos)).collect());
    }
    Ok(Some(out))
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
/// frequency), except a file with sets per speed (a CSV `speed_kn` column,
/// a Capytaine dataset with `forward_speed`). `listed_kn`: the entry's
/// `speed_kn` in a per-speed list, which a Capytaine dataset's nonzero
/// speed must agree with (its set at that speed is taken).
fn resolve_rao_table(
    t: &toml::Table,
    speeds_kn: &[f64],
    path: &Path,
    base: &Path,
    listed_kn: Option<f64>,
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
    if let Some(v) = t.get("hull") {
        if let Some(k) = t.keys().find(|k| *k != "hull" && *k != "roll_damping") {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.{k}: with hull (a hull file of `mii rao`) only roll_damping = \"per-sea-state\" may be given, not file, format or other fields"
                ),
            ));
        }
        if t.get("roll_damping").and_then(toml::Value::as_str) == Some("per-sea-state") {
            // Solved once per sea condition by `per_sea_state_raos` when the
            // conditions are known: no fixed-damping sets to build here.
            return Ok((Vec::new(), String::new()));
        }
        return hull_raos(v, speeds_kn, path, base);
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
            "mass_kg",
            "radii_of_gyration",
            "dialect",
            "rho",
            "g",
        ]
        .contains(&k.as_str())
        {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.{k}: unknown field; expected file, format, length_scale, cg, \
                     convention, roll_damping, raos, mass_kg, radii_of_gyration, dialect, rho, g"
                ),
            ));
        }
    }
    let file = match t.get("file") {
        Some(toml::Value::String(s)) => base.join(s),
        _ => {
            return Err(cfg(
                path,
                "ship.rao: expected file = \"...\" (or rao = \"builtin:frigate\" or \"builtin:frigate-panel\")",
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
    if format != "capytaine" && t.contains_key("raos") {
        return Err(cfg(
            path,
            format!("ship.rao: raos applies to format = \"capytaine\", not {format:?}"),
        ));
    }
    if format != "capytaine" && format != "wamit" && t.contains_key("roll_damping") {
        return Err(cfg(
            path,
            format!(
                "ship.rao: roll_damping applies to format = \"capytaine\" or \"wamit\", not \
                 {format:?}"
            ),
        ));
    }
    if format != "wamit" {
        for k in ["mass_kg", "radii_of_gyration", "dialect", "rho", "g"] {
            if t.contains_key(k) {
                return Err(cfg(
                    path,
                    format!(
                        "ship.rao.{k} applies to format = \"wamit\" (coefficient files solved \
                         for the RAOs), not {format:?}"
                    ),
                ));
            }
        }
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
        "csv" => {
            let mut sets =
                shipmotion::rao::csv::read_csv_by_speed(&file).map_err(|e| file_err(path, e))?;
            if sets.len() > 1 || sets[0].0.is_some() {
                // A speed_kn column: the file's sets per speed.
                let sets: Vec<(f64, Arc<RaoSet>)> = sets
                    .into_iter()
                    .map(|(v, s)| (v.unwrap_or(0.0), Arc::new(s)))
                    .collect();
                let (out, label) = by_speed(&sets, speeds_kn, path, "ship.rao.file", &|_| {
                    "ship.rao.file".into()
                })?;
                return Ok((
                    out,
                    format!("{} (csv with speed_kn: {label})", file.display()),
                ));
            }
            sets.remove(0).1
        }
        "wamit" => {
            let (set, used) = wamit_solved(t, &file, path)?;
            let label = format!(
                "{} (wamit .1/.3/.hst solved: {used}; {})",
                file.display(),
                set.fidelity().label()
            );
            return Ok((vec![Arc::new(set)], label));
        }
        "capytaine" => {
            let choice = capytaine_choice(t, path)?;
            let mut sets = shipmotion::rao::capytaine::CapytaineDataset::open(&file)
                .and_then(|d| d.raos_by_speed(&choice))
                .map_err(|e| file_err(path, e))?;
            if sets.len() > 1 || sets[0].0 != 0.0 {
                return capytaine_speeds(sets, &file, speeds_kn, path, listed_kn);
            }
            sets.remove(0).1
        }
        other => {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.format = {other:?}: expected \"wamit4\", \"wamit\", \"csv\" or \
                     \"capytaine\""
                ),
            ));
        }
    };
    let label = format!("{} ({format}, {})", file.display(), set.fidelity().label());
    Ok((vec![Arc::new(set)], label))
}

/// `[ship] rao` naming the built-in frigate's speed-dependent strip-theory
/// RAOs (0 to 30 kn, interpolated linearly in speed between its sets every
/// 5 kn; `shipmotion::rao::builtin::frigate_strip`).
pub const BUILTIN_FRIGATE: &str = "builtin:frigate";

/// `[ship] rao` naming the built-in frigate's zero-speed panel-code set
/// (Capytaine, 7% of critical roll damping; the same at every speed): the
/// cross-check of the strip theory at zero speed.
pub const BUILTIN_FRIGATE_PANEL: &str = "builtin:frigate-panel";

/// The study's `[ship] rao` value: `"builtin:frigate"`,
/// `"builtin:frigate-panel"`, a file table
/// `{ file, format, length_scale }`, or `{ particulars = { ... } }`. Returns
/// the RAO set per speed and a label for reports.
pub fn resolve_rao(
    value: &toml::Value,
    speeds_kn: &[f64],
    path: &Path,
    base: &Path,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    match value {
        toml::Value::String(s) if s == BUILTIN_FRIGATE => {
            let sets = shipmotion::rao::builtin::frigate_strip();
            let (out, label) = by_speed(
                sets,
                speeds_kn,
                path,
                "ship.rao = \"builtin:frigate\"",
                &|_| "ship.rao = \"builtin:frigate\"".into(),
            )?;
            Ok((
                out,
                format!(
                    "built-in generic frigate, strip theory with forward speed from its hull lines: {label}"
                ),
            ))
        }
        toml::Value::String(s) if s == BUILTIN_FRIGATE_PANEL => {
            let set = RaoSet::builtin_frigate();
            let label = format!(
                "built-in generic frigate, zero-speed panel code, the same set at every speed ({})",
                set.fidelity().label()
            );
            Ok((vec![Arc::new(set)], label))
        }
        toml::Value::String(s) => Err(cfg(
            path,
            format!(
                "ship.rao = {s:?}: expected \"{BUILTIN_FRIGATE}\", \"{BUILTIN_FRIGATE_PANEL}\", {{ file = ..., format = ... }} or {{ particulars = {{ ... }} }}"
            ),
        )),
        toml::Value::Table(t) => resolve_rao_table(t, speeds_kn, path, base, None),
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
        let (mut one, _) =
            resolve_rao_table(&t, &[speed], path, base, Some(speed)).map_err(|e| match e {
                Error::Config { path, message } => {
                    Error::config(path, format!("{field}: {message}"))
                }
                other => other,
            })?;
        let set = one.remove(0);
        sets.push((speed, set));
    }
    by_speed(&sets, speeds_kn, path, "ship.rao", &|i| {
        format!("ship.rao[{i}]")
    })
}

/// A Capytaine dataset's sets per forward speed (`(m/s, set)`, increasing):
/// in a per-speed list (`listed_kn`), the set whose speed agrees with the
/// entry's `speed_kn` (within 0.01 kn; refused otherwise, naming the file
/// and both speeds); alone, one set per study speed as for per-speed sets
/// ([`by_speed`]), a dataset speed within 0.01 kn of a study speed taken
/// as that speed (m/s in the file, kn in the study).
fn capytaine_speeds(
    sets: Vec<(f64, RaoSet)>,
    file: &Path,
    speeds_kn: &[f64],
    path: &Path,
    listed_kn: Option<f64>,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    const TOL_KN: f64 = 0.01;
    let kn = |u: f64| u / crate::spec::KNOT;
    let list = sets
        .iter()
        .map(|(u, _)| format!("{u} m/s ({:.3} kn)", kn(*u)))
        .collect::<Vec<_>>()
        .join(", ");
    if let Some(v) = listed_kn {
        let Some((_, set)) = sets.into_iter().find(|(u, _)| (kn(*u) - v).abs() <= TOL_KN) else {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.file {}: its forward_speed ({list}) does not agree with the \
                     entry's speed_kn = {v} kn (within {TOL_KN} kn); give the speed the \
                     dataset was computed for",
                    file.display()
                ),
            ));
        };
        let label = format!(
            "{} (capytaine at {v} kn, {})",
            file.display(),
            set.fidelity().label()
        );
        return Ok((vec![Arc::new(set)], label));
    }
    let sets: Vec<(f64, Arc<RaoSet>)> = sets
        .into_iter()
        .map(|(u, s)| {
            let v = speeds_kn
                .iter()
                .copied()
                .find(|v| (kn(u) - v).abs() <= TOL_KN)
                .unwrap_or(kn(u));
            (v, Arc::new(s))
        })
        .collect();
    let (out, label) = by_speed(&sets, speeds_kn, path, "ship.rao.file", &|_| {
        "ship.rao.file".into()
    })?;
    Ok((
        out,
        format!(
            "{} (capytaine forward speeds {list}: {label})",
            file.display()
        ),
    ))
}

/// One set per study speed from sets at increasing ship speeds (`sets`,
/// kn) on one grid: the set at a study speed, or the two about it
/// interpolated linearly in speed; sets on different frequency or heading
/// grids, and a study speed outside the sets' speeds, are refused.
/// `field` names the input and `entry(i)` set `i`'s part of it in messages.
fn by_speed(
    sets: &[(f64, Arc<RaoSet>)],
    speeds_kn: &[f64],
    path: &Path,
    field: &str,
    entry: &dyn Fn(usize) -> String,
) -> Result<(Vec<Arc<RaoSet>>, String)> {
    let (s0, first) = &sets[0];
    for (i, (speed, set)) in sets.iter().enumerate().skip(1) {
        let name = entry(i);
        if set.omegas() != first.omegas() {
            return Err(cfg(
                path,
                format!(
                    "{name} ({speed} kn): its wave frequencies differ from those of the set \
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
            let deg = |r: &RaoSet| {
                r.headings()
                    .iter()
                    .map(|h| h.to_degrees())
                    .collect::<Vec<_>>()
            };
            return Err(cfg(
                path,
                format!(
                    "{name} ({speed} kn): its wave headings differ from those of the set \
                     for {s0} kn ({:?} against {:?} deg); per-speed sets must share one \
                     heading grid",
                    deg(set),
                    deg(first)
                ),
            ));
        }
    }
    let (lo, hi) = (sets[0].0, sets[sets.len() - 1].0);
    let mut out = Vec::with_capacity(speeds_kn.len());
    for &v in speeds_kn {
        if v < lo || v > hi {
            return Err(cfg(
                path,
                format!(
                    "ship.speeds_kn: {v} kn is outside the speeds of the RAO sets ({lo} to {hi} \
                     kn) of {field}; RAOs are not extrapolated in speed: add a set for that \
                     speed or remove it"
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

/// `format = "wamit"`: a WAMIT run's coefficient files `FILE.1` (added mass
/// and damping), `FILE.3` (excitation) and `FILE.hst` (hydrostatics), with
/// `file` the common stem, solved for the RAOs at G with the ship's mass
/// properties (`mass_kg`, `cg`: G in WAMIT body coordinates, m;
/// `radii_of_gyration` about G, m) and an explicit `roll_damping`
/// (fraction of critical: a potential-flow run has no viscous roll damping,
/// and the choice sets roll at resonance). `length_scale` (WAMIT's ULEN,
/// default 1 m), `rho` (default 1025 kg/m^3), `g` (default 9.81 m/s^2, the
/// hydrodynamic importers' default)
/// and `dialect` (`"wamit"`, default, or `"capytaine3"` for Capytaine
/// 3.0's WAMIT export) say how to read them. Returns the set and the values
/// used (defaults included), for the study's RAO label.
fn wamit_solved(t: &toml::Table, stem: &Path, path: &Path) -> Result<(RaoSet, String)> {
    use shipmotion::rao::equations::{MassProperties, RollDamping, SolveOptions, solve_raos};
    use shipmotion::rao::wamit::{WamitCoefficientFiles, WamitDialect, read_coefficients};
    let need = |k: &str, what: &str| -> Result<toml::Value> {
        t.get(k).cloned().ok_or_else(|| {
            cfg(
                path,
                format!("ship.rao.{k}: format = \"wamit\" needs {what}"),
            )
        })
    };
    let mass = num(t, "mass_kg", path)?.ok_or_else(|| {
        cfg(
            path,
            "ship.rao.mass_kg: format = \"wamit\" needs the ship's mass, kg",
        )
    })?;
    let vec3 = |k: &str, what: &str| -> Result<[f64; 3]> {
        need(k, what)?
            .try_into::<[f64; 3]>()
            .map_err(|e| cfg(path, format!("ship.rao.{k}: expected [x, y, z] in m: {e}")))
    };
    let cg = vec3("cg", "G in WAMIT body coordinates, [x, y, z] m")?;
    let radii = vec3(
        "radii_of_gyration",
        "the radii of gyration about G, [kxx, kyy, kzz] m",
    )?;
    let zeta = num(t, "roll_damping", path)?.ok_or_else(|| {
        cfg(
            path,
            "ship.rao.roll_damping: format = \"wamit\" needs the roll damping added to the \
             potential-flow run, as a fraction of critical (e.g. 0.05)",
        )
    })?;
    if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
        return Err(cfg(
            path,
            format!("ship.rao.roll_damping = {zeta}: expected a fraction of critical in 0 ..< 1"),
        ));
    }
    let dialect = match t.get("dialect").map(|v| v.as_str()) {
        None | Some(Some("wamit")) => WamitDialect::Wamit,
        Some(Some("capytaine3")) => WamitDialect::Capytaine3,
        Some(other) => {
            return Err(cfg(
                path,
                format!(
                    "ship.rao.dialect = {other:?}: expected \"wamit\" or \"capytaine3\" \
                     (Capytaine 3.0's WAMIT export)"
                ),
            ));
        }
    };
    let d = shipmotion::rao::wamit::WamitOptions::default();
    let opts = shipmotion::rao::wamit::WamitOptions {
        length_scale: num(t, "length_scale", path)?.unwrap_or(d.length_scale),
        rho: num(t, "rho", path)?.unwrap_or(d.rho),
        g: num(t, "g", path)?.unwrap_or(d.g),
        dialect,
        ..d
    };
    // `file` is the stem; a path to one of the three files names it too.
    let stem = match stem.extension().and_then(|e| e.to_str()) {
        Some("1" | "3" | "hst") => stem.with_extension(""),
        _ => stem.to_path_buf(),
    };
    let files = WamitCoefficientFiles::from_stem(&stem);
    let coeffs = read_coefficients(&files, &opts).map_err(|e| file_err(path, e))?;
    let mp = MassProperties::from_radii(mass, cg, radii)
        .map_err(|e| cfg(path, format!("ship.rao (mass properties): {e}")))?;
    let solve = SolveOptions {
        roll_damping: RollDamping::FractionOfCritical(zeta),
        ..SolveOptions::default()
    };
    let raos = solve_raos(&coeffs, &mp, &solve)
        .map_err(|e| file_err(path, e))?
        .raos;
    let used = format!(
        "mass {mass} kg, G {cg:?} m, radii of gyration {radii:?} m, roll damping {zeta} of \
         critical, rho {} kg/m^3, g {} m/s^2, ULEN {} m, dialect {:?}",
        opts.rho, opts.g, opts.length_scale, opts.dialect
    );
    Ok((raos, used))
}
