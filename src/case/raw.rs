//! The case file as written (`mii run case.toml`): serde structs mirroring
//! the file (docs/formats.md, "Case file"), in the user's units (degrees where a name ends in `_deg`).
//! Unknown fields are refused so a misspelt name is an error, not a silent
//! default. [`super::resolve()`] turns this into a validated, SI-only
//! [`super::Case`].

use crate::spec::raw::{RawLink, RawLoad, RawStability};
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
    pub load: Option<RawLoad>,
    /// `[link]`: an optional link between person and load.
    #[serde(default)]
    pub link: Option<RawLink>,
    /// `[limits]`: guards against runs that would not finish.
    #[serde(default)]
    pub limits: Option<RawCaseLimits>,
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
    /// Integrator of the dynamic models: `rk4` (default, fixed step `dt`)
    /// or `dopri5` (adaptive, landing on every output time).
    #[serde(default)]
    pub integrator: Option<String>,
    /// Coupling of person, link and load: `stage` (default: the link force
    /// re-evaluated in every integrator stage) or `held` (computed once per
    /// step and held, as a co-simulation exchanging once per step).
    #[serde(default)]
    pub coupling: Option<String>,
    /// Write `report.html` and the plots (default true).
    #[serde(default)]
    pub report: Option<bool>,
}

/// `[limits]` of a case.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCaseLimits {
    /// Refuse runs of more output steps than this (default 10 000 000).
    #[serde(default)]
    pub max_steps: Option<u64>,
}

/// `[motion]`: exactly one of `file`, `sines`, `sweep`, `generate`, `still`.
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
    /// `still = true`: the ship does not move (a still deck).
    #[serde(default)]
    pub still: Option<bool>,
    /// Column order of a motion file without a header row (the source
    /// report's `motion.inp` layout), e.g. `["t", "x", "y", "z", "roll",
    /// "pitch", "yaw"]`.
    #[serde(default)]
    pub columns: Option<Vec<String>>,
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

/// `[events]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEvents {
    /// Crossings of one mode closer than this are merged into one event, s.
    #[serde(default)]
    pub min_gap: Option<f64>,
}
