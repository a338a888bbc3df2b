//! Where the data is and how it is laid out: counts, rate, scale and storage, reconciled
//! between the header and the parameters.
//!
//! The parameters are preferred where both are valid (the header holds 16-bit copies of
//! them). Where they disagree and the data block size singles one out, that one is used with a
//! warning; where nothing does, the read fails naming the parameter.

use super::header::{BLOCK, Header};
use super::params::{Parameters, whole};
use super::warning::{FrameCount, FrameSource};
use super::{C3dError, C3dWarning};

/// How the 3-D and analog values are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Storage {
    /// 16-bit integers, scaled by `POINT:SCALE`.
    Int,
    /// 32-bit reals.
    Float,
}

impl Storage {
    /// Bytes per stored value.
    pub(crate) fn value_bytes(self) -> u64 {
        match self {
            Self::Int => 2,
            Self::Float => 4,
        }
    }
}

/// The data section's layout, checked against the file's size.
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    /// 3-D points per frame.
    pub points: usize,
    /// Analog channels.
    pub analog_channels: usize,
    /// Analog samples per point frame.
    pub analog_samples: usize,
    /// Integer or float.
    pub storage: Storage,
    /// |POINT:SCALE|.
    pub scale: f64,
    /// Number of frames.
    pub frames: usize,
    /// Number of the first frame.
    pub first_frame: u32,
    /// Byte offset of the data section.
    pub data_offset: usize,
    /// Point rate, Hz.
    pub rate_hz: f64,
    /// Analog rate, Hz (0 without analog channels).
    pub analog_rate_hz: f64,
}

impl Layout {
    /// Bytes of one frame.
    pub(crate) fn frame_bytes(&self) -> usize {
        (4 * self.points + self.analog_channels * self.analog_samples)
            * self.storage.value_bytes() as usize
    }
}

/// Reconciles header and parameters into the data layout, and checks that the data is in the
/// file. Allocates nothing proportional to the claimed sizes.
pub(crate) fn resolve(
    file_len: usize,
    header: &Header,
    params: &Parameters,
    warnings: &mut Vec<C3dWarning>,
) -> Result<Layout, C3dError> {
    let points = point_count(header, params, warnings)?;
    if points == 0 {
        return Err(C3dError::NoPoints);
    }
    let rate_hz = point_rate(header, params, warnings)?;
    let (analog_channels, analog_samples) = analog_layout(header, params, rate_hz, warnings)?;
    let data_offset = data_offset(header, params, file_len, warnings)?;
    let available = (file_len - data_offset) as u64;
    let claims = frame_claims(header, params, warnings);
    let values_per_frame = 4 * points as u64 + (analog_channels * analog_samples) as u64;
    let frame_bytes = |s: Storage| values_per_frame * s.value_bytes();
    let grade = |s: Storage| grade(&claims, frame_bytes(s), available);
    let (storage, scale) = storage_and_scale(header, params, grade, warnings)?;
    let frames = match pick_frames(&claims, frame_bytes(storage), available) {
        Ok((frames, disagree)) => {
            if disagree {
                warnings.push(C3dWarning::FrameCountsDisagree {
                    claims,
                    used: frames,
                });
            }
            frames
        }
        Err(Pick::None) => {
            return Err(C3dError::MissingParameter {
                group: "POINT",
                parameter: "FRAMES",
            });
        }
        Err(Pick::Ambiguous) => {
            let frame_bytes = frame_bytes(storage);
            return Err(C3dError::AmbiguousFrameCount {
                claims,
                available,
                frame_bytes,
            });
        }
        Err(Pick::TooBig(frames)) => {
            let value_bytes = storage.value_bytes();
            return Err(C3dError::DataTruncated {
                frames,
                points: points as u64,
                analog: (analog_channels * analog_samples) as u64,
                value_bytes,
                needed: frames.saturating_mul(frame_bytes(storage)),
                available,
                offset: data_offset as u64,
            });
        }
    };
    let analog_rate_hz = analog_rate(params, analog_channels, analog_samples, rate_hz, warnings);
    Ok(Layout {
        points,
        analog_channels,
        analog_samples,
        storage,
        scale,
        // `frames × frame_bytes ≤ available ≤ file_len` was checked, so this fits a usize.
        frames: frames as usize,
        first_frame: first_frame(header, params, warnings),
        data_offset,
        rate_hz,
        analog_rate_hz,
    })
}

/// A count parameter as `u16` (16-bit integers read unsigned; reals when whole and small
/// enough). `Ok(None)` if absent.
fn count16(
    params: &Parameters,
    group: &'static str,
    parameter: &'static str,
) -> Result<Option<u16>, C3dError> {
    let Some(p) = params.get(group, parameter) else {
        return Ok(None);
    };
    match p.count() {
        Some(n) if n <= u64::from(u16::MAX) => Ok(Some(n as u16)),
        _ => Err(C3dError::InvalidParameter {
            group,
            parameter,
            reason: format!("{:?} is not a count from 0 to 65535", p.value),
        }),
    }
}

