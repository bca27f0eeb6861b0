//! The motion source of a case (`[motion]`): a motion file, sums of sines,
//! a linear sweep, a generated seaway or a still ship, and the output time
//! grid of the run against it.

use crate::case::{Case, MotionSpec};
use crate::error::{Error, Result};
use shipmotion::kinematics::AngleSequence;
use shipmotion::motion::analytic::{SineComponent, SineMotion, SweepMotion};
use shipmotion::motion::file::{Column, MotionFileOptions};
use shipmotion::motion::tabulated::TabulatedMotion;
use shipmotion::motion::{DerivativeOrigin, MotionSource};

/// A ready motion source and what the user should be told about it.
pub struct PreparedMotion {
    /// The source.
    pub source: Box<dyn MotionSource>,
    /// Notices (spline derivatives, low-fidelity RAOs, ...).
    pub notices: Vec<String>,
    /// A description for the summary.
    pub description: String,
}

/// Build the case's motion source.
pub fn prepare_motion(case: &Case) -> Result<PreparedMotion> {
    match &case.motion {
        MotionSpec::Sines(s) => {
            let comps = s
                .iter()
                .map(|c| SineComponent {
                    dof: c.dof,
                    amplitude: c.amplitude,
                    omega: c.omega,
                    phase: c.phase,
                })
                .collect();
            Ok(PreparedMotion {
                source: Box::new(SineMotion::new(comps, AngleSequence::Xyz)?),
                notices: vec![],
                description: format!("{} sine components", s.len()),
            })
        }
        MotionSpec::Sweep {
            dof,
            amplitude,
            omega_start,
            omega_end,
        } => Ok(PreparedMotion {
            source: Box::new(SweepMotion::new(
                *dof,
                *amplitude,
                *omega_start,
                *omega_end,
                case.run.duration,
                AngleSequence::Xyz,
            )?),
            notices: vec![],
            description: format!(
                "linear sweep of {} from {omega_start} to {omega_end} rad/s",
                dof.name()
            ),
        }),
        MotionSpec::Still => Ok(PreparedMotion {
            source: Box::new(SineMotion::new(vec![], AngleSequence::Xyz)?),
            notices: vec![],
            description: "still ship".into(),
        }),
        MotionSpec::File {
            path,
            degrees,
            sequence,
            columns,
        } => {
            let units = if *degrees {
                shipmotion::motion::file::AngleUnits::Deg
            } else {
                shipmotion::motion::file::AngleUnits::Rad
            };
            let options = match columns {
                None => MotionFileOptions::new(units, *sequence),
                Some(names) => {
                    let cols = names
                        .iter()
                        .map(|n| {
                            Column::from_name(n).ok_or_else(|| {
                                Error::config(
                                    &case.path,
                                    format!(
                                        "motion.columns: unknown column {n:?}; expected names of \
                                         the motion file header (t, x, y, z, roll, pitch, yaw, dx, \
                                         ..., ddyaw)"
                                    ),
                                )
                            })
                        })
                        .collect::<Result<Vec<_>>>()?;
                    MotionFileOptions::headerless(units, *sequence, cols)
                }
            };
            let record =
                shipmotion::motion::file::read_motion_file_with(path, &options).map_err(|e| {
                    Error::config(
                        &case.path,
                        format!("motion.file = {:?}: {e}", path.display().to_string()),
                    )
                })?;
            let mut notices = vec![];
            match record.derivatives {
                DerivativeOrigin::Spline => notices.push(format!(
                    "{}: no derivative columns; velocities and accelerations obtained by cubic-spline differentiation",
                    path.display()
                )),
                DerivativeOrigin::SplineFromVelocities => notices.push(format!(
                    "{}: no acceleration columns; accelerations obtained by cubic-spline differentiation of the velocities",
                    path.display()
                )),
                _ => {}
            }
            let n = record.samples.len();
            let source = TabulatedMotion::new(&record)?;
            Ok(PreparedMotion {
                source: Box::new(source),
                notices,
                description: format!("motion file {} ({n} samples)", path.display()),
            })
        }
        MotionSpec::Generate(g) => {
            let generated = crate::seaway::generated_record(
                &crate::seaway::GenerateRequest {
                    study: g.study.as_deref(),
                    sea_state: g.sea_state,
                    heading_deg: g.heading_deg,
                    speed_kn: g.speed_kn,
                    seed: g.seed,
                },
                case.run.duration,
            )
            .map_err(|e| {
                let field = match (&e, &g.study) {
                    (Error::Io { .. }, Some(p)) => {
                        format!("motion.generate.study = {:?}", p.display().to_string())
                    }
                    _ if e.to_string().contains("sea state") => {
                        format!("motion.generate.sea_state = {}", g.sea_state)
                    }
                    _ => "motion.generate".to_string(),
                };
                Error::config(&case.path, format!("{field}: {e}"))
            })?;
            Ok(PreparedMotion {
                source: Box::new(TabulatedMotion::new(&generated.record)?),
                notices: generated.notices,
                description: generated.description,
            })
        }
    }
}

/// The output time grid of a case against its motion source: `(t0, n)` with
/// samples `t0 + i dt`, `i = 0..=n`.
pub fn time_grid(case: &Case, source: &dyn MotionSource) -> Result<(f64, usize)> {
    let (lo, hi) = source.time_span();
    let t0 = case
        .run
        .start
        .unwrap_or(if lo.is_finite() { lo } else { 0.0 });
    let n = case.run.steps();
    let t_end = t0 + n as f64 * case.run.dt;
    let tol = 1e-9 * (1.0 + t_end.abs());
    if t0 < lo - tol || t_end > hi + tol {
        return Err(Error::Config {
            path: case.path.clone(),
            message: format!(
                "the run covers t = {t0} .. {t_end} s but the motion covers only {lo} .. {hi} s \
                 (shorten run.duration or set run.start)"
            ),
        });
    }
    Ok((t0, n))
}
