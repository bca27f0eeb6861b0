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
    /// The criterion that limits at [`hs_limit`](Self::hs_limit) (when no
    /// criterion reaches its limit, the one closest to it in the highest
    /// sea state): index into the study's criteria.
    pub(crate) criterion: Option<u16>,
    /// The limiting Hs on the worst ratio
    /// ([`criteria::operability::limiting_hs_worst`]); `None` without an
    /// evaluated sea state.
    pub(crate) hs_limit: Option<HsLimit>,
    /// Every sea state passes.
    pub(crate) all_pass: bool,
    /// Percent time operable.
    pub(crate) pto: Option<f64>,
    /// Per criterion of the study: `None` when it has no ratio in any sea
    /// state of the group.
    pub(crate) per_criterion: Vec<Option<CriterionLimit>>,
    /// Per peak period of a scatter-diagram seaway ([`tp_grid`]): the
    /// limiting Hs of the group's cells at that Tp (the envelope); empty for
    /// a study of tabulated sea states.
    pub(crate) per_tp: Vec<TpLimit>,
}

/// The limiting Hs of a group at one peak period: over the scatter cells
/// of that Tp only, on the worst ratio, never extrapolated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TpLimit {
    /// `None`: no evaluated cell at that Tp.
    pub(crate) limit: Option<HsLimit>,
    /// The criterion limiting there (index into the study's criteria;
    /// `None` when no criterion reaches its limit or without a limit).
    pub(crate) criterion: Option<u16>,
}

/// The peak periods of the envelope (s, ascending, distinct): those of a
/// scatter-diagram seaway's cells; empty when the sea states are an area's
/// table (their periods follow from Hs, so there is no envelope).
pub(crate) fn tp_grid(study: &Study) -> Vec<f64> {
    if study.conditions.is_empty() || study.conditions.iter().any(|c| c.number.is_some()) {
        return vec![];
    }
    let mut tps: Vec<f64> = study.conditions.iter().map(|c| c.tp).collect();
    tps.sort_by(f64::total_cmp);
    tps.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
    tps
}

/// One criterion's limit in a group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CriterionLimit {
    /// Its limiting Hs (`None`: not computable).
    pub(crate) limit: Option<HsLimit>,
    /// Its largest ratio over the group's sea states.
    pub(crate) max_ratio: f64,
}

/// The value a polar cell shows for a limit: the limiting Hs (m) when it is
/// within the studied sea states, the highest studied Hs when it is above
/// them (drawn at the top of the scale), 0 when below the lowest. For
/// drawing only: the tables give the value and [`hs_status`] apart.
pub(crate) fn plot_hs(limit: Option<HsLimit>) -> Option<f64> {
    limit.map(|l| match l {
        HsLimit::Finite(h) => h.max(0.0),
        HsLimit::NotReached { up_to } => up_to,
        HsLimit::FailsFrom { .. } => 0.0,
    })
}

/// The limiting Hs (m) when within the studied sea states.
pub(crate) fn finite_hs(limit: Option<HsLimit>) -> Option<f64> {
    match limit {
        Some(HsLimit::Finite(h)) => Some(h),
        _ => None,
    }
}

/// `limiting_hs_status` of a limit: `within_studied`,
/// `above_highest_studied` or `below_lowest_studied`.
pub(crate) fn hs_status(limit: &HsLimit) -> &'static str {
    match limit {
        HsLimit::Finite(_) => "within_studied",
        HsLimit::NotReached { .. } => "above_highest_studied",
        HsLimit::FailsFrom { .. } => "below_lowest_studied",
    }
}

/// Bytes of a [`GroupRow`] before its per-criterion part.
pub(crate) const ROW_FIXED_BYTES: usize = 1 + 4 + 9 + 2 + 9 + 9;

/// Bytes of one criterion's part: presence, limit, largest ratio.
pub(crate) const CRITERION_BYTES: usize = 1 + 9 + 8;

/// Bytes of one peak period's part: limit and criterion.
pub(crate) const TP_BYTES: usize = 9 + 2;

/// Bytes of an encoded [`GroupRow`] with `n_criteria` criteria (and no
/// peak periods).
pub(crate) fn row_bytes(n_criteria: usize) -> usize {
    ROW_FIXED_BYTES + CRITERION_BYTES * n_criteria
}

