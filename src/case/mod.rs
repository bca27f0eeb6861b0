//! The case file of one coupled run, in two stages: [`raw`] mirrors the TOML
//! as written; [`Case::load`] / [`resolve`] validate it into SI-only values
//! that the run uses without further checks.

pub mod raw;

use crate::error::{Error, Result};
use crate::models::graham::{ExternalForce, GrahamBlock};
use criteria::footprint::Footprint;
use criteria::indices::IndexScale;
use criteria::thresholds::Thresholds;
use nalgebra::{Matrix3, Vector3};
use raw::{RawCase, RawInertia, RawMotion, RawStability};
use shipmotion::frames::{InVec, MoVec, ShVec};
use shipmotion::kinematics::{AngleSequence, Dof, StationFrame};
use std::path::{Path, PathBuf};

/// Knots to m/s.
pub const KNOT: f64 = 1852.0 / 3600.0;

/// The seed's gravity, m/s^2 (Table 1), the default of case files.
pub const SEED_GRAVITY: f64 = 9.81;

/// A validated case.
#[derive(Clone, Debug)]
pub struct Case {
    /// The case file (for messages and relative paths).
    pub path: PathBuf,
    /// Time grid and output.
    pub run: RunSettings,
    /// Where the ship motion comes from.
    pub motion: MotionSpec,
    /// The deck station.
    pub station: StationFrame,
    /// The person model, when the case has one.
    pub person: Option<PersonSpec>,
    /// Event detection.
    pub events: EventSettings,
    /// The raw `[load]` and `[link]` tables, resolved by the coupled run.
    pub load: Option<toml::Table>,
    /// See [`Case::load`].
    pub link: Option<toml::Table>,
}

/// `[run]`, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// First output time, s.
    pub start: Option<f64>,
    /// Duration, s (> 0).
    pub duration: f64,
    /// Output step, s (> 0, at most the duration).
    pub dt: f64,
    /// Output folder.
    pub output: PathBuf,
}

impl RunSettings {
    /// Number of output steps (samples are `0..=steps`).
    pub fn steps(&self) -> usize {
        (self.duration / self.dt + 1e-9).floor() as usize
    }
}

/// One sine component, SI.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SineSpec {
    /// Degree of freedom.
    pub dof: Dof,
    /// m or rad.
    pub amplitude: f64,
    /// rad/s.
    pub omega: f64,
    /// rad.
    pub phase: f64,
}

/// A seaway to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerateSpec {
    /// The study whose ship and sea are used (`None`: the built-in default).
    pub study: Option<PathBuf>,
    /// Sea state number.
    pub sea_state: u32,
    /// Wave heading as written, deg (the condition key).
    pub heading_deg: f64,
    /// Speed as written, kn (the condition key).
    pub speed_kn: f64,
    /// The study's base seed (the record's seed is derived from it and the
    /// condition, as in `mii-sweep`).
    pub seed: u64,
}

/// `[motion]`, resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionSpec {
    /// A motion file.
    File {
        /// Path (resolved against the case file's folder).
        path: PathBuf,
        /// True when its angles are in degrees.
        degrees: bool,
        /// Its angle sequence.
        sequence: AngleSequence,
    },
    /// Sums of sines.
    Sines(Vec<SineSpec>),
    /// A linear chirp over the run.
    Sweep {
        /// Degree of freedom.
        dof: Dof,
        /// m or rad.
        amplitude: f64,
        /// rad/s at the start.
        omega_start: f64,
        /// rad/s at the end.
        omega_end: f64,
    },
    /// A generated seaway.
    Generate(GenerateSpec),
}

/// The person model of a case.
#[derive(Clone, Debug)]
pub struct PersonSpec {
    /// Which model and its own parameters.
    pub model: PersonModel,
    /// Stance polygon (MO from A), when given.
    pub footprint: Option<Footprint>,
    /// MII thresholds.
    pub thresholds: Thresholds,
    /// A constant external force, when given.
    pub external_force: Option<ExternalForce>,
}

