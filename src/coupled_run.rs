//! `mii run` for the dynamic models (the seed's DEPSM): a Graham or pendulum
//! person, a slung load or a cart, and the link between them, through
//! [`crate::models::coupled::CoupledRun`]. The case's `[stability]`,
//! `[load]` and `[link]` tables are resolved here into the models' plain-data
//! configurations; rows are streamed to `timeseries.csv` as the run goes.

use crate::case::{Case, PersonModel, PersonSpec, raw::RawStability};
use crate::error::{Error, Result};
use crate::models::cart::{CartConfig, SpringDamper};
use crate::models::coupled::{
    CoupledConfig, CoupledRun, FallAction, GrahamPersonConfig, LoadConfig, PersonConfig, Row, Sink,
};
use crate::models::link::{LinkConfig, LinkMode};
use crate::models::pendulum::{AnkleController, JointModel, PendulumConfig, SegmentForce};
use crate::models::slung::SlungLoadConfig;
use crate::models::stepper::{Event, EventKind};
use crate::output::{CsvStream, OutputDir};
use crate::run::{PERSON_COLUMNS, Progress, events_summary, person_row, write_events};
use criteria::events::{EventConfig, EventDetector, EventLog, ModeSample, ModeSet};
use criteria::footprint::Footprint;
use criteria::indices::{IndexScale, Indices, Reaction};
use criteria::thresholds::Thresholds;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use serde_json::json;
use shipmotion::frames::{LoVec, MoVec, ShVec, ToVec};
use shipmotion::kinematics::StationFrame;
use shipmotion::motion::MotionSource;
use std::path::Path;

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::Config {
        path: path.to_owned(),
        message: message.into(),
    }
}

/// `[load]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    model: String,
    position: [f64; 3],
    #[serde(default)]
    beta_deg: f64,
    // slung load
    #[serde(default)]
    mass: Option<f64>,
    #[serde(default)]
    inertia: Option<[f64; 3]>,
    #[serde(default)]
    cg: Option<[f64; 3]>,
    #[serde(default)]
    joint_stiffness: Option<[f64; 2]>,
    #[serde(default)]
    joint_damping: Option<[f64; 2]>,
    #[serde(default)]
    joint_limits_deg: Option<[[f64; 2]; 2]>,
    #[serde(default)]
    initial_deg: Option<[f64; 2]>,
    // cart
    #[serde(default)]
    mass_lower: Option<f64>,
    #[serde(default)]
    mass_upper: Option<f64>,
    #[serde(default)]
    inertia_lower: Option<[f64; 3]>,
    #[serde(default)]
    inertia_upper: Option<[f64; 3]>,
    #[serde(default)]
    cg_lower: Option<[f64; 3]>,
    #[serde(default)]
    pivot: Option<[f64; 3]>,
    #[serde(default)]
    cg_upper: Option<[f64; 3]>,
    #[serde(default)]
    spring: Option<RawSpring>,
    #[serde(default)]
    torsion: Option<RawSpring>,
    #[serde(default)]
    travel_limits: Option<[f64; 2]>,
    #[serde(default)]
    turn_limits_deg: Option<[f64; 2]>,
    #[serde(default)]
    gravity: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpring {
    k: f64,
    c: f64,
}

/// `[link]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    /// Attachment on the person (MO from A; LO for the pendulum), m.
    person_point: [f64; 3],
    /// Attachment on the load (LO for a slung load; TO from the upper body's CG for a cart), m.
    load_point: [f64; 3],
    #[serde(default)]
    stiffness_tension: f64,
    #[serde(default)]
    damping_tension: f64,
    #[serde(default)]
    stiffness_compression: f64,
    #[serde(default)]
    damping_compression: f64,
    #[serde(default)]
    rest_length: Option<f64>,
    #[serde(default)]
    mode: Option<String>,
    #[serde(default)]
    force_limit: Option<f64>,
}

fn diag(d: [f64; 3]) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::from(d))
}

