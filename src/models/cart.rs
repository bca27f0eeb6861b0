//! CRT3D: the two-body cart on the deck, derived from first principles
//! (docs/models.md, section "Cart"; the seed's eq. 76-79 `T_TOMO` is not a rotation matrix).
//!
//! # Model
//!
//! The lower body (mass `m1`, inertia `I1` about its CG, MO axes) translates
//! along the MO x axis only: its CG B is at `r_B = cg_lower + s x` (MO, from
//! the station point A). The upper body (mass `m2`, inertia `I2` about its
//! CG, TO axes) turns about the deck normal at the pivot R, `r_R = r_B +
//! pivot`, with `T_TOMO = Rz(phi)`; its CG T is at `r_T = r_R + Rz(phi) p`
//! (`p = cg_upper`, TO from R). Generalized coordinates: `s` (travel, m) and
//! `phi` (turn, rad).
//!
//! Accelerations (MO components of inertial accelerations; `aA = Q^T (a_A +
//! g Z)` carries gravity, `w = w_m`, `a = a_m`, `rho = Rz(phi) p`):
//!
//! ```text
//! a_B   = aA + a x r_B + w x (w x r_B) + 2 w x (s' x) + s'' x
//! a_R   = same with r_R
//! a_T   = a_R + a x rho + w x (w x rho) + 2 w x (phi' z x rho)
//!         + phi'' z x rho + phi'^2 z x (z x rho)
//! alpha2 = a + w x (phi' z) + phi'' z,   w2 = w + phi' z
//! ```
//!
//! Unknowns: `s''`, `phi''`, the deck's force on the lower body `F1` (its x
//! component is the known spring/damper/stop force: free travel otherwise)
//! and moment `M1`, the pin's force on the upper body `F2` and its x, y
//! moments (its z moment is the known torsion spring/damper/stop). Newton's
//! x equation of both bodies and Euler's z equation of the upper body about R
//! give two equations in `(s'', phi'')` with the symmetric mass matrix
//!
//! ```text
//! [ m1 + m2          -m2 rho_y              ] [s''  ]
//! [ -m2 rho_y        I2zz + m2 (rho_x^2 + rho_y^2) ] [phi''] = ...
//! ```
//!
//! and then the reactions follow explicitly:
//!
//! ```text
//! F2 = m2 a_T - F_ext
//! M2 = I2 alpha2 + w2 x I2 w2 + rho x m2 a_T - (r_e - r_R) x F_ext   (about R)
//! F1 = m1 a_B + F2
//! M1 = I1 a + w x I1 w + r_B x m1 a_B + r_R x F2 + M2                 (about A)
//! ```
//!
//! `(F1, M1)` is the deck's reaction on the cart at A (MO); the x component
//! of `F1` equals the spring force and the z component of `M2` the torsion,
//! which the tests check. A locked coordinate keeps its initial value and its
//! generalized reaction is what Newton/Euler then require.
//!
//! Optional springs and dampers (seed 5.5): along MO x between the deck and
//! the lower body (`F1x = -k s - c s'`, rest at `s = 0`), and torsional between
//! the bodies (`M2z = -k phi - c phi'`). Travel and turn limits are penalty
//! bump stops ([`StopParams`]) with the coordinates' own inertias
//! (`m1 + m2` and `I2zz + m2 |p_xy|^2`).

use crate::error::{Error, Result};
use crate::models::graham::validate_inertia;
use crate::models::stepper::{
    Attachment, Channels, Event, EventKind, Model, ModelOutput, StopParams, StopSide, stop_side,
    validate_range,
};
use criteria::indices::Reaction;
use nalgebra::{Matrix3, Vector3};
use shipmotion::frames::{InVec, MoVec, ShVec, ToVec, rot_z};
use shipmotion::kinematics::{STANDARD_GRAVITY, StationFrame, StationState};

/// A linear spring and damper (translational: N/m, N s/m; torsional: N m/rad,
/// N m s/rad).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct SpringDamper {
    /// Stiffness (>= 0).
    pub k: f64,
    /// Damping (>= 0).
    pub c: f64,
}

/// A constant force on the upper body: `force` (IN, N) at `point` (TO, m,
/// from the upper body's CG, as in the seed).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct UpperBodyForce {
    /// The force, IN, N.
    pub force: InVec,
    /// Its point of application, TO from the upper body's CG, m.
    pub point: ToVec,
}

