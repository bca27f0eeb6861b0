//! The plots of `mii calibrate`, as data (no I/O here; [`write_figures`]
//! writes them): one profile likelihood per fitted threshold and per
//! estimable nuisance parameter, with the 95% cut line, and one timeline per
//! run of the logged events against the episodes predicted with the tuned
//! and the default thresholds.

use crate::error::Result;
use criteria::calibration::{Calibration, UnitEpisodes};
use criteria::thresholds::Thresholds;
use reports::{EventTimeline, Lane, RefLine, Rgb, XyLine, XyPlot};
use std::path::{Path, PathBuf};

/// Half the 95% chi-square(1) quantile: the cut line of a profile drawn as
/// `log L - log L_max` lies at minus this.
pub const HALF_CHI2_95: f64 = 0.5 * 3.841_458_820_694_124;

/// Profiles are drawn as `log L - log L_max`, clipped below at this value
/// (far from the maximum the profile only says "excluded").
pub const PROFILE_CLIP: f64 = -15.0;

/// Stations drawn per run timeline (three lanes each).
pub const TIMELINE_STATIONS: usize = 13;

/// One plot with its caption and file stem (relative to the output folder,
/// without extension).
#[derive(Debug, Clone)]
pub struct Figure<P> {
    /// Caption in report.html.
    pub caption: String,
    /// File stem, e.g. `plots/profile_tip_frontal`.
    pub stem: String,
    /// The plot.
    pub plot: P,
}

/// Every plot of a calibration.
#[derive(Debug, Clone, Default)]
pub struct Figures {
    /// Profile likelihoods: fitted thresholds, then nuisance parameters.
    pub profiles: Vec<Figure<XyPlot>>,
    /// One timeline per run.
    pub timelines: Vec<Figure<EventTimeline>>,
}

/// `(x, log L - log L_max)`, clipped below at [`PROFILE_CLIP`].
pub fn relative_profile(points: &[(f64, f64)], ll_max: f64) -> Vec<(f64, f64)> {
    points
        .iter()
        .map(|&(x, l)| (x, (l - ll_max).max(PROFILE_CLIP)))
        .collect()
}

/// The range of thresholds worth drawing in a profile given as
/// `(x, log L - log L_max)` ascending in `x`: where it is above
/// [`PROFILE_CLIP`], widened by half that width on each side (by 1% of
/// `|x|`, at least 1e-9, when that is a single point), within the
/// profile's span. `None` for an empty profile.
pub fn profile_window(rel: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (first, last) = (rel.first()?.0, rel.last()?.0);
    let above: Vec<f64> = rel
        .iter()
        .filter(|p| p.1 > PROFILE_CLIP)
        .map(|p| p.0)
        .collect();
    let (a, b) = match (above.first(), above.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return Some((first, last)),
    };
    let w = if b > a {
        0.5 * (b - a)
    } else {
        (0.01 * a.abs()).max(1e-9)
    };
    Some(((a - w).max(first), (b + w).min(last)))
}

/// A name usable in a file name: ASCII letters, digits, `-` and `_` kept,
/// anything else `_`.
pub fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn cut_line() -> RefLine {
    RefLine {
        label: "95% cut (-1.92)".into(),
        value: -HALF_CHI2_95,
    }
}

fn profile_plot(
    title: String,
    x_label: String,
    points: Vec<(f64, f64)>,
    marks: Vec<RefLine>,
) -> Result<XyPlot> {
    Ok(XyPlot::new(
        title,
        x_label,
        "log L - log L_max",
        vec![XyLine {
            name: "profile log-likelihood".into(),
            points,
        }],
        vec![cut_line()],
        marks,
    )?)
}

