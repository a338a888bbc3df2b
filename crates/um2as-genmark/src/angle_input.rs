//! Gen_Mark's angle file (thesis §4.3, Fig. 4.4): the joint angles to generate markers from.
//!
//! The thesis says what the file holds — the number of frames, the number of joints, then φ,
//! θ, ψ of each joint in joint order (C7-T1, lumbar-sacral, hip, knee, ankle, shoulder, elbow,
//! wrist), unselected joints omitted with the order kept — but the figure showing its layout is
//! lost. um2as writes it as whitespace-separated text:
//!
//! ```text
//! 36
//! 8
//! c7_t1 lumbar_sacral hip knee ankle shoulder elbow wrist
//! -5 -7 3 3 1 -5 1 3 -7 …
//! ```
//!
//! Line 1 is the number of frames, line 2 the number of joints, line 3 the joint ids (an
//! addition to the thesis so that a file with joints omitted says which remain; a file without
//! this line is read as the first joints of the thesis's order), then one line per frame with
//! φ θ ψ per joint in degrees, written as the shortest decimal that reads back exactly.

use crate::motion::Motion;
use um2as_core::io::text::{
    TextError, TextErrorKind, lines, parse_number, push_number, shorten, trim,
};

use um2as_core::model::builtin::THESIS_JOINTS;

/// Parses an angle file into a motion at `rate_hz` (the file carries no rate).
///
/// ```
/// let m = um2as_genmark::angle_input::parse(b"1\n1\nknee\n10 0 0\n", 50.0).unwrap();
/// assert_eq!(m.get(0, 0)[0].to_degrees(), 10.0);
/// ```
///
/// # Errors
/// [`TextError`] at the first bad line or field.
pub fn parse(bytes: &[u8], rate_hz: f64) -> Result<Motion, TextError> {
    let mut it = lines(bytes).filter(|(_, l)| !trim(l).is_empty()).peekable();
    // Lines split on ASCII white space only, as the writer writes them.
    let mut count = |what: &str| -> Result<usize, TextError> {
        let (n, l) = it.next().ok_or_else(|| {
            TextError::at(
                1,
                TextErrorKind::UnexpectedEnd {
                    expected: what.into(),
                },
            )
        })?;
        let s = String::from_utf8_lossy(trim(l)).into_owned();
        s.parse::<usize>().map_err(|_| {
            TextError::at(
                n,
                TextErrorKind::Header {
                    expected: what.into(),
                    found: shorten(&s),
                },
            )
        })
    };
    let frames = count("the number of frames")?;
    let joints = count("the number of joints")?;
    if joints == 0 || joints > 64 {
        return Err(TextError::at(
            2,
            TextErrorKind::Invalid(format!(
                "the number of joints must be 1 to 64, found {joints}"
            )),
        ));
    }
    let ids: Vec<String> = match it.peek() {
        Some((_, l))
            if l.iter().any(u8::is_ascii_alphabetic) && !l.eq_ignore_ascii_case(b"nan") =>
        {
            let (n, l) = it.next().unwrap_or((3, b""));
            let ids: Vec<String> = String::from_utf8_lossy(l)
                .split_ascii_whitespace()
                .map(str::to_owned)
                .collect();
            // Joint ids are identifiers, so that a written file reads back the same.
            let is_id = |s: &str| {
                s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                    && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                    && !s.eq_ignore_ascii_case("nan")
            };
            if let Some(k) = ids.iter().position(|s| !is_id(s)) {
                let expected = "a joint id (letters, digits, _)".into();
                let kind = TextErrorKind::Header {
                    expected,
                    found: shorten(&ids[k]),
                };
                return Err(TextError::at_field(n, k + 1, kind));
            }
            if ids.len() != joints {
                return Err(TextError::at(
                    n,
                    TextErrorKind::FieldCount {
                        expected: joints,
                        found: ids.len(),
                    },
                ));
            }
            ids
        }
        _ if joints <= THESIS_JOINTS.len() => THESIS_JOINTS[..joints]
            .iter()
            .map(|j| j.0.to_owned())
            .collect(),
        _ => {
            return Err(TextError::at(
                3,
                TextErrorKind::UnexpectedEnd {
                    expected: "the joint ids".into(),
                },
            ));
        }
    };
    // Bounded by the input: every angle takes at least two bytes of text.
    let mut angles = Vec::with_capacity(frames.saturating_mul(3 * joints).min(bytes.len() / 2));
    let mut seen = 0;
    for (n, l) in it {
        let fields: Vec<&[u8]> = l
            .split(u8::is_ascii_whitespace)
            .filter(|f| !f.is_empty())
            .collect();
        if fields.len() != 3 * joints {
            return Err(TextError::at(
                n,
                TextErrorKind::FieldCount {
                    expected: 3 * joints,
                    found: fields.len(),
                },
            ));
        }
        for (k, f) in fields.iter().enumerate() {
            let v = parse_number(f).ok_or_else(|| {
                TextError::at_field(
                    n,
                    k + 1,
                    TextErrorKind::NotANumber {
                        found: shorten(&String::from_utf8_lossy(f)),
                    },
                )
            })?;
            angles.push(v.to_radians());
        }
        seen += 1;
    }
    if seen != frames {
        return Err(TextError::at(
            1,
            TextErrorKind::Invalid(format!("the file says {frames} frames but has {seen}")),
        ));
    }
    Ok(Motion {
        joints: ids,
        rate_hz,
        angles,
        root_path: None,
    })
}

