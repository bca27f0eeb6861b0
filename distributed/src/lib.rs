//! The distributed real-time run of `mii` cases (the source report's VFD-RT,
//! in its modern form): each unit of a case (the motion provider, the
//! person, the load, the link) runs as its own process, on one machine or
//! several, connected through the Zenoh middleware; a coordinator releases
//! the steps, paced in real time or as fast as possible, and records the
//! run as `mii run` does; `mii view` shows it live in a browser.
//!
//! This crate is a separate workspace member so that the `mii` binary and
//! `mii-sweep` never compile the middleware: `mii dist ...` and `mii view`
//! hand over to the `mii-dist` executable built from here.
//!
//! * [`keys`]: the roles and key expressions (the data model's names).
//! * [`wire`]: the payload layouts (units, frames, the version header).
//! * [`net`]: the Zenoh session and the inbox of each process.
//! * [`pacing`]: the real-time clock and the lateness statistics.
//! * [`coordinator`]: `mii dist run`.
//! * [`unit`](mod@unit): `mii dist unit ROLE`.
//! * [`view`], [`viewer`]: what viewers are sent, and `mii view`.
//!
//! docs/distributed.md is the user's guide.

pub mod coordinator;
pub mod error;
pub mod keys;
pub mod net;
pub mod pacing;
pub mod unit;
pub mod view;
pub mod viewer;
pub mod wire;

pub use error::{DistError, Result};
