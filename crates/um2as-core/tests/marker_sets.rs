//! Marker sets as configuration: the ISB-style set's signs, errors naming segment and label,
//! TOML round trips of every built-in, units, and a C3D trial through a marker-set file.

use nalgebra::Vector3;
use um2as_core::analysis::{AnalysisError, Selection, analyse};
use um2as_core::euler::{EulerAngles, Sequence};
use um2as_core::frame::DefinitionError;
use um2as_core::model::{BodyModel, builtin};
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;

/// Places landmarks given in segment frames by segment rotations (origins at the lab origin,
/// which does not change any angle).
/// Landmark labels and their positions in a segment frame.
type Marks<'a> = &'a [(&'a str, [f64; 3])];

fn landmarks(parts: &[(nalgebra::Matrix3<f64>, Marks<'_>)]) -> Trial {
    placed(
        &parts
            .iter()
            .map(|(r, m)| (*r, Vector3::zeros(), *m))
            .collect::<Vec<_>>(),
    )
}

/// Places landmarks given in segment frames by segment poses (rotation, origin).
fn placed(parts: &[(nalgebra::Matrix3<f64>, Vector3<f64>, Marks<'_>)]) -> Trial {
    let mut labels = Vec::new();
    let mut xyz = Vec::new();
    for (r, o, marks) in parts {
        for (l, p) in *marks {
            labels.push((*l).to_owned());
            xyz.extend_from_slice((r * Vector3::from(*p) + o).as_slice());
        }
    }
    Trial::new(labels, 100.0, LengthUnit::Millimetre, xyz).unwrap()
}

const PELVIS: &[(&str, [f64; 3])] = &[
    ("R_ASIS", [60.0, 0.0, 120.0]),
    ("L_ASIS", [60.0, 0.0, -120.0]),
    ("R_PSIS", [-100.0, 0.0, 40.0]),
    ("L_PSIS", [-100.0, 0.0, -40.0]),
];
const FEMUR: &[(&str, [f64; 3])] = &[
    ("R_HJC", [0.0, 0.0, 0.0]),
    ("R_LE", [0.0, -420.0, 45.0]),
    ("R_ME", [0.0, -420.0, -45.0]),
];
const TIBIA: &[(&str, [f64; 3])] = &[
    ("R_LM", [0.0, -400.0, 35.0]),
    ("R_MM", [0.0, -400.0, -35.0]),
];

/// ISB signs: hip flexion, adduction and internal rotation positive; knee flexion positive.
#[test]
fn isb_hip_and_knee_signs() {
    let model = builtin::isb();
    let pelvis = nalgebra::Matrix3::identity();
    let femur = Sequence::ZXY.matrix(EulerAngles::from_degrees(30.0, 5.0, 10.0)); // flexed, adducted, internally rotated
    // Knee flexion: the tibia's front tips down relative to the femur, a negative rotation
    // about the femur's right-pointing z.
    let tibia = femur * Sequence::ZXY.matrix(EulerAngles::from_degrees(-40.0, 0.0, 0.0));
    let knee = femur * Vector3::new(0.0, -420.0, 0.0);
    let zero = Vector3::zeros();
    let trial = placed(&[
        (pelvis, zero, PELVIS),
        (femur, zero, FEMUR),
        (tibia, knee, TIBIA),
    ]);
    let sel = Selection::joints(&model, &["right_hip", "right_knee"]);
    let t = analyse(&trial, &model, &sel).unwrap();
    let hip = t.angles(0, 0).to_degrees();
    let knee = t.angles(0, 1).to_degrees();
    for (got, want) in hip.iter().zip([30.0, 5.0, 10.0]) {
        assert!((got - want).abs() < 1e-9, "hip {hip:?}");
    }
    assert!(
        (knee[0] - 40.0).abs() < 1e-9 && knee[1].abs() < 1e-9 && knee[2].abs() < 1e-9,
        "knee {knee:?}"
    );
}

/// ISB shoulder (Y-X-Y): elevating the arm in the frontal plane by 60° gives elevation +60.
#[test]
fn isb_shoulder_elevation_is_positive() {
    let model = builtin::isb();
    let thorax_marks: &[(&str, [f64; 3])] = &[
        ("IJ", [60.0, 0.0, 0.0]),
        ("PX", [80.0, -180.0, 0.0]),
        ("C7", [-60.0, 40.0, 0.0]),
        ("T8", [-80.0, -160.0, 0.0]),
    ];
    // Abduction of the right arm: its lower end moves to the right, a negative rotation about
    // the anterior x axis; the ISB calls the plane of elevation 90° here... we check θ only.
    let humerus = Sequence::YXY.matrix(EulerAngles::from_degrees(0.0, -60.0, 0.0));
    let h: &[(&str, [f64; 3])] = &[
        ("R_GH", [0.0, 0.0, 0.0]),
        ("R_EL", [0.0, -300.0, 30.0]),
        ("R_EM", [0.0, -300.0, -30.0]),
    ];
    // Thorax axes: y from mid(PX,T8) to mid(IJ,C7) is not exactly vertical with these points;
    // build the thorax frame from the same definition the model uses, then place the humerus
    // relative to it.
    let probe = landmarks(&[(nalgebra::Matrix3::identity(), thorax_marks)]);
    let thorax_def = &model.segment("thorax").unwrap().frame;
    let thorax = thorax_def
        .resolve(|l| probe.index_of(l))
        .unwrap()
        .build(probe.frame(0))
        .unwrap()
        .rotation;
    let trial = landmarks(&[
        (nalgebra::Matrix3::identity(), thorax_marks),
        (thorax * humerus, h),
    ]);
    let t = analyse(
        &trial,
        &model,
        &Selection::joints(&model, &["right_shoulder"]),
    )
    .unwrap();
    let a = t.angles(0, 0).to_degrees();
    assert!((a[1] - 60.0).abs() < 1e-9, "{a:?}");
}

/// A wrong label in a marker-set file is an error naming the segment and the label.
#[test]
fn unknown_label_names_segment_and_label() {
    let text = builtin::ISB_TOML.replace("\"R_LE\"", "\"R_LEX\"");
    let model = BodyModel::from_toml(&text).unwrap();
    let trial = landmarks(&[
        (nalgebra::Matrix3::identity(), PELVIS),
        (nalgebra::Matrix3::identity(), FEMUR),
    ]);
    let err = analyse(&trial, &model, &Selection::joints(&model, &["right_hip"])).unwrap_err();
    assert_eq!(
        err,
        AnalysisError::Definition {
            segment: "right_femur".into(),
            source: DefinitionError::UnknownMarker {
                label: "R_LEX".into()
            }
        }
    );
    assert_eq!(
        err.to_string(),
        "segment 'right_femur': marker 'R_LEX' is not in the trial"
    );
    let bad = BodyModel::from_toml(
        "name = 'x'\nsegments = []\n[[joints]]\nid = 'j'\nproximal = 'a'\ndistal = 'b'\n",
    )
    .unwrap_err();
    assert_eq!(
        bad.to_string(),
        "joint 'j' names segment 'a', which the model does not have"
    );
    let syntax = BodyModel::from_toml("name = \n").unwrap_err();
    assert!(syntax.to_string().contains("line 1"), "{syntax}");
}

/// Every built-in model survives TOML unchanged: the file format can hold any of them.
#[test]
fn builtins_round_trip_through_toml() {
    for name in builtin::NAMES {
        let m = builtin::by_name(name).unwrap();
        m.validate().unwrap();
        let back = BodyModel::from_toml(&m.to_toml()).unwrap();
        assert_eq!(back, m, "{name}");
    }
}

/// The same trial in metres and in millimetres gives the same angles.
#[test]
fn metres_and_millimetres_give_equal_angles() {
    let model = builtin::isb();
    let femur = Sequence::ZXY.matrix(EulerAngles::from_degrees(20.0, -7.0, 3.0));
    let mm = landmarks(&[(nalgebra::Matrix3::identity(), PELVIS), (femur, FEMUR)]);
    let m = Trial::new(
        mm.labels().to_vec(),
        100.0,
        LengthUnit::Metre,
        mm.positions().iter().map(|v| v / 1000.0).collect(),
    )
    .unwrap();
    let sel = Selection::joints(&model, &["right_hip"]);
    let (a, b) = (
        analyse(&mm, &model, &sel).unwrap(),
        analyse(&m, &model, &sel).unwrap(),
    );
    for (x, y) in a
        .angles(0, 0)
        .to_array()
        .iter()
        .zip(b.angles(0, 0).to_array())
    {
        assert!((x - y).abs() < 1e-12);
    }
    assert_eq!(
        m.converted_to(LengthUnit::Millimetre).unit(),
        LengthUnit::Millimetre
    );
}

/// A real C3D trial through a marker-set file, end to end: Sample01's clusters give finite,
/// smooth joint angles for every frame where the markers are present.
#[test]
#[allow(clippy::print_stderr)] // says why the test is skipped where ../shared is absent
fn c3d_sample01_through_a_marker_set_file() {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/c3d-sample01"
    );
    let path = std::path::Path::new(dir).join("Eb015pr.c3d");
    let Ok(bytes) = std::fs::read(&path) else {
        eprintln!(
            "skipping: {} not found (the shared sample data is absent)",
            path.display()
        );
        return;
    };
    let set = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/marker-sets/sample01.toml"
    );
    let model = BodyModel::from_toml(&std::fs::read_to_string(set).unwrap()).unwrap();
    let trial = um2as_core::io::c3d::parse(&bytes).unwrap().trial;
    let table = analyse(&trial, &model, &Selection::all(&model)).unwrap();
    assert_eq!((table.frames(), table.columns.len()), (450, 6));
    for c in 0..6 {
        let valid: Vec<usize> = (0..450)
            .filter(|f| !table.flags(*f, c).is_invalid())
            .collect();
        assert!(
            valid.len() > 200,
            "{}: {} valid frames",
            table.columns[c].id,
            valid.len()
        );
        // Smooth: the joint rotation changes little between consecutive valid frames at 50 Hz:
        // the 95th percentile of the steps is under 10° (swing-phase knee flexion reaches about
        // 400°/s, 8° per frame). A few larger steps remain where this 1989 recording's cluster
        // markers jump. (Per angle this need not hold: with these technical frames the hip's θ
        // sits near 83°, where φ and ψ are ill-conditioned — those frames carry the near-lock
        // flag.)
        let joint = model.joint(&table.columns[c].id).unwrap();
        let rot = |f: usize| {
            let a = table.angles(f, c).to_array();
            joint.sequence.matrix(EulerAngles::from_array(
                [0, 1, 2].map(|k| a[k] * joint.signs[k].factor()),
            ))
        };
        let mut steps: Vec<f64> = valid
            .windows(2)
            .filter(|w| w[1] == w[0] + 1)
            .map(|w| {
                let d = rot(w[0]).transpose() * rot(w[1]);
                ((d.trace() - 1.0) / 2.0)
                    .clamp(-1.0, 1.0)
                    .acos()
                    .to_degrees()
            })
            .collect();
        steps.sort_by(f64::total_cmp);
        let p95 = steps[steps.len() * 95 / 100];
        assert!(
            p95 < 10.0,
            "{}: 95th percentile step {p95}°",
            table.columns[c].id
        );
    }
}
