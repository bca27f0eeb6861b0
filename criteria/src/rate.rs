//! Spectral MII rates: Rice crossing rates of Gaussian processes, the MII
//! conditions written as linear functionals of the deck reaction, the exact
//! edge-by-edge outcrossing rate of a polygon by a 2-D Gaussian point, and
//! closed-form limiting wave heights. Pure functions over plain data.
//!
//! ## Rice
//!
//! A stationary zero-mean Gaussian process `X` with spectral moments
//! `m0 = int S`, `m2 = int w^2 S` up-crosses the level `a` at the rate
//! `nu(a) = (1/2 pi) sqrt(m2/m0) exp(-a^2 / (2 m0))` per second (Rice 1944).
//! An MII `|X| > a` starts at an up-crossing of `a` or a down-crossing of
//! `-a`: rate `2 nu(a)` ([`Sides::Two`]); that is what a time-domain count of
//! `|index| > threshold` (events with zero merge gap) converges to.
//! With a mean, `L = mu + X` enters `L > 0` at `(1/2 pi) sqrt(m2/m0) exp(-mu^2/(2 m0))`.
//!
//! ## MII conditions as linear functionals
//!
//! Linearised about its mean, the reaction `R = (Fx, Fy, Fz, Mx, My, Mz)` of
//! the block at A is Gaussian in a linear Gaussian sea, and each MII condition
//! multiplied by `Fz > 0` is a *linear* functional `L = c . R > 0`:
//!
//! | condition | functionals `L > 0` |
//! |---|---|
//! | tip_frontal `k abs(Mx)/Fz > a` | `Mx - (a/k) Fz`, `-Mx - (a/k) Fz` |
//! | tip_sagittal | `My - (a/k) Fz`, `-My - (a/k) Fz` |
//! | yaw | `Mz - (a/k) Fz`, `-Mz - (a/k) Fz` |
//! | footprint edge `n . cop > d` | `n_y Mx - n_x My - d Fz` (as `cop = (-My, Mx)/Fz`) |
//! | slide, friction polygon with normals `n_k` | `n_k . (Fx, Fy) - mu Fz` |
//! | lift-off `Fz <= 0` | `-Fz` |
//!
//! (`k` is the index scale factor, `1/h` or 1.) Each `L` is Gaussian with mean
//! `c . R_mean`, `m0 = c^T M0 c`, `m2 = c^T M2 c` from the 6x6 spectral-moment
//! matrices of the reactions ([`ReactionMoments`]), so its rate is exact, and
//! with `Fz` fluctuating too. The two sides of a tipping index are disjoint
//! while `Fz > 0`, so their sum is the index's rate. For a convex polygon the
//! sum over edges is an **upper bound** of the polygon's outcrossing rate:
//! every exit crosses one edge line outwards, but a line can also be crossed
//! outside its edge (the point already being out through a neighbour) and
//! those crossings are counted too. It is close when exits happen near edge
//! middles (edges long against the spread of the point); it grows with the
//! number of edges when they are short against that spread: a regular N-gon
//! friction polygon's line sum grows about like N for large N. So the
//! half-plane sum ([`PolygonMethod::HalfPlaneSum`], [`SlideMethod::HalfPlanes`])
//! is offered as the textbook bound, and the default is the exact one below.
//!
//! ## Exact polygon outcrossing (default)
//!
//! Rice's formula for the rate of exits through a boundary (Belyaev 1968) is,
//! for a polygon, a sum over the edge *segments* of the outward flux:
//! `nu = sum_e E[#{up-crossings of L_e while the CoP is on segment e}]`. For
//! edge `e` from vertex `a` with unit tangent `u` and length `len`, take the
//! exact normal functional `L_e` (table above) and the tangential one
//! `W_e = u . (-My, Mx) - (u . a) Fz = Fz t` (`t`: the CoP's position along
//! the edge). The pair `(L_e, W_e)` is a 2-D Gaussian point process, and the
//! exit flux is the line integral over `{L_e = 0, 0 <= W_e <= len Fz}` of
//! `p(0, w) E[(L_e')^+ | L_e = 0, W_e = w]`, with
//! `Q' | Q = q ~ N(C^T S0^-1 (q - mu), V - C^T S0^-1 C)` for `Q = (L, W)`,
//! `S0`, `C = E[Q Q'^T]`, `V` its moment matrices. The only approximation is
//! `Fz = mean Fz` in the segment's end condition `W_e <= len Fz`: the tail
//! (the normal direction, which sets the rate) is exact, as for a tipping
//! index. It counts each exit once, for any simple polygon, convex or not:
//! the answer for non-convex stances ([`PolygonMethod::Rice`]). (Linearising the
//! CoP itself about its mean is *not* good enough: at a threshold 4 standard
//! deviations out, the neglected `Fz` coupling changed a test rate threefold.)
//! The edge integrals are done by Gauss-Legendre quadrature after factoring out
//! the Gaussian along the edge (the tails by the substitution
//! `v = (z^2 - z0^2)/2`), about 1e-10 relative. When the pair is degenerate
//! (rank 1), the rate is the 1-D Rice rate at the crossing. The friction
//! circle is the same construction in the `(Fx, Fy)` plane over a fine regular
//! polygon ([`SlideMethod::Circle`]). [`polygon_outcrossing_rate`] is the plain
//! form for a point process that is linear in the first place.
//!
//! ## Limiting wave height
//!
//! For a fixed spectral shape every standard deviation scales with `Hs`,
//! `sigma = sigma1 Hs`, while `Tz = 2 pi sqrt(m0/m2)` does not. Setting the
//! rate `s/Tz exp(-a^2/(2 sigma1^2 Hs^2))` equal to `r_lim` gives
//! `Hs_lim = a / (sigma1 sqrt(2 ln(s/(Tz r_lim))))` ([`limiting_hs`]); `a` is the
//! distance of the mean from the level (for a functional with a mean that
//! does not scale with `Hs`, such as `-a Fz` with `Fz = m g`, `a = |mean|`).

use crate::error::{Error, Result, non_negative, positive};
use crate::events::{Mode, ModeSet};
use crate::footprint::{DeckPoint, Footprint};
use crate::indices::{IndexScale, Reaction};
use crate::special::{normal_cdf, normal_pdf};
use crate::thresholds::Thresholds;
use nalgebra::{Complex, Matrix2, Matrix3, Matrix6, SMatrix, Vector2, Vector3, Vector6};
use std::f64::consts::PI;

/// Seconds per minute, for rates per minute.
const PER_MIN: f64 = 60.0;

/// Which sides of a symmetric level count: `One` for `X > a`, `Two` for
/// `|X| > a`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Sides {
    /// Only `X > a`.
    One,
    /// `X > a` or `X < -a` (an MII index on `|X|`).
    #[default]
    Two,
}

impl Sides {
    /// 1 or 2.
    pub const fn count(self) -> f64 {
        match self {
            Sides::One => 1.0,
            Sides::Two => 2.0,
        }
    }

    /// From 1 or 2.
    pub fn from_count(n: usize) -> Result<Self> {
        match n {
            1 => Ok(Sides::One),
            2 => Ok(Sides::Two),
            _ => Err(Error::Invalid(format!("sides = {n}: expected 1 or 2"))),
        }
    }
}

/// Rate per minute from a rate per second.
pub fn per_minute(rate_per_s: f64) -> f64 {
    rate_per_s * PER_MIN
}

/// Mean zero-up-crossing period `Tz = 2 pi sqrt(m0/m2)` (s) of a process with
/// spectral moments `m0` (unit^2) and `m2` (unit^2/s^2), both positive.
pub fn zero_crossing_period(m0: f64, m2: f64) -> Result<f64> {
    positive("m0", m0)?;
    positive("m2", m2)?;
    Ok(2.0 * PI * (m0 / m2).sqrt())
}

/// Rice: up-crossings per second of the level `a` by a zero-mean stationary
/// Gaussian process with spectral moments `m0` (unit^2) and `m2` (unit^2/s^2).
/// A process with `m0 = 0` is constant and never crosses (0). Errors on
/// negative or non-finite moments or a non-finite level.
pub fn rice_upcrossing_rate(m0: f64, m2: f64, level: f64) -> Result<f64> {
    gaussian_zero_upcrossing_rate(-level, m0, m2)
}

/// Rice rate of the MII `X > a` (one side) or `|X| > a` (two sides), per
/// second: `sides * nu(a)`.
pub fn rice_rate(m0: f64, m2: f64, level: f64, sides: Sides) -> Result<f64> {
    Ok(sides.count() * rice_upcrossing_rate(m0, m2, level)?)
}

/// Rate per second at which `L = mean + X` enters `L > 0`, for `X` zero-mean
/// stationary Gaussian with spectral moments `m0`, `m2`:
/// `(1/2 pi) sqrt(m2/m0) exp(-mean^2 / (2 m0))`.
pub fn gaussian_zero_upcrossing_rate(mean: f64, m0: f64, m2: f64) -> Result<f64> {
    crate::error::finite("mean", mean)?;
    non_negative("m0", m0)?;
    non_negative("m2", m2)?;
    if m0 == 0.0 || m2 == 0.0 {
        return Ok(0.0);
    }
    Ok((m2 / m0).sqrt() / (2.0 * PI) * (-0.5 * mean * mean / m0).exp())
}

