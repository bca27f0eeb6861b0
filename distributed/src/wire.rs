//! Payload layouts of the data model (docs/distributed.md, "Data model").
//!
//! # Binary messages (the per-step data)
//!
//! Little-endian throughout. Every binary message starts with a 16-byte
//! header:
//!
//! | bytes | field |
//! |---|---|
//! | 0..2 | `"MI"` |
//! | 2..4 | data-model version, `u16` ([`DATA_MODEL_VERSION`]) |
//! | 4 | message kind, `u8` ([`Kind`]) |
//! | 5..8 | zero |
//! | 8..16 | step index `k`, `u64`: the grid time `t_k = start + k dt` |
//!
//! followed by the body of its kind, made of IEEE-754 `f64` values (bit
//! exact: a value read is the value written, which is what makes the
//! distributed run reproduce the monolithic one) and a few `u8`/`u16` counts
//! and codes. Frames and units: IN is the inertial frame (Z up), MO the
//! station's motion frame at its point A (docs/conventions.md); SI units
//! (m, s, rad, N, N m).
//!
//! # Events
//!
//! A count (`u16`), then per event `t` (`f64`, s), the source name (`u8`
//! length + UTF-8) and the kind (`u8`): 0 limit stop (coordinate name,
//! side `u8` 0 lower / 1 upper, entering `u8`), 1 fell at a limit (dof
//! `u8`, side `u8`), 2 fell by inclination (angle `f64`, rad), 3 recovered,
//! 4 link released, 5 link engaged, 6 link limited.
//!
//! # JSON messages (announcements, commands, status)
//!
//! [`UnitInfo`], [`Announce`], [`Command`] and [`Status`] are JSON objects
//! (serde); they carry no value the results depend on bit for bit.

use crate::keys::{DATA_MODEL_VERSION, Role};
use criteria::indices::Reaction;
use mii::models::link::LinkRegime;
use mii::models::stepper::{Attachment, Event, EventKind, FallReason, StopSide};
use serde::{Deserialize, Serialize};
use shipmotion::frames::{InVec, MoVec};
use shipmotion::kinematics::{AngleSequence, Euler, ShipMotionSample};
use std::collections::HashSet;
use std::sync::Mutex;

/// The kind of a binary message.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Kind {
    /// The coordinator releases step `k` (no body).
    Tick = 1,
    /// The motion of G for step `k`.
    Ship = 2,
    /// A model's attachment point at `t_k`.
    Attach = 3,
    /// The link force at `t_k`.
    Link = 4,
    /// A model's outputs at `t_k`.
    Output = 5,
}

impl Kind {
    fn from_u8(b: u8) -> Option<Self> {
        Some(match b {
            1 => Kind::Tick,
            2 => Kind::Ship,
            3 => Kind::Attach,
            4 => Kind::Link,
            5 => Kind::Output,
            _ => return None,
        })
    }
}

/// Why a payload could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WireError {
    /// Not a message of this data model at all.
    #[error("not a mii message (no \"MI\" header)")]
    NotOurs,
    /// A message of another version of the data model.
    #[error(
        "a message of data model {found}; this build speaks data model {DATA_MODEL_VERSION}: run the same mii version on every machine"
    )]
    Version {
        /// The version found.
        found: u16,
    },
    /// The body is shorter or longer than its layout, or a code is unknown.
    #[error("malformed {what} message: {detail}")]
    Malformed {
        /// The message.
        what: &'static str,
        /// What is wrong.
        detail: String,
    },
}

/// The header of a binary message.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Header {
    /// The data-model version it was written with.
    pub version: u16,
    /// Its kind.
    pub kind: Kind,
    /// The step index.
    pub step: u64,
}

