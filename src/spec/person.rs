//! The person of a case (`[stability]`) or of a study (`[[persons]]`):
//! validated into a [`PersonSpec`] that holds the model's configuration
//! (the Graham block, or the spatial inverted pendulum with its joint and
//! controller), the stance polygon, the MII thresholds and any external
//! force. The station is supplied later, by [`person_config`], since one
//! study person stands at many stations.

use super::raw::{RawInertia, RawStability, RawTorqueLimits};
use super::{DEFAULT_GRAVITY, Defaults, finite};
use crate::error::{Error, Result};
use crate::models::coupled::{FallAction, GrahamPersonConfig, PersonConfig};
use crate::models::graham::{ExternalForce, GrahamBlock};
use crate::models::pendulum::{AnkleController, JointModel, PendulumConfig, SegmentForce};
use criteria::footprint::Footprint;
use criteria::indices::IndexScale;
use criteria::thresholds::Thresholds;
use nalgebra::{Matrix3, Vector3};
use shipmotion::frames::{InVec, LoVec, MoVec};
use shipmotion::kinematics::StationFrame;
use std::path::Path;

/// The seed's Table 1 person: mass, kg.
pub const DEFAULT_MASS: f64 = 78.0;
/// The seed's Table 1 person: principal inertia about the CG, kg m^2.
pub const DEFAULT_INERTIA: [f64; 3] = [47.2, 47.2, 1.0];
/// The seed's Table 1 person: CG above A, m.
pub const DEFAULT_CG: [f64; 3] = [0.0, 0.0, 0.9];

/// The largest mass a person or load may have, kg: beyond it the inputs are
/// taken for a unit mistake (a deck reaction of such a body would not be a
/// person's). Inertia entries are bounded by [`MAX_INERTIA`].
pub const MAX_MASS: f64 = 1.0e5;
/// The largest inertia entry accepted, kg m^2.
pub const MAX_INERTIA: f64 = 1.0e7;

/// A validated person model.
#[derive(Clone, Debug)]
pub struct PersonSpec {
    /// Which model, with its parameters.
    pub model: PersonModel,
    /// Stance polygon (MO from A), when given.
    pub footprint: Option<Footprint>,
    /// MII thresholds (raw index units: friction, m, m, m).
    pub thresholds: Thresholds,
    /// A constant external force on the block (the pendulum's is in its
    /// configuration), when given.
    pub external_force: Option<ExternalForce>,
    /// What a fall does, when the file says (`stability.on_fall`).
    pub on_fall: Option<FallAction>,
}

/// The person models.
#[derive(Clone, Debug)]
pub enum PersonModel {
    /// The quasi-static Graham block.
    Graham(GrahamBlock),
    /// The spatial inverted pendulum (its station is set by [`person_config`]).
    Pendulum(Box<PendulumConfig>),
}

impl PersonModel {
    /// The mass properties (for the pendulum: its segment as a rigid block,
    /// inertia and CG in LO = MO at zero joint angles).
    pub fn block(&self) -> GrahamBlock {
        match self {
            Self::Graham(b) => b.clone(),
            Self::Pendulum(p) => GrahamBlock {
                mass: p.mass,
                inertia: p.inertia,
                cg: MoVec::from_raw(*p.cg.raw()),
                gravity: p.gravity,
            },
        }
    }

    /// True for the pendulum (a dynamic model, integrated in time).
    pub fn is_dynamic(&self) -> bool {
        matches!(self, Self::Pendulum(_))
    }
}

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::config(path, message)
}

/// An inertia tensor from its file form, checked for size: every entry
/// finite and at most [`MAX_INERTIA`] (positive definiteness and symmetry
/// are the model constructors' checks).
pub fn inertia(r: &RawInertia, path: &Path, field: &str) -> Result<Matrix3<f64>> {
    let m = match r {
        RawInertia::Diagonal(d) => Matrix3::from_diagonal(&Vector3::from(*d)),
        RawInertia::Full(m) => Matrix3::from_fn(|i, j| m[i][j]),
    };
    if let Some(x) = m
        .iter()
        .find(|x| !(x.is_finite() && x.abs() <= MAX_INERTIA))
    {
        return Err(cfg(
            path,
            format!(
                "{field}: entry {x} kg m^2 is out of range: expected finite entries of at most \
                 {MAX_INERTIA:e} kg m^2 (a person's principal moments are of order 1-100)"
            ),
        ));
    }
    let e = nalgebra::SymmetricEigen::new((m + m.transpose()) * 0.5).eigenvalues;
    if e.iter().any(|v| *v <= 0.0) {
        return Err(cfg(
            path,
            format!(
                "{field}: not positive definite (principal moments {:.4}, {:.4}, {:.4} kg m^2): \
                 a rigid body has three positive principal moments",
                e[0], e[1], e[2]
            ),
        ));
    }
    Ok(m)
}

