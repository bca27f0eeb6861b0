//! Shared helpers of the distributed-run tests: cases, the unit and
//! coordinator processes on the loopback interface, output checks.

#![allow(dead_code)]

use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The `mii-dist` executable.
pub const EXE: &str = env!("CARGO_BIN_EXE_mii-dist");

/// A multi-sine deck motion that makes the person work and the load swing.
pub const MOTION: &str = r#"
[motion]
sines = [
  { dof = "y",     amplitude = 0.45,  omega = 0.62, phase = 1.1 },
  { dof = "z",     amplitude = 0.75,  omega = 0.70, phase = 0.0 },
  { dof = "roll",  amplitude = 0.160, omega = 0.60, phase = 0.9 },
  { dof = "roll",  amplitude = 0.030, omega = 0.78, phase = 3.3 },
  { dof = "pitch", amplitude = 0.030, omega = 0.72, phase = 1.7 },
]
"#;

/// A controlled pendulum person holding a slung load by a rope, exchanged
/// once per step (`coupling = "held"`).
pub fn pendulum_case(duration: f64, out: &Path) -> String {
    format!(
        r#"
[run]
duration = {duration}
dt = 0.01
coupling = "held"
report = false
output = "{}"
{MOTION}
[station]
position = [-50.0, 2.0, 6.44]

[stability]
model = "pendulum"
controller_gains = {{ ak = [2472.22, 2472.22], ac = [1972.22, 1972.22] }}
joint_limits_deg = [[-60.0, 60.0], [-60.0, 60.0]]
torque_limits = [400.0, 400.0]
fall_angle_deg = 30.0
on_fall = "continue"
thresholds = {{ slide = 0.7, tip_frontal = 0.12, tip_sagittal = 0.15, yaw = 0.10 }}

[load]
model = "pendulum"
position = [-50.0, 3.0, 8.98]
mass = 20.0
inertia = [0.5, 0.5, 0.5]
cg = [0.0, 0.0, -1.5]
joint_damping = [2.0, 2.0]

[link]
person_point = [0.0, 0.4, 1.0]
load_point = [0.0, 0.0, -1.5]
stiffness_tension = 5000.0
damping_tension = 50.0
mode = "tension"
force_limit = 400.0
"#,
        out.display()
    )
}

/// The Graham block (GRM3D, the source report's Figs. 91-96) pushing a
/// cart with a pole (examples/graham-cart.toml), held scheme.
pub fn graham_cart_case(duration: f64, out: &Path) -> String {
    let example = include_str!("../../../examples/graham-cart.toml");
    let body = &example[example.find("[motion]").expect("a [motion] table")..];
    format!(
        "[run]\nduration = {duration}\ndt = 0.01\ncoupling = \"held\"\nreport = false\noutput = \"{}\"\n\n{body}",
        out.display()
    )
}

/// A free TCP port on 127.0.0.1 (bound, then released).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A distinct session name per test and process.
pub fn session(name: &str) -> String {
    format!("{name}-{}", std::process::id())
}

/// A child process, killed when dropped while still running (a failed
/// test leaves no process behind).
pub struct Proc(Option<Child>);

impl Proc {
    /// The child.
    pub fn child(&mut self) -> &mut Child {
        self.0.as_mut().expect("running")
    }

    /// Kills it now.
    pub fn kill(&mut self) {
        if let Some(c) = self.0.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        self.kill();
    }
}

/// `mii-dist run CASE` listening on `port`, with `extra` arguments.
pub fn coordinator(case: &Path, out: &Path, session: &str, port: u16, extra: &[&str]) -> Proc {
    Proc(Some(
        Command::new(EXE)
            .arg("run")
            .arg(case)
            .arg("--out")
            .arg(out)
            .args(["--session", session, "--no-multicast"])
            .args(["--listen", &format!("tcp/127.0.0.1:{port}")])
            .args(["--wait-units", "60"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("mii-dist run starts"),
    ))
}

/// `mii-dist unit ROLE` connecting to the coordinator on `port`.
pub fn unit(role: &str, case: &Path, session: &str, port: u16, extra: &[&str]) -> Proc {
    Proc(Some(
        Command::new(EXE)
            .args(["unit", role, "--session", session, "--no-multicast"])
            .arg("--case")
            .arg(case)
            .args(["--connect", &format!("tcp/127.0.0.1:{port}")])
            .args(["--wait", "60"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("mii-dist unit starts"),
    ))
}

/// `mii-dist ctl COMMAND`.
pub fn ctl(command: &str, session: &str, port: u16) -> Output {
    Command::new(EXE)
        .args(["ctl", command, "--session", session, "--no-multicast"])
        .args(["--connect", &format!("tcp/127.0.0.1:{port}")])
        .output()
        .expect("mii-dist ctl starts")
}

/// Waits for a child at most `limit`; kills it and panics past that.
pub fn wait(mut p: Proc, what: &str, limit: Duration) -> Output {
    let mut c = p.0.take().expect("running");
    let start = Instant::now();
    loop {
        if c.try_wait().unwrap().is_some() {
            return c.wait_with_output().unwrap();
        }
        if start.elapsed() > limit {
            let _ = c.kill();
            let o = c.wait_with_output().unwrap();
            panic!(
                "{what} did not finish in {} s; stderr:\n{}",
                limit.as_secs(),
                String::from_utf8_lossy(&o.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Every unit of a case (the roles of a person, a load and a link).
pub const ROLES: [&str; 4] = ["motion", "person", "load", "link"];

/// A table of numbers: the header and the rows of a CSV file.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            let r: Vec<f64> = l
                .split(',')
                .map(|v| {
                    v.parse()
                        .unwrap_or_else(|_| panic!("not a number {v:?} in {l}"))
                })
                .collect();
            assert_eq!(r.len(), header.len(), "a short row: {l}");
            r
        })
        .collect();
    (header, rows)
}

/// `GET path` on 127.0.0.1:port: the body.
pub fn http_get(port: u16, path: &str) -> String {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut out = String::new();
    s.read_to_string(&mut out).unwrap();
    let at = out.find("\r\n\r\n").expect("headers") + 4;
    out[at..].to_string()
}

/// Writes a case and returns its path.
pub fn write_case(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// `mii-dist view` on 127.0.0.1:http, connecting to the coordinator on `port`.
pub fn viewer(session: &str, port: u16, http: u16) -> Proc {
    let c = Proc(Some(
        Command::new(EXE)
            .args(["view", "--session", session, "--no-multicast"])
            .args(["--connect", &format!("tcp/127.0.0.1:{port}")])
            .args(["--bind", &format!("127.0.0.1:{http}")])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("mii-dist view starts"),
    ));
    // Serving once the port answers.
    let start = Instant::now();
    while TcpStream::connect(("127.0.0.1", http)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "the viewer does not serve"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    c
}
