//! `mii calibrate` at the size: 4 runs x 20 min x 2 stations at
//! 20 Hz, every run from a noisy motion sensor (the heavier input: import,
//! filter, noise twin, station kinematics), fitting two thresholds and the
//! observers' parameters, writing every output (JSON, CSV, plots, report).
//!
//! The trials: the independent generator's two sensor runs
//! (`scripts/calibration/synth_sensor_trials.py`, data in
//! `criteria/tests/data/calibration/sensor/`), each used twice (runs a to
//! d), observed at its station and at a second one 0.5 m forward (the same
//! log copied to it). The sensor files are computed from the generator's
//! motion components as in `tests/calibrate_cli.rs`.
//!
//! * `calibrate_4_runs_20_min_2_stations_20_hz`: `mii::calibrate::calibrate`
//!   in process (file reading to report writing).
//!
//! The folder is left in `$TMPDIR/mii-calibrate-bench/` so the whole
//! process can be timed as well:
//! `/usr/bin/time -v target/release/mii calibrate $TMPDIR/mii-calibrate-bench/trials.toml --out /tmp/x --force --quiet`.
//!
//! Run: `cargo bench --bench calibrate`

#[path = "../tests/calibrate_support/mod.rs"]
mod calibrate_support;

use calibrate_support::{Motion, SensorNoise, data, sensor_csv, vec3};
use criterion::{Criterion, criterion_group, criterion_main};
use serde_json::Value;
use std::path::{Path, PathBuf};

const NOISE: SensorNoise = SensorNoise {
    angle_deg: 0.01,
    rate_deg_s: 0.01,
    force_m_s2: 0.01,
};

/// Writes the trials folder; returns the trials file.
fn setup(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let truth: Value = serde_json::from_str(&data("truth.json")).unwrap();
    let m = Motion::load();
    let fs = truth["fs_hz"].as_f64().unwrap();
    let n = truth["samples"].as_u64().unwrap() as usize;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let st = vec3(&truth["station"]);
    let ps = vec3(&truth["sensor"]);
    let mut toml = format!(
        "title = \"bench: 4 runs x 20 min x 2 stations at 20 Hz\"\n\
         fit = [\"tip_frontal\", \"tip_sagittal\"]\n\
         [person]\nmodel = \"graham\"\nmass = 78.0\ninertia = [1e-6, 1e-6, 1e-6]\n\
         cg = [0.0, 0.0, 1.0]\ngravity = 9.80665\n\
         thresholds = {{ slide = 10.0, tip_frontal = 0.2, tip_sagittal = 0.2, yaw = 10.0 }}\n\
         [filter]\norder = 4\ncutoff_hz = 0.5\n\
         [[stations]]\nname = \"deck\"\nposition = [{}, {}, {}]\nbeta_deg = 0.0\n\
         [[stations]]\nname = \"deck-fwd\"\nposition = [{}, {}, {}]\nbeta_deg = 0.0\n",
        st[0],
        st[1],
        st[2] - 1.0,
        st[0] + 0.5,
        st[1],
        st[2] - 1.0
    );
    for (k, name) in ["run-a", "run-b", "run-c", "run-d"].iter().enumerate() {
        let src = if k % 2 == 0 { "run-a" } else { "run-b" };
        let csv = sensor_csv(&m, src, &t, &ps, NOISE, 100 + k as u64);
        std::fs::write(dir.join(format!("{name}-mru.csv")), csv).unwrap();
        let ev = data(&format!("{src}-events.csv"));
        let mut lines: Vec<(f64, String)> = Vec::new();
        for l in ev.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            let tt: f64 = l.split(',').next().unwrap().parse().unwrap();
            lines.push((tt, l.to_string()));
            lines.push((tt, l.replacen(",deck,", ",deck-fwd,", 1)));
        }
        lines.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = String::from("t,station,kind\n");
        for (_, l) in lines {
            out.push_str(&l);
            out.push('\n');
        }
        std::fs::write(dir.join(format!("{name}-events.csv")), out).unwrap();
        toml.push_str(&format!(
            "[[runs]]\nname = \"{name}\"\nmotion = {{ mru = \"{name}-mru.csv\", position = [{}, {}, {}] }}\nevents = \"{name}-events.csv\"\n",
            ps[0], ps[1], ps[2]
        ));
    }
    let p = dir.join("trials.toml");
    std::fs::write(&p, toml).unwrap();
    p
}

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join("mii-calibrate-bench");
    let trials = setup(&dir);
    let out = dir.join("out");
    let mut g = c.benchmark_group("calibrate");
    g.sample_size(10);
    g.bench_function("calibrate_4_runs_20_min_2_stations_20_hz", |b| {
        b.iter(|| mii::calibrate::calibrate(&trials, Some(&out), true, None).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
