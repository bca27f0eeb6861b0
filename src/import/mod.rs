//! Legacy inputs of the source report's programs, read into this toolkit's
//! configurations: [`psm3d`] parses the PSM3D input file `psm3d.inp`,
//! [`grm3d`] the Graham block program's `grm3d.inp`, and [`depsm`] the
//! coupled environment's `depsm.inp` (a layout inferred from the report's
//! description); [`fortran`] is their shared record reader, and [`case`]
//! writes a case file from each.

pub mod case;
pub mod depsm;
pub mod fortran;
pub mod grm3d;
pub mod psm3d;

pub use case::{case_from_depsm, case_from_grm3d, case_from_psm3d};