/// Mean and spectral moments of a scalar Gaussian process.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct GaussianMoments {
    /// Mean (unit).
    pub mean: f64,
    /// Variance `m0` of the fluctuation (unit^2).
    pub m0: f64,
    /// `m2`: variance of the time derivative (unit^2/s^2).
    pub m2: f64,
}

impl GaussianMoments {
    /// Rate per second of entering `L > 0` ([`gaussian_zero_upcrossing_rate`]).
    pub fn upcrossing_rate(&self) -> f64 {
        gaussian_zero_upcrossing_rate(self.mean, self.m0.max(0.0), self.m2.max(0.0)).unwrap_or(0.0)
    }

    /// Probability that `L > 0` at a given instant.
    pub fn exceedance_probability(&self) -> f64 {
        if self.m0 <= 0.0 {
            return if self.mean > 0.0 { 1.0 } else { 0.0 };
        }
        normal_cdf(self.mean / self.m0.sqrt())
    }
}

/// Mean and spectral-moment matrices of the reaction `R = (Fx, Fy, Fz, Mx,
/// My, Mz)` at A (N, N m; MO axes), the input of the spectral method.
///
/// For responses `R_j(t) = mean_j + sum_c Re{A_c H_j(w_c) exp(i w_c t)}` over
/// independent components `c` (frequencies `w_c` being encounter frequencies,
/// signed), with `A_c^2 / 2 = S(w_c) dw_c`:
/// `M0_ij = sum (A^2/2) Re(H_i conj H_j)` (covariance),
/// `M1_ij = sum (A^2/2) w Im(H_i conj H_j) = E[R_i R_j']` (antisymmetric),
/// `M2_ij = sum (A^2/2) w^2 Re(H_i conj H_j) = E[R_i' R_j']`.
/// [`ReactionMoments::add_component`] accumulates them.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ReactionMoments {
    /// Mean reaction (static part: `Fz = m g` on a level deck).
    pub mean: Reaction,
    /// Covariance of the reaction components.
    pub m0: Matrix6<f64>,
    /// `E[R_i R_j']` (antisymmetric; zero when all transfer functions are in phase).
    pub m1: Matrix6<f64>,
    /// Covariance of the reaction rates.
    pub m2: Matrix6<f64>,
}

impl ReactionMoments {
    /// Zero moments about a mean reaction (add components next).
    pub fn new(mean: Reaction) -> Self {
        Self {
            mean,
            m0: Matrix6::zeros(),
            m1: Matrix6::zeros(),
            m2: Matrix6::zeros(),
        }
    }

    /// Add one spectral component: (signed) encounter frequency `omega`
    /// (rad/s), `weight = A^2/2 = S(omega) d omega` (wave amplitude squared,
    /// m^2), and the complex reaction per unit wave amplitude `h` (N/m, N m/m)
    /// in the order `Fx, Fy, Fz, Mx, My, Mz`.
    pub fn add_component(&mut self, omega: f64, weight: f64, h: &[Complex<f64>; 6]) {
        for i in 0..6 {
            for j in 0..6 {
                let p = h[i] * h[j].conj();
                self.m0[(i, j)] += weight * p.re;
                self.m1[(i, j)] += weight * omega * p.im;
                self.m2[(i, j)] += weight * omega * omega * p.re;
            }
        }
    }

    /// Check finiteness, symmetry of `m0`, `m2` and antisymmetry of `m1`
    /// (relative 1e-9), non-negative variances, and `mean Fz > 0`.
    pub fn validate(&self) -> Result<()> {
        self.mean.check_finite()?;
        for (name, m, sign) in [
            ("m0", &self.m0, 1.0),
            ("m1", &self.m1, -1.0),
            ("m2", &self.m2, 1.0),
        ] {
            if !m.iter().all(|v| v.is_finite()) {
                return Err(Error::Invalid(format!(
                    "reaction moments {name} has a non-finite entry"
                )));
            }
            let scale = m.amax().max(f64::MIN_POSITIVE);
            for i in 0..6 {
                for j in 0..6 {
                    if (m[(i, j)] - sign * m[(j, i)]).abs() > 1e-9 * scale {
                        return Err(Error::Invalid(format!(
                            "reaction moments {name} is not {}: entry ({i}, {j}) = {} but ({j}, {i}) = {}",
                            if sign > 0.0 {
                                "symmetric"
                            } else {
                                "antisymmetric"
                            },
                            m[(i, j)],
                            m[(j, i)]
                        )));
                    }
                }
            }
        }
        for i in 0..6 {
            if self.m0[(i, i)] < 0.0 || self.m2[(i, i)] < 0.0 {
                return Err(Error::Invalid(format!(
                    "reaction moments: negative variance on component {i}"
                )));
            }
        }
        if self.mean.force.z() <= 0.0 {
            return Err(Error::Parameter {
                name: "mean reaction Fz".into(),
                value: self.mean.force.z(),
                expected: "a positive normal force (the person stands on the deck on average)",
            });
        }
        Ok(())
    }
}

/// A linear functional `L = c . R` of the reaction (N or N m, depending on
/// the row); an MII condition is `L > 0`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Functional {
    /// Coefficients on `Fx, Fy, Fz, Mx, My, Mz`.
    pub coeffs: [f64; 6],
}

impl Functional {
    /// Mean and spectral moments of `L` from the reaction's.
    pub fn moments(&self, r: &ReactionMoments) -> GaussianMoments {
        let c = Vector6::from_row_slice(&self.coeffs);
        let mean = c.dot(&Vector6::from_row_slice(&r.mean.to_array()));
        GaussianMoments {
            mean,
            m0: (c.transpose() * r.m0 * c)[(0, 0)].max(0.0),
            m2: (c.transpose() * r.m2 * c)[(0, 0)].max(0.0),
        }
    }

    /// Value of `L` for a given reaction.
    pub fn eval(&self, r: &Reaction) -> f64 {
        let a = r.to_array();
        (0..6).map(|i| self.coeffs[i] * a[i]).sum()
    }

    /// `abs(M_axis)/Fz * k > a`: the two functionals `+-M_axis - (a/k) Fz`
    /// (`axis` 0, 1, 2 for x, y, z).
    fn moment_pair(axis: usize, threshold: f64, scale: IndexScale) -> [Functional; 2] {
        let a = threshold / scale.factor();
        let mut p = [0.0; 6];
        p[3 + axis] = 1.0;
        p[2] = -a;
        let mut m = p;
        m[3 + axis] = -1.0;
        [Functional { coeffs: p }, Functional { coeffs: m }]
    }

    /// Frontal tipping `k abs(Mx)/Fz > a`: `Mx - (a/k) Fz > 0` or `-Mx - (a/k) Fz > 0`.
    pub fn tip_frontal(threshold: f64, scale: IndexScale) -> [Functional; 2] {
        Self::moment_pair(0, threshold, scale)
    }

    /// Sagittal tipping `k abs(My)/Fz > a`.
    pub fn tip_sagittal(threshold: f64, scale: IndexScale) -> [Functional; 2] {
        Self::moment_pair(1, threshold, scale)
    }

    /// Yawing `k abs(Mz)/Fz > a`.
    pub fn yaw(threshold: f64, scale: IndexScale) -> [Functional; 2] {
        Self::moment_pair(2, threshold, scale)
    }

    /// Lift-off `-Fz > 0`.
    pub fn lift_off() -> Functional {
        Functional {
            coeffs: [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
        }
    }

    /// CoP beyond the edge line `n . cop > d`: `n_y Mx - n_x My - d Fz > 0`.
    pub fn footprint_edge(normal: [f64; 2], offset: f64) -> Functional {
        Functional {
            coeffs: [0.0, 0.0, -offset, normal[1], -normal[0], 0.0],
        }
    }

    /// Friction polygon: `n_k . (Fx, Fy) - mu Fz > 0` for `edges` unit normals
    /// at angles `2 pi k / edges` (with an even count these are the pairs
    /// `abs(F_h . n_k) > mu Fz`).
    pub fn slide_polygon(mu: f64, edges: usize) -> Vec<Functional> {
        (0..edges)
            .map(|k| {
                let th = 2.0 * PI * k as f64 / edges as f64;
                Functional {
                    coeffs: [th.cos(), th.sin(), -mu, 0.0, 0.0, 0.0],
                }
            })
            .collect()
    }
}

/// Sum of the entry rates (per second) of a set of functionals: exact for one,
/// an upper bound for a union (see the module docs).
pub fn functional_rate_sum(fs: &[Functional], r: &ReactionMoments) -> f64 {
    fs.iter().map(|f| f.moments(r).upcrossing_rate()).sum()
}

/// A 2-D stationary Gaussian point process in a plane (a point linear in
/// Gaussian inputs, or the linearised centre of pressure / slide vector).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct GaussianPoint {
    /// Mean position.
    pub mean: [f64; 2],
    /// Position covariance `S0` (2x2, symmetric).
    pub cov: Matrix2<f64>,
    /// Position-velocity covariance `C_ij = E[P_i P_j']` (antisymmetric for a
    /// stationary process).
    pub cross: Matrix2<f64>,
    /// Velocity covariance `V` (2x2, symmetric).
    pub cov_rate: Matrix2<f64>,
}

