//! CPU-time throughput probes for the batch kernels (ignored by default; run
//! with `cargo test --release --test kernel_cpu_time -- --ignored --nocapture`).
//! On a shared machine criterion's wall-clock figures swing with the load;
//! the CPU time the thread actually ran (`/proc/thread-self/schedstat`,
//! Linux) is steadier. Prints elements per CPU second.

use criteria::indices::Reaction;
use mii::models::coupled::{CoupledConfig, CoupledRun, FallAction, PersonConfig};
use mii::models::graham::{GrahamBatch, GrahamBlock};
use mii::models::pendulum::PendulumConfig;
use mii::models::pendulum_batch::{BatchSink, PendulumBatch};
use mii::models::stepper::ModelOutput;
use shipmotion::frames::ShVec;
use shipmotion::kinematics::{AngleSequence, Dof, ShipMotionSample, ShipState, StationFrame};
use shipmotion::motion::MotionSource;
use shipmotion::motion::analytic::{SineComponent, SineMotion};
use std::hint::black_box;

fn cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

fn rate(name: &str, elements: f64, mut f: impl FnMut()) {
    f();
    let (Some(c0), t0) = (cpu_ns(), std::time::Instant::now()) else {
        return;
    };
    let mut reps = 0;
    while cpu_ns().unwrap() - c0 < 1_500_000_000 {
        f();
        reps += 1;
    }
    let cpu = (cpu_ns().unwrap() - c0) as f64 * 1e-9;
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "{name}: {:.2} M/s per CPU second ({:.2} M/s wall)",
        elements * reps as f64 / cpu * 1e-6,
        elements * reps as f64 / wall * 1e-6
    );
}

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

#[test]
#[ignore]
fn graham_cpu_time() {
    let m = motion();
    let rec: Vec<ShipMotionSample> = (0..18_000).map(|i| m.sample(i as f64 * 0.1)).collect();
    let items: Vec<(GrahamBlock, StationFrame)> = (0..20)
        .map(|i| {
            let x = -60.0 + 6.0 * i as f64;
            let st = StationFrame::new(
                ShVec::new(x, (i % 5) as f64 - 2.0, 3.0 + (i % 4) as f64 * 3.0),
                0.3 * i as f64,
            );
            (GrahamBlock::default(), st)
        })
        .collect();
    let batch = GrahamBatch::new(&items).unwrap();
    let seq = AngleSequence::Xyz;
    let mut out = vec![Reaction::default(); 20];
    let n = (rec.len() * 20) as f64;
    let ships: Vec<ShipState> = rec.iter().map(|s| ShipState::from_sample(s, seq)).collect();
    rate("graham reference kernel (ship states given)", n, || {
        for s in &ships {
            batch.evaluate_into_reference(&batch.shared(black_box(s)), &mut out);
        }
        black_box(&out);
    });
    rate("graham new kernel (ship states given)", n, || {
        for s in &ships {
            batch.evaluate_into(&batch.shared(black_box(s)), &mut out);
        }
        black_box(&out);
    });
    rate("graham reference kernel + from_sample", n, || {
        for s in &rec {
            let ship = ShipState::from_sample(black_box(s), seq);
            batch.evaluate_into_reference(&batch.shared(&ship), &mut out);
        }
        black_box(&out);
    });
    rate("graham new kernel + from_sample", n, || {
        for s in &rec {
            let ship = ShipState::from_sample(black_box(s), seq);
            batch.evaluate_into(&batch.shared(&ship), &mut out);
        }
        black_box(&out);
    });
    rate("graham new kernel + ship_state", n, || {
        for s in &rec {
            let ship = ShipState::from_sample(black_box(s), seq);
            batch.evaluate_into(&batch.shared(&ship), &mut out);
        }
        black_box(&out);
    });
}

struct Acc(f64);

impl BatchSink for Acc {
    fn row(&mut self, _case: usize, _t: f64, out: &ModelOutput) -> mii::error::Result<()> {
        self.0 += out.reaction.force.z();
        Ok(())
    }
}

#[test]
#[ignore]
fn pendulum_cpu_time() {
    let m = motion();
    for shared in [false, true] {
        let cs: Vec<CoupledConfig> = (0..20)
            .map(|i| {
                let beta = if shared { 0.0 } else { 0.3 * i as f64 };
                CoupledConfig {
                    duration: 1.0e5,
                    dt: 0.01,
                    on_fall: FallAction::Continue,
                    person: Some(PersonConfig::Pendulum(PendulumConfig {
                        station: StationFrame::new(
                            ShVec::new(-60.0 + 6.0 * i as f64, (i % 5) as f64 - 2.0, 3.0),
                            beta,
                        ),
                        initial: [0.05, -0.03],
                        initial_rate: [0.1, 0.05],
                        ..Default::default()
                    })),
                    ..Default::default()
                }
            })
            .collect();
        let refs: Vec<&CoupledConfig> = cs.iter().collect();
        let mut batch = PendulumBatch::new(&refs, &m).unwrap();
        let mut sink = Acc(0.0);
        rate(
            &format!("pendulum batch, 20 stations, shared heading {shared}"),
            20.0 * 200.0,
            || {
                for _ in 0..200 {
                    batch.step(&mut sink).unwrap();
                }
            },
        );
        if !shared {
            let mut runs: Vec<CoupledRun> =
                cs.iter().map(|c| CoupledRun::new(c, &m).unwrap()).collect();
            rate(
                "pendulum single coupled runs, 20 stations",
                20.0 * 200.0,
                || {
                    for _ in 0..200 {
                        for r in runs.iter_mut() {
                            black_box(r.step().unwrap());
                            black_box(r.row().unwrap());
                        }
                    }
                },
            );
        }
        black_box(sink.0);
    }
}
