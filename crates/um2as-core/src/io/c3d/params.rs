//! The parameter section: groups of typed parameters (`POINT:RATE`, `ANALOG:LABELS`, …).
//!
//! Each record is `[name length: i8 (negative = locked)] [group id: i8 (negative = a group,
//! positive = a parameter of group |id|)] [name] [i16 offset to the next record, counted from
//! the offset itself; 0 = last]`, then for a group `[description length: u8] [description]`
//! and for a parameter `[type: i8 (−1 char, 1 byte, 2 int16, 4 real)] [dimension count: u8]
//! [dimensions: u8 each] [data] [description length: u8] [description]`.

use std::collections::HashSet;

use super::processor::{Processor, bytes2};
use super::{C3dError, C3dWarning};

/// All groups of a file's parameter section, in file order. Names are compared ignoring
/// ASCII case.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parameters {
    groups: Vec<Group>,
}

/// A parameter group (`POINT`, `ANALOG`, `EVENT`, …).
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// The group's name as written.
    pub name: String,
    /// Its description.
    pub description: String,
    /// Whether the file marks it locked (negative name length).
    pub locked: bool,
    /// Its parameters, in file order.
    pub parameters: Vec<Parameter>,
    id: u8,
}

/// One parameter: a name and a typed, possibly multi-dimensional value.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The parameter's name as written.
    pub name: String,
    /// Its description.
    pub description: String,
    /// Whether the file marks it locked (negative name length).
    pub locked: bool,
    /// Its dimensions, first varying fastest; empty for a scalar. For text, the first
    /// dimension is the length of each string.
    pub dims: Vec<usize>,
    /// Its value, all elements in file order.
    pub value: ParameterValue,
}

/// A parameter's elements, by storage type.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    /// Type −1: characters (use [`Parameter::strings`]).
    Char(Vec<u8>),
    /// Type 1: bytes.
    Byte(Vec<u8>),
    /// Type 2: 16-bit integers, as stored (signed; counts may need `as u16`).
    Int(Vec<i16>),
    /// Type 4: 32-bit reals (DEC files already converted to IEEE).
    Float(Vec<f32>),
}

impl Parameters {
    /// All groups, in file order.
    pub fn groups(&self) -> &[Group] {
        &self.groups
    }

    /// A group by name (ASCII case ignored).
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups
            .iter()
            .find(|g| g.name.eq_ignore_ascii_case(name))
    }

    /// A parameter by group and name (ASCII case ignored).
    ///
    /// ```
    /// # use um2as_core::{io::c3d, trial::Trial, units::LengthUnit};
    /// # let trial = Trial::new(vec!["a".into()], 100.0, LengthUnit::Metre, vec![0.0; 3]).unwrap();
    /// # let mut bytes = Vec::new();
    /// # c3d::write(&mut bytes, &trial).unwrap();
    /// let file = c3d::parse(&bytes).unwrap();
    /// let rate = file.parameters.get("POINT", "RATE").and_then(|p| p.first_f64());
    /// assert_eq!(rate, Some(100.0));
    /// assert_eq!(file.parameters.get("point", "units").unwrap().strings(), ["m"]);
    /// ```
    pub fn get(&self, group: &str, parameter: &str) -> Option<&Parameter> {
        self.group(group)?.parameter(parameter)
    }
}

impl Group {
    /// A parameter of this group by name (ASCII case ignored).
    pub fn parameter(&self, name: &str) -> Option<&Parameter> {
        self.parameters
            .iter()
            .find(|p| p.name.eq_ignore_ascii_case(name))
    }
}

impl Parameter {
    /// Number of elements (for text: characters).
    pub fn len(&self) -> usize {
        match &self.value {
            ParameterValue::Char(v) | ParameterValue::Byte(v) => v.len(),
            ParameterValue::Int(v) => v.len(),
            ParameterValue::Float(v) => v.len(),
        }
    }

    /// Whether the value has no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The strings of a text parameter: the first dimension is each string's length, the
    /// others count the strings. Each is cut at its first NUL and trimmed of spaces; bytes
    /// that are not UTF-8 are replaced by U+FFFD. Empty for a parameter that is not text.
    pub fn strings(&self) -> Vec<String> {
        self.strings_checked().0
    }

    /// [`Parameter::strings`], and whether any string was not UTF-8.
    pub(crate) fn strings_checked(&self) -> (Vec<String>, bool) {
        let ParameterValue::Char(bytes) = &self.value else {
            return (Vec::new(), false);
        };
        let width = self.dims.first().copied().unwrap_or(bytes.len().max(1));
        let mut lossy = false;
        if width == 0 {
            // Zero-length strings: nothing stored (and a count of them from the other
            // dimensions could be 255^254, so none are made).
            return (Vec::new(), false);
        }
        let strings = bytes
            .chunks(width)
            .map(|s| {
                let (text, bad) = clean_text(s);
                lossy |= bad;
                text
            })
            .collect();
        (strings, lossy)
    }

