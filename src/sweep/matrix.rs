//! The case matrix of a study: sea conditions x headings x speeds (the
//! *conditions*, each one ship-motion record per seed) x stations x their
//! persons x footprints (the cases of a condition).
//!
//! Cases are numbered condition-major, so the cases of one condition are
//! contiguous and share its motion; conditions are numbered speed-major with
//! the sea condition innermost ([`condition`]). Every case has a stable text
//! id built from its keys, and every condition a seed derived from the study's base
//! seed and the condition's keys (not from its position in the matrix), so
//! adding a station or a heading does not change the records of the others,
//! and `mii run` with `[motion] generate` reproduces a sweep case exactly.

use crate::seaway::seed::{fmt_num, record_seed};
use crate::study::Study;

/// One (sea condition, heading, speed) of a study.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Condition {
    /// Position in the condition list (speed-major, then heading, then sea
    /// condition: see [`condition`]).
    pub index: usize,
    /// Index into `Study::conditions`.
    pub sea: usize,
    /// Index into `Study::headings`.
    pub heading: usize,
    /// Index into `Study::speeds`.
    pub speed: usize,
}

/// One case within a condition.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CaseKey {
    /// Index into `Study::stations`.
    pub station: usize,
    /// Index into `Study::persons`.
    pub person: usize,
    /// Index into `Study::footprints`.
    pub footprint: usize,
    /// Index into `Study::loads`.
    pub load: usize,
}

/// The condition at `index` (`0..study.conditions_count()`).
///
/// The order is speed-major, then heading, with the sea condition fastest:
/// `index = (speed * n_headings + heading) * n_seas + sea`. With the sea
/// condition innermost, the sea conditions of one (speed, heading) are
/// contiguous, so the sweep folds each (case, speed, heading) into its
/// operability row as soon as its last sea condition has been evaluated,
/// instead of keeping every case's verdicts until the end. Speed before
/// heading is the order of `operability.csv` within a case. Case ids and
/// seeds are built from the keys, not from this position, so the order
/// changes nothing but the order of the rows of `cases.csv`.
pub fn condition(study: &Study, index: usize) -> Condition {
    let ns = study.conditions.len().max(1);
    let nh = study.headings.len().max(1);
    Condition {
        index,
        sea: index % ns,
        heading: (index / ns) % nh,
        speed: index / (ns * nh),
    }
}

/// The cases of one condition, in output order.
pub fn cases_of(study: &Study) -> Vec<CaseKey> {
    let mut out = Vec::with_capacity(study.cases_per_condition());
    for (s, st) in study.stations.iter().enumerate() {
        for &p in &st.persons {
            for f in 0..study.footprints.len() {
                for &l in &st.loads {
                    out.push(CaseKey {
                        station: s,
                        person: p,
                        footprint: f,
                        load: l,
                    });
                }
            }
        }
    }
    out
}

/// The stable id of a case, e.g. `ss5/h150/v15/bridge/table1/none`
/// (station, person, footprint), with the load case appended when the study
/// lists `[[loads]]` (`.../bridge/table1/none/tray`).
pub fn case_id(study: &Study, c: &Condition, k: &CaseKey) -> String {
    let mut id = format!(
        "{}/{}/{}/{}",
        condition_id(study, c),
        study.stations[k.station].name,
        study.persons[k.person].name,
        study.footprints[k.footprint].name
    );
    if study.loads_given {
        id.push('/');
        id.push_str(&study.loads[k.load].name);
    }
    id
}

/// The stable id of a condition, e.g. `ss5/h150/v15`.
pub fn condition_id(study: &Study, c: &Condition) -> String {
    let sea = &study.conditions[c.sea];
    format!(
        "ss{}/h{}/v{}",
        sea.label,
        fmt_num(study.headings_deg[c.heading]),
        fmt_num(study.speeds_kn[c.speed])
    )
}

/// The seed of record `k` of condition `c`.
pub fn condition_seed(study: &Study, c: &Condition, k: u32) -> u64 {
    record_seed(
        study.seed,
        &study.conditions[c.sea].label,
        study.headings_deg[c.heading],
        study.speeds_kn[c.speed],
        k,
    )
}
