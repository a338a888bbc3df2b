//! Segment frames from markers: frame from markers ↔ markers expressed in that frame, for every
//! kind of definition, and the typed errors of degenerate markers.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use um2as_core::euler::{Axis, EulerAngles, Sequence};
use um2as_core::frame::{AxisDefinition, ClusterMarker, FrameDefinition, FrameError, Pose};

fn rotation() -> impl Strategy<Value = Matrix3<f64>> {
    (-3.1f64..3.1, -1.5f64..1.5, -3.1f64..3.1)
        .prop_map(|(a, b, c)| Sequence::ZXY.matrix(EulerAngles::new(a, b, c)))
}

fn origin() -> impl Strategy<Value = Vector3<f64>> {
    (-2000.0f64..2000.0, -2000.0f64..2000.0, -2000.0f64..2000.0)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Places `local` markers by `pose` and returns (labels, flat positions).
fn place(pose: &Pose, local: &[(&str, Vector3<f64>)]) -> (Vec<String>, Vec<f64>) {
    let labels = local.iter().map(|(l, _)| (*l).to_owned()).collect();
    let xyz = local
        .iter()
        .flat_map(|(_, p)| pose.transform(*p).iter().copied().collect::<Vec<_>>())
        .collect();
    (labels, xyz)
}

fn build(def: &FrameDefinition, labels: &[String], xyz: &[f64]) -> Result<Pose, FrameError> {
    def.resolve(|l| labels.iter().position(|x| x == l))
        .unwrap()
        .build(xyz)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// The thesis's 3-marker unit: markers placed by a pose give that pose back, and the
    /// markers expressed in the built frame are their local positions.
    #[test]
    fn three_marker_unit(r in rotation(), o in origin(), a in 10.0f64..200.0, b in 10.0f64..300.0) {
        let pose = Pose { rotation: r, origin: o };
        let local = [("f", Vector3::new(a, 0.0, 0.0)), ("b", Vector3::new(-a, 0.0, 0.0)), ("y", Vector3::new(0.0, b, 0.0))];
        let (labels, xyz) = place(&pose, &local);
        let got = build(&FrameDefinition::three_marker("f", "b", "y"), &labels, &xyz).unwrap();
        prop_assert!((got.rotation - r).abs().max() < 1e-12);
        prop_assert!((got.origin - o).abs().max() < 1e-9);
        for (k, (_, p)) in local.iter().enumerate() {
            let m = Vector3::new(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
            prop_assert!((got.inverse_transform(m) - p).abs().max() < 1e-9);
        }
    }

    /// The 2-marker unit: y towards the proximal pair's midpoint, which sits on the y axis.
    #[test]
    fn two_marker_unit(r in rotation(), o in origin(), a in 10.0f64..100.0, len in 100.0f64..600.0, c in 10.0f64..100.0) {
        let pose = Pose { rotation: r, origin: o };
        // The proximal pair straddles the point (0, len, 0) of this segment, along any direction.
        let dir = um2as_core::frame::unit(Vector3::new(0.3, 0.2, -0.9)).unwrap();
        let local = [
            ("f", Vector3::new(a, 0.0, 0.0)),
            ("b", Vector3::new(-a, 0.0, 0.0)),
            ("pf", Vector3::new(0.0, len, 0.0) + dir * c),
            ("pb", Vector3::new(0.0, len, 0.0) - dir * c),
        ];
        let (labels, xyz) = place(&pose, &local);
        let got = build(&FrameDefinition::two_marker("f", "b", "pf", "pb"), &labels, &xyz).unwrap();
        prop_assert!((got.rotation - r).abs().max() < 1e-12);
    }

    /// A least-squares cluster (Söderkvist & Wedin 1993) of 3 to 6 markers.
    #[test]
    fn cluster_fit(r in rotation(), o in origin(), pts in prop::collection::vec((-200.0f64..200.0, -200.0f64..200.0, -200.0f64..200.0), 3..7)) {
        let local: Vec<(String, Vector3<f64>)> = pts.iter().enumerate().map(|(k, p)| (format!("m{k}"), Vector3::new(p.0, p.1, p.2))).collect();
        // Skip nearly collinear random clusters: those are refused by design (tested below).
        let c = local.iter().map(|l| l.1).sum::<Vector3<f64>>() / local.len() as f64;
        let spread = local.iter().map(|l| (l.1 - c) * (l.1 - c).transpose()).sum::<Matrix3<f64>>().symmetric_eigenvalues();
        prop_assume!(spread.iter().filter(|e| **e > 100.0).count() >= 2);
        let pose = Pose { rotation: r, origin: o };
        let refs: Vec<(&str, Vector3<f64>)> = local.iter().map(|(l, p)| (l.as_str(), *p)).collect();
        let (labels, xyz) = place(&pose, &refs);
        let def = FrameDefinition::Cluster { markers: local.iter().map(|(l, p)| ClusterMarker { label: l.clone(), position: [p.x, p.y, p.z] }).collect() };
        let got = build(&def, &labels, &xyz).unwrap();
        prop_assert!((got.rotation - r).abs().max() < 1e-9);
        prop_assert!((got.origin - o).abs().max() < 1e-6);
    }
}

/// Every pair of primary and secondary axes builds a right-handed frame.
#[test]
fn any_axis_pair_is_right_handed() {
    let labels: Vec<String> = ["o", "p", "q"].map(String::from).to_vec();
    let xyz = [0.0, 0.0, 0.0, 1.0, 0.2, 0.1, 0.3, 1.0, -0.2];
    for a in [Axis::X, Axis::Y, Axis::Z] {
        for b in [Axis::X, Axis::Y, Axis::Z] {
            if a == b {
                continue;
            }
            let def = FrameDefinition::Axes {
                origin: vec!["o".into()],
                primary: AxisDefinition {
                    axis: a,
                    from: vec!["o".into()],
                    to: vec!["p".into()],
                },
                secondary: AxisDefinition {
                    axis: b,
                    from: vec!["o".into()],
                    to: vec!["q".into()],
                },
            };
            let pose = build(&def, &labels, &xyz).unwrap();
            assert!(
                (pose.rotation.determinant() - 1.0).abs() < 1e-12,
                "{a:?} {b:?}"
            );
            assert!(
                (pose.rotation.transpose() * pose.rotation - Matrix3::identity())
                    .abs()
                    .max()
                    < 1e-12
            );
        }
    }
}

#[test]
fn degenerate_markers_give_typed_errors() {
    let def = FrameDefinition::three_marker("f", "b", "y");
    let labels: Vec<String> = ["f", "b", "y"].map(String::from).to_vec();
    let coincident = [1.0, 2.0, 3.0, 1.0, 2.0, 3.0, 0.0, 5.0, 0.0];
    assert_eq!(
        build(&def, &labels, &coincident),
        Err(FrameError::Coincident)
    );
    let collinear = [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 3.0, 0.0, 0.0];
    assert_eq!(build(&def, &labels, &collinear), Err(FrameError::Collinear));
    let missing = [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, f64::NAN, f64::NAN, f64::NAN];
    assert_eq!(
        build(&def, &labels, &missing),
        Err(FrameError::MissingMarker { marker: 2 })
    );
    let unknown = def.resolve(|l| (l != "y").then_some(0));
    assert!(
        matches!(unknown, Err(um2as_core::frame::DefinitionError::UnknownMarker { label }) if label == "y")
    );
}

/// Regression for #6's one-division kernel (`1/|p|` and `1/|w|` from `1/(|p|·|w|)`, with
/// `|w|²` of the order of `|p|⁴·|q|²`): the rotation is orthonormal to 1e-15 and the same, to
/// 1e-15, for the same markers scaled by anything from 1e-300 to 1e300 (beyond 1e±50 by the
/// retry at unit scale), and nearly collinear markers just above the 1e-6 threshold still
/// build.
#[test]
fn issue_6_frames_from_one_division_are_orthonormal_at_any_scale() {
    let def = FrameDefinition::three_marker("f", "b", "y");
    let labels: Vec<String> = ["f", "b", "y"].map(String::from).to_vec();
    let xyz = [103.1, 7.25, -40.0, -96.9, 12.5, -38.0, 3.0, 110.0, -35.5];
    let base = build(&def, &labels, &xyz).unwrap().rotation;
    for e in (-300..=300).step_by(20) {
        let scale = 10f64.powi(e);
        let r = build(&def, &labels, &xyz.map(|v| v * scale))
            .unwrap_or_else(|err| panic!("scale 1e{e}: {err}"))
            .rotation;
        assert!((r - base).abs().max() < 1e-15, "scale 1e{e}");
        let off = (r.transpose() * r - Matrix3::identity()).abs().max();
        assert!(off < 1e-15, "scale 1e{e}: RᵀR − I = {off:e}");
    }
    // The secondary vector 2e-6 rad off the primary one: built, orthonormal.
    let nearly = [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 3.0, 2e-6 * 4.0, 0.0];
    let r = build(&def, &labels, &nearly).unwrap().rotation;
    assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-12);
}
