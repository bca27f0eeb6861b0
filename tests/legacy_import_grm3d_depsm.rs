//! Importers of the legacy `grm3d.inp` (the report's Figure C.1, typed in
//! as printed, scan damage included: `tests/data/grm3d.inp`) and
//! `depsm.inp` (the importer's inferred layout: `tests/data/depsm.inp`)
//! into case files that resolve.

use mii::case::{Case, GenerateSpec, MotionSpec};
use mii::import::{case_from_depsm, case_from_grm3d};
use mii::spec::person::PersonModel;
use shipmotion::kinematics::AngleSequence;
use std::path::{Path, PathBuf};

const GRM3D: &str = include_str!("data/grm3d.inp");
const PSM3D: &str = include_str!("data/psm3d.inp");
const DEPSM: &str = include_str!("data/depsm.inp");

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

/// Write `files` (name, text) into a new folder.
fn folder(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    dir
}

/// Resolve case text as if saved in a folder other than the legacy file's.
fn resolve(text: &str) -> Case {
    let elsewhere = tempfile::tempdir().unwrap();
    Case::from_str(text, &elsewhere.path().join("case.toml"))
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn motion_path(c: &Case) -> (PathBuf, AngleSequence) {
    match &c.motion {
        MotionSpec::File { path, sequence, .. } => (path.clone(), *sequence),
        other => panic!("a motion file, not {other:?}"),
    }
}

#[test]
fn the_printed_grm3d_sample_imports_to_a_graham_case() {
    let dir = folder(&[("grm3d.inp", GRM3D)]);
    let inp = dir.path().join("grm3d.inp");
    let text = case_from_grm3d(&inp, None).unwrap();
    let c = resolve(&text);
    let p = c.person.as_ref().expect("a person");
    let PersonModel::Graham(b) = &p.model else {
        panic!("a Graham block")
    };
    assert!(close(b.mass, 78.0), "`7 8 .` is 78 kg: {}", b.mass);
    for (i, j, v) in [
        (0, 0, 47.2),
        (1, 1, 47.2),
        (2, 2, 1.0),
        (0, 1, 0.0),
        (0, 2, 0.0),
        (1, 2, 0.0),
    ] {
        assert!(
            close(b.inertia[(i, j)], v) && close(b.inertia[(j, i)], v),
            "I[{i}][{j}]"
        );
    }
    assert!(close(b.cg.x(), 0.0) && close(b.cg.y(), 0.0) && close(b.cg.z(), 0.87));
    assert!(close(b.gravity, 9.81));
    assert!(close(c.station.beta.to_degrees(), 90.0));
    assert!(
        close(c.station.position.norm(), 0.0),
        "no rAGsh: the origin"
    );
    assert!(text.contains("no deck position"), "{text}");
    assert!(
        text.contains("controllerGains(2,2) = [750.0, 50.0, 750.0, 50.0]"),
        "{text}"
    );
    assert!(close(c.run.dt, 0.2));
    assert!(close(c.run.start.unwrap(), 0.2));
    assert!(close(c.run.duration, 1258.2));
    let (path, sequence) = motion_path(&c);
    assert_eq!(
        path,
        std::path::absolute(dir.path().join("Hotel-Port.txt")).unwrap()
    );
    assert_eq!(sequence, AngleSequence::Xyz);

    let c = resolve(&case_from_grm3d(&inp, Some(30.0)).unwrap());
    assert!(close(c.run.duration, 30.0) && close(c.run.dt, 0.2));
    let e = case_from_grm3d(&inp, Some(0.1)).unwrap_err().to_string();
    assert!(e.contains("shorter than the step"), "{e}");
    let e = case_from_grm3d(&inp, Some(-1.0)).unwrap_err().to_string();
    assert!(e.contains("--duration"), "{e}");
}

fn grm3d_error(text: &str) -> String {
    let dir = folder(&[("bad.inp", text)]);
    let e = case_from_grm3d(&dir.path().join("bad.inp"), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.inp"), "names the file: {e}");
    e
}

#[test]
fn malformed_grm3d_files_give_errors_naming_the_line() {
    let e = grm3d_error(&GRM3D.replace("*** Integration parameters ***\n", ""));
    assert!(
        e.contains("line 21") && e.contains("integration"),
        "missing section: {e}"
    );
    let e = grm3d_error(&GRM3D.replace("0.2 1258.4 0.2 start", "0.2 1258.4 start"));
    assert!(
        e.contains("line 22") && e.contains("expected 3 numbers") && e.contains("found 2"),
        "too few values: {e}"
    );
    let e = grm3d_error(&GRM3D.replace("    47.2 0. 0\n", "    47.2 zero 0\n"));
    assert!(
        e.contains("line 5") && e.contains("inertia row 1"),
        "non-numeric: {e}"
    );
    let e = grm3d_error(&GRM3D.replace("        9.81\n", "        9.81x\n"));
    assert!(
        e.contains("line 16") && e.contains("gravity"),
        "non-numeric: {e}"
    );
    let e = grm3d_error(&GRM3D[..GRM3D.find("*** Output").unwrap()]);
    assert!(
        e.contains("ends before") && e.contains("output"),
        "truncated: {e}"
    );
    let e = case_from_grm3d(Path::new("nowhere/grm3d.inp"), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("nowhere/grm3d.inp"), "{e}");
}

/// `depsm.inp` with its motion source switch set to `source`.
fn depsm_with(source: &str) -> String {
    DEPSM.replacen("1 motion source", &format!("{source} motion source"), 1)
}

#[test]
fn depsm_round_trips_to_a_case_for_each_motion_kind() {
    // Sea motion (the fixture) with the Graham block of grm3d.inp.
    let dir = folder(&[("depsm.inp", DEPSM), ("grm3d.inp", GRM3D)]);
    let inp = dir.path().join("depsm.inp");
    let c = resolve(&case_from_depsm(&inp).unwrap());
    assert!(close(c.run.duration, 600.0) && close(c.run.dt, 0.05));
    assert_eq!(c.run.start, None, "DEPSM's grid, not grm3d.inp's start");
    assert_eq!(
        c.motion,
        MotionSpec::Generate(GenerateSpec {
            study: None,
            sea_state: 4,
            heading_deg: 135.0,
            speed_kn: 15.0,
            seed: 1,
        })
    );
    let PersonModel::Graham(b) = &c.person.as_ref().unwrap().model else {
        panic!("GRM3D selected")
    };
    assert!(close(b.mass, 78.0) && close(b.cg.z(), 0.87));
    assert!(close(c.station.beta.to_degrees(), 90.0));

    // No motion.
    std::fs::write(&inp, depsm_with("0")).unwrap();
    assert_eq!(
        resolve(&case_from_depsm(&inp).unwrap()).motion,
        MotionSpec::Still
    );

    // A motion file, resolved beside depsm.inp, with PSM3D's angle sequence.
    let psm = PSM3D.replace("1 Euler angle", "2 Euler angle");
    std::fs::write(dir.path().join("psm3d.inp"), psm).unwrap();
    std::fs::write(
        &inp,
        depsm_with("2").replace("1 stability", "PSM3D stability"),
    )
    .unwrap();
    let text = case_from_depsm(&inp).unwrap();
    let c = resolve(&text);
    let (path, sequence) = motion_path(&c);
    assert_eq!(
        path,
        std::path::absolute(dir.path().join("Hotel-Port.txt")).unwrap()
    );
    assert_eq!(sequence, AngleSequence::Zyx);
    let PersonModel::Pendulum(p) = &c.person.as_ref().unwrap().model else {
        panic!("PSM3D selected")
    };
    assert!(close(p.mass, 78.0));
    assert!(close(c.station.position.x(), -50.0) && close(c.station.position.z(), 6.44));
    assert!(close(c.run.dt, 0.05), "DEPSM's step");
    assert!(text.contains("internal step 0.12 s is not used"), "{text}");

    // Sea motion without a speed: the default, said in the case.
    std::fs::write(&inp, DEPSM.replace("4 135. 15. sea", "6 180. sea")).unwrap();
    let text = case_from_depsm(&inp).unwrap();
    let MotionSpec::Generate(g) = resolve(&text).motion else {
        panic!("sea motion")
    };
    assert!(g.sea_state == 6 && close(g.heading_deg, 180.0) && close(g.speed_kn, 15.0));
    assert!(text.contains("no ship speed"), "{text}");
}

#[test]
fn depsm_refuses_what_it_cannot_import() {
    let dir = folder(&[("depsm.inp", DEPSM)]);
    let inp = dir.path().join("depsm.inp");
    let e = case_from_depsm(&inp).unwrap_err().to_string();
    assert!(e.contains("grm3d.inp"), "the missing person file: {e}");
    for (code, file) in [
        ("1", "crt3d.inp"),
        ("2", "pnd3d.inp"),
        ("PND3D", "pnd3d.inp"),
    ] {
        std::fs::write(
            &inp,
            DEPSM.replace("0 load model", &format!("{code} load model")),
        )
        .unwrap();
        let e = case_from_depsm(&inp).unwrap_err().to_string();
        assert!(
            e.contains("depsm.inp")
                && e.contains("line 11")
                && e.contains(file)
                && e.contains("intfc.inp")
                && e.contains("does not publish"),
            "{e}"
        );
    }
    std::fs::write(&inp, DEPSM.replace("*** Model selection ***\n", "")).unwrap();
    let e = case_from_depsm(&inp).unwrap_err().to_string();
    assert!(e.contains("line 9"), "{e}");
}

#[test]
fn an_imported_still_deck_case_runs() {
    let dir = folder(&[("depsm.inp", &depsm_with("none")), ("grm3d.inp", GRM3D)]);
    let text = case_from_depsm(&dir.path().join("depsm.inp")).unwrap();
    let text = text.replace("duration = 600.0", "duration = 5.0");
    let case = resolve(&text);
    let out = dir.path().join("out");
    mii::run::run_case(&case, Some(&out), false, &mii::run::Silent).unwrap();
    let rows = std::fs::read_to_string(out.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 101, "header and t = 0, 0.05, ..., 5 s");
}
