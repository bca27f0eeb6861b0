//! Numerical helpers shared by the seaway modules: the gamma function
//! (Lanczos) and Gauss-Legendre quadrature.
//!
//! Both are written here rather than taken from a crate so the results are
//! the same on every platform that has IEEE `f64` arithmetic and the standard
//! library's `exp`, `ln`, `sin` and `powf`.

use std::f64::consts::PI;
use std::sync::OnceLock;

/// Lanczos coefficients for `g = 7`, nine terms (relative error near 1e-15
/// for positive arguments).
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// Natural logarithm of the gamma function for `x > 0` (Lanczos
/// approximation, `g = 7`; relative accuracy about 1e-15 away from the zeros
/// of `ln Gamma` at 1 and 2, absolute about 1e-15 near them).
///
/// Returns NaN for `x <= 0` or non-finite `x`; callers validate first.
pub fn ln_gamma(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 || x.is_infinite() {
        return f64::NAN;
    }
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let z = x - 1.0;
    let mut a = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (z + i as f64);
    }
    let t = z + LANCZOS_G + 0.5;
    0.5 * (2.0 * PI).ln() + (z + 0.5) * t.ln() - t + a.ln()
}

/// The gamma function for `x > 0` (see [`ln_gamma`]); overflows to infinity
/// above `x` near 171.6 like the true function.
pub fn gamma(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 || x.is_infinite() {
        return f64::NAN;
    }
    if x < 0.5 {
        return PI / ((PI * x).sin() * gamma(1.0 - x));
    }
    let z = x - 1.0;
    let mut a = LANCZOS[0];
    for (i, c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (z + i as f64);
    }
    let t = z + LANCZOS_G + 0.5;
    // t^(z + 0.5) e^-t split in two halves to delay overflow.
    let h = t.powf(0.5 * (z + 0.5));
    (2.0 * PI).sqrt() * h * (h * (-t).exp()) * a
}

/// An `n`-point Gauss-Legendre rule on `[-1, 1]` (exact for polynomials of
/// degree `2n - 1`).
#[derive(Clone, Debug)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// The `n`-point rule (`n >= 1`), nodes found by Newton iteration on the
    /// Legendre recurrence to full double precision.
    pub fn new(n: usize) -> Self {
        let n = n.max(1);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let m = n.div_ceil(2);
        for i in 0..m {
            // Tricomi's initial guess, then Newton.
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            dp = if d.is_finite() { d } else { dp };
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[i] = -x;
            nodes[n - 1 - i] = x;
            weights[i] = w;
            weights[n - 1 - i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        Self { nodes, weights }
    }

    /// The shared 8-point rule.
    pub fn eight() -> &'static GaussLegendre {
        static RULE: OnceLock<GaussLegendre> = OnceLock::new();
        RULE.get_or_init(|| GaussLegendre::new(8))
    }

    /// The shared 20-point rule.
    pub fn twenty() -> &'static GaussLegendre {
        static RULE: OnceLock<GaussLegendre> = OnceLock::new();
        RULE.get_or_init(|| GaussLegendre::new(20))
    }

    /// Nodes on `[-1, 1]`, ascending.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Weights matching [`GaussLegendre::nodes`] (sum 2).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// `integral_a^b f` with this rule on one panel.
    pub fn integrate(&self, a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
        let h = 0.5 * (b - a);
        let c = 0.5 * (b + a);
        let mut s = 0.0;
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            s += w * f(c + h * x);
        }
        s * h
    }

    /// `integral_a^b f` with this rule on `panels` equal panels.
    pub fn integrate_panels(&self, a: f64, b: f64, panels: usize, f: impl Fn(f64) -> f64) -> f64 {
        let panels = panels.max(1);
        let h = (b - a) / panels as f64;
        let mut s = 0.0;
        for k in 0..panels {
            let lo = a + h * k as f64;
            let hi = if k + 1 == panels {
                b
            } else {
                a + h * (k + 1) as f64
            };
            s += self.integrate(lo, hi, &f);
        }
        s
    }
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn gamma_matches_known_values() {
        let cases = [
            (1.0, 1.0),
            (2.0, 1.0),
            (5.0, 24.0),
            (10.0, 362_880.0),
            (0.5, PI.sqrt()),
            (1.5, 0.5 * PI.sqrt()),
            (2.5, 0.75 * PI.sqrt()),
            (0.25, 3.625_609_908_221_908_7),
            (0.75, 1.225_416_702_465_177_9),
            (0.1, 9.513_507_698_668_732),
            (1.0 / 3.0, 2.678_938_534_707_748),
            (30.5, 4.822_696_933_490_909_5e31),
        ];
        for (x, g) in cases {
            assert_relative_eq!(gamma(x), g, max_relative = 1e-13);
            assert_relative_eq!(ln_gamma(x), g.ln(), epsilon = 1e-13, max_relative = 1e-13);
        }
        // ln Gamma far beyond the overflow of Gamma: Stirling.
        let x: f64 = 500.0;
        let stirling = (x - 0.5) * x.ln() - x + 0.5 * (2.0 * PI).ln() + 1.0 / (12.0 * x)
            - 1.0 / (360.0 * x.powi(3));
        assert_relative_eq!(ln_gamma(x), stirling, max_relative = 1e-14);
        assert!(gamma(-1.0).is_nan() && ln_gamma(0.0).is_nan());
    }

    #[test]
    fn gamma_satisfies_recurrence() {
        for i in 1..200 {
            let x = 0.013 + 0.097 * i as f64;
            assert_relative_eq!(gamma(x + 1.0), x * gamma(x), max_relative = 1e-13);
        }
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in [1usize, 2, 5, 8, 20] {
            let r = GaussLegendre::new(n);
            assert_relative_eq!(r.weights().iter().sum::<f64>(), 2.0, epsilon = 1e-14);
            for deg in 0..(2 * n) as i32 {
                let exact = (2.0f64.powi(deg + 1) - (-1.0f64).powi(deg + 1)) / f64::from(deg + 1);
                let got = r.integrate(-1.0, 2.0, |x| x.powi(deg));
                assert_relative_eq!(got, exact, max_relative = 1e-12, epsilon = 1e-12);
            }
        }
        let s = GaussLegendre::eight().integrate_panels(0.0, PI, 10, f64::sin);
        assert_relative_eq!(s, 2.0, epsilon = 1e-14);
    }
}
