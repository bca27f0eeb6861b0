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
//! * `reference_kernel_...`: the original kernel, for comparison;
//! * `paired_rows_kernel_...`: the previous upright kernel (rows of one
//!   station in pairs, `(Fz, Mz)` among them), kept here to compare the
//!   current one against on a loaded machine.
//!
//! Run: `cargo bench --bench graham`

use criteria::indices::Reaction;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mii::models::graham::{GrahamBatch, GrahamBlock, SharedSample};
use shipmotion::frames::{MoVec, ShVec};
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

/// The previous upright kernel: per station, the rows in the pairs
/// `(Fx, Fy)`, `(Mx, My)`, `(Fz, Mz)`, column by column, skipping the
/// columns where both rows of a pair are zero.
struct PairedRows {
    pairs: Vec<[[[f64; 2]; 3]; 12]>,
}

const PAIR_ROWS: [[usize; 2]; 3] = [[0, 1], [3, 4], [2, 5]];

/// Columns where both rows of a pair are zero for the upright block.
const PAIR_ZEROS: [[bool; 12]; 3] = {
    const F: bool = false;
    const T: bool = true;
    [
        [F, F, T, F, F, F, F, F, F, F, F, F],
        [F, F, T, F, F, F, F, F, F, F, F, F],
        [T, T, F, F, F, F, F, F, T, T, F, F],
    ]
};

/// `C u` for one station in the pairs layout (the previous kernel's body).
#[inline(always)]
fn apply_pairs(c: &[[[f64; 2]; 3]; 12], u: &[f64; 12]) -> [[f64; 2]; 3] {
    let mut r = [[0.0; 2]; 3];
    for k in 0..12 {
        let uk = u[k];
        for p in 0..3 {
            if PAIR_ZEROS[p][k] {
                continue;
            }
            for l in 0..2 {
                r[p][l] += c[k][p][l] * uk;
            }
        }
    }
    r
}

impl PairedRows {
    fn new(batch: &GrahamBatch) -> Self {
        let pairs = (0..batch.len())
            .map(|i| {
                let c = batch.coefficients(i);
                std::array::from_fn(|k| std::array::from_fn(|p| PAIR_ROWS[p].map(|row| c[row][k])))
            })
            .collect();
        Self { pairs }
    }

    #[inline]
    fn evaluate_into(&self, batch: &GrahamBatch, shared: &SharedSample, out: &mut [Reaction]) {
        let u = &shared.u;
        if !batch.skips_upright_zeros() || !u.iter().all(|v| v.is_finite()) {
            return batch.evaluate_into_reference(shared, out);
        }
        for (c, o) in self.pairs.iter().zip(out.iter_mut()) {
            let r = apply_pairs(c, u);
            let mut v = [0.0; 6];
            for p in 0..3 {
                for l in 0..2 {
                    v[PAIR_ROWS[p][l]] = r[p][l];
                }
            }
            *o = Reaction {
                force: MoVec::new(v[0], v[1], v[2]),
                moment: MoVec::new(v[3], v[4], v[5]),
            };
        }
    }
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
    let paired = PairedRows::new(&batch);
    g.bench_function("paired_rows_kernel_20_stations_18000_samples", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for s in &rec {
                let ship = ShipState::from_sample(black_box(s), seq);
                paired.evaluate_into(&batch, &batch.shared(&ship), &mut out);
                acc += out[7].force.z();
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