impl GaussianPoint {
    /// Linear map `P = p0 + J (R - R_mean)` applied to the reaction moments.
    fn from_jacobian(p0: [f64; 2], j: &SMatrix<f64, 2, 6>, r: &ReactionMoments) -> Self {
        Self {
            mean: p0,
            cov: j * r.m0 * j.transpose(),
            cross: j * r.m1 * j.transpose(),
            cov_rate: j * r.m2 * j.transpose(),
        }
    }

    /// The centre of pressure `(-My, Mx)/Fz` (m) linearised about the mean
    /// reaction (good for its spread; for tail rates use
    /// [`footprint_exit_rate`], which does not linearise). Errors unless the
    /// mean `Fz > 0`.
    pub fn centre_of_pressure(r: &ReactionMoments) -> Result<Self> {
        let [_, _, fz, mx, my, _] = r.mean.to_array();
        positive("mean reaction Fz", fz)?;
        let mut j = SMatrix::<f64, 2, 6>::zeros();
        // cop_x = -My/Fz, cop_y = Mx/Fz.
        j[(0, 4)] = -1.0 / fz;
        j[(0, 2)] = my / (fz * fz);
        j[(1, 3)] = 1.0 / fz;
        j[(1, 2)] = -mx / (fz * fz);
        Ok(Self::from_jacobian([-my / fz, mx / fz], &j, r))
    }

    /// The slide vector `(Fx, Fy)/Fz` (dimensionless) linearised about the
    /// mean reaction (for tail rates use [`slide_exit_rate`]).
    pub fn slide_vector(r: &ReactionMoments) -> Result<Self> {
        let [fx, fy, fz, _, _, _] = r.mean.to_array();
        positive("mean reaction Fz", fz)?;
        let mut j = SMatrix::<f64, 2, 6>::zeros();
        j[(0, 0)] = 1.0 / fz;
        j[(0, 2)] = -fx / (fz * fz);
        j[(1, 1)] = 1.0 / fz;
        j[(1, 2)] = -fy / (fz * fz);
        Ok(Self::from_jacobian([fx / fz, fy / fz], &j, r))
    }
}

/// Exact Rice rate (per second) at which the Gaussian point `p` leaves the
/// polygon `fp` (any simple polygon; see the module docs). Also right when
/// the mean is outside (then it is the rate of exits after brief re-entries).
pub fn polygon_outcrossing_rate(p: &GaussianPoint, fp: &Footprint) -> f64 {
    let edges: Vec<([f64; 2], [f64; 2], [f64; 2])> = fp
        .edges()
        .iter()
        .map(|e| ([e.start.x, e.start.y], [e.end.x, e.end.y], e.normal))
        .collect();
    segments_outcrossing_rate(p, &edges)
}

/// The Rice sum over directed segments `(start, end, unit outward normal)`.
fn segments_outcrossing_rate(p: &GaussianPoint, edges: &[([f64; 2], [f64; 2], [f64; 2])]) -> f64 {
    let s0 = 0.5 * (p.cov + p.cov.transpose());
    let (l1, l2, w1) = sym_eigen(&s0);
    if l1 <= 0.0 {
        return 0.0; // no motion
    }
    if l2 <= 1e-10 * l1 {
        // Motion along a line: 1-D Rice at each boundary crossing of the line.
        let w = Vector2::new(w1[0], w1[1]);
        let sig2 = l1;
        let sig_rate2 = (w.transpose() * p.cov_rate * w)[(0, 0)].max(0.0);
        if sig_rate2 <= 0.0 {
            return 0.0;
        }
        let nu0 = (sig_rate2 / sig2).sqrt() / (2.0 * PI);
        let mu = Vector2::new(p.mean[0], p.mean[1]);
        let mut rate = 0.0;
        for &(a, b, _) in edges {
            let a = Vector2::new(a[0], a[1]);
            let d = Vector2::new(b[0], b[1]) - a;
            // mu + xi w = a + t d  ->  [w, -d] [xi, t]^T = a - mu
            let det = w.x * (-d.y) - w.y * (-d.x);
            if det.abs() <= 1e-14 * d.norm() {
                continue;
            }
            let rhs = a - mu;
            let xi = (rhs.x * (-d.y) - rhs.y * (-d.x)) / det;
            let t = (w.x * rhs.y - w.y * rhs.x) / det;
            if (0.0..1.0).contains(&t) {
                rate += nu0 * (-0.5 * xi * xi / sig2).exp();
            }
        }
        return rate;
    }
    let Some(inv) = s0.try_inverse() else {
        return 0.0;
    };
    let det = s0.determinant();
    let b = p.cross.transpose() * inv; // E[P' | P = x] = B (x - mu)
    let s_cond = p.cov_rate - p.cross.transpose() * inv * p.cross;
    let s_cond = 0.5 * (s_cond + s_cond.transpose());
    let mu = Vector2::new(p.mean[0], p.mean[1]);
    let norm = 1.0 / (2.0 * PI * det.sqrt());
    let mut rate = 0.0;
    for &(a, e, n) in edges {
        let a = Vector2::new(a[0], a[1]);
        let e = Vector2::new(e[0], e[1]);
        let n = Vector2::new(n[0], n[1]);
        let len = (e - a).norm();
        if len <= 0.0 {
            continue;
        }
        let u = (e - a) / len;
        let d = a - mu;
        let alpha = (u.transpose() * inv * u)[(0, 0)];
        let beta = (u.transpose() * inv * d)[(0, 0)];
        let gamma = (d.transpose() * inv * d)[(0, 0)];
        let s_star = -beta / alpha;
        let tau = 1.0 / alpha.sqrt();
        let qmin = (gamma - beta * beta / alpha).max(0.0);
        // Conditional normal velocity: mean m(s) = n^T B (d + s u), variance sy^2.
        let nb = n.transpose() * b;
        let m_a = (nb * d)[(0, 0)];
        let m_b = (nb * u)[(0, 0)];
        let sy = (n.transpose() * s_cond * n)[(0, 0)].max(0.0).sqrt();
        let g = |z: f64| {
            let s = s_star + tau * z;
            expected_positive_part(m_a + m_b * s, sy)
        };
        let za = (0.0 - s_star) / tau;
        let zb = (len - s_star) / tau;
        let integral = gauss_weighted_integral(za, zb, &g);
        rate += norm * (-0.5 * qmin).exp() * tau * integral;
    }
    rate
}

/// Exact exit rate (per second) through the polygon with directed edges
/// `(start, end, outward normal)` in the plane of the ratio point
/// `(a . R, b . R) / Fz`, edge by edge on exact functionals (module docs).
fn planar_exit_rate(
    r: &ReactionMoments,
    a: [f64; 6],
    b: [f64; 6],
    edges: &[([f64; 2], [f64; 2], [f64; 2])],
) -> f64 {
    let fz0 = r.mean.force.z();
    let mean = Vector6::from_row_slice(&r.mean.to_array());
    let av = Vector6::from_row_slice(&a);
    let bv = Vector6::from_row_slice(&b);
    let fz = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let mut points: Vec<(GaussianPoint, f64, f64)> = Vec::with_capacity(edges.len());
    for &(s, e, n) in edges {
        let len = (e[0] - s[0]).hypot(e[1] - s[1]);
        if len <= 0.0 {
            continue;
        }
        let u = [(e[0] - s[0]) / len, (e[1] - s[1]) / len];
        let cl = av * n[0] + bv * n[1] - fz * (n[0] * s[0] + n[1] * s[1]);
        let cw = av * u[0] + bv * u[1] - fz * (u[0] * s[0] + u[1] * s[1]);
        let point = pair_point(r, &mean, &cl, &cw);
        // Tail exponent of the normal functional: edges whose exp(-z^2/2) is
        // 1e-30 below the best edge's contribute nothing measurable.
        let var = point.cov[(0, 0)];
        let z2 = if var > 0.0 {
            point.mean[0] * point.mean[0] / var
        } else {
            f64::INFINITY
        };
        points.push((point, len * fz0, z2));
    }
    let best = points.iter().map(|p| p.2).fold(f64::INFINITY, f64::min);
    points
        .iter()
        .filter(|p| p.2 <= best + 2.0 * 69.0)
        .map(|(point, w, _)| {
            segments_outcrossing_rate(point, &[([0.0, 0.0], [0.0, *w], [1.0, 0.0])])
        })
        .sum()
}

/// The 2-D Gaussian pair `(cl . R, cw . R)` of two functionals.
fn pair_point(
    r: &ReactionMoments,
    mean: &Vector6<f64>,
    cl: &Vector6<f64>,
    cw: &Vector6<f64>,
) -> GaussianPoint {
    let q = |m: &Matrix6<f64>| {
        let (mcl, mcw) = (m * cl, m * cw);
        Matrix2::new(cl.dot(&mcl), cl.dot(&mcw), cw.dot(&mcl), cw.dot(&mcw))
    };
    GaussianPoint {
        mean: [cl.dot(mean), cw.dot(mean)],
        cov: q(&r.m0),
        cross: q(&r.m1),
        cov_rate: q(&r.m2),
    }
}

