//! The study of `mii-sweep`, in two stages: [`raw`] mirrors the TOML as
//! written; [`Study::load`] / [`Study::from_str`] validate it once into SI
//! values, before any work starts. [`Study::builtin_default`] is the study of
//! `examples/default-study.toml`, embedded.

pub mod raw;

use crate::case::{KNOT, PersonModel, PersonSpec, raw::RawStability, resolve_person};
use crate::coupled_run::ResolvedLink;
use crate::error::{Error, Result};
use crate::models::coupled::{CoupledConfig, CoupledRun, FallAction, LoadConfig};
use criteria::footprint::Footprint;
use criteria::sets::{CriteriaSet, CriterionSpec, ShipContext};
use raw::{RawHeadings, RawStudy};
use shipmotion::frames::{MoVec, ShVec};
use shipmotion::kinematics::StationFrame;
use shipmotion::rao::RaoSet;
use shipmotion::seastate::{Area, ScatterDiagram};
use shipmotion::spectrum::{Spectrum, SpectrumChoice};
use shipmotion::spreading::Spreading;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The text of the built-in default study.
pub const DEFAULT_STUDY: &str = include_str!("../../examples/default-study.toml");

/// How MII rates are computed.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Method {
    /// From spectral moments of the linearised indices.
    Spectral,
    /// From events counted in synthesized records.
    Time,
    /// Both, side by side.
    Both,
}

impl Method {
    /// True when the spectral method runs.
    pub fn spectral(self) -> bool {
        matches!(self, Self::Spectral | Self::Both)
    }
    /// True when the time-domain method runs.
    pub fn time(self) -> bool {
        matches!(self, Self::Time | Self::Both)
    }
    /// The study-file name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Spectral => "spectral",
            Self::Time => "time",
            Self::Both => "both",
        }
    }
}

/// The transfer functions of the spectral method.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum SpectralModel {
    /// The linearised indices of the very block the time domain simulates.
    Block,
    /// Graham's lateral/longitudinal/vertical force estimators
    /// (REFERENCE.md: `LFE = a_y + g phi - (h/3) phi''`, ...), a preset.
    GrahamLfe,
}

/// One sea condition of the study: a tabulated sea state or a scatter cell.
#[derive(Clone, Debug)]
pub struct SeaCondition {
    /// Label: the sea-state number (`"5"`) or the cell (`"Hs2.5-Tp9"`).
    pub label: String,
    /// Sea-state number, for tabulated sea states.
    pub number: Option<u8>,
    /// Significant wave height, m.
    pub hs: f64,
    /// Modal period, s.
    pub tp: f64,
    /// Probability of occurrence (fraction; the table's annual probability,
    /// or the scatter cell's).
    pub probability: f64,
    /// The wave spectrum.
    pub spectrum: Spectrum,
}

/// A named deck station.
#[derive(Clone, Debug)]
pub struct Station {
    /// Unique name.
    pub name: String,
    /// Position and model axes.
    pub frame: StationFrame,
    /// Indices of the persons evaluated here.
    pub persons: Vec<usize>,
    /// Indices of the load cases evaluated here.
    pub loads: Vec<usize>,
    /// Roles that criteria locations select (`bridge`, `fp`, ...), lower case.
    pub roles: Vec<String>,
}

/// A named person model.
#[derive(Clone, Debug)]
pub struct Person {
    /// Unique name.
    pub name: String,
    /// The model and its thresholds.
    pub spec: PersonSpec,
}

/// A named footprint (`None`: no polygon, the standard indices only).
#[derive(Clone, Debug)]
pub struct NamedFootprint {
    /// Unique name.
    pub name: String,
    /// The polygon.
    pub polygon: Option<Footprint>,
}

/// A load a person handles at a station, linked to the person (the seed's
/// DEPSM environment, evaluated in the time domain only).
#[derive(Clone, Debug)]
pub struct StudyLoad {
    /// The load with its station frame relative to the person's station:
    /// `position` is the offset of the load's A from the station's A in the
    /// station's MO axes (m) and `beta` its turn from the station's axes
    /// (rad). [`StudyLoad::at`] places it at a station.
    pub config: LoadConfig,
    /// The link between the person and the load.
    pub link: ResolvedLink,
}

