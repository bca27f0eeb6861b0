//! `mii calibrate`: tune a Graham person's MII thresholds against sea-trial
//! observations (the trials file is described in docs/formats.md, "Trials
//! file (`mii calibrate`)"). Reading and resolving the trials file, the
//! index series of every run and station, the fit
//! ([`criteria::calibration::Trials::calibrate`]) and the output files:
//! calibration.json, calibration.csv, tuned-person.toml, the plots
//! ([`figures`]), report.html ([`report`]) and, with `--study`, the
//! operability of each person of a study ([`compare`]).

pub mod compare;
pub mod figures;
pub mod raw;
pub mod report;

use crate::error::{Error, Result};
use crate::models::graham::GrahamBlock;
use crate::outdir::{OutputDir, csv_stream, write_json};
use crate::spec::person::{PersonModel, resolve_person};
use crate::spec::{Defaults, explain_toml_error, finite, read_input};
use criteria::calibration::{
    Calibration, CalibrationSpec, Interval, StationIndices, TrialRun, Trials, parse_events,
    widen_for_index_error,
};
use criteria::events::Mode;
use criteria::indices::{IndexScale, Indices};
use criteria::thresholds::Thresholds;
use raw::RawTrials;
use rayon::prelude::*;
use serde_json::{Value, json};
use shipmotion::frames::ShVec;
use shipmotion::kinematics::{AngleSequence, ShipState, StationFrame};
use shipmotion::motion::mru::{FilterSpec, read_mru_file};
use shipmotion::motion::{AngleUnits, MotionSource, TabulatedMotion, read_motion_file};
use std::path::{Path, PathBuf};

/// The four fitted index modes, in the order of the JSON output.
const MODES: [Mode; 4] = [Mode::Slide, Mode::TipFrontal, Mode::TipSagittal, Mode::Yaw];

/// A resolved trials file.
#[derive(Debug)]
pub struct TrialsFile {
    /// The file read.
    pub path: PathBuf,
    /// Its text (shown in report.html).
    pub text: String,
    /// Its title.
    pub title: Option<String>,
    /// The thresholds to tune.
    pub fit: Vec<Mode>,
    /// The person's block.
    pub block: GrahamBlock,
    /// The person's (default) thresholds.
    pub thresholds: Thresholds,
    /// The person's CG height above the deck, m.
    pub cg_height: f64,
    /// The filter for motion-sensor channels.
    pub filter: Option<FilterSpec>,
    /// Station names and frames.
    pub stations: Vec<(String, StationFrame)>,
    /// Runs: name, motion, events path.
    pub runs: Vec<(String, RunMotion, PathBuf)>,
}

/// A run's motion source.
#[derive(Debug, Clone)]
pub enum RunMotion {
    /// A motion file of G (radians, XYZ).
    File(PathBuf),
    /// A motion-sensor CSV at `position` (SH from G, m).
    Mru {
        /// The CSV.
        path: PathBuf,
        /// The sensor position, m.
        position: [f64; 3],
    },
}

/// What `mii calibrate` did.
#[derive(Debug)]
pub struct Outcome {
    /// The output folder written.
    pub output: PathBuf,
    /// The calibration.json value.
    pub summary: Value,
}

fn mode_name(m: Mode) -> &'static str {
    m.name()
}

fn threshold_of(t: &Thresholds, m: Mode) -> f64 {
    match m {
        Mode::Slide => t.slide,
        Mode::TipFrontal => t.tip_frontal,
        Mode::TipSagittal => t.tip_sagittal,
        _ => t.yaw,
    }
}

