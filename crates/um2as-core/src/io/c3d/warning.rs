//! What the reader tolerated: each a place where the file bends the C3D specification but the
//! data is still unambiguous.

use super::Processor;

/// Where a frame count came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrameSource {
    /// Header words 4 and 5: last frame − first frame + 1 (16-bit, so at most 65 535).
    Header,
    /// `POINT:FRAMES`, a 16-bit integer (read unsigned) or a float.
    PointFrames,
    /// `POINT:LONG_FRAMES`, a float some writers add for long trials.
    PointLongFrames,
    /// `TRIAL:ACTUAL_END_FIELD − TRIAL:ACTUAL_START_FIELD + 1`, each two 16-bit words
    /// (low word first).
    TrialFields,
}

/// A frame count one part of the file claims.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameCount {
    /// Where it is written.
    pub source: FrameSource,
    /// The number of frames it claims.
    pub frames: u64,
}

/// Something the reader tolerated. The read result is still unambiguous; the warning says
/// what was odd and what was done about it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum C3dWarning {
    /// The processor byte is not 84, 85 or 86; only one byte order gives a plausible header,
    /// so the file was read as that processor.
    #[error("unknown processor byte {byte} at byte offset {offset}; read as {assumed:?}")]
    UnknownProcessor {
        /// The processor byte found.
        byte: u8,
        /// Its byte offset.
        offset: usize,
        /// The processor the file was read as.
        assumed: Processor,
    },
    /// The header and the parameters disagree about the number of frames; the data size is
    /// consistent with `used` only.
    #[error("frame counts disagree ({claims:?}); the data size fits {used}")]
    FrameCountsDisagree {
        /// Every claim found.
        claims: Vec<FrameCount>,
        /// The count used.
        used: u64,
    },
    /// Header word 4 and `TRIAL:ACTUAL_START_FIELD` give different first frames; the
    /// parameter (32-bit) was used.
    #[error("first frame: header {header}, TRIAL:ACTUAL_START_FIELD {parameter}; used the latter")]
    FirstFrameDisagree {
        /// Header word 4.
        header: u16,
        /// `TRIAL:ACTUAL_START_FIELD`.
        parameter: u32,
    },
    /// Header word 2 and `POINT:USED` differ; `POINT:USED` was used.
    #[error("header says {header} points, POINT:USED {parameter}; used POINT:USED")]
    PointCountDisagree {
        /// Header word 2.
        header: u16,
        /// `POINT:USED`.
        parameter: u16,
    },
    /// Header rate and `POINT:RATE` differ (or one is unusable); `used` is the one the analog
    /// rate (or the only valid value) confirms.
    #[error("point rate: header {header} Hz, POINT:RATE {parameter:?} Hz; used {used} Hz")]
    RateDisagree {
        /// Header words 11–12 (NaN if unusable).
        header: f64,
        /// `POINT:RATE` (absent or unusable: `None`).
        parameter: Option<f64>,
        /// The rate used, Hz.
        used: f64,
    },
    /// Header scale and `POINT:SCALE` differ (or one is unusable); `used` was used.
    #[error("point scale: header {header}, POINT:SCALE {parameter:?}; used {used}")]
    ScaleDisagree {
        /// Header words 7–8 (NaN if unusable).
        header: f64,
        /// `POINT:SCALE` (absent or unusable: `None`).
        parameter: Option<f64>,
        /// The scale used (its sign: negative = float storage).
        used: f64,
    },
    /// Header words 3 and 10 do not match `ANALOG:USED`; the layout below was used.
    #[error(
        "analog layout: header {header_total} values per frame ({header_samples} samples), \
         ANALOG:USED {channels}; used {channels} channels × {samples} samples per frame"
    )]
    AnalogLayoutDisagree {
        /// Header word 3: analog values per point frame.
        header_total: u16,
        /// Header word 10: analog samples per point frame.
        header_samples: u16,
        /// Channels used.
        channels: usize,
        /// Samples per point frame used.
        samples: usize,
    },
    /// `ANALOG:RATE` is not samples-per-frame × point rate; the latter (which the data layout
    /// implies) was used.
    #[error("ANALOG:RATE {parameter} Hz does not match the data layout; used {used} Hz")]
    AnalogRateDisagree {
        /// `ANALOG:RATE` (NaN if absent or unusable).
        parameter: f64,
        /// The rate used, Hz.
        used: f64,
    },
    /// Header word 9 and `POINT:DATA_START` differ; `used` was used.
    #[error("data start: header block {header}, POINT:DATA_START {parameter}; used block {used}")]
    DataStartDisagree {
        /// Header word 9.
        header: u16,
        /// `POINT:DATA_START` (read unsigned).
        parameter: u16,
        /// The block used.
        used: u16,
    },
    /// A parameter is absent; the value said was used instead.
    #[error("{group}:{parameter} is missing; used {fallback}")]
    ParameterMissing {
        /// Group name.
        group: &'static str,
        /// Parameter name.
        parameter: &'static str,
        /// What was used instead.
        fallback: String,
    },
    /// A parameter's value is unusable and was ignored; `reason` says what was used instead.
    #[error("{group}:{parameter} ignored: {reason}")]
    ParameterIgnored {
        /// Group name.
        group: &'static str,
        /// Parameter name.
        parameter: &'static str,
        /// What is wrong and what was used instead.
        reason: String,
    },
    /// Text in a parameter is not UTF-8; invalid sequences were replaced by U+FFFD.
    #[error("{group}:{parameter} is not UTF-8; invalid bytes replaced")]
    NonUtf8Text {
        /// Group name (itself converted lossily).
        group: String,
        /// Parameter name (itself converted lossily).
        parameter: String,
    },
    /// A point label was empty, missing or a duplicate and was replaced.
    #[error("point {index}: label '{original}' replaced by '{renamed}'")]
    LabelReplaced {
        /// The point's index (from 0).
        index: usize,
        /// The label in the file (empty if missing).
        original: String,
        /// The label used.
        renamed: String,
    },
    /// A parameter record could not be decoded and was skipped.
    #[error("parameter record '{name}' at byte offset {offset} skipped: {reason}")]
    ParameterSkipped {
        /// Byte offset of the record.
        offset: usize,
        /// Its name.
        name: String,
        /// Why.
        reason: &'static str,
    },
    /// A record's pointer to the next record is negative; the section was read up to there.
    #[error(
        "parameter record at byte offset {offset} points backwards ({next}); section ends there"
    )]
    ParameterChainBroken {
        /// Byte offset of the record.
        offset: usize,
        /// The pointer.
        next: i16,
    },
    /// A parameter names a group that does not exist; it was dropped.
    #[error("parameter '{name}' belongs to group id {group_id}, which does not exist; dropped")]
    OrphanParameter {
        /// The parameter's name.
        name: String,
        /// The group id it names.
        group_id: u8,
    },
    /// A group or parameter appears twice; the first was kept.
    #[error("'{name}' appears twice in the parameter section; kept the first")]
    DuplicateParameter {
        /// `GROUP` or `GROUP:PARAMETER`.
        name: String,
    },
    /// The parameter section header declares 0 blocks; the section was read up to the data.
    #[error("the parameter section header declares 0 blocks; read up to byte {end}")]
    ParameterBlockCountZero {
        /// Where reading stopped.
        end: usize,
    },
    /// Float data held NaN or infinite coordinates (those points are read as missing) or
    /// analog values (kept as they are).
    #[error("non-finite values: {points} points read as missing, {analog} analog values")]
    NonFiniteData {
        /// Points with a non-finite coordinate or residual word.
        points: usize,
        /// Non-finite analog values.
        analog: usize,
    },
    /// The EVENT group's arrays are shorter than `EVENT:USED`; the events they hold were read.
    #[error("EVENT:USED is {used} but the arrays hold {available} events")]
    EventsIncomplete {
        /// `EVENT:USED`.
        used: usize,
        /// Events read.
        available: usize,
    },
}