/// A real parameter's first value if positive and finite.
fn positive(params: &Parameters, group: &str, parameter: &str) -> Option<f64> {
    params
        .get(group, parameter)?
        .first_f64()
        .filter(|r| r.is_finite() && *r > 0.0)
}

fn point_count(
    header: &Header,
    params: &Parameters,
    warnings: &mut Vec<C3dWarning>,
) -> Result<usize, C3dError> {
    match count16(params, "POINT", "USED")? {
        Some(used) => {
            if used != header.points {
                warnings.push(C3dWarning::PointCountDisagree {
                    header: header.points,
                    parameter: used,
                });
            }
            Ok(usize::from(used))
        }
        None => {
            let fallback = format!("header word 2 ({})", header.points);
            let (group, parameter) = ("POINT", "USED");
            warnings.push(C3dWarning::ParameterMissing {
                group,
                parameter,
                fallback,
            });
            Ok(usize::from(header.points))
        }
    }
}

/// Equal to within the precision of a 32-bit float.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs())
}

fn point_rate(
    header: &Header,
    params: &Parameters,
    warnings: &mut Vec<C3dWarning>,
) -> Result<f64, C3dError> {
    let h = f64::from(header.rate);
    let h_ok = h.is_finite() && h > 0.0;
    let p = positive(params, "POINT", "RATE");
    let used =
        match (p, h_ok) {
            (Some(p), true) if close(p, h) => return Ok(p),
            (Some(p), true) => {
                // Both valid and different: the analog layout may say which one is meant.
                let samples = f64::from(header.analog_samples);
                let analog = positive(params, "ANALOG", "RATE").filter(|_| samples > 0.0);
                match analog.map(|a| a / samples) {
                    Some(derived) if close(derived, p) != close(derived, h) => {
                        if close(derived, p) { p } else { h }
                    }
                    _ => {
                        return Err(C3dError::Inconsistent {
                            group: "POINT",
                            parameter: "RATE",
                            detail: format!("POINT:RATE is {p} Hz but the header says {h} Hz"),
                        });
                    }
                }
            }
            (Some(p), false) => p,
            (None, true) => h,
            (None, false) => {
                return Err(C3dError::InvalidParameter {
                    group: "POINT",
                    parameter: "RATE",
                    reason: format!(
                        "{:?}, and the header rate {h} is not positive either",
                        params.get("POINT", "RATE").map(|p| &p.value)
                    ),
                });
            }
        };
    let header = if h_ok { h } else { f64::NAN };
    warnings.push(C3dWarning::RateDisagree {
        header,
        parameter: p,
        used,
    });
    Ok(used)
}

fn analog_layout(
    header: &Header,
    params: &Parameters,
    rate_hz: f64,
    warnings: &mut Vec<C3dWarning>,
) -> Result<(usize, usize), C3dError> {
    let (total, per_frame) = (
        usize::from(header.analog_total),
        usize::from(header.analog_samples),
    );
    let channels = match count16(params, "ANALOG", "USED")? {
        Some(used) => usize::from(used),
        None if total == 0 => 0,
        None => {
            let fallback = "header words 3 and 10".to_owned();
            let (group, parameter) = ("ANALOG", "USED");
            warnings.push(C3dWarning::ParameterMissing {
                group,
                parameter,
                fallback,
            });
            total.checked_div(per_frame).unwrap_or(0)
        }
    };
    if channels == 0 {
        if total != 0 {
            warnings.push(analog_warning(header, 0, 0));
        }
        return Ok((0, 0));
    }
    if per_frame > 0 && per_frame.checked_mul(channels) == Some(total) {
        return Ok((channels, per_frame));
    }
    let samples = if total > 0 && total % channels == 0 {
        total / channels
    } else {
        let ratio = positive(params, "ANALOG", "RATE").map(|a| a / rate_hz);
        match ratio
            .and_then(whole)
            .filter(|&n| n > 0 && n <= u64::from(u16::MAX))
        {
            Some(n) => n as usize,
            None => {
                return Err(C3dError::Inconsistent {
                    group: "ANALOG",
                    parameter: "USED",
                    detail: format!(
                        "{channels} channels, but the header has {total} analog values and \
                         {per_frame} samples per frame, and ANALOG:RATE / POINT:RATE is not \
                         a whole number"
                    ),
                });
            }
        }
    };
    warnings.push(analog_warning(header, channels, samples));
    Ok((channels, samples))
}

