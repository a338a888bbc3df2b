//! Writing a table's rows as text in rounds: each round's blocks of rows are formatted on the
//! rayon pool while the previous round is written, in order, on the calling thread. The bytes
//! are those of formatting every row in order on one thread; in a one-thread pool, that is
//! what happens, all on the calling thread.

use std::io::Write;
use std::ops::Range;

/// Blocks per round and pool thread: enough for the threads to balance the load.
const PIECES_PER_THREAD: usize = 4;

/// At most this many blocks per round, however many threads.
const MAX_PIECES: usize = 64;

/// Writes rows `0..rows`, `piece` rows at a time formatted by `format(buf, rows)` (which
/// appends their text to `buf`), to `out`.
///
/// # Errors
/// The first block's formatting error in row order, or the writer's error; the blocks before
/// the failing one are written.
pub(crate) fn write_rows<F>(
    rows: usize,
    piece: usize,
    out: &mut impl Write,
    format: F,
) -> std::io::Result<()>
where
    F: Fn(&mut Vec<u8>, Range<usize>) -> std::io::Result<()> + Sync,
{
    let piece = piece.max(1);
    // In a one-thread pool, everything on the calling thread, in turn.
    let parallel = rayon::current_num_threads() > 1;
    let round = piece * (PIECES_PER_THREAD * rayon::current_num_threads()).clamp(1, MAX_PIECES);
    let mut spare: Vec<Vec<u8>> = Vec::new();
    // The previous round's blocks, written while the pool formats the current round.
    let mut formatted: Vec<std::io::Result<Vec<u8>>> = Vec::new();
    let mut start = 0;
    while start < rows {
        let end = (start + round).min(rows);
        let ranges: Vec<Range<usize>> = (start..end)
            .step_by(piece)
            .map(|s| s..(s + piece).min(end))
            .collect();
        let buffers: Vec<Vec<u8>> = (0..ranges.len())
            .map(|_| spare.pop().unwrap_or_default())
            .collect();
        let mut current = Vec::new();
        let mut written = Ok(());
        if parallel {
            rayon::in_place_scope(|s| {
                s.spawn(|_| current = format_blocks(ranges, buffers, &format, true));
                written = write_blocks(out, std::mem::take(&mut formatted), &mut spare);
            });
        } else {
            written = write_blocks(out, std::mem::take(&mut formatted), &mut spare);
            current = format_blocks(ranges, buffers, &format, false);
        }
        written?;
        formatted = current;
        start = end;
    }
    write_blocks(out, formatted, &mut spare)
}

/// Formats the blocks of rows in order, each into one of `buffers`: on the rayon pool, or (not
/// `parallel`) on the calling thread.
fn format_blocks<F>(
    ranges: Vec<Range<usize>>,
    buffers: Vec<Vec<u8>>,
    format: &F,
    parallel: bool,
) -> Vec<std::io::Result<Vec<u8>>>
where
    F: Fn(&mut Vec<u8>, Range<usize>) -> std::io::Result<()> + Sync,
{
    use rayon::prelude::*;
    let one = |(r, mut buf): (Range<usize>, Vec<u8>)| {
        buf.clear();
        format(&mut buf, r).map(|()| buf)
    };
    if parallel {
        ranges.into_par_iter().zip(buffers).map(one).collect()
    } else {
        ranges.into_iter().zip(buffers).map(one).collect()
    }
}

/// Writes the blocks in order, up to the first that failed; their buffers go to `spare`.
fn write_blocks(
    out: &mut impl Write,
    blocks: Vec<std::io::Result<Vec<u8>>>,
    spare: &mut Vec<Vec<u8>>,
) -> std::io::Result<()> {
    for b in blocks {
        let b = b?;
        out.write_all(&b)?;
        spare.push(b);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::text::test_pools::pools;

    /// Row `r` as text: its number, a comma, its square.
    fn row_text(buf: &mut Vec<u8>, rows: Range<usize>) -> std::io::Result<()> {
        for r in rows {
            buf.extend_from_slice(format!("{r},{}\n", r * r).as_bytes());
        }
        Ok(())
    }

    #[test]
    fn rows_in_blocks_are_the_rows_in_order() {
        for rows in [0, 1, 2, 7, 64, 1000, 5000] {
            let mut want = Vec::new();
            row_text(&mut want, 0..rows).unwrap();
            for piece in [0, 1, 3, 64, 1024, 10_000] {
                for pool in pools() {
                    let mut out = Vec::new();
                    pool.install(|| write_rows(rows, piece, &mut out, row_text))
                        .unwrap();
                    assert_eq!(out, want, "{rows} rows, {piece} per block");
                }
            }
        }
    }

    #[test]
    fn a_formatting_error_stops_after_the_blocks_before_it() {
        let failing = |buf: &mut Vec<u8>, rows: Range<usize>| {
            for r in rows {
                if r == 777 || r == 3000 {
                    return Err(std::io::Error::other(format!("row {r}")));
                }
                row_text(buf, r..r + 1)?;
            }
            Ok(())
        };
        for piece in [1, 10, 100, 1024] {
            for pool in pools() {
                let mut out = Vec::new();
                let e = pool
                    .install(|| write_rows(5000, piece, &mut out, failing))
                    .unwrap_err();
                assert_eq!(e.to_string(), "row 777");
                let mut want = Vec::new();
                row_text(&mut want, 0..777 / piece * piece).unwrap();
                assert_eq!(out, want, "{piece} per block");
            }
        }
    }

    #[test]
    fn a_writer_error_is_returned() {
        struct Full(usize);
        impl Write for Full {
            fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
                if self.0 < b.len() {
                    return Err(std::io::ErrorKind::StorageFull.into());
                }
                self.0 -= b.len();
                Ok(b.len())
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        for pool in pools() {
            let e = pool
                .install(|| write_rows(5000, 16, &mut Full(20_000), row_text))
                .unwrap_err();
            assert_eq!(e.kind(), std::io::ErrorKind::StorageFull);
            assert!(
                pool.install(|| write_rows(5000, 16, &mut Full(usize::MAX), row_text))
                    .is_ok()
            );
        }
    }
}
