//! The batch engine end to end: the built-in default study (720 conditions =
//! 6 sea states x 24 headings x 5 speeds, 20 stations, 14 400 cases) by the
//! spectral and the time-domain methods, the cost of its sub-steps, and the
//! speed-up from 1 to 2 threads.
//!
//! Targets (issue 5): spectral default study < 1 s on 2 cores; time-domain
//! Graham method with 30-minute records < 30 s on 2 cores; 2-thread speed-up
//! at least 1.8x. Every study runs inside an explicit rayon pool (2 threads unless
//! the bench name says otherwise), so the figures mean "on 2 cores" whatever
//! the machine's core count.
//!
//! Groups (run one alone with a filter, e.g. `cargo bench --bench sweep -- sweep_spectral/`):
//! * `sweep_spectral`: `run_blocks` with a sink that drops the rows;
//!   `run_study` into a temporary folder without plots (CSV, Parquet,
//!   operability, summary, report) and, for reference, with plots (what
//!   `mii-sweep` does by default);
//! * `sweep_spectral_parts`: the spectral wave components of every
//!   condition, and the components plus the ship moment matrices (the rest
//!   of `run_blocks` is the per-case work: reaction moments, rates, criteria);
//! * `sweep_spectral_rates`: `spectral_rates` of all 14 400 cases from
//!   precomputed reaction moments on one thread, the half-plane screen alone,
//!   and one exact friction-circle rate for each case past the screen;
//! * `sweep_time_parts`: one condition of the time-domain method (sea state
//!   5, 150 deg, 15 kn) on one thread, whole and split into its steps;
//! * `sweep_threads`: the spectral default study and a reduced time-domain
//!   study (sea state 5, headings every 30 deg: 60 conditions, 30-minute
//!   records) on pools of 1 and 2 threads (the speed-up is the ratio of the
//!   two times), the spectral study on 2 threads with blocks of 32, 128 and
//!   720 conditions instead of the default (`default_block`: 640 cases per
//!   thread, i.e. 64 conditions of 20 cases on 2 threads), and, for
//!   comparison, the former scheduling: sea-state-major conditions in blocks
//!   of 16 given to a plain `par_iter` (adaptive splitting, no
//!   `with_max_len(1)`);
//! * `sweep_time`: the default study with `method = "time"`, 30-minute
//!   records at the study's dt (0.1 s), `run_blocks` (rows dropped): about
//!   15 s per iteration, 10 samples, about 3 minutes.
//!
//! Run: `cargo bench --bench sweep` (about 10 minutes on 2 idle cores), or
//! one group with a filter as above. On a shared machine check that nothing
//! else is running: every figure here is a wall-clock time.

use criteria::indices::IndexScale;
use criteria::rate::{SlideMethod, SpectralConfig, spectral_mii_rates};
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use mii::models::graham::GrahamBatch;
use mii::study::{Method, Study};
use mii::sweep::matrix::{self, Condition, cases_of};
use mii::sweep::output::run_study;
use mii::sweep::spectral::{LinearStation, ShipMoments};
use mii::sweep::{
    CaseResult, SLIDE_SCREEN_PER_MIN, SweepOptions, conditions, evaluate_condition, run_blocks,
    spectral_grid, spectral_rates,
};
use rayon::prelude::*;
use shipmotion::kinematics::AngleSequence;
use shipmotion::synthesis::{MotionBuffers, SynthesisWorkspace, Synthesizer};
use std::hint::black_box;
use std::time::Duration;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn spectral_study() -> Study {
    let mut s = Study::builtin_default().expect("default study");
    s.method = Method::Spectral;
    s.plots = false;
    s
}

/// The default study by the time-domain method: 30-minute records at the
/// study's own time step.
fn time_study() -> Study {
    let mut s = spectral_study();
    s.method = Method::Time;
    s.record_s = 1800.0;
    s
}

/// The time-domain study reduced to sea state 5 and headings every 30 deg
/// (60 conditions of 20 cases, 30-minute records).
fn time_study_reduced() -> Study {
    let mut s = time_study();
    s.conditions.retain(|c| c.number == Some(5));
    assert_eq!(s.conditions.len(), 1, "sea state 5 in the default study");
    let keep: Vec<usize> = (0..s.headings.len()).step_by(2).collect();
    s.headings = keep.iter().map(|&i| s.headings[i]).collect();
    s.headings_deg = keep.iter().map(|&i| s.headings_deg[i]).collect();
    s.heading_weights = vec![1.0 / keep.len() as f64; keep.len()];
    assert_eq!(s.conditions_count(), 60);
    s
}

