//! The outputs of a sweep: `cases.csv` (streamed) and `cases.parquet`,
//! `operability.csv`, `summary.json`, polar plots and `report.html`, all in
//! an output folder that appears only when everything succeeded.

use super::matrix::{self, CaseKey};
use super::{CASE_MODES, CaseResult, SweepOptions, run_blocks};
use crate::cli::{SweepArgs, progress_bar};
use crate::error::{Error, Result};
use crate::output::{OutputDir, write_json};
use crate::study::Study;
use criteria::operability::{
    HsLimit, RatioModel, SeaStateOutcome, Weights, limiting_hs_interpolated, limiting_sea_state,
    operability_index, percent_time_operable,
};
use criteria::sets::Quantity;
use reports::{
    Colormap, ColumnKind, ColumnSpec, CsvAppender, PolarPlot, PolarSpec, PolarValues, ReportPage,
    SummaryItem, Table, TableBuilder, TableSchema, Value, csv_to_parquet,
};
use serde_json::json;
use std::fs::File;
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The schema of `cases.csv` / `cases.parquet`.
pub fn case_schema() -> Result<TableSchema> {
    use ColumnKind::*;
    let mut cols = vec![
        ColumnSpec::new("case_id", Str),
        ColumnSpec::new("condition_id", Str),
        ColumnSpec::new("sea_state", Str),
        ColumnSpec::new("hs_m", F64),
        ColumnSpec::new("tp_s", F64),
        ColumnSpec::new("probability", F64),
        ColumnSpec::new("heading_deg", F64),
        ColumnSpec::new("speed_kn", F64),
        ColumnSpec::new("station", Str),
        ColumnSpec::new("person", Str),
        ColumnSpec::new("footprint", Str),
        ColumnSpec::new("load", Str),
        ColumnSpec::new("method", Str),
        ColumnSpec::new("seed", U64),
    ];
    for m in CASE_MODES {
        cols.push(ColumnSpec::nullable(
            format!("mii_per_min_{}", m.name()),
            F64,
        ));
    }
    cols.extend([
        ColumnSpec::nullable("mii_per_min_total", F64),
        ColumnSpec::nullable("spectral_mii_per_min_total", F64),
        ColumnSpec::nullable("time_mii_per_min_total", F64),
        ColumnSpec::nullable("time_mii_ci95_low", F64),
        ColumnSpec::nullable("time_mii_ci95_high", F64),
        ColumnSpec::nullable("time_mii_events", U64),
        ColumnSpec::new("roll_rms_deg", F64),
        ColumnSpec::new("pitch_rms_deg", F64),
        ColumnSpec::new("vertical_acc_rms_m_s2", F64),
        ColumnSpec::new("lateral_acc_rms_m_s2", F64),
        ColumnSpec::new("longitudinal_acc_rms_m_s2", F64),
        ColumnSpec::nullable("msi_percent", F64),
        ColumnSpec::new("pass", Bool),
        ColumnSpec::nullable("limiting_criterion", Str),
        ColumnSpec::nullable("worst_ratio", F64),
        ColumnSpec::new("rao_fidelity", Str),
        ColumnSpec::nullable("error", Str),
    ]);
    Ok(TableSchema::new(cols)?)
}

fn opt(v: Option<f64>) -> Value<'static> {
    v.map_or(Value::Null, Value::F64)
}

/// Write one case row.
fn append_case(out: &mut CsvAppender, study: &Study, r: &CaseResult) -> Result<()> {
    let c = matrix::condition(study, r.condition);
    let k = r.key.expect("cases carry keys");
    let sea = &study.conditions[c.sea];
    let id = matrix::case_id(study, &c, &k);
    let cid = matrix::condition_id(study, &c);
    let seed = matrix::condition_seed(study, &c, 0);
    let primary = r.primary();
    let worst = r.evaluation.worst();
    let failed = r.error.is_some();
    let fidelity = study.rao(c.speed).fidelity().label();
    let mut row: Vec<Value<'_>> = vec![
        Value::Str(&id),
        Value::Str(&cid),
        Value::Str(&sea.label),
        Value::F64(sea.hs),
        Value::F64(sea.tp),
        Value::F64(sea.probability),
        Value::F64(study.headings_deg[c.heading]),
        Value::F64(study.speeds_kn[c.speed]),
        Value::Str(&study.stations[k.station].name),
        Value::Str(&study.persons[k.person].name),
        Value::Str(&study.footprints[k.footprint].name),
        Value::Str(&study.loads[k.load].name),
        Value::Str(study.method.name()),
        Value::U64(seed),
    ];
    for m in 0..CASE_MODES.len() {
        row.push(opt(primary.and_then(|p| p.by_mode[m])));
    }
    let ci = r.time.as_ref().and_then(|t| t.ci95);
    row.extend([
        opt(primary.map(|p| p.total)),
        opt(r.spectral.as_ref().map(|s| s.total)),
        opt(r.time.as_ref().map(|s| s.total)),
        opt(ci.map(|c| c.0)),
        opt(ci.map(|c| c.1)),
        r.time
            .as_ref()
            .and_then(|t| t.events)
            .map_or(Value::Null, Value::U64),
        Value::F64(r.stats.roll_rms.to_degrees()),
        Value::F64(r.stats.pitch_rms.to_degrees()),
        Value::F64(r.stats.vertical_acc_rms),
        Value::F64(r.stats.lateral_acc_rms),
        Value::F64(r.longitudinal_acc_rms),
        opt(r.stats.msi_percent),
        Value::Bool(!failed && r.evaluation.all_pass()),
        worst.map_or(Value::Null, |w| Value::Str(&w.criterion)),
        opt(worst.map(|w| w.ratio)),
        Value::Str(fidelity),
        r.error.as_deref().map_or(Value::Null, Value::Str),
    ]);
    Ok(out.append_row(&row)?)
}

/// A finished sweep.
#[derive(Clone, Debug)]
pub struct SweepOutcome {
    /// The output folder.
    pub output: PathBuf,
    /// `summary.json`.
    pub summary: serde_json::Value,
    /// Cases written.
    pub cases: u64,
    /// Cases that failed.
    pub failed: u64,
}

/// The temporary file of the operability rows in the staging folder
/// (removed before the folder is committed).
const SPILL_NAME: &str = ".operability-groups.spill";

/// Rows of `operability.csv` shown in `report.html`.
const REPORT_ROWS: usize = 2000;

