//! `report.html` and `plots/*.svg` of a run, from its [`RunRecord`]: the
//! ship's motion at the station, the deck reactions, the MII indices
//! against their thresholds with each mode's events shaded, the centre of
//! pressure in the footprint, the joint and load angles, the link force,
//! and the animation of the deck. [`run_figures`] and [`run_animation`]
//! compute; [`write_run_report`] writes.

use super::record::{MOTION_SERIES, Reduced, RunRecord, SceneFrames};
use crate::case::Case;
use crate::error::{Error, Result};
use crate::outdir::OutputDir;
use criteria::events::{MiiEvent, Mode};
use reports::{
    AnimShape, Animation, Column, Level, Line, Outline, Panel, PlanPlot, PointSet, Readout,
    ReportPage, Rgb, ShapeKind, SummaryItem, Table, TimeSeriesPlot,
};

/// Rows of `events.csv` shown in the report.
pub const REPORT_EVENTS: usize = 200;

/// One plot of a run.
pub enum Plot {
    /// Quantities against time.
    Series(TimeSeriesPlot),
    /// The centre of pressure in the footprint.
    Xy(PlanPlot),
}

/// A plot with its file stem (under `plots/`) and caption.
pub struct Figure {
    /// File stem, e.g. `"indices"`.
    pub stem: &'static str,
    /// The report's caption.
    pub caption: String,
    /// The plot.
    pub plot: Plot,
}

impl Figure {
    fn svg(&self) -> Result<String> {
        Ok(match &self.plot {
            Plot::Series(p) => p.render_svg()?,
            Plot::Xy(p) => p.render_svg()?,
        })
    }
}

/// The columns of a reduced record by name.
struct Cols<'a>(&'a [(String, Vec<(f64, f64)>)]);

impl Cols<'_> {
    /// The line of column `name`, its values times `scale`, labelled
    /// `label`; `None` when the run has no such column or too few points.
    fn line(&self, name: &str, label: &str, scale: f64) -> Option<Line> {
        let (_, pts) = self.0.iter().find(|(n, _)| n == name)?;
        (pts.len() >= 2).then(|| Line {
            label: label.to_string(),
            points: pts.iter().map(|&(t, v)| (t, v * scale)).collect(),
        })
    }

    /// A panel of the columns `(name, label)` found, or `None` when none is.
    fn panel(&self, name: &str, unit: &str, cols: &[(&str, &str)], scale: f64) -> Option<Panel> {
        let lines: Vec<Line> = cols
            .iter()
            .filter_map(|(c, l)| self.line(c, l, scale))
            .collect();
        (!lines.is_empty()).then(|| Panel::new(name, unit, lines))
    }
}

/// The events of `mode` as time bands (s).
fn bands(events: &[MiiEvent], mode: Mode) -> Vec<(f64, f64)> {
    events
        .iter()
        .filter(|e| e.mode == mode)
        .map(|e| (e.start, e.end))
        .collect()
}