fn analog_warning(header: &Header, channels: usize, samples: usize) -> C3dWarning {
    C3dWarning::AnalogLayoutDisagree {
        header_total: header.analog_total,
        header_samples: header.analog_samples,
        channels,
        samples,
    }
}

fn analog_rate(
    params: &Parameters,
    channels: usize,
    samples: usize,
    rate_hz: f64,
    warnings: &mut Vec<C3dWarning>,
) -> f64 {
    if channels == 0 {
        return 0.0;
    }
    let used = samples as f64 * rate_hz;
    let parameter = positive(params, "ANALOG", "RATE").unwrap_or(f64::NAN);
    if !close(parameter, used) {
        warnings.push(C3dWarning::AnalogRateDisagree { parameter, used });
    }
    used
}

fn data_offset(
    header: &Header,
    params: &Parameters,
    file_len: usize,
    warnings: &mut Vec<C3dWarning>,
) -> Result<usize, C3dError> {
    let valid = |block: u16| block >= 2 && (usize::from(block) - 1) * BLOCK <= file_len;
    let param = count16(params, "POINT", "DATA_START").ok().flatten();
    let used = match param {
        Some(p) if p != header.data_block && valid(p) && !valid(header.data_block) => p,
        _ if valid(header.data_block) => header.data_block,
        _ => {
            let block = u32::from(header.data_block);
            let offset = u64::from(block.saturating_sub(1)) * BLOCK as u64;
            return Err(C3dError::DataStartOutOfBounds {
                block,
                offset,
                file_len,
            });
        }
    };
    if let Some(parameter) = param.filter(|&p| p != header.data_block) {
        warnings.push(C3dWarning::DataStartDisagree {
            header: header.data_block,
            parameter,
            used,
        });
    }
    Ok((usize::from(used) - 1) * BLOCK)
}

/// A `TRIAL` field as one number: two 16-bit words, low word first (a real holding the
/// whole number is accepted too).
fn trial_field(params: &Parameters, name: &str) -> Option<u32> {
    let p = params.get("TRIAL", name)?;
    match &p.value {
        super::ParameterValue::Int(words) => match words[..] {
            [lo, hi, ..] => Some(u32::from(lo as u16) | (u32::from(hi as u16) << 16)),
            [lo] => Some(u32::from(lo as u16)),
            [] => None,
        },
        _ => p.count().and_then(|n| u32::try_from(n).ok()),
    }
}

/// Every frame count the file claims. The 16-bit ones that sit at their cap (65 535) are
/// left out when a wider one claims more.
fn frame_claims(
    header: &Header,
    params: &Parameters,
    warnings: &mut Vec<C3dWarning>,
) -> Vec<FrameCount> {
    let mut claims = Vec::new();
    let mut capped = Vec::new();
    let mut claim = |source, frames, is_capped: bool| {
        claims.push(FrameCount { source, frames });
        capped.push(is_capped);
    };
    if header.last_frame >= header.first_frame {
        let frames = u64::from(header.last_frame - header.first_frame) + 1;
        claim(FrameSource::Header, frames, header.last_frame == u16::MAX);
    }
    for (name, source) in [
        ("FRAMES", FrameSource::PointFrames),
        ("LONG_FRAMES", FrameSource::PointLongFrames),
    ] {
        let Some(p) = params.get("POINT", name) else {
            continue;
        };
        match (p.count(), &p.value) {
            (Some(n), super::ParameterValue::Int(_)) => claim(source, n, n == 65535),
            (Some(n), _) => claim(source, n, false),
            (None, _) => warnings.push(C3dWarning::ParameterIgnored {
                group: "POINT",
                parameter: if name == "FRAMES" {
                    "FRAMES"
                } else {
                    "LONG_FRAMES"
                },
                reason: format!("{:?} is not a frame count", p.value),
            }),
        }
    }
    if let (Some(start), Some(end)) = (
        trial_field(params, "ACTUAL_START_FIELD"),
        trial_field(params, "ACTUAL_END_FIELD"),
    ) {
        // end = start − 1 is an empty trial.
        if u64::from(end) + 1 >= u64::from(start) {
            claim(
                FrameSource::TrialFields,
                u64::from(end) + 1 - u64::from(start),
                false,
            );
        }
    }
    let widest = claims.iter().map(|c| c.frames).max().unwrap_or(0);
    claims
        .into_iter()
        .zip(capped)
        .filter(|(c, capped)| !capped || c.frames >= widest)
        .map(|(c, _)| c)
        .collect()
}

/// Why no frame count could be picked.
enum Pick {
    /// The file claims none.
    None,
    /// Several fit the data equally well.
    Ambiguous,
    /// None fits; the smallest claim.
    TooBig(u64),
}

