//! The coupled run (the seed's DEPSM): a person model (Graham block or
//! pendulum) and/or a load (slung pendulum or cart), joined by a link,
//! driven by one ship motion.
//!
//! Per step: ship motion at G -> each model's station kinematics -> its
//! attachment point -> link force -> each model advances with the link force
//! as its external load -> checks (stops, falls, link slack) -> one output
//! row per grid time `t_i = start + i dt`, delivered to a [`Sink`].
//!
//! # Coupling schemes
//!
//! * [`CouplingScheme::StageForce`] (default, monolithic): the link force is
//!   re-evaluated inside every integrator stage from the stage states of both
//!   models, so the coupled system is integrated as one ODE and keeps the
//!   integrator's order (RK4: global error `O(dt^4)`).
//! * [`CouplingScheme::HeldForce`] (co-simulation, Jacobi): the link force is
//!   computed once from the states at the start of the step and held over the
//!   whole step while each model advances on its own, which is what separate
//!   federates exchanging data once per step (the seed's VFD-RT) do. The
//!   zero-order hold makes the coupled solution first order in `dt`.
//!
//! The tests measure both orders (error against a fine-step reference as `dt`
//! halves: ratio ~16 for the stage scheme, ~2 for the held one).
//!
//! # Cost
//!
//! RK4 needs the ship motion at `t`, `t + dt/2` and `t + dt`; the end of one
//! step is the start of the next, so a run samples the motion source twice
//! per step and turns each sample into a [`ShipState`] once, shared by every
//! model (each model's station kinematics are then a few 3 x 3 products).

use crate::error::{Error, Result};
use crate::models::cart::{Cart, CartConfig};
use crate::models::graham::{ExternalForce, GrahamBlock};
use crate::models::link::{Link, LinkConfig, LinkForce, LinkRegime};
use crate::models::pendulum::{Pendulum, PendulumConfig};
use crate::models::slung::{SlungLoad, SlungLoadConfig};
use crate::models::stepper::{
    Attachment, Channels, Dopri5Control, Event, EventKind, MAX_STATE, Model, ModelOutput, Stage,
    StopReason, all_finite, integrate_adaptive, rk4,
};
use criteria::indices::Reaction;
use shipmotion::frames::{InVec, MoVec, ShVec};
use shipmotion::kinematics::{AngleSequence, ShipState, StationFrame, StationState};
use shipmotion::motion::MotionSource;

/// How the link force couples the models over a step (module docs).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum CouplingScheme {
    /// Re-evaluated in every integrator stage (monolithic; keeps the order).
    #[default]
    StageForce,
    /// Computed at the start of the step and held (co-simulation; first order).
    HeldForce,
}

/// The time integrator.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub enum Integrator {
    /// Fixed-step classic RK4 with step `dt` (the seed's practice).
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4) with error control, landing on every
    /// output time `start + i dt`.
    Dopri5(Dopri5Control),
}

/// What a fall does to the run.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum FallAction {
    /// The run ends at the step where the person falls (the default).
    #[default]
    Stop,
    /// The fall is reported and the run continues.
    Continue,
}

/// A Graham block (GRM3D) person at a station.
#[derive(Clone, Debug, PartialEq)]
pub struct GrahamPersonConfig {
    /// Mass properties (validated again by the driver). Default the seed's
    /// Table 1 person.
    pub block: GrahamBlock,
    /// The station: A (SH, m, from G) and `beta` (rad). Default the seed's
    /// sample `(-50, 2, 6.44)`, `beta = 0`.
    pub station: StationFrame,
    /// A constant external force (IN) at a point (MO from A). Default none.
    pub external_force: Option<ExternalForce>,
    /// Where the link attaches (the hands), MO from A, m. Default `(0.3, 0, 1.0)`.
    pub link_point: MoVec,
}

impl Default for GrahamPersonConfig {
    fn default() -> Self {
        Self {
            block: GrahamBlock::default(),
            station: StationFrame::new(ShVec::new(-50.0, 2.0, 6.44), 0.0),
            external_force: None,
            link_point: MoVec::new(0.3, 0.0, 1.0),
        }
    }
}

