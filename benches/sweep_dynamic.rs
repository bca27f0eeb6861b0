//! The dynamic cases of a sweep (pendulum persons, persons with a load):
//! one condition of `examples/crew-handling-study.toml` (sea state 6, beam
//! seas, 15 kn; 10-minute record at 0.1 s, dynamics at 0.05 s: 12 000 RK4
//! steps per dynamic case), evaluated as the sweep does, on one thread and
//! on all threads (the dynamic cases of a condition run in parallel).
//!
//! * `graham_only`: the condition's 2 Graham-block cases without a load
//!   (the batch), for comparison;
//! * `all_cases`: all 8 cases (2 stations x 2 persons x 2 loads x 1
//!   footprint; 6 of them dynamic: the pendulum alone, the pendulum with
//!   the slung load and the block with the slung load, at each station).
//!
//! Run: `cargo bench --bench sweep_dynamic`

use criterion::{Criterion, criterion_group, criterion_main};
use mii::study::Study;
use mii::sweep::{evaluate_condition, matrix};
use std::hint::black_box;
use std::path::Path;

fn study() -> Study {
    let text = include_str!("../examples/crew-handling-study.toml");
    Study::from_str(text, Path::new("crew-handling-study.toml"), None).expect("the example")
}

fn bench(c: &mut Criterion) {
    let study = study();
    // Sea state 6 (index 2), 90 deg (index 2), 15 kn (index 1).
    let cond = (0..study.conditions_count())
        .map(|i| matrix::condition(&study, i))
        .find(|c| c.sea == 2 && c.heading == 2 && c.speed == 1)
        .expect("the condition");
    let cases = matrix::cases_of(&study);
    let graham: Vec<_> = cases
        .iter()
        .copied()
        .filter(|k| !study.is_dynamic(k.person, k.load))
        .collect();
    let mut g = c.benchmark_group("sweep_dynamic");
    g.sample_size(10);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let all = rayon::ThreadPoolBuilder::new().build().unwrap();
    g.bench_function("graham_only_1t", |b| {
        b.iter(|| one.install(|| black_box(evaluate_condition(&study, &cond, &graham))))
    });
    g.bench_function("all_cases_1t", |b| {
        b.iter(|| one.install(|| black_box(evaluate_condition(&study, &cond, &cases))))
    });
    g.bench_function("all_cases_all_threads", |b| {
        b.iter(|| all.install(|| black_box(evaluate_condition(&study, &cond, &cases))))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
