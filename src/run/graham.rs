//! `mii run` of a Graham block alone: the quasi-static reaction at every
//! output time, streamed to `timeseries.csv`, and its MII events.

use super::files::{PERSON_COLUMNS, events_summary, person_row, write_events};
use super::record::RunRecord;
use super::{Progress, Ran};
use crate::case::Case;
use crate::detect::PersonEvents;
use crate::error::Result;
use crate::models::graham::GrahamBlock;
use crate::outdir::{OutputDir, csv_stream};
use crate::spec::person::PersonSpec;
use shipmotion::kinematics::ShipState;
use shipmotion::motion::MotionSource;

#[allow(clippy::too_many_arguments)]
pub(super) fn run_graham<'a>(
    case: &Case,
    person: &PersonSpec,
    block: &GrahamBlock,
    source: &'a dyn MotionSource,
    t0: f64,
    n: usize,
    dir: &OutputDir,
    progress: &dyn Progress,
) -> Result<Ran<'a>> {
    let mut columns = vec!["t".to_string()];
    columns.extend(PERSON_COLUMNS.iter().map(|s| s.to_string()));
    let mut record = case
        .run
        .report
        .then(|| RunRecord::new(case, source, n + 1, &columns[1..]));
    let mut csv = csv_stream(&dir.file("timeseries.csv"), columns)?;
    let mut events = PersonEvents::new(
        person.thresholds,
        person.footprint.as_ref(),
        case.events.min_gap,
    )?;
    let seq = source.sequence();
    let mut row = Vec::with_capacity(PERSON_COLUMNS.len() + 1);
    let every = (n / 100).max(1);
    for i in 0..=n {
        let t = t0 + i as f64 * case.run.dt;
        let ship = ShipState::from_sample(&source.sample(t), seq);
        let st = ship.station(&case.station);
        let r = block.reaction(&st, person.external_force.as_ref());
        let ix = events.sample(t, &r)?;
        row.clear();
        row.push(t);
        person_row(&mut row, &r, &ix);
        csv.row(&row)?;
        if let Some(r) = record.as_mut() {
            r.push(t, &row[1..]);
        }
        if i.is_multiple_of(every) {
            progress.update(i as f64 / n.max(1) as f64);
        }
    }
    csv.finish()?;
    let (log, _) = events.finish()?;
    write_events(&dir.file("events.csv"), &log.events)?;
    Ok(Ran {
        summary: events_summary(&log, &person.thresholds),
        events: log.events,
        record,
    })
}
