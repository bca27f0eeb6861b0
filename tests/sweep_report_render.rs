//! End to end: run a tiny study with `mii-sweep` (plots on), open the
//! `report.html` it wrote in headless Chromium, and check the rendered DOM
//! holds the study's polar SVG figures, its operability table and its
//! inputs, and that the screenshot is not blank and shows the polars' cell
//! colours.
//!
//! Chromium is found and run by `testkit::chromium`, as in the `reports`
//! crate's browser test: `$CHROMIUM`, else `chromium`, `chromium-browser`,
//! `google-chrome` or `google-chrome-stable` on `PATH`. When the browser is
//! missing the test fails if `CI` is set, and is skipped with a notice
//! otherwise.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use testkit::chromium;

const WINDOW: (u32, u32) = (1280, 2200);

/// The tiny study: 3 stations x 4 headings x 2 speeds x 2 sea states = 48
/// cases, spectral method. The comment line checks that the inputs are
/// escaped in the page.
const STUDY: &str = r#"
title = "Render check: tiny frigate study"
headings_deg = { from = 0.0, to = 270.0, step = 90.0 }
method = "spectral"
seed = 3

# inputs <check> & co
[ship]
rao = "builtin:frigate"
lpp = 124.5
speeds_kn = [0.0, 15.0]

[seaway]
area = "north-atlantic"
sea_states = [4, 6]

[[stations]]
name = "bridge"
position = [22.0, 0.0, 14.0]
roles = ["bridge"]

[[stations]]
name = "flight-deck"
position = [-50.0, 0.0, 5.5]

[[stations]]
name = "bow"
position = [55.0, 0.0, 8.5]

[criteria]
set = "stanag4154"

[output]
dir = "study-out"
plots = true
"#;

const STATIONS: [&str; 3] = ["bridge", "flight-deck", "bow"];

/// Runs the study in `dir` with the `mii-sweep` binary; returns the output
/// folder.
fn run_study(dir: &Path) -> PathBuf {
    let study = dir.join("study.toml");
    std::fs::write(&study, STUDY).unwrap();
    let out = dir.join("result");
    let o = Command::new(env!("CARGO_BIN_EXE_mii-sweep"))
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .output()
        .expect("mii-sweep starts");
    assert!(
        o.status.success(),
        "mii-sweep failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

/// The `#RRGGBB` fills of the `<polygon>` elements (the polar cells) in
/// `markup`, as RGB.
fn polygon_fills(markup: &str) -> HashSet<[u8; 3]> {
    let mut fills = HashSet::new();
    for element in markup.split("<polygon").skip(1) {
        let element = &element[..element.find('>').unwrap_or(element.len())];
        let Some(at) = element.find("fill=\"#") else {
            continue;
        };
        let hex = &element[at + 7..];
        if hex.len() >= 6 {
            let byte = |k: usize| u8::from_str_radix(&hex[2 * k..2 * k + 2], 16);
            if let (Ok(r), Ok(g), Ok(b)) = (byte(0), byte(1), byte(2)) {
                fills.insert([r, g, b]);
            }
        }
    }
    fills
}

#[test]
fn sweep_report_renders_in_headless_chromium() {
    let Some(browser) = chromium::find_or_skip("sweep_report_renders_in_headless_chromium") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = run_study(dir.path());
    let page = out.join("report.html");
    let html = std::fs::read_to_string(&page).expect("the sweep wrote report.html");
    // Self-contained: no reference outside the page (the SVG namespaces
    // aside), no script, no stylesheet link.
    let no_ns = html
        .replace("xmlns=\"http://www.w3.org/2000/svg\"", "")
        .replace("xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "");
    assert!(
        !no_ns.contains("://"),
        "the page refers to something outside itself"
    );
    assert!(!html.contains("<script") && !html.contains("<link"));

    // The DOM as rendered.
    let dom = chromium::dump_dom(&browser, &page, WINDOW, dir.path());
    assert!(
        dom.contains("Render check: tiny frigate study"),
        "no study title in the DOM"
    );

    // The polars: one inline SVG figure per station (all criteria), drawn
    // in the colours of the sweep's plots/<station>__all.svg.
    assert_eq!(
        dom.matches("<svg").count(),
        STATIONS.len(),
        "one inline polar SVG per station"
    );
    assert_eq!(dom.matches("<figure").count(), STATIONS.len());
    let fills = polygon_fills(&dom);
    assert!(fills.len() >= 2, "polar cells in the DOM: {fills:?}");
    for st in STATIONS {
        let title = format!("{st}: limiting Hs (all criteria)");
        assert!(dom.contains(&title), "polar title {title:?} in the DOM");
        assert!(
            dom.contains(&format!("{st}: limiting Hs, all criteria</figcaption>")),
            "{st}: figure caption"
        );
        let file = std::fs::read_to_string(out.join("plots").join(format!("{st}__all.svg")))
            .expect("the polar's SVG file");
        let file_fills = polygon_fills(&file);
        assert!(!file_fills.is_empty(), "{st}: cells in the SVG file");
        assert!(
            file_fills.is_subset(&fills),
            "{st}: the file's cell colours are in the page"
        );
    }
    assert!(dom.contains("Limiting Hs (m)"), "polar legend text");

    // The operability table: the header of operability.csv, and one row per
    // line of it (the report shows up to 2000).
    let csv = std::fs::read_to_string(out.join("operability.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let rows = lines.filter(|l| !l.is_empty()).count();
    // One row per (station, person, footprint, speed, heading).
    assert!(
        rows > 0 && rows % (STATIONS.len() * 4 * 2) == 0 && rows <= 2000,
        "{rows} operability rows"
    );
    assert!(dom.contains("<table"), "no table in the DOM");
    let table = &dom[dom.find("<table").unwrap()..];
    let table = &table[..table.find("</table>").expect("a closed table")];
    for name in &header {
        assert!(
            table.contains(&format!("<th>{}</th>", name.trim_matches('"'))),
            "column {name} in the table"
        );
    }
    assert_eq!(
        table.matches("<tr>").count(),
        rows + 1,
        "header and {rows} rows"
    );
    for st in STATIONS {
        assert!(
            table.contains(&format!("<td>{st}</td>")),
            "{st} in the table"
        );
    }

    // The study's inputs, verbatim and escaped.
    assert!(dom.contains("<pre>"), "the study file in a <pre>");
    assert!(
        dom.contains("# inputs &lt;check&gt; &amp; co"),
        "escaped input"
    );
    assert!(dom.contains("rao = \"builtin:frigate\""), "the ship's RAOs");
    assert!(dom.contains("sea_states = [4, 6]"));

    // The screenshot is the window's size and not blank, and shows the
    // polars' cells in their colours.
    let shot = chromium::screenshot(&browser, &page, WINDOW, dir.path());
    assert_eq!((shot.width, shot.height), WINDOW);
    let (ink, colours) = shot.ink(240);
    assert!(ink > 0.05, "screenshot nearly blank: {ink:.3} inked");
    assert!(colours > 100, "only {colours} colours");
    let cell_pixels = shot
        .pixels()
        .filter(|p| {
            fills
                .iter()
                .any(|f| f.iter().zip(p).all(|(a, b)| a.abs_diff(*b) <= 2))
        })
        .count();
    assert!(
        cell_pixels > 20_000,
        "polar cells on screen: {cell_pixels} pixels of the cells' colours"
    );
}
