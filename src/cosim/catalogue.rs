//! The unit kinds and their fixed variables (time, inputs, outputs), with
//! units, frames and descriptions. Parameters, which depend on the case, are
//! appended by [`crate::cosim::params`].

use crate::error::{Error, Result};
use crate::models::cart::CART_CHANNELS;
use crate::models::pendulum::PERSON_CHANNELS;
use crate::models::slung::LOAD_CHANNELS;
use std::fmt;

/// What a unit simulates.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum UnitKind {
    /// The Graham block person (quasi-static, no state).
    Graham,
    /// The spatial inverted pendulum person.
    Pendulum,
    /// The slung load.
    Slung,
    /// The two-body cart.
    Cart,
    /// The link between person and load (algebraic, no state).
    Link,
    /// The ship-motion provider.
    Motion,
}

impl UnitKind {
    /// Every kind, in catalogue order.
    pub const ALL: [UnitKind; 6] = [
        UnitKind::Graham,
        UnitKind::Pendulum,
        UnitKind::Slung,
        UnitKind::Cart,
        UnitKind::Link,
        UnitKind::Motion,
    ];

    /// The kind's name (`graham`, `pendulum`, `slung`, `cart`, `link`, `motion`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Graham => "graham",
            Self::Pendulum => "pendulum",
            Self::Slung => "slung",
            Self::Cart => "cart",
            Self::Link => "link",
            Self::Motion => "motion",
        }
    }

    /// The kind of a name (as [`UnitKind::name`]).
    pub fn from_name(s: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| Error::Cosim {
                unit: s.to_string(),
                message:
                    "unknown unit kind; expected graham, pendulum, slung, cart, link or motion"
                        .into(),
            })
    }

    /// A one-line description.
    pub fn description(self) -> &'static str {
        match self {
            Self::Graham => "Graham block person (GRM3D): deck reaction of a rigid standing person",
            Self::Pendulum => {
                "Spatial inverted pendulum person (PSM3D/PND3D) with ankle controller"
            }
            Self::Slung => "Slung load: a spherical pendulum hanging from a support on the ship",
            Self::Cart => "Two-body cart (CRT3D): rolling lower body, turning upper body",
            Self::Link => "Link (INTFRC): axial spring-damper between the person and the load",
            Self::Motion => "Ship-motion provider: motion of G at the RK4 instants of each step",
        }
    }

    /// True for the four kinds that integrate a model on the deck.
    pub fn is_model(self) -> bool {
        matches!(
            self,
            Self::Graham | Self::Pendulum | Self::Slung | Self::Cart
        )
    }

    /// True for the person kinds.
    pub fn is_person(self) -> bool {
        matches!(self, Self::Graham | Self::Pendulum)
    }

    /// True for the load kinds.
    pub fn is_load(self) -> bool {
        matches!(self, Self::Slung | Self::Cart)
    }

    /// The model channel names of a model kind (empty otherwise).
    pub fn channels(self) -> &'static [&'static str] {
        match self {
            Self::Pendulum => PERSON_CHANNELS,
            Self::Slung => LOAD_CHANNELS,
            Self::Cart => CART_CHANNELS,
            _ => &[],
        }
    }
}

impl fmt::Display for UnitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// FMI causality of a variable.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable (time).
    Independent,
    /// Set before initialization.
    Parameter,
    /// Computed at initialization from the parameters.
    CalculatedParameter,
    /// Set by the master at each communication point.
    Input,
    /// Read by the master.
    Output,
}

impl Causality {
    /// The FMI attribute value.
    pub fn fmi_name(self) -> &'static str {
        match self {
            Self::Independent => "independent",
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Input => "input",
            Self::Output => "output",
        }
    }
}

/// FMI variability of a variable.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// Changes only at communication points (counters, flags).
    Discrete,
    /// Changes continuously in time.
    Continuous,
}

impl Variability {
    /// The FMI attribute value.
    pub fn fmi_name(self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Discrete => "discrete",
            Self::Continuous => "continuous",
        }
    }
}

/// One variable of a unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name (`ship.x`, `reaction.fz`, `stability.mass`).
    pub name: String,
    /// Value reference: the variable's index in the unit's list.
    pub vr: u32,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Unit symbol (`m`, `N`, `rad/s`; empty when dimensionless or unknown).
    pub unit: &'static str,
    /// What it is, with its frame.
    pub description: String,
    /// Start value (inputs and parameters; `None` for outputs).
    pub start: Option<f64>,
}

