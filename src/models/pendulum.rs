//! PSM3D: the spatial inverted pendulum (two joint DOFs, integrated in time),
//! derived as docs/models.md ("Pendulum") does, not from the seed's printed equations.
//!
//! # Model
//!
//! A rigid segment of mass `m`, inertia `I` about its CG (LO axes) and CG at
//! `c` (LO, from the joint centre A) is joined to the deck at A by a
//! universal joint: roll `qi` about the MO x axis, then pitch `qj` about the
//! segment's y axis, so `S = Rx(qi) Ry(qj)` maps LO to MO and `Q S` maps LO to
//! IN (`Q = R Rz(beta)`, MO to IN).
//!
//! Kinematics (LO components unless said otherwise; `w_m`, `a_m` are the
//! deck's angular velocity and acceleration in MO):
//!
//! ```text
//! w_r   = J q'            J = [[cos qj, 0], [0, 1], [sin qj, 0]]
//! J' q' = (-qi' qj' sin qj, 0, qi' qj' cos qj)
//! w     = S^T w_m + w_r
//! alpha = S^T a_m + (S^T w_m) x w_r + J q'' + J' q'
//! a_B   = S^T Q^T a_A + am x c + wm x (wm x c) + 2 wm x (w_r x c)
//!         + (J q'' + J' q') x c + w_r x (w_r x c)        (am = S^T a_m, wm = S^T w_m)
//! ```
//!
//! (`a_B` is the CG acceleration of docs/models.md with every term taken to LO;
//! `S^T (u x S c) = (S^T u) x c`.)
//!
//! Dynamics: Newton `m a_B = Q F + F_ext - m g Z` gives the deck force
//! explicitly, `F = m (a_B + g S^T Q^T Z) - F_ext` (LO); Euler about the CG,
//! `I alpha + w x (I w) = M - c x F + sum (e - c) x F_ext`. Substituting `F`
//! (its `q''` part is `m (J q'') x c`) leaves three equations in LO,
//!
//! ```text
//! I_A J q'' - (unknown part of M) = M_known - c x F_0 + sum (e - c) x F_ext
//!                                  - I alpha_0 - w x (I w)
//! ```
//!
//! with `I_A = I + m (|c|^2 1 - c c^T)` the inertia about A and `F_0`,
//! `alpha_0` the values at `q'' = 0`. The right-hand side is evaluated
//! about A, without the CG acceleration: by `I alpha_0 + m c x (alpha_0 x
//! c) = I_A alpha_0` and `w x (I w) + m c x (w x (w x c)) = w x (I_A w)` it
//! equals `M_known + sum e x F_ext - m c x a_A - I_A alpha_0 - w x (I_A w)`
//! (there `a_A` stands for A's apparent acceleration in LO, `S^T Q^T (a_A +
//! g Z)`). The moment the deck exerts at A is
//! `M = mu_1 a_1 + mu_2 a_2 + mu_3 a_3` on three axes:
//!
//! * `joint = ideal` (default): `a_1` = MO x, `a_2` = LO y (the joint axes,
//!   always perpendicular, so the Cardan joint never locks), `a_3 = n = a_1 x
//!   a_2 = (-sin qj, 0, cos qj)` in LO, along which the constraint moment does
//!   no work. The ankle torques `mu_1 = tau_i`, `mu_2 = tau_j` are the
//!   generalized forces of `qi`, `qj`.
//! * `joint = seed`: `a_1, a_2, a_3` = MO x, y, z: the commanded torques are
//!   the MO x and y components of the moment and the unknown third component
//!   is about MO z (the seed's eq. 35). This joint does work at second order
//!   in the angles; it is kept to compare with the original program.
//!
//! For a free DOF `k` the unknown is `q''_k` and `mu_k = tau_k` is known; for a
//! locked DOF (`locked[k]`) `q''_k = 0` and `mu_k` is the unknown reaction;
//! `mu_3` is always unknown. So every evaluation solves one 3 x 3 linear
//! system (the seed's six equations with Newton's three eliminated
//! explicitly), then `F = m a_B - F_ext` (the same as `F_0 + m (J q'') x
//! c`), and reports `(F, M)` in MO.
//! With both DOFs locked the model is the Graham block (GRM3D) exactly.
//!
//! # Ankle torque
//!
//! Per axis (seed eq. 36-43), with passive joint stiffness `k`, damping `c`
//! and controller gains `Ak`, `Ac`:
//!
//! ```text
//! tau_cmd = -(k q_rel + c q_rel' + Ak q_tot + Ac q_tot')
//! tau     = clamp(tau_cmd, torque_limits) + tau_stop
//! ```
//!
//! `q_rel` are the joint angles. `q_tot` measures the segment from the
//! gravity vertical in joint coordinates: with `z` the unit vertical Z of IN
//! in MO components, the joint angles that make LO z vertical are
//! `q_vert = (atan2(-z_y, z_z), asin(z_x))` (because
//! `Rx(a) Ry(b) e_z = (sin b, -sin a cos b, cos a cos b)`), and
//! `q_tot = q_rel - q_vert`. Its exact rate follows from `z' = -w_m x z`:
//! `q_vert_i' = (z_y z_z' - z_z z_y') / (z_y^2 + z_z^2)`,
//! `q_vert_j' = z_x' / sqrt(z_y^2 + z_z^2)`. On a level deck `q_tot = q_rel`.
//! The saturation applies to the whole ankle command (passive and active
//! parts are both transmitted through the foot); the range-limit stop torque
//! `tau_stop` ([`StopParams`]) is structural and not saturated.
//!
//! # Falls
//!
//! A fall is declared (once, until the condition clears) when a free joint is
//! against its range limit while the ankle command exceeds its torque limit,
//! or when the A-to-CG line leans more than `fall_inclination` from the
//! gravity vertical.

use crate::error::{Error, Result};
use crate::models::graham::validate_inertia;
use crate::models::lanes::{M3, Real, V3, sin_cos};
use crate::models::stepper::{
    Attachment, Channels, Event, EventKind, FallReason, Model, ModelOutput, StopParams, StopSide,
    stop_side, validate_range,
};
use criteria::indices::Reaction;
use nalgebra::{Matrix3, Vector3};
use shipmotion::frames::{InVec, LoVec, MoVec, ShVec};
use shipmotion::kinematics::{STANDARD_GRAVITY, StationFrame, StationState};

/// How the universal joint transmits the moment at A.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum JointModel {
    /// An ideal universal joint: ankle torques about the two joint axes, a
    /// workless constraint moment along their common normal.
    #[default]
    Ideal,
    /// The seed's form: commanded MO x and y moment components, unknown MO z
    /// component (does work at second order; for comparison with PSM3D).
    Seed,
}

/// Ankle-controller gains on the total angles (seed eq. 40, 43), per axis
/// `[qi, qj]`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AnkleController {
    /// Stiffness gains `Ak` on `q_tot`, N m/rad; default the seed sample's
    /// 2472.22.
    pub ak: [f64; 2],
    /// Damping gains `Ac` on `q_tot'`, N m s/rad; default the seed sample's
    /// 1972.22.
    pub ac: [f64; 2],
}

impl Default for AnkleController {
    fn default() -> Self {
        Self {
            ak: [2472.22; 2],
            ac: [1972.22; 2],
        }
    }
}

/// A constant force on the segment: `force` (IN components, N) at `point`
/// (LO components from A, m).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SegmentForce {
    /// The force, IN, N.
    pub force: InVec,
    /// Its point of application, LO from A, m.
    pub point: LoVec,
}