/// Exact Rice rate (per second) at which the centre of pressure
/// `(-My, Mx)/Fz` leaves the footprint (any simple polygon), from the
/// reaction moments (module docs). Errors on invalid moments.
pub fn footprint_exit_rate(r: &ReactionMoments, fp: &Footprint) -> Result<f64> {
    r.validate()?;
    let edges: Vec<([f64; 2], [f64; 2], [f64; 2])> = fp
        .edges()
        .iter()
        .map(|e| ([e.start.x, e.start.y], [e.end.x, e.end.y], e.normal))
        .collect();
    // cop = (-My, Mx) / Fz
    Ok(planar_exit_rate(
        r,
        [0.0, 0.0, 0.0, 0.0, -1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        &edges,
    ))
}

/// Exact Rice rate (per second) at which the slide vector `(Fx, Fy)/Fz`
/// leaves the friction circle of radius `mu` (module docs): the limit of the
/// edge construction for infinitely many edges,
/// `nu = mu Fz0 int_0^{2 pi} p_{L,W}(0, 0) E[(L')^+ | L = 0, W = 0] dtheta` with
/// `L = n(theta) . F_h - mu Fz` and `W = u(theta) . F_h` at each direction.
/// The periodic integral is done by the trapezoidal rule (exponentially
/// convergent) in a variable that clusters points along the major axis of
/// the horizontal force, doubling the points until two estimates agree to
/// 1e-8. A (nearly) one-dimensional horizontal force (axis ratio of variances
/// below 1e-4) is the pair of tangent half-planes across its major axis.
pub fn slide_exit_rate(r: &ReactionMoments, mu: f64) -> Result<f64> {
    r.validate()?;
    positive("mu", mu)?;
    let fz0 = r.mean.force.z();
    let mean = Vector6::from_row_slice(&r.mean.to_array());
    let cov_h = r.m0.fixed_view::<2, 2>(0, 0).into_owned();
    let (l1, l2, w1) = sym_eigen(&cov_h);
    if l1 <= 0.0 {
        return Ok(0.0);
    }
    if l2 < 1e-4 * l1 {
        let f = |sgn: f64| Functional {
            coeffs: [sgn * w1[0], sgn * w1[1], -mu, 0.0, 0.0, 0.0],
        };
        return Ok(functional_rate_sum(&[f(1.0), f(-1.0)], r));
    }
    let theta0 = w1[1].atan2(w1[0]);
    let kappa = 1.0 - (l2 / l1).sqrt().clamp(0.02, 1.0);
    // Only Fx, Fy, Fz enter: 3x3 blocks.
    let b0 = r.m0.fixed_view::<3, 3>(0, 0).into_owned();
    let b1 = r.m1.fixed_view::<3, 3>(0, 0).into_owned();
    let b2 = r.m2.fixed_view::<3, 3>(0, 0).into_owned();
    let mean3 = mean.fixed_rows::<3>(0).into_owned();
    let density = |psi: f64| {
        let th = theta0 + psi - 0.5 * kappa * (2.0 * psi).sin();
        let dth = 1.0 - kappa * (2.0 * psi).cos();
        let (sn, cs) = th.sin_cos();
        let cl = Vector3::new(cs, sn, -mu);
        let cw = Vector3::new(-sn, cs, 0.0);
        let q = |m: &Matrix3<f64>| {
            let (mcl, mcw) = (m * cl, m * cw);
            Matrix2::new(cl.dot(&mcl), cl.dot(&mcw), cw.dot(&mcl), cw.dot(&mcw))
        };
        let point = GaussianPoint {
            mean: [cl.dot(&mean3), cw.dot(&mean3)],
            cov: q(&b0),
            cross: q(&b1),
            cov_rate: q(&b2),
        };
        point_flux_density(&point) * dth
    };
    let mut m = 32usize;
    let mut sum: f64 = (0..m)
        .map(|k| density(2.0 * PI * k as f64 / m as f64))
        .sum();
    let mut est = 2.0 * PI * sum / m as f64;
    while m < 16_384 {
        let mid: f64 = (0..m)
            .map(|k| density(2.0 * PI * (k as f64 + 0.5) / m as f64))
            .sum();
        sum += mid;
        m *= 2;
        let next = 2.0 * PI * sum / m as f64;
        let done = (next - est).abs() <= 1e-8 * next.abs();
        est = next;
        if done {
            break;
        }
    }
    Ok(mu * fz0 * est)
}

/// `p(0, 0) E[(P'_0)^+ | P = 0]` for a 2-D Gaussian point (the exit flux
/// density through the line `P_0 = 0` at `P_1 = 0`).
fn point_flux_density(p: &GaussianPoint) -> f64 {
    let s0 = 0.5 * (p.cov + p.cov.transpose());
    let det = s0.determinant();
    let Some(inv) = s0.try_inverse() else {
        return 0.0;
    };
    if det <= 0.0 {
        return 0.0;
    }
    let mu = Vector2::new(p.mean[0], p.mean[1]);
    let q = (mu.transpose() * inv * mu)[(0, 0)];
    let dens = (-0.5 * q).exp() / (2.0 * PI * det.sqrt());
    let cond_mean = (p.cross.transpose() * inv * (-mu))[0];
    let cond_var = (p.cov_rate - p.cross.transpose() * inv * p.cross)[(0, 0)].max(0.0);
    dens * expected_positive_part(cond_mean, cond_var.sqrt())
}

/// Exact Rice rate (per second) at which the slide vector leaves the regular
/// friction polygon of `edges` sides with the circle's area (the edge
/// construction of the module docs; converges to [`slide_exit_rate`]).
pub fn slide_polygon_exit_rate(r: &ReactionMoments, mu: f64, edges: usize) -> Result<f64> {
    r.validate()?;
    positive("mu", mu)?;
    if edges < 3 {
        return Err(Error::Invalid(format!(
            "friction polygon with {edges} sides: use at least 3"
        )));
    }
    Ok(planar_exit_rate(
        r,
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        &circle_polygon(mu, edges),
    ))
}

/// `E[max(Y, 0)]` for `Y ~ N(m, s^2)`.
fn expected_positive_part(m: f64, s: f64) -> f64 {
    if s <= 0.0 {
        return m.max(0.0);
    }
    let z = m / s;
    s * normal_pdf(z) + m * normal_cdf(z)
}

/// Eigen-decomposition of a symmetric 2x2 matrix: `(l1 >= l2, unit eigvec of l1)`.
fn sym_eigen(m: &Matrix2<f64>) -> (f64, f64, [f64; 2]) {
    let (a, b, c) = (m[(0, 0)], 0.5 * (m[(0, 1)] + m[(1, 0)]), m[(1, 1)]);
    let tr = 0.5 * (a + c);
    let disc = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let l1 = tr + disc;
    let l2 = tr - disc;
    let v = if b.abs() > 1e-300 {
        let (x, y) = (l1 - c, b);
        let n = x.hypot(y);
        [x / n, y / n]
    } else if a >= c {
        [1.0, 0.0]
    } else {
        [0.0, 1.0]
    };
    (l1, l2, v)
}

/// 10-point Gauss-Legendre nodes and weights (as tabulated, Abramowitz & Stegun 25.4.30).
#[allow(clippy::excessive_precision)]
const GL_X: [f64; 5] = [
    0.148_874_338_981_631_2,
    0.433_395_394_129_247_2,
    0.679_409_568_299_024_4,
    0.865_063_366_688_984_5,
    0.973_906_528_517_171_7,
];
#[allow(clippy::excessive_precision)]
const GL_W: [f64; 5] = [
    0.295_524_224_714_752_9,
    0.269_266_719_309_996_3,
    0.219_086_362_515_982_0,
    0.149_451_349_150_580_6,
    0.066_671_344_308_688_1,
];

/// 10-point Gauss-Legendre on `[a, b]`.
fn gl10(a: f64, b: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let mut s = 0.0;
    for k in 0..5 {
        s += GL_W[k] * (f(c - h * GL_X[k]) + f(c + h * GL_X[k]));
    }
    s * h
}

/// `int_{za}^{zb} exp(-z^2/2) g(z) dz` for smooth `g`.
fn gauss_weighted_integral(za: f64, zb: f64, g: &dyn Fn(f64) -> f64) -> f64 {
    if zb <= za {
        return 0.0;
    }
    if za >= 0.0 {
        half_line_integral(za, zb, g)
    } else if zb <= 0.0 {
        half_line_integral(-zb, -za, &|z| g(-z))
    } else {
        half_line_integral(0.0, zb, g) + half_line_integral(0.0, -za, &|z| g(-z))
    }
}

/// An integration panel `[a, b]` with its integrand.
type Panel<'a> = (f64, f64, &'a dyn Fn(f64) -> f64);

/// Adaptive Gauss-Legendre: bisect until the 10-point rule on the whole and
/// on the two halves agree to `tol` (absolute), at most `depth` levels.
fn adaptive_gl(a: f64, b: f64, whole: f64, f: &dyn Fn(f64) -> f64, tol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (l, r) = (gl10(a, m, f), gl10(m, b, f));
    if depth == 0 || (l + r - whole).abs() <= tol {
        return l + r;
    }
    adaptive_gl(a, m, l, f, 0.5 * tol, depth - 1) + adaptive_gl(m, b, r, f, 0.5 * tol, depth - 1)
}

