//! What the coordinator publishes for viewers (`mii/<s>/view/*`, JSON):
//! the run's description (`view/info`), frames of the deck scene with the
//! indices and the link force (`view/frame`, at most 25 a second), events as
//! they happen (`view/event`) and the run's state (`view/state`).
//!
//! The scene is the one of `mii run`'s report animation: the coordinator
//! keeps the same plotting record ([`mii::run::record::RunRecord`], which
//! draws with [`mii::run::scene`]) and sends each new frame's shapes, in the
//! order and colours of the report's animation.

use crate::coordinator::RunOptions;
use crate::keys::{Keys, Role};
use crate::wire::UnitInfo;
use criteria::indices::Indices;
use criteria::thresholds::Thresholds;
use mii::case::Case;
use mii::models::coupled::LoadConfig;
use mii::models::stepper::{Event, EventKind, FallReason, StopSide};
use mii::run::record::RunRecord;
use serde::Serialize;
use serde_json::json;
use std::collections::BTreeMap;

/// The MII indices shown, in the order of [`over_thresholds`].
pub const INDEX_NAMES: [&str; 4] = ["slide", "tip_frontal", "tip_sagittal", "yaw"];

/// Which indices exceed their thresholds (raw index units, as the detector
/// compares them).
pub fn over_thresholds(ix: &Indices, th: &Thresholds) -> [bool; 4] {
    [
        ix.slide > th.slide,
        ix.tip_frontal > th.tip_frontal,
        ix.tip_sagittal > th.tip_sagittal,
        ix.yaw > th.yaw,
    ]
}

/// One line for an event.
pub fn describe_event(e: &Event) -> String {
    let side = |s: StopSide| match s {
        StopSide::Lower => "lower",
        StopSide::Upper => "upper",
    };
    let what = match e.kind {
        EventKind::Stop {
            coordinate,
            side: s,
            entering,
        } => format!(
            "{coordinate} {} its {} stop",
            if entering { "reached" } else { "left" },
            side(s)
        ),
        EventKind::Fell(FallReason::LimitSaturated { dof, side: s }) => format!(
            "fell: {} against its {} limit with the ankle torque saturated",
            if dof == 0 { "qi" } else { "qj" },
            side(s)
        ),
        EventKind::Fell(FallReason::Inclination { angle }) => {
            format!("fell: leaning {:.1} deg", angle.to_degrees())
        }
        EventKind::Recovered => "recovered".into(),
        EventKind::LinkReleased => "released (no force)".into(),
        EventKind::LinkEngaged => "engaged".into(),
        EventKind::LinkLimited => "at its force limit".into(),
    };
    format!("{}: {what}", e.source)
}

/// The shapes of the scene, in the order of [`ViewFrame::shapes`]: label,
/// kind (`line`, `polygon`, `dot`), colour and a dot's radius (m). The
/// labels and colours of the report's animation.
pub fn shapes(case: &Case) -> Vec<serde_json::Value> {
    let mut s = vec![json!({"label": "deck at the station", "kind": "line", "colour": "#464646"})];
    if case.person.is_some() {
        s.push(json!({"label": "person", "kind": "polygon", "colour": "#1f77b4", "alert": true}));
        s.push(json!({"label": "person's CG", "kind": "dot", "colour": "#14285a", "radius": 0.04}));
        s.push(
            json!({"label": "centre of pressure", "kind": "dot", "colour": "#ff7f0e", "radius": 0.03}),
        );
    }
    match &case.load {
        Some(LoadConfig::Slung(_)) => {
            s.push(json!({"label": "load: suspension", "kind": "line", "colour": "#2ca02c"}));
            s.push(json!({"label": "load", "kind": "dot", "colour": "#2ca02c", "radius": 0.08}));
        }
        Some(LoadConfig::Cart(_)) => {
            s.push(json!({"label": "load: deck", "kind": "line", "colour": "#2ca02c"}));
            s.push(json!({"label": "load", "kind": "polygon", "colour": "#2ca02c"}));
        }
        None => {}
    }
    s
}

