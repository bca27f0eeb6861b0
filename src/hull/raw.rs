//! The hull file of `mii rao` as written (serde structs, user units:
//! degrees where a name ends in `_deg`, knots in `_kn`). Unknown fields are
//! refused. Described in docs/formats.md, "Hull file (`mii rao`)".

use serde::Deserialize;

/// The whole hull file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHullFile {
    /// Free text, kept in the outputs.
    #[serde(default)]
    pub title: Option<String>,
    /// `[hull]`.
    pub hull: RawHull,
    /// `[mass]`.
    pub mass: RawMass,
    /// `[roll_damping]`.
    pub roll_damping: RawRollDamping,
    /// `[conditions]`.
    pub conditions: RawConditions,
    /// `[environment]` (optional).
    #[serde(default)]
    pub environment: RawEnvironment,
    /// `[output]` (optional).
    #[serde(default)]
    pub output: RawOutput,
    /// `[method]` (optional): numerical settings of the strip theory.
    #[serde(default)]
    pub method: RawMethod,
}

/// `[hull]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHull {
    /// The offsets file, relative to the hull file.
    pub offsets: String,
    /// Its format: `"csv"` (the toolkit's sections CSV, default) or
    /// `"pdstrip"` (PDStrip's section offset file).
    #[serde(default)]
    pub format: Option<String>,
    /// A pair of bilge keels (optional).
    #[serde(default)]
    pub bilge_keels: Option<RawBilgeKeels>,
}

/// `bilge_keels = { span_m, x_from_m, x_to_m }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBilgeKeels {
    /// Span (breadth) of each keel, m.
    pub span_m: f64,
    /// Aft end, m forward of the origin.
    pub x_from_m: f64,
    /// Forward end, m forward of the origin.
    pub x_to_m: f64,
}

/// `[mass]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMass {
    /// Mass, kg (default: rho x displaced volume of the offsets).
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Centre of gravity from the origin, m.
    pub cog: [f64; 3],
    /// Radii of gyration about the centre of gravity (x, y, z), m.
    pub radii_of_gyration: [f64; 3],
}

/// `[roll_damping]`: exactly one of the fields.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRollDamping {
    /// Fraction of critical roll damping.
    #[serde(default)]
    pub fraction_of_critical: Option<f64>,
    /// Ikeda's components.
    #[serde(default)]
    pub ikeda: Option<RawIkeda>,
}

/// `ikeda = { roll_amplitude_deg }` or `ikeda = { sea_state = { hs_m, tp_s
/// } }`: exactly one.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawIkeda {
    /// Roll amplitude of the linearisation, deg.
    #[serde(default)]
    pub roll_amplitude_deg: Option<f64>,
    /// The sea state whose roll amplitude is iterated per speed and
    /// heading.
    #[serde(default)]
    pub sea_state: Option<RawSeaState>,
}

/// `sea_state = { hs_m, tp_s, spectrum }` (long-crested).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSeaState {
    /// Significant wave height, m.
    pub hs_m: f64,
    /// Peak (modal) period, s.
    pub tp_s: f64,
    /// Spectral shape, as a study's `[seaway] spectrum` (default
    /// Bretschneider).
    #[serde(default)]
    pub spectrum: Option<shipmotion::spectrum::SpectrumChoice>,
}

/// A list of values or `{ from, to, step }` (inclusive of `to` when on the
/// step).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawGrid {
    /// Explicit values.
    List(Vec<f64>),
    /// `from` to `to` by `step`.
    Range {
        /// First value.
        from: f64,
        /// Last value (inclusive when on the step).
        to: f64,
        /// Step, > 0.
        step: f64,
    },
}

/// `[conditions]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConditions {
    /// Ship speeds, kn (or `froude`).
    #[serde(default)]
    pub speeds_kn: Option<Vec<f64>>,
    /// Froude numbers `U / sqrt(g L)` (or `speeds_kn`).
    #[serde(default)]
    pub froude: Option<Vec<f64>>,
    /// Wave headings, deg (toolkit convention: 180 = head seas).
    pub headings_deg: RawGrid,
    /// Wave frequencies, rad/s.
    pub omega_rad_s: RawGrid,
}

/// `[environment]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEnvironment {
    /// Water density, kg/m^3 (default 1025).
    #[serde(default)]
    pub rho: Option<f64>,
    /// Gravity, m/s^2 (default 9.80665).
    #[serde(default)]
    pub g: Option<f64>,
}

/// `[output]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    /// The point whose motions the RAOs are, from the origin, m (default
    /// the origin).
    #[serde(default)]
    pub reference_point: Option<[f64; 3]>,
    /// Draw the RAO check plots (default true).
    #[serde(default)]
    pub plots: Option<bool>,
}

/// `[method]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMethod {
    /// Panels per half-section (default 12).
    #[serde(default)]
    pub panels: Option<usize>,
    /// Ratio between neighbouring frequencies of the 2-D grid (default 1.03).
    #[serde(default)]
    pub frequency_ratio: Option<f64>,
    /// STF's transom terms (default false).
    #[serde(default)]
    pub transom_terms: Option<bool>,
}
