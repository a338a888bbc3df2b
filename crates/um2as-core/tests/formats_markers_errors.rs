//! Marker formats, malformed input: one test per kind of malformed TRC or marker CSV, each
//! asserting its specific error and position (lines and fields from 1). The round trips are in
//! `formats_markers.rs`.

use um2as_core::io::csv_markers::{self, CsvMarkersError, ReadOptions};
use um2as_core::io::tdc;
use um2as_core::io::trc::{self, TrcError, TrcWarning};
use um2as_core::io::{TextError, TextErrorKind};
use um2as_core::trial::{Trial, TrialError};
use um2as_core::units::LengthUnit;

mod formats_common;
use formats_common::trc_text;

fn trc_err(text: &str) -> TrcError {
    trc::parse(text.as_bytes()).unwrap_err()
}

fn trc_text_err(text: &str) -> TextError {
    match trc_err(text) {
        TrcError::Text(e) => e,
        e => panic!("expected a text error, got {e}"),
    }
}

#[test]
fn trc_non_number_gives_its_line_and_field() {
    // Line 7 is the first data row (line 6 is blank); field 5 is C7's z.
    let e = trc_text_err(&trc_text("mm", &[["1", "2", "x3", "4", "5", "6"]]));
    assert_eq!((e.line, e.field), (7, Some(5)));
    assert_eq!(e.kind, TextErrorKind::NotANumber { found: "x3".into() });
    let e = trc_text_err(&trc_text(
        "mm",
        &[
            ["1", "2", "3", "4", "5", "6"],
            ["1", "2", "3", "4", "inf", "6"],
        ],
    ));
    assert_eq!((e.line, e.field), (8, Some(7)));
    assert!(matches!(e.kind, TextErrorKind::NotANumber { .. }));
}

#[test]
fn trc_num_markers_must_match_the_labels() {
    let text = trc_text("mm", &[["1", "2", "3", "4", "5", "6"]]).replace("\t2\tmm\t", "\t3\tmm\t");
    assert!(matches!(
        trc_err(&text),
        TrcError::MarkerCount {
            num_markers: 3,
            labels: 2
        }
    ));
}

#[test]
fn trc_num_frames_mismatch_is_a_warning() {
    let text =
        trc_text("mm", &[["1", "2", "3", "4", "5", "6"]]).replacen("\t1\t2\tmm", "\t9\t2\tmm", 1);
    let file = trc::parse(text.as_bytes()).unwrap();
    assert_eq!(
        file.warnings,
        [TrcWarning::NumFrames { header: 9, rows: 1 }]
    );
    assert_eq!(file.trial.frames(), 1);
    assert_eq!(file.header[2], ("NumFrames".to_owned(), "9".to_owned()));
}

#[test]
fn trc_rows_with_missing_or_extra_fields_are_refused() {
    let base = trc_text("mm", &[["1", "2", "3", "4", "5", "6"]]);
    let short = base.replace("4\t5\t6\t\r\n", "4\t5\r\n");
    let e = trc_text_err(&short);
    assert_eq!(
        (e.line, e.kind),
        (
            7,
            TextErrorKind::FieldCount {
                expected: 8,
                found: 7
            }
        )
    );
    let long = base.replace("4\t5\t6\t\r\n", "4\t5\t6\t\t7\r\n");
    let e = trc_text_err(&long);
    assert_eq!(
        (e.line, e.kind),
        (
            7,
            TextErrorKind::FieldCount {
                expected: 8,
                found: 10
            }
        )
    );
}

