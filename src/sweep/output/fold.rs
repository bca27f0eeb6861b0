//! The operability fold during the sweep and the folded groups read back
//! one case at a time.

use super::*;

/// The operability fold during the sweep: the groups of the (speed,
/// heading) being evaluated, one per case; when the conditions move on to
/// another (speed, heading), every group is complete and its row goes to
/// the spill file.
pub(crate) struct OperabilityFold<'a> {
    pub(crate) study: &'a Study,
    /// The cases of a condition, sorted (the order of `operability.csv`).
    pub(crate) keys: Vec<CaseKey>,
    /// The (speed, heading) being folded.
    pub(crate) open: Option<(usize, usize)>,
    /// Its groups' entries, by position in `keys`.
    pub(crate) entries: Vec<Entries>,
    /// Per `speed * n_headings + heading`: its column in the spill (the
    /// spill holds, per folded (speed, heading), one row per key).
    pub(crate) columns: Vec<Option<usize>>,
    pub(crate) n_columns: usize,
    pub(crate) spill: Spill,
    pub(crate) buf: Vec<u8>,
    /// The envelope's peak periods ([`tp_grid`]).
    pub(crate) tps: Vec<f64>,
}

impl<'a> OperabilityFold<'a> {
    pub(crate) fn new(study: &'a Study, spill: &Path) -> Result<Self> {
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
        let tps = tp_grid(study);
        Ok(Self {
            study,
            entries: vec![Vec::new(); keys.len()],
            keys,
            open: None,
            columns: vec![None; study.speeds.len() * study.headings.len()],
            n_columns: 0,
            spill: Spill::create(
                spill,
                row_bytes_tp(study.criteria.criteria.len(), tps.len()),
            )?,
            buf: Vec::new(),
            tps,
        })
    }

    /// Folds one case in (cases arrive in condition order).
    #[cfg(test)]
    pub(crate) fn push(&mut self, r: &CaseResult) -> Result<()> {
        let k = r
            .key
            .ok_or_else(|| Error::Internal("a case without keys".into()))?;
        let ratios = compact(self.study, &r.evaluation);
        self.push_case(r.condition, k, r.error.is_some(), &ratios)
    }

    /// Folds one case in, given its condition, key, whether it failed and
    /// its criterion ratios (cases arrive in condition order).
    pub(crate) fn push_case(
        &mut self,
        condition: usize,
        k: CaseKey,
        failed: bool,
        ratios: &[(u16, f64)],
    ) -> Result<()> {
        if condition >= self.study.conditions_count() {
            return Err(Error::Internal(format!(
                "condition {condition} is not in the study ({} conditions)",
                self.study.conditions_count()
            )));
        }
        let n_criteria = self.study.criteria.criteria.len();
        if let Some((i, _)) = ratios.iter().find(|(i, _)| usize::from(*i) >= n_criteria) {
            return Err(Error::Internal(format!(
                "criterion {i} of condition {condition} is not in the study ({n_criteria} criteria)"
            )));
        }
        let c = matrix::condition(self.study, condition);
        if self.open != Some((c.speed, c.heading)) {
            self.close()?;
            let slot = c.speed * self.study.headings.len() + c.heading;
            if self.columns[slot].is_some() {
                return Err(Error::Internal(format!(
                    "condition {condition} comes after the sea conditions of its speed and heading were folded"
                )));
            }
            self.open = Some((c.speed, c.heading));
        }
        let p = self
            .keys
            .binary_search(&k)
            .map_err(|_| Error::Internal(format!("case {k:?} not in the case list")))?;
        if !failed {
            self.entries[p].push((c.sea, ratios.to_vec()));
        }
        Ok(())
    }

    /// Folds the groups of the open (speed, heading) into their rows.
    pub(crate) fn close(&mut self) -> Result<()> {
        let Some((speed, heading)) = self.open.take() else {
            return Ok(());
        };
        for e in &mut self.entries {
            let row = GroupRow::compute(self.study, e, &self.tps)?;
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
    pub(crate) fn finish(mut self) -> Result<FoldedGroups> {
        self.close()?;
        self.spill.finish_writing()?;
        Ok(FoldedGroups {
            tps: self.tps,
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
pub(crate) const READ_BUDGET_BYTES: usize = 1 << 20;

/// Every group's row, on disk: read back one case (or a few) at a time.
pub(crate) struct FoldedGroups {
    /// The envelope's peak periods ([`tp_grid`]), s.
    pub(crate) tps: Vec<f64>,
    /// Bytes of rows read at once ([`READ_BUDGET_BYTES`]).
    pub(crate) read_budget: usize,
    pub(crate) n_criteria: usize,
    pub(crate) n_headings: usize,
    /// The cases, sorted.
    pub(crate) keys: Vec<CaseKey>,
    /// Per `speed * n_headings + heading`: its column in the spill, if run.
    pub(crate) columns: Vec<Option<usize>>,
    pub(crate) n_columns: usize,
    pub(crate) spill: Spill,
}

/// The rows of the cases `first .. first + n` (positions in the sorted
/// keys), every column.
pub(crate) struct CaseRows {
    pub(crate) first: usize,
    pub(crate) n: usize,
    pub(crate) record: usize,
    pub(crate) buf: Vec<u8>,
}

impl FoldedGroups {
    /// Cases per read: as many as fit the read budget, at least one.
    pub(crate) fn chunk(&self) -> usize {
        (self.read_budget / (self.n_columns.max(1) * self.spill.record))
            .clamp(1, self.keys.len().max(1))
    }

    /// Reads the rows of cases `first .. first + n` into `rows`.
    pub(crate) fn read(&mut self, first: usize, n: usize, rows: &mut CaseRows) -> Result<()> {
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
    pub(crate) fn row(
        &self,
        rows: &CaseRows,
        p: usize,
        speed: usize,
        heading: usize,
    ) -> Option<GroupRow> {
        let c = self.columns[speed * self.n_headings + heading]?;
        let at = (c * rows.n + (p - rows.first)) * rows.record;
        Some(GroupRow::decode(
            &rows.buf[at..at + rows.record],
            self.n_criteria,
        ))
    }

    /// Deletes the spill file.
    pub(crate) fn remove(self) -> Result<()> {
        self.spill.remove()
    }
}
