//! Arithmetic written once for one case (`f64`) and for several cases side
//! by side ([`Lanes`]): the pendulum's equations of motion are generic over
//! [`Real`], so the single-case run and the batch stepper execute the same
//! source, operation for operation.
//!
//! # Same bits, every machine
//!
//! [`Lanes`] is a plain array of `f64` with element-wise operators. The
//! compiler turns its loops into packed SSE2 (or wider) instructions, but a
//! packed add, multiply, divide or square root is the same IEEE-754
//! operation on each element as the scalar one, and Rust never contracts
//! `a * b + c` into a fused multiply-add. So lane `l` of any computation is
//! bit-identical to the same computation on `f64` with lane `l`'s inputs,
//! whatever the instruction set, and there is no runtime dispatch (a NaN
//! stays a NaN; its payload bits are not specified).
//! Comparisons and branches that depend on the data (a joint against its
//! stop, torque saturation, a singular system) are taken per lane with the
//! scalar code ([`Real::map`], [`Real::zip_map`]), so they are the scalar
//! code's decisions too. The sines and cosines are this module's own
//! [`sin_cos`] (below), not the platform's: glibc chooses among variants of
//! its `sincos` at run time (with and without FMA), which would make a
//! shard's bytes depend on the node it ran on.
//!
//! [`V3`] and [`M3`] are the 3-vectors and 3 x 3 matrices of those numbers
//! (frame-free: the callers say which frame their components are in).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Number of cases in a [`Lanes`] value. Four `f64` fill two SSE2 registers
/// or one AVX register, and keep the batch's blocks small.
pub const LANES: usize = 4;

/// `[f(0), f(1), ..., f(N - 1)]` by a plain loop. The hot paths use it
/// rather than `std::array::from_fn`, whose closure the compiler does not
/// always inline (profiled: a separate call per element in the batch step).
#[inline(always)]
pub fn build<T: Copy + Default, const N: usize>(mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut a = [T::default(); N];
    for (i, v) in a.iter_mut().enumerate() {
        *v = f(i);
    }
    a
}

/// A number the equations of motion can be written over: `f64` (one case)
/// or [`Lanes`] (several cases, element-wise).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The same value in every lane.
    fn splat(x: f64) -> Self;
    /// `f` applied to each lane (data-dependent scalar code).
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// `f` applied lane by lane to two values.
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self;
    /// `f` applied lane by lane to three values.
    fn zip3_map(self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> f64) -> Self;
    /// Whether any lane is non-zero (NaN counts as non-zero).
    fn any_nonzero(self) -> bool;
    /// Whether `f` holds for any lane (every lane is tested, no short
    /// circuit).
    fn any(self, f: impl Fn(f64) -> bool) -> bool;
    /// Whether `f` holds lane by lane for three values in every lane (every
    /// lane is tested, no short circuit).
    fn all3(self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> bool) -> bool;
    /// Sine and cosine of each lane ([`sin_cos`]).
    fn sin_cos(self) -> (Self, Self);
}

/// `2 / pi`.
const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// `pi / 2` in three parts: `P1` and `P2` have 33 significant bits, so `k P1`
/// and `k P2` are exact for `|k| < 2^20`; `P1 + P2 + P3` is `pi / 2` to
/// about 2^-120.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// `1.5 * 2^52`: adding and subtracting it rounds to the nearest integer
/// (ties to even) for magnitudes below 2^51, and leaves the integer in the
/// low bits of the sum.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
/// Largest `|x|` reduced by the three-part `pi / 2` (`|k| < 2^17`, far inside
/// the exact range). Beyond it [`sin_cos`] falls back to `f64::sin_cos`.
pub const SIN_COS_REDUCED_MAX: f64 = 1.0e5;

