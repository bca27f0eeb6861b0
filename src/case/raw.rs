//! The case file as written (`mii run case.toml`): serde structs mirroring
//! `DESIGN.md`, in the user's units (degrees where a name ends in `_deg`).
//! Unknown fields are refused so a misspelt name is an error, not a silent
//! default. [`super::resolve()`] turns this into a validated, SI-only
//! [`super::Case`].

use serde::Deserialize;

/// The whole case file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCase {
    /// `[run]`: duration, step, output folder.
    pub run: RawRun,
    /// `[motion]`: where the ship motion comes from.
    pub motion: RawMotion,
    /// `[station]`: where on deck.
    #[serde(default)]
    pub station: Option<RawStation>,
    /// `[stability]`: the person model.
    #[serde(default)]
    pub stability: Option<RawStability>,
    /// `[load]`: an optional load model.
    #[serde(default)]
    pub load: Option<toml::Table>,
    /// `[link]`: an optional link between person and load.
    #[serde(default)]
    pub link: Option<toml::Table>,
    /// `[events]`: event detection settings.
    #[serde(default)]
    pub events: Option<RawEvents>,
}

/// `[run]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    /// Duration of the run, s.
    pub duration: f64,
    /// Output time step, s.
    pub dt: f64,
    /// Output folder (relative to the current folder).
    #[serde(default)]
    pub output: Option<String>,
    /// Start time, s (default 0, or the first sample of a motion file).
    #[serde(default)]
    pub start: Option<f64>,
}

/// `[motion]`: exactly one of `file`, `sines`, `sweep`, `generate`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMotion {
    /// A motion file (relative to the case file's folder).
    #[serde(default)]
    pub file: Option<String>,
    /// Angle sequence of the file: `xyz` (default) or `zyx`.
    #[serde(default)]
    pub angles: Option<String>,
    /// Angle units of the file: `rad` (default) or `deg`.
    #[serde(default)]
    pub units: Option<String>,
    /// Sums of sines per degree of freedom.
    #[serde(default)]
    pub sines: Option<Vec<RawSine>>,
    /// A linear frequency sweep over the run's duration.
    #[serde(default)]
    pub sweep: Option<RawSweep>,
    /// A generated seaway.
    #[serde(default)]
    pub generate: Option<RawGenerate>,
}

/// One sine component: `q = amplitude sin(omega t + phase)`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSine {
    /// `x`, `y`, `z`, `roll`, `pitch` or `yaw`.
    pub dof: String,
    /// m or rad.
    pub amplitude: f64,
    /// rad/s.
    pub omega: f64,
    /// rad (default 0).
    #[serde(default)]
    pub phase: f64,
}

/// A linear chirp from `omega_start` to `omega_end` over the run.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSweep {
    /// Degree of freedom.
    pub dof: String,
    /// m or rad.
    pub amplitude: f64,
    /// rad/s at t = 0.
    pub omega_start: f64,
    /// rad/s at the end of the run.
    pub omega_end: f64,
}

/// A seaway generated from a study's ship and sea.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGenerate {
    /// A study file (relative to the case file) or `builtin:default`.
    #[serde(default)]
    pub study: Option<String>,
    /// Sea state number of the study's area.
    pub sea_state: u32,
    /// Wave heading, deg (180 = head seas).
    pub heading_deg: f64,
    /// Ship speed, kn.
    pub speed_kn: f64,
    /// The study's base seed for the random phases (default 1).
    #[serde(default)]
    pub seed: Option<u64>,
}

/// `[station]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStation {
    /// Position of A from G, SH axes, m.
    pub position: [f64; 3],
    /// Model axes turned from SH about K, deg.
    #[serde(default)]
    pub beta_deg: f64,
}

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
    /// m/s^2 (default 9.81, the seed's value).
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
    /// Pendulum: ankle torque limits, N m.
    #[serde(default)]
    pub torque_limits: Option<[f64; 2]>,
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

/// `thresholds = { slide, tip_frontal, tip_sagittal, yaw }`.
#[derive(Debug, Clone, Deserialize)]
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

/// `[events]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEvents {
    /// Crossings of one mode closer than this are merged into one event, s.
    #[serde(default)]
    pub min_gap: Option<f64>,
}
