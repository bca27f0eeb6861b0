//! Helpers of the shard, merge and resume tests: run the binaries, read an
//! output folder into memory, compare folders byte for byte.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Owned strings of `a`.
pub fn s(a: &[&str]) -> Vec<String> {
    a.iter().map(|x| x.to_string()).collect()
}

/// `mii-sweep ARGS` run in `dir` with the environment `env` added.
pub fn sweep_in(dir: &Path, args: &[String], env: &[(&str, String)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mii-sweep"));
    c.current_dir(dir)
        .args(args)
        .env_remove("MII_ABORT_AFTER_CHECKPOINTS")
        .env_remove("MII_CHECKPOINT_CASES")
        .envs(env.iter().map(|(k, v)| (*k, v.as_str())));
    c.output().expect("mii-sweep starts")
}

/// `mii merge PARTS --out OUT EXTRA`.
pub fn merge(parts: &[PathBuf], out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mii"))
        .arg("merge")
        .args(parts)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .args(extra)
        .output()
        .expect("mii starts")
}

/// Panics with the command's stderr unless it succeeded.
pub fn ok(o: Output) {
    assert!(
        o.status.success(),
        "failed ({:?}): {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The stderr of a command that must fail.
pub fn fails(o: Output) -> String {
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "succeeded: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// Every file below `dir` (relative `/` paths) and its bytes, but
/// `timings.json` (timings differ between runs).
pub fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, rel: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(root.join(rel)).unwrap() {
            let e = e.unwrap();
            let r = rel.join(e.file_name());
            if e.file_type().unwrap().is_dir() {
                walk(root, &r, out);
            } else {
                let name = r.to_string_lossy().replace('\\', "/");
                if name != "timings.json" {
                    out.insert(name, std::fs::read(root.join(&r)).unwrap());
                }
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, Path::new(""), &mut out);
    out
}

/// Panics naming the first file that differs.
pub fn assert_same(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>, what: &str) {
    let ka: Vec<&String> = a.keys().collect();
    let kb: Vec<&String> = b.keys().collect();
    assert_eq!(ka, kb, "{what}: the files differ");
    for (k, v) in a {
        assert!(v == &b[k], "{what}: {k} differs");
    }
}

/// Records files checkpointed so far in the output folder `out`.
pub fn checkpoint_files(out: &Path) -> usize {
    let Ok(rd) = std::fs::read_dir(out) else {
        return 0;
    };
    rd.flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(".mii-staging-"))
        .map(|e| {
            std::fs::read_dir(e.path().join(".mii-checkpoint")).map_or(0, |r| {
                r.flatten()
                    .filter(|f| f.file_name().to_string_lossy().ends_with(".bin"))
                    .count()
            })
        })
        .sum()
}
