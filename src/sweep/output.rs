//! The outputs of a sweep: `cases.csv` (streamed) and `cases.parquet`,
//! `operability.csv`, `summary.json`, polar plots and `report.html`, all in
//! an output folder that appears only when everything succeeded.

use super::matrix::{self, Condition};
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
    Colormap, Column, ColumnKind, ColumnSpec, CsvAppender, PolarPlot, PolarSpec, PolarValues,
    ReportPage, SummaryItem, Table, TableSchema, Value, csv_to_parquet,
};
use serde_json::json;
use std::collections::BTreeMap;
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

/// What the operability step keeps of a case.
#[derive(Clone, Debug)]
struct Verdict {
    condition: Condition,
    station: usize,
    person: usize,
    footprint: usize,
    /// Criterion index and ratio per evaluated criterion (`None`: failed case).
    ratios: Option<Vec<(u16, f64)>>,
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

/// Run a study and write every output into `target`.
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
    let mut groups: BTreeMap<GroupKey, Group> = BTreeMap::new();
    let mut failed = 0u64;
    run_blocks(
        study,
        opts,
        |block| {
            for r in block {
                append_case(&mut csv, study, r)?;
                let k = r.key.expect("keys");
                let c = matrix::condition(study, r.condition);
                failed += u64::from(r.error.is_some());
                fold(
                    &mut groups,
                    Verdict {
                        condition: c,
                        station: k.station,
                        person: k.person,
                        footprint: k.footprint,
                        ratios: r.error.is_none().then(|| compact(study, &r.evaluation)),
                    },
                );
            }
            Ok(())
        },
        progress,
    )?;
    let cases = csv.finish()?;
    csv_to_parquet(&csv_path, &dir.file("cases.parquet"), &schema)?;
    let compute_s = started.elapsed().as_secs_f64();
    let (op_table, groups) = operability(study, groups)?;
    op_table.write_csv(&dir.file("operability.csv"))?;
    let summary = summary_json(study, &groups, cases, failed, compute_s)?;
    write_json(&dir.file("summary.json"), &summary)?;
    let plots = if study.plots {
        draw_polars(study, &groups, &dir.file("plots"))?
    } else {
        vec![]
    };
    write_report(study, &op_table, &summary, &plots, &dir.file("report.html"))?;
    let output = dir.commit()?;
    Ok(SweepOutcome {
        output,
        summary,
        cases,
        failed,
    })
}

/// Operability of one (station, person, footprint, speed, heading).
#[derive(Clone, Debug)]
struct Group {
    station: usize,
    person: usize,
    footprint: usize,
    speed: usize,
    heading: usize,
    /// Per sea condition of the group: its index and compact ratios.
    entries: Vec<(usize, Vec<(u16, f64)>)>,
}

/// A case's criterion ratios as (index into the study's criteria, ratio):
/// kept per case for the operability tables, so compact.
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

impl Group {
    /// The group's sea-state outcomes, built when needed.
    fn outcomes(&self, study: &Study) -> Vec<SeaStateOutcome> {
        self.entries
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
            .collect()
    }
}

type GroupKey = (usize, usize, usize, usize, usize);

/// Fold one case into its (station, person, footprint, speed, heading) group.
fn fold(map: &mut BTreeMap<GroupKey, Group>, v: Verdict) {
    let key = (
        v.station,
        v.person,
        v.footprint,
        v.condition.speed,
        v.condition.heading,
    );
    let g = map.entry(key).or_insert_with(|| Group {
        station: v.station,
        person: v.person,
        footprint: v.footprint,
        speed: v.condition.speed,
        heading: v.condition.heading,
        entries: vec![],
    });
    if let Some(r) = v.ratios {
        g.entries.push((v.condition.sea, r));
    }
}