/// Run a study through the engine, dropping the rows; returns the case count.
fn blocks(study: &Study) -> usize {
    let mut n = 0usize;
    run_blocks(
        study,
        &SweepOptions::default(),
        |rows| {
            n += rows.len();
            Ok(())
        },
        &|_| {},
    )
    .expect("sweep");
    n
}

/// The scheduling `run_blocks` had before the conditions were ordered with
/// the sea state innermost: sea-state-major conditions, blocks of 8 per
/// thread, each block a plain `par_iter` (adaptive splitting). Rows are
/// dropped; returns the case count.
fn blocks_former_scheduling(study: &Study) -> usize {
    let (nh, nv) = (study.headings.len(), study.speeds.len());
    let conds: Vec<Condition> = (0..study.conditions_count())
        .map(|index| Condition {
            index,
            sea: index / (nh * nv),
            heading: (index / nv) % nh,
            speed: index % nv,
        })
        .collect();
    let cases = cases_of(study);
    let mut n = 0usize;
    for chunk in conds.chunks(8 * rayon::current_num_threads()) {
        let results: Vec<Vec<CaseResult>> = chunk
            .par_iter()
            .map(|c| evaluate_condition(study, c, &cases))
            .collect();
        n += results.iter().map(Vec::len).sum::<usize>();
    }
    n
}

fn bench_spectral(c: &mut Criterion) {
    let study = spectral_study();
    let p2 = pool(2);
    assert_eq!(study.case_count(), 14_400, "default study cases");
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut g = c.benchmark_group("sweep_spectral");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(20))
        .sampling_mode(SamplingMode::Flat);
    g.bench_function("default_run_blocks_drop_rows_2t", |b| {
        b.iter(|| p2.install(|| black_box(blocks(black_box(&study)))))
    });
    let mut k = 0u32;
    g.bench_function("default_run_study_no_plots_2t", |b| {
        b.iter(|| {
            k += 1;
            let out = tmp.path().join(format!("np{k}"));
            let o = p2
                .install(|| run_study(&study, &out, true, &SweepOptions::default(), &|_| {}))
                .expect("run_study");
            std::fs::remove_dir_all(&out).expect("cleanup");
            black_box(o.cases)
        })
    });
    let mut with_plots = study.clone();
    with_plots.plots = true;
    g.bench_function("default_run_study_with_plots_2t", |b| {
        b.iter(|| {
            k += 1;
            let out = tmp.path().join(format!("wp{k}"));
            let o = p2
                .install(|| run_study(&with_plots, &out, true, &SweepOptions::default(), &|_| {}))
                .expect("run_study");
            std::fs::remove_dir_all(&out).expect("cleanup");
            black_box(o.cases)
        })
    });
    g.finish();
}

fn bench_spectral_parts(c: &mut Criterion) {
    let study = spectral_study();
    let conds = conditions(&study, None);
    let p2 = pool(2);
    let g_batch = {
        let items = vec![(study.persons[0].spec.model.block(), study.stations[0].frame)];
        GrahamBatch::new(&items).expect("batch").gravity()
    };
    let mut g = c.benchmark_group("sweep_spectral_parts");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .sampling_mode(SamplingMode::Flat);
    g.bench_function("components_720_conditions_2t", |b| {
        b.iter(|| {
            p2.install(|| {
                conds
                    .par_iter()
                    .map(|cd| {
                        let grid = spectral_grid(&study, cd.speed).expect("grid");
                        mii::seaway::condition_components(
                            &study, cd.sea, cd.heading, cd.speed, grid,
                        )
                        .expect("components")
                        .len()
                    })
                    .sum::<usize>()
            })
        })
    });
    g.bench_function("components_and_moments_720_conditions_2t", |b| {
        b.iter(|| {
            p2.install(|| {
                conds
                    .par_iter()
                    .map(|cd| {
                        let grid = spectral_grid(&study, cd.speed).expect("grid");
                        let comps = mii::seaway::condition_components(
                            &study, cd.sea, cd.heading, cd.speed, grid,
                        )
                        .expect("components");
                        ShipMoments::from_components(comps.components(), g_batch).s0[(0, 0)]
                    })
                    .sum::<f64>()
            })
        })
    });
    g.finish();
}

