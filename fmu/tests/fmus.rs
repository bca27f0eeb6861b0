//! The FMUs with existing FMI masters: `fmpy validate` on every FMU (FMI 3.0
//! and 2.0), a coupled FMPy run (person + link + load + motion provider,
//! held scheme) equal to `mii run` with `coupling = "held"` to 1e-9 and
//! converging to the stage-coupled run at first order, and libcosim
//! (through libcosimpy) running the FMI 2.0 FMUs.
//!
//! Needs python3 with fmpy and libcosimpy (`.ci/run` installs them): in CI
//! (`CI=true`) a missing tool fails the test, elsewhere the test is skipped
//! with the reason printed. The library under test is the one cargo built
//! for this test run (`target/release/deps/libmii_fmu.so`).

use mii::case::Case;
use mii::cosim::master::case_units;
use mii::fmi::{FmiVersion, export, find_library, system_json};
use mii::models::coupled::{CoupledRun, Row};
use mii::run::coupled::coupled_config;
use mii::run::motion::{prepare_motion, time_grid};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fmi_master.py")
}

/// python3 with fmpy and libcosimpy, or `None` (skip) outside CI.
fn python() -> Option<&'static str> {
    let ok = Command::new("python3")
        .args(["-c", "import fmpy, libcosimpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some("python3");
    }
    let msg = "python3 with fmpy and libcosimpy not found (pip install fmpy libcosimpy; .ci/run \
               installs them)";
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}");
    }
    eprintln!("skipped: {msg}");
    None
}

/// Every unit of the case as FMI 3.0 and 2.0 FMUs, and system.json, in `dir`.
fn export_all(case_path: &Path, dir: &Path) {
    let lib = find_library(None).expect("the mii-fmu library of this test build");
    let case = Case::load(case_path).unwrap();
    for (_, kind) in case_units(&case) {
        for v in [FmiVersion::V3, FmiVersion::V2] {
            export(kind, case_path, dir, v, &lib).unwrap();
        }
    }
    std::fs::write(
        dir.join("system.json"),
        system_json(&case, case_path).unwrap(),
    )
    .unwrap();
}

fn run_py(py: &str, args: &[&str]) -> String {
    let out = Command::new(py).arg(script()).args(args).output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success(),
        "fmi_master.py {args:?} failed:\n{text}"
    );
    text
}

fn read_csv(p: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(p).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// The monolithic rows of a case at step `dt`, with the given coupling:
/// t, person reaction and channels, load reaction and channels, tension
/// (the layout of fmi_master.py's CSV).
fn monolithic(case_path: &Path, dt: f64, coupling: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(case_path).unwrap();
    let mut case = Case::from_str(&text, case_path).unwrap();
    case.run.dt = dt;
    case.run.coupling = match coupling {
        "held" => mii::models::coupled::CouplingScheme::HeldForce,
        _ => mii::models::coupled::CouplingScheme::StageForce,
    };
    let motion = prepare_motion(&case).unwrap();
    let (t0, _) = time_grid(&case, motion.source.as_ref()).unwrap();
    let cfg = coupled_config(&case, t0);
    let mut run = CoupledRun::new(&cfg, motion.source.as_ref()).unwrap();
    let mut rows: Vec<Row> = Vec::new();
    run.run(&mut rows).unwrap();
    rows.iter()
        .map(|r| {
            let mut v = vec![r.t];
            for o in [&r.person, &r.load].into_iter().flatten() {
                v.extend_from_slice(&o.reaction.to_array());
                v.extend_from_slice(o.channels.values());
            }
            if let Some(l) = &r.link {
                v.push(l.tension);
            }
            v
        })
        .collect()
}

/// Largest difference over the rows, per column relative to the column's
/// largest magnitude (columns from 1: time is compared separately).
fn max_rel(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len(), "row counts");
    assert_eq!(a[0].len(), b[0].len(), "column counts");
    let mut worst: f64 = 0.0;
    for c in 1..a[0].len() {
        let scale = b.iter().map(|r| r[c].abs()).fold(0.0, f64::max).max(1e-9);
        for (ra, rb) in a.iter().zip(b) {
            assert!((ra[0] - rb[0]).abs() < 1e-9, "times {} vs {}", ra[0], rb[0]);
            worst = worst.max((ra[c] - rb[c]).abs() / scale);
        }
    }
    worst
}

/// A case whose deck motion is a motion file (a record generated from the
/// built-in study, written beside the case).
fn motion_file_case(dir: &Path) -> PathBuf {
    let g = mii::seaway::generated_record(
        &mii::seaway::GenerateRequest {
            study: None,
            sea_state: 5,
            heading_deg: 135.0,
            speed_kn: 15.0,
            seed: 1,
        },
        40.0,
    )
    .unwrap();
    let motion = dir.join("motion.csv");
    shipmotion::motion::file::write_motion_file(
        &motion,
        &g.record,
        shipmotion::motion::file::AngleUnits::Rad,
    )
    .unwrap();
    let text = std::fs::read_to_string(root().join("examples/graham-cart.toml"))
        .unwrap()
        .replace("duration = 60.0", "duration = 10.0\ncoupling = \"held\"")
        .replace(
            "model = \"graham\"",
            "model = \"pendulum\"\njoint_damping = [50.0, 50.0]",
        );
    let text = {
        let start = text.find("[motion]").unwrap();
        let end = text.find("[station]").unwrap();
        format!(
            "{}[motion]\nfile = \"motion.csv\"\n\n{}",
            &text[..start],
            &text[end..]
        )
    };
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    case
}

