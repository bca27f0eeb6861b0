//! `mii`: motion-induced interruptions of a ship's crew.
//!
//! Layers, each using only those above it:
//! [`models`] (the person and load kernels, one stepping interface) <-
//! [`spec`] (person, load and link tables to model configurations) <-
//! [`case`] and [`study`] (the input files, validated) <- [`seaway`] (ship
//! motion of a study's conditions) and [`detect`] (reaction -> indices ->
//! events) <- [`run`] (`mii run`) and [`sweep`] (the batch engine of
//! `mii-sweep`) and [`cosim`] (the models as co-simulation units, packed as
//! FMUs by [`fmi`]) <-
//! [`cli`] (the command line; the only module that knows clap, anyhow and
//! indicatif). [`outdir`] writes output folders;
//! [`import`] reads the source report's legacy input files.

pub mod calibrate;
pub mod case;
pub mod cli;
pub mod cosim;
pub mod detect;
pub mod error;
pub mod fmi;
pub mod hull;
pub mod import;
pub mod models;
pub mod outdir;
pub mod run;
pub mod seaway;
pub mod spec;
pub mod study;
pub mod sweep;

pub use error::{Error, Result};
