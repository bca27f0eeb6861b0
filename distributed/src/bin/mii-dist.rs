//! `mii-dist` (also reached as `mii dist ...` and `mii view`): the
//! distributed real-time run of a case, each unit its own process over
//! Zenoh (docs/distributed.md).

use clap::{Args, Parser, Subcommand};
use mii_dist::coordinator::{self, EndedBy, OnLoss, RunOptions};
use mii_dist::keys::{DATA_MODEL_VERSION, Role};
use mii_dist::net::NetOptions;
use mii_dist::unit::{self, UnitOptions};
use mii_dist::viewer::{self, ViewOptions};
use mii_dist::wire::Command as Cmd;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

/// The distributed run: units as separate processes over Zenoh, a
/// coordinator pacing them, and a live browser viewer.
#[derive(Debug, Parser)]
#[command(name = "mii dist", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Coordinate a run: find the case's units, release the steps, write the output folder.
    Run(RunArgs),
    /// Run one unit of a case (motion, person, load or link).
    Unit(UnitArgs),
    /// Serve the live viewer page of a session.
    View(ViewArgs),
    /// Send start, pause, resume or stop to a session's coordinator.
    Ctl(CtlArgs),
    /// Run a case on this machine: every unit as its own child process, and the coordinator.
    Local(LocalArgs),
}

/// How a process joins the network.
#[derive(Debug, Args, Clone)]
struct Net {
    /// A Zenoh endpoint to listen on (repeatable), e.g. tcp/0.0.0.0:7447.
    #[arg(long)]
    listen: Vec<String>,
    /// A Zenoh endpoint to connect to (repeatable), e.g. tcp/192.0.2.7:7447.
    #[arg(long)]
    connect: Vec<String>,
    /// Do not use multicast scouting (meet only through --listen/--connect).
    #[arg(long)]
    no_multicast: bool,
}

impl Net {
    fn options(&self) -> NetOptions {
        NetOptions {
            listen: self.listen.clone(),
            connect: self.connect.clone(),
            no_multicast: self.no_multicast,
        }
    }
}

#[derive(Debug, Args)]
struct RunArgs {
    /// The case file (every unit must load the same file).
    case: PathBuf,
    /// Output folder (default: the case's [run] output).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace an earlier output of mii in the folder.
    #[arg(long)]
    force: bool,
    /// The session: units and viewers of this name take part.
    #[arg(long, default_value = "mii")]
    session: String,
    /// "fast" (as fast as the units answer), "realtime" (1/dt steps a second) or a rate in Hz.
    #[arg(long, default_value = "realtime")]
    pace: String,
    /// When a unit disappears: "stop" (end now, keep the rows written) or "hold" (wait for `ctl stop`).
    #[arg(long, default_value = "stop", value_parser = ["stop", "hold"])]
    on_loss: String,
    /// Seconds to wait for every unit to appear.
    #[arg(long, default_value_t = 60.0)]
    wait_units: f64,
    /// Seconds a step may take before the run fails, naming the late unit.
    #[arg(long, default_value_t = 10.0)]
    step_timeout: f64,
    /// Once every unit is ready, wait for `ctl start` (or the viewer's Start button).
    #[arg(long)]
    wait_start: bool,
    #[command(flatten)]
    net: Net,
}

#[derive(Debug, Args)]
struct UnitArgs {
    /// The role: motion, person, load or link.
    role: String,
    /// The case file.
    #[arg(long)]
    case: PathBuf,
    /// The session.
    #[arg(long, default_value = "mii")]
    session: String,
    /// Seconds to wait for the coordinator.
    #[arg(long, default_value_t = 120.0)]
    wait: f64,
    /// The data-model version to claim (for testing the version check).
    #[arg(long, hide = true, default_value_t = DATA_MODEL_VERSION)]
    data_model: u16,
    #[command(flatten)]
    net: Net,
}

#[derive(Debug, Args)]
struct ViewArgs {
    /// The session.
    #[arg(long, default_value = "mii")]
    session: String,
    /// Address to serve the page on.
    #[arg(long, default_value = "127.0.0.1:8080")]
    bind: String,
    #[command(flatten)]
    net: Net,
}

#[derive(Debug, Args)]
struct CtlArgs {
    /// start, pause, resume or stop.
    #[arg(value_parser = ["start", "pause", "resume", "stop"])]
    command: String,
    /// The session.
    #[arg(long, default_value = "mii")]
    session: String,
    #[command(flatten)]
    net: Net,
}

