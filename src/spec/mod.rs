//! Input tables to model configurations, shared by the case file (`mii run`)
//! and the study file (`mii-sweep`): the person (`[stability]`, a study's
//! `[[persons]]`), the load (`[load]`, `[[loads]]`) and the link between
//! them. [`raw`] holds the tables as written; [`person`] and [`load`]
//! validate them into the plain-data configurations of [`crate::models`],
//! in SI units, with every field named in its error. [`Defaults`] records
//! the value of every field a user left out, so that the outputs can say
//! what was assumed.

pub mod check;
pub mod load;
pub mod person;
pub mod raw;

pub use check::{MAX_INPUT_BYTES, explain_toml_error, finite, finite_positive, read_input};

/// Knots to m/s.
pub const KNOT: f64 = shipmotion::kinematics::KNOT;

/// The toolkit's gravitational acceleration, m/s^2: standard gravity (ISO
/// 80000-3), the one default of every model and of the wave dispersion
/// relation. Case and study files may set their own per model (`gravity`);
/// the seed report used 9.81.
pub const DEFAULT_GRAVITY: f64 = shipmotion::kinematics::STANDARD_GRAVITY;

/// One default applied to a field the user did not set.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DefaultUsed {
    /// The field as named in the input file (e.g. `persons[crew].mass`).
    pub field: String,
    /// The value used, as text in the field's own unit.
    pub value: String,
}

/// The defaults applied while resolving one input file, in the order met.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
#[serde(transparent)]
pub struct Defaults(pub Vec<DefaultUsed>);

impl Defaults {
    /// Record that `field` took `value` by default.
    pub fn note(&mut self, field: impl Into<String>, value: impl std::fmt::Display) {
        self.0.push(DefaultUsed {
            field: field.into(),
            value: value.to_string(),
        });
    }

    /// `given` if set, else `default` (recorded for `field`).
    pub fn or<T: std::fmt::Debug + Clone>(
        &mut self,
        given: Option<T>,
        field: impl Into<String>,
        default: T,
    ) -> T {
        match given {
            Some(v) => v,
            None => {
                let text = format!("{default:?}");
                self.note(field, text.trim_matches('"'));
                default
            }
        }
    }

    /// Every recorded default as a JSON object `{field: value}`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::Value::Object(
            self.0
                .iter()
                .map(|d| (d.field.clone(), serde_json::Value::String(d.value.clone())))
                .collect(),
        )
    }

    /// Appends the defaults of another resolver.
    pub fn extend(&mut self, other: Defaults) {
        self.0.extend(other.0);
    }
}