/// The plots of a run: from the reduced columns, the frames' ship motion
/// and centre of pressure, and the MII events. A plot whose columns the run
/// does not have is left out.
pub fn run_figures(
    case: &Case,
    reduced: &Reduced,
    record: &RunRecord<'_>,
    events: &[MiiEvent],
) -> Result<Vec<Figure>> {
    let c = Cols(&reduced.series);
    let mut out = vec![];
    let deg = 180.0 / std::f64::consts::PI;
    if record.frame_t.len() >= 2 {
        let line = |k: usize| Line {
            label: MOTION_SERIES[k].0.to_string(),
            points: record
                .frame_t
                .iter()
                .copied()
                .zip(record.motion[k].iter().copied())
                .collect(),
        };
        let panels = vec![
            Panel::new(
                "ship roll, pitch, yaw",
                "deg",
                vec![line(0), line(1), line(2)],
            ),
            Panel::new("heave of the station point A (IN z)", "m", vec![line(3)]),
            Panel::new(
                "acceleration of A (MO axes, without gravity)",
                "m/s²",
                vec![line(4), line(5), line(6)],
            ),
        ];
        let every = reduced.frame_step as f64 * case.run.dt;
        out.push(Figure {
            stem: "ship_motion",
            caption: format!(
                "Ship motion at the station, sampled every {} s (the animation's frames)",
                reports::render::format_number(every, 4)
            ),
            plot: Plot::Series(TimeSeriesPlot::panels(
                "Ship motion at the station",
                panels,
            )?),
        });
    }
    let mut reactions = vec![];
    let forces = [("Fx", "Fx"), ("Fy", "Fy"), ("Fz", "Fz")];
    let moments = [("Mx", "Mx"), ("My", "My"), ("Mz", "Mz")];
    reactions.extend(c.panel("deck force on the person (MO)", "N", &forces, 1.0));
    reactions.extend(c.panel("deck moment on the person at A (MO)", "N m", &moments, 1.0));
    let load_f = [("load_Fx", "Fx"), ("load_Fy", "Fy"), ("load_Fz", "Fz")];
    let load_m = [("load_Mx", "Mx"), ("load_My", "My"), ("load_Mz", "Mz")];
    reactions.extend(c.panel("deck force on the load (MO)", "N", &load_f, 1.0));
    reactions.extend(c.panel("deck moment on the load (MO)", "N m", &load_m, 1.0));
    reactions.extend(c.panel("link force", "N", &[("link_force", "tension")], 1.0));
    if !reactions.is_empty() {
        out.push(Figure {
            stem: "reactions",
            caption: "Deck reactions (and the link force), every sample's extremes kept".into(),
            plot: Plot::Series(TimeSeriesPlot::panels("Deck reactions", reactions)?),
        });
    }
    if let Some(p) = &case.person {
        let th = &p.thresholds;
        let index = |name: &str, unit: &str, col: &str, level: f64, mode: Mode| {
            c.panel(name, unit, &[(col, col)], 1.0).map(|mut panel| {
                panel.levels.push(Level {
                    label: format!("threshold {}", reports::render::format_number(level, 3)),
                    value: level,
                });
                panel.bands = bands(events, mode);
                panel.band_label = format!("{} MII", mode.name());
                panel
            })
        };
        let mut panels = vec![];
        panels.extend(index(
            "sliding index |F_h|/Fz",
            "-",
            "slide",
            th.slide,
            Mode::Slide,
        ));
        panels.extend(index(
            "frontal tipping index |Mx|/Fz",
            "m",
            "tip_frontal",
            th.tip_frontal,
            Mode::TipFrontal,
        ));
        panels.extend(index(
            "sagittal tipping index |My|/Fz",
            "m",
            "tip_sagittal",
            th.tip_sagittal,
            Mode::TipSagittal,
        ));
        panels.extend(index("yaw index |Mz|/Fz", "m", "yaw", th.yaw, Mode::Yaw));
        if p.footprint.is_some()
            && let Some(mut panel) = c.panel(
                "CoP margin to the footprint edge (inside > 0)",
                "m",
                &[("footprint_margin", "margin")],
                1.0,
            )
        {
            panel.levels.push(Level {
                label: "edge".into(),
                value: 0.0,
            });
            panel.bands = bands(events, Mode::Footprint);
            panel.band_label = "footprint MII".into();
            panels.push(panel);
        }
        if !panels.is_empty() {
            out.push(Figure {
                stem: "indices",
                caption: "MII indices against their thresholds; each mode's events shaded".into(),
                plot: Plot::Series(TimeSeriesPlot::panels(
                    "MII indices and thresholds",
                    panels,
                )?),
            });
        }
        let outline = p.footprint.as_ref().map(|f| Outline {
            label: "footprint".into(),
            vertices: f.vertices().iter().map(|v| (v.x, v.y)).collect(),
        });
        if !record.cop.is_empty() {
            out.push(Figure {
                stem: "cop",
                caption: "Centre of pressure at the animation's frames, in the footprint (MO axes from A)"
                    .into(),
                plot: Plot::Xy(PlanPlot::new(
                    "Centre of pressure in the footprint",
                    "x, MO from A (m)",
                    "y, MO from A (m)",
                    outline.into_iter().collect(),
                    vec![PointSet {
                        label: "CoP".into(),
                        points: record.cop.clone(),
                    }],
                    0.5,
                )?),
            });
        }
    }
    let mut angles = vec![];
    angles.extend(c.panel(
        "person joint angles",
        "deg",
        &[("qi", "qi (roll joint)"), ("qj", "qj (pitch joint)")],
        deg,
    ));
    angles.extend(c.panel(
        "ankle torques",
        "N m",
        &[("tau_i", "tau_i"), ("tau_j", "tau_j")],
        1.0,
    ));
    angles.extend(c.panel(
        "load angles",
        "deg",
        &[("load_qi", "load qi"), ("load_qj", "load qj")],
        deg,
    ));
    angles.extend(c.panel("cart travel", "m", &[("cart_x", "cart x")], 1.0));
    angles.extend(c.panel(
        "cart upper-body angle",
        "deg",
        &[("cart_phi", "cart phi")],
        deg,
    ));
    if !angles.is_empty() {
        out.push(Figure {
            stem: "angles",
            caption: "Pendulum and load angles (and the ankle torques)".into(),
            plot: Plot::Series(TimeSeriesPlot::panels("Pendulum and load angles", angles)?),
        });
    }
    Ok(out)
}

