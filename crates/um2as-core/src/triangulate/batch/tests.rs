//! The vector builds of the loops (AVX-512F, AVX2) give the same bits as the baseline build
//! (a build the CPU lacks is not run, and on a CPU with neither this checks nothing). That the
//! loops give the bits of the one-marker `triangulate` is checked through `reconstruct` in
//! `tests/triangulation_batch.rs`.

use super::{Failures, chunks, triangulate_all};
#[cfg(target_arch = "x86_64")]
use super::{chunks_avx2, chunks_avx512};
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

/// The builds this CPU can run, by name: the baseline, the detected one, and each vector build.
fn builds() -> Vec<(&'static str, Entry)> {
    let mut builds: Vec<(&'static str, Entry)> = vec![("detected", triangulate_all)];
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            #[allow(unsafe_code)] // calling the AVX-512F build, on a CPU that has it
            // SAFETY: `chunks_avx512` only needs AVX-512F, which the check above found.
            builds.push(("avx512", |c, u, x, r| unsafe { chunks_avx512(c, u, x, r) }));
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            #[allow(unsafe_code)] // calling the AVX2 build, on a CPU that has it
            // SAFETY: `chunks_avx2` only needs AVX2, which the check above found.
            builds.push(("avx2", |c, u, x, r| unsafe { chunks_avx2(c, u, x, r) }));
        }
    }
    builds
}

#[test]
fn vector_and_baseline_builds_agree_to_the_bit() {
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
            let baseline = run(chunks, &cams, &uv);
            for (name, build) in builds() {
                let other = run(build, &cams, &uv);
                assert_eq!(
                    baseline, other,
                    "{name}: {cameras} cameras, {n} marker-frames"
                );
            }
            failures.too_few_views += baseline.2.too_few_views;
            failures.degenerate += baseline.2.degenerate;
        }
    }
    assert!(
        failures.too_few_views > 0 && failures.degenerate > 0,
        "{failures:?}"
    );
}
