//! Headless Chromium for end-to-end tests of HTML pages.
//!
//! The browser is `$CHROMIUM` when set, else the first of `chromium`,
//! `chromium-browser`, `google-chrome` and `google-chrome-stable` on `PATH`
//! (Debian: `apt-get install -y chromium`). A test starts with
//! [`find_or_skip`]: without a browser the test is skipped with a notice on
//! stderr, unless the `CI` environment variable is set, in which case it
//! fails.
//!
//! Each run is a fresh headless browser (its own throw-away profile, no
//! network services, no sandbox, no GPU) on a `file://` page with a fixed
//! window size, killed after [`TIMEOUT`].

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::png::Image;

/// How long one browser run may take before it is killed and the test fails.
pub const TIMEOUT: Duration = Duration::from_secs(120);

/// The names looked for on `PATH`, in order.
const NAMES: [&str; 4] = [
    "chromium",
    "chromium-browser",
    "google-chrome",
    "google-chrome-stable",
];

/// The flags of every run: headless, and nothing that reaches the network or
/// depends on the machine's state.
const FLAGS: [&str; 12] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--disable-extensions",
    "--mute-audio",
    "--hide-scrollbars",
];

/// The browser: `$CHROMIUM`, else the first of the usual names on `PATH`.
pub fn find() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| NAMES.iter().map(move |name| dir.join(name)))
        .find(|p| p.is_file())
}

/// The browser for the test called `test`, or `None` (after a `NOTICE:` line
/// on stderr saying the test is skipped) when there is none.
///
/// # Panics
///
/// When there is no browser and the `CI` environment variable is set.
pub fn find_or_skip(test: &str) -> Option<PathBuf> {
    let found = find();
    if found.is_none() {
        if std::env::var_os("CI").is_some() {
            panic!(
                "CI is set but no Chromium was found: install the Debian package `chromium` \
                 (apt-get install -y chromium) or set CHROMIUM to the browser"
            );
        }
        eprintln!(
            "NOTICE: {test} skipped: no chromium on PATH \
             (apt-get install -y chromium); it fails instead when CI is set"
        );
    }
    found
}

/// Runs `chromium` headless on `page` in a window of `window` pixels (width,
/// height) with the `extra` arguments, in the folder `work` (which holds the
/// run's profile and output files, removed afterwards); returns what the
/// browser wrote to stdout.
///
/// # Panics
///
/// When the browser cannot be started, fails, or runs longer than
/// [`TIMEOUT`]; the message holds its stderr.
pub fn run(
    chromium: &Path,
    page: &Path,
    window: (u32, u32),
    extra: &[String],
    work: &Path,
) -> String {
    let page = std::path::absolute(page).expect("the page's absolute path");
    run_url(
        chromium,
        &format!("file://{}", page.display()),
        window,
        extra,
        work,
    )
}

/// [`run`] on a URL (a page served by the test itself on the loopback
/// interface, `http://127.0.0.1:PORT/`).
pub fn run_url(
    chromium: &Path,
    url: &str,
    window: (u32, u32),
    extra: &[String],
    work: &Path,
) -> String {
    let run_dir = tempfile::tempdir_in(work).expect("a folder for the browser run");
    let profile = run_dir.path().join("profile");
    let stdout_path = run_dir.path().join("stdout.txt");
    let stderr_path = run_dir.path().join("stderr.txt");
    let mut child = Command::new(chromium)
        .args(FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={},{}", window.0, window.1))
        .args(extra)
        .arg(url)
        .current_dir(work)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&stdout_path).expect("the browser's stdout file"))
        .stderr(std::fs::File::create(&stderr_path).expect("the browser's stderr file"))
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", chromium.display()));
    let stderr = || std::fs::read_to_string(&stderr_path).unwrap_or_default();
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("the browser's status") {
            break status;
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium did not finish in {} s; stderr:\n{}",
                TIMEOUT.as_secs(),
                stderr()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(
        status.success(),
        "chromium failed ({status}); stderr:\n{}",
        stderr()
    );
    std::fs::read_to_string(&stdout_path).expect("the browser's stdout")
}

/// The DOM of `page` after it is loaded and laid out (`--dump-dom`), as
/// HTML text. See [`run`] for the arguments and the panics.
pub fn dump_dom(chromium: &Path, page: &Path, window: (u32, u32), work: &Path) -> String {
    run(chromium, page, window, &["--dump-dom".to_string()], work)
}

/// [`dump_dom`] of a URL.
pub fn dump_dom_url(chromium: &Path, url: &str, window: (u32, u32), work: &Path) -> String {
    run_url(chromium, url, window, &["--dump-dom".to_string()], work)
}

/// [`screenshot`] of a URL.
pub fn screenshot_url(chromium: &Path, url: &str, window: (u32, u32), work: &Path) -> Image {
    let shot_dir = tempfile::tempdir_in(work).expect("a folder for the screenshot");
    let shot = shot_dir.path().join("shot.png");
    run_url(
        chromium,
        url,
        window,
        &[format!("--screenshot={}", shot.display())],
        work,
    );
    let bytes = std::fs::read(&shot).expect("no screenshot written");
    Image::decode(&bytes)
}

/// A screenshot of `page` in a window of `window` pixels, decoded. See
/// [`run`] for the arguments and the panics.
///
/// # Panics
///
/// Also when the browser writes no screenshot or one that is not an 8-bit
/// RGB or RGBA PNG.
pub fn screenshot(chromium: &Path, page: &Path, window: (u32, u32), work: &Path) -> Image {
    let shot_dir = tempfile::tempdir_in(work).expect("a folder for the screenshot");
    let shot = shot_dir.path().join("shot.png");
    run(
        chromium,
        page,
        window,
        &[format!("--screenshot={}", shot.display())],
        work,
    );
    let bytes = std::fs::read(&shot).expect("no screenshot written");
    Image::decode(&bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_page_is_dumped_and_shot_when_a_browser_is_there() {
        let Some(chromium) = find_or_skip("a_page_is_dumped_and_shot_when_a_browser_is_there")
        else {
            return;
        };
        let dir = tempfile::tempdir().unwrap();
        let page = dir.path().join("page.html");
        std::fs::write(
            &page,
            "<!DOCTYPE html><html><body style=\"margin:0;background:#00ff00\">\
             <p id=\"probe\">testkit probe</p></body></html>",
        )
        .unwrap();
        let dom = dump_dom(&chromium, &page, (320, 240), dir.path());
        assert!(dom.contains("<p id=\"probe\">testkit probe</p>"), "{dom}");
        let shot = screenshot(&chromium, &page, (320, 240), dir.path());
        assert_eq!((shot.width, shot.height), (320, 240));
        let green = shot.pixels().filter(|p| *p == [0, 255, 0]).count();
        assert!(green > 320 * 200, "{green} green pixels");
        // The runs leave nothing in the work folder but the page.
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "{left:?}");
    }
}