/// Parameters of a spatial pendulum (plain data; validated by
/// [`Pendulum::new`]). Defaults are the seed's sample `psm3d.inp`
/// (Annex C, Figure C.2).
#[derive(Clone, Debug, PartialEq)]
pub struct PendulumConfig {
    /// The station: joint centre A (SH, m, from G) and model heading `beta`
    /// (rad). Default `(-50, 2, 6.44)` m, `beta = 0`.
    pub station: StationFrame,
    /// Mass, kg (> 0). Default 78.
    pub mass: f64,
    /// Inertia about the CG, LO axes, kg m^2 (symmetric, positive
    /// semi-definite, a real body). Default `diag(47.2, 47.2, 1)`.
    pub inertia: Matrix3<f64>,
    /// CG from A, LO components, m. Default `(0, 0, 0.9)`.
    pub cg: LoVec,
    /// Gravitational acceleration, m/s^2 (> 0). Default standard gravity.
    pub gravity: f64,
    /// Joint model. Default [`JointModel::Ideal`].
    pub joint: JointModel,
    /// Passive joint stiffness per axis `[qi, qj]`, N m/rad (>= 0). Default 0.
    pub stiffness: [f64; 2],
    /// Passive joint damping per axis, N m s/rad (>= 0). Default 0.
    pub damping: [f64; 2],
    /// The ankle controller; `None` for an uncontrolled (passive) segment.
    /// Default the seed sample's gains.
    pub controller: Option<AnkleController>,
    /// Joint range per axis, `[[min, max]; 2]`, rad (infinite ends allowed).
    /// Default `+-pi/2`.
    pub limits: [[f64; 2]; 2],
    /// Ankle torque range per axis, `[[min, max]; 2]`, N m (must contain 0;
    /// infinite ends allowed). Default `+-1e6` (the seed's sample).
    pub torque_limits: [[f64; 2]; 2],
    /// Penalty parameters of the range-limit stops.
    pub stop: StopParams,
    /// Per-DOF lock flags `[qi, qj]` (the seed's "dof constraint flags"); a
    /// locked DOF keeps its initial angle. Default unlocked.
    pub locked: [bool; 2],
    /// Initial joint angles `[qi, qj]`, rad. Default 0.
    pub initial: [f64; 2],
    /// Initial joint rates, rad/s (0 for a locked DOF). Default 0.
    pub initial_rate: [f64; 2],
    /// A constant external force on the segment (besides the link). Default none.
    pub external_force: Option<SegmentForce>,
    /// Where a link attaches, LO from A, m. Default `(0, 0, 0.9)`.
    pub link_point: LoVec,
    /// Inclination of the A-to-CG line from the vertical beyond which the
    /// segment has fallen, rad (`None`: only the limit-and-saturation
    /// criterion). Default 45 degrees.
    pub fall_inclination: Option<f64>,
}

impl Default for PendulumConfig {
    fn default() -> Self {
        let half_pi = std::f64::consts::FRAC_PI_2;
        Self {
            station: StationFrame::new(ShVec::new(-50.0, 2.0, 6.44), 0.0),
            mass: 78.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(47.2, 47.2, 1.0)),
            cg: LoVec::new(0.0, 0.0, 0.9),
            gravity: STANDARD_GRAVITY,
            joint: JointModel::Ideal,
            stiffness: [0.0; 2],
            damping: [0.0; 2],
            controller: Some(AnkleController::default()),
            limits: [[-half_pi, half_pi]; 2],
            torque_limits: [[-1e6, 1e6]; 2],
            stop: StopParams::default(),
            locked: [false; 2],
            initial: [0.0; 2],
            initial_rate: [0.0; 2],
            external_force: None,
            link_point: LoVec::new(0.0, 0.0, 0.9),
            fall_inclination: Some(std::f64::consts::FRAC_PI_4),
        }
    }
}

/// The solution of the pendulum's equations at one state.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PendulumSolution {
    /// Joint accelerations `[qi'', qj'']`, rad/s^2 (0 for locked DOFs).
    pub qdd: [f64; 2],
    /// Force of the deck on the segment at A, MO, N.
    pub force: MoVec,
    /// Total moment of the deck on the segment at A, MO, N m.
    pub moment: MoVec,
    /// Moment components on the joint's torque axes `[mu_1, mu_2]` (see the
    /// module docs), N m: the applied torques for free DOFs, the reaction for
    /// locked ones.
    pub joint_torque: [f64; 2],
    /// Constraint moment on the third axis (`n` for the ideal joint, MO z for
    /// the seed's), N m.
    pub constraint_moment: f64,
    /// Ankle command before saturation, N m (0 for locked DOFs).
    pub ankle_command: [f64; 2],
    /// Ankle torque after saturation (without the stop torque), N m.
    pub ankle_torque: [f64; 2],
}

/// The station kinematics the equations of motion use, over any [`Real`]
/// (one case, or one per lane).
#[derive(Copy, Clone, Debug)]
pub(crate) struct Deck<T> {
    /// `Q` (MO to IN) by rows.
    pub q: M3<T>,
    /// The apparent acceleration of A in MO components, `Q^T (a_A + g Z)`,
    /// m/s^2 (gravity as an upward acceleration of the deck; shared by the
    /// evaluations at one instant).
    pub apparent: V3<T>,
    /// Angular velocity of MO, MO components, rad/s.
    pub omega: V3<T>,
    /// Angular acceleration of MO, MO components, rad/s^2.
    pub alpha: V3<T>,
}

impl<T: Real> Deck<T> {
    /// The kinematics from `Q` (by rows), the acceleration of A (IN) and
    /// the angular motion (MO), under gravity `gravity` (m/s^2).
    #[inline(always)]
    pub fn new(q: M3<T>, acceleration: V3<T>, omega: V3<T>, alpha: V3<T>, gravity: f64) -> Self {
        let up = V3::new(T::splat(0.0), T::splat(0.0), T::splat(gravity));
        Self {
            q,
            apparent: q.tr_mul_vec(acceleration + up),
            omega,
            alpha,
        }
    }
}

impl Deck<f64> {
    /// The kinematics of one station under gravity `gravity` (m/s^2).
    #[inline(always)]
    pub fn of(st: &StationState, gravity: f64) -> Self {
        let m = st.q.matrix();
        let a = &st.origin.acceleration;
        Self::new(
            M3::splat(m.transpose().into()),
            V3::new(a.x(), a.y(), a.z()),
            V3::new(st.omega.x(), st.omega.y(), st.omega.z()),
            V3::new(st.alpha.x(), st.alpha.y(), st.alpha.z()),
            gravity,
        )
    }
}

/// [`PendulumSolution`] over any [`Real`] (MO vectors as bare components).
#[derive(Copy, Clone, Debug)]
pub(crate) struct Solution<T> {
    pub qdd: [T; 2],
    pub force: V3<T>,
    pub moment: V3<T>,
    pub joint_torque: [T; 2],
    pub constraint_moment: T,
    pub ankle_command: [T; 2],
    pub ankle_torque: [T; 2],
}

/// The joint angles that would make the segment's LO z axis vertical, and
/// their exact rates (module docs), for the station kinematics `st`:
/// `(q_vert, q_vert')`, rad and rad/s.
#[inline]
pub fn vertical_angles(st: &StationState) -> ([f64; 2], [f64; 2]) {
    // Z of IN in MO components: Q^T e_z, the last row of Q.
    let qm = st.q.matrix();
    let z = Vector3::new(qm[(2, 0)], qm[(2, 1)], qm[(2, 2)]);
    let zd = -st.omega.into_raw().cross(&z);
    let rho2 = (z.y * z.y + z.z * z.z).max(f64::MIN_POSITIVE);
    let qv = [
        shipmotion::math::atan2(-z.y, z.z),
        shipmotion::math::asin(z.x.clamp(-1.0, 1.0)),
    ];
    let qvd = [(z.y * zd.z - z.z * zd.y) / rho2, zd.x / rho2.sqrt()];
    (qv, qvd)
}

