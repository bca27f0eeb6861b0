//! A unit process (`mii dist unit ROLE`): one co-simulation unit of the case
//! ([`mii::cosim::unit::Unit`], the same unit the FMUs export) on the
//! network.
//!
//! A unit joins its session by name: it waits for the session's
//! coordinator, refuses to start when a unit of its role is already there,
//! declares its liveliness token and answers queries for its description.
//! When the coordinator prepares a run, the unit checks the data-model
//! version and the case file, initializes at the run's start time and says
//! it is ready. Then it only reacts to data (module docs of
//! [`crate::coordinator`] for one step):
//!
//! * motion: on tick `k`, publishes the deck motion of step `k`, then
//!   advances;
//! * person / load: on the deck motion of step `k`, steps from `t_{k-1}`
//!   with the link force of `t_{k-1}` held, then publishes its attachment
//!   point; on the link force of `t_k`, publishes its outputs;
//! * link: on both attachment points of step `k`, publishes the force.
//!
//! A unit ends when the coordinator ends the run or disappears.

use crate::coordinator::{case_roles, file_digest};
use crate::error::{DistError, Result, wire};
use crate::keys::{DATA_MODEL_VERSION, Keys, Role};
use crate::net::{Bus, Inbound, NetOptions};
use crate::wire::{
    Announce, AttachMsg, Grid, LinkMsg, OutputMsg, ShipMsg, Status, UnitInfo, decode_tick,
    regime_of,
};
use criteria::indices::Reaction;
use mii::case::Case;
use mii::cosim::catalogue::MOTION_QUANTITIES;
use mii::cosim::unit::Unit;
use mii::models::link::LinkRegime;
use mii::models::stepper::{Attachment, Event, EventKind, StopReason};
use shipmotion::frames::InVec;
use shipmotion::kinematics::{AngleSequence, Euler, ShipMotionSample};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The options of `mii dist unit`.
#[derive(Clone, Debug)]
pub struct UnitOptions {
    /// The role.
    pub role: Role,
    /// The case file.
    pub case: PathBuf,
    /// The session.
    pub session: String,
    /// The network.
    pub net: NetOptions,
    /// How long to wait for the coordinator.
    pub wait: Duration,
    /// The data-model version to claim (tests of the version check only).
    pub data_model: u16,
}

/// How a unit ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitEnd {
    /// The coordinator's reason.
    pub reason: String,
}

fn host() -> String {
    std::fs::read_to_string("/etc/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "localhost".into())
}

/// Value references of a unit, by name.
struct Vrs<'u>(&'u Unit);

impl Vrs<'_> {
    fn of(&self, name: &str) -> Result<u32> {
        self.0.vr(name).ok_or_else(|| {
            DistError::Mii(mii::error::Error::Internal(format!(
                "the {} unit has no variable {name}",
                self.0.kind().name()
            )))
        })
    }
    fn block(&self, prefix: &str) -> Result<Vec<u32>> {
        MOTION_QUANTITIES
            .iter()
            .map(|(q, _, _)| self.of(&format!("{prefix}.{q}")))
            .collect()
    }
    fn vec3(&self, prefix: &str, names: [&str; 3]) -> Result<[u32; 3]> {
        Ok([
            self.of(&format!("{prefix}.{}", names[0]))?,
            self.of(&format!("{prefix}.{}", names[1]))?,
            self.of(&format!("{prefix}.{}", names[2]))?,
        ])
    }
}

fn sample_values(s: &ShipMotionSample) -> [f64; 19] {
    let mut v = [0.0; 19];
    v[0] = s.t;
    for (k, a) in [s.position, s.velocity, s.acceleration].iter().enumerate() {
        v[1 + 3 * k..4 + 3 * k].copy_from_slice(&a.to_array());
    }
    for (k, e) in [s.angles, s.angle_rates, s.angle_accelerations]
        .iter()
        .enumerate()
    {
        v[10 + 3 * k..13 + 3 * k].copy_from_slice(&[e.roll, e.pitch, e.yaw]);
    }
    v
}