/// The run's description for viewers.
pub fn info_json(
    case: &Case,
    keys: &Keys,
    infos: &BTreeMap<Role, UnitInfo>,
    columns: &[String],
    t0: f64,
    steps: u64,
    opts: &RunOptions,
) -> serde_json::Value {
    let thresholds = case.person.as_ref().map(|p| {
        json!({
            "slide": p.thresholds.slide,
            "tip_frontal": p.thresholds.tip_frontal,
            "tip_sagittal": p.thresholds.tip_sagittal,
            "yaw": p.thresholds.yaw,
        })
    });
    json!({
        "session": keys.session(),
        "case": case.path.display().to_string(),
        "t0": t0,
        "dt": case.run.dt,
        "steps": steps,
        "pace": opts.pace,
        "columns": columns,
        "indices": INDEX_NAMES,
        "thresholds": thresholds,
        "has_link": case.link.is_some(),
        "shapes": shapes(case),
        "units": infos.iter().map(|(r, i)| (r.name().to_string(), json!({
            "host": i.host, "pid": i.pid, "model": i.model,
        }))).collect::<serde_json::Map<_, _>>(),
    })
}

/// One frame for viewers.
#[derive(Clone, Debug, Serialize)]
pub struct ViewFrame {
    /// The step.
    pub step: u64,
    /// Its time, s.
    pub t: f64,
    /// The points (m, in the view's plane) of each shape of [`shapes`].
    pub shapes: Vec<Vec<[f64; 2]>>,
    /// The indices of [`INDEX_NAMES`] (raw units), with a person.
    pub indices: Option<[f64; 4]>,
    /// The link tension, N.
    pub link_force: Option<f64>,
    /// The step's lateness, ms (paced runs).
    pub lateness_ms: Option<f64>,
    /// Any index above its threshold.
    pub alert: bool,
}

impl ViewFrame {
    /// The frame of step `k` at `t` from the record's latest scene.
    pub fn build(
        k: u64,
        t: f64,
        record: &RunRecord<'_>,
        ix: Option<&Indices>,
        link_force: Option<f64>,
        lateness_ms: Option<f64>,
        alert: bool,
    ) -> Self {
        let sc = &record.scene;
        let pts = |v: &Vec<Vec<(f64, f64)>>| {
            v.last()
                .map(|p| p.iter().map(|&(x, y)| [x, y]).collect::<Vec<_>>())
        };
        let shapes = [
            &sc.deck,
            &sc.person,
            &sc.person_cg,
            &sc.cop,
            &sc.load_line,
            &sc.load_body,
        ]
        .into_iter()
        .filter_map(pts)
        .collect();
        Self {
            step: k,
            t,
            shapes,
            indices: ix.map(|i| [i.slide, i.tip_frontal, i.tip_sagittal, i.yaw]),
            link_force,
            lateness_ms,
            alert,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use criteria::indices::{IndexScale, Reaction};

    #[test]
    fn thresholds_are_compared_index_by_index() {
        let th = Thresholds::new(0.5, 0.1, 0.2, 0.3).unwrap();
        // Fz 1000 N, Fy 600 N (slide 0.6), Mx 50 (0.05), My 250 (0.25), Mz 10.
        let r = Reaction::from_array([0.0, 600.0, 1000.0, 50.0, 250.0, 10.0]);
        let ix = Indices::compute(&r, IndexScale::raw(), None).unwrap();
        assert_eq!(over_thresholds(&ix, &th), [true, false, true, false]);
    }

    #[test]
    fn events_read_as_sentences() {
        let e = Event {
            t: 1.0,
            source: "person",
            kind: EventKind::Fell(FallReason::Inclination { angle: 0.5 }),
        };
        assert_eq!(describe_event(&e), "person: fell: leaning 28.6 deg");
        let e = Event {
            t: 1.0,
            source: "link",
            kind: EventKind::LinkReleased,
        };
        assert_eq!(describe_event(&e), "link: released (no force)");
    }
}
