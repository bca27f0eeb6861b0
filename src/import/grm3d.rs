//! Import of the source report's legacy `grm3d.inp` (the input of GRM3D,
//! the Graham block program; its sample is the report's Annex C, Figure
//! C.1) into a [`GrahamBlock`] plus the station, motion file and time grid
//! it holds.
//!
//! # Layout
//!
//! The records of `psm3d.inp` (see [`super::psm3d`]), read by
//! [`super::fortran`], with a ship motion section and a time grid:
//!
//! ```text
//! *** Model title ***
//! <title line>
//! *** Rotational coordinate system ***    (optional; the sample has none)
//! 1                      Euler angle sequence (1=XYZ, 2=ZYX)
//! *** Model parameters ***
//! 78.                    mass (kg)
//! 47.2 0. 0.             inertia about the CG, row 1 (Ixx Ixy Ixz), kg m^2
//! 47.2 0.                row 2 (Iyy Iyz)
//! 1.                     row 3 (Izz)
//! 0. 0. 0.87             Rab(x,y,z): CG from A, MO axes (m)
//! 0. 0. 0. 0.            jointStiffness(2,2)       } read, not used:
//! 0. 0. 0. 0.            jointDamping(2,2)         } the block has
//! -90. 90. -90. 90.      jointLimits(2,2)          } no joint
//! 1.e6 -1.e6 1.e6 -1.e6  jointTorqueLimits(2,2)    }
//! 750. 50. 750. 50.      controllerGains(2,2)      }
//! 9.81                   gravity (m/s^2)
//! *** Model orientation ***
//! -50. 2. 6.44           rAGsh: A from G in SH (m)  (optional; the sample has none)
//! 90.                    orientation angle beta (deg)
//! *** Ship motion parameters ***
//! Hotel-Port.txt         the motion file (relative to the .inp file)
//! *** Integration parameters ***
//! 0.2 1258.4 0.2         start time, end time, dt (s)
//! 0. 0.                  initial inclination angles (x, y), deg
//! 0. 0.                  initial inclination rates (x, y), deg/s
//! *** Output parameters ***
//! 1 1                    output selection (screen, file)
//! ```
//!
//! # Interpretation choices
//!
//! The report prints the sample without explaining its records; the title
//! line even calls it a PSM3D test file. So:
//!
//! * The model parameters are read as those of `psm3d.inp`, in the same
//!   order: the sample carries the same labels (`jointStiffness(2,2)` to
//!   `controllerGains(2,2)`). The Graham block is a rigid body with no
//!   joint, so these joint records are read (to stay in step and to check
//!   they are numbers) and not used; the case file says so.
//! * In the sample, the values before the `jointStiffness(2,2)` label are
//!   six zeros over three lines (`0. 0. 0` / `0. 0.` / `0.`), not the four
//!   of a `(2,2)` array. The joint-stiffness block is therefore read as all
//!   values up to and including the record labelled `stiffness`, unless
//!   its first record alone holds four or more values (the `psm3d.inp`
//!   form, label or not). Were the first three zeros a deck position
//!   instead, it would be the ship's origin, which is where this import
//!   puts the sample's station anyway (below).
//! * `Model orientation` holds the beta angle and, when its first record
//!   has more than one value, the deck position `rAGsh` before it (the
//!   `psm3d.inp` form). The sample gives beta only: the station is then at
//!   the ship's origin G (position `[0, 0, 0]`) and the case file says to
//!   set it.
//! * `Rab` is the CG from A in the block's (MO) axes, as for the pendulum.
//! * The time record is `start, end, dt` as its label says; the run lasts
//!   `end - start`. The initial inclination records must be zero: the
//!   Graham block is quasi-static and has no inclination state. There are
//!   no dof-constraint flags (the sample has none).
//! * The motion file name is the section's first token (or a quoted
//!   string), resolved against the folder of the `.inp` file. Its angle
//!   sequence is the optional `Rotational coordinate system` switch, else
//!   the case default (XYZ).

use super::fortran::Records;
use crate::error::{Error, Result};
use crate::models::graham::GrahamBlock;
use nalgebra::Matrix3;
use shipmotion::frames::{MoVec, ShVec};
use shipmotion::kinematics::AngleSequence;
use std::path::Path;

/// What a `grm3d.inp` holds, mapped to SI and to the model configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct LegacyGrm3d {
    /// The run title (the line after `*** Model title ***`).
    pub title: String,
    /// The angle sequence of the motion file, when the file gives one.
    pub sequence: Option<AngleSequence>,
    /// The Graham block: mass, inertia about the CG (MO), CG from A (MO),
    /// gravity.
    pub block: GrahamBlock,
    /// The deck position `rAGsh` (A from G, SH axes, m), when the file
    /// gives one.
    pub position: Option<ShVec>,
    /// The orientation angle beta of the block's axes from SH about the
    /// deck normal, rad.
    pub beta: f64,
    /// The motion file as written in the file (not resolved).
    pub motion_file: String,
    /// Start time, s.
    pub start: f64,
    /// End time, s (> start).
    pub end: f64,
    /// Time step, s (> 0, at most `end - start`).
    pub dt: f64,
    /// The joint records that the block does not use, as `(label, values)`
    /// for the case file's notes.
    pub unused: Vec<(String, Vec<f64>)>,
    /// The output selection flags as written (screen, file).
    pub output: Vec<i64>,
}

