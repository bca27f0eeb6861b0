//! Import of a legacy `depsm.inp`, the input of DEPSM (the report's
//! Development Environment for Postural Stability Models, the Fortran
//! program that couples one stability model to one load model).
//!
//! # The layout is inferred, not published
//!
//! The source report describes `depsm.inp` only in words (section 6.1 and
//! Annex E): it holds the length of the simulation, the time step, the
//! source of the ship motion (sea motion from a sea state and heading,
//! prescribed motion from a file, or no motion), and which stability model
//! (GRM3D or PSM3D) is coupled to which load model (CRT3D or PND3D); the
//! models' own parameters are in `grm3d.inp`, `psm3d.inp`, `crt3d.inp`,
//! `pnd3d.inp` and `intfc.inp` in the same folder. No sample of
//! `depsm.inp` is printed. The layout below is this toolkit's design, in
//! the style of the two published samples (`*** ... ***` section headers,
//! one record per line, values first and a label after, integer switches
//! as in `1 Euler angle sequence (1=XYZ,2=ZYX)`); a file written by the
//! original program may differ.
//!
//! ```text
//! *** Simulation title ***
//! <title line>
//! *** Simulation parameters ***
//! 600. 0.05              simulation length, time step (s)
//! *** Ship motion parameters ***
//! 1                      motion source (0=none, 1=sea motion, 2=motion file)
//! 4 135. 15.             sea state, heading (deg), ship speed (kn)
//! Hotel-Port.txt         motion file
//! *** Model selection ***
//! 1                      stability model (1=GRM3D, 2=PSM3D)
//! 0                      load model (0=none, 1=CRT3D, 2=PND3D)
//! ```
//!
//! Records are read by [`super::fortran`]. Choices:
//!
//! * Switches take their integer code or their name (`none`, `sea`,
//!   `file`; `GRM3D`, `PSM3D`; `none`, `CRT3D`, `PND3D`), any case.
//! * In the motion section, the records after the switch are optional and
//!   told apart by their first token: a number starts the sea record, any
//!   other token is the motion file name (quote a name that starts with a
//!   digit). The record the switch selects must be present; the other is
//!   ignored, as a Fortran program reading both would ignore it.
//! * The sea record is `sea state, heading, speed`: the report names sea
//!   state and heading only, so the speed may be left out (the import then
//!   uses 15 kn and says so). The heading is taken in this toolkit's
//!   convention (deg, 180 = head seas), the sea state as a sea state number
//!   of the built-in study's sea area; the report defines neither.
//! * A motion file is resolved against the folder of `depsm.inp`.
//! * The person is read from `grm3d.inp` or `psm3d.inp` beside
//!   `depsm.inp` (the fixed names the report's user guide gives). Their
//!   own time grid and motion are replaced by DEPSM's (the report: the
//!   length and step "are defined for the DEPSM function, and passed to the
//!   stability and load model functions").
//! * Load model `0` (none) is this layout's addition: the report always
//!   couples a load model and uncouples it by a zero maximum tension in
//!   `intfc.inp`. The layouts of `crt3d.inp`, `pnd3d.inp` and `intfc.inp`
//!   are not published, so a file selecting CRT3D or PND3D is refused
//!   rather than imported with invented parameters.

use super::fortran::{Records, fortran_values, is_header};
use crate::error::Result;
use std::path::Path;

/// The ship speed used when the sea record gives none, kn.
pub const DEFAULT_SPEED_KN: f64 = 15.0;

/// DEPSM's ship motion source.
#[derive(Clone, Debug, PartialEq)]
pub enum DepsmMotion {
    /// No motion: a still deck.
    None,
    /// Sea motion generated for a sea state and heading.
    Sea {
        /// Sea state number.
        sea_state: u32,
        /// Wave heading, deg (180 = head seas).
        heading_deg: f64,
        /// Ship speed, kn (`None`: not given, [`DEFAULT_SPEED_KN`] used).
        speed_kn: Option<f64>,
    },
    /// Prescribed motion from a file (as written; not resolved).
    File(String),
}