/// Bytes of an encoded [`GroupRow`] with `n_criteria` criteria and `n_tp`
/// peak periods.
pub(crate) fn row_bytes_tp(n_criteria: usize, n_tp: usize) -> usize {
    row_bytes(n_criteria) + TP_BYTES * n_tp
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

/// A limit in 9 bytes: a tag (0 none, 1 finite, 2 above, 3 below) and its
/// value.
fn put_limit(out: &mut Vec<u8>, l: Option<HsLimit>) {
    let (tag, v) = match l {
        None => (0, 0.0),
        Some(HsLimit::Finite(h)) => (1, h),
        Some(HsLimit::NotReached { up_to }) => (2, up_to),
        Some(HsLimit::FailsFrom { from }) => (3, from),
    };
    out.push(tag);
    out.extend_from_slice(&f64::to_le_bytes(v));
}

fn get_limit(b: &[u8]) -> Option<HsLimit> {
    let v = get_f64(&b[1..]);
    match b[0] {
        1 => Some(HsLimit::Finite(v)),
        2 => Some(HsLimit::NotReached { up_to: v }),
        3 => Some(HsLimit::FailsFrom { from: v }),
        _ => None,
    }
}

impl GroupRow {
    /// The row of a group without any evaluated case.
    #[cfg(test)]
    pub(crate) fn empty(n_criteria: usize) -> Self {
        Self::empty_tp(n_criteria, 0)
    }

    /// The row of a group without any evaluated case, with `n_tp` peak
    /// periods.
    pub(crate) fn empty_tp(n_criteria: usize, n_tp: usize) -> Self {
        Self {
            limiting: None,
            limiting_hs: None,
            criterion: None,
            hs_limit: None,
            all_pass: false,
            pto: None,
            per_criterion: vec![None; n_criteria],
            per_tp: vec![
                TpLimit {
                    limit: None,
                    criterion: None,
                };
                n_tp
            ],
        }
    }

    /// Appends the fixed-size little-endian form ([`row_bytes`]) to `out`.
    pub(crate) fn encode(&self, out: &mut Vec<u8>) {
        out.push(u8::from(self.all_pass));
        out.extend_from_slice(&self.limiting.unwrap_or(u32::MAX).to_le_bytes());
        put_opt(out, self.limiting_hs, 1);
        out.extend_from_slice(&self.criterion.unwrap_or(u16::MAX).to_le_bytes());
        put_limit(out, self.hs_limit);
        put_opt(out, self.pto, 1);
        for c in &self.per_criterion {
            out.push(u8::from(c.is_some()));
            put_limit(out, c.and_then(|c| c.limit));
            out.extend_from_slice(&c.map_or(0.0, |c| c.max_ratio).to_le_bytes());
        }
        for t in &self.per_tp {
            put_limit(out, t.limit);
            out.extend_from_slice(&t.criterion.unwrap_or(u16::MAX).to_le_bytes());
        }
    }

    /// The row encoded in `b` (exactly [`row_bytes_tp`] long: the number of
    /// peak periods follows from the length).
    pub(crate) fn decode(b: &[u8], n_criteria: usize) -> Self {
        let tp_at = row_bytes(n_criteria);
        let n_tp = b.len().saturating_sub(tp_at) / TP_BYTES;
        let opt = |at: usize| (b[at] != 0).then(|| get_f64(&b[at + 1..]));
        let limiting = u32::from_le_bytes([b[1], b[2], b[3], b[4]]);
        let criterion = u16::from_le_bytes([b[14], b[15]]);
        Self {
            all_pass: b[0] != 0,
            limiting: (limiting != u32::MAX).then_some(limiting),
            limiting_hs: opt(5),
            criterion: (criterion != u16::MAX).then_some(criterion),
            hs_limit: get_limit(&b[16..]),
            pto: opt(25),
            per_criterion: (0..n_criteria)
                .map(|i| {
                    let at = ROW_FIXED_BYTES + CRITERION_BYTES * i;
                    (b[at] != 0).then(|| CriterionLimit {
                        limit: get_limit(&b[at + 1..]),
                        max_ratio: get_f64(&b[at + 10..]),
                    })
                })
                .collect(),
            per_tp: (0..n_tp)
                .map(|i| {
                    let at = tp_at + TP_BYTES * i;
                    let c = u16::from_le_bytes([b[at + 9], b[at + 10]]);
                    TpLimit {
                        limit: get_limit(&b[at..]),
                        criterion: (c != u16::MAX).then_some(c),
                    }
                })
                .collect(),
        }
    }

    /// The operability of a group from its evaluated sea conditions; `tps`
    /// the envelope's peak periods ([`tp_grid`]).
    pub(crate) fn compute(
        study: &Study,
        entries: &[(usize, Vec<(u16, f64)>)],
        tps: &[f64],
    ) -> Result<Self> {
        let n = study.criteria.criteria.len();
        if entries.is_empty() {
            return Ok(Self::empty_tp(n, tps.len()));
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
        let mut per_criterion: Vec<Option<CriterionLimit>> = vec![None; n];
        for (_, ratios) in entries {
            for &(i, r) in ratios {
                let c = per_criterion[i as usize].get_or_insert(CriterionLimit {
                    limit: None,
                    max_ratio: r,
                });
                c.max_ratio = c.max_ratio.max(r);
            }
        }
        // Each criterion's limit at each peak period of a scatter diagram
        // (rows: `tps`; none for an area's table), computed once for both
        // the envelope and the criteria's limits.
        let at_tps: Vec<Vec<Option<HsLimitEstimate>>> = tps
            .iter()
            .map(|&tp| {
                let at_tp = at_period(study, tp);
                (0..n)
                    .map(|i| {
                        per_criterion[i]
                            .and_then(|_| limiting_hs_where(study, entries, i as u16, &at_tp))
                    })
                    .collect()
            })
            .collect();
        let per_tp = at_tps
            .iter()
            .map(|row| {
                let (present, estimates): (Vec<u16>, Vec<HsLimitEstimate>) = row
                    .iter()
                    .enumerate()
                    .filter_map(|(i, e)| e.map(|e| (i as u16, e)))
                    .unzip();
                let worst = limiting_hs_worst(&estimates);
                TpLimit {
                    limit: worst.map(|w| w.0),
                    criterion: worst.and_then(|w| w.1).map(|k| present[k]),
                }
            })
            .collect();
        let mut present = vec![];
        let mut estimates = vec![];
        for (i, c) in per_criterion.iter_mut().enumerate() {
            if let Some(c) = c {
                let est = if tps.is_empty() {
                    limiting_hs_of(study, entries, i as u16)
                } else {
                    worst_over_periods(at_tps.iter().filter_map(|row| row[i]))
                };
                c.limit = est.map(|e| e.limit);
                if let Some(e) = est {
                    present.push(i as u16);
                    estimates.push(e);
                }
            }
        }
        let worst = limiting_hs_worst(&estimates);
        let hs_limit = worst.map(|w| w.0);
        // The criterion limiting at that Hs; below the lowest studied, the
        // one with the largest ratio in the calmest sea state; above the
        // highest, the one closest to its limit there.
        let by_name = |name: Option<&String>| name.map(|n| criterion_index(study, n)).transpose();
        let criterion = match worst {
            Some((HsLimit::Finite(_), Some(k))) => Some(present[k]),
            Some((HsLimit::FailsFrom { .. }, Some(k))) => {
                by_name(ls.limiting_criterion.as_ref())?.or(Some(present[k]))
            }
            _ => by_name(ls.limiting_criterion.as_ref().or(ls.closest.as_ref()))?,
        };
        Ok(Self {
            limiting,
            limiting_hs: ls.limiting_hs,
            criterion,
            hs_limit,
            all_pass: ls.first_failing.is_none(),
            pto: Some(pto.percent),
            per_criterion,
            per_tp,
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

/// Limiting Hs of one criterion in a group, from the sea states where it
/// has a ratio (ratios below `1e-12` taken as `1e-12`): `None` when it
/// cannot be computed.
pub(crate) fn limiting_hs_of(
    study: &Study,
    entries: &[(usize, Vec<(u16, f64)>)],
    criterion: u16,
) -> Option<HsLimitEstimate> {
    limiting_hs_where(study, entries, criterion, &|_| true)
}

/// Whether a sea condition (index into `Study::conditions`) has the peak
/// period `tp` (s) of a scatter diagram's column ([`tp_grid`]'s tolerance).
fn at_period(study: &Study, tp: f64) -> impl Fn(usize) -> bool + '_ {
    move |sea: usize| {
        let t = study.conditions[sea].tp;
        (t - tp).abs() <= 1e-9 * tp.abs().max(1.0)
    }
}

/// One criterion's limiting Hs in a group of a scatter diagram
/// (`operability.csv`, `limiting.csv`) from its limits at each peak period
/// (the `envelope.csv` rows): the worst of them ([`limiting_hs_worst`]),
/// the lowest Hs at which the cells of some period reach the limit, or
/// fail from their calmest; else not reached up to the highest cell. The
/// diagram's Hs axis holds every period, and interpolating across cells of
/// different periods would mix spectra; an area's table interpolates over
/// all its sea states ([`limiting_hs_of`]), whose periods follow from Hs.
fn worst_over_periods(per_tp: impl Iterator<Item = HsLimitEstimate>) -> Option<HsLimitEstimate> {
    let per_tp: Vec<HsLimitEstimate> = per_tp.collect();
    let (limit, _) = limiting_hs_worst(&per_tp)?;
    Some(HsLimitEstimate {
        limit,
        monotone: per_tp.iter().all(|e| e.monotone),
    })
}

/// [`limiting_hs_of`] over the sea conditions `keep` accepts (index into
/// `Study::conditions`).
pub(crate) fn limiting_hs_where(
    study: &Study,
    entries: &[(usize, Vec<(u16, f64)>)],
    criterion: u16,
    keep: &dyn Fn(usize) -> bool,
) -> Option<HsLimitEstimate> {
    let mut pts: Vec<(f64, f64)> = entries
        .iter()
        .filter(|(sea, _)| keep(*sea))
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
    limiting_hs_interpolated(&hs, &ratio, ratio_model(study, criterion)).ok()
}
