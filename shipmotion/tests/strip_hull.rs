//! Hull offsets: parsing, validation errors, hydrostatics against closed
//! forms (box and V-shaped barges), the mass check.

use approx::assert_relative_eq;
use shipmotion::Error;
use shipmotion::strip::hull::{Hull, check_mass};

/// A CSV of `n` stations from x = -L/2 to L/2, each section given by `pts`.
fn csv(n: usize, length: f64, pts: &[(f64, f64)]) -> String {
    let mut s = String::from("section,x_m,point,y_m,z_m\n");
    for i in 0..n {
        let x = -length / 2.0 + length * i as f64 / (n - 1) as f64;
        for (k, (y, z)) in pts.iter().enumerate() {
            s.push_str(&format!("S{i},{x},{},{y},{z}\n", k + 1));
        }
    }
    s
}

#[test]
fn box_barge_hydrostatics_closed_form() {
    // L 100, B 10, T 5; flat bottom given from (5, -5): closed to the keel.
    let text = csv(101, 100.0, &[(5.0, -5.0), (5.0, -2.0), (5.0, 0.0)]);
    let hull = Hull::parse_csv(&text, "<box>").unwrap();
    let (rho, g) = (1025.0, 9.81);
    let v = 100.0 * 10.0 * 5.0;
    let zg = -1.0;
    let hs = hull.hydrostatics(rho, g, rho * v, [0.0, 0.0, zg]);
    assert_relative_eq!(hs.volume, v, max_relative = 1e-12);
    assert_relative_eq!(hs.zb, -2.5, max_relative = 1e-12);
    assert_relative_eq!(hs.lcb, 0.0, epsilon = 1e-9);
    assert_relative_eq!(hs.waterplane_area, 1000.0, max_relative = 1e-12);
    assert_relative_eq!(hs.it, 100.0 * 1000.0 / 12.0, max_relative = 1e-12);
    // Trapezoid on x^2 with h = 1: exact value + (b - a) h^2 f''/12.
    let il_exact = 10.0 * 100f64.powi(3) / 12.0;
    assert_relative_eq!(hs.il, il_exact + 100.0 * 20.0 / 12.0, max_relative = 1e-9);
    assert_relative_eq!(hs.c33, rho * g * 1000.0, max_relative = 1e-12);
    assert_relative_eq!(hs.c35, 0.0, epsilon = 1e-6);
    // GM = KB + BM - KG = zb + It/V - zg.
    let gm = -2.5 + (1000.0 / 12.0) / 50.0 * 100.0 / 100.0 - zg;
    assert_relative_eq!(hs.gm_t(zg), gm, max_relative = 1e-12);
    assert_relative_eq!(hs.c44, rho * g * v * gm, max_relative = 1e-12);
    assert_relative_eq!(hs.z_g_for_gm_t(gm), zg, max_relative = 1e-12);
    assert_relative_eq!(hull.beam(), 10.0);
    assert_relative_eq!(hull.draught(), 5.0);
    assert_relative_eq!(hull.length(), 100.0);
}

#[test]
fn v_section_centroid_and_clipping_above_waterline() {
    // Triangle: keel at (0, -3), waterline at (2, 0); the given contour goes
    // on above the waterline to (2.4, 0.6), cut at z = 0 by interpolation.
    let text = csv(3, 10.0, &[(0.0, -3.0), (2.4, 0.6)]);
    let hull = Hull::parse_csv(&text, "<v>").unwrap();
    let s = &hull.sections()[1];
    assert_relative_eq!(s.half_beam(), 2.0, max_relative = 1e-12);
    assert_relative_eq!(s.area(), 6.0, max_relative = 1e-12);
    assert_relative_eq!(s.centroid_z(), -1.0, max_relative = 1e-12);
}

