//! Sample times, rates and frame numbers of text formats: the rate a time column implies, the
//! frame numbers a file gives or implies, and the exact-degrees rounding of angle files.

use super::{TextError, TextErrorKind};

/// Why [`rate_from_times`] found no constant sample rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RateError {
    /// Fewer than two rows: one time gives no rate.
    #[error("a time column needs at least two rows to give a sample rate")]
    TooFewRows,
    /// A time is missing (NaN).
    #[error("row {row} has no time")]
    Missing {
        /// Row index, from 0.
        row: usize,
    },
    /// The times do not increase at a constant rate: row `row` (from 0) is more than a
    /// hundredth of a sample period away from every constant rate that fits the ends.
    #[error("row {row} is off the constant sample rate of the first and last rows")]
    Irregular {
        /// Row index, from 0.
        row: usize,
    },
}

/// The sample rate (Hz) of a time column (seconds, one row per sample): the rate `r` with
/// `times[k] = times[0] + k / r`.
///
/// The rate is estimated from the first and last rows, then the decimal with the fewest
/// significant digits is taken that reproduces every time *exactly* as
/// `(s + k) as f64 / r`, with `s = round(times[0] · r)` — how um2as's writers compute times,
/// so the rate of a file they wrote is recovered to the last bit whenever it is the shortest
/// decimal that gives those times (e.g. 100, 120, 59.94). Failing that, the shortest decimal
/// that keeps every time within a hundredth of a sample period (times rounded by other tools).
///
/// ```
/// use um2as_core::io::text::rate_from_times;
/// let times: Vec<f64> = (0..500).map(|k| (3 + k) as f64 / 59.94).collect();
/// assert_eq!(rate_from_times(&times), Ok(59.94));
/// let rounded: Vec<f64> = (0..500).map(|k| (k as f64 / 120.0 * 1e4).round() / 1e4).collect();
/// assert_eq!(rate_from_times(&rounded), Ok(120.0));
/// ```
///
/// # Errors
/// [`RateError`] for fewer than two rows, a missing time, or times off a constant rate.
pub fn rate_from_times(times: &[f64]) -> Result<f64, RateError> {
    let (Some(&t0), Some(&last)) = (times.first(), times.last()) else {
        return Err(RateError::TooFewRows);
    };
    if times.len() < 2 {
        return Err(RateError::TooFewRows);
    }
    if let Some(row) = times.iter().position(|t| !t.is_finite()) {
        return Err(RateError::Missing { row });
    }
    let estimate = (times.len() - 1) as f64 / (last - t0);
    if !(estimate.is_finite() && estimate > 0.0) {
        return Err(RateError::Irregular {
            row: times.len() - 1,
        });
    }
    let exact = |r: f64| {
        let s = (t0 * r).round();
        times
            .iter()
            .enumerate()
            .all(|(k, t)| (s + k as f64) / r == *t)
    };
    let close = |r: f64| {
        let tol = 0.01 / r;
        times
            .iter()
            .enumerate()
            .all(|(k, t)| (t - (t0 + k as f64 / r)).abs() <= tol)
    };
    let candidates = || (1..=17).map(|d| round_significant(estimate, d));
    if let Some(r) = candidates().find(|r| exact(*r)) {
        return Ok(r);
    }
    let mut r = estimate;
    for _ in 0..8 {
        r = r.next_down();
    }
    for _ in 0..17 {
        if exact(r) {
            return Ok(r);
        }
        r = r.next_up();
    }
    if let Some(r) = candidates().find(|r| close(*r)) {
        return Ok(r);
    }
    let tol = 0.01 / estimate;
    let row = times
        .iter()
        .enumerate()
        .position(|(k, t)| (t - (t0 + k as f64 / estimate)).abs() > tol)
        .unwrap_or(times.len() - 1);
    Err(RateError::Irregular { row })
}

/// `v` rounded to `digits` significant decimal digits (1 to 17).
fn round_significant(v: f64, digits: usize) -> f64 {
    format!("{:.*e}", digits.saturating_sub(1), v)
        .parse()
        .unwrap_or(v)
}

