//! The batched pendulum stepper gives every case the same bits as its own
//! coupled run: states, reactions, channels and events, step by step, over
//! cases covering both joint models, controller and passive joints, locks,
//! joint stops, torque saturation, an external force and falls (stopping and
//! continuing).

use mii::models::coupled::{
    CoupledConfig, CoupledRun, FallAction, Integrator, LoadConfig, PersonConfig, Row, Sink,
};
use mii::models::link::LinkConfig;
use mii::models::pendulum::{AnkleController, JointModel, PendulumConfig, SegmentForce};
use mii::models::pendulum_batch::{BatchSink, CaseStatus, PendulumBatch};
use mii::models::slung::SlungLoadConfig;
use mii::models::stepper::{Dopri5Control, Event, ModelOutput};
use shipmotion::frames::{InVec, LoVec, ShVec};
use shipmotion::kinematics::{AngleSequence, Dof, StationFrame};
use shipmotion::motion::analytic::{SineComponent, SineMotion};

fn motion(scale: f64) -> SineMotion {
    let comps = Dof::ALL
        .iter()
        .enumerate()
        .map(|(i, &dof)| SineComponent {
            dof,
            amplitude: scale * if dof.is_rotation() { 0.06 } else { 0.9 },
            omega: 0.55 + 0.11 * i as f64,
            phase: 0.3 * i as f64,
        })
        .collect();
    SineMotion::new(comps, AngleSequence::Xyz).unwrap()
}

/// A value's bits, comparable exactly (no tolerance: the claim is identity).
fn bits(v: f64) -> u64 {
    v.to_bits()
}

#[derive(Default)]
struct Trace {
    rows: Vec<(u64, Vec<u64>)>,
    events: Vec<String>,
}

fn record(t: f64, out: &ModelOutput) -> (u64, Vec<u64>) {
    let mut v: Vec<u64> = out
        .reaction
        .force
        .to_array()
        .iter()
        .chain(out.reaction.moment.to_array().iter())
        .map(|x| bits(*x))
        .collect();
    v.extend(out.channels.values().iter().map(|x| bits(*x)));
    (bits(t), v)
}

impl Sink for Trace {
    fn row(&mut self, row: &Row) -> mii::error::Result<()> {
        self.rows
            .push(record(row.t, row.person.as_ref().expect("a person")));
        Ok(())
    }
    fn event(&mut self, e: &Event) -> mii::error::Result<()> {
        // Debug prints f64 in shortest round-trip form: one string per bit pattern.
        self.events.push(format!("{e:?}"));
        Ok(())
    }
}

struct Traces(Vec<Trace>);

impl BatchSink for Traces {
    fn row(&mut self, case: usize, t: f64, out: &ModelOutput) -> mii::error::Result<()> {
        self.0[case].rows.push(record(t, out));
        Ok(())
    }
    fn event(&mut self, case: usize, e: &Event) -> mii::error::Result<()> {
        self.0[case].events.push(format!("{e:?}"));
        Ok(())
    }
}

fn run_cfg(p: PendulumConfig, on_fall: FallAction, duration: f64) -> CoupledConfig {
    CoupledConfig {
        start: 1.0,
        duration,
        dt: 0.05,
        on_fall,
        person: Some(PersonConfig::Pendulum(p)),
        ..Default::default()
    }
}

fn station(i: usize, beta: f64) -> StationFrame {
    StationFrame::new(
        ShVec::new(
            -40.0 + 7.0 * i as f64,
            (i % 3) as f64 - 1.0,
            4.0 + i as f64 * 0.5,
        ),
        beta,
    )
}

