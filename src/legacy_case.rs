//! `mii import-psm3d`: the seed's legacy `psm3d.inp` (Annex C, Figure C.2)
//! turned into a case file. The legacy file holds the pendulum, the station,
//! the angle sequence and the step, but no motion or duration: those come
//! from the command line (a motion file), or default to a generated seaway
//! matching the seed's validation description (the built-in frigate in sea
//! state 4, oblique bow seas, moderate speed).

use crate::error::{Error, Result};
use crate::models::legacy::read_psm3d;
use crate::models::pendulum::JointModel;
use shipmotion::kinematics::AngleSequence;
use std::path::Path;
use toml::{Table, Value};

fn arr(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| Value::Float(*x)).collect())
}

/// The case text for a legacy file, a motion file (`None`: generated
/// seaway) and a duration (s).
pub fn case_from_psm3d(inp: &Path, motion: Option<&Path>, duration: f64) -> Result<String> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(Error::Config {
            path: "--duration".into(),
            message: format!("{duration}: expected a positive duration in s"),
        });
    }
    let l = read_psm3d(inp)?;
    let p = &l.pendulum;
    let stem = inp
        .file_stem()
        .map_or("psm3d".into(), |s| s.to_string_lossy().into_owned());
    let mut run = Table::new();
    run.insert("duration".into(), Value::Float(duration));
    run.insert("dt".into(), Value::Float(l.dt));
    run.insert("output".into(), Value::String(format!("out/{stem}")));
    let mut mo = Table::new();
    match motion {
        Some(m) => {
            mo.insert("file".into(), Value::String(m.display().to_string()));
            mo.insert(
                "angles".into(),
                Value::String(match l.sequence {
                    AngleSequence::Xyz => "xyz".into(),
                    AngleSequence::Zyx => "zyx".into(),
                }),
            );
        }
        None => {
            let mut g = Table::new();
            g.insert("study".into(), Value::String("builtin:default".into()));
            g.insert("sea_state".into(), Value::Integer(4));
            g.insert("heading_deg".into(), Value::Float(135.0));
            g.insert("speed_kn".into(), Value::Float(15.0));
            g.insert("seed".into(), Value::Integer(1));
            mo.insert("generate".into(), Value::Table(g));
        }
    }
    let mut st = Table::new();
    st.insert("position".into(), arr(&p.station.position.to_array()));
    st.insert("beta_deg".into(), Value::Float(p.station.beta.to_degrees()));
    let mut s = Table::new();
    s.insert("model".into(), Value::String("pendulum".into()));
    s.insert("mass".into(), Value::Float(p.mass));
    let rows: Vec<Value> = (0..3)
        .map(|i| arr(&[p.inertia[(i, 0)], p.inertia[(i, 1)], p.inertia[(i, 2)]]))
        .collect();
    s.insert("inertia".into(), Value::Array(rows));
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
    let mut doc = Table::new();
    doc.insert("run".into(), Value::Table(run));
    doc.insert("motion".into(), Value::Table(mo));
    doc.insert("station".into(), Value::Table(st));
    doc.insert("stability".into(), Value::Table(s));
    let body = toml::to_string(&doc).map_err(|e| Error::Config {
        path: inp.to_owned(),
        message: format!("cannot write the case: {e}"),
    })?;
    Ok(format!(
        "# Imported by `mii import-psm3d` from {} (seed PSM3D input: {}).\n\
         # The legacy file has no motion or duration; they were set on the command line\n\
         # or default to the built-in frigate in sea state 4, 135 deg, 15 kn.\n\n{body}",
        inp.display(),
        l.title.trim()
    ))
}
