//! The noise study's section of the report: set-up, one table and one plot per noise source,
//! and a reading of the numbers.

use crate::noise_study::{SEEDS, Study};
use crate::stats::log_log_slope;

/// Least-squares proportionality coefficient of SD against noise (SD ≈ k·σ), per joint and
/// rotation.
pub fn per_unit(study: &Study) -> Vec<[f64; 3]> {
    let ss: f64 = study.levels.iter().map(|x| x * x).sum();
    (0..study.joints.len())
        .map(|j| {
            [0, 1, 2].map(|r| {
                study
                    .levels
                    .iter()
                    .zip(&study.sd)
                    .map(|(x, sd)| x * sd[j][r])
                    .sum::<f64>()
                    / ss
            })
        })
        .collect()
}

/// Smallest and largest log-log slope of SD against noise over joints and rotations.
pub fn slopes(study: &Study) -> (f64, f64) {
    let mut out = (f64::INFINITY, f64::NEG_INFINITY);
    for j in 0..study.joints.len() {
        for r in 0..3 {
            let ys: Vec<f64> = study.sd.iter().map(|sd| sd[j][r]).collect();
            let s = log_log_slope(&study.levels, &ys);
            out = (out.0.min(s), out.1.max(s));
        }
    }
    out
}

fn num(v: f64) -> String {
    if v < 0.1 {
        format!("{v:.3}")
    } else {
        format!("{v:.2}")
    }
}

fn table(study: &Study) -> String {
    let unit = study.source.unit();
    let mut s = String::from("| joint |");
    for x in &study.levels {
        s.push_str(&format!(" σ = {x} {unit} |"));
    }
    s.push_str(&format!(" per {unit} (SD/σ) |\n|---|"));
    s.push_str(&"---:|".repeat(study.levels.len() + 1));
    s.push('\n');
    let k = per_unit(study);
    for (j, name) in study.joints.iter().enumerate() {
        s.push_str(&format!("| {name} |"));
        for sd in &study.sd {
            s.push_str(&format!(" {} |", sd[j].map(num).join(" / ")));
        }
        s.push_str(&format!(" {} |\n", k[j].map(num).join(" / ")));
    }
    s.push_str("| *3-D marker RMS error (mm)* |");
    for mm in &study.rms_3d_mm {
        s.push_str(&format!(" {} |", num(*mm)));
    }
    s.push_str(" |\n");
    s
}

fn setup() -> String {
    format!(
        "## 3. How accurate is a marker set-up? A Monte-Carlo noise study\n\n\
         The thesis's one-side model (9 segments, 8 joints, the 22-marker reduced set) on a \
         subject 1.75 m tall performs one cycle (1.1 s at 100 Hz, 110 frames) of the demo's \
         gait pattern (`um2as_genmark::demo::gait_motion`, its right-side joints mapped to the \
         thesis's joint ids). Gen_Mark gives the exact markers; then either (a) Gaussian noise \
         of SD σ is added to every marker coordinate (`realism::apply`), or (b) the markers are \
         filmed by 2 (and 4) virtual cameras 2.4 m away (focal length 1200 px, so 1 px ≈ 2 mm \
         across a ray) with Gaussian noise of SD σ on every image coordinate, calibration points \
         included, and calibrated, triangulated and analysed (`film` in `tests/lib.rs`). Each \
         level is run with {SEEDS} fixed seeds.\n\n\
         The error of a joint angle is computed − true, in degrees, in the angle set equivalent \
         to the computed one that is nearest the truth; the tables give its standard deviation \
         over all frames and seeds, as **φ / θ / ψ** (z flexion / x′ adduction / y″ axial \
         rotation, the thesis's z-x′-y″ sequence). Frames the analysis flags as near gimbal lock \
         (θ within 5° of ±90°, where φ and ψ are ill-conditioned) are left out; how many is said \
         under each table. The last column is the least-squares \
         coefficient k of SD ≈ k·σ.\n\n\
         The marker geometry sets the scale: head, thorax and pelvis carry 3-marker units with \
         front–back pairs 160 mm apart and a y-marker 100 mm from the pair; the upper arm a \
         3-marker unit with a 100 mm pair; thigh, calf, foot, forearm and hand 2-marker units \
         with a 100 mm pair, whose y axis runs to the proximal unit's pair (the segment's length: \
         about 430 mm for thigh and calf, 95 mm for the hand).\n\n"
    )
}

/// The section, for the studies in the order they were run.
pub fn section(studies: &[Study]) -> String {
    let mut s = setup();
    for (k, study) in studies.iter().enumerate() {
        let letter = ["a", "b", "c", "d"][k.min(3)];
        let (lo, hi) = slopes(study);
        s.push_str(&format!("### ({letter}) {}\n\n", study.source.label()));
        s.push_str(&table(study));
        let left: String = if study.left_out.0 == 0 {
            "no frame was near gimbal lock".to_owned()
        } else {
            format!(
                "{} joint-frames left out near gimbal lock",
                study.left_out.0
            )
        };
        let top = study.levels.len() - 1;
        let bias = study.mean[top]
            .iter()
            .flatten()
            .fold(0f64, |m, b| m.max(b.abs()));
        let ratio = bias / study.sd[top].iter().flatten().fold(0f64, |m, v| m.max(*v));
        s.push_str(&format!(
            "\nLog-log slope of SD against σ: {lo:.3} … {hi:.3} over the 24 rotations; {left} \
             (of {} joint-frames); the largest mean error (bias) at σ = {} {} is {bias:.3}°, \
             {:.0} % of the largest SD.\n\n\
             ![{}](validation/{}.png)\n\n",
            study.left_out.1,
            study.levels[top],
            study.source.unit(),
            100.0 * ratio,
            study.source.label(),
            study.source.stem()
        ));
    }
    s.push_str(&crate::noise_reading::reading(studies));
    s
}
