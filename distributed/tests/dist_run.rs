//! End to end: the units of a case as separate `mii-dist unit` processes on
//! the loopback interface, a `mii-dist run` coordinator pacing them as fast
//! as possible, against the monolithic `mii run` of the same case with
//! `coupling = "held"` (the source report's Figs. 91-96 check: the reaction
//! forces and moments of the person, and every other column, agree to
//! 1e-9).

mod support;

use std::path::Path;
use std::time::Duration;
use support::*;

/// Runs `case` monolithically (the `mii` library's `mii run`) into `out`.
fn monolithic(case: &Path, out: &Path) {
    let c = mii::case::Case::load(case).unwrap();
    mii::run::run_case(&c, Some(out), false, &mii::run::Silent).unwrap();
}

/// Runs `case` distributed, every unit its own process; returns the
/// coordinator's stdout.
fn distributed(case: &Path, out: &Path, name: &str, roles: &[&str]) -> String {
    let s = session(name);
    let port = free_port();
    let coord = coordinator(case, out, &s, port, &["--pace", "fast"]);
    let units: Vec<_> = roles
        .iter()
        .map(|r| (*r, unit(r, case, &s, port, &[])))
        .collect();
    let o = wait(coord, "the coordinator", Duration::from_secs(300));
    assert!(
        o.status.success(),
        "mii-dist run failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    for (r, u) in units {
        let uo = wait(u, r, Duration::from_secs(30));
        assert!(
            uo.status.success(),
            "unit {r} failed: {}",
            String::from_utf8_lossy(&uo.stderr)
        );
    }
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Every value of two tables within 1e-9 (relative, absolute below 1);
/// returns the largest difference.
fn assert_same(a: &Path, b: &Path) -> f64 {
    let (ha, ra) = read_csv(a);
    let (hb, rb) = read_csv(b);
    assert_eq!(ha, hb, "columns");
    assert_eq!(ra.len(), rb.len(), "rows");
    let mut worst: f64 = 0.0;
    for (i, (x, y)) in ra.iter().zip(&rb).enumerate() {
        for (j, (u, v)) in x.iter().zip(y).enumerate() {
            let d = (u - v).abs();
            worst = worst.max(d / u.abs().max(1.0));
            assert!(
                d <= 1e-9 * u.abs().max(1.0),
                "row {i} column {}: {u} (monolithic) vs {v} (distributed)",
                ha[j]
            );
        }
    }
    worst
}

fn check_case(name: &str, text: impl Fn(&Path) -> String, roles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let mono = dir.path().join("mono");
    let dist = dir.path().join("dist");
    let case = write_case(dir.path(), name, &text(&mono));
    monolithic(&case, &mono);
    let stdout = distributed(&case, &dist, name, roles);
    assert!(stdout.contains("completed"), "{stdout}");
    let worst = assert_same(&mono.join("timeseries.csv"), &dist.join("timeseries.csv"));
    eprintln!("{name}: largest relative difference {worst:e}");
    // The same MII events, and the same rates.
    assert_eq!(
        std::fs::read_to_string(mono.join("events.csv")).unwrap(),
        std::fs::read_to_string(dist.join("events.csv")).unwrap()
    );
    let js = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap()
    };
    let (m, d) = (js(&mono), js(&dist));
    assert_eq!(m["mii_per_min"], d["mii_per_min"]);
    assert_eq!(m["model"]["steps"], d["model"]["steps"]);
    assert_eq!(
        m["model"]["max_link_force_n"],
        d["model"]["max_link_force_n"]
    );
    assert_eq!(d["distributed"]["complete"], serde_json::json!(true));
}

#[test]
fn a_pendulum_and_slung_load_in_four_processes_match_mii_run_held() {
    check_case("pendulum-slung", |out| pendulum_case(20.0, out), &ROLES);
}

#[test]
fn the_graham_block_and_cart_in_four_processes_match_mii_run_held() {
    check_case("graham-cart", |out| graham_cart_case(20.0, out), &ROLES);
}
