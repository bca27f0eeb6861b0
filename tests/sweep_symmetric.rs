//! `symmetric = true` mirrors only what is symmetric: for the built-in
//! frigate (port-starboard symmetric RAOs), station (x, y, z) in waves at
//! heading `360 - mu` is its mirror twin (x, -y, z) at `mu`. A full 0-360 deg
//! run checks that premise case by case, and the symmetric run's polars take
//! their mirrored half from the twin, never from the station itself.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

const STUDY: &str = r#"
title = "symmetry"
headings_deg = HEADINGS
method = "spectral"
[ship]
rao = "builtin:frigate"
lpp = 124.5
speeds_kn = [0.0, 15.0]
symmetric = SYMMETRIC
[seaway]
area = "north-atlantic"
sea_states = [3, 4, 5, 6, 7]
[[stations]]
name = "wing-port"
position = [20.0, 6.5, 14.0]
[[stations]]
name = "wing-stbd"
position = [20.0, -6.5, 14.0]
[[stations]]
name = "centre"
position = [-30.0, 0.0, 6.0]
[[stations]]
name = "lonely"
position = [-50.0, 4.0, 6.0]
[output]
plots = true
"#;

fn run(dir: &Path, name: &str, headings: &str, symmetric: bool) -> std::path::PathBuf {
    let study = dir.join(format!("{name}.toml"));
    std::fs::write(
        &study,
        STUDY
            .replace("HEADINGS", headings)
            .replace("SYMMETRIC", if symmetric { "true" } else { "false" }),
    )
    .unwrap();
    let out = dir.join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_mii-sweep"))
        .arg(&study)
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// operability.csv as (station, speed, heading) -> limiting_hs_m text.
fn limiting(out: &Path) -> BTreeMap<(String, String, String), String> {
    let text = std::fs::read_to_string(out.join("operability.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (st, sp, hd, lh) = (
        col("station"),
        col("speed_kn"),
        col("heading_deg"),
        col("limiting_hs_m"),
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                (f[st].to_string(), f[sp].to_string(), f[hd].to_string()),
                f[lh].to_string(),
            )
        })
        .collect()
}

#[test]
fn mirrored_headings_come_from_the_twin_station_not_from_itself() {
    let dir = tempfile::tempdir().unwrap();
    let full = limiting(&run(
        dir.path(),
        "full",
        "{ from = 0.0, to = 330.0, step = 30.0 }",
        false,
    ));
    let half_out = run(
        dir.path(),
        "half",
        "{ from = 0.0, to = 180.0, step = 30.0 }",
        true,
    );
    let half = limiting(&half_out);
    fn twin(s: &str) -> &str {
        match s {
            "wing-port" => "wing-stbd",
            "wing-stbd" => "wing-port",
            other => other,
        }
    }
    let mut compared = 0;
    let mut asymmetric = 0;
    for speed in ["0.0", "15.0"] {
        for h in (30..180).step_by(30) {
            let m = format!("{}.0", 360 - h);
            let hs = format!("{h}.0");
            for s in ["wing-port", "wing-stbd", "centre"] {
                // The symmetric run's polar shows at 360 - h the twin at h:
                // it must be what the full run computes at 360 - h.
                let drawn = &half[&(twin(s).to_string(), speed.to_string(), hs.clone())];
                let truth = &full[&(s.to_string(), speed.to_string(), m.clone())];
                let a: f64 = drawn.parse().unwrap_or(f64::NAN);
                let b: f64 = truth.parse().unwrap_or(f64::NAN);
                assert!(
                    (a - b).abs() <= 1e-6 * (1.0 + b.abs()) || (drawn == truth),
                    "{s} at {m} deg, {speed} kn: full run {truth}, mirrored from {} at {h}: {drawn}",
                    twin(s)
                );
                compared += 1;
                // The old mirroring copied the station's own value at h.
                let own = &full[&(s.to_string(), speed.to_string(), hs.clone())];
                if s != "centre" && own != truth {
                    asymmetric += 1;
                }
            }
        }
    }
    assert_eq!(compared, 2 * 5 * 3);
    assert!(
        asymmetric > 0,
        "an off-centreline station must differ between h and 360 - h somewhere"
    );
    // A station off the centreline with no twin is not mirrored onto itself.
    let html = std::fs::read_to_string(half_out.join("report.html")).unwrap();
    assert!(
        html.contains("lonely: limiting Hs, all criteria (headings 180-360 not drawn"),
        "the report says the lonely station's mirrored half is not drawn"
    );
}
