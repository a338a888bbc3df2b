//! Triangulation of many marker-frames at once: the loop behind [`crate::reconstruct`].
//!
//! Marker-frames go through in chunks of [`LANES`], in structure-of-arrays form (one array per
//! quantity, one element per marker-frame), so that the loops over a chunk are straight-line
//! code over contiguous `f64`s that the compiler turns into SIMD; nothing is allocated per
//! marker-frame. With two or three cameras, [`fused`] keeps each marker-frame in registers from
//! its normal equations to its reprojection error; with more, [`passes`] makes one pass over the
//! chunk per camera.
//!
//! Both do, lane by lane, the very operations of [`super::triangulate`] in the same order
//! ([`lane`]): the two rows of eq. 2.7 from each camera's DLT coefficients, the normal
//! equations (eq. 2.11), Cramer's rule with the same singularity test, the focal-plane test of
//! [`Camera::project`] and the RMS error. Rust neither reassociates nor fuses floating-point
//! operations, so the results are bit-identical to [`super::triangulate`]'s. A view the camera
//! does not have is masked to zero instead of skipped, with a bit mask loaded from memory
//! ([`View::seen`]): a mask the compiler can see is a comparison gets turned back into selects
//! on every accumulator, three instructions each on SSE2 instead of one `and`.
//!
//! The loops are compiled for the target's baseline and, on x86-64, twice more, for AVX-512F and
//! for AVX2, the widest the CPU has taken ([`triangulate_all`]): the same bits, four or two
//! times the lanes per instruction and three-operand instructions. On the Sapphire Rapids VM
//! of docs/PERFORMANCE.md the AVX-512F build is 1.07× the AVX2 one, fresh output included.

mod fused;
mod lane;
mod passes;
#[cfg(test)]
mod tests;

use crate::dlt::Camera;
use lane::{Outcome, finite, mask};

/// Marker-frames per chunk: long SIMD loops, while a chunk's arrays (≈ 6 KiB with two cameras)
/// stay in the L1 cache.
const LANES: usize = 64;

/// One value per marker-frame of a chunk.
type Lane = [f64; LANES];

/// Marker-frames that could not be reconstructed, by reason (see
/// [`TriangulationError`](super::TriangulationError)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Failures {
    /// Seen by fewer than two cameras.
    pub(crate) too_few_views: usize,
    /// Singular normal equations, or the point in a seeing camera's focal plane.
    pub(crate) degenerate: usize,
}

/// Triangulates marker-frames `0..rms_px.len()` as [`super::triangulate`] does each: `uv[k]`
/// holds camera `k`'s image coordinates, `(u, v)` interleaved per marker-frame (NaN: not seen).
/// Writes each point to `xyz` (3 values per marker-frame) and its RMS reprojection error to
/// `rms_px`, NaN for both where it fails.
///
/// The loops are compiled three times: for the target's baseline (SSE2 on x86-64), for
/// AVX-512F and for AVX2; the widest the CPU has is taken. The same operations in the same
/// order, only in wider registers (Rust never fuses a multiply and an add), so all give the same
/// bits; `tests` checks it.
///
/// # Panics
/// When `xyz` is not 3 × `rms_px.len()` long, `uv` has not one slice per camera, or a slice is
/// shorter than 2 × `rms_px.len()`.
pub(crate) fn triangulate_all(
    cameras: &[Camera],
    uv: &[&[f64]],
    xyz: &mut [f64],
    rms_px: &mut [f64],
) -> Failures {
    #[cfg(target_arch = "x86_64")]
    {
        let avx512 = std::arch::is_x86_feature_detected!("avx512f");
        if avx512 || std::arch::is_x86_feature_detected!("avx2") {
            #[allow(unsafe_code)]
            // calling the AVX-512F or AVX2 build of the loops, on a CPU that has it
            // SAFETY: `chunks_avx512` only needs AVX-512F and `chunks_avx2` only AVX2; each is
            // called only when the check above found its feature.
            return unsafe {
                if avx512 {
                    chunks_avx512(cameras, uv, xyz, rms_px)
                } else {
                    chunks_avx2(cameras, uv, xyz, rms_px)
                }
            };
        }
    }
    chunks(cameras, uv, xyz, rms_px)
}

/// [`chunks`] compiled for AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn chunks_avx512(
    cameras: &[Camera],
    uv: &[&[f64]],
    xyz: &mut [f64],
    rms_px: &mut [f64],
) -> Failures {
    chunks(cameras, uv, xyz, rms_px)
}

/// [`chunks`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn chunks_avx2(cameras: &[Camera], uv: &[&[f64]], xyz: &mut [f64], rms_px: &mut [f64]) -> Failures {
    chunks(cameras, uv, xyz, rms_px)
}

