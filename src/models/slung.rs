//! PND3D: the pendulating (slung) load.
//!
//! The seed's PND3D is PSM3D's equations with the ankle torques set to zero,
//! hanging from a pivot that need not be on the deck (its rig hung the load
//! from a universal joint 2.54 m above the platform). Here it is the same
//! [`Pendulum`] kernel with no controller, an ideal universal joint, optional
//! passive joint stiffness and damping and range limits, and the link force
//! as its external load.
//!
//! Hanging equilibrium: the CG offset is `c = (0, 0, -l)` in LO (below the
//! pivot), so `q = (0, 0)` is the load hanging straight down on a level deck
//! and the joint angles stay small in normal operation (the alternative,
//! `q` near `pi` with an upward offset, would put the working point at the
//! edge of the angle range and mix the meaning of `qi` and `qj`). The
//! constructor refuses a CG above the pivot: that is an inverted pendulum
//! (use [`crate::models::pendulum`]).
//!
//! The pivot is a station frame: `station.position` is the pivot in SH (m,
//! from G) and `station.beta` turns the joint's first axis (MO x) from the
//! ship's x axis. The reported reaction is the support's force and moment on
//! the load at the pivot, MO components.

use crate::error::{Error, Result};
use crate::models::pendulum::{JointModel, Pendulum, PendulumConfig, SegmentForce};
use crate::models::stepper::{Attachment, Event, Model, ModelOutput, StopParams};
use nalgebra::{Matrix3, Vector3};
use shipmotion::frames::{InVec, LoVec, ShVec};
use shipmotion::kinematics::{STANDARD_GRAVITY, StationFrame, StationState};

/// Channel names of a slung load.
pub const LOAD_CHANNELS: &[&str] = &["load_qi", "load_qj", "load_qi_dot", "load_qj_dot"];

/// Parameters of a slung load (plain data; validated by [`SlungLoad::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SlungLoadConfig {
    /// The pivot: position (SH, m, from G) and heading `beta` of its first
    /// joint axis (rad). Default 2.54 m above G, `beta = 0`.
    pub station: StationFrame,
    /// Mass, kg (> 0). Default 50.
    pub mass: f64,
    /// Inertia about the CG, LO axes, kg m^2. Default `diag(16.7, 16.7,
    /// 0.05)` (a 2 m, 50 kg pipe).
    pub inertia: Matrix3<f64>,
    /// CG from the pivot, LO, m (z < 0: hanging). Default `(0, 0, -1)`.
    pub cg: LoVec,
    /// Gravitational acceleration, m/s^2. Default standard gravity.
    pub gravity: f64,
    /// Passive joint stiffness `[qi, qj]`, N m/rad (>= 0). Default 0.
    pub stiffness: [f64; 2],
    /// Passive joint damping, N m s/rad (>= 0). Default 0.
    pub damping: [f64; 2],
    /// Joint range `[[min, max]; 2]`, rad. Default unlimited.
    pub limits: [[f64; 2]; 2],
    /// Penalty parameters of the range-limit stops.
    pub stop: StopParams,
    /// Per-DOF lock flags. Default unlocked.
    pub locked: [bool; 2],
    /// Initial joint angles, rad (from hanging straight down). Default 0.
    pub initial: [f64; 2],
    /// Initial joint rates, rad/s. Default 0.
    pub initial_rate: [f64; 2],
    /// A constant external force (besides the link). Default none.
    pub external_force: Option<SegmentForce>,
    /// Where the link attaches, LO from the pivot, m. Default `(0, 0, -2)`
    /// (the bottom of the pipe).
    pub link_point: LoVec,
}

impl Default for SlungLoadConfig {
    fn default() -> Self {
        Self {
            station: StationFrame::new(ShVec::new(0.0, 0.0, 2.54), 0.0),
            mass: 50.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(16.7, 16.7, 0.05)),
            cg: LoVec::new(0.0, 0.0, -1.0),
            gravity: STANDARD_GRAVITY,
            stiffness: [0.0; 2],
            damping: [0.0; 2],
            limits: [[f64::NEG_INFINITY, f64::INFINITY]; 2],
            stop: StopParams::default(),
            locked: [false; 2],
            initial: [0.0; 2],
            initial_rate: [0.0; 2],
            external_force: None,
            link_point: LoVec::new(0.0, 0.0, -2.0),
        }
    }
}