fn sample_of(v: &[f64]) -> ShipMotionSample {
    let e = |i: usize| Euler {
        roll: v[i],
        pitch: v[i + 1],
        yaw: v[i + 2],
    };
    ShipMotionSample {
        t: v[0],
        position: InVec::new(v[1], v[2], v[3]),
        velocity: InVec::new(v[4], v[5], v[6]),
        acceleration: InVec::new(v[7], v[8], v[9]),
        angles: e(10),
        angle_rates: e(13),
        angle_accelerations: e(16),
    }
}

/// What a unit of each role does with the data.
enum Engine {
    Motion {
        ship: Vec<u32>,
        mid: Vec<u32>,
        end: Vec<u32>,
        sequence: AngleSequence,
    },
    Model {
        role: Role,
        ship: Vec<u32>,
        mid: Vec<u32>,
        end: Vec<u32>,
        link_in: [u32; 3],
        attach: [u32; 6],
        reaction: [u32; 6],
        channels: Vec<u32>,
        has_link: bool,
        /// Events of the last step, published with the outputs.
        events: Vec<Event>,
    },
    Link {
        p1: [u32; 6],
        p2: [u32; 6],
        out: [u32; 10],
        regime: u32,
        last: Option<LinkRegime>,
        pending: BTreeMap<u64, (Option<Attachment>, Option<Attachment>)>,
    },
}

struct Running {
    unit: Unit,
    engine: Engine,
    t0: f64,
    dt: f64,
}

impl Running {
    fn t(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.dt
    }

    fn set_block(&mut self, vrs: &[u32], s: &ShipMotionSample) -> Result<()> {
        for (vr, v) in vrs.iter().zip(sample_values(s)) {
            self.unit.set_real(*vr, v)?;
        }
        Ok(())
    }

    fn get_block(&mut self, vrs: &[u32]) -> Result<ShipMotionSample> {
        let mut v = [0.0; 19];
        for (x, vr) in v.iter_mut().zip(vrs) {
            *x = self.unit.get_real(*vr)?;
        }
        Ok(sample_of(&v))
    }

    fn get3(&mut self, vrs: &[u32]) -> Result<InVec> {
        Ok(InVec::new(
            self.unit.get_real(vrs[0])?,
            self.unit.get_real(vrs[1])?,
            self.unit.get_real(vrs[2])?,
        ))
    }
}