/// `S = Rx(qi) Ry(qj)`, LO to MO, over any [`Real`]:
///
/// ```text
/// S = [[cos qj, 0, sin qj], [sin qi sin qj, cos qi, -sin qi cos qj],
///      [-cos qi sin qj, sin qi, cos qi cos qj]]
/// ```
///
/// Its products skip the structural zero `S[0][1]` (a `0 x v` term adds
/// nothing but a signed zero), which the equations evaluate a dozen times
/// per step.
#[derive(Copy, Clone, Debug)]
struct LoToMo<T> {
    cj: T,
    sj: T,
    si_sj: T,
    ci: T,
    m_si_cj: T,
    m_ci_sj: T,
    si: T,
    ci_cj: T,
}

impl<T: Real> LoToMo<T> {
    /// From `[(sin qi, cos qi), (sin qj, cos qj)]`.
    #[inline(always)]
    fn new(sc: [(T, T); 2]) -> Self {
        let [(si, ci), (sj, cj)] = sc;
        Self {
            cj,
            sj,
            si_sj: si * sj,
            ci,
            m_si_cj: -si * cj,
            m_ci_sj: -ci * sj,
            si,
            ci_cj: ci * cj,
        }
    }

    /// `S v`: LO components to MO.
    #[inline(always)]
    fn apply(&self, v: V3<T>) -> V3<T> {
        V3::new(
            self.cj * v.x + self.sj * v.z,
            self.si_sj * v.x + self.ci * v.y + self.m_si_cj * v.z,
            self.m_ci_sj * v.x + self.si * v.y + self.ci_cj * v.z,
        )
    }

    /// `S^T v`: MO components to LO.
    #[inline(always)]
    fn inverse_apply(&self, v: V3<T>) -> V3<T> {
        V3::new(
            self.cj * v.x + self.si_sj * v.y + self.m_ci_sj * v.z,
            self.ci * v.y + self.si * v.z,
            self.sj * v.x + self.m_si_cj * v.y + self.ci_cj * v.z,
        )
    }

    /// The rows 1 and 2 of `S` (the seed joint's moment axes, LO).
    #[inline(always)]
    fn rows_1_2(&self) -> [V3<T>; 2] {
        [
            V3::new(self.si_sj, self.ci, self.m_si_cj),
            V3::new(self.m_ci_sj, self.si, self.ci_cj),
        ]
    }
}

/// `S = Rx(qi) Ry(qj)` from the sines and cosines.
#[inline]
pub(crate) fn s_matrix(si: f64, ci: f64, sj: f64, cj: f64) -> Matrix3<f64> {
    Matrix3::new(cj, 0.0, sj, si * sj, ci, -si * cj, -ci * sj, si, ci * cj)
}

/// The spatial inverted pendulum (PSM3D), or, without controller and hanging,
/// the slung load (PND3D, see [`crate::models::slung`]).
#[derive(Clone, Debug)]
pub struct Pendulum {
    station: StationFrame,
    mass: f64,
    gravity: f64,
    inertia: Matrix3<f64>,
    inertia_a: Matrix3<f64>,
    /// First moment of mass about A, `m c` (LO), kg m.
    mass_moment: Vector3<f64>,
    c: Vector3<f64>,
    /// Whether the 3 x 3 system of every evaluation is regular beyond
    /// [`solve3`]'s singularity test for any finite state: the ideal joint
    /// with both DOFs free, whose columns `I_A j1, I_A j2, -n` (`n = j1 x
    /// j2`, unit) have `|det| = det(I_A) n^T I_A^-1 n >= lambda_min^2` while
    /// `|c0| |c1| |c2| <= lambda_max^2` (eigenvalues of `I_A`); so
    /// `(lambda_min / lambda_max)^2 >= 1e-11`, a hundred times the test's
    /// 1e-13 and far above the rounding of the determinant, means it never
    /// fires. Test `regular_systems_pass_the_singularity_test`.
    regular: bool,
    /// `c / |c|`, the unit A-to-CG direction (LO), or zero when the CG is
    /// at A: the fall check's inclination is measured along it.
    c_unit: Vector3<f64>,
    joint: JointModel,
    stiffness: [f64; 2],
    damping: [f64; 2],
    controller: Option<AnkleController>,
    limits: [[f64; 2]; 2],
    torque_limits: [[f64; 2]; 2],
    stop: StopParams,
    locked: [bool; 2],
    initial: [f64; 2],
    initial_rate: [f64; 2],
    external: Option<(Vector3<f64>, Vector3<f64>)>,
    link_point: Vector3<f64>,
    fall_inclination: Option<f64>,
    fall_cos: f64,
    names: &'static [&'static str],
    label: &'static str,
    source: &'static str,
    engaged: [Option<StopSide>; 2],
    fallen: bool,
}

/// Channel names of a pendulum person.
pub const PERSON_CHANNELS: &[&str] = &["qi", "qj", "qi_dot", "qj_dot", "tau_i", "tau_j"];

fn check_finite(v: f64, field: &str, what: &str) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::model(
            field,
            format!("{v}; expected a finite {what}"),
        ))
    }
}

fn check_non_negative(v: f64, field: &str, unit: &str) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::model(
            field,
            format!("{v} {unit}; expected a non-negative finite value"),
        ))
    }
}

impl Pendulum {
    /// A validated pendulum person; `field` prefixes names in error messages
    /// (e.g. `stability`).
    pub fn new(cfg: &PendulumConfig, field: &str) -> Result<Self> {
        Self::build(cfg, field, PERSON_CHANNELS, "pendulum", "person")
    }

