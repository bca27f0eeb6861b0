//! Graham evaluation over 20 stations of one record: the sweep's hot loop.
//!
//! One 30-minute record at 10 Hz (18 000 samples) of a six-degree-of-freedom
//! multi-sine motion; per sample the ship state is computed once and shared,
//! then the batch evaluates all 20 stations (the seed's Table 1 block at
//! stations from bow to stern). Throughput is reported in station-samples
//! per second (criterion's "elements").
//!
//! * `batch_20_stations_18000_samples`: `ShipState::from_sample` and the
//!   batch kernel (`GrahamBatch::evaluate_into`);
//! * `reference_kernel_...`: the original kernel, for comparison.
//!
//! Run: `cargo bench --bench graham`

use criteria::indices::Reaction;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mii::models::graham::{GrahamBatch, GrahamBlock};
use shipmotion::frames::ShVec;
use shipmotion::kinematics::{Dof, ShipState, StationFrame};
use shipmotion::motion::MotionSource;
use shipmotion::motion::analytic::{SineComponent, SineMotion};
use std::hint::black_box;

fn record() -> Vec<shipmotion::kinematics::ShipMotionSample> {
    let comps = Dof::ALL
        .iter()
        .enumerate()
        .map(|(i, &dof)| SineComponent {
            dof,
            amplitude: if dof.is_rotation() { 0.05 } else { 0.8 },
            omega: 0.5 + 0.07 * i as f64,
            phase: 0.3 * i as f64,
        })
        .collect();
    let m = SineMotion::new(comps, shipmotion::kinematics::AngleSequence::Xyz).unwrap();
    (0..18_000).map(|i| m.sample(i as f64 * 0.1)).collect()
}

fn stations() -> Vec<(GrahamBlock, StationFrame)> {
    (0..20)
        .map(|i| {
            let x = -60.0 + 6.0 * i as f64;
            let st = StationFrame::new(
                ShVec::new(x, (i % 5) as f64 - 2.0, 3.0 + (i % 4) as f64 * 3.0),
                0.3 * i as f64,
            );
            (GrahamBlock::default(), st)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let rec = record();
    let batch = GrahamBatch::new(&stations()).unwrap();
    let seq = shipmotion::kinematics::AngleSequence::Xyz;
    let mut out = vec![Reaction::default(); batch.len()];
    let mut g = c.benchmark_group("graham");
    g.throughput(Throughput::Elements((rec.len() * batch.len()) as u64));
    g.bench_function("batch_20_stations_18000_samples", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for s in &rec {
                let ship = ShipState::from_sample(black_box(s), seq);
                batch.evaluate_into(&batch.shared(&ship), &mut out);
                acc += out[7].force.z();
            }
            black_box(acc)
        })
    });
    g.bench_function("reference_kernel_20_stations_18000_samples", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for s in &rec {
                let ship = ShipState::from_sample(black_box(s), seq);
                batch.evaluate_into_reference(&batch.shared(&ship), &mut out);
                acc += out[7].force.z();
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