/// A mass, checked: finite, > 0 and at most [`MAX_MASS`].
pub fn mass(v: f64, path: &Path, field: &str) -> Result<f64> {
    if v.is_finite() && v > 0.0 && v <= MAX_MASS {
        Ok(v)
    } else {
        Err(cfg(
            path,
            format!("{field} = {v} kg: expected a positive mass of at most {MAX_MASS:e} kg"),
        ))
    }
}

/// A gravity, checked: within 1 .. 100 m/s^2 (other values are unit mistakes).
pub fn gravity(v: f64, path: &Path, field: &str) -> Result<f64> {
    if v.is_finite() && (1.0..=100.0).contains(&v) {
        Ok(v)
    } else {
        Err(cfg(
            path,
            format!(
                "{field} = {v} m/s^2: expected a gravitational acceleration in 1 ..= 100 m/s^2"
            ),
        ))
    }
}

/// Resolve a `[stability]` table (or a study's `[[persons]]` entry);
/// `field` prefixes names in messages (`stability`, `persons[crew]`), and
/// the defaults applied are recorded in `defaults`.
pub fn resolve_person(
    s: &RawStability,
    path: &Path,
    field: &str,
    defaults: &mut Defaults,
) -> Result<PersonSpec> {
    let m = mass(
        defaults.or(s.mass, format!("{field}.mass"), DEFAULT_MASS),
        path,
        &format!("{field}.mass"),
    )?;
    let raw_inertia = match &s.inertia {
        Some(i) => i.clone(),
        None => {
            defaults.note(format!("{field}.inertia"), format!("{DEFAULT_INERTIA:?}"));
            RawInertia::Diagonal(DEFAULT_INERTIA)
        }
    };
    let inertia = inertia(&raw_inertia, path, &format!("{field}.inertia"))?;
    let cg = defaults.or(s.cg, format!("{field}.cg"), DEFAULT_CG);
    finite(path, &format!("{field}.cg"), &cg)?;
    if cg[2] <= 0.0 {
        return Err(cfg(
            path,
            format!(
                "{field}.cg = {cg:?}: the CG is at or below the deck (z = {} m); a standing \
                 person's CG is above A (z > 0, about 0.9-1.1 m)",
                cg[2]
            ),
        ));
    }
    let g = gravity(
        defaults.or(s.gravity, format!("{field}.gravity"), DEFAULT_GRAVITY),
        path,
        &format!("{field}.gravity"),
    )?;
    let block = GrahamBlock::new(m, inertia, MoVec::from_array(cg), g, field)
        .map_err(|e| cfg(path, e.to_string()))?;
    let footprint = match &s.footprint {
        Some(v) => {
            Some(Footprint::new(v).map_err(|e| cfg(path, format!("{field}.footprint: {e}")))?)
        }
        None => None,
    };
    let thresholds = resolve_thresholds(s, cg[2], path, field, defaults)?;
    let external = match &s.external_force {
        Some(e) => {
            finite(
                path,
                &format!("{field}.external_force"),
                &[e.force, e.point].concat(),
            )?;
            Some(ExternalForce {
                force: InVec::from_array(e.force),
                point: MoVec::from_array(e.point),
            })
        }
        None => None,
    };
    let on_fall = match s.on_fall.as_deref() {
        None => None,
        Some("stop") => Some(FallAction::Stop),
        Some("continue") => Some(FallAction::Continue),
        Some(other) => {
            return Err(cfg(
                path,
                format!("{field}.on_fall = {other:?}: expected \"stop\" or \"continue\""),
            ));
        }
    };
    let model = match s.model.as_str() {
        "graham" => {
            if let Some(name) = pendulum_only_field(s) {
                return Err(cfg(
                    path,
                    format!("{field}.{name} applies only to model = \"pendulum\", not \"graham\""),
                ));
            }
            PersonModel::Graham(block)
        }
        "pendulum" => PersonModel::Pendulum(Box::new(pendulum(
            s,
            &block,
            external.as_ref(),
            path,
            field,
            defaults,
        )?)),
        other => {
            return Err(cfg(
                path,
                format!(
                    "{field}.model = {other:?}: unknown model; expected \"graham\" or \"pendulum\""
                ),
            ));
        }
    };
    Ok(PersonSpec {
        external_force: if model.is_dynamic() { None } else { external },
        model,
        footprint,
        thresholds,
        on_fall,
    })
}

