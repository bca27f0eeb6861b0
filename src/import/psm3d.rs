//! Import of the seed's legacy `psm3d.inp` (the PSM3D input file, seed Annex
//! C, Figure C.2) into a [`PendulumConfig`] plus the run settings it holds.
//!
//! # Layout
//!
//! Fortran list-directed records, each a line of values followed by a
//! free-text label, grouped under `*** ... ***` section headers:
//!
//! ```text
//! *** Model title ***
//! <title line>
//! *** Rotational coordinate system ***
//! 1                      Euler angle sequence (1=XYZ, 2=ZYX)
//! *** Model parameters ***
//! 78.                    mass (kg)
//! 47.2 0. 0.             inertia about the CM, row 1 (Ixx Ixy Ixz), kg m^2
//! 47.2 0.                row 2 (Iyy Iyz)
//! 1.                     row 3 (Izz)
//! 0. 0. 0.9              Rab(x,y,z): CG from A (m; LO = MO at q = 0)
//! 0. 0. 0. 0.            jointStiffness(2,2), N m/rad
//! 0. 0. 0. 0.            jointDamping(2,2), N m s/rad
//! -90. 90. -90. 90.      jointLimits(2,2): x min max, y min max (deg)
//! 1.d6 -1.d6 1.d6 -1.d6  jointTorqueLimits(2,2): x max min, y max min (N m)
//! 2472.22 1972.22 2472.22 1972.22   controllerGains(2,2): x Ak Ac, y Ak Ac
//! 9.81                   gravity (m/s^2)
//! *** Model orientation ***
//! -50. 2. 6.44d0         rAGsh: A from G in SH (m)
//! 0.                     orientation angle beta (deg)
//! *** Integration parameters ***
//! 0.12                   dt (s)
//! 0. 0.                  initial inclination angles (x, y), deg
//! 0. 0.                  initial inclination rates (x, y), deg/s
//! 0. 0.                  dof constraint flags (q1, q2): 1 locks
//! *** Output parameters ***
//! 1                      output selection (screen, file)
//! ```
//!
//! The records are read by [`super::fortran`]: numbers follow Fortran
//! (`d`/`D` exponents as in `1.d6`, `r*v` repeat counts, comma or blank
//! separators); a record's values end at its first non-numeric token (the
//! label); a record with too few values continues on the next line. The
//! scan damage of the report's printed sample (`1 .`, `0.0.0.0.`,
//! `6.44dO`) is repaired as described there, so the sample imports as
//! printed.
//!
//! Interpretation choices, since the seed does not define them:
//!
//! * `(2,2)` arrays are read row by row as `(axis, pair)`, which makes the
//!   sample's limits `(min, max)` and gains `(Ak, Ac)` per axis. The sample's
//!   torque limits are listed `(max, min)`, so each limit pair is accepted in
//!   either order. The stiffness and damping `(2,2)` arrays are read as the
//!   2 x 2 matrix `[[xx, xy], [yx, yy]]` acting on `(qi, qj)`: the diagonal
//!   becomes the per-axis values, and a non-zero off-diagonal (a coupling the
//!   model does not have) is refused.
//! * All-zero controller gains import as an uncontrolled segment.
//! * The joint imports as the ideal universal joint (the project's default);
//!   set [`crate::models::pendulum::JointModel::Seed`] to reproduce the
//!   original program's joint.
//! * The fall inclination keeps the [`PendulumConfig`] default; the file has
//!   none.

use super::fortran::Records;
use crate::error::{Error, Result};
use crate::models::pendulum::{AnkleController, PendulumConfig};
use nalgebra::Matrix3;
use shipmotion::frames::{LoVec, ShVec};
use shipmotion::kinematics::{AngleSequence, StationFrame};
use std::path::Path;

/// What a `psm3d.inp` holds, mapped to SI and to the model configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct LegacyPsm3d {
    /// The run title (the line after `*** Model title ***`).
    pub title: String,
    /// The angle sequence of the incoming ship motion.
    pub sequence: AngleSequence,
    /// The pendulum, with its station (`rAGsh`, `beta`) and initial state.
    pub pendulum: PendulumConfig,
    /// The integration time step, s.
    pub dt: f64,
    /// The output selection flags as written (screen, file).
    pub output: Vec<i64>,
}

/// Read and import a `psm3d.inp` file.
pub fn read_psm3d(path: &Path) -> Result<LegacyPsm3d> {
    let text = shipmotion::io::read_text_limited(path, crate::spec::MAX_INPUT_BYTES)?;
    parse_psm3d(&text, path)
}

