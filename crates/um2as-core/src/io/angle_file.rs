//! The thesis's angle file (Fig. 3.9): per joint, columns Phi, Theta, Psi in degrees.
//!
//! ```text
//! C7 Angles            LumSac Angles            Hip Angles …
//! Phi    Theta    Psi    Phi    Theta    Psi    Phi …
//! -4.999    -7.000    2.995    2.997    1.000    -5.002    1.011 …
//! ```
//!
//! Tab-separated (shown above with spaces). Line 1 names each joint once, over its three columns (`<title> Angles`, then
//! two empty fields); line 2 names the rotations. Each further line is one frame. Angles are
//! written with three decimals as the thesis did ([`Precision::Thesis`]) or as the shortest
//! text that reads back to the same `f64` ([`Precision::Full`]). A rotation that was not
//! computed, or a frame where the joint could not be computed, is `NaN`.

use super::text::{
    TextError, TextErrorKind, lines, parse_number, push_number, shorten, trim, write_rows,
};
use crate::angle_table::AngleTable;
use std::io::{Read, Write};

/// How many digits to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Precision {
    /// Three decimals, as in Fig. 3.9.
    #[default]
    Thesis,
    /// The shortest text that reads back exactly.
    Full,
}

/// The contents of an angle file: joint titles and angles in degrees, `frames × joints × 3`.
#[derive(Clone, Debug, PartialEq)]
pub struct AngleFile {
    /// Joint titles from line 1 (without " Angles").
    pub joints: Vec<String>,
    /// Degrees, frame-major.
    pub degrees: Vec<f64>,
}

impl AngleFile {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        if self.joints.is_empty() {
            0
        } else {
            self.degrees.len() / (3 * self.joints.len())
        }
    }

    /// `[φ, θ, ψ]` in degrees of one joint in one frame.
    pub fn get(&self, frame: usize, joint: usize) -> [f64; 3] {
        let k = 3 * (frame * self.joints.len() + joint);
        [self.degrees[k], self.degrees[k + 1], self.degrees[k + 2]]
    }
}

/// Why an angle file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum AngleFileError {
    /// Reading the bytes failed.
    #[error("reading: {0}")]
    Io(#[from] std::io::Error),
    /// The text is malformed at a position.
    #[error(transparent)]
    Text(#[from] TextError),
}

/// Writes an angle table in the thesis's layout.
///
/// # Errors
/// Only the writer's I/O errors.
pub fn write(table: &AngleTable, precision: Precision, mut out: impl Write) -> std::io::Result<()> {
    let mut buf = Vec::new();
    let titles: Vec<String> = table
        .columns
        .iter()
        .map(|c| {
            format!(
                "{} Angles",
                if c.short.is_empty() { &c.id } else { &c.short }
            )
        })
        .collect();
    buf.extend_from_slice(titles.join("\t\t\t").as_bytes());
    buf.extend_from_slice(b"\t\t\n");
    let rot: Vec<&str> = table
        .columns
        .iter()
        .flat_map(|_| ["Phi", "Theta", "Psi"])
        .collect();
    buf.extend_from_slice(rot.join("\t").as_bytes());
    buf.push(b'\n');
    out.write_all(&buf)?;
    let values = 3 * table.columns.len();
    let rows = table.raw_angles().len().checked_div(values).unwrap_or(0);
    write_rows(rows, 1024, &mut out, |buf, rows| {
        for a in table.raw_angles()[values * rows.start..values * rows.end].chunks(values) {
            for (n, v) in a.iter().enumerate() {
                if n > 0 {
                    buf.push(b'\t');
                }
                let d = v.to_degrees();
                match precision {
                    Precision::Full => push_number(buf, d),
                    Precision::Thesis if d.is_nan() => buf.extend_from_slice(b"NaN"),
                    Precision::Thesis => buf.extend_from_slice(format!("{d:.3}").as_bytes()),
                }
            }
            buf.push(b'\n');
        }
        Ok(())
    })
}

/// Reads an angle file.
///
/// # Errors
/// [`AngleFileError`] naming the line and field of the first problem.
pub fn read(mut reader: impl Read) -> Result<AngleFile, AngleFileError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    Ok(parse(&bytes)?)
}

/// Parses an angle file held in memory.
///
/// # Errors
/// [`TextError`] naming the line and field of the first problem.
pub fn parse(bytes: &[u8]) -> Result<AngleFile, TextError> {
    let mut it = lines(bytes);
    // The file ended where line `line` should have been.
    let end = |line: usize, what: &str| {
        TextError::at(
            line,
            TextErrorKind::UnexpectedEnd {
                expected: what.into(),
            },
        )
    };
    let (n, l1) = it.next().ok_or_else(|| end(1, "the joint titles"))?;
    let l1 = std::str::from_utf8(l1).map_err(|_| TextError::at(n, TextErrorKind::NotUtf8))?;
    let joints: Vec<String> = l1
        .split('\t')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.strip_suffix(" Angles").unwrap_or(s).to_owned())
        .collect();
    if joints.is_empty() {
        return Err(TextError::at(
            n,
            TextErrorKind::Header {
                expected: "'<joint> Angles' titles".into(),
                found: shorten(l1),
            },
        ));
    }
    let (n, l2) = it
        .next()
        .ok_or_else(|| end(n + 1, "the Phi/Theta/Psi line"))?;
    let l2 = String::from_utf8_lossy(l2);
    let want: Vec<&str> = joints
        .iter()
        .flat_map(|_| ["Phi", "Theta", "Psi"])
        .collect();
    if l2.split('\t').map(str::trim).collect::<Vec<_>>() != want {
        return Err(TextError::at(
            n,
            TextErrorKind::Header {
                expected: format!("{} × 'Phi Theta Psi'", joints.len()),
                found: shorten(&l2),
            },
        ));
    }
    let fields = 3 * joints.len();
    let mut degrees = Vec::new();
    for (n, l) in it {
        if trim(l).is_empty() {
            continue;
        }
        let row: Vec<&[u8]> = l.split(|b| *b == b'\t').collect();
        if row.len() != fields {
            return Err(TextError::at(
                n,
                TextErrorKind::FieldCount {
                    expected: fields,
                    found: row.len(),
                },
            ));
        }
        for (k, f) in row.iter().enumerate() {
            degrees.push(parse_number(f).ok_or_else(|| {
                TextError::at_field(
                    n,
                    k + 1,
                    TextErrorKind::NotANumber {
                        found: shorten(&String::from_utf8_lossy(f)),
                    },
                )
            })?);
        }
    }
    Ok(AngleFile { joints, degrees })
}
