//! The one output pipeline of a sweep: condition records in, in condition
//! order (from a run, from checkpoints on `--resume`, or from the parts of
//! `mii merge`), and out `cases.csv`, `cases.parquet`, `operability.csv`,
//! `summary.json`, the polars, `report.html` and `timings.json`. Whatever
//! the records came from, the files are written by this code alone, so a
//! merge or a resumed run has the bytes of a single run.

use super::*;

/// The outputs being written: `cases.csv` streamed and the operability
/// groups folded as condition records arrive.
pub(crate) struct Pipeline<'a> {
    study: &'a Study,
    digest: String,
    csv_path: PathBuf,
    csv: CsvAppender,
    fold: OperabilityFold<'a>,
    keys: Vec<CaseKey>,
    schema: TableSchema,
    failed: u64,
    /// The next condition expected when every condition is fed (a merge or
    /// a whole run): records out of order are an error.
    next: Option<usize>,
}

/// What the pipeline leaves for the caller.
pub(crate) struct Written {
    pub(crate) summary: serde_json::Value,
    pub(crate) cases: u64,
    pub(crate) failed: u64,
}

impl<'a> Pipeline<'a> {
    /// Starts the outputs in `dir`'s staging folder. `digest` is the
    /// study's ([`Study::digest`]), recorded in `summary.json`.
    pub(crate) fn new(study: &'a Study, dir: &OutputDir, digest: &str) -> Result<Self> {
        let schema = case_schema()?;
        let csv_path = dir.file("cases.csv");
        Ok(Self {
            study,
            digest: digest.to_string(),
            csv: CsvAppender::create(&csv_path, schema.clone())?,
            csv_path,
            fold: OperabilityFold::new(study, &dir.file(SPILL_NAME))?,
            keys: matrix::cases_of(study),
            schema,
            failed: 0,
            next: Some(0),
        })
    }

    /// Takes one condition's record (conditions in order, every one of the
    /// study's once).
    pub(crate) fn push(&mut self, rec: &ConditionRecord) -> Result<()> {
        if self.next != Some(rec.condition) {
            return Err(Error::Internal(format!(
                "condition {} arrives where condition {} was expected",
                rec.condition,
                self.next.map_or("none".into(), |n| n.to_string())
            )));
        }
        if rec.cases.len() != self.keys.len() {
            return Err(Error::Internal(format!(
                "condition {} has {} cases, the study {} per condition",
                rec.condition,
                rec.cases.len(),
                self.keys.len()
            )));
        }
        for (c, k) in rec.cases.iter().zip(&self.keys) {
            append_cells(&mut self.csv, &c.cells)?;
            self.failed += u64::from(c.failed);
            self.fold
                .push_case(rec.condition, *k, c.failed, &c.ratios)?;
        }
        self.next = Some(rec.condition + 1);
        Ok(())
    }

    /// Writes the rest of the outputs once every condition is in;
    /// `started` is when the work began (for `timings.json`).
    pub(crate) fn finish(self, dir: &OutputDir, started: Instant) -> Result<Written> {
        let study = self.study;
        if self.next != Some(study.conditions_count()) {
            return Err(Error::Internal(format!(
                "the outputs were finished after {} of {} conditions",
                self.next.unwrap_or(0),
                study.conditions_count()
            )));
        }
        let cases = self.csv.finish()?;
        let failed = self.failed;
        let mut groups = self.fold.finish()?;
        reports::csv_to_parquet_with_metadata(
            &self.csv_path,
            &dir.file("cases.parquet"),
            &self.schema,
            &parquet_metadata(study)?,
        )?;
        let compute_s = started.elapsed().as_secs_f64();
        let op = write_operability(study, &mut groups, &dir.file("operability.csv"))?;
        let summary = summary_json(study, &self.digest, &groups.keys, &op.index, cases, failed)?;
        write_json(&dir.file("summary.json"), &summary)?;
        let comparison = write_comparison(study, &mut groups, &dir.file("comparison.csv"))?;
        let plots = if study.plots {
            draw_polars(study, &mut groups, &op.criteria, &dir.file("plots"))?
        } else {
            vec![]
        };
        let envelope_plots = match (&op.envelope, study.plots) {
            (Some(env), true) => draw_envelopes(study, &groups.keys, env, &dir.file("plots"))?,
            _ => vec![],
        };
        let comparison_plots = match (&comparison, study.plots) {
            (Some(c), true) => draw_comparisons(study, &groups.keys, c, &dir.file("plots"))?,
            _ => vec![],
        };
        let keys = groups.keys.clone();
        groups.remove()?;
        write_report(
            study,
            &ReportParts {
                op: &op,
                summary: &summary,
                plots: &plots,
                envelope_plots: &envelope_plots,
                comparison: comparison.as_ref(),
                comparison_plots: &comparison_plots,
                keys: &keys,
            },
            &dir.file("report.html"),
        )?;
        // Timings in their own file: every other file is the same, byte for
        // byte, for any number of threads, shards or interruptions.
        write_json(
            &dir.file("timings.json"),
            &json!({
                "compute_seconds": compute_s,
                "total_seconds": started.elapsed().as_secs_f64(),
                "threads": rayon::current_num_threads(),
            }),
        )?;
        Ok(Written {
            summary,
            cases,
            failed,
        })
    }
}
