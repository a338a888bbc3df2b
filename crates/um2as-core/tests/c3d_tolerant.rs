//! Vendors bend the C3D specification. Where the data is still unambiguous the reader goes
//! on and says what it tolerated (a typed `C3dWarning`); where it is not, it refuses, naming
//! the group and parameter.

mod c3d_common;

use c3d_common::{Builder, Value, float, int, text, texts};
use um2as_core::io::c3d::{
    self, C3dError, C3dFile, C3dWarning, FrameCount, FrameSource, Processor,
};
use um2as_core::units::LengthUnit;

fn ok(b: &Builder) -> C3dFile {
    c3d::parse(&b.build()).unwrap_or_else(|e| panic!("{e}"))
}

fn err(b: &Builder) -> C3dError {
    c3d::parse(&b.build()).expect_err("refused")
}

#[test]
fn a_hand_made_file_reads_without_warnings() {
    let mut b = Builder::float(2, 3);
    b.simple_frames(3);
    let f = ok(&b);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.trial.labels(), ["M1", "M2"]);
    assert_eq!(f.trial.position(2, 1), [1.0, 2.0, 3.0]);
}

/// The header says 3 frames, `POINT:FRAMES` 40; the data block holds 40 frames of 32 bytes
/// (1280 bytes, 3 blocks), which only 40 is consistent with.
#[test]
fn disagreeing_frame_counts_are_settled_by_the_data_size() {
    let mut b = Builder::float(2, 40);
    b.last = 3;
    b.simple_frames(40);
    let f = ok(&b);
    assert_eq!(f.trial.frames(), 40);
    let claims = vec![
        FrameCount {
            source: FrameSource::Header,
            frames: 3,
        },
        FrameCount {
            source: FrameSource::PointFrames,
            frames: 40,
        },
    ];
    assert_eq!(
        f.warnings,
        [C3dWarning::FrameCountsDisagree { claims, used: 40 }]
    );

    // And the other way round: the header is right.
    b.last = 40;
    b.set("POINT", "FRAMES", int(3));
    assert_eq!(ok(&b).trial.frames(), 40);
}

/// 10 or 11 frames of 16 bytes both fit one 512-byte block: nothing says which is meant.
#[test]
fn frame_counts_the_data_cannot_tell_apart_are_refused() {
    let mut b = Builder::float(1, 11);
    b.last = 10;
    b.simple_frames(11);
    let e = err(&b);
    assert!(
        matches!(&e, C3dError::AmbiguousFrameCount { claims, available: 512, frame_bytes: 16 } if claims.len() == 2),
        "{e}"
    );
}

/// Regression: more than 65 535 frames as a real `POINT:FRAMES` (the header saturated).
#[test]
fn regression_float_point_frames_beyond_65535() {
    let mut b = Builder::float(1, 0);
    b.last = u16::MAX;
    b.set("POINT", "FRAMES", float(70_000.0));
    b.simple_frames(70_000);
    let f = ok(&b);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.trial.frames(), 70_000);
}

#[test]
fn the_first_frame_comes_from_header_word_4() {
    let mut b = Builder::float(1, 10);
    b.first = 31;
    b.last = 40;
    b.simple_frames(10);
    let f = ok(&b);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!((f.trial.first_frame(), f.trial.frames()), (31, 10));
}

#[test]
fn trial_start_field_wins_over_a_different_header_first_frame() {
    let mut b = Builder::float(1, 5);
    b.set(
        "TRIAL",
        "ACTUAL_START_FIELD",
        Value::Int(vec![2], vec![100, 0]),
    );
    b.set(
        "TRIAL",
        "ACTUAL_END_FIELD",
        Value::Int(vec![2], vec![104, 0]),
    );
    b.simple_frames(5);
    let f = ok(&b);
    assert_eq!(f.trial.first_frame(), 100);
    assert_eq!(
        f.warnings,
        [C3dWarning::FirstFrameDisagree {
            header: 1,
            parameter: 100
        }]
    );
}

/// Labels padded with NULs or spaces, or cut by a NUL with junk behind it, are trimmed.
#[test]
fn padded_labels_are_trimmed() {
    let mut b = Builder::float(3, 1);
    let labels = [
        b"RHEE\0\0\0\0".to_vec(),
        b"  LHEE  ".to_vec(),
        b"RTOE\0junk".to_vec(),
    ];
    b.set("POINT", "LABELS", Value::Texts(8, 0, labels.to_vec()));
    b.simple_frames(1);
    let f = ok(&b);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.trial.labels(), ["RHEE", "LHEE", "RTOE"]);
}