/// Reads the header of `bytes` (any version: the caller decides what a
/// foreign version means).
pub fn header(bytes: &[u8]) -> Result<Header, WireError> {
    if bytes.len() < 16 || &bytes[..2] != b"MI" {
        return Err(WireError::NotOurs);
    }
    let version = u16::from_le_bytes([bytes[2], bytes[3]]);
    if version != DATA_MODEL_VERSION {
        return Err(WireError::Version { found: version });
    }
    let kind = Kind::from_u8(bytes[4]).ok_or_else(|| WireError::Malformed {
        what: "binary",
        detail: format!("unknown kind {}", bytes[4]),
    })?;
    let step = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes"));
    Ok(Header {
        version,
        kind,
        step,
    })
}

/// A writer of one binary message.
struct Out(Vec<u8>);

impl Out {
    fn new(kind: Kind, step: u64, version: u16) -> Self {
        let mut v = Vec::with_capacity(256);
        v.extend_from_slice(b"MI");
        v.extend_from_slice(&version.to_le_bytes());
        v.push(kind as u8);
        v.extend_from_slice(&[0, 0, 0]);
        v.extend_from_slice(&step.to_le_bytes());
        Self(v)
    }
    fn f(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn fs(&mut self, xs: &[f64]) {
        for &x in xs {
            self.f(x);
        }
    }
    fn u8(&mut self, b: u8) {
        self.0.push(b);
    }
    fn u16(&mut self, n: u16) {
        self.0.extend_from_slice(&n.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        let b = &s.as_bytes()[..s.len().min(255)];
        self.u8(b.len() as u8);
        self.0.extend_from_slice(b);
    }
}

/// A reader of one binary message's body.
struct In<'a> {
    b: &'a [u8],
    what: &'static str,
}

impl<'a> In<'a> {
    fn body(bytes: &'a [u8], kind: Kind, what: &'static str) -> Result<(u64, Self), WireError> {
        let h = header(bytes)?;
        if h.kind != kind {
            return Err(WireError::Malformed {
                what,
                detail: format!("expected kind {:?}, found {:?}", kind, h.kind),
            });
        }
        Ok((
            h.step,
            Self {
                b: &bytes[16..],
                what,
            },
        ))
    }
    fn short(&self) -> WireError {
        WireError::Malformed {
            what: self.what,
            detail: "body too short".into(),
        }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], WireError> {
        if self.b.len() < n {
            return Err(self.short());
        }
        let (a, rest) = self.b.split_at(n);
        self.b = rest;
        Ok(a)
    }
    fn f(&mut self) -> Result<f64, WireError> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
    fn v3(&mut self) -> Result<[f64; 3], WireError> {
        Ok([self.f()?, self.f()?, self.f()?])
    }
    fn u8(&mut self) -> Result<u8, WireError> {
        Ok(self.take(1)?[0])
    }
    fn u16(&mut self) -> Result<u16, WireError> {
        Ok(u16::from_le_bytes(self.take(2)?.try_into().expect("2")))
    }
    fn str(&mut self) -> Result<&'a str, WireError> {
        let n = self.u8()? as usize;
        std::str::from_utf8(self.take(n)?).map_err(|_| WireError::Malformed {
            what: self.what,
            detail: "a name is not UTF-8".into(),
        })
    }
    fn bad(&self, detail: impl Into<String>) -> WireError {
        WireError::Malformed {
            what: self.what,
            detail: detail.into(),
        }
    }
    fn end(self) -> Result<(), WireError> {
        if self.b.is_empty() {
            Ok(())
        } else {
            Err(self.bad(format!("{} bytes past the end of its layout", self.b.len())))
        }
    }
}

/// The step clock: the coordinator releases step `k` (`k = 0`: the initial
/// exchange at `t_0`; `k >= 1`: advance from `t_{k-1}` to `t_k`).
pub fn encode_tick(step: u64) -> Vec<u8> {
    Out::new(Kind::Tick, step, DATA_MODEL_VERSION).0
}

/// The step of a tick.
pub fn decode_tick(bytes: &[u8]) -> Result<u64, WireError> {
    let (k, r) = In::body(bytes, Kind::Tick, "tick")?;
    r.end()?;
    Ok(k)
}