/// The degrees to write for an angle of `radians` so that reading them back with
/// [`f64::to_radians`] gives `radians` to the last bit: `radians.to_degrees()` or one of its two
/// neighbours, whichever converts back exactly. About nine `f64`s of radians in ten have such
/// a value (every angle that is a short decimal number of degrees among them); for the others
/// degrees are the coarser grid, no `f64` of degrees converts back exactly, and this returns
/// `radians.to_degrees()`, which converts back within one ulp.
///
/// ```
/// use um2as_core::io::text::exact_degrees;
/// let r = 37.5_f64.to_radians();
/// assert_eq!(exact_degrees(r).to_radians(), r);
/// ```
pub fn exact_degrees(radians: f64) -> f64 {
    let d = radians.to_degrees();
    if !d.is_finite() || d.to_radians() == radians {
        return d;
    }
    [d.next_up(), d.next_down()]
        .into_iter()
        .find(|n| n.to_radians() == radians)
        .unwrap_or(d)
}

/// `v` as a whole number, when it is one (finite, not negative, below 2^53).
pub(crate) fn as_whole(v: f64) -> Option<u64> {
    (v.is_finite() && v >= 0.0 && v == v.trunc() && v < 9_007_199_254_740_992.0).then_some(v as u64)
}

/// Checks a `frame` column: the first row gives the first frame number (a whole number);
/// each further row must be the next number.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct FrameNumbers {
    /// The first row's number and line.
    first: Option<(u64, usize)>,
    rows: u64,
}

impl FrameNumbers {
    /// Checks the frame number `v` of the next row, at `line` and `field`.
    pub(crate) fn check(&mut self, v: f64, line: usize, field: usize) -> Result<(), TextError> {
        let expected = self.first.map(|(f, _)| f + self.rows);
        let ok = match (as_whole(v), expected) {
            (Some(n), None) => {
                self.first = Some((n, line));
                true
            }
            (Some(n), Some(e)) => n == e,
            (None, _) => false,
        };
        if !ok {
            let want = match expected {
                Some(e) => format!("frame number {e} (one more than the row before)"),
                None => "a whole frame number".to_owned(),
            };
            let found = if v.is_nan() {
                "an empty field".to_owned()
            } else {
                format!("'{v}'")
            };
            return Err(TextError::at_field(
                line,
                field,
                TextErrorKind::Invalid(format!("expected {want}, found {found}")),
            ));
        }
        self.rows += 1;
        Ok(())
    }

    /// Counts `rows` further rows as checked (rows a block of the file checked on its own,
    /// after its first: [`super::rows`]).
    pub(crate) fn skip(&mut self, rows: u64) {
        self.rows += rows;
    }

    /// The first row's frame number and line, once a row was checked.
    pub(crate) fn first(&self) -> Option<(u64, usize)> {
        self.first
    }

    /// The first row's frame number as a trial's first frame (1 without rows).
    ///
    /// # Errors
    /// [`TextErrorKind::Invalid`] at the first row when its number does not fit a `u32`.
    pub(crate) fn first_frame(&self) -> Result<Option<u32>, TextError> {
        self.first.map(|(f, line)| frame_u32(f, line)).transpose()
    }
}

/// A frame number as a trial's `u32` first frame, or an error at `line`, field 1.
pub(crate) fn frame_u32(frame: u64, line: usize) -> Result<u32, TextError> {
    u32::try_from(frame).map_err(|_| {
        TextError::at_field(
            line,
            1,
            TextErrorKind::Invalid(format!(
                "expected a first frame number from 0 to {}, found {frame}",
                u32::MAX
            )),
        )
    })
}

/// The frame index of the time `t0` at `rate` Hz: `t0 · rate` when it is within a hundredth
/// of a whole number of frames from 0 to 2^53.
pub(crate) fn frame_index(t0: f64, rate: f64) -> Option<usize> {
    let s = (t0 * rate).round();
    ((0.0..9_007_199_254_740_992.0).contains(&s) && (t0 * rate - s).abs() <= 0.01)
        .then_some(s as usize)
}