/// The person model of a coupled run.
// Plain configuration data, built once per run: no need to box the variants.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum PersonConfig {
    /// The quasi-static Graham block.
    Graham(GrahamPersonConfig),
    /// The spatial inverted pendulum.
    Pendulum(PendulumConfig),
}

/// The load model of a coupled run.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum LoadConfig {
    /// A slung (pendulating) load.
    Slung(SlungLoadConfig),
    /// A two-body cart.
    Cart(CartConfig),
}

/// Configuration of a coupled run (plain data; validated by
/// [`CoupledRun::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledConfig {
    /// Start time, s (within the motion's span). Default 0.
    pub start: f64,
    /// Duration, s (> 0). The run ends at the last grid time not after
    /// `start + duration`. Default 60.
    pub duration: f64,
    /// Time step and output interval, s (> 0). Default 0.01.
    pub dt: f64,
    /// Coupling scheme. Default [`CouplingScheme::StageForce`].
    pub scheme: CouplingScheme,
    /// Integrator. Default [`Integrator::Rk4`].
    pub integrator: Integrator,
    /// What a fall does. Default [`FallAction::Stop`].
    pub on_fall: FallAction,
    /// The person, if any.
    pub person: Option<PersonConfig>,
    /// The load, if any.
    pub load: Option<LoadConfig>,
    /// The link between person and load, if any (needs both).
    pub link: Option<LinkConfig>,
}

impl Default for CoupledConfig {
    fn default() -> Self {
        Self {
            start: 0.0,
            duration: 60.0,
            dt: 0.01,
            scheme: CouplingScheme::StageForce,
            integrator: Integrator::Rk4,
            on_fall: FallAction::Stop,
            person: None,
            load: None,
            link: None,
        }
    }
}

/// The Graham block as a (stateless) model of the stepping interface.
#[derive(Clone, Debug)]
pub struct GrahamPerson {
    block: GrahamBlock,
    station: StationFrame,
    external: Option<ExternalForce>,
    link_point: MoVec,
}

impl GrahamPerson {
    /// A validated Graham person; `field` prefixes names in error messages.
    pub fn new(cfg: &GrahamPersonConfig, field: &str) -> Result<Self> {
        let b = &cfg.block;
        let block = GrahamBlock::new(b.mass, b.inertia, b.cg, b.gravity, field)?;
        if let Some(e) = &cfg.external_force
            && !(e.force.is_finite() && e.point.is_finite())
        {
            return Err(Error::model(
                format!("{field}.external_force"),
                "expected a finite force (N, IN) and point (m, MO)",
            ));
        }
        if !cfg.link_point.is_finite() {
            return Err(Error::model(
                format!("{field}.link_point"),
                "expected finite components",
            ));
        }
        Ok(Self {
            block,
            station: cfg.station,
            external: cfg.external_force,
            link_point: cfg.link_point,
        })
    }

    /// The reaction at A for the station kinematics `st` with the link force
    /// `link` (IN) at the link point, besides the constant external force.
    pub fn reaction(&self, st: &StationState, link: &InVec) -> Reaction {
        let mut r = self.block.reaction(st, self.external.as_ref());
        // Graham's formula is linear in the external forces: each adds
        // -Q^T f to F and -p x Q^T f to M (p its point, MO from A).
        let f = st.q.inverse_apply(link);
        r.force -= f;
        r.moment -= self.link_point.cross(&f);
        r
    }
}

impl Model for GrahamPerson {
    fn name(&self) -> &'static str {
        "graham"
    }
    fn station(&self) -> &StationFrame {
        &self.station
    }
    fn dim(&self) -> usize {
        0
    }
    fn initial_state(&self, _y: &mut [f64]) {}
    fn derivative(&self, _y: &[f64], _st: &StationState, _link: &InVec, _dy: &mut [f64]) {}
    fn attachment(&self, _y: &[f64], st: &StationState) -> Attachment {
        let p = st.point(&self.link_point);
        Attachment {
            position: p.position,
            velocity: p.velocity,
        }
    }
    fn output(&self, _y: &[f64], st: &StationState, link: &InVec) -> ModelOutput {
        ModelOutput {
            reaction: self.reaction(st, link),
            channels: Channels::empty(),
        }
    }
    fn channel_names(&self) -> &'static [&'static str] {
        &[]
    }
    fn check(&mut self, _t: f64, _y: &[f64], _st: &StationState, _link: &InVec) -> Vec<Event> {
        Vec::new()
    }
}

