//! Ship motion records and sources: the motion file format (docs/formats.md),
//! analytic motions (sums of sines, linear frequency sweeps) with exact
//! derivatives, and interpolation so a model's time step is independent of a
//! record's sampling.
//!
//! Every source answers the same question through [`MotionSource`]: the
//! motion of the ship reference point G at time `t`, as a
//! [`ShipMotionSample`] with positions, Euler angles and their first and second
//! time derivatives.

use crate::frames::InVec;
use crate::kinematics::{AngleSequence, Euler, ShipMotionSample};

pub mod analytic;
pub mod file;
pub mod mru;
pub mod spline;
pub mod tabulated;

pub use analytic::{SineComponent, SineMotion, SweepMotion};
pub use file::{
    AngleUnits, Column, MotionFileOptions, format_motion, parse_motion, parse_motion_with,
    read_motion_file, read_motion_file_with, write_motion_file,
};
pub use spline::{CubicSpline, Knots, SplineColumn, SplineValue};
pub use tabulated::TabulatedMotion;

/// The fewest samples a tabulated record may have: a not-a-knot cubic
/// spline needs four points to be a genuine cubic.
pub const MIN_SAMPLES: usize = 4;

/// Names of the 18 motion channels of a sample, in the motion file's column
/// order (after `t`): positions, angles, their first derivatives, their
/// second derivatives.
pub const CHANNEL_NAMES: [&str; 18] = [
    "x", "y", "z", "roll", "pitch", "yaw", "dx", "dy", "dz", "droll", "dpitch", "dyaw", "ddx",
    "ddy", "ddz", "ddroll", "ddpitch", "ddyaw",
];

/// The 18 channels of a sample, in [`CHANNEL_NAMES`] order (m, rad and their
/// time derivatives).
pub fn sample_channels(s: &ShipMotionSample) -> [f64; 18] {
    let (p, v, a) = (s.position, s.velocity, s.acceleration);
    let (q, dq, ddq) = (s.angles, s.angle_rates, s.angle_accelerations);
    [
        p.x(),
        p.y(),
        p.z(),
        q.roll,
        q.pitch,
        q.yaw,
        v.x(),
        v.y(),
        v.z(),
        dq.roll,
        dq.pitch,
        dq.yaw,
        a.x(),
        a.y(),
        a.z(),
        ddq.roll,
        ddq.pitch,
        ddq.yaw,
    ]
}

/// A sample at `t` (s) from its 18 channels in [`CHANNEL_NAMES`] order.
pub fn sample_from_channels(t: f64, c: &[f64; 18]) -> ShipMotionSample {
    ShipMotionSample {
        t,
        position: InVec::new(c[0], c[1], c[2]),
        angles: Euler::new(c[3], c[4], c[5]),
        velocity: InVec::new(c[6], c[7], c[8]),
        angle_rates: Euler::new(c[9], c[10], c[11]),
        acceleration: InVec::new(c[12], c[13], c[14]),
        angle_accelerations: Euler::new(c[15], c[16], c[17]),
    }
}

/// Where a record's derivative columns came from.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum DerivativeOrigin {
    /// Read from the file's derivative columns.
    Given,
    /// Velocities read from the file, accelerations obtained by spline
    /// differentiation of the velocities.
    SplineFromVelocities,
    /// Obtained by spline differentiation of the positions (the run says so).
    Spline,
    /// Computed exactly (analytic or spectral synthesis).
    Exact,
}

/// A sampled motion record of G: strictly increasing times, one
/// [`ShipMotionSample`] per time.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionRecord {
    /// The sequence the angles are written in.
    pub sequence: AngleSequence,
    /// The samples, in strictly increasing time.
    pub samples: Vec<ShipMotionSample>,
    /// Where the derivatives came from.
    pub derivatives: DerivativeOrigin,
}

impl MotionRecord {
    /// First and last sample times, s (`None` when empty).
    pub fn time_span(&self) -> Option<(f64, f64)> {
        Some((self.samples.first()?.t, self.samples.last()?.t))
    }
}

/// Anything that gives the motion of G at any time within its span.
pub trait MotionSource: Send + Sync {
    /// The motion of G at `t` (s). `t` is within [`MotionSource::time_span`];
    /// callers check the span once, before a run.
    fn sample(&self, t: f64) -> ShipMotionSample;
    /// The sequence the angles of [`MotionSource::sample`] are in.
    fn sequence(&self) -> AngleSequence;
    /// The closed interval of times (s) this source covers.
    fn time_span(&self) -> (f64, f64);
    /// Where the source's derivatives come from (so a run can say when they
    /// were obtained by spline differentiation). Defaults to
    /// [`DerivativeOrigin::Exact`].
    fn derivatives(&self) -> DerivativeOrigin {
        DerivativeOrigin::Exact
    }
}

impl DerivativeOrigin {
    /// A one-line description for run reports and file comments.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Given => "given in the motion file",
            Self::SplineFromVelocities => {
                "velocities given; accelerations obtained by spline differentiation of the velocities"
            }
            Self::Spline => {
                "obtained by spline differentiation of the positions and angles (not in the motion file)"
            }
            Self::Exact => "exact (analytic or synthesized)",
        }
    }
}