    /// Shared constructor (the slung load uses its own channel names).
    pub(crate) fn build(
        cfg: &PendulumConfig,
        field: &str,
        names: &'static [&'static str],
        label: &'static str,
        source: &'static str,
    ) -> Result<Self> {
        let f = |s: &str| format!("{field}.{s}");
        if !(cfg.mass.is_finite() && cfg.mass > 0.0) {
            return Err(Error::model(
                f("mass"),
                format!("{} kg; expected a positive finite mass", cfg.mass),
            ));
        }
        if !(cfg.gravity.is_finite() && cfg.gravity > 0.0) {
            return Err(Error::model(
                f("gravity"),
                format!("{} m/s^2; expected a positive finite value", cfg.gravity),
            ));
        }
        if !cfg.cg.is_finite() {
            return Err(Error::model(
                f("cg"),
                "expected finite components (m, LO from A)",
            ));
        }
        if !cfg.station.position.is_finite() || !cfg.station.beta.is_finite() {
            return Err(Error::model(
                f("position"),
                "expected a finite station position and beta",
            ));
        }
        validate_inertia(&cfg.inertia, &f("inertia"))?;
        let c = cfg.cg.into_raw();
        let inertia_a =
            cfg.inertia + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * cfg.mass;
        let eig = inertia_a.symmetric_eigenvalues();
        let scale = inertia_a.abs().max().max(f64::MIN_POSITIVE);
        if eig.min() <= 1e-9 * scale {
            return Err(Error::model(
                f("inertia"),
                format!(
                    "the inertia about the joint A has principal moments {eig:?} kg m^2; expected \
                     all positive (give the segment a non-zero inertia about its own axis)"
                ),
            ));
        }
        for k in 0..2 {
            check_non_negative(cfg.stiffness[k], &f("joint_stiffness"), "N m/rad")?;
            check_non_negative(cfg.damping[k], &f("joint_damping"), "N m s/rad")?;
            validate_range(cfg.limits[k], &f("joint_limits"), "rad")?;
            validate_range(cfg.torque_limits[k], &f("torque_limits"), "N m")?;
            if cfg.torque_limits[k][0] > 0.0 || cfg.torque_limits[k][1] < 0.0 {
                return Err(Error::model(
                    f("torque_limits"),
                    format!(
                        "[{}, {}] N m; expected a range containing 0",
                        cfg.torque_limits[k][0], cfg.torque_limits[k][1]
                    ),
                ));
            }
            check_finite(cfg.initial[k], &f("initial"), "angle (rad)")?;
            check_finite(cfg.initial_rate[k], &f("initial_rate"), "rate (rad/s)")?;
            let [lo, hi] = cfg.limits[k];
            if cfg.initial[k] < lo || cfg.initial[k] > hi {
                return Err(Error::model(
                    f("initial"),
                    format!(
                        "angle {} rad of joint {} is outside its limits [{lo}, {hi}] rad",
                        cfg.initial[k],
                        ["qi", "qj"][k]
                    ),
                ));
            }
            if cfg.locked[k] && cfg.initial_rate[k] != 0.0 {
                return Err(Error::model(
                    f("initial_rate"),
                    format!(
                        "{} rad/s for the locked joint {}; a locked joint cannot move (expected 0)",
                        cfg.initial_rate[k],
                        ["qi", "qj"][k]
                    ),
                ));
            }
        }
        cfg.stop.validate(&f("stop"))?;
        if let Some(ctl) = &cfg.controller {
            // Upright (q = 0) linear stability per axis: the gravity potential
            // m g e_z . (S c) has Hessian -m g c_z I at q = 0 (module docs), so
            // each free axis needs k + Ak > m g c_z and positive damping.
            let destab = cfg.mass * cfg.gravity * c.z;
            for k in 0..2 {
                check_finite(ctl.ak[k], &f("controller_gains.ak"), "gain (N m/rad)")?;
                check_finite(ctl.ac[k], &f("controller_gains.ac"), "gain (N m s/rad)")?;
                if cfg.locked[k] {
                    continue;
                }
                let stiff = cfg.stiffness[k] + ctl.ak[k];
                if stiff <= destab {
                    return Err(Error::model(
                        f("controller_gains.ak"),
                        format!(
                            "axis {}: joint stiffness + Ak = {stiff} N m/rad does not exceed the \
                             gravitational destabilising stiffness m g c_z = {destab} N m/rad; \
                             the upright stance is unstable (raise ak, or use no controller for \
                             a passive segment)",
                            ["qi", "qj"][k]
                        ),
                    ));
                }
                let damp = cfg.damping[k] + ctl.ac[k];
                if damp <= 0.0 {
                    return Err(Error::model(
                        f("controller_gains.ac"),
                        format!(
                            "axis {}: joint damping + Ac = {damp} N m s/rad; expected positive \
                             damping for a stable stance",
                            ["qi", "qj"][k]
                        ),
                    ));
                }
            }
        }
        let external = match &cfg.external_force {
            Some(e) if !(e.force.is_finite() && e.point.is_finite()) => {
                return Err(Error::model(
                    f("external_force"),
                    "expected a finite force (N, IN) and point (m, LO)",
                ));
            }
            Some(e) => Some((e.force.into_raw(), e.point.into_raw())),
            None => None,
        };
        if !cfg.link_point.is_finite() {
            return Err(Error::model(
                f("link_point"),
                "expected finite components (m, LO from A)",
            ));
        }
        if let Some(a) = cfg.fall_inclination
            && !(a.is_finite() && a > 0.0 && a <= std::f64::consts::PI)
        {
            return Err(Error::model(
                f("fall_inclination"),
                format!("{a} rad; expected an angle in (0, pi]"),
            ));
        }
        Ok(Self {
            station: cfg.station,
            mass: cfg.mass,
            gravity: cfg.gravity,
            inertia: cfg.inertia,
            inertia_a,
            regular: cfg.joint == JointModel::Ideal
                && !cfg.locked[0]
                && !cfg.locked[1]
                && (eig.min() / eig.max()) * (eig.min() / eig.max()) >= 1e-11,
            mass_moment: c * cfg.mass,
            c,
            c_unit: if c.norm() > 0.0 {
                c / c.norm()
            } else {
                Vector3::zeros()
            },
            joint: cfg.joint,
            stiffness: cfg.stiffness,
            damping: cfg.damping,
            controller: cfg.controller,
            limits: cfg.limits,
            torque_limits: cfg.torque_limits,
            stop: cfg.stop,
            locked: cfg.locked,
            initial: cfg.initial,
            initial_rate: cfg.initial_rate,
            external,
            link_point: cfg.link_point.into_raw(),
            fall_inclination: cfg.fall_inclination,
            fall_cos: cfg.fall_inclination.map_or(-1.0, shipmotion::math::cos),
            names,
            label,
            source,
            engaged: [None; 2],
            fallen: false,
        })
    }

    /// Mass, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Gravitational acceleration, m/s^2.
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Inertia about A, LO axes, kg m^2.
    pub fn inertia_about_joint(&self) -> &Matrix3<f64> {
        &self.inertia_a
    }

    /// The per-DOF lock flags `[qi, qj]`.
    pub fn locked(&self) -> [bool; 2] {
        self.locked
    }

    /// True when the ankle controller acts (its torque needs the vertical
    /// angles of the station state).
    pub fn has_controller(&self) -> bool {
        self.controller.is_some()
    }

    /// The bits of every parameter the equations of motion read (not the
    /// station, the initial state or the fall criteria): two models with
    /// equal keys solve the same equations, so the batch stepper can put
    /// their cases in the lanes of one [`Pendulum::solve_generic`] call.
    pub(crate) fn dynamics_key(&self) -> Vec<u64> {
        let mut k: Vec<f64> = vec![self.mass, self.gravity];
        k.extend(self.inertia.iter());
        k.extend(self.inertia_a.iter());
        k.extend(self.c.iter());
        k.extend(self.stiffness);
        k.extend(self.damping);
        match &self.controller {
            Some(c) => k.extend([1.0, c.ak[0], c.ak[1], c.ac[0], c.ac[1]]),
            None => k.push(0.0),
        }
        k.extend(self.limits.iter().flatten());
        k.extend(self.torque_limits.iter().flatten());
        k.extend([self.stop.frequency, self.stop.damping_ratio]);
        k.extend(self.link_point.iter());
        match &self.external {
            Some((f, p)) => {
                k.push(1.0);
                k.extend(f.iter().chain(p.iter()));
            }
            None => k.push(0.0),
        }
        let mut bits: Vec<u64> = k.into_iter().map(f64::to_bits).collect();
        bits.push(u64::from(self.locked[0]) | u64::from(self.locked[1]) << 1);
        bits.push(match self.joint {
            JointModel::Ideal => 0,
            JointModel::Seed => 1,
        });
        bits
    }

    /// The ankle command before saturation, per axis, N m (over any
    /// [`Real`]).
    #[inline(always)]
    fn command<T: Real>(&self, q: &[T; 2], qd: &[T; 2], vert: Option<&([T; 2], [T; 2])>) -> [T; 2] {
        let mut cmd = [T::splat(0.0); 2];
        for k in 0..2 {
            if self.locked[k] {
                continue;
            }
            let mut t = T::splat(self.stiffness[k]) * q[k] + T::splat(self.damping[k]) * qd[k];
            if let (Some(ctl), Some((qv, qvd))) = (&self.controller, vert) {
                t = t
                    + (T::splat(ctl.ak[k]) * (q[k] - qv[k])
                        + T::splat(ctl.ac[k]) * (qd[k] - qvd[k]));
            }
            cmd[k] = -t;
        }
        cmd
    }

    /// Solve the equations of motion at joint angles `q`, rates `qd`, for the
    /// station kinematics `st` and the link force `link` (IN, N) at the link
    /// point.
    // Inlined so that the derivative, which needs only `qdd`, drops the
    // reaction arithmetic.
    #[inline(always)]
    pub fn solve(
        &self,
        q: [f64; 2],
        qd: [f64; 2],
        st: &StationState,
        link: &InVec,
    ) -> PendulumSolution {
        let vert = self.controller.as_ref().map(|_| vertical_angles(st));
        self.solve_pre(
            q,
            qd,
            [sin_cos(q[0]), sin_cos(q[1])],
            st,
            vert.as_ref(),
            Some(link),
        )
    }

    /// [`Pendulum::solve`] with its pieces that do not depend on the case
    /// computed by the caller (the batch stepper shares them): `sc` the sines
    /// and cosines of `q`, `vert` the [`vertical_angles`] of `st` (used only
    /// with a controller; `None` without one), and `link` `None` for no link
    /// force. With `link = None` the result has the same bits as with a zero
    /// link force: its LO components are signed zeros and `+0 + (+-0) = +0`,
    /// so the external-force sums start from the same `+0` either way.
    #[inline(always)]
    pub(crate) fn solve_pre(
        &self,
        q: [f64; 2],
        qd: [f64; 2],
        sc: [(f64, f64); 2],
        st: &StationState,
        vert: Option<&([f64; 2], [f64; 2])>,
        link: Option<&InVec>,
    ) -> PendulumSolution {
        let link = link.map(|l| V3::new(l.x(), l.y(), l.z()));
        let s = self.solve_generic(q, qd, sc, &Deck::of(st, self.gravity), vert, link.as_ref());
        PendulumSolution {
            qdd: s.qdd,
            force: MoVec::new(s.force.x, s.force.y, s.force.z),
            moment: MoVec::new(s.moment.x, s.moment.y, s.moment.z),
            joint_torque: s.joint_torque,
            constraint_moment: s.constraint_moment,
            ankle_command: s.ankle_command,
            ankle_torque: s.ankle_torque,
        }
    }

    /// The equations of motion (module docs) over any [`Real`]: one case
    /// (`f64`, [`Pendulum::solve_pre`]) or several cases of this same model at
    /// once ([`Lanes`](crate::models::lanes::Lanes), the batch stepper), with
    /// the same operations in the same order, so each lane has the bits of
    /// the single-case solution. Only the station kinematics, the state and
    /// the link force differ between lanes.
    #[inline(always)]
    pub(crate) fn solve_generic<T: Real>(
        &self,
        q: [T; 2],
        qd: [T; 2],
        sc: [(T, T); 2],
        deck: &Deck<T>,
        vert: Option<&([T; 2], [T; 2])>,
        link: Option<&V3<T>>,
    ) -> Solution<T> {
        let vert = if self.controller.is_some() {
            vert
        } else {
            None
        };
        let zero = T::splat(0.0);
        let cmd = self.command(&q, &qd, vert);
        let [_, (sj, cj)] = sc;
        let s = LoToMo::new(sc);
        let c = V3::splat(self.c.into());
        let m = T::splat(self.mass);
        let j1 = V3::new(cj, zero, sj);
        let j2 = V3::splat([0.0, 1.0, 0.0]);
        // Diagonal of the joint mass matrix J^T I_A J at this configuration:
        // the inertia each limit stop acts on.
        // I_A J (j1 = (cj, 0, sj), j2 = e_y).
        let ia = &self.inertia_a;
        let e = |r: usize, k: usize| T::splat(ia[(r, k)]);
        let ia_j1 = V3::new(
            e(0, 0) * cj + e(0, 2) * sj,
            e(1, 0) * cj + e(1, 2) * sj,
            e(2, 0) * cj + e(2, 2) * sj,
        );
        let ia_j2 = V3::new(e(0, 1), e(1, 1), e(2, 1));
        let joint_inertia = [j1.dot(ia_j1), e(1, 1)];
        let mut ankle = [zero; 2];
        let mut tau = [zero; 2];
        for k in 0..2 {
            if self.locked[k] {
                continue;
            }
            let [lo, hi] = self.torque_limits[k];
            // Within the torque range (nearly always) the clamp returns its
            // argument: the lane-wise clamp only when some lane is outside.
            ankle[k] = if cmd[k].any(|x| x < lo || x > hi) {
                cmd[k].map(|x| x.clamp(lo, hi))
            } else {
                cmd[k]
            };
            let [qlo, qhi] = self.limits[k];
            let stop = self.stop;
            // `StopParams::force` is +0 unless `q > hi` or `q < lo`: the
            // lane-wise stop force only when some lane is against a stop.
            let stop_force = if q[k].any(|q| q > qhi || q < qlo) {
                q[k].zip3_map(qd[k], joint_inertia[k], |q, qd, i| {
                    stop.force(q, qd, qlo, qhi, i)
                })
            } else {
                zero
            };
            tau[k] = ankle[k] + stop_force;
        }

        // Deck kinematics in LO.
        let a_a = s.inverse_apply(deck.apparent);
        let wm = s.inverse_apply(deck.omega);
        let am = s.inverse_apply(deck.alpha);

        // J q' and J' q' (module docs), without their structural zeros.
        let w_r = V3::new(cj * qd[0], qd[1], sj * qd[0]);
        let jdq = (-qd[0] * qd[1] * sj, qd[0] * qd[1] * cj);
        let w = wm + w_r;
        let alpha0 = am + wm.cross(w_r);
        let alpha0 = V3::new(alpha0.x + jdq.0, alpha0.y, alpha0.z + jdq.1);

        // External forces in LO and their moments about A.
        let mut f_ext = V3::zeros();
        let mut m_ext = V3::zeros();
        if let Some(link) = link {
            let link_lo = s.inverse_apply(deck.q.tr_mul_vec(*link));
            f_ext = f_ext + link_lo;
            m_ext = m_ext + V3::splat(self.link_point.into()).cross(link_lo);
        }
        if let Some((fe, pe)) = &self.external {
            let fl = s.inverse_apply(deck.q.tr_mul_vec(V3::splat((*fe).into())));
            f_ext = f_ext + fl;
            m_ext = m_ext + V3::splat((*pe).into()).cross(fl);
        }

        // The three moment axes (LO).
        let axes = match self.joint {
            JointModel::Ideal => [j1, j2, V3::new(-sj, zero, cj)],
            JointModel::Seed => {
                let [a1, a2] = s.rows_1_2();
                [j1, a1, a2]
            }
        };
        // The known moment: the free DOFs' torques on their axes (for the
        // ideal joint `tau_i j1 + tau_j e_y`, written without its zeros).
        let m_known = match (self.joint, self.locked) {
            (JointModel::Ideal, [false, false]) => V3::new(cj * tau[0], tau[1], sj * tau[0]),
            _ => {
                let mut m_known = V3::zeros();
                for k in 0..2 {
                    if !self.locked[k] {
                        m_known = m_known + axes[k].scale(tau[k]);
                    }
                }
                m_known
            }
        };
        // Euler about A (module docs): the known moments less those of the
        // apparent acceleration of A and of the motion at `q'' = 0`.
        let inertia_a = M3::splat(self.inertia_a.transpose().into());
        let mc = V3::splat(self.mass_moment.into());
        let iaw = inertia_a.mul_vec(w);
        let rhs = m_known + m_ext - mc.cross(a_a) - inertia_a.mul_vec(alpha0) - w.cross(iaw);
        let cols = [
            if self.locked[0] { -axes[0] } else { ia_j1 },
            if self.locked[1] { -axes[1] } else { ia_j2 },
            -axes[2],
        ];
        let x = solve3(&cols, &rhs, !self.regular);
        let mut qdd = [zero; 2];
        let mut mu = [tau[0], tau[1], x[2]];
        for k in 0..2 {
            if self.locked[k] {
                mu[k] = x[k];
            } else {
                qdd[k] = x[k];
            }
        }
        // Newton: the deck force from the CG acceleration (module docs).
        let alpha = alpha0 + V3::new(cj * qdd[0], qdd[1], sj * qdd[0]);
        let a_b = a_a + alpha.cross(c) + w.cross(w.cross(c));
        let f_lo = a_b.scale(m) - f_ext;
        let m_lo = axes[0].scale(mu[0]) + axes[1].scale(mu[1]) + axes[2].scale(mu[2]);
        Solution {
            qdd,
            force: s.apply(f_lo),
            moment: s.apply(m_lo),
            joint_torque: [mu[0], mu[1]],
            constraint_moment: mu[2],
            ankle_command: cmd,
            ankle_torque: ankle,
        }
    }

    /// Inclination of the A-to-CG line from the gravity vertical, rad (0 when
    /// the CG is at A). For a hanging body (CG below A) it is measured from
    /// the downward vertical.
    pub fn inclination(&self, q: [f64; 2], st: &StationState) -> f64 {
        shipmotion::math::acos(self.inclination_cos(q, st).clamp(-1.0, 1.0))
    }

    /// Cosine of [`Pendulum::inclination`].
    #[inline]
    fn inclination_cos(&self, q: [f64; 2], st: &StationState) -> f64 {
        let up = st.up();
        self.inclination_cos_generic(
            [sin_cos(q[0]), sin_cos(q[1])],
            &V3::new(up.x(), up.y(), up.z()),
        )
    }

    /// Whether the fall check tests the inclination (a `fall_inclination`
    /// is set), so that callers computing its cosine ahead know to.
    pub(crate) fn checks_inclination(&self) -> bool {
        self.fall_inclination.is_some()
    }

    /// [`Pendulum::inclination_cos`] from the sines and cosines of `q` and
    /// the upward unit vertical `up` (MO components), over any [`Real`]
    /// (the batch computes it in lanes, with these operations).
    #[inline(always)]
    pub(crate) fn inclination_cos_generic<T: Real>(&self, sc: [(T, T); 2], up: &V3<T>) -> T {
        if self.c_unit == Vector3::zeros() {
            return T::splat(1.0);
        }
        let cos = LoToMo::new(sc)
            .apply(V3::splat(self.c_unit.into()))
            .dot(*up);
        if self.c.z >= 0.0 { cos } else { -cos }
    }

    fn fall_condition(
        &self,
        q: [f64; 2],
        qd: [f64; 2],
        st: &StationState,
        pre: Option<&CheckPre>,
    ) -> Option<FallReason> {
        // The limit-and-saturation criterion needs the controller command
        // only while a joint is against a stop.
        let against = |k: usize| {
            let [lo, hi] = self.limits[k];
            if self.locked[k] {
                None
            } else {
                stop_side(q[k], lo, hi)
            }
        };
        if self.controller.is_some() && (against(0).is_some() || against(1).is_some()) {
            let vert = match pre {
                Some(p) => p.vert,
                None => vertical_angles(st),
            };
            let cmd = self.command(&q, &qd, Some(&vert));
            for k in 0..2 {
                let [tlo, thi] = self.torque_limits[k];
                if let Some(side) = against(k)
                    && (cmd[k] > thi || cmd[k] < tlo)
                {
                    return Some(FallReason::LimitSaturated { dof: k, side });
                }
            }
        }
        let cos = |q: [f64; 2]| match pre {
            Some(p) => p.cos,
            None => self.inclination_cos(q, st),
        };
        if self.fall_inclination.is_some() && cos(q) < self.fall_cos {
            let angle = self.inclination(q, st);
            return Some(FallReason::Inclination { angle });
        }
        None
    }

    /// True while the fall latch is set.
    pub fn has_fallen(&self) -> bool {
        self.fallen
    }
}