/// One output row: everything at one grid time.
#[derive(Clone, Debug)]
pub struct Row {
    /// Time, s.
    pub t: f64,
    /// The person's reaction at A (MO) and channels, when there is a person.
    pub person: Option<ModelOutput>,
    /// The load's reaction at its A (MO) and channels, when there is a load.
    pub load: Option<ModelOutput>,
    /// The link's state and force, when there is a link.
    pub link: Option<LinkForce>,
}

/// Where a run delivers its rows and events (a CSV writer, a collector, a
/// statistics accumulator).
pub trait Sink {
    /// One row per grid time, in time order, starting with the initial one.
    fn row(&mut self, row: &Row) -> Result<()>;
    /// An event, delivered before the row of the step where it happened.
    fn event(&mut self, _event: &Event) -> Result<()> {
        Ok(())
    }
}

/// Collects every row in memory (tests, small runs).
impl Sink for Vec<Row> {
    fn row(&mut self, row: &Row) -> Result<()> {
        self.push(row.clone());
        Ok(())
    }
}

/// A [`Sink`] made of a closure called with each row (events are ignored).
pub struct RowFn<F: FnMut(&Row) -> Result<()>>(pub F);

impl<F: FnMut(&Row) -> Result<()>> Sink for RowFn<F> {
    fn row(&mut self, row: &Row) -> Result<()> {
        (self.0)(row)
    }
}

/// What a finished run reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: usize,
    /// Time of the last row, s.
    pub end_time: f64,
    /// [`StopReason::End`], or [`StopReason::Fell`] when a fall ended the run.
    pub ended_by: StopReason,
    /// Every event, in order.
    pub events: Vec<Event>,
    /// Largest link tension magnitude seen at output times, N (0 without a link).
    pub max_link_force: f64,
}

/// A coupled run, validated and ready to step.
pub struct CoupledRun<'m> {
    motion: &'m dyn MotionSource,
    sequence: AngleSequence,
    person: Option<Box<dyn Model>>,
    load: Option<Box<dyn Model>>,
    link: Option<Link>,
    y: [f64; MAX_STATE],
    np: usize,
    nl: usize,
    start: f64,
    dt: f64,
    steps: usize,
    index: usize,
    ship: ShipState,
    scheme: CouplingScheme,
    integrator: Integrator,
    on_fall: FallAction,
    h_adaptive: f64,
    step_events: Vec<Event>,
    link_regime: Option<LinkRegime>,
}

impl std::fmt::Debug for CoupledRun<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CoupledRun")
            .field("person", &self.person)
            .field("load", &self.load)
            .field("link", &self.link)
            .field("t", &self.time())
            .finish_non_exhaustive()
    }
}

