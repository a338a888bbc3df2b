//! Numbered lines of a text file, from bytes in memory ([`Lines`]) or from a reader in bounded
//! blocks ([`ReadLines`]), behind one interface ([`LineSource`]) so that a format's reader has
//! one parsing code path for both.

use std::io::{ErrorKind, Read};

/// A source of a text file's lines, numbered from 1, without their line breaks (`\n` or
/// `\r\n`). A line ends at `\n` or at the end of the input; a final `\n` does not start
/// another line, so empty input has no lines and `"\n"` has one, empty.
pub trait LineSource {
    /// The next line and its number, or `None` after the last line.
    ///
    /// # Errors
    /// The reader's I/O errors ([`ReadLines`]; [`Lines`] never fails).
    fn next_line(&mut self) -> std::io::Result<Option<(usize, &[u8])>>;
}

/// The lines of bytes in memory: an iterator of `(line number, line)`, and a [`LineSource`].
///
/// ```
/// use um2as_core::io::text::Lines;
/// let v: Vec<_> = Lines::new(b"a\r\nb\n\nc").collect();
/// assert_eq!(v, [(1, &b"a"[..]), (2, b"b"), (3, b""), (4, b"c")]);
/// assert_eq!(Lines::new(b"").count(), 0);
/// assert_eq!(Lines::new(b"\n").count(), 1);
/// ```
#[derive(Clone, Debug)]
pub struct Lines<'a> {
    rest: &'a [u8],
    line: usize,
}

impl<'a> Lines<'a> {
    /// The lines of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self {
            rest: bytes,
            line: 0,
        }
    }

    /// The bytes after the lines returned so far, and the number of the last line returned
    /// (0 before the first): where a reader of data rows takes over from the header's lines.
    pub(crate) fn rest(&self) -> (&'a [u8], usize) {
        (self.rest, self.line)
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a [u8]);

    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        if self.rest.is_empty() {
            return None;
        }
        let s = self.rest;
        let l = match find_newline(s) {
            Some(i) => {
                self.rest = &s[i + 1..];
                &s[..i]
            }
            None => {
                self.rest = &[];
                s
            }
        };
        self.line += 1;
        Some((self.line, strip_cr(l)))
    }
}

impl LineSource for Lines<'_> {
    #[inline]
    fn next_line(&mut self) -> std::io::Result<Option<(usize, &[u8])>> {
        Ok(self.next())
    }
}

/// The buffer's first size; it doubles while the input keeps coming, up to [`BLOCK`].
const FIRST_BLOCK: usize = 8 << 10;

/// The size of the blocks read once the input proves large. A line longer than the buffer
/// doubles it further.
const BLOCK: usize = 4 << 20;

/// The lines of a reader, read in blocks of at most a few MiB, the partial last line of a block
/// carried over to the next: memory stays bounded by the longest line (and by the input's
/// size), however long the input.
///
/// The reader is read directly in large blocks: a [`std::io::BufReader`] around it would only
/// add a copy.
///
/// ```
/// use um2as_core::io::text::{LineSource, ReadLines};
/// let mut lines = ReadLines::new(&b"\xEF\xBB\xBFframe,time\r\n1,0\n"[..]).skip_bom();
/// assert_eq!(lines.next_line().unwrap(), Some((1, &b"frame,time"[..])));
/// assert_eq!(lines.next_line().unwrap(), Some((2, &b"1,0"[..])));
/// assert_eq!(lines.next_line().unwrap(), None);
/// ```
#[derive(Debug)]
pub struct ReadLines<R> {
    reader: R,
    /// Holds the input from `start` to `end`; `buf.len()` is the space that reads may fill.
    buf: Vec<u8>,
    start: usize,
    end: usize,
    /// Bytes from `start` known to hold no `\n` (so that a long line is scanned once).
    scanned: usize,
    line: usize,
    /// Bytes read so far.
    total: u64,
    eof: bool,
    /// Whether a leading UTF-8 byte-order mark is still to be skipped.
    bom: bool,
}

impl<R: Read> ReadLines<R> {
    /// The lines of `reader`.
    pub fn new(reader: R) -> Self {
        Self {
            reader,
            buf: Vec::new(),
            start: 0,
            end: 0,
            scanned: 0,
            line: 0,
            total: 0,
            eof: false,
            bom: false,
        }
    }

