//! End to end: `mii run` writes `report.html` and `plots/*.svg`; headless
//! Chromium shows the plots with their axes and legends, and the animation
//! plays (its frame counter advances, and two screenshots taken at
//! different times differ in the animation's picture).
//!
//! Two cases: the seed's Table 1 block under a multi-sine motion (indices
//! crossing their thresholds, so events are shaded), and a controlled
//! pendulum holding a slung load by a rope (joint and load angles, link
//! force). The browser is found as in `tests/sweep_report_render.rs`
//! (`testkit::chromium`): skipped with a notice when missing, unless `CI` is
//! set.

use std::path::{Path, PathBuf};
use std::process::Command;

use testkit::chromium;

const WINDOW: (u32, u32) = (1280, 2400);

const MOTION: &str = r#"
[motion]
sines = [
  { dof = "y",     amplitude = 0.45,  omega = 0.62, phase = 1.1 },
  { dof = "z",     amplitude = 0.75,  omega = 0.70, phase = 0.0 },
  { dof = "roll",  amplitude = 0.160, omega = 0.60, phase = 0.9 },
  { dof = "roll",  amplitude = 0.030, omega = 0.78, phase = 3.3 },
  { dof = "pitch", amplitude = 0.030, omega = 0.72, phase = 1.7 },
]
"#;

/// The Table 1 block, rolled hard enough to tip.
fn block_case(out: &Path) -> String {
    format!(
        r#"
[run]
duration = 40.0
dt = 0.01
output = "{}"
{MOTION}
[station]
position = [-50.0, 2.0, 6.44]
beta_deg = 0.0

[stability]
model = "graham"
cg = [0.0, 0.0, 0.9]
footprint = [[0.15, 0.12], [-0.15, 0.12], [-0.15, -0.12], [0.15, -0.12]]
thresholds = {{ slide = 0.7, tip_frontal = 0.12, tip_sagittal = 0.15, yaw = 0.10 }}
"#,
        out.display()
    )
}

/// A controlled pendulum holding a slung load.
fn pendulum_case(out: &Path) -> String {
    format!(
        r#"
[run]
duration = 20.0
dt = 0.01
output = "{}"
{MOTION}
[station]
position = [-50.0, 2.0, 6.44]

[stability]
model = "pendulum"
controller_gains = {{ ak = [2472.22, 2472.22], ac = [1972.22, 1972.22] }}
joint_limits_deg = [[-60.0, 60.0], [-60.0, 60.0]]
torque_limits = [400.0, 400.0]
fall_angle_deg = 30.0
on_fall = "continue"

[load]
model = "pendulum"
position = [-50.0, 3.0, 8.98]
mass = 20.0
inertia = [0.5, 0.5, 0.5]
cg = [0.0, 0.0, -1.5]
joint_damping = [2.0, 2.0]

[link]
person_point = [0.0, 0.4, 1.0]
load_point = [0.0, 0.0, -1.5]
stiffness_tension = 5000.0
damping_tension = 50.0
mode = "tension"
force_limit = 400.0
"#,
        out.display()
    )
}

