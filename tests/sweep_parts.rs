//! Shards, merge and resume of `mii-sweep`: the outputs of a single run,
//! of `mii merge` of 2, 3 and 7 parts, and of runs killed at different
//! moments (an injected abort after N checkpoint files, and a real
//! `kill -9` of a running sweep) then continued with `--resume`, are the
//! same bytes (every file but `timings.json`), on the built-in default
//! study and on a small study with pendulum persons and slung loads.

mod sweep_support;

use std::path::Path;
use std::process::Command;
use sweep_support::*;

/// A small study with Graham and pendulum persons, without and with a
/// slung load: 2 sea states x 3 headings x 2 speeds = 12 conditions of 8
/// cases (2 stations x 2 persons x 2 loads), both methods, 60 s records.
const PENDULUM_STUDY: &str = r#"
title = "parts: pendulum persons and loads"
headings_deg = { from = 0.0, to = 180.0, step = 90.0 }
method = "both"
seed = 3

[ship]
rao = "builtin:frigate"
lpp = 124.5
speeds_kn = [0.0, 15.0]

[seaway]
area = "north-atlantic"
sea_states = [5, 6]
record_s = 60.0
dt = 0.1

[dynamics]
dt = 0.05

[[stations]]
name = "flight-deck-centre"
position = [-50.0, 0.0, 5.5]
roles = ["flight-deck"]

[[stations]]
name = "flight-deck-edge"
position = [-50.0, 6.5, 5.5]
beta_deg = 90.0
roles = ["flight-deck"]

[[persons]]
name = "block"
model = "graham"
mass = 78.0
inertia = [47.2, 47.2, 1.0]
cg = [0.0, 0.0, 0.9]

[[persons]]
name = "pendulum"
model = "pendulum"
mass = 78.0
inertia = [47.2, 47.2, 1.0]
cg = [0.0, 0.0, 0.9]
controller_gains = { ak = [2472.22, 2472.22], ac = [1972.22, 1972.22] }
joint_limits_deg = [[-60.0, 60.0], [-60.0, 60.0]]
torque_limits = [400.0, 400.0]
fall_angle_deg = 30.0

[[loads]]
name = "none"
model = "none"

[[loads]]
name = "slung-20kg"
model = "pendulum"
position = [0.0, 1.0, 2.5]
mass = 20.0
inertia = [0.5, 0.5, 0.5]
cg = [0.0, 0.0, -1.5]
joint_damping = [2.0, 2.0]
link = { person_point = [0.0, 0.4, 1.0], load_point = [0.0, 0.0, -1.5], stiffness_tension = 5000.0, damping_tension = 50.0, mode = "tension", force_limit = 400.0 }

[criteria]
set = "stanag4154"
"#;

/// Single run == merge of 2, 3, 7 parts == resumed after aborts at three
/// checkpoints and after a real kill -9, for one study (`study`: the file
/// name inside `work`, or `None` for the built-in default study).
fn check_identity(work: &Path, study: Option<&str>, checkpoint_cases: &str, aborts: [usize; 3]) {
    let args = |out: &str| -> Vec<String> {
        let mut v: Vec<String> = study.iter().map(|s| s.to_string()).collect();
        v.extend(["--out".into(), out.into(), "--quiet".into()]);
        v
    };
    let single = work.join("single");
    ok(sweep_in(work, &args("single"), &[]));
    let reference = tree(&single);
    assert!(reference.contains_key("report.html") && reference.contains_key("cases.parquet"));
    assert!(
        reference.keys().any(|k| k.starts_with("plots/")),
        "plots compared too"
    );

    for n in [2usize, 3, 7] {
        let mut parts = vec![];
        for k in 1..=n {
            let name = format!("p{n}-{k}");
            let mut a = args(&name);
            a.extend(["--shard".into(), format!("{k}/{n}")]);
            ok(sweep_in(work, &a, &[]));
            let part = work.join(&name);
            // A part holds no table, polar or report that looks complete.
            for f in [
                "operability.csv",
                "summary.json",
                "report.html",
                "cases.csv",
                "plots",
            ] {
                assert!(!part.join(f).exists(), "{name} has {f}");
            }
            let pj: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(part.join("part.json")).unwrap())
                    .unwrap();
            assert_eq!(pj["part"], format!("part {k} of {n}"));
            parts.push(part);
        }
        // Parts given in any order.
        parts.reverse();
        let out = work.join(format!("merged-{n}"));
        ok(merge(&parts, &out, &[]));
        assert_same(&reference, &tree(&out), &format!("merge of {n} parts"));
    }

    for (i, after) in aborts.iter().enumerate() {
        let name = format!("resumed-{i}");
        let env = [
            ("MII_CHECKPOINT_CASES", checkpoint_cases.to_string()),
            ("MII_ABORT_AFTER_CHECKPOINTS", after.to_string()),
        ];
        let o = sweep_in(work, &args(&name), &env);
        assert!(!o.status.success(), "the abort hook stops the run");
        assert!(!work.join(&name).join("summary.json").exists());
        let mut a = args(&name);
        a.push("--resume".into());
        let o = sweep_in(work, &a, &env[..1]);
        ok(o);
        assert_same(
            &reference,
            &tree(&work.join(&name)),
            &format!("resumed after {after} checkpoints"),
        );
    }
}

