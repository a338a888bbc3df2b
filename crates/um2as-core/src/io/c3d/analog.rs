//! Analog channels: labels, units, rate and calibrated samples.

use super::C3dWarning;
use super::data::AnalogCalibration;
use super::labels::{numbered_numbers, numbered_strings};
use super::params::Parameters;

/// Analog channels sampled alongside the points, calibrated to their units:
/// `value = (raw − ANALOG:OFFSET) × ANALOG:SCALE × ANALOG:GEN_SCALE`.
///
/// `values` is sample-major: `samples × channels`, sample `s` of channel `c` at
/// `s × channels + c`. Point frame `f` spans samples `f × samples_per_frame ..
/// (f + 1) × samples_per_frame`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Analog {
    /// Channel labels (`ANALOG:LABELS…`; missing ones become `Ak`, k from 1).
    pub labels: Vec<String>,
    /// Channel units (`ANALOG:UNITS…`; empty where the file has none).
    pub units: Vec<String>,
    /// Sample rate, Hz: samples per frame × the point rate (0 without channels).
    pub rate_hz: f64,
    /// Analog samples per point frame (analog rate / point rate).
    pub samples_per_frame: usize,
    /// Calibrated values, `samples × channels`.
    pub values: Vec<f64>,
}

impl Analog {
    /// Number of channels.
    pub fn channels(&self) -> usize {
        self.labels.len()
    }

    /// Number of samples per channel.
    pub fn samples(&self) -> usize {
        self.values.len().checked_div(self.channels()).unwrap_or(0)
    }

    /// One sample of one channel.
    ///
    /// # Panics
    /// If `sample` or `channel` is out of range.
    pub fn value(&self, sample: usize, channel: usize) -> f64 {
        assert!(
            channel < self.channels(),
            "channel {channel} of {}",
            self.channels()
        );
        self.values[sample * self.channels() + channel]
    }

    /// All samples of one channel, in time order.
    pub fn channel(&self, channel: usize) -> impl Iterator<Item = f64> + '_ {
        self.values
            .iter()
            .skip(channel)
            .step_by(self.channels().max(1))
            .copied()
    }

    /// The index of a channel by label.
    pub fn index_of(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }
}

/// Labels, units and calibration of `channels` channels, defaults filled in with warnings.
pub(crate) fn metadata(
    params: &Parameters,
    channels: usize,
    warnings: &mut Vec<C3dWarning>,
) -> (Vec<String>, Vec<String>, AnalogCalibration) {
    if channels == 0 {
        return (Vec::new(), Vec::new(), AnalogCalibration::default());
    }
    let mut labels = numbered_strings(params, "ANALOG", "LABELS", channels, warnings);
    if labels.len() < channels {
        let fallback = format!("A{}..A{channels}", labels.len() + 1);
        let (group, parameter) = ("ANALOG", "LABELS");
        warnings.push(C3dWarning::ParameterMissing {
            group,
            parameter,
            fallback,
        });
        labels.extend((labels.len()..channels).map(|i| format!("A{}", i + 1)));
    }
    let mut units = numbered_strings(params, "ANALOG", "UNITS", channels, warnings);
    units.resize(channels, String::new());
    let unsigned = params
        .get("ANALOG", "FORMAT")
        .and_then(|p| p.strings().into_iter().next())
        .is_some_and(|f| f.eq_ignore_ascii_case("UNSIGNED"));
    let scales = padded(params, "SCALE", channels, 1.0, warnings);
    let mut offsets = padded(params, "OFFSET", channels, 0.0, warnings);
    if unsigned {
        // Offsets are 16-bit integers; for unsigned data they are unsigned too.
        offsets
            .iter_mut()
            .filter(|o| **o < 0.0)
            .for_each(|o| *o += 65536.0);
    }
    let gen_scale = match params
        .get("ANALOG", "GEN_SCALE")
        .and_then(|p| p.first_f64())
    {
        Some(g) => g,
        None => {
            let (group, parameter, fallback) = ("ANALOG", "GEN_SCALE", "1".to_owned());
            warnings.push(C3dWarning::ParameterMissing {
                group,
                parameter,
                fallback,
            });
            1.0
        }
    };
    let factors = scales.iter().map(|s| s * gen_scale).collect();
    (
        labels,
        units,
        AnalogCalibration {
            offsets,
            factors,
            unsigned,
        },
    )
}

/// `ANALOG:name…` as `channels` numbers, padded with `default` (and a warning) if short.
fn padded(
    params: &Parameters,
    name: &'static str,
    channels: usize,
    default: f64,
    warnings: &mut Vec<C3dWarning>,
) -> Vec<f64> {
    let mut values = numbered_numbers(params, "ANALOG", name, channels);
    if values.len() < channels {
        let fallback = format!("{default} for channels {}..{channels}", values.len() + 1);
        warnings.push(C3dWarning::ParameterMissing {
            group: "ANALOG",
            parameter: name,
            fallback,
        });
        values.resize(channels, default);
    }
    values
}
