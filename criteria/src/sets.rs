//! Seakeeping criteria as data: sets of limits on motions, accelerations, MII
//! rate, MSI, slamming and deck wetness, loaded from TOML, and their verdicts
//! on one case's statistics.
//!
//! Built-in sets live in `criteria/data/*.toml` (embedded with `include_str!`;
//! each file records its source and edition, and every number in them is
//! flagged `confirmed = false`: recalled from the literature, to confirm):
//! `stanag4154`, `nordforsk-merchant`, `nordforsk-naval`,
//! `nordforsk-fast-small-craft`, and the NORDFORSK task limits
//! `nordforsk-task-light-manual-work`, `-heavy-manual-work`,
//! `-intellectual-work`, `-transit-passengers`, `-cruise-liner`.
//!
//! ## File format
//!
//! ```toml
//! [set]
//! name = "my-set"            # required
//! title = "..."              # optional
//! source = "..."             # required: where the numbers come from
//! edition = "..."            # optional
//! confirmed = false          # required
//!
//! [[criteria]]
//! name = "roll_rms"          # unique within the set
//! quantity = "roll"          # roll | pitch | vertical_acceleration | lateral_acceleration
//!                            # | mii_rate | msi | slamming | deck_wetness
//! location = "any"           # "any", a station name or role, or a list of them
//! statistic = "rms"          # rms | significant_amplitude | probability | rate
//! limit = 4.0                # in `unit`; or limit_by_length_m = [[L1, v1], [L2, v2], ...]
//! unit = "deg"               # deg | rad | g | m/s2 | per_min | per_hour | fraction | percent
//! source = "..."             # optional (defaults to the set's)
//! confirmed = false          # optional (defaults to the set's)
//! note = "..."               # optional
//! # slamming and deck_wetness only (required there, refused elsewhere):
//! model = "ochi_slamming"    # ochi_slamming | ochi_deck_wetness
//! needs = ["relative_motion", "draft", "lpp"]   # the model's inputs, spelt out
//! threshold_velocity_coefficient = 0.093        # ochi_slamming only (default 0.093)
//! ```
//!
//! Allowed combinations: angles (`roll`, `pitch`: deg, rad) and accelerations
//! (g, m/s2) with `rms` or `significant_amplitude`; `mii_rate` with `rate`
//! (per_min, per_hour); `msi`, `slamming`, `deck_wetness` with `probability`
//! (fraction, percent). The significant amplitude of a narrow-banded
//! Gaussian response is `2 x RMS` (the mean of the highest third of the
//! Rayleigh amplitudes, 2.00 sigma), which is how it is evaluated. `g` is
//! standard gravity, 9.80665 m/s^2.
//!
//! **Length-dependent limits** (NORDFORSK's FP vertical acceleration, 0.275 g
//! at `L <= 100 m` down to 0.05 g at `L >= 330 m`; slamming 0.03 to 0.01 between
//! 100 and 300 m) are points `[L (m), limit]` interpolated **linearly in L**
//! between them and held constant outside (the recalled source gives the end
//! values only; linear is our assumption). Evaluating one needs the ship
//! length ([`ShipContext`]).
//!
//! **Slamming and deck wetness** are computed from the relative vertical
//! motion at the station the criterion applies to ([`crate::slamming`]):
//! `ochi_slamming` needs the relative-motion moments, the draft at the point
//! and the ship length Lpp (`P = exp(-(T^2/(2 m0) + v^2/(2 m2)))`, `v = c
//! sqrt(g Lpp)`); `ochi_deck_wetness` the moments and the freeboard at the
//! point (`P = exp(-f^2/(2 m0))`). The file lists these inputs in `needs`
//! (checked against the model), so what a set asks of a study is written in
//! the set. Evaluating such a criterion without its inputs is an error that
//! names the criterion, the station and the missing input, never a silent
//! skip; [`CriteriaSet::check_station_inputs`] finds it before a sweep.
//!
//! **Locations** match a station's name or any of its roles, ignoring case;
//! `any` matches every station. A set whose locations no study station matches
//! is reported by [`CriteriaSet::unmatched_locations`].

use crate::error::{Error, Result};
use crate::slamming::{
    OCHI_THRESHOLD_COEFFICIENT, RelativeMotion, deck_wetness_probability, ochi_threshold_velocity,
    slamming_probability,
};
use serde::{Deserialize, Serialize};
use shipmotion::kinematics::STANDARD_GRAVITY;
use std::path::Path;

/// The built-in sets: (name, TOML text).
const BUILTIN: [(&str, &str); 9] = [
    ("stanag4154", include_str!("../data/stanag4154.toml")),
    (
        "nordforsk-merchant",
        include_str!("../data/nordforsk-merchant.toml"),
    ),
    (
        "nordforsk-naval",
        include_str!("../data/nordforsk-naval.toml"),
    ),
    (
        "nordforsk-fast-small-craft",
        include_str!("../data/nordforsk-fast-small-craft.toml"),
    ),
    (
        "nordforsk-task-light-manual-work",
        include_str!("../data/nordforsk-task-light-manual-work.toml"),
    ),
    (
        "nordforsk-task-heavy-manual-work",
        include_str!("../data/nordforsk-task-heavy-manual-work.toml"),
    ),
    (
        "nordforsk-task-intellectual-work",
        include_str!("../data/nordforsk-task-intellectual-work.toml"),
    ),
    (
        "nordforsk-task-transit-passengers",
        include_str!("../data/nordforsk-task-transit-passengers.toml"),
    ),
    (
        "nordforsk-task-cruise-liner",
        include_str!("../data/nordforsk-task-cruise-liner.toml"),
    ),
];

/// What a criterion limits.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Roll angle (ship).
    Roll,
    /// Pitch angle (ship).
    Pitch,
    /// Vertical acceleration at the station.
    VerticalAcceleration,
    /// Lateral acceleration at the station.
    LateralAcceleration,
    /// Total MII rate at the station.
    MiiRate,
    /// Motion sickness incidence.
    Msi,
    /// Probability of slamming.
    Slamming,
    /// Probability of deck wetness.
    DeckWetness,
}

impl Quantity {
    const ALL: [(Quantity, &'static str); 8] = [
        (Quantity::Roll, "roll"),
        (Quantity::Pitch, "pitch"),
        (Quantity::VerticalAcceleration, "vertical_acceleration"),
        (Quantity::LateralAcceleration, "lateral_acceleration"),
        (Quantity::MiiRate, "mii_rate"),
        (Quantity::Msi, "msi"),
        (Quantity::Slamming, "slamming"),
        (Quantity::DeckWetness, "deck_wetness"),
    ];

    /// The file name of the quantity.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(q, _)| *q == self)
            .map(|(_, n)| *n)
            .unwrap_or("?")
    }
}

/// Which statistic of the quantity is limited.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Statistic {
    /// Root mean square.
    Rms,
    /// Significant amplitude (2 x RMS for a narrow-banded Gaussian).
    SignificantAmplitude,
    /// Probability (per cycle or of the population, as the quantity defines).
    Probability,
    /// Rate (events per unit time).
    Rate,
}

