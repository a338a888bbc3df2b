//! Shared pieces of the text formats: positions in errors, lines from memory or a stream,
//! number parsing, and shortest round-trip number formatting.

mod lines;
mod row_writer;
mod rows;
#[cfg(test)]
mod test_pools;
mod timing;

pub use lines::{LineSource, Lines, ReadLines};
pub(crate) use row_writer::write_rows;
pub(crate) use rows::{DataRows, RowLayout};
pub(crate) use timing::{FrameNumbers, as_whole, frame_index, frame_u32};
pub use timing::{RateError, exact_degrees, rate_from_times};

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
        Self {
            line,
            field: None,
            kind,
        }
    }

    /// An error at a line and field.
    pub fn at_field(line: usize, field: usize, kind: TextErrorKind) -> Self {
        Self {
            line,
            field: Some(field),
            kind,
        }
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
        if first.is_ascii_whitespace() {
            s = rest
        } else {
            break;
        }
    }
    while let [rest @ .., last] = s {
        if last.is_ascii_whitespace() {
            s = rest
        } else {
            break;
        }
    }
    s
}

/// Appends the shortest decimal text that reads back to exactly `v` (`NaN` for NaN; `-0` for
/// negative zero, so that the sign survives).
pub fn push_number(out: &mut Vec<u8>, v: f64) {
    if v.is_nan() {
        out.extend_from_slice(b"NaN");
    } else if v.is_infinite() {
        out.extend_from_slice(if v > 0.0 { b"inf" } else { b"-inf" });
    } else if v.abs() < 1e15 && (v as i64) as f64 == v {
        if v.is_sign_negative() {
            out.push(b'-');
        }
        // Exact: |v| < 1e15 < 2^53 is a whole number.
        push_uint(out, v.abs() as u64);
    } else {
        let mut buf = ryu::Buffer::new();
        out.extend_from_slice(buf.format_finite(v).as_bytes());
    }
}

/// Appends a whole number in decimal, without allocating.
pub fn push_uint(out: &mut Vec<u8>, mut n: u64) {
    let mut digits = [0u8; 20];
    let mut k = digits.len();
    loop {
        k -= 1;
        digits[k] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&digits[k..]);
}

/// Splits a byte buffer into lines (without `\n` or `\r\n`), numbered from 1: [`Lines`].
pub fn lines(bytes: &[u8]) -> Lines<'_> {
    Lines::new(bytes)
}

/// The bytes without a leading UTF-8 byte-order mark (spreadsheets write one in "CSV UTF-8").
pub fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// True for the bytes trimmed around a field: ASCII white space other than the separator.
#[inline]
fn is_blank(b: u8, sep: u8) -> bool {
    b != sep && matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b'\x0C')
}

/// A cursor over the fields of one line, split at a separator byte, that parses numbers in
/// place: one pass over the bytes, no allocation. Fields are numbered from 1, as in
/// [`TextError`]. A line of `n` separators has `n + 1` fields (an empty line has one, empty).
///
/// Numbers follow [`parse_number`]: white space around a field is ignored, an empty field or
/// `NaN` (any case) is NaN (missing), infinite values and trailing junk are refused.
///
/// ```
/// use um2as_core::io::text::Fields;
/// let mut f = Fields::new(b"1.5\t\tNaN\t2e3", b'\t', 7);
/// assert_eq!(f.next_number().unwrap().unwrap(), 1.5);
/// assert!(f.next_number().unwrap().unwrap().is_nan());
/// assert!(f.next_number().unwrap().unwrap().is_nan());
/// assert_eq!(f.next_number().unwrap().unwrap(), 2000.0);
/// assert!(f.next_number().is_none());
/// assert_eq!(f.field(), 4);
/// let mut f = Fields::new(b"1\tx", b'\t', 7);
/// assert!(f.next_number().unwrap().is_ok());
/// let err = f.next_number().unwrap().unwrap_err();
/// assert_eq!((err.line, err.field), (7, Some(2)));
/// ```
#[derive(Clone, Debug)]
pub struct Fields<'a> {
    rest: &'a [u8],
    done: bool,
    sep: u8,
    line: usize,
    field: usize,
}

impl<'a> Fields<'a> {
    /// A cursor over `bytes` (one line, without its line break), which is line `line` of its
    /// file (for errors).
    pub fn new(bytes: &'a [u8], sep: u8, line: usize) -> Self {
        Self {
            rest: bytes,
            done: false,
            sep,
            line,
            field: 0,
        }
    }

    /// The line number given to [`Fields::new`].
    pub fn line(&self) -> usize {
        self.line
    }

    /// The 1-based number of the field last returned (0 before the first); once the fields
    /// are exhausted, the number of fields of the line.
    pub fn field(&self) -> usize {
        self.field
    }

