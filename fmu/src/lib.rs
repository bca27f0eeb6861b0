//! `mii-fmu`: the mii co-simulation units ([`mii::cosim::Unit`]) as an FMI
//! 2.0 and 3.0 co-simulation shared library.
//!
//! One library serves every unit kind: `mii fmu` copies it into each FMU as
//! `binaries/<platform>/mii_<kind>.so` beside a model description and a
//! `resources/` folder holding the unit kind (`unit.txt`) and the case
//! (`case.toml`, with its motion file). On instantiation the library reads
//! them, builds the unit and checks that the model description's
//! instantiation token (GUID in FMI 2.0) is the one of that unit.
//!
//! Layout: [`instance`] is the safe part (the FMI state machine over a
//! unit, logging); [`ffi`] holds every `extern "C"` entry point and is the
//! only module allowed `unsafe` (the crate denies it elsewhere). Build with
//! `cargo build --release -p mii-fmu` (or `--workspace`); see docs/fmi.md.

#![deny(unsafe_code)]

#[allow(unsafe_code)]
pub mod ffi;
pub mod instance;
