//! The 512-byte header (block 1) and the parameter section's 4-byte header.
//!
//! Header words are numbered from 1 as in the C3D specification: word `w` is at byte offset
//! `2 (w − 1)`. The header is written in the processor format named in the parameter section.

use super::processor::{Processor, bytes2, bytes4};
use super::{C3dError, C3dWarning, Event};

/// Length of the header, bytes.
pub(crate) const HEADER_LEN: usize = 512;
/// Length of a C3D block, bytes.
pub(crate) const BLOCK: usize = 512;
/// The C3D key at byte offset 1 (and at offset 1 of the parameter section).
pub(crate) const KEY: u8 = 0x50;
/// Header word 150's value when the header holds events with 4-character labels.
pub(crate) const EVENT_KEY: u16 = 12345;
/// The header holds at most 18 events.
pub(crate) const MAX_HEADER_EVENTS: usize = 18;

/// Header byte offsets.
pub(crate) mod at {
    pub const POINTS: usize = 2;
    pub const ANALOG_TOTAL: usize = 4;
    pub const FIRST_FRAME: usize = 6;
    pub const LAST_FRAME: usize = 8;
    pub const SCALE: usize = 12;
    pub const DATA_BLOCK: usize = 16;
    pub const ANALOG_SAMPLES: usize = 18;
    pub const RATE: usize = 20;
    pub const EVENT_KEY: usize = 298;
    pub const EVENT_COUNT: usize = 300;
    pub const EVENT_TIMES: usize = 304;
    pub const EVENT_LABELS: usize = 396;
}

/// The header's fields, decoded.
#[derive(Clone, Debug)]
pub(crate) struct Header {
    /// Word 2: number of 3-D points.
    pub points: u16,
    /// Word 3: analog values per point frame (channels × samples per frame).
    pub analog_total: u16,
    /// Word 4: first frame number.
    pub first_frame: u16,
    /// Word 5: last frame number.
    pub last_frame: u16,
    /// Words 7–8: POINT:SCALE (negative = float storage).
    pub scale: f32,
    /// Word 9: first block of the data section.
    pub data_block: u16,
    /// Word 10: analog samples per point frame.
    pub analog_samples: u16,
    /// Words 11–12: point rate, Hz.
    pub rate: f32,
    /// Events stored in the header (words 150–234).
    pub events: Vec<Event>,
}

/// Byte offset of the parameter section from header byte 0, checked against the file.
pub(crate) fn parameter_offset(bytes: &[u8]) -> Result<usize, C3dError> {
    let block = bytes[0];
    if block < 2 {
        return Err(C3dError::ParameterBlockInHeader { block });
    }
    let offset = (usize::from(block) - 1) * BLOCK;
    if offset + 4 > bytes.len() {
        return Err(C3dError::ParameterSectionOutOfBounds {
            block,
            offset,
            file_len: bytes.len(),
        });
    }
    Ok(offset)
}

/// The processor type from the parameter section header, or the only byte order in which
/// the header looks like a C3D header (with a warning).
pub(crate) fn processor(
    bytes: &[u8],
    parameter_offset: usize,
    warnings: &mut Vec<C3dWarning>,
) -> Result<Processor, C3dError> {
    let offset = parameter_offset + 3;
    let byte = bytes[offset];
    if let Some(p) = Processor::from_byte(byte) {
        return Ok(p);
    }
    let plausible = |p: Processor| {
        let block = usize::from(p.u16([bytes[at::DATA_BLOCK], bytes[at::DATA_BLOCK + 1]]));
        let rate = p.f32([bytes[20], bytes[21], bytes[22], bytes[23]]);
        block > usize::from(bytes[0])
            && (block - 1) * BLOCK <= bytes.len()
            && rate.is_finite()
            && rate > 0.0
            && rate < 1e7
    };
    match (plausible(Processor::Intel), plausible(Processor::Mips)) {
        (true, false) | (false, true) => {
            let assumed = if plausible(Processor::Intel) {
                Processor::Intel
            } else {
                Processor::Mips
            };
            warnings.push(C3dWarning::UnknownProcessor {
                byte,
                offset,
                assumed,
            });
            Ok(assumed)
        }
        _ => Err(C3dError::UnknownProcessor { byte, offset }),
    }
}

impl Header {
    /// Decodes the header (`bytes` holds at least [`HEADER_LEN`] bytes).
    pub(crate) fn decode(bytes: &[u8], p: Processor) -> Self {
        let word = |at: usize| bytes2(bytes, at).map_or(0, |b| p.u16(b));
        let real = |at: usize| bytes4(bytes, at).map_or(f32::NAN, |b| p.f32(b));
        Self {
            points: word(at::POINTS),
            analog_total: word(at::ANALOG_TOTAL),
            first_frame: word(at::FIRST_FRAME),
            last_frame: word(at::LAST_FRAME),
            scale: real(at::SCALE),
            data_block: word(at::DATA_BLOCK),
            analog_samples: word(at::ANALOG_SAMPLES),
            rate: real(at::RATE),
            events: header_events(bytes, p),
        }
    }
}

/// The header's events, if word 150 holds the event key and word 151 a count of at most 18
/// (otherwise the area is unused or garbage, and ignored).
fn header_events(bytes: &[u8], p: Processor) -> Vec<Event> {
    let word = |at: usize| bytes2(bytes, at).map_or(0, |b| p.u16(b));
    let count = usize::from(word(at::EVENT_COUNT));
    if word(at::EVENT_KEY) != EVENT_KEY || count > MAX_HEADER_EVENTS {
        return Vec::new();
    }
    (0..count)
        .map(|i| {
            let time = bytes4(bytes, at::EVENT_TIMES + 4 * i).map_or(f32::NAN, |b| p.f32(b));
            let label = &bytes[at::EVENT_LABELS + 4 * i..at::EVENT_LABELS + 4 * i + 4];
            Event {
                label: super::params::clean_text(label).0,
                context: String::new(),
                description: String::new(),
                time_s: f64::from(time),
            }
        })
        .collect()
}
