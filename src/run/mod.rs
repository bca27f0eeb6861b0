//! `mii run`: one case through its person model (and load, when the case has
//! one), streamed to `timeseries.csv`, with MII events in `events.csv`,
//! rates in `summary.json`, and (unless `[run] report = false`) plots in
//! `plots/` and `report.html` with an animation of the deck ([`report`],
//! from the [`record`] kept as the rows stream).
//!
//! The time grid is `t_i = t0 + i dt` for `i = 0..=n` (never accumulated).
//! The motion source is evaluated exactly at every output time (analytic
//! sources and generated records are exact; motion files are interpolated by
//! cubic splines so the step is independent of the file's sampling).

pub mod coupled;
pub mod files;
pub mod graham;
pub mod motion;
pub mod record;
pub mod report;
pub mod scene;

pub use motion::{PreparedMotion, prepare_motion, time_grid};

use crate::case::Case;
use crate::error::Result;
use crate::outdir::{OutputDir, write_json};
use crate::spec::person::{PersonModel, PersonSpec};
use serde_json::json;
use std::path::{Path, PathBuf};

/// What a finished run reports to its caller.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The output folder written.
    pub output: PathBuf,
    /// The contents of `summary.json`.
    pub summary: serde_json::Value,
    /// Notices for the user (e.g. derivatives obtained by spline).
    pub notices: Vec<String>,
}

/// What a model's run hands back: the events part of `summary.json`, the
/// MII events, and the plotting record (when the report is written).
pub struct Ran<'a> {
    /// The summary so far.
    pub summary: serde_json::Value,
    /// The MII events, sorted by start.
    pub events: Vec<criteria::events::MiiEvent>,
    /// The record for the plots.
    pub record: Option<record::RunRecord<'a>>,
}

/// Progress of a run, reported every so often: fraction done in `[0, 1]`.
pub trait Progress {
    /// Called with the fraction done.
    fn update(&self, fraction: f64);
}

/// No progress reporting.
pub struct Silent;

impl Progress for Silent {
    fn update(&self, _: f64) {}
}

/// Run a case and write its output folder (`out` overrides `[run] output`;
/// `replace`: an earlier output of the toolkit there may be replaced, see
/// [`crate::outdir`]).
pub fn run_case(
    case: &Case,
    out: Option<&Path>,
    replace: bool,
    progress: &dyn Progress,
) -> Result<RunOutcome> {
    let motion = prepare_motion(case)?;
    let target = out.map_or_else(|| case.run.output.clone(), Path::to_path_buf);
    let dir = OutputDir::create(&target, replace)?;
    let (t0, n) = time_grid(case, motion.source.as_ref())?;
    let ran = match (&case.person, &case.load) {
        (
            Some(PersonSpec {
                model: PersonModel::Graham(block),
                ..
            }),
            None,
        ) => {
            let person = case.person.as_ref().expect("matched");
            graham::run_graham(
                case,
                person,
                block,
                motion.source.as_ref(),
                t0,
                n,
                &dir,
                progress,
            )?
        }
        _ => coupled::run_coupled(case, motion.source.as_ref(), t0, n, &dir, progress)?,
    };
    let Ran {
        summary,
        events,
        mut record,
    } = ran;
    let summary = finish_summary(case, &motion, summary);
    write_json(&dir.file("summary.json"), &summary)?;
    if let Some(record) = record.as_mut() {
        report::write_run_report(case, record, &events, &summary, &dir)?;
    }
    let mut notices = motion.notices;
    notices.extend(dir.notices.iter().cloned());
    let output = dir.commit("mii run")?;
    Ok(RunOutcome {
        output,
        summary,
        notices,
    })
}

fn finish_summary(
    case: &Case,
    motion: &PreparedMotion,
    mut s: serde_json::Value,
) -> serde_json::Value {
    s["case"] = json!(case.path.display().to_string());
    s["motion"] = json!(motion.description);
    s["notices"] = json!(motion.notices);
    s["mii_version"] = json!(env!("CARGO_PKG_VERSION"));
    s["defaults"] = case.defaults.to_json();
    s["station"] = json!({
        "position_m": case.station.position.to_array(),
        "beta_deg": case.station.beta.to_degrees(),
    });
    s
}