fn held_example(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("examples/graham-slung-load.toml"))
        .unwrap()
        .replace("duration = 60.0", "duration = 20.0\ncoupling = \"held\"");
    let p = dir.join("graham-slung-load-held.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn every_fmu_passes_fmpy_validate() {
    let Some(py) = python() else { return };
    let tmp = tempfile::tempdir().unwrap();
    for (name, case) in [
        ("graham-slung", held_example(tmp.path())),
        ("pendulum-cart-file", motion_file_case(tmp.path())),
        (
            "pendulum-seaway",
            root().join("examples/pendulum-seaway.toml"),
        ),
        (
            "pendulum-slung-bar",
            root().join("fmu/tests/data/pendulum-slung-bar.toml"),
        ),
    ] {
        let dir = tmp.path().join(name);
        export_all(&case, &dir);
        let out = run_py(py, &["validate", dir.to_str().unwrap()]);
        assert!(!out.contains("problem"), "{name}:\n{out}");
    }
}

#[test]
fn fmpy_held_run_matches_mii_run_held() {
    let Some(py) = python() else { return };
    let tmp = tempfile::tempdir().unwrap();
    for (name, case) in [
        ("graham-slung", held_example(tmp.path())),
        ("pendulum-cart-file", motion_file_case(tmp.path())),
        (
            "pendulum-slung-bar",
            root().join("fmu/tests/data/pendulum-slung-bar.toml"),
        ),
    ] {
        let dir = tmp.path().join(name);
        export_all(&case, &dir);
        let c = Case::load(&case).unwrap();
        let mono = monolithic(&case, c.run.dt, "held");
        for fmi2 in [false, true] {
            let csv = dir.join(format!("fmpy-{fmi2}.csv"));
            let mut args = vec!["fmpy", dir.to_str().unwrap(), csv.to_str().unwrap()];
            if fmi2 {
                args.push("--fmi2");
            }
            run_py(py, &args);
            let e = max_rel(&read_csv(&csv), &mono);
            assert!(
                e <= 1e-9,
                "{name} (fmi2 {fmi2}): FMPy vs mii run held: {e:e}"
            );
        }
    }
}

#[test]
fn fmpy_held_run_converges_to_the_stage_run_at_first_order() {
    let Some(py) = python() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let case = root().join("fmu/tests/data/pendulum-slung-bar.toml");
    let dir = tmp.path().join("bar");
    export_all(&case, &dir);
    // Reference: the monolithic stage-coupled run (RK4, fourth order) at a
    // step far below the held runs'.
    let reference = monolithic(&case, 0.00125, "stage");
    let steps: [f64; 3] = [0.02, 0.01, 0.005];
    let mut errors = Vec::new();
    for h in steps {
        let csv = dir.join(format!("h{h}.csv"));
        run_py(
            py,
            &[
                "fmpy",
                dir.to_str().unwrap(),
                csv.to_str().unwrap(),
                "--step",
                &h.to_string(),
            ],
        );
        let rows = read_csv(&csv);
        // Compare at the common times t = k 0.02 s.
        let every = (0.02 / h).round() as usize;
        let stride = (h / 0.00125).round() as usize;
        let a: Vec<Vec<f64>> = rows.iter().step_by(every).cloned().collect();
        let b: Vec<Vec<f64>> = reference.iter().step_by(every * stride).cloned().collect();
        errors.push(max_rel(&a, &b));
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.7..2.4).contains(&ratio),
            "error ratio {ratio} when halving the step (errors {errors:?}): not first order"
        );
    }
    println!("held vs stage, h = {steps:?}: errors {errors:?}");
}

#[test]
fn libcosim_runs_the_fmi2_fmus() {
    let Some(py) = python() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let case = root().join("fmu/tests/data/pendulum-slung-bar.toml");
    let dir = tmp.path().join("bar");
    export_all(&case, &dir);
    // The converged stage-coupled run at t = 0.01 k, k >= 1.
    let reference: Vec<Vec<f64>> = monolithic(&case, 0.00125, "stage")
        .into_iter()
        .step_by(8)
        .skip(1)
        .collect();
    let mut errors = Vec::new();
    for (h, every) in [(0.005, 2), (0.0025, 4)] {
        let csv = dir.join(format!("libcosim-{h}.csv"));
        run_py(
            py,
            &[
                "libcosim",
                dir.to_str().unwrap(),
                csv.to_str().unwrap(),
                "--step",
                &format!("{h}"),
            ],
        );
        let rows = read_csv(&csv);
        // libcosim records after each step (no row at the start time).
        assert_eq!(rows.len(), reference.len() * every);
        assert!(rows.iter().flatten().all(|v| v.is_finite()));
        let at: Vec<Vec<f64>> = rows.into_iter().skip(every - 1).step_by(every).collect();
        errors.push(max_rel(&at, &reference));
    }
    // libcosim's fixed-step master is Jacobi: every unit reads the values of
    // the previous communication point, so the attachment points reach the
    // link, and the link force the models, one step later than in the held
    // scheme. Still first order: the error halves with the step.
    let ratio = errors[0] / errors[1];
    println!("libcosim against the stage run, h = 0.005, 0.0025: {errors:?}");
    assert!(
        (1.6..2.6).contains(&ratio),
        "libcosim errors {errors:?}: not first order"
    );
}