/// DEPSM's stability model, read from the file of that name beside
/// `depsm.inp`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum DepsmStability {
    /// The Graham block, `grm3d.inp`.
    Grm3d,
    /// The spatial inverted pendulum, `psm3d.inp`.
    Psm3d,
}

impl DepsmStability {
    /// The model's input file name.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::Grm3d => "grm3d.inp",
            Self::Psm3d => "psm3d.inp",
        }
    }
}

/// What a `depsm.inp` holds.
#[derive(Clone, Debug, PartialEq)]
pub struct LegacyDepsm {
    /// The run title.
    pub title: String,
    /// Simulation length, s (> 0).
    pub duration: f64,
    /// Time step, s (> 0, at most the length).
    pub dt: f64,
    /// The ship motion source.
    pub motion: DepsmMotion,
    /// The stability model.
    pub stability: DepsmStability,
}

/// Read and import a `depsm.inp` file.
pub fn read_depsm(path: &Path) -> Result<LegacyDepsm> {
    let text = shipmotion::io::read_text_limited(path, crate::spec::MAX_INPUT_BYTES)?;
    parse_depsm(&text, path)
}

/// Import the text of a `depsm.inp`; `origin` names it in error messages.
pub fn parse_depsm(text: &str, origin: &Path) -> Result<LegacyDepsm> {
    let mut r = Records::new(text, origin);
    r.section("title")?;
    let title = r.line("the run title")?.trim().to_string();
    r.section("simulation")?;
    let v = r.numbers(2, "the simulation length and time step (s)")?;
    let (duration, dt) = (v[0], v[1]);
    if duration <= 0.0 {
        return Err(r.error(format!(
            "simulation length {duration} s; expected a positive length"
        )));
    }
    if dt <= 0.0 || dt > duration {
        return Err(r.error(format!(
            "time step {dt} s; expected a positive step no longer than the run ({duration} s)"
        )));
    }
    r.section("motion")?;
    let source = r.choice("the motion source", &[(0, "none"), (1, "sea"), (2, "file")])?;
    let source_line = r.last_line();
    let mut sea = None;
    let mut file = None;
    while let Some(l) = r.peek().filter(|l| !is_header(l)) {
        let first = l
            .trim()
            .split(|c: char| c.is_whitespace() || c == ',')
            .next()
            .unwrap_or("");
        let numeric = fortran_values(first).is_some();
        if numeric && sea.is_none() {
            let v = r.numbers_between(2, 3, "the sea state, heading (deg) and speed (kn)")?;
            let ss = v[0];
            if ss < 0.0 || ss.fract() != 0.0 || ss > 20.0 {
                return Err(r.error(format!(
                    "sea state {ss}; expected a sea state number (0, 1, 2, ...)"
                )));
            }
            if let Some(s) = v.get(2).filter(|s| **s < 0.0) {
                return Err(r.error(format!("ship speed {s} kn; expected >= 0")));
            }
            sea = Some(DepsmMotion::Sea {
                sea_state: ss as u32,
                heading_deg: v[1],
                speed_kn: v.get(2).copied(),
            });
        } else if !numeric && file.is_none() {
            file = Some(DepsmMotion::File(r.word("the motion file name")?));
        } else {
            r.line("a motion record")?;
            return Err(r.error(format!(
                "unexpected record '{}': the motion section holds the source switch, one sea \
                 record and one file name",
                l.trim()
            )));
        }
    }
    let motion = match source {
        0 => DepsmMotion::None,
        1 => sea.ok_or_else(|| {
            r.error_at(
                source_line,
                "motion source 1 (sea motion) needs the record 'sea state, heading (deg), \
                 speed (kn)' after it"
                    .into(),
            )
        })?,
        _ => file.ok_or_else(|| {
            r.error_at(
                source_line,
                "motion source 2 (motion file) needs the motion file name after it".into(),
            )
        })?,
    };
    r.section("model")?;
    let stability = match r.choice("the stability model", &[(1, "GRM3D"), (2, "PSM3D")])? {
        1 => DepsmStability::Grm3d,
        _ => DepsmStability::Psm3d,
    };
    let load = r.choice("the load model", &[(0, "none"), (1, "CRT3D"), (2, "PND3D")])?;
    if load != 0 {
        let (name, file) = if load == 1 {
            ("CRT3D (the cart)", "crt3d.inp")
        } else {
            ("PND3D (the slung pendulum)", "pnd3d.inp")
        };
        return Err(r.error(format!(
            "load model {load}, {name}: its parameters are in {file} and the coupling in \
             intfc.inp, whose layouts the source report does not publish, so they cannot be \
             imported; select load model 0 (none) to import the person, then add [load] and \
             [link] to the case by hand"
        )));
    }
    Ok(LegacyDepsm {
        title,
        duration,
        dt,
        motion,
        stability,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const SAMPLE: &str = "*** Simulation title ***
depsm test
*** Simulation parameters ***
600. 0.05 simulation length, time step (s)
*** Ship motion parameters ***
1 motion source (0=none, 1=sea motion, 2=motion file)
4 135. 15. sea state, heading (deg), ship speed (kn)
Hotel-Port.txt motion file
*** Model selection ***
1 stability model (1=GRM3D, 2=PSM3D)
0 load model (0=none, 1=CRT3D, 2=PND3D)
";

    fn parse(text: &str) -> Result<LegacyDepsm> {
        parse_depsm(text, Path::new("depsm.inp"))
    }

    #[test]
    fn each_motion_source() {
        let d = parse(SAMPLE).unwrap();
        assert_eq!(d.title, "depsm test");
        assert_relative_eq!(d.duration, 600.0);
        assert_relative_eq!(d.dt, 0.05);
        assert_eq!(
            d.motion,
            DepsmMotion::Sea {
                sea_state: 4,
                heading_deg: 135.0,
                speed_kn: Some(15.0)
            }
        );
        assert_eq!(d.stability, DepsmStability::Grm3d);
        let d = parse(&SAMPLE.replace("1 motion source", "file motion source")).unwrap();
        assert_eq!(d.motion, DepsmMotion::File("Hotel-Port.txt".into()));
        let d = parse(&SAMPLE.replace("1 motion source", "0 motion source")).unwrap();
        assert_eq!(d.motion, DepsmMotion::None);
        let only = SAMPLE.replace("4 135. 15. sea state, heading (deg), ship speed (kn)\n", "");
        let d = parse(&only.replace("1 motion source", "2")).unwrap();
        assert_eq!(d.motion, DepsmMotion::File("Hotel-Port.txt".into()));
        let d = parse(
            &SAMPLE
                .replace("4 135. 15.", "5 180.")
                .replace("1 stab", "PSM3D stab"),
        )
        .unwrap();
        assert_eq!(
            d.motion,
            DepsmMotion::Sea {
                sea_state: 5,
                heading_deg: 180.0,
                speed_kn: None
            }
        );
        assert_eq!(d.stability, DepsmStability::Psm3d);
    }

    #[test]
    fn bad_files_name_the_line() {
        let e = parse(&SAMPLE.replace("0 load", "2 load"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("depsm.inp") && e.contains("line 11") && e.contains("pnd3d.inp"),
            "{e}"
        );
        assert!(e.contains("does not publish"), "{e}");
        let e = parse(&SAMPLE.replace("0 load", "CRT3D load"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("crt3d.inp") && e.contains("intfc.inp"), "{e}");
        let only = SAMPLE.replace("4 135. 15. sea state, heading (deg), ship speed (kn)\n", "");
        let e = parse(&only).unwrap_err().to_string();
        assert!(
            e.contains("line 6") && e.contains("sea state, heading"),
            "{e}"
        );
        let e = parse(&SAMPLE.replace("1 motion source", "3 motion source"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 6") && e.contains("0 (none), 1 (sea), 2 (file)"),
            "{e}"
        );
        let e = parse(&SAMPLE.replace("600. 0.05", "600. x"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 4") && e.contains("found 1"), "{e}");
        let e = parse(&SAMPLE.replace("4 135.", "4.5 135."))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 7") && e.contains("sea state 4.5"), "{e}");
        let e = parse(&SAMPLE.replace("*** Model selection ***\n", ""))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 9") && e.contains("unexpected record"),
            "{e}"
        );
        let e = parse(&SAMPLE[..SAMPLE.find("0 load").unwrap()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("ends before the load model"), "{e}");
    }
}
