//! The coordinator (`mii dist run`): the hub of a distributed run. It finds
//! the units of the case by role name, checks their data-model version and
//! case file, releases the steps (paced, or as fast as the units answer),
//! records what the units publish into the same output folder `mii run`
//! writes (`timeseries.csv`, `events.csv`, `summary.json` and, unless the
//! case turns it off, `report.html` with `plots/`), publishes what viewers
//! show, and handles pause, resume and stop requests and units that
//! disappear.
//!
//! # One step
//!
//! Step `k` is released by a tick. The motion provider answers with the
//! deck motion; each model advances from `t_{k-1}` to `t_k` with the link
//! force of `t_{k-1}` held (the exchange-once-per-step scheme, `[run]
//! coupling = "held"`) and publishes its attachment point; the link unit
//! publishes the force at `t_k`; each model publishes its outputs at `t_k`.
//! The coordinator writes the row of `t_k` once it has every output of the
//! step. With the same case, the rows are those of `mii run` with `coupling
//! = "held"`: the units run the same model code on the same values (the
//! binary payloads carry `f64` bit for bit).

use crate::error::{DistError, Result, wire};
use crate::keys::{DATA_MODEL_VERSION, Keys, Role};
use crate::net::{Bus, Inbound, NetOptions};
use crate::pacing::{Lateness, LatenessSummary, Pace, Pacer};
use crate::view::{self, ViewFrame};
use crate::wire::{
    Announce, Command, LinkMsg, OutputMsg, ShipMsg, Status, UnitInfo, decode_tick, encode_tick,
};
use criteria::events::MiiEvent;
use mii::case::Case;
use mii::detect::PersonEvents;
use mii::models::coupled::{CouplingScheme, FallAction, Integrator};
use mii::models::stepper::{Event, EventKind, StopReason};
use mii::outdir::{OutputDir, csv_stream, write_json};
use mii::run::files::{PERSON_COLUMNS, events_summary, person_row, write_events};
use mii::run::record::RunRecord;
use serde_json::json;
use shipmotion::kinematics::{AngleSequence, ShipMotionSample};
use shipmotion::motion::MotionSource;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// What the coordinator does when a unit disappears during a run.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum OnLoss {
    /// End the run at once; the rows written so far are kept (a partial run).
    Stop,
    /// Stop releasing steps and wait for `mii dist ctl stop` (the viewer keeps
    /// showing the last state); then end as for `Stop`.
    Hold,
}

/// The options of `mii dist run`.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The case file.
    pub case: PathBuf,
    /// The output folder (default: the case's `[run] output`).
    pub out: Option<PathBuf>,
    /// Replace an earlier output of the toolkit there.
    pub force: bool,
    /// The session name.
    pub session: String,
    /// The pace.
    pub pace: String,
    /// What a lost unit does.
    pub on_loss: OnLoss,
    /// How long to wait for every unit to appear.
    pub wait_units: Duration,
    /// How long a step may take before the run fails, naming who is late.
    pub step_timeout: Duration,
    /// Wait for a `start` command once every unit is ready.
    pub wait_start: bool,
    /// The network.
    pub net: NetOptions,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum EndedBy {
    /// Every step was taken.
    Completed,
    /// A fall ended it (`[events] on_fall = "stop"`, the default).
    Fell,
    /// Stopped on request.
    Stopped,
    /// A unit disappeared.
    UnitLost {
        /// Its role.
        role: Role,
    },
    /// A unit reported an error.
    UnitFailed {
        /// Its role.
        role: Role,
        /// Its message.
        message: String,
    },
}

impl EndedBy {
    /// True for an ending the user asked for or the case planned.
    pub fn is_normal(&self) -> bool {
        matches!(self, EndedBy::Completed | EndedBy::Fell | EndedBy::Stopped)
    }

    fn describe(&self, t: f64, k: u64) -> String {
        match self {
            EndedBy::Completed => "completed".into(),
            EndedBy::Fell => format!("a fall at t = {t} s"),
            EndedBy::Stopped => format!("stopped on request after step {k} (t = {t} s)"),
            EndedBy::UnitLost { role } => format!(
                "unit '{role}' disappeared after step {k} (t = {t} s): the rows up to that time are complete and kept"
            ),
            EndedBy::UnitFailed { role, message } => format!(
                "unit '{role}' failed after step {k} (t = {t} s): {message}; the rows up to that time are complete and kept"
            ),
        }
    }
}