/// A slung load (PND3D).
#[derive(Clone, Debug)]
pub struct SlungLoad {
    inner: Pendulum,
}

impl SlungLoad {
    /// A validated slung load; `field` prefixes names in error messages
    /// (e.g. `load`).
    pub fn new(cfg: &SlungLoadConfig, field: &str) -> Result<Self> {
        if !(cfg.cg.z().is_finite() && cfg.cg.z() < 0.0) {
            return Err(Error::model(
                format!("{field}.cg"),
                format!(
                    "z = {} m; a slung load hangs below its pivot (expected cg z < 0 in LO); an \
                     upright segment is the pendulum person model",
                    cfg.cg.z()
                ),
            ));
        }
        let p = PendulumConfig {
            station: cfg.station,
            mass: cfg.mass,
            inertia: cfg.inertia,
            cg: cfg.cg,
            gravity: cfg.gravity,
            joint: JointModel::Ideal,
            stiffness: cfg.stiffness,
            damping: cfg.damping,
            controller: None,
            limits: cfg.limits,
            torque_limits: [[f64::NEG_INFINITY, f64::INFINITY]; 2],
            stop: cfg.stop,
            locked: cfg.locked,
            initial: cfg.initial,
            initial_rate: cfg.initial_rate,
            external_force: cfg.external_force,
            link_point: cfg.link_point,
            fall_inclination: None,
        };
        Ok(Self {
            inner: Pendulum::build(&p, field, LOAD_CHANNELS, "slung load", "load")?,
        })
    }

    /// The pendulum kernel (for its [`Pendulum::solve`]).
    pub fn pendulum(&self) -> &Pendulum {
        &self.inner
    }
}

impl Model for SlungLoad {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn station(&self) -> &StationFrame {
        self.inner.station()
    }
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn initial_state(&self, y: &mut [f64]) {
        self.inner.initial_state(y);
    }
    #[inline]
    fn derivative(&self, y: &[f64], st: &StationState, link: &InVec, dy: &mut [f64]) {
        self.inner.derivative(y, st, link, dy);
    }
    fn attachment(&self, y: &[f64], st: &StationState) -> Attachment {
        self.inner.attachment(y, st)
    }
    fn output(&self, y: &[f64], st: &StationState, link: &InVec) -> ModelOutput {
        self.inner.output(y, st, link)
    }
    fn channel_names(&self) -> &'static [&'static str] {
        LOAD_CHANNELS
    }
    fn check(&mut self, t: f64, y: &[f64], st: &StationState, link: &InVec) -> Vec<Event> {
        self.inner.check(t, y, st, link)
    }
    fn stiff_frequency(&self) -> Option<f64> {
        self.inner.stiff_frequency()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_an_inverted_load() {
        let cfg = SlungLoadConfig {
            cg: LoVec::new(0.0, 0.0, 1.0),
            ..Default::default()
        };
        let e = SlungLoad::new(&cfg, "load").unwrap_err().to_string();
        assert!(e.contains("load.cg"), "{e}");
    }

    #[test]
    fn hangs_at_rest_in_equilibrium() {
        let l = SlungLoad::new(&SlungLoadConfig::default(), "load").unwrap();
        let st = shipmotion::kinematics::ShipState::at_rest(0.0).station(l.station());
        let mut dy = [1.0; 4];
        l.derivative(&[0.0; 4], &st, &InVec::zeros(), &mut dy);
        assert!(dy.iter().all(|v| v.abs() < 1e-15), "{dy:?}");
        let out = l.output(&[0.0; 4], &st, &InVec::zeros());
        let w = 50.0 * STANDARD_GRAVITY;
        approx::assert_relative_eq!(out.reaction.force.z(), w, epsilon = 1e-9);
    }
}
