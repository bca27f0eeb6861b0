//! The estimated cost (wall-clock time, peak memory) of running a study,
//! from constants measured on the reference machine: what `--dry-run`
//! prints and what the case-count guard quotes.

use super::matrix;
use crate::study::Study;

/// Cost constants of [`estimate`], measured on the reference machine (2
/// cores, release build; `docs/performance.md`, "Memory" and the
/// `sweep_*` benches). The time constants were refitted to whole-process
/// runs on the idle machine on 2026-12-17 (the test
/// `estimates_match_the_measured_runs` holds the runs).
pub mod constants {
    /// Spectral method, per condition on one thread: wave components and
    /// ship moments, s.
    pub const SPECTRAL_CONDITION_S: f64 = 4.5e-4;
    /// Spectral method, per case on one thread: reaction moments, rates,
    /// criteria, s (the default study without plots: 0.50 s wall, 0.79 s
    /// of CPU on 2 threads, idle, 2026-12-17).
    pub const SPECTRAL_CASE_S: f64 = 2.9e-5;
    /// Time domain, per condition and record on one thread: components,
    /// synthesis, samples, s.
    pub const TIME_RECORD_S: f64 = 0.0035;
    /// Time domain, per Graham case and record sample on one thread, s (the
    /// default study with `method = "time"`, no plots, 2 threads, idle
    /// 2026-12-17: 4.36 s whole process).
    pub const TIME_CASE_SAMPLE_S: f64 = 2.3e-8;
    /// Spectral method, per pendulum case on one thread, beyond
    /// [`SPECTRAL_CASE_S`] and [`OUTPUT_CASE_S`]: the linearisation, the
    /// response to every wave component and its moments, the validity check
    /// (the pendulum default study made spectral, without plots, idle,
    /// 2026-12-17: 0.74 s wall more than the block alone for 14 400 pendulum
    /// cases of about 500 wave components each), s.
    pub const SPECTRAL_PENDULUM_CASE_S: f64 = 5.6e-5;
    /// Time domain, per pendulum person without a load and RK4 step, the
    /// cases of a condition stepped together in batches, the MII detector's
    /// per-step indices included: fitted to the pendulum default study on 2
    /// threads, 2026-12-18 (52.1 s wall for 518 M pendulum steps, of which
    /// about 5 s are the Graham cases, records and outputs; 2.8e-7 before
    /// that day's faster step estimated 77.5 s), s.
    pub const DYNAMIC_BATCHED_STEP_S: f64 = 1.8e-7;
    /// Time domain, per dynamic case with a load (its link and the person)
    /// and RK4 step, one case at a time (`pendulum_step` bench), s.
    pub const DYNAMIC_LOAD_STEP_S: f64 = 3.3e-6;
    /// Per case, outside the pool's parallel work: CSV row, operability
    /// fold, Parquet conversion, s.
    pub const OUTPUT_CASE_S: f64 = 0.9e-5;
    /// One polar plot (PNG and SVG), drawing, on one thread, s.
    pub const POLAR_DRAW_S: f64 = 1.5e-3;
    /// One polar plot, writing its two files (each synced), s: this part
    /// hardly gains from a second thread.
    pub const POLAR_WRITE_S: f64 = 0.7e-3;
    /// Peak resident memory of a spectral sweep, set by the Parquet
    /// conversion at the end and independent of the case count, MB.
    pub const BASE_MB: f64 = 46.5;
    /// Parquet row-group metadata kept until the file is finished, per
    /// case, MB.
    pub const PARQUET_MB_PER_CASE: f64 = 1.0e-5;
    /// Time domain: record and synthesis buffers per sample and thread, MB.
    pub const RECORD_MB_PER_SAMPLE: f64 = 3.8e-4;
}

/// The estimated cost of running a study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Wall-clock time, s.
    pub seconds: f64,
    /// Peak resident memory, MB.
    pub memory_mb: f64,
}

/// Estimated wall-clock time and peak memory of `study` on `threads`
/// threads, from the constants of [`constants`]: the engine's per-condition
/// work spread over the threads, the per-case output work, the polars, and
/// a memory peak that does not grow with the number of cases (a constant,
/// the Parquet metadata, and the time domain's record buffers per thread).
pub fn estimate(study: &Study, threads: usize) -> Estimate {
    use constants::*;
    let threads = threads.max(1) as f64;
    let conditions = study.conditions_count() as f64;
    let cases = matrix::cases_of(study);
    let n_cases = cases.len() as f64;
    let samples = (study.record_s / study.dt).round().max(1.0);
    let seeds = f64::from(study.seeds);
    let mut per_condition = 0.0;
    if study.method.spectral() {
        per_condition += SPECTRAL_CONDITION_S + SPECTRAL_CASE_S * n_cases;
        let pendulum_cases = cases
            .iter()
            .filter(|k| study.persons[k.person].spec.model.is_dynamic())
            .filter(|k| study.loads[k.load].load.is_none())
            .count() as f64;
        per_condition += pendulum_cases * SPECTRAL_PENDULUM_CASE_S;
    }
    if study.method.time() {
        let steps = (study.record_s / study.dynamics_dt).round().max(1.0);
        let per_record: f64 = cases
            .iter()
            .map(|k| {
                if !study.is_dynamic(k.person, k.load) {
                    TIME_CASE_SAMPLE_S * samples
                } else if study.loads[k.load].load.is_some() {
                    DYNAMIC_LOAD_STEP_S * steps
                } else {
                    DYNAMIC_BATCHED_STEP_S * steps
                }
            })
            .sum();
        per_condition += seeds * (TIME_RECORD_S + per_record);
    }
    // One polar per case (station, person, footprint, load) over all
    // criteria and one per criterion.
    let polars = if study.plots {
        let mut distinct = cases.clone();
        distinct.sort_unstable();
        distinct.dedup();
        (distinct.len() * (1 + study.criteria.criteria.len())) as f64
    } else {
        0.0
    };
    let total_cases = conditions * n_cases;
    let seconds = conditions * per_condition / threads
        + total_cases * OUTPUT_CASE_S
        + polars * (POLAR_DRAW_S / threads + POLAR_WRITE_S);
    let mut memory_mb = BASE_MB + PARQUET_MB_PER_CASE * total_cases;
    if study.method.time() {
        memory_mb += RECORD_MB_PER_SAMPLE * samples * threads;
    }
    Estimate { seconds, memory_mb }
}
