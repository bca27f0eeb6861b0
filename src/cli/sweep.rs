//! `mii-sweep` (and `mii sweep`): load the study, check the work is
//! feasible, run it on a thread pool with progress, print the outcome, and
//! exit non-zero when any case failed.

use super::args::SweepArgs;
use super::progress::ConditionProgress;
use crate::study::Study;
use crate::sweep::cost::estimate;
use crate::sweep::{SweepOptions, conditions, output::run_study, parse_shard};
use anyhow::{Context, Result, bail};
use serde_json::json;
use std::process::ExitCode;

/// The most worker threads accepted (`--threads`), per available core.
pub const MAX_THREADS_PER_CORE: usize = 16;

/// The longest estimated run accepted without `--force`, s (7 days).
pub const MAX_ESTIMATED_S: f64 = 7.0 * 86_400.0;

/// Run `mii-sweep`.
pub fn sweep(a: SweepArgs) -> Result<ExitCode> {
    let study = match &a.study {
        None => Study::builtin_default()?,
        Some(p) if p.as_os_str() == "help" && !p.exists() => {
            bail!("\"help\" is not a study file: run `mii-sweep --help` for the usage")
        }
        Some(p) => Study::load(p)?,
    };
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let threads = a.threads.unwrap_or(0);
    if threads > MAX_THREADS_PER_CORE * cores {
        bail!(
            "--threads {threads}: more than {} ({MAX_THREADS_PER_CORE} per core on this machine's \
             {cores} cores); each thread keeps a record buffer, so this would only use memory",
            MAX_THREADS_PER_CORE * cores
        );
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let n_threads = pool.current_num_threads();
    let n_conditions = conditions(&study, shard).len();
    if n_conditions == 0 {
        let (k, n) = shard.unwrap_or((1, 1));
        bail!(
            "--shard {k}/{n}: this shard has no conditions (the study has {} conditions, fewer \
             than the {n} shards); use at most {} shards",
            study.conditions_count(),
            study.conditions_count()
        );
    }
    let cases = n_conditions as u64 * study.cases_per_condition() as u64;
    let est = estimate(&study, n_threads);
    let share = n_conditions as f64 / study.conditions_count().max(1) as f64;
    let est_s = est.seconds * share;
    if a.dry_run {
        let what = shard.map_or(String::new(), |(k, n)| format!("shard {k}/{n}: "));
        let v = json!({
            "cases": cases, "conditions": n_conditions, "threads": n_threads,
            "estimated_seconds": est_s, "estimated_memory_mb": est.memory_mb,
            "max_cases": study.max_cases,
            "shard": shard.map(|(k, n)| format!("{k}/{n}")),
        });
        if a.json {
            println!("{}", serde_json::to_string_pretty(&v)?);
        } else {
            println!(
                "{what}{cases} cases ({n_conditions} conditions x {} cases each) on {n_threads} threads",
                study.cases_per_condition()
            );
            if let Some((_, n)) = shard {
                println!(
                    "(the whole study: {} cases in {} conditions, {n} parts to merge with `mii merge`)",
                    study.case_count(),
                    study.conditions_count()
                );
            }
            println!(
                "estimated time {est_s:.1} s, memory {:.0} MB",
                est.memory_mb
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
    if est_s > MAX_ESTIMATED_S && !a.force {
        bail!(
            "{}: the study would take about {:.1} days on {n_threads} threads (estimated {est_s:.3e} s, \
             more than the {:.0}-day limit): reduce it, split it with --shard, or run with --force",
            study.label().display(),
            est_s / 86_400.0,
            MAX_ESTIMATED_S / 86_400.0
        );
    }
    if cases > study.max_cases && !a.force {
        bail!(
            "{}: the study has {cases} cases, more than its limit of {} ([limits] max_cases); estimated {est_s:.0} s. Run with --force to go on",
            study.label().display(),
            study.max_cases
        );
    }
    let target = a.out.clone().unwrap_or_else(|| study.output.clone());
    let quiet = a.quiet || a.json;
    let progress = ConditionProgress::new(n_conditions, quiet);
    let opts = SweepOptions {
        shard,
        resume: a.resume,
        checkpoint_cases: env_usize("MII_CHECKPOINT_CASES")?,
        abort_after_checkpoints: env_usize("MII_ABORT_AFTER_CHECKPOINTS")?,
        ..SweepOptions::default()
    };
    let outcome = pool.install(|| run_study(&study, &target, a.force, &opts, &|n| progress.add(n)));
    progress.finish();
    let outcome = outcome.context("sweep failed")?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.summary)?);
    }
    if !quiet {
        for n in study.notes.iter().chain(&outcome.notices) {
            eprintln!("notice: {n}");
        }
        match outcome.part {
            Some((k, n)) => eprintln!(
                "part {k} of {n}: {} cases ({} failed) -> {}; merge all {n} parts with `mii merge PART_DIR... --out DIR`",
                outcome.cases,
                outcome.failed,
                outcome.output.display()
            ),
            None => eprintln!(
                "{} cases ({} failed) -> {}; overall operability index {}",
                outcome.cases,
                outcome.failed,
                outcome.output.display(),
                outcome.summary["operability_index_percent"]["overall"]
                    .as_f64()
                    .map_or("n/a".into(), |v| format!("{v:.1} %"))
            ),
        }
    }
    if outcome.failed > 0 {
        let where_ = if outcome.part.is_some() {
            "cases.csv of the merged parts".to_string()
        } else {
            format!("{}/cases.csv", outcome.output.display())
        };
        eprintln!(
            "error: {} of {} cases failed (their reasons are in the error column of {where_})",
            outcome.failed, outcome.cases
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// A non-negative integer from the environment variable `name`, if set
/// (the hidden test knobs of the checkpoints).
fn env_usize(name: &str) -> Result<Option<usize>> {
    match std::env::var(name) {
        Ok(v) => {
            v.trim().parse().map(Some).with_context(|| {
                format!("environment variable {name}={v:?}: expected a whole number")
            })
        }
        Err(_) => Ok(None),
    }
}

/// The message of an error and its causes, each once (a cause whose text
/// the previous message already ends with is not repeated).
pub fn report(e: &anyhow::Error) -> String {
    let mut out: Vec<String> = Vec::new();
    for cause in e.chain() {
        let m = cause.to_string();
        if out.last().is_some_and(|prev| prev.ends_with(&m)) {
            continue;
        }
        out.push(m);
    }
    out.join(": ")
}
