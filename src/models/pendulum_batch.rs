//! Many pendulum persons stepped together over one ship motion: the
//! time-domain throughput path of the sweep.
//!
//! A condition's dynamic cases often differ only in their station and
//! person parameters while sharing the ship record, the run's time grid and
//! the integrator. Stepping them one coupled run at a time repeats, per case,
//! work that depends only on the ship: the motion samples and their
//! [`ShipState`]s, the station frame's attitude and angular motion (which
//! depend on the station's heading `beta` only), and the controller's
//! vertical angles (a function of the station attitude). [`PendulumBatch`]
//! computes those once per sample (the ship, by [`ShipState::from_sample`], the same
//! bits as `ShipState::from_sample` with fewer `sin_cos`) or once per sample and heading
//! (the frame's attitude, the vertical angles) and keeps per case only what
//! is the case's own: its state and solution (kept in the lanes of its
//! block between steps), the acceleration of its station point, and the
//! equations of motion.
//!
//! # Same bits as the single-case run
//!
//! Every case evolves exactly as [`CoupledRun`] evolves it alone (a person
//! model without load or link, fixed-step RK4): the same sequence of IEEE-754
//! operations in the same order on the same inputs, so the same bits. The
//! equations are the single-case code itself ([`Pendulum::solve`]'s body,
//! reached through its crate-internal entry point with the shared pieces
//! passed in); what is shared is computed by the same functions on the same
//! inputs. In particular:
//!
//! * the stage-1 derivative of a step and the output row of the previous
//!   step are both the solution at the same state and ship state, so the
//!   batch evaluates it once;
//! * the fall check's sines and cosines are those of that same solution.
//!
//! Nothing in this code depends on the CPU: plain `f64` arithmetic (packed
//! over lanes of four cases, see [`crate::models::lanes`]), no fused
//! multiply-add (Rust never contracts `a * b + c`), no runtime feature
//! dispatch. The joint angles' sines and cosines are
//! [`crate::models::lanes::sin_cos`] (plain IEEE arithmetic); the arc
//! functions of the vertical angles still come from the platform's libm, as
//! in the single-case run, where glibc picks FMA variants at run time, so
//! bytes are guaranteed equal for the same binary, libm and CPU family.
//! The test `tests/pendulum_batch.rs` compares every state, reaction,
//! channel and event bit for bit with [`CoupledRun`].
//!
//! # What the batch covers
//!
//! [`PendulumBatch::supports`] accepts a [`CoupledConfig`] with a pendulum
//! person ([`PersonConfig::Pendulum`]: either joint model, passive joint,
//! controller or none, joint limits and stops, torque saturation, locked
//! DOFs, a constant external force, fall detection by limit-and-saturation
//! and by inclination) and no load and no link, integrated by
//! [`Integrator::Rk4`] (the coupling scheme is irrelevant without a link).
//! Everything else (loads, links, the adaptive integrator, Graham persons)
//! goes through [`CoupledRun`] one case at a time. All cases of one batch
//! share the run's start, duration, step and fall action.
//!
//! # Cost
//!
//! Per step and case: four evaluations of the equations of motion (each two
//! `sin_cos`, one 3 x 3 solve), the acceleration of the station point at
//! two instants (its position and velocity are not needed), the fall check. Per step and heading: the frame attitude and
//! vertical angles at two instants. Per step: two motion samples and ship
//! states. No allocation in the step (the event buffer grows only when
//! events happen and keeps its capacity).

use crate::error::{Error, Result};
use crate::models::coupled::{CoupledConfig, CoupledRun, FallAction, Integrator, PersonConfig};
use crate::models::lanes::{LANES, Lanes, M3, Real, V3, build};
use crate::models::pendulum::{
    CheckPre, Deck, Pendulum, PendulumSolution, Solution, vertical_angles,
};
use crate::models::stepper::{Channels, Event, Model, ModelOutput, StopReason};
use criteria::indices::Reaction;
use shipmotion::frames::{MoVec, ShVec};
use shipmotion::kinematics::{AngleSequence, ShipState, StationFrame, StationState};
use shipmotion::motion::MotionSource;

/// Vertical angles and their rates (see [`vertical_angles`]).
type Vert = ([f64; 2], [f64; 2]);

