//! Decoding the data section: per frame, each point's x, y, z and residual word, then the
//! analog samples (sample-major: all channels of sample 0, then of sample 1, …).
//!
//! The residual word, per the C3D specification: negative means the point is invalid (read
//! as missing, NaN); otherwise its low byte × |POINT:SCALE| is the residual and its high byte
//! the mask of the cameras that saw the point. In float files the word is stored as a real
//! holding the same integer.

use super::layout::{Layout, Storage};
use super::processor::{Be, Decode, Le, Processor, Vax};

/// Per-channel analog calibration: value = (raw − offset) × factor, factor = scale × gen_scale.
#[derive(Clone, Debug, Default)]
pub(crate) struct AnalogCalibration {
    pub offsets: Vec<f64>,
    pub factors: Vec<f64>,
    /// `ANALOG:FORMAT` = `UNSIGNED`: integer samples are 0..65535.
    pub unsigned: bool,
}

/// The decoded data.
pub(crate) struct Decoded {
    /// frames × points × 3, NaN for missing points.
    pub positions: Vec<f64>,
    /// frames × points, NaN for missing points.
    pub residuals: Vec<f64>,
    /// frames × samples × channels, calibrated.
    pub analog: Vec<f64>,
    /// Points read as missing because a coordinate or the residual word was not finite.
    pub non_finite_points: usize,
    /// Analog values that are not finite.
    pub non_finite_analog: usize,
}

/// Decodes all frames. The caller has checked that `layout.frames` frames lie inside `bytes`
/// from `layout.data_offset` on; allocation is proportional to that checked size.
pub(crate) fn decode(
    bytes: &[u8],
    layout: &Layout,
    processor: Processor,
    calibration: &AnalogCalibration,
) -> Decoded {
    match processor {
        Processor::Intel => decode_with::<Le>(bytes, layout, calibration),
        Processor::Dec => decode_with::<Vax>(bytes, layout, calibration),
        Processor::Mips => decode_with::<Be>(bytes, layout, calibration),
    }
}

fn decode_with<D: Decode>(bytes: &[u8], layout: &Layout, cal: &AnalogCalibration) -> Decoded {
    let frame_bytes = layout.frame_bytes();
    let data = &bytes[layout.data_offset..];
    let analog_per_frame = layout.analog_channels * layout.analog_samples;
    let point_bytes = 4 * layout.points * layout.storage.value_bytes() as usize;
    let mut out = Decoded {
        positions: Vec::with_capacity(layout.frames * layout.points * 3),
        residuals: Vec::with_capacity(layout.frames * layout.points),
        analog: Vec::with_capacity(layout.frames * analog_per_frame),
        non_finite_points: 0,
        non_finite_analog: 0,
    };
    for frame in data.chunks_exact(frame_bytes).take(layout.frames) {
        let (points, analog) = frame.split_at(point_bytes);
        match layout.storage {
            Storage::Int => points_int::<D>(points, layout.scale, &mut out),
            Storage::Float => points_float::<D>(points, layout.scale, &mut out),
        }
        if analog_per_frame > 0 {
            match layout.storage {
                Storage::Int => analog_int::<D>(analog, layout.analog_channels, cal, &mut out),
                Storage::Float => {
                    analog_float::<D>(analog, layout.analog_channels, cal, &mut out);
                }
            }
        }
    }
    out
}

const MISSING: [f64; 3] = [f64::NAN; 3];

fn points_int<D: Decode>(bytes: &[u8], scale: f64, out: &mut Decoded) {
    for p in bytes.chunks_exact(8) {
        let word = D::i16([p[6], p[7]]);
        if word < 0 {
            out.positions.extend_from_slice(&MISSING);
            out.residuals.push(f64::NAN);
            continue;
        }
        let x = f64::from(D::i16([p[0], p[1]])) * scale;
        let y = f64::from(D::i16([p[2], p[3]])) * scale;
        let z = f64::from(D::i16([p[4], p[5]])) * scale;
        out.positions.extend_from_slice(&[x, y, z]);
        out.residuals.push(f64::from(word & 0xff) * scale);
    }
}

fn points_float<D: Decode>(bytes: &[u8], scale: f64, out: &mut Decoded) {
    for p in bytes.chunks_exact(16) {
        let x = D::f32([p[0], p[1], p[2], p[3]]);
        let y = D::f32([p[4], p[5], p[6], p[7]]);
        let z = D::f32([p[8], p[9], p[10], p[11]]);
        let word = D::f32([p[12], p[13], p[14], p[15]]);
        let finite = x.is_finite() && y.is_finite() && z.is_finite() && word.is_finite();
        let invalid = word < 0.0;
        if !finite || invalid {
            // An invalid point's coordinates do not matter; otherwise a value was not finite.
            out.non_finite_points += usize::from(!invalid);
            out.positions.extend_from_slice(&MISSING);
            out.residuals.push(f64::NAN);
            continue;
        }
        out.positions
            .extend_from_slice(&[f64::from(x), f64::from(y), f64::from(z)]);
        // The word is a real holding the integer word; its low byte is the residual.
        out.residuals.push(f64::from((word as i32) & 0xff) * scale);
    }
}

fn analog_int<D: Decode>(
    bytes: &[u8],
    channels: usize,
    cal: &AnalogCalibration,
    out: &mut Decoded,
) {
    for sample in bytes.chunks_exact(2 * channels) {
        for ((v, offset), factor) in sample.chunks_exact(2).zip(&cal.offsets).zip(&cal.factors) {
            let word = D::i16([v[0], v[1]]);
            let raw = if cal.unsigned {
                f64::from(word as u16)
            } else {
                f64::from(word)
            };
            out.analog.push((raw - offset) * factor);
        }
    }
}

fn analog_float<D: Decode>(
    bytes: &[u8],
    channels: usize,
    cal: &AnalogCalibration,
    out: &mut Decoded,
) {
    for sample in bytes.chunks_exact(4 * channels) {
        for ((v, offset), factor) in sample.chunks_exact(4).zip(&cal.offsets).zip(&cal.factors) {
            let raw = D::f32([v[0], v[1], v[2], v[3]]);
            out.non_finite_analog += usize::from(!raw.is_finite());
            out.analog.push((f64::from(raw) - offset) * factor);
        }
    }
}
