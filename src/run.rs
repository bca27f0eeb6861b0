//! `mii run`: one case through its person model (and load, when the case has
//! one), streamed to `timeseries.csv`, with MII events in `events.csv` and
//! rates in `summary.json`.
//!
//! The time grid is `t_i = t0 + i dt` for `i = 0..=n` (never accumulated).
//! The motion source is evaluated exactly at every output time (analytic
//! sources and generated records are exact; motion files are interpolated by
//! cubic splines so the step is independent of the file's sampling).

use crate::case::{Case, MotionSpec, PersonModel, PersonSpec};
use crate::error::{Error, Result};
use crate::models::graham::GrahamBlock;
use crate::output::{CsvStream, OutputDir, write_json};
use criteria::events::{EventConfig, EventDetector, EventLog, MiiEvent, ModeSample, ModeSet};
use criteria::indices::{IndexScale, Indices, Reaction};
use serde_json::json;
use shipmotion::kinematics::{AngleSequence, ShipState};
use shipmotion::motion::analytic::{SineComponent, SineMotion, SweepMotion};
use shipmotion::motion::{DerivativeOrigin, MotionSource};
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

/// A ready motion source and what the user should be told about it.
pub struct PreparedMotion {
    /// The source.
    pub source: Box<dyn MotionSource>,
    /// Notices (spline derivatives, low-fidelity RAOs, ...).
    pub notices: Vec<String>,
    /// A description for the summary.
    pub description: String,
}

/// Build the case's motion source.
pub fn prepare_motion(case: &Case) -> Result<PreparedMotion> {
    match &case.motion {
        MotionSpec::Sines(s) => {
            let comps = s
                .iter()
                .map(|c| SineComponent {
                    dof: c.dof,
                    amplitude: c.amplitude,
                    omega: c.omega,
                    phase: c.phase,
                })
                .collect();
            Ok(PreparedMotion {
                source: Box::new(SineMotion::new(comps, AngleSequence::Xyz)?),
                notices: vec![],
                description: format!("{} sine components", s.len()),
            })
        }
        MotionSpec::Sweep {
            dof,
            amplitude,
            omega_start,
            omega_end,
        } => Ok(PreparedMotion {
            source: Box::new(SweepMotion::new(
                *dof,
                *amplitude,
                *omega_start,
                *omega_end,
                case.run.duration,
                AngleSequence::Xyz,
            )?),
            notices: vec![],
            description: format!(
                "linear sweep of {} from {omega_start} to {omega_end} rad/s",
                dof.name()
            ),
        }),
        MotionSpec::File {
            path,
            degrees,
            sequence,
        } => {
            let record = shipmotion::motion::file::read_motion_file(
                path,
                if *degrees {
                    shipmotion::motion::file::AngleUnits::Deg
                } else {
                    shipmotion::motion::file::AngleUnits::Rad
                },
                *sequence,
            )?;
            let mut notices = vec![];
            match record.derivatives {
                DerivativeOrigin::Spline => notices.push(format!(
                    "{}: no derivative columns; velocities and accelerations obtained by cubic-spline differentiation",
                    path.display()
                )),
                DerivativeOrigin::SplineFromVelocities => notices.push(format!(
                    "{}: no acceleration columns; accelerations obtained by cubic-spline differentiation of the velocities",
                    path.display()
                )),
                _ => {}
            }
            let n = record.samples.len();
            let source = shipmotion::motion::tabulated::TabulatedMotion::new(&record)?;
            Ok(PreparedMotion {
                source: Box::new(source),
                notices,
                description: format!("motion file {} ({n} samples)", path.display()),
            })
        }
        MotionSpec::Generate(g) => crate::seaway::generated_motion(g, case),
    }
}

/// The output time grid of a case against its motion source: `(t0, n)` with
/// samples `t0 + i dt`, `i = 0..=n`.
pub fn time_grid(case: &Case, source: &dyn MotionSource) -> Result<(f64, usize)> {
    let (lo, hi) = source.time_span();
    let t0 = case
        .run
        .start
        .unwrap_or(if lo.is_finite() { lo } else { 0.0 });
    let n = case.run.steps();
    let t_end = t0 + n as f64 * case.run.dt;
    let tol = 1e-9 * (1.0 + t_end.abs());
    if t0 < lo - tol || t_end > hi + tol {
        return Err(Error::Config {
            path: case.path.clone(),
            message: format!(
                "the run covers t = {t0} .. {t_end} s but the motion covers only {lo} .. {hi} s \
                 (shorten run.duration or set run.start)"
            ),
        });
    }
    Ok((t0, n))
}

