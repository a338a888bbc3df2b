//! Issue 7: a bounded, structured-mutation fuzz of the readers that `formats_fuzz.rs` (TRC,
//! marker CSV, angles CSV, storage) and `c3d_hostile.rs` (C3D) do not cover: TDC, the
//! thesis's angle file, the four calibration files and the body-model TOML. It runs with the
//! normal tests, so CI fuzzes these readers without installing cargo-fuzz; the coverage-guided
//! targets in `fuzz/` go much further (`scripts/fuzz.sh`).
//!
//! Each case mutates a valid file (bytes replaced, inserted, deleted, the file cut short) or
//! is arbitrary bytes. A reader may refuse it; it must not panic, and what it accepts must obey
//! the format's invariants (lengths agree with counts, no infinity; the lossless calibration
//! formats read back what they wrote, to the bit).

use proptest::prelude::*;
use um2as_core::dlt::Camera;
use um2as_core::io::{angle_file, calibration_files as calib, tdc};
use um2as_core::model::BodyModel;
use um2as_core::reconstruct::Views;
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;

fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
}

fn valid_files() -> Vec<Vec<u8>> {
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
    let trial = Trial::new(
        vec!["C7".into(), "T10".into()],
        100.0,
        LengthUnit::Millimetre,
        xyz,
    )
    .unwrap()
    .with_first_frame(3);
    let mut files = vec![Vec::new(); 7];
    tdc::write(&trial, &mut files[0]).unwrap();
    files[1] = b"Knee Angles\t\t\tHip Angles\t\t\nPhi\tTheta\tPsi\tPhi\tTheta\tPsi\n\
        1.5\t-2\tNaN\t0.125\t3\t4\n-1\t-2\t-3\t1e-3\t5\t6\n"
        .to_vec();
    let camera = Camera {
        l: [
            1.25, -0.5, 3e-3, 512.0, 0.0, 1.5, -2.25, 384.0, 1e-4, -2e-4, 3e-4,
        ],
    };
    calib::write_camera(&camera, &mut files[2]).unwrap();
    let p3 = vec![
        ("a".to_owned(), [0.0, 1.5, -2.0]),
        ("b".into(), [1e3, 2e-3, 7.0]),
    ];
    calib::write_points3d(&p3, &mut files[3]).unwrap();
    let p2 = vec![
        ("a".to_owned(), [10.5, 20.0]),
        ("b".into(), [f64::NAN, f64::NAN]),
    ];
    calib::write_points2d(&p2, &mut files[4]).unwrap();
    let views = Views {
        labels: vec!["C7".into(), "T10".into()],
        rate_hz: 50.0,
        uv: vec![1.0, 2.0, f64::NAN, f64::NAN, 3.5, -4.25, 5.0, 6.0],
    };
    calib::write_views(&views, &mut files[5]).unwrap();
    files[6] = um2as_core::model::builtin::thesis().to_toml().into_bytes();
    files
}

/// Feeds `bytes` to reader `which` (the index in [`valid_files`]) and checks what it accepts.
fn check(which: usize, bytes: &[u8]) {
    match which {
        0 => {
            if let Ok(t) = tdc::parse(bytes) {
                assert_eq!(t.positions().len(), t.frames() * t.markers() * 3);
                assert!(t.positions().iter().all(|v| !v.is_infinite()));
            }
        }
        1 => {
            if let Ok(f) = angle_file::parse(bytes) {
                assert!(!f.joints.is_empty());
                assert_eq!(f.degrees.len(), f.frames() * f.joints.len() * 3);
            }
        }
        2 => {
            if let Ok(c) = calib::parse_camera(bytes) {
                assert!(c.l.iter().all(|v| v.is_finite()));
                let mut out = Vec::new();
                calib::write_camera(&c, &mut out).unwrap();
                assert!(same(&calib::parse_camera(&out).unwrap().l, &c.l));
            }
        }
        3 => {
            if let Ok(p) = calib::parse_points3d(bytes) {
                let mut out = Vec::new();
                calib::write_points3d(&p, &mut out).unwrap();
                let back = calib::parse_points3d(&out).unwrap();
                assert_eq!(p.len(), back.len());
                for ((l, x), (m, y)) in p.iter().zip(&back) {
                    assert!(l == m && same(x, y), "{l:?} {x:?} / {m:?} {y:?}");
                }
            }
        }
        4 => {
            if let Ok(p) = calib::parse_points2d(bytes) {
                let mut out = Vec::new();
                calib::write_points2d(&p, &mut out).unwrap();
                let back = calib::parse_points2d(&out).unwrap();
                assert_eq!(p.len(), back.len());
                for ((l, x), (m, y)) in p.iter().zip(&back) {
                    assert!(l == m && same(x, y), "{l:?} {x:?} / {m:?} {y:?}");
                }
            }
        }
        5 => {
            if let Ok(v) = calib::parse_views(bytes) {
                assert!(!v.labels.is_empty());
                assert_eq!(v.uv.len(), v.frames() * v.labels.len() * 2);
                assert!(v.rate_hz.is_finite() && v.rate_hz > 0.0);
            }
        }
        _ => {
            if let Ok(m) = std::str::from_utf8(bytes).map(BodyModel::from_toml)
                && let Ok(m) = m
            {
                assert_eq!(BodyModel::from_toml(&m.to_toml()).unwrap(), m);
            }
        }
    }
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
        3 => prop::sample::select(b"\t,\n\r 0123456789.-+eEnaNifLuvxyz_=[]\"#".to_vec()),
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
fn the_valid_files_are_accepted() {
    let files = valid_files();
    assert!(tdc::parse(&files[0]).is_ok());
    assert!(angle_file::parse(&files[1]).is_ok());
    assert!(calib::parse_camera(&files[2]).is_ok());
    assert!(calib::parse_points3d(&files[3]).is_ok());
    assert!(calib::parse_points2d(&files[4]).is_ok());
    assert!(calib::parse_views(&files[5]).is_ok());
    assert!(BodyModel::from_toml(std::str::from_utf8(&files[6]).unwrap()).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1500))]

    #[test]
    fn no_reader_panics_on_arbitrary_bytes(
        which in 0usize..7,
        bytes in prop::collection::vec(any::<u8>(), 0..400),
    ) {
        check(which, &bytes);
    }

    #[test]
    fn no_reader_panics_on_mutated_valid_files(which in 0usize..7, edits in edits()) {
        let files = valid_files();
        check(which, &mutate(files[which].clone(), &edits));
    }
}