/// Import the text of a `psm3d.inp`; `origin` names it in error messages.
pub fn parse_psm3d(text: &str, origin: &Path) -> Result<LegacyPsm3d> {
    let mut r = Records::new(text, origin);
    r.section("title")?;
    let title = r.line("the run title")?.trim().to_string();
    r.section("rotational")?;
    let seq = r.integers(1, "the Euler angle sequence (1=XYZ, 2=ZYX)")?[0];
    let sequence = match seq {
        1 => AngleSequence::Xyz,
        2 => AngleSequence::Zyx,
        other => {
            return Err(r.error(format!(
                "Euler angle sequence {other}; expected 1 (XYZ) or 2 (ZYX)"
            )));
        }
    };
    r.section("model parameters")?;
    let mass = r.numbers(1, "the mass (kg)")?[0];
    let row1 = r.numbers(3, "inertia row 1 (Ixx Ixy Ixz)")?;
    let row2 = r.numbers(2, "inertia row 2 (Iyy Iyz)")?;
    let row3 = r.numbers(1, "inertia row 3 (Izz)")?;
    let inertia = Matrix3::new(
        row1[0], row1[1], row1[2], row1[1], row2[0], row2[1], row1[2], row2[1], row3[0],
    );
    let rab = r.numbers(3, "Rab(x,y,z), the CG from A (m)")?;
    let stiffness = diagonal(&mut r, "jointStiffness(2,2)")?;
    let damping = diagonal(&mut r, "jointDamping(2,2)")?;
    let lim = r.numbers(4, "jointLimits(2,2) (deg)")?;
    let tl = r.numbers(4, "jointTorqueLimits(2,2) (N m)")?;
    let gains = r.numbers(4, "controllerGains(2,2)")?;
    let gravity = r.numbers(1, "gravity (m/s^2)")?[0];
    r.section("orientation")?;
    let rag = r.numbers(3, "rAGsh, A from G in SH (m)")?;
    let beta_deg = r.numbers(1, "the orientation angle beta (deg)")?[0];
    r.section("integration")?;
    let dt = r.numbers(1, "dt (s)")?[0];
    let init = r.numbers(2, "the initial inclination angles (deg)")?;
    let rate = r.numbers(2, "the initial inclination rates (deg/s)")?;
    let flags = r.integers(2, "the dof constraint flags (0 or 1)")?;
    if let Some(f) = flags.iter().find(|f| **f != 0 && **f != 1) {
        return Err(r.error(format!(
            "dof constraint flag {f}; expected 0 (free) or 1 (locked)"
        )));
    }
    r.section("output")?;
    let output = r.integers_up_to(2, "the output selection")?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::Config {
            path: origin.to_path_buf(),
            message: format!("dt = {dt} s; expected a positive step"),
        });
    }
    let pair = |a: f64, b: f64| [a.min(b), a.max(b)];
    let deg = |v: f64| v.to_radians();
    let controller = if gains.iter().all(|g| *g == 0.0) {
        None
    } else {
        Some(AnkleController {
            ak: [gains[0], gains[2]],
            ac: [gains[1], gains[3]],
        })
    };
    let pendulum = PendulumConfig {
        station: StationFrame::new(ShVec::new(rag[0], rag[1], rag[2]), deg(beta_deg)),
        mass,
        inertia,
        cg: LoVec::new(rab[0], rab[1], rab[2]),
        gravity,
        stiffness,
        damping,
        controller,
        limits: [
            pair(deg(lim[0]), deg(lim[1])),
            pair(deg(lim[2]), deg(lim[3])),
        ],
        torque_limits: [pair(tl[0], tl[1]), pair(tl[2], tl[3])],
        locked: [flags[0] == 1, flags[1] == 1],
        initial: [deg(init[0]), deg(init[1])],
        initial_rate: [deg(rate[0]), deg(rate[1])],
        link_point: LoVec::new(rab[0], rab[1], rab[2]),
        ..PendulumConfig::default()
    };
    Ok(LegacyPsm3d {
        title,
        sequence,
        pendulum,
        dt,
        output,
    })
}