    /// All elements as `f64` (bytes unsigned, integers signed); empty for text.
    pub fn to_f64s(&self) -> Vec<f64> {
        match &self.value {
            ParameterValue::Char(_) => Vec::new(),
            ParameterValue::Byte(v) => v.iter().map(|&b| f64::from(b)).collect(),
            ParameterValue::Int(v) => v.iter().map(|&i| f64::from(i)).collect(),
            ParameterValue::Float(v) => v.iter().map(|&f| f64::from(f)).collect(),
        }
    }

    /// The first element as `f64` (bytes unsigned, integers signed); `None` for text or empty.
    pub fn first_f64(&self) -> Option<f64> {
        match &self.value {
            ParameterValue::Char(_) => None,
            ParameterValue::Byte(v) => v.first().map(|&b| f64::from(b)),
            ParameterValue::Int(v) => v.first().map(|&i| f64::from(i)),
            ParameterValue::Float(v) => v.first().map(|&f| f64::from(f)),
        }
    }

    /// The first element read as a count: integers as unsigned 16-bit (C3D counts such as
    /// `POINT:USED` exceed 32 767 by wrapping), bytes unsigned, reals when they are
    /// non-negative whole numbers. `None` otherwise.
    pub fn count(&self) -> Option<u64> {
        match &self.value {
            ParameterValue::Char(_) => None,
            ParameterValue::Byte(v) => v.first().map(|&b| u64::from(b)),
            ParameterValue::Int(v) => v.first().map(|&i| u64::from(i as u16)),
            ParameterValue::Float(v) => v.first().and_then(|&f| whole(f64::from(f))),
        }
    }
}

/// A float as a count, if it is a non-negative whole number below 2^53.
pub(crate) fn whole(x: f64) -> Option<u64> {
    (x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 9.007_199_254_740_992e15)
        .then_some(x as u64)
}

/// Text bytes cut at the first NUL, trimmed of ASCII whitespace, converted lossily.
pub(crate) fn clean_text(bytes: &[u8]) -> (String, bool) {
    let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    let text = bytes[..end].trim_ascii();
    match std::str::from_utf8(text) {
        Ok(s) => (s.to_owned(), false),
        Err(_) => (String::from_utf8_lossy(text).into_owned(), true),
    }
}

/// One record of the section, before groups and parameters are matched up.
enum Record {
    Group {
        id: u8,
        name: String,
        description: String,
        locked: bool,
    },
    Parameter {
        group_id: u8,
        parameter: Parameter,
    },
}

/// Reads the parameter section from `start` (its 4-byte header) up to `end`. Records may run
/// past `end` as long as they stay inside the file.
pub(crate) fn parse_section(
    bytes: &[u8],
    start: usize,
    end: usize,
    processor: Processor,
    warnings: &mut Vec<C3dWarning>,
) -> Result<Parameters, C3dError> {
    let mut records = Vec::new();
    let mut pos = start + 4;
    while pos < end {
        let (Some(&len_byte), Some(&id_byte)) = (bytes.get(pos), bytes.get(pos + 1)) else {
            return Err(truncated(bytes, pos, String::new(), pos + 2));
        };
        if len_byte == 0 || id_byte == 0 {
            break; // the end marker
        }
        let (record, next) = parse_record(bytes, pos, processor, warnings)?;
        records.extend(record);
        match next {
            Next::Last => break,
            Next::At(next) => pos = next,
        }
    }
    Ok(assemble(records, warnings))
}

/// Where the next record starts.
enum Next {
    Last,
    At(usize),
}

fn truncated(bytes: &[u8], offset: usize, name: String, end: usize) -> C3dError {
    C3dError::ParameterRecordTruncated {
        offset,
        name,
        end,
        file_len: bytes.len(),
    }
}

/// A slice of `len` bytes at `at`, or the truncation error for the record at `offset`.
fn take<'a>(
    bytes: &'a [u8],
    at: usize,
    len: usize,
    offset: usize,
    name: &str,
) -> Result<&'a [u8], C3dError> {
    let end = at.saturating_add(len);
    bytes
        .get(at..end)
        .ok_or_else(|| truncated(bytes, offset, name.to_owned(), end))
}