/// The person models.
#[derive(Clone, Debug)]
pub enum PersonModel {
    /// The quasi-static Graham block.
    Graham(GrahamBlock),
    /// The spatial inverted pendulum: the block's mass properties and the
    /// pendulum's own `[stability]` fields, resolved by the pendulum model.
    Pendulum {
        /// Mass properties (inertia in LO, CG in LO).
        block: GrahamBlock,
        /// The raw stability table for the pendulum-specific fields.
        raw: Box<RawStability>,
    },
}

impl PersonModel {
    /// The mass properties.
    pub fn block(&self) -> &GrahamBlock {
        match self {
            Self::Graham(b) | Self::Pendulum { block: b, .. } => b,
        }
    }
}

/// `[events]`, resolved.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct EventSettings {
    /// Crossings of one mode closer than this merge into one event, s.
    pub min_gap: f64,
}

impl Default for EventSettings {
    fn default() -> Self {
        Self { min_gap: 0.0 }
    }
}

impl Case {
    /// Read and resolve a case file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_str(&text, path)
    }

    /// Resolve case text; `path` names it in messages and anchors relative paths.
    pub fn from_str(text: &str, path: &Path) -> Result<Self> {
        let raw: RawCase = toml::from_str(text).map_err(|e| config(path, e.to_string()))?;
        resolve(raw, path)
    }
}

fn config(path: &Path, message: impl Into<String>) -> Error {
    Error::Config {
        path: path.to_owned(),
        message: message.into(),
    }
}

fn finite_positive(path: &Path, field: &str, v: f64, unit: &str) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(config(
            path,
            format!("{field} = {v}: expected a positive finite value in {unit}"),
        ))
    }
}

fn finite(path: &Path, field: &str, v: &[f64]) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(config(
            path,
            format!("{field}: expected finite numbers, got {v:?}"),
        ))
    }
}

/// Validate a raw case.
pub fn resolve(raw: RawCase, path: &Path) -> Result<Case> {
    let base = path.parent().unwrap_or(Path::new("."));
    let duration = finite_positive(path, "run.duration", raw.run.duration, "s")?;
    let dt = finite_positive(path, "run.dt", raw.run.dt, "s")?;
    if dt > duration {
        return Err(config(
            path,
            format!("run.dt = {dt} s is longer than run.duration = {duration} s"),
        ));
    }
    if let Some(s) = raw.run.start {
        finite(path, "run.start", &[s])?;
    }
    let run = RunSettings {
        start: raw.run.start,
        duration,
        dt,
        output: PathBuf::from(raw.run.output.unwrap_or_else(|| "out/run".into())),
    };
    let motion = resolve_motion(&raw.motion, path, base)?;
    let station = match &raw.station {
        Some(s) => {
            finite(path, "station.position", &s.position)?;
            finite(path, "station.beta_deg", &[s.beta_deg])?;
            StationFrame::new(ShVec::from_array(s.position), s.beta_deg.to_radians())
        }
        None => {
            if raw.stability.is_some() {
                return Err(config(
                    path,
                    "missing [station]: a person needs a deck station (position, beta_deg)",
                ));
            }
            StationFrame::new(ShVec::zeros(), 0.0)
        }
    };
    let person = match &raw.stability {
        Some(s) => Some(resolve_person(s, path, "stability")?),
        None => None,
    };
    if person.is_none() && raw.load.is_none() {
        return Err(config(
            path,
            "the case has neither [stability] nor [load]: nothing to simulate",
        ));
    }
    let events = match raw.events {
        Some(e) => EventSettings {
            min_gap: match e.min_gap {
                Some(g) if g.is_finite() && g >= 0.0 => g,
                Some(g) => {
                    return Err(config(
                        path,
                        format!("events.min_gap = {g}: expected >= 0 s"),
                    ));
                }
                None => 0.0,
            },
        },
        None => EventSettings::default(),
    };
    Ok(Case {
        path: path.to_owned(),
        run,
        motion,
        station,
        person,
        events,
        load: raw.load,
        link: raw.link,
    })
}

