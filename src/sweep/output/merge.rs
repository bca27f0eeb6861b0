//! `mii merge`: the parts of a sweep replayed, in condition order, through
//! the one output pipeline ([`Pipeline`]), so that the outputs are the bytes
//! of a single run of the study.
//!
//! Memory: one records file per part in memory at once (about
//! [`CHECKPOINT_CASES`] cases each), plus what the pipeline of a single run
//! holds; it does not grow with the number of cases.

use super::*;
use crate::sweep::part::Part;

/// Merges `parts` (checked by [`crate::sweep::part::check_set`], ordered by
/// K) of `study` into the outputs in `target`.
pub fn merge_parts(
    study: &Study,
    parts: &[Part],
    target: &Path,
    replace: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepOutcome> {
    let started = Instant::now();
    let digest = study.digest();
    let first = parts
        .first()
        .ok_or_else(|| Error::config("mii merge", "no part folder given"))?;
    if first.file.mii_version != env!("CARGO_PKG_VERSION") {
        return Err(Error::config(
            first.dir.join(PART_FILE),
            format!(
                "written by mii {}, this is mii {}: merge the parts with the mii that wrote them",
                first.file.mii_version,
                env!("CARGO_PKG_VERSION")
            ),
        ));
    }
    if first.file.study_sha256 != digest {
        return Err(Error::config(
            first.dir.join(PART_FILE),
            format!(
                "the parts were run on a study with digest {}, but the study loaded now has \
                 digest {digest}: the study file or one of its input files changed since, or it \
                 was loaded from another path (input files are named by path in the outputs)",
                first.file.study_sha256
            ),
        ));
    }
    let total = study.conditions_count();
    if first.file.conditions.study_total != total {
        return Err(Error::Internal(format!(
            "the parts say {} conditions, the study has {total}",
            first.file.conditions.study_total
        )));
    }
    let dir = OutputDir::create(target, replace)?;
    let mut pipeline = Pipeline::new(study, &dir, &digest)?;
    let mut streams: Vec<RecordStream> = parts
        .iter()
        .map(|p| {
            RecordStream::new(
                &p.dir.join(RECORDS_DIR),
                p.file.records.clone(),
                p.file.identity(),
            )
        })
        .collect();
    let n = streams.len();
    for i in 0..total {
        let (part, stream) = (&parts[i % n], &mut streams[i % n]);
        let rec = stream.next_record()?.ok_or_else(|| {
            Error::config(
                &part.dir,
                format!(
                    "{} ends before condition {i}: its records are incomplete",
                    part.file.part
                ),
            )
        })?;
        if rec.condition != i {
            return Err(Error::config(
                &part.dir,
                format!(
                    "{} holds condition {} where condition {i} belongs",
                    part.file.part, rec.condition
                ),
            ));
        }
        pipeline.push(&rec)?;
        progress(1);
    }
    for (p, s) in parts.iter().zip(&mut streams) {
        if s.next_record()?.is_some() {
            return Err(Error::config(
                &p.dir,
                format!("{} holds more conditions than its share", p.file.part),
            ));
        }
    }
    let w = pipeline.finish(&dir, started)?;
    let notices = dir.notices.clone();
    let output = dir.commit("mii-sweep")?;
    Ok(SweepOutcome {
        output,
        summary: w.summary,
        cases: w.cases,
        failed: w.failed,
        notices,
        part: None,
    })
}