/// The deck-motion quantities of one instant: (suffix, unit, description).
pub const MOTION_QUANTITIES: [(&str, &str, &str); 19] = [
    ("t", "s", "time of this deck-motion sample"),
    ("x", "m", "surge position of G, IN"),
    ("y", "m", "sway position of G, IN"),
    ("z", "m", "heave position of G, IN (up)"),
    ("dx", "m/s", "velocity of G along IN x"),
    ("dy", "m/s", "velocity of G along IN y"),
    ("dz", "m/s", "velocity of G along IN z"),
    ("ddx", "m/s2", "acceleration of G along IN x"),
    ("ddy", "m/s2", "acceleration of G along IN y"),
    ("ddz", "m/s2", "acceleration of G along IN z"),
    ("roll", "rad", "roll angle (angle sequence of the case)"),
    ("pitch", "rad", "pitch angle"),
    ("yaw", "rad", "yaw angle"),
    ("droll", "rad/s", "roll angle rate"),
    ("dpitch", "rad/s", "pitch angle rate"),
    ("dyaw", "rad/s", "yaw angle rate"),
    ("ddroll", "rad/s2", "roll angle acceleration"),
    ("ddpitch", "rad/s2", "pitch angle acceleration"),
    ("ddyaw", "rad/s2", "yaw angle acceleration"),
];

/// The three deck-motion instants of a step: (prefix, when).
pub const MOTION_INSTANTS: [(&str, &str); 3] = [
    ("ship", "at the communication point t"),
    ("ship_mid", "at t + h/2 (RK4 midpoint)"),
    ("ship_end", "at t + h (end of the step)"),
];

/// The unit of a model channel, from its name (SI).
pub fn channel_unit(name: &str) -> &'static str {
    let base = name.trim_end_matches("_dot");
    let rate = name.ends_with("_dot");
    if base.ends_with("_x") {
        if rate { "m/s" } else { "m" }
    } else if base.starts_with("tau") || base.contains("_M") {
        "N.m"
    } else if base.contains("_F") {
        "N"
    } else if rate {
        "rad/s"
    } else {
        "rad"
    }
}

fn channel_description(name: &str) -> String {
    let what = match name {
        "qi" => "joint angle about the first (roll-like) axis of the person",
        "qj" => "joint angle about the second (pitch-like) axis of the person",
        "qi_dot" | "qj_dot" => "joint angle rate of the person",
        "tau_i" | "tau_j" => "ankle torque of the person's controller",
        "load_qi" | "load_qj" => "swing angle of the slung load",
        "load_qi_dot" | "load_qj_dot" => "swing angle rate of the slung load",
        "cart_x" => "travel of the cart along its track, MO",
        "cart_phi" => "turn of the cart's upper body",
        "cart_x_dot" => "travel rate of the cart",
        "cart_phi_dot" => "turn rate of the cart's upper body",
        _ if name.starts_with("cart_pin") => "force/moment at the cart's pin, MO",
        _ => "model channel",
    };
    format!("{what} ({name})")
}

struct Builder(Vec<Variable>);

impl Builder {
    fn push(
        &mut self,
        name: impl Into<String>,
        causality: Causality,
        variability: Variability,
        unit: &'static str,
        description: impl Into<String>,
        start: Option<f64>,
    ) {
        let vr = self.0.len() as u32;
        self.0.push(Variable {
            name: name.into(),
            vr,
            causality,
            variability,
            unit,
            description: description.into(),
            start,
        });
    }

    fn motion(&mut self, causality: Causality) {
        for (prefix, when) in MOTION_INSTANTS {
            for (q, unit, what) in MOTION_QUANTITIES {
                let start = (causality == Causality::Input).then_some(0.0);
                self.push(
                    format!("{prefix}.{q}"),
                    causality,
                    Variability::Continuous,
                    unit,
                    format!("deck motion {when}: {what}"),
                    start,
                );
            }
        }
    }

    fn vec3(
        &mut self,
        prefix: &str,
        names: [&str; 3],
        causality: Causality,
        unit: &'static str,
        what: &str,
    ) {
        for n in names {
            let start = (causality == Causality::Input).then_some(0.0);
            self.push(
                format!("{prefix}.{n}"),
                causality,
                Variability::Continuous,
                unit,
                format!("{what} ({n})"),
                start,
            );
        }
    }
}

