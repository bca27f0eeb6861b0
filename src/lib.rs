//! `mii`: motion-induced interruptions of a ship's crew.
//!
//! The postural and load models ([`models`]); the case file of one coupled
//! run ([`case`]) and its execution ([`run`]); the study ([`study`]) and the
//! batch engine ([`sweep`]) behind `mii-sweep`; the glue to the ship-motion
//! crate ([`seaway`]); output folders ([`output`]); the command line ([`cli`]).

pub mod case;
pub mod cli;
pub mod coupled_run;
pub mod error;
pub mod legacy_case;
pub mod models;
pub mod output;
pub mod run;
pub mod seaway;
pub mod seaway_rao;
pub mod study;
pub mod sweep;

pub use error::{Error, Result};