impl Statistic {
    const ALL: [(Statistic, &'static str); 4] = [
        (Statistic::Rms, "rms"),
        (Statistic::SignificantAmplitude, "significant_amplitude"),
        (Statistic::Probability, "probability"),
        (Statistic::Rate, "rate"),
    ];

    /// The file name of the statistic.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(q, _)| *q == self)
            .map(|(_, n)| *n)
            .unwrap_or("?")
    }
}

/// An input a criterion needs from the study besides the case's motion
/// statistics.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// Moments `m0`, `m2` of the relative vertical motion at the station
    /// ([`CaseStatistics::relative_motion`]).
    RelativeMotion,
    /// Draft at the station point (m; [`RelativeMotion::draft_m`]).
    Draft,
    /// Freeboard at the station point (m; [`RelativeMotion::freeboard_m`]).
    Freeboard,
    /// Ship length between perpendiculars (m; [`ShipContext::length_m`]).
    Lpp,
}

impl Input {
    const ALL: [(Input, &'static str); 4] = [
        (Input::RelativeMotion, "relative_motion"),
        (Input::Draft, "draft"),
        (Input::Freeboard, "freeboard"),
        (Input::Lpp, "lpp"),
    ];

    /// The file name of the input.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(q, _)| *q == self)
            .map(|(_, n)| *n)
            .unwrap_or("?")
    }
}

/// How a slamming or deck wetness probability is computed ([`crate::slamming`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ProbabilityModel {
    /// Ochi: `exp(-(T^2/(2 m0) + v^2/(2 m2)))`, `v = coefficient sqrt(g Lpp)`.
    OchiSlamming {
        /// Threshold velocity coefficient (0.093 in the original).
        threshold_velocity_coefficient: f64,
    },
    /// Ochi: `exp(-f^2/(2 m0))`.
    OchiDeckWetness,
}

impl ProbabilityModel {
    /// The file name of the model.
    pub fn name(&self) -> &'static str {
        match self {
            ProbabilityModel::OchiSlamming { .. } => "ochi_slamming",
            ProbabilityModel::OchiDeckWetness => "ochi_deck_wetness",
        }
    }

    /// The inputs the model needs, sorted.
    pub fn inputs(&self) -> &'static [Input] {
        match self {
            ProbabilityModel::OchiSlamming { .. } => {
                &[Input::RelativeMotion, Input::Draft, Input::Lpp]
            }
            ProbabilityModel::OchiDeckWetness => &[Input::RelativeMotion, Input::Freeboard],
        }
    }
}

/// The unit a limit is written in; [`Unit::to_si`] converts.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Unit {
    /// Degrees.
    Deg,
    /// Radians.
    Rad,
    /// Standard gravity, 9.80665 m/s^2.
    G,
    /// m/s^2.
    Ms2,
    /// Events per minute.
    PerMin,
    /// Events per hour.
    PerHour,
    /// Fraction (0..1).
    Fraction,
    /// Percent (0..100).
    Percent,
}

impl Unit {
    const ALL: [(Unit, &'static str); 9] = [
        (Unit::Deg, "deg"),
        (Unit::Rad, "rad"),
        (Unit::G, "g"),
        (Unit::Ms2, "m/s2"),
        (Unit::Ms2, "m/s^2"),
        (Unit::PerMin, "per_min"),
        (Unit::PerHour, "per_hour"),
        (Unit::Fraction, "fraction"),
        (Unit::Percent, "percent"),
    ];

    /// The file name of the unit.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(q, _)| *q == self)
            .map(|(_, n)| *n)
            .unwrap_or("?")
    }

    /// Value in this unit -> SI (rad, m/s^2, per minute for rates, fraction
    /// for probabilities).
    pub fn to_si(self, v: f64) -> f64 {
        match self {
            Unit::Deg => v.to_radians(),
            Unit::Rad | Unit::Ms2 | Unit::PerMin | Unit::Fraction => v,
            Unit::G => v * STANDARD_GRAVITY,
            Unit::PerHour => v / 60.0,
            Unit::Percent => v / 100.0,
        }
    }

    /// SI value -> this unit.
    pub fn from_si(self, v: f64) -> f64 {
        match self {
            Unit::Deg => v.to_degrees(),
            Unit::Rad | Unit::Ms2 | Unit::PerMin | Unit::Fraction => v,
            Unit::G => v / STANDARD_GRAVITY,
            Unit::PerHour => v * 60.0,
            Unit::Percent => v * 100.0,
        }
    }
}

/// Where a criterion applies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// Every station.
    Any,
    /// Stations with one of these names or roles (lower case).
    Stations(Vec<String>),
}

impl Location {
    /// True when a station with this name and roles is selected.
    pub fn matches(&self, station: &str, roles: &[&str]) -> bool {
        match self {
            Location::Any => true,
            Location::Stations(names) => names.iter().any(|n| {
                n.eq_ignore_ascii_case(station) || roles.iter().any(|r| n.eq_ignore_ascii_case(r))
            }),
        }
    }
}

/// A limit value (in the criterion's unit), constant or by ship length.
#[derive(Clone, Debug, PartialEq)]
pub enum Limit {
    /// A constant.
    Value(f64),
    /// Points `(L m, limit)`, strictly increasing in L; linear between, constant outside.
    ByLength(Vec<(f64, f64)>),
}

impl Limit {
    /// The limit (criterion unit) for a ship of length `length_m`; `None`
    /// when the limit depends on a length that is not given.
    pub fn at(&self, length_m: Option<f64>) -> Option<f64> {
        match self {
            Limit::Value(v) => Some(*v),
            Limit::ByLength(pts) => {
                let l = length_m?;
                Some(interpolate_clamped(pts, l))
            }
        }
    }
}

/// Linear interpolation with constant extension (points sorted by x).
fn interpolate_clamped(pts: &[(f64, f64)], x: f64) -> f64 {
    let first = pts[0];
    let last = pts[pts.len() - 1];
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x <= x1 {
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
        }
    }
    last.1
}

/// One criterion (validated).
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    /// Unique name within its set.
    pub name: String,
    /// What is limited.
    pub quantity: Quantity,
    /// Where it applies.
    pub location: Location,
    /// Which statistic.
    pub statistic: Statistic,
    /// The limit, in `unit`.
    pub limit: Limit,
    /// The unit of `limit` (and of reported values).
    pub unit: Unit,
    /// Where the number comes from.
    pub source: String,
    /// True when the number has been checked against its source.
    pub confirmed: bool,
    /// Free text.
    pub note: Option<String>,
    /// How a slamming or deck wetness probability is computed (`None` for
    /// the other quantities).
    pub model: Option<ProbabilityModel>,
    /// The study inputs the criterion needs besides the motion statistics
    /// (sorted; empty for most quantities).
    pub needs: Vec<Input>,
}