/// Solve `[c0 c1 c2] x = r` by Cramer's rule; NaN when singular (quarantined
/// by the integrators): `|det| <= 1e-13 |c0| |c1| |c2|`. Without `checked`
/// the caller knows that the test cannot fire for finite columns
/// (`Pendulum::regular`), and the solution is returned as computed: the
/// same bits, since a NaN column makes the solution NaN either way.
#[inline(always)]
fn solve3<T: Real>(cols: &[V3<T>; 3], r: &V3<T>, checked: bool) -> [T; 3] {
    let c12 = cols[1].cross(cols[2]);
    let det = cols[0].dot(c12);
    if !checked {
        let inv = T::splat(1.0) / det;
        return [
            r.dot(c12) * inv,
            cols[0].dot(r.cross(cols[2])) * inv,
            cols[0].dot(cols[1].cross(*r)) * inv,
        ];
    }
    // The singularity test without its three square roots when the answer
    // is clear: `det^2 >= 1e-24 |c0|^2 |c1|^2 |c2|^2` puts `|det|` ten
    // times above the threshold, far beyond the rounding of either form, so
    // the test below would pass; otherwise (near the threshold, NaN,
    // overflow, underflow) it is evaluated as it always was. Lane by lane:
    // a singular lane gets NaN, the others their solution.
    let (n0, n1, n2) = (
        cols[0].norm_squared(),
        cols[1].norm_squared(),
        cols[2].norm_squared(),
    );
    let p2 = n0 * n1 * n2;
    let d2 = det * det;
    let bound = T::splat(1e-24) * p2;
    // `d2` and `p2` are >= 0, +inf or NaN, so `v < inf` is `v.is_finite()`;
    // every comparison false for NaN. Each lane tested, no short circuit
    // (packed compares in the lanes' form).
    let clear = |d2: f64, p2: f64, bound: f64| {
        (d2 < f64::INFINITY) & (p2 < f64::INFINITY) & (p2 > f64::MIN_POSITIVE) & (d2 >= bound)
    };
    let inv = T::splat(1.0) / det;
    let x = [
        r.dot(c12) * inv,
        cols[0].dot(r.cross(cols[2])) * inv,
        cols[0].dot(cols[1].cross(*r)) * inv,
    ];
    if d2.all3(p2, bound, clear) {
        return x;
    }
    let singular = d2.zip3_map(
        p2,
        bound,
        |d2, p2, bound| {
            if clear(d2, p2, bound) { 0.0 } else { 1.0 }
        },
    );
    let scale = n0.map(f64::sqrt) * n1.map(f64::sqrt) * n2.map(f64::sqrt);
    let bad = det.zip3_map(scale, singular, |det, scale, s| {
        if s != 0.0 && (det.is_nan() || det.abs() <= 1e-13 * scale) {
            1.0
        } else {
            0.0
        }
    });
    x.map(|v| v.zip_map(bad, |v, b| if b != 0.0 { f64::NAN } else { v }))
}

