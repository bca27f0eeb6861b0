//! Viscous roll damping by Ikeda's component method (Ikeda, Himeno and
//! Tanaka 1978; collected in Himeno 1981, "Prediction of ship roll damping:
//! state of the art", University of Michigan NAME report 239, and in the
//! ITTC recommended procedure 7.5-02-07-04.5), linearised at a roll
//! amplitude: the caller iterates the amplitude per sea state.
//!
//! Each component is an equivalent linear coefficient `B` (N m s/rad) of
//! the roll moment about the roll axis through G, taken as a couple (the
//! same about O, where the strip-theory equations are written):
//!
//! - **friction** (Kato, laminar skin friction on the wetted surface, with
//!   Ikeda's speed correction):
//!   `B_F = 4/(3 pi) rho S r_f^3 phi_a w C_f (1 + 4.1 U/(w L))`,
//!   `C_f = 1.328 (3.22 r_f^2 phi_a^2 w / nu)^(-1/2)`,
//!   `r_f = ((0.887 + 0.145 C_B) S/L + 2 OG) / pi`;
//! - **lift** (the hull as a low-aspect-ratio wing at the roll-induced angle
//!   of attack; linear in speed, independent of amplitude and frequency):
//!   `B_L = rho/2 S_L U k_N l_O l_R (1 + 1.4 OG/l_R + 0.7 OG^2/(l_O l_R))`,
//!   `S_L = L d`, `k_N = 2 pi d/L + kappa (4.1 B/L - 0.045)`, `kappa` = 0,
//!   0.1, 0.3 for midship coefficients up to 0.92, 0.97, 0.99 (and above),
//!   `l_O = 0.3 d`, `l_R = 0.5 d`;
//! - **bilge keels, normal force** (drag of the keel pair, equivalent
//!   linearisation of `F = rho/2 C_D b v|v|` at velocity `v = f r_b
//!   dphi/dt`, which dissipates per cycle what `B` does:
//!   `B_BKN = 8/(3 pi) rho r_b^3 l_BK b_BK w phi_a f^2 C_D` for the pair),
//!   `C_D = 22.5 b_BK/(pi r_b phi_a f) + 2.4`,
//!   `f = 1 + 0.3 exp(-160 (1 - sigma))`; zero speed (Ikeda's speed effect
//!   on bilge keels is not included);
//! - **wave** damping is the strip theory's own potential-flow `B44`
//!   ([`super::stf`]), not added here;
//! - **eddy** damping of the bare hull (Ikeda's separation damping, which
//!   falls with speed as `(0.04 K)^2 / (1 + (0.04 K)^2)`, `K = w L / U`) and
//!   the bilge keels' hull-pressure component are **not implemented**
//!   ([`IkedaComponents::eddy`] is `None`).
//!
//! `OG` is the height of the waterline above G (positive when G is below
//! the waterline), `nu` the kinematic viscosity of water.
//!
//! No component is checked against a published worked example here (none
//! was at hand to cite); the tests check the structure: the lift
//! component's linear speed dependence, the friction speed factor, and the
//! equivalent linearisation of the bilge-keel drag by energy per cycle.

use super::hull::Hull;
use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Kinematic viscosity of sea water at 15 degC, m^2/s (ITTC).
pub const NU_SEA_WATER: f64 = 1.188_31e-6;

/// Bilge keels (a pair, one each side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BilgeKeels {
    /// Span (breadth) of each keel, m.
    pub span_m: f64,
    /// Length of each keel, m.
    pub length_m: f64,
    /// Distance from the roll axis (G) to the keels, m.
    pub r_b: f64,
}

/// The hull data Ikeda's formulas use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkedaHull {
    /// Length, m.
    pub length: f64,
    /// Waterline beam, m.
    pub beam: f64,
    /// Draught, m.
    pub draught: f64,
    /// Block coefficient.
    pub cb: f64,
    /// Midship section coefficient (also Ikeda's `sigma`).
    pub cm: f64,
    /// Wetted surface, m^2.
    pub wetted_surface: f64,
    /// Height of the waterline above G, m (positive: G below the waterline).
    pub og: f64,
    /// Bilge keels, if any.
    pub bilge_keels: Option<BilgeKeels>,
    /// Water density, kg/m^3.
    pub rho: f64,
    /// Kinematic viscosity, m^2/s.
    pub nu: f64,
}

/// Girth of a section (both sides), m.
fn girth(points: &[[f64; 2]]) -> f64 {
    2.0 * points
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum::<f64>()
}

