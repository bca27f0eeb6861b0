//! Glue between a study and the `shipmotion` crate: the study's RAO source,
//! the wave components of a condition, generated motion records (for
//! `mii run` with `[motion] generate`, `mii motion` and the time-domain
//! sweep), and the sea-state table of `mii seastates`.

use crate::case::{Case, GenerateSpec};
use crate::cli::MotionArgs;
use crate::error::{Error, Result};
use crate::run::PreparedMotion;
use crate::study::Study;
use crate::sweep::matrix::record_seed;
use shipmotion::kinematics::{ShipMotionSample, ShipState};
use shipmotion::motion::file::{AngleUnits, write_motion_file};
use shipmotion::motion::tabulated::TabulatedMotion;
use shipmotion::motion::{DerivativeOrigin, MotionRecord};
use shipmotion::rao::RaoSet;
use shipmotion::response::{SeawayComponents, SeawayCondition, WaveBand};
use shipmotion::seastate::Area;
use shipmotion::synthesis::Synthesizer;
use std::path::Path;
use std::sync::Arc;

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::Config {
        path: path.to_owned(),
        message: message.into(),
    }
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
        toml::Value::Table(t) => crate::seaway_rao::resolve_rao_table(t, speeds_kn, path, base),
        other => Err(cfg(
            path,
            format!(
                "ship.rao: expected a string or a table, got {}",
                other.type_str()
            ),
        )),
    }
}

/// The wave components of condition `(sea, heading, speed)` of a study on
/// the encounter grid of `synth` (records) or a fine grid (spectral only).
pub fn condition_components(
    study: &Study,
    sea: usize,
    heading: usize,
    speed: usize,
    grid: shipmotion::response::EncounterGrid,
) -> Result<SeawayComponents> {
    let rao = study.rao(speed);
    let cond = SeawayCondition {
        spectrum: &study.conditions[sea].spectrum,
        spreading: study.spreading.as_ref(),
        rao,
        heading: study.headings[heading],
        speed: study.speeds[speed],
        band: WaveBand::of_rao(rao)?,
        grid,
    };
    Ok(SeawayComponents::build(&cond)?)
}

