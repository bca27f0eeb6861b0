//! The wiring of a case's units and a master that steps them with the held
//! scheme (module docs of [`crate::cosim`]).

use super::catalogue::{Causality, MOTION_INSTANTS, MOTION_QUANTITIES, UnitKind};
use super::unit::Unit;
use crate::case::Case;
use crate::error::{Error, Result};
use crate::models::coupled::{LoadConfig, PersonConfig};
use crate::models::stepper::StopReason;
use crate::run::coupled::coupled_config;
use std::path::Path;

/// The role a unit plays in a case.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// The ship-motion provider.
    Motion,
    /// The person (`graham` or `pendulum`).
    Person,
    /// The load (`slung` or `cart`).
    Load,
    /// The link.
    Link,
}

impl Role {
    /// `motion`, `person`, `load`, `link`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Motion => "motion",
            Self::Person => "person",
            Self::Load => "load",
            Self::Link => "link",
        }
    }
}

/// One connection: an output of one unit to an input of another.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    /// The unit whose output is read.
    pub from: Role,
    /// The output's name.
    pub output: String,
    /// The unit whose input is set.
    pub to: Role,
    /// The input's name.
    pub input: String,
}

/// The units of a case: its roles and their kinds, motion first.
pub fn case_units(case: &Case) -> Vec<(Role, UnitKind)> {
    let mut out = vec![(Role::Motion, UnitKind::Motion)];
    match coupled_config(case, 0.0).person {
        Some(PersonConfig::Graham(_)) => out.push((Role::Person, UnitKind::Graham)),
        Some(PersonConfig::Pendulum(_)) => out.push((Role::Person, UnitKind::Pendulum)),
        None => {}
    }
    match case.load {
        Some(LoadConfig::Slung(_)) => out.push((Role::Load, UnitKind::Slung)),
        Some(LoadConfig::Cart(_)) => out.push((Role::Load, UnitKind::Cart)),
        None => {}
    }
    if case.link.is_some() {
        out.push((Role::Link, UnitKind::Link));
    }
    out
}

/// The connections of a system with the given roles, in the order a master
/// exchanges them at a communication point: deck motion to the models, the
/// models' attachment points to the link, the link forces to the models.
pub fn wiring(roles: &[Role]) -> Vec<Connection> {
    let has = |r: Role| roles.contains(&r);
    let mut out = Vec::new();
    let mut c = |from: Role, output: String, to: Role, input: String| {
        out.push(Connection {
            from,
            output,
            to,
            input,
        })
    };
    for to in [Role::Person, Role::Load] {
        if has(to) && has(Role::Motion) {
            for (prefix, _) in MOTION_INSTANTS {
                for (q, _, _) in MOTION_QUANTITIES {
                    let name = format!("{prefix}.{q}");
                    c(Role::Motion, name.clone(), to, name);
                }
            }
        }
    }
    if has(Role::Link) && has(Role::Person) && has(Role::Load) {
        for (from, p, v) in [(Role::Person, "p1", "v1"), (Role::Load, "p2", "v2")] {
            for (a, b) in ["x", "y", "z"].iter().zip(["vx", "vy", "vz"]) {
                c(from, format!("attach.{a}"), Role::Link, format!("{p}.{a}"));
                c(from, format!("attach.{b}"), Role::Link, format!("{v}.{a}"));
            }
        }
        for (to, f) in [(Role::Person, "f1"), (Role::Load, "f2")] {
            for (a, b) in ["x", "y", "z"].iter().zip(["fx", "fy", "fz"]) {
                c(Role::Link, format!("{f}.{a}"), to, format!("link.{b}"));
            }
        }
    }
    out
}

/// A Rust master over a case's units: exchanges once per step in the order
/// of [`wiring`] and steps every unit, which is the held-force scheme.
#[derive(Debug)]
pub struct HeldMaster {
    units: Vec<(Role, Unit)>,
    /// (from unit, output vr, to unit, input vr).
    links: Vec<(usize, u32, usize, u32)>,
    t: f64,
}

impl HeldMaster {
    /// The units of the case text `text` (`path` anchors relative paths),
    /// not yet initialized (set parameters through [`HeldMaster::unit_mut`]).
    pub fn new(text: &str, path: &Path) -> Result<Self> {
        let case = Case::from_str(text, path)?;
        let mut units = Vec::new();
        for (role, kind) in case_units(&case) {
            units.push((role, Unit::new(kind, text, path)?));
        }
        let roles: Vec<Role> = units.iter().map(|(r, _)| *r).collect();
        let index = |r: Role| roles.iter().position(|x| *x == r).unwrap_or(0);
        let mut links = Vec::new();
        for c in wiring(&roles) {
            let (fi, ti) = (index(c.from), index(c.to));
            let missing = |u: &Unit, n: &str| Error::Cosim {
                unit: u.kind().name().into(),
                message: format!("no variable {n}"),
            };
            let fu = &units[fi].1;
            let tu = &units[ti].1;
            let ovr = fu.vr(&c.output).ok_or_else(|| missing(fu, &c.output))?;
            let ivr = tu.vr(&c.input).ok_or_else(|| missing(tu, &c.input))?;
            debug_assert_eq!(tu.variables()[ivr as usize].causality, Causality::Input);
            links.push((fi, ovr, ti, ivr));
        }
        Ok(Self {
            units,
            links,
            t: 0.0,
        })
    }

    /// The unit of a role.
    pub fn unit(&self, role: Role) -> Option<&Unit> {
        self.units.iter().find(|(r, _)| *r == role).map(|(_, u)| u)
    }

    /// The unit of a role, mutable (to set parameters or read outputs).
    pub fn unit_mut(&mut self, role: Role) -> Option<&mut Unit> {
        self.units
            .iter_mut()
            .find(|(r, _)| *r == role)
            .map(|(_, u)| u)
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    fn exchange(&mut self) -> Result<()> {
        for &(fi, ovr, ti, ivr) in &self.links {
            let v = self.units[fi].1.get_real(ovr)?;
            self.units[ti].1.set_real(ivr, v)?;
        }
        Ok(())
    }

    /// Initialize every unit at `t0` (s) and exchange the first values.
    pub fn initialize(&mut self, t0: f64) -> Result<()> {
        // The motion provider first: the models read its outputs.
        for (_, u) in &mut self.units {
            u.initialize(t0)?;
        }
        self.t = t0;
        self.exchange()
    }

    /// Step every unit from the current time over `h` (s), then exchange.
    /// Returns the most important model event of the step.
    pub fn step(&mut self, h: f64) -> Result<StopReason> {
        let mut reason = StopReason::Continue;
        let t = self.t;
        for (_, u) in &mut self.units {
            let r = u.do_step(t, h)?.reason;
            match (reason, r) {
                (_, StopReason::Fell(_)) => reason = r,
                (StopReason::Continue, StopReason::Event(_)) => reason = r,
                _ => {}
            }
        }
        self.t = self.units[0].1.time();
        self.exchange()?;
        Ok(reason)
    }

    /// Read a named output of a role's unit.
    pub fn get(&mut self, role: Role, name: &str) -> Result<f64> {
        let u = self.unit_mut(role).ok_or_else(|| Error::Cosim {
            unit: role.name().into(),
            message: "no such unit in the case".into(),
        })?;
        let vr = u.vr(name).ok_or_else(|| Error::Cosim {
            unit: u.kind().name().into(),
            message: format!("no variable {name}"),
        })?;
        u.get_real(vr)
    }
}