/// The first pendulum-only field given, by its file name.
fn pendulum_only_field(s: &RawStability) -> Option<&'static str> {
    [
        ("joint", s.joint.is_some()),
        ("joint_stiffness", s.joint_stiffness.is_some()),
        ("joint_damping", s.joint_damping.is_some()),
        ("controller", s.controller.is_some()),
        ("controller_gains", s.controller_gains.is_some()),
        ("joint_limits_deg", s.joint_limits_deg.is_some()),
        ("torque_limits", s.torque_limits.is_some()),
        ("initial_deg", s.initial_deg.is_some()),
        ("initial_rate_deg", s.initial_rate_deg.is_some()),
        ("locked", s.locked.is_some()),
        ("fall_angle_deg", s.fall_angle_deg.is_some()),
        ("on_fall", s.on_fall.is_some()),
    ]
    .into_iter()
    .find(|(_, given)| *given)
    .map(|(name, _)| name)
}

fn deg2(v: [f64; 2]) -> [f64; 2] {
    [v[0].to_radians(), v[1].to_radians()]
}

/// The pendulum's own fields, resolved (station left at its default: see
/// [`person_config`]).
fn pendulum(
    s: &RawStability,
    b: &GrahamBlock,
    external: Option<&ExternalForce>,
    path: &Path,
    field: &str,
    defaults: &mut Defaults,
) -> Result<PendulumConfig> {
    let d = PendulumConfig::default();
    let f = |name: &str| format!("{field}.{name}");
    let joint = match s.joint.as_deref() {
        None => {
            defaults.note(f("joint"), "ideal");
            JointModel::Ideal
        }
        Some("ideal") => JointModel::Ideal,
        Some("seed") => JointModel::Seed,
        Some(other) => {
            return Err(cfg(
                path,
                format!("{} = {other:?}: expected \"ideal\" or \"seed\"", f("joint")),
            ));
        }
    };
    let limits = match s.joint_limits_deg {
        Some(l) => {
            for (i, lim) in l.iter().enumerate() {
                if lim[0].partial_cmp(&lim[1]) != Some(std::cmp::Ordering::Less) {
                    return Err(cfg(
                        path,
                        format!(
                            "{}[{i}] = {lim:?}: expected [min, max] in deg with min < max",
                            f("joint_limits_deg")
                        ),
                    ));
                }
            }
            [deg2(l[0]), deg2(l[1])]
        }
        None => {
            defaults.note(f("joint_limits_deg"), "[[-90, 90], [-90, 90]]");
            d.limits
        }
    };
    let torque_limits = match &s.torque_limits {
        Some(RawTorqueLimits::Symmetric(t)) => {
            if t.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(cfg(
                    path,
                    format!(
                        "{} = {t:?}: expected positive N m per axis",
                        f("torque_limits")
                    ),
                ));
            }
            [[-t[0], t[0]], [-t[1], t[1]]]
        }
        Some(RawTorqueLimits::Range(r)) => {
            for (i, lim) in r.iter().enumerate() {
                if !(lim[0] < 0.0 && lim[1] > 0.0) {
                    return Err(cfg(
                        path,
                        format!(
                            "{}[{i}] = {lim:?}: expected [min, max] in N m with min < 0 < max",
                            f("torque_limits")
                        ),
                    ));
                }
            }
            *r
        }
        None => {
            defaults.note(f("torque_limits"), "[1e6, 1e6]");
            d.torque_limits
        }
    };
    let controller = match s.controller.as_deref() {
        Some("none") => {
            if s.controller_gains.is_some() {
                return Err(cfg(
                    path,
                    format!(
                        "{} = \"none\" (a passive segment) takes no controller_gains",
                        f("controller")
                    ),
                ));
            }
            None
        }
        None | Some("ankle") => Some(match &s.controller_gains {
            Some(g) => AnkleController { ak: g.ak, ac: g.ac },
            None => {
                defaults.note(
                    f("controller_gains"),
                    "{ ak = [2472.22, 2472.22], ac = [1972.22, 1972.22] }",
                );
                AnkleController::default()
            }
        }),
        Some(other) => {
            return Err(cfg(
                path,
                format!(
                    "{} = {other:?}: expected \"ankle\" or \"none\"",
                    f("controller")
                ),
            ));
        }
    };
    let fall_inclination = match s.fall_angle_deg {
        Some(a) if a.is_finite() && a > 0.0 && a <= 180.0 => Some(a.to_radians()),
        Some(a) => {
            return Err(cfg(
                path,
                format!(
                    "{} = {a}: expected an inclination in deg, 0 < angle <= 180",
                    f("fall_angle_deg")
                ),
            ));
        }
        None => {
            defaults.note(f("fall_angle_deg"), "45");
            d.fall_inclination
        }
    };
    for (name, given, value) in [
        ("joint_stiffness", s.joint_stiffness.is_some(), "[0, 0]"),
        ("joint_damping", s.joint_damping.is_some(), "[0, 0]"),
        ("initial_deg", s.initial_deg.is_some(), "[0, 0]"),
        ("initial_rate_deg", s.initial_rate_deg.is_some(), "[0, 0]"),
        ("locked", s.locked.is_some(), "[false, false]"),
    ] {
        if !given {
            defaults.note(f(name), value);
        }
    }
    Ok(PendulumConfig {
        mass: b.mass,
        inertia: b.inertia,
        cg: LoVec::from_raw(*b.cg.raw()),
        gravity: b.gravity,
        joint,
        stiffness: s.joint_stiffness.unwrap_or(d.stiffness),
        damping: s.joint_damping.unwrap_or(d.damping),
        controller,
        limits,
        torque_limits,
        locked: s.locked.unwrap_or(d.locked),
        initial: s.initial_deg.map_or(d.initial, deg2),
        initial_rate: s.initial_rate_deg.map_or(d.initial_rate, deg2),
        external_force: external.map(|e| SegmentForce {
            force: e.force,
            point: LoVec::from_raw(*e.point.raw()),
        }),
        fall_inclination,
        ..d
    })
}

