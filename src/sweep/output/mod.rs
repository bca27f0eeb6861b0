//! The outputs of a sweep: `cases.csv` (streamed) and `cases.parquet`
//! (module `cases`), `operability.csv` (`operability`, from the groups
//! folded as the conditions stream: `groups`, `fold`, `spill`),
//! `summary.json` (`summary`), polar plots (`polars`) and `report.html`
//! (`report`), all in an output folder whose files appear only when
//! everything succeeded.

mod cases;
mod compare;
mod envelope;
mod fold;
mod groups;
mod merge;
mod operability;
mod pipeline;
mod polars;
mod record;
mod report;
mod spill;
pub(crate) mod summary;

use cases::*;
pub use cases::{case_schema, case_units};
use compare::*;
use envelope::*;
use fold::*;
use groups::*;
pub use merge::merge_parts;
use operability::*;
use pipeline::*;
use polars::*;
pub use record::ConditionRecord;
use record::*;
use report::*;
use spill::*;
use summary::*;

use super::journal::{
    self, CHECKPOINT_CASES, Identity, JournalWriter, RecordStream, conditions_per_chunk,
};
use super::matrix::{self, CaseKey};
use super::part::{
    PART_FILE, PART_FORMAT, PART_VERSION, PartConditions, PartFile, RECORDS_DIR, Shard, StudySource,
};
use super::{CaseResult, SweepOptions, run_blocks};
use crate::error::{Error, Result};
use crate::outdir::{OutputDir, RESUME_MARKER, write_json};
use crate::study::Study;
use criteria::events::Mode;
use criteria::operability::{
    HsLimit, HsLimitEstimate, RatioModel, SeaStateOutcome, Weights, limiting_hs_interpolated,
    limiting_hs_worst, limiting_sea_state, operability_index, percent_time_operable,
};
use reports::{
    Colormap, ColumnKind, ColumnSpec, CsvAppender, PolarPlot, PolarSpec, PolarValues, ReportPage,
    SummaryItem, Table, TableBuilder, TableSchema, Value, XyLine, XyPlot,
};
use serde_json::json;
use std::fs::File;
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Debug)]
/// A finished sweep.
pub struct SweepOutcome {
    /// The output folder.
    pub output: PathBuf,
    /// `summary.json` (of a part: its `part.json`).
    pub summary: serde_json::Value,
    /// Cases written.
    pub cases: u64,
    /// Cases that failed.
    pub failed: u64,
    /// What the user should be told (stale folders of killed runs removed).
    pub notices: Vec<String>,
    /// `(K, N)` when the output is a part.
    pub part: Option<(usize, usize)>,
}

/// The temporary file of the operability rows in the staging folder
/// (removed before the folder is committed).
const SPILL_NAME: &str = ".operability-groups.spill";

/// The checkpoint folder inside the staging folder (scratch, see
/// [`crate::outdir::SCRATCH_PREFIX`]); a part's records become its
/// `records/`.
pub const CHECKPOINT_DIR: &str = ".mii-checkpoint";

/// Rows of `operability.csv` shown in `report.html`.
const REPORT_ROWS: usize = 2000;

