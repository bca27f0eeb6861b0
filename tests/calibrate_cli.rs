//! End-to-end tests of `mii calibrate`: a synthetic trial (a motion file of
//! sums of sines written here, events logged from the Graham block's own
//! tip_frontal episodes at a known threshold, with missed events, timing
//! errors and false events) recovers the threshold; an events file naming
//! an unknown station is refused with the file and line named.

use mii::models::graham::GrahamBlock;
use nalgebra::Matrix3;
use serde_json::Value;
use shipmotion::frames::{MoVec, ShVec};
use shipmotion::kinematics::{AngleSequence, ShipState, StationFrame};
use shipmotion::motion::file::{AngleUnits, read_motion_file};
use shipmotion::motion::{MotionSource, TabulatedMotion};
use std::path::Path;
use std::process::Command;

const DT: f64 = 0.1;
const DURATION: f64 = 900.0;
const STATION: [f64; 3] = [10.0, 4.0, 3.0];

/// Roll, pitch (rad) and heave (m) as sums of sines; the file carries
/// positions and angles only (the reader splines the derivatives).
fn motion_text() -> String {
    let mut s = String::from("t x y z roll pitch yaw\n");
    let n = (DURATION / DT).round() as usize;
    let tau = std::f64::consts::TAU;
    for i in 0..=n {
        let t = i as f64 * DT;
        let roll = 0.10 * (tau * t / 9.0).sin()
            + 0.05 * (tau * t / 5.3 + 1.0).sin()
            + 0.03 * (tau * t / 13.7 + 2.0).sin();
        let pitch = 0.02 * (tau * t / 6.1 + 0.5).sin();
        let z = 0.6 * (tau * t / 7.2).sin();
        s.push_str(&format!("{t} 0 0 {z} {roll} {pitch} 0\n"));
    }
    s
}

/// |tip_frontal| of the default Graham person at the station, per sample.
fn tip_frontal_series(motion: &Path) -> Vec<(f64, f64)> {
    let record = read_motion_file(motion, AngleUnits::Rad, AngleSequence::Xyz).unwrap();
    let source = TabulatedMotion::new(&record).unwrap();
    let block = GrahamBlock::new(
        78.0,
        Matrix3::from_diagonal(&nalgebra::Vector3::new(47.2, 47.2, 1.0)),
        MoVec::from_array([0.0, 0.0, 0.9]),
        9.80665,
        "test",
    )
    .unwrap();
    let frame = StationFrame::new(ShVec::from_array(STATION), 0.0);
    record
        .samples
        .iter()
        .map(|s| {
            let ship = ShipState::from_sample(&source.sample(s.t), AngleSequence::Xyz);
            let r = block.reaction(&ship.station(&frame), None);
            let [_, _, fz, mx, _, _] = r.to_array();
            (s.t, (mx / fz).abs())
        })
        .collect()
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

fn trials_toml(events: &str) -> String {
    format!(
        r#"title = "synthetic trial"
fit = ["tip_frontal"]
[person]
model = "graham"
[[stations]]
name = "bridge"
position = [{}, {}, {}]
beta_deg = 0.0
[[runs]]
name = "run-01"
motion = {{ file = "run01.txt" }}
events = "{events}"
"#,
        STATION[0], STATION[1], STATION[2]
    )
}

fn mii(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mii"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn calibrate_recovers_a_known_tip_frontal_threshold() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write(dir, "run01.txt", &motion_text());
    let series = tip_frontal_series(&dir.join("run01.txt"));
    let max = series.iter().map(|p| p.1).fold(0.0, f64::max);
    let truth = 0.65 * max;
    // Episode starts: upcrossings of the truth level (linear interpolation).
    let mut starts = Vec::new();
    for w in series.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if a <= truth && b > truth {
            starts.push(t0 + (t1 - t0) * (truth - a) / (b - a));
        }
    }
    assert!(starts.len() >= 20, "{} episodes", starts.len());
    // Observers: miss every 5th, log +-0.3 s off, three false events.
    let mut events: Vec<(f64, &str)> = Vec::new();
    for (k, s) in starts.iter().enumerate() {
        if k % 5 == 4 {
            continue;
        }
        let jitter = 0.3 * (((k * 7919) % 11) as f64 / 5.0 - 1.0);
        events.push(((s + jitter).clamp(0.0, DURATION), "tip_frontal"));
    }
    for t in [100.5, 400.25, 777.75] {
        events.push((t, "unknown"));
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut csv = String::from("t,station,kind\n");
    for (t, k) in &events {
        csv.push_str(&format!("{t},bridge,{k}\n"));
    }
    write(dir, "run01-events.csv", &csv);
    write(dir, "trials.toml", &trials_toml("run01-events.csv"));
    let out = dir.join("out");
    let o = mii(&[
        "calibrate",
        dir.join("trials.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    for mode in ["slide", "tip_frontal", "tip_sagittal", "yaw"] {
        let t = &v["thresholds"][mode];
        for k in ["estimate", "ci95_low", "ci95_high", "default", "published"] {
            assert!(t.get(k).is_some(), "thresholds.{mode}.{k} missing");
        }
        assert!(t["published"]["source"].is_string());
    }
    for k in [
        "detection_probability",
        "timing_sd_s",
        "false_events_per_min",
    ] {
        for f in ["estimate", "ci95_low", "ci95_high"] {
            assert!(v[k].get(f).is_some(), "{k}.{f} missing");
        }
    }
    let runs = v["runs"].as_array().unwrap();
    assert!(!runs.is_empty());
    for r in runs {
        for k in [
            "name",
            "station",
            "mode",
            "observed",
            "predicted_default",
            "predicted_tuned",
        ] {
            assert!(r.get(k).is_some(), "runs[].{k} missing");
        }
    }
    let tf = &v["thresholds"]["tip_frontal"];
    let est = tf["estimate"].as_f64().unwrap();
    assert!(
        (est - truth).abs() <= 0.05 * truth,
        "tip_frontal {est} against truth {truth}"
    );
    let lo = tf["ci95_low"].as_f64().unwrap();
    let hi = tf["ci95_high"].as_f64().unwrap();
    eprintln!(
        "truth {truth}, estimate {est} [{lo}, {hi}], p {}, {} episodes",
        v["detection_probability"],
        starts.len()
    );
    assert!(lo <= truth && truth <= hi, "[{lo}, {hi}] misses {truth}");
    let p = v["detection_probability"]["estimate"].as_f64().unwrap();
    assert!((0.5..=1.0).contains(&p), "detection probability {p}");
    assert!(out.join("calibration.csv").is_file());
    let person = std::fs::read_to_string(out.join("tuned-person.toml")).unwrap();
    assert!(person.contains("[[persons]]") && person.contains("tip_frontal"));
}

#[test]
fn calibrate_refuses_an_unknown_station_naming_file_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write(dir, "run01.txt", &motion_text());
    write(
        dir,
        "bad-events.csv",
        "t,station,kind\n10.0,bridge,tip_frontal\n20.0,galley,unknown\n",
    );
    write(dir, "trials.toml", &trials_toml("bad-events.csv"));
    let out = dir.join("out");
    let o = mii(&[
        "calibrate",
        dir.join("trials.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad-events.csv"), "{err}");
    assert!(err.contains(":3:"), "{err}");
    assert!(err.contains("galley"), "{err}");
    assert!(!out.exists());
}
