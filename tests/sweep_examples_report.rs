//! Every study in `examples/` runs with `mii-sweep` and writes its report;
//! the crew-handling study's report shows every person and load of it,
//! labelled; `limiting.csv` agrees with `operability.csv` (the case's
//! limiting Hs is the lowest of its criteria's, and its limiting criterion
//! the one whose limit that is); `cases.parquet` carries the units and the
//! study's hash.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// The studies of `examples/` (`*-study.toml`).
fn studies() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(example(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with("-study.toml"))
        .collect();
    v.sort();
    v
}

/// A row of `limiting.csv` after the keys: criterion, limiting Hs, status.
type CriterionRow = (String, Option<f64>, String);

fn sweep(study: &Path, out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_mii-sweep"))
        .arg(study)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .output()
        .expect("mii-sweep starts");
    assert!(
        o.status.success(),
        "{}: {}",
        study.display(),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A CSV of plain fields (the sweep's tables quote none of these).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let split = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let header = split(lines.next().unwrap());
    (header, lines.filter(|l| !l.is_empty()).map(split).collect())
}

#[test]
fn every_example_study_writes_a_report_and_consistent_limits() {
    let list = studies();
    let names: Vec<String> = list
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.contains(&"crew-handling-study.toml".to_string()),
        "{names:?}"
    );
    assert!(
        names.contains(&"default-study.toml".to_string()),
        "{names:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    for study in &list {
        let name = study.file_stem().unwrap().to_string_lossy().into_owned();
        let out = dir.path().join(&name);
        sweep(study, &out);
        let html = std::fs::read_to_string(out.join("report.html")).unwrap();
        for section in [
            "Operability polars",
            "Stations, persons and loads",
            "Criteria used",
        ] {
            assert!(html.contains(section), "{name}: {section}");
        }
        assert!(html.contains("<details>"), "{name}: tables collapsed");

        // The limits of operability.csv and limiting.csv agree.
        let (oh, orows) = csv(&out.join("operability.csv"));
        let (lh, lrows) = csv(&out.join("limiting.csv"));
        let at = |h: &[String], n: &str| h.iter().position(|c| c == n).unwrap();
        let keys = at(&oh, "limiting_sea_state");
        assert_eq!(&lh[..keys], &oh[..keys], "{name}: the same keys");
        let mut per: BTreeMap<Vec<String>, Vec<CriterionRow>> = BTreeMap::new();
        for r in &lrows {
            let hs = r[at(&lh, "limiting_hs_m")].parse().ok();
            let status = r[at(&lh, "limiting_hs_status")].clone();
            assert_eq!(hs.is_some(), status == "within_studied", "{name}: {r:?}");
            let ratio: f64 = r[at(&lh, "max_ratio")].parse().unwrap();
            assert!(ratio.is_finite() && ratio >= 0.0);
            // A criterion limited within the studied sea states exceeds its
            // limit in one of them; one above them never does.
            match status.as_str() {
                "within_studied" | "below_lowest_studied" => assert!(ratio > 1.0, "{r:?}"),
                "above_highest_studied" => assert!(ratio <= 1.0, "{r:?}"),
                _ => {}
            }
            per.entry(r[..keys].to_vec()).or_default().push((
                r[at(&lh, "criterion")].clone(),
                hs,
                status,
            ));
        }
        let (mut within, mut above) = (0, 0);
        for r in &orows {
            let status = &r[at(&oh, "limiting_hs_status")];
            let hs: Option<f64> = r[at(&oh, "limiting_hs_m")].parse().ok();
            assert_eq!(hs.is_some(), status == "within_studied", "{name}: {r:?}");
            let Some(crits) = per.get(&r[..keys]) else {
                assert!(status.is_empty(), "{name}: a row without criteria: {r:?}");
                continue;
            };
            let lowest = crits
                .iter()
                .filter_map(|c| c.1.map(|h| (h, &c.0)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match status.as_str() {
                "within_studied" => {
                    within += 1;
                    let (h, c) = lowest.unwrap();
                    approx::assert_relative_eq!(hs.unwrap(), h, max_relative = 1e-15);
                    assert_eq!(&r[at(&oh, "limiting_criterion")], c, "{name}: {r:?}");
                    assert!(crits.iter().all(|c| c.2 != "below_lowest_studied"));
                }
                "above_highest_studied" => {
                    above += 1;
                    assert!(
                        crits.iter().all(|c| c.2 == "above_highest_studied"),
                        "{r:?}"
                    );
                    assert_eq!(r[at(&oh, "all_sea_states_pass")], "true");
                }
                "below_lowest_studied" => {
                    assert!(crits.iter().any(|c| c.2 == "below_lowest_studied"), "{r:?}");
                }
                other => panic!("{name}: status {other:?}"),
            }
        }
        assert!(within > 0, "{name}: {within} rows within, {above} above");

        // The Parquet file's metadata: units and the study's hash.
        let meta = reports::parquet_metadata(&out.join("cases.parquet")).unwrap();
        let get = |k: &str| meta.iter().find(|m| m.0 == k).map(|m| m.1.clone());
        let units: serde_json::Value = serde_json::from_str(&get("units").unwrap()).unwrap();
        assert_eq!(units["hs_m"], "m");
        assert_eq!(units["heading_deg"], "deg");
        assert_eq!(units["vertical_acc_rms_m_s2"], "m/s^2");
        assert_eq!(units["mii_per_min_total"], "1/min");
        assert!(units.get("station").is_none());
        let text = std::fs::read_to_string(study).unwrap();
        assert_eq!(
            get("study_sha256").unwrap(),
            reports::digest::sha256_hex(text.as_bytes())
        );
    }

    // The scatter-diagram study: the envelope, one row per peak period of
    // every operability row, each limit within its period's cells, drawn
    // and tabulated in the report.
    let out = dir.path().join("scatter-study");
    let (oh, orows) = csv(&out.join("operability.csv"));
    let (eh, erows) = csv(&out.join("envelope.csv"));
    let at = |h: &[String], n: &str| h.iter().position(|c| c == n).unwrap();
    let tps = [6.0, 8.0, 10.0, 12.0, 14.0];
    assert_eq!(erows.len(), orows.len() * tps.len());
    let keys = at(&oh, "limiting_sea_state");
    assert_eq!(&eh[..keys], &oh[..keys]);
    // The highest Hs of each period's cells in the scatter file.
    let top = [3.0, 5.0, 6.0, 7.0, 7.0];
    let mut within = 0;
    for (i, r) in erows.iter().enumerate() {
        assert_eq!(&r[..keys], &orows[i / tps.len()][..keys], "{r:?}");
        let tp: f64 = r[at(&eh, "tp_s")].parse().unwrap();
        approx::assert_abs_diff_eq!(tp, tps[i % tps.len()]);
        let hs: Option<f64> = r[at(&eh, "limiting_hs_m")].parse().ok();
        let status = &r[at(&eh, "limiting_hs_status")];
        assert_eq!(hs.is_some(), status == "within_studied", "{r:?}");
        if let Some(h) = hs {
            assert!(h > 0.0 && h <= top[i % tps.len()] + 1e-9, "{r:?}");
            assert!(!r[at(&eh, "limiting_criterion")].is_empty());
            within += 1;
        }
    }
    assert!(within > 0);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("Limiting Hs against Tp"));
    assert!(html.contains(&format!(
        "Limiting Hs per peak period, speed and heading ({} rows)",
        erows.len()
    )));
    for station in ["bridge", "flight-deck"] {
        for v in ["0", "15"] {
            let title = format!("{station}: limiting Hs against Tp at {v} kn");
            assert!(html.contains(&title), "{title}");
            let svg =
                std::fs::read_to_string(out.join(format!("plots/{station}__envelope_{v}kn.svg")))
                    .unwrap();
            assert!(
                html.contains(svg[svg.find("<svg").unwrap()..].trim_end()),
                "{title} inlined"
            );
        }
    }
    assert!(html.contains("peak period Tp (s)") && html.contains("heading 90 deg"));
    assert!(
        !dir.path().join("default-study/envelope.csv").exists(),
        "no envelope for an area's table"
    );

    // The crew-handling study: every person and load of every station,
    // labelled, side by side.
    let html = std::fs::read_to_string(dir.path().join("crew-handling-study/report.html")).unwrap();
    for station in ["flight-deck-centre", "flight-deck-edge"] {
        for person in ["block", "pendulum"] {
            for load in ["none", "slung-20kg"] {
                let title =
                    format!("{station} (person {person}, load {load}): limiting Hs (all criteria)");
                assert!(html.contains(&title), "{title}");
                // Its per-criterion polars, labelled and inlined.
                let title =
                    format!("{station} (person {person}, load {load}): limiting Hs (mii_rate)");
                assert!(html.contains(&title), "{title}");
            }
        }
    }
    // Side by side: per station the four variants (block and pendulum,
    // without and with the load) against the reference (block, none), in
    // the comparison table, the headings and the overlaid plots.
    assert!(html.contains("Comparisons: persons and loads side by side"));
    for station in ["flight-deck-centre", "flight-deck-edge"] {
        let heading = format!(
            "{station}: 4 variants (person block, load none; person block, load slung-20kg; \
             person pendulum, load none; person pendulum, load slung-20kg)"
        );
        assert!(html.contains(&heading), "{heading}");
        for v in ["0", "15"] {
            let title = format!("{station}: limiting Hs by variant at {v} kn");
            assert!(html.contains(&title), "{title}");
        }
    }
    let (ch, crows) = csv(&dir.path().join("crew-handling-study/comparison.csv"));
    let at = |h: &[String], n: &str| h.iter().position(|c| c == n).unwrap();
    // 2 stations x 3 variants besides the reference x 2 speeds x 5 headings.
    assert_eq!(crows.len(), 2 * 3 * 2 * 5);
    for r in &crows {
        assert_eq!(
            (
                r[at(&ch, "reference_person")].as_str(),
                r[at(&ch, "reference_load")].as_str()
            ),
            ("block", "none")
        );
    }
    // The calibration study: default against tuned thresholds.
    let cal = std::fs::read_to_string(dir.path().join("calibration-study/report.html")).unwrap();
    assert!(cal.contains(
        "bridge: 2 variants (person table1-default, load none; person tuned-trials, load none)"
    ));

    // The station, case and criteria tables.
    for cell in [
        "<td>flight-deck-edge</td>",
        "<td>block, pendulum</td>",
        "<td>none, slung-20kg</td>",
        "<td>graham</td>",
        "<td>mii_rate</td>",
    ] {
        assert!(html.contains(cell), "{cell}");
    }
}