fn parse_dof(path: &Path, field: &str, s: &str) -> Result<Dof> {
    Dof::from_name(s).ok_or_else(|| {
        config(
            path,
            format!("{field} = {s:?}: expected one of x, y, z, roll, pitch, yaw"),
        )
    })
}

fn resolve_motion(m: &RawMotion, path: &Path, base: &Path) -> Result<MotionSpec> {
    let given = [
        m.file.is_some(),
        m.sines.is_some(),
        m.sweep.is_some(),
        m.generate.is_some(),
    ];
    match given.iter().filter(|g| **g).count() {
        1 => {}
        0 => {
            return Err(config(
                path,
                "[motion]: expected one of file, sines, sweep, generate",
            ));
        }
        _ => {
            return Err(config(
                path,
                "[motion]: give only one of file, sines, sweep, generate",
            ));
        }
    }
    if m.file.is_none() && (m.angles.is_some() || m.units.is_some()) {
        return Err(config(
            path,
            "motion.angles and motion.units apply only to motion.file",
        ));
    }
    if let Some(f) = &m.file {
        let sequence = match m.angles.as_deref().unwrap_or("xyz") {
            "xyz" => AngleSequence::Xyz,
            "zyx" => AngleSequence::Zyx,
            other => {
                return Err(config(
                    path,
                    format!("motion.angles = {other:?}: expected \"xyz\" or \"zyx\""),
                ));
            }
        };
        let degrees = match m.units.as_deref().unwrap_or("rad") {
            "rad" => false,
            "deg" => true,
            other => {
                return Err(config(
                    path,
                    format!("motion.units = {other:?}: expected \"rad\" or \"deg\""),
                ));
            }
        };
        return Ok(MotionSpec::File {
            path: base.join(f),
            degrees,
            sequence,
        });
    }
    if let Some(sines) = &m.sines {
        if sines.is_empty() {
            return Err(config(
                path,
                "motion.sines is empty: expected at least one component",
            ));
        }
        let mut out = Vec::with_capacity(sines.len());
        for (i, s) in sines.iter().enumerate() {
            let field = format!("motion.sines[{i}]");
            finite(path, &field, &[s.amplitude, s.omega, s.phase])?;
            if s.omega < 0.0 {
                return Err(config(
                    path,
                    format!("{field}.omega = {}: expected >= 0 rad/s", s.omega),
                ));
            }
            out.push(SineSpec {
                dof: parse_dof(path, &format!("{field}.dof"), &s.dof)?,
                amplitude: s.amplitude,
                omega: s.omega,
                phase: s.phase,
            });
        }
        return Ok(MotionSpec::Sines(out));
    }
    if let Some(s) = &m.sweep {
        finite(
            path,
            "motion.sweep",
            &[s.amplitude, s.omega_start, s.omega_end],
        )?;
        if s.omega_start < 0.0 || s.omega_end < 0.0 {
            return Err(config(
                path,
                "motion.sweep: expected omega_start, omega_end >= 0 rad/s",
            ));
        }
        return Ok(MotionSpec::Sweep {
            dof: parse_dof(path, "motion.sweep.dof", &s.dof)?,
            amplitude: s.amplitude,
            omega_start: s.omega_start,
            omega_end: s.omega_end,
        });
    }
    let g = m.generate.as_ref().expect("one motion kind is present");
    finite(path, "motion.generate", &[g.heading_deg, g.speed_kn])?;
    if g.speed_kn < 0.0 {
        return Err(config(
            path,
            format!(
                "motion.generate.speed_kn = {}: expected >= 0 kn",
                g.speed_kn
            ),
        ));
    }
    Ok(MotionSpec::Generate(GenerateSpec {
        study: match g.study.as_deref() {
            None | Some("builtin:default") => None,
            Some(s) => Some(base.join(s)),
        },
        sea_state: g.sea_state,
        heading_deg: g.heading_deg,
        speed_kn: g.speed_kn,
        seed: g.seed.unwrap_or(1),
    }))
}

