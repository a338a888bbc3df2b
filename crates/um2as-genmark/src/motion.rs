//! Joint motion: the ground truth that Gen_Mark turns into markers.

use crate::rng::Rng;
use std::f64::consts::PI;

/// Reported joint angles per frame (radians, with each joint's signs as the core reports them):
/// `frames × joints × (φ, θ, ψ)`, frame-major; plus an optional path of the root segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Joint ids, in column order.
    pub joints: Vec<String>,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Radians, `frames × joints × 3`.
    pub angles: Vec<f64>,
    /// Lab translation of the root segment per frame (in the trial's length unit), or `None`
    /// for a root fixed in the lab (the thesis's thorax).
    pub root_path: Option<Vec<[f64; 3]>>,
}

impl Motion {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        if self.joints.is_empty() {
            0
        } else {
            self.angles.len() / (3 * self.joints.len())
        }
    }

    /// `[φ, θ, ψ]` of one joint in one frame, radians.
    pub fn get(&self, frame: usize, joint: usize) -> [f64; 3] {
        let k = 3 * (frame * self.joints.len() + joint);
        [self.angles[k], self.angles[k + 1], self.angles[k + 2]]
    }

    /// Column of a joint id.
    pub fn column(&self, id: &str) -> Option<usize> {
        self.joints.iter().position(|j| j == id)
    }
}

/// Limits of one rotation of a random smooth trajectory, radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Centre of the motion.
    pub centre: f64,
    /// Largest excursion from the centre.
    pub amplitude: f64,
}

/// A smooth random trajectory for each joint: per rotation, a sum of three sinusoids of random
/// frequency (0.1–1.5 Hz), phase and amplitude, scaled to stay inside its [`Range`].
pub fn random_smooth(
    joints: &[String],
    ranges: &[[Range; 3]],
    frames: usize,
    rate_hz: f64,
    seed: u64,
) -> Motion {
    let mut rng = Rng::new(seed);
    let mut waves = Vec::new();
    for r in ranges {
        for rot in r {
            let parts: Vec<(f64, f64, f64)> = (0..3)
                .map(|_| {
                    (
                        rng.range(0.1, 1.5),
                        rng.range(0.0, 2.0 * PI),
                        rng.range(0.2, 1.0),
                    )
                })
                .collect();
            let total: f64 = parts.iter().map(|p| p.2).sum();
            waves.push((rot.centre, rot.amplitude / total, parts));
        }
    }
    let mut angles = Vec::with_capacity(frames * joints.len() * 3);
    for f in 0..frames {
        let t = f as f64 / rate_hz;
        for (c, k, parts) in &waves {
            angles.push(
                c + k * parts
                    .iter()
                    .map(|(fr, ph, a)| a * (2.0 * PI * fr * t + ph).sin())
                    .sum::<f64>(),
            );
        }
    }
    Motion {
        joints: joints.to_vec(),
        rate_hz,
        angles,
        root_path: None,
    }
}