/// A `(2,2)` stiffness/damping matrix `[xx xy yx yy]`: its diagonal; the
/// coupling terms must be zero.
fn diagonal(r: &mut Records<'_>, what: &str) -> Result<[f64; 2]> {
    let v = r.numbers(4, what)?;
    if v[1] != 0.0 || v[2] != 0.0 {
        return Err(r.error(format!(
            "{what} = [{} {} {} {}]: coupled (off-diagonal) joint terms are not modelled; \
             expected 0 for the 2nd and 3rd values",
            v[0], v[1], v[2], v[3]
        )));
    }
    if v[0] < 0.0 || v[3] < 0.0 {
        return Err(r.error(format!("{what}: expected non-negative values")));
    }
    Ok([v[0], v[3]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const SAMPLE: &str = "*** Model title ***
psm3d.inp test file (11/03/19) run title
*** Rotational coordinate system ***
1 Euler angle sequence for incoming ship motion (1=XYZ,2=ZYX)
*** Model parameters ***
78. mass
47.2 0. 0. inertia matrix (about the CM)
47.2 0.
1.
0. 0. 0.9 Rab(x,y,z)
0. 0. 0. 0. jointStiffness(2,2)
0. 0. 0. 0. jointDamping(2,2)
-90. 90. -90. 90. jointLimits(2,2)
1.d6 -1.d6 1.d6 -1.d6 jointTorqueLimits(2,2)
2472.22 1972.22 2472.22 1972.22 controllerGains(2,2)
    9.81 gravity
*** Model orientation ***
-50. 2. 6.44d0 rAGsh (inverted pendulum location in ship frame)
0. orientation angle (beta)
*** Integration parameters ***
0.12 dt (internal to PSM3D subroutine)
0. 0. initial inclination angles (x,y), deg
0. 0. initial inclination angular rates (x,y), deg/s
0. 0. dof constraint flags (q1,q2)
*** Output parameters ***
1 output selection (screen,file)
";

    #[test]
    fn sample_imports() {
        let l = parse_psm3d(SAMPLE, Path::new("psm3d.inp")).unwrap();
        assert_eq!(l.title, "psm3d.inp test file (11/03/19) run title");
        assert_eq!(l.sequence, AngleSequence::Xyz);
        assert_relative_eq!(l.pendulum.mass, 78.0);
        assert_relative_eq!(l.pendulum.inertia[(2, 2)], 1.0);
        assert_relative_eq!(l.pendulum.torque_limits[0][0], -1e6);
        assert_relative_eq!(l.pendulum.torque_limits[0][1], 1e6);
        assert_relative_eq!(l.pendulum.limits[1][1], std::f64::consts::FRAC_PI_2);
        assert_relative_eq!(l.pendulum.station.position.z(), 6.44);
        assert_relative_eq!(l.dt, 0.12);
        assert_eq!(l.output, vec![1]);
    }

    #[test]
    fn errors_name_the_line() {
        let bad = SAMPLE.replace("1 Euler", "3 Euler");
        let e = parse_psm3d(&bad, Path::new("x.inp"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("x.inp") && e.contains("line 4") && e.contains("expected 1 (XYZ)"),
            "{e}"
        );
        let bad = SAMPLE.replace("47.2 0.\n1.", "47.2 0.\nIzz");
        let e = parse_psm3d(&bad, Path::new("x.inp"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 9") && e.contains("inertia row 3"), "{e}");
        let bad = SAMPLE.replace("*** Model orientation ***\n", "");
        let e = parse_psm3d(&bad, Path::new("x.inp"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("orientation"), "{e}");
        let bad = SAMPLE.replace("0. 0. 0. 0. jointDamping", "0. 5. 0. 0. jointDamping");
        let e = parse_psm3d(&bad, Path::new("x.inp"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("off-diagonal"), "{e}");
        let e = parse_psm3d(&SAMPLE[..200], Path::new("x.inp"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("ends before"), "{e}");
    }

    #[test]
    fn values_may_continue_on_the_next_record() {
        let split = SAMPLE.replace("-50. 2. 6.44d0 rAGsh", "-50. 2.\n6.44d0 rAGsh");
        let l = parse_psm3d(&split, Path::new("x.inp")).unwrap();
        assert_relative_eq!(l.pendulum.station.position.z(), 6.44);
    }

    /// Figure C.2 as the scan printed it: `1 .`, `0.0.0.0.`, `6.44dO`.
    #[test]
    fn the_printed_sample_imports() {
        let printed = SAMPLE
            .replace("\n1.\n", "\n1 .\n")
            .replace("0. 0. 0. 0. joint", "0.0.0.0. joint")
            .replace("6.44d0", "6.44dO");
        assert!(printed.contains("6.44dO") && printed.contains("\n1 .\n"));
        let a = parse_psm3d(&printed, Path::new("psm3d.inp")).unwrap();
        let b = parse_psm3d(SAMPLE, Path::new("psm3d.inp")).unwrap();
        assert_eq!(a, b);
    }
}
