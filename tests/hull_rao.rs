//! `mii rao HULL.toml --out DIR`: the example hull runs from a fresh clone,
//! its `raos.csv` is what the library computes and is a study's RAOs as it
//! stands, the other outputs are there, and every default is written.

use approx::assert_relative_eq;
use mii::study::Study;
use shipmotion::rao::csv::read_csv_by_speed;
use shipmotion::rao::{Dof, Fidelity};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn frigate_example_runs_and_feeds_a_study() {
    // The example's offsets are the built-in frigate's lines.
    let ex = std::fs::read_to_string(root().join("examples/frigate-sections.csv")).unwrap();
    let data =
        std::fs::read_to_string(root().join("shipmotion/data/hull/frigate-sections.csv")).unwrap();
    assert!(
        ex == data,
        "examples/frigate-sections.csv differs from shipmotion/data/hull/frigate-sections.csv"
    );

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rao");
    let hull = root().join("examples/frigate-hull.toml");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_mii"))
        .arg("rao")
        .arg(&hull)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(
        stderr.contains("-0.25% from rho x displaced volume"),
        "{stderr}"
    );

    // raos.csv: five speeds, strip-theory fidelity, the method and damping named.
    let sets = read_csv_by_speed(out.join("raos.csv")).unwrap();
    let speeds: Vec<f64> = sets.iter().map(|s| s.0.unwrap()).collect();
    assert_eq!(speeds.len(), 5);
    for (a, b) in speeds.iter().zip([0.0, 10.0, 15.0, 20.0, 25.0]) {
        assert_relative_eq!(*a, b, epsilon = 1e-12);
    }
    let src = &sets[0].1.provenance().source;
    assert_eq!(sets[0].1.fidelity(), Fidelity::StripTheory);
    for needle in [
        "Salvesen-Tuck-Faltinsen",
        "speeds 0, 10, 15, 20, 25 kn",
        "roll damping 7.0% of critical",
        "-0.25%",
    ] {
        assert!(src.contains(needle), "{needle}: {src}");
    }

    // What the library computes, to the file's 11 digits.
    let hf = mii::hull::load(&hull).unwrap();
    let (model, lib) = mii::hull::compute(&hf).unwrap();
    for ((_, file), l) in sets.iter().zip(&lib) {
        let l = &l.raos;
        assert_eq!(file.omegas().len(), l.omegas().len());
        assert_eq!(file.headings().len(), l.headings().len());
        for ih in 0..l.headings().len() {
            for iw in 0..l.omegas().len() {
                for d in 0..6 {
                    let (p, q) = (file.value(ih, iw)[d], l.value(ih, iw)[d]);
                    assert!((p - q).norm() <= 1e-9 * (1e-6 + q.norm()), "{p} vs {q}");
                }
            }
        }
    }

    // A study's rao as it stands: the default study on it, headings 0..345
    // mirrored from 0..180, linear in speed between the file's speeds.
    let text = mii::study::DEFAULT_STUDY.replace(
        "rao = \"builtin:frigate\"",
        &format!(
            "rao = {{ file = {:?}, format = \"csv\" }}",
            out.join("raos.csv")
        ),
    );
    let sp = dir.path().join("study.toml");
    std::fs::write(&sp, text).unwrap();
    let study = Study::load(&sp).unwrap();
    for (k, l) in lib.iter().enumerate() {
        let s = study.rao(k);
        for &w in &[0.4, 0.6, 0.9] {
            for mu in [PI, PI / 2.0, 0.25 * PI] {
                let (p, q) = (s.transfer(w, mu).unwrap(), l.raos.transfer(w, mu).unwrap());
                // Starboard = port mirrored (sway, roll, yaw change sign).
                let (pm, qm) = (s.transfer(w, 2.0 * PI - mu).unwrap(), q);
                for d in Dof::ALL {
                    let i = d.index();
                    assert!((p[i] - q[i]).norm() <= 1e-8 * (1e-6 + q[i].norm()));
                    let sign = if matches!(d, Dof::Y | Dof::Roll | Dof::Yaw) {
                        -1.0
                    } else {
                        1.0
                    };
                    assert!(
                        (pm[i] - qm[i] * sign).norm() <= 1e-8 * (1e-6 + q[i].norm()),
                        "{d:?}"
                    );
                }
            }
        }
    }
    // The speed effect reaches the study: head-sea pitch peak at 25 kn
    // above that at 0 kn.
    let peak = |k: usize| {
        (0..60)
            .map(|i| 0.3 + 0.01 * i as f64)
            .map(|w| study.rao(k).transfer(w, PI).unwrap()[Dof::Pitch.index()].norm())
            .fold(0.0, f64::max)
    };
    assert!(peak(4) > 1.2 * peak(0), "{} vs {}", peak(4), peak(0));

    // section-coefficients.csv: every section of nonzero area at every grid
    // frequency, all numbers finite.
    let coeffs = std::fs::read_to_string(out.join("section-coefficients.csv")).unwrap();
    let mut lines = coeffs.lines();
    assert_eq!(
        lines.next().unwrap(),
        "section,x_m,omega_rad_s,a22,a24,a44,a33,b22,b24,b44,b33,irregular_heave,irregular_sway_roll"
    );
    let with_area = model
        .tables()
        .sections
        .iter()
        .filter(|s| s.panels.is_some())
        .count();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), with_area * model.tables().omegas.len());
    for r in &rows {
        for f in r.split(',').skip(1) {
            assert!(f.parse::<f64>().is_ok_and(f64::is_finite), "{r}");
        }
    }

    // summary.json: every default written.
    let s = json(&out.join("summary.json"));
    assert_relative_eq!(s["environment"]["g_m_s2"].as_f64().unwrap(), 9.80665);
    assert_relative_eq!(
        s["mass"]["difference_percent"].as_f64().unwrap(),
        -0.2477,
        epsilon = 0.005
    );
    assert_eq!(s["roll_damping"]["model"], "fraction_of_critical");
    assert_eq!(s["method_settings"]["panels_per_half_section"], 12);
    assert_eq!(s["method_settings"]["transom_terms"], false);
    assert_relative_eq!(
        s["output"]["reference_point_m"][0].as_f64().unwrap(),
        -4.5743
    );
    assert!(s["hydrostatics"]["gm_t_m"].as_f64().unwrap() > 1.4);

    // plots: 5 speeds x 6 DOF x (amplitude, phase) x 3 parts of the 13 headings.
    let plots: Vec<_> = std::fs::read_dir(out.join("plots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(plots.len(), 5 * 6 * 2 * 3);
    for p in &plots {
        let t = std::fs::read_to_string(p).unwrap();
        assert!(t.starts_with("<svg"), "{}", p.display());
    }
    assert!(
        out.join("plots/05-25.0kn-roll-amplitude-part2.svg")
            .exists()
    );
    assert!(out.join(mii::outdir::MANIFEST).exists());
}

/// A box barge, 5 stations, given by Froude numbers and nothing optional.
const BOX: &str = r#"[hull]
offsets = "box.csv"
[mass]
cog = [0.0, 0.0, 0.0]
radii_of_gyration = [4.0, 12.5, 12.5]
[roll_damping]
fraction_of_critical = 0.05
[conditions]
froude = [0.0, 0.2]
headings_deg = [180.0, 90.0]
omega_rad_s = [0.4, 0.6, 0.8]
"#;

#[test]
fn defaults_are_written_in_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("section,x_m,point,y_m,z_m\n");
    for (i, x) in [-25.0, -12.5, 0.0, 12.5, 25.0].iter().enumerate() {
        for (k, z) in [-3.0, -1.5, 0.0].iter().enumerate() {
            csv.push_str(&format!("S{i},{x},{},5.0,{z}\n", k + 1));
        }
    }
    std::fs::write(dir.path().join("box.csv"), csv).unwrap();
    let hp = dir.path().join("hull.toml");
    std::fs::write(&hp, BOX).unwrap();
    let out = dir.path().join("out");
    let o = mii::hull::rao(&hp, &out, false).unwrap();
    let s = &o.summary;
    assert_relative_eq!(s["environment"]["rho_kg_m3"].as_f64().unwrap(), 1025.0);
    assert_relative_eq!(
        s["environment"]["g_m_s2"].as_f64().unwrap(),
        mii::spec::DEFAULT_GRAVITY
    );
    assert_eq!(s["mass"]["defaulted"], true);
    assert_relative_eq!(
        s["mass"]["mass_kg"].as_f64().unwrap(),
        1025.0 * 50.0 * 10.0 * 3.0,
        max_relative = 1e-12
    );
    for k in 0..3 {
        assert_relative_eq!(s["output"]["reference_point_m"][k].as_f64().unwrap(), 0.0);
    }
    assert_eq!(s["output"]["plots"], true);
    assert_relative_eq!(
        s["method_settings"]["frequency_ratio"].as_f64().unwrap(),
        1.03
    );
    // Froude 0.2 on the 50 m length over the stations.
    let kn = 0.2 * (mii::spec::DEFAULT_GRAVITY * 50.0).sqrt() / mii::hull::KNOT;
    assert_relative_eq!(
        s["conditions"]["speeds_kn"][1].as_f64().unwrap(),
        kn,
        max_relative = 1e-12
    );
    let sets = read_csv_by_speed(out.join("raos.csv")).unwrap();
    assert_relative_eq!(sets[1].0.unwrap(), kn, max_relative = 1e-12);
    assert!(
        sets[0]
            .1
            .provenance()
            .source
            .contains("= rho x displaced volume of the offsets")
    );
    // Written to disk as returned.
    assert_eq!(json(&out.join("summary.json")), o.summary);
}