/// The reaction moments of every case of the default study (computed once).
fn all_reaction_moments(study: &Study) -> Vec<criteria::rate::ReactionMoments> {
    let items: Vec<_> = study
        .stations
        .iter()
        .map(|s| (study.persons[0].spec.model.block(), s.frame))
        .collect();
    let batch = GrahamBatch::new(&items).expect("batch");
    let lin: Vec<_> = (0..batch.len())
        .map(|i| LinearStation::new(&batch, i))
        .collect();
    conditions(study, None)
        .par_iter()
        .flat_map_iter(|cd| {
            let grid = spectral_grid(study, cd.speed).expect("grid");
            let comps =
                mii::seaway::condition_components(study, cd.sea, cd.heading, cd.speed, grid)
                    .expect("components");
            let m = ShipMoments::from_components(comps.components(), batch.gravity());
            lin.iter()
                .map(|l| l.reaction_moments(&m))
                .collect::<Vec<_>>()
        })
        .collect()
}

fn bench_spectral_rates(c: &mut Criterion) {
    let study = spectral_study();
    let th = study.persons[0].spec.thresholds;
    let screen_cfg = SpectralConfig {
        thresholds: th,
        scale: IndexScale::raw(),
        footprint: None,
        slide_method: SlideMethod::HalfPlanes { edges: 16 },
        ..SpectralConfig::default()
    };
    // Built on first use, so that a filter selecting other groups skips it.
    let data = std::cell::OnceCell::new();
    let data = || {
        data.get_or_init(|| {
            let rms = pool(2).install(|| all_reaction_moments(&study));
            let past_screen: Vec<_> = rms
                .iter()
                .filter(|r| {
                    spectral_mii_rates(r, &screen_cfg).expect("rates").slide >= SLIDE_SCREEN_PER_MIN
                })
                .cloned()
                .collect();
            eprintln!(
                "sweep_spectral_rates: {} cases, {} past the slide screen \
                 (friction circle computed 3 times each by spectral_rates)",
                rms.len(),
                past_screen.len()
            );
            (rms, past_screen)
        })
    };
    let p1 = pool(1);
    let mut g = c.benchmark_group("sweep_spectral_rates");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .sampling_mode(SamplingMode::Flat);
    g.bench_function("spectral_rates_14400_cases_1t", |b| {
        let rms = &data().0;
        b.iter(|| {
            p1.install(|| {
                rms.iter()
                    .map(|r| {
                        spectral_rates(r, th, None)
                            .expect("rates")
                            .total_upper_bound
                    })
                    .sum::<f64>()
            })
        })
    });
    g.bench_function("screen_only_14400_cases_1t", |b| {
        let rms = &data().0;
        b.iter(|| {
            rms.iter()
                .map(|r| spectral_mii_rates(r, &screen_cfg).expect("rates").slide)
                .sum::<f64>()
        })
    });
    g.bench_function("slide_circle_once_per_case_past_screen_1t", |b| {
        let past = &data().1;
        b.iter(|| {
            past.iter()
                .map(|r| criteria::rate::slide_exit_rate(r, th.slide).expect("rate"))
                .sum::<f64>()
        })
    });
    g.finish();
}

fn bench_time(c: &mut Criterion) {
    let study = time_study();
    let p2 = pool(2);
    let mut g = c.benchmark_group("sweep_time");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(200))
        .sampling_mode(SamplingMode::Flat);
    g.bench_function("default_time_30min_run_blocks_drop_rows_2t", |b| {
        b.iter(|| p2.install(|| black_box(blocks(black_box(&study)))))
    });
    g.finish();
}

