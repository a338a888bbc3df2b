//! The bulk analysis (structure of arrays, chunks of frames, vectorised segment frames and
//! decompositions, the continuity pass that only looks closely at the frames that need it)
//! gives the same angles and flags, to the last bit, as the one-frame path: each segment built
//! with `ResolvedFrame::build`, `B = Pᵀ·D`, then `Tracker::next`. Regression tests for the
//! issue-6 speed work: on gaps, collinear and coincident markers, gimbal lock, angles running
//! past ±180°, and chunk boundaries.

use nalgebra::Matrix3;
use um2as_core::analysis::{
    AnalysisError, Selection, analyse, analyse_avx2, analyse_into, analyse_parallel,
    analyse_portable,
};
use um2as_core::angle_table::{AngleTable, Flags};
use um2as_core::continuity::Tracker;
use um2as_core::euler::{EulerAngles, Sequence, relative_element};
use um2as_core::frame::{FrameError, ResolvedFrame};
use um2as_core::model::{BodyModel, LAB, Sign, builtin};
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;
use um2as_genmark::demo::gait_motion;
use um2as_tests::markers;

/// The one-frame path for every selected joint: angles (3 per joint-frame) and flags.
fn one_frame_at_a_time(
    trial: &Trial,
    model: &BodyModel,
    sel: &Selection,
) -> (Vec<f64>, Vec<Flags>) {
    let resolve = |seg: &str| -> Option<ResolvedFrame> {
        (seg != LAB).then(|| {
            model
                .segment(seg)
                .unwrap()
                .frame
                .resolve(|l| trial.index_of(l))
                .unwrap()
        })
    };
    let joints: Vec<_> = sel
        .joints
        .iter()
        .map(|(id, dofs)| {
            let j = model.joint(id).unwrap();
            let tracker = Tracker::new(j.sequence, *dofs)
                .unwrap()
                .with_negative_middle(j.signs[1] == Sign::Minus);
            (
                j,
                resolve(&j.proximal),
                resolve(&j.distal).unwrap(),
                tracker,
            )
        })
        .collect();
    let mut joints = joints;
    let (mut angles, mut flags) = (Vec::new(), Vec::new());
    for f in 0..trial.frames() {
        let frame = trial.frame(f);
        for (j, proximal, distal, tracker) in &mut joints {
            let p = proximal.as_ref().map_or(Ok(Matrix3::identity()), |p| {
                p.build(frame).map(|p| p.rotation)
            });
            let d = distal.build(frame).map(|d| d.rotation);
            let (p, d) = match (p, d) {
                (Ok(p), Ok(d)) => (p, d),
                (Err(e), _) | (_, Err(e)) => {
                    tracker.gap();
                    angles.extend([f64::NAN; 3]);
                    flags.push(match e {
                        FrameError::MissingMarker { .. } => Flags::MISSING_MARKER,
                        FrameError::Coincident => Flags::COINCIDENT,
                        FrameError::Collinear => Flags::COLLINEAR,
                    });
                    continue;
                }
            };
            // Element (r, c) summed over k in order, as the bulk path does; from the lab, D.
            let b = if proximal.is_some() {
                Matrix3::from_fn(|r, c| {
                    relative_element(
                        [p[(0, r)], p[(1, r)], p[(2, r)]],
                        [d[(0, c)], d[(1, c)], d[(2, c)]],
                    )
                })
            } else {
                d
            };
            let tr = tracker.next(&b);
            let a = tr.angles.to_array();
            angles.extend((0..3).map(|n| a[n] * j.signs[n].factor()));
            let mut fl = Flags::NONE;
            if tr.gimbal_lock {
                fl = fl.with(Flags::GIMBAL_LOCK);
            }
            if tr.near_lock {
                fl = fl.with(Flags::NEAR_GIMBAL_LOCK);
            }
            flags.push(fl);
        }
    }
    (angles, flags)
}