/// Parameters of a cart (plain data; validated by [`Cart::new`]). Defaults are
/// the seed's Table 4.
#[derive(Clone, Debug, PartialEq)]
pub struct CartConfig {
    /// The station: point A (SH, m, from G) and heading `beta` (rad) of the
    /// travel direction (MO x). Default at G, `beta = 0`.
    pub station: StationFrame,
    /// Lower body mass `m1`, kg (> 0). Default 78.
    pub mass_lower: f64,
    /// Upper body mass `m2`, kg (> 0). Default 22.
    pub mass_upper: f64,
    /// Lower body inertia about its CG, MO axes, kg m^2. Default `diag(10, 10, 1)`.
    pub inertia_lower: Matrix3<f64>,
    /// Upper body inertia about its CG, TO axes, kg m^2. Default `diag(10, 10, 1)`.
    pub inertia_upper: Matrix3<f64>,
    /// Lower body CG from A at `s = 0`, MO, m. Default `(0, 0, 0.9)`.
    pub cg_lower: MoVec,
    /// Pivot R from the lower body's CG, MO, m. Default 0.
    pub pivot: MoVec,
    /// Upper body CG from the pivot, TO, m. Default 0.
    pub cg_upper: ToVec,
    /// Gravitational acceleration, m/s^2. Default standard gravity.
    pub gravity: f64,
    /// Spring and damper along MO x between deck and lower body. Default none.
    pub spring: SpringDamper,
    /// Torsional spring and damper between the bodies. Default none.
    pub torsion: SpringDamper,
    /// Travel range `[min, max]` of `s`, m. Default unlimited.
    pub travel_limits: [f64; 2],
    /// Turn range `[min, max]` of `phi`, rad. Default unlimited.
    pub turn_limits: [f64; 2],
    /// Penalty parameters of the bump stops.
    pub stop: StopParams,
    /// Lock flags `[s, phi]`. Default unlocked.
    pub locked: [bool; 2],
    /// Initial `[s, phi]`, m and rad. Default 0.
    pub initial: [f64; 2],
    /// Initial `[s', phi']`, m/s and rad/s. Default 0.
    pub initial_rate: [f64; 2],
    /// A constant external force on the upper body (besides the link).
    pub external_force: Option<UpperBodyForce>,
    /// Where the link attaches, TO from the upper body's CG, m. Default 0.
    pub link_point: ToVec,
}

impl Default for CartConfig {
    fn default() -> Self {
        Self {
            station: StationFrame::new(ShVec::zeros(), 0.0),
            mass_lower: 78.0,
            mass_upper: 22.0,
            inertia_lower: Matrix3::from_diagonal(&Vector3::new(10.0, 10.0, 1.0)),
            inertia_upper: Matrix3::from_diagonal(&Vector3::new(10.0, 10.0, 1.0)),
            cg_lower: MoVec::new(0.0, 0.0, 0.9),
            pivot: MoVec::zeros(),
            cg_upper: ToVec::zeros(),
            gravity: STANDARD_GRAVITY,
            spring: SpringDamper::default(),
            torsion: SpringDamper::default(),
            travel_limits: [f64::NEG_INFINITY, f64::INFINITY],
            turn_limits: [f64::NEG_INFINITY, f64::INFINITY],
            stop: StopParams::default(),
            locked: [false; 2],
            initial: [0.0; 2],
            initial_rate: [0.0; 2],
            external_force: None,
            link_point: ToVec::zeros(),
        }
    }
}

/// The cart's solution at one state.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CartSolution {
    /// `[s'', phi'']`, m/s^2 and rad/s^2 (0 when locked).
    pub acc: [f64; 2],
    /// Deck's force on the lower body, MO, N.
    pub deck_force: MoVec,
    /// Deck's moment on the lower body about A, MO, N m.
    pub deck_moment: MoVec,
    /// Pin's force on the upper body at R, MO, N.
    pub pin_force: MoVec,
    /// Pin's moment on the upper body about R, MO, N m (its z component is the
    /// torsion spring/damper/stop moment).
    pub pin_moment: MoVec,
    /// Generalized forces `[F1x, M2z]` (spring + damper + stop, or the
    /// reaction of a locked coordinate), N and N m.
    pub generalized: [f64; 2],
}

