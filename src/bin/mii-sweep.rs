//! `mii-sweep`: the batch engine over a study's case matrix.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = mii::cli::SweepArgs::parse();
    match mii::cli::sweep(args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", mii::cli::sweep::report(&e));
            ExitCode::FAILURE
        }
    }
}