/// Coefficients of `(sin r - r) / r^3` as a polynomial in `z = r^2` on
/// `|r| <= pi/4`: the minimax fit of fdlibm's `__kernel_sin` (Sun
/// Microsystems, 1993; as in FreeBSD's `k_sin.c` and the `libm` crate),
/// whose relative error in `sin r` is below 2^-58 there.
const SIN_C: [f64; 6] = [
    f64::from_bits(0xBFC5_5555_5555_5549), // -1.66666666666666324348e-01
    f64::from_bits(0x3F81_1111_1110_F8A6), // 8.33333333332248946124e-03
    f64::from_bits(0xBF2A_01A0_19C1_61D5), // -1.98412698298579493134e-04
    f64::from_bits(0x3EC7_1DE3_57B1_FE7D), // 2.75573137070700676789e-06
    f64::from_bits(0xBE5A_E5E6_8A2B_9CEB), // -2.50507602534068634195e-08
    f64::from_bits(0x3DE5_D93A_5ACF_D57C), // 1.58969099521155010221e-10
];
/// Coefficients of `(cos r - 1 + r^2/2) / r^4` in `z = r^2` on `|r| <=
/// pi/4`: fdlibm's `__kernel_cos` fit (`k_cos.c`), absolute error below
/// 2^-58 there.
const COS_C: [f64; 6] = [
    f64::from_bits(0x3FA5_5555_5555_554C), // 4.16666666666666019037e-02
    f64::from_bits(0xBF56_C16C_16C1_5177), // -1.38888888888741095749e-03
    f64::from_bits(0x3EFA_01A0_19CB_1590), // 2.48015872894767294178e-05
    f64::from_bits(0xBE92_7E4F_809C_52AD), // -2.75573143513906633035e-07
    f64::from_bits(0x3E21_EE9E_BDB4_B1C4), // 2.08757232129817482790e-09
    f64::from_bits(0xBDA8_FAE9_BE88_38D4), // -1.13596475577881948265e-11
];

/// Sine and cosine of `x` (rad), from plain IEEE-754 arithmetic only, so the
/// same bits on every machine and for every lane width (module docs).
///
/// Method: `x = k pi/2 + r` with `k` the nearest integer to `x 2/pi` and `r`
/// by a three-part Cody-Waite reduction (`|r| <= pi/4`), kept as a rounded
/// value and its error, which enters to first order; `sin r` and `cos r`
/// by fdlibm's minimax polynomials to `r^13` and `r^14` (`SIN_C`,
/// `COS_C`: approximation error below 2^-58 on `|r| <= pi/4`, a
/// thirtieth of an ulp); `cos r` summed as
/// `w + ((1 - w) - r^2/2 + r^4 q)` with `w = 1 - r^2/2`, which keeps the
/// rounding of the leading terms; the quadrant `k mod 4` swaps and signs
/// the pair. Within 1 ulp of the correctly rounded values (test
/// `sin_cos_within_an_ulp`). For `|x| <= 0.78` ([`SIN_COS_SMALL_MAX`]: the
/// pendulum's joint angles nearly always) the reduction is skipped: there
/// `k = 0`, `r = x` and its error is `+0`, and the short form gives the
/// same bits as the reduced one (test `small_path_has_the_reduced_bits`).
/// `|x| > 1e5` ([`SIN_COS_REDUCED_MAX`]) uses `f64::sin_cos`; NaN and
/// infinities give NaN.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= SIN_COS_SMALL_MAX {
        return sin_cos_small(x);
    }
    if x.abs() > SIN_COS_REDUCED_MAX {
        return shipmotion::math::sin_cos(x);
    }
    sin_cos_reduced(x)
}

/// Largest `|x|` that [`sin_cos`] takes without range reduction: below
/// `pi/4 = 0.7854` with a margin, so that `x 2/pi` rounds to `k = 0`.
pub const SIN_COS_SMALL_MAX: f64 = 0.78;

/// The polynomials of [`sin_cos`] in `z = r^2`: `(sin r - r) / r^3` and
/// `(cos r - 1 + r^2/2) / r^4` ([`SIN_C`], [`COS_C`]), by Horner's rule
/// (over any [`Real`]: each lane the `f64` operations).
#[inline(always)]
fn sin_cos_poly<T: Real>(z: T) -> (T, T) {
    let c = T::splat;
    let ps = c(SIN_C[0])
        + z * (c(SIN_C[1])
            + z * (c(SIN_C[2]) + z * (c(SIN_C[3]) + z * (c(SIN_C[4]) + z * c(SIN_C[5])))));
    let pc = c(COS_C[0])
        + z * (c(COS_C[1])
            + z * (c(COS_C[2]) + z * (c(COS_C[3]) + z * (c(COS_C[4]) + z * c(COS_C[5])))));
    (ps, pc)
}

