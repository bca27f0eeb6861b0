//! One RK4 step of the spatial inverted pendulum (PSM3D): the hot loop of
//! time-domain runs. Target: >= 1 million steps per second per core.
//!
//! * `pendulum_rk4_step`: one step of the model with the station kinematics
//!   at `t`, `t + dt/2`, `t + dt` given (what the coupled driver hands each
//!   model; four evaluations of the equations of motion, each a 3 x 3 solve);
//! * `pendulum_rk4_step_with_kinematics`: the same plus what a run adds per
//!   step: two ship states from motion samples and the station transfer;
//! * `coupled_step_pendulum_slung_link`: one step of the coupled driver
//!   (pendulum person, slung load, link, stage-force coupling), including
//!   its two motion samples.
//!
//! Run: `cargo bench --bench pendulum_step`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mii::models::coupled::{CoupledConfig, CoupledRun, LoadConfig, PersonConfig};
use mii::models::link::LinkConfig;
use mii::models::pendulum::{Pendulum, PendulumConfig};
use mii::models::slung::SlungLoadConfig;
use mii::models::stepper::ModelUnit;
use shipmotion::frames::{InVec, ShVec};
use shipmotion::kinematics::{AngleSequence, Dof, ShipMotionSample, ShipState, StationFrame};
use shipmotion::motion::MotionSource;
use shipmotion::motion::analytic::{SineComponent, SineMotion};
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

fn bench(c: &mut Criterion) {
    let m = motion();
    let cfg = PendulumConfig {
        initial: [0.05, -0.03],
        initial_rate: [0.1, 0.05],
        ..Default::default()
    };
    let frame = cfg.station;
    let dt = 0.01;
    let t = 12.34;
    let ship = |t: f64| ShipState::from_sample(&m.sample(t), AngleSequence::Xyz);
    let kin = [
        ship(t).station(&frame),
        ship(t + 0.5 * dt).station(&frame),
        ship(t + dt).station(&frame),
    ];
    let link = InVec::new(12.0, -5.0, 3.0);

    let mut g = c.benchmark_group("pendulum");
    g.throughput(Throughput::Elements(1));
    let mut unit = ModelUnit::new(Pendulum::new(&cfg, "stability").unwrap(), t);
    let y0: Vec<f64> = unit.state().to_vec();
    let mut count = 0u32;
    g.bench_function("pendulum_rk4_step", |b| {
        b.iter(|| {
            // Restart now and then so the state stays in its normal range.
            count += 1;
            if count.is_multiple_of(4096) {
                unit.set_state(&y0);
            }
            black_box(
                unit.step(black_box(dt), black_box(&kin), black_box(&link))
                    .unwrap(),
            )
        })
    });

    let samples: Vec<ShipMotionSample> = (0..4097).map(|i| m.sample(i as f64 * 0.5 * dt)).collect();
    let mut unit = ModelUnit::new(Pendulum::new(&cfg, "stability").unwrap(), 0.0);
    let mut i = 0usize;
    let mut start = ShipState::from_sample(&samples[0], AngleSequence::Xyz);
    g.bench_function("pendulum_rk4_step_with_kinematics", |b| {
        b.iter(|| {
            if i + 2 >= samples.len() {
                i = 0;
                start = ShipState::from_sample(&samples[0], AngleSequence::Xyz);
                unit.set_state(&y0);
            }
            let mid = ShipState::from_sample(&samples[i + 1], AngleSequence::Xyz);
            let end = ShipState::from_sample(&samples[i + 2], AngleSequence::Xyz);
            let kin = [
                start.station(&frame),
                mid.station(&frame),
                end.station(&frame),
            ];
            let r = unit.step(dt, &kin, &link).unwrap();
            start = end;
            i += 2;
            black_box(r)
        })
    });

    let run_cfg = CoupledConfig {
        duration: 1.0e5,
        dt,
        person: Some(PersonConfig::Pendulum(PendulumConfig {
            station: StationFrame::new(ShVec::new(-20.0, 1.0, 5.0), 0.3),
            ..Default::default()
        })),
        load: Some(LoadConfig::Slung(SlungLoadConfig {
            station: StationFrame::new(ShVec::new(-18.5, 1.2, 7.54), -0.2),
            ..Default::default()
        })),
        link: Some(LinkConfig::default()),
        ..Default::default()
    };
    let long = motion();
    let mut run = CoupledRun::new(&run_cfg, &long).unwrap();
    g.bench_function("coupled_step_pendulum_slung_link", |b| {
        b.iter(|| black_box(run.step().unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