fn parse_record(
    bytes: &[u8],
    pos: usize,
    processor: Processor,
    warnings: &mut Vec<C3dWarning>,
) -> Result<(Option<Record>, Next), C3dError> {
    let len_signed = bytes[pos] as i8;
    let id_signed = bytes[pos + 1] as i8;
    let name_len = usize::from(len_signed.unsigned_abs());
    let name_bytes = take(bytes, pos + 2, name_len, pos, "")?;
    let (name, _) = clean_text(name_bytes);
    let pointer_at = pos + 2 + name_len;
    let pointer = bytes2(bytes, pointer_at)
        .map(|b| processor.i16(b))
        .ok_or_else(|| truncated(bytes, pos, name.clone(), pointer_at + 2))?;
    let next = match pointer {
        0 => Next::Last,
        p if p < 0 => {
            warnings.push(C3dWarning::ParameterChainBroken {
                offset: pos,
                next: p,
            });
            Next::Last
        }
        p => Next::At(pointer_at + p as usize),
    };
    let body = pointer_at + 2;
    let locked = len_signed < 0;
    let record = if id_signed < 0 {
        let description = description(bytes, body, pos, &name)?;
        Some(Record::Group {
            id: id_signed.unsigned_abs(),
            name,
            description,
            locked,
        })
    } else {
        parse_parameter(bytes, body, pos, name, locked, processor, warnings)?.map(|parameter| {
            Record::Parameter {
                group_id: id_signed as u8,
                parameter,
            }
        })
    };
    Ok((record, next))
}

/// A description: a length byte and that many bytes.
fn description(bytes: &[u8], at: usize, offset: usize, name: &str) -> Result<String, C3dError> {
    let len = usize::from(*take(bytes, at, 1, offset, name)?.first().unwrap_or(&0));
    Ok(clean_text(take(bytes, at + 1, len, offset, name)?).0)
}

fn parse_parameter(
    bytes: &[u8],
    body: usize,
    offset: usize,
    name: String,
    locked: bool,
    processor: Processor,
    warnings: &mut Vec<C3dWarning>,
) -> Result<Option<Parameter>, C3dError> {
    let head = take(bytes, body, 2, offset, &name)?;
    let (kind, ndims) = (head[0] as i8, usize::from(head[1]));
    let dims: Vec<usize> = take(bytes, body + 2, ndims, offset, &name)?
        .iter()
        .map(|&d| usize::from(d))
        .collect();
    let size = match kind {
        -1 | 1 => 1,
        2 => 2,
        4 => 4,
        _ => {
            let reason = "type is not -1, 1, 2 or 4";
            warnings.push(C3dWarning::ParameterSkipped {
                offset,
                name,
                reason,
            });
            return Ok(None);
        }
    };
    // Each dimension is one byte, so the product is at most 255^255: saturate, then the
    // bounds check below refuses anything larger than the file before allocating.
    let elements = dims.iter().fold(1usize, |n, &d| n.saturating_mul(d));
    let data_at = body + 2 + ndims;
    let data = take(bytes, data_at, elements.saturating_mul(size), offset, &name)?;
    let value = decode_value(kind, data, processor);
    let description = description(bytes, data_at + data.len(), offset, &name)?;
    Ok(Some(Parameter {
        name,
        description,
        locked,
        dims,
        value,
    }))
}