    /// The next field's bytes, untrimmed, or `None` after the last field.
    pub fn next_field(&mut self) -> Option<&'a [u8]> {
        if self.done {
            return None;
        }
        self.field += 1;
        let s = self.rest;
        match s.iter().position(|&b| b == self.sep) {
            Some(i) => {
                self.rest = &s[i + 1..];
                Some(&s[..i])
            }
            None => {
                self.done = true;
                self.rest = &[];
                Some(s)
            }
        }
    }

    /// The next field as a number, or `None` after the last field.
    ///
    /// # Errors
    /// [`TextErrorKind::NotANumber`] at this line and field when the field is not a number.
    #[inline]
    pub fn next_number(&mut self) -> Option<Result<f64, TextError>> {
        if self.done {
            return None;
        }
        self.field += 1;
        let (s, sep) = (self.rest, self.sep);
        let mut i = 0;
        while i < s.len() && is_blank(s[i], sep) {
            i += 1;
        }
        let v = if i == s.len() || s[i] == sep {
            f64::NAN
        } else {
            match fast_float2::parse_partial::<f64, _>(&s[i..]) {
                // `NaN` (3 bytes) is missing; `+nan`, `-nan` and infinities are refused, as in
                // `parse_number`.
                Ok((v, n)) if v.is_finite() || (v.is_nan() && n == 3) => {
                    i += n;
                    while i < s.len() && is_blank(s[i], sep) {
                        i += 1;
                    }
                    if i < s.len() && s[i] != sep {
                        return Some(Err(self.bad_field()));
                    }
                    v
                }
                _ => return Some(Err(self.bad_field())),
            }
        };
        if i < s.len() {
            self.rest = &s[i + 1..];
        } else {
            self.done = true;
            self.rest = &[];
        }
        Some(Ok(v))
    }

    /// Skips the remaining fields and returns the number of the last one that is not blank
    /// (`None` when all are blank): for rows that may end in empty fields.
    pub fn last_filled(&mut self) -> Option<usize> {
        let mut last = None;
        while let Some(f) = self.next_field() {
            if !trim(f).is_empty() {
                last = Some(self.field);
            }
        }
        last
    }

    fn bad_field(&mut self) -> TextError {
        let s = self.rest;
        let end = s.iter().position(|&b| b == self.sep).unwrap_or(s.len());
        self.done = true;
        self.rest = &[];
        let found = shorten(&String::from_utf8_lossy(trim(&s[..end])));
        TextError::at_field(self.line, self.field, TextErrorKind::NotANumber { found })
    }
}

/// Appends a time in seconds: the shortest decimal, or nothing when the time is too large for
/// an `f64` (a sample rate below about 1e-300 Hz), which no reader would take as a number.
pub(crate) fn push_time(out: &mut Vec<u8>, t: f64) {
    if t.is_finite() {
        push_number(out, t);
    }
}

/// Whether a label can be written as one field of a `sep`-separated header and read back the
/// same: not empty, no surrounding white space, no separator, quote or line break.
pub(crate) fn writable_label(label: &str, sep: u8) -> bool {
    !label.is_empty()
        && label.trim() == label
        && !label
            .bytes()
            .any(|b| b == sep || matches!(b, b'"' | b'\n' | b'\r'))
}

/// The error a writer returns for a label it cannot write.
pub(crate) fn unwritable(what: &str, label: &str) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!(
            "cannot write {what} '{}': it must be non-empty, without surrounding white space, separators, quotes or line breaks",
            shorten(label)
        ),
    )
}

/// The error a writer returns for an infinite value, which no reader accepts.
pub(crate) fn infinite(what: &str) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("cannot write an infinite {what}"),
    )
}

/// Writes a format's `header`, then the trial's rows: frame number, time, then every
/// coordinate (a missing one as `missing`: empty, or TDC's `NaN`), separated by `sep`,
/// formatted on the rayon pool in blocks ([`write_rows`]). The row layout that TDC, TRC and
/// marker CSV share.
pub(crate) fn write_marker_rows(
    trial: &crate::trial::Trial,
    sep: u8,
    missing: &[u8],
    header: &[u8],
    mut out: impl std::io::Write,
) -> std::io::Result<()> {
    out.write_all(header)?;
    write_rows(trial.frames(), 1024, &mut out, |buf, frames| {
        for f in frames {
            push_uint(buf, u64::from(trial.first_frame()) + f as u64);
            buf.push(sep);
            push_time(buf, trial.time(f));
            for v in trial.frame(f) {
                buf.push(sep);
                if v.is_nan() {
                    buf.extend_from_slice(missing);
                } else {
                    push_number(buf, *v);
                }
            }
            buf.push(b'\n');
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests;
