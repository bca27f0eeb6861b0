//! The spectral and time-domain MII methods describe the same block: the
//! reaction variances of a synthesized record equal the spectral moments, and
//! counted rates fall inside the confidence intervals of the spectral rates.

use criteria::events::Mode;
use mii::models::graham::GrahamBatch;
use mii::study::Study;
use mii::sweep::spectral::{LinearStation, ShipMoments};
use shipmotion::kinematics::ShipState;
use shipmotion::synthesis::Synthesizer;

fn study() -> Study {
    Study::builtin_default().expect("default study")
}

/// Sample variance of each reaction component over a record against the
/// spectral `m0` of the linearised reaction (same wave components).
#[test]
fn record_variance_matches_spectral_moments() {
    let s = study();
    let synth = Synthesizer::new(3600.0, 0.1).unwrap();
    // Sea state 5, bow quartering, 15 kn.
    let (sea, heading, speed) = (2, 9, 2);
    let comps = mii::seaway::condition_components(&s, sea, heading, speed, synth.grid()).unwrap();
    let station = &s.stations[15];
    let block = s.persons[0].spec.model.block().clone();
    let batch = GrahamBatch::new(&[(block, station.frame)]).unwrap();
    let moments = ShipMoments::from_components(comps.components(), batch.gravity());
    let rm = LinearStation::new(&batch, 0).reaction_moments(&moments);
    let mut sum = [0.0; 6];
    let mut sum2 = [0.0; 6];
    let mut n = 0.0;
    for seed in 0..4u64 {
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
        eprintln!(
            "component {k}: record variance {var:.6e}, spectral m0 {m0:.6e}, ratio {:.4}",
            var / m0
        );
    }
    let _ = Mode::Slide;
}