fn resolve_thresholds(
    s: &RawStability,
    h: f64,
    path: &Path,
    field: &str,
    defaults: &mut Defaults,
) -> Result<Thresholds> {
    // Graham's l/h presets turned into metres for the block's CG height.
    let d = IndexScale::over_height(h)
        .and_then(|over| Thresholds::graham().rescaled(over, IndexScale::raw()))
        .map_err(|e| cfg(path, format!("{field}.thresholds: {e}")))?;
    let t = s.thresholds.clone().unwrap_or_default();
    let mut pick = |v: Option<f64>, name: &str, dv: f64| {
        defaults.or(v, format!("{field}.thresholds.{name}"), dv)
    };
    let t = Thresholds {
        slide: pick(t.slide, "slide", d.slide),
        tip_frontal: pick(t.tip_frontal, "tip_frontal", d.tip_frontal),
        tip_sagittal: pick(t.tip_sagittal, "tip_sagittal", d.tip_sagittal),
        yaw: pick(t.yaw, "yaw", d.yaw),
    };
    t.validate()
        .map_err(|e| cfg(path, format!("{field}.thresholds: {e}")))?;
    Ok(t)
}

/// The person of a coupled run at `station`, with the link's attachment
/// point on it when linked.
pub fn person_config(
    p: &PersonSpec,
    station: StationFrame,
    link_point: Option<[f64; 3]>,
) -> PersonConfig {
    match &p.model {
        PersonModel::Graham(b) => PersonConfig::Graham(GrahamPersonConfig {
            block: b.clone(),
            station,
            external_force: p.external_force,
            link_point: link_point
                .map_or(GrahamPersonConfig::default().link_point, MoVec::from_array),
        }),
        PersonModel::Pendulum(c) => {
            let mut c = (**c).clone();
            c.station = station;
            if let Some(l) = link_point {
                c.link_point = LoVec::from_array(l);
            }
            PersonConfig::Pendulum(c)
        }
    }
}