/// The motion of G for step `k`, from the motion provider.
///
/// Body: the angle sequence (`u8`: 0 = XYZ, 1 = ZYX), the number of
/// samples (`u8`: 1 for `k = 0`, the sample at `t_0`; 2 for `k >= 1`, the
/// samples at `t_{k-1} + dt/2` and `t_k`, which with the previous step's end
/// are the three RK4 stage times), then per sample 19 `f64`: `t` (s), the
/// position, velocity and acceleration of G (IN; m, m/s, m/s²), the Euler
/// angles roll, pitch, yaw (rad), their rates (rad/s) and their second
/// derivatives (rad/s²).
#[derive(Clone, Debug, PartialEq)]
pub struct ShipMsg {
    /// The step.
    pub step: u64,
    /// The sequence of the angles.
    pub sequence: AngleSequence,
    /// One or two samples (see the type's docs).
    pub samples: Vec<ShipMotionSample>,
}

impl ShipMsg {
    /// The payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut o = Out::new(Kind::Ship, self.step, DATA_MODEL_VERSION);
        o.u8(match self.sequence {
            AngleSequence::Xyz => 0,
            AngleSequence::Zyx => 1,
        });
        o.u8(self.samples.len() as u8);
        for s in &self.samples {
            o.f(s.t);
            o.fs(&s.position.to_array());
            o.fs(&s.velocity.to_array());
            o.fs(&s.acceleration.to_array());
            for e in [&s.angles, &s.angle_rates, &s.angle_accelerations] {
                o.fs(&[e.roll, e.pitch, e.yaw]);
            }
        }
        o.0
    }

    /// Reads a payload.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        let (step, mut r) = In::body(bytes, Kind::Ship, "ship")?;
        let sequence = match r.u8()? {
            0 => AngleSequence::Xyz,
            1 => AngleSequence::Zyx,
            c => return Err(r.bad(format!("unknown angle sequence {c}"))),
        };
        let n = r.u8()? as usize;
        let mut samples = Vec::with_capacity(n);
        for _ in 0..n {
            let t = r.f()?;
            let v = |a: [f64; 3]| InVec::new(a[0], a[1], a[2]);
            let e = |a: [f64; 3]| Euler {
                roll: a[0],
                pitch: a[1],
                yaw: a[2],
            };
            samples.push(ShipMotionSample {
                t,
                position: v(r.v3()?),
                velocity: v(r.v3()?),
                acceleration: v(r.v3()?),
                angles: e(r.v3()?),
                angle_rates: e(r.v3()?),
                angle_accelerations: e(r.v3()?),
            });
        }
        r.end()?;
        Ok(Self {
            step,
            sequence,
            samples,
        })
    }
}

/// A model's link attachment point at `t_k`. Body: position (IN, m) and
/// velocity (IN, m/s), 6 `f64`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AttachMsg {
    /// The step.
    pub step: u64,
    /// The point.
    pub attachment: Attachment,
}

impl AttachMsg {
    /// The payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut o = Out::new(Kind::Attach, self.step, DATA_MODEL_VERSION);
        o.fs(&self.attachment.position.to_array());
        o.fs(&self.attachment.velocity.to_array());
        o.0
    }

    /// Reads a payload.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        let (step, mut r) = In::body(bytes, Kind::Attach, "attach")?;
        let p = r.v3()?;
        let v = r.v3()?;
        r.end()?;
        Ok(Self {
            step,
            attachment: Attachment {
                position: InVec::new(p[0], p[1], p[2]),
                velocity: InVec::new(v[0], v[1], v[2]),
            },
        })
    }
}