#[test]
fn sections_out_of_order_named() {
    let mut text = csv(4, 30.0, &[(0.0, -2.0), (3.0, 0.0)]);
    text = text.replace("S2,5,", "S2,-20,");
    let e = Hull::parse_csv(&text, "hull.csv").unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, Error::HullOffsets { .. }), "{m}");
    assert!(
        m.contains("`S2`") && m.contains("out of order") && m.contains("S1"),
        "{m}"
    );
    // The file and the line of the section's first row.
    assert!(m.starts_with("hull.csv:6: "), "{m}");
}

#[test]
fn crossing_points_named() {
    // Contour: keel (0,-3) -> (3,-3) -> (3,-1) -> (1,-2.5)?? -> (2,-4)... a
    // zig-zag whose last segment crosses the bottom.
    let text = csv(
        3,
        10.0,
        &[
            (0.0, -3.0),
            (3.0, -3.0),
            (3.0, -1.0),
            (1.0, -4.0),
            (2.0, 0.0),
        ],
    );
    let e = Hull::parse_csv(&text, "hull.csv").unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("crosses itself") && m.contains("section `S0`"),
        "{m}"
    );
    assert!(m.contains("point 4") || m.contains("point 5"), "{m}");
    // The file and the line of that point (S0's points on lines 2 to 6).
    assert!(
        m.starts_with("hull.csv:5: ") || m.starts_with("hull.csv:6: "),
        "{m}"
    );
}

#[test]
fn waterline_above_points_named() {
    let mut text = csv(3, 10.0, &[(0.0, -3.0), (2.0, 0.0)]);
    text = text.replace("S1,0,2,2,0", "S1,0,2,2,-0.5");
    let e = Hull::parse_csv(&text, "hull.csv").unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("section `S1`, point 2") && m.contains("waterline"),
        "{m}"
    );
    assert!(m.starts_with("hull.csv:5: "), "{m}");
}

#[test]
fn other_bad_inputs() {
    let ok = csv(3, 10.0, &[(0.0, -3.0), (2.0, 0.0)]);
    assert!(Hull::parse_csv(&ok, "h").is_ok());
    let e = Hull::parse_csv(&ok.replace("S1,0,2,2,0", "S1,0,2,-2,0"), "h").unwrap_err();
    assert!(e.to_string().contains("port side"), "{e}");
    let e = Hull::parse_csv(&ok.replace("S1,0,2,2,0", "S1,0,2,abc,0"), "h").unwrap_err();
    assert!(matches!(e, Error::Parse { line: 5, .. }), "{e}");
    let e = Hull::parse_csv(&ok.replace("S1,0,2,2,0", "S1,0,1,2,0"), "h").unwrap_err();
    assert!(e.to_string().contains("increasing"), "{e}");
    let e = Hull::parse_csv(&ok.replace("section,", "sect,"), "h").unwrap_err();
    assert!(e.to_string().contains("`section`"), "{e}");
    // Returning to the centreline between keel and waterline.
    let t = csv(
        3,
        10.0,
        &[(0.0, -3.0), (2.0, -2.0), (0.0, -1.0), (2.0, 0.0)],
    );
    let e = Hull::parse_csv(&t, "h").unwrap_err();
    assert!(e.to_string().contains("centreline"), "{e}");
}

#[test]
fn mass_check() {
    let d = 1.0e6;
    let m = check_mass(None, d).unwrap();
    assert!(m.defaulted);
    assert_relative_eq!(m.mass_kg, d);
    let m = check_mass(Some(1.015e6), d).unwrap();
    assert_relative_eq!(m.mass_kg, 1.015e6);
    assert_relative_eq!(m.difference, 0.015, max_relative = 1e-12);
    assert!(m.note().contains("+1.50%"), "{}", m.note());
    let e = check_mass(Some(0.97e6), d).unwrap_err();
    match &e {
        Error::MassMismatch { percent, .. } => {
            assert_relative_eq!(*percent, -3.0, max_relative = 1e-9)
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("-3.00%"), "{e}");
    assert!(check_mass(Some(f64::NAN), d).is_err());
}