/// Run a study and write every output into `target`.
///
/// Memory does not grow with the number of cases: case rows stream to
/// `cases.csv` as conditions finish; each (case, speed, heading) group is
/// folded into its operability row as soon as its last sea condition is in
/// (the conditions are ordered with the sea condition innermost) and the
/// row goes to a temporary file of fixed-size records; `operability.csv`,
/// the operability indices of `summary.json` and the polars are then read
/// back from that file one case at a time, and `report.html` inlines the
/// polars from their SVG files one at a time.
pub fn run_study(
    study: &Study,
    target: &Path,
    opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepOutcome> {
    let started = Instant::now();
    let dir = OutputDir::create(target)?;
    let schema = case_schema()?;
    let csv_path = dir.file("cases.csv");
    let mut csv = CsvAppender::create(&csv_path, schema.clone())?;
    let mut fold = OperabilityFold::new(study, &dir.file(SPILL_NAME))?;
    let mut failed = 0u64;
    run_blocks(
        study,
        opts,
        |block| {
            for r in block {
                append_case(&mut csv, study, r)?;
                failed += u64::from(r.error.is_some());
                fold.push(r)?;
            }
            Ok(())
        },
        progress,
    )?;
    let cases = csv.finish()?;
    let mut groups = fold.finish()?;
    csv_to_parquet(&csv_path, &dir.file("cases.parquet"), &schema)?;
    let compute_s = started.elapsed().as_secs_f64();
    let op = write_operability(study, &mut groups, &dir.file("operability.csv"))?;
    let summary = summary_json(study, &groups.keys, &op.index, cases, failed, compute_s)?;
    write_json(&dir.file("summary.json"), &summary)?;
    let plots = if study.plots {
        draw_polars(study, &mut groups, &op.criteria, &dir.file("plots"))?
    } else {
        vec![]
    };
    groups.remove()?;
    write_report(
        study,
        &op.head,
        op.rows,
        &summary,
        &plots,
        &dir.file("report.html"),
    )?;
    let output = dir.commit()?;
    Ok(SweepOutcome {
        output,
        summary,
        cases,
        failed,
    })
}

/// A case's criterion ratios as (index into the study's criteria, ratio):
/// kept per case until its (case, speed, heading) group is folded, so compact.
fn compact(study: &Study, ev: &criteria::sets::Evaluation) -> Vec<(u16, f64)> {
    ev.verdicts
        .iter()
        .filter_map(|v| {
            study
                .criteria
                .criteria
                .iter()
                .position(|c| c.name == v.criterion)
                .map(|i| (i as u16, v.ratio))
        })
        .collect()
}

/// The evaluated sea conditions of one (case, speed, heading) group: index
/// into `Study::conditions` and compact ratios ([`compact`]), in order.
type Entries = Vec<(usize, Vec<(u16, f64)>)>;

/// The operability of one (case, speed, heading) group, computed when its
/// last sea condition is in. Names are indices into the study (sea
/// conditions, criteria), so the row has a fixed size on disk
/// ([`GroupRow::encode`]).
#[derive(Clone, Debug, PartialEq)]
struct GroupRow {
    /// The limiting sea state (index into `Study::conditions`).
    limiting: Option<u32>,
    /// Its Hs, m.
    limiting_hs: Option<f64>,
    /// The limiting criterion (or, when all pass, the closest to its limit):
    /// index into the study's criteria.
    criterion: Option<u16>,
    /// The lowest limiting Hs over the criteria, m.
    hs_lim: Option<f64>,
    /// Every sea state passes.
    all_pass: bool,
    /// Percent time operable.
    pto: Option<f64>,
    /// Per criterion of the study: `None` when it has no ratio in any sea
    /// state of the group, else its limiting Hs (m; `None`: not computable).
    per_criterion: Vec<Option<Option<f64>>>,
}

/// Bytes of a [`GroupRow`] before its per-criterion part.
const ROW_FIXED_BYTES: usize = 1 + 4 + 9 + 2 + 9 + 9;

/// Bytes of an encoded [`GroupRow`] with `n_criteria` criteria.
fn row_bytes(n_criteria: usize) -> usize {
    ROW_FIXED_BYTES + 9 * n_criteria
}

fn put_opt(out: &mut Vec<u8>, v: Option<f64>, tag: u8) {
    out.push(if v.is_some() {
        tag
    } else {
        tag.saturating_sub(1)
    });
    out.extend_from_slice(&v.unwrap_or(0.0).to_le_bytes());
}

fn get_f64(b: &[u8]) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[..8]);
    f64::from_le_bytes(a)
}

impl GroupRow {
    /// The row of a group without any evaluated case.
    fn empty(n_criteria: usize) -> Self {
        Self {
            limiting: None,
            limiting_hs: None,
            criterion: None,
            hs_lim: None,
            all_pass: false,
            pto: None,
            per_criterion: vec![None; n_criteria],
        }
    }

    /// Appends the fixed-size little-endian form ([`row_bytes`]) to `out`.
    fn encode(&self, out: &mut Vec<u8>) {
        out.push(u8::from(self.all_pass));
        out.extend_from_slice(&self.limiting.unwrap_or(u32::MAX).to_le_bytes());
        put_opt(out, self.limiting_hs, 1);
        out.extend_from_slice(&self.criterion.unwrap_or(u16::MAX).to_le_bytes());
        put_opt(out, self.hs_lim, 1);
        put_opt(out, self.pto, 1);
        for c in &self.per_criterion {
            match c {
                None => put_opt(out, None, 0),
                Some(v) => put_opt(out, *v, 2),
            }
        }
    }

    /// The row encoded in `b` (exactly [`row_bytes`] long).
    fn decode(b: &[u8], n_criteria: usize) -> Self {
        let opt = |at: usize| (b[at] != 0).then(|| get_f64(&b[at + 1..]));
        let limiting = u32::from_le_bytes([b[1], b[2], b[3], b[4]]);
        let criterion = u16::from_le_bytes([b[14], b[15]]);
        Self {
            all_pass: b[0] != 0,
            limiting: (limiting != u32::MAX).then_some(limiting),
            limiting_hs: opt(5),
            criterion: (criterion != u16::MAX).then_some(criterion),
            hs_lim: opt(16),
            pto: opt(25),
            per_criterion: (0..n_criteria)
                .map(|i| {
                    let at = ROW_FIXED_BYTES + 9 * i;
                    match b[at] {
                        0 => None,
                        1 => Some(None),
                        _ => Some(Some(get_f64(&b[at + 1..]))),
                    }
                })
                .collect(),
        }
    }

    /// The operability of a group from its evaluated sea conditions.
    fn compute(study: &Study, entries: &[(usize, Vec<(u16, f64)>)]) -> Result<Self> {
        let n = study.criteria.criteria.len();
        if entries.is_empty() {
            return Ok(Self::empty(n));
        }
        let outcomes: Vec<SeaStateOutcome> = entries
            .iter()
            .map(|(sea, ratios)| {
                let c = &study.conditions[*sea];
                SeaStateOutcome {
                    label: c.label.clone(),
                    hs: c.hs,
                    probability: c.probability,
                    ratios: ratios
                        .iter()
                        .map(|(i, r)| criteria::operability::CriterionRatio {
                            name: study.criteria.criteria[*i as usize].name.clone(),
                            ratio: *r,
                        })
                        .collect(),
                }
            })
            .collect();
        let ls = limiting_sea_state(&outcomes)?;
        let pto = percent_time_operable(&outcomes)?;
        let limiting = match &ls.limiting {
            None => None,
            Some(label) => {
                let i = outcomes
                    .iter()
                    .position(|o| &o.label == label)
                    .ok_or_else(|| {
                        Error::Internal(format!("limiting sea state {label:?} not in its group"))
                    })?;
                Some(
                    u32::try_from(entries[i].0)
                        .map_err(|_| Error::Internal("more than 2^32 sea conditions".into()))?,
                )
            }
        };
        let criterion = match ls.limiting_criterion.as_ref().or(ls.closest.as_ref()) {
            None => None,
            Some(name) => Some(criterion_index(study, name)?),
        };
        let mut per_criterion = vec![None; n];
        for (_, ratios) in entries {
            for (i, _) in ratios {
                per_criterion[*i as usize] = Some(None);
            }
        }
        for (i, c) in per_criterion.iter_mut().enumerate() {
            if c.is_some() {
                *c = Some(limiting_hs_of(study, entries, i as u16));
            }
        }
        let hs_lim = per_criterion
            .iter()
            .flatten()
            .flatten()
            .copied()
            .min_by(f64::total_cmp);
        Ok(Self {
            limiting,
            limiting_hs: ls.limiting_hs,
            criterion,
            hs_lim,
            all_pass: ls.first_failing.is_none(),
            pto: Some(pto.percent),
            per_criterion,
        })
    }
}

/// The index of a criterion of the study by name.
fn criterion_index(study: &Study, name: &str) -> Result<u16> {
    study
        .criteria
        .criteria
        .iter()
        .position(|c| c.name == name)
        .map(|i| i as u16)
        .ok_or_else(|| Error::Internal(format!("criterion {name:?} not in the study")))
}

/// Fixed-size records in a temporary file: written in order, then read back
/// by position.
#[derive(Debug)]
struct Spill {
    path: PathBuf,
    writer: Option<BufWriter<File>>,
    reader: Option<File>,
    record: usize,
}

impl Spill {
    fn io(&self, source: std::io::Error) -> Error {
        Error::Io {
            path: self.path.clone(),
            source,
        }
    }

    /// A new file of records of `record` bytes.
    fn create(path: &Path, record: usize) -> Result<Self> {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(|source| Error::Io {
                path: path.to_owned(),
                source,
            })?;
        Ok(Self {
            path: path.to_owned(),
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
            reader: None,
            record,
        })
    }

    /// Appends one record.
    fn push(&mut self, bytes: &[u8]) -> Result<()> {
        debug_assert_eq!(bytes.len(), self.record);
        let res = match self.writer.as_mut() {
            Some(w) => w.write_all(bytes),
            None => return Err(Error::Internal("spill written after reading".into())),
        };
        res.map_err(|e| self.io(e))
    }

