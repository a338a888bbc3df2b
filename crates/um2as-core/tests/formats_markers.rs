//! Marker formats: TRC and marker CSV. Round trips to the last bit and the same data in
//! several encodings reading equal; malformed input is in `formats_markers_errors.rs`.

use proptest::prelude::*;
use um2as_core::io::csv_markers::{self, ReadOptions};
use um2as_core::io::tdc;
use um2as_core::io::trc;
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;

mod formats_common;
use formats_common::trc_text;

/// Bit equality of two trials (NaN equal to NaN, -0 not equal to 0).
fn assert_same(a: &Trial, b: &Trial) {
    assert_eq!(a.labels(), b.labels());
    assert_eq!(a.rate_hz().to_bits(), b.rate_hz().to_bits());
    assert_eq!(a.unit(), b.unit());
    assert_eq!(a.first_frame(), b.first_frame());
    assert_eq!(a.frames(), b.frames());
    for (k, (x, y)) in a.positions().iter().zip(b.positions()).enumerate() {
        assert!(
            x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
            "coordinate {k}: {x} vs {y}"
        );
    }
}

fn sample(unit: LengthUnit, first_frame: u32) -> Trial {
    let nan = f64::NAN;
    #[rustfmt::skip]
    let xyz = vec![
        0.1, -2.5e-7, 1.0 / 3.0,   1234.5678901234567, -0.0, 1e-300,
        nan, nan, nan,             std::f64::consts::PI, 2.0, -3.0,
        nan, nan, nan,             nan, nan, nan,
        5.0, 6.0, 7.0,             8.125, -9.0, f64::MAX,
    ];
    Trial::new(vec!["RASI".into(), "L.ASI_x".into()], 100.0, unit, xyz)
        .unwrap()
        .with_first_frame(first_frame)
}

fn trc_round_trip(t: &Trial) -> Trial {
    let mut out = Vec::new();
    trc::write(t, "sample.trc", &mut out).unwrap();
    let file = trc::read(&out[..]).unwrap();
    assert!(file.warnings.is_empty());
    assert_eq!(file.file_name, "sample.trc");
    file.trial
}

fn csv_round_trip(t: &Trial) -> Trial {
    let mut out = Vec::new();
    csv_markers::write(t, &mut out).unwrap();
    csv_markers::read(&out[..], &ReadOptions::default()).unwrap()
}

#[test]
fn trc_round_trips_to_the_last_bit_with_gaps_and_first_frames() {
    for unit in [LengthUnit::Millimetre, LengthUnit::Metre] {
        for first in [0, 1, 17, 4_000_000_000] {
            let t = sample(unit, first);
            assert_same(&trc_round_trip(&t), &t);
        }
    }
}

#[test]
fn csv_round_trips_to_the_last_bit_with_gaps_and_first_frames() {
    for unit in [LengthUnit::Millimetre, LengthUnit::Metre] {
        for first in [0, 1, 17, 4_000_000_000] {
            let t = sample(unit, first);
            assert_same(&csv_round_trip(&t), &t);
        }
    }
}

#[test]
fn trc_writes_the_documented_layout() {
    let t = Trial::new(
        vec!["A".into(), "B".into()],
        60.0,
        LengthUnit::Metre,
        vec![1.5, 2.0, 3.0, f64::NAN, f64::NAN, f64::NAN],
    )
    .unwrap()
    .with_first_frame(3);
    let mut out = Vec::new();
    trc::write(&t, "x.trc", &mut out).unwrap();
    let want = "PathFileType\t4\t(X/Y/Z)\tx.trc\n\
        DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
        60\t60\t1\t2\tm\t60\t3\t1\n\
        Frame#\tTime\tA\t\t\tB\t\t\n\
        \t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\
        \n\
        3\t0\t1.5\t2\t3\t\t\t\n";
    assert_eq!(String::from_utf8(out).unwrap(), want);
}

#[test]
fn csv_writes_the_documented_layout() {
    let t = Trial::new(
        vec!["A".into()],
        50.0,
        LengthUnit::Metre,
        vec![1.5, 2.0, 3.0, f64::NAN, f64::NAN, f64::NAN],
    )
    .unwrap()
    .with_first_frame(0);
    let mut out = Vec::new();
    csv_markers::write(&t, &mut out).unwrap();
    assert_eq!(
        String::from_utf8(out).unwrap(),
        "frame,time,A_x_m,A_y_m,A_z_m\n0,0,1.5,2,3\n1,0.02,,,\n"
    );
}

