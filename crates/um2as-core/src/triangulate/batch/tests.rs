//! The AVX2 build of the loops gives the same bits as the baseline build (on a CPU without
//! AVX2 both calls take the baseline, and this checks nothing). That the loops give the bits of
//! the one-marker `triangulate` is checked through `reconstruct` in `tests/triangulation_batch.rs`.

use super::{Failures, chunks, triangulate_all};
use crate::dlt::Camera;

/// Numbers in [-1, 1) from a fixed seed (xorshift64), so that the test needs no dependency.
struct Numbers(u64);

impl Numbers {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Bits of every output, and the failures.
type Run = (Vec<u64>, Vec<u64>, Failures);

/// [`triangulate_all`] or [`chunks`].
type Entry = fn(&[Camera], &[&[f64]], &mut [f64], &mut [f64]) -> Failures;

/// `f` on these cameras and views.
fn run(f: Entry, cameras: &[Camera], uv: &[Vec<f64>]) -> Run {
    let n = uv[0].len() / 2;
    let (mut xyz, mut rms_px) = (vec![0.0; 3 * n], vec![0.0; n]);
    let uv: Vec<&[f64]> = uv.iter().map(Vec::as_slice).collect();
    let failures = f(cameras, &uv, &mut xyz, &mut rms_px);
    let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect();
    (bits(xyz), bits(rms_px), failures)
}

#[test]
fn avx2_and_baseline_builds_agree_to_the_bit() {
    let mut r = Numbers(0x9E37_79B9_7F4A_7C15);
    let mut failures = Failures::default();
    for cameras in 2..=5 {
        for n in [1, 63, 64, 65, 200, 1000] {
            let mut cams: Vec<Camera> = (0..cameras)
                .map(|_| Camera {
                    l: std::array::from_fn(|k| 1000f64.powi(if k < 8 { 1 } else { -1 }) * r.next()),
                })
                .collect();
            // Image coordinates unrelated to the cameras are as good a test of the arithmetic
            // as real ones; a fifth of them missing.
            let mut uv: Vec<Vec<f64>> = (0..cameras)
                .map(|_| {
                    (0..2 * n)
                        .map(|_| match r.next() {
                            x if x > 0.6 => f64::NAN,
                            x => 500.0 * x,
                        })
                        .collect()
                })
                .collect();
            if n == 200 {
                // The same camera twice with the same views: parallel rays.
                cams[1] = cams[0];
                uv[1] = uv[0].clone();
            }
            let (baseline, detected) = (run(chunks, &cams, &uv), run(triangulate_all, &cams, &uv));
            assert_eq!(baseline, detected, "{cameras} cameras, {n} marker-frames");
            failures.too_few_views += baseline.2.too_few_views;
            failures.degenerate += baseline.2.degenerate;
        }
    }
    assert!(
        failures.too_few_views > 0 && failures.degenerate > 0,
        "{failures:?}"
    );
}
