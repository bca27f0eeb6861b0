//! Ikeda's roll damping linearised at the roll amplitude of a sea state, by
//! iteration: roll RAO with the damping at amplitude `phi_a` -> roll
//! standard deviation in the (long-crested) wave spectrum -> equivalent
//! amplitude -> damping, until the amplitude reproduces itself.
//!
//! # Equivalent amplitude
//!
//! Ikeda's components are regular-motion linearisations: a quadratic moment
//! `K dphi/dt |dphi/dt|` at `phi = phi_a cos w t` dissipates per cycle what
//! `B = 8/(3 pi) K w phi_a` does ([`super::ikeda`]). For a Gaussian
//! irregular roll the stochastic (least-squares) linearisation of the same
//! moment is `B = sqrt(8/pi) K sigma_rate` (`sigma_rate` the standard
//! deviation of the roll rate). The two are equal when
//! `w phi_a = (3 pi/8) sqrt(8/pi) sigma_rate = sqrt(9 pi/8) sigma_rate`;
//! at the mean roll frequency `w = sigma_rate/sigma_roll` that is
//!
//! ```text
//! phi_a = sqrt(9 pi / 8) sigma_roll = 1.880 sigma_roll
//! ```
//!
//! ([`EQUIVALENT_AMPLITUDE_FACTOR`]), the amplitude at which Ikeda's
//! formulas are then evaluated at every encounter frequency. For the
//! purely quadratic parts (eddy, keels at large amplitude) this is the
//! stochastic linearisation at the mean roll frequency; friction (laminar,
//! nearly amplitude-independent), lift (linear) and the amplitude dependence
//! of the keels' drag and pressure coefficients are taken at the same
//! amplitude, an approximation.
//!
//! # Spectral integrals
//!
//! With `S(w)` the wave spectrum (one-sided, m^2 s/rad, wave frequency) and
//! `X4(w)` the roll per unit wave amplitude at heading `mu` and speed `U`,
//!
//! ```text
//! sigma_roll^2 = int |X4(w)|^2 S(w) dw,   sigma_rate^2 = int we(w)^2 |X4(w)|^2 S(w) dw
//! ```
//!
//! by the trapezoidal rule on the caller's wave-frequency grid: the
//! encounter-frequency integrals `int |X4|^2 S_e(we) dwe` with the
//! encounter spectrum `S_e = S / |dwe/dw|` (the Jacobian), written in the
//! wave frequency (a change of variable, exact also in following seas where
//! several wave frequencies meet one encounter frequency).
//!
//! # Iteration
//!
//! `phi <- sqrt(phi T(phi))` with `T(phi) = 1.880 sigma_roll(phi)` (the
//! geometric mean of the amplitude and its image: when the viscous damping
//! dominates `T ~ 1/phi` and the plain iteration `phi <- T(phi)` would
//! oscillate for ever), until `|T(phi)/phi - 1| <= tolerance`; an error when
//! that does not happen within the iteration limit, when the amplitude goes
//! above 90 deg, or when the spectrum is zero on the grid. A sea that gives
//! no roll at the heading (head and following seas) is reported as
//! [`LinearisationMethod::NoRoll`].

use super::ikeda::IkedaComponents;
use super::stf::{Conditions, RollDampingModel, StripModel};
use crate::error::{Error, Result};
use crate::rao::Complex64;
use nalgebra::Matrix6;

/// `sqrt(9 pi / 8)`: the equivalent regular roll amplitude per standard
/// deviation of roll (module docs).
pub const EQUIVALENT_AMPLITUDE_FACTOR: f64 = 1.879_971_205_973_250_3;

/// Options of the iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationOptions {
    /// Relative change of the amplitude at convergence.
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Starting amplitude, rad.
    pub initial_amplitude: f64,
}

impl Default for IterationOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 200,
            initial_amplitude: 5f64.to_radians(),
        }
    }
}

/// How the roll damping of a [`RollLinearisation`] was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearisationMethod {
    /// Ikeda's components at the sea state's equivalent amplitude, iterated.
    IkedaIterated,
    /// The model's own fixed damping (a fraction of critical, a linear
    /// coefficient, or none): nothing iterated.
    Fixed,
    /// The sea gives no roll at this heading (head or following seas on a
    /// symmetric hull: roll standard deviation below [`NO_ROLL_RAD`]):
    /// nothing to linearise; the amplitude reported is the starting one,
    /// which the (zero) roll does not depend on.
    NoRoll,
}

/// Roll standard deviation below which a sea state is taken to give no
/// roll, rad.
pub const NO_ROLL_RAD: f64 = 1e-9;