    /// Ends the writing: from now on records can be read.
    fn finish_writing(&mut self) -> Result<()> {
        if let Some(w) = self.writer.take() {
            let file = w.into_inner().map_err(|e| self.io(e.into_error()))?;
            self.reader = Some(file);
        }
        Ok(())
    }

    /// Reads `buf.len() / record` records from record `first` on.
    fn read(&mut self, first: usize, buf: &mut [u8]) -> Result<()> {
        let offset = (first as u64) * (self.record as u64);
        let res = match self.reader.as_mut() {
            Some(f) => f
                .seek(SeekFrom::Start(offset))
                .and_then(|_| f.read_exact(buf)),
            None => return Err(Error::Internal("spill read before it was written".into())),
        };
        res.map_err(|e| self.io(e))
    }

    /// Closes and deletes the file.
    fn remove(mut self) -> Result<()> {
        self.writer = None;
        self.reader = None;
        std::fs::remove_file(&self.path).map_err(|e| self.io(e))
    }
}

/// The operability fold during the sweep: the groups of the (speed,
/// heading) being evaluated, one per case; when the conditions move on to
/// another (speed, heading), every group is complete and its row goes to
/// the spill file.
struct OperabilityFold<'a> {
    study: &'a Study,
    /// The cases of a condition, sorted (the order of `operability.csv`).
    keys: Vec<CaseKey>,
    /// The (speed, heading) being folded.
    open: Option<(usize, usize)>,
    /// Its groups' entries, by position in `keys`.
    entries: Vec<Entries>,
    /// Per `speed * n_headings + heading`: its column in the spill (the
    /// spill holds, per folded (speed, heading), one row per key).
    columns: Vec<Option<usize>>,
    n_columns: usize,
    spill: Spill,
    buf: Vec<u8>,
}

impl<'a> OperabilityFold<'a> {
    fn new(study: &'a Study, spill: &Path) -> Result<Self> {
        if study.criteria.criteria.len() >= usize::from(u16::MAX) {
            return Err(Error::Config {
                path: study.label(),
                message: format!(
                    "{} criteria: at most {} are supported",
                    study.criteria.criteria.len(),
                    u16::MAX - 1
                ),
            });
        }
        let mut keys = matrix::cases_of(study);
        keys.sort_unstable();
        keys.dedup();
        Ok(Self {
            study,
            entries: vec![Vec::new(); keys.len()],
            keys,
            open: None,
            columns: vec![None; study.speeds.len() * study.headings.len()],
            n_columns: 0,
            spill: Spill::create(spill, row_bytes(study.criteria.criteria.len()))?,
            buf: Vec::new(),
        })
    }

    /// Folds one case in (cases arrive in condition order).
    fn push(&mut self, r: &CaseResult) -> Result<()> {
        let c = matrix::condition(self.study, r.condition);
        if self.open != Some((c.speed, c.heading)) {
            self.close()?;
            let slot = c.speed * self.study.headings.len() + c.heading;
            if self.columns[slot].is_some() {
                return Err(Error::Internal(format!(
                    "condition {} comes after the sea conditions of its speed and heading were folded",
                    r.condition
                )));
            }
            self.open = Some((c.speed, c.heading));
        }
        let k = r
            .key
            .ok_or_else(|| Error::Internal("a case without keys".into()))?;
        let p = self
            .keys
            .binary_search(&k)
            .map_err(|_| Error::Internal(format!("case {k:?} not in the case list")))?;
        if r.error.is_none() {
            self.entries[p].push((c.sea, compact(self.study, &r.evaluation)));
        }
        Ok(())
    }

    /// Folds the groups of the open (speed, heading) into their rows.
    fn close(&mut self) -> Result<()> {
        let Some((speed, heading)) = self.open.take() else {
            return Ok(());
        };
        for e in &mut self.entries {
            let row = GroupRow::compute(self.study, e)?;
            self.buf.clear();
            row.encode(&mut self.buf);
            self.spill.push(&self.buf)?;
            e.clear();
        }
        self.columns[speed * self.study.headings.len() + heading] = Some(self.n_columns);
        self.n_columns += 1;
        Ok(())
    }

    /// Folds the last groups; the rows can now be read.
    fn finish(mut self) -> Result<FoldedGroups> {
        self.close()?;
        self.spill.finish_writing()?;
        Ok(FoldedGroups {
            read_budget: READ_BUDGET_BYTES,
            n_criteria: self.study.criteria.criteria.len(),
            n_headings: self.study.headings.len(),
            keys: self.keys,
            columns: self.columns,
            n_columns: self.n_columns,
            spill: self.spill,
        })
    }
}

/// Bytes of spilled rows read at once.
const READ_BUDGET_BYTES: usize = 1 << 20;

/// Every group's row, on disk: read back one case (or a few) at a time.
struct FoldedGroups {
    /// Bytes of rows read at once ([`READ_BUDGET_BYTES`]).
    read_budget: usize,
    n_criteria: usize,
    n_headings: usize,
    /// The cases, sorted.
    keys: Vec<CaseKey>,
    /// Per `speed * n_headings + heading`: its column in the spill, if run.
    columns: Vec<Option<usize>>,
    n_columns: usize,
    spill: Spill,
}

/// The rows of the cases `first .. first + n` (positions in the sorted
/// keys), every column.
struct CaseRows {
    first: usize,
    n: usize,
    record: usize,
    buf: Vec<u8>,
}

impl FoldedGroups {
    /// Cases per read: as many as fit the read budget, at least one.
    fn chunk(&self) -> usize {
        (self.read_budget / (self.n_columns.max(1) * self.spill.record))
            .clamp(1, self.keys.len().max(1))
    }

    /// Reads the rows of cases `first .. first + n` into `rows`.
    fn read(&mut self, first: usize, n: usize, rows: &mut CaseRows) -> Result<()> {
        let rec = self.spill.record;
        rows.first = first;
        rows.n = n;
        rows.record = rec;
        rows.buf.resize(self.n_columns * n * rec, 0);
        for c in 0..self.n_columns {
            let part = &mut rows.buf[c * n * rec..(c + 1) * n * rec];
            self.spill.read(c * self.keys.len() + first, part)?;
        }
        Ok(())
    }

    /// The row of case `p` (position in the sorted keys, within `rows`) at
    /// (`speed`, `heading`), if that (speed, heading) was run.
    fn row(&self, rows: &CaseRows, p: usize, speed: usize, heading: usize) -> Option<GroupRow> {
        let c = self.columns[speed * self.n_headings + heading]?;
        let at = (c * rows.n + (p - rows.first)) * rows.record;
        Some(GroupRow::decode(
            &rows.buf[at..at + rows.record],
            self.n_criteria,
        ))
    }

    /// Deletes the spill file.
    fn remove(self) -> Result<()> {
        self.spill.remove()
    }
}

/// What `operability.csv` leaves for the other outputs.
struct OperabilityOut {
    /// Its first [`REPORT_ROWS`] rows.
    head: Table,
    /// Its number of rows.
    rows: usize,
    /// The operability index of each case (sorted keys), `None` when a
    /// group of the case has no evaluated sea state.
    index: Vec<Option<f64>>,
    /// The criteria of the first group (the polars per criterion), sorted by name.
    criteria: Vec<u16>,
}

/// The schema of `operability.csv` (a `load` column when the study lists loads).
fn operability_schema(study: &Study) -> Result<TableSchema> {
    use ColumnKind::*;
    let mut cols = vec![
        ColumnSpec::new("station", Str),
        ColumnSpec::new("person", Str),
        ColumnSpec::new("footprint", Str),
    ];
    if study.loads_given {
        cols.push(ColumnSpec::new("load", Str));
    }
    cols.extend([
        ColumnSpec::new("speed_kn", F64),
        ColumnSpec::new("heading_deg", F64),
        ColumnSpec::nullable("limiting_sea_state", Str),
        ColumnSpec::nullable("limiting_sea_state_hs_m", F64),
        ColumnSpec::nullable("limiting_criterion", Str),
        ColumnSpec::nullable("limiting_hs_m", F64),
        ColumnSpec::new("all_sea_states_pass", Bool),
        ColumnSpec::nullable("pto_percent", F64),
    ]);
    Ok(TableSchema::new(cols)?)
}