/// Read and resolve a trials file.
pub fn load(path: &Path) -> Result<TrialsFile> {
    let text = read_input(path)?;
    let raw: RawTrials =
        toml::from_str(&text).map_err(|e| Error::config(path, explain_toml_error(&e)))?;
    let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    if raw.person.model != "graham" {
        return Err(Error::config(
            path,
            format!(
                "person.model = {:?}: mii calibrate supports the Graham block only \
                 (model = \"graham\"); the pendulum is not calibrated yet",
                raw.person.model
            ),
        ));
    }
    let mut defaults = Defaults::default();
    let person = resolve_person(&raw.person, path, "person", &mut defaults)?;
    let PersonModel::Graham(block) = person.model else {
        return Err(Error::config(
            path,
            "person: mii calibrate supports the Graham block only",
        ));
    };
    let cg_height = block.cg.raw()[2];
    if raw.fit.is_empty() {
        return Err(Error::config(
            path,
            "fit = []: name at least one threshold to tune (slide, tip_frontal, tip_sagittal, yaw)",
        ));
    }
    let mut fit = Vec::new();
    for f in &raw.fit {
        match MODES.iter().find(|m| m.name() == f.as_str()) {
            Some(m) if !fit.contains(m) => fit.push(*m),
            Some(_) => return Err(Error::config(path, format!("fit: `{f}` given twice"))),
            None => {
                return Err(Error::config(
                    path,
                    format!(
                        "fit: unknown threshold `{f}`; expected slide, tip_frontal, tip_sagittal or yaw"
                    ),
                ));
            }
        }
    }
    let filter = match &raw.filter {
        Some(f) => {
            if f.order == 0 || !f.cutoff_hz.is_finite() || f.cutoff_hz <= 0.0 {
                return Err(Error::config(
                    path,
                    format!(
                        "filter: order = {}, cutoff_hz = {}: expected an order >= 1 and a positive cutoff",
                        f.order, f.cutoff_hz
                    ),
                ));
            }
            Some(FilterSpec {
                order: f.order,
                cutoff_hz: f.cutoff_hz,
            })
        }
        None => None,
    };
    if raw.stations.is_empty() {
        return Err(Error::config(
            path,
            "no [[stations]]: name where the observed crew stood",
        ));
    }
    let mut stations: Vec<(String, StationFrame)> = Vec::new();
    for (i, s) in raw.stations.iter().enumerate() {
        let field = format!("stations[{i}]");
        finite(path, &format!("{field}.position"), &s.position)?;
        finite(path, &format!("{field}.beta_deg"), &[s.beta_deg])?;
        if stations.iter().any(|(n, _)| *n == s.name) {
            return Err(Error::config(
                path,
                format!("{field}.name = {:?}: given twice", s.name),
            ));
        }
        stations.push((
            s.name.clone(),
            StationFrame::new(ShVec::from_array(s.position), s.beta_deg.to_radians()),
        ));
    }
    if raw.runs.is_empty() {
        return Err(Error::config(path, "no [[runs]]"));
    }
    let mut runs = Vec::new();
    for (i, r) in raw.runs.iter().enumerate() {
        let field = format!("runs[{i}].motion");
        let motion = match (&r.motion.file, &r.motion.mru, r.motion.position) {
            (Some(f), None, None) => RunMotion::File(base.join(f)),
            (None, Some(m), Some(p)) => {
                finite(path, &format!("{field}.position"), &p)?;
                RunMotion::Mru {
                    path: base.join(m),
                    position: p,
                }
            }
            (None, Some(_), None) => {
                return Err(Error::config(
                    path,
                    format!(
                        "{field}: a motion sensor needs its position = [x, y, z] (SH from G, m)"
                    ),
                ));
            }
            _ => {
                return Err(Error::config(
                    path,
                    format!(
                        "{field}: expected {{ file = \"...\" }} (a motion file of G) or \
                         {{ mru = \"...\", position = [x, y, z] }} (a motion sensor)"
                    ),
                ));
            }
        };
        runs.push((r.name.clone(), motion, base.join(&r.events)));
    }
    Ok(TrialsFile {
        path: path.to_path_buf(),
        text,
        title: raw.title,
        fit,
        block,
        thresholds: person.thresholds,
        cg_height,
        filter,
        stations,
        runs,
    })
}

/// The four index series of `block` at `station` over the ship states.
fn station_indices(
    name: &str,
    block: &GrahamBlock,
    station: &StationFrame,
    states: &[(f64, ShipState)],
) -> Result<StationIndices> {
    let n = states.len();
    let mut s = StationIndices {
        station: name.to_string(),
        t: Vec::with_capacity(n),
        slide: Vec::with_capacity(n),
        tip_frontal: Vec::with_capacity(n),
        tip_sagittal: Vec::with_capacity(n),
        yaw: Vec::with_capacity(n),
    };
    for (t, ship) in states {
        let st = ship.station(station);
        let r = block.reaction(&st, None);
        let ix = Indices::compute(&r, IndexScale::raw(), None).map_err(|e| Error::NonFinite {
            quantity: format!("indices at station `{name}`: {e}"),
            t: *t,
        })?;
        s.t.push(*t);
        s.slide.push(ix.slide);
        s.tip_frontal.push(ix.tip_frontal);
        s.tip_sagittal.push(ix.tip_sagittal);
        s.yaw.push(ix.yaw);
    }
    Ok(s)
}