impl StudyLoad {
    /// The load's configuration at `station` (SH from G): offset turned into
    /// the ship's axes by the station's `beta`, headings added, link point set.
    pub fn at(&self, station: &StationFrame) -> LoadConfig {
        let rel = match &self.config {
            LoadConfig::Slung(s) => s.station,
            LoadConfig::Cart(c) => c.station,
        };
        let offset = station.mo_to_sh * MoVec::from_raw(*rel.position.raw());
        let frame = StationFrame::new(station.position + offset, station.beta + rel.beta);
        let mut cfg = self.config.clone();
        match &mut cfg {
            LoadConfig::Slung(s) => s.station = frame,
            LoadConfig::Cart(c) => c.station = frame,
        }
        crate::coupled_run::attach_load(&mut cfg, self.link.load_point);
        cfg
    }
}

/// A named load case (`load = None`: the person alone).
#[derive(Clone, Debug)]
pub struct LoadCase {
    /// Unique name.
    pub name: String,
    /// The load, when any.
    pub load: Option<StudyLoad>,
}

/// A validated study.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file (`None` for the built-in study).
    pub path: Option<PathBuf>,
    /// The study text as written (shown in the report).
    pub text: String,
    /// Title.
    pub title: String,
    /// The RAO set per speed (the same set for every speed when the source
    /// is a zero-speed panel-code result).
    pub raos: Vec<Arc<RaoSet>>,
    /// A description of the ship's RAO source.
    pub rao_label: String,
    /// Ship speeds, m/s (and as given, kn).
    pub speeds: Vec<f64>,
    /// Ship speeds as given, kn.
    pub speeds_kn: Vec<f64>,
    /// Polars mirror one side.
    pub symmetric: bool,
    /// Length between perpendiculars, m, when known.
    pub lpp: Option<f64>,
    /// The sea area's name or the scatter file.
    pub area_label: String,
    /// Sea conditions.
    pub conditions: Vec<SeaCondition>,
    /// Directional spreading (`None`: long-crested).
    pub spreading: Option<Spreading>,
    /// Wave headings, rad.
    pub headings: Vec<f64>,
    /// Wave headings as given, deg.
    pub headings_deg: Vec<f64>,
    /// Stations.
    pub stations: Vec<Station>,
    /// Persons.
    pub persons: Vec<Person>,
    /// Footprints (at least one entry; `polygon = None` when none is given).
    pub footprints: Vec<NamedFootprint>,
    /// Load cases (at least one entry; a single unloaded case named `none`
    /// when the study gives no `[[loads]]`).
    pub loads: Vec<LoadCase>,
    /// True when the study file lists `[[loads]]` (case ids then name the load).
    pub loads_given: bool,
    /// Integration step of the dynamic models (pendulum persons, loads), s.
    pub dynamics_dt: f64,
    /// Rate method.
    pub method: Method,
    /// Spectral transfer functions.
    pub spectral_model: SpectralModel,
    /// Base seed.
    pub seed: u64,
    /// Record length of the time-domain method, s.
    pub record_s: f64,
    /// Time step of the time-domain method, s.
    pub dt: f64,
    /// Records per condition.
    pub seeds: u32,
    /// Criteria.
    pub criteria: CriteriaSet,
    /// MII rate limit per minute.
    pub mii_limit_per_min: f64,
    /// Operability weights per speed (normalised).
    pub speed_weights: Vec<f64>,
    /// Operability weights per heading (normalised).
    pub heading_weights: Vec<f64>,
    /// Output folder.
    pub output: PathBuf,
    /// Draw plots.
    pub plots: bool,
    /// Case-count guard.
    pub max_cases: u64,
}

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::Config {
        path: path.to_owned(),
        message: message.into(),
    }
}

impl Study {
    /// The built-in default study.
    pub fn builtin_default() -> Result<Self> {
        Self::from_str(DEFAULT_STUDY, Path::new("builtin:default"), None)
    }