/// Streams `operability.csv` from the folded groups, sorted by case
/// (station, person, footprint, ...), speed and heading, and computes each
/// case's operability index on the way.
fn write_operability(
    study: &Study,
    groups: &mut FoldedGroups,
    path: &Path,
) -> Result<OperabilityOut> {
    let speed_w = Weights::new(&study.speed_weights, "speed weights")?;
    let heading_w = Weights::new(&study.heading_weights, "heading weights")?;
    let schema = operability_schema(study)?;
    let mut csv = CsvAppender::create(path, schema.clone())?;
    let mut head = TableBuilder::new(schema);
    let mut index = Vec::with_capacity(groups.keys.len());
    let mut first_criteria: Option<Vec<u16>> = None;
    let (nv, nh) = (study.speeds.len(), study.headings.len());
    let chunk = groups.chunk();
    let mut rows = CaseRows {
        first: 0,
        n: 0,
        record: 0,
        buf: Vec::new(),
    };
    let mut first = 0;
    while first < groups.keys.len() {
        let n = chunk.min(groups.keys.len() - first);
        groups.read(first, n, &mut rows)?;
        for p in first..first + n {
            let k = groups.keys[p];
            let mut grid = vec![vec![0.0; nh]; nv];
            let mut complete = true;
            for (speed, grid_row) in grid.iter_mut().enumerate() {
                for (heading, cell) in grid_row.iter_mut().enumerate() {
                    let Some(g) = groups.row(&rows, p, speed, heading) else {
                        continue;
                    };
                    if first_criteria.is_none() {
                        let mut names: Vec<u16> = (0..g.per_criterion.len())
                            .filter(|&i| g.per_criterion[i].is_some())
                            .map(|i| i as u16)
                            .collect();
                        names.sort_by(|a, b| {
                            let name = |i: &u16| &study.criteria.criteria[*i as usize].name;
                            name(a).cmp(name(b))
                        });
                        first_criteria = Some(names);
                    }
                    let mut row = vec![
                        Value::Str(&study.stations[k.station].name),
                        Value::Str(&study.persons[k.person].name),
                        Value::Str(&study.footprints[k.footprint].name),
                    ];
                    if study.loads_given {
                        row.push(Value::Str(&study.loads[k.load].name));
                    }
                    row.extend([
                        Value::F64(study.speeds_kn[speed]),
                        Value::F64(study.headings_deg[heading]),
                        g.limiting.map_or(Value::Null, |i| {
                            Value::Str(&study.conditions[i as usize].label)
                        }),
                        opt(g.limiting_hs),
                        g.criterion.map_or(Value::Null, |i| {
                            Value::Str(&study.criteria.criteria[i as usize].name)
                        }),
                        opt(g.hs_lim),
                        Value::Bool(g.all_pass),
                        opt(g.pto),
                    ]);
                    csv.append_row(&row)?;
                    if head.n_rows() < REPORT_ROWS {
                        head.push_row(&row)?;
                    }
                    match g.pto {
                        Some(v) => *cell = v,
                        None => complete = false,
                    }
                }
            }
            index.push(if complete {
                Some(operability_index(&grid, Some(&speed_w), Some(&heading_w))?)
            } else {
                None
            });
        }
        first += n;
    }
    let rows = usize::try_from(csv.finish()?).unwrap_or(usize::MAX);
    Ok(OperabilityOut {
        head: head.finish(),
        rows,
        index,
        criteria: first_criteria.unwrap_or_default(),
    })
}

/// The ratio model of a criterion (how its ratio grows with Hs).
fn ratio_model(study: &Study, criterion: u16) -> RatioModel {
    match study.criteria.criteria[criterion as usize].quantity {
        Quantity::MiiRate => RatioModel::RiceRate,
        Quantity::Roll
        | Quantity::Pitch
        | Quantity::VerticalAcceleration
        | Quantity::LateralAcceleration => RatioModel::Proportional,
        _ => RatioModel::Linear,
    }
}

/// Limiting Hs of one criterion in a group (m): `None` when it cannot be
/// computed; the highest Hs when never reached; 0 when failing from the lowest.
fn limiting_hs_of(
    study: &Study,
    entries: &[(usize, Vec<(u16, f64)>)],
    criterion: u16,
) -> Option<f64> {
    let mut pts: Vec<(f64, f64)> = entries
        .iter()
        .filter_map(|(sea, ratios)| {
            ratios
                .iter()
                .find(|(i, _)| *i == criterion)
                .map(|(_, r)| (study.conditions[*sea].hs, r.max(1e-12)))
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.dedup_by(|a, b| a.0 <= b.0);
    if pts.is_empty() {
        return None;
    }
    let (hs, ratio): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
    let est = limiting_hs_interpolated(&hs, &ratio, ratio_model(study, criterion)).ok()?;
    Some(match est.limit {
        HsLimit::Finite(h) => h.max(0.0),
        HsLimit::NotReached { up_to } => up_to,
        HsLimit::FailsFrom { .. } => 0.0,
    })
}

/// A case's name in `summary.json`: the station alone when the study has
/// one case per station, else `station/person/footprint[/load]`.
fn summary_name(study: &Study, k: &CaseKey) -> String {
    let st = &study.stations[k.station].name;
    if study.persons.len() * study.footprints.len() * study.loads.len() == 1 {
        return st.clone();
    }
    let mut name = format!(
        "{st}/{}/{}",
        study.persons[k.person].name, study.footprints[k.footprint].name
    );
    if study.loads_given {
        name.push('/');
        name.push_str(&study.loads[k.load].name);
    }
    name
}

/// `summary.json`; `index` is the operability index of each of the sorted `keys`.
fn summary_json(
    study: &Study,
    keys: &[CaseKey],
    index: &[Option<f64>],
    cases: u64,
    failed: u64,
    compute_s: f64,
) -> Result<serde_json::Value> {
    let mut per_station = serde_json::Map::new();
    let mut all = vec![];
    // The overall index is the mean in the order of the case list.
    for k in matrix::cases_of(study) {
        let oi = keys
            .binary_search(&k)
            .ok()
            .and_then(|p| index.get(p).copied())
            .flatten();
        if let Some(v) = oi {
            all.push(v);
        }
        per_station.insert(
            summary_name(study, &k),
            json!({ "operability_index_percent": oi }),
        );
    }
    let overall = if all.is_empty() {
        None
    } else {
        Some(all.iter().sum::<f64>() / all.len() as f64)
    };
    let covered: f64 = study.conditions.iter().map(|c| c.probability).sum();
    Ok(json!({
        "title": study.title,
        "study": study.path.as_ref().map_or("builtin:default".to_string(), |p| p.display().to_string()),
        "method": study.method.name(),
        "ship": { "rao": study.rao_label, "speeds_kn": study.speeds_kn, "lpp_m": study.lpp },
        "seaway": {
            "area": study.area_label,
            "sea_states": study.conditions.iter().map(|c| json!({"label": c.label, "hs_m": c.hs, "tp_s": c.tp, "probability": c.probability})).collect::<Vec<_>>(),
            "probability_covered": covered,
        },
        "headings_deg": study.headings_deg,
        "criteria": { "set": study.criteria.name, "confirmed": study.criteria.confirmed, "source": study.criteria.source },
        "cases": cases,
        "failed_cases": failed,
        "operability_index_percent": { "overall": overall, "stations": per_station },
        "note": "operability index: weighted mean over speeds and headings of the percent time operable, the sea-state probabilities of the study's sea states (their sum is probability_covered); overall: mean over stations",
        "mii_version": env!("CARGO_PKG_VERSION"),
        "compute_seconds": compute_s,
    }))
}

/// Stations whose polars are drawn at once.
const POLAR_STATIONS_PER_BATCH: usize = 8;

/// Draw the polars: per station (its first case: first person, footprint
/// and load), the limiting Hs over all criteria and per criterion of
/// `criteria`. Returns (caption, SVG file) of the all-criteria polars, for
/// the report. Stations are drawn a few at a time, so memory does not grow
/// with their number.
fn draw_polars(
    study: &Study,
    groups: &mut FoldedGroups,
    criteria: &[u16],
    dir: &Path,
) -> Result<Vec<(String, PathBuf)>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })?;
    use rayon::prelude::*;
    let hs_max = study.conditions.iter().map(|c| c.hs).fold(0.0, f64::max);
    let (nv, nh) = (study.speeds.len(), study.headings.len());
    let mut rows = CaseRows {
        first: 0,
        n: 0,
        record: 0,
        buf: Vec::new(),
    };
    let mut figures = vec![];
    let stations: Vec<usize> = (0..study.stations.len()).collect();
    for batch in stations.chunks(POLAR_STATIONS_PER_BATCH) {
        // (station, criterion, cells) of every polar of the batch.
        let mut jobs: Vec<(usize, Option<u16>, Vec<Option<f64>>)> = vec![];
        for &si in batch {
            let pi = study.stations[si].persons[0];
            let p = groups
                .keys
                .iter()
                .position(|k| k.station == si && k.person == pi && k.footprint == 0);
            let mut all = vec![None; nh * nv];
            let mut per: Vec<Vec<Option<f64>>> = vec![vec![None; nh * nv]; criteria.len()];
            if let Some(p) = p {
                groups.read(p, 1, &mut rows)?;
                for speed in 0..nv {
                    for heading in 0..nh {
                        let Some(g) = groups.row(&rows, p, speed, heading) else {
                            continue;
                        };
                        let cell = heading * nv + speed;
                        all[cell] = g.hs_lim;
                        for (j, &ci) in criteria.iter().enumerate() {
                            per[j][cell] = g.per_criterion[ci as usize].flatten();
                        }
                    }
                }
            }
            jobs.push((si, None, all));
            jobs.extend(
                criteria
                    .iter()
                    .zip(per)
                    .map(|(&ci, cells)| (si, Some(ci), cells)),
            );
        }
        let drawn: Vec<Result<Option<(String, PathBuf)>>> = jobs
            .into_par_iter()
            .map(|(si, crit, cells)| {
                let st = &study.stations[si];
                let crit_name = crit.map(|i| study.criteria.criteria[i as usize].name.as_str());
                let what = crit_name.unwrap_or("all criteria");
                let plot = PolarPlot::new(PolarSpec {
                    title: format!("{}: limiting Hs ({what})", st.name),
                    subtitle: format!("{}, {}", study.area_label, study.criteria.name),
                    headings_deg: study
                        .headings_deg
                        .iter()
                        .map(|h| h.rem_euclid(360.0))
                        .collect(),
                    speeds_kn: study.speeds_kn.clone(),
                    values: PolarValues::Continuous {
                        cells,
                        range: Some((0.0, hs_max)),
                        colormap: Colormap::RedYellowGreen,
                    },
                    legend_title: "Limiting Hs (m)".into(),
                    symmetric: study.symmetric,
                    ..PolarSpec::default()
                })?;
                let stem = dir.join(format!("{}__{}", st.name, crit_name.unwrap_or("all")));
                // Inside the run's staging folder, published as a whole.
                plot.write_png_and_svg_with(&stem, reports::Durability::Staged)?;
                Ok(crit.is_none().then(|| {
                    let mut svg = stem.into_os_string();
                    svg.push(".svg");
                    (
                        format!("{}: limiting Hs, {what}", st.name),
                        PathBuf::from(svg),
                    )
                }))
            })
            .collect();
        for d in drawn {
            figures.extend(d?);
        }
    }
    Ok(figures)
}

