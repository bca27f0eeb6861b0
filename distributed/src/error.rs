//! Errors of the distributed run.

use crate::keys::Role;
use crate::net::NetError;
use crate::wire::WireError;

/// What can go wrong in a distributed run.
#[derive(Debug, thiserror::Error)]
pub enum DistError {
    /// The case, a model or an output file (from the `mii` library).
    #[error(transparent)]
    Mii(#[from] mii::error::Error),
    /// The middleware.
    #[error(transparent)]
    Net(#[from] NetError),
    /// A payload that could not be read.
    #[error("{from}: {source}")]
    Wire {
        /// Where it came from (a key).
        from: String,
        /// What was wrong.
        source: WireError,
    },
    /// The case cannot be run distributed as written.
    #[error("{path}: {message}")]
    Unsupported {
        /// The case file.
        path: String,
        /// Why, and what to change.
        message: String,
    },
    /// Two units claim one role.
    #[error(
        "two units claim the role '{role}' in session '{session}' (Zenoh ids {ids}): stop one of them; a role is a unit's name and must be unique"
    )]
    Duplicate {
        /// The role.
        role: Role,
        /// The session.
        session: String,
        /// Their Zenoh ids.
        ids: String,
    },
    /// A unit speaks another version of the data model.
    #[error(
        "unit '{role}' ({host}, pid {pid}, mii {mii_version}) speaks data model {found}; this build speaks data model {ours}: run the same mii version on every machine"
    )]
    Version {
        /// The role.
        role: Role,
        /// Its version.
        found: u16,
        /// Ours.
        ours: u16,
        /// Its host.
        host: String,
        /// Its process id.
        pid: u32,
        /// Its mii version.
        mii_version: String,
    },
    /// A unit loaded another case file.
    #[error(
        "unit '{role}' ({host}) loaded a different case file (SHA-256 {theirs}, the coordinator's is {ours}): give every unit the same case file"
    )]
    CaseMismatch {
        /// The role.
        role: Role,
        /// Its host.
        host: String,
        /// Its digest.
        theirs: String,
        /// Ours.
        ours: String,
    },
    /// Units did not all show up in time.
    #[error(
        "session '{session}': waited {waited_s} s for the units; missing: {missing} (start them with `mii dist unit ROLE --case ... --session {session}`)"
    )]
    Missing {
        /// The session.
        session: String,
        /// How long.
        waited_s: f64,
        /// The roles missing.
        missing: String,
    },
    /// A unit refused the run or failed during it.
    #[error("unit '{role}': {message}")]
    Unit {
        /// The role.
        role: Role,
        /// Its message.
        message: String,
    },
    /// The coordinator of the session went away (seen by a unit).
    #[error("the coordinator of session '{session}' disappeared; this unit stops")]
    CoordinatorLost {
        /// The session.
        session: String,
    },
    /// Another unit of the same role is already running (seen by a unit).
    #[error(
        "a unit named '{role}' is already running in session '{session}' (Zenoh id {id}): this one exits without joining; stop the other one or use another --session"
    )]
    AlreadyRunning {
        /// The role.
        role: Role,
        /// The session.
        session: String,
        /// The other unit's Zenoh id.
        id: String,
    },
}

/// Results of the distributed run.
pub type Result<T> = std::result::Result<T, DistError>;

/// A wire error with the key it came from.
pub fn wire(from: &str) -> impl FnOnce(WireError) -> DistError + '_ {
    move |source| DistError::Wire {
        from: from.to_string(),
        source,
    }
}