/// Whether any event is under way at `t` (s) (events sorted by start).
fn in_event(events: &[MiiEvent], t: f64) -> bool {
    events.iter().any(|e| e.start <= t && t <= e.end)
}

/// The animation of the deck, person and load at the record's frames;
/// `None` with fewer than 2 frames. The person is drawn in the alert
/// colour while any MII is under way.
pub fn run_animation(record: &RunRecord<'_>, events: &[MiiEvent]) -> Result<Option<Animation>> {
    let t = &record.frame_t;
    if t.len() < 2 {
        return Ok(None);
    }
    let SceneFrames {
        deck,
        person,
        person_cg,
        cop,
        load_line,
        load_body,
        link,
        link_force,
    } = &record.scene;
    let alert: Vec<bool> = t.iter().map(|&t| in_event(events, t)).collect();
    let mut shapes = vec![AnimShape {
        label: "deck at the station".into(),
        kind: ShapeKind::Line,
        colour: Rgb(70, 70, 70),
        frames: deck.clone(),
        alert: vec![],
    }];
    if !person.is_empty() {
        shapes.push(AnimShape {
            label: "person".into(),
            kind: ShapeKind::Polygon,
            colour: Rgb(31, 119, 180),
            frames: person.clone(),
            alert: alert.clone(),
        });
        shapes.push(AnimShape {
            label: "person's CG".into(),
            kind: ShapeKind::Dot { radius_m: 0.04 },
            colour: Rgb(20, 40, 90),
            frames: person_cg.clone(),
            alert: vec![],
        });
        shapes.push(AnimShape {
            label: "centre of pressure".into(),
            kind: ShapeKind::Dot { radius_m: 0.03 },
            colour: Rgb(255, 127, 14),
            frames: cop.clone(),
            alert: vec![],
        });
    }
    if !load_line.is_empty() {
        shapes.push(AnimShape {
            label: "load: suspension or deck".into(),
            kind: ShapeKind::Line,
            colour: Rgb(44, 160, 44),
            frames: load_line.clone(),
            alert: vec![],
        });
        let body_kind = if load_body.first().is_some_and(|f| f.len() == 1) {
            ShapeKind::Dot { radius_m: 0.08 }
        } else {
            ShapeKind::Polygon
        };
        shapes.push(AnimShape {
            label: "load".into(),
            kind: body_kind,
            colour: Rgb(44, 160, 44),
            frames: load_body.clone(),
            alert: vec![],
        });
    }
    let linked = link.len() == t.len();
    if linked {
        shapes.push(AnimShape {
            label: "link: person to load (force in the readout)".into(),
            kind: ShapeKind::Line,
            colour: Rgb(148, 103, 189),
            frames: link.clone(),
            alert: vec![],
        });
    }
    let mut anim = Animation::new(
        "The deck at the station, seen along MO x (MO +y to the right)",
        t.clone(),
        shapes,
    )?;
    if linked {
        anim = anim.with_readout(Readout {
            label: "link force".into(),
            unit: "N".into(),
            decimals: 0,
            values: link_force.clone(),
        })?;
    }
    Ok(Some(anim))
}

/// The rates of `summary.json` (`mii_per_min`) as a table.
fn rates_table(summary: &serde_json::Value) -> Result<Option<Table>> {
    let Some(by_mode) = summary["mii_per_min"].as_object() else {
        return Ok(None);
    };
    let (mut mode, mut count, mut rate, mut lo, mut hi) = (vec![], vec![], vec![], vec![], vec![]);
    for (m, r) in by_mode {
        mode.push(m.clone());
        count.push(r["count"].as_u64().unwrap_or(0));
        rate.push(r["per_min"].as_f64());
        lo.push(r["ci95_low"].as_f64());
        hi.push(r["ci95_high"].as_f64());
    }
    Ok(Some(Table::new(vec![
        Column::str("mode", mode),
        Column::u64("events", count),
        Column::f64_nullable("per_min", rate),
        Column::f64_nullable("ci95_low_per_min", lo),
        Column::f64_nullable("ci95_high_per_min", hi),
    ])?))
}

