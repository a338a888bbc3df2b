//! Issue 6 (peak memory): the marker readers `tdc::read`, `trc::read` and `csv_markers::read`
//! stream their input in blocks instead of holding it whole. Read from a stream that arrives a
//! few bytes at a time, every file — valid, cut short anywhere, mutated, or large enough to
//! span many blocks — gives exactly what `parse` gives for the same bytes in memory: the same
//! trial to the last bit, or the same error at the same line and field.

use proptest::prelude::*;
use std::io::Read;
use um2as_core::io::csv_markers::{self, ReadOptions};
use um2as_core::io::{TextError, TextErrorKind, tdc, trc};
use um2as_core::trial::Trial;
use um2as_core::units::LengthUnit;

/// A reader that gives at most `step` bytes per call, as a pipe or a slow disk may.
struct Trickle<'a> {
    bytes: &'a [u8],
    step: usize,
}

impl Read for Trickle<'_> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let n = self.step.min(out.len()).min(self.bytes.len());
        out[..n].copy_from_slice(&self.bytes[..n]);
        self.bytes = &self.bytes[n..];
        Ok(n)
    }
}

/// A reader's outcome as text: the trial's every bit, or the error's position and message.
fn outcome(r: Result<Trial, impl std::fmt::Debug>) -> String {
    match r {
        Ok(t) => {
            let bits: Vec<u64> = t.positions().iter().map(|v| v.to_bits()).collect();
            format!(
                "{:?} {} {:?} {} {bits:?}",
                t.labels(),
                t.rate_hz().to_bits(),
                t.unit(),
                t.first_frame()
            )
        }
        Err(e) => format!("{e:?}"),
    }
}

/// The three readers, streaming (`step` bytes per read) and in memory, on the same bytes.
fn both(bytes: &[u8], step: usize) -> [(String, String); 3] {
    let r = || Trickle { bytes, step };
    let options = ReadOptions::default();
    let trc_outcome = |f: Result<trc::TrcFile, trc::TrcError>| match f {
        Ok(f) => format!(
            "{} {:?} {:?} {:?}",
            outcome(Ok::<_, ()>(f.trial)),
            f.file_name,
            f.header,
            f.warnings
        ),
        Err(e) => format!("{e:?}"),
    };
    [
        (outcome(tdc::read(r())), outcome(tdc::parse(bytes))),
        (
            outcome(csv_markers::read(r(), &options)),
            outcome(csv_markers::parse(bytes, &options)),
        ),
        (trc_outcome(trc::read(r())), trc_outcome(trc::parse(bytes))),
    ]
}

fn assert_both_agree(bytes: &[u8], step: usize) {
    for (k, (streamed, in_memory)) in both(bytes, step).into_iter().enumerate() {
        assert_eq!(streamed, in_memory, "reader {k}, step {step}, {bytes:?}");
    }
}

fn sample(frames: usize) -> Trial {
    let xyz: Vec<f64> = (0..frames * 2 * 3)
        .map(|k| match k % 11 {
            3 => f64::NAN,
            7 => -0.0,
            _ => k as f64 / 7.0 - 1e3,
        })
        .collect();
    Trial::new(
        vec!["C7".into(), "T10".into()],
        120.0,
        LengthUnit::Millimetre,
        xyz,
    )
    .unwrap()
    .with_first_frame(3)
}

/// One small file of each format, as the writers make them.
fn files(t: &Trial) -> [Vec<u8>; 3] {
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    tdc::write(t, &mut out[0]).unwrap();
    csv_markers::write(t, &mut out[1]).unwrap();
    trc::write(t, "s.trc", &mut out[2]).unwrap();
    out
}

#[test]
fn every_prefix_of_a_written_file_streams_as_it_parses() {
    for file in files(&sample(4)) {
        for len in 0..=file.len() {
            for step in [1, 3, 64] {
                assert_both_agree(&file[..len], step);
            }
        }
    }
}

#[test]
fn byte_order_marks_and_crlf_stream_as_they_parse() {
    for file in files(&sample(3)) {
        let crlf: Vec<u8> = file
            .iter()
            .flat_map(|&b| {
                if b == b'\n' {
                    vec![b'\r', b'\n']
                } else {
                    vec![b]
                }
            })
            .collect();
        for bytes in [
            [&b"\xEF\xBB\xBF"[..], &file].concat(),
            [&b"\xEF\xBB\xBF"[..], &crlf].concat(),
            b"\xEF\xBB\xBF".to_vec(),
            b"\xEF\xBB".to_vec(),
        ] {
            for step in [1, 2, 5, 4096] {
                assert_both_agree(&bytes, step);
            }
        }
    }
}

/// An error far into a file that spans many read blocks keeps its line and field.
#[test]
fn errors_past_many_blocks_keep_their_line_and_field() {
    let frames = 120_000; // about 6 to 9 MB of text per format: more than one 4 MiB block
    for (k, mut file) in files(&sample(frames)).into_iter().enumerate() {
        let sep = if k == 1 { b',' } else { b'\t' };
        // Break the fourth field of the last row: its line is the file's last.
        let lines = file.iter().filter(|&&b| b == b'\n').count();
        let row_start = file[..file.len() - 1]
            .iter()
            .rposition(|&b| b == b'\n')
            .unwrap()
            + 1;
        let mut seps = file[row_start..]
            .iter()
            .enumerate()
            .filter(|(_, b)| **b == sep);
        let at = row_start + seps.nth(2).unwrap().0 + 1;
        file.insert(at, b'x');
        for step in [4099, usize::MAX] {
            let r = Trickle { bytes: &file, step };
            let e: TextError = match k {
                0 => match tdc::read(r) {
                    Err(tdc::TdcError::Text(e)) => e,
                    other => panic!("{other:?}"),
                },
                1 => match csv_markers::read(r, &ReadOptions::default()) {
                    Err(csv_markers::CsvMarkersError::Text(e)) => e,
                    other => panic!("{other:?}"),
                },
                _ => match trc::read(r) {
                    Err(trc::TrcError::Text(e)) => e,
                    other => panic!("{other:?}"),
                },
            };
            assert_eq!((e.line, e.field), (lines, Some(4)), "format {k}");
            assert!(matches!(e.kind, TextErrorKind::NotANumber { .. }), "{e:?}");
        }
        file.remove(at);
        assert_both_agree(&file, 65_537);
    }
}