/// `analyse` (AVX-512 or AVX2 where the CPU has them), its baseline and AVX2 builds,
/// `analyse_parallel` and `analyse_into` (into a table of another shape) all match the
/// one-frame path.
fn assert_matches(trial: &Trial, model: &BodyModel, sel: &Selection) -> AngleTable {
    let want = one_frame_at_a_time(trial, model, sel);
    assert_same(&analyse_portable(trial, model, sel).unwrap(), &want);
    assert_same(&analyse_avx2(trial, model, sel).unwrap(), &want);
    let first_frame = Selection {
        frames: Some(0..1),
        ..sel.clone()
    };
    let mut reused = analyse(trial, model, &first_frame).unwrap();
    analyse_into(trial, model, sel, &mut reused).unwrap();
    assert_same(&reused, &want);
    assert_same(&analyse_parallel(trial, model, sel).unwrap(), &want);
    let table = analyse(trial, model, sel).unwrap();
    assert_same(&table, &want);
    table
}

fn assert_same(table: &AngleTable, want: &(Vec<f64>, Vec<Flags>)) {
    let joints = table.columns.len();
    assert_eq!(table.frames() * joints, want.1.len());
    let mut checked = 0;
    for f in 0..table.frames() {
        for j in 0..joints {
            let k = f * joints + j;
            let got = table.angles(f, j).to_array();
            for (n, (g, w)) in got.iter().zip(&want.0[3 * k..3 * k + 3]).enumerate() {
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "frame {f}, joint {j}, angle {n}: bulk {g} one-frame {w}"
                );
            }
            assert_eq!(
                table.flags(f, j),
                want.1[k],
                "flags of frame {f}, joint {j}"
            );
            checked += 1;
        }
    }
    assert!(checked > 0);
}

#[test]
fn issue_6_bulk_analysis_is_the_one_frame_path_on_gait_with_gaps_and_degenerate_frames() {
    let model = builtin::whole_body();
    let clean = markers(&model, &gait_motion(25.0, 100.0)); // 2500 frames: 5 chunks, 2 parallel batches
    let mut xyz = clean.positions().to_vec();
    let m = clean.markers();
    let at = |label: &str| clean.index_of(label).unwrap();
    let set = |xyz: &mut Vec<f64>, f: usize, i: usize, v: [f64; 3]| {
        xyz[3 * (f * m + i)..3 * (f * m + i) + 3].copy_from_slice(&v);
    };
    // Gaps, on both sides of a chunk boundary (512) and at the first and last frame.
    for f in (0..3).chain(505..530).chain(2490..2500) {
        set(&mut xyz, f, at("right_thigh_front"), [f64::NAN; 3]);
    }
    for f in 700..702 {
        set(
            &mut xyz,
            f,
            at("pelvis_left_back"),
            [f64::INFINITY, 0.0, 0.0],
        );
    }
    // Coincident x markers, then a y marker on the x axis (collinear).
    let pos = |f: usize, i: usize| -> [f64; 3] { clean.position(f, i) };
    for f in 300..305 {
        set(
            &mut xyz,
            f,
            at("left_calf_back"),
            pos(f, at("left_calf_front")),
        );
    }
    for f in 900..903 {
        let (a, b) = (pos(f, at("head_front")), pos(f, at("head_back")));
        set(
            &mut xyz,
            f,
            at("head_y"),
            [2.0 * a[0] - b[0], 2.0 * a[1] - b[1], 2.0 * a[2] - b[2]],
        );
    }
    let trial = Trial::new(clean.labels().to_vec(), clean.rate_hz(), clean.unit(), xyz).unwrap();
    let sel = Selection::all(&model);
    let table = assert_matches(&trial, &model, &sel);
    // The degenerate frames really are flagged, so the comparison covered them.
    let flagged = |want: Flags| {
        (0..table.frames()).any(|f| (0..sel.joints.len()).any(|j| table.flags(f, j).contains(want)))
    };
    assert!(
        flagged(Flags::MISSING_MARKER) && flagged(Flags::COINCIDENT) && flagged(Flags::COLLINEAR)
    );
}

