//! Case files (`mii run`) written from the source report's legacy inputs:
//!
//! * [`case_from_psm3d`] (`mii import-psm3d`): `psm3d.inp` holds the
//!   pendulum, the station, the angle sequence and the step, but no motion
//!   or duration: those come from the command line (a motion file), or
//!   default to a generated seaway matching the report's validation
//!   description (the built-in frigate in sea state 4, oblique bow seas,
//!   moderate speed).
//! * [`case_from_grm3d`] (`mii import-grm3d`): `grm3d.inp` holds the Graham
//!   block, beta, a motion file and the time grid.
//! * [`case_from_depsm`] (`mii import-depsm`): `depsm.inp` holds the time
//!   grid, the motion source and the models; the person comes from the
//!   `grm3d.inp` or `psm3d.inp` beside it.
//!
//! Motion files named by a legacy file are written with absolute paths, so
//! the case resolves wherever it is saved. What an import could not carry
//! over is listed in the case file's leading comments.

use super::depsm::{DEFAULT_SPEED_KN, DepsmMotion, DepsmStability, read_depsm};
use super::grm3d::{LegacyGrm3d, read_grm3d};
use super::psm3d::read_psm3d;
use crate::error::{Error, Result};
use crate::models::graham::GrahamBlock;
use crate::models::pendulum::{JointModel, PendulumConfig};
use nalgebra::Matrix3;
use shipmotion::kinematics::AngleSequence;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

fn arr(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| Value::Float(*x)).collect())
}

fn matrix(m: &Matrix3<f64>) -> Value {
    Value::Array(
        (0..3)
            .map(|i| arr(&[m[(i, 0)], m[(i, 1)], m[(i, 2)]]))
            .collect(),
    )
}

fn sequence_name(s: AngleSequence) -> String {
    match s {
        AngleSequence::Xyz => "xyz".into(),
        AngleSequence::Zyx => "zyx".into(),
    }
}

/// A path made absolute against the current folder.
fn absolute(path: &Path) -> Result<PathBuf> {
    std::path::absolute(path).map_err(|e| Error::io(path, e))
}

/// A motion file named in the legacy file `inp`, resolved against its
/// folder and made absolute.
fn beside(inp: &Path, name: &str) -> Result<PathBuf> {
    absolute(&inp.parent().unwrap_or(Path::new("")).join(name))
}

/// `[motion] file = ...` (with `angles` when known).
fn motion_file(path: &Path, sequence: Option<AngleSequence>) -> Result<Table> {
    let text = path
        .to_str()
        .ok_or_else(|| Error::config(path, "the motion file's path is not valid UTF-8"))?;
    let mut mo = Table::new();
    mo.insert("file".into(), Value::String(text.into()));
    if let Some(s) = sequence {
        mo.insert("angles".into(), Value::String(sequence_name(s)));
    }
    Ok(mo)
}

/// `[motion] generate = { ... }` over the built-in study.
fn motion_generate(sea_state: u32, heading_deg: f64, speed_kn: f64) -> Table {
    let mut g = Table::new();
    g.insert("study".into(), Value::String("builtin:default".into()));
    g.insert("sea_state".into(), Value::Integer(i64::from(sea_state)));
    g.insert("heading_deg".into(), Value::Float(heading_deg));
    g.insert("speed_kn".into(), Value::Float(speed_kn));
    g.insert("seed".into(), Value::Integer(1));
    let mut mo = Table::new();
    mo.insert("generate".into(), Value::Table(g));
    mo
}

/// `[run]`.
fn run_table(start: Option<f64>, duration: f64, dt: f64, stem: &str) -> Table {
    let mut run = Table::new();
    if let Some(s) = start {
        run.insert("start".into(), Value::Float(s));
    }
    run.insert("duration".into(), Value::Float(duration));
    run.insert("dt".into(), Value::Float(dt));
    run.insert("output".into(), Value::String(format!("out/{stem}")));
    run
}

/// `[station]`.
fn station_table(position: [f64; 3], beta: f64) -> Table {
    let mut st = Table::new();
    st.insert("position".into(), arr(&position));
    st.insert("beta_deg".into(), Value::Float(beta.to_degrees()));
    st
}

/// `[stability]` of a Graham block.
fn graham_table(b: &GrahamBlock) -> Table {
    let mut s = Table::new();
    s.insert("model".into(), Value::String("graham".into()));
    s.insert("mass".into(), Value::Float(b.mass));
    s.insert("inertia".into(), matrix(&b.inertia));
    s.insert("cg".into(), arr(&b.cg.to_array()));
    s.insert("gravity".into(), Value::Float(b.gravity));
    s
}

