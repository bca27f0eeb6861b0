//! Helpers shared by the tests of the workspace's crates; a dev-dependency
//! only, never used by library or binary code.
//!
//! - [`chromium`]: find a headless Chromium, dump the DOM of a page and take
//!   a screenshot of it, with the workspace's policy when the browser is
//!   missing (skip with a notice, or fail when `CI` is set);
//! - [`png`]: decode a PNG (a plot, a screenshot) to RGB pixels.
//!
//! Functions here panic on failure, with a message saying what failed: they
//! run inside tests, where a panic is the failure report.

pub mod chromium;
pub mod png;
