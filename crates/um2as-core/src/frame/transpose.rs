//! Rows `[frame][value]` into lanes `[value][frame]`: the transposition that puts a chunk of a
//! trial's marker rows into [`super::MarkerLanes`]. Pure data movement, so every build gives
//! the same bits; on a CPU with AVX-512F it moves 8 × 8 tiles through registers (8 loads, 24
//! shuffles, 8 stores), where the compiled loop gathers element by element (a gather per 8
//! values, with its indices multiplied out in 64 bits: a sixth of a chunk's time, measured).

/// Writes value `k` of row `t` of `rows` (rows of `width` values) to `lanes[k * stride + t]`.
///
/// # Panics
/// When `rows` is not whole rows, a row is longer than the lanes hold, or there are more rows
/// than `stride`.
#[inline(always)]
pub(super) fn rows_to_lanes(rows: &[f64], width: usize, lanes: &mut [f64], stride: usize) {
    let Some(n) = rows.len().checked_div(width) else {
        return; // no values: nothing to move
    };
    assert!(n * width == rows.len() && n <= stride && lanes.len() >= width * stride);
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        #[allow(unsafe_code)] // calling the AVX-512 build of the tiles, on a CPU that has it
        // SAFETY: `tiles_avx512` only needs AVX-512F, which the check above found.
        unsafe {
            tiles_avx512(rows, width, lanes, stride);
        }
        return;
    }
    scalar(rows, width, lanes, stride, 0..n);
}

/// The element-by-element transposition of rows `rows_of`.
#[inline(always)]
fn scalar(
    rows: &[f64],
    width: usize,
    lanes: &mut [f64],
    stride: usize,
    rows_of: std::ops::Range<usize>,
) {
    for (k, lane) in lanes.chunks_exact_mut(stride).take(width).enumerate() {
        for t in rows_of.clone() {
            lane[t] = rows[t * width + k];
        }
    }
}

/// [`rows_to_lanes`] (whose asserts hold here) by 8 × 8 tiles; the last `n % 8` rows by
/// [`scalar`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn tiles_avx512(rows: &[f64], width: usize, lanes: &mut [f64], stride: usize) {
    use std::arch::x86_64::{
        __m512d, _MM_HINT_T0, _mm_prefetch, _mm512_maskz_loadu_pd, _mm512_storeu_pd,
    };
    let n = rows.len() / width;
    let full = n - n % 8;
    for t0 in (0..full).step_by(8) {
        for k0 in (0..width).step_by(8) {
            let count = (width - k0).min(8);
            // The first `count` bits: the values of this tile that the rows hold.
            let mask = (u16::MAX >> (16 - count)) as u8;
            let start = t0 * width + k0;
            // Every element loaded (rows t0..t0+8, values k0..k0+count) is in `rows`, and
            // every element stored (lanes k0..k0+count, frames t0..t0+8) is in `lanes`.
            assert!(start + 7 * width + count <= rows.len());
            assert!((k0 + count - 1) * stride + t0 + 8 <= lanes.len());
            #[allow(unsafe_code)] // masked loads and stores of elements of two slices
            // SAFETY: the asserts above: the `count` unmasked elements from each
            // `start + i·width` are in `rows` (masked-out elements are not read and cannot
            // fault), and each `(k0 + v)·stride + t0 ..+ 8` with `v < count` is in `lanes`.
            // The prefetched addresses are elements of `rows` too (row t0 + 15 exists), and a
            // prefetch never faults.
            unsafe {
                let src = rows.as_ptr().add(start);
                // The same tile of the next 8 rows into the level 1 cache (+2 %, measured).
                if t0 + 16 <= n {
                    for i in 8..16 {
                        _mm_prefetch::<_MM_HINT_T0>(src.add(i * width).cast());
                    }
                }
                let r: [__m512d; 8] =
                    std::array::from_fn(|i| _mm512_maskz_loadu_pd(mask, src.add(i * width)));
                for (v, c) in transpose8(r).iter().take(count).enumerate() {
                    _mm512_storeu_pd(lanes.as_mut_ptr().add((k0 + v) * stride + t0), *c);
                }
            }
        }
    }
    scalar(rows, width, lanes, stride, full..n);
}

/// An 8 × 8 tile: rows in, columns out (8 unpacks, 16 shuffles of 128-bit blocks).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn transpose8(r: [std::arch::x86_64::__m512d; 8]) -> [std::arch::x86_64::__m512d; 8] {
    use std::arch::x86_64::{_mm512_shuffle_f64x2, _mm512_unpackhi_pd, _mm512_unpacklo_pd};
    // Pairs of rows a, a + 1, element-wise: lo has their values 0, 2, 4, 6; hi 1, 3, 5, 7.
    let lo = |a: usize| _mm512_unpacklo_pd(r[a], r[a + 1]);
    let hi = |a: usize| _mm512_unpackhi_pd(r[a], r[a + 1]);
    let t = [lo(0), hi(0), lo(2), hi(2), lo(4), hi(4), lo(6), hi(6)];
    // 128-bit blocks 0 and 2 of a then of b (even), 1 and 3 (odd).
    let even = |a, b| _mm512_shuffle_f64x2::<0b10_00_10_00>(a, b);
    let odd = |a, b| _mm512_shuffle_f64x2::<0b11_01_11_01>(a, b);
    let u = [
        even(t[0], t[2]),
        odd(t[0], t[2]),
        even(t[1], t[3]),
        odd(t[1], t[3]),
        even(t[4], t[6]),
        odd(t[4], t[6]),
        even(t[5], t[7]),
        odd(t[5], t[7]),
    ];
    // Value v of the 8 rows, in row order.
    [
        even(u[0], u[4]),
        even(u[2], u[6]),
        even(u[1], u[5]),
        even(u[3], u[7]),
        odd(u[0], u[4]),
        odd(u[2], u[6]),
        odd(u[1], u[5]),
        odd(u[3], u[7]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every width from 1 to 30 values and every row count up to 20, by each build this CPU
    /// runs (the element-by-element one, the tiles where it has AVX-512F, and the dispatch):
    /// each value lands in its lane at its frame, and nothing else in the lanes is touched.
    #[test]
    fn issue_6_each_build_moves_each_value_to_its_lane() {
        type Build = fn(&[f64], usize, &mut [f64], usize);
        let mut builds: Vec<(&str, Build)> = vec![
            ("dispatch", rows_to_lanes),
            ("scalar", |r, w, l, s| scalar(r, w, l, s, 0..r.len() / w)),
        ];
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            #[allow(unsafe_code)] // calling the AVX-512 build, on a CPU that has it
            // SAFETY: `tiles_avx512` only needs AVX-512F, which the check above found.
            builds.push(("tiles", |r, w, l, s| unsafe { tiles_avx512(r, w, l, s) }));
        }
        for (name, build) in builds {
            for width in 1..=30 {
                for n in 0..=20 {
                    let stride = 21;
                    let rows: Vec<f64> = (0..n * width).map(|i| i as f64 + 0.5).collect();
                    let mut lanes = vec![-1.0; width * stride];
                    build(&rows, width, &mut lanes, stride);
                    for k in 0..width {
                        for t in 0..stride {
                            let want = if t < n { rows[t * width + k] } else { -1.0 };
                            let got = lanes[k * stride + t];
                            assert_eq!(got, want, "{name}: width {width}, n {n}, k {k}, t {t}");
                        }
                    }
                }
            }
        }
    }
}
