//! `mii merge PART_DIR... --out DIR`: check that the folders are the N
//! parts of one study, load that study as the parts were run on it, and
//! write the outputs of the whole study ([`crate::sweep::output::merge_parts`]).

use super::args::MergeArgs;
use super::progress::ConditionProgress;
use crate::study::Study;
use crate::sweep::part::{Part, check_set};
use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// An absolute form of `p` (against the current folder), without touching
/// the file system beyond the current folder.
fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p)
        .with_context(|| format!("{}: cannot make the path absolute", p.display()))
}

/// Run `mii merge`.
pub fn merge(a: MergeArgs) -> Result<ExitCode> {
    let dirs: Vec<PathBuf> = a.parts.iter().map(|p| absolute(p)).collect::<Result<_>>()?;
    let out = absolute(&a.out)?;
    let study_arg = a.study.as_deref().map(absolute).transpose()?;
    let parts = dirs
        .iter()
        .map(|d| Part::read(d))
        .collect::<crate::error::Result<Vec<_>>>()?;
    let parts = check_set(parts)?;
    let same = |x: &Path, y: &Path| match (x.canonicalize(), y.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    if let Some(p) = parts.iter().find(|p| same(&p.dir, &out)) {
        bail!(
            "{}: --out is the folder of {}: write the merged outputs to another folder",
            out.display(),
            p.file.part
        );
    }
    let source = &parts[0].file.study;
    let study = match (&study_arg, &source.path) {
        (Some(p), _) => Study::load(p)?,
        (None, None) => Study::builtin_default()?,
        (None, Some(p)) => {
            // Load the study as the sweep did: the same path from the same
            // folder, so that the input files' labels in the outputs match.
            let rel = Path::new(p);
            if rel.is_relative() {
                std::env::set_current_dir(&source.cwd).with_context(|| {
                    format!(
                        "{}: the parts were run from folder {}, which cannot be entered here; \
                         give the study with --study FILE",
                        parts[0].dir.join("part.json").display(),
                        source.cwd
                    )
                })?;
            }
            Study::load(rel).with_context(|| {
                format!(
                    "{}: loading the study the parts were run on ({p} from {}); if it moved, \
                     give it with --study FILE",
                    parts[0].dir.join("part.json").display(),
                    source.cwd
                )
            })?
        }
    };
    let total = study.conditions_count();
    let quiet = a.quiet || a.json;
    let progress = ConditionProgress::new(total, quiet);
    let outcome =
        crate::sweep::output::merge_parts(&study, &parts, &out, a.force, &|n| progress.add(n));
    progress.finish();
    let outcome = outcome.context("merge failed")?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.summary)?);
    }
    if !quiet {
        for n in study.notes.iter().chain(&outcome.notices) {
            eprintln!("notice: {n}");
        }
        eprintln!(
            "{} parts, {} cases ({} failed) -> {}; overall operability index {}",
            parts.len(),
            outcome.cases,
            outcome.failed,
            outcome.output.display(),
            outcome.summary["operability_index_percent"]["overall"]
                .as_f64()
                .map_or("n/a".into(), |v| format!("{v:.1} %"))
        );
    }
    if outcome.failed > 0 {
        eprintln!(
            "error: {} of {} cases failed (their reasons are in the error column of {}/cases.csv)",
            outcome.failed,
            outcome.cases,
            outcome.output.display()
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
