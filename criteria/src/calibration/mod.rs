//! Calibration of MII thresholds against sea-trial observations.
//!
//! Input per run and observed station: the four MII index series as
//! functions of time (whatever model produced them: the fit only sees the
//! arrays, [`StationIndices`]), and the events the observers logged
//! ([`observed`]: time, station, kind in `slide`, `tip_frontal`,
//! `tip_sagittal`, `yaw` or `unknown`).
//!
//! ## Model
//!
//! For thresholds `theta`, the model's MII episodes of mode `m` at a station
//! start at `s_k(theta)`: the upcrossings of `|index_m| > theta_m`, with the
//! event detector's semantics ([`episodes`]; no merging, `min_gap = 0`).
//! The observers' log at that station is a marked inhomogeneous Poisson
//! process:
//!
//! * each episode is logged with probability `p` (detection), at
//!   `s_k + e`, `e ~ N(0, sigma^2)` (timing spread `sigma`, s);
//! * a logged episode carries its mode with probability `q`, else `unknown`;
//! * false events (things logged that were not MIIs) arrive at rate
//!   `lambda_0` per station, uniformly in time; each carries `unknown` with
//!   probability `1 - q`, else one of the four modes with equal chance.
//!
//! So the intensity of events labelled `m` is
//! `q (p sum_{k in E_m} phi_sigma(t - s_k) + lambda_0 / 4)` and that of
//! `unknown` events `(1 - q) (p sum_{k in E_all} phi_sigma(t - s_k) + lambda_0)`
//! (labelled events go to their mode's episodes, `unknown` ones to the union
//! of the four modes' episodes). The log-likelihood is
//! `log L = sum_i log lambda_{c_i}(t_i) - sum_c int lambda_c dt`; the
//! integrals over the record `[t_0, t_1]` add up to
//! `p sum_k [Phi((t_1 - s_k)/sigma) - Phi((t_0 - s_k)/sigma)] + lambda_0 (t_1 - t_0)`
//! whatever `q`, so `q` separates: `q_hat = n_labelled / n` in closed form,
//! and the rest is `sum_i log(p a_i + lambda_0 b_i) - p A - lambda_0 T`
//! (`b_i = 1/4` labelled, 1 unknown). With every event labelled this is the
//! intensity `p sum_k N(t - s_k; 0, sigma^2) + lambda_0 / 4` per mode.
//!
//! ## Fit ([`Trials::calibrate`])
//!
//! * For fixed episodes the log-likelihood is concave in `(p, lambda_0)`:
//!   projected Newton with `p in [0, 1]`, `lambda_0 >= 0`; `sigma` by a log
//!   grid over `[0.01, 30]` s refined by golden section.
//! * Episode starts jump with `theta` (an episode appears when the level
//!   drops below a peak), so each fitted threshold is profiled on a grid, in
//!   two stages. Coarse: 100 points from 5% of the largest `|index|` seen to
//!   that largest value (at which no episode is left); each fitted threshold
//!   scanned in turn, then its profile with the others held. Refined: inside
//!   the coarse interval widened by two coarse steps, one candidate between
//!   each two consecutive levels at which some series' episode set changes
//!   (the bottoms and tops of its rising runs), wide gaps cut into 100ths of
//!   the window (crossing times still move inside a gap, which matters when
//!   `sigma` is small); the window is widened and the stage redone when the
//!   estimate or the interval reaches its edge. In the refined profiles the
//!   other fitted thresholds are re-chosen at every point (within 12 grid
//!   steps of their estimate, at the current nuisance values) and the
//!   nuisance parameters re-maximised; if a profile finds a higher maximum,
//!   the estimate moves there and the profiles are redone.
//! * 95% profile-likelihood intervals: the grid points with
//!   `2 (log L_max - log L) < 3.84`; the interval runs from the lower edge
//!   of the lowest such candidate's gap to the upper edge of the highest's.
//!   When the set reaches the top of the grid (no episode predicted), the
//!   data only bound the threshold from below: a one-sided bound.
//! * Nuisance parameters (`p`, `sigma`, `lambda_0` reported per minute, `q`)
//!   with 95% profile-likelihood intervals **at the estimated thresholds**
//!   (the other nuisance parameters re-maximised, the thresholds held: the
//!   intervals do not include the thresholds' uncertainty).
//! * Goodness of fit ([`GoodnessOfFit`]): observed against expected counts
//!   per run, station and kind, with the Poisson deviance.
//! * An empty event log is valid data: no event anywhere means no MII was
//!   seen; with `p` free any threshold fits (`p -> 0`), so the result is the
//!   threshold above which no episode is predicted, with a one-sided 95%
//!   lower bound computed at `p = 1` (the expected count of episodes there
//!   is `1.92`, the likelihood-ratio bound for zero events); `p` and `sigma`
//!   are then not estimable and `lambda_0 = 0` with its one-sided bound.

pub mod episodes;
pub mod fit;
mod likelihood;
pub mod observed;

pub use episodes::Crossings;
pub use fit::{
    Calibration, CalibrationSpec, CountRow, GoodnessOfFit, Interval, NuisanceProfile, ProfilePoint,
    StationIndices, ThresholdFit, TrialRun, Trials, UnitEpisodes, widen_for_index_error,
};
pub use observed::{EVENTS_HEADER, EventKind, INDEX_MODES, ObservedEvent, parse_events};
