//! The arithmetic of one marker-frame, shared by both loop shapes of [`super`]: operation for
//! operation that of [`triangulate`](crate::triangulate::triangulate), except that a view the
//! camera does not have is masked to zero instead of skipped.

use crate::dlt::in_focal_plane;
use crate::triangulate::{det3, singular};

/// All ones or all zeros: a condition per lane that costs one `and` to apply.
pub(super) type Mask = u64;

/// All ones where `b`.
#[inline(always)]
pub(super) fn mask(b: bool) -> Mask {
    Mask::from(b).wrapping_neg()
}

/// `x` where `mask` is all ones, `+0.0` where it is zero.
#[inline(always)]
pub(super) fn masked(x: f64, mask: Mask) -> f64 {
    f64::from_bits(x.to_bits() & mask)
}

/// `x` where `ok` is all ones, NaN where it is zero.
#[inline(always)]
fn or_nan(x: f64, ok: Mask) -> f64 {
    f64::from_bits((x.to_bits() & ok) | (f64::NAN.to_bits() & !ok))
}

/// `x.is_finite()`, written as a float comparison so that it vectorises without 64-bit integer
/// comparisons (which SSE2 lacks).
#[inline(always)]
pub(super) fn finite(x: f64) -> bool {
    x.abs() <= f64::MAX
}

/// The normal equations `AᵀA·p = Aᵀb` of one marker-frame, accumulated view by view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct NormalEq {
    /// `AᵀA`, symmetric: the entries xx, xy, xz, yy, yz, zz.
    pub(super) ata: [f64; 6],
    /// `Aᵀb`.
    pub(super) atb: [f64; 3],
    /// Views used, counted in `f64` (exact).
    pub(super) used: f64,
}

impl NormalEq {
    /// No view yet.
    pub(super) const ZERO: Self = Self {
        ata: [0.0; 6],
        atb: [0.0; 3],
        used: 0.0,
    };

    /// Adds one camera's two rows (eq. 2.7), both zero where `seen` is zero: `x + 0·0 = x`
    /// for every accumulator, since a sum that starts at `+0.0` is never `-0.0`.
    ///
    /// The rows are formed negated, `u·L9 − L1` for `L1 − u·L9` (one register copy fewer on
    /// SSE2): IEEE subtraction is exactly antisymmetric and the products take one factor from
    /// each of two negated rows (or a negated row and a negated right-hand side), so every
    /// product is bit for bit that of [`triangulate`](crate::triangulate::triangulate) but
    /// perhaps for the sign of a zero, which adding it to a sum that is never `-0.0` forgets.
    #[inline(always)]
    pub(super) fn add_view(&mut self, l: &[f64; 11], u: f64, v: f64, seen: Mask) {
        let rows = [
            (
                [u * l[8] - l[0], u * l[9] - l[1], u * l[10] - l[2]],
                l[3] - u,
            ),
            (
                [v * l[8] - l[4], v * l[9] - l[5], v * l[10] - l[6]],
                l[7] - v,
            ),
        ];
        for (a, b) in rows {
            let (a, b) = (a.map(|a| masked(a, seen)), masked(b, seen));
            self.ata[0] += a[0] * a[0];
            self.ata[1] += a[0] * a[1];
            self.ata[2] += a[0] * a[2];
            self.ata[3] += a[1] * a[1];
            self.ata[4] += a[1] * a[2];
            self.ata[5] += a[2] * a[2];
            for (atb, a) in self.atb.iter_mut().zip(a) {
                *atb += a * b;
            }
        }
        self.used += masked(1.0, seen);
    }

    /// The point by Cramer's rule, and all ones where the system counts as singular (the test
    /// of [`singular`]; the point is then meaningless).
    #[inline(always)]
    pub(super) fn solve(&self) -> ([f64; 3], Mask) {
        let [xx, xy, xz, yy, yz, zz] = self.ata;
        let a = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        let d = det3(&a);
        // The largest |entry|, as `solve3`'s `fold(0.0, f64::max)` over all nine (both skip
        // NaN, which makes `d` NaN and the system singular anyway).
        let mut scale = 0.0;
        for e in self.ata {
            if e.abs() > scale {
                scale = e.abs();
            }
        }
        let inv = 1.0 / d;
        let point = std::array::from_fn(|col| {
            let mut m = a;
            for (row, b) in m.iter_mut().zip(self.atb) {
                row[col] = b;
            }
            det3(&m) * inv
        });
        (point, mask(singular(d, scale)))
    }
}

/// One camera's squared reprojection error of `p`, and all ones where `p` lies in its focal
/// plane (`triangulate`'s `reprojected`, formula for formula); both zero where `seen` is zero.
#[inline(always)]
pub(super) fn reprojection(l: &[f64; 11], p: [f64; 3], u: f64, v: f64, seen: Mask) -> (f64, Mask) {
    let [x, y, z] = p;
    let w = l[8] * x + l[9] * y + l[10] * z + 1.0;
    let off = in_focal_plane(w);
    let r = 1.0 / w;
    let du = (l[0] * x + l[1] * y + l[2] * z + l[3]) * r - u;
    let dv = (l[4] * x + l[5] * y + l[6] * z + l[7]) * r - v;
    (masked(du * du + dv * dv, seen), mask(off) & seen)
}

/// One marker-frame's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Outcome {
    /// The point, NaN unless reconstructed.
    pub(super) point: [f64; 3],
    /// RMS reprojection error over the views used, px; NaN unless reconstructed.
    pub(super) rms_px: f64,
    /// Seen by fewer than two cameras: 1, else 0.
    pub(super) too_few_views: u64,
    /// Seen by two or more but degenerate: 1, else 0.
    pub(super) degenerate: u64,
}

/// The result from the solution `point`, the sum `sq` of squared reprojection errors over the
/// `used` views, and `degenerate` (all ones where singular or in a seeing camera's focal plane),
/// with [`triangulate`](crate::triangulate::triangulate)'s order of checks: too few views first.
#[inline(always)]
pub(super) fn finish(point: [f64; 3], sq: f64, degenerate: Mask, used: f64) -> Outcome {
    let too_few = mask(used < 2.0);
    let degenerate = degenerate & !too_few;
    let ok = !(too_few | degenerate);
    Outcome {
        point: point.map(|c| or_nan(c, ok)),
        rms_px: or_nan((sq / used).sqrt(), ok),
        too_few_views: too_few & 1,
        degenerate: degenerate & 1,
    }
}
