//! Hostile input: every byte string is refused with a typed error (never a panic, a hang or
//! an allocation beyond the file), and the error is the specific one for what is wrong.
//!
//! Memory: the reader allocates for data only after checking `frames × frame size` against
//! the bytes after the data start (`C3dError::DataTruncated`), and for a parameter only after
//! checking its size against the file (`C3dError::ParameterRecordTruncated`). So a small file
//! that claims 10^9 frames is refused before anything is allocated for them; the tests below
//! check that such claims get exactly those errors. (A counting allocator would need
//! `unsafe`, which the workspace forbids.)

mod c3d_common;

use c3d_common::{Builder, Value, float, int, text};
use proptest::prelude::*;
use um2as_core::io::c3d::{self, C3dError, C3dWarning};

fn err(bytes: &[u8]) -> C3dError {
    match c3d::parse(bytes) {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

#[test]
fn an_empty_file_is_too_short() {
    assert!(matches!(err(&[]), C3dError::TooShort { len: 0 }));
}

/// The 100 bytes hold header words 1–50, including the (16-bit) frame numbers; 10^9 frames
/// cannot even be stated there, and the file is refused before anything else is read.
#[test]
fn a_100_byte_file_claiming_a_billion_frames_is_too_short() {
    let mut bytes = vec![0u8; 100];
    bytes[0] = 2;
    bytes[1] = 0x50;
    bytes[2..4].copy_from_slice(&1u16.to_le_bytes()); // one point
    bytes[6..8].copy_from_slice(&1u16.to_le_bytes());
    bytes[8..10].copy_from_slice(&u16::MAX.to_le_bytes());
    assert!(matches!(err(&bytes), C3dError::TooShort { len: 100 }));
}

/// A 1.5 kB file whose `POINT:FRAMES` (a real) claims 10^9 frames.
#[test]
fn a_small_file_claiming_a_billion_frames_is_refused_with_the_sizes() {
    let mut b = Builder::float(2, 0);
    b.set("POINT", "FRAMES", float(1e9));
    let bytes = b.build();
    assert_eq!(bytes.len(), 1024);
    let e = err(&bytes);
    let C3dError::DataTruncated {
        frames,
        points,
        analog,
        value_bytes,
        needed,
        available,
        offset,
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!(
        (frames, points, analog, value_bytes),
        (1_000_000_000, 2, 0, 4)
    );
    assert_eq!((needed, available, offset), (32_000_000_000, 0, 1024));
    let message = e.to_string();
    assert!(
        message.contains("1000000000 frames × 2 points"),
        "{message}"
    );
    assert!(
        message.contains("0 bytes after byte offset 1024"),
        "{message}"
    );
}

/// The header's frame words are 16-bit; claims past 65 535 frames come from the TRIAL fields.
#[test]
fn trial_fields_claiming_2_pow_31_frames_are_refused() {
    let mut b = Builder::float(1, 0);
    b.remove("POINT", "FRAMES");
    b.set(
        "TRIAL",
        "ACTUAL_START_FIELD",
        Value::Int(vec![2], vec![1, 0]),
    );
    b.set(
        "TRIAL",
        "ACTUAL_END_FIELD",
        Value::Int(vec![2], vec![0, -32768]),
    ); // 2^31
    b.simple_frames(3);
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::DataTruncated {
                frames: 2_147_483_648,
                points: 1,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_million_markers_is_not_a_16_bit_count() {
    let mut b = Builder::float(1, 1);
    b.set("POINT", "USED", float(1e6));
    b.simple_frames(1);
    let e = err(&b.build());
    assert!(
        matches!(
            &e,
            C3dError::InvalidParameter {
                group: "POINT",
                parameter: "USED",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("POINT:USED"));
}

/// `POINT:USED` = −1 as a signed word is 65 535 points (counts are read unsigned).
#[test]
fn a_negative_point_count_is_65535_points_and_does_not_fit() {
    let mut b = Builder::float(1, 10);
    b.simple_frames(10); // 10 frames of 1 point
    b.set("POINT", "USED", int(-1));
    b.points = u16::MAX;
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::DataTruncated {
                frames: 10,
                points: 65535,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_parameter_block_past_the_end_is_refused() {
    let mut bytes = Builder::float(1, 1).build();
    bytes[0] = 200;
    let e = err(&bytes);
    assert!(
        matches!(
            e,
            C3dError::ParameterSectionOutOfBounds {
                block: 200,
                offset: 101_888,
                file_len: 1024
            }
        ),
        "{e}"
    );
    bytes[0] = 1;
    assert!(matches!(
        err(&bytes),
        C3dError::ParameterBlockInHeader { block: 1 }
    ));
    bytes[0] = 0;
    assert!(matches!(
        err(&bytes),
        C3dError::ParameterBlockInHeader { block: 0 }
    ));
}

#[test]
fn a_parameter_section_longer_than_the_file_is_refused() {
    let mut b = Builder::float(1, 1);
    b.blocks = Some(50);
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::ParameterSectionTruncated {
                offset: 512,
                blocks: 50,
                end: 26_112,
                ..
            }
        ),
        "{e}"
    );
}

/// Dimensions are bytes: 255 × 255 × 255 reals is 66 MB, far past the end of the file.
#[test]
fn a_parameter_larger_than_the_file_is_refused_before_allocating() {
    let mut b = Builder::float(1, 1);
    b.set("POINT", "HUGE", Value::Raw(4, vec![255, 255, 255], vec![]));
    b.simple_frames(1);
    let e = err(&b.build());
    assert!(
        matches!(&e, C3dError::ParameterRecordTruncated { name, .. } if name == "HUGE"),
        "{e}"
    );
}

#[test]
fn a_data_start_past_the_end_is_refused() {
    let mut b = Builder::float(1, 1);
    b.data_block = Some(40);
    b.remove("POINT", "DATA_START");
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::DataStartOutOfBounds {
                block: 40,
                offset: 19_968,
                ..
            }
        ),
        "{e}"
    );
    b.data_block = Some(0);
    assert!(matches!(
        err(&b.build()),
        C3dError::DataStartOutOfBounds { block: 0, .. }
    ));
}

#[test]
fn zero_points_is_refused() {
    let mut b = Builder::float(1, 1);
    b.set("POINT", "USED", int(0));
    assert!(matches!(err(&b.build()), C3dError::NoPoints));
}

#[test]
fn no_usable_rate_anywhere_is_refused_naming_point_rate() {
    let mut b = Builder::float(1, 1);
    b.rate = 0.0;
    b.set("POINT", "RATE", float(f32::NAN));
    b.simple_frames(1);
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::InvalidParameter {
                group: "POINT",
                parameter: "RATE",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn no_usable_scale_anywhere_is_refused_naming_point_scale() {
    let mut b = Builder::float(1, 1);
    b.scale = 0.0;
    b.set("POINT", "SCALE", float(f32::INFINITY));
    b.simple_frames(1);
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::InvalidParameter {
                group: "POINT",
                parameter: "SCALE",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn no_frame_count_anywhere_is_refused() {
    let mut b = Builder::float(1, 0);
    b.remove("POINT", "FRAMES");
    b.simple_frames(4);
    let e = err(&b.build());
    assert!(
        matches!(
            e,
            C3dError::MissingParameter {
                group: "POINT",
                parameter: "FRAMES"
            }
        ),
        "{e}"
    );
}

#[test]
fn unknown_units_are_refused_not_rescaled() {
    let mut b = Builder::float(1, 1);
    b.set("POINT", "UNITS", text("cm"));
    b.simple_frames(1);
    assert!(matches!(err(&b.build()), C3dError::UnsupportedUnit { value } if value == "cm"));
}

/// Regression: renaming n copies of one label searched `_2`, `_3`, … from the start for
/// each copy (quadratic: 20 000 copies took minutes). Labels split over 79 `LABELSk`.
#[test]
fn regression_many_identical_labels_are_renamed_in_linear_time() {
    let n: usize = 20_000;
    let mut b = Builder::float(1, 0);
    b.points = n as u16;
    b.set("POINT", "USED", int(n as i16));
    b.set("POINT", "LABELS", c3d_common::texts(1, &["A"; 255]));
    for k in 2..=n.div_ceil(255) {
        b.set(
            "POINT",
            &format!("LABELS{k}"),
            c3d_common::texts(1, &["A"; 255]),
        );
    }
    let f = c3d::parse(&b.build()).unwrap();
    let labels = f.trial.labels();
    assert_eq!(
        (labels.len(), &labels[0][..], &labels[n - 1][..]),
        (n, "A", "A_20000")
    );
    assert_eq!(f.warnings.len(), n - 1, "one LabelReplaced per copy");
}

/// Regression: duplicate detection and the `LABELS2…` lookup were quadratic in the number of
/// parameters in a group. 60 000 parameters (a 1 MB section, so its block count byte is 0).
#[test]
fn regression_tens_of_thousands_of_parameters_parse_in_linear_time() {
    let mut b = Builder::float(1, 1);
    for k in 2..60_000 {
        b.params.push((
            "POINT".into(),
            format!("LABELS{k}"),
            Value::Raw(-1, vec![0, 1], vec![]),
        ));
    }
    b.params.push(("POINT".into(), "LABELS9".into(), int(1))); // a duplicate
    b.blocks = Some(0);
    b.simple_frames(1);
    let f = c3d::parse(&b.build()).unwrap();
    assert_eq!(f.trial.labels(), ["M1"]);
    assert_eq!(
        f.parameters.group("POINT").unwrap().parameters.len(),
        60_004
    );
    assert!(f.warnings.contains(&C3dWarning::DuplicateParameter {
        name: "POINT:LABELS9".into()
    }));
    assert!(matches!(
        f.warnings[0],
        C3dWarning::ParameterBlockCountZero { .. }
    ));
}

/// Deterministic garbage (a linear congruential generator).
fn garbage(len: usize, seed: u64) -> Vec<u8> {
    let mut x = seed;
    (0..len)
        .map(|_| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (x >> 56) as u8
        })
        .collect()
}

#[test]
fn garbage_is_not_c3d() {
    let mut bytes = garbage(4096, 7);
    bytes[1] = 0x51;
    assert!(matches!(err(&bytes), C3dError::NotC3d { found: 0x51 }));
}

/// Garbage behind a valid start (key, parameter block 2, Intel). First the section header's
/// block count (garbage: 26) runs past the 4 kB file; with 2 blocks declared the garbage
/// records end the section early, and the garbage header word 9 puts the data past the end.
#[test]
fn garbage_with_a_c3d_key_is_refused_at_the_first_impossible_claim() {
    let mut bytes = garbage(4096, 7);
    bytes[0] = 2;
    bytes[1] = 0x50;
    bytes[512 + 3] = 84;
    let e = err(&bytes);
    assert!(
        matches!(
            e,
            C3dError::ParameterSectionTruncated {
                offset: 512,
                blocks: 26,
                ..
            }
        ),
        "{e}"
    );
    bytes[512 + 2] = 2;
    let block = u32::from(u16::from_le_bytes([bytes[16], bytes[17]]));
    let e = err(&bytes);
    assert!(
        matches!(e, C3dError::DataStartOutOfBounds { block: b, file_len: 4096, .. } if b == block),
        "{e}"
    );
}

#[test]
fn an_unknown_processor_in_garbage_is_refused() {
    let mut bytes = garbage(4096, 11);
    bytes[0] = 2;
    bytes[1] = 0x50;
    bytes[512 + 3] = 0;
    bytes[16..18].copy_from_slice(&[0xff, 0xff]); // no plausible data start in either order
    assert!(matches!(
        err(&bytes),
        C3dError::UnknownProcessor {
            byte: 0,
            offset: 515
        }
    ));
}

/// Sample01 cut at many lengths: before the header ends, inside the parameter section's
/// 4-byte header, inside the parameter section, inside the data (each with its error), and
/// in the final block's padding (still complete).
#[test]
fn truncated_sample01_gives_the_error_of_where_it_was_cut() {
    for code in ["pi", "pr", "vi", "vr", "si", "sr"] {
        let Some(full) = c3d_common::sample(code) else {
            return;
        };
        let word = if code.ends_with('i') { 2 } else { 4 };
        let data_end = 5120 + 450 * (26 * 4 + 64) * word;
        let mut lengths: Vec<usize> = (0..full.len()).step_by(997).collect();
        lengths.extend([
            511,
            512,
            515,
            516,
            4724,
            4725,
            5119,
            5120,
            5121,
            data_end - 1,
            data_end,
        ]);
        lengths.extend([full.len() - 1, full.len()]);
        for len in lengths {
            let r = c3d::parse(&full[..len]);
            let ok = match &r {
                _ if len < 512 => matches!(r, Err(C3dError::TooShort { len: l }) if l == len),
                _ if len < 516 => {
                    matches!(
                        r,
                        Err(C3dError::ParameterSectionOutOfBounds { block: 2, .. })
                    )
                }
                _ if len < 5120 => matches!(
                    r,
                    Err(C3dError::ParameterSectionTruncated {
                        offset: 512,
                        blocks: 9,
                        end: 5120,
                        ..
                    })
                ),
                _ if len < data_end => matches!(
                    r,
                    Err(C3dError::DataTruncated {
                        frames: 450,
                        points: 26,
                        analog: 64,
                        ..
                    })
                ),
                Ok(f) => f.trial.frames() == 450 && f.warnings.is_empty(),
                Err(_) => false,
            };
            assert!(ok, "Eb015{code} cut at {len}: {:?}", r.map(|f| f.warnings));
        }
    }
}

fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8)], head: bool) -> Vec<u8> {
    let n = bytes.len();
    for &(at, v) in edits {
        // Most edits in the header and parameters, where the structure is.
        let at = if head { at % 5120.min(n) } else { at % n };
        bytes[at] = v;
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..3000)) {
        let _ = c3d::parse(&bytes);
    }

    /// Arbitrary bytes behind a valid start, to get past the first checks.
    #[test]
    fn arbitrary_bytes_after_a_c3d_start_never_panic(
        mut bytes in prop::collection::vec(any::<u8>(), 520..4000),
        processor in 83u8..88,
    ) {
        bytes[0] = 2;
        bytes[1] = 0x50;
        bytes[515] = processor;
        let _ = c3d::parse(&bytes);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mutated_sample01_never_panics(
        code in prop::sample::select(vec!["pi", "pr", "vi", "vr", "si", "sr"]),
        edits in prop::collection::vec((any::<usize>(), any::<u8>()), 1..12),
        head in any::<bool>(),
        cut in any::<Option<usize>>(),
    ) {
        let Some(bytes) = c3d_common::sample(code) else { return Ok(()) };
        let mut bytes = mutate(bytes, &edits, head);
        if let Some(cut) = cut {
            bytes.truncate(cut % (bytes.len() + 1));
        }
        if let Ok(f) = c3d::parse(&bytes) {
            // Whatever was accepted is consistent.
            prop_assert_eq!(f.residuals.len(), f.trial.frames() * f.trial.markers());
            prop_assert_eq!(f.analog.values.len(), f.analog.samples() * f.analog.channels());
        }
    }

    /// Hand-made files with random parameter values never panic either.
    #[test]
    fn random_parameter_values_never_panic(
        used in any::<i16>(),
        frames in any::<i16>(),
        scale in any::<f32>(),
        rate in any::<f32>(),
        analog_used in any::<i16>(),
        analog_total in any::<u16>(),
        analog_samples in any::<u16>(),
        first in any::<u16>(),
        last in any::<u16>(),
        data_frames in 0usize..20,
    ) {
        let mut b = Builder::float(2, 5);
        b.set("POINT", "USED", int(used));
        b.set("POINT", "FRAMES", int(frames));
        b.set("POINT", "SCALE", float(scale));
        b.set("POINT", "RATE", float(rate));
        b.set("ANALOG", "USED", int(analog_used));
        b.analog_total = analog_total;
        b.analog_samples = analog_samples;
        b.first = first;
        b.last = last;
        b.simple_frames(data_frames);
        let _ = c3d::parse(&b.build());
    }
}
