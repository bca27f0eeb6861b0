//! The spectral method of pendulum persons: one condition of
//! `examples/pendulum-default-study.toml` turned spectral (sea state 6,
//! beam seas, 15 kn), evaluated as the sweep does, on one thread.
//!
//! * `pendulum_moments_1_station`: [`PendulumLinear::moments`] of one
//!   station over the condition's wave components (the cost per pendulum
//!   case; the component count is printed);
//! * `condition_pendulum_20_cases`: the condition's 20 pendulum cases
//!   (linearisations, moments, validity and rates);
//! * `condition_block_20_cases`: its 20 Graham-block cases, for comparison;
//! * `pendulum_linearise`: [`PendulumLinear::new`] (once per station and
//!   person per condition).
//!
//! Run: `cargo bench --bench pendulum_spectral`

use criterion::{Criterion, criterion_group, criterion_main};
use mii::models::pendulum_linear::PendulumLinear;
use mii::study::Study;
use mii::sweep::{evaluate_condition, matrix, spectral_grid};
use std::hint::black_box;
use std::path::Path;

fn study() -> Study {
    let text = include_str!("../examples/pendulum-default-study.toml")
        .replace("method = \"time\"", "method = \"spectral\"");
    Study::from_str(&text, Path::new("pendulum-default-study.toml"), None).expect("the example")
}

fn bench(c: &mut Criterion) {
    let study = study();
    // Sea state 6 (index 3), 90 deg (index 6), 15 kn (index 2).
    let cond = (0..study.conditions_count())
        .map(|i| matrix::condition(&study, i))
        .find(|c| c.sea == 3 && c.heading == 6 && c.speed == 2)
        .expect("the condition");
    let cases = matrix::cases_of(&study);
    let pendulum = study
        .persons
        .iter()
        .position(|p| p.spec.model.is_dynamic())
        .expect("a pendulum person");
    let (pend, block): (Vec<_>, Vec<_>) = cases.iter().partition(|k| k.person == pendulum);
    let comps = mii::seaway::condition_components(
        &study,
        cond.sea,
        cond.heading,
        cond.speed,
        spectral_grid(&study, cond.speed).unwrap(),
    )
    .unwrap();
    println!(
        "wave components of the condition: {}",
        comps.components().len()
    );
    let cfg = study
        .pendulum_config(&study.stations[16].frame, pendulum)
        .unwrap();
    let lin = PendulumLinear::new(&cfg).unwrap();
    let mut g = c.benchmark_group("pendulum_spectral");
    g.sample_size(20);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.bench_function("pendulum_moments_1_station", |b| {
        b.iter(|| black_box(lin.moments(black_box(comps.components()))))
    });
    g.bench_function("pendulum_linearise", |b| {
        b.iter(|| black_box(PendulumLinear::new(black_box(&cfg)).unwrap()))
    });
    g.bench_function("condition_pendulum_20_cases", |b| {
        b.iter(|| one.install(|| black_box(evaluate_condition(&study, &cond, &pend))))
    });
    g.bench_function("condition_block_20_cases", |b| {
        b.iter(|| one.install(|| black_box(evaluate_condition(&study, &cond, &block))))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