/// Run a study (or a shard of it, `opts.shard`) and write every output
/// into `target`.
///
/// Each condition's results are lowered to a [`ConditionRecord`] and
/// checkpointed (files of about [`CHECKPOINT_CASES`] cases in the staging
/// folder, each written whole and renamed), and a whole run hands them to
/// the one output pipeline (`pipeline.rs`). With `opts.resume` the checkpoints of an
/// interrupted run of the same study and shard are taken over: their
/// records are replayed through the pipeline and only the other conditions
/// run, so the outputs are the bytes of an uninterrupted run. A shard
/// writes a part instead of the outputs: `part.json`, its records and
/// `timings.json` ([`super::part`]).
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
    replace: bool,
    opts: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepOutcome> {
    let started = Instant::now();
    let mut dir = OutputDir::open(target, replace, opts.resume)?;
    let digest = study.digest();
    let id = Identity {
        study_sha256: digest.clone(),
        shard: opts.shard,
    };
    let checkpoints = dir.file(CHECKPOINT_DIR);
    let marker = dir.file(RESUME_MARKER);
    let done = if dir.resumed {
        check_marker(&marker, &id, target)?;
        journal::scan(&checkpoints, &id, &mut dir.notices)?
    } else {
        write_json(
            &marker,
            &json!({
                "what": "checkpoints of an interrupted mii-sweep: run it again with --resume to continue",
                "study_sha256": id.study_sha256,
                "part": id.describe(),
                "shard": id.shard.map(|(k, n)| [k, n]),
            }),
        )?;
        vec![]
    };
    let resumed_from: usize = done.iter().map(|c| c.conditions).sum();
    if dir.resumed {
        let total = super::conditions(study, opts.shard).len();
        dir.notices.push(format!(
            "{resumed_from} of {total} conditions taken from the checkpoints; computing the other {}",
            total.saturating_sub(resumed_from)
        ));
    }
    let result = run_and_write(study, &dir, &id, done, opts, started, progress);
    match result {
        Ok((summary, cases, failed)) => {
            let notices = dir.notices.clone();
            let output = dir.commit("mii-sweep")?;
            Ok(SweepOutcome {
                output,
                summary,
                cases,
                failed,
                notices,
                part: opts.shard,
            })
        }
        Err(e) => {
            let saved: usize = journal::scan(&checkpoints, &id, &mut vec![])
                .map(|c| c.iter().map(|c| c.conditions).sum())
                .unwrap_or(0);
            if saved == 0 {
                return Err(e);
            }
            Err(Error::config(
                target,
                format!(
                    "{e}; the {saved} conditions done so far are checkpointed in the output \
                     folder: run the same command with --resume to continue from there"
                ),
            ))
        }
    }
}

/// The checkpoints taken over are of this study and shard.
fn check_marker(marker: &Path, id: &Identity, target: &Path) -> Result<()> {
    let text = std::fs::read_to_string(marker).map_err(|e| Error::io(marker, e))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::config(marker, format!("unreadable resume marker: {e}")))?;
    let shard = id.shard.map(|(k, n)| json!([k, n])).unwrap_or_default();
    if v["study_sha256"] != json!(id.study_sha256) {
        return Err(Error::config(
            target,
            format!(
                "--resume: the interrupted run in this folder was of another study (digest {}, \
                 this one {}): run without --resume to start afresh (its checkpoints are then \
                 removed), or choose another output folder",
                v["study_sha256"], id.study_sha256
            ),
        ));
    }
    if v["shard"] != shard {
        return Err(Error::config(
            target,
            format!(
                "--resume: the interrupted run in this folder was {}, this one is {}: give the \
                 same --shard, or run without --resume to start afresh",
                v["part"].as_str().unwrap_or("?"),
                id.describe()
            ),
        ));
    }
    Ok(())
}