/// The plots of `cal`. `default` and `published`: the person's thresholds
/// and the published ones (marked on the threshold profiles); `tuned` and
/// `default_units`: the episodes per run and station at the tuned and
/// default thresholds ([`criteria::calibration::Trials::unit_episodes`]).
pub fn figures(
    cal: &Calibration,
    default: &Thresholds,
    published: &Thresholds,
    tuned: &[UnitEpisodes],
    default_units: &[UnitEpisodes],
) -> Result<Figures> {
    let mut out = Figures::default();
    for f in &cal.fitted {
        let pts: Vec<(f64, f64)> = f
            .profile
            .iter()
            .map(|p| (p.threshold, p.log_likelihood))
            .collect();
        let ll_max = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        if pts.len() < 2 || !ll_max.is_finite() {
            continue;
        }
        let name = f.mode.name();
        let rel = relative_profile(&pts, ll_max);
        let Some((a, b)) = profile_window(&rel) else {
            continue;
        };
        let shown: Vec<(f64, f64)> = rel
            .iter()
            .copied()
            .filter(|p| p.0 >= a && p.0 <= b)
            .collect();
        let shown = if shown.len() >= 2 { shown } else { rel };
        let (x0, x1) = (shown[0].0, shown[shown.len() - 1].0);
        let mut marks = Vec::new();
        let mut off = Vec::new();
        for (what, v) in [
            ("estimate", f.estimate),
            ("default", super::threshold_of(default, f.mode)),
            ("published", super::threshold_of(published, f.mode)),
        ] {
            let label = format!("{what} {v:.4}");
            if v >= x0 && v <= x1 {
                marks.push(RefLine { label, value: v });
            } else {
                off.push(label);
            }
        }
        let off = if off.is_empty() {
            String::new()
        } else {
            format!("; outside the plotted range: {}", off.join(", "))
        };
        out.profiles.push(Figure {
            caption: format!(
                "Profile likelihood of the {name} threshold (other fitted thresholds and the \
                 nuisance parameters re-maximised), where it is above {PROFILE_CLIP}; values \
                 below the 95% cut line are excluded{off}"
            ),
            stem: format!("plots/profile_{name}"),
            plot: profile_plot(
                format!("{name} threshold"),
                format!("{name} threshold (raw index)"),
                shown,
                marks,
            )?,
        });
    }
    for np in &cal.nuisance_profiles {
        if np.points.len() < 2 {
            continue;
        }
        let x_label = if np.unit.is_empty() {
            np.parameter.to_string()
        } else {
            format!("{} ({})", np.parameter, np.unit)
        };
        out.profiles.push(Figure {
            caption: format!(
                "Profile likelihood of {} at the estimated thresholds (thresholds held, the other \
                 nuisance parameters re-maximised)",
                np.parameter
            ),
            stem: format!("plots/profile_{}", np.parameter),
            plot: profile_plot(
                np.parameter.to_string(),
                x_label,
                relative_profile(&np.points, np.log_likelihood_max),
                vec![RefLine {
                    label: format!("estimate {:.4}", np.estimate),
                    value: np.estimate,
                }],
            )?,
        });
    }
    let mut runs: Vec<&str> = Vec::new();
    for u in tuned {
        if !runs.contains(&u.run.as_str()) {
            runs.push(&u.run);
        }
    }
    for run in runs {
        let mut lanes = Vec::new();
        let mut span = (f64::INFINITY, f64::NEG_INFINITY);
        let units = tuned
            .iter()
            .zip(default_units)
            .filter(|(u, _)| u.run == run);
        for (u, d) in units.take(TIMELINE_STATIONS) {
            span = (span.0.min(u.span.0), span.1.max(u.span.1));
            lanes.push(Lane {
                name: format!("{}: logged", u.station),
                times: u.events.iter().map(|e| e.0).collect(),
                colour: Rgb(0, 0, 0),
            });
            lanes.push(Lane {
                name: format!("{}: tuned", u.station),
                times: all_starts(u),
                colour: Rgb(31, 119, 180),
            });
            lanes.push(Lane {
                name: format!("{}: default", d.station),
                times: all_starts(d),
                colour: Rgb(214, 39, 40),
            });
        }
        if lanes.is_empty() || span.0.partial_cmp(&span.1) != Some(std::cmp::Ordering::Less) {
            continue;
        }
        out.timelines.push(Figure {
            caption: format!(
                "Run {run}: events logged (all kinds) and MII episode starts predicted with the \
                 tuned and the default thresholds (all modes), per station"
            ),
            stem: format!("plots/timeline_{}", file_safe(run)),
            plot: EventTimeline::new(format!("Run {run}"), span, lanes)?,
        });
    }
    Ok(out)
}

/// Episode starts of all four modes, ascending.
fn all_starts(u: &UnitEpisodes) -> Vec<f64> {
    let mut v: Vec<f64> = u.starts.iter().flatten().copied().collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Writes every figure as PNG and SVG under `root` (each atomically);
/// returns `(caption, SVG path)` of the profiles and of the timelines.
pub fn write_figures(figs: &Figures, root: &Path) -> Result<[Vec<(String, PathBuf)>; 2]> {
    std::fs::create_dir_all(root.join("plots"))
        .map_err(|e| crate::error::Error::io(root.join("plots"), e))?;
    let mut profiles = Vec::new();
    for f in &figs.profiles {
        f.plot.write_png_and_svg(&root.join(&f.stem))?;
        profiles.push((f.caption.clone(), root.join(format!("{}.svg", f.stem))));
    }
    let mut timelines = Vec::new();
    for f in &figs.timelines {
        f.plot.write_png_and_svg(&root.join(&f.stem))?;
        timelines.push((f.caption.clone(), root.join(format!("{}.svg", f.stem))));
    }
    Ok([profiles, timelines])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn profiles_are_relative_and_clipped() {
        let p = relative_profile(&[(0.1, -120.0), (0.2, -101.0), (0.3, -100.0)], -100.0);
        assert_relative_eq!(p[0].1, PROFILE_CLIP, epsilon = 1e-12);
        assert_relative_eq!(p[1].1, -1.0, epsilon = 1e-12);
        assert_relative_eq!(p[2].1, 0.0, epsilon = 1e-12);
        assert_relative_eq!(HALF_CHI2_95, 1.920_729_410_347_062, epsilon = 1e-12);
        assert_eq!(file_safe("run 01/a.b"), "run_01_a_b");
    }

    #[test]
    fn the_window_holds_the_unclipped_part_with_margins() {
        // Above the clip from 0.4 to 0.6: widened by 0.1 each side.
        let rel: Vec<(f64, f64)> = (0..=10)
            .map(|i| {
                let x = 0.1 * i as f64;
                (
                    x,
                    if (0.35..0.65).contains(&x) {
                        -1.0
                    } else {
                        -20.0
                    },
                )
            })
            .collect();
        let (a, b) = profile_window(&rel).unwrap();
        assert_relative_eq!(a, 0.3, epsilon = 1e-12);
        assert_relative_eq!(b, 0.7, epsilon = 1e-12);
        // A single point above the clip: 1% of its value each side; never
        // beyond the profile's span.
        let (a, b) = profile_window(&[(1.0, -20.0), (2.0, 0.0), (3.0, -20.0)]).unwrap();
        assert_relative_eq!(a, 1.98, epsilon = 1e-12);
        assert_relative_eq!(b, 2.02, epsilon = 1e-12);
        let (a, b) = profile_window(&[(1.0, 0.0), (3.0, -20.0)]).unwrap();
        assert_relative_eq!(a, 1.0, epsilon = 1e-12);
        assert_relative_eq!(b, 1.01, epsilon = 1e-12);
        assert_eq!(profile_window(&[]), None);
    }
}