/// What a finished run reports.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// The output folder.
    pub output: PathBuf,
    /// `summary.json`.
    pub summary: serde_json::Value,
    /// How it ended.
    pub ended_by: EndedBy,
    /// Rows written.
    pub rows: usize,
    /// Step lateness of a paced run.
    pub lateness: Option<LatenessSummary>,
    /// Steps per wall-clock second over the stepping loop.
    pub steps_per_s: f64,
}

/// SHA-256 (hex) of a file's bytes.
pub fn file_digest(path: &Path) -> Result<String> {
    use sha2::Digest;
    let bytes = std::fs::read(path).map_err(|e| mii::error::Error::io(path, e))?;
    let d = sha2::Sha256::digest(&bytes);
    Ok(d.iter().map(|b| format!("{b:02x}")).collect())
}

/// The roles a case needs: the motion provider, and the person, the load
/// and the link it has.
pub fn case_roles(case: &Case) -> Vec<Role> {
    let mut r = vec![Role::Motion];
    if case.person.is_some() {
        r.push(Role::Person);
    }
    if case.load.is_some() {
        r.push(Role::Load);
    }
    if case.link.is_some() {
        r.push(Role::Link);
    }
    r
}

/// Refuses cases the distributed run cannot reproduce: it exchanges once per
/// step (the held scheme) and its units step with RK4.
pub fn check_case(case: &Case) -> Result<()> {
    let unsupported = |message: &str| DistError::Unsupported {
        path: case.path.display().to_string(),
        message: message.to_string(),
    };
    if case.run.coupling != CouplingScheme::HeldForce && case.link.is_some() {
        return Err(unsupported(
            "run.coupling: the distributed run exchanges the link force once per step; set \
             [run] coupling = \"held\" (the stage scheme needs both models' integrator stages in \
             one process: use `mii run` for it)",
        ));
    }
    if !matches!(case.run.integrator, Integrator::Rk4) {
        return Err(unsupported(
            "run.integrator: the units step with fixed-step RK4; remove the adaptive integrator \
             or use `mii run`",
        ));
    }
    if case.person.is_none() && case.load.is_none() {
        return Err(unsupported(
            "the case has neither a person nor a load: nothing to run",
        ));
    }
    Ok(())
}

/// The motion as received from the provider, for the plotting record: the
/// samples of the last steps (the record asks for the current step's).
struct ReceivedMotion {
    recent: Mutex<Vec<ShipMotionSample>>,
    sequence: AngleSequence,
    span: (f64, f64),
}

impl ReceivedMotion {
    fn push(&self, s: ShipMotionSample) {
        let mut g = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        if g.len() >= 4 {
            g.remove(0);
        }
        g.push(s);
    }
    fn latest(&self) -> Option<ShipMotionSample> {
        self.recent
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .last()
            .copied()
    }
}

impl MotionSource for ReceivedMotion {
    fn sample(&self, t: f64) -> ShipMotionSample {
        let g = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        g.iter()
            .rev()
            .find(|s| s.t.to_bits() == t.to_bits())
            .or(g.last())
            .copied()
            .unwrap_or_else(|| ShipMotionSample {
                t,
                ..ShipMotionSample::default()
            })
    }
    fn sequence(&self) -> AngleSequence {
        self.sequence
    }
    fn time_span(&self) -> (f64, f64) {
        self.span
    }
}

/// The outputs of one step, as they arrive.
#[derive(Default)]
struct StepData {
    ship: Option<ShipMsg>,
    person: Option<OutputMsg>,
    load: Option<OutputMsg>,
    link: Option<LinkMsg>,
}

impl StepData {
    fn complete(&self, roles: &[Role]) -> bool {
        roles.iter().all(|r| match r {
            Role::Motion => self.ship.is_some(),
            Role::Person => self.person.is_some(),
            Role::Load => self.load.is_some(),
            Role::Link => self.link.is_some(),
        })
    }
    fn missing(&self, roles: &[Role]) -> Vec<Role> {
        roles
            .iter()
            .copied()
            .filter(|r| match r {
                Role::Motion => self.ship.is_none(),
                Role::Person => self.person.is_none(),
                Role::Load => self.load.is_none(),
                Role::Link => self.link.is_none(),
            })
            .collect()
    }
}

/// Something that interrupts the waiting for a step.
enum Interrupt {
    Ended(EndedBy),
    Fatal(DistError),
}

struct Coordinator {
    bus: Bus,
    keys: Keys,
    roles: Vec<Role>,
    zids: BTreeMap<Role, String>,
    on_loss: OnLoss,
    step_timeout: Duration,
    paused: bool,
    stop_requested: bool,
    started: bool,
    /// Data that arrived ahead of its step (by step index).
    ahead: BTreeMap<u64, StepData>,
}

