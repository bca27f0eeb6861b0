//! `mii run` for the dynamic models (the seed's DEPSM): a Graham or pendulum
//! person, a slung load or a cart, and the link between them, through
//! [`crate::models::coupled::CoupledRun`]; rows are streamed to
//! `timeseries.csv` as the run goes.

use super::files::{PERSON_COLUMNS, events_summary, person_row, write_events};
use super::record::RunRecord;
use super::{Progress, Ran};
use crate::case::Case;
use crate::detect::PersonEvents;
use crate::error::{Error, Result};
use crate::models::coupled::{CoupledConfig, CoupledRun, CouplingScheme, Row, Sink};
use crate::models::stepper::Event;
use crate::outdir::{OutputDir, csv_stream};
use crate::spec::person::person_config;
use serde_json::json;
use shipmotion::motion::MotionSource;

/// The coupled configuration of a case.
pub fn coupled_config(case: &Case, t0: f64) -> CoupledConfig {
    let person = case
        .person
        .as_ref()
        .map(|p| person_config(p, case.station, case.link.as_ref().map(|l| l.person_point)));
    CoupledConfig {
        start: t0,
        duration: case.run.steps() as f64 * case.run.dt,
        dt: case.run.dt,
        scheme: case.run.coupling,
        integrator: case.run.integrator,
        on_fall: case.fall_action(),
        person,
        load: case.load.clone(),
        link: case.link.as_ref().map(|l| l.config),
    }
}

struct CsvSink<'a> {
    csv: reports::CsvStream,
    row: Vec<f64>,
    events: Option<PersonEvents<'a>>,
    model_events: usize,
    n: usize,
    total: usize,
    progress: &'a dyn Progress,
    record: Option<RunRecord<'a>>,
}

impl Sink for CsvSink<'_> {
    fn row(&mut self, r: &Row) -> Result<()> {
        self.row.clear();
        self.row.push(r.t);
        if let (Some(ev), Some(out)) = (self.events.as_mut(), &r.person) {
            let ix = ev.sample(r.t, &out.reaction)?;
            person_row(&mut self.row, &out.reaction, &ix);
            self.row.extend_from_slice(out.channels.values());
        }
        if let Some(out) = &r.load {
            self.row.extend_from_slice(&out.reaction.to_array());
            self.row.extend_from_slice(out.channels.values());
        }
        if let Some(l) = &r.link {
            self.row.push(l.tension);
        }
        self.csv.row(&self.row)?;
        if let Some(rec) = self.record.as_mut() {
            rec.push(r.t, &self.row[1..]);
        }
        self.n += 1;
        if self.n.is_multiple_of((self.total / 100).max(1)) {
            self.progress
                .update(self.n as f64 / self.total.max(1) as f64);
        }
        Ok(())
    }

    fn event(&mut self, e: &Event) -> Result<()> {
        self.model_events += 1;
        if let Some(ev) = self.events.as_mut() {
            ev.event(e);
        }
        Ok(())
    }
}

/// Run a case with a dynamic person, a load or a link.
pub fn run_coupled<'a>(
    case: &'a Case,
    source: &'a dyn MotionSource,
    t0: f64,
    n: usize,
    dir: &OutputDir,
    progress: &'a dyn Progress,
) -> Result<Ran<'a>> {
    let config = coupled_config(case, t0);
    let mut run = CoupledRun::new(&config, source).map_err(|e| match e {
        // A model's own check: name the case file (and the step, when the
        // step is what the model cannot take).
        Error::InvalidModel { field, message } => {
            let hint = if message.contains("dt") {
                " (run.dt of the case)"
            } else {
                ""
            };
            Error::config(&case.path, format!("{field}: {message}{hint}"))
        }
        other => other,
    })?;
    let mut columns = vec!["t".to_string()];
    let (has_person, has_load, has_link) = run.has();
    if has_person {
        columns.extend(PERSON_COLUMNS.iter().map(|s| s.to_string()));
        columns.extend(run.person_channels().iter().map(|s| s.to_string()));
    }
    if has_load {
        columns.extend(
            [
                "load_Fx", "load_Fy", "load_Fz", "load_Mx", "load_My", "load_Mz",
            ]
            .map(String::from),
        );
        columns.extend(run.load_channels().iter().map(|s| s.to_string()));
    }
    if has_link {
        columns.push("link_force".into());
    }
    let person = case.person.as_ref();
    let record = case
        .run
        .report
        .then(|| RunRecord::new(case, source, n + 1, &columns[1..]));
    let mut sink = CsvSink {
        record,
        csv: csv_stream(&dir.file("timeseries.csv"), columns)?,
        row: Vec::with_capacity(64),
        events: person
            .map(|p| PersonEvents::new(p.thresholds, p.footprint.as_ref(), case.events.min_gap))
            .transpose()?,
        model_events: 0,
        n: 0,
        total: n + 1,
        progress,
    };
    let summary = run.run(&mut sink)?;
    let CsvSink {
        csv,
        events,
        model_events,
        record,
        ..
    } = sink;
    csv.finish()?;
    let (log, falls) = match events {
        Some(ev) => {
            let (log, falls) = ev.finish()?;
            (Some(log), falls)
        }
        None => (None, vec![]),
    };
    let (mut out, mii_events) = match (log, person) {
        (Some(log), Some(p)) => {
            write_events(&dir.file("events.csv"), &log.events)?;
            (events_summary(&log, &p.thresholds), log.events)
        }
        _ => {
            write_events(&dir.file("events.csv"), &[])?;
            (json!({ "duration_s": summary.end_time - t0 }), vec![])
        }
    };
    out["model"] = json!({
        "steps": summary.steps,
        "end_time_s": summary.end_time,
        "ended_by": format!("{:?}", summary.ended_by),
        "falls": falls.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
        "model_events": model_events,
        "max_link_force_n": summary.max_link_force,
        "coupling": match config.scheme {
            CouplingScheme::StageForce => "stage: link force re-evaluated in every integrator stage (one ODE for the coupled system)",
            CouplingScheme::HeldForce => "held: link force computed at the start of each step and held over it (exchange once per step)",
        },
        "integrator": format!("{:?}", config.integrator),
    });
    Ok(Ran {
        summary: out,
        events: mii_events,
        record,
    })
}
