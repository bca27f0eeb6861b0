//! Strip theory, all six DOF: the built-in frigate's offsets (41 sections),
//! 100 wave frequencies x 13 headings x 6 speeds, sectional tables included.
//!
//! `cargo bench -p shipmotion --bench strip -- --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use shipmotion::strip::hull::Hull;
use shipmotion::strip::sections::GridOptions;
use shipmotion::strip::stf::{Conditions, RollDampingModel, StripInput, strip_raos};
use std::f64::consts::PI;
use std::hint::black_box;

fn input() -> StripInput {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/hull/frigate-sections.csv"
    );
    let hull = Hull::read_csv(path).unwrap();
    StripInput {
        hull,
        mass_kg: None,
        cog: [-4.57, 0.0, 0.63],
        radii_of_gyration: [5.92, 31.1, 32.4],
        roll_damping: RollDampingModel::FractionOfCritical(0.07),
        reference_point: [-4.57, 0.0, 0.63],
        rho: 1025.0,
        g: 9.81,
        grid: GridOptions::default(),
        transom_terms: false,
    }
}

fn conditions() -> Conditions {
    Conditions {
        omegas: (0..100).map(|i| 0.2 + 0.018 * i as f64).collect(),
        headings: (0..13).map(|i| (15.0 * i as f64).to_radians()).collect(),
        speeds: (0..6).map(|i| 5.0 * i as f64 * 0.514_444).collect(),
    }
}

fn bench(c: &mut Criterion) {
    let inp = input();
    let cond = conditions();
    let mut g = c.benchmark_group("strip");
    g.sample_size(10);
    g.bench_function("frigate_41x100x13x6", |b| {
        b.iter(|| black_box(strip_raos(&inp, &cond, "frigate").unwrap()))
    });
    g.finish();
    let _ = PI;
}

criterion_group!(benches, bench);
criterion_main!(benches);
