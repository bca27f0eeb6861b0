//! Ikeda roll damping: structure of the components (lift linear in speed,
//! friction speed factor, bilge-keel equivalent linearisation by energy per
//! cycle), and its use in the strip-theory equations.

use approx::assert_relative_eq;
use shipmotion::strip::hull::Hull;
use shipmotion::strip::ikeda::{BilgeKeels, IkedaHull, NU_SEA_WATER};
use shipmotion::strip::sections::GridOptions;
use shipmotion::strip::stf::{RollDampingModel, StripInput, StripModel};
use std::f64::consts::PI;

fn frigate_like() -> IkedaHull {
    IkedaHull {
        length: 124.5,
        beam: 14.8,
        draught: 4.98,
        cb: 0.50,
        cm: 0.80,
        wetted_surface: 2000.0,
        og: -0.63,
        bilge_keels: Some(BilgeKeels {
            span_m: 0.6,
            length_m: 40.0,
            r_b: 7.5,
        }),
        rho: 1025.0,
        nu: NU_SEA_WATER,
    }
}

#[test]
fn lift_is_linear_in_speed_and_friction_factor() {
    let h = frigate_like();
    let (w, phi) = (0.6, 10f64.to_radians());
    let c0 = h.components(w, phi, 0.0).unwrap();
    let c1 = h.components(w, phi, 5.0).unwrap();
    let c2 = h.components(w, phi, 10.0).unwrap();
    assert!(c0.lift.abs() < 1e-12);
    assert!(c1.lift > 0.0);
    assert_relative_eq!(c2.lift, 2.0 * c1.lift, max_relative = 1e-12);
    // Independent of amplitude and frequency.
    let c3 = h.components(1.1, 3f64.to_radians(), 5.0).unwrap();
    assert_relative_eq!(c3.lift, c1.lift, max_relative = 1e-12);
    // Closed form at U = 5 m/s (kappa = 0 for C_M = 0.80).
    let d: f64 = 4.98;
    let k_n = 2.0 * PI * d / 124.5;
    let (lo, lr, og) = (0.3 * d, 0.5 * d, -0.63);
    let e = 0.5
        * 1025.0
        * 124.5
        * d
        * 5.0
        * k_n
        * lo
        * lr
        * (1.0 + 1.4 * og / lr + 0.7 * og * og / (lo * lr));
    assert_relative_eq!(c1.lift, e, max_relative = 1e-12);
    // Friction: the speed factor 1 + 4.1 U/(w L).
    assert_relative_eq!(
        c1.friction,
        c0.friction * (1.0 + 4.1 * 5.0 / (w * 124.5)),
        max_relative = 1e-12
    );
    assert_relative_eq!(c0.friction, c0.friction_zero_speed, max_relative = 1e-12);
    // Laminar Kato friction: independent of the amplitude, ~ sqrt(w).
    let ca = h.components(w, 2.0 * phi, 0.0).unwrap();
    assert_relative_eq!(ca.friction, c0.friction, max_relative = 1e-12);
    let cw = h.components(4.0 * w, phi, 0.0).unwrap();
    assert_relative_eq!(cw.friction, 2.0 * c0.friction, max_relative = 1e-12);
    assert!(c0.eddy.is_none());
    assert_relative_eq!(c1.total(), c1.friction + c1.lift + c1.bilge_keel);
}

/// The linear coefficient dissipates per cycle the energy of the quadratic
/// drag `rho/2 C_D b v|v|` of the keel pair at `v = f r_b dphi/dt`.
#[test]
fn bilge_keel_equivalent_linearisation() {
    let h = frigate_like();
    let bk = h.bilge_keels.unwrap();
    let (w, phi) = (0.6, 8f64.to_radians());
    let c = h.components(w, phi, 0.0).unwrap();
    let f = 1.0 + 0.3 * (-160.0 * (1.0 - h.cm)).exp();
    let cd = 22.5 * bk.span_m / (PI * bk.r_b * phi * f) + 2.4;
    let n = 20000;
    let dt = 2.0 * PI / w / n as f64;
    let mut e_quad = 0.0;
    for i in 0..n {
        let t = (i as f64 + 0.5) * dt;
        let rate = -phi * w * (w * t).sin();
        let v = f * bk.r_b * rate;
        // Two keels, force x lever r_b, times roll rate.
        let m = 2.0 * 0.5 * 1025.0 * cd * bk.span_m * bk.length_m * v * v.abs() * bk.r_b;
        e_quad += m * rate * dt;
    }
    let e_lin = PI * c.bilge_keel * w * phi * phi;
    assert_relative_eq!(e_quad, e_lin, max_relative = 1e-6);
    assert!(h.components(w, 0.0, 0.0).is_err());
    assert!(h.components(-1.0, phi, 0.0).is_err());
}

#[test]
fn ikeda_in_the_equations_damps_roll_more_with_speed() {
    let mut text = String::from("section,x_m,point,y_m,z_m\n");
    for i in 0..=20 {
        let x = -50.0 + 5.0 * i as f64;
        let fx = 1.0 - (x / 50.0_f64).powi(2);
        for j in 0..=8 {
            let z = -6.0 * (1.0 - j as f64 / 8.0);
            let y = 5.0 * fx * (1.0 - (z / 6.0_f64).powi(2));
            text.push_str(&format!("{i},{x},{j},{y},{z}\n"));
        }
    }
    let hull = Hull::parse_csv(&text, "<wigley>").unwrap();
    let hs = hull.hydrostatics(1025.0, 9.81, 1.0, [0.0; 3]);
    let zg = hs.z_g_for_gm_t(0.8);
    let ik = IkedaHull::from_hull(&hull, zg, Some((0.4, -20.0, 20.0)), 1025.0).unwrap();
    assert_relative_eq!(ik.length, 100.0);
    assert!(ik.wetted_surface > 100.0 * 12.0 && ik.wetted_surface < 100.0 * 22.0);
    let input = StripInput {
        hull,
        mass_kg: None,
        cog: [0.0, 0.0, zg],
        radii_of_gyration: [4.0, 25.0, 25.0],
        roll_damping: RollDampingModel::Ikeda {
            hull: ik,
            roll_amplitude: 5f64.to_radians(),
        },
        reference_point: [0.0; 3],
        rho: 1025.0,
        g: 9.81,
        grid: GridOptions {
            panels: 10,
            ratio: 1.05,
            ..GridOptions::default()
        },
        transom_terms: false,
    };
    let m = StripModel::new(&input, 2.5).unwrap();
    let wn = m.roll_natural_frequency().unwrap();
    let b0 = m.roll_damping_added(wn, 0.0);
    let b8 = m.roll_damping_added(wn, 8.0);
    assert!(b8 > 1.5 * b0, "{b0} {b8}");
    // Beam seas at the roll natural frequency (zero speed) vs bow-quartering
    // at speed is not comparable; compare beam seas at two speeds (encounter
    // frequency equal to the wave frequency in beam seas).
    let r0 = m.rao(wn, PI / 2.0, 0.0).unwrap()[3].norm();
    let r8 = m.rao(wn, PI / 2.0, 8.0).unwrap()[3].norm();
    assert!(r8 < r0, "{r0} {r8}");
}
