//! TEST8 (thesis §4.4, Table D.1): the thesis's test angles for all eight joints.
//!
//! Every angle starts at −2° and changes by ±3° or ±5° per frame for 36 frames, so frame `k`
//! (from 1) holds `−2 + k·step`. Table D.1 lists each angle's first and last value; rows 1–4
//! and 8 are self-consistent. Rows 5–7 (ankle, shoulder, elbow) are garbled in the scanned
//! thesis: their *first* values (−7, −5, 1; 3, 1, −5; 1, 3, −7) are all values the rule can
//! give (−2 + step for a step of −5, −3, +3, +5), while their last values are not consistent
//! (e.g. "−7 to −110" mixes the −5° and −3° steps, and "3 to −178" is no value of the rule).
//! They are therefore reconstructed from their first values: step = first + 2. Rows 6 and 7
//! then equal rows 2 and 3, as row 4 equals row 1.

use crate::motion::Motion;
use um2as_core::model::builtin::THESIS_JOINTS;

/// Frames in TEST8.
pub const FRAMES: usize = 36;

/// The value at frame 0 (before the first step), degrees.
pub const START: f64 = -2.0;

/// Degrees per frame of (φ, θ, ψ) for each joint, C7-T1 … wrist (Table D.1; rows 5–7
/// reconstructed as the module docs say).
pub const STEPS: [[f64; 3]; 8] = [
    [-3.0, -5.0, 5.0],
    [5.0, 3.0, -3.0],
    [3.0, 5.0, -5.0],
    [-3.0, -5.0, 5.0],
    [-5.0, -3.0, 3.0],
    [5.0, 3.0, -3.0],
    [3.0, 5.0, -5.0],
    [5.0, 3.0, 3.0],
];

/// Table D.1 as printed: first and last value of (φ, θ, ψ) per row; rows 5–7 are garbled.
pub const TABLE_D1_PRINTED: [[(f64, f64); 3]; 8] = [
    [(-5.0, -110.0), (-7.0, -182.0), (3.0, 178.0)],
    [(3.0, 178.0), (1.0, 106.0), (-5.0, -110.0)],
    [(1.0, 106.0), (3.0, 178.0), (-7.0, -182.0)],
    [(-5.0, -110.0), (-7.0, -182.0), (3.0, 178.0)],
    [(-7.0, -110.0), (-5.0, 106.0), (1.0, 178.0)],
    [(3.0, 106.0), (1.0, -110.0), (-5.0, 106.0)],
    [(1.0, 178.0), (3.0, -178.0), (-7.0, -182.0)],
    [(3.0, 178.0), (1.0, 106.0), (1.0, 106.0)],
];

/// The angle of joint `j`, rotation `r`, at frame `k` (from 1), degrees.
pub fn degrees(j: usize, r: usize, k: usize) -> f64 {
    START + k as f64 * STEPS[j][r]
}

/// TEST8 as a motion of the thesis's eight joints at `rate_hz`.
///
/// ```
/// let m = um2as_genmark::test8::motion(50.0);
/// assert_eq!(m.frames(), 36);
/// assert_eq!(m.get(35, 0)[1].to_degrees().round(), -182.0);
/// ```
pub fn motion(rate_hz: f64) -> Motion {
    let mut angles = Vec::with_capacity(FRAMES * 24);
    for k in 1..=FRAMES {
        for j in 0..8 {
            for r in 0..3 {
                angles.push(degrees(j, r, k).to_radians());
            }
        }
    }
    Motion {
        joints: THESIS_JOINTS.iter().map(|j| j.0.to_owned()).collect(),
        rate_hz,
        angles,
        root_path: None,
    }
}