fn decode_value(kind: i8, data: &[u8], processor: Processor) -> ParameterValue {
    match kind {
        -1 => ParameterValue::Char(data.to_vec()),
        1 => ParameterValue::Byte(data.to_vec()),
        2 => ParameterValue::Int(
            data.chunks_exact(2)
                .map(|c| processor.i16([c[0], c[1]]))
                .collect(),
        ),
        _ => ParameterValue::Float(
            data.chunks_exact(4)
                .map(|c| processor.f32([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
    }
}

/// Groups in file order, each with its parameters; orphans and duplicates dropped with a
/// warning.
fn assemble(records: Vec<Record>, warnings: &mut Vec<C3dWarning>) -> Parameters {
    let mut groups: Vec<Group> = Vec::new();
    let mut members = Vec::new();
    // (group id, upper-case name) of every parameter kept: duplicates found in linear time.
    let mut kept: HashSet<(u8, String)> = HashSet::new();
    for record in records {
        match record {
            Record::Group {
                id,
                name,
                description,
                locked,
            } => {
                if groups
                    .iter()
                    .any(|g| g.id == id || g.name.eq_ignore_ascii_case(&name))
                {
                    warnings.push(C3dWarning::DuplicateParameter { name });
                } else {
                    groups.push(Group {
                        name,
                        description,
                        locked,
                        parameters: Vec::new(),
                        id,
                    });
                }
            }
            Record::Parameter {
                group_id,
                parameter,
            } => members.push((group_id, parameter)),
        }
    }
    for (group_id, parameter) in members {
        let Some(group) = groups.iter_mut().find(|g| g.id == group_id) else {
            let name = parameter.name;
            warnings.push(C3dWarning::OrphanParameter { name, group_id });
            continue;
        };
        if !kept.insert((group_id, parameter.name.to_ascii_uppercase())) {
            let name = format!("{}:{}", group.name, parameter.name);
            warnings.push(C3dWarning::DuplicateParameter { name });
        } else {
            group.parameters.push(parameter);
        }
    }
    Parameters { groups }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A parameter record, Intel.
    fn record(group: i8, name: &str, kind: i8, dims: &[u8], data: &[u8], last: bool) -> Vec<u8> {
        let mut r = vec![name.len() as u8, group as u8];
        r.extend_from_slice(name.as_bytes());
        let next: i16 = if last {
            0
        } else {
            (2 + 2 + dims.len() + data.len() + 1) as i16
        };
        r.extend_from_slice(&next.to_le_bytes());
        r.extend_from_slice(&[kind as u8, dims.len() as u8]);
        r.extend_from_slice(dims);
        r.extend_from_slice(data);
        r.push(0);
        r
    }

    fn section(records: &[Vec<u8>]) -> Vec<u8> {
        let mut s = vec![1, 0x50, 1, 84];
        let mut group = vec![5, 0xff];
        group.extend_from_slice(b"POINT");
        group.extend_from_slice(&3i16.to_le_bytes());
        group.push(0);
        s.extend(group);
        records.iter().for_each(|r| s.extend_from_slice(r));
        s
    }

    #[test]
    fn reads_typed_values_and_trimmed_strings() {
        let s = section(&[
            record(1, "USED", 2, &[], &(-2i16).to_le_bytes(), false),
            record(1, "LABELS", -1, &[4, 2], b"AB\0xC D ", false),
            record(1, "RATE", 4, &[], &50f32.to_le_bytes(), true),
        ]);
        let mut w = Vec::new();
        let p = parse_section(&s, 0, s.len(), Processor::Intel, &mut w).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(p.get("point", "used").unwrap().count(), Some(65534));
        assert_eq!(p.get("POINT", "LABELS").unwrap().strings(), ["AB", "C D"]);
        assert_eq!(p.get("POINT", "RATE").unwrap().first_f64(), Some(50.0));
    }

    #[test]
    fn huge_dimensions_are_refused_before_allocating() {
        let s = section(&[record(1, "X", 4, &[255; 20], &[], true)]);
        let mut w = Vec::new();
        let e = parse_section(&s, 0, s.len(), Processor::Intel, &mut w).unwrap_err();
        assert!(matches!(e, C3dError::ParameterRecordTruncated { ref name, .. } if name == "X"));
    }

    #[test]
    fn unknown_type_is_skipped_with_a_warning() {
        let s = section(&[
            record(1, "ODD", 3, &[], &[1, 2, 3], false),
            record(1, "USED", 2, &[], &7i16.to_le_bytes(), true),
        ]);
        let mut w = Vec::new();
        let p = parse_section(&s, 0, s.len(), Processor::Intel, &mut w).unwrap();
        assert!(matches!(&w[..], [C3dWarning::ParameterSkipped { name, .. }] if name == "ODD"));
        assert_eq!(p.get("POINT", "USED").unwrap().count(), Some(7));
    }

    #[test]
    fn orphans_and_duplicates_warn() {
        let s = section(&[
            record(1, "USED", 2, &[], &7i16.to_le_bytes(), false),
            record(1, "USED", 2, &[], &8i16.to_le_bytes(), false),
            record(9, "LOST", 2, &[], &8i16.to_le_bytes(), true),
        ]);
        let mut w = Vec::new();
        let p = parse_section(&s, 0, s.len(), Processor::Intel, &mut w).unwrap();
        assert_eq!(p.get("POINT", "USED").unwrap().count(), Some(7));
        assert!(w.contains(&C3dWarning::DuplicateParameter {
            name: "POINT:USED".into()
        }));
        assert!(w.contains(&C3dWarning::OrphanParameter {
            name: "LOST".into(),
            group_id: 9
        }));
    }

    #[test]
    fn non_utf8_text_is_lossy() {
        let s = section(&[record(1, "LABELS", -1, &[2, 1], &[0xff, b'A'], true)]);
        let mut w = Vec::new();
        let p = parse_section(&s, 0, s.len(), Processor::Intel, &mut w).unwrap();
        let (strings, lossy) = p.get("POINT", "LABELS").unwrap().strings_checked();
        assert_eq!(strings, ["\u{fffd}A"]);
        assert!(lossy);
    }
}
