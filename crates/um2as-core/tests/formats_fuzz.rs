//! No reader panics: arbitrary bytes, and random mutations of valid files (bytes replaced,
//! inserted, deleted, the file cut short), for every text format of this crate's `io::trc`,
//! `io::csv_markers`, `io::angles_csv` and `io::mot`. Readers return errors; the test only
//! requires that they return.

use proptest::prelude::*;
use um2as_core::angle_table::{AngleColumn, AngleTable, Flags};
use um2as_core::io::text::{Fields, rate_from_times};
use um2as_core::io::{angles_csv, csv_markers, mot, trc};
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;

fn trial() -> Trial {
    let xyz = vec![
        1.5,
        -2.0,
        3.25,
        f64::NAN,
        f64::NAN,
        f64::NAN,
        0.125,
        1e-9,
        -7e12,
        4.0,
        5.0,
        6.0,
    ];
    Trial::new(
        vec!["C7".into(), "T10".into()],
        100.0,
        LengthUnit::Millimetre,
        xyz,
    )
    .unwrap()
    .with_first_frame(3)
}

fn table() -> AngleTable {
    let column = |id: &str| AngleColumn {
        id: id.into(),
        name: id.into(),
        short: id.into(),
        sequence: Default::default(),
        dofs: Default::default(),
        motions: Default::default(),
    };
    let angles = vec![
        0.1,
        -0.2,
        0.3,
        f64::NAN,
        f64::NAN,
        f64::NAN,
        1.0,
        2.0,
        3.0,
        -1.0,
        -2.0,
        -3.0,
    ];
    let flags = vec![
        Flags::NONE,
        Flags::MISSING_MARKER,
        Flags::NEAR_GIMBAL_LOCK,
        Flags::NONE,
    ];
    AngleTable::from_parts(
        vec![column("hip"), column("left_knee")],
        2,
        50.0,
        angles,
        flags,
    )
}

/// The valid files that the mutations start from.
fn valid_files() -> Vec<Vec<u8>> {
    let (t, a) = (trial(), table());
    let mut files = vec![Vec::new(); 4];
    trc::write(&t, "f.trc", &mut files[0]).unwrap();
    csv_markers::write(&t, &mut files[1]).unwrap();
    angles_csv::write(&a, 1, &mut files[2]).unwrap();
    mot::write(&a, "f", &mut files[3]).unwrap();
    files
}

/// Runs every reader (with and without options) on the bytes; returns how many accepted them.
fn read_all(bytes: &[u8]) -> usize {
    let mut ok = 0;
    ok += usize::from(trc::parse(bytes).is_ok());
    for unit in [None, Some(LengthUnit::Metre)] {
        for rate_hz in [None, Some(100.0)] {
            ok += usize::from(
                csv_markers::parse(bytes, &csv_markers::ReadOptions { rate_hz, unit }).is_ok(),
            );
        }
    }
    for rate_hz in [None, Some(50.0)] {
        ok += usize::from(angles_csv::parse(bytes, &angles_csv::ReadOptions { rate_hz }).is_ok());
    }
    if let Ok(s) = mot::parse(bytes) {
        ok += 1;
        for rate in [None, Some(50.0), Some(f64::NAN)] {
            ok += usize::from(s.to_angle_table(rate).is_ok());
        }
    }
    for sep in [b'\t', b','] {
        for line in bytes.split(|b| *b == b'\n') {
            let mut f = Fields::new(line, sep, 1);
            while let Some(v) = f.next_number() {
                if v.is_err() {
                    break;
                }
            }
        }
    }
    ok
}

#[derive(Clone, Debug)]
enum Edit {
    Replace(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    Truncate(usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let byte = prop_oneof![
        3 => prop::sample::select(b"\t,\n\r 0123456789.-+eEnaNif|_xyzXYZ=#".to_vec()),
        1 => any::<u8>(),
    ];
    let edit = prop_oneof![
        4 => (any::<usize>(), byte.clone()).prop_map(|(p, b)| Edit::Replace(p, b)),
        2 => (any::<usize>(), byte).prop_map(|(p, b)| Edit::Insert(p, b)),
        2 => any::<usize>().prop_map(Edit::Delete),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ];
    prop::collection::vec(edit, 1..8)
}

fn mutate(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = bytes.len().max(1);
        match *e {
            Edit::Replace(p, b) if !bytes.is_empty() => bytes[p % n] = b,
            Edit::Insert(p, b) => bytes.insert(p % (bytes.len() + 1), b),
            Edit::Delete(p) if !bytes.is_empty() => {
                bytes.remove(p % n);
            }
            Edit::Truncate(p) => bytes.truncate(p % (bytes.len() + 1)),
            _ => {}
        }
    }
    bytes
}

#[test]
fn the_valid_files_are_valid() {
    for (k, f) in valid_files().iter().enumerate() {
        assert!(read_all(f) >= 1, "file {k}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn no_reader_panics_on_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        read_all(&bytes);
    }

    #[test]
    fn no_reader_panics_on_mutated_valid_files(which in 0usize..4, edits in edits()) {
        let file = valid_files().swap_remove(which);
        read_all(&mutate(file, &edits));
    }

    #[test]
    fn no_reader_panics_on_valid_headers_with_junk_rows(which in 0usize..4, junk in "[\t,\n0-9.eE+-]{0,80}") {
        let mut file = valid_files().swap_remove(which);
        file.extend_from_slice(junk.as_bytes());
        read_all(&file);
    }

    #[test]
    fn rate_from_times_never_panics(times in prop::collection::vec(any::<f64>(), 0..20)) {
        let _ = rate_from_times(&times);
    }
}