/// Channel names of a cart.
pub const CART_CHANNELS: &[&str] = &[
    "cart_x",
    "cart_phi",
    "cart_x_dot",
    "cart_phi_dot",
    "cart_pin_Fx",
    "cart_pin_Fy",
    "cart_pin_Fz",
    "cart_pin_Mx",
    "cart_pin_My",
];

/// The two-body cart (CRT3D).
#[derive(Clone, Debug)]
pub struct Cart {
    station: StationFrame,
    m1: f64,
    m2: f64,
    i1: Matrix3<f64>,
    i2: Matrix3<f64>,
    cg_lower: Vector3<f64>,
    pivot: Vector3<f64>,
    p: Vector3<f64>,
    gravity: f64,
    spring: SpringDamper,
    torsion: SpringDamper,
    limits: [[f64; 2]; 2],
    stop: StopParams,
    stop_inertia: [f64; 2],
    locked: [bool; 2],
    initial: [f64; 2],
    initial_rate: [f64; 2],
    external: Option<(Vector3<f64>, Vector3<f64>)>,
    link_point: Vector3<f64>,
    engaged: [Option<StopSide>; 2],
}

fn sd_check(s: &SpringDamper, field: &str, units: (&str, &str)) -> Result<()> {
    if !(s.k.is_finite() && s.k >= 0.0) {
        return Err(Error::model(
            format!("{field}.k"),
            format!(
                "{} {}; expected a non-negative finite stiffness",
                s.k, units.0
            ),
        ));
    }
    if !(s.c.is_finite() && s.c >= 0.0) {
        return Err(Error::model(
            format!("{field}.c"),
            format!(
                "{} {}; expected a non-negative finite damping",
                s.c, units.1
            ),
        ));
    }
    Ok(())
}

/// Kinematic pieces shared by the solution and the attachment point.
struct CartKin {
    rz: Matrix3<f64>,
    r_b: Vector3<f64>,
    r_r: Vector3<f64>,
    rho: Vector3<f64>,
}

impl Cart {
    /// A validated cart; `field` prefixes names in error messages (e.g. `load`).
    pub fn new(cfg: &CartConfig, field: &str) -> Result<Self> {
        let f = |s: &str| format!("{field}.{s}");
        for (m, name) in [
            (cfg.mass_lower, "mass_lower"),
            (cfg.mass_upper, "mass_upper"),
        ] {
            if !(m.is_finite() && m > 0.0) {
                return Err(Error::model(
                    f(name),
                    format!("{m} kg; expected a positive finite mass"),
                ));
            }
        }
        if !(cfg.gravity.is_finite() && cfg.gravity > 0.0) {
            return Err(Error::model(
                f("gravity"),
                format!("{} m/s^2; expected a positive finite value", cfg.gravity),
            ));
        }
        validate_inertia(&cfg.inertia_lower, &f("inertia_lower"))?;
        validate_inertia(&cfg.inertia_upper, &f("inertia_upper"))?;
        for (v, name) in [
            (cfg.cg_lower.is_finite(), "cg_lower"),
            (cfg.pivot.is_finite(), "pivot"),
            (cfg.cg_upper.is_finite(), "cg_upper"),
            (cfg.link_point.is_finite(), "link_point"),
            (
                cfg.station.position.is_finite() && cfg.station.beta.is_finite(),
                "position",
            ),
        ] {
            if !v {
                return Err(Error::model(f(name), "expected finite components (m)"));
            }
        }
        sd_check(&cfg.spring, &f("spring"), ("N/m", "N s/m"))?;
        sd_check(&cfg.torsion, &f("torsion"), ("N m/rad", "N m s/rad"))?;
        validate_range(cfg.travel_limits, &f("travel_limits"), "m")?;
        validate_range(cfg.turn_limits, &f("turn_limits"), "rad")?;
        cfg.stop.validate(&f("stop"))?;
        let limits = [cfg.travel_limits, cfg.turn_limits];
        for k in 0..2 {
            let name = ["travel", "turn"][k];
            if !(cfg.initial[k].is_finite() && cfg.initial_rate[k].is_finite()) {
                return Err(Error::model(
                    f("initial"),
                    format!("non-finite initial {name}"),
                ));
            }
            if cfg.initial[k] < limits[k][0] || cfg.initial[k] > limits[k][1] {
                return Err(Error::model(
                    f("initial"),
                    format!(
                        "initial {name} {} is outside its limits [{}, {}]",
                        cfg.initial[k], limits[k][0], limits[k][1]
                    ),
                ));
            }
            if cfg.locked[k] && cfg.initial_rate[k] != 0.0 {
                return Err(Error::model(
                    f("initial_rate"),
                    format!("{} for the locked {name}; expected 0", cfg.initial_rate[k]),
                ));
            }
        }
        let external = match &cfg.external_force {
            Some(e) if !(e.force.is_finite() && e.point.is_finite()) => {
                return Err(Error::model(
                    f("external_force"),
                    "expected a finite force and point",
                ));
            }
            Some(e) => Some((e.force.into_raw(), e.point.into_raw())),
            None => None,
        };
        let p = cfg.cg_upper.into_raw();
        let i_turn = cfg.inertia_upper[(2, 2)] + cfg.mass_upper * (p.x * p.x + p.y * p.y);
        if i_turn.is_nan() || i_turn <= 0.0 {
            return Err(Error::model(
                f("inertia_upper"),
                "the upper body has no inertia about the pivot axis (give it Izz > 0 or a CG \
                 offset from the pivot)",
            ));
        }
        Ok(Self {
            station: cfg.station,
            m1: cfg.mass_lower,
            m2: cfg.mass_upper,
            i1: cfg.inertia_lower,
            i2: cfg.inertia_upper,
            cg_lower: cfg.cg_lower.into_raw(),
            pivot: cfg.pivot.into_raw(),
            p,
            gravity: cfg.gravity,
            spring: cfg.spring,
            torsion: cfg.torsion,
            limits,
            stop: cfg.stop,
            stop_inertia: [cfg.mass_lower + cfg.mass_upper, i_turn],
            locked: cfg.locked,
            initial: cfg.initial,
            initial_rate: cfg.initial_rate,
            external,
            link_point: cfg.link_point.into_raw(),
            engaged: [None; 2],
        })
    }

