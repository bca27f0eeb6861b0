//! The operability of one (case, speed, heading) group: its compact
//! verdicts per sea condition, its fixed-size row ([`GroupRow`]) and the
//! limiting Hs per criterion.

use super::*;

/// A case's criterion ratios as (index into the study's criteria, ratio):
/// kept per case until its (case, speed, heading) group is folded, so compact.
pub(crate) fn compact(study: &Study, ev: &criteria::sets::Evaluation) -> Vec<(u16, f64)> {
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
pub(crate) type Entries = Vec<(usize, Vec<(u16, f64)>)>;

/// The operability of one (case, speed, heading) group, computed when its
/// last sea condition is in. Names are indices into the study (sea
/// conditions, criteria), so the row has a fixed size on disk
/// ([`GroupRow::encode`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GroupRow {
    /// The limiting sea state (index into `Study::conditions`).
    pub(crate) limiting: Option<u32>,
    /// Its Hs, m.
    pub(crate) limiting_hs: Option<f64>,
    /// The limiting criterion (or, when all pass, the closest to its limit):
    /// index into the study's criteria.
    pub(crate) criterion: Option<u16>,
    /// The lowest limiting Hs over the criteria, m.
    pub(crate) hs_lim: Option<f64>,
    /// Every sea state passes.
    pub(crate) all_pass: bool,
    /// Percent time operable.
    pub(crate) pto: Option<f64>,
    /// Per criterion of the study: `None` when it has no ratio in any sea
    /// state of the group, else its limiting Hs (m; `None`: not computable).
    pub(crate) per_criterion: Vec<Option<Option<f64>>>,
}

/// Bytes of a [`GroupRow`] before its per-criterion part.
pub(crate) const ROW_FIXED_BYTES: usize = 1 + 4 + 9 + 2 + 9 + 9;

/// Bytes of an encoded [`GroupRow`] with `n_criteria` criteria.
pub(crate) fn row_bytes(n_criteria: usize) -> usize {
    ROW_FIXED_BYTES + 9 * n_criteria
}

pub(crate) fn put_opt(out: &mut Vec<u8>, v: Option<f64>, tag: u8) {
    out.push(if v.is_some() {
        tag
    } else {
        tag.saturating_sub(1)
    });
    out.extend_from_slice(&v.unwrap_or(0.0).to_le_bytes());
}

pub(crate) fn get_f64(b: &[u8]) -> f64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[..8]);
    f64::from_le_bytes(a)
}

impl GroupRow {
    /// The row of a group without any evaluated case.
    pub(crate) fn empty(n_criteria: usize) -> Self {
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
    pub(crate) fn encode(&self, out: &mut Vec<u8>) {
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
    pub(crate) fn decode(b: &[u8], n_criteria: usize) -> Self {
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
    pub(crate) fn compute(study: &Study, entries: &[(usize, Vec<(u16, f64)>)]) -> Result<Self> {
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
pub(crate) fn criterion_index(study: &Study, name: &str) -> Result<u16> {
    study
        .criteria
        .criteria
        .iter()
        .position(|c| c.name == name)
        .map(|i| i as u16)
        .ok_or_else(|| Error::Internal(format!("criterion {name:?} not in the study")))
}

/// The ratio model of a criterion (how its ratio grows with Hs).
pub(crate) fn ratio_model(study: &Study, criterion: u16) -> RatioModel {
    RatioModel::of(study.criteria.criteria[criterion as usize].quantity)
}

/// Limiting Hs of one criterion in a group (m): `None` when it cannot be
/// computed; the highest Hs when never reached; 0 when failing from the lowest.
pub(crate) fn limiting_hs_of(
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
