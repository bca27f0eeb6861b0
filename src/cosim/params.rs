//! Parameters of a unit: the numbers of the case file, named by their field
//! path (`stability.mass`, `station.position[2]`, `motion.sines[0].omega`),
//! read from the case's TOML and written back into it before the case is
//! resolved (module docs of [`crate::cosim`]).

use super::catalogue::UnitKind;
use crate::error::{Error, Result};
use toml::{Table, Value};

/// One step of a field path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// A numeric field of the case.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Its path, e.g. `stability.cg[2]`.
    pub name: String,
    /// The path's segments.
    pub path: Vec<Segment>,
    /// True when the case writes it as an integer (sea state, seed): a value
    /// set for it must be a whole number.
    pub integer: bool,
    /// The case's value.
    pub value: f64,
}

/// The case tables (dotted paths) whose numbers are parameters of a kind.
pub fn roots(kind: UnitKind) -> &'static [&'static str] {
    match kind {
        UnitKind::Graham | UnitKind::Pendulum => &["station", "stability", "link.person_point"],
        UnitKind::Slung | UnitKind::Cart => &["load", "link.load_point"],
        UnitKind::Link => &["link"],
        UnitKind::Motion => &["motion", "run.start", "run.duration"],
    }
}

fn render(path: &[Segment]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Segment::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn flatten(v: &Value, path: &mut Vec<Segment>, out: &mut Vec<Param>) {
    match v {
        Value::Integer(i) => out.push(Param {
            name: render(path),
            path: path.clone(),
            integer: true,
            value: *i as f64,
        }),
        Value::Float(f) => out.push(Param {
            name: render(path),
            path: path.clone(),
            integer: false,
            value: *f,
        }),
        Value::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                path.push(Segment::Index(i));
                flatten(e, path, out);
                path.pop();
            }
        }
        Value::Table(t) => {
            for (k, e) in t {
                path.push(Segment::Key(k.clone()));
                flatten(e, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The numeric fields of `case` that are parameters of `kind`, in file order
/// within each root.
pub fn parameters(kind: UnitKind, case: &Table) -> Vec<Param> {
    let mut out = Vec::new();
    for root in roots(kind) {
        let mut v: Option<&Value> = None;
        let mut path = Vec::new();
        for (i, key) in root.split('.').enumerate() {
            v = if i == 0 {
                case.get(key)
            } else {
                v.and_then(|x| x.get(key))
            };
            path.push(Segment::Key(key.to_string()));
        }
        if let Some(v) = v {
            flatten(v, &mut path, &mut out);
        }
    }
    out
}

/// Write `value` into the case at the parameter's path.
pub fn write(case: &mut Table, p: &Param, value: f64) -> Result<()> {
    let bad = |m: String| Error::Cosim {
        unit: "parameter".into(),
        message: format!("{}: {m}", p.name),
    };
    let new = if p.integer {
        if !(value.is_finite() && value.fract() == 0.0 && value.abs() < 9.0e15) {
            return Err(bad(format!(
                "{value}: expected a whole number (the case writes this field as an integer)"
            )));
        }
        Value::Integer(value as i64)
    } else {
        Value::Float(value)
    };
    let (first, rest) = match p.path.split_first() {
        Some((Segment::Key(k), rest)) => (k, rest),
        _ => return Err(bad("empty path".into())),
    };
    let mut slot = case
        .get_mut(first)
        .ok_or_else(|| bad("not in the case".into()))?;
    for seg in rest {
        slot = match seg {
            Segment::Key(k) => slot.get_mut(k.as_str()),
            Segment::Index(i) => slot.get_mut(*i),
        }
        .ok_or_else(|| bad("not in the case".into()))?;
    }
    *slot = new;
    Ok(())
}

/// A unit symbol for a case field, from its last key (empty when unknown or
/// when it depends on another field, as a sine amplitude does).
pub fn unit_of(name: &str) -> &'static str {
    let key = name
        .rsplit('.')
        .next()
        .unwrap_or(name)
        .split('[')
        .next()
        .unwrap_or("");
    let table = name.split('.').next().unwrap_or("");
    if key.ends_with("_deg") {
        return "deg";
    }
    match key {
        "mass" | "mass_lower" | "mass_upper" => "kg",
        "inertia" | "inertia_lower" | "inertia_upper" => "kg.m2",
        "position" | "cg" | "cg_lower" | "cg_upper" | "pivot" | "person_point" | "load_point"
        | "link_point" | "rest_length" | "point" => "m",
        "gravity" => "m/s2",
        "stiffness_tension" | "stiffness_compression" => "N/m",
        "damping_tension" | "damping_compression" => "N.s/m",
        "force_limit" | "force" => "N",
        "torque_limits" => "N.m",
        "omega" | "omega_start" | "omega_end" => "rad/s",
        "phase" => "rad",
        "speed_kn" => "kn",
        "duration" | "start" if table == "run" => "s",
        _ => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const CASE: &str = r#"
[run]
duration = 10.0
dt = 0.01
[motion]
sines = [ { dof = "z", amplitude = 0.5, omega = 0.7 } ]
[station]
position = [-50.0, 2.0, 6.44]
[stability]
model = "pendulum"
joint_limits_deg = [[-60.0, 60.0], [-50.0, 50.0]]
[link]
person_point = [0.0, 0.4, 1.0]
load_point = [0.0, 0.0, -1.5]
stiffness_tension = 5000
"#;

    #[test]
    fn flattens_tables_arrays_and_inline_tables() {
        let t: Table = CASE.parse().unwrap();
        let p = parameters(UnitKind::Pendulum, &t);
        let names: Vec<_> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "station.position[0]",
                "station.position[1]",
                "station.position[2]",
                "stability.joint_limits_deg[0][0]",
                "stability.joint_limits_deg[0][1]",
                "stability.joint_limits_deg[1][0]",
                "stability.joint_limits_deg[1][1]",
                "link.person_point[0]",
                "link.person_point[1]",
                "link.person_point[2]",
            ]
        );
        assert_relative_eq!(p[5].value, -50.0);
        let m = parameters(UnitKind::Motion, &t);
        let names: Vec<_> = m.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "motion.sines[0].amplitude",
                "motion.sines[0].omega",
                "run.duration"
            ]
        );
        let l = parameters(UnitKind::Link, &t);
        assert!(
            l.iter()
                .any(|p| p.name == "link.stiffness_tension" && p.integer)
        );
    }

    #[test]
    fn writes_back_by_path_and_keeps_integers_whole() {
        let mut t: Table = CASE.parse().unwrap();
        let p = parameters(UnitKind::Link, &t);
        let k = p
            .iter()
            .find(|p| p.name == "link.stiffness_tension")
            .unwrap();
        write(&mut t, k, 6000.0).unwrap();
        let e = write(&mut t, k, 6000.5).unwrap_err();
        assert!(e.to_string().contains("whole number"), "{e}");
        let m = parameters(UnitKind::Motion, &t);
        write(&mut t, &m[1], 0.9).unwrap();
        let again = parameters(UnitKind::Motion, &t);
        assert_relative_eq!(again[1].value, 0.9);
        assert_relative_eq!(
            parameters(UnitKind::Link, &t)
                .iter()
                .find(|p| p.name == "link.stiffness_tension")
                .unwrap()
                .value,
            6000.0
        );
    }

    #[test]
    fn units_from_field_names() {
        assert_eq!(unit_of("stability.mass"), "kg");
        assert_eq!(unit_of("station.position[2]"), "m");
        assert_eq!(unit_of("stability.joint_limits_deg[0][1]"), "deg");
        assert_eq!(unit_of("motion.sines[0].omega"), "rad/s");
        assert_eq!(unit_of("motion.sines[0].amplitude"), "");
        assert_eq!(unit_of("run.duration"), "s");
    }
}