/// What the batch delivers: per case, its events and then its output row
/// at every grid time (the initial row first), as [`CoupledRun::run`]
/// delivers them to its sink.
pub trait BatchSink {
    /// The output of case `case` at time `t` (s): the reaction at A (MO)
    /// and the person channels (`qi, qj, qi_dot, qj_dot, tau_i, tau_j`).
    fn row(&mut self, case: usize, t: f64, out: &ModelOutput) -> Result<()>;
    /// An event of case `case`, delivered before that step's row.
    fn event(&mut self, _case: usize, _event: &Event) -> Result<()> {
        Ok(())
    }
}

/// How a case of the batch stands.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseStatus {
    /// Still stepping (or finished its run normally).
    Running,
    /// Ended by a fall (with [`FallAction::Stop`]): the fall event's step was
    /// the last one delivered.
    Fell {
        /// Time of the fall's step, s.
        t: f64,
    },
    /// Ended by a non-finite state or output (what [`CoupledRun`] reports as
    /// [`Error::NonFinite`]); nothing was delivered for that step.
    Failed {
        /// What went non-finite.
        quantity: String,
        /// Time of the step, s.
        t: f64,
    },
}

/// The frame attitude and angular motion of one heading group at one instant
/// (the parts of [`StationState`] that do not depend on the station point).
#[derive(Copy, Clone, Debug)]
struct FrameMotion {
    /// The group's station state with its point left at rest at the origin:
    /// only its attitude is read (the fall check's vertical, `up`).
    st: StationState,
    /// Its attitude and angular motion as the equations read them (the
    /// apparent acceleration, here of a point at rest without gravity, is
    /// each case's own: [`deck_lanes`]).
    deck: Deck<f64>,
    vert: Vert,
    /// The upward unit vertical in MO components (`StationState::up`).
    up: V3<f64>,
}

impl FrameMotion {
    fn new(ship: &ShipState, frame: &StationFrame, controlled: bool) -> Self {
        // The same expressions as `ShipState::station`.
        let st = StationState {
            origin: Default::default(),
            q: ship.rotation * frame.mo_to_sh,
            omega: frame.mo_to_sh.inverse_apply(&ship.omega),
            alpha: frame.mo_to_sh.inverse_apply(&ship.alpha),
        };
        let vert = if controlled {
            vertical_angles(&st)
        } else {
            ([0.0; 2], [0.0; 2])
        };
        Self {
            st,
            // Gravity enters with each block's station acceleration
            // (`deck_lanes`).
            deck: Deck::of(&st, 0.0),
            up: {
                let up = st.up();
                V3::new(up.x(), up.y(), up.z())
            },
            vert,
        }
    }
}

/// Up to [`LANES`] cases of equal dynamics stepped in the lanes of one
/// solve, and their state and solution kept in lanes between steps.
#[derive(Copy, Clone, Debug)]
struct Block {
    /// The cases, the last one repeated to fill a short block.
    idx: [usize; LANES],
    /// How many lanes are distinct cases.
    real: usize,
    /// The heading group each lane reads its frame motion from.
    groups: LaneGroups,
    /// The lanes' station points (SH, m, from G).
    points: V3<Lanes>,
    /// The state `qi, qj, qi', qj'`.
    y: [Lanes; 4],
    /// The solution at the current time (derivative and output).
    sol: Solution<Lanes>,
    /// Sines and cosines of `qi` and `qj` at the current time.
    sc: [(Lanes, Lanes); 2],
}

/// Many pendulum persons on one ship motion, stepped together (module docs).
pub struct PendulumBatch<'m> {
    motion: &'m dyn MotionSource,
    sequence: AngleSequence,
    models: Vec<Pendulum>,
    locked: Vec<[bool; 2]>,
    /// A representative frame of each heading group, and whether any case of
    /// the group has a controller.
    heads: Vec<(StationFrame, bool)>,
    start: f64,
    dt: f64,
    steps: usize,
    index: usize,
    on_fall: FallAction,
    ship: ShipState,
    // Per heading group at the mid and end instants.
    frame_mid: Vec<FrameMotion>,
    frame_end: Vec<FrameMotion>,
    status: Vec<CaseStatus>,
    /// How many cases are still running.
    running: usize,
    events: Vec<Event>,
    /// The lane blocks (cases of equal dynamics, in case order within each
    /// kind), and where each case lives: its block and lane.
    blocks: Vec<Block>,
    at: Vec<(usize, usize)>,
}