#[derive(Debug, Args)]
struct LocalArgs {
    /// The case file.
    case: PathBuf,
    /// Output folder (default: the case's [run] output).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace an earlier output of mii in the folder.
    #[arg(long)]
    force: bool,
    /// "fast", "realtime" or a rate in Hz.
    #[arg(long, default_value = "realtime")]
    pace: String,
    /// The session (default: one of this process's own).
    #[arg(long)]
    session: Option<String>,
    /// TCP port on 127.0.0.1 the coordinator listens on for its units.
    #[arg(long, default_value_t = 7447)]
    port: u16,
}

fn secs(s: f64, what: &str) -> anyhow::Result<Duration> {
    if s.is_finite() && s > 0.0 {
        Ok(Duration::from_secs_f64(s))
    } else {
        anyhow::bail!("--{what} {s}: expected a positive number of seconds")
    }
}

fn print_report(r: &coordinator::RunReport) {
    println!(
        "wrote {} ({} rows, {:.0} steps/s): {}",
        r.output.display(),
        r.rows,
        r.steps_per_s,
        r.summary["distributed"]["ended"].as_str().unwrap_or("")
    );
    if let Some(l) = &r.lateness {
        println!(
            "step lateness over {} steps: p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms, {} overruns",
            l.steps, l.p50_ms, l.p99_ms, l.max_ms, l.overruns
        );
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Run(a) => {
            let opts = RunOptions {
                case: a.case,
                out: a.out,
                force: a.force,
                session: a.session,
                pace: a.pace,
                on_loss: if a.on_loss == "hold" {
                    OnLoss::Hold
                } else {
                    OnLoss::Stop
                },
                wait_units: secs(a.wait_units, "wait-units")?,
                step_timeout: secs(a.step_timeout, "step-timeout")?,
                wait_start: a.wait_start,
                net: a.net.options(),
            };
            let r = coordinator::run(&opts)?;
            print_report(&r);
            Ok(exit_of(&r.ended_by))
        }
        Command::Unit(a) => {
            let role = Role::from_name(&a.role).ok_or_else(|| {
                anyhow::anyhow!(
                    "unit role {:?}: expected motion, person, load or link",
                    a.role
                )
            })?;
            let end = unit::run_unit(&UnitOptions {
                role,
                case: a.case,
                session: a.session,
                net: a.net.options(),
                wait: secs(a.wait, "wait")?,
                data_model: a.data_model,
            })?;
            eprintln!("unit '{role}': the run ended: {}", end.reason);
            Ok(ExitCode::SUCCESS)
        }
        Command::View(a) => {
            viewer::serve(&ViewOptions {
                session: a.session,
                bind: a.bind,
                net: a.net.options(),
            })?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Ctl(a) => {
            let c = match a.command.as_str() {
                "start" => Cmd::Start,
                "pause" => Cmd::Pause,
                "resume" => Cmd::Resume,
                _ => Cmd::Stop,
            };
            coordinator::send_command(&a.session, c, &a.net.options())?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Local(a) => local(a),
    }
}

/// A run on this machine: the coordinator listens on 127.0.0.1:PORT and
/// each unit is a child process connecting to it.
fn local(a: LocalArgs) -> anyhow::Result<ExitCode> {
    let case = mii::case::Case::load(&a.case)?;
    coordinator::check_case(&case)?;
    let session = a
        .session
        .unwrap_or_else(|| format!("local-{}", std::process::id()));
    let endpoint = format!("tcp/127.0.0.1:{}", a.port);
    let exe = std::env::current_exe()?;
    let mut children = vec![];
    for role in coordinator::case_roles(&case) {
        let child = std::process::Command::new(&exe)
            .args(["unit", role.name(), "--session", &session, "--no-multicast"])
            .arg("--case")
            .arg(&a.case)
            .args(["--connect", &endpoint])
            .spawn()?;
        children.push((role, child));
    }
    let opts = RunOptions {
        case: a.case,
        out: a.out,
        force: a.force,
        session,
        pace: a.pace,
        on_loss: OnLoss::Stop,
        wait_units: Duration::from_secs(60),
        step_timeout: Duration::from_secs(10),
        wait_start: false,
        net: NetOptions {
            listen: vec![endpoint],
            connect: vec![],
            no_multicast: true,
        },
    };
    let result = coordinator::run(&opts);
    for (role, mut c) in children {
        // The units exit when the run ends; end any that did not.
        let deadline = std::time::Instant::now() + Duration::from_secs(5);
        while std::time::Instant::now() < deadline {
            if c.try_wait()?.is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        if c.try_wait()?.is_none() {
            eprintln!("unit '{role}' did not exit; ending it");
            let _ = c.kill();
            let _ = c.wait();
        }
    }
    let r = result?;
    print_report(&r);
    Ok(exit_of(&r.ended_by))
}

fn exit_of(e: &EndedBy) -> ExitCode {
    if e.is_normal() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
