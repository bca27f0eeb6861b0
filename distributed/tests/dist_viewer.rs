//! `mii view` in headless Chromium: the page served by the viewer shows the
//! person and the load on the moving deck, the indices against their
//! thresholds, the link force and the events, live: two screenshots taken a
//! second apart differ in the scene, the time shown advances, and the
//! page's colours are those of the bodies.

mod support;

use std::time::{Duration, Instant};
use support::*;
use testkit::chromium;

const WINDOW: (u32, u32) = (1280, 900);

/// Pixels of `shot` within `tol` of `colour`.
fn count(shot: &testkit::png::Image, colour: [u8; 3], tol: u8) -> usize {
    shot.pixels()
        .filter(|p| p.iter().zip(colour).all(|(a, b)| a.abs_diff(b) <= tol))
        .count()
}

/// The time the page shows (`data-t` of its body).
fn shown_t(dom: &str) -> f64 {
    let at = dom.find("data-t=\"").expect("the body's data-t") + 8;
    dom[at..at + dom[at..].find('"').unwrap()]
        .parse()
        .unwrap_or(-1.0)
}

#[test]
fn the_live_viewer_page_shows_the_run_as_it_goes() {
    let Some(browser) = chromium::find_or_skip("the_live_viewer_page_shows_the_run_as_it_goes")
    else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = write_case(dir.path(), "view", &pendulum_case(300.0, &out));
    let s = session("view");
    let port = free_port();
    let http = free_port();
    let coord = coordinator(&case, &out, &s, port, &["--pace", "realtime"]);
    let units: Vec<_> = ROLES
        .iter()
        .map(|r| (*r, unit(r, &case, &s, port, &[])))
        .collect();
    let mut viewer = viewer(&s, port, http);
    let start = Instant::now();
    loop {
        let v: serde_json::Value = serde_json::from_str(&http_get(http, "/state")).unwrap();
        if v["frame"]["t"].as_f64().unwrap_or(0.0) > 1.0 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no frame: {v}");
        std::thread::sleep(Duration::from_millis(100));
    }
    let url = format!("http://127.0.0.1:{http}/");
    let dom1 = chromium::dump_dom_url(&browser, &url, WINDOW, dir.path());
    let shot1 = chromium::screenshot_url(&browser, &url, WINDOW, dir.path());
    std::thread::sleep(Duration::from_millis(1500));
    let shot2 = chromium::screenshot_url(&browser, &url, WINDOW, dir.path());
    let dom2 = chromium::dump_dom_url(&browser, &url, WINDOW, dir.path());

    // The page's content: the scene's legend, the four indices with their
    // thresholds, the link force, the units' events list, the state.
    for needle in [
        "person",
        "centre of pressure",
        "load",
        "id=\"idx-slide\"",
        "id=\"idx-tip_frontal\"",
        "threshold 0.120",
        "N</span>",
        "state running",
    ] {
        assert!(dom1.contains(needle), "no {needle:?} in the page:\n{dom1}");
    }
    // Live: the time shown advances between the two loads.
    let (t1, t2) = (shown_t(&dom1), shown_t(&dom2));
    assert!(t1 > 1.0 && t2 > t1 + 1.0, "shown times {t1} then {t2}");
    // The bodies are drawn in their colours (person blue or alert red,
    // load green), and the two pictures differ where the scene moves.
    let blue = count(&shot1, [31, 119, 180], 40) + count(&shot1, [214, 39, 40], 30);
    let green = count(&shot1, [44, 160, 44], 40);
    assert!(blue > 200, "{blue} person pixels");
    assert!(green > 50, "{green} load pixels");
    assert_eq!((shot1.width, shot1.height), (shot2.width, shot2.height));
    let mut changed = 0usize;
    for y in 0..shot1.height {
        for x in 0..shot1.width {
            if shot1.pixel(x, y) != shot2.pixel(x, y) {
                changed += 1;
            }
        }
    }
    assert!(changed > 500, "only {changed} pixels changed in 1.5 s");

    assert!(ctl("stop", &s, port).status.success());
    let o = wait(coord, "the coordinator", Duration::from_secs(60));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (r, u) in units {
        let _ = wait(u, r, Duration::from_secs(30));
    }
    viewer.kill();
}