/// [`triangulate_all`], chunk by chunk. Inlined into both entry points, with everything it
/// calls, so that each is compiled for its instructions.
#[inline(always)]
fn chunks(cameras: &[Camera], uv: &[&[f64]], xyz: &mut [f64], rms_px: &mut [f64]) -> Failures {
    assert_eq!(
        xyz.len(),
        3 * rms_px.len(),
        "3 coordinates per marker-frame"
    );
    assert_eq!(uv.len(), cameras.len(), "one view per camera");
    let mut views = vec![View::default(); cameras.len()];
    let mut solution = Solution::default();
    let mut failures = Failures::default();
    let chunks = xyz.chunks_mut(3 * LANES).zip(rms_px.chunks_mut(LANES));
    for (k, (xyz, rms_px)) in chunks.enumerate() {
        let start = k * LANES;
        for (view, uv) in views.iter_mut().zip(uv) {
            view.load(&uv[2 * start..2 * (start + rms_px.len())]);
        }
        let done = try_fused::<2>(cameras, &views, &mut solution)
            || try_fused::<3>(cameras, &views, &mut solution);
        if !done {
            passes::solve(cameras, &views, &mut solution);
        }
        solution.store(xyz, rms_px, &mut failures);
    }
    failures
}

/// [`fused::solve`] if there are `N` cameras; whether there were.
#[inline(always)]
fn try_fused<const N: usize>(cameras: &[Camera], views: &[View], out: &mut Solution) -> bool {
    match (cameras.try_into(), views.try_into()) {
        (Ok(cameras), Ok(views)) => {
            fused::solve::<N>(cameras, views, out);
            true
        }
        _ => false,
    }
}

/// One camera's image coordinates of a chunk's marker-frames.
#[derive(Clone)]
struct View {
    /// Image coordinates, pixels.
    u: Lane,
    /// Image coordinates, pixels.
    v: Lane,
    /// All ones where the camera sees the marker (`u` and `v` finite), zero elsewhere.
    seen: [lane::Mask; LANES],
}

impl Default for View {
    fn default() -> Self {
        Self {
            u: [f64::NAN; LANES],
            v: [f64::NAN; LANES],
            seen: [0; LANES],
        }
    }
}

impl View {
    /// Takes `(u, v)` pairs, interleaved, for the first `uv.len() / 2` lanes; the lanes past
    /// them are not seen.
    #[inline(always)]
    fn load(&mut self, uv: &[f64]) {
        let n = uv.len() / 2;
        let lanes = self.u.iter_mut().zip(self.v.iter_mut());
        for ((u, v), p) in lanes.zip(uv.chunks_exact(2)) {
            (*u, *v) = (p[0], p[1]);
        }
        self.u[n..].fill(f64::NAN);
        self.v[n..].fill(f64::NAN);
        let lanes = self.u.iter().zip(&self.v);
        for (seen, (&u, &v)) in self.seen.iter_mut().zip(lanes) {
            *seen = mask(finite(u) & finite(v));
        }
    }
}

/// The results of a chunk, one array per quantity (the fields of [`Outcome`]).
struct Solution {
    /// x, y, z; NaN unless reconstructed.
    point: [Lane; 3],
    /// RMS reprojection errors, px; NaN unless reconstructed.
    rms_px: Lane,
    /// 1 where seen by fewer than two cameras.
    too_few_views: [u64; LANES],
    /// 1 where seen by two or more but degenerate.
    degenerate: [u64; LANES],
}

impl Default for Solution {
    fn default() -> Self {
        Self {
            point: [[0.0; LANES]; 3],
            rms_px: [0.0; LANES],
            too_few_views: [0; LANES],
            degenerate: [0; LANES],
        }
    }
}

impl Solution {
    /// Sets lane `j`.
    #[inline(always)]
    fn set(&mut self, j: usize, outcome: Outcome) {
        for (lane, p) in self.point.iter_mut().zip(outcome.point) {
            lane[j] = p;
        }
        self.rms_px[j] = outcome.rms_px;
        self.too_few_views[j] = outcome.too_few_views;
        self.degenerate[j] = outcome.degenerate;
    }

    /// Writes the first `rms_px.len()` lanes and counts their failures.
    #[inline(always)]
    fn store(&self, xyz: &mut [f64], rms_px: &mut [f64], failures: &mut Failures) {
        let len = rms_px.len();
        rms_px.copy_from_slice(&self.rms_px[..len]);
        let [x, y, z] = &self.point;
        for (j, out) in xyz.chunks_exact_mut(3).enumerate() {
            out.copy_from_slice(&[x[j], y[j], z[j]]);
        }
        let sum = |flags: &[u64; LANES]| flags[..len].iter().sum::<u64>() as usize;
        failures.too_few_views += sum(&self.too_few_views);
        failures.degenerate += sum(&self.degenerate);
    }
}