/// `[stability]` of a pendulum.
fn pendulum_table(p: &PendulumConfig) -> Table {
    let mut s = Table::new();
    s.insert("model".into(), Value::String("pendulum".into()));
    s.insert("mass".into(), Value::Float(p.mass));
    s.insert("inertia".into(), matrix(&p.inertia));
    s.insert("cg".into(), arr(&p.cg.to_array()));
    s.insert("gravity".into(), Value::Float(p.gravity));
    s.insert(
        "joint".into(),
        Value::String(match p.joint {
            JointModel::Ideal => "ideal".into(),
            JointModel::Seed => "seed".into(),
        }),
    );
    s.insert("joint_stiffness".into(), arr(&p.stiffness));
    s.insert("joint_damping".into(), arr(&p.damping));
    if let Some(c) = &p.controller {
        let mut g = Table::new();
        g.insert("ak".into(), arr(&c.ak));
        g.insert("ac".into(), arr(&c.ac));
        s.insert("controller_gains".into(), Value::Table(g));
    }
    let lim: Vec<Value> = p
        .limits
        .iter()
        .map(|l| arr(&[l[0].to_degrees(), l[1].to_degrees()]))
        .collect();
    s.insert("joint_limits_deg".into(), Value::Array(lim));
    let tl: Vec<f64> = p
        .torque_limits
        .iter()
        .map(|t| t[0].abs().min(t[1].abs()))
        .collect();
    s.insert("torque_limits".into(), arr(&tl));
    s.insert("initial_deg".into(), arr(&p.initial.map(f64::to_degrees)));
    s.insert(
        "initial_rate_deg".into(),
        arr(&p.initial_rate.map(f64::to_degrees)),
    );
    s.insert(
        "locked".into(),
        Value::Array(p.locked.iter().map(|b| Value::Boolean(*b)).collect()),
    );
    s
}

/// The case text: `notes` as leading comments, then the tables.
fn write_case(
    inp: &Path,
    notes: &[String],
    run: Table,
    motion: Table,
    station: Table,
    stability: Table,
) -> Result<String> {
    let mut doc = Table::new();
    doc.insert("run".into(), Value::Table(run));
    doc.insert("motion".into(), Value::Table(motion));
    doc.insert("station".into(), Value::Table(station));
    doc.insert("stability".into(), Value::Table(stability));
    let body = toml::to_string(&doc)
        .map_err(|e| Error::config(inp, format!("cannot write the case: {e}")))?;
    let mut out = String::new();
    for n in notes {
        for (i, l) in n.lines().enumerate() {
            out.push_str(if i == 0 { "# " } else { "#   " });
            out.push_str(l);
            out.push('\n');
        }
    }
    out.push('\n');
    out.push_str(&body);
    Ok(out)
}

fn stem(inp: &Path, default: &str) -> String {
    inp.file_stem()
        .map_or(default.into(), |s| s.to_string_lossy().into_owned())
}

/// `b - a` rounded to 1e-9 (the files' times are decimal; this keeps
/// `1258.4 - 0.2` from printing as `1258.2000000000000455`).
fn span(a: f64, b: f64) -> f64 {
    ((b - a) * 1e9).round() / 1e9
}

/// The case text for a legacy `psm3d.inp`, a motion file (`None`:
/// generated seaway) and a duration (s).
pub fn case_from_psm3d(inp: &Path, motion: Option<&Path>, duration: f64) -> Result<String> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(Error::config(
            "--duration",
            format!("{duration}: expected a positive duration in s"),
        ));
    }
    let l = read_psm3d(inp)?;
    let p = &l.pendulum;
    let mo = match motion {
        Some(m) => motion_file(&absolute(m)?, Some(l.sequence))?,
        None => motion_generate(4, 135.0, 15.0),
    };
    write_case(
        inp,
        &[
            format!(
                "Imported by `mii import-psm3d` from {} (PSM3D input: {}).",
                inp.display(),
                l.title.trim()
            ),
            "The legacy file has no motion or duration; they were set on the command line\n\
             or default to the built-in frigate in sea state 4, 135 deg, 15 kn."
                .into(),
        ],
        run_table(None, duration, l.dt, &stem(inp, "psm3d")),
        mo,
        station_table(p.station.position.to_array(), p.station.beta),
        pendulum_table(p),
    )
}

/// The note on a motion file named by a legacy file (`detail` after the
/// format).
fn motion_note(name: &str, detail: &str) -> String {
    format!(
        "The motion file {name} is read in the case's motion-file format\n\
         (docs/formats.md, \"Motion file\"){detail};\n\
         set motion.units or motion.columns if it differs."
    )
}

/// Notes on what a `grm3d.inp` import leaves out.
fn grm3d_notes(g: &LegacyGrm3d, file: &Path) -> Vec<String> {
    let mut notes = Vec::new();
    let used: Vec<String> = g
        .unused
        .iter()
        .filter(|(_, v)| v.iter().any(|x| *x != 0.0))
        .map(|(what, v)| format!("{what} = {v:?}"))
        .collect();
    let mut joint = format!(
        "The Graham block has no joint: the joint records of {} were read and not used.",
        file.display()
    );
    for u in &used {
        joint.push_str("\nnon-zero: ");
        joint.push_str(u);
    }
    notes.push(joint);
    if g.position.is_none() {
        notes.push(format!(
            "{} gives no deck position (rAGsh): the station is at the ship's origin G;\n\
             set [station] position (A from G, ship axes, m).",
            file.display()
        ));
    }
    notes
}

