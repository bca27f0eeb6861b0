//! The command-line front end shared by the `mii` and `mii-sweep` binaries:
//! argument parsing (clap, [`args`]), progress on stderr ([`progress`]),
//! exit codes. Errors here are `anyhow` (this is the application edge);
//! everything below is typed. The only module that knows clap, anyhow and
//! indicatif.

pub mod args;
pub mod external;
pub mod merge;
pub mod progress;
pub mod sweep;

pub use args::{
    CalibrateArgs, Cli, Command, FmuArgs, ImportArgs, ImportDepsmArgs, ImportGrm3dArgs, MergeArgs,
    MotionArgs, RaoArgs, RunArgs, SeastatesArgs, SweepArgs,
};
pub use sweep::sweep;

use anyhow::Result;
use std::process::ExitCode;

/// Dispatch a parsed `mii` command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run(a) => run_case(a),
        Command::Motion(a) => motion(a),
        Command::Seastates(a) => seastates(a),
        Command::Sweep(a) => sweep(a),
        Command::Merge(a) => merge::merge(a),
        Command::Calibrate(a) => calibrate(a),
        Command::Rao(a) => rao(a),
        Command::ImportPsm3d(a) => {
            let text = crate::import::case_from_psm3d(&a.inp, a.motion.as_deref(), a.duration)?;
            write_case(&a.out, &text)
        }
        Command::ImportGrm3d(a) => {
            let text = crate::import::case_from_grm3d(&a.inp, a.duration)?;
            write_case(&a.out, &text)
        }
        Command::ImportDepsm(a) => {
            let text = crate::import::case_from_depsm(&a.inp)?;
            write_case(&a.out, &text)
        }
        Command::Fmu(a) => fmu(a),
        Command::Dist(a) => external::mii_dist(None, &a.args),
        Command::View(a) => external::mii_dist(Some("view"), &a.args),
    }
}

/// `mii fmu`: one FMU per unit and FMI version, and `system.json` for `all`.
fn fmu(a: FmuArgs) -> Result<ExitCode> {
    use crate::fmi::FmiVersion;
    let versions = match a.fmi.as_str() {
        "3" | "3.0" => vec![FmiVersion::V3],
        "2" | "2.0" => vec![FmiVersion::V2],
        "both" => vec![FmiVersion::V3, FmiVersion::V2],
        other => anyhow::bail!("--fmi {other:?}: expected 3, 2 or both"),
    };
    let library = crate::fmi::find_library(a.lib.as_deref())?;
    let case = crate::case::Case::load(&a.case)?;
    let units = crate::cosim::master::case_units(&case);
    let kinds: Vec<_> = if a.model == "all" {
        units.iter().map(|(_, k)| *k).collect()
    } else {
        vec![crate::cosim::UnitKind::from_name(&a.model)?]
    };
    let mut written = Vec::new();
    for kind in &kinds {
        for v in &versions {
            let e = crate::fmi::export(*kind, &a.case, &a.out, *v, &library)?;
            eprintln!("wrote {}", e.path.display());
            written.push(e);
        }
    }
    if a.model == "all" {
        let path = a.out.join("system.json");
        let text = crate::fmi::system_json(&case, &a.case)?;
        crate::outdir::write_atomic(&path, text.as_bytes())?;
        eprintln!("wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Write an imported case file (refusing to replace an existing file).
fn write_case(out: &std::path::Path, text: &str) -> Result<ExitCode> {
    if out.exists() {
        anyhow::bail!(
            "{}: exists: the importer never replaces a file; choose another name",
            out.display()
        );
    }
    crate::outdir::write_atomic(out, text.as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

fn rao(a: RaoArgs) -> Result<ExitCode> {
    let outcome = crate::hull::rao(&a.hull, &a.out, a.force)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.summary)?);
    }
    if !a.quiet {
        for n in &outcome.notices {
            eprintln!("notice: {n}");
        }
        if let Some(note) = outcome.summary["mass"]["note"].as_str() {
            eprintln!("{note}");
        }
        eprintln!("wrote {}", outcome.output.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn calibrate(a: CalibrateArgs) -> Result<ExitCode> {
    let outcome =
        crate::calibrate::calibrate(&a.trials, a.out.as_deref(), a.force, a.study.as_deref())?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.summary)?);
    }
    if !a.quiet {
        for p in outcome.summary["comparison"]["persons"]
            .as_array()
            .into_iter()
            .flatten()
        {
            eprintln!(
                "{}: operability index {}",
                p["person"].as_str().unwrap_or("?"),
                p["operability_index_percent"]
                    .as_f64()
                    .map_or("n/a".into(), |v| format!("{v:.1} %"))
            );
        }
        eprintln!("wrote {}", outcome.output.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn run_case(a: RunArgs) -> Result<ExitCode> {
    let case = crate::case::Case::load(&a.case)?;
    let pb = progress::bar(1000, a.quiet);
    let outcome = crate::run::run_case(
        &case,
        a.out.as_deref(),
        a.force,
        &progress::BarProgress(pb.clone()),
    );
    pb.finish_and_clear();
    let outcome = outcome?;
    if !a.quiet {
        for n in &outcome.notices {
            eprintln!("notice: {n}");
        }
        eprintln!("wrote {}", outcome.output.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn motion(a: MotionArgs) -> Result<ExitCode> {
    let record = crate::seaway::motion_record(&crate::seaway::MotionRequest {
        condition: crate::seaway::GenerateRequest {
            study: a.study.as_deref(),
            sea_state: a.sea_state,
            heading_deg: a.heading_deg,
            speed_kn: a.speed_kn,
            seed: a.seed,
        },
        station: a.station.as_deref(),
        duration: a.duration,
        dt: a.dt,
    })?;
    shipmotion::motion::file::write_motion_file(
        &a.out,
        &record,
        shipmotion::motion::file::AngleUnits::Rad,
    )?;
    Ok(ExitCode::SUCCESS)
}

fn seastates(a: SeastatesArgs) -> Result<ExitCode> {
    let text = crate::seaway::seastate_table(&a.area, a.json)?;
    print!("{text}");
    Ok(ExitCode::SUCCESS)
}