impl Model for Pendulum {
    fn name(&self) -> &'static str {
        self.label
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
        dy[2] = sol.qdd[0];
        dy[3] = sol.qdd[1];
    }

    fn attachment(&self, y: &[f64], st: &StationState) -> Attachment {
        let (si, ci) = sin_cos(y[0]);
        let (sj, cj) = sin_cos(y[1]);
        let s = s_matrix(si, ci, sj, cj);
        let e = &self.link_point;
        let w_r = Vector3::new(cj * y[2], y[3], sj * y[2]);
        let r = s * e;
        let v_mo = st.omega.into_raw().cross(&r) + s * w_r.cross(e);
        Attachment {
            position: st.origin.position + st.q * MoVec::from_raw(r),
            velocity: st.origin.velocity + st.q * MoVec::from_raw(v_mo),
        }
    }

    fn output(&self, y: &[f64], st: &StationState, link: &InVec) -> ModelOutput {
        let sol = self.solve([y[0], y[1]], [y[2], y[3]], st, link);
        let values: [f64; 6] = [
            y[0],
            y[1],
            y[2],
            y[3],
            sol.joint_torque[0],
            sol.joint_torque[1],
        ];
        ModelOutput {
            reaction: Reaction {
                force: sol.force,
                moment: sol.moment,
            },
            channels: Channels::new(self.names, &values),
        }
    }

    fn channel_names(&self) -> &'static [&'static str] {
        self.names
    }

    fn check(&mut self, t: f64, y: &[f64], st: &StationState, _link: &InVec) -> Vec<Event> {
        let mut events = Vec::new();
        self.check_pre(t, y, st, None, &mut events);
        events
    }

    fn stiff_frequency(&self) -> Option<f64> {
        let finite = (0..2).any(|k| {
            !self.locked[k] && (self.limits[k][0].is_finite() || self.limits[k][1].is_finite())
        });
        finite.then_some(self.stop.frequency)
    }
}