/// [`sin_cos_reduced`] for `|x| <= 0.78` ([`SIN_COS_SMALL_MAX`]), with the
/// reduction's identities applied: `k = +0` (quadrant 0), `r = x + 0` (a
/// `-0` becomes `+0`, as the reduction makes it), `lo = +0`; then
/// `lo (1 - hz)` is `+0`, `r lo` is a signed zero, and adding or
/// subtracting them leaves every sum's bits unchanged (the sums they enter
/// are nonzero or `+0` either way). Branch-free, and written over any
/// [`Real`] so that the lanes' form is packed arithmetic throughout (each
/// lane the `f64` operations, hence the `f64` bits).
#[inline(always)]
fn sin_cos_small<T: Real>(x: T) -> (T, T) {
    let r = x + T::splat(0.0);
    let z = r * r;
    let (ps, pc) = sin_cos_poly(z);
    let hz = T::splat(0.5) * z;
    let s = r + r * z * ps;
    let one = T::splat(1.0);
    let w = one - hz;
    let c = w + (((one - w) - hz) + z * z * pc);
    (s, c)
}

/// [`sin_cos`] without the range tests (branch-free, so the compiler can
/// vectorize it over lanes); valid for `|x| <= 1e5`.
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    let t = x * FRAC_2_PI + ROUND_MAGIC;
    let k = t - ROUND_MAGIC;
    let quadrant = t.to_bits() & 3;
    // r = hi + lo: `x - k P1` and `k P2` are exact; their difference is
    // split into its rounded value and error (Knuth's two-sum), and the
    // error and `k P3` go to `lo`.
    let a = x - k * PIO2_1;
    let b = k * PIO2_2;
    let d = a - b;
    let bv = a - d;
    let err = (a - (d + bv)) + (bv - b);
    let tail = err - k * PIO2_3;
    let r = d + tail;
    let lo = tail - (r - d);
    let z = r * r;
    let (ps, pc) = sin_cos_poly(z);
    let hz = 0.5 * z;
    // sin(r + lo) = sin r + lo cos r to first order in lo.
    let s = r + (r * z * ps + lo * (1.0 - hz));
    let w = 1.0 - hz;
    // cos(r + lo) = cos r - lo sin r to first order in lo.
    let c = w + (((1.0 - w) - hz) + (z * z * pc - r * lo));
    // Quadrant 1 and 3 swap the pair; sin is negated in quadrants 2 and 3,
    // cos in 1 and 2 (bit masks, no branch).
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let s2 = (sb & !swap) | (cb & swap);
    let c2 = (cb & !swap) | (sb & swap);
    let sign = 1u64 << 63;
    let sin_neg = (quadrant & 2) << 62;
    let cos_neg = ((quadrant + 1) & 2) << 62;
    (
        f64::from_bits(s2 ^ (sin_neg & sign)),
        f64::from_bits(c2 ^ (cos_neg & sign)),
    )
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        f(self, other)
    }
    #[inline(always)]
    fn zip3_map(self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> f64) -> Self {
        f(self, b, c)
    }
    #[inline(always)]
    fn any_nonzero(self) -> bool {
        self != 0.0
    }
    #[inline(always)]
    fn any(self, f: impl Fn(f64) -> bool) -> bool {
        f(self)
    }
    #[inline(always)]
    fn all3(self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> bool) -> bool {
        f(self, b, c)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sin_cos(self)
    }
}

/// [`LANES`] independent `f64` values operated on element-wise (module docs).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Lanes(pub [f64; LANES]);

impl Lanes {
    /// Lanes from a function of the lane index.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(std::array::from_fn(f))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, o: Lanes) -> Lanes {
                Lanes(std::array::from_fn(|l| self.0[l] $op o.0[l]))
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        Lanes(self.0.map(|x| -x))
    }
}

