//! Shared by `sweep_methods` and `pendulum_spectral`: the tally of spectral
//! MII rates against time-domain counts of the same cases.

#![allow(dead_code)]

use criteria::events::{Mode, RateEstimate};
use mii::sweep::CaseResult;

/// The (heading, speed) indices of the default study compared in a small
/// sea: beam to head seas at every speed, following and quartering seas at
/// zero speed only. Following seas at speed are left out: encounter periods
/// grow long, a record holds few independent cycles, and all twenty
/// stations of a condition share its records, so their counts move
/// together far beyond a Poisson interval (seen: every station of 45 deg /
/// 25 kn 15-20% low on one pair of records).
pub const LINEAR_CONDITIONS: [(usize, usize); 11] = [
    (0, 0),
    (3, 0),
    (6, 0),
    (6, 2),
    (6, 4),
    (9, 0),
    (9, 2),
    (9, 4),
    (12, 0),
    (12, 2),
    (12, 4),
];

/// Spectral rates against the counts' exact 99% Poisson intervals over
/// (case, mode) pairs, and the pooled count against the pooled
/// expectation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Agreement {
    /// (case, mode) pairs compared.
    pub tested: usize,
    /// Pairs whose spectral rate lies inside the count's 99% interval.
    pub inside: usize,
    /// Sum of the counts.
    pub pooled_count: f64,
    /// Sum of the spectral expectations (rate x minutes).
    pub pooled_expected: f64,
}

impl Agreement {
    /// Add the modes of `r` (both methods computed) whose spectral rate is
    /// within `range` per minute, over `minutes` of records; footprint and
    /// lift-off (no events in these seas) and falls are left out.
    pub fn add(&mut self, r: &CaseResult, minutes: f64, range: std::ops::RangeInclusive<f64>) {
        let (sp, tm) = (r.spectral.as_ref().unwrap(), r.time.as_ref().unwrap());
        for (m, mode) in Mode::ALL.iter().enumerate() {
            if matches!(mode, Mode::Footprint | Mode::LiftOff | Mode::Fall) {
                continue;
            }
            let (Some(rs), Some(rt)) = (sp.by_mode[m], tm.by_mode[m]) else {
                continue;
            };
            if !range.contains(&rs) {
                continue;
            }
            let count = (rt * minutes).round() as u64;
            let ci = RateEstimate::from_count_with(count, minutes * 60.0, 0.99).unwrap();
            self.tested += 1;
            self.inside += usize::from(ci.interval_contains(rs));
            self.pooled_count += count as f64;
            self.pooled_expected += rs * minutes;
        }
    }

    /// Assert at least `min_pairs` pairs, at least `fraction_inside` of them
    /// inside, and the pooled count within `pooled_tolerance` (relative).
    pub fn check(&self, min_pairs: usize, fraction_inside: f64, pooled_tolerance: f64) {
        let Self {
            tested,
            inside,
            pooled_count,
            pooled_expected,
        } = *self;
        eprintln!(
            "{inside}/{tested} inside; pooled count {pooled_count} vs expected {pooled_expected:.1}"
        );
        assert!(
            tested >= min_pairs,
            "only {tested} (case, mode) pairs in range"
        );
        assert!(
            inside as f64 >= fraction_inside * tested as f64,
            "{inside}/{tested} inside the 99% intervals"
        );
        assert!(
            (pooled_count / pooled_expected - 1.0).abs() < pooled_tolerance,
            "pooled {pooled_count} vs {pooled_expected}"
        );
    }
}