/// What [`Pendulum::check_pre`] may take from the caller instead of
/// recomputing: the vertical angles of the station state and the cosine of
/// the inclination.
#[derive(Copy, Clone, Debug)]
pub(crate) struct CheckPre {
    /// [`vertical_angles`] of the station state (any value without a controller).
    pub vert: ([f64; 2], [f64; 2]),
    /// [`Pendulum::inclination_cos_generic`] at the state (any value when
    /// the model does not [check the inclination](Pendulum::checks_inclination)).
    pub cos: f64,
}

impl Pendulum {
    /// [`Model::check`] appending its events to `events` (no allocation once
    /// the buffer has room), with optionally precomputed pieces.
    pub(crate) fn check_pre(
        &mut self,
        t: f64,
        y: &[f64],
        st: &StationState,
        pre: Option<&CheckPre>,
        events: &mut Vec<Event>,
    ) {
        let source = self.source;
        for k in 0..2 {
            if self.locked[k] {
                continue;
            }
            let [lo, hi] = self.limits[k];
            let now = stop_side(y[k], lo, hi);
            if now != self.engaged[k] {
                let coordinate = self.names[k];
                if let Some(side) = self.engaged[k] {
                    events.push(Event {
                        t,
                        source,
                        kind: EventKind::Stop {
                            coordinate,
                            side,
                            entering: false,
                        },
                    });
                }
                if let Some(side) = now {
                    events.push(Event {
                        t,
                        source,
                        kind: EventKind::Stop {
                            coordinate,
                            side,
                            entering: true,
                        },
                    });
                }
                self.engaged[k] = now;
            }
        }
        match (
            self.fall_condition([y[0], y[1]], [y[2], y[3]], st, pre),
            self.fallen,
        ) {
            (Some(reason), false) => {
                self.fallen = true;
                events.push(Event {
                    t,
                    source,
                    kind: EventKind::Fell(reason),
                });
            }
            (None, true) => {
                self.fallen = false;
                events.push(Event {
                    t,
                    source,
                    kind: EventKind::Recovered,
                });
            }
            _ => {}
        }
    }
}

