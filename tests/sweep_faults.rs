//! Faults around parts, merges and resumed sweeps: `mii merge` refuses
//! parts of different studies, duplicate, missing and damaged parts,
//! naming them; a sweep killed at any moment (`kill -9`), a full disk (a
//! small tmpfs) and an unwritable folder leave the user's files and the
//! earlier complete outputs as they were, and say what happened.

mod sweep_support;

use std::path::{Path, PathBuf};
use std::process::Command;
use sweep_support::*;

/// 2 sea states x 3 headings x 2 speeds = 12 conditions of 2 cases.
const STUDY: &str = r#"
title = "faults"
headings_deg = { from = 0.0, to = 180.0, step = 90.0 }
method = "both"
seed = 7

[ship]
rao = "builtin:frigate"
lpp = 124.5
speeds_kn = [0.0, 15.0]

[seaway]
area = "north-atlantic"
sea_states = [4, 6]
record_s = 300.0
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

fn setup() -> (tempfile::TempDir, PathBuf) {
    let work = tempfile::tempdir().unwrap();
    let w = work.path().to_path_buf();
    std::fs::write(w.join("a.toml"), STUDY).unwrap();
    std::fs::write(w.join("b.toml"), STUDY.replace("seed = 7", "seed = 8")).unwrap();
    (work, w)
}

fn part(w: &Path, study: &str, k: usize, n: usize, out: &str) -> PathBuf {
    let a = s(&[study, "--out", out, "-q", "--shard", &format!("{k}/{n}")]);
    ok(sweep_in(w, &a, &[]));
    w.join(out)
}

#[test]
fn merge_refuses_other_studies_duplicates_and_missing_parts_naming_them() {
    let (_t, w) = setup();
    let a: Vec<PathBuf> = (1..=3)
        .map(|k| part(&w, "a.toml", k, 3, &format!("a{k}")))
        .collect();
    let b2 = part(&w, "b.toml", 2, 3, "b2");
    let c1 = part(&w, "a.toml", 1, 2, "c1");
    let out = w.join("merged");

    let e = fails(merge(&[a[0].clone(), b2.clone(), a[2].clone()], &out, &[]));
    assert!(e.contains("another study") && e.contains("b2"), "{e}");
    let e = fails(merge(
        &[a[0].clone(), a[1].clone(), a[0].clone()],
        &out,
        &[],
    ));
    assert!(e.contains("part 1 of 3 given twice"), "{e}");
    let e = fails(merge(&[a[0].clone(), a[2].clone()], &out, &[]));
    assert!(e.contains("missing: part 2/3"), "{e}");
    let e = fails(merge(&[a[0].clone(), a[1].clone(), c1.clone()], &out, &[]));
    assert!(
        e.contains("one --shard K/N split") && e.contains("c1"),
        "{e}"
    );
    ok(sweep_in(&w, &s(&["a.toml", "--out", "whole", "-q"]), &[]));
    let e = fails(merge(&[w.join("whole")], &out, &[]));
    assert!(e.contains("a complete sweep output, not a part"), "{e}");
    let e = fails(merge(&[w.join("nowhere")], &out, &[]));
    assert!(e.contains("nowhere"), "{e}");
    let e = fails(merge(&a, &a[1], &["--force"]));
    assert!(e.contains("--out is the folder of part 2 of 3"), "{e}");
    assert!(!out.exists(), "a refused merge writes nothing");
    // The study file changed since the parts were run.
    std::fs::write(w.join("a.toml"), STUDY.replace("seed = 7", "seed = 9")).unwrap();
    let e = fails(merge(&a, &out, &[]));
    assert!(e.contains("digest") && e.contains("changed since"), "{e}");
    assert!(!out.exists());
    std::fs::write(w.join("a.toml"), STUDY).unwrap();
    ok(merge(&a, &out, &[]));
    assert_same(&tree(&w.join("whole")), &tree(&out), "merge");
}

