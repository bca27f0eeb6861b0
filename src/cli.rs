//! The command-line front end shared by the `mii` and `mii-sweep` binaries:
//! argument parsing (clap), progress on stderr, exit codes. Errors here are
//! `anyhow` (this is the application edge); everything below is typed.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;

/// `mii`: motion-induced interruptions of a ship's crew.
#[derive(Debug, Parser)]
#[command(name = "mii", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands of `mii`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// One coupled run of a case file: timeseries.csv, events.csv, summary.json.
    Run(RunArgs),
    /// Write a ship-motion file (DESIGN.md format) for one seaway condition.
    Motion(MotionArgs),
    /// Print the STANAG 4194 / Bales sea-state table of an area.
    Seastates(SeastatesArgs),
    /// The batch engine over a study (same as `mii-sweep`).
    Sweep(SweepArgs),
    /// Turn the seed's legacy psm3d.inp into a case file.
    ImportPsm3d(ImportArgs),
}

/// `mii import-psm3d`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The legacy input file.
    pub inp: PathBuf,
    /// A motion file for the case (default: a generated seaway, SS4 of the built-in study).
    #[arg(long)]
    pub motion: Option<PathBuf>,
    /// Run duration, s.
    #[arg(long, default_value_t = 60.0)]
    pub duration: f64,
    /// The case file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// `mii run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Output folder (overrides `[run] output`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress or notices on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `mii motion`.
#[derive(Debug, Args)]
pub struct MotionArgs {
    /// The study file whose ship and sea are used (`builtin:default` or omitted: the built-in study).
    pub study: Option<PathBuf>,
    /// Sea state number of the study's area.
    #[arg(long)]
    pub sea_state: u32,
    /// Wave heading, deg (180 = head seas, 90 = beam seas from starboard).
    #[arg(long)]
    pub heading_deg: f64,
    /// Ship speed, kn.
    #[arg(long)]
    pub speed_kn: f64,
    /// Random-phase seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the motion of this station's point instead of G.
    #[arg(long)]
    pub station: Option<String>,
    /// Record length, s (default: the study's record_s).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Time step, s (default: the study's dt).
    #[arg(long)]
    pub dt: Option<f64>,
    /// The file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// `mii seastates`.
#[derive(Debug, Args)]
pub struct SeastatesArgs {
    /// `north-atlantic` (default) or `north-pacific`.
    #[arg(long, default_value = "north-atlantic")]
    pub area: String,
    /// JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `mii-sweep` / `mii sweep`.
#[derive(Debug, Parser)]
#[command(
    name = "mii-sweep",
    version,
    about = "MII rates, criteria and operability over a study's case matrix"
)]
pub struct SweepArgs {
    /// The study file (TOML); omitted: the built-in default study.
    pub study: Option<PathBuf>,
    /// Output folder (overrides `[output] dir`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print the case count and estimated time and memory, run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Run even when the study exceeds its case limit.
    #[arg(long)]
    pub force: bool,
    /// Run only shard K of N (`K/N`, 1-based) of the case matrix.
    #[arg(long)]
    pub shard: Option<String>,
}

/// Dispatch a parsed `mii` command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run(a) => run_case(a),
        Command::Motion(a) => motion(a),
        Command::Seastates(a) => seastates(a),
        Command::Sweep(a) => sweep(a),
        Command::ImportPsm3d(a) => {
            let text =
                crate::legacy_case::case_from_psm3d(&a.inp, a.motion.as_deref(), a.duration)?;
            crate::output::write_atomic(&a.out, text.as_bytes())?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// A progress bar on stderr (hidden when quiet or not a terminal).
pub fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% elapsed {elapsed} left {eta} {msg}")
            .expect("static template"),
    );
    pb
}

struct BarProgress(ProgressBar);

impl crate::run::Progress for BarProgress {
    fn update(&self, fraction: f64) {
        self.0.set_position((fraction * 1000.0).round() as u64);
    }
}

fn run_case(a: RunArgs) -> Result<ExitCode> {
    let case = crate::case::Case::load(&a.case)?;
    let pb = progress_bar(1000, a.quiet);
    let outcome = crate::run::run_case(&case, a.out.as_deref(), &BarProgress(pb.clone()));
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
    crate::seaway::write_motion_command(&a)?;
    Ok(ExitCode::SUCCESS)
}

fn seastates(a: SeastatesArgs) -> Result<ExitCode> {
    let text = crate::seaway::seastate_table(&a.area, a.json)?;
    print!("{text}");
    Ok(ExitCode::SUCCESS)
}

/// Run `mii-sweep`.
pub fn sweep(a: SweepArgs) -> Result<ExitCode> {
    crate::sweep::cli_sweep(&a).context("sweep failed")
}
