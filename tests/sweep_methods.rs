//! The spectral and time-domain MII methods describe the same block: in a
//! linear (small-amplitude) sea the reaction variances of synthesized records
//! equal the spectral moments, and counted MII rates agree with the spectral
//! rates within their confidence intervals, over a range of rates.

mod rates_support;

use mii::models::graham::GrahamBatch;
use mii::study::{Method, SeaCondition, Study};
use mii::sweep::matrix::{Condition, cases_of};
use mii::sweep::spectral::{LinearStation, ShipMoments};
use mii::sweep::{conditions, evaluate_condition};
use shipmotion::kinematics::ShipState;
use shipmotion::spectrum::Spectrum;
use shipmotion::synthesis::Synthesizer;

/// The default study reduced to one small sea (Hs 0.5 m, Tp 9 s), where the
/// motions are small and the block's reaction is linear in them.
fn linear_study() -> Study {
    let mut s = Study::builtin_default().expect("default study");
    s.conditions = vec![SeaCondition {
        label: "linear".into(),
        number: None,
        hs: 0.5,
        tp: 9.0,
        probability: 1.0,
        spectrum: Spectrum::bretschneider(0.5, 9.0).unwrap(),
    }];
    s
}

/// The condition of study `s` with these keys (indices into its sea
/// conditions, headings and speeds).
fn condition_at(s: &Study, sea: usize, heading: usize, speed: usize) -> Condition {
    conditions(s, None)
        .into_iter()
        .find(|c| c.sea == sea && c.heading == heading && c.speed == speed)
        .expect("a condition of the study")
}

/// Sample variance of each reaction component over records against the
/// spectral `m0` of the linearised reaction (same wave components).
#[test]
fn record_variance_matches_spectral_moments() {
    let s = linear_study();
    let synth = Synthesizer::new(3600.0, 0.1).unwrap();
    let (heading, speed) = (9, 2); // 135 deg (bow quartering from starboard), 15 kn
    let comps = mii::seaway::condition_components(&s, 0, heading, speed, synth.grid()).unwrap();
    let station = &s.stations[15];
    let block = s.persons[0].spec.model.block().clone();
    let batch = GrahamBatch::new(&[(block, station.frame)]).unwrap();
    let moments = ShipMoments::from_components(comps.components(), batch.gravity());
    let rm = LinearStation::new(&batch, 0).reaction_moments(&moments);
    let (mut sum, mut sum2, mut n) = ([0.0; 6], [0.0; 6], 0.0);
    for seed in 0..2u64 {
        let rec = synth.motion_record(&comps, seed).unwrap();
        for smp in &rec.samples {
            let ship = ShipState::from_sample(smp, rec.sequence);
            let r = batch.evaluate_one(0, &batch.shared(&ship));
            for k in 0..6 {
                sum[k] += r[k];
                sum2[k] += r[k] * r[k];
            }
            n += 1.0;
        }
    }
    for k in 0..6 {
        let var = sum2[k] / n - (sum[k] / n).powi(2);
        let m0 = rm.m0[(k, k)];
        // Records have exactly the components' variance (deterministic
        // amplitudes); what is left is the block's non-linearity.
        assert!(
            (var / m0 - 1.0).abs() < 0.01,
            "reaction component {k}: record variance {var:.6e} vs spectral m0 {m0:.6e}"
        );
        let mean = sum[k] / n;
        let m_lin = [
            rm.mean.force.x(),
            rm.mean.force.y(),
            rm.mean.force.z(),
            rm.mean.moment.x(),
            rm.mean.moment.y(),
            rm.mean.moment.z(),
        ][k];
        assert!(
            (mean - m_lin).abs() < 0.01 * m0.sqrt() + 1e-9 * m_lin.abs(),
            "component {k}: mean {mean} vs {m_lin}"
        );
    }
}

/// Counted rates against spectral rates over many cases spanning rates from
/// about 0.05 to 20 per minute: the spectral rate lies inside the count's
/// exact 99% Poisson interval in at least 95% of the cases, and the pooled
/// count agrees with the pooled spectral expectation within 3%.
#[test]
fn spectral_and_time_rates_agree_in_linear_seas() {
    let mut s = linear_study();
    s.method = Method::Both;
    s.record_s = 3600.0;
    s.dt = 0.1;
    s.seeds = 2;
    // Thresholds scaled to the small sea so that rates span a useful range.
    for p in &mut s.persons {
        p.spec.thresholds.slide = 0.012;
        p.spec.thresholds.tip_frontal = 0.010;
        p.spec.thresholds.tip_sagittal = 0.006;
        p.spec.thresholds.yaw = 0.0004;
    }
    let cases = cases_of(&s);
    let mut tally = rates_support::Agreement::default();
    for (heading, speed) in rates_support::LINEAR_CONDITIONS {
        {
            let c = condition_at(&s, 0, heading, speed);
            for r in evaluate_condition(&s, &c, &cases) {
                assert!(r.error.is_none(), "{:?}", r.error);
                let minutes = s.record_s * f64::from(s.seeds) / 60.0;
                tally.add(&r, minutes, 0.05..=20.0);
            }
        }
    }
    tally.check(100, 0.95, 0.03);
}

/// Graham's published estimators as a preset: in head seas on the
/// centreline the ship does not sway, roll or yaw, so the lateral estimator
/// and the frontal tipping and sliding rates vanish while sagittal tipping
/// does not; yaw and footprint have no Graham estimator.
#[test]
fn graham_lfe_preset_sees_only_the_motions_it_should() {
    let mut s = Study::builtin_default().unwrap();
    s.spectral_model = mii::study::SpectralModel::GrahamLfe;
    // Sea state 7, zero speed; thresholds small enough that rates are not tiny.
    for p in &mut s.persons {
        p.spec.thresholds.tip_frontal = 0.02;
        p.spec.thresholds.tip_sagittal = 0.02;
        p.spec.thresholds.slide = 0.03;
    }
    let cases = cases_of(&s);
    let head = condition_at(&s, 4, 12, 0);
    let bow = s.stations.iter().position(|st| st.name == "bow").unwrap();
    let r = evaluate_condition(&s, &head, &cases);
    let sp = r[bow].spectral.as_ref().unwrap();
    assert!(
        sp.by_mode[0].unwrap() < 1e-9 && sp.by_mode[1].unwrap() < 1e-9,
        "{:?}",
        sp.by_mode
    );
    assert!(sp.by_mode[2].unwrap() > 1e-3, "{:?}", sp.by_mode);
    assert!(sp.by_mode[3].is_none() && sp.by_mode[4].is_none());
    // The block model in the same head sea agrees that nothing is lateral.
    let mut b = s.clone();
    b.spectral_model = mii::study::SpectralModel::Block;
    let rb = evaluate_condition(&b, &head, &cases);
    let spb = rb[bow].spectral.as_ref().unwrap();
    assert!(spb.by_mode[1].unwrap() < 1e-9, "{:?}", spb.by_mode);
}