/// Writes the case `text` to `dir/<name>.toml` and runs it; returns the
/// output folder.
fn run_case(dir: &Path, name: &str, text: impl Fn(&Path) -> String) -> PathBuf {
    let out = dir.join(format!("{name}-out"));
    let case = dir.join(format!("{name}.toml"));
    std::fs::write(&case, text(&out)).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_mii"))
        .arg("run")
        .arg(&case)
        .arg("--quiet")
        .output()
        .expect("mii starts");
    assert!(
        o.status.success(),
        "mii run {name} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

/// The value of the `data-frame` attribute of the (first) animation in a
/// DOM dump, and the frame counter's `k / n`.
fn frame_of(dom: &str) -> (usize, (usize, usize)) {
    let at = dom.find("data-frame=\"").expect("an animation figure") + 12;
    let attr: usize = dom[at..at + dom[at..].find('"').unwrap()].parse().unwrap();
    let c = dom
        .find("class=\"anim-frame\">frame ")
        .expect("a frame counter")
        + 25;
    let text = &dom[c..c + dom[c..].find('<').unwrap()];
    let (k, n) = text.split_once(" / ").expect("k / n");
    (attr, (k.trim().parse().unwrap(), n.trim().parse().unwrap()))
}

/// Fraction of pixels of `shot` darker than `level` in every channel (text,
/// axes, lines).
fn dark_fraction(shot: &testkit::png::Image, level: u8) -> f64 {
    let n = shot.pixels().count().max(1);
    shot.pixels()
        .filter(|p| p.iter().all(|c| *c < level))
        .count() as f64
        / n as f64
}

/// Pixels of `shot` within `tol` of `colour` in every channel.
fn has_colour(shot: &testkit::png::Image, colour: [u8; 3], tol: u8) -> usize {
    shot.pixels()
        .filter(|p| p.iter().zip(colour).all(|(a, b)| a.abs_diff(b) <= tol))
        .count()
}

#[test]
fn run_report_shows_plots_and_plays_the_animation_in_headless_chromium() {
    let dir = tempfile::tempdir().unwrap();
    let block = run_case(dir.path(), "block", block_case);
    let pendulum = run_case(dir.path(), "pendulum", pendulum_case);

    // The files, whatever the browser.
    for (out, stems) in [
        (&block, &["ship_motion", "reactions", "indices", "cop"][..]),
        (
            &pendulum,
            &["ship_motion", "reactions", "indices", "cop", "angles"][..],
        ),
    ] {
        for s in stems {
            let svg = std::fs::read_to_string(out.join("plots").join(format!("{s}.svg")))
                .unwrap_or_else(|e| panic!("{}: plots/{s}.svg: {e}", out.display()));
            assert!(svg.contains("<svg"), "{s}");
        }
        let html = std::fs::read_to_string(out.join("report.html")).unwrap();
        let no_ns = html
            .replace("xmlns=\"http://www.w3.org/2000/svg\"", "")
            .replace("xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "");
        assert!(!no_ns.contains("://"), "the page refers outside itself");
        assert!(!html.contains("NaN") && !html.contains("Infinity"));
        // One executable script, the player, allowed by its hash.
        let scripts = html.matches("<script").count();
        let data = html.matches("<script type=\"application/json\"").count();
        assert_eq!((scripts, data), (2, 1), "the player and one data block");
        assert!(html.contains(&format!(
            "script-src {};",
            reports::animation::player_hash()
        )));
        assert_eq!(html.matches("<figure").count(), stems.len() + 1);
    }
    let html = std::fs::read_to_string(block.join("report.html")).unwrap();
    for text in [
        "deck force on the person (MO) (N)",
        "frontal tipping index |Mx|/Fz (m)",
        "threshold 0.12",
        "tip_frontal MII",
        "Centre of pressure in the footprint",
        "heave of the station point A (IN z) (m)",
        "t (s)",
    ] {
        assert!(html.contains(text), "block report: {text:?}");
    }
    let html = std::fs::read_to_string(pendulum.join("report.html")).unwrap();
    for text in [
        "person joint angles (deg)",
        "load angles (deg)",
        "link force (N)",
    ] {
        assert!(html.contains(text), "pendulum report: {text:?}");
    }

    let link = link_frames(&pendulum);
    assert!(html.contains("link: person to load (force in the readout)"));
    assert!(html.contains(&format!(
        "data-decimals=\"0\">link force = {:.0} N</span>",
        link.force[0]
    )));

    let Some(browser) = chromium::find_or_skip(
        "run_report_shows_plots_and_plays_the_animation_in_headless_chromium",
    ) else {
        return;
    };
    let page = block.join("report.html");

    // The animation plays: the DOM after 3 s of (virtual) time shows a later
    // frame than frame 1, in the counter and in the figure's attribute.
    let dump = |budget_ms: u32| {
        chromium::run(
            &browser,
            &page,
            WINDOW,
            &[
                "--dump-dom".to_string(),
                format!("--virtual-time-budget={budget_ms}"),
            ],
            dir.path(),
        )
    };
    let dom = dump(3000);
    let (attr, (k, n)) = frame_of(&dom);
    assert_eq!(n, 1001, "40 s at 0.04 s a frame");
    assert!(
        k > 1 && attr == k - 1,
        "frame {k} (attribute {attr}) after 3 s"
    );
    // The plots are in the DOM with their legends and axis names.
    assert_eq!(dom.matches("<svg").count(), 5, "4 plots and the animation");
    for text in [
        "tip_frontal MII",
        "threshold 0.12",
        "Fx",
        "t (s)",
        "footprint",
    ] {
        assert!(dom.contains(text), "{text:?} in the DOM");
    }

    // Two screenshots at different times: the page is inked (plots, text),
    // shows the plot lines' blue and the events' shading, and the animation
    // moved between them.
    let shot_at = |budget_ms: u32| {
        let shot_dir = tempfile::tempdir_in(dir.path()).unwrap();
        let file = shot_dir.path().join("shot.png");
        chromium::run(
            &browser,
            &page,
            WINDOW,
            &[
                format!("--screenshot={}", file.display()),
                format!("--virtual-time-budget={budget_ms}"),
            ],
            dir.path(),
        );
        testkit::png::Image::decode(&std::fs::read(&file).expect("a screenshot"))
    };
    // The link's force readout follows the frames: after 3 s of virtual
    // time it shows the force of the frame the counter shows.
    let pdom = chromium::run(
        &browser,
        &pendulum.join("report.html"),
        WINDOW,
        &[
            "--dump-dom".to_string(),
            "--virtual-time-budget=3000".to_string(),
        ],
        dir.path(),
    );
    let (_, (k, _)) = frame_of(&pdom);
    assert!(k > 1, "the pendulum's animation plays");
    let want = format!("link force = {:.0} N", link.force[k - 1]);
    assert!(
        pdom.contains(&want),
        "frame {k}: {want:?} in the DOM; readout: {:?}",
        pdom.find("link force = ")
            .map(|i| &pdom[i..(i + 30).min(pdom.len())])
    );

    let a = shot_at(500);
    let b = shot_at(2500);
    assert_eq!((a.width, a.height), WINDOW);
    let (ink, colours) = a.ink(240);
    assert!(ink > 0.05, "screenshot nearly blank: {ink:.3} inked");
    assert!(colours > 100, "only {colours} colours");
    assert!(dark_fraction(&a, 90) > 0.002, "text and axes");
    assert!(has_colour(&a, [31, 119, 180], 40) > 500, "plot lines");
    let changed = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 30))
        .count();
    assert!(
        changed > 300,
        "the animation moved: {changed} pixels changed"
    );
}

/// The link of a run's animation: its force per frame (the readout).
struct LinkFrames {
    force: Vec<f64>,
}

/// Reads the animation's frames from `report.html` of the run in `out` and
/// checks the link against the run's own files: one segment per frame from
/// the person to the load's link point (here the load's CG, the case's
/// `load_point` being its `cg`, so the segment ends on the load's dot in
/// every frame), its readout the `link_force` of `timeseries.csv` at the
/// frame times.
fn link_frames(out: &Path) -> LinkFrames {
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let at = html
        .find("<script type=\"application/json\" class=\"anim-data\">")
        .expect("animation data")
        + "<script type=\"application/json\" class=\"anim-data\">".len();
    let json: serde_json::Value =
        serde_json::from_str(&html[at..at + html[at..].find("</script>").unwrap()]).unwrap();
    let t: Vec<f64> = json["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let shapes = json["shapes"].as_array().unwrap();
    let link = shapes.last().unwrap();
    let load = &shapes[shapes.len() - 2];
    assert_eq!(link["n"], 2, "the link is a segment");
    assert_eq!(link["frames"].as_u64().unwrap() as usize, t.len());
    assert_eq!(load["n"], 1, "the slung load's dot");
    let lp = link["p"].as_array().unwrap();
    let bp = load["p"].as_array().unwrap();
    let mut moved = 0.0f64;
    for f in 0..t.len() {
        for c in 0..2 {
            let end = lp[4 * f + 2 + c].as_f64().unwrap();
            let bob = bp[2 * f + c].as_f64().unwrap();
            assert!(
                (end - bob).abs() < 1e-9,
                "frame {f}: link end {end}, load {bob}"
            );
        }
        moved = moved.max((lp[4 * f].as_f64().unwrap() - lp[0].as_f64().unwrap()).abs());
    }
    assert!(
        moved > 0.01,
        "the person's end moves with the deck: {moved} m"
    );
    let force: Vec<f64> = json["readouts"][0]
        .as_array()
        .expect("the link force readout")
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(force.len(), t.len());
    // The readout is the link_force column at the frame times.
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "link_force").unwrap();
    let rows: Vec<(f64, f64)> = lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[0].parse().unwrap(), v[col].parse().unwrap())
        })
        .collect();
    let mut j = 0;
    for (f, &tf) in t.iter().enumerate() {
        while (rows[j].0 - tf).abs() > 1e-6 {
            j += 1;
        }
        assert!(
            (rows[j].1 - force[f]).abs() <= 5e-5 + 1e-9 * rows[j].1.abs(),
            "frame {f} at t = {tf}: readout {}, timeseries.csv {}",
            force[f],
            rows[j].1
        );
    }
    assert!(
        force.iter().any(|&f| f > 1.0),
        "the rope pulls at some frame"
    );
    LinkFrames { force }
}