/// The raw form of a criterion, as written in a criteria file or in a
/// study's `[criteria]` extra list; [`CriterionSpec::resolve`] validates it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionSpec {
    /// Unique name.
    pub name: String,
    /// Quantity name (see the module docs).
    pub quantity: String,
    /// `"any"`, a station name or role, or a list of them.
    pub location: LocationSpec,
    /// Statistic name.
    pub statistic: String,
    /// Constant limit (in `unit`).
    #[serde(default)]
    pub limit: Option<f64>,
    /// Length-dependent limit: `[[L m, limit], ...]`.
    #[serde(default)]
    pub limit_by_length_m: Option<Vec<[f64; 2]>>,
    /// Unit name.
    pub unit: String,
    /// Source of the number.
    #[serde(default)]
    pub source: Option<String>,
    /// Whether the number is confirmed.
    #[serde(default)]
    pub confirmed: Option<bool>,
    /// Free text.
    #[serde(default)]
    pub note: Option<String>,
    /// Probability model (slamming and deck wetness only).
    #[serde(default)]
    pub model: Option<String>,
    /// Inputs the model needs, spelt out (slamming and deck wetness only).
    #[serde(default)]
    pub needs: Option<Vec<String>>,
    /// Ochi's threshold velocity coefficient (`ochi_slamming` only).
    #[serde(default)]
    pub threshold_velocity_coefficient: Option<f64>,
}

/// A location as written: one name or a list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LocationSpec {
    /// One name (`"any"` for every station).
    One(String),
    /// Several names.
    Many(Vec<String>),
}

fn field_err(origin: &str, field: String, message: String) -> Error {
    Error::CriteriaField {
        origin: origin.to_string(),
        field,
        message,
    }
}