/// Find the condition of a study matching a generate spec.
fn locate(
    study: &Study,
    sea_state: u32,
    heading_deg: f64,
    speed_kn: f64,
) -> Result<(usize, usize, usize)> {
    let label = study
        .path
        .as_deref()
        .unwrap_or(Path::new("builtin:default"))
        .to_owned();
    let sea = study
        .conditions
        .iter()
        .position(|c| c.number.map(u32::from) == Some(sea_state))
        .ok_or_else(|| {
            cfg(
                &label,
                format!(
                    "sea state {sea_state} is not in the study's sea states ({})",
                    study
                        .conditions
                        .iter()
                        .map(|c| c.label.clone())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
    // Any heading and speed may be asked for: add them as their own values.
    let h = study
        .headings_deg
        .iter()
        .position(|h| (h - heading_deg).abs() < 1e-9);
    let v = study
        .speeds_kn
        .iter()
        .position(|v| (v - speed_kn).abs() < 1e-9);
    Ok((sea, h.unwrap_or(usize::MAX), v.unwrap_or(usize::MAX)))
}

/// A study restricted to one sea state, heading and speed (any heading and
/// speed, not only the study's).
pub fn single_condition(
    study: &Study,
    sea_state: u32,
    heading_deg: f64,
    speed_kn: f64,
) -> Result<Study> {
    let (sea, h, v) = locate(study, sea_state, heading_deg, speed_kn)?;
    let mut s = study.clone();
    s.conditions = vec![study.conditions[sea].clone()];
    s.headings_deg = vec![heading_deg];
    s.headings = vec![heading_deg.to_radians()];
    s.speeds_kn = vec![speed_kn];
    s.speeds = vec![speed_kn * crate::case::KNOT];
    s.raos = vec![if v == usize::MAX {
        study.raos[0].clone()
    } else {
        study.raos[v.min(study.raos.len() - 1)].clone()
    }];
    if v == usize::MAX && study.raos.len() > 1 {
        return Err(cfg(
            study
                .path
                .as_deref()
                .unwrap_or(Path::new("builtin:default")),
            format!(
                "speed {speed_kn} kn is not one of the study's speeds, whose RAOs depend on speed"
            ),
        ));
    }
    let _ = h;
    s.speed_weights = vec![1.0];
    s.heading_weights = vec![1.0];
    Ok(s)
}

/// The motion record of G for one condition of a study and a base seed:
/// exactly the record `mii-sweep` uses for that condition's first seed.
pub fn condition_record(
    study: &Study,
    sea_state: u32,
    heading_deg: f64,
    speed_kn: f64,
    base_seed: u64,
) -> Result<MotionRecord> {
    let one = single_condition(study, sea_state, heading_deg, speed_kn)?;
    let synth = Synthesizer::new(one.record_s, one.dt)?;
    let comps = condition_components(&one, 0, 0, 0, synth.grid())?;
    let seed = record_seed(
        base_seed,
        &one.conditions[0].label,
        heading_deg,
        speed_kn,
        0,
    );
    Ok(synth.motion_record(&comps, seed)?)
}

fn load_study(spec: Option<&Path>) -> Result<Study> {
    match spec {
        None => Study::builtin_default(),
        Some(p) if p.as_os_str() == "builtin:default" => Study::builtin_default(),
        Some(p) => Study::load(p),
    }
}

/// `[motion] generate` of a case: a synthesized record through a tabulated
/// (exact at the record's samples) source.
pub fn generated_motion(g: &GenerateSpec, case: &Case) -> Result<PreparedMotion> {
    let mut study = load_study(g.study.as_deref())?;
    let mut notices = vec![];
    // A record of N = round(record_s / dt) samples covers 0 .. (N - 1) dt.
    let covered = ((study.record_s / study.dt).round() - 1.0) * study.dt;
    if case.run.duration > covered + 1e-9 * covered {
        // Longer runs need longer records (same dt): a different record from
        // the sweep's, which the user is told.
        study.record_s = case.run.duration + study.dt;
        notices.push(format!(
            "run.duration {} s is longer than the study's record ({covered} s): a longer record was \
             synthesized, so this run does not reproduce the sweep's case (use run.duration <= {covered})",
            case.run.duration
        ));
    }
    let record = condition_record(&study, g.sea_state, g.heading_deg, g.speed_kn, g.seed)?;
    if study.rao(0).fidelity().is_low_fidelity() {
        notices.push(format!("{}: low-fidelity RAO estimate", study.rao_label));
    }
    Ok(PreparedMotion {
        source: Box::new(TabulatedMotion::new(&record)?),
        notices,
        description: format!(
            "generated seaway: sea state {} of {}, heading {} deg, {} kn, base seed {} ({} samples at {} s, {})",
            g.sea_state,
            study.area_label,
            g.heading_deg,
            g.speed_kn,
            g.seed,
            record.samples.len(),
            study.dt,
            study.rao_label
        ),
    })
}

/// The motion of a point fixed to the ship at `p` (SH from G) in place of
/// G's: positions, velocities and accelerations of the point; angles unchanged.
pub fn record_at_point(record: &MotionRecord, p: shipmotion::frames::ShVec) -> MotionRecord {
    let samples = record
        .samples
        .iter()
        .map(|s| {
            let pm = ShipState::from_sample(s, record.sequence).point(&p);
            ShipMotionSample {
                position: pm.position,
                velocity: pm.velocity,
                acceleration: pm.acceleration,
                ..*s
            }
        })
        .collect();
    MotionRecord {
        sequence: record.sequence,
        samples,
        derivatives: DerivativeOrigin::Exact,
    }
}

/// `mii motion`.
pub fn write_motion_command(a: &MotionArgs) -> Result<()> {
    let mut study = load_study(a.study.as_deref())?;
    if let Some(d) = a.duration {
        study.record_s = d;
    }
    if let Some(dt) = a.dt {
        study.dt = dt;
    }
    let record = condition_record(&study, a.sea_state, a.heading_deg, a.speed_kn, a.seed)?;
    let record = match &a.station {
        None => record,
        Some(name) => {
            let st = study
                .stations
                .iter()
                .find(|s| &s.name == name)
                .ok_or_else(|| {
                    cfg(
                        study
                            .path
                            .as_deref()
                            .unwrap_or(Path::new("builtin:default")),
                        format!(
                            "--station {name:?}: no such station (stations: {})",
                            study
                                .stations
                                .iter()
                                .map(|s| s.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?;
            record_at_point(&record, st.frame.position)
        }
    };
    write_motion_file(&a.out, &record, AngleUnits::Rad)?;
    Ok(())
}

/// The table of `mii seastates`.
pub fn seastate_table(area: &str, json: bool) -> Result<String> {
    let a: Area = toml::Value::String(area.to_string())
        .try_into()
        .map_err(|_| Error::Config {
            path: "--area".into(),
            message: format!("unknown area {area:?}; expected north-atlantic or north-pacific"),
        })?;
    let table = a.table()?;
    let opt = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x}"));
    if json {
        let rows: Vec<_> = table
            .rows()
            .iter()
            .map(|r| {
                serde_json::json!({
                    "sea_state": r.label(),
                    "hs_min_m": r.hs_min_m, "hs_max_m": r.hs_max_m, "hs_mean_m": r.hs_mean_m,
                    "wind_mean_kn": r.wind_mean_m_s.map(|w| w / crate::case::KNOT),
                    "probability": r.probability,
                    "probability_is_upper_bound": r.probability_is_upper_bound,
                    "tp_min_s": r.tp_min_s, "tp_max_s": r.tp_max_s, "tp_modal_s": r.tp_modal_s,
                })
            })
            .collect();
        let v =
            serde_json::json!({ "area": a.name(), "source": table.source(), "sea_states": rows });
        return Ok(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n");
    }
    // The source note spans several lines: every one is a comment line.
    let mut out = String::new();
    for line in format!("{} ({})", a.name(), table.source()).lines() {
        out.push_str(&format!("# {line}\n"));
    }
    out.push_str(&format!(
        "{:>4} {:>12} {:>8} {:>9} {:>8} {:>12} {:>8}\n",
        "SS", "Hs range m", "Hs mean", "wind kn", "prob %", "Tp range s", "Tp mode"
    ));
    for r in table.rows() {
        out.push_str(&format!(
            "{:>4} {:>12} {:>8} {:>9} {:>8} {:>12} {:>8}\n",
            r.label(),
            format!("{}-{}", r.hs_min_m, opt(r.hs_max_m)),
            opt(r.hs_mean_m),
            opt(r
                .wind_mean_m_s
                .map(|w| (w / crate::case::KNOT * 10.0).round() / 10.0)),
            format!(
                "{}{}",
                if r.probability_is_upper_bound {
                    "<"
                } else {
                    ""
                },
                (r.probability * 1000.0).round() / 10.0
            ),
            format!("{}-{}", opt(r.tp_min_s), opt(r.tp_max_s)),
            opt(r.tp_modal_s),
        ));
    }
    Ok(out)
}
