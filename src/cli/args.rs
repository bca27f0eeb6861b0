//! The command-line arguments of `mii` and `mii-sweep` (clap).

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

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
    /// Write a ship-motion file (docs/formats.md, "Motion file") for one seaway condition.
    Motion(MotionArgs),
    /// Print the STANAG 4194 / Bales sea-state table of an area.
    Seastates(SeastatesArgs),
    /// The batch engine over a study (same as `mii-sweep`).
    Sweep(SweepArgs),
    /// Join the parts of a sweep (`mii-sweep --shard K/N`) into the outputs of the whole study.
    Merge(MergeArgs),
    /// Speed-dependent RAOs from hull offsets by strip theory (docs/formats.md, "Hull file").
    Rao(RaoArgs),
    /// Tune a Graham person's MII thresholds against sea-trial observations (docs/formats.md, "Trials file").
    Calibrate(CalibrateArgs),
    /// Turn the seed's legacy psm3d.inp into a case file.
    ImportPsm3d(ImportArgs),
    /// Turn the seed's legacy grm3d.inp (the Graham block program) into a case file.
    ImportGrm3d(ImportGrm3dArgs),
    /// Turn a legacy depsm.inp (the coupled DEPSM environment) into a case file.
    ImportDepsm(ImportDepsmArgs),
    /// Export a model of a case as an FMI co-simulation unit (docs/fmi.md).
    Fmu(FmuArgs),
    /// The distributed real-time run (each unit its own process over Zenoh); runs the
    /// separate `mii-dist` executable (`mii dist --help`; docs/distributed.md).
    #[command(disable_help_flag = true)]
    Dist(ExternalArgs),
    /// The live browser viewer of a distributed run (`mii-dist view`; `mii view --help`).
    #[command(disable_help_flag = true)]
    View(ExternalArgs),
}

/// `mii fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The unit: graham, pendulum, slung, cart, link, motion, or `all` (every
    /// unit of the case, with system.json describing their connections).
    pub model: String,
    /// The case file whose fields are the units' parameters.
    #[arg(long)]
    pub case: PathBuf,
    /// Output folder for the .fmu files.
    #[arg(long)]
    pub out: PathBuf,
    /// FMI version: 3 (default), 2, or both.
    #[arg(long, default_value = "3")]
    pub fmi: String,
    /// The built mii-fmu library (default: $MII_FMU_LIB, then next to this
    /// executable, where `cargo build --release --workspace` puts it).
    #[arg(long)]
    pub lib: Option<PathBuf>,
}

/// The arguments of a subcommand handed over to `mii-dist`, unparsed.
#[derive(Debug, Args)]
pub struct ExternalArgs {
    /// Passed on as they are.
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    pub args: Vec<std::ffi::OsString>,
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
    #[arg(long, allow_negative_numbers = true, default_value_t = 60.0)]
    pub duration: f64,
    /// The case file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// `mii import-grm3d`.
#[derive(Debug, Args)]
pub struct ImportGrm3dArgs {
    /// The legacy input file.
    pub inp: PathBuf,
    /// Run duration, s (default: the file's start and end times).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// The case file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// `mii import-depsm`.
#[derive(Debug, Args)]
pub struct ImportDepsmArgs {
    /// The legacy input file (the model files it names are read beside it).
    pub inp: PathBuf,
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
    /// Replace the files an earlier run wrote in the output folder (any
    /// other file there is left alone).
    #[arg(long)]
    pub force: bool,
}

/// `mii calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The trials file (TOML).
    pub trials: PathBuf,
    /// Output folder (default: `calibration` beside the trials file).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace the files an earlier run wrote in the output folder.
    #[arg(long)]
    pub force: bool,
    /// No notices on stderr.
    #[arg(long, short)]
    pub quiet: bool,
    /// Print calibration.json on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also run this study (e.g. the default, published and tuned persons
    /// side by side) into OUT/study and report each person's operability.
    #[arg(long, value_name = "STUDY")]
    pub study: Option<PathBuf>,
}

/// `mii motion`.
#[derive(Debug, Args)]
pub struct MotionArgs {
    /// The study file whose ship and sea are used (`builtin:default` or omitted: the built-in study).
    pub study: Option<PathBuf>,
    /// Sea state number of the study's area.
    #[arg(long, allow_negative_numbers = true)]
    pub sea_state: u32,
    /// Wave heading, deg (180 = head seas, 90 = beam seas from starboard).
    #[arg(long, allow_negative_numbers = true)]
    pub heading_deg: f64,
    /// Ship speed, kn.
    #[arg(long, allow_negative_numbers = true)]
    pub speed_kn: f64,
    /// Random-phase seed.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
    /// Write the motion of this station's point instead of G.
    #[arg(long)]
    pub station: Option<String>,
    /// Record length, s (default: the study's record_s).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Time step, s (default: the study's dt).
    #[arg(long, allow_negative_numbers = true)]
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
    #[arg(long, allow_negative_numbers = true)]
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
    /// Replace the files an earlier sweep wrote in the output folder (any
    /// other file there is left alone), and run even when the study
    /// exceeds its case limit.
    #[arg(long)]
    pub force: bool,
    /// Run only shard K of N (`K/N`, 1-based) of the case matrix: writes a
    /// part (its condition records and part.json) for `mii merge`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Continue the interrupted run (killed, or stopped by an error) of the
    /// same study and shard in the output folder from its checkpoints;
    /// starts afresh when there is none.
    #[arg(long)]
    pub resume: bool,
}

/// `mii merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The part folders (outputs of `mii-sweep --shard K/N`, all N of one study).
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output folder of the merged outputs.
    #[arg(long)]
    pub out: PathBuf,
    /// The study file, when it is no longer where the parts were run (its
    /// digest must still be that of the parts).
    #[arg(long)]
    pub study: Option<PathBuf>,
    /// Replace the files an earlier sweep or merge wrote in the output folder.
    #[arg(long)]
    pub force: bool,
    /// No progress or notices on stderr.
    #[arg(long, short)]
    pub quiet: bool,
    /// Print summary.json on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `mii rao`.
#[derive(Debug, Args)]
pub struct RaoArgs {
    /// The hull file (TOML; docs/formats.md, "Hull file (`mii rao`)").
    pub hull: PathBuf,
    /// Output folder: raos.csv, section-coefficients.csv, summary.json, plots/.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace the files an earlier run wrote in the output folder (any
    /// other file there is left alone).
    #[arg(long)]
    pub force: bool,
    /// No notices on stderr.
    #[arg(long, short)]
    pub quiet: bool,
    /// Print summary.json on stdout.
    #[arg(long)]
    pub json: bool,
}