fn deg2(v: [f64; 2]) -> [f64; 2] {
    [v[0].to_radians(), v[1].to_radians()]
}

fn pendulum_config(
    s: &RawStability,
    person: &PersonSpec,
    station: StationFrame,
    path: &Path,
) -> Result<PendulumConfig> {
    let b = person.model.block();
    let d = PendulumConfig::default();
    let joint = match s.joint.as_deref().unwrap_or("ideal") {
        "ideal" => JointModel::Ideal,
        "seed" => JointModel::Seed,
        other => {
            return Err(cfg(
                path,
                format!("stability.joint = {other:?}: expected \"ideal\" or \"seed\""),
            ));
        }
    };
    let limits = match s.joint_limits_deg {
        Some(l) => {
            for (i, lim) in l.iter().enumerate() {
                if lim[0] >= lim[1] {
                    return Err(cfg(
                        path,
                        format!(
                            "stability.joint_limits_deg[{i}] = {lim:?}: expected [min, max] with min < max"
                        ),
                    ));
                }
            }
            [deg2(l[0]), deg2(l[1])]
        }
        None => d.limits,
    };
    let torque_limits = match s.torque_limits {
        Some(t) => {
            if t.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(cfg(
                    path,
                    format!("stability.torque_limits = {t:?}: expected positive N m per axis"),
                ));
            }
            [[-t[0], t[0]], [-t[1], t[1]]]
        }
        None => d.torque_limits,
    };
    let on_fall_ok = matches!(s.on_fall.as_deref(), None | Some("stop") | Some("continue"));
    if !on_fall_ok {
        return Err(cfg(
            path,
            "stability.on_fall: expected \"stop\" or \"continue\"",
        ));
    }
    Ok(PendulumConfig {
        station,
        mass: b.mass,
        inertia: b.inertia,
        cg: LoVec::from_raw(*b.cg.raw()),
        gravity: b.gravity,
        joint,
        stiffness: s.joint_stiffness.unwrap_or(d.stiffness),
        damping: s.joint_damping.unwrap_or(d.damping),
        controller: match &s.controller_gains {
            Some(g) => Some(AnkleController { ak: g.ak, ac: g.ac }),
            None => d.controller,
        },
        limits,
        torque_limits,
        locked: s.locked.unwrap_or(d.locked),
        initial: s.initial_deg.map_or(d.initial, deg2),
        initial_rate: s.initial_rate_deg.map_or(d.initial_rate, deg2),
        external_force: person.external_force.map(|e| SegmentForce {
            force: e.force,
            point: LoVec::from_raw(*e.point.raw()),
        }),
        fall_inclination: s.fall_angle_deg.map(f64::to_radians).or(d.fall_inclination),
        ..d
    })
}