impl std::fmt::Debug for PendulumBatch<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PendulumBatch")
            .field("cases", &self.models.len())
            .field("headings", &self.heads.len())
            .field("t", &self.time())
            .field("status", &self.status)
            .finish_non_exhaustive()
    }
}

impl<'m> PendulumBatch<'m> {
    /// Whether the batch can run `cfg` (module docs); `Err` says why not.
    pub fn supports(cfg: &CoupledConfig) -> std::result::Result<(), &'static str> {
        if !matches!(cfg.person, Some(PersonConfig::Pendulum(_))) {
            return Err("the person is not a pendulum");
        }
        if cfg.load.is_some() {
            return Err("the case has a load");
        }
        if cfg.link.is_some() {
            return Err("the case has a link");
        }
        if !matches!(cfg.integrator, Integrator::Rk4) {
            return Err("the integrator is adaptive");
        }
        Ok(())
    }

    /// Validate the cases (each as [`CoupledRun::new`] would, with the same
    /// errors) and build the batch over `motion`. Every case must be
    /// [supported](Self::supports) and share the first case's start,
    /// duration, step and fall action.
    pub fn new(cases: &[&CoupledConfig], motion: &'m dyn MotionSource) -> Result<Self> {
        let first = cases
            .first()
            .ok_or_else(|| Error::model("batch", "a pendulum batch needs at least one case"))?;
        let mut models = Vec::with_capacity(cases.len());
        for (i, c) in cases.iter().enumerate() {
            if let Err(why) = Self::supports(c) {
                return Err(Error::model(
                    "batch",
                    format!("case {i}: {why}; run it with the coupled driver"),
                ));
            }
            if c.start.to_bits() != first.start.to_bits()
                || c.duration.to_bits() != first.duration.to_bits()
                || c.dt.to_bits() != first.dt.to_bits()
                || c.on_fall != first.on_fall
            {
                return Err(Error::model(
                    "batch",
                    format!("case {i}: start, duration, dt or fall action differ from case 0"),
                ));
            }
            // The single-case driver's own validation (run timing, the model,
            // stop frequency against dt), so the batch refuses exactly what
            // it refuses.
            CoupledRun::new(c, motion)?;
            let Some(PersonConfig::Pendulum(p)) = &c.person else {
                unreachable!("checked by supports")
            };
            models.push(Pendulum::new(p, "stability")?);
        }
        let n = models.len();
        let frames: Vec<StationFrame> = models.iter().map(|m| *m.station()).collect();
        let mut heads: Vec<(StationFrame, bool)> = Vec::new();
        let mut group = Vec::with_capacity(n);
        let key = |f: &StationFrame| f.mo_to_sh.matrix().map(f64::to_bits);
        for (f, m) in frames.iter().zip(&models) {
            let k = key(f);
            let g = match heads.iter().position(|(h, _)| key(h) == k) {
                Some(g) => g,
                None => {
                    heads.push((*f, false));
                    heads.len() - 1
                }
            };
            heads[g].1 |= m.has_controller();
            group.push(g);
        }
        let sequence = motion.sequence();
        let ship = ShipState::from_sample(&motion.sample(first.start), sequence);
        let frame_now: Vec<FrameMotion> = heads
            .iter()
            .map(|(f, c)| FrameMotion::new(&ship, f, *c))
            .collect();
        let mut blocks = Vec::new();
        let mut at = vec![(0, 0); n];
        for (idx, real) in lane_blocks(&models) {
            let model = &models[idx[0]];
            let y0: [[f64; 4]; LANES] = std::array::from_fn(|l| {
                let mut yi = [0.0; 4];
                models[idx[l]].initial_state(&mut yi);
                yi
            });
            let y: [Lanes; 4] = std::array::from_fn(|k| Lanes::from_fn(|l| y0[l][k]));
            let groups = LaneGroups::new(&idx, &group);
            let p = |l: usize| frames[idx[l]].position;
            let points = V3::new(
                Lanes::from_fn(|l| p(l).x()),
                Lanes::from_fn(|l| p(l).y()),
                Lanes::from_fn(|l| p(l).z()),
            );
            let deck = deck_lanes(&groups, &points, &frame_now, &ship, model.gravity());
            let vert = vert_lanes(&groups, &frame_now);
            let sc = [y[0].sin_cos(), y[1].sin_cos()];
            let sol = model.solve_generic([y[0], y[1]], [y[2], y[3]], sc, &deck, Some(&vert), None);
            for (l, &i) in idx[..real].iter().enumerate() {
                at[i] = (blocks.len(), l);
            }
            blocks.push(Block {
                idx,
                real,
                groups,
                points,
                y,
                sol,
                sc,
            });
        }
        let steps = (first.duration / first.dt + 1e-9).floor() as usize;
        Ok(Self {
            motion,
            sequence,
            locked: models.iter().map(|m| m.locked()).collect(),
            models,
            frame_mid: frame_now.clone(),
            frame_end: frame_now,
            heads,
            start: first.start,
            dt: first.dt,
            steps,
            index: 0,
            on_fall: first.on_fall,
            ship,
            status: vec![CaseStatus::Running; n],
            running: n,
            events: Vec::new(),
            blocks,
            at,
        })
    }

    /// Number of cases.
    pub fn len(&self) -> usize {
        self.models.len()
    }

    /// True without cases (never: [`PendulumBatch::new`] refuses it).
    pub fn is_empty(&self) -> bool {
        self.models.is_empty()
    }

    /// Number of distinct station headings (frames whose attitude is shared).
    pub fn headings(&self) -> usize {
        self.heads.len()
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.start + self.index as f64 * self.dt
    }

    /// Number of steps of the whole run.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The state `[qi, qj, qi', qj']` of case `i` (rad, rad/s).
    pub fn state(&self, i: usize) -> [f64; 4] {
        let (b, l) = self.at[i];
        self.blocks[b].y.map(|v| v.0[l])
    }

    /// How case `i` stands.
    pub fn status(&self, i: usize) -> &CaseStatus {
        &self.status[i]
    }

    /// The output of case `i` at the current time (what its coupled run's
    /// row holds for the person).
    pub fn output(&self, i: usize) -> ModelOutput {
        output_of(
            &self.solution(i),
            &self.state(i),
            self.models[i].channel_names(),
        )
    }

    /// The full solution of case `i` at the current time.
    pub fn solution(&self, i: usize) -> PendulumSolution {
        let (b, l) = self.at[i];
        lane_solution(&self.blocks[b].sol, l)
    }

    /// Deliver the initial rows (time `start`) of every case.
    pub fn initial_rows(&self, sink: &mut dyn BatchSink) -> Result<()> {
        let t = self.time();
        for i in 0..self.len() {
            let out = self.output(i);
            if !out.is_finite() {
                return Err(Error::NonFinite {
                    quantity: format!("case {i}: person output"),
                    t,
                });
            }
            sink.row(i, t, &out)?;
        }
        Ok(())
    }

    /// Advance every running case by one step and deliver its events and
    /// row. Returns `false` (without stepping) once the run is complete or
    /// no case is running.
    pub fn step(&mut self, sink: &mut dyn BatchSink) -> Result<bool> {
        if self.index >= self.steps || self.running == 0 {
            return Ok(false);
        }
        let t = self.time();
        let h = self.dt;
        let t_end = self.start + (self.index + 1) as f64 * h;
        let end_ship = ShipState::from_sample(&self.motion.sample(t_end), self.sequence);
        let mid_ship = ShipState::from_sample(&self.motion.sample(t + 0.5 * h), self.sequence);
        for (g, (f, c)) in self.heads.iter().enumerate() {
            self.frame_mid[g] = FrameMotion::new(&mid_ship, f, *c);
            self.frame_end[g] = FrameMotion::new(&end_ship, f, *c);
        }
        let h6 = h / 6.0;
        // The stages of `stepper::rk4` and the end solution, operation for
        // operation per case, a block of cases of equal dynamics at a time in
        // the lanes of one solve (`lanes` module docs). Stage 1 is the
        // solution at the start of the step, kept from the previous one.
        let Self {
            models,
            locked,
            frame_mid,
            frame_end,
            status,
            running: running_cases,
            events,
            blocks,
            on_fall,
            ..
        } = self;
        for blk in blocks.iter_mut() {
            let idx = blk.idx;
            let running: [bool; LANES] = build(|l| status[idx[l]] == CaseStatus::Running);
            if !running[..blk.real].iter().any(|&r| r) {
                continue;
            }
            let model = &models[idx[0]];
            let locked = locked[idx[0]];
            let gravity = model.gravity();
            let deck_mid = deck_lanes(&blk.groups, &blk.points, frame_mid, &mid_ship, gravity);
            let deck_end = deck_lanes(&blk.groups, &blk.points, frame_end, &end_ship, gravity);
            let vert_mid = vert_lanes(&blk.groups, frame_mid);
            let vert_end = vert_lanes(&blk.groups, frame_end);
            let y = blk.y;
            let k1 = derivative(&y, blk.sol.qdd, locked);
            let half = Lanes::splat(0.5 * h);
            let t2: [Lanes; 4] = build(|k| y[k] + half * k1[k]);
            let k2 = stage_lanes(model, &t2, &deck_mid, &vert_mid, locked);
            let t3: [Lanes; 4] = build(|k| y[k] + half * k2[k]);
            let k3 = stage_lanes(model, &t3, &deck_mid, &vert_mid, locked);
            let full = Lanes::splat(h);
            let t4: [Lanes; 4] = build(|k| y[k] + full * k3[k]);
            let k4 = stage_lanes(model, &t4, &deck_end, &vert_end, locked);
            let (h6, two) = (Lanes::splat(h6), Lanes::splat(2.0));
            let yn: [Lanes; 4] = build(|k| y[k] + h6 * (k1[k] + two * (k2[k] + k3[k]) + k4[k]));
            // A lane takes the new state when its case runs and the state is
            // finite (a repeated lane mirrors its case: same inputs, same
            // bits); a case whose state is not finite fails here.
            let keep: [bool; LANES] =
                build(|l| running[l] && yn.iter().all(|v| v.0[l].is_finite()));
            for l in 0..blk.real {
                if running[l] && !keep[l] {
                    status[idx[l]] = CaseStatus::Failed {
                        quantity: "coupled state (is dt too large for the link, stop or \
                                   controller stiffness? try a smaller dt or the adaptive \
                                   integrator)"
                            .into(),
                        t: t_end,
                    };
                    *running_cases -= 1;
                }
            }
            // The end of the step: its solution is this row's output and the
            // next step's first stage (solved into the block when every lane
            // keeps its state, the usual case: no copy).
            let sc = [yn[0].sin_cos(), yn[1].sin_cos()];
            if keep.iter().all(|&k| k) {
                blk.y = yn;
                blk.sc = sc;
                blk.sol = end_solution(model, &yn, sc, &deck_end, &vert_end);
            } else {
                let sol = end_solution(model, &yn, sc, &deck_end, &vert_end);
                store_lanes(blk, &yn, &sol, &sc, &keep);
            }
            // The end of the step per case: the model's check (stops and
            // falls), then the row. What the check and the output test need
            // of the lanes is computed in them: the inclination's cosine
            // (`Pendulum::inclination_cos_generic`, the check's own
            // operations; the fall angle is each case's own, not part of the
            // block's dynamics) and whether the output is finite.
            let cos = if idx[..blk.real]
                .iter()
                .any(|&i| models[i].checks_inclination())
            {
                model.inclination_cos_generic(blk.sc, &up_lanes(&blk.groups, frame_end))
            } else {
                Lanes::splat(1.0)
            };
            let out_finite = output_finite(&blk.sol);
            for l in 0..blk.real {
                let i = idx[l];
                if status[i] != CaseStatus::Running {
                    continue;
                }
                let yn: [f64; 4] = blk.y.map(|v| v.0[l]);
                let fe = &frame_end[blk.groups.of[l]];
                events.clear();
                let pre = CheckPre {
                    vert: fe.vert,
                    cos: cos.0[l],
                };
                // The check reads only the station's attitude (its `up`) and,
                // with `pre`, nothing else of the station state.
                models[i].check_pre(t_end, &yn, &fe.st, Some(&pre), events);
                if !out_finite[l] {
                    status[i] = CaseStatus::Failed {
                        quantity: "person output".into(),
                        t: t_end,
                    };
                    *running_cases -= 1;
                    continue;
                }
                let out = output_of(&lane_solution(&blk.sol, l), &yn, models[i].channel_names());
                for e in events.iter() {
                    sink.event(i, e)?;
                }
                sink.row(i, t_end, &out)?;
                if let StopReason::Fell(_) = StopReason::from_events(events)
                    && *on_fall == FallAction::Stop
                {
                    status[i] = CaseStatus::Fell { t: t_end };
                    *running_cases -= 1;
                }
            }
        }
        self.ship = end_ship;
        self.index += 1;
        Ok(true)
    }

    /// Run to the end: the initial rows, then every step.
    pub fn run(&mut self, sink: &mut dyn BatchSink) -> Result<()> {
        if self.index == 0 {
            self.initial_rows(sink)?;
        }
        while self.step(sink)? {}
        Ok(())
    }
}

