//! The c3d.org Sample01 files: one recording stored six ways (Intel, DEC, SGI/MIPS × integer,
//! float) must read the same, and match the values a peer library's test suite asserts
//! (BTK `Testing/Code/C3DFileReaderTest.h`; listed in shared/data/README.md).

mod c3d_common;

use um2as_core::io::c3d::{self, C3dFile, Processor};
use um2as_core::units::LengthUnit;

const CODES: [&str; 6] = ["pi", "pr", "vi", "vr", "si", "sr"];

/// The peer suite's tolerance.
const TOL: f64 = 1e-4;

fn read(code: &str) -> Option<C3dFile> {
    let bytes = c3d_common::sample(code)?;
    Some(c3d::parse(&bytes).unwrap_or_else(|e| panic!("Eb015{code}: {e}")))
}

fn all() -> Option<Vec<(&'static str, C3dFile)>> {
    CODES.iter().map(|&c| read(c).map(|f| (c, f))).collect()
}

#[test]
fn every_encoding_matches_the_peer_asserted_values() {
    let Some(files) = all() else { return };
    for (code, f) in &files {
        let t = &f.trial;
        assert!(f.warnings.is_empty(), "{code}: {:?}", f.warnings);
        assert_eq!(
            (t.markers(), t.frames(), t.rate_hz()),
            (26, 450, 50.0),
            "{code}"
        );
        assert_eq!(
            (t.first_frame(), t.unit()),
            (1, LengthUnit::Millimetre),
            "{code}"
        );
        assert_eq!(t.labels()[0], "RFT1", "{code}");
        assert!(
            (t.position(8, 0)[0] - 250.4166).abs() < TOL,
            "{code}: {:?}",
            t.position(8, 0)
        );
        let p = t.position(16, 17);
        for (got, want) in p.iter().zip([285.0, 222.4166, 564.4166]) {
            assert!(
                (got - want).abs() < TOL,
                "{code}: point 17 frame 16 = {p:?}"
            );
        }
        assert!(
            (f.residual(0, 0) - 1.3333).abs() < TOL,
            "{code}: {}",
            f.residual(0, 0)
        );
        assert!(
            (f.residual(20, 14) - 1.91667).abs() < TOL,
            "{code}: {}",
            f.residual(20, 14)
        );
        assert_eq!(
            (f.analog.channels(), f.analog.rate_hz),
            (16, 200.0),
            "{code}"
        );
        assert_eq!(f.analog.samples_per_frame, 4, "{code}");
        assert_eq!(f.analog.samples(), 1800, "{code}");
        assert!((f.analog.value(0, 0) + 26.6599).abs() < 1e-3, "{code}");
        assert!((f.analog.value(1, 0) + 25.8).abs() < 1e-3, "{code}");
        let events: Vec<(&str, f64)> = f.events.iter().map(|e| (&e.label[..], e.time_s)).collect();
        assert_eq!(events.len(), 3, "{code}: {events:?}");
        for ((label, time), (want_label, want_time)) in
            events
                .iter()
                .zip([("RIC", 2.72), ("RHS", 5.40), ("RTO", 7.32)])
        {
            assert_eq!(*label, want_label, "{code}");
            assert!((time - want_time).abs() < TOL, "{code}: {label} at {time}");
        }
    }
}

#[test]
fn processor_types_are_recognised() {
    let Some(files) = all() else { return };
    let want = [
        Processor::Intel,
        Processor::Intel,
        Processor::Dec,
        Processor::Dec,
    ];
    let want = want.iter().chain(&[Processor::Mips, Processor::Mips]);
    for ((code, f), want) in files.iter().zip(want) {
        assert_eq!(f.processor, *want, "{code}");
    }
}