    /// Read and resolve a study file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_str(&text, path, Some(path))
    }

    /// Resolve study text. `label` names it in messages; `file` (when the
    /// text came from a file) anchors relative input paths.
    pub fn from_str(text: &str, label: &Path, file: Option<&Path>) -> Result<Self> {
        let raw: RawStudy = toml::from_str(text).map_err(|e| cfg(label, e.to_string()))?;
        let base = file
            .and_then(Path::parent)
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        resolve(raw, text, label, file, &base)
    }

    /// The RAO set at speed index `i`.
    pub fn rao(&self, i: usize) -> &RaoSet {
        &self.raos[i.min(self.raos.len() - 1)]
    }

    /// Number of cases of the matrix.
    pub fn case_count(&self) -> u64 {
        self.conditions_count() as u64 * self.cases_per_condition() as u64
    }

    /// Number of (sea condition, heading, speed) conditions.
    pub fn conditions_count(&self) -> usize {
        self.conditions.len() * self.headings.len() * self.speeds.len()
    }

    /// Cases evaluated for one condition (stations x their persons x
    /// footprints x load cases).
    pub fn cases_per_condition(&self) -> usize {
        self.stations
            .iter()
            .map(|s| s.persons.len() * s.loads.len())
            .sum::<usize>()
            * self.footprints.len()
    }

    /// True when the case of `person` with load case `load` needs the
    /// dynamic models (a pendulum person or a load): it runs through
    /// [`crate::models::coupled::CoupledRun`] in the time domain.
    pub fn is_dynamic(&self, person: usize, load: usize) -> bool {
        matches!(
            self.persons[person].spec.model,
            crate::case::PersonModel::Pendulum { .. }
        ) || self.loads[load].load.is_some()
    }

    /// The coupled configuration of a dynamic case at `station` over
    /// `duration` s from `t = 0`. In a sweep a fall never ends the run (a
    /// rate needs the whole record): falls are counted as `fall` MIIs.
    pub fn coupled_config(
        &self,
        station: &StationFrame,
        person: usize,
        load: usize,
        duration: f64,
    ) -> Result<CoupledConfig> {
        let label = self.label();
        let ld = self.loads[load].load.as_ref();
        let person_cfg = crate::coupled_run::person_config(
            &self.persons[person].spec,
            *station,
            ld.map(|l| l.link.person_point),
            &label,
        )?;
        Ok(CoupledConfig {
            start: 0.0,
            duration,
            dt: self.dynamics_dt,
            on_fall: FallAction::Continue,
            person: Some(person_cfg),
            load: ld.map(|l| l.at(station)),
            link: ld.map(|l| l.link.config),
            ..CoupledConfig::default()
        })
    }

    /// The study's file name, or `builtin:default`, for messages.
    pub fn label(&self) -> PathBuf {
        self.path
            .clone()
            .unwrap_or_else(|| PathBuf::from("builtin:default"))
    }
}

fn check_unique<'a>(path: &Path, what: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen = std::collections::BTreeSet::new();
    for n in names {
        if n.trim().is_empty() {
            return Err(cfg(path, format!("{what}: a name is empty")));
        }
        if !seen.insert(n) {
            return Err(cfg(path, format!("{what}: the name {n:?} is used twice")));
        }
    }
    Ok(())
}

