//! [`Unit`]: one co-simulation unit with its variables, built from a case.
//!
//! Life cycle (the FMI one): [`Unit::new`] (parameters at their case values)
//! -> [`Unit::set_real`] of parameters and initial inputs ->
//! [`Unit::initialize`] at the start time -> per communication step: inputs
//! set, outputs read, [`Unit::do_step`].

use super::catalogue::{Causality, MOTION_INSTANTS, MOTION_QUANTITIES, UnitKind, Variable};
use super::catalogue::{Variability, catalogue};
use super::params::{self, Param};
use crate::case::{Case, MotionSpec};
use crate::error::{Error, Result};
use crate::models::cart::Cart;
use crate::models::coupled::{GrahamPerson, LoadConfig, PersonConfig};
use crate::models::link::{Link, LinkRegime};
use crate::models::pendulum::Pendulum;
use crate::models::slung::SlungLoad;
use crate::models::stepper::{
    Attachment, Event, Model, ModelOutput, ModelUnit, StopReason, all_finite,
};
use crate::run::coupled::coupled_config;
use crate::run::motion::prepare_motion;
use shipmotion::frames::InVec;
use shipmotion::kinematics::{
    AngleSequence, Euler, ShipMotionSample, ShipState, StationFrame, StationState,
};
use shipmotion::motion::MotionSource;
use std::path::{Path, PathBuf};
use toml::Table;

/// A model behind a box, so one [`ModelUnit`] type holds any of the four.
#[derive(Debug)]
struct DynModel(Box<dyn Model>);

impl Model for DynModel {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn station(&self) -> &StationFrame {
        self.0.station()
    }
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn initial_state(&self, y: &mut [f64]) {
        self.0.initial_state(y)
    }
    fn derivative(&self, y: &[f64], st: &StationState, link: &InVec, dy: &mut [f64]) {
        self.0.derivative(y, st, link, dy)
    }
    fn attachment(&self, y: &[f64], st: &StationState) -> Attachment {
        self.0.attachment(y, st)
    }
    fn output(&self, y: &[f64], st: &StationState, link: &InVec) -> ModelOutput {
        self.0.output(y, st, link)
    }
    fn channel_names(&self) -> &'static [&'static str] {
        self.0.channel_names()
    }
    fn check(&mut self, t: f64, y: &[f64], st: &StationState, link: &InVec) -> Vec<Event> {
        self.0.check(t, y, st, link)
    }
    fn stiff_frequency(&self) -> Option<f64> {
        self.0.stiff_frequency()
    }
}

/// What a step reports.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct StepOutcome {
    /// The step's most important event ([`StopReason::Continue`] when none).
    pub reason: StopReason,
}

/// Indices of the first variable of each deck-motion block.
const SHIP: usize = 1;
const SHIP_MID: usize = SHIP + MOTION_QUANTITIES.len();
const SHIP_END: usize = SHIP_MID + MOTION_QUANTITIES.len();
/// First index after the three deck-motion blocks.
const AFTER_SHIP: usize = SHIP_END + MOTION_QUANTITIES.len();

fn read_sample(v: &[f64], o: usize) -> ShipMotionSample {
    let e = |i: usize| Euler {
        roll: v[o + i],
        pitch: v[o + i + 1],
        yaw: v[o + i + 2],
    };
    ShipMotionSample {
        t: v[o],
        position: InVec::new(v[o + 1], v[o + 2], v[o + 3]),
        velocity: InVec::new(v[o + 4], v[o + 5], v[o + 6]),
        acceleration: InVec::new(v[o + 7], v[o + 8], v[o + 9]),
        angles: e(10),
        angle_rates: e(13),
        angle_accelerations: e(16),
    }
}

