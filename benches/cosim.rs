//! In-process cost of the co-simulation units against the monolithic driver,
//! for fmu/tests/data/pendulum-slung-bar.toml (pendulum person, bar, slung
//! load, sums-of-sines deck):
//!
//! * `coupled_held_step`: one step of `CoupledRun` with `coupling = "held"`;
//! * `units_held_step`: one step of the Rust held master over the four
//!   units (`mii::cosim::HeldMaster`): every unit's `do_step` plus the
//!   exchange of 125 values through `get_real` / `set_real`.
//!
//! The same system as FMUs in FMPy is timed by
//! `python3 fmu/tests/fmi_master.py time DIR` (docs/performance.md).
//!
//! Run: `cargo bench --bench cosim -- --measurement-time 3`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mii::case::Case;
use mii::cosim::HeldMaster;
use mii::models::coupled::CoupledRun;
use mii::run::coupled::coupled_config;
use mii::run::motion::prepare_motion;
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu/tests/data/pendulum-slung-bar.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    // Long enough that the loops below never reach the end.
    let text = text.replace("duration = 10.0", "duration = 100000.0");
    let case = Case::from_str(&text, &path).unwrap();
    let motion = prepare_motion(&case).unwrap();
    let cfg = coupled_config(&case, 0.0);
    let mut g = c.benchmark_group("cosim");
    g.throughput(Throughput::Elements(1));
    let mut run = CoupledRun::new(&cfg, motion.source.as_ref()).unwrap();
    g.bench_function("coupled_held_step", |b| {
        b.iter(|| black_box(run.step().unwrap()))
    });
    let mut m = HeldMaster::new(&text, &path).unwrap();
    m.initialize(0.0).unwrap();
    g.bench_function("units_held_step", |b| {
        b.iter(|| black_box(m.step(case.run.dt).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