fn pick<T: Copy>(
    table: &[(T, &'static str)],
    value: &str,
    origin: &str,
    field: String,
) -> Result<T> {
    table
        .iter()
        .find(|(_, n)| n.eq_ignore_ascii_case(value.trim()))
        .map(|(t, _)| *t)
        .ok_or_else(|| {
            let names: Vec<&str> = table.iter().map(|(_, n)| *n).collect();
            field_err(
                origin,
                field,
                format!(
                    "unknown value \"{value}\"; expected one of {}",
                    names.join(", ")
                ),
            )
        })
}

impl CriterionSpec {
    /// Validate into a [`Criterion`]. `origin` names the file (or
    /// `study.toml`), `path` the field prefix (e.g. `criteria[3]`); the set's
    /// source and confirmation flag are the defaults.
    pub fn resolve(
        &self,
        origin: &str,
        path: &str,
        default_source: &str,
        default_confirmed: bool,
    ) -> Result<Criterion> {
        let f = |name: &str| format!("{path}.{name}");
        if self.name.trim().is_empty() {
            return Err(field_err(origin, f("name"), "must not be empty".into()));
        }
        let quantity = pick(&Quantity::ALL, &self.quantity, origin, f("quantity"))?;
        let statistic = pick(&Statistic::ALL, &self.statistic, origin, f("statistic"))?;
        let unit = pick(&Unit::ALL, &self.unit, origin, f("unit"))?;
        use Quantity as Q;
        use Statistic as S;
        use Unit as U;
        let (stats_ok, units_ok): (&[S], &[U]) = match quantity {
            Q::Roll | Q::Pitch => (&[S::Rms, S::SignificantAmplitude], &[U::Deg, U::Rad]),
            Q::VerticalAcceleration | Q::LateralAcceleration => {
                (&[S::Rms, S::SignificantAmplitude], &[U::G, U::Ms2])
            }
            Q::MiiRate => (&[S::Rate], &[U::PerMin, U::PerHour]),
            Q::Msi | Q::Slamming | Q::DeckWetness => {
                (&[S::Probability], &[U::Fraction, U::Percent])
            }
        };
        if !stats_ok.contains(&statistic) {
            let names: Vec<&str> = stats_ok.iter().map(|s| s.name()).collect();
            return Err(field_err(
                origin,
                f("statistic"),
                format!(
                    "\"{}\" does not apply to {}; expected {}",
                    statistic.name(),
                    quantity.name(),
                    names.join(" or ")
                ),
            ));
        }
        if !units_ok.contains(&unit) {
            let names: Vec<&str> = units_ok.iter().map(|u| u.name()).collect();
            return Err(field_err(
                origin,
                f("unit"),
                format!(
                    "\"{}\" is not a unit of {}; expected {}",
                    self.unit,
                    quantity.name(),
                    names.join(" or ")
                ),
            ));
        }
        let check_value = |v: f64, field: String| -> Result<f64> {
            if !(v.is_finite() && v > 0.0) {
                return Err(field_err(
                    origin,
                    field,
                    format!("{v}: expected a positive finite limit"),
                ));
            }
            let si = unit.to_si(v);
            if statistic == S::Probability && si > 1.0 {
                return Err(field_err(
                    origin,
                    field,
                    format!("{v} {}: a probability cannot exceed 1 (100%)", unit.name()),
                ));
            }
            Ok(v)
        };
        let limit = match (&self.limit, &self.limit_by_length_m) {
            (Some(v), None) => Limit::Value(check_value(*v, f("limit"))?),
            (None, Some(pts)) => {
                if pts.is_empty() {
                    return Err(field_err(
                        origin,
                        f("limit_by_length_m"),
                        "needs at least one [length_m, limit] point".into(),
                    ));
                }
                let mut out = Vec::with_capacity(pts.len());
                for (i, p) in pts.iter().enumerate() {
                    let fld = format!("{path}.limit_by_length_m[{i}]");
                    if !(p[0].is_finite() && p[0] > 0.0) {
                        return Err(field_err(
                            origin,
                            fld,
                            format!("length {}: expected a positive length in metres", p[0]),
                        ));
                    }
                    if let Some(&(prev, _)) = out.last()
                        && p[0] <= prev
                    {
                        return Err(field_err(
                            origin,
                            fld,
                            format!("length {} m does not increase from {prev} m", p[0]),
                        ));
                    }
                    out.push((p[0], check_value(p[1], fld)?));
                }
                Limit::ByLength(out)
            }
            (Some(_), Some(_)) => {
                return Err(field_err(
                    origin,
                    f("limit"),
                    "give either limit or limit_by_length_m, not both".into(),
                ));
            }
            (None, None) => {
                return Err(field_err(
                    origin,
                    f("limit"),
                    "missing: give limit (a number) or limit_by_length_m".into(),
                ));
            }
        };
        let names: Vec<String> = match &self.location {
            LocationSpec::One(s) => vec![s.clone()],
            LocationSpec::Many(v) => v.clone(),
        };
        if names.is_empty() || names.iter().any(|n| n.trim().is_empty()) {
            return Err(field_err(
                origin,
                f("location"),
                "expected \"any\", a station name or role, or a non-empty list of them".into(),
            ));
        }
        let location = if names.iter().any(|n| n.eq_ignore_ascii_case("any")) {
            Location::Any
        } else {
            Location::Stations(
                names
                    .iter()
                    .map(|n| n.trim().to_ascii_lowercase())
                    .collect(),
            )
        };
        let model = self.resolve_model(quantity, origin, path)?;
        let needs = model.map(|m| m.inputs().to_vec()).unwrap_or_default();
        Ok(Criterion {
            name: self.name.trim().to_string(),
            quantity,
            location,
            statistic,
            limit,
            unit,
            source: self
                .source
                .clone()
                .unwrap_or_else(|| default_source.to_string()),
            confirmed: self.confirmed.unwrap_or(default_confirmed),
            note: self.note.clone(),
            model,
            needs,
        })
    }

    /// The probability model of a slamming or deck wetness criterion, with
    /// `needs` checked against it; `None` (and no model fields) otherwise.
    fn resolve_model(
        &self,
        quantity: Quantity,
        origin: &str,
        path: &str,
    ) -> Result<Option<ProbabilityModel>> {
        let f = |name: &str| format!("{path}.{name}");
        let (expected, default) = match quantity {
            Quantity::Slamming => (
                "ochi_slamming",
                ProbabilityModel::OchiSlamming {
                    threshold_velocity_coefficient: OCHI_THRESHOLD_COEFFICIENT,
                },
            ),
            Quantity::DeckWetness => ("ochi_deck_wetness", ProbabilityModel::OchiDeckWetness),
            _ => {
                for (field, given) in [
                    ("model", self.model.is_some()),
                    ("needs", self.needs.is_some()),
                    (
                        "threshold_velocity_coefficient",
                        self.threshold_velocity_coefficient.is_some(),
                    ),
                ] {
                    if given {
                        return Err(field_err(
                            origin,
                            f(field),
                            format!(
                                "applies to slamming and deck_wetness only, not to {}",
                                quantity.name()
                            ),
                        ));
                    }
                }
                return Ok(None);
            }
        };
        let Some(model) = &self.model else {
            return Err(field_err(
                origin,
                f("model"),
                format!(
                    "missing: {} needs model = \"{expected}\" and needs = [{}]",
                    quantity.name(),
                    quote_names(default.inputs())
                ),
            ));
        };
        if !model.trim().eq_ignore_ascii_case(expected) {
            return Err(field_err(
                origin,
                f("model"),
                format!(
                    "unknown model \"{model}\" for {}; expected \"{expected}\"",
                    quantity.name()
                ),
            ));
        }
        let model = match default {
            ProbabilityModel::OchiSlamming { .. } => {
                let c = self
                    .threshold_velocity_coefficient
                    .unwrap_or(OCHI_THRESHOLD_COEFFICIENT);
                if !(c.is_finite() && c >= 0.0) {
                    return Err(field_err(
                        origin,
                        f("threshold_velocity_coefficient"),
                        format!("{c}: expected a non-negative number (Ochi: 0.093)"),
                    ));
                }
                ProbabilityModel::OchiSlamming {
                    threshold_velocity_coefficient: c,
                }
            }
            ProbabilityModel::OchiDeckWetness => {
                if self.threshold_velocity_coefficient.is_some() {
                    return Err(field_err(
                        origin,
                        f("threshold_velocity_coefficient"),
                        "applies to ochi_slamming only".into(),
                    ));
                }
                default
            }
        };
        let Some(needs) = &self.needs else {
            return Err(field_err(
                origin,
                f("needs"),
                format!(
                    "missing: model {} needs [{}]",
                    model.name(),
                    quote_names(model.inputs())
                ),
            ));
        };
        let mut given = Vec::with_capacity(needs.len());
        for (i, n) in needs.iter().enumerate() {
            given.push(pick(&Input::ALL, n, origin, format!("{path}.needs[{i}]"))?);
        }
        given.sort();
        given.dedup();
        if given != model.inputs() {
            return Err(field_err(
                origin,
                f("needs"),
                format!(
                    "model {} needs exactly [{}], the file lists [{}]",
                    model.name(),
                    quote_names(model.inputs()),
                    quote_names(&given)
                ),
            ));
        }
        Ok(Some(model))
    }
}

/// `"a", "b"` for messages.
fn quote_names(inputs: &[Input]) -> String {
    inputs
        .iter()
        .map(|i| format!("\"{}\"", i.name()))
        .collect::<Vec<_>>()
        .join(", ")
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSetHeader {
    name: String,
    #[serde(default)]
    title: Option<String>,
    source: String,
    #[serde(default)]
    edition: Option<String>,
    confirmed: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSet {
    set: RawSetHeader,
    #[serde(default)]
    criteria: Vec<CriterionSpec>,
}

/// A named set of criteria.
#[derive(Clone, Debug, PartialEq)]
pub struct CriteriaSet {
    /// Name (`stanag4154`, ...).
    pub name: String,
    /// Title.
    pub title: String,
    /// Source of the set.
    pub source: String,
    /// Edition, if recorded.
    pub edition: Option<String>,
    /// True when the whole set is checked against its source.
    pub confirmed: bool,
    /// Where it was loaded from (`builtin:NAME` or a path).
    pub origin: String,
    /// The criteria.
    pub criteria: Vec<Criterion>,
}

/// The ship data some limits depend on.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct ShipContext {
    /// Ship length (m; Lpp) for length-dependent limits.
    pub length_m: Option<f64>,
}

/// The statistics of one case (station, speed, heading, sea state) that
/// criteria are evaluated against. SI units; optional entries that are
/// `None` leave their criteria unevaluated (reported as missing), except
/// slamming and deck wetness: without a probability given here they are
/// computed from [`CaseStatistics::relative_motion`], and refused (an error)
/// when that or the point's draft or freeboard is missing.
#[derive(Copy, Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct CaseStatistics {
    /// Roll RMS (rad).
    pub roll_rms: f64,
    /// Pitch RMS (rad).
    pub pitch_rms: f64,
    /// Vertical acceleration RMS at the station (m/s^2).
    pub vertical_acc_rms: f64,
    /// Lateral acceleration RMS at the station (m/s^2).
    pub lateral_acc_rms: f64,
    /// Total MII rate at the station (per minute).
    pub mii_per_min: Option<f64>,
    /// Motion sickness incidence (percent).
    pub msi_percent: Option<f64>,
    /// Slamming probability (fraction) when computed elsewhere (e.g. counted
    /// in a record); `None`: computed by the criterion's model.
    pub slamming_probability: Option<f64>,
    /// Deck wetness probability (fraction) when computed elsewhere; `None`:
    /// computed by the criterion's model.
    pub deck_wetness_probability: Option<f64>,
    /// Relative vertical motion at the station point, with its draft and
    /// freeboard: what slamming and deck wetness criteria are computed from
    /// when the probabilities above are `None`.
    #[serde(default)]
    pub relative_motion: Option<RelativeMotion>,
}

impl CaseStatistics {
    /// The SI value of `statistic` of `quantity` (rad, m/s^2, per minute,
    /// fraction), or `None` if not available.
    pub fn value(&self, quantity: Quantity, statistic: Statistic) -> Option<f64> {
        let k = if statistic == Statistic::SignificantAmplitude {
            2.0
        } else {
            1.0
        };
        match quantity {
            Quantity::Roll => Some(k * self.roll_rms),
            Quantity::Pitch => Some(k * self.pitch_rms),
            Quantity::VerticalAcceleration => Some(k * self.vertical_acc_rms),
            Quantity::LateralAcceleration => Some(k * self.lateral_acc_rms),
            Quantity::MiiRate => self.mii_per_min,
            Quantity::Msi => self.msi_percent.map(|p| p / 100.0),
            Quantity::Slamming => self.slamming_probability,
            Quantity::DeckWetness => self.deck_wetness_probability,
        }
    }

    /// `Err` naming the first non-finite or negative field.
    pub fn validate(&self) -> Result<()> {
        use crate::error::non_negative as nn;
        nn("roll_rms", self.roll_rms)?;
        nn("pitch_rms", self.pitch_rms)?;
        nn("vertical_acc_rms", self.vertical_acc_rms)?;
        nn("lateral_acc_rms", self.lateral_acc_rms)?;
        for (n, v) in [
            ("mii_per_min", self.mii_per_min),
            ("msi_percent", self.msi_percent),
            ("slamming_probability", self.slamming_probability),
            ("deck_wetness_probability", self.deck_wetness_probability),
        ] {
            if let Some(v) = v {
                nn(n, v)?;
            }
        }
        if let Some(r) = &self.relative_motion {
            r.validate()?;
        }
        Ok(())
    }
}

/// The verdict of one criterion on one case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Criterion name.
    pub criterion: String,
    /// The case's value, in the criterion's unit.
    pub value: f64,
    /// The limit, in the criterion's unit.
    pub limit: f64,
    /// The unit of both.
    pub unit: String,
    /// `value / limit` (pass when `<= 1`).
    pub ratio: f64,
    /// True when the criterion is met.
    pub pass: bool,
}

/// All verdicts of a set on one case at one station.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Evaluation {
    /// Criteria that apply at the station and could be evaluated.
    pub verdicts: Vec<Verdict>,
    /// Criteria that apply but whose statistic the case does not have.
    pub missing: Vec<String>,
}