fn operability(study: &Study, map: BTreeMap<GroupKey, Group>) -> Result<(Table, Vec<Group>)> {
    let groups: Vec<Group> = map.into_values().collect();
    let mut b = OpColumns::default();
    for g in &groups {
        b.station.push(study.stations[g.station].name.clone());
        b.person.push(study.persons[g.person].name.clone());
        b.footprint.push(study.footprints[g.footprint].name.clone());
        b.speed.push(study.speeds_kn[g.speed]);
        b.heading.push(study.headings_deg[g.heading]);
        let outcomes = g.outcomes(study);
        if outcomes.is_empty() {
            b.limiting.push(None);
            b.limiting_hs.push(None);
            b.criterion.push(None);
            b.pto.push(None);
            b.hs_lim.push(None);
            b.all_pass.push(false);
            continue;
        }
        let ls = limiting_sea_state(&outcomes)?;
        let pto = percent_time_operable(&outcomes)?;
        b.all_pass.push(ls.first_failing.is_none());
        b.limiting.push(ls.limiting.clone());
        b.limiting_hs.push(ls.limiting_hs);
        b.criterion
            .push(ls.limiting_criterion.clone().or(ls.closest.clone()));
        b.pto.push(Some(pto.percent));
        b.hs_lim.push(limiting_hs_all(study, g));
    }
    let table = Table::new(vec![
        Column::str("station", b.station),
        Column::str("person", b.person),
        Column::str("footprint", b.footprint),
        Column::f64("speed_kn", b.speed),
        Column::f64("heading_deg", b.heading),
        Column::str_nullable("limiting_sea_state", b.limiting),
        Column::f64_nullable("limiting_sea_state_hs_m", b.limiting_hs),
        Column::str_nullable("limiting_criterion", b.criterion),
        Column::f64_nullable("limiting_hs_m", b.hs_lim),
        Column::bool("all_sea_states_pass", b.all_pass),
        Column::f64_nullable("pto_percent", b.pto),
    ])?;
    Ok((table, groups))
}

#[derive(Default)]
struct OpColumns {
    station: Vec<String>,
    person: Vec<String>,
    footprint: Vec<String>,
    speed: Vec<f64>,
    heading: Vec<f64>,
    limiting: Vec<Option<String>>,
    limiting_hs: Vec<Option<f64>>,
    criterion: Vec<Option<String>>,
    pto: Vec<Option<f64>>,
    hs_lim: Vec<Option<f64>>,
    all_pass: Vec<bool>,
}

/// The ratio model of a criterion (how its ratio grows with Hs).
fn ratio_model(study: &Study, name: &str) -> RatioModel {
    match study
        .criteria
        .criteria
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.quantity)
    {
        Some(Quantity::MiiRate) => RatioModel::RiceRate,
        Some(
            Quantity::Roll
            | Quantity::Pitch
            | Quantity::VerticalAcceleration
            | Quantity::LateralAcceleration,
        ) => RatioModel::Proportional,
        _ => RatioModel::Linear,
    }
}