/// `[load]` (or a study's `[[loads]]` entry, `field` naming it in errors)
/// resolved into the load's configuration; its station is `position`
/// (SH from G, m) turned by `beta_deg`.
pub fn load_config(t: &toml::Table, path: &Path, field: &str) -> Result<LoadConfig> {
    let l: RawLoad = toml::Value::Table(t.clone())
        .try_into()
        .map_err(|e| cfg(path, format!("[{field}]: {e}")))?;
    if !(l.position.iter().all(|x| x.is_finite()) && l.beta_deg.is_finite()) {
        return Err(cfg(
            path,
            format!("{field}.position and {field}.beta_deg must be finite"),
        ));
    }
    let station = StationFrame::new(ShVec::from_array(l.position), l.beta_deg.to_radians());
    match l.model.as_str() {
        "pendulum" | "slung" => {
            let d = SlungLoadConfig::default();
            Ok(LoadConfig::Slung(SlungLoadConfig {
                station,
                mass: l.mass.unwrap_or(d.mass),
                inertia: l.inertia.map_or(d.inertia, diag),
                cg: l.cg.map_or(d.cg, LoVec::from_array),
                gravity: l.gravity.unwrap_or(d.gravity),
                stiffness: l.joint_stiffness.unwrap_or(d.stiffness),
                damping: l.joint_damping.unwrap_or(d.damping),
                limits: match l.joint_limits_deg {
                    Some(x) => [deg2(x[0]), deg2(x[1])],
                    None => d.limits,
                },
                initial: l.initial_deg.map_or(d.initial, deg2),
                ..d
            }))
        }
        "cart" => {
            let d = CartConfig::default();
            let spring = |s: &Option<RawSpring>, d: SpringDamper| {
                s.as_ref().map_or(d, |s| SpringDamper { k: s.k, c: s.c })
            };
            Ok(LoadConfig::Cart(CartConfig {
                station,
                mass_lower: l.mass_lower.unwrap_or(d.mass_lower),
                mass_upper: l.mass_upper.unwrap_or(d.mass_upper),
                inertia_lower: l.inertia_lower.map_or(d.inertia_lower, diag),
                inertia_upper: l.inertia_upper.map_or(d.inertia_upper, diag),
                cg_lower: l.cg_lower.map_or(d.cg_lower, MoVec::from_array),
                pivot: l.pivot.map_or(d.pivot, MoVec::from_array),
                cg_upper: l.cg_upper.map_or(d.cg_upper, ToVec::from_array),
                gravity: l.gravity.unwrap_or(d.gravity),
                spring: spring(&l.spring, d.spring),
                torsion: spring(&l.torsion, d.torsion),
                travel_limits: l.travel_limits.unwrap_or(d.travel_limits),
                turn_limits: l.turn_limits_deg.map_or(d.turn_limits, deg2),
                ..d
            }))
        }
        other => Err(cfg(
            path,
            format!("{field}.model = {other:?}: expected \"pendulum\" (slung load) or \"cart\""),
        )),
    }
}

/// A resolved `[link]`: the link and where it is attached.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedLink {
    /// The link's law.
    pub config: LinkConfig,
    /// Attachment on the person (MO from A for a Graham block, LO for the pendulum), m.
    pub person_point: [f64; 3],
    /// Attachment on the load (LO for a slung load; TO from the upper body's CG for a cart), m.
    pub load_point: [f64; 3],
}

/// `[link]` (or a study load's `link`, `field` naming it in errors), resolved.
pub fn link_config(t: &toml::Table, path: &Path, field: &str) -> Result<ResolvedLink> {
    let l: RawLink = toml::Value::Table(t.clone())
        .try_into()
        .map_err(|e| cfg(path, format!("[{field}]: {e}")))?;
    let mode = match l.mode.as_deref().unwrap_or("both") {
        "both" => LinkMode::Both,
        "tension" => LinkMode::Tension,
        "compression" => LinkMode::Compression,
        "none" => LinkMode::None,
        other => {
            return Err(cfg(
                path,
                format!(
                    "{field}.mode = {other:?}: expected \"both\", \"tension\", \"compression\" or \"none\""
                ),
            ));
        }
    };
    Ok(ResolvedLink {
        config: LinkConfig {
            stiffness_tension: l.stiffness_tension,
            damping_tension: l.damping_tension,
            stiffness_compression: l.stiffness_compression,
            damping_compression: l.damping_compression,
            rest_length: l.rest_length,
            mode,
            force_limit: l.force_limit.unwrap_or(f64::INFINITY),
        },
        person_point: l.person_point,
        load_point: l.load_point,
    })
}

/// The person of a coupled run at `station`, with the link's attachment
/// point on it when linked.
pub fn person_config(
    p: &PersonSpec,
    station: StationFrame,
    link_point: Option<[f64; 3]>,
    path: &Path,
) -> Result<PersonConfig> {
    Ok(match &p.model {
        PersonModel::Graham(b) => PersonConfig::Graham(GrahamPersonConfig {
            block: b.clone(),
            station,
            external_force: p.external_force,
            link_point: link_point
                .map_or(GrahamPersonConfig::default().link_point, MoVec::from_array),
        }),
        PersonModel::Pendulum { raw, .. } => {
            let mut c = pendulum_config(raw, p, station, path)?;
            if let Some(l) = link_point {
                c.link_point = LoVec::from_array(l);
            }
            PersonConfig::Pendulum(c)
        }
    })
}

