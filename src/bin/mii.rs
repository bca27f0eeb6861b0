//! `mii`: one coupled run, ship-motion records, sea-state tables and sweeps.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = mii::cli::Cli::parse();
    match mii::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", mii::cli::sweep::report(&e));
            ExitCode::FAILURE
        }
    }
}