/// Writes a motion as an angle file (degrees, full precision).
///
/// # Errors
/// Only the writer's I/O errors.
pub fn write(motion: &Motion, mut out: impl std::io::Write) -> std::io::Result<()> {
    let mut buf = format!(
        "{}\n{}\n{}\n",
        motion.frames(),
        motion.joints.len(),
        motion.joints.join(" ")
    )
    .into_bytes();
    for row in motion.angles.chunks(3 * motion.joints.len().max(1)) {
        for (k, a) in row.iter().enumerate() {
            if k > 0 {
                buf.push(b' ');
            }
            push_degrees(&mut buf, *a);
        }
        buf.push(b'\n');
    }
    out.write_all(&buf)
}

/// Appends the shortest decimal number of degrees that reads back (through
/// `f64::to_radians`) to exactly `radians`, so that −2 + k·3° is written as such and not as
/// its radian round-off (`3.0000000000000004`).
fn push_degrees(buf: &mut Vec<u8>, radians: f64) {
    let d = radians.to_degrees();
    if d.is_finite() {
        for digits in 0..17 {
            let s = format!("{d:.digits$}");
            if s.parse::<f64>()
                .is_ok_and(|v| v.to_radians().to_bits() == radians.to_bits())
            {
                buf.extend_from_slice(s.as_bytes());
                return;
            }
        }
    }
    push_number(buf, d);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 7 (found by the `genmark_angles` fuzz target): an id line that is not made of
    /// joint ids (here `nan` followed by a vertical tab) is refused, so no file is read that
    /// would be written back differently.
    #[test]
    fn issue_7_joint_ids_must_be_identifiers() {
        let e = parse(b"0\n1\nnan\x0b\n", 50.0).unwrap_err();
        assert_eq!((e.line, e.field), (3, Some(1)), "{e}");
    }

    /// Issue 7: a file claiming 10^9 frames of 64 joints is refused after reading what it has,
    /// without reserving memory for the claim (capacity is bounded by the input's size).
    #[test]
    fn issue_7_claimed_frames_do_not_reserve_memory() {
        let ids: Vec<String> = (0..64).map(|k| format!("j{k}")).collect();
        let text = format!("1000000000\n64\n{}\n", ids.join(" "));
        let e = parse(text.as_bytes(), 50.0).unwrap_err();
        assert!(
            e.to_string().contains("says 1000000000 frames but has 0"),
            "{e}"
        );
        // Found by the fuzz target: a frame count near u64::MAX must not overflow either.
        let e = parse(b"11111111111111191111 \n1", 50.0).unwrap_err();
        assert!(e.to_string().contains("but has 0"), "{e}");
    }
}