/// Same storage, other processor: DEC and MIPS decoding must give the Intel values exactly.
#[test]
fn encodings_of_the_same_storage_read_bit_for_bit_equal() {
    let Some(files) = all() else { return };
    let [(_, pi), (_, pr), (_, vi), (_, vr), (_, si), (_, sr)] = &files[..] else {
        panic!()
    };
    for (name, a, b) in [
        ("vi", pi, vi),
        ("si", pi, si),
        ("vr", pr, vr),
        ("sr", pr, sr),
    ] {
        assert_eq!(
            bits(a.trial.positions()),
            bits(b.trial.positions()),
            "{name}"
        );
        assert_eq!(bits(&a.residuals), bits(&b.residuals), "{name}");
        assert_eq!(bits(&a.analog.values), bits(&b.analog.values), "{name}");
        assert_eq!(a.trial.labels(), b.trial.labels(), "{name}");
        assert_eq!(a.trial.rate_hz(), b.trial.rate_hz(), "{name}");
        assert_eq!(a.analog.labels, b.analog.labels, "{name}");
        assert_eq!(a.events, b.events, "{name}");
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Integer and float storage hold the same recording but not the same numbers: the float
/// files hold `f32(raw / 12)`, the integer files `raw` with POINT:SCALE = `f32(1/12)`, which is
/// 3.0e-8 too large relative. So they differ by up to that relative error plus half an `f32`
/// step (6.0e-8 relative): tolerance 1e-7 × |x|, 0.25 µm at 2.5 m. Observed: 1.0e-4 mm at
/// the largest coordinates (about 2.5 m).
#[test]
fn integer_and_float_encodings_agree() {
    let Some(files) = all() else { return };
    let (int, float) = (&files[0].1, &files[1].1);
    assert_eq!(int.trial.labels(), float.trial.labels());
    let mut worst = 0.0f64;
    for (a, b) in int.trial.positions().iter().zip(float.trial.positions()) {
        assert_eq!(a.is_nan(), b.is_nan(), "same points missing");
        if !a.is_nan() {
            assert!((a - b).abs() <= 1e-7 * a.abs().max(1.0), "{a} and {b}");
            worst = worst.max((a - b).abs());
        }
    }
    assert!(
        worst > 0.0 && worst < 2.5e-4,
        "largest difference {worst} mm"
    );
    for (a, b) in int.residuals.iter().zip(&float.residuals) {
        assert!(a.to_bits() == b.to_bits(), "residuals {a} and {b}");
    }
    for (a, b) in int.analog.values.iter().zip(&float.analog.values) {
        assert!((a - b).abs() < 1e-3, "analog {a} and {b}");
    }
}

#[test]
fn missing_points_are_nan_with_nan_residuals() {
    let Some(f) = read("pi") else { return };
    let missing: usize = (0..26).map(|m| f.trial.missing_frames(m)).sum();
    assert!(missing > 0, "Sample01 has occluded points");
    for frame in 0..f.trial.frames() {
        for m in 0..26 {
            let p = f.trial.position(frame, m);
            assert_eq!(p[0].is_nan(), f.residual(frame, m).is_nan());
            assert_eq!(
                p.iter().filter(|v| v.is_nan()).count() % 3,
                0,
                "all three or none"
            );
        }
    }
}

/// Regression: the residual is the low byte of the residual word, not the camera mask (one
/// peer reads the high byte and gets 5.1667 for point 14 in frame 20).
#[test]
fn regression_residual_is_the_low_byte_not_the_camera_mask() {
    let Some(f) = read("pi") else { return };
    assert!((f.residual(20, 14) - 5.1667).abs() > 1.0);
    assert!((f.residual(20, 14) - 1.91667).abs() < TOL);
}

/// Regression: POINT:LABELS holds 48 entries but POINT:USED is 26; USED decides.
#[test]
fn regression_point_used_decides_not_the_label_count() {
    let Some(f) = read("pi") else { return };
    let labels = f.parameters.get("POINT", "LABELS").expect("POINT:LABELS");
    assert_eq!(labels.dims, [4, 48]);
    assert_eq!(labels.strings().len(), 48);
    assert_eq!(
        f.parameters.get("POINT", "USED").and_then(|p| p.count()),
        Some(26)
    );
    assert_eq!(f.trial.markers(), 26);
    assert_eq!(f.trial.labels()[25], "pv4");
}

#[test]
fn every_parameter_group_is_queryable() {
    let Some(f) = read("vr") else { return };
    let names: Vec<&str> = f.parameters.groups().iter().map(|g| &g.name[..]).collect();
    assert_eq!(
        names,
        ["POINT", "ANALOG", "FORCE_PLATFORM", "FPLOC", "SUBJECT"]
    );
    let p = &f.parameters;
    assert_eq!(
        p.get("SUBJECT", "NAME").unwrap().strings(),
        ["elizabeth baumgartner"]
    );
    assert_eq!(p.get("force_platform", "used").unwrap().count(), Some(2));
    let corners = p.get("FORCE_PLATFORM", "CORNERS").unwrap();
    assert_eq!(corners.dims, [3, 4, 2]);
    // A DEC real, converted: the first corner's x.
    assert!((corners.to_f64s()[0] - 520.0451).abs() < 1e-3);
    assert_eq!(p.get("ANALOG", "GEN_SCALE").unwrap().first_f64(), Some(0.5));
    assert_eq!(
        p.group("POINT").unwrap().description,
        "3-D point parameters"
    );
    assert_eq!(f.analog.labels[0], "FX1");
    assert_eq!(f.analog.units[3], "ntmm");
}

#[test]
fn read_from_a_stream_equals_parse() {
    let Some(bytes) = c3d_common::sample("si") else {
        return;
    };
    let a = c3d::read(&bytes[..]).unwrap();
    let b = c3d::parse(&bytes).unwrap();
    assert_eq!(bits(a.trial.positions()), bits(b.trial.positions()));
    assert_eq!(a.events, b.events);
}