    /// The same, skipping a UTF-8 byte-order mark at the start of the input, as
    /// [`super::strip_bom`] does for bytes in memory.
    pub fn skip_bom(mut self) -> Self {
        self.bom = true;
        self
    }

    /// Reads more input after the held bytes: moves the partial line to the front, grows the
    /// buffer when needed, and sets `eof` when the reader has no more.
    fn fill(&mut self) -> std::io::Result<()> {
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        let len = self.buf.len();
        // Twice as large when a line fills the buffer, or (up to `BLOCK`) when the input
        // read so far would fill it: never more than twice the input read.
        let line_fills = self.end == len;
        let input_keeps_coming = len < BLOCK && self.total >= len as u64;
        if line_fills || input_keeps_coming {
            self.buf.resize((2 * len).max(FIRST_BLOCK), 0);
        }
        loop {
            match self.reader.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(());
                }
                Ok(n) => {
                    self.end += n;
                    self.total += n as u64;
                    return Ok(());
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// Hands what is left to a reader of data rows ([`super::rows`]): the bytes held after the
    /// lines returned so far, the reader (positioned after them), the number of the last line
    /// returned, and whether the reader has reported its end. The lines are left empty.
    pub(crate) fn take_rest(&mut self) -> (Vec<u8>, &mut R, usize, bool) {
        let mut held = std::mem::take(&mut self.buf);
        held.truncate(self.end);
        held.drain(..self.start);
        (self.start, self.end, self.scanned) = (0, 0, 0);
        (held, &mut self.reader, self.line, self.eof)
    }

    /// Skips a leading byte-order mark, once three bytes (or the whole input) are held.
    fn skip_leading_bom(&mut self) -> std::io::Result<()> {
        while self.end - self.start < 3 && !self.eof {
            self.fill()?;
        }
        if self.buf[self.start..self.end].starts_with(b"\xEF\xBB\xBF") {
            self.start += 3;
        }
        self.bom = false;
        Ok(())
    }
}

impl<R: Read> LineSource for ReadLines<R> {
    #[inline]
    fn next_line(&mut self) -> std::io::Result<Option<(usize, &[u8])>> {
        if self.bom {
            self.skip_leading_bom()?;
        }
        loop {
            let from = self.start + self.scanned;
            if let Some(i) = find_newline(&self.buf[from..self.end]) {
                let (s, e) = (self.start, from + i);
                self.start = e + 1;
                self.scanned = 0;
                self.line += 1;
                return Ok(Some((self.line, strip_cr(&self.buf[s..e]))));
            }
            self.scanned = self.end - self.start;
            if self.eof {
                if self.start == self.end {
                    return Ok(None);
                }
                let s = self.start;
                self.start = self.end;
                self.scanned = 0;
                self.line += 1;
                return Ok(Some((self.line, strip_cr(&self.buf[s..self.end]))));
            }
            self.fill()?;
        }
    }
}

/// The index of the first `\n` in `s`, eight bytes at a time (a line of a marker file is a
/// kilobyte or more: scanning bytewise took a tenth of the parse).
#[inline]
pub(super) fn find_newline(s: &[u8]) -> Option<usize> {
    const ONES: u64 = u64::from_ne_bytes([1; 8]);
    const HIGH: u64 = u64::from_ne_bytes([0x80; 8]);
    const NEWLINES: u64 = u64::from_ne_bytes([b'\n'; 8]);
    let (words, _) = s.as_chunks::<8>();
    // Skip the words without a `\n` (a word `x` has a zero byte iff `(x - 1s) & !x & 0x80s`
    // is not 0), then find the byte in the rest.
    let clean = words
        .iter()
        .take_while(|w| {
            let x = u64::from_ne_bytes(**w) ^ NEWLINES;
            x.wrapping_sub(ONES) & !x & HIGH == 0
        })
        .count();
    let from = 8 * clean;
    s[from..].iter().position(|&b| b == b'\n').map(|i| from + i)
}

/// The line without one trailing carriage return.
#[inline]
fn strip_cr(l: &[u8]) -> &[u8] {
    l.strip_suffix(b"\r").unwrap_or(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader that returns at most `step` bytes per call, with an interruption now and then.
    struct Trickle<'a> {
        bytes: &'a [u8],
        step: usize,
        calls: usize,
    }

    impl Read for Trickle<'_> {
        fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
            self.calls += 1;
            if self.calls.is_multiple_of(7) {
                return Err(ErrorKind::Interrupted.into());
            }
            let n = self.step.min(out.len()).min(self.bytes.len());
            out[..n].copy_from_slice(&self.bytes[..n]);
            self.bytes = &self.bytes[n..];
            Ok(n)
        }
    }