/// Resolve a `[stability]` table (also used by the study's `[[persons]]`);
/// `field` prefixes names in messages.
pub fn resolve_person(s: &RawStability, path: &Path, field: &str) -> Result<PersonSpec> {
    let err = |e: Error| config(path, e.to_string());
    let mass = s.mass.unwrap_or(78.0);
    let inertia = match &s.inertia {
        None => Matrix3::from_diagonal(&Vector3::new(47.2, 47.2, 1.0)),
        Some(RawInertia::Diagonal(d)) => Matrix3::from_diagonal(&Vector3::from(*d)),
        Some(RawInertia::Full(m)) => Matrix3::from_fn(|i, j| m[i][j]),
    };
    let cg = MoVec::from_array(s.cg.unwrap_or([0.0, 0.0, 0.9]));
    let gravity = s.gravity.unwrap_or(SEED_GRAVITY);
    let block = GrahamBlock::new(mass, inertia, cg, gravity, field).map_err(err)?;
    let pendulum_fields = [
        ("joint", s.joint.is_some()),
        ("joint_stiffness", s.joint_stiffness.is_some()),
        ("joint_damping", s.joint_damping.is_some()),
        ("controller_gains", s.controller_gains.is_some()),
        ("joint_limits_deg", s.joint_limits_deg.is_some()),
        ("torque_limits", s.torque_limits.is_some()),
        ("initial_deg", s.initial_deg.is_some()),
        ("initial_rate_deg", s.initial_rate_deg.is_some()),
        ("locked", s.locked.is_some()),
        ("fall_angle_deg", s.fall_angle_deg.is_some()),
        ("on_fall", s.on_fall.is_some()),
    ];
    let model = match s.model.as_str() {
        "graham" => {
            if let Some((name, _)) = pendulum_fields.iter().find(|(_, given)| *given) {
                return Err(config(
                    path,
                    format!("{field}.{name} applies only to model = \"pendulum\", not \"graham\""),
                ));
            }
            PersonModel::Graham(block.clone())
        }
        "pendulum" => PersonModel::Pendulum {
            block: block.clone(),
            raw: Box::new(s.clone()),
        },
        other => {
            return Err(config(
                path,
                format!(
                    "{field}.model = {other:?}: unknown model; expected \"graham\" or \"pendulum\""
                ),
            ));
        }
    };
    let footprint = match &s.footprint {
        Some(v) => {
            Some(Footprint::new(v).map_err(|e| config(path, format!("{field}.footprint: {e}")))?)
        }
        None => None,
    };
    let thresholds = resolve_thresholds(s, block.cg.z(), path, field)?;
    let external_force = match &s.external_force {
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
    Ok(PersonSpec {
        model,
        footprint,
        thresholds,
        external_force,
    })
}

fn resolve_thresholds(s: &RawStability, h: f64, path: &Path, field: &str) -> Result<Thresholds> {
    // Graham's l/h presets turned into metres for the block's CG height.
    let d = IndexScale::over_height(h.max(1e-3))
        .and_then(|over| Thresholds::graham().rescaled(over, IndexScale::raw()))
        .map_err(|e| config(path, format!("{field}.thresholds: {e}")))?;
    let t = match &s.thresholds {
        None => d,
        Some(t) => Thresholds {
            slide: t.slide.unwrap_or(d.slide),
            tip_frontal: t.tip_frontal.unwrap_or(d.tip_frontal),
            tip_sagittal: t.tip_sagittal.unwrap_or(d.tip_sagittal),
            yaw: t.yaw.unwrap_or(d.yaw),
        },
    };
    t.validate()
        .map_err(|e| config(path, format!("{field}.thresholds: {e}")))?;
    Ok(t)
}
