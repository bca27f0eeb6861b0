//! MII indices, footprints, event counting, spectral MII rates, seakeeping
//! criteria and operability.
//!
//! The pipeline, per deck station:
//!
//! 1. A postural model gives the deck's [`indices::Reaction`] on the person
//!    at the station point A (MO axes). [`indices::Indices::compute`] turns it
//!    into the four standard MII indices, the centre of pressure and, with a
//!    [`footprint::Footprint`], its signed margin; lift-off (`Fz <= 0`) is a
//!    flag, never a division.
//! 2. Time domain: an [`events::EventDetector`] fed sample by sample with
//!    [`thresholds::Thresholds`] finds MII events per mode and the total
//!    stream; [`events::EventLog`] gives counts and rates per minute with exact
//!    95% Poisson intervals.
//! 3. Spectral: the same conditions as linear functionals of the reaction,
//!    Rice rates from spectral moments ([`rate::spectral_mii_rates`]), exact
//!    edge-by-edge outcrossing for polygons, closed-form limiting `Hs`.
//! 4. Per case statistics meet a [`sets::CriteriaSet`] (STANAG 4154-style,
//!    NORDFORSK 1987, user files; [`msi`] for motion sickness, [`slamming`]
//!    for slamming and deck wetness), and
//!    [`operability`] turns verdicts over sea states into limiting sea states,
//!    PTO and an operability index.
//!
//! ```
//! use criteria::events::{EventConfig, EventDetector, ModeSample, Mode};
//! use criteria::footprint::Footprint;
//! use criteria::indices::{IndexScale, Indices, Reaction};
//! use criteria::thresholds::Thresholds;
//! use shipmotion::frames::MoVec;
//!
//! let stance = Footprint::rectangle(0.15, 0.23)?; // half length x, half width y (m)
//! let scale = IndexScale::over_height(0.9)?; // Graham convention: l/h thresholds
//! let cfg = EventConfig { thresholds: Thresholds::graham(), ..EventConfig::default() };
//! let mut det = EventDetector::new(cfg)?;
//! for i in 0..=600 {
//!     let t = i as f64 * 0.1;
//!     // A person of 78 kg swaying sideways: Fy and the moment Mx = -0.9 Fy.
//!     let fy = 250.0 * (0.6 * t).sin();
//!     let r = Reaction::new(MoVec::new(0.0, fy, 765.0), MoVec::new(-0.9 * fy, 0.0, 0.0));
//!     let ix = Indices::compute(&r, scale, Some(&stance))?;
//!     det.push(t, &ModeSample::from_indices(&ix, false))?;
//! }
//! let log = det.finish()?;
//! // |Mx|/(Fz h) peaks at 250/765 = 0.33 > 0.25: tip events, two per period.
//! assert!(log.count(Mode::TipFrontal) >= 10);
//! let rate = log.rate(Mode::TipFrontal);
//! assert!(rate.ci95_low <= rate.per_min && rate.per_min <= rate.ci95_high);
//! # Ok::<(), criteria::Error>(())
//! ```

pub mod calibration;
pub mod error;
pub mod events;
pub mod footprint;
pub mod indices;
pub mod msi;
pub mod operability;
pub mod rate;
pub mod sets;
pub mod slamming;
pub mod special;
pub mod thresholds;

pub use error::{Error, Result};