/// The converged roll linearisation at one speed and heading in one sea
/// state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollLinearisation {
    /// How the damping was obtained.
    pub method: LinearisationMethod,
    /// Ship speed, m/s.
    pub speed: f64,
    /// Wave heading, rad (toolkit convention).
    pub heading: f64,
    /// Equivalent roll amplitude, rad (`1.880 sigma_roll`).
    pub roll_amplitude: f64,
    /// Standard deviation of roll, rad.
    pub roll_std: f64,
    /// Standard deviation of the roll rate, rad/s.
    pub roll_rate_std: f64,
    /// Mean roll (encounter) frequency `sigma_rate / sigma_roll`, rad/s.
    pub mean_frequency: f64,
    /// Ikeda's components at the mean frequency, the amplitude and the
    /// speed (`None` for [`LinearisationMethod::Fixed`]).
    pub components: Option<IkedaComponents>,
    /// Viscous roll damping at the mean frequency, N m s/rad.
    pub b44_viscous: f64,
    /// Iterations made (0 for [`LinearisationMethod::Fixed`]).
    pub iterations: usize,
}

/// Roll standard deviations `(sigma_roll, sigma_rate)` with the roll
/// damping at amplitude `phi` (module docs).
fn roll_stds(
    model: &StripModel,
    eqs: &[(Matrix6<Complex64>, [Complex64; 6], f64)],
    weights: &[f64],
    speed: f64,
    phi: f64,
) -> Result<(f64, f64)> {
    let (mut m0, mut m2) = (0.0, 0.0);
    for ((z, f, we), w) in eqs.iter().zip(weights) {
        if *w == 0.0 {
            continue;
        }
        let b = model.roll_damping_at_amplitude(*we, speed, phi)?;
        let x = StripModel::solve_with_roll_damping(z, f, *we, b).ok_or_else(|| {
            Error::Invalid(format!(
                "roll iteration: singular equations of motion at encounter frequency {we} rad/s"
            ))
        })?;
        let r2 = x[3].norm_sqr();
        m0 += w * r2;
        m2 += w * we * we * r2;
    }
    Ok((m0.sqrt(), m2.sqrt()))
}

/// Iterate the roll amplitude of Ikeda's damping for `model` at `speed`
/// (m/s) and `heading` (rad) in the long-crested sea of wave spectrum
/// `spectrum` (one-sided, m^2 s/rad, of the wave frequency in rad/s),
/// integrated on the wave frequencies `omegas` (rad/s, strictly ascending,
/// at least 2; they should cover the spectrum and the roll resonance).
/// Models other than Ikeda's give their fixed damping
/// ([`LinearisationMethod::Fixed`]). Errors: bad grid, a spectrum value
/// that is negative or not finite or zero everywhere, zero encounter
/// frequency on the grid, no convergence (module docs).
pub fn iterate_roll_amplitude(
    model: &StripModel,
    spectrum: &dyn Fn(f64) -> f64,
    omegas: &[f64],
    heading: f64,
    speed: f64,
    options: &IterationOptions,
) -> Result<RollLinearisation> {
    if omegas.len() < 2 {
        return Err(Error::Invalid(format!(
            "roll iteration: {} wave frequencies, at least 2 expected",
            omegas.len()
        )));
    }
    for (i, w) in omegas.iter().enumerate() {
        if !(w.is_finite() && *w > 0.0) || (i > 0 && *w <= omegas[i - 1]) {
            return Err(Error::param(
                format!("omegas[{i}]"),
                *w,
                "wave frequencies > 0 rad/s, strictly ascending",
            ));
        }
    }
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(Error::param("speed", speed, "a speed >= 0 m/s"));
    }
    if !heading.is_finite() {
        return Err(Error::param("heading", heading, "a finite heading, rad"));
    }
    if !(options.tolerance > 0.0
        && options.max_iterations > 0
        && options.initial_amplitude > 0.0
        && options.initial_amplitude.is_finite())
    {
        return Err(Error::Invalid(format!(
            "roll iteration options {options:?}: tolerance > 0, max_iterations > 0, initial_amplitude > 0 expected"
        )));
    }
    let weights = spectral_weights(omegas, spectrum)?;
    let eqs = omegas
        .iter()
        .map(|&w| model.equations(w, heading, speed))
        .collect::<Result<Vec<_>>>()?;
    linearise_with(model, heading, speed, options, &|phi| {
        roll_stds(model, &eqs, &weights, speed, phi)
    })
}

/// Trapezoidal weights on the wave frequencies `omegas` (ascending, at
/// least 2) times the spectrum there: `sum w_i f(omega_i)` is then
/// `int f S dw`. Errors: a spectral value negative or not finite, or zero
/// on every frequency.
pub(crate) fn spectral_weights(omegas: &[f64], spectrum: &dyn Fn(f64) -> f64) -> Result<Vec<f64>> {
    let n = omegas.len();
    let mut weights = vec![0.0; n];
    for i in 0..n.saturating_sub(1) {
        let h = 0.5 * (omegas[i + 1] - omegas[i]);
        weights[i] += h;
        weights[i + 1] += h;
    }
    for (i, w) in omegas.iter().enumerate() {
        let s = spectrum(*w);
        if !(s.is_finite() && s >= 0.0) {
            return Err(Error::param(
                format!("spectrum({w} rad/s)"),
                s,
                "a spectral density >= 0, m^2 s/rad",
            ));
        }
        weights[i] *= s;
    }
    if weights.iter().all(|w| *w == 0.0) {
        return Err(Error::Invalid(
            "roll iteration: the wave spectrum is zero on every frequency of the grid".into(),
        ));
    }
    Ok(weights)
}