/// Replacements avoid every label in the file: the empty label 1 would be `POINT2`, but
/// point 3 is called that, so it becomes `POINT2_2`.
#[test]
fn missing_empty_and_duplicate_labels_are_replaced_with_warnings() {
    let mut b = Builder::float(5, 1);
    b.set("POINT", "LABELS", texts(6, &["A", "", "A", "POINT2"]));
    b.simple_frames(1);
    let f = ok(&b);
    assert_eq!(
        f.trial.labels(),
        ["A", "POINT2_2", "A_2", "POINT2", "POINT5"]
    );
    let replaced: Vec<(usize, &str, &str)> = f
        .warnings
        .iter()
        .filter_map(|w| match w {
            C3dWarning::LabelReplaced {
                index,
                original,
                renamed,
            } => Some((*index, &original[..], &renamed[..])),
            _ => None,
        })
        .collect();
    assert_eq!(
        replaced,
        [(1, "", "POINT2_2"), (2, "A", "A_2"), (4, "", "POINT5")]
    );
    assert_eq!(replaced.len(), f.warnings.len());
}

#[test]
fn non_utf8_labels_are_converted_lossily_with_a_warning() {
    let mut b = Builder::float(1, 1);
    b.set(
        "POINT",
        "LABELS",
        Value::Texts(4, b' ', vec![vec![b'R', 0xe9, b'L']]),
    );
    b.simple_frames(1);
    let f = ok(&b);
    assert_eq!(f.trial.labels(), ["R\u{fffd}L"]);
    let w = C3dWarning::NonUtf8Text {
        group: "POINT".into(),
        parameter: "LABELS".into(),
    };
    assert_eq!(f.warnings, [w]);
}

/// Sample01 with its processor byte zeroed: only the Intel (or MIPS) byte order gives a
/// plausible header, so it is read as that, with a warning, and gives the same data.
#[test]
fn an_unknown_processor_byte_is_read_in_the_only_plausible_byte_order() {
    for (code, assumed) in [("pi", Processor::Intel), ("si", Processor::Mips)] {
        let Some(mut bytes) = c3d_common::sample(code) else {
            return;
        };
        let want = c3d::parse(&bytes).unwrap();
        bytes[515] = 0;
        let f = c3d::parse(&bytes).unwrap();
        let w = C3dWarning::UnknownProcessor {
            byte: 0,
            offset: 515,
            assumed,
        };
        assert_eq!(f.warnings, [w], "{code}");
        assert_eq!(f.processor, assumed);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(f.trial.positions()),
            bits(want.trial.positions()),
            "{code}"
        );
    }
}