#[test]
fn the_same_trc_in_metres_and_millimetres_reads_equal_in_millimetres() {
    // Each millimetre text is the metre text with the decimal point moved three places, so the
    // two files hold the same lengths; 1e-9 mm is ~1e6 ulps of these values' conversion error
    // (1 ulp of 1000 mm is 1.1e-13 mm), far below any marker's precision.
    let m = trc_text(
        "m",
        &[
            ["0.1234567", "1.0405", "-0.00325", "", "", ""],
            ["0.25", "1.04051234", "-0.0035", "0.001", "2", "3.999999"],
        ],
    );
    let mm = trc_text(
        "millimeters",
        &[
            ["123.4567", "1040.5", "-3.25", "", "", ""],
            ["250", "1040.51234", "-3.5", "1", "2000", "3999.999"],
        ],
    );
    let m = trc::parse(m.as_bytes()).unwrap().trial;
    let mm = trc::parse(mm.as_bytes()).unwrap().trial;
    assert_eq!(
        (m.unit(), mm.unit()),
        (LengthUnit::Metre, LengthUnit::Millimetre)
    );
    let (a, b) = (
        m.converted_to(LengthUnit::Millimetre),
        mm.converted_to(LengthUnit::Millimetre),
    );
    assert_eq!(a.frames(), 2);
    for (x, y) in a.positions().iter().zip(b.positions()) {
        assert!(
            (x.is_nan() && y.is_nan()) || (x - y).abs() < 1e-9,
            "{x} vs {y}"
        );
    }
    assert_eq!(a.missing_frames(1), 1);
}

#[test]
fn the_same_trial_reads_equal_from_trc_csv_and_tdc() {
    let t = sample(LengthUnit::Millimetre, 5);
    let mut tdc_bytes = Vec::new();
    tdc::write(&t, &mut tdc_bytes).unwrap();
    let from_tdc = tdc::parse(&tdc_bytes).unwrap();
    let (from_trc, from_csv) = (trc_round_trip(&t), csv_round_trip(&t));
    assert_same(&from_trc, &from_csv);
    // TDC writes -0 as 0, so compare it by value.
    assert_eq!(from_tdc.labels(), from_trc.labels());
    for (x, y) in from_tdc.positions().iter().zip(from_trc.positions()) {
        assert!(x == y || (x.is_nan() && y.is_nan()));
    }
}

#[test]
fn a_marker_with_one_coordinate_missing_is_missing() {
    let text = trc_text("mm", &[["1", "", "3", "4", "5", "NaN"]]);
    let t = trc::parse(text.as_bytes()).unwrap().trial;
    assert!(t.position(0, 0).iter().all(|v| v.is_nan()));
    assert!(t.position(0, 1).iter().all(|v| v.is_nan()));
    let csv = "frame,time,a_x_mm,a_y_mm,a_z_mm\n1,0,1,,3\n2,0.5,1,2,3\n";
    let t = csv_markers::parse(csv.as_bytes(), &ReadOptions::default()).unwrap();
    assert!(t.position(0, 0).iter().all(|v| v.is_nan()));
    assert_eq!((t.position(1, 0), t.rate_hz()), ([1.0, 2.0, 3.0], 2.0));
}

/// A random trial: 1–5 markers, 0–12 frames, mm or m, any first frame, a sample rate among
/// those of real systems, coordinates over the whole `f64` range with whole markers missing.
fn trials(min_frames: usize) -> impl Strategy<Value = Trial> {
    let coordinate = prop_oneof![
        4 => -2000.0..2000.0f64,
        1 => any::<f64>().prop_filter("finite", |v| v.is_finite()),
        1 => Just(-0.0),
    ];
    let marker =
        prop_oneof![4 => prop::array::uniform3(coordinate).prop_map(Some), 1 => Just(None)];
    let rate = prop::sample::select(vec![
        1.0, 24.0, 50.0, 59.94, 60.0, 100.0, 120.0, 148.0, 200.0, 250.0, 500.0, 1000.0, 2000.0,
    ]);
    let unit = prop::sample::select(vec![LengthUnit::Millimetre, LengthUnit::Metre]);
    (1usize..=5, min_frames..=12, rate, unit, 0u32..3_000_000)
        .prop_flat_map(move |(markers, frames, rate, unit, first)| {
            let labels = prop::collection::btree_set("[A-Za-z][A-Za-z0-9_.]{0,7}", markers);
            (
                labels,
                prop::collection::vec(marker.clone(), markers * frames),
                Just((rate, unit, first)),
            )
        })
        .prop_map(|(labels, markers, (rate, unit, first))| {
            let xyz = markers
                .into_iter()
                .flat_map(|m| m.unwrap_or([f64::NAN; 3]))
                .collect();
            Trial::new(labels.into_iter().collect(), rate, unit, xyz)
                .unwrap()
                .with_first_frame(first)
        })
}

proptest! {
    #[test]
    fn trc_round_trips_any_trial(t in trials(0)) {
        assert_same(&trc_round_trip(&t), &t);
    }

    #[test]
    fn csv_round_trips_any_trial(t in trials(2)) {
        assert_same(&csv_round_trip(&t), &t);
    }

    #[test]
    fn csv_round_trips_short_trials_with_the_rate_given(t in trials(0)) {
        let mut out = Vec::new();
        csv_markers::write(&t, &mut out).unwrap();
        let options = ReadOptions { rate_hz: Some(t.rate_hz()), unit: None };
        // Without rows, nothing in the file gives the first frame: it reads as 1.
        let want = if t.frames() == 0 { t.clone().with_first_frame(1) } else { t };
        assert_same(&csv_markers::parse(&out, &options).unwrap(), &want);
    }
}