/// The fixed-point iteration of the module docs, shared by
/// [`iterate_roll_amplitude`] and [`super::sea_state::RollBasis`]:
/// `stds(phi)` gives `(sigma_roll, sigma_rate)` with Ikeda's damping at
/// amplitude `phi` (for fixed-damping models, at any amplitude).
pub(crate) fn linearise_with(
    model: &StripModel,
    heading: f64,
    speed: f64,
    options: &IterationOptions,
    stds: &dyn Fn(f64) -> Result<(f64, f64)>,
) -> Result<RollLinearisation> {
    let no_roll = || {
        Error::Invalid(format!(
            "roll iteration: no roll at heading {:.1} deg, U = {speed} m/s",
            heading.to_degrees()
        ))
    };
    let finish =
        |method, phi: f64, roll: f64, rate: f64, iterations| -> Result<RollLinearisation> {
            if !(roll > 0.0 && rate > 0.0) {
                return Err(no_roll());
            }
            let wm = rate / roll;
            let components = match model.roll_damping_model() {
                RollDampingModel::Ikeda { hull, .. } => Some(hull.components(wm, phi, speed)?),
                _ => None,
            };
            Ok(RollLinearisation {
                method,
                speed,
                heading,
                roll_amplitude: phi,
                roll_std: roll,
                roll_rate_std: rate,
                mean_frequency: wm,
                components,
                b44_viscous: model.roll_damping_at_amplitude(wm, speed, phi)?,
                iterations,
            })
        };
    if !matches!(model.roll_damping_model(), RollDampingModel::Ikeda { .. }) {
        let (roll, rate) = stds(1.0)?;
        return finish(
            LinearisationMethod::Fixed,
            EQUIVALENT_AMPLITUDE_FACTOR * roll,
            roll,
            rate,
            0,
        );
    }
    let mut phi = options.initial_amplitude;
    let (roll0, rate0) = stds(phi)?;
    if roll0 < NO_ROLL_RAD {
        return Ok(RollLinearisation {
            method: LinearisationMethod::NoRoll,
            speed,
            heading,
            roll_amplitude: phi,
            roll_std: roll0,
            roll_rate_std: rate0,
            mean_frequency: 0.0,
            components: None,
            b44_viscous: 0.0,
            iterations: 0,
        });
    }
    for it in 1..=options.max_iterations {
        let (roll, rate) = stds(phi)?;
        let target = EQUIVALENT_AMPLITUDE_FACTOR * roll;
        if !(target > 0.0 && target.is_finite()) {
            return Err(no_roll());
        }
        if (target / phi - 1.0).abs() <= options.tolerance {
            return finish(LinearisationMethod::IkedaIterated, phi, roll, rate, it);
        }
        phi = (phi * target).sqrt();
        if phi > std::f64::consts::FRAC_PI_2 {
            return Err(Error::Invalid(format!(
                "roll iteration: the equivalent roll amplitude exceeds 90 deg at heading {:.1} deg, U = {speed} m/s (iteration {it}): the linearisation does not apply",
                heading.to_degrees()
            )));
        }
    }
    Err(Error::Invalid(format!(
        "roll iteration: no convergence in {} iterations at heading {:.1} deg, U = {speed} m/s (last amplitude {:.3} deg, tolerance {})",
        options.max_iterations,
        heading.to_degrees(),
        phi.to_degrees(),
        options.tolerance
    )))
}

/// [`iterate_roll_amplitude`] at every speed and heading of `conditions`
/// (integrated on its wave frequencies), in parallel: `[speed][heading]`.
/// The first error (with its speed and heading) is returned.
pub fn iterate_conditions(
    model: &StripModel,
    spectrum: &(dyn Fn(f64) -> f64 + Sync),
    conditions: &Conditions,
    options: &IterationOptions,
) -> Result<Vec<Vec<RollLinearisation>>> {
    use rayon::prelude::*;
    let jobs: Vec<(usize, usize)> = (0..conditions.speeds.len())
        .flat_map(|iu| (0..conditions.headings.len()).map(move |ih| (iu, ih)))
        .collect();
    let done: Vec<Result<RollLinearisation>> = jobs
        .par_iter()
        .map(|&(iu, ih)| {
            iterate_roll_amplitude(
                model,
                spectrum,
                &conditions.omegas,
                conditions.headings[ih],
                conditions.speeds[iu],
                options,
            )
        })
        .collect();
    let mut out = Vec::with_capacity(conditions.speeds.len());
    let mut it = done.into_iter();
    for _ in &conditions.speeds {
        let mut row = Vec::with_capacity(conditions.headings.len());
        for _ in &conditions.headings {
            row.push(it.next().expect("one result per job")?);
        }
        out.push(row);
    }
    Ok(out)
}