/// The case text for a legacy `grm3d.inp`: the Graham block at its
/// station, the motion file it names (resolved against its folder) and its
/// time grid; `duration` (s) replaces the file's `end - start` when given.
pub fn case_from_grm3d(inp: &Path, duration: Option<f64>) -> Result<String> {
    if let Some(d) = duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(Error::config(
            "--duration",
            format!("{d}: expected a positive duration in s"),
        ));
    }
    let g = read_grm3d(inp)?;
    let run_for = duration.unwrap_or_else(|| span(g.start, g.end));
    if g.dt > run_for {
        return Err(Error::config(
            "--duration",
            format!(
                "{run_for} s is shorter than the step dt = {} s of {}",
                g.dt,
                inp.display()
            ),
        ));
    }
    let motion = beside(inp, &g.motion_file)?;
    let mut notes = vec![format!(
        "Imported by `mii import-grm3d` from {} (GRM3D input: {}).",
        inp.display(),
        g.title
    )];
    notes.extend(grm3d_notes(&g, inp));
    notes.push(motion_note(
        &g.motion_file,
        if g.sequence.is_none() {
            ", angles in the XYZ sequence (the file gives none)"
        } else {
            ""
        },
    ));
    if let Some(d) = duration {
        notes.push(format!(
            "The run lasts {d} s (set on the command line; the file runs {} s to {} s).",
            g.start, g.end
        ));
    }
    write_case(
        inp,
        &notes,
        run_table(Some(g.start), run_for, g.dt, &stem(inp, "grm3d")),
        motion_file(&motion, g.sequence)?,
        station_table(g.position.map_or([0.0; 3], |p| p.to_array()), g.beta),
        graham_table(&g.block),
    )
}

/// The case text for a legacy `depsm.inp` (layout in
/// [`super::depsm`]): its time grid and motion source, and the person of
/// the `grm3d.inp` or `psm3d.inp` beside it.
pub fn case_from_depsm(inp: &Path) -> Result<String> {
    let d = read_depsm(inp)?;
    let person_file = inp
        .parent()
        .unwrap_or(Path::new(""))
        .join(d.stability.file_name());
    // The person: its title, angle sequence, station, stability table and notes.
    let (person_title, sequence, station, stability, person_notes) = match d.stability {
        DepsmStability::Grm3d => {
            let g = read_grm3d(&person_file)?;
            (
                g.title.clone(),
                g.sequence,
                station_table(g.position.map_or([0.0; 3], |p| p.to_array()), g.beta),
                graham_table(&g.block),
                grm3d_notes(&g, &person_file),
            )
        }
        DepsmStability::Psm3d => {
            let p = read_psm3d(&person_file)?;
            let mut n = Vec::new();
            if (p.dt - d.dt).abs() > 1e-12 {
                n.push(format!(
                    "psm3d.inp's internal step {} s is not used: the case steps at DEPSM's {} s.",
                    p.dt, d.dt
                ));
            }
            let pc = &p.pendulum;
            (
                p.title.clone(),
                Some(p.sequence),
                station_table(pc.station.position.to_array(), pc.station.beta),
                pendulum_table(pc),
                n,
            )
        }
    };
    let mut notes = vec![
        format!(
            "Imported by `mii import-depsm` from {} (DEPSM input: {}),",
            inp.display(),
            d.title
        ),
        format!(
            "with the person of {} ({person_title}).",
            person_file.display()
        ),
        format!(
            "The time grid and the motion are DEPSM's; those of {} are not used.",
            d.stability.file_name()
        ),
    ];
    let motion = match &d.motion {
        DepsmMotion::None => {
            let mut mo = Table::new();
            mo.insert("still".into(), Value::Boolean(true));
            mo
        }
        DepsmMotion::Sea {
            sea_state,
            heading_deg,
            speed_kn,
        } => {
            notes.push(
                "Sea motion: the built-in study's frigate and sea area; heading 180 deg = head seas."
                    .into(),
            );
            let speed = speed_kn.unwrap_or_else(|| {
                notes.push(format!(
                    "depsm.inp gives no ship speed: {DEFAULT_SPEED_KN} kn is used."
                ));
                DEFAULT_SPEED_KN
            });
            motion_generate(*sea_state, *heading_deg, speed)
        }
        DepsmMotion::File(name) => {
            notes.push(motion_note(name, ""));
            motion_file(&beside(inp, name)?, sequence)?
        }
    };
    notes.extend(person_notes);
    write_case(
        inp,
        &notes,
        run_table(None, d.duration, d.dt, &stem(inp, "depsm")),
        motion,
        station,
        stability,
    )
}