/// Store the lanes `keep` of a step's state, solution and sines into the
/// block (the others keep their values).
fn store_lanes(
    blk: &mut Block,
    y: &[Lanes; 4],
    sol: &Solution<Lanes>,
    sc: &[(Lanes, Lanes); 2],
    keep: &[bool; LANES],
) {
    let pick = |old: &mut Lanes, new: Lanes| {
        for l in 0..LANES {
            if keep[l] {
                old.0[l] = new.0[l];
            }
        }
    };
    for k in 0..4 {
        pick(&mut blk.y[k], y[k]);
    }
    for k in 0..2 {
        pick(&mut blk.sc[k].0, sc[k].0);
        pick(&mut blk.sc[k].1, sc[k].1);
        pick(&mut blk.sol.qdd[k], sol.qdd[k]);
        pick(&mut blk.sol.joint_torque[k], sol.joint_torque[k]);
        pick(&mut blk.sol.ankle_command[k], sol.ankle_command[k]);
        pick(&mut blk.sol.ankle_torque[k], sol.ankle_torque[k]);
    }
    for (o, n) in [
        (&mut blk.sol.force, sol.force),
        (&mut blk.sol.moment, sol.moment),
    ] {
        pick(&mut o.x, n.x);
        pick(&mut o.y, n.y);
        pick(&mut o.z, n.z);
    }
    pick(&mut blk.sol.constraint_moment, sol.constraint_moment);
}

