//! The person, load and link tables as written, shared by the case file
//! (`[stability]`, `[load]`, `[link]`) and the study file (`[[persons]]`,
//! `[[loads]]` with their `link`): serde structs in the user's units
//! (degrees where a name ends in `_deg`). Unknown fields are refused, so a
//! misspelt name is an error rather than a silent default.

use serde::Deserialize;

/// `[stability]`: the person model. Pendulum-only fields are refused for the
/// Graham block when resolving.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStability {
    /// `graham` or `pendulum`.
    pub model: String,
    /// kg (default 78, the seed's Table 1).
    #[serde(default)]
    pub mass: Option<f64>,
    /// Inertia about the CG, MO (LO for the pendulum) axes, kg m^2: a 3x3
    /// matrix or its diagonal (default diag(47.2, 47.2, 1)).
    #[serde(default)]
    pub inertia: Option<RawInertia>,
    /// CG from A, MO (LO for the pendulum), m (default (0, 0, 0.9)).
    #[serde(default)]
    pub cg: Option<[f64; 3]>,
    /// m/s^2 (default [`crate::spec::DEFAULT_GRAVITY`], 9.80665).
    #[serde(default)]
    pub gravity: Option<f64>,
    /// Stance polygon, `[x, y]` vertices in MO from A, m.
    #[serde(default)]
    pub footprint: Option<Vec<[f64; 2]>>,
    /// MII thresholds (defaults: Graham's, scaled by the CG height).
    #[serde(default)]
    pub thresholds: Option<RawThresholds>,
    /// A constant external force on the person.
    #[serde(default)]
    pub external_force: Option<RawExternalForce>,
    /// Pendulum: `ideal` (default) or `seed`.
    #[serde(default)]
    pub joint: Option<String>,
    /// Pendulum: passive joint stiffness about x and y, N m/rad.
    #[serde(default)]
    pub joint_stiffness: Option<[f64; 2]>,
    /// Pendulum: passive joint damping about x and y, N m s/rad.
    #[serde(default)]
    pub joint_damping: Option<[f64; 2]>,
    /// Pendulum: ankle controller gains on the total angle.
    #[serde(default)]
    pub controller_gains: Option<RawGains>,
    /// Pendulum: joint range, `[[min, max], [min, max]]`, deg.
    #[serde(default)]
    pub joint_limits_deg: Option<[[f64; 2]; 2]>,
    /// Pendulum: ankle torque limits, N m: `[x, y]` (symmetric, +-) or
    /// `[[min, max], [min, max]]`.
    #[serde(default)]
    pub torque_limits: Option<RawTorqueLimits>,
    /// Pendulum: `ankle` (default: the controller of `controller_gains`) or
    /// `none` (a passive segment: only the joint's stiffness and damping).
    #[serde(default)]
    pub controller: Option<String>,
    /// Pendulum: initial joint angles, deg.
    #[serde(default)]
    pub initial_deg: Option<[f64; 2]>,
    /// Pendulum: initial joint rates, deg/s.
    #[serde(default)]
    pub initial_rate_deg: Option<[f64; 2]>,
    /// Pendulum: lock flags per joint axis.
    #[serde(default)]
    pub locked: Option<[bool; 2]>,
    /// Pendulum: inclination beyond which the person has fallen, deg.
    #[serde(default)]
    pub fall_angle_deg: Option<f64>,
    /// Pendulum: `stop` (default) or `continue` after a fall.
    #[serde(default)]
    pub on_fall: Option<String>,
}

/// An inertia tensor as a full matrix or its diagonal.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawInertia {
    /// Full 3x3, row by row.
    Full([[f64; 3]; 3]),
    /// Principal moments.
    Diagonal([f64; 3]),
}

/// Ankle torque limits: symmetric per axis, or a `[min, max]` range per axis.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawTorqueLimits {
    /// `[[min, max], [min, max]]`, N m.
    Range([[f64; 2]; 2]),
    /// `[x, y]`: `+-x` and `+-y`, N m.
    Symmetric([f64; 2]),
}

/// `thresholds = { slide, tip_frontal, tip_sagittal, yaw }`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawThresholds {
    /// Friction coefficient (dimensionless).
    #[serde(default)]
    pub slide: Option<f64>,
    /// Half stance width, m (limit of |Mx|/Fz).
    #[serde(default)]
    pub tip_frontal: Option<f64>,
    /// Half stance length, m (limit of |My|/Fz).
    #[serde(default)]
    pub tip_sagittal: Option<f64>,
    /// Stance radius times friction, m (limit of |Mz|/Fz).
    #[serde(default)]
    pub yaw: Option<f64>,
}

/// A constant external force.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawExternalForce {
    /// Force, IN axes, N.
    pub force: [f64; 3],
    /// Point of application, MO (LO for the pendulum) from A, m.
    pub point: [f64; 3],
}

/// Ankle controller gains per joint axis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGains {
    /// Stiffness on the total angle, N m/rad.
    pub ak: [f64; 2],
    /// Damping on the total angle rate, N m s/rad.
    pub ac: [f64; 2],
}