#[test]
fn disagreeing_rates_are_refused_naming_point_rate() {
    let mut b = Builder::float(1, 2);
    b.set("POINT", "RATE", float(120.0));
    b.simple_frames(2);
    let e = err(&b);
    assert!(
        matches!(
            e,
            C3dError::Inconsistent {
                group: "POINT",
                parameter: "RATE",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("POINT:RATE"), "{e}");
}

/// With analog channels, ANALOG:RATE / samples per frame says which rate is meant.
#[test]
fn disagreeing_rates_are_settled_by_the_analog_rate() {
    let mut b = Builder::float(1, 2);
    b.set("POINT", "RATE", float(120.0));
    b.set("ANALOG", "USED", int(1));
    b.set("ANALOG", "RATE", float(400.0));
    b.analog_total = 4;
    b.analog_samples = 4;
    for _ in 0..2 {
        b.float_frame(&[[1.0, 2.0, 3.0, 0.0], [0.5, 0.25, 0.125, 1.0]]); // 1 point, 4 samples
    }
    let f = ok(&b);
    assert_eq!(f.trial.rate_hz(), 100.0);
    assert!(f.warnings.contains(&C3dWarning::RateDisagree {
        header: 100.0,
        parameter: Some(120.0),
        used: 100.0
    }));
    assert_eq!(f.analog.value(1, 0), 0.25);
    assert_eq!(f.analog.rate_hz, 400.0);
}

#[test]
fn a_zero_header_rate_falls_back_to_point_rate() {
    let mut b = Builder::float(1, 2);
    b.rate = 0.0;
    b.simple_frames(2);
    let f = ok(&b);
    assert_eq!(f.trial.rate_hz(), 100.0);
    let w = C3dWarning::RateDisagree {
        header: f64::NAN,
        parameter: Some(100.0),
        used: 100.0,
    };
    assert!(
        matches!(&f.warnings[..], [C3dWarning::RateDisagree { parameter: Some(p), used, .. }] if *p == 100.0 && *used == 100.0),
        "{w:?}"
    );
}

/// The header scale says integer storage (+0.1), POINT:SCALE float (−0.1), or the other way
/// round. 100 frames of one point are 1600 bytes as floats (4 blocks), 800 as integers (2
/// blocks): the storage whose frame size the data block is consistent with wins.
#[test]
fn a_scale_sign_disagreement_is_settled_by_the_data_size() {
    // Float data, integer header.
    let mut b = Builder::float(1, 100);
    b.scale = 0.1;
    b.simple_frames(100);
    let f = ok(&b);
    assert_eq!(f.trial.position(99, 0), [1.0, 2.0, 3.0]);
    assert!(
        matches!(
            &f.warnings[..],
            [C3dWarning::ScaleDisagree { header, parameter: Some(p), used }]
                if *header > 0.0 && *p < 0.0 && *used < 0.0
        ),
        "{:?}",
        f.warnings
    );

    // Integer data, float header.
    let mut b = Builder::float(1, 100);
    b.set("POINT", "SCALE", float(0.5));
    for _ in 0..100 {
        [2i16, 4, 6, 0]
            .iter()
            .for_each(|v| b.data.extend(v.to_le_bytes()));
    }
    let f = ok(&b);
    assert_eq!(f.trial.position(99, 0), [1.0, 2.0, 3.0]);
    assert!(matches!(
        &f.warnings[..],
        [C3dWarning::ScaleDisagree { used: 0.5, .. }]
    ));
}

/// Four frames of one point fit one block as floats (64 bytes) or as integers (32 bytes):
/// nothing says which storage is meant.
#[test]
fn a_scale_sign_disagreement_the_data_cannot_settle_is_refused() {
    let mut b = Builder::float(1, 4);
    b.scale = 0.1;
    b.simple_frames(4);
    let e = err(&b);
    assert!(
        matches!(
            e,
            C3dError::Inconsistent {
                group: "POINT",
                parameter: "SCALE",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_missing_point_used_falls_back_to_the_header() {
    let mut b = Builder::float(2, 1);
    b.remove("POINT", "USED");
    b.simple_frames(1);
    let f = ok(&b);
    assert_eq!(f.trial.markers(), 2);
    assert!(matches!(
        &f.warnings[..],
        [C3dWarning::ParameterMissing {
            group: "POINT",
            parameter: "USED",
            ..
        }]
    ));
}

#[test]
fn metres_are_kept_as_metres() {
    let mut b = Builder::float(1, 1);
    b.set("POINT", "UNITS", text("m"));
    b.simple_frames(1);
    let f = ok(&b);
    assert_eq!(f.trial.unit(), LengthUnit::Metre);
    assert_eq!(f.trial.position(0, 0), [1.0, 2.0, 3.0], "not rescaled");
}

#[test]
fn nan_and_infinite_coordinates_are_missing_points_with_a_warning() {
    let mut b = Builder::float(3, 1);
    b.float_frame(&[
        [f32::NAN, 0.0, 0.0, 0.0],
        [1.0, f32::INFINITY, 0.0, 0.0],
        [1.0, 2.0, 3.0, 0.0],
    ]);
    let f = ok(&b);
    assert!(f.trial.position(0, 0)[2].is_nan() && f.trial.position(0, 1)[0].is_nan());
    assert_eq!(f.trial.position(0, 2), [1.0, 2.0, 3.0]);
    assert_eq!(
        f.warnings,
        [C3dWarning::NonFiniteData {
            points: 2,
            analog: 0
        }]
    );
}

/// Integer storage: coordinates × POINT:SCALE; residual word negative → missing; otherwise
/// low byte × |scale| (the high byte, the camera mask, does not count).
#[test]
fn integer_storage_residuals_and_camera_masks() {
    let mut b = Builder::float(3, 1);
    b.scale = 0.5;
    b.set("POINT", "SCALE", float(0.5));
    let mut frame = Vec::new();
    for p in [[10i16, -20, 30, 0x3f_04], [1, 2, 3, -1], [4, 5, 6, 0x7f_00]] {
        p.iter().for_each(|v| frame.extend(v.to_le_bytes()));
    }
    b.data = frame;
    let f = ok(&b);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.trial.position(0, 0), [5.0, -10.0, 15.0]);
    assert_eq!(f.residual(0, 0), 2.0, "4 × 0.5, camera mask 0x3f ignored");
    assert!(f.trial.position(0, 1)[0].is_nan() && f.residual(0, 1).is_nan());
    assert_eq!(f.residual(0, 2), 0.0);
}

#[test]
fn unsigned_integer_analog_uses_unsigned_offsets() {
    let mut b = Builder::float(1, 1);
    b.scale = 1.0;
    b.set("POINT", "SCALE", float(1.0));
    b.set("ANALOG", "USED", int(2));
    b.set("ANALOG", "RATE", float(100.0));
    b.set("ANALOG", "FORMAT", text("UNSIGNED"));
    b.set("ANALOG", "OFFSET", Value::Int(vec![2], vec![-32768, 0])); // 32768 unsigned
    b.set("ANALOG", "SCALE", Value::Float(vec![2], vec![0.5, 2.0]));
    b.set("ANALOG", "GEN_SCALE", float(2.0));
    b.set("ANALOG", "LABELS", texts(2, &["a", "b"]));
    b.analog_total = 2;
    b.analog_samples = 1;
    for v in [1i16, 2, 3, 0] {
        b.data.extend(v.to_le_bytes());
    }
    b.data.extend(40000u16.to_le_bytes());
    b.data.extend(7u16.to_le_bytes());
    let f = ok(&b);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.analog.value(0, 0), (40000.0 - 32768.0) * 0.5 * 2.0);
    assert_eq!(f.analog.value(0, 1), 7.0 * 2.0 * 2.0);
    assert_eq!(f.analog.labels, ["a", "b"]);
}

/// The EVENT group's (minutes, seconds) pairs are seconds; it wins over header events.
#[test]
fn event_group_times_are_minutes_and_seconds() {
    let mut b = Builder::float(1, 1);
    b.header_events = vec![("HDR", 9.0)];
    b.set("EVENT", "USED", int(2));
    b.set("EVENT", "LABELS", texts(11, &["Foot Strike", "Foot Off"]));
    b.set("EVENT", "CONTEXTS", texts(5, &["Left", "Right"]));
    b.set(
        "EVENT",
        "TIMES",
        Value::Float(vec![2, 2], vec![1.0, 2.5, 0.0, 3.25]),
    );
    b.simple_frames(1);
    let f = ok(&b);
    let got: Vec<(&str, &str, f64)> = f
        .events
        .iter()
        .map(|e| (&e.label[..], &e.context[..], e.time_s))
        .collect();
    assert_eq!(
        got,
        [("Foot Strike", "Left", 62.5), ("Foot Off", "Right", 3.25)]
    );

    b.remove("EVENT", "USED")
        .remove("EVENT", "LABELS")
        .remove("EVENT", "CONTEXTS");
    b.remove("EVENT", "TIMES");
    let f = ok(&b);
    assert_eq!(f.events.len(), 1);
    assert_eq!((&f.events[0].label[..], f.events[0].time_s), ("HDR", 9.0));
}

#[test]
fn event_used_beyond_the_arrays_reads_what_is_there() {
    let mut b = Builder::float(1, 1);
    b.set("EVENT", "USED", int(5));
    b.set("EVENT", "LABELS", texts(2, &["A"]));
    b.set("EVENT", "TIMES", Value::Float(vec![2, 1], vec![0.0, 1.5]));
    b.simple_frames(1);
    let f = ok(&b);
    assert_eq!(f.events.len(), 1);
    assert_eq!(
        f.warnings,
        [C3dWarning::EventsIncomplete {
            used: 5,
            available: 1
        }]
    );
}

#[test]
fn a_parameter_of_unknown_type_is_skipped_with_a_warning() {
    let mut b = Builder::float(1, 1);
    b.set("POINT", "ODD", Value::Raw(3, vec![], vec![1, 2, 3]));
    b.simple_frames(1);
    let f = ok(&b);
    assert!(
        matches!(&f.warnings[..], [C3dWarning::ParameterSkipped { name, .. }] if name == "ODD")
    );
    assert!(f.parameters.get("POINT", "ODD").is_none());
}