/// `int_p^q exp(-z^2/2) h(z) dz`, `0 <= p < q`: adaptive Gauss-Legendre on
/// `[p, 3]`, then in `v = (z^2 - z0^2)/2` beyond (panels up to v = 32, where
/// the weight has fallen by 1e-14),
/// relative tolerance 1e-9; nothing beyond `z = 38` (weight below 1e-300).
fn half_line_integral(p: f64, q: f64, h: &dyn Fn(f64) -> f64) -> f64 {
    const CORE: f64 = 3.0;
    if p > 38.0 {
        return 0.0;
    }
    let mut panels: Vec<Panel<'_>> = Vec::with_capacity(6);
    let core = |z: f64| (-0.5 * z * z).exp() * h(z);
    if p < CORE {
        panels.push((p, q.min(CORE), &core));
    }
    let z0 = p.max(CORE);
    let scale0 = (-0.5 * z0 * z0).exp();
    let tail = |v: f64| {
        let z = (z0 * z0 + 2.0 * v).sqrt();
        scale0 * (-v).exp() * h(z) / z
    };
    if q > CORE {
        let vmax = (0.5 * (q * q - z0 * z0)).min(32.0);
        let mut lo = 0.0;
        for hi in [2.0_f64, 8.0, 32.0] {
            let hi = hi.min(vmax);
            if hi > lo {
                panels.push((lo, hi, &tail));
            }
            lo = hi;
            if lo >= vmax {
                break;
            }
        }
    }
    let coarse: Vec<f64> = panels.iter().map(|(a, b, f)| gl10(*a, *b, *f)).collect();
    let tol = 1e-9 * coarse.iter().map(|c| c.abs()).sum::<f64>();
    panels
        .iter()
        .zip(&coarse)
        .map(|((a, b, f), c)| adaptive_gl(*a, *b, *c, *f, tol, 10))
        .sum()
}

/// How a polygon footprint's rate is computed.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum PolygonMethod {
    /// Exact Rice outcrossing through the edge segments (exact functionals
    /// per edge), any simple polygon (default).
    #[default]
    Rice,
    /// Sum of the edge lines' functional rates (an upper bound); a non-convex
    /// footprint is replaced by its convex hull (which misses exits through
    /// the notch, so that result is no longer a bound).
    HalfPlaneSum,
}

/// How the sliding rate is computed.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum SlideMethod {
    /// Exact Rice outcrossing of the friction circle by the slide vector
    /// `(Fx, Fy)/Fz` ([`slide_exit_rate`]; default).
    #[default]
    Circle,
    /// Exact Rice outcrossing of a regular friction polygon of `edges` sides
    /// with the circle's area ([`slide_polygon_exit_rate`]).
    Polygon {
        /// Number of sides (at least 3).
        edges: usize,
    },
    /// Sum of the functional rates of a regular friction polygon's edge lines
    /// `n_k . F_h > mu Fz` (circumscribing the circle): an upper bound that
    /// grows with `edges` (see the module docs).
    HalfPlanes {
        /// Number of sides (at least 3).
        edges: usize,
    },
}

/// What the spectral MII computation needs besides the reaction moments.
#[derive(Copy, Clone, Debug)]
pub struct SpectralConfig<'a> {
    /// Index thresholds (in the convention of `scale`).
    pub thresholds: Thresholds,
    /// Index scale (raw, or over a height).
    pub scale: IndexScale,
    /// Polygon footprint, if any.
    pub footprint: Option<&'a Footprint>,
    /// Method for the footprint.
    pub footprint_method: PolygonMethod,
    /// Method for sliding.
    pub slide_method: SlideMethod,
    /// Modes added into `total_upper_bound` (default: all).
    pub total_modes: ModeSet,
}

impl Default for SpectralConfig<'_> {
    fn default() -> Self {
        Self {
            thresholds: Thresholds::graham(),
            scale: IndexScale::raw(),
            footprint: None,
            footprint_method: PolygonMethod::default(),
            slide_method: SlideMethod::default(),
            total_modes: ModeSet::ALL,
        }
    }
}

/// Spectral MII rates (per minute) by mode.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SpectralRates {
    /// Sliding.
    pub slide: f64,
    /// Frontal tipping (both sides).
    pub tip_frontal: f64,
    /// Sagittal tipping (both sides).
    pub tip_sagittal: f64,
    /// Yawing (both sides).
    pub yaw: f64,
    /// CoP leaving the footprint; `None` without one.
    pub footprint: Option<f64>,
    /// Lift-off (`Fz` down-crossing 0).
    pub lift_off: f64,
    /// Sum over `total_modes`: an upper bound of the total MII rate
    /// (simultaneous onsets in several modes are counted in each).
    pub total_upper_bound: f64,
    /// Modes whose condition holds at the mean reaction already (a static
    /// exceedance: the rate then counts re-entries and is not the risk).
    pub mean_exceeded: ModeSet,
}

impl SpectralRates {
    /// The rate of one mode (per minute); `None` for `fall` (dynamic models
    /// only) and for `footprint` without a polygon.
    pub fn get(&self, mode: Mode) -> Option<f64> {
        match mode {
            Mode::Slide => Some(self.slide),
            Mode::TipFrontal => Some(self.tip_frontal),
            Mode::TipSagittal => Some(self.tip_sagittal),
            Mode::Yaw => Some(self.yaw),
            Mode::Footprint => self.footprint,
            Mode::LiftOff => Some(self.lift_off),
            Mode::Fall => None,
        }
    }
}

/// Regular polygon approximating the circle of radius `r` with the same area.
fn circle_polygon(r: f64, edges: usize) -> Vec<([f64; 2], [f64; 2], [f64; 2])> {
    let dth = 2.0 * PI / edges as f64;
    let rv = r * (dth / dth.sin()).sqrt();
    (0..edges)
        .map(|k| {
            let (t0, t1) = (k as f64 * dth, (k + 1) as f64 * dth);
            let tm = 0.5 * (t0 + t1);
            (
                [rv * t0.cos(), rv * t0.sin()],
                [rv * t1.cos(), rv * t1.sin()],
                [tm.cos(), tm.sin()],
            )
        })
        .collect()
}

/// Rate (per second) at which the Gaussian point leaves the disc of radius `r`
/// centred at the origin, by the exact polygon method on a regular `edges`-gon
/// of equal area.
pub fn circle_outcrossing_rate(p: &GaussianPoint, r: f64, edges: usize) -> f64 {
    segments_outcrossing_rate(p, &circle_polygon(r, edges))
}

/// The spectral MII rates of the block whose reaction moments are `r`.
pub fn spectral_mii_rates(r: &ReactionMoments, cfg: &SpectralConfig<'_>) -> Result<SpectralRates> {
    r.validate()?;
    cfg.thresholds.validate()?;
    let th = &cfg.thresholds;
    let mean = r.mean;
    let mut exceeded = ModeSet::EMPTY;
    let mut pair = |mode: Mode, fs: [Functional; 2]| {
        if fs.iter().any(|f| f.eval(&mean) > 0.0) {
            exceeded = exceeded.with(mode);
        }
        per_minute(functional_rate_sum(&fs, r))
    };
    let tip_frontal = pair(
        Mode::TipFrontal,
        Functional::tip_frontal(th.tip_frontal, cfg.scale),
    );
    let tip_sagittal = pair(
        Mode::TipSagittal,
        Functional::tip_sagittal(th.tip_sagittal, cfg.scale),
    );
    let yaw = pair(Mode::Yaw, Functional::yaw(th.yaw, cfg.scale));
    let fz0 = mean.force.z();
    let (fx0, fy0) = (mean.force.x(), mean.force.y());
    if fx0.hypot(fy0) / fz0 > th.slide {
        exceeded = exceeded.with(Mode::Slide);
    }
    let slide = per_minute(match cfg.slide_method {
        SlideMethod::Circle => slide_exit_rate(r, th.slide)?,
        SlideMethod::Polygon { edges } => slide_polygon_exit_rate(r, th.slide, edges)?,
        SlideMethod::HalfPlanes { edges } => {
            if edges < 3 {
                return Err(Error::Invalid(format!(
                    "slide friction polygon with {edges} sides: use at least 3"
                )));
            }
            functional_rate_sum(&Functional::slide_polygon(th.slide, edges), r)
        }
    });
    let footprint = match cfg.footprint {
        None => None,
        Some(fp) => {
            let cop0 = DeckPoint::new(-mean.moment.y() / fz0, mean.moment.x() / fz0);
            if !fp.contains(cop0) {
                exceeded = exceeded.with(Mode::Footprint);
            }
            Some(per_minute(match cfg.footprint_method {
                PolygonMethod::Rice => footprint_exit_rate(r, fp)?,
                PolygonMethod::HalfPlaneSum => {
                    let hull = fp.convex_hull();
                    let fs: Vec<Functional> = hull
                        .half_planes()?
                        .iter()
                        .map(|h| Functional::footprint_edge(h.normal, h.offset))
                        .collect();
                    functional_rate_sum(&fs, r)
                }
            }))
        }
    };
    let lo = Functional::lift_off();
    let lift_off = per_minute(lo.moments(r).upcrossing_rate());
    let mut out = SpectralRates {
        slide,
        tip_frontal,
        tip_sagittal,
        yaw,
        footprint,
        lift_off,
        total_upper_bound: 0.0,
        mean_exceeded: exceeded,
    };
    out.total_upper_bound = cfg.total_modes.iter().filter_map(|m| out.get(m)).sum();
    Ok(out)
}

