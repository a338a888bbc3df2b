//! Shared pieces of the text formats: positions in errors, number parsing, and shortest
//! round-trip number formatting.

/// A parse error in a text file, at a 1-based line and (where known) 1-based field.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}{}: {kind}", field.map(|f| format!(", field {f}")).unwrap_or_default())]
pub struct TextError {
    /// Line number, from 1.
    pub line: usize,
    /// Field (column) number, from 1, where the error is in one field.
    pub field: Option<usize>,
    /// What is wrong.
    pub kind: TextErrorKind,
}

/// What is wrong at a [`TextError`]'s position.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TextErrorKind {
    /// The file ends before a required line.
    #[error("the file ends early: expected {expected}")]
    UnexpectedEnd {
        /// What was expected.
        expected: String,
    },
    /// A required header line or key is not what the format says.
    #[error("expected {expected}, found '{found}'")]
    Header {
        /// What the format requires here.
        expected: String,
        /// What the file has (shortened).
        found: String,
    },
    /// A field is not a number.
    #[error("expected a number, found '{found}'")]
    NotANumber {
        /// The field's text (shortened).
        found: String,
    },
    /// A row has the wrong number of fields.
    #[error("expected {expected} fields, found {found}")]
    FieldCount {
        /// Fields the header implies.
        expected: usize,
        /// Fields in this row.
        found: usize,
    },
    /// The text is not UTF-8.
    #[error("the text is not valid UTF-8")]
    NotUtf8,
    /// A value is out of its allowed range.
    #[error("{0}")]
    Invalid(String),
}

impl TextError {
    /// An error at a line, without a field.
    pub fn at(line: usize, kind: TextErrorKind) -> Self {
        Self { line, field: None, kind }
    }

    /// An error at a line and field.
    pub fn at_field(line: usize, field: usize, kind: TextErrorKind) -> Self {
        Self { line, field: Some(field), kind }
    }
}

/// A field's text shortened for an error message (at most 40 characters, control characters
/// escaped).
pub fn shorten(s: &str) -> String {
    let mut out: String = s.chars().take(40).flat_map(char::escape_default).collect();
    if s.chars().count() > 40 {
        out.push('…');
    }
    out
}

/// Parses a number field: decimal or exponent notation, `NaN`/`nan`, and an empty field as NaN
/// (missing). Infinite values are refused.
pub fn parse_number(field: &[u8]) -> Option<f64> {
    let field = trim(field);
    if field.is_empty() {
        return Some(f64::NAN);
    }
    if field.eq_ignore_ascii_case(b"nan") {
        return Some(f64::NAN);
    }
    let v: f64 = fast_float2::parse(field).ok()?;
    v.is_finite().then_some(v)
}

/// Trims ASCII white space (and a carriage return) from both ends.
pub fn trim(mut s: &[u8]) -> &[u8] {
    while let [first, rest @ ..] = s {
        if first.is_ascii_whitespace() { s = rest } else { break }
    }
    while let [rest @ .., last] = s {
        if last.is_ascii_whitespace() { s = rest } else { break }
    }
    s
}

/// Appends the shortest decimal text that reads back to exactly `v` (`NaN` for NaN).
pub fn push_number(out: &mut Vec<u8>, v: f64) {
    if v.is_nan() {
        out.extend_from_slice(b"NaN");
    } else if v.is_infinite() {
        out.extend_from_slice(if v > 0.0 { b"inf" } else { b"-inf" });
    } else if v == v.trunc() && v.abs() < 1e15 {
        let mut b = itoa_buf(v as i64);
        out.append(&mut b);
    } else {
        let mut buf = ryu::Buffer::new();
        out.extend_from_slice(buf.format_finite(v).as_bytes());
    }
}

fn itoa_buf(mut n: i64) -> Vec<u8> {
    if n == 0 {
        return vec![b'0'];
    }
    let neg = n < 0;
    let mut digits = Vec::with_capacity(20);
    while n != 0 {
        digits.push(b'0' + (n % 10).unsigned_abs() as u8);
        n /= 10;
    }
    if neg {
        digits.push(b'-');
    }
    digits.reverse();
    digits
}

/// Splits a byte buffer into lines (without `\n` or `\r\n`), numbered from 1.
pub fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    let mut it = (!bytes.is_empty()).then(|| body.split(|b| *b == b'\n')).into_iter().flatten();
    let mut n = 0;
    std::iter::from_fn(move || {
        let l = it.next()?;
        n += 1;
        Some((n, l.strip_suffix(b"\r").unwrap_or(l)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_through_text() {
        for v in [0.0, -0.0, 1.0, -2.5, 0.1, 1.0 / 3.0, 1e-300, 123456789.123456789, 1e20] {
            let mut out = Vec::new();
            push_number(&mut out, v);
            let back = parse_number(&out).unwrap();
            assert_eq!(back.to_bits() == v.to_bits() || (v == 0.0 && back == 0.0), true, "{v}");
        }
    }

    #[test]
    fn empty_and_nan_fields_are_missing() {
        assert!(parse_number(b"").unwrap().is_nan());
        assert!(parse_number(b" NaN ").unwrap().is_nan());
        assert_eq!(parse_number(b"inf"), None);
        assert_eq!(parse_number(b"1.5x"), None);
    }

    #[test]
    fn lines_are_numbered_from_one_and_lose_crlf() {
        let v: Vec<_> = lines(b"a\r\nb\nc").collect();
        assert_eq!(v, vec![(1, &b"a"[..]), (2, &b"b"[..]), (3, &b"c"[..])]);
        assert_eq!(lines(b"").count(), 0);
    }
}