/// `[load]` (a case) or one `[[loads]]` entry (a study, with `position` and
/// `beta_deg` relative to the station), as written: a slung load
/// (`model = "pendulum"`) or a cart (`model = "cart"`). Fields of the other
/// model are refused when resolving.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoad {
    /// `pendulum` (slung load; `slung` is accepted too) or `cart`.
    pub model: String,
    /// The load's station: the pivot (slung) or the cart's deck point, SH
    /// from G (case) or MO offset from the station (study), m.
    pub position: [f64; 3],
    /// Heading of the load's axes from the ship's (case) or the station's
    /// (study) axes about the deck normal, deg (default 0).
    #[serde(default)]
    pub beta_deg: f64,
    /// Slung load: mass, kg (default 50).
    #[serde(default)]
    pub mass: Option<f64>,
    /// Slung load: inertia about the CG, LO, kg m^2: 3x3 or its diagonal
    /// (default diag(16.7, 16.7, 0.05)).
    #[serde(default)]
    pub inertia: Option<RawInertia>,
    /// Slung load: CG from the pivot, LO, m (default (0, 0, -1)).
    #[serde(default)]
    pub cg: Option<[f64; 3]>,
    /// Slung load: passive joint stiffness `[qi, qj]`, N m/rad (default 0).
    #[serde(default)]
    pub joint_stiffness: Option<[f64; 2]>,
    /// Slung load: passive joint damping, N m s/rad (default 0).
    #[serde(default)]
    pub joint_damping: Option<[f64; 2]>,
    /// Slung load: joint range `[[min, max], [min, max]]`, deg (default unlimited).
    #[serde(default)]
    pub joint_limits_deg: Option<[[f64; 2]; 2]>,
    /// Slung load: initial joint angles, deg (default 0: hanging).
    #[serde(default)]
    pub initial_deg: Option<[f64; 2]>,
    /// Slung load: initial joint rates, deg/s (default 0).
    #[serde(default)]
    pub initial_rate_deg: Option<[f64; 2]>,
    /// Cart: mass of the lower body, kg (default 78).
    #[serde(default)]
    pub mass_lower: Option<f64>,
    /// Cart: mass of the upper body, kg (default 22).
    #[serde(default)]
    pub mass_upper: Option<f64>,
    /// Cart: inertia of the lower body about its CG, MO, kg m^2 (3x3 or diagonal).
    #[serde(default)]
    pub inertia_lower: Option<RawInertia>,
    /// Cart: inertia of the upper body about its CG, TO, kg m^2 (3x3 or diagonal).
    #[serde(default)]
    pub inertia_upper: Option<RawInertia>,
    /// Cart: CG of the lower body from the deck point, MO, m.
    #[serde(default)]
    pub cg_lower: Option<[f64; 3]>,
    /// Cart: the pivot R from the lower body's CG, MO, m.
    #[serde(default)]
    pub pivot: Option<[f64; 3]>,
    /// Cart: CG of the upper body from the pivot, TO, m.
    #[serde(default)]
    pub cg_upper: Option<[f64; 3]>,
    /// Cart: translational spring and damper to the deck along MO x.
    #[serde(default)]
    pub spring: Option<RawSpring>,
    /// Cart: torsional spring and damper between the bodies.
    #[serde(default)]
    pub torsion: Option<RawSpring>,
    /// Cart: travel range `[min, max]`, m (default unlimited).
    #[serde(default)]
    pub travel_limits: Option<[f64; 2]>,
    /// Cart: turn range `[min, max]`, deg (default unlimited).
    #[serde(default)]
    pub turn_limits_deg: Option<[f64; 2]>,
    /// Cart: initial travel, m (default 0).
    #[serde(default)]
    pub initial_travel: Option<f64>,
    /// Cart: initial turn, deg (default 0).
    #[serde(default)]
    pub initial_turn_deg: Option<f64>,
    /// Cart: initial travel rate, m/s (default 0).
    #[serde(default)]
    pub initial_travel_rate: Option<f64>,
    /// Cart: initial turn rate, deg/s (default 0).
    #[serde(default)]
    pub initial_turn_rate_deg: Option<f64>,
    /// Lock flags: `[qi, qj]` for a slung load, `[travel, turn]` for a cart
    /// (a locked DOF keeps its initial value; default unlocked).
    #[serde(default)]
    pub locked: Option<[bool; 2]>,
    /// A constant external force besides the link: force in IN (N) at a
    /// point (LO from the pivot for a slung load; TO from the upper body's
    /// CG for a cart), m.
    #[serde(default)]
    pub external_force: Option<RawExternalForce>,
    /// Gravitational acceleration, m/s^2 (default: the toolkit's gravity).
    #[serde(default)]
    pub gravity: Option<f64>,
}

/// A linear spring and damper.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpring {
    /// Stiffness, N/m (or N m/rad for a torsion spring), >= 0.
    pub k: f64,
    /// Damping, N s/m (or N m s/rad), >= 0.
    pub c: f64,
}

/// `[link]` (a case) or a load's `link = { ... }` (a study), as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLink {
    /// Attachment on the person (MO from A for a block; LO for the pendulum), m.
    pub person_point: [f64; 3],
    /// Attachment on the load (LO from the pivot for a slung load; TO from
    /// the upper body's CG for a cart), m.
    pub load_point: [f64; 3],
    /// Stiffness in tension, N/m (default 5000).
    #[serde(default)]
    pub stiffness_tension: Option<f64>,
    /// Damping in tension, N s/m (default 100).
    #[serde(default)]
    pub damping_tension: Option<f64>,
    /// Stiffness in compression, N/m (default 5000).
    #[serde(default)]
    pub stiffness_compression: Option<f64>,
    /// Damping in compression, N s/m (default 100).
    #[serde(default)]
    pub damping_compression: Option<f64>,
    /// Rest length, m (default: the initial distance of the two points).
    #[serde(default)]
    pub rest_length: Option<f64>,
    /// `both` (default), `tension` (a rope), `compression` (a push pole) or `none`.
    #[serde(default)]
    pub mode: Option<String>,
    /// Largest force magnitude, N (default unlimited).
    #[serde(default)]
    pub force_limit: Option<f64>,
}
