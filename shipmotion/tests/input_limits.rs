//! Every file reader of the crate refuses inputs over the size limit before
//! reading them (a sparse file just over 1 GiB takes no disk space and no
//! time to refuse), and refuses devices such as `/dev/zero` outright.

use shipmotion::Error;
use shipmotion::io::DEFAULT_SIZE_LIMIT;
use shipmotion::kinematics::AngleSequence;
use shipmotion::motion::file::{AngleUnits, read_motion_file};
use shipmotion::rao::capytaine::CapytaineDataset;
use shipmotion::rao::wamit::{self, WamitCoefficientFiles, WamitOptions};
use shipmotion::rao::{RaoFileOptions, RaoFormat, RaoSet};
use shipmotion::seastate::ScatterDiagram;
use std::path::Path;

/// A reader of the crate, applied to a path.
type Reader = Box<dyn Fn(&Path) -> Result<(), Error>>;

/// Each reader of the crate, by name.
fn readers() -> Vec<(&'static str, Reader)> {
    vec![
        (
            "motion file",
            Box::new(|p| read_motion_file(p, AngleUnits::Rad, AngleSequence::Xyz).map(|_| ())),
        ),
        (
            "RAO CSV",
            Box::new(|p| shipmotion::rao::csv::read_csv(p).map(|_| ())),
        ),
        (
            "RAO from_file csv",
            Box::new(|p| RaoSet::from_file(p, &RaoFileOptions::new(RaoFormat::Csv)).map(|_| ())),
        ),
        (
            "WAMIT .4",
            Box::new(|p| wamit::read_4(p, &WamitOptions::default(), [0.0; 3]).map(|_| ())),
        ),
        (
            "WAMIT .1/.3/.hst",
            Box::new(|p| {
                let files = WamitCoefficientFiles {
                    radiation: p.to_path_buf(),
                    excitation: p.to_path_buf(),
                    hydrostatics: p.to_path_buf(),
                };
                wamit::read_coefficients(&files, &WamitOptions::default()).map(|_| ())
            }),
        ),
        (
            "scatter diagram",
            Box::new(|p| ScatterDiagram::from_csv_file(p).map(|_| ())),
        ),
        (
            "Capytaine NetCDF",
            Box::new(|p| CapytaineDataset::open(p).map(|_| ())),
        ),
        (
            "Capytaine CSV",
            Box::new(|p| {
                shipmotion::rao::capytaine_csv::read_capytaine_csv(p, &Default::default())
                    .map(|_| ())
            }),
        ),
    ]
}

#[test]
fn every_reader_refuses_a_file_over_the_limit_before_reading_it() {
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.dat");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(DEFAULT_SIZE_LIMIT + 1)
        .unwrap();
    for (name, read) in readers() {
        let t0 = std::time::Instant::now();
        let e = read(&huge).unwrap_err();
        assert!(
            matches!(&e, Error::InputTooLarge { size: Some(s), limit, .. }
                if *s == DEFAULT_SIZE_LIMIT + 1 && *limit == DEFAULT_SIZE_LIMIT),
            "{name}: {e:?}"
        );
        let m = e.to_string();
        assert!(
            m.contains("huge.dat") && m.contains("1073741825 bytes") && m.contains("limit"),
            "{name}: {m}"
        );
        assert!(
            t0.elapsed().as_secs_f64() < 1.0,
            "{name}: not refused up front"
        );
    }
}

#[cfg(unix)]
#[test]
fn every_reader_refuses_dev_zero() {
    for (name, read) in readers() {
        let e = read(Path::new("/dev/zero")).unwrap_err();
        assert!(matches!(&e, Error::NotARegularFile { .. }), "{name}: {e:?}");
        assert!(e.to_string().contains("/dev/zero"), "{name}: {e}");
    }
}
