//! The time-domain MII method for one condition: a synthesized record of
//! the ship's motion through every station's Graham block at once (one
//! [`GrahamBatch`]), indices and events per case, and the motion statistics
//! measured on the same record.

use crate::error::{Error, Result};
use crate::models::graham::GrahamBatch;
use criteria::events::{EventConfig, EventDetector, EventLog, ModeSample, ModeSet};
use criteria::footprint::Footprint;
use criteria::indices::{IndexScale, Indices, Reaction};
use criteria::thresholds::Thresholds;
use shipmotion::frames::{InVec, ShVec};
use shipmotion::kinematics::{AngleSequence, ShipMotionSample, ShipState};

/// One case of the condition as the time-domain loop sees it.
#[derive(Clone, Debug)]
pub struct TimeCase<'a> {
    /// Index of its block/station in the batch.
    pub batch_index: usize,
    /// Its footprint polygon, when any.
    pub footprint: Option<&'a Footprint>,
    /// Its thresholds (raw index units).
    pub thresholds: Thresholds,
}

/// Running sums for RMS values (mean removed).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Moments {
    n: u64,
    sum: f64,
    sum_sq: f64,
}

impl Moments {
    /// Fold a value in.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sum_sq += x * x;
    }
    /// Standard deviation about the mean (0 with fewer than 2 values).
    pub fn rms(&self) -> f64 {
        if self.n < 2 {
            return 0.0;
        }
        let n = self.n as f64;
        let mean = self.sum / n;
        (self.sum_sq / n - mean * mean).max(0.0).sqrt()
    }
    /// Merge another accumulator.
    pub fn merge(&mut self, o: &Moments) {
        self.n += o.n;
        self.sum += o.sum;
        self.sum_sq += o.sum_sq;
    }
}

/// Motion statistics measured at a station on the record.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct MeasuredStatistics {
    /// Roll, rad.
    pub roll: Moments,
    /// Pitch, rad.
    pub pitch: Moments,
    /// Felt acceleration along SH x, y, z, m/s^2.
    pub felt: [Moments; 3],
}

/// What one record gives one case.
#[derive(Clone, Debug)]
pub struct TimeOutcome {
    /// The events.
    pub log: EventLog,
}

/// Run every case of one condition over one record. `stations` are the SH
/// positions of the batch entries (for the measured statistics).
pub fn run_record(
    batch: &GrahamBatch,
    stations: &[ShVec],
    cases: &[TimeCase<'_>],
    record: &[ShipMotionSample],
    sequence: AngleSequence,
) -> Result<(Vec<TimeOutcome>, Vec<MeasuredStatistics>)> {
    let mut detectors = cases
        .iter()
        .map(|c| {
            EventDetector::new(EventConfig {
                thresholds: c.thresholds,
                min_gap: 0.0,
                total_modes: ModeSet::ALL,
            })
            .map_err(Error::from)
        })
        .collect::<Result<Vec<_>>>()?;
    let mut stats = vec![MeasuredStatistics::default(); stations.len()];
    let mut reactions = vec![Reaction::default(); batch.len()];
    let g_up = InVec::unit_z() * batch.gravity();
    for s in record {
        let ship = ShipState::from_sample(s, sequence);
        let shared = batch.shared(&ship);
        batch.evaluate_into(&shared, &mut reactions);
        for (c, det) in cases.iter().zip(detectors.iter_mut()) {
            let ix = Indices::compute(&reactions[c.batch_index], IndexScale::raw(), c.footprint)
                .map_err(|e| Error::NonFinite {
                    quantity: e.to_string(),
                    t: s.t,
                })?;
            det.push(s.t, &ModeSample::from_indices(&ix, false))?;
        }
        for (p, st) in stations.iter().zip(stats.iter_mut()) {
            st.roll.push(s.angles.roll);
            st.pitch.push(s.angles.pitch);
            let felt = ship
                .rotation
                .inverse_apply(&(ship.point(p).acceleration + g_up));
            for k in 0..3 {
                st.felt[k].push(felt.to_array()[k]);
            }
        }
    }
    let outcomes = detectors
        .into_iter()
        .map(|d| Ok(TimeOutcome { log: d.finish()? }))
        .collect::<Result<Vec<_>>>()?;
    Ok((outcomes, stats))
}