/// Put the link's attachment point on the load.
pub fn attach_load(load: &mut LoadConfig, load_point: [f64; 3]) {
    match load {
        LoadConfig::Slung(s) => s.link_point = LoVec::from_array(load_point),
        LoadConfig::Cart(c) => c.link_point = ToVec::from_array(load_point),
    }
}

/// What a fall of the person does (`stability.on_fall`; default stop).
pub fn fall_action(p: Option<&PersonSpec>) -> FallAction {
    match p
        .and_then(|p| match &p.model {
            PersonModel::Pendulum { raw, .. } => raw.on_fall.clone(),
            PersonModel::Graham(_) => None,
        })
        .as_deref()
    {
        Some("continue") => FallAction::Continue,
        _ => FallAction::Stop,
    }
}

/// The coupled configuration of a case.
pub fn coupled_config(case: &Case, t0: f64) -> Result<CoupledConfig> {
    let path = case.path.as_path();
    let link = case
        .link
        .as_ref()
        .map(|t| link_config(t, path, "link"))
        .transpose()?;
    let person = case
        .person
        .as_ref()
        .map(|p| person_config(p, case.station, link.as_ref().map(|l| l.person_point), path))
        .transpose()?;
    let mut load = case
        .load
        .as_ref()
        .map(|t| load_config(t, path, "load"))
        .transpose()?;
    if let (Some(l), Some(ld)) = (&link, load.as_mut()) {
        attach_load(ld, l.load_point);
    }
    Ok(CoupledConfig {
        start: t0,
        duration: case.run.steps() as f64 * case.run.dt,
        dt: case.run.dt,
        on_fall: fall_action(case.person.as_ref()),
        person,
        load,
        link: link.map(|l| l.config),
        ..CoupledConfig::default()
    })
}

/// MII events of a coupled run's person: the indices of each row's reaction
/// at A and the fall flag the model's events raise and clear (a fall is a
/// `fall`-mode MII for as long as the person is down). Shared by `mii run`
/// and the sweep's time-domain method.
pub struct PersonEvents<'a> {
    footprint: Option<&'a Footprint>,
    detector: EventDetector,
    fell: bool,
    falls: Vec<Event>,
}

impl<'a> PersonEvents<'a> {
    /// A detector with the person's thresholds (raw index units), its stance
    /// polygon when any, and the merging gap (s).
    pub fn new(
        thresholds: Thresholds,
        footprint: Option<&'a Footprint>,
        min_gap: f64,
    ) -> Result<Self> {
        Ok(Self {
            footprint,
            detector: EventDetector::new(EventConfig {
                thresholds,
                min_gap,
                total_modes: ModeSet::ALL,
            })?,
            fell: false,
            falls: Vec::new(),
        })
    }

    /// One output row's reaction at A (MO): its indices, after detection.
    pub fn row(&mut self, t: f64, reaction: &Reaction) -> Result<Indices> {
        let ix = Indices::compute(reaction, IndexScale::raw(), self.footprint).map_err(|e| {
            Error::NonFinite {
                quantity: e.to_string(),
                t,
            }
        })?;
        self.detector
            .push(t, &ModeSample::from_indices(&ix, self.fell))?;
        Ok(ix)
    }

    /// A model event: the person's falls and recoveries set the fall flag.
    pub fn event(&mut self, e: &Event) {
        match e.kind {
            EventKind::Fell(_) if e.source == "person" => {
                self.fell = true;
                self.falls.push(*e);
            }
            EventKind::Recovered if e.source == "person" => self.fell = false,
            _ => {}
        }
    }

