//! The study's crew and deck: persons (`[[persons]]`), load cases
//! (`[[loads]]`), stations (`[[stations]]`) and footprints
//! (`[[footprints]]`), each name unique and every reference resolved.

use super::raw::{RawFootprint, RawStudyStation};
use super::resolve::check_unique;
use super::{LoadCase, Method, NamedFootprint, Person, Station, StudyLoad};
use crate::error::{Error, Result};
use crate::models::coupled::FallAction;
use crate::spec::Defaults;
use crate::spec::load::{link_config, load_config};
use crate::spec::person::resolve_person;
use crate::spec::raw::{RawLink, RawLoad, RawStability};
use criteria::footprint::Footprint;
use shipmotion::frames::ShVec;
use shipmotion::kinematics::StationFrame;
use std::path::Path;

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::config(path, message)
}

/// Resolve `[[persons]]` (default: the seed's Table 1 block). A pendulum
/// person is simulated by the time-domain method and linearised by the
/// spectral one.
pub fn resolve_persons(
    raw: &[toml::Table],
    path: &Path,
    defaults: &mut Defaults,
) -> Result<Vec<Person>> {
    let mut persons = Vec::new();
    if raw.is_empty() {
        let s: RawStability = toml::from_str("model = \"graham\"")
            .map_err(|e| Error::Internal(format!("the default person: {e}")))?;
        defaults.note(
            "persons",
            "one Graham block named table1 (the seed's Table 1 person)",
        );
        persons.push(Person {
            name: "table1".into(),
            spec: resolve_person(&s, path, "persons[table1]", defaults)?,
        });
    }
    for (i, t) in raw.iter().enumerate() {
        let mut t = t.clone();
        let name = match t.remove("name") {
            Some(toml::Value::String(s)) => s,
            _ => return Err(cfg(path, format!("persons[{i}]: missing name = \"...\""))),
        };
        let field = format!("persons[{name}]");
        let s: RawStability = toml::Value::Table(t)
            .try_into()
            .map_err(|e| cfg(path, format!("{field}: {e}")))?;
        if s.footprint.is_some() {
            return Err(cfg(
                path,
                format!(
                    "{field}.footprint: in a study, stance polygons are given as [[footprints]] \
                     (every person is evaluated with each); move the polygon there"
                ),
            ));
        }
        let spec = resolve_person(&s, path, &field, defaults)?;
        if spec.model.is_dynamic() && spec.on_fall == Some(FallAction::Stop) {
            return Err(cfg(
                path,
                format!(
                    "{field}.on_fall = \"stop\": in a sweep a fall never ends the run (a rate \
                     needs the whole record) and falls are counted as MIIs; remove on_fall"
                ),
            ));
        }
        persons.push(Person { name, spec });
    }
    check_unique(path, "persons", persons.iter().map(|p| p.name.as_str()))?;
    Ok(persons)
}

/// Resolve `[[loads]]` (a single unloaded case `none` when absent); the
/// bool is true when the study lists loads.
pub fn resolve_loads(
    raw: &[toml::Table],
    method: Method,
    path: &Path,
    defaults: &mut Defaults,
) -> Result<(Vec<LoadCase>, bool)> {
    let mut loads = Vec::new();
    for (i, t) in raw.iter().enumerate() {
        let mut t = t.clone();
        let name = match t.remove("name") {
            Some(toml::Value::String(s)) => s,
            _ => return Err(cfg(path, format!("loads[{i}]: missing name = \"...\""))),
        };
        let field = format!("loads[{name}]");
        let link = t.remove("link");
        if t.get("model").and_then(toml::Value::as_str) == Some("none") {
            if t.len() > 1 || link.is_some() {
                return Err(cfg(
                    path,
                    format!("{field}: model = \"none\" (the unloaded case) takes no other fields"),
                ));
            }
            loads.push(LoadCase { name, load: None });
            continue;
        }
        if !method.time() {
            return Err(cfg(
                path,
                format!(
                    "{field}: loads are dynamic models, evaluated in the time domain: set method = \"time\" or \"both\""
                ),
            ));
        }
        let link = match link {
            Some(toml::Value::Table(l)) => {
                let raw: RawLink = toml::Value::Table(l)
                    .try_into()
                    .map_err(|e| cfg(path, format!("{field}.link: {e}")))?;
                link_config(&raw, path, &format!("{field}.link"), defaults)?
            }
            _ => {
                return Err(cfg(
                    path,
                    format!(
                        "{field}: missing link = {{ person_point, load_point, stiffness_tension, ... }}: \
                         a load acts on the person only through its link"
                    ),
                ));
            }
        };
        let raw: RawLoad = toml::Value::Table(t)
            .try_into()
            .map_err(|e| cfg(path, format!("{field}: {e}")))?;
        let config = load_config(&raw, path, &field, defaults)?;
        loads.push(LoadCase {
            name,
            load: Some(StudyLoad { config, link }),
        });
    }
    check_unique(path, "loads", loads.iter().map(|l| l.name.as_str()))?;
    let loads_given = !loads.is_empty();
    if loads.is_empty() {
        loads.push(LoadCase {
            name: "none".into(),
            load: None,
        });
    }
    Ok((loads, loads_given))
}