/// Issue 6 (pipelined writing): the marker writers format blocks of 1024 frames on the rayon
/// pool while the previous blocks are written; a trial of many blocks, written on a 4-thread
/// pool, reads back to the last bit from each format.
#[test]
fn issue_6_trials_of_many_blocks_write_their_frames_in_order() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .expect("a pool");
    // The sample with each marker that misses a coordinate missing in all three, as the
    // readers give it back.
    let s = sample(20_000);
    let mut xyz = s.positions().to_vec();
    for p in xyz.chunks_mut(3) {
        if p.iter().any(|v| v.is_nan()) {
            p.fill(f64::NAN);
        }
    }
    let t = Trial::new(s.labels().to_vec(), s.rate_hz(), s.unit(), xyz)
        .unwrap()
        .with_first_frame(s.first_frame());
    let [tdc_file, csv_file, trc_file] = pool.install(|| files(&t));
    let want = outcome(Ok::<_, ()>(t));
    assert_eq!(outcome(tdc::parse(&tdc_file)), want);
    let options = ReadOptions::default();
    assert_eq!(outcome(csv_markers::parse(&csv_file, &options)), want);
    assert_eq!(outcome(trc::parse(&trc_file).map(|f| f.trial)), want);
}

/// Issue 6 (parallel reading): the rows of a stream are parsed in blocks on the rayon pool;
/// with two errors far apart in a file of many blocks, the first is the one reported, at its
/// line, as `parse` reports it — a frame number off by one, or a field that is not a number.
#[test]
fn issue_6_parallel_reading_reports_the_first_error_in_the_file() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .expect("a pool");
    let [_, csv, trc] = files(&sample(150_000));
    for (k, file) in [(1, csv), (2, trc)] {
        let sep = if k == 1 { "," } else { "\t" };
        let text = String::from_utf8(file).unwrap();
        let header = if k == 1 { 1 } else { 6 }; // TRC: five header lines and a blank one
        // Row r (from 0) is on line header + 1 + r and has frame number 3 + r.
        let frame_at = |text: &str, r: usize, to: usize| {
            text.replacen(&format!("\n{}{sep}", 3 + r), &format!("\n{to}{sep}"), 1)
        };
        let number_at = |text: &str, r: usize| {
            text.replacen(
                &format!("\n{}{sep}", 3 + r),
                &format!("\n{}{sep}x", 3 + r),
                1,
            )
        };
        let both_errors = number_at(&frame_at(&text, 70_000, 70_010), 110_000);
        let only_number = number_at(&text, 110_000);
        for (bytes, line, what) in [
            (both_errors, header + 1 + 70_000, "frame number 70003"),
            (only_number, header + 1 + 110_000, "expected a number"),
        ] {
            for step in [65_537, usize::MAX] {
                let r = Trickle {
                    bytes: bytes.as_bytes(),
                    step,
                };
                let streamed = pool.install(|| match k {
                    1 => csv_markers::read(r, &ReadOptions::default())
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    _ => trc::read(r).map(|_| ()).map_err(|e| e.to_string()),
                });
                let in_memory = match k {
                    1 => csv_markers::parse(bytes.as_bytes(), &ReadOptions::default())
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                    _ => trc::parse(bytes.as_bytes())
                        .map(|_| ())
                        .map_err(|e| e.to_string()),
                };
                let e = in_memory.clone().unwrap_err();
                assert!(e.starts_with(&format!("line {line}, field ")), "{e}");
                assert!(e.contains(what), "{e}");
                assert_eq!(streamed, in_memory, "format {k}, step {step}");
            }
        }
    }
}

#[test]
fn read_errors_are_io_errors() {
    struct Broken;
    impl Read for Broken {
        fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
            Err(std::io::ErrorKind::BrokenPipe.into())
        }
    }
    assert!(matches!(tdc::read(Broken), Err(tdc::TdcError::Io(_))));
    assert!(matches!(trc::read(Broken), Err(trc::TrcError::Io(_))));
    assert!(matches!(
        csv_markers::read(Broken, &ReadOptions::default()),
        Err(csv_markers::CsvMarkersError::Io(_))
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Mutated files (bytes replaced, inserted or deleted) stream as they parse.
    #[test]
    fn mutated_files_stream_as_they_parse(
        which in 0usize..3,
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0u8..3, any::<u8>()), 1..6),
        step in 1usize..40,
    ) {
        let mut file = files(&sample(3))[which].clone();
        for (at, kind, byte) in edits {
            let i = at.index(file.len() + 1);
            match kind {
                0 if i < file.len() => file[i] = byte,
                1 if i < file.len() => { file.remove(i); }
                _ => file.insert(i, byte),
            }
        }
        for (streamed, in_memory) in both(&file, step) {
            prop_assert_eq!(streamed, in_memory);
        }
    }
}