fn bench_time_parts(c: &mut Criterion) {
    let study = time_study();
    let cd = conditions(&study, None)
        .into_iter()
        .find(|cd| {
            study.conditions[cd.sea].number == Some(5)
                && (study.headings_deg[cd.heading] - 150.0).abs() < 1e-9
                && (study.speeds_kn[cd.speed] - 15.0).abs() < 1e-9
        })
        .expect("SS5, 150 deg, 15 kn");
    let cases = cases_of(&study);
    let items: Vec<_> = study
        .stations
        .iter()
        .map(|s| (study.persons[0].spec.model.block(), s.frame))
        .collect();
    let batch = GrahamBatch::new(&items).expect("batch");
    let tcases: Vec<_> = cases
        .iter()
        .map(|k| mii::sweep::time::TimeCase {
            batch_index: k.station,
            footprint: study.footprints[k.footprint].polygon.as_ref(),
            thresholds: study.persons[k.person].spec.thresholds,
            external: None,
        })
        .collect();
    let synth = Synthesizer::new(study.record_s, study.dt).expect("synth");
    let comps =
        mii::seaway::condition_components(&study, cd.sea, cd.heading, cd.speed, synth.grid())
            .expect("components");
    let seed = matrix::condition_seed(&study, &cd, 0);
    let mut ws = SynthesisWorkspace::new();
    let mut buf = MotionBuffers::new();
    synth
        .motions_into(&comps, seed, &mut ws, &mut buf)
        .expect("record");
    let record: Vec<_> = (0..buf.len()).map(|i| buf.sample(i, synth.dt())).collect();

    let mut g = c.benchmark_group("sweep_time_parts");
    g.sample_size(20).measurement_time(Duration::from_secs(10));
    g.bench_function("whole_condition_1t", |b| {
        let p1 = pool(1);
        b.iter(|| {
            p1.install(|| black_box(mii::sweep::evaluate_condition(&study, &cd, &cases).len()))
        })
    });
    g.bench_function("components_synth_grid", |b| {
        b.iter(|| {
            black_box(
                mii::seaway::condition_components(
                    &study,
                    cd.sea,
                    cd.heading,
                    cd.speed,
                    synth.grid(),
                )
                .expect("components")
                .len(),
            )
        })
    });
    g.bench_function("components_spectral_grid_and_moments", |b| {
        b.iter(|| {
            let grid = spectral_grid(&study, cd.speed).expect("grid");
            let comps =
                mii::seaway::condition_components(&study, cd.sea, cd.heading, cd.speed, grid)
                    .expect("components");
            black_box(ShipMoments::from_components(comps.components(), batch.gravity()).s0[(0, 0)])
        })
    });
    g.bench_function("motions_into_30min_10Hz", |b| {
        b.iter(|| {
            synth
                .motions_into(&comps, black_box(seed), &mut ws, &mut buf)
                .expect("record");
            black_box(buf.len())
        })
    });
    g.bench_function("record_to_samples_18000", |b| {
        b.iter(|| {
            let r: Vec<_> = (0..buf.len()).map(|i| buf.sample(i, synth.dt())).collect();
            black_box(r.len())
        })
    });
    g.bench_function("run_record_20_cases_18000_samples", |b| {
        b.iter(|| {
            let logs = mii::sweep::time::run_record(
                &batch,
                &tcases,
                black_box(&record),
                AngleSequence::Xyz,
            )
            .expect("run_record");
            black_box(logs.len())
        })
    });
    g.finish();
}

fn bench_threads(c: &mut Criterion) {
    let spectral = spectral_study();
    let time = time_study_reduced();
    let (p1, p2) = (pool(1), pool(2));
    let mut g = c.benchmark_group("sweep_threads");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(20))
        .sampling_mode(SamplingMode::Flat);
    g.bench_function("spectral_default_1t", |b| {
        b.iter(|| p1.install(|| black_box(blocks(&spectral))))
    });
    g.bench_function("spectral_default_2t", |b| {
        b.iter(|| p2.install(|| black_box(blocks(&spectral))))
    });
    for block in [32usize, 128, 720] {
        let opts = SweepOptions {
            block: Some(block),
            ..SweepOptions::default()
        };
        g.bench_function(format!("spectral_default_2t_blocks_of_{block}"), |b| {
            b.iter(|| {
                p2.install(|| {
                    let mut n = 0usize;
                    run_blocks(
                        &spectral,
                        &opts,
                        |rows| {
                            n += rows.len();
                            Ok(())
                        },
                        &|_| {},
                    )
                    .expect("sweep");
                    black_box(n)
                })
            })
        });
    }
    g.bench_function("spectral_default_2t_former_scheduling", |b| {
        b.iter(|| p2.install(|| black_box(blocks_former_scheduling(&spectral))))
    });
    g.bench_function("time_ss5_60_conditions_1t", |b| {
        b.iter(|| p1.install(|| black_box(blocks(&time))))
    });
    g.bench_function("time_ss5_60_conditions_2t", |b| {
        b.iter(|| p2.install(|| black_box(blocks(&time))))
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_spectral,
    bench_spectral_parts,
    bench_spectral_rates,
    bench_time_parts,
    bench_threads,
    bench_time
);
criterion_main!(benches);