#[test]
fn a_truncated_or_damaged_part_is_named_and_earlier_outputs_stay() {
    let (_t, w) = setup();
    let parts: Vec<PathBuf> = (1..=2)
        .map(|k| part(&w, "a.toml", k, 2, &format!("p{k}")))
        .collect();
    let out = w.join("merged");
    ok(merge(&parts, &out, &[]));
    std::fs::write(out.join("thesis.docx"), b"mine").unwrap();
    let before = tree(&out);
    let rec = parts[1].join("records/000000.bin");
    let good = std::fs::read(&rec).unwrap();
    // Truncated.
    std::fs::write(&rec, &good[..good.len() - 10]).unwrap();
    let e = fails(merge(&parts, &out, &["--force"]));
    assert!(e.contains("000000.bin") && e.contains("truncated"), "{e}");
    assert_same(&before, &tree(&out), "after a truncated part");
    // Same length, one byte changed.
    let mut bad = good.clone();
    let last = bad.len() - 1;
    bad[last] ^= 0x55;
    std::fs::write(&rec, &bad).unwrap();
    let e = fails(merge(&parts, &out, &["--force"]));
    assert!(e.contains("000000.bin") && e.contains("damaged"), "{e}");
    assert_same(&before, &tree(&out), "after a damaged part");
    std::fs::write(&rec, &good).unwrap();
    // part.json cut short.
    let pj = parts[0].join("part.json");
    let text = std::fs::read(&pj).unwrap();
    std::fs::write(&pj, &text[..text.len() / 2]).unwrap();
    let e = fails(merge(&parts, &out, &["--force"]));
    assert!(
        e.contains("part.json") && e.contains("unreadable part file"),
        "{e}"
    );
    assert_same(&before, &tree(&out), "after a truncated part.json");
    std::fs::write(&pj, &text).unwrap();
    ok(merge(&parts, &out, &["--force"]));
    assert_eq!(std::fs::read(out.join("thesis.docx")).unwrap(), b"mine");
}

/// The published files of an output folder: everything but what a killed
/// run leaves for the next run to clean (its lock, staging and old-output
/// folders, the manifest's temporary).
fn published(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    tree(dir)
        .into_iter()
        .filter(|(k, _)| {
            !k.starts_with(".mii-staging-")
                && !k.starts_with(".mii-old-")
                && !k.starts_with("..mii-manifest.json.")
                && k != ".mii-lock"
        })
        .collect()
}

