//! The trials file of `mii calibrate` as written (serde structs, user units:
//! degrees where a name ends in `_deg`). Unknown fields are refused.

use crate::spec::raw::RawStability;
use serde::Deserialize;

/// The whole trials file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTrials {
    /// Free text.
    #[serde(default)]
    pub title: Option<String>,
    /// The thresholds to tune (mode names); the others stay fixed.
    pub fit: Vec<String>,
    /// The person (the `[stability]` fields of a case; Graham only).
    pub person: RawStability,
    /// Optional zero-phase Butterworth filter for motion-sensor channels.
    #[serde(default)]
    pub filter: Option<RawFilter>,
    /// Where the observed crew stood.
    pub stations: Vec<RawStation>,
    /// The trial runs.
    pub runs: Vec<RawRun>,
}

/// `[filter]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFilter {
    /// Butterworth order per pass (two passes, forward-backward).
    pub order: usize,
    /// Cutoff, Hz.
    pub cutoff_hz: f64,
}

/// `[[stations]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStation {
    /// The name the events file uses.
    pub name: String,
    /// Position (SH from G), m.
    pub position: [f64; 3],
    /// Heading of the person's model frame from SH, deg.
    pub beta_deg: f64,
}

/// `[[runs]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    /// Run name.
    pub name: String,
    /// The ship's motion during the run.
    pub motion: RawRunMotion,
    /// The observers' events CSV (`t,station,kind`).
    pub events: String,
}

/// A run's motion: a motion file of G, or a motion-sensor CSV at a point.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRunMotion {
    /// A motion file of G (radians, XYZ angles).
    #[serde(default)]
    pub file: Option<String>,
    /// A motion-sensor CSV.
    #[serde(default)]
    pub mru: Option<String>,
    /// The sensor's position (SH from G), m (with `mru`).
    #[serde(default)]
    pub position: Option<[f64; 3]>,
}