/// A run's ship states, the filter that ran (if any) and, for a filtered
/// motion sensor, the states of its noise twin
/// ([`shipmotion::motion::mru::MruRecord::noise_twin`]).
type RunStates = (Vec<(f64, ShipState)>, Value, Option<Vec<(f64, ShipState)>>);

/// The seed of run `k`'s noise twin (fixed: the same inputs give the same
/// outputs).
fn twin_seed(k: usize) -> u64 {
    0x6d69_6963_616c_0000 + k as u64
}

/// The ship states of run `k`, the filter that ran and the noise twin's
/// states (see [`RunStates`]).
fn run_states(tf: &TrialsFile, k: usize, motion: &RunMotion) -> Result<RunStates> {
    match motion {
        RunMotion::File(p) => {
            let record = read_motion_file(p, AngleUnits::Rad, AngleSequence::Xyz)?;
            let source = TabulatedMotion::new(&record)?;
            let seq = source.sequence();
            let states = record
                .samples
                .iter()
                .map(|s| (s.t, ShipState::from_sample(&source.sample(s.t), seq)))
                .collect();
            Ok((states, Value::Null, None))
        }
        RunMotion::Mru { path, position } => {
            let rec = read_mru_file(path)?;
            let at = ShVec::from_array(*position);
            let m = rec
                .rebuild(at, tf.filter)
                .map_err(|e| Error::config(path, e.to_string()))?;
            let twin = match tf.filter {
                Some(spec) => {
                    let t = rec
                        .noise_twin(spec, twin_seed(k))
                        .and_then(|r| r.rebuild(at, Some(spec)))
                        .map_err(|e| Error::config(path, e.to_string()))?;
                    Some(rec.t.iter().copied().zip(t.ship).collect())
                }
                None => None,
            };
            let states = rec.t.iter().copied().zip(m.ship).collect();
            Ok((states, m.filter.map_or(Value::Null, Value::String), twin))
        }
    }
}

/// Sums of squared differences between the index series of a run and of
/// its noise twin, and their count, per mode (order of [`MODES`]).
#[derive(Debug, Default, Clone, Copy)]
struct IndexNoise {
    sum_sq: [f64; 4],
    count: usize,
}

impl IndexNoise {
    fn add(&mut self, a: &StationIndices, b: &StationIndices) {
        let pairs = [
            (&a.slide, &b.slide),
            (&a.tip_frontal, &b.tip_frontal),
            (&a.tip_sagittal, &b.tip_sagittal),
            (&a.yaw, &b.yaw),
        ];
        for (k, (x, y)) in pairs.iter().enumerate() {
            self.sum_sq[k] += x
                .iter()
                .zip(y.iter())
                .map(|(p, q)| (p - q) * (p - q))
                .sum::<f64>();
        }
        self.count += a.t.len();
    }

    fn merge(&mut self, o: &IndexNoise) {
        for k in 0..4 {
            self.sum_sq[k] += o.sum_sq[k];
        }
        self.count += o.count;
    }

    /// Root-mean-square difference of mode `m`, `None` without a twin.
    fn sd(&self, m: Mode) -> Option<f64> {
        let k = MODES.iter().position(|x| *x == m)?;
        (self.count > 0).then(|| (self.sum_sq[k] / self.count as f64).sqrt())
    }
}

fn interval_json(i: &Interval) -> Value {
    json!({"estimate": i.estimate, "ci95_low": i.ci95_low, "ci95_high": i.ci95_high})
}