/// The cases: a spread of features; several share a heading (shared frame
/// attitude and vertical angles), some do not.
fn persons() -> Vec<PendulumConfig> {
    let base = PendulumConfig::default;
    vec![
        PendulumConfig {
            station: station(0, 0.0),
            initial: [0.05, -0.03],
            initial_rate: [0.1, 0.05],
            ..base()
        },
        PendulumConfig {
            station: station(1, 0.0),
            joint: JointModel::Seed,
            stiffness: [120.0, 80.0],
            damping: [15.0, 5.0],
            ..base()
        },
        // Passive (no controller): held up by a stiff joint.
        PendulumConfig {
            station: station(2, 0.7),
            controller: None,
            stiffness: [1500.0, 1400.0],
            damping: [300.0, 250.0],
            ..base()
        },
        // One DOF locked, either.
        PendulumConfig {
            station: station(3, 0.7),
            locked: [true, false],
            initial: [0.02, 0.0],
            ..base()
        },
        PendulumConfig {
            station: station(4, -1.2),
            locked: [false, true],
            joint: JointModel::Seed,
            ..base()
        },
        // Both locked: the Graham block.
        PendulumConfig {
            station: station(5, 0.0),
            locked: [true, true],
            ..base()
        },
        // Tight torque limits: saturation.
        PendulumConfig {
            station: station(6, 0.0),
            torque_limits: [[-40.0, 40.0], [-25.0, 60.0]],
            fall_inclination: None,
            ..base()
        },
        // Tight joint limits: the stops engage; limit-and-saturation falls.
        PendulumConfig {
            station: station(7, 0.3),
            limits: [[-0.02, 0.02], [-0.03, 0.015]],
            torque_limits: [[-30.0, 30.0], [-30.0, 30.0]],
            initial: [0.0, 0.01],
            ..base()
        },
        // External force, asymmetric body.
        PendulumConfig {
            station: station(8, 2.0),
            external_force: Some(SegmentForce {
                force: InVec::new(15.0, -8.0, 20.0),
                point: LoVec::new(0.1, 0.05, 1.2),
            }),
            cg: LoVec::new(0.03, -0.02, 0.95),
            inertia: nalgebra::Matrix3::new(30.0, 0.8, -1.1, 0.8, 28.0, 0.6, -1.1, 0.6, 4.0),
            controller: Some(AnkleController {
                ak: [2300.0, 2600.0],
                ac: [1500.0, 2100.0],
            }),
            ..base()
        },
        // Weak controller, small fall angle: falls by inclination.
        PendulumConfig {
            station: station(9, 0.0),
            controller: Some(AnkleController {
                ak: [720.0, 720.0],
                ac: [30.0, 30.0],
            }),
            fall_inclination: Some(0.04),
            initial: [0.03, 0.02],
            ..base()
        },
    ]
}

fn compare(cases: &[CoupledConfig], scale: f64) -> Vec<CaseStatus> {
    let m = motion(scale);
    let refs: Vec<&CoupledConfig> = cases.iter().collect();
    let mut batch = PendulumBatch::new(&refs, &m).unwrap();
    let mut got = Traces((0..cases.len()).map(|_| Trace::default()).collect());
    batch.run(&mut got).unwrap();
    for (i, c) in cases.iter().enumerate() {
        let mut want = Trace::default();
        let mut run = CoupledRun::new(c, &m).unwrap();
        let res = run.run(&mut want);
        let g = &got.0[i];
        match batch.status(i) {
            CaseStatus::Failed { .. } => assert!(res.is_err(), "case {i}: {res:?}"),
            _ => {
                res.unwrap();
            }
        }
        assert_eq!(g.rows.len(), want.rows.len(), "case {i}: row count");
        for (k, (a, b)) in g.rows.iter().zip(&want.rows).enumerate() {
            assert_eq!(a, b, "case {i}, row {k}: not the same bits");
        }
        assert_eq!(g.events, want.events, "case {i}: events");
        if matches!(batch.status(i), CaseStatus::Running) {
            assert_eq!(
                batch.state(i).map(bits).to_vec(),
                run.person_state()
                    .iter()
                    .map(|v| bits(*v))
                    .collect::<Vec<_>>(),
                "case {i}: final state"
            );
        }
    }
    (0..cases.len()).map(|i| batch.status(i).clone()).collect()
}