/// The link force at `t_k` and the link's events of the step. Body:
/// tension (N, positive pulling), the force of the link on the person and
/// on the load (IN, N; each 3 `f64`), length (m), extension (m) and
/// extension rate (m/s): 10 `f64`; the regime (`u8`: 0 released, 1
/// engaged, 2 limited); the events (module docs, "Events").
#[derive(Clone, Debug, PartialEq)]
pub struct LinkMsg {
    /// The step.
    pub step: u64,
    /// Tension, N.
    pub tension: f64,
    /// Force on the person, IN, N.
    pub on_person: InVec,
    /// Force on the load, IN, N.
    pub on_load: InVec,
    /// Distance between the attachment points, m.
    pub length: f64,
    /// Extension, m.
    pub extension: f64,
    /// Extension rate, m/s.
    pub extension_rate: f64,
    /// Regime.
    pub regime: LinkRegime,
    /// Regime changes at `t_k`.
    pub events: Vec<Event>,
}

impl LinkMsg {
    /// The payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut o = Out::new(Kind::Link, self.step, DATA_MODEL_VERSION);
        o.f(self.tension);
        o.fs(&self.on_person.to_array());
        o.fs(&self.on_load.to_array());
        o.fs(&[self.length, self.extension, self.extension_rate]);
        o.u8(regime_code(self.regime));
        encode_events(&mut o, &self.events);
        o.0
    }

    /// Reads a payload.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        let (step, mut r) = In::body(bytes, Kind::Link, "link")?;
        let tension = r.f()?;
        let p = r.v3()?;
        let l = r.v3()?;
        let (length, extension, extension_rate) = (r.f()?, r.f()?, r.f()?);
        let code = r.u8()?;
        let regime = regime_of(code).ok_or_else(|| r.bad(format!("unknown link regime {code}")))?;
        let events = decode_events(&mut r)?;
        r.end()?;
        Ok(Self {
            step,
            tension,
            on_person: InVec::new(p[0], p[1], p[2]),
            on_load: InVec::new(l[0], l[1], l[2]),
            length,
            extension,
            extension_rate,
            regime,
            events,
        })
    }
}

/// The wire code of a link regime (also the `regime` output of the link unit).
pub fn regime_code(r: LinkRegime) -> u8 {
    match r {
        LinkRegime::Released => 0,
        LinkRegime::Engaged => 1,
        LinkRegime::Limited => 2,
    }
}

/// The link regime of a wire code.
pub fn regime_of(code: u8) -> Option<LinkRegime> {
    Some(match code {
        0 => LinkRegime::Released,
        1 => LinkRegime::Engaged,
        2 => LinkRegime::Limited,
        _ => return None,
    })
}

/// A model's outputs at `t_k`. Body: the reaction of the deck on the model
/// at its station's point A (force N then moment N m about A, MO), 6 `f64`;
/// the number of channels (`u16`) and their values (in the order and units
/// of the unit's [`UnitInfo::channels`]); the events the model's checks
/// raised at `t_k` (module docs, "Events").
#[derive(Clone, Debug, PartialEq)]
pub struct OutputMsg {
    /// The step.
    pub step: u64,
    /// The reaction.
    pub reaction: Reaction,
    /// Channel values.
    pub channels: Vec<f64>,
    /// Events at `t_k`.
    pub events: Vec<Event>,
}

impl OutputMsg {
    /// The payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut o = Out::new(Kind::Output, self.step, DATA_MODEL_VERSION);
        o.fs(&self.reaction.to_array());
        o.u16(self.channels.len() as u16);
        o.fs(&self.channels);
        encode_events(&mut o, &self.events);
        o.0
    }

    /// Reads a payload.
    pub fn decode(bytes: &[u8]) -> Result<Self, WireError> {
        let (step, mut r) = In::body(bytes, Kind::Output, "output")?;
        let mut a = [0.0; 6];
        for x in &mut a {
            *x = r.f()?;
        }
        let n = r.u16()? as usize;
        let channels = (0..n).map(|_| r.f()).collect::<Result<Vec<_>, _>>()?;
        let events = decode_events(&mut r)?;
        r.end()?;
        Ok(Self {
            step,
            reaction: Reaction::from_array(a),
            channels,
            events,
        })
    }
}