/// Calibrate the trials in `path`, writing into `out` (default: the
/// folder `calibration` beside the trials file); with `study`, also run
/// that study (its persons side by side) into `out/study` and add each
/// person's operability to calibration.json (`comparison`), to
/// comparison.csv and to report.html.
pub fn calibrate(
    path: &Path,
    out: Option<&Path>,
    force: bool,
    study: Option<&Path>,
) -> Result<Outcome> {
    let tf = load(path)?;
    // Runs in parallel (each reads its files and rebuilds its states);
    // collected in file order, so the outputs do not depend on threads.
    let per_run: Vec<Result<(TrialRun, Value, IndexNoise)>> = tf
        .runs
        .par_iter()
        .enumerate()
        .map(|(k, (name, motion, events_path))| {
            let (states, filter, twin) = run_states(&tf, k, motion)
                .map_err(|e| Error::config(path, format!("runs[{name}].motion: {e}")))?;
            let text = read_input(events_path)
                .map_err(|e| Error::config(path, format!("runs[{name}].events: {e}")))?;
            let label = events_path.display().to_string();
            let events = parse_events(&text, &label)?;
            let stations = tf
                .stations
                .iter()
                .map(|(n, f)| station_indices(n, &tf.block, f, &states))
                .collect::<Result<Vec<_>>>()?;
            let mut noise = IndexNoise::default();
            if let Some(twin) = &twin {
                for ((n, f), s) in tf.stations.iter().zip(&stations) {
                    noise.add(s, &station_indices(n, &tf.block, f, twin)?);
                }
            }
            let run = TrialRun {
                name: name.clone(),
                events_path: label,
                events,
                stations,
            };
            Ok((run, json!({"run": name, "filter": filter}), noise))
        })
        .collect();
    let mut runs = Vec::new();
    let mut filters = Vec::new();
    let mut noise = IndexNoise::default();
    for r in per_run {
        let (run, filter, n) = r?;
        runs.push(run);
        filters.push(filter);
        noise.merge(&n);
    }
    let trials = Trials::new(runs)?;
    let cal = trials.calibrate(&CalibrationSpec::new(tf.fit.clone(), tf.thresholds))?;
    let index_sd: Vec<(Mode, f64)> = MODES
        .iter()
        .filter_map(|m| noise.sd(*m).map(|s| (*m, s)))
        .collect();
    let published = IndexScale::over_height(tf.cg_height)
        .and_then(|over| Thresholds::graham().rescaled(over, IndexScale::raw()))?;
    let mut summary = summary_json(&tf, &trials, &cal, &published, filters, &index_sd);
    let tuned_units = trials.unit_episodes(&cal.tuned);
    let default_units = trials.unit_episodes(&tf.thresholds);
    let figs = figures::figures(
        &cal,
        &tf.thresholds,
        &published,
        &tuned_units,
        &default_units,
    )?;
    let tables = report::tables(&summary, &cal)?;
    let target = match out {
        Some(o) => o.to_path_buf(),
        None => path.parent().unwrap_or(Path::new(".")).join("calibration"),
    };
    let dir = OutputDir::create(&target, force)?;
    let comparison = match study {
        Some(s) => {
            let rows = compare::run_comparison(s, &dir.file("study"))?;
            summary["comparison"] = compare::comparison_json(s, &rows);
            let table = compare::comparison_table(&rows)?;
            table.write_csv(&dir.file("comparison.csv"))?;
            Some((table, s.display().to_string()))
        }
        None => None,
    };
    write_json(&dir.file("calibration.json"), &summary)?;
    let written = figures::write_figures(&figs, dir.path())?;
    report::write_report(
        &report::Page {
            summary: &summary,
            trials_text: &tf.text,
            figures: &written,
            comparison: comparison.as_ref().map(|(t, s)| (t, s.as_str())),
        },
        &tables,
        &dir.file("report.html"),
    )?;
    let mut csv = csv_stream(
        &dir.file("calibration.csv"),
        [
            "name",
            "station",
            "mode",
            "observed",
            "predicted_default",
            "predicted_tuned",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    )?;
    for r in summary["runs"].as_array().into_iter().flatten() {
        let f = |k: &str| match &r[k] {
            Value::String(s) => s.clone(),
            v => v.to_string(),
        };
        csv.text_row(&[
            f("name"),
            f("station"),
            f("mode"),
            f("observed"),
            f("predicted_default"),
            f("predicted_tuned"),
        ])?;
    }
    csv.finish()?;
    crate::outdir::write_atomic(
        &dir.file("tuned-person.toml"),
        tuned_person_toml(&tf, &cal.tuned).as_bytes(),
    )?;
    let output = dir.commit("mii calibrate")?;
    Ok(Outcome { output, summary })
}

/// calibration.json. `index_sd`: per mode, the index error estimated from
/// the motion sensors' noise twins (empty without a filtered sensor); the
/// fitted thresholds' intervals are widened for it
/// ([`criteria::calibration::widen_for_index_error`]), the likelihood's own
/// interval kept beside them.
fn summary_json(
    tf: &TrialsFile,
    trials: &Trials,
    cal: &Calibration,
    published: &Thresholds,
    filters: Vec<Value>,
    index_sd: &[(Mode, f64)],
) -> Value {
    let mut thresholds = serde_json::Map::new();
    let mut notes = cal.notes.clone();
    if !index_sd.is_empty() {
        notes.push(
            "motion sensors: each fitted threshold's ci95 is the profile-likelihood interval \
             (likelihood_ci95) widened for the index error the sensor noise leaves after \
             filtering (index_error_sd: rms difference from a second, synthetic measurement \
             with the noise estimated from what the filter removed), half-widths added in \
             quadrature"
                .to_string(),
        );
    }
    for m in MODES {
        let fitted = cal.fitted.iter().find(|f| f.mode == m);
        let sd = index_sd.iter().find(|x| x.0 == m).map(|x| x.1);
        let (lo, hi) = fitted.map_or((None, None), |f| match sd {
            Some(sd) => {
                let (l, h) = widen_for_index_error(f.estimate, f.ci95_low, f.ci95_high, sd);
                (Some(l), h)
            }
            None => (Some(f.ci95_low), f.ci95_high),
        });
        thresholds.insert(
            mode_name(m).to_string(),
            json!({
                "fitted": fitted.is_some(),
                "estimate": threshold_of(&cal.tuned, m),
                "ci95_low": lo,
                "ci95_high": hi,
                "likelihood_ci95": fitted.map(|f| json!({"low": f.ci95_low, "high": f.ci95_high})),
                "index_error_sd": sd,
                "default": threshold_of(&tf.thresholds, m),
                "published": {
                    "value": threshold_of(published, m),
                    "source": format!(
                        "Graham's preset (mu = 0.7, l/h = 0.25 lateral, 0.17 longitudinal; \
                         yaw = mu l/h lateral), rescaled to the person's CG height h = {} m",
                        tf.cg_height
                    ),
                },
            }),
        );
    }
    let count = |t: &Thresholds| trials.episode_counts(t);
    let def = count(&tf.thresholds);
    let tun = count(&cal.tuned);
    let rows: Vec<Value> = def
        .iter()
        .zip(&tun)
        .map(|((run, st, mode, nd), (_, _, _, nt))| {
            let observed: u64 = cal
                .counts
                .iter()
                .filter(|c| c.run == *run && c.station == *st && c.kind.name() == mode.name())
                .map(|c| c.observed)
                .sum();
            json!({
                "name": run, "station": st, "mode": mode.name(),
                "observed": observed, "predicted_default": nd, "predicted_tuned": nt,
            })
        })
        .collect();
    json!({
        "writer": "mii calibrate",
        "trials": tf.path.display().to_string(),
        "title": tf.title,
        "fit": tf.fit.iter().map(|m| m.name()).collect::<Vec<_>>(),
        "thresholds": thresholds,
        "detection_probability": interval_json(&cal.detection_probability),
        "timing_sd_s": interval_json(&cal.timing_sd_s),
        "false_events_per_min": interval_json(&cal.false_events_per_min),
        "label_probability": interval_json(&cal.label_probability),
        "log_likelihood": cal.log_likelihood,
        "events": cal.events,
        "observed_minutes": cal.observed_minutes,
        "goodness_of_fit": {
            "deviance": cal.goodness_of_fit.deviance,
            "dof": cal.goodness_of_fit.dof,
            "p_value": cal.goodness_of_fit.p_value,
            "statement": cal.goodness_of_fit.statement,
        },
        "filter": filters,
        "notes": notes,
        "runs": rows,
    })
}

/// A `[[persons]]` block with the tuned thresholds, ready to paste into a study.
fn tuned_person_toml(tf: &TrialsFile, t: &Thresholds) -> String {
    let name = tf
        .path
        .file_stem()
        .map_or("trials".to_string(), |s| s.to_string_lossy().into_owned());
    let b = &tf.block;
    let i = b.inertia;
    let cg = b.cg.raw();
    format!(
        "# Tuned by mii calibrate from {path}\n[[persons]]\nname = \"tuned-{name}\"\n\
         model = \"graham\"\nmass = {m:?}\ninertia = [[{:?}, {:?}, {:?}], [{:?}, {:?}, {:?}], [{:?}, {:?}, {:?}]]\n\
         cg = [{:?}, {:?}, {:?}]\ngravity = {g:?}\n\
         thresholds = {{ slide = {:?}, tip_frontal = {:?}, tip_sagittal = {:?}, yaw = {:?} }}\n",
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 0)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 0)],
        i[(2, 1)],
        i[(2, 2)],
        cg[0],
        cg[1],
        cg[2],
        t.slide,
        t.tip_frontal,
        t.tip_sagittal,
        t.yaw,
        path = tf.path.display(),
        m = b.mass,
        g = b.gravity,
    )
}