impl IkedaHull {
    /// From hull offsets: length over the stations, maximum beam and
    /// draught, `C_B = V/(L B d)`, `C_M` of the section of largest area,
    /// wetted surface by the trapezoidal rule on the section girths; G at
    /// height `z_g` (m, from the waterline); bilge keels of span `span_m`
    /// from `x_from_m` to `x_to_m` at the distance from G of the point of the
    /// largest section farthest from G.
    pub fn from_hull(
        hull: &Hull,
        z_g: f64,
        bilge_keels: Option<(f64, f64, f64)>,
        rho: f64,
    ) -> Result<Self> {
        let (length, beam, draught) = (hull.length(), hull.beam(), hull.draught());
        let volume = hull.volume();
        let mid = hull
            .sections()
            .iter()
            .max_by(|a, b| a.area().total_cmp(&b.area()))
            .expect("a hull has sections");
        let cm = mid.area() / (2.0 * mid.half_beam() * mid.draught()).max(f64::MIN_POSITIVE);
        let wetted_surface = hull.integrate(|s| girth(&s.points));
        let bk = match bilge_keels {
            None => None,
            Some((span, from, to)) => {
                if !(span.is_finite() && span > 0.0 && to > from) {
                    return Err(Error::Invalid(format!(
                        "bilge keels: span_m = {span} (> 0), x_from_m = {from} < x_to_m = {to} expected"
                    )));
                }
                let r_b = mid
                    .points
                    .iter()
                    .map(|p| (p[0] * p[0] + (p[1] - z_g).powi(2)).sqrt())
                    .fold(0.0, f64::max);
                Some(BilgeKeels {
                    span_m: span,
                    length_m: to - from,
                    r_b,
                })
            }
        };
        Ok(Self {
            length,
            beam,
            draught,
            cb: volume / (length * beam * draught),
            cm,
            wetted_surface,
            og: -z_g,
            bilge_keels: bk,
            rho,
            nu: NU_SEA_WATER,
        })
    }

    /// The components at roll frequency `omega` (rad/s), roll amplitude
    /// `phi_a` (rad) and speed `u` (m/s).
    pub fn components(&self, omega: f64, phi_a: f64, u: f64) -> Result<IkedaComponents> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(Error::param("omega", omega, "a roll frequency > 0 rad/s"));
        }
        if !(phi_a.is_finite() && phi_a > 0.0) {
            return Err(Error::param(
                "roll_amplitude",
                phi_a,
                "a roll amplitude > 0 rad",
            ));
        }
        if !(u.is_finite() && u >= 0.0) {
            return Err(Error::param("speed", u, "a speed >= 0 m/s"));
        }
        let rho = self.rho;
        let (l, d) = (self.length, self.draught);
        // Friction.
        let r_f = ((0.887 + 0.145 * self.cb) * self.wetted_surface / l + 2.0 * self.og) / PI;
        let cf = 1.328 * (3.22 * r_f * r_f * phi_a * phi_a * omega / self.nu).powf(-0.5);
        let friction_zero_speed =
            4.0 / (3.0 * PI) * rho * self.wetted_surface * r_f.powi(3) * phi_a * omega * cf;
        let friction = friction_zero_speed * (1.0 + 4.1 * u / (omega * l));
        // Lift.
        let kappa = if self.cm <= 0.92 {
            0.0
        } else if self.cm <= 0.97 {
            0.1
        } else {
            0.3
        };
        let k_n = 2.0 * PI * d / l + kappa * (4.1 * self.beam / l - 0.045);
        let (l_o, l_r) = (0.3 * d, 0.5 * d);
        let og = self.og;
        let lift = 0.5
            * rho
            * (l * d)
            * u
            * k_n
            * l_o
            * l_r
            * (1.0 + 1.4 * og / l_r + 0.7 * og * og / (l_o * l_r));
        // Bilge keels, normal force.
        let bilge_keel = self.bilge_keels.map_or(0.0, |bk| {
            let f = 1.0 + 0.3 * (-160.0 * (1.0 - self.cm)).exp();
            let cd = 22.5 * bk.span_m / (PI * bk.r_b * phi_a * f) + 2.4;
            8.0 / (3.0 * PI)
                * rho
                * bk.r_b.powi(3)
                * bk.length_m
                * bk.span_m
                * omega
                * phi_a
                * f
                * f
                * cd
        });
        Ok(IkedaComponents {
            friction,
            friction_zero_speed,
            lift,
            bilge_keel,
            eddy: None,
        })
    }
}

/// Ikeda's components at one condition, N m s/rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkedaComponents {
    /// Skin friction, with the speed correction.
    pub friction: f64,
    /// Skin friction at zero speed.
    pub friction_zero_speed: f64,
    /// Hull lift (linear in speed).
    pub lift: f64,
    /// Bilge keels, normal-force component (zero speed).
    pub bilge_keel: f64,
    /// Bare-hull eddy damping: not implemented (`None`).
    pub eddy: Option<f64>,
}

impl IkedaComponents {
    /// Sum of the implemented viscous components (wave damping excluded:
    /// it is the strip theory's own).
    pub fn total(&self) -> f64 {
        self.friction + self.lift + self.bilge_keel + self.eddy.unwrap_or(0.0)
    }
}
