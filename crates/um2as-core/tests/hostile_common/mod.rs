//! What the hostile-file tests share: where a text error is, and what it says.

use um2as_core::io::text::{TextError, TextErrorKind};

/// `(line, field)` of a text error.
pub fn at(e: &TextError) -> (usize, Option<usize>) {
    (e.line, e.field)
}

pub fn not_a_number(e: &TextError, text: &str) -> bool {
    matches!(&e.kind, TextErrorKind::NotANumber { found } if found == text)
}

pub fn field_count(e: &TextError, expected: usize, found: usize) -> bool {
    e.kind == TextErrorKind::FieldCount { expected, found }
}

pub fn invalid_containing(e: &TextError, text: &str) -> bool {
    matches!(&e.kind, TextErrorKind::Invalid(m) if m.contains(text))
}