/// Resolve `[[stations]]` against the persons and load cases they name.
pub fn resolve_stations(
    raw: &[RawStudyStation],
    persons: &[Person],
    loads: &[LoadCase],
    path: &Path,
) -> Result<Vec<Station>> {
    if raw.is_empty() {
        return Err(cfg(
            path,
            "no [[stations]]: give at least one deck station (name, position, beta_deg)",
        ));
    }
    check_unique(path, "stations", raw.iter().map(|s| s.name.as_str()))?;
    let mut stations = Vec::new();
    for s in raw {
        if !(s.position.iter().all(|x| x.is_finite()) && s.beta_deg.is_finite()) {
            return Err(cfg(
                path,
                format!("stations[{}]: position and beta_deg must be finite", s.name),
            ));
        }
        let idx = match &s.persons {
            None => (0..persons.len()).collect::<Vec<_>>(),
            Some(names) => {
                if names.is_empty() {
                    return Err(cfg(
                        path,
                        format!(
                            "stations[{}]: persons = [] leaves the station with no model",
                            s.name
                        ),
                    ));
                }
                names
                    .iter()
                    .map(|n| {
                        persons.iter().position(|p| &p.name == n).ok_or_else(|| {
                            cfg(path, format!("stations[{}]: unknown person {n:?}", s.name))
                        })
                    })
                    .collect::<Result<_>>()?
            }
        };
        let load_idx = match &s.loads {
            None => (0..loads.len()).collect::<Vec<_>>(),
            Some(names) => {
                if names.is_empty() {
                    return Err(cfg(
                        path,
                        format!(
                            "stations[{}]: loads = [] leaves the station with no case \
                             (list model = \"none\" for the unloaded case)",
                            s.name
                        ),
                    ));
                }
                names
                    .iter()
                    .map(|n| {
                        loads.iter().position(|l| &l.name == n).ok_or_else(|| {
                            cfg(path, format!("stations[{}]: unknown load {n:?}", s.name))
                        })
                    })
                    .collect::<Result<_>>()?
            }
        };
        stations.push(Station {
            name: s.name.clone(),
            frame: StationFrame::new(ShVec::from_array(s.position), s.beta_deg.to_radians()),
            persons: idx,
            loads: load_idx,
            roles: s
                .roles
                .clone()
                .unwrap_or_default()
                .iter()
                .map(|r| r.to_lowercase())
                .collect(),
            draft_m: positive_opt(s.draft_m, path, &format!("stations[{}].draft_m", s.name))?,
            freeboard_m: positive_opt(
                s.freeboard_m,
                path,
                &format!("stations[{}].freeboard_m", s.name),
            )?,
            needs_relative_motion: false,
        });
    }
    Ok(stations)
}

fn positive_opt(v: Option<f64>, path: &Path, field: &str) -> Result<Option<f64>> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(cfg(
            path,
            format!("{field} = {x}: expected a positive length in m"),
        )),
        v => Ok(v),
    }
}

/// Resolve `[[footprints]]` (a single `none`, no polygon, when absent).
pub fn resolve_footprints(raw: &[RawFootprint], path: &Path) -> Result<Vec<NamedFootprint>> {
    let mut footprints = Vec::new();
    for f in raw {
        let polygon = Footprint::new(&f.polygon)
            .map_err(|e| cfg(path, format!("footprints[{}]: {e}", f.name)))?;
        footprints.push(NamedFootprint {
            name: f.name.clone(),
            polygon: Some(polygon),
        });
    }
    check_unique(
        path,
        "footprints",
        footprints.iter().map(|f| f.name.as_str()),
    )?;
    if footprints.is_empty() {
        footprints.push(NamedFootprint {
            name: "none".into(),
            polygon: None,
        });
    }
    Ok(footprints)
}