fn write_report(
    study: &Study,
    op_head: &Table,
    op_rows: usize,
    summary: &serde_json::Value,
    plots: &[(String, PathBuf)],
    path: &Path,
) -> Result<()> {
    let mut page = ReportPage::new(&study.title);
    page.subtitle(format!(
        "mii {} sweep, {} method",
        env!("CARGO_PKG_VERSION"),
        study.method.name()
    ));
    let oi = summary["operability_index_percent"]["overall"].as_f64();
    page.section("Summary").summary(
        "Study",
        &[
            SummaryItem::text("Ship RAOs", &study.rao_label),
            SummaryItem::text("Sea area", &study.area_label),
            SummaryItem::number("Cases", summary["cases"].as_f64().unwrap_or(0.0), ""),
            SummaryItem::number(
                "Failed cases",
                summary["failed_cases"].as_f64().unwrap_or(0.0),
                "",
            ),
            SummaryItem::number("Overall operability index", oi.unwrap_or(0.0), "%"),
            SummaryItem::text(
                "Criteria",
                format!(
                    "{} ({})",
                    study.criteria.name,
                    if study.criteria.confirmed {
                        "confirmed"
                    } else {
                        "recalled values, to confirm"
                    }
                ),
            ),
        ],
    );
    page.section("Operability polars");
    page.begin_figures();
    for (caption, svg) in plots {
        page.figure_svg_file(caption, svg)?;
    }
    page.end_figures();
    page.section("Operability").table_head(
        "Limiting sea state, criterion and percent time operable",
        op_head,
        op_rows,
    );
    page.section("Inputs").code_block("Study file", &study.text);
    page.write(path)?;
    Ok(())
}

/// Parse `--shard K/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let bad = || Error::Config {
        path: "--shard".into(),
        message: format!("{s:?}: expected K/N with 1 <= K <= N"),
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Cost constants of [`estimate`], measured on the reference machine (2
/// cores, release build; `docs/performance.md`, "Memory" and the
/// `sweep_*` benches).
mod cost {
    /// Spectral method, per condition on one thread: wave components and
    /// ship moments, s.
    pub const SPECTRAL_CONDITION_S: f64 = 4.5e-4;
    /// Spectral method, per case on one thread: reaction moments, rates,
    /// criteria, s.
    pub const SPECTRAL_CASE_S: f64 = 5.3e-5;
    /// Time domain, per condition and record on one thread: components,
    /// synthesis, samples, s.
    pub const TIME_RECORD_S: f64 = 0.0035;
    /// Time domain, per Graham case and record sample on one thread, s
    /// (`sweep_time_parts/whole_condition_1t`: 19.4-21.5 ms for 20 cases
    /// of 18 000 samples).
    pub const TIME_CASE_SAMPLE_S: f64 = 5.0e-8;
    /// Time domain, per dynamic case (pendulum person) and RK4 step with
    /// the ship states and the station transfer (`pendulum_step` bench), s.
    pub const DYNAMIC_STEP_S: f64 = 1.1e-6;
    /// The same with a slung load and its link, s.
    pub const DYNAMIC_LOAD_STEP_S: f64 = 3.3e-6;
    /// Per case, outside the pool's parallel work: CSV row, operability
    /// fold, Parquet conversion, s.
    pub const OUTPUT_CASE_S: f64 = 0.9e-5;
    /// One polar plot (PNG and SVG), drawing, on one thread, s.
    pub const POLAR_DRAW_S: f64 = 3.2e-3;
    /// One polar plot, writing its two files (each synced), s: this part
    /// hardly gains from a second thread.
    pub const POLAR_WRITE_S: f64 = 1.2e-3;
    /// Peak resident memory of a spectral sweep, set by the Parquet
    /// conversion at the end and independent of the case count, MB.
    pub const BASE_MB: f64 = 46.5;
    /// Parquet row-group metadata kept until the file is finished, per
    /// case, MB.
    pub const PARQUET_MB_PER_CASE: f64 = 1.0e-5;
    /// Time domain: record and synthesis buffers per sample and thread, MB.
    pub const RECORD_MB_PER_SAMPLE: f64 = 3.8e-4;
}

/// The estimated cost of running a study.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Estimate {
    /// Wall-clock time, s.
    seconds: f64,
    /// Peak resident memory, MB.
    memory_mb: f64,
}