/// Replays the checkpointed conditions `done`, runs the others, and writes
/// the outputs (or the part) into `dir`'s staging folder; returns the
/// summary (of a part: `part.json`), the cases and the failed cases.
fn run_and_write(
    study: &Study,
    dir: &OutputDir,
    id: &Identity,
    done: Vec<journal::ChunkInfo>,
    opts: &SweepOptions,
    started: Instant,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(serde_json::Value, u64, u64)> {
    let checkpoints = dir.file(CHECKPOINT_DIR);
    let per_chunk = conditions_per_chunk(
        opts.checkpoint_cases.unwrap_or(CHECKPOINT_CASES),
        study.cases_per_condition(),
    );
    let mut journal = JournalWriter::new(
        &checkpoints,
        id.clone(),
        per_chunk,
        done.clone(),
        opts.abort_after_checkpoints,
    )?;
    let skip = journal.conditions();
    let mut pipeline = match opts.shard {
        None => Some(Pipeline::new(study, dir, &id.study_sha256)?),
        Some(_) => None,
    };
    let (mut cases, mut failed) = (0u64, 0u64);
    let mut stream = RecordStream::new(&checkpoints, done, id.clone());
    while let Some(rec) = stream.next_record()? {
        cases += rec.cases() as u64;
        failed += rec.failed() as u64;
        if let Some(p) = pipeline.as_mut() {
            p.push(&rec)?;
        }
    }
    if skip > 0 {
        progress(skip);
    }
    let run_opts = SweepOptions {
        skip,
        ..opts.clone()
    };
    run_blocks(
        study,
        &run_opts,
        |block| {
            let rec = ConditionRecord::lower(study, block)?;
            cases += rec.cases() as u64;
            failed += rec.failed() as u64;
            journal.push(&rec)?;
            if let Some(p) = pipeline.as_mut() {
                p.push(&rec)?;
            }
            Ok(())
        },
        progress,
    )?;
    let records = journal.finish()?;
    if let Some(p) = pipeline {
        let w = p.finish(dir, started)?;
        return Ok((w.summary, w.cases, w.failed));
    }
    // A part: its records, part.json and timings.json.
    let (k, n) = id.shard.unwrap_or((1, 1));
    let conds = super::conditions(study, id.shard);
    let records_dir = dir.file(RECORDS_DIR);
    std::fs::rename(&checkpoints, &records_dir).map_err(|e| Error::io(&records_dir, e))?;
    let source = StudySource {
        path: study.path.as_ref().map(|p| p.display().to_string()),
        cwd: std::env::current_dir()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
    };
    let part = PartFile {
        format: PART_FORMAT.into(),
        version: PART_VERSION,
        part: id.describe(),
        shard: Shard { k, n },
        study_sha256: id.study_sha256.clone(),
        study: source,
        mii_version: env!("CARGO_PKG_VERSION").into(),
        conditions: PartConditions {
            study_total: study.conditions_count(),
            count: conds.len(),
            first: conds.first().map_or(0, |c| c.index),
            last: conds.last().map_or(0, |c| c.index),
            rule: super::part::rule(k, n),
        },
        cases,
        failed_cases: failed,
        records,
        note: format!(
            "part {k} of {n} of a sweep: its condition records only (no operability, polars or \
             report); `mii merge` of all {n} parts writes the outputs of the whole study"
        ),
    };
    let summary =
        serde_json::to_value(&part).map_err(|e| Error::Internal(format!("{PART_FILE}: {e}")))?;
    write_json(&dir.file(PART_FILE), &summary)?;
    write_json(
        &dir.file("timings.json"),
        &json!({
            "part": id.describe(),
            "compute_seconds": started.elapsed().as_secs_f64(),
            "total_seconds": started.elapsed().as_secs_f64(),
            "threads": rayon::current_num_threads(),
        }),
    )?;
    Ok((summary, cases, failed))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::conditions;
    use crate::sweep::cost::estimate;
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
    fn reference_limiting_hs(study: &Study, o: &[SeaStateOutcome], name: &str) -> Option<HsLimit> {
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
        Some(
            limiting_hs_interpolated(&hs, &ratio, ratio_model(study, i))
                .ok()?
                .limit,
        )
    }

    /// `operability.csv` computed the straightforward way: every verdict of
    /// every group kept, then the criteria crate's functions on named
    /// outcomes, written as one table.
    fn reference_table(study: &Study, rs: &[CaseResult]) -> Table {
        let groups = reference_groups(study, rs);
        let (mut st, mut pe, mut fp, mut v, mut h) = (vec![], vec![], vec![], vec![], vec![]);
        let (mut lim, mut lim_hs, mut crit, mut hs_lim, mut status, mut pass, mut pto) =
            (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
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
                status.push(None);
                pass.push(false);
                pto.push(None);
                continue;
            }
            let ls = limiting_sea_state(o).unwrap();
            lim.push(ls.limiting.clone());
            lim_hs.push(ls.limiting_hs);
            // Criteria in study order, each with its limit.
            let limits: Vec<(String, HsLimit)> = study
                .criteria
                .criteria
                .iter()
                .filter_map(|c| {
                    reference_limiting_hs(study, o, &c.name).map(|l| (c.name.clone(), l))
                })
                .collect();
            let est: Vec<HsLimitEstimate> = limits
                .iter()
                .map(|l| HsLimitEstimate {
                    limit: l.1,
                    monotone: true,
                })
                .collect();
            let worst = limiting_hs_worst(&est);
            crit.push(match worst {
                Some((HsLimit::Finite(_), Some(i))) => Some(limits[i].0.clone()),
                Some((HsLimit::FailsFrom { .. }, Some(i))) => {
                    ls.limiting_criterion.clone().or(Some(limits[i].0.clone()))
                }
                _ => ls.limiting_criterion.clone().or(ls.closest.clone()),
            });
            hs_lim.push(match worst {
                Some((HsLimit::Finite(h), _)) => Some(h),
                _ => None,
            });
            status.push(worst.map(|w| match w.0 {
                HsLimit::Finite(_) => "within_studied",
                HsLimit::NotReached { .. } => "above_highest_studied",
                HsLimit::FailsFrom { .. } => "below_lowest_studied",
            }));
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
            Column::str_nullable("limiting_hs_status", status),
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
        let lim = |limit, max_ratio| Some(CriterionLimit { limit, max_ratio });
        let rows = [
            GroupRow::empty(n),
            GroupRow {
                limiting: Some(3),
                limiting_hs: Some(4.25),
                criterion: Some(0),
                hs_limit: Some(HsLimit::FailsFrom { from: 1.5 }),
                all_pass: true,
                pto: Some(87.5),
                per_criterion: vec![
                    None,
                    lim(None, 0.5),
                    lim(Some(HsLimit::Finite(3.5)), 1.25),
                    lim(Some(HsLimit::Finite(-0.0)), 7.0),
                    lim(Some(HsLimit::NotReached { up_to: 6.0 }), 0.75),
                ],
                per_tp: vec![],
            },
            GroupRow {
                limiting: None,
                limiting_hs: None,
                criterion: Some(4),
                hs_limit: Some(HsLimit::NotReached { up_to: 9.0 }),
                all_pass: false,
                pto: Some(0.0),
                per_criterion: vec![lim(Some(HsLimit::Finite(1e-300)), 1e-300); n],
                per_tp: vec![
                    TpLimit {
                        limit: Some(HsLimit::FailsFrom { from: 0.5 }),
                        criterion: Some(2),
                    },
                    TpLimit {
                        limit: None,
                        criterion: None,
                    },
                ],
            },
        ];
        for r in &rows {
            let mut b = vec![];
            r.encode(&mut b);
            assert_eq!(b.len(), row_bytes_tp(n, r.per_tp.len()));
            let d = GroupRow::decode(&b, n);
            assert_eq!(&d, r);
            // Bit for bit (-0.0 == 0.0 would not tell).
            let bits = |g: &GroupRow| -> Vec<u64> {
                g.per_criterion
                    .iter()
                    .flatten()
                    .filter_map(|c| finite_hs(c.limit))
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
                                assert_eq!(v.limit, want, "{}", c.name);
                                let max = o
                                    .iter()
                                    .flat_map(|o| &o.ratios)
                                    .filter(|r| r.name == c.name)
                                    .map(|r| r.ratio)
                                    .fold(f64::NEG_INFINITY, f64::max);
                                assert_eq!(v.max_ratio.to_bits(), max.to_bits(), "{}", c.name);
                                finite += usize::from(finite_hs(v.limit).is_some());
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
    /// (`mii-sweep --threads N`, idle 2-core machine, 2026-12-17,
    /// docs/performance.md): default study without plots 0.97 s on 1
    /// thread (0.86-1.08) and 0.55 s on 2 (0.52-0.57), with plots 1.23 s
    /// and 0.72 s; 10x headings without plots 8.51 s and 4.83 s; peak
    /// memory 45 MB and 52 MB for 10x the cases; the time domain 4.36 s and
    /// 57 MB with 18 000-sample records on 2 threads.
    #[test]
    fn estimates_match_the_measured_runs() {
        let mut s = Study::builtin_default().unwrap();
        s.plots = false;
        let close = |est: f64, measured: f64| (est / measured - 1.0).abs() < 0.15;
        for (threads, measured) in [(1, 0.97), (2, 0.55)] {
            let e = estimate(&s, threads);
            assert!(close(e.seconds, measured), "{threads} threads: {e:?}");
            assert!(close(e.memory_mb, 46.5), "{e:?}");
        }
        s.plots = true;
        for (threads, measured) in [(1, 1.23), (2, 0.72)] {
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
        for (threads, measured) in [(1, 8.51), (2, 4.83)] {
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
        assert!(close(e.seconds, 4.36), "time domain: {e:?}");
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
        let opts = SweepOptions {
            block,
            ..SweepOptions::default()
        };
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

    /// `small_study` over a made-up scatter diagram: Hs 1 to 4 m at Tp 8
    /// and 11 s, and Hs 2 m alone at Tp 14 s.
    fn scatter_study() -> Study {
        let mut s = small_study();
        let base = s.conditions[0].clone();
        let mut cells = vec![];
        for (hs, tp) in [
            (1.0, 8.0),
            (2.0, 8.0),
            (3.0, 8.0),
            (4.0, 8.0),
            (1.0, 11.0),
            (2.5, 11.0),
            (4.0, 11.0),
            (2.0, 14.0),
        ] {
            let mut c = base.clone();
            c.label = format!("Hs{hs}-Tp{tp}");
            c.number = None;
            c.hs = hs;
            c.tp = tp;
            c.probability = 0.125;
            cells.push(c);
        }
        s.conditions = cells;
        s
    }

    #[test]
    fn the_envelope_is_the_limiting_hs_of_each_periods_cells() {
        let s = scatter_study();
        assert_eq!(tp_grid(&s), [8.0, 11.0, 14.0]);
        assert!(
            tp_grid(&small_study()).is_empty(),
            "an area's table: no envelope"
        );
        let rs = results(&s, None, 13);
        let reference = reference_groups(&s, &rs);
        let dir = tempfile::tempdir().unwrap();
        let (_, out) = fold_and_write(&s, &rs, dir.path(), 1 << 20);
        let env = out.envelope.as_ref().expect("an envelope");
        let text = std::fs::read_to_string(dir.path().join("envelope.csv")).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "station,person,footprint,speed_kn,heading_deg,tp_s,limiting_hs_m,limiting_hs_status,limiting_criterion"
        );
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), env.rows);
        assert_eq!(rows.len(), reference.len() * 3);
        let tp_of = |label: &str| s.conditions.iter().find(|c| c.label == label).unwrap().tp;
        let (mut finite, mut above, mut below) = (0, 0, 0);
        // operability.csv's limit of each group is the worst of its periods'.
        let op = std::fs::read_to_string(dir.path().join("operability.csv")).unwrap();
        let mut op_lines = op.lines();
        let header: Vec<&str> = op_lines.next().unwrap().split(',').collect();
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let (hs_col, status_col) = (col("limiting_hs_m"), col("limiting_hs_status"));
        let op_rows: Vec<Vec<&str>> = op_lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(op_rows.len(), reference.len());
        let mut overall = std::collections::BTreeMap::new();
        // Rows in operability.csv order: case, speed, heading, then Tp.
        for (g, ((k, speed, heading), o)) in reference.iter().enumerate() {
            let mut per_period = vec![];
            for (i, tp) in [8.0, 11.0, 14.0].into_iter().enumerate() {
                let r = &rows[3 * g + i];
                assert_eq!(r[0], s.stations[k.station].name);
                let num = |f: &str| f.parse::<f64>().unwrap();
                approx::assert_abs_diff_eq!(num(r[3]), s.speeds_kn[*speed]);
                approx::assert_abs_diff_eq!(num(r[4]), s.headings_deg[*heading]);
                approx::assert_abs_diff_eq!(num(r[5]), tp);
                let at: Vec<SeaStateOutcome> = o
                    .iter()
                    .filter(|o| (tp_of(&o.label) - tp).abs() < 1e-9)
                    .cloned()
                    .collect();
                let limits: Vec<(String, HsLimit)> = s
                    .criteria
                    .criteria
                    .iter()
                    .filter_map(|c| {
                        reference_limiting_hs(&s, &at, &c.name).map(|l| (c.name.clone(), l))
                    })
                    .collect();
                let est: Vec<HsLimitEstimate> = limits
                    .iter()
                    .map(|l| HsLimitEstimate {
                        limit: l.1,
                        monotone: true,
                    })
                    .collect();
                if let Some((limit, _)) = limiting_hs_worst(&est) {
                    per_period.push(HsLimitEstimate {
                        limit,
                        monotone: true,
                    });
                }
                match limiting_hs_worst(&est) {
                    None => assert_eq!(&r[6..], ["", "", ""], "{r:?}"),
                    Some((HsLimit::Finite(h), Some(c))) => {
                        let got: f64 = r[6].parse().unwrap();
                        approx::assert_relative_eq!(got, h, max_relative = 1e-12);
                        // Within the period's cells, never beyond them.
                        let his = at.iter().map(|o| o.hs).fold(0.0, f64::max);
                        assert!(got <= his + 1e-12, "{got} above {his}");
                        assert_eq!((r[7], r[8]), ("within_studied", limits[c].0.as_str()));
                        finite += 1;
                    }
                    Some((HsLimit::FailsFrom { .. }, Some(c))) => {
                        assert_eq!(
                            (r[6], r[7], r[8]),
                            ("", "below_lowest_studied", limits[c].0.as_str())
                        );
                        below += 1;
                    }
                    Some((HsLimit::NotReached { .. }, _)) => {
                        assert_eq!((r[6], r[7], r[8]), ("", "above_highest_studied", ""));
                        above += 1;
                    }
                    Some(w) => panic!("{w:?}"),
                }
            }
            let r = &op_rows[g];
            let (hs, status) = (r[hs_col], r[status_col]);
            match limiting_hs_worst(&per_period).map(|w| w.0) {
                Some(HsLimit::Finite(h)) => {
                    approx::assert_relative_eq!(
                        hs.parse::<f64>().unwrap(),
                        h,
                        max_relative = 1e-12
                    );
                    assert_eq!(status, "within_studied");
                }
                Some(HsLimit::FailsFrom { .. }) => {
                    assert_eq!((hs, status), ("", "below_lowest_studied"))
                }
                Some(HsLimit::NotReached { .. }) => {
                    assert_eq!((hs, status), ("", "above_highest_studied"))
                }
                None => assert_eq!((hs, status), ("", "")),
            }
            *overall.entry(status).or_insert(0) += 1;
        }
        assert!(
            finite > 0 && above > 0 && below > 0,
            "{finite} {above} {below}"
        );
        // The overall limits of the groups take every form.
        assert_eq!(overall.len(), 3, "{overall:?}");
        // The plot of the first case at speed 0 draws the table's values:
        // one line per heading with at least two drawn periods.
        let keys: Vec<CaseKey> = reference
            .keys()
            .map(|k| k.0)
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        let c = &env.plot_cases[0];
        let plot = envelope_plot(&s, &keys, env, c, 0).unwrap().unwrap();
        assert!(plot.title().starts_with(&s.stations[keys[0].station].name));
        for line in plot.lines() {
            let h: f64 = line
                .name
                .trim_start_matches("heading ")
                .trim_end_matches(" deg")
                .parse()
                .unwrap();
            for &(tp, hs) in &line.points {
                let r = rows
                    .iter()
                    .find(|r| {
                        r[0] == s.stations[keys[0].station].name
                            && r[3] == "0.0"
                            && (r[4].parse::<f64>().unwrap() - h).abs() < 1e-9
                            && (r[5].parse::<f64>().unwrap() - tp).abs() < 1e-9
                    })
                    .unwrap();
                let want = match r[7] {
                    "within_studied" => r[6].parse().unwrap(),
                    "below_lowest_studied" => 0.0,
                    // Drawn at the period's highest studied Hs.
                    _ => s
                        .conditions
                        .iter()
                        .filter(|c| (c.tp - tp).abs() < 1e-9)
                        .map(|c| c.hs)
                        .fold(0.0, f64::max),
                };
                approx::assert_relative_eq!(hs, want, max_relative = 1e-12);
            }
        }
        assert!(!plot.lines().is_empty());
    }

    #[test]
    fn a_comparison_is_each_variant_against_its_stations_reference() {
        let mut s = small_study();
        s.stations.truncate(3);
        let mut tuned = s.persons[0].clone();
        tuned.name = "tuned".into();
        s.persons.push(tuned);
        for st in &mut s.stations[..2] {
            st.persons = vec![0, 1];
        }
        let rs = results(&s, None, 17);
        let dir = tempfile::tempdir().unwrap();
        let (op_text, _) = fold_and_write(&s, &rs, dir.path(), 1 << 20);
        let mut fold = OperabilityFold::new(&s, &dir.path().join(SPILL_NAME)).unwrap();
        for r in &rs {
            fold.push(r).unwrap();
        }
        let mut groups = fold.finish().unwrap();
        let path = dir.path().join("comparison.csv");
        let cmp = write_comparison(&s, &mut groups, &path).unwrap().unwrap();
        // Stations 0 and 1 have two persons; station 2 one: no group.
        assert_eq!(cmp.total_groups, 2);
        assert_eq!(cmp.groups.len(), 2);
        let (nv, nh) = (s.speeds.len(), s.headings.len());
        assert_eq!(cmp.rows, 2 * nv * nh);
        // operability.csv by (station, person, speed, heading).
        let mut op = BTreeMap::new();
        let mut lines = op_text.lines();
        let oh: Vec<&str> = lines.next().unwrap().split(',').collect();
        let at = |h: &[&str], n: &str| h.iter().position(|c| *c == n).unwrap();
        for l in lines {
            let r: Vec<String> = l.split(',').map(String::from).collect();
            op.insert(
                (r[0].clone(), r[1].clone(), r[3].clone(), r[4].clone()),
                (
                    r[at(&oh, "pto_percent")].parse::<f64>().ok(),
                    r[at(&oh, "limiting_hs_m")].parse::<f64>().ok(),
                    r[at(&oh, "limiting_hs_status")].clone(),
                ),
            );
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let ch: Vec<&str> = lines.next().unwrap().split(',').collect();
        let (mut diffs, mut hs_diffs) = (0, 0);
        for l in lines {
            let r: Vec<&str> = l.split(',').collect();
            assert_eq!((r[2], r[4]), ("tuned", s.persons[0].name.as_str()));
            let key = |person: &str| {
                (
                    r[0].to_string(),
                    person.to_string(),
                    r[6].to_string(),
                    r[7].to_string(),
                )
            };
            let v = &op[&key(r[2])];
            let rf = &op[&key(r[4])];
            let num = |n: &str| r[at(&ch, n)].parse::<f64>().ok();
            assert_eq!(num("pto_percent"), v.0);
            assert_eq!(num("reference_pto_percent"), rf.0);
            match (v.0, rf.0) {
                (Some(a), Some(b)) => {
                    approx::assert_abs_diff_eq!(
                        num("pto_difference_pp").unwrap(),
                        a - b,
                        epsilon = 1e-12
                    );
                    diffs += usize::from((a - b).abs() > 1e-9);
                }
                _ => assert_eq!(num("pto_difference_pp"), None),
            }
            assert_eq!(num("limiting_hs_m"), v.1);
            assert_eq!(r[at(&ch, "limiting_hs_status")], v.2);
            assert_eq!(num("reference_limiting_hs_m"), rf.1);
            match (v.1, rf.1) {
                (Some(a), Some(b)) => {
                    approx::assert_abs_diff_eq!(
                        num("limiting_hs_difference_m").unwrap(),
                        a - b,
                        epsilon = 1e-12
                    );
                    hs_diffs += 1;
                }
                _ => assert_eq!(num("limiting_hs_difference_m"), None),
            }
        }
        assert!(diffs > 0 && hs_diffs > 0, "{diffs} {hs_diffs}");
        // The overlay: one line per variant, the drawn limits of each.
        let g = &cmp.groups[0];
        let plot = comparison_plot(&s, &groups.keys, g, 0).unwrap().unwrap();
        assert_eq!(plot.lines().len(), 2);
        for (line, v) in plot.lines().iter().zip(&g.variants) {
            assert_eq!(line.name, variant_label(&s, &groups.keys[v.case]));
            for &(h, hs) in &line.points {
                let i = s
                    .headings_deg
                    .iter()
                    .position(|d| (d.rem_euclid(360.0) - h).abs() < 1e-9)
                    .unwrap();
                approx::assert_abs_diff_eq!(hs, plot_hs(v.limit[i]).unwrap());
            }
        }
        let table =
            comparison_summary(&s, &groups.keys, &cmp, &vec![Some(50.0); groups.keys.len()])
                .unwrap();
        assert_eq!(table.n_rows(), 4, "two variants of two groups");
        groups.remove().unwrap();
    }

    #[test]
    fn a_small_study_leaves_exactly_its_outputs() {
        let mut s = small_study();
        s.conditions.truncate(2);
        s.stations.truncate(2);
        s.plots = true;
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out");
        let o = run_study(&s, &target, true, &SweepOptions::default(), &|_| {}).unwrap();
        assert_eq!(o.cases, s.case_count());
        let mut names: Vec<String> = std::fs::read_dir(&target)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                ".mii-manifest.json",
                "cases.csv",
                "cases.parquet",
                "limiting.csv",
                "operability.csv",
                "plots",
                "report.html",
                "summary.json",
                "timings.json"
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
