//! INTFRC: the directed element (link) between two models.
//!
//! A massless member between two attachment points `p1` (on the first model,
//! the person) and `p2` (on the second, the load), with velocities `v1`,
//! `v2` (IN). With `d = p2 - p1`, length `L = |d|`, unit direction `u = d / L`,
//! extension `e = L - L0` (rest length `L0`) and extension rate
//! `e' = u . (v2 - v1)`, the axial force (tension positive) is
//!
//! ```text
//! T = k_t e + c_t e'   when e >= 0 (stretched)
//! T = k_c e + c_c e'   when e <  0 (compressed)
//! ```
//!
//! then shaped by the mode:
//!
//! * `Both`: `T` as is;
//! * `Tension` (a rope): `max(T, 0)` while stretched, 0 otherwise: the rope
//!   goes slack and never pushes, and its damper never pulls the ends
//!   together through a slack rope;
//! * `Compression` (a push pole): `min(T, 0)` while compressed, 0 otherwise:
//!   the pole lets go and never pulls;
//! * `None`: no force (loss of contact; the seed's "maximum tension 0").
//!
//! and finally limited to `|T| <= force_limit`. The force on the first model
//! is `+T u` and on the second `-T u` (equal and opposite; a tensioned link
//! pulls its ends together). A link shorter than `1e-9` m has no direction
//! and transmits no force.

use crate::error::{Error, Result};
use crate::models::stepper::Attachment;
use shipmotion::frames::InVec;

/// What the link can transmit.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum LinkMode {
    /// Tension and compression (a bar).
    #[default]
    Both,
    /// Tension only (a rope or cable).
    Tension,
    /// Compression only (an unattached push pole).
    Compression,
    /// Nothing (loss of contact; uncoupled models).
    None,
}

/// Parameters of a link (plain data; validated by [`Link::new`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LinkConfig {
    /// Axial stiffness when stretched, N/m (>= 0). Default 5000.
    pub stiffness_tension: f64,
    /// Axial damping when stretched, N s/m (>= 0). Default 100.
    pub damping_tension: f64,
    /// Axial stiffness when compressed, N/m (>= 0). Default 5000.
    pub stiffness_compression: f64,
    /// Axial damping when compressed, N s/m (>= 0). Default 100.
    pub damping_compression: f64,
    /// Rest length, m (>= 0); `None`: the distance between the attachment
    /// points at the start of the run (the link starts unloaded). Default
    /// `None`.
    pub rest_length: Option<f64>,
    /// What the link transmits. Default [`LinkMode::Both`].
    pub mode: LinkMode,
    /// Largest axial force magnitude, N (>= 0; 0 uncouples the models).
    /// Default unlimited.
    pub force_limit: f64,
}

impl Default for LinkConfig {
    fn default() -> Self {
        Self {
            stiffness_tension: 5000.0,
            damping_tension: 100.0,
            stiffness_compression: 5000.0,
            damping_compression: 100.0,
            rest_length: None,
            mode: LinkMode::Both,
            force_limit: f64::INFINITY,
        }
    }
}

/// Whether the link transmits force and how.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum LinkRegime {
    /// No force (slack rope, released pole, mode none, degenerate length).
    Released,
    /// Transmitting force below its limit.
    Engaged,
    /// Held at its force limit.
    Limited,
}

/// The link's state and force at one instant.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LinkForce {
    /// Axial force, N (tension positive).
    pub tension: f64,
    /// Unit vector from the first to the second attachment point, IN (zero
    /// for a degenerate link).
    pub direction: InVec,
    /// Distance between the attachment points, m.
    pub length: f64,
    /// Extension `L - L0`, m.
    pub extension: f64,
    /// Extension rate, m/s.
    pub extension_rate: f64,
    /// Whether it transmits force.
    pub regime: LinkRegime,
}