/// The RK4 stage derivative at `y` from the joint accelerations `qdd` of
/// its solution (as `Pendulum::derivative`, per lane).
#[inline(always)]
fn derivative<T: Real>(y: &[T; 4], qdd: [T; 2], locked: [bool; 2]) -> [T; 4] {
    let zero = T::splat(0.0);
    [
        if locked[0] { zero } else { y[2] },
        if locked[1] { zero } else { y[3] },
        qdd[0],
        qdd[1],
    ]
}

/// One stage over a block: the derivative at `y` (per lane) for the
/// station kinematics `deck` (as `Pendulum::derivative`, lane by lane).
/// Not inlined: one copy of the equations serves the three stages (the
/// instruction cache holds it).
#[inline(never)]
fn stage_lanes(
    model: &Pendulum,
    y: &[Lanes; 4],
    deck: &Deck<Lanes>,
    vert: &([Lanes; 2], [Lanes; 2]),
    locked: [bool; 2],
) -> [Lanes; 4] {
    let sc = [y[0].sin_cos(), y[1].sin_cos()];
    let sol = model.solve_generic([y[0], y[1]], [y[2], y[3]], sc, deck, Some(vert), None);
    derivative(y, sol.qdd, locked)
}

/// The full solution at the end of a step (the row's output and the next
/// step's first stage) at the state `y` with the sines and cosines `sc`.
#[inline(always)]
fn end_solution(
    model: &Pendulum,
    y: &[Lanes; 4],
    sc: [(Lanes, Lanes); 2],
    deck: &Deck<Lanes>,
    vert: &([Lanes; 2], [Lanes; 2]),
) -> Solution<Lanes> {
    model.solve_generic([y[0], y[1]], [y[2], y[3]], sc, deck, Some(vert), None)
}

