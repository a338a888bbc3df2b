//! Drawing a long series fast: its minimum and maximum over blocks of 2ᵏ samples, built once,
//! so that a plot asks for one (min, max) pair per pixel column in time proportional to its
//! width, not to the series' length (1 M frames draw as fast as 1 000).

use std::ops::Range;

/// Min/max of a series over blocks of `BASE · 2ᵏ` samples, level `k` = 0, 1, …; NaN samples
/// are skipped, and a block of NaN only is NaN.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Envelope {
    len: usize,
    levels: Vec<Vec<[f32; 2]>>,
}

/// Samples per block of level 0; below this a column reads the samples themselves.
const BASE: usize = 8;

fn merge(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    // f32::min/max return the other operand when one is NaN.
    [a[0].min(b[0]), a[1].max(b[1])]
}

impl Envelope {
    /// The envelope of `len` samples given by `sample(i)`.
    pub fn new(len: usize, sample: impl Fn(usize) -> f64) -> Self {
        let mut first = Vec::with_capacity(len.div_ceil(BASE));
        for start in (0..len).step_by(BASE) {
            let mut mm = [f32::NAN; 2];
            for i in start..(start + BASE).min(len) {
                let v = sample(i) as f32;
                mm = merge(mm, [v, v]);
            }
            first.push(mm);
        }
        let mut levels = vec![first];
        while let Some(last) = levels.last().filter(|l| l.len() > 1) {
            let next = last
                .chunks(2)
                .map(|c| c.iter().copied().fold([f32::NAN; 2], merge))
                .collect();
            levels.push(next);
        }
        Self { len, levels }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True for an empty series.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Min and max over samples `range`: exact below 32 samples (read with `sample`),
    /// else over the blocks that cover it, which may reach up to a quarter of the range
    /// beyond either end (under a pixel when a column is the range).
    pub fn min_max(&self, range: Range<usize>, sample: &impl Fn(usize) -> f64) -> [f32; 2] {
        let range = range.start.min(self.len)..range.end.min(self.len);
        let n = range.len();
        if n < 4 * BASE {
            return range
                .map(|i| sample(i) as f32)
                .fold([f32::NAN; 2], |a, v| merge(a, [v, v]));
        }
        // The largest level whose blocks fit four times in the range.
        let k = ((n / (4 * BASE)).ilog2() as usize).min(self.levels.len() - 1);
        let block = BASE << k;
        let level = &self.levels[k];
        (range.start / block..=(range.end - 1) / block)
            .fold([f32::NAN; 2], |a, b| merge(a, level[b]))
    }

    /// The points to draw for samples `range` at `columns` pixel columns: every sample when
    /// there are few, else per column its min and max, at the column's first sample. Points
    /// are `(sample index, value)`; a NaN value breaks the line.
    pub fn points(
        &self,
        range: Range<usize>,
        columns: usize,
        sample: &impl Fn(usize) -> f64,
    ) -> Vec<[f64; 2]> {
        let range = range.start.min(self.len)..range.end.min(self.len);
        let columns = columns.max(1);
        if range.len() <= 2 * columns {
            return range.map(|i| [i as f64, sample(i)]).collect();
        }
        let per = range.len() as f64 / columns as f64;
        let mut out = Vec::with_capacity(2 * columns);
        for c in 0..columns {
            let a = range.start + (c as f64 * per) as usize;
            let b = (range.start + ((c + 1) as f64 * per) as usize).clamp(a + 1, range.end);
            let [lo, hi] = self.min_max(a..b, sample);
            out.push([a as f64, f64::from(lo)]);
            out.push([(a + b - 1) as f64 / 2.0, f64::from(hi)]);
        }
        out
    }
}