/// The files the manifest of `dir` lists.
fn manifest(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join(".mii-manifest.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn kill_9_at_any_moment_leaves_the_earlier_outputs_or_the_new_ones() {
    let (_t, w) = setup();
    // The reference outputs of study a, and an earlier output of study b
    // in the folder that the killed runs of study a replace.
    ok(sweep_in(&w, &s(&["a.toml", "--out", "ref", "-q"]), &[]));
    let new = tree(&w.join("ref"));
    ok(sweep_in(&w, &s(&["b.toml", "--out", "out", "-q"]), &[]));
    std::fs::write(w.join("out/thesis.docx"), b"mine").unwrap();
    let old = tree(&w.join("out"));
    let mut with_user_file = new.clone();
    with_user_file.insert("thesis.docx".into(), b"mine".to_vec());
    let t0 = std::time::Instant::now();
    ok(sweep_in(&w, &s(&["a.toml", "--out", "timing", "-q"]), &[]));
    let full = t0.elapsed();
    let (mut saw_old, mut saw_new, mut mid_commit) = (0, 0, 0);
    for i in 0..10 {
        let delay = full.mul_f64(0.05 + 0.1 * f64::from(i));
        let mut child = Command::new(env!("CARGO_BIN_EXE_mii-sweep"))
            .current_dir(&w)
            .args(["a.toml", "--out", "out", "-q", "--force"])
            .env("MII_CHECKPOINT_CASES", "2")
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = child.kill(); // SIGKILL (it may have finished)
        let _ = child.wait();
        let now = published(&w.join("out"));
        assert_eq!(now["thesis.docx"], b"mine", "the user's file");
        if now == old {
            saw_old += 1;
            continue;
        }
        if now == with_user_file {
            saw_new += 1;
        } else {
            // Killed during the final renames (milliseconds): a mix of
            // earlier and new files, each listed in the manifest; --resume
            // finishes the new outputs.
            mid_commit += 1;
            let listed = manifest(&w.join("out"));
            for f in now
                .keys()
                .filter(|f| *f != "thesis.docx" && !f.starts_with('.'))
            {
                assert!(listed.contains(f), "{f} not in the manifest after a kill");
            }
            let o = sweep_in(
                &w,
                &s(&["a.toml", "--out", "out", "--force", "--resume"]),
                &[],
            );
            ok(o);
            assert_same(
                &with_user_file,
                &tree(&w.join("out")),
                "resumed after a kill mid-commit",
            );
        }
        // Back to the earlier output for the next kill.
        ok(sweep_in(
            &w,
            &s(&["b.toml", "--out", "out", "-q", "--force"]),
            &[],
        ));
        assert_same(&old, &tree(&w.join("out")), "restored");
    }
    eprintln!("kills: {saw_old} before the commit, {saw_new} after it, {mid_commit} during it");
    assert!(saw_old > 0, "some kill came before the end");
    // Killed once more, --resume finishes the new outputs and cleans up.
    let env = [
        ("MII_CHECKPOINT_CASES", "2".to_string()),
        ("MII_ABORT_AFTER_CHECKPOINTS", "4".to_string()),
    ];
    fails(sweep_in(
        &w,
        &s(&["a.toml", "--out", "out", "-q", "--force"]),
        &env,
    ));
    assert_same(&old, &published(&w.join("out")), "aborted");
    let o = sweep_in(
        &w,
        &s(&["a.toml", "--out", "out", "--force", "--resume"]),
        &env[..1],
    );
    ok(o);
    assert_same(&with_user_file, &tree(&w.join("out")), "resumed");
}

#[test]
fn resume_refuses_checkpoints_of_another_study_or_shard_and_keeps_them() {
    let (_t, w) = setup();
    let env = [
        ("MII_CHECKPOINT_CASES", "2".to_string()),
        ("MII_ABORT_AFTER_CHECKPOINTS", "3".to_string()),
    ];
    fails(sweep_in(&w, &s(&["a.toml", "--out", "out", "-q"]), &env));
    let e = fails(sweep_in(
        &w,
        &s(&["b.toml", "--out", "out", "--resume"]),
        &env[..1],
    ));
    assert!(
        e.contains("another study") && e.contains("without --resume"),
        "{e}"
    );
    let e = fails(sweep_in(
        &w,
        &s(&["a.toml", "--out", "out", "--resume", "--shard", "1/2"]),
        &env[..1],
    ));
    assert!(e.contains("whole run") && e.contains("part 1 of 2"), "{e}");
    assert!(
        checkpoint_files(&w.join("out")) >= 3,
        "the checkpoints are kept"
    );
    // Without --resume the run starts afresh and says what it removed.
    let o = sweep_in(&w, &s(&["a.toml", "--out", "out"]), &[]);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    ok(o);
    assert!(e.contains("it held checkpoints"), "{e}");
}

/// A small tmpfs mounted for the test, unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(at: &Path, size: &str) -> Option<Self> {
        std::fs::create_dir_all(at).unwrap();
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(at)
            .output()
            .ok()?;
        if o.status.success() {
            Some(Self(at.to_owned()))
        } else {
            let why = String::from_utf8_lossy(&o.stderr).into_owned();
            if std::env::var_os("CI").is_some() {
                panic!("CI: cannot mount a tmpfs for the disk-full test: {why}");
            }
            eprintln!("SKIPPED: cannot mount a tmpfs (needs root): {why}");
            None
        }
    }

    fn remount(&self, opts: &str) {
        let o = Command::new("mount")
            .args(["-o", &format!("remount,{opts}")])
            .arg(&self.0)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// Total bytes of the files below `dir`.
fn bytes(dir: &Path) -> u64 {
    tree(dir).values().map(|v| v.len() as u64).sum()
}

/// Fills the file system of `path` with one file until it is full.
fn fill(path: &Path) {
    use std::io::Write;
    let mut f = std::fs::File::create(path).unwrap();
    let block = vec![0u8; 1 << 16];
    while f.write_all(&block).is_ok() {}
    let _ = f.sync_all();
}

#[test]
fn a_full_disk_leaves_the_earlier_outputs_and_says_so() {
    let (_t, w) = setup();
    ok(sweep_in(&w, &s(&["a.toml", "--out", "sized", "-q"]), &[]));
    // Room for the earlier output and as much again, not for the built-in
    // default study's outputs (14 400 cases).
    let size = 2 * bytes(&w.join("sized")) / 1024 + 512;
    let Some(fs) = Tmpfs::mount(&w.join("small"), &format!("{size}k")) else {
        return;
    };
    let out = fs.0.join("out");
    let out_s = out.to_str().unwrap().to_string();
    ok(sweep_in(&w, &s(&["a.toml", "--out", &out_s, "-q"]), &[]));
    std::fs::write(out.join("thesis.docx"), b"mine").unwrap();
    let before = tree(&out);
    let e = fails(sweep_in(&w, &s(&["--out", &out_s, "--force"]), &[]));
    assert!(e.contains("No space left on device"), "{e}");
    assert!(e.contains(&out_s), "names the folder: {e}");
    assert_same(&before, &published(&out), "after a full disk");
    // A new run (its checkpoints, if any, are removed with a notice).
    ok(sweep_in(
        &w,
        &s(&["a.toml", "--out", &out_s, "-q", "--force"]),
        &[],
    ));
    assert_same(&before, &published(&out), "rerun");
    // A merge into the full disk: the same.
    let parts: Vec<PathBuf> = (1..=2)
        .map(|k| part(&w, "a.toml", k, 2, &format!("p{k}")))
        .collect();
    let filler = fs.0.join("filler");
    fill(&filler);
    let e = fails(merge(&parts, &out, &["--force"]));
    assert!(e.contains("No space left on device"), "{e}");
    std::fs::remove_file(&filler).unwrap();
    assert_same(&before, &published(&out), "after a merge on a full disk");
    ok(merge(&parts, &out, &["--force"]));
    assert_same(&before, &tree(&out), "a merge once there is room");
}

#[test]
fn an_unwritable_folder_is_refused_and_left_alone() {
    let (_t, w) = setup();
    let Some(fs) = Tmpfs::mount(&w.join("ro"), "32m") else {
        return;
    };
    let out = fs.0.join("out");
    ok(sweep_in(
        &w,
        &s(&["a.toml", "--out", out.to_str().unwrap(), "-q"]),
        &[],
    ));
    std::fs::write(out.join("thesis.docx"), b"mine").unwrap();
    let before = tree(&out);
    fs.remount("ro");
    let e = fails(sweep_in(
        &w,
        &s(&["a.toml", "--out", out.to_str().unwrap(), "--force"]),
        &[],
    ));
    assert!(
        e.contains("Read-only file system") && e.contains("out"),
        "{e}"
    );
    let parts: Vec<PathBuf> = (1..=2)
        .map(|k| part(&w, "a.toml", k, 2, &format!("p{k}")))
        .collect();
    let e = fails(merge(&parts, &out, &["--force"]));
    assert!(e.contains("Read-only file system"), "{e}");
    let e = fails(merge(&parts, &fs.0.join("new"), &[]));
    assert!(
        e.contains("Read-only file system") && e.contains("new"),
        "{e}"
    );
    assert_same(&before, &tree(&out), "read-only folder");
    fs.remount("rw");
}
