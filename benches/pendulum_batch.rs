//! Batched pendulum stepping: 20 pendulum persons at 20 stations on one ship
//! motion, one RK4 step of the whole batch per iteration (two motion samples
//! and ship states shared by all, the frame attitude and vertical angles per
//! heading, per case four evaluations of the equations of motion, the fall
//! check and the output row). Throughput in pendulum-steps per second
//! (criterion's "elements": 20 per iteration).
//!
//! * `batch_20_stations_20_headings`: every station has its own heading (no
//!   sharing of the frame attitude);
//! * `batch_20_stations_1_heading`: all stations share `beta = 0` (the usual
//!   deck layout);
//! * `single_20_stations`: the same 20 cases as 20 coupled runs stepped one
//!   after the other (the path the batch replaces);
//! * `batch_20_stations_1_heading_tabulated_dt_0.05`: as the sweep runs it:
//!   the motion a tabulated record (10 Hz, interpolated), `dt = 0.05` s.
//!
//! Run: `cargo bench --bench pendulum_batch`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mii::models::coupled::{CoupledConfig, CoupledRun, FallAction, PersonConfig};
use mii::models::pendulum::PendulumConfig;
use mii::models::pendulum_batch::{BatchSink, PendulumBatch};
use mii::models::stepper::ModelOutput;
use shipmotion::frames::ShVec;
use shipmotion::kinematics::{AngleSequence, Dof, StationFrame};
use shipmotion::motion::MotionRecord;
use shipmotion::motion::analytic::{SineComponent, SineMotion};
use shipmotion::motion::tabulated::TabulatedMotion;
use std::hint::black_box;

fn motion() -> SineMotion {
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
    SineMotion::new(comps, AngleSequence::Xyz).unwrap()
}

fn cases_dt(shared_heading: bool, dt: f64) -> Vec<CoupledConfig> {
    let mut c = cases(shared_heading);
    for c in &mut c {
        c.dt = dt;
        c.duration = 3000.0;
    }
    c
}

fn cases(shared_heading: bool) -> Vec<CoupledConfig> {
    (0..20)
        .map(|i| {
            let x = -60.0 + 6.0 * i as f64;
            let beta = if shared_heading { 0.0 } else { 0.3 * i as f64 };
            let station = StationFrame::new(
                ShVec::new(x, (i % 5) as f64 - 2.0, 3.0 + (i % 4) as f64 * 3.0),
                beta,
            );
            CoupledConfig {
                duration: 1.0e5,
                dt: 0.01,
                on_fall: FallAction::Continue,
                person: Some(PersonConfig::Pendulum(PendulumConfig {
                    station,
                    initial: [0.05, -0.03],
                    initial_rate: [0.1, 0.05],
                    ..Default::default()
                })),
                ..Default::default()
            }
        })
        .collect()
}

struct Acc(f64);

impl BatchSink for Acc {
    fn row(&mut self, _case: usize, _t: f64, out: &ModelOutput) -> mii::error::Result<()> {
        self.0 += out.reaction.force.z();
        Ok(())
    }
}

fn bench(c: &mut Criterion) {
    let m = motion();
    let mut g = c.benchmark_group("pendulum_batch");
    g.throughput(Throughput::Elements(20));
    for (name, shared) in [
        ("batch_20_stations_20_headings", false),
        ("batch_20_stations_1_heading", true),
    ] {
        let cs = cases(shared);
        let refs: Vec<&CoupledConfig> = cs.iter().collect();
        let mut batch = PendulumBatch::new(&refs, &m).unwrap();
        let mut sink = Acc(0.0);
        g.bench_function(name, |b| {
            b.iter(|| black_box(batch.step(&mut sink).unwrap()))
        });
        black_box(sink.0);
    }
    let rec = MotionRecord::from_source(&m, 0.0, 0.1, 36_000).unwrap();
    let tab = TabulatedMotion::new(&rec).unwrap();
    let cs = cases_dt(true, 0.05);
    let refs: Vec<&CoupledConfig> = cs.iter().collect();
    let mut batch = PendulumBatch::new(&refs, &tab).unwrap();
    let mut sink = Acc(0.0);
    g.bench_function("batch_20_stations_1_heading_tabulated_dt_0.05", |b| {
        b.iter(|| {
            if !batch.step(&mut sink).unwrap() {
                batch = PendulumBatch::new(&refs, &tab).unwrap();
            }
        })
    });
    black_box(sink.0);
    let cs = cases(false);
    let mut runs: Vec<CoupledRun> = cs.iter().map(|c| CoupledRun::new(c, &m).unwrap()).collect();
    g.bench_function("single_20_stations", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for r in runs.iter_mut() {
                black_box(r.step().unwrap());
                acc += r.row().unwrap().person.unwrap().reaction.force.z();
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
