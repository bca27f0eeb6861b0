//! What a run keeps, row by row, for its plots and animation
//! ([`RunRecord`]): every column of `timeseries.csv` reduced for drawing
//! (the first, minimum, maximum and last sample of each of
//! [`BUCKETS`] runs, so peaks survive; memory independent of the run's
//! length), and at frame times ([`frame_step`]) the ship's motion at the
//! station and the picture of the deck ([`super::scene`]), and the centre
//! of pressure. No I/O: [`super::report`] draws and writes.

use super::scene::{self, DEFAULT_WIDTH, View};
use crate::case::Case;
use crate::models::coupled::LoadConfig;
use crate::spec::person::PersonModel;
use nalgebra::{Matrix3, Vector3};
use reports::MinMaxDecimator;
use shipmotion::kinematics::{ShipState, StationFrame};
use shipmotion::motion::MotionSource;

/// Runs of samples each column is reduced to (two per pixel of a 1000 px
/// wide plot).
pub const BUCKETS: usize = 2000;

/// At most about this many animation frames (and ship-motion samples).
pub const MAX_FRAMES: usize = 4000;

/// The shortest time between animation frames, s (25 frames a second).
pub const MIN_FRAME_DT: f64 = 0.04;

/// Output rows between frames for a run of `rows` rows at `dt` (s): at
/// least [`MIN_FRAME_DT`] of time and at most about [`MAX_FRAMES`] frames.
pub fn frame_step(rows: usize, dt: f64) -> usize {
    let by_time = (MIN_FRAME_DT / dt).ceil();
    let by_count = rows.div_ceil(MAX_FRAMES) as f64;
    by_time.max(by_count).max(1.0) as usize
}

/// Names and units of the ship-motion series at frame times.
pub const MOTION_SERIES: [(&str, &str); 7] = [
    ("roll", "deg"),
    ("pitch", "deg"),
    ("yaw", "deg"),
    ("heave of A", "m"),
    ("a_x of A", "m/s²"),
    ("a_y of A", "m/s²"),
    ("a_z of A", "m/s²"),
];

/// The shapes of the animation, in drawing order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneFrames {
    /// The deck line at the person's station.
    pub deck: Vec<Vec<(f64, f64)>>,
    /// The person's outline (when there is a person).
    pub person: Vec<Vec<(f64, f64)>>,
    /// The person's CG.
    pub person_cg: Vec<Vec<(f64, f64)>>,
    /// The centre of pressure on the deck.
    pub cop: Vec<Vec<(f64, f64)>>,
    /// The load's deck line (a cart's) or rod (a slung load's).
    pub load_line: Vec<Vec<(f64, f64)>>,
    /// The slung load's CG, or the cart's square.
    pub load_body: Vec<Vec<(f64, f64)>>,
    /// The link from its point on the person to its point on the load
    /// (when the case has a link).
    pub link: Vec<Vec<(f64, f64)>>,
    /// The link's axial force at frame times, N (tension positive).
    pub link_force: Vec<f64>,
}

/// Where the scene finds its values in a row (indices after `t`).
#[derive(Clone, Copy, Debug, Default)]
struct Columns {
    qi: Option<usize>,
    qj: Option<usize>,
    cop_x: Option<usize>,
    cop_y: Option<usize>,
    load_qi: Option<usize>,
    load_qj: Option<usize>,
    cart_x: Option<usize>,
    link_force: Option<usize>,
}

/// The load as drawn.
#[derive(Clone, Debug)]
enum LoadShape {
    /// Suspension point's station and CG (LO, m).
    Slung(StationFrame, Vector3<f64>),
    /// The cart's station and its lower body's CG at zero travel (MO from
    /// A, m).
    Cart(StationFrame, Vector3<f64>),
}

/// Where the link is drawn: its point on the person (MO from A for a
/// Graham block, LO for a pendulum, m) and on the load (LO from the pivot
/// for a slung load, m; a cart's is drawn at its lower body's CG, the
/// upper body's turn not being drawn).
#[derive(Clone, Copy, Debug)]
struct LinkShape {
    person_point: Vector3<f64>,
    load_point: Vector3<f64>,
}