impl Real for Lanes {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; LANES])
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Lanes(self.0.map(f))
    }
    #[inline(always)]
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Lanes(std::array::from_fn(|l| f(self.0[l], other.0[l])))
    }
    #[inline(always)]
    fn zip3_map(self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> f64) -> Self {
        Lanes(std::array::from_fn(|l| f(self.0[l], b.0[l], c.0[l])))
    }
    #[inline(always)]
    fn any_nonzero(self) -> bool {
        self.0.iter().any(|&x| x != 0.0)
    }
    #[inline(always)]
    fn any(self, f: impl Fn(f64) -> bool) -> bool {
        self.0.iter().fold(false, |a, &x| a | f(x))
    }
    #[inline(always)]
    fn all3(self, b: Self, c: Self, f: impl Fn(f64, f64, f64) -> bool) -> bool {
        (0..LANES).fold(true, |a, l| a & f(self.0[l], b.0[l], c.0[l]))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        // Every lane branch-free: all lanes small (the usual case) without
        // the reduction (the same bits, `sin_cos`), otherwise reduced, and
        // then the rare lanes out of the reduced range again with the scalar
        // function's fallback.
        let mut s = [0.0; LANES];
        let mut c = [0.0; LANES];
        if self
            .0
            .iter()
            .fold(true, |a, x| a & (x.abs() <= SIN_COS_SMALL_MAX))
        {
            return sin_cos_small(self);
        }
        for l in 0..LANES {
            (s[l], c[l]) = sin_cos_reduced(self.0[l]);
        }
        if self.0.iter().any(|x| x.abs() > SIN_COS_REDUCED_MAX) {
            for l in 0..LANES {
                (s[l], c[l]) = sin_cos(self.0[l]);
            }
        }
        (Lanes(s), Lanes(c))
    }
}

/// A 3-vector of [`Real`] components (frame given by the caller).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct V3<T> {
    /// x component.
    pub x: T,
    /// y component.
    pub y: T,
    /// z component.
    pub z: T,
}

impl<T: Real> V3<T> {
    /// The vector `(x, y, z)`.
    #[inline(always)]
    pub fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }
    /// The zero vector.
    #[inline(always)]
    pub fn zeros() -> Self {
        Self::splat([0.0; 3])
    }
    /// The same `f64` vector in every lane.
    #[inline(always)]
    pub fn splat(v: [f64; 3]) -> Self {
        Self::new(T::splat(v[0]), T::splat(v[1]), T::splat(v[2]))
    }
    /// Cross product `self x o`.
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Dot product, summed x, y, z in that order.
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Squared norm.
    #[inline(always)]
    pub fn norm_squared(self) -> T {
        self.dot(self)
    }
    /// Every component times `k`.
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }
}

impl<T: Real> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Real> Neg for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

/// A 3 x 3 matrix of [`Real`] entries, by rows.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct M3<T> {
    /// The rows.
    pub rows: [V3<T>; 3],
}

impl<T: Real> M3<T> {
    /// The matrix with the given rows.
    #[inline(always)]
    pub fn from_rows(rows: [V3<T>; 3]) -> Self {
        Self { rows }
    }
    /// The same `f64` matrix (`m[r][c]`) in every lane.
    #[inline(always)]
    pub fn splat(m: [[f64; 3]; 3]) -> Self {
        Self::from_rows(m.map(V3::splat))
    }
    /// Entry at row `r`, column `c`.
    #[inline(always)]
    pub fn at(&self, r: usize, c: usize) -> T {
        let row = &self.rows[r];
        match c {
            0 => row.x,
            1 => row.y,
            _ => row.z,
        }
    }
    /// `M v`.
    #[inline(always)]
    pub fn mul_vec(&self, v: V3<T>) -> V3<T> {
        V3::new(
            self.rows[0].dot(v),
            self.rows[1].dot(v),
            self.rows[2].dot(v),
        )
    }
    /// `M^T v`, each component summed over the rows in order.
    #[inline(always)]
    pub fn tr_mul_vec(&self, v: V3<T>) -> V3<T> {
        let [r0, r1, r2] = self.rows;
        V3::new(
            r0.x * v.x + r1.x * v.y + r2.x * v.z,
            r0.y * v.x + r1.y * v.y + r2.y * v.z,
            r0.z * v.x + r1.z * v.y + r2.z * v.z,
        )
    }
}