    #[inline]
    fn kin(&self, s: f64, phi: f64) -> CartKin {
        let rz = rot_z(phi);
        let r_b = self.cg_lower + Vector3::new(s, 0.0, 0.0);
        let r_r = r_b + self.pivot;
        let rho = rz * self.p;
        CartKin { rz, r_b, r_r, rho }
    }

    /// Solve the equations of motion at `q = [s, phi]`, `qd = [s', phi']` for
    /// the station kinematics `st` and the link force `link` (IN, N) at the
    /// link point.
    pub fn solve(
        &self,
        q: [f64; 2],
        qd: [f64; 2],
        st: &StationState,
        link: &InVec,
    ) -> CartSolution {
        let k = self.kin(q[0], q[1]);
        let ex = Vector3::x();
        let ez = Vector3::z();
        let q_mo = st.q.matrix();
        let a_a = q_mo
            .tr_mul(&(st.origin.acceleration.into_raw() + Vector3::new(0.0, 0.0, self.gravity)));
        let w = st.omega.into_raw();
        let a = st.alpha.into_raw();
        let v_rel = ex * qd[0];
        let coriolis = 2.0 * w.cross(&v_rel);
        let a_b0 = a_a + a.cross(&k.r_b) + w.cross(&w.cross(&k.r_b)) + coriolis;
        let a_r0 = a_a + a.cross(&k.r_r) + w.cross(&w.cross(&k.r_r)) + coriolis;
        let zr = ez.cross(&k.rho);
        let a_t0 = a_r0
            + a.cross(&k.rho)
            + w.cross(&w.cross(&k.rho))
            + 2.0 * qd[1] * w.cross(&zr)
            + qd[1] * qd[1] * ez.cross(&zr);
        let w2 = w + ez * qd[1];
        let alpha20 = a + w.cross(&ez) * qd[1];
        let i2 = k.rz * self.i2 * k.rz.transpose();

        // External forces (MO) and their moments about R.
        let mut f_ext = Vector3::zeros();
        let mut m_ext_r = Vector3::zeros();
        let mut add = |f_in: &Vector3<f64>, point_to: &Vector3<f64>| {
            let f = q_mo.tr_mul(f_in);
            let r_e = k.rho + k.rz * point_to; // from R
            f_ext += f;
            m_ext_r += r_e.cross(&f);
        };
        add(link.raw(), &self.link_point);
        if let Some((fe, pe)) = &self.external {
            add(fe, pe);
        }

        // Known generalized forces (springs, dampers, stops).
        let mut gforce = [0.0; 2];
        let sd = [self.spring, self.torsion];
        for j in 0..2 {
            if !self.locked[j] {
                let [lo, hi] = self.limits[j];
                gforce[j] = -sd[j].k * q[j] - sd[j].c * qd[j]
                    + self.stop.force(q[j], qd[j], lo, hi, self.stop_inertia[j]);
            }
        }

        // Two equations in (s'', phi'').
        let (m1, m2) = (self.m1, self.m2);
        let i2w2 = i2 * w2;
        let r_x = gforce[0] + f_ext.x - m1 * a_b0.x - m2 * a_t0.x;
        let euler0 = i2 * alpha20 + w2.cross(&i2w2) + k.rho.cross(&(a_t0 * m2));
        let r_z = gforce[1] + m_ext_r.z - euler0.z;
        let m11 = m1 + m2;
        let m12 = -m2 * k.rho.y;
        let m22 = i2[(2, 2)] + m2 * (k.rho.x * k.rho.x + k.rho.y * k.rho.y);
        let acc = match self.locked {
            [false, false] => {
                let det = m11 * m22 - m12 * m12;
                [(r_x * m22 - m12 * r_z) / det, (m11 * r_z - m12 * r_x) / det]
            }
            [true, false] => [0.0, r_z / m22],
            [false, true] => [r_x / m11, 0.0],
            [true, true] => [0.0, 0.0],
        };

        let a_b = a_b0 + ex * acc[0];
        let a_t = a_t0 + ex * acc[0] + zr * acc[1];
        let alpha2 = alpha20 + ez * acc[1];
        let pin_force = a_t * m2 - f_ext;
        let pin_moment = i2 * alpha2 + w2.cross(&i2w2) + k.rho.cross(&(a_t * m2)) - m_ext_r;
        let deck_force = a_b * m1 + pin_force;
        let deck_moment = self.i1 * a
            + w.cross(&(self.i1 * w))
            + k.r_b.cross(&(a_b * m1))
            + k.r_r.cross(&pin_force)
            + pin_moment;
        let generalized = [
            if self.locked[0] {
                deck_force.x
            } else {
                gforce[0]
            },
            if self.locked[1] {
                pin_moment.z
            } else {
                gforce[1]
            },
        ];
        CartSolution {
            acc,
            deck_force: MoVec::from_raw(deck_force),
            deck_moment: MoVec::from_raw(deck_moment),
            pin_force: MoVec::from_raw(pin_force),
            pin_moment: MoVec::from_raw(pin_moment),
            generalized,
        }
    }
}