/// Validate a sorted, duplicate-free list of values.
fn check_list(path: &Path, field: &str, v: &[f64], min: f64, max: f64) -> Result<()> {
    if v.is_empty() {
        return Err(cfg(
            path,
            format!("{field} is empty: expected at least one value"),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() || *x < min || *x > max {
            return Err(cfg(
                path,
                format!("{field}[{i}] = {x}: expected a value in {min} ..= {max}"),
            ));
        }
    }
    for w in v.windows(2) {
        if w[1] <= w[0] {
            return Err(cfg(
                path,
                format!(
                    "{field}: values must be strictly increasing, got {} then {}",
                    w[0], w[1]
                ),
            ));
        }
    }
    Ok(())
}

fn headings(path: &Path, h: &RawHeadings) -> Result<Vec<f64>> {
    let v = match h {
        RawHeadings::List(v) => v.clone(),
        RawHeadings::Range { from, to, step } => {
            if !(step.is_finite() && *step > 0.0) {
                return Err(cfg(
                    path,
                    format!("headings_deg.step = {step}: expected > 0 deg"),
                ));
            }
            if !(from.is_finite() && to.is_finite()) || to < from {
                return Err(cfg(
                    path,
                    format!("headings_deg: from = {from} to = {to} is reversed or not finite"),
                ));
            }
            let n = ((to - from) / step + 1e-9).floor() as usize;
            (0..=n).map(|i| from + i as f64 * step).collect()
        }
    };
    check_list(path, "headings_deg", &v, -180.0, 360.0)?;
    if v.last().copied().unwrap_or(0.0) - v[0] >= 360.0 {
        return Err(cfg(
            path,
            "headings_deg spans 360 deg or more: a heading would be counted twice",
        ));
    }
    Ok(v)
}

fn resolve(
    raw: RawStudy,
    text: &str,
    label: &Path,
    file: Option<&Path>,
    base: &Path,
) -> Result<Study> {
    let path = label;
    let method = match raw.method.as_deref().unwrap_or("spectral") {
        "spectral" => Method::Spectral,
        "time" => Method::Time,
        "both" => Method::Both,
        other => {
            return Err(cfg(
                path,
                format!("method = {other:?}: expected \"spectral\", \"time\" or \"both\""),
            ));
        }
    };
    let spectral_model = match raw.spectral_model.as_deref().unwrap_or("block") {
        "block" => SpectralModel::Block,
        "graham-lfe" => SpectralModel::GrahamLfe,
        other => {
            return Err(cfg(
                path,
                format!("spectral_model = {other:?}: expected \"block\" or \"graham-lfe\""),
            ));
        }
    };
    let headings_deg = headings(path, &raw.headings_deg)?;
    check_list(path, "ship.speeds_kn", &raw.ship.speeds_kn, 0.0, 60.0)?;
    let (raos, rao_label) =
        crate::seaway::resolve_rao(&raw.ship.rao, &raw.ship.speeds_kn, path, base)?;
    if let Some(l) = raw.ship.lpp
        && !(l.is_finite() && l > 0.0)
    {
        return Err(cfg(
            path,
            format!("ship.lpp = {l}: expected a positive length in m"),
        ));
    }
    // Seaway.
    let sw = &raw.seaway;
    let spectrum: SpectrumChoice = match &sw.spectrum {
        None => SpectrumChoice::default(),
        Some(v) => v
            .clone()
            .try_into()
            .map_err(|e| cfg(path, format!("seaway.spectrum: {e}")))?,
    };
    let (area_label, conditions) = match (&sw.area, &sw.scatter) {
        (Some(_), Some(_)) => return Err(cfg(path, "[seaway]: give area or scatter, not both")),
        (None, None) => {
            return Err(cfg(
                path,
                "[seaway]: expected area = \"north-atlantic\" | \"north-pacific\" or scatter = \"file.csv\"",
            ));
        }
        (Some(a), None) => {
            let area: Area = toml::Value::String(a.clone()).try_into().map_err(|_| {
                cfg(path, format!("seaway.area = {a:?}: unknown area; expected \"north-atlantic\" or \"north-pacific\""))
            })?;
            let table = area.table()?;
            let numbers = sw.sea_states.clone().ok_or_else(|| {
                cfg(
                    path,
                    "seaway.sea_states is missing: list the sea state numbers",
                )
            })?;
            if numbers.is_empty() {
                return Err(cfg(path, "seaway.sea_states is empty"));
            }
            for w in numbers.windows(2) {
                if w[1] <= w[0] {
                    return Err(cfg(
                        path,
                        format!(
                            "seaway.sea_states must be strictly increasing, got {} then {}",
                            w[0], w[1]
                        ),
                    ));
                }
            }
            let mut out = Vec::new();
            for n in numbers {
                let n8 = u8::try_from(n)
                    .map_err(|_| cfg(path, format!("seaway.sea_states: {n} is not a sea state")))?;
                let ss = table
                    .sea_state(n8)
                    .map_err(|e| cfg(path, format!("seaway.sea_states: {e}")))?;
                let spec = spectrum
                    .for_sea_state(ss)
                    .map_err(|e| cfg(path, format!("seaway.sea_states: sea state {n}: {e}")))?;
                out.push(SeaCondition {
                    label: ss.label(),
                    number: Some(n8),
                    hs: ss.hs_design()?,
                    tp: ss.tp_modal()?,
                    probability: ss.probability,
                    spectrum: spec,
                });
            }
            (area.name().to_string(), out)
        }
        (None, Some(s)) => {
            if sw.sea_states.is_some() {
                return Err(cfg(
                    path,
                    "seaway.sea_states applies to area tables, not to a scatter diagram",
                ));
            }
            let f = base.join(s);
            let sd = ScatterDiagram::from_csv_file(&f)?;
            let mut out = Vec::new();
            for c in sd.cells() {
                out.push(SeaCondition {
                    label: format!("Hs{}-Tp{}", c.hs_m, c.tp_s),
                    number: None,
                    hs: c.hs_m,
                    tp: c.tp_s,
                    probability: c.probability,
                    spectrum: spectrum
                        .build(c.hs_m, c.tp_s)
                        .map_err(|e| cfg(&f, format!("cell Hs {} Tp {}: {e}", c.hs_m, c.tp_s)))?,
                });
            }
            (f.display().to_string(), out)
        }
    };
    let spreading = match &sw.spreading {
        None => None,
        Some(s) => Some(
            Spreading::new(s.n, s.directions as usize)
                .map_err(|e| cfg(path, format!("seaway.spreading: {e}")))?,
        ),
    };
    let record_s = sw.record_s.unwrap_or(1800.0);
    let dt = sw.dt.unwrap_or(0.1);
    if !(record_s.is_finite() && record_s > 0.0) {
        return Err(cfg(
            path,
            format!("seaway.record_s = {record_s}: expected > 0 s"),
        ));
    }
    if !(dt.is_finite() && dt > 0.0 && dt < record_s) {
        return Err(cfg(
            path,
            format!("seaway.dt = {dt}: expected 0 < dt < record_s"),
        ));
    }
    let seeds = sw.seeds.unwrap_or(1);
    if seeds == 0 {
        return Err(cfg(
            path,
            "seaway.seeds = 0: expected at least one record per condition",
        ));
    }
    // Persons.
    let mut persons = Vec::new();
    if raw.persons.is_empty() {
        let s: RawStability = toml::from_str("model = \"graham\"").expect("static person");
        persons.push(Person {
            name: "table1".into(),
            spec: resolve_person(&s, path, "persons[table1]")?,
        });
    }
    for (i, t) in raw.persons.iter().enumerate() {
        let mut t = t.clone();
        let name = match t.remove("name") {
            Some(toml::Value::String(s)) => s,
            _ => return Err(cfg(path, format!("persons[{i}]: missing name = \"...\""))),
        };
        let field = format!("persons[{name}]");
        let s: RawStability = toml::Value::Table(t)
            .try_into()
            .map_err(|e| cfg(path, format!("{field}: {e}")))?;
        let spec = resolve_person(&s, path, &field)?;
        if let PersonModel::Pendulum { raw, .. } = &spec.model {
            if !method.time() {
                return Err(cfg(
                    path,
                    format!(
                        "{field}.model = \"pendulum\" is a dynamic model: set method = \"time\" \
                         (or \"both\", where the spectral columns are those of its rigid body)"
                    ),
                ));
            }
            if raw.on_fall.as_deref() == Some("stop") {
                return Err(cfg(
                    path,
                    format!(
                        "{field}.on_fall = \"stop\": in a sweep a fall never ends the run (a rate \
                         needs the whole record) and falls are counted as MIIs; remove on_fall"
                    ),
                ));
            }
        }
        persons.push(Person { name, spec });
    }
    check_unique(path, "persons", persons.iter().map(|p| p.name.as_str()))?;
    // Load cases.
    let mut loads = Vec::new();
    for (i, t) in raw.loads.iter().enumerate() {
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
                crate::coupled_run::link_config(&l, path, &format!("{field}.link"))?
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
        let config = crate::coupled_run::load_config(&t, path, &field)?;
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
    let dynamics_dt = raw.dynamics.as_ref().and_then(|d| d.dt).unwrap_or(0.05);
    if !(dynamics_dt.is_finite() && dynamics_dt > 0.0 && dynamics_dt < record_s) {
        return Err(cfg(
            path,
            format!("dynamics.dt = {dynamics_dt}: expected 0 < dt < seaway.record_s"),
        ));
    }
    // Stations.
    if raw.stations.is_empty() {
        return Err(cfg(
            path,
            "no [[stations]]: give at least one deck station (name, position, beta_deg)",
        ));
    }
    check_unique(
        path,
        "stations",
        raw.stations.iter().map(|s| s.name.as_str()),
    )?;
    let mut stations = Vec::new();
    for s in &raw.stations {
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
        });
    }
    // Footprints.
    let mut footprints = Vec::new();
    for f in &raw.footprints {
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
    // Criteria.
    let crit = raw.criteria.clone();
    let set_name = crit
        .as_ref()
        .and_then(|c| c.set.clone())
        .unwrap_or_else(|| "stanag4154".into());
    let mut criteria = CriteriaSet::load(&set_name, Some(base))
        .map_err(|e| cfg(path, format!("criteria.set: {e}")))?;
    if let Some(c) = &crit
        && !c.extra.is_empty()
    {
        let origin = path.display().to_string();
        let mut extra = Vec::new();
        for (i, v) in c.extra.iter().enumerate() {
            let spec: CriterionSpec = v
                .clone()
                .try_into()
                .map_err(|e| cfg(path, format!("criteria.extra[{i}]: {e}")))?;
            extra.push(spec.resolve(
                &origin,
                &format!("criteria.extra[{i}]"),
                "study file",
                false,
            )?);
        }
        criteria = criteria.with_extra(extra)?;
    }
    criteria
        .check_context(&ShipContext {
            length_m: raw.ship.lpp,
        })
        .map_err(|e| cfg(path, format!("criteria: {e} (set ship.lpp)")))?;
    let mii_limit_per_min = crit.as_ref().and_then(|c| c.mii_per_min).unwrap_or(1.0);
    if !(mii_limit_per_min.is_finite() && mii_limit_per_min > 0.0) {
        return Err(cfg(
            path,
            format!("criteria.mii_per_min = {mii_limit_per_min}: expected > 0"),
        ));
    }
    // Operability weights.
    let weights = |w: Option<&Vec<f64>>, n: usize, field: &str| -> Result<Vec<f64>> {
        let w = w.cloned().unwrap_or_else(|| vec![1.0; n]);
        if w.len() != n {
            return Err(cfg(
                path,
                format!("operability.{field}: {} weights for {n} values", w.len()),
            ));
        }
        if w.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(cfg(
                path,
                format!("operability.{field}: weights must be finite and >= 0"),
            ));
        }
        let s: f64 = w.iter().sum();
        if s <= 0.0 {
            return Err(cfg(
                path,
                format!("operability.{field}: weights sum to zero"),
            ));
        }
        Ok(w.iter().map(|x| x / s).collect())
    };
    let op = raw.operability.clone();
    let speed_weights = weights(
        op.as_ref().and_then(|o| o.speed_weights.as_ref()),
        raw.ship.speeds_kn.len(),
        "speed_weights",
    )?;
    let heading_weights = weights(
        op.as_ref().and_then(|o| o.heading_weights.as_ref()),
        headings_deg.len(),
        "heading_weights",
    )?;
    let output = PathBuf::from(
        raw.output
            .as_ref()
            .and_then(|o| o.dir.clone())
            .unwrap_or_else(|| "out/study".into()),
    );
    let max_cases = raw
        .limits
        .as_ref()
        .and_then(|l| l.max_cases)
        .unwrap_or(2_000_000);
    let study = Study {
        path: file.map(Path::to_path_buf),
        text: text.to_string(),
        title: raw.title.clone().unwrap_or_else(|| "mii study".into()),
        raos,
        rao_label,
        speeds: raw.ship.speeds_kn.iter().map(|v| v * KNOT).collect(),
        speeds_kn: raw.ship.speeds_kn.clone(),
        symmetric: raw.ship.symmetric.unwrap_or(false),
        lpp: raw.ship.lpp,
        area_label,
        conditions,
        spreading,
        headings: headings_deg.iter().map(|h| h.to_radians()).collect(),
        headings_deg,
        stations,
        persons,
        footprints,
        loads,
        loads_given,
        dynamics_dt,
        method,
        spectral_model,
        seed: raw.seed.unwrap_or(1),
        record_s,
        dt,
        seeds,
        criteria,
        mii_limit_per_min,
        speed_weights,
        heading_weights,
        output,
        plots: raw.output.as_ref().and_then(|o| o.plots).unwrap_or(true),
        max_cases,
    };
    check_dynamic_cases(&study, path)?;
    Ok(study)
}

/// Build every dynamic (station, person, load) combination once over a
/// still ship, so a bad pendulum, load or link is refused before any work
/// starts, with the station, person and load named.
fn check_dynamic_cases(study: &Study, path: &Path) -> Result<()> {
    let still = shipmotion::motion::analytic::SineMotion::new(
        vec![],
        shipmotion::kinematics::AngleSequence::Xyz,
    )?;
    for st in &study.stations {
        for &p in &st.persons {
            for &l in &st.loads {
                let lc = &study.loads[l];
                if !study.is_dynamic(p, l) {
                    continue;
                }
                let what = format!(
                    "stations[{}] persons[{}] loads[{}]",
                    st.name, study.persons[p].name, lc.name
                );
                let c = study
                    .coupled_config(&st.frame, p, l, study.dynamics_dt)
                    .map_err(|e| cfg(path, format!("{what}: {e}")))?;
                CoupledRun::new(&c, &still).map_err(|e| cfg(path, format!("{what}: {e}")))?;
            }
        }
    }
    Ok(())
}