#[test]
fn trc_header_errors_name_their_line_and_field() {
    let good = trc_text("mm", &[["1", "2", "3", "4", "5", "6"]]);
    let e = trc_text_err(&good.replace("PathFileType", "PathFile"));
    assert!(e.line == 1 && matches!(e.kind, TextErrorKind::Header { .. }));
    let e = trc_text_err(&good.replace("\tmm\t", "\tinches\t"));
    assert!(
        (e.line, e.field) == (3, Some(5)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "{e}"
    );
    let e = trc_text_err(&good.replacen("200\t200", "-5\t200", 1));
    assert!(
        (e.line, e.field) == (3, Some(1)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "{e}"
    );
    let e = trc_text_err(&good.replace("\tUnits", "\tUnitz"));
    assert!(
        e.line == 2 && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = trc_text_err(&good.replace("Frame#", "Frame"));
    assert!(
        (e.line, e.field) == (4, Some(1)) && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = trc_text_err(&good.replace("\tY2", "\tQ2"));
    assert!(
        (e.line, e.field) == (5, Some(7)) && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = trc_text_err(&good.replace("\t200\t1\t1\r", "\t200\r"));
    assert!(
        e.line == 3
            && matches!(
                e.kind,
                TextErrorKind::FieldCount {
                    expected: 8,
                    found: 6
                }
            ),
        "{e}"
    );
    let e = trc_text_err("");
    assert!(e.line == 1 && matches!(e.kind, TextErrorKind::UnexpectedEnd { .. }));
    let cut = good.split("\r\n").take(3).collect::<Vec<_>>().join("\r\n");
    let e = trc_text_err(&cut);
    assert!(
        e.line == 4 && matches!(e.kind, TextErrorKind::UnexpectedEnd { .. }),
        "{e}"
    );
    let mut bytes = good.clone().into_bytes();
    let at = good.find("C7").unwrap();
    bytes[at] = 0xFF;
    let TrcError::Text(e) = trc::parse(&bytes).unwrap_err() else {
        panic!()
    };
    assert_eq!((e.line, e.kind), (4, TextErrorKind::NotUtf8));
}

#[test]
fn trc_frames_must_be_consecutive_whole_numbers() {
    let good = trc_text(
        "mm",
        &[
            ["1", "2", "3", "4", "5", "6"],
            ["1", "2", "3", "4", "5", "6"],
        ],
    );
    let e = trc_text_err(&good.replace("\r\n2\t", "\r\n3\t"));
    assert!(
        (e.line, e.field) == (8, Some(1)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "{e}"
    );
    let e = trc_text_err(&good.replace("\r\n1\t0\t", "\r\n1.5\t0\t"));
    assert!(
        (e.line, e.field) == (7, Some(1)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "{e}"
    );
    let first = trc::parse(
        good.replace("\r\n1\t0\t", "\r\n41\t0\t")
            .replace("\r\n2\t", "\r\n42\t")
            .as_bytes(),
    )
    .unwrap();
    assert_eq!(first.trial.first_frame(), 41);
}

#[test]
fn trc_duplicate_labels_are_a_trial_error() {
    let text = trc_text("mm", &[["1", "2", "3", "4", "5", "6"]]).replace("T10", "C7");
    assert!(matches!(trc_err(&text), TrcError::Trial(TrialError::DuplicateLabel(l)) if l == "C7"));
}

#[test]
fn trc_without_blank_line_or_rows_and_with_a_bom_reads() {
    let text = format!(
        "\u{FEFF}{}",
        trc_text("meters", &[]).replace("\t\r\n\r\n", "\t\r\n")
    );
    let file = trc::parse(text.as_bytes()).unwrap();
    assert_eq!(
        (
            file.trial.frames(),
            file.trial.unit(),
            file.trial.first_frame()
        ),
        (0, LengthUnit::Metre, 1)
    );
}

/// Issue 7: a rate so small that frame times would be infinite (subnormal) makes no trial, so
/// no writer can be handed a trial whose file would not read back.
#[test]
fn a_rate_too_small_for_finite_times_is_refused() {
    let t = Trial::new(
        vec!["a".into()],
        1e-320,
        LengthUnit::Metre,
        vec![1.0, 2.0, 3.0],
    );
    assert_eq!(t, Err(TrialError::BadRate(1e-320)));
}

#[test]
fn writers_refuse_labels_that_would_not_read_back() {
    for bad in ["", " a", "a\tb", "a\nb", "a,b", "a\"b"] {
        let t = Trial::new(
            vec![bad.into()],
            100.0,
            LengthUnit::Millimetre,
            vec![1.0, 2.0, 3.0],
        )
        .unwrap();
        let mut out = Vec::new();
        let csv = csv_markers::write(&t, &mut out);
        let trc = trc::write(&t, "", &mut out);
        let mut tdc_text = Vec::new();
        let tdc = tdc::write(&t, &mut tdc_text);
        let ok =
            |sep: char| !bad.is_empty() && !bad.contains([sep, '\n', '"']) && bad.trim() == bad;
        assert_eq!(trc.is_ok(), ok('\t'), "{bad:?}");
        // TDC reads quotes as they are.
        let tdc_ok = !bad.is_empty() && !bad.contains(['\t', '\n']) && bad.trim() == bad;
        assert_eq!(tdc.is_ok(), tdc_ok, "{bad:?}");
        if tdc_ok {
            let back = tdc::parse(&tdc_text).unwrap();
            assert_eq!(back.labels(), t.labels());
        }
        assert_eq!(csv.is_ok(), ok(','), "{bad:?}");
        if let Err(e) = csv {
            assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        }
    }
    let t = Trial::new(
        vec!["a".into()],
        100.0,
        LengthUnit::Millimetre,
        vec![1.0, f64::INFINITY, 3.0],
    )
    .unwrap();
    assert!(trc::write(&t, "", Vec::new()).is_err());
    // TDC wrote `inf`, which no reader takes as a number (found in the review of issue 6's
    // writers).
    let e = tdc::write(&t, Vec::new()).unwrap_err();
    assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
    assert!(csv_markers::write(&t, Vec::new()).is_err());
}

fn csv_err(text: &str, options: &ReadOptions) -> TextError {
    match csv_markers::parse(text.as_bytes(), options).unwrap_err() {
        CsvMarkersError::Text(e) => e,
        e => panic!("expected a text error, got {e}"),
    }
}

#[test]
fn csv_accepts_dotted_names_quotes_case_and_a_given_unit() {
    let text = "\u{FEFF}\"Frame\",\"Time\",\"C7.X\",\"C7.Y\",\"C7.Z\"\r\n10,0.5,1,2,3\r\n11,0.51,4,5,6\r\n";
    let options = ReadOptions {
        unit: Some(LengthUnit::Millimetre),
        ..Default::default()
    };
    let t = csv_markers::parse(text.as_bytes(), &options).unwrap();
    assert_eq!(
        (t.labels(), t.first_frame(), t.rate_hz()),
        (&["C7".to_owned()][..], 10, 100.0)
    );
    let t = csv_markers::parse(
        b"frame,time,a_b_x_m,a_b_y_m,a_b_z_m\n1,0,1,2,3\n",
        &ReadOptions {
            rate_hz: Some(30.0),
            unit: None,
        },
    )
    .unwrap();
    assert_eq!(
        (t.labels()[0].as_str(), t.unit(), t.rate_hz()),
        ("a_b", LengthUnit::Metre, 30.0)
    );
}

#[test]
fn csv_header_errors_name_their_field() {
    let d = ReadOptions::default();
    let e = csv_err("frame,tim,a_x_mm,a_y_mm,a_z_mm\n", &d);
    assert!(
        (e.line, e.field) == (1, Some(2)) && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = csv_err("frame,time,a_x_mm,b_y_mm,a_z_mm\n", &d);
    assert!(
        (e.line, e.field) == (1, Some(4)) && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = csv_err("frame,time,a_x_mm,a_y_mm,a_z_mm,b_x_m,b_y_m,b_z_m\n", &d);
    assert!(
        (e.line, e.field) == (1, Some(6)) && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = csv_err("frame,time,a_x_mm,a_y_mm\n", &d);
    assert!(
        e.line == 1 && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let e = csv_err("frame,time,a_x,a_y,a_z\n", &d);
    assert!(
        (e.line, e.field) == (1, Some(3)) && matches!(e.kind, TextErrorKind::Header { .. }),
        "{e}"
    );
    let metres = ReadOptions {
        unit: Some(LengthUnit::Metre),
        ..d
    };
    let e = csv_err("frame,time,a_x_mm,a_y_mm,a_z_mm\n", &metres);
    assert!(
        e.line == 1 && matches!(e.kind, TextErrorKind::Invalid(_)),
        "{e}"
    );
    let e = csv_err("", &d);
    assert!(e.line == 1 && matches!(e.kind, TextErrorKind::UnexpectedEnd { .. }));
}

#[test]
fn csv_row_errors_name_their_line_and_field() {
    let d = ReadOptions::default();
    let head = "frame,time,a_x_mm,a_y_mm,a_z_mm\n";
    let e = csv_err(&format!("{head}1,0,1,2,3\n2,0.01,1,2,three\n"), &d);
    assert_eq!(
        (e.line, e.field, e.kind),
        (
            3,
            Some(5),
            TextErrorKind::NotANumber {
                found: "three".into()
            }
        )
    );
    let e = csv_err(&format!("{head}1,0,1,2\n"), &d);
    assert_eq!(
        (e.line, e.kind),
        (
            2,
            TextErrorKind::FieldCount {
                expected: 5,
                found: 4
            }
        )
    );
    let e = csv_err(&format!("{head}1,0,1,2,3,,\n"), &d);
    assert_eq!(
        (e.line, e.kind),
        (
            2,
            TextErrorKind::FieldCount {
                expected: 5,
                found: 7
            }
        )
    );
    let e = csv_err(&format!("{head}1,0,1,2,3\n"), &d);
    assert!(
        e.line == 2 && matches!(e.kind, TextErrorKind::Invalid(_)),
        "one row gives no rate: {e}"
    );
    let e = csv_err(
        &format!("{head}1,0,1,2,3\n2,0.01,1,2,3\n3,0.025,1,2,3\n4,0.03,1,2,3\n"),
        &d,
    );
    assert!(
        (e.line, e.field) == (4, Some(2)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "irregular: {e}"
    );
    let e = csv_err(&format!("{head}1,0,1,2,3\n2,,1,2,3\n"), &d);
    assert!(
        (e.line, e.field) == (3, Some(2)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "no time: {e}"
    );
    let e = csv_err(&format!("{head}1,0,1,2,3\n1,0.01,1,2,3\n"), &d);
    assert!(
        (e.line, e.field) == (3, Some(1)) && matches!(e.kind, TextErrorKind::Invalid(_)),
        "frame: {e}"
    );
    let r = csv_markers::parse(
        format!("{head}1,0,1,2,3\n").as_bytes(),
        &ReadOptions {
            rate_hz: Some(-1.0),
            unit: None,
        },
    );
    assert!(matches!(
        r,
        Err(CsvMarkersError::Trial(TrialError::BadRate(_)))
    ));
}

#[test]
fn csv_times_rounded_by_another_tool_still_give_the_rate() {
    let mut text = String::from("frame,time,a_x_mm,a_y_mm,a_z_mm\n");
    for k in 0..1000 {
        text += &format!("{},{:.4},1,2,3\n", k + 1, k as f64 / 120.0);
    }
    let t = csv_markers::parse(text.as_bytes(), &ReadOptions::default()).unwrap();
    assert_eq!(t.rate_hz(), 120.0);
}