#[test]
fn batch_matches_single_case_runs_bit_for_bit() {
    let cases: Vec<CoupledConfig> = persons()
        .into_iter()
        .map(|p| run_cfg(p, FallAction::Continue, 40.0))
        .collect();
    compare(&cases, 1.0);
}

#[test]
fn falls_end_their_case_only_and_match() {
    let cases: Vec<CoupledConfig> = persons()
        .into_iter()
        .map(|p| run_cfg(p, FallAction::Stop, 40.0))
        .collect();
    let status = compare(&cases, 2.5);
    assert!(
        status.iter().any(|s| matches!(s, CaseStatus::Fell { .. })),
        "the motion should make some case fall: {status:?}"
    );
    assert!(
        status.iter().any(|s| matches!(s, CaseStatus::Running)),
        "some case should run to the end: {status:?}"
    );
}

#[test]
fn one_case_batch_matches() {
    let cases = vec![run_cfg(persons().remove(0), FallAction::Stop, 20.0)];
    compare(&cases, 1.0);
}

#[test]
fn unsupported_cases_are_refused_with_a_reason() {
    let p = || PersonConfig::Pendulum(PendulumConfig::default());
    let with_load = CoupledConfig {
        person: Some(p()),
        load: Some(LoadConfig::Slung(SlungLoadConfig::default())),
        link: Some(LinkConfig::default()),
        ..Default::default()
    };
    assert!(PendulumBatch::supports(&with_load).is_err());
    let adaptive = CoupledConfig {
        person: Some(p()),
        integrator: Integrator::Dopri5(Dopri5Control::default()),
        ..Default::default()
    };
    assert_eq!(
        PendulumBatch::supports(&adaptive),
        Err("the integrator is adaptive")
    );
    let graham = CoupledConfig {
        person: Some(PersonConfig::Graham(Default::default())),
        ..Default::default()
    };
    assert!(PendulumBatch::supports(&graham).is_err());
    let m = motion(1.0);
    let e = PendulumBatch::new(&[&adaptive], &m)
        .unwrap_err()
        .to_string();
    assert!(e.contains("adaptive"), "{e}");
    // Different time grids cannot share a batch.
    let a = run_cfg(PendulumConfig::default(), FallAction::Stop, 10.0);
    let b = CoupledConfig {
        dt: 0.02,
        ..a.clone()
    };
    assert!(PendulumBatch::new(&[&a, &b], &m).is_err());
    // The single-case validation applies (stops too stiff for dt).
    let stiff = run_cfg(
        PendulumConfig {
            stop: mii::models::stepper::StopParams {
                frequency: 200.0,
                damping_ratio: 1.0,
            },
            ..Default::default()
        },
        FallAction::Stop,
        10.0,
    );
    let e = PendulumBatch::new(&[&stiff], &m).unwrap_err().to_string();
    assert!(e.contains("stop.frequency"), "{e}");
}

/// Cases of equal dynamics share a block whatever their fall angles: a
/// case with a fall angle in the lane of one without still falls as its
/// single-case run does (the block's first case does not decide for the
/// others whether the inclination is checked).
#[test]
fn fall_angles_are_each_cases_own_in_a_block() {
    let weak = persons().remove(9);
    assert!(weak.fall_inclination.is_some());
    let cases: Vec<CoupledConfig> = (0..3)
        .map(|k| {
            let p = PendulumConfig {
                station: station(k, 0.0),
                fall_inclination: [None, Some(0.04), Some(0.03)][k],
                ..weak.clone()
            };
            run_cfg(p, FallAction::Stop, 40.0)
        })
        .collect();
    let status = compare(&cases, 2.5);
    assert_eq!(status[0], CaseStatus::Running, "no fall angle: {status:?}");
    assert!(
        status[1..]
            .iter()
            .all(|s| matches!(s, CaseStatus::Fell { .. })),
        "the cases with a fall angle fall: {status:?}"
    );
}