/// The frame count, and whether the claims disagreed. One distinct claim must fit the data;
/// of several, the one the data size is consistent with (exactly the data, or the same number
/// of 512-byte blocks), else the only one that fits at all.
fn pick_frames(
    claims: &[FrameCount],
    frame_bytes: u64,
    available: u64,
) -> Result<(u64, bool), Pick> {
    let mut distinct: Vec<u64> = claims.iter().map(|c| c.frames).collect();
    distinct.sort_unstable();
    distinct.dedup();
    let fits = |n: u64| fits(n, frame_bytes, available);
    let consistent = |n: u64| consistent(n, frame_bytes, available);
    match distinct[..] {
        [] => Err(Pick::None),
        [n] if fits(n) => Ok((n, false)),
        [n] => Err(Pick::TooBig(n)),
        _ => {
            let good: Vec<u64> = distinct
                .iter()
                .copied()
                .filter(|&n| consistent(n))
                .collect();
            let fitting: Vec<u64> = distinct.iter().copied().filter(|&n| fits(n)).collect();
            match (&good[..], &fitting[..]) {
                ([n], _) | ([], [n]) => Ok((*n, true)),
                (_, []) => Err(Pick::TooBig(distinct[0])),
                _ => Err(Pick::Ambiguous),
            }
        }
    }
}

/// Whether `n` frames fit the data.
fn fits(n: u64, frame_bytes: u64, available: u64) -> bool {
    n.checked_mul(frame_bytes).is_some_and(|b| b <= available)
}

/// Whether the data size is consistent with `n` frames: they fit, and no further frame does
/// or they take as many 512-byte blocks as the data.
fn consistent(n: u64, frame_bytes: u64, available: u64) -> bool {
    let blocks = |b: u64| b.div_ceil(BLOCK as u64);
    fits(n, frame_bytes, available)
        && (available / frame_bytes == n || blocks(n * frame_bytes) == blocks(available))
}

/// How well a frame size explains the data: 2 if a frame count is picked and the data size is
/// consistent with it, 1 if one is picked that merely fits, 0 if none.
fn grade(claims: &[FrameCount], frame_bytes: u64, available: u64) -> u8 {
    match pick_frames(claims, frame_bytes, available) {
        Ok((n, _)) if consistent(n, frame_bytes, available) => 2,
        Ok(_) => 1,
        Err(_) => 0,
    }
}

/// Storage (from the sign of the scale) and |scale|. `POINT:SCALE` is preferred; if it and
/// the header disagree in sign, the storage whose frame size explains the data better wins
/// (see [`grade`]).
fn storage_and_scale(
    header: &Header,
    params: &Parameters,
    grade: impl Fn(Storage) -> u8,
    warnings: &mut Vec<C3dWarning>,
) -> Result<(Storage, f64), C3dError> {
    let usable = |s: f64| s.is_finite() && s != 0.0;
    let h = Some(f64::from(header.scale)).filter(|&s| usable(s));
    let p = params
        .get("POINT", "SCALE")
        .and_then(|p| p.first_f64())
        .filter(|&s| usable(s));
    let storage = |s: f64| {
        if s < 0.0 {
            Storage::Float
        } else {
            Storage::Int
        }
    };
    let used = match (p, h) {
        (Some(p), Some(h)) if storage(p) == storage(h) => {
            if close(p, h) {
                return Ok((storage(p), p.abs()));
            }
            p
        }
        (Some(p), Some(h)) => match grade(storage(p)).cmp(&grade(storage(h))) {
            std::cmp::Ordering::Greater => p,
            std::cmp::Ordering::Less => h,
            std::cmp::Ordering::Equal => {
                return Err(C3dError::Inconsistent {
                    group: "POINT",
                    parameter: "SCALE",
                    detail: format!(
                        "POINT:SCALE is {p} but the header scale is {h}: integer or float \
                         storage is not settled by the data size"
                    ),
                });
            }
        },
        (Some(p), None) => p,
        (None, Some(h)) => h,
        (None, None) => {
            return Err(C3dError::InvalidParameter {
                group: "POINT",
                parameter: "SCALE",
                reason: format!("absent or zero, and the header scale {} too", header.scale),
            });
        }
    };
    let header = h.unwrap_or(f64::NAN);
    warnings.push(C3dWarning::ScaleDisagree {
        header,
        parameter: p,
        used,
    });
    Ok((storage(used), used.abs()))
}

fn first_frame(header: &Header, params: &Parameters, warnings: &mut Vec<C3dWarning>) -> u32 {
    let Some(start) = trial_field(params, "ACTUAL_START_FIELD") else {
        return u32::from(header.first_frame);
    };
    // A writer puts min(start, 65535) in the 16-bit header word.
    if u32::from(header.first_frame) != start.min(65535) {
        warnings.push(C3dWarning::FirstFrameDisagree {
            header: header.first_frame,
            parameter: start,
        });
    }
    start
}
