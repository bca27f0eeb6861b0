//! The Slurm job array end to end: `scripts/slurm/single-node-up.sh` brings
//! up a one-node cluster (slurmctld and slurmd on localhost), then
//! `scripts/slurm/mii-sweep-array.sh --wait` runs a small study as a 4-task
//! array and a dependent merge job; the merged outputs must be the bytes of
//! a single run (every file but `timings.json`).
//!
//! Needs root and Debian's slurm-wlm and munge (`.ci/run` installs them).
//! Without them the test is skipped with a message on a developer machine,
//! and fails in CI (`CI` set), so that it never passes there by not running.

mod sweep_support;

use std::path::Path;
use std::process::Command;
use sweep_support::*;

const STUDY: &str = r#"
title = "slurm array test"
headings_deg = { from = 0.0, to = 180.0, step = 45.0 }
method = "both"
seed = 5

[ship]
rao = "builtin:frigate"
lpp = 124.5
speeds_kn = [0.0, 15.0]

[seaway]
area = "north-atlantic"
sea_states = [4, 5, 6]
record_s = 120.0
dt = 0.2

[[stations]]
name = "bridge"
position = [22.0, 0.0, 14.0]
roles = ["bridge"]

[[stations]]
name = "flight-deck"
position = [-50.0, 0.0, 5.5]

[criteria]
set = "stanag4154"
"#;

/// Skips (returns false) on a developer machine, panics in CI.
fn unavailable(why: &str) -> bool {
    if std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false") {
        panic!("the Slurm test cannot run in CI: {why} (.ci/run installs slurm-wlm and munge)");
    }
    eprintln!("SKIPPED slurm_array: {why}");
    false
}

fn have(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn cluster_up(repo: &Path) -> bool {
    if !have("sbatch") || !have("slurmctld") || !have("munged") {
        return unavailable("slurm-wlm and munge are not installed");
    }
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    let up = Command::new("scontrol")
        .arg("ping")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("UP"));
    if !root && !up {
        return unavailable("no Slurm cluster answers and bringing one up needs root");
    }
    let o = Command::new("timeout")
        .arg("180")
        .arg("bash")
        .arg(repo.join("scripts/slurm/single-node-up.sh"))
        .output()
        .expect("bash starts");
    assert!(
        o.status.success(),
        "single-node-up.sh failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    true
}

#[test]
fn a_four_task_array_and_its_merge_job_give_the_single_run_bytes() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    if !cluster_up(repo) {
        return;
    }
    let work = tempfile::tempdir().unwrap();
    let w = work.path();
    std::fs::write(w.join("study.toml"), STUDY).unwrap();
    ok(sweep_in(
        w,
        &s(&["study.toml", "--out", "single", "-q"]),
        &[],
    ));
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_mii")).parent().unwrap();
    let o = Command::new("timeout")
        .arg("600")
        .arg("bash")
        .arg(repo.join("scripts/slurm/mii-sweep-array.sh"))
        .args(["--wait", "study.toml", "4", "merged"])
        .current_dir(w)
        .env("MII_BIN_DIR", bin_dir)
        .output()
        .expect("bash starts");
    let log =
        |f: &str| std::fs::read_to_string(w.join("merged.parts/logs").join(f)).unwrap_or_default();
    assert!(
        o.status.success(),
        "mii-sweep-array.sh failed: {}{}\nmerge log:\n{}\npart 1 log:\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
        log("merge.log"),
        log("part-1.log")
    );
    for k in 1..=4 {
        let pj =
            std::fs::read_to_string(w.join(format!("merged.parts/part-{k}/part.json"))).unwrap();
        assert!(pj.contains(&format!("\"part {k} of 4\"")), "{pj}");
    }
    assert_same(
        &tree(&w.join("single")),
        &tree(&w.join("merged")),
        "Slurm array merge",
    );
}
