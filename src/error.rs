//! The error type of the `mii` library (models, case and study configuration,
//! runs and the batch engine). The binaries wrap it in `anyhow`.

use std::path::PathBuf;

/// Everything that can go wrong in the `mii` library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A model parameter is invalid; `field` names it as in the case file.
    #[error("invalid {field}: {message}")]
    InvalidModel {
        /// The field, e.g. `stability.mass`.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A configuration file is invalid.
    #[error("{path}: {message}")]
    Config {
        /// The file.
        path: PathBuf,
        /// What was wrong (with the field or line) and what was expected.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A run produced a non-finite value (a quarantined case).
    #[error("non-finite {quantity} at t = {t} s")]
    NonFinite {
        /// What became non-finite.
        quantity: String,
        /// When, s.
        t: f64,
    },
    /// From the ship-motion crate.
    #[error(transparent)]
    Motion(#[from] shipmotion::Error),
    /// From the criteria crate.
    #[error(transparent)]
    Criteria(#[from] criteria::Error),
    /// From the reports crate.
    #[error(transparent)]
    Reports(#[from] reports::Error),
    /// A broken invariant of the batch engine (a bug, reported as an error
    /// instead of a panic).
    #[error("internal error in the sweep: {0}")]
    Internal(String),
    /// A co-simulation unit was used wrongly (unknown variable, a parameter
    /// set after initialization, deck-motion inputs for another step).
    #[error("{unit} unit: {message}")]
    Cosim {
        /// The unit (its kind or instance name).
        unit: String,
        /// What was wrong and what was expected.
        message: String,
    },
}

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An [`Error::Config`] about the file (or pseudo-file such as
    /// `--shard` or `builtin:default`) `path`.
    pub fn config(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::Config {
            path: path.into(),
            message: message.into(),
        }
    }

    /// An [`Error::Io`] on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    /// An [`Error::InvalidModel`].
    pub fn model(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidModel {
            field: field.into(),
            message: message.into(),
        }
    }
}