impl Evaluation {
    /// True when every evaluated criterion passes (missing ones do not fail).
    pub fn all_pass(&self) -> bool {
        self.verdicts.iter().all(|v| v.pass)
    }

    /// The verdict with the largest ratio (the limiting criterion).
    pub fn worst(&self) -> Option<&Verdict> {
        self.verdicts
            .iter()
            .max_by(|a, b| a.ratio.total_cmp(&b.ratio))
    }
}

impl CriteriaSet {
    /// Names of the built-in sets.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// A built-in set by name.
    pub fn builtin(name: &str) -> Result<Self> {
        let (n, text) = BUILTIN
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name.trim()))
            .ok_or_else(|| Error::UnknownCriteriaSet {
                name: name.to_string(),
                known: Self::builtin_names().join(", "),
            })?;
        Self::from_toml_str(text, &format!("builtin:{n}"))
    }

    /// Parse and validate a set from TOML text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self> {
        let raw: RawSet = toml::from_str(text).map_err(|e| Error::CriteriaParse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        if raw.set.name.trim().is_empty() {
            return Err(field_err(
                origin,
                "set.name".into(),
                "must not be empty".into(),
            ));
        }
        let mut criteria = Vec::with_capacity(raw.criteria.len());
        for (i, c) in raw.criteria.iter().enumerate() {
            criteria.push(c.resolve(
                origin,
                &format!("criteria[{i}]"),
                &raw.set.source,
                raw.set.confirmed,
            )?);
        }
        let set = Self {
            name: raw.set.name.trim().to_string(),
            title: raw.set.title.unwrap_or_default(),
            source: raw.set.source,
            edition: raw.set.edition,
            confirmed: raw.set.confirmed,
            origin: origin.to_string(),
            criteria,
        };
        set.check_unique_names()?;
        Ok(set)
    }

    /// Read a set from a TOML file (I/O at the edge).
    pub fn from_file(path: &Path) -> Result<Self> {
        // A criteria file is a few kB: refuse anything past 16 MB (and
        // devices) before reading it.
        let text = shipmotion::io::read_text_limited(path, 16 << 20).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// A built-in name, or else a file path (relative paths against
    /// `base_dir`, e.g. the study file's folder).
    pub fn load(spec: &str, base_dir: Option<&Path>) -> Result<Self> {
        let looks_like_file = spec.ends_with(".toml") || spec.contains('/') || spec.contains('\\');
        if !looks_like_file {
            return Self::builtin(spec);
        }
        let p = Path::new(spec);
        let full = match base_dir {
            Some(b) if p.is_relative() => b.join(p),
            _ => p.to_path_buf(),
        };
        Self::from_file(&full)
    }

    fn check_unique_names(&self) -> Result<()> {
        for (i, a) in self.criteria.iter().enumerate() {
            if let Some(j) = self.criteria[..i].iter().position(|b| b.name == a.name) {
                return Err(field_err(
                    &self.origin,
                    format!("criteria[{i}].name"),
                    format!("\"{}\" is already the name of criteria[{j}]", a.name),
                ));
            }
        }
        Ok(())
    }

    /// The set with user-defined criteria added (names must stay unique).
    pub fn with_extra(mut self, extra: Vec<Criterion>) -> Result<Self> {
        self.criteria.extend(extra);
        self.check_unique_names()?;
        Ok(self)
    }

    /// Check that every limit can be evaluated for this ship (a
    /// length-dependent limit needs the length): call once when resolving a
    /// study.
    pub fn check_context(&self, ship: &ShipContext) -> Result<()> {
        for (i, c) in self.criteria.iter().enumerate() {
            if c.needs.contains(&Input::Lpp) && ship.length_m.is_none() {
                return Err(field_err(
                    &self.origin,
                    format!("criteria[{i}].needs"),
                    format!(
                        "criterion \"{}\" needs the ship length Lpp, which the study does not give",
                        c.name
                    ),
                ));
            }
            if c.limit.at(ship.length_m).is_none() {
                return Err(field_err(
                    &self.origin,
                    format!("criteria[{i}].limit_by_length_m"),
                    format!(
                        "criterion \"{}\" depends on the ship length, which the study does not give",
                        c.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The study inputs (besides motion statistics) the criteria applying at
    /// the station (`name`, `roles`) need: `(criterion name, input)` pairs.
    pub fn required_inputs(&self, station: &str, roles: &[&str]) -> Vec<(String, Input)> {
        self.criteria
            .iter()
            .filter(|c| c.location.matches(station, roles))
            .flat_map(|c| c.needs.iter().map(|n| (c.name.clone(), *n)))
            .collect()
    }

    /// `Err` naming the first criterion applying at the station that needs an
    /// input not in `available` (call when resolving a study, before a sweep;
    /// [`Input::Lpp`] is also checked by [`CriteriaSet::check_context`]).
    pub fn check_station_inputs(
        &self,
        station: &str,
        roles: &[&str],
        available: &[Input],
    ) -> Result<()> {
        for (i, c) in self.criteria.iter().enumerate() {
            if !c.location.matches(station, roles) {
                continue;
            }
            if let Some(n) = c.needs.iter().find(|n| !available.contains(n)) {
                return Err(field_err(
                    &self.origin,
                    format!("criteria[{i}].needs"),
                    format!(
                        "criterion \"{}\" at station \"{station}\" needs {}, which the study does not give",
                        c.name,
                        describe_input(*n)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Locations of criteria that no station (by name or role) matches.
    pub fn unmatched_locations(&self, stations: &[(&str, &[&str])]) -> Vec<String> {
        let mut out = Vec::new();
        for c in &self.criteria {
            if let Location::Stations(names) = &c.location {
                let hit = stations
                    .iter()
                    .any(|(n, roles)| c.location.matches(n, roles));
                if !hit {
                    out.push(format!("{} ({})", c.name, names.join(", ")));
                }
            }
        }
        out
    }

    /// Evaluate every criterion that applies at the station (`name`, `roles`)
    /// against the case's statistics. Criteria whose limit cannot be fixed
    /// (length unknown) are an error; see [`CriteriaSet::check_context`].
    pub fn evaluate(
        &self,
        station: &str,
        roles: &[&str],
        stats: &CaseStatistics,
        ship: &ShipContext,
    ) -> Result<Evaluation> {
        stats.validate()?;
        let mut out = Evaluation::default();
        for (i, c) in self.criteria.iter().enumerate() {
            if !c.location.matches(station, roles) {
                continue;
            }
            let Some(limit) = c.limit.at(ship.length_m) else {
                return Err(field_err(
                    &self.origin,
                    format!("criteria[{i}].limit_by_length_m"),
                    format!("criterion \"{}\" needs the ship length", c.name),
                ));
            };
            let value = match c.model {
                Some(model) if stats.value(c.quantity, c.statistic).is_none() => {
                    let refuse = |n: Input| {
                        field_err(
                            &self.origin,
                            format!("criteria[{i}]"),
                            format!(
                                "criterion \"{}\" ({}) at station \"{station}\" needs {}, which {} not give",
                                c.name,
                                model.name(),
                                describe_input(n),
                                if n == Input::RelativeMotion {
                                    "the case statistics do"
                                } else {
                                    "the study does"
                                }
                            ),
                        )
                    };
                    let r = stats
                        .relative_motion
                        .ok_or_else(|| refuse(Input::RelativeMotion))?;
                    Some(match model {
                        ProbabilityModel::OchiSlamming {
                            threshold_velocity_coefficient,
                        } => {
                            let draft = r.draft_m.ok_or_else(|| refuse(Input::Draft))?;
                            let lpp = ship.length_m.ok_or_else(|| refuse(Input::Lpp))?;
                            let v = ochi_threshold_velocity(lpp, threshold_velocity_coefficient)?;
                            slamming_probability(r.m0, r.m2, draft, v)?
                        }
                        ProbabilityModel::OchiDeckWetness => {
                            let f = r.freeboard_m.ok_or_else(|| refuse(Input::Freeboard))?;
                            deck_wetness_probability(r.m0, f)?
                        }
                    })
                }
                _ => stats.value(c.quantity, c.statistic),
            };
            match value {
                None => out.missing.push(c.name.clone()),
                Some(si) => {
                    let value = c.unit.from_si(si);
                    let ratio = value / limit;
                    out.verdicts.push(Verdict {
                        criterion: c.name.clone(),
                        value,
                        limit,
                        unit: c.unit.name().to_string(),
                        ratio,
                        pass: ratio <= 1.0,
                    });
                }
            }
        }
        Ok(out)
    }
}

/// What an input is, for messages.
fn describe_input(n: Input) -> &'static str {
    match n {
        Input::RelativeMotion => {
            "the relative vertical motion at the station (relative_motion: m0, m2)"
        }
        Input::Draft => "the draft at the station point (relative_motion.draft_m)",
        Input::Freeboard => "the freeboard at the station point (relative_motion.freeboard_m)",
        Input::Lpp => "the ship length Lpp",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn every_builtin_set_loads_and_is_flagged_unconfirmed() {
        for name in CriteriaSet::builtin_names() {
            let s = CriteriaSet::builtin(name).unwrap();
            assert_eq!(s.name, name);
            assert!(!s.confirmed && s.criteria.iter().all(|c| !c.confirmed));
            assert!(!s.criteria.is_empty() && !s.source.is_empty());
        }
        let e = CriteriaSet::builtin("nordforsk").unwrap_err();
        assert!(e.to_string().contains("nordforsk-naval"), "{e}");
    }

    #[test]
    fn stanag_numbers_are_the_reference_ones() {
        let s = CriteriaSet::builtin("stanag4154").unwrap();
        let get = |n: &str| s.criteria.iter().find(|c| c.name == n).unwrap();
        assert_eq!(get("roll_rms").limit, Limit::Value(4.0));
        assert_eq!(get("pitch_rms").limit, Limit::Value(1.5));
        assert_eq!(get("vertical_acceleration_rms").limit, Limit::Value(0.2));
        assert_eq!(get("lateral_acceleration_rms").limit, Limit::Value(0.1));
        assert_eq!(get("msi").limit, Limit::Value(20.0));
        assert_eq!(get("mii_rate").limit, Limit::Value(1.0));
        let n = CriteriaSet::builtin("nordforsk-fast-small-craft").unwrap();
        let fp = n
            .criteria
            .iter()
            .find(|c| c.name == "vertical_acceleration_rms_fp")
            .unwrap();
        assert_eq!(fp.limit, Limit::Value(0.65));
        let t = CriteriaSet::builtin("nordforsk-task-intellectual-work").unwrap();
        let lat = t
            .criteria
            .iter()
            .find(|c| c.quantity == Quantity::LateralAcceleration)
            .unwrap();
        assert_eq!(lat.limit, Limit::Value(0.05));
    }

    #[test]
    fn length_dependent_limits_interpolate_linearly_and_clamp() {
        let s = CriteriaSet::builtin("nordforsk-merchant").unwrap();
        let fp = s
            .criteria
            .iter()
            .find(|c| c.name == "vertical_acceleration_rms_fp")
            .unwrap();
        let at = |l: f64| fp.limit.at(Some(l)).unwrap();
        assert_relative_eq!(at(50.0), 0.275);
        assert_relative_eq!(at(100.0), 0.275);
        assert_relative_eq!(
            at(215.0),
            0.275 + (0.05 - 0.275) * 115.0 / 230.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(at(330.0), 0.05);
        assert_relative_eq!(at(400.0), 0.05);
        let sl = s
            .criteria
            .iter()
            .find(|c| c.name == "slamming_probability")
            .unwrap();
        assert_relative_eq!(sl.limit.at(Some(200.0)).unwrap(), 0.02, epsilon = 1e-15);
        assert!(fp.limit.at(None).is_none());
        assert!(s.check_context(&ShipContext::default()).is_err());
        s.check_context(&ShipContext {
            length_m: Some(124.5),
        })
        .unwrap();
    }

    fn stats() -> CaseStatistics {
        CaseStatistics {
            roll_rms: 3.0_f64.to_radians(),
            pitch_rms: 2.0_f64.to_radians(),
            vertical_acc_rms: 0.1 * STANDARD_GRAVITY,
            lateral_acc_rms: 0.05 * STANDARD_GRAVITY,
            mii_per_min: Some(0.5),
            msi_percent: None,
            slamming_probability: None,
            deck_wetness_probability: None,
            relative_motion: None,
        }
    }

    #[test]
    fn evaluation_gives_ratios_verdicts_and_missing() {
        let s = CriteriaSet::builtin("stanag4154").unwrap();
        let ev = s
            .evaluate("midships", &[], &stats(), &ShipContext::default())
            .unwrap();
        let v = |n: &str| {
            ev.verdicts
                .iter()
                .find(|v| v.criterion == n)
                .unwrap()
                .clone()
        };
        assert_relative_eq!(v("roll_rms").ratio, 0.75, epsilon = 1e-12);
        assert!(v("roll_rms").pass);
        assert_relative_eq!(v("pitch_rms").ratio, 2.0 / 1.5, epsilon = 1e-12);
        assert!(!v("pitch_rms").pass);
        assert_relative_eq!(v("vertical_acceleration_rms").value, 0.1, epsilon = 1e-12);
        assert_relative_eq!(v("mii_rate").ratio, 0.5, epsilon = 1e-12);
        assert_eq!(ev.missing, vec!["msi".to_string()]);
        assert!(!ev.all_pass());
        assert_eq!(ev.worst().unwrap().criterion, "pitch_rms");
        // Location-bound criteria apply only at matching stations (name or role).
        let n = CriteriaSet::builtin("nordforsk-naval").unwrap();
        let mid = n
            .evaluate("midships", &[], &stats(), &ShipContext::default())
            .unwrap();
        assert_eq!(mid.verdicts.len(), 1); // roll only
        let br = n
            .evaluate("wheelhouse", &["Bridge"], &stats(), &ShipContext::default())
            .unwrap();
        assert_eq!(br.verdicts.len(), 3);
        let lat = br
            .verdicts
            .iter()
            .find(|v| v.criterion == "lateral_acceleration_rms_bridge")
            .unwrap();
        assert_relative_eq!(lat.ratio, 0.5, epsilon = 1e-12);
        let un = n.unmatched_locations(&[("midships", &[]), ("wheelhouse", &["bridge"])]);
        assert_eq!(un.len(), 3); // the three FP criteria
        // Significant amplitude is twice the RMS.
        let spec = CriterionSpec {
            name: "roll_sa".into(),
            quantity: "roll".into(),
            location: LocationSpec::One("any".into()),
            statistic: "significant_amplitude".into(),
            limit: Some(8.0),
            limit_by_length_m: None,
            unit: "deg".into(),
            source: None,
            confirmed: None,
            note: None,
            model: None,
            needs: None,
            threshold_velocity_coefficient: None,
        };
        let extra = spec
            .resolve("study.toml", "criteria.extra[0]", "user", true)
            .unwrap();
        let s2 = s.clone().with_extra(vec![extra.clone()]).unwrap();
        let ev = s2
            .evaluate("x", &[], &stats(), &ShipContext::default())
            .unwrap();
        let sa = ev
            .verdicts
            .iter()
            .find(|v| v.criterion == "roll_sa")
            .unwrap();
        assert_relative_eq!(sa.value, 6.0, epsilon = 1e-12);
        // Duplicate names are refused.
        let dup = s2.with_extra(vec![extra]).unwrap_err();
        assert!(dup.to_string().contains("already the name"), "{dup}");
    }

    fn bow_stats() -> CaseStatistics {
        CaseStatistics {
            relative_motion: Some(RelativeMotion {
                m0: 0.8 * 0.8,
                m2: 0.9 * 0.9,
                draft_m: Some(2.5),
                freeboard_m: Some(3.0),
            }),
            ..stats()
        }
    }

    #[test]
    fn slamming_and_deck_wetness_are_computed_from_relative_motion() {
        let s = CriteriaSet::builtin("nordforsk-merchant").unwrap();
        let ship = ShipContext {
            length_m: Some(150.0),
        };
        let ev = s.evaluate("fp", &[], &bow_stats(), &ship).unwrap();
        let v = |n: &str| {
            ev.verdicts
                .iter()
                .find(|v| v.criterion == n)
                .unwrap()
                .clone()
        };
        // v = 0.093 sqrt(9.80665 * 150) = 3.566883426396214 m/s;
        // exp(-(2.5^2/(2 0.64) + v^2/(2 0.81))) = 2.9423419610351407e-06.
        let slam = v("slamming_probability");
        assert_relative_eq!(slam.value, 2.942_341_961_035_140_7e-6, max_relative = 1e-12);
        // Limit 0.03 at 100 m to 0.01 at 300 m: 0.025 at 150 m.
        assert_relative_eq!(slam.limit, 0.025, epsilon = 1e-15);
        assert!(slam.pass);
        // exp(-3^2/(2 0.64)) = 8.838263069350515e-4.
        let wet = v("deck_wetness_probability");
        assert_relative_eq!(wet.value, 8.838_263_069_350_515e-4, max_relative = 1e-12);
        assert_relative_eq!(wet.ratio, wet.value / 0.05, max_relative = 1e-15);
        assert!(ev.missing.is_empty(), "{:?}", ev.missing);
        // A probability given by the caller is used as it is.
        let given = CaseStatistics {
            slamming_probability: Some(0.04),
            ..bow_stats()
        };
        let ev = s.evaluate("fp", &[], &given, &ship).unwrap();
        let slam = ev
            .verdicts
            .iter()
            .find(|v| v.criterion == "slamming_probability")
            .unwrap();
        assert_relative_eq!(slam.value, 0.04);
        assert!(!slam.pass);
        // The model and its inputs are recorded on the criterion.
        let c = s
            .criteria
            .iter()
            .find(|c| c.quantity == Quantity::Slamming)
            .unwrap();
        assert_eq!(
            c.needs,
            vec![Input::RelativeMotion, Input::Draft, Input::Lpp]
        );
        assert_eq!(
            c.model,
            Some(ProbabilityModel::OchiSlamming {
                threshold_velocity_coefficient: 0.093
            })
        );
    }

    #[test]
    fn slamming_without_its_inputs_is_refused_not_skipped() {
        let s = CriteriaSet::builtin("nordforsk-naval").unwrap();
        let ship = ShipContext {
            length_m: Some(120.0),
        };
        let refused = |st: &CaseStatistics, ship: &ShipContext| {
            s.evaluate("fp", &[], st, ship).unwrap_err().to_string()
        };
        let m = refused(&stats(), &ship);
        assert!(
            m.contains("slamming_probability")
                && m.contains("\"fp\"")
                && m.contains("relative vertical motion"),
            "{m}"
        );
        let no_draft = CaseStatistics {
            relative_motion: bow_stats()
                .relative_motion
                .map(|r| RelativeMotion { draft_m: None, ..r }),
            ..stats()
        };
        let m = refused(&no_draft, &ship);
        assert!(m.contains("draft_m") && m.contains("ochi_slamming"), "{m}");
        let no_freeboard = CaseStatistics {
            relative_motion: bow_stats().relative_motion.map(|r| RelativeMotion {
                freeboard_m: None,
                ..r
            }),
            ..stats()
        };
        let m = refused(&no_freeboard, &ship);
        assert!(
            m.contains("deck_wetness_probability") && m.contains("freeboard"),
            "{m}"
        );
        let m = refused(&bow_stats(), &ShipContext::default());
        assert!(m.contains("Lpp"), "{m}");
        // Where the criteria do not apply, nothing is needed.
        s.evaluate("midships", &[], &stats(), &ShipContext::default())
            .unwrap();
        // The same refusal before a sweep, from the set alone.
        let req = s.required_inputs("FP", &[]);
        assert_eq!(req.len(), 5, "{req:?}");
        assert!(s.required_inputs("midships", &[]).is_empty());
        let e = s
            .check_station_inputs(
                "fp",
                &[],
                &[Input::RelativeMotion, Input::Draft, Input::Lpp],
            )
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("deck_wetness_probability") && e.contains("freeboard"),
            "{e}"
        );
        s.check_station_inputs(
            "fp",
            &[],
            &[
                Input::RelativeMotion,
                Input::Draft,
                Input::Freeboard,
                Input::Lpp,
            ],
        )
        .unwrap();
        let e = s
            .check_context(&ShipContext::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("Lpp") && e.contains("slamming"), "{e}");
    }

    #[test]
    fn probability_models_are_checked_in_files() {
        let ok = r#"
[set]
name = "bow"
source = "test"
confirmed = true

[[criteria]]
name = "slam"
quantity = "slamming"
location = "fp"
statistic = "probability"
model = "ochi_slamming"
needs = ["lpp", "relative_motion", "draft"]
limit = 0.03
unit = "fraction"
"#;
        let s = CriteriaSet::from_toml_str(ok, "bow.toml").unwrap();
        assert_eq!(
            s.criteria[0].model,
            Some(ProbabilityModel::OchiSlamming {
                threshold_velocity_coefficient: OCHI_THRESHOLD_COEFFICIENT
            })
        );
        let cases = [
            (
                ok.replace("model = \"ochi_slamming\"\n", ""),
                "criteria[0].model",
                "missing",
            ),
            (
                ok.replace("\"ochi_slamming\"", "\"ochi\""),
                "criteria[0].model",
                "expected \"ochi_slamming\"",
            ),
            (
                ok.replace("needs = [\"lpp\", \"relative_motion\", \"draft\"]\n", ""),
                "criteria[0].needs",
                "missing",
            ),
            (
                ok.replace("\"draft\"]", "\"freeboard\"]"),
                "criteria[0].needs",
                "needs exactly",
            ),
            (
                ok.replace("\"draft\"]", "\"keel\"]"),
                "criteria[0].needs[2]",
                "unknown",
            ),
            (
                ok.replace(
                    "limit = 0.03",
                    "limit = 0.03\nthreshold_velocity_coefficient = -1",
                ),
                "criteria[0].threshold_velocity_coefficient",
                "non-negative",
            ),
            (
                ok.replace("\"slamming\"", "\"msi\""),
                "criteria[0].model",
                "slamming and deck_wetness only",
            ),
        ];
        for (text, field, what) in cases {
            let m = CriteriaSet::from_toml_str(&text, "bow.toml")
                .unwrap_err()
                .to_string();
            assert!(
                m.starts_with("bow.toml: ") && m.contains(field) && m.contains(what),
                "{m}"
            );
        }
    }

    #[test]
    fn user_files_report_file_and_field() {
        let ok = r#"
[set]
name = "mine"
source = "our trials"
confirmed = true

[[criteria]]
name = "mii"
quantity = "mii_rate"
location = ["flight_deck", "bridge"]
statistic = "rate"
limit = 30
unit = "per_hour"
"#;
        let s = CriteriaSet::from_toml_str(ok, "mine.toml").unwrap();
        assert!(s.criteria[0].confirmed);
        assert_eq!(s.criteria[0].source, "our trials");
        let ev = s
            .evaluate("flight_deck", &[], &stats(), &ShipContext::default())
            .unwrap();
        // 0.5 per minute = 30 per hour: ratio 1, passes (<=).
        assert_relative_eq!(ev.verdicts[0].ratio, 1.0, epsilon = 1e-12);
        assert!(ev.verdicts[0].pass);

        let cases = [
            (
                ok.replace("\"per_hour\"", "\"per_day\""),
                "criteria[0].unit",
            ),
            (ok.replace("\"rate\"", "\"rms\""), "criteria[0].statistic"),
            (
                ok.replace("quantity = \"mii_rate\"", "quantity = \"mii\""),
                "criteria[0].quantity",
            ),
            (ok.replace("limit = 30", "limit = -1"), "criteria[0].limit"),
            (ok.replace("limit = 30\n", ""), "criteria[0].limit"),
            (
                ok.replace("location = [\"flight_deck\", \"bridge\"]", "location = []"),
                "criteria[0].location",
            ),
        ];
        for (text, field) in cases {
            let e = CriteriaSet::from_toml_str(&text, "mine.toml").unwrap_err();
            let m = e.to_string();
            assert!(m.starts_with("mine.toml: ") && m.contains(field), "{m}");
        }
        // Misspelt key and wrong type: the parser's message with the file name.
        let e = CriteriaSet::from_toml_str(&ok.replace("statistic", "statistik"), "mine.toml")
            .unwrap_err();
        assert!(
            matches!(e, Error::CriteriaParse { .. }) && e.to_string().contains("mine.toml"),
            "{e}"
        );
        let e =
            CriteriaSet::from_toml_str(&ok.replace("limit = 30", "limit = \"30\""), "mine.toml")
                .unwrap_err();
        assert!(e.to_string().contains("line"), "{e}");
        // A probability above 100%.
        let p = ok
            .replace("\"mii_rate\"", "\"msi\"")
            .replace("\"rate\"", "\"probability\"")
            .replace("\"per_hour\"", "\"percent\"")
            .replace("limit = 30", "limit = 130");
        let e = CriteriaSet::from_toml_str(&p, "mine.toml").unwrap_err();
        assert!(e.to_string().contains("cannot exceed"), "{e}");
        // Decreasing lengths.
        let l = ok.replace(
            "limit = 30",
            "limit_by_length_m = [[200.0, 40.0], [100.0, 30.0]]",
        );
        let e = CriteriaSet::from_toml_str(&l, "mine.toml").unwrap_err();
        assert!(e.to_string().contains("limit_by_length_m[1]"), "{e}");
        // File loading errors name the path.
        let e = CriteriaSet::load("no/such/file.toml", None).unwrap_err();
        assert!(e.to_string().contains("no/such/file.toml"), "{e}");
    }

    #[test]
    fn load_from_a_file_on_disk() {
        let dir = std::env::temp_dir().join(format!("criteria-sets-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("set.toml");
        std::fs::write(&p, include_str!("../data/nordforsk-naval.toml")).unwrap();
        let s = CriteriaSet::load("set.toml", Some(&dir)).unwrap();
        assert_eq!(s.name, "nordforsk-naval");
        assert!(s.origin.ends_with("set.toml"));
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            CriteriaSet::load("stanag4154", None).unwrap().name,
            "stanag4154"
        );
    }
}