impl Coordinator {
    /// Handles one inbound message during a run; returns an interrupt for
    /// losses, failures and stops.
    fn handle(&mut self, msg: Inbound) -> std::result::Result<(), Interrupt> {
        let keys = &self.keys;
        match msg {
            Inbound::Alive { key, alive } => {
                if let Some((role, zid)) = keys.parse_alive(&key) {
                    if self.zids.get(&role) == Some(&zid) && !alive && self.roles.contains(&role) {
                        return Err(Interrupt::Ended(EndedBy::UnitLost { role }));
                    }
                    if alive && let Some(holder) = self.zids.get(&role).filter(|z| **z != zid) {
                        eprintln!(
                            "warning: a second unit '{role}' (Zenoh id {zid}) appeared in session '{}'; refused (unit {holder} has the role)",
                            keys.session()
                        );
                        let refuse = Announce::Refuse {
                            zid,
                            holder: holder.clone(),
                        };
                        let _ = self
                            .bus
                            .put(&keys.control(), serde_json::to_vec(&refuse).expect("json"));
                    }
                }
                Ok(())
            }
            Inbound::Data { key, payload } => {
                if key == keys.command() {
                    match serde_json::from_slice::<Command>(&payload) {
                        Ok(Command::Pause) => self.paused = true,
                        Ok(Command::Resume) => self.paused = false,
                        Ok(Command::Start) => self.started = true,
                        Ok(Command::Stop) => self.stop_requested = true,
                        Err(e) => eprintln!("warning: ignored a malformed command on {key}: {e}"),
                    }
                    return Ok(());
                }
                if let Some(role) = keys.parse_role("status", &key) {
                    if let Ok(Status::Error { message, zid, .. }) =
                        serde_json::from_slice::<Status>(&payload)
                        && self.zids.get(&role) == Some(&zid)
                    {
                        return Err(Interrupt::Ended(EndedBy::UnitFailed { role, message }));
                    }
                    return Ok(());
                }
                let fatal = |e| Interrupt::Fatal(e);
                if key == keys.ship() {
                    let m = ShipMsg::decode(&payload)
                        .map_err(wire(&key))
                        .map_err(fatal)?;
                    let k = m.step;
                    self.ahead.entry(k).or_default().ship = Some(m);
                } else if key == keys.link() {
                    let m = LinkMsg::decode(&payload)
                        .map_err(wire(&key))
                        .map_err(fatal)?;
                    let k = m.step;
                    self.ahead.entry(k).or_default().link = Some(m);
                } else if let Some(role) = keys.parse_role("data/output", &key) {
                    let m = OutputMsg::decode(&payload)
                        .map_err(wire(&key))
                        .map_err(fatal)?;
                    let slot = self.ahead.entry(m.step).or_default();
                    match role {
                        Role::Person => slot.person = Some(m),
                        Role::Load => slot.load = Some(m),
                        _ => {}
                    }
                } else if key == keys.tick() {
                    // Our own ticks (a subscription overlap); nothing to do.
                    let _ = decode_tick(&payload);
                }
                Ok(())
            }
        }
    }

    /// Waits for every output of step `k`.
    fn collect(&mut self, k: u64) -> std::result::Result<StepData, Interrupt> {
        let deadline = Instant::now() + self.step_timeout;
        loop {
            if self.ahead.get(&k).is_some_and(|d| d.complete(&self.roles)) {
                return Ok(self.ahead.remove(&k).unwrap_or_default());
            }
            let now = Instant::now();
            if now >= deadline {
                let missing = self
                    .ahead
                    .get(&k)
                    .map_or_else(|| self.roles.clone(), |d| d.missing(&self.roles));
                let names: Vec<String> = missing.iter().map(|r| format!("'{r}'")).collect();
                return Err(Interrupt::Fatal(DistError::Unit {
                    role: missing.first().copied().unwrap_or(Role::Motion),
                    message: format!(
                        "no data for step {k} after {} s from {} (is a unit stuck, or the network cut?)",
                        self.step_timeout.as_secs_f64(),
                        names.join(", ")
                    ),
                }));
            }
            if let Some(msg) = self.bus.next(deadline - now) {
                self.handle(msg)?;
                if self.stop_requested {
                    return Err(Interrupt::Ended(EndedBy::Stopped));
                }
            }
        }
    }