/// Estimated wall-clock time and peak memory of `study` on `threads`
/// threads, from the constants of [`cost`]: the engine's per-condition
/// work spread over the threads, the per-case output work, the polars, and
/// a memory peak that does not grow with the number of cases (a constant,
/// the Parquet metadata, and the time domain's record buffers per thread).
fn estimate(study: &Study, threads: usize) -> Estimate {
    use cost::*;
    let threads = threads.max(1) as f64;
    let conditions = study.conditions_count() as f64;
    let cases = matrix::cases_of(study);
    let n_cases = cases.len() as f64;
    let samples = (study.record_s / study.dt).round().max(1.0);
    let seeds = f64::from(study.seeds);
    let mut per_condition = 0.0;
    if study.method.spectral() {
        per_condition += SPECTRAL_CONDITION_S + SPECTRAL_CASE_S * n_cases;
    }
    if study.method.time() {
        let steps = (study.record_s / study.dynamics_dt).round().max(1.0);
        let per_record: f64 = cases
            .iter()
            .map(|k| {
                if !study.is_dynamic(k.person, k.load) {
                    TIME_CASE_SAMPLE_S * samples
                } else if study.loads[k.load].load.is_some() {
                    DYNAMIC_LOAD_STEP_S * steps
                } else {
                    DYNAMIC_STEP_S * steps
                }
            })
            .sum();
        per_condition += seeds * (TIME_RECORD_S + per_record);
    }
    let polars = if study.plots {
        (study.stations.len() * (1 + study.criteria.criteria.len())) as f64
    } else {
        0.0
    };
    let total_cases = conditions * n_cases;
    let seconds = conditions * per_condition / threads
        + total_cases * OUTPUT_CASE_S
        + polars * (POLAR_DRAW_S / threads + POLAR_WRITE_S);
    let mut memory_mb = BASE_MB + PARQUET_MB_PER_CASE * total_cases;
    if study.method.time() {
        memory_mb += RECORD_MB_PER_SAMPLE * samples * threads;
    }
    Estimate { seconds, memory_mb }
}