#[test]
fn default_study_single_run_merges_and_resumes_are_the_same_bytes() {
    let work = tempfile::tempdir().unwrap();
    // 720 conditions of 20 cases: 50 conditions per checkpoint file.
    check_identity(work.path(), None, "1000", [1, 5, 13]);
}

#[test]
fn pendulum_study_single_run_merges_and_resumes_are_the_same_bytes() {
    let work = tempfile::tempdir().unwrap();
    std::fs::write(work.path().join("study.toml"), PENDULUM_STUDY).unwrap();
    // 12 conditions of 8 cases: one condition per checkpoint file.
    check_identity(work.path(), Some("study.toml"), "8", [1, 4, 11]);
}

#[test]
fn a_part_killed_and_resumed_merges_to_the_single_run() {
    let work = tempfile::tempdir().unwrap();
    let w = work.path();
    std::fs::write(w.join("study.toml"), PENDULUM_STUDY).unwrap();
    ok(sweep_in(
        w,
        &s(&["study.toml", "--out", "single", "-q"]),
        &[],
    ));
    let env = [
        ("MII_CHECKPOINT_CASES", "8".to_string()),
        ("MII_ABORT_AFTER_CHECKPOINTS", "2".to_string()),
    ];
    let o = sweep_in(
        w,
        &s(&["study.toml", "--out", "p1", "-q", "--shard", "1/2"]),
        &env,
    );
    assert!(!o.status.success());
    assert!(!w.join("p1/part.json").exists(), "a killed part is no part");
    let a = s(&[
        "study.toml",
        "--out",
        "p1",
        "-q",
        "--shard",
        "1/2",
        "--resume",
    ]);
    ok(sweep_in(w, &a, &env[..1]));
    ok(sweep_in(
        w,
        &s(&["study.toml", "--out", "p2", "-q", "--shard", "2/2"]),
        &[],
    ));
    ok(merge(&[w.join("p1"), w.join("p2")], &w.join("merged"), &[]));
    assert_same(
        &tree(&w.join("single")),
        &tree(&w.join("merged")),
        "merge of a resumed part",
    );
}

#[test]
fn a_sweep_killed_by_sigkill_while_running_resumes_to_the_same_bytes() {
    let work = tempfile::tempdir().unwrap();
    let w = work.path();
    // Longer records: the run lasts long enough to be killed in the middle.
    let study = PENDULUM_STUDY.replace("record_s = 60.0", "record_s = 600.0");
    std::fs::write(w.join("study.toml"), study).unwrap();
    ok(sweep_in(
        w,
        &s(&["study.toml", "--out", "single", "-q"]),
        &[],
    ));
    let reference = tree(&w.join("single"));
    // A thesis next to the outputs must survive everything.
    std::fs::create_dir(w.join("killed")).unwrap();
    std::fs::write(w.join("killed/thesis.docx"), b"my thesis").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mii-sweep"))
        .current_dir(w)
        .args([
            "study.toml",
            "--out",
            "killed",
            "-q",
            "--force",
            "--threads",
            "1",
        ])
        .env("MII_CHECKPOINT_CASES", "8")
        .spawn()
        .unwrap();
    // Kill it once some conditions are checkpointed and before the end.
    let started = std::time::Instant::now();
    loop {
        let n = checkpoint_files(&w.join("killed"));
        if n >= 2 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before the kill"
        );
        assert!(
            started.elapsed().as_secs() < 120,
            "no checkpoint after 120 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert!(!w.join("killed/summary.json").exists());
    assert_eq!(
        std::fs::read(w.join("killed/thesis.docx")).unwrap(),
        b"my thesis"
    );
    let o = sweep_in(
        w,
        &s(&["study.toml", "--out", "killed", "--force", "--resume"]),
        &[("MII_CHECKPOINT_CASES", "8".to_string())],
    );
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    ok(o);
    assert!(stderr.contains("resuming the interrupted run"), "{stderr}");
    let mut got = tree(&w.join("killed"));
    assert_eq!(got.remove("thesis.docx").unwrap(), b"my thesis");
    assert_same(&reference, &got, "resumed after kill -9");
}

#[test]
fn a_dry_run_of_a_shard_estimates_that_shard_only() {
    let work = tempfile::tempdir().unwrap();
    let json = |extra: &[&str]| -> serde_json::Value {
        let mut a = s(&["--dry-run", "--json"]);
        a.extend(s(extra));
        let o = sweep_in(work.path(), &a, &[]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let whole = json(&[]);
    let part = json(&["--shard", "3/4"]);
    assert_eq!(whole["cases"], 14_400);
    assert_eq!(part["cases"], 3_600);
    assert_eq!(part["conditions"], 180);
    assert_eq!(part["shard"], "3/4");
    let (w, p) = (
        whole["estimated_seconds"].as_f64().unwrap(),
        part["estimated_seconds"].as_f64().unwrap(),
    );
    assert!((p / w - 0.25).abs() < 1e-9, "{p} s of {w} s");
    assert!(!work.path().join("out").exists());
}
