//! `mii dist` and `mii view` hand over to the separate `mii-dist`
//! executable; without it they fail with a message saying how to build it
//! (the `mii` binary itself never links the middleware).

use std::process::Command;

#[test]
fn mii_dist_without_the_executable_says_how_to_build_it() {
    let dir = tempfile::tempdir().unwrap();
    let mii = dir.path().join("mii");
    std::fs::copy(env!("CARGO_BIN_EXE_mii"), &mii).unwrap();
    for args in [
        &["dist", "run", "case.toml"][..],
        &["view", "--session", "s"][..],
    ] {
        let o = Command::new(&mii)
            .args(args)
            .env("PATH", dir.path())
            .output()
            .unwrap();
        assert!(!o.status.success());
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains("mii-dist") && e.contains("cargo build --release -p mii-dist"),
            "{e}"
        );
    }
}