fn write_sample(v: &mut [f64], o: usize, s: &ShipMotionSample) {
    v[o] = s.t;
    for (k, a) in [s.position, s.velocity, s.acceleration].iter().enumerate() {
        v[o + 1 + 3 * k..o + 4 + 3 * k].copy_from_slice(&a.to_array());
    }
    for (k, e) in [s.angles, s.angle_rates, s.angle_accelerations]
        .iter()
        .enumerate()
    {
        v[o + 10 + 3 * k..o + 13 + 3 * k].copy_from_slice(&[e.roll, e.pitch, e.yaw]);
    }
}

/// Tolerance on time stamps for a step of `h` at time `t`.
fn time_tol(t: f64, h: f64) -> f64 {
    1e-6 * h.abs() + 1e-12 * t.abs()
}

struct ModelEngine {
    unit: ModelUnit<DynModel>,
    sequence: AngleSequence,
    fallen: bool,
    events: u32,
    stiff: Option<f64>,
}

struct LinkEngine {
    link: Link,
}

struct MotionEngine {
    source: Box<dyn MotionSource>,
    span: (f64, f64),
    /// Time of the last re-anchoring, s.
    t0: f64,
    /// Steps of `step` since `t0`.
    n: u64,
    step: f64,
}

enum Engine {
    Model(Box<ModelEngine>),
    Link(LinkEngine),
    Motion(MotionEngine),
}

/// One co-simulation unit (module docs of [`crate::cosim`]).
pub struct Unit {
    kind: UnitKind,
    vars: Vec<Variable>,
    values: Vec<f64>,
    /// Index of the first case parameter in `vars`.
    first_param: usize,
    params: Vec<Param>,
    doc: Table,
    text: String,
    path: PathBuf,
    engine: Option<Engine>,
    t: f64,
    dirty: bool,
}

impl std::fmt::Debug for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Unit")
            .field("kind", &self.kind)
            .field("case", &self.path)
            .field("t", &self.t)
            .field("initialized", &self.engine.is_some())
            .finish_non_exhaustive()
    }
}

/// The angle sequence of a case's motion (motion files say theirs; analytic
/// and synthesized motions are `xyz`).
fn case_sequence(case: &Case) -> AngleSequence {
    match &case.motion {
        MotionSpec::File { sequence, .. } => *sequence,
        _ => AngleSequence::Xyz,
    }
}

/// The person model of a case, when it is of `kind`.
fn person_model(case: &Case, kind: UnitKind, t0: f64) -> Result<Box<dyn Model>> {
    let cfg = coupled_config(case, t0);
    let wrong = |has: &str| Error::Cosim {
        unit: kind.name().into(),
        message: format!(
            "{}: the case's person is {has}, not a {kind} model",
            case.path.display()
        ),
    };
    Ok(match (&cfg.person, kind) {
        (Some(PersonConfig::Graham(g)), UnitKind::Graham) => {
            Box::new(GrahamPerson::new(g, "stability")?)
        }
        (Some(PersonConfig::Pendulum(p)), UnitKind::Pendulum) => {
            Box::new(Pendulum::new(p, "stability")?)
        }
        (Some(PersonConfig::Graham(_)), _) => return Err(wrong("a graham block")),
        (Some(PersonConfig::Pendulum(_)), _) => return Err(wrong("a pendulum")),
        (None, _) => return Err(wrong("missing (no [stability])")),
    })
}

/// The load model of a case, when it is of `kind`.
fn load_model(case: &Case, kind: UnitKind) -> Result<Box<dyn Model>> {
    let wrong = |has: &str| Error::Cosim {
        unit: kind.name().into(),
        message: format!(
            "{}: the case's load is {has}, not a {kind} model",
            case.path.display()
        ),
    };
    Ok(match (&case.load, kind) {
        (Some(LoadConfig::Slung(s)), UnitKind::Slung) => Box::new(SlungLoad::new(s, "load")?),
        (Some(LoadConfig::Cart(c)), UnitKind::Cart) => Box::new(Cart::new(c, "load")?),
        (Some(LoadConfig::Slung(_)), _) => return Err(wrong("a slung load")),
        (Some(LoadConfig::Cart(_)), _) => return Err(wrong("a cart")),
        (None, _) => return Err(wrong("missing (no [load])")),
    })
}