/// Interns a name read from the wire (a source or coordinate name), so an
/// [`Event`] can be rebuilt with its `&'static str` fields. Only a handful of
/// distinct names exist (`person`, `load`, `link`, `qi`, `cart_x`, ...): the
/// set stays tiny whatever the run's length.
fn intern(s: &str) -> &'static str {
    const KNOWN: [&str; 3] = ["person", "load", "link"];
    if let Some(k) = KNOWN.iter().find(|k| **k == s) {
        return k;
    }
    static NAMES: Mutex<Option<HashSet<&'static str>>> = Mutex::new(None);
    let mut g = NAMES.lock().unwrap_or_else(|p| p.into_inner());
    let set = g.get_or_insert_with(HashSet::new);
    if let Some(k) = set.get(s) {
        return k;
    }
    let k: &'static str = Box::leak(s.to_string().into_boxed_str());
    set.insert(k);
    k
}

fn side_code(s: StopSide) -> u8 {
    match s {
        StopSide::Lower => 0,
        StopSide::Upper => 1,
    }
}

/// Events: a count (`u16`) then per event `t` (`f64`, s), the source name
/// (`u8` length + UTF-8) and the kind (`u8`): 0 stop (coordinate name, side
/// `u8` 0 lower / 1 upper, entering `u8`), 1 fell at a limit (dof `u8`, side
/// `u8`), 2 fell by inclination (angle `f64`, rad), 3 recovered, 4 link
/// released, 5 link engaged, 6 link limited.
fn encode_events(o: &mut Out, events: &[Event]) {
    o.u16(events.len() as u16);
    for e in events {
        o.f(e.t);
        o.str(e.source);
        match e.kind {
            EventKind::Stop {
                coordinate,
                side,
                entering,
            } => {
                o.u8(0);
                o.str(coordinate);
                o.u8(side_code(side));
                o.u8(u8::from(entering));
            }
            EventKind::Fell(FallReason::LimitSaturated { dof, side }) => {
                o.u8(1);
                o.u8(dof as u8);
                o.u8(side_code(side));
            }
            EventKind::Fell(FallReason::Inclination { angle }) => {
                o.u8(2);
                o.f(angle);
            }
            EventKind::Recovered => o.u8(3),
            EventKind::LinkReleased => o.u8(4),
            EventKind::LinkEngaged => o.u8(5),
            EventKind::LinkLimited => o.u8(6),
        }
    }
}

fn decode_events(r: &mut In<'_>) -> Result<Vec<Event>, WireError> {
    let n = r.u16()? as usize;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let t = r.f()?;
        let source = intern(r.str()?);
        let side = |c: u8, r: &In<'_>| match c {
            0 => Ok(StopSide::Lower),
            1 => Ok(StopSide::Upper),
            c => Err(r.bad(format!("unknown stop side {c}"))),
        };
        let kind = match r.u8()? {
            0 => {
                let coordinate = intern(r.str()?);
                let s = r.u8()?;
                let side = side(s, r)?;
                let entering = r.u8()? != 0;
                EventKind::Stop {
                    coordinate,
                    side,
                    entering,
                }
            }
            1 => {
                let dof = r.u8()? as usize;
                let s = r.u8()?;
                EventKind::Fell(FallReason::LimitSaturated {
                    dof,
                    side: side(s, r)?,
                })
            }
            2 => EventKind::Fell(FallReason::Inclination { angle: r.f()? }),
            3 => EventKind::Recovered,
            4 => EventKind::LinkReleased,
            5 => EventKind::LinkEngaged,
            6 => EventKind::LinkLimited,
            c => return Err(r.bad(format!("unknown event kind {c}"))),
        };
        out.push(Event { t, source, kind });
    }
    Ok(out)
}

/// A unit's description, answered by its queryable ([`crate::keys::Keys::info`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnitInfo {
    /// The unit's role.
    pub role: String,
    /// The data-model version it speaks.
    pub data_model: u16,
    /// The mii version it was built from.
    pub mii_version: String,
    /// Its Zenoh id.
    pub zid: String,
    /// Its process id and host name, for messages.
    pub pid: u32,
    /// The host it runs on.
    pub host: String,
    /// What it runs (`"pendulum"`, `"slung load"`, `"motion file ..."`).
    pub model: String,
    /// SHA-256 (hex) of the case file it loaded.
    pub case_digest: String,
    /// Its output channel names (person and load units).
    pub channels: Vec<String>,
    /// The time grid (the motion provider's: it knows the motion's span).
    pub grid: Option<Grid>,
}