/// The figures of docs/methods.md, "Forward speed: strip theory": the
/// built-in frigate's zero-speed heave, pitch and roll by strip theory
/// against the Capytaine 3-D set (the comparison of
/// `shipmotion/tests/strip_frigate.rs`: g 9.81 as the Capytaine run, the
/// Capytaine mesh's mass, 7% of critical roll damping, motions of the
/// centre of gravity), and head-sea pitch at the example's speeds.
/// `MII_WRITE_DOCS=1` rewrites them; otherwise the committed files must
/// equal what this draws.
#[test]
fn methods_figures_are_the_committed_ones() {
    use reports::{XyLine, XyPlot};
    use shipmotion::rao::RaoSet;
    use shipmotion::rao::builtin::{FRIGATE_ROLL_DAMPING, frigate_data};
    use shipmotion::strip::hull::Hull;
    use shipmotion::strip::sections::GridOptions;
    use shipmotion::strip::stf::{RollDampingModel, StripInput, StripModel};
    let fd = frigate_data();
    let cog = [-fd.lcg_aft_of_midship, 0.0, fd.kg - fd.draught];
    let input = StripInput {
        hull: Hull::read_csv(root().join("examples/frigate-sections.csv")).unwrap(),
        mass_kg: Some(fd.displacement_t * 1000.0),
        cog,
        radii_of_gyration: fd.radii_of_gyration,
        roll_damping: RollDampingModel::FractionOfCritical(FRIGATE_ROLL_DAMPING),
        reference_point: cog,
        rho: 1025.0,
        g: 9.81,
        grid: GridOptions::default(),
        transom_terms: false,
    };
    let model = StripModel::new(&input, 6.0).unwrap();
    let capy = RaoSet::builtin_frigate();
    let omegas: Vec<f64> = (0..=190).map(|i| 0.1 + 0.01 * i as f64).collect();
    let curve =
        |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> { omegas.iter().map(|&w| (w, f(w))).collect() };
    let strip = |dof: Dof, mu: f64, u: f64, sc: f64| {
        curve(&|w| model.rao(w, mu, u).unwrap()[dof.index()].norm() * sc)
    };
    let panel = |dof: Dof, mu: f64, sc: f64| {
        curve(&|w| capy.transfer(w, mu).unwrap()[dof.index()].norm() * sc)
    };
    let deg = 180.0 / PI;
    let line = |name: &str, points| XyLine {
        name: name.into(),
        points,
    };
    let figures = [
        (
            "strip-vs-capytaine-heave.svg",
            XyPlot::new(
                "Frigate heave at zero speed: strip theory and Capytaine",
                "wave frequency (rad/s)",
                "heave amplitude (m/m)",
                vec![
                    line("strip, head seas", strip(Dof::Z, PI, 0.0, 1.0)),
                    line("Capytaine, head seas", panel(Dof::Z, PI, 1.0)),
                    line("strip, beam seas", strip(Dof::Z, PI / 2.0, 0.0, 1.0)),
                    line("Capytaine, beam seas", panel(Dof::Z, PI / 2.0, 1.0)),
                ],
                vec![],
                vec![],
            )
            .unwrap(),
        ),
        (
            "strip-vs-capytaine-pitch-roll.svg",
            XyPlot::new(
                "Frigate pitch (head seas) and roll (beam seas) at zero speed",
                "wave frequency (rad/s)",
                "amplitude (deg/m)",
                vec![
                    line("pitch, strip", strip(Dof::Pitch, PI, 0.0, deg)),
                    line("pitch, Capytaine", panel(Dof::Pitch, PI, deg)),
                    line("roll, strip", strip(Dof::Roll, PI / 2.0, 0.0, deg)),
                    line("roll, Capytaine", panel(Dof::Roll, PI / 2.0, deg)),
                ],
                vec![],
                vec![],
            )
            .unwrap(),
        ),
        (
            "strip-pitch-with-speed.svg",
            XyPlot::new(
                "Frigate pitch in head seas by strip theory, with speed",
                "wave frequency (rad/s)",
                "pitch amplitude (deg/m)",
                [0.0, 10.0, 15.0, 20.0, 25.0]
                    .iter()
                    .map(|kn| {
                        line(
                            &format!("{kn:.0} kn"),
                            strip(Dof::Pitch, PI, kn * mii::hull::KNOT, deg),
                        )
                    })
                    .collect(),
                vec![],
                vec![],
            )
            .unwrap(),
        ),
    ];
    let write = std::env::var("MII_WRITE_DOCS").is_ok();
    for (name, plot) in &figures {
        let path = root().join("docs/img").join(name);
        let svg = plot.render_svg().unwrap();
        if write {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &svg).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == svg,
            "docs/img/{name} differs from what the test draws (MII_WRITE_DOCS=1 rewrites it)"
        );
    }
}

