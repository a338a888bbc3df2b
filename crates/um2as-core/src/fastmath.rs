//! An `atan2` that the compiler can vectorise: branch-free range reduction to
//! |x| ≤ tan(π/8) (one division), then a polynomial for `atan` there, so that a loop over a
//! slice of angles compiles to SIMD code with no calls into libm. Accurate to a few units in
//! the last place (≤ 5e-16 rad; tested against `f64::atan2`).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// atan(x) = x + x·z·g(z) with z = x² and g this polynomial in z (highest degree first),
/// fitted by Chebyshev interpolation on [0, tan²(π/8)]: relative error of `atan` about 1e-16
/// when evaluated in doubles. `scripts/fit_atan.py` (mpmath) computes and checks them. A
/// polynomial, not Cephes' rational function, so that `atan2` divides once, not twice.
const ATAN: [f64; 11] = [
    -0.019_176_887_119_062_26,
    0.039_231_658_295_587_19,
    -0.050_854_497_379_402_6,
    0.058_581_489_128_022_1,
    -0.066_645_114_473_819_48,
    0.076_921_831_908_260_87,
    -0.090_909_045_781_239_03,
    0.111_111_110_152_563_61,
    -0.142_857_142_846_665_42,
    0.199_999_999_999_955_2,
    -0.333_333_333_333_333_3,
];
const TAN_PI_8: f64 = 0.414_213_562_373_095_05;

/// `if m { a } else { b }` as bit operations, which the compiler vectorises even for baseline
/// x86-64 (SSE2 has no blend instruction, so a `select` there makes the cost model give up).
#[inline(always)]
pub(crate) fn select(m: bool, a: f64, b: f64) -> f64 {
    let k = u64::from(m).wrapping_neg();
    f64::from_bits((a.to_bits() & k) | (b.to_bits() & !k))
}

/// `atan(lo / hi)` for `0 ≤ lo ≤ hi`, `hi > 0`: above tan(π/8) by way of
/// atan(t) = π/4 + atan((t − 1)/(t + 1)), with (t − 1)/(t + 1) = (lo − hi)/(lo + hi), so that
/// one division reduces the argument.
#[inline(always)]
fn atan_ratio(lo: f64, hi: f64) -> f64 {
    let big = lo > TAN_PI_8 * hi;
    let x = select(big, lo - hi, lo) / select(big, lo + hi, hi);
    let base = select(big, FRAC_PI_4, 0.0);
    let z = x * x;
    base + (z * poly(z)).mul_add(x, x)
}

/// The polynomial [`ATAN`] at `z`, by Estrin's scheme: pairs of terms, then pairs of pairs,
/// so that the chain of dependent operations is 7 long instead of Horner's 20 (a vector loop
/// of `atan2` waits on that chain, not on the number of operations).
#[inline(always)]
fn poly(z: f64) -> f64 {
    // a[i] is the coefficient of z^i.
    let a = |i: usize| ATAN[10 - i];
    let (z2, pair) = (z * z, |i: usize| a(i + 1).mul_add(z, a(i)));
    let z4 = z2 * z2;
    let q0 = pair(2).mul_add(z2, pair(0));
    let q1 = pair(6).mul_add(z2, pair(4));
    let q2 = a(10).mul_add(z2, pair(8));
    q2.mul_add(z4 * z4, q1.mul_add(z4, q0))
}

/// The angle of the point (x, y), in [−π, π], like `f64::atan2`; `(±0, ±0)` gives ±0 and NaN
/// gives NaN.
///
/// ```
/// use um2as_core::fastmath::atan2;
/// assert!((atan2(1.0, -1.0) - 0.75 * std::f64::consts::PI).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (lo, hi) = (select(swap, ax, ay), select(swap, ay, ax));
    // Computed unconditionally (0/0 gives NaN, replaced), so that a loop of this vectorises.
    let a = atan_ratio(lo, hi);
    let mut r = select(hi == 0.0, 0.0, a);
    r = select(swap, FRAC_PI_2 - r, r);
    r = select(x < 0.0, PI - r, r);
    r.copysign(y)
}

/// `out[k] = atan2(y[k], x[k])` over slices of equal length (the shortest decides).
pub fn atan2_slice(y: &[f64], x: &[f64], out: &mut [f64]) {
    for ((o, y), x) in out.iter_mut().zip(y).zip(x) {
        *o = atan2(*y, *x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_std_atan2_to_a_few_ulp() {
        let mut worst: f64 = 0.0;
        let mut s = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for k in 0..200_000 {
            let scale = 10f64.powi((k % 13) - 6);
            let (y, x) = (next() * scale, next());
            worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
        }
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (-1e-300, 1.0),
            (1.0, 1e-300),
        ] {
            worst = worst.max((atan2(y, x) - f64::atan2(y, x)).abs());
        }
        assert!(worst < 5e-16, "worst {worst:e}");
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
    }
}
