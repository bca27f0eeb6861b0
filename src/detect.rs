//! The one path from a deck reaction to MII events, used by `mii run` (the
//! Graham block and the coupled run) and by the sweep's time-domain method:
//! the reaction at A (MO) -> the MII indices and the centre of pressure in
//! the footprint ([`criteria::indices`]) -> the event detector
//! ([`criteria::events`]), with the falls a dynamic person model reports
//! counted as `fall`-mode MIIs for as long as the person is down.

use crate::error::{Error, Result};
use crate::models::stepper::{Event, EventKind};
use criteria::events::{EventConfig, EventDetector, EventLog, ModeSample, ModeSet};
use criteria::footprint::Footprint;
use criteria::indices::{IndexScale, Indices, Reaction};
use criteria::thresholds::Thresholds;

/// MII events of one person: the indices of each sample's reaction at A
/// and the fall flag that the model's events raise and clear.
#[derive(Clone, Debug)]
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

    /// One sample's reaction at A (MO) at time `t` (s): its indices, after
    /// detection. A reaction whose indices are not finite is an error
    /// naming the time.
    #[inline]
    pub fn sample(&mut self, t: f64, reaction: &Reaction) -> Result<Indices> {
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