/// `roll_damping.ikeda.sea_state`: the built-in frigate's lines (no bilge
/// keels), Ikeda's damping iterated per speed and heading in a
/// Bretschneider sea (Hs 4 m, Tp 10 s); summary.json lists the amplitude
/// (1.880 sigma), the components per condition, head seas without roll.
#[test]
fn frigate_ikeda_iterated_in_a_sea_state() {
    let dir = tempfile::tempdir().unwrap();
    let sections = root().join("examples/frigate-sections.csv");
    let text = std::fs::read_to_string(root().join("examples/frigate-hull.toml"))
        .unwrap()
        .replace(
            "offsets = \"frigate-sections.csv\"",
            &format!("offsets = {:?}", sections.display().to_string()),
        )
        .replace(
            "fraction_of_critical = 0.07         # as the built-in frigate",
            "ikeda = { sea_state = { hs_m = 4.0, tp_s = 10.0 } }",
        )
        .replace(
            "speeds_kn = [0.0, 10.0, 15.0, 20.0, 25.0]",
            "speeds_kn = [0.0, 20.0]",
        )
        .replace(
            "headings_deg = { from = 0.0, to = 180.0, step = 15.0 }",
            "headings_deg = [90.0, 135.0, 180.0]",
        )
        .replace(
            "omega_rad_s = { from = 0.1, to = 2.0, step = 0.025 }",
            "omega_rad_s = { from = 0.2, to = 1.6, step = 0.025 }",
        );
    let hull = dir.path().join("hull.toml");
    std::fs::write(&hull, text).unwrap();
    let out = dir.path().join("rao");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_mii"))
        .arg("rao")
        .arg(&hull)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.join("summary.json"));
    let rd = &s["roll_damping"];
    assert_eq!(rd["model"], "ikeda");
    assert!(rd["linearisation"].as_str().unwrap().contains("iterated"));
    let per = rd["per_condition"].as_array().unwrap();
    assert_eq!(per.len(), 6);
    for p in per {
        println!("{p}");
        let heading = p["heading_deg"].as_f64().unwrap();
        if (heading - 180.0).abs() < 1e-9 {
            assert_eq!(p["method"], "no_roll");
            continue;
        }
        assert_eq!(p["method"], "ikeda_iterated");
        let (a, sd) = (
            p["roll_amplitude_deg"].as_f64().unwrap(),
            p["roll_std_deg"].as_f64().unwrap(),
        );
        assert_relative_eq!(a, (9.0 * PI / 8.0).sqrt() * sd, max_relative = 1e-5);
        let c = &p["components_at_mean_frequency_n_m_s_rad"];
        assert!(c["eddy"].as_f64().unwrap() > 0.0);
        assert!(c["friction"].as_f64().unwrap() > 0.0);
        let lift = c["lift"].as_f64().unwrap();
        if p["speed_kn"].as_f64().unwrap() > 0.0 {
            assert!(lift > 0.0);
        } else {
            assert!(lift.abs() < 1e-9);
        }
    }
    let sets = read_csv_by_speed(out.join("raos.csv")).unwrap();
    let src = &sets[0].1.provenance().source;
    assert!(src.contains("Hs = 4 m, Tp = 10 s"), "{src}");
    // Beam seas at zero speed: the library's iteration gives the same.
    let hf = mii::hull::load(&hull).unwrap();
    let (_, _, lin) = mii::hull::compute_with_roll(&hf).unwrap();
    let l = &lin.unwrap()[0][0];
    assert_relative_eq!(
        l.roll_amplitude.to_degrees(),
        per[0]["roll_amplitude_deg"].as_f64().unwrap(),
        max_relative = 1e-9
    );
}