    fn read_all(bytes: &[u8], step: usize, bom: bool) -> Vec<(usize, Vec<u8>)> {
        let reader = Trickle {
            bytes,
            step,
            calls: 0,
        };
        let mut lines = ReadLines::new(reader);
        if bom {
            lines = lines.skip_bom();
        }
        let mut out = Vec::new();
        while let Some((n, l)) = lines.next_line().unwrap() {
            out.push((n, l.to_vec()));
        }
        out
    }

    fn in_memory(bytes: &[u8]) -> Vec<(usize, Vec<u8>)> {
        Lines::new(bytes).map(|(n, l)| (n, l.to_vec())).collect()
    }

    #[test]
    fn reading_in_pieces_gives_the_lines_of_the_bytes_in_memory() {
        let long = vec![b'x'; 3 * BLOCK + 17];
        let mut big = b"head\r\n".to_vec();
        big.extend_from_slice(&long);
        big.extend_from_slice(b"\n\n\r\ntail");
        let cases: [&[u8]; 9] = [
            b"",
            b"\n",
            b"a",
            b"a\n",
            b"a\n\n",
            b"a\r\nb\r\n\r\nc",
            b"\r",
            b"\xEF\xBB",
            &big,
        ];
        for bytes in cases {
            for step in [1, 2, 3, 5, 4096, usize::MAX] {
                assert_eq!(read_all(bytes, step, false), in_memory(bytes), "{step}");
            }
        }
    }

    #[test]
    fn a_byte_order_mark_is_skipped_only_at_the_start() {
        for step in [1, 2, 3, 100] {
            for (bytes, want) in [
                (&b"\xEF\xBB\xBFa\nb"[..], &b"a\nb"[..]),
                (b"\xEF\xBB\xBF", b""),
                (b"\xEF\xBB", b"\xEF\xBB"),
                (b"a\n\xEF\xBB\xBFb", b"a\n\xEF\xBB\xBFb"),
            ] {
                assert_eq!(read_all(bytes, step, true), in_memory(want), "{bytes:?}");
            }
        }
    }

    #[test]
    fn the_buffer_stays_small_for_small_input_and_near_the_longest_line() {
        let mut lines = ReadLines::new(&b"a,b\n1,2\n"[..]);
        while lines.next_line().unwrap().is_some() {}
        assert_eq!(lines.buf.len(), FIRST_BLOCK);
        let row = [vec![b'7'; 999], vec![b'\n']].concat();
        let bytes = row.repeat(20_000);
        let mut lines = ReadLines::new(&bytes[..]);
        while lines.next_line().unwrap().is_some() {}
        assert_eq!(lines.buf.len(), BLOCK);
        let long = vec![b'x'; 3 * BLOCK];
        let mut lines = ReadLines::new(&long[..]);
        assert_eq!(
            lines.next_line().unwrap().map(|(_, l)| l.len()),
            Some(long.len())
        );
        assert!(lines.buf.len() <= 2 * long.len());
    }

    #[test]
    fn newlines_are_found_at_every_offset() {
        for len in 0..40 {
            let mut s = vec![b'\n' ^ 0x80; len];
            assert_eq!(find_newline(&s), None);
            for at in 0..len {
                s[at] = b'\n';
                assert_eq!(find_newline(&s), Some(at), "{len} {at}");
                s[at] = 0x0b;
            }
        }
        assert_eq!(find_newline(b"abcdefgh\x0b\x09\n\n"), Some(10));
    }

    #[test]
    fn read_errors_are_returned() {
        struct Broken;
        impl Read for Broken {
            fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
                Err(ErrorKind::UnexpectedEof.into())
            }
        }
        let e = ReadLines::new(Broken).next_line().unwrap_err();
        assert_eq!(e.kind(), ErrorKind::UnexpectedEof);
    }
}