impl LinkForce {
    /// Force of the link on the first model (the person), IN, N.
    pub fn on_first(&self) -> InVec {
        self.direction * self.tension
    }
    /// Force of the link on the second model (the load), IN, N.
    pub fn on_second(&self) -> InVec {
        self.direction * (-self.tension)
    }
}

/// A validated link with its rest length resolved.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Link {
    cfg: LinkConfig,
    rest_length: f64,
}

fn non_negative(v: f64, field: &str, unit: &str) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::model(
            field,
            format!("{v} {unit}; expected a non-negative finite value"),
        ))
    }
}

impl Link {
    /// A validated link; `initial_length` (m) is the distance between the
    /// attachment points at the start, used when `rest_length` is `None`.
    /// `field` prefixes names in error messages (e.g. `link`).
    pub fn new(cfg: &LinkConfig, initial_length: f64, field: &str) -> Result<Self> {
        let f = |s: &str| format!("{field}.{s}");
        non_negative(cfg.stiffness_tension, &f("stiffness_tension"), "N/m")?;
        non_negative(cfg.damping_tension, &f("damping_tension"), "N s/m")?;
        non_negative(
            cfg.stiffness_compression,
            &f("stiffness_compression"),
            "N/m",
        )?;
        non_negative(cfg.damping_compression, &f("damping_compression"), "N s/m")?;
        if cfg.force_limit.is_nan() || cfg.force_limit < 0.0 {
            return Err(Error::model(
                f("force_limit"),
                format!(
                    "{} N; expected a non-negative value (inf for none)",
                    cfg.force_limit
                ),
            ));
        }
        let rest_length = match cfg.rest_length {
            Some(l) => {
                non_negative(l, &f("rest_length"), "m")?;
                l
            }
            None => {
                non_negative(initial_length, &f("rest_length"), "m (initial distance)")?;
                initial_length
            }
        };
        Ok(Self {
            cfg: *cfg,
            rest_length,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &LinkConfig {
        &self.cfg
    }

    /// The rest length, m.
    pub fn rest_length(&self) -> f64 {
        self.rest_length
    }

    /// The link force between attachment points `a1` (first model) and `a2`
    /// (second model).
    #[inline]
    pub fn force(&self, a1: &Attachment, a2: &Attachment) -> LinkForce {
        let d = a2.position - a1.position;
        let length = d.norm();
        let extension = length - self.rest_length;
        if length < 1e-9 {
            return LinkForce {
                tension: 0.0,
                direction: InVec::zeros(),
                length,
                extension,
                extension_rate: 0.0,
                regime: LinkRegime::Released,
            };
        }
        let u = d * (1.0 / length);
        let rate = u.dot(&(a2.velocity - a1.velocity));
        let c = &self.cfg;
        let raw = if extension >= 0.0 {
            c.stiffness_tension * extension + c.damping_tension * rate
        } else {
            c.stiffness_compression * extension + c.damping_compression * rate
        };
        let shaped = match c.mode {
            LinkMode::Both => raw,
            LinkMode::Tension if extension > 0.0 => raw.max(0.0),
            LinkMode::Compression if extension < 0.0 => raw.min(0.0),
            _ => 0.0,
        };
        let tension = shaped.clamp(-c.force_limit, c.force_limit);
        let regime =
            if (tension == 0.0 && !matches!(c.mode, LinkMode::Both)) || c.force_limit == 0.0 {
                LinkRegime::Released
            } else if shaped.abs() > c.force_limit {
                LinkRegime::Limited
            } else {
                LinkRegime::Engaged
            };
        LinkForce {
            tension,
            direction: u,
            length,
            extension,
            extension_rate: rate,
            regime,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn at(x: f64, vx: f64) -> Attachment {
        Attachment {
            position: InVec::new(x, 0.0, 0.0),
            velocity: InVec::new(vx, 0.0, 0.0),
        }
    }

    fn link(mode: LinkMode) -> Link {
        let cfg = LinkConfig {
            stiffness_tension: 1000.0,
            damping_tension: 10.0,
            stiffness_compression: 3000.0,
            damping_compression: 30.0,
            rest_length: Some(1.0),
            mode,
            force_limit: f64::INFINITY,
        };
        Link::new(&cfg, 0.0, "link").unwrap()
    }

    #[test]
    fn separate_tension_and_compression_laws() {
        let l = link(LinkMode::Both);
        let f = l.force(&at(0.0, 0.0), &at(1.1, 0.5));
        assert_relative_eq!(f.tension, 1000.0 * 0.1 + 10.0 * 0.5, epsilon = 1e-9);
        let f = l.force(&at(0.0, 0.0), &at(0.9, -0.5));
        assert_relative_eq!(f.tension, 3000.0 * -0.1 + 30.0 * -0.5, epsilon = 1e-9);
        // Equal and opposite, pulling the ends together under tension.
        let f = l.force(&at(0.0, 0.0), &at(1.2, 0.0));
        assert!(f.on_first().x() > 0.0 && f.on_second().x() < 0.0);
        assert_relative_eq!((f.on_first() + f.on_second()).norm(), 0.0);
    }

    #[test]
    fn rope_goes_slack_and_never_pushes() {
        let l = link(LinkMode::Tension);
        assert_relative_eq!(l.force(&at(0.0, 0.0), &at(0.8, 0.0)).tension, 0.0);
        assert_eq!(
            l.force(&at(0.0, 0.0), &at(0.8, 0.0)).regime,
            LinkRegime::Released
        );
        // Stretched but closing fast: the damper may not pull through zero.
        assert_relative_eq!(l.force(&at(0.0, 0.0), &at(1.01, -5.0)).tension, 0.0);
        assert!(l.force(&at(0.0, 0.0), &at(1.1, 0.0)).tension > 0.0);
    }

    #[test]
    fn pole_lets_go_and_never_pulls() {
        let l = link(LinkMode::Compression);
        assert_relative_eq!(l.force(&at(0.0, 0.0), &at(1.2, 0.0)).tension, 0.0);
        assert!(l.force(&at(0.0, 0.0), &at(0.8, 0.0)).tension < 0.0);
        assert_relative_eq!(l.force(&at(0.0, 0.0), &at(0.99, 5.0)).tension, 0.0);
    }

    #[test]
    fn force_limit_holds() {
        let cfg = LinkConfig {
            force_limit: 50.0,
            rest_length: Some(1.0),
            ..Default::default()
        };
        let l = Link::new(&cfg, 0.0, "link").unwrap();
        let f = l.force(&at(0.0, 0.0), &at(3.0, 0.0));
        assert_relative_eq!(f.tension, 50.0);
        assert_eq!(f.regime, LinkRegime::Limited);
        let f = l.force(&at(0.0, 0.0), &at(-2.0, 0.0));
        assert_relative_eq!(f.tension.abs(), 50.0);
        let none = Link::new(
            &LinkConfig {
                mode: LinkMode::None,
                ..cfg
            },
            0.0,
            "link",
        )
        .unwrap();
        assert_relative_eq!(none.force(&at(0.0, 0.0), &at(3.0, 0.0)).tension, 0.0);
    }

    #[test]
    fn rest_length_defaults_to_the_initial_distance() {
        let l = Link::new(&LinkConfig::default(), 2.5, "link").unwrap();
        assert_relative_eq!(l.rest_length(), 2.5);
        assert_relative_eq!(l.force(&at(0.0, 0.0), &at(2.5, 0.0)).tension, 0.0);
    }

    #[test]
    fn bad_inputs_name_fields() {
        let e = Link::new(
            &LinkConfig {
                stiffness_tension: -1.0,
                ..Default::default()
            },
            1.0,
            "link",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("link.stiffness_tension"), "{e}");
        let e = Link::new(
            &LinkConfig {
                force_limit: f64::NAN,
                ..Default::default()
            },
            1.0,
            "link",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("link.force_limit"), "{e}");
    }
}