/// The limiting significant wave height of a rate criterion for a fixed
/// spectral shape.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum LimitingHs {
    /// The rate reaches the limit at this `Hs` (m).
    Finite(f64),
    /// The rate stays below the limit at any `Hs` (or within the searched range).
    NotReached,
    /// The limit is exceeded at any `Hs > 0` (the mean already exceeds the level,
    /// or `s/Tz > r_lim` with the level at the mean).
    Zero,
}

impl LimitingHs {
    /// The finite value, if any.
    pub fn value(&self) -> Option<f64> {
        match self {
            LimitingHs::Finite(h) => Some(*h),
            _ => None,
        }
    }
}

/// Closed-form limiting `Hs` (docs/references.md, section "Statistical methods"):
/// `Hs_lim = a / (sigma1 sqrt(2 ln(s / (Tz r_lim))))`.
///
/// `level`: distance `a` of the level from the mean (unit of `X`; `<= 0`
/// means exceeded at the mean); `sigma_per_hs`: `sigma1 = sigma_X / Hs`
/// (unit/m); `tz`: zero-crossing period of `X` (s); `sides`; the rate limit
/// in MIIs per minute.
pub fn limiting_hs(
    level: f64,
    sigma_per_hs: f64,
    tz: f64,
    sides: Sides,
    rate_limit_per_min: f64,
) -> Result<LimitingHs> {
    crate::error::finite("level", level)?;
    positive("sigma_per_hs", sigma_per_hs)?;
    positive("tz", tz)?;
    positive("rate_limit_per_min", rate_limit_per_min)?;
    let r = rate_limit_per_min / PER_MIN;
    let ratio = sides.count() / (tz * r);
    if ratio <= 1.0 {
        // Even at infinite Hs the rate s/Tz does not exceed the limit.
        return Ok(LimitingHs::NotReached);
    }
    if level <= 0.0 {
        return Ok(LimitingHs::Zero);
    }
    Ok(LimitingHs::Finite(
        level / (sigma_per_hs * (2.0 * ratio.ln()).sqrt()),
    ))
}