/// The plotting record of a run (see the module docs).
pub struct RunRecord<'a> {
    source: &'a dyn MotionSource,
    station: StationFrame,
    columns: Vec<String>,
    series: Vec<MinMaxDecimator>,
    idx: Columns,
    every: usize,
    rows: usize,
    /// Frame times, s.
    pub frame_t: Vec<f64>,
    /// Ship motion at frame times, one vector per [`MOTION_SERIES`].
    pub motion: [Vec<f64>; 7],
    /// The animation's shapes.
    pub scene: SceneFrames,
    /// The centre of pressure (MO from A, m) at frame times, when there is
    /// a person.
    pub cop: Vec<(f64, f64)>,
    view: Option<View>,
    person: Option<(f64, f64)>,
    load: Option<LoadShape>,
    link: Option<LinkShape>,
}

/// The finished record: every column reduced, and the frames.
pub struct Reduced {
    /// (column name, points `(t, value)`) in `timeseries.csv` order, `t`
    /// excluded.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
    /// Rows recorded.
    pub rows: usize,
    /// Output rows between frames.
    pub frame_step: usize,
}

impl<'a> RunRecord<'a> {
    /// A record of the case's run against `source`, of `rows` output rows
    /// (at most; a fall may end it early) with the columns of
    /// `timeseries.csv` after `t`.
    pub fn new(case: &Case, source: &'a dyn MotionSource, rows: usize, columns: &[String]) -> Self {
        let at = |name: &str| columns.iter().position(|c| c == name);
        let idx = Columns {
            qi: at("qi"),
            qj: at("qj"),
            cop_x: at("cop_x"),
            cop_y: at("cop_y"),
            load_qi: at("load_qi"),
            load_qj: at("load_qj"),
            cart_x: at("cart_x"),
            link_force: at("link_force"),
        };
        let person = case.person.as_ref().map(|p| {
            let width = p
                .footprint
                .as_ref()
                .map(|f| {
                    let (lo, hi) = f
                        .vertices()
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                            (a.min(v.y), b.max(v.y))
                        });
                    hi - lo
                })
                .filter(|w| w.is_finite() && *w > 0.0)
                .unwrap_or(DEFAULT_WIDTH);
            let cg = match &p.model {
                PersonModel::Graham(b) => b.cg.z(),
                PersonModel::Pendulum(c) => c.cg.z(),
            };
            (width, (2.0 * cg.abs()).clamp(0.3, 2.5))
        });
        let load = case.load.as_ref().map(|l| match l {
            LoadConfig::Slung(s) => LoadShape::Slung(s.station, s.cg.into_raw()),
            LoadConfig::Cart(c) => LoadShape::Cart(c.station, c.cg_lower.into_raw()),
        });
        let link = case.link.as_ref().map(|l| LinkShape {
            person_point: Vector3::from(l.person_point),
            load_point: Vector3::from(l.load_point),
        });
        Self {
            source,
            station: case.station,
            columns: columns.to_vec(),
            series: columns
                .iter()
                .map(|_| MinMaxDecimator::new(rows, BUCKETS))
                .collect(),
            idx,
            every: frame_step(rows, case.run.dt),
            rows: 0,
            frame_t: vec![],
            motion: Default::default(),
            scene: SceneFrames::default(),
            cop: vec![],
            view: None,
            person,
            load,
            link,
        }
    }

    /// Records one row: `t` (s) and the values of the columns after `t`.
    pub fn push(&mut self, t: f64, values: &[f64]) {
        for (d, &v) in self.series.iter_mut().zip(values) {
            d.push(t, v);
        }
        if self.rows.is_multiple_of(self.every) {
            self.frame(t, values);
        }
        self.rows += 1;
    }

    /// The frame at `t`: the ship at the station and the scene.
    fn frame(&mut self, t: f64, values: &[f64]) {
        let get = |i: Option<usize>| i.and_then(|i| values.get(i).copied()).unwrap_or(0.0);
        let sample = self.source.sample(t);
        let ship = ShipState::from_sample(&sample, self.source.sequence());
        let st = ship.station(&self.station);
        let view = *self.view.get_or_insert_with(|| View::of(&st));
        self.frame_t.push(t);
        let acc = st.q.inverse_apply(&st.origin.acceleration);
        let m = [
            sample.angles.roll.to_degrees(),
            sample.angles.pitch.to_degrees(),
            sample.angles.yaw.to_degrees(),
            st.origin.position.z(),
            acc.x(),
            acc.y(),
            acc.z(),
        ];
        for (s, v) in self.motion.iter_mut().zip(m) {
            s.push(v);
        }
        let deck_len = self.person.map_or(2.0, |(w, _)| (4.0 * w).max(2.0));
        self.scene.deck.push(scene::deck_line(&view, &st, deck_len));
        // LO to MO of the person (identity for the block).
        let s = match (self.idx.qi, self.idx.qj) {
            (None, None) => Matrix3::identity(),
            _ => scene::joint_rotation(get(self.idx.qi), get(self.idx.qj)),
        };
        if let Some((width, height)) = self.person {
            self.scene
                .person
                .push(scene::person_outline(&view, &st, &s, width, height));
            self.scene.person_cg.push(vec![
                view.point(&st, s * Vector3::new(0.0, 0.0, 0.5 * height)),
            ]);
            let cop = (get(self.idx.cop_x), get(self.idx.cop_y));
            self.cop.push(cop);
            self.scene
                .cop
                .push(vec![view.point(&st, Vector3::new(cop.0, cop.1, 0.0))]);
        }
        let load_end = match &self.load {
            Some(LoadShape::Slung(frame, cg)) => {
                let ls = ship.station(frame);
                let sl = scene::joint_rotation(get(self.idx.load_qi), get(self.idx.load_qj));
                let pivot = view.point(&ls, Vector3::zeros());
                let bob = view.point(&ls, sl * cg);
                self.scene.load_line.push(vec![pivot, bob]);
                self.scene.load_body.push(vec![bob]);
                self.link.map(|l| view.point(&ls, sl * l.load_point))
            }
            Some(LoadShape::Cart(frame, cg_lower)) => {
                let ls = ship.station(frame);
                let x = get(self.idx.cart_x);
                self.scene.load_line.push(scene::deck_line(&view, &ls, 2.0));
                self.scene.load_body.push(scene::cart_square(&view, &ls, x));
                Some(view.point(&ls, cg_lower + Vector3::new(x, 0.0, 0.0)))
            }
            None => None,
        };
        if let (Some(l), Some(end)) = (self.link, load_end) {
            self.scene
                .link
                .push(vec![view.point(&st, s * l.person_point), end]);
            self.scene.link_force.push(get(self.idx.link_force));
        }
    }

    /// The reduced columns.
    pub fn reduce(&mut self) -> Reduced {
        let series = std::mem::take(&mut self.series);
        Reduced {
            series: self
                .columns
                .iter()
                .cloned()
                .zip(series.into_iter().map(MinMaxDecimator::finish))
                .collect(),
            rows: self.rows,
            frame_step: self.every,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_at_least_a_25th_of_a_second_and_at_most_about_4000() {
        // 60 s at 0.01 s: every 4th row (0.04 s), 1 501 frames.
        assert_eq!(frame_step(6001, 0.01), 4);
        // 60 min at 0.01 s: 360 001 rows, every 91st (0.91 s), 3 957 frames.
        let every = frame_step(360_001, 0.01);
        assert_eq!(every, 91);
        assert!(360_001usize.div_ceil(every) <= MAX_FRAMES);
        // A coarse record: every row.
        assert_eq!(frame_step(100, 0.5), 1);
    }
}