/// Run a case and write its output folder (`out` overrides `[run] output`).
pub fn run_case(case: &Case, out: Option<&Path>, progress: &dyn Progress) -> Result<RunOutcome> {
    let motion = prepare_motion(case)?;
    let target = out.map_or_else(|| case.run.output.clone(), Path::to_path_buf);
    let dir = OutputDir::create(&target)?;
    let (t0, n) = time_grid(case, motion.source.as_ref())?;
    let summary = match (&case.person, &case.load) {
        (
            Some(PersonSpec {
                model: PersonModel::Graham(block),
                ..
            }),
            None,
        ) => {
            let person = case.person.as_ref().expect("matched");
            run_graham(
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
        _ => crate::coupled_run::run_coupled(case, motion.source.as_ref(), t0, n, &dir, progress)?,
    };
    let summary = finish_summary(case, &motion, summary);
    write_json(&dir.file("summary.json"), &summary)?;
    let output = dir.commit()?;
    Ok(RunOutcome {
        output,
        summary,
        notices: motion.notices,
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
    s["station"] = json!({
        "position_m": case.station.position.to_array(),
        "beta_deg": case.station.beta.to_degrees(),
    });
    s
}

/// Column names of the person part of `timeseries.csv` (DESIGN.md).
pub const PERSON_COLUMNS: [&str; 13] = [
    "Fx",
    "Fy",
    "Fz",
    "Mx",
    "My",
    "Mz",
    "slide",
    "tip_frontal",
    "tip_sagittal",
    "yaw",
    "cop_x",
    "cop_y",
    "footprint_margin",
];

/// Append the person part of a row: reaction, indices, CoP, margin (0 when
/// no footprint is given).
pub fn person_row(row: &mut Vec<f64>, r: &Reaction, ix: &Indices) {
    row.extend_from_slice(&r.to_array());
    row.extend_from_slice(&[
        ix.slide,
        ix.tip_frontal,
        ix.tip_sagittal,
        ix.yaw,
        ix.cop_x,
        ix.cop_y,
        ix.footprint_margin.unwrap_or(0.0),
    ]);
}

/// The event detector of a person: its thresholds and the case's merging gap.
pub fn detector(person: &PersonSpec, min_gap: f64) -> Result<EventDetector> {
    Ok(EventDetector::new(EventConfig {
        thresholds: person.thresholds,
        min_gap,
        total_modes: ModeSet::ALL,
    })?)
}

#[allow(clippy::too_many_arguments)]
fn run_graham(
    case: &Case,
    person: &PersonSpec,
    block: &GrahamBlock,
    source: &dyn MotionSource,
    t0: f64,
    n: usize,
    dir: &OutputDir,
    progress: &dyn Progress,
) -> Result<serde_json::Value> {
    let mut columns = vec!["t".to_string()];
    columns.extend(PERSON_COLUMNS.iter().map(|s| s.to_string()));
    let mut csv = CsvStream::create(&dir.file("timeseries.csv"), columns)?;
    let mut detector = detector(person, case.events.min_gap)?;
    let seq = source.sequence();
    let mut row = Vec::with_capacity(PERSON_COLUMNS.len() + 1);
    let every = (n / 100).max(1);
    for i in 0..=n {
        let t = t0 + i as f64 * case.run.dt;
        let ship = ShipState::from_sample(&source.sample(t), seq);
        let st = ship.station(&case.station);
        let r = block.reaction(&st, person.external_force.as_ref());
        let ix =
            Indices::compute(&r, IndexScale::raw(), person.footprint.as_ref()).map_err(|e| {
                Error::NonFinite {
                    quantity: e.to_string(),
                    t,
                }
            })?;
        detector.push(t, &ModeSample::from_indices(&ix, false))?;
        row.clear();
        row.push(t);
        person_row(&mut row, &r, &ix);
        csv.row(&row)?;
        if i.is_multiple_of(every) {
            progress.update(i as f64 / n.max(1) as f64);
        }
    }
    csv.finish()?;
    let log = detector.finish()?;
    write_events(&dir.file("events.csv"), &log.events)?;
    Ok(events_summary(&log, &person.thresholds))
}

/// Write `events.csv`: one row per MII.
pub fn write_events(path: &Path, events: &[MiiEvent]) -> Result<()> {
    let mut csv = CsvStream::create(
        path,
        ["start", "end", "mode", "peak"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
    )?;
    for e in events {
        csv.text_row(&[
            format!("{}", e.start),
            format!("{}", e.end),
            e.mode.name().to_string(),
            format!("{}", e.peak),
        ])?;
    }
    csv.finish()
}

/// Counts, rates per minute (with 95% intervals) and maxima as JSON.
pub fn events_summary(
    log: &EventLog,
    thresholds: &criteria::thresholds::Thresholds,
) -> serde_json::Value {
    let summary = log.summary();
    let mut by_mode = serde_json::Map::new();
    for (mode, rate) in &summary.by_mode {
        by_mode.insert(mode.name().to_string(), json!(rate));
    }
    json!({
        "duration_s": summary.duration_s,
        "samples": log.samples,
        "mii_per_min": by_mode,
        "mii_total": summary.total,
        "total_events": log.total.len(),
        "maxima": summary.maxima,
        "thresholds": thresholds,
    })
}