/// Numerical limiting `Hs`: the root of `rate_per_min(Hs) = limit` on
/// `(0, hs_max]` by bisection, for a rate that increases with `Hs` (checked at
/// the ends). Used where no closed form exists (several modes, a total).
pub fn limiting_hs_numeric(
    rate_per_min: &dyn Fn(f64) -> f64,
    limit_per_min: f64,
    hs_max: f64,
) -> Result<LimitingHs> {
    positive("limit_per_min", limit_per_min)?;
    positive("hs_max", hs_max)?;
    let f = |h: f64| rate_per_min(h) - limit_per_min;
    let hi_val = f(hs_max);
    if !hi_val.is_finite() {
        return Err(Error::Invalid(format!(
            "rate at Hs = {hs_max} m is not finite"
        )));
    }
    if hi_val < 0.0 {
        return Ok(LimitingHs::NotReached);
    }
    let mut lo = hs_max * 1e-9;
    if f(lo) >= 0.0 {
        return Ok(LimitingHs::Zero);
    }
    let mut hi = hs_max;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-13 * hi {
            break;
        }
    }
    Ok(LimitingHs::Finite(0.5 * (lo + hi)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rice_rate_closed_forms() {
        // Narrow band at w0: m2 = w0^2 m0, so nu(0) = w0 / 2 pi.
        let (m0, w0) = (0.04, 0.8);
        assert_relative_eq!(
            rice_upcrossing_rate(m0, w0 * w0 * m0, 0.0).unwrap(),
            w0 / (2.0 * PI),
            epsilon = 1e-15
        );
        // Level 2 sigma: exp(-2).
        let a = 2.0 * m0.sqrt();
        let nu = rice_upcrossing_rate(m0, w0 * w0 * m0, a).unwrap();
        assert_relative_eq!(nu, w0 / (2.0 * PI) * (-2.0_f64).exp(), epsilon = 1e-15);
        assert_relative_eq!(
            rice_rate(m0, w0 * w0 * m0, a, Sides::Two).unwrap(),
            2.0 * nu
        );
        // Mean form: L = mu + X crossing 0 equals X crossing -mu (symmetric).
        let g = gaussian_zero_upcrossing_rate(-a, m0, w0 * w0 * m0).unwrap();
        assert_relative_eq!(g, nu, epsilon = 1e-15);
        assert_relative_eq!(
            gaussian_zero_upcrossing_rate(a, m0, w0 * w0 * m0).unwrap(),
            nu
        );
        // Degenerate and bad input.
        assert_relative_eq!(rice_upcrossing_rate(0.0, 0.0, 1.0).unwrap(), 0.0);
        assert!(rice_upcrossing_rate(-1.0, 1.0, 1.0).is_err());
        assert!(rice_upcrossing_rate(1.0, f64::NAN, 1.0).is_err());
        assert_relative_eq!(
            zero_crossing_period(m0, w0 * w0 * m0).unwrap(),
            2.0 * PI / w0
        );
        assert_eq!(Sides::from_count(2).unwrap(), Sides::Two);
        assert!(Sides::from_count(3).is_err());
    }

    /// A long record of a sum of cosines has its crossings counted, and the
    /// count agrees with Rice within its Poisson interval.
    #[test]
    fn rice_agrees_with_counted_crossings_of_a_synthesized_record() {
        use crate::events::RateEstimate;
        // Bretschneider-like band, 300 components, deterministic phases.
        let n = 300;
        let mut seed: u64 = 7;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (wlo, whi) = (0.3, 2.0);
        let dw = (whi - wlo) / n as f64;
        let mut comps = Vec::new();
        let (mut m0, mut m2) = (0.0, 0.0);
        for k in 0..n {
            let w = wlo + (k as f64 + rnd()) * dw;
            let wp: f64 = 0.7;
            let s = (wp / w).powi(5) * (-1.25 * (wp / w).powi(4)).exp();
            let amp = (2.0 * s * dw).sqrt();
            m0 += 0.5 * amp * amp;
            m2 += 0.5 * amp * amp * w * w;
            comps.push((amp, w, 2.0 * PI * rnd()));
        }
        let level = 1.5 * m0.sqrt();
        let dt = 0.1;
        let steps = 400_000;
        let mut count = 0u64;
        let mut prev = f64::NAN;
        // Phasors advanced by exact rotations (the drift over the record is ~1e-11).
        let mut ph: Vec<Complex<f64>> = comps
            .iter()
            .map(|(a, _, p)| Complex::from_polar(*a, *p))
            .collect();
        let rot: Vec<Complex<f64>> = comps
            .iter()
            .map(|(_, w, _)| Complex::from_polar(1.0, w * dt))
            .collect();
        for i in 0..steps {
            let x: f64 = ph.iter().map(|z| z.re).sum();
            for (z, r) in ph.iter_mut().zip(&rot) {
                *z *= r;
            }
            let e = x.abs() - level;
            if i > 0 && prev <= 0.0 && e > 0.0 {
                count += 1;
            }
            prev = e;
        }
        let rate = per_minute(rice_rate(m0, m2, level, Sides::Two).unwrap());
        let est = RateEstimate::from_count(count, (steps - 1) as f64 * dt).unwrap();
        assert!(
            est.interval_contains(rate),
            "Rice {rate}/min vs counted {} [{}, {}]",
            est.per_min,
            est.ci95_low,
            est.ci95_high
        );
        assert!(count > 500, "enough events: {count}");
    }

    /// Reaction moments with unit-amplitude components on chosen channels.
    fn moments_of(mean: Reaction, comps: &[(f64, f64, [Complex<f64>; 6])]) -> ReactionMoments {
        let mut r = ReactionMoments::new(mean);
        for (w, weight, h) in comps {
            r.add_component(*w, *weight, h);
        }
        r
    }

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    #[test]
    fn reaction_moments_match_time_averages() {
        // x1 = cos wt, x2 = Re{i e^{iwt}} = -sin wt: E[x1 x2'] = E[cos * (-w cos)] = -w/2.
        let w = 0.9;
        let z = c(0.0, 0.0);
        let r = moments_of(
            Reaction::from_array([0.0, 0.0, 700.0, 0.0, 0.0, 0.0]),
            &[(w, 0.5, [c(1.0, 0.0), c(0.0, 1.0), z, z, z, z])],
        );
        assert_relative_eq!(r.m0[(0, 0)], 0.5, epsilon = 1e-15);
        assert_relative_eq!(r.m0[(0, 1)], 0.0, epsilon = 1e-15);
        assert_relative_eq!(r.m1[(0, 1)], -w / 2.0, epsilon = 1e-15);
        assert_relative_eq!(r.m1[(1, 0)], w / 2.0, epsilon = 1e-15);
        assert_relative_eq!(r.m2[(1, 1)], w * w / 2.0, epsilon = 1e-15);
        // Check against a numerical time average over one period.
        let n = 1000;
        let mut acc = 0.0;
        for i in 0..n {
            let t = i as f64 / n as f64 * 2.0 * PI / w;
            acc += (w * t).cos() * (-w * (w * t).cos());
        }
        assert_relative_eq!(acc / n as f64, r.m1[(0, 1)], epsilon = 1e-12);
        r.validate().unwrap();
        let mut bad = r;
        bad.m1[(0, 1)] = 1.0;
        assert!(bad.validate().is_err());
        let mut bad = r;
        bad.mean = Reaction::from_array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0]);
        assert!(bad.validate().unwrap_err().to_string().contains("Fz"));
    }

    /// Moments of a block whose Fz is constant and Mx, My, Fy random.
    fn sample_moments() -> ReactionMoments {
        let mut comps = Vec::new();
        for k in 0..40 {
            let w = 0.4 + 0.03 * k as f64;
            let s = (-((w - 0.8) / 0.2).powi(2)).exp() * 0.03;
            comps.push((
                w,
                s,
                [
                    c(20.0, 5.0),
                    c(60.0 * w, -10.0),
                    c(30.0, 10.0 * w),
                    c(-70.0, 25.0),
                    c(15.0, 40.0 * w),
                    c(3.0, 0.0),
                ],
            ));
        }
        moments_of(
            Reaction::from_array([5.0, -8.0, 765.0, 12.0, -6.0, 0.5]),
            &comps,
        )
    }

    #[test]
    fn functional_pairs_are_the_index_conditions() {
        let scale = IndexScale::over_height(0.9).unwrap();
        let [p, m] = Functional::tip_frontal(0.25, scale);
        // |Mx|/(Fz h) > 0.25  <=>  Mx - 0.225 Fz > 0 or -Mx - 0.225 Fz > 0.
        for (mx, fz) in [
            (200.0, 800.0),
            (150.0, 800.0),
            (-190.0, 800.0),
            (0.0, 700.0),
        ] {
            let r = Reaction::from_array([0.0, 0.0, fz, mx, 0.0, 0.0]);
            let idx = mx.abs() / (fz * 0.9);
            assert_eq!(idx > 0.25, p.eval(&r) > 0.0 || m.eval(&r) > 0.0);
        }
        // Footprint edge functional equals Fz (n . cop - d).
        let f = Functional::footprint_edge([0.6, 0.8], 0.12);
        let r = Reaction::from_array([1.0, 2.0, 700.0, 35.0, -21.0, 4.0]);
        let cop = (21.0 / 700.0, 35.0 / 700.0);
        assert_relative_eq!(
            f.eval(&r),
            700.0 * (0.6 * cop.0 + 0.8 * cop.1 - 0.12),
            epsilon = 1e-12
        );
        // Moments of a functional: c^T M c by hand for a single channel.
        let rm = sample_moments();
        let g = Functional::lift_off().moments(&rm);
        assert_relative_eq!(g.mean, -765.0);
        assert_relative_eq!(g.m0, rm.m0[(2, 2)], epsilon = 1e-12);
        assert_relative_eq!(g.m2, rm.m2[(2, 2)], epsilon = 1e-12);
    }

    #[test]
    fn strip_rate_equals_two_sided_rice_for_any_cross_covariance() {
        // A 2-D point with correlated x, y and a nonzero position-velocity
        // cross term; a very long rectangle in x behaves as the strip |y| < b.
        let p = GaussianPoint {
            mean: [0.01, 0.005],
            cov: Matrix2::new(0.004, 0.0015, 0.0015, 0.002),
            cross: Matrix2::new(0.0, 0.0011, -0.0011, 0.0),
            cov_rate: Matrix2::new(0.003, 0.0008, 0.0008, 0.0025),
        };
        let b = 0.12;
        let fp = Footprint::rectangle(50.0, b).unwrap();
        let rice = polygon_outcrossing_rate(&p, &fp);
        let (m0y, m2y) = (p.cov[(1, 1)], p.cov_rate[(1, 1)]);
        let exact = gaussian_zero_upcrossing_rate(p.mean[1] - b, m0y, m2y).unwrap()
            + gaussian_zero_upcrossing_rate(-p.mean[1] - b, m0y, m2y).unwrap();
        assert_relative_eq!(rice, exact, max_relative = 1e-9);
    }

    #[test]
    fn circle_rate_matches_the_rayleigh_closed_form() {
        // Isotropic point, sigma per axis s, velocity sigma sd: outcrossing of
        // the circle of radius r: sd/s * (r/s) exp(-r^2/(2 s^2)) / sqrt(2 pi).
        let (s, sd) = (0.1_f64, 0.08_f64);
        let p = GaussianPoint {
            mean: [0.0, 0.0],
            cov: Matrix2::identity() * s * s,
            cross: Matrix2::zeros(),
            cov_rate: Matrix2::identity() * sd * sd,
        };
        for r in [0.05, 0.2, 0.35] {
            let exact = sd / s * (r / s) * (-0.5 * r * r / (s * s)).exp() / (2.0 * PI).sqrt();
            let num = circle_outcrossing_rate(&p, r, 256);
            assert_relative_eq!(num, exact, max_relative = 2e-4);
        }
        // The half-plane line sum of an N-gon overshoots and grows with N.
        let r = 0.2;
        let exact = sd / s * (r / s) * (-0.5 * r * r / (s * s)).exp() / (2.0 * PI).sqrt();
        let line = |n: usize| n as f64 * rice_upcrossing_rate(s * s, sd * sd, r).unwrap();
        assert!(line(8) > exact && line(32) > 3.0 * exact);
    }

    #[test]
    fn rank_one_point_uses_the_line_crossings() {
        // Motion along y only (pure roll): the L-shaped stance is crossed by the
        // line x = 0.05 at y = -0.2 (bottom) and y = 0.2 (top of the arm).
        let p = GaussianPoint {
            mean: [0.05, 0.0],
            cov: Matrix2::new(0.0, 0.0, 0.0, 0.01),
            cross: Matrix2::zeros(),
            cov_rate: Matrix2::new(0.0, 0.0, 0.0, 0.02),
        };
        let l = Footprint::new(&[
            [-0.2, -0.2],
            [0.2, -0.2],
            [0.2, 0.1],
            [0.1, 0.1],
            [0.1, 0.2],
            [-0.2, 0.2],
        ])
        .unwrap();
        let exact = 2.0 * rice_upcrossing_rate(0.01, 0.02, 0.2).unwrap();
        assert_relative_eq!(
            polygon_outcrossing_rate(&p, &l),
            exact,
            max_relative = 1e-12
        );
        // At x = 0.15 the arm is cut: top crossing at y = 0.1.
        let p2 = GaussianPoint {
            mean: [0.15, 0.0],
            ..p
        };
        let exact2 = rice_upcrossing_rate(0.01, 0.02, 0.2).unwrap()
            + rice_upcrossing_rate(0.01, 0.02, 0.1).unwrap();
        assert_relative_eq!(
            polygon_outcrossing_rate(&p2, &l),
            exact2,
            max_relative = 1e-12
        );
        // The nearly rank-one 2-D integral tends to the same value.
        let p3 = GaussianPoint {
            cov: Matrix2::new(1e-8, 0.0, 0.0, 0.01),
            cov_rate: Matrix2::new(1e-8, 0.0, 0.0, 0.02),
            ..p2
        };
        assert_relative_eq!(
            polygon_outcrossing_rate(&p3, &l),
            exact2,
            max_relative = 1e-3
        );
    }

    #[test]
    fn non_convex_rice_agrees_with_a_counted_2d_record() {
        use crate::events::RateEstimate;
        // P(t) = sum of cosines in x and y with cross-coupled phases.
        let l = Footprint::new(&[
            [-0.2, -0.2],
            [0.2, -0.2],
            [0.2, 0.1],
            [0.1, 0.1],
            [0.1, 0.2],
            [-0.2, 0.2],
        ])
        .unwrap();
        let mut seed: u64 = 3;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 200;
        let mut comps = Vec::new();
        let mut rm = ReactionMoments::new(Reaction::from_array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]));
        for k in 0..n {
            let w = 0.5 + 1.5 * (k as f64 + rnd()) / n as f64;
            let weight = 0.5 * 0.008 * 0.008 * (1.0 + (w - 1.0).powi(2)).recip();
            let ph = 2.0 * PI * rnd();
            // Use cop_x = -My, cop_y = Mx with Fz = 1 (no Fz fluctuation).
            let hx = Complex::from_polar(1.0, ph); // cop_x
            let hy = Complex::from_polar(0.8, ph + 1.0 + 0.5 * w); // cop_y
            let z = c(0.0, 0.0);
            rm.add_component(w, weight, &[z, z, z, hy, -hx, z]);
            comps.push((w, (2.0 * weight).sqrt(), hx, hy, 2.0 * PI * rnd()));
        }
        let p = GaussianPoint::centre_of_pressure(&rm).unwrap();
        let rate = polygon_outcrossing_rate(&p, &l);
        // Fz is constant here, so the linear point and the per-edge functionals agree.
        assert_relative_eq!(
            footprint_exit_rate(&rm, &l).unwrap(),
            rate,
            max_relative = 1e-9
        );
        let (dt, steps) = (0.05, 400_000usize);
        let mut count = 0u64;
        let mut was_in = true;
        let mut phx: Vec<Complex<f64>> = Vec::new();
        let mut phy: Vec<Complex<f64>> = Vec::new();
        let mut rot: Vec<Complex<f64>> = Vec::new();
        for (w, a, hx, hy, ph) in &comps {
            let e = Complex::from_polar(*a, *ph);
            phx.push(hx * e);
            phy.push(hy * e);
            rot.push(Complex::from_polar(1.0, w * dt));
        }
        for i in 0..steps {
            let x: f64 = phx.iter().map(|z| z.re).sum();
            let y: f64 = phy.iter().map(|z| z.re).sum();
            for k in 0..rot.len() {
                phx[k] *= rot[k];
                phy[k] *= rot[k];
            }
            let inside = l.contains(DeckPoint::new(x, y));
            if i > 0 && was_in && !inside {
                count += 1;
            }
            was_in = inside;
        }
        let est = RateEstimate::from_count(count, (steps - 1) as f64 * dt).unwrap();
        let per_min = per_minute(rate);
        assert!(count > 300, "enough exits: {count}");
        assert!(
            est.interval_contains(per_min),
            "Rice {per_min}/min vs counted {} [{}, {}]",
            est.per_min,
            est.ci95_low,
            est.ci95_high
        );
        // The convex hull's half-plane sum misses the notch: lower here.
        let hull = l.convex_hull();
        let fs: Vec<Functional> = hull
            .half_planes()
            .unwrap()
            .iter()
            .map(|h| Functional::footprint_edge(h.normal, h.offset))
            .collect();
        assert!(per_minute(functional_rate_sum(&fs, &rm)) < per_min);
    }

    #[test]
    fn spectral_rates_rectangle_and_tip_indices_agree() {
        // A footprint rectangle's half-plane sum equals tip_frontal + tip_sagittal
        // with raw thresholds equal to the half sizes.
        let rm = sample_moments();
        let (lx, wy) = (0.17, 0.25);
        let fp = Footprint::rectangle(lx, wy).unwrap();
        let th = Thresholds::new(0.7, wy, lx, 0.1).unwrap();
        let cfg = SpectralConfig {
            thresholds: th,
            scale: IndexScale::raw(),
            footprint: Some(&fp),
            footprint_method: PolygonMethod::HalfPlaneSum,
            ..SpectralConfig::default()
        };
        let r = spectral_mii_rates(&rm, &cfg).unwrap();
        assert_relative_eq!(
            r.footprint.unwrap(),
            r.tip_frontal + r.tip_sagittal,
            max_relative = 1e-12
        );
        // The exact polygon rate is below the half-plane bound.
        let exact = spectral_mii_rates(
            &rm,
            &SpectralConfig {
                footprint_method: PolygonMethod::Rice,
                ..cfg
            },
        )
        .unwrap();
        // Edges long against the spread: exits at edge middles, bound nearly tight.
        assert!(exact.footprint.unwrap() <= r.footprint.unwrap() * (1.0 + 1e-9));
        assert!(exact.footprint.unwrap() > 0.95 * r.footprint.unwrap());
        // A very long rectangle is the strip of the frontal tipping index, Fz coupling included.
        let strip = Footprint::rectangle(100.0, wy).unwrap();
        assert_relative_eq!(
            per_minute(footprint_exit_rate(&rm, &strip).unwrap()),
            r.tip_frontal,
            max_relative = 1e-9
        );
        assert!(r.mean_exceeded.is_empty());
        assert!(r.total_upper_bound >= r.tip_frontal + r.footprint.unwrap());
        // Friction polygon methods run and order as expected.
        let hp = spectral_mii_rates(
            &rm,
            &SpectralConfig {
                slide_method: SlideMethod::HalfPlanes { edges: 4 },
                ..cfg
            },
        )
        .unwrap();
        assert!(hp.slide > 0.0 && r.slide > 0.0);
        let poly = spectral_mii_rates(
            &rm,
            &SpectralConfig {
                slide_method: SlideMethod::Polygon { edges: 256 },
                ..cfg
            },
        )
        .unwrap();
        // Far tail (15 sigma): the 256-gon's 2.5e-5 radius error is amplified ~200x.
        assert_relative_eq!(poly.slide, r.slide, max_relative = 2e-2);
    }

    #[test]
    fn slide_circle_agrees_with_fine_polygons_and_the_rayleigh_form() {
        // Constant Fz, isotropic F_h: Rayleigh closed form for |F_h|/Fz > mu.
        let fz = 700.0;
        let (sig, sigd) = (80.0_f64, 60.0_f64); // N, N/s per axis
        let z = c(0.0, 0.0);
        let mut rm = ReactionMoments::new(Reaction::from_array([0.0, 0.0, fz, 0.0, 0.0, 0.0]));
        let w = sigd / sig;
        rm.add_component(w, sig * sig, &[c(1.0, 0.0), z, z, z, z, z]);
        rm.add_component(w, sig * sig, &[z, c(1.0, 0.0), z, z, z, z]);
        let mu = 0.35;
        let rr = mu * fz;
        let exact =
            sigd / sig * (rr / sig) * (-0.5 * rr * rr / (sig * sig)).exp() / (2.0 * PI).sqrt();
        assert_relative_eq!(
            slide_exit_rate(&rm, mu).unwrap(),
            exact,
            max_relative = 1e-8
        );
        // General moments (Fz coupled, anisotropic): circle vs 512-gon.
        let rm = sample_moments();
        for mu in [0.08, 0.12] {
            let circle = slide_exit_rate(&rm, mu).unwrap();
            let poly = slide_polygon_exit_rate(&rm, mu, 512).unwrap();
            assert!(circle > 0.0);
            assert_relative_eq!(circle, poly, max_relative = 1e-3);
        }
        // Strongly anisotropic horizontal force (Fx tiny): still the polygon value.
        let mut an = ReactionMoments::new(Reaction::from_array([0.0, 10.0, fz, 0.0, 0.0, 0.0]));
        for k in 0..20 {
            let w = 0.5 + 0.05 * k as f64;
            an.add_component(
                w,
                1.0,
                &[c(1.5, 0.3), c(60.0, 10.0 * w), c(5.0, 2.0), z, z, z],
            );
        }
        let circle = slide_exit_rate(&an, 0.5).unwrap();
        let poly = slide_polygon_exit_rate(&an, 0.5, 2048).unwrap();
        assert_relative_eq!(circle, poly, max_relative = 2e-3);
    }

    #[test]
    fn limiting_hs_closed_form_equals_numerical_root() {
        // X = Hs * sigma1 * unit process with Tz fixed.
        let (sigma1, tz, a) = (0.031, 7.3, 0.12);
        for sides in [Sides::One, Sides::Two] {
            for limit in [0.1, 1.0, 3.0] {
                let cf = limiting_hs(a, sigma1, tz, sides, limit).unwrap();
                let m2_over_m0 = (2.0 * PI / tz).powi(2);
                let rate = |hs: f64| {
                    let m0 = (sigma1 * hs).powi(2);
                    per_minute(rice_rate(m0, m0 * m2_over_m0, a, sides).unwrap())
                };
                let num = limiting_hs_numeric(&rate, limit, 100.0).unwrap();
                assert_relative_eq!(
                    cf.value().unwrap(),
                    num.value().unwrap(),
                    max_relative = 1e-9
                );
                // The rate at the limiting Hs is the limit.
                assert_relative_eq!(rate(cf.value().unwrap()), limit, max_relative = 1e-12);
            }
        }
        // A limit above s/Tz is never reached.
        assert_eq!(
            limiting_hs(a, sigma1, tz, Sides::Two, 60.0 * 2.0 / tz * 1.01).unwrap(),
            LimitingHs::NotReached
        );
        assert_eq!(
            limiting_hs(-0.1, sigma1, tz, Sides::Two, 1.0).unwrap(),
            LimitingHs::Zero
        );
        assert!(limiting_hs(a, 0.0, tz, Sides::Two, 1.0).is_err());
    }

    #[test]
    fn beta_rotation_of_reaction_and_footprint_changes_nothing() {
        // Rotating the MO frame by beta about z rotates (Fx, Fy) and (Mx, My);
        // the footprint rotated with it gives the same rates.
        let rm = sample_moments();
        let beta = 0.6_f64;
        let (s, cb) = beta.sin_cos();
        let mut rot = Matrix6::<f64>::identity();
        for off in [0, 3] {
            rot[(off, off)] = cb;
            rot[(off, off + 1)] = -s;
            rot[(off + 1, off)] = s;
            rot[(off + 1, off + 1)] = cb;
        }
        let mean = rot * Vector6::from_row_slice(&rm.mean.to_array());
        let rr = ReactionMoments {
            mean: Reaction::from_array([mean[0], mean[1], mean[2], mean[3], mean[4], mean[5]]),
            m0: rot * rm.m0 * rot.transpose(),
            m1: rot * rm.m1 * rot.transpose(),
            m2: rot * rm.m2 * rot.transpose(),
        };
        let fp = Footprint::new(&[[0.2, -0.1], [0.25, 0.15], [-0.15, 0.2], [-0.2, -0.18]]).unwrap();
        let fr = fp.rotated(beta).unwrap();
        let cfg = SpectralConfig {
            footprint: Some(&fp),
            ..SpectralConfig::default()
        };
        let a = spectral_mii_rates(&rm, &cfg).unwrap();
        let b = spectral_mii_rates(
            &rr,
            &SpectralConfig {
                footprint: Some(&fr),
                ..cfg
            },
        )
        .unwrap();
        assert_relative_eq!(
            a.footprint.unwrap(),
            b.footprint.unwrap(),
            max_relative = 1e-9
        );
        assert_relative_eq!(a.slide, b.slide, max_relative = 1e-3);
        assert_relative_eq!(a.lift_off, b.lift_off, max_relative = 1e-12);
    }
}
