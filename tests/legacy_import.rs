//! `mii import-psm3d`: the seed's sample psm3d.inp becomes a case that runs.

use mii::case::Case;
use mii::spec::person::PersonModel;
use std::process::Command;

#[test]
fn seed_sample_imports_into_a_case_that_runs() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("psm3d.toml");
    let inp = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/psm3d.inp");
    let st = Command::new(env!("CARGO_BIN_EXE_mii"))
        .args(["import-psm3d", inp, "--duration", "30", "--out"])
        .arg(&case)
        .status()
        .unwrap();
    assert!(st.success());
    let c = Case::load(&case).unwrap();
    assert!((c.run.dt - 0.12).abs() < 1e-12, "the file's step");
    assert!(
        (c.station.position.x() + 50.0).abs() < 1e-12
            && (c.station.position.z() - 6.44).abs() < 1e-12
    );
    let p = c.person.as_ref().unwrap();
    let PersonModel::Pendulum(pendulum) = &p.model else {
        panic!("a pendulum")
    };
    assert!((pendulum.mass - 78.0).abs() < 1e-12 && (pendulum.cg.z() - 0.9).abs() < 1e-12);
    let g = pendulum.controller.as_ref().unwrap();
    assert!((g.ak[0] - 2472.22).abs() < 1e-9 && (g.ac[1] - 1972.22).abs() < 1e-9);
    let out = dir.path().join("out");
    let st = Command::new(env!("CARGO_BIN_EXE_mii"))
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&case)
        .status()
        .unwrap();
    assert!(st.success());
    let rows = std::fs::read_to_string(out.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 251, "header and t = 0, 0.12, ..., 30 s");
}

#[test]
fn a_missing_legacy_file_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_mii"))
        .args(["import-psm3d", "nowhere/psm3d.inp", "--out"])
        .arg(dir.path().join("c.toml"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nowhere/psm3d.inp") && !err.contains("panicked"),
        "{err}"
    );
    assert!(!dir.path().join("c.toml").exists());
}
