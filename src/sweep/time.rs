//! The time-domain MII method for one condition: a synthesized record of
//! the ship's motion through every station's Graham block at once (one
//! [`GrahamBatch`]), indices and events per case; and the dynamic cases
//! (pendulum persons, persons with a load) through their coupled run over
//! the same record. (The RMS statistics the criteria see are the spectral
//! ones, the expectation of the record's.)

use crate::detect::PersonEvents;
use crate::error::{Error, Result};
use crate::models::coupled::{CoupledConfig, CoupledRun, Row, Sink};
use crate::models::graham::{ExternalForce, GrahamBatch};
use crate::models::pendulum_batch::{BatchSink, CaseStatus, PendulumBatch};
use crate::models::stepper::{Event, ModelOutput};
use criteria::events::EventLog;
use criteria::footprint::Footprint;
use criteria::indices::Reaction;
use criteria::thresholds::Thresholds;
use shipmotion::kinematics::{AngleSequence, ShipMotionSample, ShipState, StationFrame};
use shipmotion::motion::MotionSource;

/// One case of the condition as the time-domain loop sees it.
#[derive(Clone, Debug)]
pub struct TimeCase<'a> {
    /// Index of its block/station in the batch.
    pub batch_index: usize,
    /// Its footprint polygon, when any.
    pub footprint: Option<&'a Footprint>,
    /// Its thresholds (raw index units).
    pub thresholds: Thresholds,
    /// The person's constant external force (IN) at its point (MO from A),
    /// and the station it acts at, when the person has one.
    pub external: Option<(ExternalForce, StationFrame)>,
}

/// What one record gives one case.
#[derive(Clone, Debug)]
pub struct TimeOutcome {
    /// The events.
    pub log: EventLog,
}

/// Run every case of one condition over one record.
pub fn run_record(
    batch: &GrahamBatch,
    cases: &[TimeCase<'_>],
    record: &[ShipMotionSample],
    sequence: AngleSequence,
) -> Result<Vec<TimeOutcome>> {
    let mut detectors = cases
        .iter()
        .map(|c| PersonEvents::new(c.thresholds, c.footprint, 0.0))
        .collect::<Result<Vec<_>>>()?;
    let mut reactions = vec![Reaction::default(); batch.len()];
    for s in record {
        let ship = ShipState::from_sample(s, sequence);
        let shared = batch.shared(&ship);
        batch.evaluate_into(&shared, &mut reactions);
        for (c, det) in cases.iter().zip(detectors.iter_mut()) {
            let mut r = reactions[c.batch_index];
            if let Some((e, frame)) = &c.external {
                add_external_force(&mut r, e, frame, &ship);
            }
            det.sample(s.t, &r)?;
        }
    }
    detectors
        .into_iter()
        .map(|d| Ok(TimeOutcome { log: d.finish()?.0 }))
        .collect()
}

/// Add a constant external force (IN, at a point fixed in MO) to a batch
/// reaction: with `f = Q^T F_ext` (MO), the deck carries `-f` less and the
/// moment at A changes by `-p x f` (the block's reaction, as
/// [`crate::models::graham::GrahamBlock::reaction`] computes it directly).
pub fn add_external_force(
    r: &mut Reaction,
    e: &ExternalForce,
    frame: &StationFrame,
    ship: &ShipState,
) {
    let f = frame
        .mo_to_sh
        .inverse_apply(&ship.rotation.inverse_apply(&e.force));
    r.force -= f;
    r.moment -= e.point.cross(&f);
}

/// A dynamic case of the condition (a pendulum person, or a person with a
/// load): the coupled run's configuration and what its events need.
#[derive(Clone, Debug)]
pub struct DynamicCase<'a> {
    /// The coupled run (person at the station, load and link when any).
    pub config: CoupledConfig,
    /// The person's footprint polygon, when any.
    pub footprint: Option<&'a Footprint>,
    /// The person's thresholds (raw index units).
    pub thresholds: Thresholds,
}

/// What one record gives one dynamic case.
#[derive(Clone, Debug)]
pub struct DynamicOutcome {
    /// The person's events (falls included, as `fall`-mode MIIs).
    pub log: EventLog,
    /// Falls reported by the person model.
    pub falls: usize,
}

struct EventSink<'a> {
    events: PersonEvents<'a>,
}

impl Sink for EventSink<'_> {
    fn row(&mut self, r: &Row) -> Result<()> {
        if let Some(out) = &r.person {
            self.events.sample(r.t, &out.reaction)?;
        }
        Ok(())
    }
    fn event(&mut self, e: &Event) -> Result<()> {
        self.events.event(e);
        Ok(())
    }
}

/// Run one dynamic case over the record `motion` (the coupled dynamics
/// integrated at the configuration's step, the ship's motion interpolated
/// between the record's samples).
pub fn run_dynamic(case: &DynamicCase<'_>, motion: &dyn MotionSource) -> Result<DynamicOutcome> {
    let mut run = CoupledRun::new(&case.config, motion)?;
    let mut sink = EventSink {
        events: PersonEvents::new(case.thresholds, case.footprint, 0.0)?,
    };
    run.run(&mut sink)?;
    let (log, falls) = sink.events.finish()?;
    Ok(DynamicOutcome {
        log,
        falls: falls.len(),
    })
}

/// The events of each case of a [`PendulumBatch`], counted as
/// [`run_dynamic`]'s sink counts them; a case whose counting failed keeps
/// its error and counts nothing more (the single-case run would have
/// stopped there).
struct BatchEvents<'a> {
    events: Vec<Result<PersonEvents<'a>>>,
}

impl BatchSink for BatchEvents<'_> {
    fn row(&mut self, case: usize, t: f64, out: &ModelOutput) -> Result<()> {
        if let Ok(ev) = &mut self.events[case]
            && let Err(e) = ev.sample(t, &out.reaction)
        {
            self.events[case] = Err(e);
        }
        Ok(())
    }
    fn event(&mut self, case: usize, e: &Event) -> Result<()> {
        if let Ok(ev) = &mut self.events[case] {
            ev.event(e);
        }
        Ok(())
    }
}

/// Run several dynamic cases over the record `motion` together, through one
/// [`PendulumBatch`] (the same bits, hence the same events, as
/// [`run_dynamic`] for each). Cases the batch cannot take together (see
/// [`PendulumBatch::new`]) run one at a time through [`run_dynamic`], so the
/// outcome of every case, error included, is the single-case one.
pub fn run_dynamic_batch(
    cases: &[&DynamicCase<'_>],
    motion: &dyn MotionSource,
) -> Vec<Result<DynamicOutcome>> {
    let single = || cases.iter().map(|c| run_dynamic(c, motion)).collect();
    let configs: Vec<_> = cases.iter().map(|c| &c.config).collect();
    let Ok(mut batch) = PendulumBatch::new(&configs, motion) else {
        return single();
    };
    let mut sink = BatchEvents {
        events: cases
            .iter()
            .map(|c| PersonEvents::new(c.thresholds, c.footprint, 0.0))
            .collect(),
    };
    if batch.run(&mut sink).is_err() {
        return single();
    }
    sink.events
        .into_iter()
        .enumerate()
        .map(|(i, ev)| {
            let ev = ev?;
            if let CaseStatus::Failed { quantity, t } = batch.status(i) {
                return Err(Error::NonFinite {
                    quantity: quantity.clone(),
                    t: *t,
                });
            }
            let (log, falls) = ev.finish()?;
            Ok(DynamicOutcome {
                log,
                falls: falls.len(),
            })
        })
        .collect()
}
