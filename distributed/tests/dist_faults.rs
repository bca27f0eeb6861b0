//! Faults of a distributed run, each with a clear message and no corrupted
//! output: a unit killed mid-run, a unit started twice under one name, a
//! unit of another data-model version; and pause, resume and stop.

mod support;

use std::time::{Duration, Instant};
use support::*;

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Reads the stderr of a running child until `needle` appears (or panics
/// after `limit`); returns what was read.
fn await_stderr(c: &mut Proc, needle: &str, limit: Duration) -> String {
    use std::io::Read;
    let err = c.child().stderr.as_mut().expect("piped stderr");
    let start = Instant::now();
    let mut seen = Vec::new();
    let mut buf = [0u8; 256];
    while !String::from_utf8_lossy(&seen).contains(needle) {
        assert!(
            start.elapsed() < limit,
            "no {needle:?} on stderr after {} s: {}",
            limit.as_secs(),
            String::from_utf8_lossy(&seen)
        );
        let n = err.read(&mut buf).unwrap();
        assert!(
            n > 0,
            "stderr closed before {needle:?}: {}",
            String::from_utf8_lossy(&seen)
        );
        seen.extend_from_slice(&buf[..n]);
    }
    String::from_utf8_lossy(&seen).into_owned()
}

#[test]
fn a_unit_killed_mid_run_ends_the_run_and_keeps_complete_rows() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = write_case(dir.path(), "killed", &pendulum_case(60.0, &out));
    let s = session("killed");
    let port = free_port();
    let coord = coordinator(&case, &out, &s, port, &["--pace", "realtime"]);
    let mut units: Vec<_> = ROLES
        .iter()
        .map(|r| (*r, unit(r, &case, &s, port, &[])))
        .collect();
    // Let the run go for a while (real time: about 1.5 s of it), then kill
    // the load.
    std::thread::sleep(Duration::from_secs(4));
    let load = units.iter_mut().find(|(r, _)| *r == "load").unwrap();
    load.1.kill();
    let o = wait(coord, "the coordinator", Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("unit 'load' disappeared"), "{e}");
    // The rows written are complete and valid, on the grid from t = 0.
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    assert!(header.contains(&"link_force".to_string()));
    assert!(rows.len() >= 10, "{} rows", rows.len());
    for (i, r) in rows.iter().enumerate() {
        assert!(
            (r[0] - i as f64 * 0.01).abs() < 1e-9,
            "row {i}: t = {}",
            r[0]
        );
        assert!(r.iter().all(|v| v.is_finite()));
    }
    assert!(rows.len() < 6001, "the run should not have finished");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["distributed"]["complete"], serde_json::json!(false));
    assert!(
        summary["distributed"]["ended"]
            .as_str()
            .unwrap()
            .contains("unit 'load' disappeared"),
        "{summary}"
    );
    assert_eq!(
        summary["distributed"]["rows"],
        serde_json::json!(rows.len())
    );
    // The other units stop with the run.
    for (r, u) in units.into_iter().filter(|(r, _)| *r != "load") {
        let uo = wait(u, r, Duration::from_secs(30));
        assert!(uo.status.success(), "unit {r}: {}", stderr(&uo));
    }
}

#[test]
fn a_second_unit_of_one_name_is_refused_and_the_run_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = write_case(dir.path(), "twice", &pendulum_case(2.0, &out));
    let s = session("twice");
    let port = free_port();
    let mut coord = coordinator(&case, &out, &s, port, &["--pace", "fast", "--wait-start"]);
    let units: Vec<_> = ROLES
        .iter()
        .map(|r| (*r, unit(r, &case, &s, port, &[])))
        .collect();
    await_stderr(
        &mut coord,
        "waiting for `mii dist ctl start",
        Duration::from_secs(60),
    );
    let second = unit("person", &case, &s, port, &[]);
    let so = wait(second, "the second person", Duration::from_secs(60));
    assert!(!so.status.success());
    let e = stderr(&so);
    assert!(
        e.contains("a unit named 'person' is already running in session"),
        "{e}"
    );
    let c = ctl("start", &s, port);
    assert!(c.status.success(), "{}", stderr(&c));
    let o = wait(coord, "the coordinator", Duration::from_secs(120));
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = read_csv(&out.join("timeseries.csv"));
    assert_eq!(rows.len(), 201);
    for (r, u) in units {
        let uo = wait(u, r, Duration::from_secs(30));
        assert!(uo.status.success(), "unit {r}: {}", stderr(&uo));
    }
}

#[test]
fn a_unit_of_another_data_model_is_refused_with_both_versions() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = write_case(dir.path(), "version", &pendulum_case(2.0, &out));
    let s = session("version");
    let port = free_port();
    let coord = coordinator(&case, &out, &s, port, &["--pace", "fast"]);
    let units: Vec<_> = ROLES
        .iter()
        .map(|r| {
            let extra: &[&str] = if *r == "load" {
                &["--data-model", "2"]
            } else {
                &[]
            };
            (*r, unit(r, &case, &s, port, extra))
        })
        .collect();
    let o = wait(coord, "the coordinator", Duration::from_secs(120));
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("unit 'load'")
            && e.contains("speaks data model 2")
            && e.contains("data model 1"),
        "{e}"
    );
    // Nothing was written: the run never started.
    assert!(!out.join("timeseries.csv").exists());
    for (r, u) in units {
        let _ = wait(u, r, Duration::from_secs(30));
    }
}

#[test]
fn a_run_pauses_resumes_and_stops_on_request_and_the_viewer_follows() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = write_case(dir.path(), "ctl", &pendulum_case(120.0, &out));
    let s = session("ctl");
    let port = free_port();
    let http = free_port();
    let coord = coordinator(&case, &out, &s, port, &["--pace", "realtime"]);
    let units: Vec<_> = ROLES
        .iter()
        .map(|r| (*r, unit(r, &case, &s, port, &[])))
        .collect();
    let viewer = viewer(&s, port, http);
    let t_of = || -> f64 {
        let v: serde_json::Value = serde_json::from_str(&http_get(http, "/state")).unwrap();
        v["frame"]["t"].as_f64().unwrap_or(-1.0)
    };
    let start = Instant::now();
    while t_of() < 0.5 {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "the viewer shows no frame"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    assert!(ctl("pause", &s, port).status.success());
    std::thread::sleep(Duration::from_millis(500));
    let a = t_of();
    std::thread::sleep(Duration::from_millis(1000));
    let b = t_of();
    assert!(
        (a - b).abs() < 1e-12,
        "time went on while paused: {a} -> {b}"
    );
    assert!(ctl("resume", &s, port).status.success());
    std::thread::sleep(Duration::from_millis(1000));
    let c = t_of();
    assert!(c > b + 0.3, "time did not go on after resume: {b} -> {c}");
    assert!(ctl("stop", &s, port).status.success());
    let o = wait(coord, "the coordinator", Duration::from_secs(60));
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        summary["distributed"]["ended"]
            .as_str()
            .unwrap()
            .contains("stopped on request"),
        "{summary}"
    );
    let (_, rows) = read_csv(&out.join("timeseries.csv"));
    assert!(
        rows.len() > 100 && rows.len() < 12001,
        "{} rows",
        rows.len()
    );
    for (r, u) in units {
        let uo = wait(u, r, Duration::from_secs(30));
        assert!(uo.status.success(), "unit {r}: {}", stderr(&uo));
    }
    drop(viewer);
}
