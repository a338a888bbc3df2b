//! Missing data is honest: a marker missing in some frames gives NaN angles with a flag for
//! exactly the joints that need it, in exactly those frames, and leaves every other joint
//! unchanged to the last bit. Regression-style tests for issue 7.

use um2as_core::analysis::{Selection, analyse};
use um2as_core::angle_table::Flags;
use um2as_core::model::builtin;
use um2as_core::trial::Trial;
use um2as_genmark::demo::{gait_motion, gait_motion_for};
use um2as_tests::markers;

fn with_marker_gap(trial: &Trial, marker: usize, frames: std::ops::Range<usize>) -> Trial {
    let mut xyz = trial.positions().to_vec();
    for f in frames {
        let k = (f * trial.markers() + marker) * 3;
        xyz[k..k + 3].fill(f64::NAN);
    }
    Trial::new(trial.labels().to_vec(), trial.rate_hz(), trial.unit(), xyz).unwrap()
}

#[test]
fn issue_7_a_missing_marker_affects_exactly_the_joints_that_use_it() {
    let model = builtin::whole_body();
    let clean = markers(&model, &gait_motion(1.0, 100.0));
    let base = analyse(&clean, &model, &Selection::all(&model)).unwrap();
    for label in [
        "right_thigh_front",
        "pelvis_left_back",
        "head_y",
        "left_hand_back",
    ] {
        let m = clean.index_of(label).unwrap();
        let gap = 20..35;
        let holed = with_marker_gap(&clean, m, gap.clone());
        let table = analyse(&holed, &model, &Selection::all(&model)).unwrap();
        // The joints whose proximal or distal frame definition names the marker.
        let uses = |seg: &str| {
            model
                .segment(seg)
                .is_some_and(|s| s.frame.labels().contains(&label))
        };
        for (c, j) in model.joints.iter().enumerate() {
            let affected = uses(&j.proximal) || uses(&j.distal);
            for f in 0..table.frames() {
                let (a, b) = (table.angles(f, c).to_array(), base.angles(f, c).to_array());
                if affected && gap.contains(&f) {
                    assert!(a.iter().all(|x| x.is_nan()), "{label}: {} frame {f}", j.id);
                    assert!(table.flags(f, c).contains(Flags::MISSING_MARKER));
                } else {
                    let same = a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits());
                    assert!(same, "{label}: {} frame {f} changed: {a:?} vs {b:?}", j.id);
                    assert!(!table.flags(f, c).is_invalid());
                }
            }
        }
        let hit: Vec<&str> = model
            .joints
            .iter()
            .filter(|j| uses(&j.proximal) || uses(&j.distal))
            .map(|j| j.id.as_str())
            .collect();
        assert!(!hit.is_empty(), "{label} is used by some joint");
    }
}

#[test]
fn issue_7_collinear_markers_are_flagged_not_computed() {
    let model = builtin::thesis();
    let clean = markers(&model, &gait_motion_for(&model, 0.5, 100.0).unwrap());
    let mut xyz = clean.positions().to_vec();
    let (f, b, y) = (
        clean.index_of("head_front").unwrap(),
        clean.index_of("head_back").unwrap(),
        clean.index_of("head_y").unwrap(),
    );
    // Frame 5: the head's y marker on the line through its x markers.
    let n = clean.markers();
    for k in 0..3 {
        let (pf, pb) = (xyz[(5 * n + f) * 3 + k], xyz[(5 * n + b) * 3 + k]);
        xyz[(5 * n + y) * 3 + k] = 2.0 * pf - pb;
    }
    let trial = Trial::new(clean.labels().to_vec(), clean.rate_hz(), clean.unit(), xyz).unwrap();
    let table = analyse(&trial, &model, &Selection::all(&model)).unwrap();
    let c7 = table.column("c7_t1").unwrap();
    assert!(table.flags(5, c7).contains(Flags::COLLINEAR));
    assert!(table.angles(5, c7).phi.is_nan());
    assert!(table.angles(4, c7).phi.is_finite() && table.angles(6, c7).phi.is_finite());
}