impl<'m> CoupledRun<'m> {
    /// Validate `cfg` and build the run over `motion`. Errors name the field
    /// (`run.dt`, `stability.mass`, `load.travel_limits`, `link`, ...).
    pub fn new(cfg: &CoupledConfig, motion: &'m dyn MotionSource) -> Result<Self> {
        if !(cfg.dt.is_finite() && cfg.dt > 0.0) {
            return Err(Error::model(
                "run.dt",
                format!("{} s; expected a positive step", cfg.dt),
            ));
        }
        if !(cfg.duration.is_finite() && cfg.duration >= cfg.dt) {
            return Err(Error::model(
                "run.duration",
                format!(
                    "{} s; expected a finite duration of at least one step ({} s)",
                    cfg.duration, cfg.dt
                ),
            ));
        }
        if !cfg.start.is_finite() {
            return Err(Error::model("run.start", "expected a finite start time"));
        }
        let steps = (cfg.duration / cfg.dt + 1e-9).floor() as usize;
        let end = cfg.start + steps as f64 * cfg.dt;
        let (t_lo, t_hi) = motion.time_span();
        let tol = 1e-9 * cfg.dt;
        if cfg.start < t_lo - tol || end > t_hi + tol {
            return Err(Error::model(
                "run.duration",
                format!(
                    "the run covers [{}, {end}] s but the motion covers [{t_lo}, {t_hi}] s",
                    cfg.start
                ),
            ));
        }
        if let Integrator::Dopri5(ctl) = &cfg.integrator {
            ctl.validate("run.integrator")?;
        }
        let person: Option<Box<dyn Model>> = match &cfg.person {
            None => None,
            Some(PersonConfig::Graham(g)) => Some(Box::new(GrahamPerson::new(g, "stability")?)),
            Some(PersonConfig::Pendulum(p)) => Some(Box::new(Pendulum::new(p, "stability")?)),
        };
        let load: Option<Box<dyn Model>> = match &cfg.load {
            None => None,
            Some(LoadConfig::Slung(s)) => Some(Box::new(SlungLoad::new(s, "load")?)),
            Some(LoadConfig::Cart(c)) => Some(Box::new(Cart::new(c, "load")?)),
        };
        if person.is_none() && load.is_none() {
            return Err(Error::model(
                "stability",
                "a run needs a person ([stability]) or a load ([load]); neither is given",
            ));
        }
        if matches!(cfg.integrator, Integrator::Rk4) {
            for (m, field) in [(&person, "stability"), (&load, "load")] {
                if let Some(w) = m.as_ref().and_then(|m| m.stiff_frequency())
                    && w * cfg.dt > 2.5
                {
                    return Err(Error::model(
                        format!("{field}.stop.frequency"),
                        format!(
                            "limit stops of {w} rad/s need dt <= {:.4} s with RK4 (dt = {} s); \
                             reduce dt, soften the stops or use the adaptive integrator",
                            2.5 / w,
                            cfg.dt
                        ),
                    ));
                }
            }
        }
        let np = person.as_ref().map_or(0, |m| m.dim());
        let nl = load.as_ref().map_or(0, |m| m.dim());
        if np + nl > MAX_STATE {
            return Err(Error::model(
                "load",
                format!(
                    "the coupled state has {} entries; at most {MAX_STATE} are supported",
                    np + nl
                ),
            ));
        }
        let mut y = [0.0; MAX_STATE];
        if let Some(p) = &person {
            p.initial_state(&mut y[..np]);
        }
        if let Some(l) = &load {
            l.initial_state(&mut y[np..np + nl]);
        }
        let sequence = motion.sequence();
        let ship = ShipState::from_sample(&motion.sample(cfg.start), sequence);
        let link = match (&cfg.link, &person, &load) {
            (None, _, _) => None,
            (Some(lc), Some(p), Some(l)) => {
                let a1 = p.attachment(&y[..np], &ship.station(p.station()));
                let a2 = l.attachment(&y[np..np + nl], &ship.station(l.station()));
                Some(Link::new(lc, (a2.position - a1.position).norm(), "link")?)
            }
            (Some(_), p, _) => {
                let missing = if p.is_none() {
                    "person ([stability])"
                } else {
                    "load ([load])"
                };
                return Err(Error::model(
                    "link",
                    format!("the link is attached to nothing: the run has no {missing}"),
                ));
            }
        };
        let mut run = Self {
            motion,
            sequence,
            person,
            load,
            link,
            y,
            np,
            nl,
            start: cfg.start,
            dt: cfg.dt,
            steps,
            index: 0,
            ship,
            scheme: cfg.scheme,
            integrator: cfg.integrator,
            on_fall: cfg.on_fall,
            h_adaptive: cfg.dt,
            step_events: Vec::new(),
            link_regime: None,
        };
        run.link_regime = run.link_force_at(&run.ship, &run.y).map(|f| f.regime);
        Ok(run)
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.start + self.index as f64 * self.dt
    }

    /// Number of steps of the whole run.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The combined state: the person's entries, then the load's.
    pub fn state(&self) -> &[f64] {
        &self.y[..self.np + self.nl]
    }

    /// The person's state (empty for the Graham block or without a person).
    pub fn person_state(&self) -> &[f64] {
        &self.y[..self.np]
    }