/// Limiting Hs of one criterion in a group (m): `None` when it cannot be
/// computed; the highest Hs when never reached; 0 when failing from the lowest.
fn limiting_hs_of(study: &Study, g: &Group, criterion: &str) -> Option<f64> {
    let mut pts: Vec<(f64, f64)> = g
        .outcomes(study)
        .iter()
        .filter_map(|o| {
            o.ratios
                .iter()
                .find(|r| r.name == criterion)
                .map(|r| (o.hs, r.ratio.max(1e-12)))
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

fn criterion_names(study: &Study, g: &Group) -> Vec<String> {
    let mut names: Vec<String> = g
        .entries
        .iter()
        .flat_map(|(_, r)| {
            r.iter()
                .map(|(i, _)| study.criteria.criteria[*i as usize].name.clone())
        })
        .collect();
    names.sort();
    names.dedup();
    names
}

fn limiting_hs_all(study: &Study, g: &Group) -> Option<f64> {
    criterion_names(study, g)
        .iter()
        .filter_map(|n| limiting_hs_of(study, g, n))
        .min_by(f64::total_cmp)
}

fn summary_json(
    study: &Study,
    groups: &[Group],
    cases: u64,
    failed: u64,
    compute_s: f64,
) -> Result<serde_json::Value> {
    let speed_w = Weights::new(&study.speed_weights, "speed weights")?;
    let heading_w = Weights::new(&study.heading_weights, "heading weights")?;
    let mut per_station = serde_json::Map::new();
    let mut all = vec![];
    for (si, st) in study.stations.iter().enumerate() {
        for &pi in &st.persons {
            for fi in 0..study.footprints.len() {
                let mut grid = vec![vec![0.0; study.headings.len()]; study.speeds.len()];
                let mut complete = true;
                for g in groups
                    .iter()
                    .filter(|g| g.station == si && g.person == pi && g.footprint == fi)
                {
                    match percent_time_operable(&g.outcomes(study)) {
                        Ok(p) => grid[g.speed][g.heading] = p.percent,
                        Err(_) => complete = false,
                    }
                }
                let oi = if complete {
                    Some(operability_index(&grid, Some(&speed_w), Some(&heading_w))?)
                } else {
                    None
                };
                if let Some(v) = oi {
                    all.push(v);
                }
                let key = if study.persons.len() * study.footprints.len() == 1 {
                    st.name.clone()
                } else {
                    format!(
                        "{}/{}/{}",
                        st.name, study.persons[pi].name, study.footprints[fi].name
                    )
                };
                per_station.insert(key, json!({ "operability_index_percent": oi }));
            }
        }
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

/// Draw the polars: per station (first person and footprint), the limiting
/// Hs over all criteria and per criterion. Returns (caption, svg) for the report.
fn draw_polars(study: &Study, groups: &[Group], dir: &Path) -> Result<Vec<(String, String)>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })?;
    let mut jobs: Vec<(usize, Option<String>)> = vec![];
    let names = groups
        .first()
        .map(|g| criterion_names(study, g))
        .unwrap_or_default();
    for si in 0..study.stations.len() {
        jobs.push((si, None));
        for n in &names {
            jobs.push((si, Some(n.clone())));
        }
    }
    use rayon::prelude::*;
    let hs_max = study.conditions.iter().map(|c| c.hs).fold(0.0, f64::max);
    let drawn: Vec<Result<(String, String)>> = jobs
        .par_iter()
        .map(|(si, crit)| {
            let st = &study.stations[*si];
            let pi = st.persons[0];
            let mut cells = vec![None; study.headings.len() * study.speeds.len()];
            for g in groups
                .iter()
                .filter(|g| g.station == *si && g.person == pi && g.footprint == 0)
            {
                let v = match crit {
                    None => limiting_hs_all(study, g),
                    Some(n) => limiting_hs_of(study, g, n),
                };
                cells[g.heading * study.speeds.len() + g.speed] = v;
            }
            let what = crit.clone().unwrap_or_else(|| "all criteria".into());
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
            let stem = dir.join(format!(
                "{}__{}",
                st.name,
                crit.clone().unwrap_or_else(|| "all".into())
            ));
            plot.write_png_and_svg(&stem)?;
            Ok((
                format!("{}: limiting Hs, {what}", st.name),
                if crit.is_none() {
                    plot.render_svg()?
                } else {
                    String::new()
                },
            ))
        })
        .collect();
    drawn
        .into_iter()
        .collect::<Result<Vec<_>>>()
        .map(|v| v.into_iter().filter(|(_, s)| !s.is_empty()).collect())
}

fn write_report(
    study: &Study,
    op: &Table,
    summary: &serde_json::Value,
    plots: &[(String, String)],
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
        page.figure_svg(caption, svg)?;
    }
    page.end_figures();
    page.section("Operability").table(
        "Limiting sea state, criterion and percent time operable",
        op,
        Some(2000),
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

/// Estimated cost of a study on this machine (seconds per condition, bytes per case).
fn estimate(study: &Study) -> (f64, f64) {
    let per_cond = if study.method.time() {
        0.004
            + 2.0e-8
                * (study.record_s / study.dt)
                * study.cases_per_condition() as f64
                * f64::from(study.seeds)
    } else {
        0.0004 + 2.0e-6 * study.cases_per_condition() as f64
    };
    (per_cond, 200.0)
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
    let (per_cond, bytes_per_case) = estimate(&study);
    let est_s = per_cond * study.conditions_count() as f64 / n_threads as f64;
    if a.dry_run {
        let v = json!({
            "cases": cases, "conditions": study.conditions_count(), "threads": n_threads,
            "estimated_seconds": est_s, "estimated_memory_mb": 64.0 + bytes_per_case * cases as f64 / 1e6,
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
