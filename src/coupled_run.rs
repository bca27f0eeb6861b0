//! `mii run` for the dynamic models: the pendulum person, loads and links.

use crate::case::Case;
use crate::error::{Error, Result};
use crate::output::OutputDir;
use crate::run::Progress;
use shipmotion::motion::MotionSource;

/// Run a case with a dynamic person, a load or a link.
pub fn run_coupled(
    case: &Case,
    _source: &dyn MotionSource,
    _t0: f64,
    _n: usize,
    _dir: &OutputDir,
    _progress: &dyn Progress,
) -> Result<serde_json::Value> {
    Err(Error::Config {
        path: case.path.clone(),
        message: "WIP".into(),
    })
}