/// `mii-sweep`.
pub fn cli_sweep(a: &SweepArgs) -> anyhow::Result<ExitCode> {
    let study = match &a.study {
        None => Study::builtin_default()?,
        Some(p) => Study::load(p)?,
    };
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let threads = a.threads.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let n_threads = pool.current_num_threads();
    let cases = study.case_count();
    let est = estimate(&study, n_threads);
    let est_s = est.seconds;
    if a.dry_run {
        let v = json!({
            "cases": cases, "conditions": study.conditions_count(), "threads": n_threads,
            "estimated_seconds": est_s, "estimated_memory_mb": est.memory_mb,
            "max_cases": study.max_cases,
        });
        if a.json {
            println!("{}", serde_json::to_string_pretty(&v)?);
        } else {
            println!(
                "{cases} cases ({} conditions x {} cases each) on {n_threads} threads",
                study.conditions_count(),
                study.cases_per_condition()
            );
            println!(
                "estimated time {est_s:.1} s, memory {:.0} MB",
                v["estimated_memory_mb"].as_f64().unwrap_or(0.0)
            );
            if cases > study.max_cases {
                println!(
                    "over the study's limit of {} cases: a real run needs --force",
                    study.max_cases
                );
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    if cases > study.max_cases && !a.force {
        anyhow::bail!(
            "the study has {cases} cases, more than its limit of {} ([limits] max_cases); estimated {est_s:.0} s. Run with --force to go on",
            study.max_cases
        );
    }
    let target = a.out.clone().unwrap_or_else(|| study.output.clone());
    let conds = super::conditions(&study, shard).len();
    let pb = progress_bar(conds as u64, a.quiet || a.json);
    let done = AtomicUsize::new(0);
    let pbc = pb.clone();
    let progress = move |n: usize| {
        done.fetch_add(n, Ordering::Relaxed);
        pbc.inc(n as u64);
    };
    let opts = SweepOptions { shard, block: None };
    let outcome = pool.install(|| run_study(&study, &target, &opts, &progress));
    pb.finish_and_clear();
    let outcome = outcome?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.summary)?);
    } else if !a.quiet {
        eprintln!(
            "{} cases ({} failed) -> {}; overall operability index {}",
            outcome.cases,
            outcome.failed,
            outcome.output.display(),
            outcome.summary["operability_index_percent"]["overall"]
                .as_f64()
                .map_or("n/a".into(), |v| format!("{v:.1} %"))
        );
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::conditions;
    use criteria::sets::{Evaluation, Verdict};
    use reports::Column;
    use std::collections::BTreeMap;

    /// The default study reduced to 3 sea states, 4 headings, 2 speeds and
    /// 5 stations (one of them with the bridge role: other criteria).
    fn small_study() -> Study {
        let mut s = Study::builtin_default().unwrap();
        s.conditions.truncate(3);
        let keep = [0, 5, 12, 20];
        s.headings = keep.iter().map(|&i| s.headings[i]).collect();
        s.headings_deg = keep.iter().map(|&i| s.headings_deg[i]).collect();
        s.heading_weights = vec![0.25; 4];
        s.speeds.truncate(2);
        s.speeds_kn.truncate(2);
        s.speed_weights = vec![0.5; 2];
        s.stations.truncate(5);
        assert!(s.stations.iter().any(|st| !st.roles.is_empty()));
        s
    }

    /// A small deterministic generator (64-bit LCG), values in [0, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Made-up results of every case of `study` in condition order: the
    /// criteria of each station with ratios growing with Hs (some cases
    /// failed, some criteria missing at random).
    fn results(study: &Study, shard: Option<(usize, usize)>, seed: u64) -> Vec<CaseResult> {
        let mut rng = Lcg(seed);
        let mut out = vec![];
        for c in conditions(study, shard) {
            for k in matrix::cases_of(study) {
                let hs = study.conditions[c.sea].hs;
                let mut ev = Evaluation::default();
                for (i, cr) in study.criteria.criteria.iter().enumerate() {
                    if (i + k.station) % 4 == 0 && k.station > 0 {
                        continue;
                    }
                    // Station 4 fails from the calmest sea state.
                    let scale = if k.station == 4 { 5.0 } else { 1.0 };
                    let ratio = scale * hs * (0.1 + 0.3 * rng.next()) * (1.0 + i as f64 * 0.1);
                    ev.verdicts.push(Verdict {
                        criterion: cr.name.clone(),
                        value: ratio,
                        limit: 1.0,
                        unit: "-".into(),
                        ratio,
                        pass: ratio <= 1.0,
                    });
                }
                // Station 3 fails at speed 1, heading 2 (a group without outcomes).
                let failed = rng.next() < 0.1 || (k.station == 3 && c.speed == 1 && c.heading == 2);
                out.push(CaseResult {
                    condition: c.index,
                    key: Some(k),
                    evaluation: ev,
                    error: failed.then(|| "made up".to_string()),
                    ..CaseResult::default()
                });
            }
        }
        out
    }

    type Groups = BTreeMap<(CaseKey, usize, usize), Vec<SeaStateOutcome>>;

    /// Every group's named outcomes, from all the results.
    fn reference_groups(study: &Study, rs: &[CaseResult]) -> Groups {
        let mut groups = Groups::new();
        for r in rs {
            let c = matrix::condition(study, r.condition);
            let g = groups
                .entry((r.key.unwrap(), c.speed, c.heading))
                .or_default();
            if r.error.is_none() {
                let sea = &study.conditions[c.sea];
                g.push(SeaStateOutcome::from_evaluation(
                    &sea.label,
                    sea.hs,
                    sea.probability,
                    &r.evaluation,
                ));
            }
        }
        groups
    }

    /// The limiting Hs of criterion `name` from named outcomes.
    fn reference_limiting_hs(study: &Study, o: &[SeaStateOutcome], name: &str) -> Option<f64> {
        let mut pts: Vec<(f64, f64)> = o
            .iter()
            .filter_map(|o| {
                o.ratios
                    .iter()
                    .find(|r| r.name == name)
                    .map(|r| (o.hs, r.ratio.max(1e-12)))
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.dedup_by(|a, b| a.0 <= b.0);
        if pts.is_empty() {
            return None;
        }
        let (hs, ratio): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
        let i = criterion_index(study, name).unwrap();
        let est = limiting_hs_interpolated(&hs, &ratio, ratio_model(study, i)).ok()?;
        Some(match est.limit {
            HsLimit::Finite(h) => h.max(0.0),
            HsLimit::NotReached { up_to } => up_to,
            HsLimit::FailsFrom { .. } => 0.0,
        })
    }

    /// `operability.csv` computed the straightforward way: every verdict of
    /// every group kept, then the criteria crate's functions on named
    /// outcomes, written as one table.
    fn reference_table(study: &Study, rs: &[CaseResult]) -> Table {
        let groups = reference_groups(study, rs);
        let limiting_hs = |o: &[SeaStateOutcome], n: &str| reference_limiting_hs(study, o, n);
        let (mut st, mut pe, mut fp, mut v, mut h) = (vec![], vec![], vec![], vec![], vec![]);
        let (mut lim, mut lim_hs, mut crit, mut hs_lim, mut pass, mut pto) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        for ((k, speed, heading), o) in &groups {
            st.push(study.stations[k.station].name.clone());
            pe.push(study.persons[k.person].name.clone());
            fp.push(study.footprints[k.footprint].name.clone());
            v.push(study.speeds_kn[*speed]);
            h.push(study.headings_deg[*heading]);
            if o.is_empty() {
                lim.push(None);
                lim_hs.push(None);
                crit.push(None);
                hs_lim.push(None);
                pass.push(false);
                pto.push(None);
                continue;
            }
            let ls = limiting_sea_state(o).unwrap();
            lim.push(ls.limiting.clone());
            lim_hs.push(ls.limiting_hs);
            crit.push(ls.limiting_criterion.clone().or(ls.closest.clone()));
            let mut names: Vec<&str> = o
                .iter()
                .flat_map(|o| o.ratios.iter().map(|r| r.name.as_str()))
                .collect();
            names.sort_unstable();
            names.dedup();
            hs_lim.push(
                names
                    .iter()
                    .filter_map(|n| limiting_hs(o, n))
                    .min_by(f64::total_cmp),
            );
            pass.push(ls.first_failing.is_none());
            pto.push(Some(percent_time_operable(o).unwrap().percent));
        }
        Table::new(vec![
            Column::str("station", st),
            Column::str("person", pe),
            Column::str("footprint", fp),
            Column::f64("speed_kn", v),
            Column::f64("heading_deg", h),
            Column::str_nullable("limiting_sea_state", lim),
            Column::f64_nullable("limiting_sea_state_hs_m", lim_hs),
            Column::str_nullable("limiting_criterion", crit),
            Column::f64_nullable("limiting_hs_m", hs_lim),
            Column::bool("all_sea_states_pass", pass),
            Column::f64_nullable("pto_percent", pto),
        ])
        .unwrap()
    }

    /// Folds `rs`, then writes `operability.csv` reading `budget` bytes of
    /// rows at a time; returns the file's text and what it leaves.
    fn fold_and_write(
        study: &Study,
        rs: &[CaseResult],
        dir: &Path,
        budget: usize,
    ) -> (String, OperabilityOut) {
        let mut fold = OperabilityFold::new(study, &dir.join(SPILL_NAME)).unwrap();
        for r in rs {
            fold.push(r).unwrap();
        }
        let mut groups = fold.finish().unwrap();
        groups.read_budget = budget;
        let path = dir.join("operability.csv");
        let out = write_operability(study, &mut groups, &path).unwrap();
        groups.remove().unwrap();
        assert!(!dir.join(SPILL_NAME).exists(), "the spill is removed");
        (std::fs::read_to_string(&path).unwrap(), out)
    }

    #[test]
    fn conditions_are_speed_major_with_the_sea_innermost() {
        let s = small_study();
        let (ns, nh, nv) = (s.conditions.len(), s.headings.len(), s.speeds.len());
        let all = conditions(&s, None);
        assert_eq!(all.len(), ns * nh * nv);
        for (i, c) in all.iter().enumerate() {
            assert_eq!(c.index, i);
            assert_eq!(i, (c.speed * nh + c.heading) * ns + c.sea, "{c:?}");
        }
        let mut seen: Vec<_> = all.iter().map(|c| (c.sea, c.heading, c.speed)).collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), all.len(), "every condition once");
        // A shard keeps the order: each (speed, heading) stays contiguous.
        let shard = conditions(&s, Some((2, 4)));
        let mut runs: Vec<(usize, usize)> = shard.iter().map(|c| (c.speed, c.heading)).collect();
        runs.dedup();
        let mut sorted = runs.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(runs, sorted);
    }

    #[test]
    fn group_rows_round_trip_through_fixed_size_records() {
        let n = 5;
        let rows = [
            GroupRow::empty(n),
            GroupRow {
                limiting: Some(3),
                limiting_hs: Some(4.25),
                criterion: Some(0),
                hs_lim: Some(0.0),
                all_pass: true,
                pto: Some(87.5),
                per_criterion: vec![None, Some(None), Some(Some(3.5)), Some(Some(-0.0)), None],
            },
            GroupRow {
                limiting: None,
                limiting_hs: None,
                criterion: Some(4),
                hs_lim: None,
                all_pass: false,
                pto: Some(0.0),
                per_criterion: vec![Some(Some(1e-300)); n],
            },
        ];
        for r in &rows {
            let mut b = vec![];
            r.encode(&mut b);
            assert_eq!(b.len(), row_bytes(n));
            let d = GroupRow::decode(&b, n);
            assert_eq!(&d, r);
            // Bit for bit (-0.0 == 0.0 would not tell).
            let bits = |g: &GroupRow| -> Vec<u64> {
                g.per_criterion
                    .iter()
                    .flatten()
                    .flatten()
                    .map(|x| x.to_bits())
                    .collect()
            };
            assert_eq!(bits(&d), bits(r));
        }
    }

    #[test]
    fn the_streaming_fold_writes_the_table_of_all_verdicts() {
        let s = small_study();
        let rs = results(&s, None, 7);
        let dir = tempfile::tempdir().unwrap();
        let reference = reference_table(&s, &rs);
        reference
            .write_csv(&dir.path().join("reference.csv"))
            .unwrap();
        let expected = std::fs::read_to_string(dir.path().join("reference.csv")).unwrap();
        let groups = s.stations.len() * s.headings.len() * s.speeds.len();
        assert_eq!(reference.n_rows(), groups);
        let mut some_null = false;
        for c in reference.columns() {
            some_null |= (0..c.len()).any(|r| matches!(c.get(r), Value::Null));
        }
        assert!(
            some_null,
            "the made-up results include groups without a limit"
        );
        // Reading one case at a time, a few, or everything at once.
        for budget in [1, 3 * row_bytes(s.criteria.criteria.len()) * 8, 1 << 30] {
            let (text, out) = fold_and_write(&s, &rs, dir.path(), budget);
            assert_eq!(text, expected, "budget {budget}");
            assert_eq!(out.rows, groups);
            assert_eq!(out.head.n_rows(), groups.min(REPORT_ROWS));
            assert_eq!(out.index.len(), s.stations.len());
        }
    }

    #[test]
    fn per_criterion_limits_are_those_of_the_named_outcomes() {
        let s = small_study();
        let rs = results(&s, None, 5);
        let reference = reference_groups(&s, &rs);
        let dir = tempfile::tempdir().unwrap();
        let mut fold = OperabilityFold::new(&s, &dir.path().join(SPILL_NAME)).unwrap();
        for r in &rs {
            fold.push(r).unwrap();
        }
        let mut groups = fold.finish().unwrap();
        let mut rows = CaseRows {
            first: 0,
            n: 0,
            record: 0,
            buf: vec![],
        };
        let (mut finite, mut absent) = (0, 0);
        for p in 0..groups.keys.len() {
            groups.read(p, 1, &mut rows).unwrap();
            for speed in 0..s.speeds.len() {
                for heading in 0..s.headings.len() {
                    let g = groups.row(&rows, p, speed, heading).unwrap();
                    let o = &reference[&(groups.keys[p], speed, heading)];
                    for (i, c) in s.criteria.criteria.iter().enumerate() {
                        let applies = o.iter().any(|o| o.ratios.iter().any(|r| r.name == c.name));
                        match g.per_criterion[i] {
                            None => {
                                assert!(!applies, "{}", c.name);
                                absent += 1;
                            }
                            Some(v) => {
                                assert!(applies, "{}", c.name);
                                let want = reference_limiting_hs(&s, o, &c.name);
                                assert_eq!(
                                    v.map(f64::to_bits),
                                    want.map(f64::to_bits),
                                    "{}",
                                    c.name
                                );
                                finite += usize::from(v.is_some_and(|x| x > 0.0));
                            }
                        }
                    }
                }
            }
        }
        assert!(finite > 0 && absent > 0, "{finite} limits, {absent} absent");
        groups.remove().unwrap();
    }

    #[test]
    fn a_shard_folds_only_its_own_speeds_and_headings() {
        let mut s = small_study();
        s.conditions.truncate(2);
        // 2 seas x 4 headings x 2 speeds = 16 conditions; shard 1/3 holds
        // conditions 0, 3, 6, ...: some (speed, heading) have one sea state,
        // some none.
        let rs = results(&s, Some((1, 3)), 11);
        let dir = tempfile::tempdir().unwrap();
        let reference = reference_table(&s, &rs);
        reference
            .write_csv(&dir.path().join("reference.csv"))
            .unwrap();
        let expected = std::fs::read_to_string(dir.path().join("reference.csv")).unwrap();
        let (text, out) = fold_and_write(&s, &rs, dir.path(), 1 << 20);
        assert_eq!(text, expected);
        assert!(out.rows < s.stations.len() * s.headings.len() * s.speeds.len());
    }

    #[test]
    fn a_case_out_of_order_is_an_error_not_a_wrong_table() {
        let s = small_study();
        let mut rs = results(&s, None, 3);
        // Move a case of the first (speed, heading) to the end.
        let first = rs.remove(0);
        rs.push(first);
        let dir = tempfile::tempdir().unwrap();
        let mut fold = OperabilityFold::new(&s, &dir.path().join(SPILL_NAME)).unwrap();
        let err = rs.iter().try_for_each(|r| fold.push(r)).unwrap_err();
        assert!(matches!(err, Error::Internal(_)), "{err}");
    }

    /// The estimate against the whole-process runs it was calibrated on
    /// (`mii-sweep --threads N`, idle 2-core machine, docs/performance.md):
    /// default study without plots 1.18 s on 1 thread and 0.67 s on 2, with
    /// plots 1.76 s and 1.05 s; 10x headings without plots 12.2 s and 6.7 s;
    /// peak memory 46-47 MB and the same within a few MB for 10x the cases;
    /// the time domain 7.4-7.7 s and 57 MB with 18 000-sample records on 2
    /// threads.
    #[test]
    fn estimates_match_the_measured_runs() {
        let mut s = Study::builtin_default().unwrap();
        s.plots = false;
        let close = |est: f64, measured: f64| (est / measured - 1.0).abs() < 0.15;
        for (threads, measured) in [(1, 1.18), (2, 0.67)] {
            let e = estimate(&s, threads);
            assert!(close(e.seconds, measured), "{threads} threads: {e:?}");
            assert!(close(e.memory_mb, 46.5), "{e:?}");
        }
        s.plots = true;
        for (threads, measured) in [(1, 1.76), (2, 1.05)] {
            let e = estimate(&s, threads);
            assert!(
                close(e.seconds, measured),
                "{threads} threads, plots: {e:?}"
            );
        }
        s.plots = false;
        let mut headings = s.clone();
        headings.headings = (0..240)
            .map(|i| (1.5 * f64::from(i)).to_radians())
            .collect();
        headings.headings_deg = (0..240).map(|i| 1.5 * f64::from(i)).collect();
        headings.heading_weights = vec![1.0 / 240.0; 240];
        for (threads, measured) in [(1, 12.2), (2, 6.7)] {
            let e = estimate(&headings, threads);
            assert!(
                close(e.seconds, measured),
                "{threads} threads, 10x headings: {e:?}"
            );
            let growth = e.memory_mb - estimate(&s, threads).memory_mb;
            assert!(
                (0.0..5.0).contains(&growth),
                "memory +{growth} MB for 10x the cases"
            );
        }
        let mut time = s.clone();
        time.method = crate::study::Method::Time;
        let e = estimate(&time, 2);
        assert!(close(e.memory_mb, 57.3), "time domain: {e:?}");
        assert!(close(e.seconds, 7.6), "time domain: {e:?}");
        assert!(
            e.memory_mb > estimate(&time, 1).memory_mb,
            "record buffers per thread"
        );
        assert!(e.seconds > estimate(&s, 2).seconds, "{e:?}");
    }

    /// What `run_blocks` hands to the sink: per condition, its index and
    /// per case the key and the bits of the spectral total.
    fn sunk(
        study: &Study,
        threads: usize,
        block: Option<usize>,
    ) -> Vec<(usize, Vec<(CaseKey, u64)>)> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut out = vec![];
        let opts = SweepOptions { block, shard: None };
        pool.install(|| {
            run_blocks(
                study,
                &opts,
                |rs| {
                    assert!(rs.iter().all(|r| r.condition == rs[0].condition));
                    out.push((
                        rs[0].condition,
                        rs.iter()
                            .map(|r| {
                                let total = r.spectral.as_ref().map_or(0.0, |m| m.total);
                                (r.key.unwrap(), total.to_bits())
                            })
                            .collect(),
                    ));
                    Ok(())
                },
                &|_| {},
            )
        })
        .unwrap();
        out
    }

    #[test]
    fn conditions_reach_the_sink_in_order_for_any_threads_and_window() {
        let mut s = small_study();
        s.stations.truncate(3);
        let reference = sunk(&s, 1, Some(1));
        let order: Vec<usize> = conditions(&s, None).iter().map(|c| c.index).collect();
        assert_eq!(reference.iter().map(|r| r.0).collect::<Vec<_>>(), order);
        let keys = matrix::cases_of(&s);
        for (_, cases) in &reference {
            assert_eq!(cases.iter().map(|c| c.0).collect::<Vec<_>>(), keys);
        }
        assert!(
            reference.iter().flat_map(|r| &r.1).any(|c| c.1 != 0),
            "some rates"
        );
        for threads in [1, 2, 3] {
            for block in [Some(1), Some(2), Some(5), None] {
                assert_eq!(
                    sunk(&s, threads, block),
                    reference,
                    "{threads} threads, window {block:?}"
                );
            }
        }
    }

    #[test]
    fn an_error_of_the_sink_stops_the_sweep() {
        let mut s = small_study();
        s.stations.truncate(2);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let mut calls = 0;
        let r = pool.install(|| {
            run_blocks(
                &s,
                &SweepOptions::default(),
                |_| {
                    calls += 1;
                    if calls == 3 {
                        Err(Error::Internal("stop".into()))
                    } else {
                        Ok(())
                    }
                },
                &|_| {},
            )
        });
        assert!(matches!(r, Err(Error::Internal(m)) if m == "stop"));
        assert_eq!(calls, 3);
    }

    #[test]
    fn the_default_window_keeps_every_thread_busy() {
        let mut s = small_study();
        assert_eq!(s.cases_per_condition(), 5);
        assert_eq!(crate::sweep::default_block(&s, 2), 256);
        // 2 000 cases per condition: still two conditions per thread.
        let st = s.stations[0].clone();
        s.stations = (0..2000).map(|_| st.clone()).collect();
        assert_eq!(crate::sweep::default_block(&s, 2), 4);
        assert_eq!(crate::sweep::default_block(&s, 3), 6);
    }

    #[test]
    fn a_small_study_leaves_exactly_its_outputs() {
        let mut s = small_study();
        s.conditions.truncate(2);
        s.stations.truncate(2);
        s.plots = true;
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let o = run_study(&s, &target, &SweepOptions::default(), &|_| {}).unwrap();
        assert_eq!(o.cases, s.case_count());
        let mut names: Vec<String> = std::fs::read_dir(&target)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "cases.csv",
                "cases.parquet",
                "operability.csv",
                "plots",
                "report.html",
                "summary.json"
            ]
        );
        // The report inlines each station's all-criteria polar as drawn.
        let html = std::fs::read_to_string(target.join("report.html")).unwrap();
        for st in &s.stations {
            let svg =
                std::fs::read_to_string(target.join("plots").join(format!("{}__all.svg", st.name)))
                    .unwrap();
            let body = &svg[svg.find("<svg").unwrap()..];
            assert!(html.contains(body.trim_end()), "{}", st.name);
        }
    }
}
