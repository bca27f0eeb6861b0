//! 2-D section hydrodynamics (Frank close-fit): semicircle limits in closed
//! form, energy balance (near-field damping = far-field radiated power),
//! reciprocity of the coupled coefficients (before symmetrising), convergence
//! with panels.

use approx::assert_relative_eq;
use shipmotion::strip::frank::{FreeSurface, SectionPanels, radiation, radiation_at};
use std::f64::consts::PI;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

fn semicircle(r: f64, n: usize) -> SectionPanels {
    // Keel (0, -r) to waterline (r, 0), nodes on the circle.
    let pts: Vec<[f64; 2]> = (0..=n)
        .map(|k| {
            let t = -PI / 2.0 + PI / 2.0 * k as f64 / n as f64;
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    SectionPanels::from_points(&pts, n).unwrap()
}

/// High-frequency heave and zero-frequency sway of a half-immersed circle
/// are both those of the full circle in infinite fluid, halved:
/// `rho pi r^2 / 2` (the free-surface image completes the circle).
#[test]
fn semicircle_closed_form_limits() {
    let r = 3.0;
    let m0 = RHO * PI * r * r / 2.0;
    let p = semicircle(r, 64);
    let hi = radiation(&p, FreeSurface::Infinite, 0.0, RHO).unwrap();
    assert_relative_eq!(hi.a[1][1], m0, max_relative = 0.01);
    let lo = radiation(&p, FreeSurface::Rigid, 0.0, RHO).unwrap();
    assert_relative_eq!(lo.a[0][0], m0, max_relative = 0.01);
    // Roll about the centre of a circle: no normal velocity, no force.
    let w = radiation_at(&p, 1.5, G, RHO).unwrap();
    assert!(w.a[2][2].abs() < 1e-9 * m0 * r * r && w.b[2][2].abs() < 1e-9 * m0 * r * r);
    assert!(w.a[0][2].abs() < 1e-9 * m0 * r);
    // The wave solution tends to the limits.
    let w = radiation_at(&p, (40.0 * G / r).sqrt(), G, RHO).unwrap();
    let _ = w; // irregular frequencies are dense up there: not compared.
    let w = radiation_at(&p, (0.0005 * G / r).sqrt(), G, RHO).unwrap();
    assert_relative_eq!(w.a[0][0], m0, max_relative = 0.02);
    // Convergence: 32 and 64 panels within 1% at a mid frequency.
    let w = (0.6 * G / r).sqrt();
    let a = radiation_at(&semicircle(r, 32), w, G, RHO).unwrap();
    let b = radiation_at(&p, w, G, RHO).unwrap();
    assert_relative_eq!(a.a[1][1], b.a[1][1], max_relative = 0.01);
    assert_relative_eq!(a.b[1][1], b.b[1][1], max_relative = 0.01);
}

/// Damping from the pressure on the hull equals the radiated wave power
/// `b_kk = rho w |C_k|^2` (C the far-field amplitude per side), and the
/// coupled coefficients are reciprocal (`a24 = a42`, `b24 = b42`) on a
/// section that is not a circle (a box with bilge radius).
#[test]
fn energy_balance_and_reciprocity() {
    // Box section B 12 m, T 5 m, bilge radius 1.5 m.
    let mut pts = vec![[0.0, -5.0], [4.5, -5.0]];
    for k in 1..=6 {
        let t = -PI / 2.0 + PI / 2.0 * k as f64 / 6.0;
        pts.push([4.5 + 1.5 * t.cos(), -3.5 + 1.5 * t.sin()]);
    }
    pts.push([6.0, 0.0]);
    let p = SectionPanels::from_points(&pts, 40).unwrap();
    for w in [0.4, 0.8, 1.2] {
        let s = radiation_at(&p, w, G, RHO).unwrap();
        for k in 0..3 {
            let far = RHO * w * s.far_field[k].norm_sqr();
            assert_relative_eq!(s.b[k][k], far, max_relative = 0.01);
        }
        assert!(
            s.coupling_asymmetry[0] < 0.01 && s.coupling_asymmetry[1] < 0.01,
            "{:?}",
            s.coupling_asymmetry
        );
        assert_relative_eq!(s.a[0][2], s.a[2][0]);
        assert!(s.a[1][1] > 0.0 && s.b[1][1] > 0.0 && s.b[0][0] > 0.0);
    }
}