    /// The events and the falls.
    pub fn finish(self) -> Result<(EventLog, Vec<Event>)> {
        Ok((self.detector.finish()?, self.falls))
    }
}

struct CsvSink<'a> {
    csv: CsvStream,
    row: Vec<f64>,
    events: Option<PersonEvents<'a>>,
    model_events: usize,
    n: usize,
    total: usize,
    progress: &'a dyn Progress,
}

impl Sink for CsvSink<'_> {
    fn row(&mut self, r: &Row) -> Result<()> {
        self.row.clear();
        self.row.push(r.t);
        if let (Some(ev), Some(out)) = (self.events.as_mut(), &r.person) {
            let ix = ev.row(r.t, &out.reaction)?;
            person_row(&mut self.row, &out.reaction, &ix);
            self.row.extend_from_slice(out.channels.values());
        }
        if let Some(out) = &r.load {
            self.row.extend_from_slice(&out.reaction.to_array());
            self.row.extend_from_slice(out.channels.values());
        }
        if let Some(l) = &r.link {
            self.row.push(l.tension);
        }
        self.csv.row(&self.row)?;
        self.n += 1;
        if self.n.is_multiple_of((self.total / 100).max(1)) {
            self.progress
                .update(self.n as f64 / self.total.max(1) as f64);
        }
        Ok(())
    }

    fn event(&mut self, e: &Event) -> Result<()> {
        self.model_events += 1;
        if let Some(ev) = self.events.as_mut() {
            ev.event(e);
        }
        Ok(())
    }
}

/// Run a case with a dynamic person, a load or a link.
pub fn run_coupled(
    case: &Case,
    source: &dyn MotionSource,
    t0: f64,
    n: usize,
    dir: &OutputDir,
    progress: &dyn Progress,
) -> Result<serde_json::Value> {
    let config = coupled_config(case, t0)?;
    let mut run = CoupledRun::new(&config, source)?;
    let mut columns = vec!["t".to_string()];
    let (has_person, has_load, has_link) = run.has();
    if has_person {
        columns.extend(PERSON_COLUMNS.iter().map(|s| s.to_string()));
        columns.extend(run.person_channels().iter().map(|s| s.to_string()));
    }
    if has_load {
        columns.extend(
            [
                "load_Fx", "load_Fy", "load_Fz", "load_Mx", "load_My", "load_Mz",
            ]
            .map(String::from),
        );
        columns.extend(run.load_channels().iter().map(|s| s.to_string()));
    }
    if has_link {
        columns.push("link_force".into());
    }
    let person = case.person.as_ref();
    let mut sink = CsvSink {
        csv: CsvStream::create(&dir.file("timeseries.csv"), columns)?,
        row: Vec::with_capacity(64),
        events: person
            .map(|p| PersonEvents::new(p.thresholds, p.footprint.as_ref(), case.events.min_gap))
            .transpose()?,
        model_events: 0,
        n: 0,
        total: n + 1,
        progress,
    };
    let summary = run.run(&mut sink)?;
    let CsvSink {
        csv,
        events,
        model_events,
        ..
    } = sink;
    csv.finish()?;
    let (log, falls) = match events {
        Some(ev) => {
            let (log, falls) = ev.finish()?;
            (Some(log), falls)
        }
        None => (None, vec![]),
    };
    let mut out = match (log, person) {
        (Some(log), Some(p)) => {
            write_events(&dir.file("events.csv"), &log.events)?;
            events_summary(&log, &p.thresholds)
        }
        _ => {
            write_events(&dir.file("events.csv"), &[])?;
            json!({ "duration_s": summary.end_time - t0 })
        }
    };
    out["model"] = json!({
        "steps": summary.steps,
        "end_time_s": summary.end_time,
        "ended_by": format!("{:?}", summary.ended_by),
        "falls": falls.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
        "model_events": model_events,
        "max_link_force_n": summary.max_link_force,
        "coupling": "link force re-evaluated in every RK4 stage (one ODE for the coupled system)",
    });
    Ok(out)
}