/// Runs one unit until the coordinator ends the run (module docs).
pub fn run_unit(opts: &UnitOptions) -> Result<UnitEnd> {
    let case = Case::load(&opts.case)?;
    let role = opts.role;
    let unsupported = |message: String| DistError::Unsupported {
        path: opts.case.display().to_string(),
        message,
    };
    if !case_roles(&case).contains(&role) {
        let table = match role {
            Role::Person => "[stability]",
            Role::Load => "[load]",
            Role::Link => "[link]",
            Role::Motion => "[motion]",
        };
        return Err(unsupported(format!(
            "the case has no {table}: there is no '{role}' unit to run"
        )));
    }
    let kind = mii::cosim::master::case_units(&case)
        .into_iter()
        .find(|(r, _)| r.name() == role.name())
        .map(|(_, k)| k)
        .ok_or_else(|| unsupported(format!("no unit kind for the role '{role}'")))?;
    let digest = file_digest(&opts.case)?;
    let unit = Unit::from_file(kind, &opts.case)?;
    // The motion provider resolves the time grid as `mii run` does.
    let (grid, model) = if role == Role::Motion {
        let m = mii::run::motion::prepare_motion(&case)?;
        let (t0, n) = mii::run::motion::time_grid(&case, m.source.as_ref())?;
        let span = m.source.time_span();
        (
            Some(Grid {
                start_bits: t0.to_bits(),
                steps: n as u64,
                span_bits: (span.0.to_bits(), span.1.to_bits()),
            }),
            m.description,
        )
    } else {
        (None, kind.description().to_string())
    };
    let channels: Vec<String> = kind.channels().iter().map(|s| s.to_string()).collect();

    let keys = Keys::new(&opts.session).map_err(|m| unsupported(format!("--session: {m}")))?;
    let mut bus = Bus::open(keys.clone(), &opts.net)?;
    bus.subscribe(&keys.control())?;
    match role {
        Role::Motion => bus.subscribe(&keys.tick())?,
        Role::Person | Role::Load => {
            bus.subscribe(&keys.ship())?;
            bus.subscribe(&keys.link())?;
        }
        Role::Link => {
            bus.subscribe(&keys.attach(Role::Person))?;
            bus.subscribe(&keys.attach(Role::Load))?;
        }
    }
    bus.watch_alive(&keys.coordinator_alive())?;

    // The coordinator first: then the others of the session are reachable.
    let start = Instant::now();
    let mut told = false;
    loop {
        if !bus
            .alive_now(&keys.coordinator_alive(), Duration::from_millis(500))?
            .is_empty()
        {
            break;
        }
        if start.elapsed() >= opts.wait {
            return Err(DistError::CoordinatorLost {
                session: opts.session.clone(),
            });
        }
        if !told {
            eprintln!(
                "unit '{role}': waiting for the coordinator of session '{}' (`mii dist run`)",
                opts.session
            );
            told = true;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    let zid = bus.zid();
    if let Some(other) = bus
        .alive_now(&keys.alive_role(role), Duration::from_secs(1))?
        .into_iter()
        .filter_map(|k| keys.parse_alive(&k))
        .find(|(_, z)| *z != zid)
    {
        return Err(DistError::AlreadyRunning {
            role,
            session: opts.session.clone(),
            id: other.1,
        });
    }
    let info = UnitInfo {
        role: role.name().into(),
        data_model: opts.data_model,
        mii_version: env!("CARGO_PKG_VERSION").into(),
        zid: zid.clone(),
        pid: std::process::id(),
        host: host(),
        model,
        case_digest: digest.clone(),
        channels: channels.clone(),
        grid,
    };
    bus.answer(&keys.info(role), serde_json::to_vec(&info).expect("json"))?;
    bus.declare_alive(&keys.alive(role, &zid))?;
    let status = bus.publisher(&keys.status(role))?;
    let out_pub = match role {
        Role::Motion => bus.publisher(&keys.ship())?,
        Role::Person | Role::Load => bus.publisher(&keys.output(role))?,
        Role::Link => bus.publisher(&keys.link())?,
    };
    let attach_pub = match role {
        Role::Person | Role::Load => Some(bus.publisher(&keys.attach(role))?),
        _ => None,
    };
    let mut unit = Some(unit);
    let mut running: Option<Running> = None;
    let mut run_id: Option<String> = None;
    let fail = |run_id: &Option<String>, e: &DistError| {
        if matches!(e, DistError::AlreadyRunning { .. }) {
            // Not part of the run: nothing to tell its coordinator.
            return;
        }
        let s = Status::Error {
            run_id: run_id.clone(),
            zid: zid.clone(),
            message: e.to_string(),
        };
        let _ = status.put(serde_json::to_vec(&s).expect("json"));
    };
    loop {
        let Some(msg) = bus.next(Duration::from_secs(1)) else {
            continue;
        };
        let result = (|| -> Result<Option<UnitEnd>> {
            match msg {
                Inbound::Alive { alive: false, .. } => Err(DistError::CoordinatorLost {
                    session: opts.session.clone(),
                }),
                Inbound::Alive { .. } => Ok(None),
                Inbound::Data { key, payload } if key == keys.control() => {
                    match serde_json::from_slice::<Announce>(&payload) {
                        Ok(Announce::End { reason, .. }) => Ok(Some(UnitEnd { reason })),
                        Ok(Announce::Refuse { zid: z, holder }) if z == zid => {
                            Err(DistError::AlreadyRunning {
                                role,
                                session: opts.session.clone(),
                                id: holder,
                            })
                        }
                        Ok(Announce::Refuse { .. }) => Ok(None),
                        Ok(Announce::Prepare {
                            run_id: id,
                            data_model,
                            case_digest,
                            start_bits,
                            units,
                            ..
                        }) => {
                            if let Some(holder) = units.get(role.name()).filter(|h| **h != zid) {
                                return Err(DistError::AlreadyRunning {
                                    role,
                                    session: opts.session.clone(),
                                    id: holder.clone(),
                                });
                            }
                            run_id = Some(id.clone());
                            if data_model != opts.data_model {
                                return Err(DistError::Unit {
                                    role,
                                    message: format!(
                                        "this unit speaks data model {}, the coordinator data model {data_model}: run the same mii version on every machine",
                                        opts.data_model
                                    ),
                                });
                            }
                            if case_digest != digest {
                                return Err(DistError::Unit {
                                    role,
                                    message: format!(
                                        "this unit loaded {} (SHA-256 {digest}), the coordinator a different case file (SHA-256 {case_digest})",
                                        opts.case.display()
                                    ),
                                });
                            }
                            let Some(u) = unit.take() else {
                                return Err(DistError::Unit {
                                    role,
                                    message: "a second run was prepared; a unit takes part in one run: start it again".into(),
                                });
                            };
                            let t0 = f64::from_bits(start_bits);
                            running = Some(start_running(u, role, &case, t0)?);
                            let ready = Status::Ready {
                                run_id: id,
                                zid: zid.clone(),
                            };
                            status.put(serde_json::to_vec(&ready).expect("json"))?;
                            Ok(None)
                        }
                        Err(_) => Ok(None),
                    }
                }
                Inbound::Data { key, payload } => {
                    let Some(r) = running.as_mut() else {
                        return Ok(None);
                    };
                    on_data(r, &keys, &key, &payload, &out_pub, attach_pub.as_ref())?;
                    Ok(None)
                }
            }
        })();
        match result {
            Ok(Some(end)) => {
                bus.close();
                return Ok(end);
            }
            Ok(None) => {}
            Err(e) => {
                fail(&run_id, &e);
                std::thread::sleep(Duration::from_millis(100));
                bus.close();
                return Err(e);
            }
        }
    }
}

fn start_running(mut unit: Unit, role: Role, case: &Case, t0: f64) -> Result<Running> {
    unit.initialize(t0)?;
    let dt = case.run.dt;
    let engine = {
        let v = Vrs(&unit);
        const XYZ: [&str; 3] = ["x", "y", "z"];
        match role {
            Role::Motion => Engine::Motion {
                ship: v.block("ship")?,
                mid: v.block("ship_mid")?,
                end: v.block("ship_end")?,
                sequence: case_sequence(case),
            },
            Role::Person | Role::Load => {
                let a = v.vec3("attach", XYZ)?;
                let av = v.vec3("attach", ["vx", "vy", "vz"])?;
                let f = v.vec3("reaction", ["fx", "fy", "fz"])?;
                let m = v.vec3("reaction", ["mx", "my", "mz"])?;
                Engine::Model {
                    role,
                    ship: v.block("ship")?,
                    mid: v.block("ship_mid")?,
                    end: v.block("ship_end")?,
                    link_in: v.vec3("link", ["fx", "fy", "fz"])?,
                    attach: [a[0], a[1], a[2], av[0], av[1], av[2]],
                    reaction: [f[0], f[1], f[2], m[0], m[1], m[2]],
                    channels: unit
                        .kind()
                        .channels()
                        .iter()
                        .map(|c| v.of(c))
                        .collect::<Result<_>>()?,
                    has_link: case.link.is_some(),
                    events: vec![],
                }
            }
            Role::Link => {
                let p = |n: &str| -> Result<[u32; 6]> {
                    let a = v.vec3(&format!("p{n}"), XYZ)?;
                    let b = v.vec3(&format!("v{n}"), XYZ)?;
                    Ok([a[0], a[1], a[2], b[0], b[1], b[2]])
                };
                let f1 = v.vec3("f1", XYZ)?;
                let f2 = v.vec3("f2", XYZ)?;
                Engine::Link {
                    p1: p("1")?,
                    p2: p("2")?,
                    out: [
                        v.of("tension")?,
                        f1[0],
                        f1[1],
                        f1[2],
                        f2[0],
                        f2[1],
                        f2[2],
                        v.of("length")?,
                        v.of("extension")?,
                        v.of("extension_rate")?,
                    ],
                    regime: v.of("regime")?,
                    last: None,
                    pending: BTreeMap::new(),
                }
            }
        }
    };
    Ok(Running {
        unit,
        engine,
        t0,
        dt,
    })
}

/// The angle sequence of the case's motion (what the provider's samples are in).
fn case_sequence(case: &Case) -> AngleSequence {
    match &case.motion {
        mii::case::MotionSpec::File { sequence, .. } => *sequence,
        _ => AngleSequence::Xyz,
    }
}

fn on_data(
    r: &mut Running,
    keys: &Keys,
    key: &str,
    payload: &[u8],
    out: &crate::net::Publisher,
    attach_pub: Option<&crate::net::Publisher>,
) -> Result<()> {
    let dt = r.dt;
    match &r.engine {
        Engine::Motion { .. } if key == keys.tick() => {
            let k = decode_tick(payload).map_err(wire(key))?;
            let Engine::Motion {
                ship,
                mid,
                end,
                sequence,
            } = &r.engine
            else {
                unreachable!("matched");
            };
            let (ship, mid, end, sequence) = (ship.clone(), mid.clone(), end.clone(), *sequence);
            let samples = if k == 0 {
                vec![r.get_block(&ship)?]
            } else {
                let s = vec![r.get_block(&mid)?, r.get_block(&end)?];
                r.unit.do_step(r.t(k - 1), dt)?;
                s
            };
            out.put(
                ShipMsg {
                    step: k,
                    sequence,
                    samples,
                }
                .encode(),
            )?;
        }
        Engine::Model { .. } if key == keys.ship() => {
            let m = ShipMsg::decode(payload).map_err(wire(key))?;
            let k = m.step;
            let Engine::Model {
                ship,
                mid,
                end,
                attach,
                has_link,
                ..
            } = &r.engine
            else {
                unreachable!("matched");
            };
            let (ship, mid, end, attach, has_link) =
                (ship.clone(), mid.clone(), end.clone(), *attach, *has_link);
            let mut events = vec![];
            if k == 0 {
                let s = m.samples.first().ok_or_else(|| {
                    wire(key)(crate::wire::WireError::Malformed {
                        what: "ship",
                        detail: "step 0 without its sample".into(),
                    })
                })?;
                r.set_block(&ship, s)?;
            } else {
                let [s_mid, s_end] = m.samples.as_slice() else {
                    return Err(wire(key)(crate::wire::WireError::Malformed {
                        what: "ship",
                        detail: format!("step {k} needs 2 samples, found {}", m.samples.len()),
                    }));
                };
                r.set_block(&mid, s_mid)?;
                r.set_block(&end, s_end)?;
                let outcome = r.unit.do_step(r.t(k - 1), dt)?;
                // At the end of the step: stamped with the grid time t_k, as
                // the monolithic run stamps it (the unit's own clock adds
                // the steps up, which can differ in the last bits).
                if let StopReason::Event(mut e) | StopReason::Fell(mut e) = outcome.reason {
                    e.t = r.t(k);
                    events.push(e);
                }
                // The start of the next step, and the deck of t_k.
                r.set_block(&ship, s_end)?;
            }
            let p = r.get3(&attach[..3])?;
            let v = r.get3(&attach[3..])?;
            if let Engine::Model { events: ev, .. } = &mut r.engine {
                *ev = events;
            }
            if let Some(a) = attach_pub {
                a.put(
                    AttachMsg {
                        step: k,
                        attachment: Attachment {
                            position: p,
                            velocity: v,
                        },
                    }
                    .encode(),
                )?;
            }
            if !has_link {
                publish_output(r, k, out)?;
            }
        }
        Engine::Model { role, link_in, .. } if key == keys.link() => {
            let m = LinkMsg::decode(payload).map_err(wire(key))?;
            let f = if *role == Role::Person {
                m.on_person
            } else {
                m.on_load
            };
            let link_in = *link_in;
            for (vr, x) in link_in.iter().zip(f.to_array()) {
                r.unit.set_real(*vr, x)?;
            }
            publish_output(r, m.step, out)?;
        }
        Engine::Link { .. }
            if key == keys.attach(Role::Person) || key == keys.attach(Role::Load) =>
        {
            let m = AttachMsg::decode(payload).map_err(wire(key))?;
            let first = key == keys.attach(Role::Person);
            let k = m.step;
            let ready = {
                let Engine::Link { pending, .. } = &mut r.engine else {
                    unreachable!("matched");
                };
                let slot = pending.entry(k).or_default();
                if first {
                    slot.0 = Some(m.attachment);
                } else {
                    slot.1 = Some(m.attachment);
                }
                match *slot {
                    (Some(a1), Some(a2)) => {
                        pending.remove(&k);
                        Some((a1, a2))
                    }
                    _ => None,
                }
            };
            if let Some((a1, a2)) = ready {
                publish_link(r, k, &a1, &a2, out)?;
            }
        }
        _ => {}
    }
    Ok(())
}

fn publish_output(r: &mut Running, k: u64, out: &crate::net::Publisher) -> Result<()> {
    let Engine::Model {
        reaction,
        channels,
        events,
        ..
    } = &r.engine
    else {
        return Ok(());
    };
    let (reaction, channels, events) = (*reaction, channels.clone(), events.clone());
    let mut a = [0.0; 6];
    for (x, vr) in a.iter_mut().zip(reaction) {
        *x = r.unit.get_real(vr)?;
    }
    let ch = channels
        .iter()
        .map(|vr| r.unit.get_real(*vr))
        .collect::<mii::error::Result<Vec<_>>>()?;
    out.put(
        OutputMsg {
            step: k,
            reaction: Reaction::from_array(a),
            channels: ch,
            events,
        }
        .encode(),
    )?;
    Ok(())
}

fn publish_link(
    r: &mut Running,
    k: u64,
    a1: &Attachment,
    a2: &Attachment,
    out: &crate::net::Publisher,
) -> Result<()> {
    let (p1, p2, o, regime_vr) = match &r.engine {
        Engine::Link {
            p1,
            p2,
            out,
            regime,
            ..
        } => (*p1, *p2, *out, *regime),
        _ => return Ok(()),
    };
    if k > 0 {
        r.unit.do_step(r.t(k - 1), r.dt)?;
    }
    for (vrs, a) in [(p1, a1), (p2, a2)] {
        let v = [a.position.to_array(), a.velocity.to_array()].concat();
        for (vr, x) in vrs.iter().zip(v) {
            r.unit.set_real(*vr, x)?;
        }
    }
    let mut x = [0.0; 10];
    for (xi, vr) in x.iter_mut().zip(o) {
        *xi = r.unit.get_real(vr)?;
    }
    let code = r.unit.get_real(regime_vr)?;
    let regime = regime_of(code.round() as u8)
        .filter(|_| (0.0..=2.0).contains(&code))
        .ok_or_else(|| DistError::Unit {
            role: Role::Link,
            message: format!("regime output {code}: expected 0, 1 or 2"),
        })?;
    let t = r.t(k);
    let mut events = vec![];
    if let Engine::Link { last, .. } = &mut r.engine {
        if k > 0 && *last != Some(regime) {
            events.push(Event {
                t,
                source: "link",
                kind: match regime {
                    LinkRegime::Released => EventKind::LinkReleased,
                    LinkRegime::Engaged => EventKind::LinkEngaged,
                    LinkRegime::Limited => EventKind::LinkLimited,
                },
            });
        }
        *last = Some(regime);
    }
    out.put(
        LinkMsg {
            step: k,
            tension: x[0],
            on_person: InVec::new(x[1], x[2], x[3]),
            on_load: InVec::new(x[4], x[5], x[6]),
            length: x[7],
            extension: x[8],
            extension_rate: x[9],
            regime,
            events,
        }
        .encode(),
    )?;
    Ok(())
}

/// The data-model version of this build (for `--data-model`'s default).
pub const fn data_model() -> u16 {
    DATA_MODEL_VERSION
}
