//! The spectral method of a pendulum person (its linearisation about the
//! equilibrium) against the time-domain simulation of the nonlinear model
//! in a linear regime: small seas, no torque saturation, no stop, no fall.
//! Counted MII rates agree with the spectral rates inside the counts' 99%
//! intervals over more than a hundred (case, mode) pairs; and the validity
//! flags say where the linearisation stops holding.

mod rates_support;

use criteria::events::Mode;
use mii::study::{SeaCondition, Study};
use mii::sweep::matrix::{Condition, cases_of};
use mii::sweep::{conditions, evaluate_condition};
use shipmotion::spectrum::Spectrum;
use std::path::Path;

/// `examples/pendulum-default-study.toml` (the Graham block and a
/// controlled pendulum at twenty stations) with `method`.
fn study(method: &str) -> Study {
    let text = include_str!("../examples/pendulum-default-study.toml")
        .replace("method = \"time\"", &format!("method = \"{method}\""));
    Study::from_str(&text, Path::new("pendulum-default-study.toml"), None).expect("the example")
}

fn pendulum(s: &Study) -> usize {
    s.persons
        .iter()
        .position(|p| p.spec.model.is_dynamic())
        .expect("a pendulum person")
}

fn condition_at(s: &Study, sea: usize, heading: usize, speed: usize) -> Condition {
    conditions(s, None)
        .into_iter()
        .find(|c| c.sea == sea && c.heading == heading && c.speed == speed)
        .expect("a condition of the study")
}

/// Counted against spectral rates of the pendulum person alone at twenty
/// stations in a small sea (Hs 0.5 m, Tp 9 s), two one-hour records per
/// condition, thresholds lowered so that rates span 0.05 to 20 per minute:
/// at least 95% of the (case, mode) pairs have the spectral rate inside the
/// count's exact 99% Poisson interval, and the pooled count is within 5% of
/// the pooled spectral expectation. What remains outside is what the block's
/// own test also sees: all stations of a condition share its records, so
/// their counts move together beyond a Poisson interval; and the detector
/// merges episodes closer than its gap, which Rice's rate counts apart.
#[test]
fn spectral_pendulum_rates_agree_with_counts_in_linear_seas() {
    let mut s = study("both");
    s.conditions = vec![SeaCondition {
        label: "linear".into(),
        number: None,
        hs: 0.5,
        tp: 9.0,
        probability: 1.0,
        spectrum: Spectrum::bretschneider(0.5, 9.0).unwrap(),
    }];
    s.record_s = 3600.0;
    s.seeds = 2;
    s.linear_validity.duration = s.record_s;
    let p = pendulum(&s);
    s.persons[p].spec.thresholds.slide = 0.012;
    s.persons[p].spec.thresholds.tip_frontal = 0.010;
    s.persons[p].spec.thresholds.tip_sagittal = 0.006;
    s.persons[p].spec.thresholds.yaw = 0.0004;
    let cases: Vec<_> = cases_of(&s).into_iter().filter(|k| k.person == p).collect();
    let mut tally = rates_support::Agreement::default();
    let minutes = s.record_s * f64::from(s.seeds) / 60.0;
    // As the block's test: beam to head seas at every speed, following and
    // quartering seas at zero speed only.
    for (heading, speed) in rates_support::LINEAR_CONDITIONS {
        let c = condition_at(&s, 0, heading, speed);
        for r in evaluate_condition(&s, &c, &cases) {
            assert!(r.error.is_none(), "{:?}", r.error);
            let v = r.linear_validity.expect("a pendulum case has a validity");
            assert!(v.valid, "the small sea is linear: {v:?}");
            let tm = r.time.as_ref().unwrap();
            assert_eq!(
                tm.by_mode[Mode::ALL.iter().position(|m| *m == Mode::Fall).unwrap()],
                Some(0.0),
                "no falls in a linear sea"
            );
            tally.add(&r, minutes, 0.05..=20.0);
        }
    }
    tally.check(100, 0.95, 0.05);
}

/// In the study's roughest seas the linearisation is flagged (saturation,
/// falls or large angles) and its rates left out, the case failing on the
/// `pendulum_linear_validity` verdict (beside others that may be worse); in
/// its calmest it holds everywhere.
#[test]
fn validity_flags_rough_seas_and_withholds_their_rates() {
    let s = study("spectral");
    let p = pendulum(&s);
    let cases: Vec<_> = cases_of(&s).into_iter().filter(|k| k.person == p).collect();
    let last = s.conditions.len() - 1;
    // Sea state 3, head seas, 0 kn: calm.
    for r in evaluate_condition(&s, &condition_at(&s, 0, 0, 0), &cases) {
        assert!(r.error.is_none(), "{:?}", r.error);
        assert!(r.linear_validity.unwrap().valid);
        assert!(r.spectral.is_some());
        assert!(
            r.evaluation
                .verdicts
                .iter()
                .all(|v| v.criterion != "pendulum_linear_validity")
        );
    }
    // Sea state 8, beam seas, 0 kn: the pendulum saturates or falls.
    let rough = evaluate_condition(&s, &condition_at(&s, last, 6, 0), &cases);
    let flagged: Vec<_> = rough
        .iter()
        .filter(|r| !r.linear_validity.unwrap().valid)
        .collect();
    assert!(
        !flagged.is_empty(),
        "sea state 8 beam seas flags some stations"
    );
    for r in flagged {
        assert!(
            r.spectral.is_none(),
            "a flagged case reports no spectral rate"
        );
        assert!(!r.evaluation.all_pass());
        let v = r
            .evaluation
            .verdicts
            .iter()
            .find(|v| v.criterion == "pendulum_linear_validity")
            .expect("the validity verdict");
        assert!(!v.pass && v.ratio > 1.0, "{v:?}");
    }
}

/// A pendulum whose equilibrium needs more than its torque limits (its
/// centre of mass 0.3 m ahead of the joint: 230 N m against limits of
/// 100 N m) is refused up front by a spectral study, naming the station and
/// person; the time-domain method still takes it (it steps or falls).
#[test]
fn spectral_study_refuses_a_pendulum_without_a_linearisation() {
    let text = include_str!("../examples/pendulum-default-study.toml");
    let (head, tail) = text.split_at(text.find("name = \"pendulum\"").unwrap());
    let tail = tail
        .replacen("cg = [0.0, 0.0, 0.9]", "cg = [0.3, 0.0, 0.9]", 1)
        .replacen(
            "torque_limits = [400.0, 400.0]",
            "torque_limits = [100.0, 100.0]",
            1,
        );
    let text = format!("{head}{tail}");
    assert!(Study::from_str(&text, Path::new("p.toml"), None).is_ok());
    let e = Study::from_str(
        &text.replace("method = \"time\"", "method = \"spectral\""),
        Path::new("p.toml"),
        None,
    )
    .expect_err("refused")
    .to_string();
    assert!(e.contains("p.toml"), "{e}");
    assert!(e.contains("stations[bow] persons[pendulum]"), "{e}");
    assert!(e.contains("torque limits"), "{e}");
    assert!(e.contains("method = \"time\""), "{e}");
}
