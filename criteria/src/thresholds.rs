//! MII thresholds: the index levels above which an MII is counted.
//!
//! One threshold per ratio index of [`crate::indices`]; they must be given in
//! the same convention as the indices (see [`crate::indices::IndexScale`]):
//! metres for raw moment indices, `l/h` for the Graham convention. The slide
//! threshold is a friction coefficient either way.
//!
//! Presets (Graham's MII model, **recalled, to confirm**):
//! friction `mu_f = 0.7`; half stance width over CG height `l/h = 0.25`
//! (lateral, i.e. `tip_frontal`); half stance length over height `0.17`
//! (longitudinal, `tip_sagittal`). Graham has no yaw criterion; the preset's
//! yaw threshold is *derived here*, not published: two point feet at `+-l`
//! resist a yaw moment by friction up to `mu Fz l`, so `abs(Mz)/Fz > mu l`
//! (`0.7 * 0.25 = 0.175` over height). The seed (3.4.1) only says "a threshold
//! corresponding to the effective stance diameter". Treat it as a placeholder to
//! confirm, and override it in the case file.

use crate::error::{Result, positive};
use crate::indices::IndexScale;
use serde::{Deserialize, Serialize};

/// Friction coefficient of Graham's preset (recalled, to confirm).
pub const GRAHAM_MU: f64 = 0.7;
/// Half stance width over CG height, lateral tipping (recalled, to confirm).
pub const GRAHAM_LATERAL_L_OVER_H: f64 = 0.25;
/// Half stance length over CG height, longitudinal tipping (recalled, to confirm).
pub const GRAHAM_LONGITUDINAL_L_OVER_H: f64 = 0.17;
/// Graham's default CG height of a standing person (m; recalled, to confirm).
pub const GRAHAM_HEIGHT: f64 = 0.91;

/// Thresholds of the four ratio indices. Fields are public plain data (the
/// case file's `thresholds = { slide, tip_frontal, tip_sagittal, yaw }`);
/// [`Thresholds::validate`] (called by every consumer in this crate) requires
/// each to be positive and finite.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thresholds {
    /// Sliding: friction coefficient `mu` (dimensionless).
    pub slide: f64,
    /// Frontal-plane tipping (`abs(Mx)/Fz`): half stance width (m), or `l/h`.
    pub tip_frontal: f64,
    /// Sagittal-plane tipping (`abs(My)/Fz`): half stance length (m), or `l/h`.
    pub tip_sagittal: f64,
    /// Yawing (`abs(Mz)/Fz`): yaw moment capacity per unit normal force (m), or over `h`.
    pub yaw: f64,
}

impl Default for Thresholds {
    /// Graham's preset in the over-height convention ([`Thresholds::graham`]).
    fn default() -> Self {
        Self::graham()
    }
}

impl Thresholds {
    /// Validated thresholds (each positive and finite).
    pub fn new(slide: f64, tip_frontal: f64, tip_sagittal: f64, yaw: f64) -> Result<Self> {
        let t = Self {
            slide,
            tip_frontal,
            tip_sagittal,
            yaw,
        };
        t.validate()?;
        Ok(t)
    }

    /// `Err` naming the first threshold that is not positive and finite.
    pub fn validate(&self) -> Result<()> {
        positive("thresholds.slide", self.slide)?;
        positive("thresholds.tip_frontal", self.tip_frontal)?;
        positive("thresholds.tip_sagittal", self.tip_sagittal)?;
        positive("thresholds.yaw", self.yaw)?;
        Ok(())
    }

    /// Graham's recalled defaults in the over-height convention (use with
    /// [`IndexScale::over_height`]): slide 0.7, tip_frontal 0.25, tip_sagittal
    /// 0.17, yaw 0.175 (derived, see the module docs). To confirm.
    pub const fn graham() -> Self {
        Self {
            slide: GRAHAM_MU,
            tip_frontal: GRAHAM_LATERAL_L_OVER_H,
            tip_sagittal: GRAHAM_LONGITUDINAL_L_OVER_H,
            yaw: GRAHAM_MU * GRAHAM_LATERAL_L_OVER_H,
        }
    }

    /// From a stance: friction `mu`, half width and half length (m), for
    /// indices in the given `scale` (divides the lengths by `h` when the
    /// scale is over a height). Yaw threshold: the friction couple `mu * half_width`.
    pub fn from_stance(
        mu: f64,
        half_width: f64,
        half_length: f64,
        scale: IndexScale,
    ) -> Result<Self> {
        positive("mu", mu)?;
        positive("half_width", half_width)?;
        positive("half_length", half_length)?;
        let k = scale.factor();
        Self::new(mu, half_width * k, half_length * k, mu * half_width * k)
    }

    /// The same thresholds converted from one index scale to another (e.g.
    /// Graham's `l/h` values to metres for raw indices: pass
    /// `from = over_height(h)`, `to = raw()`). The slide threshold is unchanged.
    pub fn rescaled(&self, from: IndexScale, to: IndexScale) -> Result<Self> {
        let k = to.factor() / from.factor();
        Self::new(
            self.slide,
            self.tip_frontal * k,
            self.tip_sagittal * k,
            self.yaw * k,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn graham_preset_and_conversions() {
        let g = Thresholds::graham();
        g.validate().unwrap();
        assert_relative_eq!(g.slide, 0.7);
        assert_relative_eq!(g.tip_frontal, 0.25);
        assert_relative_eq!(g.tip_sagittal, 0.17);
        assert_relative_eq!(g.yaw, 0.175, epsilon = 1e-15);
        let h = IndexScale::over_height(GRAHAM_HEIGHT).unwrap();
        let raw = g.rescaled(h, IndexScale::raw()).unwrap();
        assert_relative_eq!(raw.tip_frontal, 0.25 * 0.91, epsilon = 1e-15);
        assert_relative_eq!(raw.slide, 0.7);
        // Back again.
        let back = raw.rescaled(IndexScale::raw(), h).unwrap();
        assert_relative_eq!(back.tip_sagittal, 0.17, epsilon = 1e-15);
        // The stance form reproduces the preset.
        let s = Thresholds::from_stance(0.7, 0.25 * 0.91, 0.17 * 0.91, h).unwrap();
        assert_relative_eq!(s.tip_frontal, g.tip_frontal, epsilon = 1e-15);
        assert_relative_eq!(s.yaw, g.yaw, epsilon = 1e-15);
    }

    #[test]
    fn bad_thresholds_are_named() {
        let e = Thresholds::new(0.7, 0.0, 0.17, 0.1).unwrap_err();
        assert!(e.to_string().contains("thresholds.tip_frontal"), "{e}");
        let e = Thresholds::new(f64::NAN, 0.2, 0.17, 0.1).unwrap_err();
        assert!(e.to_string().contains("thresholds.slide"), "{e}");
        let e = Thresholds::new(0.7, 0.2, 0.17, f64::INFINITY).unwrap_err();
        assert!(e.to_string().contains("thresholds.yaw"), "{e}");
        // Serde rejects unknown fields (a misspelt key in a case file).
        let bad: std::result::Result<Thresholds, _> =
            toml::from_str("slide = 0.7\ntip_frontl = 0.2\ntip_sagittal = 0.1\nyaw = 0.1");
        assert!(bad.is_err());
    }
}