    /// Waits (handling messages) until `until`, or while paused.
    fn wait(&mut self, until: Option<Instant>) -> std::result::Result<(), Interrupt> {
        loop {
            if self.stop_requested {
                return Err(Interrupt::Ended(EndedBy::Stopped));
            }
            let now = Instant::now();
            let timeout = if self.paused {
                Duration::from_millis(100)
            } else {
                match until {
                    Some(u) if u > now => u - now,
                    _ => return Ok(()),
                }
            };
            if let Some(msg) = self.bus.next(timeout) {
                self.handle(msg)?;
            }
        }
    }
}

/// Discovers the units of `roles`: exactly one live token per role, then
/// their descriptions, checked against this build and the case.
fn discover(
    bus: &mut Bus,
    roles: &[Role],
    digest: &str,
    wait: Duration,
) -> Result<BTreeMap<Role, UnitInfo>> {
    let keys = bus.keys.clone();
    let start = Instant::now();
    let mut present: BTreeMap<Role, BTreeSet<String>> = BTreeMap::new();
    let mut announced = false;
    loop {
        let missing: Vec<Role> = roles
            .iter()
            .copied()
            .filter(|r| present.get(r).is_none_or(BTreeSet::is_empty))
            .collect();
        for (role, ids) in &present {
            if ids.len() > 1 {
                return Err(DistError::Duplicate {
                    role: *role,
                    session: keys.session().to_string(),
                    ids: ids.iter().cloned().collect::<Vec<_>>().join(", "),
                });
            }
        }
        if missing.is_empty() {
            // Give a second claimant that started at the same moment a
            // chance to show up before the run is fixed.
            let settle = Instant::now() + Duration::from_millis(300);
            while let Some(m) = bus.next(settle.saturating_duration_since(Instant::now())) {
                if let Inbound::Alive { key, alive } = m
                    && let Some((role, zid)) = keys.parse_alive(&key)
                {
                    let set = present.entry(role).or_default();
                    if alive {
                        set.insert(zid);
                    } else {
                        set.remove(&zid);
                    }
                }
            }
            if let Some((role, ids)) = present.iter().find(|(_, ids)| ids.len() > 1) {
                return Err(DistError::Duplicate {
                    role: *role,
                    session: keys.session().to_string(),
                    ids: ids.iter().cloned().collect::<Vec<_>>().join(", "),
                });
            }
            if roles
                .iter()
                .all(|r| present.get(r).is_some_and(|s| s.len() == 1))
            {
                break;
            }
            continue;
        }
        let waited = start.elapsed();
        if waited >= wait {
            return Err(DistError::Missing {
                session: keys.session().to_string(),
                waited_s: wait.as_secs_f64(),
                missing: missing
                    .iter()
                    .map(|r| r.name())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        if !announced && waited > Duration::from_secs(2) {
            eprintln!(
                "waiting for units of session '{}': {}",
                keys.session(),
                missing
                    .iter()
                    .map(|r| r.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            announced = true;
        }
        if let Some(Inbound::Alive { key, alive }) = bus.next(Duration::from_millis(200))
            && let Some((role, zid)) = keys.parse_alive(&key)
        {
            let set = present.entry(role).or_default();
            if alive {
                set.insert(zid);
            } else {
                set.remove(&zid);
            }
        }
    }
    let mut infos = BTreeMap::new();
    for &role in roles {
        let zid = present[&role].iter().next().cloned().unwrap_or_default();
        let mut answers = vec![];
        for _ in 0..20 {
            answers = bus.query(&keys.info(role), Duration::from_secs(2))?;
            if !answers.is_empty() {
                break;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let infos_of: Vec<UnitInfo> = answers
            .iter()
            .filter_map(|(_, p)| serde_json::from_slice::<UnitInfo>(p).ok())
            .collect();
        if infos_of.len() > 1 {
            return Err(DistError::Duplicate {
                role,
                session: keys.session().to_string(),
                ids: infos_of
                    .iter()
                    .map(|i| i.zid.clone())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let info = infos_of.into_iter().next().ok_or_else(|| DistError::Unit {
            role,
            message: format!(
                "its liveliness token (Zenoh id {zid}) is there but it does not describe itself on {}",
                keys.info(role)
            ),
        })?;
        if info.data_model != DATA_MODEL_VERSION {
            return Err(DistError::Version {
                role,
                found: info.data_model,
                ours: DATA_MODEL_VERSION,
                host: info.host.clone(),
                pid: info.pid,
                mii_version: info.mii_version.clone(),
            });
        }
        if info.case_digest != digest {
            return Err(DistError::CaseMismatch {
                role,
                host: info.host.clone(),
                theirs: info.case_digest.clone(),
                ours: digest.to_string(),
            });
        }
        infos.insert(role, info);
    }
    Ok(infos)
}

/// The start time and number of steps the motion provider announced.
fn grid_of(info: &UnitInfo) -> Option<(f64, u64, (f64, f64))> {
    let g = info.grid.as_ref()?;
    Some((
        f64::from_bits(g.start_bits),
        g.steps,
        (f64::from_bits(g.span_bits.0), f64::from_bits(g.span_bits.1)),
    ))
}

/// Runs a case distributed (module docs).
pub fn run(opts: &RunOptions) -> Result<RunReport> {
    let case = Case::load(&opts.case)?;
    check_case(&case)?;
    let digest = file_digest(&opts.case)?;
    let roles = case_roles(&case);
    let keys = Keys::new(&opts.session).map_err(|message| DistError::Unsupported {
        path: "--session".into(),
        message,
    })?;
    let mut bus = Bus::open(keys.clone(), &opts.net)?;
    for k in [
        keys.ship(),
        keys.link(),
        keys.output(Role::Person),
        keys.output(Role::Load),
        keys.status_all(),
        keys.command(),
    ] {
        bus.subscribe(&k)?;
    }
    bus.watch_alive(&keys.alive_all())?;
    bus.declare_alive(&keys.coordinator_alive())?;
    let infos = discover(&mut bus, &roles, &digest, opts.wait_units)?;
    let motion_info = &infos[&Role::Motion];
    let (t0, n, span) = grid_of(motion_info).ok_or_else(|| DistError::Unit {
        role: Role::Motion,
        message: "its description has no time grid".into(),
    })?;
    let zids: BTreeMap<Role, String> = infos.iter().map(|(r, i)| (*r, i.zid.clone())).collect();

    // Prepare: every unit checks and answers ready.
    let run_id = format!("{}-{}", std::process::id(), t0.to_bits() ^ n);
    let prepare = Announce::Prepare {
        run_id: run_id.clone(),
        data_model: DATA_MODEL_VERSION,
        case_digest: digest.clone(),
        roles: roles.iter().map(|r| r.name().to_string()).collect(),
        start_bits: t0.to_bits(),
        steps: n,
        units: zids
            .iter()
            .map(|(r, z)| (r.name().to_string(), z.clone()))
            .collect(),
    };
    bus.put(&keys.control(), serde_json::to_vec(&prepare).expect("json"))?;
    let mut ready: BTreeSet<Role> = BTreeSet::new();
    let deadline = Instant::now() + Duration::from_secs(30);
    while ready.len() < roles.len() {
        let now = Instant::now();
        if now >= deadline {
            let missing: Vec<&str> = roles
                .iter()
                .filter(|r| !ready.contains(r))
                .map(|r| r.name())
                .collect();
            return Err(DistError::Unit {
                role: roles
                    .iter()
                    .copied()
                    .find(|r| !ready.contains(r))
                    .unwrap_or(Role::Motion),
                message: format!("not ready after 30 s: {}", missing.join(", ")),
            });
        }
        match bus.next(deadline - now) {
            Some(Inbound::Data { key, payload }) => {
                if let Some(role) = keys.parse_role("status", &key) {
                    match serde_json::from_slice::<Status>(&payload) {
                        Ok(Status::Ready { run_id: r, zid })
                            if r == run_id && zids.get(&role) == Some(&zid) =>
                        {
                            ready.insert(role);
                        }
                        Ok(Status::Error { message, zid, .. }) if zids.get(&role) == Some(&zid) => {
                            end_units(&bus, &run_id, &message);
                            return Err(DistError::Unit { role, message });
                        }
                        _ => {}
                    }
                }
            }
            Some(Inbound::Alive { key, alive: false }) => {
                if let Some((role, zid)) = keys.parse_alive(&key)
                    && zids.get(&role) == Some(&zid)
                {
                    end_units(&bus, &run_id, "a unit left before the start");
                    return Err(DistError::Unit {
                        role,
                        message: "disappeared before the run started".into(),
                    });
                }
            }
            _ => {}
        }
    }

    // The output folder and the recorder.
    let target = opts.out.clone().unwrap_or_else(|| case.run.output.clone());
    let dir = OutputDir::create(&target, opts.force)?;
    let person_channels: Vec<String> = infos
        .get(&Role::Person)
        .map(|i| i.channels.clone())
        .unwrap_or_default();
    let load_channels: Vec<String> = infos
        .get(&Role::Load)
        .map(|i| i.channels.clone())
        .unwrap_or_default();
    let mut columns = vec!["t".to_string()];
    if case.person.is_some() {
        columns.extend(PERSON_COLUMNS.iter().map(|s| s.to_string()));
        columns.extend(person_channels.iter().cloned());
    }
    if case.load.is_some() {
        columns.extend(
            [
                "load_Fx", "load_Fy", "load_Fz", "load_Mx", "load_My", "load_Mz",
            ]
            .map(String::from),
        );
        columns.extend(load_channels.iter().cloned());
    }
    if case.link.is_some() {
        columns.push("link_force".into());
    }
    let motion = ReceivedMotion {
        recent: Mutex::new(Vec::new()),
        sequence: AngleSequence::default(),
        span,
    };
    let rows_max = n as usize + 1;
    // The plotting record: the report's figures, and the scene viewers see.
    let mut record = RunRecord::new(&case, &motion, rows_max, &columns[1..]);
    let mut csv = csv_stream(&dir.file("timeseries.csv"), columns.clone())?;
    let person = case.person.as_ref();
    let mut detector = person
        .map(|p| PersonEvents::new(p.thresholds, p.footprint.as_ref(), case.events.min_gap))
        .transpose()?;
    let thresholds = person.map(|p| p.thresholds);
    let view_info = view::info_json(&case, &keys, &infos, &columns, t0, n, opts);
    // Late viewers ask for the run's description; early ones get it now.
    bus.answer(
        &keys.view("info"),
        serde_json::to_vec(&view_info).expect("json"),
    )?;
    let _ = bus.put(
        &keys.view("info"),
        serde_json::to_vec(&view_info).expect("json"),
    );
    let tick = bus.publisher(&keys.tick())?;
    let frame_pub = bus.publisher(&keys.view("frame"))?;
    let event_pub = bus.publisher(&keys.view("event"))?;

    let mut co = Coordinator {
        bus,
        keys: keys.clone(),
        roles: roles.clone(),
        zids,
        on_loss: opts.on_loss,
        step_timeout: opts.step_timeout,
        paused: false,
        stop_requested: false,
        started: !opts.wait_start,
        ahead: BTreeMap::new(),
    };
    let announce_state = |co: &Coordinator, s: &str, message: &str| {
        let _ = co.bus.put(
            &co.keys.view("state"),
            serde_json::to_vec(&json!({"state": s, "message": message})).expect("json"),
        );
    };
    if !co.started {
        eprintln!(
            "every unit is ready; waiting for `mii dist ctl start --session {}`",
            keys.session()
        );
        announce_state(&co, "waiting", "every unit is ready; waiting for start");
        while !co.started && !co.stop_requested {
            if let Some(m) = co.bus.next(Duration::from_millis(200))
                && let Err(i) = co.handle(m)
            {
                match i {
                    Interrupt::Fatal(e) => return Err(e),
                    Interrupt::Ended(_) => break,
                }
            }
        }
    }

    let pace = Pace::parse(&opts.pace, case.run.dt).map_err(|message| DistError::Unsupported {
        path: "--pace".into(),
        message,
    })?;
    let period = match pace {
        Pace::Rate(r) => 1.0 / r,
        Pace::Fast => 0.0,
    };
    let mut pacer = Pacer::new(pace);
    let mut lateness = Lateness::default();
    let mut row = Vec::with_capacity(columns.len());
    let mut model_events = 0usize;
    let mut all_events: Vec<Event> = Vec::new();
    let mut max_link: f64 = 0.0;
    let mut rows = 0usize;
    let mut last_frame = Instant::now() - Duration::from_secs(1);
    let mut over = [false; 4];
    let mut ended = EndedBy::Completed;
    let mut last_t = t0;
    let mut last_k = 0u64;
    let loop_start = Instant::now();
    announce_state(&co, "running", "");
    let mut k = 0u64;
    let mut was_paused = false;
    while !co.stop_requested && k <= n {
        // Pause and pacing, then release step k.
        if co.paused {
            if !was_paused {
                announce_state(&co, "paused", &format!("paused at t = {last_t} s"));
            }
            was_paused = true;
            pacer.pause();
        }
        let due = pacer.due(k, Instant::now());
        if let Err(i) = co.wait(due) {
            match i {
                Interrupt::Ended(e) => {
                    ended = e;
                    break;
                }
                Interrupt::Fatal(e) => return Err(e),
            }
        }
        if was_paused && !co.paused {
            announce_state(&co, "running", "");
            was_paused = false;
            pacer.anchor(Instant::now(), k);
        }
        let due = pacer.due(k, Instant::now());
        tick.put(encode_tick(k))?;
        let data = match co.collect(k) {
            Ok(d) => d,
            Err(Interrupt::Ended(e)) => {
                ended = e;
                break;
            }
            Err(Interrupt::Fatal(e)) => return Err(e),
        };
        if let Some(d) = due {
            lateness.push(Instant::now().saturating_duration_since(d).as_secs_f64());
        }
        // The row of t_k, as `mii run` writes it.
        let t = t0 + k as f64 * case.run.dt;
        if let Some(s) = &data.ship {
            for sample in &s.samples {
                motion.push(*sample);
            }
        }
        let mut step_events: Vec<Event> = Vec::new();
        for m in [&data.person, &data.load].into_iter().flatten() {
            step_events.extend_from_slice(&m.events);
        }
        if let Some(l) = &data.link {
            step_events.extend_from_slice(&l.events);
        }
        if k > 0 {
            for e in &step_events {
                model_events += 1;
                if let Some(d) = detector.as_mut() {
                    d.event(e);
                }
            }
            all_events.extend_from_slice(&step_events);
        }
        row.clear();
        row.push(t);
        let mut ix = None;
        if let (Some(d), Some(out)) = (detector.as_mut(), &data.person) {
            let i = d.sample(t, &out.reaction)?;
            person_row(&mut row, &out.reaction, &i);
            row.extend_from_slice(&out.channels);
            ix = Some(i);
        }
        if let Some(out) = &data.load {
            row.extend_from_slice(&out.reaction.to_array());
            row.extend_from_slice(&out.channels);
        }
        if let Some(l) = &data.link {
            row.push(l.tension);
            max_link = max_link.max(l.tension.abs());
        }
        csv.row(&row).map_err(mii::error::Error::from)?;
        rows += 1;
        last_t = t;
        last_k = k;
        let frames_before = record.frame_t.len();
        record.push(t, &row[1..]);
        // What viewers see: events at once, frames at most 25 times a second.
        let mut texts: Vec<(String, &str)> = step_events
            .iter()
            .filter(|_| k > 0)
            .map(|e| (view::describe_event(e), "model"))
            .collect();
        if let (Some(i), Some(th)) = (&ix, &thresholds) {
            let now_over = view::over_thresholds(i, th);
            for (m, (&was, &is)) in over.iter().zip(now_over.iter()).enumerate() {
                if is && !was {
                    texts.push((
                        format!("{} above its threshold", view::INDEX_NAMES[m]),
                        "mii",
                    ));
                }
            }
            over = now_over;
        }
        for (text, kind) in texts {
            let _ = event_pub.put(
                serde_json::to_vec(&json!({"t": t, "text": text, "kind": kind})).expect("json"),
            );
        }
        let frame_now = record.frame_t.len() > frames_before;
        if frame_now && last_frame.elapsed() >= Duration::from_millis(40) || k == n {
            last_frame = Instant::now();
            let f = ViewFrame::build(
                k,
                t,
                &record,
                ix.as_ref(),
                data.link.as_ref().map(|l| l.tension),
                if period > 0.0 {
                    due.map(|d| Instant::now().saturating_duration_since(d).as_secs_f64() * 1e3)
                } else {
                    None
                },
                over.iter().any(|&o| o),
            );
            let _ = frame_pub.put(serde_json::to_vec(&f).expect("json"));
        }
        let fell = step_events
            .iter()
            .any(|e| matches!(e.kind, EventKind::Fell(_)) && e.source == "person");
        if k > 0 && fell && case.fall_action() == FallAction::Stop {
            ended = EndedBy::Fell;
            break;
        }
        k += 1;
    }
    if co.stop_requested && ended == EndedBy::Completed && k <= n {
        ended = EndedBy::Stopped;
    }
    let elapsed = loop_start.elapsed().as_secs_f64();
    if let EndedBy::UnitLost { role } = &ended {
        eprintln!(
            "error: unit '{role}' disappeared after step {last_k} (t = {last_t} s); the {rows} rows written are complete"
        );
        if co.on_loss == OnLoss::Hold {
            eprintln!(
                "holding (--on-loss hold): the run cannot continue without the unit's state; `mii dist ctl stop --session {}` ends it and writes the output",
                keys.session()
            );
            announce_state(
                &co,
                "held",
                &format!("unit '{role}' disappeared at t = {last_t} s; holding"),
            );
            co.stop_requested = false;
            while !co.stop_requested {
                if let Some(m) = co.bus.next(Duration::from_millis(200)) {
                    let _ = co.handle(m);
                }
            }
        }
    }
    let reason = ended.describe(last_t, last_k);
    end_units(&co.bus, &run_id, &reason);
    announce_state(&co, "ended", &reason);

    // Files, as `mii run` writes them.
    csv.finish().map_err(mii::error::Error::from)?;
    let (log, falls) = match detector {
        Some(d) => {
            let (log, falls) = d.finish()?;
            (Some(log), falls)
        }
        None => (None, vec![]),
    };
    let (mut summary, mii_events): (serde_json::Value, Vec<MiiEvent>) = match (log, person) {
        (Some(log), Some(p)) => {
            write_events(&dir.file("events.csv"), &log.events)?;
            (events_summary(&log, &p.thresholds), log.events)
        }
        _ => {
            write_events(&dir.file("events.csv"), &[])?;
            (json!({ "duration_s": last_t - t0 }), vec![])
        }
    };
    let ended_by = match &ended {
        EndedBy::Fell => format!(
            "{:?}",
            StopReason::Fell(*falls.last().unwrap_or(&Event {
                t: last_t,
                source: "person",
                kind: EventKind::Recovered,
            }))
        ),
        _ => format!("{:?}", StopReason::End),
    };
    summary["model"] = json!({
        "steps": last_k,
        "end_time_s": last_t,
        "ended_by": ended_by,
        "falls": falls.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
        "model_events": model_events,
        "max_link_force_n": max_link,
        "coupling": "held: link force computed at the start of each step and held over it (exchange once per step)",
        "integrator": "Rk4",
    });
    let lat = lateness.summary(period.max(f64::MIN_POSITIVE));
    summary["distributed"] = json!({
        "session": keys.session(),
        "data_model": DATA_MODEL_VERSION,
        "complete": ended.is_normal(),
        "ended": reason,
        "rows": rows,
        "pace": match pace { Pace::Fast => json!("fast"), Pace::Rate(r) => json!(r) },
        "steps_per_s": rows as f64 / elapsed.max(1e-9),
        "lateness": lat,
        "units": infos.iter().map(|(r, i)| (r.name().to_string(), json!({
            "host": i.host, "pid": i.pid, "zid": i.zid, "model": i.model, "mii_version": i.mii_version,
        }))).collect::<serde_json::Map<_, _>>(),
    });
    summary["case"] = json!(case.path.display().to_string());
    summary["motion"] = json!(motion_info.model);
    summary["mii_version"] = json!(env!("CARGO_PKG_VERSION"));
    summary["defaults"] = case.defaults.to_json();
    summary["station"] = json!({
        "position_m": case.station.position.to_array(),
        "beta_deg": case.station.beta.to_degrees(),
    });
    write_json(&dir.file("summary.json"), &summary)?;
    if case.run.report && rows >= 2 {
        mii::run::report::write_run_report(&case, &mut record, &mii_events, &summary, &dir)?;
    }
    let _ = motion.latest();
    let output = dir.commit("mii dist run")?;
    co.bus.close();
    Ok(RunReport {
        output,
        summary,
        ended_by: ended,
        rows,
        lateness: lat,
        steps_per_s: rows as f64 / elapsed.max(1e-9),
    })
}

/// Tells the units the run is over (they exit).
fn end_units(bus: &Bus, run_id: &str, reason: &str) {
    let end = Announce::End {
        run_id: run_id.to_string(),
        reason: reason.to_string(),
    };
    let _ = bus.put(&bus.keys.control(), serde_json::to_vec(&end).expect("json"));
}

/// Sends a command to the coordinator of a session (`mii dist ctl`).
pub fn send_command(session: &str, command: Command, net: &NetOptions) -> Result<()> {
    let keys = Keys::new(session).map_err(|message| DistError::Unsupported {
        path: "--session".into(),
        message,
    })?;
    let bus = Bus::open(keys.clone(), net)?;
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        if !bus
            .alive_now(&keys.coordinator_alive(), Duration::from_secs(1))?
            .is_empty()
        {
            break;
        }
        if Instant::now() >= deadline {
            return Err(DistError::CoordinatorLost {
                session: session.to_string(),
            });
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    bus.put(&keys.command(), serde_json::to_vec(&command).expect("json"))?;
    // Let the sample leave before the session closes.
    std::thread::sleep(Duration::from_millis(200));
    bus.close();
    Ok(())
}
