//! The study's verdict rules: the criteria set (`[criteria]`, with extra
//! criteria and the MII rate limit) and the operability weights per speed
//! and heading (`[operability]`).

use super::raw::{RawCriteria, RawOperability};
use crate::error::{Error, Result};
use crate::spec::Defaults;
use criteria::sets::{
    CriteriaSet, CriterionSpec, Limit, LocationSpec, Quantity, ShipContext, Unit,
};
use std::path::Path;

fn cfg(path: &Path, message: impl Into<String>) -> Error {
    Error::config(path, message)
}

/// The criteria of a study and its MII rate limit per minute.
pub fn resolve_criteria(
    crit: Option<&RawCriteria>,
    lpp: Option<f64>,
    path: &Path,
    base: &Path,
    defaults: &mut Defaults,
) -> Result<(CriteriaSet, f64)> {
    let set_name = defaults.or(
        crit.and_then(|c| c.set.clone()),
        "criteria.set",
        "stanag4154".to_string(),
    );
    let mut criteria = CriteriaSet::load(&set_name, Some(base))
        .map_err(|e| cfg(path, format!("criteria.set: {e}")))?;
    if let Some(c) = crit
        && !c.extra.is_empty()
    {
        let origin = path.display().to_string();
        let mut extra = Vec::new();
        for (i, v) in c.extra.iter().enumerate() {
            let spec: CriterionSpec = v
                .clone()
                .try_into()
                .map_err(|e| cfg(path, format!("criteria.extra[{i}]: {e}")))?;
            extra.push(spec.resolve(
                &origin,
                &format!("criteria.extra[{i}]"),
                "study file",
                false,
            )?);
        }
        criteria = criteria.with_extra(extra)?;
    }
    criteria
        .check_context(&ShipContext { length_m: lpp })
        .map_err(|e| cfg(path, format!("criteria: {e} (set ship.lpp)")))?;
    // `mii_per_min` sets the limit of the set's MII-rate criteria (adding
    // one at every station when the set has none); absent, the set's own.
    let given = crit.and_then(|c| c.mii_per_min);
    if let Some(v) = given {
        if !(v.is_finite() && v > 0.0) {
            return Err(cfg(
                path,
                format!("criteria.mii_per_min = {v}: expected > 0 per minute"),
            ));
        }
        let mut any = false;
        for c in criteria.criteria.iter_mut() {
            if c.quantity == Quantity::MiiRate {
                any = true;
                c.limit = Limit::Value(match c.unit {
                    Unit::PerHour => v * 60.0,
                    _ => v,
                });
                c.source = format!("study file: criteria.mii_per_min ({})", c.source);
            }
        }
        if !any {
            let spec = CriterionSpec {
                name: "mii_rate".into(),
                quantity: "mii_rate".into(),
                location: LocationSpec::One("any".into()),
                statistic: "rate".into(),
                limit: Some(v),
                limit_by_length_m: None,
                unit: "per_min".into(),
                source: Some("study file: criteria.mii_per_min".into()),
                confirmed: Some(true),
                note: None,
                model: None,
                needs: None,
                threshold_velocity_coefficient: None,
            };
            let origin = path.display().to_string();
            let c = spec.resolve(&origin, "criteria.mii_per_min", "study file", true)?;
            criteria = criteria.with_extra(vec![c])?;
        }
    }
    let limit = criteria
        .criteria
        .iter()
        .find(|c| c.quantity == Quantity::MiiRate)
        .and_then(|c| {
            c.limit
                .at(lpp)
                .map(|l| if c.unit == Unit::PerHour { l / 60.0 } else { l })
        });
    if given.is_none() {
        defaults.note(
            "criteria.mii_per_min",
            limit.map_or("none (the set has no MII criterion)".to_string(), |l| {
                format!("{l} (the set's)")
            }),
        );
    }
    Ok((criteria, limit.unwrap_or(f64::INFINITY)))
}

/// Normalised weights of `n` values (`None`: uniform), `field` naming them.
fn weights(w: Option<&Vec<f64>>, n: usize, field: &str, path: &Path) -> Result<Vec<f64>> {
    let w = w.cloned().unwrap_or_else(|| vec![1.0; n]);
    if w.len() != n {
        return Err(cfg(
            path,
            format!("operability.{field}: {} weights for {n} values", w.len()),
        ));
    }
    if w.iter().any(|x| !x.is_finite() || *x < 0.0) {
        return Err(cfg(
            path,
            format!("operability.{field}: weights must be finite and >= 0"),
        ));
    }
    let s: f64 = w.iter().sum();
    if s <= 0.0 {
        return Err(cfg(
            path,
            format!("operability.{field}: weights sum to zero"),
        ));
    }
    Ok(w.iter().map(|x| x / s).collect())
}

/// The operability weights per speed and per heading (normalised).
pub fn resolve_weights(
    op: Option<&RawOperability>,
    n_speeds: usize,
    n_headings: usize,
    path: &Path,
) -> Result<(Vec<f64>, Vec<f64>)> {
    Ok((
        weights(
            op.and_then(|o| o.speed_weights.as_ref()),
            n_speeds,
            "speed_weights",
            path,
        )?,
        weights(
            op.and_then(|o| o.heading_weights.as_ref()),
            n_headings,
            "heading_weights",
            path,
        )?,
    ))
}