impl Model for Cart {
    fn name(&self) -> &'static str {
        "cart"
    }

    fn station(&self) -> &StationFrame {
        &self.station
    }

    fn dim(&self) -> usize {
        4
    }

    fn initial_state(&self, y: &mut [f64]) {
        y[0] = self.initial[0];
        y[1] = self.initial[1];
        y[2] = if self.locked[0] {
            0.0
        } else {
            self.initial_rate[0]
        };
        y[3] = if self.locked[1] {
            0.0
        } else {
            self.initial_rate[1]
        };
    }

    #[inline]
    fn derivative(&self, y: &[f64], st: &StationState, link: &InVec, dy: &mut [f64]) {
        let sol = self.solve([y[0], y[1]], [y[2], y[3]], st, link);
        dy[0] = if self.locked[0] { 0.0 } else { y[2] };
        dy[1] = if self.locked[1] { 0.0 } else { y[3] };
        dy[2] = sol.acc[0];
        dy[3] = sol.acc[1];
    }

    fn attachment(&self, y: &[f64], st: &StationState) -> Attachment {
        let k = self.kin(y[0], y[1]);
        let from_r = k.rho + k.rz * self.link_point;
        let r = k.r_r + from_r;
        let v_rel = Vector3::new(y[2], 0.0, 0.0) + Vector3::z().cross(&from_r) * y[3];
        let v = st.omega.into_raw().cross(&r) + v_rel;
        Attachment {
            position: st.origin.position + st.q * MoVec::from_raw(r),
            velocity: st.origin.velocity + st.q * MoVec::from_raw(v),
        }
    }

    fn output(&self, y: &[f64], st: &StationState, link: &InVec) -> ModelOutput {
        let sol = self.solve([y[0], y[1]], [y[2], y[3]], st, link);
        let values = [
            y[0],
            y[1],
            y[2],
            y[3],
            sol.pin_force.x(),
            sol.pin_force.y(),
            sol.pin_force.z(),
            sol.pin_moment.x(),
            sol.pin_moment.y(),
        ];
        ModelOutput {
            reaction: Reaction {
                force: sol.deck_force,
                moment: sol.deck_moment,
            },
            channels: Channels::new(CART_CHANNELS, &values),
        }
    }

    fn channel_names(&self) -> &'static [&'static str] {
        CART_CHANNELS
    }

    fn check(&mut self, t: f64, y: &[f64], _st: &StationState, _link: &InVec) -> Vec<Event> {
        let mut events = Vec::new();
        for k in 0..2 {
            if self.locked[k] {
                continue;
            }
            let [lo, hi] = self.limits[k];
            let now = stop_side(y[k], lo, hi);
            if now != self.engaged[k] {
                for (side, entering) in [(self.engaged[k], false), (now, true)] {
                    if let Some(side) = side {
                        events.push(Event {
                            t,
                            source: "load",
                            kind: EventKind::Stop {
                                coordinate: CART_CHANNELS[k],
                                side,
                                entering,
                            },
                        });
                    }
                }
                self.engaged[k] = now;
            }
        }
        events
    }

    fn stiff_frequency(&self) -> Option<f64> {
        let finite = (0..2).any(|k| {
            !self.locked[k] && (self.limits[k][0].is_finite() || self.limits[k][1].is_finite())
        });
        finite.then_some(self.stop.frequency)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use shipmotion::kinematics::ShipState;

    #[test]
    fn at_rest_the_cart_carries_its_weight() {
        let c = Cart::new(
            &CartConfig {
                pivot: MoVec::new(0.2, 0.1, 0.3),
                cg_upper: ToVec::new(0.3, -0.2, 0.1),
                ..Default::default()
            },
            "load",
        )
        .unwrap();
        let st = ShipState::at_rest(0.0).station(c.station());
        let sol = c.solve([0.0, 0.0], [0.0, 0.0], &st, &InVec::zeros());
        assert_relative_eq!(sol.acc[0], 0.0, epsilon = 1e-12);
        assert_relative_eq!(sol.acc[1], 0.0, epsilon = 1e-12);
        assert_relative_eq!(sol.deck_force.z(), 100.0 * STANDARD_GRAVITY, epsilon = 1e-9);
        assert_relative_eq!(sol.pin_force.z(), 22.0 * STANDARD_GRAVITY, epsilon = 1e-9);
        // Moment about A of the two weights: r x (m g z).
        let g = STANDARD_GRAVITY;
        let r_b = Vector3::new(0.0, 0.0, 0.9);
        let r_t = r_b + Vector3::new(0.2, 0.1, 0.3) + Vector3::new(0.3, -0.2, 0.1);
        let expect = r_b.cross(&Vector3::new(0.0, 0.0, 78.0 * g))
            + r_t.cross(&Vector3::new(0.0, 0.0, 22.0 * g));
        assert_relative_eq!(sol.deck_moment.into_raw(), expect, epsilon = 1e-9);
    }

    #[test]
    fn bad_inputs_name_fields() {
        let bad = |cfg: CartConfig, needle: &str| {
            let e = Cart::new(&cfg, "load").unwrap_err().to_string();
            assert!(e.contains(needle), "{e} lacks {needle}");
        };
        bad(
            CartConfig {
                mass_lower: 0.0,
                ..Default::default()
            },
            "load.mass_lower",
        );
        bad(
            CartConfig {
                mass_upper: -1.0,
                ..Default::default()
            },
            "load.mass_upper",
        );
        bad(
            CartConfig {
                travel_limits: [1.0, -1.0],
                ..Default::default()
            },
            "load.travel_limits",
        );
        bad(
            CartConfig {
                spring: SpringDamper { k: -5.0, c: 0.0 },
                ..Default::default()
            },
            "load.spring.k",
        );
        bad(
            CartConfig {
                initial: [2.0, 0.0],
                travel_limits: [-1.0, 1.0],
                ..Default::default()
            },
            "load.initial",
        );
    }
}
