//! `mii dist ...` and `mii view`: handed over, git-style, to the `mii-dist`
//! executable (the `distributed/` workspace member). The distributed run
//! needs the Zenoh middleware; keeping it in its own executable keeps it
//! out of the build of `mii` and `mii-sweep`.

use anyhow::{Context, Result};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The name of the executable.
pub const MII_DIST: &str = if cfg!(windows) {
    "mii-dist.exe"
} else {
    "mii-dist"
};

/// Where `mii-dist` is: beside the running `mii` (cargo builds both into one
/// folder), else on `PATH`.
pub fn find_mii_dist(
    current_exe: Option<&Path>,
    path: Option<&std::ffi::OsStr>,
) -> Option<PathBuf> {
    let beside = current_exe
        .and_then(Path::parent)
        .map(|d| d.join(MII_DIST))
        .filter(|p| p.is_file());
    beside.or_else(|| {
        std::env::split_paths(path?)
            .map(|d| d.join(MII_DIST))
            .find(|p| p.is_file())
    })
}

/// Runs `mii-dist [first] args...` and returns its exit code.
pub fn mii_dist(first: Option<&str>, args: &[OsString]) -> Result<ExitCode> {
    let exe = std::env::current_exe().ok();
    let path = std::env::var_os("PATH");
    let Some(dist) = find_mii_dist(exe.as_deref(), path.as_deref()) else {
        anyhow::bail!(
            "mii {}: the distributed run is the separate executable `{MII_DIST}` (it needs the \
             Zenoh middleware, which `mii` itself does not build), and it is neither beside {} \
             nor on PATH: build it with `cargo build --release -p mii-dist` (docs/distributed.md)",
            first.unwrap_or("dist"),
            exe.as_deref()
                .and_then(Path::parent)
                .map_or_else(|| "this mii".to_string(), |d| d.display().to_string())
        );
    };
    let status = std::process::Command::new(&dist)
        .args(first)
        .args(args)
        .status()
        .with_context(|| format!("starting {}", dist.display()))?;
    Ok(match status.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(c) => ExitCode::from(u8::try_from(c).unwrap_or(1)),
        None => ExitCode::FAILURE,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mii_dist_is_found_beside_mii_before_path() {
        let a = tempfile::tempdir().unwrap();
        let b = tempfile::tempdir().unwrap();
        let mii = a.path().join("mii");
        std::fs::write(&mii, "").unwrap();
        assert_eq!(find_mii_dist(Some(&mii), None), None);
        std::fs::write(b.path().join(MII_DIST), "").unwrap();
        let path = std::env::join_paths([b.path()]).unwrap();
        assert_eq!(
            find_mii_dist(Some(&mii), Some(&path)),
            Some(b.path().join(MII_DIST))
        );
        std::fs::write(a.path().join(MII_DIST), "").unwrap();
        assert_eq!(
            find_mii_dist(Some(&mii), Some(&path)),
            Some(a.path().join(MII_DIST))
        );
    }
}
