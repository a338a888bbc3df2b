//! Gen_Mark's realism options do what they say, each in physical units, at a fixed seed.

use um2as_core::model::builtin;
use um2as_genmark::realism::{Realism, apply};
use um2as_genmark::test8;
use um2as_tests::markers;

fn clean() -> um2as_core::trial::Trial {
    markers(&builtin::thesis(), &test8::motion(50.0))
}

/// Gaussian noise of σ = 2 mm: the sample SD over 36 × 22 × 3 = 2376 coordinates lies within
/// 4 standard errors (σ·4/√(2n) ≈ 0.12 mm) of 2 mm, and its mean within 4·σ/√n ≈ 0.16 mm of 0.
#[test]
fn noise_has_the_requested_standard_deviation() {
    let t = clean();
    let noisy = apply(
        &t,
        &Realism {
            noise_mm: 2.0,
            seed: 5,
            ..Default::default()
        },
    );
    let d: Vec<f64> = noisy
        .positions()
        .iter()
        .zip(t.positions())
        .map(|(a, b)| a - b)
        .collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!(mean.abs() < 4.0 * 2.0 / n.sqrt(), "mean {mean}");
    assert!((sd - 2.0).abs() < 4.0 * 2.0 / (2.0 * n).sqrt(), "sd {sd}");
}

/// Dropout makes whole-marker gaps of the requested length (shorter only at the trial's end).
#[test]
fn dropout_makes_gaps_of_the_given_length() {
    let t = clean();
    let holed = apply(
        &t,
        &Realism {
            dropout: 0.02,
            gap_frames: 4,
            seed: 9,
            ..Default::default()
        },
    );
    let mut gaps = 0;
    for m in 0..t.markers() {
        let missing: Vec<bool> = (0..t.frames())
            .map(|f| holed.position(f, m)[0].is_nan())
            .collect();
        for f in 0..t.frames() {
            let p = holed.position(f, m);
            assert_eq!(
                p[0].is_nan(),
                p[2].is_nan(),
                "all three coordinates go together"
            );
        }
        let mut f = 0;
        while f < missing.len() {
            if missing[f] {
                let len = missing[f..].iter().take_while(|x| **x).count();
                assert!(
                    len % 4 == 0 || f + len == missing.len(),
                    "marker {m}: gap of {len} at {f}"
                );
                gaps += 1;
                f += len;
            } else {
                f += 1;
            }
        }
    }
    assert!(gaps > 0);
}

/// Soft-tissue drift: bounded by its amplitude (two sinusoids of weight ≤ 0.5 each) and smooth
/// (at 50 Hz and at most 1 Hz, one frame changes it by at most 2π·1 Hz/50 Hz·A ≈ 0.13·A).
#[test]
fn soft_tissue_drift_is_bounded_and_smooth() {
    let t = clean();
    let a = 10.0;
    let drifted = apply(
        &t,
        &Realism {
            soft_tissue_mm: a,
            seed: 2,
            ..Default::default()
        },
    );
    let n = 3 * t.markers();
    let d: Vec<f64> = drifted
        .positions()
        .iter()
        .zip(t.positions())
        .map(|(x, y)| x - y)
        .collect();
    assert!(
        d.iter().all(|x| x.abs() <= a + 1e-9),
        "bounded by the amplitude"
    );
    assert!(d.iter().any(|x| x.abs() > 0.3 * a), "and not negligible");
    for f in 1..t.frames() {
        for k in 0..n {
            let step = (d[f * n + k] - d[(f - 1) * n + k]).abs();
            assert!(step <= 0.13 * a, "frame {f}: step {step} mm");
        }
    }
}
