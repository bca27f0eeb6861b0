//! Strip theory: speed-dependent RAOs from hull offsets.
//!
//! - [`hull`]: half-section offsets, validation, hydrostatics, mass check.

pub mod expint;
pub mod frank;
pub mod hull;
pub mod ikeda;
pub mod sections;
pub mod stf;