/// The fixed variables of a kind: `time` (vr 0), then its inputs and
/// outputs, in an order that does not depend on the case.
pub fn catalogue(kind: UnitKind) -> Vec<Variable> {
    use Causality::{Input, Output};
    let mut b = Builder(Vec::new());
    b.push(
        "time",
        Causality::Independent,
        Variability::Continuous,
        "s",
        "simulation time",
        None,
    );
    const XYZ: [&str; 3] = ["x", "y", "z"];
    match kind {
        UnitKind::Motion => {
            b.motion(Output);
            b.push(
                "step",
                Causality::Parameter,
                Variability::Fixed,
                "s",
                "communication step h the deck motion is published for (default run.dt)",
                Some(0.01),
            );
        }
        UnitKind::Link => {
            b.vec3(
                "p1",
                XYZ,
                Input,
                "m",
                "position of the link point on the person, IN",
            );
            b.vec3(
                "v1",
                XYZ,
                Input,
                "m/s",
                "velocity of the link point on the person, IN",
            );
            b.vec3(
                "p2",
                XYZ,
                Input,
                "m",
                "position of the link point on the load, IN",
            );
            b.vec3(
                "v2",
                XYZ,
                Input,
                "m/s",
                "velocity of the link point on the load, IN",
            );
            b.vec3(
                "f1",
                XYZ,
                Output,
                "N",
                "force of the link on the person, IN",
            );
            b.vec3("f2", XYZ, Output, "N", "force of the link on the load, IN");
            for (n, unit, what) in [
                ("tension", "N", "axial force, tension positive"),
                ("length", "m", "distance between the link points"),
                ("extension", "m", "length minus rest length"),
                ("extension_rate", "m/s", "rate of the extension"),
            ] {
                b.push(n, Output, Variability::Continuous, unit, what, None);
            }
            b.push(
                "regime",
                Output,
                Variability::Discrete,
                "",
                "0 released (slack, let go, mode none), 1 engaged, 2 held at the force limit",
                None,
            );
            b.push(
                "rest_length",
                Causality::CalculatedParameter,
                Variability::Fixed,
                "m",
                "rest length: link.rest_length, or the initial distance of the link points",
                None,
            );
        }
        _ => {
            b.motion(Input);
            b.vec3(
                "link",
                ["fx", "fy", "fz"],
                Input,
                "N",
                "force of the link on the model at its link point, IN, held over the step",
            );
            b.vec3(
                "attach",
                XYZ,
                Output,
                "m",
                "position of the link attachment point, IN",
            );
            b.vec3(
                "attach",
                ["vx", "vy", "vz"],
                Output,
                "m/s",
                "velocity of the link attachment point, IN",
            );
            let on = if kind == UnitKind::Slung {
                "of the support on the load at its pivot"
            } else {
                "of the deck on the model at its station point A"
            };
            b.vec3(
                "reaction",
                ["fx", "fy", "fz"],
                Output,
                "N",
                &format!("reaction force {on}, MO"),
            );
            b.vec3(
                "reaction",
                ["mx", "my", "mz"],
                Output,
                "N.m",
                &format!("reaction moment {on}, about A, MO"),
            );
            for c in kind.channels() {
                b.push(
                    *c,
                    Output,
                    Variability::Continuous,
                    channel_unit(c),
                    channel_description(c),
                    None,
                );
            }
            b.push(
                "fallen",
                Output,
                Variability::Discrete,
                "",
                "1 once the model has fallen (latched), else 0",
                None,
            );
            b.push(
                "events",
                Output,
                Variability::Discrete,
                "",
                "number of steps in which the model reported an event (stop contact, fall)",
                None,
            );
        }
    }
    b.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_vrs_are_indices() {
        for k in UnitKind::ALL {
            let c = catalogue(k);
            for (i, v) in c.iter().enumerate() {
                assert_eq!(v.vr as usize, i);
            }
            let mut names: Vec<_> = c.iter().map(|v| v.name.as_str()).collect();
            names.sort_unstable();
            let n = names.len();
            names.dedup();
            assert_eq!(names.len(), n, "{k}: duplicate names");
            assert_eq!(c[0].name, "time");
            assert_eq!(UnitKind::from_name(k.name()).unwrap(), k);
        }
    }

    #[test]
    fn provider_outputs_are_model_inputs() {
        let m = catalogue(UnitKind::Motion);
        let p = catalogue(UnitKind::Pendulum);
        let outs: Vec<_> = m
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .collect();
        assert_eq!(outs.len(), 57);
        for o in outs {
            let i = p.iter().find(|v| v.name == o.name).unwrap();
            assert_eq!(i.causality, Causality::Input);
            assert_eq!(i.unit, o.unit);
        }
    }

    #[test]
    fn channel_units() {
        assert_eq!(channel_unit("qi"), "rad");
        assert_eq!(channel_unit("qj_dot"), "rad/s");
        assert_eq!(channel_unit("tau_i"), "N.m");
        assert_eq!(channel_unit("cart_x"), "m");
        assert_eq!(channel_unit("cart_x_dot"), "m/s");
        assert_eq!(channel_unit("cart_phi"), "rad");
        assert_eq!(channel_unit("cart_pin_Fz"), "N");
        assert_eq!(channel_unit("cart_pin_My"), "N.m");
        assert_eq!(channel_unit("load_qi_dot"), "rad/s");
    }
}