    /// The load's state.
    pub fn load_state(&self) -> &[f64] {
        &self.y[self.np..self.np + self.nl]
    }

    /// Channel names of the person model (empty without one).
    pub fn person_channels(&self) -> &'static [&'static str] {
        self.person.as_ref().map_or(&[], |m| m.channel_names())
    }

    /// Channel names of the load model (empty without one).
    pub fn load_channels(&self) -> &'static [&'static str] {
        self.load.as_ref().map_or(&[], |m| m.channel_names())
    }

    /// True when the run has a person / a load / a link.
    pub fn has(&self) -> (bool, bool, bool) {
        (
            self.person.is_some(),
            self.load.is_some(),
            self.link.is_some(),
        )
    }

    /// Events of the last step.
    pub fn last_events(&self) -> &[Event] {
        &self.step_events
    }

    fn link_force_at(&self, ship: &ShipState, y: &[f64]) -> Option<LinkForce> {
        let (link, p, l) = (
            self.link.as_ref()?,
            self.person.as_ref()?,
            self.load.as_ref()?,
        );
        let (np, nl) = (self.np, self.nl);
        let a1 = p.attachment(&y[..np], &ship.station(p.station()));
        let a2 = l.attachment(&y[np..np + nl], &ship.station(l.station()));
        Some(link.force(&a1, &a2))
    }

    /// The combined derivative at `ship`; `held` overrides the link force.
    fn derivative(&self, ship: &ShipState, y: &[f64], held: Option<&LinkForce>, dy: &mut [f64]) {
        let (np, nl) = (self.np, self.nl);
        let force = match held {
            Some(f) => Some(*f),
            None => self.link_force_at(ship, y),
        };
        let (fp, fl) = force.map_or((InVec::zeros(), InVec::zeros()), |f| {
            (f.on_first(), f.on_second())
        });
        if let Some(p) = &self.person
            && np > 0
        {
            p.derivative(&y[..np], &ship.station(p.station()), &fp, &mut dy[..np]);
        }
        if let Some(l) = &self.load {
            l.derivative(
                &y[np..np + nl],
                &ship.station(l.station()),
                &fl,
                &mut dy[np..np + nl],
            );
        }
    }

    /// Advance one step of `dt`. Returns [`StopReason::End`] (without
    /// stepping) once the run is complete; otherwise the step's most
    /// important event ([`StopReason::Fell`] for a fall), or
    /// [`StopReason::Continue`]. All of the step's events are in
    /// [`CoupledRun::last_events`].
    pub fn step(&mut self) -> Result<StopReason> {
        self.step_events.clear();
        if self.index >= self.steps {
            return Ok(StopReason::End);
        }
        let n = self.np + self.nl;
        let t = self.time();
        let h = self.dt;
        let t_end = self.start + (self.index + 1) as f64 * h;
        let held = match self.scheme {
            CouplingScheme::HeldForce => self.link_force_at(&self.ship, &self.y),
            CouplingScheme::StageForce => None,
        };
        let end_ship = ShipState::from_sample(&self.motion.sample(t_end), self.sequence);
        let mut y = self.y;
        match self.integrator {
            Integrator::Rk4 => {
                let mid = ShipState::from_sample(&self.motion.sample(t + 0.5 * h), self.sequence);
                let ships = [self.ship, mid, end_ship];
                rk4(h, &mut y[..n], |stage, ys, dy| {
                    let ship = match stage {
                        Stage::Start => &ships[0],
                        Stage::Mid => &ships[1],
                        Stage::End => &ships[2],
                    };
                    self.derivative(ship, ys, held.as_ref(), dy);
                });
            }
            Integrator::Dopri5(ctl) => {
                let mut hh = self.h_adaptive;
                let motion = self.motion;
                let seq = self.sequence;
                integrate_adaptive(
                    t,
                    t_end,
                    &mut y[..n],
                    &mut hh,
                    &ctl,
                    "coupled state",
                    |tt, ys, dy| {
                        let ship = ShipState::from_sample(&motion.sample(tt), seq);
                        self.derivative(&ship, ys, held.as_ref(), dy);
                    },
                )?;
                self.h_adaptive = hh;
            }
        }
        if !all_finite(&y[..n]) {
            return Err(Error::NonFinite {
                quantity: "coupled state (is dt too large for the link, stop or controller \
                           stiffness? try a smaller dt or the adaptive integrator)"
                    .into(),
                t: t_end,
            });
        }
        self.y = y;
        self.ship = end_ship;
        self.index += 1;

        // Checks at the end of the step.
        let force = self.link_force_at(&self.ship, &self.y);
        let (fp, fl) = force.map_or((InVec::zeros(), InVec::zeros()), |f| {
            (f.on_first(), f.on_second())
        });
        let (np, nl) = (self.np, self.nl);
        let mut events = Vec::new();
        if let Some(p) = self.person.as_mut() {
            let st = self.ship.station(p.station());
            events.extend(p.check(t_end, &self.y[..np], &st, &fp));
        }
        if let Some(l) = self.load.as_mut() {
            let st = self.ship.station(l.station());
            events.extend(l.check(t_end, &self.y[np..np + nl], &st, &fl));
        }
        if let Some(f) = force {
            let before = self.link_regime;
            if before != Some(f.regime) {
                let kind = match f.regime {
                    LinkRegime::Released => EventKind::LinkReleased,
                    LinkRegime::Engaged => EventKind::LinkEngaged,
                    LinkRegime::Limited => EventKind::LinkLimited,
                };
                events.push(Event {
                    t: t_end,
                    source: "link",
                    kind,
                });
                self.link_regime = Some(f.regime);
            }
        }
        self.step_events = events;
        Ok(StopReason::from_events(&self.step_events))
    }

    /// The outputs at the current time; an error if any value is non-finite.
    pub fn row(&self) -> Result<Row> {
        let t = self.time();
        let force = self.link_force_at(&self.ship, &self.y);
        let (fp, fl) = force.map_or((InVec::zeros(), InVec::zeros()), |f| {
            (f.on_first(), f.on_second())
        });
        let (np, nl) = (self.np, self.nl);
        let check = |o: ModelOutput, what: &str| {
            if o.is_finite() {
                Ok(o)
            } else {
                Err(Error::NonFinite {
                    quantity: format!("{what} output"),
                    t,
                })
            }
        };
        let person = match &self.person {
            Some(p) => Some(check(
                p.output(&self.y[..np], &self.ship.station(p.station()), &fp),
                "person",
            )?),
            None => None,
        };
        let load = match &self.load {
            Some(l) => Some(check(
                l.output(&self.y[np..np + nl], &self.ship.station(l.station()), &fl),
                "load",
            )?),
            None => None,
        };
        if let Some(f) = &force
            && !(f.tension.is_finite() && f.length.is_finite())
        {
            return Err(Error::NonFinite {
                quantity: "link force".into(),
                t,
            });
        }
        Ok(Row {
            t,
            person,
            load,
            link: force,
        })
    }

    /// Run to the end (or to a fall, if the configuration says so),
    /// delivering the initial row, then per step its events and its row.
    pub fn run(&mut self, sink: &mut dyn Sink) -> Result<RunSummary> {
        let mut events = Vec::new();
        let mut max_link: f64 = 0.0;
        let first = self.row()?;
        if let Some(f) = &first.link {
            max_link = max_link.max(f.tension.abs());
        }
        sink.row(&first)?;
        let mut ended_by = StopReason::End;
        loop {
            let reason = self.step()?;
            if reason == StopReason::End {
                break;
            }
            for e in &self.step_events {
                sink.event(e)?;
            }
            events.extend_from_slice(&self.step_events);
            let row = self.row()?;
            if let Some(f) = &row.link {
                max_link = max_link.max(f.tension.abs());
            }
            sink.row(&row)?;
            if let StopReason::Fell(_) = reason
                && self.on_fall == FallAction::Stop
            {
                ended_by = reason;
                break;
            }
        }
        Ok(RunSummary {
            steps: self.index,
            end_time: self.time(),
            ended_by,
            events,
            max_link_force: max_link,
        })
    }
}