/// The station kinematics of a block's cases, lane by lane: the attitude
/// and angular motion of each case's heading group, and the acceleration of
/// its station point (the same operations as `ShipState::station`), under
/// the block's gravity (m/s^2).
fn deck_lanes(
    groups: &LaneGroups,
    points: &V3<Lanes>,
    frames: &[FrameMotion],
    ship: &ShipState,
    gravity: f64,
) -> Deck<Lanes> {
    let v = |f: fn(&Deck<f64>) -> V3<f64>| {
        V3::new(
            groups.gather(frames, |m| f(&m.deck).x),
            groups.gather(frames, |m| f(&m.deck).y),
            groups.gather(frames, |m| f(&m.deck).z),
        )
    };
    Deck::new(
        M3::from_rows([v(|d| d.q.rows[0]), v(|d| d.q.rows[1]), v(|d| d.q.rows[2])]),
        point_acceleration(ship, points),
        v(|d| d.omega),
        v(|d| d.alpha),
        gravity,
    )
}

/// [`ShipState::point_acceleration`] of the lanes' points (SH, m, from G),
/// IN, m/s^2: its operations in its order on packed lanes, so each lane has
/// its bits (test `lane_point_acceleration_has_the_ship_state_bits`).
#[inline(always)]
fn point_acceleration(ship: &ShipState, p: &V3<Lanes>) -> V3<Lanes> {
    let splat = |v: &ShVec| V3::splat([v.x(), v.y(), v.z()]);
    let p = *p;
    let (w, alpha) = (splat(&ship.omega), splat(&ship.alpha));
    let acc_sh = alpha.cross(p) + w.cross(w.cross(p));
    let r = ship.rotation.matrix();
    let rows = M3::splat([
        [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
        [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
        [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
    ]);
    let a = ship.origin.acceleration;
    V3::splat([a.x(), a.y(), a.z()]) + rows.mul_vec(acc_sh)
}

/// The upward unit vertical of a block's cases (MO components), lane by
/// lane.
fn up_lanes(groups: &LaneGroups, frames: &[FrameMotion]) -> V3<Lanes> {
    V3::new(
        groups.gather(frames, |m| m.up.x),
        groups.gather(frames, |m| m.up.y),
        groups.gather(frames, |m| m.up.z),
    )
}

/// Whether each lane's output ([`output_of`]: the reaction and the joint
/// torques; the state is finite already) is finite, as
/// `ModelOutput::is_finite` finds it.
fn output_finite(sol: &Solution<Lanes>) -> [bool; LANES] {
    let values = [
        sol.force.x,
        sol.force.y,
        sol.force.z,
        sol.moment.x,
        sol.moment.y,
        sol.moment.z,
        sol.joint_torque[0],
        sol.joint_torque[1],
    ];
    build(|l| values.iter().fold(true, |a, v| a & v.0[l].is_finite()))
}

/// The vertical angles and rates of a block's cases, lane by lane.
fn vert_lanes(groups: &LaneGroups, frames: &[FrameMotion]) -> ([Lanes; 2], [Lanes; 2]) {
    let f = |k: usize, rate: bool| {
        groups.gather(frames, |m| if rate { m.vert.1[k] } else { m.vert.0[k] })
    };
    ([f(0, false), f(1, false)], [f(0, true), f(1, true)])
}

/// The heading group whose frame motion each lane of a block reads, and the
/// one group when every lane reads the same (the usual deck layout: then a
/// value is read once and splat).
#[derive(Copy, Clone, Debug)]
struct LaneGroups {
    of: [usize; LANES],
    one: Option<usize>,
}

impl LaneGroups {
    fn new(idx: &[usize; LANES], group: &[usize]) -> Self {
        let of = idx.map(|i| group[i]);
        let one = of.iter().all(|&g| g == of[0]).then_some(of[0]);
        Self { of, one }
    }

    /// `f` of each lane's frame motion.
    #[inline(always)]
    fn gather(&self, frames: &[FrameMotion], f: impl Fn(&FrameMotion) -> f64) -> Lanes {
        match self.one {
            Some(g) => Lanes::splat(f(&frames[g])),
            None => Lanes::from_fn(|l| f(&frames[self.of[l]])),
        }
    }
}

/// Lane `l` of a block's solution.
fn lane_solution(s: &Solution<Lanes>, l: usize) -> PendulumSolution {
    PendulumSolution {
        qdd: [s.qdd[0].0[l], s.qdd[1].0[l]],
        force: MoVec::new(s.force.x.0[l], s.force.y.0[l], s.force.z.0[l]),
        moment: MoVec::new(s.moment.x.0[l], s.moment.y.0[l], s.moment.z.0[l]),
        joint_torque: [s.joint_torque[0].0[l], s.joint_torque[1].0[l]],
        constraint_moment: s.constraint_moment.0[l],
        ankle_command: [s.ankle_command[0].0[l], s.ankle_command[1].0[l]],
        ankle_torque: [s.ankle_torque[0].0[l], s.ankle_torque[1].0[l]],
    }
}

/// The cases in blocks of up to [`LANES`] of equal dynamics, in case order
/// within each kind; a short block repeats its last case (computed, never
/// written back).
fn lane_blocks(models: &[Pendulum]) -> Vec<([usize; LANES], usize)> {
    let mut kinds: Vec<(Vec<u64>, Vec<usize>)> = Vec::new();
    for (i, m) in models.iter().enumerate() {
        let key = m.dynamics_key();
        match kinds.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(i),
            None => kinds.push((key, vec![i])),
        }
    }
    let mut blocks = Vec::new();
    for (_, cases) in kinds {
        for chunk in cases.chunks(LANES) {
            let idx = std::array::from_fn(|l| chunk[l.min(chunk.len() - 1)]);
            blocks.push((idx, chunk.len()));
        }
    }
    blocks
}

/// The model output from a solution (as `Pendulum::output`).
fn output_of(sol: &PendulumSolution, y: &[f64; 4], names: &'static [&'static str]) -> ModelOutput {
    let values = [
        y[0],
        y[1],
        y[2],
        y[3],
        sol.joint_torque[0],
        sol.joint_torque[1],
    ];
    ModelOutput {
        reaction: Reaction {
            force: sol.force,
            moment: sol.moment,
        },
        channels: Channels::new(names, &values),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shipmotion::frames::InVec;
    use shipmotion::kinematics::{Euler, ShipMotionSample};

    /// The lanes' point acceleration is `ShipState::point_acceleration`'s,
    /// bit for bit, lane by lane, for ship states in all their generality
    /// (every component non-zero, large angles) and points in every octant.
    #[test]
    fn lane_point_acceleration_has_the_ship_state_bits() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut next = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
        for sequence in [AngleSequence::Xyz, AngleSequence::Zyx] {
            for _ in 0..200 {
                let mut v = |s: f64| [next() * s, next() * s, next() * s];
                let (p, a) = (v(3.0), v(3.0));
                let (e, ed, edd) = (v(0.6), v(0.5), v(0.8));
                let sample = ShipMotionSample {
                    t: 0.0,
                    position: InVec::new(p[0], p[1], p[2]),
                    velocity: InVec::new(p[1], p[2], p[0]),
                    acceleration: InVec::new(a[0], a[1], a[2]),
                    angles: Euler::new(e[0], e[1], e[2]),
                    angle_rates: Euler::new(ed[0], ed[1], ed[2]),
                    angle_accelerations: Euler::new(edd[0], edd[1], edd[2]),
                };
                let ship = ShipState::from_sample(&sample, sequence);
                let points: [ShVec; LANES] = std::array::from_fn(|_| {
                    let q = v(60.0);
                    ShVec::new(q[0], q[1], q[2])
                });
                let p = V3::new(
                    Lanes::from_fn(|l| points[l].x()),
                    Lanes::from_fn(|l| points[l].y()),
                    Lanes::from_fn(|l| points[l].z()),
                );
                let lanes = point_acceleration(&ship, &p);
                for (l, point) in points.iter().enumerate() {
                    let want = ship.point_acceleration(point);
                    let got = [lanes.x.0[l], lanes.y.0[l], lanes.z.0[l]];
                    let want = [want.x(), want.y(), want.z()];
                    assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits));
                }
            }
        }
    }
}