/// The attachment point of a model at its initial state, for the ship at `ship`.
fn initial_attachment(m: &dyn Model, ship: &ShipState) -> Attachment {
    let mut y = [0.0; crate::models::stepper::MAX_STATE];
    let n = m.dim();
    m.initial_state(&mut y[..n]);
    m.attachment(&y[..n], &ship.station(m.station()))
}

/// The rest length of the case's link: `link.rest_length`, or the distance
/// of the two attachment points at `t0` with both models at their initial
/// state (as the monolithic run sets it).
pub fn link_rest_length(case: &Case, t0: f64) -> Result<f64> {
    let link = case.link.as_ref().ok_or_else(|| Error::Cosim {
        unit: "link".into(),
        message: format!("{}: the case has no [link]", case.path.display()),
    })?;
    if let Some(l) = link.config.rest_length {
        return Ok(l);
    }
    let person_kind = match coupled_config(case, t0).person {
        Some(PersonConfig::Graham(_)) => UnitKind::Graham,
        _ => UnitKind::Pendulum,
    };
    let load_kind = match case.load {
        Some(LoadConfig::Cart(_)) => UnitKind::Cart,
        _ => UnitKind::Slung,
    };
    let p = person_model(case, person_kind, t0)?;
    let l = load_model(case, load_kind)?;
    let motion = prepare_motion(case)?;
    let ship = ShipState::from_sample(&motion.source.sample(t0), motion.source.sequence());
    let a1 = initial_attachment(p.as_ref(), &ship);
    let a2 = initial_attachment(l.as_ref(), &ship);
    Ok((a2.position - a1.position).norm())
}

impl Unit {
    /// A unit of `kind` over the case text `text` (`path` names it in
    /// messages and anchors its relative paths). The case is resolved once
    /// here, so a bad case fails now, naming its field.
    pub fn new(kind: UnitKind, text: &str, path: &Path) -> Result<Self> {
        let case = Case::from_str(text, path)?;
        let doc: Table = text
            .parse()
            .map_err(|e: toml::de::Error| Error::config(path, e.to_string()))?;
        // Fail early when the case lacks this unit's model.
        match kind {
            UnitKind::Graham | UnitKind::Pendulum => {
                person_model(&case, kind, 0.0)?;
            }
            UnitKind::Slung | UnitKind::Cart => {
                load_model(&case, kind)?;
            }
            UnitKind::Link => {
                if case.link.is_none() {
                    return Err(Error::Cosim {
                        unit: "link".into(),
                        message: format!("{}: the case has no [link]", path.display()),
                    });
                }
            }
            UnitKind::Motion => {}
        }
        let mut vars = catalogue(kind);
        let first_param = vars.len();
        let params = params::parameters(kind, &doc);
        for p in &params {
            let vr = vars.len() as u32;
            vars.push(Variable {
                name: p.name.clone(),
                vr,
                causality: Causality::Parameter,
                variability: Variability::Fixed,
                unit: params::unit_of(&p.name),
                description: format!("case-file field {}", p.name),
                start: Some(p.value),
            });
        }
        if kind == UnitKind::Motion
            && let Some(v) = vars.iter_mut().find(|v| v.name == "step")
        {
            v.start = Some(case.run.dt);
        }
        let values = vars.iter().map(|v| v.start.unwrap_or(0.0)).collect();
        Ok(Self {
            kind,
            vars,
            values,
            first_param,
            params,
            doc,
            text: text.to_string(),
            path: path.to_path_buf(),
            engine: None,
            t: 0.0,
            dirty: true,
        })
    }

    /// A unit over a case file.
    pub fn from_file(kind: UnitKind, path: &Path) -> Result<Self> {
        let text = crate::spec::read_input(path)?;
        Self::new(kind, &text, path)
    }