/// Read and import a `grm3d.inp` file.
pub fn read_grm3d(path: &Path) -> Result<LegacyGrm3d> {
    let text = shipmotion::io::read_text_limited(path, crate::spec::MAX_INPUT_BYTES)?;
    parse_grm3d(&text, path)
}

/// The optional `*** Rotational coordinate system ***` section.
pub(crate) fn angle_sequence(r: &mut Records<'_>) -> Result<Option<AngleSequence>> {
    if !r.at_section("rotational") {
        return Ok(None);
    }
    r.section("rotational")?;
    match r.integers(1, "the Euler angle sequence (1=XYZ, 2=ZYX)")?[0] {
        1 => Ok(Some(AngleSequence::Xyz)),
        2 => Ok(Some(AngleSequence::Zyx)),
        other => Err(r.error(format!(
            "Euler angle sequence {other}; expected 1 (XYZ) or 2 (ZYX)"
        ))),
    }
}

/// Import the text of a `grm3d.inp`; `origin` names it in error messages.
pub fn parse_grm3d(text: &str, origin: &Path) -> Result<LegacyGrm3d> {
    let mut r = Records::new(text, origin);
    r.section("title")?;
    let title = r.line("the run title")?.trim().to_string();
    let sequence = angle_sequence(&mut r)?;
    r.section("model parameters")?;
    let mass = r.numbers(1, "the mass (kg)")?[0];
    if mass <= 0.0 {
        return Err(r.error(format!("mass {mass} kg; expected a positive mass")));
    }
    let row1 = r.numbers(3, "inertia row 1 (Ixx Ixy Ixz)")?;
    let row2 = r.numbers(2, "inertia row 2 (Iyy Iyz)")?;
    let row3 = r.numbers(1, "inertia row 3 (Izz)")?;
    let inertia = Matrix3::new(
        row1[0], row1[1], row1[2], row1[1], row2[0], row2[1], row1[2], row2[1], row3[0],
    );
    let rab = r.numbers(3, "Rab(x,y,z), the CG from A (m)")?;
    let stiffness_what = "jointStiffness(2,2)";
    let stiffness = match r.peek().map(|l| super::fortran::scan(l).0.len()) {
        Some(n) if n >= 4 => r.numbers(4, stiffness_what)?,
        _ => r.through_label("stiffness", stiffness_what)?,
    };
    let mut unused = vec![(stiffness_what.to_string(), stiffness)];
    for (n, what) in [
        (4, "jointDamping(2,2)"),
        (4, "jointLimits(2,2) (deg)"),
        (4, "jointTorqueLimits(2,2) (N m)"),
        (4, "controllerGains(2,2)"),
    ] {
        unused.push((what.to_string(), r.numbers(n, what)?));
    }
    let gravity = r.numbers(1, "gravity (m/s^2)")?[0];
    if gravity <= 0.0 {
        return Err(r.error(format!(
            "gravity {gravity} m/s^2; expected a positive value"
        )));
    }
    r.section("orientation")?;
    let first = r.peek().map_or(0, |l| super::fortran::scan(l).0.len());
    let position = if first > 1 {
        let p = r.numbers(3, "rAGsh, A from G in SH (m)")?;
        Some(ShVec::new(p[0], p[1], p[2]))
    } else {
        None
    };
    let beta_deg = r.numbers(1, "the orientation angle beta (deg)")?[0];
    r.section("motion")?;
    let motion_file = r.word("the ship motion file name")?;
    r.section("integration")?;
    let times = r.numbers(3, "start time, end time, dt (s)")?;
    let (start, end, dt) = (times[0], times[1], times[2]);
    if end <= start {
        return Err(r.error(format!(
            "start time {start} s, end time {end} s; expected the end after the start"
        )));
    }
    if dt <= 0.0 || dt > end - start {
        return Err(r.error(format!(
            "dt = {dt} s; expected a positive step no longer than the run ({} s)",
            end - start
        )));
    }
    for what in [
        "the initial inclination angles (x, y), deg",
        "the initial inclination rates (x, y), deg/s",
    ] {
        let v = r.numbers(2, what)?;
        if v.iter().any(|x| *x != 0.0) {
            return Err(r.error(format!(
                "{what} = {v:?}: the Graham block is quasi-static and has no inclination \
                 state; expected 0 0"
            )));
        }
    }
    r.section("output")?;
    let output = r.integers_up_to(2, "the output selection")?;
    let block = GrahamBlock::new(
        mass,
        inertia,
        MoVec::new(rab[0], rab[1], rab[2]),
        gravity,
        "model parameters",
    )
    .map_err(|e| Error::config(origin, e.to_string()))?;
    Ok(LegacyGrm3d {
        title,
        sequence,
        block,
        position,
        beta: beta_deg.to_radians(),
        motion_file,
        start,
        end,
        dt,
        unused,
        output,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Figure C.1 as printed, scan damage included.
    const SAMPLE: &str = "*** Model title ***
testpsm3d.inp test file (10/04/05) run title
*** Model parameters ***
    7 8 .
    47.2 0. 0
                47.2 0.
                            1.
        0. 0. 0.87
        0. 0. 0
        0. 0.
        0. jointStiffness(2,2)
        0. 0. 0. 0. jointDamping(2,2)
    -90. 90. -90. 90. jointLimits(2,2)
        1.e6 -1.e6 1.e6 -1.e6 jointTorqueLimits(2,2)
    750. 50. 750. 50. controllerGains(2,2)
        9.81
        Model orientation ***
        90.
*** Ship motion parameters ***
Hotel-Port.txt
*** Integration parameters ***
    0.2 1258.4 0.2 start time, end time, dt
    0. 0. initial inclination angles (x,y), deg
    0. 0
*** Output parameters ***
    1 1
output selection (screen,file)
";

    #[test]
    fn printed_sample_imports() {
        let g = parse_grm3d(SAMPLE, Path::new("grm3d.inp")).unwrap();
        assert_eq!(g.title, "testpsm3d.inp test file (10/04/05) run title");
        assert_eq!(g.sequence, None);
        assert_relative_eq!(g.block.mass, 78.0);
        let i = g.block.inertia;
        assert_relative_eq!(i[(0, 0)], 47.2);
        assert_relative_eq!(i[(1, 1)], 47.2);
        assert_relative_eq!(i[(2, 2)], 1.0);
        assert_relative_eq!(i[(0, 1)].abs() + i[(0, 2)].abs() + i[(1, 2)].abs(), 0.0);
        assert_relative_eq!(g.block.cg.z(), 0.87);
        assert_relative_eq!(g.block.gravity, 9.81);
        assert_eq!(g.position, None);
        assert_relative_eq!(g.beta, std::f64::consts::FRAC_PI_2);
        assert_eq!(g.motion_file, "Hotel-Port.txt");
        assert_relative_eq!(g.start, 0.2);
        assert_relative_eq!(g.end, 1258.4);
        assert_relative_eq!(g.dt, 0.2);
        assert_eq!(g.output, vec![1, 1]);
        assert_eq!(
            g.unused[0].1,
            vec![0.0; 6],
            "the sample's six stiffness zeros"
        );
        assert_eq!(g.unused[4].1, vec![750.0, 50.0, 750.0, 50.0]);
    }

    #[test]
    fn psm3d_style_records_import_too() {
        let clean = SAMPLE
            .replace("    7 8 .", "78. mass")
            .replace(
                "        0. 0. 0\n        0. 0.\n        0. jointStiffness(2,2)",
                "0. 0. 0. 0.",
            )
            .replace(
                "        Model orientation ***\n",
                "*** Model orientation ***\n-50. 2. 6.44d0 rAGsh\n",
            )
            .replace(
                "*** Model parameters ***",
                "*** Rotational coordinate system ***\n2 sequence\n*** Model parameters ***",
            );
        let g = parse_grm3d(&clean, Path::new("grm3d.inp")).unwrap();
        assert_eq!(g.sequence, Some(AngleSequence::Zyx));
        assert_relative_eq!(g.block.mass, 78.0);
        assert_eq!(g.unused[0].1, vec![0.0; 4]);
        let p = g.position.unwrap();
        assert_relative_eq!(p.x(), -50.0);
        assert_relative_eq!(p.z(), 6.44);
        assert_relative_eq!(g.beta, std::f64::consts::FRAC_PI_2);
    }

    fn err(text: &str) -> String {
        parse_grm3d(text, Path::new("g.inp"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn errors_name_the_line() {
        let e = err(&SAMPLE.replace("0.2 1258.4 0.2", "0.2 0.1 0.2"));
        assert!(
            e.contains("g.inp") && e.contains("line 22") && e.contains("end after"),
            "{e}"
        );
        let e = err(&SAMPLE.replace("0. 0. initial", "5. 0. initial"));
        assert!(e.contains("line 23") && e.contains("quasi-static"), "{e}");
        let e = err(&SAMPLE.replace("*** Ship motion parameters ***\n", ""));
        assert!(e.contains("line 19") && e.contains("motion"), "{e}");
        let e = err(&SAMPLE.replace("    7 8 .", "    -78."));
        assert!(e.contains("line 4") && e.contains("positive mass"), "{e}");
        let e = err(&SAMPLE.replace("0. 0. 0. 0. jointDamping", "0. 0. x jointDamping"));
        assert!(e.contains("line 12") && e.contains("jointDamping"), "{e}");
        let e = err(&SAMPLE.replace("        0. jointStiffness(2,2)\n", ""));
        assert!(e.contains("line 11") && e.contains("'stiffness'"), "{e}");
    }
}
