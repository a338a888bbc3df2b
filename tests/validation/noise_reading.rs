//! The reading of the noise study: its numbers set beside the first-order error model of a
//! marker set (an axis through two markers `d` apart, each with noise σ per coordinate, tilts by
//! about σ·√2/d; a joint combines two segments, another factor √2).

use crate::noise_report::{per_unit, slopes};
use crate::noise_study::{Source, Study};
use um2as_genmark::skeleton::{LIMB_HALF, TRUNK_HALF, Y_MARKER};

/// Degrees per unit noise of a joint between two segments whose axes come from baselines with
/// `a` and `b` as their noise-to-tilt factors (radians per unit noise).
fn joint(a: f64, b: f64) -> f64 {
    a.hypot(b).to_degrees()
}

/// Tilt of an axis through two markers `d` apart, radians per mm of noise.
fn pair(d: f64) -> f64 {
    2f64.sqrt() / d
}

/// Tilt of a 3-marker unit's y axis (y-marker `b` from the pair's midpoint), radians per mm.
fn y_marker(b: f64) -> f64 {
    1.5f64.sqrt() / b
}

fn find(study: &Study, name: &str) -> usize {
    study.joints.iter().position(|j| j == name).unwrap_or(0)
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len().max(1) as f64
}

/// The reading paragraph(s).
pub fn reading(studies: &[Study]) -> String {
    let Some(m) = studies.iter().find(|st| st.source == Source::Markers) else {
        return String::new();
    };
    let k = per_unit(m);
    let (c7, knee, ankle, wrist) = (
        find(m, "C7-T1"),
        find(m, "Knee"),
        find(m, "Ankle"),
        find(m, "Wrist"),
    );
    let limbs: Vec<f64> = ["Knee", "Elbow", "Wrist"]
        .iter()
        .flat_map(|j| [k[find(m, j)][0], k[find(m, j)][2]])
        .collect();
    let (lo, hi) = studies
        .iter()
        .map(slopes)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, b| {
            (a.0.min(b.0), a.1.max(b.1))
        });
    let (trunk_d, limb_d) = (2.0 * TRUNK_HALF, 2.0 * LIMB_HALF);
    let mut s = format!(
        "### Reading\n\n\
         **The error SD grows linearly with the noise**: the log-log slopes lie between {lo:.2} and \
         {hi:.2} in every study, so each table's last column (°/mm or °/px), times σ, gives the SD at \
         any noise level. **Its size follows the marker baselines.** An axis through two \
         markers d apart, each with noise σ per coordinate, tilts by about σ·√2/d; a joint compares \
         two segments, another factor √2. The trunk units' {trunk_d:.0} mm pairs predict \
         {:.2}°/mm for C7-T1's φ and ψ (measured {:.2} and {:.2}); the limbs' {limb_d:.0} mm pairs \
         predict {:.2}°/mm for φ and ψ of knee, elbow and wrist, joints between two 2-marker \
         units (measured {:.2} on average) — the worst figures in the table, from the shortest \
         baselines. θ, about the segment's x axis, is set instead by its y axis: in a 3-marker \
         unit the y-marker only {Y_MARKER:.0} mm from the pair's midpoint (predicted {:.2}°/mm for \
         C7-T1, measured {:.2}), in a 2-marker unit the whole segment length, so the knee's θ, \
         between thigh and calf about 430 mm long, is the best-determined angle of all ({:.2}°/mm) \
         while the wrist's, with the hand's 95 mm, is not ({:.2}°/mm). At the ankle, where the foot \
         stands at about 90° to the calf, the calf's pair lands in θ instead of ψ, so the two \
         share the error ({:.2} and {:.2}°/mm) while φ keeps the limbs' {:.2}°/mm.\n\n",
        joint(pair(trunk_d), pair(trunk_d)),
        k[c7][0],
        k[c7][2],
        joint(pair(limb_d), pair(limb_d)),
        mean(&limbs),
        joint(y_marker(Y_MARKER), y_marker(Y_MARKER)),
        k[c7][1],
        k[knee][1],
        k[wrist][1],
        k[ankle][1],
        k[ankle][2],
        k[ankle][0],
    );
    s.push_str(&cameras(studies));
    s
}

fn cameras(studies: &[Study]) -> String {
    let two = studies.iter().find(|st| st.source == Source::Pixels(2));
    let four = studies.iter().find(|st| st.source == Source::Pixels(4));
    let (Some(two), Some(four)) = (two, four) else {
        return String::new();
    };
    let (k2, k4) = (per_unit(two), per_unit(four));
    let c7 = find(two, "C7-T1");
    let ratios: Vec<f64> = k2
        .iter()
        .zip(&k4)
        .flat_map(|(a, b)| (0..3).map(move |r| b[r] / a[r]))
        .collect();
    let mm_per_px = |st: &Study| {
        mean(
            &st.rms_3d_mm
                .iter()
                .zip(&st.levels)
                .map(|(mm, px)| mm / px)
                .collect::<Vec<_>>(),
        )
    };
    format!(
        "**Through cameras**, one pixel at 2.4 m with a 1200 px focal length is 2 mm across each \
         ray. With 2 cameras 90° apart in the horizontal plane, the depth along each camera's ray \
         is measured by the other camera alone, so every horizontal coordinate is known to about \
         2 mm per px and the vertical, seen by both, to 1.4 (predicted 3-D RMS √(4 + 4 + 2) = 3.2 \
         mm per px, measured {:.2}): so a rotation set by horizontal marker offsets suffers most — \
         C7-T1's θ (the y-marker's sideways offset) {:.2}°/px, against {:.2}°/px for its φ (the \
         pair's vertical tilt). Four cameras around the subject measure each horizontal direction \
         twice and the vertical four times (predicted √(2 + 2 + 1) = 2.2 mm per px, measured \
         {:.2}) and bring the SDs down by a factor {:.2} on average, close to 1/√2 = 0.71. For planning: with 100 mm marker pairs on the limbs, expect about 1.1° of \
         joint-angle SD per mm of marker noise; doubling a pair's spacing halves it.\n\n",
        mm_per_px(two),
        k2[c7][1],
        k2[c7][0],
        mm_per_px(four),
        mean(&ratios),
    )
}