/// The time grid of a run, as the motion provider resolves it from the case
/// and the motion's span (`mii run`'s rule). Times travel as `f64` bits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// `t_0`, as `f64::to_bits`.
    pub start_bits: u64,
    /// Number of steps `n` (rows `0..=n`).
    pub steps: u64,
    /// The motion's span `(lo, hi)`, as bits.
    pub span_bits: (u64, u64),
}

/// The coordinator's announcement of a run (on [`crate::keys::Keys::control`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "cmd", rename_all = "snake_case")]
pub enum Announce {
    /// A run is about to start: units check it against their own case.
    Prepare {
        /// A fresh id for this run.
        run_id: String,
        /// The data model of the coordinator.
        data_model: u16,
        /// SHA-256 (hex) of the coordinator's case file.
        case_digest: String,
        /// The roles taking part.
        roles: Vec<String>,
        /// `t_0`, as `f64::to_bits`.
        start_bits: u64,
        /// Number of steps.
        steps: u64,
        /// The Zenoh id of the unit taking each role: a unit of a role
        /// whose id is not this one is not part of the run and exits.
        units: std::collections::BTreeMap<String, String>,
    },
    /// A unit is refused (a second claimant of a role that is taken).
    Refuse {
        /// Its Zenoh id.
        zid: String,
        /// The Zenoh id of the unit that has the role.
        holder: String,
    },
    /// The run has ended (units exit).
    End {
        /// The run.
        run_id: String,
        /// Why.
        reason: String,
    },
}

/// A request to the coordinator (from `mii dist ctl` or the viewer).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Command {
    /// Start a run that waits for it (`mii dist run --wait-start`).
    Start,
    /// Stop releasing steps; the units keep their state.
    Pause,
    /// Release steps again from where the run paused.
    Resume,
    /// End the run now; what was written is kept (a partial run).
    Stop,
}

/// A unit's state, on [`crate::keys::Keys::status`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum Status {
    /// Ready for a run (answered to a prepare).
    Ready {
        /// The run.
        run_id: String,
        /// The unit's Zenoh id.
        zid: String,
    },
    /// The unit refuses the run or failed in it; the coordinator stops.
    Error {
        /// The run, when known.
        run_id: Option<String>,
        /// The unit's Zenoh id.
        zid: String,
        /// What went wrong, for the user.
        message: String,
    },
}

/// The role of a status or info key.
pub fn role_of(s: &str) -> Option<Role> {
    Role::from_name(s)
}