#[cfg(test)]
// Closed-form test motions and references on the platform's functions.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use shipmotion::frames::{rot_x, rot_y};
    use shipmotion::kinematics::{AngleSequence, Euler, ShipMotionSample, ShipState};

    fn station_state(t: f64) -> StationState {
        let f = |a: f64, w: f64, p: f64| {
            (
                a * (w * t + p).sin(),
                a * w * (w * t + p).cos(),
                -a * w * w * (w * t + p).sin(),
            )
        };
        let (x, dx, ddx) = f(0.7, 0.6, 0.1);
        let (y, dy, ddy) = f(1.1, 0.45, 0.5);
        let (z, dz, ddz) = f(0.9, 0.8, 1.2);
        let (r, dr, ddr) = f(0.25, 0.55, 0.3);
        let (p, dp, ddp) = f(0.12, 0.9, 2.0);
        let (w, dw, ddw) = f(0.2, 0.3, -0.4);
        let s = ShipMotionSample {
            t,
            position: InVec::new(x, y, z),
            velocity: InVec::new(dx, dy, dz),
            acceleration: InVec::new(ddx, ddy, ddz),
            angles: Euler::new(r, p, w),
            angle_rates: Euler::new(dr, dp, dw),
            angle_accelerations: Euler::new(ddr, ddp, ddw),
        };
        ShipState::from_sample(&s, AngleSequence::Xyz)
            .station(&StationFrame::new(ShVec::new(-20.0, 3.0, 5.0), 0.4))
    }

    #[test]
    fn s_matrix_is_rx_ry() {
        let (a, b) = (0.37f64, -1.1f64);
        let s = s_matrix(a.sin(), a.cos(), b.sin(), b.cos());
        assert_relative_eq!(s, rot_x(a) * rot_y(b), epsilon = 1e-15);
    }

    /// `q_vert` makes LO z vertical, and its rate is the time derivative.
    #[test]
    fn vertical_angles_and_rates() {
        let t = 2.3;
        let st = station_state(t);
        let (qv, qvd) = vertical_angles(&st);
        let s = rot_x(qv[0]) * rot_y(qv[1]);
        assert_relative_eq!(s * Vector3::z(), st.up().into_raw(), epsilon = 1e-14);
        let h = 1e-5;
        let (qp, _) = vertical_angles(&station_state(t + h));
        let (qm, _) = vertical_angles(&station_state(t - h));
        for k in 0..2 {
            assert_relative_eq!((qp[k] - qm[k]) / (2.0 * h), qvd[k], epsilon = 1e-8);
        }
    }

    /// The seed's joint commands the MO x and y moment components; its axes
    /// coincide with the ideal joint's at `qi = 0` (same results for any
    /// `qj`) and differ otherwise.
    #[test]
    fn seed_joint_commands_mo_components() {
        let st = station_state(3.1);
        let link = InVec::new(20.0, -10.0, 5.0);
        let mk = |joint| {
            Pendulum::new(
                &PendulumConfig {
                    joint,
                    stiffness: [100.0, 50.0],
                    ..Default::default()
                },
                "s",
            )
            .unwrap()
        };
        let (ideal, seed) = (mk(JointModel::Ideal), mk(JointModel::Seed));
        let s = seed.solve([0.2, -0.3], [0.4, 0.1], &st, &link);
        assert_relative_eq!(s.moment.x(), s.joint_torque[0], epsilon = 1e-12);
        assert_relative_eq!(s.moment.y(), s.joint_torque[1], epsilon = 1e-12);
        assert_relative_eq!(s.moment.z(), s.constraint_moment, epsilon = 1e-12);
        let a = ideal.solve([0.0, -0.3], [0.4, 0.1], &st, &link);
        let b = seed.solve([0.0, -0.3], [0.4, 0.1], &st, &link);
        assert_relative_eq!(a.qdd[0], b.qdd[0], epsilon = 1e-12);
        assert_relative_eq!(a.qdd[1], b.qdd[1], epsilon = 1e-12);
        assert_relative_eq!(a.moment.into_raw(), b.moment.into_raw(), epsilon = 1e-9);
        let a = ideal.solve([0.2, -0.3], [0.4, 0.1], &st, &link);
        assert!((a.qdd[1] - s.qdd[1]).abs() > 1e-3);
    }

    #[test]
    fn bad_inputs_name_fields() {
        let bad = |cfg: PendulumConfig, needle: &str| {
            let e = Pendulum::new(&cfg, "stability").unwrap_err().to_string();
            assert!(e.contains(needle), "{e} lacks {needle}");
        };
        bad(
            PendulumConfig {
                mass: 0.0,
                ..Default::default()
            },
            "stability.mass",
        );
        bad(
            PendulumConfig {
                limits: [[1.0, -1.0], [-1.0, 1.0]],
                ..Default::default()
            },
            "stability.joint_limits",
        );
        bad(
            PendulumConfig {
                controller: Some(AnkleController {
                    ak: [500.0; 2],
                    ac: [100.0; 2],
                }),
                ..Default::default()
            },
            "stability.controller_gains.ak",
        );
        bad(
            PendulumConfig {
                controller: Some(AnkleController {
                    ak: [2000.0; 2],
                    ac: [0.0; 2],
                }),
                ..Default::default()
            },
            "stability.controller_gains.ac",
        );
        bad(
            PendulumConfig {
                locked: [true, false],
                initial_rate: [0.1, 0.0],
                ..Default::default()
            },
            "stability.initial_rate",
        );
        bad(
            PendulumConfig {
                initial: [2.0, 0.0],
                ..Default::default()
            },
            "stability.initial",
        );
        bad(
            PendulumConfig {
                inertia: Matrix3::zeros(),
                ..Default::default()
            },
            "stability.inertia",
        );
    }

    /// The equations as solved (Euler about A, `LoToMo`, the sparse joint
    /// vectors) equal their first form, Euler about the CG with the CG
    /// acceleration written out term by term (module docs: `a_B`, and the
    /// right-hand side `M_known - c x F_0 + sum (e - c) x F_ext -
    /// I alpha_0 - w x (I w)`), here in plain nalgebra and solved by LU, to
    /// 1e-12 of the terms' scale, at random states of a segment with an
    /// off-axis CG and a tilted inertia, with a link force.
    #[test]
    fn euler_about_a_is_euler_about_the_cg() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut u = |a: f64| ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * a;
        let rot = rot_x(0.2) * rot_y(-0.1);
        let cfg = PendulumConfig {
            mass: 78.0,
            cg: LoVec::new(0.04, -0.03, 0.9),
            inertia: rot * Matrix3::from_diagonal(&Vector3::new(47.2, 40.0, 9.0)) * rot.transpose(),
            link_point: LoVec::new(0.1, 0.2, 1.3),
            ..Default::default()
        };
        let model = Pendulum::new(&cfg, "stability").unwrap();
        let (m, c, inertia) = (model.mass, model.c, model.inertia);
        for k in 0..300 {
            let st = station_state(0.37 * k as f64);
            let q = [u(1.0), u(1.0)];
            let qd = [u(2.0), u(2.0)];
            let link = InVec::new(u(300.0), u(300.0), u(300.0));
            let sol = model.solve(q, qd, &st, &link);
            // The first form.
            let s = rot_x(q[0]) * rot_y(q[1]);
            let qm = st.q.matrix();
            let g_acc = st.origin.acceleration.into_raw() + Vector3::z() * model.gravity;
            let a_a = s.transpose() * qm.transpose() * g_acc;
            let wm = s.transpose() * st.omega.into_raw();
            let am = s.transpose() * st.alpha.into_raw();
            let (sj, cj) = (q[1].sin(), q[1].cos());
            let (j1, j2, n) = (
                Vector3::new(cj, 0.0, sj),
                Vector3::y(),
                Vector3::new(-sj, 0.0, cj),
            );
            let w_r = j1 * qd[0] + j2 * qd[1];
            let jdq = Vector3::new(-qd[0] * qd[1] * sj, 0.0, qd[0] * qd[1] * cj);
            let w = wm + w_r;
            let alpha0 = am + wm.cross(&w_r) + jdq;
            let a0 = a_a
                + am.cross(&c)
                + wm.cross(&wm.cross(&c))
                + 2.0 * wm.cross(&w_r.cross(&c))
                + jdq.cross(&c)
                + w_r.cross(&w_r.cross(&c));
            let f_ext = s.transpose() * qm.transpose() * link.into_raw();
            let m_ext = (model.link_point - c).cross(&f_ext);
            let f0 = m * a0 - f_ext;
            let tau = sol.joint_torque;
            let rhs = j1 * tau[0] + j2 * tau[1] - c.cross(&f0) + m_ext
                - inertia * alpha0
                - w.cross(&(inertia * w));
            let a = Matrix3::from_columns(&[model.inertia_a * j1, model.inertia_a * j2, -n]);
            let x = a.lu().solve(&rhs).unwrap();
            let f = s * (f0 + m * (j1 * x[0] + j2 * x[1]).cross(&c));
            let mo = s * (j1 * tau[0] + j2 * tau[1] + n * x[2]);
            let scale = 1.0 + rhs.norm() + f0.norm();
            for (got, want) in [
                (sol.qdd[0], x[0]),
                (sol.qdd[1], x[1]),
                (sol.constraint_moment, x[2]),
            ] {
                assert_relative_eq!(got, want, epsilon = 1e-12 * scale);
            }
            assert_relative_eq!(sol.force.into_raw(), f, epsilon = 1e-12 * scale);
            assert_relative_eq!(sol.moment.into_raw(), mo, epsilon = 1e-12 * scale);
        }
    }

    /// The skipped singularity test of a regular model (`Pendulum::regular`)
    /// could not have fired: over joint angles through every quadrant and
    /// inertias down to the bound's ratio, `|det| / (|c0| |c1| |c2|)` of the
    /// system's columns stays above `(lambda_min / lambda_max)^2` (the
    /// derivation's bound, hence above the test's 1e-13), and the solution
    /// has the checked solve's bits.
    #[test]
    fn regular_systems_pass_the_singularity_test() {
        let st = station_state(1.3);
        let (mut regular, mut not_regular) = (0, 0);
        for (k, axial) in [1.0f64, 0.1, 1e-2, 1e-3, 4.4e-4, 2e-4]
            .into_iter()
            .enumerate()
        {
            // A segment whose inertia about its long axis (within 1e-5 rad
            // of LO z, along the CG offset) is `axial`: the ratio of `I_A`'s
            // principal moments falls to about `axial / 110`.
            let rot = rot_x(1e-5 * k as f64) * rot_y(-1e-5);
            let inertia =
                rot * Matrix3::from_diagonal(&Vector3::new(47.2, 47.2, axial)) * rot.transpose();
            let cfg = PendulumConfig {
                mass: 78.0,
                cg: LoVec::new(0.0, 0.0, 0.9),
                inertia: (inertia + inertia.transpose()) * 0.5,
                ..Default::default()
            };
            let model = Pendulum::new(&cfg, "stability").unwrap();
            let eig = model.inertia_a.symmetric_eigenvalues();
            let bound = (eig.min() / eig.max()) * (eig.min() / eig.max());
            assert_eq!(model.regular, bound >= 1e-11, "axial {axial}");
            if !model.regular {
                not_regular += 1;
                continue;
            }
            regular += 1;
            let mut unchecked = model.clone();
            unchecked.regular = false;
            for i in 0..400 {
                let qi = -3.1 + 6.2 * (i as f64 / 399.0);
                let qj = 1.5 * (0.37 * i as f64).sin();
                let (sj, cj) = (qj.sin(), qj.cos());
                let (j1, j2, n) = (
                    Vector3::new(cj, 0.0, sj),
                    Vector3::y(),
                    Vector3::new(-sj, 0.0, cj),
                );
                let (c0, c1, c2) = (model.inertia_a * j1, model.inertia_a * j2, -n);
                let det = c0.dot(&c1.cross(&c2));
                let rel = det.abs() / (c0.norm() * c1.norm() * c2.norm());
                assert!(
                    rel >= bound * (1.0 - 1e-9),
                    "axial {axial}, q ({qi}, {qj}): {rel} < {bound}"
                );
                let q = [qi, qj];
                let qd = [0.4 - 0.001 * i as f64, -0.3];
                let link = InVec::new(5.0, -3.0, 2.0);
                let a = model.solve(q, qd, &st, &link);
                let b = unchecked.solve(q, qd, &st, &link);
                let bits = |p: &PendulumSolution| {
                    [
                        p.qdd[0],
                        p.qdd[1],
                        p.force.x(),
                        p.force.y(),
                        p.force.z(),
                        p.moment.x(),
                        p.moment.y(),
                        p.moment.z(),
                        p.constraint_moment,
                    ]
                    .map(f64::to_bits)
                };
                assert_eq!(bits(&a), bits(&b));
            }
        }
        // The bound sorts the segments both ways.
        assert_eq!((regular, not_regular), (5, 1));
    }
}
