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
    // Every polar inlined: per station, all criteria and each criterion
    // (fewer than 60 per-criterion polars).
    let svg_files = std::fs::read_dir(out.join("plots"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert!(svg_files > 2 * STATIONS.len(), "{svg_files} polars");
    assert_eq!(
        dom.matches("<svg").count(),
        svg_files,
        "one inline SVG per polar"
    );
    assert_eq!(dom.matches("<figure").count(), svg_files);
    for st in STATIONS {
        let title = format!("{st}: limiting Hs (mii_rate)");
        assert!(
            dom.contains(&title),
            "per-criterion polar {title:?} in the DOM"
        );
    }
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
    let table = &dom[dom
        .find("<caption>Limiting sea state, criterion and percent time operable</caption>")
        .expect("the operability table")..];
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

/// Two persons (default and tuned thresholds) at one station over an
/// Hs x Tp scatter diagram: the comparison and the envelope.
const COMPARE_STUDY: &str = r#"
title = "Render check: comparison and envelope"
headings_deg = { from = 0.0, to = 180.0, step = 45.0 }
method = "spectral"
seed = 3

[ship]
rao = "builtin:frigate"
lpp = 124.5
speeds_kn = [0.0]
symmetric = true

[seaway]
scatter = "scatter.csv"

[[stations]]
name = "flight-deck"
position = [-50.0, 0.0, 5.5]

[[persons]]
name = "default"
model = "graham"
mass = 78.0
inertia = [47.2, 47.2, 1.0]
cg = [0.0, 0.0, 0.9]
gravity = 9.81

[[persons]]
name = "tuned"
model = "graham"
mass = 78.0
inertia = [47.2, 47.2, 1.0]
cg = [0.0, 0.0, 0.9]
gravity = 9.81
thresholds = { slide = 0.7, tip_frontal = 0.17, tip_sagittal = 0.12, yaw = 0.1575 }

[criteria]
set = "stanag4154"

[output]
dir = "study-out"
"#;

const SCATTER: &str = "# cells: count
hs_m\\tp_s, 6, 9, 12
1.0, 100, 200, 80
2.5, 40, 200, 150
4.0, 0, 60, 120
5.5, 0, 10, 50
";

#[test]
fn sweep_comparison_and_envelope_render_in_headless_chromium() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("study.toml"), COMPARE_STUDY).unwrap();
    std::fs::write(dir.path().join("scatter.csv"), SCATTER).unwrap();
    let out = dir.path().join("result");
    let o = Command::new(env!("CARGO_BIN_EXE_mii-sweep"))
        .arg(dir.path().join("study.toml"))
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .output()
        .expect("mii-sweep starts");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = out.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let figures = [
        "flight-deck: limiting Hs by variant at 0 kn",
        "flight-deck (person default): limiting Hs against Tp at 0 kn",
        "flight-deck (person tuned): limiting Hs against Tp at 0 kn",
    ];
    for f in figures {
        assert!(html.contains(f), "{f}");
    }
    let Some(browser) =
        chromium::find_or_skip("sweep_comparison_and_envelope_render_in_headless_chromium")
    else {
        return;
    };
    let dom = chromium::dump_dom(&browser, &page, WINDOW, dir.path());
    for text in figures.iter().copied().chain([
        "Comparisons: persons and loads side by side",
        "flight-deck: 2 variants (person default, load none; person tuned, load none)",
        "person tuned, load none",
        "heading (deg)",
        "Limiting Hs against Tp",
        "peak period Tp (s)",
        "heading 90 deg",
        "<td>index_difference_pp</td>",
    ]) {
        assert!(
            dom.contains(text)
                || dom.contains(&text.replace("<td>", "<th>").replace("</td>", "</th>")),
            "{text:?} in the DOM"
        );
    }
    // The comparison's and the envelopes' lines are on screen in the first
    // two line colours (blue and red) of the line plots, which the polars'
    // colour scale does not use.
    let shot = chromium::screenshot(&browser, &page, (1280, 4000), dir.path());
    let near = |c: [u8; 3]| {
        shot.pixels()
            .filter(|p| p.iter().zip(c).all(|(a, b)| a.abs_diff(b) <= 3))
            .count()
    };
    assert!(
        near([31, 119, 180]) > 150,
        "blue lines: {}",
        near([31, 119, 180])
    );
    assert!(
        near([214, 39, 40]) > 150,
        "red lines: {}",
        near([214, 39, 40])
    );
}
