//! The co-simulation units (`mii::cosim`) driven by the Rust held master
//! reproduce `mii run` of the same case with `coupling = "held"` (the
//! monolithic driver's co-simulation scheme) to 1e-9, and the unit API
//! refuses misuse with clear messages.

use mii::case::Case;
use mii::cosim::{HeldMaster, Role, Unit, UnitKind};
use mii::models::coupled::{CoupledRun, Row};
use mii::run::coupled::coupled_config;
use mii::run::motion::{prepare_motion, time_grid};
use std::path::{Path, PathBuf};

fn example(name: &str) -> (String, PathBuf) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    (std::fs::read_to_string(&path).unwrap(), path)
}

/// The example with its run shortened and the coupling set.
fn with_run(text: &str, duration: f64, dt: f64, coupling: &str) -> String {
    let mut out = String::new();
    let mut in_run = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_run = line.trim() == "[run]";
            out.push_str(line);
            out.push('\n');
            if in_run {
                out.push_str(&format!(
                    "duration = {duration}\ndt = {dt}\ncoupling = \"{coupling}\"\n"
                ));
            }
            continue;
        }
        let key = line.split('=').next().unwrap_or("").trim();
        if in_run && matches!(key, "duration" | "dt" | "coupling") {
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The monolithic rows of a case.
fn monolithic(text: &str, path: &Path) -> Vec<Row> {
    let case = Case::from_str(text, path).unwrap();
    let motion = prepare_motion(&case).unwrap();
    let (t0, _) = time_grid(&case, motion.source.as_ref()).unwrap();
    let cfg = coupled_config(&case, t0);
    let mut run = CoupledRun::new(&cfg, motion.source.as_ref()).unwrap();
    let mut rows: Vec<Row> = Vec::new();
    run.run(&mut rows).unwrap();
    rows
}

/// The same quantities from the units, one row per communication point:
/// person reaction and channels, load reaction and channels, link tension.
fn units_rows(text: &str, path: &Path) -> (Vec<f64>, Vec<Vec<f64>>) {
    let case = Case::from_str(text, path).unwrap();
    let motion = prepare_motion(&case).unwrap();
    let (t0, n) = time_grid(&case, motion.source.as_ref()).unwrap();
    let mut m = HeldMaster::new(text, path).unwrap();
    m.initialize(t0).unwrap();
    let names = |role: Role, m: &HeldMaster| -> Vec<String> {
        m.unit(role).map_or(vec![], |u| {
            let mut v: Vec<String> = ["fx", "fy", "fz", "mx", "my", "mz"]
                .iter()
                .map(|s| format!("reaction.{s}"))
                .collect();
            v.extend(u.kind().channels().iter().map(|s| s.to_string()));
            v
        })
    };
    let cols: Vec<(Role, String)> = [Role::Person, Role::Load]
        .into_iter()
        .flat_map(|r| names(r, &m).into_iter().map(move |n| (r, n)))
        .chain(
            m.unit(Role::Link)
                .map(|_| (Role::Link, "tension".to_string())),
        )
        .collect();
    let mut ts = Vec::new();
    let mut rows = Vec::new();
    let row = |m: &mut HeldMaster| -> Vec<f64> {
        cols.iter().map(|(r, n)| m.get(*r, n).unwrap()).collect()
    };
    ts.push(m.time());
    rows.push(row(&mut m));
    for _ in 0..n {
        m.step(case.run.dt).unwrap();
        ts.push(m.time());
        rows.push(row(&mut m));
    }
    (ts, rows)
}

fn flat(r: &Row) -> Vec<f64> {
    let mut v = Vec::new();
    for o in [&r.person, &r.load].into_iter().flatten() {
        v.extend_from_slice(&o.reaction.to_array());
        v.extend_from_slice(o.channels.values());
    }
    if let Some(l) = &r.link {
        v.push(l.tension);
    }
    v
}

/// Largest difference per column relative to the column's largest magnitude.
fn max_rel(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let ncol = a[0].len();
    let mut worst: f64 = 0.0;
    for c in 0..ncol {
        let scale = b.iter().map(|r| r[c].abs()).fold(0.0, f64::max).max(1e-12);
        for (ra, rb) in a.iter().zip(b) {
            worst = worst.max((ra[c] - rb[c]).abs() / scale);
        }
    }
    worst
}

fn check_case(name: &str, edit: impl Fn(String) -> String) {
    let (text, path) = example(name);
    let held = edit(with_run(&text, 20.0, 0.01, "held"));
    let mono: Vec<Vec<f64>> = monolithic(&held, &path).iter().map(flat).collect();
    let (ts, units) = units_rows(&held, &path);
    assert_eq!(ts.len(), mono.len());
    assert_eq!(units[0].len(), mono[0].len());
    let e = max_rel(&units, &mono);
    assert!(e <= 1e-9, "{name}: units vs mii run held: {e:e}");
    // And the scheme matters: the stage-coupled run differs (a check that
    // the comparison is not vacuous).
    let stage = edit(with_run(&text, 20.0, 0.01, "stage"));
    let st: Vec<Vec<f64>> = monolithic(&stage, &path).iter().map(flat).collect();
    assert!(max_rel(&units, &st) > 1e-9, "{name}: held equals stage?");
}

#[test]
fn graham_slung_load_units_match_mii_run_held() {
    check_case("graham-slung-load.toml", |t| t);
}

#[test]
fn pendulum_cart_units_match_mii_run_held() {
    check_case("graham-cart.toml", |t| {
        t.replace(
            "model = \"graham\"",
            "model = \"pendulum\"\njoint_damping = [50.0, 50.0]",
        )
    });
}

#[test]
fn pendulum_on_generated_seaway_units_match_mii_run_held() {
    let (text, path) = example("pendulum-seaway.toml");
    let held = with_run(&text, 30.0, 0.05, "held");
    let mono: Vec<Vec<f64>> = monolithic(&held, &path).iter().map(flat).collect();
    let (_, units) = units_rows(&held, &path);
    let e = max_rel(&units, &mono);
    assert!(e <= 1e-9, "pendulum seaway: {e:e}");
}

#[test]
fn a_parameter_set_on_a_unit_acts_as_the_case_field() {
    let (text, path) = example("graham-slung-load.toml");
    let held = with_run(&text, 5.0, 0.01, "held");
    let heavier = held.replace("mass = 20.0", "mass = 25.0");
    let mono: Vec<Vec<f64>> = monolithic(&heavier, &path).iter().map(flat).collect();
    let case = Case::from_str(&held, &path).unwrap();
    let mut m = HeldMaster::new(&held, &path).unwrap();
    let load = m.unit_mut(Role::Load).unwrap();
    let vr = load.vr("load.mass").unwrap();
    approx::assert_relative_eq!(load.get_real(vr).unwrap(), 20.0);
    load.set_real(vr, 25.0).unwrap();
    m.initialize(0.0).unwrap();
    let mut last = 0.0;
    for _ in 0..case.run.steps() {
        m.step(0.01).unwrap();
        last = m.get(Role::Load, "reaction.fz").unwrap();
    }
    // person reaction (6 columns, a Graham block has no channels), then the load.
    let want = mono.last().unwrap()[8];
    assert!((last - want).abs() <= 1e-9 * want.abs(), "{last} vs {want}");
}

#[test]
fn misuse_is_refused_with_a_message() {
    let (text, path) = example("graham-slung-load.toml");
    let mut u = Unit::new(UnitKind::Slung, &text, &path).unwrap();
    let e = u.set_real(10_000, 1.0).unwrap_err().to_string();
    assert!(e.contains("unknown value reference"), "{e}");
    let fz = u.vr("reaction.fz").unwrap();
    let e = u.set_real(fz, 1.0).unwrap_err().to_string();
    assert!(e.contains("only inputs and parameters"), "{e}");
    let mass = u.vr("load.mass").unwrap();
    assert!(u.set_real(mass, f64::NAN).is_err());
    // Deck-motion inputs not set for the step: refused, naming the stamps.
    u.initialize(0.0).unwrap();
    let e = u.do_step(0.0, 0.01).unwrap_err().to_string();
    assert!(e.contains("ship_mid.t"), "{e}");
    let e = u.set_real(mass, 30.0).unwrap_err().to_string();
    assert!(e.contains("before initialization"), "{e}");
    // A case without the unit's model.
    let e = Unit::new(UnitKind::Pendulum, &text, &path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a pendulum"), "{e}");
    // A bad parameter value is the case reader's error, naming the field.
    let mut u = Unit::new(UnitKind::Slung, &text, &path).unwrap();
    u.set_real(u.vr("load.mass").unwrap(), -1.0).unwrap();
    let e = u.initialize(0.0).unwrap_err().to_string();
    assert!(e.contains("load.mass"), "{e}");
    // The provider refuses a step other than its `step` parameter.
    let mut p = Unit::new(UnitKind::Motion, &text, &path).unwrap();
    p.initialize(0.0).unwrap();
    let e = p.do_step(0.0, 0.02).unwrap_err().to_string();
    assert!(e.contains("`step`"), "{e}");
}