/// The first [`REPORT_EVENTS`] events as a table.
fn events_table(events: &[MiiEvent]) -> Result<Table> {
    let e = &events[..events.len().min(REPORT_EVENTS)];
    Ok(Table::new(vec![
        Column::f64("start_s", e.iter().map(|e| e.start).collect()),
        Column::f64("end_s", e.iter().map(|e| e.end).collect()),
        Column::str("mode", e.iter().map(|e| e.mode.name()).collect()),
        Column::f64("peak", e.iter().map(|e| e.peak).collect()),
    ])?)
}

/// Writes `plots/<stem>.svg` for every figure and `report.html` into the
/// run's output folder.
pub fn write_run_report(
    case: &Case,
    record: &mut RunRecord<'_>,
    events: &[MiiEvent],
    summary: &serde_json::Value,
    dir: &OutputDir,
) -> Result<()> {
    let reduced = record.reduce();
    let figures = run_figures(case, &reduced, record, events)?;
    let animation = run_animation(record, events)?;
    let plots = dir.file("plots");
    std::fs::create_dir_all(&plots).map_err(|e| Error::io(&plots, e))?;
    let name = case
        .path
        .file_name()
        .map_or_else(|| "case".to_string(), |n| n.to_string_lossy().into_owned());
    let mut page = ReportPage::new(format!("mii run: {name}"));
    page.subtitle(format!(
        "mii {}, {}",
        env!("CARGO_PKG_VERSION"),
        summary["motion"].as_str().unwrap_or("")
    ));
    let num = |k: &str| summary[k].as_f64().unwrap_or(0.0);
    let mut items = vec![
        SummaryItem::number("Duration", num("duration_s"), "s"),
        SummaryItem::number("Output step", case.run.dt, "s"),
        SummaryItem::number("Rows", reduced.rows as f64, ""),
        SummaryItem::number("MII events", events.len() as f64, ""),
    ];
    if let Some(total) = summary["mii_total"]["per_min"].as_f64() {
        items.push(SummaryItem::number("MII rate (total)", total, "/min"));
    }
    if let Some(f) = summary["model"]["max_link_force_n"]
        .as_f64()
        .filter(|f| *f > 0.0)
    {
        items.push(SummaryItem::number("Largest link force", f, "N"));
    }
    page.section("Summary").summary("Run", &items);
    if let Some(t) = rates_table(summary)? {
        page.table("MII rates by mode (95% intervals)", &t, None);
    }
    if let Some(a) = &animation {
        page.section("Animation");
        page.paragraph(
            "The deck at the station and the person (and load) on it, from the run's own data; \
             the person turns red while an MII is under way. Play, pause, pick a frame or a speed.",
        );
        page.begin_figures();
        page.animation("Animation of the run", a);
        page.end_figures();
    }
    page.section("Plots");
    page.begin_figures();
    for f in &figures {
        let svg = f.svg()?;
        let path = plots.join(format!("{}.svg", f.stem));
        reports::write_bytes_atomic_with(&path, svg.as_bytes(), reports::Durability::Staged)?;
        page.figure_svg(&f.caption, &svg)?;
    }
    page.end_figures();
    page.section("Events");
    if events.is_empty() {
        page.paragraph("No MII event.");
    } else {
        page.table_head(
            "MII events (all in events.csv)",
            &events_table(events)?,
            events.len(),
        );
    }
    page.section("Inputs");
    match std::fs::read_to_string(&case.path) {
        Ok(text) => page.code_block("Case file", &text),
        Err(e) => page.paragraph(&format!("The case file could not be read again: {e}")),
    };
    page.key_values(
        "Station",
        &[
            (
                "position (SH from G, m)",
                format!("{:?}", case.station.position.to_array()),
            ),
            (
                "beta (deg)",
                reports::render::format_number(case.station.beta.to_degrees(), 6),
            ),
        ],
    );
    page.write(&dir.file("report.html"))?;
    Ok(())
}