#[cfg(test)]
// The platform's sin and cos: the independent reference of the polynomials.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    fn lanes(a: [f64; LANES]) -> Lanes {
        Lanes(a)
    }

    /// Every lane of a lane computation has the bits of the scalar
    /// computation on that lane's inputs.
    #[test]
    fn lanes_are_the_scalar_computation_bit_for_bit() {
        let a = [0.1, -2.5e-300, 7.0e10, f64::NAN];
        let b = [3.0, 1.0e-10, -0.0, 2.0];
        let f = |x: V3<f64>, y: V3<f64>| x.cross(y).dot(x) / (y.norm_squared() + 1.0);
        let g =
            |x: V3<Lanes>, y: V3<Lanes>| x.cross(y).dot(x) / (y.norm_squared() + Lanes::splat(1.0));
        let va = V3::new(lanes(a), lanes(b), lanes(a).map(f64::sqrt));
        let vb = V3::new(lanes(b), lanes(a), -lanes(a));
        let r = g(va, vb);
        for l in 0..LANES {
            let sa = V3::new(a[l], b[l], a[l].sqrt());
            let sb = V3::new(b[l], a[l], -a[l]);
            let want = f(sa, sb);
            if want.is_nan() {
                // NaN payloads are not specified; NaN stays NaN.
                assert!(r.0[l].is_nan(), "lane {l}");
            } else {
                assert_eq!(r.0[l].to_bits(), want.to_bits(), "lane {l}");
            }
        }
        let x = [0.3, -2.0e5, 7.5, f64::NAN];
        let (s, c) = lanes(x).sin_cos();
        for l in 0..3 {
            assert_eq!(s.0[l].to_bits(), sin_cos(x[l]).0.to_bits());
            assert_eq!(c.0[l].to_bits(), sin_cos(x[l]).1.to_bits());
        }
        assert!(s.0[3].is_nan() && c.0[3].is_nan());
    }

    /// Distance in ulps between two finite values of the same sign region.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let b = v.to_bits() as i64;
            if b < 0 { i64::MIN - b } else { b }
        };
        key(a).abs_diff(key(b))
    }

    /// Against the platform's `sin`/`cos` (glibc: correctly rounded in
    /// nearly every case): at most 1 ulp apart over many angles, including
    /// the quadrant boundaries, tiny and large arguments; `sin^2 + cos^2 = 1`
    /// to 2 ulps; exact at 0 and odd in `x`.
    /// The kernels' coefficients are fdlibm's: its source gives each as a
    /// decimal and as its IEEE-754 words (the constants are the words), and
    /// the two agree.
    #[test]
    #[allow(clippy::excessive_precision)]
    fn kernel_coefficients_are_fdlibms() {
        let sin = [
            -1.66666666666666324348e-01,
            8.33333333332248946124e-03,
            -1.98412698298579493134e-04,
            2.75573137070700676789e-06,
            -2.50507602534068634195e-08,
            1.58969099521155010221e-10,
        ];
        let cos = [
            4.16666666666666019037e-02,
            -1.38888888888741095749e-03,
            2.48015872894767294178e-05,
            -2.75573143513906633035e-07,
            2.08757232129817482790e-09,
            -1.13596475577881948265e-11,
        ];
        assert_eq!(SIN_C.map(f64::to_bits), sin.map(f64::to_bits));
        assert_eq!(COS_C.map(f64::to_bits), cos.map(f64::to_bits));
    }

    #[test]
    fn sin_cos_within_an_ulp() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut uniform =
            |a: f64| ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * a;
        let mut xs: Vec<f64> = (0..200_000).map(|_| uniform(8.0)).collect();
        xs.extend((0..50_000).map(|_| uniform(1.0e5)));
        xs.extend((0..20_000).map(|_| uniform(1e-3)));
        // The pendulum's range (no reduction), densely.
        xs.extend((0..200_000).map(|_| uniform(SIN_COS_SMALL_MAX)));
        for k in -40..=40 {
            let b = k as f64 * std::f64::consts::FRAC_PI_4;
            xs.extend([b, b.next_up(), b.next_down()]);
        }
        xs.extend([1e-300, 5e-324, 0.5, 1.0, 2.0, 1.0e5, -1.0e5, 3.0e5, 1e10]);
        let mut worst = (0, 0.0);
        for &x in &xs {
            let (s, c) = sin_cos(x);
            for (got, want) in [(s, x.sin()), (c, x.cos())] {
                // Near a zero of the function an absolute error of an ulp of
                // the argument's reduction is what any method reaches.
                if want.abs() < 1e-9 {
                    assert!((got - want).abs() < 1e-15 * x.abs().max(1.0), "x = {x}");
                    continue;
                }
                let u = ulps(got, want);
                if u > worst.0 {
                    worst = (u, x);
                }
            }
            assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON, "x = {x}");
        }
        assert!(worst.0 <= 1, "{} ulps at x = {}", worst.0, worst.1);
        assert_eq!(sin_cos(0.0).0.to_bits(), 0.0f64.to_bits());
        assert_eq!(sin_cos(0.0).1.to_bits(), 1.0f64.to_bits());
        for x in [0.1, 1.7, 3.3, 6.0] {
            assert_eq!(sin_cos(-x).0.to_bits(), (-sin_cos(x).0).to_bits());
            assert_eq!(sin_cos(-x).1.to_bits(), sin_cos(x).1.to_bits());
        }
        assert!(sin_cos(f64::INFINITY).0.is_nan() && sin_cos(f64::NAN).1.is_nan());
    }

    /// The short form for small arguments has the reduced form's bits
    /// (what lets [`sin_cos`] and the lanes take it without changing any
    /// result): random and edge arguments up to [`SIN_COS_SMALL_MAX`], signed
    /// zeros, subnormals, and a check that the reduction is the identity
    /// there (`k = 0`).
    #[test]
    fn small_path_has_the_reduced_bits() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut xs: Vec<f64> = Vec::new();
        for scale in [SIN_COS_SMALL_MAX, 0.1, 1e-4, 1e-9, 1e-160, 1e-300] {
            xs.extend((0..100_000).map(|_| {
                ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
            }));
        }
        let m = SIN_COS_SMALL_MAX;
        xs.extend([0.0, -0.0, 5e-324, -5e-324, 1e-308, m, -m, m.next_down()]);
        for &x in &xs {
            assert!((x * FRAC_2_PI).abs() < 0.5, "x = {x}: k would not be 0");
            let (a, b) = (sin_cos_small(x), sin_cos_reduced(x));
            assert_eq!(a.0.to_bits(), b.0.to_bits(), "sin, x = {x:e}");
            assert_eq!(a.1.to_bits(), b.1.to_bits(), "cos, x = {x:e}");
            assert_eq!(sin_cos(x).0.to_bits(), b.0.to_bits(), "x = {x:e}");
        }
        // The lanes, all small and one lane not, agree with the scalar form.
        for x in [[0.3, -0.2, 0.0, 1e-5], [0.3, -0.2, 0.9, 1e-5]] {
            let (s, c) = lanes(x).sin_cos();
            for l in 0..LANES {
                assert_eq!(s.0[l].to_bits(), sin_cos_reduced(x[l]).0.to_bits());
                assert_eq!(c.0[l].to_bits(), sin_cos_reduced(x[l]).1.to_bits());
            }
        }
    }

    /// `M v` and `M^T v` against the definitions.
    #[test]
    fn matrix_products() {
        let m = M3::<f64>::splat([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 10.0]]);
        let v = V3::new(1.0, -1.0, 2.0);
        let mv = m.mul_vec(v);
        let bits = |v: V3<f64>| [v.x, v.y, v.z].map(f64::to_bits);
        let want = |a: [f64; 3]| a.map(f64::to_bits);
        assert_eq!(bits(mv), want([5.0, 11.0, 19.0]));
        let mt = m.tr_mul_vec(v);
        assert_eq!(bits(mt), want([11.0, 13.0, 17.0]));
        let e = V3::new(1.0, 0.0, 0.0).cross(V3::new(0.0, 1.0, 0.0));
        assert_eq!(bits(e), want([0.0, 0.0, 1.0]));
        assert_eq!(m.at(2, 1).to_bits(), 8.0f64.to_bits());
    }
}