/// The MO vector of three values.
pub fn mo(a: [f64; 3]) -> MoVec {
    MoVec::new(a[0], a[1], a[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use shipmotion::kinematics::Euler;

    fn sample(t: f64) -> ShipMotionSample {
        ShipMotionSample {
            t,
            position: InVec::new(1.0, -2.0, 0.1 + t),
            velocity: InVec::new(0.3, 1e-300, -0.0),
            acceleration: InVec::new(f64::MIN_POSITIVE, 2.5, -9.0),
            angles: Euler {
                roll: 0.1,
                pitch: -0.2,
                yaw: std::f64::consts::PI,
            },
            angle_rates: Euler {
                roll: 1.0 / 3.0,
                pitch: 0.0,
                yaw: -1.0 / 7.0,
            },
            angle_accelerations: Euler {
                roll: 1e-17,
                pitch: 2.0,
                yaw: 3.0,
            },
        }
    }

    #[test]
    fn ship_messages_are_bit_exact() {
        let m = ShipMsg {
            step: 12,
            sequence: AngleSequence::Zyx,
            samples: vec![sample(0.005), sample(0.01)],
        };
        let bytes = m.encode();
        assert_eq!(bytes.len(), 16 + 2 + 2 * 19 * 8);
        let back = ShipMsg::decode(&bytes).unwrap();
        assert_eq!(back, m);
        // Bit for bit (PartialEq would equate -0.0 and 0.0).
        assert_eq!(back.samples[0].velocity.z().to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn outputs_with_events_round_trip() {
        let m = OutputMsg {
            step: 3,
            reaction: Reaction::from_array([1.0, 2.0, 700.5, -0.25, 1e-9, 0.0]),
            channels: vec![0.1, -0.2, 0.3],
            events: vec![
                Event {
                    t: 0.03,
                    source: "person",
                    kind: EventKind::Fell(FallReason::Inclination { angle: 0.7 }),
                },
                Event {
                    t: 0.03,
                    source: "load",
                    kind: EventKind::Stop {
                        coordinate: "cart_x",
                        side: StopSide::Upper,
                        entering: true,
                    },
                },
                Event {
                    t: 0.03,
                    source: "person",
                    kind: EventKind::Fell(FallReason::LimitSaturated {
                        dof: 1,
                        side: StopSide::Lower,
                    }),
                },
                Event {
                    t: 0.03,
                    source: "person",
                    kind: EventKind::Recovered,
                },
            ],
        };
        assert_eq!(OutputMsg::decode(&m.encode()).unwrap(), m);
    }

    #[test]
    fn link_and_attach_round_trip() {
        let l = LinkMsg {
            step: 99,
            tension: 12.5,
            on_person: InVec::new(7.5, 0.0, -10.0),
            on_load: InVec::new(-7.5, -0.0, 10.0),
            length: 1.25,
            extension: 0.01,
            extension_rate: -0.3,
            regime: LinkRegime::Limited,
            events: vec![Event {
                t: 0.99,
                source: "link",
                kind: EventKind::LinkLimited,
            }],
        };
        assert_eq!(LinkMsg::decode(&l.encode()).unwrap(), l);
        let a = AttachMsg {
            step: 0,
            attachment: Attachment {
                position: InVec::new(1.0, 2.0, 3.0),
                velocity: InVec::new(-1.0, 0.5, 0.25),
            },
        };
        assert_eq!(AttachMsg::decode(&a.encode()).unwrap(), a);
        assert_eq!(decode_tick(&encode_tick(7)).unwrap(), 7);
    }

    #[test]
    fn foreign_versions_and_garbage_are_named() {
        let mut bytes = encode_tick(1);
        bytes[2..4].copy_from_slice(&2u16.to_le_bytes());
        let e = decode_tick(&bytes).unwrap_err();
        assert_eq!(e, WireError::Version { found: 2 });
        assert!(e.to_string().contains("data model 2"), "{e}");
        assert_eq!(decode_tick(b"hello"), Err(WireError::NotOurs));
        // A ship body cut short, and one with a byte too many.
        let ship = ShipMsg {
            step: 0,
            sequence: AngleSequence::Xyz,
            samples: vec![sample(0.0)],
        }
        .encode();
        assert!(matches!(
            ShipMsg::decode(&ship[..ship.len() - 1]),
            Err(WireError::Malformed { .. })
        ));
        let mut long = ship.clone();
        long.push(0);
        assert!(matches!(
            ShipMsg::decode(&long),
            Err(WireError::Malformed { .. })
        ));
        // The right header, the wrong kind.
        assert!(matches!(
            AttachMsg::decode(&ship),
            Err(WireError::Malformed { .. })
        ));
    }

    #[test]
    fn commands_and_announcements_are_plain_json() {
        assert_eq!(serde_json::to_string(&Command::Pause).unwrap(), "\"pause\"");
        let a = Announce::End {
            run_id: "r".into(),
            reason: "done".into(),
        };
        let j = serde_json::to_string(&a).unwrap();
        assert!(j.contains("\"cmd\":\"end\""), "{j}");
        assert_eq!(serde_json::from_str::<Announce>(&j).unwrap(), a);
    }
}
