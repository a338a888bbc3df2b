//! What a real lab adds to perfect markers, each option off by default and seeded.
//!
//! * **Noise**: independent Gaussian noise on every coordinate, standard deviation in mm.
//! * **Dropout**: gaps of `gap_frames` frames (the marker is NaN), each frame starting a gap
//!   with probability `dropout` per marker.
//! * **Soft-tissue artefact**: a smooth drift of every marker relative to the bone, each
//!   coordinate the sum of two sinusoids of random frequency in 0.2–1.0 Hz and random phase,
//!   with peak amplitude `soft_tissue_mm` — the low-frequency, motion-locked error that skin
//!   markers show (Leardini et al. 2005), rather than white noise.

use crate::rng::Rng;
use std::f64::consts::TAU;
use um2as_core::trial::Trial;

/// Realism options; the default adds nothing.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Realism {
    /// Standard deviation of Gaussian noise per coordinate, mm.
    pub noise_mm: f64,
    /// Probability per marker and frame that a gap starts.
    pub dropout: f64,
    /// Length of each gap, frames (1 when 0).
    pub gap_frames: usize,
    /// Peak amplitude of the soft-tissue drift per coordinate, mm.
    pub soft_tissue_mm: f64,
    /// Seed of the random numbers.
    pub seed: u64,
}

impl Realism {
    /// True when the options change nothing.
    pub fn is_off(&self) -> bool {
        self.noise_mm == 0.0 && self.dropout == 0.0 && self.soft_tissue_mm == 0.0
    }
}

/// The trial with the realism applied (positions assumed in mm).
///
/// ```
/// use um2as_genmark::realism::{apply, Realism};
/// use um2as_core::{trial::Trial, units::LengthUnit};
/// let t = Trial::new(vec!["a".into()], 100.0, LengthUnit::Millimetre, vec![0.0; 300]).unwrap();
/// let noisy = apply(&t, &Realism { noise_mm: 1.0, seed: 3, ..Default::default() });
/// assert!(noisy.positions().iter().any(|p| *p != 0.0));
/// ```
pub fn apply(trial: &Trial, r: &Realism) -> Trial {
    if r.is_off() {
        return trial.clone();
    }
    let mut rng = Rng::new(r.seed);
    let (frames, markers) = (trial.frames(), trial.markers());
    let mut xyz = trial.positions().to_vec();
    if r.soft_tissue_mm > 0.0 {
        let waves: Vec<[(f64, f64, f64); 2]> = (0..3 * markers)
            .map(|_| {
                [0, 1].map(|_| {
                    (
                        rng.range(0.2, 1.0),
                        rng.range(0.0, TAU),
                        rng.range(0.3, 0.5),
                    )
                })
            })
            .collect();
        for f in 0..frames {
            let t = trial.time(f);
            for (k, w) in waves.iter().enumerate() {
                let drift: f64 = w
                    .iter()
                    .map(|(fr, ph, a)| a * (TAU * fr * t + ph).sin())
                    .sum();
                xyz[f * 3 * markers + k] += r.soft_tissue_mm * drift;
            }
        }
    }
    if r.noise_mm > 0.0 {
        xyz.iter_mut().for_each(|p| *p += r.noise_mm * rng.normal());
    }
    if r.dropout > 0.0 {
        let gap = r.gap_frames.max(1);
        for m in 0..markers {
            let mut f = 0;
            while f < frames {
                if rng.uniform() < r.dropout {
                    for g in f..(f + gap).min(frames) {
                        xyz[(g * markers + m) * 3..(g * markers + m) * 3 + 3].fill(f64::NAN);
                    }
                    f += gap;
                } else {
                    f += 1;
                }
            }
        }
    }
    Trial::new(trial.labels().to_vec(), trial.rate_hz(), trial.unit(), xyz)
        .map(|t| t.with_first_frame(trial.first_frame()))
        .unwrap_or_else(|_| trial.clone())
}