/// The thesis's head over its thorax (3-marker units), the head turned by `angles(t)` in the
/// neck joint's sequence.
fn head_over_thorax(frames: usize, angles: impl Fn(usize) -> [f64; 3]) -> Trial {
    let model = builtin::thesis();
    let seq = model.joint("c7_t1").unwrap().sequence;
    let mut labels = Vec::new();
    for seg in ["head", "thorax"] {
        for m in ["front", "back", "y"] {
            labels.push(format!("{seg}_{m}"));
        }
    }
    let local = [[50.0, 0.0, 0.0], [-50.0, 0.0, 0.0], [0.0, 80.0, 0.0]];
    let mut xyz = Vec::new();
    for t in 0..frames {
        let a = angles(t);
        let thorax =
            Sequence::ZXY.matrix(EulerAngles::new(0.1, -0.2, 0.05 * t as f64 / frames as f64));
        let head = thorax * seq.matrix(EulerAngles::new(a[0], a[1], a[2]));
        for rot in [head, thorax] {
            for l in local {
                let v = rot * nalgebra::Vector3::from(l);
                xyz.extend([v.x, v.y + 1500.0, v.z]);
            }
        }
    }
    Trial::new(labels, 100.0, LengthUnit::Millimetre, xyz).unwrap()
}

#[test]
fn issue_6_bulk_analysis_is_the_one_frame_path_through_gimbal_lock_and_past_180_degrees() {
    let model = builtin::thesis();
    let sel = Selection::joints(&model, &["c7_t1"]);
    // θ sweeps through 90° (exactly, in one frame), 180° and 270°; φ and ψ run past ±180°.
    let frames = 1100;
    let trial = head_over_thorax(frames, |t| {
        let u = t as f64;
        let theta = if t == 300 {
            90f64.to_radians()
        } else {
            (u * 0.3).to_radians()
        };
        [
            (u * 0.4 - 30.0).to_radians(),
            theta,
            (-u * 0.35 + 10.0).to_radians(),
        ]
    });
    let table = assert_matches(&trial, &model, &sel);
    assert!(
        table.flags(300, 0).contains(Flags::GIMBAL_LOCK),
        "frame 300 is at lock"
    );
    assert!(table.flags(299, 0).contains(Flags::NEAR_GIMBAL_LOCK));
    let theta_end = table.angles(frames - 1, 0).theta.to_degrees();
    assert!(theta_end > 300.0, "θ ran on continuously, to {theta_end}°");
    // A sudden half turn between two frames, where the other solution is the continuous one.
    let trial = head_over_thorax(600, |t| {
        let flip = if (200..210).contains(&t) {
            170f64.to_radians()
        } else {
            0.0
        };
        [0.3 + flip, 0.2, -0.4 + flip]
    });
    assert_matches(&trial, &model, &sel);
}

#[test]
fn issue_6_analyse_into_leaves_the_table_as_it_was_on_an_error() {
    let model = builtin::thesis();
    let trial = head_over_thorax(300, |t| [0.01 * t as f64, 0.2, -0.1]);
    let sel = Selection::joints(&model, &["c7_t1"]);
    let mut table = analyse(&trial, &model, &sel).unwrap();
    let before = table.clone();
    let past_the_end = Selection {
        frames: Some(200..400),
        ..sel.clone()
    };
    assert!(matches!(
        analyse_into(&trial, &model, &past_the_end, &mut table),
        Err(AnalysisError::BadRange {
            end: 400,
            frames: 300,
            ..
        })
    ));
    let mut unknown = sel.clone();
    unknown
        .joints
        .push(("no_such_joint".to_owned(), sel.joints[0].1));
    assert_eq!(
        analyse_into(&trial, &model, &unknown, &mut table),
        Err(AnalysisError::UnknownJoint("no_such_joint".to_owned()))
    );
    assert_eq!(table.raw_angles(), before.raw_angles());
    assert_eq!(table.columns, before.columns);
    // And a good call replaces it: a shorter range, fewer rows.
    let later = Selection {
        frames: Some(100..150),
        ..sel.clone()
    };
    analyse_into(&trial, &model, &later, &mut table).unwrap();
    assert_eq!((table.frames(), table.start_frame), (50, 100));
    let want = analyse(&trial, &model, &later).unwrap();
    assert!(
        table
            .raw_angles()
            .iter()
            .zip(want.raw_angles())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}