    /// The unit's kind.
    pub fn kind(&self) -> UnitKind {
        self.kind
    }

    /// Every variable; `variables()[vr].vr == vr`.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The value reference of a named variable.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.vars
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32)
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// True once [`Unit::initialize`] has succeeded.
    pub fn is_initialized(&self) -> bool {
        self.engine.is_some()
    }

    fn err(&self, message: impl Into<String>) -> Error {
        Error::Cosim {
            unit: self.kind.name().into(),
            message: message.into(),
        }
    }

    fn var(&self, vr: u32) -> Result<&Variable> {
        self.vars
            .get(vr as usize)
            .ok_or_else(|| self.err(format!("unknown value reference {vr}")))
    }

    /// Set a variable: an input (at any time) or a parameter (before
    /// [`Unit::initialize`]). Outputs, `time` and calculated parameters
    /// cannot be set; non-finite values are refused.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<()> {
        let v = self.var(vr)?;
        if !value.is_finite() {
            return Err(self.err(format!("{} = {value}: expected a finite value", v.name)));
        }
        match v.causality {
            Causality::Input => {}
            Causality::Parameter if self.engine.is_none() => {}
            Causality::Parameter => {
                return Err(self.err(format!(
                    "parameter {} is fixed: it can only be set before initialization",
                    v.name
                )));
            }
            _ => {
                return Err(self.err(format!(
                    "{} is {}: only inputs and parameters can be set",
                    v.name,
                    v.causality.fmi_name()
                )));
            }
        }
        self.values[vr as usize] = value;
        self.dirty = true;
        Ok(())
    }

    /// Read a variable; outputs reflect the current inputs.
    pub fn get_real(&mut self, vr: u32) -> Result<f64> {
        self.var(vr)?;
        if vr == 0 {
            return Ok(self.t);
        }
        if self.dirty && self.engine.is_some() {
            self.refresh()?;
        }
        Ok(self.values[vr as usize])
    }

    /// The case as its parameters now set it.
    fn case_now(&self) -> Result<Case> {
        let changed: Vec<_> = self
            .params
            .iter()
            .enumerate()
            .filter(|(i, p)| {
                let v = self.values[self.first_param + i];
                v.to_bits() != p.value.to_bits()
            })
            .collect();
        if changed.is_empty() {
            return Case::from_str(&self.text, &self.path);
        }
        let mut doc = self.doc.clone();
        for (i, p) in changed {
            params::write(&mut doc, p, self.values[self.first_param + i])?;
        }
        let text = toml::to_string(&doc).map_err(|e| self.err(e.to_string()))?;
        Case::from_str(&text, &self.path)
    }

    /// Build the model at `t0` (s) from the parameters set so far.
    pub fn initialize(&mut self, t0: f64) -> Result<()> {
        if self.engine.is_some() {
            return Err(self.err("already initialized"));
        }
        if !t0.is_finite() {
            return Err(self.err(format!("start time {t0}: expected a finite time")));
        }
        let case = self.case_now()?;
        let engine = match self.kind {
            UnitKind::Graham | UnitKind::Pendulum | UnitKind::Slung | UnitKind::Cart => {
                let model = if self.kind.is_person() {
                    person_model(&case, self.kind, t0)?
                } else {
                    load_model(&case, self.kind)?
                };
                let stiff = model.stiff_frequency();
                Engine::Model(Box::new(ModelEngine {
                    unit: ModelUnit::new(DynModel(model), t0),
                    sequence: case_sequence(&case),
                    fallen: false,
                    events: 0,
                    stiff,
                }))
            }
            UnitKind::Link => {
                let rest = link_rest_length(&case, t0)?;
                let cfg = case.link.as_ref().map(|l| l.config).unwrap_or_default();
                let link = Link::new(&cfg, rest, "link")?;
                let i = self.vr("rest_length").unwrap_or(0) as usize;
                self.values[i] = link.rest_length();
                Engine::Link(LinkEngine { link })
            }
            UnitKind::Motion => {
                let i = self.vr("step").unwrap_or(0) as usize;
                let step = self.values[i];
                if !(step.is_finite() && step > 0.0) {
                    return Err(self.err(format!("step = {step} s: expected a positive step")));
                }
                let prepared = prepare_motion(&case)?;
                let span = prepared.source.time_span();
                let tol = time_tol(t0, step);
                if t0 < span.0 - tol || t0 > span.1 + tol {
                    return Err(self.err(format!(
                        "start time {t0} s is outside the motion's span [{}, {}] s",
                        span.0, span.1
                    )));
                }
                Engine::Motion(MotionEngine {
                    source: prepared.source,
                    span,
                    t0,
                    n: 0,
                    step,
                })
            }
        };
        self.engine = Some(engine);
        self.t = t0;
        self.dirty = true;
        self.refresh()
    }

    /// Recompute the outputs from the state and the current inputs.
    fn refresh(&mut self) -> Result<()> {
        let t = self.t;
        match self.engine.as_ref() {
            None => {}
            Some(Engine::Motion(m)) => {
                let t_now = m.t0 + m.n as f64 * m.step;
                let times = [
                    t_now,
                    t_now + 0.5 * m.step,
                    m.t0 + (m.n + 1) as f64 * m.step,
                ];
                for (k, tk) in times.into_iter().enumerate() {
                    // Beyond the motion's span (after the last step of a run)
                    // the sample is the span's end, stamped with its time, so
                    // a unit stepping with it fails on the stamp.
                    let tc = tk.clamp(m.span.0, m.span.1);
                    let mut s = m.source.sample(tc);
                    s.t = tc;
                    write_sample(&mut self.values, SHIP + k * MOTION_QUANTITIES.len(), &s);
                }
            }
            Some(Engine::Link(l)) => {
                let v = &self.values;
                let a = |o: usize| InVec::new(v[o], v[o + 1], v[o + 2]);
                let a1 = Attachment {
                    position: a(1),
                    velocity: a(4),
                };
                let a2 = Attachment {
                    position: a(7),
                    velocity: a(10),
                };
                let f = l.link.force(&a1, &a2);
                let out = [
                    f.on_first().to_array(),
                    f.on_second().to_array(),
                    [f.tension, f.length, f.extension],
                ]
                .concat();
                if !all_finite(&out) || !f.extension_rate.is_finite() {
                    return Err(Error::NonFinite {
                        quantity: "link force (are the link inputs set?)".into(),
                        t,
                    });
                }
                self.values[13..22].copy_from_slice(&out);
                self.values[22] = f.extension_rate;
                self.values[23] = match f.regime {
                    LinkRegime::Released => 0.0,
                    LinkRegime::Engaged => 1.0,
                    LinkRegime::Limited => 2.0,
                };
            }
            Some(Engine::Model(m)) => {
                let v = &self.values;
                // The deck at the unit's time: the `ship` inputs when they are
                // for it, else the end of the step just taken.
                let h_tol = time_tol(t, 1e-3);
                let o = if (v[SHIP_END] - t).abs() <= h_tol && (v[SHIP] - t).abs() > h_tol {
                    SHIP_END
                } else {
                    SHIP
                };
                let ship = ShipState::from_sample(&read_sample(v, o), m.sequence);
                let st = ship.station(m.unit.model().station());
                let link = InVec::new(v[AFTER_SHIP], v[AFTER_SHIP + 1], v[AFTER_SHIP + 2]);
                let a = m.unit.attachment(&st);
                let out = m.unit.output(&st, &link)?;
                let mut row = Vec::with_capacity(24);
                row.extend_from_slice(&a.position.to_array());
                row.extend_from_slice(&a.velocity.to_array());
                row.extend_from_slice(&out.reaction.to_array());
                row.extend_from_slice(out.channels.values());
                row.push(if m.fallen { 1.0 } else { 0.0 });
                row.push(m.events as f64);
                if !all_finite(&row) {
                    return Err(Error::NonFinite {
                        quantity: format!("{} attachment point", self.kind),
                        t,
                    });
                }
                let first = AFTER_SHIP + 3;
                self.values[first..first + row.len()].copy_from_slice(&row);
            }
        }
        self.dirty = false;
        Ok(())
    }

    /// Advance from the communication point `t` (s, the unit's time) over
    /// `h` (s, > 0).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome> {
        if self.engine.is_none() {
            return Err(self.err("do_step before initialize"));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(self.err(format!("step {h} s: expected a positive step")));
        }
        if (t - self.t).abs() > time_tol(self.t, h) {
            return Err(self.err(format!(
                "communication point t = {t} s, but the unit is at t = {} s",
                self.t
            )));
        }
        let tol = time_tol(t, h);
        let kind = self.kind;
        let mut reason = StopReason::Continue;
        let values = &self.values;
        match self.engine.as_mut() {
            None => {}
            Some(Engine::Link(_)) => {}
            Some(Engine::Motion(m)) => {
                if (h - m.step).abs() > 1e-9 * m.step {
                    return Err(Error::Cosim {
                        unit: kind.name().into(),
                        message: format!(
                            "step h = {h} s, but the provider publishes the deck motion for \
                             steps of `step` = {} s; set the parameter `step` to the \
                             communication step",
                            m.step
                        ),
                    });
                }
                let next = m.t0 + (m.n + 1) as f64 * m.step;
                if (next - (t + h)).abs() <= tol {
                    m.n += 1;
                } else {
                    m.t0 = t + h;
                    m.n = 0;
                }
            }
            Some(Engine::Model(m)) => {
                let expected = [t, t + 0.5 * h, t + h];
                for (k, (prefix, _)) in MOTION_INSTANTS.iter().enumerate() {
                    let stamp = values[SHIP + k * MOTION_QUANTITIES.len()];
                    if (stamp - expected[k]).abs() > tol {
                        return Err(Error::Cosim {
                            unit: kind.name().into(),
                            message: format!(
                                "{prefix}.t = {stamp} s, but the step from t = {t} s over h = {h} \
                                 s needs the deck motion at {} s (is the motion provider's `step` \
                                 the communication step, and is the run within the motion's span?)",
                                expected[k]
                            ),
                        });
                    }
                }
                if let Some(w) = m.stiff
                    && w * h > 2.5
                {
                    return Err(Error::Cosim {
                        unit: kind.name().into(),
                        message: format!(
                            "limit stops of {w} rad/s need h <= {:.4} s with RK4 (h = {h} s)",
                            2.5 / w
                        ),
                    });
                }
                let station = *m.unit.model().station();
                let kin = [SHIP, SHIP_MID, SHIP_END].map(|o| {
                    ShipState::from_sample(&read_sample(values, o), m.sequence).station(&station)
                });
                let link = InVec::new(
                    values[AFTER_SHIP],
                    values[AFTER_SHIP + 1],
                    values[AFTER_SHIP + 2],
                );
                reason = m.unit.step(h, &kin, &link)?;
                match reason {
                    StopReason::Fell(_) => {
                        m.fallen = true;
                        m.events += 1;
                    }
                    StopReason::Event(_) => m.events += 1,
                    _ => {}
                }
            }
        }
        self.t = match self.engine.as_ref() {
            Some(Engine::Motion(m)) => m.t0 + m.n as f64 * m.step,
            _ => t + h,
        };
        self.dirty = true;
        self.refresh()?;
        Ok(StepOutcome { reason })
    }

    /// The model state (empty for the link, the motion provider and the
    /// Graham block).
    pub fn state(&self) -> &[f64] {
        match self.engine.as_ref() {
            Some(Engine::Model(m)) => m.unit.state(),
            _ => &[],
        }
    }
}
