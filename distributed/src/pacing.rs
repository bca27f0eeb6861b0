//! Real-time pacing of the step clock and the lateness statistics of a paced
//! run. Pure: the caller reads the clock and sleeps.
//!
//! A paced run at `rate` steps per second releases step `k` at its due time
//! `d_k = s + (k - k_s) / rate`, where `(s, k_s)` is the wall time and step
//! at which the run started or last resumed from a pause (a pause does not
//! count as lateness). A step is late by `c_k - d_k`, where `c_k` is when the
//! coordinator has every output of step `k`: the time the data of `t_k`
//! exists anywhere, as a real-time client (a motion platform, a display)
//! would see it. Negative lateness cannot occur (a step is never released
//! before it is due).

use std::time::{Duration, Instant};

/// How fast steps are released.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Pace {
    /// As fast as the units answer.
    Fast,
    /// At this many steps per wall-clock second (real time: `1 / dt`).
    Rate(f64),
}

impl Pace {
    /// Parses `fast`, `realtime` (with the run's `dt`, s) or a rate in Hz.
    pub fn parse(s: &str, dt: f64) -> Result<Self, String> {
        match s {
            "fast" => Ok(Pace::Fast),
            "realtime" | "real-time" => Ok(Pace::Rate(1.0 / dt)),
            other => match other.trim_end_matches("Hz").trim().parse::<f64>() {
                Ok(r) if r.is_finite() && r > 0.0 => Ok(Pace::Rate(r)),
                _ => Err(format!(
                    "--pace {other:?}: expected \"fast\", \"realtime\" or a positive rate in Hz (e.g. 100)"
                )),
            },
        }
    }
}

/// The clock of a paced run.
#[derive(Clone, Debug)]
pub struct Pacer {
    pace: Pace,
    anchor: Option<(Instant, u64)>,
}

impl Pacer {
    /// A pacer not yet started.
    pub fn new(pace: Pace) -> Self {
        Self { pace, anchor: None }
    }

    /// The pace.
    pub fn pace(&self) -> Pace {
        self.pace
    }

    /// (Re)starts the clock: step `k` is due `now`.
    pub fn anchor(&mut self, now: Instant, k: u64) {
        self.anchor = Some((now, k));
    }

    /// Forgets the anchor (a pause): the next [`Pacer::due`] re-anchors.
    pub fn pause(&mut self) {
        self.anchor = None;
    }

    /// When step `k` is due (`None` when running as fast as possible).
    /// Anchors at `now` if the clock is not running.
    pub fn due(&mut self, k: u64, now: Instant) -> Option<Instant> {
        let Pace::Rate(rate) = self.pace else {
            return None;
        };
        let (s, ks) = *self.anchor.get_or_insert((now, k));
        let steps = k.saturating_sub(ks) as f64;
        Some(s + Duration::from_secs_f64(steps / rate))
    }
}

/// Lateness samples of a paced run, in seconds.
#[derive(Clone, Debug, Default)]
pub struct Lateness {
    samples: Vec<f64>,
}

/// Percentiles of the lateness.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize)]
pub struct LatenessSummary {
    /// Steps measured.
    pub steps: usize,
    /// Median, ms.
    pub p50_ms: f64,
    /// 99th percentile, ms.
    pub p99_ms: f64,
    /// Largest, ms.
    pub max_ms: f64,
    /// Steps whose outputs came a whole period or more after they were due.
    pub overruns: usize,
}

impl Lateness {
    /// Records one step's lateness, s.
    pub fn push(&mut self, late_s: f64) {
        self.samples.push(late_s.max(0.0));
    }

    /// The percentiles (nearest-rank), with overruns counted against
    /// `period` (s); `None` without samples.
    pub fn summary(&self, period: f64) -> Option<LatenessSummary> {
        if self.samples.is_empty() {
            return None;
        }
        let mut v = self.samples.clone();
        v.sort_by(f64::total_cmp);
        let rank = |p: f64| {
            let i = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
            v[i] * 1e3
        };
        Some(LatenessSummary {
            steps: v.len(),
            p50_ms: rank(0.5),
            p99_ms: rank(0.99),
            max_ms: v[v.len() - 1] * 1e3,
            overruns: v.iter().filter(|&&x| x >= period).count(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn paces_parse() {
        assert_eq!(Pace::parse("fast", 0.01), Ok(Pace::Fast));
        assert_eq!(Pace::parse("realtime", 0.01), Ok(Pace::Rate(100.0)));
        assert_eq!(Pace::parse("50", 0.01), Ok(Pace::Rate(50.0)));
        assert_eq!(Pace::parse("250 Hz", 0.01), Ok(Pace::Rate(250.0)));
        for bad in ["0", "-3", "slow", "inf"] {
            assert!(Pace::parse(bad, 0.01).is_err(), "{bad}");
        }
    }

    #[test]
    fn due_times_follow_the_rate_from_the_anchor_and_a_pause_re_anchors() {
        let t0 = Instant::now();
        let mut p = Pacer::new(Pace::Rate(100.0));
        assert_eq!(p.due(5, t0), Some(t0));
        let d = p.due(105, t0).unwrap() - t0;
        assert_abs_diff_eq!(d.as_secs_f64(), 1.0, epsilon = 1e-9);
        p.pause();
        let later = t0 + Duration::from_secs(30);
        assert_eq!(p.due(105, later), Some(later));
        let d = p.due(155, later).unwrap() - later;
        assert_abs_diff_eq!(d.as_secs_f64(), 0.5, epsilon = 1e-9);
        assert_eq!(Pacer::new(Pace::Fast).due(3, t0), None);
    }

    #[test]
    fn percentiles_are_nearest_rank() {
        let mut l = Lateness::default();
        assert!(l.summary(0.01).is_none());
        // 1 .. 100 ms.
        for i in 1..=100 {
            l.push(i as f64 * 1e-3);
        }
        let s = l.summary(0.01).unwrap();
        assert_eq!(s.steps, 100);
        assert_abs_diff_eq!(s.p50_ms, 50.0, epsilon = 1e-9);
        assert_abs_diff_eq!(s.p99_ms, 99.0, epsilon = 1e-9);
        assert_abs_diff_eq!(s.max_ms, 100.0, epsilon = 1e-9);
        // 10 ms and more: 91 of them.
        assert_eq!(s.overruns, 91);
    }
}
